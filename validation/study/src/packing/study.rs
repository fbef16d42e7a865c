//! The twelve packings of thesis section 4.1: ten heaps of 170-350 disks with settled slopes
//! from 7.6 to 16.5 degrees (Fig. 4-3), and two more from the specimen of the 350-disk heap
//! (j), flattened by the horizontal body-force procedure to about 12.9 and 8.7 degrees
//! (Fig. 4-4). Packings are made in parallel (rayon); each is computed sequentially from its
//! seed, so the results do not depend on the thread count.
//!
//! With [`Options::disk_mass`], only the identical-particle packings of the `disk-mass`
//! ablation: packing (j)'s specimen and its two body-force packings settled anew with disk
//! mass, at the thickness that keeps (j)'s weight ([`disk_mass_heap`]), named with
//! [`DISK_SUFFIX`].

use dem_kernel::{Material, NoExternal, Particles, SchemeOptions, Setup, Vec2};
use rayon::prelude::*;

use super::design::{self, Target, BOX_WIDTH, SLOPE_RETENTION, SLOPE_TOLERANCE_DEG};
use super::generate::Specimen;
use dem_scene::packing::file;
use dem_scene::packing::measure::{self, GeometricContacts, Line, Region, VoidRatio};
use dem_scene::packing::state::{box_walls, particles_at_rest, settling_sim, PackingState};
use dem_scene::run;
use dem_scene::run_loop;
use dem_scene::scene::Scene;
use dem_scene::settle::body_force::HorizontalBodyForce;
use dem_scene::settle::{residual, Criterion, SettleError, Settled};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Gravity, m/s^2.
pub const GRAVITY: Vec2 = Vec2::new(0.0, -9.81);
/// Earliest rest check of a heap, s.
const HEAP_T_MIN: f64 = 0.5;
/// Latest time a packing may take to settle, s.
const T_MAX: f64 = 15.0;
/// The body-force packings are checked from the thesis's 4 s on.
const BODY_FORCE_T_MIN: f64 = 4.0;
/// Interval of the recorded frames of packing (j) (Fig. 4-2, VTK), s.
pub const FRAME_EVERY: f64 = 0.1;
/// Grid of the void-ratio quadrature, m (r_min / 100).
const VOID_DX: f64 = 5e-5;

/// What to make.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Base seed; packing k uses `seed + k`.
    pub seed: u64,
    /// The stiff material of [`design::material`] instead of Table 4-1.
    pub stiff: bool,
    /// Only packings (a) and (j), one try each, no stability probe.
    pub quick: bool,
    /// Only packing (j) and its body-force packings, with disk mass (no stability probe).
    pub disk_mass: bool,
}

/// Suffix of the names of the disk-mass packings ([`Options::disk_mass`]).
pub const DISK_SUFFIX: &str = "_disk";

/// The directory of the disk-mass packings beside the packing directory `dir`: `<dir>-disk`
/// (`packings-disk/` beside `packings/`), so that remaking either set leaves the other alone.
pub fn disk_dir(dir: &Path) -> PathBuf {
    let mut name = dir.file_name().unwrap_or_default().to_os_string();
    name.push("-disk");
    dir.with_file_name(name)
}

/// The directory of the other specimen sets beside the packing directory `dir`:
/// `<dir>-specimens` (`packings-specimens/`), one directory `seed<s>/` per set.
pub fn specimens_dir(dir: &Path) -> PathBuf {
    let mut name = dir.file_name().unwrap_or_default().to_os_string();
    name.push("-specimens");
    dir.with_file_name(name)
}

/// The file of packing `name` under the packing directory `dir`: a disk-mass packing's in
/// [`disk_dir`], one of another specimen set (`seed<s>/<packing>`, the run spec's
/// `packing_key`) under [`specimens_dir`], every other one's in `dir`.
pub fn packing_file(dir: &Path, name: &str) -> PathBuf {
    let home = if name.contains('/') {
        specimens_dir(dir)
    } else if name.ends_with(DISK_SUFFIX) {
        disk_dir(dir)
    } else {
        dir.to_path_buf()
    };
    home.join(format!("{name}.toml"))
}

