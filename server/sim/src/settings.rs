//! One description per setting. Every configurable quantity of a run —
//! a controller gain, a plant, sensor, flight-plan or loop-rate setting —
//! is described once, next to the type it configures, by a [`Setting`]:
//! its name in the JSON, label, unit, allowed range (or options), whether a
//! slider wants a logarithmic scale, a line of documentation and the
//! equation it enters. Validation ([`validate`]) and the catalogue the API
//! serves (the front end builds its forms from it) are both derived from
//! that one description, so they cannot drift apart.
//!
//! Checks that relate two fields (an initial estimate inside its parameter
//! box, an upper bound above its lower bound) stay with the type, in
//! [`Described::check_relations`].

use serde::Serialize;
use serde_json::Value;

use crate::error::{FieldError, FieldResult, check_positive, check_range};

/// One option of a [`SettingKind::Choice`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Choice {
    /// The value as written in the JSON.
    pub value: &'static str,
    pub label: &'static str,
    pub doc: &'static str,
}

/// What values a setting takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum SettingKind {
    /// Real numbers: a scalar (`shape` empty), a per-axis vector (`[3]`) or a
    /// matrix (`[3, 6]`), every component in `min..=max` (`min` itself
    /// excluded when `min_exclusive`).
    Real {
        shape: &'static [usize],
        min: f64,
        max: f64,
        min_exclusive: bool,
        log_scale: bool,
    },
    /// A whole number in `min..=max`.
    Integer { min: u64, max: u64 },
    /// `true` or `false`.
    Flag,
    /// One of a fixed set of strings.
    Choice { options: &'static [Choice] },
}

/// The description of one setting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Setting {
    /// Field name in the JSON.
    pub name: &'static str,
    pub label: &'static str,
    /// Unit of every component ("" for dimensionless).
    pub unit: &'static str,
    #[serde(flatten)]
    pub kind: SettingKind,
    pub doc: &'static str,
    /// The equation (or source) the setting enters, e.g. "(2.12)".
    pub equation: &'static str,
}

const SCALAR: &[usize] = &[];
const AXES: &[usize] = &[3];

impl Setting {
    const fn real_shaped(
        name: &'static str,
        label: &'static str,
        unit: &'static str,
        shape: &'static [usize],
        min: f64,
        max: f64,
    ) -> Setting {
        Setting {
            name,
            label,
            unit,
            kind: SettingKind::Real {
                shape,
                min,
                max,
                min_exclusive: false,
                log_scale: false,
            },
            doc: "",
            equation: "",
        }
    }

    /// A real scalar in `min..=max`.
    pub const fn real(
        name: &'static str,
        label: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
    ) -> Setting {
        Self::real_shaped(name, label, unit, SCALAR, min, max)
    }

    /// A per-axis vector (b1, b2, b3), each component in `min..=max`.
    pub const fn axes(
        name: &'static str,
        label: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
    ) -> Setting {
        Self::real_shaped(name, label, unit, AXES, min, max)
    }

    /// A real array of the given shape, each component in `min..=max`.
    pub const fn array(
        name: &'static str,
        label: &'static str,
        unit: &'static str,
        shape: &'static [usize],
        min: f64,
        max: f64,
    ) -> Setting {
        Self::real_shaped(name, label, unit, shape, min, max)
    }

    /// A whole number in `min..=max`.
    pub const fn integer(name: &'static str, label: &'static str, min: u64, max: u64) -> Setting {
        Setting {
            name,
            label,
            unit: "",
            kind: SettingKind::Integer { min, max },
            doc: "",
            equation: "",
        }
    }

    /// A flag.
    pub const fn flag(name: &'static str, label: &'static str) -> Setting {
        Setting {
            name,
            label,
            unit: "",
            kind: SettingKind::Flag,
            doc: "",
            equation: "",
        }
    }

    /// One of `options`.
    pub const fn choice(
        name: &'static str,
        label: &'static str,
        options: &'static [Choice],
    ) -> Setting {
        Setting {
            name,
            label,
            unit: "",
            kind: SettingKind::Choice { options },
            doc: "",
            equation: "",
        }
    }

    /// The lower bound itself is not allowed (`min < x ≤ max`).
    pub const fn exclusive_min(mut self) -> Setting {
        if let SettingKind::Real { min_exclusive, .. } = &mut self.kind {
            *min_exclusive = true;
        }
        self
    }

    /// The setting spans decades: a slider wants a logarithmic scale.
    pub const fn log(mut self) -> Setting {
        if let SettingKind::Real { log_scale, .. } = &mut self.kind {
            *log_scale = true;
        }
        self
    }

    pub const fn doc(mut self, doc: &'static str) -> Setting {
        self.doc = doc;
        self
    }

