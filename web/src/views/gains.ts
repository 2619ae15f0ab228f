// Controller and gains panel, built from GET /api/controllers (units,
// ranges, defaults, log_scale, the controllers' options); plant, actuator,
// sensor, flight-plan and loop-rate settings built from GET /api/settings.
// No range, default or unit is written here.

import type { App } from '../app';
import type { ControllerInfo, GainSpec, Json, JsonObject, RunConfig, Setting, SettingsCatalog } from '../api/types';
import { flagField, numberField, selectField } from '../ui/fields';
import { h, nextId } from '../ui/dom';
import { Panel } from './panel';
import { parseChoice } from '../state/flapping';
import { routePath } from '../state/codec';
import { CertBadge } from './certbadge';
import {
  AXIS,
  actuatorInfo,
  actuatorKind,
  actuatorSetting,
  asText,
  readActuator,
  readSetting,
  runSetting,
  sectionSettings,
  setActuatorKind,
  settingForm,
  settingTitle,
  withComponent,
  writeActuator,
  writeSetting,
  type FieldSpec,
} from '../state/settings';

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
 * The controller's options (a torque observer's differentiator, the axes a design flies, its
 * projection…) and anything else the config holds are kept when it holds the same controller,
 * so that editing one gain never silently changes what a loaded preset flies.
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

/** The configuration's value of controller option `o` (its catalogue default when the config has none). */
export function optionValue(config: RunConfig, info: ControllerInfo, o: Setting): string {
  const key = gainsKey(info);
  const obj = config[key];
  const same = obj !== undefined && (key === 'regular' || obj.kind === info.kind);
  const v = same ? obj[o.name] : undefined;
  return typeof v === 'string' ? v : asText(o.default);
}

