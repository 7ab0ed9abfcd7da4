//! Fitting a hyperelastic law to measured stress–stretch curves.
//!
//! ## The three test modes
//! An incompressible isotropic film with principal stretches (λ₁, λ₂, λ₃ = 1/(λ₁λ₂))
//! and σ₃ = 0 carries the in-plane nominal stresses P₁ = ∂W̃/∂λ₁, P₂ = ∂W̃/∂λ₂ of
//! W̃(λ₁, λ₂) = W(λ₁, λ₂, 1/(λ₁λ₂)) — the same energy W the dynamics use
//! ([`crate::physics::material::Hyperelastic::biaxial_nominal_stresses`]). A test stretches
//! the specimen by λ along 1:
//!
//! | mode | (λ₁, λ₂) | measured |
//! |---|---|---|
//! | uniaxial tension | (λ, λ^(−1/2)) | P₁ (P₂ = 0 by symmetry) |
//! | equibiaxial tension | (λ, λ) | P₁ = P₂ (the pre-stress s(λₚ) of the DEA) |
//! | pure shear (planar) | (λ, 1) | P₁ |
//!
//! ## The fit
//! The parameters minimise Σ_modes (w_m/n_m) Σ_k r_k² — each mode weighs as its weight
//! w_m (1 by default), whatever its number of points n_m — with the relative residual
//! r = (P_model(λ_k) − P_k)/|P_k| (points with P_k = 0 carry no relative error and are
//! left out), or the absolute r = (P_model − P_k)/P_ref with P_ref the largest |P_k| of
//! all data. Levenberg–Marquardt (the `levenberg-marquardt` crate) runs from several
//! deterministic starts (one per combination of exponents for Ogden) on transformed
//! parameters that keep the law admissible: μ > 0 (neo-Hookean, Gent), J_lim above the
//! largest I₁ − 3 of the data (Gent), μᵢ = sᵢe^(mᵢ), αᵢ = sᵢe^(aᵢ) with a fixed sign sᵢ
//! per start (Ogden, so μᵢαᵢ > 0). Mooney–Rivlin and Yeoh are linear in their
//! constants and fitted unconstrained; a small-strain modulus μ₀ ≤ 0 is refused.
//!
//! ## How good
//! Per mode: R² = 1 − SS_res/SS_tot of the stresses, the RMS of the absolute error
//! (Pa) and of the relative error. Parameters: standard errors from the covariance
//! s²(JᵀJ)⁻¹ of the physical parameters at the optimum (J the Jacobian of the
//! weighted residuals, s² = SSR/(n − p)), and 95 % confidence intervals ±t·se with
//! Student's t quantile for n − p degrees of freedom ([`t_quantile_975`]). Stability (Drucker, per mode):
//! dP/dλ > 0; checked over the fitted range (a fit that loses it there is refused)
//! and reported on λ ∈ [0.2, 10] outside it.

use crate::base::error::{Error, Result};
use crate::base::math;
use crate::physics::material::{ConstitutiveLaw, Hyperelastic, InvariantModel, Ogden};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};
use std::path::Path;

/// A deformation mode of a mechanical test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mode {
    /// Uniaxial tension (or compression): (λ₁, λ₂) = (λ, λ^(−1/2)).
    Uniaxial,
    /// Equibiaxial tension: (λ₁, λ₂) = (λ, λ).
    Equibiaxial,
    /// Pure shear (planar tension): (λ₁, λ₂) = (λ, 1).
    PureShear,
}

impl Mode {
    /// Every mode, in this order.
    pub const ALL: [Mode; 3] = [Mode::Uniaxial, Mode::Equibiaxial, Mode::PureShear];

    /// The mode's name as written in files and flags (`uniaxial`, `equibiaxial`,
    /// `pure-shear`).
    pub fn name(self) -> &'static str {
        match self {
            Mode::Uniaxial => "uniaxial",
            Mode::Equibiaxial => "equibiaxial",
            Mode::PureShear => "pure-shear",
        }
    }

    /// The in-plane stretches (λ₁, λ₂) at the test stretch λ.
    pub fn stretches(self, lambda: f64) -> (f64, f64) {
        match self {
            Mode::Uniaxial => (lambda, math::pow(lambda, -0.5)),
            Mode::Equibiaxial => (lambda, lambda),
            Mode::PureShear => (lambda, 1.0),
        }
    }

    /// The nominal stress P₁ of `law` at the test stretch λ, Pa.
    pub fn nominal_stress(self, law: &ConstitutiveLaw, lambda: f64) -> f64 {
        let (l1, l2) = self.stretches(lambda);
        law.biaxial_nominal_stresses(l1, l2).0
    }

    /// dP₁/dλ by a central difference (relative step 1e-6), Pa.
    pub fn tangent(self, law: &ConstitutiveLaw, lambda: f64) -> f64 {
        let h = 1e-6 * lambda;
        (self.nominal_stress(law, lambda + h) - self.nominal_stress(law, lambda - h)) / (2.0 * h)
    }
}

impl std::str::FromStr for Mode {
    type Err = Error;
    /// `uniaxial`, `equibiaxial`, `pure-shear` (or `pure_shear`).
    fn from_str(s: &str) -> Result<Mode> {
        let t = s.trim().to_ascii_lowercase().replace('_', "-");
        Mode::ALL
            .into_iter()
            .find(|m| m.name() == t)
            .ok_or_else(|| {
                Error::invalid("mode", s, "a mode is uniaxial, equibiaxial or pure-shear")
            })
    }
}

/// The weights of the modes (in [`Mode::ALL`] order) from (mode, weight) pairs, 1
/// where a mode is not named. Refused: a mode without data among `curves`, a mode
/// named twice, a weight that is not a finite number ≥ 0.
pub fn mode_weights(pairs: &[(Mode, f64)], curves: &[Curve]) -> Result<[f64; 3]> {
    let mut w = [1.0; 3];
    let mut seen = [false; 3];
    for &(mode, x) in pairs {
        if !curves.iter().any(|c| c.mode == mode) {
            return Err(Error::invalid(
                "weights",
                &format!("{}={x}", mode.name()),
                "there are no data of this mode to weigh",
            ));
        }
        let i = Mode::ALL.iter().position(|m| *m == mode).expect("a mode");
        if std::mem::replace(&mut seen[i], true) {
            return Err(Error::invalid(
                "weights",
                mode.name(),
                "each mode is weighted once",
            ));
        }
        if !(x.is_finite() && x >= 0.0) {
            return Err(Error::out_of_range(
                "weight",
                x,
                "must be a finite number >= 0",
            ));
        }
        w[i] = x;
    }
    Ok(w)
}

/// The measured curve of one mode: stretches and nominal stresses (Pa).
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The deformation mode.
    pub mode: Mode,
    /// Test stretches λ, strictly increasing.
    pub stretch: Vec<f64>,
    /// Nominal stresses P, Pa.
    pub stress: Vec<f64>,
}

