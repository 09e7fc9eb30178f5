//! `synctrack run` on the paper scenario (shortened to 8 s so the test stays quick): the
//! files follow interfaces.md, the first sample matches a hand computation from the model,
//! and the done-when criterion holds — tracking errors within a few millimetres
//! after a few seconds, no saturation after the initial transient.

mod run_common;

use run_common::*;
use serde_json::json;

/// X-Cell 50 constants from docs/model.md (the default table).
const A: [f64; 15] = [
    -17.67, -0.1, -0.1, 5.31e-4, 1.5364e-2, 2.82e-7, 1.632e-5, -13.92, -0.7, -0.0028, -0.0028,
    434.88, -800.0, -0.1, -65.0,
];

/// s(0) of a follower at rest (z2 = z5 = 0) that hears only the leader at x_d = (5.5, 0, 0, 0),
/// y_d'''' = 0: s = 64 (y − 5.5) + 12 y'' + y''' with y'' = f2, y''' = a1 f2 + 2 c z3 f3.
fn s_at_rest(z1: f64, z3: f64, z4: f64) -> f64 {
    let c = |z4: f64| A[3] + A[4] * z4 - (A[5] + A[6] * z4).sqrt();
    let f2 = A[0] + c(z4) * z3 * z3;
    // a_th makes z3' = 0 at the trim (95.3567, 0.22).
    let (zt, pt) = (95.3567, 0.22);
    let a_th = -(A[7] + A[8] * zt + (A[9] * f64::sin(pt) + A[10]) * zt * zt);
    let f3 = A[7] + A[8] * z3 + (A[9] * z4.sin() + A[10]) * z3 * z3 + a_th;
    let y3 = A[1] * f2 + 2.0 * c(z4) * z3 * f3;
    64.0 * (z1 - 5.5) + 12.0 * f2 + y3
}

#[test]
fn the_paper_team_tracks_within_millimetres_without_saturating() {
    let mut v = scenario("paper.json");
    v["horizon"] = json!(8.0);
    let file = write("paper8.json", &v);
    let out = fresh("paper");
    let o = run(&file, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let (header, rows) = read_trace(&out);
    let mut expect = vec!["t".to_string(), "y_d".to_string()];
    for i in 1..=6 {
        for c in ["y", "u", "s", "theta_norm", "phi_hat", "eta"] {
            expect.push(format!("{c}_{i}"));
        }
    }
    assert_eq!(header, expect);
    assert_eq!(rows.len(), 801, "every 10th sample of k = 0..=8000");
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();

    // First row: the paper's initial conditions, and u_1 = −sign(g)·k·s_1 = 3 s_1 with
    // θ̂ = 0, φ̂ = 0, s_1 from the model by hand.
    let r0 = &rows[0];
    assert_eq!((r0[0], r0[1]), (0.0, 5.5));
    for (i, y0) in [4.3, 4.8, 5.9, 6.2, 6.8, 7.4].into_iter().enumerate() {
        assert_eq!(r0[col(&format!("y_{}", i + 1))], y0);
    }
    let s1 = s_at_rest(4.3, 95.3567, 0.222);
    assert!(
        (r0[col("s_1")] - s1).abs() < 1e-9 * s1.abs(),
        "{} vs {s1}",
        r0[col("s_1")]
    );
    assert!((r0[col("u_1")] - 3.0 * s1).abs() < 1e-9 * s1.abs());
    assert_eq!((r0[col("theta_norm_1")], r0[col("phi_hat_1")]), (0.0, 0.0));
    assert_eq!(r0[col("eta_3")], 95.4);

    // Done-when: "tracking errors converge to a neighbourhood of a few millimetres within
    // seconds, with no saturation after the initial transient". Initial errors are up to
    // 1.9 m (follower 6 starts at 7.4 m); from t = 5 s every error is below 1 cm, and no
    // input touches ±400 mrad after the first second.
    let e0 = (1..=6)
        .map(|i| (r0[col(&format!("y_{i}"))] - r0[1]).abs())
        .fold(0.0, f64::max);
    assert!(e0 > 1.8);
    let summary = read_summary(&out);
    let max_err = summary["tracking"]["max_abs_error"].as_f64().unwrap();
    assert_eq!(summary["tracking"]["after"], json!(5.0));
    assert!(max_err < 0.01, "max |y_i − y_d| over t ≥ 5 s = {max_err} m");
    for row in rows.iter().filter(|r| r[0] >= 1.0) {
        for i in 1..=6 {
            let u = row[col(&format!("u_{i}"))];
            assert!(u.abs() < 400.0, "u_{i} = {u} at t = {}", row[0]);
        }
    }
    assert_eq!(summary["control"]["saturated_fraction_after"], json!(0.0));
    // Internal dynamics bounded near hover (Fig. 5): the rotor speed stays within 1 rad/s
    // of the trim 95.3567 rad/s.
    let (lo, hi) = (
        summary["internal"]["min"].as_f64().unwrap(),
        summary["internal"]["max"].as_f64().unwrap(),
    );
    assert!(lo > 94.3567 && hi < 96.3567, "{lo} {hi}");
    // The summary counts every control sample, the trace every 10th: the trace's largest
    // error is a lower bound of the summary's, and close to it (the error changes little in
    // 10 ms once it tracks).
    let mut from_trace: f64 = 0.0;
    for row in rows.iter().filter(|r| r[0] >= 5.0) {
        for i in 1..=6 {
            from_trace = from_trace.max((row[col(&format!("y_{i}"))] - row[1]).abs());
        }
    }
    assert!(
        from_trace <= max_err && max_err - from_trace < 1e-3 * max_err,
        "{from_trace} vs {max_err}"
    );
    for key in ["followers", "t_final"] {
        assert!(summary.get(key).is_some());
    }
    assert_eq!(summary["followers"], json!(6));
    assert_eq!(summary["t_final"], json!(8.0));
    assert_eq!(summary["performance"]["control_steps"], json!(8001));
    assert_eq!(summary["status"], json!("ok"));
}

#[test]
fn schema_prints_a_json_schema_of_the_scenario_file() {
    let o = synctrack(&["schema".as_ref()], &[]);
    assert_eq!(o.status.code(), Some(0));
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let props = schema["properties"].as_object().unwrap();
    let paper = scenario("paper.json");
    for key in paper.as_object().unwrap().keys() {
        assert!(props.contains_key(key), "schema lacks {key}");
    }
    assert_eq!(
        schema["additionalProperties"],
        json!(false),
        "unknown fields are rejected"
    );
    let required: Vec<&str> = schema["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    for key in [
        "horizon",
        "sample_period",
        "graph",
        "plant",
        "reference",
        "controller",
    ] {
        assert!(required.contains(&key), "{key} should be required");
    }
}
