//! Automatic normal form of a one-link flexible-joint robot arm (Spong, 1987).
//!
//! The link (angle q1, inertia I) is driven through a torsional spring (stiffness k) by a
//! motor (angle q2, inertia J) with torque input u; gravity acts on the link:
//!
//! ```text
//! I q1'' + m g l sin q1 + k (q1 - q2) = 0
//! J q2'' - k (q1 - q2)                = u,        y = q1
//! ```
//!
//! Only f, g and h are written below. The program prints the relative degree and the
//! normal form that [`AutoNormalForm`] computes at a state, and checks them against the
//! hand derivation (exit status 1 on a mismatch):
//!
//! ```text
//! y'' = -(mgl/I) sin q1 - (k/I)(q1 - q2)
//! y''' = -(mgl/I) cos q1 q1' - (k/I)(q1' - q2')
//! b = (mgl/I) sin q1 q1'^2 - ((mgl/I) cos q1 + k/I) y'' + k^2/(I J) (q1 - q2)
//! g = k / (I J)
//! ```
//!
//! Run with `cargo run -p synctrack-plant --example auto_normal_form`.

use synctrack_plant::num_dual::DualNum;
use synctrack_plant::{AutoNormalForm, ControlAffineSystem, Plant};

/// The arm's constants (illustrative laboratory values).
pub struct FlexibleJointArm {
    /// Link inertia I (kg m^2).
    pub link_inertia: f64,
    /// Motor inertia J (kg m^2).
    pub motor_inertia: f64,
    /// Joint stiffness k (N m / rad).
    pub stiffness: f64,
    /// Gravity moment m g l (N m).
    pub mgl: f64,
}

impl ControlAffineSystem for FlexibleJointArm {
    fn state_dim(&self) -> usize {
        4
    }
    fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
        let twist = x[0] - x[2];
        f[0] = x[1];
        f[1] = x[0].sin() * (-self.mgl / self.link_inertia)
            - twist * (self.stiffness / self.link_inertia);
        f[2] = x[3];
        f[3] = twist * (self.stiffness / self.motor_inertia);
    }
    fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, _x: &[D], g: &mut [D]) {
        g[..3].fill(D::from(0.0));
        g[3] = D::from(1.0 / self.motor_inertia);
    }
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D {
        x[0]
    }
}

impl FlexibleJointArm {
    /// A lab-scale arm.
    pub fn lab() -> Self {
        Self {
            link_inertia: 0.031,
            motor_inertia: 0.004,
            stiffness: 7.13,
            mgl: 0.8,
        }
    }

    /// The hand-derived `(y, y', y'', y''')` and `(b, g)`.
    pub fn hand_normal_form(&self, x: &[f64]) -> ([f64; 4], (f64, f64)) {
        let (i, j, k, m) = (
            self.link_inertia,
            self.motor_inertia,
            self.stiffness,
            self.mgl,
        );
        let y2 = -(m / i) * x[0].sin() - (k / i) * (x[0] - x[2]);
        let y3 = -(m / i) * x[0].cos() * x[1] - (k / i) * (x[1] - x[3]);
        let b = (m / i) * x[0].sin() * x[1] * x[1] - ((m / i) * x[0].cos() + k / i) * y2
            + k * k / (i * j) * (x[0] - x[2]);
        ([x[0], x[1], y2, y3], (b, k / (i * j)))
    }
}

/// Build the automatic normal form, print it at a state and compare with the hand
/// derivation; returns the largest relative difference.
pub fn check() -> Result<f64, Box<dyn std::error::Error>> {
    let x = [0.7, -0.4, 0.55, 1.3];
    let samples = [
        [0.0, 0.0, 0.0, 0.0],
        [-2.0, 3.0, 1.0, -5.0],
        [3.0, 0.1, -1.0, 2.0],
    ];
    let plant: AutoNormalForm<FlexibleJointArm> =
        AutoNormalForm::new(FlexibleJointArm::lab(), &x)?.verified_over(samples)?;
    let mut derivs = [0.0; 4];
    plant.output_derivatives(&x, &mut derivs);
    let (b, g) = plant.normal_form(&x);
    let (hand, (hb, hg)) = plant.system().hand_normal_form(&x);

    println!("flexible-joint arm at x = {x:?}");
    println!(
        "relative degree {}, control direction {:+}",
        plant.relative_degree(),
        plant.control_direction()
    );
    let rel = |a: f64, e: f64| (a - e).abs() / e.abs().max(1.0);
    let mut worst = 0.0f64;
    for (k, (a, e)) in derivs.iter().zip(hand).enumerate() {
        println!("y^({k}) = {a:+.15e}   hand {e:+.15e}");
        worst = worst.max(rel(*a, e));
    }
    println!("b     = {b:+.15e}   hand {hb:+.15e}");
    println!("g     = {g:+.15e}   hand {hg:+.15e}");
    worst = worst.max(rel(b, hb)).max(rel(g, hg));
    println!("largest relative difference {worst:.2e}");
    if plant.relative_degree() != 4 || plant.control_direction() != 1.0 {
        return Err("expected relative degree 4 and a positive control direction".into());
    }
    Ok(worst)
}

fn main() {
    match check() {
        Ok(worst) if worst <= 1e-12 => {}
        Ok(worst) => {
            eprintln!("mismatch with the hand derivation: {worst:e}");
            std::process::exit(1);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
