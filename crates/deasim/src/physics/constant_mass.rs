//! Eq. (19) in a coordinate of constant mass: a special second-order system
//! q″ = f(t, q) that the Runge–Kutta–Nyström pairs of [`crate::numerics::solver::nystrom`] may
//! integrate.
//!
//! # The coordinate
//! Eq. (19) is Lagrange's equation of T = ½M(λ)λ̇², M(λ) = (ρH₀L₀⁴/6)·m(λ)²,
//! m(λ) = √(λ⁻³ + 2A), A = H₀²/L₀² ([`crate::physics::model`]). Its velocity term
//! (3/2)λ̇²/(λ(1 + 2Aλ³)) = −(m′/m)·λ̇² comes from M′ alone. In the coordinate
//!
//! ξ(λ) = λ₀^(−1/2) − ½ ∫_{λ₀}^{λ} m(x) dx,  λ₀ = λₚ⁻² (the initial stretch),
//!
//! ξ̇ = −½m(λ)λ̇ and the kinetic energy (ρH₀L₀⁴/3)·ξ̇² has a constant mass; with
//! ξ̈ = −½(mλ̈ + m′λ̇²) the velocity terms cancel:
//!
//! ξ̈ = −½ m(λ) · [P(λ) + R·S(λ)·w(t)²],  λ = λ(ξ),
//!
//! −½m times the acceleration of Eq. (19) at rest (P, R, S as in [`crate::physics::model`]).
//! The equation is the same; only the coordinate differs, so a trajectory in ξ maps
//! back onto Eq. (19)'s exactly (tested against DOP853 in λ). For a thin film (A → 0)
//! ξ is the in-plane stretch λ^(−1/2) itself; a run starts at ξ = λₚ, ξ̇ = 0, and ξ
//! stays of order one, so the solvers' relative tolerance means what it means for λ.
//!
//! # Computing ξ and its inverse
//! ξ is not elementary (a binomial integral outside Chebyshev's three cases). With
//! u = λ^(−1/2), dλ = −2u⁻³du and
//!
//! ξ = u₀ + ∫_{u₀}^{u} √(1 + 2A v⁻⁶) dv,
//!
//! evaluated by 10-point Gauss–Legendre quadrature on panels in geometric progression
//! of ratio at most 1.25. The integrand's singularities are v = 0 and the six roots of
//! v⁶ = −2A, none nearer a panel than about four of its half-widths, so each panel is
//! exact to rounding (tested against an independent quadrature in λ); for A = 0 the
//! integrand is 1 and ξ = u. ξ maps λ ∈ (0, ∞) onto ℝ, decreasing. Its inverse is
//! Newton's method in u: dξ/du = √(1 + 2Aλ³) ≥ 1 and ξ is concave in u, so after the
//! first step the iterates rise to the root from below and cannot cycle; the start is
//! a lower bound of the root.
//!
//! # The interpolated form
//! [`NystromForm::tabulated`] interpolates λ(ξ), −½m·P and −½m·S as functions of ξ
//! with [`crate::numerics::interpolant::PiecewiseChebyshev`] (ξ > 0 and the functions' power
//! laws in λ ≈ ξ⁻² are what its grid on the floating-point bits is made for), so that
//! ξ̈ = F₁(ξ) + R·F₂(ξ)·w² costs what Eq. (19)'s interpolated right-hand side costs; each
//! node's λ comes from the Newton iteration above, started from the previous node's.
//! Pieces that fail their check and ξ outside the table use the exact inverse.
//!
//! # Scope
//! Undamped elastic films only ([`NystromForm::new`] refuses damping and Maxwell
//! branches, whose forces depend on the velocity or on internal states). The drive
//! enters through w(t) at the stage times, on the smooth piece of each step: the
//! Nyström driver ends its steps at a square wave's jumps
//! ([`SecondOrderSystem::next_breakpoint`]). [`NystromForm::solve`] reports a run in
//! λ as [`crate::numerics::solver::solve_marked`] does, and is what `solver = dprkn12`
//! ([`crate::numerics::solver::Method::Dprkn12`]) runs for a case.
//!
//! # The rounding floor
//! Near an equilibrium the two terms of ξ̈ (and the dead load in F₁) cancel, each of
//! order ωₙ²ξ, so an evaluation carries rounding noise δf = ωₙ²·ε·ξ* (ξ* the smaller of
//! ξ₀ and the rest state's ξ; [`NystromForm::acceleration_rounding`]); the Nyström
//! driver floors the scales of its error estimates at κ·h²·Σ|bᵢ − b̂ᵢ|·δf and
//! κ·h·Σ|b′ᵢ − b̂′ᵢ|·δf, so that a small ring's steps are set by its truncation error,
//! not by the noise ([`crate::numerics::solver::nystrom`], step-size control).
//!
//! # The separation, carried along
//! A separation δξ of the variational equation is special too:
//!
//! δξ̈ = f_ξ(t, ξ)·δξ,  f_ξ = ∂ξ̈/∂ξ = (F₁′ + R·F₂′·w²)(ξ) = λ̈_λ + (m′/m)·λ̈ (at λ̇ = 0),
//!
//! with m′/m = −3/(2λ⁴m²), so [`SeparationForm`] carries it beside ξ as a passenger of the
//! Nyström driver ([`SecondOrderSystem::CONTROLLED`] = 1): the steps are those of the
//! run without it, and ξ to the bit. [`NystromForm::solve_separated`] reports it in λ
//! at the ends of Benettin's segments (probes: full order), by
//! δλ = −2δξ/m and δλ̇ = −2δξ̇/m + 2ξ̇·m′·δλ/m² (the derivatives of λ = λ(ξ) and
//! λ̇ = −2ξ̇/m(λ)); [`crate::numerics::lyapunov::carried_run`] turns that into a tangent run.

