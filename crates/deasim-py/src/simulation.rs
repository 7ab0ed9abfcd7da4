//! One run and many: `simulate`, `simulate_many`, and the static quantities
//! (`statics`, `prestress`, `prestretch_for_stress`, `materials`, `case_keys`).
//!
//! A run is the library's [`deasim::run::simulate::simulate`] of the case built from the
//! settings (the paper's baseline where a key is not set), the model
//! M(λ)λ̈ + ½M′(λ)λ̇² + ∂U/∂λ − ε(V₀w(t)/H₀)²… of Eq. 19 integrated by the case's
//! solver; its outputs are those of `deasim simulate`: the trajectory (t, λ, dλ/dt,
//! V), the amplitude spectrum of λ − mean, and `indicators.json` (As, Mp, Ts, λmax,
//! λmin, fₙ, the status).

use crate::convert::{self, to_python};
use crate::errors;
use deasim::run::case::Case;
use deasim_study::records::{material_json, IndicatorsJson, StaticsJson};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::AtomicBool;

/// A completed (or failed) run: its case and everything `simulate` returns. Its
/// trajectory is handed to Python once ([`Simulation::arrays`]): the numpy arrays
/// then own those buffers, and the run is not held twice.
#[pyclass(frozen, module = "deasim._core")]
pub struct Simulation {
    case: Case,
    /// The plausibility warnings of the case, in the terms its keys were given in.
    case_warnings: Vec<String>,
    sim: std::sync::Mutex<deasim::run::simulate::Simulation>,
}

impl Simulation {
    fn new(case: Case, case_warnings: Vec<String>, sim: deasim::run::simulate::Simulation) -> Self {
        Simulation {
            case,
            case_warnings,
            sim: std::sync::Mutex::new(sim),
        }
    }

    /// The run (its trajectory as handed over, or empty).
    fn run(&self) -> std::sync::MutexGuard<'_, deasim::run::simulate::Simulation> {
        self.sim.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// A named column of `trajectory.csv` as a numpy array ([`Simulation::columns`]).
type NamedColumn<'py> = (&'static str, Bound<'py, numpy::PyArray1<f64>>);

/// One trajectory column given back by Python for [`Simulation::save`].
fn column(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<Vec<f64>>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => match v.extract::<numpy::PyReadonlyArray1<'_, f64>>() {
            Ok(a) => Ok(Some(a.as_array().to_vec())),
            Err(_) => Ok(Some(v.extract::<Vec<f64>>()?)),
        },
    }
}

