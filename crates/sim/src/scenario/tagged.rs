//! Field-level checks of the scenario's `disturbance` section, an internally tagged enum
//! (`{"kind": "sinusoid", ...}`).
//!
//! serde reads such a section into a buffer before it picks the variant, so its errors lose
//! the field's path (`disturbance` instead of `disturbance.frequency`), and `deny_unknown_fields`
//! does not reach a variant without fields (`{"kind": "zero", "amplitude": 5}` was accepted).
//! These checks run on the JSON value and name the field: an unknown one, a missing one, or
//! one of the wrong type. Ranges and finiteness stay with
//! [`synctrack_plant::DisturbanceSpec::validate`].

use serde_json::Value;

use crate::error::InvalidField;

/// What a field's JSON value must be.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Want {
    /// Any number (serde reads integers as `f64` too).
    Number,
    /// An unsigned integer.
    Count,
    /// An unsigned integer or `null`.
    CountOrNull,
}

impl Want {
    fn accepts(self, v: &Value) -> bool {
        match self {
            Want::Number => v.is_number(),
            Want::Count => v.is_u64(),
            Want::CountOrNull => v.is_u64() || v.is_null(),
        }
    }

    fn what(self) -> &'static str {
        match self {
            Want::Number => "a number",
            Want::Count => "an unsigned integer",
            Want::CountOrNull => "an unsigned integer or null",
        }
    }
}

/// One field of a variant: its name, its type, whether it may be left out.
#[derive(Clone, Copy, Debug)]
struct Field {
    name: &'static str,
    want: Want,
    required: bool,
}

const fn field(name: &'static str, want: Want, required: bool) -> Field {
    Field {
        name,
        want,
        required,
    }
}

/// The fields of each `disturbance.kind` ([`synctrack_plant::DisturbanceSpec`]; a test checks
/// the two agree).
const DISTURBANCE: &[(&str, &[Field])] = &[
    ("zero", &[]),
    ("constant", &[field("value", Want::Number, true)]),
    (
        "sinusoid",
        &[
            field("amplitude", Want::Number, true),
            field("frequency_hz", Want::Number, true),
            field("phase", Want::Number, false),
        ],
    ),
    (
        "band_limited_noise",
        &[
            field("amplitude", Want::Number, true),
            field("cutoff_hz", Want::Number, true),
            field("components", Want::Count, false),
            field("seed", Want::CountOrNull, false),
        ],
    ),
];

/// The JSON type of `v`, as serde names it in its messages.
fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("boolean `{b}`"),
        Value::Number(n) if n.is_f64() => format!("floating point `{n}`"),
        Value::Number(n) => format!("integer `{n}`"),
        Value::String(s) => format!("string {s:?}"),
        Value::Array(_) => "sequence".into(),
        Value::Object(_) => "map".into(),
    }
}

