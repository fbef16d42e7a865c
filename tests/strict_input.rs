//! Scene input is strictly what it says, through the command line: each bad input below ran
//! with exit 0 once; now `dem check` and `dem run` exit 2 with a message naming the key (or
//! warn, for a wall overlap its load does not explain), and the committed packing files are
//! exactly what the packing writer writes.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use dem_scene::packing::file;

/// A fresh, empty directory for one test.
fn workdir(name: &str) -> PathBuf {
    let dir = workdir_path(name);
    if dir.exists() {
        fs::remove_dir_all(&dir).unwrap();
    }
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// `dem check FILE` and `dem run FILE --out DIR` on `bytes`.
fn check_and_run(name: &str, bytes: &[u8]) -> [Output; 2] {
    let dir = workdir(name);
    let scene = dir.join("scene.toml");
    fs::write(&scene, bytes).unwrap();
    let dem = || Command::new(env!("CARGO_BIN_EXE_dem"));
    [
        dem().arg("check").arg(&scene).output().unwrap(),
        dem()
            .arg("run")
            .arg(&scene)
            .arg("--out")
            .arg(dir.join("out"))
            .output()
            .unwrap(),
    ]
}

/// Both commands exit 2 with `needle` on stderr, and `dem run` writes nothing.
fn assert_bad_input(name: &str, bytes: &[u8], needle: &str) {
    for output in check_and_run(name, bytes) {
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{name}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{name}: {stderr:?} lacks {needle:?}"
        );
    }
    let out = workdir_path(name).join("out");
    assert!(!out.exists(), "{name}: bad input wrote {}", out.display());
}

/// Where [`workdir`] puts the files of test `name`.
fn workdir_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("strict_input")
        .join(name)
}

const TIME: &str = "[time]\ndt = 1e-5\nt_end = 1e-3\noutput_every = 1e-4\n";
const FLOOR: &str = "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";
const PARTICLE: &str = "[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0075\n";

#[test]
fn a_2_vector_of_more_than_two_numbers_exits_2_naming_the_key() {
    let gravity = format!("gravity = [0, -9.81, 1e308, \"x\", nan]\n{TIME}{PARTICLE}");
    assert_bad_input(
        "gravity",
        gravity.as_bytes(),
        "gravity: expected 2 numbers, got 5",
    );
    let point =
        format!("{TIME}[[walls]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0]\n{PARTICLE}");
    assert_bad_input(
        "point",
        point.as_bytes(),
        "walls[0].point: expected 2 numbers, got 3",
    );
    let normal =
        format!("{TIME}[[walls]]\npoint = [0.0, 0.0]\nnormal = [0, 1, \"junk\"]\n{PARTICLE}");
    assert_bad_input(
        "normal",
        normal.as_bytes(),
        "walls[0].normal: expected 2 numbers, got 3",
    );
}

#[test]
fn a_key_in_the_wrong_table_exits_2_saying_where_it_belongs() {
    let top = format!("dt = 1e-5\n{TIME}{PARTICLE}").replace("[time]\ndt = 1e-5\n", "[time]\n");
    assert_bad_input(
        "dt_top",
        top.as_bytes(),
        "dt: `dt` belongs in [time], not at the top level",
    );
    let material = format!("[material]\ndt = 1e-5\n{PARTICLE}");
    assert_bad_input(
        "dt_material",
        material.as_bytes(),
        "material.dt: `dt` belongs in [time], not in [material] (line 2, column 1)",
    );
}

#[test]
fn a_file_that_is_not_utf8_exits_2_naming_line_and_column() {
    let mut bytes = TIME.as_bytes().to_vec();
    bytes.extend_from_slice(b"# \xff\n");
    bytes.extend_from_slice(PARTICLE.as_bytes());
    assert_bad_input(
        "utf8",
        &bytes,
        "not UTF-8 text: invalid byte 0xff at line 5, column 3",
    );
}

#[test]
fn a_centre_the_guard_rail_would_stop_exits_2_naming_particle_and_wall() {
    let text = format!("{TIME}{FLOOR}[[particles]]\nx = 0.0\ny = 1e-300\nr = 0.0075\n");
    assert_bad_input(
        "guard",
        text.as_bytes(),
        "particles[0]: centre (0.0, 1e-300) is only 1e-300 m from walls[0]",
    );
}

