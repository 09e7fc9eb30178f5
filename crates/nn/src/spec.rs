//! The serialisable description of an RBF network, validated into [`RbfNetwork`].

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::{CentreLayout, NnError, RbfNetwork};

/// What a scenario file says about the network. Validate it with [`RbfSpec::validate`].
///
/// The paper scenario (ten inputs `Z = (x, η, z̄, y_r^(4))`, 40 Halton centres, `w = 2`):
///
/// ```
/// use synctrack_nn::{Approximator, RbfSpec};
///
/// let spec: RbfSpec = serde_json::from_str(r#"{
///     "inputs": 10,
///     "nodes": 40,
///     "layout": { "kind": "halton" },
///     "width": 2.0,
///     "offset": [5.5, 0, 0, 0, 95.3567, 0, 0, 0, 0, 0],
///     "scale": [1, 1, 10, 100, 1, 0.2, 1, 10, 100, 1000]
/// }"#).unwrap();
/// let nn = spec.validate().unwrap();
/// assert_eq!((nn.input_dim(), nn.num_basis()), (10, 40));
///
/// // Errors name the field.
/// let bad = RbfSpec { width: -1.0, ..spec };
/// assert!(bad.validate().unwrap_err().to_string().contains("`width`"));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RbfSpec {
    /// Input dimension n.
    pub inputs: usize,
    /// Number of centres l: required by the `halton` and `uniform` layouts; for `lattice` and
    /// `explicit`, optional and checked against the count they produce.
    #[serde(default)]
    pub nodes: Option<usize>,
    /// Where the centres go (normalised coordinates).
    pub layout: CentreLayout,
    /// Gaussian width w > 0 (normalised units).
    pub width: f64,
    /// Per-input offsets (length n, default all 0): `Ẑ_d = (Z_d − offset_d) / scale_d`.
    #[serde(default)]
    pub offset: Option<Vec<f64>>,
    /// Per-input scales (length n, each > 0, default all 1).
    #[serde(default)]
    pub scale: Option<Vec<f64>>,
}

impl RbfSpec {
    /// Check every field and build the network. Errors name the field (`width`, `scale`,
    /// `layout.levels`, …); the caller adds its own path prefix.
    pub fn validate(&self) -> Result<RbfNetwork, NnError> {
        if self.inputs == 0 {
            return Err(NnError::invalid("inputs", "must be at least 1"));
        }
        let (_, centres) = self.layout.generate(self.inputs, self.nodes)?;
        let offset = self
            .offset
            .clone()
            .unwrap_or_else(|| vec![0.0; self.inputs]);
        let scale = self.scale.clone().unwrap_or_else(|| vec![1.0; self.inputs]);
        RbfNetwork::new(self.inputs, centres, self.width, offset, scale)
    }
}

impl TryFrom<&RbfSpec> for RbfNetwork {
    type Error = NnError;
    fn try_from(spec: &RbfSpec) -> Result<Self, NnError> {
        spec.validate()
    }
}
