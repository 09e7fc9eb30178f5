//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong when building or checking a plant.
///
/// Validation errors name the offending field by its serde name (`"k1"`,
/// `"envelope.pitch_min"`, `"amplitude"`), so a scenario loader can prefix the JSON path of
/// the struct it deserialised (`"followers[2].plant"`) and print a complete location.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlantError {
    /// A parameter is out of its valid range.
    #[error("invalid parameter `{field}`: {reason}")]
    InvalidParam {
        /// Serde path of the field inside the struct that was validated.
        field: &'static str,
        /// What is wrong and what was found.
        reason: String,
    },
    /// A slice handed to a constructor or a check has the wrong length.
    #[error("{what}: expected length {expected}, got {found}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// The automatic normal form found no input gain `L_g L_f^(k) h` different from zero
    /// for `k < max_checked`: the relative degree is not defined at that state (or exceeds
    /// what the nested dual numbers support).
    #[error(
        "no relative degree up to {max_checked} at state {state:?}: L_g L_f^k h = 0 for every k checked"
    )]
    RelativeDegreeNotFound {
        /// Largest relative degree that was tried.
        max_checked: usize,
        /// The state where the search failed.
        state: Vec<f64>,
    },
    /// The relative degree differs between two states, so it is not well defined on the
    /// sampled region.
    #[error(
        "relative degree is {expected} at the reference state but {found} at sample {sample} ({state:?})"
    )]
    RelativeDegreeMismatch {
        /// Relative degree at the reference state.
        expected: usize,
        /// Relative degree at the sample.
        found: usize,
        /// Index of the sample.
        sample: usize,
        /// The sample state.
        state: Vec<f64>,
    },
    /// The high-frequency gain g(x) changes sign between two states, so there is no single
    /// control direction.
    #[error(
        "the sign of g(x) at sample {sample} ({state:?}) differs from the reference state's ({reference_sign})"
    )]
    ControlDirectionChanges {
        /// Sign of g at the reference state.
        reference_sign: f64,
        /// Index of the sample.
        sample: usize,
        /// The sample state.
        state: Vec<f64>,
    },
    /// A perturbed agent's parameters failed validation.
    #[error("agent {agent} with perturbed parameters: {source}")]
    Perturbed {
        /// Agent id the perturbation was drawn for.
        agent: usize,
        /// Why the perturbed parameters are invalid.
        source: Box<PlantError>,
    },
}

/// Check that `value` is finite, naming `field` otherwise.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, PlantError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlantError::InvalidParam {
            field,
            reason: format!("must be finite (got {value})"),
        })
    }
}

/// Check that `value` is finite and strictly positive, naming `field` otherwise.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, PlantError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(PlantError::InvalidParam {
            field,
            reason: format!("must be > 0 (got {value})"),
        })
    }
}

/// Build an [`PlantError::InvalidParam`].
pub(crate) fn invalid(field: &'static str, reason: impl Into<String>) -> PlantError {
    PlantError::InvalidParam {
        field,
        reason: reason.into(),
    }
}
