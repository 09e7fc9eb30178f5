//! Sweep files: `SweepSpec::from_json_str` and `SweepSpec::check` (validate and expand),
//! then the runs' scenarios and shards.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use synctrack_sweep::{Base, Shard, SweepSpec};

/// Sweeps may have up to `MAX_RUNS` = 10^7 runs (documented); expanding that many costs
/// gigabytes, so inputs whose axes multiply past this are skipped.
const MAX_FUZZ_RUNS: f64 = 10_000.0;

fn planned_runs(spec: &SweepSpec) -> f64 {
    let mut n = 1.0f64;
    for axis in &spec.axes {
        let values = axis.values.as_ref().map_or(0, Vec::len);
        let draws = axis.draws.as_ref().map_or(0, |d| d.count);
        n *= values.max(draws).max(1) as f64;
    }
    if let Some(r) = &spec.replicates {
        n *= r.count.max(1) as f64;
    }
    n
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(spec) = SweepSpec::from_json_str(text, "fuzz.json") else {
        return;
    };
    // A base given as a path reads that file (any path: /dev/zero, /proc/...); that is the
    // user's own choice, not input parsing, so only inline bases are expanded here.
    if matches!(spec.base, Base::File(_)) || planned_runs(&spec) > MAX_FUZZ_RUNS {
        return;
    }
    let Ok(sweep) = spec.check(Path::new("/nonexistent-fuzz-dir"), "fuzz.json") else {
        return;
    };
    let _ = sweep.fingerprint();
    for run in sweep.runs().iter().take(4) {
        let _ = run.scenario();
        let _ = run.params_text();
    }
    for k in 1..=3 {
        if let Ok(shard) = Shard::new(k, 3) {
            let _ = sweep.shard_runs(shard).count();
        }
    }
    let _ = sweep.spec_inline();
});
