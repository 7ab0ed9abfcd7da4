//! Global sensitivity analysis: Sobol' indices by Saltelli sampling, and Morris
//! elementary effects.
//!
//! Both methods look at a scalar output y = f(x) of D factors over their whole
//! ranges, each factor mapped from the unit interval u ∈ [0, 1] ([`Factor::value`]):
//! a range [a, b] linearly (x = a + u (b − a)) or log-uniformly (x = a (b/a)ᵘ, a > 0),
//! a list of k levels uniformly (index ⌊u k⌋, the last level at u = 1).
//!
//! # Sobol' indices (variance-based)
//! With V = Var y, the first-order index of factor i is Sᵢ = Var(E[y | xᵢ]) / V (the
//! share of V that xᵢ explains alone) and the total index is
//! S_Tᵢ = E[Var(y | x₋ᵢ)] / V (its share with all its interactions); S_Tᵢ − Sᵢ
//! measures the interactions, and Σ Sᵢ ≤ 1 with equality for an additive f.
//!
//! **Sampling** (Saltelli 2002, 2010): the first N points of a 2D-dimensional Sobol'
//! sequence (Joe–Kuo direction numbers, `new-joe-kuo-6`) scrambled by a random linear
//! matrix scramble and digital shift (Matoušek 1998; the same scramble for every
//! point, drawn from the seed) give two N × D matrices A (coordinates 1..D) and B
//! (D+1..2D); AB⁽ⁱ⁾ is A with column i from B, and (for second-order indices) BA⁽ⁱ⁾
//! is B with column i from A. N must be a power of two (the first 2ᵐ points of the
//! sequence are a balanced net). The runs come in blocks, one per row j of A:
//! `A_j, AB⁽¹⁾_j … AB⁽ᴰ⁾_j, [BA⁽¹⁾_j … BA⁽ᴰ⁾_j,] B_j`, that is N (D + 2) runs, or
//! N (2D + 2) with second-order indices ([`saltelli_points`]).
//!
//! **Estimators** (on y centred by its mean, which leaves the indices' expectations
//! unchanged and makes the estimates shift-invariant), with V the variance of the 2N
//! values y(A), y(B):
//! - Sᵢ = mean_j[ y(B)_j (y(AB⁽ⁱ⁾)_j − y(A)_j) ] / V (Saltelli et al. 2010, Table 2 (b));
//! - S_Tᵢ = mean_j[ (y(A)_j − y(AB⁽ⁱ⁾)_j)² ] / (2V) (Jansen 1999);
//! - Sᵢₖ = mean_j[ y(BA⁽ⁱ⁾)_j y(AB⁽ᵏ⁾)_j − y(A)_j y(B)_j ] / V − Sᵢ − Sₖ (Saltelli 2002).
//!
//! **Confidence**: the half-width of a 95 % interval, z₀.₉₇₅ · sd of the estimate over
//! `resamples` bootstrap resamples of the blocks (drawn with replacement from the seed);
//! a resample whose outputs have (almost) no variance — it drew one value only, as
//! happens with few blocks of a quantised output — has no estimate and is left out.
//!
//! # Morris elementary effects (screening)
//! On a grid of p levels {0, 1/(p−1), …, 1} (p even) with step Δ = p / (2(p − 1)), a
//! trajectory starts at a random grid point x* whose coordinates lie in [0, 1 − Δ],
//! each factor with a random direction (up from x*ᵢ, or down from x*ᵢ + Δ), and moves
//! one factor at a time, in a random order, by ±Δ: D + 1 runs. Each move gives an
//! elementary effect EEᵢ = (y(x + Δeᵢ) − y(x)) / Δ (in unit coordinates, so EE has the
//! unit of y). Over r trajectories: μᵢ = mean EEᵢ, μ*ᵢ = mean |EEᵢ| (the importance
//! measure, Campolongo et al. 2007), σᵢ = sd EEᵢ (non-linearity and interactions), and
//! the 95 % half-width of μ*ᵢ by bootstrap. r (D + 1) runs in all ([`morris_trajectories`]).
//!
//! # Missing outputs
//! An output that is NaN (a failed run, a response that never settled) removes what
//! it enters: a Sobol' block with any NaN is left out of every index of that output
//! (the indices are then those of f conditioned on the runs that succeed, and
//! [`SobolIndices::blocks_used`] says how many blocks remain); a Morris elementary
//! effect with a NaN end is left out of its factor's statistics
//! ([`MorrisEffect::effects_used`]). No output is imputed.

