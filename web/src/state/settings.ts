// Form fields of the run settings, built from the catalogues the server
// serves (GET /api/settings, the controllers' `options` of GET
// /api/controllers): every label, unit, range, default and option comes from
// there; this module only turns a `Setting` and the configuration's value into
// the fields that edit it, and writes an edit back.

import type { ActuatorInfo, Json, JsonObject, RunConfig, Setting, SettingsCatalog } from '../api/types';

/** Component labels of a per-axis setting. */
export const AXIS = ['b1 (roll)', 'b2 (pitch)', 'b3 (yaw)'];

export interface NumberSpec {
  type: 'number';
  /** Config path in the server's error syntax (`plant.actuator.a_per_s[1]`). */
  path: string;
  label: string;
  unit: string;
  min?: number;
  max?: number;
  log: boolean;
  minExclusive: boolean;
  integer: boolean;
  value: number;
  title: string;
}

export interface FlagSpec {
  type: 'flag';
  path: string;
  label: string;
  value: boolean;
  title: string;
}

export interface ChoiceSpec {
  type: 'choice';
  path: string;
  label: string;
  options: { value: string; label: string; title: string }[];
  value: string;
  title: string;
}

export type FieldSpec = NumberSpec | FlagSpec | ChoiceSpec;

/** The fields of one setting; `grid` when it is a matrix (fields row by row). */
export interface SettingForm {
  setting: Setting;
  grid?: { rows: number; cols: number };
  fields: FieldSpec[];
}

/** A setting's components as a flat list (a matrix row by row). */
export function flatten(v: Json | undefined): number[] {
  if (typeof v === 'number') return [v];
  if (Array.isArray(v)) return v.flatMap((x) => flatten(x));
  return [];
}

/** `flat` in the shape of `setting` (a scalar, a vector or rows of a matrix). */
export function reshape(setting: Setting, flat: number[]): Json {
  const shape = shapeOf(setting);
  if (shape.length === 0) return flat[0] ?? 0;
  if (shape.length === 1) return flat.slice();
  const cols = shape[1] ?? 1;
  return Array.from({ length: shape[0] ?? 0 }, (_, r) => flat.slice(r * cols, (r + 1) * cols));
}

/** A JSON value as text (a choice's value, a default in a hover text). */
export function asText(v: Json | undefined): string {
  if (v === undefined) return '';
  return typeof v === 'string' ? v : JSON.stringify(v);
}

/** The hover text: the catalogue's doc, its equation and default. */
export function settingTitle(s: Setting | { doc: string; equation: string }, def: Json): string {
  return [s.doc, s.equation, `default ${asText(def)}`].filter(Boolean).join('; ');
}

/** A setting's shape: `[]` scalar, `[n]` vector, `[rows, cols]` matrix (only `real` ones have one). */
function shapeOf(s: Setting): number[] {
  return s.type === 'real' ? s.shape : [];
}

function componentLabel(s: Setting, i: number): { path: string; label: string } {
  const shape = shapeOf(s);
  if (shape.length === 0) return { path: '', label: s.label };
  if (shape.length === 1) return { path: `[${i}]`, label: shape[0] === 3 ? `${s.label} ${AXIS[i]}` : `${s.label}[${i}]` };
  const cols = shape[1] ?? 1;
  const r = Math.floor(i / cols);
  const c = i % cols;
  return { path: `[${r}][${c}]`, label: `${s.label} [${r}][${c}]` };
}

/** The fields editing `s` at `path` whose value in the configuration is `value` (undefined: the default). */
export function settingForm(s: Setting, path: string, value: Json | undefined): SettingForm {
  const v = value === undefined ? s.default : value;
  const title = settingTitle(s, s.default);
  if (s.type === 'flag') {
    return { setting: s, fields: [{ type: 'flag', path, label: s.label, value: typeof v === 'boolean' ? v : Boolean(s.default), title }] };
  }
  if (s.type === 'choice') {
    const options = (s.options ?? []).map((o) => ({ value: o.value, label: o.label, title: o.doc }));
    const cur = typeof v === 'string' ? v : asText(s.default);
    if (!options.some((o) => o.value === cur)) options.push({ value: cur, label: `${cur} (as loaded)`, title: '' });
    return { setting: s, fields: [{ type: 'choice', path, label: s.label, options, value: cur, title }] };
  }
  const vals = flatten(v);
  const defs = flatten(s.default);
  const fields: NumberSpec[] = Array.from({ length: Math.max(1, s.len) }, (_, i) => {
    const c = componentLabel(s, i);
    return {
      type: 'number',
      path: `${path}${c.path}`,
      label: c.label,
      unit: s.unit,
      min: s.min,
      max: s.max,
      log: s.type === 'real' && s.log_scale,
      minExclusive: s.type === 'real' && s.min_exclusive,
      integer: s.type === 'integer',
      value: vals[i] ?? defs[i] ?? 0,
      title,
    };
  });
  const shape = shapeOf(s);
  return shape.length === 2 ? { setting: s, grid: { rows: shape[0] ?? 0, cols: shape[1] ?? 0 }, fields } : { setting: s, fields };
}

