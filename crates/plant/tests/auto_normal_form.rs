//! The automatic normal form: it reproduces the hand-written X-Cell 50 formulas, finds the
//! relative degree of known systems, refuses ill-defined ones, and the flexible-arm example
//! agrees with its hand derivation.

mod common;

#[allow(dead_code)]
#[path = "../examples/auto_normal_form.rs"]
mod example;

use common::envelope_samples;
use synctrack_plant::num_dual::DualNum;
use synctrack_plant::{
    AutoNormalForm, ChainOfIntegrators, ControlAffineSystem, Plant, PlantError, XCell50,
    XCell50Equations,
};

fn rel(a: f64, e: f64) -> f64 {
    (a - e).abs() / e.abs().max(1e-300)
}

#[test]
fn auto_normal_form_reproduces_the_xcell_formulas_to_1e_9_relative() {
    let heli = XCell50::nominal().unwrap();
    let trim = heli.trim().state;
    let auto: AutoNormalForm<_> = AutoNormalForm::new(XCell50Equations(heli.clone()), &trim)
        .unwrap()
        .verified_over(envelope_samples(50, 9).iter().map(|(x, _)| *x))
        .unwrap();
    assert_eq!(
        (auto.relative_degree(), auto.control_direction()),
        (4, -1.0)
    );
    assert_eq!(auto.internal_dim(), 1);
    let mut worst = 0.0f64;
    for (x, _) in envelope_samples(500, 77) {
        let (hand, ad) = (
            heli.output_derivatives_vec(&x),
            auto.output_derivatives_vec(&x),
        );
        let ((hb, hg), (ab, ag)) = (heli.normal_form(&x), auto.normal_form(&x));
        // y and y' are copies of state entries: identical. y'', y''', b, g: to rounding.
        assert_eq!((hand[0], hand[1]), (ad[0], ad[1]));
        for (a, e) in [(ad[2], hand[2]), (ad[3], hand[3]), (ab, hb), (ag, hg)] {
            let r = rel(a, e);
            worst = worst.max(r);
            assert!(r <= 1e-9, "at {x:?}: auto {a} vs analytic {e} (rel {r:e})");
        }
        let mut all = [0.0; 5];
        auto.lie_derivatives(&x, &mut all);
        assert_eq!(all[4], ab);
    }
    eprintln!("worst relative difference auto vs analytic: {worst:e}");
}

#[test]
fn flexible_joint_arm_example_agrees_with_its_hand_derivation() {
    let worst = example::check().unwrap();
    assert!(worst <= 1e-12, "{worst:e}");
}

#[test]
fn eight_integrators_have_relative_degree_eight_and_the_affine_law() {
    let coeffs = vec![0.5, -1.0, 2.0, 0.25, -0.75, 1.5, -2.5, 3.0];
    let chain = ChainOfIntegrators::affine(0.3, coeffs.clone(), -1.7).unwrap();
    /// The same chain written as f, g, h for the automatic path.
    struct Chain(Vec<f64>, f64, f64);
    impl ControlAffineSystem for Chain {
        fn state_dim(&self) -> usize {
            self.0.len()
        }
        fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
            let n = x.len();
            f[..n - 1].copy_from_slice(&x[1..]);
            f[n - 1] = x
                .iter()
                .zip(&self.0)
                .fold(D::from(self.1), |acc, (xi, c)| acc + *xi * *c);
        }
        fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], g: &mut [D]) {
            g.fill(D::from(0.0));
            g[x.len() - 1] = D::from(self.2);
        }
        fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D {
            x[0]
        }
    }
    let x = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25, 2.0, -0.5];
    let auto: AutoNormalForm<_> = AutoNormalForm::new(Chain(coeffs, 0.3, -1.7), &x).unwrap();
    assert_eq!(
        (auto.relative_degree(), auto.control_direction()),
        (8, -1.0)
    );
    assert_eq!(auto.output_derivatives_vec(&x), x.to_vec());
    let ((ab, ag), (cb, cg)) = (auto.normal_form(&x), chain.normal_form(&x));
    assert!((ab - cb).abs() <= 1e-14 * cb.abs().max(1.0), "{ab} vs {cb}");
    assert_eq!(ag, cg);
}

/// Double integrators whose input field depends on x1, so the relative degree or the gain
/// sign depends on the state.
#[derive(Debug)]
struct StateDependent {
    /// g = (g1_scale * x1, g2_scale * x1 + g2_offset).
    g1_scale: f64,
    g2_scale: f64,
    g2_offset: f64,
}

impl ControlAffineSystem for StateDependent {
    fn state_dim(&self) -> usize {
        2
    }
    fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
        f[0] = x[1];
        f[1] = D::from(0.0);
    }
    fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], g: &mut [D]) {
        g[0] = x[0] * self.g1_scale;
        g[1] = x[0] * self.g2_scale + self.g2_offset;
    }
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D {
        x[0]
    }
}

#[test]
fn relative_degree_that_changes_over_the_samples_is_an_error() {
    // L_g h = x1: relative degree 1 where x1 != 0, 2 where x1 = 0 (L_g L_f h = 1).
    let sys = StateDependent {
        g1_scale: 1.0,
        g2_scale: 0.0,
        g2_offset: 1.0,
    };
    let auto = AutoNormalForm::<_>::new(sys, &[1.0, 0.0]).unwrap();
    assert_eq!(auto.relative_degree(), 1);
    let err = auto.verified_over([[2.0, 1.0], [0.0, 1.0]]).unwrap_err();
    assert!(
        matches!(
            err,
            PlantError::RelativeDegreeMismatch {
                expected: 1,
                found: 2,
                sample: 1,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn gain_that_changes_sign_over_the_samples_is_an_error() {
    // ρ = 2 with g(x) = L_g L_f h = x1.
    let sys = StateDependent {
        g1_scale: 0.0,
        g2_scale: 1.0,
        g2_offset: 0.0,
    };
    let auto = AutoNormalForm::<_>::new(sys, &[1.0, 0.0]).unwrap();
    assert_eq!(
        (auto.relative_degree(), auto.normal_form(&[3.0, 0.0]).1),
        (2, 3.0)
    );
    let err = auto.verified_over([[-1.0, 0.0]]).unwrap_err();
    assert!(
        matches!(err, PlantError::ControlDirectionChanges { sample: 0, .. }),
        "{err}"
    );
}

#[test]
fn system_without_input_path_to_the_output_has_no_relative_degree() {
    let sys = StateDependent {
        g1_scale: 0.0,
        g2_scale: 0.0,
        g2_offset: 0.0,
    };
    let err = AutoNormalForm::<_>::new(sys, &[1.0, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            PlantError::RelativeDegreeNotFound { max_checked: 2, .. }
        ),
        "{err}"
    );
}
