//! `cases.csv`: one row per planned case of a study — the case's resolved parameters
//! (SI units) and its results (the five indicators As, Mp, Ts, λmax, λmin of the
//! paper, the dominant and natural frequencies, the pre-stress, the run's status).
//!
//! [`CaseRecord`] is the row; its field order is the column order, and the same
//! record, as JSON, is a line of the study's journal ([`crate::journal`]). Floats are
//! written in their shortest round-tripping form, so a row read back is the record to
//! the bit. An empty cell is a value that does not apply (no settling within the run:
//! `settling_time`; an invalid case: every result column).

use crate::error::{Error, Result};
use deasim::design::ranking::Row;
use deasim::design::study::{CaseOutcome, PlannedCase};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One row of `cases.csv` (and one line of `journal.jsonl`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CaseRecord {
    /// The case's number in the study's plan, from 0 (the order of `study.json`).
    pub case_id: usize,
    /// The plan group: the varied key of a one-at-a-time space (`voltage`), `factorial`,
    /// `list`, an extra group's name (`fig2`), or the group of a modulator repeat.
    pub group: String,
    /// The parameter this case varies in a one-at-a-time space (empty otherwise).
    pub parameter: String,
    /// The varied value as the study wrote it (`5kV`), or the case's label.
    pub value: String,
    /// The pre-stretch λp of the `[modulate]` repeat this case belongs to (empty: the
    /// main space).
    pub modulator_prestretch: Option<f64>,
    /// The material's name (`VHB4910`, or a material file's name).
    pub material: String,
    /// The first 16 hex digits of the SHA-256 of the material's canonical JSON
    /// ([`material_fingerprint`]): two films of one name are told apart.
    pub material_fingerprint: String,
    /// The pre-stretch λp (along x for a biaxial case).
    pub prestretch: Option<f64>,
    /// The pre-stretch along y of the two-degree-of-freedom model (empty: equi-biaxial).
    pub prestretch_y: Option<f64>,
    /// The half-length L₀, m (the one-eighth model's: the film is 2L₀ square; see `film_length_m`).
    pub length_m: Option<f64>,
    /// The half-thickness H₀, m (the one-eighth model's: the film is 2H₀ thick; see `film_thickness_m`).
    pub thickness_m: Option<f64>,
    /// The drive's amplitude V₀ of the one-eighth model, V (2V₀ across the film: `film_voltage_v`).
    pub voltage_v: Option<f64>,
    /// The drive's frequency f, Hz.
    pub frequency_hz: Option<f64>,
    /// The drive's waveform (`sine`, `square`, …).
    pub waveform: String,
    /// The preload mode (`dead-load` or `released`).
    pub preload: String,
    /// The simulated time, s.
    pub duration_s: Option<f64>,
    /// The integrator that ran (`dprkn12`, `dop853`, `rk4`, …; `solver = auto`
    /// resolved, [`deasim::run::case::Case::method`]).
    pub solver: String,
    /// The integrator's relative tolerance.
    pub rtol: Option<f64>,
    /// The integrator's absolute tolerance.
    pub atol: Option<f64>,
    /// The integrator's (initial or fixed) step, s.
    pub dt_s: Option<f64>,
    /// The integrator's step limit.
    pub max_steps: Option<u64>,
    /// The interval of the output grid, s.
    pub output_step_s: Option<f64>,
    /// The window of the spectrum (`rect`, `hann`).
    pub spectrum_window: String,
    /// The start of the spectrum's time range, s.
    pub spectrum_start_s: Option<f64>,
    /// The viscous damping ratio ζ.
    pub damping_ratio: Option<f64>,
    /// The viscous damping coefficient c, 1/s.
    pub damping_coefficient_per_s: Option<f64>,
    /// The regime analysis mode (`estimate`, `precise`, `off`).
    pub lyapunov: String,
    /// The material's breakdown field E_B0, V/m (empty: none).
    pub breakdown_field_v_per_m: Option<f64>,
    /// k of E_B = E_B0·λ^(−k).
    pub breakdown_field_exponent: Option<f64>,
    /// The material's rupture stretch as given (empty: none).
    pub rupture_stretch: Option<f64>,
    /// β of the permittivity ε(λ) = ε·λ^β.
    pub permittivity_exponent: Option<f64>,
    /// The source's resistance R, Ω (0: ideal source).
    pub source_resistance_ohm: Option<f64>,
    /// The leakage conductivity σ₀, S/m.
    pub leakage_conductivity_s_per_m: Option<f64>,
    /// E_σ of a field-dependent leakage, V/m (empty: σ constant).
    pub leakage_field_v_per_m: Option<f64>,
    /// The whole film's side 2L₀, m.
    #[serde(default)]
    pub film_length_m: Option<f64>,
    /// The whole film's thickness 2H₀ before pre-stretch, m.
    #[serde(default)]
    pub film_thickness_m: Option<f64>,
    /// The voltage amplitude 2V₀ across the whole film, V.
    #[serde(default)]
    pub film_voltage_v: Option<f64>,
    /// The mass moving with each edge, kg.
    #[serde(default)]
    pub load_mass_kg: Option<f64>,
    /// The stiffness of each edge's spring, N/m.
    #[serde(default)]
    pub load_stiffness_n_per_m: Option<f64>,
    /// The constant outward force on each edge, N.
    #[serde(default)]
    pub load_force_n: Option<f64>,
    /// The steady amplitude As (half the peak-to-peak of λ in the steady window).
    pub steady_amplitude: Option<f64>,
    /// The overshoot Mp, %, clamped at 0 (the ranking's indicator).
    pub overshoot_percent: Option<f64>,
    /// Mp before its clamp at 0 (negative: the first period's excursion is smaller
    /// than the steady amplitude); the ranking uses the clamped `overshoot_percent`.
    pub overshoot_signed_percent: Option<f64>,
    /// The settling time Ts, s (empty: the response does not settle within the run).
    pub settling_time: Option<f64>,
    /// The largest stretch λmax of the run.
    pub lambda_max: Option<f64>,
    /// The smallest stretch λmin of the run.
    pub lambda_min: Option<f64>,
    /// The frequency of the spectrum's highest peak, Hz.
    pub dominant_frequency_hz: Option<f64>,
    /// The linearised natural frequency fₙ about the pre-stretched state, Hz.
    pub natural_frequency_hz: Option<f64>,
    /// The pre-stress of the pre-stretched film, Pa.
    pub prestress_pa: Option<f64>,
    /// The run's status: one of [`STATUSES`].
    pub status: String,
    /// Why a run is not `ok`, or the caveats of a completed one (`warning: …`).
    pub reason: String,
    /// The right-hand-side evaluations of the integrator (its cost).
    pub rhs_evaluations: Option<u64>,
    /// The dynamic regime ([`deasim::run::regime::Regime::name`]: `periodic`,
    /// `quasi_periodic`, `chaotic`, …; empty: not analysed).
    pub regime: String,
    /// k of a periodic regime's k-cycle of drive periods.
    pub regime_period_multiple: Option<usize>,
    /// The largest Lyapunov exponent λ₁, 1/s.
    pub largest_lyapunov_exponent_per_s: Option<f64>,
    /// The half-width of λ₁'s 95 % confidence interval, 1/s.
    pub lyapunov_half_width_per_s: Option<f64>,
    /// The smallest As of a period over the attractor (the measurement window).
    pub attractor_amplitude_min: Option<f64>,
    /// The mean As of a period over the attractor.
    pub attractor_amplitude_mean: Option<f64>,
    /// The largest As of a period over the attractor.
    pub attractor_amplitude_max: Option<f64>,
    /// The static pull-in voltage V_c of the design, V (empty: no static peak).
    pub static_pull_in_voltage_v: Option<f64>,
    /// The dynamic pull-in voltage V_d of a step from the pre-stretched state
    /// (energy method), V (empty: none).
    pub dynamic_pull_in_voltage_v: Option<f64>,
    /// 1 − |V₀|/V_c (negative: beyond static pull-in).
    pub static_pull_in_margin: Option<f64>,
    /// 1 − |V₀|/V_d (negative: a step to V₀ would pull in).
    pub dynamic_pull_in_margin: Option<f64>,
    /// The first failure limit the run crossed (`breakdown`, `rupture`,
    /// `tension_loss`, `pull_in`; empty: none).
    #[serde(default)]
    pub limit: String,
    /// When, s.
    pub limit_time_s: Option<f64>,
    /// The largest true field |V|/(H₀λ) of the run, V/m.
    pub peak_true_field_v_per_m: Option<f64>,
    /// 1 − max Ẽ/E_B (empty: the material has no breakdown field).
    pub breakdown_margin: Option<f64>,
    /// 1 − max λ₁/λ_r (empty: no rupture stretch or lock).
    pub rupture_margin: Option<f64>,
    /// The smallest in-plane true stress of the run, Pa (below 0: loss of tension).
    pub min_in_plane_stress_pa: Option<f64>,
    /// Steady peak-to-peak displacement of one edge, m (whole film; `deasim::run::physical`).
    #[serde(default)]
    pub stroke_m: Option<f64>,
    /// Steady amplitude of the area strain relative to the rest state, %.
    #[serde(default)]
    pub area_strain_percent: Option<f64>,
    /// The whole film's capacitance at rest, F.
    #[serde(default)]
    pub capacitance_f: Option<f64>,
    /// Largest |source current|, A (empty: a square wave behind an ideal source).
    #[serde(default)]
    pub current_peak_a: Option<f64>,
    /// Largest |source power|, W.
    #[serde(default)]
    pub power_peak_w: Option<f64>,
    /// Net mean source power over the steady window, W.
    #[serde(default)]
    pub power_mean_w: Option<f64>,
    /// Energy per drive period a supply that cannot take energy back delivers, J.
    #[serde(default)]
    pub energy_supplied_per_period_j: Option<f64>,
    /// Inward edge force holding the film at its rest size at the peak voltage, N.
    #[serde(default)]
    pub blocked_force_n: Option<f64>,
    /// Static edge displacement at the peak voltage without a load, m.
    #[serde(default)]
    pub free_stroke_m: Option<f64>,
    /// Work delivered to the four edges' loads per drive period, J (empty: no load).
    #[serde(default)]
    pub load_work_per_period_j: Option<f64>,
    /// That work over the energy supplied per period.
    #[serde(default)]
    pub efficiency: Option<f64>,
}

/// The result columns of `cases.csv`: every other column is a parameter of the case
/// (what a journal record must share with the plan).
pub const RESULT_COLUMNS: [&str; 40] = [
    "steady_amplitude",
    "overshoot_percent",
    "overshoot_signed_percent",
    "settling_time",
    "lambda_max",
    "lambda_min",
    "dominant_frequency_hz",
    "natural_frequency_hz",
    "prestress_pa",
    "status",
    "reason",
    "rhs_evaluations",
    "regime",
    "regime_period_multiple",
    "largest_lyapunov_exponent_per_s",
    "lyapunov_half_width_per_s",
    "attractor_amplitude_min",
    "attractor_amplitude_mean",
    "attractor_amplitude_max",
    "static_pull_in_voltage_v",
    "dynamic_pull_in_voltage_v",
    "static_pull_in_margin",
    "dynamic_pull_in_margin",
    "limit",
    "limit_time_s",
    "peak_true_field_v_per_m",
    "breakdown_margin",
    "rupture_margin",
    "min_in_plane_stress_pa",
    "stroke_m",
    "area_strain_percent",
    "capacitance_f",
    "current_peak_a",
    "power_peak_w",
    "power_mean_w",
    "energy_supplied_per_period_j",
    "blocked_force_n",
    "free_stroke_m",
    "load_work_per_period_j",
    "efficiency",
];

/// The statuses a `cases.csv` row may carry.
pub const STATUSES: [&str; 8] = [
    "ok",
    "collapsed",
    "diverged",
    "non_finite",
    "step_underflow",
    "too_many_steps",
    "unstable",
    "invalid",
];

/// The identity of a material's resolved parameters: the first 16 hex digits of the
/// SHA-256 of its canonical JSON ([`crate::records::material_json`]), so that two
/// different films of one name are told apart.
pub fn material_fingerprint(m: &deasim::physics::material::Material) -> String {
    crate::folder::fingerprint(crate::records::material_json(m).to_string().as_bytes())
}

/// The parameter columns of a planned case (its result columns empty).
pub fn planned_record(p: &PlannedCase) -> CaseRecord {
    record(&CaseOutcome {
        planned: p.clone(),
        status: String::new(),
        reason: None,
        simulation: None,
    })
}

/// The `cases.csv` row of an outcome.
pub fn record(o: &CaseOutcome) -> CaseRecord {
    let p = &o.planned;
    let case = p.case.as_ref().ok();
    let sim = o.simulation.as_ref();
    let ind = sim.and_then(|s| s.indicators.as_ref());
    let regime = sim.and_then(|s| s.regime.as_ref());
    let lyapunov = regime.and_then(|r| r.lyapunov);
    let attractor = regime.and_then(|r| r.attractor);
    let physical = sim.and_then(|s| s.physical.as_ref());
    CaseRecord {
        case_id: p.id,
        group: p.group.clone(),
        parameter: p.parameter.clone().unwrap_or_default(),
        value: p.label.clone(),
        modulator_prestretch: p.modulator,
        material: case
            .map(|c| c.material.name().to_string())
            .unwrap_or_default(),
        material_fingerprint: case
            .map(|c| material_fingerprint(&c.material))
            .unwrap_or_default(),
        prestretch: case.map(|c| c.prestretch),
        prestretch_y: case.and_then(|c| c.prestretch_y),
        length_m: case.map(|c| c.geometry.half_length()),
        thickness_m: case.map(|c| c.geometry.half_thickness()),
        voltage_v: case.map(|c| c.drive.amplitude()),
        frequency_hz: case.map(|c| c.drive.frequency()),
        waveform: case
            .map(|c| c.drive.waveform().name().to_string())
            .unwrap_or_default(),
        preload: case
            .map(|c| c.preload.name().to_string())
            .unwrap_or_default(),
        duration_s: case.map(|c| c.duration),
        solver: case
            .map(|c| c.method().name().to_string())
            .unwrap_or_default(),
        rtol: case.map(|c| c.solver.rtol),
        atol: case.map(|c| c.solver.atol),
        dt_s: case.map(|c| c.solver.dt),
        max_steps: case.map(|c| c.solver.max_steps),
        output_step_s: case.map(|c| c.output_step),
        spectrum_window: case
            .map(|c| c.spectrum_window.name().to_string())
            .unwrap_or_default(),
        spectrum_start_s: case.map(|c| c.spectrum_start),
        damping_ratio: case.map(|c| c.damping_ratio),
        damping_coefficient_per_s: case.map(|c| c.damping_coefficient),
        lyapunov: case
            .map(|c| c.lyapunov.name().to_string())
            .unwrap_or_default(),
        breakdown_field_v_per_m: case.and_then(|c| c.material.limits().breakdown_field()),
        breakdown_field_exponent: case.map(|c| c.material.limits().breakdown_field_exponent()),
        rupture_stretch: case.and_then(|c| c.material.limits().rupture_stretch()),
        permittivity_exponent: case.map(|c| c.material.permittivity_exponent()),
        source_resistance_ohm: case.map(|c| c.circuit.source_resistance),
        leakage_conductivity_s_per_m: case.map(|c| c.circuit.leakage_conductivity),
        leakage_field_v_per_m: case.and_then(|c| c.circuit.leakage_field),
        film_length_m: case.map(|c| 2.0 * c.geometry.half_length()),
        film_thickness_m: case.map(|c| 2.0 * c.geometry.half_thickness()),
        film_voltage_v: case.map(|c| 2.0 * c.drive.amplitude()),
        load_mass_kg: case.map(|c| c.load.mass),
        load_stiffness_n_per_m: case.map(|c| c.load.stiffness),
        load_force_n: case.map(|c| c.load.force),
        steady_amplitude: ind.map(|i| i.steady_amplitude),
        overshoot_percent: ind.and_then(|i| i.overshoot_percent),
        overshoot_signed_percent: ind.and_then(|i| i.overshoot_signed_percent),
        settling_time: ind.and_then(|i| i.settling_time),
        lambda_max: ind.map(|i| i.lambda_max),
        lambda_min: ind.map(|i| i.lambda_min),
        dominant_frequency_hz: sim.and_then(|s| s.dominant).map(|p| p.frequency_hz),
        natural_frequency_hz: sim.map(|s| s.natural_frequency_hz),
        prestress_pa: sim.map(|s| s.prestress_pa),
        status: o.status.clone(),
        reason: sim
            .and_then(|s| {
                o.planned
                    .case
                    .as_ref()
                    .ok()
                    .and_then(|c| s.status_detail(c.drive.amplitude()))
            })
            .or_else(|| o.reason.clone())
            .or_else(|| {
                // A completed run's caveats (an unresolved RK4 step, an aliasing grid).
                sim.filter(|s| !s.warnings.is_empty())
                    .map(|s| format!("warning: {}", s.warnings.join("; warning: ")))
            })
            .unwrap_or_default(),
        rhs_evaluations: sim.map(|s| s.stats.rhs_evaluations),
        regime: regime
            .map(|r| r.regime.name().to_string())
            .unwrap_or_default(),
        regime_period_multiple: regime.and_then(|r| r.regime.multiple()),
        largest_lyapunov_exponent_per_s: lyapunov.map(|l| l.exponent),
        lyapunov_half_width_per_s: lyapunov.map(|l| l.half_width),
        attractor_amplitude_min: attractor.map(|a| a.steady_amplitude.min),
        attractor_amplitude_mean: attractor.map(|a| a.steady_amplitude.mean),
        attractor_amplitude_max: attractor.map(|a| a.steady_amplitude.max),
        static_pull_in_voltage_v: sim.and_then(|s| s.critical_voltage_v),
        dynamic_pull_in_voltage_v: sim.and_then(|s| s.dynamic_pull_in_voltage_v),
        static_pull_in_margin: sim.and_then(|s| s.limits.static_pull_in_margin),
        dynamic_pull_in_margin: sim.and_then(|s| s.limits.dynamic_pull_in_margin),
        limit: sim
            .and_then(|s| s.limits.first())
            .map(|c| c.limit.name().to_string())
            .unwrap_or_default(),
        limit_time_s: sim.and_then(|s| s.limits.first()).map(|c| c.time),
        peak_true_field_v_per_m: sim.map(|s| s.limits.peak_true_field_v_per_m),
        breakdown_margin: sim.and_then(|s| s.limits.breakdown_margin),
        rupture_margin: sim.and_then(|s| s.limits.rupture_margin),
        min_in_plane_stress_pa: sim.and_then(|s| s.limits.min_in_plane_stress_pa),
        stroke_m: physical.map(|p| p.stroke_m),
        area_strain_percent: physical.map(|p| p.area_strain_percent),
        capacitance_f: physical.map(|p| p.capacitance_f),
        current_peak_a: physical.and_then(|p| p.current_peak_a),
        power_peak_w: physical.and_then(|p| p.power_peak_w),
        power_mean_w: physical.and_then(|p| p.power_mean_w),
        energy_supplied_per_period_j: physical.and_then(|p| p.energy_supplied_per_period_j),
        blocked_force_n: physical.map(|p| p.blocked_force_n),
        free_stroke_m: physical.and_then(|p| p.free_stroke_m),
        load_work_per_period_j: physical.and_then(|p| p.load_work_per_period_j),
        efficiency: physical.and_then(|p| p.efficiency),
    }
}

/// `cases.csv` of `records` (header and one row each; nothing for no records).
pub fn records_csv(records: &[CaseRecord]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in records {
        w.serialize(r).map_err(|e| Error::encode("cases.csv", e))?;
    }
    w.into_inner()
        .map_err(|e| Error::encode("cases.csv", e.into_error()))
}

/// The columns of `cases.csv`, in order.
pub fn case_columns() -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.serialize(empty_record());
    let bytes = w.into_inner().unwrap_or_default();
    let text = String::from_utf8_lossy(&bytes);
    text.lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .map(String::from)
        .collect()
}