/// The measurements of a settled packing.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Particle count.
    pub count: usize,
    /// Surface particles (thesis 5.2.2 linear rule).
    pub surface: Vec<usize>,
    /// Regression line of the surface-particle centres.
    pub line: Line,
    /// Coordination number, disk-disk contacts only (2C/N).
    pub coordination: f64,
    /// Coordination number with wall contacts ((2C + C_w)/N).
    pub coordination_walls: f64,
    /// Void ratio of the region under the heap's outline.
    pub void: VoidRatio,
    /// Largest overlap over the smaller radius, all contacts.
    pub overlap_max: f64,
    /// Mean overlap over the smaller radius, all contacts.
    pub overlap_mean: f64,
    /// Largest overlap over the radius of the floor contacts.
    pub floor_overlap_max: f64,
    /// Mean overlap over the radius of the floor contacts.
    pub floor_overlap_mean: f64,
    /// Height of the packing (highest disk top), m.
    pub height: f64,
    /// Size distribution: (diameter m, percent finer by mass).
    pub sizes: Vec<(f64, f64)>,
}

impl Measured {
    /// Measures a state (positions, radii, masses, walls).
    pub fn of(p: &Particles, walls: &[dem_kernel::Wall]) -> Result<Self, String> {
        let surface = measure::surface_particles(&p.pos, BOX_WIDTH)
            .ok_or("no particle in a side strip of the surface rule")?;
        let pts: Vec<Vec2> = surface.iter().map(|&i| p.pos[i]).collect();
        let line = measure::regression(&pts).ok_or("surface regression is degenerate")?;
        let contacts = GeometricContacts::find(&p.pos, &p.radius, walls);
        let n = p.len();
        let (overlap_max, overlap_mean) =
            measure::max_and_mean(&contacts.overlap_fractions(&p.radius));
        let floor: Vec<f64> = contacts
            .walls
            .iter()
            .filter(|c| c.0 == 0)
            .map(|&(_, i, d)| d / p.radius[i])
            .collect();
        let (floor_overlap_max, floor_overlap_mean) = measure::max_and_mean(&floor);
        let region = Region::UnderEnvelope {
            x0: 0.0,
            x1: BOX_WIDTH,
        };
        Ok(Measured {
            count: n,
            line,
            coordination: contacts.coordination(n),
            coordination_walls: contacts.coordination_with_walls(n),
            void: measure::void_ratio(&p.pos, &p.radius, region, VOID_DX),
            overlap_max,
            overlap_mean,
            floor_overlap_max,
            floor_overlap_mean,
            height: (0..n).map(|i| p.pos[i].y + p.radius[i]).fold(0.0, f64::max),
            sizes: measure::size_distribution(&p.radius, &p.mass),
            surface,
        })
    }
}

/// One frame of a recorded settling run.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Time, s.
    pub t: f64,
    /// Positions, m.
    pub pos: Vec<Vec2>,
    /// Half-step velocities, m/s.
    pub vel: Vec<Vec2>,
}

/// A finished packing.
#[derive(Clone, Debug, PartialEq)]
pub struct Packing {
    /// File stem, e.g. `packing_a` or `packing_j_bf025`.
    pub name: String,
    /// Panel label, e.g. `(a)` or `(j) 0.25 m g`.
    pub label: String,
    /// Target slope, degrees.
    pub target_slope_deg: f64,
    /// The specimen it settled from.
    pub specimen: Specimen,
    /// Generation-and-settling tries of a heap, or settling runs of the body-force search.
    pub tries: usize,
    /// Every try, in order (the kept one is the closest to the target).
    pub trials: Vec<Trial>,
    /// The body force, for the packings of Fig. 4-4.
    pub body_force: Option<HorizontalBodyForce>,
    /// The settling run.
    pub settled: Settled,
    /// The settled state.
    pub state: PackingState,
    /// Its measurements.
    pub measured: Measured,
}

