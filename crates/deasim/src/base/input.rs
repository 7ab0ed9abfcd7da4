//! Reading the user's input files, bounded.
//!
//! Every text input (case, study and material TOML files, a study's `cases.csv`)
//! goes through [`read_text`]: it refuses what is not a regular file (a device such
//! as `/dev/zero`, a FIFO that would block) and a file larger than a limit *before*
//! reading it whole, so no input exhausts the machine or hangs. Not-found and
//! not-UTF-8 are named as such.

use crate::base::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// Largest input text file accepted by default: 16 MiB (a 151-case `cases.csv`
/// is ≈ 60 kB; an 18,000-case factorial ≈ 7 MB).
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a UTF-8 text file of at most `limit` bytes.
///
/// Reads at most `limit + 1` bytes, so endless inputs (`/dev/zero`, a FIFO that
/// never closes early) stop at the limit.
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    let file_err = |message: String| Error::File {
        path: path.to_path_buf(),
        message,
    };
    // stat first: opening a FIFO would block until a writer comes, and a device is
    // no input file (/dev/zero never ends).
    if let Ok(m) = std::fs::metadata(path) {
        if m.is_dir() {
            return Err(file_err("is a folder, not a file".to_string()));
        }
        if !m.is_file() {
            return Err(file_err(
                "not a regular file (a device, FIFO or socket); give a file".to_string(),
            ));
        }
    }
    let file = std::fs::File::open(path).map_err(|e| {
        file_err(match e.kind() {
            std::io::ErrorKind::NotFound => "file not found".to_string(),
            std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
            _ => e.to_string(),
        })
    })?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(file_err("is a folder, not a file".to_string()));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| file_err(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(file_err(format!(
            "larger than the input limit of {} bytes ({} MiB); this is not a deasim input file",
            limit,
            limit / (1024 * 1024)
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        file_err(format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The closest of `candidates` to `key`, if it is close enough to be a typo: the
/// smallest Levenshtein distance (`strsim::levenshtein`, in characters), at most
/// max(2, ⌊len/3⌋) of the candidate's length; the first candidate wins a tie.
pub fn suggest<'a>(key: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(key, c), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// "line L, column C" (both from 1, the column in characters) of byte `offset` in
/// `text`.
fn position(text: &str, offset: usize) -> String {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {col}")
}

/// A TOML error on one line: "line L, column C: message" (the position of the
/// error's span, as toml reports it).
pub(crate) fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let mut message = e.message().trim().replace('\n', "; ");
    // toml's words for a whole number beyond 64 bits.
    if message.contains("as i128") {
        let number = e.span().map_or("", |s| text.get(s).unwrap_or(""));
        message = format!(
            "the whole number {number} is too large (the largest TOML integer is 9223372036854775807)"
        );
    }
    match e.span() {
        Some(span) => format!("{}: {message}", position(text, span.start)),
        None => message,
    }
}

/// "VALUE: expected a whole number >= 0", for a TOML value given where a count is:
/// a float with a whole value (`1e9`, `64.0`) is told to drop its point or exponent.
pub(crate) fn not_a_count(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(f) if *f >= 0.0 && f.fract() == 0.0 && *f < 1e19 => format!(
            "{value}: expected a whole number >= 0, written without a decimal point or exponent ({})",
            *f as u64
        ),
        _ => format!("{value}: expected a whole number >= 0"),
    }
}

/// Parses a TOML text into a table, refusing two keys of one table that differ only
/// in case or in `-` against `_` (`voltage` and `Voltage`, `output_step` and
/// `output-step`): deasim reads both as one key, so one of them would be silently
/// dropped. The error is "line L, column C: message", naming both keys and lines.
pub(crate) fn parse_toml(text: &str) -> std::result::Result<toml::Table, String> {
    let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
    if let Ok(doc) = toml::de::DeTable::parse(text) {
        same_key_twice(text, doc.get_ref())?;
    }
    Ok(table)
}

/// [`parse_toml`]'s check of one table and every table under it.
fn same_key_twice(text: &str, table: &toml::de::DeTable<'_>) -> std::result::Result<(), String> {
    use toml::de::DeValue;
    fn within(text: &str, value: &DeValue<'_>) -> std::result::Result<(), String> {
        match value {
            DeValue::Table(t) => same_key_twice(text, t),
            DeValue::Array(items) => items.iter().try_for_each(|v| within(text, v.get_ref())),
            _ => Ok(()),
        }
    }
    let keys: Vec<_> = table.keys().collect();
    let spelt = |k: &str| k.to_lowercase().replace('-', "_");
    for (i, k) in keys.iter().enumerate() {
        if let Some(first) = keys[..i]
            .iter()
            .find(|f| spelt(f.get_ref()) == spelt(k.get_ref()))
        {
            return Err(format!(
                "{}: '{}' is the key '{}' of {} spelt another way (deasim reads keys without regard to case or - and _); keep one of them",
                position(text, k.span().start),
                k.get_ref(),
                first.get_ref(),
                position(text, first.span().start),
            ));
        }
    }
    table.values().try_for_each(|v| within(text, v.get_ref()))
}

/// "line L, column C: " of the first appearance of `key` as a key of `text` (in
/// document order, in any table), from the spans of toml's own parse; empty when
/// the text does not parse or has no such key.
pub(crate) fn locate(text: &str, key: &str) -> String {
    /// The span of the first key named `key`, depth first in document order.
    fn find(table: &toml::de::DeTable<'_>, key: &str) -> Option<std::ops::Range<usize>> {
        table.iter().find_map(|(k, v)| {
            if k.get_ref().as_ref() == key {
                Some(k.span())
            } else {
                find_value(v.get_ref(), key)
            }
        })
    }
    fn find_value(value: &toml::de::DeValue<'_>, key: &str) -> Option<std::ops::Range<usize>> {
        match value {
            toml::de::DeValue::Table(t) => find(t, key),
            toml::de::DeValue::Array(a) => a.iter().find_map(|v| find_value(v.get_ref(), key)),
            _ => None,
        }
    }
    toml::de::DeTable::parse(text)
        .ok()
        .and_then(|t| find(t.get_ref(), key))
        .map(|span| format!("{}: ", position(text, span.start)))
        .unwrap_or_default()
}

/// "line L, column C: " of a value in a TOML text, from toml's own spans: the first
/// value of `key` in the table at `table` (keys from the root, with the index of an
/// array-of-tables entry: `[("cases", Some(1))]` is the second `[[cases]]`) for which
/// `is_value` holds — an element when the value is an array — else the key itself;
/// empty when the text does not parse or has no such key. A key written with `-`
/// matches `key` written with `_`.
pub(crate) fn locate_value(
    text: &str,
    table: &[(&str, Option<usize>)],
    key: &str,
    is_value: &dyn Fn(&toml::de::DeValue<'_>) -> bool,
) -> String {
    use toml::de::{DeTable, DeValue};
    fn child<'t, 'i>(t: &'t DeTable<'i>, name: &str) -> Option<&'t DeValue<'i>> {
        t.iter()
            .find(|(k, _)| k.get_ref().as_ref() == name)
            .map(|(_, v)| v.get_ref())
    }
    let Ok(root) = DeTable::parse(text) else {
        return String::new();
    };
    let mut at: &DeTable<'_> = root.get_ref();
    for (name, index) in table {
        let next = match (child(at, name), index) {
            (Some(DeValue::Table(t)), None) => Some(t),
            (Some(DeValue::Array(a)), Some(i)) => match a.get(*i).map(|v| v.get_ref()) {
                Some(DeValue::Table(t)) => Some(t),
                _ => None,
            },
            _ => None,
        };
        let Some(next) = next else {
            return String::new();
        };
        at = next;
    }
    let Some((k, v)) = at
        .iter()
        .find(|(k, _)| k.get_ref().replace('-', "_") == key)
    else {
        return String::new();
    };
    let span = match v.get_ref() {
        DeValue::Array(items) => items
            .iter()
            .find(|x| is_value(x.get_ref()))
            .map(|x| x.span()),
        value if is_value(value) => Some(v.span()),
        _ => None,
    }
    .unwrap_or_else(|| k.span());
    format!("{}: ", position(text, span.start))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_fifos_and_large_files_are_refused() {
        let err = read_text(Path::new("/dev/zero"), 1024)
            .unwrap_err()
            .to_string();
        assert!(err.contains("not a regular file"), "{err}");
        // A FIFO is refused without opening it (opening would wait for a writer).
        let fifo = std::env::temp_dir().join(format!("deasim-fifo-{}", std::process::id()));
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let err = read_text(&fifo, 1024).unwrap_err().to_string();
            assert!(err.contains("not a regular file"), "{err}");
            let _ = std::fs::remove_file(&fifo);
        }
        // A regular file over the limit.
        let big = std::env::temp_dir().join(format!("deasim-big-{}", std::process::id()));
        std::fs::write(&big, vec![b'a'; 2048]).unwrap();
        let err = read_text(&big, 1024).unwrap_err().to_string();
        assert!(err.contains("larger than the input limit"), "{err}");
        let _ = std::fs::remove_file(&big);
    }

    #[test]
    fn missing_folder_and_binary_are_named() {
        let err = read_text(Path::new("/no/such/file.toml"), 1024).unwrap_err();
        assert!(err.to_string().contains("file not found"), "{err}");
        let err = read_text(Path::new("/"), 1024).unwrap_err();
        assert!(err.to_string().contains("is a folder"), "{err}");
        let dir = std::env::temp_dir().join(format!("deasim-input-{}", std::process::id()));
        std::fs::write(&dir, [0x66, 0xff, 0x00]).unwrap();
        let err = read_text(&dir, 1024).unwrap_err();
        assert!(err.to_string().contains("not UTF-8"), "{err}");
        std::fs::write(&dir, "a = 1\n").unwrap();
        assert_eq!(read_text(&dir, 1024).unwrap(), "a = 1\n");
        let _ = std::fs::remove_file(&dir);
    }

    #[test]
    fn keys_are_located_by_their_span() {
        let text = "a = 1\n  \"b\" = 2\n[t]\nc = 3\ns = \"c = 4\"\n";
        assert_eq!(locate(text, "a"), "line 1, column 1: ");
        assert_eq!(locate(text, "b"), "line 2, column 3: ");
        assert_eq!(locate(text, "c"), "line 4, column 1: ");
        assert_eq!(locate(text, "zz"), "");
        assert_eq!(locate("a = ", "a"), "");
        let e = toml::from_str::<toml::Table>("x = 1\ny = ").unwrap_err();
        assert!(toml_error("x = 1\ny = ", &e).starts_with("line 2, column "));
    }

    #[test]
    fn suggestions_need_a_close_candidate() {
        let keys = ["thickness", "length", "dt"];
        assert_eq!(suggest("thicknes", &keys), Some("thickness"));
        assert_eq!(suggest("lenght", &keys), Some("length"));
        assert_eq!(suggest("d", &keys), Some("dt"));
        assert_eq!(suggest("frequency", &keys), None);
    }

    #[test]
    fn values_are_located_in_their_table() {
        let text = "v = 1\n[vary]\nvoltage = [\"1kV\", \"5 kv\"]\noutput-step = 2\n[[cases]]\nw = \"a\"\n[[cases]]\nw = \"b\"\n";
        let is = |want: &'static str| move |d: &toml::de::DeValue<'_>| matches!(d, toml::de::DeValue::String(s) if s.as_ref() == want);
        let vary = [("vary", None)];
        assert_eq!(
            locate_value(text, &vary, "voltage", &is("5 kv")),
            "line 3, column 19: "
        );
        // Not found as written: the key.
        assert_eq!(
            locate_value(text, &vary, "voltage", &is("9kV")),
            "line 3, column 1: "
        );
        assert_eq!(
            locate_value(text, &vary, "output_step", &|_| true),
            "line 4, column 15: "
        );
        assert_eq!(
            locate_value(text, &[("cases", Some(1))], "w", &is("b")),
            "line 8, column 5: "
        );
        assert_eq!(locate_value(text, &[("cases", Some(2))], "w", &is("b")), "");
        assert_eq!(locate_value(text, &vary, "v", &|_| true), "");
        assert_eq!(locate_value("[vary", &vary, "v", &|_| true), "");
    }
}
