//! The catalogue of controllers and their gains, with units, ranges and
//! defaults: the API serves it and the front end builds its forms from it.

use serde::Serialize;

use super::{BacksteppingGains, GeometricGains, LinearGains, RegularGains};
use crate::vehicle::Vehicle;

/// One gain (scalar or per-axis vector) with its unit and allowed range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainSpec {
    /// Field name in the controller's JSON.
    pub name: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    /// 1 for a scalar, 3 for a per-axis diagonal.
    pub len: usize,
    pub min: f64,
    pub max: f64,
    /// Default for the vehicle asked about.
    pub default: Vec<f64>,
    /// True when the gain spans decades and wants a logarithmic slider.
    pub log_scale: bool,
    pub doc: &'static str,
}

/// One controller of the catalogue.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerInfo {
    pub kind: &'static str,
    pub label: &'static str,
    /// "aerobatic" or "regular".
    pub role: &'static str,
    pub equation: &'static str,
    pub gains: Vec<GainSpec>,
}

impl LinearGains {
    /// Defaults for a vehicle: chosen inside the seed's Table 3.1 ranges and
    /// tuned on the simulator (see docs/simulator.md, "Default gains").
    pub fn default_for(v: &Vehicle) -> LinearGains {
        let j = v.inertia_kg_m2;
        // Scale with inertia so both Crazyflies get the same closed-loop poles.
        LinearGains {
            kp: j.map(|x| 200.0 * x),
            ki: j.map(|x| 1.0 * x),
            lambda: 120.0,
        }
    }
}