    pub const fn eq(mut self, equation: &'static str) -> Setting {
        self.equation = equation;
        self
    }

    /// Number of real components (1 for a scalar or a non-real setting).
    pub fn components(&self) -> usize {
        match self.kind {
            SettingKind::Real { shape, .. } => shape.iter().product(),
            _ => 1,
        }
    }

    /// True when the setting takes real or whole numbers (a slider), false
    /// for flags and choices.
    pub fn is_numeric(&self) -> bool {
        matches!(
            self.kind,
            SettingKind::Real { .. } | SettingKind::Integer { .. }
        )
    }

    /// The allowed range as text, as error messages state it.
    pub fn allowed(&self) -> String {
        match self.kind {
            SettingKind::Real {
                min,
                max,
                min_exclusive,
                ..
            } => range_text(min, max, min_exclusive, self.unit),
            SettingKind::Integer { min, max } => format!("an integer from {min} to {max}"),
            SettingKind::Flag => "true or false".into(),
            SettingKind::Choice { options } => format!(
                "one of {}",
                options
                    .iter()
                    .map(|o| o.value)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }

    /// Checks this setting's value (as serialised) against its description.
    pub fn check(&self, value: &Value) -> FieldResult<()> {
        match self.kind {
            SettingKind::Real {
                shape,
                min,
                max,
                min_exclusive,
                ..
            } => check_real(self, self.name, value, shape, min, max, min_exclusive),
            SettingKind::Integer { min, max } => match value.as_u64() {
                Some(x) if (min..=max).contains(&x) => Ok(()),
                _ => Err(FieldError::new(self.name, value, self.allowed())),
            },
            SettingKind::Flag => match value {
                Value::Bool(_) => Ok(()),
                _ => Err(FieldError::new(self.name, value, self.allowed())),
            },
            SettingKind::Choice { options } => match value.as_str() {
                Some(s) if options.iter().any(|o| o.value == s) => Ok(()),
                _ => Err(FieldError::new(self.name, value, self.allowed())),
            },
        }
    }
}

/// The range text of [`check_range`] and [`check_positive`].
/// The allowed range as error messages and the catalogue state it.
pub fn range_text(min: f64, max: f64, min_exclusive: bool, unit: &str) -> String {
    if min_exclusive && min == 0.0 {
        format!("greater than 0 and at most {max} {unit}")
    } else if min_exclusive {
        format!("greater than {min} and at most {max} {unit}")
    } else {
        format!("{min} to {max} {unit}")
    }
    .trim_end()
    .to_string()
}

fn check_real(
    s: &Setting,
    field: &str,
    value: &Value,
    shape: &[usize],
    min: f64,
    max: f64,
    min_exclusive: bool,
) -> FieldResult<()> {
    match shape.split_first() {
        None => {
            // serde_json writes a non-finite f64 as null.
            let x = match value {
                Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
                Value::Null => f64::NAN,
                other => return Err(FieldError::new(field, other, s.allowed())),
            };
            if min_exclusive && min == 0.0 {
                check_positive(field, x, max, s.unit).map(|_| ())
            } else if min_exclusive {
                if x.is_finite() && x > min && x <= max {
                    Ok(())
                } else {
                    Err(FieldError::new(field, x, s.allowed()))
                }
            } else {
                check_range(field, x, min, max, s.unit).map(|_| ())
            }
        }
        Some((&n, rest)) => {
            let items = value.as_array().filter(|a| a.len() == n).ok_or_else(|| {
                FieldError::new(field, value, format!("{n} values, each {}", s.allowed()))
            })?;
            for (i, item) in items.iter().enumerate() {
                check_real(
                    s,
                    &format!("{field}[{i}]"),
                    item,
                    rest,
                    min,
                    max,
                    min_exclusive,
                )?;
            }
            Ok(())
        }
    }
}

/// A configuration type described setting by setting.
pub trait Described: Serialize {
    /// Every field of the type's JSON, in the order forms show them.
    const SETTINGS: &'static [Setting];

    /// Checks that relate several fields (run after the per-setting checks).
    fn check_relations(&self) -> FieldResult<()> {
        Ok(())
    }

    /// The description of the field called `name`.
    fn setting(name: &str) -> Option<&'static Setting> {
        Self::SETTINGS.iter().find(|s| s.name == name)
    }
}

/// Checks every setting of `x` against its description, then the relations
/// between them. Errors name the field (`k3[1]`) and the allowed range.
pub fn validate<T: Described>(x: &T) -> FieldResult<()> {
    check_object(T::SETTINGS, &serialised(x)?)?;
    x.check_relations()
}

/// `x` as the JSON the settings describe.
pub fn serialised<T: Serialize>(x: &T) -> FieldResult<Value> {
    serde_json::to_value(x)
        .map_err(|e| FieldError::new("(document)", "(not serialisable)", e.to_string()))
}

/// Checks the members of a serialised object against `settings`.
pub fn check_object(settings: &[Setting], value: &Value) -> FieldResult<()> {
    for s in settings {
        let v = value.get(s.name).unwrap_or(&Value::Null);
        s.check(v)?;
    }
    Ok(())
}

/// A setting with its default value, as the catalogue serves it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SettingInfo {
    #[serde(flatten)]
    pub setting: Setting,
    /// Number of real components (1 for scalars, flags and choices).
    pub len: usize,
    /// The default, as written in the JSON.
    pub default: Value,
}

