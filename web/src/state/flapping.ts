// The flapping-wing view's state as data (no DOM): the vehicle picker's
// choices, reading and writing the configuration's settings (controller
// gains, plant / tether / motion-capture / loop-rate sections, flight-plan
// segments and the flip's rotation) by the catalogue of GET /api/flapping,
// the plots' columns and the clipped-drive spans from a run, the metrics'
// rows, and the request client (debounced, latest wins). Every label, unit,
// range and default comes from the catalogue; nothing here computes physics.

import type { ControllerInfo, GainSpec, Json, JsonObject, Setting, VehicleInfo } from '../api/types';
import type { FlapperConfig, FlapperMetrics, FlapperPhase, FlapperQuantity, FlapperRun, FlapperVehicleInfo, FlappingCatalogue } from '../api/flapping';
import type { Aligned } from '../plots/data';
import { flagSpans } from '../plots/data';
import { asText, settingDefaults } from './settings';

// ---- the vehicle picker ----

export type VehicleFamily = 'quadrotor' | 'flapping';
export interface VehicleChoice {
  /** `quadrotor:<id>` or `flapping:<id>` (the quadrotor editor's vehicle field: a quadrotor by its bare id). */
  value: string;
  id: string;
  family: VehicleFamily;
  label: string;
}

/** Every robot the two catalogues ship, quadrotors first, each under its family. */
export function vehicleChoices(quads: readonly VehicleInfo[], flappers: readonly FlapperVehicleInfo[]): VehicleChoice[] {
  return [
    ...quads.map((v): VehicleChoice => ({ value: `quadrotor:${v.id}`, id: v.id, family: 'quadrotor', label: v.name })),
    ...flappers.map((v): VehicleChoice => ({ value: `flapping:${v.id}`, id: v.id, family: 'flapping', label: v.name })),
  ];
}

/** The choice a picker value names (undefined: none); a bare id is a quadrotor's. */
export function parseChoice(value: string): { family: VehicleFamily; id: string } | undefined {
  const m = /^(quadrotor|flapping):(.+)$/.exec(value);
  if (m) return { family: m[1] as VehicleFamily, id: m[2]! };
  return value && !value.includes(':') ? { family: 'quadrotor', id: value } : undefined;
}

/** The configuration's robot id (a written-out vehicle file: its `id`). */
export function flapperId(c: FlapperConfig): string {
  if (typeof c.vehicle === 'string') return c.vehicle;
  return c.vehicle.id;
}

/** Where the flapping-wing view starts for `vehicle`: its first shipped preset, else a plan of take-off, hover and landing with the catalogue's defaults. */
export function startConfig(cat: FlappingCatalogue, vehicle: string): { presetId: string | null; config: FlapperConfig } {
  const p = cat.presets.find((x) => x.config.vehicle === vehicle);
  if (p) return { presetId: p.id, config: structuredClone(p.config) };
  const segments = ['takeoff', 'hover', 'land'].filter((k) => cat.segments.some((s) => s.kind === k)).map((k) => newSegment(cat, k));
  return { presetId: null, config: { vehicle, plan: { segments } } };
}

// ---- robot quantities ----

export type SourceKind = 'seed' | 'estimate' | 'assumed' | 'literature';

/** How the catalogue's source text classes a quantity: the seed's, an estimate, an assumption, or a cited paper. */
export function sourceKind(q: Pick<FlapperQuantity, 'source'>): SourceKind {
  const s = q.source.trim().toLowerCase();
  if (s.startsWith('assumed')) return 'assumed';
  if (s.startsWith('estimate')) return 'estimate';
  if (s.startsWith('seed') || s.includes('(seed')) return 'seed';
  return 'literature';
}

// ---- controller ----

/** The catalogue's controller of kind `kind` for the robot (undefined: none). */
export function controllerInfo(v: FlapperVehicleInfo, kind: string): ControllerInfo | undefined {
  return v.controllers.find((c) => c.kind === kind);
}

