//! A chain of integrators `y^(ρ) = b(x) + g0 u` with a known response: the fixture other
//! crates test against.

use nalgebra::{DMatrix, DVector};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{PlantError, invalid};
use crate::plant::{EnvelopeViolation, Limit, Plant, first_non_finite};

/// `x_1' = x_2, …, x_ρ' = b0 + Σ_j c_j x_j + g0 (u + d)`, `y = x_1`, no internal dynamics.
///
/// With all `c_j = 0` (the constant case) a constant input gives a polynomial response;
/// [`ChainOfIntegrators::constant_input_response`] evaluates it in closed form (and uses the
/// matrix exponential in the affine case).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainOfIntegrators {
    b0: f64,
    coeffs: Vec<f64>,
    affine: bool,
    g0: f64,
    /// Envelope: |y| ≤ y_max (infinite by default).
    y_max: f64,
}

/// Parameters of [`ChainOfIntegrators`] as a scenario file gives them (plant `chain`):
/// `y^(ρ) = b0 + Σ_j drift[j] x_{j+1} + g0 (u + d)`, ρ = `drift.len()`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ChainParams {
    /// Relative degree ρ ≥ 1 (the order of the chain); `drift`, when given, has ρ entries.
    pub order: usize,
    /// Constant drift b0 (default 0).
    #[serde(default)]
    pub b0: f64,
    /// Linear drift coefficients `c_1 … c_ρ` on `x_1 … x_ρ` (default all 0: a pure chain).
    #[serde(default)]
    pub drift: Option<Vec<f64>>,
    /// Input gain g0 ≠ 0 (its sign is the control direction).
    pub g0: f64,
    /// Envelope |y| ≤ y_max (default: none); a run that leaves it stops as diverged.
    #[serde(default)]
    pub y_max: Option<f64>,
}

impl ChainParams {
    /// Check the fields (errors name them) and build the plant.
    pub fn validate(&self) -> Result<ChainOfIntegrators, PlantError> {
        if self.order == 0 || self.order > 16 {
            return Err(invalid(
                "order",
                format!("must be in 1..=16 (got {})", self.order),
            ));
        }
        let drift = self.drift.clone().unwrap_or_else(|| vec![0.0; self.order]);
        if drift.len() != self.order {
            return Err(invalid(
                "drift",
                format!(
                    "needs {} entries, one per state (got {})",
                    self.order,
                    drift.len()
                ),
            ));
        }
        let chain = ChainOfIntegrators::affine(self.b0, drift, self.g0).map_err(|e| match e {
            PlantError::InvalidParam {
                field: "coeffs",
                reason,
            } => invalid("drift", reason),
            other => other,
        })?;
        match self.y_max {
            None => Ok(chain),
            Some(m) => chain.with_output_bound(m),
        }
    }
}

impl ChainOfIntegrators {
    /// `y^(ρ) = b0 + g0 u`. Errors: ρ = 0, non-finite values, `g0 = 0`.
    pub fn constant(rho: usize, b0: f64, g0: f64) -> Result<Self, PlantError> {
        Self::affine(b0, vec![0.0; rho], g0)
    }

    /// `y^(ρ) = b0 + Σ_j coeffs[j] x_{j+1} + g0 u` with ρ = `coeffs.len()`.
    pub fn affine(b0: f64, coeffs: Vec<f64>, g0: f64) -> Result<Self, PlantError> {
        if coeffs.is_empty() {
            return Err(invalid("rho", "relative degree must be at least 1"));
        }
        crate::error::finite("b0", b0)?;
        crate::error::finite("g0", g0)?;
        if g0 == 0.0 {
            return Err(invalid("g0", "the input gain must be nonzero"));
        }
        if let Some(c) = coeffs.iter().find(|c| !c.is_finite()) {
            return Err(invalid("coeffs", format!("must be finite (got {c})")));
        }
        let affine = coeffs.iter().any(|&c| c != 0.0);
        Ok(Self {
            b0,
            coeffs,
            affine,
            g0,
            y_max: f64::INFINITY,
        })
    }

    /// The same chain whose envelope is `|y| ≤ y_max` (`y_max > 0`; infinite by default):
    /// beyond it the runner stops the run as diverged.
    pub fn with_output_bound(mut self, y_max: f64) -> Result<Self, PlantError> {
        if y_max.is_nan() || y_max <= 0.0 {
            return Err(invalid("y_max", format!("must be > 0 (got {y_max})")));
        }
        self.y_max = y_max;
        Ok(self)
    }

    /// b(x) at `x`.
    #[inline]
    pub fn b(&self, x: &[f64]) -> f64 {
        if self.affine {
            self.b0 + self.coeffs.iter().zip(x).map(|(c, v)| c * v).sum::<f64>()
        } else {
            self.b0
        }
    }

