//! The modules of every crate of the workspace form a layered order: no import
//! circles (the science library, the study engine, the figures and the binary).
//!
//! Every file under `src/` is parsed (with `syn`); its `crate::<module>` references —
//! in `use` items, in paths in code, and in the tokens of macro calls (`format!(…,
//! crate::error::number(x))`) — are edges from the file's top-level module to
//! `<module>`. Items under `#[cfg(test)]` are skipped (unit tests may reach anywhere),
//! and so are doc comments (an intra-doc link is a mention, not a dependency).
//!
//! Nodes are the **top-level modules** (`material/file.rs` belongs to `material`):
//! inside a module folder, `mod.rs` re-exporting its submodules' types and the
//! submodules using the traits of `mod.rs` is the normal shape of a Rust module, not
//! a layering fault. The test asserts the graph is acyclic and prints a cycle when it
//! is not; [`layers`] prints the order (lowest layer first) with `--nocapture`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use syn::visit::Visit;

/// The `.rs` files under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Whether `attrs` hold `#[cfg(test)]` (or a `cfg(all(test, …))`).
fn is_test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg") && {
            let tokens = a.meta.require_list().map(|l| l.tokens.to_string());
            tokens.is_ok_and(|t| t == "test" || t.starts_with("all (test"))
        }
    })
}

/// Collects the modules named after `crate::`.
#[derive(Default)]
struct Refs {
    modules: BTreeSet<String>,
}

impl Refs {
    /// `crate :: name` sequences in a token stream (macro arguments).
    fn tokens(&mut self, tokens: proc_macro2::TokenStream) {
        use proc_macro2::TokenTree;
        let tt: Vec<TokenTree> = tokens.into_iter().collect();
        for (i, t) in tt.iter().enumerate() {
            match t {
                TokenTree::Group(g) => self.tokens(g.stream()),
                TokenTree::Ident(id) if id == "crate" => {
                    if let (
                        Some(TokenTree::Punct(a)),
                        Some(TokenTree::Punct(b)),
                        Some(TokenTree::Ident(m)),
                    ) = (tt.get(i + 1), tt.get(i + 2), tt.get(i + 3))
                    {
                        if a.as_char() == ':' && b.as_char() == ':' {
                            self.modules.insert(m.to_string());
                        }
                    }
                }
                _ => {}
            }
        }
    }

    /// The modules a `use` tree starting at `crate` names.
    fn use_tree(&mut self, tree: &syn::UseTree) {
        match tree {
            syn::UseTree::Path(p) => self.modules.insert(p.ident.to_string()),
            syn::UseTree::Name(n) => self.modules.insert(n.ident.to_string()),
            syn::UseTree::Rename(r) => self.modules.insert(r.ident.to_string()),
            syn::UseTree::Group(g) => {
                g.items.iter().for_each(|t| self.use_tree(t));
                true
            }
            syn::UseTree::Glob(_) => panic!("`use crate::*` hides the module graph"),
        };
    }
}

impl<'ast> Visit<'ast> for Refs {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        let attrs: &[syn::Attribute] = match item {
            syn::Item::Mod(m) => &m.attrs,
            syn::Item::Fn(f) => &f.attrs,
            syn::Item::Impl(i) => &i.attrs,
            syn::Item::Use(u) => &u.attrs,
            syn::Item::Const(c) => &c.attrs,
            syn::Item::Static(s) => &s.attrs,
            syn::Item::Struct(s) => &s.attrs,
            syn::Item::Enum(e) => &e.attrs,
            syn::Item::Trait(t) => &t.attrs,
            syn::Item::Type(t) => &t.attrs,
            syn::Item::Macro(m) => &m.attrs,
            _ => &[],
        };
        if !is_test_only(attrs) {
            syn::visit::visit_item(self, item);
        }
    }

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        if !is_test_only(&f.attrs) {
            syn::visit::visit_impl_item_fn(self, f);
        }
    }

    fn visit_item_use(&mut self, u: &'ast syn::ItemUse) {
        if let syn::UseTree::Path(p) = &u.tree {
            if p.ident == "crate" {
                self.use_tree(&p.tree);
            }
        }
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let mut seg = path.segments.iter();
        if let (Some(first), Some(second)) = (seg.next(), seg.next()) {
            if first.ident == "crate" {
                self.modules.insert(second.ident.to_string());
            }
        }
        syn::visit::visit_path(self, path);
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        self.visit_path(&mac.path);
        self.tokens(mac.tokens.clone());
    }

    fn visit_attribute(&mut self, _: &'ast syn::Attribute) {
        // Doc comments and other attributes: no dependencies.
    }
}

