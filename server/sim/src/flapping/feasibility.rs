//! Feasibility of a flight plan on a flapping-wing robot, from closed-form
//! models (each check's message says which), not a simulation: lift against
//! weight (and the tether's), yaw authority where the plan asks for yaw
//! feedback, and for each flip the climb thrust, the torque authority left
//! at it, the angular acceleration against the drive's torque authority at
//! the flip thrust, the altitude left after the rotation and the attitude
//! lag of the motion-capture estimate. `first_failure` names what fails first in the order of the
//! flight.

use serde::Serialize;

use super::actuation::WingMap;
use super::body::FlapperPlantConfig;
use super::control::{FlapperControllerConfig, YawMode};
use super::mocap::MocapConfig;
use super::plan::Timeline;
use super::vehicle::Flapper;
use crate::maneuver::FeasibilityCheck;
use crate::math::{hadamard, norm};

/// Rule of thumb for the attitude lag check: the estimate may trail the
/// true attitude by at most this angle at ω_max, rad (30°).
pub const MAX_ATTITUDE_LAG_RAD: f64 = std::f64::consts::FRAC_PI_6;

/// All checks of one plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperFeasibility {
    /// Always `"estimate"`: closed-form models, not a simulation.
    pub kind: &'static str,
    pub feasible: bool,
    /// The message of the first failing check, in flight order.
    pub first_failure: Option<String>,
    pub checks: Vec<FeasibilityCheck>,
}

fn check(
    name: &'static str,
    segment: Option<usize>,
    ok: bool,
    value: f64,
    limit: f64,
    unit: &'static str,
    message: String,
) -> FeasibilityCheck {
    FeasibilityCheck {
        check: name,
        segment,
        ok,
        value,
        limit,
        unit,
        message,
    }
}

