//! The run layer: one case, from its keys to its results.
//!
//! A run's input, its key table, builder and limits ([`case`]), the one dispatcher
//! over the dynamic models ([`dynamics`]), the cost of a run estimated before it
//! starts ([`work`]), one run ([`simulate`]) and what it yields: the performance
//! indicators As, Mp, Ts, λmax, λmin ([`indicators`]), the dynamic regime (steady,
//! periodic, quasi-periodic or chaotic; [`regime`]) and the whole film's physical
//! outputs in SI units ([`physical`]). Uses only the layers below: [`crate::base`],
//! [`crate::numerics`], [`crate::physics`].

pub mod case;
pub mod dynamics;
pub mod indicators;
pub mod physical;
pub mod regime;
pub mod simulate;
pub mod work;
