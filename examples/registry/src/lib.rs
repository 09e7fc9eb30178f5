//! # synctrack-example-registry
//!
//! A user's own plant and law, chosen by name from scenario files of the `synctrack` command
//! line, in a crate that does not touch synctrack's own. Three pieces:
//!
//! 1. **A plant**: [`MassSpringDamper`], `m y'' + c y' + k_s y = u`, implements
//!    [`synctrack_plant::Plant`]. Its scenario section `plant.params` is the serde type
//!    [`MassSpringParams`] (`mass`, `damping`, `stiffness`; unknown fields rejected), and
//!    [`MassSpringParams::plants`] turns it into one plant per follower, applying the
//!    scenario's `uncertainty` section if there is one.
//! 2. **A law**: [`AdaptivePd`], `u = −sign(g) (k + k̂) s` on the sliding surface
//!    `s = λ (y − y_r) + (y' − y_r')` with the gain adapted by `k̂' = γ s² − σ k̂`, implements
//!    [`synctrack_control::ControlLaw`]. It publishes `k̂` as the diagnostic `k_hat`, so
//!    `trace.csv` gets the columns `k_hat_i`, `summary.json` the key
//!    `adaptation.max_k_hat`, and `--plots` the figure `fig4_diagnostics`. Its scenario
//!    section, the `controller` object less `law`, is [`AdaptivePdParams`].
//! 3. **The binary** `my-synctrack` (`src/main.rs`): the built-in registry, these two
//!    registered under the names `mass_spring_damper` and `adaptive_pd`, and
//!    [`synctrack_cli::main_with`]. It is the `synctrack` CLI (`run`, `sweep`, `schema`,
//!    `graph check`) that also knows the new names:
//!
//! ```
//! use synctrack_example_registry::{AdaptivePdParams, MassSpringParams};
//! use synctrack_sim::scenario::Registry;
//!
//! let mut registry = Registry::builtin();
//! registry.plant("mass_spring_damper", "m y'' + c y' + k_s y = u", |p: MassSpringParams, ctx| {
//!     p.plants(ctx)
//! });
//! registry.law("adaptive_pd", "u = −(k + k̂) s, k̂' = γ s² − σ k̂", |p: AdaptivePdParams, ctx| {
//!     p.law(ctx)
//! });
//! assert!(registry.plant_names().contains(&"mass_spring_damper".to_string()));
//! assert!(registry.law_names().contains(&"adaptive_pd".to_string()));
//! // `synctrack_cli::main_with(registry)` is then the whole `main`.
//! ```
//!
//! The shipped scenario `examples/registry/scenarios/mass_spring.json` flies six of these
//! on the paper's graph; `scenarios/sweeps/gain.json` next to it sweeps the law's `k` and
//! `gamma`. The tests in `tests/` run the built binary on them as a user would.
//!
//! Errors of either builder carry paths relative to their section: `mass` here becomes
//! `plant.params.mass` in the message, `lambda` becomes `controller.lambda`.

use schemars::JsonSchema;
use serde::Deserialize;
use synctrack_control::{ControlError, ControlLaw, ControlOutput, Observation};
use synctrack_plant::Plant;
use synctrack_sim::InvalidField;
use synctrack_sim::scenario::{LawContext, PlantContext};

/// `m y'' + c y' + k_s y = u`: a mass on a spring with viscous damping, pushed by the force
/// `u` (N). State `x = (y, y')` (m, m/s), output `y`; relative degree 2, no internal
/// dynamics, `b(x) = −(c y' + k_s y)/m`, `g = 1/m > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSpringDamper {
    mass: f64,
    damping: f64,
    stiffness: f64,
}

/// `plant.params` of `mass_spring_damper`.
#[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MassSpringParams {
    /// Mass m (kg), > 0.
    pub mass: f64,
    /// Viscous damping c (N·s/m), ≥ 0.
    pub damping: f64,
    /// Spring stiffness k_s (N/m), ≥ 0.
    pub stiffness: f64,
}

/// `Err` at `field` unless `v` is finite and at least `min` (strictly above when `strict`).
fn check(field: &str, v: f64, min: f64, strict: bool) -> Result<f64, InvalidField> {
    let ok = v.is_finite() && if strict { v > min } else { v >= min };
    if ok {
        return Ok(v);
    }
    let op = if strict { ">" } else { ">=" };
    Err(InvalidField::new(
        field,
        format!("must be finite and {op} {min} (got {v})"),
    ))
}

impl MassSpringDamper {
    /// The plant with these constants; errors name the field (`mass`, `damping`,
    /// `stiffness`).
    pub fn new(mass: f64, damping: f64, stiffness: f64) -> Result<Self, InvalidField> {
        Ok(Self {
            mass: check("mass", mass, 0.0, true)?,
            damping: check("damping", damping, 0.0, false)?,
            stiffness: check("stiffness", stiffness, 0.0, false)?,
        })
    }

    /// `(m, c, k_s)`.
    pub fn constants(&self) -> (f64, f64, f64) {
        (self.mass, self.damping, self.stiffness)
    }
}

impl MassSpringParams {
    /// One plant per follower (`ctx.followers`). Without `uncertainty` they are identical;
    /// with it, follower i's `m`, `c` and `k_s` are each scaled by its own factor `1 + δ`,
    /// `δ` uniform in `[−bound, bound]`, drawn from `(uncertainty.seed, i)`.
    pub fn plants(&self, ctx: &PlantContext<'_>) -> Result<Vec<MassSpringDamper>, InvalidField> {
        let nominal = MassSpringDamper::new(self.mass, self.damping, self.stiffness)?;
        let Some(u) = ctx.uncertainty else {
            return Ok(vec![nominal; ctx.followers]);
        };
        (1..=ctx.followers)
            .map(|id| {
                // The registry puts every error of this builder under `plant.params`, so the
                // message names the section it really comes from.
                let [fm, fc, fk] = u
                    .factors::<3>(id)
                    .map_err(|e| InvalidField::new("", format!("uncertainty: {e}")))?;
                MassSpringDamper::new(self.mass * fm, self.damping * fc, self.stiffness * fk)
            })
            .collect()
    }
}

