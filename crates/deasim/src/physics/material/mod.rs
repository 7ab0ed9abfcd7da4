//! Dielectric elastomer materials: a hyperelastic law, density ρ and permittivity ε.
//!
//! A [`Material`] couples an incompressible strain-energy function (the
//! [`Hyperelastic`] trait: the N-term [`Ogden`] model, or an [`InvariantModel`] —
//! neo-Hookean, Gent, Mooney–Rivlin, Yeoh — see [`ConstitutiveLaw`]) with the density ρ
//! (kg/m³) and the permittivity ε = ε₀·εᵣ (F/m). Each material carries its own ε₀,
//! because Table A2 of the paper uses 8.85e-12 F/m for VHB4910 and PDMS-SC1 but
//! 8.854e-12 F/m for PDMS-SC2.
//!
//! Presets (Table A2, run-together digits decoded; α₁ = 5.3 for VHB4910 reproduces
//! all five VHB pre-stresses the paper states):
//!
//! | preset   | ρ    | εᵣ  | ε₀        | μ₁ (Pa) | α₁  | μ₂ (Pa)  | α₂   |
//! |----------|------|-----|-----------|---------|-----|----------|------|
//! | VHB4910  | 960  | 4.7 | 8.85e-12  | 3.0e4   | 5.3 | −1.5e4   | −3.8 |
//! | PDMS-SC1 | 1020 | 2.7 | 8.85e-12  | 2.5e4   | 6   | −1.0e4   | −4   |
//! | PDMS-SC2 | 1000 | 2.7 | 8.854e-12 | 1.8e4   | 5   | −0.45e4  | −3.5 |
//!
//! Note: the tabulated PDMS-SC1 parameters give a pre-stress of 529.57 kPa at
//! λₚ = 1.6, not the 564.87 kPa the paper's text states; we keep the table.
//!
//! User materials are read from TOML files, see [`Material::from_toml_str`].
//!
//! # Viscoelasticity (Zhao, Koh & Suo 2011; Foo, Cai, Koh & Suo 2012)
//! A material may add k ≥ 0 Maxwell branches in parallel with its (equilibrium)
//! law: branch j is a spring W_j (neo-Hookean or Gent, shear modulus μ_j) in series
//! with a Newtonian dashpot of viscosity η_j = μ_j τ_j. On the equi-biaxial path the
//! dashpot's thickness stretch ζ_j is an internal variable; the spring sees the
//! elastic thickness stretch λ/ζ_j. The branches are carried by [`MaxwellBranch`]
//! and enter the dynamics in [`crate::physics::viscoelastic`].

mod dielectric;
mod file;
mod invariant;
mod limits;
mod ogden;

pub use dielectric::{Dielectric, Permittivity, MAX_PERMITTIVITY_EXPONENT};
pub use invariant::InvariantModel;
pub use limits::{
    FailureLimits, BREAKDOWN_FIELD_RANGE, MAX_BREAKDOWN_EXPONENT, MAX_RUPTURE_STRETCH,
};
pub use ogden::{Ogden, OgdenTerm};

use crate::base::error::{require_positive, Error, Result};
use crate::base::math;
use std::path::Path;

/// Vacuum permittivity used when a material file gives none, F/m (CODATA 2018).
pub const VACUUM_PERMITTIVITY: f64 = 8.854_187_812_8e-12;

