//! Physical quantities with unit suffixes: `40mm`, `10kV`, `10Hz`, `5s`, `558kPa`.
//!
//! Inside the library every number is SI (m, V, Hz, s, Pa). Users may write a value
//! with a unit suffix made of an optional SI prefix (`n`, `u`/`µ`, `m`, `c` for
//! lengths, `k`, `M`, `G`) and the base symbol of the expected quantity. A bare number
//! is taken as SI. A suffix that belongs to another quantity (`--length 10kV`) is an
//! error that names both quantities.

use crate::base::error::{Error, Result};

/// The kind of physical quantity a parameter expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Dimension {
    /// Metres (`m`).
    Length,
    /// Volts (`V`).
    Voltage,
    /// Hertz (`Hz`).
    Frequency,
    /// Seconds (`s`).
    Time,
    /// Pascals (`Pa`), for stresses and moduli.
    Stress,
    /// Volts per metre (`V/m`), for electric fields (`30MV/m`; also `V/um`,
    /// `kV/mm`).
    Field,
    /// Ohms (`Ohm`, also `Ω`), for the source resistance (`1MOhm`, `470kΩ`).
    Resistance,
    /// Siemens per metre (`S/m`), for conductivities (`1e-14S/m`, `10fS/m`).
    Conductivity,
    /// Kilograms (`kg`; also `g`, `mg`), for a load's mass.
    Mass,
    /// Newtons (`N`; `mN`, `kN`), for forces.
    Force,
    /// Newtons per metre (`N/m`; `kN/m`, `N/mm`), for spring stiffnesses.
    Stiffness,
    /// A pure number (no unit accepted).
    Dimensionless,
}

impl Dimension {
    /// The SI base symbol of the quantity (`""` for dimensionless).
    pub fn symbol(self) -> &'static str {
        match self {
            Dimension::Length => "m",
            Dimension::Voltage => "V",
            Dimension::Frequency => "Hz",
            Dimension::Time => "s",
            Dimension::Stress => "Pa",
            Dimension::Field => "V/m",
            Dimension::Resistance => "Ohm",
            Dimension::Conductivity => "S/m",
            Dimension::Mass => "kg",
            Dimension::Force => "N",
            Dimension::Stiffness => "N/m",
            Dimension::Dimensionless => "",
        }
    }

    /// A human name for error messages.
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Length => "a length",
            Dimension::Voltage => "a voltage",
            Dimension::Frequency => "a frequency",
            Dimension::Time => "a time",
            Dimension::Stress => "a stress",
            Dimension::Field => "an electric field",
            Dimension::Resistance => "a resistance",
            Dimension::Conductivity => "a conductivity",
            Dimension::Mass => "a mass",
            Dimension::Force => "a force",
            Dimension::Stiffness => "a stiffness",
            Dimension::Dimensionless => "a plain number",
        }
    }

    fn examples(self) -> &'static str {
        match self {
            Dimension::Length => "e.g. 0.04, 40mm, 4cm",
            Dimension::Voltage => "e.g. 10000, 10kV",
            Dimension::Frequency => "e.g. 10, 10Hz, 0.2Hz",
            Dimension::Time => "e.g. 5, 5s, 500ms, 10us",
            Dimension::Stress => "e.g. 558320, 558.32kPa, 0.5MPa",
            Dimension::Field => "e.g. 3e7, 30MV/m, 30V/um, 30kV/mm",
            Dimension::Resistance => "e.g. 1e6, 1MOhm, 470kΩ",
            Dimension::Conductivity => "e.g. 1e-14, 1e-14S/m, 10fS/m, 0.01pS/m",
            Dimension::Mass => "e.g. 0.005, 5g, 0.005kg",
            Dimension::Force => "e.g. 0.1, 100mN, 0.1N",
            Dimension::Stiffness => "e.g. 1000, 1kN/m, 1N/mm",
            Dimension::Dimensionless => "e.g. 1.6",
        }
    }

    const ALL: [Dimension; 11] = [
        Dimension::Length,
        Dimension::Voltage,
        Dimension::Frequency,
        Dimension::Time,
        Dimension::Stress,
        Dimension::Field,
        Dimension::Resistance,
        Dimension::Conductivity,
        Dimension::Mass,
        Dimension::Force,
        Dimension::Stiffness,
    ];
}

fn prefix_factor(prefix: &str, dim: Dimension) -> Option<f64> {
    Some(match prefix {
        "" => 1.0,
        "f" if dim == Dimension::Conductivity => 1e-15,
        "p" if dim == Dimension::Conductivity => 1e-12,
        "n" => 1e-9,
        "u" | "µ" | "μ" => 1e-6,
        "m" => 1e-3,
        "c" if dim == Dimension::Length => 1e-2,
        "k" => 1e3,
        "M" => 1e6,
        "G" => 1e9,
        _ => return None,
    })
}

