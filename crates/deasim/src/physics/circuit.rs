//! The electrical circuit: the film as a capacitor charged through the source's
//! resistance, with leakage through the elastomer.
//!
//! # Circuit
//! The paper drives the film with an ideal voltage source: the field follows V(t)
//! at once. A real high-voltage supply has an output resistance R, and the film is a
//! capacitor whose capacitance grows as it thins. In the one-eighth model's
//! convention (V the one-eighth-model voltage, 2V across the whole
//! 2L₀ × 2L₀ × 2H₀ film), the whole film's capacitance and leakage conductance are
//!
//! C(λ) = ε·(4L₀²/λ)/(2H₀λ) = C₀/λ²,  C₀ = 2εL₀²/H₀,
//! G(λ) = σ·(4L₀²/λ)/(2H₀λ) = (σ/ε)·C(λ),
//!
//! and with Q the film's charge, Φ = Q/(2C) the film voltage (one-eighth
//! convention), the source 2V_s(t) in series with R and the film C(λ) ∥ G(λ):
//!
//! I = 2(V_s − Φ)/R,  Q̇ = I − 2GΦ.
//!
//! The mechanics are Eq. (19) with the film voltage Φ in place of V: the Maxwell
//! stress acts at the present charge and stretch, and −∂(Q²/2C)/∂λ at fixed Q equals
//! ∂(½C(2Φ)²)/∂λ at fixed Φ. R = 0 is the ideal source (the paper's model, used as
//! is); R → 0 tends to it (tested).
//!
//! # Normalised state
//! With q = Q/(2C₀V₀) (so Φ/V₀ = qλ², of order 1 whatever the film's size) and
//! w = V_s/V₀ the drive's shape, τ₀ = RC₀ and the charge-relaxation rate of the
//! dielectric σ/ε:
//!
//! q̇ = (w − qλ²)/τ₀ − (σ/ε)·q.
//!
//! With a stretch-dependent permittivity ε(λ) = ε·λ^β ([`Dielectric`]),
//! C(λ) = C₀λ^β/λ², Φ/V₀ = qλ²/λ^β, the leakage term is −(σ/ε)·q/λ^β, the field's
//! energy ½𝓔q²λ²/λ^β and the leakage power 𝓔(σ/ε)q²λ²/λ^(2β); the formulas below are
//! those of β = 0.
//!
//! The leakage conductivity may rise with the true field Ẽ = Φ/(H₀λ) = V₀qλ/H₀ as
//! σ(Ẽ) = σ₀·exp(|Ẽ|/E_σ) (the exponential form of Foo, Cai, Koh, Bauer & Suo,
//! J. Appl. Phys. 111, 034102, 2012; σ₀ and E_σ are the user's: no preset has
//! them). The state is y = (λ, λ̇, q, 𝒲, 𝒟_R, 𝒟_L): 𝒲 the work the source did, 𝒟_R the
//! energy the resistor dissipated and 𝒟_L that of leakage and viscous damping, all
//! in the one-eighth model's joules (an eighth of the whole film's; the
//! [`CircuitReport`] of a run gives the whole film's, eight times these). With
//! 𝓔 = εL₀²V₀²/H₀:
//!
//! 𝒲̇ = 𝓔·w(w − qλ²)/τ₀,  𝒟̇_R = 𝓔·(w − qλ²)²/τ₀,  𝒟̇_L = 𝓔·(σ/ε)·q²λ² + cM(λ)λ̇²,
//!
//! and the electrical energy of the film is ½𝓔q²λ² (= εẼ²/2 times the volume).
//! Energy balance (tested for step and sine drives, with leakage and damping):
//! T + U_mech + ½𝓔q²λ² + 𝒟_R + 𝒟_L − 𝒲 is constant, U_mech the strain energy and
//! the dead load's potential.
//!
//! # Small-signal checks (tested)
//! At small deformation (λ ≈ λ₀), a step charges the film as
//! Φ = V₀(1 − e^(−t/τ)) with τ = RC(λ₀), and a sine drive's film voltage is the
//! source's low-passed by 1/√(1 + (ωτ)²).

use crate::base::error::{Error, Result};
use crate::base::math;
use crate::numerics::lyapunov::Linearised;
use crate::numerics::solver::{FailureKind, OdeSystem};
use crate::physics::drive::Piece;
use crate::physics::material::{Dielectric, Permittivity};
use crate::physics::model::{DeaModel, BLOCKS_IN_FILM};