#[test]
fn a_disk_deep_in_a_wall_runs_with_a_warning_in_the_summary() {
    // 73 % of the radius inside the floor, centre on the free side.
    let text = format!("{TIME}{FLOOR}[[particles]]\nx = 0.0\ny = 0.002025\nr = 0.0075\n");
    let [check, run] = check_and_run("deep", text.as_bytes());
    for output in [&check, &run] {
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(0), "{stderr}");
        assert!(
            stderr.contains("warning") && stderr.contains("overlaps walls[0]"),
            "{stderr}"
        );
    }
    let summary = fs::read_to_string(workdir_path("deep").join("out/summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0]
            .as_str()
            .unwrap()
            .starts_with("particles[0]: overlaps walls[0] by 0.005475 m (0.730 r)"),
        "{warnings:?}"
    );
}

/// The committed packing files, by name.
fn committed_packings() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("packings");
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 12, "{files:?}");
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, fs::read_to_string(&p).unwrap())
        })
        .collect()
}

#[test]
fn committed_packings_are_exactly_what_the_writer_writes() {
    for (name, text) in committed_packings() {
        let comment: Vec<&str> = text.lines().map_while(|l| l.strip_prefix("# ")).collect();
        let state = file::from_toml(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let written = file::to_toml(&state, &comment.join("\n"));
        assert!(written == text, "{name}: the writer writes other bytes");
    }
}

/// `text` cut inside its last number (the end of `text`) where what is left is still a TOML
/// number.
fn cut_inside_number(text: &str) -> &str {
    let line = text.rfind('\n').unwrap() + 1;
    let value = text[line..].find(" = ").unwrap() + line + 3;
    (value + 1..text.len())
        .rev()
        .map(|end| &text[..end])
        .find(|cut| toml::from_str::<toml::Table>(&format!("v = {}", &cut[value..])).is_ok())
        .expect("a shorter valid number")
}

#[test]
fn a_packing_cut_short_exits_2_naming_the_count() {
    let (_, text) = committed_packings()
        .into_iter()
        .find(|(name, _)| name == "packing_j.toml")
        .unwrap();
    // Without its last 100 contacts (each entry starts with its header line).
    let starts: Vec<usize> = text
        .match_indices("\n[[contacts]]")
        .map(|(k, _)| k)
        .collect();
    let short = &text[..starts[starts.len() - 100] + 1];
    assert_bad_input("short", short.as_bytes(), "contact_count: the file says");
    // Cut in the middle of the last particle's last number, leaving a valid number: no
    // contact is left.
    let mid_number = cut_inside_number(text[..text.find("\n[[contacts]]").unwrap()].trim_end());
    assert_bad_input(
        "mid_number",
        mid_number.as_bytes(),
        "contact_count: the file says",
    );
    // Cut in the middle of the last number of the file: not TOML.
    let end = text.trim_end();
    assert_bad_input(
        "last_number",
        &end.as_bytes()[..end.len() - 3],
        "TOML parse error",
    );
    // A version 1 file (no counts) is refused with the way out.
    let old = text
        .replacen("format_version = 2\n", "format_version = 1\n", 1)
        .lines()
        .filter(|l| !l.starts_with("particle_count") && !l.starts_with("contact_count"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_bad_input(
        "version_1",
        old.as_bytes(),
        "format_version: 1 is an older packing format",
    );
}

#[test]
fn dem_check_validates_a_column_of_100000_disks() {
    let mut text = format!("{TIME}{FLOOR}");
    for k in 0..100_000 {
        let y = 0.0076 + k as f64 * 0.015;
        text += &format!("[[particles]]\nx = 0.0\ny = {y:?}\nr = 0.0075\n");
    }
    let dir = workdir("column");
    let scene = dir.join("scene.toml");
    fs::write(&scene, &text).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .arg("check")
        .arg(&scene)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.starts_with("predicted_max_dt = "), "{stdout}");
}
