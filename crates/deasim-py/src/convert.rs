//! Python values in, library values out, and the library's records back as Python
//! objects.
//!
//! - A case setting is a key of the case key table (`deasim.case_keys()`; `-` and `_`
//!   alike) and a value: an `int` or `float` (SI units, as a plain number in a case
//!   file) or a `str` (a unit string `"40mm"`, a name `"sine"`, a material preset or
//!   path). A `bool`, `None` or anything else is refused, naming the key.
//! - A material or study given as a dict is the TOML file it stands for: the dict is
//!   written as TOML and read by the same reader as a file, so its errors are a file's
//!   errors (unknown keys with "did you mean", ranges, positions in the generated TOML).
//! - Results are the library's serde records as JSON text, read by Python's `json`
//!   (floats in their shortest round-tripping form, so nothing is rounded on the way).

use crate::errors::{self, invalid};
use deasim::physics::material::Material;
use deasim::run::case::{CaseBuilder, RawValue};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

/// A case setting's value: a number (SI) or text.
pub fn raw_value(key: &str, value: &Bound<'_, PyAny>) -> PyResult<RawValue> {
    if value.is_instance_of::<PyBool>() {
        let expected = match deasim::run::case::canonical_key(key).as_str() {
            "lyapunov" => "expected \"estimate\", \"precise\" or \"off\", not a bool".to_string(),
            k => format!(
                "expected a number (SI units) or a string (a unit such as \"40mm\", or a name: see case_keys() for {k}), not a bool"
            ),
        };
        return Err(invalid(key, &value.to_string(), &expected));
    }
    if value.is_instance_of::<PyInt>() || value.is_instance_of::<PyFloat>() {
        return value.extract::<f64>().map(RawValue::Number).map_err(|_| {
            invalid(
                key,
                &value.to_string(),
                "is too large for a floating-point number (about 1.8e308 at most)",
            )
        });
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(RawValue::Text(s.extract::<String>()?));
    }
    // numpy scalars and other numbers.
    if let Ok(x) = value.extract::<f64>() {
        return Ok(RawValue::Number(x));
    }
    let type_name = value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    Err(invalid(
        key,
        &value.repr().map(|r| r.to_string()).unwrap_or_default(),
        &format!("expected a number (SI units) or a string such as \"40mm\", found {type_name}"),
    ))
}

/// How deeply the dicts and lists of an input may nest: deasim's files nest three
/// levels (a study's `[vary]` table of lists; a material's list of Maxwell branch
/// tables). Deeper is refused, which also refuses a dict or list that contains
/// itself (it would nest without end).
pub const MAX_DEPTH: usize = 32;

/// A Python value (dict, list, str, int, float, bool) as JSON, for a dict that stands
/// for a TOML file. `what` names the dict in errors.
pub fn to_json(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    to_json_at(value, what, 0)
}

/// [`to_json`] of a value nested `depth` levels deep.
fn to_json_at(value: &Bound<'_, PyAny>, what: &str, depth: usize) -> PyResult<Value> {
    if depth > MAX_DEPTH {
        return Err(invalid(
            what,
            "…",
            &format!("nests more than {MAX_DEPTH} dicts and lists deep (does a dict or list contain itself?); deasim's inputs nest at most three levels"),
        ));
    }
    if value.is_none() {
        return Err(invalid(
            what,
            "None",
            "a TOML file has no null: leave the key out",
        ));
    }
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if value.is_instance_of::<PyInt>() {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(Value::from(i));
        }
    }
    if value.is_instance_of::<PyInt>() || value.is_instance_of::<PyFloat>() {
        let x: f64 = value.extract()?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| invalid(what, &x.to_string(), "must be a finite number"));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Value::String(s.extract::<String>()?));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key = k
                .cast::<PyString>()
                .map_err(|_| invalid(what, &k.to_string(), "keys must be strings"))?
                .extract::<String>()?;
            let inner = format!("{what}.{key}");
            map.insert(key, to_json_at(&v, &inner, depth + 1)?);
        }
        return Ok(Value::Object(map));
    }
    // numpy arrays (and anything else with tolist(): a numpy scalar, an array of any
    // shape) as the Python values they hold.
    if !value.is_instance_of::<PyList>() && value.hasattr("tolist").unwrap_or(false) {
        if let Ok(plain) = value.call_method0("tolist") {
            if !plain.hasattr("tolist").unwrap_or(false) {
                return to_json_at(&plain, what, depth + 1);
            }
        }
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = value.try_iter()?.collect::<PyResult<_>>()?;
        return items
            .iter()
            .enumerate()
            .map(|(i, v)| to_json_at(v, &format!("{what}[{i}]"), depth + 1))
            .collect::<PyResult<Vec<Value>>>()
            .map(Value::Array);
    }
    if let Ok(x) = value.extract::<f64>() {
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| invalid(what, &x.to_string(), "must be a finite number"));
    }
    Err(invalid(
        what,
        &value.repr().map(|r| r.to_string()).unwrap_or_default(),
        "expected a dict, list, str, int, float or bool",
    ))
}

