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
/// The centres are kept three times: row-major `l × n` in normalised units (for inspection,
/// [`RbfNetwork::centre`]); transposed, divided by `w` and shifted by their mean `m`
/// (`n` contiguous rows of `l`, `c'_kd = c_kd / w − m_d`), for the row-by-row loop that
/// networks of more than 64 inputs take and the tests use as the reference; and the same in
/// blocks of 8 centres (`centres_c`), for the hot path.
///
/// # The exponent
/// Every path forms `−|Ẑ − c_k|²/w²` in the expanded form
/// `(−|ẑ'|² − |c'_k|²) + Σ_d 2ẑ'_d c'_kd`, with `ẑ'_d = (Z_d − offset_d)/(scale_d w) − m_d`
/// and `|c'_k|²` computed once at construction: one fused multiply-add per input and centre
/// (`f64::mul_add`, inputs in order), where the subtraction form needs a subtraction and a
/// fused multiply-add. Its rounding error is a few `ε (|ẑ'|² + |c'_k|²)` instead of a few
/// `ε |ẑ − c_k|²`; the shift by the mean keeps `|c'_k|²` as small as the spread of the
/// centres allows (tested against the closed form, also for centres far from the origin).
/// Then a vectorised `exp` (two ulps, branch-free) and, for [`Approximator::basis_dot`], the
/// block's share of θᵀψ and ‖θ‖², in the same pass. With AVX2 and FMA this runs in
/// intrinsics, chosen at run time; every path forms the same sums in the same order, so every
/// path is bit-identical (tested).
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
    /// The same as `centres_t`, in blocks of [`LANES`] centres: block `q` holds, for each
    /// input `d`, the [`LANES`] values `c_kd / w − m_d` of centres `k = q·LANES ..`, the last
    /// block padded with zeros (padded lanes are computed and dropped).
    centres_c: Vec<f64>,
    /// `m_d`: the mean over the centres of `c_kd / w`. The hot path works in coordinates
    /// shifted by it, so that the expanded distance below loses little to cancellation
    /// wherever the centres sit.
    shift: Vec<f64>,
    /// `−|c'_k|²` of the shifted centres `c'_k = c_k / w − m`, one per centre, padded with
    /// zeros to whole blocks of [`LANES`].
    neg_norm: Vec<f64>,
    /// Whether this CPU has AVX2 and FMA, detected when the network was built: the basis
    /// methods' dispatch reads it instead of the standard library's detection at every call
    /// (two cached atomics and their tests: 8 instructions per agent-step of the paper
    /// scenario, docs/performance.md).
    avx2_fma: bool,
}

/// Whether this CPU has AVX2 and FMA (run-time detection).
fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Centres per block of the basis kernel: two AVX2 registers of accumulators, which stay in
/// registers over the loop on the inputs.
const LANES: usize = 8;
#[cfg(target_arch = "x86_64")]
const _: () = assert!(LANES == crate::avx2::LANES);

