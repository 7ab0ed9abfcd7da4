//! The records of one simulation: `trajectory.csv` (t, λ, λ̇, V and, for the 2-DOF
//! model, λ₁, λ₂; for an equi-biaxial run the whole film's edge displacement,
//! thickness, area strain, capacitance, charge, current and power), `spectrum.csv` (single-sided amplitude of λ − mean against
//! frequency) and `indicators.json` (the five indicators As, Mp, Ts, λmax, λmin, the
//! run's status, the linearised fₙ, and the resolved case in SI units, so that a run
//! can be repeated exactly).

use crate::cells::{display, exponent};
use crate::error::{io, Error, Result};
use crate::folder::{write_atomic, write_atomic_with};
use deasim::analysis::response::{FrequencyResponse, ResponsePoint};
use deasim::physics::material::{ConstitutiveLaw, Hyperelastic, InvariantModel, Material};
use deasim::physics::model::DeaModel;
use deasim::physics::statics::StaticCurve;
use deasim::run::case::Case;
use deasim::run::physical::Columns;
use deasim::run::simulate::{RunStatus, Simulation, Trajectory};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};

/// Writes the CSV file `path` of `columns` under `header` (values in `{:e}`, the
/// shortest form that reads back to the same bits), streamed: the text is never
/// held whole in memory.
fn write_csv(path: &Path, header: &[&str], columns: &[&[f64]]) -> Result<()> {
    write_atomic_with(path, |out| {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(header)?;
        let rows = columns.first().map_or(0, |c| c.len());
        let mut record = Vec::with_capacity(columns.len());
        for i in 0..rows {
            record.clear();
            record.extend(columns.iter().map(|c| format!("{:e}", c[i])));
            w.write_record(&record)?;
        }
        w.flush()
    })
}

/// The whole film's state at every sample of an equi-biaxial run
/// ([`deasim::run::physical::series`]); `None` for a biaxial run.
pub fn physical_columns(case: &Case, tr: &Trajectory) -> Option<Columns> {
    deasim::run::physical::series(
        case,
        &deasim::run::physical::Series {
            time: &tr.time,
            lambda: &tr.lambda,
            dlambda_dt: &tr.dlambda_dt,
            voltage: &tr.voltage,
            electrical: tr.electrical.as_ref().map(|[p, i]| (&p[..], &i[..])),
        },
    )
}

/// `trajectory.csv`'s columns, name and values in the file's order: t, λ, λ̇ and
/// the source's V (one-eighth model); λ₁, λ₂ of a biaxial run; the electrode
/// voltage behind a source resistance; then the whole film's `physical` columns
/// (SI, names ending in their unit; the circuit's current is `current_a`).
pub fn trajectory_columns<'a>(
    tr: &'a Trajectory,
    physical: Option<&'a Columns>,
) -> Vec<(&'static str, &'a [f64])> {
    let mut out: Vec<(&str, &[f64])> = vec![
        ("t", &tr.time),
        ("lambda", &tr.lambda),
        ("dlambda_dt", &tr.dlambda_dt),
        ("voltage", &tr.voltage),
    ];
    if let Some([l1, l2]) = &tr.in_plane {
        out.extend([("lambda_1", &l1[..]), ("lambda_2", &l2[..])]);
    }
    if let Some([phi, current]) = &tr.electrical {
        out.push(("electrode_voltage", phi));
        if physical.is_none() {
            out.push(("current_a", current));
        }
    }
    out.extend(physical.map(Columns::named).unwrap_or_default());
    out
}

/// Writes trajectory.csv, spectrum.csv and indicators.json into `dir`.
pub fn write_simulation(dir: &Path, case: &Case, sim: &Simulation) -> Result<Vec<PathBuf>> {
    fs::create_dir_all(dir).map_err(io("cannot create output folder", dir))?;
    let tr = &sim.trajectory;
    let mut written = Vec::new();
    let path = dir.join("trajectory.csv");
    let physical = physical_columns(case, tr);
    let (header, columns): (Vec<&str>, Vec<&[f64]>) = trajectory_columns(tr, physical.as_ref())
        .into_iter()
        .unzip();
    write_csv(&path, &header, &columns)?;
    written.push(path);
    let path = dir.join("spectrum.csv");
    let (f, a) = sim.spectrum.as_ref().map_or((&[][..], &[][..]), |s| {
        (&s.frequencies[..], &s.amplitudes[..])
    });
    write_csv(&path, &["frequency_hz", "amplitude"], &[f, a])?;
    written.push(path);
    if let Some(r) = sim.regime.as_ref().filter(|r| !r.strobes.is_empty()) {
        // The stroboscopic (Poincaré) section of the regime analysis: λ, λ̇ at t = jT.
        let path = dir.join("stroboscopic.csv");
        let t: Vec<f64> = r.strobes.iter().map(|s| s.time).collect();
        let l: Vec<f64> = r.strobes.iter().map(|s| s.lambda).collect();
        let v: Vec<f64> = r.strobes.iter().map(|s| s.rate).collect();
        write_csv(&path, &["t", "lambda", "dlambda_dt"], &[&t, &l, &v])?;
        written.push(path);
    }
    let path = dir.join("indicators.json");
    let mut text = serde_json::to_string_pretty(&indicators_json(case, sim))
        .map_err(|e| Error::encode("indicators.json", e))?;
    text.push('\n');
    write_atomic(&path, text.as_bytes())?;
    written.push(path);
    Ok(written)
}

/// A material's constitutive law in `indicators.json` (`"model"` names it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model")]
#[non_exhaustive]
pub enum LawRecord {
    /// Ogden: W = Σ (μᵢ/αᵢ)(λ₁^αᵢ + λ₂^αᵢ + λ₃^αᵢ − 3), Pa.
    #[serde(rename = "ogden")]
    Ogden {
        /// μᵢ, Pa.
        mu: Vec<f64>,
        /// αᵢ.
        alpha: Vec<f64>,
    },
    /// Neo-Hookean: W = (μ/2)(I₁ − 3).
    #[serde(rename = "neo-hookean")]
    NeoHookean {
        /// μ, Pa.
        shear_modulus: f64,
    },
    /// Mooney–Rivlin: W = C₁₀(I₁ − 3) + C₀₁(I₂ − 3).
    #[serde(rename = "mooney-rivlin")]
    MooneyRivlin {
        /// C₁₀, Pa.
        c10: f64,
        /// C₀₁, Pa.
        c01: f64,
    },
    /// Yeoh: W = Σ Cᵢ₀(I₁ − 3)ⁱ.
    #[serde(rename = "yeoh")]
    Yeoh {
        /// C₁₀, Pa.
        c10: f64,
        /// C₂₀, Pa.
        c20: f64,
        /// C₃₀, Pa.
        c30: f64,
    },
    /// Gent: W = −(μ Jlim/2) ln(1 − (I₁ − 3)/Jlim).
    #[serde(rename = "gent")]
    Gent {
        /// μ, Pa.
        shear_modulus: f64,
        /// Jlim.
        jlim: f64,
    },
    /// A law this version does not describe parameter by parameter: its name only.
    #[serde(untagged)]
    Other {
        /// The law's name.
        model: String,
    },
}

