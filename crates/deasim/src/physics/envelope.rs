//! Where a film stops working: dynamic pull-in by the energy method, the limits a
//! run crosses (breakdown, rupture, loss of tension) and the failure envelope in the
//! (λₚ, V₀) plane (after Koh, Keplinger, Li, Bauer & Suo, IEEE/ASME Trans.
//! Mechatron. 16, 2011).
//!
//! # Energy method for a step voltage
//! A film at rest at λ₀ (the pre-stretched state λₚ^(−2)) under a voltage stepped to V
//! (nominal field E = V/H₀) keeps ½M(λ)λ̇² + U(λ) = U(λ₀) while undamped, so it turns
//! where U(λ) = U(λ₀), whatever its mass. Per unit H₀L₀², with the potential of
//! [`crate::physics::model`],
//!
//! ΔU(λ) = 𝒜(λ) − E²·ℬ(λ),  𝒜 = W(λ) − W(λ₀) − 2q(λ^(−1/2) − λ₀^(−1/2)),
//! ℬ = (ε/2)(λ^(−2) − λ₀^(−2)),
//!
//! and ℬ > 0 on the thin side λ < λ₀. The film turns at the first λ* < λ₀ with
//! ℱ(λ*) = 𝒜/ℬ ≥ E². As E grows, λ* moves thinner, continuously until E² passes the
//! first local maximum of ℱ met when thinning from λ₀: there λ* jumps (the barrier,
//! an unstable equilibrium, sinks below the starting level) and the film collapses or
//! snaps through to a thinner branch. That maximum is the **dynamic pull-in field**
//! E_d = √max ℱ, V_d = E_d·H₀. At λ → λ₀, ℱ → E_s²(λ₀), the static field that holds
//! the film at λ₀ ([`crate::physics::statics::field_squared`]): a film that starts past its
//! static peak (a released film pre-stretched beyond it) pulls in at once above
//! it. Without a local maximum down to λ₀·10⁻³ (a film that stiffens before it can
//! snap), there is none.
//!
//! Neo-Hookean, λₚ = 1, no load: ℱ = (μ/ε)·λ(1 − λ)(λ + 2)/(1 + λ), whose maximum
//! gives E_d = 0.6470·√(μ/ε) at λ* = 0.4656 (in-plane 1.4656): 0.9413 of the static
//! 0.6874·√(μ/ε) (tested, and against simulation by bisection on the step voltage).
//! Damping only raises the dynamic value; it is the undamped one that is reported.
//!
//! # Limits along a response
//! With λ = λ₃ and V(t) the one-eighth-model voltage:
//! - **breakdown**: the true field Ẽ = V/(H₀λ) reaches E_B(λ) = E_B0·λ^(−k)
//!   ([`crate::physics::material::FailureLimits`]); margin 1 − max Ẽ/E_B;
//! - **rupture**: the in-plane stretch λ₁ = λ^(−1/2) reaches λ_r (the rupture stretch
//!   or a Gent law's lock, [`crate::physics::material::Material::rupture_stretch`]); margin
//!   1 − max λ₁/λ_r;
//! - **loss of tension**: the in-plane true stress of the homogeneous film,
//!   σ₁ = λ₁·s(λ₁) − εẼ² = −λW′(λ) − εẼ² (σ₃ = 0 on the faces), falls below 0: the
//!   film wrinkles. At a dead-loaded equilibrium σ₁ = qλ₁ > 0, so it is lost only in
//!   motion: a released film swinging past its rest state, or a voltage that rises
//!   faster than the film can stretch (at a step, σ₁ = qλ₁ − εẼ² at once);
//! - **pull-in**: the run collapsed (status `collapsed`).
//!
//! The first crossing of each is timed on the output grid and at the solver's turning
//! points.
//!
//! # The envelope
//! For a material, preload and thickness, [`envelope`] gives, at each λₚ, the
//! voltage V₀ at which each limit is first reached in two experiments:
//! - **slow ramp** (quasi-static): along the stable static branch from the rest
//!   state, V = H₀·E_s(λ), up to the static pull-in peak;
//! - **step** from the pre-stretched state: along the step's thin turning point λ*,
//!   V = H₀·√ℱ(λ*), up to dynamic pull-in, with the excursion [λ*, λ⁺] (λ⁺ > λ₀ when
//!   the film first moves thicker) for the loss of tension.
//!
//! A state below every boundary is allowable.