/// The `disturbance` section of the scenario `root` against the fields of its kind. A missing
/// section, one that is not an object, or a kind that is missing or unknown is left to serde,
/// whose messages already name the place.
pub(super) fn check_disturbance(root: &Value) -> Result<(), InvalidField> {
    let Some(section) = root.get("disturbance").and_then(Value::as_object) else {
        return Ok(());
    };
    let Some(kind) = section.get("kind").and_then(Value::as_str) else {
        return Ok(());
    };
    let Some((_, fields)) = DISTURBANCE.iter().find(|(k, _)| *k == kind) else {
        return Ok(());
    };
    for (key, value) in section {
        if key == "kind" {
            continue;
        }
        let path = format!("disturbance.{key}");
        match fields.iter().find(|f| f.name == key) {
            None if fields.is_empty() => {
                return Err(InvalidField::new(
                    path,
                    format!("unknown field `{key}`: kind `{kind}` takes no fields"),
                ));
            }
            None => {
                let names: Vec<String> = fields.iter().map(|f| format!("`{}`", f.name)).collect();
                return Err(InvalidField::new(
                    path,
                    format!(
                        "unknown field `{key}`, expected one of {} (kind `{kind}`)",
                        names.join(", ")
                    ),
                ));
            }
            Some(f) if !f.want.accepts(value) => {
                return Err(InvalidField::new(
                    path,
                    format!(
                        "invalid type: {}, expected {}",
                        describe(value),
                        f.want.what()
                    ),
                ));
            }
            Some(_) => {}
        }
    }
    if let Some(f) = fields
        .iter()
        .find(|f| f.required && !section.contains_key(f.name))
    {
        return Err(InvalidField::new(
            format!("disturbance.{}", f.name),
            format!("missing field `{}` (kind `{kind}` needs it)", f.name),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;
    use synctrack_plant::DisturbanceSpec;

    /// The table names every field of every variant, with its kind's name: serialise one
    /// instance of each (a field added to the enum fails to compile here until it is listed
    /// and added to the table) and compare the keys.
    #[test]
    fn the_table_lists_the_fields_of_every_variant() {
        let all = [
            DisturbanceSpec::Zero,
            DisturbanceSpec::Constant { value: 1.0 },
            DisturbanceSpec::Sinusoid {
                amplitude: 1.0,
                frequency_hz: 1.0,
                phase: 0.0,
            },
            DisturbanceSpec::BandLimitedNoise {
                amplitude: 1.0,
                cutoff_hz: 1.0,
                components: 3,
                seed: Some(2),
            },
        ];
        assert_eq!(all.len(), DISTURBANCE.len());
        for spec in all {
            let v = serde_json::to_value(&spec).unwrap();
            let kind = v["kind"].as_str().unwrap();
            let (_, fields) = DISTURBANCE
                .iter()
                .find(|(k, _)| *k == kind)
                .unwrap_or_else(|| panic!("kind {kind} not in the table"));
            let mut keys: Vec<&str> = v
                .as_object()
                .unwrap()
                .keys()
                .map(String::as_str)
                .filter(|&k| k != "kind")
                .collect();
            let mut names: Vec<&str> = fields.iter().map(|f| f.name).collect();
            keys.sort_unstable();
            names.sort_unstable();
            assert_eq!(keys, names, "kind {kind}");
            // Every instance passes the check, and so does it without its optional fields,
            // and serde reads each of those back.
            assert_eq!(check_disturbance(&json!({ "disturbance": v })), Ok(()));
            let mut bare = v.as_object().unwrap().clone();
            bare.retain(|k, _| k == "kind" || fields.iter().any(|f| f.name == k && f.required));
            let bare = Value::Object(bare);
            assert_eq!(check_disturbance(&json!({ "disturbance": bare })), Ok(()));
            serde_json::from_value::<DisturbanceSpec>(bare).unwrap();
            for f in fields.iter() {
                let wrong = json!({ "disturbance": { "kind": kind, f.name: "1" } });
                let e = check_disturbance(&wrong).unwrap_err();
                assert_eq!(e.path, format!("disturbance.{}", f.name));
                assert!(e.reason.starts_with("invalid type: string \"1\""), "{e}");
            }
        }
    }

    #[test]
    fn missing_and_unknown_fields_are_named() {
        let e =
            check_disturbance(&json!({ "disturbance": { "kind": "sinusoid", "amplitude": 1 } }))
                .unwrap_err();
        assert_eq!(e.path, "disturbance.frequency_hz");
        assert!(e.reason.contains("missing field `frequency_hz`"), "{e}");
        let e = check_disturbance(&json!({ "disturbance": { "kind": "zero", "value": 1 } }))
            .unwrap_err();
        assert_eq!(e.path, "disturbance.value");
        assert!(e.reason.contains("takes no fields"), "{e}");
        // Left to serde: no section, no kind, an unknown kind.
        for v in [
            json!({}),
            json!({ "disturbance": 3 }),
            json!({ "disturbance": { "value": 1 } }),
            json!({ "disturbance": { "kind": "square", "x": 1 } }),
        ] {
            assert_eq!(check_disturbance(&v), Ok(()), "{v}");
        }
    }
}
