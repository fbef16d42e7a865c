//! `dem run` end to end (docs/command-line.md): the examples' outputs, determinism,
//! the exit statuses of bad input and of an unstable run, and the atomic output directory.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory for one test.
fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_run")
        .join(name);
    if dir.exists() {
        fs::remove_dir_all(&dir).unwrap();
    }
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn dem_run(scene: &Path, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem"))
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// The summary without its two measurement lines (wall clock and peak memory).
fn untimed_summary(dir: &Path) -> String {
    fs::read_to_string(dir.join("summary.json"))
        .unwrap()
        .lines()
        .filter(|l| !l.contains("\"wall_clock_s\"") && !l.contains("\"peak_rss_bytes\""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Digits after the decimal point of a number printed without an exponent.
fn decimals(text: &str) -> usize {
    text.split_once('.').map_or(0, |(_, f)| f.len())
}

/// Checks the trajectory of an example: header, row count, order, `t` as step x dt.
fn check_trajectory(dir: &Path, particles: usize, dt: f64, steps: u64, every: u64) {
    let text = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,id,x,y,vx,vy,omega,theta"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let mut times: Vec<u64> = (0..=steps).step_by(every as usize).collect();
    if times.last() != Some(&steps) {
        times.push(steps);
    }
    assert_eq!(rows.len(), particles * times.len());
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 8, "{row:?}");
        let (step, id) = (times[k / particles], k % particles);
        // `t` is step x dt, printed to no more decimals than dt has (not as the product's
        // 0.030000000000000002).
        let t: f64 = row[0].parse().unwrap();
        assert!((t - step as f64 * dt).abs() <= 1e-9 * dt, "row {k}: {t}");
        assert!(
            decimals(row[0]) <= decimals(&format!("{dt}")),
            "row {k}: {t}"
        );
        assert_eq!(row[1], id.to_string(), "row {k}");
        for value in &row[2..] {
            assert!(
                value.parse::<f64>().unwrap().is_finite(),
                "row {k}: {value}"
            );
        }
    }
}

#[test]
fn examples_run_deterministically() {
    let dir = workdir("examples");
    let cases = [
        ("wall_settling.toml", 1, 1e-5, 50_000, 1000),
        ("two_disk_collision.toml", 2, 1e-6, 50_000, 1000),
    ];
    for (name, particles, dt, steps, every) in cases {
        let (a, b) = (dir.join(format!("{name}.a")), dir.join(format!("{name}.b")));
        for out in [&a, &b] {
            let output = dem_run(&example(name), out);
            assert!(output.status.success(), "{name}: {output:?}");
        }
        check_trajectory(&a, particles, dt, steps, every);
        assert_eq!(
            fs::read(a.join("trajectory.csv")).unwrap(),
            fs::read(b.join("trajectory.csv")).unwrap(),
            "{name}"
        );
        let summary = untimed_summary(&a);
        assert_eq!(summary, untimed_summary(&b), "{name}");
        for field in [
            "\"stable\": true",
            "\"scheme\": \"thesis\"",
            "\"mass_model\": \"sphere\"",
        ] {
            assert!(summary.contains(field), "{name}: {summary}");
        }
        assert!(
            summary.contains(&format!("\"steps\": {steps}")),
            "{summary}"
        );
    }
}

#[test]
fn an_existing_output_directory_of_dem_is_replaced() {
    let dir = workdir("replace");
    let out = dir.join("out");
    // A directory dem wrote (tests/nothing_lost.rs: any other is refused).
    assert!(dem_run(&example("wall_settling.toml"), &out)
        .status
        .success());
    fs::write(out.join("stale.txt"), "old").unwrap();
    assert!(dem_run(&example("wall_settling.toml"), &out)
        .status
        .success());
    assert!(!out.join("stale.txt").exists());
    assert!(out.join("trajectory.csv").exists());
    let leftovers: Vec<_> = fs::read_dir(&dir).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
}

/// A scene from the bodies of its `[material]` and `[time]` tables, its walls and particles.
fn scene(material: &str, time: &str, walls: &str, particles: &str) -> String {
    format!("[material]\n{material}\n[time]\n{time}\n{walls}\n{particles}\n")
}

/// A valid `[time]` table.
const TIME: &str = "dt = 1e-5\nt_end = 1e-3\noutput_every = 1e-4";

const FLOOR: &str = "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]";
const TWO: &str =
    "[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0075\n[[particles]]\nx = 0.02\ny = 0.01\nr = 0.0075";

#[test]
fn bad_input_exits_2_naming_the_problem_and_writes_nothing() {
    let dir = workdir("bad_input");
    let same_place =
        "[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0075\n[[particles]]\nx = 0.0\ny = 0.01\nr = 0.005";
    let table: &[(&str, String, &[&str])] = &[
        (
            "unknown key",
            scene("foo = 1.0", TIME, FLOOR, TWO),
            &["foo"],
        ),
        (
            "wrong type",
            scene("kn = \"stiff\"", TIME, FLOOR, TWO),
            &["kn", "invalid type"],
        ),
        (
            "missing particles",
            scene("", TIME, FLOOR, ""),
            &["particles"],
        ),
        (
            "nan",
            scene("kn = nan", TIME, FLOOR, TWO),
            &["material.kn", "NaN"],
        ),
        (
            "r <= 0",
            scene("", TIME, FLOOR, "[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0"),
            &["particles[0].r"],
        ),
        (
            "kn <= 0",
            scene("kn = -200.0", TIME, FLOOR, TWO),
            &["material.kn"],
        ),
        (
            "kt < 0",
            scene("kt = -1.0", TIME, FLOOR, TWO),
            &["material.kt"],
        ),
        (
            "phi = 90",
            scene("friction_angle_deg = 90.0", TIME, FLOOR, TWO),
            &["material.friction_angle_deg"],
        ),
        (
            "dt <= 0",
            scene("", "dt = 0.0\nt_end = 1e-3", FLOOR, TWO),
            &["time.dt"],
        ),
        (
            "t_end not whole",
            scene("", "dt = 1e-5\nt_end = 1.000005e-3", FLOOR, TWO),
            &["time.t_end", "whole number"],
        ),
        (
            "zero wall normal",
            scene(
                "",
                TIME,
                "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 0.0]",
                TWO,
            ),
            &["walls[0].normal"],
        ),
        (
            "coincident particles",
            scene("", TIME, FLOOR, same_place),
            &["particles[0]", "particles[1]"],
        ),
        (
            "behind a wall",
            scene(
                "",
                TIME,
                FLOOR,
                "[[particles]]\nx = 0.0\ny = -0.001\nr = 0.0075",
            ),
            &["particles[0]", "walls[0]"],
        ),
        (
            "beta and damping_ratio",
            scene(
                "beta = 0.1\ndamping_ratio = 0.5\ndamping_ratio_radius = 0.0075",
                TIME,
                FLOOR,
                TWO,
            ),
            &["beta", "damping_ratio"],
        ),
    ];
    for (k, (what, text, needles)) in table.iter().enumerate() {
        let path = dir.join(format!("bad{k}.toml"));
        fs::write(&path, text).unwrap();
        let out = dir.join(format!("out{k}"));
        let output = dem_run(&path, &out);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{what}: {stderr}");
        for needle in *needles {
            assert!(
                stderr.contains(needle),
                "{what}: {stderr:?} lacks {needle:?}"
            );
        }
        assert!(!out.exists(), "{what}: {out:?} was written");
    }
    let names: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| n.ends_with(".toml")), "{names:?}");
}

