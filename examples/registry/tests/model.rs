//! The user's plant and law as types: the plant against the closed-form free response of a
//! damped oscillator, its builder with and without `uncertainty`; the law's formulas, its
//! adaptation step and its checks.

use synctrack_control::{ControlLaw, Observation};
use synctrack_example_registry::{AdaptivePdParams, MassSpringDamper, MassSpringParams};
use synctrack_plant::{Plant, UncertaintySpec};
use synctrack_sim::scenario::{LawContext, PlantContext};

/// `steps` classical RK4 steps of size `h` of the unforced plant, in place.
fn free_rk4(plant: &MassSpringDamper, x: &mut [f64; 2], h: f64, steps: usize) {
    let f = |x: [f64; 2]| {
        let mut dx = [0.0; 2];
        plant.rhs(&x, 0.0, &mut dx);
        dx
    };
    let add = |x: [f64; 2], k: [f64; 2], a: f64| [x[0] + a * k[0], x[1] + a * k[1]];
    for _ in 0..steps {
        let k1 = f(*x);
        let k2 = f(add(*x, k1, h / 2.0));
        let k3 = f(add(*x, k2, h / 2.0));
        let k4 = f(add(*x, k3, h));
        for j in 0..2 {
            x[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        }
    }
}

fn params(mass: f64, damping: f64, stiffness: f64) -> MassSpringParams {
    MassSpringParams {
        mass,
        damping,
        stiffness,
    }
}

fn plant_ctx(uncertainty: Option<&UncertaintySpec>) -> PlantContext<'_> {
    PlantContext {
        followers: 4,
        seed: 0,
        uncertainty,
    }
}