/// Every controller with its gains and the defaults for `v`.
pub fn controller_catalog(v: &Vehicle, gravity_m_s2: f64) -> Vec<ControllerInfo> {
    let lin = LinearGains::default_for(v);
    let bs = BacksteppingGains::default_for(v.inertia_kg_m2, v.motor_time_constant_s);
    let geo = GeometricGains::default_for(v.inertia_kg_m2);
    let g3 = |name, label, unit, min, max, default: [f64; 3], log_scale, doc| GainSpec {
        name,
        label,
        unit,
        len: 3,
        min,
        max,
        default: default.to_vec(),
        log_scale,
        doc,
    };
    let reg = RegularGains::for_vehicle(v, gravity_m_s2);
    vec![
        ControllerInfo {
            kind: "linear",
            label: "Linear aerobatic controller",
            role: "aerobatic",
            equation: "(2.12)",
            gains: vec![
                GainSpec {
                    name: "kp",
                    label: "K_P",
                    unit: "N*m*s/rad",
                    len: 3,
                    min: 0.0,
                    max: 1.0,
                    default: lin.kp.to_vec(),
                    log_scale: true,
                    doc: "angular-velocity error gain",
                },
                GainSpec {
                    name: "ki",
                    label: "K_I",
                    unit: "kg*m^2",
                    len: 3,
                    min: 0.0,
                    max: 0.01,
                    default: lin.ki.to_vec(),
                    log_scale: true,
                    doc: "filtered angular-acceleration error gain",
                },
                GainSpec {
                    name: "lambda",
                    label: "λ",
                    unit: "1/s",
                    len: 1,
                    min: 0.0,
                    max: 5000.0,
                    default: vec![lin.lambda],
                    log_scale: true,
                    doc: "pole of the filter λs/(s+λ); must be > 0",
                },
            ],
        },
        ControllerInfo {
            kind: "backstepping",
            label: "Backstepping (LTI lag)",
            role: "aerobatic",
            equation: "(4.28)",
            gains: vec![
                g3(
                    "k1",
                    "K1",
                    "N*m*s/rad",
                    0.0,
                    1.0,
                    bs.k1,
                    true,
                    "angular-velocity error gain",
                ),
                g3(
                    "k2",
                    "K2",
                    "N*m/rad",
                    0.0,
                    100.0,
                    bs.k2,
                    true,
                    "filter-state input gain",
                ),
                GainSpec {
                    name: "lambda",
                    label: "λ",
                    unit: "1/s",
                    len: 1,
                    min: 0.0,
                    max: 5000.0,
                    default: vec![bs.lambda],
                    log_scale: true,
                    doc: "filter pole; must be > 0",
                },
                g3(
                    "q2_inv",
                    "Q2⁻¹",
                    "N*m/rad",
                    0.0,
                    100.0,
                    bs.q2_inv,
                    true,
                    "coupling of e_ω into the torque loop",
                ),
                g3(
                    "k3",
                    "K3",
                    "1/s",
                    0.0,
                    10000.0,
                    bs.k3,
                    true,
                    "torque-error gain",
                ),
                g3(
                    "a_nominal",
                    "A (nominal)",
                    "1/s",
                    0.0,
                    10000.0,
                    bs.a_nominal,
                    true,
                    "identified actuator lag; must be > 0",
                ),
                g3(
                    "b_nominal",
                    "B (nominal)",
                    "1/s",
                    0.0,
                    10000.0,
                    bs.b_nominal,
                    true,
                    "identified actuator gain; must be > 0",
                ),
            ],
        },
        ControllerInfo {
            kind: "geometric",
            label: "Geometric tracking on SO(3) (Lee et al. 2010)",
            role: "aerobatic",
            equation: "Lee, Leok, McClamroch (CDC 2010), eq. (16)",
            gains: vec![
                g3(
                    "k_r",
                    "k_R",
                    "N*m/rad",
                    0.0,
                    100.0,
                    geo.k_r,
                    true,
                    "attitude error gain",
                ),
                g3(
                    "k_omega",
                    "k_Ω",
                    "N*m*s/rad",
                    0.0,
                    100.0,
                    geo.k_omega,
                    true,
                    "angular-velocity error gain",
                ),
            ],
        },
        ControllerInfo {
            kind: "regular",
            label: "Regular-flight PIDs",
            role: "regular",
            equation: "(2.10)-(2.11)",
            gains: vec![
                GainSpec {
                    name: "att_kp",
                    label: "attitude k_p",
                    unit: "N*m/rad",
                    len: 3,
                    min: 0.0,
                    max: 10.0,
                    default: reg.att_kp.to_vec(),
                    log_scale: true,
                    doc: "roll, pitch, yaw",
                },
                GainSpec {
                    name: "att_kd",
                    label: "attitude k_d",
                    unit: "N*m*s/rad",
                    len: 3,
                    min: 0.0,
                    max: 10.0,
                    default: reg.att_kd.to_vec(),
                    log_scale: true,
                    doc: "on body rates",
                },
                GainSpec {
                    name: "att_ki",
                    label: "attitude k_i",
                    unit: "N*m/(rad*s)",
                    len: 3,
                    min: 0.0,
                    max: 10.0,
                    default: reg.att_ki.to_vec(),
                    log_scale: true,
                    doc: "integral",
                },
                GainSpec {
                    name: "z_kp",
                    label: "altitude k_p",
                    unit: "N/m",
                    len: 1,
                    min: 0.0,
                    max: 1000.0,
                    default: vec![reg.z_kp],
                    log_scale: true,
                    doc: "",
                },
                GainSpec {
                    name: "z_kd",
                    label: "altitude k_d",
                    unit: "N*s/m",
                    len: 1,
                    min: 0.0,
                    max: 1000.0,
                    default: vec![reg.z_kd],
                    log_scale: true,
                    doc: "",
                },
                GainSpec {
                    name: "z_ki",
                    label: "altitude k_i",
                    unit: "N/(m*s)",
                    len: 1,
                    min: 0.0,
                    max: 1000.0,
                    default: vec![reg.z_ki],
                    log_scale: true,
                    doc: "",
                },
                GainSpec {
                    name: "xy_kp",
                    label: "horizontal k_p",
                    unit: "rad/m",
                    len: 1,
                    min: 0.0,
                    max: 10.0,
                    default: vec![reg.xy_kp],
                    log_scale: false,
                    doc: "ideal sensors only",
                },
                GainSpec {
                    name: "xy_kd",
                    label: "horizontal k_d",
                    unit: "rad*s/m",
                    len: 1,
                    min: 0.0,
                    max: 10.0,
                    default: vec![reg.xy_kd],
                    log_scale: false,
                    doc: "ideal sensors only",
                },
                GainSpec {
                    name: "xy_ki",
                    label: "horizontal k_i",
                    unit: "rad/(m*s)",
                    len: 1,
                    min: 0.0,
                    max: 10.0,
                    default: vec![reg.xy_ki],
                    log_scale: false,
                    doc: "ideal sensors only",
                },
            ],
        },
    ]
}