impl Curve {
    /// Checks the points: finite, λ > 0 strictly increasing, the stress's sign that
    /// of λ − 1 (tension above 1, compression below), at least two points.
    pub fn new(mode: Mode, stretch: Vec<f64>, stress: Vec<f64>) -> Result<Curve> {
        let bad = |row: usize, why: &str| {
            Error::invalid(
                mode.name(),
                &format!("point {}", row + 1),
                &format!(
                    "{why} (λ = {}, P = {} Pa)",
                    crate::base::error::number(stretch[row]),
                    crate::base::error::number(stress[row])
                ),
            )
        };
        if stretch.len() != stress.len() {
            return Err(Error::invalid(
                mode.name(),
                &format!("{} stretches, {} stresses", stretch.len(), stress.len()),
                "every point needs a stretch and a stress",
            ));
        }
        if stretch.len() < 2 {
            return Err(Error::invalid(
                mode.name(),
                &format!("{} points", stretch.len()),
                "a curve needs at least 2 points",
            ));
        }
        for k in 0..stretch.len() {
            let (l, p) = (stretch[k], stress[k]);
            if !(l.is_finite() && p.is_finite()) {
                return Err(bad(k, "not a finite number"));
            }
            if l <= 0.0 {
                return Err(bad(k, "a stretch must be > 0"));
            }
            if k > 0 && l <= stretch[k - 1] {
                return Err(bad(k, "the stretches must increase from point to point"));
            }
            if (l - 1.0) * p < 0.0 {
                return Err(bad(
                    k,
                    if l < 1.0 {
                        "a stretch below 1 (compression) with a tensile stress"
                    } else {
                        "a stretch above 1 (tension) with a compressive stress"
                    },
                ));
            }
        }
        Ok(Curve {
            mode,
            stretch,
            stress,
        })
    }

    /// Reads a curve from CSV text with the header `stretch,nominal_stress_pa` (or
    /// `_kpa`, `_mpa`: converted to Pa). Errors name the file and the row.
    pub fn from_csv_str(mode: Mode, text: &str, path: &Path) -> Result<Curve> {
        let file_err = |message: String| Error::File {
            path: path.to_path_buf(),
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| {
            file_err("is empty: expected the header stretch,nominal_stress_pa".into())
        })?;
        let cols: Vec<String> = header
            .split(',')
            .map(|c| c.trim().trim_start_matches('\u{feff}').to_ascii_lowercase())
            .collect();
        let scale = match cols.iter().map(String::as_str).collect::<Vec<_>>()[..] {
            ["stretch", "nominal_stress_pa"] => 1.0,
            ["stretch", "nominal_stress_kpa"] => 1e3,
            ["stretch", "nominal_stress_mpa"] => 1e6,
            _ => {
                return Err(file_err(format!(
                    "line 1: the header is '{}': expected stretch,nominal_stress_pa (or nominal_stress_kpa, nominal_stress_mpa)",
                    header.trim()
                )))
            }
        };
        let (mut stretch, mut stress) = (Vec::new(), Vec::new());
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let number = |s: &str| s.parse::<f64>().ok();
            match cells[..] {
                [l, p] => match (number(l), number(p)) {
                    (Some(l), Some(p)) => {
                        stretch.push(l);
                        stress.push(p * scale);
                    }
                    _ => {
                        return Err(file_err(format!(
                            "line {}: '{}' is not two numbers",
                            i + 1,
                            line.trim()
                        )))
                    }
                },
                _ => {
                    return Err(file_err(format!(
                        "line {}: expected 2 cells (stretch, stress), found {}",
                        i + 1,
                        cells.len()
                    )))
                }
            }
        }
        Curve::new(mode, stretch, stress).map_err(|e| file_err(e.to_string()))
    }

    /// Reads a curve file (at most [`crate::base::input::MAX_INPUT_BYTES`]).
    pub fn from_csv_file(mode: Mode, path: &Path) -> Result<Curve> {
        let text = crate::base::input::read_text(path, crate::base::input::MAX_INPUT_BYTES)?;
        Curve::from_csv_str(mode, &text, path)
    }

    /// The points that count in a fit with `error` ([`counts`]).
    pub fn counted(&self, error: ErrorMeasure) -> usize {
        self.stretch
            .iter()
            .zip(&self.stress)
            .filter(|(l, s)| counts(error, **l, **s))
            .count()
    }

    /// The smallest and largest stretch.
    pub fn range(&self) -> (f64, f64) {
        (self.stretch[0], self.stretch[self.stretch.len() - 1])
    }
}

/// Whether the point (λ, P) counts in a fit with `error`: always with absolute errors;
/// with relative errors not at P = 0 (no relative error) nor at λ = 1 (the unloaded
/// state: every law gives P = 0 there, so its relative error is −100 % whatever the
/// parameters; a stress measured there is warned about).
pub fn counts(error: ErrorMeasure, stretch: f64, stress: f64) -> bool {
    error == ErrorMeasure::Absolute || (stress != 0.0 && stretch != 1.0)
}

/// A constitutive law to fit, with its number of terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelSpec {
    /// μ.
    NeoHookean,
    /// C₁₀, C₀₁.
    MooneyRivlin,
    /// C₁₀, C₂₀, C₃₀.
    Yeoh,
    /// μ, J_lim.
    Gent,
    /// μᵢ, αᵢ for i = 1…N (N = 1…4).
    Ogden(usize),
}

impl std::str::FromStr for ModelSpec {
    type Err = Error;
    fn from_str(s: &str) -> Result<ModelSpec> {
        let t = s.trim().to_ascii_lowercase().replace('_', "-");
        Ok(match t.as_str() {
            "neo-hookean" | "neohookean" => ModelSpec::NeoHookean,
            "mooney-rivlin" | "mooneyrivlin" => ModelSpec::MooneyRivlin,
            "yeoh" => ModelSpec::Yeoh,
            "gent" => ModelSpec::Gent,
            _ => match t.strip_prefix("ogden") {
                Some("") => {
                    return Err(Error::invalid(
                        "model",
                        s,
                        "give Ogden's number of terms: ogden:1 … ogden:4",
                    ))
                }
                Some(n) => match n.strip_prefix(':').and_then(|n| n.parse().ok()) {
                    Some(n @ 1..=4) => ModelSpec::Ogden(n),
                    _ => {
                        return Err(Error::invalid(
                            "model",
                            s,
                            "Ogden takes 1 to 4 terms: ogden:1 … ogden:4",
                        ))
                    }
                },
                None => {
                    return Err(Error::invalid(
                        "model",
                        s,
                        "expected neo-hookean, mooney-rivlin, yeoh, gent or ogden:N (N = 1…4)",
                    ))
                }
            },
        })
    }
}

impl std::fmt::Display for ModelSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelSpec::NeoHookean => write!(f, "neo-hookean"),
            ModelSpec::MooneyRivlin => write!(f, "mooney-rivlin"),
            ModelSpec::Yeoh => write!(f, "yeoh"),
            ModelSpec::Gent => write!(f, "gent"),
            ModelSpec::Ogden(n) => write!(f, "ogden:{n}"),
        }
    }
}