impl LawRecord {
    fn of(m: &Material) -> LawRecord {
        match m.law() {
            ConstitutiveLaw::Ogden(o) => LawRecord::Ogden {
                mu: o.terms().iter().map(|t| t.mu).collect(),
                alpha: o.terms().iter().map(|t| t.alpha).collect(),
            },
            ConstitutiveLaw::Invariant(i) => match *i {
                InvariantModel::NeoHookean { shear_modulus } => {
                    LawRecord::NeoHookean { shear_modulus }
                }
                InvariantModel::MooneyRivlin { c10, c01 } => LawRecord::MooneyRivlin { c10, c01 },
                InvariantModel::Yeoh { c10, c20, c30 } => LawRecord::Yeoh { c10, c20, c30 },
                InvariantModel::Gent {
                    shear_modulus,
                    jlim,
                } => LawRecord::Gent {
                    shear_modulus,
                    jlim,
                },
                _ => LawRecord::Other {
                    model: m.law().model_name().to_string(),
                },
            },
            _ => LawRecord::Other {
                model: m.law().model_name().to_string(),
            },
        }
    }
}

/// The spring of a Maxwell branch: its law's name and small-strain shear modulus
/// (and Jlim for a Gent spring).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpringRecord {
    /// The spring's law (`neo-hookean`, `gent`, …).
    pub model: String,
    /// μ, Pa.
    pub shear_modulus: f64,
    /// Jlim of a Gent spring.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jlim: Option<f64>,
}

/// A Maxwell branch: a spring in series with a dashpot of relaxation time τ = η/μ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchRecord {
    /// The spring.
    pub spring: SpringRecord,
    /// τ, s.
    pub relaxation_time_s: f64,
    /// η, Pa·s.
    pub viscosity_pa_s: f64,
}

/// A resolved material (SI units), as written in `indicators.json` and study files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MaterialRecord {
    /// Name (preset or file).
    pub name: String,
    /// ρ, kg/m³.
    pub density: f64,
    /// εᵣ.
    pub relative_permittivity: f64,
    /// ε₀, F/m.
    pub vacuum_permittivity: f64,
    /// Small-strain shear modulus μ, Pa.
    pub shear_modulus_pa: f64,
    /// The hyperelastic law of the equilibrium spring.
    pub law: LawRecord,
    /// The Maxwell branches (empty: elastic).
    pub maxwell: Vec<BranchRecord>,
    /// The breakdown field E_B0, V/m (absent: none given; the fingerprint of a
    /// material without limits is what it was before they existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breakdown_field_v_per_m: Option<f64>,
    /// k of E_B = E_B0·λ^(−k) (absent: 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breakdown_field_exponent: Option<f64>,
    /// The rupture stretch given (in-plane; absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rupture_stretch: Option<f64>,
    /// β of a stretch-dependent permittivity ε = ε₀εᵣ·λ^β (absent: 0, constant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub permittivity_exponent: Option<f64>,
}

impl From<&Material> for MaterialRecord {
    fn from(m: &Material) -> MaterialRecord {
        MaterialRecord {
            name: m.name().to_string(),
            density: m.density(),
            relative_permittivity: m.relative_permittivity(),
            vacuum_permittivity: m.vacuum_permittivity(),
            shear_modulus_pa: m.law().shear_modulus(),
            law: LawRecord::of(m),
            maxwell: m
                .maxwell()
                .iter()
                .map(|b| BranchRecord {
                    spring: match *b.spring() {
                        InvariantModel::Gent {
                            shear_modulus,
                            jlim,
                        } => SpringRecord {
                            model: "gent".into(),
                            shear_modulus,
                            jlim: Some(jlim),
                        },
                        s => SpringRecord {
                            model: s.name().into(),
                            shear_modulus: s.shear_modulus(),
                            jlim: None,
                        },
                    },
                    relaxation_time_s: b.relaxation_time(),
                    viscosity_pa_s: b.viscosity(),
                })
                .collect(),
            breakdown_field_v_per_m: m.limits().breakdown_field(),
            breakdown_field_exponent: Some(m.limits().breakdown_field_exponent())
                .filter(|k| *k != 0.0),
            rupture_stretch: m.limits().rupture_stretch(),
            permittivity_exponent: Some(m.permittivity_exponent()).filter(|b| *b != 0.0),
        }
    }
}