/// An incompressible hyperelastic strain-energy function.
///
/// All stresses are nominal (force per reference area), in Pa; λ without index is
/// the thickness stretch λ₃ on the equi-biaxial path λ₁ = λ₂ = λ^(−1/2).
pub trait Hyperelastic {
    /// W(λ₁, λ₂, λ₃), Pa, for principal stretches with λ₁λ₂λ₃ = 1.
    fn strain_energy(&self, l1: f64, l2: f64, l3: f64) -> f64;
    /// Small-strain shear modulus μ₀, Pa.
    fn shear_modulus(&self) -> f64;
    /// W on the equi-biaxial path as a function of the thickness stretch λ.
    fn thickness_energy(&self, lambda: f64) -> f64;
    /// dW/dλ on the equi-biaxial path (the generalised elastic force), Pa.
    fn thickness_force(&self, lambda: f64) -> f64;
    /// λ·dW/dλ on the equi-biaxial path, Pa (the form the equation of motion uses;
    /// implementations may avoid a division).
    #[inline]
    fn thickness_force_times_stretch(&self, lambda: f64) -> f64 {
        lambda * self.thickness_force(lambda)
    }
    /// d²W/dλ² on the equi-biaxial path, Pa.
    fn thickness_stiffness(&self, lambda: f64) -> f64;
    /// (g, g′) with g = λ·dW/dλ and g′ = dg/dλ = W′ + λW″, Pa: the generalised
    /// force of the equation of motion and its slope, for the Jacobian of the
    /// Lyapunov analysis (implementations may share their powers of λ).
    #[inline]
    fn thickness_force_times_stretch_and_slope(&self, lambda: f64) -> (f64, f64) {
        (
            self.thickness_force_times_stretch(lambda),
            self.thickness_force(lambda) + lambda * self.thickness_stiffness(lambda),
        )
    }
    /// In-plane nominal stress s(λₚ) of an equi-biaxial stretch λₚ, Pa.
    fn equibiaxial_nominal_stress(&self, lp: f64) -> f64;
    /// ds/dλₚ, Pa.
    fn equibiaxial_nominal_stress_slope(&self, lp: f64) -> f64;
    /// In-plane nominal stresses (s₁, s₂) = (∂W̃/∂λ₁, ∂W̃/∂λ₂) of a general biaxial
    /// stretch, W̃(λ₁, λ₂) = W(λ₁, λ₂, 1/(λ₁λ₂)) (σ₃ = 0), Pa.
    fn biaxial_nominal_stresses(&self, l1: f64, l2: f64) -> (f64, f64);
}

/// The constitutive law of a material (statically dispatched).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ConstitutiveLaw {
    /// N-term Ogden.
    Ogden(Ogden),
    /// Neo-Hookean, Mooney–Rivlin, Yeoh or Gent.
    Invariant(InvariantModel),
}

impl ConstitutiveLaw {
    /// The model name as written in material files.
    pub fn model_name(&self) -> &'static str {
        match self {
            ConstitutiveLaw::Ogden(_) => "ogden",
            ConstitutiveLaw::Invariant(m) => m.name(),
        }
    }
}

macro_rules! delegate {
    ($self:ident, $m:ident($($arg:expr),*)) => {
        match $self {
            ConstitutiveLaw::Ogden(o) => o.$m($($arg),*),
            ConstitutiveLaw::Invariant(i) => i.$m($($arg),*),
        }
    };
}

impl Hyperelastic for ConstitutiveLaw {
    fn strain_energy(&self, l1: f64, l2: f64, l3: f64) -> f64 {
        delegate!(self, strain_energy(l1, l2, l3))
    }
    fn shear_modulus(&self) -> f64 {
        delegate!(self, shear_modulus())
    }
    fn thickness_energy(&self, lambda: f64) -> f64 {
        delegate!(self, thickness_energy(lambda))
    }
    #[inline]
    fn thickness_force(&self, lambda: f64) -> f64 {
        delegate!(self, thickness_force(lambda))
    }
    #[inline]
    fn thickness_force_times_stretch(&self, lambda: f64) -> f64 {
        delegate!(self, thickness_force_times_stretch(lambda))
    }
    #[inline]
    fn thickness_force_times_stretch_and_slope(&self, lambda: f64) -> (f64, f64) {
        delegate!(self, thickness_force_times_stretch_and_slope(lambda))
    }
    #[inline]
    fn biaxial_nominal_stresses(&self, l1: f64, l2: f64) -> (f64, f64) {
        delegate!(self, biaxial_nominal_stresses(l1, l2))
    }
    fn thickness_stiffness(&self, lambda: f64) -> f64 {
        delegate!(self, thickness_stiffness(lambda))
    }
    fn equibiaxial_nominal_stress(&self, lp: f64) -> f64 {
        delegate!(self, equibiaxial_nominal_stress(lp))
    }
    fn equibiaxial_nominal_stress_slope(&self, lp: f64) -> f64 {
        delegate!(self, equibiaxial_nominal_stress_slope(lp))
    }
}

/// A Maxwell branch: a spring (neo-Hookean or Gent) in series with a dashpot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxwellBranch {
    spring: InvariantModel,
    relaxation_time: f64,
}

impl MaxwellBranch {
    /// Shortest accepted relaxation time, s (a faster branch only makes the equations
    /// stiff).
    pub const MIN_RELAXATION_TIME: f64 = 1e-9;

    /// Most branches a material may have (the solver's state is 3 + k numbers).
    pub const MAX_BRANCHES: usize = 4;

