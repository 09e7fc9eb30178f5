//! The basis kernel written with AVX2 intrinsics (x86-64 only, chosen at run time).
//!
//! The same arithmetic as the portable blocked kernel (`RbfNetwork::blocked`) and
//! [`crate::fastexp`], operation for operation and in the same order, four lanes at a time.
//! Where those use a fused multiply-add (`f64::mul_add`: the squared distances and `exp`'s
//! reduction and polynomial) this uses the FMA instruction, which rounds once exactly as
//! `mul_add` does; everything else (the θ reductions and update, which must match
//! [`crate::dot_and_norm2`] and [`crate::update_weights`]) stays unfused. So the results are
//! bit-identical to the portable path (tested in `tests/rbf_basis.rs`), and the
//! autovectoriser's choices no longer decide the cost. The kernel needs AVX2 and FMA, both
//! detected at run time by the caller.
//!
//! Unsafe code here is only the unaligned loads and stores of four `f64` from arrays whose
//! length the type already fixes, the calls into `#[target_feature(enable = "avx2,fma")]`
//! functions from one another, and an empty `asm!` block that hides from LLVM where the
//! `exp` constants' table lives ([`opaque`]).
#![allow(unsafe_code)]

use std::arch::x86_64::{
    __m256d, _CMP_LT_OQ, _mm256_add_epi64, _mm256_add_pd, _mm256_andnot_pd, _mm256_castpd_si256,
    _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_fmadd_pd, _mm256_fnmadd_pd, _mm256_loadu_pd,
    _mm256_mul_pd, _mm256_set1_epi64x, _mm256_set1_pd, _mm256_setzero_pd, _mm256_slli_epi64,
    _mm256_storeu_pd, _mm256_sub_pd,
};

use crate::fastexp::{LN2_HI, LN2_LO, Q, SHIFT, X_MIN};
use crate::rbf::{MAX_BLOCKED_INPUTS, RbfNetwork};

/// Centres per block: two registers of four lanes (the layout of `centres_c`).
pub(crate) const LANES: usize = 8;

#[inline(always)]
fn load(a: &[f64; 4]) -> __m256d {
    // SAFETY: `a` is four readable f64; the load is unaligned.
    unsafe { _mm256_loadu_pd(a.as_ptr()) }
}

#[inline(always)]
fn store(a: &mut [f64; 4], v: __m256d) {
    // SAFETY: `a` is four writable f64; the store is unaligned.
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) }
}

#[inline(always)]
fn quad(s: &[f64], at: usize) -> &[f64; 4] {
    s[at..at + 4].try_into().unwrap()
}

/// The constants of [`crate::fastexp::exp_nonpos`] as four-lane rows, read by
/// [`exp_nonpos2`] as the memory operands of its instructions.
static K: [[f64; 4]; 16] = {
    let mut k = [[0.0; 4]; 16];
    let v = [
        std::f64::consts::LOG2_E,
        SHIFT,
        LN2_HI,
        LN2_LO,
        Q[0],
        Q[1],
        Q[2],
        Q[3],
        Q[4],
        Q[5],
        Q[6],
        Q[7],
        Q[8],
        Q[9],
        1.0,
        X_MIN,
    ];
    let mut i = 0;
    while i < 16 {
        k[i] = [v[i]; 4];
        i += 1;
    }
    k
};

/// Index into [`K`] of each constant.
const LOG2E: usize = 0;
const SH: usize = 1;
const HI: usize = 2;
const LO: usize = 3;
const Q0: usize = 4;
const ONE: usize = 14;
const XMIN: usize = 15;