/// The electrical side of a case: the source's resistance and the film's leakage.
/// The default (R = 0, σ = 0) is the paper's ideal voltage source.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CircuitSettings {
    /// Source resistance R, Ω (0: an ideal voltage source).
    pub source_resistance: f64,
    /// Leakage conductivity σ₀ of the elastomer, S/m (0: a perfect insulator).
    pub leakage_conductivity: f64,
    /// E_σ of σ(Ẽ) = σ₀·exp(|Ẽ|/E_σ), V/m; `None`: σ does not depend on the field.
    pub leakage_field: Option<f64>,
}

/// Largest source resistance accepted, Ω (a teraohm: beyond it the film does not
/// charge within any plausible run).
pub const MAX_SOURCE_RESISTANCE: f64 = 1e12;
/// Largest leakage conductivity accepted, S/m (a poor semiconductor; elastomers are
/// 1e-16 – 1e-10).
pub const MAX_LEAKAGE_CONDUCTIVITY: f64 = 1e-2;

impl CircuitSettings {
    /// Whether this is the ideal voltage source (R = 0, no leakage).
    pub fn is_ideal(&self) -> bool {
        self.source_resistance == 0.0 && self.leakage_conductivity == 0.0
    }

    /// Checks 0 ≤ R ≤ [`MAX_SOURCE_RESISTANCE`], 0 ≤ σ₀ ≤ [`MAX_LEAKAGE_CONDUCTIVITY`],
    /// E_σ in [1e3, 1e11] V/m, and that leakage comes with a resistance (an ideal
    /// source holds the film voltage whatever leaks: the leakage current would not
    /// move the film).
    pub fn validate(&self) -> Result<()> {
        let r = self.source_resistance;
        if !(r.is_finite() && (0.0..=MAX_SOURCE_RESISTANCE).contains(&r)) {
            return Err(Error::out_of_range(
                "source_resistance",
                r,
                "must be between 0 (an ideal source) and 1e12 Ohm (1 TOhm)",
            ));
        }
        let s = self.leakage_conductivity;
        if !(s.is_finite() && (0.0..=MAX_LEAKAGE_CONDUCTIVITY).contains(&s)) {
            return Err(Error::out_of_range(
                "leakage_conductivity",
                s,
                "must be between 0 (an insulator) and 1e-2 S/m (elastomers: 1e-16 to 1e-10 S/m)",
            ));
        }
        if let Some(e) = self.leakage_field {
            if !(e.is_finite() && (1e3..=1e11).contains(&e)) {
                return Err(Error::out_of_range(
                    "leakage_field",
                    e,
                    "must be between 1e3 and 1e11 V/m (e.g. 40MV/m)",
                ));
            }
            if s == 0.0 {
                return Err(Error::invalid(
                    "leakage_field",
                    &e.to_string(),
                    "sets how the leakage conductivity rises with the field: give leakage_conductivity too",
                ));
            }
        }
        if s > 0.0 && r == 0.0 {
            return Err(Error::invalid(
                "leakage_conductivity",
                &s.to_string(),
                "needs a source_resistance > 0: an ideal voltage source holds the film voltage whatever leaks, so leakage would not change the motion",
            ));
        }
        Ok(())
    }
}

/// What a run through a resistance reports of its electrical side (energies of the
/// whole film, J, at the end of the run: [`crate::physics::model::BLOCKS_IN_FILM`] times the
/// one-eighth model's state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircuitReport {
    /// τ = RC(λ₀) at the pre-stretched state, s.
    pub time_constant_s: f64,
    /// The film's capacitance C(λ₀) at the pre-stretched state (whole film), F.
    pub capacitance_f: f64,
    /// Work done by the source, 𝒲, J.
    pub source_work_j: f64,
    /// Energy stored in the film's field, ½𝓔q²λ², J.
    pub electrical_energy_j: f64,
    /// Energy dissipated in the source resistance, 𝒟_R, J.
    pub resistive_loss_j: f64,
    /// Energy dissipated by leakage and viscous damping, 𝒟_L, J.
    pub leakage_and_damping_loss_j: f64,
}

/// The whole film's capacitance C(λ) = 2ε(λ)L₀²/(H₀λ²), F (ε constant, an `f64`, or
/// stretch-dependent, [`crate::physics::material::Dielectric`]).
pub fn capacitance(
    permittivity: impl Permittivity,
    half_length: f64,
    half_thickness: f64,
    lambda: f64,
) -> f64 {
    2.0 * permittivity.reference() * permittivity.energy_factor(lambda) * half_length * half_length
        / (half_thickness * lambda * lambda)
}