/// One try of a heap (`param` = kappa) or one run of the body-force search (`param` = the
/// peak force over the weight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trial {
    /// kappa, or the peak fraction of the weight.
    pub param: f64,
    /// Seed of the specimen.
    pub seed: u64,
    /// Settled slope, degrees.
    pub slope_deg: f64,
}

/// The measured stability limit of the settling step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityProbe {
    /// Largest dt found stable, s.
    pub stable: f64,
    /// Smallest dt found unstable, s.
    pub unstable: f64,
    /// Length of each trial, s.
    pub trial: f64,
    /// Particles of the trial specimen.
    pub particles: usize,
}

/// Everything the packings page shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// Options used.
    pub options: Options,
    /// Material used.
    pub material: Material,
    /// Time step used, s.
    pub dt: f64,
    /// The packings, heaps first (a..j), then the body-force ones.
    pub packings: Vec<Packing>,
    /// Frames of packing (j)'s settling every [`FRAME_EVERY`].
    pub frames: Vec<Frame>,
    /// Particle radii of those frames.
    pub frame_radius: Vec<f64>,
    /// The stability probe (not in quick mode).
    pub stability: Option<StabilityProbe>,
}

/// A failed study: which packing and why.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyError(pub String);

impl std::fmt::Display for StudyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StudyError {}

/// The two body-force packings of thesis 4.1: (line slope, intercept m, peak fraction of the
/// weight, target slope degrees).
pub const BODY_FORCES: [(f64, f64, f64, f64); 2] =
    [(-0.24, 0.12, 0.25, 12.9), (-0.28, 0.14, 0.57, 8.7)];

fn setup(specimen: &Specimen, material: Material, dt: f64) -> Setup {
    Setup {
        particles: particles_at_rest(specimen.disks.iter().map(|d| (d.centre, d.r)), &material),
        walls: box_walls(BOX_WIDTH),
        material,
        gravity: GRAVITY,
        dt,
        options: SchemeOptions::default(),
    }
}

/// The scene of one settling run: the specimen's disks at rest in the box of width `width`
/// ([`BOX_WIDTH`] for the packings), `[settle]` with `criterion` (`time.t_end` its `t_max`),
/// frames every [`FRAME_EVERY`], and the body force if there is one. `dem run` of it settles
/// the packing as [`settle_specimen`] does.
pub fn settling_scene(
    (specimen, width): (&Specimen, f64),
    material: &Material,
    dt: f64,
    body_force: Option<&HorizontalBodyForce>,
    criterion: &Criterion,
) -> String {
    let num = file::num;
    let time = format!(
        "dt = {}\nt_end = {}\noutput_every = {}",
        num(dt),
        num(criterion.t_max),
        num(FRAME_EVERY)
    );
    let mut tables = format!(
        "\n[settle]\ncheck_every = {}\nforce_ratio = {}\nmax_speed = {}\nt_min = {}\n",
        num(criterion.check_every),
        num(criterion.force_ratio),
        num(criterion.max_speed),
        num(criterion.t_min)
    );
    if let Some(f) = body_force {
        let _ = write!(
            tables,
            "\n[body_force]\nline_slope = {}\nline_intercept = {}\npeak = {}\nramp = {}\n",
            num(f.slope),
            num(f.intercept),
            num(f.peak),
            num(f.ramp)
        );
    }
    let disks: Vec<_> = specimen.disks.iter().map(|d| (d.centre, d.r)).collect();
    file::scene_at_rest(
        &disks,
        &box_walls(width),
        (material, GRAVITY),
        (&time, &tables),
        "A settling run of the packings of thesis 4.1 (`dem slopes --packings-only`): \
         `dem run` of this file settles it and writes the packing file.",
    )
}

