//! General biaxial pre-stretch: the paper's Eq. (18) without the λ₁ = λ₂ constraint,
//! two degrees of freedom q = (λ₁, λ₂), λ₃ = 1/(λ₁λ₂), two dead loads.
//!
//! # Energies (one-eighth model, J)
//! With u̇ = (λ̇₁X, λ̇₂Y, λ̇₃Z) and λ̇₃ = −λ₃ s, s = λ̇₁/λ₁ + λ̇₂/λ₂,
//! T = ρH₀L₀⁴/6 · (λ̇₁² + λ̇₂² + Aλ₃² s²) = ½ q̇ᵀM q̇,  M = (ρH₀L₀⁴/3)(I + κ g gᵀ),
//! with A = H₀²/L₀², κ = Aλ₃², g = (1/λ₁, 1/λ₂);
//! U = H₀L₀² [W̃(λ₁, λ₂) − εE²λ₁²λ₂²/2 − q₁(λ₁ − 1) − q₂(λ₂ − 1)],
//! W̃(λ₁, λ₂) = W(λ₁, λ₂, 1/(λ₁λ₂)), q_i the nominal dead loads holding λ₀ₓ, λ₀ᵧ.
//!
//! # Equations of motion
//! Lagrange's equations reduce (the terms in ṡ and ġ cancel) to
//! M q̈ = (ρH₀L₀⁴/3) κ (s² + r) g − ∇U,  r = (λ̇₁/λ₁)² + (λ̇₂/λ₂)²,
//! and with (I + κggᵀ)⁻¹ = I − κggᵀ/(1 + κ|g|²):
//!
//! q̈ = (I − κggᵀ/(1 + κ|g|²)) [κ(s² + r) g − (3/(ρL₀²)) F],
//! F_i = ∂W̃/∂λ_i − εE² λ₃⁻²/λ_i − q_i.
//!
//! For λ₁ = λ₂ = λ^(−1/2) this is Eq. (19) (tested to solver accuracy). The dead
//! loads are q_i = ∂W̃/∂λ_i at (λ₀ₓ, λ₀ᵧ) (dead-load mode) or 0 (released); the
//! state starts at (λ₀ₓ, λ₀ᵧ, 0, 0).

use crate::base::error::{Error, Result};
use crate::numerics::lyapunov::Linearised;
use crate::numerics::solver::{FailureKind, OdeSystem};
use crate::physics::drive::{Drive, Piece};
use crate::physics::material::{ConstitutiveLaw, Hyperelastic, Material};
use crate::physics::model::{Geometry, Preload, COLLAPSE_LAMBDA, DIVERGENCE_LAMBDA};
use crate::physics::prestretch::validate_prestretch;

/// The two-degree-of-freedom model of a film pre-stretched by (λ₀ₓ, λ₀ᵧ).
#[derive(Debug, Clone, PartialEq)]
pub struct BiaxialModel {
    law: ConstitutiveLaw,
    density: f64,
    geometry: Geometry,
    prestretch: (f64, f64),
    prestress: (f64, f64),
    q: (f64, f64),
    preload: Preload,
    drive: Drive,
    a: f64,
    b_half: f64,
    field_coeff: f64,
}

impl BiaxialModel {
    /// Builds the model; λ₀ₓ, λ₀ᵧ ≥ 1. Maxwell branches are not supported here.
    pub fn new(
        material: &Material,
        geometry: Geometry,
        prestretch: (f64, f64),
        preload: Preload,
        drive: Drive,
    ) -> Result<Self> {
        validate_prestretch(prestretch.0)?;
        validate_prestretch(prestretch.1).map_err(|_| {
            Error::out_of_range("prestretch_y", prestretch.1, "must be a finite number >= 1")
        })?;
        if !material.maxwell().is_empty() {
            return Err(Error::invalid(
                "material",
                material.name(),
                "Maxwell branches are supported with equi-biaxial pre-stretch only",
            ));
        }
        let law = material.law().clone();
        let prestress = law.biaxial_nominal_stresses(prestretch.0, prestretch.1);
        let (l0, h0) = (geometry.half_length(), geometry.half_thickness());
        let e0 = drive.amplitude() / h0;
        Ok(BiaxialModel {
            density: material.density(),
            geometry,
            prestretch,
            prestress,
            q: match preload {
                Preload::DeadLoad => prestress,
                Preload::Released => (0.0, 0.0),
            },
            preload,
            drive,
            a: h0 * h0 / (l0 * l0),
            b_half: 3.0 / (material.density() * l0 * l0),
            field_coeff: material.permittivity() * e0 * e0,
            law,
        })
    }

