//! The [`CaseBuilder`]: key/value settings from case files and flags, checked one
//! by one and built into a [`Case`].

use super::keys::{self, Kind, KEYS};
use super::{check_limits, Case};
use crate::base::error::{Error, Result};
use crate::base::input::suggest;
use crate::base::units::{parse_quantity, Dimension};
use crate::numerics::solver::Method;
use crate::numerics::spectrum::Window;
use crate::physics::drive::{Drive, Waveform};
use crate::physics::material::Material;
use crate::physics::model::{Geometry, Preload};
use crate::run::regime::LyapunovMode;
use std::path::{Path, PathBuf};

/// The accepted keys, in the order of [`super::keys::KEYS`].
pub const CASE_KEYS: [&str; KEYS.len()] = {
    let mut names = [""; KEYS.len()];
    let mut i = 0;
    while i < KEYS.len() {
        names[i] = KEYS[i].name;
        i += 1;
    }
    names
};

/// A value as written by the user.
#[derive(Debug, Clone, PartialEq)]
pub enum RawValue {
    /// A number (SI units).
    Number(f64),
    /// Text: a unit string (`40mm`) or a name (`sine`).
    Text(String),
}

impl RawValue {
    fn describe(&self) -> String {
        match self {
            RawValue::Number(x) => x.to_string(),
            RawValue::Text(s) => s.clone(),
        }
    }
}

/// Canonical spelling of a key (`output-step` → `output_step`).
pub fn canonical_key(key: &str) -> String {
    key.trim().replace('-', "_").to_ascii_lowercase()
}

/// A value that has been set, parsed by its key's [`Kind`].
#[derive(Debug, Clone, PartialEq)]
enum Setting {
    Material(Material),
    Number(f64),
    Count(u64),
    Waveform(Waveform),
    Preload(Preload),
    Solver(Method),
    Window(Window),
    Lyapunov(LyapunovMode),
}

/// Collects key/value settings (from a file, then flags) and builds a [`Case`].
#[derive(Debug, Clone, PartialEq)]
pub struct CaseBuilder {
    /// The value of each key of [`KEYS`] (same positions), `None` until set.
    values: [Option<Setting>; KEYS.len()],
    /// Canonical keys that have been set, in order of first setting.
    given: Vec<String>,
    /// Canonical keys whose (last) value was a plain number (SI by convention).
    plain: Vec<String>,
}

/// Whether `text` is a plain number without a unit (`40`, `1e-3`, ` 2.5 `): such
/// values are SI, so `--length 40` means 40 m.
pub fn is_plain_number(text: &str) -> bool {
    text.trim().parse::<f64>().is_ok()
}

impl Default for CaseBuilder {
    fn default() -> Self {
        CaseBuilder {
            values: std::array::from_fn(|_| None),
            given: Vec::new(),
            plain: Vec::new(),
        }
    }
}