use crate::base::error::{Error, Result};
use crate::base::math;
use crate::numerics::interpolant::PiecewiseChebyshev;
use crate::numerics::lyapunov::{CarriedSample, Linearised};
use crate::numerics::solver::nystrom::{
    solve_second_order_marked, solve_second_order_probed, NystromSettings, SecondOrderSolution,
    SecondOrderSystem,
};
use crate::numerics::solver::{
    Failure, FailureKind, Observation, OutputGrid, Solution, Termination,
};
use crate::physics::model::{DeaModel, COLLAPSE_LAMBDA, DIVERGENCE_LAMBDA};
use std::cell::Cell;
use std::sync::Arc;

/// Nodes (positive half) of the 10-point Gauss–Legendre rule on [−1, 1].
const GAUSS_NODES: [f64; 5] = [
    0.148_874_338_981_631_22,
    0.433_395_394_129_247_2,
    0.679_409_568_299_024_4,
    0.865_063_366_688_984_5,
    0.973_906_528_517_171_7,
];

/// Weights of [`GAUSS_NODES`] (each node ±x has the same weight).
const GAUSS_WEIGHTS: [f64; 5] = [
    0.295_524_224_714_752_87,
    0.269_266_719_309_996_35,
    0.219_086_362_515_982_04,
    0.149_451_349_150_580_6,
    0.066_671_344_308_688_14,
];

/// Largest ratio of a quadrature panel's ends in u.
const PANEL_RATIO: f64 = 1.25;

/// Newton iterations allowed when inverting ξ (the iteration converges
/// quadratically from its first step; the bound only stops a pathological target).
const MAX_NEWTON: usize = 60;

/// An undamped elastic [`DeaModel`] in the constant-mass coordinate ξ (module docs).
#[derive(Debug, Clone)]
pub struct NystromForm {
    model: DeaModel,
    /// A = H₀²/L₀².
    a: f64,
    /// u₀ = λ₀^(−1/2) = λₚ, the initial ξ.
    u0: f64,
    /// R = −B·F of Eq. (19).
    field_constant: f64,
    /// ξ(λ) at [`DIVERGENCE_LAMBDA`]: smaller ξ is a diverged film.
    divergence: f64,
    /// [λ, −½m·P, −½m·S] as functions of ξ ([`NystromForm::tabulated`]).
    table: Option<Arc<PiecewiseChebyshev<3>>>,
}

