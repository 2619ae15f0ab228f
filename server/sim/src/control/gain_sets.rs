//! Named gain sets and where their numbers come from. Every controller kind
//! has its catalogue default (`"default"`); some keep an alternative set by
//! name — the linear controller's hand-picked `"seed-style"` baseline, the
//! geometric controller's `"formula"` gains. A bake-off row, the catalogue
//! and the CLI say which set flew and how it was found, so a comparison
//! never rests on an unnamed choice of gains.
//!
//! A set is chosen as `kind` (the default) or `kind:set`
//! (`"linear:seed-style"`), in `aerobat compare --controllers` and in
//! `POST /api/compare`.

use serde::Serialize;

use super::{ControllerConfig, GeometricGains, LinearGains};
use crate::error::{FieldError, FieldResult};
use crate::vehicle::Vehicle;

/// The name of every kind's catalogue default.
pub const DEFAULT_SET: &str = "default";
/// What a bake-off row says of gains that match no named set.
pub const CUSTOM_SET: &str = "custom";
const CUSTOM_SOURCE: &str = "user-supplied gains (not a catalogue set)";

/// "tuned by the docs/adaptive.md §8 method", the stages named by `$stages`
/// (empty: all of them), and the conditions every tuned default shares.
macro_rules! tuned_section_8 {
    ($stages:literal) => {
        concat!(
            "tuned by the docs/adaptive.md §8 method",
            $stages,
            " (rotor plant, real sensors, seed 1; triple flip, cobra, mixed flip; LTV-4/LTV-5 screen), \
             on the Crazyflie 2.0 and scaled by J for other vehicles"
        )
    };
}

/// One named set of gains of one controller kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GainSet {
    /// The controller kind.
    pub kind: &'static str,
    /// `"default"` or the set's own name (`"seed-style"`, `"formula"`).
    pub name: &'static str,
    /// How the numbers were found, one sentence.
    pub source: &'static str,
    /// The whole controller configuration for the vehicle asked about.
    pub config: ControllerConfig,
}

/// How each kind's catalogue default was found.
pub fn default_source(kind: &str) -> &'static str {
    match kind {
        "linear" => tuned_section_8!(", stage A over K_P, K_I (units of J, every axis) and λ"),
        "geometric" => tuned_section_8!(", stage A over k_R, k_Ω (units of J, every axis)"),
        _ => tuned_section_8!(""),
    }
}

/// Every named set for `v`: each kind's default (in the catalogue's order),
/// then the alternatives.
pub fn gain_sets(v: &Vehicle) -> Vec<GainSet> {
    let mut out: Vec<GainSet> = ControllerConfig::defaults_for(v)
        .into_iter()
        .map(|c| GainSet {
            kind: c.kind(),
            name: DEFAULT_SET,
            source: default_source(c.kind()),
            config: c,
        })
        .collect();
    out.push(GainSet {
        kind: "linear",
        name: "seed-style",
        source: "seed-style: hand-picked in the spirit of the seed's heuristic gains, K_P = 200 J, \
                 K_I = 1 J, λ = 120 1/s (a middle value of its own former grid, docs/simulator.md); not tuned",
        config: ControllerConfig::Linear(LinearGains::seed_style(v)),
    });
    out.push(GainSet {
        kind: "geometric",
        name: "formula",
        source: "formula: k_Ω = 200 J (the seed-style linear K_P), k_R = 2500 J, i.e. ω_n = 50 rad/s, \
                 ζ = 2 about each axis; not tuned",
        config: ControllerConfig::Geometric(GeometricGains::formula(v.inertia_kg_m2)),
    });
    out
}

/// The configuration chosen by `spec`: `kind` (its default) or `kind:set`.
/// An unknown kind or set is an error naming `field` and the choices.
pub fn choose(spec: &str, v: &Vehicle, field: &str) -> FieldResult<ControllerConfig> {
    let (kind, set) = spec.split_once(':').unwrap_or((spec, DEFAULT_SET));
    let sets = gain_sets(v);
    sets.iter()
        .find(|s| s.kind == kind && s.name == set)
        .map(|s| s.config.clone())
        .ok_or_else(|| {
            let choices: Vec<String> = sets
                .iter()
                .map(|s| {
                    if s.name == DEFAULT_SET {
                        s.kind.to_string()
                    } else {
                        format!("{}:{}", s.kind, s.name)
                    }
                })
                .collect();
            FieldError::new(
                field,
                format!("{spec:?}"),
                format!("one of {}", choices.join(", ")),
            )
        })
}

/// The set `c` is (name and source), or `"custom"` when its gains match no
/// named set of `v`.
pub fn provenance(c: &ControllerConfig, v: &Vehicle) -> (String, String) {
    gain_sets(v)
        .into_iter()
        .find(|s| &s.config == c)
        .map(|s| (s.name.to_string(), s.source.to_string()))
        .unwrap_or_else(|| (CUSTOM_SET.to_string(), CUSTOM_SOURCE.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    #[test]
    fn every_kind_has_a_default_and_sets_are_found_by_name() {
        let v = builtin("crazyflie2").expect("shipped");
        for c in ControllerConfig::defaults_for(&v) {
            assert_eq!(choose(c.kind(), &v, "controllers").expect("default"), c);
            let (name, source) = provenance(&c, &v);
            assert_eq!(name, DEFAULT_SET);
            assert!(source.starts_with("tuned"), "{}: {source}", c.kind());
        }
        let seed = choose("linear:seed-style", &v, "controllers").expect("named");
        assert_eq!(seed, ControllerConfig::Linear(LinearGains::seed_style(&v)));
        assert_ne!(seed, ControllerConfig::Linear(LinearGains::default_for(&v)));
        assert_eq!(provenance(&seed, &v).0, "seed-style");
        let f = choose("geometric:formula", &v, "controllers").expect("named");
        assert_eq!(provenance(&f, &v).0, "formula");
        for c in gain_sets(&v) {
            c.config.validate().expect("every named set is valid");
        }
    }

    #[test]
    fn unknown_sets_are_refused_naming_the_field_and_custom_gains_are_custom() {
        let v = builtin("crazyflie2").expect("shipped");
        let e = choose("linear:best", &v, "controllers[1]").expect_err("no such set");
        assert_eq!(e.field, "controllers[1]");
        assert!(e.allowed.contains("linear:seed-style"), "{}", e.allowed);
        assert!(choose("pid", &v, "controllers").is_err());
        let mut g = LinearGains::default_for(&v);
        g.k_p[0] *= 1.01;
        assert_eq!(provenance(&ControllerConfig::Linear(g), &v).0, CUSTOM_SET);
    }
}
