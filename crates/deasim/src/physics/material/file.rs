//! Material TOML files.

use super::{
    ConstitutiveLaw, FailureLimits, InvariantModel, Material, MaxwellBranch, Ogden,
    VACUUM_PERMITTIVITY,
};
use crate::base::error::{Error, Result};
use serde::Deserialize;
use std::path::PathBuf;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    name: Option<String>,
    model: String,
    density: f64,
    relative_permittivity: f64,
    vacuum_permittivity: Option<f64>,
    mu: Option<Vec<f64>>,
    alpha: Option<Vec<f64>>,
    shear_modulus: Option<f64>,
    jlim: Option<f64>,
    c10: Option<f64>,
    c01: Option<f64>,
    c20: Option<f64>,
    c30: Option<f64>,
    breakdown_field: Option<f64>,
    breakdown_field_exponent: Option<f64>,
    rupture_stretch: Option<f64>,
    permittivity_exponent: Option<f64>,
    #[serde(default)]
    maxwell: Vec<MaxwellFile>,
}

/// One `[[maxwell]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaxwellFile {
    model: String,
    shear_modulus: f64,
    jlim: Option<f64>,
    relaxation_time: Option<f64>,
    viscosity: Option<f64>,
}

impl MaxwellFile {
    fn branch(&self, index: usize) -> Result<MaxwellBranch> {
        let at = |m: String| file_error(format!("[[maxwell]] number {}: {m}", index + 1));
        let model = self.model.to_ascii_lowercase().replace('_', "-");
        if self.jlim.is_some() && model != "gent" {
            return Err(at(format!(
                "spring model \"{}\" does not use `jlim` (only \"gent\" does); remove it",
                self.model
            )));
        }
        let spring = match model.as_str() {
            "neo-hookean" | "neohookean" => InvariantModel::NeoHookean {
                shear_modulus: self.shear_modulus,
            },
            "gent" => InvariantModel::Gent {
                shear_modulus: self.shear_modulus,
                jlim: self
                    .jlim
                    .ok_or_else(|| at("model \"gent\" needs `jlim = ...`".into()))?,
            },
            other => {
                return Err(at(format!(
                    "unknown spring model \"{other}\": a branch is \"neo-hookean\" or \"gent\""
                )))
            }
        };
        let tau = match (self.relaxation_time, self.viscosity) {
            (Some(t), None) => t,
            (None, Some(eta)) => eta / self.shear_modulus,
            _ => {
                return Err(at(
                    "give exactly one of `relaxation_time` (s) and `viscosity` (Pa·s)".into(),
                ))
            }
        };
        MaxwellBranch::new(spring, tau).map_err(|e| at(e.to_string()))
    }
}

fn file_error(message: String) -> Error {
    Error::File {
        path: PathBuf::from("<material>"),
        message,
    }
}

