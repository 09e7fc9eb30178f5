//! Per-agent parameter uncertainty for heterogeneous fleets.
//!
//! Each agent draws its own multiplicative factors `1 + δ`, `δ ~ U[-bound, bound]`, from a
//! ChaCha12 stream seeded by `(seed, agent id)`: the same spec gives every agent the same
//! factors on every platform and run, and different agents different ones.
//!
//! A spec without its own `seed` follows the scenario's: the simulator resolves it with
//! [`UncertaintySpec::with_default_seed`] before any plant builder sees the section. An
//! unresolved spec used directly draws from seed 0.
//!
//! The key is `(seed, domain, agent id)`, and parameter perturbations and band-limited
//! disturbance noise have distinct domains, so when both follow one scenario seed their
//! streams are still independent.
//!
//! For the X-Cell 50 ([`XCell50::perturbed`]) the perturbed constants are `a0 … a14` and
//! `K1`, each with its own δ (16 draws, in that order). The rotor-speed target and the
//! envelope are not perturbed. The throttle term `a_th`, the hover pitch and the trim input
//! are **re-derived** from the perturbed constants at the same target rotor speed: each
//! airframe's throttle is trimmed so that it hovers at the nominal rotor speed, with its
//! own pitch and input.

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{PlantError, invalid};
use crate::xcell::XCell50;

/// Stream domain of parameter perturbations (keeps them independent of disturbance noise).
const DOMAIN_PARAMS: u64 = 0x5041_5241_4d53; // "PARAMS"
/// Stream domain of band-limited disturbance noise.
pub(crate) const DOMAIN_NOISE: u64 = 0x004e_4f49_5345; // "NOISE"

/// A generator for `(seed, domain, agent)`: the three words fill the ChaCha key.
pub(crate) fn agent_rng(seed: u64, domain: u64, agent: u64) -> ChaCha12Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&domain.to_le_bytes());
    key[16..24].copy_from_slice(&agent.to_le_bytes());
    ChaCha12Rng::from_seed(key)
}

/// Multiplicative parameter uncertainty: every perturbed constant is scaled by `1 + δ`
/// with `δ` uniform in `[-bound, bound]`, drawn per agent from `seed`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Largest relative perturbation, in `[0, 1)` (0.1 means ±10 %).
    pub bound: f64,
    /// Base seed; each agent's stream is derived from it and the agent id. Absent or null: the
    /// scenario `seed`, so that a sweep over `seed` draws new airframes.
    #[serde(default)]
    pub seed: Option<u64>,
}

impl UncertaintySpec {
    /// Check `0 <= bound < 1` (so no constant changes sign).
    pub fn validate(&self) -> Result<(), PlantError> {
        if !(self.bound.is_finite() && (0.0..1.0).contains(&self.bound)) {
            return Err(invalid(
                "bound",
                format!("must be in [0, 1) (got {})", self.bound),
            ));
        }
        Ok(())
    }

    /// This spec with its seed resolved: its own `seed` if it has one, else `default` (a
    /// scenario passes its top-level `seed`).
    pub fn with_default_seed(&self, default: u64) -> Self {
        Self {
            bound: self.bound,
            seed: Some(self.seed.unwrap_or(default)),
        }
    }

    /// The seed the draws use: `seed`, or 0 when nothing resolved it (see
    /// [`UncertaintySpec::with_default_seed`]).
    pub fn effective_seed(&self) -> u64 {
        self.seed.unwrap_or(0)
    }

    /// The `K` factors `1 + δ_i` of `agent`, in draw order, from
    /// [`UncertaintySpec::effective_seed`].
    pub fn factors<const K: usize>(&self, agent: usize) -> Result<[f64; K], PlantError> {
        self.validate()?;
        let mut rng = agent_rng(self.effective_seed(), DOMAIN_PARAMS, agent as u64);
        let b = self.bound;
        Ok(std::array::from_fn(|_| 1.0 + rng.random_range(-b..=b)))
    }
}

