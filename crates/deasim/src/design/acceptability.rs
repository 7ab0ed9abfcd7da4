//! Rankings that survive unknown weights: stochastic multicriteria acceptability
//! analysis (SMAA; Lahdelma, Hokkanen & Salminen, *EJOR* 106, 1998, and SMAA-2,
//! Lahdelma & Salminen, *Oper. Res.* 49, 2001) of the radar-chart design method
//! ([`crate::design::ranking`]).
//!
//! The design method ranks rows by S(w) = Σⱼ wⱼ r̂ⱼ with one weight vector w. The
//! paper does not state its weights; SMAA asks instead which rankings hold for *most*
//! weights. Weights are drawn uniformly from the weight simplex
//! W = { w ∈ ℝ⁵ : wⱼ ≥ 0, Σ wⱼ = 1 } (optionally cut by per-indicator bounds
//! loⱼ ≤ wⱼ ≤ hiⱼ), each draw ranks the rows as [`crate::design::ranking::rank`] would with
//! those weights, and the shares of draws are tallied.
//!
//! ## Scopes
//! As in [`crate::design::ranking`], per scope of rows normalised together
//! ([`crate::design::ranking::normalize`], scored by [`crate::design::ranking::weighted_score`]):
//! - each **parameter group** (the rows normalised within their group: "which value
//!   of this parameter is best", the paper's Section 3.3);
//! - the **global** ranking (all rows normalised together, Fig. 10h).
//!
//! ## Indices, for row i of a scope of m rows, over N draws w⁽ᵏ⁾
//! - **rank acceptability** bᵢʳ = #{k : rank(i, w⁽ᵏ⁾) = r} / N, r = 1 … m; Σᵣ bᵢʳ = 1
//!   and Σᵢ bᵢʳ = 1;
//! - **first-rank acceptability** bᵢ¹: the share of weights for which row i is best;
//! - **mean rank** Σᵣ r bᵢʳ;
//! - **central weight vector** wᵢᶜ = mean of the w⁽ᵏ⁾ for which i ranks first (the
//!   "typical" weights that favour it); absent when i is never first;
//! - **confidence factor** pᵢᶜ (SMAA-2): the share of indicator realisations for
//!   which i ranks first when weighted with its own central weights wᵢᶜ. It measures
//!   whether the indicator values are accurate enough to tell the rows apart, so it
//!   is only computed under indicator noise ([`SmaaSettings::indicator_noise`]).
//!   Without noise the indicators are exact and pᵢᶜ ∈ {0, 1}; since S is linear in
//!   w, the set of weights that make i first is convex and its centroid wᵢᶜ lies in
//!   it, so pᵢᶜ would be 1 for every row that is ever first: it carries no
//!   information and is left out (`None`).
//!
//! ## Drawing weights uniformly on the simplex
//! Sorted uniforms: with u₍₁₎ ≤ … ≤ u₍₄₎ four independent U[0, 1) numbers sorted,
//! the spacings s = (u₍₁₎, u₍₂₎ − u₍₁₎, u₍₃₎ − u₍₂₎, u₍₄₎ − u₍₃₎, 1 − u₍₄₎) are
//! uniform on W: the order statistics of n − 1 uniforms have the constant density
//! (n − 1)! on { 0 ≤ u₍₁₎ ≤ … ≤ u₍ₙ₋₁₎ ≤ 1 }, and the spacings are a linear map of
//! determinant 1 of them, so their density is constant on W too (the spacings are
//! Dirichlet(1, …, 1)). This is Lahdelma's own method; it uses only comparisons and
//! subtractions (no logarithm, whose last bit depends on the platform's libm, as
//! normalised exponentials would), so the same seed gives the same weights on
//! every platform. Each wⱼ then has the marginal Beta(1, 4): mean 1/5, variance
//! 4/150.
//!
//! **Bounds.** Lower bounds are met exactly by an affine map: w = lo + (1 − Σ lo) s,
//! uniform on { w ∈ W : w ≥ lo } (a scaled copy of W). Upper bounds are met by
//! rejection: a draw with some wⱼ > hiⱼ is discarded. Refused, with the numbers:
//! loⱼ > hiⱼ, bounds outside [0, 1], Σ lo > 1 or Σ hi < 1 (no weights sum to 1), and
//! upper bounds that leave less than [`MIN_ACCEPTANCE`] of the lower-bounded simplex
//! (measured on [`PILOT_DRAWS`] draws of a separate stream before any weight is
//! used); the attempts are capped at [`MAX_ATTEMPTS_PER_SAMPLE`] per sample.
//!
//! ## Indicator noise
//! With `indicator_noise = σ`, each draw also multiplies every indicator value x of
//! every row by a relative Gaussian factor, x' = x (1 + σ z), z ~ N(0, 1)
//! independent (missing values stay missing; failed rows stay failed), normalises
//! the perturbed rows again and then ranks: how much of the ranking survives
//! measurement-level changes. The factor is not truncated (for σ ≤ 1 it is negative
//! with probability Φ(−1/σ), 2.9e-7 at σ = 0.2). σ = 0 gives exactly the results
//! without noise (x · 1 = x), apart from the confidence factors, which noise enables.
//!
//! ## Ties, failed rows, NaN
//! Rows with equal S are ranked by case id, lower first — the order of
//! [`crate::design::ranking::rank`]. Under random weights ties have probability 0 except
//! between rows with equal normalised indicators (identical designs, two failed rows,
//! a group whose values are all equal): of those the lower id always takes the better
//! rank. Failed rows score 0 on every axis, as in [`crate::design::ranking`]. Scores are
//! those of [`crate::design::ranking::normalize`] and [`crate::design::ranking::weighted_score`]:
//! finite and in [0, 1] for any indicator values (non-finite values, also those a
//! noise factor overflows to ±inf, count as missing), so NaN never enters a tally.
//!
//! ## Determinism
//! One seeded ChaCha8 generator ([`rand_chacha::ChaCha8Rng::seed_from_u64`]) with
//! separate streams for the weights, the noise and the pilot draws: the weights of
//! draw k do not depend on whether noise is on, and the same seed gives the same bits.
//! The draws run in sequence (no threads), so results do not depend on the machine.
//! The confidence factors reuse the noise realisations of the main draws (the noise
//! stream restarted).

