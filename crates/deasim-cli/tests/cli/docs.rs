//! The documentation's generated parts against the binary: docs/errors.md's
//! catalogue of every message is what `docs/gen-errors.sh` prints now.

use std::path::Path;

#[test]
fn the_error_catalogue_is_the_binarys() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::process::Command::new("bash")
        .arg(root.join("docs/gen-errors.sh"))
        .arg(env!("CARGO_BIN_EXE_deasim"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let catalogue = String::from_utf8(out.stdout).unwrap();
    let text = std::fs::read_to_string(root.join("docs/errors.md")).unwrap();
    let page = text
        .split_once("## Every message")
        .expect("docs/errors.md has its catalogue")
        .1;
    let stale: Vec<&str> = catalogue
        .lines()
        .filter(|l| l.starts_with("| `") && !page.lines().any(|p| p == *l))
        .collect();
    assert!(
        stale.is_empty(),
        "docs/errors.md lacks these lines of `bash docs/gen-errors.sh target/release/deasim` (regenerate its table):\n{}",
        stale.join("\n")
    );
    let rows = |t: &str| t.lines().filter(|l| l.starts_with("| `")).count();
    assert_eq!(
        rows(page),
        rows(&catalogue),
        "the catalogue has rows the binary no longer prints"
    );
}
