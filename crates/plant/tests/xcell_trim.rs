//! The hover trim derived at start-up: an equilibrium, stable in open loop, with the
//! eigenvalues and the values (g, b, u, pitch, a_th) stated in model.md.

use nalgebra::SMatrix;
use synctrack_plant::rk4::{Held, Scratch, rk4_advance};
use synctrack_plant::{Plant, XCell50};

/// One classical RK4 step of the plant with constant input (the workspace's one RK4).
fn rk4_step(p: &XCell50, x: &mut [f64; 5], u: f64, dt: f64) {
    rk4_advance(&Held::new(p, u), 0.0, dt, 1, x, &mut Scratch::new(5));
}

#[test]
fn trim_is_an_equilibrium_to_1e_9() {
    let heli = XCell50::nominal().unwrap();
    let trim = heli.trim();
    let dx = heli.rhs_vec(&trim.state, trim.u);
    for (i, d) in dx.iter().enumerate() {
        assert!(
            d.abs() <= 1e-9,
            "residual of {} is {d}",
            heli.state_label(i)
        );
    }
    // Also y'''' = b + g u = 0 there, the normal-form statement of the same fact.
    assert!((trim.b + trim.g * trim.u).abs() <= 1e-9 * trim.b.abs());
}

#[test]
fn trim_stays_put_in_a_20_second_open_loop_run() {
    let heli = XCell50::nominal().unwrap();
    let trim = heli.trim();
    let mut x = trim.state;
    for _ in 0..20_000 {
        rk4_step(&heli, &mut x, trim.u, 1e-3);
    }
    for i in 0..5 {
        assert!(
            (x[i] - trim.state[i]).abs() <= 1e-9,
            "{}: {} vs {}",
            i,
            x[i],
            trim.state[i]
        );
    }
}

/// A small step off the trim decays in every coordinate but altitude (the zero eigenvalue
/// of the altitude integrator), so "stays put" is not vacuous.
#[test]
fn pitch_step_off_trim_decays_in_open_loop() {
    let heli = XCell50::nominal().unwrap();
    let trim = heli.trim();
    let mut x = trim.state;
    x[3] += 1e-3;
    let dist = |x: &[f64; 5]| {
        (1..5)
            .map(|i| (x[i] - trim.state[i]).abs())
            .fold(0.0, f64::max)
    };
    let mut peak = 0.0f64;
    for _ in 0..20_000 {
        rk4_step(&heli, &mut x, trim.u, 1e-3);
        peak = peak.max(dist(&x));
    }
    // The slowest non-zero mode is -0.1 1/s: after 20 s at most about e^{-2} = 0.135 of
    // the peak excursion remains (allow 0.2 for the mode mixture).
    eprintln!(
        "peak {peak:e}, final {:e}, altitude {:e}",
        dist(&x),
        x[0] - trim.state[0]
    );
    assert!(dist(&x) < 0.2 * peak, "final {} vs peak {peak}", dist(&x));
    assert!(
        (x[0] - trim.state[0]).abs() > 1e-3,
        "altitude should drift after the kick"
    );
}

#[test]
fn trim_values_match_model_md() {
    let heli = XCell50::nominal().unwrap();
    let t = heli.trim();
    // model.md: "At trim: g = -81.6 per mrad, b = 6165, trim input u = -b/g = 75.56 mrad."
    assert!((t.g + 81.6).abs() < 0.05, "g = {}", t.g);
    assert!((t.b - 6165.0).abs() < 0.5, "b = {}", t.b);
    // model.md rounds u at pitch 0.22 exactly (75.5575); the exact hover pitch is
    // 0.2200032 rad, where u = 75.5507. Both are within 0.01 of the stated value.
    assert!((t.u - 75.56).abs() < 0.01, "u = {}", t.u);
    assert!((t.u + t.b / t.g).abs() < 1e-9 * t.u);
    // model.md: a0 = -17.67 "makes z4 = 0.22 rad the hover trim at z3 = 95.3567".
    assert!((t.pitch - 0.22).abs() < 1e-5, "pitch = {}", t.pitch);
    assert_eq!(t.rotor_speed, 95.3567);
    // model.md: a_th = 111.68596... at (95.3567, 0.22); the exact hover pitch moves it by
    // d(a_th)/dz4 * 3.2e-6 rad ≈ 8e-5.
    assert!((t.a_th - 111.68596).abs() < 2e-4, "a_th = {}", t.a_th);
    assert_eq!(t.a_th, heli.a_th());
}