/// The TOML text of `m` (see [`Material::to_toml_string`]).
pub(super) fn write(m: &Material, header: &str) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    for line in header.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let q = |s: &str| toml::Value::String(s.to_string()).to_string();
    // `{:?}` of an f64 is its shortest round-tripping form, always with a point or an
    // exponent (a TOML float).
    let f = |x: f64| format!("{x:?}");
    let list = |v: &[f64]| {
        format!(
            "[{}]",
            v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(", ")
        )
    };
    let _ = writeln!(out, "name = {}", q(m.name()));
    let _ = writeln!(out, "model = {}", q(m.law().model_name()));
    let _ = writeln!(out, "density = {}", f(m.density()));
    let _ = writeln!(
        out,
        "relative_permittivity = {}",
        f(m.relative_permittivity())
    );
    let _ = writeln!(out, "vacuum_permittivity = {}", f(m.vacuum_permittivity()));
    match m.law() {
        ConstitutiveLaw::Ogden(o) => {
            let mu: Vec<f64> = o.terms().iter().map(|t| t.mu).collect();
            let alpha: Vec<f64> = o.terms().iter().map(|t| t.alpha).collect();
            let _ = writeln!(out, "mu = {}", list(&mu));
            let _ = writeln!(out, "alpha = {}", list(&alpha));
        }
        ConstitutiveLaw::Invariant(i) => match *i {
            InvariantModel::NeoHookean { shear_modulus } => {
                let _ = writeln!(out, "shear_modulus = {}", f(shear_modulus));
            }
            InvariantModel::MooneyRivlin { c10, c01 } => {
                let _ = writeln!(out, "c10 = {}\nc01 = {}", f(c10), f(c01));
            }
            InvariantModel::Yeoh { c10, c20, c30 } => {
                let _ = writeln!(out, "c10 = {}\nc20 = {}\nc30 = {}", f(c10), f(c20), f(c30));
            }
            InvariantModel::Gent {
                shear_modulus,
                jlim,
            } => {
                let _ = writeln!(
                    out,
                    "shear_modulus = {}\njlim = {}",
                    f(shear_modulus),
                    f(jlim)
                );
            }
        },
    }
    let limits = m.limits();
    if let Some(e) = limits.breakdown_field() {
        let _ = writeln!(out, "breakdown_field = {}", f(e));
        if limits.breakdown_field_exponent() != 0.0 {
            let _ = writeln!(
                out,
                "breakdown_field_exponent = {}",
                f(limits.breakdown_field_exponent())
            );
        }
    }
    if let Some(r) = limits.rupture_stretch() {
        let _ = writeln!(out, "rupture_stretch = {}", f(r));
    }
    if m.permittivity_exponent() != 0.0 {
        let _ = writeln!(
            out,
            "permittivity_exponent = {}",
            f(m.permittivity_exponent())
        );
    }
    for b in m.maxwell() {
        let _ = writeln!(out, "\n[[maxwell]]");
        match *b.spring() {
            InvariantModel::Gent {
                shear_modulus,
                jlim,
            } => {
                let _ = writeln!(
                    out,
                    "model = \"gent\"\nshear_modulus = {}\njlim = {}",
                    f(shear_modulus),
                    f(jlim)
                );
            }
            InvariantModel::NeoHookean { shear_modulus } => {
                let _ = writeln!(
                    out,
                    "model = \"neo-hookean\"\nshear_modulus = {}",
                    f(shear_modulus)
                );
            }
            other => {
                let _ = writeln!(
                    out,
                    "# a {} spring cannot be a Maxwell branch",
                    other.name()
                );
            }
        }
        let _ = writeln!(out, "relaxation_time = {}", f(b.relaxation_time()));
    }
    out
}

/// The keys of a material file.
const MATERIAL_KEYS: [&str; 18] = [
    "name",
    "model",
    "density",
    "relative_permittivity",
    "vacuum_permittivity",
    "mu",
    "alpha",
    "shear_modulus",
    "jlim",
    "c10",
    "c01",
    "c20",
    "c30",
    "breakdown_field",
    "breakdown_field_exponent",
    "rupture_stretch",
    "permittivity_exponent",
    "maxwell",
];