use crate::base::error::{number, Error, Result};
use crate::design::ranking::{normalize, weighted_score, DesignSettings, Indicator, Row, AXES};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Draws of weights when none is asked for.
pub const DEFAULT_SAMPLES: usize = 10_000;

/// Most draws: the acceptabilities' standard error is then below
/// 0.5/√10⁶ = 0.0005, more than any ranking question needs.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Largest relative indicator noise σ.
pub const MAX_NOISE: f64 = 1.0;

/// Smallest share of the lower-bounded simplex the upper bounds must leave.
pub const MIN_ACCEPTANCE: f64 = 1e-3;

/// Draws of the pilot that measures the share the upper bounds leave.
pub const PILOT_DRAWS: usize = 20_000;

/// Cap on the rejection attempts per accepted sample (reached only if the pilot's
/// estimate was far off).
pub const MAX_ATTEMPTS_PER_SAMPLE: u64 = 10_000;

/// The ChaCha streams of one seed.
const WEIGHT_STREAM: u64 = 0;
const NOISE_STREAM: u64 = 1;
const PILOT_STREAM: u64 = 2;

/// How the weights (and, optionally, the indicators) are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmaaSettings {
    /// Number of weight draws N (1 to [`MAX_SAMPLES`]).
    pub samples: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// Per indicator (in [`Indicator::ALL`] order), the bounds [lo, hi] of its
    /// normalised weight (weights sum to 1); [0, 1] leaves it free.
    pub bounds: [[f64; 2]; AXES],
    /// Relative Gaussian noise σ on every indicator value (0 to [`MAX_NOISE`]);
    /// `None`: the indicators are exact.
    pub indicator_noise: Option<f64>,
}

impl Default for SmaaSettings {
    fn default() -> Self {
        SmaaSettings {
            samples: DEFAULT_SAMPLES,
            seed: 1,
            bounds: [[0.0, 1.0]; AXES],
            indicator_noise: None,
        }
    }
}

