// Contract with the server's OpenAPI document, through the types generated
// from it (src/api/generated/openapi.ts, `npm run gen:api`; `npm run check:api`
// fails when they are stale): the plots read only columns the full-Run adapter
// makes from a generated `Telemetry`, the adapter reads every telemetry field,
// and the hand-written shapes that remain agree with the generated ones. The
// type-level checks fail `npm run typecheck` when a field the web uses
// disappears from (or changes type in) the document.
import { describe, expect, it } from 'vitest';
import { PLOTS, palette, OKABE_ITO } from '../src/plots/defs';
import { fromFullRun } from '../src/plots/data';
import type { CompactRun, FullRun, Metrics, RunConfig, SubRotation, Telemetry } from '../src/api/types';
import type { components } from '../src/api/generated/openapi';
import { METRIC_ROWS } from '../src/views/results';
import { exportFile, parsePresetFile } from '../src/views/presets';
import { App } from '../src/app';

type Schemas = components['schemas'];

/** `true` when every `A` is a `B`; a check typed `true` then fails to compile otherwise. */
type Assignable<A, B> = [A] extends [B] ? true : false;
/** `true` when `K` are all keys of `T`. */
type KeysOf<K extends PropertyKey, T> = [Exclude<K, keyof T>] extends [never] ? true : false;

// The shapes derived from generated ones (api/types.ts) against them.
const typeChecks: [
  // The editor's RunConfig has exactly the server's RunConfig's members ...
  KeysOf<keyof RunConfig, Schemas['RunConfig']>,
  KeysOf<keyof Schemas['RunConfig'], RunConfig>,
  // ... and its sub-rotations are the generated ones (3-tuples).
  Assignable<SubRotation['axis'], [number, number, number]>,
  Assignable<SubRotation['theta_g_rad'], [number, number, number]>,
  // The live socket's run shares the Run's fields, with the generated types.
  Assignable<Omit<CompactRun, 'columns' | 'samples' | 'samples_full'>, Pick<FullRun, Exclude<keyof CompactRun, 'columns' | 'samples' | 'samples_full'>>>,
] = [true, true, true, true, true];

/** Every generated telemetry field, once: adding or removing one in the document fails to compile. */
const TELEMETRY_FIELDS: { [K in keyof Telemetry]-?: true } = {
  t_s: true, pos_world_m: true, vel_world_m_s: true, q_world_from_body: true, omega_body_rad_s: true, gyro_body_rad_s: true,
  omega_d_body_rad_s: true, e_omega_norm_rad_s: true, flip_angle_rad: true, attitude_error_rad: true, torque_cmd_body_nm: true,
  torque_applied_body_nm: true, thrust_cmd_n: true, thrust_applied_n: true, rotor_thrust_n: true, rotor_saturated: true, phase: true,
};

/** Widths of the vector fields (3 axes, a quaternion, 4 rotors); scalars are series. */
const WIDTH: Partial<Record<keyof Telemetry, number>> = {
  pos_world_m: 3, vel_world_m_s: 3, q_world_from_body: 4, omega_body_rad_s: 3, gyro_body_rad_s: 3, omega_d_body_rad_s: 3,
  torque_cmd_body_nm: 3, torque_applied_body_nm: 3, rotor_thrust_n: 4, rotor_saturated: 4,
};

