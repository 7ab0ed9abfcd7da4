//! Viscoelastic dynamics: the DEA model with k Maxwell branches (Zhao, Koh & Suo
//! 2011; Foo, Cai, Koh & Suo 2012), lumped on the equi-biaxial path.
//!
//! # Rheology
//! An equilibrium spring W_eq (the material's law) in parallel with branches
//! j = 1…k, each a spring W_j (neo-Hookean or Gent, modulus μ_j) in series with a
//! Newtonian dashpot of viscosity η_j = μ_j τ_j. With ζ_j the dashpot's thickness
//! stretch, spring j sees the elastic thickness stretch λe_j = λ/ζ_j, and
//!
//! W(λ, ζ) = W_eq(λ) + Σ_j W_j(λ/ζ_j)   (per reference volume, equi-biaxial path).
//!
//! # Evolution law
//! The dashpot is incompressible, D = diag(d, d, −2d) with d = −ζ̇/(2ζ); its stress
//! difference is σ₁ − σ₃ = 2η(D₁ − D₃) = −3η ζ̇/ζ, and the spring's is
//! σ₁ − σ₃ = −λe W_j′(λe). Equating the two (the branch is in series):
//!
//! ζ̇_j = ζ_j · λe_j W_j′(λe_j) / (3η_j).
//!
//! A spring stretched in-plane (λe < 1, W′ < 0) lets its dashpot thin (ζ̇ < 0): the
//! branch relaxes. Dissipation per reference volume is σ:D = 3η(ζ̇/ζ)² =
//! (λe W_j′)²/(3η_j) ≥ 0, which is also −∂W/∂ζ_j·ζ̇_j (thermodynamic consistency).
//!
//! # Equation of motion
//! Lagrange's equation with U = H₀L₀²[W(λ, ζ) − εE²/(2λ²) − 2q(λ^(−1/2) − 1)] gives
//! Eq. (19) with λ³W_eq′ replaced by λ³W_eq′(λ) + λ² Σ_j λe_j W_j′(λe_j) (since
//! ∂W_j(λ/ζ)/∂λ = W_j′/ζ). The state is y = (λ, λ̇, ζ₁…ζ_k, 𝒟), where 𝒟 is the energy
//! dissipated so far (branches and viscous damping), J, so that under a constant
//! field T + U + 𝒟 is conserved to solver accuracy (tested).
//!
//! # Initial state
//! The pre-stretch is taken as applied long before the drive: the branches have
//! relaxed, ζ_j(0) = λₚ^(−2) = λ(0), carry no stress, and the dead load is the
//! equilibrium spring's pre-stress. At t = 0⁺ every spring acts (the instantaneous
//! response); as t → ∞ under a constant voltage only W_eq remains (both tested).

use crate::numerics::lyapunov::Linearised;
use crate::numerics::solver::{FailureKind, OdeSystem};
use crate::physics::drive::Piece;
use crate::physics::material::{Hyperelastic, MaxwellBranch};
use crate::physics::model::{DeaModel, COLLAPSE_LAMBDA, DIVERGENCE_LAMBDA};

/// The viscoelastic system of a model with k = N − 3 Maxwell branches: state
/// (λ, λ̇, ζ₁…ζ_k, 𝒟).
#[derive(Debug, Clone)]
pub struct Viscoelastic<const N: usize> {
    model: DeaModel,
    volume: f64,
    /// 1/(3η_j) of each branch, precomputed for the right-hand side.
    inv_3eta: [f64; MaxwellBranch::MAX_BRANCHES],
}

impl<const N: usize> Viscoelastic<N> {
    /// The viscoelastic system of (a copy of) `model`; `None` unless it has exactly
    /// N − 3 Maxwell branches.
    pub fn new(model: &DeaModel) -> Option<Self> {
        (N >= 3 && model.maxwell().len() == N - 3).then(|| {
            let g = model.geometry();
            let mut inv_3eta = [0.0; MaxwellBranch::MAX_BRANCHES];
            for (x, b) in inv_3eta.iter_mut().zip(model.maxwell()) {
                *x = 1.0 / (3.0 * b.viscosity());
            }
            Viscoelastic {
                model: model.clone(),
                volume: g.half_thickness() * g.half_length() * g.half_length(),
                inv_3eta,
            }
        })
    }

    /// y(0) = (λₚ^(−2), 0, λₚ^(−2)…, 0): relaxed branches, nothing dissipated yet.
    pub fn initial_state(&self) -> [f64; N] {
        let [l, v] = self.model.initial_state();
        let mut y = [l; N];
        y[1] = v;
        y[N - 1] = 0.0;
        y
    }

    /// Σ_j λe_j W_j′(λe_j) and the branch rates ζ̇_j (into `rates`), and the branch
    /// dissipation power per reference volume.
    #[inline]
    fn branches(&self, y: &[f64; N], rates: &mut [f64; N]) -> (f64, f64) {
        let mut force = 0.0;
        let mut power = 0.0;
        for (j, b) in self.model.maxwell().iter().enumerate() {
            let zeta = y[2 + j];
            let f = b.spring().thickness_force_times_stretch(y[0] / zeta);
            let inv_3eta = self.inv_3eta[j];
            force += f;
            power += f * f * inv_3eta;
            rates[2 + j] = zeta * f * inv_3eta;
        }
        (force, power)
    }

