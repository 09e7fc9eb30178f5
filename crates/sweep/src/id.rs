//! Stable run ids and sweep fingerprints: SHA-256 of canonical JSON.
//!
//! Canonical JSON here is serde_json's compact text with the keys of every object sorted
//! (byte order), whatever map type serde_json was built with. Numbers keep serde_json's
//! shortest round-trip text (`3.0` stays `3.0`, `3` stays `3`), so the same file gives the
//! same ids on every platform and Rust version.

use std::collections::BTreeMap;

use serde_json::Value;
use sha2::{Digest, Sha256};

/// Number of hex digits of a run id (64 bits of SHA-256).
pub const ID_HEX_DIGITS: usize = 16;

/// Canonical compact JSON text of `value` (object keys sorted at every level).
pub fn canonical_json(value: &Value) -> String {
    let mut out = String::new();
    write_canonical(value, &mut out);
    out
}

fn write_canonical(value: &Value, out: &mut String) {
    match value {
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort_unstable();
            out.push('{');
            for (i, key) in keys.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String((*key).clone()).to_string());
                out.push(':');
                write_canonical(&map[key.as_str()], out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(item, out);
            }
            out.push(']');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}

/// Lower-case hex SHA-256 of `text`.
pub fn sha256_hex(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    let mut hex = String::with_capacity(64);
    for byte in digest {
        hex.push_str(&format!("{byte:02x}"));
    }
    hex
}

/// The canonical text a run id hashes: the assignments as `[[path, value], ...]` sorted by
/// path (a `BTreeMap` is sorted), so the order of axes in the sweep file does not matter.
pub fn params_canonical(params: &BTreeMap<String, Value>) -> String {
    let pairs: Vec<Value> = params
        .iter()
        .map(|(path, value)| Value::Array(vec![Value::String(path.clone()), value.clone()]))
        .collect();
    canonical_json(&Value::Array(pairs))
}

/// The id of a run: the first [`ID_HEX_DIGITS`] hex digits of SHA-256 of
/// [`params_canonical`].
pub fn run_id(params: &BTreeMap<String, Value>) -> String {
    let mut hex = sha256_hex(&params_canonical(params));
    hex.truncate(ID_HEX_DIGITS);
    hex
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn sha256_matches_the_published_test_vector() {
        // FIPS 180-2 appendix B.1: SHA-256("abc").
        assert_eq!(
            sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn canonical_json_sorts_keys_at_every_level() {
        let v = json!({"b": 1, "a": {"d": [1, {"z": 0, "y": 2.5}], "c": "x"}});
        assert_eq!(
            canonical_json(&v),
            r#"{"a":{"c":"x","d":[1,{"y":2.5,"z":0}]},"b":1}"#
        );
    }

    #[test]
    fn run_id_of_a_known_input_matches_an_independent_sha256() {
        let params: BTreeMap<String, Value> = [
            ("seed".to_owned(), json!(1)),
            ("controller.k".to_owned(), json!(3.0)),
        ]
        .into_iter()
        .collect();
        assert_eq!(
            params_canonical(&params),
            r#"[["controller.k",3.0],["seed",1]]"#
        );
        // python3 -c 'import hashlib;print(hashlib.sha256(b"[[\"controller.k\",3.0],[\"seed\",1]]").hexdigest()[:16])'
        assert_eq!(run_id(&params), "242e4a92bbbabac5");
    }
}
