//! Input disturbances: closed forms, the amplitude bound, band limitation (Bernstein's
//! inequality), determinism by seed and per-agent independence, serde and validation.

use synctrack_plant::{DisturbanceSpec, PlantError};

fn noise(amplitude: f64, cutoff_hz: f64, components: usize, seed: u64) -> DisturbanceSpec {
    DisturbanceSpec::BandLimitedNoise {
        amplitude,
        cutoff_hz,
        components,
        seed: Some(seed),
    }
}

#[test]
fn constant_and_sinusoid_are_their_formulas() {
    let c = DisturbanceSpec::Constant { value: -2.5 }
        .for_agent(1)
        .unwrap();
    assert_eq!((c.value(0.0), c.value(123.4)), (-2.5, -2.5));
    let s = DisturbanceSpec::Sinusoid {
        amplitude: 3.0,
        frequency_hz: 0.5,
        phase: 0.25,
    };
    let d = s.for_agent(4).unwrap();
    for t in [0.0, 0.3, 1.7, 10.0] {
        let exact = 3.0 * (std::f64::consts::PI * t + 0.25).sin();
        assert!((d.value(t) - exact).abs() < 1e-14, "t = {t}");
    }
    assert!(DisturbanceSpec::Zero.for_agent(2).unwrap().is_zero());
}

#[test]
fn band_limited_noise_never_exceeds_its_amplitude() {
    let d = noise(5.0, 20.0, 64, 3).for_agent(1).unwrap();
    assert!(d.bound() <= 5.0 * (1.0 + 1e-15));
    // Every t, including RK4 stage times (half-steps of a 1 ms period), over 100 s.
    let mut peak = 0.0f64;
    for k in 0..200_000 {
        let v = d.value(k as f64 * 5e-4);
        assert!(
            v.abs() <= 5.0,
            "|d| = {} at t = {}",
            v.abs(),
            k as f64 * 5e-4
        );
        peak = peak.max(v.abs());
    }
    // Not degenerate: with 64 random-phase components the peak is several RMS values
    // (RMS = A / sqrt(2 M) = 0.44).
    assert!(peak > 1.0, "peak {peak}");
}

#[test]
fn band_limited_noise_has_the_rms_of_its_construction() {
    // Mean square of a sum of sinusoids with distinct frequencies: Σ A_k^2 / 2 = A^2 / (2 M).
    let (a, m) = (2.0, 32usize);
    let d = noise(a, 5.0, m, 17).for_agent(3).unwrap();
    let n = 400_000;
    let ms: f64 = (0..n)
        .map(|k| d.value(k as f64 * 2.5e-3).powi(2))
        .sum::<f64>()
        / n as f64;
    let expected = a * a / (2.0 * m as f64);
    assert!(
        (ms / expected - 1.0).abs() < 0.1,
        "mean square {ms} vs {expected}"
    );
}

/// Bernstein's inequality: a signal band-limited to f_c with sup |d| <= A has
/// sup |d'| <= 2π f_c A. Checked by central differences.
#[test]
fn band_limited_noise_obeys_bernsteins_derivative_bound() {
    let (a, fc) = (1.0, 3.0);
    let d = noise(a, fc, 48, 5).for_agent(2).unwrap();
    assert!(d.max_angular_frequency() <= std::f64::consts::TAU * fc);
    let h = 1e-6;
    let bound = std::f64::consts::TAU * fc * a;
    let mut peak = 0.0f64;
    for k in 0..50_000 {
        let t = k as f64 * 2e-3;
        let slope = (d.value(t + h) - d.value(t - h)) / (2.0 * h);
        assert!(
            slope.abs() <= bound,
            "|d'| = {} > {bound} at t = {t}",
            slope.abs()
        );
        peak = peak.max(slope.abs());
    }
    assert!(peak > 0.1 * bound, "peak slope {peak}");
}

