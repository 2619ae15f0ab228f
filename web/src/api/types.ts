// Wire types of docs/API.md (v1). Field names carry their units, as on the
// server. The shapes come from the server's OpenAPI document: each wire type
// here is an alias of a schema in ./generated/openapi.ts (`npm run gen:api`
// writes it, `npm run check:api` fails when it is stale); the WebSocket
// messages are components of the document too. Written here by hand: JSON and
// 3-vector helpers, and narrowings of generated types where the schema says
// less than the client holds (decoded columns, a setting's JSON default).
import type { components } from './generated/openapi';

type Schemas = components['schemas'];

export type Json = null | boolean | number | string | Json[] | { [k: string]: Json };
export type JsonObject = { [k: string]: Json };

/** A 3-vector (the wire's arrays of 3 numbers are tuples in the generated types). */
export type Vec3 = [number, number, number];

export type SubRotation = Schemas['SubRotation'];
export type Maneuver = Schemas['Maneuver'];
/** The members of a `RunConfig` the forms edit by setting name (state/settings.ts,
 * state/patch.ts, the bake-off's controller list): held as JSON objects, since
 * a partial controller or actuator is an edit in progress; the server checks
 * them against the same settings. */
type EditedByName = 'plant' | 'sensors' | 'flight' | 'controller' | 'regular' | 'sim' | 'metrics' | 'truth';
/** A preset's content (server/sim/src/config.rs `RunConfig`): the generated
 * type, with the members edited by name as JSON objects. */
export type RunConfig = Omit<Schemas['RunConfig'], EditedByName> & { [K in EditedByName]?: JsonObject };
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

/** The live socket's run as the server sends it (`LiveReply` `result`). */
export type WireCompactRun = Schemas['CompactRun'];
/** The live socket's run as the client holds it: the columns decoded (plain
 * arrays from JSON text frames, typed-array views from binary ones). */
export type CompactRun = Omit<WireCompactRun, 'columns'> & { columns: Record<string, ArrayLike<number>> };
/** A message to the live socket, and one from it (docs/API.md, `/api/live`). */
export type LiveRequest = Schemas['LiveRequest'];
export type LiveReply = Schemas['LiveReply'];

/** POST /api/simulate's full `Run` (server/sim/src/run.rs). */
export type FullRun = Schemas['SimulateResponse'];
export type Telemetry = Schemas['Telemetry'];

/** mean, sample standard deviation, min, max of one figure over the runs. */
export type Stats = Schemas['Stats'];
/** One controller's row of the bake-off (server/sim/src/bakeoff.rs). */
export type BakeOffResult = Schemas['ControllerResult'];
/** POST /api/compare's answer without `randomize`; `kind` is always "simulation". */
export type BakeOff = Schemas['BakeOff'];
/** mean, p5, p50, p95 of one figure over the Monte Carlo flights. */
export type Quantiles = Schemas['Quantiles'];
/** POST /api/compare's answer with `randomize`: truth vehicles drawn from an uncertainty set (simulation). */
export type MonteCarlo = Schemas['MonteCarlo'];
export type MonteCarloResult = Schemas['MonteCarloResult'];
/** Either answer of POST /api/compare. */
export type CompareAnswer = BakeOff | MonteCarlo;
/** One truth setting that differs from the nominal vehicle, as a run lists it. */
export type TruthDeviation = Schemas['TruthDeviation'];
/** POST /api/compare's body. */
export type CompareRequest = Omit<Schemas['CompareRequest'], 'config' | 'controllers'> & {
  config: RunConfig;
  /** Controller kinds, or controller objects patched like `RunConfig.controller` (see there). */
  controllers: (string | JsonObject)[];
};
export type ControllerChoice = Schemas['ControllerChoice'];
/** GET /api/reproduce's answer: every MODEL.md §6 figure next to ours (server/analysis/src/reproduction). */
export type Reproduction = Schemas['Reproduction'];
export type ReproductionRow = Schemas['ReproductionRow'];
/** A named gain set of the catalogue, with where its numbers come from (server/sim/src/control/gain_sets.rs). */
export type GainSet = Schemas['GainSet'];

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
  key: 'plant' | 'sensors' | 'flight' | 'sim' | 'metrics' | 'truth';
  settings: Setting[];
};
/** One kind `plant.actuator` takes, with its parameters. */
export type ActuatorInfo = Omit<Schemas['ActuatorInfo'], 'settings'> & { settings: Setting[] };
/** POST /api/compare's limits. */
export type CompareLimits = Schemas['CompareLimits'];
export type SettingsCatalog = Omit<Schemas['SettingsBody'], 'sections' | 'actuators' | 'vehicle' | 'run' | 'sub_rotation'> & {
  sections: SettingsSection[];
  actuators: ActuatorInfo[];
  vehicle: Setting[];
  run: Setting[];
  sub_rotation: Setting[];
};

export type VehicleInfo = Schemas['VehicleEntry'];
/** A generated body type with its `config` as the editor holds it (see `RunConfig`). */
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