pub(super) fn parse(text: &str, default_name: &str) -> Result<Material> {
    // Unknown keys first, with a suggestion and their position.
    let table = crate::base::input::parse_toml(text).map_err(file_error)?;
    for key in table.keys() {
        if !MATERIAL_KEYS.contains(&key.as_str()) {
            let hint = crate::base::input::suggest(key, &MATERIAL_KEYS)
                .map(|s| format!(" (did you mean '{s}'?)"))
                .unwrap_or_default();
            return Err(file_error(format!(
                "{}unknown key '{key}'{hint}; accepted keys: {}",
                crate::base::input::locate(text, key),
                MATERIAL_KEYS.join(", ")
            )));
        }
    }
    let f: MaterialFile =
        toml::from_str(text).map_err(|e| file_error(crate::base::input::toml_error(text, &e)))?;
    let name = f.name.unwrap_or_else(|| default_name.to_string());
    let need = |v: Option<f64>, key: &str| -> Result<f64> {
        v.ok_or_else(|| file_error(format!("model \"{}\" needs `{key} = ...`", f.model)))
    };
    let model = f.model.to_ascii_lowercase().replace('_', "-");
    // Every parameter given must be used: a `mu` next to `shear_modulus` would
    // otherwise be ignored without a word.
    let uses: &[&str] = match model.as_str() {
        "ogden" => &["mu", "alpha"],
        "neo-hookean" | "neohookean" => &["shear_modulus"],
        "gent" => &["shear_modulus", "jlim"],
        "mooney-rivlin" => &["c10", "c01"],
        "yeoh" => &["c10", "c20", "c30"],
        _ => &[
            "mu",
            "alpha",
            "shear_modulus",
            "jlim",
            "c10",
            "c01",
            "c20",
            "c30",
        ],
    };
    let given = [
        ("mu", f.mu.is_some()),
        ("alpha", f.alpha.is_some()),
        ("shear_modulus", f.shear_modulus.is_some()),
        ("jlim", f.jlim.is_some()),
        ("c10", f.c10.is_some()),
        ("c01", f.c01.is_some()),
        ("c20", f.c20.is_some()),
        ("c30", f.c30.is_some()),
    ];
    if let Some((key, _)) = given.iter().find(|(k, g)| *g && !uses.contains(k)) {
        return Err(file_error(format!(
            "{}model \"{}\" does not use `{key}` (its parameters: {}); remove it or choose the model it belongs to",
            crate::base::input::locate(text, key),
            f.model,
            uses.join(", ")
        )));
    }
    let law = match model.as_str() {
        "ogden" => {
            let (Some(mu), Some(alpha)) = (f.mu.as_deref(), f.alpha.as_deref()) else {
                return Err(file_error(
                    "model \"ogden\" needs both `mu = [...]` (Pa) and `alpha = [...]`".into(),
                ));
            };
            ConstitutiveLaw::Ogden(Ogden::new(mu, alpha)?)
        }
        "neo-hookean" | "neohookean" => ConstitutiveLaw::Invariant(InvariantModel::NeoHookean {
            shear_modulus: need(f.shear_modulus, "shear_modulus")?,
        }),
        "gent" => ConstitutiveLaw::Invariant(InvariantModel::Gent {
            shear_modulus: need(f.shear_modulus, "shear_modulus")?,
            jlim: need(f.jlim, "jlim")?,
        }),
        "mooney-rivlin" => ConstitutiveLaw::Invariant(InvariantModel::MooneyRivlin {
            c10: need(f.c10, "c10")?,
            c01: need(f.c01, "c01")?,
        }),
        "yeoh" => ConstitutiveLaw::Invariant(InvariantModel::Yeoh {
            c10: need(f.c10, "c10")?,
            c20: f.c20.unwrap_or(0.0),
            c30: f.c30.unwrap_or(0.0),
        }),
        other => {
            return Err(file_error(format!(
                "unknown model \"{other}\": supported models are \"ogden\", \"neo-hookean\", \"mooney-rivlin\", \"yeoh\", \"gent\""
            )))
        }
    };
    if let ConstitutiveLaw::Invariant(m) = &law {
        m.validate()?;
    }
    let branches = f
        .maxwell
        .iter()
        .enumerate()
        .map(|(i, b)| b.branch(i))
        .collect::<Result<Vec<_>>>()?;
    let limits = FailureLimits::new(
        f.breakdown_field,
        f.breakdown_field_exponent.unwrap_or(0.0),
        f.rupture_stretch,
    )?;
    Material::new(
        &name,
        f.density,
        f.relative_permittivity,
        f.vacuum_permittivity.unwrap_or(VACUUM_PERMITTIVITY),
        law,
    )?
    .with_maxwell(branches)?
    .with_limits(limits)
    .with_permittivity_exponent(f.permittivity_exponent.unwrap_or(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Hyperelastic;

    /// A material written as TOML reads back to itself, bit for bit, for every law
    /// and with Maxwell branches; the header is comments.
    #[test]
    fn written_files_read_back_to_the_same_material() {
        let laws = [
            ConstitutiveLaw::Ogden(
                Ogden::new(&[30000.000000001, -1.5e4, 3.3], &[5.3, -3.8, 0.1]).unwrap(),
            ),
            ConstitutiveLaw::Invariant(InvariantModel::NeoHookean {
                shear_modulus: 1.0 / 3.0 * 1e5,
            }),
            ConstitutiveLaw::Invariant(InvariantModel::MooneyRivlin {
                c10: 1.8e5,
                c01: 1.5e4,
            }),
            ConstitutiveLaw::Invariant(InvariantModel::Yeoh {
                c10: 1.8e5,
                c20: -1.5e3,
                c30: 40.0,
            }),
            ConstitutiveLaw::Invariant(InvariantModel::Gent {
                shear_modulus: 3e5,
                jlim: 60.0,
            }),
        ];
        for law in laws {
            let m = Material::new("a \"quoted\" name", 960.5, 4.7, 8.85e-12, law).unwrap();
            let text = m.to_toml_string("fitted by deasim fit\nsecond line");
            assert!(
                text.starts_with("# fitted by deasim fit\n# second line\n"),
                "{text}"
            );
            assert_eq!(Material::from_toml_str(&text, "x").unwrap(), m, "{text}");
        }
        let ve = Material::vhb4910()
            .with_maxwell(vec![
                MaxwellBranch::new(
                    InvariantModel::Gent {
                        shear_modulus: 2e4,
                        jlim: 90.0,
                    },
                    0.7,
                )
                .unwrap(),
                MaxwellBranch::new(InvariantModel::NeoHookean { shear_modulus: 1e4 }, 0.01)
                    .unwrap(),
            ])
            .unwrap();
        assert_eq!(
            Material::from_toml_str(&ve.to_toml_string(""), "x").unwrap(),
            ve
        );
        let limited = ve.with_limits(FailureLimits::new(Some(3.1e7), 0.565, Some(5.5)).unwrap());
        assert_eq!(
            Material::from_toml_str(&limited.to_toml_string(""), "x").unwrap(),
            limited
        );
    }

    #[test]
    fn failure_limits_are_read_and_checked() {
        let m = Material::from_toml_str(
            &format!("{VHB}breakdown_field = 3e7\nbreakdown_field_exponent = 0.5\nrupture_stretch = 6.0\n"),
            "x",
        )
        .unwrap();
        assert_eq!(m.limits().breakdown_field(), Some(3e7));
        assert_eq!(m.rupture_stretch(), Some(6.0));
        for bad in [
            "breakdown_field = -1.0",
            "breakdown_field = nan",
            "breakdown_field_exponent = 0.5",
            "rupture_stretch = 0.9",
            "breakdown_field = \"30MV/m\"",
        ] {
            assert!(
                Material::from_toml_str(&format!("{VHB}{bad}\n"), "x").is_err(),
                "{bad}"
            );
        }
        // A Gent law fails at its lock unless the rupture stretch given is smaller.
        let gent = "model = \"gent\"\ndensity = 1000.0\nrelative_permittivity = 3.0\nshear_modulus = 5e4\njlim = 20.0\n";
        let lock = Material::from_toml_str(gent, "g")
            .unwrap()
            .rupture_stretch()
            .unwrap();
        assert!((2.0 * lock * lock + lock.powi(-4) - 3.0 - 20.0).abs() < 1e-9);
        let torn = Material::from_toml_str(&format!("{gent}rupture_stretch = 2.0\n"), "g").unwrap();
        assert_eq!(torn.rupture_stretch(), Some(2.0));
    }

    #[test]
    fn a_permittivity_exponent_is_read_checked_and_written() {
        let m =
            Material::from_toml_str(&format!("{VHB}permittivity_exponent = 0.2\n"), "x").unwrap();
        assert_eq!(m.permittivity_exponent(), 0.2);
        assert_eq!(m.dielectric().exponent(), 0.2);
        assert_eq!(
            Material::from_toml_str(&m.to_toml_string(""), "x").unwrap(),
            m
        );
        assert!(
            Material::from_toml_str(&format!("{VHB}permittivity_exponent = 1.5\n"), "x").is_err()
        );
        // Without the key: a constant permittivity, and no key written.
        let plain = Material::from_toml_str(VHB, "x").unwrap();
        assert_eq!(plain.permittivity_exponent(), 0.0);
        assert!(!plain.to_toml_string("").contains("permittivity_exponent"));
    }

    const VHB: &str = r#"
name = "my-film"
model = "ogden"
density = 960.0
relative_permittivity = 4.7
vacuum_permittivity = 8.85e-12
mu = [3.0e4, -1.5e4]
alpha = [5.3, -3.8]
"#;

    #[test]
    fn file_reproduces_preset() {
        let m = parse(VHB, "x").unwrap();
        let p = Material::vhb4910();
        assert_eq!(m.name(), "my-film");
        assert_eq!(m.law(), p.law());
        assert_eq!(m.permittivity(), p.permittivity());
    }

    #[test]
    fn any_number_of_terms() {
        let text = "model = \"ogden\"\ndensity = 1000\nrelative_permittivity = 3\nmu = [1e4, 2e3, -1e2]\nalpha = [2, 4, -2]\n";
        let m = parse(text, "three").unwrap();
        assert_eq!(m.name(), "three");
        assert_eq!(m.vacuum_permittivity(), VACUUM_PERMITTIVITY);
        approx::assert_relative_eq!(m.law().shear_modulus(), (2e4 + 8e3 + 2e2) / 2.0);
    }

    #[test]
    fn typo_is_reported_with_position() {
        let text = VHB.replace("density", "densty");
        let err = parse(&text, "x").unwrap_err().to_string();
        assert!(err.contains("densty"), "{err}");
        assert!(err.contains("did you mean 'density'"), "{err}");
        assert!(err.contains("line 4, column 1"), "{err}");
    }

    #[test]
    fn unknown_model_and_missing_terms() {
        let text = VHB.replace("\"ogden\"", "\"gentish\"");
        assert!(parse(&text, "x")
            .unwrap_err()
            .to_string()
            .contains("gentish"));
        let text = VHB.replace("alpha = [5.3, -3.8]", "");
        assert!(parse(&text, "x").unwrap_err().to_string().contains("alpha"));
    }

    #[test]
    fn invariant_models_from_files() {
        let base = "density = 1000\nrelative_permittivity = 4.7\n";
        for (text, mu0) in [
            ("model = \"neo-hookean\"\nshear_modulus = 5e4\n", 5e4),
            ("model = \"gent\"\nshear_modulus = 5e4\njlim = 40\n", 5e4),
            ("model = \"mooney-rivlin\"\nc10 = 2e4\nc01 = 5e3\n", 5e4),
            ("model = \"yeoh\"\nc10 = 2e4\nc20 = -200\nc30 = 10\n", 4e4),
        ] {
            let m = parse(&format!("{base}{text}"), "m").unwrap();
            approx::assert_relative_eq!(m.shear_modulus(), mu0);
        }
        let err = parse(
            &format!("{base}model = \"gent\"\nshear_modulus = 5e4\n"),
            "m",
        )
        .unwrap_err();
        assert!(err.to_string().contains("jlim"), "{err}");
        let err = parse(
            &format!("{base}model = \"gent\"\nshear_modulus = 5e4\njlim = -1\n"),
            "m",
        )
        .unwrap_err();
        assert!(err.to_string().contains("jlim"), "{err}");
    }

    #[test]
    fn maxwell_branches_from_files() {
        let base = "model = \"neo-hookean\"\nshear_modulus = 2e4\ndensity = 1000\nrelative_permittivity = 4.7\n";
        let text = format!(
            "{base}[[maxwell]]\nmodel = \"neo-hookean\"\nshear_modulus = 4e4\nrelaxation_time = 0.5\n\
             [[maxwell]]\nmodel = \"gent\"\nshear_modulus = 1e4\njlim = 50\nviscosity = 3e3\n"
        );
        let m = parse(&text, "ve").unwrap();
        assert_eq!(m.maxwell().len(), 2);
        approx::assert_relative_eq!(m.maxwell()[0].viscosity(), 2e4);
        approx::assert_relative_eq!(m.maxwell()[1].relaxation_time(), 0.3);
        for (extra, needle) in [
            ("model = \"neo-hookean\"\nshear_modulus = 4e4\n", "exactly one of"),
            ("model = \"neo-hookean\"\nshear_modulus = 4e4\nrelaxation_time = 1\nviscosity = 1\n", "exactly one of"),
            ("model = \"ogden\"\nshear_modulus = 4e4\nrelaxation_time = 1\n", "neo-hookean"),
            ("model = \"gent\"\nshear_modulus = 4e4\nrelaxation_time = 1\n", "jlim"),
            ("model = \"neo-hookean\"\nshear_modulus = 4e4\nrelaxation_time = -1\n", "relaxation_time"),
            ("model = \"neo-hookean\"\nshear_modulus = 4e4\ntau = 1\n", "tau"),
        ] {
            let err = parse(&format!("{base}[[maxwell]]\n{extra}"), "ve")
                .unwrap_err()
                .to_string();
            assert!(err.contains(needle), "{extra}: {err}");
        }
    }

    #[test]
    fn unstable_file_is_rejected() {
        let text = VHB.replace("mu = [3.0e4, -1.5e4]", "mu = [-3.0e4, 1.5e4]");
        assert!(matches!(
            parse(&text, "x"),
            Err(Error::UnstableMaterial { .. })
        ));
    }

    #[test]
    fn parameters_of_another_model_are_refused() {
        let base = "density = 1000\nrelative_permittivity = 4.7\n";
        for (text, key) in [
            (
                "model = \"neo-hookean\"\nshear_modulus = 2e4\nmu = [1e4]\nalpha = [2]\n",
                "mu",
            ),
            (
                "model = \"ogden\"\nshear_modulus = 2e4\nmu = [1e4]\nalpha = [2]\n",
                "shear_modulus",
            ),
            (
                "model = \"neo-hookean\"\nshear_modulus = 2e4\njlim = 5\n",
                "jlim",
            ),
            (
                "model = \"mooney-rivlin\"\nc10 = 2e4\nc01 = 1e3\nc20 = 5\n",
                "c20",
            ),
        ] {
            let err = parse(&format!("{base}{text}"), "m")
                .unwrap_err()
                .to_string();
            assert!(err.contains(&format!("does not use `{key}`")), "{err}");
        }
        let text = format!(
            "{base}model = \"neo-hookean\"\nshear_modulus = 2e4\n[[maxwell]]\nmodel = \"neo-hookean\"\nshear_modulus = 1e4\njlim = 3\nrelaxation_time = 1\n"
        );
        assert!(parse(&text, "m").unwrap_err().to_string().contains("jlim"));
    }

    #[test]
    fn nonphysical_moduli_are_refused_by_name() {
        let base = "density = 1000\nrelative_permittivity = 4.7\n";
        for (text, needle) in [
            ("model = \"yeoh\"\nc10 = -1e4\n", "c10"),
            ("model = \"mooney-rivlin\"\nc10 = 1e4\nc01 = -2e4\n", "c10 + c01"),
            ("model = \"gent\"\nshear_modulus = -2e4\njlim = 5\n", "shear_modulus"),
            ("model = \"neo-hookean\"\nshear_modulus = 2e4\n[[maxwell]]\nmodel = \"neo-hookean\"\nshear_modulus = -4e4\nrelaxation_time = 0.1\n", "shear_modulus"),
            ("model = \"ogden\"\nmu = [1e4, -9e3]\nalpha = [2, 2.1]\n", "not stable"),
            ("model = \"ogden\"\nmu = [1e4]\nalpha = [300]\n", "not stable"),
        ] {
            let err = parse(&format!("{base}{text}"), "m").unwrap_err().to_string();
            assert!(err.contains(needle), "{text}: {err}");
        }
        let many = vec!["1e3"; 17].join(", ");
        let text = format!(
            "{base}model = \"ogden\"\nmu = [{many}]\nalpha = [{}]\n",
            vec!["2"; 17].join(", ")
        );
        assert!(parse(&text, "m")
            .unwrap_err()
            .to_string()
            .contains("at most 16"));
    }
}
