//! Bad scene files never panic (issue 7, guard rails): the scene parser and validator in-process
//! over 10^5 generated and mutated TOML texts (proptest), each answered by a clear error or a
//! valid scene (whose prediction and suggested dt are then computed too); and a few hundred
//! generated tiny scenes through the real command line (`dem check`, `dem run`), each ending
//! with status 0, 2 or 3 and never a panic.

use std::fs;
use std::path::Path;
use std::process::Command;

use dem_scene::limits::predict_scene;
use dem_scene::scene::{Scene, SceneError};
use proptest::prelude::*;

/// A deterministic sequence (Knuth's MMIX LCG) driving the generator from one seed.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 16
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 37) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// A number: mostly plausible for `scale`, sometimes zero, negative, huge, tiny, non-finite, or
/// not a number at all.
fn number(g: &mut Lcg, scale: f64) -> String {
    match g.below(20) {
        0 => "0.0".into(),
        1 => format!("{}", -scale * g.unit()),
        2 => "1e308".into(),
        3 => "1e-300".into(),
        4 => ["nan", "inf", "-inf"][g.below(3)].into(),
        5 => "\"abc\"".into(),
        6 => "7".into(),
        7 => "[1.0, 2.0]".into(),
        _ => format!("{}", scale * (0.05 + g.unit())),
    }
}

/// Now and then a third element for a 2-vector (an error naming the key).
fn extra_element(g: &mut Lcg) -> &'static str {
    if g.chance(0.03) {
        [", 0.0", ", \"x\"", ", nan"][g.below(3)]
    } else {
        ""
    }
}

/// A generated scene text (tiny: at most 6 particles, at most 2000 steps when valid).
fn scene_text(g: &mut Lcg) -> String {
    let mut s = String::new();
    if g.chance(0.5) {
        let (gx, gy) = (number(g, 1.0), number(g, -10.0));
        s += &format!("gravity = [{gx}, {gy}{}]\n", extra_element(g));
    }
    if g.chance(0.8) {
        s += "[material]\n";
        for (key, scale) in [
            ("density", 2560.0),
            ("kn", 200.0),
            ("kt", 20.0),
            ("friction_angle_deg", 60.0),
            ("cohesion", 1e-3),
            ("beta", 0.02),
            ("alpha", 5.0),
            ("thickness", 1.0),
            ("damping_ratio", 1.0),
            ("damping_ratio_radius", 0.01),
        ] {
            if g.chance(0.3) {
                s += &format!("{key} = {}\n", number(g, scale));
            }
        }
        if g.chance(0.2) {
            s += [
                "mass_model = \"disk\"\n",
                "mass_model = \"sphere\"\n",
                "mass_model = 3\n",
            ][g.below(3)];
        }
        if g.chance(0.03) {
            s += "unknown_key = 1.0\n";
        }
    }
    let dt = [1e-4, 5e-5, 1e-3, 2e-2][g.below(4)];
    let steps = 1 + g.below(2000);
    s += "[time]\n";
    if g.chance(0.95) {
        s += &format!(
            "dt = {}\n",
            if g.chance(0.9) {
                format!("{dt}")
            } else {
                number(g, dt)
            }
        );
    }
    s += &format!(
        "t_end = {}\n",
        if g.chance(0.9) {
            format!("{}", steps as f64 * dt)
        } else {
            number(g, 0.01)
        }
    );
    s += &format!(
        "output_every = {}\n",
        if g.chance(0.9) {
            format!("{}", (1 + g.below(steps)) as f64 * dt)
        } else {
            number(g, 0.01)
        }
    );
    if g.chance(0.2) {
        s += [
            "start = \"half_step\"\n",
            "tangential_history = \"rotate\"\n",
            "scheme = \"x\"\n",
        ][g.below(3)];
    }
    for _ in 0..g.below(3) {
        let (nx, ny) = if g.chance(0.9) {
            ("0.0".into(), "1.0".into())
        } else {
            (number(g, 1.0), number(g, 1.0))
        };
        s += &format!(
            "[[walls]]\npoint = [0.0, {}{}]\nnormal = [{nx}, {ny}{}]\n",
            -0.01 * g.unit(),
            extra_element(g),
            extra_element(g)
        );
    }
    let n = if g.chance(0.03) { 0 } else { 1 + g.below(6) };
    for k in 0..n {
        let r = if g.chance(0.9) {
            format!("{}", 0.005 + 0.005 * g.unit())
        } else {
            number(g, 0.01)
        };
        s += &format!(
            "[[particles]]\nx = {}\ny = {}\nr = {r}\n",
            if g.chance(0.95) {
                format!("{}", 0.015 * k as f64 + 0.003 * g.unit())
            } else {
                number(g, 0.1)
            },
            if g.chance(0.95) {
                format!("{}", 0.004 + 0.03 * g.unit())
            } else {
                number(g, 0.1)
            },
        );
        if g.chance(0.3) {
            s += &format!("vx = {}\nvy = {}\n", number(g, 0.5), number(g, -0.5));
        }
        if g.chance(0.1) {
            s += &format!("omega = {}\n", number(g, 10.0));
        }
    }
    s
}

