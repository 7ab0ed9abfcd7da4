//! The lumped-parameter dynamic model of an equi-biaxially pre-stretched DEA
//! (the paper's Eq. 19, re-derived).
//!
//! # Kinematics
//! The one-eighth model is the block 0 ≤ X ≤ L₀, 0 ≤ Y ≤ L₀, 0 ≤ Z ≤ H₀ of a film
//! 2L₀ × 2L₀ × 2H₀ (L₀, H₀ are the *half*-length and *half*-thickness). The single
//! degree of freedom is the thickness stretch λ = λ₃ relative to the undeformed
//! reference; incompressibility and equi-biaxiality give λ₁ = λ₂ = λ^(−1/2).
//!
//! # Energies (one-eighth model, J)
//! With the homogeneous velocity field u̇ = (λ̇₁X, λ̇₂Y, λ̇₃Z),
//! T = ρ/6 · H₀L₀⁴(λ̇₁² + λ̇₂²) + ρ/6 · H₀³L₀² λ̇₃² = ½ M(λ) λ̇²,
//! M(λ) = ρH₀L₀⁴ (1 + 2Aλ³) / (6λ³),  A = H₀²/L₀².
//!
//! U(λ, t) = H₀L₀² [ W(λ) − ε E(t)² / (2λ²) − 2q (λ^(−1/2) − 1) ],
//! where W is the strain energy on the equi-biaxial path, E(t) = V₀w(t)/H₀ the nominal
//! field (the electrical term is the free energy of a voltage-controlled capacitor,
//! battery included), and the last term the potential of the two dead loads q
//! (nominal stress) that hold the pre-stretch, doing work on the in-plane
//! displacements L₀(λ₁ − 1), L₀(λ₂ − 1).
//!
//! # Equation of motion
//! Lagrange's equation d/dt(∂T/∂λ̇) − ∂T/∂λ + ∂U/∂λ = 0 gives M λ̈ + ½M′λ̇² + U′ = 0,
//! with M′ = −ρH₀L₀⁴/(2λ⁴) and U′ = H₀L₀² [W′(λ) + εE²/λ³ + q λ^(−3/2)]. Dividing by M:
//!
//! λ̈ = (3/2)·λ̇² / (λ(1 + 2Aλ³)) − Bλ³/(1 + 2Aλ³) · [W′(λ) + εE(t)²/λ³ + q λ^(−3/2)],
//! B = 6/(ρL₀²),
//!
//! which is the paper's Eq. (19) for the Ogden W′(λ) = Σ μᵢ(λ^(αᵢ−1) − λ^(−(αᵢ+2)/2)).
//! The state is y = (λ, v = λ̇), y(0) = (λₚ^(−2), 0).
//!
//! # Preload modes
//! - [`Preload::DeadLoad`] (default; the paper's Section 2.1): q = s(λₚ), the
//!   pre-stress of [`crate::physics::prestretch`]. With no voltage, y(0) is an equilibrium.
//! - [`Preload::Released`]: q = 0 from the same pre-stretched initial state, i.e. the
//!   film is let go at t = 0. This is what the paper's published figures show.
//!
//! The total energy H = T + U is conserved when E is constant (tested).
//!
//! # Interpolated right-hand side
//! Grouped by what they depend on, λ̈ = P(λ) + R·S(λ)·w² + K(λ)·λ̇² − cλ̇ with
//! P = −B(λ²g + qλ^(3/2))·S, S = 1/(1 + 2Aλ³), K = (3/2)·S/λ and R = −BF. The dynamic
//! runs ([`DeaModel::tabulated`]) interpolate P, S and K once per case with
//! [`crate::numerics::interpolant::PiecewiseChebyshev`], to within 24 units in the last place of
//! the terms' size (tested); statics and energies use the formulas above as written.
//!
//! # Linearisation
//! The Lyapunov analysis ([`crate::numerics::lyapunov`]) needs J = ∂(λ̇, λ̈)/∂(λ, λ̇) =
//! [[0, 1], [∂λ̈/∂λ, ∂λ̈/∂λ̇]]. With λ̈ = 𝒩/D − cλ̇, 𝒩 = (3/2)λ̇²/λ − B(λ²g + Fw² +
//! qλ^(3/2)), g = λW′, F = εV₀²/H₀², D = 1 + 2Aλ³:
//!
//! ∂λ̈/∂λ = 𝒩_λ/D − 6Aλ²𝒩/D²,  𝒩_λ = −(3/2)λ̇²/λ² − B(2λg + λ²g′ + (3/2)qλ^(1/2)),
//! g′ = W′ + λW″,  ∂λ̈/∂λ̇ = 3λ̇/(λD) − c,
//!
//! tested against central differences for every preset.
//!
//! # A load on the edges (optional, [`Load`])
//! Each of the film's four edges carries the same lumped load: a mass m moving with
//! it, a linear spring k resisting its displacement u = L₀(λ₁ − λₚ), λ₁ = λ^(−1/2),
//! from the pre-stretched state, and a constant outward force F (on top of the dead
//! loads, from t = 0). The one-eighth block's faces X = L₀ and Y = L₀ are each a
//! quarter of an edge (half its length, half its thickness), so each carries a
//! quarter of an edge's load, and the block's Lagrangian gains
//!
//! T_L = 2·½·(m/4)·(L₀λ̇₁)² = (mL₀²/16)·λ⁻³λ̇²,  V_L = ¼kL₀²(λ₁ − λₚ)² − ½FL₀(λ₁ − λₚ)
//!
//! (λ̇₁ = −½λ^(−3/2)λ̇; one eighth of the whole film's 4·½mu̇², 4·½ku² and −4Fu). With
//! the film's mass m_f = 8ρL₀²H₀, μ = 6m/m_f, k_n = k/(4H₀) and f_n = F/(4L₀H₀) (the
//! load as nominal stresses on the reference edge area 2L₀·2H₀):
//!
//! M(λ) = ρH₀L₀⁴(1 + μ + 2Aλ³)/(6λ³),
//! U_L = H₀L₀²[k_n(λ₁ − λₚ)² − 2f_n(λ₁ − λₚ)],
//! ∂U_L/∂λ = H₀L₀²·(f_n − k_n(λ₁ − λₚ))·λ^(−3/2),
//!
//! so the load is a dead load q_eff(λ) = q + f_n − k_n(λ₁ − λₚ) plus the mass ratio
//! μ, and Lagrange's equation gives
//!
//! λ̈ = (3/2)(1 + μ)λ̇²/(λ(1 + μ + 2Aλ³)) − B/(1 + μ + 2Aλ³)·[λ²g + Fw² + q′λ^(3/2) − k_nλ],
//! q′ = q + f_n + k_nλₚ,
//!
//! (q_eff·λ^(3/2) = q′λ^(3/2) − k_nλ). With no load μ = k_n = f_n = 0 and every
//! term is Eq. (19)'s, bit for bit (tested). The linearised stiffness gains
//! d/dλ[q_eff λ^(−3/2)] = −(3/2)q′λ^(−5/2) + 2k_nλ⁻³ and the mass 1 + μ, so
//! ω² = Bλ³/(1 + μ + 2Aλ³)·(W″ − (3/2)q′λ^(−5/2) + 2k_nλ⁻³). Per edge, in the edge
//! coordinate u, the film's and the load's effective mass and stiffness are
//! m_eff = (m_f/6)(1 + 2Aλ³) + m and k_eff = 8H₀λ³·(W″ − (3/2)q′λ^(−5/2) + 2k_nλ⁻³)
//! (at the pre-stretched state a spring adds exactly k), with ω² = k_eff/m_eff. The
//! mass keeps the acceleration velocity-free in the coordinate of constant mass (with
//! A/(1 + μ) for A, [`crate::physics::constant_mass`]), so DPRKN12 integrates loaded films too.
//! Statics (pull-in voltages, the free stroke) are the unloaded film's under its dead
//! load; a spring stiffens the film, so they are conservative for it.
//!
//! # Viscous damping (optional)
//! A linear viscous force −c·M(λ)·λ̇ with c = 2ζωₙ, ζ the damping ratio relative to
//! the linearised natural frequency ωₙ about the zero-voltage rest state, adds −cλ̇ to
//! λ̈ and dissipates power P = c·M(λ)·λ̇² ≥ 0, so that under a constant field
//! T + U + ∫P dt is conserved (tested). ζ = 0 (the paper's undamped model) by default;
//! the rate c may also be set directly ([`DeaModel::with_damping_rate`]).

