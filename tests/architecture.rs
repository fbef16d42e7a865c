//! The module groups of `dem-validation` (its lib.rs: common, scenes, study, verify, bench)
//! form a chain: a group's code imports only the groups before it, so no two groups depend on
//! each other both ways (ARCHITECTURE.md). Test modules may reach further (a scene test on a
//! synthetic heap of the study), so the check reads each file up to its `#[cfg(test)]`; doc
//! comments may mention any group.

use std::path::{Path, PathBuf};

const GROUPS: [&str; 5] = ["common", "scenes", "study", "verify", "bench"];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("a readable source directory") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The groups `code` names as `crate::GROUP`, outside comments.
fn groups_named(code: &str) -> Vec<&'static str> {
    let code: String = code
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    GROUPS
        .into_iter()
        .filter(|g| {
            code.match_indices(&format!("crate::{g}")).any(|(i, m)| {
                !code[i + m.len()..].starts_with(|c: char| c.is_alphanumeric() || c == '_')
            })
        })
        .collect()
}

/// `text` up to its inline test module (`#[cfg(test)]` then `mod NAME {`, which runs to the
/// end of the file by this crate's layout); a `#[cfg(test)] mod NAME;` line names a test file,
/// which is read on its own, so the code after it stays.
fn without_test_module(text: &str) -> &str {
    let inline = text.match_indices("#[cfg(test)]").find(|(i, m)| {
        let next = text[i + m.len()..]
            .trim_start()
            .lines()
            .next()
            .unwrap_or_default();
        next.starts_with("mod ") && next.trim_end().ends_with('{')
    });
    inline.map_or(text, |(i, _)| &text[..i])
}

#[test]
fn each_group_imports_only_the_groups_before_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut seen = [0usize; GROUPS.len()];
    let mut wrong = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).expect("under src");
        let top = rel.components().next().expect("a path").as_os_str();
        if rel == Path::new("lib.rs") {
            continue;
        }
        let group = GROUPS
            .iter()
            .position(|g| top == *g)
            .unwrap_or_else(|| panic!("{} is in no group of lib.rs", rel.display()));
        seen[group] += 1;
        let text = std::fs::read_to_string(file).expect("a readable file");
        let code = without_test_module(&text);
        for named in groups_named(code) {
            let dep = GROUPS.iter().position(|g| *g == named).expect("a group");
            if dep > group {
                wrong.push(format!(
                    "{} ({}) imports {named}",
                    rel.display(),
                    GROUPS[group]
                ));
            }
        }
    }
    assert!(
        seen.iter().all(|&n| n > 0),
        "every group has files: {seen:?}"
    );
    assert!(
        wrong.is_empty(),
        "imports against the chain:\n{}",
        wrong.join("\n")
    );
}

/// The check sees an import against the chain, and not one in a comment; it leaves out an
/// inline test module but not the code after a `#[cfg(test)] mod file;` line.
#[test]
fn the_check_reads_code_not_comments() {
    let file = "#[cfg(test)]\nmod strict;\nuse crate::study::x;\n#[cfg(test)]\nmod tests {\n    use crate::bench::y;\n}\n";
    assert_eq!(groups_named(without_test_module(file)), vec!["study"]);
    assert_eq!(groups_named("use crate::verify::cases;\n"), vec!["verify"]);
    assert_eq!(
        groups_named("    //! see [`crate::study::slope`]\n"),
        Vec::<&str>::new()
    );
    assert_eq!(groups_named("crate::scenes_extra::x"), Vec::<&str>::new());
}
