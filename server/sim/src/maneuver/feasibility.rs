//! Feasibility of a maneuver for a vehicle, as structured results: peak
//! angular acceleration against what the vehicle can reach about each axis,
//! ω_max against the gyro range, and the estimated drop against the
//! starting altitude. These are estimates from closed-form models (stated in
//! each check's message), not simulations.

use serde::Serialize;

use crate::config::FlightPlan;
use crate::maneuver::ManeuverPlan;
use crate::math::{Vec3, hadamard};
use crate::vehicle::Mixer;
use crate::vehicle::Vehicle;

/// One check.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FeasibilityCheck {
    /// `angular_acceleration`, `gyro_range`, `ends_upright` or `altitude`.
    pub check: &'static str,
    /// Sub-rotation the check is about, if any.
    pub segment: Option<usize>,
    pub ok: bool,
    /// The demanded value.
    pub value: f64,
    /// The limit it is compared with.
    pub limit: f64,
    pub unit: &'static str,
    pub message: String,
}

/// All checks of one maneuver.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FeasibilityReport {
    /// Always `"estimate"`: closed-form models, not a simulation.
    pub kind: &'static str,
    pub feasible: bool,
    pub checks: Vec<FeasibilityCheck>,
    /// Maneuver duration, s.
    pub duration_s: f64,
    /// Total rotation, rad.
    pub total_angle_rad: f64,
    /// Estimated lowest altitude of the process, m.
    pub min_altitude_estimate_m: f64,
}

