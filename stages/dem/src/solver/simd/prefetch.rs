//! Software prefetch: a hint that the cache line holding a value will be
//! read soon, for the two reads the hardware prefetcher cannot guess (the
//! integrate pass's gather of second-side outputs, scattered over the pair
//! list, and the pair pass's second particles, scattered by the spatial
//! order). A hint only: it never changes a result. (The bond records and
//! geometry are read in order, and prefetching them gained nothing.)
//!
//! Worth it only when the pass's data does not fit the caches (about 1 kB
//! a particle). Measured with the same binaries alternated in the same
//! minutes (`docs/dem-speed.md`, "Software prefetch from 40,000
//! particles"):
//! - 65,004 particles: the integrate pass 26–35 % and the pair pass 6–11 %
//!   faster, the step 1.13× (2 threads) and 1.14× (1 thread);
//! - 30,002: 1.08× at 1 thread, within the noise at 2 (0.95–1.03×);
//! - 8,701 (~9 MB, inside the L3 cache): 8 % slower at 1 thread, from the
//!   extra instructions.
//!
//! So the solver prefetches from [`PREFETCH_MIN_PARTICLES`] up: the pair
//! pass always, the integrate pass where timing it shows the hint helps
//! ([`crate::solver::prefetch_choice`]: on a Zen 5, whose hardware
//! prefetcher follows the gather by itself, it did not).

use crate::solver::pair_links::PairLinks;
use crate::solver::side_out::SideOut;

/// Particle count from which the pair and integrate passes prefetch.
pub const PREFETCH_MIN_PARTICLES: usize = 40_000;

/// Ask for the cache line of `v` to be brought towards L1.
#[inline(always)]
pub fn prefetch<T>(v: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: SSE is part of the x86_64 baseline, and a prefetch of a
        // valid reference neither reads nor writes memory architecturally.
        unsafe { _mm_prefetch::<_MM_HINT_T0>((v as *const T).cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

/// Hint that the second-side outputs of particle `i` will be gathered
/// soon (they lie scattered over the pair list); no-op past the end.
#[inline(always)]
pub fn prefetch_gather(links: &PairLinks, out: &[SideOut], i: usize) {
    if i + 1 < links.second_start.len() {
        let (a, b) = (
            links.second_start[i] as usize,
            links.second_start[i + 1] as usize,
        );
        for &k in &links.second[a..b] {
            // A 24 B output straddles two cache lines at two of every
            // eight pair indices (offsets 48 and 120 of every 192 B),
            // so hint the line of its last f32 as well as its first.
            let o = &out[k as usize];
            prefetch(o);
            prefetch(&o.torque_n_m[2]);
        }
    }
}
