//! The permittivity of a deforming film: constant (the paper's ideal dielectric) or
//! stretch-dependent.
//!
//! The permittivity of many elastomers changes as they are stretched (for VHB 4910 εᵣ
//! falls with equi-biaxial pre-stretch: Kofod, Sommer-Larsen, Kornbluh & Pelrine,
//! J. Intell. Mater. Syst. Struct. 14, 2003; Wissler & Mazza, Sens. Actuators A 138,
//! 2007). deasim takes the power law
//!
//! ε(λ) = ε_ref·λ^β,
//!
//! λ the thickness stretch (λ < 1 thinner; β > 0: ε falls as the film thins and
//! spreads), β the `permittivity_exponent` (0: the ideal dielectric). It is positive for
//! every λ and has one parameter to fit to measurements; no preset has one.
//!
//! # Energy and force
//! At a nominal field E = V/H₀ the free energy per reference volume is
//! −½ε(λ)Ẽ² = −½ε(λ)E²/λ², so the generalised electric force of the one-DOF model
//! is −∂/∂λ of it:
//!
//! −ε(λ)E²/λ³ + ½ε′(λ)E²/λ² = −(ε(λ) − ½λε′(λ))·E²/λ³ = −ε_f(λ)·E²/λ³,
//!
//! with the *force permittivity* ε_f(λ) = ε_ref·λ^β·(1 − β/2): Eq. (19), the static
//! curve E² = −(λ³W′ + qλ^(3/2))/ε_f(λ) and the in-plane true stress
//! σ₁ = −λW′ − ε_f(λ)Ẽ² take ε_f, the energies take ε. |β| ≤ 1 keeps the Maxwell
//! stress compressive (1 − β/2 > 0). The factors are exactly 1 for β = 0, so an
//! ideal dielectric's results do not change by a bit.

use crate::base::error::{Error, Result};
use crate::base::math;

/// Largest accepted |β| of ε(λ) = ε_ref·λ^β.
pub const MAX_PERMITTIVITY_EXPONENT: f64 = 1.0;

/// The permittivity of a film as a function of its thickness stretch: a reference
/// value times factors that are exactly 1 (and a slope exactly 0) for a constant
/// permittivity, so that formulas written with them give the constant's bits.
pub trait Permittivity: Copy {
    /// ε_ref, F/m (at λ = 1).
    fn reference(&self) -> f64;

    /// ε(λ)/ε_ref: what the field's energy ½ε(λ)Ẽ² takes.
    fn energy_factor(&self, lambda: f64) -> f64;

    /// ε_f(λ)/ε_ref, ε_f = ε − ½λε′: what the electric force takes (module
    /// documentation).
    fn force_factor(&self, lambda: f64) -> f64;

    /// d(ε_f/ε_ref)/dλ.
    fn force_factor_slope(&self, lambda: f64) -> f64;

    /// ε(λ), F/m.
    fn energy(&self, lambda: f64) -> f64 {
        self.reference() * self.energy_factor(lambda)
    }

    /// ε_f(λ), F/m.
    fn force(&self, lambda: f64) -> f64 {
        self.reference() * self.force_factor(lambda)
    }

    /// dε_f/dλ, F/m.
    fn force_slope(&self, lambda: f64) -> f64 {
        self.reference() * self.force_factor_slope(lambda)
    }
}

/// A constant permittivity, F/m (the ideal dielectric).
impl Permittivity for f64 {
    #[inline(always)]
    fn reference(&self) -> f64 {
        *self
    }
    #[inline(always)]
    fn energy_factor(&self, _lambda: f64) -> f64 {
        1.0
    }
    #[inline(always)]
    fn force_factor(&self, _lambda: f64) -> f64 {
        1.0
    }
    #[inline(always)]
    fn force_factor_slope(&self, _lambda: f64) -> f64 {
        0.0
    }
}

/// ε(λ) = ε_ref·λ^β.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dielectric {
    reference: f64,
    exponent: f64,
}

