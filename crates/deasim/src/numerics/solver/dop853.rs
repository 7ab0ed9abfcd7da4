//! Dormand–Prince 8(5,3) (DOP853) with its 7th-order dense output.
//!
//! Twelve stages give the 8th-order solution y₁ = y + h Σ bᵢkᵢ. The error estimate
//! combines a 5th-order (err₅ = Σ eᵢkᵢ) and a 3rd-order (err₃ = Σ bᵢkᵢ − bhh₁k₁ −
//! bhh₂k₉ − bhh₃k₁₂) embedded solution as in Hairer's code:
//! err = |h|·‖err₅‖² / √(N (‖err₅‖² + 0.01‖err₃‖²)), norms scaled by atol + rtol·max(|y|,|y₁|)
//! (floored at κ·|h|·Σ|e₅|·δf, [`super::OdeSystem::rhs_rounding`]).
//! The dense output uses k₁₃ = f(t + h, y₁) and three more stages (c = 0.1, 0.2, 7/9):
//! y(t + θh) = r₀ + θ(r₁ + (1−θ)(r₂ + θ(r₃ + (1−θ)(r₄ + θ(r₅ + (1−θ)(r₆ + θ r₇)))))).
//!
//! Coefficients: Hairer & Wanner's `dop853.f` (as also published in ode_solvers and
//! SciPy). Stage 12 is evaluated at t + h (c₁₂ = 1).

#![allow(clippy::excessive_precision, clippy::unreadable_literal)]

use super::adaptive::{abs_sum, EmbeddedPair, Rhs, Trial};
use super::control::Controller;
use super::OdeSystem;

/// Stage matrix a[i][j], stages 1..=16 as rows 0..16 (row 12 is the FSAL stage
/// f(t + h, y₁); rows 13..16 are the extra stages of the 7th-order dense output).
pub(super) const A: [[f64; 16]; 16] = [
    [0.0; 16],
    [
        0.05260015195876773,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0197250569845379,
        0.0591751709536137,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.02958758547680685,
        0.0,
        0.08876275643042054,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.056167502283047954,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.25350021021662483,
        -0.2462390374708025,
        -0.12419142326381637,
        0.15329179827876568,
        0.00820105229563469,
        0.007567897660545699,
        -0.008298,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03183464816350214,
        0.0,
        0.0,
        0.0,
        0.0,
        0.028300909672366776,
        0.053541988307438566,
        -0.05492374857139099,
        0.0,
        0.0,
        -0.00010834732869724932,
        0.0003825710908356584,
        -0.00034046500868740456,
        0.1413124436746325,
        0.0,
        0.0,
    ],
    [
        -0.42889630158379194,
        0.0,
        0.0,
        0.0,
        0.0,
        -4.697621415361164,
        7.683421196062599,
        4.06898981839711,
        0.3567271874552811,
        0.0,
        0.0,
        0.0,
        -0.0013990241651590145,
        2.9475147891527724,
        -9.15095847217987,
        0.0,
    ],
];
/// Nodes c[i]. Stage 12 and the FSAL stage 13 sit at c = 1.
pub(super) const C: [f64; 16] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    1.0,
    0.1,
    0.2,
    0.7777777777777778,
];
/// 8th-order weights b[i] over stages 1..=12.
pub(super) const B: [f64; 12] = [
    0.054293734116568765,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    0.3111643669578199,
    -0.1521609496625161,
    0.20136540080403034,
    0.04471061572777259,
];
/// 3rd-order error weights: err₃ = Σbk − bhh₁k₁ − bhh₂k₉ − bhh₃k₁₂.
pub(super) const BHH: [f64; 3] = [0.2440944881889764, 0.7338466882816118, 0.022058823529411766];
/// 5th-order error weights e[i] over stages 1..=12.
pub(super) const E5: [f64; 12] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
];
/// Dense-output weights d[i][j] (Hairer's rows 4..=7), stages 1..=16.
pub(super) const D: [[f64; 16]; 4] = [
    [
        -8.428938276109013,
        0.0,
        0.0,
        0.0,
        0.0,
        0.5667149535193777,
        -3.0689499459498917,
        2.38466765651207,
        2.117034582445028,
        -0.871391583777973,
        2.2404374302607883,
        0.6315787787694688,
        -0.08899033645133331,
        18.148505520854727,
        -9.194632392478356,
        -4.436036387594894,
    ],
    [
        10.427508642579134,
        0.0,
        0.0,
        0.0,
        0.0,
        242.28349177525817,
        165.20045171727028,
        -374.5467547226902,
        -22.113666853125306,
        7.733432668472264,
        -30.674084731089398,
        -9.332130526430229,
        15.697238121770845,
        -31.139403219565178,
        -9.35292435884448,
        35.81684148639408,
    ],
    [
        19.985053242002433,
        0.0,
        0.0,
        0.0,
        0.0,
        -387.0373087493518,
        -189.17813819516758,
        527.8081592054236,
        -11.57390253995963,
        6.8812326946963,
        -1.0006050966910838,
        0.7777137798053443,
        -2.778205752353508,
        -60.19669523126412,
        84.32040550667716,
        11.99229113618279,
    ],
    [
        -25.69393346270375,
        0.0,
        0.0,
        0.0,
        0.0,
        -154.18974869023643,
        -231.5293791760455,
        357.6391179106141,
        93.40532418362432,
        -37.45832313645163,
        104.0996495089623,
        29.8402934266605,
        -43.53345659001114,
        96.32455395918828,
        -39.17726167561544,
        -149.72683625798564,
    ],
];