impl XCell50 {
    /// This model with `a0 … a14` and `K1` scaled by `agent`'s factors from `spec`, the
    /// trim re-derived at the same target rotor speed (see the module docs). Errors are
    /// wrapped in [`PlantError::Perturbed`] with the agent id.
    pub fn perturbed(&self, spec: &UncertaintySpec, agent: usize) -> Result<XCell50, PlantError> {
        let f: [f64; 16] = spec.factors(agent)?;
        let mut p = self.params().clone();
        let mut a = p.a();
        for (ai, fi) in a.iter_mut().zip(&f) {
            *ai *= fi;
        }
        p.set_a(a);
        p.k1 *= f[15];
        p.validate().map_err(|e| PlantError::Perturbed {
            agent,
            source: Box::new(e),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_stay_within_the_bound_and_fill_it() {
        let spec = UncertaintySpec {
            bound: 0.1,
            seed: Some(7),
        };
        let mut lo: f64 = 1.0;
        let mut hi: f64 = 1.0;
        for agent in 0..200 {
            for f in spec.factors::<16>(agent).unwrap() {
                assert!((0.9..=1.1).contains(&f), "{f}");
                lo = lo.min(f);
                hi = hi.max(f);
            }
        }
        // 3200 uniform draws: the extremes come within 1 % of the bound.
        assert!(lo < 0.901 && hi > 1.099, "{lo} {hi}");
    }

    #[test]
    fn same_seed_and_agent_give_the_same_factors_and_agents_differ() {
        let spec = UncertaintySpec {
            bound: 0.2,
            seed: Some(42),
        };
        assert_eq!(
            spec.factors::<16>(3).unwrap(),
            spec.factors::<16>(3).unwrap()
        );
        assert_ne!(
            spec.factors::<16>(3).unwrap(),
            spec.factors::<16>(4).unwrap()
        );
        let other = UncertaintySpec {
            bound: 0.2,
            seed: Some(43),
        };
        assert_ne!(
            spec.factors::<16>(3).unwrap(),
            other.factors::<16>(3).unwrap()
        );
    }

    #[test]
    fn an_absent_seed_takes_the_default_and_an_own_seed_is_kept() {
        let absent: UncertaintySpec = serde_json::from_str(r#"{"bound": 0.1}"#).unwrap();
        assert_eq!(absent.seed, None);
        assert_eq!(absent.with_default_seed(9).seed, Some(9));
        assert_eq!(
            absent.with_default_seed(9).factors::<16>(2).unwrap(),
            UncertaintySpec {
                bound: 0.1,
                seed: Some(9),
            }
            .factors::<16>(2)
            .unwrap()
        );
        assert_ne!(
            absent.with_default_seed(9).factors::<16>(2).unwrap(),
            absent.with_default_seed(10).factors::<16>(2).unwrap()
        );
        let own: UncertaintySpec = serde_json::from_str(r#"{"bound": 0.1, "seed": 4}"#).unwrap();
        assert_eq!(own.with_default_seed(9), own);
        // Unresolved, the draws use seed 0 (the plant crate's behaviour before scenarios
        // resolved the default).
        assert_eq!(absent.effective_seed(), 0);
        assert_eq!(
            absent.factors::<16>(2).unwrap(),
            absent.with_default_seed(0).factors::<16>(2).unwrap()
        );
    }

    #[test]
    fn zero_bound_reproduces_the_nominal_model() {
        let nominal = XCell50::nominal().unwrap();
        let same = nominal
            .perturbed(
                &UncertaintySpec {
                    bound: 0.0,
                    seed: Some(1),
                },
                5,
            )
            .unwrap();
        assert_eq!(same, nominal);
    }

    #[test]
    fn bound_of_one_or_more_is_rejected_by_name() {
        let err = UncertaintySpec {
            bound: 1.0,
            seed: Some(0),
        }
        .validate()
        .unwrap_err();
        assert!(matches!(
            err,
            PlantError::InvalidParam { field: "bound", .. }
        ));
    }
}