impl Plant for MassSpringDamper {
    fn state_dim(&self) -> usize {
        2
    }
    fn relative_degree(&self) -> usize {
        2
    }
    fn internal_dim(&self) -> usize {
        0
    }
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (v - self.damping * x[1] - self.stiffness * x[0]) / self.mass;
    }
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&x[..2]);
    }
    fn normal_form(&self, x: &[f64]) -> (f64, f64) {
        let b = -(self.damping * x[1] + self.stiffness * x[0]) / self.mass;
        (b, 1.0 / self.mass)
    }
    fn internal_state(&self, _x: &[f64], _eta: &mut [f64]) {}
    fn control_direction(&self) -> f64 {
        1.0
    }
    fn state_label(&self, index: usize) -> std::borrow::Cow<'static, str> {
        match index {
            0 => "position y (m)".into(),
            1 => "velocity y' (m/s)".into(),
            _ => format!("x[{index}]").into(),
        }
    }
}

/// `u = −sign(g) (k + k̂) s` with `s = λ (y − y_r) + (y' − y_r')` on the neighbours'
/// weighted averages `y_r`, `y_r'`, saturated at `u_max` if given, and after each sample
/// `k̂ ← k̂ + T (γ s² − σ k̂)`: the gain grows while the error is large and leaks back when
/// it is small (σ-modification, so `k̂` stays bounded). For relative degree 2.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptivePd {
    lambda: f64,
    k: f64,
    gamma: f64,
    sigma: f64,
    u_max: Option<f64>,
    direction: f64,
    k_hat: f64,
    /// s of the last `control` call, for `adapt`.
    s: f64,
}

/// The `controller` object of `adaptive_pd` (less `law`).
#[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AdaptivePdParams {
    /// Slope λ > 0 of the sliding surface `s = λ (y − y_r) + (y' − y_r')`.
    pub lambda: f64,
    /// Fixed gain k > 0 on s.
    pub k: f64,
    /// Adaptation rate γ ≥ 0 of k̂ (0: a fixed-gain PD law).
    pub gamma: f64,
    /// Leakage σ ≥ 0 of k̂ (default 0.1); k̂ stays ≥ 0 while σ·T < 1.
    #[serde(default = "default_sigma")]
    pub sigma: f64,
    /// Initial k̂ ≥ 0 (default 0).
    #[serde(default)]
    pub k_hat0: f64,
    /// Saturation |u| ≤ u_max, > 0 (default: none).
    #[serde(default)]
    pub u_max: Option<f64>,
}

fn default_sigma() -> f64 {
    0.1
}

impl AdaptivePdParams {
    /// The law for plants described by `ctx`; errors name the field (`lambda`, …), or `law`
    /// when the plant's relative degree is not 2.
    pub fn law(&self, ctx: &LawContext) -> Result<AdaptivePd, InvalidField> {
        if ctx.relative_degree != 2 {
            return Err(InvalidField::new(
                "law",
                format!(
                    "`adaptive_pd` is a law for relative degree 2; the plant has {}",
                    ctx.relative_degree
                ),
            ));
        }
        if let Some(u_max) = self.u_max {
            check("u_max", u_max, 0.0, true)?;
        }
        Ok(AdaptivePd {
            lambda: check("lambda", self.lambda, 0.0, true)?,
            k: check("k", self.k, 0.0, true)?,
            gamma: check("gamma", self.gamma, 0.0, false)?,
            sigma: check("sigma", self.sigma, 0.0, false)?,
            u_max: self.u_max,
            direction: ctx.control_direction,
            k_hat: check("k_hat0", self.k_hat0, 0.0, false)?,
            s: 0.0,
        })
    }
}

impl AdaptivePd {
    /// The current adapted gain k̂.
    pub fn k_hat(&self) -> f64 {
        self.k_hat
    }
}

impl ControlLaw for AdaptivePd {
    fn relative_degree(&self) -> usize {
        2
    }
    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput {
        let (x, r) = (obs.x, obs.reference);
        self.s = self.lambda * (x[0] - r[0]) + (x[1] - r[1]);
        let u = -self.direction * (self.k + self.k_hat) * self.s;
        match self.u_max {
            Some(m) if u.abs() > m => ControlOutput {
                u: m.copysign(u),
                s: self.s,
                saturated: true,
            },
            _ => ControlOutput {
                u,
                s: self.s,
                saturated: false,
            },
        }
    }
    fn adapt(&mut self, dt: f64) {
        self.k_hat += dt * (self.gamma * self.s * self.s - self.sigma * self.k_hat);
    }
    fn input_limit(&self) -> Option<f64> {
        self.u_max
    }
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["k_hat".into()]
    }
    fn diagnostics(&self, out: &mut [f64]) {
        out[0] = self.k_hat;
    }
    fn adaptive_state(&self) -> Vec<f64> {
        vec![self.k_hat]
    }
    fn set_adaptive_state(&mut self, state: &[f64]) -> Result<(), ControlError> {
        match state {
            &[k_hat] => {
                self.k_hat = k_hat;
                Ok(())
            }
            _ => Err(ControlError::DimensionMismatch {
                what: "adaptive state (k_hat)",
                expected: 1,
                got: state.len(),
            }),
        }
    }
}
