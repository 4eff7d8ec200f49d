//! Keeps the C allocator's large freed blocks for reuse in the window process.
//!
//! Mesa's software Vulkan driver (lavapipe, the renderer of a machine without a GPU) allocates
//! and frees buffers of several megabytes every frame. glibc's `malloc` serves blocks that large
//! with `mmap` and gives them back to the kernel on `free`, and trims the heap's free top, so
//! every frame faulted those pages in again: ~6 ms of a 16 ms frame at 1280×720
//! (docs/performance.md). With the thresholds raised, the freed blocks stay in the heap.

/// Blocks below this size come from the heap, not from their own `mmap` (glibc's maximum).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MMAP_THRESHOLD: libc::c_int = 32 << 20;

/// Free memory at the heap's top is handed back to the kernel only above this much.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const TRIM_THRESHOLD: libc::c_int = 256 << 20;

/// Raises glibc's `mmap` and trim thresholds; says whether glibc took both (elsewhere: `false`,
/// nothing to do).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[allow(unsafe_code)]
pub fn keep_large_blocks() -> bool {
    // SAFETY: `mallopt` only sets two of malloc's tunable parameters, under malloc's own lock;
    // it reads and writes no memory of ours.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1
            && libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
    }
}

/// Raises glibc's `mmap` and trim thresholds; says whether glibc took both (elsewhere: `false`,
/// nothing to do).
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn keep_large_blocks() -> bool {
    false
}

#[cfg(test)]
mod tests {
    #[test]
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn glibc_takes_the_thresholds() {
        assert!(super::keep_large_blocks());
        // Allocating and freeing a block of a few megabytes still works with them.
        let block = vec![1u8; 4 << 20];
        assert_eq!(
            block.iter().map(|&b| usize::from(b)).sum::<usize>(),
            4 << 20
        );
    }
}
