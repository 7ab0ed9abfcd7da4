//! The science library's integration tests, one module per subject, in one test
//! binary: one link instead of one per file. Run one subject with
//! `cargo test -p deasim --test science nystrom::` (its module path).

mod acceptability;
mod accuracy;
mod architecture;
mod biaxial;
mod chaos;
mod circuit;
mod constant_mass;
mod docs;
mod envelope;
mod extremes;
mod fitting;
mod fuzz;
mod load;
mod lockstep;
mod nystrom;
mod outcomes;
mod pareto;
mod permittivity;
mod physical;
mod physics;
mod ranking;
mod sensitivity;
mod solvers;
mod tolerance;
mod viscoelastic;
