//! Invariants of the kernel over random small scenes (strategies in `common`): momentum
//! conservation, invariance under translation, rotation and renumbering, and no gain of the
//! leapfrog's discrete energy.

mod common;

use common::{
    growth_factor, max_abs_position, max_accel, max_position_gap, max_speed, scene, trajectory,
    Law, SceneSpec, EPS,
};
use dem_kernel::{
    AllPairs, Coulomb, Frictionless, Ledger, NoExternal, NoLedger, Setup, Simulation,
    TangentialLaw, Vec2,
};
use proptest::prelude::*;
use std::collections::BTreeMap;

const STEPS: usize = 200;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        // No regression files: this test owns no files beside its sources.
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Momentum

/// Runs a closed scene step by step and checks `P = sum m v` against the per-step round-off
/// bound; returns the largest ratio |dP|/bound.
fn momentum_run<T: TangentialLaw>(setup: Setup, law: T) -> Result<f64, TestCaseError> {
    let n = setup.particles.len() as f64;
    let dt = setup.dt;
    let mut sim = Simulation::builder(setup)
        .detector(AllPairs)
        .law(law)
        .build();
    let momentum = |s: &Simulation<AllPairs, T, NoExternal, NoLedger>| {
        let p = s.particles();
        let (mut sum, mut abs) = (Vec2::zeros(), 0.0);
        for i in 0..p.len() {
            sum += p.vel[i] * p.mass[i];
            abs += p.mass[i] * p.vel[i].norm();
        }
        (sum, abs)
    };
    let mut worst: f64 = 0.0;
    for _ in 0..STEPS {
        let (p_old, abs_old) = momentum(&sim);
        let (v, w) = (sim.particles().vel.clone(), sim.particles().omega.clone());
        sim.step().unwrap();
        let f = common::frame(&sim, &v, &w);
        let (p_new, abs_new) = momentum(&sim);
        let force_total: f64 = f.force_sum.iter().sum::<f64>();
        let bound = EPS * ((n + 1.0) * (abs_old + abs_new) + dt * (n + 1.0) * force_total);
        let dp = (p_new - p_old).norm();
        prop_assert!(dp <= bound, "momentum step change {dp} > bound {bound}");
        worst = worst.max(dp / bound);
    }
    Ok(worst)
}

