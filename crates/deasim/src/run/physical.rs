//! What a run means for the whole film, in SI units: thickness, side, stroke, area
//! strain, capacitance, charge, current, power and energy, and the two ends of the
//! actuator's force–stroke line (the blocked force and the free stroke).
//!
//! # Geometry (whole film)
//! The film is 2L₀ × 2L₀ × 2H₀ before pre-stretch; at thickness stretch λ it is
//! 2H₀λ thick with side 2L₀λ^(−1/2). At rest (pre-stretched, unpowered) λ₀ = λₚ⁻².
//! Each edge sits L₀λ^(−1/2) from the centre; its displacement from the rest state is
//! u = L₀(λ^(−1/2) − λₚ). The **stroke** is the steady peak-to-peak u of one edge,
//! L₀(λ_lo^(−1/2) − λ_hi^(−1/2)) with λ_hi,lo = λc ± As of the steady window
//! ([`crate::run::indicators`]: the solver's own extremes); the side changes by twice
//! the stroke. The **area strain** is A/A₀ − 1 = λ₀/λ − 1 (incompressible: area ∝
//! 1/λ); its steady amplitude is half its range over the steady window.
//!
//! # Electrical (whole film, ideal source unless a source resistance is given)
//! C(λ) = ε(λ)·(2L₀)²λ⁻¹/(2H₀λ) = 2ε(λ)L₀²/(H₀λ²), with ε(λ) = ε_ref·λ^β
//! ([`crate::physics::material::Dielectric`]), so dC/dλ = (β − 2)·C/λ. The voltage across the
//! film is 2V(t) (twice the one-eighth model's), its charge Q = C·2V. Behind an ideal
//! source the current is i = dQ/dt = 2(dC/dλ·λ̇·V + C·dV/dt) (a square wave's jumps
//! carry their charge in an instant: no finite peak current); behind a source
//! resistance it is the circuit's ([`crate::physics::circuit`]). The source's power is
//! p = 2V_s·i (V_s the source's one-eighth voltage); over the steady window
//! (a whole number of drive periods) its integral is the net electrical energy per
//! period, the integral of max(p, 0) the energy a supply that cannot take energy back
//! must deliver, and their ratio to the window's length the mean powers.
//!
//! # A load ([`crate::physics::model::Load`])
//! The effective mass and stiffness per edge are the model's at rest; the work the
//! film delivers to its loads per period is the positive part of the power
//! 4(m·ü + k·u − F)·u̇ into the four edges' loads (ü by central differences on the
//! output grid), and the efficiency that work over the energy supplied per period.
//!
//! # Force–stroke line (statics)
//! Holding the film at its rest size λ₀ under a nominal field E = |V₀|/H₀ needs the
//! edges' nominal stress to drop by ε_f(λ₀)E²λ₀^(−3/2) (the static balance
//! λ³W′ + ε_f E² + qλ^(3/2) = 0 of [`crate::physics::statics`] at fixed λ), i.e. an inward
//! force on each edge of the reference edge area 2L₀·2H₀:
//!
//! F_b = 4L₀H₀·ε_f(λ₀)·E²·λₚ³,
//!
//! the **blocked force** (for a constant ε it is the true Maxwell stress ε(V₀/(H₀λ₀))²
//! times the current edge area 2L₀λₚ·2H₀λ₀: tested). The **free stroke** is the edge
//! displacement of the static equilibrium at E with the pre-stretch held by its dead
//! load s(λₚ), L₀(λₑ^(−1/2) − λₚ) ([`crate::physics::statics::equilibrium`]); `None` past
//! static pull-in.

use crate::base::math;
use crate::physics::drive::Waveform;
use crate::physics::material::Permittivity;
use crate::physics::prestretch::nominal_prestress;
use crate::run::case::Case;
use crate::run::indicators::Indicators;

