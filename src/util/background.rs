//! Long jobs on low-priority threads: the job's thread and its own rayon pool run at a raised nice
//! value, so the window (and a software rasteriser painting it) keeps the CPU while a model trains.

use std::thread::JoinHandle;

/// Nice value of background jobs (0 is normal; higher yields more).
pub const BACKGROUND_NICE: i32 = 10;

/// Spawns `job` on a thread named `name` at [`BACKGROUND_NICE`]; rayon work inside it (candle's and
/// our GEMMs) runs on a pool of as many threads as the CPU has, at the same priority.
pub fn spawn_low_priority<T, F>(name: &str, job: F) -> std::io::Result<JoinHandle<T>>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    let prefix = name.to_string();
    let pool = rayon::ThreadPoolBuilder::new()
        .thread_name(move |i| format!("{prefix}-{i}"))
        .start_handler(|_| lower_this_thread())
        .build()
        .map_err(std::io::Error::other)?;
    std::thread::Builder::new()
        .name(name.to_string())
        .spawn(move || {
            lower_this_thread();
            pool.install(job)
        })
}

/// Raises the calling thread's nice value (Linux keeps one per thread); elsewhere a no-op.
fn lower_this_thread() {
    #[cfg(target_os = "linux")]
    {
        // SAFETY: plain syscalls on the calling thread's own id; failure only leaves the priority as is.
        let result = unsafe {
            libc::setpriority(
                libc::PRIO_PROCESS,
                libc::gettid() as libc::id_t,
                BACKGROUND_NICE,
            )
        };
        if result != 0 {
            tracing::debug!(
                error = %std::io::Error::last_os_error(),
                "could not lower a background thread's priority"
            );
        }
    }
}

/// The calling thread's nice value (Linux), for checks.
#[cfg(target_os = "linux")]
pub fn this_thread_nice() -> i32 {
    // SAFETY: reads the calling thread's own priority.
    unsafe { libc::getpriority(libc::PRIO_PROCESS, libc::gettid() as libc::id_t) }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    #[test]
    fn job_and_its_rayon_work_run_niced() {
        let before = this_thread_nice();
        let (outer, inner) = spawn_low_priority("test-bg", || {
            let inner: Vec<i32> = rayon::broadcast(|_| this_thread_nice());
            (this_thread_nice(), inner)
        })
        .unwrap()
        .join()
        .unwrap();
        assert_eq!(outer, BACKGROUND_NICE.max(before));
        assert_eq!(inner.len(), rayon::current_num_threads());
        assert!(
            inner.iter().all(|&n| n == BACKGROUND_NICE.max(before)),
            "{inner:?}"
        );
        assert_eq!(this_thread_nice(), before, "the caller keeps its priority");
    }
}
