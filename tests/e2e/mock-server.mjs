// @ts-check
// A stand-in for `aerobat serve` speaking docs/API.md, for developing the UI
// and for running the e2e suite before the real server exists
// (`AEROBAT_BIN=mock`). Its "simulation" is a toy (first-order tracking of
// the reference, a crude altitude model) — it is a fixture, not physics.
//
//   node tests/e2e/mock-server.mjs serve --addr 127.0.0.1:8099 --web-dir web/dist

import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import crypto from 'node:crypto';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const require = createRequire(path.join(repo, 'web/package.json'));
/** @type {any} */
const { WebSocketServer } = require('ws');

const args = process.argv.slice(2);
const arg = (/** @type {string} */ k, /** @type {string} */ d) => {
  const i = args.indexOf(k);
  return i >= 0 && args[i + 1] ? args[i + 1] : d;
};
// Same flags as `aerobat serve`: --addr host:port (port 0: any free one), --web-dir.
const [host, portText] = arg('--addr', `127.0.0.1:${arg('--port', '8099')}`).split(':');
const port = Number(portText);
const webDir = path.resolve(arg('--web-dir', path.join(repo, 'web/dist')));

// ---- catalogue ----
const VEHICLES = {
  crazyflie2: { id: 'crazyflie2', name: 'Crazyflie 2.0', J: [1.657e-5, 1.666e-5, 2.926e-5], mass: 0.032, maxRotor: 0.147, tau: 0.05 },
  crazyflie1: { id: 'crazyflie1', name: 'Crazyflie 1.0', J: [1.395e-5, 1.436e-5, 2.173e-5], mass: 0.027, maxRotor: 0.13, tau: 0.05 },
};
/** @param {string} id */
function vehicle(id) {
  const v = /** @type {any} */ (VEHICLES)[id];
  if (!v) throw fieldErr('vehicle', JSON.stringify(id), 'one of ["crazyflie1", "crazyflie2"]');
  return v;
}
/** @param {any} v */
function catalog(v) {
  const J = v.J;
  const g = (/** @type {any} */ o) => ({ log_scale: true, doc: '', len: 3, ...o });
  return [
    {
      kind: 'linear', label: 'Linear aerobatic controller', role: 'aerobatic', equation: '(2.12)',
      gains: [
        g({ name: 'kp', label: 'K_P', unit: 'N*m*s/rad', min: 0, max: 1, default: J.map((/** @type {number} */ x) => 200 * x), doc: 'angular-velocity error gain' }),
        g({ name: 'ki', label: 'K_I', unit: 'kg*m^2', min: 0, max: 0.01, default: J.slice(), doc: 'filtered angular-acceleration error gain' }),
        g({ name: 'lambda', label: 'λ', unit: '1/s', len: 1, min: 0, max: 5000, default: [120], doc: 'pole of the filter λs/(s+λ); must be > 0' }),
      ],
    },
    {
      kind: 'regular', label: 'Regular-flight PIDs', role: 'regular', equation: '(2.10)-(2.11)',
      gains: [
        g({ name: 'att_kp', label: 'attitude k_p', unit: 'N*m/rad', min: 0, max: 10, default: J.map((/** @type {number} */ x) => x * 625) }),
        g({ name: 'att_kd', label: 'attitude k_d', unit: 'N*m*s/rad', min: 0, max: 10, default: J.map((/** @type {number} */ x) => x * 40) }),
        g({ name: 'att_ki', label: 'attitude k_i', unit: 'N*m/(rad*s)', min: 0, max: 10, default: J.map((/** @type {number} */ x) => x * 10) }),
        g({ name: 'z_kp', label: 'altitude k_p', unit: 'N/m', len: 1, min: 0, max: 1000, default: [0.8] }),
        g({ name: 'z_kd', label: 'altitude k_d', unit: 'N*s/m', len: 1, min: 0, max: 1000, default: [0.29] }),
        g({ name: 'z_ki', label: 'altitude k_i', unit: 'N/(m*s)', len: 1, min: 0, max: 1000, default: [0.1] }),
        g({ name: 'xy_kp', label: 'horizontal k_p', unit: 'rad/m', len: 1, min: 0, max: 10, default: [0.23], log_scale: false }),
        g({ name: 'xy_kd', label: 'horizontal k_d', unit: 'rad*s/m', len: 1, min: 0, max: 10, default: [0.28], log_scale: false }),
        g({ name: 'xy_ki', label: 'horizontal k_i', unit: 'rad/(m*s)', len: 1, min: 0, max: 10, default: [0.01], log_scale: false }),
      ],
    },
  ];
}