/// The row of an invalid planned case without parameters: every column present,
/// the numbers empty (what the column lists are read off).
fn empty_record() -> CaseRecord {
    planned_record(&PlannedCase {
        id: 0,
        group: String::new(),
        parameter: None,
        label: String::new(),
        modulator: None,
        overrides: Vec::new(),
        case: Err(String::new()),
    })
}

/// The text columns of `cases.csv` (the [`CaseRecord`] fields that are strings: the
/// group, parameter and value label, the material and its fingerprint, the named
/// settings, the status, reason, regime and limit); every other column is a number
/// (empty: none). Read off the record type itself, so it cannot drift from it.
pub fn text_columns() -> Vec<String> {
    match serde_json::to_value(empty_record()) {
        Ok(serde_json::Value::Object(fields)) => fields
            .into_iter()
            .filter(|(_, v)| v.is_string())
            .map(|(k, _)| k)
            .collect(),
        _ => Vec::new(),
    }
}

/// Reads `cases.csv` (at most [`deasim::base::input::MAX_INPUT_BYTES`]); refuses a file that
/// lacks any column of the current format, naming the missing columns, and a row no
/// run writes ([`check_record`]), naming the row.
pub fn read_cases(path: &Path) -> Result<Vec<CaseRecord>> {
    let text = deasim::base::input::read_text(path, deasim::base::input::MAX_INPUT_BYTES)?;
    let file_err = |message: String| {
        Error::Input(deasim::Error::File {
            path: path.to_path_buf(),
            message,
        })
    };
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| file_err(e.to_string()))?
        .iter()
        .map(String::from)
        .collect();
    let missing: Vec<String> = case_columns()
        .into_iter()
        .filter(|c| !header.contains(c))
        .collect();
    if !missing.is_empty() {
        return Err(file_err(format!(
            "not a cases.csv of this deasim: missing column(s) {} (written by an older deasim or edited? run the study again)",
            missing.join(", ")
        )));
    }
    let mut out: Vec<CaseRecord> = Vec::new();
    let mut ids = std::collections::HashSet::new();
    for (i, r) in rdr.deserialize().enumerate() {
        let row = i + 2;
        let rec: CaseRecord = r.map_err(|e| file_err(format!("row {row}: {e}")))?;
        check_record(&rec).map_err(|why| file_err(format!("row {row}: {why}")))?;
        if !ids.insert(rec.case_id) {
            return Err(file_err(format!(
                "row {row}: case {} appears twice",
                rec.case_id
            )));
        }
        out.push(rec);
    }
    Ok(out)
}