/// A resolved case (SI units; the keys of `deasim simulate` with their unit in the
/// name), so that a run can be repeated exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseJson {
    /// The material.
    pub material: MaterialRecord,
    /// λₚ (along x for the 2-DOF model).
    pub prestretch: f64,
    /// L₀, m.
    pub length_m: f64,
    /// H₀, m.
    pub thickness_m: f64,
    /// V₀ (one-eighth model), V.
    pub voltage_v: f64,
    /// f, Hz.
    pub frequency_hz: f64,
    /// `sine`, `square`, `triangle`, `sawtooth`, `dc`.
    pub waveform: String,
    /// `dead-load` or `released`.
    pub preload: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Output grid spacing, s.
    pub output_step_s: f64,
    /// The method that ran: `rk4`, `dopri5`, `dop853` or `dprkn12` (`solver = auto`
    /// resolved, [`deasim::run::case::Case::method`]).
    pub solver: String,
    /// RK4 step, s.
    pub dt_s: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Step budget.
    pub max_steps: u64,
    /// `rect` or `hann`.
    pub spectrum_window: String,
    /// Start of the spectrum's range, s.
    pub spectrum_start_s: f64,
    /// ζ.
    pub damping_ratio: f64,
    /// c, 1/s.
    pub damping_coefficient_per_s: f64,
    /// λₚ along y (the 2-DOF biaxial model), if different.
    pub prestretch_y: Option<f64>,
    /// The breakdown field E_B0 of the material (a case key may set it), V/m.
    #[serde(default)]
    pub breakdown_field_v_per_m: Option<f64>,
    /// k of E_B = E_B0·λ^(−k).
    #[serde(default)]
    pub breakdown_field_exponent: f64,
    /// The rupture stretch given (in-plane).
    #[serde(default)]
    pub rupture_stretch: Option<f64>,
    /// β of the permittivity ε(λ) = ε·λ^β (0: constant).
    #[serde(default)]
    pub permittivity_exponent: f64,
    /// The source's resistance R, Ω (0: an ideal source).
    #[serde(default)]
    pub source_resistance_ohm: f64,
    /// The film's leakage conductivity σ₀, S/m.
    #[serde(default)]
    pub leakage_conductivity_s_per_m: f64,
    /// E_σ of σ = σ₀·exp(|E|/E_σ), V/m (`None`: σ constant).
    #[serde(default)]
    pub leakage_field_v_per_m: Option<f64>,
    /// The regime analysis mode (`estimate`, `precise`, `off`).
    pub lyapunov: String,
    /// The whole film's side 2L₀, m.
    #[serde(default)]
    pub film_length_m: f64,
    /// The whole film's thickness 2H₀ before pre-stretch, m.
    #[serde(default)]
    pub film_thickness_m: f64,
    /// The voltage amplitude 2V₀ across the whole film, V.
    #[serde(default)]
    pub film_voltage_v: f64,
    /// The mass moving with each edge, kg.
    #[serde(default)]
    pub load_mass_kg: f64,
    /// The stiffness of each edge's spring, N/m.
    #[serde(default)]
    pub load_stiffness_n_per_m: f64,
    /// The constant outward force on each edge, N.
    #[serde(default)]
    pub load_force_n: f64,
}

impl From<&Case> for CaseJson {
    fn from(case: &Case) -> CaseJson {
        CaseJson {
            material: MaterialRecord::from(&case.material),
            prestretch: case.prestretch,
            length_m: case.geometry.half_length(),
            thickness_m: case.geometry.half_thickness(),
            voltage_v: case.drive.amplitude(),
            frequency_hz: case.drive.frequency(),
            waveform: case.drive.waveform().name().into(),
            preload: case.preload.name().into(),
            duration_s: case.duration,
            output_step_s: case.output_step,
            solver: case.method().name().into(),
            dt_s: case.solver.dt,
            rtol: case.solver.rtol,
            atol: case.solver.atol,
            max_steps: case.solver.max_steps,
            spectrum_window: case.spectrum_window.name().into(),
            spectrum_start_s: case.spectrum_start,
            damping_ratio: case.damping_ratio,
            damping_coefficient_per_s: case.damping_coefficient,
            prestretch_y: case.prestretch_y,
            breakdown_field_v_per_m: case.material.limits().breakdown_field(),
            breakdown_field_exponent: case.material.limits().breakdown_field_exponent(),
            rupture_stretch: case.material.limits().rupture_stretch(),
            permittivity_exponent: case.material.permittivity_exponent(),
            source_resistance_ohm: case.circuit.source_resistance,
            leakage_conductivity_s_per_m: case.circuit.leakage_conductivity,
            leakage_field_v_per_m: case.circuit.leakage_field,
            lyapunov: case.lyapunov.name().into(),
            film_length_m: 2.0 * case.geometry.half_length(),
            film_thickness_m: 2.0 * case.geometry.half_thickness(),
            film_voltage_v: 2.0 * case.drive.amplitude(),
            load_mass_kg: case.load.mass,
            load_stiffness_n_per_m: case.load.stiffness,
            load_force_n: case.load.force,
        }
    }
}

/// Minimum, mean and maximum over the attractor's periods.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpreadRecord {
    /// Smallest.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Largest.
    pub max: f64,
}

impl From<deasim::run::regime::Spread> for SpreadRecord {
    fn from(s: deasim::run::regime::Spread) -> Self {
        SpreadRecord {
            min: s.min,
            mean: s.mean,
            max: s.max,
        }
    }
}

/// The attractor's statistics over the periods of the measurement window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttractorRecord {
    /// Periods measured.
    pub periods: usize,
    /// Their length, s.
    pub period_s: f64,
    /// As of each period.
    pub steady_amplitude: SpreadRecord,
    /// λmax of each period.
    pub lambda_max: SpreadRecord,
    /// λmin of each period.
    pub lambda_min: SpreadRecord,
}

/// The regime analysis of a run ([`deasim::run::regime`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegimeRecord {
    /// k of a periodic regime's k-cycle.
    pub period_multiple: Option<usize>,
    /// Half-width of λ₁'s 95 % confidence interval, 1/s.
    pub lyapunov_half_width_per_s: Option<f64>,
    /// λ₁ times the window: e-foldings of the separation.
    pub e_folds: Option<f64>,
    /// The window over which λ₁ and the statistics were measured, s.
    pub window_s: Option<[f64; 2]>,
    /// Largest return distance of the stroboscopic cycle, in units of the amplitude.
    pub cycle_error: Option<f64>,
    /// The smallest exponent the analysis tells from its solver's drift, 1/s.
    pub lyapunov_resolution_per_s: f64,
    /// The attractor's statistics.
    pub attractor: Option<AttractorRecord>,
    /// Why the regime is undetermined or its run ended early.
    pub note: Option<String>,
    /// The tangent run's solver and tolerances (`dop853 rtol 1e-6 atol 1e-8`; `dprkn12
    /// rtol 1e-11 atol 1e-13, carried along the run` for a separation that rode along
    /// the run itself).
    pub solver: String,
    /// The tangent run's right-hand-side evaluations (carried along the run: only
    /// those the analysis added, at the ends of its segments).
    pub rhs_evaluations: u64,
}