const library = fs
  .readdirSync(path.join(repo, 'assets/presets'))
  .filter((f) => f.endsWith('.json'))
  .sort()
  .map((f) => {
    const config = JSON.parse(fs.readFileSync(path.join(repo, 'assets/presets', f), 'utf8'));
    return { id: f.replace(/\.json$/, ''), title: config.title ?? f, description: config.description ?? '', config };
  });

// ---- errors ----
class ApiErr extends Error {
  /** @param {number} status @param {string} code @param {string} message @param {Record<string,string>} [extra] */
  constructor(status, code, message, extra = {}) {
    super(message);
    this.body = { status, code, message, ...extra };
  }
}
/** @param {string} field @param {unknown} value @param {string} allowed */
function fieldErr(field, value, allowed) {
  return new ApiErr(422, 'invalid_field', `${field}: ${value} is not allowed (allowed: ${allowed})`, { field, value: String(value), allowed });
}
/** @param {string} f @param {unknown} x @param {number} lo @param {number} hi @param {string} unit */
function range(f, x, lo, hi, unit, strictLo = false) {
  if (typeof x !== 'number' || !Number.isFinite(x) || x < lo || x > hi || (strictLo && x <= lo))
    throw fieldErr(f, x, `${strictLo ? '>' : ''}${lo} to ${hi}${unit ? ' ' + unit : ''}`);
}

/** Like the real server, request errors name the field inside the request (`config.…`, `patch.…`). */
function nestErr(/** @type {any} */ body, /** @type {string} */ prefix) {
  if (!body.field) return body;
  const field = `${prefix}.${body.field}`;
  return { ...body, field, message: body.message.replace(body.field, field) };
}

// ---- profile (fixture copy of (2.6)–(2.9)) ----
/** @param {any} m */
function plan(m) {
  if (!m || !Array.isArray(m.segments) || m.segments.length === 0) throw fieldErr('maneuver.segments', '[]', '1 to 32 sub-rotations');
  let start = 0;
  return m.segments.map((/** @type {any} */ s, /** @type {number} */ k) => {
    const p = `maneuver.segments[${k}]`;
    range(`${p}.omega_max_rad_s`, s.omega_max_rad_s, 0.1, 200, 'rad/s');
    s.theta_g_rad.forEach((/** @type {number} */ t, /** @type {number} */ i) => range(`${p}.theta_g_rad[${i}]`, t, 0, 62.8, 'rad', i !== 1));
    const n = Math.hypot(...s.axis);
    if (!(n > 1e-9)) throw fieldErr(`${p}.axis`, JSON.stringify(s.axis), 'a non-zero vector');
    const w = s.omega_max_rad_s;
    const th = s.theta_g_rad;
    const tau = [(2 * th[0]) / w, th[1] / w, (2 * th[2]) / w];
    const seg = { axis: s.axis.map((/** @type {number} */ x) => x / n), w, th, tau, start };
    start += tau[0] + tau[1] + tau[2];
    return seg;
  });
}
/** @param {any} seg @param {number} t */
function speed(seg, t) {
  const { w, th, tau } = seg;
  const s = t - seg.start;
  const tot = tau[0] + tau[1] + tau[2];
  if (s <= 0 || s >= tot) return [0, 0];
  const cub = (/** @type {number} */ x, /** @type {number} */ b) => {
    const a = (-0.75 * w) / (b * b * b);
    const d = x - b;
    return [(a / 3) * d * d * d - a * b * b * x + (a / 3) * b * b * b, a * d * d - a * b * b];
  };
  if (s <= tau[0]) return cub(s, th[0] / w);
  if (s <= tau[0] + tau[1]) return [w, 0];
  const [v, dv] = cub(tot - s, th[2] / w);
  return [v, -dv];
}
/** @param {any} segs @param {number} t */
function omegaD(segs, t) {
  for (const sg of segs) {
    const [v, dv] = speed(sg, t);
    if (v !== 0 || dv !== 0) return { w: sg.axis.map((/** @type {number} */ a) => a * v), dw: sg.axis.map((/** @type {number} */ a) => a * dv) };
  }
  return { w: [0, 0, 0], dw: [0, 0, 0] };
}

