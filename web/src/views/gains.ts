// Controller and gains panel, built from GET /api/controllers (units,
// ranges, defaults, log_scale); plant, sensor, vehicle, flight-plan settings.

import type { App } from '../app';
import type { ControllerInfo, GainSpec, Json, JsonObject, RunConfig } from '../api/types';
import { numberField, selectField } from '../ui/fields';
import { h, nextId } from '../ui/dom';
import { Panel } from './panel';
import { CertBadge } from './certbadge';

const AXIS = ['b1 (roll)', 'b2 (pitch)', 'b3 (yaw)'];

/** Where a controller's gains live in the RunConfig. */
export function gainsKey(info: ControllerInfo): 'controller' | 'regular' {
  return info.role === 'regular' ? 'regular' : 'controller';
}

/** The current value of a gain (the catalogue default when the config has none). */
export function gainValue(config: RunConfig, info: ControllerInfo, g: GainSpec): number[] {
  const obj = config[gainsKey(info)];
  const v = obj?.[g.name];
  if (Array.isArray(v)) return v as number[];
  if (typeof v === 'number') return [v];
  return g.default.slice();
}

/**
 * A complete gains object for `info` (every gain written out, so the server needs no defaults).
 * Settings the catalogue does not list (a torque observer's differentiator, the axes a design
 * flies, its projection…) are kept from the config when it holds the same controller, so that
 * editing one gain never silently changes what a loaded preset flies.
 */
export function fullGains(config: RunConfig, info: ControllerInfo): JsonObject {
  const key = gainsKey(info);
  const current = config[key];
  const same = current !== undefined && (key === 'regular' || current.kind === info.kind);
  const out: JsonObject = same ? { ...current } : key === 'controller' ? { kind: info.kind } : {};
  for (const g of info.gains) {
    const v = gainValue(config, info, g);
    out[g.name] = g.len === 1 ? (v[0] ?? 0) : v;
  }
  return out;
}

/** Sets gain `g` component `i` (and its linked partner) to `value`. */
export function setGain(config: RunConfig, info: ControllerInfo, g: GainSpec, i: number, value: number, linkRollPitch: boolean): void {
  const gains = fullGains(config, info);
  if (g.len === 1) gains[g.name] = value;
  else {
    const v = (gains[g.name] as number[]).slice();
    v[i] = value;
    if (linkRollPitch && i < 2) v[1 - i] = value;
    gains[g.name] = v;
  }
  config[gainsKey(info)] = gains;
}

interface Setting {
  path: string;
  label: string;
  unit: string;
  def: number;
  min?: number;
  max?: number;
  log?: boolean;
}

// Defaults as documented in server/sim/src (config.rs, plant.rs, sensors.rs);
// shown when the preset leaves a field out.
const PLANT: Setting[] = [
  { path: 'plant.gravity_m_s2', label: 'gravity g', unit: 'm/s²', def: 9.8, min: 0, max: 30 },
  { path: 'plant.air_density_kg_m3', label: 'air density', unit: 'kg/m³', def: 1.225, min: 0.1, max: 2 },
  { path: 'plant.physics_dt_s', label: 'physics step', unit: 's', def: 0.0005 },
  { path: 'plant.touchdown_speed_m_s', label: 'crash above touch-down speed', unit: 'm/s', def: 1 },
];
const SENSORS: Setting[] = [
  { path: 'sensors.gyro_noise_rad_s', label: 'gyro noise', unit: 'rad/s', def: 0.02, min: 0, max: 1 },
  { path: 'sensors.gyro_bias_walk_rad_s_sqrt_s', label: 'gyro bias walk', unit: 'rad/s/√s', def: 2e-4 },
  { path: 'sensors.gyro_bias_init_rad_s', label: 'initial gyro bias σ', unit: 'rad/s', def: 0.005 },
  { path: 'sensors.accel_noise_m_s2', label: 'accelerometer noise', unit: 'm/s²', def: 0.08 },
  { path: 'sensors.baro_noise_m', label: 'barometer noise', unit: 'm', def: 0.05 },
  { path: 'sensors.latency_s', label: 'latency', unit: 's', def: 0, min: 0, max: 0.05 },
];
const FLIGHT: Setting[] = [
  { path: 'flight.start_altitude_m', label: 'start altitude', unit: 'm', def: 2, min: 0.05, max: 20 },
  { path: 'flight.hover_s', label: 'hover', unit: 's', def: 0.2, min: 0, max: 5 },
  { path: 'flight.climb_s', label: 'climb', unit: 's', def: 0.3, min: 0, max: 2 },
  { path: 'flight.climb_thrust_fraction', label: 'climb thrust / max', unit: '', def: 0.95, min: 0, max: 1 },
  { path: 'flight.dr1_s', label: 'DR-1', unit: 's', def: 0.15, min: 0, max: 1 },
  { path: 'flight.settle_s', label: 'DR-2 (settle)', unit: 's', def: 2, min: 0, max: 10 },
  { path: 'flight.consecutive', label: 'maneuvers in a row', unit: '', def: 1, min: 1, max: 10 },
  { path: 'sim.control_rate_hz', label: 'control rate', unit: 'Hz', def: 500 },
];