impl NystromForm {
    /// The model in the coordinate ξ, which starts at ξ = λₚ (λ = λₚ⁻²).
    ///
    /// Errors: a damped model or one with Maxwell branches (their accelerations depend
    /// on the velocity or on internal states, so no coordinate makes them special).
    pub fn new(model: &DeaModel) -> Result<Self> {
        if model.damping_rate() != 0.0 {
            return Err(Error::invalid(
                "damping",
                &crate::base::error::number(model.damping_rate()),
                "0: a damping force depends on the velocity, which a Runge–Kutta–Nyström method never sees",
            ));
        }
        if !model.maxwell().is_empty() {
            return Err(Error::invalid(
                "material",
                "with Maxwell branches",
                "an elastic material: the branches' internal states are first-order equations",
            ));
        }
        let lambda0 = model.initial_state()[0];
        let mut form = NystromForm {
            // A load's mass scales the λ⁻³ part of M(λ): m(λ)² ∝ λ⁻³ + 2A/(1 + μ).
            a: model.mass_coefficient_a(),
            u0: 1.0 / lambda0.sqrt(),
            field_constant: model.field_constant(),
            divergence: f64::NEG_INFINITY,
            model: model.clone(),
            table: None,
        };
        form.divergence = form.coordinate(DIVERGENCE_LAMBDA);
        Ok(form)
    }

    /// The same form with λ(ξ) and the two terms of ξ̈ interpolated (module docs).
    pub fn tabulated(mut self) -> Self {
        // The previous node's (u, ξ): consecutive nodes are close, so an inversion
        // integrates over a short interval only. The first node of each piece is
        // measured from u₀ instead, so that the rounding of the chained intervals does
        // not accumulate over the pieces.
        let last = Cell::new((self.u0, self.u0));
        let count = Cell::new(0usize);
        let table = PiecewiseChebyshev::new(|xi| {
            let (u_prev, xi_prev) = last.get();
            let start = u_prev + (xi - xi_prev) / self.integrand(u_prev);
            let base = if count.get() % (crate::numerics::interpolant::DEGREE + 1) == 0 {
                (self.u0, self.u0)
            } else {
                (u_prev, xi_prev)
            };
            count.set(count.get() + 1);
            let u = self.invert(xi, start, base);
            if !u.is_finite() {
                return ([f64::NAN; 3], [f64::NAN; 3]);
            }
            last.set((u, xi));
            let lambda = 1.0 / (u * u);
            let (terms, scales) = self.model.force_terms(lambda);
            let half_m = -0.5 * self.mass_factor(lambda);
            (
                [lambda, half_m * terms[0], half_m * terms[1]],
                [lambda, half_m * scales[0], half_m * scales[1]],
            )
        });
        self.table = Some(Arc::new(table));
        self
    }

    /// Whether ξ̈ is interpolated ([`NystromForm::tabulated`]).
    pub fn is_tabulated(&self) -> bool {
        self.table.is_some()
    }

    /// The model in λ.
    pub fn model(&self) -> &DeaModel {
        &self.model
    }

    /// The initial state (ξ, ξ̇) = (λₚ, 0).
    pub fn initial_state(&self) -> [f64; 2] {
        [self.u0, 0.0]
    }

    /// |dξ/dλ| = ½m(λ₀) at the start: the factor that carries an absolute tolerance of
    /// λ and λ̇ over to ξ and ξ̇ (ξ̇ = −½m·λ̇), so that an atol means the same for
    /// DPRKN12 in ξ as for DOP853 in λ. It matters where the atol controls the step: at
    /// λₚ = 2 (½m = 4) ξ's own atol would ask four times the accuracy in λ. (Where
    /// the velocity's error estimate is the rounding noise of the acceleration, the
    /// rounding floor takes over from atol: [`NystromForm::acceleration_rounding`].)
    pub fn absolute_tolerance_scale(&self) -> f64 {
        0.5 * self.mass_factor(1.0 / (self.u0 * self.u0))
    }

