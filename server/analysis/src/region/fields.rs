//! The parameters a region map can vary: a certificate-relevant gain
//! component of the configured controller (`controller.k_i[0]`), the plateau
//! speed of a sub-rotation (`maneuver.segments[0].omega_max_rad_s`) or a
//! scale of the vehicle's inertia (`vehicle.inertia_scale`). Each is
//! described by its [`Setting`] (label, unit, range), so a map's axis is
//! checked against the same range as the configuration itself.

use aerobat_sim::control::ControllerConfig;
use aerobat_sim::maneuver::SubRotation;
use aerobat_sim::settings::{Described, Setting, SettingKind};
use aerobat_sim::{FieldError, FieldResult, ResolvedConfig};
use serde::Serialize;
use serde_json::Value;

/// The pseudo-field that multiplies every principal moment of inertia of
/// the vehicle (plant and controller model alike).
pub const INERTIA_SCALE: &str = "vehicle.inertia_scale";

/// Range of [`INERTIA_SCALE`]: a tenth to ten times the vehicle's `J`.
pub const INERTIA_SCALE_RANGE: (f64, f64) = (0.1, 10.0);

/// The gains each certificate reads, by controller kind: Proposition 2.5
/// reads `K_P, K_I, λ` (2.12); the hull checks (4.26)–(4.27) read `K1, K2,
/// λ`, and (5.40) also `q3, K4`. Other gains do not change the map.
const CERTIFIED_GAINS: &[(&str, &[&str])] = &[
    ("linear", &["k_p", "k_i", "lambda_per_s"]),
    ("backstepping", &["k1", "k2", "lambda_per_s"]),
    ("adaptive", &["k1", "k2", "lambda_per_s"]),
    ("lyapunov", &["k1", "k2", "lambda_per_s"]),
    ("modular", &["k1", "k2", "lambda_per_s", "q3", "k4"]),
];

/// One parameter a map can vary, as the configuration holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionField {
    /// Field path, e.g. `controller.k_i[0]`.
    pub field: String,
    pub label: String,
    /// Unit ("" for dimensionless).
    pub unit: String,
    /// Allowed range (the setting's own).
    pub min: f64,
    pub max: f64,
    /// `min` itself excluded.
    pub min_exclusive: bool,
    /// The configured value (defaults filled in).
    pub value: f64,
    /// A logarithmic axis suits it.
    pub log: bool,
    /// The value is a number of the configuration document at `field` (a
    /// front end can write a node's value there); `false` for
    /// [`INERTIA_SCALE`], which scales the resolved vehicle.
    pub writable: bool,
}

/// One step of a field path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Step {
    Key(String),
    Index(usize),
}

/// Where a field's value lives.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Target {
    /// A number inside the configuration document.
    Doc(Vec<Step>),
    /// [`INERTIA_SCALE`], applied to the resolved vehicle.
    InertiaScale,
}

/// Parses `controller.k_i[0]` into its steps; `None` when malformed.
pub(crate) fn parse_path(path: &str) -> Option<Vec<Step>> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return None;
        }
        steps.push(Step::Key(key.to_string()));
        while !rest.is_empty() {
            let close = rest.find(']')?;
            let index = rest.get(1..close)?.parse::<usize>().ok()?;
            if !rest.starts_with('[') {
                return None;
            }
            steps.push(Step::Index(index));
            rest = &rest[close + 1..];
        }
    }
    Some(steps)
}

/// The number at `steps` in `doc`.
pub(crate) fn get(doc: &Value, steps: &[Step]) -> Option<f64> {
    let mut v = doc;
    for s in steps {
        v = match s {
            Step::Key(k) => v.get(k)?,
            Step::Index(i) => v.get(*i)?,
        };
    }
    v.as_f64()
}

/// Writes `x` at `steps` in `doc` (which holds a number there).
pub(crate) fn set(doc: &mut Value, steps: &[Step], x: f64) -> bool {
    let mut v = doc;
    for s in steps {
        let next = match s {
            Step::Key(k) => v.get_mut(k),
            Step::Index(i) => v.get_mut(*i),
        };
        match next {
            Some(n) => v = n,
            None => return false,
        }
    }
    match serde_json::Number::from_f64(x) {
        Some(n) if v.is_number() => {
            *v = Value::Number(n);
            true
        }
        _ => false,
    }
}

/// The setting that describes a field, with the label naming its component.
fn describe(setting: &Setting, component: Option<usize>) -> Option<(String, f64, f64, bool, bool)> {
    let SettingKind::Real {
        min,
        max,
        min_exclusive,
        log_scale,
        shape,
    } = setting.kind
    else {
        return None;
    };
    let label = match (component, shape.is_empty()) {
        (Some(i), false) => format!("{}[{}]", setting.label, i + 1),
        _ => setting.label.to_string(),
    };
    Some((label, min, max, min_exclusive, log_scale))
}

