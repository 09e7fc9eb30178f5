//! Merge inputs: `read_results` on a results.jsonl and `merge` of a folder holding it.
//! The input is the results.jsonl text; if it holds a NUL byte, the part before it is the
//! folder's sweep.json and the part after it the results (else the smoke sweep's manifest).
//! The library reads files only, so each input is written to a temporary folder.
#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use synctrack_sweep::{MANIFEST_FILE, RESULTS_FILE, merge, read_results};

const SMOKE_MANIFEST: &str = include_str!("../../crates/sweep/tests/data/smoke/whole/sweep.json");

fn dirs() -> &'static (PathBuf, PathBuf) {
    static DIRS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    DIRS.get_or_init(|| {
        let root =
            std::env::temp_dir().join(format!("synctrack-fuzz-merge-{}", std::process::id()));
        let input = root.join("in");
        let out = root.join("out");
        std::fs::create_dir_all(&input).unwrap();
        (input, out)
    })
}

fuzz_target!(|data: &[u8]| {
    let (manifest, results) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (SMOKE_MANIFEST.as_bytes(), data),
    };
    let (input, out) = dirs();
    std::fs::write(input.join(MANIFEST_FILE), manifest).unwrap();
    std::fs::write(input.join(RESULTS_FILE), results).unwrap();
    let _ = read_results(&input.join(RESULTS_FILE));
    let _ = std::fs::remove_dir_all(out);
    let _ = merge(std::slice::from_ref(input), Some(out));
});
