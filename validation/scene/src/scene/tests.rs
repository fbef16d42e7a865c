//! Parser and validator tests: defaults, every rejection docs/files.md lists, and a
//! property test that mutated scene files never panic the parser.

use super::*;
use crate::limits::predict_scene;
use dem_kernel::{MassModel, Material, Vec2};
use proptest::prelude::*;

/// A valid scene using every key.
const FULL: &str = r#"
gravity = [0.0, -9.81]

[material]
density = 2560.0
kn = 200.0
kt = 20.0
friction_angle_deg = 35.0
cohesion = 0.0
beta = 0.15
alpha = 3.0
mass_model = "disk"
thickness = 0.5

[time]
dt = 1e-5
t_end = 0.01
output_every = 0.001
scheme = "thesis"
start = "half_step"
tangential_history = "rotate"

[[walls]]
point = [0.0, 0.0]
normal = [0.0, 2.0]

[[particles]]
x = 0.0
y = 0.0075
r = 0.0075
vx = 0.01
vy = 0.0
omega = 1.0

[[particles]]
x = 0.015
y = 0.0075
r = 0.0075
"#;

fn err(text: &str) -> String {
    Scene::from_toml_str(text).unwrap_err().to_string()
}

fn one_particle(extra: &str) -> String {
    format!("{extra}\n[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0075\n")
}

#[test]
fn defaults_are_table_4_1() {
    let scene = Scene::from_toml_str(&one_particle("")).unwrap();
    let setup = scene.setup();
    assert_eq!(setup.material, Material::table_4_1());
    assert_eq!(setup.gravity, Vec2::new(0.0, -9.81));
    assert_eq!(scene.dt(), 1e-6);
    assert_eq!(scene.steps(), 1_000_000);
    assert_eq!(scene.output_steps(), 10_000);
    assert_eq!(scene.scheme(), Scheme::Thesis);
    assert_eq!(scene.start(), dem_kernel::StartVelocity::Thesis);
    assert_eq!(
        scene.tangential_history(),
        dem_kernel::HistoryUpdate::Project
    );
    assert_eq!(setup.options, dem_kernel::SchemeOptions::default());
    assert!(setup.walls.is_empty());
    assert!(scene.warnings().is_empty());
    let p = &setup.particles;
    assert_eq!((p.vel[0], p.omega[0]), (Vec2::zeros(), 0.0));
    assert_eq!(p.mass[0], MassModel::Sphere.mass(0.0075, 2560.0));
}

#[test]
fn every_key_is_read() {
    let scene = Scene::from_toml_str(FULL).unwrap();
    let setup = scene.setup();
    assert_eq!(
        setup.material.mass_model,
        MassModel::Disk { thickness: 0.5 }
    );
    assert_eq!(setup.walls[0].normal, Vec2::new(0.0, 1.0));
    assert_eq!((scene.steps(), scene.output_steps()), (1000, 100));
    assert_eq!(scene.start(), dem_kernel::StartVelocity::HalfStep);
    assert_eq!(setup.options.history, dem_kernel::HistoryUpdate::Rotate);
    assert_eq!(setup.particles.vel[0], Vec2::new(0.01, 0.0));
    assert_eq!(setup.particles.omega[0], 1.0);
}

#[test]
fn second_order_scheme_sets_its_defaults_and_keys_override_them() {
    let text = |extra: &str| {
        format!("[time]\ndt = 1e-5\nt_end = 0.01\nscheme = \"second_order\"\n{extra}[[particles]]\nx = 0.0\ny = 0.0\nr = 0.01\n")
    };
    let scene = Scene::from_toml_str(&text("")).unwrap();
    assert_eq!(
        scene.setup().options,
        dem_kernel::SchemeOptions::second_order()
    );
    let scene =
        Scene::from_toml_str(&text("damping = \"lagged\"\nonset = \"increment\"\n")).unwrap();
    let o = scene.setup().options;
    assert_eq!(
        (o.damping, o.onset, o.start),
        (
            dem_kernel::Damping::Lagged,
            dem_kernel::Onset::Increment,
            dem_kernel::StartVelocity::HalfStep
        )
    );
    assert!(err(&text("damping = \"sideways\"\n")).contains("damping"));
}

