//! The analysis layer: questions answered by running cases.
//!
//! The critical amplitude of a drive by bisection ([`critical`]), frequency sweeps up
//! and down ([`response`]), the regime over one or two keys: bifurcation diagrams and
//! regime maps ([`bifurcation`]), and a material law fitted to measured
//! stress–stretch curves ([`fitting`]). Uses only the layers below.

pub mod bifurcation;
pub mod critical;
pub mod fitting;
pub mod response;
