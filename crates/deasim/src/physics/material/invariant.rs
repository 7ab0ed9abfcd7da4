//! Invariant-based incompressible models: neo-Hookean, Mooney–Rivlin, Yeoh, Gent.
//!
//! W = W(I₁, I₂) with I₁ = λ₁² + λ₂² + λ₃², I₂ = λ₁⁻² + λ₂⁻² + λ₃⁻² (λ₁λ₂λ₃ = 1):
//!
//! | model | W | μ₀ |
//! |---|---|---|
//! | neo-Hookean | μ/2 (I₁ − 3) | μ |
//! | Mooney–Rivlin | C₁₀(I₁ − 3) + C₀₁(I₂ − 3) | 2(C₁₀ + C₀₁) |
//! | Yeoh | C₁₀(I₁−3) + C₂₀(I₁−3)² + C₃₀(I₁−3)³ | 2C₁₀ |
//! | Gent | −(μJ_lim/2) ln(1 − (I₁ − 3)/J_lim) | μ |
//!
//! On the equi-biaxial thickness path (λ₁ = λ₂ = λ^(−1/2), λ₃ = λ):
//! I₁ = 2/λ + λ², I₂ = 2λ + λ⁻², and W′(λ) = W₁I₁′ + W₂I₂′,
//! W″ = W₁₁I₁′² + 2W₁₂I₁′I₂′ + W₂₂I₂′² + W₁I₁″ + W₂I₂″ (Wᵢ = ∂W/∂Iᵢ).
//! For the in-plane pre-stretch λₚ (λ₃ = λₚ⁻²): I₁ = 2λₚ² + λₚ⁻⁴, I₂ = 2λₚ⁻² + λₚ⁴ and
//! s(λₚ) = ½ dW/dλₚ. Gent locks at I₁ − 3 = J_lim: beyond it W is undefined (NaN),
//! which the solvers treat as leaving the domain.

use super::Hyperelastic;
use crate::base::error::{Error, Result};
use crate::base::math;

/// An invariant-based strain-energy function.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum InvariantModel {
    /// Neo-Hookean with shear modulus μ (Pa).
    NeoHookean {
        /// μ, Pa.
        shear_modulus: f64,
    },
    /// Mooney–Rivlin with C₁₀, C₀₁ (Pa).
    MooneyRivlin {
        /// C₁₀, Pa.
        c10: f64,
        /// C₀₁, Pa.
        c01: f64,
    },
    /// Yeoh with C₁₀, C₂₀, C₃₀ (Pa).
    Yeoh {
        /// C₁₀, Pa.
        c10: f64,
        /// C₂₀, Pa.
        c20: f64,
        /// C₃₀, Pa.
        c30: f64,
    },
    /// Gent with shear modulus μ (Pa) and locking parameter J_lim.
    Gent {
        /// μ, Pa.
        shear_modulus: f64,
        /// J_lim (> 0): the largest admissible I₁ − 3.
        jlim: f64,
    },
}

/// W and its first and second derivatives in (I₁, I₂).
struct Derivs {
    w: f64,
    w1: f64,
    w2: f64,
    w11: f64,
    w12: f64,
    w22: f64,
}

impl InvariantModel {
    /// Checks that every constant is finite, J_lim > 0 and the small-strain shear
    /// modulus μ₀ > 0 (stability along the whole path: [`super::check_path_stability`]).
    pub fn validate(&self) -> Result<()> {
        let values: Vec<(&str, f64)> = match *self {
            InvariantModel::NeoHookean { shear_modulus } => vec![("shear_modulus", shear_modulus)],
            InvariantModel::MooneyRivlin { c10, c01 } => vec![("c10", c10), ("c01", c01)],
            InvariantModel::Yeoh { c10, c20, c30 } => {
                vec![("c10", c10), ("c20", c20), ("c30", c30)]
            }
            InvariantModel::Gent {
                shear_modulus,
                jlim,
            } => {
                if !(jlim.is_finite() && jlim > 0.0) {
                    return Err(Error::out_of_range(
                        "jlim",
                        jlim,
                        "must be a finite number > 0",
                    ));
                }
                vec![("shear_modulus", shear_modulus)]
            }
        };
        for (name, v) in values {
            if !v.is_finite() {
                return Err(Error::out_of_range(name, v, "must be finite"));
            }
        }
        // Stable at small strain: μ₀ > 0 (a negative modulus stores negative energy;
        // in a Maxwell branch it would dissipate negative energy).
        let mu0 = self.shear_modulus();
        if mu0.is_nan() || mu0 <= 0.0 {
            let (name, expected) = match self {
                InvariantModel::NeoHookean { .. } | InvariantModel::Gent { .. } => {
                    ("shear_modulus", "must be > 0 (Pa)".to_string())
                }
                InvariantModel::MooneyRivlin { c10, c01 } => (
                    "c10 + c01",
                    format!("must be > 0: the small-strain shear modulus is 2(c10 + c01) (c10 = {c10}, c01 = {c01} Pa)"),
                ),
                InvariantModel::Yeoh { .. } => (
                    "c10",
                    "must be > 0: the small-strain shear modulus is 2·c10".to_string(),
                ),
            };
            let value = match *self {
                InvariantModel::MooneyRivlin { c10, c01 } => c10 + c01,
                InvariantModel::Yeoh { c10, .. } => c10,
                _ => mu0,
            };
            return Err(Error::out_of_range(name, value, &expected));
        }
        Ok(())
    }