/// Settles a specimen (optionally under a body force) by running its [`settling_scene`],
/// keeping the frames every [`FRAME_EVERY`] if asked (time-synchronous velocities).
fn settle_specimen(
    specimen: &Specimen,
    material: Material,
    dt: f64,
    body_force: Option<&HorizontalBodyForce>,
    criterion: &Criterion,
    mut frames: Option<&mut Vec<Frame>>,
) -> Result<(Settled, PackingState), String> {
    let text = settling_scene((specimen, BOX_WIDTH), &material, dt, body_force, criterion);
    let scene = Scene::from_toml_str(&text).map_err(|e| format!("settling scene: {e}"))?;
    let every = scene.output_steps();
    let outcome = run::run(&scene, |f| {
        if let Some(out) = frames.as_deref_mut() {
            // The frame at the settled time is not on the FRAME_EVERY grid.
            if f.step.is_multiple_of(every) {
                out.push(Frame {
                    t: f.t,
                    pos: f.pos.clone(),
                    vel: f.vel.clone(),
                });
            }
        }
        Ok::<_, std::convert::Infallible>(())
    })
    .unwrap_or_else(|never| match never {});
    let settling = outcome.settling.expect("a [settle] scene");
    if let Some(failure) = outcome.failure {
        return Err(SettleError::Unstable(failure).to_string());
    }
    match settling.settled {
        Some((k, state)) => Ok((
            Settled {
                t: dem_kernel::StepClock::at(k, dt).t,
                history: settling.history,
            },
            *state,
        )),
        None => {
            let last = *settling.history.last().expect("checks up to t_end");
            Err(SettleError::NotSettled(last).to_string())
        }
    }
}

/// Makes one heap: generate, settle, measure; while the settled slope misses the target
/// (not in quick mode), again with `kappa` re-estimated from all tries ([`next_kappa`], up to
/// [`design::KAPPA_ROUNDS`] rounds), then with other seeds (up to [`design::SEED_RETRIES`]).
/// A corrected design whose generation cannot reach the count is skipped (on to the next
/// seed). The try closest to the target is kept. Each heap's tries are sequential, so the result does
/// not depend on the thread count.
fn heap(
    target: &Target,
    seed: u64,
    material: Material,
    dt: f64,
    quick: bool,
    frames: Option<&mut Vec<Frame>>,
) -> Result<Packing, String> {
    let mut kappa = SLOPE_RETENTION;
    let (rounds, retries) = if quick {
        (0, 0)
    } else {
        (design::KAPPA_ROUNDS, design::SEED_RETRIES)
    };
    let criterion = Criterion::packing(HEAP_T_MIN, T_MAX);
    let mut trials: Vec<Trial> = Vec::new();
    let mut best: Option<(Packing, Option<Vec<Frame>>)> = None;
    let (mut round, mut retry) = (0, 0);
    loop {
        let try_seed = seed + retry as u64 * design::SEED_STRIDE;
        let specimen = match design::heap_specimen(target, kappa, try_seed) {
            Ok(s) => s,
            Err(e) if trials.is_empty() => return Err(e.to_string()),
            // A corrected design that cannot reach the count: on to the next seed.
            Err(_) if retry < retries => {
                round = rounds;
                retry += 1;
                continue;
            }
            Err(_) => break,
        };
        let mut f = Vec::new();
        let (settled, state) = settle_specimen(
            &specimen,
            material,
            dt,
            None,
            &criterion,
            frames.is_some().then_some(&mut f),
        )?;
        let measured = Measured::of(&state.particles, &state.walls)?;
        let got = measured.line.angle_deg();
        trials.push(Trial {
            param: kappa,
            seed: try_seed,
            slope_deg: got,
        });
        let miss = (got - target.slope_deg).abs();
        let packing = Packing {
            name: format!("packing_{}", target.label),
            label: format!("({})", target.label),
            target_slope_deg: target.slope_deg,
            specimen,
            tries: trials.len(),
            trials: Vec::new(),
            body_force: None,
            settled,
            state,
            measured,
        };
        let better = best
            .as_ref()
            .is_none_or(|(b, _)| miss < (b.measured.line.angle_deg() - target.slope_deg).abs());
        if better {
            best = Some((packing, frames.is_some().then_some(f)));
        }
        if miss <= SLOPE_TOLERANCE_DEG || got <= 0.0 {
            break;
        }
        if round < rounds {
            kappa = next_kappa(&trials, target.slope_deg).clamp(0.2, 1.5);
            round += 1;
        } else if retry < retries {
            retry += 1;
        } else {
            break;
        }
    }
    let (mut packing, f) = best.expect("at least one try");
    packing.tries = trials.len();
    packing.trials = trials;
    if let (Some(out), Some(f)) = (frames, f) {
        *out = f;
    }
    Ok(packing)
}

