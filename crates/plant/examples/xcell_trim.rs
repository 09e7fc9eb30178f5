//! Print the X-Cell 50 hover trim derived from the default table, the bracket c'(z4) of
//! g(x) at a few pitches, and the open-loop eigenvalues at trim: the numbers quoted in
//! `docs/model.md`.
//!
//! Run with `cargo run -p synctrack-plant --example xcell_trim`.

use nalgebra::SMatrix;
use synctrack_plant::{Plant, XCell50};

fn main() {
    let heli = match XCell50::nominal() {
        Ok(h) => h,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let t = heli.trim();
    println!("rotor speed target z3 = {} rad/s", t.rotor_speed);
    println!("hover pitch z4        = {:.10} rad", t.pitch);
    println!("throttle term a_th    = {:.8} rad/s^2", t.a_th);
    println!("trim input u          = {:.6} mrad", t.u);
    println!("b at trim             = {:.6}", t.b);
    println!("g at trim             = {:.6} per mrad", t.g);
    println!(
        "residual |F(x*, u*)|  = {:e}",
        heli.rhs_vec(&t.state, t.u)
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    );
    println!("zero-gain pitch z4*   = {:.6e} rad", heli.zero_gain_pitch());
    for z4 in [0.0, 1e-5, 0.02, t.pitch, 0.44] {
        println!("c'({z4:.6}) = {:+.6e}", heli.c_prime(z4));
    }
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
    let mut eig: Vec<_> = jac
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    eig.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.total_cmp(&b.1)));
    for (re, im) in eig {
        println!("eigenvalue {re:+.4} {im:+.4}j");
    }
}
