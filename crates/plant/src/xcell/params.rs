//! The X-Cell 50 parameter table as a serde struct, and its validation into [`XCell50`].
//!
//! Every constant of the model lives here; the formulas in the parent module only read them.
//! Sources and status of each value: `docs/model.md`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::XCell50;
use crate::error::{PlantError, finite, invalid, positive};

/// Serde names of `a0..a14`, used in validation messages.
pub(crate) const A_NAMES: [&str; 15] = [
    "a0", "a1", "a2", "a3", "a4", "a5", "a6", "a7", "a8", "a9", "a10", "a11", "a12", "a13", "a14",
];

/// Constants of the X-Cell 50 vertical-flight model (27) and its envelope.
///
/// `Default` is the table of `docs/model.md` (Pallett/Ahmad lineage, with `K1 = 0.8` per mrad
/// as a documented assumption). Missing fields in a scenario file take these defaults.
/// Validate with [`XCell50Params::validate`], which also derives the throttle term `a_th`
/// and the hover trim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct XCell50Params {
    /// Constant vertical force term of z2' (m/s^2); -17.67.
    pub a0: f64,
    /// Linear vertical drag of z2' (1/s); -0.1.
    pub a1: f64,
    /// Quadratic vertical drag of z2' (1/m); -0.1.
    pub a2: f64,
    /// Thrust coefficient `c(z4) = a3 + a4 z4 - sqrt(a5 + a6 z4)` (multiplies z3^2 in z2'):
    /// constant part; 5.31e-4.
    pub a3: f64,
    /// Thrust coefficient c: pitch slope (per rad); 1.5364e-2.
    pub a4: f64,
    /// Thrust coefficient c: constant part under the square root (induced flow); 2.82e-7.
    pub a5: f64,
    /// Thrust coefficient c: pitch slope under the square root (per rad); 1.632e-5.
    pub a6: f64,
    /// Constant rotor torque term of z3' (rad/s^2); -13.92.
    pub a7: f64,
    /// Linear rotor damping of z3' (1/s); -0.7.
    pub a8: f64,
    /// Pitch-dependent rotor drag of z3' (per rad); -0.0028.
    pub a9: f64,
    /// Constant quadratic rotor drag of z3' (per rad); -0.0028.
    pub a10: f64,
    /// Constant term of the pitch servo z5' (rad/s^2); 434.88.
    pub a11: f64,
    /// Pitch stiffness of the servo z5' (1/s^2); -800.
    pub a12: f64,
    /// Aerodynamic pitch moment coefficient of z5'; -0.1.
    pub a13: f64,
    /// Pitch-rate damping of the servo z5' (1/s); -65.
    pub a14: f64,
    /// Servo input gain K1 (rad/s^2 per mrad of collective command); 0.8 (assumed).
    pub k1: f64,
    /// Rotor speed z3 at which the hover trim is computed (rad/s); 95.3567.
    pub rotor_speed_target: f64,
    /// Collective pitch (rad) at which the throttle term `a_th` is derived, together with
    /// `rotor_speed_target`: `a_th` makes z3' = 0 at that (z3, z4). `null` (the default) uses
    /// the solved hover pitch, so the trim sits exactly at the target rotor speed.
    /// `docs/model.md` defines the paper's `a_th` at z4 = 0.22 rad
    /// (a_th = 111.68596…), which `scenarios/paper.json` sets; the trim is then the exact
    /// equilibrium next to the target (z3 = 95.3567 + O(1e-4)).
    pub throttle_pitch: Option<f64>,
    /// Region where the model is valid; the runner stops a run that leaves it.
    pub envelope: XCell50Envelope,
}

impl Default for XCell50Params {
    fn default() -> Self {
        Self {
            a0: -17.67,
            a1: -0.1,
            a2: -0.1,
            a3: 5.31e-4,
            a4: 1.5364e-2,
            a5: 2.82e-7,
            a6: 1.632e-5,
            a7: -13.92,
            a8: -0.7,
            a9: -0.0028,
            a10: -0.0028,
            a11: 434.88,
            a12: -800.0,
            a13: -0.1,
            a14: -65.0,
            k1: 0.8,
            rotor_speed_target: 95.3567,
            throttle_pitch: None,
            envelope: XCell50Envelope::default(),
        }
    }
}

/// Bounds of the region where the X-Cell 50 model is trusted.
///
/// The defaults are wide: they catch a diverged run, not a hard manoeuvre. The pitch range
/// must keep `a5 + a6 z4 > 0` (the square root of (27) is real) and `c'(z4) > 0` (so
/// `g(x) < 0` and the control direction is a constant −1); validation checks both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct XCell50Envelope {
    /// Lowest altitude z1 (m); -100.
    pub altitude_min: f64,
    /// Highest altitude z1 (m); 1000.
    pub altitude_max: f64,
    /// Bound on |z2|, the vertical speed (m/s); 50.
    pub vertical_speed_max: f64,
    /// The rotor speed z3 must stay strictly above this (rad/s); 0.
    pub rotor_speed_min: f64,
    /// Highest rotor speed z3 (rad/s); 200.
    pub rotor_speed_max: f64,
    /// Lowest collective pitch z4 (rad); 0.02.
    pub pitch_min: f64,
    /// Highest collective pitch z4 (rad); 0.6.
    pub pitch_max: f64,
    /// Bound on |z5|, the pitch rate (rad/s); 100.
    pub pitch_rate_max: f64,
}