impl CaseBuilder {
    /// An empty builder (everything at the paper's baseline).
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets one key. `base_dir` resolves relative material paths (a case file's folder).
    pub fn set(&mut self, key: &str, value: &RawValue, base_dir: Option<&Path>) -> Result<()> {
        let key = canonical_key(key);
        self.set_value(&key, value, base_dir)?;
        // A whole-film key and its one-eighth twin are one setting: the later wins
        // (flags over a file), as for any key given twice.
        let twin = keys::film_key(&key).or_else(|| {
            keys::FILM_KEYS
                .iter()
                .find(|(film, _)| *film == key)
                .map(|(_, half)| *half)
        });
        if let Some(twin) = twin {
            self.values[keys::index(twin).expect("a key of the table")] = None;
            self.given.retain(|k| k != twin);
            self.plain.retain(|k| k != twin);
        }
        if !self.given.contains(&key) {
            self.given.push(key.clone());
        }
        let plain = match value {
            RawValue::Number(_) => true,
            RawValue::Text(t) => is_plain_number(t),
        };
        self.plain.retain(|k| k != &key);
        if plain {
            self.plain.push(key);
        }
        Ok(())
    }

    /// Sets the material to `material` itself (a front end's own material, such as a
    /// Python dict of a material file's keys, resolved by
    /// [`Material::from_toml_str`]), as `set("material", …)` does for a name or path.
    pub fn set_material(&mut self, material: Material) {
        let key = "material".to_string();
        self.values[keys::index(&key).expect("material is a key")] =
            Some(Setting::Material(material));
        if !self.given.contains(&key) {
            self.given.push(key.clone());
        }
        self.plain.retain(|k| k != &key);
    }

    /// Whether `key` (any spelling) has been set, by a file or a flag.
    pub fn is_set(&self, key: &str) -> bool {
        self.given.contains(&canonical_key(key))
    }

    /// Whether `key` was last given as a plain number (no unit).
    pub fn is_plain(&self, key: &str) -> bool {
        self.plain.contains(&canonical_key(key))
    }

    /// The plausibility warnings of `case` (built from this builder): those of
    /// [`super::plausibility`], with the unit suggestion kept only for values typed as plain
    /// numbers (`--length 40` suggests 40mm; `--length 40m` was meant).
    pub fn plausibility(&self, case: &Case) -> Vec<super::Warning> {
        super::plausibility(case)
            .into_iter()
            .map(|w| match keys::film_key(w.key) {
                Some(film) if self.is_set(film) => w.in_film_terms(),
                _ => w,
            })
            .map(|mut w| {
                if !self.is_plain(w.key) {
                    w.suggestion = None;
                }
                w
            })
            .collect()
    }

    fn set_value(&mut self, key: &str, value: &RawValue, base_dir: Option<&Path>) -> Result<()> {
        let Some(at) = keys::index(key) else {
            return Err(Error::UnknownKey {
                suggestion: suggest(key, &CASE_KEYS).map(str::to_string),
                key: key.to_string(),
                accepted: CASE_KEYS.join(", "),
            });
        };
        let def = &KEYS[at];
        let number = |dim: Dimension| -> Result<f64> {
            match value {
                RawValue::Number(x) => {
                    if x.is_finite() {
                        Ok(*x)
                    } else {
                        Err(Error::invalid(
                            key,
                            &value.describe(),
                            "must be a finite number",
                        ))
                    }
                }
                RawValue::Text(s) => parse_quantity(key, s, dim),
            }
        };
        let text = || -> Result<&str> {
            match value {
                RawValue::Text(s) => Ok(s.as_str()),
                RawValue::Number(x) => Err(Error::invalid(
                    key,
                    &x.to_string(),
                    "expected a name in quotes",
                )),
            }
        };
        let setting = match def.kind {
            Kind::Material => Setting::Material(resolve_material(text()?, base_dir)?),
            Kind::Quantity(dim) => Setting::Number(number(dim)?),
            Kind::NonNegative(dim) => {
                let x = number(dim)?;
                if x < 0.0 {
                    let expected = if def.unit == "—" {
                        "must be a finite number >= 0".to_string()
                    } else {
                        format!("must be a finite number >= 0 ({})", def.unit)
                    };
                    return Err(Error::out_of_range(key, x, &expected));
                }
                Setting::Number(x)
            }
            Kind::Count => {
                let x = number(Dimension::Dimensionless)?;
                if !(x >= 1.0 && x.fract() == 0.0 && x <= 1e15) {
                    return Err(Error::out_of_range(key, x, "must be a whole number >= 1"));
                }
                Setting::Count(x as u64)
            }
            Kind::Name => match key {
                "waveform" => Setting::Waveform(text()?.parse()?),
                "preload" => Setting::Preload(text()?.parse()?),
                "solver" => Setting::Solver(text()?.parse()?),
                "spectrum_window" => Setting::Window(text()?.parse()?),
                "lyapunov" => Setting::Lyapunov(text()?.parse()?),
                other => unreachable!("key '{other}' of kind Name has no parser"),
            },
        };
        self.values[at] = Some(setting);
        Ok(())
    }

    /// The value set for `key`, if any.
    fn get(&self, key: &str) -> Option<&Setting> {
        self.values[keys::index(key).expect("a key of the table")].as_ref()
    }

    /// The number set for `key` (a Quantity or NonNegative key), if any.
    fn number(&self, key: &str) -> Option<f64> {
        match self.get(key) {
            Some(Setting::Number(x)) => Some(*x),
            _ => None,
        }
    }

    /// Applies every key of a case TOML text (a flat table). Errors name the file,
    /// line and column.
    pub fn merge_toml_str(&mut self, text: &str, path: &Path) -> Result<()> {
        let file_err = |message: String| Error::File {
            path: path.to_path_buf(),
            message,
        };
        let table: toml::Table = crate::base::input::parse_toml(text).map_err(file_err)?;
        if let Some((film, half)) = keys::twins_given(table.keys().map(String::as_str)) {
            return Err(file_err(format!(
                "{}'{film}' and '{half}' are one setting ({film} = 2 x {half}, the whole film's against the one-eighth model's): give one of them",
                crate::base::input::locate(text, film)
            )));
        }
        let base_dir = path.parent();
        for (key, value) in &table {
            let raw = match value {
                toml::Value::Integer(i) => RawValue::Number(*i as f64),
                toml::Value::Float(x) => RawValue::Number(*x),
                toml::Value::String(s) => RawValue::Text(s.clone()),
                other => {
                    return Err(file_err(format!(
                        "{}key '{key}': expected a number or a string, found {}",
                        crate::base::input::locate(text, key),
                        other.type_str()
                    )))
                }
            };
            self.set(key, &raw, base_dir)
                .map_err(|e| file_err(format!("{}{e}", crate::base::input::locate(text, key))))?;
        }
        Ok(())
    }

    /// Reads and applies a case TOML file.
    pub fn merge_toml_file(&mut self, path: &Path) -> Result<()> {
        let text = crate::base::input::read_text(path, crate::base::input::MAX_INPUT_BYTES)?;
        self.merge_toml_str(&text, path)
    }

    /// The one-eighth-model value of `half` (`voltage`): as given, or half the
    /// whole-film key's value (`film_voltage`, exactly: halving is exact in binary).
    /// Both given is refused, naming both; a whole-film length or thickness must be
    /// > 0 (the error names the whole-film key).
    fn half_value(&self, half: &str) -> Result<Option<f64>> {
        let film = keys::film_key(half).expect("a key with a whole-film twin");
        match (self.number(half), self.number(film)) {
            (Some(_), Some(x)) => Err(Error::invalid(
                film,
                &crate::base::error::number(x),
                &format!(
                    "'{half}' is given too, and they are one setting ({film} = 2 x {half}, the whole film's against the one-eighth model's): give one of them"
                ),
            )),
            (Some(h), None) => Ok(Some(h)),
            (None, Some(x)) => {
                if half == "voltage" {
                    if x.abs() > 2.0 * super::MAX_VOLTAGE {
                        return Err(Error::out_of_range(
                            film,
                            x,
                            "|2V0| must be at most 2e9 V (2 GV across the film)",
                        ));
                    }
                } else if !(2.0 * super::LENGTH_LIMITS.0..=2.0 * super::LENGTH_LIMITS.1)
                    .contains(&x)
                {
                    return Err(Error::out_of_range(
                        film,
                        x,
                        "must be between 2e-9 m and 2e3 m (the whole film; plain numbers are metres: 80mm, 2um)",
                    ));
                }
                Ok(Some(0.5 * x))
            }
            (None, None) => Ok(None),
        }
    }

    /// Builds and validates the case, filling unset keys from the paper's baseline.
    pub fn build(&self) -> Result<Case> {
        let base = Case::paper_baseline();
        let waveform = match self.get("waveform") {
            Some(Setting::Waveform(w)) => *w,
            _ => base.drive.waveform(),
        };
        let drive = Drive::new(
            waveform,
            self.half_value("voltage")?
                .unwrap_or(base.drive.amplitude()),
            self.number("frequency").unwrap_or(base.drive.frequency()),
        )?;
        let geometry = Geometry::new(
            self.half_value("length")?
                .unwrap_or(base.geometry.half_length()),
            self.half_value("thickness")?
                .unwrap_or(base.geometry.half_thickness()),
        )?;
        let mut solver = base.solver;
        if let Some(Setting::Solver(m)) = self.get("solver") {
            solver.method = *m;
        }
        solver.dt = self.number("dt").unwrap_or(solver.dt);
        solver.rtol = self.number("rtol").unwrap_or(solver.rtol);
        solver.atol = self.number("atol").unwrap_or(solver.atol);
        if let Some(Setting::Count(n)) = self.get("max_steps") {
            solver.max_steps = *n;
        }
        let mut material = match self.get("material") {
            Some(Setting::Material(m)) => m.clone(),
            _ => base.material,
        };
        let (bf, k, rs) = (
            self.number("breakdown_field"),
            self.number("breakdown_field_exponent"),
            self.number("rupture_stretch"),
        );
        if bf.is_some() || k.is_some() || rs.is_some() {
            let given = *material.limits();
            material = material.with_limits(crate::physics::material::FailureLimits::new(
                bf.or(given.breakdown_field()),
                k.unwrap_or(given.breakdown_field_exponent()),
                rs.or(given.rupture_stretch()),
            )?);
        }
        if let Some(beta) = self.number("permittivity_exponent") {
            material = material.with_permittivity_exponent(beta)?;
        }
        let case = Case {
            material,
            prestretch: self.number("prestretch").unwrap_or(base.prestretch),
            geometry,
            drive,
            preload: match self.get("preload") {
                Some(Setting::Preload(p)) => *p,
                _ => base.preload,
            },
            duration: self
                .number("duration")
                .unwrap_or_else(|| Case::default_duration(&drive)),
            solver,
            output_step: self.number("output_step").unwrap_or(base.output_step),
            spectrum_window: match self.get("spectrum_window") {
                Some(Setting::Window(w)) => *w,
                _ => base.spectrum_window,
            },
            spectrum_start: self.number("spectrum_start").unwrap_or(base.spectrum_start),
            damping_ratio: self.number("damping_ratio").unwrap_or(base.damping_ratio),
            prestretch_y: self.number("prestretch_y"),
            damping_coefficient: self.number("damping_coefficient").unwrap_or(0.0),
            indicator_settings: base.indicator_settings,
            lyapunov: match self.get("lyapunov") {
                Some(Setting::Lyapunov(m)) => *m,
                _ => base.lyapunov,
            },
            circuit: crate::physics::circuit::CircuitSettings {
                source_resistance: self.number("source_resistance").unwrap_or(0.0),
                leakage_conductivity: self.number("leakage_conductivity").unwrap_or(0.0),
                leakage_field: self.number("leakage_field"),
            },
            load: crate::physics::model::Load {
                mass: self.number("load_mass").unwrap_or(0.0),
                stiffness: self.number("load_stiffness").unwrap_or(0.0),
                force: self.number("load_force").unwrap_or(0.0),
            },
        };
        check_limits(&case)?;
        case.validate()?;
        Ok(case)
    }
}

/// The material of `spec`: a preset, or a file relative to a case file's folder
/// `base_dir` (else, for older files, to the working folder; a path found in
/// neither is reported as the case file's neighbour).
fn resolve_material(spec: &str, base_dir: Option<&Path>) -> Result<Material> {
    let resolved = match base_dir {
        Some(dir) if Material::preset(spec).is_none() && Path::new(spec).is_relative() => {
            let joined: PathBuf = dir.join(spec);
            if joined.is_file()
                || (crate::physics::material::looks_like_path(spec) && !Path::new(spec).exists())
            {
                joined.to_string_lossy().into_owned()
            } else {
                spec.to_string()
            }
        }
        _ => spec.to_string(),
    };
    Material::resolve(&resolved)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::case::plausibility;
    use approx::assert_relative_eq;

    fn text(s: &str) -> RawValue {
        RawValue::Text(s.to_string())
    }

    #[test]
    fn empty_builder_is_the_paper_baseline() {
        assert_eq!(CaseBuilder::new().build().unwrap(), Case::paper_baseline());
    }

    #[test]
    fn units_and_numbers_agree() {
        let mut a = CaseBuilder::new();
        a.set("length", &text("20mm"), None).unwrap();
        a.set("voltage", &text("3kV"), None).unwrap();
        a.set("output-step", &text("0.2ms"), None).unwrap();
        let mut b = CaseBuilder::new();
        b.set("length", &RawValue::Number(0.02), None).unwrap();
        b.set("voltage", &RawValue::Number(3000.0), None).unwrap();
        b.set("output_step", &RawValue::Number(2e-4), None).unwrap();
        let (ca, cb) = (a.build().unwrap(), b.build().unwrap());
        assert_relative_eq!(ca.geometry.half_length(), cb.geometry.half_length());
        assert_relative_eq!(ca.drive.amplitude(), cb.drive.amplitude());
        assert_relative_eq!(ca.output_step, cb.output_step, max_relative = 1e-15);
    }

    #[test]
    fn default_duration_follows_frequency() {
        let mut b = CaseBuilder::new();
        b.set("frequency", &text("0.2Hz"), None).unwrap();
        assert_relative_eq!(b.build().unwrap().duration, 15.0, max_relative = 1e-12);
    }

    #[test]
    fn typo_suggests_key() {
        let err = CaseBuilder::new()
            .set("thicknes", &text("1mm"), None)
            .unwrap_err();
        assert!(
            err.to_string().contains("did you mean 'thickness'"),
            "{err}"
        );
    }

    #[test]
    fn bad_values_are_rejected_with_their_name() {
        let cases = [
            ("thickness", "0mm"),
            ("thickness", "-1mm"),
            ("prestretch", "0.9"),
            ("dt", "0"),
            ("length", "10kV"),
            ("waveform", "sinus"),
            ("material", "unobtainium"),
            ("duration", "-5s"),
        ];
        for (key, value) in cases {
            let mut b = CaseBuilder::new();
            let result = b
                .set(key, &text(value), None)
                .and_then(|_| b.build().map(|_| ()));
            let err = result.expect_err(&format!("{key} = {value} accepted"));
            assert!(err.to_string().contains(key), "{key}: {err}");
        }
    }

    #[test]
    fn output_step_below_dt_is_rejected_for_rk4() {
        let mut b = CaseBuilder::new();
        b.set("solver", &text("rk4"), None).unwrap();
        b.set("output_step", &text("1us"), None).unwrap();
        assert!(b.build().unwrap_err().to_string().contains("output_step"));
    }

    #[test]
    fn toml_errors_name_line_and_column() {
        let text = "prestretch = 1.4\n  voltage = \"3 parsecs\"\n";
        let err = CaseBuilder::new()
            .merge_toml_str(text, Path::new("case.toml"))
            .unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("case.toml") && msg.contains("line 2, column 3"),
            "{msg}"
        );
        let err = CaseBuilder::new()
            .merge_toml_str("voltag = 3\n", Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("did you mean 'voltage'"), "{err}");
        let err = CaseBuilder::new()
            .merge_toml_str("voltage = [1, 2]\n", Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("array"), "{err}");
        assert!(CaseBuilder::new()
            .merge_toml_str("voltage = ", Path::new("c.toml"))
            .is_err());
    }

