//! What `dem run` shows a user beyond the CSV: the ParaView series (`--vtk`), the quick plots
//! (`--plot`), the closing line, the detection chosen by the scene's size and `--threads`
//! giving the same bytes as one thread.

use std::fs;
use std::path::PathBuf;
use std::process::{Command, Output};

use dem_scene::heap::heap_scene;

/// Writes the scene `text` into a fresh directory for one test and runs `dem run` on it with
/// `--out DIR/out` and the extra arguments; returns the output directory and what dem said.
fn run_scene(test: &str, text: &str, extra: &[&str]) -> (PathBuf, Output) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_run_outputs")
        .join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.toml");
    fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    (out, output)
}

/// The summary without its two measurement lines (wall clock and peak memory).
fn summary_without_timing(dir: &std::path::Path) -> String {
    fs::read_to_string(dir.join("summary.json"))
        .unwrap()
        .lines()
        .filter(|l| !l.contains("\"wall_clock_s\"") && !l.contains("\"peak_rss_bytes\""))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn vtk_series_has_one_frame_per_output_time_with_particles_and_walls() {
    let (out, _) = run_scene("vtk", &heap_scene(30, 2e-5, 0.02, 0.005), &["--vtk"]);
    let pvd = fs::read_to_string(out.join("vtk/run.pvd")).unwrap();
    let times: Vec<&str> = pvd
        .lines()
        .filter_map(|l| l.split("timestep=\"").nth(1))
        .map(|rest| rest.split('"').next().unwrap())
        .collect();
    assert_eq!(times, ["0", "0.005", "0.01", "0.015", "0.02"]);
    for k in 0..times.len() {
        let frame = fs::read_to_string(out.join(format!("vtk/run_{k:06}.vtp"))).unwrap();
        // 30 disks and three walls, each wall two points and one line.
        assert!(
            frame.contains("NumberOfPoints=\"36\" NumberOfVerts=\"30\" NumberOfLines=\"3\""),
            "{k}"
        );
        for name in ["radius", "velocity", "omega", "contact_force"] {
            assert!(frame.contains(&format!("Name=\"{name}\"")), "{k}: {name}");
        }
        assert!(frame.trim_end().ends_with("</VTKFile>"));
    }
}

#[test]
fn plots_and_a_closing_line() {
    let (out, output) = run_scene("plot", &heap_scene(12, 2e-5, 0.01, 0.005), &["--plot"]);
    for name in ["last_frame.svg", "kinetic_energy.svg"] {
        let svg = fs::read_to_string(out.join(name)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
    }
    let last = fs::read_to_string(out.join("last_frame.svg")).unwrap();
    assert_eq!(last.matches("<circle").count(), 12);
    let stdout = String::from_utf8(output.stdout).unwrap();
    assert!(
        stdout.contains(&out.display().to_string())
            && stdout.contains("501 steps of 12 particles")
            && stdout.contains("particle-steps/s"),
        "{stdout}"
    );
}

#[test]
fn detection_follows_the_scene_size_and_threads_give_the_same_bytes() {
    let scene = heap_scene(60, 2e-5, 0.05, 0.01);
    let (one, _) = run_scene("threads1", &scene, &[]);
    let (two, _) = run_scene("threads2", &scene, &["--threads", "2"]);
    assert_eq!(
        fs::read(one.join("trajectory.csv")).unwrap(),
        fs::read(two.join("trajectory.csv")).unwrap()
    );
    let summary = summary_without_timing(&one);
    assert_eq!(summary, summary_without_timing(&two));
    assert!(
        summary.contains("\"pair_detection\": \"nbs_skin\""),
        "{summary}"
    );
    let (small, _) = run_scene("small", &heap_scene(3, 2e-5, 0.001, 0.001), &[]);
    assert!(summary_without_timing(&small).contains("\"pair_detection\": \"all_pairs\""));
}

#[test]
fn times_are_printed_to_the_decimals_of_dt() {
    // As products, 3000 x 1e-5 is 0.030000000000000002 and 9000 x 1e-5 0.09000000000000001.
    let (out, _) = run_scene("times", &heap_scene(2, 1e-5, 0.09, 0.03), &[]);
    let summary = summary_without_timing(&out);
    assert!(summary.contains("\"t_end\": 0.09,"), "{summary}");
    assert!(summary.contains("\"output_every\": 0.03,"), "{summary}");
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let times: Vec<&str> = csv
        .lines()
        .skip(1)
        .step_by(2)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(times, ["0", "0.03", "0.06", "0.09"]);
}
