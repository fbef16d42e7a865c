//! The restitution a scene's time step gives a normal impact, measured on the scheme itself
//! and compared with the no-tension closed form ([`no_tension_restitution`], derived and
//! checked against the equation of motion and the oracle crate's).
//!
//! The stability limit says nothing about this. Under the L-stable dashpot an unresolved
//! damping mode (`c dT / m*` of 0.1-3) is stable and damped, but at `R(z)` per step instead of
//! `e^-z`, and restitution moved by more than 1e-3 with no warning (a 5 + 5 mm pair at beta =
//! 0.01 s, dt = 1e-4 s: 0.02970 against 0.02806). And a limit derived for persistent contacts
//! does not hold for contacts that open and close: the thesis scheme's incremental onset adds
//! energy at every impact (`e > 1` with no dashpot), so an undamped disk bouncing on a floor
//! speeds up at every bounce below the predicted limit too, until the step guard stops it.
//!
//! Two contact families are measured, each at its own reduced mass `m*`: the lightest disk on
//! a wall (`m* = m`, when the scene has a wall) and the two lightest disks head-on (`m* = m_1
//! m_2 / (m_1 + m_2)`, when it has two disks). Frictionless, without gravity or global damping,
//! so only the normal law and the scheme act; the contact law is linear, so the impact speed
//! does not matter. The error depends on where in a step the contact starts: the worst of
//! [`PHASES`] is taken.

use std::ops::ControlFlow;

use dem_kernel::{
    AllPairs, Frictionless, Material, NormalLaw, Particles, SchemeOptions, Setup, Simulation, Vec2,
    Wall,
};

use dem_pages::markdown::sig;

use super::closed_form::{no_tension_restitution, pulling_restitution};
use crate::run_loop::advance;

/// The restitution error above which `dem check` and `dem run` warn (absolute in `e`).
pub const TOLERANCE: f64 = 1e-3;

/// The most steps one impact is followed for: an impact that lasts longer (a scene step far
/// finer than the contact needs) gives no figure.
const MAX_STEPS: u64 = 200_000;

/// How many halvings of dt are tried for the largest step within [`TOLERANCE`].
const HALVINGS: u32 = 12;

/// Where in a step the contact starts, as shares of the step (the start gap over `v dT`).
pub const PHASES: [f64; 5] = [0.1, 0.3, 0.5, 0.7, 0.9];

/// The approach speed of the measured impacts, m/s: the law is linear, so any speed gives the
/// same ratio; a slow one keeps a rebound many times faster (an onset that adds energy) within
/// the kernel's step guard.
const SPEED: f64 = 1e-3;

/// A contact family of the measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// The lightest disk on a wall.
    Wall,
    /// The two lightest disks, head-on.
    Pair,
}

impl Family {
    /// Name in warnings.
    pub fn name(self) -> &'static str {
        match self {
            Family::Wall => "disk on a wall",
            Family::Pair => "disk on disk",
        }
    }
}

/// The disks of a family: mass (kg) and radius (m) of each body (one for a wall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bodies {
    /// The family.
    pub family: Family,
    /// The first disk's index in the scene, its mass and radius.
    pub first: (usize, f64, f64),
    /// The second disk's (a pair only).
    pub second: Option<(usize, f64, f64)>,
}

impl Bodies {
    /// The reduced mass `m*`, kg.
    pub fn reduced_mass(&self) -> f64 {
        let m1 = self.first.1;
        self.second.map_or(m1, |(_, m2, _)| m1 * m2 / (m1 + m2))
    }
}

/// The restitution of one family at the scene's dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Restitution {
    /// The family and its disks.
    pub bodies: Bodies,
    /// The no-tension closed form at this family's `zeta = c / (2 sqrt(k m*))`.
    pub exact: f64,
    /// At the scene's dt, the worst of [`PHASES`].
    pub at_dt: f64,
    /// The largest of [`PHASES`] at the scene's dt: above 1, an impact there adds energy.
    pub largest: f64,
    /// `c dT / m*`, the dashpot's mode per step.
    pub z: f64,
    /// `omega dT`, `omega = sqrt(k / m*)`, the spring's mode per step.
    pub omega_dt: f64,
    /// The largest of dt, dt/2, ... (down to dt / 2^[`HALVINGS`]) within [`TOLERANCE`] of
    /// `exact`, if one is.
    pub within_at: Option<f64>,
}

impl Restitution {
    /// `at_dt - exact`.
    pub fn error(&self) -> f64 {
        self.at_dt - self.exact
    }

    /// Whether the measured restitution is out of [`TOLERANCE`].
    pub fn off(&self) -> bool {
        self.error().abs() > TOLERANCE
    }