    /// (λ₀ₓ, λ₀ᵧ).
    pub fn prestretch(&self) -> (f64, f64) {
        self.prestretch
    }
    /// Nominal pre-stresses (sₓ, sᵧ) of the pre-stretch, Pa.
    pub fn prestress(&self) -> (f64, f64) {
        self.prestress
    }
    /// Dead loads (q₁, q₂), Pa (0 when released).
    pub fn dead_loads(&self) -> (f64, f64) {
        self.q
    }
    /// The drive.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// y(0) = (λ₀ₓ, λ₀ᵧ, 0, 0).
    pub fn initial_state(&self) -> [f64; 4] {
        [self.prestretch.0, self.prestretch.1, 0.0, 0.0]
    }

    /// Thickness stretch λ₃ = 1/(λ₁λ₂) and its rate λ̇₃ = −λ₃ s.
    pub fn thickness(y: &[f64; 4]) -> (f64, f64) {
        let l3 = 1.0 / (y[0] * y[1]);
        (l3, -l3 * (y[2] / y[0] + y[3] / y[1]))
    }

    /// F of the equations of motion (Pa) for a normalised drive value w.
    #[inline]
    fn force(&self, l1: f64, l2: f64, w: f64) -> (f64, f64) {
        let (s1, s2) = self.law.biaxial_nominal_stresses(l1, l2);
        let e = self.field_coeff * w * w * l1 * l2;
        (s1 - e * l2 - self.q.0, s2 - e * l1 - self.q.1)
    }

    /// Kinetic energy, J (one-eighth model).
    pub fn kinetic_energy(&self, y: &[f64; 4]) -> f64 {
        let (l0, h0) = (self.geometry.half_length(), self.geometry.half_thickness());
        let l3 = 1.0 / (y[0] * y[1]);
        let s = y[2] / y[0] + y[3] / y[1];
        self.density * h0 * l0.powi(4) / 6.0
            * (y[2] * y[2] + y[3] * y[3] + self.a * l3 * l3 * s * s)
    }

    /// Potential energy for a normalised drive value w, J (one-eighth model).
    pub fn potential_energy(&self, y: &[f64; 4], w: f64) -> f64 {
        let (l0, h0) = (self.geometry.half_length(), self.geometry.half_thickness());
        let (l1, l2) = (y[0], y[1]);
        let wel = self.law.strain_energy(l1, l2, 1.0 / (l1 * l2));
        let electric = 0.5 * self.field_coeff * w * w * (l1 * l2).powi(2);
        let load = self.q.0 * (l1 - 1.0) + self.q.1 * (l2 - 1.0);
        h0 * l0 * l0 * (wel - electric - load)
    }

    /// T + U, J.
    pub fn total_energy(&self, y: &[f64; 4], w: f64) -> f64 {
        self.kinetic_energy(y) + self.potential_energy(y, w)
    }

    /// The lowest linearised natural frequency about the zero-voltage rest state
    /// (generalised 2 × 2 eigenproblem K v = ω²M v, K by central differences of F), Hz.
    pub fn natural_frequency_hz(&self) -> f64 {
        let rest = match self.preload {
            Preload::Released => (1.0, 1.0),
            Preload::DeadLoad => self.prestretch,
        };
        let h = 1e-6;
        let d = |i: usize| {
            let mut p = [rest.0, rest.1];
            let mut m = p;
            p[i] += h;
            m[i] -= h;
            let (fp, fm) = (self.force(p[0], p[1], 0.0), self.force(m[0], m[1], 0.0));
            ((fp.0 - fm.0) / (2.0 * h), (fp.1 - fm.1) / (2.0 * h))
        };
        // K/(H₀L₀²) = ∂F/∂q, symmetrised (it is a Hessian up to differencing error).
        let (c0, c1) = (d(0), d(1));
        let (k00, k01, k11) = (c0.0, 0.5 * (c1.0 + c0.1), c1.1);
        // M/(H₀L₀²) = (ρL₀²/3)(I + κggᵀ).
        let l3 = 1.0 / (rest.0 * rest.1);
        let kappa = self.a * l3 * l3;
        let g = [1.0 / rest.0, 1.0 / rest.1];
        let c = 1.0 / self.b_half;
        let m = [
            [c * (1.0 + kappa * g[0] * g[0]), c * kappa * g[0] * g[1]],
            [c * kappa * g[0] * g[1], c * (1.0 + kappa * g[1] * g[1])],
        ];
        // det(K − xM) = 0: (m00 m11 − m01²)x² − (k00 m11 + k11 m00 − 2k01 m01)x + det K = 0.
        let qa = m[0][0] * m[1][1] - m[0][1] * m[0][1];
        let qb = -(k00 * m[1][1] + k11 * m[0][0] - 2.0 * k01 * m[0][1]);
        let qc = k00 * k11 - k01 * k01;
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        let x = (-qb - disc) / (2.0 * qa);
        x.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    }
}