#[pymethods]
impl Simulation {
    /// The trajectory and spectrum as numpy float64 arrays: `t`, `lam`, `dlam_dt`,
    /// `voltage` (trajectory.csv's columns), `lam1`, `lam2` (the in-plane stretches
    /// of a biaxial run, else absent), `electrode_voltage`, `current` (a run through a
    /// source resistance, else absent), `frequency_hz`, `amplitude` (spectrum.csv's).
    /// The trajectory's buffers move into the arrays (no copy, not kept here):
    /// a second call raises `RuntimeError`; `save` takes them back as an argument.
    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let mut sim = self.run();
        if sim.trajectory.time.is_empty() && sim.trajectory.lambda.is_empty() {
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "this result's arrays were handed over already (deasim.Simulation holds them)",
            ));
        }
        let tr = std::mem::take(&mut sim.trajectory);
        d.set_item("t", tr.time.into_pyarray(py))?;
        d.set_item("lam", tr.lambda.into_pyarray(py))?;
        d.set_item("dlam_dt", tr.dlambda_dt.into_pyarray(py))?;
        d.set_item("voltage", tr.voltage.into_pyarray(py))?;
        if let Some([l1, l2]) = tr.in_plane {
            d.set_item("lam1", l1.into_pyarray(py))?;
            d.set_item("lam2", l2.into_pyarray(py))?;
        }
        if let Some([phi, current]) = tr.electrical {
            d.set_item("electrode_voltage", phi.into_pyarray(py))?;
            d.set_item("current", current.into_pyarray(py))?;
        }
        let (f, a) = sim.spectrum.as_ref().map_or((vec![], vec![]), |s| {
            (s.frequencies.clone(), s.amplitudes.clone())
        });
        d.set_item("frequency_hz", f.into_pyarray(py))?;
        d.set_item("amplitude", a.into_pyarray(py))?;
        if let Some(r) = sim.regime.as_ref().filter(|r| !r.strobes.is_empty()) {
            strobe_arrays(py, &d, r)?;
        }
        Ok(d)
    }

    /// `indicators.json` as a dict.
    fn indicators<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &IndicatorsJson::new(&self.case, &self.run()))
    }

    /// `ok`, or how the run failed (`collapsed`, `diverged`, `unstable`, …).
    #[getter]
    fn status(&self) -> &'static str {
        self.run().status.name()
    }

    /// The status in words (a failure, the static pull-in limit exceeded), or None.
    #[getter]
    fn reason(&self) -> Option<String> {
        self.run().status_detail(self.case.drive.amplitude())
    }

    /// Caveats of a completed run (an unresolved fixed step, an aliasing grid).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.run().warnings.clone()
    }

    /// The plausibility warnings of the case (a value far outside the paper's
    /// ranges), as `deasim simulate` prints them.
    fn case_warnings(&self) -> Vec<String> {
        self.case_warnings.clone()
    }

    /// `trajectory.csv`'s columns, by the file's names and in its order, as numpy
    /// float64 arrays: those [`Simulation::arrays`] handed over (given back as
    /// `trajectory`, as for `save`) and, for an equi-biaxial run, the whole film's
    /// `edge_displacement_m`, `film_thickness_m`, `area_strain_percent`,
    /// `capacitance_f`, `charge_c`, `current_a`, `power_w` computed from them.
    fn columns<'py>(
        &self,
        py: Python<'py>,
        trajectory: &Bound<'_, PyDict>,
    ) -> PyResult<Vec<NamedColumn<'py>>> {
        let tr = trajectory_from(trajectory)?;
        let physical = deasim_study::records::physical_columns(&self.case, &tr);
        Ok(
            deasim_study::records::trajectory_columns(&tr, physical.as_ref())
                .into_iter()
                .map(|(name, values)| (name, numpy::PyArray1::from_slice(py, values)))
                .collect(),
        )
    }

    /// Writes trajectory.csv, spectrum.csv, indicators.json and manifest.json into
    /// `out`, as `deasim simulate --out OUT` does (the same bytes); `force` replaces
    /// the results of an earlier run there. `trajectory` gives back the arrays that
    /// [`Simulation::arrays`] handed over (`t`, `lam`, `dlam_dt`, `voltage` and, where
    /// the run has them, `lam1`, `lam2`, `electrode_voltage`, `current`): they are copied
    /// for the write only. Returns the paths written.
    #[pyo3(signature = (out, trajectory, force = false))]
    fn save(
        &self,
        py: Python<'_>,
        out: std::path::PathBuf,
        trajectory: &Bound<'_, PyDict>,
        force: bool,
    ) -> PyResult<Vec<String>> {
        let mut sim = self.run().clone();
        sim.trajectory = trajectory_from(trajectory)?;
        py.detach(|| {
            let rd = deasim_study::folder::ResultDir::open(
                &out,
                deasim_study::folder::IfExists::from_force(force),
                deasim_study::folder::Writer::Simulate,
            )?;
            let mut written = deasim_study::records::write_simulation(&out, &self.case, &sim)?;
            written.push(rd.finish()?);
            Ok::<_, deasim_study::Error>(written)
        })
        .map_err(errors::study)
        .map(|w| w.iter().map(|p| p.display().to_string()).collect())
    }
}

