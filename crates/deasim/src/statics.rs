//! Static electromechanical stability (inertia dropped): the pull-in limit.
//!
//! With λ̈ = λ̇ = 0, Eq. (19) reduces to W′(λ) + εE²/λ³ + q λ^(−3/2) = 0, i.e. the
//! nominal field that holds the film at thickness stretch λ is
//!
//! E(λ)² = −(λ³W′(λ) + q λ^(3/2)) / ε.
//!
//! Starting from the rest state λᵣ (E = 0), thinning the film (λ ↓) raises E until,
//! for a material that does not stiffen fast enough, E(λ) peaks: the peak is the
//! critical (pull-in / snap-through) field E_c, reached at λ_c; beyond it no nearby
//! equilibrium exists and the film collapses or snaps to a thinner branch. The critical
//! voltage of the one-eighth model is V_c = E_c·H₀ (physical voltage 2V_c).
//!
//! Classical check (tested): a neo-Hookean film without pre-stretch has
//! E_c = 0.687·√(μ/ε) at an in-plane stretch of 2^(1/3) (Zhao & Suo 2007).

use crate::material::{ConstitutiveLaw, Hyperelastic};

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
pub fn field_squared(law: &ConstitutiveLaw, permittivity: f64, dead_load: f64, lambda: f64) -> f64 {
    -(lambda * lambda * law.thickness_force_times_stretch(lambda)
        + dead_load * lambda * lambda.sqrt())
        / permittivity
}

/// The first peak of E(λ) met when thinning the film from `rest` (its zero-field
/// thickness stretch) down to `rest`·1e-3, or `None` if E rises monotonically there
/// (strain stiffening prevents pull-in in that range).
pub fn pull_in(
    law: &ConstitutiveLaw,
    permittivity: f64,
    dead_load: f64,
    rest: f64,
) -> Option<PullIn> {
    let e2 = |l: f64| field_squared(law, permittivity, dead_load, l);
    // Logarithmic scan downwards, then golden-section refinement of the bracket.
    let n = 4000;
    let ratio = (1e-3f64).powf(1.0 / n as f64);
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

/// The smallest Gent locking parameter J_lim for which a film pre-stretched
/// equi-biaxially to `prestretch` and held there by its dead load s(λₚ) (computed with
/// the same J_lim) still has a static pull-in peak; below it strain stiffening removes
/// the snap-through. Found by bisection on the existence of the peak in
/// J_lim ∈ [1e-3, 1e4]; `None` if a peak exists (or not) over the whole range.
pub fn gent_critical_jlim(shear_modulus: f64, permittivity: f64, prestretch: f64) -> Option<f64> {
    use crate::material::InvariantModel;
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
    use crate::material::Ogden;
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
        assert_relative_eq!(p.lambda, 4f64.powf(-1.0 / 3.0), max_relative = 1e-7);
        assert_relative_eq!(
            p.in_plane_stretch(),
            2f64.powf(1.0 / 3.0),
            max_relative = 1e-7
        );
        let exact = (0.75 * 4f64.powf(-1.0 / 3.0)).sqrt();
        assert_relative_eq!(p.field / (mu / eps).sqrt(), exact, max_relative = 1e-10);
        assert!((p.field / (mu / eps).sqrt() - 0.687).abs() < 5e-4);
    }

    #[test]
    fn gent_stiffening_removes_the_snap_through_below_a_critical_jlim() {
        use crate::material::InvariantModel;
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
    fn vhb_presets_stiffen_past_pull_in_only_if_soft_enough() {
        // VHB4910's α₂ < 0 term makes E(λ)² grow without bound as λ → 0, but a peak
        // (snap-through) may still exist; whatever it reports must be a local maximum.
        let m = crate::material::Material::vhb4910();
        if let Some(p) = pull_in(m.law(), m.permittivity(), 0.0, 1.0) {
            let e = |l: f64| field_squared(m.law(), m.permittivity(), 0.0, l);
            assert!(e(p.lambda) >= e(p.lambda * 1.001) && e(p.lambda) >= e(p.lambda * 0.999));
        }
    }
}
