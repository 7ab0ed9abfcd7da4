//! The NSGA-II engine: generations handed out by `ask`, results taken by `tell`,
//! elitist selection by rank and crowding, and the archive of the best designs.

use super::dominance::{crowding_distance, non_dominated_sort};
use super::variation::{offspring, sample};
use super::{Design, Evaluation, Gene, Individual, Settings};
use crate::base::error::{Error, Result};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// NSGA-II as an ask/tell engine (see the [module docs](super) for the algorithm,
/// the conventions and the replay guarantee).
///
/// # Example
/// ```
/// use deasim::design::pareto::{Evaluation, Nsga2, Settings, Variable};
///
/// // Schaffer's problem: min (x², (x − 2)²), front x ∈ [0, 2].
/// let mut settings = Settings::new(vec![Variable::linear("x", -10.0, 10.0)], 2);
/// settings.population = 40;
/// settings.generations = 40;
/// settings.seed = 1;
/// let mut nsga = Nsga2::new(settings).unwrap();
/// while !nsga.finished() {
///     let designs = nsga.ask();                      // evaluate these, in any order
///     let evals = designs
///         .iter()
///         .map(|x| Evaluation::feasible(vec![x[0] * x[0], (x[0] - 2.0).powi(2)]))
///         .collect();
///     nsga.tell(evals).unwrap();                     // in the order of `designs`
/// }
/// assert!(nsga.front().iter().all(|d| (-0.01..=2.01).contains(&d.x[0])));
/// ```
#[derive(Debug, Clone)]
pub struct Nsga2 {
    /// The settings, checked.
    settings: Settings,
    /// The variables as the operators see them.
    genes: Vec<Gene>,
    /// The generation `ask` hands out and `tell` expects (= generations told).
    generation: usize,
    /// Pₜ: the population after the last `tell` (empty before the first).
    population: Vec<Individual>,
    /// The search coordinates of the current generation, once drawn.
    pending: Option<Vec<Vec<f64>>>,
    /// The feasible designs no evaluated design dominates, in order of evaluation.
    archive: Vec<Design>,
    /// Evaluations told so far.
    evaluations: usize,
}

impl Nsga2 {
    /// An engine for `settings`, at generation 0.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] or [`Error::InvalidValue`] naming the setting to change:
    /// no variables, a variable with max ≤ min, a log-scale variable with min ≤ 0,
    /// zero levels, two variables with one name, no objective, an odd population or
    /// one below 4, zero generations, a probability outside [0, 1], a negative or
    /// non-finite distribution index.
    pub fn new(settings: Settings) -> Result<Self> {
        settings.check()?;
        let genes = settings.variables.iter().map(|v| v.gene()).collect();
        Ok(Nsga2 {
            settings,
            genes,
            generation: 0,
            population: Vec::new(),
            pending: None,
            archive: Vec::new(),
            evaluations: 0,
        })
    }

    /// The settings the engine runs with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The generation [`ask`](Self::ask) hands out and [`tell`](Self::tell)
    /// expects: 0 at the start, the number of generations told so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// Whether all `generations` have been told.
    pub fn finished(&self) -> bool {
        self.generation >= self.settings.generations
    }

