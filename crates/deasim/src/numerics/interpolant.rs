//! Piecewise Chebyshev interpolants of smooth functions of a positive stretch, on a
//! grid read from the stretch's floating-point bits: the right-hand side of Eq. (19)
//! without a logarithm, an exponential, a square root or a division.
//!
//! # The grid
//! Each binade [2ᵉ, 2ᵉ⁺¹) of x > 0 is cut into 2^[`PIECE_BITS`] = 64 pieces of equal
//! width w = 2ᵉ⁻⁶; the piece of x is its exponent and top six mantissa bits,
//! `x.to_bits() >> 46`, so finding it costs a shift and a subtraction. A piece is
//! never wider than 1/64 of its distance from 0, where the laws' powers λ^α are
//! singular.
//!
//! # The interpolant
//! On a piece with centre m and half-width h = w/2, a function f is interpolated at
//! the n + 1 = [`DEGREE`] + 1 Chebyshev points of the first kind,
//! tⱼ ≈ cos(π(j + ½)/(n + 1)) rounded to multiples of 2⁻²⁰ so that xⱼ = m + h·tⱼ is
//! exact (a node off by a rounding would cost |α| units in the last place of xᵅ), by
//! p(t) = Σₖ cₖTₖ(t), t = (x − m)/h ∈ [−1, 1), with c = V⁻¹f, Vⱼₖ = Tₖ(tⱼ) (one
//! inverse for all pieces), and evaluated in the
//! monomial form p(t) = Σₖ aₖtᵏ by Estrin's scheme (multiplications and additions, not
//! fused multiply-adds, so the bits are the same on every platform). Both x − m and the scaling by 1/h (a
//! power of two) are exact in floating point.
//!
//! For f analytic in the ellipse through its nearest singularity, |cₖ| falls like
//! ρ⁻ᵏ; for xᵅ, singular at 0 only, ρ ≥ 2·64·2 = 256, so n = 8 reaches rounding:
//! |c₈| ≈ |α(α−1)…(α−7)|/8!·(1/256)⁸ relative (n = 7 left |c₇| above 8 ulp for α = −4). Each piece **checks itself**: it is
//! kept only when its last coefficient is below [`TAIL_TOLERANCE`] times the
//! function's scale (the magnitude of the terms that make it up, given by the
//! caller, so that a function passing through zero is judged by the rounding of
//! its terms); a piece that fails (e.g. beside the lock of a Gent law, a pole on the
//! real axis) and every x outside [`LOWEST`, `HIGHEST`) are left to the exact
//! formula ([`PiecewiseChebyshev::eval`] returns `None`). The table is a function of
//! its inputs only, so results stay deterministic.

use crate::base::math;

/// Pieces per binade: 2^`PIECE_BITS`.
pub const PIECE_BITS: u32 = 6;

/// Degree n of each piece's polynomial.
pub const DEGREE: usize = 8;
const _: () = assert!(DEGREE == 8, "the evaluation is written out for degree 8");

/// The smallest x a table covers (2⁻⁵).
pub const LOWEST: f64 = 0.03125;

/// The end of the range a table covers (2³, excluded).
pub const HIGHEST: f64 = 8.0;

/// A piece is kept when its last Chebyshev coefficient is at most this fraction of
/// the function's scale (eight units in the last place: the rounding noise of the
/// coefficient sums is a few; the truncation error is the next coefficient, smaller by
/// the decay ratio ρ).
pub const TAIL_TOLERANCE: f64 = 8.0 * f64::EPSILON;

/// Mantissa bits below the piece index.
const SHIFT: u32 = 52 - PIECE_BITS;

/// One piece: centre, 1/half-width and the monomial coefficients a₀…aₙ of each of
/// the F functions in t = (x − m)/h; `valid` is false when the piece failed its check.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece<const F: usize> {
    centre: f64,
    inv_half_width: f64,
    valid: bool,
    coeffs: [[f64; DEGREE + 1]; F],
}

/// F functions of x > 0 interpolated together, piece by piece (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseChebyshev<const F: usize> {
    first_key: u64,
    pieces: Vec<Piece<F>>,
}