    /// A branch with spring `spring` (neo-Hookean or Gent) and relaxation time
    /// τ = η/μ > 0 (s).
    pub fn new(spring: InvariantModel, relaxation_time: f64) -> Result<Self> {
        spring.validate()?;
        if !matches!(
            spring,
            InvariantModel::NeoHookean { .. } | InvariantModel::Gent { .. }
        ) {
            return Err(Error::invalid(
                "maxwell.model",
                spring.name(),
                "a Maxwell branch spring is \"neo-hookean\" or \"gent\"",
            ));
        }
        require_positive("maxwell.relaxation_time", relaxation_time)?;
        if relaxation_time < Self::MIN_RELAXATION_TIME {
            return Err(Error::out_of_range(
                "maxwell.relaxation_time",
                relaxation_time,
                "must be at least 1e-9 s (a faster branch is relaxed at once: leave it out)",
            ));
        }
        Ok(MaxwellBranch {
            spring,
            relaxation_time,
        })
    }
    /// The spring.
    pub fn spring(&self) -> &InvariantModel {
        &self.spring
    }
    /// τ_j, s.
    pub fn relaxation_time(&self) -> f64 {
        self.relaxation_time
    }
    /// η_j = μ_j τ_j, Pa·s.
    pub fn viscosity(&self) -> f64 {
        self.spring.shear_modulus() * self.relaxation_time
    }
}

/// A dielectric elastomer: constitutive law, density and permittivity, and
/// optionally Maxwell branches (viscoelasticity).
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    name: String,
    density: f64,
    relative_permittivity: f64,
    vacuum_permittivity: f64,
    law: ConstitutiveLaw,
    maxwell: Vec<MaxwellBranch>,
    limits: FailureLimits,
    permittivity_exponent: f64,
}

/// Accepted densities, kg/m³ (from aerogels to far beyond the densest metal).
pub const DENSITY_RANGE: (f64, f64) = (1.0, 1.0e5);

/// Accepted relative permittivities (vacuum to far beyond high-k composites).
pub const RELATIVE_PERMITTIVITY_RANGE: (f64, f64) = (1.0, 1.0e6);

/// Smallest accepted small-strain shear modulus, Pa.
pub const MIN_SHEAR_MODULUS: f64 = 1.0;

/// Largest accepted small-strain shear modulus, Pa.
pub const MAX_SHEAR_MODULUS: f64 = 1.0e10;

/// Range of thickness stretches λ over which [`check_path_stability`] requires a law
/// to be stable: from an in-plane stretch of about 32 (λ = 1e-3) to an in-plane
/// compression to 0.71 (λ = 2), wider than any film deasim simulates.
pub const STABILITY_RANGE: (f64, f64) = (1.0e-3, 2.0);

/// Most terms an Ogden series may have.
pub const MAX_OGDEN_TERMS: usize = 16;

fn require_in(name: &str, value: f64, (lo, hi): (f64, f64), unit_note: &str) -> Result<()> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::out_of_range(
            name,
            value,
            &format!("must be between {lo:e} and {hi:e} {unit_note}"),
        ))
    }
}

/// Checks that a law is stable along the equi-biaxial thickness path: on 400
/// logarithmically spaced thickness stretches λ ∈ [`STABILITY_RANGE`] (a Gent law: up to
/// its locking stretch), the stiffness d²W/dλ² must be finite and > 0, and on the
/// in-plane stretches λₚ = λ^(−1/2) ≥ 1 the pre-stress slope ds/dλₚ too. A law that
/// fails (an Ogden series whose energy is not convex on the path, a Yeoh law whose
/// I₁-slope turns negative, a Mooney–Rivlin law with C₀₁ < 0 strong enough) has
/// negative stiffness somewhere: a pre-stress that falls with stretch, and equations
/// of motion with no stable rest state.
pub fn check_path_stability(name: &str, law: &ConstitutiveLaw) -> Result<()> {
    let (lo, hi) = STABILITY_RANGE;
    let n = 400;
    let locked = |l: f64| match law {
        ConstitutiveLaw::Invariant(InvariantModel::Gent { jlim, .. }) => {
            2.0 / l + l * l - 3.0 >= jlim * (1.0 - 1e-9)
        }
        _ => false,
    };
    for i in 0..n {
        let l = lo * math::pow(hi / lo, i as f64 / (n - 1) as f64);
        if locked(l) {
            continue;
        }
        let k = law.thickness_stiffness(l);
        let what = if !(k.is_finite() && k > 0.0) {
            Some(("d²W/dλ²", k))
        } else if l <= 1.0 {
            let slope = law.equibiaxial_nominal_stress_slope(1.0 / l.sqrt());
            (!(slope.is_finite() && slope > 0.0)).then_some(("ds/dλp", slope))
        } else {
            None
        };
        if let Some((quantity, value)) = what {
            return Err(Error::invalid(
                "material",
                name,
                &format!(
                    "its {} law is not stable along the equi-biaxial path: {quantity} = {value:e} Pa at thickness stretch λ = {l:.4} (in-plane stretch {:.4}); deasim needs a finite, positive stiffness for λ from {lo} to {hi}",
                    law.model_name(),
                    1.0 / l.sqrt()
                ),
            ));
        }
    }
    Ok(())
}

