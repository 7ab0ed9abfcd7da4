//! Static electromechanical stability (inertia dropped): the pull-in limit.
//!
//! With λ̈ = λ̇ = 0, Eq. (19) reduces to W′(λ) + εE²/λ³ + q λ^(−3/2) = 0, i.e. the
//! nominal field that holds the film at thickness stretch λ is
//!
//! E(λ)² = −(λ³W′(λ) + q λ^(3/2)) / ε.
//!
//! With a stretch-dependent permittivity ε(λ) ([`crate::physics::material::Dielectric`]) the
//! divisor is the force permittivity ε_f(λ) = ε(λ) − ½λε′(λ); every function here
//! takes either a constant ε (an `f64`) or a [`Permittivity`].
//!
//! Starting from the rest state λᵣ (E = 0), thinning the film (λ ↓) raises E until,
//! for a material that does not stiffen fast enough, E(λ) peaks: the peak is the
//! critical (pull-in / snap-through) field E_c, reached at λ_c; beyond it no nearby
//! equilibrium exists and the film collapses or snaps to a thinner branch. The critical
//! voltage of the one-eighth model is V_c = E_c·H₀ (physical voltage 2V_c).
//!
//! Classical check (tested): a neo-Hookean film without pre-stretch has
//! E_c = 0.687·√(μ/ε) at an in-plane stretch of 2^(1/3) (Zhao & Suo 2007).

use crate::base::math;
use crate::physics::material::{ConstitutiveLaw, Hyperelastic, Permittivity};

/// The static pull-in point of a design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PullIn {
    /// Critical nominal field E_c = V₀/H₀ at the peak, V/m.
    pub field: f64,
    /// Thickness stretch λ_c at the peak.
    pub lambda: f64,
}

impl PullIn {
    /// In-plane stretch λ_c^(−1/2) at the peak.
    pub fn in_plane_stretch(&self) -> f64 {
        1.0 / self.lambda.sqrt()
    }
}

/// E(λ)² of the static equilibrium (may be negative: no equilibrium under any field).
pub fn field_squared(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    dead_load: f64,
    lambda: f64,
) -> f64 {
    -(lambda * lambda * law.thickness_force_times_stretch(lambda)
        + dead_load * lambda * lambda.sqrt())
        / permittivity.force(lambda)
}

/// The first peak of E(λ) met when thinning the film from `rest` (its zero-field
/// thickness stretch) down to `rest`·1e-3, or `None` if E rises monotonically there
/// (strain stiffening prevents pull-in in that range).
pub fn pull_in(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    dead_load: f64,
    rest: f64,
) -> Option<PullIn> {
    let e2 = |l: f64| field_squared(law, permittivity, dead_load, l);
    // Logarithmic scan downwards, then golden-section refinement of the bracket.
    let n = 4000;
    let ratio = math::pow(1e-3f64, 1.0 / n as f64);
    let mut prev_l = rest;
    let mut prev = e2(rest);
    let mut l = rest * ratio;
    let mut cur = e2(l);
    for _ in 0..n {
        let next_l = l * ratio;
        let next = e2(next_l);
        if cur > 0.0 && cur >= prev && cur > next {
            // Peak bracketed in [next_l, prev_l].
            let (mut a, mut b) = (next_l, prev_l);
            let g = (5f64.sqrt() - 1.0) / 2.0;
            let mut c = b - g * (b - a);
            let mut d = a + g * (b - a);
            for _ in 0..200 {
                if e2(c) > e2(d) {
                    b = d;
                } else {
                    a = c;
                }
                c = b - g * (b - a);
                d = a + g * (b - a);
                if (b - a) <= 1e-14 * b {
                    break;
                }
            }
            let lc = 0.5 * (a + b);
            return Some(PullIn {
                field: e2(lc).sqrt(),
                lambda: lc,
            });
        }
        prev_l = l;
        prev = cur;
        l = next_l;
        cur = next;
    }
    let _ = prev_l;
    None
}

/// One point of the static voltage–stretch curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Thickness stretch λ.
    pub lambda: f64,
    /// Nominal field E = V₀/H₀ that holds the film there, V/m.
    pub field: f64,
    /// Whether the equilibrium is stable (dE/dλ < 0 when thinning, i.e. the effective
    /// stiffness is positive).
    pub stable: bool,
}

/// The static curve from the rest state down to `rest`·`lowest`, with its peaks
/// (pull-in) and valleys (where a snapped-through film restabilises).
#[derive(Debug, Clone, PartialEq)]
pub struct StaticCurve {
    /// Points, from the rest state towards thinner films.
    pub points: Vec<CurvePoint>,
    /// Local maxima of E(λ) (pull-in / snap-through points), thickest first.
    pub peaks: Vec<PullIn>,
    /// Local minima of E(λ) after a peak.
    pub valleys: Vec<PullIn>,
}

