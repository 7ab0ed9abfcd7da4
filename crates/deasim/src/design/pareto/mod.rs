//! Multi-objective optimisation by NSGA-II with constraint domination, as an
//! ask/tell engine (Deb, Pratap, Agarwal & Meyarivan, "A fast and elitist
//! multiobjective genetic algorithm: NSGA-II", *IEEE Trans. Evol. Comput.* 6(2),
//! 182–197, 2002).
//!
//! The optimiser never calls a model: [`Nsga2::ask`] hands out the designs of the
//! current generation (in the variables' own units), the caller evaluates them —
//! in parallel, through a journal, in any order — and gives the results back, in
//! the order of the designs, to [`Nsga2::tell`].
//!
//! ```
//! use deasim::design::pareto::{Evaluation, Nsga2, Settings, Variable};
//!
//! // min (x, y) subject to x + y ≥ 1, written g = 1 − x − y ≤ 0.
//! let variables = vec![Variable::linear("x", 0.0, 1.0), Variable::linear("y", 0.0, 1.0)];
//! let mut settings = Settings::new(variables, 2);
//! settings.population = 20;
//! settings.generations = 30;
//! let mut nsga = Nsga2::new(settings).unwrap();
//! while !nsga.finished() {
//!     let evals = nsga
//!         .ask()
//!         .iter()
//!         .map(|d| Evaluation::from_constraints(vec![d[0], d[1]], &[1.0 - d[0] - d[1]]))
//!         .collect();
//!     nsga.tell(evals).unwrap();
//! }
//! for design in nsga.front() {
//!     assert!(design.x[0] + design.x[1] >= 1.0);
//! }
//! ```
//!
//! ## Conventions
//! - **All objectives are minimised**; the caller negates an objective to be
//!   maximised.
//! - **Constraints** gᵢ(x) ≤ 0 enter as one number, the violation
//!   CV = Σᵢ max(0, gᵢ) ([`Evaluation::from_constraints`]); CV ≤ 0 is feasible.
//! - **A failed evaluation** (any non-finite objective, or a violation of NaN or
//!   +∞; [`Evaluation::failed`] makes one) counts as infeasible with CV = +∞:
//!   worse than any design with a finite violation, and never in
//!   [`Nsga2::front`].
//! - **Generations** are numbered from 0: generation 0 is the initial uniform
//!   sample, generation g ≥ 1 the offspring of the population after g − 1. A run of
//!   `generations = G` evaluates G batches of `population` designs.
//! - **Variables** ([`Variable`]): a *linear* variable is searched on [min, max]; a
//!   *log* variable on [ln min, ln max] (so it is sampled log-uniformly and
//!   mutated by factors, not by increments); a *levels* variable (a discrete choice
//!   such as a material index) takes the values 0, 1, …, k − 1, handed out as
//!   `f64`. SBX and polynomial mutation act on a levels variable's continuous
//!   relaxation [−½, k − ½] and the result is rounded to the nearest level (each
//!   level owns the unit interval around it, so the ends are as likely as the
//!   middle); a mutated level moves to a uniformly drawn *other* level.
//!
//! ## The algorithm
//! **Generation 0**: N designs drawn uniformly (in the search coordinates above).
//!
//! **Generation g ≥ 1** (N offspring from the population Pₜ of N):
//! 1. *Binary tournaments* under the crowded comparison ≺ₙ: i ≺ₙ j if
//!    rank(i) < rank(j), or the ranks are equal and crowding(i) > crowding(j); a
//!    tie is a coin toss. The 2N entrants are two random permutations of Pₜ end to
//!    end (each individual enters exactly two tournaments).
//! 2. *Simulated binary crossover* (SBX, Deb & Agrawal 1995, bounded form of Deb's
//!    code) of each pair of winners with probability p_c; then each variable with
//!    probability ½. For parents y₁ < y₂ on [y_L, y_U], u ~ U(0, 1) and each side
//!    with β = 1 + 2(y₁ − y_L)/(y₂ − y₁) (lower) or 1 + 2(y_U − y₂)/(y₂ − y₁)
//!    (upper), α = 2 − β^−(η_c+1),
//!
//!    β_q = (uα)^(1/(η_c+1))            if u ≤ 1/α,
//!    β_q = (1/(2 − uα))^(1/(η_c+1))    otherwise,
//!
//!    c₁ = ½[(y₁ + y₂) − β_q(y₂ − y₁)],  c₂ = ½[(y₁ + y₂) + β_q(y₂ − y₁)],
//!
//!    clipped to the bounds, and given to the two children in a random order.
//! 3. *Polynomial mutation* (Deb & Goyal 1996, bounded form) of each variable with
//!    probability p_m: with δ₁ = (y − y_L)/(y_U − y_L), δ₂ = (y_U − y)/(y_U − y_L)
//!    and r ~ U(0, 1),
//!
//!    δ_q = [2r + (1 − 2r)(1 − δ₁)^(η_m+1)]^(1/(η_m+1)) − 1            if r < ½,
//!    δ_q = 1 − [2(1 − r) + 2(r − ½)(1 − δ₂)^(η_m+1)]^(1/(η_m+1))      otherwise,
//!
//!    y ← clip(y + δ_q (y_U − y_L)).
//!
//! **Selection** (after the offspring Qₜ are told): Rₜ = Pₜ ∪ Qₜ (2N designs) is
//! sorted into fronts F₁, F₂, … by the fast non-dominated sort
//! ([`non_dominated_sort`]) under *constraint domination*
//! ([`constrained_dominates`]): i dominates j if
//! - i is feasible and j is not; or
//! - both are infeasible and CV(i) < CV(j); or
//! - both are feasible and i Pareto-dominates j (no objective larger, one smaller).
//!
//! Pₜ₊₁ takes whole fronts while they fit and fills the rest from the next front
//! by descending *crowding distance* ([`crowding_distance`]): for each objective m,
//! with the front sorted by f_m, the extremes get +∞ and an interior member i adds
//!
//!    (f_m(i+1) − f_m(i−1)) / (f_m^max − f_m^min).
//!
//! Ties of crowding are broken by position in Rₜ (parents first), so the selection
//! is a function of its inputs. Rank (0 for F₁) and crowding (computed over the
//! whole front in Rₜ, as in the paper) are kept for the next tournaments.
//!
//! ## Determinism and exact replay
//! The random numbers of generation g come from one stream,
//! `ChaCha8Rng::seed_from_u64(seed)` with `set_stream(g)`, drawn in a fixed order.
//! The designs of generation g are therefore a function of the seed and of the
//! evaluations told for generations 0 … g − 1 only: a run resumed from a journal
//! (a new [`Nsga2`] with the same [`Settings`], told the recorded evaluations of
//! generations 0 … g − 1) asks exactly the same bits for generation g, whatever
//! thread count or order evaluated them. Nothing else (time, addresses, hash
//! order) enters.
//!
//! ## Defaults ([`Settings::new`])
//! population N = 100, generations 250, seed 0, p_c = 0.9, η_c = 15 (pymoo's
//! default; the paper uses 20), p_m = 1/n (n variables), η_m = 20.
//!
//! ## Also here
//! [`hypervolume_2d`] and [`hypervolume`] (any number of objectives, by slicing):
//! the measure of the region a set of points dominates up to a reference point, for
//! judging and reporting fronts.