use crate::base::error::{require_positive, Error, Result};
use crate::base::math;
use crate::numerics::interpolant::PiecewiseChebyshev;
use crate::numerics::lyapunov::Linearised;
use crate::numerics::solver::{FailureKind, OdeSystem};
use crate::physics::drive::{Drive, Piece};
use crate::physics::material::{ConstitutiveLaw, Dielectric, Hyperelastic, Material, Permittivity};
use crate::physics::prestretch::{nominal_prestress, thickness_stretch, validate_prestretch};
use std::fmt;
use std::str::FromStr;

/// How many one-eighth blocks make the whole film: its volume, mass, energies and
/// work are this many times the one-eighth model's (the model's own energies,
/// [`DeaModel::total_energy`] and the like, are one block's; what a run reports,
/// [`crate::run::simulate::Simulation`], is the whole film's).
pub const BLOCKS_IN_FILM: f64 = 8.0;

/// Thickness stretch above which a run is declared `diverged` (the in-plane
/// stretch would be below 0.03).
pub const DIVERGENCE_LAMBDA: f64 = 1.0e3;

/// Thickness stretch below which a step-size underflow is reported as a collapse:
/// the film has thinned to under 5 % of its thickness and is falling through zero
/// (the inertia term (3/2)λ̇²/λ is singular there). A film that starts below 0.1
/// uses half its starting λ instead.
pub const COLLAPSE_LAMBDA: f64 = 0.05;

/// Film geometry: half-length L₀ and half-thickness H₀ of the 2L₀ × 2L₀ × 2H₀ film, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    half_length: f64,
    half_thickness: f64,
}

impl Geometry {
    /// Validates L₀ > 0 and H₀ > 0 (m).
    pub fn new(half_length: f64, half_thickness: f64) -> Result<Self> {
        require_positive("length", half_length)?;
        require_positive("thickness", half_thickness)?;
        Ok(Geometry {
            half_length,
            half_thickness,
        })
    }
    /// L₀, m.
    pub fn half_length(&self) -> f64 {
        self.half_length
    }
    /// H₀, m.
    pub fn half_thickness(&self) -> f64 {
        self.half_thickness
    }
}

/// How the pre-stretch is held during the dynamic run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Preload {
    /// Constant dead loads q = s(λₚ) keep acting (the paper's equations).
    #[default]
    DeadLoad,
    /// The loads are removed at t = 0 (q = 0); the paper's published behaviour.
    Released,
}

impl Preload {
    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Preload::DeadLoad => "dead-load",
            Preload::Released => "released",
        }
    }
}

impl fmt::Display for Preload {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Preload {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().replace('_', "-").as_str() {
            "dead-load" | "deadload" => Ok(Preload::DeadLoad),
            "released" | "release" => Ok(Preload::Released),
            _ => Err(Error::invalid(
                "preload",
                s,
                "expected dead-load or released",
            )),
        }
    }
}

/// The DEA model: material, geometry, pre-stretch, preload and drive, with the
/// coefficients of Eq. (19) precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct DeaModel {
    law: ConstitutiveLaw,
    density: f64,
    dielectric: Dielectric,
    geometry: Geometry,
    prestretch: f64,
    preload: Preload,
    drive: Drive,
    prestress: f64,
    a: f64,
    b: f64,
    q: f64,
    field_coeff: f64,
    damping_rate: f64,
    maxwell: Vec<crate::physics::material::MaxwellBranch>,
    table: Option<ForceTable>,
    /// The load on the edges ([`Load`]) in the model's terms.
    load: LoadTerms,
}

/// A lumped load on the film's four edges, alike in both in-plane directions (an
/// equi-biaxial frame), each edge carrying the same: a mass moving with the edge, a
/// linear spring resisting its displacement u = L₀(λ^(−1/2) − λₚ) from the
/// pre-stretched state, and a constant outward force on top of the dead load (module
/// documentation, *A load on the edges*). Whole-film SI values, per edge.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// Mass moving with each edge, kg (≥ 0).
    pub mass: f64,
    /// Stiffness of each edge's spring, N/m (≥ 0).
    pub stiffness: f64,
    /// Constant outward force on each edge, N (from t = 0; negative pushes inwards).
    pub force: f64,
}

impl Load {
    /// Whether there is no load at all.
    pub fn is_none(&self) -> bool {
        self.mass == 0.0 && self.stiffness == 0.0 && self.force == 0.0
    }
}

/// A [`Load`] in the one-eighth model's terms: the mass ratio μ = 6m/m_f (m_f the
/// film's mass, 8ρL₀²H₀), the spring as a nominal stress per in-plane stretch
/// k_n = k/(4H₀) and the force as a nominal stress f_n = F/(4L₀H₀) (the reference
/// edge area is 2L₀·2H₀), with q′ = q + f_n + k_n·λₚ, the constant of the load term
/// q′λ^(3/2) − k_n·λ of λ̈.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct LoadTerms {
    mu: f64,
    spring: f64,
    force: f64,
    q_total: f64,
}

/// Eq. (19) as λ̈ = P(λ) + R·S(λ)·w² + K(λ)·λ̇² − cλ̇ with P, S, K interpolated
/// ([`DeaModel::tabulated`]); R = −BF is a constant, so the table does not depend on
/// the drive.
#[derive(Clone, PartialEq)]
struct ForceTable(std::sync::Arc<PiecewiseChebyshev<3>>);

impl fmt::Debug for ForceTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ForceTable({:.3} covered)", self.0.coverage())
    }
}

