//! Driving voltage: waveform w(t), amplitude V₀ and frequency f.
//!
//! The applied voltage is V(t) = V₀·w(t) and the nominal field is E(t) = V₀·w(t)/H₀.
//! V₀ is the voltage of the paper's one-eighth model: the physical voltage across
//! the full thickness 2H₀ is 2V₀ (the field is the same).
//!
//! | waveform   | w(t), phase p = f·t                    | non-smooth points        |
//! |------------|----------------------------------------|--------------------------|
//! | `sine`     | sin(2πp)                               | none                     |
//! | `square`   | +1 for frac(p) < ½, −1 otherwise       | jumps at p = k/2         |
//! | `triangle` | (2/π)·asin(sin 2πp)                    | kinks at p = ¼ + k/2     |
//! | `sawtooth` | 2(p − ⌊p + ½⌋)                         | jumps at p = ½ + k       |
//! | `dc`       | 1 for t ≥ 0 (a step at t = 0)          | none after t = 0         |
//!
//! So w(0) = 0 for sine, triangle and sawtooth, and w(0) = +1 for square and dc.
//! Piecewise waveforms are evaluated through [`Piece`]s: the solvers never step
//! across a non-smooth point ([`Drive::next_breakpoint`]), and inside a step they use
//! the smooth formula of the piece that the step lies in, so that the right-hand side
//! seen by a Runge–Kutta step is smooth even at the step's ends.

use crate::base::error::{require_finite, require_positive, Error, Result};
use crate::base::math;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// The shape of the driving voltage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Waveform {
    /// sin(2πft).
    Sine,
    /// ±1 square wave, +1 on the first half of each period.
    Square,
    /// Triangle wave (2/π)·asin(sin 2πft).
    Triangle,
    /// Sawtooth 2(ft − ⌊ft + ½⌋).
    Sawtooth,
    /// A constant voltage switched on at t = 0.
    Dc,
}

impl Waveform {
    /// All waveforms.
    pub const ALL: [Waveform; 5] = [
        Waveform::Sine,
        Waveform::Square,
        Waveform::Triangle,
        Waveform::Sawtooth,
        Waveform::Dc,
    ];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Waveform::Sine => "sine",
            Waveform::Square => "square",
            Waveform::Triangle => "triangle",
            Waveform::Sawtooth => "sawtooth",
            Waveform::Dc => "dc",
        }
    }

    /// Whether the waveform repeats with period 1/f.
    pub fn is_periodic(self) -> bool {
        self != Waveform::Dc
    }
}

impl fmt::Display for Waveform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Waveform {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let lower = s.trim().to_ascii_lowercase();
        Waveform::ALL
            .into_iter()
            .find(|w| w.name() == lower)
            .ok_or_else(|| {
                Error::invalid(
                    "waveform",
                    s,
                    "expected one of sine, square, triangle, sawtooth, dc",
                )
            })
    }
}

/// The smooth piece of a waveform that a time lies on (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Piece(i64);

/// A driving voltage V(t) = V₀·w(t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    waveform: Waveform,
    amplitude: f64,
    frequency: f64,
}

impl Drive {
    /// A drive of the given waveform, amplitude V₀ (volts, one-eighth-model
    /// convention; may be negative) and frequency f (Hz, > 0; ignored for `dc`).
    pub fn new(waveform: Waveform, amplitude: f64, frequency: f64) -> Result<Self> {
        require_finite("voltage", amplitude)?;
        if waveform.is_periodic() {
            require_positive("frequency", frequency)?;
        } else {
            require_finite("frequency", frequency)?;
        }
        Ok(Drive {
            waveform,
            amplitude,
            frequency,
        })
    }

    /// The waveform.
    pub fn waveform(&self) -> Waveform {
        self.waveform
    }
    /// Amplitude V₀, V.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }
    /// Frequency f, Hz.
    pub fn frequency(&self) -> f64 {
        self.frequency
    }
    /// The drive period 1/f, or `None` for `dc`.
    pub fn period(&self) -> Option<f64> {
        self.waveform.is_periodic().then(|| 1.0 / self.frequency)
    }