mod dominance;
mod hypervolume;
mod nsga2;
mod variation;

pub use dominance::{constrained_dominates, crowding_distance, non_dominated_sort};
pub use hypervolume::{hypervolume, hypervolume_2d};
pub use nsga2::Nsga2;

use crate::base::error::{Error, Result};
use crate::base::math;

// How a continuous variable is searched: `Linear` on [min, max] itself (sampled
// uniformly, mutated by increments), `Log` on [ln min, ln max] (min > 0: sampled
// log-uniformly, mutated by factors; for quantities spanning decades). The scale of a
// sensitivity factor's range, so that a `[vary]` range means the same to both.
use crate::design::space::Scale;

/// The values a variable can take.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Domain {
    /// A real number in [min, max], searched on the given scale.
    Continuous {
        /// Lower bound, in the variable's units.
        min: f64,
        /// Upper bound, in the variable's units (> min).
        max: f64,
        /// Linear or logarithmic search.
        scale: Scale,
    },
    /// One of `count` levels 0, 1, …, count − 1 (a discrete choice: a material
    /// index, a number of layers). Handed out as the level as `f64`.
    Levels {
        /// Number of levels (≥ 1).
        count: usize,
    },
}

/// One design variable: a name (for reports and messages) and its domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The variable's name as the user spells it (`thickness`, `material`).
    pub name: String,
    /// Its values.
    pub domain: Domain,
}

impl Variable {
    /// A real variable on [min, max], searched linearly.
    pub fn linear(name: &str, min: f64, max: f64) -> Self {
        Variable {
            name: name.to_string(),
            domain: Domain::Continuous {
                min,
                max,
                scale: Scale::Linear,
            },
        }
    }

