//! Portable elementary functions: the one implementation of every transcendental
//! function deasim's own code calls.
//!
//! `f64::sin`, `f64::exp`, `f64::powf` and the like call the platform's C library,
//! whose last bits differ between glibc, musl, macOS and Windows: a case run on two
//! machines would differ by an ulp at the first evaluation and, through the dynamics,
//! by much more in a chaotic run. These functions are the `libm` crate's (a pure-Rust
//! port of musl's), the same bits on every platform, so a case gives the same result
//! everywhere. The workspace's `clippy.toml` refuses the `f64` methods they replace.
//!
//! Correctly rounded operations need no replacement: `+ − × ÷`, `sqrt`, `abs`,
//! `mul_add`, `floor` and the like are the same on every IEEE 754 machine, and
//! `powi` is repeated multiplication. What stays platform-dependent is in other
//! crates: the FFT's twiddle factors (rustfft) and the linear algebra of the
//! material fits (nalgebra), which may differ in the last bits of `spectrum.csv` and
//! of a fit's parameters.

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// tan x.
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// arcsin x.
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// arctan x.
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// The angle of (x, y), atan2(y, x).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// eˣ.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// The natural logarithm ln x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// log₁₀ x.
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

/// log₂ x.
#[inline]
pub fn log2(x: f64) -> f64 {
    libm::log2(x)
}

/// xʸ.
#[inline]
pub fn pow(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// √(x² + y²), without overflow or underflow on the way.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// tanh x.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// ∛x.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn agree_with_identities_and_exact_values() {
        // Exact values and identities, not the platform's functions: the platform's
        // may differ in the last bit, which is the point of this module.
        assert_eq!(sin(0.0), 0.0);
        assert_eq!(cos(0.0), 1.0);
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(pow(2.0, 10.0), 1024.0);
        assert_eq!(pow(9.0, 0.5), 3.0);
        assert_eq!(log10(1e3), 3.0);
        assert_eq!(log2(8.0), 3.0);
        assert_eq!(cbrt(27.0), 3.0);
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert_eq!(hypot(3e300, 4e300), 5e300);
        for k in 0..100 {
            let x = -7.0 + 0.1437 * k as f64;
            let (s, c) = sin_cos(x);
            assert_eq!((s, c), (sin(x), cos(x)));
            assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON);
            assert!((ln(exp(x)) - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0));
            assert!((tan(x) * c - s).abs() <= 8.0 * f64::EPSILON * tan(x).abs().max(1.0));
            assert!((tanh(x) - (exp(2.0 * x) - 1.0) / (exp(2.0 * x) + 1.0)).abs() <= 1e-15);
        }
        assert!((sin(PI / 6.0) - 0.5).abs() <= f64::EPSILON);
        assert!((asin(0.5) - PI / 6.0).abs() <= f64::EPSILON);
        assert!((atan(1.0) - PI / 4.0).abs() <= f64::EPSILON);
        assert!((atan2(1.0, -1.0) - 3.0 * PI / 4.0).abs() <= 2.0 * f64::EPSILON);
    }
}