/** Sets controller option `o` (every gain written out, as for a gain). */
export function setOption(config: RunConfig, info: ControllerInfo, o: Setting, value: string): void {
  const gains = fullGains(config, info);
  gains[o.name] = value;
  config[gainsKey(info)] = gains;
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
          info.options.map((o) => this.optionRow(c, info, o)),
          info.gains.map((g) => this.gainRow(c, info, g)),
          h('button', { type: 'button', onclick: () => this.resetAll(info) }, `Reset ${info.role} gains to defaults`),
        ),
      );
    }
    sections.push(this.plantSection(c));
    this.el.replaceChildren(...sections);
  }

  /** A controller option (a choice) as a select. */
  private optionRow(c: RunConfig, info: ControllerInfo, o: Setting): HTMLElement {
    const f = settingForm(o, `${gainsKey(info)}.${o.name}`, optionValue(c, info, o)).fields[0];
    if (f?.type !== 'choice') return h('span');
    return selectField(f.path, f.label, f.options, f.value, (v) => this.app.store.update((d) => setOption(d, info, o, v), { label: o.label }), f.title);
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
        minExclusive: g.min_exclusive,
        integer: g.integer,
        value: vals[i] ?? 0,
        title: settingTitle(g, g.default[i] ?? g.default[0] ?? 0),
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

  /** The widgets of one setting's fields (a matrix as a compact grid); `write` stores component `i`'s new value. */
  private fieldsOf(s: Setting, path: string, value: Json | undefined, write: (d: RunConfig, v: Json) => void, read: (d: RunConfig) => Json | undefined): HTMLElement {
    const form = settingForm(s, path, value);
    const widget = (f: FieldSpec, i: number): HTMLElement => {
      if (f.type === 'flag') return flagField(f.path, f.label, f.value, (v) => this.app.store.update((d) => write(d, v), { label: s.label }), f.title);
      if (f.type === 'choice') return selectField(f.path, f.label, f.options, f.value, (v) => this.app.store.update((d) => write(d, v), { label: s.label }), f.title);
      return numberField({
        path: f.path,
        label: f.label,
        unit: form.grid ? '' : f.unit,
        ...(f.min !== undefined ? { min: f.min } : {}),
        ...(f.max !== undefined ? { max: f.max } : {}),
        log: f.log,
        minExclusive: f.minExclusive,
        integer: f.integer,
        slider: !form.grid,
        value: f.value,
        title: form.grid ? `${f.label}: ${f.title}` : f.title,
        onValue: (x, final) => {
          this.edit((d) => write(d, withComponent(s, read(d), i, x)), { coalesce: f.path, label: s.label });
          if (final) this.app.store.endGesture();
        },
      });
    };
    const widgets = form.fields.map(widget);
    if (!form.grid) return h('div.setting', { 'data-setting': path }, widgets);
    const range = s.type === 'real' || s.type === 'integer' ? ` ${s.min} … ${s.max}` : '';
    return h(
      'div.setting.matrix',
      { 'data-setting': path, title: settingTitle(s, s.default) },
      h('span.matrix-label', {}, s.label, s.unit ? h('span.unit', {}, ` ${s.unit}`) : null, h('span.range', {}, range)),
      h('div.matrix-grid', { style: `grid-template-columns: repeat(${form.grid.cols}, minmax(0, 1fr))`, role: 'group', 'aria-label': s.label }, widgets),
    );
  }

  private sectionFields(c: RunConfig, cat: SettingsCatalog, key: 'plant' | 'sensors' | 'flight' | 'sim' | 'metrics' | 'truth'): HTMLElement[] {
    return sectionSettings(cat, key).map((s) =>
      this.fieldsOf(
        s,
        `${key}.${s.name}`,
        readSetting(c, key, s.name),
        (d, v) => writeSetting(d, key, s.name, v),
        (d) => readSetting(d, key, s.name),
      ),
    );
  }

  private sectionLabel(cat: SettingsCatalog, key: string): string {
    return cat.sections.find((s) => s.key === key)?.label ?? key;
  }

  private plantSection(c: RunConfig): HTMLElement {
    const cat = this.app.settings;
    if (!cat) return h('p.hint', {}, 'Loading the settings catalogue…');
    const vid = typeof c.vehicle === 'string' ? c.vehicle : 'inline';
    const vehicles = [
      ...this.app.vehicles.map((v) => ({ value: v.id, label: v.name })),
      ...this.app.flappers.map((v) => ({ value: `flapping:${v.id}`, label: `${v.name} (flapping-wing robot: opens its view)` })),
    ];
    if (vid === 'inline') vehicles.push({ value: 'inline', label: '(inline vehicle file)' });
    const kind = actuatorKind(c, cat);
    const kindSetting = actuatorSetting(cat);
    const info = actuatorInfo(cat, kind);
    // The seed's range and doc from the catalogue (GET /api/settings `run`); a
    // seed is typed, not slid. Out-of-range values go to the server, which names them.
    const seedSetting = runSetting(cat, 'seed');
    const seed = seedSetting
      ? numberField({
          path: 'seed',
          label: seedSetting.label,
          integer: true,
          slider: false,
          ...(seedSetting.type === 'integer' ? { min: seedSetting.min, max: seedSetting.max } : {}),
          value: c.seed ?? (typeof seedSetting.default === 'number' ? seedSetting.default : 0),
          title: settingTitle(seedSetting, seedSetting.default),
          onValue: (x, final) => {
            this.edit((d) => (d.seed = x), { coalesce: 'seed', label: seedSetting.label });
            if (final) this.app.store.endGesture();
          },
        })
      : null;
    const actuator = kindSetting
      ? this.fieldsOf(
          kindSetting,
          'plant.actuator.kind',
          kind,
          (d, v) => setActuatorKind(d, cat, asText(v)),
          (d) => actuatorKind(d, cat),
        )
      : null;
    const params = (info?.settings ?? []).map((s) =>
      this.fieldsOf(
        s,
        `plant.actuator.${s.name}`,
        readActuator(c, s.name),
        (d, v) => writeActuator(d, cat, s.name, v),
        (d) => readActuator(d, s.name),
      ),
    );
    return h(
      'div',
      {},
      h(
        'fieldset',
        { 'data-section': 'plant' },
        h('legend', {}, `Vehicle and ${this.sectionLabel(cat, 'plant').toLowerCase()}`),
        selectField('vehicle', 'vehicle', vehicles, vid, (v) => {
          const flapper = parseChoice(v);
          if (flapper?.family === 'flapping') location.assign(routePath({ kind: 'flapping', robot: flapper.id }));
          else if (v !== 'inline') this.app.store.update((d) => (d.vehicle = v), { label: 'vehicle' });
        }),
        actuator,
        params.length ? h('div.actuator-params', { 'data-actuator': kind, title: info?.doc ?? null }, params) : null,
        this.sectionFields(c, cat, 'plant'),
      ),
      h('fieldset', { 'data-section': 'sensors' }, h('legend', {}, this.sectionLabel(cat, 'sensors')), this.sectionFields(c, cat, 'sensors'), seed),
      h('fieldset', { 'data-section': 'flight' }, h('legend', {}, this.sectionLabel(cat, 'flight')), this.sectionFields(c, cat, 'flight')),
      h('fieldset', { 'data-section': 'sim' }, h('legend', {}, this.sectionLabel(cat, 'sim')), this.sectionFields(c, cat, 'sim')),
      h('fieldset', { 'data-section': 'metrics' }, h('legend', {}, this.sectionLabel(cat, 'metrics')), this.sectionFields(c, cat, 'metrics')),
      h(
        'fieldset',
        { 'data-section': 'truth', title: 'How the truth the plant flies differs from the nominal vehicle the controllers and certificates are built from; the defaults are no model error' },
        h('legend', {}, this.sectionLabel(cat, 'truth')),
        this.sectionFields(c, cat, 'truth'),
      ),
    );
  }
}