    /// The piece of the waveform that time `t` lies on. Call it with a time strictly
    /// inside a step (e.g. its midpoint) to choose the formula for the whole step.
    #[inline]
    pub fn piece(&self, t: f64) -> Piece {
        let p = self.frequency * t;
        Piece(match self.waveform {
            Waveform::Sine | Waveform::Dc => 0,
            Waveform::Square => (2.0 * p).floor() as i64,
            Waveform::Triangle => (2.0 * p + 0.5).floor() as i64,
            Waveform::Sawtooth => (p + 0.5).floor() as i64,
        })
    }

    /// w(t) using the smooth formula of `piece` (valid on and near that piece).
    #[inline]
    pub fn shape_on(&self, t: f64, piece: Piece) -> f64 {
        let p = self.frequency * t;
        let m = piece.0;
        match self.waveform {
            Waveform::Sine => math::sin(2.0 * PI * p),
            Waveform::Dc => 1.0,
            Waveform::Square => {
                if m.rem_euclid(2) == 0 {
                    1.0
                } else {
                    -1.0
                }
            }
            Waveform::Triangle => {
                let sign = if m.rem_euclid(2) == 0 { 1.0 } else { -1.0 };
                sign * (4.0 * p - 2.0 * m as f64)
            }
            Waveform::Sawtooth => 2.0 * (p - m as f64),
        }
    }

    /// (w, dw/dt, d²w/dt²) at t on the smooth piece of t (at a jump or a kink, the
    /// piece after it).
    pub fn shape_derivatives(&self, t: f64) -> [f64; 3] {
        self.shape_derivatives_on(t, self.piece(t))
    }

    /// (w, dw/dt, d²w/dt²) at t using the smooth formula of `piece`.
    pub fn shape_derivatives_on(&self, t: f64, piece: Piece) -> [f64; 3] {
        let w = self.shape_on(t, piece);
        let f = self.frequency;
        match self.waveform {
            Waveform::Sine => {
                let omega = 2.0 * PI * f;
                [w, omega * math::cos(omega * t), -omega * omega * w]
            }
            Waveform::Dc | Waveform::Square => [w, 0.0, 0.0],
            Waveform::Triangle => {
                let sign = if piece.0.rem_euclid(2) == 0 {
                    1.0
                } else {
                    -1.0
                };
                [w, 4.0 * f * sign, 0.0]
            }
            Waveform::Sawtooth => [w, 2.0 * f, 0.0],
        }
    }

    /// The normalised waveform w(t) ∈ [−1, 1]. At a jump, the value after it.
    pub fn shape(&self, t: f64) -> f64 {
        self.shape_on(t, self.piece(t))
    }

    /// The applied voltage V(t) = V₀·w(t), V (one-eighth-model convention).
    pub fn voltage(&self, t: f64) -> f64 {
        self.amplitude * self.shape(t)
    }

