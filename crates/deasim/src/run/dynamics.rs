//! The dynamic models behind one trait, and the one place that picks the model of a
//! case and its state size.
//!
//! Four models integrate a film in time, each an [`OdeSystem`](crate::numerics::solver::OdeSystem) of its own state
//! size N:
//!
//! | model | state y | N | λ (thickness stretch) | λ₁, λ₂ (in-plane) |
//! |---|---|---|---|---|
//! | [`DeaModel`] (Eq. 19, Ogden or invariant law) | (λ, λ̇) | 2 | y₀ | λ^(−1/2), λ^(−1/2) |
//! | [`Viscoelastic`] (k Maxwell branches) | (λ, λ̇, ζ₁…ζ_k, 𝒟) | k + 3 | y₀ | λ^(−1/2), λ^(−1/2) |
//! | [`BiaxialModel`] (λ₀ₓ ≠ λ₀ᵧ, 2 DOF) | (λ₁, λ₂, λ̇₁, λ̇₂) | 4 | 1/(y₀y₁) | y₀, y₁ |
//! | [`Circuit`] (source resistance R, leakage) | (λ, λ̇, q, 𝒲, 𝒟_R, 𝒟_L) | 6 | y₀ | λ^(−1/2), λ^(−1/2) |
//!
//! [`DynamicModel`] gives them one vocabulary: the initial state y(0), the thickness
//! stretch λ = λ₃ and its rate from a state (for the biaxial model λ̇₃ = −λ₃(λ̇₁/λ₁ +
//! λ̇₂/λ₂)), the in-plane stretches, the energies T and T + U of the one-eighth model
//! at a normalised drive value w = V(t)/V₀ (J), the energy 𝒟 dissipated so far, and
//! the design quantities reported with a run ([`DesignQuantities`]).
//!
//! [`dispatch`] builds the model of a [`Case`] — biaxial when λ₀ᵧ ≠ λ₀ₓ, else
//! elastic or viscoelastic by the material's branch count (at most
//! [`MaxwellBranch::MAX_BRANCHES`]) — and hands it to a [`ModelVisitor`], whose
//! `visit` is generic over the model and `[f64; N]`: the solvers' loops stay
//! monomorphised, with fixed-size states and no allocation per step.

use crate::base::error::{Error, Result};
use crate::numerics::lyapunov::{initial_separation, CarriedSample, Linearised};
use crate::numerics::solver::nystrom::{DenseOutput, NystromMethod, NystromSettings};
use crate::numerics::solver::{OutputGrid, Solution, SolverSettings};
use crate::physics::biaxial::BiaxialModel;
use crate::physics::circuit::{Circuit, CircuitReport};
use crate::physics::constant_mass::NystromForm;
use crate::physics::material::MaxwellBranch;
use crate::physics::model::DeaModel;
use crate::physics::viscoelastic::Viscoelastic;
use crate::run::case::{Case, ModelKind};

/// What a run reports about the design beside its response (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignQuantities {
    /// Nominal pre-stress s(λₚ) (along x for the biaxial model), Pa.
    pub prestress_pa: f64,
    /// Dead load q holding the pre-stretch (along x), Pa; 0 when released.
    pub dead_load_pa: f64,
    /// Linearised natural frequency about the zero-voltage rest state, Hz.
    pub natural_frequency_hz: f64,
    /// Static pull-in voltage V_c (one-eighth model), V; `None` without a peak of
    /// the static curve, or not computed (biaxial model).
    pub critical_voltage_v: Option<f64>,
    /// Dynamic pull-in voltage V_d of a step from the pre-stretched state (the
    /// energy method, [`crate::physics::envelope`]), V; `None` without one, or not computed
    /// (biaxial model).
    pub dynamic_pull_in_voltage_v: Option<f64>,
    /// Linearised natural frequency under a constant V₀, Hz; `None` past pull-in or
    /// not computed (biaxial model).
    pub natural_frequency_at_v0_hz: Option<f64>,
}

/// A dynamic model of the film with a state of N components.
///
/// Energies are those of the one-eighth model, J, at a normalised drive value
/// w = V(t)/V₀ ([`crate::physics::drive::Drive::shape`]).
pub trait DynamicModel<const N: usize>: Linearised<N> + Sized {
    /// Whether the in-plane stretches are degrees of freedom of their own (the
    /// biaxial model): a trajectory then records them.
    const GENERAL_BIAXIAL: bool;

    /// The model of `case` (its drive, geometry, preload and damping).
    fn from_case(case: &Case) -> Result<Self>;