/// Whether a material spec is meant as a file: it contains `/` or `\\`, or ends in
/// `.toml` (a missing one is "file not found", not an unknown preset).
pub fn looks_like_path(spec: &str) -> bool {
    spec.contains('/') || spec.contains('\\') || spec.to_ascii_lowercase().ends_with(".toml")
}

/// Names of the built-in presets, in Table A2 order.
pub const PRESET_NAMES: [&str; 3] = ["VHB4910", "PDMS-SC1", "PDMS-SC2"];

impl Material {
    /// Builds a material, checking that it is physical:
    ///
    /// - ρ ∈ [[`DENSITY_RANGE`]] kg/m³, εᵣ ∈ [[`RELATIVE_PERMITTIVITY_RANGE`]],
    ///   ε₀ within 1 % of [`VACUUM_PERMITTIVITY`] (it is a constant of nature);
    /// - a name of 1 to 100 characters on one line;
    /// - the small-strain shear modulus μ₀ (Σ μᵢαᵢ/2 for Ogden) in
    ///   [[`MIN_SHEAR_MODULUS`], [`MAX_SHEAR_MODULUS`]] (μ₀ ≤ 0: [`Error::UnstableMaterial`]);
    /// - the law stable along the equi-biaxial path (see [`check_path_stability`]).
    pub fn new(
        name: &str,
        density: f64,
        relative_permittivity: f64,
        vacuum_permittivity: f64,
        law: ConstitutiveLaw,
    ) -> Result<Self> {
        if name.trim().is_empty()
            || name.chars().count() > 100
            || name.chars().any(char::is_control)
        {
            return Err(Error::invalid(
                "name",
                &name.escape_debug().to_string(),
                "a material name is 1 to 100 characters on one line",
            ));
        }
        require_positive("density", density)?;
        require_in(
            "density",
            density,
            DENSITY_RANGE,
            "kg/m³ (a solid elastomer is about 1000)",
        )?;
        require_positive("relative_permittivity", relative_permittivity)?;
        require_in(
            "relative_permittivity",
            relative_permittivity,
            RELATIVE_PERMITTIVITY_RANGE,
            "(no material is less polarisable than vacuum, εr = 1)",
        )?;
        require_positive("vacuum_permittivity", vacuum_permittivity)?;
        if (vacuum_permittivity / VACUUM_PERMITTIVITY - 1.0).abs() > 0.01 {
            return Err(Error::out_of_range(
                "vacuum_permittivity",
                vacuum_permittivity,
                "the vacuum permittivity is a constant of nature, 8.854e-12 F/m (within 1 %); \
                 give the material's own value as relative_permittivity",
            ));
        }
        let mu0 = law.shear_modulus();
        if !(mu0.is_finite() && mu0 > 0.0) {
            return Err(Error::UnstableMaterial {
                name: name.to_string(),
                shear_modulus: mu0,
            });
        }
        if !(MIN_SHEAR_MODULUS..=MAX_SHEAR_MODULUS).contains(&mu0) {
            return Err(Error::out_of_range(
                "shear_modulus",
                mu0,
                "the small-strain shear modulus must be between 1 Pa and 1e10 Pa (elastomers: about 1e3 to 1e7 Pa)",
            ));
        }
        check_path_stability(name, &law)?;
        Ok(Material {
            name: name.to_string(),
            density,
            relative_permittivity,
            vacuum_permittivity,
            law,
            maxwell: Vec::new(),
            limits: FailureLimits::none(),
            permittivity_exponent: 0.0,
        })
    }