/// Packing (j) with disk mass ([`Options::disk_mass`]): the study's heap (j) made again (its
/// search with sphere mass, so the very specimen of `packings/packing_j.toml`), then that
/// specimen settled once with the mass of disks of the thickness that keeps its total weight
/// ([`design::equal_weight_thickness`]), so that mass is all that differs.
fn disk_mass_heap(
    target: &Target,
    seed: u64,
    dt: f64,
    frames: Option<&mut Vec<Frame>>,
) -> Result<Packing, String> {
    let table = design::material(false);
    let sphere = heap(target, seed, table, dt, false, None)?;
    let thickness = design::equal_weight_thickness(sphere.specimen.disks.iter().map(|d| d.r));
    let material = Material {
        mass_model: dem_kernel::MassModel::Disk { thickness },
        ..table
    };
    let criterion = Criterion::packing(HEAP_T_MIN, T_MAX);
    let (settled, state) =
        settle_specimen(&sphere.specimen, material, dt, None, &criterion, frames)?;
    let measured = Measured::of(&state.particles, &state.walls)?;
    let kept = *sphere
        .trials
        .iter()
        .find(|t| t.slope_deg == sphere.measured.line.angle_deg())
        .expect("the kept try is one of the tries");
    Ok(Packing {
        tries: 1,
        trials: vec![Trial {
            slope_deg: measured.line.angle_deg(),
            ..kept
        }],
        settled,
        state,
        measured,
        ..sphere
    })
}

/// The next kappa of a heap from its tries (kappa, settled slope), in terms of the generated
/// tangent `g = tan(target) / kappa`: once tries lie on both sides of the target, the secant
/// (regula falsi) on `tan(settled)` against `g` between the closest try above and the closest
/// below, kept within the middle 80 % of that bracket; before that, the least-squares ratio of
/// `tan(settled)` to `g` over all tries (a secant through the origin, which averages the noise
/// of the few surface particles instead of chasing it).
fn next_kappa(trials: &[Trial], target_deg: f64) -> f64 {
    let t = target_deg.to_radians().tan();
    let pts: Vec<(f64, f64)> = trials
        .iter()
        .map(|tr| (t / tr.param, tr.slope_deg.to_radians().tan()))
        .collect();
    let above = pts
        .iter()
        .filter(|p| p.1 > t)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let below = pts
        .iter()
        .filter(|p| p.1 <= t)
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let (Some(&(g1, s1)), Some(&(g2, s2))) = (above, below) {
        let g = g1 + (t - s1) * (g2 - g1) / (s2 - s1);
        let (lo, hi) = (g1.min(g2), g1.max(g2));
        let w = hi - lo;
        return t / g.clamp(lo + 0.1 * w, hi - 0.1 * w);
    }
    let (mut sg, mut gg) = (0.0, 0.0);
    for &(g, s) in &pts {
        sg += s * g;
        gg += g * g;
    }
    sg / gg
}