impl SmaaSettings {
    /// Checks the number of draws, the bounds (each in [0, 1], lo ≤ hi, Σ lo ≤ 1 ≤
    /// Σ hi) and the noise. Whether the upper bounds leave enough of the simplex is
    /// checked by [`WeightSampler::new`].
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(Error::out_of_range(
                "weight_samples",
                self.samples as f64,
                &format!(
                    "at least 1 and at most {MAX_SAMPLES} (the acceptabilities' standard error is then below 0.0005)"
                ),
            ));
        }
        if let Some(s) = self.indicator_noise {
            if !(s.is_finite() && (0.0..=MAX_NOISE).contains(&s)) {
                return Err(Error::out_of_range(
                    "indicator_noise",
                    s,
                    "a relative standard deviation from 0 to 1 (0.02 is 2 %)",
                ));
            }
        }
        check_bounds(&self.bounds)
    }

    /// The settings of `samples` draws (`None`: [`DEFAULT_SAMPLES`]) from `seed`,
    /// with the weight `bounds` (`As=0.1..0.5,Mp=..0.3`; empty: free) and the
    /// relative `indicator_noise`, checked: what `deasim rank` and Python's
    /// `Study.acceptability` both build.
    pub fn from_options(
        samples: Option<usize>,
        seed: u64,
        bounds: &str,
        indicator_noise: Option<f64>,
    ) -> Result<SmaaSettings> {
        let mut s = SmaaSettings {
            samples: samples.unwrap_or(DEFAULT_SAMPLES),
            seed,
            indicator_noise,
            ..Default::default()
        };
        if bounds.trim().is_empty() {
            s.validate()?;
        } else {
            // One list, so that an indicator bounded twice is refused.
            s.set_bounds(bounds)?;
        }
        Ok(s)
    }

    /// Applies `As=0.1..0.5,Mp=..0.3,Ts=0.2..` to the bounds (an empty end is 0 or
    /// 1), then checks them ([`SmaaSettings::validate`]).
    pub fn set_bounds(&mut self, spec: &str) -> Result<()> {
        let mut seen: Vec<Indicator> = Vec::new();
        let mut any = false;
        for piece in spec.split(',').filter(|p| !p.trim().is_empty()) {
            any = true;
            let (name, range) = piece.split_once('=').ok_or_else(|| {
                Error::invalid(
                    "weight_bounds",
                    piece.trim(),
                    "expected NAME=LO..HI, e.g. As=0.1..0.5",
                )
            })?;
            let ind = indicator(name)?;
            if seen.contains(&ind) {
                return Err(Error::invalid(
                    "weight_bounds",
                    spec,
                    &format!("{} is given twice", ind.name()),
                ));
            }
            seen.push(ind);
            let (lo, hi) = range.split_once("..").ok_or_else(|| {
                Error::invalid(
                    "weight_bounds",
                    piece.trim(),
                    "expected NAME=LO..HI, e.g. As=0.1..0.5 (an empty end is 0 or 1: As=0.2..)",
                )
            })?;
            let end = |t: &str, default: f64| -> Result<f64> {
                let t = t.trim();
                if t.is_empty() {
                    return Ok(default);
                }
                t.parse::<f64>().map_err(|_| {
                    Error::invalid(
                        "weight_bounds",
                        piece.trim(),
                        &format!("'{t}' is not a number"),
                    )
                })
            };
            self.bounds[axis(ind)] = [end(lo, 0.0)?, end(hi, 1.0)?];
        }
        if !any {
            return Err(Error::invalid(
                "weight_bounds",
                spec,
                "expected NAME=LO..HI pairs separated by commas, e.g. As=0.1..0.5,Mp=0..0.3",
            ));
        }
        self.validate()
    }
}

/// The indicator named `name`, or an error with the closest name.
fn indicator(name: &str) -> Result<Indicator> {
    name.parse().map_err(|_| {
        let names: Vec<&str> = Indicator::ALL.iter().map(|i| i.name()).collect();
        let lower: Vec<String> = names.iter().map(|n| n.to_ascii_lowercase()).collect();
        let lower_refs: Vec<&str> = lower.iter().map(String::as_str).collect();
        let hint = crate::base::input::suggest(&name.trim().to_ascii_lowercase(), &lower_refs)
            .and_then(|l| lower_refs.iter().position(|c| *c == l))
            .map(|k| format!("did you mean {}? ", names[k]))
            .unwrap_or_default();
        Error::invalid(
            "weight_bounds",
            name.trim(),
            &format!(
                "unknown indicator; {hint}expected one of {}",
                names.join(", ")
            ),
        )
    })
}