/// JSON (from [`to_json`]) as TOML text: the file a dict stands for.
pub fn toml_text(value: &Value, what: &str) -> PyResult<String> {
    fn convert(v: &Value) -> Option<toml::Value> {
        Some(match v {
            Value::Null => return None,
            Value::Bool(b) => toml::Value::Boolean(*b),
            Value::Number(n) => match n.as_i64() {
                Some(i) => toml::Value::Integer(i),
                None => toml::Value::Float(n.as_f64()?),
            },
            Value::String(s) => toml::Value::String(s.clone()),
            Value::Array(a) => toml::Value::Array(a.iter().map(convert).collect::<Option<_>>()?),
            Value::Object(o) => toml::Value::Table(
                o.iter()
                    .map(|(k, v)| Some((k.clone(), convert(v)?)))
                    .collect::<Option<_>>()?,
            ),
        })
    }
    let Some(toml::Value::Table(table)) = convert(value) else {
        return Err(invalid(what, &value.to_string(), "expected a dict"));
    };
    // A dict inside a section (a sensitivity range, `"vary": {"length": {"min": …}}`)
    // is written inline, in place: as a `[vary.length]` section after the others it
    // would move, and the order of `[vary]` is the order of a sensitivity design.
    let nested = table.values().any(|v| match v {
        toml::Value::Table(t) => t.values().any(|x| matches!(x, toml::Value::Table(_))),
        _ => false,
    });
    if nested {
        return Ok(sections_with_inline_tables(&table));
    }
    toml::to_string(&table).map_err(|e| {
        invalid(
            what,
            &value.to_string(),
            &format!("cannot be written as TOML ({e})"),
        )
    })
}

/// A key as TOML writes it: bare when it can be, else quoted.
fn toml_key(k: &str) -> String {
    if !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        k.to_string()
    } else {
        toml::Value::String(k.to_string()).to_string()
    }
}

/// A value as an inline TOML value (tables as `{ k = v, … }`, in their order).
fn inline(v: &toml::Value) -> String {
    match v {
        toml::Value::Table(t) => {
            let items: Vec<String> = t
                .iter()
                .map(|(k, x)| format!("{} = {}", toml_key(k), inline(x)))
                .collect();
            format!("{{ {} }}", items.join(", "))
        }
        toml::Value::Array(a) => {
            format!("[{}]", a.iter().map(inline).collect::<Vec<_>>().join(", "))
        }
        scalar => scalar.to_string(),
    }
}

/// A table as TOML text: its plain keys, then one `[section]` per table, each key of
/// a section in its order with tables inline.
fn sections_with_inline_tables(table: &toml::Table) -> String {
    let mut text = String::new();
    for (k, v) in table.iter().filter(|(_, v)| !v.is_table()) {
        text.push_str(&format!("{} = {}\n", toml_key(k), inline(v)));
    }
    for (k, v) in table {
        if let toml::Value::Table(t) = v {
            text.push_str(&format!("[{}]\n", toml_key(k)));
            for (k2, v2) in t {
                text.push_str(&format!("{} = {}\n", toml_key(k2), inline(v2)));
            }
        }
    }
    text
}

/// The message of an error in the TOML text written for a dict named `what`: the
/// dict's name for the file's, and each "line L, column C: " of the generated text
/// (which the user never saw) replaced by the key written on that line
/// (`maxwell[0].relaxation_time: `), so that every message names its key.
pub fn dict_error(e: deasim::Error, file: &str, what: &str, text: &str) -> PyErr {
    let message = crate::errors::message(&e).replace(file, what);
    let mut out = String::with_capacity(message.len());
    let mut rest = message.as_str();
    while let Some(i) = rest.find("line ") {
        out.push_str(&rest[..i]);
        let tail = &rest[i + 5..];
        match position(tail) {
            Some((line, next)) => {
                // Named unless the message names it already ("unknown key 'densty'"),
                // when only its table is ("baseline: unknown key 'durration'").
                if let Some(key) = key_on_line(text, line) {
                    let (table, last) = key.rsplit_once('.').unwrap_or(("", &key));
                    let named = if next.contains(&format!("'{last}'")) {
                        table
                    } else {
                        &key
                    };
                    if !named.is_empty() {
                        out.push_str(named);
                        out.push_str(": ");
                    }
                }
                rest = next;
            }
            None => {
                out.push_str("line ");
                rest = tail;
            }
        }
    }
    out.push_str(rest);
    crate::errors::DeasimError::new_err(crate::errors::python_words(&out))
}