impl DeaModel {
    /// Builds the model; checks λₚ ≥ 1.
    pub fn new(
        material: &Material,
        geometry: Geometry,
        prestretch: f64,
        preload: Preload,
        drive: Drive,
    ) -> Result<Self> {
        validate_prestretch(prestretch)?;
        let prestress = nominal_prestress(material, prestretch)?;
        let (l0, h0) = (geometry.half_length, geometry.half_thickness);
        let eps = material.permittivity();
        let e0 = drive.amplitude() / h0;
        Ok(DeaModel {
            law: material.law().clone(),
            density: material.density(),
            dielectric: material.dielectric(),
            geometry,
            prestretch,
            preload,
            drive,
            prestress,
            a: h0 * h0 / (l0 * l0),
            b: 6.0 / (material.density() * l0 * l0),
            q: match preload {
                Preload::DeadLoad => prestress,
                Preload::Released => 0.0,
            },
            field_coeff: eps * e0 * e0,
            damping_rate: 0.0,
            maxwell: material.maxwell().to_vec(),
            table: None,
            load: LoadTerms {
                q_total: match preload {
                    Preload::DeadLoad => prestress,
                    Preload::Released => 0.0,
                },
                ..LoadTerms::default()
            },
        })
    }

    /// The same model with a load on its edges ([`Load`]); give it before damping (a
    /// damping ratio refers to the loaded natural frequency) and before
    /// [`DeaModel::tabulated`]. No load leaves every term's bits as they were.
    pub fn with_load(mut self, load: Load) -> Result<Self> {
        for (name, x) in [("load_mass", load.mass), ("load_stiffness", load.stiffness)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(Error::out_of_range(name, x, "must be a finite number >= 0"));
            }
        }
        if !load.force.is_finite() {
            return Err(Error::out_of_range(
                "load_force",
                load.force,
                "must be finite",
            ));
        }
        let (l0, h0) = (self.geometry.half_length, self.geometry.half_thickness);
        let film_mass = 8.0 * self.density * l0 * l0 * h0;
        let spring = load.stiffness / (4.0 * h0);
        let force = load.force / (4.0 * l0 * h0);
        self.load = LoadTerms {
            mu: 6.0 * load.mass / film_mass,
            spring,
            force,
            q_total: self.q + force + spring * self.prestretch,
        };
        Ok(self)
    }

    /// Whether the model carries a load on its edges.
    pub fn is_loaded(&self) -> bool {
        self.load
            != LoadTerms {
                q_total: self.q,
                ..LoadTerms::default()
            }
    }

    /// The load's mass ratio μ = 6m/m_f (0 without a load mass).
    pub fn load_mass_ratio(&self) -> f64 {
        self.load.mu
    }

    /// The constant of M(λ)'s λ-independent part per unit of its λ⁻³ part,
    /// A/(1 + μ): the A of the coordinate of constant mass
    /// ([`crate::physics::constant_mass`]), A itself without a load mass.
    pub fn mass_coefficient_a(&self) -> f64 {
        if self.load.mu == 0.0 {
            self.a
        } else {
            self.a / (1.0 + self.load.mu)
        }
    }

    /// The load's generalised force q′λ^(3/2) − k_n·λ (Pa), the dead load's
    /// qλ^(3/2) without a load.
    #[inline(always)]
    fn load_term(&self, l: f64) -> f64 {
        self.load.q_total * l * l.sqrt() - self.load.spring * l
    }

    /// The edge displacement u = L₀(λ^(−1/2) − λₚ) of the thickness stretch λ, m.
    pub fn edge_displacement(&self, lambda: f64) -> f64 {
        self.geometry.half_length * (1.0 / lambda.sqrt() - self.prestretch)
    }

    /// The effective mass per edge in the edge coordinate u at λ (whole film, kg):
    /// the film's m_f/6·(1 + 2Aλ³) plus the load's mass, so that the whole film's
    /// kinetic energy is 4·½m_eff·u̇².
    pub fn effective_mass_kg(&self, lambda: f64) -> f64 {
        let (l0, h0) = (self.geometry.half_length, self.geometry.half_thickness);
        let l3 = lambda.powi(3);
        4.0 / 3.0 * self.density * h0 * l0 * l0 * (1.0 + self.load.mu + 2.0 * self.a * l3)
    }

    /// The effective stiffness per edge in the edge coordinate u at λ (whole film,
    /// N/m): 4·½k_eff·δu² is the whole film's potential energy to second order
    /// (zero voltage), so that fₙ = √(k_eff/m_eff)/2π ([`DeaModel::local_frequency_hz`]).
    pub fn effective_stiffness_n_per_m(&self, lambda: f64) -> f64 {
        let h0 = self.geometry.half_thickness;
        8.0 * h0 * lambda.powi(3) * self.stiffness_term(lambda)
    }

    /// d/dλ of W′(λ) + q_eff(λ)λ^(−3/2) at zero field, Pa: the stiffness of
    /// [`DeaModel::local_frequency_hz`], W″ − (3/2)q′λ^(−5/2) + 2k_n·λ⁻³.
    fn stiffness_term(&self, l: f64) -> f64 {
        let k = self.law.thickness_stiffness(l) - 1.5 * self.load.q_total * math::pow(l, -2.5);
        if self.load.spring == 0.0 {
            k
        } else {
            k + 2.0 * self.load.spring / (l * l * l)
        }
    }

    /// The same model with Eq. (19)'s functions of λ interpolated piecewise for its
    /// integration (module docs, *Interpolated right-hand side*): P(λ) =
    /// −B(λ²g(λ) + qλ^(3/2))/(1 + 2Aλ³), S(λ) = 1/(1 + 2Aλ³) and K(λ) =
    /// (3/2)S(λ)/λ, so that λ̈ = P + (−BF)·S·w² + K·λ̇² − cλ̇ costs no logarithm,
    /// exponential, square root or division. Where a piece cannot reach rounding, and
    /// outside [[`crate::numerics::interpolant::LOWEST`], [`crate::numerics::interpolant::HIGHEST`]), the
    /// exact formula is used.
    pub fn tabulated(mut self) -> Self {
        let table = PiecewiseChebyshev::new(|l| self.force_terms(l));
        self.table = Some(ForceTable(std::sync::Arc::new(table)));
        self
    }

    /// P(λ), S(λ) (with the force permittivity's factor, 1 for a constant ε) and K(λ)
    /// of the interpolated right-hand side ([`DeaModel::tabulated`]), with the size of
    /// the terms each is a sum of (the law's terms cancel in g near λ = 1).
    pub(crate) fn force_terms(&self, l: f64) -> ([f64; 3], [f64; 3]) {
        let s = 1.0 / (1.0 + self.load.mu + 2.0 * self.a * l * l * l);
        let field = s * self.dielectric.force_factor(l);
        let elastic = l * l * self.law.thickness_force_times_stretch(l);
        let load = self.load_term(l);
        let k = 1.5 * (1.0 + self.load.mu) * s / l;
        let terms = l * l * self.law.shear_modulus() * (l * l + 1.0 / l);
        (
            [-self.b * (elastic + load) * s, field, k],
            [self.b * s * (elastic.abs() + terms + load.abs()), field, k],
        )
    }

    /// R = −B·F, the constant of the field's term R·S(λ)·w² of λ̈.
    pub(crate) fn field_constant(&self) -> f64 {
        -self.b * self.field_coeff
    }

    /// Whether the integration uses the interpolated right-hand side
    /// ([`DeaModel::tabulated`]).
    pub fn is_tabulated(&self) -> bool {
        self.table.is_some()
    }

    /// The same model with viscous damping of ratio ζ ≥ 0 relative to the linearised
    /// natural frequency about the rest state (c = 2ζωₙ).
    pub fn with_damping_ratio(mut self, zeta: f64) -> Result<Self> {
        if !(zeta.is_finite() && zeta >= 0.0) {
            return Err(Error::out_of_range(
                "damping_ratio",
                zeta,
                "must be a finite number >= 0",
            ));
        }
        self.damping_rate = 2.0 * zeta * 2.0 * std::f64::consts::PI * self.natural_frequency_hz();
        Ok(self)
    }

    /// The same model with viscous damping of rate (coefficient) c ≥ 0, 1/s: the force
    /// −c·M(λ)·λ̇, i.e. −cλ̇ added to λ̈ (c = 2ζωₙ for a damping ratio ζ).
    pub fn with_damping_rate(mut self, c: f64) -> Result<Self> {
        if !(c.is_finite() && c >= 0.0) {
            return Err(Error::out_of_range(
                "damping_coefficient",
                c,
                "must be a finite number >= 0 (1/s)",
            ));
        }
        self.damping_rate = c;
        Ok(self)
    }

    /// The damping rate c = 2ζωₙ, 1/s (0 when undamped).
    pub fn damping_rate(&self) -> f64 {
        self.damping_rate
    }

    /// Power dissipated by the viscous damping, c·M(λ)·λ̇², W (one-eighth model).
    pub fn dissipation_power(&self, lambda: f64, v: f64) -> f64 {
        2.0 * self.damping_rate * self.kinetic_energy(lambda, v)
    }

    /// The permittivity ε of the material, F/m.
    pub fn permittivity(&self) -> f64 {
        self.dielectric.reference()
    }

    /// The permittivity as a function of λ ([`Dielectric`]: constant unless the
    /// material has a `permittivity_exponent`).
    pub fn dielectric(&self) -> Dielectric {
        self.dielectric
    }

    /// The drive.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }
    /// The geometry.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }
    /// The preload mode.
    pub fn preload(&self) -> Preload {
        self.preload
    }
    /// The pre-stretch λₚ.
    pub fn prestretch(&self) -> f64 {
        self.prestretch
    }
    /// s(λₚ), Pa: the nominal pre-stress of the pre-stretch (whatever the preload mode).
    pub fn prestress(&self) -> f64 {
        self.prestress
    }
    /// The dead load q of Eq. (19), Pa: s(λₚ) under dead load, 0 when released.
    pub fn dead_load(&self) -> f64 {
        self.q
    }
    /// A = H₀²/L₀².
    pub fn coefficient_a(&self) -> f64 {
        self.a
    }
    /// B = 6/(ρL₀²), m²/kg·… (1/(Pa·s²)).
    pub fn coefficient_b(&self) -> f64 {
        self.b
    }

    /// The initial state (λₚ^(−2), 0).
    pub fn initial_state(&self) -> [f64; 2] {
        [thickness_stretch(self.prestretch), 0.0]
    }

    /// The Maxwell branches of the material (empty: elastic; see [`crate::physics::viscoelastic`]).
    pub fn maxwell(&self) -> &[crate::physics::material::MaxwellBranch] {
        &self.maxwell
    }

    /// λ̈ from Eq. (19) for a normalised drive value w.
    #[inline(always)]
    pub fn acceleration_at(&self, lambda: f64, v: f64, w: f64) -> f64 {
        self.acceleration_with(lambda, v, w, 0.0)
    }

    /// λ̈ with an extra generalised elastic force: `extra` = λ·ΣW_j′ terms of the
    /// Maxwell springs, in the form λ·dW/dλ (Pa), added to the equilibrium law's.
    #[inline(always)]
    pub(crate) fn acceleration_with(&self, lambda: f64, v: f64, w: f64, extra: f64) -> f64 {
        // Written so that the divisions run in parallel with ln/exp of the
        // constitutive law instead of after them: λ³W′ = λ²·(λW′).
        let l = lambda;
        let l2 = l * l;
        let inv_den = 1.0 / (1.0 + self.load.mu + 2.0 * self.a * l2 * l);
        let inertia = 1.5 * (1.0 + self.load.mu) * v * v / l;
        let load = self.load_term(l);
        let elastic = l2 * (self.law.thickness_force_times_stretch(l) + extra);
        let field = self.field_coeff * self.dielectric.force_factor(l) * w * w;
        (inertia - self.b * (elastic + field + load)) * inv_den - self.damping_rate * v
    }

    /// λ̈ of [`DeaModel::acceleration_with`] and its partial derivatives
    /// (λ̈, ∂λ̈/∂λ, ∂λ̈/∂λ̇, ∂λ̈/∂extra) at fixed w and `extra`, given the law's
    /// `(g, g′)` at λ ([`Hyperelastic::thickness_force_times_stretch_and_slope`]).
    /// With λ̈ = 𝒩/D − cλ̇, 𝒩 = (3/2)λ̇²/λ − B(λ²(g + extra) + Fw² + qλ^(3/2)),
    /// g = λW′, D = 1 + 2Aλ³:
    /// ∂λ̈/∂λ = 𝒩_λ/D − 6Aλ²𝒩/D², 𝒩_λ = −(3/2)λ̇²/λ² − B(2λ(g + extra) + λ²g′ +
    /// (3/2)qλ^(1/2)); ∂λ̈/∂λ̇ = 3λ̇/(λD) − c; ∂λ̈/∂extra = −Bλ²/D.
    pub(crate) fn acceleration_linearised(
        &self,
        lambda: f64,
        v: f64,
        w: f64,
        extra: f64,
        (g_law, dg): (f64, f64),
    ) -> [f64; 4] {
        let l = lambda;
        let l2 = l * l;
        let den = 1.0 + self.load.mu + 2.0 * self.a * l2 * l;
        let g = g_law + extra;
        let root = l.sqrt();
        let field = self.field_coeff * self.dielectric.force_factor(l) * w * w;
        let dfield = self.field_coeff * self.dielectric.force_factor_slope(l) * w * w;
        let inertia = 1.5 * (1.0 + self.load.mu);
        let (q, spring) = (self.load.q_total, self.load.spring);
        let num = inertia * v * v / l - self.b * (l2 * g + field + (q * l * root - spring * l));
        let dnum = -inertia * v * v / l2
            - self.b * (2.0 * l * g + l2 * dg + (1.5 * q * root - spring))
            - self.b * dfield;
        [
            num / den - self.damping_rate * v,
            dnum / den - 6.0 * self.a * l2 * num / (den * den),
            2.0 * inertia * v / (l * den) - self.damping_rate,
            -self.b * l2 / den,
        ]
    }

    /// The constitutive law's (g, g′) at λ.
    #[inline]
    pub(crate) fn law_force_and_slope(&self, lambda: f64) -> (f64, f64) {
        self.law.thickness_force_times_stretch_and_slope(lambda)
    }

    /// λ̈ at time t.
    pub fn acceleration(&self, t: f64, lambda: f64, v: f64) -> f64 {
        self.acceleration_at(lambda, v, self.drive.shape(t))
    }

    /// Kinetic energy T = ½M(λ)λ̇² of the one-eighth model, J.
    pub fn kinetic_energy(&self, lambda: f64, v: f64) -> f64 {
        let (l0, h0) = (self.geometry.half_length, self.geometry.half_thickness);
        let l3 = lambda.powi(3);
        self.density * h0 * l0.powi(4) * (1.0 + self.load.mu + 2.0 * self.a * l3) / (12.0 * l3)
            * v
            * v
    }

    /// Potential energy U(λ) of the one-eighth model for a normalised drive value w,
    /// J: strain energy, electrical free energy (voltage-controlled) and the
    /// potential of the dead loads.
    pub fn potential_energy(&self, lambda: f64, w: f64) -> f64 {
        let (l0, h0) = (self.geometry.half_length, self.geometry.half_thickness);
        let w_el = self.law.thickness_energy(lambda);
        let electric = 0.5 * self.field_coeff * self.dielectric.energy_factor(lambda) * w * w
            / (lambda * lambda);
        let load = 2.0 * self.q * (1.0 / lambda.sqrt() - 1.0);
        let mut u = h0 * l0 * l0 * (w_el - electric - load);
        if self.is_loaded() {
            // The spring's energy k_n(λ₁ − λₚ)² and the load force's potential
            // −2f_n(λ₁ − λₚ), per H₀L₀² (module documentation).
            let du = 1.0 / lambda.sqrt() - self.prestretch;
            u += h0 * l0 * l0 * (self.load.spring * du * du - 2.0 * self.load.force * du);
        }
        u
    }

    /// Total energy T + U, J.
    pub fn total_energy(&self, lambda: f64, v: f64, w: f64) -> f64 {
        self.kinetic_energy(lambda, v) + self.potential_energy(lambda, w)
    }

    /// The zero-voltage equilibrium: λₚ^(−2) under dead load, 1 when released.
    pub fn rest_stretch(&self) -> f64 {
        match self.preload {
            Preload::DeadLoad => thickness_stretch(self.prestretch),
            Preload::Released => 1.0,
        }
    }

    /// The static pull-in point of this design (its preload, from its rest state), if
    /// the static field–stretch curve has a peak (see [`crate::physics::statics`]).
    pub fn static_pull_in(&self) -> Option<crate::physics::statics::PullIn> {
        crate::physics::statics::pull_in(&self.law, self.dielectric, self.q, self.rest_stretch())
    }

    /// The static pull-in voltage V_c = E_c·H₀ (one-eighth-model convention), V.
    pub fn critical_voltage(&self) -> Option<f64> {
        self.static_pull_in()
            .map(|p| p.field * self.geometry.half_thickness)
    }

    /// The dynamic pull-in of a voltage step from the pre-stretched state
    /// ([`crate::physics::envelope::dynamic_pull_in`]: the energy method, undamped), if any.
    pub fn dynamic_pull_in(&self) -> Option<crate::physics::envelope::DynamicPullIn> {
        crate::physics::envelope::dynamic_pull_in(
            &self.law,
            self.dielectric,
            self.q,
            self.initial_state()[0],
        )
    }

    /// The dynamic pull-in voltage V_d = E_d·H₀ of a step from the pre-stretched
    /// state (one-eighth-model convention), V.
    pub fn dynamic_pull_in_voltage(&self) -> Option<f64> {
        self.dynamic_pull_in()
            .map(|p| p.field * self.geometry.half_thickness)
    }

    /// The fastest ring this design's drive can make: the frequency of small
    /// oscillations ([`DeaModel::local_frequency_hz`]) at the thinnest state a step
    /// of the drive's peak voltage `volts` reaches from the initial state (the energy
    /// method, [`crate::physics::envelope::step_excursion`]; a periodic drive below resonance
    /// reaches less far), and never less than about the rest state, Hz. A film that
    /// pulls in collapses through its pull-in stretch; one without a pull-in that is
    /// squeezed below 1e-3 of its initial thickness without a turning point (a field
    /// thousands of times any breakdown field) has no ring a solver could follow: +∞.
    /// An
    /// adaptive solver takes a number of steps per period of this ring, so it sets a
    /// run's cost ([`crate::run::simulate::estimate_work`]).
    pub fn stiffest_frequency_hz(&self, volts: f64) -> f64 {
        let rest = self.natural_frequency_hz();
        let start = self.initial_state()[0];
        let field = volts.abs() / self.geometry.half_thickness;
        let thinnest = crate::physics::envelope::step_excursion(
            &self.law,
            self.dielectric,
            self.q,
            start,
            field,
            self.dynamic_pull_in(),
        )
        .map_or_else(
            // No turning point: past dynamic pull-in the film collapses through the
            // pull-in stretch; without one it is squeezed below the scan's floor,
            // 1e-3 of its start, ringing faster still.
            || match self.dynamic_pull_in() {
                // At or past dynamic pull-in the film collapses through (or lingers
                // at) the pull-in stretch.
                Some(p) => p.lambda,
                None => 0.0,
            },
            |x| x.thinnest.min(start),
        );
        if thinnest == 0.0 {
            return f64::INFINITY;
        }
        let at = |l: f64| {
            let f = self.local_frequency_hz(l);
            if f.is_finite() {
                f
            } else {
                0.0
            }
        };
        rest.max(at(thinnest)).max(at(start))
    }

    /// The static curve of this design (its preload, from its rest state down to 1e-3
    /// of it), see [`crate::physics::statics::static_curve`].
    pub fn static_curve(&self, points: usize) -> crate::physics::statics::StaticCurve {
        crate::physics::statics::static_curve(
            &self.law,
            self.dielectric,
            self.q,
            self.rest_stretch(),
            1e-3,
            points,
        )
    }

    /// Linearised natural frequency, Hz, about the static equilibrium under a constant
    /// voltage `volts` (one-eighth model), or `None` past pull-in:
    /// ω² = Bλₑ³/(1 + 2Aλₑ³) · (W″(λₑ) − 3εE²/λₑ⁴ − (3/2) q λₑ^(−5/2)).
    pub fn natural_frequency_under_bias_hz(&self, volts: f64) -> Option<f64> {
        let e = volts / self.geometry.half_thickness;
        let l = crate::physics::statics::equilibrium(
            &self.law,
            self.dielectric,
            self.q,
            self.rest_stretch(),
            e,
        )?;
        let l3 = l.powi(3);
        let ef = self.dielectric.force(l);
        let mut k = self.law.thickness_stiffness(l) - 3.0 * ef * e * e / (l3 * l)
            + e * e * self.dielectric.force_slope(l) / l3
            - 1.5 * self.load.q_total * math::pow(l, -2.5);
        if self.load.spring != 0.0 {
            k += 2.0 * self.load.spring / (l3);
        }
        let omega2 = self.b * l3 / (1.0 + self.load.mu + 2.0 * self.a * l3) * k;
        Some(omega2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
    }

    /// Linearised natural frequency about the zero-voltage equilibrium, Hz:
    /// ω² = Bλₑ³/(1 + 2Aλₑ³) · (W″(λₑ) − (3/2) q λₑ^(−5/2)).
    pub fn natural_frequency_hz(&self) -> f64 {
        self.local_frequency_hz(self.rest_stretch())
    }

    /// The frequency of small oscillations the stiffness at a thickness stretch λ
    /// sets (the formula of [`DeaModel::natural_frequency_hz`] at any λ, equilibrium or
    /// not), Hz: how fast the film moves when it passes through λ. A strain-stiffening
    /// film swinging to small λ rings far faster there than about its rest state.
    pub fn local_frequency_hz(&self, l: f64) -> f64 {
        let l3 = l.powi(3);
        let k = self.stiffness_term(l);
        let omega2 = self.b * l3 / (1.0 + self.load.mu + 2.0 * self.a * l3) * k;
        if omega2.is_finite() {
            omega2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
        } else {
            0.0
        }
    }
}

