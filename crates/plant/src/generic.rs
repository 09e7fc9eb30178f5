//! A plant given directly in the normal form (1) by user closures.

use crate::error::{PlantError, invalid};
use crate::plant::Plant;

/// The internal-dynamics closure of a plant without internal state.
pub type NoInternal = fn(&[f64], &mut [f64]);

fn no_internal(_state: &[f64], _d_eta: &mut [f64]) {}

/// `x_j' = x_{j+1}` (j < ρ), `x_ρ' = b(ζ) + g(ζ) (u + d)`, `η' = q(ζ)`, `y = x_1`, with the
/// state `ζ = (x_1, …, x_ρ, η_1, …, η_p)` and user closures b, g and q over the whole state.
///
/// The closures must be allocation-free to keep the runner's hot path clean. The control
/// direction is stated by the caller (the sign of g over the operating region).
///
/// ```
/// use synctrack_plant::{NormalFormPlant, Plant};
///
/// // y'' = -y + (2 + η^2) u, η' = -η + y.
/// let plant = NormalFormPlant::new(2, |s: &[f64]| -s[0], |s: &[f64]| 2.0 + s[2] * s[2], 1.0)
///     .unwrap()
///     .with_internal(1, |s: &[f64], d: &mut [f64]| d[0] = -s[2] + s[0]);
/// let mut dx = [0.0; 3];
/// plant.rhs(&[1.0, 0.5, 2.0], 0.25, &mut dx);
/// assert_eq!(dx, [0.5, -1.0 + 6.0 * 0.25, -1.0]);
/// ```
#[derive(Clone)]
pub struct NormalFormPlant<B, G, Q = NoInternal> {
    rho: usize,
    p: usize,
    b: B,
    g: G,
    q: Q,
    direction: f64,
}

impl<B, G, Q> std::fmt::Debug for NormalFormPlant<B, G, Q> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NormalFormPlant")
            .field("rho", &self.rho)
            .field("internal_dim", &self.p)
            .field("control_direction", &self.direction)
            .finish_non_exhaustive()
    }
}

impl<B, G> NormalFormPlant<B, G>
where
    B: Fn(&[f64]) -> f64 + Send + Sync,
    G: Fn(&[f64]) -> f64 + Send + Sync,
{
    /// A plant of relative degree `rho` with no internal state. `control_direction` must be
    /// `1.0` or `-1.0`.
    pub fn new(rho: usize, b: B, g: G, control_direction: f64) -> Result<Self, PlantError> {
        if rho == 0 {
            return Err(invalid("rho", "relative degree must be at least 1"));
        }
        if control_direction != 1.0 && control_direction != -1.0 {
            return Err(invalid(
                "control_direction",
                format!("must be 1 or -1 (got {control_direction})"),
            ));
        }
        Ok(Self {
            rho,
            p: 0,
            b,
            g,
            q: no_internal,
            direction: control_direction,
        })
    }
}

impl<B, G, Q> NormalFormPlant<B, G, Q> {
    /// Add `p` internal states with dynamics `q(ζ, dη)`.
    pub fn with_internal<Q2>(self, p: usize, q: Q2) -> NormalFormPlant<B, G, Q2>
    where
        Q2: Fn(&[f64], &mut [f64]) + Send + Sync,
    {
        NormalFormPlant {
            rho: self.rho,
            p,
            b: self.b,
            g: self.g,
            q,
            direction: self.direction,
        }
    }
}

impl<B, G, Q> Plant for NormalFormPlant<B, G, Q>
where
    B: Fn(&[f64]) -> f64 + Send + Sync,
    G: Fn(&[f64]) -> f64 + Send + Sync,
    Q: Fn(&[f64], &mut [f64]) + Send + Sync,
{
    fn state_dim(&self) -> usize {
        self.rho + self.p
    }
    fn relative_degree(&self) -> usize {
        self.rho
    }
    fn internal_dim(&self) -> usize {
        self.p
    }
    #[inline]
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        let rho = self.rho;
        dx[..rho - 1].copy_from_slice(&x[1..rho]);
        dx[rho - 1] = (self.b)(x) + (self.g)(x) * v;
        (self.q)(x, &mut dx[rho..rho + self.p]);
    }
    #[inline]
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        out[..self.rho].copy_from_slice(&x[..self.rho]);
    }
    #[inline]
    fn normal_form(&self, x: &[f64]) -> (f64, f64) {
        ((self.b)(x), (self.g)(x))
    }
    #[inline]
    fn internal_state(&self, x: &[f64], eta: &mut [f64]) {
        eta[..self.p].copy_from_slice(&x[self.rho..self.rho + self.p]);
    }
    fn control_direction(&self) -> f64 {
        self.direction
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_state_is_the_tail_of_the_state() {
        let plant = NormalFormPlant::new(1, |_: &[f64]| 0.0, |_: &[f64]| -1.0, -1.0)
            .unwrap()
            .with_internal(2, |s: &[f64], d: &mut [f64]| d.copy_from_slice(&s[1..3]));
        let mut eta = [0.0; 2];
        plant.internal_state(&[5.0, 6.0, 7.0], &mut eta);
        assert_eq!(eta, [6.0, 7.0]);
        assert_eq!(plant.rhs_vec(&[5.0, 6.0, 7.0], 2.0), vec![-2.0, 6.0, 7.0]);
    }

    #[test]
    fn direction_other_than_plus_minus_one_is_rejected() {
        let err = NormalFormPlant::new(2, |_: &[f64]| 0.0, |_: &[f64]| 1.0, 0.5).unwrap_err();
        assert!(matches!(
            err,
            PlantError::InvalidParam {
                field: "control_direction",
                ..
            }
        ));
    }
}