/// Largest angular acceleration about the unit axis `a` (rad/s²) that the
/// rotors can produce from rest with the collective thrust at half its
/// maximum (the maneuver setting): T = T₀ + α M⁻¹[0, J a], T₀ = T_max/2 each,
/// bounded by 0 ≤ T_i ≤ T_max. Motor lag is not included.
pub fn max_angular_acceleration(v: &Vehicle, gravity: f64, a: Vec3) -> f64 {
    let mixer = Mixer {
        arm_m: v.moment_arm_m(),
        km_m: v.drag_torque_ratio_m,
        max_rotor_thrust_n: v.max_rotor_thrust_n(gravity),
    };
    let dir = mixer.unclipped(0.0, hadamard(v.inertia_kg_m2, a));
    let half = mixer.max_rotor_thrust_n / 2.0;
    dir.iter()
        .map(|g| {
            if g.abs() > 1e-18 {
                half / g.abs()
            } else {
                f64::INFINITY
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// Runs every check.
pub fn check_feasibility(
    plan: &ManeuverPlan,
    v: &Vehicle,
    gravity: f64,
    flight: &FlightPlan,
) -> FeasibilityReport {
    let mut checks = Vec::new();
    for (i, s) in plan.segments.iter().enumerate() {
        let avail = max_angular_acceleration(v, gravity, s.axis);
        let peak = s.profile.peak_acceleration();
        let need = peak[0].max(peak[1]);
        checks.push(FeasibilityCheck {
            check: "angular_acceleration",
            segment: Some(i),
            ok: need <= avail,
            value: need,
            limit: avail,
            unit: "rad/s^2",
            message: format!(
                "peak (3/4)ω_max²/θ_g = {need:.1} rad/s² vs {avail:.1} rad/s² reachable about this axis at half thrust (rigid-body estimate, no motor lag)"
            ),
        });
        let w = s.profile.omega_max;
        checks.push(FeasibilityCheck {
            check: "gyro_range",
            segment: Some(i),
            ok: w < v.gyro_range_rad_s,
            value: w,
            limit: v.gyro_range_rad_s,
            unit: "rad/s",
            message: format!(
                "ω_max = {:.0} deg/s vs gyro range ±{:.0} deg/s (readings clip there; overshoot above ω_max clips first)",
                w.to_degrees(),
                v.gyro_range_rad_s.to_degrees()
            ),
        });
    }
    // Definition 5.1: the maneuver ends with the thrust pointing up again.
    let net = plan
        .segments
        .iter()
        .fold(crate::math::Quat::IDENTITY, |q, s| {
            q.hamilton(crate::math::Quat::from_axis_angle(
                s.axis,
                s.profile.theta_g.iter().sum(),
            ))
        });
    let tilt = net.b3_world()[2].clamp(-1.0, 1.0).acos();
    checks.push(FeasibilityCheck {
        check: "ends_upright",
        segment: None,
        ok: tilt < 5f64.to_radians(),
        value: tilt,
        limit: 5f64.to_radians(),
        unit: "rad",
        message: format!(
            "the sub-rotations compose to a final thrust-axis tilt of {:.1} deg (body-fixed axes: a half turn about b2 reverses b1)",
            tilt.to_degrees()
        ),
    });
    let z_min = min_altitude_estimate(plan, v, gravity, flight);
    checks.push(FeasibilityCheck {
        check: "altitude",
        segment: None,
        ok: z_min > 0.0,
        value: flight.start_altitude_m - z_min,
        limit: flight.start_altitude_m,
        unit: "m",
        message: format!(
            "estimated drop {:.2} m from {:.2} m: climb at {:.0} % thrust, free fall (thrust averaging zero) through the maneuver and DR-1, then braking at full thrust",
            flight.start_altitude_m - z_min,
            flight.start_altitude_m,
            100.0 * flight.climb_thrust_fraction
        ),
    });
    FeasibilityReport {
        kind: "estimate",
        feasible: checks.iter().all(|c| c.ok),
        checks,
        duration_s: plan.duration_s,
        total_angle_rad: plan.total_angle_rad(),
        min_altitude_estimate_m: z_min,
    }
}

/// Lowest altitude of climb → ballistic maneuver → braking, m.
pub fn min_altitude_estimate(
    plan: &ManeuverPlan,
    v: &Vehicle,
    gravity: f64,
    flight: &FlightPlan,
) -> f64 {
    let f_max = v.max_thrust_n(gravity);
    let a_climb = flight.climb_thrust_fraction * f_max / v.mass_kg - gravity;
    let v0 = a_climb * flight.climb_s;
    let h_climb = 0.5 * a_climb * flight.climb_s * flight.climb_s;
    let t = plan.duration_s + flight.dr1_s;
    let z_end = flight.start_altitude_m + h_climb + v0 * t - 0.5 * gravity * t * t;
    let v_end = v0 - gravity * t;
    let a_brake = f_max / v.mass_kg - gravity;
    let stop = if v_end < 0.0 {
        v_end * v_end / (2.0 * a_brake)
    } else {
        0.0
    };
    // The climb itself may dip if its thrust is below hover.
    (z_end - stop).min(flight.start_altitude_m + h_climb.min(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maneuver::{Maneuver, SubRotation};
    use crate::vehicle::builtin;

    #[test]
    fn principal_axis_acceleration_matches_hand_calculation() {
        let v = builtin("crazyflie2").unwrap();
        let g = 9.81;
        // About b1 all four rotors contribute ±T_max/2 at arm d: τ = 4 d T_max/2.
        let tmax = v.max_rotor_thrust_n(g);
        let expect = 4.0 * v.moment_arm_m() * tmax / 2.0 / v.inertia_kg_m2[0];
        let got = max_angular_acceleration(&v, g, [1.0, 0.0, 0.0]);
        assert!((got - expect).abs() < 1e-9 * expect, "{got} vs {expect}");
    }

    #[test]
    fn too_fast_a_flip_fails_acceleration_and_gyro() {
        let v = builtin("crazyflie2").unwrap();
        let m = Maneuver {
            name: "x".into(),
            segments: vec![SubRotation {
                axis: [1.0, 0.0, 0.0],
                theta_g_rad: [0.5, 1.0, 0.5],
                omega_max_rad_s: 40.0,
            }],
        };
        let r = check_feasibility(&m.plan().unwrap(), &v, 9.81, &FlightPlan::default());
        assert!(!r.feasible);
        assert!(
            r.checks
                .iter()
                .any(|c| c.check == "angular_acceleration" && !c.ok)
        );
        assert!(r.checks.iter().any(|c| c.check == "gyro_range" && !c.ok));
    }

    #[test]
    fn low_start_fails_altitude() {
        let v = builtin("crazyflie2").unwrap();
        let m = Maneuver {
            name: "x".into(),
            segments: vec![SubRotation {
                axis: [1.0, 0.0, 0.0],
                theta_g_rad: [
                    std::f64::consts::PI,
                    4.0 * std::f64::consts::PI,
                    std::f64::consts::PI,
                ],
                omega_max_rad_s: 30.0,
            }],
        };
        let flight = FlightPlan {
            start_altitude_m: 0.3,
            ..Default::default()
        };
        let r = check_feasibility(&m.plan().unwrap(), &v, 9.81, &flight);
        assert!(r.checks.iter().any(|c| c.check == "altitude" && !c.ok));
    }
}