    #[test]
    fn toml_file_applies_all_keys() {
        let text = r#"
material = "PDMS-SC2"
prestretch = 1.4
length = "20mm"
thickness = 0.0005
voltage = "5kV"
frequency = "20Hz"
waveform = "square"
preload = "released"
duration = "1s"
solver = "dopri5"
rtol = 1e-9
atol = 1e-11
output-step = "0.5ms"
spectrum_window = "hann"
"#;
        let mut b = CaseBuilder::new();
        b.merge_toml_str(text, Path::new("c.toml")).unwrap();
        let c = b.build().unwrap();
        assert_eq!(c.material.name(), "PDMS-SC2");
        assert_eq!(c.drive.waveform(), Waveform::Square);
        assert_eq!(c.preload, Preload::Released);
        assert_eq!(c.solver.method, Method::Dopri5);
        assert_eq!(c.spectrum_window, Window::Hann);
        assert_relative_eq!(c.drive.frequency(), 20.0);
        assert_relative_eq!(c.geometry.half_thickness(), 5e-4);
    }

    #[test]
    fn plausibility_warns_with_the_unit_a_plain_number_meant() {
        let mut b = CaseBuilder::new();
        b.set("length", &RawValue::Number(40.0), None).unwrap();
        b.set("voltage", &text("10"), None).unwrap();
        b.set("thickness", &text("1m"), None).unwrap();
        b.set("frequency", &text("20kHz"), None).unwrap();
        // A 20 kHz drive needs an output grid that resolves it (10 samples a period).
        b.set("output_step", &text("1us"), None).unwrap();
        b.set("duration", &text("10ms"), None).unwrap();
        let case = b.build().unwrap();
        let w = b.plausibility(&case);
        let keys: Vec<&str> = w.iter().map(|w| w.key).collect();
        assert_eq!(keys, ["length", "thickness", "voltage", "frequency"]);
        assert_eq!(w[0].suggestion.as_deref(), Some("40mm"));
        assert_eq!(
            w[0].to_string(),
            "length = 40 m is outside the plausible range of a DEA film's half-length L0 (0.1 mm – 1 m): plain numbers are SI; did you mean 40mm?"
        );
        // Typed with a unit: no suggestion.
        assert_eq!(w[1].suggestion, None);
        assert_eq!(w[2].suggestion.as_deref(), Some("10kV"));
        assert_eq!(w[3].suggestion, None);
        // The free function suggests as if every value were plain.
        assert_eq!(plausibility(&case)[1].suggestion.as_deref(), Some("1mm"));
        assert!(plausibility(&Case::paper_baseline()).is_empty());
        // Zero volts (a free ring) is not implausible; −10 V is.
        let mut b = CaseBuilder::new();
        b.set("voltage", &RawValue::Number(0.0), None).unwrap();
        assert!(b.plausibility(&b.build().unwrap()).is_empty());
        b.set("voltage", &RawValue::Number(-10.0), None).unwrap();
        let w = b.plausibility(&b.build().unwrap());
        assert_eq!(w[0].suggestion.as_deref(), Some("-10kV"));
    }

