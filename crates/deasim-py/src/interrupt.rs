//! Long computations with the GIL released, that Ctrl-C can stop.
//!
//! The work runs on a scoped thread while the calling thread, without the GIL,
//! wakes every [`POLL`] to take the GIL briefly, run Python's signal handlers and a
//! progress callback. A `KeyboardInterrupt` (or an exception from the callback) sets
//! the work's stop flag: the work ends early its own way (a study journals the cases
//! that finish and stops) and the exception is returned beside its result. A
//! `KeyboardInterrupt` also stops the integrations running
//! ([`deasim::base::interrupt::request`]), within a step: a single long run ends at once.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// How often the calling thread checks for signals and reports progress.
pub const POLL: Duration = Duration::from_millis(50);

/// Runs `work` with the GIL released; `poll` runs with the GIL every [`POLL`] after
/// Python's signal handlers, and once at the end. An error of either sets `stop` and
/// is returned with the work's result (the first one only).
pub fn run<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
    mut poll: impl FnMut(Python<'_>) -> PyResult<()> + Send,
) -> (T, Option<PyErr>) {
    // A request left from an earlier call must not stop this one.
    deasim::base::interrupt::reset();
    py.detach(|| {
        std::thread::scope(|scope| {
            let handle = scope.spawn(work);
            let mut pending: Option<PyErr> = None;
            let mut check = |pending: &mut Option<PyErr>, signals: bool| {
                if pending.is_some() {
                    return;
                }
                let r = Python::attach(|py| {
                    if signals {
                        py.check_signals()
                            .inspect_err(|_| deasim::base::interrupt::request())?;
                    }
                    poll(py)
                });
                if let Err(e) = r {
                    stop.store(true, Ordering::SeqCst);
                    *pending = Some(e);
                }
            };
            while !handle.is_finished() {
                std::thread::sleep(POLL);
                check(&mut pending, true);
            }
            check(&mut pending, false);
            let out = match handle.join() {
                Ok(out) => out,
                Err(panic) => std::panic::resume_unwind(panic),
            };
            // Nor must it outlive this call (planning a study checks it too).
            deasim::base::interrupt::reset();
            (out, pending)
        })
    })
}

/// Runs one long library call (a simulation, a regime analysis, a frequency sweep)
/// with the GIL released and Ctrl-C live: a `KeyboardInterrupt` stops its
/// integrations within a step and is raised here; the call's own error becomes a
/// `DeasimError`.
pub fn long<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> deasim::Result<T> + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    match run(py, &stop, work, |_| Ok(())) {
        (_, Some(interrupt)) => Err(interrupt),
        (out, None) => out.map_err(crate::errors::input),
    }
}
