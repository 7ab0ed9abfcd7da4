//! Parameter spaces: how a range of a design parameter maps the unit interval.
//!
//! A factor over [a, b] is drawn or searched through a unit coordinate u ∈ [0, 1]:
//! linearly, x = a + u (b − a), or logarithmically, x = a (b/a)ᵘ (a > 0, uniform in
//! log x). Shared by the sensitivity samplers and the Pareto search, so that a
//! `[vary]` range means the same to both. Uses nothing else of the crate.

/// How a range maps the unit interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// x = a + u (b − a).
    Linear,
    /// x = a (b/a)ᵘ (a > 0): uniform in log x.
    Log,
}

impl Scale {
    /// The name in study files (`linear`, `log`).
    pub fn name(self) -> &'static str {
        match self {
            Scale::Linear => "linear",
            Scale::Log => "log",
        }
    }
}
