//! Every formula of the law against a hand computation on small numbers.

mod common;

use std::sync::{Arc, Mutex};

use common::params;
use synctrack_control::{
    ControlError, ControlLaw, Discretisation, LawVariant, Observation, ReferenceMode, SyncLaw,
    SyncLawParams,
};
use synctrack_nn::Approximator;

/// Returns ψ = (1, 2) whatever Z is, and records the Z it was given and how often it ran.
struct Fixed {
    n: usize,
    seen: Mutex<(Vec<f64>, usize)>,
}

impl Approximator for Fixed {
    fn input_dim(&self) -> usize {
        self.n
    }
    fn num_basis(&self) -> usize {
        2
    }
    fn basis(&self, z: &[f64], psi: &mut [f64]) {
        let mut seen = self.seen.lock().unwrap();
        seen.0 = z.to_vec();
        seen.1 += 1;
        psi.copy_from_slice(&[1.0, 2.0]);
    }
}

/// ρ = 3, Λ = (2, 3) (p² + 3p + 2 = (p + 1)(p + 2)), dim η = 1, so Z has 2·3 + 1 + 1 = 8 inputs.
/// k = 2, γ2 = 10, σ2 = 0.5, γ1 = 2, σ1 = 0.25.
fn hand_params(u_max: f64, dir: f64) -> SyncLawParams {
    params(vec![2.0, 3.0], 2.0, 2.0, 0.25, 10.0, 0.5, u_max, dir)
}

fn build(p: &SyncLawParams) -> (SyncLaw<Fixed>, Arc<Fixed>) {
    let nn = Arc::new(Fixed {
        n: 8,
        seen: Mutex::new((vec![], 0)),
    });
    let mut law = SyncLaw::new(&p.validate().unwrap(), Arc::clone(&nn), 1).unwrap();
    if !law.theta().is_empty() {
        law.set_weights(&[0.1, -0.2], 0.4).unwrap();
    } else {
        law.set_weights(&[], 0.4).unwrap();
    }
    (law, nn)
}

const X: [f64; 3] = [1.0, 2.0, 3.0];
const ETA: [f64; 1] = [0.5];
const REF: [f64; 4] = [0.5, 1.0, 4.0, 7.0];

fn obs() -> Observation<'static> {
    Observation {
        t: 0.0,
        x: &X,
        eta: &ETA,
        reference: &REF,
    }
}

#[test]
fn errors_nn_input_and_control_match_hand_computation() {
    let (mut law, nn) = build(&hand_params(10.0, 1.0));
    let out = law.control(&obs());
    // z̄ = x − (y_r, y_r', y_r'') = (0.5, 1, −1);  s = 2·0.5 + 3·1 + (−1) = 3.
    assert_eq!(out.s, 3.0);
    // Z = (x, η, z̄, y_r''') = (1, 2, 3, 0.5, 0.5, 1, −1, 7).
    assert_eq!(
        nn.seen.lock().unwrap().0,
        vec![1.0, 2.0, 3.0, 0.5, 0.5, 1.0, -1.0, 7.0]
    );
    assert_eq!(law.nn_input(), &[1.0, 2.0, 3.0, 0.5, 0.5, 1.0, -1.0, 7.0]);
    // θ̂ᵀψ = 0.1·1 − 0.2·2 = −0.3;  u = −(−0.3 + 2·3 + 0.4·3/2) = −6.3.
    assert!((out.u + 6.3).abs() < 1e-14, "{}", out.u);
    assert!(!out.saturated);
    // Reported before adaptation: ‖θ̂‖ = √0.05, φ̂ = 0.4.
    let mut diag = [f64::NAN; 2];
    law.diagnostics(&mut diag);
    assert_eq!(law.diagnostic_names(), ["theta_norm", "phi_hat"]);
    assert!((diag[0] - 0.05f64.sqrt()).abs() < 1e-15);
    assert_eq!(diag[1], 0.4);
    // The flattened adaptive state is θ̂ then φ̂, and setting it round-trips.
    assert_eq!(law.adaptive_state(), vec![0.1, -0.2, 0.4]);
    law.set_adaptive_state(&[0.3, 0.0, 0.1]).unwrap();
    assert_eq!((law.theta(), law.phi_hat()), (&[0.3, 0.0][..], 0.1));
    assert!(law.set_adaptive_state(&[]).is_err());
}

#[test]
fn negative_direction_flips_the_input_and_saturation_clips_it() {
    let (mut law, _) = build(&hand_params(10.0, -1.0));
    assert!((law.control(&obs()).u - 6.3).abs() < 1e-14);
    let (mut law, _) = build(&hand_params(5.0, 1.0));
    let out = law.control(&obs());
    assert_eq!(out.u, -5.0);
    assert!(out.saturated);
    assert_eq!(law.input_limit(), Some(5.0));
}

#[test]
fn euler_adaptation_matches_hand_computation() {
    let (mut law, _) = build(&hand_params(10.0, 1.0));
    law.control(&obs());
    law.adapt(0.01);
    // θ̂_1 = 0.1 + 0.01·10·(1·3 − 0.5·0.1) = 0.395;  θ̂_2 = −0.2 + 0.1·(2·3 + 0.5·0.2) = 0.41.
    assert!((law.theta()[0] - 0.395).abs() < 1e-15);
    assert!((law.theta()[1] - 0.41).abs() < 1e-15);
    // φ̂ = 0.4 + 0.01·2·(9/2 − 0.25·0.4) = 0.488.
    assert!((law.phi_hat() - 0.488).abs() < 1e-15);
}

