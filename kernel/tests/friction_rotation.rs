//! Friction and rotation, which the thesis never validated (its section 5.1 cases are all
//! frictionless and spin-free): a disk on an incline, rolling and sliding, and an oblique impact
//! in gross sliding.
//!
//! Notation. Incline: the wall's outward normal is `N = (sin th, cos th)`, so "down the slope" is
//! `d = (cos th, -sin th)` (toward +x) and gravity `(0, -g)` has the component `g sin th` along d.
//! The contact normal is `n = -N` (disk into wall) and the tangent `t = (n_y, -n_x) = -d`. Let
//! `kappa = I/(m r^2)` (2/5 sphere, 1/2 disk), `psi = -theta` the clockwise rotation, `xi` the
//! distance travelled along d and `s = xi - r psi` the slip of the contact point, which is what the
//! incremental tangential spring integrates: `F_t = K_t s` (its increments are `K_t dV_t dT` with
//! `dV_t = v.d + omega r = ds/dt`, and the first step adds nothing while `s_0 = 0`).
//!
//! The leapfrog identity used throughout. Force along d is `m g sin th - F`, torque gives
//! `I dpsi'/dt = F r` for the tangential force magnitude F (the same number in both), so
//! `m xi + (I/r) psi` has second difference exactly `m g sin th dT^2` per step whatever F does.
//! With `v(0) = 0` read as `V^{-dT/2}` (thesis start) this gives
//! `(1 + kappa) xi_n - kappa s_n = g sin th dT^2 n (n + 1)/2`, so the second difference of xi over
//! three samples `k` steps apart is `Delta^2 xi = a_roll (k dT)^2 + kappa/(1+kappa) Delta^2 s` with
//! `a_roll = g sin th/(1 + kappa)`: the linear start-up term cancels and only the spring's
//! oscillation about its equilibrium stretch remains.

use dem_kernel::{
    Coulomb, Ledger, MassModel, Material, Particles, SchemeOptions, Setup, Simulation, Vec2, Wall,
};

const G: f64 = 9.81;
const RADIUS: f64 = 0.0075;
const DENSITY: f64 = 2560.0;
const EPS: f64 = f64::EPSILON;

/// Sphere mass model, and a disk mass model of thickness 4r/3, which has the same mass
/// (pi r^2 rho 4r/3 = 4/3 pi r^3 rho), so only the moment of inertia differs.
fn mass_models() -> [MassModel; 2] {
    [
        MassModel::Sphere,
        MassModel::Disk {
            thickness: 4.0 * RADIUS / 3.0,
        },
    ]
}

fn kappa(model: MassModel) -> f64 {
    let m = model.mass(RADIUS, DENSITY);
    model.inertia(RADIUS, m) / (m * RADIUS * RADIUS)
}

struct Incline {
    theta: f64,
    model: MassModel,
    kt: f64,
    beta: f64,
    friction_deg: f64,
}

/// Rigid-body limit of rolling without slip: the friction needed, `m g sin th kappa/(1+kappa)`,
/// must not exceed `mu m g cos th`, i.e. `tan th <= mu (1 + m r^2/I) = mu (1 + kappa)/kappa`.
fn limit_tan(model: MassModel, mu: f64) -> f64 {
    let k = kappa(model);
    mu * (1.0 + k) / k
}

const KN: f64 = 200.0;
const MU_DEG: f64 = 35.0;

impl Incline {
    fn mass(&self) -> f64 {
        self.model.mass(RADIUS, DENSITY)
    }

    /// Tangential angular frequency of the stuck contact: `s'' = g sin th - K_t s (1 + 1/kappa)/m`.
    fn omega_t(&self) -> f64 {
        (self.kt * (1.0 + 1.0 / kappa(self.model)) / self.mass()).sqrt()
    }

    /// Time step: omega dT = 0.01 for the faster of the normal and tangential springs.
    fn dt(&self) -> f64 {
        let wn = (KN / self.mass()).sqrt();
        0.01 / wn.max(self.omega_t())
    }