#[test]
fn noise_is_deterministic_by_seed_and_differs_between_agents_and_seeds() {
    let spec = noise(1.0, 10.0, 16, 99);
    let (a1, a1_again, a2) = (
        spec.for_agent(1).unwrap(),
        spec.for_agent(1).unwrap(),
        spec.for_agent(2).unwrap(),
    );
    let other_seed = noise(1.0, 10.0, 16, 100).for_agent(1).unwrap();
    let ts: Vec<f64> = (0..100).map(|k| 0.37 * k as f64).collect();
    assert!(ts.iter().all(|&t| a1.value(t) == a1_again.value(t)));
    let differs = |x: &synctrack_plant::Disturbance| {
        ts.iter().any(|&t| (a1.value(t) - x.value(t)).abs() > 1e-3)
    };
    assert!(differs(&a2), "agents 1 and 2 have the same noise");
    assert!(differs(&other_seed), "seeds 99 and 100 give the same noise");
}

#[test]
fn an_absent_noise_seed_takes_the_default_and_an_own_seed_is_kept() {
    let absent: DisturbanceSpec =
        serde_json::from_str(r#"{"kind": "band_limited_noise", "amplitude": 2, "cutoff_hz": 4}"#)
            .unwrap();
    assert_eq!(absent.with_default_seed(5), noise(2.0, 4.0, 32, 5));
    let own = noise(2.0, 4.0, 32, 3);
    assert_eq!(own.with_default_seed(5), own);
    let ts: Vec<f64> = (0..100).map(|k| 0.37 * k as f64).collect();
    let values = |spec: &DisturbanceSpec| -> Vec<f64> {
        let d = spec.for_agent(1).unwrap();
        ts.iter().map(|&t| d.value(t)).collect()
    };
    assert_ne!(
        values(&absent.with_default_seed(5)),
        values(&absent.with_default_seed(6)),
        "the default seed reaches the draws"
    );
    // Unresolved, the draws use seed 0.
    assert_eq!(values(&absent), values(&noise(2.0, 4.0, 32, 0)));
    // The other kinds have no seed and are unchanged.
    let sine = DisturbanceSpec::Sinusoid {
        amplitude: 1.0,
        frequency_hz: 2.0,
        phase: 0.0,
    };
    assert_eq!(sine.with_default_seed(5), sine);
}

#[test]
fn serde_uses_a_kind_tag_and_rejects_unknown_fields() {
    let spec: DisturbanceSpec =
        serde_json::from_str(r#"{"kind": "band_limited_noise", "amplitude": 2, "cutoff_hz": 4}"#)
            .unwrap();
    // No seed written: none stored (a scenario fills in its own `seed`).
    assert_eq!(
        spec,
        DisturbanceSpec::BandLimitedNoise {
            amplitude: 2.0,
            cutoff_hz: 4.0,
            components: 32,
            seed: None,
        }
    );
    let spec: DisturbanceSpec = serde_json::from_str(r#"{"kind": "zero"}"#).unwrap();
    assert_eq!(spec, DisturbanceSpec::Zero);
    let err = serde_json::from_str::<DisturbanceSpec>(
        r#"{"kind": "sinusoid", "amplitude": 1, "frequency_hz": 1, "freq": 2}"#,
    )
    .unwrap_err();
    assert!(err.to_string().contains("unknown field `freq`"), "{err}");
    assert!(serde_json::from_str::<DisturbanceSpec>(r#"{"kind": "gust"}"#).is_err());
    // The JSON Schema lists every kind for editors.
    let schema = serde_json::to_string(&schemars::schema_for!(DisturbanceSpec)).unwrap();
    for kind in ["zero", "constant", "sinusoid", "band_limited_noise"] {
        assert!(
            schema.contains(&format!("\"{kind}\"")),
            "{kind} missing from {schema}"
        );
    }
}

#[test]
fn validation_names_the_bad_field() {
    let field = |s: DisturbanceSpec| match s.validate() {
        Err(PlantError::InvalidParam { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(noise(-1.0, 1.0, 8, 0)), "amplitude");
    assert_eq!(field(noise(1.0, 0.0, 8, 0)), "cutoff_hz");
    assert_eq!(field(noise(1.0, 1.0, 0, 0)), "components");
    assert_eq!(
        field(DisturbanceSpec::Constant {
            value: f64::INFINITY
        }),
        "value"
    );
    let bad = DisturbanceSpec::Sinusoid {
        amplitude: 1.0,
        frequency_hz: -1.0,
        phase: 0.0,
    };
    assert_eq!(field(bad), "frequency_hz");
}