/// The time series of an equi-biaxial run on its output grid, as the simulation
/// holds them.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// t, s.
    pub time: &'a [f64],
    /// λ.
    pub lambda: &'a [f64],
    /// dλ/dt, 1/s.
    pub dlambda_dt: &'a [f64],
    /// The source's voltage V₀w(t) (one-eighth model), V.
    pub voltage: &'a [f64],
    /// Behind a source resistance: the electrode voltage (one-eighth model, V) and
    /// the source current (whole film, A).
    pub electrical: Option<(&'a [f64], &'a [f64])>,
}

/// The physical outputs of one equi-biaxial run, whole film, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physical {
    /// Thickness at rest (pre-stretched, unpowered), 2H₀λₚ⁻², m.
    pub film_thickness_m: f64,
    /// Steady amplitude of the thickness, 2H₀·As, m.
    pub film_thickness_amplitude_m: f64,
    /// Side at rest, 2L₀λₚ, m.
    pub side_length_m: f64,
    /// Steady peak-to-peak displacement of one edge, m (the side changes by twice it).
    pub stroke_m: f64,
    /// Steady amplitude of the area strain relative to the rest state, %.
    pub area_strain_percent: f64,
    /// Capacitance at rest, F.
    pub capacitance_f: f64,
    /// Smallest capacitance over the run, F.
    pub capacitance_min_f: f64,
    /// Largest capacitance over the run, F.
    pub capacitance_max_f: f64,
    /// Largest |charge| over the run, C.
    pub charge_peak_c: f64,
    /// Largest |current| from the source over the run, A; `None` for a square wave
    /// behind an ideal source (its jumps are instantaneous).
    pub current_peak_a: Option<f64>,
    /// Largest |power| from the source over the run, W (`None` with the current).
    pub power_peak_w: Option<f64>,
    /// Mean power from the source over the steady window (net), W.
    pub power_mean_w: Option<f64>,
    /// Net electrical energy from the source per drive period (steady window), J.
    pub energy_per_period_j: Option<f64>,
    /// Energy per drive period a supply that cannot take energy back delivers, J.
    pub energy_supplied_per_period_j: Option<f64>,
    /// Inward edge force that holds the film at its rest size at the peak voltage, N.
    pub blocked_force_n: f64,
    /// Static edge displacement at the peak voltage without a load, m; `None` past
    /// static pull-in.
    pub free_stroke_m: Option<f64>,
    /// The film's and the load's effective mass per edge in the edge coordinate, at
    /// rest, kg ([`crate::physics::model::DeaModel::effective_mass_kg`]).
    pub effective_mass_kg: f64,
    /// The effective stiffness per edge at rest (zero voltage), N/m: fₙ =
    /// √(k_eff/m_eff)/2π.
    pub effective_stiffness_n_per_m: f64,
    /// Work the film delivers to the loads of its four edges per drive period, J: the
    /// positive part of the power (m·ü + k·u − F)·u̇ into each (a spring or a mass
    /// gives back what it takes; this is what it took). `None` without a load.
    pub load_work_per_period_j: Option<f64>,
    /// `load_work_per_period_j` over `energy_supplied_per_period_j`.
    pub efficiency: Option<f64>,
}

/// The whole film's capacitance at thickness stretch λ, 2ε(λ)L₀²/(H₀λ²), F.
pub fn capacitance(case: &Case, lambda: f64) -> f64 {
    let (l0, h0) = (case.geometry.half_length(), case.geometry.half_thickness());
    2.0 * case.material.dielectric().energy(lambda) * l0 * l0 / (h0 * lambda * lambda)
}

/// The blocked force F_b = 4L₀H₀·ε_f(λ₀)·E²·λₚ³ at the one-eighth voltage `volts`, N
/// (module documentation).
pub fn blocked_force(case: &Case, volts: f64) -> f64 {
    let (l0, h0) = (case.geometry.half_length(), case.geometry.half_thickness());
    let lp = case.prestretch;
    let rest = 1.0 / (lp * lp);
    let e = volts / h0;
    4.0 * l0 * h0 * case.material.dielectric().force(rest) * e * e * lp * lp * lp
}

