//! Scene input is strictly what it says: 2-vectors of exactly two numbers, keys in the wrong
//! table named with their home, line and column for bytes that are not UTF-8, the counts of a
//! saved state, wall overlaps the load does not explain, centres the guard rail would stop.

use super::placement::places;
use super::*;
use crate::limits::predict_scene;

fn err(text: &str) -> String {
    Scene::from_toml_str(text).unwrap_err().to_string()
}

const PARTICLE: &str = "[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0075\n";
const FLOOR: &str = "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";

#[test]
fn a_2_vector_is_exactly_two_finite_numbers() {
    let table: &[(&str, &str)] = &[
        (
            "gravity = [0, -9.81, 1e308, \"x\", nan]\n",
            "gravity: expected 2 numbers, got 5: [0, -9.81, 1e308, \"x\", nan]",
        ),
        ("gravity = []\n", "gravity: expected 2 numbers, got 0: []"),
        (
            "gravity = [0, \"x\"]\n",
            "gravity: expected 2 numbers, got [0, \"x\"] (\"x\" is a string)",
        ),
        (
            "gravity = [0, -inf]\n",
            "gravity: must be finite, got [0, -inf]",
        ),
        (
            "[[walls]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0]\n",
            "walls[0].point: expected 2 numbers, got 3",
        ),
        (
            "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0, 1, \"junk\"]\n",
            "walls[0].normal: expected 2 numbers, got 3: [0, 1, \"junk\"]",
        ),
        (
            "[[walls]]\npoint = [0.0, 0.0]\nnormal = [[0.0], 1.0]\n",
            "walls[0].normal: expected 2 numbers, got [[0.0], 1.0] ([0.0] is a array)",
        ),
    ];
    for (extra, needle) in table {
        let message = err(&format!("{extra}{PARTICLE}"));
        assert!(
            message.contains(needle),
            "{extra:?}: {message:?} lacks {needle:?}"
        );
    }
    let ints = Scene::from_toml_str(&format!("gravity = [0, -10]\n{PARTICLE}")).unwrap();
    assert_eq!(ints.setup().gravity, dem_kernel::Vec2::new(0.0, -10.0));
}

/// A text with `key = 1` placed in the table `at`.
fn with_key_in(at: &str, array: bool, key: &str) -> String {
    let line = format!("{key} = 1\n");
    match (at, array) {
        ("", _) => format!("{line}{PARTICLE}"),
        ("particles", _) => format!("{PARTICLE}{line}"),
        ("walls", _) => format!("{FLOOR}{line}{PARTICLE}"),
        (table, true) => format!("{PARTICLE}[[{table}]]\n{line}"),
        (table, false) => format!("[{table}]\n{line}{PARTICLE}"),
    }
}

