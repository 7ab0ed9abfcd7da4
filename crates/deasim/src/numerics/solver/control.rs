//! The step control every adaptive driver shares: the embedded Runge–Kutta pairs'
//! driver (DOPRI5, DOP853: [`super::adaptive`]) and the Runge–Kutta–Nyström pairs'
//! (DPRKN6/8/12: [`super::nystrom`]). Each method supplies its stages, its error
//! estimate and its dense output; the rules that decide the steps are here, once.
//!
//! - **Initial step** (Hairer, Nørsett & Wanner, §II.4, `hinit`): with the scaled
//!   norms d₀ = ‖y‖ and d₁ = ‖f(y)‖, h₀ = 0.01·d₀/d₁ (10⁻⁶ when either is below
//!   10⁻¹⁰); one explicit Euler step gives d₂ = ‖f(y + h₀f) − f‖/h₀, and
//!   h₁ = (0.01/max(d₁, d₂))^(1/q) (max(10⁻⁶, 10⁻³h₀) when both are below 10⁻¹⁵);
//!   h = min(100h₀, h₁, h_max). The driver computes the norms in its own variables
//!   ([`first_guess`], [`refined_guess`]).
//! - **The step towards the next stop** (a breakpoint of the drive or the run's end):
//!   a step within 1 % of the stop is stretched to reach it exactly
//!   ([`REACH_FACTOR`]); a step below 10 ε·max(|t|, t_end) is an underflow and ends
//!   the run ([`trial_step`]).
//! - **An inadmissible trial** (a stage outside the model's domain, a non-finite
//!   error) is retried a quarter as long ([`RETRY_FACTOR`]).
//! - **Error-based step laws** ([`Controller`]): after an accepted step the next
//!   step is the law's; a rejected step (err > 1) is retried shorter; after a
//!   rejection the step may not grow.
//!   - [`Controller::HairerPi`] (with Lund stabilisation): fac = err^e/err_prev^β,
//!     h_new = h / clamp(fac/0.9, 1/fac_max, 1/fac_min), e = 1/q − 0.75β;
//!   - [`Controller::H211b`] (Söderlind's digital filter, b = 4):
//!     h_new = h · 0.9 (1/err)^(1/bq) (1/err_prev)^(1/bq) (h/h_prev)^(−1/b),
//!     clamped to [fac_min, fac_max];
//!   - [`Controller::Integral`] (the elementary controller of the Nyström pairs):
//!     h_new = h · clamp(0.9 err^(−1/(p̂+1)), fac_min, fac_max), fac_max = 1 after
//!     a rejection.
//!
//!   A rejection retries with h / min(1/fac_min, err^(1/q)/0.9) (the pairs) or with
//!   the integral law clamped to [fac_min, 1] (the Nyström pairs).

use crate::base::math;

/// A step ending within this factor of the next stop is stretched to the stop.
pub(super) const REACH_FACTOR: f64 = 1.01;
/// A step below this many ε·max(|t|, t_end) is a step-size underflow.
pub(super) const UNDERFLOW_EPSILONS: f64 = 10.0;
/// An inadmissible trial step is retried this much shorter.
pub(super) const RETRY_FACTOR: f64 = 0.25;
/// The safety factor of every error-based law.
const SAFETY: f64 = 0.9;

/// `hinit`: a norm below this is taken as zero.
const NORM_FLOOR: f64 = 1e-10;
/// `hinit`: the first guess when a norm is zero, and the smallest initial step.
const SMALLEST_GUESS: f64 = 1e-6;
/// `hinit`: the fraction of the local scale d₀/d₁ (and of 1/max(d₁, d₂)^(1/q)).
const SCALE_FRACTION: f64 = 0.01;
/// `hinit`: a derivative norm below this is taken as zero.
const DERIVATIVE_FLOOR: f64 = 1e-15;
/// `hinit`: the first guess shrinks by this factor when both derivatives vanish.
const FLAT_SHRINK: f64 = 1e-3;
/// `hinit`: the initial step is at most this many first guesses.
const GUESS_GROWTH: f64 = 100.0;

