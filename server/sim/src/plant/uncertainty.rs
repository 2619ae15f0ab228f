//! Uncertainty sets: a distribution per setting of the `truth` section
//! ([`TruthConfig`]), with its unit and a source, read from a TOML file
//! (`assets/uncertainty/*.toml`), and seeded draws of truth vehicles from it
//! for the Monte Carlo bake-off.

use std::collections::BTreeMap;

use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::truth::TruthConfig;
use crate::error::{FieldError, FieldResult};
use crate::settings::{Described, Setting, SettingKind};

/// The uncertainty sets shipped under `assets/uncertainty/`.
const BUILTIN: &[(&str, &str)] = &[(
    "crazyflie-typical",
    include_str!("../../../../assets/uncertainty/crazyflie-typical.toml"),
)];

/// Most redraws of one truncated normal component before giving up.
const MAX_REDRAWS: u32 = 1000;

/// Ids of the shipped uncertainty sets.
pub fn builtin_uncertainty_ids() -> Vec<&'static str> {
    BUILTIN.iter().map(|(id, _)| *id).collect()
}

/// A shipped uncertainty set by id.
pub fn builtin_uncertainty(id: &str) -> FieldResult<UncertaintySet> {
    let Some((_, text)) = BUILTIN.iter().find(|(i, _)| *i == id) else {
        return Err(FieldError::new(
            "uncertainty",
            format!("{id:?}"),
            format!("one of {}", builtin_uncertainty_ids().join(", ")),
        ));
    };
    UncertaintySet::from_toml(text)
}

/// Numbers given once (every component) or per component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum Components {
    One(f64),
    Each(Vec<f64>),
}

impl Components {
    fn at(&self, i: usize) -> f64 {
        match self {
            Components::One(x) => *x,
            Components::Each(v) => v.get(i).copied().unwrap_or(f64::NAN),
        }
    }
    fn len(&self) -> Option<usize> {
        match self {
            Components::One(_) => None,
            Components::Each(v) => Some(v.len()),
        }
    }
}

/// The distribution of one truth setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum Spread {
    /// Every component uniform in [low, high].
    Uniform {
        low: Components,
        high: Components,
        unit: String,
        source: String,
        #[serde(default)]
        estimate: bool,
    },
    /// Every component normal (mean, std), a draw outside the setting's
    /// range drawn again.
    Normal {
        mean: Components,
        std: Components,
        unit: String,
        source: String,
        #[serde(default)]
        estimate: bool,
    },
    /// One value (a number, numbers or a flag).
    Fixed {
        value: Value,
        unit: String,
        source: String,
        #[serde(default)]
        estimate: bool,
    },
}

impl Spread {
    fn unit(&self) -> &str {
        match self {
            Spread::Uniform { unit, .. }
            | Spread::Normal { unit, .. }
            | Spread::Fixed { unit, .. } => unit,
        }
    }
}

/// An uncertainty set: a distribution per truth setting; settings it does
/// not name keep "no error".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct UncertaintySet {
    pub title: String,
    #[serde(default)]
    pub description: String,
    pub parameters: BTreeMap<String, Spread>,
}

impl UncertaintySet {
    /// Parses and checks a TOML uncertainty file; errors name the field.
    pub fn from_toml(text: &str) -> FieldResult<UncertaintySet> {
        let set: UncertaintySet = toml::from_str(text).map_err(|e| {
            let msg = e.message().to_string();
            let field = msg
                .split('`')
                .nth(1)
                .map(str::to_string)
                .unwrap_or_else(|| "(document)".to_string());
            FieldError::new(field, "(see message)", msg)
        })?;
        set.validate()?;
        Ok(set)
    }

    /// Checks every distribution against its truth setting: the unit, the
    /// number of components, bounds inside the setting's range, flags fixed.
    pub fn validate(&self) -> FieldResult<()> {
        for (name, spread) in &self.parameters {
            let field = format!("parameters.{name}");
            let Some(s) = TruthConfig::setting(name) else {
                let names: Vec<&str> = TruthConfig::SETTINGS.iter().map(|s| s.name).collect();
                return Err(FieldError::new(
                    field,
                    "(unknown)",
                    format!("one of {}", names.join(", ")),
                ));
            };
            if spread.unit() != s.unit {
                return Err(FieldError::new(
                    format!("{field}.unit"),
                    format!("{:?}", spread.unit()),
                    format!("{:?}", s.unit),
                ));
            }
            check_spread(s, spread).map_err(|e| e.within(&field))?;
        }
        Ok(())
    }

