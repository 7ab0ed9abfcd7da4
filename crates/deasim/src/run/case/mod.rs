//! A run's input: the [`Case`] (SI), its checks ([`Case::validate`],
//! [`check_limits`], [`plausibility`]), and the one key/value vocabulary of the CLI's
//! flags, case TOML files and study files ([`keys`], [`CaseBuilder`]).
//!
//! Keys are the `deasim simulate` flag names; `_` and `-` are interchangeable
//! (`output_step` = `output-step`). Values are plain SI numbers or unit strings
//! (this table is [`keys::markdown_table`], tested equal):
//!
//! | key | meaning | unit | default |
//! |---|---|---|---|
//! | `material` | Material: VHB4910, PDMS-SC1, PDMS-SC2 or a material TOML file. | — | VHB4910 |
//! | `prestretch` | Equi-biaxial pre-stretch ratio λp (>= 1). | — | 1.6 |
//! | `prestretch_y` | Pre-stretch along y when it differs from --prestretch (then along x): the two-degree-of-freedom general biaxial model. | — | equi-biaxial |
//! | `length` | Half-length L0 of the 2L0 x 2L0 film (the one-eighth model's; --film-length gives the side). | m | 40mm |
//! | `film_length` | Side 2L0 of the whole square film (instead of --length). | m | 80mm |
//! | `thickness` | Half-thickness H0 of the film, 2H0 thick before pre-stretch (the one-eighth model's; --film-thickness gives the whole). | m | 1mm |
//! | `film_thickness` | Thickness 2H0 of the whole film before pre-stretch (instead of --thickness). | m | 2mm |
//! | `voltage` | Voltage amplitude V0 of the one-eighth model, 2V0 across the film (--film-voltage gives the voltage across the film). | V | 10kV |
//! | `film_voltage` | Voltage amplitude 2V0 across the whole film (instead of --voltage). | V | 20kV |
//! | `frequency` | Drive frequency. | Hz | 10Hz |
//! | `waveform` | sine, square, triangle, sawtooth or dc. | — | sine |
//! | `preload` | dead-load (pre-stretch held by constant forces) or released. | — | dead-load |
//! | `duration` | Simulated time. | s | max(5s, 3/f) |
//! | `solver` | auto (dprkn12 where it applies, else dop853), rk4 (fixed step, the paper's), dopri5, dop853 (adaptive) or dprkn12 (adaptive Runge–Kutta–Nyström in the film's constant-mass coordinate; undamped elastic films behind an ideal source only; its speed: the benchmark report). | — | auto |
//! | `dt` | Step of rk4. | s | 1e-5 |
//! | `rtol` | Relative tolerance of the adaptive solvers. | — | 1e-11 |
//! | `atol` | Absolute tolerance of the adaptive solvers. | — | 1e-13 |
//! | `output_step` | Spacing of the output grid. | s | 1e-4 |
//! | `spectrum_window` | Spectrum window: rect or hann. | — | rect |
//! | `spectrum_start` | Start of the time range the spectrum uses. | s | 0 |
//! | `max_steps` | Step budget of the solver. | — | 1e8 |
//! | `damping_ratio` | Viscous damping ratio relative to the linearised natural frequency. | — | 0 |
//! | `damping_coefficient` | Viscous damping coefficient c in 1/s (−c·dλ/dt in the acceleration), instead of --damping-ratio. | 1/s | 0 |
//! | `breakdown_field` | Breakdown field E_B0 (true field at λ = 1; 30MV/m), instead of the material's: the limit of the breakdown margin. | V/m | the material's (none for the presets) |
//! | `breakdown_field_exponent` | k of the stretch-dependent breakdown field E_B = E_B0·λ^(−k) (λ the thickness stretch), instead of the material's. | — | the material's (0) |
//! | `rupture_stretch` | In-plane stretch at which the film tears, instead of the material's (a Gent law also fails at its lock). | — | the material's (none for the presets) |
//! | `permittivity_exponent` | β of a stretch-dependent permittivity ε(λ) = ε·λ^β (λ the thickness stretch; β from −1 to 1), instead of the material's. | — | the material's (0: constant) |
//! | `source_resistance` | Output resistance R of the voltage source (1MOhm): the film, a capacitor C(λ), charges through it (time constant RC); 0 is the paper's ideal source. | Ohm | 0 |
//! | `leakage_conductivity` | Leakage conductivity σ0 of the elastomer (1e-14S/m): charge leaks through the film at the rate σ/ε; needs --source-resistance. | S/m | 0 |
//! | `leakage_field` | E_σ of a field-dependent leakage σ = σ0·exp(E/E_σ) (40MV/m), E the magnitude of the true field. | V/m | none (σ constant) |
//! | `load_mass` | Mass moving with each of the film's four edges (5g): a lumped load, alike in both in-plane directions. | kg | 0 |
//! | `load_stiffness` | Stiffness of a linear spring on each edge (1kN/m), resisting its displacement from the pre-stretched state. | N/m | 0 |
//! | `load_force` | Constant outward force on each edge (0.1N) on top of the dead load that holds the pre-stretch, from t = 0 (negative: inwards). | N | 0 |
//! | `lyapunov` | Regime analysis (largest Lyapunov exponent, periodic/quasi-periodic/chaotic): estimate (a second run at rtol 1e-6; carried along the run itself, at its tolerances, when dprkn12 runs the case), precise (at the case's own tolerance) or off. | — | estimate |