impl RegimeRecord {
    /// The record of `r`, analysed with `settings`.
    pub fn new(
        r: &deasim::run::regime::RegimeAnalysis,
        settings: &deasim::run::regime::RegimeSettings,
    ) -> Self {
        let s = settings.lyapunov.solver;
        RegimeRecord {
            period_multiple: r.regime.multiple(),
            lyapunov_half_width_per_s: r.lyapunov.map(|l| l.half_width),
            e_folds: r.lyapunov.map(|l| l.e_folds()),
            window_s: r.lyapunov.map(|l| [l.window.0, l.window.1]),
            cycle_error: r.cycle_error,
            lyapunov_resolution_per_s: r.resolution,
            attractor: r.attractor.map(|a| AttractorRecord {
                periods: a.periods,
                period_s: a.period,
                steady_amplitude: a.steady_amplitude.into(),
                lambda_max: a.lambda_max.into(),
                lambda_min: a.lambda_min.into(),
            }),
            note: r.note.clone(),
            solver: format!(
                "{} rtol {:e} atol {:e}{}",
                s.method,
                s.rtol,
                s.atol,
                if r.carried {
                    ", carried along the run"
                } else {
                    ""
                }
            ),
            rhs_evaluations: r.stats.rhs_evaluations,
        }
    }
}

/// Where a failed run left the domain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureRecord {
    /// t, s.
    pub time: f64,
    /// λ there.
    pub lambda: f64,
    /// λ̇ there, 1/s.
    pub dlambda_dt: f64,
}

/// The electrical side of a run through a source resistance
/// ([`deasim::physics::circuit::CircuitReport`]; energies of the whole film at the end of
/// the run, J).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircuitRecord {
    /// τ = RC(λ₀), s.
    pub time_constant_s: f64,
    /// C(λ₀) of the whole film, F.
    pub capacitance_f: f64,
    /// Work done by the source, J.
    pub source_work_j: f64,
    /// Energy in the film's field, J.
    pub electrical_energy_j: f64,
    /// Loss in the source resistance, J.
    pub resistive_loss_j: f64,
    /// Loss by leakage and viscous damping, J.
    pub leakage_and_damping_loss_j: f64,
}

/// The failure limits of a run ([`deasim::physics::envelope::LimitReport`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimitsRecord {
    /// The first limit crossed (`breakdown`, `rupture`, `tension_loss`, `pull_in`),
    /// `None`: none.
    pub first_limit: Option<String>,
    /// When, s.
    pub first_limit_time_s: Option<f64>,
    /// Every limit crossed with its first time, earliest first.
    pub crossings: Vec<CrossingRecord>,
    /// Largest true field |V|/(H₀λ), V/m.
    pub peak_true_field_v_per_m: f64,
    /// When, s.
    pub peak_true_field_time_s: f64,
    /// 1 − max Ẽ/E_B (`None`: no breakdown field).
    pub breakdown_margin: Option<f64>,
    /// 1 − max λ₁/λ_r (`None`: no rupture stretch).
    pub rupture_margin: Option<f64>,
    /// Smallest in-plane true stress, Pa (`None`: not computed for this model).
    pub min_in_plane_stress_pa: Option<f64>,
    /// When, s.
    pub min_in_plane_stress_time_s: Option<f64>,
    /// 1 − |V₀|/V_c (static pull-in).
    pub static_pull_in_margin: Option<f64>,
    /// 1 − |V₀|/V_d (dynamic pull-in of a step).
    pub dynamic_pull_in_margin: Option<f64>,
}

/// One limit crossed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrossingRecord {
    /// Its name.
    pub limit: String,
    /// First time, s.
    pub time_s: f64,
}

impl From<&deasim::physics::envelope::LimitReport> for LimitsRecord {
    fn from(r: &deasim::physics::envelope::LimitReport) -> Self {
        LimitsRecord {
            first_limit: r.first().map(|c| c.limit.name().into()),
            first_limit_time_s: r.first().map(|c| c.time),
            crossings: r
                .crossings
                .iter()
                .map(|c| CrossingRecord {
                    limit: c.limit.name().into(),
                    time_s: c.time,
                })
                .collect(),
            peak_true_field_v_per_m: r.peak_true_field_v_per_m,
            peak_true_field_time_s: r.peak_true_field_time_s,
            breakdown_margin: r.breakdown_margin,
            rupture_margin: r.rupture_margin,
            min_in_plane_stress_pa: r.min_in_plane_stress_pa,
            min_in_plane_stress_time_s: r.min_in_plane_stress_time_s,
            static_pull_in_margin: r.static_pull_in_margin,
            dynamic_pull_in_margin: r.dynamic_pull_in_margin,
        }
    }
}

/// A spectral peak.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakRecord {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Single-sided amplitude of λ − mean.
    pub amplitude: f64,
}

/// The work of the solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverStatsRecord {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
}

/// `indicators.json`: the five indicators (As, Mp, Ts, λmax, λmin; `None` for a
/// failed run), the run's status and its linearised quantities, and the case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndicatorsJson {
    /// As: half the peak-to-peak λ over the steady window.
    pub steady_amplitude: Option<f64>,
    /// Mp, % (clamped at 0; `None` when undefined).
    pub overshoot_percent: Option<f64>,
    /// Mp before its clamp at 0.
    pub overshoot_signed_percent: Option<f64>,
    /// Ts, s (`None`: does not settle within the run).
    pub settling_time: Option<f64>,
    /// λmax over the run.
    pub lambda_max: Option<f64>,
    /// λmin over the run.
    pub lambda_min: Option<f64>,
    /// Dominant frequency of the spectrum, Hz.
    pub dominant_frequency_hz: Option<f64>,
    /// Nominal pre-stress s(λₚ), Pa.
    pub prestress_pa: f64,
    /// `ok`, `pull-in`, `collapsed`, `unstable`, ….
    pub status: String,
    /// The status in words, for a failed run.
    pub status_detail: Option<String>,
    /// Static pull-in voltage, V.
    pub critical_voltage_v: Option<f64>,
    /// Whether |V₀| exceeds it.
    pub exceeds_critical_voltage: bool,
    /// Dynamic pull-in voltage of a step from the pre-stretched state (energy
    /// method), V.
    pub dynamic_pull_in_voltage_v: Option<f64>,
    /// The failure limits along the run.
    pub limits: LimitsRecord,
    /// Where a failed run left the domain.
    pub failure: Option<FailureRecord>,
    /// A note on the indicators (e.g. Mp undefined).
    pub note: Option<String>,
    /// Caveats of a completed run.
    pub warnings: Vec<String>,
    /// Centre of the steady oscillation.
    pub steady_center: Option<f64>,
    /// The steady window [t₀, t₁], s.
    pub steady_window_s: Option<[f64; 2]>,
    /// Dead load P, Pa.
    pub dead_load_pa: f64,
    /// Linearised fₙ at rest, Hz.
    pub natural_frequency_hz: f64,
    /// Linearised fₙ at the static state under V₀, Hz.
    pub natural_frequency_at_v0_hz: Option<f64>,
    /// Energy dissipated by damping and dashpots (and a circuit's resistance and
    /// leakage), whole film, J.
    pub dissipated_energy_j: Option<f64>,
    /// The electrical side of a run through a source resistance (absent for an
    /// ideal source).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circuit: Option<CircuitRecord>,
    /// What the run means for the whole film, SI ([`deasim::run::physical`]; absent for a
    /// biaxial run or one without indicators).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physical: Option<PhysicalRecord>,
    /// Bin width of the spectrum, Hz.
    pub spectrum_resolution_hz: Option<f64>,
    /// Up to 8 largest peaks above 1e-3 of the largest.
    pub spectrum_peaks: Option<Vec<PeakRecord>>,
    /// The solver's work.
    pub solver_stats: SolverStatsRecord,
    /// The dynamic regime (`periodic`, `quasi_periodic`, `chaotic`, `steady`,
    /// `transient`, `undetermined`; `None`: not analysed).
    pub regime: Option<String>,
    /// The largest Lyapunov exponent λ₁, 1/s.
    pub largest_lyapunov_exponent_per_s: Option<f64>,
    /// How the regime was decided.
    pub regime_analysis: Option<RegimeRecord>,
    /// The resolved case.
    pub case: CaseJson,
    /// The version of deasim that wrote the file.
    pub deasim_version: String,
}

