//! The normal law whose dashpot may pull while the disks overlap (`material.normal_law =
//! "dashpot_pulls"`, issue 33 item 1), held to the pulling-dashpot closed forms of the oracle
//! crate (`dem_oracles::collision`, `ContactModel::PullingDashpot`): thesis 5.1.2's analytic
//! model, where the contact ends when the overlap does and over-damped disks never part.

use std::ops::ControlFlow;

use dem_kernel::{
    AllPairs, Frictionless, Material, NormalLaw, Particles, SchemeOptions, Setup, Simulation, Vec2,
};
use dem_oracles::collision::{ContactModel, HeadOnCollision};
use dem_scene::run_loop::advance;

const R: f64 = 0.0075;
const V0: f64 = 0.01;

fn material(beta: f64, normal_law: NormalLaw) -> Material {
    Material {
        beta,
        alpha: 0.0,
        friction_angle_deg: 0.0,
        normal_law,
        ..Material::table_4_1()
    }
}

/// Two 7.5 mm disks head-on at `V0` (thesis 5.1.2), just touching at t = 0; the relative
/// velocity and the overlap after each step until they part or `t_end`.
fn collide(m: Material, scheme: SchemeOptions, dt: f64, t_end: f64) -> (f64, f64, bool) {
    let mut p = Particles::new();
    p.push(
        Vec2::zeros(),
        Vec2::new(V0, 0.0),
        0.0,
        R,
        m.density,
        m.mass_model,
    );
    p.push(
        Vec2::new(2.0 * R, 0.0),
        Vec2::zeros(),
        0.0,
        R,
        m.density,
        m.mass_model,
    );
    let setup = Setup {
        particles: p,
        walls: Vec::new(),
        material: m,
        gravity: Vec2::zeros(),
        dt,
        options: scheme,
    };
    let mut sim = Simulation::builder(setup)
        .detector(AllPairs)
        .law(Frictionless)
        .build();
    let state = |q: &Particles| (q.vel[0].x - q.vel[1].x, 2.0 * R - (q.pos[1].x - q.pos[0].x));
    let parted = advance(&mut sim, dem_kernel::steps_in(t_end, dt), |s| {
        let (_, overlap) = state(s.particles());
        if overlap < 0.0 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .expect("stable")
    .is_some();
    let (v, overlap) = state(sim.particles());
    (v, overlap, parted)
}

fn oracle(beta: f64) -> HeadOnCollision {
    let m = Material::table_4_1();
    let mass = m.mass_model.mass(R, m.density);
    HeadOnCollision {
        m1: mass,
        m2: mass,
        kn: m.kn,
        beta,
        v0: V0,
        model: ContactModel::PullingDashpot,
    }
}

/// Under-damped (zeta = 0.15 and 0.74): the restitution converges to the pulling closed form
/// `exp(-zeta pi / sqrt(1 - zeta^2))`, below the no-tension contact's (the dashpot pulls back as
/// they part), at first order: the pulling force `c dV_n` is still acting where the overlap
/// ends, and the step does not place that end within itself, so the last step misses up to one
/// step's dashpot impulse, a restitution error of at most `(c / m*) dT = 2 zeta omega dT`. The
/// error stays within that bound at dt = 1e-5, 1e-6 and 1e-7 s and falls by at least 10x over
/// the two decades.
#[test]
fn the_pulling_dashpot_restitutes_as_its_closed_form() {
    for beta in [1e-3, 5e-3] {
        let o = oracle(beta);
        let exact = o.restitution().expect("under-damped");
        let error = |dt: f64| {
            let (v, _, parted) = collide(
                material(beta, NormalLaw::DashpotPulls),
                SchemeOptions::second_order(),
                dt,
                0.1,
            );
            assert!(parted, "beta {beta} dt {dt}");
            (-v / V0 - exact).abs()
        };
        let errors: Vec<(f64, f64)> = [1e-5, 1e-6, 1e-7].map(|dt| (dt, error(dt))).into();
        for &(dt, e) in &errors {
            let bound = 2.0 * o.zeta() * o.omega() * dt;
            assert!(e <= bound, "beta {beta} dt {dt}: {e} > {bound}");
        }
        assert!(errors[0].1 >= 10.0 * errors[2].1, "beta {beta}: {errors:?}");
        let no_tension = HeadOnCollision {
            model: ContactModel::NoTension,
            ..o
        };
        assert!(
            exact < no_tension.restitution().unwrap() - 1e-2,
            "beta {beta}"
        );
    }
}

/// Over-damped (Table 4-1's beta = 0.15 s, zeta = 22): with a pulling dashpot the disks never
/// part ("act as a single joint particle", thesis 5.1.2): after 1 s they still overlap and
/// close at under 1e-3 of V0; with no tension they part at the closed form's e = 5.0e-4.
#[test]
fn over_damped_pulling_disks_never_part() {
    let scheme = SchemeOptions::second_order();
    let (v, overlap, parted) = collide(material(0.15, NormalLaw::DashpotPulls), scheme, 1e-4, 1.0);
    assert!(!parted && overlap > 0.0, "{v} {overlap}");
    assert!(v.abs() < 1e-3 * V0, "{v}");
    assert_eq!(oracle(0.15).restitution(), None);
    let (v, _, parted) = collide(material(0.15, NormalLaw::NoTension), scheme, 1e-4, 1.0);
    let e = HeadOnCollision {
        model: ContactModel::NoTension,
        ..oracle(0.15)
    }
    .restitution()
    .unwrap();
    assert!(parted && (-v / V0 - e).abs() < 1e-3, "{v} {e}");
}

/// The scene key: `material.normal_law = "dashpot_pulls"` is read, a misspelt law is bad input
/// (exit 2, naming the key), and a packing file writes the law when it is not the default (so
/// a saved state resumes under it) and leaves the default's files as they were.
#[test]
fn the_law_is_a_scene_key_and_a_packing_file_keeps_it() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("dashpot_pulls");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |law: &str| {
        let path = dir.join(format!("{law}.toml"));
        std::fs::write(
            &path,
            format!(
                "[material]\nnormal_law = \"{law}\"\n[time]\ndt = 1e-5\nt_end = 1e-3\n\
                 output_every = 1e-3\n[[particles]]\nx = 0.0\ny = 0.0\nr = 0.0075\n"
            ),
        )
        .unwrap();
        std::process::Command::new(env!("CARGO_BIN_EXE_dem"))
            .args(["check".as_ref(), path.as_os_str()])
            .output()
            .unwrap()
    };
    assert!(scene("dashpot_pulls").status.success());
    let bad = scene("pulls");
    assert_eq!(bad.status.code(), Some(2), "{bad:?}");
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("normal_law"),
        "{bad:?}"
    );
    use dem_scene::packing::file::material_table;
    let pulls = material_table(&material(0.15, NormalLaw::DashpotPulls), None);
    assert!(pulls.contains("normal_law = \"dashpot_pulls\""), "{pulls}");
    let default = material_table(&material(0.15, NormalLaw::NoTension), None);
    assert!(!default.contains("normal_law"), "{default}");
}
