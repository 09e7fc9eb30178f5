//! With g > 0 and with g < 0, one sampled step of the plant moves s toward zero when
//! `control_direction = sign(g)`, and away from zero when the direction is wrong.
//!
//! Plant ρ = 1: `ṡ = ẋ = f + g u` (reference 0, so s = x), integrated exactly over one period
//! with u held: `s(T) = s0 + T (f + g u)`. With θ̂ = 0, φ̂ = 0 the law gives
//! `u = −sign(g) k s0`, so `s(T) = s0 + T f − T |g| k s0`: for `T |g| k < 2` and
//! `|f| < |g| k |s0|` this is strictly smaller in magnitude than s0.
//!
//! Plant ρ = 2 (Λ = (λ)): `s = λ x1 + x2`, from x = (1, 0) (s0 = λ) with u held the exact
//! solution is `x1(T) = 1 + (f + g u) T²/2`, `x2(T) = (f + g u) T`.

mod common;

use std::sync::Arc;

use common::{Identity, params};
use synctrack_control::{ControlLaw, Observation, SyncLaw};

const F: f64 = 0.3;
const T: f64 = 0.01;
const K: f64 = 5.0;

fn one_step_rho1(g: f64, s0: f64, direction: f64) -> f64 {
    let p = params(vec![], K, 1.0, 0.1, 1.0, 0.1, 1e6, direction)
        .validate()
        .unwrap();
    // ρ = 1, no η: Z = (x, z̄, y_r') has 3 inputs.
    let mut law = SyncLaw::new(&p, Arc::new(Identity(3)), 0).unwrap();
    let out = law.control(&Observation {
        t: 0.0,
        x: &[s0],
        eta: &[],
        reference: &[0.0, 0.0],
    });
    assert_eq!(out.s, s0);
    s0 + T * (F + g * out.u)
}

fn one_step_rho2(g: f64, lambda: f64, direction: f64) -> (f64, f64) {
    let p = params(vec![lambda], K, 1.0, 0.1, 1.0, 0.1, 1e6, direction)
        .validate()
        .unwrap();
    let mut law = SyncLaw::new(&p, Arc::new(Identity(5)), 0).unwrap();
    let out = law.control(&Observation {
        t: 0.0,
        x: &[1.0, 0.0],
        eta: &[],
        reference: &[0.0; 3],
    });
    let acc = F + g * out.u;
    let (x1, x2) = (1.0 + acc * T * T / 2.0, acc * T);
    (out.s, lambda * x1 + x2)
}

#[test]
fn correct_direction_shrinks_s_for_both_signs_of_g() {
    for g in [2.0, -2.0] {
        for s0 in [1.0, -1.0] {
            let s1 = one_step_rho1(g, s0, g.signum());
            assert!(s1.abs() < s0.abs(), "g = {g}, s0 = {s0}: s1 = {s1}");
            // By hand: s1 = s0 + T f − T|g|k s0 = s0 (1 − 0.1) + 0.003.
            assert!((s1 - (0.9 * s0 + 0.003)).abs() < 1e-15);
        }
        let (s0, s1) = one_step_rho2(g, 3.0, g.signum());
        assert!(s1.abs() < s0.abs(), "ρ = 2, g = {g}: {s0} → {s1}");
    }
}

#[test]
fn wrong_direction_grows_s() {
    for g in [2.0, -2.0] {
        for s0 in [1.0, -1.0] {
            let s1 = one_step_rho1(g, s0, -g.signum());
            assert!(s1.abs() > s0.abs(), "g = {g}, s0 = {s0}: s1 = {s1}");
        }
        let (s0, s1) = one_step_rho2(g, 3.0, -g.signum());
        assert!(s1.abs() > s0.abs());
    }
}