mod builder;
mod combine;
pub mod keys;

pub use builder::{canonical_key, is_plain_number, CaseBuilder, RawValue, CASE_KEYS};
pub use combine::{Feature, ModelKind, Refusal, DPRKN12_OBSTACLES, REFUSED};
pub use keys::{KeyDef, KeyValue, Kind, KEYS};

use crate::base::error::{require_positive, Error, Result};
use crate::numerics::solver::{Method, OutputGrid, SolverSettings};
use crate::numerics::spectrum::Window;
use crate::physics::biaxial::BiaxialModel;
use crate::physics::circuit::CircuitSettings;
use crate::physics::drive::{Drive, Waveform};
use crate::physics::material::Material;
use crate::physics::model::{DeaModel, Geometry, Preload};
use crate::physics::prestretch::validate_prestretch;
use crate::run::indicators::IndicatorSettings;
use crate::run::regime::LyapunovMode;

/// Everything that defines one run. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The elastomer.
    pub material: Material,
    /// Equi-biaxial pre-stretch λₚ ≥ 1.
    pub prestretch: f64,
    /// Half-length L₀ and half-thickness H₀.
    pub geometry: Geometry,
    /// Waveform, amplitude V₀ (one-eighth-model voltage) and frequency.
    pub drive: Drive,
    /// How the pre-stretch is held.
    pub preload: Preload,
    /// Simulated time, s.
    pub duration: f64,
    /// Solver and tolerances.
    pub solver: SolverSettings,
    /// Output grid spacing, s.
    pub output_step: f64,
    /// Window of the spectrum.
    pub spectrum_window: Window,
    /// Start of the spectrum's time range, s (default 0: the whole run).
    pub spectrum_start: f64,
    /// Viscous damping ratio ζ ≥ 0 (default 0: the paper's undamped model).
    pub damping_ratio: f64,
    /// Viscous damping coefficient c ≥ 0, 1/s (−cλ̇ in λ̈), instead of a ratio;
    /// at most one of the two is non-zero.
    pub damping_coefficient: f64,
    /// Pre-stretch λ₀ᵧ along y when it differs from `prestretch` (λ₀ₓ): the
    /// two-degree-of-freedom model of [`crate::physics::biaxial`]. `None`: equi-biaxial.
    pub prestretch_y: Option<f64>,
    /// Indicator definitions.
    pub indicator_settings: IndicatorSettings,
    /// How the run's regime is analysed ([`crate::run::regime`]).
    pub lyapunov: LyapunovMode,
    /// The source's resistance and the film's leakage ([`crate::physics::circuit`]); the
    /// default is the paper's ideal voltage source.
    pub circuit: CircuitSettings,
    /// The load on the film's edges ([`crate::physics::model::Load`]); the default is none.
    pub load: crate::physics::model::Load,
}