    /// The warning for this family, if it is [`off`](Self::off).
    pub fn warning(&self, dt: f64) -> Option<String> {
        self.off().then(|| {
            let b = &self.bodies;
            let who = match b.second {
                Some((j, _, _)) => format!("particles[{}] and particles[{j}]", b.first.0),
                None => format!("particles[{}]", b.first.0),
            };
            let gain = if self.largest > 1.0 {
                format!(
                    " Such an impact can add energy (e up to {} > 1 among the moments of \
                     touch): a disk bouncing on it speeds up at such impacts, which the \
                     stability limit (derived for persistent contacts) does not cover, and a run \
                     of many impacts may grow until the step guard stops it.",
                    sig(self.largest, 5)
                )
            } else {
                String::new()
            };
            let unresolved = if self.z > self.omega_dt {
                "the dashpot's"
            } else {
                "the spring's"
            };
            format!(
                "the restitution of a normal impact, {} ({who}, m* = {} kg), is {} at dt = {dt} \
                 s (the worst of {} moments of touch within a step) against {} of the \
                 no-tension contact: off by {} > {TOLERANCE}. Per step, c dT / m* = {} (the \
                 dashpot's mode) and omega dT = {} (the spring's): {unresolved} is the less \
                 resolved; {}.{gain}",
                b.family.name(),
                sig(b.reduced_mass(), 3),
                sig(self.at_dt, 5),
                PHASES.len(),
                sig(self.exact, 5),
                sig(self.error().abs(), 2),
                sig(self.z, 3),
                sig(self.omega_dt, 3),
                match self.within_at {
                    Some(h) => format!("dt <= {} s is within {TOLERANCE}", sig(h, 3)),
                    None => format!("no dt down to dt / 2^{HALVINGS} is within {TOLERANCE}"),
                }
            )
        })
    }
}

/// The families of a scene's particles (`masses`, `radii`) and walls ([`Family`]): the
/// lightest disk (on a wall, if `walls`) and the two lightest (if two disks), lowest index
/// first among equal masses.
pub fn families(masses: &[f64], radii: &[f64], walls: bool) -> Vec<Bodies> {
    let mut order: Vec<usize> = (0..masses.len()).collect();
    order.sort_by(|&a, &b| masses[a].total_cmp(&masses[b]).then(a.cmp(&b)));
    let body = |k: usize| (order[k], masses[order[k]], radii[order[k]]);
    let mut out = Vec::new();
    if walls && !order.is_empty() {
        out.push(Bodies {
            family: Family::Wall,
            first: body(0),
            second: None,
        });
    }
    if order.len() > 1 {
        out.push(Bodies {
            family: Family::Pair,
            first: body(0),
            second: Some(body(1)),
        });
    }
    out
}

/// The restitution of `bodies` at `dt` under `material` (its normal law) and `options`;
/// `None` where an impact at `dt` does not end within [`MAX_STEPS`] or a run fails.
pub fn restitution(
    material: &Material,
    options: SchemeOptions,
    bodies: Bodies,
    dt: f64,
) -> Option<Restitution> {
    let m = bodies.reduced_mass();
    let omega = (material.kn / m).sqrt();
    let c = material.beta * material.kn;
    let zeta = 0.5 * c / (material.kn * m).sqrt();
    // The closed form of the scene's normal law; a pulling contact from critical damping on
    // never ends, and gives no figure.
    let exact = match material.normal_law {
        NormalLaw::NoTension => no_tension_restitution(zeta),
        NormalLaw::DashpotPulls => pulling_restitution(zeta)?,
    };
    // The restitutions of the phases at step h.
    let phases = |h: f64| -> Option<Vec<f64>> {
        PHASES
            .iter()
            .map(|&phase| bounce(material, options, bodies, (h, phase)))
            .collect()
    };
    let worst = |e: &[f64]| {
        e.iter()
            .copied()
            .max_by(|a, b| (a - exact).abs().total_cmp(&(b - exact).abs()))
            .expect("PHASES is not empty")
    };
    let at = phases(dt)?;
    let (at_dt, largest) = (worst(&at), at.iter().copied().fold(0.0, f64::max));
    let within = |e: f64| (e - exact).abs() <= TOLERANCE;
    let within_at = if within(at_dt) {
        Some(dt)
    } else {
        // Until a step is within, or one's impact no longer ends within MAX_STEPS (finer
        // steps would not either).
        (1..=HALVINGS)
            .map(|k| dt / f64::from(1u32 << k))
            .map_while(|h| phases(h).map(|e| (h, within(worst(&e)))))
            .find_map(|(h, ok)| ok.then_some(h))
    };
    Some(Restitution {
        bodies,
        exact,
        at_dt,
        largest,
        z: c * dt / m,
        omega_dt: omega * dt,
        within_at,
    })
}