/** The configured controller's kind (absent: the catalogue's first, the position controller). */
export function controllerKind(c: FlapperConfig, v: FlapperVehicleInfo): string {
  const k = c.controller?.kind;
  return typeof k === 'string' ? k : (v.controllers[0]?.kind ?? '');
}

/** Gain `g`'s components in the configuration (the catalogue's default where it has none or holds another kind). */
export function gainValue(c: FlapperConfig, info: ControllerInfo, g: GainSpec): number[] {
  const same = c.controller?.kind === info.kind;
  const v = same ? c.controller?.[g.name] : undefined;
  if (Array.isArray(v)) return v.map(Number);
  if (typeof v === 'number') return [v];
  return g.default.slice();
}

/** Controller option `o`'s value (its catalogue default where the configuration has none). */
export function optionValue(c: FlapperConfig, info: ControllerInfo, o: Setting): string {
  const same = c.controller?.kind === info.kind;
  const v = same ? c.controller?.[o.name] : undefined;
  return typeof v === 'string' ? v : asText(o.default);
}

/** A complete controller object of `info` (every gain and option written out; what the configuration holds of the same kind is kept). */
export function fullController(c: FlapperConfig, info: ControllerInfo): JsonObject {
  const same = c.controller?.kind === info.kind;
  const out: JsonObject = same ? { ...c.controller } : { kind: info.kind };
  for (const g of info.gains) {
    const v = gainValue(c, info, g);
    out[g.name] = g.len === 1 ? (v[0] ?? 0) : v;
  }
  for (const o of info.options) out[o.name] = optionValue(c, info, o);
  return out;
}

/** Writes component `i` of gain `g` (the whole controller written out). */
export function setGain(c: FlapperConfig, info: ControllerInfo, g: GainSpec, i: number, value: number): void {
  const ctl = fullController(c, info);
  if (g.len === 1) ctl[g.name] = value;
  else {
    const v = (ctl[g.name] as number[]).slice();
    v[i] = value;
    ctl[g.name] = v;
  }
  c.controller = ctl;
}

export function setOption(c: FlapperConfig, info: ControllerInfo, o: Setting, value: string): void {
  c.controller = { ...fullController(c, info), [o.name]: value };
}

/** Switches to controller `info` with its catalogue defaults. */
export function setControllerKind(c: FlapperConfig, info: ControllerInfo): void {
  c.controller = fullController({ ...c, controller: { kind: info.kind } }, info);
}

// ---- sections: `plant`, `plant.tether`, `sensors`, `sim` ----

type SectionRoot = 'plant' | 'sensors' | 'sim';

function sectionPath(key: string): { root: SectionRoot; sub: string | null } | undefined {
  const [root, sub, ...rest] = key.split('.');
  if (rest.length > 0 || (root !== 'plant' && root !== 'sensors' && root !== 'sim')) return undefined;
  return { root, sub: sub ?? null };
}

/** Setting `name` of section `key` in the configuration (undefined: left to its default). */
export function readSection(c: FlapperConfig, key: string, name: string): Json | undefined {
  const p = sectionPath(key);
  if (!p) return undefined;
  const obj = c[p.root];
  if (!p.sub) return obj?.[name];
  const sub = obj?.[p.sub];
  return sub && typeof sub === 'object' && !Array.isArray(sub) ? sub[name] : undefined;
}

/** Writes setting `name` of section `key`; false when `key` is no section of a flapping-wing configuration. */
export function writeSection(c: FlapperConfig, key: string, name: string, v: Json): boolean {
  const p = sectionPath(key);
  if (!p) return false;
  const obj: JsonObject = { ...(c[p.root] ?? {}) };
  if (!p.sub) obj[name] = v;
  else {
    const cur = obj[p.sub];
    const sub: JsonObject = cur && typeof cur === 'object' && !Array.isArray(cur) ? { ...cur } : {};
    sub[name] = v;
    obj[p.sub] = sub;
  }
  c[p.root] = obj;
  return true;
}