/// The refusal of `solver = dprkn12` for a case with `what`.
pub(crate) fn dprkn12_refusal(what: &str) -> Error {
    Error::invalid(
        "solver",
        "dprkn12",
        &format!("integrates the undamped elastic equi-biaxial film behind an ideal source only (in its constant-mass coordinate, where the acceleration does not depend on λ̇), and this case has {what}: use dop853, or auto (which chooses dop853 here)"),
    )
}

/// Fewest output samples per drive period: fewer alias the drive in the trajectory
/// and the spectrum (the response, at 2f, then has fewer than 5 per period).
pub const MIN_SAMPLES_PER_PERIOD: f64 = 10.0;

impl Case {
    /// The method that runs: the case's own, with [`Method::Auto`] resolved to
    /// [`Method::Dprkn12`] where the case allows it ([`Case::nystrom_obstacle`]) and to
    /// [`Method::Dop853`] otherwise.
    pub fn method(&self) -> Method {
        match self.solver.method {
            Method::Auto if self.nystrom_obstacle().is_none() => Method::Dprkn12,
            Method::Auto => Method::Dop853,
            m => m,
        }
    }

    /// The solver settings that run: [`Case::solver`] with [`Case::method`].
    pub fn solver_settings(&self) -> SolverSettings {
        SolverSettings {
            method: self.method(),
            ..self.solver
        }
    }

    /// The paper's baseline: VHB4910, λₚ = 1.6, L₀ = 40 mm, H₀ = 1 mm, V₀ = 10 kV,
    /// f = 10 Hz, sine, dead load, 5 s; the solver chosen automatically
    /// ([`Method::Auto`]: DPRKN12 for this film; rtol 1e-11, atol 1e-13), output every
    /// 0.1 ms.
    pub fn paper_baseline() -> Case {
        let drive = Drive::new(Waveform::Sine, 10.0e3, 10.0).expect("baseline drive is valid");
        Case {
            material: Material::vhb4910(),
            prestretch: 1.6,
            geometry: Geometry::new(0.04, 0.001).expect("baseline geometry is valid"),
            drive,
            preload: Preload::DeadLoad,
            duration: Case::default_duration(&drive),
            solver: SolverSettings {
                method: Method::Auto,
                ..SolverSettings::default()
            },
            output_step: 1e-4,
            spectrum_window: Window::Rectangular,
            spectrum_start: 0.0,
            damping_ratio: 0.0,
            damping_coefficient: 0.0,
            prestretch_y: None,
            indicator_settings: IndicatorSettings::default(),
            lyapunov: LyapunovMode::Estimate,
            circuit: CircuitSettings::default(),
            load: crate::physics::model::Load::default(),
        }
    }

    /// Default duration max(5 s, 3/f): at least three drive periods.
    pub fn default_duration(drive: &Drive) -> f64 {
        match drive.period() {
            Some(p) => (3.0 * p).max(5.0),
            None => 5.0,
        }
    }