/// `k` itself, through an empty `asm!` block that LLVM must assume could change it: a
/// reference it cannot see through, as `std::hint::black_box` gives, but in a register
/// instead of through the stack.
#[inline(always)]
fn opaque(k: &'static [[f64; 4]; 16]) -> &'static [[f64; 4]; 16] {
    let mut p: *const [[f64; 4]; 16] = k;
    // SAFETY: the template is empty: no instruction runs, no memory is touched, `p` keeps
    // its value, and so points to `K`, a static. (`nomem` holds: nothing is read through the
    // pointer inside the block, which is what the lint asks.)
    #[allow(clippy::pointers_in_nomem_asm_block)]
    unsafe {
        std::arch::asm!("/* {0} */", inout(reg) p, options(nomem, nostack, preserves_flags));
        &*p
    }
}

/// One of [`K`]'s rows by index, as read by one register of [`exp_nonpos2`].
type Constant<'a> = &'a dyn Fn(usize) -> __m256d;

/// `exp(x)` in four lanes for each of the two registers of a block, exactly as
/// [`crate::fastexp::exp_nonpos`] computes it, the two formed step by step side by side.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn exp_nonpos2(x: [__m256d; 2]) -> [__m256d; 2] {
    // Each register reads the table through its own reference, which LLVM cannot see through
    // ([`opaque`]). Since it cannot tell that the two point to the same table, it does not
    // merge the two registers' loads of a constant into one value held in a register
    // (broadcast from the constant pool, or spilled when registers run out): each load feeds
    // one instruction and becomes its memory operand. 2,097 instructions per agent-step
    // against 2,229 with the constants broadcast (2,109 with `std::hint::black_box`, which
    // passes the reference through the stack; the references taken once per evaluation
    // instead of once per block cost 64 more; docs/performance.md).
    let k = [opaque(&K), opaque(&K)];
    let (mul, add, sub, fma) = (_mm256_mul_pd, _mm256_add_pd, _mm256_sub_pd, _mm256_fmadd_pd);
    let both = |f: &dyn Fn(usize, Constant<'_>) -> __m256d| {
        [f(0, &|j| load(&k[0][j])), f(1, &|j| load(&k[1][j]))]
    };
    let t = both(&|i, c| fma(x[i], c(LOG2E), c(SH)));
    let n = both(&|i, c| sub(t[i], c(SH)));
    let r = both(&|i, c| _mm256_fnmadd_pd(n[i], c(HI), x[i]));
    let r = both(&|i, c| _mm256_fnmadd_pd(n[i], c(LO), r[i]));
    let mut q = both(&|_, c| c(Q0 + 9));
    for j in (0..9).rev() {
        q = both(&|i, c| fma(q[i], r[i], c(Q0 + j)));
    }
    let p = both(&|i, c| fma(mul(r[i], r[i]), q[i], add(c(ONE), r[i])));
    let bias = _mm256_set1_epi64x(1023);
    both(&|i, c| {
        let bits = _mm256_add_epi64(_mm256_castpd_si256(t[i]), bias);
        let scale = _mm256_castsi256_pd(_mm256_slli_epi64::<52>(bits));
        let y = mul(p[i], scale);
        // lanes with x < X_MIN (ordered: NaN stays y, which is NaN) become 0: the compare
        // sets all of a lane's bits or none, so clearing with it is the blend to 0 in one
        // instruction (LLVM lowers `blendv` with a zero to two).
        let below = _mm256_cmp_pd::<_CMP_LT_OQ>(x[i], c(XMIN));
        _mm256_andnot_pd(below, y)
    })
}

/// What the pass does with the weights θ besides the basis.
pub(crate) enum Weights<'a> {
    /// Nothing: the basis only.
    None,
    /// `(θᵀψ, ‖θ‖²)`.
    Read(&'a [f64]),
    /// `(θᵀψ, ‖θ‖²)` of the θ given, then θ ← `a`·θ + `c`·ψ, formed as the paper law's
    /// `adapt` forms it (`a * θ_k + c * ψ_k`, no fused multiply-add). ψ is written only for
    /// a partial last block of centres.
    Update(&'a mut [f64], f64, f64),
}

/// The raw NN input and its normalisation: `ẑ'_d = (z_d − offset_d) · gain_d − shift_d`,
/// formed inside the kernel (into registers for up to 12 inputs) instead of into a buffer
/// first.
#[derive(Clone, Copy)]
pub(crate) struct Input<'a> {
    pub z: &'a [f64],
    pub offset: &'a [f64],
    pub gain: &'a [f64],
    pub shift: &'a [f64],
}

/// The centres in the blocked layout (`n · LANES` values per block, `⌈l / LANES⌉` blocks)
/// and `−|c'_k|²` per centre, padded to whole blocks.
#[derive(Clone, Copy)]
pub(crate) struct Table<'a> {
    pub centres: &'a [f64],
    pub neg_norm: &'a [f64],
}