/// Runs every check of `plan` for robot `v`.
pub fn check_flapper(
    v: &Flapper,
    plant: &FlapperPlantConfig,
    sensors: &MocapConfig,
    controller: &FlapperControllerConfig,
    plan: &Timeline,
) -> FlapperFeasibility {
    let g = plant.gravity_m_s2;
    let map = WingMap::new(v);
    let max_thrust = map.max_thrust_n();
    let tether_n = if plant.tether.enabled {
        plant.tether.mass_per_length_kg_m * g * plan.max_altitude_m
    } else {
        0.0
    };
    let weight = v.weight_n(g) + tether_n;
    let mut checks = vec![check(
        "lift",
        None,
        weight < max_thrust,
        weight,
        max_thrust,
        "N",
        format!(
            "weight{} {:.3} mN against the maximum lift {:.3} mN (Table 6.1)",
            if tether_n > 0.0 {
                " with the hanging tether"
            } else {
                ""
            },
            weight * 1e3,
            max_thrust * 1e3
        ),
    )];
    if let FlapperControllerConfig::Position(p) = controller
        && p.yaw == YawMode::Hold
    {
        let yaw = map.torque_authority(v.weight_n(g), 2);
        checks.push(check(
            "yaw_authority",
            None,
            yaw > 0.0,
            0.0,
            yaw,
            "N*m",
            if yaw > 0.0 {
                format!("yaw torque authority at hover {yaw:.3e} N·m")
            } else {
                "no yaw torque (the seed, Chapter 6.1.1): yaw feedback cannot act; fly ψ_d = ψ"
                    .to_string()
            },
        ));
    }
    let climbs = plan.climbs();
    for (k, r) in plan.rotations().iter().enumerate() {
        let seg = Some(r.segment);
        let (climb_s, climb_frac) = climbs.get(k).copied().unwrap_or((0.0, 0.0));
        let climb_f = climb_frac * max_thrust;
        if climb_s > 0.0 {
            checks.push(check(
                "climb_thrust",
                seg,
                climb_f > weight,
                weight,
                climb_f,
                "N",
                format!(
                    "climb thrust {:.3} mN against the weight {:.3} mN",
                    climb_f * 1e3,
                    weight * 1e3
                ),
            ));
        }
        // The climb holds the attitude too: at the climb thrust the drive must
        // keep some torque authority about b1 and b2 (at full lift it has none,
        // and each channel's clipping then takes lift and torque alike).
        if climb_s > 0.0 {
            let authority = map
                .torque_authority(climb_f, 0)
                .min(map.torque_authority(climb_f, 1));
            checks.push(check(
                "climb_authority",
                seg,
                authority > 0.0,
                authority,
                map.torque_authority(v.weight_n(g), 0)
                    .min(map.torque_authority(v.weight_n(g), 1)),
                "N*m",
                format!(
                    "roll and pitch torque authority left at the climb thrust: {authority:.2e} N·m (at hover {:.2e} N·m); none at full lift",
                    map.torque_authority(v.weight_n(g), 0)
                        .min(map.torque_authority(v.weight_n(g), 1))
                ),
            ));
        }
        let flip_f = r.thrust_fraction * max_thrust;
        let need = hadamard(v.inertia_kg_m2, r.axis);
        let s = map.torque_scale_limit(flip_f, need);
        checks.push(check(
            "angular_acceleration",
            seg,
            r.peak_acceleration_rad_s2 <= s,
            r.peak_acceleration_rad_s2,
            s,
            "rad/s^2",
            format!(
                "peak ω̇_d = (3/4) ω_max²/θ_g = {:.0} rad/s² against {:.0} rad/s² the drive reaches about the axis at the flip thrust ({:.3} mN){}",
                r.peak_acceleration_rad_s2,
                s,
                flip_f * 1e3,
                if v.wings == 2 && r.axis[2] != 0.0 {
                    "; RoboBee has no yaw torque"
                } else {
                    ""
                }
            ),
        ));
        // Vertical motion: climb at (f_c/m − g) from rest, level (the wing
        // drag acts on in-plane velocity only), then the thrust turns with the
        // rotation: vertical part f (b3·n3), and the wing drag on the in-plane
        // part of the climb rate, −(b_w/m)(1 − (b3·n3)²) ż when the plant's
        // damping is on.
        let m = v.mass_kg;
        let drag = if plant.aero_damping {
            v.wing_drag_n_s_per_m
        } else {
            0.0
        };
        let a_c = climb_f / m - g;
        let mut z = 0.5 * a_c * climb_s * climb_s;
        let mut w = a_c * climb_s;
        let mut lowest = z;
        let n = 2000;
        let dt = r.duration_s / n as f64;
        // b3·n3 after a turn θ about a body axis a from level: cos θ + (1 − cos θ) a3².
        let a3 = r.axis[2] / norm(r.axis);
        for i in 0..n {
            let t = (i as f64 + 0.5) * dt;
            let c = rotation_angle(plan, r.start_s + t).cos();
            let vertical = c + (1.0 - c) * a3 * a3;
            w += (flip_f * vertical / m - g - drag / m * (1.0 - vertical * vertical) * w) * dt;
            z += w * dt;
            lowest = lowest.min(z);
        }
        let start_alt = plan.reference(r.start_s - 1e-9).pos_m[2];
        let min_alt = start_alt + lowest;
        checks.push(check(
            "altitude",
            seg,
            min_alt > 0.0,
            -lowest,
            start_alt,
            "m",
            format!(
                "estimated altitude change over the climb and rotation {:+.3} m from {:.3} m: lowest {:.3} m (point mass, thrust along the rotating b3, wing drag on the in-plane climb rate)",
                z, start_alt, min_alt
            ),
        ));
        let lag = sensors.latency_s + 1.0 / sensors.mu_rad_s;
        let lag_angle = r.omega_max_rad_s * lag;
        checks.push(check(
            "attitude_lag",
            seg,
            sensors.ideal || lag_angle <= MAX_ATTITUDE_LAG_RAD,
            lag_angle,
            MAX_ATTITUDE_LAG_RAD,
            "rad",
            format!(
                "ω_max × (latency + 1/μ) = {:.2} rad of attitude lag at the plateau speed; rule of thumb: at most 30° (0.52 rad)",
                lag_angle
            ),
        ));
    }
    let first_failure = checks.iter().find(|c| !c.ok).map(|c| c.message.clone());
    FlapperFeasibility {
        kind: "estimate",
        feasible: first_failure.is_none(),
        first_failure,
        checks,
    }
}

/// Angle the plan's desired attitude has turned through at `t_s` during a
/// rotation, folded into [0, π], rad.
fn rotation_angle(plan: &Timeline, t_s: f64) -> f64 {
    match plan.command(t_s, 1.0, crate::math::Quat::IDENTITY) {
        super::control::Command::Attitude { q_d, .. } => q_d.angle(),
        _ => 0.0,
    }
}
