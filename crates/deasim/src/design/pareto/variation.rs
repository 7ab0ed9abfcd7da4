//! The variation operators: initial sampling, binary tournaments, simulated binary
//! crossover and polynomial mutation, with the rule for discrete variables.
//!
//! The random numbers are drawn in a fixed order from one ChaCha8 stream per
//! generation, so a batch is a function of the seed, the generation and the
//! population only.

use super::{Gene, Individual};
use crate::base::math;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Parents closer than this (in the variable's own units) are not crossed (Deb's
/// code: SBX of two equal values would divide by zero).
const SBX_EPS: f64 = 1e-14;

/// A uniform index in 0..n (n ≥ 1), sampled through u64 so that the draw is the same
/// on 32- and 64-bit platforms.
pub(super) fn index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    rng.random_range(0..n as u64) as usize
}

/// A random permutation of 0..n (Fisher–Yates).
fn permutation(rng: &mut ChaCha8Rng, n: usize) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = index(rng, i + 1);
        p.swap(i, j);
    }
    p
}

/// The bounds on which SBX and polynomial mutation act: a continuous variable's own,
/// a discrete variable's continuous relaxation [−0.5, count − 0.5] (each level owns a
/// unit interval around it).
fn relaxed_bounds(v: &Gene) -> (f64, f64) {
    match *v {
        Gene::Continuous { lower, upper } => (lower, upper),
        Gene::Discrete { count } => (-0.5, count as f64 - 0.5),
    }
}

/// A value back in its variable's domain: clamped to [lower, upper], or rounded to
/// the nearest level (halves away from zero) and clamped to 0..count.
fn repair(v: &Gene, x: f64) -> f64 {
    match *v {
        Gene::Continuous { lower, upper } => x.clamp(lower, upper),
        Gene::Discrete { count } => x.round().clamp(0.0, count as f64 - 1.0),
    }
}

/// One uniform draw of a variable: uniform in [lower, upper], or a uniform level.
pub(super) fn sample(rng: &mut ChaCha8Rng, v: &Gene) -> f64 {
    match *v {
        Gene::Continuous { lower, upper } => {
            let u: f64 = rng.random();
            (lower + u * (upper - lower)).clamp(lower, upper)
        }
        Gene::Discrete { count } => index(rng, count) as f64,
    }
}

/// Deb's crowded comparison: the lower rank wins, then the larger crowding distance;
/// a tie is a coin toss.
fn tournament<'a>(rng: &mut ChaCha8Rng, a: &'a Individual, b: &'a Individual) -> &'a Individual {
    let order = a.rank.cmp(&b.rank).then(b.crowding.total_cmp(&a.crowding));
    match order {
        std::cmp::Ordering::Less => a,
        std::cmp::Ordering::Greater => b,
        std::cmp::Ordering::Equal => {
            if rng.random::<f64>() < 0.5 {
                a
            } else {
                b
            }
        }
    }
}

/// The spread factor β_q of bounded SBX for one side: β = 1 + 2·(distance of the
/// nearer parent to its bound)/(y₂ − y₁), α = 2 − β^−(η+1).
fn sbx_beta_q(beta: f64, eta: f64, u: f64) -> f64 {
    let alpha = 2.0 - math::pow(beta, -(eta + 1.0));
    if u <= 1.0 / alpha {
        math::pow(u * alpha, 1.0 / (eta + 1.0))
    } else {
        math::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0))
    }
}

/// Bounded simulated binary crossover of two parents (Deb & Agrawal 1995; the bounded
/// form of Deb's NSGA-II code): with probability `probability` the pair is crossed,
/// and then each variable with probability 1/2.
pub(super) fn sbx(
    rng: &mut ChaCha8Rng,
    variables: &[Gene],
    p1: &[f64],
    p2: &[f64],
    probability: f64,
    eta: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut c1 = p1.to_vec();
    let mut c2 = p2.to_vec();
    if rng.random::<f64>() >= probability {
        return (c1, c2);
    }
    for (i, v) in variables.iter().enumerate() {
        if rng.random::<f64>() >= 0.5 || (p1[i] - p2[i]).abs() <= SBX_EPS {
            continue;
        }
        let (lo, hi) = relaxed_bounds(v);
        let (y1, y2) = if p1[i] < p2[i] {
            (p1[i], p2[i])
        } else {
            (p2[i], p1[i])
        };
        let u: f64 = rng.random();
        let bq = sbx_beta_q(1.0 + 2.0 * (y1 - lo) / (y2 - y1), eta, u);
        let a = 0.5 * ((y1 + y2) - bq * (y2 - y1));
        let bq = sbx_beta_q(1.0 + 2.0 * (hi - y2) / (y2 - y1), eta, u);
        let b = 0.5 * ((y1 + y2) + bq * (y2 - y1));
        let (a, b) = (repair(v, a), repair(v, b));
        if rng.random::<f64>() < 0.5 {
            c1[i] = b;
            c2[i] = a;
        } else {
            c1[i] = a;
            c2[i] = b;
        }
    }
    (c1, c2)
}

