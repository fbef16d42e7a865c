//! The layers of the workspace (ARCHITECTURE.md) as its crates declare them: the kernel and
//! the oracles depend on no crate of the workspace; the page writing on none either; the
//! scene layer on the kernel and the page writing (the oracles only in its tests, for the
//! closed forms its derivations are held to); verification, the study and the bench on the
//! scene layer, the page writing and the oracles, never on each other. Cargo refuses an import
//! a crate does not declare; this test refuses a declaration the layers do not allow, so a new
//! edge between the products is a change to this table, not a line slipped into a Cargo.toml.
//!
//! Inside a crate no two files depend on each other, directly or around a circle
//! ([`files`]: the graph of which file names what another defines).

mod files;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Each member, the workspace crates its `[dependencies]` may name, and those its
/// `[dev-dependencies]` may name besides.
const LAYERS: [(&str, &[&str], &[&str]); 7] = [
    ("kernel", &[], &[]),
    ("oracles", &[], &[]),
    ("validation/pages", &[], &[]),
    (
        "validation/scene",
        &["dem-kernel", "dem-pages"],
        &["dem-oracles"],
    ),
    (
        "validation/verify",
        &["dem-kernel", "dem-oracles", "dem-pages", "dem-scene"],
        &[],
    ),
    (
        "validation/study",
        &["dem-kernel", "dem-oracles", "dem-pages", "dem-scene"],
        &[],
    ),
    (
        "validation/bench",
        &["dem-kernel", "dem-pages", "dem-scene"],
        &[],
    ),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn manifest(dir: &Path) -> toml::Table {
    let path = dir.join("Cargo.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.parse()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The workspace crates (`dem-*`) a manifest's table `section` names.
fn workspace_deps(manifest: &toml::Table, section: &str) -> BTreeSet<String> {
    manifest
        .get(section)
        .and_then(|t| t.as_table())
        .map(|t| {
            t.keys()
                .filter(|k| k.starts_with("dem-"))
                .cloned()
                .collect()
        })
        .unwrap_or_default()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

#[test]
fn each_crate_declares_only_the_layers_below_it() {
    let workspace = manifest(&root());
    let members: BTreeSet<String> = workspace["workspace"]["members"]
        .as_array()
        .expect("a member list")
        .iter()
        .map(|m| m.as_str().expect("a path").to_string())
        .collect();
    assert_eq!(
        members,
        LAYERS.iter().map(|l| l.0.to_string()).collect(),
        "every member has its row in LAYERS"
    );
    for (dir, deps, dev) in LAYERS {
        let m = manifest(&root().join(dir));
        assert_eq!(workspace_deps(&m, "dependencies"), set(deps), "{dir}");
        assert_eq!(
            workspace_deps(&m, "dev-dependencies"),
            set(dev),
            "{dir} (tests)"
        );
    }
}

/// The table reads what a manifest declares: a product naming another is seen.
#[test]
fn the_check_sees_a_product_naming_another() {
    let m: toml::Table = "[dependencies]\ndem-scene.workspace = true\ndem-verify = { path = \"x\" }\nserde = \"1\"\n"
        .parse()
        .expect("toml");
    assert_eq!(
        workspace_deps(&m, "dependencies"),
        set(&["dem-scene", "dem-verify"])
    );
    assert!(workspace_deps(&m, "dev-dependencies").is_empty());
}

/// The source roots whose files must form no circle: every crate's `src/`.
fn source_roots() -> Vec<PathBuf> {
    let mut roots: Vec<PathBuf> = LAYERS
        .iter()
        .map(|l| root().join(l.0).join("src"))
        .collect();
    roots.push(root().join("src"));
    roots
}

/// The `.rs` files below `dir`, as `(path relative to dir, text)`, in path order.
fn sources(dir: &Path) -> Vec<(String, String)> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
        for entry in std::fs::read_dir(dir).expect("a readable source directory") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                walk(base, &path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(base).expect("below the root");
                let rel = rel.to_string_lossy().replace('\\', "/");
                out.push((
                    rel,
                    std::fs::read_to_string(&path).expect("a readable file"),
                ));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

#[test]
fn no_crate_has_a_circle_of_files() {
    let mut found = Vec::new();
    for dir in source_roots() {
        let graph = files::Crate::new(&sources(&dir)).graph();
        assert!(graph.len() > 1, "{} has its files", dir.display());
        for circle in files::circles(&graph) {
            found.push(format!("{}: {}", dir.display(), circle.join(", ")));
        }
    }
    assert!(found.is_empty(), "circles of files:\n{}", found.join("\n"));
}

/// One run loop: outside the kernel, only `dem_scene::run_loop` steps a simulation; every
/// other run is advanced through it with an observer (criterion benches aside, which time
/// the kernel's step itself).
#[test]
fn only_the_run_loop_steps_a_simulation() {
    let loop_file = root().join("validation/scene/src");
    let mut found = Vec::new();
    for dir in source_roots()
        .into_iter()
        .filter(|d| !d.starts_with(root().join("kernel")))
    {
        for (rel, code) in files::Crate::new(&sources(&dir)).code() {
            if dir == loop_file && rel == "run_loop.rs" {
                continue;
            }
            let calls = code.matches(".step()").count() + code.matches(".step_timed(").count();
            if calls > 0 {
                found.push(format!("{}/{rel}: {calls}", dir.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "step calls outside the run loop:\n{}",
        found.join("\n")
    );
}

fn crate_of(files: &[(&str, &str)]) -> files::Crate {
    let sources: Vec<(String, String)> = files
        .iter()
        .map(|(p, t)| (p.to_string(), t.to_string()))
        .collect();
    files::Crate::new(&sources)
}

/// The graph sees a file naming another through `crate::`, `super::`, a child module or an
/// import that re-exports it, and through a `use` tree; it does not see comments, strings,
/// test code, another crate's paths or an inline module's own `super`.
#[test]
fn the_file_graph_reads_what_the_code_names() {
    let c = crate_of(&[
        ("lib.rs", "pub mod a;\npub mod b;\npub use b::Thing;\n"),
        (
            "a.rs",
            "use crate::{b::{self, Other}, Thing as T};\n// crate::c::X\nfn f() { let s = \"crate::c::X\"; }\nmod inner { use super::*; }\n#[cfg(test)]\nmod tests { use crate::c::Y; }\n",
        ),
        ("b.rs", "pub struct Thing;\npub struct Other;\nuse dem_kernel::Vec2;\n"),
        ("c.rs", "pub struct X;\npub struct Y;\n"),
    ]);
    let g = c.graph();
    assert_eq!(g["a.rs"], ["b.rs".to_string()].into(), "{g:?}");
    assert_eq!(g["lib.rs"], ["b.rs".to_string()].into());
    assert!(g["b.rs"].is_empty());
    assert!(files::circles(&g).is_empty());
}

/// Two files naming each other, directly or around three, are a circle; a file only tests
/// compile (`#[cfg(test)] mod name;`) is not in the graph.
#[test]
fn circles_are_found_and_test_files_left_out() {
    let c = crate_of(&[
        ("lib.rs", "mod a;\nmod b;\nmod c;\n#[cfg(test)]\nmod t;\n"),
        ("a.rs", "use super::b::B;\npub struct A;\n"),
        ("b.rs", "pub struct B(crate::c::C);\n"),
        ("c.rs", "pub struct C(super::a::A);\n"),
        ("t.rs", "use crate::a::A;\nuse crate::lib::X;\n"),
    ]);
    let g = c.graph();
    assert!(!g.contains_key("t.rs"));
    assert_eq!(
        files::circles(&g),
        vec![vec![
            "a.rs".to_string(),
            "b.rs".to_string(),
            "c.rs".to_string()
        ]]
    );
}
