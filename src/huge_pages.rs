//! A global allocator that backs large buffers with transparent huge pages
//! (2 MiB) on Linux.
//!
//! Why: at 65,000 particles a DEM step touches ~60 MB (particle state, pair
//! lists, bond records, per-pair outputs) and gathers much of it at
//! scattered indices: the second particles of the pairs in the pair pass,
//! the per-pair outputs in the integrate pass. On 4 KiB pages that is
//! ~15,000 pages, several times what the CPU's TLB maps (Zen 3: 2,048
//! entries), so many gathers first walk the page table. Where the kernel's
//! huge pages are in `madvise` mode (see
//! `/sys/kernel/mm/transparent_hugepage/enabled`), a program gets them only
//! for memory it marks.
//!
//! So an allocation of at least [`LARGE`] bytes is its own anonymous
//! mapping, aligned to 2 MiB and marked `MADV_HUGEPAGE` before its first
//! touch; smaller ones go to the system allocator unchanged. Where huge
//! pages are off the mark is refused and the mapping keeps 4 KiB pages.
//! Only where memory lives changes: results keep their bits.
//!
//! `FROSTROCK_HUGE_PAGES=0` in the environment leaves the mark off (the
//! mappings stay, on 4 KiB pages): for systems where huge pages cost more
//! than they give, and to measure what they give with one binary.

use std::alloc::{GlobalAlloc, Layout, System};

/// Size of a huge page, bytes.
pub const HUGE_PAGE: usize = 2 << 20;

/// Smallest allocation given its own huge-page mapping, bytes. (A buffer of
/// 1 MiB takes a 2 MiB mapping: at most 2× for the few buffers near the
/// threshold; the 65,000-particle set's position array is 1.5 MiB.)
pub const LARGE: usize = 1 << 20;

/// The allocator: [`LARGE`] buffers on huge-page mappings, the rest on
/// [`System`].
pub struct HugePageAlloc;

/// Whether `layout` gets its own mapping.
fn mapped(layout: &Layout) -> bool {
    cfg!(target_os = "linux") && layout.size() >= LARGE && layout.align() <= HUGE_PAGE
}

/// The environment variable that turns the huge-page mark off (`0`), as
/// the C string `getenv` takes.
pub const ENV: &std::ffi::CStr = c"FROSTROCK_HUGE_PAGES";

/// Whether a value of [`ENV`] asks for huge pages: anything but `0` (and
/// no value) does.
pub fn wanted(value: Option<&[u8]>) -> bool {
    value != Some(b"0")
}

/// Bytes of the mapping for `size` bytes: whole huge pages.
fn mapping_len(size: usize) -> usize {
    size.next_multiple_of(HUGE_PAGE)
}

#[cfg(target_os = "linux")]
mod map {
    use super::{mapping_len, wanted, ENV, HUGE_PAGE};
    use std::ffi::CStr;
    use std::ptr::null_mut;
    use std::sync::atomic::{AtomicU8, Ordering};

    /// [`super::ENV`] as read at the first large allocation: 0 not read
    /// yet, 1 huge pages, 2 none.
    static MARK: AtomicU8 = AtomicU8::new(0);

    /// Whether to mark mappings for huge pages. Reads the environment with
    /// `getenv`, which does not allocate (this runs inside the allocator).
    fn mark() -> bool {
        match MARK.load(Ordering::Relaxed) {
            1 => true,
            2 => false,
            _ => {
                // SAFETY: a NUL-terminated name; the value, if any, is a C
                // string owned by the environment, read at once.
                let on = unsafe {
                    let v = libc::getenv(ENV.as_ptr());
                    wanted((!v.is_null()).then(|| CStr::from_ptr(v).to_bytes()))
                };
                MARK.store(if on { 1 } else { 2 }, Ordering::Relaxed);
                on
            }
        }
    }

    /// A fresh zeroed mapping of [`mapping_len`]`(size)` bytes at a 2 MiB
    /// boundary, marked for huge pages; null if the system has no memory.
    ///
    /// # Safety
    /// `size` > 0.
    pub unsafe fn map(size: usize) -> *mut u8 {
        let len = mapping_len(size);
        let span = len + HUGE_PAGE;
        let prot = libc::PROT_READ | libc::PROT_WRITE;
        let flags = libc::MAP_PRIVATE | libc::MAP_ANONYMOUS;
        // SAFETY: a new anonymous mapping; no existing memory is touched.
        let p = unsafe { libc::mmap(null_mut(), span, prot, flags, -1, 0) };
        if p == libc::MAP_FAILED {
            return null_mut();
        }
        // Trim the span to `len` bytes from its first 2 MiB boundary.
        let start = p as usize;
        let aligned = start.next_multiple_of(HUGE_PAGE);
        let (end, span_end) = (aligned + len, start + span);
        // SAFETY: both ranges lie in the span just mapped and are unused;
        // page-aligned (mmap returns pages; HUGE_PAGE and len are pages).
        unsafe {
            if aligned > start {
                libc::munmap(p, aligned - start);
            }
            if span_end > end {
                libc::munmap(end as *mut libc::c_void, span_end - end);
            }
            // A hint: refused where huge pages are off, and then harmless.
            if mark() {
                libc::madvise(aligned as *mut libc::c_void, len, libc::MADV_HUGEPAGE);
            }
        }
        aligned as *mut u8
    }