/// The settings of a type with the defaults taken from `defaults` (an
/// instance of the type, serialised).
pub fn describe<T: Described>(defaults: &T) -> Vec<SettingInfo> {
    let value = serde_json::to_value(defaults).unwrap_or(Value::Null);
    describe_value(T::SETTINGS, &value)
}

/// [`describe`] over an already serialised object (for enum variants).
pub fn describe_value(settings: &[Setting], value: &Value) -> Vec<SettingInfo> {
    settings
        .iter()
        .map(|s| SettingInfo {
            setting: *s,
            len: s.components(),
            default: value.get(s.name).cloned().unwrap_or(Value::Null),
        })
        .collect()
}

/// The JSON member names of a serialised object other than `skip` (for the
/// tests that every serde field is described).
pub fn member_names(value: &Value, skip: &[&str]) -> Vec<String> {
    value
        .as_object()
        .map(|o| {
            o.keys()
                .filter(|k| !skip.contains(&k.as_str()))
                .cloned()
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const S: &[Setting] = &[
        Setting::real("a", "a", "1/s", 0.0, 10.0).exclusive_min(),
        Setting::axes("b", "b", "m", -1.0, 1.0),
        Setting::array("m", "m", "", &[2, 2], 0.0, 1.0),
        Setting::integer("n", "n", 1, 5),
        Setting::flag("f", "f"),
        Setting::choice(
            "c",
            "c",
            &[
                Choice {
                    value: "x",
                    label: "X",
                    doc: "",
                },
                Choice {
                    value: "y",
                    label: "Y",
                    doc: "",
                },
            ],
        ),
    ];

    fn ok() -> Value {
        json!({"a": 1.0, "b": [0.0, 0.5, -1.0], "m": [[0.0, 1.0], [0.5, 0.5]], "n": 3, "f": true, "c": "y"})
    }

    fn err(patch: (&str, Value)) -> FieldError {
        let mut v = ok();
        v[patch.0] = patch.1;
        check_object(S, &v).expect_err("must be refused")
    }

    #[test]
    fn accepts_values_inside_every_range() {
        check_object(S, &ok()).expect("valid");
    }

    #[test]
    fn names_the_component_and_the_range() {
        let e = err(("b", json!([0.0, 2.0, 0.0])));
        assert_eq!(e.field, "b[1]");
        assert_eq!(e.allowed, "-1 to 1 m");
        let e = err(("m", json!([[0.0, 1.0], [0.5, 1.5]])));
        assert_eq!(e.field, "m[1][1]");
        let e = err(("a", json!(0.0)));
        assert_eq!(e.field, "a");
        assert_eq!(e.allowed, "greater than 0 and at most 10 1/s");
        assert_eq!(err(("a", Value::Null)).field, "a");
        assert_eq!(err(("b", json!([0.0, 0.0]))).field, "b");
        assert_eq!(err(("n", json!(6))).allowed, "an integer from 1 to 5");
        assert_eq!(err(("f", json!(1))).field, "f");
        assert_eq!(err(("c", json!("z"))).allowed, "one of x, y");
    }

    #[test]
    fn exclusive_min_and_log_only_touch_real_settings() {
        let s = Setting::integer("n", "n", 1, 5).exclusive_min().log();
        assert_eq!(s.kind, SettingKind::Integer { min: 1, max: 5 });
        assert_eq!(S[2].components(), 4);
        assert_eq!(S[1].components(), 3);
        assert_eq!(S[3].components(), 1);
    }

    #[test]
    fn describe_takes_defaults_from_the_instance() {
        let d = describe_value(S, &ok());
        assert_eq!(d[1].default, json!([0.0, 0.5, -1.0]));
        assert_eq!(d[1].len, 3);
        let wire = serde_json::to_value(&d[0]).expect("serialisable");
        assert_eq!(wire["type"], "real");
        assert_eq!(wire["min_exclusive"], true);
        assert_eq!(wire["name"], "a");
    }
}