impl Default for XCell50Envelope {
    fn default() -> Self {
        Self {
            altitude_min: -100.0,
            altitude_max: 1000.0,
            vertical_speed_max: 50.0,
            rotor_speed_min: 0.0,
            rotor_speed_max: 200.0,
            pitch_min: 0.02,
            pitch_max: 0.6,
            pitch_rate_max: 100.0,
        }
    }
}

impl XCell50Params {
    /// `a0..a14` as an array (index i is a_i).
    pub fn a(&self) -> [f64; 15] {
        [
            self.a0, self.a1, self.a2, self.a3, self.a4, self.a5, self.a6, self.a7, self.a8,
            self.a9, self.a10, self.a11, self.a12, self.a13, self.a14,
        ]
    }

    /// Set `a0..a14` from an array (index i is a_i).
    pub fn set_a(&mut self, a: [f64; 15]) {
        [
            self.a0, self.a1, self.a2, self.a3, self.a4, self.a5, self.a6, self.a7, self.a8,
            self.a9, self.a10, self.a11, self.a12, self.a13, self.a14,
        ] = a;
    }

    /// Check every field, derive the throttle term and the hover trim, and return the
    /// validated model.
    ///
    /// Errors name the field (`"k1"`, `"envelope.pitch_min"`, ...). Checks: every value
    /// finite; `k1 > 0`; `a6 > 0`; `rotor_speed_target > 0` and inside the rotor-speed
    /// bounds; ordered, positive envelope bounds; `a5 + a6 z4 > 0` over the pitch range;
    /// `c'(pitch_min) > 0` (then `c'' > 0` makes `g < 0` over the whole range); and a hover
    /// pitch exists inside the pitch range.
    pub fn validate(&self) -> Result<XCell50, PlantError> {
        for (name, value) in A_NAMES.iter().zip(self.a()) {
            finite(name, value)?;
        }
        positive("k1", self.k1)?;
        positive("a6", self.a6)?;
        positive("rotor_speed_target", self.rotor_speed_target)?;
        self.envelope.check()?;
        let e = &self.envelope;
        if !(self.rotor_speed_target > e.rotor_speed_min
            && self.rotor_speed_target <= e.rotor_speed_max)
        {
            return Err(invalid(
                "rotor_speed_target",
                format!(
                    "{} is outside the envelope's rotor-speed range ({}, {}]",
                    self.rotor_speed_target, e.rotor_speed_min, e.rotor_speed_max
                ),
            ));
        }
        let radicand = self.a5 + self.a6 * e.pitch_min;
        if radicand <= 0.0 {
            return Err(invalid(
                "envelope.pitch_min",
                format!(
                    "a5 + a6 * pitch_min = {radicand} must be > 0 (the square root of (27) is \
                     undefined below z4 = {})",
                    -self.a5 / self.a6
                ),
            ));
        }
        // a6 > 0, so the radicand grows with z4 and is positive over the whole range.
        let c_prime_min = self.a4 - self.a6 / (2.0 * radicand.sqrt());
        if c_prime_min <= 0.0 {
            let z_star = ((self.a6 / (2.0 * self.a4)).powi(2) - self.a5) / self.a6;
            return Err(invalid(
                "envelope.pitch_min",
                format!(
                    "c'(pitch_min) = {c_prime_min} must be > 0 so that g(x) < 0 over the pitch \
                     range; g changes sign at z4 = {z_star}, pitch_min must exceed it"
                ),
            ));
        }
        if let Some(p) = self.throttle_pitch
            && !(p.is_finite() && p >= e.pitch_min && p <= e.pitch_max)
        {
            return Err(invalid(
                "throttle_pitch",
                format!(
                    "{p} rad is outside the envelope's pitch range [{}, {}]",
                    e.pitch_min, e.pitch_max
                ),
            ));
        }
        XCell50::from_checked(self.clone())
    }
}

impl XCell50Envelope {
    /// Check that every bound is finite and the ranges are non-empty.
    pub fn check(&self) -> Result<(), PlantError> {
        finite("envelope.altitude_min", self.altitude_min)?;
        finite("envelope.altitude_max", self.altitude_max)?;
        positive("envelope.vertical_speed_max", self.vertical_speed_max)?;
        finite("envelope.rotor_speed_min", self.rotor_speed_min)?;
        positive("envelope.rotor_speed_max", self.rotor_speed_max)?;
        finite("envelope.pitch_min", self.pitch_min)?;
        finite("envelope.pitch_max", self.pitch_max)?;
        positive("envelope.pitch_rate_max", self.pitch_rate_max)?;
        if self.altitude_min >= self.altitude_max {
            return Err(invalid(
                "envelope.altitude_max",
                format!("must exceed altitude_min = {}", self.altitude_min),
            ));
        }
        if self.rotor_speed_min < 0.0 {
            return Err(invalid(
                "envelope.rotor_speed_min",
                format!(
                    "must be >= 0 (got {}); g(x) needs z3 > 0",
                    self.rotor_speed_min
                ),
            ));
        }
        if self.rotor_speed_min >= self.rotor_speed_max {
            return Err(invalid(
                "envelope.rotor_speed_max",
                format!("must exceed rotor_speed_min = {}", self.rotor_speed_min),
            ));
        }
        if self.pitch_min >= self.pitch_max {
            return Err(invalid(
                "envelope.pitch_max",
                format!("must exceed pitch_min = {}", self.pitch_min),
            ));
        }
        Ok(())
    }
}
