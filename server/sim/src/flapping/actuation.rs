//! Actuation command generation (Chapter 6.1.3): the map between the wings'
//! drive signals and the thrust and torques, and its inverse with the drive
//! limits.
//!
//! Four wings (Bee+), (6.4)–(6.5): u = [f, τ1, τ2, τ3]ᵀ = Γ v, each wing's
//! mean lift f_i = k_f v_i and its in-plane force f_s,i = k_s v_i, wings in
//! an X layout at (±, ±) so that the rows of Γ are orthogonal ±1 patterns
//! scaled by k_f, k_f d1, k_f d2 and k_s d3; Γ⁻¹ is then Γᵀ scaled row by
//! row, (6.5).
//!
//! Two wings (RoboBee, following the strategy of [26] the seed cites): the
//! left and right amplitudes v_L, v_R give f = k_f (v_L + v_R) and roll
//! τ1 = k_f d1 (v_L − v_R); the stroke offset v_o shifts the centre of lift
//! fore-aft by d2 v_o / v_o,max, so pitch τ2 = −f d2 v_o / v_o,max; there is
//! no yaw torque (the seed, Chapter 6.1.1).
//!
//! Drive amplitudes are limited to [0, v_max], the stroke offset to
//! ±v_o,max; the applied wrench is the wrench of the limited drive.

use super::vehicle::Flapper;
use crate::math::Vec3;

/// Most drive channels: four amplitudes, or two amplitudes and an offset.
pub const MAX_CHANNELS: usize = 4;

/// Wing positions of the four-winged X layout, signs of (x, y) in B: wing 1
/// front left, 2 rear left, 3 rear right, 4 front right (b1 forward, b2 left).
pub const WING_XY_SIGN: [[f64; 2]; 4] = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]];
/// Sign of each wing's in-plane force about b3 (diagonal pairs, (6.4)).
pub const WING_YAW_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// The drive of every channel, V: four amplitudes (Bee+), or v_L, v_R and
/// the stroke offset v_o (RoboBee; the fourth channel unused, zero).
pub type Drive = [f64; MAX_CHANNELS];

/// The actuation map of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct WingMap {
    pub wings: u32,
    pub k_f: f64,
    pub k_s: f64,
    pub arms: Vec3,
    pub amplitude_max_v: f64,
    pub offset_max_v: f64,
}

/// A drive with the channels the limits clipped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveAllocation {
    /// The drive after the limits, V.
    pub drive: Drive,
    /// True where the limit clipped the channel.
    pub clipped: [bool; MAX_CHANNELS],
}

impl WingMap {
    pub fn new(v: &Flapper) -> WingMap {
        WingMap {
            wings: v.wings,
            k_f: v.k_f_n_per_v,
            k_s: v.k_s_n_per_v,
            arms: v.arms_m,
            amplitude_max_v: v.drive_amplitude_max_v,
            offset_max_v: v.stroke_offset_max_v,
        }
    }

    /// Number of drive channels in use (4 for Bee+, 3 for RoboBee).
    pub fn channels(&self) -> usize {
        if self.wings == 4 { 4 } else { 3 }
    }

