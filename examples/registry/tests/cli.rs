//! `my-synctrack`, run as a user would: the shipped scenario and sweep with the user's plant
//! (`mass_spring_damper`) and law (`adaptive_pd`), its figures and schema, and the exit-2
//! messages for bad input.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::{Value, json};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh, not yet existing path in the test scratch folder.
fn fresh(name: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("registry-{}-{n}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

/// The shipped scenario as a JSON value.
fn mass_spring() -> Value {
    let text = std::fs::read_to_string(shipped("mass_spring.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Write `value` to a fresh file.
fn write(name: &str, value: &Value) -> PathBuf {
    let dir = fresh("in");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(value).unwrap()).unwrap();
    path
}

fn my_synctrack(args: &[&OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_my-synctrack"))
        .args(args)
        .output()
        .unwrap()
}

/// `my-synctrack run FILE --out DIR --quiet [extra]`.
fn run(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ];
    args.extend(extra.iter().map(OsStr::new));
    my_synctrack(&args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// trace.csv as (header, rows).
fn read_trace(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// ‖L⁻¹‖∞ of the scenario's graph, from `my-synctrack graph check --json`.
fn inv_l_norm_inf(scenario: &Value) -> f64 {
    let graph = write("graph.json", &scenario["graph"]);
    let o = my_synctrack(&[
        "graph".as_ref(),
        "check".as_ref(),
        graph.as_os_str(),
        "--json".as_ref(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let cert: Value = serde_json::from_slice(&o.stdout).unwrap();
    cert["inv_l_norm_inf"].as_f64().unwrap()
}

/// trace.csv read back: its header and rows.
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn col(&self, name: &str) -> usize {
        let c = self.header.iter().position(|h| h == name);
        c.unwrap_or_else(|| panic!("no column {name}"))
    }
    /// Follower i's (1-based) value of `stem` in `row`.
    fn at(&self, row: &[f64], stem: &str, i: usize) -> f64 {
        row[self.col(&format!("{stem}_{i}"))]
    }
    /// The largest `f(row, i)` over the rows from time `t0` on and every follower.
    fn max_from(&self, t0: f64, f: impl Fn(&[f64], usize) -> f64) -> f64 {
        let rows = self.rows.iter().filter(|r| r[0] >= t0);
        rows.flat_map(|r| (1..=6).map(|i| f(r, i)).collect::<Vec<_>>())
            .fold(0.0, f64::max)
    }
}

/// t = 0, everyone at rest, leader at 1 m: s_i = λ (y_i − y_ir) with y_ir the average of
/// i's in-neighbours (paper graph: 1 ← 0, 2 ← 1, 3 ← {0, 2}, 4 ← 3, 5 ← 4, 6 ← {5, 1}),
/// and u_i = −k s_i since k̂ = 0 before the first adaptation.
fn check_first_row(csv: &Csv) {
    let r0 = &csv.rows[0];
    let y0 = [1.0, 0.0, 0.3, 1.5, 0.6, 2.0, 1.2]; // y_d, then y_1..y_6
    let avg = |a: usize, b: usize| (y0[a] + y0[b]) / 2.0;
    let y_r = [y0[0], y0[1], avg(0, 2), y0[3], y0[4], avg(5, 1)];
    for i in 1..=6 {
        let s = 5.0 * (y0[i] - y_r[i - 1]);
        assert!((csv.at(r0, "s", i) - s).abs() < 1e-12, "s_{i}");
        assert!((csv.at(r0, "u", i) + 20.0 * s).abs() < 1e-9, "u_{i}");
        assert_eq!(csv.at(r0, "k_hat", i), 0.0);
    }
}

/// The shipped scenario runs; trace.csv has the law's `k_hat_i` columns (and no `eta`: the
/// plant has no internal state) and a first row that follows from the law and the graph by
/// hand; summary.json has `adaptation.max_k_hat`, the largest of those columns.
#[test]
fn run_records_the_law_diagnostic_and_tracks_within_the_bound() {
    let out = fresh("run");
    let o = run(&shipped("mass_spring.json"), &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let (header, rows) = read_trace(&out);
    let mut expect = vec!["t".to_string(), "y_d".to_string()];
    for i in 1..=6 {
        for c in ["y", "u", "s", "k_hat"] {
            expect.push(format!("{c}_{i}"));
        }
    }
    assert_eq!(header, expect);
    assert_eq!(rows.len(), 801, "every 10th sample of k = 0..=8000");
    let csv = Csv { header, rows };
    check_first_row(&csv);

    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["internal"], json!({"min": null, "max": null}));
    let max_k_hat = summary["adaptation"]["max_k_hat"].as_f64().unwrap();
    let trace_max = csv.max_from(0.0, |r, i| csv.at(r, "k_hat", i));
    assert!(
        max_k_hat > 1.0,
        "the gain adapted in the transient: {max_k_hat}"
    );
    // The same samples; serde_json (without `float_roundtrip`) may read the last bit off.
    assert!(
        (max_k_hat - trace_max).abs() <= 4.0 * f64::EPSILON * trace_max,
        "summary {max_k_hat} vs trace {trace_max}"
    );
    check_tracking_bound(&summary, &csv);
}

/// The tracking error after 4 s against the law's analysis, a priori and from the recorded s.
///
/// With `K_i = k + k̂_i ≥ k`, `ṡ_i = −(K_i/m) s_i + w_i` where
/// `w_i = λ (y_i' − y_ir') + b(x_i) − y_ir''` collects the spring and damper forces and the
/// neighbours' motion, so after the transient `|s_i| ≤ m w̄ / k`. With `e = y − y_d 1`,
/// `s = L (λ e + e')` (L = I − A of the row-normalised graph), so `λ e + e' = L⁻¹ s` and
/// `|e(t)|∞ ≤ ‖L⁻¹‖∞ sup|s| / λ + e^{−λ (t − t0)} |e(t0)|∞`. Near the leader
/// (`y_d ∈ [0.6, 1.41]` m, `|y_d'|, |y_d''| ≤ 0.4`) `|b| ≤ (c·0.4 + k_s·1.41)/m ≈ 3.0`, and
/// `w̄ ≤ 5` leaves room for the rest: with m = 1, k = 20, λ = 5, ‖L⁻¹‖∞ = 5 the error after
/// 4 s is below `5·1·5 / (5·20) = 0.25` m. Measured: 0.089 m (follower 5, three hops from
/// the leader), with sup |s| = 0.116 after 2 s (so w ≈ 2.3), a bound of 0.122 m.
fn check_tracking_bound(summary: &Value, csv: &Csv) {
    let max_err = summary["tracking"]["max_abs_error"].as_f64().unwrap();
    assert_eq!(summary["tracking"]["after"], json!(4.0));
    assert!(
        max_err < 0.25,
        "a priori: max |y_i − y_d| after 4 s = {max_err} m"
    );
    let (lambda, norm) = (5.0, inv_l_norm_inf(&mass_spring()));
    assert_eq!(norm, 5.0);
    // sup over the recorded samples from t0 = 2 s (5 % for the samples in between).
    let sup_s = csv.max_from(2.0, |r, i| csv.at(r, "s", i).abs());
    let at2 = csv.rows.iter().find(|r| r[0] >= 2.0).unwrap();
    let e2 = (1..=6)
        .map(|i| (csv.at(at2, "y", i) - at2[1]).abs())
        .fold(0.0, f64::max);
    let bound = 1.05 * norm * sup_s / lambda + (-lambda * 2.0_f64).exp() * e2;
    assert!(
        max_err <= bound,
        "{max_err} m > ‖L⁻¹‖∞ sup|s| / λ + … = {bound} m"
    );
}

/// `--plots`: the law's diagnostics give `fig4_diagnostics` (not the paper's `fig4_weights`),
/// and a plant without internal state gives no `fig5_internal`.
#[test]
fn plots_draw_the_diagnostics_figure_and_no_internal_one() {
    let mut v = mass_spring();
    v["horizon"] = json!(2.0);
    v["metrics"]["after"] = json!(1.0);
    let file = write("short.json", &v);
    let out = fresh("plots");
    let o = run(&file, &out, &["--plots"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for stem in ["fig2_altitude", "fig3_control", "fig4_diagnostics"] {
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png is a PNG");
        assert!(out.join(format!("{stem}.svg")).is_file());
    }
    for stem in ["fig4_weights", "fig5_internal"] {
        assert!(!out.join(format!("{stem}.png")).exists(), "{stem}.png");
    }
}

/// `schema` offers the user's plant and law with their own fields.
#[test]
fn schema_lists_the_user_plant_and_law() {
    let o = my_synctrack(&["schema".as_ref()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let schema: Value = serde_json::from_slice(&o.stdout).unwrap();
    // One plant matches (`model` is required: oneOf); a controller may match several laws
    // (`law` defaults to `sync`, which its aliases and baselines share: anyOf).
    let choice = |def: &str, key: &str, name: &str| -> Value {
        let of = if def == "PlantSpec" { "oneOf" } else { "anyOf" };
        let choices = schema["$defs"][def][of].as_array().unwrap();
        let c = choices
            .iter()
            .find(|c| c["properties"][key]["const"] == name);
        c.unwrap_or_else(|| panic!("{def} has no `{name}`")).clone()
    };
    let plant = choice("PlantSpec", "model", "mass_spring_damper");
    let params = &plant["properties"]["params"];
    assert_eq!(params["required"], json!(["mass", "damping", "stiffness"]));
    assert_eq!(params["additionalProperties"], json!(false));
    let law = choice("ControllerSpec", "law", "adaptive_pd");
    assert_eq!(law["required"], json!(["lambda", "k", "gamma"]));
    for field in ["sigma", "k_hat0", "u_max"] {
        assert!(law["properties"][field].is_object(), "{field}");
    }
    // The built-in choices are still there.
    choice("PlantSpec", "model", "xcell50");
    choice("ControllerSpec", "law", "sync");
}

/// The shipped sweep (k × γ of the user law) runs and records every run; the error falls as
/// the gain rises (the bound above is ∝ 1/k), and k̂ moves only when γ > 0.
#[test]
fn sweep_over_the_user_law_gain_writes_results() {
    let out = fresh("sweep");
    let sweep = shipped("sweeps/gain.json");
    let o = my_synctrack(&[
        "sweep".as_ref(),
        sweep.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--jobs".as_ref(),
        "2".as_ref(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        read_json(&out.join("sweep.json"))["format"],
        "synctrack-sweep/1"
    );
    let text = std::fs::read_to_string(out.join("results.jsonl")).unwrap();
    let records: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(records.len(), 6, "3 gains × 2 adaptation rates");
    let get = |k: f64, gamma: f64| -> (f64, f64) {
        let r = records.iter().find(|r| {
            r["params"]["controller.k"] == json!(k)
                && r["params"]["controller.gamma"] == json!(gamma)
        });
        let s = &r.unwrap_or_else(|| panic!("no run k = {k}, γ = {gamma}"))["summary"];
        assert_eq!(s["status"], "ok", "k = {k}, γ = {gamma}");
        let err = s["tracking"]["max_abs_error"].as_f64().unwrap();
        (err, s["adaptation"]["max_k_hat"].as_f64().unwrap())
    };
    // Measured (γ = 0): 0.479, 0.0964, 0.0250 m for k = 5, 20, 80; (γ = 20): 0.169, 0.0830,
    // 0.0245 m.
    for pair in [[5.0, 20.0], [20.0, 80.0]] {
        let (lo, hi) = (get(pair[0], 0.0), get(pair[1], 0.0));
        assert!(
            hi.0 < lo.0 / 3.0,
            "PD: 4× the gain, error {} → {} m",
            lo.0,
            hi.0
        );
        assert!(get(pair[1], 20.0).0 < get(pair[0], 20.0).0);
    }
    for k in [5.0, 20.0, 80.0] {
        assert_eq!(get(k, 0.0).1, 0.0, "γ = 0 never moves k̂ from k_hat0 = 0");
        assert!(get(k, 20.0).1 > 0.0);
    }
    // Where the fixed gain is weakest the adapted k̂ (up to 20) matters most.
    assert!(get(5.0, 20.0).0 < get(5.0, 0.0).0 / 2.0);
}

/// Exit 2, a message with `expect` in it, and nothing written.
fn assert_bad_input(value: &Value, expect: &[&str]) {
    let file = write("bad.json", value);
    let out = fresh("bad");
    let o = run(&file, &out, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for e in expect {
        assert!(err.contains(e), "`{e}` not in: {err}");
    }
    assert!(!out.exists(), "bad input writes nothing");
}

#[test]
fn bad_plant_params_name_their_field() {
    let mut v = mass_spring();
    v["plant"]["params"]["mass"] = json!(-1.0);
    assert_bad_input(&v, &["field `plant.params.mass`", "must be finite and > 0"]);
    let mut v = mass_spring();
    v["plant"]["params"]["stifness"] = json!(2.0);
    assert_bad_input(&v, &["field `plant.params.stifness`", "unknown field"]);
    let mut v = mass_spring();
    v["controller"]["lambda"] = json!(0.0);
    assert_bad_input(&v, &["field `controller.lambda`"]);
}

#[test]
fn unknown_plant_model_names_the_known_ones() {
    let mut v = mass_spring();
    v["plant"]["model"] = json!("mass_spring");
    assert_bad_input(
        &v,
        &[
            "field `plant.model`",
            "unknown plant `mass_spring`",
            "chain, mass_spring_damper, quadrotor_altitude, xcell50",
        ],
    );
}

/// The law checks the plant it is given: a third-order chain is refused at `controller.law`.
#[test]
fn the_user_law_refuses_a_plant_of_another_relative_degree() {
    let mut v = mass_spring();
    v["plant"] = json!({"model": "chain", "params": {"order": 3, "g0": 1.0},
                        "initial_states": vec![[0.0, 0.0, 0.0]; 6]});
    v["reference"]["denominator"] = json!([1.0, 3.0, 3.0, 1.0]);
    v["reference"]["gain"] = json!(1.0);
    v["reference"]["initial_state"] = json!([1.0, 0.0, 0.0]);
    assert_bad_input(
        &v,
        &[
            "field `controller.law`",
            "relative degree 2; the plant has 3",
        ],
    );
}