    /// y(0): the pre-stretched rest state (nothing dissipated yet).
    fn initial_state(&self) -> [f64; N];

    /// The thickness stretch λ = λ₃ and its rate λ̇, 1/s.
    fn thickness_stretch(&self, y: &[f64; N]) -> (f64, f64);

    /// The in-plane stretches (λ₁, λ₂); λ₁ = λ₂ = λ^(−1/2) on the equi-biaxial path.
    fn in_plane_stretches(&self, y: &[f64; N]) -> (f64, f64);

    /// Kinetic energy T, J.
    fn kinetic_energy(&self, y: &[f64; N]) -> f64;

    /// T + U at the drive value w, J (U: strain, branch springs, electrical free
    /// energy at constant voltage, dead loads).
    fn total_energy(&self, y: &[f64; N], w: f64) -> f64;

    /// Energy dissipated since t = 0 (Maxwell branches and viscous damping), J, when
    /// the state carries it (𝒟 of the viscoelastic model); `None` otherwise.
    fn dissipated_energy(&self, y: &[f64; N]) -> Option<f64>;

    /// The frequency of small oscillations the stiffness at λ sets, Hz (what a
    /// fixed step must resolve when the film passes through λ).
    fn local_frequency_hz(&self, lambda: f64) -> f64;

    /// The design quantities of the model under a drive amplitude V₀ = `voltage`.
    fn design_quantities(&self, voltage: f64) -> DesignQuantities;

    /// The film voltage (one-eighth convention, V) and the source current (whole
    /// film, A) at state `y` and drive value `w`, when the model has a circuit
    /// ([`Circuit`]); `None` for an ideal source (the film voltage is then V₀w).
    fn electrical(&self, _y: &[f64; N], _w: f64) -> Option<(f64, f64)> {
        None
    }

    /// The electrical report of a run that ended at `y` ([`Circuit`] only).
    fn circuit_report(&self, _y: &[f64; N]) -> Option<CircuitReport> {
        None
    }

    /// The run by [`crate::numerics::solver::Method::Dprkn12`] in the model's constant-mass
    /// coordinate, reported in the model's state as [`crate::numerics::solver::solve_marked`]
    /// reports it: `Some` for the models that have that coordinate (the undamped
    /// elastic equi-biaxial film, [`crate::physics::constant_mass`]), `None` otherwise.
    fn solve_nystrom(
        &self,
        _end: f64,
        _grid: OutputGrid,
        _settings: &SolverSettings,
        _marks: &[f64],
    ) -> Option<Result<Solution<N>>> {
        None
    }

    /// [`DynamicModel::solve_nystrom`] with a separation of the variational equation
    /// carried along the run, started from [`crate::numerics::lyapunov::initial_separation`] of
    /// the model's weights and sampled at the `probes` (sorted times in (0, end]):
    /// the run (to the bit the one without the separation), the samples, and the
    /// probes' own evaluations (not in the run's counters). `None` where
    /// [`DynamicModel::solve_nystrom`] is `None`.
    fn solve_nystrom_separated(
        &self,
        _end: f64,
        _grid: OutputGrid,
        _settings: &SolverSettings,
        _marks: &[f64],
        _probes: &[f64],
    ) -> Option<Result<CarriedRun<N>>> {
        None
    }
}

/// A run with its separation carried along ([`DynamicModel::solve_nystrom_separated`]):
/// the solution, the separation at the probes, and the probes' evaluations.
pub type CarriedRun<const N: usize> = (Solution<N>, Vec<CarriedSample<N>>, u64);

/// DPRKN12 at `settings`' rtol and step budget, with their atol (of λ and λ̇) carried
/// over to ξ and ξ̇ ([`NystromForm::absolute_tolerance_scale`]), and the degree-9
/// Hermite interpolant.
fn nystrom_settings(form: &NystromForm, settings: &SolverSettings) -> NystromSettings {
    NystromSettings {
        method: NystromMethod::Dprkn12,
        rtol: settings.rtol,
        atol: settings.atol * form.absolute_tolerance_scale(),
        max_steps: settings.max_steps,
        fixed_step: None,
        dense: DenseOutput::Hermite,
    }
}

/// Equi-biaxial design quantities, from the 1-DOF model.
fn equibiaxial_design(model: &DeaModel, voltage: f64) -> DesignQuantities {
    DesignQuantities {
        prestress_pa: model.prestress(),
        dead_load_pa: model.dead_load(),
        natural_frequency_hz: model.natural_frequency_hz(),
        critical_voltage_v: model.critical_voltage(),
        dynamic_pull_in_voltage_v: model.dynamic_pull_in_voltage(),
        natural_frequency_at_v0_hz: model.natural_frequency_under_bias_hz(voltage),
    }
}

