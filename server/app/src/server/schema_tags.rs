//! Internally tagged enums whose variants wrap a struct (`ControllerConfig`:
//! `{"kind": "linear", ...LinearGains}`) come out of utoipa as
//! `allOf: [{$ref: LinearGains}, {properties: {kind}}]`. The struct denies
//! unknown fields (`additionalProperties: false`), and in JSON Schema that
//! applies to its `$ref` branch alone, so `kind` itself would be refused and
//! no controller would fit. Each such variant is written here as one object
//! schema: the struct's properties with the tag, its required members with
//! the tag, and no other member, which is what serde accepts.

use serde_json::{Map, Value, json};

/// Inlines the struct of every tagged variant of the document's `oneOf`s
/// (JSON form of the document).
pub fn inline_tagged_variants(doc: &mut Value) {
    let Some(schemas) = doc
        .pointer("/components/schemas")
        .and_then(Value::as_object)
        .cloned()
    else {
        return;
    };
    let Some(out) = doc
        .pointer_mut("/components/schemas")
        .and_then(Value::as_object_mut)
    else {
        return;
    };
    for schema in out.values_mut() {
        let Some(variants) = schema.get_mut("oneOf").and_then(Value::as_array_mut) else {
            continue;
        };
        for v in variants {
            if let Some(merged) = merged_variant(v, &schemas) {
                *v = merged;
            }
        }
    }
}

/// `allOf: [{$ref: S}, {properties: {tag}, required: [tag]}]` with `S`
/// closed → one closed object; anything else → `None` (left as it is).
fn merged_variant(v: &Value, schemas: &Map<String, Value>) -> Option<Value> {
    let parts = v.get("allOf")?.as_array()?;
    let [r, tag] = parts.as_slice() else {
        return None;
    };
    let name = r
        .get("$ref")?
        .as_str()?
        .strip_prefix("#/components/schemas/")?;
    let inner = schemas.get(name)?;
    if inner.get("additionalProperties") != Some(&Value::Bool(false)) {
        return None;
    }
    let mut props = inner.get("properties")?.as_object()?.clone();
    for (k, p) in tag.get("properties")?.as_object()? {
        props.insert(k.clone(), p.clone());
    }
    let mut required: Vec<Value> = inner
        .get("required")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    for k in tag.get("required")?.as_array()? {
        if !required.contains(k) {
            required.push(k.clone());
        }
    }
    let mut out = json!({
        "type": "object",
        "properties": props,
        "required": required,
        "additionalProperties": false,
    });
    if let Some(d) = v.get("description").or_else(|| inner.get("description")) {
        out["description"] = d.clone();
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_struct_variant_takes_its_tag() {
        let mut doc = json!({"components": {"schemas": {
            "Gains": {"type": "object", "additionalProperties": false,
                      "properties": {"k": {"type": "number"}}, "required": ["k"]},
            "Open": {"type": "object", "properties": {"x": {"type": "number"}}},
            "Choice": {"oneOf": [
                {"allOf": [{"$ref": "#/components/schemas/Gains"},
                           {"type": "object", "properties": {"kind": {"enum": ["g"]}}, "required": ["kind"]}],
                 "description": "gains"},
                {"allOf": [{"$ref": "#/components/schemas/Open"},
                           {"type": "object", "properties": {"kind": {"enum": ["o"]}}, "required": ["kind"]}]}
            ]}
        }}});
        inline_tagged_variants(&mut doc);
        let v = &doc["components"]["schemas"]["Choice"]["oneOf"];
        assert_eq!(
            v[0],
            json!({"type": "object", "description": "gains", "additionalProperties": false,
                   "properties": {"k": {"type": "number"}, "kind": {"enum": ["g"]}},
                   "required": ["k", "kind"]})
        );
        // An open struct accepts the tag already: left as it is.
        assert!(v[1].get("allOf").is_some());
    }
}
