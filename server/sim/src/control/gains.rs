//! The catalogue of controllers and their gains, with units, ranges and
//! defaults: the API serves it and the front end builds its forms from it.
//! It is derived from each gains type's [`Described::SETTINGS`] (the same
//! description validation uses) and the defaults for the vehicle asked about.

use serde::Serialize;
use serde_json::Value;

use super::{ControllerConfig, GainSet, LinearGains, RegularGains, gain_sets};
use crate::settings::{Described, SettingInfo, SettingKind, describe};
use crate::vehicle::Vehicle;

/// One numeric gain (scalar or per-axis vector) with its unit and allowed range.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GainSpec {
    /// Field name in the controller's JSON.
    pub name: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    /// 1 for a scalar, 3 for a per-axis diagonal.
    pub len: usize,
    pub min: f64,
    pub max: f64,
    /// True when `min` itself is not allowed.
    pub min_exclusive: bool,
    /// True for a whole number.
    pub integer: bool,
    /// Default for the vehicle asked about.
    pub default: Vec<f64>,
    /// True when the gain spans decades and wants a logarithmic slider.
    pub log_scale: bool,
    pub doc: &'static str,
    pub equation: &'static str,
}

/// One controller of the catalogue.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ControllerInfo {
    pub kind: &'static str,
    pub label: &'static str,
    /// "aerobatic" or "regular".
    pub role: &'static str,
    pub equation: &'static str,
    /// The numeric gains (sliders).
    pub gains: Vec<GainSpec>,
    /// The other settings (choices such as the torque observer or the axes
    /// a design flies), with their options and defaults.
    pub options: Vec<SettingInfo>,
    /// The named gain sets of this kind, the default first, each with how
    /// its numbers were found (empty for the regular-flight PIDs).
    pub gain_sets: Vec<GainSet>,
}

impl LinearGains {
    /// The catalogue default for a vehicle: tuned by the docs/adaptive.md §8
    /// method on the Crazyflie 2.0 (docs/adaptive.md, "Baselines"), in units
    /// of each axis' J so that both Crazyflies get the same closed-loop poles.
    pub fn default_for(v: &Vehicle) -> LinearGains {
        let j = v.inertia_kg_m2;
        LinearGains {
            k_p: j.map(|x| TUNED_LINEAR_K_P_J * x),
            k_i: j.map(|x| TUNED_LINEAR_K_I_J * x),
            lambda_per_s: TUNED_LINEAR_LAMBDA_PER_S,
        }
    }

    /// The `"seed-style"` set: the hand-picked baseline K_P = 200 J,
    /// K_I = 1 J, λ = 120 1/s, chosen inside the seed's Table 3.1 ranges in
    /// the spirit of its heuristic gains (docs/simulator.md, "Default gains").
    pub fn seed_style(v: &Vehicle) -> LinearGains {
        let j = v.inertia_kg_m2;
        LinearGains {
            k_p: j.map(|x| 200.0 * x),
            k_i: j.map(|x| 1.0 * x),
            lambda_per_s: 120.0,
        }
    }
}

/// The tuned linear default in units of J (docs/adaptive.md, "Baselines").
const TUNED_LINEAR_K_P_J: f64 = 320.0;
const TUNED_LINEAR_K_I_J: f64 = 10.0;
const TUNED_LINEAR_LAMBDA_PER_S: f64 = 30.0;

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => n.as_f64().into_iter().collect(),
        _ => Vec::new(),
    }
}

/// Splits described settings into numeric gains and other options.
pub(crate) fn entry<T: Described>(
    kind: &'static str,
    label: &'static str,
    role: &'static str,
    equation: &'static str,
    defaults: &T,
) -> ControllerInfo {
    let mut gains = Vec::new();
    let mut options = Vec::new();
    for info in describe(defaults) {
        let s = info.setting;
        let (min, max, min_exclusive, integer, log_scale) = match s.kind {
            SettingKind::Real {
                min,
                max,
                min_exclusive,
                log_scale,
                ..
            } => (min, max, min_exclusive, false, log_scale),
            SettingKind::Integer { min, max } => (min as f64, max as f64, false, true, false),
            SettingKind::Flag | SettingKind::Choice { .. } => {
                options.push(info);
                continue;
            }
        };
        gains.push(GainSpec {
            name: s.name,
            label: s.label,
            unit: s.unit,
            len: info.len,
            min,
            max,
            min_exclusive,
            integer,
            default: numbers(&info.default),
            log_scale,
            doc: s.doc,
            equation: s.equation,
        });
    }
    ControllerInfo {
        kind,
        label,
        role,
        equation,
        gains,
        options,
        gain_sets: Vec::new(),
    }
}