impl IndicatorsJson {
    /// The record of a simulation of `case`.
    pub fn new(case: &Case, sim: &Simulation) -> IndicatorsJson {
        let ind = sim.indicators.as_ref();
        IndicatorsJson {
            steady_amplitude: ind.map(|i| i.steady_amplitude),
            overshoot_percent: ind.and_then(|i| i.overshoot_percent),
            overshoot_signed_percent: ind.and_then(|i| i.overshoot_signed_percent),
            settling_time: ind.and_then(|i| i.settling_time),
            lambda_max: ind.map(|i| i.lambda_max),
            lambda_min: ind.map(|i| i.lambda_min),
            dominant_frequency_hz: sim.dominant.map(|p| p.frequency_hz),
            prestress_pa: sim.prestress_pa,
            status: sim.status.name().into(),
            status_detail: sim.status_detail(case.drive.amplitude()),
            critical_voltage_v: sim.critical_voltage_v,
            exceeds_critical_voltage: sim.exceeds_critical_voltage,
            dynamic_pull_in_voltage_v: sim.dynamic_pull_in_voltage_v,
            limits: LimitsRecord::from(&sim.limits),
            failure: match sim.status {
                RunStatus::Ok => None,
                RunStatus::Failed {
                    time,
                    lambda,
                    dlambda_dt,
                    ..
                } => Some(FailureRecord {
                    time,
                    lambda,
                    dlambda_dt,
                }),
            },
            note: ind.and_then(|i| i.note.clone()),
            warnings: sim.warnings.clone(),
            steady_center: ind.map(|i| i.steady_center),
            steady_window_s: ind.map(|i| [i.steady_window.0, i.steady_window.1]),
            dead_load_pa: sim.dead_load_pa,
            natural_frequency_hz: sim.natural_frequency_hz,
            natural_frequency_at_v0_hz: sim.natural_frequency_at_v0_hz,
            dissipated_energy_j: sim.dissipated_energy_j,
            circuit: sim.circuit.map(|c| CircuitRecord {
                time_constant_s: c.time_constant_s,
                capacitance_f: c.capacitance_f,
                source_work_j: c.source_work_j,
                electrical_energy_j: c.electrical_energy_j,
                resistive_loss_j: c.resistive_loss_j,
                leakage_and_damping_loss_j: c.leakage_and_damping_loss_j,
            }),
            physical: sim.physical.as_ref().map(PhysicalRecord::from),
            spectrum_resolution_hz: sim.spectrum.as_ref().map(|s| s.resolution()),
            spectrum_peaks: sim.spectrum.as_ref().map(|s| {
                s.peaks(8, 1e-3)
                    .iter()
                    .map(|p| PeakRecord {
                        frequency_hz: p.frequency_hz,
                        amplitude: p.amplitude,
                    })
                    .collect()
            }),
            solver_stats: SolverStatsRecord {
                rhs_evaluations: sim.stats.rhs_evaluations,
                accepted_steps: sim.stats.accepted_steps,
                rejected_steps: sim.stats.rejected_steps,
            },
            regime: sim.regime.as_ref().map(|r| r.regime.name().into()),
            largest_lyapunov_exponent_per_s: sim
                .regime
                .as_ref()
                .and_then(|r| r.lyapunov)
                .map(|l| l.exponent),
            regime_analysis: sim
                .regime
                .as_ref()
                .map(|r| RegimeRecord::new(r, &deasim::run::simulate::regime_settings(case))),
            case: CaseJson::from(case),
            deasim_version: env!("CARGO_PKG_VERSION").into(),
        }
    }
}

