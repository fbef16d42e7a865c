//! Shared proptest strategies and scene builders for the scientific regression tests.
//!
//! A scene is 2-6 polydisperse disks (radii 3-7 mm), each new disk placed against an earlier one
//! at a random angle with a random overlap (up to 4 % of the smaller radius) or gap, pushed
//! outward along that direction until it overlaps no other disk by more than 4 %; random
//! velocities (up to `speed`) and spins (up to speed / r); optionally one or two walls (a tilted
//! floor and a tilted left wall) touching or nearly touching the outermost disk.
#![allow(dead_code)]

use dem_kernel::{AllPairs, EnergyLedger};
use dem_kernel::{
    Coulomb, Frictionless, MassModel, Material, NoExternal, Particles, SchemeOptions, Setup,
    Simulation, TangentialLaw, Vec2, Wall,
};
use proptest::prelude::*;

pub const DENSITY: f64 = 2560.0;
pub const EPS: f64 = f64::EPSILON;

/// Which tangential law a scene runs with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    Frictionless,
    Coulomb,
}

/// What the generated scenes may contain.
#[derive(Clone, Copy, Debug)]
pub struct SceneSpec {
    /// Allow up to two walls.
    pub walls: bool,
    /// Gravity (0, -9.81) instead of none.
    pub gravity: bool,
    /// Coulomb friction (random angle 10-40 deg) instead of frictionless contacts.
    pub friction: bool,
    /// K_t = K_n (otherwise K_t/K_n random in [0.1, 1]).
    pub equal_stiffness: bool,
    /// Contact damping beta drawn in [0, max_beta] (s), zero in a third of the scenes.
    pub max_beta: f64,
    /// Global damping alpha drawn in [0, max_alpha] (1/s), zero in a third of the scenes.
    pub max_alpha: f64,
    /// Largest initial speed, m/s.
    pub speed: f64,
    /// Centre of the first disk.
    pub origin: Vec2,
    /// Chance that a new disk overlaps the one it is placed against (by 1-4 % of the smaller
    /// radius); otherwise it is placed at a gap.
    pub overlap_chance: f64,
    /// Gaps between non-overlapping neighbours, as fractions of the sum of radii: at least
    /// `min_gap` (0 allows any gap: contacts start during the run), at most `max_gap`.
    pub min_gap: f64,
    pub max_gap: f64,
}

impl SceneSpec {
    pub fn closed() -> Self {
        SceneSpec {
            walls: false,
            gravity: false,
            friction: true,
            equal_stiffness: false,
            max_beta: 2e-4,
            max_alpha: 0.0,
            speed: 0.05,
            origin: Vec2::zeros(),
            overlap_chance: 0.5,
            min_gap: 0.0,
            max_gap: 0.1,
        }
    }
}

/// A generated scene with its law.
#[derive(Clone, Debug)]
pub struct Scene {
    pub setup: Setup,
    pub law: Law,
}

/// Raw random numbers of one disk: radius factor, which earlier disk to touch (fraction,
/// squared so that disk 0 collects neighbours), angle, overlap-or-gap choice and amount,
/// velocity (2) and spin factor.
type DiskDraw = (f64, f64, f64, (f64, f64), f64, f64, f64);

fn disk_draw() -> impl Strategy<Value = DiskDraw> {
    (
        0.6f64..1.4,
        0.0f64..1.0,
        0.0f64..std::f64::consts::TAU,
        (0.0f64..1.0, 0.0f64..1.0),
        -1.0f64..1.0,
        -1.0f64..1.0,
        -1.0f64..1.0,
    )
}

/// Material draws: K_t/K_n, friction angle, beta fraction, alpha fraction, disk mass model.
type MaterialDraw = (f64, f64, f64, f64, bool);

fn material_draw() -> impl Strategy<Value = MaterialDraw> {
    (
        0.1f64..1.0,
        10.0f64..40.0,
        0.0f64..1.0,
        0.0f64..1.0,
        any::<bool>(),
    )
}

