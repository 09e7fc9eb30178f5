//! Every bad parameter is rejected, with the field named, and nothing panics.

mod common;

use common::params;
use proptest::prelude::*;
use synctrack_control::{ControlError, Discretisation, LawVariant, SyncLawParams};

fn paper() -> SyncLawParams {
    params(
        vec![64.0, 48.0, 12.0],
        3.0,
        1.0,
        0.05,
        100.0,
        0.01,
        400.0,
        -1.0,
    )
}

fn field(p: &SyncLawParams) -> &'static str {
    match p.validate() {
        Err(ControlError::InvalidParam { field, .. }) => field,
        other => panic!("expected InvalidParam, got {other:?}"),
    }
}

#[test]
fn paper_parameters_are_valid() {
    let v = paper().validate().unwrap();
    assert_eq!(v.relative_degree(), 4);
    // 1 / max(γ1σ1, γ2σ2) = 1 / max(0.05, 1) = 1 s: the 1 ms period is far inside.
    assert_eq!(v.euler_period_limit(), 1.0);
}

#[test]
fn each_bad_value_names_its_field() {
    let p = paper();
    let cases: Vec<(SyncLawParams, &str)> = vec![
        (
            SyncLawParams {
                lambda: vec![10.0, 1.0, 1.0],
                ..p.clone()
            },
            "lambda",
        ),
        (
            SyncLawParams {
                lambda: vec![64.0, f64::NAN, 12.0],
                ..p.clone()
            },
            "lambda",
        ),
        (
            SyncLawParams {
                lambda: vec![-1.0],
                ..p.clone()
            },
            "lambda",
        ),
        (
            SyncLawParams {
                k: 0.0,
                ..p.clone()
            },
            "k",
        ),
        (
            SyncLawParams {
                k: f64::INFINITY,
                ..p.clone()
            },
            "k",
        ),
        (
            SyncLawParams {
                gamma1: -1.0,
                ..p.clone()
            },
            "gamma1",
        ),
        (
            SyncLawParams {
                sigma1: f64::NAN,
                ..p.clone()
            },
            "sigma1",
        ),
        (
            SyncLawParams {
                gamma2: 0.0,
                ..p.clone()
            },
            "gamma2",
        ),
        (
            SyncLawParams {
                sigma2: -0.01,
                ..p.clone()
            },
            "sigma2",
        ),
        (
            SyncLawParams {
                u_max: 0.0,
                ..p.clone()
            },
            "u_max",
        ),
        (
            SyncLawParams {
                u_max: f64::NAN,
                ..p.clone()
            },
            "u_max",
        ),
        (
            SyncLawParams {
                control_direction: 0.0,
                ..p.clone()
            },
            "control_direction",
        ),
        (
            SyncLawParams {
                control_direction: 2.0,
                ..p.clone()
            },
            "control_direction",
        ),
        (
            SyncLawParams {
                control_direction: f64::NAN,
                ..p.clone()
            },
            "control_direction",
        ),
    ];
    for (bad, name) in cases {
        assert_eq!(field(&bad), name, "{bad:?}");
    }
    // Infinite saturation means "no saturation" and is allowed programmatically.
    assert!(
        SyncLawParams {
            u_max: f64::INFINITY,
            ..p
        }
        .validate()
        .is_ok()
    );
}

#[test]
fn non_hurwitz_message_shows_the_polynomial() {
    let msg = SyncLawParams {
        lambda: vec![10.0, 1.0, 1.0],
        ..paper()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("`lambda`") && msg.contains("p^3 + 1 p^2 + 1 p + 10"),
        "{msg}"
    );
}

#[test]
fn json_defaults_aliases_and_unknown_fields() {
    let base = r#""lambda": [64, 48, 12], "k": 3, "gamma1": 1, "sigma1": 0.05,
                  "gamma2": 100, "sigma2": 0.01, "u_max": 400, "control_direction": -1"#;
    let p: SyncLawParams = serde_json::from_str(&format!("{{{base}}}")).unwrap();
    assert_eq!(p, paper());
    assert_eq!(p.discretisation, Discretisation::Euler);
    assert_eq!(p.variant, LawVariant::Synchronised);
    let p: SyncLawParams = serde_json::from_str(&format!(
        r#"{{{base}, "discretisation": "exponential", "variant": "no_nn"}}"#
    ))
    .unwrap();
    assert_eq!(
        (p.discretisation, p.variant),
        (Discretisation::Exponential, LawVariant::NoNn)
    );
    for v in ["\"paper\"", "\"synchronized\"", "\"full_information\""] {
        let s = format!(r#"{{{base}, "variant": {v}}}"#);
        assert!(serde_json::from_str::<SyncLawParams>(&s).is_ok(), "{v}");
    }
    for extra in [
        r#", "gain": 1"#,
        r#", "variant": "pid""#,
        r#", "discretisation": "rk4""#,
    ] {
        let s = format!("{{{base}{extra}}}");
        assert!(
            serde_json::from_str::<SyncLawParams>(&s).is_err(),
            "{extra}"
        );
    }
    let schema = serde_json::to_string(&schemars::schema_for!(SyncLawParams)).unwrap();
    for f in [
        "lambda",
        "control_direction",
        "u_max",
        "exponential",
        "full_information",
    ] {
        assert!(schema.contains(f), "schema lacks {f}");
    }
}

proptest! {
    /// Arbitrary values (including NaN, ±∞, zero, negatives) give Ok or an error, never a
    /// panic; whatever passes satisfies every stated condition.
    #[test]
    fn validation_never_panics(
        lambda in prop::collection::vec(prop::num::f64::ANY, 0..5),
        vals in prop::collection::vec(prop::num::f64::ANY, 7),
    ) {
        let p = params(lambda, vals[0], vals[1], vals[2], vals[3], vals[4], vals[5], vals[6]);
        if p.validate().is_ok() {
            prop_assert!(synctrack_control::is_hurwitz(&p.lambda));
            for v in [p.k, p.gamma1, p.sigma1, p.gamma2, p.sigma2] {
                prop_assert!(v.is_finite() && v > 0.0);
            }
            prop_assert!(p.u_max > 0.0);
            prop_assert!(p.control_direction.abs() == 1.0);
        }
    }
}
