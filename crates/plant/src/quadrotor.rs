//! The altitude channel of a quadrotor, written only as `f(x)`, `g(x)`, `h(x)` and put into
//! normal form by [`AutoNormalForm`] (exact automatic differentiation).
//!
//! State `x = (z, w, ω)`: altitude (m), vertical speed (m/s) and rotor speed (rad/s); input
//! `u`, the throttle command in % relative to the hover throttle. Thrust `c_T ω²`, linear drag
//! `c_d w`, a first-order motor that settles at `ω_h + k_m u`:
//!
//! ```text
//! z' = w
//! w' = c_T ω² / m − g₀ − (c_d / m) w
//! ω' = (ω_h + k_m u − ω) / τ,          y = z
//! ```
//!
//! Relative degree 3 wherever ω > 0, with `g(x) = 2 c_T k_m ω / (m τ) > 0`; no internal
//! dynamics. `c_T` is chosen so that the rotors hover at `ω_h`: `c_T = m g₀ / ω_h²`.

use std::borrow::Cow;

use num_dual::DualNum;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::auto::{AutoNormalForm, ControlAffineSystem};
use crate::error::{PlantError, finite, invalid};
use crate::plant::{EnvelopeViolation, Limit, first_non_finite};

/// Parameters of [`Quadrotor`] (defaults: 1 kg, hovering at 400 rad/s; ±50 % throttle moves
/// ω by ±400 rad/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct QuadrotorParams {
    /// Mass m (kg), > 0.
    pub mass: f64,
    /// Gravity g₀ (m/s²), > 0.
    pub gravity: f64,
    /// Linear drag c_d (N s/m), ≥ 0.
    pub drag: f64,
    /// Motor time constant τ (s), > 0.
    pub tau: f64,
    /// Motor gain k_m (rad/s per % of throttle), > 0.
    pub motor_gain: f64,
    /// Rotor speed at hover throttle ω_h (rad/s), > the envelope's lower bound.
    pub hover_speed: f64,
    /// Envelope: the model holds for rotor speeds in (min_rotor_speed, max_rotor_speed].
    pub min_rotor_speed: f64,
    /// Upper bound of the rotor speed (rad/s).
    pub max_rotor_speed: f64,
}

impl Default for QuadrotorParams {
    fn default() -> Self {
        Self {
            mass: 1.0,
            gravity: 9.81,
            drag: 0.3,
            tau: 0.05,
            motor_gain: 8.0,
            hover_speed: 400.0,
            min_rotor_speed: 20.0,
            max_rotor_speed: 1500.0,
        }
    }
}

/// The altitude channel of a quadrotor as a control-affine system (all rotors lumped).
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrotor {
    p: QuadrotorParams,
    /// Thrust coefficient c_T = m g₀ / ω_h² (N s²/rad²).
    thrust: f64,
}

/// The quadrotor in normal form: the plant the runner integrates.
pub type QuadrotorAltitude = AutoNormalForm<Quadrotor>;

impl QuadrotorParams {
    /// Check every field (errors name it) and build the plant in normal form, verified to
    /// have relative degree 3 and a positive control direction over the envelope.
    pub fn validate(&self) -> Result<QuadrotorAltitude, PlantError> {
        let p = self;
        for (name, v) in [
            ("mass", p.mass),
            ("gravity", p.gravity),
            ("tau", p.tau),
            ("motor_gain", p.motor_gain),
            ("hover_speed", p.hover_speed),
            ("max_rotor_speed", p.max_rotor_speed),
        ] {
            if finite(name, v)? <= 0.0 {
                return Err(invalid(name, format!("must be positive (got {v})")));
            }
        }
        if finite("drag", p.drag)? < 0.0 {
            return Err(invalid("drag", format!("must be >= 0 (got {})", p.drag)));
        }
        let lo = finite("min_rotor_speed", p.min_rotor_speed)?;
        if !(lo > 0.0 && lo < p.hover_speed) {
            return Err(invalid(
                "min_rotor_speed",
                format!(
                    "needs 0 < min_rotor_speed < hover_speed = {}",
                    p.hover_speed
                ),
            ));
        }
        if p.hover_speed >= p.max_rotor_speed {
            return Err(invalid(
                "hover_speed",
                format!(
                    "needs hover_speed < max_rotor_speed = {}",
                    p.max_rotor_speed
                ),
            ));
        }
        let sys = Quadrotor {
            p: p.clone(),
            thrust: p.mass * p.gravity / (p.hover_speed * p.hover_speed),
        };
        let hover = [0.0, 0.0, p.hover_speed];
        let edges = [[0.0, 0.0, 1.01 * lo], [0.0, 0.0, p.max_rotor_speed]];
        AutoNormalForm::new(sys, &hover)?.verified_over(edges)
    }
}