/// `hinit`'s first guess h₀ from the scaled norms of f (`d1_squared`) and y
/// (`d0_squared`), at most `h_max`.
#[inline]
pub(super) fn first_guess(d1_squared: f64, d0_squared: f64, h_max: f64) -> f64 {
    let h = if d1_squared <= NORM_FLOOR || d0_squared <= NORM_FLOOR {
        SMALLEST_GUESS
    } else {
        (d0_squared / d1_squared).sqrt() * SCALE_FRACTION
    };
    h.min(h_max)
}

/// `hinit`'s initial step from the first guess `h0`, the Euler step's derivative
/// norm `d2`, ‖f‖² (`d1_squared`) and the exponent 1/q of the method.
#[inline]
pub(super) fn refined_guess(h0: f64, d2: f64, d1_squared: f64, exponent: f64, h_max: f64) -> f64 {
    let d12 = d2.abs().max(d1_squared.sqrt());
    let h1 = if d12 <= DERIVATIVE_FLOOR {
        (h0 * FLAT_SHRINK).max(SMALLEST_GUESS)
    } else {
        math::pow(SCALE_FRACTION / d12, exponent)
    };
    let h = (GUESS_GROWTH * h0).min(h1).min(h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        SMALLEST_GUESS.min(h_max)
    }
}

/// The trial step from t with the proposed step `h` towards `stop` (≤ `end`, the
/// run's end): `(h_try, reaches_stop)`, or None for a step-size underflow.
#[inline]
pub(super) fn trial_step(t: f64, h: f64, stop: f64, end: f64) -> Option<(f64, bool)> {
    let mut h_try = h;
    let reaches_stop = t + REACH_FACTOR * h_try >= stop;
    if reaches_stop {
        h_try = stop - t;
    }
    if h_try <= UNDERFLOW_EPSILONS * f64::EPSILON * t.abs().max(end) || h_try.is_nan() {
        None
    } else {
        Some((h_try, reaches_stop))
    }
}

/// An error-based step law (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Controller {
    /// Hairer's PI controller with Lund stabilisation β.
    HairerPi {
        /// β.
        beta: f64,
    },
    /// Söderlind's H211b filter with b = 4.
    H211b,
    /// The elementary (integral) controller with the exponent 1/(p̂ + 1) of the
    /// embedded order p̂.
    Integral,
}

/// A step law with its method's constants and the memory of the steps before.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepLaw {
    /// The law.
    pub controller: Controller,
    /// The exponent's order: q of the pairs, p̂ + 1 of the Nyström pairs.
    pub order: f64,
    /// Smallest allowed h_new/h.
    pub fac_min: f64,
    /// Largest allowed h_new/h.
    pub fac_max: f64,
    /// The error of the last accepted step (for the PI and H211b laws).
    pub err_prev: f64,
    /// The last accepted step (for H211b).
    pub h_prev: f64,
    /// Whether the last trial was rejected.
    pub rejected_last: bool,
}

impl StepLaw {
    /// A law before the first step.
    pub(super) fn new(controller: Controller, order: f64, fac_min: f64, fac_max: f64) -> Self {
        StepLaw {
            controller,
            order,
            fac_min,
            fac_max,
            err_prev: 1e-4,
            h_prev: 0.0,
            rejected_last: false,
        }
    }

    /// The retry after the trial `h_try` was rejected with error `err` > 1 (or NaN).
    #[inline]
    pub(super) fn rejected(&mut self, err: f64, h_try: f64) -> f64 {
        self.rejected_last = true;
        match self.controller {
            Controller::Integral => {
                let fac = (SAFETY * math::pow(err, -1.0 / self.order)).clamp(self.fac_min, 1.0);
                h_try * if fac.is_finite() { fac } else { self.fac_min }
            }
            _ => h_try / (1.0 / self.fac_min).min(math::pow(err, 1.0 / self.order) / SAFETY),
        }
    }

    /// The retry after the trial `h_try` was inadmissible (outside the domain).
    #[inline]
    pub(super) fn inadmissible(&mut self, h_try: f64) -> f64 {
        self.rejected_last = true;
        RETRY_FACTOR * h_try
    }