impl OdeSystem<2> for DeaModel {
    type Piece = Piece;

    #[inline]
    fn piece(&self, t: f64) -> Piece {
        self.drive.piece(t)
    }

    fn next_breakpoint(&self, t: f64) -> f64 {
        self.drive.next_breakpoint(t)
    }

    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 2], piece: Piece) -> [f64; 2] {
        self.rhs_forced(t, y, piece, self.forcing(t, piece))
    }

    #[inline(always)]
    fn forcing(&self, t: f64, piece: Piece) -> f64 {
        self.drive.shape_on(t, piece)
    }

    #[inline(always)]
    fn rhs_forced(&self, _t: f64, y: &[f64; 2], _piece: Piece, w: f64) -> [f64; 2] {
        let (l, v) = (y[0], y[1]);
        let acc = match self.table.as_ref().and_then(|t| t.0.eval(l)) {
            Some([p, s, k]) => {
                p + self.field_constant() * s * (w * w) + k * (v * v) - self.damping_rate * v
            }
            None => self.acceleration_at(l, v, w),
        };
        [v, acc]
    }

    #[inline]
    fn check(&self, y: &[f64; 2]) -> Option<FailureKind> {
        if !(y[0].is_finite() && y[1].is_finite()) {
            Some(FailureKind::NonFinite)
        } else if y[0] <= 0.0 {
            Some(FailureKind::Collapsed)
        } else if y[0] > DIVERGENCE_LAMBDA {
            Some(FailureKind::Diverged)
        } else {
            None
        }
    }

    /// A collapse below min([`COLLAPSE_LAMBDA`], ½λₚ⁻²): a film pre-stretched thinner
    /// than 0.1 of its thickness (λₚ > √10) starts below 0.05, so for it only half its
    /// starting thickness counts (a spent step budget at the start is not a pull-in).
    fn underflow_reason(&self, y: &[f64; 2]) -> FailureKind {
        let start = 1.0 / (self.prestretch * self.prestretch);
        if y[0] < COLLAPSE_LAMBDA.min(0.5 * start) {
            FailureKind::Collapsed
        } else {
            FailureKind::StepUnderflow
        }
    }

    /// [0, ωₙ²·ε·λ*]: the rounding of λ̈ at a stretch rounded to ε·λ, ωₙ = 2πfₙ
    /// ([`DeaModel::natural_frequency_hz`], the stiffness |∂λ̈/∂λ| about the rest
    /// state) and λ* the smaller of the start and the rest state (a run starts at one
    /// and swings about the other; the smaller gives the smaller floor). Near an equilibrium the
    /// elastic force, the load and the Maxwell stress cancel, and their rounding is
    /// of this size. 0 (no floor) when the rest state has no positive stiffness.
    fn rhs_rounding(&self) -> [f64; 2] {
        let omega = 2.0 * std::f64::consts::PI * self.natural_frequency_hz();
        let lambda = self.initial_state()[0].min(self.rest_stretch());
        let rounding = omega * omega * f64::EPSILON * lambda;
        [0.0, if rounding.is_finite() { rounding } else { 0.0 }]
    }
}