    /// The rounding error of one evaluation of ξ̈
    /// ([`SecondOrderSystem::acceleration_rounding`]): ωₙ²·ε·ξ*, ωₙ = 2πfₙ the
    /// linearised natural frequency about the rest state
    /// ([`DeaModel::natural_frequency_hz`]; the same in ξ as in λ: an equilibrium's
    /// frequency does not depend on the coordinate) and ξ* the smaller of the start
    /// ξ₀ = λₚ and the rest state (a run starts at one and swings about the other; the
    /// smaller gives the smaller floor). At the rest state it is the lower bound
    /// |f_ξ|·ε·|ξ| of a stage whose position is rounded; near an equilibrium the elastic force, the dead load and the Maxwell
    /// stress, each of order ωₙ²ξ, cancel, and their rounding is of that size too
    /// (measured on a 4.4 kHz ring at rest: the velocity's error estimates sat at
    /// 0.1–2 times the noise this predicts). 0 when the rest state has no positive
    /// stiffness.
    pub fn acceleration_rounding(&self) -> f64 {
        let omega = 2.0 * std::f64::consts::PI * self.model.natural_frequency_hz();
        let xi = self.u0.min(self.coordinate(self.model.rest_stretch()));
        let rounding = omega * omega * f64::EPSILON * xi;
        if rounding.is_finite() {
            rounding
        } else {
            0.0
        }
    }

    /// m(λ) = √(λ⁻³ + 2A) = −2 dξ/dλ.
    pub fn mass_factor(&self, lambda: f64) -> f64 {
        (1.0 / (lambda * lambda * lambda) + 2.0 * self.a).sqrt()
    }

    /// ξ(λ) = λ₀^(−1/2) − ½∫_{λ₀}^{λ} m(x) dx (λ > 0; NaN otherwise).
    pub fn coordinate(&self, lambda: f64) -> f64 {
        self.u0 + self.integral(self.u0, 1.0 / lambda.sqrt())
    }

