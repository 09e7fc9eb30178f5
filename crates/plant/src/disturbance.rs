//! Input-channel disturbances d(t), added to the control: the plant sees `v = u + d`.
//!
//! [`DisturbanceSpec`] is the serde form (a tagged enum, validated); [`DisturbanceSpec::for_agent`]
//! builds an agent's [`Disturbance`], a closed-form function of t that can be evaluated at
//! any time (RK4 stage times included), deterministic for a given seed and agent.
//!
//! Band-limited noise without its own `seed` follows the scenario's: the simulator resolves
//! it with [`DisturbanceSpec::with_default_seed`] before building. An unresolved spec used
//! directly draws from seed 0. Its ChaCha12 key is `(seed, noise domain, agent id)`, distinct
//! from the parameter-uncertainty domain, so the two streams are independent even when both
//! follow one scenario seed.

use std::f64::consts::TAU;

use rand::Rng;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{PlantError, finite, invalid, positive};
use crate::uncertainty::{DOMAIN_NOISE, agent_rng};

/// Largest number of sinusoids in band-limited noise.
pub const MAX_NOISE_COMPONENTS: usize = 4096;

fn default_components() -> usize {
    32
}

/// A disturbance model, as written in a scenario file (`{"kind": "sinusoid", ...}`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceSpec {
    /// `d(t) = 0`.
    #[default]
    Zero,
    /// `d(t) = value`.
    Constant {
        /// The constant (input units, mrad for the X-Cell 50).
        value: f64,
    },
    /// `d(t) = amplitude sin(2π frequency_hz t + phase)`.
    Sinusoid {
        /// Amplitude (>= 0).
        amplitude: f64,
        /// Frequency in Hz (> 0).
        frequency_hz: f64,
        /// Phase in rad.
        #[serde(default)]
        phase: f64,
    },
    /// Seeded band-limited noise: `components` sinusoids, one drawn uniformly in each of
    /// `components` equal sub-bands of `(0, cutoff_hz]`, with uniform random phases and
    /// equal amplitudes `amplitude / components`, so `|d(t)| <= amplitude` for every t and
    /// no energy lies above `cutoff_hz`. RMS ≈ `amplitude / sqrt(2 components)`.
    BandLimitedNoise {
        /// Bound on |d(t)| (>= 0).
        amplitude: f64,
        /// Highest frequency in Hz (> 0).
        cutoff_hz: f64,
        /// Number of sinusoids, 1..=4096 (default 32).
        #[serde(default = "default_components")]
        components: usize,
        /// Base seed; each agent's noise is drawn from it and the agent id. Absent or null: the
        /// scenario `seed`, so that a sweep over `seed` draws new disturbances.
        #[serde(default)]
        seed: Option<u64>,
    },
}

impl DisturbanceSpec {
    /// Check the fields of the variant; errors name the field.
    pub fn validate(&self) -> Result<(), PlantError> {
        let non_negative = |field: &'static str, v: f64| {
            finite(field, v)?;
            if v < 0.0 {
                return Err(invalid(field, format!("must be >= 0 (got {v})")));
            }
            Ok(())
        };
        match *self {
            Self::Zero => Ok(()),
            Self::Constant { value } => finite("value", value).map(|_| ()),
            Self::Sinusoid {
                amplitude,
                frequency_hz,
                phase,
            } => {
                non_negative("amplitude", amplitude)?;
                positive("frequency_hz", frequency_hz)?;
                finite("phase", phase).map(|_| ())
            }
            Self::BandLimitedNoise {
                amplitude,
                cutoff_hz,
                components,
                ..
            } => {
                non_negative("amplitude", amplitude)?;
                positive("cutoff_hz", cutoff_hz)?;
                if !(1..=MAX_NOISE_COMPONENTS).contains(&components) {
                    return Err(invalid(
                        "components",
                        format!("must be in 1..={MAX_NOISE_COMPONENTS} (got {components})"),
                    ));
                }
                Ok(())
            }
        }
    }

    /// This spec with band-limited noise's seed resolved: its own `seed` if it has one, else
    /// `default` (a scenario passes its top-level `seed`). The other kinds are unchanged.
    pub fn with_default_seed(&self, default: u64) -> Self {
        match self {
            Self::BandLimitedNoise {
                amplitude,
                cutoff_hz,
                components,
                seed,
            } => Self::BandLimitedNoise {
                amplitude: *amplitude,
                cutoff_hz: *cutoff_hz,
                components: *components,
                seed: Some(seed.unwrap_or(default)),
            },
            other => other.clone(),
        }
    }

    /// Validate and build the disturbance of `agent` (noise differs per agent; the other
    /// kinds are the same for every agent). Noise with no seed (not resolved by
    /// [`DisturbanceSpec::with_default_seed`]) draws from seed 0.
    pub fn for_agent(&self, agent: usize) -> Result<Disturbance, PlantError> {
        self.validate()?;
        let (offset, terms) = match *self {
            Self::Zero => (0.0, Vec::new()),
            Self::Constant { value } => (value, Vec::new()),
            Self::Sinusoid {
                amplitude,
                frequency_hz,
                phase,
            } => (
                0.0,
                vec![Term {
                    amplitude,
                    omega: TAU * frequency_hz,
                    phase,
                }],
            ),
            Self::BandLimitedNoise {
                amplitude,
                cutoff_hz,
                components,
                seed,
            } => {
                let mut rng = agent_rng(seed.unwrap_or(0), DOMAIN_NOISE, agent as u64);
                let m = components as f64;
                let terms = (0..components)
                    .map(|k| {
                        // Uniform in the k-th sub-band ((k + 0) / m, (k + 1) / m] * cutoff.
                        let frac = (k as f64 + 1.0 - rng.random::<f64>()) / m;
                        Term {
                            amplitude: amplitude / m,
                            omega: TAU * cutoff_hz * frac,
                            phase: TAU * rng.random::<f64>(),
                        }
                    })
                    .collect();
                (0.0, terms)
            }
        };
        Ok(Disturbance { offset, terms })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    amplitude: f64,
    omega: f64,
    phase: f64,
}

/// One agent's input disturbance `d(t) = offset + Σ_k A_k sin(ω_k t + φ_k)`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Disturbance {
    offset: f64,
    terms: Vec<Term>,
}

impl Disturbance {
    /// `d(t) = 0`.
    pub fn zero() -> Self {
        Self::default()
    }

    /// `d(t)`. Allocation-free; cost linear in the number of components.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.offset
            + self
                .terms
                .iter()
                .map(|k| k.amplitude * (k.omega * t + k.phase).sin())
                .sum::<f64>()
    }

    /// A bound on `|d(t)|` over all t: `|offset| + Σ_k |A_k|`.
    pub fn bound(&self) -> f64 {
        self.offset.abs() + self.terms.iter().map(|k| k.amplitude.abs()).sum::<f64>()
    }

    /// Highest angular frequency present (rad/s); 0 for a constant.
    pub fn max_angular_frequency(&self) -> f64 {
        self.terms.iter().fold(0.0, |m, k| m.max(k.omega))
    }

    /// Whether d is identically zero.
    pub fn is_zero(&self) -> bool {
        self.offset == 0.0 && self.terms.iter().all(|k| k.amplitude == 0.0)
    }
}
