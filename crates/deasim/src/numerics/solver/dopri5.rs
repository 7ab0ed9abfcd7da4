//! Dormand–Prince 5(4) (DOPRI5) with Shampine's 4th-order dense output.
//!
//! Seven stages with FSAL (k₇ = f(t + h, y₁) is the next step's k₁); the 5th-order
//! solution is propagated, the embedded 4th-order one gives the error
//! err = h Σ eᵢkᵢ. The dense output is
//! y(t + θh) = r₁ + θ(r₂ + (1−θ)(r₃ + θ(r₄ + (1−θ) r₅))).

use super::adaptive::{abs_sum, error_norm, EmbeddedPair, Rhs, Trial};
use super::combine;
use super::control::Controller;
use super::OdeSystem;

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Work space of DOPRI5.
pub(super) struct Dopri5<const N: usize> {
    k: [[f64; N]; 7],
    r: [[f64; N]; 5],
    /// Step of the current interpolant.
    h: f64,
}

impl<const N: usize> Default for Dopri5<N> {
    fn default() -> Self {
        Dopri5 {
            k: [[0.0; N]; 7],
            r: [[0.0; N]; 5],
            h: 1.0,
        }
    }
}

impl<const N: usize> Dopri5<N> {
    #[inline]
    /// One trial step from (t, y) with f(t, y) = `f0`: y₁ and the scaled error norm.
    fn attempt<S: OdeSystem<N>>(
        &mut self,
        f: &mut Rhs<'_, S, N>,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        h: f64,
        rtol: f64,
        atol: f64,
        floor: &[f64; N],
    ) -> ([f64; N], f64) {
        self.k[0] = *f0;
        // The forcing of the six new stages first: it does not depend on the stages.
        let w: [f64; 7] = std::array::from_fn(|s| match s {
            0 => 0.0,
            6 => f.forcing(t + h),
            _ => f.forcing(t + C[s] * h),
        });
        for s in 1..6 {
            let ys = combine(y, h, &A[s][..s], &self.k);
            self.k[s] = f.eval_forced(t + C[s] * h, &ys, w[s]);
        }
        let y1 = combine(y, h, &A[6], &self.k);
        self.k[6] = f.eval_forced(t + h, &y1, w[6]);
        let mut err = [0.0; N];
        for i in 0..N {
            let mut e = 0.0;
            for s in 0..7 {
                e += E[s] * self.k[s][i];
            }
            err[i] = h * e;
        }
        (y1, error_norm(&err, y, &y1, rtol, atol, h, floor))
    }
}

impl<const N: usize> EmbeddedPair<N> for Dopri5<N> {
    const ORDER: f64 = 5.0;
    const CONTROLLER: Controller = Controller::HairerPi { beta: 0.04 };
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 10.0;
    const ERROR_WEIGHT: f64 = abs_sum(&E);

    #[inline]
    fn attempt_lanes<S: OdeSystem<N>, const K: usize>(
        lanes: &mut [(&mut Self, &mut Rhs<'_, S, N>); K],
        trials: &[Trial<N>; K],
    ) -> [([f64; N], f64); K] {
        // One lane after the other: DOPRI5 is not the study path.
        std::array::from_fn(|c| {
            let Trial {
                t,
                y,
                f0,
                h,
                rtol,
                atol,
                floor,
            } = trials[c];
            let (pair, f) = &mut lanes[c];
            pair.attempt(f, t, &y, &f0, h, rtol, atol, &floor)
        })
    }

    #[inline]
    fn end_derivative<S: OdeSystem<N>>(
        &mut self,
        _f: &mut Rhs<'_, S, N>,
        _t: f64,
        _y1: &[f64; N],
    ) -> [f64; N] {
        self.k[6]
    }

    fn prepare_dense<S: OdeSystem<N>>(
        &mut self,
        _f: &mut Rhs<'_, S, N>,
        _t: f64,
        y: &[f64; N],
        y1: &[f64; N],
        f1: &[f64; N],
        h: f64,
    ) {
        self.h = h;
        for i in 0..N {
            let ydiff = y1[i] - y[i];
            let bspl = h * self.k[0][i] - ydiff;
            self.r[0][i] = y[i];
            self.r[1][i] = ydiff;
            self.r[2][i] = bspl;
            self.r[3][i] = ydiff - h * f1[i] - bspl;
            let mut d = 0.0;
            for s in 0..7 {
                d += D[s] * self.k[s][i];
            }
            self.r[4][i] = h * d;
        }
    }

    #[inline]
    fn dense(&self, theta: f64) -> [f64; N] {
        let s1 = 1.0 - theta;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            let r = &self.r;
            *o = r[0][i] + theta * (r[1][i] + s1 * (r[2][i] + theta * (r[3][i] + s1 * r[4][i])));
        }
        out
    }

    #[inline]
    fn dense_rate(&self, theta: f64) -> [f64; N] {
        let s1 = 1.0 - theta;
        let r = &self.r;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            let w3 = r[3][i] + s1 * r[4][i];
            let dw3 = -r[4][i];
            let w2 = r[2][i] + theta * w3;
            let dw2 = w3 + theta * dw3;
            let w1 = r[1][i] + s1 * w2;
            let dw1 = -w2 + s1 * dw2;
            *o = (w1 + theta * dw1) / self.h;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_is_consistent() {
        for s in 1..7 {
            let row: f64 = A[s].iter().sum();
            assert!((row - C[s]).abs() < 1e-14, "row {s}");
        }
        assert!(E.iter().sum::<f64>().abs() < 1e-15);
        // 5th-order weights (row 7): Σ b cᵏ = 1/(k+1), k = 0..4.
        for k in 0..5 {
            let s: f64 = (0..6).map(|i| A[6][i] * C[i].powi(k)).sum();
            assert!(
                (s - 1.0 / (k + 1) as f64).abs() < 1e-14,
                "order condition k = {k}"
            );
        }
    }
}