use crate::base::error::{Error, Result};
use crate::base::math;
use crate::design::space::Scale;
use crate::run::case::RawValue;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// z₀.₉₇₅: the half-width of a 95 % normal interval in standard deviations.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// Default number of bootstrap resamples of the confidence half-widths.
pub const DEFAULT_RESAMPLES: usize = 1000;

/// Largest number of factors (the Sobol' directions cover 2D ≤ 100 dimensions).
pub const MAX_FACTORS: usize = 50;

/// A bootstrap resample whose output variance is below this share of the whole
/// design's is left out of the half-widths (see [`sobol_indices`]).
const DEGENERATE_VARIANCE: f64 = 1e-12;

/// The stream of the seeded generator used to draw the scramble and the trajectories;
/// the bootstrap uses [`BOOTSTRAP_STREAM`] (the two never share numbers).
const SAMPLING_STREAM: u64 = 0;
/// The stream of the bootstrap resamples.
const BOOTSTRAP_STREAM: u64 = 1;

/// One factor of a sensitivity study.
#[derive(Debug, Clone, PartialEq)]
pub enum Factor {
    /// A numeric key over [min, max] (SI).
    Range {
        /// Case key.
        key: String,
        /// Lower end (SI).
        min: f64,
        /// Upper end (SI).
        max: f64,
        /// Linear or log-uniform.
        scale: Scale,
    },
    /// A key over a list of values, uniformly.
    Levels {
        /// Case key.
        key: String,
        /// The values, as written.
        values: Vec<RawValue>,
    },
}

impl Factor {
    /// Its case key.
    pub fn key(&self) -> &str {
        match self {
            Factor::Range { key, .. } | Factor::Levels { key, .. } => key,
        }
    }

    /// Checks the range (finite, min < max, min > 0 on a log scale) or the list
    /// (non-empty).
    pub fn validate(&self) -> Result<()> {
        match self {
            Factor::Range {
                key,
                min,
                max,
                scale,
            } => {
                if !(min.is_finite() && max.is_finite() && min < max) {
                    return Err(Error::invalid(
                        key,
                        &format!("{{ min = {min}, max = {max} }}"),
                        "a range needs finite ends with min < max",
                    ));
                }
                if *scale == Scale::Log && *min <= 0.0 {
                    return Err(Error::invalid(
                        key,
                        &format!("{{ min = {min}, max = {max}, scale = \"log\" }}"),
                        "a log-uniform range needs min > 0",
                    ));
                }
                Ok(())
            }
            Factor::Levels { key, values } => {
                if values.is_empty() {
                    return Err(Error::invalid(
                        key,
                        "[]",
                        "a list of levels needs at least one value",
                    ));
                }
                Ok(())
            }
        }
    }

    /// The value at unit coordinate `u` ∈ [0, 1] (see the module documentation).
    pub fn value(&self, u: f64) -> RawValue {
        let u = u.clamp(0.0, 1.0);
        match self {
            Factor::Range {
                min, max, scale, ..
            } => RawValue::Number(match scale {
                Scale::Linear => (min + u * (max - min)).clamp(*min, *max),
                Scale::Log => (min * math::pow(max / min, u)).clamp(*min, *max),
            }),
            Factor::Levels { values, .. } => {
                let k = values.len();
                values[((u * k as f64) as usize).min(k - 1)].clone()
            }
        }
    }
}

/// The sampling method and its size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Sobol' indices by Saltelli sampling: N base samples (a power of two).
    Sobol {
        /// N.
        samples: usize,
        /// Also second-order indices (N (2D + 2) runs instead of N (D + 2)).
        second_order: bool,
    },
    /// Morris elementary effects: r trajectories on a p-level grid.
    Morris {
        /// r.
        trajectories: usize,
        /// p (even, ≥ 2).
        levels: usize,
    },
}

impl Method {
    /// `sobol` or `morris`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Sobol { .. } => "sobol",
            Method::Morris { .. } => "morris",
        }
    }
}

/// A sensitivity study's design: method, seed and factors.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampling {
    /// Method and size.
    pub method: Method,
    /// Seed of the scramble and trajectories (and of the bootstrap).
    pub seed: u64,
    /// The factors, in file order.
    pub factors: Vec<Factor>,
}