    /// ∫_{from}^{to} √(1 + 2Av⁻⁶) dv on panels of ratio at most [`PANEL_RATIO`]; NaN
    /// unless both ends are positive and finite.
    fn integral(&self, from: f64, to: f64) -> f64 {
        if from == to {
            return 0.0;
        }
        if !(from > 0.0 && to > 0.0 && from.is_finite() && to.is_finite()) {
            return f64::NAN;
        }
        if self.a == 0.0 {
            return to - from;
        }
        let ratio = to / from;
        let panels = (math::ln(ratio).abs() / math::ln(PANEL_RATIO))
            .ceil()
            .max(1.0) as usize;
        let r = math::pow(ratio, 1.0 / panels as f64);
        let mut sum = 0.0;
        let mut lo = from;
        for p in 0..panels {
            let hi = if p + 1 == panels { to } else { lo * r };
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let mut panel = 0.0;
            for (x, w) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
                panel += w * (self.integrand(mid + half * x) + self.integrand(mid - half * x));
            }
            sum += half * panel;
            lo = hi;
        }
        sum
    }

    /// √(1 + 2A v⁻⁶) = √(1 + 2Aλ³) = dξ/du at v = u = λ^(−1/2).
    #[inline]
    fn integrand(&self, v: f64) -> f64 {
        let v3 = v * v * v;
        (1.0 + 2.0 * self.a / (v3 * v3)).sqrt()
    }

    /// λ(ξ), the inverse of [`NystromForm::coordinate`]: from the table where it has
    /// ξ, else exactly; NaN when `xi` is not finite, +∞ beyond the end of a thin
    /// film's range (A = 0, ξ ≤ 0).
    pub fn stretch(&self, xi: f64) -> f64 {
        if let Some([lambda, _, _]) = self.table.as_ref().and_then(|t| t.eval(xi)) {
            return lambda;
        }
        self.exact_stretch(xi)
    }

    /// λ(ξ) by the Newton iteration (module docs).
    pub fn exact_stretch(&self, xi: f64) -> f64 {
        if !xi.is_finite() {
            return f64::NAN;
        }
        if self.a == 0.0 {
            return if xi > 0.0 {
                1.0 / (xi * xi)
            } else {
                f64::INFINITY
            };
        }
        // A lower bound of the root u*. dξ/du ≥ 1 gives u* ≥ ξ when ξ < u₀; with
        // ξ ≤ u₀ − ½√(2A)(λ − λ₀) also u* ≥ (λ₀ + 2(u₀ − ξ)/√(2A))^(−1/2). For ξ > u₀,
        // dξ/du ≤ √(1 + 2Au₀⁻⁶) on u > u₀ gives u* ≥ u₀ + (ξ − u₀)/√(1 + 2Au₀⁻⁶).
        let start = if xi < self.u0 {
            let lambda0 = 1.0 / (self.u0 * self.u0);
            xi.max(1.0 / (lambda0 + 2.0 * (self.u0 - xi) / (2.0 * self.a).sqrt()).sqrt())
        } else {
            self.u0 + (xi - self.u0) / self.integrand(self.u0)
        };
        let u = self.invert(xi, start, (self.u0, self.u0));
        1.0 / (u * u)
    }

    /// The root u of ξ(u) = `xi` by Newton's method from `start`, with ξ measured from
    /// the known point `base` = (u_b, ξ(u_b)); NaN if it does not converge.
    fn invert(&self, xi: f64, start: f64, (base_u, base_xi): (f64, f64)) -> f64 {
        let mut u = start;
        if u.is_nan() || u <= 0.0 {
            u = 0.5 * base_u;
        }
        for _ in 0..MAX_NEWTON {
            let g = base_xi + self.integral(base_u, u) - xi;
            let next = u - g / self.integrand(u);
            let next = if next > 0.0 { next } else { 0.5 * u };
            // At the quadrature's rounding (a few ε of u and ξ): the last step was
            // quadratic, so `next` is the root to rounding.
            let done = (next - u).abs() <= 4.0 * f64::EPSILON * (u + xi.abs());
            u = next;
            if done {
                return u;
            }
        }
        f64::NAN
    }

    /// (ξ, ξ̇) of the state (λ, λ̇).
    pub fn to_coordinate(&self, state: [f64; 2]) -> [f64; 2] {
        [
            self.coordinate(state[0]),
            -0.5 * self.mass_factor(state[0]) * state[1],
        ]
    }

    /// (λ, λ̇) of the state (ξ, ξ̇).
    pub fn to_stretch(&self, xi: f64, xi_dot: f64) -> [f64; 2] {
        let lambda = self.stretch(xi);
        [lambda, -2.0 * xi_dot / self.mass_factor(lambda)]
    }
}

impl NystromForm {
    /// ξ̈ for the drive value w.
    #[inline(always)]
    fn acceleration_with(&self, w: f64, q: &[f64; 1]) -> [f64; 1] {
        if let Some([_, f1, f2]) = self.table.as_ref().and_then(|t| t.eval(q[0])) {
            return [f1 + self.field_constant * f2 * (w * w)];
        }
        let lambda = self.exact_stretch(q[0]);
        [-0.5 * self.mass_factor(lambda) * self.model.acceleration_at(lambda, 0.0, w)]
    }