/// Settles packing (j)'s specimen under one of [`BODY_FORCES`], searching the peak force
/// (thesis procedure and line kept) for the target slope: the first run at the thesis's peak,
/// then regula falsi between the latest runs on either side of the target (packing (j)
/// itself, settled with no force, is the zero-force end), each step kept inside the middle
/// 80 % of the bracket, or, before a run overshoots, the secant through the last two
/// undershooting points (at most doubling the peak). Stops within
/// [`design::PEAK_TOLERANCE_DEG`] or after [`design::PEAK_RUNS`] runs; the closest run is kept.
fn body_force_packing(
    j: &Packing,
    k: usize,
    material: Material,
    dt: f64,
) -> Result<Packing, String> {
    let (slope, intercept, thesis_peak, target) = BODY_FORCES[k];
    let criterion = Criterion::packing(BODY_FORCE_T_MIN, T_MAX);
    // (peak, slope): the last point with the slope above the target, and below it.
    let mut above = (0.0, j.measured.line.angle_deg());
    let mut prev_above: Option<(f64, f64)> = None;
    let mut below: Option<(f64, f64)> = None;
    let mut peak = thesis_peak;
    let mut trials: Vec<Trial> = Vec::new();
    let mut best: Option<Packing> = None;
    for _ in 0..design::PEAK_RUNS {
        let force = HorizontalBodyForce {
            slope,
            intercept,
            peak,
            g: GRAVITY.norm(),
            ramp: 1.0,
        };
        let (settled, state) =
            settle_specimen(&j.specimen, material, dt, Some(&force), &criterion, None)?;
        let measured = Measured::of(&state.particles, &state.walls)?;
        let got = measured.line.angle_deg();
        trials.push(Trial {
            param: peak,
            seed: j.trials.last().map_or(0, |t| t.seed),
            slope_deg: got,
        });
        let miss = (got - target).abs();
        let better = best
            .as_ref()
            .is_none_or(|b| miss < (b.measured.line.angle_deg() - target).abs());
        if better {
            best = Some(Packing {
                name: format!("packing_j_bf{:03}", (thesis_peak * 100.0).round() as u32),
                label: format!("(j) + {thesis_peak} m g"),
                target_slope_deg: target,
                specimen: j.specimen.clone(),
                tries: 0,
                trials: Vec::new(),
                body_force: Some(force),
                settled,
                state,
                measured,
            });
        }
        if miss <= design::PEAK_TOLERANCE_DEG {
            break;
        }
        if got > target {
            prev_above = Some(above);
            above = (peak, got);
        } else {
            below = Some((peak, got));
        }
        peak = match below {
            Some(b) => {
                let w = b.0 - above.0;
                let secant = above.0 + w * (above.1 - target) / (above.1 - b.1);
                secant.clamp(above.0 + 0.1 * w, b.0 - 0.1 * w)
            }
            None => {
                let (p0, s0) = prev_above.unwrap_or((0.0, above.1));
                let (p1, s1) = above;
                let next = if s0 > s1 && p1 > p0 {
                    p1 + (p1 - p0) * (s1 - target) / (s0 - s1)
                } else {
                    2.0 * p1
                };
                next.min(2.0 * p1)
            }
        };
    }
    let mut packing = best.expect("at least one run");
    packing.tries = trials.len();
    packing.trials = trials;
    Ok(packing)
}

/// Whether a trial run at `dt` stays stable: no kernel failure and an unbalanced-force ratio
/// below 0.01 after `trial` seconds (a lagged dashpot past its limit does not always blow up:
/// the no-tension clamp bounds it, and it shows as forces flipping sign every step instead).
fn stable_at(specimen: &Specimen, material: Material, dt: f64, trial: f64) -> bool {
    let mut sim = settling_sim(setup(specimen, material, dt), NoExternal);
    let steps = dem_kernel::steps_in(trial, dt);
    run_loop::steps(&mut sim, steps).is_ok() && residual(&sim, GRAVITY).force_ratio < 0.01
}