impl Quadrotor {
    /// The parameters.
    pub fn params(&self) -> &QuadrotorParams {
        &self.p
    }
    /// The thrust coefficient c_T.
    pub fn thrust(&self) -> f64 {
        self.thrust
    }
    /// The hover state at altitude `z`: `(z, 0, ω_h)`, held by u = 0.
    pub fn hover(&self, z: f64) -> [f64; 3] {
        [z, 0.0, self.p.hover_speed]
    }
}

impl ControlAffineSystem for Quadrotor {
    fn state_dim(&self) -> usize {
        3
    }
    fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
        let p = &self.p;
        f[0] = x[1];
        f[1] = x[2] * x[2] * (self.thrust / p.mass) - p.gravity - x[1] * (p.drag / p.mass);
        f[2] = (-x[2] + p.hover_speed) * (1.0 / p.tau);
    }
    fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, _x: &[D], g: &mut [D]) {
        g[0] = D::from(0.0);
        g[1] = D::from(0.0);
        g[2] = D::from(self.p.motor_gain / self.p.tau);
    }
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D {
        x[0]
    }
    /// The model holds while the rotors spin forwards (g > 0) and below their limit.
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        let (lo, hi) = (self.p.min_rotor_speed, self.p.max_rotor_speed);
        let bound = |value: f64, limit: Limit| EnvelopeViolation {
            index: 2,
            quantity: self.state_label(2),
            value,
            limit,
        };
        first_non_finite(x)
            .or_else(|| (x[2] <= lo).then(|| bound(x[2], Limit::Min(lo))))
            .or_else(|| (x[2] > hi).then(|| bound(x[2], Limit::Max(hi))))
    }
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        Cow::Borrowed(match index {
            0 => "altitude z (m)",
            1 => "vertical speed w (m/s)",
            2 => "rotor speed ω (rad/s)",
            _ => "x[?]",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::Plant;

    #[test]
    fn normal_form_matches_the_hand_derivation() {
        let plant = QuadrotorParams::default().validate().unwrap();
        assert_eq!(
            (plant.relative_degree(), plant.control_direction()),
            (3, 1.0)
        );
        let q = plant.system();
        let (m, ct, cd, tau, km, wh) = (1.0, q.thrust(), 0.3, 0.05, 8.0, 400.0);
        for x in [[1.3, -0.4, 450.0], [0.7, 1.2, 250.0]] {
            let (w, om) = (x[1], x[2]);
            let y2 = ct * om * om / m - 9.81 - cd / m * w;
            let b = 2.0 * ct * om * (wh - om) / (m * tau) - cd / m * y2;
            let g = 2.0 * ct * km * om / (m * tau);
            let mut d = [0.0; 3];
            plant.output_derivatives(&x, &mut d);
            let (ab, ag) = plant.normal_form(&x);
            let rel = |a: f64, e: f64| (a - e).abs() / e.abs().max(1.0);
            assert!(rel(d[2], y2) < 1e-12 && rel(ab, b) < 1e-12 && rel(ag, g) < 1e-12);
        }
        // Hover is an equilibrium with u = 0: b = 0 there.
        assert!(plant.normal_form(&q.hover(2.0)).0.abs() < 1e-9);
    }

    #[test]
    fn bad_parameters_are_rejected_by_name() {
        let bad = QuadrotorParams {
            mass: -1.0,
            ..QuadrotorParams::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(PlantError::InvalidParam { field: "mass", .. })
        ));
        let bad = QuadrotorParams {
            min_rotor_speed: 500.0,
            ..QuadrotorParams::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(PlantError::InvalidParam {
                field: "min_rotor_speed",
                ..
            })
        ));
    }
}