/// The trajectory that [`Simulation::arrays`] handed over, given back by Python as
/// a dict (`t`, `lam`, `dlam_dt`, `voltage` and, where the run has them, `lam1`,
/// `lam2`, `electrode_voltage`, `current`).
fn trajectory_from(d: &Bound<'_, PyDict>) -> PyResult<deasim::run::simulate::Trajectory> {
    let need = |key: &str| -> PyResult<Vec<f64>> {
        column(d, key)?.ok_or_else(|| {
            errors::invalid(
                "trajectory",
                key,
                "the arrays of arrays() are needed to save",
            )
        })
    };
    let pair = |a: &str, b: &str| -> PyResult<Option<[Vec<f64>; 2]>> {
        Ok(match (column(d, a)?, column(d, b)?) {
            (Some(x), Some(y)) => Some([x, y]),
            _ => None,
        })
    };
    Ok(deasim::run::simulate::Trajectory {
        time: need("t")?,
        lambda: need("lam")?,
        dlambda_dt: need("dlam_dt")?,
        voltage: need("voltage")?,
        in_plane: pair("lam1", "lam2")?,
        electrical: pair("electrode_voltage", "current")?,
    })
}

/// Runs one case: `settings` maps case keys to values (see `case_keys()`), on top of
/// the case file `config`.
#[pyfunction]
#[pyo3(signature = (settings, config = None))]
pub fn simulate(
    py: Python<'_>,
    settings: &Bound<'_, PyDict>,
    config: Option<std::path::PathBuf>,
) -> PyResult<Simulation> {
    let (case, warnings) = build_with_warnings(settings, config.as_deref())?;
    let sim = crate::interrupt::long(py, || deasim::run::simulate::simulate(&case))?;
    Ok(Simulation::new(case, warnings, sim))
}

/// The note `deasim simulate` prints before a run estimated at more than 30 s
/// ("this run needs about 4.7e7 solver steps (about 3 min on one thread)"), or
/// `None`; errors as `simulate`'s (a run past its budget is refused).
#[pyfunction]
#[pyo3(signature = (settings, config = None))]
pub fn work_note(
    py: Python<'_>,
    settings: &Bound<'_, PyDict>,
    config: Option<std::path::PathBuf>,
) -> PyResult<Option<String>> {
    let case = build(settings, config.as_deref())?;
    let w = crate::interrupt::long(py, || {
        deasim::run::simulate::check_work(&case)?;
        deasim::run::simulate::estimate_work(&case)
    })?;
    Ok(w.worth_announcing()
        .then(|| format!("this run needs {}; Ctrl-C stops it", w.describe())))
}

/// The stroboscopic samples of `r` into `d` as `strobe_t`, `strobe_lam`,
/// `strobe_dlam_dt` (stroboscopic.csv's columns).
fn strobe_arrays(
    py: Python<'_>,
    d: &Bound<'_, PyDict>,
    r: &deasim::run::regime::RegimeAnalysis,
) -> PyResult<()> {
    let col =
        |f: fn(&deasim::run::regime::Strobe) -> f64| r.strobes.iter().map(f).collect::<Vec<f64>>();
    d.set_item("strobe_t", col(|s| s.time).into_pyarray(py))?;
    d.set_item("strobe_lam", col(|s| s.lambda).into_pyarray(py))?;
    d.set_item("strobe_dlam_dt", col(|s| s.rate).into_pyarray(py))?;
    Ok(())
}

/// The regime of one case alone (no indicator run): a dict with `regime`,
/// `largest_lyapunov_exponent_per_s`, the analysis record of indicators.json's
/// `regime_analysis`, and the stroboscopic samples as numpy arrays (`strobe_t`,
/// `strobe_lam`, `strobe_dlam_dt`; empty for an aperiodic drive).
#[pyfunction]
#[pyo3(signature = (settings, config = None))]
pub fn analyse_regime<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    config: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let case = build(settings, config.as_deref())?;
    let r = crate::interrupt::long(py, || deasim::run::simulate::analyse_regime(&case))?;
    let record = deasim_study::records::RegimeRecord::new(
        &r,
        &deasim::run::simulate::regime_settings(&case),
    );
    let d = PyDict::new(py);
    d.set_item("regime", r.regime.name())?;
    d.set_item(
        "largest_lyapunov_exponent_per_s",
        r.lyapunov.map(|l| l.exponent),
    )?;
    d.set_item("analysis", to_python(py, &record)?)?;
    strobe_arrays(py, &d, &r)?;
    Ok(d)
}