    /// Integrates the film from rest at λₚ⁻² with a Nyström pair in ξ and reports in
    /// λ, as [`crate::numerics::solver::solve_marked`] does for Eq. (19) in λ: (λ, λ̇) on `grid`,
    /// the turning points of λ (those of ξ: the map is monotone) and λ at `marks`, on
    /// the step's interpolant (use [`crate::numerics::solver::nystrom::DenseOutput::Hermite`] with a
    /// [tabulated](NystromForm::tabulated) form for the degree-9 one), the
    /// termination with its state in λ, and the work counters.
    ///
    /// Errors: those of [`solve_second_order_marked`].
    pub fn solve(
        &self,
        end: f64,
        grid: OutputGrid,
        settings: &NystromSettings,
        marks: &[f64],
    ) -> Result<Solution<2>> {
        let [q0, v0] = self.initial_state();
        let run = solve_second_order_marked(self, [q0], [v0], end, grid, settings, marks)?;
        Ok(self.report(&run))
    }

    /// The run in λ of a run whose first component is ξ.
    fn report<const M: usize>(&self, run: &SecondOrderSolution<M>) -> Solution<2> {
        let [q0, v0] = self.initial_state();
        // The start is reported as the model's own initial state, to the bit (the
        // inverse of ξ is within a few ulp of it, not exact).
        let start = self.model.initial_state();
        let stretch = |xi: f64| if xi == q0 { start[0] } else { self.stretch(xi) };
        let to_stretch = |xi: f64, xi_dot: f64| {
            if xi == q0 && xi_dot == v0 {
                start
            } else {
                self.to_stretch(xi, xi_dot)
            }
        };
        let in_lambda = |o: &Observation| Observation {
            time: o.time,
            value: stretch(o.value),
        };
        let termination = match run.termination {
            Termination::Completed => Termination::Completed,
            Termination::Failed(f) => Termination::Failed(Failure {
                kind: f.kind,
                time: f.time,
                state: to_stretch(f.state[0], run.last.velocity[0]),
            }),
        };
        Solution {
            times: run.times.clone(),
            states: run
                .positions
                .iter()
                .zip(&run.velocities)
                .map(|(q, v)| to_stretch(q[0], v[0]))
                .collect(),
            termination,
            stats: run.stats,
            turning_points: run.turning_points.iter().map(in_lambda).collect(),
            marks: run.marks.iter().map(in_lambda).collect(),
        }
    }

    /// [`NystromForm::solve`] with a separation carried along ([`SeparationForm`];
    /// module docs), started from `separation` = (δλ, δλ̇) at t = 0 and reported in λ
    /// at the `probes` (times in (0, end], sorted): the run in λ (the same as
    /// [`NystromForm::solve`]'s, to the bit) and the samples, with the probes' own
    /// evaluations. The separation is never renormalised (it is linear); the driver
    /// keeps it in range by powers of two.
    ///
    /// Errors: those of [`solve_second_order_probed`].
    pub fn solve_separated(
        &self,
        end: f64,
        grid: OutputGrid,
        settings: &NystromSettings,
        marks: &[f64],
        probes: &[f64],
        separation: [f64; 2],
    ) -> Result<(Solution<2>, Vec<CarriedSample<2>>, u64)> {
        let [q0, v0] = self.initial_state();
        let [d0, dv0] = self.separation_to_coordinate(self.model.initial_state(), separation);
        let run = solve_second_order_probed(
            &SeparationForm(self),
            [q0, d0],
            [v0, dv0],
            end,
            grid,
            settings,
            marks,
            probes,
        )?;
        let samples = run
            .probes
            .iter()
            .map(|p| {
                let (q, v) = (p.state.position, p.state.velocity);
                let state = self.to_stretch(q[0], v[0]);
                CarriedSample {
                    time: p.state.time,
                    state,
                    separation: self.separation_to_stretch(q[0], v[0], q[1], v[1]),
                    log2_scale: p.log2_scale,
                }
            })
            .collect();
        Ok((self.report(&run), samples, run.probe_evaluations))
    }

    /// (δξ, δξ̇) of the separation (δλ, δλ̇) at the state (λ, λ̇): δξ = −½m·δλ,
    /// δξ̇ = −½(m·δλ̇ + m′·λ̇·δλ).
    pub fn separation_to_coordinate(&self, state: [f64; 2], separation: [f64; 2]) -> [f64; 2] {
        let m = self.mass_factor(state[0]);
        let dm = self.mass_factor_slope(state[0], m);
        [
            -0.5 * m * separation[0],
            -0.5 * (m * separation[1] + dm * state[1] * separation[0]),
        ]
    }