/// Random edits of a text: delete, duplicate, replace or insert bytes and lines.
fn mutate(g: &mut Lcg, text: &str) -> String {
    let mut b = text.as_bytes().to_vec();
    for _ in 0..1 + g.below(4) {
        let at = if b.is_empty() { 0 } else { g.below(b.len()) };
        match g.below(6) {
            0 if !b.is_empty() => {
                b.remove(at);
            }
            1 => {
                let chars = b"=[]\".#\n-e9,{}";
                b.insert(at, chars[g.below(chars.len())]);
            }
            2 if !b.is_empty() => b[at] = (g.next() % 128) as u8,
            3 => {
                let piece: Vec<u8> = b[at..(at + g.below(24)).min(b.len())].to_vec();
                b.splice(at..at, piece).for_each(drop);
            }
            4 => {
                let end = b[at..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map_or(b.len(), |p| at + p);
                b.drain(at..end);
            }
            _ => {
                let extra = "\n[[particles]]\nx = 0.0\ny = 0.0\nr = 1e-9\n";
                b.splice(at..at, extra.bytes()).for_each(drop);
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Parses and validates `text`; a valid scene is also predicted. Errors must say something.
fn answer(text: &str) -> bool {
    match Scene::from_toml_str(text) {
        Ok(scene) => {
            let p = predict_scene(&scene);
            // Zero only where a stiffness overflows the eigenproblem (K near f64::MAX).
            assert!(p.max_dt >= 0.0, "{text}\n{p:?}");
            assert!(
                dem_scene::limits::predict_scene(&scene).suggested_dt() >= 0.0,
                "{text}"
            );
            true
        }
        Err(SceneError::Syntax(m)) => {
            assert!(!m.trim().is_empty(), "empty syntax error for\n{text}");
            false
        }
        Err(SceneError::Invalid { key, problem }) => {
            assert!(!key.is_empty() && !problem.is_empty(), "{text}");
            false
        }
    }
}

/// Inputs per in-process test (two tests: 10^5 in all).
const CASES: u32 = 50_000;

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn generated_scenes_never_panic(seed in any::<u64>()) {
        answer(&scene_text(&mut Lcg(seed)));
    }

    #[test]
    fn mutated_scenes_never_panic(seed in any::<u64>()) {
        let mut g = Lcg(seed);
        let base = scene_text(&mut g);
        answer(&mutate(&mut g, &base));
    }
}

/// A few hundred generated scenes through the command line.
#[test]
fn generated_scenes_through_the_command_line_exit_0_2_or_3() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz_scenes");
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let mut g = Lcg(2017);
    // A second stream picks half of the scenes with a [material] table to run the spring
    // sliding split instead of the default dissipative one (the first stream's scenes stay as
    // they were).
    let mut split = Lcg(7);
    let mut statuses = [0usize; 4];
    let mut valid = 0;
    while valid < 300 {
        let mut text = scene_text(&mut g);
        if split.chance(0.5) {
            text = text.replacen("[material]\n", "[material]\nsliding = \"spring\"\n", 1);
        }
        // Valid: the scene validates and some time step can run it (`dem check` and `dem run`
        // refuse one whose suggested dt is not a positive number, e.g. gravity = 1e308).
        let is_valid = Scene::from_toml_str(&text).is_ok_and(|s| {
            dem_scene::limits::predict_scene(&s)
                .unresolvable()
                .is_none()
        });
        if !is_valid && g.chance(0.8) {
            continue; // mostly valid scenes: they exercise the runs; a few bad ones exit 2
        }
        valid += is_valid as usize;
        let scene = dir.join("scene.toml");
        fs::write(&scene, &text).unwrap();
        for args in [vec!["check"], vec!["run", "--out", "out"]] {
            let out = Command::new(env!("CARGO_BIN_EXE_dem"))
                .current_dir(&dir)
                .arg(args[0])
                .arg(&scene)
                .args(&args[1..])
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            let code = out.status.code().expect("exited, not killed");
            assert!(
                !stderr.contains("panicked"),
                "{args:?} panicked on\n{text}\n{stderr}"
            );
            assert!(
                matches!(code, 0 | 2 | 3),
                "{args:?} exit {code} on\n{text}\n{stderr}"
            );
            assert_eq!(code == 2, !is_valid, "{args:?} on\n{text}\n{stderr}");
            if args[0] == "run" {
                statuses[code as usize] += 1;
            }
        }
    }
    assert!(statuses[0] > 100, "most runs succeed: {statuses:?}");
    eprintln!(
        "dem run exit statuses 0/2/3: {} / {} / {}",
        statuses[0], statuses[2], statuses[3]
    );
}