/// Bisection (on log dt, six halvings) for the largest stable settling step between `dt`
/// (must be stable) and `10 dt`.
pub fn probe_stability(
    specimen: &Specimen,
    material: Material,
    dt: f64,
    trial: f64,
) -> Result<StabilityProbe, String> {
    if !stable_at(specimen, material, dt, trial) {
        return Err(format!("the settling step dt = {dt} s is itself unstable"));
    }
    let (mut lo, mut hi) = (dt, 10.0 * dt);
    if stable_at(specimen, material, hi, trial) {
        lo = hi;
    } else {
        for _ in 0..6 {
            let mid = (lo * hi).sqrt();
            if stable_at(specimen, material, mid, trial) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    Ok(StabilityProbe {
        stable: lo,
        unstable: hi,
        trial,
        particles: specimen.disks.len(),
    })
}

/// The seed of a heap: the base seed plus its panel's place in (a)..(j).
fn heap_seed(base: u64, target: &Target) -> u64 {
    base + (target.label as u64 - b'a' as u64)
}

/// Makes the packings. `progress` is told the name of each finished packing.
pub fn run(options: Options, progress: &(dyn Fn(&str) + Sync)) -> Result<Study, StudyError> {
    let mut material = design::material(options.stiff);
    let dt = if options.stiff {
        design::DT_STIFF
    } else {
        design::DT
    };
    let mut targets = design::ten_targets();
    if options.quick {
        targets = vec![targets[0], targets[9]];
    }
    if options.disk_mass {
        targets = vec![targets[9]];
    }
    let last = targets.len() - 1;
    let mut frames = Vec::new();
    let results: Vec<Result<(Packing, Vec<Frame>), String>> = targets
        .par_iter()
        .enumerate()
        .map(|(k, t)| {
            let mut f = Vec::new();
            let record = (k == last).then_some(&mut f);
            let seed = heap_seed(options.seed, t);
            let p = if options.disk_mass {
                disk_mass_heap(t, seed, dt, record)
            } else {
                heap(t, seed, material, dt, options.quick, record)
            }
            .map_err(|e| format!("packing ({}): {e}", t.label))?;
            progress(&p.name);
            Ok((p, f))
        })
        .collect();
    let mut packings = Vec::new();
    for r in results {
        let (p, f) = r.map_err(StudyError)?;
        if !f.is_empty() {
            frames = f;
        }
        packings.push(p);
    }
    let j = packings.last().expect("packing (j)").clone();
    // The disk-mass heap chose its thickness; the body-force packings settle with it.
    material = j.state.material;
    let body_forces = || -> Vec<Result<Packing, String>> {
        if options.quick {
            return Vec::new();
        }
        (0..BODY_FORCES.len())
            .into_par_iter()
            .map(|k| {
                let p = body_force_packing(&j, k, material, dt)
                    .map_err(|e| format!("packing (j) with body force {k}: {e}"))?;
                progress(&p.name);
                Ok(p)
            })
            .collect()
    };
    let probe = || {
        (!options.quick && !options.disk_mass).then(|| {
            let trial = if options.stiff { 0.3 } else { 1.0 };
            probe_stability(&j.specimen, material, dt, trial)
        })
    };
    let (second, stability) = rayon::join(body_forces, probe);
    for r in second {
        packings.push(r.map_err(StudyError)?);
    }
    let stability = stability.transpose().map_err(StudyError)?;
    if options.disk_mass {
        for p in &mut packings {
            p.name.push_str(DISK_SUFFIX);
            p.label.push_str(" (disk mass)");
        }
    }
    Ok(Study {
        options,
        material,
        dt,
        frame_radius: j.state.particles.radius.clone(),
        packings,
        frames,
        stability,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_mass_packings_lie_beside_the_packing_directory() {
        let dir = Path::new("some/packings");
        assert_eq!(disk_dir(dir), Path::new("some/packings-disk"));
        assert_eq!(
            packing_file(dir, "seed101/packing_a"),
            Path::new("some/packings-specimens/seed101/packing_a.toml")
        );
        assert_eq!(
            packing_file(dir, "packing_j_bf025_disk"),
            Path::new("some/packings-disk/packing_j_bf025_disk.toml")
        );
        assert_eq!(
            packing_file(dir, "packing_j_bf025"),
            Path::new("some/packings/packing_j_bf025.toml")
        );
    }
}