    /// (δλ, δλ̇) of the separation (δξ, δξ̇) at the state (ξ, ξ̇) (module docs).
    pub fn separation_to_stretch(&self, xi: f64, xi_dot: f64, d: f64, d_dot: f64) -> [f64; 2] {
        let lambda = self.stretch(xi);
        let m = self.mass_factor(lambda);
        let dm = self.mass_factor_slope(lambda, m);
        let dl = -2.0 * d / m;
        [dl, -2.0 * d_dot / m + 2.0 * xi_dot * dm * dl / (m * m)]
    }

    /// m′(λ) = −(3/2)λ⁻⁴/m, given m = m(λ).
    fn mass_factor_slope(&self, lambda: f64, m: f64) -> f64 {
        let l2 = lambda * lambda;
        -1.5 / (l2 * l2 * m)
    }

    /// (ξ̈, ∂ξ̈/∂ξ) for the drive value w: ξ̈ as [`NystromForm`]'s own acceleration
    /// computes it (to the bit), and its slope from the table's derivatives, or off the
    /// table from the model's linearisation (module docs).
    #[inline(always)]
    fn acceleration_and_slope_with(&self, w: f64, xi: f64) -> (f64, f64) {
        if let Some(([_, f1, f2], [_, d1, d2])) =
            self.table.as_ref().and_then(|t| t.eval_with_derivative(xi))
        {
            let w2 = w * w;
            return (
                f1 + self.field_constant * f2 * w2,
                d1 + self.field_constant * d2 * w2,
            );
        }
        let lambda = self.exact_stretch(xi);
        let m = self.mass_factor(lambda);
        let acc = self.model.acceleration_at(lambda, 0.0, w);
        let piece = self.model.drive().piece(0.0);
        let slope = self
            .model
            .rhs_and_tangent(0.0, &[lambda, 0.0], piece, w, &[1.0, 0.0])
            .1[1];
        (
            -0.5 * m * acc,
            slope + self.mass_factor_slope(lambda, m) / m * acc,
        )
    }
}

/// A [`NystromForm`] with a separation δξ of its variational equation as a passenger:
/// q = (ξ, δξ), q″ = (f(t, ξ), f_ξ(t, ξ)·δξ) (module docs). ξ is computed as the form
/// alone computes it, so a run takes the same steps and gives the same ξ, to the bit.
#[derive(Debug, Clone, Copy)]
pub struct SeparationForm<'a>(pub &'a NystromForm);

impl SeparationForm<'_> {
    #[inline(always)]
    fn with(&self, w: f64, q: &[f64; 2]) -> [f64; 2] {
        let (f, slope) = self.0.acceleration_and_slope_with(w, q[0]);
        [f, slope * q[1]]
    }
}

impl SecondOrderSystem<2> for SeparationForm<'_> {
    const CONTROLLED: usize = 1;

    #[inline]
    fn acceleration(&self, t: f64, q: &[f64; 2]) -> [f64; 2] {
        self.with(self.0.model.drive().shape(t), q)
    }

    #[inline]
    fn acceleration_on(&self, t: f64, q: &[f64; 2], mid: f64) -> [f64; 2] {
        let drive = self.0.model.drive();
        self.with(drive.shape_on(t, drive.piece(mid)), q)
    }

    fn next_breakpoint(&self, t: f64) -> f64 {
        self.0.next_breakpoint(t)
    }

    fn underflow_reason(&self, q: &[f64; 2]) -> FailureKind {
        self.0.underflow_reason(&[q[0]])
    }

    /// ξ's ([`NystromForm`]'s): the separation is a passenger, never controlled.
    fn acceleration_rounding(&self) -> f64 {
        self.0.acceleration_rounding()
    }

    /// ξ's, as [`NystromForm`]'s; NaN for the separation (it takes the quintic
    /// interpolant: its values that count come from probes).
    fn jerk_and_snap(
        &self,
        t: f64,
        q: &[f64; 2],
        v: &[f64; 2],
        a: &[f64; 2],
        mid: f64,
    ) -> Option<([f64; 2], [f64; 2])> {
        let ([j], [s]) = self.0.jerk_and_snap(t, &[q[0]], &[v[0]], &[a[0]], mid)?;
        Some(([j, f64::NAN], [s, f64::NAN]))
    }

    #[inline]
    fn check(&self, q: &[f64; 2]) -> Option<FailureKind> {
        self.0.check(&[q[0]])
    }
}

