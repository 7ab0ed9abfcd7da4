//! # deasim — dynamic design of pre-stretched dielectric elastomer actuators
//!
//! A lumped-parameter dynamic model of an equi-biaxially pre-stretched dielectric
//! elastomer actuator (DEA), after Wu, Cole & Wongratanaphisan, *Actuators* 2026,
//! 15, 252, with its own error-controlled solvers, performance indicators and spectra.
//!
//! ## Conventions (read these once)
//! - **SI units** everywhere: m, s, V, Hz, Pa, kg/m³, F/m. Unit strings (`40mm`)
//!   are parsed by [`base::units`] at the edges.
//! - **λ is the thickness stretch** λ₃ relative to the undeformed film; the
//!   in-plane stretches are λ₁ = λ₂ = λ^(−1/2). The pre-stretched film starts at
//!   λ = λₚ^(−2) (0.390625 for λₚ = 1.6). λ < 1 is compression (thinning).
//! - **L₀ and H₀ are half-dimensions** of the 2L₀ × 2L₀ × 2H₀ film (the paper's
//!   one-eighth model). **V₀ is the one-eighth-model voltage**: the field is
//!   E = V₀/H₀, and the physical voltage across the full thickness 2H₀ is 2V₀.
//! - **Stresses are nominal** (per reference area), tension positive.
//! - **Energies** are those of the one-eighth model, J.
//! - **Spectra** are single-sided amplitudes of λ − mean, in units of λ, ascending
//!   frequency from 0 Hz ([`numerics::spectrum`]).
//!
//! ## Example
//! ```
//! use deasim::run::case::Case;
//! use deasim::run::simulate::simulate;
//! use deasim::physics::model::Preload;
//!
//! let mut case = Case::paper_baseline();          // VHB4910, λp = 1.6, 10 kV, 10 Hz sine
//! case.duration = 0.2;
//! case.preload = Preload::Released;               // the film let go at t = 0
//! let sim = simulate(&case).unwrap();
//! let ind = sim.indicators.unwrap();
//! assert!(ind.lambda_max > 1.9);                  // swings far above λ = 1
//! ```
//!
//! ## Modules
//! Six layers, each using only those before it (asserted by `tests/architecture.rs`,
//! which prints the order):
//! - [`base`]: errors, the stop request, unit strings, bounded input reading;
//! - [`numerics`]: ODE solvers and their step control, interpolants, Lyapunov
//!   exponents, spectra — nothing of actuators;
//! - [`physics`]: materials, pre-stretch, drives, statics and failure limits, the
//!   equations of motion (equi-biaxial, constant-mass form, viscoelastic, biaxial,
//!   circuit);
//! - [`run`]: one case — its keys, the model dispatcher, the run, its indicators,
//!   regime and physical outputs;
//! - [`analysis`]: critical amplitude, frequency response, bifurcation and regime
//!   maps, material fitting;
//! - [`design`]: parameter spaces, studies, sensitivity, ranking, SMAA, NSGA-II
//!   (generic: base and parameter spaces only) and optimisation.
//!
//! ## Features
//! - `test-utils`: the solver test systems with known solutions
//!   (`solver::test_systems`: harmonic, square-forced, falling, blow-up), for
//!   integration tests and benches (the crate's own tests enable it).

#![warn(missing_docs)]

pub mod analysis;
pub mod base;
pub mod design;
pub mod numerics;
pub mod physics;
pub mod run;

pub use base::error::{Error, Result};