impl ModelSpec {
    /// The number of parameters.
    pub fn parameter_count(self) -> usize {
        match self {
            ModelSpec::NeoHookean => 1,
            ModelSpec::MooneyRivlin | ModelSpec::Gent => 2,
            ModelSpec::Yeoh => 3,
            ModelSpec::Ogden(n) => 2 * n,
        }
    }

    /// The parameters' names, in the order of [`Fit::parameters`] (`mu_1`, `alpha_1`, …
    /// for Ogden; the material file's keys otherwise).
    pub fn parameter_names(self) -> Vec<String> {
        match self {
            ModelSpec::NeoHookean => vec!["shear_modulus".into()],
            ModelSpec::MooneyRivlin => vec!["c10".into(), "c01".into()],
            ModelSpec::Yeoh => vec!["c10".into(), "c20".into(), "c30".into()],
            ModelSpec::Gent => vec!["shear_modulus".into(), "jlim".into()],
            ModelSpec::Ogden(n) => (1..=n)
                .flat_map(|i| [format!("mu_{i}"), format!("alpha_{i}")])
                .collect(),
        }
    }

    /// The law of the physical parameters `p` (in [`ModelSpec::parameter_names`] order).
    pub fn law(self, p: &[f64]) -> Result<ConstitutiveLaw> {
        Ok(match self {
            ModelSpec::NeoHookean => ConstitutiveLaw::Invariant(InvariantModel::NeoHookean {
                shear_modulus: p[0],
            }),
            ModelSpec::MooneyRivlin => ConstitutiveLaw::Invariant(InvariantModel::MooneyRivlin {
                c10: p[0],
                c01: p[1],
            }),
            ModelSpec::Yeoh => ConstitutiveLaw::Invariant(InvariantModel::Yeoh {
                c10: p[0],
                c20: p[1],
                c30: p[2],
            }),
            ModelSpec::Gent => ConstitutiveLaw::Invariant(InvariantModel::Gent {
                shear_modulus: p[0],
                jlim: p[1],
            }),
            ModelSpec::Ogden(_) => {
                let mu: Vec<f64> = p.iter().step_by(2).copied().collect();
                let alpha: Vec<f64> = p.iter().skip(1).step_by(2).copied().collect();
                ConstitutiveLaw::Ogden(Ogden::new(&mu, &alpha)?)
            }
        })
    }
}

/// The error measure of the fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorMeasure {
    /// (P_model − P)/|P| (the default: every point counts alike, small stresses too).
    Relative,
    /// (P_model − P)/P_ref, P_ref the largest |P| of the data.
    Absolute,
}

impl std::str::FromStr for ErrorMeasure {
    type Err = Error;
    fn from_str(s: &str) -> Result<ErrorMeasure> {
        match s.trim().to_ascii_lowercase().as_str() {
            "relative" => Ok(ErrorMeasure::Relative),
            "absolute" => Ok(ErrorMeasure::Absolute),
            _ => Err(Error::invalid(
                "error measure",
                s,
                "expected relative or absolute",
            )),
        }
    }
}

/// What to fit, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSettings {
    /// The law.
    pub model: ModelSpec,
    /// The error measure.
    pub error: ErrorMeasure,
    /// Weight per mode (in [`Mode::ALL`] order; ≥ 0), 1 by default.
    pub weights: [f64; 3],
}

impl FitSettings {
    /// `model` with relative errors and equal weights.
    pub fn new(model: ModelSpec) -> FitSettings {
        FitSettings {
            model,
            error: ErrorMeasure::Relative,
            weights: [1.0; 3],
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its name ([`ModelSpec::parameter_names`]).
    pub name: String,
    /// Its value (Pa for moduli; exponents and J_lim are pure numbers).
    pub value: f64,
    /// Its standard error (NaN when the data do not identify it: a singular JᵀJ).
    pub standard_error: f64,
    /// The 95 % confidence interval [value − t·se, value + t·se].
    pub ci95: [f64; 2],
}

/// How well one mode is fitted.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeFit {
    /// The mode.
    pub mode: Mode,
    /// Its points.
    pub points: usize,
    /// Its stretch range.
    pub range: (f64, f64),
    /// R² = 1 − SS_res/SS_tot of the stresses.
    pub r_squared: f64,
    /// RMS of P_model − P, Pa.
    pub rms_pa: f64,
    /// RMS of (P_model − P)/|P| over the points with P ≠ 0.
    pub rms_relative: f64,
    /// The model's stresses at the data's stretches, Pa.
    pub model_stress: Vec<f64>,
}

/// Where a mode's Drucker stability (dP/dλ > 0) holds around λ = 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// The mode.
    pub mode: Mode,
    /// The smallest stretch of [0.2, 1] down to which it holds.
    pub stable_from: f64,
    /// The largest stretch of [1, 10] up to which it holds.
    pub stable_to: f64,
    /// Whether the range ends below at the law's lock (a Gent film's stress grows
    /// without bound there: not a loss of stability) rather than where dP/dλ ≤ 0.
    pub locks_below: bool,
    /// Whether it ends above at the lock.
    pub locks_above: bool,
}

/// A fitted law and how good it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The law fitted.
    pub model: ModelSpec,
    /// The error measure.
    pub error: ErrorMeasure,
    /// The fitted law.
    pub law: ConstitutiveLaw,
    /// Its parameters.
    pub parameters: Vec<Parameter>,
    /// Its small-strain shear modulus μ₀, Pa.
    pub shear_modulus: f64,
    /// Per mode of the data.
    pub modes: Vec<ModeFit>,
    /// Per mode (all three: also where there are no data).
    pub stability: Vec<Stability>,
    /// The weighted sum of squared residuals.
    pub objective: f64,
    /// Residuals n and degrees of freedom n − p.
    pub degrees_of_freedom: usize,
    /// Starts tried, and those that reached an admissible optimum.
    pub starts: (usize, usize),
    /// What the user should know (a mode missing, stability lost near the data).
    pub warnings: Vec<String>,
}

/// The least-squares problem of one start, on transformed parameters q.
struct Problem<'a> {
    curves: &'a [Curve],
    settings: &'a FitSettings,
    transform: Transform,
    reference: f64,
    q: DVector<f64>,
}

/// From the optimiser's q to the physical parameters p, and dp/dq.
#[derive(Debug, Clone)]
enum Transform {
    /// p = q.
    Identity,
    /// μ = e^(q₀).
    NeoHookean,
    /// μ = e^(q₀), J_lim = J_min(1 + e^(q₁)).
    Gent { jmin: f64 },
    /// μᵢ = sᵢ e^(q₂ᵢ), αᵢ = sᵢ e^(q₂ᵢ₊₁).
    Ogden { signs: Vec<f64> },
}