use crate::base::error::Result;
use crate::base::math;
use crate::numerics::solver::Observation;
use crate::physics::material::{ConstitutiveLaw, Hyperelastic, Material, Permittivity};
use crate::physics::statics::field_squared;

/// Points per decade-and-a-half of the logarithmic scans (from λ₀ to λ₀·10⁻³).
const SCAN_POINTS: usize = 4000;

/// The floor of the thinning scans, relative to the starting λ.
const SCAN_FLOOR: f64 = 1e-3;

/// The dynamic pull-in of a step voltage from rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicPullIn {
    /// Critical nominal field E_d = V_d/H₀, V/m.
    pub field: f64,
    /// The thickness stretch λ_m of the barrier at the critical field (the unstable
    /// equilibrium the film just reaches; λ₀ when the film starts past its static
    /// peak).
    pub lambda: f64,
}

/// ΔU/(H₀L₀²) = 𝒜(λ) − E²ℬ(λ) split into 𝒜 and ℬ, Pa.
struct StepEnergy<'a, P: Permittivity> {
    law: &'a ConstitutiveLaw,
    permittivity: P,
    dead_load: f64,
    start: f64,
    w0: f64,
}

impl<'a, P: Permittivity> StepEnergy<'a, P> {
    fn new(law: &'a ConstitutiveLaw, permittivity: P, dead_load: f64, start: f64) -> Self {
        StepEnergy {
            law,
            permittivity,
            dead_load,
            start,
            w0: law.thickness_energy(start),
        }
    }
    fn a(&self, l: f64) -> f64 {
        self.law.thickness_energy(l)
            - self.w0
            - 2.0 * self.dead_load * (1.0 / l.sqrt() - 1.0 / self.start.sqrt())
    }
    fn b(&self, l: f64) -> f64 {
        let p = &self.permittivity;
        0.5 * p.reference()
            * (p.energy_factor(l) / (l * l)
                - p.energy_factor(self.start) / (self.start * self.start))
    }
    /// ℱ = 𝒜/ℬ on the thin side (NaN where the law is undefined: past a Gent lock).
    fn ratio(&self, l: f64) -> f64 {
        self.a(l) / self.b(l)
    }
    /// ΔU at field² e2.
    fn delta(&self, l: f64, e2: f64) -> f64 {
        self.a(l) - e2 * self.b(l)
    }
    /// E_s²(λ₀), the limit of ℱ at λ₀.
    fn start_field_squared(&self) -> f64 {
        field_squared(self.law, self.permittivity, self.dead_load, self.start)
    }
}

/// The ratio between successive points of the thinning scan.
fn scan_ratio() -> f64 {
    math::pow(SCAN_FLOOR, 1.0 / SCAN_POINTS as f64)
}

/// The dynamic pull-in of a film of law `law` and permittivity ε under dead load q
/// (0: released) stepped from rest at thickness stretch `start` (module docs), or
/// `None` when ℱ has no local maximum between `start` and `start`·10⁻³.
pub fn dynamic_pull_in(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    dead_load: f64,
    start: f64,
) -> Option<DynamicPullIn> {
    let en = StepEnergy::new(law, permittivity, dead_load, start);
    let r = scan_ratio();
    let f0 = en.start_field_squared();
    let mut prev = f0;
    let mut l = start * r;
    let mut cur = en.ratio(l);
    if !cur.is_finite() {
        return None;
    }
    if cur < prev {
        // ℱ falls from λ₀ on: the film starts past its static peak.
        return (f0 > 0.0).then(|| DynamicPullIn {
            field: f0.sqrt(),
            lambda: start,
        });
    }
    let mut prev_l = start;
    for _ in 0..SCAN_POINTS {
        let next_l = l * r;
        let next = en.ratio(next_l);
        if !next.is_finite() {
            // Past a lock: the barrier is infinite.
            return None;
        }
        if cur >= prev && cur > next {
            let lm = golden_max(|x| en.ratio(x), next_l, prev_l);
            let fm = en.ratio(lm).max(cur);
            return (fm > 0.0).then(|| DynamicPullIn {
                field: fm.sqrt(),
                lambda: lm,
            });
        }
        prev_l = l;
        prev = cur;
        l = next_l;
        cur = next;
    }
    None
}