/// Splits `suffix` into an SI prefix and the base symbol of `dim`, returning the factor.
fn suffix_factor(suffix: &str, dim: Dimension) -> Option<f64> {
    let base = dim.symbol();
    if base.is_empty() {
        return None;
    }
    if dim == Dimension::Field {
        // A prefixed volt over a prefixed metre: MV/m, V/um, kV/mm.
        let (volts, metres) = suffix.split_once('/')?;
        let top = prefix_factor(volts.strip_suffix('V')?, Dimension::Voltage)?;
        let bottom = prefix_factor(metres.strip_suffix('m')?, Dimension::Length)?;
        return Some(top / bottom);
    }
    if dim == Dimension::Conductivity {
        // A prefixed siemens over a prefixed metre: S/m, pS/m, nS/cm.
        let (siemens, metres) = suffix.split_once('/')?;
        let top = prefix_factor(siemens.strip_suffix('S')?, dim)?;
        let bottom = prefix_factor(metres.strip_suffix('m')?, Dimension::Length)?;
        return Some(top / bottom);
    }
    if dim == Dimension::Stiffness {
        // A prefixed newton over a prefixed metre: N/m, kN/m, N/mm.
        let (newtons, metres) = suffix.split_once('/')?;
        let top = prefix_factor(newtons.strip_suffix('N')?, Dimension::Force)?;
        let bottom = prefix_factor(metres.strip_suffix('m')?, Dimension::Length)?;
        return Some(top / bottom);
    }
    if dim == Dimension::Mass {
        // Grams with a prefix, in kilograms: g, mg, kg.
        return prefix_factor(suffix.strip_suffix('g')?, dim).map(|f| f * 1e-3);
    }
    // A rate per second is a frequency: `5/s`, `5 1/s` (damping_coefficient's unit).
    if dim == Dimension::Frequency && (suffix == "/s" || suffix == "1/s") {
        return Some(1.0);
    }
    let prefix = match dim {
        Dimension::Resistance => suffix
            .strip_suffix("Ohm")
            .or_else(|| suffix.strip_suffix("ohm"))
            .or_else(|| suffix.strip_suffix('Ω'))?,
        _ => suffix.strip_suffix(base)?,
    };
    prefix_factor(prefix, dim)
}

/// Parses `text` as a quantity of dimension `dim` and returns its SI value.
///
/// `name` is the parameter name, used in errors. The value must be finite; range
/// checks are the caller's.
///
/// ```
/// use deasim::base::units::{parse_quantity, Dimension};
/// assert_eq!(parse_quantity("length", "40mm", Dimension::Length).unwrap(), 0.04);
/// assert_eq!(parse_quantity("voltage", "10kV", Dimension::Voltage).unwrap(), 1.0e4);
/// assert!(parse_quantity("length", "10kV", Dimension::Length).is_err());
/// ```
pub fn parse_quantity(name: &str, text: &str, dim: Dimension) -> Result<f64> {
    let trimmed = text.trim();
    let split = numeric_prefix_len(trimmed);
    let (number, suffix) = trimmed.split_at(split);
    let suffix = suffix.trim();
    let expected = || {
        if dim == Dimension::Dimensionless {
            format!("expected {} ({})", dim.name(), dim.examples())
        } else {
            format!(
                "expected {} in {} with an optional SI prefix ({})",
                dim.name(),
                dim.symbol(),
                dim.examples()
            )
        }
    };
    let value: f64 = number
        .parse()
        .map_err(|_| Error::invalid(name, text, &expected()))?;
    let factor = if suffix.is_empty() {
        1.0
    } else if let Some(f) = suffix_factor(suffix, dim) {
        f
    } else {
        let other = Dimension::ALL
            .iter()
            .find(|d| suffix_factor(suffix, **d).is_some());
        let why = match other {
            Some(d) => format!("'{suffix}' is {}, but {name} is {}", d.name(), dim.name()),
            None => format!("unknown unit '{suffix}'"),
        };
        return Err(Error::invalid(
            name,
            text,
            &format!("{why}; {}", expected()),
        ));
    };
    let si = value * factor;
    if !si.is_finite() {
        return Err(Error::invalid(name, text, "the value must be finite"));
    }
    Ok(si)
}

/// Length of the longest prefix of `s` that looks like a floating-point number.
fn numeric_prefix_len(s: &str) -> usize {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    // Words such as inf / nan are passed whole to the float parser (and then rejected
    // as non-finite), so that "nan" is not read as a number with unit "an".
    let rest = &s[i..];
    for word in ["infinity", "inf", "nan"] {
        // `get` (not indexing): the text may have a multi-byte character there.
        if rest
            .get(..word.len())
            .is_some_and(|w| w.eq_ignore_ascii_case(word))
        {
            return i + word.len();
        }
    }
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    i
}

