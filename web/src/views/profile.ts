// Profile editing maths that is *not* physics: turning a handle drag into new
// maneuver numbers by scaling the server's own section durations. Within a
// section at fixed ω_max the angle is proportional to the section's duration
// (the server's profile is self-similar), so θ' = θ · τ'/τ, read off the
// server's `joints_s`. The server recomputes everything else.

import type { ProfileSegment, SubRotation, Vec3 } from '../api/types';

export type HandleKind = 'accel' | 'plateau-end' | 'decel' | 'height';

export interface Handle {
  segment: number;
  kind: HandleKind;
  /** Where it sits: time (s) and speed along the axis (rad/s). */
  t: number;
  w: number;
  label: string;
}

/** A segment's 3-vector (the schema says an array; the server sends three numbers). */
function vec3(v: number[]): Vec3 {
  return [v[0] ?? 0, v[1] ?? 0, v[2] ?? 0];
}

/** Absolute section ends of a server segment (joints may be sent relative to its start). */
export function absJoints(s: ProfileSegment): Vec3 {
  const j = vec3(s.joints_s);
  const relative = s.start_s > 0 && j[2] <= s.start_s + 1e-12;
  return relative ? [s.start_s + j[0], s.start_s + j[1], s.start_s + j[2]] : [j[0], j[1], j[2]];
}

export function handlesFor(segments: ProfileSegment[]): Handle[] {
  const out: Handle[] = [];
  segments.forEach((s, k) => {
    const [j0, j1, j2] = absJoints(s);
    const n = k + 1;
    out.push({ segment: k, kind: 'accel', t: j0, w: s.omega_max_rad_s, label: `sub-rotation ${n}: end of acceleration (θ_g1)` });
    out.push({ segment: k, kind: 'plateau-end', t: j1, w: s.omega_max_rad_s, label: `sub-rotation ${n}: end of plateau (θ_g2)` });
    out.push({ segment: k, kind: 'decel', t: j2, w: 0, label: `sub-rotation ${n}: end of deceleration (θ_g3)` });
    out.push({ segment: k, kind: 'height', t: (j0 + j1) / 2, w: s.omega_max_rad_s, label: `sub-rotation ${n}: plateau height ω_max` });
  });
  return out;
}

const MIN_SECTION_S = 0.005;

function round(x: number): number {
  return Number(x.toPrecision(6));
}

/**
 * The sub-rotation after dragging `kind` of server segment `s` (as it was
 * when the drag began) to time `t` / speed `w`.
 */
export function dragSegment(sub: SubRotation, s: ProfileSegment, kind: HandleKind, t: number, w: number): SubRotation {
  const [j0, j1, j2] = absJoints(s);
  const tau = [j0 - s.start_s, j1 - j0, j2 - j1];
  const th = vec3(s.theta_g_rad);
  const next: SubRotation = { ...sub, theta_g_rad: [...sub.theta_g_rad] as Vec3 };
  switch (kind) {
    case 'accel': {
      const t1 = Math.max(MIN_SECTION_S, t - s.start_s);
      next.theta_g_rad[0] = round((th[0] * t1) / (tau[0] || 1e-9));
      break;
    }
    case 'plateau-end': {
      const t2 = Math.max(0, t - j0);
      const perSecond = tau[1]! > 1e-9 ? th[1] / tau[1]! : s.omega_max_rad_s;
      next.theta_g_rad[1] = round(perSecond * t2);
      break;
    }
    case 'decel': {
      const t3 = Math.max(MIN_SECTION_S, t - j1);
      next.theta_g_rad[2] = round((th[2] * t3) / (tau[2] || 1e-9));
      break;
    }
    case 'height':
      next.omega_max_rad_s = round(Math.max(0.1, w));
      break;
  }
  return next;
}

/** |ω_d| from the three body components (for drawing handles on the speed curve). */
export function speedColumn(omega: number[][]): number[] {
  const [a = [], b = [], c = []] = omega;
  return a.map((x, i) => Math.hypot(x, b[i] ?? 0, c[i] ?? 0));
}

export const AXES: { id: string; label: string; v: Vec3 }[] = [
  { id: 'b1', label: 'b1 (roll)', v: [1, 0, 0] },
  { id: 'b2', label: 'b2 (pitch)', v: [0, 1, 0] },
  { id: 'b3', label: 'b3 (yaw)', v: [0, 0, 1] },
  { id: '45', label: '45° axis (b1 + b2)/√2', v: [Math.SQRT1_2, Math.SQRT1_2, 0] },
];

/** Which picker entry an axis is ('free' when none matches). */
export function axisId(v: Vec3): string {
  const n = Math.hypot(...v) || 1;
  const u = v.map((x) => x / n);
  for (const a of AXES) if (a.v.every((x, i) => Math.abs(x - (u[i] ?? 0)) < 1e-9)) return a.id;
  return 'free';
}
