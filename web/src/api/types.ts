// Wire types of docs/API.md (v1). Field names carry their units, as on the
// server. Only what the front end reads is typed strictly; the rest of a
// RunConfig travels through untouched as JSON.

export type Json = null | boolean | number | string | Json[] | { [k: string]: Json };
export type JsonObject = { [k: string]: Json };

export type Vec3 = [number, number, number];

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

/** A preset's content (server/sim/src/config.rs `RunConfig`). */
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

export type PhaseName = 'hover' | 'climb' | 'maneuver' | 'dr1' | 'dr2';

export interface PhaseSpan {
  phase: PhaseName;
  maneuver_index: number;
  start_s: number;
  end_s: number;
}

export interface ManeuverMetrics {
  index: number;
  t0_s: number;
  tf_s: number;
  rho_rad: number;
  rho_discrete_rad: number;
  rho_rms: number;
  e_omega_max_rad_s: number;
  theta_max_rad: number;
  altitude_lost_m: number;
  min_altitude_m: number;
  settle_time_s: number | null;
}

export interface Metrics {
  kind: string;
  maneuvers: ManeuverMetrics[];
  rho_rad: number;
  rho_rms: number;
  rho_discrete_rad: number;
  theta_max_rad: number;
  e_omega_max_rad_s: number;
  altitude_lost_m: number;
  min_altitude_m: number;
  crashed: boolean;
  motor_saturated_s: [number, number, number, number];
  duration_s: number;
}

export interface Crash {
  t_s: number;
  pos_world_m: Vec3;
  vertical_speed_m_s: number;
  phase: PhaseName;
  maneuver_index: number;
}

/** The aerobatic controller's internal signals (server/sim/src/run.rs
 * `Internals`): `values[k]` is the series of `names[k]` at `t_s`, recorded
 * during the aerobatic phases and downsampled to the telemetry's instants. */
export interface RunInternals {
  controller: string;
  names: string[];
  t_s: number[];
  values: number[][];
}

/** Persistent-excitation figures (4.50)–(4.52) of one body axis (simulation). */
export interface AxisExcitation {
  axis: string;
  t0_s: number;
  rho1: number;
  rho2: number;
  windows: number;
  samples: number;
}

/** The live socket's run: telemetry as named columns. */
export interface CompactRun {
  kind: string;
  exit: 'completed' | 'crashed' | 'diverged';
  crash: Crash | null;
  metrics: Metrics;
  phases: PhaseSpan[];
  warnings: string[];
  /** Plain arrays from JSON, typed-array views from binary frames. */
  columns: Record<string, ArrayLike<number>>;
  /** Absent for controllers without internals (and from older servers). */
  internals?: RunInternals;
  /** Absent when the controller records no regressor. */
  excitation?: AxisExcitation[];
}

/** POST /api/simulate's full `Run` (server/sim/src/run.rs). */
export interface FullRun {
  schema_version: number;
  kind: string;
  exit: CompactRun['exit'];
  crash: Crash | null;
  telemetry_rate_hz: number;
  telemetry: {
    t_s: number[];
    pos_world_m: number[][];
    vel_world_m_s: number[][];
    q_world_from_body: number[][];
    omega_body_rad_s: number[][];
    gyro_body_rad_s: number[][];
    omega_d_body_rad_s: number[][];
    e_omega_norm_rad_s: number[];
    flip_angle_rad: number[];
    attitude_error_rad: number[];
    torque_cmd_body_nm: number[][];
    torque_applied_body_nm: number[][];
    thrust_cmd_n: number[];
    thrust_applied_n: number[];
    rotor_thrust_n: number[][];
    rotor_saturated: number[][];
    phase: number[];
  };
  phases: PhaseSpan[];
  metrics: Metrics;
  warnings: string[];
  internals?: RunInternals;
  excitation?: AxisExcitation[];
}

/** mean, sample standard deviation, min, max of one figure over the runs. */
export interface Stats {
  mean: number;
  std: number;
  min: number;
  max: number;
}

/** One controller's row of the bake-off (server/sim/src/bakeoff.rs). */
export interface BakeOffResult {
  controller: string;
  runs: number;
  rho_rad: Stats;
  rho_rms: Stats;
  theta_max_deg: Stats;
  altitude_lost_m: Stats;
  crashes: number;
  rho_change_pct: number;
}

/** POST /api/compare's answer; `kind` is always "simulation". */
export interface BakeOff {
  kind: string;
  maneuver: string;
  plant: string;
  seeds: number[];
  results: BakeOffResult[];
}