#[test]
fn integers_are_accepted_as_numbers() {
    assert!(Scene::from_toml_str("[[particles]]\nx = 0\ny = 1\nr = 1\n").is_ok());
}

#[test]
fn bad_inputs_name_the_key_or_particle() {
    let table: &[(&str, &str)] = &[
        ("[material]\nfoo = 1.0", "unknown field `foo`"),
        ("[material]\nkn = \"stiff\"", "kn = \"stiff\""),
        (
            "[material]\nkn = nan",
            "material.kn: must be a finite number, got NaN",
        ),
        ("[material]\nkn = 0.0", "material.kn: must be > 0"),
        (
            "[material]\ndensity = -1.0",
            "material.density: must be > 0",
        ),
        ("[material]\nkt = -1.0", "material.kt: must be >= 0"),
        ("[material]\nbeta = -0.1", "material.beta: must be >= 0"),
        (
            "[material]\nalpha = -inf",
            "material.alpha: must be a finite number",
        ),
        (
            "[material]\ncohesion = -1.0",
            "material.cohesion: must be >= 0",
        ),
        (
            "[material]\nfriction_angle_deg = 90.0",
            "material.friction_angle_deg: must be in [0, 90)",
        ),
        (
            "[material]\nfriction_angle_deg = -1.0",
            "material.friction_angle_deg",
        ),
        (
            "[material]\nmass_model = \"cube\"",
            "unknown variant `cube`",
        ),
        (
            "[material]\nbeta = 0.1\ndamping_ratio = 0.1\ndamping_ratio_radius = 0.01",
            "material: give either beta or damping_ratio",
        ),
        (
            "[material]\ndamping_ratio = 0.1",
            "material.damping_ratio_radius: is required",
        ),
        (
            "[material]\ndamping_ratio_radius = 0.01",
            "material.damping_ratio_radius: is only used",
        ),
        ("[time]\ndt = 0.0", "time.dt: must be > 0"),
        (
            "[time]\ndt = 1e-6\nt_end = 1.5e-6",
            "time.t_end: must be a whole number of steps",
        ),
        (
            "[time]\ndt = 1e-6\noutput_every = 2.5e-6",
            "time.output_every: must be a whole number",
        ),
        (
            "[time]\ndt = 1e-6\noutput_every = 1e-8",
            "time.output_every: must be at least one step",
        ),
        (
            "[time]\ndt = 1e-300\nt_end = 1e300",
            "time.t_end: 1000000000000",
        ),
        ("[time]\nscheme = \"rk4\"", "unknown variant `rk4`"),
        ("[time]\nstart = \"late\"", "unknown variant `late`"),
        (
            "gravity = [0.0]",
            "gravity: expected 2 numbers, got 1: [0.0]",
        ),
        ("gravity = [0.0, inf]", "gravity: must be finite"),
        (
            "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 0.0]",
            "walls[0].normal: must be a non-zero vector",
        ),
        (
            "[[walls]]\npoint = [0.0, 0.02]\nnormal = [0.0, 1.0]",
            "particles[0]: centre (0, 0.01) is on or behind walls[0]",
        ),
        (
            "[[walls]]\npoint = [0.0, 0.01]\nnormal = [0.0, 1.0]",
            "particles[0]: centre (0, 0.01) is on or behind walls[0]",
        ),
        (
            "[[particles]]\nx = 0.0\ny = 0.01\nr = 0.0075",
            "particles[0]: overlaps particles[1]",
        ),
        (
            "[[particles]]\nx = 1.0\ny = 1.0\nr = -0.001",
            "particles[0].r: must be > 0, got -0.001",
        ),
        (
            "[[particles]]\nx = 1.0\ny = nan\nr = 0.001",
            "particles[0].y: must be a finite number",
        ),
        (
            "[[particles]]\nx = 1.0\ny = 1.0\nr = 1e-200",
            "particles[0].r: r = ",
        ),
        ("[[particles]]\nx = 1.0\ny = 1.0", "missing field `r`"),
    ];
    for (extra, needle) in table {
        let message = err(&one_particle(extra));
        assert!(
            message.contains(needle),
            "{extra:?}: {message:?} lacks {needle:?}"
        );
    }
    assert!(err("[material]\nkn = 1.0\n").contains("missing field `particles`"));
    assert!(err("particles = []\n").contains("particles: at least one particle is required"));
}