/// Inputs up to this many take the blocked kernel (the ẑ of one evaluation sit in a stack
/// array); wider networks take the row-by-row loop.
pub(crate) const MAX_BLOCKED_INPUTS: usize = 64;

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
        let mut shift = vec![0.0; inputs];
        for row in centres.chunks_exact(inputs) {
            for (m, &c) in shift.iter_mut().zip(row) {
                *m += c / width;
            }
        }
        for m in &mut shift {
            *m /= nodes as f64;
        }
        let blocks = nodes.div_ceil(LANES);
        let mut centres_t = vec![0.0; centres.len()];
        let mut centres_c = vec![0.0; blocks * inputs * LANES];
        let mut neg_norm = vec![0.0; blocks * LANES];
        for (k, row) in centres.chunks_exact(inputs).enumerate() {
            let (q, lane) = (k / LANES, k % LANES);
            let mut norm = 0.0f64;
            for (d, (&c, &m)) in row.iter().zip(&shift).enumerate() {
                let cs = c / width - m;
                centres_t[d * nodes + k] = cs;
                centres_c[(q * inputs + d) * LANES + lane] = cs;
                norm = cs.mul_add(cs, norm);
            }
            neg_norm[k] = -norm;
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
            centres_c,
            shift,
            neg_norm,
            avx2_fma: has_avx2_fma(),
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

    /// The normalised input shifted to the centres' mean, `ẑ'_d = (Z_d − offset_d)/(scale_d w)
    /// − m_d`, as the hot path forms it, and the running sum of its squares.
    #[inline(always)]
    fn shifted(&self, z: &[f64], d: usize, sum: f64) -> (f64, f64) {
        let zh = (z[d] - self.offset[d]) * self.gain[d] - self.shift[d];
        (zh, zh.mul_add(zh, sum))
    }

    /// The exponents `−|Ẑ − c_k|² / w²` into `psi`, in the expanded form every path uses:
    /// `−|ẑ' − c'_k|² = (−|ẑ'|² − |c'_k|²) + Σ_d 2ẑ'_d c'_kd` (the sum by fused
    /// multiply-adds, inputs in order), in coordinates shifted by the centres' mean `m`.
    #[inline(always)]
    fn exponents(&self, z: &[f64], psi: &mut [f64]) {
        debug_assert_eq!(z.len(), self.inputs, "z has the wrong length");
        debug_assert_eq!(psi.len(), self.nodes, "psi has the wrong length");
        let l = self.nodes;
        let len = l.min(psi.len());
        let psi = &mut psi[..len];
        let mut sum = 0.0;
        for d in 0..self.inputs {
            sum = self.shifted(z, d, sum).1;
        }
        for (acc, &nc) in psi.iter_mut().zip(&self.neg_norm) {
            *acc = -sum + nc;
        }
        for (d, row) in self.centres_t.chunks_exact(l).enumerate() {
            let u = 2.0 * self.shifted(z, d, 0.0).0;
            for (acc, &c) in psi.iter_mut().zip(row) {
                *acc = u.mul_add(c, *acc);
            }
        }
    }
}

impl RbfNetwork {
    /// The basis with whatever instruction set the build targets (SSE2 on plain x86-64).
    #[inline(always)]
    fn basis_portable(&self, z: &[f64], psi: &mut [f64]) {
        if self.inputs <= MAX_BLOCKED_INPUTS {
            self.blocked::<false>(z, &[], psi);
            return;
        }
        self.exponents(z, psi);
        for p in psi.iter_mut() {
            *p = exp_nonpos(*p);
        }
    }

    /// The basis and `(θᵀψ, ‖θ‖²)` in one pass, portable instruction set.
    #[inline(always)]
    fn basis_dot_portable(&self, theta: &[f64], z: &[f64], psi: &mut [f64]) -> (f64, f64) {
        if self.inputs <= MAX_BLOCKED_INPUTS && theta.len() == self.nodes {
            return self.blocked::<true>(z, theta, psi);
        }
        self.basis_portable(z, psi);
        crate::dot_and_norm2(theta, psi)
    }