/// Wall draws: how many (0-2), tilt angles, offset fractions (negative: overlap).
type WallDraw = (usize, f64, f64, f64, f64);

fn wall_draw() -> impl Strategy<Value = WallDraw> {
    (
        0usize..3,
        -0.3f64..0.3,
        -0.3f64..0.3,
        -0.03f64..0.05,
        -0.03f64..0.05,
    )
}

/// Random scenes following `spec`.
pub fn scene(spec: SceneSpec) -> impl Strategy<Value = Scene> {
    (
        prop::collection::vec(disk_draw(), 2..=6),
        material_draw(),
        wall_draw(),
    )
        .prop_map(move |(disks, mat, walls)| build(&spec, &disks, mat, walls))
}

fn build(spec: &SceneSpec, disks: &[DiskDraw], mat: MaterialDraw, walls: WallDraw) -> Scene {
    const R0: f64 = 0.005;
    let (kt_ratio, phi, beta_f, alpha_f, disk_model) = mat;
    let model = if disk_model {
        MassModel::Disk { thickness: 0.01 }
    } else {
        MassModel::Sphere
    };
    let mut material = Material::table_4_1();
    material.kt = if spec.equal_stiffness {
        material.kn
    } else {
        kt_ratio * material.kn
    };
    material.friction_angle_deg = if spec.friction { phi } else { 0.0 };
    // A third of the scenes have no contact damping, a third no global damping.
    let third = |u: f64| {
        if u < 1.0 / 3.0 {
            0.0
        } else {
            1.5 * (u - 1.0 / 3.0)
        }
    };
    material.beta = third(beta_f) * spec.max_beta;
    material.alpha = third(alpha_f) * spec.max_alpha;
    material.mass_model = model;

    let mut pos: Vec<Vec2> = Vec::new();
    let mut rad: Vec<f64> = Vec::new();
    let mut particles = Particles::new();
    for (k, &(rf, which, angle, (choice, amount), vx, vy, w)) in disks.iter().enumerate() {
        let r = rf * R0;
        let p = if k == 0 {
            spec.origin
        } else {
            let j = ((which * which * k as f64) as usize).min(k - 1);
            let dir = Vec2::new(angle.cos(), angle.sin());
            // Overlap 1-4 % of the smaller radius, or a gap (fraction of the sum of radii).
            let mut dist = if choice < spec.overlap_chance {
                rad[j] + r - (0.01 + 0.03 * amount) * rad[j].min(r)
            } else {
                (rad[j] + r) * (1.0 + spec.min_gap + (spec.max_gap - spec.min_gap) * amount)
            };
            // Push outward until no other disk overlaps by more than 4 % of the smaller radius
            // and, with min_gap, no near-contact (a gap below min_gap or overlap below 1 %).
            loop {
                let c = pos[j] + dir * dist;
                let ok = pos.iter().zip(&rad).enumerate().all(|(l, (q, &rl))| {
                    let sep = (c - q).norm() - (rl + r);
                    let small = rl.min(r);
                    if l == j {
                        return sep >= -0.041 * small;
                    }
                    if spec.min_gap > 0.0 {
                        sep >= spec.min_gap * small
                            || (sep <= -0.01 * small && sep >= -0.04 * small)
                    } else {
                        sep >= -0.04 * small
                    }
                });
                if ok {
                    break c;
                }
                dist += 0.05 * (rad[j] + r);
            }
        };
        pos.push(p);
        rad.push(r);
        particles.push(
            p,
            Vec2::new(vx, vy) * spec.speed,
            w * spec.speed / r,
            r,
            DENSITY,
            model,
        );
    }

    let mut wall_list = Vec::new();
    if spec.walls {
        let (count, tilt_floor, tilt_left, off_floor, off_left) = walls;
        for (w, (tilt, off)) in [(tilt_floor, off_floor), (tilt_left, off_left)]
            .into_iter()
            .enumerate()
            .take(count)
        {
            let normal = if w == 0 {
                Vec2::new(-tilt.sin(), tilt.cos())
            } else {
                Vec2::new(tilt.cos(), tilt.sin())
            };
            // The wall surface sits at the support point of the outermost disk, shifted by a
            // fraction of the smallest radius (negative: that disk overlaps it).
            let rmin = rad.iter().cloned().fold(f64::INFINITY, f64::min);
            let mut off = off;
            if spec.min_gap > 0.0 {
                // Either a clear overlap (1-3 %) or a gap of at least min_gap.
                off = if off <= 0.0 {
                    -(0.01 + off.abs().min(0.02))
                } else {
                    spec.min_gap + off
                };
            }
            let support = pos
                .iter()
                .zip(&rad)
                .map(|(p, r)| p.dot(&normal) - r)
                .fold(f64::INFINITY, f64::min);
            let level = support - off * rmin;
            // A point on the surface near the scene (keeps coordinates at the scene's scale).
            let point = spec.origin + normal * (level - spec.origin.dot(&normal));
            wall_list.push(Wall::new(point, normal).unwrap());
        }
    }

    let law = if spec.friction {
        Law::Coulomb
    } else {
        Law::Frictionless
    };
    let dt = stable_dt(&particles, &material);
    Scene {
        setup: Setup {
            particles,
            walls: wall_list,
            material,
            gravity: if spec.gravity {
                Vec2::new(0.0, -9.81)
            } else {
                Vec2::zeros()
            },
            dt,
            options: SchemeOptions::default(),
        },
        law,
    }
}