impl Transform {
    fn physical(&self, q: &[f64]) -> Vec<f64> {
        match self {
            Transform::Identity => q.to_vec(),
            Transform::NeoHookean => vec![math::exp(q[0])],
            Transform::Gent { jmin } => vec![math::exp(q[0]), jmin * (1.0 + math::exp(q[1]))],
            Transform::Ogden { signs } => q
                .iter()
                .enumerate()
                .map(|(i, x)| signs[i / 2] * math::exp(*x))
                .collect(),
        }
    }

    /// dpᵢ/dqᵢ (every transform is diagonal).
    fn slope(&self, q: &[f64]) -> Vec<f64> {
        match self {
            Transform::Identity => vec![1.0; q.len()],
            Transform::NeoHookean => vec![math::exp(q[0])],
            Transform::Gent { jmin } => vec![math::exp(q[0]), jmin * math::exp(q[1])],
            Transform::Ogden { .. } => self.physical(q),
        }
    }

    fn internal(&self, p: &[f64]) -> Vec<f64> {
        match self {
            Transform::Identity => p.to_vec(),
            Transform::NeoHookean => vec![math::ln(p[0])],
            Transform::Gent { jmin } => vec![math::ln(p[0]), math::ln(p[1] / jmin - 1.0)],
            Transform::Ogden { .. } => p.iter().map(|x| math::ln(x.abs())).collect(),
        }
    }
}

/// Weighted residuals of the law with physical parameters `p` (None: inadmissible).
fn residuals(
    curves: &[Curve],
    settings: &FitSettings,
    reference: f64,
    p: &[f64],
) -> Option<Vec<f64>> {
    let law = settings.model.law(p).ok()?;
    let mut r = Vec::new();
    for c in curves {
        // Each mode weighs as its weight, whatever its number of points.
        let used = c.counted(settings.error).max(1);
        let w =
            (settings.weights[Mode::ALL.iter().position(|m| *m == c.mode)?] / used as f64).sqrt();
        if w == 0.0 {
            // A mode of weight 0 is left out (and its points do not count as data).
            continue;
        }
        for (l, s) in c.stretch.iter().zip(&c.stress) {
            if !counts(settings.error, *l, *s) {
                continue;
            }
            let model = c.mode.nominal_stress(&law, *l);
            let x = match settings.error {
                ErrorMeasure::Relative => (model - s) / s.abs(),
                ErrorMeasure::Absolute => (model - s) / reference,
            };
            if !x.is_finite() {
                return None;
            }
            r.push(w * x);
        }
    }
    Some(r)
}

/// The Jacobian of [`residuals`] in the physical parameters (central differences).
fn jacobian(
    curves: &[Curve],
    settings: &FitSettings,
    reference: f64,
    p: &[f64],
) -> Option<DMatrix<f64>> {
    let n = residuals(curves, settings, reference, p)?.len();
    let mut j = DMatrix::zeros(n, p.len());
    for k in 0..p.len() {
        let h = 1e-6 * p[k].abs().max(1e-3);
        let mut up = p.to_vec();
        let mut down = p.to_vec();
        up[k] += h;
        down[k] -= h;
        let ru = residuals(curves, settings, reference, &up)?;
        let rd = residuals(curves, settings, reference, &down)?;
        for i in 0..n {
            j[(i, k)] = (ru[i] - rd[i]) / (2.0 * h);
        }
    }
    Some(j)
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, q: &DVector<f64>) {
        self.q.copy_from(q);
    }

    fn params(&self) -> DVector<f64> {
        self.q.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let p = self.transform.physical(self.q.as_slice());
        residuals(self.curves, self.settings, self.reference, &p).map(DVector::from_vec)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let q = self.q.as_slice();
        let p = self.transform.physical(q);
        let mut j = jacobian(self.curves, self.settings, self.reference, &p)?;
        for (k, d) in self.transform.slope(q).iter().enumerate() {
            j.column_mut(k).scale_mut(*d);
        }
        Some(j)
    }
}

/// The small-strain shear modulus of a neo-Hookean fit to the data by linear least
/// squares (P = μ·g(λ) with g the neo-Hookean shape of each mode): the scale of every
/// start.
fn modulus_estimate(curves: &[Curve]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for c in curves {
        for (l, s) in c.stretch.iter().zip(&c.stress) {
            let g = match c.mode {
                Mode::Uniaxial => l - l.powi(-2),
                Mode::Equibiaxial => l - l.powi(-5),
                Mode::PureShear => l - l.powi(-3),
            };
            num += g * s;
            den += g * g;
        }
    }
    if den > 0.0 && num > 0.0 {
        num / den
    } else {
        1e5
    }
}

/// The largest I₁ − 3 the data reach (a Gent law must lock beyond it).
fn largest_i1(curves: &[Curve]) -> f64 {
    curves
        .iter()
        .flat_map(|c| {
            c.stretch.iter().map(move |l| {
                let (l1, l2) = c.mode.stretches(*l);
                l1 * l1 + l2 * l2 + (l1 * l2).powi(-2) - 3.0
            })
        })
        .fold(0.0, f64::max)
}

/// The starts of `model` (physical parameters, and their transform).
fn starts(model: ModelSpec, mu: f64, jmin: f64) -> Vec<(Vec<f64>, Transform)> {
    match model {
        ModelSpec::NeoHookean => vec![(vec![mu], Transform::NeoHookean)],
        ModelSpec::MooneyRivlin => vec![
            (vec![0.45 * mu, 0.05 * mu], Transform::Identity),
            (vec![0.25 * mu, 0.25 * mu], Transform::Identity),
        ],
        ModelSpec::Yeoh => vec![
            (vec![0.5 * mu, 0.0, 0.0], Transform::Identity),
            (vec![0.5 * mu, -0.01 * mu, 1e-4 * mu], Transform::Identity),
        ],
        ModelSpec::Gent => [2.0, 10.0]
            .iter()
            .map(|f| (vec![mu, jmin * f], Transform::Gent { jmin }))
            .collect(),
        ModelSpec::Ogden(n) => {
            // Every combination of n distinct exponents from this list: stiffening
            // and softening terms, positive and negative.
            const ALPHAS: [f64; 8] = [0.5, 1.5, 3.0, 5.0, 8.0, -1.0, -2.0, -4.0];
            let mut out = Vec::new();
            let mut pick = vec![0usize; n];
            fn combos(
                k: usize,
                from: usize,
                n: usize,
                pick: &mut Vec<usize>,
                out: &mut Vec<Vec<usize>>,
            ) {
                if k == n {
                    out.push(pick.clone());
                    return;
                }
                for i in from..ALPHAS.len() {
                    pick[k] = i;
                    combos(k + 1, i + 1, n, pick, out);
                }
            }
            let mut all = Vec::new();
            combos(0, 0, n, &mut pick, &mut all);
            for c in all {
                let alpha: Vec<f64> = c.iter().map(|&i| ALPHAS[i]).collect();
                // Each term gives μ₀/n of the small-strain modulus μ₀ = ½Σμᵢαᵢ.
                let p: Vec<f64> = alpha
                    .iter()
                    .flat_map(|a| [2.0 * mu / (n as f64 * a), *a])
                    .collect();
                let signs = alpha.iter().map(|a| a.signum()).collect();
                out.push((p, Transform::Ogden { signs }));
            }
            out
        }
    }
}