/// The role of one run in a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Row j of A.
    A(usize),
    /// Row j of B.
    B(usize),
    /// Row j of AB⁽ⁱ⁾ (j, i).
    AB(usize, usize),
    /// Row j of BA⁽ⁱ⁾ (j, i).
    BA(usize, usize),
    /// Point k of Morris trajectory t (t, k): k = 0 is the start, k ≥ 1 follows a move.
    Morris(usize, usize),
}

impl Role {
    /// A short label (`A 3`, `AB 3 length`, `t 2 step 1 length`), with factor names.
    pub fn label(self, factors: &[Factor], moved: Option<usize>) -> String {
        let name = |i: usize| factors.get(i).map_or("?", Factor::key);
        match self {
            Role::A(j) => format!("A {j}"),
            Role::B(j) => format!("B {j}"),
            Role::AB(j, i) => format!("AB {j} {}", name(i)),
            Role::BA(j, i) => format!("BA {j} {}", name(i)),
            Role::Morris(t, 0) => format!("t {t} start"),
            Role::Morris(t, k) => format!("t {t} step {k} {}", moved.map_or("?", name)),
        }
    }
}

/// The runs of a design, in order: unit coordinates and roles.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Unit coordinates of each run (D each).
    pub points: Vec<Vec<f64>>,
    /// The role of each run.
    pub roles: Vec<Role>,
    /// The Morris trajectories (empty for Sobol').
    pub trajectories: Vec<Trajectory>,
}

impl Sampling {
    /// Checks the size and the factors.
    pub fn validate(&self) -> Result<()> {
        let d = self.factors.len();
        if d == 0 {
            return Err(Error::invalid(
                "vary",
                "no factor",
                "a sensitivity study needs at least one factor",
            ));
        }
        if d > MAX_FACTORS {
            return Err(Error::invalid(
                "vary",
                &format!("{d} factors"),
                &format!("at most {MAX_FACTORS} factors"),
            ));
        }
        for f in &self.factors {
            f.validate()?;
        }
        for (i, f) in self.factors.iter().enumerate() {
            if self.factors[..i].iter().any(|g| g.key() == f.key()) {
                return Err(Error::invalid(f.key(), "given twice", "each factor once"));
            }
        }
        match self.method {
            Method::Sobol { samples, .. } => check_sobol_samples(samples),
            Method::Morris {
                trajectories,
                levels,
            } => check_morris(trajectories, levels),
        }
    }

    /// The number of runs, with checked arithmetic (`None` on overflow).
    pub fn run_count(&self) -> Option<usize> {
        let d = self.factors.len();
        match self.method {
            Method::Sobol {
                samples,
                second_order,
            } => samples.checked_mul(if second_order { 2 * d + 2 } else { d + 2 }),
            Method::Morris { trajectories, .. } => trajectories.checked_mul(d + 1),
        }
    }

    /// The design's runs (validated first).
    pub fn design(&self) -> Result<Design> {
        self.validate()?;
        let d = self.factors.len();
        match self.method {
            Method::Sobol {
                samples,
                second_order,
            } => {
                let (points, roles) = saltelli_points(d, samples, second_order, self.seed)?;
                Ok(Design {
                    points,
                    roles,
                    trajectories: Vec::new(),
                })
            }
            Method::Morris {
                trajectories,
                levels,
            } => {
                let t = morris_trajectories(d, trajectories, levels, self.seed)?;
                let mut points = Vec::new();
                let mut roles = Vec::new();
                for (ti, tr) in t.iter().enumerate() {
                    for (k, p) in tr.points.iter().enumerate() {
                        points.push(p.clone());
                        roles.push(Role::Morris(ti, k));
                    }
                }
                Ok(Design {
                    points,
                    roles,
                    trajectories: t,
                })
            }
        }
    }
}

fn check_sobol_samples(samples: usize) -> Result<()> {
    if samples < 2 || !samples.is_power_of_two() {
        let below = if samples < 2 {
            2
        } else {
            1usize << (usize::BITS - 1 - samples.leading_zeros())
        };
        return Err(Error::invalid(
            "samples",
            &samples.to_string(),
            &format!(
                "a power of two >= 2 (the first 2^m Sobol' points are balanced), e.g. {below} or {}",
                below.saturating_mul(2)
            ),
        ));
    }
    if samples > 1 << 24 {
        return Err(Error::invalid(
            "samples",
            &samples.to_string(),
            "at most 2^24 = 16777216",
        ));
    }
    Ok(())
}

