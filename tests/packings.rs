//! Granular packings (issue 4, thesis 4.1): generation invariants, settling by the stated
//! criterion, exact save/load of packing files, and the measurements on configurations with
//! known answers. Everything here is small; the twelve packings themselves are made by
//! `dem slopes --packings-only`.

use std::f64::consts::PI;

use dem_kernel::{Material, NoExternal, SchemeOptions, Setup, Vec2};
use dem_scene::packing::measure::{
    regression, surface_particles, void_ratio, GeometricContacts, Region,
};
use dem_scene::packing::{box_walls, file, particles_at_rest, settling_sim, PackingState};
use dem_scene::run;
use dem_scene::scene::Scene;
use dem_scene::settle::{residual, Criterion, Verdict};
use dem_study::packing::design::{self, Target};
use dem_study::packing::study::settling_scene;
use dem_study::packing::{generate, Domain, GenerationSpec, Specimen};

const WIDTH: f64 = 0.12;

fn small_spec(seed: u64) -> GenerationSpec {
    GenerationSpec {
        domain: Domain::heap(WIDTH, 0.07, 0.04).unwrap(),
        spacing: 0.03,
        r_min: 0.005,
        r_max: 0.01,
        seed,
    }
}

#[test]
fn generated_disks_do_not_overlap_stay_inside_and_lie_in_the_band() {
    let spec = small_spec(7);
    let s = generate(&spec).unwrap();
    assert!(s.disks.len() > 20, "{}", s.disks.len());
    for (k, a) in s.disks.iter().enumerate() {
        assert!(
            (spec.r_min..=spec.r_max).contains(&a.r),
            "disk {k}: r = {}",
            a.r
        );
        // Inside the domain up to round-off of the clearance (a few ulps of the coordinates).
        assert!(
            spec.domain.clearance(a.centre) >= a.r - 1e-15,
            "disk {k} leaves the domain"
        );
        for b in &s.disks[k + 1..] {
            let gap = (a.centre - b.centre).norm() - a.r - b.r;
            assert!(gap >= -1e-15, "disks overlap by {}", -gap);
        }
    }
}

#[test]
fn generation_is_deterministic_for_a_seed_and_reports_what_it_dropped() {
    let a = generate(&small_spec(3)).unwrap();
    let b = generate(&small_spec(3)).unwrap();
    let c = generate(&small_spec(4)).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.disks, c.disks);
    // Random triangles leave many gaps too small for r_min: the drop count says how many.
    assert!(a.dropped.total() > 0);
    assert_eq!(
        a.dropped.large.iter().sum::<usize>() + a.dropped.small.iter().sum::<usize>(),
        a.dropped.total()
    );
}

#[test]
fn impossible_requests_are_errors_not_panics() {
    // 40 disks cannot make a 30 degree heap across the 52 cm box.
    let t = Target {
        label: 'x',
        count: 40,
        slope_deg: 30.0,
    };
    let e = design::heap_specimen(&t, 0.6, 1).unwrap_err().to_string();
    assert!(e.contains("cannot make"), "{e}");
    let mut spec = small_spec(1);
    spec.r_min = 0.02;
    assert!(generate(&spec)
        .unwrap_err()
        .to_string()
        .contains("r_min < r_max"));
}

/// The small specimen settled in its box by the packing criterion, as the packings are: a
/// scene with a `[settle]` table run by the run layer.
fn settled_small() -> (Specimen, PackingState, f64) {
    let s = generate(&small_spec(11)).unwrap();
    let text = settling_scene(
        (&s, WIDTH),
        &Material::table_4_1(),
        design::DT,
        None,
        &Criterion::packing(0.2, 6.0),
    );
    let outcome = run::run(&Scene::from_toml_str(&text).unwrap(), |_| {
        Ok::<_, std::convert::Infallible>(())
    })
    .unwrap();
    assert!(outcome.stable());
    let (k, state) = outcome.settling.unwrap().settled.expect("at rest by 6 s");
    (s, *state, dem_kernel::StepClock::at(k, design::DT).t)
}

