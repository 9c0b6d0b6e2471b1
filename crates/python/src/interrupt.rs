//! Long calls stay interruptible. Python runs its signal handlers (Ctrl-C's `KeyboardInterrupt`)
//! only on the main thread holding the GIL, so a call that computes for seconds with the GIL
//! released must come back for it now and then: rows are computed in slices of about
//! [`SLICE`], and runs on a thread of their own while the caller checks for signals every
//! [`SLICE`].

use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::{Duration, Instant};

use pyo3::prelude::*;

use crate::error;

/// Work between two checks for signals. Ctrl-C is seen within about this; and re-acquiring the
/// GIL from a busy Python thread costs up to one switch interval (5 ms), a quarter of it.
pub const SLICE: Duration = Duration::from_millis(20);

/// Rows computed between two looks at the clock: reading it costs about 20 ns, a sixteenth of
/// the cheapest row (a planar arm's forward dynamics).
const ROWS_PER_CLOCK: usize = 16;

/// `step(k)` for every k in 0..n, in order, with the GIL released, signals checked between
/// slices (a signal's exception, e.g. `KeyboardInterrupt`, ends the loop). The first error of
/// `step` ends it too, as a `SpacearmError`. A call of one row never touches the GIL again.
pub fn each_row<F>(py: Python<'_>, n: usize, mut step: F) -> PyResult<()>
where
    F: FnMut(usize) -> Result<(), String> + Send,
{
    let mut k = 0;
    while k < n {
        let slice = py.detach(|| -> Result<usize, String> {
            let start = Instant::now();
            let mut k = k;
            while k < n {
                step(k)?;
                k += 1;
                if k.is_multiple_of(ROWS_PER_CLOCK) && start.elapsed() >= SLICE {
                    break;
                }
            }
            Ok(k)
        });
        k = slice.map_err(error)?;
        if k < n {
            py.check_signals()?;
        }
    }
    Ok(())
}

/// What a background job leaves for its caller.
struct Job<T> {
    /// Raised when the caller has gone (a signal): the work stops at its next look at it.
    stop: AtomicBool,
    result: Mutex<Option<std::thread::Result<T>>>,
    done: Condvar,
}

/// `work` on a thread of its own, while the caller waits with the GIL released and checks for
/// signals every [`SLICE`]. On a signal the caller returns its exception at once and `work` is
/// told to stop (its `stop` flag): what it is doing then (one run of a sweep) ends in the
/// background and is dropped. A panic of `work` is the caller's.
pub fn in_background<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&AtomicBool) -> T + Send + 'static,
{
    let job = Arc::new(Job {
        stop: AtomicBool::new(false),
        result: Mutex::new(None),
        done: Condvar::new(),
    });
    let worker = job.clone();
    std::thread::Builder::new()
        .name("spacearm-job".into())
        .spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| work(&worker.stop)));
            *worker.result.lock().unwrap_or_else(PoisonError::into_inner) = Some(r);
            worker.done.notify_all();
        })
        .map_err(|e| error(format!("cannot start a thread for the work: {e}")))?;
    loop {
        let finished = py.detach(|| {
            let r = job.result.lock().unwrap_or_else(PoisonError::into_inner);
            let (mut r, _) = job
                .done
                .wait_timeout_while(r, SLICE, |r| r.is_none())
                .unwrap_or_else(PoisonError::into_inner);
            r.take()
        });
        match finished {
            Some(Ok(t)) => return Ok(t),
            Some(Err(panic)) => resume_unwind(panic),
            None => {
                if let Err(e) = py.check_signals() {
                    job.stop.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
        }
    }
}