impl<const F: usize> PiecewiseChebyshev<F> {
    /// Interpolates `f` on [[`LOWEST`], [`HIGHEST`]). `f(x)` returns the F values at x
    /// and their scales: the magnitude of the terms each value is a sum of, against
    /// which the interpolant's last coefficient is judged. A non-finite value
    /// anywhere on a piece leaves that piece to the exact formula.
    pub fn new(f: impl Fn(f64) -> ([f64; F], [f64; F])) -> Self {
        let first_key = LOWEST.to_bits() >> SHIFT;
        let end_key = HIGHEST.to_bits() >> SHIFT;
        let n = DEGREE + 1;
        // The Chebyshev points rounded to multiples of 2⁻²⁰, so that m + h·tⱼ is exact,
        // and the inverse of Vⱼₖ = Tₖ(tⱼ), shared by every piece.
        let nodes: Vec<f64> = (0..n)
            .map(|j| {
                let t = math::cos(std::f64::consts::PI * (j as f64 + 0.5) / n as f64);
                (t * NODE_GRID).round() / NODE_GRID
            })
            .collect();
        let inverse = chebyshev_vandermonde_inverse(&nodes);
        let monomial = chebyshev_to_monomial();
        let pieces = (first_key..end_key)
            .map(|key| {
                let a = f64::from_bits(key << SHIFT);
                let b = f64::from_bits((key + 1) << SHIFT);
                let half_width = 0.5 * (b - a);
                let centre = a + half_width;
                let mut values = [[0.0; DEGREE + 1]; F];
                let mut scale = [0.0f64; F];
                let mut finite = true;
                for (j, x) in nodes.iter().enumerate() {
                    let (v, s) = f(centre + half_width * x);
                    for i in 0..F {
                        values[i][j] = v[i];
                        scale[i] = scale[i].max(s[i].abs()).max(v[i].abs());
                        finite &= v[i].is_finite() && s[i].is_finite();
                    }
                }
                let mut coeffs = [[0.0; DEGREE + 1]; F];
                let mut valid = finite;
                for i in 0..F {
                    let mut cheb = [0.0; DEGREE + 1];
                    for (k, ck) in cheb.iter_mut().enumerate() {
                        *ck = (0..n).map(|j| inverse[k][j] * values[i][j]).sum();
                    }
                    valid &= cheb[DEGREE].abs() <= TAIL_TOLERANCE * scale[i];
                    for (p, row) in coeffs[i].iter_mut().zip(&monomial) {
                        // aₚ = Σₖ cₖ·[tᵖ]Tₖ, smallest terms first.
                        *p = (0..n).rev().map(|k| cheb[k] * row[k]).sum();
                    }
                }
                Piece {
                    centre,
                    inv_half_width: 1.0 / half_width,
                    valid,
                    coeffs,
                }
            })
            .collect();
        PiecewiseChebyshev { first_key, pieces }
    }

    /// The valid piece of x and x's place t ∈ [−1, 1) on it, or `None` (module docs).
    #[inline(always)]
    fn locate(&self, x: f64) -> Option<(&Piece<F>, f64)> {
        // Negative x and NaN have keys far above the range: `get` returns None.
        let index = (x.to_bits() >> SHIFT).wrapping_sub(self.first_key) as usize;
        let piece = self.pieces.get(index)?;
        if !piece.valid {
            return None;
        }
        Some((piece, (x - piece.centre) * piece.inv_half_width))
    }

    /// The F interpolated values at x, or `None` where the table defers to the exact
    /// formula (x outside the range, not finite, or on a piece that failed its check).
    #[inline(always)]
    pub fn eval(&self, x: f64) -> Option<[f64; F]> {
        let (piece, t) = self.locate(x)?;
        Some(std::array::from_fn(|i| estrin(&piece.coeffs[i], t)))
    }

