//! Nothing of the user's is lost (command line): an output directory is replaced only when dem
//! wrote it (its `.dem-output` marker) or it is empty, otherwise refused with exit 2 and left
//! as it was; SIGINT and SIGTERM remove the staging directory of the interrupted run and leave
//! the previous output untouched; a staging directory left by a killed process is removed by
//! the next run; the example scripts of "Running the study on several machines" parse; and
//! (opt-in) the quick study run as two shards and merged gives the unsharded report byte for
//! byte.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A fresh, empty directory for one test.
fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("nothing_lost")
        .join(name);
    if dir.exists() {
        fs::remove_dir_all(&dir).unwrap();
    }
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn dem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dem"))
}

fn dem_run(scene: &Path, out: &Path) -> Output {
    dem()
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

/// Every file under `dir` with its bytes, by path relative to `dir`.
fn contents(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            if path.is_dir() {
                todo.push(path);
            } else {
                let rel = path.strip_prefix(dir).unwrap().to_path_buf();
                out.insert(rel, fs::read(&path).unwrap());
            }
        }
    }
    out
}

/// The names in `dir`.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A fresh directory for one test holding `out/`, the output of a `dem run`.
fn with_output(name: &str) -> (PathBuf, PathBuf) {
    let dir = workdir(name);
    let out = dir.join("out");
    let run = dem_run(&example("wall_settling.toml"), &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    (dir, out)
}

/// A user's directory: their own file and the scene file itself.
fn users_directory(dir: &Path) -> PathBuf {
    let out = dir.join("mine");
    fs::create_dir_all(out.join("notes")).unwrap();
    fs::write(out.join("notes/thesis.txt"), "months of work").unwrap();
    fs::copy(example("wall_settling.toml"), out.join("scene.toml")).unwrap();
    out
}

/// The command was refused as bad input, naming the way out, and `dir` holds the user's
/// directory as it was (`before`) and nothing else.
fn assert_refused(output: &Output, dir: &Path, before: &BTreeMap<PathBuf, Vec<u8>>) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("not written by dem") && stderr.contains("--force"),
        "{stderr}"
    );
    assert_eq!(contents(&dir.join("mine")), *before);
    assert_eq!(names(dir), ["mine"]);
}

#[test]
fn run_refuses_a_directory_it_did_not_write_and_touches_nothing() {
    let dir = workdir("run_refuses");
    let out = users_directory(&dir);
    let before = contents(&out);
    let output = dem_run(&example("wall_settling.toml"), &out);
    assert_refused(&output, &dir, &before);
}

#[test]
fn run_replaces_its_own_output_and_an_empty_directory() {
    let dir = workdir("run_replaces");
    let out = dir.join("out");
    fs::create_dir_all(&out).unwrap();
    assert!(dem_run(&example("wall_settling.toml"), &out)
        .status
        .success());
    assert!(out.join(".dem-output").is_file() && out.join("trajectory.csv").is_file());
    fs::write(out.join("stale.txt"), "old").unwrap();
    assert!(dem_run(&example("two_disk_collision.toml"), &out)
        .status
        .success());
    assert!(!out.join("stale.txt").exists());
    assert_eq!(names(&dir), ["out"]);
}

#[test]
fn packings_refuse_a_directory_they_did_not_write_before_settling() {
    let dir = workdir("packings_refuse");
    let out = users_directory(&dir);
    let before = contents(&out);
    let reports = dir.join("reports");
    let clock = Instant::now();
    let output = dem()
        .args(["slopes", "--packings-only", "--quick", "--out"])
        .arg(&out)
        .arg("--reports")
        .arg(&reports)
        .output()
        .unwrap();
    assert!(clock.elapsed() < Duration::from_secs(5), "settled first");
    assert_refused(&output, &dir, &before);
}

/// The committed packings carry the marker, byte for byte what dem writes, so
/// `dem slopes --packings-only` replaces them on a clean clone without `--force` and leaves
/// the marker unchanged.
#[test]
fn the_committed_packings_are_marked_as_dem_output() {
    let (_, out) = with_output("marker");
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("packings/.dem-output");
    assert_eq!(
        fs::read(committed).unwrap(),
        fs::read(out.join(".dem-output")).unwrap()
    );
}

/// A single disk on a floor for 10^4 s at dt = 1e-6 s: far longer than any test waits.
fn long_scene(dir: &Path) -> PathBuf {
    let path = dir.join("long.toml");
    let text = "[time]\ndt = 1e-6\nt_end = 10000.0\noutput_every = 1.0\n\
                [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
                [[particles]]\nx = 0.0\ny = 0.0075\nr = 0.0075\n";
    fs::write(&path, text).unwrap();
    path
}