fn check_morris(trajectories: usize, levels: usize) -> Result<()> {
    if trajectories < 2 {
        return Err(Error::invalid(
            "trajectories",
            &trajectories.to_string(),
            "at least 2 trajectories (σ needs two effects per factor); 10 to 50 is usual",
        ));
    }
    if trajectories > 1 << 20 {
        return Err(Error::invalid(
            "trajectories",
            &trajectories.to_string(),
            "at most 2^20",
        ));
    }
    if levels < 2 || levels % 2 != 0 || levels > 1024 {
        return Err(Error::invalid(
            "levels",
            &levels.to_string(),
            "an even number of grid levels from 2 to 1024 (4 is usual)",
        ));
    }
    Ok(())
}

/// The generator of stream `stream` for `seed` (ChaCha8: the same numbers on every
/// platform).
fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// One dimension's scramble: a random lower-triangular binary matrix with unit
/// diagonal (row b, the output's b-th most significant bit, depends on the input's
/// bits 0..=b) and a random digital shift.
struct Scramble {
    rows: [u32; 32],
    shift: u32,
}

impl Scramble {
    fn draw(r: &mut ChaCha8Rng) -> Scramble {
        let mut rows = [0u32; 32];
        for (b, row) in rows.iter_mut().enumerate() {
            let diagonal = 1u32 << (31 - b);
            let above = if b == 0 { 0 } else { u32::MAX << (32 - b) };
            *row = diagonal | (r.random::<u32>() & above);
        }
        Scramble {
            rows,
            shift: r.random::<u32>(),
        }
    }

    fn apply(&self, x: u32) -> u32 {
        let mut y = 0u32;
        for (b, row) in self.rows.iter().enumerate() {
            y |= ((row & x).count_ones() & 1) << (31 - b);
        }
        y ^ self.shift
    }
}

/// The first `n` points of the scrambled `dims`-dimensional Sobol' sequence, in
/// (0, 1) (each coordinate the centre of its 2⁻³² cell).
pub fn scrambled_sobol(dims: usize, n: usize, seed: u64) -> Result<Vec<Vec<f64>>> {
    let params = sobol::params::JoeKuoD6::minimal();
    if dims == 0 || dims > 2 * MAX_FACTORS {
        return Err(Error::invalid(
            "dimensions",
            &dims.to_string(),
            &format!("1 to {}", 2 * MAX_FACTORS),
        ));
    }
    if n > 1 << 31 {
        return Err(Error::invalid("samples", &n.to_string(), "at most 2^31"));
    }
    let mut r = rng(seed, SAMPLING_STREAM);
    let scrambles: Vec<Scramble> = (0..dims).map(|_| Scramble::draw(&mut r)).collect();
    let scale = 1.0 / 4_294_967_296.0;
    Ok(sobol::Sobol::<u32>::new(dims, &params)
        .take(n)
        .map(|p| {
            p.iter()
                .zip(&scrambles)
                .map(|(&x, s)| (f64::from(s.apply(x)) + 0.5) * scale)
                .collect()
        })
        .collect())
}

/// The Saltelli design of `d` factors with `n` base samples (see the module
/// documentation for the block order): unit points and their roles.
pub fn saltelli_points(
    d: usize,
    n: usize,
    second_order: bool,
    seed: u64,
) -> Result<(Vec<Vec<f64>>, Vec<Role>)> {
    check_sobol_samples(n)?;
    let base = scrambled_sobol(2 * d, n, seed)?;
    let per = if second_order { 2 * d + 2 } else { d + 2 };
    let mut points = Vec::with_capacity(n * per);
    let mut roles = Vec::with_capacity(n * per);
    for (j, p) in base.iter().enumerate() {
        let (a, b) = p.split_at(d);
        points.push(a.to_vec());
        roles.push(Role::A(j));
        for i in 0..d {
            let mut ab = a.to_vec();
            ab[i] = b[i];
            points.push(ab);
            roles.push(Role::AB(j, i));
        }
        if second_order {
            for i in 0..d {
                let mut ba = b.to_vec();
                ba[i] = a[i];
                points.push(ba);
                roles.push(Role::BA(j, i));
            }
        }
        points.push(b.to_vec());
        roles.push(Role::B(j));
    }
    Ok((points, roles))
}