#[test]
fn open_loop_eigenvalues_at_trim_match_model_md() {
    let heli = XCell50::nominal().unwrap();
    let t = heli.trim();
    let mut jac = SMatrix::<f64, 5, 5>::zeros();
    for j in 0..5 {
        let h = 1e-6 * t.state[j].abs().max(1.0);
        let (mut xp, mut xm) = (t.state, t.state);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (heli.rhs_vec(&xp, t.u), heli.rhs_vec(&xm, t.u));
        for i in 0..5 {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut eig: Vec<(f64, f64)> = jac
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    eig.sort_by(|a, b| {
        b.0.partial_cmp(&a.0)
            .unwrap()
            .then(a.1.partial_cmp(&b.1).unwrap())
    });
    // model.md: 0, -0.1, -1.29, -32.5 ± 25.2j (rounded as printed there).
    let expected = [
        (0.0, 0.0),
        (-0.1, 0.0),
        (-1.29, 0.0),
        (-32.5, -25.2),
        (-32.5, 25.2),
    ];
    let tol = [1e-6, 5e-4, 5e-3, 0.05, 0.05];
    for ((got, want), tol) in eig.iter().zip(expected).zip(tol) {
        assert!(
            (got.0 - want.0).abs() <= tol && (got.1 - want.1).abs() <= tol,
            "eigenvalues {eig:?}, expected {expected:?}"
        );
    }
}

/// model.md defines the paper's throttle term at (z3, z4) = (95.3567, 0.22) exactly, which
/// `scenarios/paper.json` selects with `throttle_pitch = 0.22`. The trim is then the exact
/// equilibrium of that model, a hair off the target rotor speed.
#[test]
fn throttle_pitch_0_22_gives_model_md_a_th_and_an_exact_equilibrium() {
    let params = synctrack_plant::XCell50Params {
        throttle_pitch: Some(0.22),
        ..Default::default()
    };
    let heli = params.validate().unwrap();
    // Hand value: -(a7 + a8 z3 + (a9 sin 0.22 + a10) z3^2) with the table of model.md.
    let z3: f64 = 95.3567;
    let hand = -(-13.92 - 0.7 * z3 + (-0.0028 * 0.22_f64.sin() - 0.0028) * z3 * z3);
    assert!(
        (heli.a_th() - hand).abs() <= 1e-12 * hand,
        "a_th = {} vs {hand}",
        heli.a_th()
    );
    assert!((hand - 111.68596).abs() < 1e-5);
    let t = heli.trim();
    let dx = heli.rhs_vec(&t.state, t.u);
    for (i, d) in dx.iter().enumerate() {
        assert!(
            d.abs() <= 1e-9,
            "residual of {} is {d}",
            heli.state_label(i)
        );
    }
    // The equilibrium moves by O(1e-4) rad/s and O(1e-5) rad from (95.3567, 0.22).
    assert!(
        (t.rotor_speed - z3).abs() < 1e-3,
        "rotor speed {}",
        t.rotor_speed
    );
    assert!((t.pitch - 0.22).abs() < 1e-4, "pitch {}", t.pitch);
    // An out-of-envelope throttle pitch is rejected, naming the field.
    let bad = synctrack_plant::XCell50Params {
        throttle_pitch: Some(2.0),
        ..Default::default()
    };
    let err = bad.validate().unwrap_err().to_string();
    assert!(err.contains("throttle_pitch"), "{err}");
}
