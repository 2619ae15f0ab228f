// Wire types of docs/API.md (v1). Field names carry their units, as on the
// server. The shapes come from the server's OpenAPI document: each wire type
// here is an alias of a schema in ./generated/openapi.ts (`npm run gen:api`
// writes it, `npm run check:api` fails when it is stale). Only what is not in
// the document — the live socket's compact run, UI helpers — is written by hand.
import type { components } from './generated/openapi';

type Schemas = components['schemas'];

export type Json = null | boolean | number | string | Json[] | { [k: string]: Json };
export type JsonObject = { [k: string]: Json };

/** A 3-vector as the UI builds it (the wire says `number[]` of length 3). */
export type Vec3 = [number, number, number];

/** A sub-rotation as the editor holds it: 3-tuples (the generated `SubRotation`
 * says `number[]`); hand-written with `RunConfig` below, checked against the
 * generated one in test/contract.test.ts. */
export interface SubRotation {
  /** Body-fixed rotation axis (normalised by the server). */
  axis: Vec3;
  /** [θ_g1, θ_g2, θ_g3], rad. */
  theta_g_rad: Vec3;
  /** Plateau speed ω_max, rad/s. */
  omega_max_rad_s: number;
}

export interface Maneuver {
  name: string;
  segments: SubRotation[];
}

/** A preset's content as the editor holds it (server/sim/src/config.rs
 * `RunConfig`). Hand-written, not the generated `RunConfig` (still to be moved
 * over): the editor keeps 3-vectors as tuples and reads and writes the members
 * below as plain JSON by field path (state/patch.ts, the settings forms, the
 * bake-off's controller list), where the generated type has a union per
 * controller and actuator kind. test/contract.test.ts checks that both have
 * the same members and that the sub-rotations are wire ones. */
export interface RunConfig {
  schema_version: number;
  title?: string;
  description?: string;
  vehicle: string | JsonObject;
  plant?: JsonObject;
  sensors?: JsonObject;
  seed?: number;
  maneuver: Maneuver;
  flight?: JsonObject;
  controller?: JsonObject;
  regular?: JsonObject;
  sim?: JsonObject;
}
/** The generated (server-side, complete) shape of a run configuration. */
export type WireRunConfig = Schemas['RunConfig'];
export type ControllerConfig = Schemas['ControllerConfig'];

export type PhaseName = Schemas['Phase'];
export type PhaseSpan = Schemas['PhaseSpan'];
export type ManeuverMetrics = Schemas['ManeuverMetrics'];
export type Metrics = Schemas['Metrics'];
export type Crash = Schemas['Crash'];
export type ExitStatus = Schemas['ExitStatus'];

/** The aerobatic controller's internal signals (server/sim/src/run.rs
 * `Internals`): `values[k]` is the series of `names[k]` at `t_s`, recorded
 * during the aerobatic phases and downsampled to the telemetry's instants. */
export type RunInternals = Schemas['Internals'];

/** Persistent-excitation figures (4.50)–(4.52) of one body axis (simulation). */
export type AxisExcitation = Schemas['AxisExcitation'];

/** The live socket's run: telemetry as named columns. Hand-written: the
 * WebSocket's messages are not HTTP bodies, so the OpenAPI document has no
 * schema for them; the parts it shares with a `Run` are the generated ones. */
export interface CompactRun {
  kind: string;
  exit: ExitStatus;
  crash: Crash | null;
  metrics: Metrics;
  phases: PhaseSpan[];
  warnings: string[];
  /** Plain arrays from JSON, typed-array views from binary frames. */
  columns: Record<string, ArrayLike<number>>;
  /** Absent for controllers without internals (and from older servers). */
  internals?: RunInternals | null;
  /** Absent when the controller records no regressor. */
  excitation?: AxisExcitation[];
}

/** POST /api/simulate's full `Run` (server/sim/src/run.rs). */
export type FullRun = Schemas['SimulateResponse'];
export type Telemetry = Schemas['Telemetry'];

/** mean, sample standard deviation, min, max of one figure over the runs. */
export type Stats = Schemas['Stats'];
/** One controller's row of the bake-off (server/sim/src/bakeoff.rs). */
export type BakeOffResult = Schemas['ControllerResult'];
/** POST /api/compare's answer; `kind` is always "simulation". */
export type BakeOff = Schemas['BakeOff'];
/** POST /api/compare's body. */
export type CompareRequest = Omit<Schemas['CompareRequest'], 'config' | 'controllers'> & {
  config: RunConfig;
  /** Controller kinds, or controller objects patched like `RunConfig.controller` (see there). */
  controllers: (string | JsonObject)[];
};
export type ControllerChoice = Schemas['ControllerChoice'];

export type GainSpec = Schemas['GainSpec'];
export type ControllerInfo = Omit<Schemas['ControllerInfo'], 'options'> & { options: Setting[] };

// ---- GET /api/settings (server/sim/src/settings.rs, catalog.rs) ----

export type SettingOption = Schemas['Choice'];
/** One run setting as the simulator describes it, with its default for the vehicle asked about. */
export type Setting = Schemas['SettingInfo'] & {
  /** The schema says any JSON value (`unknown`); it is JSON, typed as such. */
  default: Json;
};
export type SettingsSection = Omit<Schemas['Section'], 'key' | 'settings'> & {
  /** The RunConfig member the settings live in (the schema says `string`). */
  key: 'plant' | 'sensors' | 'flight' | 'sim';
  settings: Setting[];
};
/** One kind `plant.actuator` takes, with its parameters. */
export type ActuatorInfo = Omit<Schemas['ActuatorInfo'], 'settings'> & { settings: Setting[] };
/** POST /api/compare's limits. */
export type CompareLimits = Schemas['CompareLimits'];
export type SettingsCatalog = Omit<Schemas['SettingsBody'], 'sections' | 'actuators' | 'vehicle'> & {
  sections: SettingsSection[];
  actuators: ActuatorInfo[];
  vehicle: Setting[];
};

export type VehicleInfo = Schemas['VehicleEntry'];
/** A generated body type whose `config` is the editor's `RunConfig` (see there). */
type WithConfig<T> = Omit<T, 'config'> & { config: RunConfig };

export type LibraryPreset = WithConfig<Schemas['LibraryPreset']>;
/** A stored preset; `owner_token` comes only with the create and fork answers
 * (`PresetCreated`), and the browser keeps it with the presets it made. */
export type Preset = WithConfig<Schemas['Preset']> & { owner_token?: string };
export type PresetCreated = WithConfig<Schemas['PresetCreated']>;
export type ForkRef = Schemas['ForkRef'];

export type FeasibilityCheck = Schemas['FeasibilityCheck'];
export type FeasibilityReport = Schemas['FeasibilityReport'];
export type ProfileSegment = Schemas['SegmentInfo'];
export type ManeuverCheck = Schemas['CheckResponse'];

export type ApiErrorBody = Schemas['ErrorDetail'];

/** An exported preset file. */
export type PresetFile = WithConfig<Schemas['ExportFile']>;
