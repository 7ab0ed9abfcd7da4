//! The case keys: one table ([`KEYS`]) from which the flags of the CLI, the keys of
//! case and study files, the accepted-key lists of error messages, the names of a
//! case's values in `indicators.json` and `cases.csv`, and the documentation table
//! ([`markdown_table`]) all come, so none of them can drift from the others.
//!
//! Values are SI; a key's [`KeyDef::unit`] is the SI unit of its number, and unit
//! strings (`40mm`) are accepted at the edges ([`crate::base::units`]).

use crate::base::units::Dimension;

/// How a key's value is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Kind {
    /// A preset name or a material TOML path.
    Material,
    /// A finite number of this dimension (plain SI, or with a unit).
    Quantity(Dimension),
    /// A finite number ≥ 0 of this dimension.
    NonNegative(Dimension),
    /// A whole number ≥ 1 (written as a number: `1e8` is accepted).
    Count,
    /// One of the names in [`KeyDef::meaning`] (waveform, preload, solver, window).
    Name,
}

impl Kind {
    /// Whether the value is a number (a flag then accepts a leading `-`).
    pub fn is_numeric(self) -> bool {
        matches!(self, Kind::Quantity(_) | Kind::NonNegative(_) | Kind::Count)
    }
}

/// One case key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyDef {
    /// The key in files and in code (`output_step`).
    pub name: &'static str,
    /// The command-line flag without `--` (`output-step`).
    pub flag: &'static str,
    /// How its value is read.
    pub kind: Kind,
    /// The SI unit of its value (`m`, `1/s`), `—` for a pure number or a name.
    pub unit: &'static str,
    /// What it sets, in words (the flag's help text, without the default).
    pub meaning: &'static str,
    /// Its default, as a user would write it (`40mm`) or in words (`max(5s, 3/f)`).
    pub default: &'static str,
    /// Its name in the `case` object of `indicators.json` (`length_m`).
    pub json_name: &'static str,
    /// Its column in a study's `cases.csv` (`length_m`; the material has a
    /// `material_fingerprint` column next to it).
    pub csv_column: &'static str,
}

impl KeyDef {
    /// The help text of its flag: the meaning and `[default: …]`.
    pub fn help(&self) -> String {
        format!("{} [default: {}]", self.meaning, self.default)
    }
}

/// Shorthand for the table below.
const fn key(
    name: &'static str,
    flag: &'static str,
    kind: Kind,
    unit: &'static str,
    meaning: &'static str,
    default: &'static str,
    json_name: &'static str,
) -> KeyDef {
    KeyDef {
        name,
        flag,
        kind,
        unit,
        meaning,
        default,
        json_name,
        csv_column: json_name,
    }
}