/// The free stroke at the one-eighth voltage `volts`, m: the static edge
/// displacement with the pre-stretch held by its dead load; `None` past pull-in or
/// when the pre-stress cannot be computed.
pub fn free_stroke(case: &Case, volts: f64) -> Option<f64> {
    let lp = case.prestretch;
    let q = nominal_prestress(&case.material, lp).ok()?;
    let rest = 1.0 / (lp * lp);
    let e = volts.abs() / case.geometry.half_thickness();
    let l = crate::physics::statics::equilibrium(
        case.material.law(),
        case.material.dielectric(),
        q,
        rest,
        e,
    )?;
    Some(case.geometry.half_length() * (1.0 / l.sqrt() - lp))
}

/// Running peaks and steady-window integrals of one pass over a run's samples
/// ([`physical`]): no series is stored, so the pass costs no memory per sample.
#[derive(Debug, Clone, Copy)]
struct Sums {
    cap_min: f64,
    cap_max: f64,
    charge_peak: f64,
    current_peak: f64,
    power_peak: f64,
    /// ∫p and ∫max(p, 0) over the steady window.
    net: f64,
    supplied: f64,
    /// ∫max(p_load, 0) over the steady window.
    load: f64,
}

/// The physical outputs of an equi-biaxial run of `case` (`None` without
/// indicators or samples).
pub fn physical(case: &Case, tr: &Series<'_>, ind: Option<&Indicators>) -> Option<Physical> {
    let ind = ind?;
    if tr.lambda.is_empty() {
        return None;
    }
    let model = case.model().ok()?;
    let (l0, h0) = (case.geometry.half_length(), case.geometry.half_thickness());
    let lp = case.prestretch;
    let rest = 1.0 / (lp * lp);
    let (hi, lo) = (
        ind.steady_center + ind.steady_amplitude,
        ind.steady_center - ind.steady_amplitude,
    );
    let (t0, t1) = ind.steady_window;
    let span = t1 - t0;
    let impulsive = tr.electrical.is_none() && case.drive.waveform() == Waveform::Square;
    let sums = integrate(case, &model, tr, (t0, t1), impulsive);
    let periods = case
        .drive
        .period()
        .filter(|&t| t <= span + 1e-9 * t)
        .map(|t| (span / t).round().max(1.0));
    let energies = (!impulsive).then_some((sums.net, sums.supplied));
    let supplied = energies.zip(periods).map(|((_, s), k)| s / k);
    let load_work = (!case.load.is_none())
        .then_some(sums.load)
        .zip(periods)
        .map(|(w, k)| w / k);
    Some(Physical {
        film_thickness_m: 2.0 * h0 * rest,
        film_thickness_amplitude_m: 2.0 * h0 * ind.steady_amplitude,
        side_length_m: 2.0 * l0 * lp,
        stroke_m: l0 * (1.0 / lo.sqrt() - 1.0 / hi.sqrt()),
        area_strain_percent: 50.0 * (rest / lo - rest / hi),
        capacitance_f: capacitance(case, rest),
        capacitance_min_f: sums.cap_min,
        capacitance_max_f: sums.cap_max,
        charge_peak_c: sums.charge_peak,
        current_peak_a: (!impulsive).then_some(sums.current_peak),
        power_peak_w: (!impulsive).then_some(sums.power_peak),
        power_mean_w: energies.filter(|_| span > 0.0).map(|(net, _)| net / span),
        energy_per_period_j: energies.zip(periods).map(|((net, _), k)| net / k),
        energy_supplied_per_period_j: supplied,
        blocked_force_n: blocked_force(case, case.drive.amplitude()),
        free_stroke_m: free_stroke(case, case.drive.amplitude()),
        effective_mass_kg: model.effective_mass_kg(rest),
        effective_stiffness_n_per_m: model.effective_stiffness_n_per_m(rest),
        load_work_per_period_j: load_work,
        efficiency: load_work
            .zip(supplied)
            .filter(|(_, s)| *s > 0.0)
            .map(|(w, s)| w / s),
    })
}