/** POST /api/compare's body. */
export interface CompareRequest {
  config: RunConfig;
  controllers: (string | JsonObject)[];
  runs: number;
  seed: number;
  plant?: string;
  sensors?: string;
}

export interface GainSpec {
  name: string;
  label: string;
  unit: string;
  len: number;
  min: number;
  max: number;
  /** The range excludes `min` (a value must be above it). */
  min_exclusive: boolean;
  /** Whole numbers only. */
  integer: boolean;
  default: number[];
  log_scale: boolean;
  doc: string;
  equation: string;
}

export interface ControllerInfo {
  kind: string;
  label: string;
  /** "aerobatic" or "regular". */
  role: string;
  equation: string;
  gains: GainSpec[];
  /** The controller's choice settings (`differentiator`, `axes`, `projection`). */
  options: Setting[];
}

// ---- GET /api/settings (server/sim/src/settings.rs, catalog.rs) ----

export interface SettingOption {
  value: string;
  label: string;
  doc: string;
}

/** One run setting as the simulator describes it, with its default for the vehicle asked about. */
export interface Setting {
  name: string;
  label: string;
  unit: string;
  type: 'real' | 'integer' | 'flag' | 'choice';
  doc: string;
  equation: string;
  /** Number of components (1 for a scalar, 3 per axis, 18 for a 3×6 matrix). */
  len: number;
  default: Json;
  /** `real`: `[]` scalar, `[n]` vector, `[rows, cols]` matrix. */
  shape?: number[];
  /** `real` and `integer`. */
  min?: number;
  max?: number;
  /** `real`: the range excludes `min`. */
  min_exclusive?: boolean;
  log_scale?: boolean;
  /** `choice`. */
  options?: SettingOption[];
}

export interface SettingsSection {
  /** The RunConfig member the settings live in. */
  key: 'plant' | 'sensors' | 'flight' | 'sim';
  label: string;
  settings: Setting[];
}

/** One kind `plant.actuator` takes, with its parameters. */
export interface ActuatorInfo {
  kind: string;
  label: string;
  doc: string;
  settings: Setting[];
}

/** POST /api/compare's limits. */
export interface CompareLimits {
  max_runs: number;
  max_controllers: number;
  max_simulated_s: number;
  plants: string[];
  sensors: string[];
}

export interface SettingsCatalog {
  sections: SettingsSection[];
  actuators: ActuatorInfo[];
  compare: CompareLimits;
}

export interface VehicleInfo {
  id: string;
  name: string;
  file: JsonObject;
  derived: {
    max_thrust_n: number;
    max_rotor_thrust_n: number;
    max_rotor_speed_rad_s: number;
    moment_arm_m: number;
    hover_thrust_n: number;
  };
}

export interface LibraryPreset {
  id: string;
  title: string;
  description: string;
  config: RunConfig;
}

export interface Preset {
  id: string;
  title: string;
  description: string;
  config: RunConfig;
  revision: number;
  created_at: string;
  updated_at: string;
  forked_from: { id: string; revision: number } | null;
  owner_token?: string;
}

export interface FeasibilityCheck {
  /** `angular_acceleration`, `gyro_range`, `ends_upright` or `altitude`. */
  check: string;
  segment: number | null;
  ok: boolean;
  value: number;
  limit: number;
  unit: string;
  message: string;
}

export interface FeasibilityReport {
  kind: string;
  feasible: boolean;
  checks: FeasibilityCheck[];
  duration_s: number;
  total_angle_rad: number;
  min_altitude_estimate_m: number;
}

export interface ProfileSegment {
  start_s: number;
  /** Ends of the acceleration, plateau and deceleration sections, s. */
  joints_s: Vec3;
  axis: Vec3;
  omega_max_rad_s: number;
  theta_g_rad: Vec3;
  peak_accel_rad_s2: [number, number];
  max_accel_rad_s2: number;
}

export interface ManeuverCheck {
  report: FeasibilityReport;
  profile: {
    t_s: number[];
    omega_d_rad_s: number[][];
    omega_d_dot_rad_s2: number[][];
    segments: ProfileSegment[];
  };
}

export interface ApiErrorBody {
  status: number;
  code: string;
  message: string;
  field?: string;
  value?: string;
  allowed?: string;
}

/** An exported preset file. */
export interface PresetFile {
  aerobat_preset: 1;
  title: string;
  description: string;
  config: RunConfig;
  forked_from: { id: string; revision: number } | null;
}