    /// Total energy T + U(λ, ζ) at a normalised drive value w, J (one-eighth model).
    pub fn total_energy(&self, y: &[f64; N], w: f64) -> f64 {
        let springs: f64 = self
            .model
            .maxwell()
            .iter()
            .enumerate()
            .map(|(j, b)| b.spring().thickness_energy(y[0] / y[2 + j]))
            .sum();
        self.model.total_energy(y[0], y[1], w) + self.volume * springs
    }

    /// The equi-biaxial model whose equilibrium spring, drive and damping this
    /// system extends.
    pub fn model(&self) -> &DeaModel {
        &self.model
    }

    /// Power dissipated at state y (branches and viscous damping), W.
    pub fn dissipation_power(&self, y: &[f64; N]) -> f64 {
        let mut rates = [0.0; N];
        let (_, power) = self.branches(y, &mut rates);
        self.volume * power + self.model.dissipation_power(y[0], y[1])
    }
}

impl<const N: usize> OdeSystem<N> for Viscoelastic<N> {
    type Piece = Piece;

    #[inline]
    fn piece(&self, t: f64) -> Piece {
        self.model.drive().piece(t)
    }

    fn next_breakpoint(&self, t: f64) -> f64 {
        self.model.drive().next_breakpoint(t)
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64; N], piece: Piece) -> [f64; N] {
        self.rhs_forced(t, y, piece, self.forcing(t, piece))
    }

    #[inline(always)]
    fn forcing(&self, t: f64, piece: Piece) -> f64 {
        self.model.drive().shape_on(t, piece)
    }

    #[inline]
    fn rhs_forced(&self, _t: f64, y: &[f64; N], _piece: Piece, w: f64) -> [f64; N] {
        let mut dy = [0.0; N];
        let (force, power) = self.branches(y, &mut dy);
        dy[0] = y[1];
        dy[1] = self.model.acceleration_with(y[0], y[1], w, force);
        dy[N - 1] = self.volume * power + self.model.dissipation_power(y[0], y[1]);
        dy
    }

    fn check(&self, y: &[f64; N]) -> Option<FailureKind> {
        if y.iter().any(|x| !x.is_finite()) {
            Some(FailureKind::NonFinite)
        } else if y[0] <= 0.0 || y[2..N - 1].iter().any(|z| *z <= 0.0) {
            Some(FailureKind::Collapsed)
        } else if y[0] > DIVERGENCE_LAMBDA {
            Some(FailureKind::Diverged)
        } else {
            None
        }
    }

    fn underflow_reason(&self, y: &[f64; N]) -> FailureKind {
        if y[0] < COLLAPSE_LAMBDA {
            FailureKind::Collapsed
        } else {
            FailureKind::StepUnderflow
        }
    }
}

/// The Jacobian of the viscoelastic system, analytic. With xⱼ = λ/ζⱼ,
/// gⱼ = xW_j′(x) and gⱼ′ = W_j′ + xW_j″, the branch force F = Σgⱼ(xⱼ) enters λ̈ as
/// `extra` (∂λ̈/∂F = −Bλ²/D, see [`crate::physics::model`]'s *Linearisation*), ∂F/∂λ = Σgⱼ′/ζⱼ,
/// ∂F/∂ζⱼ = −gⱼ′xⱼ/ζⱼ, and ζ̇ⱼ = ζⱼgⱼ/(3ηⱼ) has ∂/∂λ = gⱼ′/(3ηⱼ),
/// ∂/∂ζⱼ = (gⱼ − xⱼgⱼ′)/(3ηⱼ). The dissipated energy 𝒟 feeds back into nothing: its
/// row and column are left out (its separation stays 0).
impl<const N: usize> Linearised<N> for Viscoelastic<N> {
    fn tangent(&self, t: f64, y: &[f64; N], piece: Piece, w: f64, v: &[f64; N]) -> [f64; N] {
        self.rhs_and_tangent(t, y, piece, w, v).1
    }

    fn rhs_and_tangent(
        &self,
        _t: f64,
        y: &[f64; N],
        _piece: Piece,
        w: f64,
        v: &[f64; N],
    ) -> ([f64; N], [f64; N]) {
        let mut dy = [0.0; N];
        let mut out = [0.0; N];
        let (mut force, mut power, mut dforce) = (0.0, 0.0, 0.0);
        for (j, b) in self.model.maxwell().iter().enumerate() {
            let zeta = y[2 + j];
            let x = y[0] / zeta;
            let (g, dg) = b.spring().thickness_force_times_stretch_and_slope(x);
            let inv_3eta = self.inv_3eta[j];
            force += g;
            power += g * g * inv_3eta;
            dy[2 + j] = zeta * g * inv_3eta;
            dforce += dg / zeta * v[0] - dg * x / zeta * v[2 + j];
            out[2 + j] = inv_3eta * (dg * v[0] + (g - x * dg) * v[2 + j]);
        }
        let [acc, dl, dv, dextra] = self.model.acceleration_linearised(
            y[0],
            y[1],
            w,
            force,
            self.model.law_force_and_slope(y[0]),
        );
        dy[0] = y[1];
        dy[1] = acc;
        dy[N - 1] = self.volume * power + self.model.dissipation_power(y[0], y[1]);
        out[0] = v[1];
        out[1] = dl * v[0] + dv * v[1] + dextra * dforce;
        (dy, out)
    }

    /// λ̇ weighed by 1/(2πfₙ); 𝒟 left out.
    fn separation_weights(&self) -> [f64; N] {
        let mut w = [1.0; N];
        w[1] = 1.0 / (2.0 * std::f64::consts::PI * self.model.natural_frequency_hz().max(1e-300));
        w[N - 1] = 0.0;
        w
    }
}