    /// Run length: as long as possible (the spring term in the tolerance falls as 1/(omega_t h)^2)
    /// while the disk, accelerating at `a`, still moves less than r/8 per step at the end (the
    /// kernel's guard stops a run at r/4 per step), and at most 60 000 steps; a multiple of 3.
    fn steps(&self, a: f64) -> usize {
        let dt = self.dt();
        let n = (RADIUS / (8.0 * a * dt * dt)).min(60_000.0) as usize;
        n - n % 3
    }

    fn setup(&self) -> Setup {
        let mut material = Material::table_4_1();
        material.kn = KN;
        material.kt = self.kt;
        material.beta = self.beta;
        material.alpha = 0.0;
        material.friction_angle_deg = self.friction_deg;
        material.mass_model = self.model;
        let normal = Vec2::new(self.theta.sin(), self.theta.cos());
        let m = self.mass();
        // Static overlap: K_n delta = m g cos th balances the normal part of gravity.
        let delta = m * G * self.theta.cos() / KN;
        let mut particles = Particles::new();
        particles.push(
            normal * (RADIUS - delta),
            Vec2::zeros(),
            0.0,
            RADIUS,
            DENSITY,
            self.model,
        );
        Setup {
            particles,
            walls: vec![Wall::new(Vec2::zeros(), normal).unwrap()],
            material,
            gravity: Vec2::new(0.0, -G),
            dt: self.dt(),
            options: SchemeOptions::default(),
        }
    }
}

struct InclineRun {
    /// Along-slope distance xi_n and rotation theta_n (counter-clockwise) at the sample steps.
    xi: [f64; 3],
    theta: [f64; 3],
    /// Steps between samples.
    k: usize,
    dt: f64,
    /// Largest |position| and |velocity| over the run, for the round-off bound.
    max_pos: f64,
    max_vel: f64,
    steps: usize,
    /// Friction loss recorded by the ledger (zero iff the contact never slid).
    friction_loss: f64,
    /// Contact-point slip velocity v.d + omega r at every step after the first sample.
    min_slip_rate_late: f64,
    spin_sign_ok: bool,
}

fn run_incline(c: &Incline, steps: usize) -> InclineRun {
    let setup = c.setup();
    let dt = setup.dt;
    let d = Vec2::new(c.theta.cos(), -c.theta.sin());
    let p0 = setup.particles.pos[0];
    let mut sim = Simulation::builder(setup)
        .law(Coulomb)
        .ledger(Ledger::default())
        .build();
    let k = steps / 3;
    let (mut xi, mut theta) = ([0.0; 3], [0.0; 3]);
    let (mut max_pos, mut max_vel) = (0.0_f64, 0.0_f64);
    let mut min_slip_rate_late = f64::INFINITY;
    let mut spin_sign_ok = true;
    for n in 1..=steps {
        sim.step().unwrap();
        let p = sim.particles();
        max_pos = max_pos.max(p.pos[0].norm());
        max_vel = max_vel.max(p.vel[0].norm());
        // Rolling or sliding down toward +x, the friction torque is clockwise: omega <= 0.
        spin_sign_ok &= p.omega[0] <= 0.0;
        if n > k {
            min_slip_rate_late = min_slip_rate_late.min(p.vel[0].dot(&d) + p.omega[0] * RADIUS);
        }
        if n % k == 0 && n / k >= 1 && n / k <= 3 {
            xi[n / k - 1] = (p.pos[0] - p0).dot(&d);
            theta[n / k - 1] = p.theta[0];
        }
        assert_eq!(
            sim.wall_contact_list().count(),
            1,
            "the disk stays on the slope"
        );
    }
    InclineRun {
        xi,
        theta,
        k,
        dt,
        max_pos,
        max_vel,
        steps,
        friction_loss: sim.ledger().dissipated_friction,
        min_slip_rate_late,
        spin_sign_ok,
    }
}

impl InclineRun {
    fn d2(v: [f64; 3]) -> f64 {
        v[2] - 2.0 * v[1] + v[0]
    }
    fn h2(&self) -> f64 {
        let h = self.k as f64 * self.dt;
        h * h
    }
    /// Round-off bound on a second difference of positions: every step rounds each coordinate to
    /// half an ulp (at most eps |x| for the vector) and the velocity to eps |v|, which carried
    /// over the remaining steps moves the position by up to n eps |v| dT per step; worst-case
    /// linear accumulation gives `|delta x_n| <= eps (n |x|max + n^2 |v|max dT)`, and the second
    /// difference sums four of them (1 + 2 + 1).
    fn roundoff(&self) -> f64 {
        let n = self.steps as f64;
        4.0 * EPS * (n * self.max_pos + n * n * self.max_vel * self.dt)
    }
}