/** @param {any} body */
function check(body) {
  const v = vehicle(typeof body.vehicle === 'string' ? body.vehicle : body.vehicle?.id);
  const segs = plan(body.maneuver);
  const n = Math.min(2000, Math.max(10, body.samples ?? 400));
  const last = segs[segs.length - 1];
  const dur = last.start + last.tau[0] + last.tau[1] + last.tau[2];
  const t_s = [], w = [[], [], []], dw = [[], [], []];
  for (let i = 0; i < n; i++) {
    const t = (dur * i) / (n - 1);
    t_s.push(t);
    const o = omegaD(segs, t);
    for (let k = 0; k < 3; k++) {
      /** @type {number[]} */ (w[k]).push(o.w[k]);
      /** @type {number[]} */ (dw[k]).push(o.dw[k]);
    }
  }
  const maxAcc = (v.maxRotor / 2) * 0.046 * 2 / v.J[0];
  const checks = [];
  const segments = segs.map((/** @type {any} */ s, /** @type {number} */ k) => {
    const peak = [(0.75 * s.w * s.w) / s.th[0], (0.75 * s.w * s.w) / s.th[2]];
    checks.push({ check: 'angular_acceleration', segment: k, ok: Math.max(...peak) <= maxAcc, value: Math.max(...peak), limit: maxAcc, unit: 'rad/s^2', message: `peak ${Math.max(...peak).toFixed(0)} rad/s² vs ${maxAcc.toFixed(0)} rad/s² available (estimate)` });
    checks.push({ check: 'gyro_range', segment: k, ok: s.w <= 34.9, value: s.w, limit: 34.9, unit: 'rad/s', message: `ω_max ${s.w} rad/s vs gyro range 34.9 rad/s` });
    return {
      start_s: s.start,
      joints_s: [s.start + s.tau[0], s.start + s.tau[0] + s.tau[1], s.start + s.tau[0] + s.tau[1] + s.tau[2]],
      axis: s.axis, omega_max_rad_s: s.w, theta_g_rad: s.th, peak_accel_rad_s2: peak, max_accel_rad_s2: maxAcc,
    };
  });
  const alt0 = body.flight?.start_altitude_m ?? 2;
  const drop = 0.5 * 4.9 * dur * dur;
  checks.push({ check: 'altitude', segment: null, ok: alt0 - drop > 0, value: alt0 - drop, limit: 0, unit: 'm', message: `estimated lowest altitude ${(alt0 - drop).toFixed(2)} m` });
  const total = segs.reduce((/** @type {number} */ a, /** @type {any} */ s) => a + s.th[0] + s.th[1] + s.th[2], 0);
  return {
    report: { kind: 'estimate', feasible: checks.every((c) => c.ok), checks, duration_s: dur, total_angle_rad: total, min_altitude_estimate_m: alt0 - drop },
    profile: { t_s, omega_d_rad_s: w, omega_d_dot_rad_s2: dw, segments },
  };
}