/// Samples E(λ) on `n` logarithmically spaced stretches from `rest` down to
/// `rest`·`lowest` and classifies the branches.
pub fn static_curve(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    dead_load: f64,
    rest: f64,
    lowest: f64,
    n: usize,
) -> StaticCurve {
    let ratio = math::pow(lowest, 1.0 / (n.max(2) - 1) as f64);
    let lambdas: Vec<f64> = (0..n.max(2)).map(|i| rest * ratio.powi(i as i32)).collect();
    let e2: Vec<f64> = lambdas
        .iter()
        .map(|&l| field_squared(law, permittivity, dead_load, l))
        .collect();
    let mut points = Vec::with_capacity(lambdas.len());
    let mut peaks = Vec::new();
    let mut valleys = Vec::new();
    for i in 0..lambdas.len() {
        let prev = if i > 0 { e2[i - 1] } else { e2[i] };
        let next = if i + 1 < e2.len() { e2[i + 1] } else { e2[i] };
        // Thinning (index up) must need a rising field for stability.
        let stable = if i + 1 < e2.len() {
            next >= e2[i]
        } else {
            e2[i] >= prev
        };
        points.push(CurvePoint {
            lambda: lambdas[i],
            field: e2[i].max(0.0).sqrt(),
            stable,
        });
        if i > 0 && i + 1 < e2.len() {
            if e2[i] > 0.0 && e2[i] >= prev && e2[i] > next {
                peaks.push(PullIn {
                    field: e2[i].sqrt(),
                    lambda: lambdas[i],
                });
            } else if !peaks.is_empty() && e2[i] <= prev && e2[i] < next {
                valleys.push(PullIn {
                    field: e2[i].max(0.0).sqrt(),
                    lambda: lambdas[i],
                });
            }
        }
    }
    if let Some(first) = peaks.first_mut() {
        if let Some(refined) = pull_in(law, permittivity, dead_load, rest) {
            *first = refined;
        }
    }
    StaticCurve {
        points,
        peaks,
        valleys,
    }
}