/// Undamped rolling below the limit angle (sphere and disk mass models).
///
/// Pins down: the friction spring makes a disk roll without slipping with
/// `a = g sin th/(1 + I/(m r^2))`, the spin follows `theta'' = -a/r` (clockwise when rolling
/// toward +x), and the contact never reaches the Coulomb limit.
///
/// Expected value and tolerance. From the identity in the module header,
/// `|Delta^2 xi - a_roll h^2| <= kappa/(1+kappa) |Delta^2 s|` and, since `r psi = xi - s`,
/// `|Delta^2 theta + a_roll h^2/r| <= |Delta^2 s|/((1+kappa) r)`. With beta = 0 the stuck contact
/// is the Verlet oscillator `s'' = -omega_t^2 (s - s_eq)`, `s_eq = m g sin th kappa/((1+kappa) K_t)`,
/// started from s_0 = 0, s_1 = (omega_t dT)^2 s_eq; its discrete invariant
/// `u_n^2 + u_{n+1}^2 - (2 - (omega_t dT)^2) u_n u_{n+1}` (u = s - s_eq) fixes the amplitude at
/// `A = s_eq/sqrt(1 - (omega_t dT)^2/4)`, so `|Delta^2 s| <= 4 A`. Round-off as in
/// [`InclineRun::roundoff`]. The stick condition, `K_t max s <= K_t (s_eq + A) ~ 2 F_rigid`, must
/// stay below mu m g cos th: th = 20 deg gives `2 F_rigid/cap = 2 tan th kappa/((1+kappa) mu)`
/// <= 0.30 for both mass models, so the ledger's friction loss must be exactly zero.
#[test]
fn undamped_disk_rolls_without_slip_with_the_rigid_body_acceleration() {
    for model in mass_models() {
        let c = Incline {
            theta: 20f64.to_radians(),
            model,
            kt: 20.0,
            beta: 0.0,
            friction_deg: MU_DEG,
        };
        let kap = kappa(model);
        let a_roll = G * c.theta.sin() / (1.0 + kap);
        let r = run_incline(&c, c.steps(a_roll));
        let f_rigid = c.mass() * G * c.theta.sin() * kap / (1.0 + kap);
        let s_eq = f_rigid / c.kt;
        let wdt = c.omega_t() * r.dt;
        let amp = s_eq / (1.0 - wdt * wdt / 4.0).sqrt();
        let h2 = r.h2();

        let err_x = (InclineRun::d2(r.xi) - a_roll * h2).abs();
        let tol_x = kap / (1.0 + kap) * 4.0 * amp + r.roundoff();
        let err_th = (InclineRun::d2(r.theta) + a_roll * h2 / RADIUS).abs();
        let tol_th = 4.0 * amp / ((1.0 + kap) * RADIUS) + r.roundoff() / RADIUS;
        println!(
            "{}: rolling a err/tol {:.3e}/{:.3e} (rel tol {:.1e}), spin {:.3e}/{:.3e}",
            model.name(),
            err_x,
            tol_x,
            tol_x / (a_roll * h2),
            err_th,
            tol_th
        );
        assert!(err_x <= tol_x, "{}: {err_x} > {tol_x}", model.name());
        assert!(err_th <= tol_th, "{}: {err_th} > {tol_th}", model.name());
        assert!(r.spin_sign_ok, "rolling toward +x must spin clockwise");
        assert_eq!(r.friction_loss, 0.0, "the contact must never slide");
        let cap = MU_DEG.to_radians().tan() * c.mass() * G * c.theta.cos();
        assert!(c.kt * (s_eq + amp) < cap);
    }
}