/// The settling scene is the settling composition: stepping the kernel's settling simulation
/// by hand (no ledger, no energy guard, no frames) and checking the criterion every 0.01 s
/// reaches the same state at the same time, to the bit.
#[test]
fn a_settling_scene_is_the_settling_composition() {
    let (s, state, t) = settled_small();
    let m = Material::table_4_1();
    let g = Vec2::new(0.0, -9.81);
    let setup = Setup {
        particles: particles_at_rest(s.disks.iter().map(|d| (d.centre, d.r)), &m),
        walls: box_walls(WIDTH),
        material: m,
        gravity: g,
        dt: design::DT,
        options: SchemeOptions::default(),
    };
    let mut sim = settling_sim(setup, NoExternal);
    let criterion = Criterion::packing(0.2, 6.0);
    let per_check = dem_kernel::interval_steps(criterion.check_every, design::DT);
    let by_hand = loop {
        for _ in 0..per_check {
            sim.step().unwrap();
        }
        let r = residual(&sim, g);
        match criterion.judge(&r, design::DT) {
            Verdict::Settled => break r.t,
            Verdict::GiveUp => panic!("not at rest: {r:?}"),
            Verdict::Continue => {}
        }
    };
    assert_eq!(by_hand.to_bits(), t.to_bits());
    assert_eq!(PackingState::capture(&sim, g), state);
}

#[test]
fn a_small_heap_settles_by_the_criterion_and_round_trips_exactly_through_its_file() {
    let (s, state, t) = settled_small();
    let last = state
        .particles
        .vel
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    assert!(
        (0.2..6.0).contains(&t) && last < 1e-4,
        "t = {t}, v = {last}"
    );
    assert!(!state.contacts.pairs.is_empty() && !state.contacts.walls.is_empty());
    assert_eq!(state.particles.len(), s.disks.len());

    let text = file::to_toml(&state, "test packing");
    let back = file::from_toml(&text).unwrap();
    assert_eq!(back, state, "the file must restore every bit");
    // It is also a valid scene for `dem run`, which resumes from the saved history.
    assert!(Scene::from_toml_str(&text)
        .unwrap()
        .saved_history()
        .is_some());

    // Resuming the reloaded state and the original one gives bit-identical runs; a push
    // sideways makes the particles move so the comparison is not of a state at rest.
    let mut kick = state.clone();
    let mut kick_back = back.clone();
    for p in [&mut kick, &mut kick_back] {
        for v in &mut p.particles.vel {
            v.x += 0.05;
        }
    }
    let (mut a, mut b) = (kick.resume(), kick_back.resume());
    for _ in 0..2000 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!(a.particles(), b.particles());
    let ca: Vec<_> = a.pair_contacts().map(|(i, j, h)| (i, j, *h)).collect();
    let cb: Vec<_> = b.pair_contacts().map(|(i, j, h)| (i, j, *h)).collect();
    assert_eq!(ca, cb);
}

#[test]
fn resuming_from_a_capture_continues_the_original_run_bit_for_bit() {
    let (_, state, _) = settled_small();
    let mut kicked = state.clone();
    kicked.particles.vel.iter_mut().for_each(|v| v.y += 0.02);
    // Run 500 steps, capture, run 500 more; versus resume from the capture and run 500.
    let mut whole = kicked.resume();
    for _ in 0..500 {
        whole.step().unwrap();
    }
    let mid = PackingState::capture(&whole, kicked.gravity);
    let mut resumed = file::from_toml(&file::to_toml(&mid, "")).unwrap().resume();
    for _ in 0..500 {
        whole.step().unwrap();
        resumed.step().unwrap();
    }
    assert_eq!(whole.particles(), resumed.particles());
}

