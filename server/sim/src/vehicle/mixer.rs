//! X-quadrotor geometry and the allocator (MODEL.md §1, "Mixing"):
//! [f, τ1, τ2, τ3]ᵀ = M [T1..T4]ᵀ, and its inverse with clipping of each
//! rotor thrust to [0, T_max]; the wrench the clipped thrusts deliver and
//! which of its axes differ from the command ([`AXIS_SATURATION_RTOL`]).
//!
//! Body frame: b1 forward, b2 left, b3 up. Rotors at 45° from the axes,
//! at distance `l` from the centre, moment arm d = l/√2 about b1 and b2:
//! rotor 1 front-right (d, −d), rotor 2 back-right (−d, −d),
//! rotor 3 back-left (−d, d), rotor 4 front-left (d, d).
//! Rotors 1 and 3 spin clockwise seen from above (their drag reaction on the
//! body is +b3), rotors 2 and 4 counter-clockwise (−b3).

use crate::math::Vec3;

/// Position of rotor hubs in B, as multiples of the moment arm d.
pub const ROTOR_XY: [[f64; 2]; 4] = [[1.0, -1.0], [-1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]];
/// Sign of each rotor's drag-moment reaction on the body about b3.
pub const YAW_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Relative tolerance of [`Mixer::saturated_axes`]: an axis (f, τ1, τ2, τ3)
/// is saturated when the delivered value differs from the commanded one by
/// more than this fraction of max(|commanded|, the axis's authority
/// [`Mixer::axis_authority`]) — far above the rounding of M⁻¹ then M
/// (~1e-16), far below any clipping that matters.
pub const AXIS_SATURATION_RTOL: f64 = 1e-9;

/// The X-layout mixing matrix and its exact inverse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixer {
    /// Moment arm d = l/√2, m.
    pub arm_m: f64,
    /// Drag-moment to thrust ratio k_m, m.
    pub km_m: f64,
    /// Per-rotor thrust limit, N.
    pub max_rotor_thrust_n: f64,
}

/// Result of an allocation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Allocation {
    /// Rotor thrusts after clipping, N.
    pub thrust_n: [f64; 4],
    /// Which rotors were clipped.
    pub saturated: [bool; 4],
}

impl Mixer {
    /// Hub positions in B, m.
    pub fn hub_positions(&self) -> [Vec3; 4] {
        ROTOR_XY.map(|[x, y]| [x * self.arm_m, y * self.arm_m, 0.0])
    }

    /// Forward map M: rotor thrusts → (collective thrust, body torque).
    pub fn wrench(&self, t: [f64; 4]) -> (f64, Vec3) {
        let d = self.arm_m;
        let mut f = 0.0;
        let mut tau = [0.0; 3];
        for i in 0..4 {
            let [x, y] = ROTOR_XY[i];
            f += t[i];
            tau[0] += y * d * t[i];
            tau[1] -= x * d * t[i];
            tau[2] += YAW_SIGN[i] * self.km_m * t[i];
        }
        (f, tau)
    }

    /// Exact inverse M⁻¹ (no clipping).
    pub fn unclipped(&self, f: f64, tau: Vec3) -> [f64; 4] {
        // M has orthogonal rows; M⁻¹ = Mᵀ diag(1/4, 1/(4d²), 1/(4d²), 1/(4k²)).
        // The signs are ±1, so (±τ)/d = ±(τ/d) exactly: three divisions, not twelve.
        let (a, b, c) = (tau[0] / self.arm_m, tau[1] / self.arm_m, tau[2] / self.km_m);
        let mut t = [0.0; 4];
        for i in 0..4 {
            let [x, y] = ROTOR_XY[i];
            t[i] = 0.25 * (f + y * a - x * b + YAW_SIGN[i] * c);
        }
        t
    }

    /// Inverts the mixing and clips each rotor to [0, T_max]; reports saturation.
    pub fn allocate(&self, f: f64, tau: Vec3) -> Allocation {
        let raw = self.unclipped(f, tau);
        let mut out = Allocation::default();
        for i in 0..4 {
            let c = raw[i].clamp(0.0, self.max_rotor_thrust_n);
            out.saturated[i] = c != raw[i];
            out.thrust_n[i] = c;
        }
        out
    }

    /// The wrench M T_clipped that the clipped allocation `alloc` of a
    /// command delivers: what four rotors limited to [0, T_max] can apply.
    pub fn delivered(&self, alloc: &Allocation) -> (f64, Vec3) {
        self.wrench(alloc.thrust_n)
    }