/// The whole film's state at each sample of a run, SI: what `trajectory.csv` adds
/// to λ, λ̇ and V for an equi-biaxial run ([`series`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Columns {
    /// Displacement of each edge from the rest state, L₀(λ^(−1/2) − λₚ), m.
    pub edge_displacement_m: Vec<f64>,
    /// Thickness 2H₀λ, m.
    pub film_thickness_m: Vec<f64>,
    /// Area strain relative to the rest state, 100(λ₀/λ − 1), %.
    pub area_strain_percent: Vec<f64>,
    /// Capacitance C(λ), F.
    pub capacitance_f: Vec<f64>,
    /// Charge C·2Φ on the electrodes, C.
    pub charge_c: Vec<f64>,
    /// The source current, A; `None` for a square wave behind an ideal source (its
    /// jumps carry their charge in an instant).
    pub current_a: Option<Vec<f64>>,
    /// The source's power 2V_s·i, W (`None` with the current).
    pub power_w: Option<Vec<f64>>,
}

impl Columns {
    /// The columns with their `trajectory.csv` names, in the file's order.
    pub fn named(&self) -> Vec<(&'static str, &[f64])> {
        let mut out = vec![
            ("edge_displacement_m", &self.edge_displacement_m[..]),
            ("film_thickness_m", &self.film_thickness_m[..]),
            ("area_strain_percent", &self.area_strain_percent[..]),
            ("capacitance_f", &self.capacitance_f[..]),
            ("charge_c", &self.charge_c[..]),
        ];
        if let (Some(i), Some(p)) = (&self.current_a, &self.power_w) {
            out.push(("current_a", &i[..]));
            out.push(("power_w", &p[..]));
        }
        out
    }
}

/// The whole film's state at every sample of an equi-biaxial run of `case`
/// (`None` when its model cannot be built, e.g. a biaxial case).
pub fn series(case: &Case, tr: &Series<'_>) -> Option<Columns> {
    if case.biaxial_y().is_some() {
        return None;
    }
    let model = case.model().ok()?;
    let impulsive = tr.electrical.is_none() && case.drive.waveform() == Waveform::Square;
    let sampler = Sampler::new(case, &model, tr, impulsive);
    let (l0, h0) = (case.geometry.half_length(), case.geometry.half_thickness());
    let (lp, n) = (case.prestretch, tr.lambda.len());
    let rest = 1.0 / (lp * lp);
    let mut c = Columns {
        current_a: (!impulsive).then(|| Vec::with_capacity(n)),
        power_w: (!impulsive).then(|| Vec::with_capacity(n)),
        ..Columns::default()
    };
    for (k, &lambda) in tr.lambda.iter().enumerate() {
        let s = sampler.at(k);
        c.edge_displacement_m.push(l0 * (1.0 / lambda.sqrt() - lp));
        c.film_thickness_m.push(2.0 * h0 * lambda);
        c.area_strain_percent.push(100.0 * (rest / lambda - 1.0));
        c.capacitance_f.push(s.capacitance);
        c.charge_c.push(s.capacitance * sampler.across(k));
        if let (Some(i), Some(p)) = (c.current_a.as_mut(), c.power_w.as_mut()) {
            i.push(s.current);
            p.push(s.power);
        }
    }
    Some(c)
}

/// What one sample of a run means electrically and for the loads.
#[derive(Debug, Clone, Copy)]
struct Sample {
    /// C(λ), F.
    capacitance: f64,
    /// The source current, A (0 when impulsive).
    current: f64,
    /// The source's power, W.
    power: f64,
    /// The power into the four edges' loads, W.
    into_loads: f64,
}

/// Evaluates [`Sample`]s of one run: behind an ideal source the current is
/// 2(dC/dλ·λ̇·V + C·dV/dt) (none when `impulsive`); the loads' power is
/// 4(m·ü + k·u − F)·u̇, ü by central differences of u̇ on the output grid.
struct Sampler<'a> {
    case: &'a Case,
    model: &'a crate::physics::model::DeaModel,
    tr: &'a Series<'a>,
    impulsive: bool,
    beta: f64,
}

