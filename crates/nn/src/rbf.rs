//! The Gaussian RBF network with per-input normalisation.

use crate::fastexp::exp_nonpos;
use crate::{Approximator, NnError};

/// A Gaussian radial-basis-function network
/// `ψ_k(Z) = exp(−|Ẑ − c_k|² / w²)`, `Ẑ_d = (Z_d − offset_d) / scale_d`, `k = 1..l`.
///
/// Built from a validated [`crate::RbfSpec`] or directly with [`RbfNetwork::new`]; immutable
/// afterwards, `Send + Sync`, meant to be shared by all agents in an `Arc`.
///
/// # Memory layout of the hot path
/// The centres are kept twice: row-major `l × n` in normalised units (for inspection,
/// [`RbfNetwork::centre`]) and, for evaluation, transposed and pre-divided by `w`
/// (`n` contiguous rows of `l`). [`Approximator::basis`] then runs, for each input `d`,
/// one straight loop over all centres, `acc_k += (ẑ_d − c_kd / w)²` with
/// `ẑ_d = (Z_d − offset_d) / (scale_d w)` computed once, and finishes with a vectorised
/// `exp(−acc_k)`. No allocation, no branches in the inner loops.
#[derive(Debug, Clone, PartialEq)]
pub struct RbfNetwork {
    inputs: usize,
    nodes: usize,
    width: f64,
    offset: Vec<f64>,
    scale: Vec<f64>,
    /// Row-major `l × n`, normalised units.
    centres: Vec<f64>,
    /// `n × l`: `centres_t[d * l + k] = centres[k * n + d] / width`.
    centres_t: Vec<f64>,
    /// `1 / (scale_d · width)`.
    gain: Vec<f64>,
}

impl RbfNetwork {
    /// Build a network from row-major centres (`centres.len() = l · inputs`, normalised
    /// units), the width `w > 0` and the per-input `offset` and `scale > 0` (length `inputs`).
    /// Every value is checked; errors name the field.
    pub fn new(
        inputs: usize,
        centres: Vec<f64>,
        width: f64,
        offset: Vec<f64>,
        scale: Vec<f64>,
    ) -> Result<Self, NnError> {
        if inputs == 0 {
            return Err(NnError::invalid("inputs", "must be at least 1"));
        }
        if centres.is_empty() || !centres.len().is_multiple_of(inputs) {
            return Err(NnError::invalid(
                "centres",
                format!(
                    "{} values is not a positive multiple of {inputs} inputs",
                    centres.len()
                ),
            ));
        }
        if let Some(i) = centres.iter().position(|c| !c.is_finite()) {
            return Err(NnError::invalid(
                "centres",
                format!("centre {}, input {} is not finite", i / inputs, i % inputs),
            ));
        }
        if !(width.is_finite() && width > 0.0) {
            return Err(NnError::invalid(
                "width",
                format!("must be positive and finite, got {width}"),
            ));
        }
        check_vector("offset", &offset, inputs, |v| v.is_finite(), "finite")?;
        check_vector(
            "scale",
            &scale,
            inputs,
            |v| v.is_finite() && v > 0.0,
            "positive and finite",
        )?;
        let nodes = centres.len() / inputs;
        let gain: Vec<f64> = scale.iter().map(|s| 1.0 / (s * width)).collect();
        if let Some(d) = gain.iter().position(|g| !g.is_finite()) {
            return Err(NnError::invalid(
                "scale",
                format!("entry {d} ({}) times the width underflows", scale[d]),
            ));
        }
        let mut centres_t = vec![0.0; centres.len()];
        for (k, row) in centres.chunks_exact(inputs).enumerate() {
            for (d, &c) in row.iter().enumerate() {
                centres_t[d * nodes + k] = c / width;
            }
        }
        Ok(Self {
            inputs,
            nodes,
            width,
            offset,
            scale,
            centres,
            centres_t,
            gain,
        })
    }

    /// Width w.
    pub fn width(&self) -> f64 {
        self.width
    }
    /// Per-input offsets.
    pub fn offset(&self) -> &[f64] {
        &self.offset
    }
    /// Per-input scales.
    pub fn scale(&self) -> &[f64] {
        &self.scale
    }
    /// All centres, row-major `l × n`, in normalised units.
    pub fn centres(&self) -> &[f64] {
        &self.centres
    }
    /// Centre `k` (0-based) in normalised units, or `None` if `k ≥ l`.
    pub fn centre(&self, k: usize) -> Option<&[f64]> {
        self.centres.get(k * self.inputs..(k + 1) * self.inputs)
    }

