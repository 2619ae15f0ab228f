//! Schema migrations of stored run configurations. Each step rewrites a
//! JSON document of version N into version N+1; loading applies them in
//! order, so every preset ever written stays loadable.

use serde_json::Value;

use crate::config::CONFIG_SCHEMA_VERSION;
use crate::error::{FieldError, FieldResult};

/// A migration from version `from` to `from + 1`.
type Step = fn(&mut Value) -> FieldResult<()>;

/// Migrations, indexed by the version they start from (version 1 is the first).
const STEPS: &[(u32, Step)] = &[];

/// Brings `doc` to [`CONFIG_SCHEMA_VERSION`] in place. A missing version is
/// taken as the current one; a newer version than this build knows is refused.
pub fn migrate_config(doc: &mut Value) -> FieldResult<()> {
    let Some(obj) = doc.as_object_mut() else {
        return Err(FieldError::new(
            "(document)",
            "not an object",
            "a JSON object",
        ));
    };
    let version = match obj.get("schema_version") {
        None => CONFIG_SCHEMA_VERSION,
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