fn axis(ind: Indicator) -> usize {
    Indicator::ALL
        .iter()
        .position(|i| *i == ind)
        .expect("every indicator is an axis")
}

/// `As=0.1..0.5, Mp=0..0.3` of the bounds that are not [0, 1].
fn bounds_text(bounds: &[[f64; 2]; AXES]) -> String {
    let set: Vec<String> = Indicator::ALL
        .iter()
        .zip(bounds)
        .filter(|(_, b)| **b != [0.0, 1.0])
        .map(|(i, b)| format!("{}={}..{}", i.name(), number(b[0]), number(b[1])))
        .collect();
    if set.is_empty() {
        "none".into()
    } else {
        set.join(",")
    }
}

fn check_bounds(bounds: &[[f64; 2]; AXES]) -> Result<()> {
    for (ind, [lo, hi]) in Indicator::ALL.iter().zip(bounds) {
        let text = format!("{}={}..{}", ind.name(), number(*lo), number(*hi));
        if !(lo.is_finite()
            && hi.is_finite()
            && (0.0..=1.0).contains(lo)
            && (0.0..=1.0).contains(hi))
        {
            return Err(Error::invalid(
                "weight_bounds",
                &text,
                "weights are shares of 1: bounds must lie in [0, 1]",
            ));
        }
        if lo > hi {
            return Err(Error::invalid(
                "weight_bounds",
                &text,
                &format!(
                    "the lower bound {} exceeds the upper bound {}",
                    number(*lo),
                    number(*hi)
                ),
            ));
        }
    }
    let sum_lo: f64 = bounds.iter().map(|b| b[0]).sum();
    let sum_hi: f64 = bounds.iter().map(|b| b[1]).sum();
    if sum_lo > 1.0 {
        return Err(Error::invalid(
            "weight_bounds",
            &bounds_text(bounds),
            &format!(
                "the lower bounds sum to {} > 1: no weights summing to 1 meet them",
                number(sum_lo)
            ),
        ));
    }
    if sum_hi < 1.0 {
        return Err(Error::invalid(
            "weight_bounds",
            &bounds_text(bounds),
            &format!(
                "the upper bounds sum to {} < 1: no weights summing to 1 meet them",
                number(sum_hi)
            ),
        ));
    }
    Ok(())
}

/// Weights drawn uniformly from the (bounded) simplex, one vector per
/// [`WeightSampler::draw`] (the method in the module docs).
#[derive(Debug, Clone)]
pub struct WeightSampler {
    rng: ChaCha8Rng,
    lo: [f64; AXES],
    hi: [f64; AXES],
    /// 1 − Σ lo: the scale of the lower-bounded simplex.
    span: f64,
    /// Whether any upper bound cuts the lower-bounded simplex.
    rejects: bool,
    attempts: u64,
    accepted: u64,
    bounds: [[f64; 2]; AXES],
}

/// Sorted-uniform spacings: a point uniform on the simplex.
fn simplex_point(rng: &mut ChaCha8Rng) -> [f64; AXES] {
    let mut u = [0.0; AXES - 1];
    for x in &mut u {
        *x = rng.random::<f64>();
    }
    u.sort_unstable_by(f64::total_cmp);
    let mut s = [0.0; AXES];
    let mut prev = 0.0;
    for (j, x) in u.iter().enumerate() {
        s[j] = x - prev;
        prev = *x;
    }
    s[AXES - 1] = 1.0 - prev;
    s
}

impl WeightSampler {
    /// A sampler of the `bounds` (per indicator [lo, hi]) seeded with `seed`; refuses
    /// bounds that leave no weights or less than [`MIN_ACCEPTANCE`] of the
    /// lower-bounded simplex (measured on [`PILOT_DRAWS`] draws of its own stream).
    pub fn new(bounds: &[[f64; 2]; AXES], seed: u64) -> Result<Self> {
        check_bounds(bounds)?;
        let lo = bounds.map(|b| b[0]);
        let hi = bounds.map(|b| b[1]);
        let span = 1.0 - lo.iter().sum::<f64>();
        // An upper bound cuts { w ≥ lo, Σ w = 1 } when it is below lo + span.
        let rejects = (0..AXES).any(|j| hi[j] < lo[j] + span);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(WEIGHT_STREAM);
        let sampler = WeightSampler {
            rng,
            lo,
            hi,
            span,
            rejects,
            attempts: 0,
            accepted: 0,
            bounds: *bounds,
        };
        if rejects {
            let mut pilot = ChaCha8Rng::seed_from_u64(seed);
            pilot.set_stream(PILOT_STREAM);
            let hits = (0..PILOT_DRAWS)
                .filter(|_| sampler.inside(&sampler.shift(simplex_point(&mut pilot))))
                .count();
            if (hits as f64) < MIN_ACCEPTANCE * PILOT_DRAWS as f64 {
                return Err(sampler.too_little(hits as u64, PILOT_DRAWS as u64));
            }
        }
        Ok(sampler)
    }

