//! Energy growth in a run that can only lose energy (`beta, alpha >= 0`; what external forces
//! put in is booked as their work): the run-layer guard that complements the kernel's
//! (kernel/src/guard.rs).
//!
//! Derivation. Write `E = K + S - W_body - W_ext - C` with `K` the half-step kinetic energy,
//! `S` the energy stored in the contact springs (their history), `W_body` the work of gravity,
//! `W_ext` that of the scene's external forces (a `[body_force]`; zero otherwise) and `C`
//! the stored energy the springs gained when their history was carried onto a turned contact
//! frame (`LedgerTotals::carried`: with projection and `K_t != K_n` a turn moves force between
//! the two springs, `F_n F_t dtheta (1/K_t - 1/K_n)` to first order, which no force works for;
//! a prestressed packing at rest drifts by that much), all from the kernel's ledger
//! ([`dem_kernel::GuardLedger`] keeps just these terms; [`dem_kernel::Ledger`] all). For
//! one linear spring with overlap `x_n`, `F_n = -k x_n`, the ledger's spring work per step is `h F_n (u_n + u_{n+1})/2` and `x_{n+1} - x_n = dt u_{n+1}`; the sum
//! telescopes, `sum_n x_n (x_{n+1} - x_{n-1}) = x_{N-1} x_N - x_{-1} x_0`, so that exactly
//!
//! `E(N) - E(0) = -D - B(N) - B(0) - sum_ended b_c`, with `B = (dt/2) sum_c (F_n dV_n + F_t dV_t)`
//!
//! over the current contacts (history force times the current half-step relative velocity), `D`
//! the dashpot, global-damping and friction losses, and `b_c` the same boundary term of each
//! contact at its last step. A contact that opens had an overlap below one step's travel, so
//! `|b_c| <= (K_n dt^2/2) dV^2 <= (omega dt)^2 K`. Hence in a run whose losses are losses
//! (`D >= 0`),
//!
//! `E(N) - E(0) <= |B(N)| + |B(0)| + (omega dt)^2 K_peak (1 + openings)`
//! `                + 64 eps E_scale + R(N)`,
//!
//! with `R(N) = 4 eps N E_scale` the rounding of what the run books, which grows with the steps
//! taken: each step rounds every velocity to half an ulp (changing `K` by at most `eps K`),
//! every spring history to half an ulp (`S` by at most `eps S`) and every running sum of work
//! to half an ulp of the sum (`eps |W| / 2`), so by at most `eps E_scale` per step; the factor 4
//! covers the roundings in between (force sums, the trial springs, the damping). A state at
//! rest books the work of gravity on round-off velocities (1e-18 m/s: a 9-6-5 mm column at its
//! equilibrium) whose displacements the positions and springs cannot hold, so its `E` grows
//! by that much every step; a fixed `64 eps E_scale` stopped it as unstable after 0.44 s.
//!
//! and the guard stops the run when this fails: it catches the lagged dashpot pumping energy in
//! (`D < 0`, the dashpot-bound instability of `beta dt > ~2 m/k`-type steps). It cannot see a
//! spring-only instability: there `D = 0` and the identity holds for any dt, the growth being in
//! `B` itself; the kernel's guards (non-finite, overlap >= r, a step > r/4) stop those runs.
//! `openings` counts the decreases of the contact count between checks (contacts that open and
//! close again between two checks are not counted: a small gap in the bound).
//!
//! Cost: the ledger works every step (with [`dem_kernel::GuardLedger`], which books only the
//! work of gravity and of the external forces and the carried energy: one O(n) pass per
//! step), the check every [`CHECK_EVERY`] steps, O(n + contacts), with `K` computed there.

use dem_kernel::{
    EnergyLedger, ExternalForces, Failure, PairDetector, Simulation, TangentialLaw, Vec2,
};

/// Steps between two checks.
pub const CHECK_EVERY: u64 = 64;

