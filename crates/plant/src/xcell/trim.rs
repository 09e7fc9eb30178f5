//! Hover trim of the X-Cell 50: for a target rotor speed, the collective pitch that makes
//! the vertical acceleration zero, the throttle term that holds the rotor speed, and the
//! input that holds the pitch.

use crate::error::{PlantError, invalid};

use super::params::XCell50Params;

/// The hover equilibrium of an X-Cell 50 model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Equilibrium state `(z1, z2, z3, z4, z5)`: altitude 0 (the model does not depend on
    /// it, so every altitude is a trim), zero vertical speed, the target rotor speed, the
    /// hover pitch, zero pitch rate.
    pub state: [f64; 5],
    /// Trim collective command u (mrad).
    pub u: f64,
    /// Throttle term `a_th` (rad/s^2) that makes `z3' = 0` at the trim.
    pub a_th: f64,
    /// Hover collective pitch z4 (rad).
    pub pitch: f64,
    /// Rotor speed z3 (rad/s), the target.
    pub rotor_speed: f64,
    /// `b(x)` at the trim state.
    pub b: f64,
    /// `g(x)` at the trim state (per mrad); `u = -b / g`.
    pub g: f64,
}

/// Thrust coefficient `c(z4) = a3 + a4 z4 - sqrt(a5 + a6 z4)` and its derivative.
#[inline]
pub(crate) fn thrust_coefficient(p: &XCell50Params, z4: f64) -> (f64, f64) {
    let s = (p.a5 + p.a6 * z4).sqrt();
    (p.a3 + p.a4 * z4 - s, p.a4 - p.a6 / (2.0 * s))
}

/// Solve `a0 + c(z4) z3^2 = 0` for z4 in the envelope's pitch range (c is increasing there,
/// checked by validation), by Newton's method safeguarded by bisection.
pub(crate) fn hover_pitch(p: &XCell50Params) -> Result<f64, PlantError> {
    let z3 = p.rotor_speed_target;
    let residual = |z4: f64| p.a0 + thrust_coefficient(p, z4).0 * z3 * z3;
    let (mut lo, mut hi) = (p.envelope.pitch_min, p.envelope.pitch_max);
    let (r_lo, r_hi) = (residual(lo), residual(hi));
    if !(r_lo <= 0.0 && r_hi >= 0.0) {
        return Err(invalid(
            "rotor_speed_target",
            format!(
                "no hover pitch in [{lo}, {hi}] rad at rotor speed {z3} rad/s: z2' ranges over \
                 [{r_lo}, {r_hi}] m/s^2 and does not cross zero"
            ),
        ));
    }
    let mut z = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (c, dc) = thrust_coefficient(p, z);
        let r = p.a0 + c * z3 * z3;
        if r == 0.0 {
            return Ok(z);
        }
        if r < 0.0 {
            lo = z;
        } else {
            hi = z;
        }
        let newton = z - r / (dc * z3 * z3);
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - z).abs() <= 4.0 * f64::EPSILON * z.abs() {
            return Ok(next);
        }
        z = next;
    }
    Ok(z)
}

/// `a_th` that makes `z3' = 0` at `(z3, z4)`.
#[inline]
pub(crate) fn throttle_term(p: &XCell50Params, z3: f64, z4: f64) -> f64 {
    -(p.a7 + p.a8 * z3 + (p.a9 * z4.sin() + p.a10) * z3 * z3)
}

/// Input u that makes `z5' = 0` at `(z3, z4, z5 = 0)`.
#[inline]
pub(crate) fn trim_input(p: &XCell50Params, z3: f64, z4: f64) -> f64 {
    (p.a11 + p.a12 * z4 + p.a13 * z3 * z3 * z4.sin()) / p.k1
}

/// The exact hover equilibrium `(z3, z4)` for a given throttle term: solve
/// `a0 + c(z4) z3^2 = 0` and `a7 + a8 z3 + (a9 sin z4 + a10) z3^2 + a_th = 0` together by
/// Newton's method from `(z3_0, z4_0)`.
pub(crate) fn equilibrium(
    p: &XCell50Params,
    a_th: f64,
    z3_0: f64,
    z4_0: f64,
) -> Result<(f64, f64), PlantError> {
    let (mut z3, mut z4) = (z3_0, z4_0);
    for _ in 0..50 {
        let (c, dc) = thrust_coefficient(p, z4);
        let drag = p.a9 * z4.sin() + p.a10;
        let f1 = p.a0 + c * z3 * z3;
        let f2 = p.a7 + p.a8 * z3 + drag * z3 * z3 + a_th;
        let (j11, j12) = (2.0 * c * z3, dc * z3 * z3);
        let (j21, j22) = (p.a8 + 2.0 * drag * z3, p.a9 * z4.cos() * z3 * z3);
        let det = j11 * j22 - j12 * j21;
        if !(det.is_finite() && det != 0.0) {
            break;
        }
        let d3 = (f1 * j22 - f2 * j12) / det;
        let d4 = (j11 * f2 - j21 * f1) / det;
        z3 -= d3;
        z4 -= d4;
        if d3.abs() <= 1e-15 * z3.abs() && d4.abs() <= 1e-15 * z4.abs().max(1e-3) {
            return Ok((z3, z4));
        }
    }
    let e = &p.envelope;
    if z3.is_finite()
        && z4.is_finite()
        && z4 >= e.pitch_min
        && z4 <= e.pitch_max
        && z3 > e.rotor_speed_min
    {
        Ok((z3, z4))
    } else {
        Err(invalid(
            "throttle_pitch",
            format!("no hover equilibrium near rotor speed {z3_0} rad/s with this throttle term"),
        ))
    }
}