/// Work space of DOP853.
pub(super) struct Dop853<const N: usize> {
    k: [[f64; N]; 16],
    r: [[f64; N]; 8],
    /// Step of the current interpolant.
    h: f64,
}

impl<const N: usize> Default for Dop853<N> {
    fn default() -> Self {
        Dop853 {
            k: [[0.0; N]; 16],
            r: [[0.0; N]; 8],
            h: 1.0,
        }
    }
}

impl<const N: usize> EmbeddedPair<N> for Dop853<N> {
    const ORDER: f64 = 8.0;
    const CONTROLLER: Controller = Controller::H211b;
    const FAC_MIN: f64 = 0.333;
    const FAC_MAX: f64 = 6.0;
    const ERROR_WEIGHT: f64 = abs_sum(&E5);

    #[inline]
    fn attempt_lanes<S: OdeSystem<N>, const K: usize>(
        lanes: &mut [(&mut Self, &mut Rhs<'_, S, N>); K],
        trials: &[Trial<N>; K],
    ) -> [([f64; N], f64); K] {
        // The forcing of stages 1..=11 first: it does not depend on the stages.
        let w: [[f64; 12]; K] = std::array::from_fn(|c| {
            let (t, h) = (trials[c].t, trials[c].h);
            std::array::from_fn(|s| {
                if s == 0 {
                    0.0
                } else {
                    lanes[c].1.forcing(t + C[s] * h)
                }
            })
        });
        for c in 0..K {
            lanes[c].0.k[0] = trials[c].f0;
        }
        // Stage s of every lane: ys = y + h·Σⱼ a_sj kⱼ (the sum as written, in the
        // tableau's order), then k_s = f(t + c_s h, ys) with the forcing above.
        macro_rules! stage {
            ($me:ident, $i:ident, $s:literal, $sum:expr) => {
                for c in 0..K {
                    let $me = &mut *lanes[c].0;
                    let Trial { t, y, h, .. } = trials[c];
                    let mut ys = [0.0; N];
                    for $i in 0..N {
                        ys[$i] = y[$i] + h * ($sum);
                    }
                    $me.k[$s] = lanes[c].1.eval_forced(t + C[$s] * h, &ys, w[c][$s]);
                }
            };
        }
        // Stage by stage, lane after lane: the lanes' evaluations are independent.
        stage!(me, i, 1, A[1][0] * me.k[0][i]);
        stage!(me, i, 2, A[2][0] * me.k[0][i] + A[2][1] * me.k[1][i]);
        stage!(me, i, 3, A[3][0] * me.k[0][i] + A[3][2] * me.k[2][i]);
        stage!(
            me,
            i,
            4,
            A[4][0] * me.k[0][i] + A[4][2] * me.k[2][i] + A[4][3] * me.k[3][i]
        );
        stage!(
            me,
            i,
            5,
            A[5][0] * me.k[0][i] + A[5][3] * me.k[3][i] + A[5][4] * me.k[4][i]
        );
        stage!(
            me,
            i,
            6,
            A[6][0] * me.k[0][i]
                + A[6][3] * me.k[3][i]
                + A[6][4] * me.k[4][i]
                + A[6][5] * me.k[5][i]
        );
        stage!(
            me,
            i,
            7,
            A[7][0] * me.k[0][i]
                + A[7][3] * me.k[3][i]
                + A[7][4] * me.k[4][i]
                + A[7][5] * me.k[5][i]
                + A[7][6] * me.k[6][i]
        );
        stage!(
            me,
            i,
            8,
            A[8][0] * me.k[0][i]
                + A[8][3] * me.k[3][i]
                + A[8][4] * me.k[4][i]
                + A[8][5] * me.k[5][i]
                + A[8][6] * me.k[6][i]
                + A[8][7] * me.k[7][i]
        );
        stage!(
            me,
            i,
            9,
            A[9][0] * me.k[0][i]
                + A[9][3] * me.k[3][i]
                + A[9][4] * me.k[4][i]
                + A[9][5] * me.k[5][i]
                + A[9][6] * me.k[6][i]
                + A[9][7] * me.k[7][i]
                + A[9][8] * me.k[8][i]
        );
        stage!(
            me,
            i,
            10,
            A[10][0] * me.k[0][i]
                + A[10][3] * me.k[3][i]
                + A[10][4] * me.k[4][i]
                + A[10][5] * me.k[5][i]
                + A[10][6] * me.k[6][i]
                + A[10][7] * me.k[7][i]
                + A[10][8] * me.k[8][i]
                + A[10][9] * me.k[9][i]
        );
        stage!(
            me,
            i,
            11,
            A[11][0] * me.k[0][i]
                + A[11][3] * me.k[3][i]
                + A[11][4] * me.k[4][i]
                + A[11][5] * me.k[5][i]
                + A[11][6] * me.k[6][i]
                + A[11][7] * me.k[7][i]
                + A[11][8] * me.k[8][i]
                + A[11][9] * me.k[9][i]
                + A[11][10] * me.k[10][i]
        );
        std::array::from_fn(|c| {
            let me = &*lanes[c].0;
            let Trial {
                y,
                h,
                rtol,
                atol,
                floor,
                ..
            } = trials[c];
            let mut y1 = [0.0; N];
            let mut err5 = 0.0;
            let mut err3 = 0.0;
            for i in 0..N {
                let bk = B[0] * me.k[0][i]
                    + B[5] * me.k[5][i]
                    + B[6] * me.k[6][i]
                    + B[7] * me.k[7][i]
                    + B[8] * me.k[8][i]
                    + B[9] * me.k[9][i]
                    + B[10] * me.k[10][i]
                    + B[11] * me.k[11][i];
                y1[i] = y[i] + h * bk;
                let e5 = E5[0] * me.k[0][i]
                    + E5[5] * me.k[5][i]
                    + E5[6] * me.k[6][i]
                    + E5[7] * me.k[7][i]
                    + E5[8] * me.k[8][i]
                    + E5[9] * me.k[9][i]
                    + E5[10] * me.k[10][i]
                    + E5[11] * me.k[11][i];
                let e3 = bk - BHH[0] * me.k[0][i] - BHH[1] * me.k[8][i] - BHH[2] * me.k[11][i];
                let sk = (atol + rtol * y[i].abs().max(y1[i].abs())).max(h.abs() * floor[i]);
                err5 += (e5 / sk) * (e5 / sk);
                err3 += (e3 / sk) * (e3 / sk);
            }
            let mut deno = err5 + 0.01 * err3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            let err = h.abs() * err5 * (1.0 / (deno * N as f64)).sqrt();
            (y1, err)
        })
    }

    #[inline]
    fn end_derivative<S: OdeSystem<N>>(
        &mut self,
        f: &mut Rhs<'_, S, N>,
        t_end: f64,
        y1: &[f64; N],
    ) -> [f64; N] {
        self.k[12] = f.eval(t_end, y1);
        self.k[12]
    }

    fn prepare_dense<S: OdeSystem<N>>(
        &mut self,
        f: &mut Rhs<'_, S, N>,
        t: f64,
        y: &[f64; N],
        y1: &[f64; N],
        f1: &[f64; N],
        h: f64,
    ) {
        self.k[12] = *f1;
        self.h = h;
        let mut ys = [0.0; N];
        for i in 0..N {
            ys[i] = y[i]
                + h * (A[13][0] * self.k[0][i]
                    + A[13][6] * self.k[6][i]
                    + A[13][7] * self.k[7][i]
                    + A[13][8] * self.k[8][i]
                    + A[13][9] * self.k[9][i]
                    + A[13][10] * self.k[10][i]
                    + A[13][11] * self.k[11][i]
                    + A[13][12] * self.k[12][i]);
        }
        self.k[13] = f.eval(t + C[13] * h, &ys);
        for i in 0..N {
            ys[i] = y[i]
                + h * (A[14][0] * self.k[0][i]
                    + A[14][5] * self.k[5][i]
                    + A[14][6] * self.k[6][i]
                    + A[14][7] * self.k[7][i]
                    + A[14][10] * self.k[10][i]
                    + A[14][11] * self.k[11][i]
                    + A[14][12] * self.k[12][i]
                    + A[14][13] * self.k[13][i]);
        }
        self.k[14] = f.eval(t + C[14] * h, &ys);
        for i in 0..N {
            ys[i] = y[i]
                + h * (A[15][0] * self.k[0][i]
                    + A[15][5] * self.k[5][i]
                    + A[15][6] * self.k[6][i]
                    + A[15][7] * self.k[7][i]
                    + A[15][8] * self.k[8][i]
                    + A[15][12] * self.k[12][i]
                    + A[15][13] * self.k[13][i]
                    + A[15][14] * self.k[14][i]);
        }
        self.k[15] = f.eval(t + C[15] * h, &ys);
        for i in 0..N {
            let ydiff = y1[i] - y[i];
            let bspl = h * self.k[0][i] - ydiff;
            self.r[0][i] = y[i];
            self.r[1][i] = ydiff;
            self.r[2][i] = bspl;
            self.r[3][i] = ydiff - h * f1[i] - bspl;
            self.r[4][i] = h
                * (D[0][0] * self.k[0][i]
                    + D[0][5] * self.k[5][i]
                    + D[0][6] * self.k[6][i]
                    + D[0][7] * self.k[7][i]
                    + D[0][8] * self.k[8][i]
                    + D[0][9] * self.k[9][i]
                    + D[0][10] * self.k[10][i]
                    + D[0][11] * self.k[11][i]
                    + D[0][12] * self.k[12][i]
                    + D[0][13] * self.k[13][i]
                    + D[0][14] * self.k[14][i]
                    + D[0][15] * self.k[15][i]);
            self.r[5][i] = h
                * (D[1][0] * self.k[0][i]
                    + D[1][5] * self.k[5][i]
                    + D[1][6] * self.k[6][i]
                    + D[1][7] * self.k[7][i]
                    + D[1][8] * self.k[8][i]
                    + D[1][9] * self.k[9][i]
                    + D[1][10] * self.k[10][i]
                    + D[1][11] * self.k[11][i]
                    + D[1][12] * self.k[12][i]
                    + D[1][13] * self.k[13][i]
                    + D[1][14] * self.k[14][i]
                    + D[1][15] * self.k[15][i]);
            self.r[6][i] = h
                * (D[2][0] * self.k[0][i]
                    + D[2][5] * self.k[5][i]
                    + D[2][6] * self.k[6][i]
                    + D[2][7] * self.k[7][i]
                    + D[2][8] * self.k[8][i]
                    + D[2][9] * self.k[9][i]
                    + D[2][10] * self.k[10][i]
                    + D[2][11] * self.k[11][i]
                    + D[2][12] * self.k[12][i]
                    + D[2][13] * self.k[13][i]
                    + D[2][14] * self.k[14][i]
                    + D[2][15] * self.k[15][i]);
            self.r[7][i] = h
                * (D[3][0] * self.k[0][i]
                    + D[3][5] * self.k[5][i]
                    + D[3][6] * self.k[6][i]
                    + D[3][7] * self.k[7][i]
                    + D[3][8] * self.k[8][i]
                    + D[3][9] * self.k[9][i]
                    + D[3][10] * self.k[10][i]
                    + D[3][11] * self.k[11][i]
                    + D[3][12] * self.k[12][i]
                    + D[3][13] * self.k[13][i]
                    + D[3][14] * self.k[14][i]
                    + D[3][15] * self.k[15][i]);
        }
    }

    #[inline]
    fn dense(&self, theta: f64) -> [f64; N] {
        let s1 = 1.0 - theta;
        let r = &self.r;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            let conpar = r[4][i] + theta * (r[5][i] + s1 * (r[6][i] + theta * r[7][i]));
            *o = r[0][i] + theta * (r[1][i] + s1 * (r[2][i] + theta * (r[3][i] + s1 * conpar)));
        }
        out
    }

    #[inline]
    fn dense_rate(&self, theta: f64) -> [f64; N] {
        // d/dθ of the nested form above, from the inside out, divided by h.
        let s1 = 1.0 - theta;
        let r = &self.r;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            let u = r[6][i] + theta * r[7][i];
            let du = r[7][i];
            let v = r[5][i] + s1 * u;
            let dv = -u + s1 * du;
            let c = r[4][i] + theta * v;
            let dc = v + theta * dv;
            let w3 = r[3][i] + s1 * c;
            let dw3 = -c + s1 * dc;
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
    fn row_sums_are_nodes() {
        for s in 1..16 {
            if s == 12 {
                continue; // the FSAL stage is y₁ itself, built from B
            }
            let row: f64 = A[s].iter().sum();
            assert!((row - C[s]).abs() < 1e-13, "row {s}: {row} vs {}", C[s]);
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(E5.iter().sum::<f64>().abs() < 1e-13);
        assert!((BHH.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn quadrature_order_eight() {
        for k in 0..8 {
            let s: f64 = (0..12).map(|i| B[i] * C[i].powi(k)).sum();
            assert!((s - 1.0 / (k + 1) as f64).abs() < 1e-13, "Σ b c^{k}: {s}");
        }
    }
}