/// Time step with omega_max dT = 0.05, omega_max^2 = 7 max(K_n, K_t)/m_min bounding every
/// contact mode: a pair's normal mode has `K_n (1/m_i + 1/m_j) <= 2 K_n/m_min`, its tangential
/// mode `K_t (1/m_i + 1/m_j + r_i^2/I_i + r_j^2/I_j) <= K_t (2 + 2 * 2.5)/m_min`.
pub fn stable_dt(p: &Particles, m: &Material) -> f64 {
    let m_min = p.mass.iter().cloned().fold(f64::INFINITY, f64::min);
    0.05 / (7.0 * m.kn.max(m.kt) / m_min).sqrt()
}

/// State after each step.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub pos: Vec<Vec2>,
    pub vel: Vec<Vec2>,
    pub omega: Vec<f64>,
    pub theta: Vec<f64>,
    /// Number of disk-disk and disk-wall contacts after the step.
    pub contacts: usize,
    /// Largest number of disk-disk contacts of one particle in the step.
    pub max_pair_contacts: usize,
    /// Per particle, an upper bound on the sum of |applied contact force| over its contacts in
    /// the step: `|F_n| + |F_t|` of each spring history (the applied springs are these or less:
    /// the Coulomb cap and the no-tension clamp only reduce them) plus the dashpots
    /// `(c_n + c_t) (|v_i| + |v_j| + |omega_i| r_i + |omega_j| r_j)` with the larger of the
    /// half-step velocities around the step.
    pub force_sum: Vec<f64>,
}

pub fn frame<T: TangentialLaw, L: EnergyLedger>(
    sim: &Simulation<AllPairs, T, NoExternal, L>,
    prev_vel: &[Vec2],
    prev_omega: &[f64],
) -> Frame {
    let p = sim.particles();
    let mat = sim.material();
    let c = mat.beta * (mat.kn + mat.kt);
    let speed = |i: usize| {
        p.vel[i].norm().max(prev_vel[i].norm())
            + p.omega[i].abs().max(prev_omega[i].abs()) * p.radius[i]
    };
    let mut per = vec![0usize; p.len()];
    let mut force_sum = vec![0.0; p.len()];
    let mut contacts = 0;
    for (i, j, h) in sim.pair_contacts() {
        per[i] += 1;
        per[j] += 1;
        contacts += 1;
        let f = h.f_n.abs() + h.f_t.abs() + c * (speed(i) + speed(j));
        force_sum[i] += f;
        force_sum[j] += f;
    }
    for (_, i, h) in sim.wall_contact_list() {
        contacts += 1;
        force_sum[i] += h.f_n.abs() + h.f_t.abs() + c * speed(i);
    }
    Frame {
        pos: p.pos.clone(),
        vel: p.vel.clone(),
        omega: p.omega.clone(),
        theta: p.theta.clone(),
        contacts,
        max_pair_contacts: per.into_iter().max().unwrap_or(0),
        force_sum,
    }
}