/// The restitution of one head-on impact of `bodies` at step `dt`, the contact starting at
/// `phase` of a step: the ratio of the separating to the approaching normal speed, read once
/// the disks no longer overlap or coast apart (a step that leaves the velocities unchanged
/// while they separate: with no force nothing changes them again, the no-tension contact
/// having let go).
fn bounce(
    material: &Material,
    options: SchemeOptions,
    bodies: Bodies,
    (dt, phase): (f64, f64),
) -> Option<f64> {
    let mut particles = Particles::new();
    let gap = phase * SPEED * dt;
    let (_, m1, r1) = bodies.first;
    // Disk 0 moves down at SPEED onto a floor at y = 0, or onto disk 1 at rest at the origin.
    let reach = r1 + bodies.second.map_or(0.0, |(_, _, r2)| r2);
    let density = material.density;
    let model = material.mass_model;
    particles.push(
        Vec2::new(0.0, reach + gap),
        Vec2::new(0.0, -SPEED),
        0.0,
        r1,
        density,
        model,
    );
    particles.mass[0] = m1;
    if let Some((_, m2, r2)) = bodies.second {
        particles.push(Vec2::zeros(), Vec2::zeros(), 0.0, r2, density, model);
        particles.mass[1] = m2;
    }
    let walls = match bodies.second {
        Some(_) => Vec::new(),
        None => vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0))?],
    };
    let setup = Setup {
        particles,
        walls,
        material: Material {
            alpha: 0.0,
            ..*material
        },
        gravity: Vec2::zeros(),
        dt,
        options,
    };
    let mut sim = Simulation::builder(setup)
        .detector(AllPairs)
        .law(Frictionless)
        .build();
    let relative = |p: &Particles| p.vel[0].y - p.vel.get(1).map_or(0.0, |v| v.y);
    let distance = |p: &Particles| p.pos[0].y - p.pos.get(1).map_or(0.0, |x| x.y);
    let mut touched = false;
    let mut last = -SPEED;
    let out = advance(&mut sim, MAX_STEPS, |s| {
        let p = s.particles();
        let v = relative(p);
        let apart = distance(p) >= reach;
        touched |= !apart;
        let coasting = touched && v > 0.0 && v == last;
        last = v;
        if touched && (apart || coasting) {
            ControlFlow::Break(v / SPEED)
        } else {
            ControlFlow::Continue(())
        }
    });
    out.ok().flatten()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk(r: f64, m: &Material) -> (f64, f64) {
        let mut p = Particles::new();
        p.push(
            Vec2::zeros(),
            Vec2::zeros(),
            0.0,
            r,
            m.density,
            m.mass_model,
        );
        (p.mass[0], p.radius[0])
    }

    fn table(beta: f64) -> Material {
        Material {
            beta,
            ..Material::table_4_1()
        }
    }

    fn pair(r: f64, m: &Material) -> Bodies {
        let (mass, r) = disk(r, m);
        families(&[mass, mass], &[r, r], false)[0]
    }

    /// The case: 5 + 5 mm disks at beta = 0.01 s under the L-stable dashpot, dt =
    /// 1e-4 s, restitution off by more than 1e-3 (0.02970 against 0.02806 reported); a halved
    /// step is found within it; at the study's beta = 0.15 s within it.
    #[test]
    fn an_unresolved_dashpot_is_found_and_a_resolved_one_is_not() {
        let m = table(0.01);
        let e = restitution(&m, SchemeOptions::second_order(), pair(0.005, &m), 1e-4).unwrap();
        assert!(e.off(), "{e:?}");
        assert!((e.exact - 0.02806).abs() < 5e-5, "{e:?}");
        assert!(e.within_at.unwrap() < 1e-4, "{e:?}");
        assert!(e
            .warning(1e-4)
            .unwrap()
            .contains("dashpot's is the less resolved"));
        let m = table(0.15);
        let e = restitution(&m, SchemeOptions::second_order(), pair(0.005, &m), 1e-4).unwrap();
        assert!(!e.off(), "{e:?}");
        assert_eq!(e.warning(1e-4), None);
    }

    /// The measure reads the separating speed, whichever ends the contact first (apart or
    /// coasting): a pair of 7.5 mm disks at 1e-6 s under the thesis scheme is within the
    /// first-order error (3.6e-5 relative, reports/validation.md) of the closed form at
    /// beta = 1e-3 s, and an undamped one restitutes 1 to within (omega dT)^2.
    #[test]
    fn a_resolving_step_gives_the_closed_form() {
        let m = table(1e-3);
        let e = restitution(&m, SchemeOptions::thesis(), pair(0.0075, &m), 1e-6).unwrap();
        assert!(e.error().abs() < 1e-4 * e.exact, "{e:?}");
        let m = table(0.0);
        let e = restitution(&m, SchemeOptions::second_order(), pair(0.0075, &m), 1e-5).unwrap();
        assert_eq!(e.exact, 1.0);
        assert!(e.error().abs() < e.omega_dt.powi(2), "{e:?}");
    }

    /// Contacts that open and close: an undamped 7.5 mm disk on a wall under the thesis
    /// scheme gains energy at every impact, at 0.9x and 0.6x of the spring's limit 2/omega as
    /// well, and the warning says so.
    #[test]
    fn the_thesis_onset_adds_energy_at_an_impact() {
        let m = table(0.0);
        let (mass, r) = disk(0.0075, &m);
        let wall = families(&[mass], &[r], true)[0];
        let limit = 2.0 * (mass / m.kn).sqrt();
        for share in [0.9, 0.6] {
            let dt = share * limit;
            let e = restitution(&m, SchemeOptions::thesis(), wall, dt).unwrap();
            assert!(e.largest > 1.0 + TOLERANCE, "{share}: {e:?}");
            assert!(e.warning(dt).unwrap().contains("can add energy"), "{e:?}");
        }
    }
}
