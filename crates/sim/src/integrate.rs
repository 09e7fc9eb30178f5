//! Integration of a plant (or the leader's filter) over one sample period with the input held.
//!
//! Two methods:
//! - [`Integrator::Rk4`]: classical fourth-order Runge–Kutta with a fixed number of equal
//!   substeps per period. Hand-written (it is eight lines and it is the hot path: the runner
//!   calls it once per agent per sample, so it must be monomorphised over the plant and
//!   allocation-free, which a general solver's builder API is not).
//! - [`Integrator::DormandPrince`]: the adaptive, error-controlled Dormand–Prince 5(4) pair of
//!   the `differential-equations` crate, restarted at every sample (the input is discontinuous
//!   there). It allocates per period; use it to check the fixed-step choice, not for speed.
//!
//! Substep times are computed from their index (`t0 + j·h`), never by accumulation.

use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};

pub use synctrack_plant::rk4::{Rhs, Scratch, rk4_advance, rk4_step};

/// The integration method, validated (substeps ≥ 1, tolerances positive and finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with `substeps` equal steps per sample period.
    Rk4 {
        /// Steps per period, at least 1.
        substeps: u32,
    },
    /// Adaptive Dormand–Prince 5(4) with the given tolerances, restarted at each sample.
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

impl Integrator {
    /// Check the settings: RK4 substeps in 1..=100000, Dormand–Prince tolerances positive
    /// and finite. The error names the setting.
    pub fn check(&self) -> Result<(), String> {
        match *self {
            Integrator::Rk4 { substeps } if !(1..=100_000).contains(&substeps) => {
                Err(format!("substeps must be in 1..=100000 (got {substeps})"))
            }
            Integrator::DormandPrince { rtol, atol } => {
                for (name, v) in [("rtol", rtol), ("atol", atol)] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(format!("{name} must be positive and finite (got {v})"));
                    }
                }
                Ok(())
            }
            Integrator::Rk4 { .. } => Ok(()),
        }
    }
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Rk4 { substeps: 1 }
    }
}

/// Adapter that lets `differential-equations` drive any [`Rhs`].
struct DeSystem<'a, S: ?Sized>(&'a S);

impl<S: Rhs + ?Sized> ODE<f64, Vec<f64>> for DeSystem<'_, S> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        self.0.eval(t, y, dydt);
    }
}

/// Dormand–Prince 5(4) over `[t0, t0 + dt]`, in place. Allocates.
pub fn dopri5_advance<S: Rhs + ?Sized>(
    sys: &S,
    t0: f64,
    dt: f64,
    rtol: f64,
    atol: f64,
    x: &mut [f64],
) -> Result<(), String> {
    let ode = DeSystem(sys);
    let method = ExplicitRungeKutta::dopri5().rtol(rtol).atol(atol).h_max(dt);
    let solution = IVP::ode(&ode, t0, t0 + dt, x.to_vec())
        .method(method)
        .solve()
        .map_err(|e| format!("{e:?}"))?;
    let (_, y) = solution.last().map_err(|e| e.to_string())?;
    x.copy_from_slice(y);
    Ok(())
}

impl Integrator {
    /// Advance `x` over `[t0, t0 + dt]` with this method.
    #[inline(always)]
    pub fn advance<S: Rhs + ?Sized>(
        &self,
        sys: &S,
        t0: f64,
        dt: f64,
        x: &mut [f64],
        w: &mut Scratch,
    ) -> Result<(), String> {
        match *self {
            Integrator::Rk4 { substeps } => {
                rk4_advance(sys, t0, dt, substeps, x, w);
                Ok(())
            }
            Integrator::DormandPrince { rtol, atol } => dopri5_advance(sys, t0, dt, rtol, atol, x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Damped oscillator x'' + 2ζω x' + ω² x = ω² F (constant force F), written first order.
    struct Oscillator {
        omega: f64,
        zeta: f64,
        force: f64,
    }

    impl Rhs for Oscillator {
        fn eval(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
            let w2 = self.omega * self.omega;
            dx[0] = x[1];
            dx[1] = w2 * (self.force - x[0]) - 2.0 * self.zeta * self.omega * x[1];
        }
    }

    impl Oscillator {
        /// Closed form for x(0) = 0, x'(0) = 0 (underdamped step response).
        fn exact(&self, t: f64) -> f64 {
            let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
            let a = self.zeta * self.omega;
            self.force * (1.0 - (-a * t).exp() * ((wd * t).cos() + a / wd * (wd * t).sin()))
        }
    }

    fn error_with(substeps: u32) -> f64 {
        let sys = Oscillator {
            omega: 3.0,
            zeta: 0.2,
            force: 1.5,
        };
        let mut x = [0.0, 0.0];
        let mut w = Scratch::new(2);
        let dt = 0.1;
        // The largest error over the sample grid (a single point can sit near a sign change
        // of the error and hide the order).
        let mut worst: f64 = 0.0;
        for k in 0..20 {
            rk4_advance(&sys, k as f64 * dt, dt, substeps, &mut x, &mut w);
            worst = worst.max((x[0] - sys.exact((k + 1) as f64 * dt)).abs());
        }
        worst
    }

    #[test]
    fn rk4_error_falls_sixteenfold_when_the_step_halves() {
        // Order 4: halving h divides the global error by 2^4 = 16 (asymptotically).
        let e1 = error_with(1);
        let e2 = error_with(2);
        let e4 = error_with(4);
        assert!(e1 > 1e-7, "step too fine to see the order: {e1}");
        let r1 = e1 / e2;
        let r2 = e2 / e4;
        assert!((13.0..19.0).contains(&r1), "ratio {r1}");
        assert!((14.0..18.0).contains(&r2), "ratio {r2}");
    }

    #[test]
    fn rk4_is_exact_for_a_cubic_in_time() {
        // x' = 3t² + 2t: the quadrature is Simpson's rule, exact for cubics.
        struct Poly;
        impl Rhs for Poly {
            fn eval(&self, t: f64, _x: &[f64], dx: &mut [f64]) {
                dx[0] = 3.0 * t * t + 2.0 * t;
            }
        }
        let mut x = [1.0];
        rk4_advance(&Poly, 0.5, 1.5, 1, &mut x, &mut Scratch::new(1));
        let exact = 1.0 + (8.0 + 4.0) - (0.125 + 0.25);
        assert!((x[0] - exact).abs() < 1e-13);
    }

    #[test]
    fn dormand_prince_meets_its_tolerance_on_the_oscillator() {
        let sys = Oscillator {
            omega: 3.0,
            zeta: 0.2,
            force: 1.5,
        };
        let mut x = [0.0, 0.0];
        let integ = Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        };
        let mut w = Scratch::new(2);
        for k in 0..20 {
            integ
                .advance(&sys, k as f64 * 0.1, 0.1, &mut x, &mut w)
                .unwrap();
        }
        assert!((x[0] - sys.exact(2.0)).abs() < 1e-8);
    }
}
