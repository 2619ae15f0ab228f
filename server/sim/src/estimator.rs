//! State estimation for regular flight from the sensors alone.
//!
//! * Attitude: a Mahony complementary filter — gyro integration corrected
//!   towards the accelerometer's gravity direction with a proportional and
//!   integral gain. The accelerometer only measures gravity when the vehicle
//!   is not accelerating, so the correction is gated off when |a| departs
//!   from g by more than 15 % (climb, flips, free fall): during a maneuver
//!   the attitude is pure gyro integration, as on the seed's vehicle.
//! * Altitude: a two-state complementary filter (altitude, vertical speed)
//!   driven by the world-frame vertical acceleration (accelerometer rotated
//!   by the attitude estimate, minus g) and corrected by the barometer.
//! * Horizontal position is not observable from these sensors; in the seed
//!   it is held manually. With real sensors the estimator reports none and
//!   the regular controller holds level attitude instead.
//!
//! With ideal sensors the truth is passed through (an external positioning
//! system with no error), used for analysis runs.

use crate::math::{Quat, Vec3, cross, norm, scale};
use crate::sensors::SensorReading;

/// The estimate the regular controller uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateEstimate {
    pub q_world_from_body: Quat,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Vertical speed, m/s.
    pub vertical_speed_m_s: f64,
    /// Horizontal position and velocity in N when observable (ideal sensors).
    pub horizontal: Option<([f64; 2], [f64; 2])>,
}

/// Mahony attitude filter plus altitude complementary filter.
#[derive(Debug, Clone)]
pub struct Estimator {
    q: Quat,
    bias: Vec3,
    kp: f64,
    ki: f64,
    z: f64,
    vz: f64,
    k_z: f64,
    k_vz: f64,
    gravity: f64,
}

impl Estimator {
    /// Starts from a known level attitude and altitude (the vehicle is
    /// initialised on the ground station before take-off).
    pub fn new(q0: Quat, altitude_m: f64, gravity: f64) -> Estimator {
        Estimator {
            q: q0,
            bias: [0.0; 3],
            kp: 2.0,
            ki: 1.0,
            z: altitude_m,
            vz: 0.0,
            k_z: 4.0,
            k_vz: 4.0,
            gravity,
        }
    }

    /// One update with a sensor sample taken `dt` seconds after the last.
    pub fn update(&mut self, r: &SensorReading, dt: f64) -> StateEstimate {
        let a = r.accel_m_s2;
        let an = norm(a);
        let mut correction = [0.0; 3];
        if (an - self.gravity).abs() < 0.15 * self.gravity && an > 1e-6 {
            // Measured "up" direction in B vs the predicted one.
            let measured = scale(a, 1.0 / an);
            let predicted = self.q.rotate_inv([0.0, 0.0, 1.0]);
            let e = cross(measured, predicted);
            correction = scale(e, self.kp);
            for i in 0..3 {
                self.bias[i] += self.ki * e[i] * dt;
            }
        }
        let w = [
            r.gyro_rad_s[0] + self.bias[0] + correction[0],
            r.gyro_rad_s[1] + self.bias[1] + correction[1],
            r.gyro_rad_s[2] + self.bias[2] + correction[2],
        ];
        self.q = self.q.integrate_body_rate(w, dt);
        // Vertical channel.
        let acc_world = self.q.rotate(a);
        let az = acc_world[2] - self.gravity;
        let innov = r.baro_altitude_m - self.z;
        self.z += dt * (self.vz + self.k_z * innov);
        self.vz += dt * (az + self.k_vz * innov);
        StateEstimate {
            q_world_from_body: self.q,
            altitude_m: self.z,
            vertical_speed_m_s: self.vz,
            horizontal: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converges_to_level_from_tilt_error() {
        let mut e = Estimator::new(Quat::from_axis_angle([1.0, 0.0, 0.0], 0.2), 1.0, 9.8);
        let r = SensorReading {
            gyro_rad_s: [0.0; 3],
            accel_m_s2: [0.0, 0.0, 9.8],
            baro_altitude_m: 1.0,
            gyro_clipped: false,
        };
        let mut est = e.update(&r, 0.002);
        for _ in 0..5000 {
            est = e.update(&r, 0.002);
        }
        assert!(
            est.q_world_from_body.angle() < 1e-3,
            "{} {:?} {:?}",
            est.q_world_from_body.angle(),
            est.q_world_from_body.euler_zyx(),
            e.bias
        );
        assert!((est.altitude_m - 1.0).abs() < 1e-6);
    }

    #[test]
    fn gates_accelerometer_in_free_fall() {
        let q0 = Quat::from_axis_angle([1.0, 0.0, 0.0], 0.3);
        let mut e = Estimator::new(q0, 1.0, 9.8);
        let r = SensorReading {
            gyro_rad_s: [0.0; 3],
            accel_m_s2: [0.0, 0.0, 0.5],
            baro_altitude_m: 1.0,
            gyro_clipped: false,
        };
        let est = e.update(&r, 0.002);
        assert!((est.q_world_from_body.angle() - 0.3).abs() < 1e-12);
    }
}