/// The maximiser of a unimodal `f` on [a, b] by golden sections.
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
        if (b - a) <= 1e-13 * b {
            break;
        }
    }
    0.5 * (a + b)
}

/// The root of `f` between `lo` and `hi` (either order; f of opposite signs at
/// the two) by bisection.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if (f(mid) >= 0.0) == (flo >= 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The range a film swings through after a voltage step from rest (undamped).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excursion {
    /// The thin turning point λ* (≤ λ₀).
    pub thinnest: f64,
    /// The thick turning point λ⁺ (≥ λ₀; above λ₀ when the film first thickens).
    pub thickest: f64,
}

/// The excursion of a film (as in [`dynamic_pull_in`]) stepped from rest at `start`
/// to the nominal field `field`, or `None` when it pulls in (E > E_d, or no turning
/// point above `start`·10⁻³). `pull_in` is [`dynamic_pull_in`] of the same film
/// (passed in, since an envelope asks for many fields).
pub fn step_excursion(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    dead_load: f64,
    start: f64,
    field: f64,
    pull_in: Option<DynamicPullIn>,
) -> Option<Excursion> {
    let e2 = field * field;
    if pull_in.is_some_and(|p| field > p.field) {
        return None;
    }
    let en = StepEnergy::new(law, permittivity, dead_load, start);
    let es2 = en.start_field_squared();
    let r = scan_ratio();
    if e2 < es2 {
        // The film first thickens: it turns at λ₀ on the thin side, at λ⁺ on the other.
        let mut l = start;
        for _ in 0..2 * SCAN_POINTS {
            let next = l / r;
            if en.delta(next, e2) >= 0.0 {
                let thickest = bisect(|x| en.delta(x, e2), l, next);
                return Some(Excursion {
                    thinnest: start,
                    thickest,
                });
            }
            l = next;
        }
        return None;
    }
    if e2 == es2 {
        return Some(Excursion {
            thinnest: start,
            thickest: start,
        });
    }
    let floor = pull_in.map_or(start * SCAN_FLOOR, |p| p.lambda * r);
    let mut l = start;
    while l > floor {
        let next = l * r;
        let d = en.delta(next, e2);
        if d.is_nan() {
            return None;
        }
        if d >= 0.0 {
            // ΔU(λ₀) = 0 up to rounding: within the first interval, bracket from
            // just inside it.
            let upper = if l == start { start * (1.0 - 1e-9) } else { l };
            let thinnest = bisect(|x| en.delta(x, e2), upper, next);
            return Some(Excursion {
                thinnest,
                thickest: start,
            });
        }
        l = next;
    }
    None
}

/// The in-plane true stress of the homogeneous film, σ₁ = −λW′(λ) − ε(E/λ)², Pa, at
/// thickness stretch λ under the nominal field E (σ₃ = 0 on the faces).
pub fn in_plane_true_stress(
    law: &ConstitutiveLaw,
    permittivity: impl Permittivity,
    lambda: f64,
    nominal_field: f64,
) -> f64 {
    let e = nominal_field / lambda;
    -law.thickness_force_times_stretch(lambda) - permittivity.force(lambda) * e * e
}

/// A limit where a film stops working.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Limit {
    /// The run collapsed (electromechanical pull-in).
    PullIn,
    /// The true field reached the breakdown field.
    Breakdown,
    /// The in-plane stretch reached the rupture stretch.
    Rupture,
    /// The in-plane true stress fell below zero (the film wrinkles).
    TensionLoss,
}

impl Limit {
    /// The name in files (`pull_in`, `breakdown`, `rupture`, `tension_loss`).
    pub fn name(self) -> &'static str {
        match self {
            Limit::PullIn => "pull_in",
            Limit::Breakdown => "breakdown",
            Limit::Rupture => "rupture",
            Limit::TensionLoss => "tension_loss",
        }
    }

    /// A phrase for people.
    pub fn describe(self) -> &'static str {
        match self {
            Limit::PullIn => "the film pulled in (collapsed)",
            Limit::Breakdown => "the true field reached the breakdown field (dielectric breakdown)",
            Limit::Rupture => "the in-plane stretch reached the rupture stretch",
            Limit::TensionLoss => {
                "the in-plane true stress fell below zero (loss of tension: the film wrinkles)"
            }
        }
    }
}