    /// Checks every parameter and their combinations.
    pub fn validate(&self) -> Result<()> {
        check_limits(self)?;
        validate_prestretch(self.prestretch)?;
        if self.damping_ratio != 0.0 && self.damping_coefficient != 0.0 {
            return Err(Error::invalid(
                "damping_coefficient",
                &self.damping_coefficient.to_string(),
                "give damping_ratio or damping_coefficient, not both",
            ));
        }
        if !(self.damping_coefficient.is_finite() && self.damping_coefficient >= 0.0) {
            return Err(Error::out_of_range(
                "damping_coefficient",
                self.damping_coefficient,
                "must be a finite number >= 0 (1/s)",
            ));
        }
        if let Some(y) = self.prestretch_y {
            if !(y.is_finite() && y >= 1.0) {
                return Err(Error::out_of_range(
                    "prestretch_y",
                    y,
                    "must be a finite number >= 1",
                ));
            }
        }
        self.circuit.validate()?;
        self.check_combinations()?;
        if self.model_kind() == ModelKind::Biaxial {
            // The two-degree-of-freedom model's own checks (damping, branches).
            self.biaxial_model()?;
        }
        if self.solver.method == Method::Dprkn12 {
            if let Some(what) = self.nystrom_obstacle() {
                return Err(dprkn12_refusal(what));
            }
        }
        require_positive("duration", self.duration)?;
        require_positive("output_step", self.output_step)?;
        self.solver.validate()?;
        if self.output_step > self.duration {
            return Err(Error::out_of_range(
                "output_step",
                self.output_step,
                &format!("must not exceed the duration {} s", self.duration),
            ));
        }
        if self.solver.method == Method::Rk4 && self.output_step < self.solver.dt * (1.0 - 1e-9) {
            return Err(Error::out_of_range(
                "output_step",
                self.output_step,
                &format!(
                    "must be at least dt = {} s (and a whole multiple of it) with solver rk4",
                    self.solver.dt
                ),
            ));
        }
        if !(self.spectrum_start.is_finite()
            && self.spectrum_start >= 0.0
            && self.spectrum_start < self.duration)
        {
            return Err(Error::out_of_range(
                "spectrum_start",
                self.spectrum_start,
                &format!("must be in [0, duration = {} s)", self.duration),
            ));
        }
        let s = &self.indicator_settings;
        let in_unit = |x: f64| x > 0.0 && x < 1.0;
        if !(in_unit(s.settling_band) && in_unit(s.dc_window_fraction)) {
            return Err(Error::out_of_range(
                "indicator settings",
                s.settling_band,
                "settling band and DC window fraction must be in (0, 1)",
            ));
        }
        if self.solver.method == Method::Rk4 {
            let steps = (self.duration / self.solver.dt).ceil();
            if steps > self.solver.max_steps as f64 {
                return Err(Error::out_of_range(
                    "dt",
                    self.solver.dt,
                    &format!(
                        "gives {steps:.3e} RK4 steps over {} s, more than max_steps = {}: use a larger dt or raise max_steps",
                        crate::base::error::number(self.duration),
                        self.solver.max_steps
                    ),
                ));
            }
        }
        if let Some(p) = self.drive.period() {
            if p < MIN_SAMPLES_PER_PERIOD * self.output_step * (1.0 - 1e-9) {
                return Err(Error::out_of_range(
                    "output_step",
                    self.output_step,
                    &format!(
                        "gives fewer than {MIN_SAMPLES_PER_PERIOD} samples per drive period (1/f = {p:e} s), so trajectory and spectrum would alias the drive: use output_step ≤ {:e} s{}",
                        p / (2.0 * MIN_SAMPLES_PER_PERIOD),
                        {
                            // The finer grid must also fit the output-point limit.
                            let longest = crate::numerics::solver::MAX_OUTPUT_POINTS * p / (2.0 * MIN_SAMPLES_PER_PERIOD);
                            if self.duration > longest {
                                format!(" with a duration ≤ {longest:.3e} s (at most {:e} output points)", crate::numerics::solver::MAX_OUTPUT_POINTS)
                            } else {
                                String::new()
                            }
                        }
                    ),
                ));
            }
        }
        let grid = OutputGrid::covering(self.duration, self.output_step)?;
        if grid.len < 3 {
            return Err(Error::out_of_range(
                "duration",
                self.duration,
                &format!(
                    "gives {} output samples at output_step = {} s; the indicators need at least 3",
                    grid.len,
                    crate::base::error::number(self.output_step)
                ),
            ));
        }
        Ok(())
    }

