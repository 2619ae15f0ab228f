//! Schema migrations of stored run configurations. Each step rewrites a
//! JSON document of version N into version N+1; loading applies them in
//! order, so every preset ever written stays loadable.

use serde_json::Value;

use crate::config::CONFIG_SCHEMA_VERSION;
use crate::error::{FieldError, FieldResult};

/// A migration from version `from` to `from + 1`.
type Step = fn(&mut Value) -> FieldResult<()>;

/// Migrations, indexed by the version they start from (version 1 is the first).
const STEPS: &[(u32, Step)] = &[(1, unit_suffixed_gain_names)];

/// Version 1 → 2: one name per quantity across the crates, the API and the
/// web, the unit-suffixed one of `aerobat-lmi`: the linear controller's
/// `kp`, `ki`, `lambda` become `k_p`, `k_i`, `lambda_per_s`, and every other
/// design's filter pole `lambda` becomes `lambda_per_s`. A document that
/// already names both forms of one gain is refused (which one was meant is
/// not clear).
fn unit_suffixed_gain_names(doc: &mut Value) -> FieldResult<()> {
    let Some(ctrl) = doc.get_mut("controller").and_then(Value::as_object_mut) else {
        return Ok(());
    };
    let linear = ctrl.get("kind").and_then(Value::as_str) == Some("linear");
    let renames: &[(&str, &str)] = if linear {
        &[("kp", "k_p"), ("ki", "k_i"), ("lambda", "lambda_per_s")]
    } else {
        &[("lambda", "lambda_per_s")]
    };
    for (old, new) in renames {
        if let Some(v) = ctrl.remove(*old) {
            if ctrl.contains_key(*new) {
                return Err(FieldError::new(
                    format!("controller.{old}"),
                    "(given with its new name too)",
                    format!("one of {old} (schema version 1) or {new}"),
                ));
            }
            ctrl.insert((*new).to_string(), v);
        }
    }
    Ok(())
}

/// Brings `doc` to [`CONFIG_SCHEMA_VERSION`] in place. A missing version is
/// taken as version 1 (the files written before the field existed; every
/// step leaves a document already in its new form unchanged); a newer version than this build knows is refused.
pub fn migrate_config(doc: &mut Value) -> FieldResult<()> {
    let Some(obj) = doc.as_object_mut() else {
        return Err(FieldError::new(
            "(document)",
            "not an object",
            "a JSON object",
        ));
    };
    let version = match obj.get("schema_version") {
        None => 1,
        Some(v) => v
            .as_u64()
            .and_then(|v| u32::try_from(v).ok())
            .ok_or_else(|| {
                FieldError::new(
                    "schema_version",
                    v,
                    format!("an integer from 1 to {CONFIG_SCHEMA_VERSION}"),
                )
            })?,
    };
    if version == 0 || version > CONFIG_SCHEMA_VERSION {
        return Err(FieldError::new(
            "schema_version",
            version,
            format!("1 to {CONFIG_SCHEMA_VERSION}"),
        ));
    }
    let mut v = version;
    while v < CONFIG_SCHEMA_VERSION {
        let step = STEPS
            .iter()
            .find(|(from, _)| *from == v)
            .map(|(_, s)| *s)
            .ok_or_else(|| FieldError::new("schema_version", v, "a version with a migration"))?;
        step(doc)?;
        v += 1;
        if let Some(o) = doc.as_object_mut() {
            o.insert("schema_version".into(), Value::from(v));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn version_1_gain_names_become_unit_suffixed() {
        let mut doc = json!({"schema_version": 1, "controller":
            {"kind": "linear", "kp": [1, 2, 3], "ki": [4, 5, 6], "lambda": 120}});
        migrate_config(&mut doc).expect("migrates");
        assert_eq!(doc["schema_version"], 2);
        assert_eq!(
            doc["controller"],
            json!({"kind": "linear", "k_p": [1, 2, 3], "k_i": [4, 5, 6], "lambda_per_s": 120})
        );
        let mut doc = json!({"schema_version": 1, "controller":
            {"kind": "modular", "lambda": 90, "k4": [1, 1, 1]}});
        migrate_config(&mut doc).expect("migrates");
        assert_eq!(
            doc["controller"],
            json!({"kind": "modular", "lambda_per_s": 90, "k4": [1, 1, 1]})
        );
        // Only the controller's gains are renamed; a document without one is untouched.
        let mut doc = json!({"schema_version": 1, "seed": 3});
        migrate_config(&mut doc).expect("migrates");
        assert_eq!(doc, json!({"schema_version": 2, "seed": 3}));
    }

    #[test]
    fn a_document_without_a_version_is_version_1_in_either_form() {
        let mut old = json!({"controller": {"kind": "linear", "kp": [1, 2, 3]}});
        migrate_config(&mut old).expect("migrates");
        assert_eq!(
            old["controller"],
            json!({"kind": "linear", "k_p": [1, 2, 3]})
        );
        assert_eq!(old["schema_version"], CONFIG_SCHEMA_VERSION);
        let mut new = json!({"controller": {"kind": "linear", "k_p": [1, 2, 3]}});
        migrate_config(&mut new).expect("migrates");
        assert_eq!(
            new["controller"],
            json!({"kind": "linear", "k_p": [1, 2, 3]})
        );
    }

    #[test]
    fn both_names_of_one_gain_are_refused() {
        let mut doc = json!({"schema_version": 1, "controller":
            {"kind": "linear", "lambda": 120, "lambda_per_s": 100}});
        let e = migrate_config(&mut doc).expect_err("ambiguous");
        assert_eq!(e.field, "controller.lambda");
    }

    #[test]
    fn current_documents_keep_their_names_and_newer_ones_are_refused() {
        let mut doc = json!({"schema_version": 2, "controller": {"kind": "linear", "lambda": 1}});
        migrate_config(&mut doc).expect("current");
        assert_eq!(
            doc["controller"]["lambda"], 1,
            "a current document is not rewritten"
        );
        let mut doc = json!({"schema_version": 3});
        assert_eq!(
            migrate_config(&mut doc).expect_err("newer").field,
            "schema_version"
        );
    }
}