/// Student's t quantile t(0.975, ν): the standard table (3 decimals) for ν ≤ 30, the
/// Cornish–Fisher expansion about the normal quantile beyond (within 1e-4 there).
pub fn t_quantile_975(dof: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    if (1..=30).contains(&dof) {
        return TABLE[dof - 1];
    }
    let z: f64 = 1.959_963_984_540_054;
    let v = dof.max(1) as f64;
    z + (z.powi(3) + z) / (4.0 * v)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
        + (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / (384.0 * v.powi(3))
}

/// Fits `settings.model` to `curves` (any subset of the three modes, each at most
/// once). Errors: no curve or a mode twice, fewer points than parameters, a weight
/// < 0, no admissible optimum from any start.
pub fn fit(curves: &[Curve], settings: &FitSettings) -> Result<Fit> {
    if curves.is_empty() {
        return Err(Error::invalid(
            "data",
            "none",
            "give at least one curve (uniaxial, equibiaxial or pure shear)",
        ));
    }
    for (i, c) in curves.iter().enumerate() {
        if curves[..i].iter().any(|d| d.mode == c.mode) {
            return Err(Error::invalid(
                c.mode.name(),
                "twice",
                "give each mode at most once",
            ));
        }
    }
    if let Some(w) = settings
        .weights
        .iter()
        .find(|w| !(w.is_finite() && **w >= 0.0))
    {
        return Err(Error::out_of_range(
            "weight",
            *w,
            "must be a finite number >= 0",
        ));
    }
    for (m, w) in Mode::ALL.iter().zip(settings.weights) {
        if w != 1.0 && !curves.iter().any(|c| c.mode == *m) {
            return Err(Error::invalid(
                "weights",
                &format!("{}={w}", m.name()),
                "there are no data of this mode to weigh",
            ));
        }
    }
    if curves
        .iter()
        .all(|c| weight(&settings.weights, c.mode) == 0.0)
    {
        return Err(Error::invalid(
            "weights",
            "all 0",
            "at least one mode with data needs a weight > 0",
        ));
    }
    let p_count = settings.model.parameter_count();
    let used: usize = curves
        .iter()
        .filter(|c| weight(&settings.weights, c.mode) > 0.0)
        .map(|c| c.counted(settings.error))
        .sum();
    if used <= p_count {
        let modes: Vec<&str> = curves.iter().map(|c| c.mode.name()).collect();
        return Err(Error::invalid(
            "data",
            &format!(
                "{used} point{} ({})",
                if used == 1 { "" } else { "s" },
                modes.join(", ")
            ),
            &format!(
                "{} has {p_count} parameters: fitting them with their uncertainties needs more points than parameters (points of weight 0, and with a relative error those at zero stress, do not count)",
                settings.model
            ),
        ));
    }
    let reference = curves
        .iter()
        .flat_map(|c| c.stress.iter().map(|s| s.abs()))
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mu = modulus_estimate(curves);
    let jmin = largest_i1(curves).max(1e-6);
    let all_starts = starts(settings.model, mu, jmin);
    let lm = LevenbergMarquardt::new().with_patience(400);
    let mut best: Option<(f64, Vec<f64>)> = None;
    let mut admissible = 0;
    // Why the first inadmissible optimum was refused, for the error.
    let mut rejected: Option<String> = None;
    for (p0, transform) in &all_starts {
        let problem = Problem {
            curves,
            settings,
            transform: transform.clone(),
            reference,
            q: DVector::from_vec(transform.internal(p0)),
        };
        let (problem, _report) = lm.minimize(problem);
        let p = transform.physical(problem.q.as_slice());
        let Ok(law) = settings.model.law(&p) else {
            continue;
        };
        let mu0 = law.shear_modulus();
        let why = if mu0.is_nan() || mu0 <= 0.0 {
            Some(format!("μ0 = {} Pa", crate::base::error::number(mu0)))
        } else {
            unstable_point(&law, curves)
                .map(|(m, l)| format!("dP/dλ ≤ 0 at λ = {l:.4} in {}", m.name()))
        };
        if let Some(why) = why {
            rejected.get_or_insert(why);
            continue;
        }
        let Some(r) = residuals(curves, settings, reference, &p) else {
            continue;
        };
        admissible += 1;
        let ssr: f64 = r.iter().map(|x| x * x).sum();
        // Ties (the same optimum from two starts) keep the first start: deterministic.
        if best.as_ref().is_none_or(|(b, _)| ssr < *b * (1.0 - 1e-12)) {
            best = Some((ssr, p));
        }
    }
    let Some((objective, p)) = best else {
        return Err(Error::invalid(
            "fit",
            &settings.model.to_string(),
            &format!(
                "no start of {} reached a stable law with a positive shear modulus over the data{}; try another model",
                all_starts.len(),
                rejected.map(|w| format!(" (the first optimum found has {w})")).unwrap_or_default()
            ),
        ));
    };
    let law = settings.model.law(&p)?;
    let n = residuals(curves, settings, reference, &p).map_or(0, |r| r.len());
    let dof = n - p_count;
    let s2 = objective / dof as f64;
    let t = t_quantile_975(dof);
    let covariance = jacobian(curves, settings, reference, &p)
        .and_then(|j| (j.transpose() * &j).try_inverse())
        .map(|inv| inv * s2);
    let parameters: Vec<Parameter> = settings
        .model
        .parameter_names()
        .into_iter()
        .enumerate()
        .map(|(k, name)| {
            let se = covariance
                .as_ref()
                .map(|c| c[(k, k)])
                .filter(|v| *v >= 0.0)
                .map_or(f64::NAN, f64::sqrt);
            Parameter {
                name,
                value: p[k],
                standard_error: se,
                ci95: [p[k] - t * se, p[k] + t * se],
            }
        })
        .collect();
    let modes = curves.iter().map(|c| mode_fit(&law, c)).collect();
    let stability: Vec<Stability> = Mode::ALL.iter().map(|m| stability(&law, *m)).collect();
    let warnings = warnings(
        settings.model,
        curves,
        &settings.weights,
        &stability,
        &parameters,
    );
    Ok(Fit {
        model: settings.model,
        error: settings.error,
        shear_modulus: law.shear_modulus(),
        law,
        parameters,
        modes,
        stability,
        objective,
        degrees_of_freedom: dof,
        starts: (all_starts.len(), admissible),
        warnings,
    })
}

/// The first (mode, stretch) of the data's ranges (201 points each) where dP/dλ > 0
/// fails; `None` when the law is stable over all the data.
fn unstable_point(law: &ConstitutiveLaw, curves: &[Curve]) -> Option<(Mode, f64)> {
    curves.iter().find_map(|c| {
        let (lo, hi) = c.range();
        (0..=200)
            .map(|k| lo * math::pow(hi / lo, k as f64 / 200.0))
            .find(|l| c.mode.tangent(law, *l).is_nan() || c.mode.tangent(law, *l) <= 0.0)
            .map(|l| (c.mode, l))
    })
}

fn mode_fit(law: &ConstitutiveLaw, c: &Curve) -> ModeFit {
    let model: Vec<f64> = c
        .stretch
        .iter()
        .map(|l| c.mode.nominal_stress(law, *l))
        .collect();
    let n = c.stress.len() as f64;
    let mean = c.stress.iter().sum::<f64>() / n;
    let ss_res: f64 = model
        .iter()
        .zip(&c.stress)
        .map(|(m, s)| (m - s).powi(2))
        .sum();
    let ss_tot: f64 = c.stress.iter().map(|s| (s - mean).powi(2)).sum();
    let rel: Vec<f64> = model
        .iter()
        .zip(&c.stress)
        .filter(|(_, s)| **s != 0.0)
        .map(|(m, s)| (m - s) / s.abs())
        .collect();
    ModeFit {
        mode: c.mode,
        points: c.stress.len(),
        range: c.range(),
        r_squared: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            f64::NAN
        },
        rms_pa: (ss_res / n).sqrt(),
        rms_relative: (rel.iter().map(|x| x * x).sum::<f64>() / rel.len().max(1) as f64).sqrt(),
        model_stress: model,
    }
}