/// indicators.json's `physical`: the whole film in SI units ([`deasim::run::physical`]).
/// Every value is the whole film's (energies, charge and current too), named with
/// its unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhysicalRecord {
    /// "whole film": the convention of every value here.
    pub convention: String,
    /// Thickness at rest (pre-stretched, unpowered), m.
    pub film_thickness_m: f64,
    /// Steady amplitude of the thickness, m.
    pub film_thickness_amplitude_m: f64,
    /// Side at rest, m.
    pub side_length_m: f64,
    /// Steady peak-to-peak displacement of one edge, m.
    pub stroke_m: f64,
    /// Steady amplitude of the area strain relative to the rest state, %.
    pub area_strain_percent: f64,
    /// Capacitance at rest, F.
    pub capacitance_f: f64,
    /// Smallest capacitance over the run, F.
    pub capacitance_min_f: f64,
    /// Largest capacitance over the run, F.
    pub capacitance_max_f: f64,
    /// Largest |charge|, C.
    pub charge_peak_c: f64,
    /// Largest |source current|, A (`null`: a square wave behind an ideal source).
    pub current_peak_a: Option<f64>,
    /// Largest |source power|, W.
    pub power_peak_w: Option<f64>,
    /// Net mean source power over the steady window, W.
    pub power_mean_w: Option<f64>,
    /// Net electrical energy per drive period, J.
    pub energy_per_period_j: Option<f64>,
    /// Energy per period a supply that cannot take energy back delivers, J.
    pub energy_supplied_per_period_j: Option<f64>,
    /// Inward edge force holding the film at its rest size at the peak voltage, N.
    pub blocked_force_n: f64,
    /// Static edge displacement at the peak voltage without a load, m.
    pub free_stroke_m: Option<f64>,
    /// Effective mass per edge (film and load) in the edge coordinate, kg.
    pub effective_mass_kg: f64,
    /// Effective stiffness per edge at rest, N/m (fₙ = √(k_eff/m_eff)/2π).
    pub effective_stiffness_n_per_m: f64,
    /// Work delivered to the four edges' loads per drive period, J (`null`: no load).
    pub load_work_per_period_j: Option<f64>,
    /// That work over the energy supplied per period.
    pub efficiency: Option<f64>,
}

impl From<&deasim::run::physical::Physical> for PhysicalRecord {
    fn from(p: &deasim::run::physical::Physical) -> Self {
        PhysicalRecord {
            convention: "whole film".into(),
            film_thickness_m: p.film_thickness_m,
            film_thickness_amplitude_m: p.film_thickness_amplitude_m,
            side_length_m: p.side_length_m,
            stroke_m: p.stroke_m,
            area_strain_percent: p.area_strain_percent,
            capacitance_f: p.capacitance_f,
            capacitance_min_f: p.capacitance_min_f,
            capacitance_max_f: p.capacitance_max_f,
            charge_peak_c: p.charge_peak_c,
            current_peak_a: p.current_peak_a,
            power_peak_w: p.power_peak_w,
            power_mean_w: p.power_mean_w,
            energy_per_period_j: p.energy_per_period_j,
            energy_supplied_per_period_j: p.energy_supplied_per_period_j,
            blocked_force_n: p.blocked_force_n,
            free_stroke_m: p.free_stroke_m,
            effective_mass_kg: p.effective_mass_kg,
            effective_stiffness_n_per_m: p.effective_stiffness_n_per_m,
            load_work_per_period_j: p.load_work_per_period_j,
            efficiency: p.efficiency,
        }
    }
}

fn value(record: impl Serialize) -> Value {
    serde_json::to_value(record).expect("records of finite and non-finite numbers serialise")
}

/// A material as JSON ([`MaterialRecord`]).
pub fn material_json(m: &Material) -> Value {
    value(MaterialRecord::from(m))
}

/// The resolved case as JSON ([`CaseJson`]), so a run can be repeated exactly.
pub fn case_json(case: &Case) -> Value {
    value(CaseJson::from(case))
}

/// indicators.json ([`IndicatorsJson`]).
pub fn indicators_json(case: &Case, sim: &Simulation) -> Value {
    value(IndicatorsJson::new(case, sim))
}

/// One row of `frequency_response.csv`: the up- and down-sweep at one drive frequency f
/// (the Maxwell stress goes as V², so the film responds at 2f).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponseRow {
    /// f, Hz.
    #[serde(serialize_with = "display")]
    pub drive_frequency_hz: f64,
    /// 2f, Hz.
    #[serde(serialize_with = "display")]
    pub response_frequency_hz: f64,
    /// As of the up-sweep (NaN after a failed run).
    #[serde(serialize_with = "exponent")]
    pub up_amplitude: f64,
    /// As of the down-sweep.
    #[serde(serialize_with = "exponent")]
    pub down_amplitude: f64,
    /// Centre of the up-sweep's steady oscillation.
    #[serde(serialize_with = "exponent")]
    pub up_center: f64,
    /// Centre of the down-sweep's.
    #[serde(serialize_with = "exponent")]
    pub down_center: f64,
    /// `ok` or why the up-sweep's run failed.
    pub up_status: &'static str,
    /// `ok` or why the down-sweep's run failed.
    pub down_status: &'static str,
    /// Whether the up-sweep restarted from rest here (the previous run failed).
    pub up_restarted: bool,
    /// Whether the down-sweep did.
    pub down_restarted: bool,
}

/// The largest steady amplitude of one sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPeak {
    /// f, Hz.
    pub drive_frequency_hz: f64,
    /// 2f, Hz.
    pub response_frequency_hz: f64,
    /// As.
    pub amplitude: f64,
}

/// Failed points of each sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedPoints {
    /// Of the up-sweep.
    pub up: usize,
    /// Of the down-sweep.
    pub down: usize,
}

/// `frequency_response.json`: the sweeps' peaks beside the linearised fₙ (expected
/// at f = fₙ/2), the sweep's settings and the case (its frequency and duration null:
/// the sweep sets them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyResponseJson {
    /// Linearised fₙ at rest, Hz.
    pub natural_frequency_hz: f64,
    /// fₙ/2, Hz.
    pub expected_peak_drive_frequency_hz: f64,
    /// Behind a source resistance: the RC corner 1/(2πRC(λ₀)), Hz, the drive
    /// frequency at which the film voltage is down by √2 and a small drive's As by 2
    /// (absent for an ideal source).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rc_corner_drive_frequency_hz: Option<f64>,
    /// The up-sweep's peak (`None`: every point failed).
    pub up_peak: Option<SweepPeak>,
    /// The down-sweep's peak.
    pub down_peak: Option<SweepPeak>,
    /// Failed points.
    pub failed_points: FailedPoints,
    /// Drive frequencies.
    pub points: usize,
    /// Drive periods simulated at each frequency (the last one is measured).
    pub settle_periods: f64,
    /// The output step, s (`None`: 1/200 of each period).
    pub output_step_s: Option<f64>,
    /// The CSV file.
    pub file: String,
    /// The case, with what the sweep replaces null.
    pub case: Value,
}