impl DynamicModel<2> for DeaModel {
    const GENERAL_BIAXIAL: bool = false;

    fn from_case(case: &Case) -> Result<Self> {
        case.model().map(DeaModel::tabulated)
    }
    /// DPRKN12 in ξ with the degree-9 Hermite interpolant (turning points, marks and
    /// the output grid from it), at the settings' rtol and step budget, and their atol
    /// (of λ and λ̇) carried over to ξ and ξ̇ ([`NystromForm::absolute_tolerance_scale`]).
    fn solve_nystrom(
        &self,
        end: f64,
        grid: OutputGrid,
        settings: &SolverSettings,
        marks: &[f64],
    ) -> Option<Result<Solution<2>>> {
        Some(NystromForm::new(self).and_then(|form| {
            let nystrom = nystrom_settings(&form, settings);
            form.tabulated().solve(end, grid, &nystrom, marks)
        }))
    }
    /// As [`DynamicModel::solve_nystrom`], with [`NystromForm::solve_separated`].
    fn solve_nystrom_separated(
        &self,
        end: f64,
        grid: OutputGrid,
        settings: &SolverSettings,
        marks: &[f64],
        probes: &[f64],
    ) -> Option<Result<CarriedRun<2>>> {
        Some(NystromForm::new(self).and_then(|form| {
            let nystrom = nystrom_settings(&form, settings);
            let separation = initial_separation(&self.separation_weights());
            form.tabulated()
                .solve_separated(end, grid, &nystrom, marks, probes, separation)
        }))
    }
    fn initial_state(&self) -> [f64; 2] {
        DeaModel::initial_state(self)
    }
    #[inline]
    fn thickness_stretch(&self, y: &[f64; 2]) -> (f64, f64) {
        (y[0], y[1])
    }
    fn in_plane_stretches(&self, y: &[f64; 2]) -> (f64, f64) {
        let l = 1.0 / y[0].sqrt();
        (l, l)
    }
    fn kinetic_energy(&self, y: &[f64; 2]) -> f64 {
        DeaModel::kinetic_energy(self, y[0], y[1])
    }
    fn total_energy(&self, y: &[f64; 2], w: f64) -> f64 {
        DeaModel::total_energy(self, y[0], y[1], w)
    }
    fn dissipated_energy(&self, _y: &[f64; 2]) -> Option<f64> {
        None
    }
    fn local_frequency_hz(&self, lambda: f64) -> f64 {
        DeaModel::local_frequency_hz(self, lambda)
    }
    fn design_quantities(&self, voltage: f64) -> DesignQuantities {
        equibiaxial_design(self, voltage)
    }
}

impl<const N: usize> DynamicModel<N> for Viscoelastic<N> {
    const GENERAL_BIAXIAL: bool = false;

    fn from_case(case: &Case) -> Result<Self> {
        with_branches(&case.model()?)
    }
    fn initial_state(&self) -> [f64; N] {
        Viscoelastic::initial_state(self)
    }
    #[inline]
    fn thickness_stretch(&self, y: &[f64; N]) -> (f64, f64) {
        (y[0], y[1])
    }
    fn in_plane_stretches(&self, y: &[f64; N]) -> (f64, f64) {
        let l = 1.0 / y[0].sqrt();
        (l, l)
    }
    fn kinetic_energy(&self, y: &[f64; N]) -> f64 {
        self.model().kinetic_energy(y[0], y[1])
    }
    fn total_energy(&self, y: &[f64; N], w: f64) -> f64 {
        Viscoelastic::total_energy(self, y, w)
    }
    fn dissipated_energy(&self, y: &[f64; N]) -> Option<f64> {
        Some(y[N - 1])
    }
    fn local_frequency_hz(&self, lambda: f64) -> f64 {
        self.model().local_frequency_hz(lambda)
    }
    fn design_quantities(&self, voltage: f64) -> DesignQuantities {
        equibiaxial_design(self.model(), voltage)
    }
}

impl DynamicModel<4> for BiaxialModel {
    const GENERAL_BIAXIAL: bool = true;