/// Polynomial mutation (Deb & Goyal 1996, in the bounded form of Deb's NSGA-II code)
/// of each continuous variable with probability `probability`; a discrete variable
/// mutates, with the same probability, to a uniformly drawn *other* level.
pub(super) fn mutate(
    rng: &mut ChaCha8Rng,
    variables: &[Gene],
    x: &mut [f64],
    probability: f64,
    eta: f64,
) {
    for (xi, v) in x.iter_mut().zip(variables) {
        if rng.random::<f64>() >= probability {
            continue;
        }
        match *v {
            Gene::Continuous { lower, upper } => {
                let width = upper - lower;
                let d1 = (*xi - lower) / width;
                let d2 = (upper - *xi) / width;
                let r: f64 = rng.random();
                let power = 1.0 / (eta + 1.0);
                let dq = if r < 0.5 {
                    let val = 2.0 * r + (1.0 - 2.0 * r) * math::pow(1.0 - d1, eta + 1.0);
                    math::pow(val, power) - 1.0
                } else {
                    let val = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) * math::pow(1.0 - d2, eta + 1.0);
                    1.0 - math::pow(val, power)
                };
                *xi = repair(v, *xi + dq * width);
            }
            Gene::Discrete { count } => {
                if count >= 2 {
                    let current = *xi as usize;
                    let mut level = index(rng, count - 1);
                    if level >= current {
                        level += 1;
                    }
                    *xi = level as f64;
                }
            }
        }
    }
}

/// The offspring of one generation: 2N tournament entrants (two random permutations
/// of the population end to end, so each individual enters exactly two tournaments),
/// taken four at a time: two tournaments give two parents, whose SBX children are
/// mutated.
pub(super) fn offspring(
    rng: &mut ChaCha8Rng,
    variables: &[Gene],
    population: &[Individual],
    crossover: (f64, f64),
    mutation: (f64, f64),
) -> Vec<Vec<f64>> {
    let n = population.len();
    let mut entrants = permutation(rng, n);
    entrants.extend(permutation(rng, n));
    let mut children = Vec::with_capacity(n);
    for group in entrants.chunks_exact(4) {
        let a = tournament(rng, &population[group[0]], &population[group[1]]);
        let b = tournament(rng, &population[group[2]], &population[group[3]]);
        let (mut c1, mut c2) = sbx(rng, variables, &a.genes, &b.genes, crossover.0, crossover.1);
        mutate(rng, variables, &mut c1, mutation.0, mutation.1);
        mutate(rng, variables, &mut c2, mutation.0, mutation.1);
        children.push(c1);
        children.push(c2);
    }
    children
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn rng() -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(7)
    }

    #[test]
    fn sbx_and_mutation_stay_in_bounds_for_any_eta() {
        let vars = [
            Gene::Continuous {
                lower: -5.0,
                upper: -2.0,
            },
            Gene::Continuous {
                lower: 1e3,
                upper: 1e3 + 1e-9,
            },
            Gene::Discrete { count: 3 },
            Gene::Discrete { count: 1 },
        ];
        let mut r = rng();
        for eta in [0.0, 0.5, 15.0, 1e3] {
            for _ in 0..2000 {
                let p1: Vec<f64> = vars.iter().map(|v| sample(&mut r, v)).collect();
                let p2: Vec<f64> = vars.iter().map(|v| sample(&mut r, v)).collect();
                let (mut c1, mut c2) = sbx(&mut r, &vars, &p1, &p2, 1.0, eta);
                mutate(&mut r, &vars, &mut c1, 1.0, eta);
                mutate(&mut r, &vars, &mut c2, 1.0, eta);
                for c in [&c1, &c2] {
                    for (x, v) in c.iter().zip(&vars) {
                        assert!(v.contains(*x), "{x} outside {v:?} (eta {eta})");
                    }
                }
            }
        }
    }

    #[test]
    fn sbx_children_are_symmetric_about_the_parents_mean_away_from_bounds() {
        // Far from the bounds β ≈ 1 on both sides' terms … the children's mean is the
        // parents' mean (SBX preserves it when no bound clips).
        let vars = [Gene::Continuous {
            lower: -1e6,
            upper: 1e6,
        }];
        let mut r = rng();
        for _ in 0..200 {
            let (c1, c2) = sbx(&mut r, &vars, &[1.0], &[2.0], 1.0, 15.0);
            assert!(((c1[0] + c2[0]) - 3.0).abs() < 1e-6, "{c1:?} {c2:?}");
        }
    }

    #[test]
    fn discrete_mutation_always_changes_the_level_uniformly() {
        let vars = [Gene::Discrete { count: 4 }];
        let mut r = rng();
        let mut seen = [0usize; 4];
        for _ in 0..4000 {
            let mut x = [2.0];
            mutate(&mut r, &vars, &mut x, 1.0, 20.0);
            assert_ne!(x[0], 2.0);
            seen[x[0] as usize] += 1;
        }
        assert_eq!(seen[2], 0);
        for (level, &n) in seen.iter().enumerate() {
            if level != 2 {
                assert!((1200..1470).contains(&n), "{seen:?}");
            }
        }
    }

    #[test]
    fn repair_rounds_the_relaxation_to_levels_in_range() {
        let v = Gene::Discrete { count: 3 };
        assert_eq!(repair(&v, -0.5), 0.0);
        assert_eq!(repair(&v, 0.49), 0.0);
        assert_eq!(repair(&v, 0.5), 1.0);
        assert_eq!(repair(&v, 2.5), 2.0);
        assert_eq!(relaxed_bounds(&v), (-0.5, 2.5));
    }

    #[test]
    fn permutations_are_permutations() {
        let mut r = rng();
        for n in [1, 2, 5, 100] {
            let mut p = permutation(&mut r, n);
            p.sort_unstable();
            assert_eq!(p, (0..n).collect::<Vec<_>>());
        }
    }
}
