//! The hypervolume indicator (Zitzler & Thiele 1998): the Lebesgue measure of the
//! region a set of points dominates and the reference point bounds,
//!
//! HV(P, r) = λ( ⋃_{p ∈ P} [p₁, r₁] × … × [p_M, r_M] ),
//!
//! for minimisation. Points not strictly better than r in every objective, and
//! points with a non-finite coordinate (failed evaluations), add nothing.

use crate::base::error::{Error, Result};

/// The hypervolume of 2-objective points (both minimised) up to `reference`.
///
/// Sweep in ascending f₁: each point that lowers the best f₂ so far adds the strip
/// (r₁ − f₁)·(f₂,best − f₂). Dominated and duplicate points add nothing; points
/// with f₁ ≥ r₁ or f₂ ≥ r₂ or a non-finite coordinate are ignored. Cost
/// O(n log n). Returns 0 for no point (or a non-finite reference).
pub fn hypervolume_2d(points: &[[f64; 2]], reference: [f64; 2]) -> f64 {
    let mut kept: Vec<[f64; 2]> = points
        .iter()
        .filter(|p| p.iter().all(|c| c.is_finite()) && p[0] < reference[0] && p[1] < reference[1])
        .copied()
        .collect();
    if !(reference[0].is_finite() && reference[1].is_finite()) {
        return 0.0;
    }
    kept.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut best = reference[1];
    let mut area = 0.0;
    for p in kept {
        if p[1] < best {
            area += (reference[0] - p[0]) * (best - p[1]);
            best = p[1];
        }
    }
    area
}

/// The hypervolume of points with any number M ≥ 1 of objectives (all minimised)
/// up to `reference`, by slicing objectives (Hypervolume by Slicing Objectives,
/// While et al. 2006): sorted by the last objective, each slab between two
/// consecutive values is the (M − 1)-dimensional hypervolume of the points below
/// it times its thickness, down to [`hypervolume_2d`]'s sweep.
///
/// Cost O(n^(M−1) log n): fine for M = 3 and a few thousand points, slow for many
/// objectives. Points outside the reference box or with a non-finite coordinate
/// add nothing.
///
/// # Errors
/// [`Error::OutOfRange`] if the reference is empty or not finite, or a point has
/// another number of coordinates than the reference.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> Result<f64> {
    let m = reference.len();
    if m == 0 {
        return Err(Error::out_of_range(
            "reference",
            0.0,
            "needs one coordinate per objective",
        ));
    }
    if let Some(&r) = reference.iter().find(|r| !r.is_finite()) {
        return Err(Error::out_of_range(
            "reference",
            r,
            "every coordinate must be finite",
        ));
    }
    if let Some(p) = points.iter().find(|p| p.len() != m) {
        return Err(Error::out_of_range(
            "hypervolume point",
            p.len() as f64,
            &format!("must have {m} coordinates, as many as the reference"),
        ));
    }
    let kept: Vec<&[f64]> = points
        .iter()
        .filter(|p| p.iter().zip(reference).all(|(c, r)| c.is_finite() && c < r))
        .map(|p| p.as_slice())
        .collect();
    Ok(slice(kept, reference))
}

/// Hypervolume by slicing the last objective of `points` (all inside the box).
fn slice(mut points: Vec<&[f64]>, reference: &[f64]) -> f64 {
    let m = reference.len();
    match m {
        1 => points
            .iter()
            .map(|p| reference[0] - p[0])
            .fold(0.0, f64::max),
        2 => {
            let flat: Vec<[f64; 2]> = points.iter().map(|p| [p[0], p[1]]).collect();
            hypervolume_2d(&flat, [reference[0], reference[1]])
        }
        _ => {
            points.sort_by(|a, b| a[m - 1].total_cmp(&b[m - 1]));
            let mut volume = 0.0;
            for i in 0..points.len() {
                let top = points.get(i + 1).map_or(reference[m - 1], |p| p[m - 1]);
                let thickness = top - points[i][m - 1];
                if thickness > 0.0 {
                    let below: Vec<&[f64]> = points[..=i].iter().map(|p| &p[..m - 1]).collect();
                    volume += thickness * slice(below, &reference[..m - 1]);
                }
            }
            volume
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_is_its_volume_in_every_dimension() {
        for m in 1..=4 {
            let p = vec![vec![0.5; m]];
            let r = vec![1.0; m];
            let hv = hypervolume(&p, &r).unwrap();
            assert!((hv - 0.5f64.powi(m as i32)).abs() < 1e-15, "{m}: {hv}");
        }
    }

    #[test]
    fn the_general_form_agrees_with_the_sweep_in_2d() {
        let pts = [[0.1, 0.9], [0.4, 0.3], [0.2, 0.5], [0.5, 0.5], [0.9, 0.05]];
        let general: Vec<Vec<f64>> = pts.iter().map(|p| p.to_vec()).collect();
        let a = hypervolume_2d(&pts, [1.0, 1.0]);
        let b = hypervolume(&general, &[1.0, 1.0]).unwrap();
        assert_eq!(a, b);
    }
}