// ---- flight plan ----

/** A new segment of `kind` with the catalogue's defaults (a flip gets the rotation's defaults). */
export function newSegment(cat: FlappingCatalogue, kind: string): JsonObject {
  const info = cat.segments.find((s) => s.kind === kind);
  const seg: JsonObject = { kind, ...settingDefaults(info?.settings ?? []) };
  if (kind === 'flip') seg.rotation = settingDefaults(cat.rotation);
  return seg;
}

/** The path of a segment's setting in the server's error syntax. */
export function segmentPath(i: number, name: string, rotation = false): string {
  return `plan.segments[${i}]${rotation ? '.rotation' : ''}.${name}`;
}

/** Value of segment `i`'s setting `name` (or of its rotation's). */
export function readSegment(c: FlapperConfig, i: number, name: string, rotation = false): Json | undefined {
  const seg = c.plan.segments[i];
  if (!seg) return undefined;
  if (!rotation) return seg[name];
  const r = seg.rotation;
  return r && typeof r === 'object' && !Array.isArray(r) ? r[name] : undefined;
}

export function writeSegment(c: FlapperConfig, i: number, name: string, v: Json, rotation = false): void {
  const segs = c.plan.segments.slice();
  const seg: JsonObject = { ...(segs[i] ?? {}) };
  if (!rotation) seg[name] = v;
  else {
    const r = seg.rotation;
    seg.rotation = { ...(r && typeof r === 'object' && !Array.isArray(r) ? r : {}), [name]: v };
  }
  segs[i] = seg;
  c.plan = { ...c.plan, segments: segs };
}

export function addSegment(c: FlapperConfig, cat: FlappingCatalogue, kind: string, at = c.plan.segments.length): void {
  const segs = c.plan.segments.slice();
  segs.splice(at, 0, newSegment(cat, kind));
  c.plan = { ...c.plan, segments: segs };
}

export function removeSegment(c: FlapperConfig, i: number): void {
  c.plan = { ...c.plan, segments: c.plan.segments.filter((_, k) => k !== i) };
}

/** Moves segment `i` by `d` places (no change at either end). */
export function moveSegment(c: FlapperConfig, i: number, d: number): void {
  const j = i + d;
  const segs = c.plan.segments.slice();
  if (j < 0 || j >= segs.length || i < 0 || i >= segs.length) return;
  [segs[i], segs[j]] = [segs[j]!, segs[i]!];
  c.plan = { ...c.plan, segments: segs };
}

// ---- plots ----

const DEG = 180 / Math.PI;

/** Colour index of a measured (motion-capture) series: the palette's translucent grey. */
export const MEASURED = 4;

export interface FlapSeries {
  label: string;
  /** Index into the palette's series colours (0…3 per line; -1: the reference; MEASURED: a measurement). */
  color: number;
  dash?: boolean;
}
export interface FlapPlot {
  id: string;
  title: string;
  unit: string;
  series: FlapSeries[];
  data: Aligned;
  /** Rows of clipped spans along the bottom, one per drive channel. */
  flags?: { label: string; color: number; spans: [number, number][] }[];
}

const AXES = ['n1', 'n2', 'n3'] as const;
const EULER = ['roll', 'pitch', 'yaw'] as const;

function scaled(c: readonly number[] | undefined, k: number): number[] {
  return (c ?? []).map((x) => x * k);
}

