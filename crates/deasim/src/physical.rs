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
//! ([`crate::indicators`]: the solver's own extremes); the side changes by twice
//! the stroke. The **area strain** is A/A₀ − 1 = λ₀/λ − 1 (incompressible: area ∝
//! 1/λ); its steady amplitude is half its range over the steady window.
//!
//! # Electrical (whole film, ideal source unless a source resistance is given)
//! C(λ) = ε(λ)·(2L₀)²λ⁻¹/(2H₀λ) = 2ε(λ)L₀²/(H₀λ²), with ε(λ) = ε_ref·λ^β
//! ([`crate::material::Dielectric`]), so dC/dλ = (β − 2)·C/λ. The voltage across the
//! film is 2V(t) (twice the one-eighth model's), its charge Q = C·2V. Behind an ideal
//! source the current is i = dQ/dt = 2(dC/dλ·λ̇·V + C·dV/dt) (a square wave's jumps
//! carry their charge in an instant: no finite peak current); behind a source
//! resistance it is the circuit's ([`crate::circuit`]). The source's power is
//! p = 2V_s·i (V_s the source's one-eighth voltage); over the steady window
//! (a whole number of drive periods) its integral is the net electrical energy per
//! period, the integral of max(p, 0) the energy a supply that cannot take energy back
//! must deliver, and their ratio to the window's length the mean powers.
//!
//! # A load ([`crate::model::Load`])
//! The effective mass and stiffness per edge are the model's at rest; the work the
//! film delivers to its loads per period is the positive part of the power
//! 4(m·ü + k·u − F)·u̇ into the four edges' loads (ü by central differences on the
//! output grid), and the efficiency that work over the energy supplied per period.
//!
//! # Force–stroke line (statics)
//! Holding the film at its rest size λ₀ under a nominal field E = |V₀|/H₀ needs the
//! edges' nominal stress to drop by ε_f(λ₀)E²λ₀^(−3/2) (the static balance
//! λ³W′ + ε_f E² + qλ^(3/2) = 0 of [`crate::statics`] at fixed λ), i.e. an inward
//! force on each edge of the reference edge area 2L₀·2H₀:
//!
//! F_b = 4L₀H₀·ε_f(λ₀)·E²·λₚ³,
//!
//! the **blocked force** (for a constant ε it is the true Maxwell stress ε(V₀/(H₀λ₀))²
//! times the current edge area 2L₀λₚ·2H₀λ₀: tested). The **free stroke** is the edge
//! displacement of the static equilibrium at E with the pre-stretch held by its dead
//! load s(λₚ), L₀(λₑ^(−1/2) − λₚ) ([`crate::statics::equilibrium`]); `None` past
//! static pull-in.

use crate::case::Case;
use crate::drive::Waveform;
use crate::indicators::Indicators;
use crate::material::Permittivity;
use crate::prestretch::nominal_prestress;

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
    /// rest, kg ([`crate::model::DeaModel::effective_mass_kg`]).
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
    let l =
        crate::statics::equilibrium(case.material.law(), case.material.dielectric(), q, rest, e)?;
    Some(case.geometry.half_length() * (1.0 / l.sqrt() - lp))
}