/// An estimate and the half-width of its 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The estimate (NaN when undefined: too few blocks, or no variance).
    pub value: f64,
    /// Half-width of the 95 % bootstrap interval (NaN when undefined).
    pub conf: f64,
}

/// The Sobol' indices of one output.
#[derive(Debug, Clone, PartialEq)]
pub struct SobolIndices {
    /// Sᵢ, by factor.
    pub first: Vec<Estimate>,
    /// S_Tᵢ, by factor.
    pub total: Vec<Estimate>,
    /// Sᵢₖ for i < k, row-major (i, k, estimate); empty without second order.
    pub second: Vec<(usize, usize, Estimate)>,
    /// The blocks (of N) whose outputs were all finite.
    pub blocks_used: usize,
    /// The output's variance over y(A), y(B) of the blocks used.
    pub variance: f64,
}

/// Bootstrap settings of the confidence half-widths.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bootstrap {
    /// Number of resamples (0: no half-widths, NaN).
    pub resamples: usize,
    /// Seed of the resamples.
    pub seed: u64,
}

impl Default for Bootstrap {
    fn default() -> Self {
        Bootstrap {
            resamples: DEFAULT_RESAMPLES,
            seed: 1,
        }
    }
}

/// The outputs of one Saltelli block, centred.
struct Block {
    a: f64,
    b: f64,
    ab: Vec<f64>,
    ba: Vec<f64>,
}