    /// The value of case key `key` ([`KEYS`]; any spelling, see [`canonical_key`]),
    /// SI; `None` for a key that is not in the table.
    pub fn value(&self, key: &str) -> Option<KeyValue> {
        let number = KeyValue::Number;
        let name = |s: &str| KeyValue::Name(s.to_string());
        Some(match canonical_key(key).as_str() {
            "material" => name(self.material.name()),
            "prestretch" => number(self.prestretch),
            "prestretch_y" => self.prestretch_y.map_or(KeyValue::Unset, number),
            "length" => number(self.geometry.half_length()),
            "film_length" => number(2.0 * self.geometry.half_length()),
            "thickness" => number(self.geometry.half_thickness()),
            "film_thickness" => number(2.0 * self.geometry.half_thickness()),
            "voltage" => number(self.drive.amplitude()),
            "film_voltage" => number(2.0 * self.drive.amplitude()),
            "frequency" => number(self.drive.frequency()),
            "waveform" => name(self.drive.waveform().name()),
            "preload" => name(self.preload.name()),
            "duration" => number(self.duration),
            "solver" => name(self.solver.method.name()),
            "dt" => number(self.solver.dt),
            "rtol" => number(self.solver.rtol),
            "atol" => number(self.solver.atol),
            "output_step" => number(self.output_step),
            "spectrum_window" => name(self.spectrum_window.name()),
            "spectrum_start" => number(self.spectrum_start),
            "max_steps" => KeyValue::Count(self.solver.max_steps),
            "damping_ratio" => number(self.damping_ratio),
            "damping_coefficient" => number(self.damping_coefficient),
            "breakdown_field" => self
                .material
                .limits()
                .breakdown_field()
                .map_or(KeyValue::Unset, number),
            "breakdown_field_exponent" => number(self.material.limits().breakdown_field_exponent()),
            "rupture_stretch" => self
                .material
                .limits()
                .rupture_stretch()
                .map_or(KeyValue::Unset, number),
            "permittivity_exponent" => number(self.material.permittivity_exponent()),
            "source_resistance" => number(self.circuit.source_resistance),
            "leakage_conductivity" => number(self.circuit.leakage_conductivity),
            "leakage_field" => self.circuit.leakage_field.map_or(KeyValue::Unset, number),
            "load_mass" => number(self.load.mass),
            "load_stiffness" => number(self.load.stiffness),
            "load_force" => number(self.load.force),
            "lyapunov" => name(self.lyapunov.name()),
            _ => return None,
        })
    }

    /// Every key of [`KEYS`] with its value in this case, in table order.
    pub fn key_values(&self) -> Vec<(&'static KeyDef, KeyValue)> {
        KEYS.iter()
            .map(|k| {
                (
                    k,
                    self.value(k.name)
                        .expect("every key of the table has a value"),
                )
            })
            .collect()
    }

    /// λ₀ᵧ when the pre-stretch is not equi-biaxial (λ₀ᵧ ≠ λ₀ₓ).
    pub fn biaxial_y(&self) -> Option<f64> {
        self.prestretch_y.filter(|&y| y != self.prestretch)
    }

    /// The dynamic model of this case (equi-biaxial; see [`Case::biaxial_model`]).
    pub fn model(&self) -> Result<DeaModel> {
        let model = DeaModel::new(
            &self.material,
            self.geometry,
            self.prestretch,
            self.preload,
            self.drive,
        )?
        .with_load(self.load)?;
        if self.damping_coefficient != 0.0 {
            model.with_damping_rate(self.damping_coefficient)
        } else {
            model.with_damping_ratio(self.damping_ratio)
        }
    }
}

impl Case {
    /// The two-degree-of-freedom model of a case with λ₀ᵧ ≠ λ₀ₓ.
    pub fn biaxial_model(&self) -> Result<BiaxialModel> {
        let ly = self.prestretch_y.unwrap_or(self.prestretch);
        if self.damping_ratio != 0.0 || self.damping_coefficient != 0.0 {
            return Err(Error::invalid(
                if self.damping_ratio != 0.0 {
                    "damping_ratio"
                } else {
                    "damping_coefficient"
                },
                &self.damping_ratio.max(self.damping_coefficient).to_string(),
                "viscous damping is supported with equi-biaxial pre-stretch only",
            ));
        }
        BiaxialModel::new(
            &self.material,
            self.geometry,
            (self.prestretch, ly),
            self.preload,
            self.drive,
        )
    }
}