    /// The model name as written in material files.
    pub fn name(&self) -> &'static str {
        match self {
            InvariantModel::NeoHookean { .. } => "neo-hookean",
            InvariantModel::MooneyRivlin { .. } => "mooney-rivlin",
            InvariantModel::Yeoh { .. } => "yeoh",
            InvariantModel::Gent { .. } => "gent",
        }
    }

    fn derivs(&self, i1: f64, i2: f64) -> Derivs {
        let x = i1 - 3.0;
        match *self {
            InvariantModel::NeoHookean { shear_modulus: mu } => Derivs {
                w: 0.5 * mu * x,
                w1: 0.5 * mu,
                w2: 0.0,
                w11: 0.0,
                w12: 0.0,
                w22: 0.0,
            },
            InvariantModel::MooneyRivlin { c10, c01 } => Derivs {
                w: c10 * x + c01 * (i2 - 3.0),
                w1: c10,
                w2: c01,
                w11: 0.0,
                w12: 0.0,
                w22: 0.0,
            },
            InvariantModel::Yeoh { c10, c20, c30 } => Derivs {
                w: c10 * x + c20 * x * x + c30 * x * x * x,
                w1: c10 + 2.0 * c20 * x + 3.0 * c30 * x * x,
                w2: 0.0,
                w11: 2.0 * c20 + 6.0 * c30 * x,
                w12: 0.0,
                w22: 0.0,
            },
            InvariantModel::Gent {
                shear_modulus: mu,
                jlim,
            } => {
                let r = 1.0 - x / jlim;
                if r <= 0.0 {
                    return Derivs {
                        w: f64::NAN,
                        w1: f64::NAN,
                        w2: 0.0,
                        w11: f64::NAN,
                        w12: 0.0,
                        w22: 0.0,
                    };
                }
                Derivs {
                    w: -0.5 * mu * jlim * math::ln(r),
                    w1: 0.5 * mu / r,
                    w2: 0.0,
                    w11: 0.5 * mu / (jlim * r * r),
                    w12: 0.0,
                    w22: 0.0,
                }
            }
        }
    }

    /// The stretch λₚ at which the equi-biaxial in-plane stretch locks (Gent only):
    /// 2λₚ² + λₚ⁻⁴ − 3 = J_lim.
    pub fn locking_prestretch(&self) -> Option<f64> {
        let InvariantModel::Gent { jlim, .. } = *self else {
            return None;
        };
        let g = |l: f64| 2.0 * l * l + l.powi(-4) - 3.0 - jlim;
        let (mut lo, mut hi) = (1.0, 2.0);
        while g(hi) < 0.0 {
            lo = hi;
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

impl Hyperelastic for InvariantModel {
    fn strain_energy(&self, l1: f64, l2: f64, l3: f64) -> f64 {
        let i1 = l1 * l1 + l2 * l2 + l3 * l3;
        let i2 = 1.0 / (l1 * l1) + 1.0 / (l2 * l2) + 1.0 / (l3 * l3);
        self.derivs(i1, i2).w
    }

    fn shear_modulus(&self) -> f64 {
        match *self {
            InvariantModel::NeoHookean { shear_modulus }
            | InvariantModel::Gent { shear_modulus, .. } => shear_modulus,
            InvariantModel::MooneyRivlin { c10, c01 } => 2.0 * (c10 + c01),
            InvariantModel::Yeoh { c10, .. } => 2.0 * c10,
        }
    }

    fn thickness_energy(&self, l: f64) -> f64 {
        self.derivs(2.0 / l + l * l, 2.0 * l + 1.0 / (l * l)).w
    }

    fn thickness_force(&self, l: f64) -> f64 {
        let d = self.derivs(2.0 / l + l * l, 2.0 * l + 1.0 / (l * l));
        d.w1 * (2.0 * l - 2.0 / (l * l)) + d.w2 * (2.0 - 2.0 / (l * l * l))
    }

    fn thickness_stiffness(&self, l: f64) -> f64 {
        let d = self.derivs(2.0 / l + l * l, 2.0 * l + 1.0 / (l * l));
        let (a, b) = (2.0 * l - 2.0 / (l * l), 2.0 - 2.0 / (l * l * l));
        let (a2, b2) = (2.0 + 4.0 / (l * l * l), 6.0 / l.powi(4));
        d.w11 * a * a + 2.0 * d.w12 * a * b + d.w22 * b * b + d.w1 * a2 + d.w2 * b2
    }

    fn biaxial_nominal_stresses(&self, l1: f64, l2: f64) -> (f64, f64) {
        // I₁ = λ₁² + λ₂² + λ₃², I₂ = λ₁⁻² + λ₂⁻² + λ₃⁻², λ₃ = 1/(λ₁λ₂):
        // ∂I₁/∂λ₁ = 2(λ₁ − λ₃²/λ₁), ∂I₂/∂λ₁ = 2(λ₃⁻²/λ₁ − λ₁⁻³).
        let l3 = 1.0 / (l1 * l2);
        let (i1, i2) = (
            l1 * l1 + l2 * l2 + l3 * l3,
            1.0 / (l1 * l1) + 1.0 / (l2 * l2) + 1.0 / (l3 * l3),
        );
        let d = self.derivs(i1, i2);
        let s = |a: f64| {
            d.w1 * 2.0 * (a - l3 * l3 / a) + d.w2 * 2.0 * (1.0 / (l3 * l3 * a) - a.powi(-3))
        };
        (s(l1), s(l2))
    }

    fn equibiaxial_nominal_stress(&self, p: f64) -> f64 {
        let d = self.derivs(2.0 * p * p + p.powi(-4), 2.0 / (p * p) + p.powi(4));
        0.5 * (d.w1 * (4.0 * p - 4.0 * p.powi(-5)) + d.w2 * (4.0 * p.powi(3) - 4.0 * p.powi(-3)))
    }

    fn equibiaxial_nominal_stress_slope(&self, p: f64) -> f64 {
        let d = self.derivs(2.0 * p * p + p.powi(-4), 2.0 / (p * p) + p.powi(4));
        let (a, b) = (
            4.0 * p - 4.0 * p.powi(-5),
            4.0 * p.powi(3) - 4.0 * p.powi(-3),
        );
        let (a2, b2) = (4.0 + 20.0 * p.powi(-6), 12.0 * p * p + 12.0 * p.powi(-4));
        0.5 * (d.w11 * a * a + 2.0 * d.w12 * a * b + d.w22 * b * b + d.w1 * a2 + d.w2 * b2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::{ConstitutiveLaw, Ogden};
    use approx::assert_relative_eq;

    fn models() -> Vec<InvariantModel> {
        vec![
            InvariantModel::NeoHookean { shear_modulus: 5e4 },
            InvariantModel::MooneyRivlin { c10: 2e4, c01: 5e3 },
            InvariantModel::Yeoh {
                c10: 2e4,
                c20: -2e2,
                c30: 10.0,
            },
            InvariantModel::Gent {
                shear_modulus: 5e4,
                jlim: 40.0,
            },
        ]
    }

    #[test]
    fn biaxial_stresses_are_the_partial_derivatives_of_the_energy() {
        let mut laws: Vec<ConstitutiveLaw> = models()
            .into_iter()
            .map(ConstitutiveLaw::Invariant)
            .collect();
        laws.push(ConstitutiveLaw::Ogden(
            Ogden::new(&[3.0e4, -1.5e4], &[5.3, -3.8]).unwrap(),
        ));
        for law in &laws {
            for (l1, l2) in [(1.0, 1.0), (1.6, 1.6), (2.0, 1.0), (1.3, 0.9), (1.1, 1.8)] {
                let w = |a: f64, b: f64| law.strain_energy(a, b, 1.0 / (a * b));
                let (s1, s2) = law.biaxial_nominal_stresses(l1, l2);
                let d1 = fd(|a| w(a, l2), l1);
                let d2 = fd(|b| w(l1, b), l2);
                let scale = law.shear_modulus();
                assert!((s1 - d1).abs() < 1e-5 * scale, "{law:?} s1 {s1} vs {d1}");
                assert!((s2 - d2).abs() < 1e-5 * scale, "{law:?} s2 {s2} vs {d2}");
            }
            // The equi-biaxial case is the pre-stress.
            let (s1, s2) = law.biaxial_nominal_stresses(1.6, 1.6);
            let s = law.equibiaxial_nominal_stress(1.6);
            assert_relative_eq!(s1, s, max_relative = 1e-12);
            assert_relative_eq!(s2, s, max_relative = 1e-12);
        }
    }

    fn fd(f: impl Fn(f64) -> f64, x: f64) -> f64 {
        let h = 1e-6 * x;
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn small_strain_shear_modulus_from_stress_slope() {
        for m in models() {
            assert_relative_eq!(
                m.equibiaxial_nominal_stress_slope(1.0),
                6.0 * m.shear_modulus(),
                max_relative = 1e-12
            );
            assert_eq!(m.equibiaxial_nominal_stress(1.0), 0.0);
        }
    }

    #[test]
    fn derivatives_match_finite_differences_of_the_energy() {
        for m in models() {
            for &l in &[0.4f64, 0.7, 1.0, 1.3] {
                let s = math::pow(l, -0.5);
                assert_relative_eq!(
                    m.thickness_energy(l),
                    m.strain_energy(s, s, l),
                    max_relative = 1e-12,
                    epsilon = 1e-9
                );
                assert_relative_eq!(
                    m.thickness_force(l),
                    fd(|x| m.thickness_energy(x), l),
                    max_relative = 1e-6,
                    epsilon = 1e-3
                );
                assert_relative_eq!(
                    m.thickness_stiffness(l),
                    fd(|x| m.thickness_force(x), l),
                    max_relative = 1e-6,
                    epsilon = 1e-2
                );
            }
            for &p in &[1.1, 1.6, 2.2] {
                let w = |x: f64| m.strain_energy(x, x, 1.0 / (x * x));
                assert_relative_eq!(
                    2.0 * m.equibiaxial_nominal_stress(p),
                    fd(w, p),
                    max_relative = 1e-6
                );
                assert_relative_eq!(
                    m.equibiaxial_nominal_stress_slope(p),
                    fd(|x| m.equibiaxial_nominal_stress(x), p),
                    max_relative = 1e-6
                );
            }
        }
    }

    #[test]
    fn neo_hookean_is_ogden_with_alpha_two() {
        let nh = InvariantModel::NeoHookean { shear_modulus: 3e4 };
        let og = Ogden::new(&[3e4], &[2.0]).unwrap();
        for &l in &[0.3, 0.8, 1.7] {
            assert_relative_eq!(
                nh.thickness_force(l),
                og.thickness_force(l),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                nh.equibiaxial_nominal_stress(l + 1.0),
                og.equibiaxial_nominal_stress(l + 1.0),
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn gent_locks() {
        let g = InvariantModel::Gent {
            shear_modulus: 5e4,
            jlim: 20.0,
        };
        let lock = g.locking_prestretch().unwrap();
        assert_relative_eq!(
            2.0 * lock * lock + lock.powi(-4) - 3.0,
            20.0,
            max_relative = 1e-12
        );
        // The stress grows without bound towards the lock and is undefined beyond it.
        assert!(
            g.equibiaxial_nominal_stress(lock * (1.0 - 1e-9))
                > 1e3 * g.equibiaxial_nominal_stress(lock * 0.5 + 0.5)
        );
        assert!(g.equibiaxial_nominal_stress(lock * 1.01).is_nan());
        // Far from the lock Gent is neo-Hookean.
        let soft = InvariantModel::Gent {
            shear_modulus: 5e4,
            jlim: 1e9,
        };
        let nh = InvariantModel::NeoHookean { shear_modulus: 5e4 };
        assert_relative_eq!(
            soft.equibiaxial_nominal_stress(1.5),
            nh.equibiaxial_nominal_stress(1.5),
            max_relative = 1e-7
        );
        assert!(InvariantModel::Gent {
            shear_modulus: 5e4,
            jlim: 0.0
        }
        .validate()
        .is_err());
    }
}
