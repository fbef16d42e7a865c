//! The packings' settling runs are scenes: a `[settle]` table stops `dem run` at the first
//! check at which the packing is at rest and `dem run` writes that state as `packing.toml`;
//! `[body_force]` is the flattening force of thesis 4.1. Both are validated with the key named.

use std::fs;
use std::path::PathBuf;
use std::process::Command;

use dem_kernel::Material;
use dem_scene::packing::file;
use dem_scene::run;
use dem_scene::scene::{Scene, SceneError};
use dem_scene::settle::Criterion;
use dem_study::packing::design;
use dem_study::packing::study::settling_scene;
use dem_study::packing::{generate, Domain, GenerationSpec};

/// The settling scene of a small heap of about 30 disks in a 12 cm box.
fn small_heap(criterion: &Criterion) -> String {
    let spec = GenerationSpec {
        domain: Domain::heap(0.12, 0.07, 0.04).unwrap(),
        spacing: 0.03,
        r_min: 0.005,
        r_max: 0.01,
        seed: 11,
    };
    let specimen = generate(&spec).unwrap();
    settling_scene(
        (&specimen, 0.12),
        &Material::table_4_1(),
        design::DT,
        None,
        criterion,
    )
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("settle_scenes")
        .join(name);
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn dem_run(scene: &str, name: &str) -> (std::process::Output, PathBuf) {
    let d = dir(name);
    let path = d.join("scene.toml");
    fs::write(&path, scene).unwrap();
    let out = d.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .args(["run"])
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    (output, out)
}

#[test]
fn dem_run_of_a_settling_scene_stops_at_rest_and_writes_the_packing() {
    let text = small_heap(&Criterion::packing(0.2, 6.0));
    let (output, out) = dem_run(&text, "settles");
    assert!(output.status.success(), "{output:?}");
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"settled\": true"), "{summary}");
    // The library's run of the same scene settles at the same time in the same state, and
    // the packing file holds that state to the bit.
    let outcome = run::run(&Scene::from_toml_str(&text).unwrap(), |_| {
        Ok::<_, std::convert::Infallible>(())
    })
    .unwrap();
    let (k, state) = outcome.settling.unwrap().settled.unwrap();
    let t = run::output_time(k, design::DT);
    assert!((0.2..6.0).contains(&t), "{t}");
    assert!(
        summary.contains(&format!("\"settled_t\": {t},")),
        "{summary}"
    );
    let packing = file::from_toml(&fs::read_to_string(out.join("packing.toml")).unwrap()).unwrap();
    assert_eq!(packing, *state);
    // At rest by the criterion: no half-step speed reaches 1e-4 m/s.
    assert!(packing.particles.vel.iter().all(|v| v.norm() < 1e-4));
    // The last frame is the settled time (after the frames every 0.1 s).
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let last_t: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(last_t, t);
}

#[test]
fn a_settling_scene_that_is_not_at_rest_by_t_end_says_so_and_writes_no_packing() {
    let text = small_heap(&Criterion::packing(0.2, 0.3));
    let (output, out) = dem_run(&text, "not_settled");
    assert!(output.status.success(), "{output:?}");
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"settled\": false"), "{summary}");
    assert!(summary.contains("\"settled_t\": null"), "{summary}");
    // Checks at 0.01 s intervals from t_min = 0.2 s to t_end = 0.3 s, both included (the
    // count once included the 19 residuals before t_min, which are never judged).
    assert!(summary.contains("\"checks\": 11,"), "{summary}");
    assert!(!out.join("packing.toml").exists());
}