    /// The next step after the trial `h_try` was accepted with error `err` ≤ 1.
    #[inline]
    pub(super) fn accepted(&mut self, err: f64, h_try: f64) -> f64 {
        let h_new = match self.controller {
            Controller::HairerPi { beta } => {
                let e = 1.0 / self.order - 0.75 * beta;
                let fac = (math::pow(err, e) / math::pow(self.err_prev, beta) / SAFETY)
                    .clamp(1.0 / self.fac_max, 1.0 / self.fac_min);
                h_try / fac
            }
            Controller::H211b => {
                // (1/err)^(1/bk)·(1/err_prev)^(1/bk)·(h/h_prev)^(−1/4), one pow.
                let ratio = if self.h_prev > 0.0 {
                    h_try / self.h_prev
                } else {
                    1.0
                };
                let r = SAFETY
                    * math::pow(
                        1.0 / (err.max(1e-10) * self.err_prev),
                        1.0 / (4.0 * self.order),
                    )
                    / ratio.sqrt().sqrt();
                h_try * r.clamp(self.fac_min, self.fac_max)
            }
            Controller::Integral => {
                let grow = if self.rejected_last {
                    1.0
                } else {
                    self.fac_max
                };
                let fac = if err > 0.0 {
                    (SAFETY * math::pow(err, -1.0 / self.order)).clamp(self.fac_min, grow)
                } else {
                    grow
                };
                h_try * fac
            }
        };
        let h_new = if self.rejected_last && self.controller != Controller::Integral {
            h_new.min(h_try)
        } else {
            h_new
        };
        self.h_prev = h_try;
        self.err_prev = err.max(1e-4);
        self.rejected_last = false;
        h_new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_near_the_stop_reaches_it_and_a_tiny_one_underflows() {
        assert_eq!(trial_step(0.0, 0.5, 1.0, 1.0), Some((0.5, false)));
        assert_eq!(trial_step(0.0, 0.995, 1.0, 1.0), Some((1.0, true)));
        assert_eq!(trial_step(0.5, 2.0, 1.0, 1.0), Some((0.5, true)));
        assert_eq!(trial_step(1.0, 1e-16, 2.0, 2.0), None);
        assert_eq!(trial_step(0.0, f64::NAN, 1.0, 1.0), None);
    }

    #[test]
    fn the_laws_shrink_on_rejection_and_never_grow_right_after_one() {
        for controller in [
            Controller::HairerPi { beta: 0.04 },
            Controller::H211b,
            Controller::Integral,
        ] {
            let mut law = StepLaw::new(controller, 5.0, 0.2, 5.0);
            let h = law.rejected(10.0, 1.0);
            assert!((0.2 - 1e-15..1.0).contains(&h), "{controller:?}: {h}");
            assert!(
                law.accepted(1e-8, h) <= h,
                "{controller:?} grew after a rejection"
            );
            let grown = law.accepted(1e-8, h);
            assert!(
                grown > h && grown <= 5.0 * h + 1e-12,
                "{controller:?}: {grown}"
            );
            assert_eq!(law.inadmissible(1.0), RETRY_FACTOR);
        }
    }

    #[test]
    fn the_initial_step_follows_hinit() {
        // y′ = −y from y = 1 at rtol = atol = 1e-6: d₀ = d₁, so h₀ = 0.01, and
        // d₂ = 1/(2e-6) · |f(y + h₀f) − f|/h₀ ≈ d₁: h₁ = (0.01/d₁)^(1/5).
        let s = 1.0 / 2e-6;
        let h0 = first_guess(s * s, s * s, 1.0);
        assert_eq!(h0, 0.01);
        let h = refined_guess(h0, s, s * s, 1.0 / 5.0, 1.0);
        assert!((h - math::pow(0.01 / s, 0.2)).abs() < 1e-15);
        assert_eq!(refined_guess(0.01, 0.0, 0.0, 0.2, 1.0), 1e-5);
        assert_eq!(first_guess(0.0, 1.0, 1e-9), 1e-9);
    }
}
