//! The state of the truth plant, flat inside the integrator: position r,
//! velocity ṙ (world frame N), attitude q (N from B), body rate ω (2.1)–(2.3)
//! and the actuator's states (τ for the lag models, Ω for the rotors).

use crate::math::{Quat, Vec3};
use wide::f64x4;

/// Length of the flat state vector.
pub const STATE_LEN: usize = 17;
/// Index of the first actuator state (τ for lag models, Ω for rotors).
pub(crate) const ACT: usize = 13;

/// Rigid body plus actuator state. Flat inside the integrator, named here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState(pub [f64; STATE_LEN]);

impl PlantState {
    pub fn pos_world_m(&self) -> Vec3 {
        [self.0[0], self.0[1], self.0[2]]
    }
    pub fn vel_world_m_s(&self) -> Vec3 {
        [self.0[3], self.0[4], self.0[5]]
    }
    pub fn q_world_from_body(&self) -> Quat {
        Quat([self.0[6], self.0[7], self.0[8], self.0[9]])
    }
    pub fn omega_body_rad_s(&self) -> Vec3 {
        [self.0[10], self.0[11], self.0[12]]
    }
    /// Rotor speeds (rotor model), rad/s.
    pub fn rotor_speed_rad_s(&self) -> [f64; 4] {
        [self.0[13], self.0[14], self.0[15], self.0[16]]
    }
    /// Lagged torque (LTI/LTV models), N·m.
    pub fn lag_torque_nm(&self) -> Vec3 {
        [self.0[13], self.0[14], self.0[15]]
    }
    pub fn is_finite(&self) -> bool {
        // A NaN or ±∞ anywhere makes the sum non-finite; finite states of
        // this model are many orders of magnitude below f64::MAX / 17.
        // Summed as a tree (five adds deep, not sixteen): the check waits on
        // the step's last results, and a long chain of adds after them holds
        // up the next step's work in the reorder buffer.
        let x = &self.0;
        let v = |i: usize| f64x4::new([x[i], x[i + 1], x[i + 2], x[i + 3]]);
        let [a, b, c, d] = ((v(0) + v(4)) + (v(8) + v(12))).to_array();
        (((a + b) + (c + d)) + x[16]).is_finite()
    }
}
