//! Constraint domination, the fast non-dominated sort and the crowding distance
//! (Deb et al. 2002, §III and §VI).

use super::Evaluation;
use std::cmp::Ordering;

/// The violation that domination uses: +∞ for a design with a non-finite objective
/// or a NaN violation (a failed evaluation), 0 for a violation ≤ 0, else the
/// violation itself.
pub(super) fn effective_violation(e: &Evaluation) -> f64 {
    if e.violation.is_nan() || e.objectives.iter().any(|f| !f.is_finite()) {
        f64::INFINITY
    } else if e.violation <= 0.0 {
        0.0
    } else {
        e.violation
    }
}

/// Whether `a` Pareto-dominates `b`: no objective worse, at least one better
/// (objectives beyond the shorter list are ignored).
fn pareto_dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}

/// Domination given the effective violations of both.
fn dominates_with(a: &Evaluation, va: f64, b: &Evaluation, vb: f64) -> bool {
    match (va == 0.0, vb == 0.0) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => va < vb,
        (true, true) => pareto_dominates(&a.objectives, &b.objectives),
    }
}

/// Deb's constraint domination: whether `a` constrained-dominates `b`.
///
/// - a feasible design beats an infeasible one;
/// - of two infeasible designs, the one with the smaller violation wins (two equal
///   violations, e.g. two failed evaluations at +∞: neither);
/// - of two feasible designs, `a` wins if it Pareto-dominates `b`: no objective
///   larger and at least one smaller (minimisation).
///
/// A design is feasible when its violation is ≤ 0 and all its objectives are finite;
/// one with a non-finite objective or a NaN violation counts as infeasible with
/// violation +∞. Both should have the same number of objectives (objectives beyond
/// the shorter list are ignored). The relation is a strict partial order
/// (irreflexive, transitive), as the non-dominated sort needs.
pub fn constrained_dominates(a: &Evaluation, b: &Evaluation) -> bool {
    dominates_with(a, effective_violation(a), b, effective_violation(b))
}

/// The fast non-dominated sort of Deb et al. (2002, §III-A) under
/// [`constrained_dominates`]: the fronts F₁, F₂, … as lists of indices into `evals`.
///
/// F₁ holds the designs no other design dominates; Fₖ₊₁ those dominated only by
/// designs of F₁ … Fₖ. Every index appears in exactly one front; each front is in
/// ascending index order. Cost: O(M N²) comparisons and O(N²) memory for N designs
/// of M objectives. An empty input gives no fronts.
pub fn non_dominated_sort(evals: &[Evaluation]) -> Vec<Vec<usize>> {
    let n = evals.len();
    let violation: Vec<f64> = evals.iter().map(effective_violation).collect();
    // dominated[p]: the designs p dominates; count[q]: how many dominate q.
    let mut dominated: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for p in 0..n {
        for q in p + 1..n {
            if dominates_with(&evals[p], violation[p], &evals[q], violation[q]) {
                dominated[p].push(q);
                count[q] += 1;
            } else if dominates_with(&evals[q], violation[q], &evals[p], violation[p]) {
                dominated[q].push(p);
                count[p] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&p| count[p] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &p in &current {
            for &q in &dominated[p] {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        fronts.push(std::mem::replace(&mut current, next));
    }
    fronts
}

/// The crowding distance of each member of `front` (indices into `evals`), in the
/// order of `front` (Deb et al. 2002, §III-B).
///
/// For each objective m the members are sorted by f_m (ties by index); the two
/// extremes get +∞ and each interior member i adds
///
/// (f_m(i+1) − f_m(i−1)) / (f_m,max − f_m,min),
///
/// the side of the cuboid its neighbours span, normalised by the objective's range
/// over the front. An objective whose range over the front is zero contributes
/// nothing (and makes no extremes). A front of one or two members gets +∞ for each.
/// A member with a non-finite value of f_m (a failed evaluation) takes no part in
/// that objective's sweep, so NaN never enters a sort or a sum; a member whose
/// objectives are all non-finite has crowding 0. Cost: O(M K log K) for K members.
/// Indices outside `evals` count as members with no objectives.
pub fn crowding_distance(evals: &[Evaluation], front: &[usize]) -> Vec<f64> {
    let k = front.len();
    if k <= 2 {
        return vec![f64::INFINITY; k];
    }
    let value = |i: usize, m: usize| -> f64 {
        evals
            .get(front[i])
            .and_then(|e| e.objectives.get(m))
            .copied()
            .unwrap_or(f64::NAN)
    };
    let objectives = front
        .iter()
        .filter_map(|&i| evals.get(i).map(|e| e.objectives.len()))
        .max()
        .unwrap_or(0);
    let mut distance = vec![0.0; k];
    let mut order: Vec<usize> = Vec::with_capacity(k);
    for m in 0..objectives {
        order.clear();
        order.extend((0..k).filter(|&i| value(i, m).is_finite()));
        if order.len() < 2 {
            continue;
        }
        order.sort_by(|&a, &b| {
            value(a, m)
                .total_cmp(&value(b, m))
                .then(front[a].cmp(&front[b]))
        });
        let last = order.len() - 1;
        // Halves throughout: exact (powers of two) and never overflowing, even for a
        // range of 2·f64::MAX.
        let range = 0.5 * value(order[last], m) - 0.5 * value(order[0], m);
        if range.partial_cmp(&0.0) != Some(Ordering::Greater) {
            continue;
        }
        distance[order[0]] = f64::INFINITY;
        distance[order[last]] = f64::INFINITY;
        for j in 1..last {
            let span = 0.5 * value(order[j + 1], m) - 0.5 * value(order[j - 1], m);
            distance[order[j]] += span / range;
        }
    }
    distance
}