    /// The F interpolated values and their derivatives d/dx at x (the derivative of
    /// the piece's polynomial, accurate to about n²·2⁷ units in the last place of the
    /// function's scale per unit x: enough for the tangent-linear runs of the regime
    /// analysis), or `None` where [`PiecewiseChebyshev::eval`] is `None`.
    #[inline(always)]
    pub fn eval_with_derivative(&self, x: f64) -> Option<([f64; F], [f64; F])> {
        let (piece, t) = self.locate(x)?;
        // The values exactly as `eval` computes them; the slopes by Horner's rule on
        // p′(t) = Σₖ k·aₖtᵏ⁻¹.
        let values = std::array::from_fn(|i| estrin(&piece.coeffs[i], t));
        let slopes = std::array::from_fn(|i| {
            let a = &piece.coeffs[i];
            let mut dp = DEGREE as f64 * a[DEGREE];
            for k in (1..DEGREE).rev() {
                dp = dp * t + k as f64 * a[k];
            }
            dp * piece.inv_half_width
        });
        Some((values, slopes))
    }

    /// The F interpolated values and their first and second derivatives d/dx, d²/dx²
    /// at x (the piece's polynomial differentiated; the second derivative is good to
    /// about 10⁻⁸ of the function's scale over the piece's width squared: for
    /// interpolating a solution, not for measuring a curvature), or `None` where
    /// [`PiecewiseChebyshev::eval`] is `None`.
    #[inline]
    #[allow(clippy::type_complexity)]
    pub fn eval_with_two_derivatives(&self, x: f64) -> Option<([f64; F], [f64; F], [f64; F])> {
        let (piece, t) = self.locate(x)?;
        let values = std::array::from_fn(|i| estrin(&piece.coeffs[i], t));
        let mut slopes = [0.0; F];
        let mut curvatures = [0.0; F];
        for i in 0..F {
            let a = &piece.coeffs[i];
            let (mut dp, mut ddp) = (
                DEGREE as f64 * a[DEGREE],
                (DEGREE * (DEGREE - 1)) as f64 * a[DEGREE],
            );
            for k in (1..DEGREE).rev() {
                dp = dp * t + k as f64 * a[k];
                if k >= 2 {
                    ddp = ddp * t + (k * (k - 1)) as f64 * a[k];
                }
            }
            slopes[i] = dp * piece.inv_half_width;
            curvatures[i] = ddp * piece.inv_half_width * piece.inv_half_width;
        }
        Some((values, slopes, curvatures))
    }

    /// The share of pieces that passed their check (1 when every piece did).
    pub fn coverage(&self) -> f64 {
        self.pieces.iter().filter(|p| p.valid).count() as f64 / self.pieces.len() as f64
    }
}

/// 2²⁰: the nodes tⱼ are multiples of its inverse.
const NODE_GRID: f64 = 1_048_576.0;

/// V⁻¹ for Vⱼₖ = Tₖ(tⱼ) (Gauss–Jordan with partial pivoting; V is within 10⁻⁶ of
/// the well-conditioned Chebyshev–Vandermonde matrix of the exact points).
fn chebyshev_vandermonde_inverse(nodes: &[f64]) -> [[f64; DEGREE + 1]; DEGREE + 1] {
    const N: usize = DEGREE + 1;
    let mut a = [[0.0f64; 2 * N]; N];
    for (j, &t) in nodes.iter().enumerate() {
        let (mut prev, mut cur) = (1.0, t);
        a[j][0] = 1.0;
        a[j][1] = t;
        for entry in a[j].iter_mut().take(N).skip(2) {
            let next = 2.0 * t * cur - prev;
            *entry = next;
            (prev, cur) = (cur, next);
        }
        a[j][N + j] = 1.0;
    }
    for col in 0..N {
        let pivot = (col..N)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .expect("a non-empty column");
        a.swap(col, pivot);
        let d = a[col][col];
        for v in a[col].iter_mut() {
            *v /= d;
        }
        for row in 0..N {
            if row != col {
                let factor = a[row][col];
                if factor != 0.0 {
                    let pivot_row = a[col];
                    for (x, p) in a[row].iter_mut().zip(pivot_row) {
                        *x -= factor * p;
                    }
                }
            }
        }
    }
    let mut inv = [[0.0; N]; N];
    for (k, row) in inv.iter_mut().enumerate() {
        row.copy_from_slice(&a[k][N..]);
    }
    inv
}