/// The stretches around 1 (on a grid of [0.2, 10]) down and up to which dP/dλ > 0,
/// and whether each end is the law's lock (a Gent law's stress is not finite beyond
/// it) rather than a loss of stability.
fn stability(law: &ConstitutiveLaw, mode: Mode) -> Stability {
    let grid =
        |from: f64, to: f64| (1..=400).map(move |k| from * math::pow(to / from, k as f64 / 400.0));
    let last = |it: &mut dyn Iterator<Item = f64>| {
        let mut ok = 1.0;
        for l in it {
            let p = mode.nominal_stress(law, l);
            if !p.is_finite() {
                return (ok, true);
            }
            let t = mode.tangent(law, l);
            if t.is_nan() || t <= 0.0 {
                return (ok, false);
            }
            ok = l;
        }
        (ok, false)
    };
    let (stable_from, locks_below) = last(&mut grid(1.0, 0.2));
    let (stable_to, locks_above) = last(&mut grid(1.0, 10.0));
    Stability {
        mode,
        stable_from,
        stable_to,
        locks_below,
        locks_above,
    }
}

fn warnings(
    model: ModelSpec,
    curves: &[Curve],
    weights: &[f64; 3],
    stability: &[Stability],
    parameters: &[Parameter],
) -> Vec<String> {
    let mut w = Vec::new();
    let weighted: Vec<&Curve> = curves
        .iter()
        .filter(|c| weight(weights, c.mode) > 0.0)
        .collect();
    let has = |m: Mode| weighted.iter().any(|c| c.mode == m);
    if model.parameter_count() > 1 && weighted.len() == 1 {
        let known = match (model, weighted[0].mode) {
            (ModelSpec::Ogden(_), Mode::Uniaxial) => {
                " (a uniaxial-only Ogden fit is known to mispredict the equibiaxial response)"
            }
            _ => "",
        };
        w.push(format!(
            "{} has {} parameters and the data are one mode ({}): a one-mode fit need not predict the others{known}; add another mode",
            model,
            model.parameter_count(),
            weighted[0].mode.name()
        ));
    }
    if !has(Mode::Equibiaxial) {
        w.push(
            "no equibiaxial data: the dynamics move the film along the equibiaxial path (its pre-stress s(λp) is the equibiaxial stress), where this law is extrapolated".into(),
        );
    }
    for c in curves {
        let largest = c.stress.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
        if let Some(k) = c.stretch.iter().position(|l| *l == 1.0) {
            if c.stress[k].abs() > 1e-3 * largest {
                w.push(format!(
                    "{}: a stress of {} Pa at λ = 1, where an unloaded film carries none (a preload or an offset of the load cell? subtract it): no law can follow it (a relative fit leaves the point out)",
                    c.mode.name(),
                    crate::base::error::number(c.stress[k])
                ));
            }
        }
    }
    let unidentified: Vec<String> = parameters
        .iter()
        .filter(|p| p.standard_error.is_nan() || p.standard_error.abs() > p.value.abs())
        .map(|p| p.name.clone())
        .collect();
    // Moduli far beyond the film's μ₀: terms that cancel one another (a runaway
    // Ogden term), however narrow their intervals.
    let mu0 = parameters_mu0(model, parameters);
    let runaway: Vec<String> = parameters
        .iter()
        .filter(|p| is_modulus(&p.name) && p.value.abs() > 1e3 * mu0)
        .map(|p| format!("{} = {:.3e} Pa", p.name, p.value))
        .collect();
    if !runaway.is_empty() {
        w.push(format!(
            "{} exceed 1000 × μ0 = {:.3e} Pa: terms that cancel one another, not a property of the film; try fewer terms or a simpler law",
            runaway.join(", "),
            1e3 * mu0
        ));
    }
    if !unidentified.is_empty() {
        w.push(format!(
            "the data do not determine {} (standard error not finite or larger than the value): the law has more parameters than the data support; try fewer terms or a simpler law",
            unidentified.join(", ")
        ));
    }
    for s in stability {
        let lost_below = s.stable_from > 0.2 * 1.0001 && !s.locks_below;
        let lost_above = s.stable_to < 10.0 / 1.0001 && !s.locks_above;
        if lost_below || lost_above {
            w.push(format!(
                "{}: Drucker stability (dP/dλ > 0) is lost outside λ in [{:.3}, {:.3}] (checked on [0.2, 10])",
                s.mode.name(),
                s.stable_from,
                s.stable_to
            ));
        }
    }
    w
}

/// Whether a parameter named `name` is a modulus (Pa): μ, μᵢ, C₁₀, ….
fn is_modulus(name: &str) -> bool {
    name.starts_with("mu_") || name == "shear_modulus" || name.starts_with('c')
}

/// The small-strain shear modulus of the law of `parameters`.
fn parameters_mu0(model: ModelSpec, parameters: &[Parameter]) -> f64 {
    let p: Vec<f64> = parameters.iter().map(|p| p.value).collect();
    model
        .law(&p)
        .map_or(f64::INFINITY, |l| l.shear_modulus().abs())
}

