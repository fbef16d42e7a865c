//! The study is made of scenes: `dem slopes --scene ID --out FILE` writes the scene of one run
//! of the study and `dem run FILE` reproduces it, with `ds_time_avg_m` and `ds_end_m` in
//! `summary.json` equal to the study's `reports/slopes.csv` values to the last digit (the
//! run goes through the study's own loop). Two runs: the unreinforced packing (j), and a net
//! of breakable springs on packing (a) whose springs all break.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn dem(args: &[&str]) -> std::process::Output {
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    assert!(output.status.success(), "dem {args:?}: {output:?}");
    output
}

/// The committed study's row of `id`: (`ds_end_m`, `ds_time_avg_m`, `springs`, `broken`) as
/// written.
fn study_row(id: &str) -> [String; 4] {
    let csv = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("reports/slopes.csv"))
        .unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let row: Vec<&str> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|r| r[0] == id)
        .unwrap_or_else(|| panic!("{id} not in reports/slopes.csv"));
    ["ds_end_m", "ds_time_avg_m", "springs", "broken"].map(|c| row[column(c)].to_string())
}

/// `"key": value` of a summary, as written.
fn summary_value(summary: &str, key: &str) -> String {
    let needle = format!("\"{key}\": ");
    let at = summary
        .find(&needle)
        .unwrap_or_else(|| panic!("{key}: {summary}"))
        + needle.len();
    summary[at..].split([',', '\n']).next().unwrap().to_string()
}

/// Exports `id`, runs it, and checks both Delta-S figures against the study's row bit for bit;
/// returns the summary, the output directory and the row.
fn reproduce(id: &str, extra: &[&str]) -> (String, PathBuf, [String; 4]) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("slope_scenes")
        .join(id);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.toml");
    let out = dir.join("out");
    dem(&["slopes", "--scene", id, "--out", scene.to_str().unwrap()]);
    let text = fs::read_to_string(&scene).unwrap();
    assert!(text.contains("\n[slope]\n") && text.contains(&format!("id = \"{id}\"")));
    let (scene, out) = (scene.to_str().unwrap(), out.to_str().unwrap());
    dem(&[&["run", scene, "--out", out], extra].concat());
    let out = PathBuf::from(out);
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    let row = study_row(id);
    for (key, study) in [("ds_end_m", &row[0]), ("ds_time_avg_m", &row[1])] {
        let ours = summary_value(&summary, key);
        assert!(
            same_number(&ours, study),
            "{key}: {ours} vs the study's {study}"
        );
    }
    (summary, out, row)
}

/// f64 values as the CSV writes them (`{}`) and as the JSON writes them, compared as numbers
/// bit for bit.
fn same_number(a: &str, b: &str) -> bool {
    a.parse::<f64>().unwrap().to_bits() == b.parse::<f64>().unwrap().to_bits()
}

#[test]
fn an_unreinforced_study_run_is_reproduced_to_the_last_digit() {
    let (summary, out, _) = reproduce("random_packing_j_none_H4.0", &[]);
    assert_eq!(summary_value(&summary, "stable"), "true");
    // Frames every 0.05 s of the 3 s run, time-synchronous like any run.
    assert_eq!(summary_value(&summary, "output_times"), "61");
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 61 * 350);
    assert!(csv.lines().last().unwrap().starts_with("3,349,"));
}

#[test]
fn a_run_with_breakable_springs_is_reproduced_to_the_last_digit() {
    // A small run whose springs all break (2 of 2 since the sliding-force correction; on
    // packing (a), used before, the 25 % deep run now keeps one of its 3).
    // Two threads in the contact pass: the same Delta-S to the last bit.
    let (_, out, [_, _, springs, broken]) =
        reproduce("random_packing_b_25d_H4.0", &["--vtk", "--threads", "2"]);
    assert!(
        springs.parse::<u32>().unwrap() > 0 && broken == springs,
        "{springs} {broken}"
    );
    // The ParaView frames draw the intact springs as lines besides the three walls: all of
    // them at t = 0, none once they have all broken.
    let lines = |k: usize| {
        let frame = fs::read_to_string(out.join(format!("vtk/run_{k:06}.vtp"))).unwrap();
        let at = frame.find("NumberOfLines=\"").unwrap() + "NumberOfLines=\"".len();
        frame[at..]
            .split('"')
            .next()
            .unwrap()
            .parse::<usize>()
            .unwrap()
    };
    let springs: usize = springs.parse().unwrap();
    assert_eq!(lines(0), 3 + springs);
    assert_eq!(lines(60), 3);
}

