//! Checkpoints of a running slope run: everything needed to continue it bit for bit —
//! particle state (positions, half-step velocities, angles), the contact history of the last
//! step, the surface set, the springs' states, and the accumulated measurements and energy
//! ledger. Floats are stored as their IEEE-754 bit patterns (JSON integers), so a resumed run
//! is identical to an uninterrupted one.

use dem_kernel::contact::SpringHistory;
use dem_kernel::{LedgerTotals, Particles, Vec2};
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
    /// Ledger totals of earlier legs of the run (before the last resume).
    pub ledger: LedgerTotals,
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
    /// Pair histories.
    pub pairs: Vec<(usize, usize, SpringHistory)>,
    /// Wall histories.
    pub walls: Vec<(usize, usize, SpringHistory)>,
    /// Surface set.
    pub surface: Vec<usize>,
    /// Spring states (law from the run's spec).
    pub springs: Vec<Spring>,
    /// Broken-spring energy.
    pub broken_energy: f64,
    /// Measurements.
    pub tally: Tally,
}

impl Checkpoint {
    /// Captures a state.
    #[allow(clippy::too_many_arguments)]
    pub fn capture<'a>(
        key: u64,
        steps: u64,
        p: &Particles,
        pairs: impl Iterator<Item = (usize, usize, &'a SpringHistory)>,
        walls: impl Iterator<Item = (usize, usize, &'a SpringHistory)>,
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
            },
        }
    }
}

/// Sums the ledger of an earlier leg and the current one (kinetic energy from the current
/// leg, initial kinetic energy from the first).
pub fn combine(earlier: &LedgerTotals, now: &LedgerTotals, resumed: bool) -> LedgerTotals {
    if !resumed {
        return *now;
    }
    LedgerTotals {
        kinetic: now.kinetic,
        kinetic_initial: earlier.kinetic_initial,
        work_body: earlier.work_body + now.work_body,
        work_external: earlier.work_external + now.work_external,
        work_spring: earlier.work_spring + now.work_spring,
        dissipated_dashpot: earlier.dissipated_dashpot + now.dissipated_dashpot,
        dissipated_global: earlier.dissipated_global + now.dissipated_global,
        dissipated_friction: earlier.dissipated_friction + now.dissipated_friction,
        carried: earlier.carried + now.carried,
    }
}