/// What a run can have written in a `cases.csv` row: a known status, finite
/// indicators in their ranges (As, Mp, Ts ≥ 0, 0 < λmin ≤ λmax), and an `ok` row
/// with As, λmax and λmin. Anything else was edited, and is not ranked; the error
/// says why in words.
pub fn check_record(r: &CaseRecord) -> std::result::Result<(), String> {
    if !STATUSES.contains(&r.status.as_str()) {
        return Err(format!(
            "status '{}' is not one deasim writes ({})",
            r.status,
            STATUSES.join(", ")
        ));
    }
    let cells = [
        ("steady_amplitude", r.steady_amplitude, 0.0),
        ("overshoot_percent", r.overshoot_percent, 0.0),
        ("settling_time", r.settling_time, 0.0),
        ("lambda_max", r.lambda_max, f64::MIN_POSITIVE),
        ("lambda_min", r.lambda_min, f64::MIN_POSITIVE),
    ];
    for (name, v, lo) in cells {
        if let Some(x) = v {
            if !(x.is_finite() && x >= lo) {
                return Err(format!(
                    "{name} = {x} is not a value a run writes (finite, {})",
                    if lo > 0.0 { "> 0" } else { ">= 0" }
                ));
            }
        }
    }
    if let (Some(lo), Some(hi)) = (r.lambda_min, r.lambda_max) {
        if lo > hi {
            return Err(format!("lambda_min = {lo} exceeds lambda_max = {hi}"));
        }
    }
    if r.status == "ok"
        && (r.steady_amplitude.is_none() || r.lambda_max.is_none() || r.lambda_min.is_none())
    {
        return Err("an ok case without steady_amplitude, lambda_max or lambda_min".to_string());
    }
    Ok(())
}

