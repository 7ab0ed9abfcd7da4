//! The failure limits of a material: dielectric breakdown and rupture.
//!
//! - **Breakdown field** (true field, V/m), optionally stretch-dependent:
//!   E_B(λ) = E_B0 · λ^(−k), with λ = λ₃ the thickness stretch and k the
//!   `breakdown_field_exponent` (0 by default: a constant E_B). Stretched films break
//!   down at higher true fields; Koh, Keplinger, Li, Bauer & Suo (IEEE/ASME Trans.
//!   Mechatron. 16, 2011) write E_B = E_EB·λ₁^R in the in-plane stretch
//!   λ₁ = λ^(−1/2), which is this law with k = R/2.
//! - **Rupture stretch** λ_r: the in-plane stretch λ₁ at which the film tears. A Gent
//!   law cannot pass its lock, I₁ − 3 = J_lim, i.e. 2λ₁² + λ₁⁻⁴ − 3 = J_lim on the
//!   equi-biaxial path ([`crate::physics::material::InvariantModel::locking_prestretch`]); the
//!   rupture stretch used is the smaller of the two.
//!
//! Neither is in the paper's Table A2, so the presets carry none: a material file
//! sets them (`breakdown_field`, `breakdown_field_exponent`, `rupture_stretch`).

use crate::base::error::{Error, Result};
use crate::base::math;

/// Largest accepted |k| of E_B = E_B0·λ^(−k).
pub const MAX_BREAKDOWN_EXPONENT: f64 = 10.0;

/// Accepted breakdown fields, V/m (1 kV/m to 100 GV/m: from the softest gel to far
/// beyond any polymer).
pub const BREAKDOWN_FIELD_RANGE: (f64, f64) = (1.0e3, 1.0e11);

/// Largest accepted rupture stretch (in-plane).
pub const MAX_RUPTURE_STRETCH: f64 = 100.0;

/// Where a film of this material fails: breakdown and rupture (each optional).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FailureLimits {
    breakdown_field: Option<f64>,
    breakdown_field_exponent: f64,
    rupture_stretch: Option<f64>,
}

impl FailureLimits {
    /// No limits (the presets).
    pub fn none() -> Self {
        FailureLimits::default()
    }

    /// Checks and builds the limits: E_B0 in [`BREAKDOWN_FIELD_RANGE`] V/m, |k| ≤
    /// [`MAX_BREAKDOWN_EXPONENT`], λ_r in (1, [`MAX_RUPTURE_STRETCH`]].
    pub fn new(
        breakdown_field: Option<f64>,
        breakdown_field_exponent: f64,
        rupture_stretch: Option<f64>,
    ) -> Result<Self> {
        if let Some(e) = breakdown_field {
            let (lo, hi) = BREAKDOWN_FIELD_RANGE;
            if !(lo..=hi).contains(&e) {
                return Err(Error::out_of_range(
                    "breakdown_field",
                    e,
                    &format!("must be a true field between {lo:e} and {hi:e} V/m (elastomers: about 2e7 to 3e8 V/m)"),
                ));
            }
        }
        if !(breakdown_field_exponent.is_finite()
            && breakdown_field_exponent.abs() <= MAX_BREAKDOWN_EXPONENT)
        {
            return Err(Error::out_of_range(
                "breakdown_field_exponent",
                breakdown_field_exponent,
                "must be a finite number between -10 and 10 (k of E_B = E_B0·λ^(−k); VHB: about 0.5)",
            ));
        }
        if breakdown_field.is_none() && breakdown_field_exponent != 0.0 {
            return Err(Error::invalid(
                "breakdown_field_exponent",
                &breakdown_field_exponent.to_string(),
                "needs a breakdown_field (the exponent scales it)",
            ));
        }
        if let Some(r) = rupture_stretch {
            if !(r > 1.0 && r <= MAX_RUPTURE_STRETCH) {
                return Err(Error::out_of_range(
                    "rupture_stretch",
                    r,
                    "must be an in-plane stretch above 1 and at most 100",
                ));
            }
        }
        Ok(FailureLimits {
            breakdown_field,
            breakdown_field_exponent,
            rupture_stretch,
        })
    }

    /// E_B0, V/m (true field at λ = 1), if set.
    pub fn breakdown_field(&self) -> Option<f64> {
        self.breakdown_field
    }

    /// k of E_B = E_B0·λ^(−k) (0: constant).
    pub fn breakdown_field_exponent(&self) -> f64 {
        self.breakdown_field_exponent
    }

    /// The breakdown field at thickness stretch λ, E_B0·λ^(−k), V/m.
    pub fn breakdown_field_at(&self, lambda: f64) -> Option<f64> {
        self.breakdown_field.map(|e| {
            if self.breakdown_field_exponent == 0.0 {
                e
            } else {
                e * math::pow(lambda, -self.breakdown_field_exponent)
            }
        })
    }

    /// The rupture stretch λ_r (in-plane) as given, if set.
    pub fn rupture_stretch(&self) -> Option<f64> {
        self.rupture_stretch
    }

    /// Whether any limit is set.
    pub fn is_empty(&self) -> bool {
        self.breakdown_field.is_none() && self.rupture_stretch.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_checked() {
        assert!(FailureLimits::new(Some(3e7), 0.565, Some(6.0)).is_ok());
        assert!(FailureLimits::new(Some(f64::NAN), 0.0, None).is_err());
        assert!(FailureLimits::new(Some(1e300), 0.0, None).is_err());
        assert!(FailureLimits::new(Some(-3e7), 0.0, None).is_err());
        assert!(FailureLimits::new(Some(3e7), f64::INFINITY, None).is_err());
        assert!(FailureLimits::new(None, 0.5, None).is_err());
        assert!(FailureLimits::new(None, 0.0, Some(1.0)).is_err());
        assert!(FailureLimits::new(None, 0.0, Some(f64::NAN)).is_err());
        let l = FailureLimits::new(Some(3e7), 0.5, None).unwrap();
        // A film thinned to λ = 1/4 (in-plane stretch 2) breaks down at twice E_B0.
        assert_eq!(l.breakdown_field_at(0.25), Some(6e7));
        assert_eq!(FailureLimits::none().breakdown_field_at(0.25), None);
    }
}
