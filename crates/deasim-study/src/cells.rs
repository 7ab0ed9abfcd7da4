//! How numbers are written in deasim's CSV cells, for `#[serde(serialize_with = …)]`:
//! [`display`] is Rust's shortest round-trip decimal (`0.04`, `30`), the form of
//! parameters and scores; [`exponent`] is the same digits in scientific form
//! (`4e-2`, `2.27e0`), the form of computed signals. Both read back to the same f64.

use serde::Serializer;

/// `x` as Rust's `Display` writes it.
pub fn display<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(x)
}

/// `x` as Rust's `{:e}` writes it.
pub fn exponent<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(&format_args!("{x:e}"))
}
