//! Nothing unbounded (issue 36): a thread count, an output size and an input size that once
//! ran until the machine gave out are bad input (exit 2) before any work, with a message
//! naming what to change, and nothing written.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory for one test.
fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bounded_input")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

const ONE_DISK: &str = "[time]\ndt = 1e-4\nt_end = 0.01\n[[walls]]\npoint = [0.0, 0.0]\n\
                        normal = [0.0, 1.0]\n[[particles]]\nx = 0.0\ny = 0.0075\nr = 0.0075\n";

fn dem(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem"))
        .args(args)
        .output()
        .unwrap()
}

/// Exit 2 with `needle` on stderr and no `out` beside the scene.
fn assert_refused(output: &Output, needle: &str, dir: &Path) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(needle), "{needle:?} not in {stderr}");
    assert!(stderr.len() < 4000, "{} bytes of message", stderr.len());
    assert!(!dir.join("out").exists());
}

#[test]
fn a_thread_count_beyond_any_machine_is_refused_and_one_disk_starts_no_pool() {
    let dir = workdir("threads");
    let scene = dir.join("scene.toml");
    fs::write(&scene, ONE_DISK).unwrap();
    let (scene, out) = (scene.to_str().unwrap(), dir.join("out"));
    let out = out.to_str().unwrap();
    let output = dem(&["run", scene, "--out", out, "--threads", "99999"]);
    assert_refused(&output, "--threads", &dir);
    // The most it takes runs (that one disk starts no pool is the kernel builder's test).
    let output = dem(&["run", scene, "--out", out, "--threads", "256"]);
    assert!(output.status.success(), "{output:?}");
}

#[test]
fn an_output_beyond_the_disk_is_refused_before_the_run() {
    let dir = workdir("output_size");
    let scene = dir.join("scene.toml");
    let text = ONE_DISK.replace("t_end = 0.01", "t_end = 1e10\noutput_every = 1e-4");
    fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    for command in ["check", "run"] {
        let mut args = vec![command, scene.to_str().unwrap()];
        if command == "run" {
            args.extend(["--out", out.to_str().unwrap()]);
        }
        let output = dem(&args);
        assert_refused(&output, "time.output_every: 1.000e14 output times", &dir);
        assert!(String::from_utf8_lossy(&output.stderr).contains("rows of trajectory.csv"));
    }
}

#[test]
fn an_endless_input_and_a_huge_line_are_refused_in_bounded_memory() {
    let dir = workdir("input_size");
    let out = dir.join("out");
    let output = dem(&["run", "/dev/zero", "--out", out.to_str().unwrap()]);
    assert_refused(
        &output,
        "larger than the 256 MiB a scene file may have",
        &dir,
    );
    // A 50 MB line is not echoed whole.
    let scene = dir.join("long_line.toml");
    let line = format!("{ONE_DISK}label = \"{}\"\n", "x".repeat(50_000_000));
    fs::write(&scene, line).unwrap();
    let output = dem(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(&output, "more bytes)", &dir);
    // Nor a value's 309 digits.
    let scene = dir.join("huge_number.toml");
    fs::write(&scene, ONE_DISK.replace("r = 0.0075", "r = -1e308")).unwrap();
    let output = dem(&["check", scene.to_str().unwrap()]);
    assert_refused(&output, "particles[0].r: must be > 0, got -1e308", &dir);
}

#[test]
fn one_huge_disk_among_many_tiny_ones_is_checked_and_run_in_linear_work() {
    // One disk of r = 1e3 m far from 10^5 of r = 1e-9 m: the cells were the large disk's size
    // and the 1 mm skin covered every tiny pair (check 22 s; run killed at 24 GB).
    let dir = workdir("huge_and_tiny");
    let mut text = String::from(
        "gravity = [0.0, 0.0]\n[time]\ndt = 1e-12\nt_end = 1e-11\noutput_every = 1e-11\n",
    );
    for k in 0..100_000 {
        let (a, b) = ((k % 300) as f64, (k / 300) as f64);
        text.push_str(&format!(
            "[[particles]]\nx = {:?}\ny = {:?}\nr = 1e-9\n",
            a * 3e-9,
            b * 3e-9
        ));
    }
    text.push_str("[[particles]]\nx = 1e4\ny = 0.0\nr = 1e3\n");
    let scene = dir.join("scene.toml");
    fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    let check = dem(&["check", scene.to_str().unwrap()]);
    assert!(check.status.success(), "{check:?}");
    let run = dem(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{run:?}");
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    let peak: f64 = summary
        .split("\"peak_rss_bytes\": ")
        .nth(1)
        .and_then(|s| s.split([',', '\n']).next())
        .and_then(|s| s.parse().ok())
        .expect("summary.json gives peak_rss_bytes");
    // The state is about 200 bytes a disk; the candidate list of every pair was 4e10 bytes.
    assert!(peak < 1e9, "peak {peak} bytes");
}

#[test]
fn a_closed_pipe_on_stdout_ends_the_command_quietly() {
    use std::process::Stdio;
    let dir = workdir("closed_pipe");
    let scene = dir.join("scene.toml");
    fs::write(&scene, ONE_DISK).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_dem"))
        .arg("check")
        .arg(&scene)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The reading end closed before dem prints: its first write meets a closed pipe.
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(output.status.code(), Some(101), "{stderr}");
}
