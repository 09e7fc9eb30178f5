//! The crate's one error type.

/// Everything that can go wrong when building or using an approximator.
///
/// Construction validates every user value and reports the offending field by name (the
/// caller prefixes its own path, e.g. `controller.nn.width`). Evaluation never fails except for
/// optional capabilities an implementation does not offer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NnError {
    /// A parameter is out of range, non-finite or of the wrong length.
    #[error("invalid `{field}`: {reason}")]
    InvalidParam {
        /// The field, as named in [`crate::RbfSpec`] (nested fields as `layout.levels`).
        field: &'static str,
        /// What is wrong with it, with the offending value.
        reason: String,
    },
    /// [`crate::Approximator::basis_with_gradient`] is not implemented by this approximator.
    #[error("this approximator does not provide the gradient of its basis")]
    GradientUnsupported,
}

impl NnError {
    /// Shorthand for [`NnError::InvalidParam`].
    pub(crate) fn invalid(field: &'static str, reason: impl Into<String>) -> Self {
        NnError::InvalidParam {
            field,
            reason: reason.into(),
        }
    }
}