/// (Sᵢ, S_Tᵢ, Sᵢₖ) of the blocks `idx` (indices into `blocks`), and the variance
/// they are divided by.
fn sobol_estimates(
    blocks: &[Block],
    idx: &[usize],
    d: usize,
    second_order: bool,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
    let n = idx.len() as f64;
    let mean = idx.iter().map(|&j| blocks[j].a + blocks[j].b).sum::<f64>() / (2.0 * n);
    let v = idx
        .iter()
        .map(|&j| (blocks[j].a - mean).powi(2) + (blocks[j].b - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n);
    let mut s1 = vec![0.0; d];
    let mut st = vec![0.0; d];
    for &j in idx {
        let bl = &blocks[j];
        for i in 0..d {
            s1[i] += bl.b * (bl.ab[i] - bl.a);
            st[i] += (bl.a - bl.ab[i]).powi(2);
        }
    }
    for i in 0..d {
        s1[i] /= n * v;
        st[i] /= 2.0 * n * v;
    }
    let mut s2 = Vec::new();
    if second_order {
        for i in 0..d {
            for k in i + 1..d {
                let sum: f64 = idx
                    .iter()
                    .map(|&j| blocks[j].ba[i] * blocks[j].ab[k] - blocks[j].a * blocks[j].b)
                    .sum();
                s2.push(sum / (n * v) - s1[i] - s1[k]);
            }
        }
    }
    (s1, st, s2, v)
}

/// The 95 % half-width of a statistic from its bootstrap values.
fn half_width(values: &[f64]) -> f64 {
    let finite: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if finite.len() < 2 {
        return f64::NAN;
    }
    let m = finite.iter().sum::<f64>() / finite.len() as f64;
    let var = finite.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (finite.len() - 1) as f64;
    Z_95 * var.sqrt()
}

/// The Sobol' indices of the outputs `y` of a Saltelli design of `d` factors
/// ([`saltelli_points`]'s order; NaN for a missing output).
pub fn sobol_indices(
    y: &[f64],
    d: usize,
    second_order: bool,
    bootstrap: Bootstrap,
) -> Result<SobolIndices> {
    let per = if second_order { 2 * d + 2 } else { d + 2 };
    if d == 0 || y.len() % per != 0 || y.is_empty() {
        return Err(Error::invalid(
            "outputs",
            &format!("{} values", y.len()),
            &format!("a whole number of Saltelli blocks of {per} runs ({d} factors)"),
        ));
    }
    let finite: Vec<&[f64]> = y
        .chunks(per)
        .filter(|c| c.iter().all(|x| x.is_finite()))
        .collect();
    let undefined = Estimate {
        value: f64::NAN,
        conf: f64::NAN,
    };
    let pairs = if second_order { d * (d - 1) / 2 } else { 0 };
    let pair_list = || {
        (0..d)
            .flat_map(move |i| (i + 1..d).map(move |k| (i, k)))
            .collect::<Vec<_>>()
    };
    let empty = |blocks_used: usize, variance: f64| SobolIndices {
        first: vec![undefined; d],
        total: vec![undefined; d],
        second: if second_order {
            pair_list()
                .into_iter()
                .map(|(i, k)| (i, k, undefined))
                .collect()
        } else {
            Vec::new()
        },
        blocks_used,
        variance,
    };
    if finite.len() < 2 {
        return Ok(empty(finite.len(), f64::NAN));
    }
    // Centred outputs: the estimators of Sᵢ and Sᵢₖ are then invariant to a shift of y.
    let count = (finite.len() * per) as f64;
    let mean = finite.iter().flat_map(|c| c.iter()).sum::<f64>() / count;
    // Scaled by the largest |y − mean| as well, so that outputs up to ±f64::MAX neither
    // overflow nor lose the variance (the indices are ratios: scale-free).
    let spread = finite
        .iter()
        .flat_map(|c| c.iter())
        .map(|x| (x - mean).abs())
        .fold(0.0, f64::max);
    let scale = if spread > 0.0 && spread.is_finite() {
        1.0 / spread
    } else {
        1.0
    };
    let blocks: Vec<Block> = finite
        .iter()
        .map(|c| {
            let z = |x: f64| (x - mean) * scale;
            Block {
                a: z(c[0]),
                ab: c[1..=d].iter().map(|&x| z(x)).collect(),
                ba: if second_order {
                    c[d + 1..=2 * d].iter().map(|&x| z(x)).collect()
                } else {
                    Vec::new()
                },
                b: z(c[per - 1]),
            }
        })
        .collect();
    let all: Vec<usize> = (0..blocks.len()).collect();
    let (s1, st, s2, v_all) = sobol_estimates(&blocks, &all, d, second_order);
    let variance = {
        let n = blocks.len() as f64;
        let m = blocks.iter().map(|b| b.a + b.b).sum::<f64>() / (2.0 * n);
        blocks
            .iter()
            .map(|b| (b.a - m).powi(2) + (b.b - m).powi(2))
            .sum::<f64>()
            / (2.0 * n)
            / (scale * scale)
    };
    if variance.is_nan() || variance <= 0.0 {
        return Ok(empty(blocks.len(), variance));
    }
    let mut boot_s1 = vec![Vec::with_capacity(bootstrap.resamples); d];
    let mut boot_st = vec![Vec::with_capacity(bootstrap.resamples); d];
    let mut boot_s2 = vec![Vec::with_capacity(bootstrap.resamples); pairs];
    let mut r = rng(bootstrap.seed, BOOTSTRAP_STREAM);
    let mut idx = vec![0usize; blocks.len()];
    for _ in 0..bootstrap.resamples {
        for x in idx.iter_mut() {
            *x = r.random_range(0..blocks.len());
        }
        let (mut a, mut b, mut c, v) = sobol_estimates(&blocks, &idx, d, second_order);
        // A resample that drew (nearly) one output value only has no variance to
        // divide by: its ratios are rounding noise (1e30 and more), not an estimate.
        if v.is_nan() || v <= DEGENERATE_VARIANCE * v_all {
            for x in a.iter_mut().chain(b.iter_mut()).chain(c.iter_mut()) {
                *x = f64::NAN;
            }
        }
        for i in 0..d {
            boot_s1[i].push(a[i]);
            boot_st[i].push(b[i]);
        }
        for (p, v) in c.into_iter().enumerate() {
            boot_s2[p].push(v);
        }
    }
    let est = |value: f64, boot: &[f64]| Estimate {
        value,
        conf: half_width(boot),
    };
    Ok(SobolIndices {
        first: (0..d).map(|i| est(s1[i], &boot_s1[i])).collect(),
        total: (0..d).map(|i| est(st[i], &boot_st[i])).collect(),
        second: pair_list()
            .into_iter()
            .zip(s2)
            .zip(&boot_s2)
            .map(|(((i, k), v), boot)| (i, k, est(v, boot)))
            .collect(),
        blocks_used: blocks.len(),
        variance,
    })
}

/// One Morris trajectory: D + 1 points and the D moves between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Unit coordinates of its points.
    pub points: Vec<Vec<f64>>,
    /// Move k (from point k to k + 1): the factor moved and the signed step (±Δ).
    pub moves: Vec<(usize, f64)>,
}