/// The Jacobian of Eq. (19), analytic (module documentation, *Linearisation*):
/// J = [[0, 1], [∂λ̈/∂λ, ∂λ̈/∂λ̇]].
impl Linearised<2> for DeaModel {
    fn tangent(&self, t: f64, y: &[f64; 2], piece: Piece, w: f64, v: &[f64; 2]) -> [f64; 2] {
        self.rhs_and_tangent(t, y, piece, w, v).1
    }

    fn rhs_and_tangent(
        &self,
        _t: f64,
        y: &[f64; 2],
        _piece: Piece,
        w: f64,
        v: &[f64; 2],
    ) -> ([f64; 2], [f64; 2]) {
        let (l, rate) = (y[0], y[1]);
        if let Some(([p, s, k], [dp, ds, dk])) = self
            .table
            .as_ref()
            .and_then(|t| t.0.eval_with_derivative(l))
        {
            // λ̈ = P + R·S·w² + K·λ̇² − cλ̇ (the interpolated form of `rhs_forced`).
            let r = -self.b * self.field_coeff;
            let acc = p + r * s * (w * w) + k * (rate * rate) - self.damping_rate * rate;
            let dl = dp + r * ds * (w * w) + dk * (rate * rate);
            let dv = 2.0 * k * rate - self.damping_rate;
            return ([rate, acc], [v[1], dl * v[0] + dv * v[1]]);
        }
        let [acc, dl, dv, _] =
            self.acceleration_linearised(l, rate, w, 0.0, self.law_force_and_slope(l));
        ([rate, acc], [v[1], dl * v[0] + dv * v[1]])
    }