/// The document a map patches: the configuration with its resolved
/// controller written out (a preset without one gets the vehicle's defaults).
pub(crate) fn base_document(r: &ResolvedConfig) -> FieldResult<Value> {
    let mut cfg = r.config.clone();
    cfg.controller = Some(r.controller.clone());
    serde_json::to_value(&cfg)
        .map_err(|e| FieldError::new("config", e, "a serialisable configuration"))
}

/// Every field a map of `r` can vary, in form order: the controller's
/// certificate gains (one entry per component), each sub-rotation's plateau
/// speed, the inertia scale. Empty for a controller without a certificate.
pub fn region_fields(r: &ResolvedConfig) -> FieldResult<Vec<RegionField>> {
    Ok(fields_in(r, &base_document(r)?))
}

/// [`region_fields`] of `r` whose [`base_document`] is `doc`.
pub(crate) fn fields_in(r: &ResolvedConfig, doc: &Value) -> Vec<RegionField> {
    let kind = r.controller.kind();
    let Some((_, names)) = CERTIFIED_GAINS.iter().find(|(k, _)| *k == kind) else {
        return Vec::new();
    };
    let settings = ControllerConfig::settings_of(kind).unwrap_or(&[]);
    let mut out = Vec::new();
    for s in settings.iter().filter(|s| names.contains(&s.name)) {
        let components = s.components();
        for c in 0..components {
            let field = if components == 1 && doc["controller"][s.name].is_number() {
                format!("controller.{}", s.name)
            } else {
                format!("controller.{}[{c}]", s.name)
            };
            if let Some(entry) = entry(doc, &field, s, Some(c)) {
                out.push(entry);
            }
        }
    }
    let omega = SubRotation::setting("omega_max_rad_s");
    let segments = doc["maneuver"]["segments"].as_array().map_or(0, Vec::len);
    for k in 0..segments {
        let field = format!("maneuver.segments[{k}].omega_max_rad_s");
        if let Some(e) = omega.and_then(|s| entry(doc, &field, s, None)) {
            out.push(e);
        }
    }
    out.push(inertia_scale_field());
    out
}

fn entry(doc: &Value, field: &str, s: &Setting, component: Option<usize>) -> Option<RegionField> {
    let value = get(doc, &parse_path(field)?)?;
    let (label, min, max, min_exclusive, log) = describe(s, component)?;
    Some(RegionField {
        field: field.to_string(),
        label,
        unit: s.unit.to_string(),
        min,
        max,
        min_exclusive,
        value,
        log,
        writable: true,
    })
}

fn inertia_scale_field() -> RegionField {
    RegionField {
        field: INERTIA_SCALE.into(),
        label: "inertia scale (J × s)".into(),
        unit: String::new(),
        min: INERTIA_SCALE_RANGE.0,
        max: INERTIA_SCALE_RANGE.1,
        min_exclusive: false,
        value: 1.0,
        log: true,
        writable: false,
    }
}

/// The field called `name` among `fields` (those of `r`), with where its
/// value lives; errors name `at` and list what is allowed.
pub(crate) fn lookup(
    r: &ResolvedConfig,
    fields: &[RegionField],
    name: &str,
    at: &str,
) -> FieldResult<(RegionField, Target)> {
    if fields.is_empty() {
        return Err(FieldError::new(
            "config.controller.kind",
            r.controller.kind(),
            "a controller with a certificate or hull check: linear, backstepping, adaptive, lyapunov, modular",
        ));
    }
    let Some(f) = fields.iter().find(|f| f.field == name) else {
        let names: Vec<&str> = fields.iter().map(|f| f.field.as_str()).collect();
        return Err(FieldError::new(
            at,
            name,
            format!("one of {} (POST /api/region/fields)", names.join(", ")),
        ));
    };
    let target = if name == INERTIA_SCALE {
        Target::InertiaScale
    } else {
        Target::Doc(parse_path(name).ok_or_else(|| FieldError::new(at, name, "a field path"))?)
    };
    Ok((f.clone(), target))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_read_and_write() {
        let p = parse_path("maneuver.segments[1].axis[2]").expect("parses");
        assert_eq!(
            p,
            vec![
                Step::Key("maneuver".into()),
                Step::Key("segments".into()),
                Step::Index(1),
                Step::Key("axis".into()),
                Step::Index(2)
            ]
        );
        for bad in ["", "a..b", "a[", "a[x]", "a]0[", "a b", "a[0"] {
            assert!(parse_path(bad).is_none(), "{bad:?}");
        }
        let mut doc = serde_json::json!({"c": {"k": [1.0, 2.0], "s": "text"}});
        let k1 = parse_path("c.k[1]").expect("path");
        assert_eq!(get(&doc, &k1), Some(2.0));
        assert!(set(&mut doc, &k1, 7.5));
        assert_eq!(doc["c"]["k"][1], 7.5);
        assert!(!set(&mut doc, &parse_path("c.s").expect("path"), 1.0));
        assert!(!set(&mut doc, &parse_path("c.k[5]").expect("path"), 1.0));
    }
}