/// When a run first crossed a limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCrossing {
    /// Which.
    pub limit: Limit,
    /// When, s (on the output grid or at a turning point).
    pub time: f64,
}

/// The limits of a response: how close it came to each, and which it crossed first.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitReport {
    /// Largest true field Ẽ = |V|/(H₀λ) over the run, V/m.
    pub peak_true_field_v_per_m: f64,
    /// When it occurred, s.
    pub peak_true_field_time_s: f64,
    /// 1 − max Ẽ/E_B(λ) (`None`: no breakdown field). Negative: broke down.
    pub breakdown_margin: Option<f64>,
    /// 1 − max λ₁/λ_r (`None`: no rupture stretch). Negative: ruptured.
    pub rupture_margin: Option<f64>,
    /// Smallest in-plane true stress σ₁ over the run, Pa (`None`: not computed, for
    /// the viscoelastic and biaxial models).
    pub min_in_plane_stress_pa: Option<f64>,
    /// When it occurred, s.
    pub min_in_plane_stress_time_s: Option<f64>,
    /// 1 − |V₀|/V_c of the static pull-in (`None`: no static peak).
    pub static_pull_in_margin: Option<f64>,
    /// 1 − |V₀|/V_d of the dynamic (step) pull-in (`None`: none).
    pub dynamic_pull_in_margin: Option<f64>,
    /// Every limit crossed, each at its first time, earliest first.
    pub crossings: Vec<LimitCrossing>,
}

impl LimitReport {
    /// The first limit crossed.
    pub fn first(&self) -> Option<LimitCrossing> {
        self.crossings.first().copied()
    }
}

/// What [`assess`] reads of a run.
#[derive(Clone, Copy)]
pub struct Response<'a> {
    /// Output times, s.
    pub time: &'a [f64],
    /// Thickness stretch λ at those times.
    pub lambda: &'a [f64],
    /// Voltage V(t) at those times, V (one-eighth model).
    pub voltage: &'a [f64],
    /// The largest in-plane stretch at those times when it is not λ^(−1/2) (the
    /// biaxial model: max(λ₁, λ₂)).
    pub in_plane_max: Option<&'a [f64]>,
    /// The turning points λ̇ = 0 the solver located (λ values).
    pub turning_points: &'a [Observation],
    /// Voltage at any time (for the turning points), V.
    pub voltage_at: &'a dyn Fn(f64) -> f64,
    /// When the run collapsed, if it did.
    pub collapsed_at: Option<f64>,
}