    /// Per-channel names, for telemetry and plots.
    pub fn channel_names(&self) -> &'static [&'static str] {
        if self.wings == 4 {
            &["wing 1", "wing 2", "wing 3", "wing 4"]
        } else {
            &["left wing", "right wing", "stroke offset"]
        }
    }

    /// [f, τ1, τ2, τ3] of a drive: (6.4) for four wings, the two-wing map
    /// of the module docs otherwise.
    pub fn wrench(&self, v: &Drive) -> [f64; 4] {
        let [d1, d2, d3] = self.arms;
        if self.wings == 4 {
            let mut u = [0.0; 4];
            for i in 0..4 {
                u[0] += self.k_f * v[i];
                u[1] += self.k_f * d1 * WING_XY_SIGN[i][1] * v[i];
                u[2] -= self.k_f * d2 * WING_XY_SIGN[i][0] * v[i];
                u[3] += self.k_s * d3 * WING_YAW_SIGN[i] * v[i];
            }
            u
        } else {
            let f = self.k_f * (v[0] + v[1]);
            [
                f,
                self.k_f * d1 * (v[0] - v[1]),
                -f * d2 * v[2] / self.offset_max_v,
                0.0,
            ]
        }
    }

    /// The drive that produces `u` = [f, τ1, τ2, τ3] without limits: (6.5)
    /// for four wings; for two wings τ3 is ignored (no yaw torque) and the
    /// offset is zero when f ≤ 0.
    pub fn unclipped(&self, u: [f64; 4]) -> Drive {
        let [d1, d2, d3] = self.arms;
        let [f, t1, t2, t3] = u;
        if self.wings == 4 {
            let mut v = [0.0; 4];
            for (i, vi) in v.iter_mut().enumerate() {
                *vi = 0.25
                    * (f / self.k_f + WING_XY_SIGN[i][1] * t1 / (d1 * self.k_f)
                        - WING_XY_SIGN[i][0] * t2 / (d2 * self.k_f)
                        + WING_YAW_SIGN[i] * t3 / (d3 * self.k_s));
            }
            v
        } else {
            let sum = f / self.k_f;
            let diff = t1 / (d1 * self.k_f);
            let offset = if f > 0.0 {
                -t2 * self.offset_max_v / (f * d2)
            } else {
                0.0
            };
            [0.5 * (sum + diff), 0.5 * (sum - diff), offset, 0.0]
        }
    }

    /// The drive for `u` within the limits: amplitudes in [0, v_max], the
    /// offset in ±v_o,max, each channel clipped on its own (as the drive
    /// electronics do).
    pub fn allocate(&self, u: [f64; 4]) -> DriveAllocation {
        let raw = self.unclipped(u);
        let mut drive = [0.0; MAX_CHANNELS];
        let mut clipped = [false; MAX_CHANNELS];
        for i in 0..self.channels() {
            let (lo, hi) = self.limits(i);
            drive[i] = raw[i].clamp(lo, hi);
            clipped[i] = raw[i] < lo || raw[i] > hi;
        }
        DriveAllocation { drive, clipped }
    }

    /// Largest s ≥ 0 such that the drive for [thrust_n, s·dir] stays within
    /// the limits, i.e. the torque authority along `dir` (N·m per unit of
    /// `dir`) with the thrust held. Zero for RoboBee when `dir` has a yaw
    /// component (it has no yaw torque) or when the thrust alone is outside
    /// the limits.
    pub fn torque_scale_limit(&self, thrust_n: f64, dir: Vec3) -> f64 {
        if self.wings == 2 && dir[2] != 0.0 {
            return 0.0;
        }
        let base = self.unclipped([thrust_n, 0.0, 0.0, 0.0]);
        let unit = self.unclipped([thrust_n, dir[0], dir[1], dir[2]]);
        let mut best = f64::INFINITY;
        for i in 0..self.channels() {
            let (lo, hi) = self.limits(i);
            if base[i] < lo || base[i] > hi {
                return 0.0;
            }
            let slope = unit[i] - base[i];
            if slope > 0.0 {
                best = best.min((hi - base[i]) / slope);
            } else if slope < 0.0 {
                best = best.min((base[i] - lo) / -slope);
            }
        }
        if best.is_finite() { best } else { 0.0 }
    }

    /// Largest torque about body axis `axis` (0, 1, 2) with the thrust held
    /// at `thrust_n` and the other torques zero, N·m.
    pub fn torque_authority(&self, thrust_n: f64, axis: usize) -> f64 {
        let mut dir = [0.0; 3];
        dir[axis] = 1.0;
        self.torque_scale_limit(thrust_n, dir)
    }

    /// The limits of channel `i`, V.
    fn limits(&self, i: usize) -> (f64, f64) {
        if self.wings == 2 && i == 2 {
            (-self.offset_max_v, self.offset_max_v)
        } else {
            (0.0, self.amplitude_max_v)
        }
    }

    /// Largest collective thrust, N.
    pub fn max_thrust_n(&self) -> f64 {
        f64::from(self.wings) * self.k_f * self.amplitude_max_v
    }
}

#[cfg(test)]
mod tests {
    use super::super::vehicle::flapper;
    use super::*;

    #[test]
    fn four_wing_map_inverts_exactly() {
        let m = WingMap::new(&flapper("beeplus").unwrap());
        let u = [0.9e-3, 1.3e-6, -0.8e-6, 2.0e-7];
        let v = m.unclipped(u);
        let back = m.wrench(&v);
        for i in 0..4 {
            assert!(
                (back[i] - u[i]).abs() <= 1e-12 * u[i].abs().max(1e-9),
                "{i}: {back:?} {u:?}"
            );
        }
        // Γ⁻¹ Γ = I on the drive side too.
        let v0 = [100.0, 150.0, 80.0, 220.0];
        let again = m.unclipped(m.wrench(&v0));
        for i in 0..4 {
            assert!((again[i] - v0[i]).abs() < 1e-9, "{again:?}");
        }
    }

    #[test]
    fn hover_drive_shares_the_weight() {
        for id in ["beeplus", "robobee"] {
            let v = flapper(id).unwrap();
            let m = WingMap::new(&v);
            let w = v.weight_n(9.81);
            let a = m.allocate([w, 0.0, 0.0, 0.0]);
            assert!(a.clipped.iter().all(|c| !c));
            let u = m.wrench(&a.drive);
            assert!((u[0] - w).abs() < 1e-15, "Σ f_i = m g for {id}");
            let per_wing = w / f64::from(v.wings) / m.k_f;
            for i in 0..v.wings as usize {
                assert!((a.drive[i] - per_wing).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn two_wing_map_has_no_yaw_and_inverts_roll_and_pitch() {
        let m = WingMap::new(&flapper("robobee").unwrap());
        let u = [0.7e-3, 1.0e-6, -0.5e-6, 3.0e-7];
        let back = m.wrench(&m.unclipped(u));
        assert!((back[0] - u[0]).abs() < 1e-15);
        assert!((back[1] - u[1]).abs() < 1e-18);
        assert!((back[2] - u[2]).abs() < 1e-18);
        assert_eq!(back[3], 0.0);
        assert_eq!(m.torque_authority(0.7e-3, 2), 0.0);
    }

    #[test]
    fn limits_clip_and_say_so() {
        let m = WingMap::new(&flapper("beeplus").unwrap());
        let a = m.allocate([2.0e-3, 0.0, 0.0, 0.0]);
        assert!(a.clipped[..4].iter().all(|c| *c));
        assert!(a.drive.iter().all(|v| *v == m.amplitude_max_v));
        // The authority at hover is where the first channel reaches a limit.
        let f = 0.93e-3;
        let t = m.torque_authority(f, 0);
        let edge = m.allocate([f, t * 0.999, 0.0, 0.0]);
        assert!(edge.clipped.iter().all(|c| !c));
        let over = m.allocate([f, t * 1.01, 0.0, 0.0]);
        assert!(over.clipped.iter().any(|c| *c));
    }
}
