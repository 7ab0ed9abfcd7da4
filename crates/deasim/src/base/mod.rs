//! The base layer: what every other layer stands on, and no physics.
//!
//! Typed errors ([`error`]), the process-wide stop request that every long loop reads
//! ([`interrupt`]), elementary functions with the same bits on every platform
//! ([`math`]), unit strings ([`units`]: `40mm` → 0.04) and the bounded reading of
//! input files with "did you mean" and TOML positions ([`input`]). Uses nothing else
//! of the crate.

pub mod error;
pub mod input;
pub mod interrupt;
pub mod math;
pub mod units;