/// Every controller with its gains and the defaults for `v`.
pub fn controller_catalog(v: &Vehicle, gravity_m_s2: f64) -> Vec<ControllerInfo> {
    let mut out: Vec<ControllerInfo> = ControllerConfig::defaults_for(v)
        .iter()
        .map(|c| match c {
            ControllerConfig::Linear(g) => entry(
                c.kind(),
                "Linear aerobatic controller",
                "aerobatic",
                "(2.12)",
                g,
            ),
            ControllerConfig::Backstepping(g) => {
                entry(c.kind(), "Backstepping (LTI lag)", "aerobatic", "(4.28)", g)
            }
            ControllerConfig::Geometric(g) => entry(
                c.kind(),
                "Geometric tracking on SO(3) (Lee et al. 2010)",
                "aerobatic",
                "Lee, Leok, McClamroch (CDC 2010), eq. (16)",
                g,
            ),
            ControllerConfig::Adaptive(g) => entry(
                c.kind(),
                "Nonlinear adaptive without torque measurement",
                "aerobatic",
                "(4.31)–(4.46)",
                g,
            ),
            ControllerConfig::Lyapunov(g) => entry(
                c.kind(),
                "Lyapunov-based adaptive (torque feedback)",
                "aerobatic",
                "(5.15)–(5.27)",
                g,
            ),
            ControllerConfig::Modular(g) => entry(
                c.kind(),
                "Modular adaptive (torque feedback)",
                "aerobatic",
                "(5.34)–(5.48)",
                g,
            ),
        })
        .collect();
    out.push(entry(
        "regular",
        "Regular-flight PIDs",
        "regular",
        "(2.10)-(2.11)",
        &RegularGains::for_vehicle(v, gravity_m_s2),
    ));
    let sets = gain_sets(v);
    for info in &mut out {
        info.gain_sets = sets
            .iter()
            .filter(|s| s.kind == info.kind)
            .cloned()
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ModularGains;
    use crate::settings::member_names;
    use crate::vehicle::builtin;

    /// Every serde field of every gains type is described, and nothing else.
    #[test]
    fn settings_cover_every_serde_field_of_every_controller() {
        let v = builtin("crazyflie2").expect("shipped");
        let mut configs: Vec<(String, Value, Vec<&str>)> = ControllerConfig::defaults_for(&v)
            .iter()
            .map(|c| {
                let names = ControllerConfig::settings_of(c.kind())
                    .expect("described")
                    .iter()
                    .map(|s| s.name)
                    .collect();
                (
                    c.kind().to_string(),
                    serde_json::to_value(c).expect("serialisable"),
                    names,
                )
            })
            .collect();
        configs.push((
            "regular".into(),
            serde_json::to_value(RegularGains::for_vehicle(&v, 9.8)).expect("serialisable"),
            RegularGains::SETTINGS.iter().map(|s| s.name).collect(),
        ));
        for (kind, value, described) in configs {
            let mut fields = member_names(&value, &["kind"]);
            fields.sort();
            let mut described: Vec<String> = described.iter().map(|s| s.to_string()).collect();
            described.sort();
            assert_eq!(fields, described, "{kind}: serde fields vs settings");
        }
    }

    #[test]
    fn catalogue_defaults_pass_their_own_validation_and_sit_in_range() {
        let v = builtin("crazyflie2").expect("shipped");
        for c in ControllerConfig::defaults_for(&v) {
            c.validate().expect("defaults valid");
        }
        for info in controller_catalog(&v, 9.8) {
            for g in &info.gains {
                assert_eq!(g.default.len(), g.len, "{}.{}", info.kind, g.name);
                for &d in &g.default {
                    assert!(
                        d >= g.min && d <= g.max && !(g.min_exclusive && d == g.min),
                        "{}.{} default {d} outside {}..{}",
                        info.kind,
                        g.name,
                        g.min,
                        g.max
                    );
                }
            }
        }
    }

    /// The modular design's torque-error gain is K4: its errors are named
    /// `k4[i]` (they were reported as `k3[i]`), and the catalogue lists `k4`.
    #[test]
    fn modular_k4_errors_name_k4() {
        let v = builtin("crazyflie2").expect("shipped");
        let mut g = ModularGains::default_for(v.inertia_kg_m2, v.motor_time_constant_s);
        g.k4[1] = -1.0;
        let e = ControllerConfig::Modular(g)
            .validate()
            .expect_err("negative K4 refused");
        assert_eq!(e.field, "k4[1]");
        assert_eq!(e.allowed, "0 to 10000 1/s");
        let cat = controller_catalog(&v, 9.8);
        let modular = cat.iter().find(|c| c.kind == "modular").expect("listed");
        assert!(
            modular
                .gains
                .iter()
                .any(|g| g.name == "k4" && g.label == "K4")
        );
        assert!(!modular.gains.iter().any(|g| g.name == "k3"));
    }

    /// Validation refuses exactly outside the range the catalogue states,
    /// for every numeric gain of every controller (both ends, every component).
    #[test]
    fn validation_and_catalogue_ranges_agree() {
        let v = builtin("crazyflie2").expect("shipped");
        for c in ControllerConfig::defaults_for(&v) {
            let base = serde_json::to_value(&c).expect("serialisable");
            let info = controller_catalog(&v, 9.8)
                .into_iter()
                .find(|i| i.kind == c.kind())
                .expect("listed");
            for g in &info.gains {
                for i in 0..g.len {
                    let set = |x: f64| {
                        let mut doc = base.clone();
                        let slot = if g.len == 1 {
                            &mut doc[g.name]
                        } else {
                            &mut doc[g.name][i]
                        };
                        *slot = if g.integer {
                            serde_json::json!(x as u64)
                        } else {
                            serde_json::json!(x)
                        };
                        serde_json::from_value::<ControllerConfig>(doc)
                            .map(|c| c.validate())
                            .unwrap_or_else(|e| panic!("{}.{}: {e}", c.kind(), g.name))
                    };
                    let above = if g.integer {
                        g.max + 1.0
                    } else if g.max == 0.0 {
                        1.0
                    } else {
                        g.max * 1.5
                    };
                    let e = set(above).expect_err("above max refused");
                    let want = if g.len == 1 {
                        g.name.to_string()
                    } else {
                        format!("{}[{i}]", g.name)
                    };
                    assert_eq!(e.field, want, "{}: above max", c.kind());
                    let below = if g.integer {
                        g.min - 1.0
                    } else if g.min_exclusive {
                        g.min
                    } else if g.min == 0.0 {
                        -1.0
                    } else {
                        g.min - g.min.abs()
                    };
                    let e = set(below).expect_err("below min refused");
                    assert_eq!(e.field, want, "{}: below min", c.kind());
                }
            }
        }
    }
}