fn run_law<T: TangentialLaw>(setup: Setup, law: T, steps: usize) -> Vec<Frame> {
    let mut sim = Simulation::builder(setup)
        .detector(AllPairs)
        .law(law)
        .build();
    let (v0, w0) = (sim.particles().vel.clone(), sim.particles().omega.clone());
    let mut out = vec![frame(&sim, &v0, &w0)];
    for _ in 0..steps {
        let (v, w) = (sim.particles().vel.clone(), sim.particles().omega.clone());
        sim.step().expect("generated scenes stay stable");
        out.push(frame(&sim, &v, &w));
    }
    out
}

/// The trajectory of `steps` steps (frame 0 is the initial state).
pub fn trajectory(setup: &Setup, law: Law, steps: usize) -> Vec<Frame> {
    match law {
        Law::Frictionless => run_law(setup.clone(), Frictionless, steps),
        Law::Coulomb => run_law(setup.clone(), Coulomb, steps),
    }
}

/// Largest distance between corresponding positions of two trajectories after mapping the
/// second back with `map`.
pub fn max_position_gap(a: &[Frame], b: &[Frame], map: impl Fn(Vec2) -> Vec2) -> f64 {
    let mut worst: f64 = 0.0;
    for (fa, fb) in a.iter().zip(b) {
        for (pa, pb) in fa.pos.iter().zip(&fb.pos) {
            worst = worst.max((pa - map(*pb)).norm());
        }
    }
    worst
}

/// SplitMix64 for deterministic perturbation directions.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn signed(&mut self) -> f64 {
        2.0 * ((self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)) - 1.0
    }
}

/// Measured amplification of a small perturbation of the initial positions: every coordinate
/// moved by up to `eta` (uniform random, two independent directions), the largest position
/// difference over the run divided by the largest initial one. The linearised dynamics carries
/// any small perturbation, round-off included, with this gain; two directions guard against a
/// lucky one.
pub fn growth_factor(setup: &Setup, law: Law, steps: usize, base: &[Frame]) -> f64 {
    let r_min = setup
        .particles
        .radius
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    // Small enough to stay linear (overlaps are ~1e-4 m), large against round-off (~1e-17 m).
    let eta = 1e-9 * r_min;
    let mut g: f64 = 1.0;
    for seed in [1u64, 2] {
        let mut rng = Rng(seed);
        let mut s = setup.clone();
        let mut size: f64 = 0.0;
        for p in &mut s.particles.pos {
            let d = Vec2::new(rng.signed(), rng.signed()) * eta;
            size = size.max(d.norm());
            *p += d;
        }
        let t = trajectory(&s, law, steps);
        g = g.max(max_position_gap(base, &t, |x| x) / size);
    }
    g
}

/// Largest |position| over a trajectory.
pub fn max_abs_position(t: &[Frame]) -> f64 {
    t.iter()
        .flat_map(|f| f.pos.iter().map(|p| p.norm()))
        .fold(0.0, f64::max)
}

/// Largest |velocity| over a trajectory.
pub fn max_speed(t: &[Frame]) -> f64 {
    t.iter()
        .flat_map(|f| f.vel.iter().map(|v| v.norm()))
        .fold(0.0, f64::max)
}

/// Largest |acceleration| |V^{n+1/2} - V^{n-1/2}|/dT over a trajectory.
pub fn max_accel(t: &[Frame], dt: f64) -> f64 {
    t.windows(2)
        .flat_map(|w| {
            w[0].vel
                .iter()
                .zip(&w[1].vel)
                .map(|(a, b)| (b - a).norm() / dt)
        })
        .fold(0.0, f64::max)
}
