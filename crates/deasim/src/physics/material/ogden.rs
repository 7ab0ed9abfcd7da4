//! The N-term incompressible Ogden model.
//!
//! Strain-energy density per reference volume (Pa), principal stretches λ₁, λ₂, λ₃
//! with λ₁λ₂λ₃ = 1:
//!
//! W = Σᵢ μᵢ/αᵢ (λ₁^αᵢ + λ₂^αᵢ + λ₃^αᵢ − 3).
//!
//! On the equi-biaxial path of the paper, λ₃ = λ (thickness stretch) and
//! λ₁ = λ₂ = λ^(−1/2):
//!
//! W(λ)   = Σᵢ μᵢ/αᵢ (2 λ^(−αᵢ/2) + λ^αᵢ − 3),
//! W′(λ)  = Σᵢ μᵢ (λ^(αᵢ−1) − λ^(−(αᵢ+2)/2)),
//! W″(λ)  = Σᵢ μᵢ ((αᵢ−1) λ^(αᵢ−2) + (αᵢ+2)/2 · λ^(−(αᵢ+4)/2)).
//!
//! The in-plane nominal stress of an equi-biaxial stretch λₚ (λ₃ = λₚ^(−2)) is
//! s(λₚ) = Σᵢ μᵢ (λₚ^(αᵢ−1) − λₚ^(−2αᵢ−1)), and the small-strain shear modulus is
//! μ₀ = Σᵢ μᵢαᵢ/2.

use super::Hyperelastic;
use crate::base::error::{Error, Result};
use crate::base::math;

/// One term (μᵢ, αᵢ) of an Ogden series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OgdenTerm {
    /// Modulus μᵢ, Pa.
    pub mu: f64,
    /// Exponent αᵢ (dimensionless, non-zero).
    pub alpha: f64,
}

/// An N-term Ogden strain-energy function.
///
/// ```
/// use deasim::physics::material::{Hyperelastic, Ogden};
/// let vhb = Ogden::new(&[3.0e4, -1.5e4], &[5.3, -3.8]).unwrap();
/// assert!((vhb.shear_modulus() - 1.08e5).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Ogden {
    terms: Vec<OgdenTerm>,
}

impl Ogden {
    /// Builds an Ogden model from matching lists of moduli μᵢ (Pa) and exponents αᵢ.
    ///
    /// Fails when the lists are empty, longer than [`super::MAX_OGDEN_TERMS`] or of
    /// different lengths, or when a value is not
    /// finite or an exponent is zero. Stability (μ₀ > 0) is checked by
    /// [`crate::physics::material::Material::new`].
    pub fn new(mu: &[f64], alpha: &[f64]) -> Result<Self> {
        if mu.is_empty() || mu.len() != alpha.len() {
            return Err(Error::invalid(
                "ogden",
                &format!("{} mu and {} alpha values", mu.len(), alpha.len()),
                "mu and alpha must be non-empty lists of the same length",
            ));
        }
        if mu.len() > super::MAX_OGDEN_TERMS {
            return Err(Error::out_of_range(
                "ogden terms",
                mu.len() as f64,
                &format!(
                    "an Ogden series has at most {} terms",
                    super::MAX_OGDEN_TERMS
                ),
            ));
        }
        let mut terms = Vec::with_capacity(mu.len());
        for (i, (&m, &a)) in mu.iter().zip(alpha).enumerate() {
            if !m.is_finite() {
                return Err(Error::out_of_range(
                    &format!("mu[{i}]"),
                    m,
                    "must be finite",
                ));
            }
            if !a.is_finite() || a == 0.0 {
                return Err(Error::out_of_range(
                    &format!("alpha[{i}]"),
                    a,
                    "must be finite and non-zero",
                ));
            }
            terms.push(OgdenTerm { mu: m, alpha: a });
        }
        Ok(Ogden { terms })
    }

    /// The terms of the series.
    pub fn terms(&self) -> &[OgdenTerm] {
        &self.terms
    }
}