    /// The state at time `t` from `x0` under the constant total input `u`, into `out`.
    ///
    /// Constant b: `x_i(t) = Σ_{k=0}^{ρ-1-i} x0_{i+k} t^k / k! + w t^(ρ-i) / (ρ-i)!` with
    /// `w = b0 + g0 u` (0-based i). Affine b: `exp(M t) [x0; 1]` with the augmented companion
    /// matrix `M = [[A, w e_ρ], [0, 0]]`, `w = b0 + g0 u` (nalgebra's Padé exponential).
    pub fn constant_input_response(
        &self,
        x0: &[f64],
        u: f64,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), PlantError> {
        let rho = self.coeffs.len();
        for (what, len) in [("x0", x0.len()), ("out", out.len())] {
            if len != rho {
                return Err(PlantError::DimensionMismatch {
                    what,
                    expected: rho,
                    found: len,
                });
            }
        }
        let w = self.b0 + self.g0 * u;
        if !self.affine {
            for i in 0..rho {
                let (mut acc, mut term) = (0.0, 1.0); // term = t^k / k!
                for k in 0..rho - i {
                    acc += x0[i + k] * term;
                    term *= t / (k + 1) as f64;
                }
                out[i] = acc + w * term;
            }
            return Ok(());
        }
        let mut m = DMatrix::<f64>::zeros(rho + 1, rho + 1);
        for i in 0..rho - 1 {
            m[(i, i + 1)] = 1.0;
        }
        for (j, &c) in self.coeffs.iter().enumerate() {
            m[(rho - 1, j)] = c;
        }
        m[(rho - 1, rho)] = w;
        let mut z0 = DVector::<f64>::zeros(rho + 1);
        z0.rows_mut(0, rho).copy_from_slice(x0);
        z0[rho] = 1.0;
        let z = (m * t).exp() * z0;
        out.copy_from_slice(z.rows(0, rho).as_slice());
        Ok(())
    }
}

impl Plant for ChainOfIntegrators {
    fn state_dim(&self) -> usize {
        self.coeffs.len()
    }
    fn relative_degree(&self) -> usize {
        self.coeffs.len()
    }
    fn internal_dim(&self) -> usize {
        0
    }
    #[inline]
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        let rho = self.coeffs.len();
        dx[..rho - 1].copy_from_slice(&x[1..rho]);
        dx[rho - 1] = self.b(x) + self.g0 * v;
    }
    #[inline]
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        let rho = self.coeffs.len();
        out[..rho].copy_from_slice(&x[..rho]);
    }
    #[inline]
    fn normal_form(&self, x: &[f64]) -> (f64, f64) {
        (self.b(x), self.g0)
    }
    fn internal_state(&self, _x: &[f64], _eta: &mut [f64]) {}
    fn control_direction(&self) -> f64 {
        self.g0.signum()
    }
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        first_non_finite(x).or_else(|| {
            (x[0].abs() > self.y_max).then(|| EnvelopeViolation {
                index: 0,
                quantity: "y".into(),
                value: x[0],
                limit: Limit::AbsMax(self.y_max),
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_integrator_response_is_the_kinematics_formula() {
        // y'' = 1 + 2 u with u = 0.5: w = 2; y = y0 + v0 t + w t^2 / 2.
        let p = ChainOfIntegrators::constant(2, 1.0, 2.0).unwrap();
        let mut out = [0.0; 2];
        p.constant_input_response(&[3.0, -1.0], 0.5, 2.0, &mut out)
            .unwrap();
        assert_eq!(out, [3.0 - 2.0 + 4.0, -1.0 + 4.0]);
    }

    #[test]
    fn affine_chain_first_order_is_an_exponential_decay() {
        // y' = 1 - 2 y + u with u = 1: y(t) = 1 + (y0 - 1) e^{-2t}.
        let p = ChainOfIntegrators::affine(1.0, vec![-2.0], 1.0).unwrap();
        let mut out = [0.0];
        p.constant_input_response(&[3.0], 1.0, 0.7, &mut out)
            .unwrap();
        let exact = 1.0 + 2.0 * (-1.4f64).exp();
        assert!((out[0] - exact).abs() < 1e-13, "{} vs {exact}", out[0]);
    }

    #[test]
    fn affine_with_zero_coefficients_matches_the_polynomial() {
        let poly = ChainOfIntegrators::constant(3, 0.5, -1.5).unwrap();
        let mut viaexp = poly.clone();
        viaexp.affine = true; // force the matrix-exponential path on the same system
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        poly.constant_input_response(&[1.0, 2.0, 3.0], 0.2, 1.3, &mut a)
            .unwrap();
        viaexp
            .constant_input_response(&[1.0, 2.0, 3.0], 0.2, 1.3, &mut b)
            .unwrap();
        for (p, q) in a.iter().zip(&b) {
            assert!((p - q).abs() < 1e-12 * (1.0 + p.abs()), "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn zero_gain_is_rejected_by_name() {
        let err = ChainOfIntegrators::constant(2, 0.0, 0.0).unwrap_err();
        assert!(matches!(err, PlantError::InvalidParam { field: "g0", .. }));
    }
}