/// The film driven through a resistance: Eq. (19) at the film voltage, and the
/// charge, source work and losses as states (module documentation).
#[derive(Debug, Clone)]
pub struct Circuit {
    model: DeaModel,
    /// 1/τ₀ = 1/(RC₀), 1/s.
    inv_tau0: f64,
    /// σ₀/ε, 1/s.
    relax: f64,
    /// V₀/(H₀E_σ): |Ẽ|/E_σ = this·|qλ|; 0 without a field dependence.
    field_gain: f64,
    /// 𝓔 = εL₀²V₀²/H₀, J.
    scale: f64,
    /// C₀ = 2εL₀²/H₀, F.
    c0: f64,
    /// R, Ω.
    resistance: f64,
    /// ε(λ) = ε_ref·λ^β: C(λ) = C₀·λ^β/λ².
    dielectric: Dielectric,
}

impl Circuit {
    /// The circuit of (a tabulated copy of) the elastic equi-biaxial `model` under
    /// `settings`, which must have R > 0 and be valid.
    pub fn new(model: &DeaModel, settings: &CircuitSettings) -> Result<Self> {
        settings.validate()?;
        if settings.source_resistance <= 0.0 {
            return Err(Error::invalid(
                "source_resistance",
                "0",
                "internal: the circuit model needs R > 0 (R = 0 is the ideal source)",
            ));
        }
        if !model.maxwell().is_empty() {
            return Err(Error::invalid(
                "source_resistance",
                &settings.source_resistance.to_string(),
                "the circuit is modelled for elastic materials only (not with Maxwell branches)",
            ));
        }
        let g = model.geometry();
        let (l0, h0) = (g.half_length(), g.half_thickness());
        let eps = model.permittivity();
        let dielectric = model.dielectric();
        let v0 = model.drive().amplitude();
        let c0 = capacitance(eps, l0, h0, 1.0);
        Ok(Circuit {
            model: if model.is_tabulated() {
                model.clone()
            } else {
                model.clone().tabulated()
            },
            inv_tau0: 1.0 / (settings.source_resistance * c0),
            relax: settings.leakage_conductivity / eps,
            field_gain: settings.leakage_field.map_or(0.0, |e| v0.abs() / (h0 * e)),
            scale: eps * l0 * l0 * v0 * v0 / h0,
            c0,
            resistance: settings.source_resistance,
            dielectric,
        })
    }

    /// The mechanical model.
    pub fn model(&self) -> &DeaModel {
        &self.model
    }

    /// The time constant τ(λ) = RC(λ) at the thickness stretch λ, s.
    pub fn time_constant(&self, lambda: f64) -> f64 {
        self.resistance * self.c0 * self.dielectric.energy_factor(lambda) / (lambda * lambda)
    }

    /// Φ/V₀ = qλ²/(ε(λ)/ε_ref) at state y.
    #[inline(always)]
    fn film_voltage_ratio(&self, y: &[f64; 6]) -> f64 {
        y[2] * y[0] * y[0] / self.dielectric.energy_factor(y[0])
    }

    /// y(0) = (λₚ^(−2), 0, 0, 0, 0, 0): at rest, uncharged, nothing done or lost.
    pub fn initial_state(&self) -> [f64; 6] {
        let [l, v] = self.model.initial_state();
        [l, v, 0.0, 0.0, 0.0, 0.0]
    }

    /// The film voltage Φ (one-eighth convention, V) and the source current I
    /// (whole film, A) at state `y` and drive value `w`.
    pub fn electrical(&self, y: &[f64; 6], w: f64) -> (f64, f64) {
        let v0 = self.model.drive().amplitude();
        let phi = self.film_voltage_ratio(y);
        (v0 * phi, 2.0 * v0 * (w - phi) / self.resistance)
    }

    /// The electrical energy ½C(2Φ)²/8 = ½𝓔q²λ²/(ε(λ)/ε_ref) of the one-eighth
    /// model, J.
    pub fn electrical_energy(&self, y: &[f64; 6]) -> f64 {
        let ql = y[2] * y[0];
        0.5 * self.scale * ql * ql / self.dielectric.energy_factor(y[0])
    }

    /// The report of a run that ended at state `y`.
    pub fn report(&self, y: &[f64; 6]) -> CircuitReport {
        let l0 = self.model.initial_state()[0];
        CircuitReport {
            time_constant_s: self.time_constant(l0),
            capacitance_f: self.c0 / (l0 * l0),
            source_work_j: BLOCKS_IN_FILM * y[3],
            electrical_energy_j: BLOCKS_IN_FILM * self.electrical_energy(y),
            resistive_loss_j: BLOCKS_IN_FILM * y[4],
            leakage_and_damping_loss_j: BLOCKS_IN_FILM * y[5],
        }
    }

