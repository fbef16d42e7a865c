//! `dem check` and `dem run` know the scheme (issue "Verified where the study runs", item 5):
//! the predicted limit is that of the scene's dashpot method, the accuracy limits below it are
//! warned about, and every warning also reaches `summary.json`'s `warnings`. The limit is
//! that of persistent contacts; impacts are judged by the restitution of one normal impact per
//! contact family at the scene's dt against the no-tension closed form (issue 34, items 2, 4
//! and 7), on a floor scene below.
//!
//! The scene is the head-on collision of `examples/two_disk_collision.toml` with beta = 10 s at
//! dt = 1e-5 s: c dT / m = 8.8 for the pair (mu = m/2), far beyond the lagged dashpot's limit
//! (z < 2, here 4.4x over) and its overshoot bound (z < 1), beyond the trapezoidal rule's
//! overshoot bound (z < 2), and harmless for the L-stable method.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("scheme_aware_limits")
        .join(name);
    if dir.exists() {
        fs::remove_dir_all(&dir).unwrap();
    }
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// The collision scene at beta = 10 s, dt = 1e-5 s, with the given `[time]` scheme lines.
fn scene(dir: &Path, scheme_lines: &str) -> PathBuf {
    let base = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/two_disk_collision.toml"),
    )
    .unwrap();
    let text: String = base
        .lines()
        .map(|l| {
            if l.starts_with("beta =") {
                "beta = 10.0".to_string()
            } else if l.starts_with("dt =") {
                format!("dt = 1e-5\n{scheme_lines}")
            } else if l.starts_with("t_end =") {
                "t_end = 0.01".to_string()
            } else {
                l.to_string()
            }
        })
        .map(|l| l + "\n")
        .collect();
    let path = dir.join("scene.toml");
    fs::write(&path, text).unwrap();
    path
}

fn dem(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem"))
        .args(args)
        .output()
        .unwrap()
}

/// `dem check`'s predicted limit (first line) and its stderr warnings.
fn check(scene: &Path) -> (f64, String) {
    let (stdout, stderr) = check_output(scene);
    (predicted_limit(&stdout), stderr)
}