/** The plots of a run: position against reference per axis of N, roll / pitch / yaw with the desired angles, the drive per channel (the run's `channels` names) with its clipped spans, thrust commanded and applied. */
export function flapperPlots(run: FlapperRun): FlapPlot[] {
  const tm = run.telemetry;
  const t = tm.t_s.slice();
  const plots: FlapPlot[] = AXES.map((ax, k) => ({
    id: `pos_${ax}`,
    title: `position ${ax} (motion capture and truth)`,
    unit: 'mm',
    // Drawn in this order: the (noisy) motion capture under the truth, the reference on top.
    series: [
      { label: `${ax} measured`, color: MEASURED },
      { label: `${ax} (true)`, color: k },
      { label: `${ax} reference`, color: -1, dash: true },
    ],
    data: [t, scaled(tm.pos_measured_m[k], 1e3), scaled(tm.pos_world_m[k], 1e3), scaled(tm.pos_ref_m[k], 1e3)],
  }));
  plots.push({
    id: 'euler',
    title: 'roll, pitch, yaw with the desired angles',
    unit: 'deg',
    series: EULER.flatMap((n, k): FlapSeries[] => [
      { label: n, color: k },
      { label: `${n} desired`, color: k, dash: true },
    ]),
    data: [t, ...EULER.flatMap((_, k) => [scaled(tm.euler_rad[k], DEG), scaled(tm.euler_d_rad[k], DEG)])],
  });
  const channels = run.channels.map((name, k) => ({ name, k }));
  plots.push({
    id: 'drive',
    title: 'wing drive per channel (clipped samples marked below)',
    unit: 'V',
    series: channels.map(({ name, k }) => ({ label: name, color: k })),
    data: [t, ...channels.map(({ k }) => (tm.drive_v[k] ?? []).slice())],
    flags: channels.map(({ name, k }) => ({ label: `${name} clipped`, color: k, spans: flagSpans(t, tm.drive_clipped[k] ?? []) })),
  });
  plots.push({
    id: 'thrust',
    title: 'thrust commanded and applied',
    unit: 'mN',
    series: [
      { label: 'commanded', color: -1, dash: true },
      { label: 'applied', color: 0 },
    ],
    data: [t, scaled(tm.thrust_cmd_n, 1e3), scaled(tm.thrust_applied_n, 1e3)],
  });
  return plots;
}

/** Samples of channel `k` the run marks as clipped. */
export function clippedCount(run: FlapperRun, k: number): number {
  return (run.telemetry.drive_clipped[k] ?? []).reduce((a, b) => a + (b ? 1 : 0), 0);
}

// ---- metrics (simulation) ----

export interface FlapMetricRow {
  key: string;
  label: string;
  unit: string;
  get(m: FlapperMetrics): number | boolean | null;
}

const sum = (xs: readonly number[]) => xs.reduce((a, b) => a + b, 0);

/** The metrics table's rows (figures of `FlapperMetrics`, in the units of their names; lengths in mm). */
export const FLAP_METRIC_ROWS: FlapMetricRow[] = [
  { key: 'hold', label: 'time the errors are measured over', unit: 's', get: (m) => m.hold_s },
  ...AXES.map((ax, k): FlapMetricRow => ({ key: `rms_${ax}`, label: `RMS position error ${ax}`, unit: 'mm', get: (m) => (m.position_rms_m[k] ?? NaN) * 1e3 })),
  { key: 'rms_norm', label: 'RMS position error |e|', unit: 'mm', get: (m) => m.position_rms_norm_m * 1e3 },
  ...AXES.map((ax, k): FlapMetricRow => ({ key: `max_${ax}`, label: `largest position error ${ax}`, unit: 'mm', get: (m) => (m.position_max_error_m[k] ?? NaN) * 1e3 })),
  { key: 'roll_peak', label: 'roll peak', unit: 'deg', get: (m) => m.roll_peak_deg },
  { key: 'pitch_peak', label: 'pitch peak', unit: 'deg', get: (m) => m.pitch_peak_deg },
  { key: 'tilt_rms', label: 'RMS tilt', unit: 'deg', get: (m) => m.tilt_rms_deg },
  { key: 'flap_pitch', label: 'flapping pitch oscillation amplitude', unit: 'deg', get: (m) => m.flapping_pitch_amplitude_deg },
  { key: 'sat_any', label: 'drive saturated (any channel)', unit: 's', get: (m) => m.any_saturation_s },
  { key: 'sat_sum', label: 'drive saturated (sum over channels)', unit: 's', get: (m) => sum(m.saturation_s) },
  { key: 'yaw_drift', label: 'yaw drift', unit: 'deg', get: (m) => m.yaw_drift_deg },
  { key: 'airborne', label: 'airborne', unit: 's', get: (m) => m.airborne_s },
  { key: 'max_alt', label: 'highest altitude', unit: 'mm', get: (m) => m.max_altitude_m * 1e3 },
  { key: 'landed', label: 'landed', unit: '', get: (m) => m.landed },
  { key: 'touchdown', label: 'touchdown speed', unit: 'm/s', get: (m) => m.touchdown_speed_m_s ?? null },
];