/// Hard limits on the size of a film, m: from a nanometre to a kilometre (beyond them
/// the numbers only overflow; the plausible range is much narrower, see
/// [`plausibility`]).
pub const LENGTH_LIMITS: (f64, f64) = (1e-9, 1e3);
/// Hard limit on |V0|, V.
pub const MAX_VOLTAGE: f64 = 1e9;
/// Hard limit on the drive frequency, Hz.
pub const MAX_FREQUENCY: f64 = 1e9;
/// Hard limit on the damping ratio ζ.
pub const MAX_DAMPING_RATIO: f64 = 100.0;
/// Hard limit on the damping coefficient c, 1/s.
pub const MAX_DAMPING_COEFFICIENT: f64 = 1e9;
/// Checks what [`Case::validate`] does not: both pre-stretch ratios in
/// [1, [`crate::physics::prestretch::MAX_PRESTRETCH`]], a Gent law that does not lock before
/// them ([`Material::check_prestretch`]), L0 and H0 within [`LENGTH_LIMITS`],
/// |V0| ≤ [`MAX_VOLTAGE`], f ≤ [`MAX_FREQUENCY`], ζ ≤ [`MAX_DAMPING_RATIO`],
/// c ≤ [`MAX_DAMPING_COEFFICIENT`] (the tolerances: [`crate::numerics::solver::SolverSettings::validate`]).
/// Part of [`Case::validate`], so of [`CaseBuilder::build`] and every run.
pub fn check_limits(case: &Case) -> Result<()> {
    crate::physics::prestretch::validate_prestretch(case.prestretch)?;
    if let Some(y) = case.prestretch_y {
        crate::physics::prestretch::validate_prestretch(y).map_err(|e| match e {
            Error::OutOfRange {
                value, expected, ..
            } => Error::OutOfRange {
                name: "prestretch_y".into(),
                value,
                expected,
            },
            other => other,
        })?;
    }
    let (lo, hi) = LENGTH_LIMITS;
    for (name, x) in [
        ("length", case.geometry.half_length()),
        ("thickness", case.geometry.half_thickness()),
    ] {
        if !(lo..=hi).contains(&x) {
            return Err(Error::out_of_range(
                name,
                x,
                "must be between 1e-9 m and 1e3 m (plain numbers are metres: 40mm, 1um)",
            ));
        }
    }
    for (name, x, most, words) in [
        ("load_mass", case.load.mass, 1e6, "at most 1e6 kg"),
        (
            "load_stiffness",
            case.load.stiffness,
            1e12,
            "at most 1e12 N/m",
        ),
        (
            "load_force",
            case.load.force.abs(),
            1e9,
            "|load_force| at most 1e9 N",
        ),
    ] {
        if x.is_nan() || x > most {
            return Err(Error::out_of_range(
                name,
                if name == "load_force" {
                    case.load.force
                } else {
                    x
                },
                &format!("must be {words}"),
            ));
        }
    }
    let v0 = case.drive.amplitude();
    if v0.abs() > MAX_VOLTAGE {
        return Err(Error::out_of_range(
            "voltage",
            v0,
            "|V0| must be at most 1e9 V (1 GV)",
        ));
    }
    if case.damping_ratio > MAX_DAMPING_RATIO {
        return Err(Error::out_of_range(
            "damping_ratio",
            case.damping_ratio,
            "must be at most 100 (ζ = 1 is already critically damped)",
        ));
    }
    if case.damping_coefficient > MAX_DAMPING_COEFFICIENT {
        return Err(Error::out_of_range(
            "damping_coefficient",
            case.damping_coefficient,
            "must be at most 1e9 1/s",
        ));
    }
    // atol and rtol: SolverSettings::validate (one definition of each limit).
    let f = case.drive.frequency();
    if case.drive.waveform().is_periodic() && f > MAX_FREQUENCY {
        return Err(Error::out_of_range(
            "frequency",
            f,
            "must be at most 1e9 Hz (1 GHz)",
        ));
    }
    case.material
        .check_prestretch(case.prestretch, case.biaxial_y())
}

/// A value that is accepted but outside the range a dielectric elastomer actuator
/// plausibly has: most often a plain number meant with a unit (`--length 40` is
/// 40 m). Data, not text: the CLI prints it, a study summary lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// The key (`length`, `thickness`, `voltage`, `frequency`, `source_resistance`).
    pub key: &'static str,
    /// The value, SI.
    pub value: f64,
    /// Its SI unit (`m`, `V`, `Hz`).
    pub unit: &'static str,
    /// What is plausible, in words (`the plausible range of a DEA film's half-length
    /// L0 (0.1 mm – 1 m)`).
    pub message: String,
    /// The value with the unit the user probably meant (`40mm`), when the number
    /// was typed without one.
    pub suggestion: Option<String>,
}