impl Hyperelastic for Ogden {
    fn strain_energy(&self, l1: f64, l2: f64, l3: f64) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                t.mu / t.alpha
                    * (math::pow(l1, t.alpha) + math::pow(l2, t.alpha) + math::pow(l3, t.alpha)
                        - 3.0)
            })
            .sum()
    }

    fn shear_modulus(&self) -> f64 {
        self.terms.iter().map(|t| t.mu * t.alpha).sum::<f64>() / 2.0
    }

    fn thickness_energy(&self, lambda: f64) -> f64 {
        let ln = math::ln(lambda);
        self.terms
            .iter()
            .map(|t| {
                let a = math::exp(t.alpha * ln);
                t.mu / t.alpha * (2.0 / a.sqrt() + a - 3.0)
            })
            .sum()
    }

    #[inline]
    fn thickness_force(&self, lambda: f64) -> f64 {
        self.thickness_force_times_stretch(lambda) / lambda
    }

    #[inline]
    fn thickness_force_times_stretch(&self, lambda: f64) -> f64 {
        // λW′(λ) = Σ μᵢ (λ^αᵢ − λ^(−αᵢ/2)) = Σ μᵢ (sᵢ² − 1/sᵢ), sᵢ = λ^(αᵢ/2):
        // one ln, then one exp and one division per term.
        let half_ln = 0.5 * math::ln(lambda);
        // Straight-line code for the common two-term law (the same operations in the
        // same order as the loop below, so the same bits).
        if let [a, b] = self.terms.as_slice() {
            let sa = math::exp(a.alpha * half_ln);
            let sb = math::exp(b.alpha * half_ln);
            return 0.0 + a.mu * (sa * sa - 1.0 / sa) + b.mu * (sb * sb - 1.0 / sb);
        }
        let mut sum = 0.0;
        for t in &self.terms {
            let s = math::exp(t.alpha * half_ln);
            sum += t.mu * (s * s - 1.0 / s);
        }
        sum
    }

    /// g = Σ μᵢ(sᵢ² − 1/sᵢ) and g′ = Σ μᵢαᵢ(sᵢ² + 1/(2sᵢ))/λ, sᵢ = λ^(αᵢ/2): one ln
    /// and one exp per term for both.
    #[inline]
    fn thickness_force_times_stretch_and_slope(&self, lambda: f64) -> (f64, f64) {
        let half_ln = 0.5 * math::ln(lambda);
        let (mut g, mut dg) = (0.0, 0.0);
        for t in &self.terms {
            let s = math::exp(t.alpha * half_ln);
            let inv = 1.0 / s;
            g += t.mu * (s * s - inv);
            dg += t.mu * t.alpha * (s * s + 0.5 * inv);
        }
        (g, dg / lambda)
    }

    fn thickness_stiffness(&self, lambda: f64) -> f64 {
        let ln = math::ln(lambda);
        let inv2 = 1.0 / (lambda * lambda);
        self.terms
            .iter()
            .map(|t| {
                let a = math::exp(t.alpha * ln);
                t.mu * ((t.alpha - 1.0) * a + (t.alpha + 2.0) / 2.0 / a.sqrt())
            })
            .sum::<f64>()
            * inv2
    }

    fn biaxial_nominal_stresses(&self, l1: f64, l2: f64) -> (f64, f64) {
        // ∂/∂λ₁ of Σ μ/α (λ₁^α + λ₂^α + (λ₁λ₂)^(−α) − 3) = Σ μ (λ₁^α − λ₃^α)/λ₁.
        let l3 = 1.0 / (l1 * l2);
        let (mut a, mut b) = (0.0, 0.0);
        for t in &self.terms {
            let p3 = math::pow(l3, t.alpha);
            a += t.mu * (math::pow(l1, t.alpha) - p3);
            b += t.mu * (math::pow(l2, t.alpha) - p3);
        }
        (a / l1, b / l2)
    }

    fn equibiaxial_nominal_stress(&self, lp: f64) -> f64 {
        self.terms
            .iter()
            .map(|t| t.mu * (math::pow(lp, t.alpha - 1.0) - math::pow(lp, -2.0 * t.alpha - 1.0)))
            .sum()
    }

    fn equibiaxial_nominal_stress_slope(&self, lp: f64) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                t.mu * ((t.alpha - 1.0) * math::pow(lp, t.alpha - 2.0)
                    + (2.0 * t.alpha + 1.0) * math::pow(lp, -2.0 * t.alpha - 2.0))
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn vhb() -> Ogden {
        Ogden::new(&[3.0e4, -1.5e4], &[5.3, -3.8]).unwrap()
    }

    /// Central finite difference of f at x with step h.
    fn fd(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn thickness_path_matches_principal_energy() {
        let m = vhb();
        for &l in &[0.3f64, 0.39, 0.7, 1.0, 1.4, 2.1] {
            let s = math::pow(l, -0.5);
            assert_relative_eq!(
                m.thickness_energy(l),
                m.strain_energy(s, s, l),
                max_relative = 1e-12,
                epsilon = 1e-9
            );
        }
        assert_eq!(m.thickness_energy(1.0), 0.0);
    }

    #[test]
    fn force_and_stiffness_are_derivatives_of_energy() {
        let m = vhb();
        for &l in &[0.3, 0.39, 0.7, 1.0, 1.4, 2.1] {
            let h = 1e-6 * l;
            assert_relative_eq!(
                m.thickness_force(l),
                fd(|x| m.thickness_energy(x), l, h),
                max_relative = 1e-7,
                epsilon = 1e-3
            );
            assert_relative_eq!(
                m.thickness_stiffness(l),
                fd(|x| m.thickness_force(x), l, h),
                max_relative = 1e-7,
                epsilon = 1e-2
            );
        }
    }

    #[test]
    fn equibiaxial_stress_is_energy_derivative_in_plane() {
        // s = ∂W/∂λ₁ along λ₁ = λ₂ = λp, λ₃ = λp⁻², per unit reference area of one
        // in-plane face: d/dλp [W(λp, λp, λp⁻²)] = 2 s(λp).
        let m = vhb();
        for &lp in &[1.0, 1.2, 1.6, 2.0, 3.0] {
            let w = |x: f64| m.strain_energy(x, x, 1.0 / (x * x));
            assert_relative_eq!(
                2.0 * m.equibiaxial_nominal_stress(lp),
                fd(w, lp, 1e-6),
                max_relative = 1e-7,
                epsilon = 1e-2
            );
            assert_relative_eq!(
                m.equibiaxial_nominal_stress_slope(lp),
                fd(|x| m.equibiaxial_nominal_stress(x), lp, 1e-6),
                max_relative = 1e-7
            );
        }
    }

    #[test]
    fn small_strain_shear_modulus_from_stress_slope() {
        // Equi-biaxial stress slope at λp = 1 is 6μ₀ for any incompressible solid.
        let m = vhb();
        assert_relative_eq!(
            m.equibiaxial_nominal_stress_slope(1.0),
            6.0 * m.shear_modulus(),
            max_relative = 1e-12
        );
    }

    #[test]
    fn rejects_bad_series() {
        assert!(Ogden::new(&[], &[]).is_err());
        assert!(Ogden::new(&[1.0], &[1.0, 2.0]).is_err());
        assert!(Ogden::new(&[1.0], &[0.0]).is_err());
        assert!(Ogden::new(&[f64::NAN], &[2.0]).is_err());
    }
}
