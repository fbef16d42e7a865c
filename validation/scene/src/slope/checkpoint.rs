//! Checkpoints of a running slope run: everything needed to continue it bit for bit —
//! particle state (positions, half-step velocities, angles), the contact history of the last
//! step, the implicit solver's state between steps (its starting guesses and tolerance come
//! from it: [`dem_kernel::implicit::SolverHistory`]), the surface set, the springs' states, the
//! accumulated measurements, and the energy ledger's running sums, which the resumed run goes
//! on adding to ([`dem_kernel::Ledger::resume`]).
//! Floats are stored as their IEEE-754 bit patterns (JSON integers), so a resumed run is
//! identical to an uninterrupted one, every figure of its result included.
//!
//! A checkpoint is read only after [`Checkpoint::check`] has found it consistent with the run
//! it is to continue (particle and wall counts, contact keys in range and sorted, finite
//! state), so a damaged or foreign file restarts the run instead of crashing it.

use dem_kernel::contact::SpringHistory;
use dem_kernel::implicit::SolverHistory;
use dem_kernel::{LedgerTotals, Particles, SavedContacts, Vec2};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::springs::{Spring, Springs};

/// An f64 stored as its bit pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bits(pub f64);

impl Serialize for Bits {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(self.0.to_bits())
    }
}

impl<'de> Deserialize<'de> for Bits {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        u64::deserialize(d).map(|b| Bits(f64::from_bits(b)))
    }
}

fn b2(v: Vec2) -> [Bits; 2] {
    [Bits(v.x), Bits(v.y)]
}

fn v2(b: [Bits; 2]) -> Vec2 {
    Vec2::new(b[0].0, b[1].0)
}

/// A list of `(v_x, v_y, omega)` vectors as bits.
fn vectors(v: &[Vec<[f64; 3]>]) -> Vec<Vec<[Bits; 3]>> {
    v.iter()
        .map(|v| v.iter().map(|q| q.map(Bits)).collect())
        .collect()
}

/// [`vectors`] read back.
fn unvectors(v: &[Vec<[Bits; 3]>]) -> Vec<Vec<[f64; 3]>> {
    v.iter()
        .map(|v| v.iter().map(|q| q.map(|b| b.0)).collect())
        .collect()
}

/// The implicit solver's state ([`SolverHistory`]) as bits; empty for the lagged scheme (and
/// in a checkpoint of a revision before it was saved, which then restarts: the numerics key
/// differs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct SavedSolver {
    earlier: Vec<Vec<[Bits; 3]>>,
    stages: Vec<Vec<[Bits; 3]>>,
    effective: Vec<[Bits; 3]>,
    error: Option<Bits>,
    recent: Vec<Bits>,
    increment: Option<Bits>,
}

impl SavedSolver {
    fn of(h: &SolverHistory) -> Self {
        SavedSolver {
            earlier: vectors(&h.earlier),
            stages: vectors(&h.stages),
            effective: h.effective.iter().map(|q| q.map(Bits)).collect(),
            error: h.error.map(Bits),
            recent: h.recent.iter().copied().map(Bits).collect(),
            increment: h.increment.map(Bits),
        }
    }

    fn history(&self) -> SolverHistory {
        SolverHistory {
            earlier: unvectors(&self.earlier),
            stages: unvectors(&self.stages),
            effective: self.effective.iter().map(|q| q.map(|b| b.0)).collect(),
            error: self.error.map(|b| b.0),
            recent: self.recent.iter().map(|b| b.0).collect(),
            increment: self.increment.map(|b| b.0),
        }
    }
}

fn hist(h: &SpringHistory) -> [Bits; 4] {
    [Bits(h.f_n), Bits(h.f_t), Bits(h.n.x), Bits(h.n.y)]
}

fn unhist(b: [Bits; 4]) -> SpringHistory {
    SpringHistory {
        f_n: b[0].0,
        f_t: b[1].0,
        n: Vec2::new(b[2].0, b[3].0),
    }
}

/// The accumulated measurements of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Delta-S so far, m.
    pub ds: f64,
    /// Integral of Delta-S dt so far, m s.
    pub ds_integral: f64,
    /// Drag work so far, J.
    pub drag_work: f64,
    /// `(t, Delta-S, n)` samples so far.
    pub series: Vec<[f64; 3]>,
    /// Contact spring energy at t = 0, J.
    pub contact_energy_initial: f64,
}