proptest! {
    #![proptest_config(config())]

    /// Equal and opposite contact forces: in a closed system (no gravity, no walls, alpha = 0)
    /// the total momentum `P = sum m_i V_i` is conserved step by step to round-off.
    ///
    /// Bound. With alpha = 0 the update is `V+ = V- + (f_i/m_i) dT` exactly (keep = 1,
    /// kick = dT). Each contact adds one rounded vector to f_i and subtracts the same vector from
    /// f_j, so the exact sum over particles of the accumulated forces is zero; accumulating k_i
    /// contacts into f_i rounds by at most `k_i eps sum_{c at i} |F_c|`, the divide, multiply and
    /// add of the update by `eps (|V+| + 2 |f_i| dT/m_i)` relative to m_i, and the test's own sums
    /// of n products by `n eps sum m |V|` each. Per step, with `k_i + 2 <= n + 1`:
    /// `|dP| <= eps [(n + 1)(sum m |V-| + sum m |V+|) + (n + 1) dT sum_i sum_{c at i} |F_c|]`, the
    /// force sums bounded from the spring histories and the dashpots (`Frame::force_sum`).
    #[test]
    fn closed_system_conserves_momentum_step_by_step(sc in scene(SceneSpec::closed()),
                                                     friction in any::<bool>()) {
        let worst = if friction {
            momentum_run(sc.setup, Coulomb)?
        } else {
            let mut s = sc.setup;
            s.material.friction_angle_deg = 0.0;
            momentum_run(s, Frictionless)?
        };
        prop_assert!(worst <= 1.0);
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Translation, rotation and renumbering

fn translated(setup: &Setup, t: Vec2) -> Setup {
    let mut s = setup.clone();
    for p in &mut s.particles.pos {
        *p += t;
    }
    for w in &mut s.walls {
        w.point += t;
    }
    s
}

fn rotate(v: Vec2, c: f64, s: f64) -> Vec2 {
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn rotated(setup: &Setup, angle: f64) -> Setup {
    let (c, s) = (angle.cos(), angle.sin());
    let mut out = setup.clone();
    for p in &mut out.particles.pos {
        *p = rotate(*p, c, s);
    }
    for v in &mut out.particles.vel {
        *v = rotate(*v, c, s);
    }
    for w in &mut out.walls {
        w.point = rotate(w.point, c, s);
        w.normal = rotate(w.normal, c, s);
    }
    out.gravity = rotate(out.gravity, c, s);
    out
}

fn permuted(setup: &Setup, perm: &[usize]) -> Setup {
    // New particle k is old particle perm[k].
    let mut out = setup.clone();
    let p = &setup.particles;
    let q = &mut out.particles;
    for (k, &i) in perm.iter().enumerate() {
        q.pos[k] = p.pos[i];
        q.vel[k] = p.vel[i];
        q.omega[k] = p.omega[i];
        q.theta[k] = p.theta[i];
        q.radius[k] = p.radius[i];
        q.mass[k] = p.mass[i];
        q.inertia[k] = p.inertia[i];
    }
    out
}

/// Every coordinate of every position and wall point lies in [1, 2).
fn in_unit_binade(t: &[common::Frame], setup: &Setup) -> bool {
    let ok = |x: f64| (1.0..2.0).contains(&x);
    t.iter()
        .flat_map(|f| f.pos.iter())
        .chain(setup.walls.iter().map(|w| &w.point))
        .all(|p| ok(p.x) && ok(p.y))
}

fn binade_spec() -> SceneSpec {
    SceneSpec {
        walls: true,
        gravity: true,
        origin: Vec2::new(1.5, 1.5),
        ..SceneSpec::closed()
    }
}

fn open_spec() -> SceneSpec {
    SceneSpec {
        walls: true,
        gravity: true,
        ..SceneSpec::closed()
    }
}

fn law_of(friction: bool) -> Law {
    if friction {
        Law::Coulomb
    } else {
        Law::Frictionless
    }
}

proptest! {
    #![proptest_config(config())]

    /// Translation by a binary-exact offset is bitwise exact, if the coordinates stay in one
    /// binade.
    ///
    /// Why. Scenes sit in [1, 2)^2 (ulp 2^-52) and the offset T is a multiple of 2^-10, i.e. an
    /// even multiple of that ulp, with the translated scene still in [1, 2)^2. Then `p + T` is
    /// exact, every update `fl(p + T + v dT) = fl(p + v dT) + T` rounds identically (same grid,
    /// and T keeps the mantissa's parity, so even ties round alike), and the differences
    /// `p_j - p_i` and `x - wall.point` the contact geometry reads are the same floating-point
    /// numbers in both runs. Everything downstream is therefore identical bit for bit. (Across
    /// binades the grid changes and only the tolerance below holds.)
    #[test]
    fn binary_translation_within_a_binade_is_bitwise_exact(
        sc in scene(binade_spec()),
        tx in -200i32..200, ty in -200i32..200,
        friction in any::<bool>(),
    ) {
        let law = law_of(friction);
        let t = Vec2::new(tx as f64, ty as f64) * 2f64.powi(-10);
        let moved = translated(&sc.setup, t);
        let a = trajectory(&sc.setup, law, STEPS);
        let b = trajectory(&moved, law, STEPS);
        prop_assume!(in_unit_binade(&a, &sc.setup) && in_unit_binade(&b, &moved));
        for (fa, fb) in a.iter().zip(&b) {
            for (pa, pb) in fa.pos.iter().zip(&fb.pos) {
                prop_assert_eq!(*pa + t, *pb);
            }
            prop_assert_eq!(&fa.vel, &fb.vel);
            prop_assert_eq!(&fa.omega, &fb.omega);
            prop_assert_eq!(&fa.theta, &fb.theta);
        }
    }

    /// Arbitrary translation (up to 10 m, not binary-exact) changes the run only by the
    /// amplified round-off of the coordinates.
    ///
    /// Tolerance. The translated run rounds each position to half an ulp of `|p| + |T|` at the
    /// start and on every step, the original to half an ulp of |p|; the relative positions the
    /// forces read carry the same errors (the subtraction of nearby translated coordinates is
    /// exact). Velocities depend on positions only through the forces. So the two runs differ
    /// by the response to position perturbations injected at N + 1 times, each at most
    /// `eps (|p|max + |T|)`. Their sum is `eps_x = 2 (N + 1) eps (|p|max + |T|)` (both runs), and
    /// the dynamics carries a perturbation with the gain G measured on the scene itself
    /// (`growth_factor`: initial positions perturbed by 1e-9 r in two random directions, largest
    /// position gap over the run / initial gap). Tolerance `4 G eps_x`: the factor 4 covers the
    /// injections arriving along other directions than the two sampled (observed ratios are
    /// below 0.1).
    #[test]
    fn arbitrary_translation_agrees_to_amplified_roundoff(
        sc in scene(open_spec()),
        tx in -10.0f64..10.0, ty in -10.0f64..10.0,
        friction in any::<bool>(),
    ) {
        let law = law_of(friction);
        let t = Vec2::new(tx, ty);
        let a = trajectory(&sc.setup, law, STEPS);
        let b = trajectory(&translated(&sc.setup, t), law, STEPS);
        let g = growth_factor(&sc.setup, law, STEPS, &a);
        let eps_x = 2.0 * (STEPS as f64 + 1.0) * EPS * (max_abs_position(&a) + t.norm());
        let gap = max_position_gap(&a, &b, |x| x - t);
        let tol = 4.0 * g * eps_x;
        prop_assert!(gap <= tol, "gap {gap} > tol {tol} (G = {g})");
    }

    /// Rotating the whole scene (positions, velocities, wall points and normals, gravity) about
    /// the origin rotates the run.
    ///
    /// Tolerance. The rotated data are rounded to eps of their magnitudes; after that the two
    /// runs round differently at every operation. As position-equivalent perturbations per run:
    /// the positions, relative positions and wall distances carry eps |p|max per step (N + 1
    /// times); the rotated initial velocities eps |v|max, drifting by `eps |v|max N dT`; the
    /// force components (normal and tangent from a rounded dx/d) eps |a|max per step in the
    /// acceleration, drifting by at most `eps |a|max N^2 dT^2 / 2`... summed as
    /// `eps_x = 2 eps [(N + 1) |p|max + N dT |v|max + N^2 dT^2 |a|max]` for both runs, carried
    /// with the measured gain G as in the translation test; tolerance `4 G eps_x` (same reason).
    #[test]
    fn rotated_scene_gives_the_rotated_run(
        sc in scene(open_spec()),
        angle in 0.0f64..std::f64::consts::TAU,
        friction in any::<bool>(),
    ) {
        let law = law_of(friction);
        let a = trajectory(&sc.setup, law, STEPS);
        let b = trajectory(&rotated(&sc.setup, angle), law, STEPS);
        let g = growth_factor(&sc.setup, law, STEPS, &a);
        let (n, dt) = (STEPS as f64, sc.setup.dt);
        let eps_x = 2.0 * EPS * ((n + 1.0) * max_abs_position(&a)
            + n * dt * max_speed(&a) + n * n * dt * dt * max_accel(&a, dt));
        let (c, s) = (angle.cos(), angle.sin());
        let gap = max_position_gap(&a, &b, |x| rotate(x, c, -s));
        let tol = 4.0 * g * eps_x;
        prop_assert!(gap <= tol, "gap {gap} > tol {tol} (G = {g})");
        // Spins are scalars: the same up to the same amplified round-off, per radius.
        let r_min = sc.setup.particles.radius.iter().cloned().fold(f64::INFINITY, f64::min);
        for (fa, fb) in a.iter().zip(&b) {
            for (wa, wb) in fa.theta.iter().zip(&fb.theta) {
                prop_assert!((wa - wb).abs() <= 2.0 * tol / r_min, "theta {wa} vs {wb}");
            }
        }
    }

    /// Renumbering the particles renumbers the run.
    ///
    /// Why and tolerance. A pair's computation is antisymmetric in (i, j) bit for bit except
    /// for one sum: `fl(p_i - p_j) = -fl(p_j - p_i)`, so n and t flip sign exactly and dV_n is
    /// the same number, but `dV_t = dv.t + w_i r_i + w_j r_j` adds its last two terms in the other
    /// order. Beyond that only the order in which a disk's contact forces are summed changes
    /// (contacts are visited in key order). Floating-point addition is commutative, so a disk
    /// with at most two disk-disk contacts (plus wall contacts, always added afterwards in wall
    /// order) gets the identical sum: frictionless runs in which no disk ever has three
    /// disk-disk contacts must agree bitwise. Otherwise, per step and per run:
    /// - each force sum of k contributions may differ by `(k - 1) eps sum_c |F_c|`, an
    ///   acceleration error of at most `eps k_max A`, `A = max_i sum_c |F_c|/m_i`
    ///   (`Frame::force_sum`), drifting over the remaining steps by `eps k_max A N^2 dT^2/2`;
    /// - (friction) dV_t may differ by `eps W`, `W = max (|v_i| + |v_j| + |w_i| r_i + |w_j| r_j)`:
    ///   a slip-displacement error `eps W dT` per step in the spring (N of them) and a dashpot
    ///   force error `c_t eps W`, drifting by `c_t eps W N^2 dT^2/(2 m_min)`.
    ///
    /// - once the velocities differ, every position update rounds on its own: an ulp of
    ///   `X = max |x|` per step (this term was missing at first; a proptest case with three
    ///   contacts on a disk showed a 25-ulp gap over 200 steps).
    ///
    /// Summed over both runs,
    /// `eps_x = eps [k_max A N^2 dT^2 + N X + 2 N dT W + c_t W N^2 dT^2/m_min]`,
    /// carried with the measured gain G; tolerance `4 G eps_x` (same reason as above).
    #[test]
    fn renumbered_particles_give_the_renumbered_run(
        sc in scene(open_spec()),
        perm in Just((0..6).collect::<Vec<usize>>()).prop_shuffle(),
        friction in any::<bool>(),
    ) {
        let law = law_of(friction);
        let n_p = sc.setup.particles.len();
        let perm: Vec<usize> = perm.into_iter().filter(|&i| i < n_p).collect();
        let a = trajectory(&sc.setup, law, STEPS);
        let b = trajectory(&permuted(&sc.setup, &perm), law, STEPS);
        let k_max = a.iter().map(|f| f.max_pair_contacts).max().unwrap_or(0);
        let remap = |t: &[common::Frame]| -> Vec<Vec<Vec2>> {
            // Back to the original numbering: old particle perm[k] is new particle k.
            t.iter().map(|f| {
                let mut v = vec![Vec2::zeros(); n_p];
                for (k, &i) in perm.iter().enumerate() { v[i] = f.pos[k]; }
                v
            }).collect()
        };
        let bp = remap(&b);
        if k_max <= 2 && !friction {
            for (fa, pb) in a.iter().zip(&bp) {
                prop_assert_eq!(&fa.pos, pb);
            }
        } else {
            let dt = sc.setup.dt;
            let n = STEPS as f64;
            let mut acc: f64 = 0.0;
            for f in &a {
                for (fs, m) in f.force_sum.iter().zip(&sc.setup.particles.mass) {
                    acc = acc.max(fs / m);
                }
            }
            let g = growth_factor(&sc.setup, law, STEPS, &a);
            let m_min = sc.setup.particles.mass.iter().cloned().fold(f64::INFINITY, f64::min);
            let mut w_rel: f64 = 0.0;
            for f in &a {
                let fastest = f.vel.iter().zip(&f.omega).zip(&sc.setup.particles.radius)
                    .map(|((v, w), r)| v.norm() + w.abs() * r)
                    .fold(0.0, f64::max);
                w_rel = w_rel.max(2.0 * fastest);
            }
            let ct = sc.setup.material.beta * sc.setup.material.kt;
            // Once the two runs' velocities differ at all, each position update `x += v dT`
            // rounds on its own: up to an ulp of |x| per step, N of them.
            let x_max = a.iter().flat_map(|f| f.pos.iter()).map(|p| p.x.abs().max(p.y.abs())).fold(0.0, f64::max);
            let eps_x = EPS * (k_max as f64 * acc * n * n * dt * dt
                + n * x_max
                + if friction { 2.0 * n * dt * w_rel + ct * w_rel * n * n * dt * dt / m_min }
                  else { 0.0 });
            let tol = 4.0 * g * eps_x;
            let mut gap: f64 = 0.0;
            for (fa, pb) in a.iter().zip(&bp) {
                for (x, y) in fa.pos.iter().zip(pb) { gap = gap.max((x - y).norm()); }
            }
            prop_assert!(gap <= tol, "gap {gap} > tol {tol} (G = {g}, k = {k_max})");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Discrete energy

/// Relative velocity (normal, tangential) of j with respect to i in a frame with normal n.
fn rel(vi: Vec2, wi: f64, ri: f64, vj: Vec2, wj: f64, rj: f64, n: Vec2) -> (f64, f64) {
    let t = Vec2::new(n.y, -n.x);
    let dv = vj - vi;
    (dv.dot(&n), dv.dot(&t) + wi * ri + wj * rj)
}

struct EnergyReport {
    /// Largest `E_n - E_0 - allowance_n`, relative to the round-off bound (must be <= 1).
    worst: f64,
    /// Largest `E_n - E_0` (J) and the final allowance (J).
    max_gain: f64,
    allowance: f64,
    ledger_ratio: f64,
    contacts_constant: bool,
}

/// The discrete energy `E_n = sum 1/2 m V^{n-1/2}.V^{n+1/2} + 1/2 I w^{n-1/2} w^{n+1/2} +
/// stored springs of step n` along a run, against `E_0` plus the derived allowance.
fn energy_run<T: TangentialLaw>(setup: Setup, law: T, steps: usize) -> EnergyReport {
    let mat = setup.material;
    let (cn, ct) = (mat.beta * mat.kn, mat.beta * mat.kt);
    let coulomb = T::ACTIVE;
    let dt = setup.dt;
    let alpha = mat.alpha;
    let mut sim = Simulation::builder(setup)
        .detector(AllPairs)
        .law(law)
        .ledger(Ledger::default())
        .build();
    let (mass, inertia, radius) = {
        let p = sim.particles();
        (p.mass.clone(), p.inertia.clone(), p.radius.clone())
    };
    let np = mass.len();
    type Hist = BTreeMap<(usize, usize), (f64, f64, Vec2)>;
    let pairs = |s: &Simulation<AllPairs, T, NoExternal, Ledger>| -> Hist {
        s.pair_contacts()
            .map(|(i, j, h)| ((i, j), (h.f_n, h.f_t, h.n)))
            .collect()
    };
    let walls_of = |s: &Simulation<AllPairs, T, NoExternal, Ledger>| -> Hist {
        s.wall_contact_list()
            .map(|(w, i, h)| ((w, i), (h.f_n, h.f_t, h.n)))
            .collect()
    };
    let contact_count0 = sim.pair_contacts().count() + sim.wall_contact_list().count();
    let mut contacts_constant = true;
    // Per step n: velocities V^{n-1/2} (vs[n]) and V^{n+1/2} (vs[n + 1]), spins alike, and the
    // histories H^n written by step n (with the normal of x_n).
    let mut vs: Vec<Vec<Vec2>> = vec![sim.particles().vel.clone()];
    let mut ws: Vec<Vec<f64>> = vec![sim.particles().omega.clone()];
    let mut hp: Vec<Hist> = Vec::new();
    let mut hw: Vec<Hist> = Vec::new();
    let mut energy: Vec<f64> = Vec::new();
    let mut slip: Vec<f64> = Vec::new();
    let mut scale: f64 = 0.0;
    let mut last_friction = 0.0;
    for _ in 0..steps {
        sim.step().unwrap();
        let p = sim.particles();
        let (v_old, w_old) = (vs.last().unwrap().clone(), ws.last().unwrap().clone());
        let mut e = sim.stored_spring_energy();
        let mut k_abs = 0.0;
        for i in 0..np {
            e += 0.5 * mass[i] * v_old[i].dot(&p.vel[i]) + 0.5 * inertia[i] * w_old[i] * p.omega[i];
            k_abs +=
                0.5 * mass[i] * p.vel[i].norm_squared() + 0.5 * inertia[i] * p.omega[i].powi(2);
        }
        scale = scale.max(k_abs + sim.stored_spring_energy());
        energy.push(e);
        vs.push(p.vel.clone());
        ws.push(p.omega.clone());
        hp.push(pairs(&sim));
        hw.push(walls_of(&sim));
        let fr = sim.ledger().dissipated_friction;
        slip.push(fr - last_friction);
        last_friction = fr;
        contacts_constant &=
            sim.pair_contacts().count() + sim.wall_contact_list().count() == contact_count0;
    }
    // Allowance for E_{n+1} - E_n, n = 0..steps-2.
    let mut allowance = vec![0.0; steps];
    for n in 0..steps.saturating_sub(1) {
        let (vm, v0, vp) = (&vs[n], &vs[n + 1], &vs[n + 2]);
        let (wm, w0, wp) = (&ws[n], &ws[n + 1], &ws[n + 2]);
        let mut a = 0.0;
        // Frame rotation and mismatch of the projected spring history, pairs present at n and
        // n + 1; dashpot reversal of every contact at step n; the no-tension clamp.
        for (&(i, j), &(f_n, f_t, nrm)) in &hp[n] {
            let mag = (f_n * f_n + f_t * f_t).sqrt();
            if let Some(&(_, _, nrm1)) = hp[n + 1].get(&(i, j)) {
                let c = (nrm1 - nrm).norm();
                let vrel = (v0[j] - v0[i]).norm();
                let om = (w0[i] * radius[i] + w0[j] * radius[j]).abs();
                a += 0.5 * dt * mag * (vrel + om) * c * (1.0 + c);
                if coulomb {
                    a += 0.5 * (1.0 / mat.kn - 1.0 / mat.kt).abs() * mag * mag * (c + c * c);
                }
            }
            let um = rel(vm[i], wm[i], radius[i], vm[j], wm[j], radius[j], nrm);
            let u0 = rel(v0[i], w0[i], radius[i], v0[j], w0[j], radius[j], nrm);
            a += 0.5 * dt * cn * (-um.0 * u0.0).max(0.0);
            if coulomb {
                a += 0.5 * dt * ct * (-um.1 * u0.1).max(0.0);
            }
            if f_n + cn * um.0 > 0.0 {
                a += dt * mag * (um.0.abs() + um.1.abs() + u0.0.abs() + u0.1.abs());
            }
        }
        for (&(_, i), &(f_n, f_t, nrm)) in &hw[n] {
            let mag = (f_n * f_n + f_t * f_t).sqrt();
            let um = rel(vm[i], wm[i], radius[i], Vec2::zeros(), 0.0, 0.0, nrm);
            let u0 = rel(v0[i], w0[i], radius[i], Vec2::zeros(), 0.0, 0.0, nrm);
            a += 0.5 * dt * cn * (-um.0 * u0.0).max(0.0);
            if coulomb {
                a += 0.5 * dt * ct * (-um.1 * u0.1).max(0.0);
            }
            if f_n + cn * um.0 > 0.0 {
                a += dt * mag * (um.0.abs() + um.1.abs() + u0.0.abs() + u0.1.abs());
            }
        }
        // Global damping at a velocity reversal.
        for i in 0..np {
            let lin = -v0[i].dot(&(vp[i] + v0[i] * 2.0 + vm[i]));
            let rot = -w0[i] * (wp[i] + 2.0 * w0[i] + wm[i]);
            a += 0.25 * dt * alpha * (mass[i] * lin.max(0.0) + inertia[i] * rot.max(0.0));
        }
        // A slip that raises the spring energy (trial total dominated by the dashpot).
        a += (-slip[n + 1]).max(0.0);
        allowance[n + 1] = allowance[n] + a;
    }
    let round = 16.0 * EPS * steps as f64 * scale;
    let mut worst: f64 = 0.0;
    let mut max_gain: f64 = 0.0;
    for n in 0..steps {
        let gain = energy[n] - energy[0];
        max_gain = max_gain.max(gain);
        worst = worst.max((gain - allowance[n]) / round);
    }
    let t = sim.ledger();
    EnergyReport {
        worst,
        max_gain,
        allowance: allowance[steps - 1],
        ledger_ratio: t.kinetic_residual().abs() / round,
        contacts_constant,
    }
}

fn energy_spec(friction: bool, equal_stiffness: bool) -> SceneSpec {
    SceneSpec {
        walls: true,
        gravity: false,
        friction,
        equal_stiffness,
        max_beta: 2e-4,
        max_alpha: 5.0,
        speed: 0.01,
        overlap_chance: 0.6,
        min_gap: 0.15,
        max_gap: 0.5,
        ..SceneSpec::closed()
    }
}

fn check_energy(report: EnergyReport) -> Result<(), TestCaseError> {
    prop_assume!(report.contacts_constant);
    prop_assert!(
        report.worst <= 1.0,
        "discrete energy gained beyond the allowance: worst {} (gain {}, allowance {})",
        report.worst,
        report.max_gain,
        report.allowance
    );
    prop_assert!(
        report.ledger_ratio <= 1.0,
        "ledger residual ratio {}",
        report.ledger_ratio
    );
    Ok(())
}

const ENERGY_STEPS: usize = 60;

proptest! {
    #![proptest_config(config())]

    /// No gain of the leapfrog's discrete energy, frictionless contacts (beta, alpha >= 0).
    ///
    /// The conserved quantity. For `m (V^{n+1/2} - V^{n-1/2}) = dT (F^n - alpha m Vbar)` and a
    /// spring force that is position-consistent (`F^{n+1} - F^n = K (u_{n+1} - u_n)`),
    /// `E_n = sum 1/2 m V^{n-1/2}.V^{n+1/2} (+ rotation) + sum F^n^2/(2K)` satisfies
    /// `E_{n+1} - E_n = 1/2 V^{n+1/2}.(F^n + F^{n+1}) dT + dE_spring = 0` exactly for undamped
    /// fixed-normal springs. What may still raise it, each bounded from observed quantities
    /// (`energy_run`):
    /// - the dashpot reads lagged velocities: its share `-1/2 c dT u_{n+1/2} (u_{n-1/2} +
    ///   u_{n+1/2})` is positive only at a reversal, at most `1/2 c dT max(0, -u_{n-1/2} u_{n+1/2})`
    ///   per contact component; global damping likewise
    ///   `1/4 alpha dT m max(0, -V^{n+1/2}.(V^{n+3/2} + 2 V^{n+1/2} + V^{n-1/2}))`;
    /// - a turning normal: the spring increment is taken along the new normal while the old
    ///   force did its work along the old one, a mismatch of at most
    ///   `1/2 dT |F^n| (|V_j - V_i| + |w_i r_i + w_j r_j|) c (1 + c)` with `c = |n^{n+1} - n^n|`
    ///   (frictionless projection only shrinks the carried force: no frame term);
    /// - the no-tension clamp (spring history kept but not applied): `dT |F| (|u-| + |u+|)`.
    ///
    /// The onset error of new contacts is excluded: runs where a contact starts or ends are
    /// discarded (scenes have gaps of at least 15 % of the sum of radii, overlaps of 1-4 % of the
    /// smaller radius, and run 60 steps). Round-off: the identity
    /// holds to `16 eps N E_scale` (a few rounded terms per step, as in tests/energy_ledger.rs),
    /// and the ledger's kinetic identity must close to the same bound.
    #[test]
    fn frictionless_closed_system_never_gains_discrete_energy(sc in scene(energy_spec(false, false))) {
        check_energy(energy_run(sc.setup, Frictionless, ENERGY_STEPS))?;
    }

    /// As above with Coulomb friction and K_t = K_n: the stored energy `|F|^2/(2K)` is then the
    /// same in any frame, the projected history keeps |F|, and no frame term arises. The
    /// allowance adds a slip that raises the stored spring energy (the Coulomb law carries the
    /// capped total on the spring with the sign of the trial total; when the trial dashpot
    /// dominates, the new spring force can be larger than the trial spring: the ledger's
    /// friction loss of that step is then negative, and its negative is allowed).
    #[test]
    fn frictional_equal_stiffness_closed_system_never_gains_discrete_energy(
        sc in scene(energy_spec(true, true))
    ) {
        check_energy(energy_run(sc.setup, Coulomb, ENERGY_STEPS))?;
    }

    /// As above with K_t != K_n. Rotating the contact frame by angle D with the force vector
    /// fixed changes `f_n^2/(2K_n) + f_t^2/(2K_t)` by
    /// `1/2 (1/K_n - 1/K_t) [(f_t^2 - f_n^2) sin^2 D + 2 f_n f_t sin D cos D]`, at most
    /// `1/2 |1/K_n - 1/K_t| |F|^2 (c + c^2)` (c the chord >= sin D): the projected history is not
    /// a conservative potential, and this is added to the allowance.
    #[test]
    fn frictional_closed_system_gains_at_most_the_frame_rotation_term(
        sc in scene(energy_spec(true, false))
    ) {
        check_energy(energy_run(sc.setup, Coulomb, ENERGY_STEPS))?;
    }
}