    /// The blocked kernel: for each block of [`LANES`] centres, the exponents accumulate in
    /// [`LANES`] locals over the inputs (no iterator adaptors, no stores in the inner loop),
    /// then `exp`, then (with `DOT`) the block's share of θᵀψ and ‖θ‖².
    ///
    /// Every sum is formed in the order of the row-by-row loop ([`Self::exponents`]: inputs
    /// `0..n` in turn) and of [`crate::dot_and_norm2`] (four partial sums, `k mod 4`, the
    /// tail after), so the results are bit-identical to those (tested).
    #[inline(always)]
    fn blocked<const DOT: bool>(&self, z: &[f64], theta: &[f64], psi: &mut [f64]) -> (f64, f64) {
        let (n, l) = (self.inputs, self.nodes);
        assert!(z.len() == n && psi.len() == l && n <= MAX_BLOCKED_INPUTS);
        let mut u_buf = [0.0f64; MAX_BLOCKED_INPUTS];
        let u = &mut u_buf[..n];
        let mut sum = 0.0;
        for d in 0..n {
            let (zh, s) = self.shifted(z, d, sum);
            u[d] = 2.0 * zh;
            sum = s;
        }
        let neg = -sum;
        let mut dot = [0.0f64; 4];
        let mut nrm = [0.0f64; 4];
        let blocks = self.centres_c.chunks_exact(n * LANES);
        for (q, (block, nc)) in blocks.zip(self.neg_norm.chunks_exact(LANES)).enumerate() {
            let mut acc = [0.0f64; LANES];
            for j in 0..LANES {
                acc[j] = neg + nc[j];
            }
            for (&ud, row) in u.iter().zip(block.chunks_exact(LANES)) {
                let row: &[f64; LANES] = row.try_into().unwrap();
                for j in 0..LANES {
                    acc[j] = ud.mul_add(row[j], acc[j]);
                }
            }
            let mut p = [0.0f64; LANES];
            for j in 0..LANES {
                p[j] = exp_nonpos(acc[j]);
            }
            let base = q * LANES;
            if base + LANES <= l {
                let out: &mut [f64; LANES] = (&mut psi[base..base + LANES]).try_into().unwrap();
                *out = p;
                if DOT {
                    let t: &[f64; LANES] = theta[base..base + LANES].try_into().unwrap();
                    for g in 0..LANES / 4 {
                        for j in 0..4 {
                            let (tj, pj) = (t[4 * g + j], p[4 * g + j]);
                            dot[j] += tj * pj;
                            nrm[j] += tj * tj;
                        }
                    }
                }
            } else {
                let valid = l - base;
                psi[base..].copy_from_slice(&p[..valid]);
                if DOT {
                    let t = &theta[base..];
                    let whole = valid - valid % 4;
                    for k in 0..whole {
                        dot[k % 4] += t[k] * p[k];
                        nrm[k % 4] += t[k] * t[k];
                    }
                }
            }
        }
        // The tail (l mod 4 entries, all in the last block) comes after the four partial
        // sums, as in dot_and_norm2.
        let mut d = (dot[0] + dot[1]) + (dot[2] + dot[3]);
        let mut m = (nrm[0] + nrm[1]) + (nrm[2] + nrm[3]);
        if DOT {
            let tail = l - l % 4;
            for (t, p) in theta[tail..].iter().zip(&psi[tail..]) {
                d += t * p;
                m += t * t;
            }
        }
        (d, m)
    }