    fn shift(&self, s: [f64; AXES]) -> [f64; AXES] {
        std::array::from_fn(|j| self.lo[j] + self.span * s[j])
    }

    fn inside(&self, w: &[f64; AXES]) -> bool {
        w.iter().zip(&self.hi).all(|(w, hi)| w <= hi)
    }

    fn too_little(&self, hits: u64, attempts: u64) -> Error {
        let lower_share = self.span.powi(AXES as i32 - 1);
        Error::invalid(
            "weight_bounds",
            &bounds_text(&self.bounds),
            &format!(
                "the bounds leave too little of the weight simplex: {hits} of {attempts} draws above the lower bounds met the upper bounds, about {} of the simplex (the lower bounds keep {}); at least {} of the draws must: widen the upper bounds",
                number(lower_share * hits as f64 / attempts as f64),
                number(lower_share),
                number(MIN_ACCEPTANCE)
            ),
        )
    }

    /// The next weight vector (Σ = 1 up to rounding, every bound met).
    pub fn draw(&mut self) -> Result<[f64; AXES]> {
        loop {
            if self.attempts >= MAX_ATTEMPTS_PER_SAMPLE * (self.accepted + 1) {
                return Err(self.too_little(self.accepted, self.attempts));
            }
            self.attempts += 1;
            let s = simplex_point(&mut self.rng);
            let w = self.shift(s);
            if !self.rejects || self.inside(&w) {
                self.accepted += 1;
                return Ok(w);
            }
        }
    }

    /// Candidates drawn so far (accepted and rejected).
    pub fn attempts(&self) -> u64 {
        self.attempts
    }
}

/// Which rows were normalised and ranked together.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Scope {
    /// The rows of one parameter group, normalised within the group.
    Group(String),
    /// All rows, normalised together.
    Global,
}

impl Scope {
    /// `parameter` or `global` (the `scope` column of the files).
    pub fn kind(&self) -> &'static str {
        match self {
            Scope::Group(_) => "parameter",
            Scope::Global => "global",
        }
    }
}

/// The acceptability indices of one row in one scope.
#[derive(Debug, Clone, PartialEq)]
pub struct RowAcceptability {
    /// Case id.
    pub id: usize,
    /// Parameter group.
    pub group: String,
    /// Value label.
    pub label: String,
    /// bᵢʳ for r = 1 … m (m rows in the scope): the share of draws in which the row
    /// takes rank r.
    pub rank_acceptability: Vec<f64>,
    /// Σᵣ r bᵢʳ.
    pub mean_rank: f64,
    /// Mean of the weights (in [`Indicator::ALL`] order) for which the row ranks
    /// first; `None` if it never does.
    pub central_weights: Option<[f64; AXES]>,
    /// SMAA-2 confidence factor (under indicator noise only; `None` without noise
    /// or when the row is never first).
    pub confidence: Option<f64>,
    /// Its rank with the [`DesignSettings`]' own weights and exact indicators (what
    /// [`crate::design::ranking::rank`] gives).
    pub deterministic_rank: usize,
}

impl RowAcceptability {
    /// First-rank acceptability bᵢ¹: the share of weights for which the row is best.
    pub fn first_rank(&self) -> f64 {
        self.rank_acceptability.first().copied().unwrap_or(0.0)
    }
}

/// The acceptabilities of one scope's rows (in input order).
#[derive(Debug, Clone, PartialEq)]
pub struct ScopeAcceptability {
    /// The scope.
    pub scope: Scope,
    /// Its rows, in input order.
    pub rows: Vec<RowAcceptability>,
}