impl SecondOrderSystem<1> for NystromForm {
    #[inline]
    fn acceleration(&self, t: f64, q: &[f64; 1]) -> [f64; 1] {
        self.acceleration_with(self.model.drive().shape(t), q)
    }

    #[inline]
    fn acceleration_on(&self, t: f64, q: &[f64; 1], mid: f64) -> [f64; 1] {
        let drive = self.model.drive();
        self.acceleration_with(drive.shape_on(t, drive.piece(mid)), q)
    }

    fn next_breakpoint(&self, t: f64) -> f64 {
        self.model.drive().next_breakpoint(t)
    }

    /// ωₙ²·ε·ξ* ([`NystromForm::acceleration_rounding`]).
    fn acceleration_rounding(&self) -> f64 {
        NystromForm::acceleration_rounding(self)
    }

    /// A collapse where the model in λ calls one ([`DeaModel`]'s rule: below
    /// min(0.05, ½λₚ⁻²)).
    fn underflow_reason(&self, q: &[f64; 1]) -> FailureKind {
        let start = 1.0 / (self.u0 * self.u0);
        if self.stretch(q[0]) < COLLAPSE_LAMBDA.min(0.5 * start) {
            FailureKind::Collapsed
        } else {
            FailureKind::StepUnderflow
        }
    }

    /// ξ‴ = f_t + f_ξ·ξ̇ and ξ⁗ = f_tt + 2f_tξ·ξ̇ + f_ξξ·ξ̇² + f_ξ·ξ̈ of
    /// f = F₁(ξ) + R·F₂(ξ)·w(t)², from the interpolated terms' derivatives and the
    /// drive's; `None` off the table (the exact form has no derivatives).
    fn jerk_and_snap(
        &self,
        t: f64,
        q: &[f64; 1],
        v: &[f64; 1],
        a: &[f64; 1],
        mid: f64,
    ) -> Option<([f64; 1], [f64; 1])> {
        let ([_, _, f2], [_, d1, d2], [_, dd1, dd2]) =
            self.table.as_ref()?.eval_with_two_derivatives(q[0])?;
        let drive = self.model.drive();
        let [w, dw, ddw] = drive.shape_derivatives_on(t, drive.piece(mid));
        let r = self.field_constant;
        // W = w², W′ = 2ww′, W″ = 2(w′² + ww″).
        let (big_w, big_dw, big_ddw) = (w * w, 2.0 * w * dw, 2.0 * (dw * dw + w * ddw));
        let f_t = r * f2 * big_dw;
        let f_x = d1 + r * d2 * big_w;
        let f_tt = r * f2 * big_ddw;
        let f_tx = r * d2 * big_dw;
        let f_xx = dd1 + r * dd2 * big_w;
        let xd = v[0];
        Some((
            [f_t + f_x * xd],
            [f_tt + 2.0 * f_tx * xd + f_xx * xd * xd + f_x * a[0]],
        ))
    }

    /// λ > [`DIVERGENCE_LAMBDA`] (ξ below its image) is a diverged film; λ(ξ) is
    /// positive for every finite ξ, so nothing else is outside the domain.
    #[inline]
    fn check(&self, q: &[f64; 1]) -> Option<FailureKind> {
        (q[0] < self.divergence).then_some(FailureKind::Diverged)
    }
}