    /// The number of evaluations told so far (failed ones included).
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The designs of the current generation: `population` vectors of one value per
    /// variable, in the variables' units (a level as `f64`), in the order
    /// [`tell`](Self::tell) wants their evaluations. Asking again before telling
    /// gives the same designs; a finished run gives none.
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        if self.finished() {
            return Vec::new();
        }
        let genes = self.draw();
        genes.iter().map(|g| self.decode(g)).collect()
    }

    /// Takes the evaluations of the current generation's designs, in the order
    /// [`ask`](Self::ask) gave them, selects the next population and moves on to
    /// the next generation. Telling without asking first is allowed (a resumed run
    /// re-tells recorded evaluations: the designs are drawn again, the same).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] if the run is finished, if the number of evaluations
    /// is not the population size, or if an evaluation has another number of
    /// objectives than the settings. Nothing changes on an error.
    pub fn tell(&mut self, evals: Vec<Evaluation>) -> Result<()> {
        let generations = self.settings.generations;
        if self.finished() {
            return Err(Error::out_of_range(
                "generation",
                self.generation as f64,
                &format!(
                    "the run finished after {generations} generations, there is nothing more to tell \
                     (to go on, run again with more generations: the first {generations} replay the same)"
                ),
            ));
        }
        let n = self.settings.population;
        if evals.len() != n {
            return Err(Error::out_of_range(
                "evaluations",
                evals.len() as f64,
                &format!(
                    "must be {n}, one per design of generation {}, in the order ask() gave them",
                    self.generation
                ),
            ));
        }
        let m = self.settings.objectives;
        if let Some((i, e)) = evals
            .iter()
            .enumerate()
            .find(|(_, e)| e.objectives.len() != m)
        {
            return Err(Error::out_of_range(
                &format!(
                    "evaluation {i} of generation {}: objectives",
                    self.generation
                ),
                e.objectives.len() as f64,
                &format!("must hold {m} values, one per objective (NaN for a failed evaluation)"),
            ));
        }
        let genes = self.draw();
        self.pending = None;
        let children: Vec<Individual> = genes
            .into_iter()
            .zip(evals)
            .map(|(genes, evaluation)| Individual {
                x: self.decode(&genes),
                evaluation,
                rank: 0,
                crowding: 0.0,
                genes,
            })
            .collect();
        for child in &children {
            self.archive_insert(child);
        }
        let mut combined = std::mem::take(&mut self.population);
        combined.extend(children);
        self.population = select(combined, n);
        self.evaluations += n;
        self.generation += 1;
        Ok(())
    }

    /// The current population Pₜ (after the last [`tell`](Self::tell); empty
    /// before the first), with each individual's rank and crowding distance, in
    /// order of rank.
    pub fn population(&self) -> &[Individual] {
        &self.population
    }

    /// The archive: the feasible designs that no design evaluated so far (in any
    /// generation, survivor or not) constrained-dominates, in order of evaluation.
    ///
    /// This is the best approximation of the Pareto front the run has seen — never
    /// worse and usually denser than the final population's first front (filter
    /// [`population`](Self::population) by `rank == 0` and feasibility for that).
    /// Failed and infeasible designs never enter; of designs with equal objective
    /// vectors the first evaluated is kept. It is unbounded: at most every feasible
    /// evaluation, in practice a few per generation on a continuous front.
    pub fn front(&self) -> &[Design] {
        &self.archive
    }

    /// The search coordinates of the current generation, drawn from its stream on
    /// first use.
    fn draw(&mut self) -> Vec<Vec<f64>> {
        if let Some(p) = &self.pending {
            return p.clone();
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed);
        rng.set_stream(self.generation as u64);
        let batch = if self.generation == 0 {
            (0..self.settings.population)
                .map(|_| self.genes.iter().map(|g| sample(&mut rng, g)).collect())
                .collect()
        } else {
            offspring(
                &mut rng,
                &self.genes,
                &self.population,
                (
                    self.settings.crossover_probability,
                    self.settings.crossover_eta,
                ),
                (
                    self.settings.mutation_probability(),
                    self.settings.mutation_eta,
                ),
            )
        };
        self.pending = Some(batch.clone());
        batch
    }

    /// Search coordinates → a design in the variables' units.
    fn decode(&self, genes: &[f64]) -> Vec<f64> {
        self.settings
            .variables
            .iter()
            .zip(genes)
            .map(|(v, &y)| v.decode(y))
            .collect()
    }

    /// Adds a feasible design to the archive unless one there is at least as good
    /// in every objective; drops those it dominates.
    fn archive_insert(&mut self, child: &Individual) {
        if !child.evaluation.is_feasible() {
            return;
        }
        let f = &child.evaluation.objectives;
        let weakly = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x <= y);
        if self
            .archive
            .iter()
            .any(|d| weakly(&d.evaluation.objectives, f))
        {
            return;
        }
        self.archive
            .retain(|d| !weakly(f, &d.evaluation.objectives));
        self.archive.push(Design {
            x: child.x.clone(),
            evaluation: child.evaluation.clone(),
            generation: self.generation,
        });
    }
}

/// Elitist selection (Deb et al. 2002, §III-C): the `n` best of `combined` by
/// front, the last front cut by descending crowding distance (ties by position).
/// Sets each survivor's rank and crowding (computed over its whole front).
fn select(combined: Vec<Individual>, n: usize) -> Vec<Individual> {
    let evals: Vec<Evaluation> = combined.iter().map(|i| i.evaluation.clone()).collect();
    let mut chosen: Vec<(usize, usize, f64)> = Vec::with_capacity(n);
    for (rank, front) in non_dominated_sort(&evals).iter().enumerate() {
        if chosen.len() >= n {
            break;
        }
        let crowding = crowding_distance(&evals, front);
        let mut members: Vec<(usize, f64)> = front.iter().copied().zip(crowding).collect();
        if chosen.len() + members.len() > n {
            members.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            members.truncate(n - chosen.len());
            members.sort_by_key(|&(i, _)| i);
        }
        chosen.extend(members.into_iter().map(|(i, c)| (i, rank, c)));
    }
    let mut slots: Vec<Option<Individual>> = combined.into_iter().map(Some).collect();
    chosen
        .into_iter()
        .map(|(i, rank, crowding)| {
            let mut ind = slots[i].take().expect("each index is chosen once");
            ind.rank = rank;
            ind.crowding = crowding;
            ind
        })
        .collect()
}