/// The case of `settings` on top of the case file `config` (None: the baseline).
pub fn build(settings: &Bound<'_, PyDict>, config: Option<&std::path::Path>) -> PyResult<Case> {
    let config = config.map(|p| p.to_string_lossy().into_owned());
    convert::case_builder(settings, config.as_deref())?
        .build()
        .map_err(errors::input)
}

/// [`build`], with the case's plausibility warnings in the terms its keys were given
/// in (`film_thickness = 50 m`, not the `thickness` it sets), as `deasim simulate`
/// prints them.
fn build_with_warnings(
    settings: &Bound<'_, PyDict>,
    config: Option<&std::path::Path>,
) -> PyResult<(Case, Vec<String>)> {
    let config = config.map(|p| p.to_string_lossy().into_owned());
    let builder = convert::case_builder(settings, config.as_deref())?;
    let case = builder.build().map_err(errors::input)?;
    let warnings = builder
        .plausibility(&case)
        .iter()
        .map(ToString::to_string)
        .collect();
    Ok((case, warnings))
}

/// Runs many cases in parallel on `threads` threads (None or 0: all cores); the
/// results are in the order of `cases`, each the same bits as `simulate` alone.
/// Every case is built (and checked) before any runs; an error names the case's
/// position. Ctrl-C stops starting new cases and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (cases, threads = None))]
pub fn simulate_many(
    py: Python<'_>,
    cases: &Bound<'_, PyList>,
    threads: Option<usize>,
) -> PyResult<Vec<Simulation>> {
    let threads = threads.unwrap_or(0);
    deasim_study::source::check_threads(threads).map_err(errors::study)?;
    let built: Vec<(Case, Vec<String>)> = cases
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let d = c.cast::<PyDict>().map_err(|_| {
                errors::invalid(
                    "cases",
                    &format!("item {i}"),
                    "each case must be a dict of case keys",
                )
            })?;
            build_with_warnings(d, None)
                .map_err(|e| errors::DeasimError::new_err(format!("case {i}: {}", e.value(py))))
        })
        .collect::<PyResult<_>>()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let stop = AtomicBool::new(false);
    let (runs, interrupted) = crate::interrupt::run(
        py,
        &stop,
        || {
            // Four cases at a time in lockstep on each thread (simulate_each: the
            // same bits as one at a time, sooner), in the order given.
            let refs: Vec<&deasim::run::case::Case> = built.iter().map(|(c, _)| c).collect();
            let order: Vec<usize> = (0..refs.len()).collect();
            let out: std::sync::Mutex<
                Vec<Option<deasim::Result<deasim::run::simulate::Simulation>>>,
            > = std::sync::Mutex::new((0..refs.len()).map(|_| None).collect());
            pool.install(|| {
                deasim::run::simulate::simulate_each(&refs, &order, &stop, &|i, r| {
                    out.lock().expect("no worker panicked")[i] = Some(r);
                })
            })
            .expect("the order is every case once");
            out.into_inner().expect("no worker panicked")
        },
        |_| Ok(()),
    );
    if let Some(e) = interrupted {
        return Err(e);
    }
    built
        .into_iter()
        .zip(runs)
        .enumerate()
        .map(|(i, ((case, warnings), run))| {
            let sim = run.expect("no stop without an interrupt").map_err(|e| {
                errors::DeasimError::new_err(format!("case {i}: {}", errors::message(&e)))
            })?;
            Ok(Simulation::new(case, warnings, sim))
        })
        .collect()
}