#[test]
fn an_unstable_run_exits_3_with_a_failure_summary() {
    let dir = workdir("unstable");
    // A disk squeezed between two very stiff walls with dt far above the limit 2 sqrt(m/k_n).
    let text = "gravity = [0.0, 0.0]\n[material]\nkn = 1e12\nbeta = 0.0\nalpha = 0.0\n\
                [time]\ndt = 1e-3\nt_end = 1.0\noutput_every = 1e-3\n\
                [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
                [[walls]]\npoint = [0.0, 0.0149]\nnormal = [0.0, -1.0]\n\
                [[particles]]\nx = 0.0\ny = 0.0075\nr = 0.0075\n";
    let path = dir.join("unstable.toml");
    fs::write(&path, text).unwrap();
    let out = dir.join("out");
    let output = dem_run(&path, &out);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("unstable"), "{stderr}");
    assert!(!out.join("trajectory.csv").exists());
    let partial = fs::read_to_string(out.join("trajectory.partial.csv")).unwrap();
    assert!(partial.starts_with("t,id,x,y,vx,vy,omega,theta\n0,0,"));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["stable"], false);
    let failure = &summary["failure"];
    // The guard rails catch the growing oscillation (a step longer than a quarter radius, or a
    // contact past the radius) before it overflows.
    let reason = failure["reason"].as_str().unwrap();
    assert!(["too_fast", "overlap"].contains(&reason), "{reason}");
    assert_eq!(failure["particle"], 0);
    assert!(failure["t"].as_f64().unwrap() > 0.0);
    assert!(failure["quantity"].is_string());
    let suggested = failure["suggested_dt"].as_f64().unwrap();
    assert!(suggested > 0.0 && suggested < 1e-3, "{suggested}");
}

#[test]
fn a_bad_ensemble_amplitude_exits_2_before_any_run() {
    let dir = workdir("bad_amplitude");
    let reports = dir.join("reports");
    for bad in ["-1e-9", "0", "inf"] {
        let output = Command::new(env!("CARGO_BIN_EXE_dem"))
            .args([
                "slopes",
                "--ensemble-check",
                &format!("--amplitude={bad}"),
                "--reports",
            ])
            .arg(&reports)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{bad}: {stderr}");
        assert!(stderr.contains("--amplitude"), "{bad}: {stderr}");
        assert!(!reports.exists(), "{bad}: reports written");
    }
}

#[test]
fn an_unknown_uncertainty_set_or_ablation_exits_2_naming_it_before_any_run() {
    let dir = workdir("bad_names");
    let (packings, study) = (dir.join("packings"), dir.join("study"));
    for (flag, bad, named) in [
        ("--uncertainty", "randum", "random"),
        ("--ablation", "drag-per-inch", "drag-per-cm"),
        ("--ablation", "end-value", "springs-push"),
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_dem"))
            .args(["slopes", flag, bad, "--out"])
            .arg(&packings)
            .arg("--study-out")
            .arg(&study)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{bad}: {stderr}");
        assert!(
            stderr.contains(&format!("{flag} {bad}")) && stderr.contains(named),
            "{bad}: {stderr}"
        );
        assert!(!packings.exists() && !study.exists(), "{bad}: files made");
    }
}