/// Waits until `path` exists (the child has started writing).
fn wait_for(child: &mut Child, path: &Path) {
    let clock = Instant::now();
    while !path.exists() {
        assert!(child.try_wait().unwrap().is_none(), "dem ended early");
        assert!(
            clock.elapsed() < Duration::from_secs(60),
            "{path:?} never appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// `dem run scene --out out` with `extra` arguments, started in the background, stdout
/// discarded.
fn spawn_run(scene: &Path, out: &Path, extra: &[&str], stderr: Stdio) -> Child {
    dem()
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .args(extra)
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .unwrap()
}

/// Sends SIG`signal` (`"INT"`, `"TERM"`) to `child`.
fn send(child: &Child, signal: &str) {
    let kill = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(kill.success());
}

#[test]
fn a_signal_removes_the_staging_directory_and_leaves_the_old_output() {
    let (dir, out) = with_output("signal");
    let before = contents(&out);
    let scene = long_scene(&dir);
    for (signal, status) in [("INT", 130), ("TERM", 143)] {
        let mut child = spawn_run(&scene, &out, &[], Stdio::null());
        let staging = dir.join(format!("out.tmp-{}", child.id()));
        wait_for(&mut child, &staging.join("trajectory.csv"));
        send(&child, signal);
        let code = child.wait().unwrap().code();
        assert_eq!(code, Some(status), "SIG{signal}");
        assert_eq!(names(&dir), ["long.toml", "out"], "SIG{signal}");
        assert_eq!(contents(&out), before, "SIG{signal}");
    }
}

#[test]
fn a_staging_directory_of_a_dead_process_is_removed_by_the_next_run() {
    let (dir, out) = with_output("stale");
    // What a SIGKILL leaves: a marked staging directory of a process that is gone.
    let stale = dir.join(format!("out.tmp-{}", u32::MAX - 1));
    fs::create_dir_all(&stale).unwrap();
    fs::copy(out.join(".dem-output"), stale.join(".dem-output")).unwrap();
    fs::write(stale.join("trajectory.csv"), "t,id\n").unwrap();
    // Not dem's: no marker.
    let users = dir.join(format!("out.tmp-{}", u32::MAX - 2));
    fs::create_dir_all(&users).unwrap();
    assert!(dem_run(&example("wall_settling.toml"), &out)
        .status
        .success());
    assert!(!stale.exists());
    assert!(users.exists());
}

#[test]
fn the_multi_machine_scripts_parse() {
    for script in ["slurm_study.sh", "parallel_study.sh"] {
        let path = example(script);
        let text = fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("--shard") && text.contains("--merge"),
            "{script}"
        );
        let check = Command::new("bash").arg("-n").arg(&path).output().unwrap();
        assert!(
            check.status.success(),
            "{script}: {}",
            String::from_utf8_lossy(&check.stderr)
        );
    }
}

/// `dem slopes ARGS` with the packings of `packings`, the study directory `study`.
fn slopes(packings: &Path, study: &Path, args: &[&str]) {
    let output = dem()
        .args(["slopes", "--quick", "--out"])
        .arg(packings)
        .arg("--study-out")
        .arg(study)
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "slopes {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// The quick study end to end (1.5 min on 2 cores): made in one piece, and as shards 1/2
/// and 2/2 in their own study directories merged with `--merge`, the report files are the
/// same bytes. Opt-in (`cargo test --release -- --ignored`); the default tier checks the same
/// on shortened runs (`tests/nothing_lost_runs.rs`).
#[test]
#[ignore]
fn the_quick_study_in_two_shards_merges_to_the_unsharded_report() {
    let dir = workdir("shards");
    let packings = dir.join("packings");
    let output = dem()
        .args(["slopes", "--packings-only", "--quick", "--out"])
        .arg(&packings)
        .output()
        .unwrap();
    assert!(output.status.success());
    let (whole, one, two, merged) = (
        dir.join("whole"),
        dir.join("s1"),
        dir.join("s2"),
        dir.join("merged"),
    );
    slopes(&packings, &whole, &[]);
    slopes(&packings, &one, &["--shard", "1/2"]);
    slopes(&packings, &two, &["--shard", "2/2"]);
    assert!(!one.join("report").exists());
    let mut merge = vec!["--merge", one.to_str().unwrap(), two.to_str().unwrap()];
    slopes(&packings, &merged, &merge);
    let report = contents(&whole.join("report"));
    assert!(
        report.contains_key(Path::new("slopes.csv")),
        "{:?}",
        report.keys()
    );
    assert_eq!(report, contents(&merged.join("report")));
    // One shard alone is not the study.
    merge.truncate(2);
    let output = dem()
        .args(["slopes", "--quick", "--out"])
        .arg(&packings)
        .arg("--study-out")
        .arg(dir.join("partial"))
        .args(&merge)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn run_never_replaces_the_directory_that_holds_its_scene_forced_or_not() {
    let (_dir, out) = with_output("own_input");
    // What `dem run` leaves after settling, run again from where it lies.
    fs::copy(example("wall_settling.toml"), out.join("packing.toml")).unwrap();
    let before = contents(&out);
    for force in [false, true] {
        let mut command = dem();
        command
            .arg("run")
            .arg(out.join("packing.toml"))
            .arg("--out")
            .arg(&out);
        if force {
            command.arg("--force");
        }
        let output = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "force {force}: {stderr}");
        assert!(stderr.contains("which this command reads"), "{stderr}");
        assert_eq!(contents(&out), before, "force {force}");
    }
}

#[test]
fn a_directory_made_at_out_during_the_run_is_left_and_the_result_kept_beside_it() {
    let dir = workdir("made_meanwhile");
    let out = dir.join("out");
    // About 10^7 steps of one disk: a second or more, long enough to make `out` meanwhile.
    let scene = dir.join("scene.toml");
    let text = "[time]\ndt = 1e-6\nt_end = 10.0\noutput_every = 1.0\n\
                [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
                [[particles]]\nx = 0.0\ny = 0.0075\nr = 0.0075\n";
    fs::write(&scene, text).unwrap();
    let mut child = spawn_run(&scene, &out, &[], Stdio::piped());
    let pid = child.id();
    wait_for(
        &mut child,
        &dir.join(format!("out.tmp-{pid}/trajectory.csv")),
    );
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("mine.txt"), "made while dem ran").unwrap();
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("appeared during the run"), "{stderr}");
    assert_eq!(names(&out), ["mine.txt"]);
    let kept = dir.join(format!("out.result-{pid}"));
    assert!(kept.join("summary.json").is_file(), "{:?}", names(&dir));
    assert_eq!(
        names(&dir),
        ["out", &format!("out.result-{pid}"), "scene.toml"]
    );
}

#[test]
fn signals_during_vtk_frames_leave_no_staging_directory() {
    let dir = workdir("signal_vtk");
    // A frame every 10 steps: the signal lands while frames are being written.
    let scene = dir.join("frames.toml");
    let text = "[time]\ndt = 1e-5\nt_end = 10000.0\noutput_every = 1e-4\n\
                [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
                [[particles]]\nx = 0.0\ny = 0.0075\nr = 0.0075\n";
    fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    for k in 0..8 {
        let mut child = spawn_run(&scene, &out, &["--vtk"], Stdio::null());
        let staging = dir.join(format!("out.tmp-{}", child.id()));
        wait_for(&mut child, &staging.join("vtk"));
        std::thread::sleep(Duration::from_millis(5 * k));
        send(&child, if k % 2 == 0 { "INT" } else { "TERM" });
        child.wait().unwrap();
        assert_eq!(names(&dir), ["frames.toml"], "signal {k}");
    }
}

#[test]
fn a_scene_file_is_never_written_over_a_directory() {
    let dir = workdir("scene_over_directory");
    let target = dir.join("taken");
    fs::create_dir_all(target.join("notes")).unwrap();
    fs::write(target.join("notes/mine.txt"), "keep").unwrap();
    let before = contents(&target);
    let id = "identical-envelope_packing_j_none_H4.0";
    for force in [false, true] {
        let mut command = dem();
        command
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["slopes", "--scene", id, "--out"])
            .arg(&target);
        if force {
            command.arg("--force");
        }
        let output = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "force {force}: {stderr}");
        assert!(stderr.contains("is a directory"), "{stderr}");
        assert_eq!(contents(&target), before);
        assert_eq!(names(&dir), ["taken"], "force {force}");
    }
}

#[test]
fn a_study_scene_cut_before_its_slope_table_is_refused() {
    let dir = workdir("cut_slope");
    let scene = dir.join("scene.toml");
    let exported = dem()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "slopes",
            "--scene",
            "identical-envelope_packing_j_none_H4.0",
            "--out",
        ])
        .arg(&scene)
        .output()
        .unwrap();
    assert!(exported.status.success(), "{exported:?}");
    let text = fs::read_to_string(&scene).unwrap();
    assert!(
        text.contains("\ntables = [\"slope\"]\n"),
        "the header lists the table"
    );
    let cut = dir.join("cut.toml");
    fs::write(&cut, &text[..text.find("\n[slope]").unwrap()]).unwrap();
    let output = dem_run(&cut, &dir.join("out"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("[slope] table but has none"), "{stderr}");
    assert_eq!(names(&dir), ["cut.toml", "scene.toml"]);
}