impl OdeSystem<4> for BiaxialModel {
    type Piece = Piece;

    #[inline]
    fn piece(&self, t: f64) -> Piece {
        self.drive.piece(t)
    }

    fn next_breakpoint(&self, t: f64) -> f64 {
        self.drive.next_breakpoint(t)
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 4], piece: Piece) -> [f64; 4] {
        self.rhs_forced(t, y, piece, self.forcing(t, piece))
    }

    #[inline(always)]
    fn forcing(&self, t: f64, piece: Piece) -> f64 {
        self.drive.shape_on(t, piece)
    }

    #[inline]
    fn rhs_forced(&self, _t: f64, y: &[f64; 4], _piece: Piece, w: f64) -> [f64; 4] {
        let (l1, l2, v1, v2) = (y[0], y[1], y[2], y[3]);
        let l3 = 1.0 / (l1 * l2);
        let kappa = self.a * l3 * l3;
        let g = (1.0 / l1, 1.0 / l2);
        let (u1, u2) = (v1 * g.0, v2 * g.1);
        let s = u1 + u2;
        let r = u1 * u1 + u2 * u2;
        let f = self.force(l1, l2, w);
        let rhs0 = kappa * (s * s + r) * g.0 - self.b_half * f.0;
        let rhs1 = kappa * (s * s + r) * g.1 - self.b_half * f.1;
        let proj = kappa * (g.0 * rhs0 + g.1 * rhs1) / (1.0 + kappa * (g.0 * g.0 + g.1 * g.1));
        [v1, v2, rhs0 - proj * g.0, rhs1 - proj * g.1]
    }

    fn check(&self, y: &[f64; 4]) -> Option<FailureKind> {
        if y.iter().any(|x| !x.is_finite()) {
            Some(FailureKind::NonFinite)
        } else if y[0] <= 0.0 || y[1] <= 0.0 {
            Some(FailureKind::Collapsed)
        } else if 1.0 / (y[0] * y[1]) > DIVERGENCE_LAMBDA {
            Some(FailureKind::Diverged)
        } else {
            None
        }
    }

    /// The thickness stretch λ₃ = 1/(λ₁λ₂): the indicators' quantity.
    #[inline]
    fn observed(&self, y: &[f64; 4]) -> f64 {
        1.0 / (y[0] * y[1])
    }

    /// λ̇₃ = −λ₃ (λ̇₁/λ₁ + λ̇₂/λ₂), from the state's velocities (y′₀ = y₂, y′₁ = y₃).
    #[inline]
    fn observed_rate(&self, y: &[f64; 4], dy: &[f64; 4]) -> f64 {
        -(dy[0] / y[0] + dy[1] / y[1]) / (y[0] * y[1])
    }

    fn underflow_reason(&self, y: &[f64; 4]) -> FailureKind {
        if 1.0 / (y[0] * y[1]) < COLLAPSE_LAMBDA {
            FailureKind::Collapsed
        } else {
            FailureKind::StepUnderflow
        }
    }
}

/// The two-degree-of-freedom model's separation uses the default central-difference
/// Jacobian ([`crate::numerics::lyapunov::finite_difference_tangent`]).
impl Linearised<4> for BiaxialModel {
    /// Rates weighed by 1/(2πfₙ) of the lower mode.
    fn separation_weights(&self) -> [f64; 4] {
        let w = 1.0 / (2.0 * std::f64::consts::PI * self.natural_frequency_hz().max(1e-300));
        [1.0, 1.0, w, w]
    }
}
