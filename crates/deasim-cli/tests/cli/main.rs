//! The command line's integration tests, one module per subject, in one test binary:
//! one link instead of one per file. They run the `deasim` binary cargo built for
//! them (`common`). Run one subject with `cargo test -p deasim-cli --test cli golden::`.

mod common;

mod acceptability;
mod bifurcation;
mod circuit;
mod cli;
mod docs;
mod envelope;
mod figures;
mod film;
mod fit;
mod golden;
mod hostile;
mod nystrom;
mod optimize;
mod sensitivity;
mod shards;
mod study;
mod trust;
