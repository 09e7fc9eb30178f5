//! Arbitrary JSON documents for the `parsers_never_panic` proptests of the sim, graph and
//! sweep crates (the CI side of the fuzzing, docs/fuzzing.md): leaves with edge numbers, trees
//! keyed by a parser's own field names, and edits that replace, insert or remove a field of a
//! real document.

use proptest::prelude::*;
use serde_json::{Map, Value, json};

fn leaf(keys: &'static [&'static str]) -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        (-3i64..20).prop_map(Value::from),
        prop_oneof![
            Just(0u64),
            Just(u64::MAX),
            Just(1 << 30),
            Just((1 << 24) + 1),
            Just(100_001)
        ]
        .prop_map(Value::from),
        Just(json!(i64::MIN)),
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1e-300),
            Just(1e300),
            Just(-1.0),
            Just(0.5),
            Just(f64::MAX),
            -1e3f64..1e3,
        ]
        .prop_map(Value::from),
        prop::sample::select(keys).prop_map(Value::from),
        ".{0,8}".prop_map(Value::from),
    ]
}

/// Arbitrary JSON trees (depth ≤ 4) whose leaves include edge numbers and whose object keys
/// are often `keys`.
pub fn arbitrary_value(keys: &'static [&'static str]) -> impl Strategy<Value = Value> {
    leaf(keys).prop_recursive(4, 48, 6, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop_oneof![prop::sample::select(keys).prop_map(String::from), ".{0,6}"],
                    inner
                ),
                0..6
            )
            .prop_map(|kv| Value::Object(kv.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// Every path (as a list of steps) of a value, the root included.
fn paths(v: &Value, here: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, child) in m {
                here.push(Step::Key(k.clone()));
                paths(child, here, out);
                here.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                here.push(Step::Index(i));
                paths(child, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

/// One step of a path into a JSON value.
#[derive(Clone, Debug)]
pub enum Step {
    /// An object key.
    Key(String),
    /// An array index.
    Index(usize),
}

fn at<'a>(v: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// One edit of a document.
#[derive(Clone, Debug)]
pub enum Mutation {
    /// Replace the field at path number `n` (mod the number of paths).
    Replace(usize, Value),
    /// Add `key: value` to the object at path number `n`, if it is an object.
    Insert(usize, String, Value),
    /// Remove the field at path number `n`.
    Remove(usize),
}

/// Edits that replace, insert (under one of `keys`) or remove a field.
pub fn mutation(keys: &'static [&'static str]) -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), arbitrary_value(keys)).prop_map(|(n, v)| Mutation::Replace(n, v)),
        2 => (any::<usize>(), prop::sample::select(keys), arbitrary_value(keys))
            .prop_map(|(n, k, v)| Mutation::Insert(n, k.to_owned(), v)),
        1 => any::<usize>().prop_map(Mutation::Remove),
    ]
}

/// Apply `m` to `doc` (paths are taken modulo the number of paths of `doc`).
pub fn apply(doc: &mut Value, m: &Mutation) {
    let mut all = Vec::new();
    paths(doc, &mut Vec::new(), &mut all);
    match m {
        Mutation::Replace(n, v) => *at(doc, &all[n % all.len()]) = v.clone(),
        Mutation::Insert(n, k, v) => {
            if let Value::Object(map) = at(doc, &all[n % all.len()]) {
                map.insert(k.clone(), v.clone());
            }
        }
        Mutation::Remove(n) => {
            let path = &all[n % all.len()];
            if let Some((last, parent)) = path.split_last() {
                match (at(doc, parent), last) {
                    (Value::Object(map), Step::Key(k)) => {
                        map.remove(k);
                    }
                    (Value::Array(a), Step::Index(i)) => {
                        a.remove(*i);
                    }
                    _ => {}
                }
            }
        }
    }
}

/// Teams above 10 000 followers or generators asked for more than 10^5 edges are skipped:
/// validation allocates per follower, and `MAX_FOLLOWERS` (2^24) legitimately costs
/// gigabytes (docs/fuzzing.md).
pub fn too_big(v: &Value) -> bool {
    match v {
        Value::Object(m) => {
            let n = m.get("followers").and_then(Value::as_f64).unwrap_or(0.0);
            let e = m.get("extra_edges").and_then(Value::as_f64).unwrap_or(0.0);
            let d = m
                .get("mean_in_degree")
                .and_then(Value::as_f64)
                .unwrap_or(0.0);
            n > 10_000.0 || e > 1e5 || d * n.max(1.0) > 1e5 || m.values().any(too_big)
        }
        Value::Array(a) => a.iter().any(too_big),
        _ => false,
    }
}
