//! The module order of every crate of the workspace (the science library, the study
//! engine, the figures, the binary and the Python module): no import circles, and
//! in the science library six layers, each using only those below it.
//!
//! Every file under `src/` is parsed (with `syn`); its `crate::…` references — in
//! `use` items, in paths in code, and in the tokens of macro calls (`format!(…,
//! crate::base::error::number(x))`) — are edges from the file's module to the module
//! it names. Items under `#[cfg(test)]` are skipped (unit tests may reach anywhere),
//! and so are doc comments (an intra-doc link is a mention, not a dependency).
//!
//! Nodes are the **top-level modules** of a crate (`material/file.rs` belongs to
//! `material`) — in the science library, whose top level is its layers, the modules
//! of a layer (`physics::material`): inside a module folder, `mod.rs` re-exporting its
//! submodules' types and the submodules using the traits of `mod.rs` is the normal
//! shape of a Rust module, not a layering fault. The tests assert the graph is
//! acyclic (printing a cycle when it is not) and that the library's layers are
//! ordered; run with `--nocapture` to print the order.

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

/// Collects the paths named after `crate::`: their first two segments
/// (`crate::run::case::Case` → `["run", "case"]`).
#[derive(Default)]
struct Refs {
    paths: BTreeSet<Vec<String>>,
}

impl Refs {
    /// Records a path (its first two segments).
    fn insert(&mut self, segments: impl IntoIterator<Item = String>) {
        let path: Vec<String> = segments.into_iter().take(2).collect();
        if !path.is_empty() {
            self.paths.insert(path);
        }
    }

    /// `crate :: a (:: b)` sequences in a token stream (macro arguments).
    fn tokens(&mut self, tokens: proc_macro2::TokenStream) {
        use proc_macro2::TokenTree;
        let tt: Vec<TokenTree> = tokens.into_iter().collect();
        // The identifier after `:: ` at position i (a `:` `:` pair, then an ident).
        let ident_after = |i: usize| match (tt.get(i), tt.get(i + 1), tt.get(i + 2)) {
            (Some(TokenTree::Punct(a)), Some(TokenTree::Punct(b)), Some(TokenTree::Ident(m)))
                if a.as_char() == ':' && b.as_char() == ':' =>
            {
                Some(m.to_string())
            }
            _ => None,
        };
        for (i, t) in tt.iter().enumerate() {
            match t {
                TokenTree::Group(g) => self.tokens(g.stream()),
                TokenTree::Ident(id) if id == "crate" => {
                    if let Some(first) = ident_after(i + 1) {
                        self.insert(std::iter::once(first).chain(ident_after(i + 4)));
                    }
                }
                _ => {}
            }
        }
    }