    /// A real variable on [min, max] (0 < min < max), searched on ln x.
    pub fn log(name: &str, min: f64, max: f64) -> Self {
        Variable {
            name: name.to_string(),
            domain: Domain::Continuous {
                min,
                max,
                scale: Scale::Log,
            },
        }
    }

    /// A discrete choice among `count` levels 0 … count − 1.
    pub fn levels(name: &str, count: usize) -> Self {
        Variable {
            name: name.to_string(),
            domain: Domain::Levels { count },
        }
    }

    /// Whether `x` (in the variable's units) is one of its values.
    pub fn contains(&self, x: f64) -> bool {
        match self.domain {
            Domain::Continuous { min, max, .. } => (min..=max).contains(&x),
            Domain::Levels { count } => x.fract() == 0.0 && (0.0..count as f64).contains(&x),
        }
    }

    /// Checks the bounds, naming the variable and saying what to change.
    fn check(&self) -> Result<()> {
        let name = format!("variable '{}'", self.name);
        match self.domain {
            Domain::Continuous { min, max, scale } => {
                if !min.is_finite() {
                    return Err(Error::out_of_range(
                        &format!("{name}: min"),
                        min,
                        "must be a finite number",
                    ));
                }
                if !(max.is_finite() && max > min) {
                    return Err(Error::out_of_range(
                        &format!("{name}: max"),
                        max,
                        &format!(
                            "must be a finite number > min = {} (a fixed value is not a variable: leave it out)",
                            crate::base::error::number(min)
                        ),
                    ));
                }
                if scale == Scale::Log && min <= 0.0 {
                    return Err(Error::out_of_range(
                        &format!("{name}: min"),
                        min,
                        "must be > 0 for a log-scale variable (use a linear scale, or a positive lower bound)",
                    ));
                }
            }
            Domain::Levels { count } => {
                if count == 0 {
                    return Err(Error::out_of_range(
                        &format!("{name}: levels"),
                        0.0,
                        "must be ≥ 1",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The coordinate the operators act on.
    fn gene(&self) -> Gene {
        match self.domain {
            Domain::Continuous {
                min,
                max,
                scale: Scale::Linear,
            } => Gene::Continuous {
                lower: min,
                upper: max,
            },
            Domain::Continuous {
                min,
                max,
                scale: Scale::Log,
            } => Gene::Continuous {
                lower: math::ln(min),
                upper: math::ln(max),
            },
            Domain::Levels { count } => Gene::Discrete { count },
        }
    }

    /// A search coordinate back in the variable's units (exp for a log scale,
    /// clamped so that rounding never leaves [min, max]).
    fn decode(&self, y: f64) -> f64 {
        match self.domain {
            Domain::Continuous {
                min,
                max,
                scale: Scale::Log,
            } => math::exp(y).clamp(min, max),
            Domain::Continuous { min, max, .. } => y.clamp(min, max),
            Domain::Levels { .. } => y,
        }
    }
}

/// A variable as the variation operators see it: continuous on its search bounds
/// (ln-bounds for a log variable), or discrete.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Gene {
    /// A real coordinate on [lower, upper].
    Continuous { lower: f64, upper: f64 },
    /// A level in 0..count.
    Discrete { count: usize },
}

impl Gene {
    /// Whether `y` is in the gene's domain.
    #[cfg(test)]
    fn contains(&self, y: f64) -> bool {
        match *self {
            Gene::Continuous { lower, upper } => (lower..=upper).contains(&y),
            Gene::Discrete { count } => y.fract() == 0.0 && (0.0..count as f64).contains(&y),
        }
    }
}

/// The result of evaluating one design.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The objective values, all to be minimised. Any non-finite value marks a
    /// failed evaluation.
    pub objectives: Vec<f64>,
    /// The constraint violation CV = Σᵢ max(0, gᵢ) for constraints gᵢ ≤ 0: 0 (or
    /// less) is feasible; +∞ or NaN marks a failed evaluation.
    pub violation: f64,
}

impl Evaluation {
    /// An evaluation of an unconstrained (or feasible) design.
    pub fn feasible(objectives: Vec<f64>) -> Self {
        Evaluation {
            objectives,
            violation: 0.0,
        }
    }

    /// An evaluation with the violation summed from constraint values gᵢ, each
    /// satisfied when ≤ 0: CV = Σᵢ max(0, gᵢ) (a NaN gᵢ makes CV NaN: failed).
    pub fn from_constraints(objectives: Vec<f64>, constraints: &[f64]) -> Self {
        let violation = constraints
            .iter()
            .map(|&g| if g.is_nan() { f64::NAN } else { g.max(0.0) })
            .sum();
        Evaluation {
            objectives,
            violation,
        }
    }

    /// A failed evaluation (the model did not run, or returned no number) of a
    /// problem with `objectives` objectives: NaN objectives, CV = +∞.
    pub fn failed(objectives: usize) -> Self {
        Evaluation {
            objectives: vec![f64::NAN; objectives],
            violation: f64::INFINITY,
        }
    }

    /// Whether the evaluation failed: a non-finite objective, or a violation of
    /// NaN or +∞ (domination treats all of these alike, as CV = +∞).
    pub fn is_failed(&self) -> bool {
        self.violation.is_nan()
            || self.violation == f64::INFINITY
            || self.objectives.iter().any(|f| !f.is_finite())
    }

    /// Whether the design is feasible: not failed and CV ≤ 0.
    pub fn is_feasible(&self) -> bool {
        !self.is_failed() && self.violation <= 0.0
    }
}

/// What to optimise and how: the problem (variables, number of objectives) and the
/// algorithm's parameters. [`Settings::new`] gives the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The design variables (at least one).
    pub variables: Vec<Variable>,
    /// The number of objectives M (≥ 1), all minimised.
    pub objectives: usize,
    /// Population size N: designs per generation (even, ≥ 4). Default 100.
    pub population: usize,
    /// Number of generations G (≥ 1), generation 0 (the initial sample) included:
    /// G·N evaluations in all. Default 250.
    pub generations: usize,
    /// Seed of the random streams. Default 0.
    pub seed: u64,
    /// Probability p_c that a pair of parents is crossed, in [0, 1]. Default 0.9.
    pub crossover_probability: f64,
    /// SBX distribution index η_c ≥ 0 (larger: children nearer their parents).
    /// Default 15.
    pub crossover_eta: f64,
    /// Probability p_m that a variable of a child is mutated, in [0, 1]; `None`
    /// for 1/n with n variables (the default).
    pub mutation_probability: Option<f64>,
    /// Polynomial mutation distribution index η_m ≥ 0. Default 20.
    pub mutation_eta: f64,
}

impl Settings {
    /// The settings for `variables` and `objectives` objectives with the defaults:
    /// N = 100, G = 250, seed 0, p_c = 0.9, η_c = 15, p_m = 1/n, η_m = 20.
    pub fn new(variables: Vec<Variable>, objectives: usize) -> Self {
        Settings {
            variables,
            objectives,
            population: 100,
            generations: 250,
            seed: 0,
            crossover_probability: 0.9,
            crossover_eta: 15.0,
            mutation_probability: None,
            mutation_eta: 20.0,
        }
    }

    /// p_m as used: the given probability, or 1/n.
    pub fn mutation_probability(&self) -> f64 {
        self.mutation_probability
            .unwrap_or(1.0 / self.variables.len().max(1) as f64)
    }

    /// Checks every setting, naming the one to change.
    fn check(&self) -> Result<()> {
        if self.variables.is_empty() {
            return Err(Error::out_of_range(
                "variables",
                0.0,
                "need at least one design variable",
            ));
        }
        for (i, v) in self.variables.iter().enumerate() {
            v.check()?;
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(Error::invalid(
                    "variables",
                    &v.name,
                    "each variable needs its own name (this one appears twice)",
                ));
            }
        }
        if self.objectives == 0 {
            return Err(Error::out_of_range(
                "objectives",
                0.0,
                "need at least one objective",
            ));
        }
        if self.population < 4 || self.population % 2 != 0 {
            return Err(Error::out_of_range(
                "population",
                self.population as f64,
                "must be even and ≥ 4 (offspring come in pairs; 100 is usual)",
            ));
        }
        if self.generations == 0 {
            return Err(Error::out_of_range(
                "generations",
                0.0,
                "must be ≥ 1 (generation 0 is the initial sample)",
            ));
        }
        let probability = |name: &str, p: f64| {
            if (0.0..=1.0).contains(&p) {
                Ok(())
            } else {
                Err(Error::out_of_range(
                    name,
                    p,
                    "must be a probability in [0, 1]",
                ))
            }
        };
        probability("crossover_probability", self.crossover_probability)?;
        probability("mutation_probability", self.mutation_probability())?;
        let eta = |name: &str, e: f64| {
            if e.is_finite() && e >= 0.0 {
                Ok(())
            } else {
                Err(Error::out_of_range(
                    name,
                    e,
                    "must be a finite number ≥ 0 (15–20 is usual; larger keeps children nearer their parents)",
                ))
            }
        };
        eta("crossover_eta", self.crossover_eta)?;
        eta("mutation_eta", self.mutation_eta)?;
        Ok(())
    }
}

/// A member of the current population.
#[derive(Debug, Clone, PartialEq)]
pub struct Individual {
    /// The design, in the variables' units (a level as `f64`).
    pub x: Vec<f64>,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Its non-domination rank: 0 for the first front F₁.
    pub rank: usize,
    /// Its crowding distance in its front (+∞ at the front's extremes).
    pub crowding: f64,
    /// The search coordinates (ln x for a log variable).
    genes: Vec<f64>,
}

/// An evaluated design of the archive [`Nsga2::front`].
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The design, in the variables' units.
    pub x: Vec<f64>,
    /// Its evaluation (always feasible).
    pub evaluation: Evaluation,
    /// The generation that evaluated it.
    pub generation: usize,
}

#[cfg(test)]
mod tests {
    use super::variation::{mutate, sample, sbx};
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_log_variable_is_searched_on_ln_x_and_decodes_inside_its_bounds() {
        let v = Variable::log("thickness", 1e-6, 1e-2);
        let g = v.gene();
        let (lower, upper) = (math::ln(1e-6f64), math::ln(1e-2f64));
        assert_eq!(g, Gene::Continuous { lower, upper });
        // The ends of the search interval decode to the bounds, never past them.
        assert!(v.contains(v.decode(lower)) && v.contains(v.decode(upper)));
        assert!((v.decode(lower) / 1e-6 - 1.0).abs() < 1e-14);
        assert!((v.decode(upper) / 1e-2 - 1.0).abs() < 1e-14);
        // Sampled log-uniformly: a quarter of the draws per decade.
        let mut r = ChaCha8Rng::seed_from_u64(1);
        let n = 40_000;
        let mut decades = [0usize; 4];
        for _ in 0..n {
            let x = v.decode(sample(&mut r, &g));
            assert!(v.contains(x));
            decades[((math::log10(x) + 6.0).floor() as usize).min(3)] += 1;
        }
        for d in decades {
            assert!((d as f64 / n as f64 - 0.25).abs() < 0.01, "{decades:?}");
        }
    }