    /// The first time after `t` at which w is not smooth (a jump or a kink), or
    /// +∞ when there is none.
    pub fn next_breakpoint(&self, t: f64) -> f64 {
        // Breakpoints at phases offset + k·spacing.
        let (offset, spacing) = match self.waveform {
            Waveform::Sine | Waveform::Dc => return f64::INFINITY,
            Waveform::Square => (0.0, 0.5),
            Waveform::Triangle => (0.25, 0.5),
            Waveform::Sawtooth => (0.5, 1.0),
        };
        let p = self.frequency * t;
        let mut k = ((p - offset) / spacing).floor() + 1.0;
        let mut b = (offset + k * spacing) / self.frequency;
        // Guard against rounding that puts b at or before t.
        while b <= t * (1.0 + 4.0 * f64::EPSILON) + f64::MIN_POSITIVE {
            k += 1.0;
            b = (offset + k * spacing) / self.frequency;
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn drive(w: Waveform) -> Drive {
        Drive::new(w, 1.0, 10.0).unwrap()
    }

    #[test]
    fn shapes_match_their_closed_forms() {
        let f = 10.0;
        for i in 0..4000 {
            let t = i as f64 * 1.37e-4 + 1e-9;
            let p = f * t;
            assert_abs_diff_eq!(
                drive(Waveform::Sine).shape(t),
                math::sin(2.0 * PI * p),
                epsilon = 1e-14
            );
            let tri = 2.0 / PI * math::asin(math::sin(2.0 * PI * p));
            assert_abs_diff_eq!(drive(Waveform::Triangle).shape(t), tri, epsilon = 1e-9);
            let saw = 2.0 * (p - (p + 0.5).floor());
            assert_abs_diff_eq!(drive(Waveform::Sawtooth).shape(t), saw, epsilon = 1e-12);
            let sq = if p.fract() < 0.5 { 1.0 } else { -1.0 };
            assert_eq!(drive(Waveform::Square).shape(t), sq);
            assert_eq!(drive(Waveform::Dc).shape(t), 1.0);
        }
    }

    #[test]
    fn initial_values() {
        assert_eq!(drive(Waveform::Square).shape(0.0), 1.0);
        assert_eq!(drive(Waveform::Dc).shape(0.0), 1.0);
        assert_eq!(drive(Waveform::Sine).shape(0.0), 0.0);
        assert_eq!(drive(Waveform::Triangle).shape(0.0), 0.0);
        assert_eq!(drive(Waveform::Sawtooth).shape(0.0), 0.0);
    }

    #[test]
    fn breakpoints_are_where_the_shape_breaks() {
        let sq = drive(Waveform::Square);
        assert_abs_diff_eq!(sq.next_breakpoint(0.0), 0.05, epsilon = 1e-15);
        assert_abs_diff_eq!(sq.next_breakpoint(0.05), 0.10, epsilon = 1e-15);
        let tri = drive(Waveform::Triangle);
        assert_abs_diff_eq!(tri.next_breakpoint(0.0), 0.025, epsilon = 1e-15);
        assert_abs_diff_eq!(tri.next_breakpoint(0.025), 0.075, epsilon = 1e-15);
        let saw = drive(Waveform::Sawtooth);
        assert_abs_diff_eq!(saw.next_breakpoint(0.0), 0.05, epsilon = 1e-15);
        assert_abs_diff_eq!(saw.next_breakpoint(0.05), 0.15, epsilon = 1e-15);
        assert_eq!(drive(Waveform::Sine).next_breakpoint(0.3), f64::INFINITY);
        // Strictly increasing over a long run.
        let mut t = 0.0;
        for _ in 0..10_000 {
            let b = saw.next_breakpoint(t);
            assert!(b > t);
            t = b;
        }
        assert_abs_diff_eq!(t, 999.95, epsilon = 1e-9);
    }

    #[test]
    fn piece_formula_extends_smoothly_to_step_ends() {
        // A step [0.05, 0.06] of the square wave lies on the −1 piece; at its left end
        // (the jump) the piece formula must give −1, not the +1 before the jump.
        let sq = drive(Waveform::Square);
        let piece = sq.piece(0.055);
        assert_eq!(sq.shape_on(0.05, piece), -1.0);
        let saw = drive(Waveform::Sawtooth);
        let piece = saw.piece(0.051);
        assert_abs_diff_eq!(saw.shape_on(0.05, piece), -1.0, epsilon = 1e-15);
    }

    #[test]
    fn parses_names_and_rejects_bad_values() {
        assert_eq!("Square".parse::<Waveform>().unwrap(), Waveform::Square);
        assert!("sinus".parse::<Waveform>().is_err());
        assert!(Drive::new(Waveform::Sine, 1.0, 0.0).is_err());
        assert!(Drive::new(Waveform::Sine, f64::NAN, 1.0).is_err());
        assert!(Drive::new(Waveform::Dc, 1.0, 0.0).is_ok());
    }
}
