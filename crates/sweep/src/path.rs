//! Dotted JSON paths into a scenario: `controller.k`, `graph.generator.seed`,
//! `controller.lambda.0` (a segment that meets an array is an index).

use serde_json::Value;

/// A parsed dotted path. Object keys that contain a `.` cannot be addressed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct JsonPath {
    text: String,
    segments: Vec<String>,
}

impl JsonPath {
    /// Parse `a.b.0.c`; every segment must be non-empty.
    pub(crate) fn parse(text: &str) -> Result<Self, String> {
        if text.is_empty() {
            return Err("the path is empty".into());
        }
        let segments: Vec<String> = text.split('.').map(str::to_owned).collect();
        if segments.iter().any(String::is_empty) {
            return Err(format!(
                "`{text}` has an empty segment (write fields separated by single dots, e.g. `controller.k`)"
            ));
        }
        Ok(JsonPath {
            text: text.to_owned(),
            segments,
        })
    }

    /// The path as written.
    pub(crate) fn as_str(&self) -> &str {
        &self.text
    }

    /// True when `self` is `other` or lies inside it (`controller.k` inside `controller`).
    pub(crate) fn starts_with(&self, other: &JsonPath) -> bool {
        self.segments.len() >= other.segments.len()
            && self.segments[..other.segments.len()] == other.segments[..]
    }

    /// The existing value at this path, or why there is none.
    pub(crate) fn get_mut<'a>(&self, root: &'a mut Value) -> Result<&'a mut Value, String> {
        let mut node = root;
        for (depth, segment) in self.segments.iter().enumerate() {
            let here = self.prefix(depth);
            node = step_mut(node, segment, &here)?;
        }
        Ok(node)
    }

    /// Replace the value at this path; the path must exist.
    pub(crate) fn replace(&self, root: &mut Value, value: Value) -> Result<(), String> {
        *self.get_mut(root)? = value;
        Ok(())
    }

    /// Set the value at this path, adding the last field when its parent is an object that
    /// lacks it (the parent itself must exist).
    pub(crate) fn insert(&self, root: &mut Value, value: Value) -> Result<(), String> {
        let (last, parents) = self
            .segments
            .split_last()
            .ok_or_else(|| "the path is empty".to_owned())?;
        let mut node = root;
        for (depth, segment) in parents.iter().enumerate() {
            node = step_mut(node, segment, &self.prefix(depth))?;
        }
        match node {
            Value::Object(map) => {
                map.insert(last.clone(), value);
                Ok(())
            }
            _ => self.replace_leaf(node, last, value),
        }
    }

    fn replace_leaf(&self, node: &mut Value, last: &str, value: Value) -> Result<(), String> {
        let here = self.prefix(self.segments.len() - 1);
        *step_mut(node, last, &here)? = value;
        Ok(())
    }

    /// The first `depth` segments, joined (for messages); `(root)` for none.
    fn prefix(&self, depth: usize) -> String {
        if depth == 0 {
            "(root)".into()
        } else {
            self.segments[..depth].join(".")
        }
    }
}

/// One step down from `node` (found at `here`) by `segment`.
fn step_mut<'a>(node: &'a mut Value, segment: &str, here: &str) -> Result<&'a mut Value, String> {
    match node {
        Value::Object(map) => {
            if map.contains_key(segment) {
                return map
                    .get_mut(segment)
                    .ok_or_else(|| format!("`{here}` has no field `{segment}`"));
            }
            let mut keys: Vec<&str> = map.keys().map(String::as_str).collect();
            keys.sort_unstable();
            let listed = if keys.len() > 12 {
                format!("{}, ...", keys[..12].join(", "))
            } else {
                keys.join(", ")
            };
            Err(format!(
                "`{here}` has no field `{segment}` (its fields: {listed})"
            ))
        }
        Value::Array(items) => {
            let len = items.len();
            let index: usize = segment
                .parse()
                .map_err(|_| format!("`{here}` is an array; `{segment}` is not an index"))?;
            items.get_mut(index).ok_or_else(|| {
                format!("`{here}` has {len} elements; index {index} is out of range")
            })
        }
        other => Err(format!(
            "`{here}` is {}, which has no field `{segment}`",
            kind(other)
        )),
    }
}

/// "a number", "a string", ... for messages.
pub(crate) fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn replace_reaches_nested_fields_and_array_elements() {
        let mut v = json!({"controller": {"k": 3.0, "lambda": [64.0, 48.0, 12.0]}});
        JsonPath::parse("controller.k")
            .unwrap()
            .replace(&mut v, json!(5.0))
            .unwrap();
        JsonPath::parse("controller.lambda.1")
            .unwrap()
            .replace(&mut v, json!(7.0))
            .unwrap();
        assert_eq!(
            v,
            json!({"controller": {"k": 5.0, "lambda": [64.0, 7.0, 12.0]}})
        );
    }

    #[test]
    fn replace_refuses_to_create_a_missing_field() {
        let mut v = json!({"controller": {"k": 3.0}});
        let err = JsonPath::parse("controller.kk")
            .unwrap()
            .replace(&mut v, json!(1))
            .unwrap_err();
        assert!(err.contains("`controller` has no field `kk`"), "{err}");
        assert!(err.contains("its fields: k"), "{err}");
        assert_eq!(v, json!({"controller": {"k": 3.0}}));
    }

    #[test]
    fn index_out_of_range_and_non_index_are_errors() {
        let mut v = json!({"l": [1, 2]});
        let e = JsonPath::parse("l.2").unwrap().get_mut(&mut v).unwrap_err();
        assert!(e.contains("2 elements"), "{e}");
        let e = JsonPath::parse("l.x").unwrap().get_mut(&mut v).unwrap_err();
        assert!(e.contains("not an index"), "{e}");
        let e = JsonPath::parse("l.0.z")
            .unwrap()
            .get_mut(&mut v)
            .unwrap_err();
        assert!(e.contains("`l.0` is a number"), "{e}");
    }

    #[test]
    fn insert_adds_a_field_to_an_existing_object_only() {
        let mut v = json!({"a": {}});
        JsonPath::parse("a.b")
            .unwrap()
            .insert(&mut v, json!(1))
            .unwrap();
        assert_eq!(v, json!({"a": {"b": 1}}));
        let e = JsonPath::parse("x.y")
            .unwrap()
            .insert(&mut v, json!(1))
            .unwrap_err();
        assert!(e.contains("`(root)` has no field `x`"), "{e}");
    }

    #[test]
    fn empty_segments_are_rejected() {
        assert!(JsonPath::parse("").is_err());
        assert!(JsonPath::parse("a..b").is_err());
        assert!(JsonPath::parse(".a").is_err());
    }

    #[test]
    fn prefix_relation_is_by_segment_not_by_text() {
        let a = JsonPath::parse("controller.k").unwrap();
        let b = JsonPath::parse("controller").unwrap();
        let c = JsonPath::parse("control").unwrap();
        assert!(a.starts_with(&b));
        assert!(!a.starts_with(&c));
        assert!(!b.starts_with(&a));
    }
}