    /// One truth drawn from the set with `rng`: every named setting drawn
    /// component by component (in the settings' order, so the same generator
    /// state gives the same truth), the others without error.
    pub fn draw<R: Rng>(&self, rng: &mut R) -> FieldResult<TruthConfig> {
        let mut value = crate::settings::serialised(&TruthConfig::default())?;
        for s in TruthConfig::SETTINGS {
            let Some(spread) = self.parameters.get(s.name) else {
                continue;
            };
            value[s.name] = draw_setting(s, spread, rng)
                .map_err(|e| e.within(&format!("parameters.{}", s.name)))?;
        }
        let truth: TruthConfig = serde_json::from_value(value)
            .map_err(|e| FieldError::new("parameters", "(draw)", e.to_string()))?;
        truth.validate()?;
        Ok(truth)
    }
}

/// Components and range of a real setting.
fn real_shape(s: &Setting) -> Option<(usize, f64, f64)> {
    match s.kind {
        SettingKind::Real { min, max, .. } => Some((s.components(), min, max)),
        _ => None,
    }
}

fn check_len(c: &Components, n: usize, what: &str) -> FieldResult<()> {
    match c.len() {
        Some(k) if k != n => Err(FieldError::new(
            what,
            format!("{k} numbers"),
            format!("one number or {n}"),
        )),
        _ => Ok(()),
    }
}

fn check_spread(s: &Setting, spread: &Spread) -> FieldResult<()> {
    match spread {
        Spread::Fixed { value, .. } => Setting {
            name: "value",
            ..*s
        }
        .check(value),
        Spread::Uniform { low, high, .. } => {
            let Some((n, min, max)) = real_shape(s) else {
                return Err(FieldError::new(
                    "distribution",
                    "\"uniform\"",
                    "\"fixed\" for a flag",
                ));
            };
            check_len(low, n, "low")?;
            check_len(high, n, "high")?;
            for i in 0..n {
                let (l, h) = (low.at(i), high.at(i));
                let range = crate::settings::range_text(min, max, false, s.unit);
                if !(l >= min && l <= max) {
                    return Err(FieldError::new(component("low", n, i), l, range));
                }
                if !(h >= l && h <= max) {
                    return Err(FieldError::new(
                        component("high", n, i),
                        h,
                        format!("at least low ({l}) and inside {range}"),
                    ));
                }
            }
            Ok(())
        }
        Spread::Normal { mean, std, .. } => {
            let Some((n, min, max)) = real_shape(s) else {
                return Err(FieldError::new(
                    "distribution",
                    "\"normal\"",
                    "\"fixed\" for a flag",
                ));
            };
            check_len(mean, n, "mean")?;
            check_len(std, n, "std")?;
            for i in 0..n {
                let (m, sd) = (mean.at(i), std.at(i));
                if !(m >= min && m <= max) {
                    return Err(FieldError::new(
                        component("mean", n, i),
                        m,
                        crate::settings::range_text(min, max, false, s.unit),
                    ));
                }
                if !(sd >= 0.0 && sd <= max - min) {
                    return Err(FieldError::new(
                        component("std", n, i),
                        sd,
                        format!("0 to {} {}", max - min, s.unit),
                    ));
                }
            }
            Ok(())
        }
    }
}

fn component(name: &str, n: usize, i: usize) -> String {
    if n == 1 {
        name.to_string()
    } else {
        format!("{name}[{i}]")
    }
}

fn draw_setting<R: Rng>(s: &Setting, spread: &Spread, rng: &mut R) -> FieldResult<Value> {
    let (n, min, max) = match spread {
        Spread::Fixed { value, .. } => return Ok(value.clone()),
        _ => real_shape(s)
            .ok_or_else(|| FieldError::new("distribution", "(not real)", "\"fixed\""))?,
    };
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        out.push(match spread {
            Spread::Uniform { low, high, .. } => {
                let (l, h) = (low.at(i), high.at(i));
                if h > l { rng.random_range(l..=h) } else { l }
            }
            Spread::Normal { mean, std, .. } => draw_normal(mean.at(i), std.at(i), min, max, rng)
                .map_err(|e| FieldError {
                field: component(&e.field, n, i),
                ..e
            })?,
            Spread::Fixed { value, .. } => return Ok(value.clone()),
        });
    }
    let scalar = matches!(s.kind, SettingKind::Real { shape, .. } if shape.is_empty());
    Ok(if scalar {
        Value::from(out[0])
    } else {
        Value::from(out)
    })
}