/// The bytes of `frequency_response.csv` of the sweeps `r`.
pub fn frequency_response_csv(r: &FrequencyResponse) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let bad = |e| Error::encode("frequency_response.csv", e);
    for (u, d) in r.up.iter().zip(&r.down) {
        w.serialize(FrequencyResponseRow {
            drive_frequency_hz: u.drive_frequency_hz,
            response_frequency_hz: 2.0 * u.drive_frequency_hz,
            up_amplitude: u.amplitude,
            down_amplitude: d.amplitude,
            up_center: u.center,
            down_center: d.center,
            up_status: u.status,
            down_status: d.status,
            up_restarted: u.restarted,
            down_restarted: d.restarted,
        })
        .map_err(bad)?;
    }
    w.into_inner()
        .map_err(|e| Error::encode("frequency_response.csv", e.into_error()))
}

/// The `frequency_response.json` record of the sweeps `r` of `case` over `freqs`,
/// naming the CSV file `file`.
pub fn frequency_response_record(
    case: &Case,
    freqs: &[f64],
    r: &FrequencyResponse,
    settle_periods: f64,
    output_step: Option<f64>,
    file: &Path,
) -> Result<FrequencyResponseJson> {
    let peak = |v: &[ResponsePoint]| {
        v.iter()
            .filter(|p| p.ok)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .map(|p| SweepPeak {
                drive_frequency_hz: p.drive_frequency_hz,
                response_frequency_hz: 2.0 * p.drive_frequency_hz,
                amplitude: p.amplitude,
            })
    };
    let failed = |v: &[ResponsePoint]| v.iter().filter(|p| !p.ok).count();
    let fnat = case.model()?.natural_frequency_hz();
    let mut sweep_case = case_json(case);
    if let Some(obj) = sweep_case.as_object_mut() {
        obj.insert("frequency_hz".into(), Value::Null);
        obj.insert("duration_s".into(), Value::Null);
        obj.insert("output_step_s".into(), value(output_step));
    }
    Ok(FrequencyResponseJson {
        natural_frequency_hz: fnat,
        expected_peak_drive_frequency_hz: fnat / 2.0,
        rc_corner_drive_frequency_hz: (case.circuit.source_resistance > 0.0).then(|| {
            let rest = 1.0 / (case.prestretch * case.prestretch);
            let c = deasim::physics::circuit::capacitance(
                case.material.dielectric(),
                case.geometry.half_length(),
                case.geometry.half_thickness(),
                rest,
            );
            1.0 / (2.0 * std::f64::consts::PI * case.circuit.source_resistance * c)
        }),
        up_peak: peak(&r.up),
        down_peak: peak(&r.down),
        failed_points: FailedPoints {
            up: failed(&r.up),
            down: failed(&r.down),
        },
        points: freqs.len(),
        settle_periods,
        output_step_s: output_step,
        file: file.display().to_string(),
        case: sweep_case,
    })
}

/// Writes `frequency_response.csv` and `frequency_response.json` of the sweeps `r` of
/// `case` over the drive frequencies `freqs` into `dir`; returns the CSV's path and the JSON record.
pub fn write_frequency_response(
    dir: &Path,
    case: &Case,
    freqs: &[f64],
    r: &FrequencyResponse,
    settle_periods: f64,
    output_step: Option<f64>,
) -> Result<(PathBuf, FrequencyResponseJson)> {
    let path = dir.join("frequency_response.csv");
    write_atomic(&path, &frequency_response_csv(r)?)?;
    let record = frequency_response_record(case, freqs, r, settle_periods, output_step, &path)?;
    let mut text = serde_json::to_string_pretty(&record)
        .map_err(|e| Error::encode("frequency_response.json", e))?;
    text.push('\n');
    write_atomic(&dir.join("frequency_response.json"), text.as_bytes())?;
    Ok((path, record))
}

/// A valley of the static curve (where a snapped-through film restabilises).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValleyRecord {
    /// Nominal field E = V₀/H₀ there, V/m.
    pub nominal_field_v_per_m: f64,
    /// V₀ = E·H₀ there, V.
    pub voltage_v: f64,
    /// λ there.
    pub lambda: f64,
}

/// What `deasim statics --json` prints: the static pull-in (electromechanical
/// instability) of a design, the first peak of E(λ), with V_c = E_c·H₀, and the
/// linearised fₙ about its rest state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticsJson {
    /// The material's name.
    pub material: String,
    /// λₚ.
    pub prestretch: f64,
    /// `dead-load` or `released`.
    pub preload: String,
    /// H₀, m.
    pub thickness_m: f64,
    /// s(λₚ), Pa.
    pub prestress_pa: f64,
    /// Whether E(λ) has a peak (a pull-in) on the curve.
    pub has_instability: bool,
    /// E_c, V/m.
    pub critical_nominal_field_v_per_m: Option<f64>,
    /// V_c = E_c·H₀ (one-eighth model; 2V_c across the film), V.
    pub critical_voltage_v: Option<f64>,
    /// λ_c.
    pub critical_lambda: Option<f64>,
    /// λ_c^(−1/2).
    pub critical_in_plane_stretch: Option<f64>,
    /// The valleys after a peak.
    pub valleys: Vec<ValleyRecord>,
    /// Dynamic pull-in voltage V_d of a step from the pre-stretched state (energy
    /// method, undamped; `None`: none), V.
    pub dynamic_pull_in_voltage_v: Option<f64>,
    /// E_d = V_d/H₀, V/m.
    pub dynamic_pull_in_nominal_field_v_per_m: Option<f64>,
    /// The barrier's thickness stretch λ_m at V_d (the thinnest the film gets just
    /// below it).
    pub dynamic_pull_in_lambda: Option<f64>,
    /// Linearised fₙ at rest, Hz.
    pub natural_frequency_hz: f64,
    /// λ at rest (no voltage).
    pub rest_lambda: f64,
    /// The actuator's force–stroke line at the case's voltage ([`deasim::run::physical`]).
    pub force_stroke: ForceStrokeRecord,
}

/// The two ends of the force–stroke line at one voltage: whole film, SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceStrokeRecord {
    /// V₀ (one-eighth model), V.
    pub voltage_v: f64,
    /// 2V₀, the voltage across the film, V.
    pub film_voltage_v: f64,
    /// Inward edge force holding the film at its rest size, N.
    pub blocked_force_n: f64,
    /// Static edge displacement without a load, m (`None`: past static pull-in).
    pub free_stroke_m: Option<f64>,
}