/// `summary.json`'s `warnings` after `dem run`.
fn run_warnings(scene: &Path, out: &Path) -> Vec<String> {
    let o = dem(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(o.status.success(), "{o:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

/// The collision's mode, omega = sqrt(k / mu) (sphere mass of a 7.5 mm disk, Table 4-1).
fn spring_limit() -> f64 {
    let m = 2560.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0075f64.powi(3);
    2.0 / (200.0 / (0.5 * m)).sqrt()
}

#[test]
fn the_l_stable_scheme_is_told_its_own_limit_and_no_warning() {
    let dir = workdir("l_stable");
    let path = scene(&dir, "scheme = \"second_order\"");
    let (limit, stderr) = check(&path);
    assert!((limit - spring_limit()).abs() <= 1e-9 * limit, "{limit}");
    assert!(stderr.is_empty(), "{stderr}");
    assert!(run_warnings(&path, &dir.join("out")).is_empty());
}

#[test]
fn the_trapezoidal_dashpot_is_warned_bounded_but_wrong_in_the_summary_too() {
    let dir = workdir("trapezoidal");
    let path = scene(&dir, "scheme = \"second_order\"\ndamping = \"trapezoidal\"");
    let (limit, stderr) = check(&path);
    assert!((limit - spring_limit()).abs() <= 1e-9 * limit, "{limit}");
    assert!(!stderr.contains("blow up"), "{stderr}");
    assert!(stderr.contains("bounded but wrong"), "{stderr}");
    let warnings = run_warnings(&path, &dir.join("out"));
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].contains("trapezoidal dashpot's factor per step is -6.31e-1"));
    // What the overshoot does to an impact, measured: the pair lets go early and restitutes
    // far above the closed form's 1.1e-7 (the restitution map's beta = 10 s row).
    assert!(
        warnings[1].contains("the restitution of a normal impact, disk on disk")
            && warnings[1].contains("against 1.131"),
        "{warnings:?}"
    );
}

#[test]
fn the_thesis_scheme_is_told_both_its_limit_and_the_overshoot() {
    let dir = workdir("thesis");
    let path = scene(&dir, "scheme = \"thesis\"");
    let (limit, stderr) = check(&path);
    // The lagged limit (2/omega)/(sqrt(1 + zeta^2) + zeta), zeta = beta omega / 2.
    let omega = 2.0 / spring_limit();
    let zeta = 5.0 * omega;
    let lagged = (2.0 / omega) / ((1.0 + zeta * zeta).sqrt() + zeta);
    assert!((limit - lagged).abs() <= 1e-9 * lagged, "{limit} {lagged}");
    assert!(stderr.contains("expected to blow up"), "{stderr}");
    assert!(
        stderr.contains("lagged dashpot's factor per step"),
        "{stderr}"
    );
}

/// A disk whose own weight compresses its floor contact beyond its radius (disk mass, 1 m
/// thick: m g / k_n = 2.2e-2 m against r = 7.5e-3 m) stops on the overlap guard; the summary
/// names the physical cause and suggests no dt (before, it suggested one 476x larger).
#[test]
fn a_physical_overlap_is_reported_as_such_with_no_dt_advice() {
    let dir = workdir("soft");
    let base = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/wall_settling.toml"),
    )
    .unwrap();
    let text = base.replace(
        "mass_model = \"sphere\"",
        "mass_model = \"disk\"\nthickness = 1.0",
    );
    assert_ne!(text, base);
    let path = dir.join("scene.toml");
    fs::write(&path, text).unwrap();
    let out = dir.join("out");
    let o = dem(&[
        "run".as_ref(),
        path.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{o:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let failure = &summary["failure"];
    assert_eq!(failure["reason"], "overlap");
    assert!(failure["suggested_dt"].is_null(), "{failure}");
    assert!(
        failure["cause"]
            .as_str()
            .unwrap()
            .contains("too soft for its mass"),
        "{failure}"
    );
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(stderr.contains("not a time-step problem"), "{stderr}");
}

/// An energy-growth stop under `sliding = "spring"` names the split, not the step; under the
/// default split the same stop is the step's: at a dt beyond the prediction it suggests the
/// predicted dt, and at one within it (where the prediction failed) no dt at all, only why.
#[test]
fn an_energy_growth_stop_under_the_spring_split_names_the_split() {
    use dem_scene::limits::advice;
    use dem_scene::limits::predict_scene;
    use dem_scene::scene::Scene;
    let base = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/wall_settling.toml"),
    )
    .unwrap();
    let failure = dem_kernel::Failure {
        reason: "energy_growth",
        particle: 0,
        t: 0.1,
        quantity: "mechanical energy",
    };
    let spring =
        Scene::from_toml_str(&base.replace("alpha = 0.0 ", "sliding = \"spring\"\nalpha = 0.0 "))
            .unwrap();
    let a = advice(&spring, &predict_scene(&spring), &failure);
    assert_eq!(a.suggested_dt, None);
    assert!(a.cause.unwrap().contains("sliding = \"spring\""));
    let dissipative = Scene::from_toml_str(&base).unwrap();
    let prediction = predict_scene(&dissipative);
    assert!(prediction.suggested_dt() > dissipative.dt());
    let a = advice(&dissipative, &prediction, &failure);
    assert_eq!(a.suggested_dt, None);
    assert!(a.cause.unwrap().contains("within the predicted limit"));
    let coarse = base.replace("dt = 1e-5 ", "dt = 1e-2 ");
    assert_ne!(coarse, base, "the example's dt is 1e-5 s");
    let coarse = Scene::from_toml_str(&coarse).unwrap();
    let prediction = predict_scene(&coarse);
    let a = advice(&coarse, &prediction, &failure);
    assert_eq!(a.suggested_dt, Some(prediction.suggested_dt()));
    assert!(prediction.suggested_dt() < coarse.dt());
    assert_eq!(a.cause, None);
}

/// The dropped disk of the issue (7.5 mm, 1 cm above a floor, beta = 0): its impact at
/// sqrt(2 g h) = 0.44 m/s bounds dt by r / (4 v) = 0.445 x the spring's limit 2/omega, which
/// the linear limit alone did not see. `dem check` warns above the bound, and a run there stops
/// on the step guard (too_fast); below it (0.4 x) the second-order run bounces for 2 s.
#[test]
fn the_impact_bound_is_warned_and_is_where_the_step_guard_trips() {
    let m = 2560.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0075f64.powi(3);
    let limit = 2.0 / (200.0 / m).sqrt();
    let drop = |name: &str, f: f64| {
        let dir = workdir(name);
        let dt = f * limit;
        let steps = dem_kernel::steps_in(2.0, dt) as f64;
        let text = format!(
            "gravity = [0.0, -9.81]\n[material]\ndensity = 2560.0\nkn = 200.0\n\
             friction_angle_deg = 0.0\nbeta = 0.0\nalpha = 0.0\n[time]\ndt = {dt:?}\n\
             t_end = {:?}\noutput_every = {:?}\nscheme = \"second_order\"\n[[walls]]\n\
             point = [0.0, 0.0]\nnormal = [0.0, 1.0]\n[[particles]]\nx = 0.0\ny = 0.0175\n\
             r = 0.0075\n",
            steps * dt,
            steps * dt
        );
        let path = dir.join("scene.toml");
        fs::write(&path, text).unwrap();
        let (_, stderr) = check(&path);
        let out = dir.join("out");
        let o = dem(&[
            "run".as_ref(),
            path.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        let summary: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        (
            stderr.contains("the impact bound"),
            o.status.code(),
            summary,
        )
    };
    let (warned, code, summary) = drop("above", 0.5);
    assert!(warned);
    assert_eq!(code, Some(3));
    assert_eq!(summary["failure"]["reason"], "too_fast");
    let suggested = summary["failure"]["suggested_dt"].as_f64().unwrap();
    let (warned, code, _) = drop("below", 0.4);
    assert!(!warned);
    assert_eq!(code, Some(0));
    // The suggestion after the failure is half the impact bound: below it.
    assert!(suggested < 0.25 * limit, "{suggested} {limit}");
}

// Impacts: the restitution of one impact, and a limit said to be for persistent contacts.

/// Table 4-1's material at contact damping `beta`, no global damping, a floor, and disks of
/// radius `r` (the first on the floor, the others 5 cm apart beside it), at `dt` for `steps`.
fn floor_scene(
    dir: &Path,
    (beta, scheme): (f64, &str),
    (r, disks): (f64, usize),
    (dt, steps): (f64, u32),
) -> PathBuf {
    let mut text = format!(
        "gravity = [0.0, -9.81]\n[material]\ndensity = 2560.0\nkn = 200.0\nkt = 20.0\n\
         friction_angle_deg = 35.0\nbeta = {beta}\nalpha = 0.0\nmass_model = \"sphere\"\n\
         [time]\ndt = {dt}\nt_end = {}\noutput_every = {}\nscheme = \"{scheme}\"\n\
         [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n",
        steps as f64 * dt,
        steps as f64 * dt,
    );
    for k in 0..disks {
        text += &format!("[[particles]]\nx = {}\ny = {r}\nr = {r}\n", 0.05 * k as f64);
    }
    let path = dir.join("scene.toml");
    fs::write(&path, text).unwrap();
    path
}

/// `dem check`'s stdout (the limit and the detail) and stderr (the warnings).
fn check_output(scene: &Path) -> (String, String) {
    let out = dem(&["check".as_ref(), scene.as_os_str()]);
    assert!(out.status.success(), "{out:?}");
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn predicted_limit(stdout: &str) -> f64 {
    stdout
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("predicted_max_dt = "))
        .unwrap()
        .parse()
        .unwrap()
}

/// Item 4: an undamped 7.5 mm disk set on a floor under the thesis scheme at 0.9x the limit
/// `dem check` predicts. Before, check said nothing and the run exited 3 (too_fast): the
/// limit is that of persistent contacts, and the increment onset adds energy at every
/// re-contact. Now check says its limit is for persistent contacts, measures the impact's
/// restitution above 1 and warns that impacts add energy; and the run still stops, as warned.
#[test]
fn a_limit_for_persistent_contacts_says_so_and_impacts_that_add_energy_are_warned() {
    let dir = workdir("undamped");
    let probe = floor_scene(&dir, (0.0, "thesis"), (0.0075, 1), (1e-5, 2000));
    let limit = predicted_limit(&check_output(&probe).0);
    // The spring's own limit 2 sqrt(m / k): nothing damps it.
    let m = 2560.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0075f64.powi(3);
    assert!((limit - 2.0 * (m / 200.0f64).sqrt()).abs() <= 1e-9 * limit);
    let dt = 0.9 * limit;
    let path = floor_scene(&dir, (0.0, "thesis"), (0.0075, 1), (dt, 2000));
    let (stdout, stderr) = check_output(&path);
    assert!(
        stdout.contains("limit is that of persistent contacts"),
        "{stdout}"
    );
    assert!(stderr.contains("can add energy"), "{stderr}");
    assert!(stderr.contains("disk on a wall"), "{stderr}");
    let o = dem(&[
        "run".as_ref(),
        path.as_os_str(),
        "--out".as_ref(),
        dir.join("out").as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{o:?}");
}

/// Item 2: two 5 mm disks at beta = 0.01 s under the L-stable dashpot at dt = 1e-4 s restitute
/// 0.0297 against 0.0281: check names the unresolved mode (the dashpot's, c dT / m*) and a dt
/// within 1e-3; at the study's beta = 0.15 s no restitution warning; a 5 mm disk on the floor
/// at dt = 5e-4 s (omega dT = 0.19, inside the "resolved" range) is warned too.
#[test]
fn an_unresolved_dashpot_is_named_with_the_dt_that_resolves_it() {
    let dir = workdir("l_stable");
    let path = floor_scene(&dir, (0.01, "second_order"), (0.005, 2), (1e-4, 2000));
    let (_, stderr) = check_output(&path);
    let warning = stderr
        .lines()
        .find(|l| l.contains("disk on disk"))
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(
        warning.contains("the dashpot's is the less resolved"),
        "{warning}"
    );
    assert!(warning.contains("s is within 0.001"), "{warning}");
    let study = floor_scene(&dir, (0.15, "second_order"), (0.005, 2), (1e-4, 2000));
    let (stdout, stderr) = check_output(&study);
    assert!(!stderr.contains("restitution"), "{stderr}");
    assert!(
        stdout.contains("impact restitution (disk on disk"),
        "{stdout}"
    );
    let coarse = floor_scene(&dir, (0.01, "second_order"), (0.005, 1), (5e-4, 2000));
    let (_, stderr) = check_output(&coarse);
    assert!(stderr.contains("disk on a wall"), "{stderr}");
}

/// Item 7: a disk resting on a floor at 1.18x the lagged dashpot's limit (Table 4-1's beta =
/// 0.15 s, thesis scheme) stays bounded to t_end and exits 0; its summary no longer says the
/// run "is expected to blow up" (what dem check says before a run), but that it stayed bounded.
#[test]
fn a_run_that_stays_bounded_beyond_the_limit_is_not_said_to_blow_up() {
    let dir = workdir("lagged");
    let probe = floor_scene(&dir, (0.15, "thesis"), (0.0075, 1), (1e-5, 2000));
    let dt = 1.18 * predicted_limit(&check_output(&probe).0);
    let path = floor_scene(&dir, (0.15, "thesis"), (0.0075, 1), (dt, 2000));
    assert!(check_output(&path).1.contains("expected to blow up"));
    let warnings = run_warnings(&path, &dir.join("out"));
    let first = &warnings[0];
    assert!(!first.contains("expected to blow up"), "{first}");
    assert!(first.contains("stayed bounded to its end"), "{first}");
}

/// Item 7: the lagged dashpot's overshoot warning on a settling run that is right. A 7.5 mm
/// disk at rest on a floor, Table 4-1's beta = 0.15 s, thesis scheme at dt = 2.5e-4 s
/// (c dT / m = 1.66: the factor per step is negative) settles within 1e-5 of the static
/// overlap m g / k in 2 s; the warning said the run was "bounded but wrong" with no
/// qualification, and now says that its transients are and a state at rest is not moved.
#[test]
fn the_overshoot_warning_does_not_call_a_right_rest_state_wrong() {
    let dir = workdir("overshoot");
    let dt = 2.5e-4;
    let path = floor_scene(&dir, (0.15, "thesis"), (0.0075, 1), (dt, 8000));
    let (_, stderr) = check_output(&path);
    let warning = stderr
        .lines()
        .find(|l| l.contains("lagged dashpot's factor per step"))
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(warning.contains("transients"), "{warning}");
    assert!(warning.contains("a state at rest"), "{warning}");
    let out = dir.join("out");
    run_warnings(&path, &out);
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let (t, y) = (last[0], last[3]);
    assert!((t - 8000.0 * dt).abs() < 1e-12, "{t}");
    let m = 2560.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0075f64.powi(3);
    let overlap = m * 9.81 / 200.0;
    let err = ((0.0075 - y) - overlap).abs() / overlap;
    assert!(err < 1e-5, "relative overlap error {err}");
}
