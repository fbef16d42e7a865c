//! Advice that does not mislead (issue 36 items 14-15, issue 34 item 5): a scene no time step
//! can run is bad input, not a suggestion of dt = 0; an overlap that the scene's own impacts
//! make at any dt is reported as physics, with no dt to retry with.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("failure_advice")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn dem(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem"))
        .args(args)
        .output()
        .unwrap()
}

const FLOOR: &str = "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";

#[test]
fn a_scene_no_time_step_can_run_is_bad_input() {
    let dir = workdir("unresolvable");
    for (name, material, particle) in [
        ("stiff", "[material]\nkn = 1e308\n", "y = 0.0074\n"),
        ("fast", "", "y = 0.0074\nvx = 1e308\n"),
    ] {
        let scene = dir.join(format!("{name}.toml"));
        let text = format!(
            "{material}[time]\ndt = 1e-6\nt_end = 0.001\n{FLOOR}[[particles]]\nx = 0.0\n\
             r = 0.0075\n{particle}"
        );
        fs::write(&scene, text).unwrap();
        let out = dir.join("out");
        for args in [
            vec!["check", scene.to_str().unwrap()],
            vec![
                "run",
                scene.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        ] {
            let output = dem(&args);
            let stderr = String::from_utf8_lossy(&output.stderr);
            assert_eq!(output.status.code(), Some(2), "{name} {args:?}: {stderr}");
            assert!(
                stderr.contains("no time step can run this scene"),
                "{stderr}"
            );
            assert!(!String::from_utf8_lossy(&output.stdout).contains("= 0\n"));
            assert!(!out.exists());
        }
    }
}

#[test]
fn an_impact_too_deep_for_the_spring_at_any_dt_is_reported_as_physics() {
    let dir = workdir("deep_impact");
    // A 5 mm disk dropped from 0.8 m onto K_n = 200 N/m without damping: it arrives at
    // 3.96 m/s and would press the spring v sqrt(m/K_n) = 10 mm deep, twice its radius.
    let scene = dir.join("drop.toml");
    let text = format!(
        "[material]\nbeta = 0.0\n[time]\ndt = 1e-5\nt_end = 1.0\n{FLOOR}[[particles]]\n\
         x = 0.0\ny = 0.8\nr = 0.005\n"
    );
    fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    let output = dem(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("a physical overlap at any dt"), "{stderr}");
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"suggested_dt\": null"), "{summary}");
    // With Table 4-1's beta = 0.15 s the dashpot stops it within 0.2 mm: no failure.
    fs::write(
        &scene,
        fs::read_to_string(&scene)
            .unwrap()
            .replace("beta = 0.0", "beta = 0.15"),
    )
    .unwrap();
    let output = dem(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{output:?}");
}
