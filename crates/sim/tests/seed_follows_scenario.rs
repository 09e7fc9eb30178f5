//! Every seeded part follows the scenario `seed` unless the file gives it its own (issue 11,
//! item 3): a sweep over `seed` draws new airframes (`uncertainty`) and new band-limited
//! disturbances in every replicate, and a part with its own seed keeps it whatever the
//! scenario seed.

use std::path::Path;
use std::sync::{Arc, Mutex};

use serde_json::{Value, json};
use synctrack_plant::ChainParams;
use synctrack_sim::error::InvalidField;
use synctrack_sim::scenario::{Registry, Scenario};

fn scenario_file(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// Write `seed` into `v[section]`, or remove it there when `None`.
fn pin(v: &mut Value, section: &str, seed: Option<u64>) {
    let obj = v[section]
        .as_object_mut()
        .unwrap_or_else(|| panic!("no `{section}` section"));
    match seed {
        Some(s) => obj.insert("seed".into(), json!(s)),
        None => obj.remove("seed"),
    };
}

/// disturbed.json (xcell50 with `uncertainty` and a `band_limited_noise` disturbance) with
/// scenario seed `seed` and the two per-part seeds set as given (`None`: left out).
fn disturbed_value(
    seed: u64,
    uncertainty: Option<u64>,
    disturbance: Option<u64>,
    horizon: f64,
) -> Value {
    let mut v = scenario_file("disturbed.json");
    assert_eq!(v["disturbance"]["kind"], "band_limited_noise");
    v["seed"] = json!(seed);
    v["horizon"] = json!(horizon);
    pin(&mut v, "uncertainty", uncertainty);
    pin(&mut v, "disturbance", disturbance);
    v
}

fn disturbed(seed: u64, uncertainty: Option<u64>, disturbance: Option<u64>) -> Scenario {
    Scenario::from_value(disturbed_value(seed, uncertainty, disturbance, 1.0), "test")
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Every follower's (b(x), g(x)) at one common state: a fingerprint of its airframe.
fn airframes(s: &Scenario) -> Vec<(f64, f64)> {
    let x = [5.5, 0.0, 95.3567, 0.22, 0.0];
    (0..s.followers())
        .map(|agent| s.plants().normal_form(agent, &x))
        .collect()
}

/// Every follower's d(t) on a grid of 200 instants over 10 s.
fn disturbances(s: &Scenario) -> Vec<Vec<f64>> {
    let d = s
        .setup()
        .disturbances()
        .expect("band-limited noise is a disturbance");
    assert_eq!(d.len(), s.followers());
    d.iter()
        .map(|di| (0..200).map(|k| di.value(0.05 * k as f64)).collect())
        .collect()
}

fn differs(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-6)
}

#[test]
fn without_per_part_seeds_another_scenario_seed_gives_other_airframes_and_disturbances() {
    let (one, two) = (disturbed(1, None, None), disturbed(2, None, None));
    let (f1, f2) = (airframes(&one), airframes(&two));
    assert_eq!(f1.len(), 6);
    for agent in 0..6 {
        assert_ne!(f1[agent], f2[agent], "follower {}'s airframe", agent + 1);
    }
    let (d1, d2) = (disturbances(&one), disturbances(&two));
    for (i, (a, b)) in d1.iter().zip(&d2).enumerate() {
        // Not trivially zero: the amplitude bound is 10 mrad.
        assert!(a.iter().any(|v| v.abs() > 0.5), "follower {}: {a:?}", i + 1);
        assert!(differs(a, b), "follower {}'s disturbance", i + 1);
    }
}

#[test]
fn the_same_scenario_seed_gives_the_same_airframes_and_disturbances() {
    let (a, b) = (disturbed(7, None, None), disturbed(7, None, None));
    assert_eq!(airframes(&a), airframes(&b));
    assert_eq!(disturbances(&a), disturbances(&b));
    // Different followers still get different airframes and noise from one seed.
    assert_ne!(airframes(&a)[0], airframes(&a)[1]);
    assert!(differs(&disturbances(&a)[0], &disturbances(&a)[1]));
}

#[test]
fn an_absent_part_seed_is_exactly_the_scenario_seed() {
    let following = disturbed(5, None, None);
    let written = disturbed(0, Some(5), Some(5));
    assert_eq!(airframes(&following), airframes(&written));
    assert_eq!(disturbances(&following), disturbances(&written));
}

#[test]
fn a_per_part_seed_overrides_the_scenario_seed() {
    // disturbed.json's own pins (uncertainty 1, disturbance 2) under two scenario seeds.
    let (p1, p2) = (
        disturbed(1, Some(1), Some(2)),
        disturbed(2, Some(1), Some(2)),
    );
    assert_eq!(airframes(&p1), airframes(&p2));
    assert_eq!(disturbances(&p1), disturbances(&p2));
    // ... and they are the pinned seeds' draws, not the scenario seed's.
    assert_eq!(airframes(&p2), airframes(&disturbed(1, None, None)));
    assert_ne!(airframes(&p2), airframes(&disturbed(2, None, None)));
    assert_eq!(disturbances(&p1), disturbances(&disturbed(2, None, None)));
    assert_ne!(disturbances(&p1), disturbances(&disturbed(1, None, None)));

    // Pinning one part leaves the other following the scenario seed.
    let (u1, u2) = (disturbed(1, Some(9), None), disturbed(2, Some(9), None));
    assert_eq!(airframes(&u1), airframes(&u2));
    assert!(differs(&disturbances(&u1)[0], &disturbances(&u2)[0]));
    let (n1, n2) = (disturbed(1, None, Some(9)), disturbed(2, None, Some(9)));
    assert_ne!(airframes(&n1)[0], airframes(&n2)[0]);
    assert_eq!(disturbances(&n1), disturbances(&n2));

    // One part's seed does not move another part's stream.
    assert_eq!(disturbances(&u1), disturbances(&disturbed(1, None, None)));
    assert_eq!(airframes(&n1), airframes(&disturbed(1, None, None)));
}

#[test]
fn a_short_run_differs_between_scenario_seeds_and_repeats_for_one() {
    let run = |seed: u64| {
        let v = disturbed_value(seed, None, None, 0.2);
        let s = Scenario::from_value(v, "test").unwrap_or_else(|e| panic!("{e}"));
        let out = s.run(&mut []).unwrap();
        assert!(out.error.is_none(), "{:?}", out.error);
        out.trace
    };
    let (t1, t1_again, t2) = (run(1), run(1), run(2));
    assert_eq!(t1, t1_again);
    assert_eq!(t1.agents.len(), 6);
    assert_eq!(t1.t.len(), 21);
    for (i, (a, b)) in t1.agents.iter().zip(&t2.agents).enumerate() {
        assert!(differs(&a.u, &b.u), "follower {}'s input", i + 1);
    }
}

#[test]
fn a_registered_plant_sees_the_uncertainty_seed_resolved() {
    let seen: Arc<Mutex<Vec<Option<u64>>>> = Arc::default();
    let mut registry = Registry::builtin();
    let log = Arc::clone(&seen);
    registry.plant(
        "probe",
        "a chain that logs its context",
        move |p: ChainParams, ctx| {
            log.lock()
                .unwrap()
                .push(ctx.uncertainty.and_then(|u| u.seed));
            let plant = p
                .validate()
                .map_err(|e| InvalidField::new("", e.to_string()))?;
            Ok(vec![plant; ctx.followers])
        },
    );
    let build = |seed: u64, own: Option<u64>| {
        let mut v = scenario_file("chain.json");
        v["seed"] = json!(seed);
        v["plant"]["model"] = json!("probe");
        v["uncertainty"] = json!({"bound": 0.1});
        pin(&mut v, "uncertainty", own);
        Scenario::from_value_with(v, "test", &registry).unwrap_or_else(|e| panic!("{e}"));
    };
    build(3, None);
    build(3, Some(11));
    build(4, None);
    assert_eq!(*seen.lock().unwrap(), vec![Some(3), Some(11), Some(4)]);
}