/// The limits `material` sets on a response of a film of half-thickness H₀ =
/// `thickness` (module docs). `tension` says whether σ₁ = −λW′ − εẼ² is the film's
/// in-plane stress (the elastic equi-biaxial model); `static_pull_in_v` and
/// `dynamic_pull_in_v` are the design's pull-in voltages, `amplitude` its |V₀|.
#[allow(clippy::too_many_arguments)]
pub fn assess(
    material: &Material,
    thickness: f64,
    run: &Response<'_>,
    tension: bool,
    amplitude: f64,
    static_pull_in_v: Option<f64>,
    dynamic_pull_in_v: Option<f64>,
) -> LimitReport {
    let law = material.law();
    let eps = material.dielectric();
    let limits = material.limits();
    let rupture = material.rupture_stretch();
    let tension_floor = -1e-9 * law.shear_modulus();
    let mut peak = (0.0f64, 0.0f64);
    let mut breakdown: Option<(f64, Option<f64>)> = None; // (max ratio, first time ≥ 1)
    let mut stretch: Option<(f64, Option<f64>)> = None;
    let mut stress: Option<(f64, f64, Option<f64>)> = None; // (min, time, first time < 0)
    let mut visit = |t: f64, l: f64, v: f64, in_plane: f64| {
        let field = v.abs() / (thickness * l);
        if field.is_finite() && field > peak.0 {
            peak = (field, t);
        }
        if let Some(eb) = limits.breakdown_field_at(l) {
            let ratio = field / eb;
            let entry = breakdown.get_or_insert((f64::NEG_INFINITY, None));
            entry.0 = entry.0.max(ratio);
            if ratio >= 1.0 && entry.1.is_none_or(|t0| t < t0) {
                entry.1 = Some(t);
            }
        }
        if let Some(lr) = rupture {
            let ratio = in_plane / lr;
            let entry = stretch.get_or_insert((f64::NEG_INFINITY, None));
            entry.0 = entry.0.max(ratio);
            if ratio >= 1.0 && entry.1.is_none_or(|t0| t < t0) {
                entry.1 = Some(t);
            }
        }
        if tension {
            let s = in_plane_true_stress(law, eps, l, v / thickness);
            let entry = stress.get_or_insert((f64::INFINITY, t, None));
            if s < entry.0 {
                entry.0 = s;
                entry.1 = t;
            }
            if s < tension_floor && entry.2.is_none_or(|t0| t < t0) {
                entry.2 = Some(t);
            }
        }
    };
    for i in 0..run.time.len().min(run.lambda.len()).min(run.voltage.len()) {
        let l = run.lambda[i];
        let in_plane = run.in_plane_max.map_or(1.0 / l.sqrt(), |m| m[i]);
        visit(run.time[i], l, run.voltage[i], in_plane);
    }
    if run.in_plane_max.is_none() {
        for p in run.turning_points {
            visit(
                p.time,
                p.value,
                (run.voltage_at)(p.time),
                1.0 / p.value.sqrt(),
            );
        }
    }
    let mut crossings: Vec<LimitCrossing> = [
        (Limit::Breakdown, breakdown.and_then(|b| b.1)),
        (Limit::Rupture, stretch.and_then(|b| b.1)),
        (Limit::TensionLoss, stress.and_then(|s| s.2)),
        (Limit::PullIn, run.collapsed_at),
    ]
    .into_iter()
    .filter_map(|(limit, t)| t.map(|time| LimitCrossing { limit, time }))
    .collect();
    crossings.sort_by(|a, b| a.time.total_cmp(&b.time));
    let margin = |v: Option<f64>| v.map(|vc| 1.0 - amplitude / vc);
    LimitReport {
        peak_true_field_v_per_m: peak.0,
        peak_true_field_time_s: peak.1,
        breakdown_margin: breakdown.map(|b| 1.0 - b.0),
        rupture_margin: stretch.map(|s| 1.0 - s.0),
        min_in_plane_stress_pa: stress.map(|s| s.0),
        min_in_plane_stress_time_s: stress.map(|s| s.1),
        static_pull_in_margin: margin(static_pull_in_v),
        dynamic_pull_in_margin: margin(dynamic_pull_in_v),
        crossings,
    }
}

/// The boundaries of the failure envelope at one pre-stretch: the smallest V₀ (V,
/// one-eighth model) at which each limit is reached, `None` where it is not reached
/// below the envelope's highest voltage (or has no limit set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeRow {
    /// λₚ.
    pub prestretch: f64,
    /// Static pull-in voltage (slow ramp), V.
    pub static_pull_in_v: Option<f64>,
    /// Breakdown on the slow ramp, V.
    pub static_breakdown_v: Option<f64>,
    /// Rupture on the slow ramp, V.
    pub static_rupture_v: Option<f64>,
    /// Dynamic pull-in (step), V.
    pub dynamic_pull_in_v: Option<f64>,
    /// Breakdown at the thin turning point of a step, V.
    pub step_breakdown_v: Option<f64>,
    /// Rupture at the thin turning point of a step, V.
    pub step_rupture_v: Option<f64>,
    /// Loss of tension during a step's excursion, V (0: already without a voltage).
    pub step_tension_loss_v: Option<f64>,
}

impl EnvelopeRow {
    /// The highest allowable V₀ of the slow ramp (the lowest static boundary), V.
    pub fn static_allowable_v(&self) -> Option<f64> {
        [
            self.static_pull_in_v,
            self.static_breakdown_v,
            self.static_rupture_v,
        ]
        .into_iter()
        .flatten()
        .reduce(f64::min)
    }

    /// The highest allowable step V₀ (the lowest step boundary), V.
    pub fn step_allowable_v(&self) -> Option<f64> {
        [
            self.dynamic_pull_in_v,
            self.step_breakdown_v,
            self.step_rupture_v,
            self.step_tension_loss_v,
        ]
        .into_iter()
        .flatten()
        .reduce(f64::min)
    }
}