/// Every case key, in the order of `deasim simulate --help`.
pub const KEYS: &[KeyDef] = &[
    key(
        "material",
        "material",
        Kind::Material,
        "—",
        "Material: VHB4910, PDMS-SC1, PDMS-SC2 or a material TOML file.",
        "VHB4910",
        "material",
    ),
    key(
        "prestretch",
        "prestretch",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "Equi-biaxial pre-stretch ratio λp (>= 1).",
        "1.6",
        "prestretch",
    ),
    key(
        "prestretch_y",
        "prestretch-y",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "Pre-stretch along y when it differs from --prestretch (then along x): the two-degree-of-freedom general biaxial model.",
        "equi-biaxial",
        "prestretch_y",
    ),
    key(
        "length",
        "length",
        Kind::Quantity(Dimension::Length),
        "m",
        "Half-length L0 of the 2L0 x 2L0 film (the one-eighth model's; --film-length gives the side).",
        "40mm",
        "length_m",
    ),
    key(
        "film_length",
        "film-length",
        Kind::Quantity(Dimension::Length),
        "m",
        "Side 2L0 of the whole square film (instead of --length).",
        "80mm",
        "film_length_m",
    ),
    key(
        "thickness",
        "thickness",
        Kind::Quantity(Dimension::Length),
        "m",
        "Half-thickness H0 of the film, 2H0 thick before pre-stretch (the one-eighth model's; --film-thickness gives the whole).",
        "1mm",
        "thickness_m",
    ),
    key(
        "film_thickness",
        "film-thickness",
        Kind::Quantity(Dimension::Length),
        "m",
        "Thickness 2H0 of the whole film before pre-stretch (instead of --thickness).",
        "2mm",
        "film_thickness_m",
    ),
    key(
        "voltage",
        "voltage",
        Kind::Quantity(Dimension::Voltage),
        "V",
        "Voltage amplitude V0 of the one-eighth model, 2V0 across the film (--film-voltage gives the voltage across the film).",
        "10kV",
        "voltage_v",
    ),
    key(
        "film_voltage",
        "film-voltage",
        Kind::Quantity(Dimension::Voltage),
        "V",
        "Voltage amplitude 2V0 across the whole film (instead of --voltage).",
        "20kV",
        "film_voltage_v",
    ),
    key(
        "frequency",
        "frequency",
        Kind::Quantity(Dimension::Frequency),
        "Hz",
        "Drive frequency.",
        "10Hz",
        "frequency_hz",
    ),
    key(
        "waveform",
        "waveform",
        Kind::Name,
        "—",
        "sine, square, triangle, sawtooth or dc.",
        "sine",
        "waveform",
    ),
    key(
        "preload",
        "preload",
        Kind::Name,
        "—",
        "dead-load (pre-stretch held by constant forces) or released.",
        "dead-load",
        "preload",
    ),
    key(
        "duration",
        "duration",
        Kind::Quantity(Dimension::Time),
        "s",
        "Simulated time.",
        "max(5s, 3/f)",
        "duration_s",
    ),
    key(
        "solver",
        "solver",
        Kind::Name,
        "—",
        "auto (dprkn12 where it applies, else dop853), rk4 (fixed step, the paper's), dopri5, dop853 (adaptive) or dprkn12 (adaptive Runge–Kutta–Nyström in the film's constant-mass coordinate; undamped elastic films behind an ideal source only; its speed: the benchmark report).",
        "auto",
        "solver",
    ),
    key(
        "dt",
        "dt",
        Kind::Quantity(Dimension::Time),
        "s",
        "Step of rk4.",
        "1e-5",
        "dt_s",
    ),
    key(
        "rtol",
        "rtol",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "Relative tolerance of the adaptive solvers.",
        "1e-11",
        "rtol",
    ),
    key(
        "atol",
        "atol",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "Absolute tolerance of the adaptive solvers.",
        "1e-13",
        "atol",
    ),
    key(
        "output_step",
        "output-step",
        Kind::Quantity(Dimension::Time),
        "s",
        "Spacing of the output grid.",
        "1e-4",
        "output_step_s",
    ),
    key(
        "spectrum_window",
        "spectrum-window",
        Kind::Name,
        "—",
        "Spectrum window: rect or hann.",
        "rect",
        "spectrum_window",
    ),
    key(
        "spectrum_start",
        "spectrum-start",
        Kind::Quantity(Dimension::Time),
        "s",
        "Start of the time range the spectrum uses.",
        "0",
        "spectrum_start_s",
    ),
    key(
        "max_steps",
        "max-steps",
        Kind::Count,
        "—",
        "Step budget of the solver.",
        "1e8",
        "max_steps",
    ),
    key(
        "damping_ratio",
        "damping-ratio",
        Kind::NonNegative(Dimension::Dimensionless),
        "—",
        "Viscous damping ratio relative to the linearised natural frequency.",
        "0",
        "damping_ratio",
    ),
    key(
        "damping_coefficient",
        "damping-coefficient",
        // A rate in 1/s: plain SI numbers, or a frequency-like suffix (50Hz = 50/s).
        Kind::NonNegative(Dimension::Frequency),
        "1/s",
        "Viscous damping coefficient c in 1/s (−c·dλ/dt in the acceleration), instead of --damping-ratio.",
        "0",
        "damping_coefficient_per_s",
    ),
    key(
        "breakdown_field",
        "breakdown-field",
        Kind::Quantity(Dimension::Field),
        "V/m",
        "Breakdown field E_B0 (true field at λ = 1; 30MV/m), instead of the material's: the limit of the breakdown margin.",
        "the material's (none for the presets)",
        "breakdown_field_v_per_m",
    ),
    key(
        "breakdown_field_exponent",
        "breakdown-field-exponent",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "k of the stretch-dependent breakdown field E_B = E_B0·λ^(−k) (λ the thickness stretch), instead of the material's.",
        "the material's (0)",
        "breakdown_field_exponent",
    ),
    key(
        "rupture_stretch",
        "rupture-stretch",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "In-plane stretch at which the film tears, instead of the material's (a Gent law also fails at its lock).",
        "the material's (none for the presets)",
        "rupture_stretch",
    ),
    key(
        "permittivity_exponent",
        "permittivity-exponent",
        Kind::Quantity(Dimension::Dimensionless),
        "—",
        "β of a stretch-dependent permittivity ε(λ) = ε·λ^β (λ the thickness stretch; β from −1 to 1), instead of the material's.",
        "the material's (0: constant)",
        "permittivity_exponent",
    ),
    key(
        "source_resistance",
        "source-resistance",
        Kind::NonNegative(Dimension::Resistance),
        "Ohm",
        "Output resistance R of the voltage source (1MOhm): the film, a capacitor C(λ), charges through it (time constant RC); 0 is the paper's ideal source.",
        "0",
        "source_resistance_ohm",
    ),
    key(
        "leakage_conductivity",
        "leakage-conductivity",
        Kind::NonNegative(Dimension::Conductivity),
        "S/m",
        "Leakage conductivity σ0 of the elastomer (1e-14S/m): charge leaks through the film at the rate σ/ε; needs --source-resistance.",
        "0",
        "leakage_conductivity_s_per_m",
    ),
    key(
        "leakage_field",
        "leakage-field",
        Kind::Quantity(Dimension::Field),
        "V/m",
        "E_σ of a field-dependent leakage σ = σ0·exp(E/E_σ) (40MV/m), E the magnitude of the true field.",
        "none (σ constant)",
        "leakage_field_v_per_m",
    ),
    key(
        "load_mass",
        "load-mass",
        Kind::NonNegative(Dimension::Mass),
        "kg",
        "Mass moving with each of the film's four edges (5g): a lumped load, alike in both in-plane directions.",
        "0",
        "load_mass_kg",
    ),
    key(
        "load_stiffness",
        "load-stiffness",
        Kind::NonNegative(Dimension::Stiffness),
        "N/m",
        "Stiffness of a linear spring on each edge (1kN/m), resisting its displacement from the pre-stretched state.",
        "0",
        "load_stiffness_n_per_m",
    ),
    key(
        "load_force",
        "load-force",
        Kind::Quantity(Dimension::Force),
        "N",
        "Constant outward force on each edge (0.1N) on top of the dead load that holds the pre-stretch, from t = 0 (negative: inwards).",
        "0",
        "load_force_n",
    ),
    key(
        "lyapunov",
        "lyapunov",
        Kind::Name,
        "—",
        "Regime analysis (largest Lyapunov exponent, periodic/quasi-periodic/chaotic): estimate (a second run at rtol 1e-6; carried along the run itself, at its tolerances, when dprkn12 runs the case), precise (at the case's own tolerance) or off.",
        "estimate",
        "lyapunov",
    ),
];