/** A quantity's value as text (a vector's components joined). */
export function fmtValue(v: Json): string {
  if (typeof v === 'number') return fmtMetric(v);
  if (Array.isArray(v)) return v.map((x) => fmtValue(x)).join(', ');
  return asText(v);
}

export function fmtMetric(v: number | boolean | null): string {
  if (v === null) return '–';
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (!Number.isFinite(v)) return String(v);
  return Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : v.toPrecision(4);
}

/** Phase spans to shade (hover and landed left unshaded, as the quadrotor plots leave hover). */
export function flapperBands(run: FlapperRun): { phase: FlapperPhase; label: string; start: number; end: number }[] {
  return run.phases.filter((p) => p.phase !== 'hover' && p.phase !== 'landed' && p.end_s > p.start_s).map((p) => ({ phase: p.phase, label: p.label, start: p.start_s, end: p.end_s }));
}

// ---- requests: debounced, one in flight, latest wins ----

export interface LatestHandlers<Res> {
  result(res: Res, info: { seq: number; ms: number }): void;
  error(e: unknown, seq: number): void;
  busy(b: boolean): void;
}

/**
 * Sends the latest request `debounceMs` after the last edit, one at a time:
 * edits made while one is in flight collapse into one pending request sent
 * when its answer arrives, and only the answer to the latest request is
 * handed on (older ones are dropped).
 */
export class LatestClient<Req, Res> {
  private seq = 0;
  private pending: { req: Req; seq: number; t0: number } | null = null;
  private inFlight = false;
  private timer: ReturnType<typeof setTimeout> | null = null;
  /** Answers handed on, and answers dropped as stale (test figures). */
  delivered = 0;
  dropped = 0;

  constructor(
    private readonly send: (req: Req) => Promise<Res>,
    private readonly on: LatestHandlers<Res>,
    private readonly debounceMs = 120,
    private readonly now: () => number = () => performance.now(),
  ) {}

  get latest(): number {
    return this.seq;
  }

  /** Asks for `req` (at once with `immediate`). */
  request(req: Req, immediate = false): number {
    this.seq += 1;
    this.pending = { req, seq: this.seq, t0: this.now() };
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
    if (immediate || this.debounceMs <= 0) this.flush();
    else this.timer = setTimeout(() => this.flush(), this.debounceMs);
    return this.seq;
  }

  private flush(): void {
    this.timer = null;
    if (this.inFlight || !this.pending) return;
    const { req, seq, t0 } = this.pending;
    this.pending = null;
    this.inFlight = true;
    this.on.busy(true);
    const done = () => {
      this.inFlight = false;
      if (this.pending && !this.timer) this.flush();
      else if (!this.pending) this.on.busy(false);
    };
    this.send(req).then(
      (res) => {
        if (seq === this.seq) {
          this.delivered += 1;
          this.on.result(res, { seq, ms: this.now() - t0 });
        } else this.dropped += 1;
        done();
      },
      (e: unknown) => {
        if (seq === this.seq) this.on.error(e, seq);
        else this.dropped += 1;
        done();
      },
    );
  }
}