// ---- toy simulation ----
/** @param {any} c @param {number} maxPoints */
function simulate(c, maxPoints) {
  if (!c || typeof c !== 'object') throw new ApiErr(400, 'bad_request', 'config missing');
  const v = vehicle(typeof c.vehicle === 'string' ? c.vehicle : c.vehicle?.id);
  const cat = catalog(v);
  const lin = c.controller ?? {};
  const kp = lin.kp ?? cat[0].gains[0].default;
  const ki = lin.ki ?? cat[0].gains[1].default;
  const lambda = lin.lambda ?? 120;
  kp.forEach((/** @type {number} */ x, /** @type {number} */ i) => range(`controller.kp[${i}]`, x, 0, 1, 'N*m*s/rad'));
  ki.forEach((/** @type {number} */ x, /** @type {number} */ i) => range(`controller.ki[${i}]`, x, 0, 0.01, 'kg*m^2'));
  range('controller.lambda', lambda, 0, 5000, '1/s', true);
  const f = { start_altitude_m: 2, hover_s: 0.2, climb_s: 0.3, dr1_s: 0.15, settle_s: 2, consecutive: 1, ...(c.flight ?? {}) };
  range('flight.start_altitude_m', f.start_altitude_m, 0.05, 1000, 'm');
  range('flight.settle_s', f.settle_s, 0, 60, 's');
  const segs = plan(c.maneuver);
  const last = segs[segs.length - 1];
  const mdur = last.start + last.tau[0] + last.tau[1] + last.tau[2];
  const t1 = f.hover_s, t2 = t1 + f.climb_s, t3 = t2 + mdur, t4 = t3 + f.dr1_s, t5 = t4 + f.settle_s;
  const dt = 0.002;
  const n = Math.floor(t5 / dt) + 1;
  /** @type {Record<string, number[]>} */
  const col = {};
  const names = ['t_s', 'pos_n1_m', 'pos_n2_m', 'pos_n3_m', 'vel_n1_m_s', 'vel_n2_m_s', 'vel_n3_m_s', 'q0', 'q1', 'q2', 'q3',
    'omega_b1_rad_s', 'omega_b2_rad_s', 'omega_b3_rad_s', 'gyro_b1_rad_s', 'gyro_b2_rad_s', 'gyro_b3_rad_s',
    'omega_d_b1_rad_s', 'omega_d_b2_rad_s', 'omega_d_b3_rad_s', 'e_omega_norm_rad_s', 'flip_angle_rad', 'attitude_error_rad',
    'tau_cmd_b1_nm', 'tau_cmd_b2_nm', 'tau_cmd_b3_nm', 'tau_applied_b1_nm', 'tau_applied_b2_nm', 'tau_applied_b3_nm',
    'thrust_cmd_n', 'thrust_applied_n', 'rotor1_thrust_n', 'rotor2_thrust_n', 'rotor3_thrust_n', 'rotor4_thrust_n',
    'rotor1_saturated', 'rotor2_saturated', 'rotor3_saturated', 'rotor4_saturated', 'phase'];
  for (const k of names) col[k] = [];
  let w = [0, 0, 0], q = [1, 0, 0, 0], z = f.start_altitude_m, vz = 0, flip = 0, tauApp = [0, 0, 0];
  let rho = 0, rho2 = 0, emax = 0, thmax = 0, minAlt = z, crashed = false, crash = null;
  const hoverT = v.mass * 9.8;
  const kpRatio = kp.map((/** @type {number} */ x, /** @type {number} */ i) => Math.max(1e-6, x) / (200 * v.J[i]));
  const kiRatio = ki.map((/** @type {number} */ x, /** @type {number} */ i) => Math.max(1e-9, x) / v.J[i]);
  let altStart = z;
  for (let i = 0; i < n; i++) {
    const t = i * dt;
    const phase = t < t1 ? 0 : t < t2 ? 1 : t < t3 ? 2 : t < t4 ? 3 : 4;
    const ref = phase === 2 ? omegaD(segs, t - t2) : { w: [0, 0, 0], dw: [0, 0, 0] };
    const tc = (k) => 0.012 / Math.sqrt(/** @type {number} */ (kpRatio[k])) / (0.6 + 0.4 * Math.min(3, /** @type {number} */ (kiRatio[k]))) * (1 + 30 / lambda);
    const cmd = [0, 1, 2].map((k) => v.J[k] * ((ref.w[k] - w[k]) / tc(k) + ref.dw[k]));
    for (let k = 0; k < 3; k++) {
      tauApp[k] += (dt / v.tau) * ((cmd[k] ?? 0) - (tauApp[k] ?? 0));
      w[k] += (dt * (tauApp[k] ?? 0)) / v.J[k];
      if (phase === 4 || phase < 2) w[k] *= 0.97;
    }
    const e = Math.hypot(w[0] - ref.w[0], w[1] - ref.w[1], w[2] - ref.w[2]);
    if (phase === 2 || phase === 3) {
      rho += e * dt;
      rho2 += e * e * dt;
      emax = Math.max(emax, e);
      thmax = Math.max(thmax, rho * 0.6);
    }
    const ax = segs[0].axis;
    flip += dt * (w[0] * ax[0] + w[1] * ax[1] + w[2] * ax[2]);
    const [a, b, cc, d] = q;
    const [p, qq, r] = w;
    const dq = [0.5 * (-b * p - cc * qq - d * r), 0.5 * (a * p + cc * r - d * qq), 0.5 * (a * qq - b * r + d * p), 0.5 * (a * r + b * qq - cc * p)];
    q = q.map((x, k) => x + dt * (dq[k] ?? 0));
    const qn = Math.hypot(...q);
    q = q.map((x) => x / qn);
    const accz = phase === 1 ? 6 : phase === 2 || phase === 3 ? -6.5 : phase === 4 ? Math.max(-9.8, Math.min(15, 25 * (f.start_altitude_m - z) - 8 * vz)) : 0;
    if (phase === 2 && t - dt < t2) altStart = z;
    vz += accz * dt;
    z += vz * dt;
    minAlt = Math.min(minAlt, z);
    if (z < 0 && !crashed) {
      crashed = true;
      crash = { t_s: t, pos_world_m: [0, 0, 0], vertical_speed_m_s: vz, phase: ['hover', 'climb', 'maneuver', 'dr1', 'dr2'][phase], maneuver_index: 0 };
    }
    const T = phase === 1 ? 0.95 * 4 * v.maxRotor : phase === 2 || phase === 3 ? 2 * v.maxRotor : hoverT;
    const rot = [1, 2, 3, 4].map((k) => T / 4 + (k % 2 ? 1 : -1) * (tauApp[0] ?? 0) * 8 + (k < 3 ? 1 : -1) * (tauApp[1] ?? 0) * 8);
    const vals = [t, 0, 0, z, 0, 0, vz, ...q, ...w, ...w, ...ref.w, e, flip, rho * 0.6, ...cmd, ...tauApp, T, T,
      ...rot.map((x) => Math.max(0, Math.min(v.maxRotor, x))), ...rot.map((x) => (x > v.maxRotor || x < 0 ? 1 : 0)), phase];
    names.forEach((k, j) => /** @type {number[]} */ (col[k]).push(vals[j] ?? 0));
    if (crashed) break;
  }
  // decimate to maxPoints
  const len = col.t_s.length;
  if (len > maxPoints) {
    const idx = Array.from({ length: maxPoints }, (_, i) => Math.round((i * (len - 1)) / (maxPoints - 1)));
    for (const k of names) col[k] = idx.map((i) => /** @type {number[]} */ (col[k])[i] ?? 0);
  }
  const phases = [
    { phase: 'hover', maneuver_index: 0, start_s: 0, end_s: t1 },
    { phase: 'climb', maneuver_index: 0, start_s: t1, end_s: t2 },
    { phase: 'maneuver', maneuver_index: 0, start_s: t2, end_s: t3 },
    { phase: 'dr1', maneuver_index: 0, start_s: t3, end_s: t4 },
    { phase: 'dr2', maneuver_index: 0, start_s: t4, end_s: t5 },
  ].filter((p) => p.start_s < (col.t_s[col.t_s.length - 1] ?? 0));
  const lost = altStart - minAlt;
  const mm = { index: 0, t0_s: t2, tf_s: t4, rho_rad: rho, rho_discrete_rad: rho, rho_rms: Math.sqrt(rho2), e_omega_max_rad_s: emax, theta_max_rad: thmax, altitude_lost_m: lost, min_altitude_m: minAlt, settle_time_s: crashed ? null : 0.8 };
  return {
    kind: 'simulation', exit: crashed ? 'crashed' : 'completed', crash,
    metrics: { kind: 'simulation', maneuvers: [mm], rho_rad: rho, rho_rms: Math.sqrt(rho2), rho_discrete_rad: rho, theta_max_rad: thmax, e_omega_max_rad_s: emax, altitude_lost_m: lost, min_altitude_m: minAlt, crashed, motor_saturated_s: [0, 0, 0, 0], duration_s: col.t_s[col.t_s.length - 1] ?? 0 },
    phases, warnings: [], columns: col,
  };
}