/// Overdamped rolling just below the limit angle, tan th = 0.9 mu (1 + kappa)/kappa.
///
/// Pins down the limit angle from below: the stuck contact needs 0.9 of the Coulomb limit in the
/// rigid solution, so an overshoot of the total tangential force `F_t + D_t` by more than 11 %
/// would make it slide. In units of the stuck mode (`tau = omega_t t`, `zeta = beta omega_t/2`,
/// the normal dashpot being idle since the disk does not move along n) the stretch obeys
/// `s'' + 2 zeta s' + s = s_eq` from rest, and the total force is `K_t (s + 2 zeta s') =
/// K_t (s_eq - s'')`: its overshoot is `-min s''/s_eq`. Critical damping gives e^-2 = 13.5 %
/// (too much: this is the dashpot's share, the stretch itself never overshoots); with
/// roots `l_1,2 = -zeta +- sqrt(zeta^2 - 1)` the overdamped `s''/s_eq = (l_1 e^{l_1 tau} -
/// l_2 e^{l_2 tau})/(l_1 - l_2)` has its minimum about `-1/(4 zeta^2)`, -2.4 % at zeta = 3, which
/// is used here. The contact must therefore never slide (friction loss exactly zero).
/// Expected acceleration a_roll as in the undamped test; the spring term is bounded by
/// `4 kappa/(1+kappa) max_{t >= t_1} |s - s_eq|` with `|s - s_eq| <= |l_2/(l_1 - l_2)| s_eq
/// e^{l_1 tau}` (the slow mode; the fast one is smaller), taken with the decay rate halved for
/// the lagged discrete dashpot (which changes rates by O(zeta omega_t dT), a few %), plus
/// round-off.
#[test]
fn overdamped_disk_rolls_just_below_the_limit_angle() {
    let mu = MU_DEG.to_radians().tan();
    for model in mass_models() {
        let mut c = Incline {
            theta: (0.9 * limit_tan(model, mu)).atan(),
            model,
            kt: 20.0,
            beta: 0.0,
            friction_deg: MU_DEG,
        };
        let zeta = 3.0;
        c.beta = 2.0 * zeta / c.omega_t();
        let kap = kappa(model);
        let a_roll = G * c.theta.sin() / (1.0 + kap);
        let r = run_incline(&c, c.steps(a_roll));
        let s_eq = c.mass() * G * c.theta.sin() * kap / ((1.0 + kap) * c.kt);
        let wt1 = c.omega_t() * r.k as f64 * r.dt;
        let (l1, l2) = (
            -zeta + (zeta * zeta - 1.0_f64).sqrt(),
            -zeta - (zeta * zeta - 1.0_f64).sqrt(),
        );
        let transient = (l2 / (l1 - l2)).abs() * s_eq * (0.5 * l1 * wt1).exp();
        let h2 = r.h2();
        let err = (InclineRun::d2(r.xi) - a_roll * h2).abs();
        let tol = 4.0 * kap / (1.0 + kap) * transient + r.roundoff();
        let err_th = (InclineRun::d2(r.theta) + a_roll * h2 / RADIUS).abs();
        let tol_th = (4.0 * transient / (1.0 + kap) + r.roundoff()) / RADIUS;
        println!(
            "{}: near-limit rolling err/tol {:.3e}/{:.3e}, spin {:.3e}/{:.3e}",
            model.name(),
            err,
            tol,
            err_th,
            tol_th
        );
        assert_eq!(
            r.friction_loss, 0.0,
            "the contact must stick below the limit"
        );
        assert!(err <= tol, "{}: {err} > {tol}", model.name());
        assert!(err_th <= tol_th, "{}: {err_th} > {tol_th}", model.name());
        assert!(r.spin_sign_ok);
    }
}

