//! The X-Cell 50 helicopter in vertical flight, eq. (27) of the paper, with its analytic
//! normal form (relative degree 4, internal state η = z3, control direction −1).
//!
//! State `(z1, z2, z3, z4, z5)` = (altitude m, vertical speed m/s, rotor speed rad/s,
//! collective pitch rad, pitch rate rad/s); input u = collective command (mrad).
//! Every constant comes from [`XCell50Params`]; the throttle term `a_th` and the hover
//! [`Trim`] are derived at validation.

mod dynamics;
mod params;
mod trim;
mod zero_dynamics;

use std::borrow::Cow;

pub use dynamics::XCell50Equations;
pub use params::{XCell50Envelope, XCell50Params};
pub use trim::Trim;

use crate::error::PlantError;
use crate::plant::V4;

/// A validated X-Cell 50 model. Build it with [`XCell50Params::validate`] (or
/// [`XCell50::nominal`] for the default table).
#[derive(Debug, Clone, PartialEq)]
pub struct XCell50 {
    params: XCell50Params,
    /// a0..a14.
    a: [f64; 15],
    k1: f64,
    a_th: f64,
    /// a6 / 2, for c'.
    half_a6: f64,
    /// a6^2 / 4, for c''.
    quarter_a6_sq: f64,
    /// 2 a2, for the derivative of the quadratic drag.
    two_a2: f64,
    trim: Trim,
    /// The constants above in four lanes, for the lane methods of [`crate::Plant`].
    lanes: LaneConstants,
}

/// [`XCell50`]'s constants, each in four lanes: the lane methods read them as vector memory
/// operands instead of broadcasting each from its `f64` at every use (the broadcasts were
/// about 60 instructions per lane group and sample; docs/performance.md).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LaneConstants {
    pub(crate) a: [V4; 15],
    pub(crate) a_th: V4,
    pub(crate) k1: V4,
    /// −k1, as the normal form's `g` is formed.
    pub(crate) neg_k1: V4,
    pub(crate) half_a6: V4,
    pub(crate) quarter_a6_sq: V4,
    pub(crate) two_a2: V4,
}

impl XCell50 {
    /// The model with the default table of `docs/model.md`.
    pub fn nominal() -> Result<Self, PlantError> {
        XCell50Params::default().validate()
    }

    /// Build from parameters that passed the checks of [`XCell50Params::validate`]: derive
    /// the hover pitch, `a_th` and the trim input at the target rotor speed (or, with
    /// `throttle_pitch` set, `a_th` at that pitch and the exact equilibrium it implies).
    fn from_checked(params: XCell50Params) -> Result<Self, PlantError> {
        let hover = trim::hover_pitch(&params)?;
        let (a_th, z3, pitch) = match params.throttle_pitch {
            None => {
                let z3 = params.rotor_speed_target;
                (trim::throttle_term(&params, z3, hover), z3, hover)
            }
            Some(p) => {
                let a_th = trim::throttle_term(&params, params.rotor_speed_target, p);
                let (z3, z4) = trim::equilibrium(&params, a_th, params.rotor_speed_target, hover)?;
                (a_th, z3, z4)
            }
        };
        let u = trim::trim_input(&params, z3, pitch);
        let a = params.a();
        let (half_a6, quarter_a6_sq, two_a2) = (a[6] / 2.0, a[6] * a[6] / 4.0, 2.0 * a[2]);
        let lanes = LaneConstants {
            a: a.map(V4::splat),
            a_th: V4::splat(a_th),
            k1: V4::splat(params.k1),
            neg_k1: V4::splat(-params.k1),
            half_a6: V4::splat(half_a6),
            quarter_a6_sq: V4::splat(quarter_a6_sq),
            two_a2: V4::splat(two_a2),
        };
        let mut model = Self {
            k1: params.k1,
            a_th,
            half_a6,
            quarter_a6_sq,
            two_a2,
            lanes,
            a,
            params,
            trim: Trim {
                state: [0.0, 0.0, z3, pitch, 0.0],
                u,
                a_th,
                pitch,
                rotor_speed: z3,
                b: 0.0,
                g: 0.0,
            },
        };
        let (b, g) = model.normal_form_at(&model.trim.state);
        model.trim.b = b;
        model.trim.g = g;
        Ok(model)
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &XCell50Params {
        &self.params
    }

    /// The hover trim at the target rotor speed.
    pub fn trim(&self) -> Trim {
        self.trim
    }

    /// The derived throttle term `a_th` (rad/s^2).
    pub fn a_th(&self) -> f64 {
        self.a_th
    }

    /// The envelope the model is valid in.
    pub fn envelope(&self) -> &XCell50Envelope {
        &self.params.envelope
    }

    /// The bracket `c'(z4) = a4 - a6 / (2 sqrt(a5 + a6 z4))` of `g(x) = -K1 c'(z4) z3^2`.
    #[inline]
    pub fn c_prime(&self, z4: f64) -> f64 {
        self.a[4] - self.half_a6 / (self.a[5] + self.a[6] * z4).sqrt()
    }

    /// The pitch where `c'` (and so g) crosses zero:
    /// `z4* = ((a6 / (2 a4))^2 - a5) / a6`. Below it the control direction flips.
    pub fn zero_gain_pitch(&self) -> f64 {
        let r = self.half_a6 / self.a[4];
        (r * r - self.a[5]) / self.a[6]
    }

    /// Label of state entry `index` with its unit.
    pub fn label(index: usize) -> &'static str {
        match index {
            0 => "altitude z1 (m)",
            1 => "vertical speed z2 (m/s)",
            2 => "rotor speed z3 (rad/s)",
            3 => "collective pitch z4 (rad)",
            4 => "pitch rate z5 (rad/s)",
            _ => "x[?]",
        }
    }

    fn label_cow(index: usize) -> Cow<'static, str> {
        Cow::Borrowed(Self::label(index))
    }
}