    #[test]
    fn builder_records_given_and_plain_keys() {
        let mut b = CaseBuilder::new();
        b.merge_toml_str(
            "output-step = 2e-4\nduration = \"1s\"\n",
            Path::new("c.toml"),
        )
        .unwrap();
        b.set("duration", &text("2"), None).unwrap();
        assert!(b.is_set("output_step") && b.is_plain("output-step"));
        assert!(b.is_set("duration") && b.is_plain("duration"));
        assert!(!b.is_set("frequency"));
        b.set("duration", &text("2s"), None).unwrap();
        assert!(!b.is_plain("duration"));
        // A value that fails is not recorded.
        assert!(b.set("frequency", &text("fast"), None).is_err());
        assert!(!b.is_set("frequency"));
    }

    #[test]
    fn extreme_values_are_refused_where_the_case_is_built() {
        for (key, value) in [
            ("length", "1e300"),
            ("length", "1e-300"),
            ("thickness", "1e300"),
            ("voltage", "1e300"),
            ("voltage", "-1e300"),
            ("frequency", "1e300"),
            ("prestretch", "1e300"),
            ("prestretch_y", "1e300"),
        ] {
            let mut b = CaseBuilder::new();
            b.set(key, &text(value), None).unwrap();
            let err = b.build().unwrap_err();
            assert!(
                err.to_string().starts_with(&format!("{key} = ")),
                "{key}: {err}"
            );
        }
        // A DC drive has no frequency to bound.
        let mut b = CaseBuilder::new();
        b.set("waveform", &text("dc"), None).unwrap();
        b.set("frequency", &text("1e300"), None).unwrap();
        b.build().unwrap();
    }