/// A saved run state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`super::spec::RunSpec::key`] of the run it belongs to (0 in older files).
    #[serde(default)]
    pub key: u64,
    /// Steps taken.
    pub steps: u64,
    pos: Vec<[Bits; 2]>,
    vel: Vec<[Bits; 2]>,
    theta: Vec<Bits>,
    omega: Vec<Bits>,
    pairs: Vec<(usize, usize, [Bits; 4])>,
    walls: Vec<(usize, usize, [Bits; 4])>,
    #[serde(default)]
    solver: SavedSolver,
    surface: Vec<usize>,
    springs: Vec<(usize, usize, bool, [Bits; 3])>,
    broken_energy: Bits,
    tally: [Bits; 4],
    series: Vec<[Bits; 3]>,
    ledger: [Bits; 9],
}

/// What a checkpoint restores.
pub struct Restored {
    /// Steps taken.
    pub steps: u64,
    /// Positions, velocities, angles (masses and radii are not stored: they come from the
    /// packing).
    pub pos: Vec<Vec2>,
    /// Half-step velocities.
    pub vel: Vec<Vec2>,
    /// Angles.
    pub theta: Vec<f64>,
    /// Half-step angular velocities.
    pub omega: Vec<f64>,
    /// Contact histories.
    pub contacts: SavedContacts,
    /// The implicit solver's state between steps.
    pub solver: SolverHistory,
    /// Surface set.
    pub surface: Vec<usize>,
    /// Spring states (law from the run's spec).
    pub springs: Vec<Spring>,
    /// Broken-spring energy.
    pub broken_energy: f64,
    /// Measurements.
    pub tally: Tally,
    /// The ledger's running sums.
    pub ledger: LedgerTotals,
}