/// `r` Morris trajectories of `d` factors on a `levels`-level grid (see the module
/// documentation).
pub fn morris_trajectories(
    d: usize,
    r: usize,
    levels: usize,
    seed: u64,
) -> Result<Vec<Trajectory>> {
    check_morris(r, levels)?;
    if d == 0 {
        return Err(Error::invalid("factors", "0", "at least one factor"));
    }
    let step = 1.0 / (levels - 1) as f64;
    let delta = levels as f64 / (2.0 * (levels - 1) as f64);
    let mut g = rng(seed, SAMPLING_STREAM);
    let mut out = Vec::with_capacity(r);
    for _ in 0..r {
        // Base levels j/(p−1), j = 0..p/2−1: every one can move up by Δ within [0, 1].
        let base: Vec<usize> = (0..d).map(|_| g.random_range(0..levels / 2)).collect();
        let up: Vec<bool> = (0..d).map(|_| g.random::<bool>()).collect();
        let mut order: Vec<usize> = (0..d).collect();
        // Fisher–Yates.
        for i in (1..d).rev() {
            let j = g.random_range(0..=i);
            order.swap(i, j);
        }
        // On the grid: level index of each coordinate, so points are exact levels.
        let shift = levels / 2;
        let mut level: Vec<usize> = (0..d)
            .map(|i| if up[i] { base[i] } else { base[i] + shift })
            .collect();
        let at = |level: &[usize]| -> Vec<f64> {
            level
                .iter()
                .map(|&l| {
                    if l == levels - 1 {
                        1.0
                    } else {
                        l as f64 * step
                    }
                })
                .collect()
        };
        let mut points = vec![at(&level)];
        let mut moves = Vec::with_capacity(d);
        for &i in &order {
            if up[i] {
                level[i] += shift;
                moves.push((i, delta));
            } else {
                level[i] -= shift;
                moves.push((i, -delta));
            }
            points.push(at(&level));
        }
        out.push(Trajectory { points, moves });
    }
    Ok(out)
}

/// The Morris statistics of one factor for one output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorrisEffect {
    /// μ: mean elementary effect.
    pub mu: f64,
    /// μ*: mean absolute elementary effect.
    pub mu_star: f64,
    /// σ: standard deviation of the elementary effects (n − 1 in the denominator).
    pub sigma: f64,
    /// Half-width of the 95 % bootstrap interval of μ*.
    pub mu_star_conf: f64,
    /// The elementary effects with both ends finite.
    pub effects_used: usize,
}