    fn from_case(case: &Case) -> Result<Self> {
        case.biaxial_model()
    }
    fn initial_state(&self) -> [f64; 4] {
        BiaxialModel::initial_state(self)
    }
    #[inline]
    fn thickness_stretch(&self, y: &[f64; 4]) -> (f64, f64) {
        BiaxialModel::thickness(y)
    }
    fn in_plane_stretches(&self, y: &[f64; 4]) -> (f64, f64) {
        (y[0], y[1])
    }
    fn kinetic_energy(&self, y: &[f64; 4]) -> f64 {
        BiaxialModel::kinetic_energy(self, y)
    }
    fn total_energy(&self, y: &[f64; 4], w: f64) -> f64 {
        BiaxialModel::total_energy(self, y, w)
    }
    fn dissipated_energy(&self, _y: &[f64; 4]) -> Option<f64> {
        None
    }
    /// The ring about the rest state: the 2-DOF model has no closed-form local
    /// stiffness.
    fn local_frequency_hz(&self, _lambda: f64) -> f64 {
        self.natural_frequency_hz()
    }
    fn design_quantities(&self, _voltage: f64) -> DesignQuantities {
        DesignQuantities {
            prestress_pa: self.prestress().0,
            dead_load_pa: self.dead_loads().0,
            natural_frequency_hz: self.natural_frequency_hz(),
            critical_voltage_v: None,
            dynamic_pull_in_voltage_v: None,
            natural_frequency_at_v0_hz: None,
        }
    }
}

impl DynamicModel<6> for Circuit {
    const GENERAL_BIAXIAL: bool = false;

    fn from_case(case: &Case) -> Result<Self> {
        Circuit::new(&case.model()?, &case.circuit)
    }
    fn initial_state(&self) -> [f64; 6] {
        Circuit::initial_state(self)
    }
    #[inline]
    fn thickness_stretch(&self, y: &[f64; 6]) -> (f64, f64) {
        (y[0], y[1])
    }
    fn in_plane_stretches(&self, y: &[f64; 6]) -> (f64, f64) {
        let l = 1.0 / y[0].sqrt();
        (l, l)
    }
    fn kinetic_energy(&self, y: &[f64; 6]) -> f64 {
        self.model().kinetic_energy(y[0], y[1])
    }
    /// T + U_mech + ½𝓔q²λ² − 𝒲 whatever w: the source's work is a state, so that
    /// with [`DynamicModel::dissipated_energy`] this is conserved under any drive.
    fn total_energy(&self, y: &[f64; 6], _w: f64) -> f64 {
        self.energy_less_work(y)
    }
    fn dissipated_energy(&self, y: &[f64; 6]) -> Option<f64> {
        Some(y[4] + y[5])
    }
    /// The faster of the mechanical ring at λ and the circuit's 1/(2πRC(λ)): what a
    /// fixed step must resolve.
    fn local_frequency_hz(&self, lambda: f64) -> f64 {
        let electrical = 1.0 / (2.0 * std::f64::consts::PI * self.time_constant(lambda));
        self.model().local_frequency_hz(lambda).max(electrical)
    }
    fn design_quantities(&self, voltage: f64) -> DesignQuantities {
        equibiaxial_design(self.model(), voltage)
    }
    fn electrical(&self, y: &[f64; 6], w: f64) -> Option<(f64, f64)> {
        Some(Circuit::electrical(self, y, w))
    }
    fn circuit_report(&self, y: &[f64; 6]) -> Option<CircuitReport> {
        Some(self.report(y))
    }
}

/// The viscoelastic system of `model`, whose branch count must be N − 3.
fn with_branches<const N: usize>(model: &DeaModel) -> Result<Viscoelastic<N>> {
    Viscoelastic::new(model).ok_or_else(|| {
        Error::invalid(
            "maxwell branches",
            &model.maxwell().len().to_string(),
            "internal: state size does not match the branch count",
        )
    })
}

/// Work to do with the model of a case, whatever its type and state size.
pub trait ModelVisitor {
    /// What the work produces.
    type Output;

    /// Does the work with `model`, the model of `case` ([`DynamicModel::from_case`]
    /// rebuilds one for a variant of the case, e.g. at another drive frequency).
    fn visit<M: DynamicModel<N>, const N: usize>(
        self,
        case: &Case,
        model: M,
    ) -> Result<Self::Output>;
}