#[test]
fn deep_overlap_is_valid_but_a_centre_inside_is_not() {
    let two = |d: f64, r2: f64| {
        format!("[[particles]]\nx = 0.0\ny = 0.0\nr = 0.01\n[[particles]]\nx = {d}\ny = 0.0\nr = {r2}\n")
    };
    // Overlap 0.9 of the smaller radius: r1 + r2 - d = 0.9 r2.
    assert!(Scene::from_toml_str(&two(0.01 + 0.1 * 0.005, 0.005)).is_ok());
    // The smaller centre on the larger rim (overlap = smaller radius) and inside it.
    assert!(err(&two(0.01, 0.005)).contains("particles[0]: overlaps particles[1]"));
    assert!(err(&two(0.002, 0.005)).contains("at least the smaller radius 0.005 m"));
}

#[test]
fn damping_ratio_converts_to_beta_for_the_named_particle() {
    let text = one_particle("[material]\ndamping_ratio = 0.2\ndamping_ratio_radius = 0.0075");
    let material = Scene::from_toml_str(&text).unwrap().setup().material;
    let m = MassModel::Sphere.mass(0.0075, 2560.0);
    let beta = 2.0 * 0.2 * (m / 200.0).sqrt();
    assert!((material.beta - beta).abs() <= 1e-15 * beta);
    // The damping ratio of that particle on a wall comes back.
    let zeta = material.beta * material.kn / (2.0 * (material.kn * m).sqrt());
    assert!((zeta - 0.2).abs() < 1e-12);
}

#[test]
fn thickness_with_sphere_mass_is_warned_about() {
    let scene = Scene::from_toml_str(&one_particle("[material]\nthickness = 0.1")).unwrap();
    assert_eq!(scene.warnings().len(), 1);
    assert!(scene.warnings()[0].starts_with("material.thickness"));
    let disk = one_particle("[material]\nmass_model = \"disk\"\nthickness = 0.1");
    assert!(Scene::from_toml_str(&disk).unwrap().warnings().is_empty());
}

#[test]
fn composition_follows_the_scene() {
    let composition = |material: &str, particles: usize| {
        let mut text = format!("[material]\n{material}\n");
        for i in 0..particles {
            text += &format!(
                "[[particles]]\nx = {}\ny = 0.0\nr = 0.0075\n",
                i as f64 * 0.015
            );
        }
        Scene::from_toml_str(&text).unwrap().composition()
    };
    let c = |pairs, friction| Composition {
        pairs,
        friction,
        dissipative: true,
    };
    assert_eq!(composition("", 1), c(false, true));
    assert_eq!(composition("sliding = \"dissipative\"", 2), c(true, true));
    assert_eq!(
        composition("sliding = \"spring\"", 2),
        Composition {
            dissipative: false,
            ..c(true, true)
        }
    );
    assert_eq!(composition("", 2), c(true, true));
    assert_eq!(composition("friction_angle_deg = 0.0", 2), c(true, false));
    assert_eq!(
        composition("friction_angle_deg = 0.0\ncohesion = 1e-3", 1),
        c(false, true)
    );
    assert_eq!(composition("kt = 0.0", 1), c(false, false));
}