/// The failure envelope of `material` (half-thickness `thickness`, preload
/// `released` or dead load) at each pre-stretch of `prestretches`, for V₀ up to
/// `max_voltage` (module docs). Pre-stretches the material cannot take (a Gent
/// lock) are refused.
pub fn envelope(
    material: &Material,
    thickness: f64,
    released: bool,
    prestretches: &[f64],
    max_voltage: f64,
) -> Result<Vec<EnvelopeRow>> {
    crate::base::error::require_positive("thickness", thickness)?;
    crate::base::error::require_positive("voltage range", max_voltage)?;
    prestretches
        .iter()
        .map(|&lp| envelope_row(material, thickness, released, lp, max_voltage))
        .collect()
}

/// The first λ of a logarithmic scan from `from` down to `to` (`to` < `from`) at
/// which `reached(λ)`, refined by bisection; `None` if never.
fn first_along(from: f64, to: f64, reached: impl Fn(f64) -> bool) -> Option<f64> {
    let r = scan_ratio();
    let mut prev = from;
    let mut l = from * r;
    while l > to {
        if reached(l) {
            let (mut hi, mut lo) = (prev, l);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if reached(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(lo);
        }
        prev = l;
        l *= r;
    }
    None
}

/// Voltages of the scan of a step below the field that holds the starting state.
const THICKENING_POINTS: usize = 64;

fn envelope_row(
    material: &Material,
    h0: f64,
    released: bool,
    lp: f64,
    v_max: f64,
) -> Result<EnvelopeRow> {
    crate::physics::prestretch::validate_prestretch(lp)?;
    material.check_prestretch(lp, None)?;
    let law = material.law();
    let eps = material.dielectric();
    let limits = material.limits();
    let lambda_r = material.rupture_stretch();
    let prestress = crate::physics::prestretch::nominal_prestress(material, lp)?;
    let q = if released { 0.0 } else { prestress };
    let start = crate::physics::prestretch::thickness_stretch(lp);
    let rest = if released { 1.0 } else { start };
    let within = |v: Option<f64>| v.filter(|v| *v <= v_max);
    let broken = |l: f64, field: f64| {
        limits
            .breakdown_field_at(l)
            .is_some_and(|eb| field / l >= eb)
    };
    let torn = |l: f64| lambda_r.is_some_and(|r| 1.0 / l.sqrt() >= r);

    // Slow ramp: along the stable branch from rest, V = H₀·E_s(λ), to the peak.
    let peak = crate::physics::statics::pull_in(law, eps, q, rest);
    let floor = peak.map_or(rest * SCAN_FLOOR, |p| p.lambda);
    let es = |l: f64| field_squared(law, eps, q, l).max(0.0).sqrt();
    let ramp = |cond: &dyn Fn(f64) -> bool| {
        if cond(rest) {
            return Some(0.0);
        }
        first_along(rest, floor, cond).map(|l| h0 * es(l))
    };
    let static_breakdown_v = ramp(&|l| broken(l, es(l)));
    let static_rupture_v = ramp(&|l| torn(l));

    // Step from the pre-stretched state.
    let dynamic = dynamic_pull_in(law, eps, q, start);
    let dynamic_pull_in_v = dynamic.map(|d| d.field * h0);
    let en = StepEnergy::new(law, eps, q, start);
    let hold = en.start_field_squared().max(0.0).sqrt(); // E_s(λ₀)
    let tension_floor = -1e-9 * law.shear_modulus();
    let slack = |lo: f64, hi: f64, field: f64| {
        (0..=32).any(|i| {
            let l = lo * math::pow(hi / lo, i as f64 / 32.0);
            in_plane_true_stress(law, eps, l, field) < tension_floor
        })
    };
    // Below E_s(λ₀) the film thickens first: λ* = λ₀, λ⁺ from the energy.
    let mut step_breakdown_v = None;
    let mut step_rupture_v = torn(start).then_some(0.0);
    let mut step_tension_loss_v = None;
    if hold > 0.0 {
        if step_breakdown_v.is_none() {
            step_breakdown_v = limits
                .breakdown_field_at(start)
                .map(|eb| eb * start)
                .filter(|e| *e < hold)
                .map(|e| e * h0);
        }
        let thickening_slack = |field: f64| {
            step_excursion(law, eps, q, start, field, dynamic)
                .is_none_or(|x| slack(x.thinnest, x.thickest, field))
        };
        let mut prev = 0.0;
        for i in 0..=THICKENING_POINTS {
            let e = hold * i as f64 / THICKENING_POINTS as f64;
            if thickening_slack(e) {
                let (mut lo, mut hi) = (prev, e);
                if i > 0 {
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if thickening_slack(mid) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                }
                step_tension_loss_v = Some(hi * h0);
                break;
            }
            prev = e;
        }
    }
    // Above it the film thins: along λ* from λ₀ to the barrier, V = H₀·√ℱ(λ*).
    let step_floor = dynamic.map_or(start * SCAN_FLOOR, |d| d.lambda);
    let field_at = |l: f64| en.ratio(l).max(0.0).sqrt();
    // At λ* → λ₀ the field tends to E_s(λ₀) (`hold`).
    let thinning = |cond: &dyn Fn(f64, f64) -> bool| {
        if cond(start, hold) {
            return Some(h0 * hold);
        }
        if step_floor >= start {
            return None;
        }
        first_along(start, step_floor, |l| cond(l, field_at(l))).map(|l| h0 * field_at(l))
    };
    step_breakdown_v = step_breakdown_v.or_else(|| thinning(&broken));
    step_rupture_v = step_rupture_v.or_else(|| thinning(&|l, _| torn(l)));
    step_tension_loss_v = step_tension_loss_v.or_else(|| thinning(&|l, e| slack(l, start, e)));
    // At the instant of the step the film is still at λ₀: σ₁ = σ₁(λ₀, 0) − ε(E/λ₀)²
    // falls below 0 once E ≥ λ₀·√(σ₁(λ₀, 0)/ε) (0 for a film without tension).
    let instant = h0
        * start
        * (in_plane_true_stress(law, eps, start, 0.0).max(0.0) / eps.force(start)).sqrt();
    step_tension_loss_v = Some(step_tension_loss_v.map_or(instant, |v| v.min(instant)));
    let below_dynamic =
        |v: Option<f64>| within(v).filter(|v| dynamic_pull_in_v.is_none_or(|vd| *v < vd));
    let below_static =
        |v: Option<f64>| within(v).filter(|v| peak.is_none_or(|p| *v < p.field * h0));
    Ok(EnvelopeRow {
        prestretch: lp,
        static_pull_in_v: within(peak.map(|p| p.field * h0)),
        static_breakdown_v: below_static(static_breakdown_v),
        static_rupture_v: below_static(static_rupture_v),
        dynamic_pull_in_v: within(dynamic_pull_in_v),
        step_breakdown_v: below_dynamic(step_breakdown_v),
        step_rupture_v: below_dynamic(step_rupture_v),
        step_tension_loss_v: below_dynamic(step_tension_loss_v),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::{InvariantModel, Ogden};
    use approx::assert_relative_eq;

    fn neo_hookean(mu: f64) -> ConstitutiveLaw {
        ConstitutiveLaw::Ogden(Ogden::new(&[mu], &[2.0]).unwrap())
    }

    /// max over λ of λ(1 − λ)(λ + 2)/(1 + λ), by its stationarity condition
    /// (a cubic-over-quadratic: the numerator of the derivative is
    /// −λ⁴ − 2λ³ − λ² − 2λ + 2 ... solved here by bisection on the derivative).
    fn neo_hookean_ratio_max() -> (f64, f64) {
        let f = |l: f64| l * (1.0 - l) * (l + 2.0) / (1.0 + l);
        // f' = 0 ⇔ (2 − 2λ − 3λ²)(1 + λ) − λ(1 − λ)(λ + 2) = 0.
        let g = |l: f64| (2.0 - 2.0 * l - 3.0 * l * l) * (1.0 + l) - l * (1.0 - l) * (l + 2.0);
        let (mut lo, mut hi) = (0.1, 0.9);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let l = 0.5 * (lo + hi);
        (l, f(l))
    }

    #[test]
    fn neo_hookean_dynamic_pull_in_is_the_energy_method_maximum() {
        let (mu, eps) = (1e5, 4e-11);
        let d = dynamic_pull_in(&neo_hookean(mu), eps, 0.0, 1.0).unwrap();
        let (lm, fmax) = neo_hookean_ratio_max();
        assert_relative_eq!(d.lambda, lm, max_relative = 1e-6);
        assert_relative_eq!(
            d.field / (mu / eps).sqrt(),
            fmax.sqrt(),
            max_relative = 1e-12
        );
        assert!((d.field / (mu / eps).sqrt() - 0.6470).abs() < 1e-4);
        // Below the static 0.687·√(μ/ε), by 5.9 %.
        let s = crate::physics::statics::pull_in(&neo_hookean(mu), eps, 0.0, 1.0).unwrap();
        assert_relative_eq!(d.field / s.field, 0.94125, epsilon = 1e-4);
    }

    #[test]
    fn step_turning_points_conserve_the_energy() {
        let (mu, eps) = (1e5, 4e-11);
        let law = neo_hookean(mu);
        let d = dynamic_pull_in(&law, eps, 0.0, 1.0).unwrap();
        let en = StepEnergy::new(&law, eps, 0.0, 1.0);
        for frac in [0.2, 0.6, 0.9, 0.999] {
            let e = frac * d.field;
            let x = step_excursion(&law, eps, 0.0, 1.0, e, Some(d)).unwrap();
            assert!(x.thinnest < 1.0 && x.thinnest > d.lambda, "{x:?}");
            let d0 = en.delta(x.thinnest, e * e);
            assert!(d0.abs() < 1e-9 * mu, "{frac}: {x:?} ΔU = {d0:e}");
        }
        assert!(step_excursion(&law, eps, 0.0, 1.0, 1.0001 * d.field, Some(d)).is_none());
    }

    #[test]
    fn a_stiffening_law_has_no_dynamic_pull_in_and_gent_follows_its_static_peak() {
        // The Ogden presets stiffen before any peak (no static pull-in either).
        let m = Material::vhb4910();
        assert!(crate::physics::statics::pull_in(m.law(), m.permittivity(), 0.0, 1.0).is_none());
        assert!(dynamic_pull_in(m.law(), m.permittivity(), 0.0, 1.0).is_none());
        // Gent: a dynamic pull-in exactly when a static peak exists, and below it.
        let (mu, eps) = (5e4, 4e-11);
        let jc = crate::physics::statics::gent_critical_jlim(mu, eps, 1.0).unwrap();
        for j in [2.0 * jc, 10.0 * jc, 1e4] {
            let law = ConstitutiveLaw::Invariant(InvariantModel::Gent {
                shear_modulus: mu,
                jlim: j,
            });
            let s = crate::physics::statics::pull_in(&law, eps, 0.0, 1.0).unwrap();
            let d = dynamic_pull_in(&law, eps, 0.0, 1.0).unwrap();
            assert!(d.field < s.field, "J = {j}: {} vs {}", d.field, s.field);
        }
    }

    #[test]
    fn a_film_starting_past_its_static_peak_pulls_in_above_the_field_that_holds_it() {
        // Released at λp = 1.5, a neo-Hookean film starts at λ = 0.444 < λ_c = 0.63.
        let (mu, eps) = (1e5, 4e-11);
        let law = neo_hookean(mu);
        let start = 1.0 / 2.25;
        let d = dynamic_pull_in(&law, eps, 0.0, start).unwrap();
        assert_eq!(d.lambda, start);
        assert_relative_eq!(
            d.field * d.field,
            field_squared(&law, eps, 0.0, start),
            max_relative = 1e-12
        );
        // Below it the film thickens first and returns to λ0.
        let x = step_excursion(&law, eps, 0.0, start, 0.9 * d.field, Some(d)).unwrap();
        assert_eq!(x.thinnest, start);
        assert!(x.thickest > start);
    }

    #[test]
    fn in_plane_stress_at_a_dead_loaded_equilibrium_is_the_load() {
        let m = Material::vhb4910();
        let lp = 1.6;
        let q = crate::physics::prestretch::nominal_prestress(&m, lp).unwrap();
        let rest = 1.0 / (lp * lp);
        for e in [0.0, 2e6, 5e6] {
            let l = crate::physics::statics::equilibrium(m.law(), m.permittivity(), q, rest, e)
                .unwrap();
            let s = in_plane_true_stress(m.law(), m.permittivity(), l, e);
            assert_relative_eq!(s, q / l.sqrt(), max_relative = 1e-8);
        }
    }
}