    /// Checks that the film can be pre-stretched to (λ₀ₓ, λ₀ᵧ) (`prestretch_y` `None`:
    /// equi-biaxial): a Gent law must not lock there,
    /// I₁ − 3 = λ₀ₓ² + λ₀ᵧ² + (λ₀ₓλ₀ᵧ)⁻² − 3 < J_lim, and the pre-stresses must be
    /// finite. (Maxwell springs start relaxed, so they cannot lock at the pre-stretch.) The pre-stretches themselves are checked by
    /// [`crate::physics::prestretch::validate_prestretch`].
    pub fn check_prestretch(&self, prestretch: f64, prestretch_y: Option<f64>) -> Result<()> {
        let (lx, ly) = (prestretch, prestretch_y.unwrap_or(prestretch));
        let i1_minus_3 = lx * lx + ly * ly + 1.0 / (lx * ly).powi(2) - 3.0;
        if let ConstitutiveLaw::Invariant(m @ InvariantModel::Gent { jlim, .. }) = &self.law {
            if i1_minus_3 >= *jlim {
                let lock = m.locking_prestretch().map_or(String::new(), |l| {
                    format!(" (this law locks at an equi-biaxial pre-stretch of {l:.6})")
                });
                return Err(Error::out_of_range(
                    "jlim",
                    *jlim,
                    &format!(
                        "material '{}' is a Gent law that locks before the pre-stretch {lx}{}: the pre-stretch needs jlim > I1 - 3 = {i1_minus_3:.6}{lock}",
                        self.name,
                        prestretch_y.map_or(String::new(), |y| format!(" x {y}")),
                    ),
                ));
            }
        }
        let (sx, sy) = match prestretch_y {
            Some(y) => self.law.biaxial_nominal_stresses(lx, y),
            None => {
                let s = self.law.equibiaxial_nominal_stress(lx);
                (s, s)
            }
        };
        if !(sx.is_finite() && sy.is_finite()) {
            return Err(Error::out_of_range(
                "prestretch",
                lx,
                &format!(
                    "the pre-stress of material '{}' at this pre-stretch is not a finite number ({sx:e}, {sy:e} Pa)",
                    self.name
                ),
            ));
        }
        Ok(())
    }

    /// The same material with Maxwell branches in parallel with its law (at most
    /// [`MaxwellBranch::MAX_BRANCHES`]).
    pub fn with_maxwell(mut self, branches: Vec<MaxwellBranch>) -> Result<Self> {
        if branches.len() > MaxwellBranch::MAX_BRANCHES {
            return Err(Error::out_of_range(
                "maxwell branches",
                branches.len() as f64,
                "at most 4",
            ));
        }
        self.maxwell = branches;
        Ok(self)
    }

    /// The Maxwell branches (empty: elastic).
    pub fn maxwell(&self) -> &[MaxwellBranch] {
        &self.maxwell
    }

    /// The same material with these failure limits (breakdown field, rupture
    /// stretch; see [`FailureLimits`]).
    pub fn with_limits(mut self, limits: FailureLimits) -> Self {
        self.limits = limits;
        self
    }

    /// The same material with a stretch-dependent permittivity ε(λ) = ε·λ^β
    /// ([`Dielectric`]; β = 0: constant). Refused: |β| > [`MAX_PERMITTIVITY_EXPONENT`].
    pub fn with_permittivity_exponent(mut self, exponent: f64) -> Result<Self> {
        dielectric::check_exponent(exponent)?;
        self.permittivity_exponent = exponent;
        Ok(self)
    }

    /// β of ε(λ) = ε·λ^β (0 for the presets: a constant permittivity).
    pub fn permittivity_exponent(&self) -> f64 {
        self.permittivity_exponent
    }

    /// The permittivity as a function of the thickness stretch: ε(λ) = ε·λ^β with
    /// ε = [`Material::permittivity`] at λ = 1.
    pub fn dielectric(&self) -> Dielectric {
        Dielectric::new(self.permittivity(), self.permittivity_exponent)
            .expect("a material's permittivity and exponent are checked")
    }

    /// The failure limits as given (none for the presets).
    pub fn limits(&self) -> &FailureLimits {
        &self.limits
    }

