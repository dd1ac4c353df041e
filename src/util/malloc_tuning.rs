//! glibc malloc settings for training: keep freed activation buffers for reuse instead of mapping
//! and unmapping them on every tensor op.
//!
//! A training step allocates and frees dozens of 8-67 MB tensors. glibc serves blocks above its
//! mmap threshold (at most 32 MB) with fresh mappings, so every op paid for page faults on memory
//! it had just given back: about a fifth of a step was kernel time. Serving them from the heap
//! and not trimming it makes the same pages come back on the next op. One arena for all threads:
//! glibc's per-thread arenas are heaps of at most 64 MB, so a bigger tensor made on a worker
//! thread (the clutter benchmark's bins) still got a fresh mapping each time.

/// Largest block served from the heap rather than its own mapping (bytes).
const MMAP_THRESHOLD_BYTES: i32 = 1 << 30;

/// Applies the settings; returns whether glibc took all three. A no-op returning false elsewhere.
pub fn keep_freed_memory() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: mallopt only changes allocator parameters, under glibc's own arena lock.
        unsafe {
            let threshold = libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES);
            let trim = libc::mallopt(libc::M_TRIM_THRESHOLD, i32::MAX);
            let arenas = libc::mallopt(libc::M_ARENA_MAX, 1);
            threshold == 1 && trim == 1 && arenas == 1
        }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[test]
    fn glibc_takes_every_setting() {
        // glibc refuses thresholds above its heap limit by returning 0; this one must be taken.
        assert!(super::keep_freed_memory());
    }
}