#[test]
fn an_unknown_study_id_is_bad_input() {
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["slopes", "--scene", "no_such_run", "--out"])
        .arg(std::env::temp_dir().join("dem_no_such_scene.toml"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("no_such_run"));
}

/// A misspelt ablation is refused before any run starts, naming it and the known ones.
#[test]
fn an_unknown_ablation_is_bad_input() {
    let out = std::env::temp_dir().join("dem_unknown_ablation");
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "slopes",
            "--ablation",
            "all-particles+endvalue",
            "--study-out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("--ablation all-particles+endvalue:"),
        "{stderr}"
    );
    assert!(stderr.contains("all-particles+end-value"), "{stderr}");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_slope_table_is_validated_with_the_key_named() {
    use dem_scene::scene::{Scene, SceneError};
    let packing =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("packings/packing_a.toml"))
            .unwrap();
    let table = "\n[slope]\nsurface_rule = \"envelope\"\npattern = \"net\"\nkr_over_kn = 100.0\n\
                 breakable = false\nresists_compression = true\ndrag_h = 4.0\n";
    let scene = Scene::from_toml_str(&format!("{packing}{table}")).unwrap();
    let slope = scene.slope().unwrap();
    assert_eq!(
        (slope.kr_over_kn, slope.drag_h, slope.perturbation()),
        (100.0, 4.0, None)
    );
    let error = |text: String| match Scene::from_toml_str(&text) {
        Err(SceneError::Invalid { key, problem }) => format!("{key}: {problem}"),
        other => panic!("{other:?}"),
    };
    // A plain scene needs the box [0, W] the surface rules read.
    let plain = "[[particles]]\nx = 0.0\ny = 0.0\nr = 0.01\n";
    assert!(error(format!("{plain}{table}")).starts_with("slope: the surface rules read the box"));
    let no_right_wall = packing.replacen("normal = [-1.0, 0.0]", "normal = [0.0, -1.0]", 1);
    assert!(error(format!("{no_right_wall}{table}")).starts_with("slope: the surface rules"));
    assert!(error(format!(
        "{packing}{}",
        table.replace("drag_h = 4.0", "drag_h = -1.0")
    ))
    .starts_with("slope.drag_h: must be >= 0"));
    assert!(error(format!("{packing}{table}perturbation_seed = 3\n"))
        .starts_with("slope.perturbation_amplitude: required"));
    let with_onset = packing.replace("[time]\n", "[time]\nonset = \"overlap\"\n");
    assert!(error(format!("{with_onset}{table}")).starts_with("time.onset: a slope run uses"));
    // An unknown pattern name is a parse error that names the accepted ones.
    match Scene::from_toml_str(&format!(
        "{packing}{}",
        table.replace("\"net\"", "\"grid\"")
    )) {
        Err(e) => assert!(e.to_string().contains("25s"), "{e}"),
        Ok(_) => panic!("accepted"),
    }
}

/// The `[slope]` table of a run with drag coefficient `h` and no reinforcement.
fn drag_only(rule: &str, h: f64) -> String {
    format!(
        "\n[slope]\nsurface_rule = \"{rule}\"\npattern = \"none\"\nkr_over_kn = 0.0\n\
         breakable = false\nresists_compression = false\ndrag_h = {h:?}\n"
    )
}