/// The thickness stretch of the static equilibrium under the nominal field `field`
/// on the branch connected to the rest state, or `None` past pull-in.
pub fn equilibrium(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    dead_load: f64,
    rest: f64,
    field: f64,
) -> Option<f64> {
    let target = field * field;
    if target == 0.0 {
        return Some(rest);
    }
    let e2 = |l: f64| field_squared(law, permittivity, dead_load, l);
    let limit = pull_in(law, permittivity, dead_load, rest);
    if limit.is_some_and(|p| target > p.field * p.field) {
        return None;
    }
    let floor = limit.map_or(rest * 1e-3, |p| p.lambda);
    // E² rises from 0 at `rest` to its peak at `floor`: bisect for E² = target.
    let (mut hi, mut lo) = (rest, floor);
    if e2(lo) < target {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if e2(mid) < target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The smallest Gent locking parameter J_lim for which a film pre-stretched
/// equi-biaxially to `prestretch` and held there by its dead load s(λₚ) (computed with
/// the same J_lim) still has a static pull-in peak; below it strain stiffening removes
/// the snap-through. Found by bisection on the existence of the peak in
/// J_lim ∈ [1e-3, 1e4]; `None` if a peak exists (or not) over the whole range.
pub fn gent_critical_jlim(shear_modulus: f64, permittivity: f64, prestretch: f64) -> Option<f64> {
    use crate::physics::material::InvariantModel;
    let rest = 1.0 / (prestretch * prestretch);
    let has_peak = |jlim: f64| {
        let law = ConstitutiveLaw::Invariant(InvariantModel::Gent {
            shear_modulus,
            jlim,
        });
        let q = law.equibiaxial_nominal_stress(prestretch);
        q.is_finite() && pull_in(&law, permittivity, q, rest).is_some()
    };
    let (mut lo, mut hi) = (1e-3, 1e4);
    if has_peak(lo) || !has_peak(hi) {
        return None;
    }
    for _ in 0..100 {
        let mid = (lo * hi).sqrt();
        if has_peak(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi / lo < 1.0 + 1e-10 {
            break;
        }
    }
    Some(hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Ogden;
    use approx::assert_relative_eq;

    fn neo_hookean(mu: f64) -> ConstitutiveLaw {
        // Ogden with one term α = 2 and μ₁ = μ is neo-Hookean with shear modulus μ.
        ConstitutiveLaw::Ogden(Ogden::new(&[mu], &[2.0]).unwrap())
    }

    #[test]
    fn classical_neo_hookean_pull_in() {
        let (mu, eps) = (1e5, 4e-11);
        let p = pull_in(&neo_hookean(mu), eps, 0.0, 1.0).unwrap();
        // E² = μ(λ − λ⁴)/ε peaks at λ = 4^(−1/3): E_c = √(μ/ε)·√(3/4^(4/3)) = 0.687√(μ/ε).
        assert_relative_eq!(p.lambda, math::pow(4f64, -1.0 / 3.0), max_relative = 1e-7);
        assert_relative_eq!(
            p.in_plane_stretch(),
            math::pow(2f64, 1.0 / 3.0),
            max_relative = 1e-7
        );
        let exact = (0.75 * math::pow(4f64, -1.0 / 3.0)).sqrt();
        assert_relative_eq!(p.field / (mu / eps).sqrt(), exact, max_relative = 1e-10);
        assert!((p.field / (mu / eps).sqrt() - 0.687).abs() < 5e-4);
    }

    #[test]
    fn gent_stiffening_removes_the_snap_through_below_a_critical_jlim() {
        use crate::physics::material::InvariantModel;
        let (mu, eps) = (5e4, 4e-11);
        let jc = gent_critical_jlim(mu, eps, 1.0).unwrap();
        let law = |j: f64| {
            ConstitutiveLaw::Invariant(InvariantModel::Gent {
                shear_modulus: mu,
                jlim: j,
            })
        };
        assert!(pull_in(&law(jc * 1.01), eps, 0.0, 1.0).is_some());
        assert!(pull_in(&law(jc * 0.99), eps, 0.0, 1.0).is_none());
        // At J_crit the peak and the valley merge: E(λ)² has an inflection with zero
        // slope, i.e. min over λ of dE²/dλ (thinning direction) is 0.
        let e2 = |l: f64| field_squared(&law(jc), eps, 0.0, l);
        let slope = |l: f64| (e2(l * (1.0 + 1e-6)) - e2(l * (1.0 - 1e-6))) / (2e-6 * l);
        let scale = mu / eps;
        let min_slope = (1..2000)
            .map(|i| slope(0.05 + i as f64 * 0.95 / 2000.0))
            .fold(f64::INFINITY, |a, b| a.min(-b));
        assert!(min_slope.abs() < 1e-4 * scale, "{min_slope:e} vs {scale:e}");
        // A large J_lim is neo-Hookean: the classical peak.
        let p = pull_in(&law(1e6), eps, 0.0, 1.0).unwrap();
        assert_relative_eq!(p.field / scale.sqrt(), 0.687, epsilon = 1e-3);
        // Pre-stretch held by its dead load shifts the critical J_lim.
        let jc_pre = gent_critical_jlim(mu, eps, 1.5).unwrap();
        assert!((jc_pre / jc - 1.0).abs() > 1e-3, "{jc_pre} vs {jc}");
    }

    #[test]
    fn dead_load_prestretch_shifts_the_neo_hookean_peak() {
        // With q = s(λp) = μ(λp − λp⁻⁵): E² = (μ(λ − λ⁴) − qλ^(3/2))/ε, whose peak solves
        // μ(1 − 4λ³) = (3/2) q λ^(1/2) (closed-form condition, checked by its residual).
        let (mu, eps) = (2e4, 4e-11);
        let law = neo_hookean(mu);
        let mut last_field = f64::INFINITY;
        for lp in [1.0f64, 1.2, 1.5, 2.0] {
            let q = law.equibiaxial_nominal_stress(lp);
            assert_relative_eq!(
                q,
                mu * (lp - lp.powi(-5)),
                max_relative = 1e-12,
                epsilon = 1e-9
            );
            let p = pull_in(&law, eps, q, 1.0 / (lp * lp)).unwrap();
            let residual = mu * (1.0 - 4.0 * p.lambda.powi(3)) - 1.5 * q * p.lambda.sqrt();
            assert!(residual.abs() < 1e-6 * mu, "λp = {lp}: residual {residual}");
            assert!(
                p.field < last_field,
                "the critical field falls with dead-load pre-stretch"
            );
            last_field = p.field;
        }
    }

    #[test]
    fn curve_marks_the_unstable_branch_and_equilibria_invert_it() {
        let law = neo_hookean(2e4);
        let c = static_curve(&law, 4e-11, 0.0, 1.0, 1e-3, 1000);
        assert_eq!(c.peaks.len(), 1);
        let peak = c.peaks[0];
        assert!(c
            .points
            .iter()
            .filter(|p| p.lambda > peak.lambda * 1.01)
            .all(|p| p.stable));
        assert!(c
            .points
            .iter()
            .filter(|p| p.lambda < peak.lambda * 0.99)
            .all(|p| !p.stable));
        for frac in [0.1, 0.5, 0.9] {
            let l = equilibrium(&law, 4e-11, 0.0, 1.0, frac * peak.field).unwrap();
            assert!(l > peak.lambda);
            assert_relative_eq!(
                field_squared(&law, 4e-11, 0.0, l).sqrt(),
                frac * peak.field,
                max_relative = 1e-9
            );
        }
        assert!(equilibrium(&law, 4e-11, 0.0, 1.0, 1.01 * peak.field).is_none());
    }

    #[test]
    fn vhb_presets_stiffen_past_pull_in_only_if_soft_enough() {
        // VHB4910's α₂ < 0 term makes E(λ)² grow without bound as λ → 0, but a peak
        // (snap-through) may still exist; whatever it reports must be a local maximum.
        let m = crate::physics::material::Material::vhb4910();
        if let Some(p) = pull_in(m.law(), m.permittivity(), 0.0, 1.0) {
            let e = |l: f64| field_squared(m.law(), m.permittivity(), 0.0, l);
            assert!(e(p.lambda) >= e(p.lambda * 1.001) && e(p.lambda) >= e(p.lambda * 0.999));
        }
    }
}
