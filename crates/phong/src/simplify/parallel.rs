//! How the simplifier uses the thread pool: the smallest parallel task, and a second thread
//! kept awake beside a call.

use std::sync::atomic::{AtomicBool, Ordering};

/// Items per parallel task at least: smaller steps run on one thread, since on a busy machine
/// a task stolen by a thread that is then descheduled stalls the whole step.
pub(super) const MIN_TASK: usize = 8192;

/// Runs `work` on a thread of the pool, so that its serial steps run where the parallel ones
/// do (the data stays in that core's caches), with another thread kept awake beside it (taking
/// part in the parallel steps, and yielding its core between them): the simplifier alternates
/// short serial and parallel steps (tens per call), and a pool thread that fell asleep in a
/// serial step takes tens of microseconds to wake for the next parallel one.
pub(super) fn with_spinner<T: Send>(work: impl FnOnce() -> T + Send) -> T {
    let done = AtomicBool::new(false);
    let (result, ()) = rayon::join(
        || {
            // Set on the way out, also when `work` panics (the join waits for the spinner
            // before it passes the panic on).
            let _done = SetOnDrop(&done);
            work()
        },
        || {
            while !done.load(Ordering::Acquire) {
                // Takes part in the parallel steps' work as it appears, and otherwise gives its
                // core to whatever else wants it: on a busy machine a pure spin would take time
                // from the work itself.
                if rayon::yield_now() != Some(rayon::Yield::Executed) {
                    std::thread::yield_now();
                }
            }
        },
    );
    result
}

/// Sets its flag when dropped.
struct SetOnDrop<'a>(&'a AtomicBool);

impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}