    /// The same arithmetic in AVX2 + FMA intrinsics (four f64 lanes), chosen at run time by
    /// [`Approximator::basis`], so a portable binary still uses the wide registers. The fused
    /// multiply-adds are exactly those the portable code writes as `f64::mul_add` (Rust never
    /// contracts `a * b + c` on its own), so the results are bit-identical to
    /// [`Self::basis_portable`] (tested).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn basis_avx2(&self, z: &[f64], psi: &mut [f64]) {
        if self.inputs <= MAX_BLOCKED_INPUTS && psi.len() == self.nodes {
            crate::avx2::blocked(self, z, crate::avx2::Weights::None, psi);
            return;
        }
        self.basis_portable(z, psi);
    }

    /// [`Self::basis_dot_portable`] compiled for AVX2, as [`Self::basis_avx2`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn basis_dot_avx2(&self, theta: &[f64], z: &[f64], psi: &mut [f64]) -> (f64, f64) {
        if self.inputs <= MAX_BLOCKED_INPUTS && psi.len() == self.nodes && theta.len() == self.nodes
        {
            return crate::avx2::blocked(self, z, crate::avx2::Weights::Read(theta), psi);
        }
        self.basis_dot_portable(theta, z, psi)
    }

    /// [`Self::basis_dot_avx2`] with the weight update folded into the same pass.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn basis_dot_update_avx2(
        &self,
        theta: &mut [f64],
        z: &[f64],
        psi: &mut [f64],
        a: f64,
        c: f64,
    ) -> (f64, f64) {
        if self.inputs <= MAX_BLOCKED_INPUTS && psi.len() == self.nodes && theta.len() == self.nodes
        {
            let weights = crate::avx2::Weights::Update(theta, a, c);
            return crate::avx2::blocked(self, z, weights, psi);
        }
        self.basis_dot_update_portable(theta, z, psi, a, c)
    }

    /// The portable fused pass and update, out of line: the dispatched path's frame stays
    /// small.
    #[inline(never)]
    fn basis_dot_update_portable(
        &self,
        theta: &mut [f64],
        z: &[f64],
        psi: &mut [f64],
        a: f64,
        c: f64,
    ) -> (f64, f64) {
        let sums = self.basis_dot_portable(theta, z, psi);
        crate::approximator::update_weights(theta, psi, a, c);
        sums
    }

    /// The kernel's view of an input `z`: `ẑ_d = (Z_d − offset_d)/(scale_d w)` is formed
    /// inside the kernel.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(crate) fn input<'b>(&'b self, z: &'b [f64]) -> crate::avx2::Input<'b> {
        assert!(z.len() == self.inputs && self.inputs <= MAX_BLOCKED_INPUTS);
        crate::avx2::Input {
            z,
            offset: &self.offset,
            gain: &self.gain,
            shift: &self.shift,
        }
    }

    /// The kernel's view of the centres.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(crate) fn table(&self) -> crate::avx2::Table<'_> {
        crate::avx2::Table {
            centres: &self.centres_c,
            neg_norm: &self.neg_norm,
        }
    }

    /// The row-by-row loop of the first implementation (no blocks, no fused dot), kept as
    /// the reference the blocked kernel is tested bit for bit against.
    #[doc(hidden)]
    pub fn basis_row_by_row(&self, z: &[f64], psi: &mut [f64]) {
        self.exponents(z, psi);
        for p in psi.iter_mut() {
            *p = exp_nonpos(*p);
        }
    }

    /// The portable fused pass, for the test that it agrees with the dispatched one.
    #[doc(hidden)]
    pub fn basis_dot_without_dispatch(
        &self,
        theta: &[f64],
        z: &[f64],
        psi: &mut [f64],
    ) -> (f64, f64) {
        self.basis_dot_portable(theta, z, psi)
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
        if self.avx2_fma {
            // SAFETY: `basis_avx2` only requires AVX2 and FMA, which `avx2_fma` says this CPU
            // has (detected at run time when the network was built).
            #[allow(unsafe_code)]
            unsafe {
                self.basis_avx2(z, psi)
            };
            return;
        }
        self.basis_portable(z, psi);
    }

    /// The blocked kernel of [`Approximator::basis`] with θᵀψ and ‖θ‖² folded into its pass
    /// (same dispatch; bit-identical to `basis` followed by [`crate::dot_and_norm2`]).
    #[inline]
    fn basis_dot(&self, theta: &[f64], z: &[f64], psi: &mut [f64]) -> (f64, f64) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2_fma {
            // SAFETY: `basis_dot_avx2` only requires AVX2 and FMA, which `avx2_fma` says this
            // CPU has (detected at run time when the network was built).
            #[allow(unsafe_code)]
            return unsafe { self.basis_dot_avx2(theta, z, psi) };
        }
        self.basis_dot_portable(theta, z, psi)
    }

    /// [`Approximator::basis_dot`] and the weight update in one pass over θ (same dispatch;
    /// bit-identical to the default, tested). Always inlined, and the AVX2 entry inlined into
    /// a caller compiled with AVX2 (the runner's step): the two calls cost about 50
    /// instructions per agent-step of the paper scenario (docs/performance.md).
    #[inline(always)]
    fn basis_dot_update(
        &self,
        theta: &mut [f64],
        z: &[f64],
        psi: &mut [f64],
        a: f64,
        c: f64,
    ) -> (f64, f64) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2_fma {
            // SAFETY: `basis_dot_update_avx2` only requires AVX2 and FMA, which `avx2_fma`
            // says this CPU has (detected at run time when the network was built).
            #[allow(unsafe_code)]
            return unsafe { self.basis_dot_update_avx2(theta, z, psi, a, c) };
        }
        self.basis_dot_update_portable(theta, z, psi, a, c)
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
        // `centres_t` holds the shifted centres c'_kd; ẑ'_d − c'_kd = ẑ_d − c_kd / w.
        for (d, row) in self.centres_t.chunks_exact(l).enumerate() {
            let g = self.gain[d];
            let zh = self.shifted(z, d, 0.0).0;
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