/** A generated-typed Telemetry whose field `k` (component `i`) holds the marker `code(k, i)`. */
function markedTelemetry(): { telemetry: Telemetry; code: (k: keyof Telemetry, i: number) => number } {
  const keys = Object.keys(TELEMETRY_FIELDS) as (keyof Telemetry)[];
  const code = (k: keyof Telemetry, i: number) => 1000 * (keys.indexOf(k) + 1) + i;
  const series = (k: keyof Telemetry): number[] => [code(k, 0)];
  const vector = (k: keyof Telemetry): number[][] => Array.from({ length: WIDTH[k] ?? 0 }, (_, i) => [code(k, i)]);
  const telemetry: Telemetry = {
    t_s: series('t_s'), pos_world_m: vector('pos_world_m'), vel_world_m_s: vector('vel_world_m_s'),
    q_world_from_body: vector('q_world_from_body'), omega_body_rad_s: vector('omega_body_rad_s'), gyro_body_rad_s: vector('gyro_body_rad_s'),
    omega_d_body_rad_s: vector('omega_d_body_rad_s'), e_omega_norm_rad_s: series('e_omega_norm_rad_s'), flip_angle_rad: series('flip_angle_rad'),
    attitude_error_rad: series('attitude_error_rad'), torque_cmd_body_nm: vector('torque_cmd_body_nm'),
    torque_applied_body_nm: vector('torque_applied_body_nm'), thrust_cmd_n: series('thrust_cmd_n'), thrust_applied_n: series('thrust_applied_n'),
    rotor_thrust_n: vector('rotor_thrust_n'), rotor_saturated: vector('rotor_saturated'), phase: series('phase'),
  };
  return { telemetry, code };
}

function fullRun(telemetry: Telemetry): FullRun {
  const metrics = {} as Metrics;
  return { schema_version: 1, kind: 'simulation', exit: 'completed', crash: null, telemetry_rate_hz: 500, phases: [], warnings: [], metrics, telemetry };
}

describe('telemetry contract (generated Telemetry)', () => {
  it('type-level checks hold', () => {
    expect(typeChecks.every(Boolean)).toBe(true);
  });
  it('plots read only columns the adapter makes from the generated telemetry', () => {
    const cols = Object.keys(fromFullRun(fullRun(markedTelemetry().telemetry)).columns);
    for (const p of PLOTS) for (const s of p.series) expect(cols).toContain(s.col);
    expect(PLOTS.map((p) => p.id)).toEqual(['omega_b1', 'omega_b2', 'omega_b3', 'e_omega', 'theta', 'flip', 'altitude', 'torque', 'rotors']);
    expect(PLOTS.filter((p) => p.saturation)).toHaveLength(1);
  });
  it('every plot has a series drawn for ghosts and pins', () => {
    for (const p of PLOTS) expect(p.series.some((s) => s.overlay)).toBe(true);
  });
  it('the full Run adapter carries every component of every generated telemetry field into a column', () => {
    const { telemetry, code } = markedTelemetry();
    const columns = fromFullRun(fullRun(telemetry)).columns;
    const carried = new Set(Object.values(columns).flatMap((c) => Array.from(c)));
    for (const k of Object.keys(TELEMETRY_FIELDS) as (keyof Telemetry)[]) {
      for (let i = 0; i < (WIDTH[k] ?? 1); i++) expect(carried, `${k}[${i}]`).toContain(code(k, i));
    }
    const components = (Object.keys(TELEMETRY_FIELDS) as (keyof Telemetry)[]).reduce((n, k) => n + (WIDTH[k] ?? 1), 0);
    expect(Object.keys(columns)).toHaveLength(components);
  });
  it('metrics rows cover the issue’s list (ρ, RMS ρ, Θ max, altitude lost, crash)', () => {
    const keys = METRIC_ROWS.map((r) => r.key);
    for (const k of ['rho', 'rho_rms', 'theta_max', 'alt_lost', 'crash']) expect(keys).toContain(k);
  });
  it('uses Okabe–Ito colours for the axes in both themes', () => {
    const ok = Object.values(OKABE_ITO);
    for (const dark of [false, true]) {
      const p = palette(dark);
      for (const c of [p.b1, p.b2, p.b3, p.r1, p.r3, p.r4]) expect(ok).toContain(c);
    }
  });
});

describe('export / import round trip', () => {
  it('exports the current config with provenance and parses it back', () => {
    const config = { schema_version: 2, vehicle: 'crazyflie2', seed: 3, maneuver: { name: 'x', segments: [] } };
    const app = new App(config, false);
    app.preset = { id: 'abc', revision: 2, title: 'T', description: 'D' };
    const f = exportFile(app);
    expect(f).toMatchObject({ aerobat_preset: 1, title: 'T', description: 'D', forked_from: { id: 'abc', revision: 2 } });
    expect(parsePresetFile(JSON.stringify(f)).config).toEqual(config);
  });
});