/// Underdamped free response `y = e^{−ζω t} (y0 cos ω_d t + (ζω y0 + v0)/ω_d sin ω_d t)`,
/// `ω = √(k_s/m)`, `ζ = c / (2√(k_s m))`, `ω_d = ω √(1 − ζ²)`: RK4 at 1 ms over 5 s
/// (about 1.6 periods) agrees to 1e-9.
#[test]
fn free_response_matches_the_closed_form() {
    let (m, c, k) = (1.0, 0.5, 2.0);
    let plant = MassSpringDamper::new(m, c, k).unwrap();
    let (w, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let (y0, v0) = (1.0, -0.3);
    let mut x = [y0, v0];
    free_rk4(&plant, &mut x, 1e-3, 5000);
    let t = 5.0_f64;
    let env = (-zeta * w * t).exp();
    let y = env * (y0 * (wd * t).cos() + (zeta * w * y0 + v0) / wd * (wd * t).sin());
    assert!((x[0] - y).abs() < 1e-9, "{} vs {y}", x[0]);
}

/// `y'' = b(x) + g u` is what `rhs` integrates, and `u = k_s y` holds the mass at rest at y.
#[test]
fn normal_form_agrees_with_the_right_hand_side() {
    let plant = MassSpringDamper::new(2.0, 0.7, 3.0).unwrap();
    let mut dx = [0.0; 2];
    for (x, u) in [([0.4, -1.0], 2.0), ([-3.0, 0.5], -7.5), ([1.0, 0.0], 0.0)] {
        plant.rhs(&x, u, &mut dx);
        let (b, g) = plant.normal_form(&x);
        assert_eq!(dx[0], x[1]);
        assert!((dx[1] - (b + g * u)).abs() < 1e-15);
        assert_eq!(plant.output_derivatives_vec(&x), x.to_vec());
    }
    plant.rhs(&[1.5, 0.0], 3.0 * 1.5, &mut dx);
    assert_eq!(dx, [0.0, 0.0]);
    assert_eq!((plant.relative_degree(), plant.internal_dim()), (2, 0));
    assert_eq!(plant.control_direction(), 1.0);
}

#[test]
fn the_plant_builder_checks_and_perturbs() {
    let err = params(0.0, 0.5, 2.0).plants(&plant_ctx(None)).unwrap_err();
    assert_eq!(err.path, "mass");
    let err = params(1.0, -0.5, 2.0).plants(&plant_ctx(None)).unwrap_err();
    assert_eq!(err.path, "damping");

    let nominal = params(1.0, 0.5, 2.0);
    let same = nominal.plants(&plant_ctx(None)).unwrap();
    assert_eq!(same.len(), 4);
    assert!(same.iter().all(|p| p.constants() == (1.0, 0.5, 2.0)));

    let u = UncertaintySpec {
        bound: 0.2,
        seed: Some(3),
    };
    let fleet = nominal.plants(&plant_ctx(Some(&u))).unwrap();
    assert_eq!(
        fleet,
        nominal.plants(&plant_ctx(Some(&u))).unwrap(),
        "seeded"
    );
    for (i, p) in fleet.iter().enumerate() {
        let (m, c, k) = p.constants();
        for (v, nom) in [(m, 1.0), (c, 0.5), (k, 2.0)] {
            assert!(
                (v / nom - 1.0).abs() <= 0.2,
                "follower {}: {v} vs {nom}",
                i + 1
            );
        }
    }
    assert_ne!(fleet[0], fleet[1], "each follower has its own airframe");
    let bad = UncertaintySpec {
        bound: 1.5,
        seed: None,
    };
    let err = nominal.plants(&plant_ctx(Some(&bad))).unwrap_err();
    assert!(err.reason.contains("bound"), "{}", err.reason);
}

fn law_ctx(relative_degree: usize, control_direction: f64) -> LawContext {
    LawContext {
        followers: 1,
        relative_degree,
        internal_dim: 0,
        control_direction,
        seed: 0,
    }
}

fn law_params() -> AdaptivePdParams {
    AdaptivePdParams {
        lambda: 2.0,
        k: 3.0,
        gamma: 10.0,
        sigma: 0.5,
        k_hat0: 0.0,
        u_max: Some(50.0),
    }
}

/// `s = λ e + e'`, `u = −(k + k̂) s`, then `k̂ ← k̂ + T (γ s² − σ k̂)`; the diagnostic is
/// k̂ before the adaptation; saturation and the sign of g.
#[test]
fn the_law_follows_its_formulas() {
    let mut law = law_params().law(&law_ctx(2, 1.0)).unwrap();
    let obs = Observation {
        t: 0.0,
        x: &[1.0, 0.5],
        eta: &[],
        reference: &[0.5, 0.0, 0.0],
    };
    let out = law.control(&obs);
    assert_eq!((out.s, out.u, out.saturated), (1.5, -4.5, false));
    let mut d = [f64::NAN];
    law.diagnostics(&mut d);
    assert_eq!(
        (law.diagnostic_names(), d[0]),
        (vec!["k_hat".to_string()], 0.0)
    );
    law.adapt(0.01);
    assert!((law.k_hat() - 0.01 * 10.0 * 1.5 * 1.5).abs() < 1e-15);
    let out = law.control(&obs);
    assert!((out.u + (3.0 + law.k_hat()) * 1.5).abs() < 1e-12);

    law.set_adaptive_state(&[100.0]).unwrap();
    let out = law.control(&obs);
    assert_eq!((out.u, out.saturated), (-50.0, true));
    assert_eq!(law.adaptive_state(), vec![100.0]);
    assert!(law.set_adaptive_state(&[1.0, 2.0]).is_err());

    let mut flipped = law_params().law(&law_ctx(2, -1.0)).unwrap();
    assert_eq!(flipped.control(&obs).u, 4.5);
}

#[test]
fn the_law_builder_checks_its_fields_and_the_plant() {
    let err = law_params().law(&law_ctx(4, 1.0)).unwrap_err();
    assert_eq!(err.path, "law");
    for (field, p) in [
        (
            "lambda",
            AdaptivePdParams {
                lambda: -1.0,
                ..law_params()
            },
        ),
        (
            "k",
            AdaptivePdParams {
                k: 0.0,
                ..law_params()
            },
        ),
        (
            "gamma",
            AdaptivePdParams {
                gamma: f64::NAN,
                ..law_params()
            },
        ),
        (
            "u_max",
            AdaptivePdParams {
                u_max: Some(0.0),
                ..law_params()
            },
        ),
    ] {
        assert_eq!(p.law(&law_ctx(2, 1.0)).unwrap_err().path, field);
    }
}
