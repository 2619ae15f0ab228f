//! The vehicle at a pose: the quadrotor mesh, per-rotor thrust arrows and
//! body axes, and the arrow mesh they are drawn with.

use aerobat_sim::Run;

use super::SceneBuilder;
use super::telemetry::Pose;
use crate::color::{Rgba, srgb8};
use crate::math::{V3, v3};

/// Rotor hub positions in the body frame B (b1 forward, b2 left), m, in the
/// order of `Telemetry::rotor_thrust_n`: Crazyflie firmware numbering, M1
/// front-right, M2 rear-right, M3 rear-left, M4 front-left; arm 0.046 m at ±45°.
pub const ROTOR_POSITIONS_BODY_M: [[f64; 3]; 4] = [
    [0.032_526_911, -0.032_526_911, 0.0],
    [-0.032_526_911, -0.032_526_911, 0.0],
    [-0.032_526_911, 0.032_526_911, 0.0],
    [0.032_526_911, 0.032_526_911, 0.0],
];

/// Tip-to-tip size of the drawn vehicle at scale 1, m (Crazyflie 2.0).
pub(super) const VEHICLE_SPAN_M: f64 = 0.14;

/// Sizes and colour of an arrow (m, linear RGBA).
#[derive(Debug, Clone, Copy)]
struct ArrowStyle {
    shaft_r: f64,
    head_r: f64,
    head_len: f64,
    color: Rgba,
}

impl SceneBuilder {
    /// The quadrotor mesh at `pose`, `scale` times its real size.
    pub(super) fn vehicle(&mut self, pose: &Pose, scale: f64) {
        let tris = std::mem::take(&mut self.quad.tris);
        for t in &tris {
            let p = t.p.map(|v| pose.pos + pose.q.rotate(v * scale));
            let c = self.quad_part_colors[t.part];
            // Every part of the vehicle mesh is closed and wound outwards.
            self.push_closed_tri(p, pose.q.rotate(t.n), c);
        }
        self.quad.tris = tris;
    }

    /// An arrow from `from` along unit `dir`, `len` long (head included).
    fn arrow(&mut self, from: V3, dir: V3, len: f64, style: ArrowStyle) {
        let ArrowStyle {
            shaft_r,
            head_r,
            head_len,
            color: c,
        } = style;
        let head_len = head_len.min(0.6 * len);
        let shaft_len = len - head_len;
        let x = dir.any_perpendicular();
        let y = dir.cross(x);
        let shaft = self.arrow.part("shaft");
        let tris = std::mem::take(&mut self.arrow.tris);
        for t in &tris {
            let (r, l, z0) = if Some(t.part) == shaft {
                (shaft_r, shaft_len, 0.0)
            } else {
                (head_r, head_len, shaft_len)
            };
            let map = |v: V3| from + x * (v.x * r) + y * (v.y * r) + dir * (z0 + v.z * l);
            let n = (x * t.n.x * l + y * t.n.y * l + dir * t.n.z * r).normalized_or(dir);
            // The head (a cone with its base) is closed; the shaft is open.
            if Some(t.part) == shaft {
                self.push_tri(t.p.map(map), n, c);
            } else {
                self.push_closed_tri(t.p.map(map), n, c);
            }
        }
        self.arrow.tris = tris;
    }

    /// A cylinder from `from` along unit `dir`, `len` long.
    pub(super) fn arrow_shaft(&mut self, from: V3, dir: V3, len: f64, r: f64, c: Rgba) {
        let x = dir.any_perpendicular();
        let y = dir.cross(x);
        let Some(shaft) = self.arrow.part("shaft") else {
            return;
        };
        let tris = std::mem::take(&mut self.arrow.tris);
        for t in tris.iter().filter(|t| t.part == shaft) {
            let map = |v: V3| from + x * (v.x * r) + y * (v.y * r) + dir * (v.z * len);
            let n = (x * t.n.x + y * t.n.y).normalized_or(x);
            self.push_tri(t.p.map(map), n, c);
        }
        self.arrow.tris = tris;
    }

    /// One arrow per rotor from its hub along b3, length ∝ its thrust (the
    /// run's largest thrust 0.07 m × `scale`), crimson where saturated.
    pub(super) fn thrust_arrows(&mut self, run: &Run, pose: &Pose, scale: f64) {
        let t_ref = run
            .telemetry
            .rotor_thrust_n
            .iter()
            .flat_map(|c| c.iter().copied())
            .filter(|t| t.is_finite())
            .fold(0.0f64, f64::max);
        if t_ref <= 0.0 {
            return;
        }
        let b3 = pose.q.rotate(V3::Z);
        let normal_c = srgb8(255, 176, 0, 1.0);
        let sat_c = srgb8(220, 20, 60, 1.0);
        for (i, hub) in ROTOR_POSITIONS_BODY_M.iter().enumerate() {
            let thrust = pose.rotor_thrust_n[i];
            if thrust <= 0.0 {
                continue;
            }
            let from = pose.pos
                + pose
                    .q
                    .rotate((V3::from_array(*hub) + v3(0.0, 0.0, 0.009)) * scale);
            let len = 0.07 * scale * (thrust / t_ref);
            let c = if pose.rotor_saturated[i] {
                sat_c
            } else {
                normal_c
            };
            let style = ArrowStyle {
                shaft_r: 0.0018 * scale,
                head_r: 0.0045 * scale,
                head_len: 0.014 * scale,
                color: c,
            };
            self.arrow(from, b3, len, style);
        }
    }

    /// The body axes b1, b2, b3 at `pose` (red, green, blue).
    pub(super) fn body_axes(&mut self, pose: &Pose, scale: f64) {
        let axes = [
            (V3::X, srgb8(220, 40, 40, 1.0)),
            (V3::Y, srgb8(40, 170, 60, 1.0)),
            (V3::Z, srgb8(40, 90, 220, 1.0)),
        ];
        for (axis, c) in axes {
            let d = pose.q.rotate(axis);
            let style = ArrowStyle {
                shaft_r: 0.0012 * scale,
                head_r: 0.003 * scale,
                head_len: 0.01 * scale,
                color: c,
            };
            self.arrow(pose.pos, d, 0.065 * scale, style);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotor_positions_match_the_crazyflie_arm() {
        for p in ROTOR_POSITIONS_BODY_M {
            assert!((V3::from_array(p).length() - 0.046).abs() < 1e-6);
        }
    }
}