/// Sliding just above the limit angle, tan th = 1.1 mu (1 + kappa)/kappa (beta = 0).
///
/// Pins down: above the limit the disk slides with `a = g (sin th - mu cos th)` and spins up
/// with `theta'' = -mu m g cos th r/I`, the friction force being exactly the Coulomb limit.
///
/// Derivation. At start the contact sticks and s rises toward 2 s_eq; since the rigid friction
/// demand exceeds the cap, the spring reaches the cap while still stretching, within a quarter
/// period `pi/(2 omega_t)` (about 400 steps here). From then on the slip accelerates at
/// `g cos th (tan th - mu (1 + 1/kappa)) > 0`, so every step's trial force exceeds the cap and
/// the applied force is exactly `mu |F_n|`, with `F_n = m g cos th` (the disk does not move along
/// n). The motion is then uniformly accelerated in xi and theta and the second differences over
/// samples after the onset equal `a h^2` and `-mu m g cos th r/I h^2` up to round-off
/// ([`InclineRun::roundoff`], plus the relative round-off of the force, a few eps of a h^2).
/// Checked: the slip rate is positive at every step after the first sample (gross sliding held)
/// and the friction loss is positive.
#[test]
fn disk_slides_above_the_limit_angle_with_the_coulomb_acceleration() {
    let mu = MU_DEG.to_radians().tan();
    for model in mass_models() {
        let c = Incline {
            theta: (1.1 * limit_tan(model, mu)).atan(),
            model,
            kt: 20.0,
            beta: 0.0,
            friction_deg: MU_DEG,
        };
        let m = c.mass();
        let inertia = model.inertia(RADIUS, m);
        let a = G * (c.theta.sin() - mu * c.theta.cos());
        let r = run_incline(&c, c.steps(a));
        let alpha = -mu * m * G * c.theta.cos() * RADIUS / inertia;
        let h2 = r.h2();
        let err = (InclineRun::d2(r.xi) - a * h2).abs();
        let tol = r.roundoff() + 16.0 * EPS * a.abs() * h2;
        let err_th = (InclineRun::d2(r.theta) - alpha * h2).abs();
        let tol_th = r.roundoff() / RADIUS + 16.0 * EPS * alpha.abs() * h2;
        println!(
            "{}: sliding err/tol {:.3e}/{:.3e}, spin {:.3e}/{:.3e}, min late slip rate {:.3e}",
            model.name(),
            err,
            tol,
            err_th,
            tol_th,
            r.min_slip_rate_late
        );
        assert!(r.min_slip_rate_late > 0.0, "gross sliding must hold");
        assert!(r.friction_loss > 0.0);
        assert!(err <= tol, "{}: {err} > {tol}", model.name());
        assert!(err_th <= tol_th, "{}: {err_th} > {tol_th}", model.name());
        assert!(r.spin_sign_ok);
    }
}

