//! # deasim — dynamic design of pre-stretched dielectric elastomer actuators
//!
//! A lumped-parameter dynamic model of an equi-biaxially pre-stretched dielectric
//! elastomer actuator (DEA), after Wu, Cole & Wongratanaphisan, *Actuators* 2026,
//! 15, 252, with its own error-controlled solvers, performance indicators and spectra.
//!
//! ## Conventions (read these once)
//! - **SI units** everywhere: m, s, V, Hz, Pa, kg/m³, F/m. Unit strings (`40mm`)
//!   are parsed by [`units`] at the edges.
//! - **λ is the thickness stretch** λ₃ relative to the undeformed film; the
//!   in-plane stretches are λ₁ = λ₂ = λ^(−1/2). The pre-stretched film starts at
//!   λ = λₚ^(−2) (0.390625 for λₚ = 1.6). λ < 1 is compression (thinning).
//! - **L₀ and H₀ are half-dimensions** of the 2L₀ × 2L₀ × 2H₀ film (the paper's
//!   one-eighth model). **V₀ is the one-eighth-model voltage**: the field is
//!   E = V₀/H₀, and the physical voltage across the full thickness 2H₀ is 2V₀.
//! - **Stresses are nominal** (per reference area), tension positive.
//! - **Energies** are those of the one-eighth model, J.
//! - **Spectra** are single-sided amplitudes of λ − mean, in units of λ, ascending
//!   frequency from 0 Hz ([`spectrum`]).
//!
//! ## Example
//! ```
//! use deasim::simulate::{simulate, Case};
//! use deasim::model::Preload;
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
//! In layers, each using only those before it (tested by `tests/architecture.rs`):
//! - [`error`] (typed errors); [`interrupt`] (the process-wide stop request that
//!   every solver loop reads); [`units`] (unit strings), [`input`] (bounded reading
//!   of input files, "did you mean", TOML positions), [`interpolant`] (piecewise
//!   Chebyshev interpolants on a stretch's floating-point bits), [`drive`] (waveforms),
//!   [`solver`] (RK4, DOPRI5, DOP853, turning points), [`spectrum`], [`ranking`]
//!   (the radar-chart ranking of a study's designs) and [`acceptability`] (SMAA:
//!   how much of that ranking survives unknown weights); [`lyapunov`] (the largest
//!   Lyapunov exponent by Benettin's method on the variational equations) and
//!   [`regime`] (steady, periodic, quasi-periodic or chaotic; the attractor's
//!   statistics);
//!   [`pareto`] (NSGA-II with constraint domination as an ask/tell engine; hypervolume);
//! - [`material`] (Ogden and invariant laws, Maxwell branches, presets, files),
//!   [`indicators`] (As, Mp, Ts, λmax, λmin);
//! - [`prestretch`] (s(λₚ) and its inverse), [`statics`] (static curve, pull-in),
//!   [`envelope`] (dynamic pull-in by the energy method, breakdown, rupture, loss
//!   of tension: the failure envelope),
//!   [`fitting`] (a law fitted to measured stress–stretch curves);
//! - [`model`] (Eq. 19, energies: the equi-biaxial 1-DOF model);
//! - [`nystrom_form`] (Eq. 19 in a coordinate of constant mass, for the
//!   Runge–Kutta–Nyström pairs);
//! - [`viscoelastic`] (Maxwell branches), [`biaxial`] (unequal pre-stretch, 2 DOF),
//!   [`circuit`] (the film charged through a source resistance, with leakage);
//! - [`case`] (a run's input, its key table, builder and limits); [`sensitivity`]
//!   (Sobol' indices by Saltelli sampling, Morris elementary effects);
//! - [`dynamics`] (one trait over the three dynamic models, one dispatcher);
//! - [`simulate`] (one run) and [`work`] (its cost, estimated before it starts;
//!   a run that would exhaust its step budget is refused), [`critical`] (the critical amplitude of a drive, by
//!   bisection), [`response`] (frequency sweeps), [`bifurcation`]
//!   (the regime over one or two keys: bifurcation diagrams, regime maps);
//! - [`study`] (parameter studies); [`optimize`] (a multi-objective design problem
//!   over a study's baseline, solved by [`pareto`]).
//!
//! ## Features
//! - `test-utils`: the solver test systems with known solutions
//!   (`solver::test_systems`: harmonic, square-forced, falling, blow-up), for
//!   integration tests and benches (the crate's own tests enable it).

#![warn(missing_docs)]

pub mod acceptability;
pub mod biaxial;
pub mod bifurcation;
pub mod case;
pub mod circuit;
pub mod critical;
pub mod drive;
pub mod dynamics;
pub mod envelope;
pub mod error;
pub mod fitting;
pub mod indicators;
pub mod input;
pub mod interpolant;
pub mod interrupt;
pub mod lyapunov;
pub mod material;
pub mod model;
pub mod nystrom_form;
pub mod optimize;
pub mod pareto;
pub mod physical;
pub mod prestretch;
pub mod ranking;
pub mod regime;
pub mod response;
pub mod sensitivity;
pub mod simulate;
pub mod solver;
pub mod spectrum;
pub mod statics;
pub mod study;
pub mod units;
pub mod viscoelastic;
pub mod work;

pub use error::{Error, Result};