impl Dielectric {
    /// ε_ref > 0 (F/m, at λ = 1) and β with |β| ≤ [`MAX_PERMITTIVITY_EXPONENT`].
    pub fn new(reference: f64, exponent: f64) -> Result<Self> {
        if !(reference.is_finite() && reference > 0.0) {
            return Err(Error::out_of_range(
                "permittivity",
                reference,
                "must be finite and > 0 (F/m)",
            ));
        }
        check_exponent(exponent)?;
        Ok(Dielectric {
            reference,
            exponent,
        })
    }

    /// ε_ref, F/m (the permittivity at λ = 1).
    pub fn reference(&self) -> f64 {
        self.reference
    }

    /// β.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }
}

impl Permittivity for Dielectric {
    #[inline(always)]
    fn reference(&self) -> f64 {
        self.reference
    }

    /// λ^β (1 for β = 0).
    #[inline(always)]
    fn energy_factor(&self, lambda: f64) -> f64 {
        if self.exponent == 0.0 {
            1.0
        } else {
            math::pow(lambda, self.exponent)
        }
    }

    /// λ^β(1 − β/2) (1 for β = 0).
    #[inline(always)]
    fn force_factor(&self, lambda: f64) -> f64 {
        if self.exponent == 0.0 {
            1.0
        } else {
            math::pow(lambda, self.exponent) * (1.0 - 0.5 * self.exponent)
        }
    }

    /// β·λ^(β−1)(1 − β/2) (0 for β = 0).
    #[inline(always)]
    fn force_factor_slope(&self, lambda: f64) -> f64 {
        if self.exponent == 0.0 {
            0.0
        } else {
            self.exponent * math::pow(lambda, self.exponent - 1.0) * (1.0 - 0.5 * self.exponent)
        }
    }
}

/// Checks |β| ≤ [`MAX_PERMITTIVITY_EXPONENT`].
pub fn check_exponent(exponent: f64) -> Result<()> {
    if !(exponent.is_finite() && exponent.abs() <= MAX_PERMITTIVITY_EXPONENT) {
        return Err(Error::out_of_range(
            "permittivity_exponent",
            exponent,
            "must be between -1 and 1 (β of ε = ε_ref·λ^β, λ the thickness stretch; 0: a constant permittivity)",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_force_permittivity_is_the_energys_derivative() {
        // ε_f = ε − ½λε′, checked by central differences of ε(λ)/λ² for several β.
        for beta in [-1.0, -0.3, 0.0, 0.25, 1.0] {
            let d = Dielectric::new(4e-11, beta).unwrap();
            for l in [0.05, 0.4, 1.0, 2.5] {
                let h = 1e-6 * l;
                let g = |x: f64| d.energy(x) / (x * x);
                // −½·d(ε/λ²)/dλ = ε_f/λ³.
                let fd = -0.5 * (g(l + h) - g(l - h)) / (2.0 * h);
                assert!(
                    (fd * l.powi(3) / d.force(l) - 1.0).abs() < 1e-8,
                    "β {beta}, λ {l}"
                );
                let fs = (d.force(l + h) - d.force(l - h)) / (2.0 * h);
                assert!((fs - d.force_slope(l)).abs() <= 1e-7 * d.force(l) / l + 1e-30);
            }
        }
    }

    #[test]
    fn a_zero_exponent_is_the_constant_to_the_bit() {
        let d = Dielectric::new(4.16e-11, 0.0).unwrap();
        for l in [1e-3, 0.39, 1.0, 7.0] {
            assert_eq!(d.force(l), 4.16e-11);
            assert_eq!(d.energy(l), 4.16e-11);
            assert_eq!(d.force_factor(l), 1.0);
        }
        assert!(Dielectric::new(4e-11, 1.5).is_err());
        assert!(Dielectric::new(4e-11, f64::NAN).is_err());
        assert!(Dielectric::new(0.0, 0.0).is_err());
    }
}