/// `deasim statics --json` of the design `settings` (material, prestretch,
/// thickness, length, preload and any other case key), as a dict.
#[pyfunction]
#[pyo3(signature = (settings, curve_points = 2000))]
pub fn statics<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    curve_points: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let case = build(settings, None)?;
    let model = case.model().map_err(errors::input)?;
    if !(10..=1_000_000).contains(&curve_points) {
        return Err(errors::input(deasim::Error::out_of_range(
            "curve_points",
            curve_points as f64,
            "must be 10 to 1000000",
        )));
    }
    let curve = py.detach(|| model.static_curve(curve_points));
    let json = to_python(py, &StaticsJson::new(&case, &model, &curve))?;
    let h0 = case.geometry.half_thickness();
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&deasim::physics::statics::CurvePoint) -> f64| -> Vec<f64> {
        curve.points.iter().map(f).collect()
    };
    d.set_item("lam", col(&|p| p.lambda).into_pyarray(py))?;
    d.set_item("field_v_per_m", col(&|p| p.field).into_pyarray(py))?;
    d.set_item("voltage_v", col(&|p| p.field * h0).into_pyarray(py))?;
    let stable: Vec<bool> = curve.points.iter().map(|p| p.stable).collect();
    d.set_item("stable", stable.into_pyarray(py))?;
    Ok((json, d))
}

/// The nominal pre-stress s(λₚ) of `material` at pre-stretch `prestretch`, Pa.
#[pyfunction]
pub fn prestress(material: &Bound<'_, PyAny>, prestretch: &Bound<'_, PyAny>) -> PyResult<f64> {
    let m = convert::material(material)?;
    let lp = number(
        "prestretch",
        prestretch,
        deasim::base::units::Dimension::Dimensionless,
    )?;
    deasim::physics::prestretch::nominal_prestress(&m, lp).map_err(errors::input)
}

/// The pre-stretch λₚ at which `material` carries the nominal pre-stress `stress`
/// (Pa, or a unit string such as `"558.32kPa"`).
#[pyfunction]
pub fn prestretch_for_stress(
    material: &Bound<'_, PyAny>,
    stress: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let m = convert::material(material)?;
    let s = number("stress", stress, deasim::base::units::Dimension::Stress)?;
    deasim::physics::prestretch::prestretch_for_stress(&m, s).map_err(errors::input)
}

/// A number (SI) or a unit string of dimension `dim`, as a setting of `key`.
pub fn number(
    key: &str,
    value: &Bound<'_, PyAny>,
    dim: deasim::base::units::Dimension,
) -> PyResult<f64> {
    match convert::raw_value(key, value)? {
        deasim::run::case::RawValue::Number(x) if x.is_finite() => Ok(x),
        deasim::run::case::RawValue::Number(x) => Err(errors::invalid(
            key,
            &x.to_string(),
            "must be a finite number",
        )),
        deasim::run::case::RawValue::Text(t) => {
            deasim::base::units::parse_quantity(key, &t, dim).map_err(errors::input)
        }
    }
}

/// The built-in materials (`deasim materials --json`), as a list of dicts.
#[pyfunction]
pub fn materials(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let list: Vec<_> = deasim::physics::material::Material::presets()
        .iter()
        .map(material_json)
        .collect();
    to_python(py, &list)
}

/// One material (a preset name, a material file, or a dict of its keys) resolved, as
/// the dict `materials()` lists.
#[pyfunction]
pub fn material<'py>(py: Python<'py>, material: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    to_python(py, &material_json(&convert::material(material)?))
}

/// The case keys: name, unit, default and meaning of each (the manual's table).
#[pyfunction]
pub fn case_keys(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let rows: Vec<serde_json::Value> = deasim::run::case::KEYS
        .iter()
        .map(|k| {
            use deasim::run::case::Kind;
            let kind = match k.kind {
                Kind::Material => "material",
                Kind::Count => "count",
                Kind::Name => "name",
                _ => "number",
            };
            serde_json::json!({
                "name": k.name,
                "kind": kind,
                "unit": k.unit,
                "default": k.default,
                "meaning": k.meaning,
            })
        })
        .collect();
    to_python(py, &rows)
}