impl Checkpoint {
    /// Captures a state; `ledger` holds the ledger's running sums.
    #[allow(clippy::too_many_arguments)]
    pub fn capture<'a>(
        key: u64,
        steps: u64,
        p: &Particles,
        (pairs, walls): (
            impl Iterator<Item = (usize, usize, &'a SpringHistory)>,
            impl Iterator<Item = (usize, usize, &'a SpringHistory)>,
        ),
        solver: &SolverHistory,
        surface: &[usize],
        springs: &Springs,
        tally: &Tally,
        ledger: LedgerTotals,
    ) -> Self {
        let l = ledger;
        Checkpoint {
            key,
            steps,
            pos: p.pos.iter().map(|&v| b2(v)).collect(),
            vel: p.vel.iter().map(|&v| b2(v)).collect(),
            theta: p.theta.iter().map(|&x| Bits(x)).collect(),
            omega: p.omega.iter().map(|&x| Bits(x)).collect(),
            pairs: pairs.map(|(i, j, h)| (i, j, hist(h))).collect(),
            walls: walls.map(|(i, j, h)| (i, j, hist(h))).collect(),
            solver: SavedSolver::of(solver),
            surface: surface.to_vec(),
            springs: springs
                .list
                .iter()
                .map(|s| {
                    (
                        s.i,
                        s.j,
                        s.broken,
                        [Bits(s.rest), Bits(s.broke_at), Bits(s.max_tension)],
                    )
                })
                .collect(),
            broken_energy: Bits(springs.broken_energy),
            tally: [
                Bits(tally.ds),
                Bits(tally.ds_integral),
                Bits(tally.drag_work),
                Bits(tally.contact_energy_initial),
            ],
            series: tally
                .series
                .iter()
                .map(|s| [Bits(s[0]), Bits(s[1]), Bits(s[2])])
                .collect(),
            ledger: [
                l.kinetic,
                l.kinetic_initial,
                l.work_body,
                l.work_external,
                l.work_spring,
                l.dissipated_dashpot,
                l.dissipated_global,
                l.dissipated_friction,
                l.carried,
            ]
            .map(Bits),
        }
    }

    /// The state it holds.
    pub fn restore(&self) -> Restored {
        let l = self.ledger.map(|b| b.0);
        Restored {
            steps: self.steps,
            pos: self.pos.iter().map(|&b| v2(b)).collect(),
            vel: self.vel.iter().map(|&b| v2(b)).collect(),
            theta: self.theta.iter().map(|b| b.0).collect(),
            omega: self.omega.iter().map(|b| b.0).collect(),
            contacts: SavedContacts {
                pairs: self
                    .pairs
                    .iter()
                    .map(|&(i, j, h)| (i, j, unhist(h)))
                    .collect(),
                walls: self
                    .walls
                    .iter()
                    .map(|&(i, j, h)| (i, j, unhist(h)))
                    .collect(),
            },
            solver: self.solver.history(),
            surface: self.surface.clone(),
            springs: self
                .springs
                .iter()
                .map(|&(i, j, broken, f)| Spring {
                    i,
                    j,
                    rest: f[0].0,
                    broken,
                    broke_at: f[1].0,
                    max_tension: f[2].0,
                })
                .collect(),
            broken_energy: self.broken_energy.0,
            tally: Tally {
                ds: self.tally[0].0,
                ds_integral: self.tally[1].0,
                drag_work: self.tally[2].0,
                contact_energy_initial: self.tally[3].0,
                series: self
                    .series
                    .iter()
                    .map(|s| [s[0].0, s[1].0, s[2].0])
                    .collect(),
            },
            ledger: LedgerTotals {
                kinetic: l[0],
                kinetic_initial: l[1],
                work_body: l[2],
                work_external: l[3],
                work_spring: l[4],
                dissipated_dashpot: l[5],
                dissipated_global: l[6],
                dissipated_friction: l[7],
                carried: l[8],
            },
        }
    }

    /// Whether the checkpoint can continue a run of `steps` steps on `particles` disks and
    /// `walls` walls with `springs` reinforcement springs: a state of that size taken after a
    /// step before the last, every contact key in range and the contact lists strictly sorted
    /// (as the kernel's contact store needs them), the surface set sorted and in range, and
    /// every quantity of the state finite (a spring's `broke_at` is NaN while it is intact).
    /// The error says what is wrong.
    pub fn check(
        &self,
        particles: usize,
        walls: usize,
        springs: usize,
        steps: u64,
    ) -> Result<(), String> {
        if self.steps == 0 || self.steps >= steps {
            return Err(format!(
                "taken after step {} of a run of {steps} steps",
                self.steps
            ));
        }
        for (what, len) in [
            ("positions", self.pos.len()),
            ("velocities", self.vel.len()),
            ("angles", self.theta.len()),
            ("angular velocities", self.omega.len()),
        ] {
            if len != particles {
                return Err(format!("{len} {what} for {particles} particles"));
            }
        }
        if self.springs.len() != springs {
            return Err(format!(
                "{} reinforcement springs, the run has {springs}",
                self.springs.len()
            ));
        }
        if !self.solver.history().fits(particles) {
            return Err(format!(
                "an implicit solver state that does not fit {particles} particles"
            ));
        }
        contacts("pair", &self.pairs, particles, particles)?;
        contacts("wall", &self.walls, walls, particles)?;
        if let Some(pair) = self.pairs.iter().find(|(i, j, _)| i >= j) {
            return Err(format!("pair contact {pair:?} has i >= j"));
        }
        if !strictly_sorted(self.surface.iter()) || self.surface.last() >= Some(&particles) {
            return Err("surface set unsorted or out of range".into());
        }
        if let Some(s) = self
            .springs
            .iter()
            .find(|(i, j, _, _)| *i >= particles || *j >= particles || i == j)
        {
            return Err(format!("spring {s:?} out of range"));
        }
        let finite = self
            .pos
            .iter()
            .chain(&self.vel)
            .flatten()
            .chain(&self.theta)
            .chain(&self.omega)
            .chain(self.pairs.iter().chain(&self.walls).flat_map(|c| &c.2))
            .chain(self.springs.iter().flat_map(|s| [&s.3[0], &s.3[2]]))
            .chain([&self.broken_energy])
            .chain(&self.tally)
            .chain(self.series.iter().flatten())
            .chain(&self.ledger)
            .chain(
                self.solver
                    .earlier
                    .iter()
                    .chain(&self.solver.stages)
                    .flatten()
                    .flatten(),
            )
            .chain(self.solver.effective.iter().flatten())
            .all(|b| b.0.is_finite());
        if !finite {
            return Err("a non-finite number in the state".into());
        }
        Ok(())
    }
}

/// Whether the items are in strictly increasing order.
fn strictly_sorted<T: PartialOrd>(items: impl Iterator<Item = T>) -> bool {
    let mut items = items.peekable();
    while let Some(a) = items.next() {
        if items.peek().is_some_and(|b| a >= *b) {
            return false;
        }
    }
    true
}

/// Checks a contact list `(a, b, history)`: `a < a_count`, `b < b_count`, strictly sorted.
fn contacts(
    what: &str,
    list: &[(usize, usize, [Bits; 4])],
    a_count: usize,
    b_count: usize,
) -> Result<(), String> {
    if let Some(c) = list.iter().find(|c| c.0 >= a_count || c.1 >= b_count) {
        return Err(format!("{what} contact ({}, {}) out of range", c.0, c.1));
    }
    if !strictly_sorted(list.iter().map(|c| (c.0, c.1))) {
        return Err(format!("{what} contacts unsorted or repeated"));
    }
    Ok(())
}