/** @param {any} r */
function toFullRun(r) {
  const c = r.columns;
  const pick = (/** @type {string[]} */ ks) => ks.map((k) => c[k]);
  return {
    schema_version: 1, kind: r.kind, exit: r.exit, crash: r.crash, telemetry_rate_hz: 500, phases: r.phases, metrics: r.metrics, warnings: r.warnings,
    telemetry: {
      t_s: c.t_s, pos_world_m: pick(['pos_n1_m', 'pos_n2_m', 'pos_n3_m']), vel_world_m_s: pick(['vel_n1_m_s', 'vel_n2_m_s', 'vel_n3_m_s']),
      q_world_from_body: pick(['q0', 'q1', 'q2', 'q3']), omega_body_rad_s: pick(['omega_b1_rad_s', 'omega_b2_rad_s', 'omega_b3_rad_s']),
      gyro_body_rad_s: pick(['gyro_b1_rad_s', 'gyro_b2_rad_s', 'gyro_b3_rad_s']), omega_d_body_rad_s: pick(['omega_d_b1_rad_s', 'omega_d_b2_rad_s', 'omega_d_b3_rad_s']),
      e_omega_norm_rad_s: c.e_omega_norm_rad_s, flip_angle_rad: c.flip_angle_rad, attitude_error_rad: c.attitude_error_rad,
      torque_cmd_body_nm: pick(['tau_cmd_b1_nm', 'tau_cmd_b2_nm', 'tau_cmd_b3_nm']), torque_applied_body_nm: pick(['tau_applied_b1_nm', 'tau_applied_b2_nm', 'tau_applied_b3_nm']),
      thrust_cmd_n: c.thrust_cmd_n, thrust_applied_n: c.thrust_applied_n, rotor_thrust_n: pick(['rotor1_thrust_n', 'rotor2_thrust_n', 'rotor3_thrust_n', 'rotor4_thrust_n']),
      rotor_saturated: pick(['rotor1_saturated', 'rotor2_saturated', 'rotor3_saturated', 'rotor4_saturated']), phase: c.phase,
    },
  };
}

