//! The manual's table of case keys (docs/reference/case-keys.md) is the key table ([`deasim::run::case::keys::KEYS`]),
//! so the documentation cannot drift from the flags, file keys and columns.

#[test]
fn the_manual_lists_every_case_key_as_the_key_table_does() {
    let readme = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/reference/case-keys.md"
    ))
    .expect("docs/reference/case-keys.md");
    let table = deasim::run::case::keys::markdown_table();
    assert!(
        readme.contains(&table),
        "docs/reference/case-keys.md's case-key table differs from deasim::run::case::keys::markdown_table(); paste this:\n{table}"
    );
}