/// Every frame of a scene's run, and its outcome.
fn run_frames(text: &str) -> (Vec<dem_scene::run::Frame>, dem_scene::run::Outcome) {
    use dem_scene::{run, scene::Scene};
    let scene = Scene::from_toml_str(text).unwrap();
    let mut frames = Vec::new();
    let outcome = run::run(&scene, |f| {
        frames.push(f.clone());
        Ok::<_, std::convert::Infallible>(())
    })
    .unwrap();
    assert!(outcome.stable(), "{:?}", outcome.failure);
    (frames, outcome)
}

/// A plain scene (no packing file) with a `[slope]` table starts as `dem run` starts any plain
/// scene: contacts from their overlaps, the scheme's start rule. With no drag and no springs
/// the study's loop then gives the plain run's frames bit for bit, although it composes its
/// own external forces and ledger.
#[test]
fn a_plain_scene_with_a_slope_table_starts_as_a_plain_run() {
    let heap = dem_scene::heap::heap_scene(60, 2e-5, 0.1, 0.025);
    let (plain, outcome) = run_frames(&heap);
    assert!(outcome.slope.is_none() && outcome.initial_contacts > 0);
    for scheme in ["", "scheme = \"second_order\"\n"] {
        let heap = heap.replace("[time]\n", &format!("[time]\n{scheme}"));
        let (plain, _) = run_frames(&heap);
        let (slope, outcome) = run_frames(&format!("{heap}{}", drag_only("envelope", 0.0)));
        let result = outcome.slope.expect("a slope run's figures");
        assert!(result.ds_end > 0.0 && result.failure.is_none());
        assert_eq!(slope.len(), plain.len());
        for (a, b) in slope.iter().zip(&plain) {
            assert!(a == b, "{scheme}: the frame at step {} differs", a.step);
        }
    }
    // The heap does move: the first and last frames differ.
    assert_ne!(plain[0].pos, plain.last().unwrap().pos);
}

/// The drag of a plain `[slope]` scene on a lone disk in the box without gravity: the
/// envelope rule makes it the surface, and the drag along +x against the global damping
/// `-alpha m v` gives, from rest, with `k = H r / m`:
/// - the thesis's 1 s ramp, `v' + alpha v = k t`:
///   `x(t) = x0 + (k/alpha) (t^2/2 - t/alpha) + (k/alpha^3) (1 - exp(-alpha t))`;
/// - `drag_ramp = 0`, `v' + alpha v = k`: `x(t) = x0 + (k/alpha) (t - (1 - exp(-alpha t))/alpha)`
///   (run with the second-order scheme, whose half-step start keeps a force present at t = 0
///   second order).
///
/// The run reproduces each to O(dt^2); Delta-S, the path length of the surface, is that
/// displacement.
#[test]
fn drag_on_a_lone_disk_follows_its_closed_form() {
    let (x0, r, t): (f64, f64, f64) = (0.06, 0.01, 0.3);
    for (h, ramp, scheme) in [
        (4.0, "", "thesis"),
        (0.2, "drag_ramp = 0.0\n", "second_order"),
    ] {
        let text = format!(
            "gravity = [0.0, 0.0]\n[time]\ndt = 1e-4\nt_end = {t}\noutput_every = 0.1\n\
             scheme = \"{scheme}\"\n\
             [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
             [[walls]]\npoint = [0.0, 0.0]\nnormal = [1.0, 0.0]\n\
             [[walls]]\npoint = [0.12, 0.0]\nnormal = [-1.0, 0.0]\n\
             [[particles]]\nx = {x0}\ny = 0.05\nr = {r}\n{}{ramp}",
            drag_only("envelope", h)
        );
        let scene = dem_scene::scene::Scene::from_toml_str(&text).unwrap();
        let (m, alpha) = (
            scene.setup().particles.mass[0],
            scene.setup().material.alpha,
        );
        assert!(alpha > 0.0);
        let (frames, outcome) = run_frames(&text);
        let k = h * r / m;
        let decay = 1.0 - (-alpha * t).exp();
        let dx = if ramp.is_empty() {
            k / alpha * (t * t / 2.0 - t / alpha) + k / alpha.powi(3) * decay
        } else {
            k / alpha * (t - decay / alpha)
        };
        // Far from the right wall at x = 0.11.
        assert!(x0 + dx < 0.09, "{dx}");
        let last = frames.last().unwrap();
        let moved = last.pos[0].x - x0;
        assert!((moved / dx - 1.0).abs() < 1e-5, "{scheme}: {moved} vs {dx}");
        assert_eq!(last.pos[0].y, 0.05);
        let ds = outcome.slope.unwrap().ds_end;
        assert!(
            (ds / dx - 1.0).abs() < 1e-5,
            "{scheme}: Delta-S {ds} vs {dx}"
        );
    }
}