    #[test]
    fn offspring_of_log_variables_stay_in_bounds_and_mutate_by_factors() {
        let vars = [
            Variable::log("a", 1e-6, 1e-2),
            Variable::log("b", 0.5, 2.0),
            Variable::levels("m", 5),
        ];
        let genes: Vec<Gene> = vars.iter().map(|v| v.gene()).collect();
        let mut r = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..5000 {
            let p1: Vec<f64> = genes.iter().map(|g| sample(&mut r, g)).collect();
            let p2: Vec<f64> = genes.iter().map(|g| sample(&mut r, g)).collect();
            let (mut c1, mut c2) = sbx(&mut r, &genes, &p1, &p2, 1.0, 15.0);
            mutate(&mut r, &genes, &mut c1, 1.0, 20.0);
            mutate(&mut r, &genes, &mut c2, 1.0, 20.0);
            for c in [&c1, &c2] {
                for ((y, g), v) in c.iter().zip(&genes).zip(&vars) {
                    assert!(g.contains(*y), "{y} outside {g:?}");
                    assert!(v.contains(v.decode(*y)), "{} = {}", v.name, v.decode(*y));
                }
            }
        }
        // A mutation at the lower bound moves by a factor, not by a step of the
        // linear width (which would jump straight to ~1e-3 for `a`).
        let mut ratios = Vec::new();
        for _ in 0..2000 {
            let mut y = [math::ln(1e-6f64), 0.0, 0.0];
            mutate(&mut r, &genes[..1], &mut y[..1], 1.0, 20.0);
            ratios.push(vars[0].decode(y[0]) / 1e-6);
        }
        ratios.sort_by(f64::total_cmp);
        let median = ratios[ratios.len() / 2];
        assert!((1.0..10.0).contains(&median), "median factor {median}");
    }

    #[test]
    fn levels_are_whole_numbers_in_range() {
        let v = Variable::levels("material", 3);
        assert!(v.contains(0.0) && v.contains(2.0));
        assert!(!v.contains(3.0) && !v.contains(1.5) && !v.contains(-1.0));
        assert_eq!(v.gene(), Gene::Discrete { count: 3 });
    }
}