/// The guard's state.
#[derive(Clone, Debug)]
pub struct EnergyGuard {
    omega_dt2: f64,
    e0: f64,
    b0: f64,
    k_peak: f64,
    scale: f64,
    contacts: usize,
    openings: usize,
    rounding: f64,
}

/// The rounding of one step's books, in units of `eps E_scale` (module doc).
const ROUNDING_PER_STEP: f64 = 4.0;

/// The boundary term `B` of the current state and the number of contacts.
fn state<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
    sim: &Simulation<D, T, E, L>,
) -> (f64, f64) {
    let p = sim.particles();
    let half = 0.5 * sim.dt();
    let mut b = 0.0;
    let mut count = 0;
    for (i, j, h) in sim.pair_contacts() {
        let t = dem_kernel::math::tangent_of(h.n);
        let dv: Vec2 = p.vel[j] - p.vel[i];
        let dvt = dv.dot(&t) + p.omega[i] * p.radius[i] + p.omega[j] * p.radius[j];
        b += h.f_n * dv.dot(&h.n) + h.f_t * dvt;
        count += 1;
    }
    for (_, i, h) in sim.wall_contact_list() {
        let t = dem_kernel::math::tangent_of(h.n);
        let dvt = -p.vel[i].dot(&t) + p.omega[i] * p.radius[i];
        b += -h.f_n * p.vel[i].dot(&h.n) + h.f_t * dvt;
        count += 1;
    }
    (half * b, count as f64)
}

fn kinetic(p: &dem_kernel::Particles) -> f64 {
    (0..p.len())
        .map(|i| 0.5 * (p.mass[i] * p.vel[i].norm_squared() + p.inertia[i] * p.omega[i].powi(2)))
        .sum()
}

impl EnergyGuard {
    /// The guard of `sim` before its first step; `omega` is the scene's predicted top frequency.
    pub fn new<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
        sim: &Simulation<D, T, E, L>,
        omega: f64,
    ) -> Self {
        let k = kinetic(sim.particles());
        let s = sim.stored_spring_energy();
        let (b0, contacts) = state(sim);
        EnergyGuard {
            omega_dt2: (omega * sim.dt()).powi(2),
            e0: k + s,
            b0,
            k_peak: k,
            scale: k + s,
            contacts: contacts as usize,
            openings: 0,
            rounding: 0.0,
        }
    }

    /// Checks after a step (every [`CHECK_EVERY`] steps); a failure names the particle with the
    /// largest kinetic energy.
    pub fn check<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
        &mut self,
        sim: &Simulation<D, T, E, L>,
    ) -> Option<Failure> {
        if !sim.steps_done().is_multiple_of(CHECK_EVERY) {
            return None;
        }
        let totals = sim.ledger();
        let k = kinetic(sim.particles());
        let s = sim.stored_spring_energy();
        let (b, contacts) = state(sim);
        let contacts = contacts as usize;
        self.openings += self.contacts.saturating_sub(contacts);
        self.contacts = contacts;
        self.k_peak = self.k_peak.max(k);
        let work = totals.work_body + totals.work_external;
        let e = k + s - work - totals.carried;
        let works = totals.work_body.abs() + totals.work_external.abs();
        self.scale = self.scale.max(k + s + works);
        self.rounding += ROUNDING_PER_STEP * CHECK_EVERY as f64 * f64::EPSILON * self.scale;
        let tolerance = b.abs()
            + self.b0.abs()
            + self.omega_dt2 * self.k_peak * (1 + self.openings) as f64
            + 64.0 * f64::EPSILON * self.scale
            + self.rounding;
        if e - self.e0 <= tolerance || !e.is_finite() {
            return None;
        }
        let p = sim.particles();
        let particle = (0..p.len())
            .max_by(|&a, &c| {
                let ke = |i: usize| p.mass[i] * p.vel[i].norm_squared();
                ke(a).total_cmp(&ke(c))
            })
            .unwrap_or(0);
        Some(Failure {
            reason: "energy_growth",
            particle,
            t: sim.time(),
            quantity: "mechanical energy",
        })
    }
}