/// A normal draw inside [min, max], redrawn until it falls there.
fn draw_normal<R: Rng>(m: f64, sd: f64, min: f64, max: f64, rng: &mut R) -> FieldResult<f64> {
    if sd == 0.0 {
        return Ok(m);
    }
    let d = Normal::new(m, sd).map_err(|e| FieldError::new("std", sd, e.to_string()))?;
    for _ in 0..MAX_REDRAWS {
        let x = d.sample(rng);
        if (min..=max).contains(&x) {
            return Ok(x);
        }
    }
    Err(FieldError::new(
        "mean",
        m,
        format!("a normal whose draws fall inside {min}..={max} (none in {MAX_REDRAWS} draws)"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_pcg::Pcg64Mcg;

    #[test]
    fn shipped_set_parses_and_covers_every_truth_setting() {
        let set = builtin_uncertainty("crazyflie-typical").unwrap();
        for s in TruthConfig::SETTINGS {
            let p = set
                .parameters
                .get(s.name)
                .unwrap_or_else(|| panic!("{} missing", s.name));
            match p {
                Spread::Uniform { source, .. }
                | Spread::Normal { source, .. }
                | Spread::Fixed { source, .. } => {
                    assert!(source.len() > 20, "{}: a source or reasoning", s.name)
                }
            }
        }
    }

    #[test]
    fn same_seed_same_draws_and_draws_stay_in_range() {
        let set = builtin_uncertainty("crazyflie-typical").unwrap();
        let draws = |seed| {
            let mut rng = Pcg64Mcg::seed_from_u64(seed);
            (0..50)
                .map(|_| set.draw(&mut rng).unwrap())
                .collect::<Vec<_>>()
        };
        let a = draws(7);
        assert_eq!(a, draws(7));
        assert_ne!(a, draws(8));
        for t in &a {
            t.validate().unwrap();
            assert!((0.95..=1.45).contains(&t.inertia_scale[0]));
            assert!((0.05..=0.2).contains(&t.battery_sag_fraction));
            assert!(t.edgewise_inflow && t.rotor_gyroscopic);
        }
        // The draws spread: not one value repeated.
        assert!(a.windows(2).all(|w| w[0].mass_scale != w[1].mass_scale));
    }

    #[test]
    fn bad_files_are_refused_by_field() {
        let head = "title = \"t\"\n[parameters.mass_scale]\nsource = \"s\"\n";
        let cases = [
            (
                "unit = \"kg\"\ndistribution = \"fixed\"\nvalue = 1.0\n",
                "parameters.mass_scale.unit",
            ),
            (
                "unit = \"\"\ndistribution = \"uniform\"\nlow = 0.1\nhigh = 1.0\n",
                "parameters.mass_scale.low",
            ),
            (
                "unit = \"\"\ndistribution = \"uniform\"\nlow = 1.2\nhigh = 1.1\n",
                "parameters.mass_scale.high",
            ),
            (
                "unit = \"\"\ndistribution = \"normal\"\nmean = 1.0\nstd = -1.0\n",
                "parameters.mass_scale.std",
            ),
            (
                "unit = \"\"\ndistribution = \"fixed\"\nvalue = 9.0\n",
                "parameters.mass_scale.value",
            ),
        ];
        for (body, field) in cases {
            let e = UncertaintySet::from_toml(&format!("{head}{body}")).unwrap_err();
            assert_eq!(e.field, field, "{body}: {e:?}");
        }
        let e = UncertaintySet::from_toml("title = \"t\"\n[parameters.wingspan]\nunit = \"m\"\nsource = \"s\"\ndistribution = \"fixed\"\nvalue = 1.0\n").unwrap_err();
        assert_eq!(e.field, "parameters.wingspan");
        let e = UncertaintySet::from_toml("title = \"t\"\n[parameters.com_offset_m]\nunit = \"m\"\nsource = \"s\"\ndistribution = \"uniform\"\nlow = [0.0, 0.0]\nhigh = 0.001\n").unwrap_err();
        assert_eq!(e.field, "parameters.com_offset_m.low");
    }
}