impl StaticsJson {
    /// The record of `case`, whose model is `model` and static curve `curve`.
    pub fn new(case: &Case, model: &DeaModel, curve: &StaticCurve) -> StaticsJson {
        let h0 = case.geometry.half_thickness();
        let peak = curve.peaks.first();
        let dynamic = model.dynamic_pull_in();
        StaticsJson {
            material: case.material.name().into(),
            prestretch: case.prestretch,
            preload: case.preload.name().into(),
            thickness_m: h0,
            prestress_pa: model.prestress(),
            has_instability: peak.is_some(),
            critical_nominal_field_v_per_m: peak.map(|p| p.field),
            critical_voltage_v: peak.map(|p| p.field * h0),
            critical_lambda: peak.map(|p| p.lambda),
            critical_in_plane_stretch: peak.map(|p| p.in_plane_stretch()),
            valleys: curve
                .valleys
                .iter()
                .map(|p| ValleyRecord {
                    nominal_field_v_per_m: p.field,
                    voltage_v: p.field * h0,
                    lambda: p.lambda,
                })
                .collect(),
            dynamic_pull_in_voltage_v: dynamic.map(|d| d.field * h0),
            dynamic_pull_in_nominal_field_v_per_m: dynamic.map(|d| d.field),
            dynamic_pull_in_lambda: dynamic.map(|d| d.lambda),
            natural_frequency_hz: model.natural_frequency_hz(),
            rest_lambda: model.rest_stretch(),
            force_stroke: ForceStrokeRecord {
                voltage_v: case.drive.amplitude(),
                film_voltage_v: 2.0 * case.drive.amplitude(),
                blocked_force_n: deasim::run::physical::blocked_force(case, case.drive.amplitude()),
                free_stroke_m: deasim::run::physical::free_stroke(case, case.drive.amplitude()),
            },
        }
    }
}

/// One row of the static curve file (`deasim statics --curve FILE.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticCurveRow {
    /// λ.
    #[serde(serialize_with = "exponent")]
    pub lambda: f64,
    /// λ^(−1/2).
    #[serde(serialize_with = "exponent")]
    pub in_plane_stretch: f64,
    /// E(λ), V/m.
    #[serde(serialize_with = "exponent")]
    pub nominal_field_v_per_m: f64,
    /// V₀ = E·H₀, V.
    #[serde(serialize_with = "exponent")]
    pub voltage_v: f64,
    /// Whether the equilibrium is stable (dE/dλ of the right sign).
    pub stable: bool,
}

/// The bytes of the static curve file of `curve` for half-thickness `h0`.
pub fn static_curve_csv(curve: &StaticCurve, h0: f64) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let bad = |e| Error::encode("the static curve", e);
    for p in &curve.points {
        w.serialize(StaticCurveRow {
            lambda: p.lambda,
            in_plane_stretch: 1.0 / p.lambda.sqrt(),
            nominal_field_v_per_m: p.field,
            voltage_v: p.field * h0,
            stable: p.stable,
        })
        .map_err(bad)?;
    }
    w.into_inner()
        .map_err(|e| Error::encode("the static curve", e.into_error()))
}

/// What `deasim prestress --json` prints: the dead-load pre-stress s(λₚ) of the
/// equi-biaxial pre-stretch and the thickness stretch λₚ⁻² it leaves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrestressJson {
    /// The material's name.
    pub material: String,
    /// λₚ.
    pub prestretch: f64,
    /// s(λₚ), Pa.
    pub prestress_pa: f64,
    /// λₚ⁻².
    pub thickness_stretch: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn material(toml: &str) -> String {
        let m = Material::from_toml_str(toml, "m").unwrap();
        material_json(&m).to_string()
    }

    /// The JSON of every law, written out by hand: the keys, their order and the
    /// numbers (the records' field order is the file format).
    #[test]
    fn every_law_writes_its_documented_keys_in_order() {
        let head = r#"density = 1000.0
relative_permittivity = 4.7
vacuum_permittivity = 8.85e-12
"#;
        let cases = [
            (
                "model = \"neo-hookean\"\nshear_modulus = 2.0e4\n",
                r#""shear_modulus_pa":20000.0,"law":{"model":"neo-hookean","shear_modulus":20000.0},"maxwell":[]"#,
            ),
            (
                "model = \"mooney-rivlin\"\nc10 = 1.0e4\nc01 = 2.0e3\n",
                r#""shear_modulus_pa":24000.0,"law":{"model":"mooney-rivlin","c10":10000.0,"c01":2000.0},"maxwell":[]"#,
            ),
            (
                "model = \"yeoh\"\nc10 = 1.0e4\nc20 = -10.0\nc30 = 1.0\n",
                r#""shear_modulus_pa":20000.0,"law":{"model":"yeoh","c10":10000.0,"c20":-10.0,"c30":1.0},"maxwell":[]"#,
            ),
            (
                "model = \"gent\"\nshear_modulus = 2.0e4\njlim = 100.0\n",
                r#""shear_modulus_pa":20000.0,"law":{"model":"gent","shear_modulus":20000.0,"jlim":100.0},"maxwell":[]"#,
            ),
            (
                "model = \"ogden\"\nmu = [3.0e4, -1.5e4]\nalpha = [2.0, -2.0]\n[[maxwell]]\nmodel = \"gent\"\nshear_modulus = 4.0e4\njlim = 50.0\nrelaxation_time = 0.5\n",
                r#""shear_modulus_pa":45000.0,"law":{"model":"ogden","mu":[30000.0,-15000.0],"alpha":[2.0,-2.0]},"maxwell":[{"spring":{"model":"gent","shear_modulus":40000.0,"jlim":50.0},"relaxation_time_s":0.5,"viscosity_pa_s":20000.0}]"#,
            ),
        ];
        for (law, tail) in cases {
            let got = material(&format!("{head}{law}"));
            let want = format!(
                r#"{{"name":"m","density":1000.0,"relative_permittivity":4.7,"vacuum_permittivity":8.85e-12,{tail}}}"#
            );
            assert_eq!(got, want, "{law}");
        }
    }

    #[test]
    fn records_read_back_as_written() {
        let case = Case::paper_baseline();
        let text = serde_json::to_string(&CaseJson::from(&case)).unwrap();
        let back: CaseJson = serde_json::from_str(&text).unwrap();
        assert_eq!(back, CaseJson::from(&case));
        let law = LawRecord::Other {
            model: "future".into(),
        };
        assert_eq!(
            serde_json::to_string(&law).unwrap(),
            r#"{"model":"future"}"#
        );
    }
}