/// The Morris statistics, by factor, of the outputs `y` of `trajectories` (their
/// points in order, D + 1 each; NaN for a missing output).
pub fn morris_effects(
    trajectories: &[Trajectory],
    y: &[f64],
    d: usize,
    bootstrap: Bootstrap,
) -> Result<Vec<MorrisEffect>> {
    if y.len() != trajectories.len() * (d + 1) || trajectories.iter().any(|t| t.moves.len() != d) {
        return Err(Error::invalid(
            "outputs",
            &format!("{} values", y.len()),
            &format!(
                "{} trajectories of {} runs ({d} factors)",
                trajectories.len(),
                d + 1
            ),
        ));
    }
    let mut effects: Vec<Vec<f64>> = vec![Vec::new(); d];
    for (t, tr) in trajectories.iter().enumerate() {
        let ys = &y[t * (d + 1)..(t + 1) * (d + 1)];
        for (k, &(i, step)) in tr.moves.iter().enumerate() {
            let ee = (ys[k + 1] - ys[k]) / step;
            if ee.is_finite() {
                effects[i].push(ee);
            }
        }
    }
    let mut r = rng(bootstrap.seed, BOOTSTRAP_STREAM);
    Ok(effects
        .iter()
        .map(|e| {
            let n = e.len();
            if n == 0 {
                return MorrisEffect {
                    mu: f64::NAN,
                    mu_star: f64::NAN,
                    sigma: f64::NAN,
                    mu_star_conf: f64::NAN,
                    effects_used: 0,
                };
            }
            let nf = n as f64;
            let mu = e.iter().sum::<f64>() / nf;
            let mu_star = e.iter().map(|x| x.abs()).sum::<f64>() / nf;
            let sigma = if n > 1 {
                (e.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (nf - 1.0)).sqrt()
            } else {
                f64::NAN
            };
            let boot: Vec<f64> = (0..bootstrap.resamples)
                .map(|_| (0..n).map(|_| e[r.random_range(0..n)].abs()).sum::<f64>() / nf)
                .collect();
            MorrisEffect {
                mu,
                mu_star,
                sigma,
                mu_star_conf: half_width(&boot),
                effects_used: n,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scramble_keeps_the_net_balanced() {
        // Each of the first 2^m points falls in its own 2^-m cell in each coordinate.
        let p = scrambled_sobol(4, 64, 7).unwrap();
        for dim in 0..4 {
            let mut cells: Vec<usize> = p.iter().map(|x| (x[dim] * 64.0) as usize).collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..64).collect::<Vec<_>>());
        }
        assert_ne!(
            scrambled_sobol(4, 8, 7).unwrap(),
            scrambled_sobol(4, 8, 8).unwrap()
        );
        assert_eq!(
            scrambled_sobol(4, 8, 7).unwrap(),
            scrambled_sobol(4, 8, 7).unwrap()
        );
    }

    #[test]
    fn sizes_are_checked() {
        assert!(saltelli_points(3, 100, false, 1).is_err());
        assert!(saltelli_points(3, 0, false, 1).is_err());
        assert!(morris_trajectories(3, 10, 3, 1).is_err());
        assert!(morris_trajectories(3, 1, 4, 1).is_err());
        let (p, r) = saltelli_points(3, 8, true, 1).unwrap();
        assert_eq!((p.len(), r.len()), (64, 64));
        assert_eq!(r[0], Role::A(0));
        assert_eq!(r[7], Role::B(0));
    }

    #[test]
    fn morris_moves_one_factor_by_delta_on_the_grid() {
        let t = morris_trajectories(5, 20, 4, 3).unwrap();
        let delta = 4.0 / 6.0;
        for tr in &t {
            let mut moved = [false; 5];
            for (k, &(i, s)) in tr.moves.iter().enumerate() {
                moved[i] = true;
                let (a, b) = (&tr.points[k], &tr.points[k + 1]);
                for j in 0..5 {
                    if j == i {
                        assert!((b[j] - a[j] - s).abs() < 1e-15 && (s.abs() - delta).abs() < 1e-15);
                    } else {
                        assert_eq!(a[j], b[j]);
                    }
                }
                for x in b {
                    assert!((0.0..=1.0).contains(x));
                    assert!(((x * 3.0).round() - x * 3.0).abs() < 1e-12, "on the grid");
                }
            }
            assert!(moved.iter().all(|&m| m), "every factor moves once");
        }
    }

    #[test]
    fn factor_values_cover_their_range() {
        let lin = Factor::Range {
            key: "length".into(),
            min: 0.005,
            max: 0.04,
            scale: Scale::Linear,
        };
        assert_eq!(lin.value(0.0), RawValue::Number(0.005));
        assert_eq!(lin.value(1.0), RawValue::Number(0.04));
        let log = Factor::Range {
            key: "voltage".into(),
            min: 100.0,
            max: 10000.0,
            scale: Scale::Log,
        };
        match log.value(0.5) {
            RawValue::Number(x) => assert!((x - 1000.0).abs() < 1e-9),
            _ => panic!(),
        }
        let lv = Factor::Levels {
            key: "material".into(),
            values: vec![RawValue::Text("a".into()), RawValue::Text("b".into())],
        };
        assert_eq!(lv.value(0.49), RawValue::Text("a".into()));
        assert_eq!(lv.value(0.5), RawValue::Text("b".into()));
        assert_eq!(lv.value(1.0), RawValue::Text("b".into()));
        let bad = Factor::Range {
            key: "voltage".into(),
            min: 0.0,
            max: 1.0,
            scale: Scale::Log,
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn missing_outputs_drop_their_block() {
        let d = 2;
        let (p, _) = saltelli_points(d, 64, false, 1).unwrap();
        let mut y: Vec<f64> = p.iter().map(|x| x[0] + 0.1 * x[1]).collect();
        let full = sobol_indices(&y, d, false, Bootstrap::default()).unwrap();
        assert_eq!(full.blocks_used, 64);
        y[5] = f64::NAN;
        let part = sobol_indices(&y, d, false, Bootstrap::default()).unwrap();
        assert_eq!(part.blocks_used, 63);
        assert!(part.first[0].value.is_finite());
        let constant = vec![1.0; y.len()];
        let c = sobol_indices(&constant, d, false, Bootstrap::default()).unwrap();
        assert!(
            c.first[0].value.is_nan(),
            "no variance: undefined, not 0/0 noise"
        );
    }
}
