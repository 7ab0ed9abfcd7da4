//! Stopping a long computation from outside it: Ctrl-C, SIGTERM, Python's
//! `KeyboardInterrupt`.
//!
//! One process-wide request, like the signal it answers: [`request`] sets it (a
//! single atomic store, safe in a signal handler), every solver loop reads it once
//! per step (a relaxed atomic load: nothing of a run's arithmetic depends on it),
//! and a run that sees it ends with [`crate::numerics::solver::FailureKind::Interrupted`],
//! which [`crate::run::simulate::simulate`] and the drivers above it report as
//! [`crate::Error::Interrupted`] — never as a result. The request stays set until
//! [`reset`]: a front end clears it before a new top-level call (the Python package
//! does before each call; the CLI runs one command and never does).

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every running computation of this process to stop at its next step.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Whether a stop has been requested since the last [`reset`].
#[inline]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Clears the request (before a new top-level computation starts).
pub fn reset() {
    REQUESTED.store(false, Ordering::SeqCst);
}