/// Builds the model of `case` ([`Case::model_kind`]) and runs `visitor` on it:
/// [`BiaxialModel`] (N = 4) when λ₀ᵧ ≠ λ₀ₓ, [`Circuit`] (N = 6) with a source resistance, else [`DeaModel`]
/// (N = 2) for an elastic material or
/// [`Viscoelastic`] with N = k + 3 for k = 1…[`MaxwellBranch::MAX_BRANCHES`]
/// branches.
pub fn dispatch<V: ModelVisitor>(case: &Case, visitor: V) -> Result<V::Output> {
    match case.model_kind() {
        ModelKind::Biaxial => return visitor.visit(case, BiaxialModel::from_case(case)?),
        ModelKind::Circuit => return visitor.visit(case, Circuit::from_case(case)?),
        ModelKind::Elastic | ModelKind::Viscoelastic => {}
    }
    let model = case.model()?;
    match model.maxwell().len() {
        0 => visitor.visit(case, model.tabulated()),
        1 => visitor.visit(case, with_branches::<4>(&model)?),
        2 => visitor.visit(case, with_branches::<5>(&model)?),
        3 => visitor.visit(case, with_branches::<6>(&model)?),
        4 => visitor.visit(case, with_branches::<7>(&model)?),
        k => Err(Error::out_of_range(
            "maxwell branches",
            k as f64,
            &format!("at most {}", MaxwellBranch::MAX_BRANCHES),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::solver::{solve, OutputGrid, SolverSettings, Termination};
    use crate::physics::drive::{Drive, Waveform};
    use crate::physics::material::{ConstitutiveLaw, InvariantModel, Material};
    use approx::assert_relative_eq;

    /// The state size and kind of the model dispatched, and the energy balance
    /// T + U + 𝒟 along its run under a constant voltage (undamped: conserved).
    struct Balance;

    impl ModelVisitor for Balance {
        type Output = (usize, bool, f64);

        fn visit<M: DynamicModel<N>, const N: usize>(
            self,
            case: &Case,
            model: M,
        ) -> Result<(usize, bool, f64)> {
            let grid = OutputGrid::covering(case.duration, case.output_step)?;
            let s = SolverSettings {
                rtol: 1e-12,
                atol: 1e-14,
                ..SolverSettings::default()
            };
            let sol = solve(&model, model.initial_state(), case.duration, grid, &s)?;
            assert_eq!(sol.termination, Termination::Completed);
            let energy = |y: &[f64; N]| {
                model.total_energy(y, 1.0) + model.dissipated_energy(y).unwrap_or(0.0)
            };
            let e0 = energy(&sol.states[0]);
            let drift = sol
                .states
                .iter()
                .map(|y| (energy(y) - e0).abs() / e0.abs())
                .fold(0.0, f64::max);
            // λ read through the trait is the observed quantity of the solver.
            for y in &sol.states {
                assert_eq!(model.thickness_stretch(y).0, model.observed(y));
                let (l1, l2) = model.in_plane_stretches(y);
                assert_relative_eq!(
                    l1 * l2 * model.thickness_stretch(y).0,
                    1.0,
                    max_relative = 1e-12
                );
            }
            Ok((N, M::GENERAL_BIAXIAL, drift))
        }
    }

    fn dc_case() -> Case {
        let mut c = Case::paper_baseline();
        c.drive = Drive::new(Waveform::Dc, 3e3, 10.0).unwrap();
        c.duration = 0.05;
        c
    }

    #[test]
    fn dispatch_picks_the_model_and_every_model_keeps_its_energy() {
        let (n, general, drift) = dispatch(&dc_case(), Balance).unwrap();
        assert_eq!((n, general), (2, false));
        assert!(drift < 1e-8, "elastic drift {drift}");

        let mut c = dc_case();
        c.prestretch_y = Some(1.4);
        let (n, general, drift) = dispatch(&c, Balance).unwrap();
        assert_eq!((n, general), (4, true));
        assert!(drift < 1e-8, "biaxial drift {drift}");

        let mut c = dc_case();
        c.circuit.source_resistance = 1e5;
        c.circuit.leakage_conductivity = 1e-12;
        let (n, general, drift) = dispatch(&c, Balance).unwrap();
        assert_eq!((n, general), (6, false));
        assert!(drift < 1e-8, "circuit drift {drift}");

        let nh = |mu| InvariantModel::NeoHookean { shear_modulus: mu };
        for k in 1..=MaxwellBranch::MAX_BRANCHES {
            let mut c = dc_case();
            c.material = Material::new(
                "ve",
                1000.0,
                4.7,
                8.85e-12,
                ConstitutiveLaw::Invariant(nh(2e4)),
            )
            .unwrap()
            .with_maxwell(
                (0..k)
                    .map(|j| MaxwellBranch::new(nh(1e4), 0.01 * (j + 1) as f64).unwrap())
                    .collect(),
            )
            .unwrap();
            let (n, general, drift) = dispatch(&c, Balance).unwrap();
            assert_eq!((n, general), (k + 3, false));
            assert!(drift < 1e-7, "{k} branches: drift {drift}");
        }
    }
}