/** @param {any} target @param {any} patch */
function mergePatch(target, patch) {
  if (patch === null || typeof patch !== 'object' || Array.isArray(patch)) return patch;
  const out = target && typeof target === 'object' && !Array.isArray(target) ? { ...target } : {};
  for (const [k, v] of Object.entries(patch)) {
    if (v === null) delete out[k];
    else out[k] = mergePatch(out[k], v);
  }
  return out;
}

// ---- presets ----
/** @type {Map<string, any>} */
const presets = new Map();
const newId = () => crypto.randomBytes(8).toString('base64url').slice(0, 11);
/** @param {any} b @param {any} [forked] */
function createPreset(b, forked = null) {
  if (!b || typeof b.title !== 'string' || !b.config) throw new ApiErr(422, 'invalid_field', 'title: required', { field: 'title' });
  simulate(b.config, 10); // validates
  const now = new Date().toISOString();
  const p = { id: newId(), title: b.title, description: b.description ?? '', config: b.config, revision: 1, created_at: now, updated_at: now, forked_from: forked };
  presets.set(p.id, p);
  return { ...p, owner_token: crypto.randomBytes(16).toString('hex') };
}

// ---- certificate (a toy: "certified" iff every K_P ≥ 1e-4, exponential curves; not Proposition 2.5) ----
/** @param {any} b */
function toyCertify(b) {
  const c = b.config ?? {};
  const ctl = c.controller ?? { kind: 'linear' };
  const base = { kind: 'bound', controller: ctl.kind ?? 'linear', e_omega0_rad_s: b.e0_rad_s ?? 1, theta0_rad: b.theta0_rad ?? 0, segments: [], worst_segment: 0, overshoot: null, decay_rate_per_s: null, rho_bound_rad: null, attitude_bound_rad: null, binding_block: null, margin: null, envelope: null };
  const t0 = (c.flight?.hover_s ?? 0.2) + (c.flight?.climb_s ?? 0.3);
  if ((ctl.kind ?? 'linear') !== 'linear') return { ...base, method: null, certified: null, reason: 'no certificate for this controller (mock)', maneuver_start_s: t0, horizon_s: 1 };
  const kp = Array.isArray(ctl.kp) ? ctl.kp : [0.003, 0.003, 0.005];
  const ok = kp.every((/** @type {number} */ k) => k >= 1e-4);
  const out = { ...base, method: 'proposition_2_5', certified: ok, maneuver_start_s: t0, horizon_s: 1 };
  if (!ok) return { ...out, binding_block: 'coupling', margin: -1e-3 };
  const e0 = out.e_omega0_rad_s;
  const t = Array.from({ length: 50 }, (_, i) => t0 + i / 49);
  return { ...out, decay_rate_per_s: 10, overshoot: 1.3, rho_bound_rad: 0.13 * e0, attitude_bound_rad: out.theta0_rad + 0.13 * e0,
    envelope: { label: 'bound (Prop. 2.5)', t_s: t, e_omega_bound_rad_s: t.map((x) => 1.3 * e0 * Math.exp(-10 * (x - t0))), attitude_bound_rad: t.map((x) => out.theta0_rad + 0.13 * e0 * (1 - Math.exp(-10 * (x - t0)))) } };
}