    #[test]
    fn damping_and_tolerance_limits() {
        for (key, value) in [
            ("damping_ratio", "1e300"),
            ("damping_coefficient", "1e300"),
            ("atol", "1e300"),
            ("breakdown_field", "1e300"),
            ("breakdown_field", "-3e7"),
            ("breakdown_field_exponent", "1e300"),
            ("rupture_stretch", "1e300"),
            ("rupture_stretch", "0.5"),
            ("permittivity_exponent", "1e300"),
            ("permittivity_exponent", "-2"),
            ("source_resistance", "1e300"),
            ("leakage_conductivity", "1e300"),
            ("leakage_field", "1e300"),
            ("leakage_field", "-4e7"),
        ] {
            let mut b = CaseBuilder::new();
            b.set(key, &text(value), None).unwrap();
            let err = b.build().unwrap_err();
            assert!(
                err.to_string().starts_with(&format!("{key} = ")),
                "{key}: {err}"
            );
        }
    }

    #[test]
    fn a_missing_material_of_a_case_file_is_named_next_to_it() {
        let dir = std::env::temp_dir().join(format!("deasim-case-mat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let err = CaseBuilder::new()
            .merge_toml_str("material = \"films/nh.toml\"\n", &dir.join("case.toml"))
            .unwrap_err()
            .to_string();
        let want = dir.join("films/nh.toml");
        assert!(
            err.contains(&format!("{}: file not found", want.display())),
            "{err}"
        );
        // A bare unknown name is still an unknown material, with the presets.
        let err = CaseBuilder::new()
            .merge_toml_str("material = \"unobtainium\"\n", &dir.join("case.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("unknown material 'unobtainium'"), "{err}");
    }
}
