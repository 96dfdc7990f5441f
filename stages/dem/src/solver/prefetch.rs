//! Software prefetch: a hint that the cache line holding a value will be
//! read soon, for the two reads the hardware prefetcher cannot guess (the
//! integrate pass's gather of second-side outputs, scattered over the pair
//! list, and the bond records the pair pass reaches through an index).
//! A hint only: it never changes a result.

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