    /// The paths a `use` tree below `crate` names, after `prefix`.
    fn use_tree(&mut self, prefix: &[String], tree: &syn::UseTree) {
        let with = |ident: &syn::Ident| {
            let mut p = prefix.to_vec();
            p.push(ident.to_string());
            p
        };
        match tree {
            syn::UseTree::Path(p) => self.use_tree(&with(&p.ident), &p.tree),
            syn::UseTree::Name(n) => self.insert(with(&n.ident)),
            syn::UseTree::Rename(r) => self.insert(with(&r.ident)),
            syn::UseTree::Group(g) => g.items.iter().for_each(|t| self.use_tree(prefix, t)),
            syn::UseTree::Glob(_) => panic!("`use crate::*` hides the module graph"),
        }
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
                self.use_tree(&[], &p.tree);
            }
        }
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let mut seg = path.segments.iter();
        if seg.next().is_some_and(|first| first.ident == "crate") {
            self.insert(seg.map(|s| s.ident.to_string()));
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

/// The module graph of the crate whose sources are in `src`: module → the modules it
/// uses. A module is a path of `depth` segments below the crate root (`material` at
/// depth 1; `physics::material` at depth 2, for a crate whose top level is layers).
fn module_graph(src: &Path, depth: usize) -> BTreeMap<String, BTreeSet<String>> {
    let src = src.to_path_buf();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in rust_files(&src) {
        let rel = file.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel
            .components()
            .map(|c| {
                c.as_os_str()
                    .to_string_lossy()
                    .trim_end_matches(".rs")
                    .to_string()
            })
            .collect();
        // The crate root, and a layer's own `mod.rs` (which only declares modules).
        if parts.len() < depth || (parts.len() == depth && parts[depth - 1] == "mod") {
            continue;
        }
        let node = parts[..depth].join("::");
        if node == "lib" || node == "main" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let ast = syn::parse_file(&text)
            .unwrap_or_else(|e| panic!("{}: does not parse: {e}", file.display()));
        let mut refs = Refs::default();
        refs.visit_file(&ast);
        let deps = graph.entry(node.clone()).or_default();
        for path in refs.paths {
            // `crate::Error` and the like name an item the crate root re-exports (from
            // a module whose own edges are counted), not a module.
            if path[0].starts_with(char::is_uppercase) {
                continue;
            }
            assert!(
                path.len() >= depth,
                "{}: `crate::{}` names a layer; name the module",
                file.display(),
                path.join("::")
            );
            let dep = path[..depth].join("::");
            if dep != node {
                deps.insert(dep);
            }
        }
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

/// The `src` folders of the workspace's crates other than the science library: the
/// study engine, the figures, the binary and the Python module. (Between crates, cargo
/// itself refuses a circle.)
const CRATES: [&str; 4] = ["deasim-study", "deasim-plot", "deasim-cli", "deasim-py"];

/// The science library's layers, lowest first: a module may use only modules of its
/// own layer (without a circle) and of the layers before it.
const LAYERS: [&str; 6] = ["base", "numerics", "physics", "run", "analysis", "design"];

/// Modules held to a lower floor than their layer's: the generic NSGA-II and the
/// parameter spaces it searches import no physics and no runs (base, numerics and
/// each other only).
const GENERIC: [&str; 2] = ["design::pareto", "design::space"];

#[test]
fn modules_form_no_import_circle() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for name in CRATES {
        println!("{name}:");
        check_acyclic(&module_graph(&crates.join(name).join("src"), 1));
    }
}

#[test]
fn the_library_s_layers_are_ordered() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let graph = module_graph(&src, 2);
    let rank = |module: &str| {
        let layer = module.split("::").next().unwrap();
        LAYERS
            .iter()
            .position(|l| *l == layer)
            .unwrap_or_else(|| panic!("{module}: not in a layer of {LAYERS:?}"))
    };
    let mut wrong = Vec::new();
    for (node, deps) in &graph {
        for dep in deps {
            if rank(dep) > rank(node) {
                wrong.push(format!("{node} uses crate::{dep}, a higher layer"));
            }
            if GENERIC.contains(&node.as_str()) && rank(dep) > 1 && !GENERIC.contains(&dep.as_str())
            {
                wrong.push(format!("{node} is generic but uses crate::{dep}"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "layering faults:\n  {}",
        wrong.join("\n  ")
    );
    println!("deasim (layers, lowest first):");
    for (k, layer) in LAYERS.iter().enumerate() {
        let modules: Vec<&str> = graph
            .keys()
            .filter(|m| rank(m) == k)
            .map(|m| &m[layer.len() + 2..])
            .collect();
        println!("  {layer}: {}", modules.join(", "));
    }
    check_acyclic(&graph);
}

/// Asserts `graph` has no circle and that every edge points at one of its modules;
/// prints its layers (lowest first).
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
        println!("  order {k}: {}", layer.join(", "));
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
    let got: Vec<String> = refs.paths.iter().map(|p| p.join("::")).collect();
    assert_eq!(got, ["a::X", "b", "c::Y", "d::g", "e::h"]);
    let g: BTreeMap<String, BTreeSet<String>> = [("x", "y"), ("y", "x")]
        .iter()
        .map(|(a, b)| (a.to_string(), BTreeSet::from([b.to_string()])))
        .collect();
    assert_eq!(find_cycle(&g).unwrap(), ["x", "y", "x"]);
}
