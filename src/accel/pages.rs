//! Memory for the acceleration structure's large arrays, in transparent huge pages where the
//! kernel gives them.
//!
//! A camera ray through a mesh of a million triangles touches nodes and triangles all over
//! tens of megabytes. In 4 KiB pages that is thousands of pages, more than the processor's
//! TLB holds, and every miss is a page walk, which costs twice over in a virtual machine.
//! Embree's allocator asks for 2 MiB pages (`madvise(MADV_HUGEPAGE)`) for its own BVH;
//! terrell's arrays do the same. It is a hint: the contents, and so every image, are the same
//! either way.

/// An empty vector with room for `capacity` items, whose memory the kernel is asked to back
/// with huge pages before anything is written to it (so that the first writes fault in huge
/// pages rather than small ones for a later collapse). Arrays below one huge page are left as
/// they are.
pub fn huge_vec<T>(capacity: usize) -> Vec<T> {
    let v = Vec::with_capacity(capacity);
    advise(v.as_ptr() as usize, capacity * std::mem::size_of::<T>());
    v
}

/// The items of `items` in a [`huge_vec`] of exactly their number.
pub fn huge_collect<T>(items: impl ExactSizeIterator<Item = T>) -> Vec<T> {
    let mut v = huge_vec(items.len());
    v.extend(items);
    v
}

/// Asks for huge pages over the whole pages of `bytes` bytes from address `start`.
#[cfg(target_os = "linux")]
fn advise(start: usize, bytes: usize) {
    const HUGE_PAGE: usize = 2 << 20;
    const PAGE: usize = 4096;
    if bytes < HUGE_PAGE {
        return;
    }
    let first = start.next_multiple_of(PAGE);
    let end = (start + bytes) / PAGE * PAGE;
    if end > first {
        // SAFETY: madvise reads no memory; the range lies within the vector's own allocation
        // (whole pages inside it), and MADV_HUGEPAGE changes no contents. Its result is
        // ignored: where the kernel has no transparent huge pages it refuses, and the small
        // pages stay.
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_: usize, _: usize) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_huge_vector_is_an_ordinary_one() {
        for n in [0, 1, 1000, 3 << 20] {
            let mut v: Vec<u32> = huge_vec(n);
            assert!(v.is_empty() && v.capacity() >= n);
            v.extend((0..n as u32).map(|i| i ^ 0x5a5a));
            assert!(v.iter().enumerate().all(|(i, &x)| x == i as u32 ^ 0x5a5a));
            assert_eq!(huge_collect(v.iter().copied()), v);
        }
    }
}