    /// Unmap what [`map`] gave for `size` bytes.
    ///
    /// # Safety
    /// `p` came from `map(size)` and is not used again.
    pub unsafe fn unmap(p: *mut u8, size: usize) {
        // SAFETY: the caller's guarantee; the length is map's.
        unsafe { libc::munmap(p.cast(), mapping_len(size)) };
    }
}

#[cfg(not(target_os = "linux"))]
mod map {
    /// Never reached: [`super::mapped`] is false off Linux.
    pub unsafe fn map(_: usize) -> *mut u8 {
        std::ptr::null_mut()
    }
    /// Never reached.
    pub unsafe fn unmap(_: *mut u8, _: usize) {}
}

// SAFETY: every block is either the system allocator's (small layouts, its
// own rules) or a private mapping of at least `size` bytes at a 2 MiB
// boundary (so aligned for any layout taken, align ≤ 2 MiB), freed by the
// same rule, which depends only on the layout.
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if mapped(&layout) {
            // SAFETY: size ≥ LARGE > 0.
            unsafe { map::map(layout.size()) }
        } else {
            // SAFETY: the caller's layout, passed on.
            unsafe { System.alloc(layout) }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if mapped(&layout) {
            // SAFETY: as `alloc`; a fresh anonymous mapping reads as zeros.
            unsafe { map::map(layout.size()) }
        } else {
            // SAFETY: the caller's layout, passed on.
            unsafe { System.alloc_zeroed(layout) }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if mapped(&layout) {
            // SAFETY: a block of this layout came from `map`.
            unsafe { map::unmap(ptr, layout.size()) }
        } else {
            // SAFETY: a block of this layout came from `System`.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller guarantees `new_size` forms a valid layout
        // with the old alignment.
        let new = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        if !mapped(&layout) && !mapped(&new) {
            // SAFETY: a system block, resized by the system.
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        if mapped(&layout) && mapped(&new) && mapping_len(layout.size()) == mapping_len(new_size) {
            // The mapping already holds the new size.
            return ptr;
        }
        // SAFETY: a new block of the new layout; the old one holds
        // `layout.size()` valid bytes and is freed by its own rule.
        unsafe {
            let p = self.alloc(new);
            if !p.is_null() {
                std::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
            p
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Only `0` turns huge pages off.
    #[test]
    fn only_zero_turns_huge_pages_off() {
        assert!(wanted(None));
        assert!(wanted(Some(b"1")));
        assert!(wanted(Some(b"")));
        assert!(wanted(Some(b"00")));
        assert!(!wanted(Some(b"0")));
    }

    /// Large blocks are 2 MiB-aligned, zeroed when asked, keep their bytes
    /// when grown or shrunk across the threshold and inside one mapping,
    /// and small ones pass through.
    #[test]
    fn blocks_are_aligned_zeroed_and_keep_their_bytes() {
        let a = HugePageAlloc;
        let big = Layout::from_size_align(3 * LARGE + 5, 8).unwrap();
        // SAFETY: the layouts are valid and non-zero; every block is freed
        // with the layout it has.
        unsafe {
            let p = a.alloc_zeroed(big);
            assert!(!p.is_null());
            if cfg!(target_os = "linux") {
                assert_eq!(p as usize % HUGE_PAGE, 0, "not on a huge-page boundary");
            }
            let s = std::slice::from_raw_parts_mut(p, big.size());
            assert!(s.iter().all(|&b| b == 0));
            for (k, b) in s.iter_mut().enumerate() {
                *b = (k % 251) as u8;
            }
            // Grow inside the same mapping, then beyond it, then shrink below
            // the threshold: the first bytes stay.
            let grown = a.realloc(p, big, 3 * LARGE + 100);
            assert_eq!(grown, p, "growth inside the mapping moved the block");
            let l1 = Layout::from_size_align(3 * LARGE + 100, 8).unwrap();
            let moved = a.realloc(grown, l1, 9 * LARGE);
            let l2 = Layout::from_size_align(9 * LARGE, 8).unwrap();
            let small = a.realloc(moved, l2, 1000);
            let s = std::slice::from_raw_parts(small, 1000);
            assert!(s.iter().enumerate().all(|(k, &b)| b == (k % 251) as u8));
            let l3 = Layout::from_size_align(1000, 8).unwrap();
            // And back up across the threshold.
            let up = a.realloc(small, l3, 2 * LARGE);
            let s = std::slice::from_raw_parts(up, 1000);
            assert!(s.iter().enumerate().all(|(k, &b)| b == (k % 251) as u8));
            a.dealloc(up, Layout::from_size_align(2 * LARGE, 8).unwrap());
        }
    }
}