impl Warning {
    /// The same warning told in the whole film's terms, for a value given by its
    /// whole-film key ([`keys::FILM_KEYS`]): `film_length` = 2L₀ against twice the
    /// plausible range, and so on. Other warnings are returned as they are.
    pub fn in_film_terms(self) -> Warning {
        let Some(film) = keys::film_key(self.key) else {
            return self;
        };
        let value = 2.0 * self.value;
        let (message, range, units): (&str, (f64, f64), &[(&str, f64)]) = match self.key {
            "length" => (
                "the plausible range of a DEA film's side 2L0 (0.2 mm – 2 m)",
                (2.0 * PLAUSIBLE_LENGTH.0, 2.0 * PLAUSIBLE_LENGTH.1),
                &[("mm", 1e-3), ("um", 1e-6)],
            ),
            "thickness" => (
                "the plausible range of a DEA film's thickness 2H0 (0.2 µm – 20 mm)",
                (2.0 * PLAUSIBLE_THICKNESS.0, 2.0 * PLAUSIBLE_THICKNESS.1),
                &[("mm", 1e-3), ("um", 1e-6)],
            ),
            _ => (
                "the plausible range of the voltage across a DEA film (|2V0| >= 200 V; DEAs need kilovolts)",
                (2.0 * PLAUSIBLE_MIN_VOLTAGE, 2e6),
                &[("kV", 1e3)],
            ),
        };
        let suggestion = self.suggestion.as_ref().and_then(|_| {
            units
                .iter()
                .find(|(_, scale)| (range.0..=range.1).contains(&(value.abs() * scale)))
                .map(|(u, _)| format!("{}{u}", crate::base::error::number(value)))
        });
        Warning {
            key: film,
            value,
            unit: self.unit,
            message: message.into(),
            suggestion,
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} = {} {} is outside {}",
            self.key,
            crate::base::error::number(self.value),
            self.unit,
            self.message
        )?;
        if let Some(s) = &self.suggestion {
            write!(f, ": plain numbers are SI; did you mean {s}?")?;
        }
        Ok(())
    }
}

/// Plausible half-length L0, m.
pub const PLAUSIBLE_LENGTH: (f64, f64) = (1e-4, 1.0);
/// Plausible half-thickness H0, m.
pub const PLAUSIBLE_THICKNESS: (f64, f64) = (1e-7, 1e-2);
/// Smallest plausible non-zero voltage amplitude |V0|, V.
pub const PLAUSIBLE_MIN_VOLTAGE: f64 = 100.0;
/// Largest plausible drive frequency, Hz.
pub const PLAUSIBLE_MAX_FREQUENCY: f64 = 1e4;