/// A one-eighth-model dimension with its whole-film view, for people:
/// `both_views("length", 0.04)` → "L0 = 40 mm (film 80 mm square)",
/// `("thickness", 1e-3)` → "H0 = 1 mm (film 2 mm thick)", `("voltage", 1e4)` →
/// "V0 = 10 kV (20 kV across the film)". Any other key: its value with `format_si`.
pub fn both_views(key: &str, half: f64) -> String {
    let whole = 2.0 * half;
    match key {
        "length" => format!(
            "L0 = {} (film {} square)",
            format_si(half, "m"),
            format_si(whole, "m")
        ),
        "thickness" => format!(
            "H0 = {} (film {} thick)",
            format_si(half, "m"),
            format_si(whole, "m")
        ),
        "voltage" => format!(
            "V0 = {} ({} across the film)",
            format_si(half, "V"),
            format_si(whole, "V")
        ),
        _ => format_si(half, ""),
    }
}

/// Formats an SI value with an SI prefix for people: `format_si(0.04, "m")` → "40 mm"
/// (four decimals at most, trailing zeros dropped; −0 prints as 0). The inverse, up
/// to rounding, of [`parse_quantity`] on the unspaced text.
pub fn format_si(value: f64, unit: &str) -> String {
    // −0 prints as 0.
    let value = value + 0.0;
    let a = value.abs();
    let (scale, prefix) = if a == 0.0 {
        (1.0, "")
    } else if a >= 1e6 {
        (1e-6, "M")
    } else if a >= 1e3 {
        (1e-3, "k")
    } else if a >= 1.0 {
        (1.0, "")
    } else if a >= 1e-3 {
        (1e3, "m")
    } else if a >= 1e-6 {
        (1e6, "µ")
    } else {
        (1e9, "n")
    };
    let x = value * scale;
    let text = format!("{x:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    format!("{text} {prefix}{unit}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn parses_si_prefixes() {
        let cases = [
            ("40mm", Dimension::Length, 0.04),
            ("4cm", Dimension::Length, 0.04),
            ("0.2 mm", Dimension::Length, 2e-4),
            ("1", Dimension::Length, 1.0),
            ("1m", Dimension::Length, 1.0),
            ("10kV", Dimension::Voltage, 1e4),
            ("10Hz", Dimension::Frequency, 10.0),
            ("0.2Hz", Dimension::Frequency, 0.2),
            ("5/s", Dimension::Frequency, 5.0),
            ("5 1/s", Dimension::Frequency, 5.0),
            ("5s", Dimension::Time, 5.0),
            ("500ms", Dimension::Time, 0.5),
            ("10us", Dimension::Time, 1e-5),
            ("1e-5", Dimension::Time, 1e-5),
            ("1e-4s", Dimension::Time, 1e-4),
            ("558kPa", Dimension::Stress, 558e3),
            ("0.5MPa", Dimension::Stress, 5e5),
            ("1.6", Dimension::Dimensionless, 1.6),
            ("-3kV", Dimension::Voltage, -3e3),
        ];
        for (text, dim, want) in cases {
            let got = parse_quantity("x", text, dim).unwrap();
            assert_relative_eq!(got, want, max_relative = 1e-15);
        }
    }

    #[test]
    fn wrong_dimension_names_both() {
        let err = parse_quantity("length", "10kV", Dimension::Length).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("a voltage"), "{msg}");
        assert!(msg.contains("length is a length"), "{msg}");
    }

    #[test]
    fn rejects_garbage_and_non_finite() {
        for bad in [
            "",
            "abc",
            "mm",
            "1.2.3",
            "nan",
            "inf",
            "1e999",
            "10 parsecs",
            "1.6x",
        ] {
            assert!(
                parse_quantity("x", bad, Dimension::Length).is_err(),
                "accepted {bad:?}"
            );
        }
        assert!(parse_quantity("x", "1.6mm", Dimension::Dimensionless).is_err());
    }

    #[test]
    fn multibyte_text_is_an_error_not_a_panic() {
        // Found by tests/fuzz.rs: ".5µs" once sliced inside the 'µ'.
        assert_eq!(
            parse_quantity("t", ".5µs", Dimension::Time).unwrap(),
            0.5e-6
        );
        assert!(parse_quantity("t", "µ", Dimension::Time).is_err());
        assert!(parse_quantity("t", "nµ", Dimension::Time).is_err());
    }

    #[test]
    fn centi_only_for_lengths() {
        assert!(parse_quantity("t", "5cs", Dimension::Time).is_err());
    }

    #[test]
    fn resistances_and_conductivities() {
        let r = |t| parse_quantity("source_resistance", t, Dimension::Resistance);
        assert_eq!(r("1MOhm").unwrap(), 1e6);
        assert_eq!(r("470kΩ").unwrap(), 4.7e5);
        assert_eq!(r("10 ohm").unwrap(), 10.0);
        assert!(r("1MV").unwrap_err().to_string().contains("a voltage"));
        let s = |t| parse_quantity("leakage_conductivity", t, Dimension::Conductivity);
        assert_eq!(s("1e-14S/m").unwrap(), 1e-14);
        assert!((s("10fS/m").unwrap() / 1e-14 - 1.0).abs() < 1e-15);
        assert!((s("1pS/cm").unwrap() / 1e-10 - 1.0).abs() < 1e-15);
        assert!(s("1fS").is_err());
        // femto and pico belong to conductivities only.
        assert!(parse_quantity("t", "5fs", Dimension::Time).is_err());
    }
}
