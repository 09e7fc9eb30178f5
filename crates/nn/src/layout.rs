//! Where the RBF centres go, in normalised input coordinates `Ẑ`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::NnError;
use crate::halton::{first_primes, radical_inverse};

/// Upper limit on the number of centres a layout may produce (a lattice grows as a product).
pub const MAX_NODES: usize = 1 << 20;
/// Upper limit on `nodes × inputs`, the size of the centre table.
pub const MAX_CENTRE_ENTRIES: usize = 1 << 24;

/// A centre layout, in the normalised coordinates `Ẑ_d = (Z_d − offset_d) / scale_d`.
///
/// In JSON the variant is the `kind` field:
///
/// ```json
/// { "kind": "halton" }
/// { "kind": "lattice", "dims": [0, 2], "levels": [5, 3] }
/// { "kind": "explicit", "centres": [[0.0, 0.5], [1.0, -1.0]] }
/// { "kind": "uniform", "seed": 7 }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CentreLayout {
    /// The Halton layout of the paper scenario: centre `k = start, …, start + l − 1`,
    /// coordinate `d` (0-based) `= 2 H(k, p_d) − 1` with `p_d` the `(d+1)`-th prime, so
    /// the centres lie in `[−1, 1)^n`. No random numbers. Needs `nodes`.
    Halton {
        /// Index of the first centre; the paper starts at 1 (index 0 is the corner `−1`).
        #[serde(default = "default_start")]
        start: u64,
    },
    /// A tensor lattice over the chosen inputs: along input `dims[j]`, `levels[j]` evenly
    /// spaced values in `[−extent, extent]` (one level: 0); every other input is 0. The
    /// centre count is the product of the levels, the last listed input varying fastest.
    Lattice {
        /// The (0-based) inputs the lattice spans, distinct and `< inputs`.
        dims: Vec<usize>,
        /// Number of values along each of `dims` (same length, each ≥ 1).
        levels: Vec<usize>,
        /// Half-width of the lattice in normalised units (default 1).
        #[serde(default = "default_extent")]
        extent: f64,
    },
    /// An explicit list of centres, one row of `inputs` values per centre.
    Explicit {
        /// The centres.
        centres: Vec<Vec<f64>>,
    },
    /// Independent uniform draws in `[−extent, extent)^n` from ChaCha8 seeded with `seed`
    /// (rand_chacha's stream is portable: the same centres on every platform). Needs `nodes`.
    Uniform {
        /// Seed of the generator.
        seed: u64,
        /// Half-width of the box in normalised units (default 1).
        #[serde(default = "default_extent")]
        extent: f64,
    },
}

fn default_start() -> u64 {
    1
}

fn default_extent() -> f64 {
    1.0
}

impl CentreLayout {
    /// The paper's layout: Halton starting at index 1.
    pub fn halton() -> Self {
        CentreLayout::Halton {
            start: default_start(),
        }
    }

    /// Generate the centres for `inputs` inputs: returns `(l, centres)` with `centres` row-major
    /// `l × inputs` (row `k` is centre `k`). `nodes` is required by `halton` and `uniform` and,
    /// when given for `lattice` or `explicit`, must match the count they produce.
    pub fn generate(
        &self,
        inputs: usize,
        nodes: Option<usize>,
    ) -> Result<(usize, Vec<f64>), NnError> {
        if inputs == 0 {
            return Err(NnError::invalid("inputs", "must be at least 1"));
        }
        let (l, centres) = match self {
            CentreLayout::Halton { start } => {
                let l = required_nodes(nodes, "halton")?;
                check_size(l, inputs)?;
                if u64::try_from(l)
                    .ok()
                    .and_then(|l| start.checked_add(l))
                    .is_none()
                {
                    return Err(NnError::invalid(
                        "layout.start",
                        "start + nodes overflows u64",
                    ));
                }
                let primes = first_primes(inputs);
                let mut c = Vec::with_capacity(l * inputs);
                for k in 0..l as u64 {
                    for &p in &primes {
                        c.push(2.0 * radical_inverse(start + k, p)? - 1.0);
                    }
                }
                (l, c)
            }
            CentreLayout::Lattice {
                dims,
                levels,
                extent,
            } => lattice(inputs, dims, levels, *extent)?,
            CentreLayout::Explicit { centres } => {
                let l = centres.len();
                if l == 0 {
                    return Err(NnError::invalid("layout.centres", "the list is empty"));
                }
                check_size(l, inputs)?;
                let mut c = Vec::with_capacity(l * inputs);
                for (k, row) in centres.iter().enumerate() {
                    if row.len() != inputs {
                        return Err(NnError::invalid(
                            "layout.centres",
                            format!("centre {k} has {} values, expected {inputs}", row.len()),
                        ));
                    }
                    if let Some(d) = row.iter().position(|v| !v.is_finite()) {
                        return Err(NnError::invalid(
                            "layout.centres",
                            format!("centre {k}, input {d} is not finite ({})", row[d]),
                        ));
                    }
                    c.extend_from_slice(row);
                }
                (l, c)
            }
            CentreLayout::Uniform { seed, extent } => {
                let l = required_nodes(nodes, "uniform")?;
                check_extent(*extent)?;
                check_size(l, inputs)?;
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                let c = (0..l * inputs)
                    .map(|_| extent * (2.0 * rng.random::<f64>() - 1.0))
                    .collect();
                (l, c)
            }
        };
        if let Some(n) = nodes
            && n != l
        {
            return Err(NnError::invalid(
                "nodes",
                format!("is {n} but the layout produces {l} centres"),
            ));
        }
        Ok((l, centres))
    }
}