/// The physical outputs of an equi-biaxial run of `case` (`None` without
/// indicators or samples).
pub fn physical(case: &Case, tr: &Series<'_>, ind: Option<&Indicators>) -> Option<Physical> {
    let ind = ind?;
    if tr.lambda.is_empty() {
        return None;
    }
    let (l0, h0) = (case.geometry.half_length(), case.geometry.half_thickness());
    let lp = case.prestretch;
    let rest = 1.0 / (lp * lp);
    let (hi, lo) = (
        ind.steady_center + ind.steady_amplitude,
        ind.steady_center - ind.steady_amplitude,
    );
    let beta = case.material.dielectric().exponent();
    let n = tr.lambda.len();
    let caps: Vec<f64> = tr.lambda.iter().map(|&l| capacitance(case, l)).collect();
    // The voltage across the film and the source current, whole film.
    let across: Vec<f64> = match tr.electrical {
        Some((phi, _)) => phi.iter().map(|v| 2.0 * v).collect(),
        None => tr.voltage.iter().map(|v| 2.0 * v).collect(),
    };
    let impulsive = tr.electrical.is_none() && case.drive.waveform() == Waveform::Square;
    let current: Option<Vec<f64>> = match tr.electrical {
        Some((_, i)) => Some(i.to_vec()),
        None if impulsive => None,
        None => Some(
            (0..n)
                .map(|k| {
                    let (l, rate, t) = (tr.lambda[k], tr.dlambda_dt[k], tr.time[k]);
                    let dc = (beta - 2.0) * caps[k] / l;
                    let dv = 2.0 * case.drive.amplitude() * case.drive.shape_derivatives(t)[1];
                    dc * rate * across[k] + caps[k] * dv
                })
                .collect(),
        ),
    };
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let charge_peak = (0..n).fold(0.0f64, |m, k| m.max((caps[k] * across[k]).abs()));
    let power: Option<Vec<f64>> = current
        .as_ref()
        .map(|i| (0..n).map(|k| 2.0 * tr.voltage[k] * i[k]).collect());
    let (t0, t1) = ind.steady_window;
    let window = |p: &[f64], f: &dyn Fn(f64) -> f64| -> f64 {
        let mut sum = 0.0;
        for k in 1..n {
            let (a, b) = (tr.time[k - 1], tr.time[k]);
            if a >= t0 - 1e-9 * (t1 - t0) && b <= t1 + 1e-9 * (t1 - t0) {
                sum += 0.5 * (f(p[k - 1]) + f(p[k])) * (b - a);
            }
        }
        sum
    };
    let periods = case
        .drive
        .period()
        .filter(|&t| t <= t1 - t0 + 1e-9 * t)
        .map(|t| ((t1 - t0) / t).round().max(1.0));
    let energies = power.as_ref().map(|p| {
        let net = window(p, &|x| x);
        let supplied = window(p, &|x| x.max(0.0));
        (net, supplied)
    });
    let span = t1 - t0;
    let model = case.model().ok()?;
    let load = case.load;
    // The power into the loads: per edge (m·ü + k·u − F)·u̇, ü by central
    // differences of u̇ on the output grid.
    let load_work = (!load.is_none()).then(|| {
        let rate: Vec<f64> = (0..n)
            .map(|k| -0.5 * l0 * tr.lambda[k].powf(-1.5) * tr.dlambda_dt[k])
            .collect();
        let power: Vec<f64> = (0..n)
            .map(|k| {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                let acc = if b > a {
                    (rate[b] - rate[a]) / (tr.time[b] - tr.time[a])
                } else {
                    0.0
                };
                let u = model.edge_displacement(tr.lambda[k]);
                4.0 * (load.mass * acc + load.stiffness * u - load.force) * rate[k]
            })
            .collect();
        window(&power, &|x| x.max(0.0))
    });
    let load_work_per_period = load_work.zip(periods).map(|(w, k)| w / k);
    let supplied = energies.zip(periods).map(|((_, s), k)| s / k);
    Some(Physical {
        film_thickness_m: 2.0 * h0 * rest,
        film_thickness_amplitude_m: 2.0 * h0 * ind.steady_amplitude,
        side_length_m: 2.0 * l0 * lp,
        stroke_m: l0 * (1.0 / lo.sqrt() - 1.0 / hi.sqrt()),
        area_strain_percent: 50.0 * (rest / lo - rest / hi),
        capacitance_f: capacitance(case, rest),
        capacitance_min_f: caps.iter().copied().fold(f64::INFINITY, f64::min),
        capacitance_max_f: caps.iter().copied().fold(0.0, f64::max),
        charge_peak_c: charge_peak,
        current_peak_a: current.as_deref().map(peak),
        power_peak_w: power.as_deref().map(peak),
        power_mean_w: energies.filter(|_| span > 0.0).map(|(net, _)| net / span),
        energy_per_period_j: energies.zip(periods).map(|((net, _), k)| net / k),
        energy_supplied_per_period_j: supplied,
        blocked_force_n: blocked_force(case, case.drive.amplitude()),
        free_stroke_m: free_stroke(case, case.drive.amplitude()),
        effective_mass_kg: model.effective_mass_kg(rest),
        effective_stiffness_n_per_m: model.effective_stiffness_n_per_m(rest),
        load_work_per_period_j: load_work_per_period,
        efficiency: load_work_per_period
            .zip(supplied)
            .filter(|(_, s)| *s > 0.0)
            .map(|(w, s)| w / s),
    })
}