/// "L, column C: rest" → (L, rest).
fn position(tail: &str) -> Option<(usize, &str)> {
    let digits = |t: &str| t.find(|c: char| !c.is_ascii_digit()).unwrap_or(t.len());
    let n = digits(tail);
    let line: usize = tail[..n].parse().ok()?;
    let c = tail[n..].strip_prefix(", column ")?;
    let m = digits(c);
    (m > 0).then_some(())?;
    Some((line, c[m..].strip_prefix(": ")?))
}

/// The dotted key written on line `line` (from 1) of a generated TOML text: its
/// table's header (`[baseline]`, `[[maxwell]]` counted as `maxwell[i]`) and its key.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?.trim();
    let key = here.split('=').next()?.trim().trim_matches('"');
    let mut table = String::new();
    for (i, l) in lines[..line - 1].iter().enumerate().rev() {
        let l = l.trim();
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let index = lines[..i].iter().filter(|x| x.trim() == l).count();
            table = format!("{name}[{index}].");
            break;
        }
        if let Some(name) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            table = format!("{name}.");
            break;
        }
    }
    if here.starts_with('[') {
        return Some(here.trim_matches(|c| c == '[' || c == ']').to_string());
    }
    Some(format!("{table}{key}"))
}

/// A material: a preset name or file path (`str`), or a dict of a material file's keys.
pub fn material(value: &Bound<'_, PyAny>) -> PyResult<Material> {
    if let Ok(s) = value.cast::<PyString>() {
        return Material::resolve(&s.extract::<String>()?).map_err(errors::input);
    }
    if value.is_instance_of::<PyDict>() {
        let text = toml_text(&to_json(value, "material")?, "material")?;
        return Material::from_toml_str(&text, "material dict")
            .map_err(|e| dict_error(e, "<material>", "material dict", &text));
    }
    Err(invalid(
        "material",
        &value.repr().map(|r| r.to_string()).unwrap_or_default(),
        "expected a preset name, a path to a material TOML file, or a dict of its keys",
    ))
}

/// The case of `settings` (a dict: key → value, in order), on top of the case file
/// `config` when given (as `simulate --config FILE --key value`).
pub fn case_builder(settings: &Bound<'_, PyDict>, config: Option<&str>) -> PyResult<CaseBuilder> {
    let mut b = CaseBuilder::new();
    if let Some(path) = config {
        b.merge_toml_file(std::path::Path::new(path))
            .map_err(errors::input)?;
    }
    let mut seen: Vec<(String, String)> = Vec::new();
    let names: Vec<String> = settings.keys().iter().map(|k| k.to_string()).collect();
    if let Some((film, half)) =
        deasim::run::case::keys::twins_given(names.iter().map(String::as_str))
    {
        return Err(invalid(
            film,
            &settings
                .iter()
                .find(|(k, _)| deasim::run::case::canonical_key(&k.to_string()) == film)
                .map(|(_, v)| v.to_string())
                .unwrap_or_default(),
            &format!("'{half}' is given too, and they are one setting ({film} = 2 x {half}, the whole film's against the one-eighth model's): give one of them"),
        ));
    }
    for (k, v) in settings.iter() {
        let key = k
            .cast::<PyString>()
            .map_err(|_| invalid("case", &k.to_string(), "keys must be strings"))?
            .extract::<String>()?;
        let canonical = deasim::run::case::canonical_key(&key);
        if let Some((first, _)) = seen.iter().find(|(_, c)| *c == canonical) {
            return Err(invalid(
                &key,
                &v.repr().map(|r| r.to_string()).unwrap_or_default(),
                &format!("'{key}' and '{first}' are one key spelt two ways (keys are read without regard to case or - and _): give it once"),
            ));
        }
        seen.push((key.clone(), canonical));
        if deasim::run::case::canonical_key(&key) == "material" && !v.is_instance_of::<PyString>() {
            b.set_material(material(&v)?);
            continue;
        }
        b.set(&key, &raw_value(&key, &v)?, None)
            .map_err(errors::input)?;
    }
    Ok(b)
}

/// A serde record as a Python object (dicts, lists, floats, ints, str, None), through
/// its JSON text.
pub fn to_python<'py>(
    py: Python<'py>,
    record: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(record).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!("cannot encode a record: {e}"))
    })?;
    py.import("json")?.call_method1("loads", (text,))
}