function read(config: RunConfig, path: string): Json | undefined {
  const [a, b] = path.split('.') as [keyof RunConfig, string];
  const o = config[a] as JsonObject | undefined;
  return o?.[b];
}

function write(config: RunConfig, path: string, v: Json): void {
  const [a, b] = path.split('.') as [string, string];
  const rec = config as unknown as Record<string, JsonObject | undefined>;
  rec[a] = { ...(rec[a] ?? {}), [b]: v };
}

export class GainsPanel extends Panel {
  private link = true;
  /** Kept across re-renders (it listens to the certificate itself). */
  private badge: CertBadge;

  constructor(app: App) {
    super(app, h('section.panel', { 'aria-label': 'Controller and gains', id: 'gains-panel' }));
    this.badge = new CertBadge(app);
    app.ev.on('catalog', () => {
      if (this.el.hidden) this.markStale();
      else this.rerender();
    });
  }

  render(): void {
    const c = this.app.store.config;
    const linkId = nextId('link');
    const linkBox = h('input', { type: 'checkbox', id: linkId, checked: this.link });
    linkBox.addEventListener('change', () => (this.link = linkBox.checked));
    const sections: HTMLElement[] = [
      this.badge.el,
      h('div.row', {}, h('label.inline', { for: linkId }, linkBox, ' link roll and pitch (b1 = b2)')),
    ];
    if (this.app.controllers.length === 0) sections.push(h('p.hint', {}, 'Loading the controller catalogue…'));
    const aerobatic = this.app.controllers.filter((i) => i.role !== 'regular');
    const kindNow = typeof c.controller?.kind === 'string' ? c.controller.kind : aerobatic[0]?.kind;
    if (aerobatic.length > 1) {
      sections.push(
        selectField(
          'controller.kind',
          'aerobatic controller',
          aerobatic.map((i) => ({ value: i.kind, label: `${i.label} ${i.equation}` })),
          kindNow ?? '',
          (v) => {
            const info = aerobatic.find((i) => i.kind === v);
            if (info) this.app.store.update((d) => (d.controller = fullGains({ ...d, controller: { kind: v } }, info)), { label: 'controller' });
          },
        ),
      );
    }
    for (const info of this.app.controllers.filter((i) => i.role === 'regular' || i.kind === kindNow)) {
      sections.push(
        h(
          'fieldset',
          { 'data-controller': info.kind },
          h('legend', {}, `${info.label} ${info.equation}`),
          info.gains.map((g) => this.gainRow(c, info, g)),
          h('button', { type: 'button', onclick: () => this.resetAll(info) }, `Reset ${info.role} gains to defaults`),
        ),
      );
    }
    sections.push(this.plantSection(c));
    this.el.replaceChildren(...sections);
  }

  private gainRow(c: RunConfig, info: ControllerInfo, g: GainSpec): HTMLElement {
    const key = gainsKey(info);
    const vals = gainValue(c, info, g);
    const fields = Array.from({ length: g.len }, (_, i) =>
      numberField({
        path: g.len === 1 ? `${key}.${g.name}` : `${key}.${g.name}[${i}]`,
        label: g.len === 1 ? `${g.label}` : `${g.label} ${AXIS[i]}`,
        unit: g.unit,
        min: g.min,
        max: g.max,
        log: g.log_scale,
        value: vals[i] ?? 0,
        title: `${g.doc}${g.doc ? '; ' : ''}default ${g.default[i] ?? g.default[0]}`,
        onValue: (v, final) => {
          this.edit((d) => setGain(d, info, g, i, v, this.link), { coalesce: `${key}.${g.name}`, label: `${g.label}` });
          if (final) this.app.store.endGesture();
          if (this.link && g.len === 3 && i < 2) this.syncPartner(key, g, i, v);
        },
      }),
    );
    return h(
      'div.gain',
      { 'data-gain': `${key}.${g.name}` },
      fields,
      h(
        'button.small',
        {
          type: 'button',
          'aria-label': `Reset ${g.label} to its default`,
          onclick: () => {
            this.app.store.update(
              (d) => {
                const gains = fullGains(d, info);
                gains[g.name] = g.len === 1 ? (g.default[0] ?? 0) : g.default.slice();
                d[key] = gains;
              },
              { label: `reset ${g.label}` },
            );
          },
        },
        'default',
      ),
    );
  }