/// Σₖ aₖtᵏ by Estrin's scheme for degree 8: four levels of multiply–add instead of
/// Horner's eight, so that the evaluation waits less on itself.
#[inline(always)]
fn estrin(a: &[f64; DEGREE + 1], t: f64) -> f64 {
    let t2 = t * t;
    let t4 = t2 * t2;
    let q0 = (a[0] + a[1] * t) + (a[2] + a[3] * t) * t2;
    let q1 = (a[4] + a[5] * t) + (a[6] + a[7] * t) * t2;
    q0 + (q1 + a[8] * t4) * t4
}

/// row p, column k: the coefficient of tᵖ in Tₖ(t) (T₀ = 1, T₁ = t,
/// Tₖ₊₁ = 2tTₖ − Tₖ₋₁), exact integers.
fn chebyshev_to_monomial() -> [[f64; DEGREE + 1]; DEGREE + 1] {
    let mut t = [[0.0f64; DEGREE + 1]; DEGREE + 1]; // t[k][p]
    t[0][0] = 1.0;
    t[1][1] = 1.0;
    for k in 1..DEGREE {
        for p in 0..=DEGREE {
            let up = if p > 0 { 2.0 * t[k][p - 1] } else { 0.0 };
            t[k + 1][p] = up - t[k - 1][p];
        }
    }
    let mut rows = [[0.0; DEGREE + 1]; DEGREE + 1];
    for (p, row) in rows.iter_mut().enumerate() {
        for (k, r) in row.iter_mut().enumerate() {
            *r = t[k][p];
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_to_rounding() {
        // x^α for the presets' exponents, judged in units of the value.
        for alpha in [-4.0f64, -3.8, 1.5, 3.0, 5.3, 6.0] {
            let table =
                PiecewiseChebyshev::<1>::new(|x| ([math::pow(x, alpha)], [math::pow(x, alpha)]));
            assert_eq!(table.coverage(), 1.0, "α = {alpha}");
            let mut worst = 0.0f64;
            let mut x = LOWEST;
            while x < HIGHEST {
                let exact = math::pow(x, alpha);
                let [p] = table.eval(x).unwrap();
                worst = worst.max(((p - exact) / exact).abs());
                x *= 1.000_123_7;
            }
            assert!(worst < 4.0 * f64::EPSILON, "α = {alpha}: {worst:e}");
        }
    }

    #[test]
    fn derivatives_of_powers() {
        let alpha = 5.3f64;
        let table =
            PiecewiseChebyshev::<1>::new(|x| ([math::pow(x, alpha)], [math::pow(x, alpha)]));
        let mut x = LOWEST;
        while x < HIGHEST {
            let ([p], [dp]) = table.eval_with_derivative(x).unwrap();
            assert!(((p - math::pow(x, alpha)) / math::pow(x, alpha)).abs() < 1e-15);
            let exact = alpha * math::pow(x, alpha - 1.0);
            assert!(((dp - exact) / exact).abs() < 1e-12, "{x}: {dp} {exact}");
            x *= 1.000_731;
        }
    }

    #[test]
    fn outside_the_range_defers() {
        let table = PiecewiseChebyshev::<1>::new(|x| ([x], [x]));
        for x in [
            0.0,
            -1.0,
            LOWEST * 0.999,
            HIGHEST,
            1e300,
            f64::NAN,
            f64::INFINITY,
        ] {
            assert!(table.eval(x).is_none(), "{x}");
        }
        assert!(table.eval(LOWEST).is_some());
        assert!(table.eval(HIGHEST * (1.0 - f64::EPSILON)).is_some());
    }

    #[test]
    fn a_pole_is_left_to_the_exact_formula() {
        // 1/(2 − x): the pieces beside x = 2 fail their check; the others hold.
        let table = PiecewiseChebyshev::<1>::new(|x| ([1.0 / (2.0 - x)], [1.0 / (2.0 - x)]));
        assert!(table.coverage() < 1.0 && table.coverage() > 0.8);
        assert!(table.eval(2.0 - 1e-9).is_none());
        let [p] = table.eval(0.5).unwrap();
        assert!((p - 1.0 / 1.5).abs() < 4e-16);
    }
}