fn problem(text: &str) -> String {
    match Scene::from_toml_str(text) {
        Err(SceneError::Invalid { key, problem }) => format!("{key}: {problem}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn settle_and_body_force_tables_are_validated_with_the_key_named() {
    let text = small_heap(&Criterion::packing(0.2, 6.0));
    let scene = Scene::from_toml_str(&text).unwrap();
    let settle = scene.settle().unwrap();
    assert_eq!(settle.check_steps, 1000);
    assert_eq!(settle.criterion, Criterion::packing(0.2, 6.0));
    let replace = |a: &str, b: &str| {
        assert!(text.contains(a), "{a}");
        text.replace(a, b)
    };
    assert!(
        problem(&replace("check_every = 0.01", "check_every = 0.0100005"))
            .starts_with("settle.check_every: must be a whole number of steps")
    );
    assert!(problem(&replace("t_min = 0.2", "t_min = 6.0"))
        .starts_with("settle.t_min: must be before time.t_end = 6 s"));
    assert!(problem(&replace("max_speed = 0.0001", "max_speed = 0.0"))
        .starts_with("settle.max_speed: must be > 0"));
    let body = "\n[body_force]\nline_slope = -0.24\nline_intercept = 0.12\npeak = -0.25\n";
    assert!(problem(&format!("{text}{body}")).starts_with("body_force.peak: must be >= 0"));
    let body = body.replace("-0.25", "0.25");
    let force = *Scene::from_toml_str(&format!("{text}{body}"))
        .unwrap()
        .body_force()
        .unwrap();
    assert_eq!((force.peak, force.ramp, force.g), (0.25, 1.0, 9.81));
    // Not with [slope], which runs to t_end with forces of its own.
    let slope = "\n[slope]\nsurface_rule = \"envelope\"\npattern = \"none\"\nkr_over_kn = 0.0\n\
                 breakable = false\nresists_compression = false\ndrag_h = 4.0\n";
    assert!(problem(&format!("{text}{slope}")).starts_with("settle: not with [slope]"));
    // A key of [settle] misplaced in [time] is named with its table.
    let misplaced = replace("[time]\n", "[time]\nforce_ratio = 0.1\n");
    match Scene::from_toml_str(&misplaced) {
        Err(e) => assert!(e.to_string().contains("[settle]"), "{e}"),
        Ok(_) => panic!("accepted"),
    }
}

/// The example of docs/command-line.md settles: `examples/settling_heap.toml` comes to rest
/// before its `t_end`, in a state at rest by its own criterion.
#[test]
fn the_settling_example_settles() {
    let text = fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/settling_heap.toml"),
    )
    .unwrap();
    let scene = Scene::from_toml_str(&text).unwrap();
    let max_speed = scene.settle().unwrap().criterion.max_speed;
    let outcome = run::run(&scene, |_| Ok::<_, std::convert::Infallible>(())).unwrap();
    let (k, state) = outcome
        .settling
        .unwrap()
        .settled
        .expect("at rest before t_end");
    assert!(k < scene.steps());
    assert!(state.particles.vel.iter().all(|v| v.norm() < max_speed));
}

/// `[settle]` reads the forces of the step taken under every scheme and damping (issue 34,
/// item 6): the example heap comes to rest before its `t_end` under the second-order scheme
/// and under the implicit dashpots alone, where the force ratio read 1 (the implicit steps'
/// forces were not the ones it summed) and the runs went on to `t_end`; and `dem run` of the
/// second-order scene writes the packing, which `dem run` continues.
#[test]
fn the_settling_example_settles_under_every_damping() {
    let text = fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/settling_heap.toml"),
    )
    .unwrap();
    for time in [
        "scheme = \"second_order\"",
        "damping = \"l_stable\"",
        "damping = \"trapezoidal\"",
    ] {
        let variant = text.replace("[time]\n", &format!("[time]\n{time}\n"));
        let scene = Scene::from_toml_str(&variant).unwrap();
        let outcome = run::run(&scene, |_| Ok::<_, std::convert::Infallible>(())).unwrap();
        let settling = outcome.settling.unwrap();
        let (k, _) = settling.settled.expect("at rest before t_end");
        assert!(k < scene.steps(), "{time}");
    }
    let second_order = text.replace("[time]\n", "[time]\nscheme = \"second_order\"\n");
    let (output, out) = dem_run(&second_order, "second_order_settles");
    assert!(output.status.success(), "{output:?}");
    let packing = fs::read_to_string(out.join("packing.toml")).unwrap();
    // It resumes under the scheme it settled with, not the thesis's.
    let resumed = Scene::from_toml_str(&packing).unwrap();
    assert_eq!(
        resumed.options(),
        Scene::from_toml_str(&second_order).unwrap().options()
    );
    let short = packing.replace("t_end = 1.0\n", "t_end = 0.05\n");
    assert_ne!(short, packing, "the packing file's t_end");
    let (output, out) = dem_run(&short, "second_order_resumes");
    assert!(output.status.success(), "{output:?}");
    assert!(out.join("summary.json").exists());
}