/// The whole-film keys and the one-eighth-model keys they set, each at half the
/// value: the film's side 2L₀, its thickness 2H₀ and the voltage 2V₀ across it.
pub const FILM_KEYS: [(&str, &str); 3] = [
    ("film_length", "length"),
    ("film_thickness", "thickness"),
    ("film_voltage", "voltage"),
];

/// The one-eighth-model key that `name` sets: `voltage` for `film_voltage`, `name`
/// itself for every other key. Two keys of one quantity are one setting given twice.
pub fn quantity(name: &str) -> &str {
    FILM_KEYS
        .iter()
        .find(|(film, _)| *film == name)
        .map_or(name, |(_, half)| half)
}

/// The first whole-film key given together with its one-eighth twin among `keys`
/// (canonical spellings), as (film key, half key): one source (a file, a command
/// line, a call) that gives both is refused; a later source overrides an earlier.
pub fn twins_given<'a>(
    keys: impl IntoIterator<Item = &'a str>,
) -> Option<(&'static str, &'static str)> {
    let keys: Vec<String> = keys.into_iter().map(super::canonical_key).collect();
    FILM_KEYS
        .iter()
        .find(|(film, half)| keys.iter().any(|k| k == film) && keys.iter().any(|k| k == half))
        .copied()
}

/// The whole-film key of a one-eighth-model key (`film_voltage` for `voltage`).
pub fn film_key(name: &str) -> Option<&'static str> {
    FILM_KEYS
        .iter()
        .find(|(_, half)| *half == name)
        .map(|(film, _)| *film)
}

/// The key named `name` (canonical spelling, see [`super::canonical_key`]).
pub fn find(name: &str) -> Option<&'static KeyDef> {
    KEYS.iter().find(|k| k.name == name)
}

/// The position of `name` in [`KEYS`].
pub(crate) fn index(name: &str) -> Option<usize> {
    KEYS.iter().position(|k| k.name == name)
}

/// The key names, in table order (for "accepted keys" and "did you mean").
pub fn names() -> impl Iterator<Item = &'static str> {
    KEYS.iter().map(|k| k.name)
}

/// The documentation table of the keys (Markdown): key, meaning, unit, default.
pub fn markdown_table() -> String {
    let mut out = String::from("| key | meaning | unit | default |\n|---|---|---|---|\n");
    for k in KEYS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            k.name, k.meaning, k.unit, k.default
        ));
    }
    out
}

/// The value of one key in a resolved [`super::Case`] ([`super::Case::value`]).
#[derive(Debug, Clone, PartialEq)]
pub enum KeyValue {
    /// A number, SI (in the key's [`KeyDef::unit`]).
    Number(f64),
    /// A whole number (`max_steps`).
    Count(u64),
    /// A name: the material's, or a waveform, preload, solver or window name.
    Name(String),
    /// Not set and without a value of its own (`prestretch_y` of an equi-biaxial case).
    Unset,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_flags_are_the_same_words() {
        for k in KEYS {
            assert_eq!(k.flag.replace('-', "_"), k.name);
            assert_eq!(super::super::canonical_key(k.flag), k.name);
            assert!(k.meaning.ends_with('.'), "{}", k.name);
        }
        let mut names: Vec<&str> = names().collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), KEYS.len());
    }
}