    /// T + U_mech + ½𝓔q²λ² − 𝒲 (J): with 𝒟_R + 𝒟_L, constant along a run whatever
    /// the drive (module documentation, *Normalised state*).
    pub fn energy_less_work(&self, y: &[f64; 6]) -> f64 {
        self.model.total_energy(y[0], y[1], 0.0) + self.electrical_energy(y) - y[3]
    }

    /// The leakage's relaxation rate σ(Ẽ)/ε_ref at state y, 1/s, given the energy
    /// factor ε(λ)/ε_ref there (|Ẽ|/E_σ = field gain·|qλ|/factor).
    #[inline(always)]
    fn leak_rate(&self, y: &[f64; 6], factor: f64) -> f64 {
        if self.field_gain == 0.0 {
            self.relax
        } else {
            self.relax * math::exp(self.field_gain * (y[2] * y[0] / factor).abs())
        }
    }
}

impl OdeSystem<6> for Circuit {
    type Piece = Piece;

    #[inline]
    fn piece(&self, t: f64) -> Piece {
        self.model.piece(t)
    }

    fn next_breakpoint(&self, t: f64) -> f64 {
        self.model.next_breakpoint(t)
    }

    fn rhs(&self, t: f64, y: &[f64; 6], piece: Piece) -> [f64; 6] {
        self.rhs_forced(t, y, piece, self.forcing(t, piece))
    }

    #[inline(always)]
    fn forcing(&self, t: f64, piece: Piece) -> f64 {
        self.model.forcing(t, piece)
    }

    fn rhs_forced(&self, t: f64, y: &[f64; 6], piece: Piece, w: f64) -> [f64; 6] {
        let (l, q) = (y[0], y[2]);
        let l2 = l * l;
        let fe = self.dielectric.energy_factor(l);
        let phi = q * l2 / fe;
        let [dl, acc] = self.model.rhs_forced(t, &[l, y[1]], piece, phi);
        let leak = self.leak_rate(y, fe);
        let drop = w - phi;
        [
            dl,
            acc,
            drop * self.inv_tau0 - leak * q / fe,
            self.scale * w * drop * self.inv_tau0,
            self.scale * drop * drop * self.inv_tau0,
            self.scale * leak * q * q * l2 / (fe * fe) + self.model.dissipation_power(l, y[1]),
        ]
    }

    fn check(&self, y: &[f64; 6]) -> Option<FailureKind> {
        if !y.iter().all(|x| x.is_finite()) {
            return Some(FailureKind::NonFinite);
        }
        self.model.check(&[y[0], y[1]])
    }

    fn underflow_reason(&self, y: &[f64; 6]) -> FailureKind {
        self.model.underflow_reason(&[y[0], y[1]])
    }
}

/// The Jacobian by finite differences (the default); the separation's norm weighs
/// λ̇ by 1/(2πfₙ) and leaves the work and loss integrals out.
impl Linearised<6> for Circuit {
    fn separation_weights(&self) -> [f64; 6] {
        let rate =
            1.0 / (2.0 * std::f64::consts::PI * self.model.natural_frequency_hz().max(1e-300));
        [1.0, rate, 1.0, 0.0, 0.0, 0.0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_checked() {
        let ok = CircuitSettings {
            source_resistance: 1e6,
            leakage_conductivity: 1e-14,
            leakage_field: Some(4e7),
        };
        ok.validate().unwrap();
        assert!(CircuitSettings::default().is_ideal());
        for bad in [
            CircuitSettings {
                source_resistance: -1.0,
                ..ok
            },
            CircuitSettings {
                source_resistance: f64::NAN,
                ..ok
            },
            CircuitSettings {
                source_resistance: 1e300,
                ..ok
            },
            CircuitSettings {
                leakage_conductivity: 1.0,
                ..ok
            },
            CircuitSettings {
                leakage_field: Some(1.0),
                ..ok
            },
            CircuitSettings {
                source_resistance: 0.0,
                ..ok
            },
            CircuitSettings {
                leakage_conductivity: 0.0,
                ..ok
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn capacitance_of_the_whole_film() {
        // A 80 mm × 80 mm × 2 mm film of εr = 4.7 at rest: ε·A/d.
        let eps = 4.7 * 8.854e-12;
        let c = capacitance(eps, 0.04, 0.001, 1.0);
        assert!((c - eps * 0.08 * 0.08 / 0.002).abs() < 1e-24);
        // Pre-stretched by 2 equi-biaxially: area ×4, gap ÷4.
        assert!((capacitance(eps, 0.04, 0.001, 0.25) / c - 16.0).abs() < 1e-12);
    }
}