    /// The largest magnitude the four rotors can give each axis
    /// [f, τ1, τ2, τ3]: 4 T_max, 2 d T_max, 2 d T_max, 2 k_m T_max.
    pub fn axis_authority(&self) -> [f64; 4] {
        let t = self.max_rotor_thrust_n;
        [
            4.0 * t,
            2.0 * self.arm_m * t,
            2.0 * self.arm_m * t,
            2.0 * self.km_m * t,
        ]
    }

    /// Which axes [f, τ1, τ2, τ3] of the command (`f`, `tau`) the wrench
    /// `delivered` misses ([`AXIS_SATURATION_RTOL`]).
    pub fn saturated_axes(&self, f: f64, tau: Vec3, delivered: (f64, Vec3)) -> [bool; 4] {
        let cmd = [f, tau[0], tau[1], tau[2]];
        let got = [delivered.0, delivered.1[0], delivered.1[1], delivered.1[2]];
        let auth = self.axis_authority();
        std::array::from_fn(|i| {
            (got[i] - cmd[i]).abs() > AXIS_SATURATION_RTOL * cmd[i].abs().max(auth[i])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_is_exact() {
        let m = Mixer {
            arm_m: 0.0325,
            km_m: 0.006,
            max_rotor_thrust_n: 1.0,
        };
        let (f, tau) = (0.3, [1e-3, -2e-3, 5e-4]);
        let t = m.unclipped(f, tau);
        let (f2, tau2) = m.wrench(t);
        assert!((f - f2).abs() < 1e-15);
        for i in 0..3 {
            assert!((tau[i] - tau2[i]).abs() < 1e-15);
        }
    }

    #[test]
    fn clipping_is_reported() {
        let m = Mixer {
            arm_m: 0.0325,
            km_m: 0.006,
            max_rotor_thrust_n: 0.1,
        };
        let a = m.allocate(0.2, [0.01, 0.0, 0.0]);
        assert!(a.saturated.iter().any(|s| *s));
        assert!(a.thrust_n.iter().all(|t| (0.0..=0.1).contains(t)));
    }

    fn mixer() -> Mixer {
        Mixer {
            arm_m: 0.0325,
            km_m: 0.006,
            max_rotor_thrust_n: 0.15,
        }
    }

    #[test]
    fn a_feasible_command_is_delivered_on_every_axis() {
        let m = mixer();
        let (f, tau) = (0.3, [1e-3, -2e-3, 5e-4]);
        let a = m.allocate(f, tau);
        assert!(a.saturated.iter().all(|s| !s));
        let d = m.delivered(&a);
        assert_eq!(m.saturated_axes(f, tau, d), [false; 4]);
    }

    /// At f = 2 T_max a roll torque beyond 2 d T_max drives rotors 1, 2 to
    /// 0 and rotors 3, 4 to T_max: the thrust, pitch and yaw are still
    /// delivered, only τ1 is capped at its authority.
    #[test]
    fn an_infeasible_roll_saturates_only_roll() {
        let m = mixer();
        let tmax = m.max_rotor_thrust_n;
        let (f, tau) = (2.0 * tmax, [0.05, 0.0, 0.0]);
        let a = m.allocate(f, tau);
        assert_eq!(a.thrust_n, [0.0, 0.0, tmax, tmax]);
        let d = m.delivered(&a);
        assert!((d.1[0] - m.axis_authority()[1]).abs() < 1e-15);
        assert_eq!(m.saturated_axes(f, tau, d), [false, true, false, false]);
    }

    /// Commands drawn (seeded) inside the rotors' reach: every rotor's
    /// allocation within [0, T_max], none clipped, no axis reported
    /// saturated — the tolerance sits above the rounding of M⁻¹ then M.
    #[test]
    fn no_feasible_command_is_reported_saturated() {
        use rand::{Rng, SeedableRng};
        let m = mixer();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        let tmax = m.max_rotor_thrust_n;
        for _ in 0..10_000 {
            // Rotor thrusts strictly inside [0, T_max], and their wrench.
            let t: [f64; 4] = std::array::from_fn(|_| rng.random_range(1e-6..1.0 - 1e-6) * tmax);
            let (f, tau) = m.wrench(t);
            let a = m.allocate(f, tau);
            assert_eq!(a.saturated, [false; 4], "{t:?}");
            assert_eq!(m.saturated_axes(f, tau, m.delivered(&a)), [false; 4]);
        }
    }

    /// More thrust than 4 T_max with no torque: every rotor at T_max, only
    /// the thrust axis misses.
    #[test]
    fn too_much_thrust_saturates_only_thrust() {
        let m = mixer();
        let (f, tau) = (1.0, [0.0; 3]);
        let a = m.allocate(f, tau);
        let d = m.delivered(&a);
        assert_eq!(d.0, 4.0 * m.max_rotor_thrust_n);
        assert_eq!(m.saturated_axes(f, tau, d), [true, false, false, false]);
    }
}