impl ScopeAcceptability {
    /// The row most often first (ties: the better deterministic rank).
    pub fn most_often_first(&self) -> Option<&RowAcceptability> {
        self.rows.iter().max_by(|a, b| {
            a.first_rank()
                .total_cmp(&b.first_rank())
                .then(b.deterministic_rank.cmp(&a.deterministic_rank))
        })
    }
}

/// The result of [`smaa`].
#[derive(Debug, Clone, PartialEq)]
pub struct Smaa {
    /// One scope per parameter group (order of first appearance).
    pub groups: Vec<ScopeAcceptability>,
    /// All rows together.
    pub global: ScopeAcceptability,
    /// The settings the draws used.
    pub settings: SmaaSettings,
    /// Weight candidates drawn (more than `samples` when upper bounds reject some).
    pub attempts: u64,
}

/// Rows of one scope (indices into the input) and its tallies.
struct Tally {
    scope: Scope,
    members: Vec<usize>,
    /// counts[i][r]: draws in which member i took rank r + 1.
    counts: Vec<Vec<u64>>,
    /// Σ of the weights of the draws in which member i was first.
    first_weights: Vec<[f64; AXES]>,
    /// Normalised indicators of the exact rows.
    exact: Vec<[f64; AXES]>,
}

/// The normalised indicators of `members` of `rows`.
fn normalised(rows: &[Row], members: &[usize], design: &DesignSettings) -> Vec<[f64; AXES]> {
    let refs: Vec<&Row> = members.iter().map(|&i| &rows[i]).collect();
    normalize(&refs, design)
        .into_iter()
        .map(|s| s.normalized)
        .collect()
}

/// Fills `order` with the positions of `scores` best first (ties by `ids`).
fn order_best_first(scores: &[f64], ids: &[usize], order: &mut Vec<usize>) {
    order.clear();
    order.extend(0..scores.len());
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]).then(ids[a].cmp(&ids[b])));
}

/// The position of the best of `scores` (ties: the lower of `ids`), as
/// [`order_best_first`] would put first.
fn best_of(scores: &[f64], ids: &[usize]) -> usize {
    (1..scores.len()).fold(0, |best, i| {
        match scores[i]
            .total_cmp(&scores[best])
            .then(ids[best].cmp(&ids[i]))
        {
            std::cmp::Ordering::Greater => i,
            _ => best,
        }
    })
}

/// Writes x (1 + σ z) of every value of `rows` into `out` (z from `rng`, one per row
/// and axis, drawn for missing values too so that the stream does not depend on them).
fn perturb(rows: &[Row], sigma: f64, rng: &mut ChaCha8Rng, out: &mut [Row]) {
    for (r, o) in rows.iter().zip(out.iter_mut()) {
        for j in 0..AXES {
            let z: f64 = StandardNormal.sample(rng);
            o.values[j] = r.values[j].map(|x| x * (1.0 + sigma * z));
        }
    }
}