fn required_nodes(nodes: Option<usize>, kind: &str) -> Result<usize, NnError> {
    match nodes {
        Some(0) => Err(NnError::invalid("nodes", "must be at least 1")),
        Some(n) => Ok(n),
        None => Err(NnError::invalid(
            "nodes",
            format!("is required by the `{kind}` layout"),
        )),
    }
}

fn check_size(l: usize, inputs: usize) -> Result<(), NnError> {
    if l > MAX_NODES || l.saturating_mul(inputs) > MAX_CENTRE_ENTRIES {
        return Err(NnError::invalid(
            "nodes",
            format!(
                "{l} centres × {inputs} inputs exceeds the limits ({MAX_NODES} centres, \
                 {MAX_CENTRE_ENTRIES} entries)"
            ),
        ));
    }
    Ok(())
}

fn check_extent(extent: f64) -> Result<(), NnError> {
    if !(extent.is_finite() && extent > 0.0) {
        return Err(NnError::invalid(
            "layout.extent",
            format!("must be positive and finite, got {extent}"),
        ));
    }
    Ok(())
}

fn lattice(
    inputs: usize,
    dims: &[usize],
    levels: &[usize],
    extent: f64,
) -> Result<(usize, Vec<f64>), NnError> {
    check_extent(extent)?;
    if dims.is_empty() {
        return Err(NnError::invalid("layout.dims", "the list is empty"));
    }
    if dims.len() != levels.len() {
        return Err(NnError::invalid(
            "layout.levels",
            format!("has {} entries but `dims` has {}", levels.len(), dims.len()),
        ));
    }
    for (j, &d) in dims.iter().enumerate() {
        if d >= inputs {
            return Err(NnError::invalid(
                "layout.dims",
                format!("input {d} is not < {inputs}"),
            ));
        }
        if dims[..j].contains(&d) {
            return Err(NnError::invalid(
                "layout.dims",
                format!("input {d} is listed twice"),
            ));
        }
    }
    if let Some(j) = levels.iter().position(|&m| m == 0) {
        return Err(NnError::invalid(
            "layout.levels",
            format!("entry {j} is 0, must be ≥ 1"),
        ));
    }
    let l = levels
        .iter()
        .try_fold(1usize, |acc, &m| acc.checked_mul(m))
        .filter(|&l| l <= MAX_NODES)
        .ok_or_else(|| {
            NnError::invalid(
                "layout.levels",
                format!("the product exceeds {MAX_NODES} centres"),
            )
        })?;
    check_size(l, inputs)?;
    let mut c = vec![0.0; l * inputs];
    let mut digit = vec![0usize; dims.len()];
    for row in c.chunks_exact_mut(inputs) {
        for ((&d, &m), &j) in dims.iter().zip(levels).zip(&digit) {
            row[d] = if m == 1 {
                0.0
            } else {
                extent * (2.0 * j as f64 / (m - 1) as f64 - 1.0)
            };
        }
        // Odometer increment, last listed input fastest.
        for (j, &m) in digit.iter_mut().zip(levels).rev() {
            *j += 1;
            if *j < m {
                break;
            }
            *j = 0;
        }
    }
    Ok((l, c))
}
