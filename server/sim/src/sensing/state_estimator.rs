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
//! * Horizontal position is not observable from the IMU and barometer (the
//!   accelerometer of a drag-free quadrotor only ever measures thrust along
//!   b3). In the seed a pilot held it by hand; here an optional position fix
//!   ([`crate::sensing::SensorConfig::position_fix`]) stands in for the pilot,
//!   fused with the accelerometer like the altitude. Without it the
//!   estimator reports none and the regular controller holds level attitude.
//!
//! With ideal sensors the truth is passed through (an external positioning
//! system with no error), used for analysis runs.

use crate::math::{Quat, Vec3, cross, norm, scale};
use crate::sensing::SensorReading;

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
    xy: [f64; 2],
    vxy: [f64; 2],
    k_xy: f64,
    k_vxy: f64,
    gravity: f64,
}

impl Estimator {
    /// Gains: k_p = 0.4 rad/s, k_i = 0.05 rad/s² — the Crazyflie firmware's
    /// proportional gain. It must stay slow: a drag-free quadrotor's
    /// accelerometer reads thrust along b3 whatever its tilt, so a fast
    /// correction would pull the estimate level while the position loop tilts
    /// the vehicle, and that loop would go unstable (it did at k_p = 2).
    /// Starts from a known level attitude and altitude (the vehicle is
    /// initialised on the ground station before take-off).
    pub fn new(q0: Quat, altitude_m: f64, gravity: f64) -> Estimator {
        Estimator {
            q: q0,
            bias: [0.0; 3],
            kp: 0.4,
            ki: 0.05,
            z: altitude_m,
            vz: 0.0,
            k_z: 4.0,
            k_vz: 4.0,
            xy: [0.0; 2],
            vxy: [0.0; 2],
            k_xy: 3.0,
            k_vxy: 3.0,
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
        // Horizontal channel, when a position fix exists: the same
        // complementary structure as the vertical one.
        let horizontal = r.position_m.map(|p| {
            for i in 0..2 {
                let innov = p[i] - self.xy[i];
                self.xy[i] += dt * (self.vxy[i] + self.k_xy * innov);
                self.vxy[i] += dt * (acc_world[i] + self.k_vxy * innov);
            }
            (self.xy, self.vxy)
        });
        StateEstimate {
            q_world_from_body: self.q,
            altitude_m: self.z,
            vertical_speed_m_s: self.vz,
            horizontal,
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
            position_m: None,
        };
        let mut est = e.update(&r, 0.002);
        for _ in 0..20_000 {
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
            position_m: None,
        };
        let est = e.update(&r, 0.002);
        assert!((est.q_world_from_body.angle() - 0.3).abs() < 1e-12);
    }
}
