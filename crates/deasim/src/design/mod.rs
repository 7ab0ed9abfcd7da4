//! The design layer: many cases, and the choice between them.
//!
//! Parameter ranges and their scales ([`space`]), parameter studies ([`study`]),
//! sensitivity analysis (Sobol' indices by Saltelli sampling, Morris elementary
//! effects: [`sensitivity`]), the radar-chart ranking of the paper's design method
//! ([`ranking`]) and how much of it survives unknown weights (SMAA:
//! [`acceptability`]), NSGA-II with constraint domination and the hypervolume
//! ([`pareto`], generic: it uses only [`crate::base`] and [`space`]) and a
//! multi-objective design problem over a study's baseline ([`optimize`]). The top
//! layer: it may use every layer below.

pub mod acceptability;
pub mod optimize;
pub mod pareto;
pub mod ranking;
pub mod sensitivity;
pub mod space;
pub mod study;