/// Every run the study makes (its own, the uncertainty copies, the ablation reruns with their
/// alternative readings) is written as a scene that reads back as the same run: the same
/// spec but for the names, and the same number of steps.
#[test]
fn every_study_run_round_trips_through_its_scene() {
    use dem_scene::packing::file;
    use dem_scene::scene::Scene;
    use dem_scene::slope::scene::{scene_text, spec_of};
    use dem_study::slope::catalog::every_run;
    let text =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("packings/packing_a.toml"))
            .unwrap();
    // A few of packing (a)'s disks (the spec, not the packing, is what is checked).
    let packing = file::from_toml(&text).unwrap();
    let p = &packing.particles;
    let disks = p.pos.iter().copied().zip(p.radius.iter().copied()).take(12);
    let small = dem_scene::packing::PackingState {
        particles: dem_scene::packing::particles_at_rest(disks, &packing.material),
        contacts: Default::default(),
        ..packing.clone()
    };
    let specs = every_run(false);
    let with_readings = specs.iter().filter(|s| !s.readings.is_study()).count();
    assert!(with_readings > 30, "{with_readings}");
    for spec in &specs {
        let scene = Scene::from_toml_str(&scene_text(spec, &small)).unwrap();
        let (back, state, _) = spec_of(&scene).unwrap();
        assert_eq!(back.steps(), spec.steps(), "{}", spec.id);
        let names = |s: &dem_scene::slope::RunSpec| dem_scene::slope::RunSpec {
            set: String::new(),
            packing: String::new(),
            t_end: 0.0,
            specimen: None,
            ..s.clone()
        };
        assert_eq!(names(&back), names(spec), "{}", spec.id);
        assert_eq!(state.particles.len(), 12);
    }
}

/// An ablation rerun is a scene too: `dem run` of its export gives its stored result's
/// Delta-S to the last digit; `line` is what its scene must hold for the alternative.
fn reproduce_ablation(id: &str, line: &str) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("slope_scenes")
        .join(id);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let (scene, out) = (dir.join("scene.toml"), dir.join("out"));
    dem(&["slopes", "--scene", id, "--out", scene.to_str().unwrap()]);
    assert!(
        fs::read_to_string(&scene).unwrap().contains(line),
        "{id}: {line}"
    );
    dem(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    let stored = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("slopes/runs/{id}.json")),
    )
    .unwrap();
    for (key, field) in [("ds_end_m", "ds_end"), ("ds_time_avg_m", "ds_time_avg")] {
        let (ours, theirs) = (summary_value(&summary, key), summary_value(&stored, field));
        assert!(
            same_number(&ours, &theirs),
            "{id}: {key}: {ours} vs the stored {theirs}"
        );
    }
}

/// The net's reach doubled (`net_gap`).
#[test]
fn an_ablation_rerun_is_reproduced_to_the_last_digit() {
    reproduce_ablation(
        "identical-envelope_packing_j_net_H4.0_ablation-wider-net",
        "\nnet_gap = 0.005\n",
    );
}

/// Disk mass, on its own packing (`packings-disk/`).
#[test]
fn a_disk_mass_rerun_is_reproduced_to_the_last_digit() {
    reproduce_ablation(
        "identical-envelope_packing_j_bf057_none_H3.2_ablation-disk-mass",
        "\nmass_model = \"disk\"\n",
    );
}