/// SMAA of `rows` (the rows [`crate::design::ranking::rank`] takes) with the directions of
/// `design` and weights drawn as `settings` says (the method in the module docs).
/// `design`'s own weights give [`RowAcceptability::deterministic_rank`].
pub fn smaa(rows: &[Row], design: &DesignSettings, settings: &SmaaSettings) -> Result<Smaa> {
    design.validate()?;
    settings.validate()?;
    if rows.is_empty() {
        return Err(Error::invalid(
            "rank",
            "no rows",
            "need at least one case to rank",
        ));
    }
    let mut sampler = WeightSampler::new(&settings.bounds, settings.seed)?;
    let mut groups: Vec<String> = Vec::new();
    for r in rows {
        if !groups.contains(&r.group) {
            groups.push(r.group.clone());
        }
    }
    let mut scopes: Vec<(Scope, Vec<usize>)> = groups
        .iter()
        .map(|g| {
            let members = (0..rows.len()).filter(|&i| &rows[i].group == g).collect();
            (Scope::Group(g.clone()), members)
        })
        .collect();
    scopes.push((Scope::Global, (0..rows.len()).collect()));
    let mut tallies: Vec<Tally> = scopes
        .into_iter()
        .map(|(scope, members)| {
            let m = members.len();
            Tally {
                exact: normalised(rows, &members, design),
                scope,
                counts: vec![vec![0; m]; m],
                first_weights: vec![[0.0; AXES]; m],
                members,
            }
        })
        .collect();
    let ids: Vec<Vec<usize>> = tallies
        .iter()
        .map(|t| t.members.iter().map(|&i| rows[i].id).collect())
        .collect();
    let noise_rng = || {
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        rng.set_stream(NOISE_STREAM);
        rng
    };
    let mut noise = noise_rng();
    let mut perturbed: Vec<Row> = rows.to_vec();
    let mut scores: Vec<f64> = Vec::new();
    let mut order: Vec<usize> = Vec::new();
    let mut noisy: Vec<Vec<[f64; AXES]>> = Vec::new();
    for _ in 0..settings.samples {
        let w = sampler.draw()?;
        let ws = DesignSettings {
            weights: w,
            directions: design.directions,
        };
        if let Some(sigma) = settings.indicator_noise {
            perturb(rows, sigma, &mut noise, &mut perturbed);
            noisy = tallies
                .iter()
                .map(|t| normalised(&perturbed, &t.members, design))
                .collect();
        }
        for (k, t) in tallies.iter_mut().enumerate() {
            let mat = if settings.indicator_noise.is_some() {
                &noisy[k]
            } else {
                &t.exact
            };
            scores.clear();
            scores.extend(mat.iter().map(|n| weighted_score(n, &ws)));
            order_best_first(&scores, &ids[k], &mut order);
            for (r, &i) in order.iter().enumerate() {
                t.counts[i][r] += 1;
            }
            let first = &mut t.first_weights[order[0]];
            for j in 0..AXES {
                first[j] += w[j];
            }
        }
    }
    let n = settings.samples as f64;
    let central: Vec<Vec<Option<[f64; AXES]>>> = tallies
        .iter()
        .map(|t| {
            (0..t.members.len())
                .map(|i| {
                    let c = t.counts[i][0];
                    (c > 0).then(|| t.first_weights[i].map(|s| s / c as f64))
                })
                .collect()
        })
        .collect();
    // SMAA-2 confidence factors: the noise realisations again, each row weighted
    // with its own central weights.
    let mut confident: Vec<Vec<u64>> = tallies.iter().map(|t| vec![0; t.members.len()]).collect();
    if let Some(sigma) = settings.indicator_noise {
        let mut noise = noise_rng();
        for _ in 0..settings.samples {
            perturb(rows, sigma, &mut noise, &mut perturbed);
            for (k, t) in tallies.iter().enumerate() {
                let mat = normalised(&perturbed, &t.members, design);
                for (i, cw) in central[k].iter().enumerate() {
                    let Some(cw) = cw else { continue };
                    let ws = DesignSettings {
                        weights: *cw,
                        directions: design.directions,
                    };
                    scores.clear();
                    scores.extend(mat.iter().map(|x| weighted_score(x, &ws)));
                    if best_of(&scores, &ids[k]) == i {
                        confident[k][i] += 1;
                    }
                }
            }
        }
    }
    let mut out: Vec<ScopeAcceptability> = tallies
        .into_iter()
        .enumerate()
        .map(|(k, t)| {
            scores.clear();
            scores.extend(t.exact.iter().map(|x| weighted_score(x, design)));
            order_best_first(&scores, &ids[k], &mut order);
            let mut det = vec![0; t.members.len()];
            for (r, &i) in order.iter().enumerate() {
                det[i] = r + 1;
            }
            let rows = t
                .members
                .iter()
                .enumerate()
                .map(|(i, &row)| {
                    let b: Vec<f64> = t.counts[i].iter().map(|&c| c as f64 / n).collect();
                    let mean_rank = t.counts[i]
                        .iter()
                        .enumerate()
                        .map(|(r, &c)| (r + 1) as f64 * c as f64)
                        .sum::<f64>()
                        / n;
                    RowAcceptability {
                        id: rows[row].id,
                        group: rows[row].group.clone(),
                        label: rows[row].label.clone(),
                        rank_acceptability: b,
                        mean_rank,
                        central_weights: central[k][i],
                        confidence: settings
                            .indicator_noise
                            .and(central[k][i])
                            .map(|_| confident[k][i] as f64 / n),
                        deterministic_rank: det[i],
                    }
                })
                .collect();
            ScopeAcceptability {
                scope: t.scope,
                rows,
            }
        })
        .collect();
    let global = out.pop().expect("the global scope is last");
    Ok(Smaa {
        groups: out,
        global,
        settings: *settings,
        attempts: sampler.attempts(),
    })
}
