// Contract with server/sim/src/run.rs `Telemetry::columns()`: every column the
// plots and the 3D view read exists, and the full-Run adapter yields them all.
import { describe, expect, it } from 'vitest';
import { PLOTS, palette, OKABE_ITO } from '../src/plots/defs';
import { fromFullRun } from '../src/plots/data';
import type { FullRun, Metrics } from '../src/api/types';
import { METRIC_ROWS } from '../src/views/results';
import { exportFile, parsePresetFile } from '../src/views/presets';
import { App } from '../src/app';

const SERVER_COLUMNS = [
  't_s', 'pos_n1_m', 'pos_n2_m', 'pos_n3_m', 'vel_n1_m_s', 'vel_n2_m_s', 'vel_n3_m_s', 'q0', 'q1', 'q2', 'q3',
  'omega_b1_rad_s', 'omega_b2_rad_s', 'omega_b3_rad_s', 'gyro_b1_rad_s', 'gyro_b2_rad_s', 'gyro_b3_rad_s',
  'omega_d_b1_rad_s', 'omega_d_b2_rad_s', 'omega_d_b3_rad_s', 'e_omega_norm_rad_s', 'flip_angle_rad', 'attitude_error_rad',
  'tau_cmd_b1_nm', 'tau_cmd_b2_nm', 'tau_cmd_b3_nm', 'tau_applied_b1_nm', 'tau_applied_b2_nm', 'tau_applied_b3_nm',
  'thrust_cmd_n', 'thrust_applied_n', 'rotor1_thrust_n', 'rotor2_thrust_n', 'rotor3_thrust_n', 'rotor4_thrust_n',
  'rotor1_saturated', 'rotor2_saturated', 'rotor3_saturated', 'rotor4_saturated', 'phase',
];

describe('telemetry contract', () => {
  it('plots read only server columns', () => {
    for (const p of PLOTS) for (const s of p.series) expect(SERVER_COLUMNS).toContain(s.col);
    expect(PLOTS.map((p) => p.id)).toEqual(['omega_b1', 'omega_b2', 'omega_b3', 'e_omega', 'theta', 'flip', 'altitude', 'torque', 'rotors']);
    expect(PLOTS.filter((p) => p.saturation)).toHaveLength(1);
  });
  it('every plot has a series drawn for ghosts and pins', () => {
    for (const p of PLOTS) expect(p.series.some((s) => s.overlay)).toBe(true);
  });
  it('the full Run adapter yields every server column', () => {
    const v = (n: number) => Array.from({ length: n }, () => [0]);
    const run = {
      schema_version: 1, kind: 'simulation', exit: 'completed', crash: null, telemetry_rate_hz: 500, phases: [], warnings: [], metrics: {} as Metrics,
      telemetry: {
        t_s: [0], pos_world_m: v(3), vel_world_m_s: v(3), q_world_from_body: v(4), omega_body_rad_s: v(3), gyro_body_rad_s: v(3),
        omega_d_body_rad_s: v(3), e_omega_norm_rad_s: [0], flip_angle_rad: [0], attitude_error_rad: [0], torque_cmd_body_nm: v(3),
        torque_applied_body_nm: v(3), thrust_cmd_n: [0], thrust_applied_n: [0], rotor_thrust_n: v(4), rotor_saturated: v(4), phase: [0],
      },
    } as FullRun;
    expect(Object.keys(fromFullRun(run).columns).sort()).toEqual([...SERVER_COLUMNS].sort());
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