    /// The squared normalised distances `acc_k = |Ẑ − c_k|² / w²` into `psi`.
    #[inline(always)]
    fn distances(&self, z: &[f64], psi: &mut [f64]) {
        debug_assert_eq!(z.len(), self.inputs, "z has the wrong length");
        debug_assert_eq!(psi.len(), self.nodes, "psi has the wrong length");
        let l = self.nodes;
        let len = l.min(psi.len());
        let psi = &mut psi[..len];
        let mut rows = self
            .centres_t
            .chunks_exact(l)
            .zip(z)
            .zip(&self.offset)
            .zip(&self.gain);
        // The first input initialises the sums (saves a pass that zeroes them).
        match rows.next() {
            Some((((row, &zd), &o), &g)) => {
                let zh = (zd - o) * g;
                for (acc, &c) in psi.iter_mut().zip(row) {
                    let e = zh - c;
                    *acc = e * e;
                }
            }
            None => psi.fill(0.0),
        }
        for (((row, &zd), &o), &g) in rows {
            let zh = (zd - o) * g;
            for (acc, &c) in psi.iter_mut().zip(row) {
                let e = zh - c;
                *acc += e * e;
            }
        }
    }
}

impl RbfNetwork {
    /// The basis with whatever instruction set the build targets (SSE2 on plain x86-64).
    #[inline(always)]
    fn basis_portable(&self, z: &[f64], psi: &mut [f64]) {
        self.distances(z, psi);
        for p in psi.iter_mut() {
            *p = exp_nonpos(-*p);
        }
    }

    /// The same code compiled for AVX2 (four f64 lanes instead of two), chosen at run time
    /// by [`Approximator::basis`], so a portable binary still uses the wide registers. Rust
    /// never contracts `a * b + c` into a fused multiply-add, so the results are
    /// bit-identical to [`Self::basis_portable`] (tested).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn basis_avx2(&self, z: &[f64], psi: &mut [f64]) {
        self.basis_portable(z, psi);
    }

    /// The portable path, for the test that it agrees with the dispatched one.
    #[doc(hidden)]
    pub fn basis_without_dispatch(&self, z: &[f64], psi: &mut [f64]) {
        self.basis_portable(z, psi);
    }
}

fn check_vector(
    field: &'static str,
    v: &[f64],
    inputs: usize,
    ok: impl Fn(f64) -> bool,
    must: &str,
) -> Result<(), NnError> {
    if v.len() != inputs {
        return Err(NnError::invalid(
            field,
            format!("has {} entries, expected {inputs}", v.len()),
        ));
    }
    if let Some(d) = v.iter().position(|&x| !ok(x)) {
        return Err(NnError::invalid(
            field,
            format!("entry {d} is {}, must be {must}", v[d]),
        ));
    }
    Ok(())
}

impl Approximator for RbfNetwork {
    fn input_dim(&self) -> usize {
        self.inputs
    }

    fn num_basis(&self) -> usize {
        self.nodes
    }

    #[inline]
    fn basis(&self, z: &[f64], psi: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `basis_avx2` only requires the AVX2 instruction set, detected just now
            // on this CPU (the detection is cached after the first call).
            #[allow(unsafe_code)]
            unsafe {
                self.basis_avx2(z, psi)
            };
            return;
        }
        self.basis_portable(z, psi);
    }

    /// `grad[k * n + d] = ∂ψ_k/∂Z_d = −2 ψ_k (Ẑ_d − c_kd) / (w² scale_d)`.
    fn basis_with_gradient(
        &self,
        z: &[f64],
        psi: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), NnError> {
        let (n, l) = (self.inputs, self.nodes);
        if z.len() != n || psi.len() != l || grad.len() != l * n {
            return Err(NnError::invalid(
                "grad",
                format!(
                    "buffers have lengths z {}, psi {}, grad {}; expected {n}, {l}, {}",
                    z.len(),
                    psi.len(),
                    grad.len(),
                    l * n
                ),
            ));
        }
        self.basis(z, psi);
        for (d, row) in self.centres_t.chunks_exact(l).enumerate() {
            let g = self.gain[d];
            let zh = (z[d] - self.offset[d]) * g;
            for (k, (&p, &c)) in psi.iter().zip(row).enumerate() {
                grad[k * n + d] = -2.0 * p * (zh - c) * g;
            }
        }
        Ok(())
    }

    fn has_gradient(&self) -> bool {
        true
    }
}
