//! The layers of the workspace (ARCHITECTURE.md) as its crates declare them: the kernel and
//! the oracles depend on no crate of the workspace; the page writing on none either; the
//! scene layer on the kernel and the page writing (the oracles only in its tests, for the
//! closed forms its derivations are held to); verification, the study and the bench on the
//! scene layer, the page writing and the oracles, never on each other. Cargo refuses an import
//! a crate does not declare; this test refuses a declaration the layers do not allow, so a new
//! edge between the products is a change to this table, not a line slipped into a Cargo.toml.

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