// ---- HTTP ----
/** @param {http.ServerResponse} res @param {number} status @param {unknown} body */
function send(res, status, body) {
  const text = JSON.stringify(body);
  res.writeHead(status, { 'content-type': 'application/json' });
  res.end(text);
}
/** @param {http.IncomingMessage} req */
async function readJson(req) {
  const chunks = [];
  for await (const c of req) chunks.push(c);
  const s = Buffer.concat(chunks).toString('utf8');
  try {
    return s ? JSON.parse(s) : {};
  } catch (e) {
    throw new ApiErr(400, 'bad_json', `malformed JSON: ${e}`);
  }
}
const MIME = { '.js': 'text/javascript', '.css': 'text/css', '.html': 'text/html', '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png' };

const server = http.createServer(async (req, res) => {
  const url = new URL(req.url ?? '/', 'http://x');
  const p = url.pathname;
  try {
    if (p === '/healthz') return send(res, 200, { status: 'ok', version: 'mock', database: 'memory' });
    if (p === '/api/vehicles')
      return send(res, 200, Object.values(VEHICLES).map((v) => ({ id: v.id, name: v.name, file: { id: v.id, name: v.name, motor_time_constant: { value: v.tau, unit: 's', source: 'mock' } }, derived: { max_thrust_n: 4 * v.maxRotor, max_rotor_thrust_n: v.maxRotor, max_rotor_speed_rad_s: 2500, moment_arm_m: 0.033, hover_thrust_n: v.mass * 9.8 } })));
    if (p === '/api/presets/library') return send(res, 200, library);
    // The fixture server has no renderer: thumbnails answer 503 like a server without a GPU driver.
    if (/^\/api\/presets\/[^/]+\/thumbnail\.png$/.test(p)) return send(res, 503, { error: { status: 503, code: 'unavailable', message: 'no GPU adapter (fixture server)' } });
    if (p === '/api/controllers') return send(res, 200, catalog(vehicle(url.searchParams.get('vehicle') ?? 'crazyflie2')));
    if (p === '/api/maneuvers/check' && req.method === 'POST') return send(res, 200, check(await readJson(req)));
    if (p === '/api/simulate' && req.method === 'POST') {
      const b = await readJson(req);
      try {
        return send(res, 200, toFullRun(simulate(b.config, b.max_points ?? 5000)));
      } catch (e) {
        if (e instanceof ApiErr) e.body = nestErr(e.body, 'config');
        throw e;
      }
    }
    if (p === '/api/certify' && req.method === 'POST') return send(res, 200, toyCertify(await readJson(req)));
    if (p === '/api/presets' && req.method === 'POST') return send(res, 201, createPreset(await readJson(req)));
    if (p === '/api/presets/import' && req.method === 'POST') return send(res, 201, createPreset(await readJson(req)));
    if (p === '/api/presets' && req.method === 'GET') {
      const q = (url.searchParams.get('q') ?? '').toLowerCase();
      const items = [...presets.values()].filter((x) => x.title.toLowerCase().includes(q)).map(({ config: _c, ...rest }) => rest);
      return send(res, 200, { items, total: items.length });
    }
    let m = /^\/api\/presets\/([^/]+)$/.exec(p);
    if (m && req.method === 'GET') {
      const x = presets.get(m[1] ?? '');
      if (!x) throw new ApiErr(404, 'not_found', `no preset ${m[1]}`);
      return send(res, 200, x);
    }
    m = /^\/api\/presets\/([^/]+)\/fork$/.exec(p);
    if (m && req.method === 'POST') {
      const x = presets.get(m[1] ?? '');
      if (!x) throw new ApiErr(404, 'not_found', `no preset ${m[1]}`);
      const b = await readJson(req);
      return send(res, 201, createPreset({ title: b.title ?? x.title, description: x.description, config: x.config }, { id: x.id, revision: x.revision }));
    }
    if (p.startsWith('/api/')) throw new ApiErr(404, 'not_found', `no route ${p}`);
    // static + SPA fallback
    let file = path.join(webDir, path.normalize(p).replace(/^(\.\.[/\\])+/, ''));
    if (!file.startsWith(webDir) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) file = path.join(webDir, 'index.html');
    if (!fs.existsSync(file)) return send(res, 404, { error: { status: 404, code: 'no_web', message: 'no web bundle' } });
    res.writeHead(200, { 'content-type': /** @type {any} */ (MIME)[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  } catch (e) {
    if (e instanceof ApiErr) return send(res, e.body.status, { error: e.body });
    send(res, 500, { error: { status: 500, code: 'internal', message: String(e) } });
  }
});

const wss = new WebSocketServer({ noServer: true });
server.on('upgrade', (req, socket, head) => {
  if (!req.url?.startsWith('/api/live')) return socket.destroy();
  wss.handleUpgrade(req, socket, head, (/** @type {any} */ ws) => {
    /** @type {any} */
    let config = null;
    ws.on('message', (/** @type {Buffer} */ data) => {
      /** @type {any} */
      let m;
      try {
        m = JSON.parse(data.toString());
      } catch {
        return ws.send(JSON.stringify({ v: 1, type: 'error', id: null, error: { status: 400, code: 'bad_json', message: 'malformed JSON' } }));
      }
      if (m.type === 'ping') return ws.send(JSON.stringify({ v: 1, type: 'pong', id: m.id }));
      const next = m.type === 'config' ? m.config : mergePatch(config, m.patch);
      const t0 = performance.now();
      try {
        const run = simulate(next, m.max_points ?? 2000);
        config = next;
        ws.send(JSON.stringify({ v: 1, type: 'result', id: m.id, elapsed_ms: performance.now() - t0, run }));
      } catch (e) {
        const body = e instanceof ApiErr ? nestErr(e.body, m.type) : { status: 500, code: 'internal', message: String(e) };
        ws.send(JSON.stringify({ v: 1, type: 'error', id: m.id, error: body }));
      }
    });
  });
});

server.listen(port, host, () => {
  const a = /** @type {import('node:net').AddressInfo} */ (server.address());
  console.log(`aerobat serve: listening on http://${a.address}:${a.port}`);
});