/** `value` with component `i` set to `x` (the whole value when `s` is a scalar). */
export function withComponent(s: Setting, value: Json | undefined, i: number, x: number): Json {
  if (s.len <= 1 && shapeOf(s).length === 0) return x;
  const flat = flatten(value === undefined ? s.default : value);
  const defs = flatten(s.default);
  const out = Array.from({ length: s.len }, (_, k) => flat[k] ?? defs[k] ?? 0);
  out[i] = x;
  return reshape(s, out);
}

type Section = 'plant' | 'sensors' | 'flight' | 'sim' | 'metrics' | 'truth';

/** The configuration's value of section setting `name` (undefined when it leaves it out). */
export function readSetting(config: RunConfig, section: Section, name: string): Json | undefined {
  return config[section]?.[name];
}

/** Writes section setting `name` (the server validates the value against the same setting). */
export function writeSetting(config: RunConfig, section: Section, name: string, v: Json): void {
  config[section] = { ...(config[section] ?? {}), [name]: v };
}

/** The settings of a section of the catalogue (the actuator kind is edited with its parameters). */
export function sectionSettings(cat: SettingsCatalog, key: Section): Setting[] {
  return cat.sections.find((s) => s.key === key)?.settings.filter((s) => !(key === 'plant' && s.name === 'actuator')) ?? [];
}

/** The catalogue's label of option `value` of section setting `name` (the value itself when the catalogue has none). */
export function optionLabel(cat: SettingsCatalog | null, section: Section, name: string, value: string): string {
  const s = cat?.sections.find((x) => x.key === section)?.settings.find((x) => x.name === name);
  const options = s && s.type === 'choice' ? s.options : [];
  return options.find((o) => o.value === value)?.label ?? value;
}

/** The actuator kind setting of the plant section (its options and default). */
export function actuatorSetting(cat: SettingsCatalog): Setting | undefined {
  return cat.sections.find((s) => s.key === 'plant')?.settings.find((s) => s.name === 'actuator');
}

/** The configuration's actuator kind (the catalogue's default when it names none). */
export function actuatorKind(config: RunConfig, cat: SettingsCatalog): string {
  const kind = (config.plant?.actuator as JsonObject | undefined)?.kind;
  return typeof kind === 'string' ? kind : asText(actuatorSetting(cat)?.default);
}

export function actuatorInfo(cat: SettingsCatalog, kind: string): ActuatorInfo | undefined {
  return cat.actuators.find((a) => a.kind === kind);
}

/** Every setting of `settings` at its catalogue default, as the JSON object it configures. */
export function settingDefaults(settings: readonly Setting[]): JsonObject {
  const out: JsonObject = {};
  for (const s of settings) out[s.name] = structuredClone(s.default);
  return out;
}

/** The run configuration's own setting `name` (GET /api/settings `run`, e.g. `seed`). */
export function runSetting(cat: SettingsCatalog | null, name: string): Setting | undefined {
  return cat?.run.find((s) => s.name === name);
}

/** A complete actuator of `kind` with the catalogue's defaults (for the catalogue's vehicle). */
export function actuatorDefaults(cat: SettingsCatalog, kind: string): JsonObject {
  return { kind, ...settingDefaults(actuatorInfo(cat, kind)?.settings ?? []) };
}

/** Switches the actuator truth model to `kind`, with that kind's defaults. */
export function setActuatorKind(config: RunConfig, cat: SettingsCatalog, kind: string): void {
  config.plant = { ...(config.plant ?? {}), actuator: actuatorDefaults(cat, kind) };
}

/** The configuration's value of actuator parameter `name` (undefined when it leaves it out). */
export function readActuator(config: RunConfig, name: string): Json | undefined {
  return (config.plant?.actuator as JsonObject | undefined)?.[name];
}

/** Writes actuator parameter `name`, keeping the kind and the other parameters (defaults written out). */
export function writeActuator(config: RunConfig, cat: SettingsCatalog, name: string, v: Json): void {
  const kind = actuatorKind(config, cat);
  const current = config.plant?.actuator as JsonObject | undefined;
  const actuator: JsonObject = { ...actuatorDefaults(cat, kind), ...(current ?? {}), kind, [name]: v };
  config.plant = { ...(config.plant ?? {}), actuator };
}