/// "141 quasi-periodic, 10 periodic": how many cases of each regime, commonest first.
pub fn regime_counts(records: &[CaseRecord]) -> String {
    let mut counts: Vec<(String, usize)> = Vec::new();
    for r in records.iter().filter(|r| !r.regime.is_empty()) {
        match counts.iter_mut().find(|(k, _)| *k == r.regime) {
            Some((_, n)) => *n += 1,
            None => counts.push((r.regime.clone(), 1)),
        }
    }
    counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    if counts.is_empty() {
        return "not analysed".into();
    }
    counts
        .iter()
        .map(|(k, n)| format!("{n} {}", k.replace('_', "-")))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Design rows ([`deasim::design::ranking::Row`]) from `cases.csv` records: the one-at-a-time
/// parameter rows (of the modulator repeat at `modulator`, or of the main space when
/// `None`); all rows when the study has no such rows. A chaotic case's row is not
/// `ok` (it scores 0 on every axis, as a failed run does): its indicators are one
/// draw from its attractor, which the solver tolerance picks, and an actuator whose
/// stroke is chaotic does not deliver a repeatable one.
pub fn design_rows(records: &[CaseRecord], modulator: Option<f64>) -> Vec<Row> {
    let oat: Vec<&CaseRecord> = records
        .iter()
        .filter(|r| {
            !r.parameter.is_empty() && r.group != "fig2" && r.modulator_prestretch == modulator
        })
        .collect();
    let chosen: Vec<&CaseRecord> = if oat.is_empty() && modulator.is_none() {
        records.iter().collect()
    } else {
        oat
    };
    chosen
        .into_iter()
        .map(|r| Row {
            id: r.case_id,
            group: if r.parameter.is_empty() {
                r.group.clone()
            } else {
                r.parameter.clone()
            },
            label: r.value.clone(),
            // A chaotic response has no repeatable stroke: ranked like a failed run.
            ok: r.status == "ok" && r.regime != "chaotic",
            values: [
                r.steady_amplitude,
                r.overshoot_percent,
                r.settling_time,
                r.lambda_max,
                r.lambda_min,
            ],
        })
        .collect()
}

/// The smallest of a case's failure margins (static and dynamic pull-in, breakdown,
/// rupture: each 1 − load/limit, see [`deasim::physics::envelope::LimitReport`]), and −∞ when
/// its run crossed a limit (`limit` not empty: loss of tension included); `None`
/// when it has no margin at all (no limit given, none reachable).
pub fn least_margin(r: &CaseRecord) -> Option<f64> {
    if !r.limit.is_empty() {
        return Some(f64::NEG_INFINITY);
    }
    [
        r.static_pull_in_margin,
        r.dynamic_pull_in_margin,
        r.breakdown_margin,
        r.rupture_margin,
    ]
    .into_iter()
    .flatten()
    .reduce(f64::min)
}

/// Margins as a ranking criterion: every row whose case has a margin below
/// `min_margin` ([`least_margin`]; a crossed limit counts as −∞) is not `ok`, so it
/// scores 0 on every axis as a failed run does. Rows with no margin pass. Returns
/// how many rows were excluded. Refused: a `min_margin` that is NaN or above 1 (no
/// margin exceeds 1).
pub fn require_margin(rows: &mut [Row], records: &[CaseRecord], min_margin: f64) -> Result<usize> {
    if min_margin.is_nan() || min_margin > 1.0 {
        return Err(Error::Input(deasim::Error::invalid(
            "min_margin",
            &min_margin.to_string(),
            "a margin is 1 − load/limit, at most 1: give e.g. 0 (no limit crossed) or 0.2 (20 % below every limit)",
        )));
    }
    let by_id: std::collections::HashMap<usize, &CaseRecord> =
        records.iter().map(|r| (r.case_id, r)).collect();
    let mut excluded = 0;
    for row in rows.iter_mut().filter(|r| r.ok) {
        let below = by_id
            .get(&row.id)
            .and_then(|r| least_margin(r))
            .is_some_and(|m| m < min_margin);
        if below {
            row.ok = false;
            excluded += 1;
        }
    }
    Ok(excluded)
}

/// Refuses a modulator pre-stretch `lp` when no case of the study was run at it,
/// listing the pre-stretches that exist.
pub fn check_modulator(records: &[CaseRecord], modulator: Option<f64>) -> Result<()> {
    let Some(lp) = modulator else {
        return Ok(());
    };
    let mut present: Vec<f64> = Vec::new();
    for r in records {
        if let Some(m) = r.modulator_prestretch {
            if !present.contains(&m) {
                present.push(m);
            }
        }
    }
    if present.contains(&lp) {
        return Ok(());
    }
    present.sort_by(f64::total_cmp);
    let list: Vec<String> = present.iter().map(|m| m.to_string()).collect();
    Err(Error::Input(deasim::Error::invalid(
        "modulator",
        &lp.to_string(),
        &if list.is_empty() {
            "this study has no modulator repeat (no [modulate] pre-stretches)".to_string()
        } else {
            format!("one of the pre-stretches of the study: {}", list.join(", "))
        },
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::path::PathBuf;

    fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let p = std::env::temp_dir().join(format!("deasim-csv-{name}-{}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
    }

    const HEADER: &str = "case_id,group,parameter,value,modulator_prestretch,material,material_fingerprint,prestretch,prestretch_y,length_m,thickness_m,voltage_v,frequency_hz,waveform,preload,duration_s,solver,rtol,atol,dt_s,max_steps,output_step_s,spectrum_window,spectrum_start_s,damping_ratio,damping_coefficient_per_s,lyapunov,breakdown_field_v_per_m,breakdown_field_exponent,rupture_stretch,permittivity_exponent,source_resistance_ohm,leakage_conductivity_s_per_m,leakage_field_v_per_m,film_length_m,film_thickness_m,film_voltage_v,load_mass_kg,load_stiffness_n_per_m,load_force_n,steady_amplitude,overshoot_percent,overshoot_signed_percent,settling_time,lambda_max,lambda_min,dominant_frequency_hz,natural_frequency_hz,prestress_pa,status,reason,rhs_evaluations,regime,regime_period_multiple,largest_lyapunov_exponent_per_s,lyapunov_half_width_per_s,attractor_amplitude_min,attractor_amplitude_mean,attractor_amplitude_max,static_pull_in_voltage_v,dynamic_pull_in_voltage_v,static_pull_in_margin,dynamic_pull_in_margin,limit,limit_time_s,peak_true_field_v_per_m,breakdown_margin,rupture_margin,min_in_plane_stress_pa,stroke_m,area_strain_percent,capacitance_f,current_peak_a,power_peak_w,power_mean_w,energy_supplied_per_period_j,blocked_force_n,free_stroke_m,load_work_per_period_j,efficiency";

    #[test]
    fn bad_cell_names_file_and_row() {
        let row_ok = "0,voltage,voltage,1kV,,VHB4910,0123456789abcdef,1.6,,0.04,0.001,1000.0,10.0,sine,dead-load,5.0,dop853,1e-10,1e-12,1e-5,100000000,0.0001,rect,0.0,0.0,0.0,estimate,,0.0,,0.0,0.0,0.0,,,,,,,,0.1,1.0,1.0,,0.4,0.3,20.0,313.0,558000.0,ok,,100,quasi_periodic,,0.02,0.5,0.09,0.1,0.11,,,,,,,1e7,,,1000.0,,,,,,,,,,,";
        let row_bad = row_ok.replacen("0.1,1.0", "zero-point-one,1.0", 1);
        let p = temp("bad", format!("{HEADER}\n{row_ok}\n{row_bad}\n").as_bytes());
        let err = read_cases(&p).unwrap_err().to_string();
        assert!(
            err.contains("row 3") && err.contains(p.to_str().unwrap()),
            "{err}"
        );
        let p = temp("good", format!("{HEADER}\n{row_ok}\n").as_bytes());
        let recs = read_cases(&p).unwrap();
        assert_eq!(recs[0].settling_time, None);
        assert_eq!(recs[0].steady_amplitude, Some(0.1));
    }

    #[test]
    fn records_round_trip_through_csv() {
        let row = "7,length,length,5mm,1.2,VHB4910,0123456789abcdef,1.2,1.4,0.005,0.001,10000.0,10.0,sine,released,5.0,dop853,1e-10,1e-12,0.00001,100000000,0.0001,hann,0.5,0.05,0.0,precise,30000000.0,0.5,6.0,0.2,1000000.0,1e-14,40000000.0,,,,,,,0.341787,0.017,-0.5,,1.36859,0.684948,191.2,178.9,105800.0,ok,,123456,periodic,2,-3.5,0.25,0.341,0.3415,0.342,20000.0,18000.0,0.5,0.44,tension_loss,0.0125,12000000.0,0.25,0.5,-3.5,,,,,,,,,,,";
        let p = temp("rt", format!("{HEADER}\n{row}\n").as_bytes());
        let recs = read_cases(&p).unwrap();
        let again = records_csv(&recs).unwrap();
        assert_eq!(
            String::from_utf8(again).unwrap(),
            format!("{HEADER}\n{row}\n")
        );
    }

    #[test]
    fn header_is_the_record_format() {
        assert_eq!(case_columns().join(","), HEADER);
    }

    #[test]
    fn journal_floats_round_trip_exactly() {
        // serde_json without `float_roundtrip` reads this back 1 ULP off.
        let x: f64 = 1082.6000000000001;
        let back: f64 = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
        assert_eq!(back.to_bits(), x.to_bits());
        for bits in [
            0x4090_EA66_6666_6667u64,
            0x3F1A_36E2_EB1C_432D,
            0x4123_8D4C_0000_0001,
        ] {
            let x = f64::from_bits(bits);
            let back: f64 = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
            assert_eq!(back.to_bits(), bits, "{x}");
        }
    }

    #[test]
    fn margins_exclude_rows_below_the_bound() {
        let ok = "0,voltage,voltage,1kV,,VHB4910,0123456789abcdef,1.6,,0.04,0.001,1000.0,10.0,sine,dead-load,5.0,dop853,1e-10,1e-12,1e-5,100000000,0.0001,rect,0.0,0.0,0.0,estimate,,0.0,,0.0,0.0,0.0,,,,,,,,0.1,1.0,1.0,,0.4,0.3,20.0,313.0,558000.0,ok,,100,quasi_periodic,,0.02,0.5,0.09,0.1,0.11,,,,,,,1e7,,,1000.0,,,,,,,,,,,";
        // The limit columns, then the eleven physical ones (empty here).
        let physical = ",,,,,,,,,,,";
        let tail = ",,,,,,,1e7,,,1000.0";
        let variant = |id: &str, t: &str| {
            format!("{id}{}", &ok[1..ok.len() - tail.len() - physical.len()]) + t + physical
        };
        let text = [
            ok.to_string(),
            variant("1", ",,,,,breakdown,0.01,1e7,,,1000.0"),
            variant("2", ",,,,,,,1e7,0.1,,1000.0"),
            variant("3", ",,,,0.3,,,1e7,0.5,,1000.0"),
        ]
        .join("\n");
        let p = temp("margins", format!("{HEADER}\n{text}\n").as_bytes());
        let recs = read_cases(&p).unwrap();
        assert_eq!(
            recs.iter().map(least_margin).collect::<Vec<_>>(),
            [None, Some(f64::NEG_INFINITY), Some(0.1), Some(0.3)]
        );
        let mut rows = design_rows(&recs, None);
        assert!(rows.iter().all(|r| r.ok));
        assert_eq!(require_margin(&mut rows, &recs, 0.2).unwrap(), 2);
        assert_eq!(
            rows.iter().map(|r| r.ok).collect::<Vec<_>>(),
            [true, false, false, true]
        );
        // Only a crossed limit is below 0; nothing is above 1.
        let mut rows = design_rows(&recs, None);
        assert_eq!(require_margin(&mut rows, &recs, 0.0).unwrap(), 1);
        assert!(require_margin(&mut rows, &recs, 1.5).is_err());
        assert!(require_margin(&mut rows, &recs, f64::NAN).is_err());
    }

    #[test]
    fn a_missing_column_is_named() {
        let row = "0,voltage,voltage,1kV,,VHB4910,0123456789abcdef,1.6,,0.04,0.001,1000.0,10.0,sine,dead-load,5.0,dop853,1e-10,1e-12,1e-5,100000000,0.0001,rect,0.0,0.0,0.0,estimate,,0.0,,0.0,0.0,0.0,,,,,,,,0.1,1.0,1.0,,0.4,0.3,20.0,313.0,558000.0,ok,,100,quasi_periodic,,0.02,0.5,0.09,0.1,0.11,,,,,,,1e7,,,1000.0,,,,,,,,,,,";
        let header = HEADER.replace("lambda_min", "lambda_low");
        let p = temp("renamed", format!("{header}\n{row}\n").as_bytes());
        let err = read_cases(&p).unwrap_err().to_string();
        assert!(err.contains("missing column(s) lambda_min"), "{err}");
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 256,
            // Seeded: the same inputs on every run and machine (CONTRIBUTING.md).
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x00ca_5e5c),
            ..ProptestConfig::default()
        })]

        #[test]
        fn csv_reader_never_panics(body in prop::collection::vec(any::<u8>(), 0..400), with_header in any::<bool>()) {
            let mut bytes = Vec::new();
            if with_header {
                bytes.extend_from_slice(HEADER.as_bytes());
                bytes.push(b'\n');
            }
            bytes.extend(body);
            let p = temp("fuzz", &bytes);
            let _ = read_cases(&p);
        }
    }
}
