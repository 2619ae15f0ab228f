//! The motor of each rotor, (4.12) of MODEL.md §1 (Chapter 4.1.3):
//! J_r Ω̇ = τ_M − B Ω − Q, with the drive torque of a speed command Ω_c
//! τ_M = max(0, B_e (Ω_c − Ω) + B Ω_c + Q_hover(Ω_c)) — the electromagnetic torque
//! of a voltage command that holds Ω_c in hover (B_e: back-EMF damping), which
//! cannot brake actively (brushed motors on a unidirectional driver). We lump
//! B_e + B into one damping B_eff chosen so that the linearised time constant
//! at hover equals the vehicle's motor time constant:
//! T_m = J_r / (B_eff + 2 Q_h/Ω_h). Ω_c is clipped to [0, Ω_max].
//! The reaction on the body about b3 is −s_i (Q_i + J_r Ω̇_i) (s_i the spin sign).

use crate::vehicle::Vehicle;

/// Motor constants (4.12) of one rotor, derived from the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorModel {
    pub rotor_inertia_kg_m2: f64,
    /// Lumped damping B_eff, N·m·s/rad.
    pub damping: f64,
    /// k_m k_f: hover drag moment per Ω², N·m/(rad/s)².
    pub hover_torque_per_omega2: f64,
    pub max_speed_rad_s: f64,
}

impl MotorModel {
    /// Derives B_eff from the motor time constant at hover; `None` when the
    /// rotor inertia is too small for that time constant (B_eff ≤ 0).
    pub fn new(v: &Vehicle, gravity_m_s2: f64) -> Option<MotorModel> {
        let kf = v.thrust_coefficient_n_per_rad2_s2;
        let hover_t = v.weight_n(gravity_m_s2) / 4.0;
        let omega_h = (hover_t / kf).sqrt();
        let q_h = v.drag_torque_ratio_m * hover_t;
        let damping = v.rotor_inertia_kg_m2 / v.motor_time_constant_s - 2.0 * q_h / omega_h;
        (damping > 0.0).then_some(MotorModel {
            rotor_inertia_kg_m2: v.rotor_inertia_kg_m2,
            damping,
            hover_torque_per_omega2: v.drag_torque_ratio_m * kf,
            max_speed_rad_s: v.max_rotor_speed_rad_s(gravity_m_s2),
        })
    }

    /// Ω̇ for speed Ω, command Ω_c (already clipped) and drag moment Q.
    #[inline]
    pub fn acceleration(&self, omega: f64, omega_cmd: f64, drag_nm: f64) -> f64 {
        let drive = (self.damping * (omega_cmd - omega)
            + self.hover_torque_per_omega2 * omega_cmd * omega_cmd)
            .max(0.0);
        (drive - drag_nm) / self.rotor_inertia_kg_m2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    #[test]
    fn motor_time_constant_at_hover() {
        let v = builtin("crazyflie2").unwrap();
        let m = MotorModel::new(&v, 9.81).unwrap();
        let kf = v.thrust_coefficient_n_per_rad2_s2;
        let wh = (v.weight_n(9.81) / 4.0 / kf).sqrt();
        // Linearised: δΩ̇ = −(B + 2 k_m k_f Ω_h)/J_r δΩ.
        let eps = 1e-3;
        let q = |w: f64| m.hover_torque_per_omega2 * w * w;
        let a0 = m.acceleration(wh + eps, wh, q(wh + eps));
        let tm = -eps / a0;
        assert!(
            (tm - v.motor_time_constant_s).abs() < 1e-4 * v.motor_time_constant_s,
            "{tm}"
        );
    }
}
