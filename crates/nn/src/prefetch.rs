//! A cache hint for the runner: ask the CPU to start loading memory that the next agent's
//! step will read, while the current agent computes.
//!
//! This lives here because it is the crate that may contain `unsafe` code (the basis kernel);
//! the function itself is safe to call with any slice.

/// Hint that `data` will be read soon: one prefetch per cache line it touches, into every
/// level of the cache. A hint only: it changes no value, never faults, and is a no-op on
/// targets other than x86-64. Cost: one instruction per 64 bytes. (Tested through the runner:
/// `the_prefetching_path_of_large_teams_changes_no_value` in synctrack-sim.)
#[inline(always)]
pub fn prefetch(data: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        /// Bytes per cache line on every x86-64 core.
        const LINE: usize = 64;
        let start = data.as_ptr() as usize & !(LINE - 1);
        let end = data.as_ptr() as usize + std::mem::size_of_val(data);
        let mut at = start;
        while at < end {
            // SAFETY: PREFETCHT0 (SSE, part of the x86-64 baseline) is a hint that neither
            // faults nor changes architectural state, whatever the address; `at` lies within
            // a cache line that `data` occupies.
            #[allow(unsafe_code)]
            unsafe {
                _mm_prefetch::<_MM_HINT_T0>(at as *const i8)
            };
            at += LINE;
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = data;
}

/// Hint that the cache line holding address `p` will be read soon. Safe for any address,
/// valid or not: the prefetch instruction is a hint that never faults and changes no value,
/// and nothing is read through `p` (no-op on targets other than x86-64). For callers that
/// locate a short row by arithmetic, without the bounds checks of a slice; [`prefetch`]
/// when a slice is at hand.
#[inline(always)]
pub fn prefetch_addr(p: *const f64) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: PREFETCHT0 (SSE, part of the x86-64 baseline) neither faults nor changes
        // architectural state, whatever the address; `p` is not dereferenced.
        #[allow(unsafe_code)]
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>())
        };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}