/// Oblique impact on a floor in gross sliding (sphere and disk mass models, no gravity).
///
/// A disk arrives with v = (0.5, -0.1) m/s, omega = 0, on the floor y = 0 (n = (0,-1),
/// t = (-1, 0), so `dV_t = v_x + omega r > 0` and the friction force on the disk points along -x
/// and its torque `-F_t r` is clockwise). Pins down:
///
/// 1. tangential impulse `J_t = m (v_x0 - v_x1)` equals `mu J_n`, `J_n = m (v_y1 - v_y0)`;
/// 2. the spin afterwards is `omega_1 = -J_t r/I` (clockwise);
/// 3. the contact point still slides at the end, `v_x1 + omega_1 r > 0`, and equals the
///    rigid-impulse value `v_x0 - mu J_n (1 + 1/kappa)/m`.
///
/// Bound from the stick phase at onset. A new contact's springs start at zero and both grow
/// with the same factor (dT + beta) on the first step (`F_n + D_n = K_n dV_n (dT + beta)`,
/// trial `F_t + D_t = K_t dV_t (dT + beta)`), so it slides from its first step when
/// `K_t dV_t > mu K_n |dV_n|`; on later steps the cap can grow by at most
/// `mu K_n (|dV_n| dT + beta |Delta dV_n|)`, `|Delta dV_n| <= omega_n |v_y0| dT (1 + 2 zeta)`, while
/// the trial grows by `K_t dV_t (dT + beta)`. The smallest dV_t during the impact is above the
/// rigid end value `v_x0 - 2 mu |v_y0| (1 + 1/kappa) >= 0.24` m/s, so with K_t = K_n the margin is
/// more than 6: no stick step at all, and a stick phase (which would lower J_t by at most mu times the
/// normal impulse it lasted) contributes nothing. Each step then applies exactly
/// `F_t = mu |F_n + D_n|`, and J_t - mu J_n is round-off: with alpha = 0 the update is
/// `v += (F/m) dT`, each rounding at most eps (|v| + |a| dT) per component; over the N_c steps of
/// the run the velocity changes carry `4 N_c eps (|v_0| + a_max dT)` (both components, both
/// sides of the identity, times 1 + mu).
#[test]
fn oblique_impact_in_gross_sliding_transfers_mu_times_the_normal_impulse() {
    let mu_deg: f64 = 20.0;
    let mu = mu_deg.to_radians().tan();
    for model in mass_models() {
        let mut material = Material::table_4_1();
        material.kn = KN;
        material.kt = KN;
        material.beta = 1e-4;
        material.alpha = 0.0;
        material.friction_angle_deg = mu_deg;
        material.mass_model = model;
        let m = model.mass(RADIUS, DENSITY);
        let inertia = model.inertia(RADIUS, m);
        let kap = kappa(model);
        let wn = (KN / m).sqrt();
        let dt = 0.01 / wn;
        let v0 = Vec2::new(0.5, -0.1);
        // Onset condition derived above, checked on the numbers used.
        let vt_min = v0.x - 2.0 * mu * v0.y.abs() * (1.0 + 1.0 / kap);
        let zeta = material.beta * wn / 2.0;
        assert!(
            material.kt * vt_min * (dt + material.beta)
                > mu * KN * v0.y.abs() * (dt + material.beta * wn * dt * (1.0 + 2.0 * zeta))
        );
        let mut particles = Particles::new();
        particles.push(
            Vec2::new(0.0, RADIUS + 0.5 * v0.y.abs() * dt),
            v0,
            0.0,
            RADIUS,
            DENSITY,
            model,
        );
        let setup = Setup {
            particles,
            walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap()],
            material,
            gravity: Vec2::zeros(),
            dt,
            options: SchemeOptions::default(),
        };
        let mut sim = Simulation::builder(setup)
            .law(Coulomb)
            .ledger(Ledger::default())
            .build();
        let (mut touched, mut steps, mut a_max) = (false, 0usize, 0.0_f64);
        loop {
            let v_before = sim.particles().vel[0];
            sim.step().unwrap();
            steps += 1;
            a_max = a_max.max((sim.particles().vel[0] - v_before).norm() / dt);
            let in_contact = sim.wall_contact_list().count() == 1;
            touched |= in_contact;
            if touched && !in_contact {
                break;
            }
            assert!(steps < 100_000, "the impact must end");
        }
        let p = sim.particles();
        let (v1, w1) = (p.vel[0], p.omega[0]);
        let j_n = m * (v1.y - v0.y);
        let j_t = m * (v0.x - v1.x);
        let round = 4.0 * steps as f64 * EPS * (v0.norm() + a_max * dt);
        let tol_j = m * round * (1.0 + mu);
        let err_j = (j_t - mu * j_n).abs();
        let err_w = (w1 * inertia + j_t * RADIUS).abs();
        let tol_w = RADIUS * tol_j;
        let slip = v1.x + w1 * RADIUS;
        let slip_rigid = v0.x - mu * j_n * (1.0 + 1.0 / kap) / m;
        println!(
            "{}: J_n {j_n:.4e} J_t {j_t:.4e}, |J_t - mu J_n| {err_j:.2e} (tol {tol_j:.2e}), \
             spin err {err_w:.2e} (tol {tol_w:.2e}), slip {slip:.4} vs rigid {slip_rigid:.4}",
            model.name()
        );
        assert!(j_n > 0.0 && j_t > 0.0);
        assert!(err_j <= tol_j, "{}: {err_j} > {tol_j}", model.name());
        assert!(w1 < 0.0, "the friction torque must spin the disk clockwise");
        assert!(err_w <= tol_w, "{}: {err_w} > {tol_w}", model.name());
        assert!(slip > 0.0, "gross sliding must hold to the end");
        assert!(
            (slip - slip_rigid).abs() <= round * (2.0 + 2.0 / kap),
            "{}: slip {slip} vs {slip_rigid}",
            model.name()
        );
        assert!(sim.ledger().dissipated_friction > 0.0);
    }
}