/// The exact solution of θ̇ = γ2(ψ s − σ2 θ) with ψ s held over T:
/// θ(T) = e^{−γ2σ2T} θ0 + (1 − e^{−γ2σ2T}) ψ s / σ2 (and the same for φ̂).
#[test]
fn exponential_adaptation_is_the_exact_held_input_solution() {
    let p = SyncLawParams {
        discretisation: Discretisation::Exponential,
        ..hand_params(10.0, 1.0)
    };
    let (mut law, _) = build(&p);
    law.control(&obs());
    let t = 0.01;
    law.adapt(t);
    let e2 = (-10.0f64 * 0.5 * t).exp();
    let e1 = (-2.0f64 * 0.25 * t).exp();
    let theta = [
        e2 * 0.1 + (1.0 - e2) * 3.0 / 0.5,
        e2 * -0.2 + (1.0 - e2) * 6.0 / 0.5,
    ];
    let phi = e1 * 0.4 + (1.0 - e1) * 4.5 / 0.25;
    assert!((law.theta()[0] - theta[0]).abs() < 1e-14);
    assert!((law.theta()[1] - theta[1]).abs() < 1e-14);
    assert!((law.phi_hat() - phi).abs() < 1e-14);
    // The two discretisations agree to first order: Euler gives 0.395 vs the exact 0.3877….
    assert!((law.theta()[0] - 0.395).abs() < 0.01);
}

/// Many tiny Euler steps converge to the exponential step (both discretise the same ODE).
#[test]
fn euler_converges_to_exponential_as_the_period_shrinks() {
    let exact = {
        let p = SyncLawParams {
            discretisation: Discretisation::Exponential,
            ..hand_params(10.0, 1.0)
        };
        let (mut law, _) = build(&p);
        law.control(&obs());
        law.adapt(0.1);
        law.theta()[1]
    };
    let mut previous = f64::INFINITY;
    for substeps in [10, 100, 1000] {
        let (mut law, _) = build(&hand_params(10.0, 1.0));
        law.control(&obs()); // ψ and s are held over the substeps
        for _ in 0..substeps {
            law.adapt(0.1 / substeps as f64);
        }
        let err = (law.theta()[1] - exact).abs();
        assert!(err < previous / 5.0, "{substeps} substeps: error {err}");
        previous = err;
    }
}

#[test]
fn no_nn_baseline_drops_the_nn_term_and_never_evaluates_the_basis() {
    let p = SyncLawParams {
        variant: LawVariant::NoNn,
        ..hand_params(10.0, 1.0)
    };
    let (mut law, nn) = build(&p);
    assert!(law.theta().is_empty());
    let out = law.control(&obs());
    // u = −(k s + φ̂ s/2) = −(6 + 0.6) = −6.6.
    assert!((out.u + 6.6).abs() < 1e-14);
    let mut diag = [f64::NAN; 2];
    law.diagnostics(&mut diag);
    assert_eq!(diag[0], 0.0);
    assert_eq!(nn.seen.lock().unwrap().1, 0);
    law.adapt(0.01);
    assert!((law.phi_hat() - 0.488).abs() < 1e-15);
    assert_eq!(law.reference_mode(), ReferenceMode::Neighbours);
}

#[test]
fn full_information_asks_for_the_leader_and_keeps_the_law() {
    let p = SyncLawParams {
        variant: LawVariant::FullInformation,
        ..hand_params(10.0, 1.0)
    };
    let (mut law, _) = build(&p);
    assert_eq!(law.reference_mode(), ReferenceMode::Leader);
    assert!((law.control(&obs()).u + 6.3).abs() < 1e-14);
}

#[test]
fn constructor_checks_the_approximator_size_and_state_setter_checks_lengths() {
    let nn = Arc::new(Fixed {
        n: 7,
        seen: Mutex::new((vec![], 0)),
    });
    let err = SyncLaw::new(&hand_params(10.0, 1.0).validate().unwrap(), nn, 1).unwrap_err();
    assert!(
        matches!(
            err,
            ControlError::DimensionMismatch {
                expected: 8,
                got: 7,
                ..
            }
        ),
        "{err}"
    );
    let (mut law, _) = build(&hand_params(10.0, 1.0));
    assert!(law.set_weights(&[1.0], 0.0).is_err());
    assert!(law.set_weights(&[1.0, f64::NAN], 0.0).is_err());
    assert!(law.set_weights(&[1.0, 2.0], f64::INFINITY).is_err());
    assert_eq!(law.relative_degree(), 3);
    assert_eq!(law.internal_dim(), Some(1));
}

#[test]
fn a_cloned_law_shares_the_basis_and_copies_the_state() {
    let (mut law, nn) = build(&hand_params(10.0, 1.0));
    let mut twin = law.clone();
    assert!(Arc::ptr_eq(law.approximator(), twin.approximator()));
    law.control(&obs());
    law.adapt(0.01);
    assert_eq!(twin.theta(), &[0.1, -0.2]);
    twin.control(&obs());
    twin.adapt(0.01);
    assert_eq!(twin.theta(), law.theta());
    assert_eq!(nn.seen.lock().unwrap().1, 2);
}
