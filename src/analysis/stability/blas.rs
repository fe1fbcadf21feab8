//! OpenBLAS, which clarabel's PSD cones call for their small eigenproblems (n ≤ 30), runs them
//! single-threaded here. With its default of one thread per core, the idle threads spin on
//! `sched_yield` between calls: on the 2-core machine of benches/README.md the sampled-data
//! assessment of simulation 5 took 181 ms with them and 136 ms without.
//!
//! The system OpenBLAS also starts its worker threads when it is loaded, before `main`, and each
//! spins on `sched_yield` for its first ~0.1 s (OpenBLAS's thread timeout) whether or not BLAS is
//! ever called. [`release_idle_threads`] ends them; the binary calls it first thing
//! (benches/README.md, "What the profiles led to").

use std::sync::Once;

extern "C" {
    /// OpenBLAS's thread-count setter (cblas.h); linked through `openblas-src`.
    fn openblas_set_num_threads(num_threads: std::ffi::c_int);
    /// OpenBLAS's thread-pool shutdown (driver/others/blas_server.c, exported for its fork
    /// handling): wakes each worker with the exit command and joins it.
    fn blas_thread_shutdown_() -> std::ffi::c_int;
}

static ONCE: Once = Once::new();

/// Sets OpenBLAS to one thread, once per process, before the first SDP.
pub(crate) fn single_threaded() {
    // SAFETY: the setter takes a plain integer and only stores the thread count; it is called
    // once, before any solve of this process uses OpenBLAS.
    ONCE.call_once(|| unsafe { openblas_set_num_threads(1) });
}

/// Sets OpenBLAS to one thread and ends the worker threads it started when it was loaded, so
/// that they do not spin beside the process' own threads. Call it before any other thread of
/// the process uses BLAS, at most once: later BLAS calls run on the calling thread (one thread
/// set, so OpenBLAS never hands work to a pool), and [`single_threaded`] does nothing more.
pub fn release_idle_threads() {
    ONCE.call_once(|| {
        // SAFETY: called before any BLAS work of this process (the caller's contract); the
        // setter stores the count, then the shutdown joins the idle workers, which hold no work.
        unsafe {
            openblas_set_num_threads(1);
            blas_thread_shutdown_();
        }
    });
}