/// ψ of `net` at the raw input `z` (normalised inside the kernel, [`Input`]; the centres in
/// its blocked layout, [`Table`]; both formed after the dispatch on the input count, so the
/// caller passes one reference instead of building them in memory: 15 instructions per
/// agent-step of the paper scenario) into `psi` and, with weights, `(θᵀψ, ‖θ‖²)` in the
/// order of [`crate::dot_and_norm2`]
/// (and their update, [`Weights::Update`]). The exponent of centre `k` is the expanded
/// `(−|ẑ'|² − |c'_k|²) + Σ_d 2ẑ'_d c'_kd` of `RbfNetwork::exponents`: one fused multiply-add
/// per input and register, with the centres read as memory operands.
///
/// Networks of up to 12 inputs run a copy of the kernel compiled for their exact input count:
/// the loop over the inputs is unrolled. Wider ones run the same kernel with a loop.
#[target_feature(enable = "avx2,fma")]
pub(crate) fn blocked(
    net: &RbfNetwork,
    z: &[f64],
    theta: Weights<'_>,
    psi: &mut [f64],
) -> (f64, f64) {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match z.len() {
                $($n => blocked_n::<$n>(net.table(), net.input(z), theta, psi),)*
                _ => blocked_n::<0>(net.table(), net.input(z), theta, psi),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// The prepared input of one evaluation: `2ẑ'_d` broadcast (`N` of them in `ub`) or, for
/// `N = 0`, as values in `uh`; and `−|ẑ'|²` broadcast.
struct Prepared<'a, const N: usize> {
    ub: [__m256d; N],
    uh: &'a [f64],
    neg: __m256d,
}

/// The exponents of one block of [`LANES`] centres, in two registers.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn block_exponents<const N: usize>(block: &[f64], nc: &[f64], x: &Prepared<'_, N>) -> [__m256d; 2] {
    let nc: &[f64; LANES] = nc.try_into().unwrap();
    let (lo, hi) = nc.split_at(4);
    let mut acc0 = _mm256_add_pd(x.neg, load(lo.try_into().unwrap()));
    let mut acc1 = _mm256_add_pd(x.neg, load(hi.try_into().unwrap()));
    let mut step = |uv: __m256d, row: &[f64]| {
        acc0 = _mm256_fmadd_pd(uv, load(quad(row, 0)), acc0);
        acc1 = _mm256_fmadd_pd(uv, load(quad(row, 4)), acc1);
    };
    if N == 0 {
        for (&ud, row) in x.uh.iter().zip(block.chunks_exact(LANES)) {
            step(_mm256_set1_pd(ud), row);
        }
    } else {
        assert!(block.len() == N * LANES);
        for d in 0..N {
            step(x.ub[d], &block[d * LANES..d * LANES + LANES]);
        }
    }
    [acc0, acc1]
}

/// The exponents of one block of [`LANES`] centres, then their `exp`.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn block_exp<const N: usize>(block: &[f64], nc: &[f64], x: &Prepared<'_, N>) -> [__m256d; 2] {
    exp_nonpos2(block_exponents(block, nc, x))
}

/// [`blocked`] for `N` inputs (`N = 0`: any number).
#[target_feature(enable = "avx2,fma")]
#[inline]
fn blocked_n<const N: usize>(
    table: Table<'_>,
    input: Input<'_>,
    weights: Weights<'_>,
    psi: &mut [f64],
) -> (f64, f64) {
    let Input {
        z,
        offset,
        gain,
        shift,
    } = input;
    let (n, l) = (z.len(), psi.len());
    assert!(offset.len() == n && gain.len() == n && shift.len() == n && n <= MAX_BLOCKED_INPUTS);
    assert!(table.centres.len() == l.div_ceil(LANES) * n * LANES);
    assert!(table.neg_norm.len() == l.div_ceil(LANES) * LANES);
    let mut ub = [_mm256_setzero_pd(); N];
    let mut u_buf = [0.0f64; MAX_BLOCKED_INPUTS];
    let mut sum = 0.0f64;
    for d in 0..n {
        let zh = (z[d] - offset[d]) * gain[d] - shift[d];
        sum = zh.mul_add(zh, sum);
        u_buf[d] = 2.0 * zh;
    }
    if N != 0 {
        for d in 0..N {
            ub[d] = _mm256_set1_pd(u_buf[d]);
        }
    }
    let x = Prepared {
        ub,
        uh: &u_buf[..n],
        neg: _mm256_set1_pd(-sum),
    };
    match weights {
        Weights::None => pass::<N, NONE>(table, &x, &[], &mut [], 0.0, 0.0, psi),
        Weights::Read(theta) => pass::<N, READ>(table, &x, theta, &mut [], 0.0, 0.0, psi),
        Weights::Update(theta, a, c) => pass::<N, UPDATE>(table, &x, &[], theta, a, c, psi),
    }
}

/// The modes of [`pass`]: the basis only, with the reductions of θ, with them and θ's update.
const NONE: u8 = 0;
const READ: u8 = 1;
const UPDATE: u8 = 2;