#[test]
fn suggested_dt_is_the_halved_spring_limit_without_damping() {
    // A disk resting on a floor: the predicted limit is 2/omega of its normal contact (the
    // rolling mode, 3.5 K_t/m, is softer), halved.
    let floor = "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";
    let undamped = format!("[material]\nbeta = 0.0\nalpha = 0.0\n{floor}");
    let resting = one_particle(&undamped).replace("y = 0.01", "y = 0.0075");
    let scene = Scene::from_toml_str(&resting).unwrap();
    let m = scene.setup().particles.mass[0];
    assert!((predict_scene(&scene).suggested_dt() - (m / 200.0).sqrt()).abs() < 1e-15);
    let damped =
        Scene::from_toml_str(&one_particle(floor).replace("y = 0.01", "y = 0.0075")).unwrap();
    assert!(predict_scene(&damped).suggested_dt() < predict_scene(&scene).suggested_dt());
    // 2.5 mm above the floor it lands at v = sqrt(2 g 2.5e-3): the impact bound r/(4 v),
    // halved, is below the spring's halved limit and binds.
    let falling = Scene::from_toml_str(&one_particle(&undamped)).unwrap();
    let v = (2.0f64 * 9.81 * 0.0025).sqrt();
    let impact = 0.5 * 0.0075 / (4.0 * v);
    assert!(impact < predict_scene(&scene).suggested_dt());
    assert!((predict_scene(&falling).suggested_dt() - impact).abs() < 1e-12 * impact);
}

/// A disk resting on a disk that rests on the floor does not fall: no impact bound; the same
/// pair held 1 cm above the floor (touching each other only) falls, the top one included.
#[test]
fn a_disk_resting_on_a_supported_disk_is_not_taken_for_falling() {
    let stack = |lift: f64| {
        Scene::from_toml_str(&format!(
            "[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n[[particles]]\nx = 0.0\n\
             y = {}\nr = 0.0075\n[[particles]]\nx = 0.0\ny = {}\nr = 0.0075\n",
            0.00749 + lift,
            0.02248 + lift
        ))
        .unwrap()
    };
    let resting = predict_scene(&stack(0.0));
    assert_eq!(resting.impact_dt, f64::INFINITY);
    assert_eq!(resting.fastest_impact, 0.0);
    // Lifted, the top disk (centre 0.03248 m) is taken to fall to the floor.
    let lifted = predict_scene(&stack(0.01));
    let v_top = (2.0f64 * 9.81 * (0.02248 + 0.01 - 0.0075)).sqrt();
    assert!((lifted.fastest_impact - v_top).abs() < 1e-12 * v_top);
    assert!(lifted.impact_dt.is_finite());
}

/// One random edit of a scene text.
#[derive(Clone, Debug)]
enum Mutation {
    DeleteByte(usize),
    DeleteLine(usize),
    DuplicateLine(usize),
    ReplaceNumber(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let replacement = prop::sample::select(vec![
        "nan", "inf", "-inf", "-1", "0", "-0.0", "1e308", "-1e308", "1e-320", "1e20", "0.5", "90",
        "\"x\"", "true", "[1.0]",
    ]);
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteByte),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), replacement).prop_map(|(i, r)| Mutation::ReplaceNumber(i, r)),
    ]
}

/// Byte ranges of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b"+-.".contains(&b[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(text: &mut String, m: &Mutation) {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    match *m {
        Mutation::DeleteByte(i) => {
            let i = i % text.len();
            if text.is_char_boundary(i) && text.is_char_boundary(i + 1) {
                text.remove(i);
            }
            return;
        }
        Mutation::DeleteLine(i) => {
            lines.remove(i % lines.len());
        }
        Mutation::DuplicateLine(i) => {
            let i = i % lines.len();
            lines.insert(i, lines[i].clone());
        }
        Mutation::ReplaceNumber(i, r) => {
            let spans = numbers(text);
            let (a, b) = spans[i % spans.len()];
            text.replace_range(a..b, r);
            return;
        }
    }
    *text = lines.join("\n");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn mutated_scenes_never_panic(mutations in prop::collection::vec(mutation(), 1..5)) {
        let mut text = FULL.to_string();
        for m in &mutations {
            if text.is_empty() || numbers(&text).is_empty() {
                break;
            }
            apply(&mut text, m);
        }
        if let Err(e) = Scene::from_toml_str(&text) {
            prop_assert!(!e.to_string().is_empty());
        }
    }
}

#[test]
fn an_unknown_sliding_split_is_an_error_naming_the_key_and_the_choices() {
    let text = "[material]\nsliding = \"both\"\n[[particles]]\nx = 0.0\ny = 0.0\nr = 0.0075\n";
    let e = Scene::from_toml_str(text).unwrap_err().to_string();
    assert!(e.contains("sliding") && e.contains("dissipative"), "{e}");
}