    /// The in-plane stretch at which the film fails mechanically: the smaller of the
    /// `rupture_stretch` given and a Gent law's lock; `None` when neither exists.
    pub fn rupture_stretch(&self) -> Option<f64> {
        let lock = match &self.law {
            ConstitutiveLaw::Invariant(m) => m.locking_prestretch(),
            ConstitutiveLaw::Ogden(_) => None,
        };
        match (self.limits.rupture_stretch(), lock) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn preset_ogden(name: &str, rho: f64, er: f64, e0: f64, mu: [f64; 2], alpha: [f64; 2]) -> Self {
        let law =
            ConstitutiveLaw::Ogden(Ogden::new(&mu, &alpha).expect("preset Ogden terms are valid"));
        Material::new(name, rho, er, e0, law).expect("preset materials are valid")
    }

    /// VHB4910 (Table A2).
    pub fn vhb4910() -> Self {
        Self::preset_ogden(
            "VHB4910",
            960.0,
            4.7,
            8.85e-12,
            [3.0e4, -1.5e4],
            [5.3, -3.8],
        )
    }

    /// PDMS-SC1 (Table A2).
    pub fn pdms_sc1() -> Self {
        Self::preset_ogden(
            "PDMS-SC1",
            1020.0,
            2.7,
            8.85e-12,
            [2.5e4, -1.0e4],
            [6.0, -4.0],
        )
    }

    /// PDMS-SC2 (Table A2).
    pub fn pdms_sc2() -> Self {
        Self::preset_ogden(
            "PDMS-SC2",
            1000.0,
            2.7,
            8.854e-12,
            [1.8e4, -0.45e4],
            [5.0, -3.5],
        )
    }

    /// All presets, in Table A2 order.
    pub fn presets() -> Vec<Material> {
        vec![Self::vhb4910(), Self::pdms_sc1(), Self::pdms_sc2()]
    }

    /// Looks a preset up by name, ignoring case; `PDMS1`/`PDMS2` (Table A1's
    /// spelling) are accepted for PDMS-SC1/PDMS-SC2.
    pub fn preset(name: &str) -> Option<Material> {
        let key: String = name
            .chars()
            .filter(|c| c.is_ascii_alphanumeric())
            .collect::<String>()
            .to_ascii_uppercase();
        match key.as_str() {
            "VHB4910" | "VHB" => Some(Self::vhb4910()),
            "PDMSSC1" | "PDMS1" => Some(Self::pdms_sc1()),
            "PDMSSC2" | "PDMS2" => Some(Self::pdms_sc2()),
            _ => None,
        }
    }

    /// Resolves a preset name or, failing that, a path to a material TOML file.
    ///
    /// A spec that looks like a path (it contains `/` or `\\`, or ends in `.toml`) is
    /// read as a file, so a missing one says "not found"; any other existing file is
    /// read too; an unknown bare name lists the presets, with the closest one.
    pub fn resolve(spec: &str) -> Result<Material> {
        if let Some(m) = Self::preset(spec) {
            return Ok(m);
        }
        let path = Path::new(spec);
        if looks_like_path(spec) || path.exists() {
            return Self::from_toml_file(path);
        }
        let key = |s: &str| -> String {
            s.chars()
                .filter(|c| c.is_ascii_alphanumeric())
                .collect::<String>()
                .to_ascii_uppercase()
        };
        let closest = PRESET_NAMES
            .iter()
            .map(|p| (strsim::levenshtein(&key(spec), &key(p)), *p))
            .filter(|(d, _)| *d <= 2)
            .min_by_key(|(d, _)| *d)
            .map(|(_, p)| format!(" (did you mean '{p}'?)"))
            .unwrap_or_default();
        Err(Error::UnknownMaterial {
            name: spec.to_string(),
            presets: format!("{}{closest}", PRESET_NAMES.join(", ")),
        })
    }

    /// Reads a material from a TOML file (see [`Material::from_toml_str`]).
    pub fn from_toml_file(path: &Path) -> Result<Material> {
        let text = crate::base::input::read_text(path, crate::base::input::MAX_INPUT_BYTES)?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "material".into());
        Self::from_toml_str(&text, &stem).map_err(|e| match e {
            Error::File { message, .. } => Error::File {
                path: path.to_path_buf(),
                message,
            },
            other => Error::File {
                path: path.to_path_buf(),
                message: other.to_string(),
            },
        })
    }

    /// Parses a material from TOML text. SI units throughout:
    ///
    /// ```toml
    /// name = "my-film"            # optional; defaults to the file name
    /// model = "ogden"
    /// density = 960.0             # kg/m³
    /// relative_permittivity = 4.7
    /// vacuum_permittivity = 8.85e-12   # optional, F/m
    /// mu = [3.0e4, -1.5e4]        # Pa
    /// alpha = [5.3, -3.8]
    /// ```
    ///
    /// `default_name` is used when the text has no `name`.
    pub fn from_toml_str(text: &str, default_name: &str) -> Result<Material> {
        file::parse(text, default_name)
    }

    /// The material file of this material: TOML that [`Material::from_toml_str`] reads
    /// back to the same material, to the bit (numbers in their shortest round-tripping
    /// form), with `header` as comment lines on top.
    pub fn to_toml_string(&self, header: &str) -> String {
        file::write(self, header)
    }

