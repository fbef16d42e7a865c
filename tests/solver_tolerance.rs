//! The L-stable solver's stopping rule on the scene that showed it could be too loose: a net
//! of tension-only springs of K_r = 100 K_n (undamped, stiff) over packing (j) at H = 4 cm
//! under the spring sliding split. Stopped at a tenth of the step's error estimate alone, the
//! solves' errors fed the spring net until a disk was pushed through its neighbour
//! (`overlap`, t = 1.59 s; four more net runs of the study did the same); with the rule's cap
//! at a share of the step's velocity change (`CHANGE_SHARE` in kernel/src/implicit/mod.rs)
//! the run reaches its end.

use std::fs;
use std::path::PathBuf;
use std::process::Command;

const RUN: &str = "identical-envelope_packing_j_bf025_net_H4.0_ablation-spring-split";

#[test]
fn a_stiff_spring_net_runs_to_its_end_under_the_l_stable_solver() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("solver_tolerance");
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let (scene, out) = (dir.join("scene.toml"), dir.join("out"));
    let dem = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_dem"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .output()
            .unwrap()
    };
    let export = dem(&["slopes", "--scene", RUN, "--out", scene.to_str().unwrap()]);
    assert!(export.status.success(), "{export:?}");
    let text = fs::read_to_string(&scene).unwrap();
    assert!(text.contains("scheme = \"second_order\"") && text.contains("pattern = \"net\""));
    let run = dem(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(run.status.success(), "{run:?}\n{summary}");
    assert!(summary.contains("\"stable\": true"), "{summary}");
    assert!(summary.contains("\"t_end\": 3.0"), "{summary}");
}