/// The module graph of the crate whose sources are in `src`: top-level module → the
/// modules it uses.
fn module_graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let src = src.to_path_buf();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in rust_files(&src) {
        let rel = file.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let node = first.trim_end_matches(".rs").to_string();
        if node == "lib" || node == "main" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let ast = syn::parse_file(&text)
            .unwrap_or_else(|e| panic!("{}: does not parse: {e}", file.display()));
        let mut refs = Refs::default();
        refs.visit_file(&ast);
        let deps = graph.entry(node.clone()).or_default();
        // `crate::Error` and the like name an item the crate root re-exports (from
        // a module whose own edges are counted), not a module.
        deps.extend(
            refs.modules
                .into_iter()
                .filter(|m| *m != node && !m.starts_with(char::is_uppercase)),
        );
    }
    graph
}

/// A cycle of `graph`, as a path whose first and last node are the same.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // Depth-first search; colour 1 = on the stack, 2 = done.
    fn dfs(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        colour: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        colour.insert(node.to_string(), 1);
        stack.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            match colour.get(next.as_str()) {
                Some(1) => {
                    let start = stack.iter().position(|n| n == next).unwrap();
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = dfs(next, graph, colour, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        colour.insert(node.to_string(), 2);
        None
    }
    let mut colour = BTreeMap::new();
    for node in graph.keys() {
        if !colour.contains_key(node.as_str()) {
            if let Some(c) = dfs(node, graph, &mut colour, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

/// Layers of an acyclic graph: layer 0 uses nothing, layer k only layers < k.
fn layers(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    let mut level: BTreeMap<&str, usize> = BTreeMap::new();
    while level.len() < graph.len() {
        for (node, deps) in graph {
            if level.contains_key(node.as_str()) {
                continue;
            }
            if deps.iter().all(|d| level.contains_key(d.as_str())) {
                let l = deps
                    .iter()
                    .map(|d| level[d.as_str()] + 1)
                    .max()
                    .unwrap_or(0);
                level.insert(node, l);
            }
        }
    }
    let mut out = vec![Vec::new(); level.values().max().map_or(0, |m| m + 1)];
    for (node, l) in level {
        out[l].push(node.to_string());
    }
    out
}

/// The `src` folders of the workspace's crates: this library, the study engine, the
/// figures, the binary and the Python module. (Between crates, cargo itself refuses a
/// circle.)
const CRATES: [&str; 5] = [
    "deasim",
    "deasim-study",
    "deasim-plot",
    "deasim-cli",
    "deasim-py",
];

#[test]
fn modules_form_no_import_circle() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for name in CRATES {
        println!("{name}:");
        check_acyclic(&module_graph(&crates.join(name).join("src")));
    }
}

fn check_acyclic(graph: &BTreeMap<String, BTreeSet<String>>) {
    // Every edge points at a module of the crate (a typo'd path would not compile,
    // but a name the test misreads would hide an edge).
    for (node, deps) in graph {
        for d in deps {
            assert!(graph.contains_key(d), "{node} → {d}: not a module");
        }
    }
    if let Some(cycle) = find_cycle(graph) {
        let why: Vec<String> = cycle
            .windows(2)
            .map(|w| format!("{} uses crate::{}", w[0], w[1]))
            .collect();
        panic!(
            "import circle: {}\n  ({})",
            cycle.join(" → "),
            why.join("; ")
        );
    }
    for (k, layer) in layers(graph).iter().enumerate() {
        println!("  layer {k}: {}", layer.join(", "));
    }
}

#[test]
fn the_graph_reader_sees_every_kind_of_reference() {
    let text = r#"
        use crate::a::X;
        use crate::{b, c::Y};
        fn f() { crate::d::g(); let s = format!("{}", crate::e::h()); }
        /// [`crate::z`] is only a mention.
        struct S;
        #[cfg(test)]
        mod tests { use crate::t::T; }
    "#;
    let mut refs = Refs::default();
    refs.visit_file(&syn::parse_file(text).unwrap());
    let got: Vec<&str> = refs.modules.iter().map(String::as_str).collect();
    assert_eq!(got, ["a", "b", "c", "d", "e"]);
    let g: BTreeMap<String, BTreeSet<String>> = [("x", "y"), ("y", "x")]
        .iter()
        .map(|(a, b)| (a.to_string(), BTreeSet::from([b.to_string()])))
        .collect();
    assert_eq!(find_cycle(&g).unwrap(), ["x", "y", "x"]);
}