    /// λ̇ weighed by 1/(2πfₙ).
    fn separation_weights(&self) -> [f64; 2] {
        [
            1.0,
            1.0 / (2.0 * std::f64::consts::PI * self.natural_frequency_hz().max(1e-300)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::drive::Waveform;
    use crate::physics::material::InvariantModel;
    use approx::assert_relative_eq;

    fn model(preload: Preload, volts: f64, waveform: Waveform) -> DeaModel {
        DeaModel::new(
            &Material::vhb4910(),
            Geometry::new(0.04, 0.001).unwrap(),
            1.6,
            preload,
            Drive::new(waveform, volts, 10.0).unwrap(),
        )
        .unwrap()
    }

    /// The interpolated right-hand side against Eq. (19) as written, for every preset
    /// and the four invariant laws (Gent beside its lock included), both preloads, thin and
    /// thick, short and long films, over λ ∈ [0.035, 7.9] and a range of λ̇ and w: the
    /// difference is at most 24 units in the last place of the terms' magnitude
    /// B·S·(λ²(|g| + μ₀(λ² + 1/λ)) + |qλ^(3/2)| + Fw²) + K·λ̇² + |cλ̇|, i.e. at the
    /// rounding of the exact formula itself (μ₀(λ² + 1/λ) is the size of the law's
    /// terms, which cancel in g near λ = 1). Within [0.09, 5] it is at most 10; beyond,
    /// the exact formula's own rounding grows, exp(αᵢ·½ln λ) erring by about
    /// |αᵢ ln λ|/2 units in the last place (17 at λ = 7.7 for α = 6).
    #[test]
    fn interpolated_rhs_is_eq_19_to_rounding() {
        let invariant = |law: InvariantModel| {
            Material::new(
                "law",
                1000.0,
                4.7,
                8.854_187_812_8e-12,
                ConstitutiveLaw::Invariant(law),
            )
            .unwrap()
        };
        let mut materials = Material::presets();
        materials.push(invariant(InvariantModel::NeoHookean { shear_modulus: 5e4 }));
        materials.push(invariant(InvariantModel::MooneyRivlin {
            c10: 2e4,
            c01: 5e3,
        }));
        materials.push(invariant(InvariantModel::Gent {
            shear_modulus: 5e4,
            jlim: 20.0,
        }));
        materials.push(invariant(InvariantModel::Yeoh {
            c10: 2e4,
            c20: -200.0,
            c30: 5.0,
        }));
        let mut worst = 0.0f64;
        let mut fallback = 0usize;
        let mut checked = 0usize;
        for material in &materials {
            for (l0, h0) in [
                (0.005, 0.0002),
                (0.005, 0.001),
                (0.04, 0.0002),
                (0.04, 0.001),
            ] {
                for lp in [1.0, 1.2, 2.0, 4.0] {
                    for preload in [Preload::DeadLoad, Preload::Released] {
                        // (A Gent law that locks before λp has no model.)
                        let Ok(exact) = DeaModel::new(
                            material,
                            Geometry::new(l0, h0).unwrap(),
                            lp,
                            preload,
                            Drive::new(Waveform::Sine, 10_000.0, 10.0).unwrap(),
                        ) else {
                            continue;
                        };
                        let exact = exact.with_damping_ratio(0.05).unwrap();
                        let table = exact.clone().tabulated();
                        let mut l = 0.035;
                        while l < 7.9 {
                            for v in [0.0, -3.0, 250.0] {
                                for w in [0.0, -0.6, 1.0] {
                                    let y = [l, v];
                                    let [_, a] = table.rhs_forced(0.0, &y, table.piece(0.0), w);
                                    let b = exact.acceleration_at(l, v, w);
                                    if !b.is_finite() {
                                        // Past a Gent lock: no state there.
                                        assert!(!a.is_finite() || a == b);
                                        continue;
                                    }
                                    let s = 1.0 / (1.0 + 2.0 * exact.a * l * l * l);
                                    let g = exact.law.thickness_force_times_stretch(l);
                                    let mu0 = exact.law.shear_modulus();
                                    let scale = exact.b
                                        * s
                                        * (l * l * (g.abs() + mu0 * (l * l + 1.0 / l))
                                            + (exact.q * l * l.sqrt()).abs()
                                            + exact.field_coeff * w * w)
                                        + 1.5 * s / l * v * v
                                        + (exact.damping_rate * v).abs();
                                    let e = (a - b).abs() / scale / f64::EPSILON;
                                    worst = worst.max(e);
                                    checked += 1;
                                }
                            }
                            if table.table.as_ref().unwrap().0.eval(l).is_none() {
                                fallback += 1;
                            }
                            l *= 1.003_7;
                        }
                    }
                }
            }
        }
        assert!(worst <= 24.0, "worst {worst} ulp of the terms' scale");
        // Only the Gent law, beside its lock, needs the exact formula.
        assert!(
            fallback > 0 && fallback < checked / 9 / 20,
            "{fallback} of {checked}"
        );
    }

    /// The tangent of the interpolated model (the regime analysis's variational
    /// equation) against the analytic Jacobian of Eq. (19), and its right-hand side
    /// against the interpolated `rhs_forced` bit for bit.
    #[test]
    fn interpolated_tangent_is_the_analytic_jacobian() {
        for material in Material::presets() {
            for preload in [Preload::DeadLoad, Preload::Released] {
                let exact = DeaModel::new(
                    &material,
                    Geometry::new(0.005, 0.001).unwrap(),
                    2.0,
                    preload,
                    Drive::new(Waveform::Sine, 10_000.0, 10.0).unwrap(),
                )
                .unwrap();
                let table = exact.clone().tabulated();
                let piece = exact.piece(0.0);
                let mut l = 0.05;
                while l < 4.0 {
                    for (rate, w) in [(0.0, 1.0), (40.0, -0.5), (-300.0, 0.0)] {
                        let y = [l, rate];
                        let dv = [0.3, -1e-3];
                        let (fa, ja) = table.rhs_and_tangent(0.0, &y, piece, w, &dv);
                        let (fb, jb) = exact.rhs_and_tangent(0.0, &y, piece, w, &dv);
                        assert_eq!(fa, table.rhs_forced(0.0, &y, piece, w));
                        assert_relative_eq!(fa[1], fb[1], epsilon = 1e-6, max_relative = 1e-11);
                        assert_relative_eq!(ja[1], jb[1], epsilon = 1e-3, max_relative = 1e-8);
                    }
                    l *= 1.011;
                }
            }
        }
    }

    /// A spent step budget at the start of a film pre-stretched below λ = 0.05 is not a
    /// collapse; half its starting thickness is.
    #[test]
    fn a_thin_start_is_not_a_collapse() {
        let m = DeaModel::new(
            &Material::vhb4910(),
            Geometry::new(0.04, 0.001).unwrap(),
            6.0,
            Preload::DeadLoad,
            Drive::new(Waveform::Sine, 10_000.0, 10.0).unwrap(),
        )
        .unwrap();
        let y0 = m.initial_state();
        assert!(y0[0] < COLLAPSE_LAMBDA);
        assert_eq!(m.underflow_reason(&y0), FailureKind::StepUnderflow);
        assert_eq!(
            m.underflow_reason(&[0.4 * y0[0], -1.0]),
            FailureKind::Collapsed
        );
        // An ordinary pre-stretch keeps the 0.05 threshold.
        let m = model(Preload::DeadLoad, 10_000.0, Waveform::Sine);
        assert_eq!(m.underflow_reason(&[0.049, 0.0]), FailureKind::Collapsed);
        assert_eq!(
            m.underflow_reason(&[0.051, 0.0]),
            FailureKind::StepUnderflow
        );
    }

    /// Euler–Lagrange acceleration computed numerically from L = T − U alone:
    /// λ̈ = (∂L/∂λ − ∂²L/∂λ∂v · v) / (∂²L/∂v²), by central differences.
    fn lagrangian_acceleration(m: &DeaModel, l: f64, v: f64, w: f64) -> f64 {
        let lag = |l: f64, v: f64| m.kinetic_energy(l, v) - m.potential_energy(l, w);
        let (hl, hv) = (1e-5 * l, 1e-3 * (1.0 + v.abs()));
        let dl = (lag(l + hl, v) - lag(l - hl, v)) / (2.0 * hl);
        let dvv = (lag(l, v + hv) - 2.0 * lag(l, v) + lag(l, v - hv)) / (hv * hv);
        let dlv = (lag(l + hl, v + hv) - lag(l + hl, v - hv) - lag(l - hl, v + hv)
            + lag(l - hl, v - hv))
            / (4.0 * hl * hv);
        (dl - dlv * v) / dvv
    }

    #[test]
    fn closed_form_equals_lagrangian_form() {
        for preload in [Preload::DeadLoad, Preload::Released] {
            let m = model(preload, 1e4, Waveform::Sine);
            for &(l, v, w) in &[
                (0.39, 0.0, 0.0),
                (0.39, 3.0, 0.7),
                (0.5, -40.0, 1.0),
                (0.8, 100.0, -0.3),
                (1.3, -700.0, 0.9),
                (2.0, 2000.0, 0.2),
            ] {
                let closed = m.acceleration_at(l, v, w);
                let numeric = lagrangian_acceleration(&m, l, v, w);
                assert_relative_eq!(
                    closed,
                    numeric,
                    max_relative = 1e-5,
                    epsilon = 1e-3 * closed.abs().max(1.0)
                );
            }
        }
    }

    #[test]
    fn prestretched_state_is_dead_load_equilibrium() {
        let m = model(Preload::DeadLoad, 1e4, Waveform::Sine);
        let [l, v] = m.initial_state();
        approx::assert_relative_eq!(l, 0.390625, max_relative = 1e-15);
        // Zero field at t = 0 for sine: no acceleration (relative to the elastic scale).
        let scale = m.b * l.powi(3) * m.law.thickness_force(l).abs();
        assert!(m.acceleration_at(l, v, 0.0).abs() < 1e-12 * scale);
        // Released: the film is not in equilibrium there and thickens (λ̈ > 0).
        let r = model(Preload::Released, 1e4, Waveform::Sine);
        assert!(r.acceleration_at(l, v, 0.0) > 1e5);
    }

    #[test]
    fn field_thins_the_film() {
        let m = model(Preload::DeadLoad, 1e4, Waveform::Dc);
        let [l, v] = m.initial_state();
        assert!(m.acceleration_at(l, v, 1.0) < 0.0);
        // The sign of V does not matter (Maxwell stress ∝ V²).
        assert_eq!(m.acceleration_at(l, v, 1.0), m.acceleration_at(l, v, -1.0));
    }

    #[test]
    fn natural_frequency_matches_small_oscillation_stiffness() {
        // ω² = −∂λ̈/∂λ at the rest state, by finite difference of the closed form.
        for preload in [Preload::DeadLoad, Preload::Released] {
            let m = model(preload, 0.0, Waveform::Sine);
            let l = m.rest_stretch();
            let h = 1e-6 * l;
            let k = -(m.acceleration_at(l + h, 0.0, 0.0) - m.acceleration_at(l - h, 0.0, 0.0))
                / (2.0 * h);
            let f = k.sqrt() / (2.0 * std::f64::consts::PI);
            assert_relative_eq!(m.natural_frequency_hz(), f, max_relative = 1e-7);
        }
    }

    #[test]
    fn bias_lowers_the_frequency_to_zero_at_pull_in() {
        // A neo-Hookean film pulls in; its stiffness (and frequency) vanish there.
        let law =
            ConstitutiveLaw::Ogden(crate::physics::material::Ogden::new(&[2e4], &[2.0]).unwrap());
        let soft = Material::new("soft", 1000.0, 4.7, 8.85e-12, law).unwrap();
        let m = DeaModel::new(
            &soft,
            Geometry::new(0.04, 0.001).unwrap(),
            1.0,
            Preload::DeadLoad,
            Drive::new(Waveform::Dc, 0.0, 1.0).unwrap(),
        )
        .unwrap();
        let vc = m.critical_voltage().unwrap();
        let f0 = m.natural_frequency_under_bias_hz(0.0).unwrap();
        assert_relative_eq!(f0, m.natural_frequency_hz(), max_relative = 1e-12);
        let mut last = f0;
        for frac in [0.2, 0.5, 0.8, 0.95, 0.999] {
            let f = m.natural_frequency_under_bias_hz(frac * vc).unwrap();
            assert!(f < last, "frequency must drop with bias: {f} at {frac}");
            last = f;
        }
        // Near the fold (saddle-node) the stiffness goes as √(Vc − V), so the frequency
        // goes as (Vc − V)^(1/4): a tenfold closer approach divides it by 10^(1/4).
        let near = |frac: f64| m.natural_frequency_under_bias_hz(frac * vc).unwrap();
        let ratio = near(1.0 - 1e-5) / near(1.0 - 1e-4);
        assert_relative_eq!(ratio, math::pow(10f64, -0.25), max_relative = 0.02);
        assert!(last < 0.2 * f0, "{last} vs {f0}");
        assert!(m.natural_frequency_under_bias_hz(1.01 * vc).is_none());
        // Against the closed-form acceleration: ω² = −∂λ̈/∂λ at the biased equilibrium.
        let mut biased = m.clone();
        biased.field_coeff = m.permittivity() * (0.5 * vc / 0.001f64).powi(2);
        let le = crate::physics::statics::equilibrium(
            &biased.law,
            biased.permittivity(),
            biased.q,
            1.0,
            0.5 * vc / 0.001,
        )
        .unwrap();
        assert!(
            biased.acceleration_at(le, 0.0, 1.0).abs() < 1e-6 * biased.b * m.law.shear_modulus()
        );
        let h = 1e-6 * le;
        let k = -(biased.acceleration_at(le + h, 0.0, 1.0)
            - biased.acceleration_at(le - h, 0.0, 1.0))
            / (2.0 * h);
        assert_relative_eq!(
            m.natural_frequency_under_bias_hz(0.5 * vc).unwrap(),
            k.sqrt() / (2.0 * std::f64::consts::PI),
            max_relative = 1e-6
        );
    }

    #[test]
    fn parses_preload_names() {
        assert_eq!("dead-load".parse::<Preload>().unwrap(), Preload::DeadLoad);
        assert_eq!("Released".parse::<Preload>().unwrap(), Preload::Released);
        assert!("held".parse::<Preload>().is_err());
    }

    #[test]
    fn rejects_bad_geometry() {
        assert!(Geometry::new(0.0, 1e-3).is_err());
        assert!(Geometry::new(0.04, -1e-3).is_err());
        assert!(Geometry::new(f64::INFINITY, 1e-3).is_err());
    }
}