/// The pass over the blocks, compiled for one mode `M` (no branch on the mode inside it):
/// θ is `theta_r` for [`READ`], `theta_w` for [`UPDATE`].
#[target_feature(enable = "avx2,fma")]
#[inline]
fn pass<const N: usize, const M: u8>(
    table: Table<'_>,
    x: &Prepared<'_, N>,
    theta_r: &[f64],
    theta_w: &mut [f64],
    a: f64,
    c: f64,
    psi: &mut [f64],
) -> (f64, f64) {
    let (n, l) = (x.uh.len(), psi.len());
    let full = l / LANES;
    let (av, cv) = (_mm256_set1_pd(a), _mm256_set1_pd(c));
    let (mut dot, mut nrm) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let mut reduce = |t: __m256d, p: __m256d| {
        dot = _mm256_add_pd(dot, _mm256_mul_pd(t, p));
        nrm = _mm256_add_pd(nrm, _mm256_mul_pd(t, t));
    };
    let update = |t: __m256d, p: __m256d| _mm256_add_pd(_mm256_mul_pd(av, t), _mm256_mul_pd(cv, p));
    let blocks = table.centres[..full * n * LANES]
        .chunks_exact(n * LANES)
        .zip(table.neg_norm[..full * LANES].chunks_exact(LANES));
    match M {
        NONE => {
            for ((block, nc), out) in blocks.zip(psi.chunks_exact_mut(LANES)) {
                let [p0, p1] = block_exp(block, nc, x);
                let (lo, hi) = out.split_at_mut(4);
                store(lo.try_into().unwrap(), p0);
                store(hi.try_into().unwrap(), p1);
            }
        }
        READ => {
            let blocks = blocks.zip(psi.chunks_exact_mut(LANES));
            for (((block, nc), out), t) in blocks.zip(theta_r.chunks_exact(LANES)) {
                let [p0, p1] = block_exp(block, nc, x);
                let (lo, hi) = out.split_at_mut(4);
                store(lo.try_into().unwrap(), p0);
                store(hi.try_into().unwrap(), p1);
                reduce(load(quad(t, 0)), p0);
                reduce(load(quad(t, 4)), p1);
            }
        }
        _ => {
            // With the update, ψ's only use is inside this pass: it is not stored, which at
            // large N saves the memory traffic of ψ's cache lines (docs/performance.md).
            for ((block, nc), t) in blocks.zip(theta_w.chunks_exact_mut(LANES)) {
                let [p0, p1] = block_exp(block, nc, x);
                let (lo, hi) = t.split_at_mut(4);
                let (lo, hi): (&mut [f64; 4], &mut [f64; 4]) =
                    (lo.try_into().unwrap(), hi.try_into().unwrap());
                let (t0, t1) = (load(lo), load(hi));
                reduce(t0, p0);
                reduce(t1, p1);
                store(lo, update(t0, p0));
                store(hi, update(t1, p1));
            }
        }
    }
    // A partial last block: ψ stored through a buffer; its first quad, when whole, joins the
    // reductions (and the update).
    let base = full * LANES;
    if base < l {
        let [p0, p1] = block_exp(
            &table.centres[full * n * LANES..],
            &table.neg_norm[base..],
            x,
        );
        let mut tail = [0.0f64; LANES];
        let (lo, hi) = tail.split_at_mut(4);
        store(lo.try_into().unwrap(), p0);
        store(hi.try_into().unwrap(), p1);
        psi[base..].copy_from_slice(&tail[..l - base]);
        if l - base >= 4 {
            if M == READ {
                reduce(load(quad(theta_r, base)), p0);
            } else if M == UPDATE {
                let q: &mut [f64; 4] = (&mut theta_w[base..base + 4]).try_into().unwrap();
                let t0 = load(q);
                reduce(t0, p0);
                store(q, update(t0, p0));
            }
        }
    }
    // The quads above cover θ up to `rest`; the last `l % 4` are done one by one, with the
    // reductions formed before the update, as everywhere else.
    let rest = l - l % 4;
    match M {
        READ => finish(dot, nrm, &theta_r[rest..], &psi[rest..]),
        UPDATE => {
            let sums = finish(dot, nrm, &theta_w[rest..], &psi[rest..]);
            for (t, &p) in theta_w[rest..].iter_mut().zip(&psi[rest..]) {
                *t = a * *t + c * p;
            }
            sums
        }
        _ => (0.0, 0.0),
    }
}

/// The four lanes of the reductions summed as [`crate::dot_and_norm2`] sums them, then the
/// remaining entries one by one.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn finish(dot: __m256d, nrm: __m256d, theta: &[f64], psi: &[f64]) -> (f64, f64) {
    let (mut dv, mut nv) = ([0.0f64; 4], [0.0f64; 4]);
    store(&mut dv, dot);
    store(&mut nv, nrm);
    let mut d = (dv[0] + dv[1]) + (dv[2] + dv[3]);
    let mut m = (nv[0] + nv[1]) + (nv[2] + nv[3]);
    for (t, p) in theta.iter().zip(psi) {
        d += t * p;
        m += t * t;
    }
    (d, m)
}