  private syncPartner(key: string, g: GainSpec, i: number, v: number): void {
    const partner = this.el.querySelector<HTMLInputElement>(`input[data-field="${CSS.escape(`${key}.${g.name}[${1 - i}]`)}"]`);
    if (partner && partner.valueAsNumber !== v) {
      partner.value = String(v);
      const slider = this.el.querySelector<HTMLInputElement>(`input[data-field-slider="${CSS.escape(`${key}.${g.name}[${1 - i}]`)}"]`);
      const own = this.el.querySelector<HTMLInputElement>(`input[data-field-slider="${CSS.escape(`${key}.${g.name}[${i}]`)}"]`);
      if (slider && own) slider.value = own.value;
    }
  }

  private resetAll(info: ControllerInfo): void {
    this.app.store.update(
      (d) => {
        const out: JsonObject = gainsKey(info) === 'controller' ? { kind: info.kind } : {};
        for (const g of info.gains) out[g.name] = g.len === 1 ? (g.default[0] ?? 0) : g.default.slice();
        d[gainsKey(info)] = out;
      },
      { label: `reset ${info.role} gains` },
    );
  }

  private settingFields(c: RunConfig, list: Setting[]): HTMLElement[] {
    return list.map((s) => {
      const v = read(c, s.path);
      return numberField({
        path: s.path,
        label: s.label,
        unit: s.unit,
        ...(s.min !== undefined ? { min: s.min } : {}),
        ...(s.max !== undefined ? { max: s.max } : {}),
        slider: s.min !== undefined,
        value: typeof v === 'number' ? v : s.def,
        onValue: (x, final) => {
          this.edit((d) => write(d, s.path, x), { coalesce: s.path, label: s.label });
          if (final) this.app.store.endGesture();
        },
      });
    });
  }

  private plantSection(c: RunConfig): HTMLElement {
    const vid = typeof c.vehicle === 'string' ? c.vehicle : 'inline';
    const vehicles = this.app.vehicles.map((v) => ({ value: v.id, label: v.name }));
    if (vid === 'inline') vehicles.push({ value: 'inline', label: '(inline vehicle file)' });
    const act = (c.plant?.actuator as JsonObject | undefined)?.kind;
    const actKind = typeof act === 'string' ? act : 'rotor';
    const actOptions = [
      { value: 'rotor', label: 'rotor-level (aerodynamics + motors), the default truth' },
      { value: 'ideal', label: 'ideal (τ = commanded)' },
      { value: 'lti', label: 'LTI lag (4.15)' },
    ];
    if (!actOptions.some((o) => o.value === actKind)) actOptions.push({ value: actKind, label: `${actKind} (as loaded; edit in JSON)` });
    const mode = (c.sensors?.mode as string | undefined) ?? 'real';
    const seed = numberField({
      path: 'seed',
      label: 'random seed',
      value: c.seed ?? 0,
      onValue: (x, final) => {
        this.edit((d) => (d.seed = Math.max(0, Math.round(x))), { coalesce: 'seed', label: 'seed' });
        if (final) this.app.store.endGesture();
      },
    });
    return h(
      'div',
      {},
      h(
        'fieldset',
        {},
        h('legend', {}, 'Vehicle and plant'),
        selectField('vehicle', 'vehicle', vehicles, vid, (v) => {
          if (v !== 'inline') this.app.store.update((d) => (d.vehicle = v), { label: 'vehicle' });
        }),
        selectField('plant.actuator.kind', 'actuator truth model', actOptions, actKind, (v) => {
          this.app.store.update((d) => {
            const veh = this.app.vehicles.find((x) => x.id === vid);
            const tau = Number((veh?.file.motor_time_constant as JsonObject | undefined)?.value ?? 0.05) || 0.05;
            const a = Number((1 / tau).toPrecision(4));
            const actuator: JsonObject = v === 'lti' ? { kind: 'lti', a_per_s: [a, a, a], b_per_s: [a, a, a] } : { kind: v };
            d.plant = { ...(d.plant ?? {}), actuator };
          }, { label: 'actuator model' });
        }),
        this.settingFields(c, PLANT),
      ),
      h(
        'fieldset',
        {},
        h('legend', {}, 'Sensors'),
        selectField(
          'sensors.mode',
          'sensor model',
          [
            { value: 'real', label: 'realistic (noise, bias, gyro range)' },
            { value: 'ideal', label: 'ideal (truth)' },
          ],
          mode,
          (v) => this.app.store.update((d) => (d.sensors = { ...(d.sensors ?? {}), mode: v }), { label: 'sensor model' }),
        ),
        this.settingFields(c, SENSORS),
        seed,
      ),
      h('fieldset', {}, h('legend', {}, 'Flight plan'), this.settingFields(c, FLIGHT)),
    );
  }
}