#[test]
fn regression_recovers_the_slope_of_a_synthetic_surface() {
    let angle: f64 = 12.5;
    let pts: Vec<Vec2> = (0..30)
        .map(|k| {
            let x = 0.01 + 0.017 * k as f64;
            Vec2::new(x, 0.2 - angle.to_radians().tan() * x)
        })
        .collect();
    let line = regression(&pts).unwrap();
    // Exact data: only round-off (~1e-15 relative on the sums) remains.
    assert!(
        (line.angle_deg() - angle).abs() < 1e-10,
        "{}",
        line.angle_deg()
    );
    assert!((line.intercept - 0.2).abs() < 1e-14);
    // The linear rule picks the two strip maxima and what lies on or above their line.
    let mut pos = pts.clone();
    pos.push(Vec2::new(0.2, 0.05)); // buried
    pos.push(Vec2::new(0.3, 0.2)); // sticking out
    let surface = surface_particles(&pos, 0.52).unwrap();
    assert!(surface.contains(&0) && surface.contains(&31) && !surface.contains(&30));
}

#[test]
fn void_ratio_of_a_hexagonal_lattice_is_the_analytic_value() {
    // Touching disks on a hexagonal lattice; the window [0, 2 m r] x [0, 2 sqrt(3) k r] is a
    // whole number of unit cells (two disks per 2r x 2 sqrt(3) r), so e = 2 sqrt(3) / pi - 1.
    let r = 0.0075;
    let h = 3f64.sqrt() * r;
    let (mut pos, mut radius) = (Vec::new(), Vec::new());
    for row in -1..=9 {
        let shift = if row % 2 == 0 { 0.0 } else { r };
        for col in -1..=9 {
            pos.push(Vec2::new(shift + 2.0 * r * col as f64, h * row as f64));
            radius.push(r);
        }
    }
    let window = Region::Rect {
        x0: 0.0,
        x1: 12.0 * r,
        y0: 0.0,
        y1: 8.0 * h,
    };
    let v = void_ratio(&pos, &radius, window, r / 2000.0);
    let exact = 2.0 * 3f64.sqrt() / PI - 1.0;
    // Midpoint-rule error O(dx^1.5) at the chord ends: about 1e-5 relative at dx = r / 2000.
    assert!(
        (v.disk_areas_summed() - exact).abs() < 1e-4,
        "{} vs {exact}",
        v.disk_areas_summed()
    );
    assert!((v.overlap_subtracted() - exact).abs() < 1e-4);
}

#[test]
fn overlap_subtraction_removes_the_lens_of_two_overlapping_disks() {
    let r: f64 = 0.01;
    let d = 1.2 * r;
    let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    let pos = [Vec2::new(0.05, 0.05), Vec2::new(0.05 + d, 0.05)];
    let window = Region::Rect {
        x0: 0.0,
        x1: 0.1,
        y0: 0.0,
        y1: 0.1,
    };
    let v = void_ratio(&pos, &[r, r], window, r / 2000.0);
    assert!((v.solid_sum - 2.0 * PI * r * r).abs() < 1e-4 * PI * r * r);
    assert!((v.solid_union - (2.0 * PI * r * r - lens)).abs() < 1e-4 * PI * r * r);
    assert!((v.region - 0.01).abs() < 1e-15);
}

#[test]
fn coordination_number_of_a_slightly_overlapping_hexagonal_patch() {
    // m x m points on a hexagonal parallelogram, spacing 1.99 r: each interior disk touches 6.
    // Bonds along a1, a2 and a2 - a1: m(m-1) + m(m-1) + (m-1)^2 = (m-1)(3m-1).
    let (m, r) = (9usize, 0.0075);
    let s = 1.99 * r;
    let mut pos = Vec::new();
    for j in 0..m {
        for i in 0..m {
            pos.push(Vec2::new(
                s * (i as f64 + 0.5 * j as f64),
                s * 3f64.sqrt() / 2.0 * j as f64 + 0.1,
            ));
        }
    }
    let c = GeometricContacts::find(&pos, &vec![r; pos.len()], &[]);
    assert_eq!(c.pairs.len(), (m - 1) * (3 * m - 1));
    let expected = 2.0 * ((m - 1) * (3 * m - 1)) as f64 / (m * m) as f64;
    assert_eq!(c.coordination(m * m), expected);
    let (max, mean) =
        dem_scene::packing::measure::max_and_mean(&c.overlap_fractions(&vec![r; pos.len()]));
    assert!((max - 0.01).abs() < 1e-12 && (mean - 0.01).abs() < 1e-12);
}