impl<'a> Sampler<'a> {
    fn new(
        case: &'a Case,
        model: &'a crate::physics::model::DeaModel,
        tr: &'a Series<'a>,
        impulsive: bool,
    ) -> Self {
        let beta = case.material.dielectric().exponent();
        Sampler {
            case,
            model,
            tr,
            impulsive,
            beta,
        }
    }

    /// The voltage across the whole film at sample k (twice the electrode's), V.
    fn across(&self, k: usize) -> f64 {
        match self.tr.electrical {
            Some((phi, _)) => 2.0 * phi[k],
            None => 2.0 * self.tr.voltage[k],
        }
    }

    /// The edge velocity u̇ = −½L₀λ^(−3/2)λ̇ at sample k, m/s.
    fn edge_rate(&self, k: usize) -> f64 {
        let l0 = self.case.geometry.half_length();
        -0.5 * l0 * math::pow(self.tr.lambda[k], -1.5) * self.tr.dlambda_dt[k]
    }

    fn at(&self, k: usize) -> Sample {
        let (case, tr) = (self.case, self.tr);
        let capacitance = capacitance(case, tr.lambda[k]);
        let current = match tr.electrical {
            Some((_, i)) => i[k],
            None if self.impulsive => 0.0,
            None => {
                let dc = (self.beta - 2.0) * capacitance / tr.lambda[k];
                let dv = 2.0 * case.drive.amplitude() * case.drive.shape_derivatives(tr.time[k])[1];
                dc * tr.dlambda_dt[k] * self.across(k) + capacitance * dv
            }
        };
        let load = case.load;
        let into_loads = if load.is_none() {
            0.0
        } else {
            let n = tr.lambda.len();
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            let acc = if b > a {
                (self.edge_rate(b) - self.edge_rate(a)) / (tr.time[b] - tr.time[a])
            } else {
                0.0
            };
            let u = self.model.edge_displacement(tr.lambda[k]);
            4.0 * (load.mass * acc + load.stiffness * u - load.force) * self.edge_rate(k)
        };
        Sample {
            capacitance,
            current,
            power: 2.0 * tr.voltage[k] * current,
            into_loads,
        }
    }
}

/// One pass over the samples of `tr` ([`Sampler`]): the capacitance's range, the
/// peaks of charge, current and power, and the trapezoidal integrals of the
/// source's power (net and positive part) and of the power into the loads over the
/// steady `window`.
fn integrate(
    case: &Case,
    model: &crate::physics::model::DeaModel,
    tr: &Series<'_>,
    (t0, t1): (f64, f64),
    impulsive: bool,
) -> Sums {
    let sampler = Sampler::new(case, model, tr, impulsive);
    let mut sums = Sums {
        cap_min: f64::INFINITY,
        cap_max: 0.0,
        charge_peak: 0.0,
        current_peak: 0.0,
        power_peak: 0.0,
        net: 0.0,
        supplied: 0.0,
        load: 0.0,
    };
    let slack = 1e-9 * (t1 - t0);
    let mut previous: Option<(f64, f64)> = None;
    for k in 0..tr.lambda.len() {
        let Sample {
            capacitance: cap,
            current,
            power,
            into_loads,
        } = sampler.at(k);
        sums.cap_min = sums.cap_min.min(cap);
        sums.cap_max = sums.cap_max.max(cap);
        sums.charge_peak = sums.charge_peak.max((cap * sampler.across(k)).abs());
        sums.current_peak = sums.current_peak.max(current.abs());
        sums.power_peak = sums.power_peak.max(power.abs());
        if let Some((p0, q0)) = previous {
            let (a, b) = (tr.time[k - 1], tr.time[k]);
            if a >= t0 - slack && b <= t1 + slack {
                sums.net += 0.5 * (p0 + power) * (b - a);
                sums.supplied += 0.5 * (p0.max(0.0) + power.max(0.0)) * (b - a);
                sums.load += 0.5 * (q0.max(0.0) + into_loads.max(0.0)) * (b - a);
            }
        }
        previous = Some((power, into_loads));
    }
    sums
}