    /// Material name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Density ρ, kg/m³.
    pub fn density(&self) -> f64 {
        self.density
    }
    /// Relative permittivity εᵣ.
    pub fn relative_permittivity(&self) -> f64 {
        self.relative_permittivity
    }
    /// Vacuum permittivity ε₀ used with this material, F/m.
    pub fn vacuum_permittivity(&self) -> f64 {
        self.vacuum_permittivity
    }
    /// Permittivity ε = ε₀εᵣ, F/m.
    pub fn permittivity(&self) -> f64 {
        self.vacuum_permittivity * self.relative_permittivity
    }
    /// The constitutive law.
    pub fn law(&self) -> &ConstitutiveLaw {
        &self.law
    }
    /// Small-strain shear modulus μ₀, Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.law.shear_modulus()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_resolve_by_any_spelling() {
        for (spec, want) in [
            ("VHB4910", "VHB4910"),
            ("vhb4910", "VHB4910"),
            ("pdms-sc1", "PDMS-SC1"),
            ("PDMS1", "PDMS-SC1"),
            ("PDMS_SC2", "PDMS-SC2"),
        ] {
            assert_eq!(Material::resolve(spec).unwrap().name(), want);
        }
        let err = Material::resolve("VHB9999").unwrap_err();
        assert!(err.to_string().contains("VHB4910, PDMS-SC1, PDMS-SC2"));
        let err = Material::resolve("VHB4901").unwrap_err().to_string();
        assert!(err.contains("did you mean 'VHB4910'"), "{err}");
        let err = Material::resolve("unobtainium").unwrap_err().to_string();
        assert!(!err.contains("did you mean"), "{err}");
    }

    #[test]
    fn a_missing_material_file_is_not_found_not_unknown() {
        for spec in ["no/such/film.toml", "film.toml", "./film"] {
            let err = Material::resolve(spec).unwrap_err();
            assert!(matches!(err, Error::File { .. }), "{spec}: {err}");
            assert!(!err.to_string().contains("unknown material"), "{err}");
        }
    }

    #[test]
    fn preset_values_are_table_a2() {
        let v = Material::vhb4910();
        assert_eq!(v.density(), 960.0);
        assert_eq!(v.permittivity(), 8.85e-12 * 4.7);
        assert_eq!(Material::pdms_sc2().vacuum_permittivity(), 8.854e-12);
        // μ₀ = (3e4·5.3 + (−1.5e4)(−3.8))/2 = (1.59e5 + 5.7e4)/2 = 1.08e5 Pa.
        approx::assert_relative_eq!(v.shear_modulus(), 1.08e5, max_relative = 1e-14);
    }

    #[test]
    fn rejects_unstable_material() {
        let law = ConstitutiveLaw::Ogden(Ogden::new(&[1.0e4], &[-2.0]).unwrap());
        let err = Material::new("bad", 1000.0, 3.0, 8.85e-12, law).unwrap_err();
        assert!(matches!(err, Error::UnstableMaterial { .. }), "{err}");
    }

    #[test]
    fn rejects_nonphysical_constants() {
        let law = || ConstitutiveLaw::Ogden(Ogden::new(&[1.0e4], &[2.0]).unwrap());
        assert!(Material::new("m", 0.0, 3.0, 8.85e-12, law()).is_err());
        assert!(Material::new("m", 1000.0, -1.0, 8.85e-12, law()).is_err());
        assert!(Material::new("m", 1000.0, 3.0, f64::NAN, law()).is_err());
    }

    fn nh(mu: f64) -> ConstitutiveLaw {
        ConstitutiveLaw::Invariant(InvariantModel::NeoHookean { shear_modulus: mu })
    }

    #[test]
    fn rejects_implausible_constants_by_name() {
        for (rho, er, e0, needle) in [
            (1e300, 4.7, 8.85e-12, "density"),
            (0.5, 4.7, 8.85e-12, "density"),
            (1000.0, 0.5, 8.85e-12, "relative_permittivity"),
            (1000.0, 1e300, 8.85e-12, "relative_permittivity"),
            (1000.0, 4.7, 1.0, "vacuum_permittivity"),
            (1000.0, 4.7, 8.0e-12, "vacuum_permittivity"),
        ] {
            let err = Material::new("m", rho, er, e0, nh(2e4)).unwrap_err();
            assert!(err.to_string().starts_with(needle), "{err}");
        }
        let err = Material::new("m", 1000.0, 4.7, 8.85e-12, nh(1e12)).unwrap_err();
        assert!(err.to_string().contains("shear_modulus"), "{err}");
    }

    #[test]
    fn rejects_laws_unstable_along_the_path() {
        // A two-term series with μ₀ = (1e4·2 + (−9e3)·2.1)/2 = 550 Pa > 0 whose energy
        // is concave once the film is thinned: the −9e3 term grows faster.
        let law = ConstitutiveLaw::Ogden(Ogden::new(&[1e4, -9e3], &[2.0, 2.1]).unwrap());
        assert!(law.shear_modulus() > 0.0);
        let err = Material::new("wobbly", 1000.0, 4.7, 8.85e-12, law).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("not stable along the equi-biaxial path"),
            "{msg}"
        );
        // Yeoh with a strongly negative c20: W₁ = c10 + 2c20(I₁ − 3) turns negative.
        let yeoh = ConstitutiveLaw::Invariant(InvariantModel::Yeoh {
            c10: 1e4,
            c20: -5e3,
            c30: 0.0,
        });
        assert!(Material::new("y", 1000.0, 4.7, 8.85e-12, yeoh).is_err());
        // Mooney–Rivlin with c10 + c01 > 0 but c01 < 0: the I₂ term (≈ λ⁻²) wins
        // when the film is thinned.
        let mr = ConstitutiveLaw::Invariant(InvariantModel::MooneyRivlin {
            c10: 2e4,
            c01: -1.5e4,
        });
        assert!(Material::new("mr", 1000.0, 4.7, 8.85e-12, mr).is_err());
        // Every preset and the usual laws pass.
        for m in Material::presets() {
            check_path_stability(m.name(), m.law()).unwrap();
        }
        for law in [
            nh(2e4),
            ConstitutiveLaw::Invariant(InvariantModel::Gent {
                shear_modulus: 2e4,
                jlim: 5.0,
            }),
            ConstitutiveLaw::Invariant(InvariantModel::Yeoh {
                c10: 2e4,
                c20: -200.0,
                c30: 10.0,
            }),
        ] {
            check_path_stability("ok", &law).unwrap();
        }
    }

    #[test]
    fn negative_maxwell_modulus_is_refused() {
        let err = MaxwellBranch::new(
            InvariantModel::NeoHookean {
                shear_modulus: -4e4,
            },
            0.1,
        )
        .unwrap_err();
        assert!(err.to_string().contains("shear_modulus"), "{err}");
    }

    #[test]
    fn gent_must_not_lock_before_the_prestretch() {
        let gent = |jlim| {
            Material::new(
                "g",
                1000.0,
                4.7,
                8.85e-12,
                ConstitutiveLaw::Invariant(InvariantModel::Gent {
                    shear_modulus: 2e4,
                    jlim,
                }),
            )
            .unwrap()
        };
        // I₁ − 3 at λp = 1.6: 2·2.56 + 1.6⁻⁴ − 3 = 2.27259...
        let need = 2.0 * 1.6f64.powi(2) + 1.6f64.powi(-4) - 3.0;
        let err = gent(0.5).check_prestretch(1.6, None).unwrap_err();
        assert!(err.to_string().starts_with("jlim = 0.5"), "{err}");
        assert!(
            gent(need).check_prestretch(1.6, None).is_err(),
            "at the locking stretch"
        );
        gent(need * 1.001).check_prestretch(1.6, None).unwrap();
        // General biaxial: I₁ − 3 = 4 + 1 + 1/4 − 3 = 2.25.
        assert!(gent(2.25).check_prestretch(2.0, Some(1.0)).is_err());
        gent(2.3).check_prestretch(2.0, Some(1.0)).unwrap();
    }

    #[test]
    fn names_moduli_and_relaxation_times_are_bounded() {
        for name in ["", "  ", "a\nb", &"x".repeat(101)] {
            let err = Material::new(name, 1000.0, 4.7, 8.85e-12, nh(2e4)).unwrap_err();
            assert!(err.to_string().starts_with("name"), "{err}");
        }
        let err = Material::new("m", 1000.0, 4.7, 8.85e-12, nh(1e-300)).unwrap_err();
        assert!(err.to_string().starts_with("shear_modulus"), "{err}");
        let spring = InvariantModel::NeoHookean { shear_modulus: 1e4 };
        assert!(MaxwellBranch::new(spring, 1e-300).is_err());
        MaxwellBranch::new(spring, 1e12).unwrap();
    }
}