/// The values of `case` outside the plausible range of a DEA: L0 ∉
/// [`PLAUSIBLE_LENGTH`], H0 ∉ [`PLAUSIBLE_THICKNESS`], 0 < |V0| <
/// [`PLAUSIBLE_MIN_VOLTAGE`], f > [`PLAUSIBLE_MAX_FREQUENCY`]. Each warning suggests
/// the unit that would bring a plain number into range (`40` m → `40mm`); use
/// [`CaseBuilder::plausibility`] to keep suggestions only for values typed without a
/// unit. The case is still valid: this is advice, not an error.
pub fn plausibility(case: &Case) -> Vec<Warning> {
    let mut out = Vec::new();
    // The first of `units` (symbol, SI per unit) that brings x into [lo, hi].
    let suggest = |x: f64, (lo, hi): (f64, f64), units: &[(&str, f64)]| {
        units
            .iter()
            .find(|(_, scale)| (lo..=hi).contains(&(x * scale)))
            .map(|(u, _)| format!("{}{u}", crate::base::error::number(x)))
    };
    let l0 = case.geometry.half_length();
    if !(PLAUSIBLE_LENGTH.0..=PLAUSIBLE_LENGTH.1).contains(&l0) {
        out.push(Warning {
            key: "length",
            value: l0,
            unit: "m",
            message: "the plausible range of a DEA film's half-length L0 (0.1 mm – 1 m)".into(),
            suggestion: suggest(l0, PLAUSIBLE_LENGTH, &[("mm", 1e-3), ("um", 1e-6)]),
        });
    }
    let h0 = case.geometry.half_thickness();
    if !(PLAUSIBLE_THICKNESS.0..=PLAUSIBLE_THICKNESS.1).contains(&h0) {
        out.push(Warning {
            key: "thickness",
            value: h0,
            unit: "m",
            message: "the plausible range of a DEA film's half-thickness H0 (0.1 µm – 10 mm)"
                .into(),
            suggestion: suggest(h0, PLAUSIBLE_THICKNESS, &[("mm", 1e-3), ("um", 1e-6)]),
        });
    }
    let v0 = case.drive.amplitude();
    if v0 != 0.0 && v0.abs() < PLAUSIBLE_MIN_VOLTAGE {
        out.push(Warning {
            key: "voltage",
            value: v0,
            unit: "V",
            message:
                "the plausible range of a DEA drive amplitude (|V0| >= 100 V; DEAs need kilovolts)"
                    .into(),
            suggestion: suggest(v0.abs(), (PLAUSIBLE_MIN_VOLTAGE, 1e6), &[("kV", 1e3)]).map(|s| {
                if v0 < 0.0 {
                    format!("-{s}")
                } else {
                    s
                }
            }),
        });
    }
    let f = case.drive.frequency();
    if f > PLAUSIBLE_MAX_FREQUENCY {
        out.push(Warning {
            key: "frequency",
            value: f,
            unit: "Hz",
            message: "the plausible range of a DEA drive frequency (at most 10 kHz)".into(),
            suggestion: None,
        });
    }
    let r = case.circuit.source_resistance;
    if r > 0.0 && r < PLAUSIBLE_MIN_RESISTANCE {
        out.push(Warning {
            key: "source_resistance",
            value: r,
            unit: "Ohm",
            message: "the plausible range of a high-voltage supply's output resistance (>= 1 kOhm; below it the source is all but ideal: mOhm is milliohm, MOhm megaohm)".into(),
            suggestion: None,
        });
    }
    out
}

/// Smallest plausible source resistance, Ω (`1mOhm` is a milliohm: a user who meant
/// `1MOhm` is warned).
pub const PLAUSIBLE_MIN_RESISTANCE: f64 = 1e3;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The table in this module's documentation is the one the key table writes.
    #[test]
    fn the_documented_table_is_the_key_table() {
        let documented: String = include_str!("mod.rs")
            .lines()
            .take_while(|l| l.starts_with("//!"))
            .filter_map(|l| l.strip_prefix("//! "))
            .filter(|l| l.starts_with('|'))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_eq!(documented, keys::markdown_table());
    }

    /// Each key set to its documented default builds the baseline's value.
    #[test]
    fn every_key_round_trips_from_its_documented_default() {
        let base = Case::paper_baseline();
        for k in KEYS {
            let written = match k.name {
                // Defaults in words: the values they stand for at the baseline.
                "duration" => "5s",
                "breakdown_field_exponent" | "permittivity_exponent" => "0",
                // Unset by default (the presets have no limits of their own).
                "breakdown_field" | "rupture_stretch" | "leakage_field" => {
                    assert_eq!(base.value(k.name), Some(KeyValue::Unset), "{}", k.name);
                    continue;
                }
                "prestretch_y" => {
                    assert_eq!(base.value(k.name), Some(KeyValue::Unset));
                    "1.6"
                }
                _ => k.default,
            };
            let mut b = CaseBuilder::new();
            b.set(k.flag, &RawValue::Text(written.to_string()), None)
                .unwrap_or_else(|e| panic!("{}: {e}", k.name));
            let case = b.build().unwrap();
            let (got, want) = (case.value(k.name).unwrap(), base.value(k.name).unwrap());
            match (got, want) {
                (KeyValue::Number(g), KeyValue::Number(w)) => {
                    assert_relative_eq!(g, w, max_relative = 1e-15)
                }
                (KeyValue::Number(g), KeyValue::Unset) => {
                    assert_eq!(k.name, "prestretch_y");
                    assert_relative_eq!(g, base.prestretch);
                }
                (g, w) => assert_eq!(g, w, "{}", k.name),
            }
        }
        assert_eq!(base.key_values().len(), KEYS.len());
        assert_eq!(base.value("no_such_key"), None);
        assert_eq!(
            base.value("output-step"),
            Some(KeyValue::Number(base.output_step))
        );
    }
}