#[test]
fn every_known_key_in_a_wrong_table_is_told_where_it_belongs() {
    let places = places();
    let mut checked = 0;
    for at in &places {
        for home in places.iter().filter(|h| h.name != at.name) {
            for key in home.keys.iter().filter(|k| !at.keys.contains(k)) {
                let message = err(&with_key_in(at.name, at.array, key));
                let needle = format!("`{key}` belongs {}, not {}", home.location(), at.location());
                assert!(message.contains(&needle), "{message:?} lacks {needle:?}");
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn misplaced_keys_name_the_key_as_written_and_its_line() {
    let text = format!("[time]\ndt = 1e-5\n[material]\ndt = 1e-6\n{PARTICLE}");
    assert_eq!(
        err(&text),
        "material.dt: `dt` belongs in [time], not in [material] (line 4, column 1)"
    );
    assert_eq!(
        err(&format!("dt = 1e-6\n{PARTICLE}")),
        "dt: `dt` belongs in [time], not at the top level (line 1, column 1)"
    );
    let late = format!("[material]\nkn = 200.0\ngravity = [0.0, -1.0]\n{PARTICLE}");
    assert_eq!(
        err(&late),
        "material.gravity: `gravity` belongs at the top level, not in [material] (line 3, \
         column 1); top-level keys go before the first table header"
    );
    let second = format!("{PARTICLE}{PARTICLE}point = [0.0, 0.0]\n");
    assert!(
        err(&second).starts_with("particles[1].point: `point` belongs in [[walls]]"),
        "{}",
        err(&second)
    );
    // A key known nowhere keeps the parser's message with the table's keys.
    assert!(err(&format!("[material]\nfoo = 1\n{PARTICLE}")).contains("unknown field `foo`"));
}

#[test]
fn bytes_that_are_not_utf8_are_reported_by_line_and_column() {
    let mut bytes = b"[material]\nkn = 200.0\n# caf\xc3\xa9 ".to_vec();
    bytes.extend_from_slice(b"\xff\xfe\n");
    bytes.extend_from_slice(PARTICLE.as_bytes());
    let message = Scene::from_toml_bytes(&bytes).unwrap_err().to_string();
    assert_eq!(
        message,
        "not UTF-8 text: invalid byte 0xff at line 3, column 8"
    );
    assert!(Scene::from_toml_bytes(PARTICLE.as_bytes()).is_ok());
}

/// A saved state of two disks, one on the floor, with `version` and `counts` header lines.
fn saved(header: &str) -> String {
    format!(
        "{header}\n{FLOOR}[[particles]]\nx = 0.0\ny = 0.0074\nr = 0.0075\n[[particles]]\nx = 0.1\n\
         y = 0.0074\nr = 0.0075\n[[contacts]]\ni = 0\nwall = 0\nf_n = -0.02\nf_t = 0.0\n\
         n = [0.0, -1.0]\n[[contacts]]\ni = 1\nwall = 0\nf_n = -0.02\nf_t = 0.0\nn = [0.0, -1.0]\n"
    )
}

#[test]
fn a_saved_state_carries_counts_that_must_match() {
    let whole = "format_version = 2\nparticle_count = 2\ncontact_count = 2";
    let scene = Scene::from_toml_str(&saved(whole)).unwrap();
    assert_eq!(scene.saved_history().unwrap().walls.len(), 2);
    let table: &[(&str, &str)] = &[
        (
            "format_version = 2\nparticle_count = 3\ncontact_count = 2",
            "particle_count: the file says 3 [[particles]] entries but holds 2",
        ),
        (
            "format_version = 2\nparticle_count = 2\ncontact_count = 3",
            "contact_count: the file says 3 [[contacts]] entries but holds 2",
        ),
        (
            "format_version = 2\nparticle_count = 2\ncontact_count = -2",
            "contact_count: the file says -2",
        ),
        (
            "format_version = 2\nparticle_count = 2",
            "contact_count: is required with format_version = 2",
        ),
        (
            "format_version = 2\ncontact_count = 2",
            "particle_count: is required with format_version = 2",
        ),
        (
            "format_version = 1",
            "format_version: 1 is an older packing format without particle_count and \
             contact_count",
        ),
        (
            "format_version = 3\nparticle_count = 2\ncontact_count = 2",
            "format_version: this build reads format_version = 2, got 3",
        ),
        (
            "particle_count = 2\ncontact_count = 2",
            "contacts: belongs to a saved state, which needs format_version = 2",
        ),
    ];
    for (header, needle) in table {
        let message = err(&saved(header));
        assert!(
            message.contains(needle),
            "{header:?}: {message:?} lacks {needle:?}"
        );
    }
    let plain = format!("particle_count = 1\n{PARTICLE}");
    assert!(err(&plain).starts_with("particle_count: belongs to a saved state"));
}

#[test]
fn the_tables_a_saved_state_lists_must_be_the_ones_it_holds() {
    let counts = "format_version = 2\nparticle_count = 2\ncontact_count = 2";
    let settle = "[settle]\ncheck_every = 0.1\n";
    let with =
        |tables: &str, tail: &str| format!("{}{tail}", saved(&format!("{counts}\n{tables}")));
    assert!(Scene::from_toml_str(&with("tables = [\"settle\"]", settle)).is_ok());
    assert!(
        Scene::from_toml_str(&with("", settle)).is_ok(),
        "unlisted tables are not checked"
    );
    for (tables, tail, needle) in [
        (
            "tables = [\"settle\"]",
            "",
            "tables: the file says it holds a [settle] table but has none: it was cut short",
        ),
        (
            "tables = []",
            settle,
            "tables: the file holds a [settle] table it does not list",
        ),
        (
            "tables = [\"roots\"]",
            "",
            "tables: \"roots\" is not a table",
        ),
    ] {
        let message = err(&with(tables, tail));
        assert!(
            message.contains(needle),
            "{tables:?}: {message:?} lacks {needle:?}"
        );
    }
    let plain = format!("tables = []\n{PARTICLE}");
    assert!(err(&plain).starts_with("tables: belongs to a saved state"));
}

#[test]
fn a_saved_state_cut_anywhere_is_refused() {
    let text = saved("format_version = 2\nparticle_count = 2\ncontact_count = 2");
    let whole = text.trim_end();
    for end in 0..whole.len() {
        let cut = &text[..end];
        assert!(
            Scene::from_toml_str(cut).is_err(),
            "a file cut after {end} bytes was accepted:\n{cut}"
        );
    }
}

/// One disk of radius 7.5 mm with its centre `y` above a floor, optionally in zero gravity.
fn on_floor(y: f64, gravity: &str) -> Scene {
    let text = format!("{gravity}\n{FLOOR}[[particles]]\nx = 0.0\ny = {y:?}\nr = 0.0075\n");
    Scene::from_toml_str(&text).unwrap()
}

#[test]
fn a_wall_overlap_beyond_its_load_is_warned_about() {
    let r = 0.0075;
    let deep = on_floor(0.27 * r, "");
    assert_eq!(deep.warnings().len(), 1, "{:?}", deep.warnings());
    let w = &deep.warnings()[0];
    assert!(
        w.starts_with("particles[0]: overlaps walls[0] by 0.005475 m (0.730 r)"),
        "{w}"
    );
    // Resting at its static overlap m g / K_n, and at twice it: explained.
    let m = dem_kernel::MassModel::Sphere.mass(r, 2560.0);
    let static_overlap = m * 9.81 / 200.0;
    assert!(on_floor(r - static_overlap, "").warnings().is_empty());
    assert!(on_floor(r - 2.0 * static_overlap, "").warnings().is_empty());
    assert_eq!(on_floor(r - 4.0 * static_overlap, "").warnings().len(), 1);
    // Zero gravity: nothing presses the disk into the wall; 1 % of r is tolerated.
    let zero_g = "gravity = [0.0, 0.0]";
    assert!(on_floor(0.995 * r, zero_g).warnings().is_empty());
    assert_eq!(on_floor(0.95 * r, zero_g).warnings().len(), 1);
    // Gravity pulling away from the wall explains nothing either.
    assert_eq!(
        on_floor(0.95 * r, "gravity = [0.0, 9.81]").warnings().len(),
        1
    );
}

#[test]
fn a_wall_overlap_pressed_by_the_disks_above_is_not_warned_about() {
    // A column of 5 disks in zero gravity, each overlapping the next by 0.1 r and the bottom
    // one overlapping the floor by 0.1 r: every push is explained by the one above.
    let r = 0.0075;
    let mut text = format!("gravity = [0.0, 0.0]\n{FLOOR}");
    for k in 0..5 {
        text += &format!(
            "[[particles]]\nx = 0.0\ny = {:?}\nr = {r}\n",
            0.9 * r + k as f64 * 1.9 * r
        );
    }
    let scene = Scene::from_toml_str(&text).unwrap();
    assert!(scene.warnings().is_empty(), "{:?}", scene.warnings());
    // Without the disk above, the bottom disk's overlap is unexplained.
    let alone = text
        .split("[[particles]]")
        .take(2)
        .collect::<Vec<_>>()
        .join("[[particles]]");
    assert_eq!(Scene::from_toml_str(&alone).unwrap().warnings().len(), 1);
}

#[test]
fn a_saved_state_is_not_warned_about_its_wall_overlaps() {
    let header = "format_version = 2\nparticle_count = 2\ncontact_count = 2\ngravity = [0.0, 0.0]";
    let deep = saved(header).replace("y = 0.0074", "y = 0.002");
    assert!(Scene::from_toml_str(&deep).unwrap().warnings().is_empty());
}

#[test]
fn a_centre_the_guard_rail_would_stop_at_the_first_step_is_bad_input() {
    let r = 0.0075;
    for y in [1e-300, 1e-20] {
        let text = format!("{FLOOR}[[particles]]\nx = 0.0\ny = {y:?}\nr = {r}\n");
        let message = err(&text);
        assert!(
            message.starts_with(&format!("particles[0]: centre (0.0, {y:?}) is only")),
            "{message}"
        );
        assert!(
            message.contains("from walls[0]") && message.contains("guard rail"),
            "{message}"
        );
    }
    // Just clear of the guard rail: a valid (if violent) start.
    assert!(on_floor(1e-10, "").warnings().len() == 1);
}

/// A scene of disks of radius 7.5 mm at x = 0 and the heights `ys`, above a floor.
fn column(ys: impl Iterator<Item = f64>) -> String {
    let mut text = String::from(FLOOR);
    for y in ys {
        text += &format!("[[particles]]\nx = 0.0\ny = {y:?}\nr = 0.0075\n");
    }
    text
}

#[test]
fn a_column_of_100000_disks_validates() {
    let r = 0.0075;
    let y = |k: usize| 1.01 * r + k as f64 * 2.0 * r;
    let scene = Scene::from_toml_str(&column((0..100_000).map(y))).unwrap();
    assert_eq!(scene.setup().particles.len(), 100_000);
    assert!(scene.warnings().is_empty());
    // One disk moved into its neighbour is found and named.
    let nested = column((0..100_000).map(|k| if k == 70_000 { y(k) - 1.5 * r } else { y(k) }));
    let message = err(&nested);
    assert!(
        message.starts_with("particles[69999]: overlaps particles[70000]"),
        "{message}"
    );
}

#[test]
fn an_extremely_over_damped_contact_still_suggests_a_positive_dt() {
    // zeta = 1e9 on the floor: sqrt(1 + zeta^2) - zeta is 0 in f64; the limit is 1/(zeta omega).
    let text = format!(
        "[material]\ndamping_ratio = 1e9\ndamping_ratio_radius = 0.0075\n{FLOOR}[[particles]]\n\
         x = 0.0\ny = 0.0074\nr = 0.0075\n"
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let p = crate::limits::predict_scene(&scene);
    let expected = 1.0 / (p.limit.zeta_dashpot * p.limit.omega);
    assert!(
        (p.max_dt / expected - 1.0).abs() < 1e-6,
        "{} vs {expected}",
        p.max_dt
    );
    assert!((predict_scene(&scene).suggested_dt() / (0.5 * expected) - 1.0).abs() < 1e-6);
}

#[test]
fn a_wall_given_twice_is_refused() {
    let twice = format!("{FLOOR}{FLOOR}{PARTICLE}");
    assert!(err(&twice).starts_with("walls[1]: the same wall as walls[0]"));
    // The same line facing the other way is another wall (here: the disk is behind it).
    let facing = format!("{FLOOR}[[walls]]\npoint = [5.0, 0.0]\nnormal = [0.0, -2.0]\n{PARTICLE}");
    assert!(
        err(&facing).starts_with("particles[0]: centre"),
        "{}",
        err(&facing)
    );
    let parallel =
        format!("{FLOOR}[[walls]]\npoint = [0.0, -1.0]\nnormal = [0.0, 1.0]\n{PARTICLE}");
    assert!(Scene::from_toml_str(&parallel).is_ok());
}

/// A plain scene with a `[slope]` table of `pattern`, `breakable` and `extra` keys.
fn slope_scene(pattern: &str, breakable: bool, extra: &str) -> String {
    format!(
        "{FLOOR}[[walls]]\npoint = [0.0, 0.0]\nnormal = [1.0, 0.0]\n[[walls]]\n\
         point = [0.5, 0.0]\nnormal = [-1.0, 0.0]\n[[particles]]\nx = 0.1\ny = 0.01\nr = 0.0075\n\
         [slope]\nsurface_rule = \"envelope\"\npattern = \"{pattern}\"\nkr_over_kn = 0.2\n\
         breakable = {breakable}\nresists_compression = false\ndrag_h = 4.0\n{extra}"
    )
}

#[test]
fn slope_keys_that_change_nothing_are_warned_about() {
    let warnings = |text: &str| Scene::from_toml_str(text).unwrap().warnings().to_vec();
    for (pattern, breakable, extra, key) in [
        ("net", false, "break_speed = 0.04\n", "slope.break_speed"),
        ("none", true, "break_speed = 0.04\n", "slope.break_speed"),
        (
            "25s",
            true,
            "deep_anchor_depth = 0.1\n",
            "slope.deep_anchor_depth",
        ),
        ("25d", true, "net_gap = 0.005\n", "slope.net_gap"),
    ] {
        let w = warnings(&slope_scene(pattern, breakable, extra));
        assert!(
            w.iter()
                .any(|w| w.starts_with(&format!("{key}: has no effect"))),
            "{pattern} {extra}: {w:?}"
        );
    }
    for (pattern, breakable, extra) in [
        ("net", true, "break_speed = 0.04\nnet_gap = 0.005\n"),
        ("25d", false, "deep_anchor_depth = 0.1\n"),
    ] {
        let w = warnings(&slope_scene(pattern, breakable, extra));
        assert!(w.is_empty(), "{pattern} {extra}: {w:?}");
    }
}

#[test]
fn a_settle_check_longer_than_the_run_is_warned_about() {
    let scene = |settle: &str| {
        let text = format!("[time]\ndt = 1e-4\nt_end = 0.5\n{FLOOR}{PARTICLE}[settle]\n{settle}");
        Scene::from_toml_str(&text).unwrap().warnings().to_vec()
    };
    let never = scene("check_every = 0.6\n");
    assert!(
        never
            .iter()
            .any(|w| w.starts_with("settle.check_every = 0.6 s: has no effect")),
        "{never:?}"
    );
    let after_t_min = scene("check_every = 0.3\nt_min = 0.3\n");
    assert!(after_t_min
        .iter()
        .any(|w| w.starts_with("settle.check_every")));
    assert!(scene("check_every = 0.3\n").is_empty());
}

#[test]
fn coordinates_whose_squares_overflow_are_refused() {
    let far = format!("{FLOOR}{PARTICLE}[[particles]]\nx = 1e308\ny = 0.01\nr = 0.0075\n");
    assert!(
        err(&far).starts_with("particles[1].x: 1e308 m is beyond the 1e150 m"),
        "{}",
        err(&far)
    );
    let big = format!("{FLOOR}[[particles]]\nx = 0.0\ny = 1e201\nr = 1e200\n");
    assert!(err(&big).starts_with("particles[0].y: "), "{}", err(&big));
    let wall = format!("[[walls]]\npoint = [0.0, -1e300]\nnormal = [0.0, 1.0]\n{PARTICLE}");
    assert!(err(&wall).starts_with("walls[0].point: "), "{}", err(&wall));
    let near = format!("{FLOOR}{PARTICLE}[[particles]]\nx = 1e150\ny = 0.01\nr = 0.0075\n");
    assert!(Scene::from_toml_str(&near).is_ok());
}

#[test]
fn a_perturbation_that_pushes_disks_out_of_place_is_bad_input() {
    for seed in 1..=4 {
        let extra = format!("perturbation_seed = {seed}\nperturbation_amplitude = 10.0\n");
        let message = err(&slope_scene("none", false, &extra));
        assert!(
            message.starts_with(&format!(
                "slope.perturbation_amplitude: 10 m (seed {seed}) moves the particles so that \
                 particles[0]: centre"
            )),
            "{message}"
        );
    }
    let small = "perturbation_seed = 1\nperturbation_amplitude = 1e-4\n";
    assert!(Scene::from_toml_str(&slope_scene("none", false, small)).is_ok());
}