/// The weight of `mode` in `weights` (in [`Mode::ALL`] order).
fn weight(weights: &[f64; 3], mode: Mode) -> f64 {
    weights[Mode::ALL.iter().position(|m| *m == mode).expect("a mode")]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;

    fn synthetic(law: &ConstitutiveLaw, mode: Mode, from: f64, to: f64, n: usize) -> Curve {
        let stretch: Vec<f64> = (0..n)
            .map(|k| from + (to - from) * k as f64 / (n - 1) as f64)
            .collect();
        let stress = stretch
            .iter()
            .map(|l| mode.nominal_stress(law, *l))
            .collect();
        Curve::new(mode, stretch, stress).unwrap()
    }

    /// Deterministic relative noise of standard deviation 1 %: a fixed pseudo-random
    /// (linear congruential) sequence, uniform on ±√3 %.
    fn noise(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.02 * 3f64.sqrt()
        }
    }

    /// The mode stresses are ∂W̃/∂λ₁ of the one energy W: finite differences of W.
    #[test]
    fn mode_stresses_are_derivatives_of_the_energy() {
        let laws = [
            Material::vhb4910().law().clone(),
            ModelSpec::MooneyRivlin.law(&[2e4, 3e3]).unwrap(),
            ModelSpec::Yeoh.law(&[2e4, -200.0, 5.0]).unwrap(),
            ModelSpec::Gent.law(&[3e4, 40.0]).unwrap(),
            ModelSpec::NeoHookean.law(&[3e4]).unwrap(),
        ];
        for law in &laws {
            for mode in Mode::ALL {
                for l in [0.7, 1.0, 1.3, 2.0, 3.5] {
                    // W̃(λ₁, λ₂) along the mode's path, differentiated in λ₁ with λ₂
                    // held: for pure shear and equibiaxial λ₂ is held by the grips.
                    let (l1, l2) = mode.stretches(l);
                    let w = |a: f64, b: f64| law.strain_energy(a, b, 1.0 / (a * b));
                    let h = 1e-6 * l1;
                    let fd = (w(l1 + h, l2) - w(l1 - h, l2)) / (2.0 * h);
                    let p = mode.nominal_stress(law, l);
                    assert!(
                        (p - fd).abs() <= 1e-5 * p.abs().max(1.0),
                        "{mode:?} {l}: {p} vs {fd}"
                    );
                }
            }
        }
    }

    /// One law of every model with plausible parameters.
    fn every_law() -> Vec<(ModelSpec, Vec<f64>)> {
        vec![
            (ModelSpec::NeoHookean, vec![4e5]),
            (ModelSpec::MooneyRivlin, vec![1.8e5, 1.5e4]),
            (ModelSpec::Yeoh, vec![1.8e5, -1.5e3, 40.0]),
            (ModelSpec::Gent, vec![3e5, 60.0]),
            (ModelSpec::Ogden(2), vec![3.0e4, 5.3, -1.5e4, -3.8]),
        ]
    }

    #[test]
    fn exact_data_give_back_the_parameters_and_r2_of_one() {
        for (model, truth) in every_law() {
            let law = model.law(&truth).unwrap();
            let curves: Vec<Curve> = Mode::ALL
                .iter()
                .map(|m| synthetic(&law, *m, 1.05, 3.0, 15))
                .collect();
            let f = fit(&curves, &FitSettings::new(model)).unwrap();
            for (p, t) in f.parameters.iter().zip(&truth) {
                assert!(
                    (p.value - t).abs() <= 1e-5 * t.abs(),
                    "{model}: {} = {} vs {t}",
                    p.name,
                    p.value
                );
            }
            for m in &f.modes {
                assert!(
                    (m.r_squared - 1.0).abs() < 1e-10,
                    "{model} {:?}: R² = {}",
                    m.mode,
                    m.r_squared
                );
            }
        }
    }

    #[test]
    fn noisy_data_cover_the_truth_within_the_confidence_intervals() {
        let mut noise = noise(12345);
        let truth = [1.8e5, 1.5e4];
        let law = ModelSpec::MooneyRivlin.law(&truth).unwrap();
        let curves: Vec<Curve> = Mode::ALL
            .iter()
            .map(|m| {
                let c = synthetic(&law, *m, 1.05, 3.0, 30);
                let stress = c.stress.iter().map(|s| s * (1.0 + noise())).collect();
                Curve::new(*m, c.stretch, stress).unwrap()
            })
            .collect();
        let f = fit(&curves, &FitSettings::new(ModelSpec::MooneyRivlin)).unwrap();
        for (p, t) in f.parameters.iter().zip(truth) {
            assert!(
                p.ci95[0] <= t && t <= p.ci95[1],
                "{}: {:?} misses {t}",
                p.name,
                p.ci95
            );
            assert!(p.standard_error > 0.0 && p.standard_error < 0.1 * t);
        }
        assert!(f
            .modes
            .iter()
            .all(|m| m.r_squared > 0.99 && m.rms_relative < 0.02));
    }

    #[test]
    fn bad_data_are_refused_with_the_point_and_the_reason() {
        let e = Curve::new(Mode::Uniaxial, vec![1.0, 1.5, 1.4], vec![0.0, 1e4, 2e4]).unwrap_err();
        assert!(
            e.to_string().contains("point 3") && e.to_string().contains("increase"),
            "{e}"
        );
        let e = Curve::new(Mode::Uniaxial, vec![0.9, 1.5], vec![1e3, 1e4]).unwrap_err();
        assert!(
            e.to_string().contains("compression") && e.to_string().contains("point 1"),
            "{e}"
        );
        let e = Curve::new(Mode::Uniaxial, vec![1.1, f64::NAN], vec![1e3, 1e4]).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let c = Curve::new(Mode::Uniaxial, vec![1.1, 1.2, 1.3], vec![1e3, 2e3, 3e3]).unwrap();
        let e = fit(&[c], &FitSettings::new(ModelSpec::Ogden(2))).unwrap_err();
        assert!(e.to_string().contains("more points than parameters"), "{e}");
    }

    #[test]
    fn csv_headers_carry_the_unit() {
        let p = Path::new("t.csv");
        let a = Curve::from_csv_str(
            Mode::Uniaxial,
            "stretch,nominal_stress_kpa\n1.0,0\n1.5,10\n",
            p,
        )
        .unwrap();
        let b = Curve::from_csv_str(
            Mode::Uniaxial,
            "stretch,nominal_stress_pa\n1.0,0\n1.5,10000\n",
            p,
        )
        .unwrap();
        assert_eq!(a, b);
        let e = Curve::from_csv_str(Mode::Uniaxial, "lambda,stress\n1,0\n", p).unwrap_err();
        assert!(
            e.to_string().contains("expected stretch,nominal_stress_pa"),
            "{e}"
        );
        let e = Curve::from_csv_str(
            Mode::Uniaxial,
            "stretch,nominal_stress_pa\n1.0,0\n1.5,x\n",
            p,
        )
        .unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
    }

    #[test]
    fn the_t_quantile_is_close_to_the_table() {
        // t(0.975) from standard tables, beyond the built-in table: the expansion.
        for (dof, t) in [
            (31, 2.040),
            (40, 2.021),
            (60, 2.000),
            (120, 1.980),
            (1_000_000, 1.960),
        ] {
            assert!(
                (t_quantile_975(dof) - t).abs() < 6e-4,
                "{dof}: {}",
                t_quantile_975(dof)
            );
        }
        // The table joins the expansion smoothly.
        assert!((t_quantile_975(30) - t_quantile_975(31)).abs() < 3e-3);
    }

    #[test]
    fn one_mode_and_no_equibiaxial_data_are_warned() {
        let law = ModelSpec::Ogden(2)
            .law(&[3.0e4, 5.3, -1.5e4, -3.8])
            .unwrap();
        let c = synthetic(&law, Mode::Uniaxial, 1.05, 3.0, 20);
        let f = fit(&[c], &FitSettings::new(ModelSpec::Ogden(2))).unwrap();
        assert!(
            f.warnings.iter().any(|w| w.contains("one-mode fit")),
            "{:?}",
            f.warnings
        );
        assert!(f.warnings.iter().any(|w| w.contains("no equibiaxial data")));
    }

    #[test]
    fn weights_must_weigh_data_and_zero_weights_drop_a_mode() {
        let law = ModelSpec::NeoHookean.law(&[4e5]).unwrap();
        let ut = synthetic(&law, Mode::Uniaxial, 1.05, 3.0, 10);
        let et = synthetic(&law, Mode::Equibiaxial, 1.05, 3.0, 10);
        let mut s = FitSettings::new(ModelSpec::NeoHookean);
        s.weights = [0.0, 0.0, 1.0];
        let e = fit(&[ut.clone(), et.clone()], &s).unwrap_err();
        assert!(
            e.to_string()
                .contains("at least one mode with data needs a weight > 0"),
            "{e}"
        );
        s.weights = [1.0, 1.0, 2.0];
        let e = fit(&[ut.clone(), et.clone()], &s).unwrap_err();
        assert!(e.to_string().contains("no data of this mode"), "{e}");
        // Equibiaxial at weight 0: as if absent (and said so).
        s.weights = [1.0, 0.0, 1.0];
        let f = fit(&[ut, et], &s).unwrap();
        assert_eq!(f.degrees_of_freedom, 10 - 1);
        assert!(f.warnings.iter().any(|w| w.contains("no equibiaxial data")));
    }

    #[test]
    fn too_many_terms_are_said_to_be_undetermined() {
        let law = ModelSpec::Ogden(1).law(&[3e5, 2.0]).unwrap();
        let curves: Vec<Curve> = Mode::ALL
            .iter()
            .map(|m| synthetic(&law, *m, 1.05, 3.0, 12))
            .collect();
        let f = fit(&curves, &FitSettings::new(ModelSpec::Ogden(3))).unwrap();
        assert!(
            f.warnings
                .iter()
                .any(|w| w.contains("the data do not determine")),
            "{:?}",
            f.warnings
        );
        let f = fit(&curves, &FitSettings::new(ModelSpec::Ogden(1))).unwrap();
        assert!(
            !f.warnings.iter().any(|w| w.contains("do not determine")),
            "{:?}",
            f.warnings
        );
    }

    #[test]
    fn a_gent_lock_is_not_a_loss_of_stability() {
        let law = ModelSpec::Gent.law(&[5e4, 30.0]).unwrap();
        let curves: Vec<Curve> = Mode::ALL
            .iter()
            .map(|m| synthetic(&law, *m, 1.05, 2.5, 15))
            .collect();
        let f = fit(&curves, &FitSettings::new(ModelSpec::Gent)).unwrap();
        assert!(
            !f.warnings.iter().any(|w| w.contains("Drucker")),
            "{:?}",
            f.warnings
        );
        // I₁ − 3 = J_lim = 30 is reached in equibiaxial tension at 2λ² + λ⁻⁴ = 33, λ ≈ 4.06.
        let et = &f.stability[1];
        assert!(
            et.locks_above && (et.stable_to - 4.06).abs() < 0.05,
            "{et:?}"
        );
    }

    #[test]
    fn a_stress_at_lambda_one_is_warned_about() {
        let law = ModelSpec::NeoHookean.law(&[4e5]).unwrap();
        let c = synthetic(&law, Mode::Uniaxial, 1.0, 3.0, 10);
        let mut stress = c.stress.clone();
        stress[0] = 5e3; // 0.4 % of the largest stress: above the 0.1 % the warning ignores
        let c = Curve::new(Mode::Uniaxial, c.stretch, stress).unwrap();
        let f = fit(&[c], &FitSettings::new(ModelSpec::NeoHookean)).unwrap();
        assert!(
            f.warnings.iter().any(|w| w.contains("at λ = 1")),
            "{:?}",
            f.warnings
        );
        assert!("ogden"
            .parse::<ModelSpec>()
            .unwrap_err()
            .to_string()
            .contains("number of terms"));
    }

    /// Every law with 1 % noise: each parameter within three of its standard errors
    /// of the truth (the 95 % intervals of the Mooney–Rivlin case above are checked
    /// exactly; over many laws and parameters some 95 % intervals miss by chance).
    #[test]
    fn noisy_data_of_every_law_recover_its_parameters() {
        let mut noise = noise(987654321);
        for (model, truth) in every_law() {
            let law = model.law(&truth).unwrap();
            let curves: Vec<Curve> = Mode::ALL
                .iter()
                .map(|m| {
                    let c = synthetic(&law, *m, 1.05, 3.0, 30);
                    let stress = c.stress.iter().map(|s| s * (1.0 + noise())).collect();
                    Curve::new(*m, c.stretch, stress).unwrap()
                })
                .collect();
            let f = fit(&curves, &FitSettings::new(model)).unwrap();
            for (p, t) in f.parameters.iter().zip(&truth) {
                assert!(
                    (p.value - t).abs() <= 3.0 * p.standard_error,
                    "{model}: {} = {} ± {} misses {t}",
                    p.name,
                    p.value,
                    p.standard_error
                );
            }
        }
    }

    #[test]
    fn weights_name_modes_with_data_once() {
        let law = ModelSpec::NeoHookean.law(&[4e5]).unwrap();
        let ut = [synthetic(&law, Mode::Uniaxial, 1.05, 3.0, 10)];
        let e = mode_weights(&[(Mode::Equibiaxial, 1.0)], &ut).unwrap_err();
        assert!(e.to_string().contains("no data of this mode"), "{e}");
        let e = mode_weights(&[(Mode::Uniaxial, 1.0), (Mode::Uniaxial, 2.0)], &ut).unwrap_err();
        assert!(e.to_string().contains("weighted once"), "{e}");
        assert_eq!(
            mode_weights(&[(Mode::Uniaxial, 2.0)], &ut).unwrap(),
            [2.0, 1.0, 1.0]
        );
        assert_eq!("pure_shear".parse::<Mode>().unwrap(), Mode::PureShear);
    }

    #[test]
    fn a_modulus_a_thousand_times_the_films_is_warned_about() {
        let p = |name: &str, value: f64| Parameter {
            name: name.into(),
            value,
            standard_error: 0.0,
            ci95: [value, value],
        };
        let params = [
            p("mu_1", 2e5),
            p("alpha_1", 2.0),
            p("mu_2", -1.1e17),
            p("alpha_2", -1e-12),
        ];
        let w = warnings(ModelSpec::Ogden(2), &[], &[1.0; 3], &[], &params);
        assert!(
            w.iter().any(|w| w.contains("mu_2 = -1.100e17 Pa exceed")),
            "{w:?}"
        );
    }
}
