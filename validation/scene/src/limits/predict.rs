//! The predicted stable time step of a network or a scene: the minimum over modes of the
//! one-degree-of-freedom limit with that mode's frequency and damping ratio.
//!
//! Why the minimum over modes is exact for the linearised network: with `K phi_k =
//! omega_k^2 M phi_k`, `phi^T M phi = I`, the kernel's update
//! `M (u_{n+1} - u_n)/dt = -K x_n - beta K u_n - alpha M (u_n + u_{n+1})/2` becomes, in modal
//! coordinates `x = sum_k phi_k xi_k`, one independent copy of the 1-DOF recurrence per mode
//! with `omega^2 = omega_k^2`, `gamma = beta omega_k^2` (the lagged dashpot) and the same centred
//! `alpha` — because both dashpot and global damping are diagonal in the same basis (Rayleigh
//! form). The lag matters only for the `beta K` part, which is read at `u_n`; `alpha M` is
//! centred and drops out of the limit ([`super::closed_form`]). The system is stable iff every
//! mode is, so `dt_max = min_k dt*(omega_k, zeta_k)`, `zeta_k = beta omega_k / 2`. Since
//! `4/(sqrt(4 omega^2 + beta^2 omega^4) + beta omega^2)` decreases with `omega`, the top mode
//! binds. Each limit is the oracle's
//! [`dem_oracles::discrete::LinearRecurrence::max_stable_dt`], evaluated without cancellation or
//! overflow ([`mode_limit`]).
//!
//! A scene at t = 0 ([`predict_scene`]) uses the contacts present then, and, for the contacts a
//! run may still make, a single contact of the lightest disk with a wall and of the two lightest
//! disks with each other; the smallest of these limits is the prediction. A network that forms
//! later (a falling packing) can be stiffer than any single contact — a disk pressed from several
//! sides: see the safety factor of [`SAFETY_FACTOR`].

use dem_kernel::{Damping, Named, Nbs, PairDetector, Particles, Vec2};

use dem_pages::markdown::sig;

use super::closed_form::{dashpot_factor, global_damping_accuracy_limit, lagged_dashpot_limit};
use super::network::{Link, Method, Network, Spectrum};
use super::restitution::{families, restitution, Restitution};
use crate::scene::Scene;

/// `summary.json`'s `suggested_dt` is this fraction of the predicted limit: it covers a network
/// whose top frequency is up to twice that of the t = 0 prediction (a disk squeezed by contacts
/// on several sides: `omega^2` grows with the coordination number, at most about 4x for the
/// 4-6 contacts of a 2D packing).
pub const SAFETY_FACTOR: f64 = 0.5;

/// The 1-DOF limit of one mode of the lagged (thesis) scheme: `omega^2 = omega_k^2`,
/// `gamma = beta omega_k^2`, i.e. `zeta = beta omega_k / 2`. Evaluated as
/// [`lagged_dashpot_limit`], `(2/omega)/(sqrt(1 + zeta^2) + zeta)`: the oracle's
/// [`dem_oracles::discrete::LinearRecurrence::max_stable_dt`] (the closed form's tests hold the
/// two together) in a form that neither cancels (as
/// `sqrt(1 + zeta^2) - zeta` does for `zeta >> 1`) nor overflows (`gamma = beta omega^2` and
/// `gamma^2` do for extreme `beta`, where the limit `~ 1/(zeta omega)` is still a number).
/// Global damping `alpha` does not move it.
pub fn mode_limit(omega: f64, beta: f64) -> f64 {
    lagged_dashpot_limit(omega, 0.5 * beta * omega)
}

/// The 1-DOF limit of one mode under the dashpot method `damping`: [`mode_limit`] for the
/// lagged dashpot; `2/omega`, the spring's own limit, for the implicit ones. Their damped limit
/// (the largest stable `omega dT` of the mode's total damping ratio, the global damping joining
/// the dashpot matrix; `dem_oracles::amplification` derives it) is exactly 2 for the trapezoidal rule and never below 2
/// for the L-stable method, growing to about `2 beta` when strongly damped; that growth is not
/// counted on, since a contact that forms during a step feels its spring before its dashpot
/// has acted, and a free disk has no dashpot at all.
pub fn scheme_mode_limit(omega: f64, beta: f64, damping: Damping) -> f64 {
    match damping {
        Damping::Lagged => mode_limit(omega, beta),
        Damping::Trapezoidal | Damping::LStable => 2.0 / omega,
    }
}

/// Where a method's dashpot factor per step `R(z)`, `z = c dT / m`, turns negative (the
/// relative velocity overshoots and flips sign every step: bounded but wrong): `z = 1` lagged,
/// `z = 2` trapezoidal, never for the L-stable method.
pub fn overshoot_z(damping: Damping) -> f64 {
    match damping {
        Damping::Lagged => 1.0,
        Damping::Trapezoidal => 2.0,
        Damping::LStable => f64::INFINITY,
    }
}

/// The largest `omega dT` at which the contact spring counts as resolved: the issue's
/// `dt <= 0.1 x 2/omega`, about 16 steps per contact.
pub const RESOLVED_OMEGA_DT: f64 = 0.2;

/// The limit of a network and the mode that binds.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkLimit {
    /// The largest stable dt, s (infinite with no contact).
    pub max_dt: f64,
    /// The binding mode's frequency, rad/s.
    pub omega: f64,
    /// Its contact-dashpot damping ratio `beta omega/2`.
    pub zeta_dashpot: f64,
    /// Its total damping ratio `beta omega/2 + alpha/(2 omega)`.
    pub zeta_total: f64,
    /// The spectrum.
    pub spectrum: Spectrum,
}

/// The limit of `network` with contact damping `beta` and global damping `alpha` under the
/// dashpot method `damping`: the minimum of [`scheme_mode_limit`] over its modes (module doc).
pub fn network_limit(network: &Network, beta: f64, alpha: f64, damping: Damping) -> NetworkLimit {
    let spectrum = network.spectrum();
    let candidates: Vec<f64> = if spectrum.omegas.is_empty() {
        vec![spectrum.omega_max]
    } else {
        spectrum.omegas.clone()
    };
    let (omega, max_dt) = candidates
        .into_iter()
        .filter(|&w| w > 0.0)
        .map(|w| {
            (
                w,
                if w.is_finite() {
                    scheme_mode_limit(w, beta, damping)
                } else {
                    0.0
                },
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0.0, f64::INFINITY));
    NetworkLimit {
        max_dt,
        omega,
        zeta_dashpot: 0.5 * beta * omega,
        zeta_total: 0.5 * beta * omega
            + if omega > 0.0 {
                0.5 * alpha / omega
            } else {
                0.0
            },
        spectrum,
    }
}

/// What the prediction of a scene rests on.
#[derive(Clone, Debug, PartialEq)]
pub enum Binding {
    /// The contact network present at t = 0; the link with the largest share of the top mode.
    Network {
        /// Number of contacts at t = 0.
        contacts: usize,
        /// The binding contact.
        link: Option<Link>,
        /// How the top frequency was found.
        method: Method,
    },
    /// A single contact that may form later: the lightest disk on a wall (`j = None`) or the
    /// two lightest disks.
    SingleContact(Link),
}

/// The prediction for a scene (what `dem check` prints).
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Predicted largest stable dt, s.
    pub max_dt: f64,
    /// The binding limit's detail.
    pub limit: NetworkLimit,
    /// What binds.
    pub binding: Binding,
    /// The limit of the t = 0 network alone (infinite with no contact).
    pub network_dt: f64,
    /// The rule of thumb `2 sqrt(m_min / K_n)`, s: the undamped limit of the lightest disk on
    /// one normal spring, of which codes take a fraction.
    pub rule_of_thumb: f64,
    /// The global-damping accuracy limit `2/alpha`, s.
    pub accuracy_limit: f64,
    /// Contact damping and global damping of the scene.
    pub beta: f64,
    /// Global damping, 1/s.
    pub alpha: f64,
    /// The scene's dashpot method.
    pub damping: Damping,
    /// The kinematic bound of impacts, s ([`impact_dt`]).
    pub impact_dt: f64,
    /// The largest speed a particle may arrive at a wall with, m/s ([`impact_dt`]'s estimate).
    pub fastest_impact: f64,
    /// The restitution of a normal impact at the scene's dt, per contact family, against the
    /// no-tension closed form ([`super::restitution`]); a family whose impact does not end is
    /// left out.
    pub restitution: Vec<Restitution>,
}

/// The kinematic bound of impacts: the kernel's step guard stops a particle that moves more
/// than [`dem_kernel::guard::MAX_STEP_FRACTION`] of its radius in one step, so a disk that
/// falls onto a wall must arrive at `v dt <= r/4`. Estimated per particle from its initial
/// speed plus free fall onto each wall facing against gravity, `v = |v0| + sqrt(2 |g.n| d)`,
/// `d` its gap to that wall, except for a disk supported at t = 0 (resting on such a wall, or
/// on a disk below it that is supported: [`supported`]), which does not fall ([`impact_speeds`]
/// gives these `v`); the bound is the smallest `r/(4 v)` (infinite when nothing moves or falls). A dropped 7.5 mm disk 1 cm above
/// a floor: 0.44 x the spring's limit, where the linear stability limit alone (1x) let such
/// runs stop on the guard from 0.5x.
pub fn impact_dt(p: &Particles, speeds: &[f64]) -> f64 {
    speeds
        .iter()
        .zip(&p.radius)
        .filter(|(v, _)| **v > 0.0)
        .map(|(v, r)| dem_kernel::guard::MAX_STEP_FRACTION * r / v)
        .fold(f64::INFINITY, f64::min)
}

/// The speed particle `i` may arrive at a wall with ([`impact_dt`]): `|v0| + sqrt(2 |g.n| d)`
/// over the walls facing against gravity, or `|v0|` alone for a supported disk, m/s.
fn impact_speed(
    p: &Particles,
    i: usize,
    walls: &[dem_kernel::Wall],
    gravity: Vec2,
    supported: bool,
) -> f64 {
    if supported {
        return p.vel[i].norm();
    }
    let fall = walls
        .iter()
        .filter_map(|w| {
            let towards = -gravity.dot(&w.normal);
            let gap = (w.distance(p.pos[i]) - p.radius[i]).max(0.0);
            (towards > 0.0).then(|| (2.0 * towards * gap).sqrt())
        })
        .fold(0.0, f64::max);
    p.vel[i].norm() + fall
}

/// Every particle's [`impact_speed`], m/s: what [`impact_dt`] bounds and whose largest a
/// failed run's physics is judged by.
fn impact_speeds(
    p: &Particles,
    walls: &[dem_kernel::Wall],
    gravity: Vec2,
    supported: &[bool],
) -> Vec<f64> {
    (0..p.len())
        .map(|i| impact_speed(p, i, walls, gravity, supported[i]))
        .collect()
}

/// Which disks rest at t = 0 on something that holds them against gravity: on a wall facing
/// against it (`pairs` and `on_walls` the overlapping contacts), or on a disk below them (its
/// centre further along gravity) that does, passed up the stack. A disk resting on another
/// disk was treated as falling freely to the floor (the impact warning of a settled stack).
fn supported(
    p: &Particles,
    walls: &[dem_kernel::Wall],
    gravity: Vec2,
    (pairs, on_walls): (&Pairs, &WallContacts),
) -> Vec<bool> {
    let mut held = vec![false; p.len()];
    let mut todo: Vec<usize> = Vec::new();
    for &(w, i) in on_walls {
        if -gravity.dot(&walls[w].normal) > 0.0 && !held[i] {
            held[i] = true;
            todo.push(i);
        }
    }
    // Each disk's partners above it: those it holds up when it is held.
    let mut above: Vec<Vec<u32>> = vec![Vec::new(); p.len()];
    for &(i, j) in pairs {
        let (a, b) = (i as usize, j as usize);
        let along = (p.pos[b] - p.pos[a]).dot(&gravity);
        if along > 0.0 {
            above[b].push(i);
        } else if along < 0.0 {
            above[a].push(j);
        }
    }
    while let Some(k) = todo.pop() {
        for &u in &above[k] {
            let u = u as usize;
            if !held[u] {
                held[u] = true;
                todo.push(u);
            }
        }
    }
    held
}

/// Disk pairs `(i, j)` as the cell search gives them (8 bytes a pair).
type Pairs = Vec<(u32, u32)>;

/// Wall contacts `(wall, i)`.
type WallContacts = Vec<(usize, usize)>;

/// The pairs overlapping at the current positions (the cell search's candidates, kept in
/// place) and the wall contacts.
fn contacts_now(p: &Particles, walls: &[dem_kernel::Wall]) -> (Pairs, WallContacts) {
    let mut pairs = Vec::new();
    if p.len() > 1 {
        Nbs::new().candidates(&p.pos, &p.radius, &mut pairs);
    }
    pairs.retain(|&(i, j)| {
        let (i, j) = (i as usize, j as usize);
        let d2 = (p.pos[j] - p.pos[i]).norm_squared();
        let reach = p.radius[i] + p.radius[j];
        d2 < reach * reach && d2 > 0.0
    });
    let mut on_walls = Vec::new();
    for (w, wall) in walls.iter().enumerate() {
        for i in 0..p.len() {
            if wall.distance(p.pos[i]) < p.radius[i] {
                on_walls.push((w, i));
            }
        }
    }
    (pairs, on_walls)
}

/// The prediction for `scene` at t = 0 (module doc).
pub fn predict_scene(scene: &Scene) -> Prediction {
    let setup = scene.setup();
    let (p, m) = (&setup.particles, &setup.material);
    let kt = if scene.composition().friction {
        m.kt
    } else {
        0.0
    };
    let (pairs, on_walls) = contacts_now(p, &setup.walls);
    let held = supported(p, &setup.walls, setup.gravity, (&pairs, &on_walls));
    let speeds = impact_speeds(p, &setup.walls, setup.gravity, &held);
    let contacts = pairs.len() + on_walls.len();
    let pairs = pairs.into_iter().map(|(i, j)| (i as usize, j as usize));
    let network = Network::from_contacts(p, &setup.walls, pairs, on_walls, m.kn, kt);
    let damping = setup.options.damping;
    let net = network_limit(&network, m.beta, m.alpha, damping);
    // Its links (40 bytes per contact) are not held beside what follows.
    drop(network);
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p.mass[a].total_cmp(&p.mass[b]).then(a.cmp(&b)));
    let mut singles = Vec::new();
    if !setup.walls.is_empty() {
        singles.push(Link {
            i: order[0],
            j: None,
            n: Vec2::new(0.0, -1.0),
        });
    }
    if p.len() > 1 {
        singles.push(Link {
            i: order[0],
            j: Some(order[1]),
            n: Vec2::new(1.0, 0.0),
        });
    }
    let mut best = (
        net.clone(),
        Binding::Network {
            contacts,
            link: net.spectrum.binding,
            method: net.spectrum.method,
        },
    );
    for link in singles {
        let single = network_limit(
            &Network::new(p, vec![link], m.kn, kt),
            m.beta,
            m.alpha,
            damping,
        );
        if single.max_dt < best.0.max_dt {
            best = (single, Binding::SingleContact(link));
        }
    }
    let m_min = p.mass[order[0]];
    Prediction {
        max_dt: best.0.max_dt,
        limit: best.0,
        binding: best.1,
        network_dt: net.max_dt,
        rule_of_thumb: 2.0 * (m_min / m.kn).sqrt(),
        accuracy_limit: global_damping_accuracy_limit(m.alpha),
        beta: m.beta,
        alpha: m.alpha,
        damping,
        impact_dt: impact_dt(p, &speeds),
        fastest_impact: speeds.iter().copied().fold(0.0, f64::max),
        restitution: families(&p.mass, &p.radius, !setup.walls.is_empty())
            .into_iter()
            .filter_map(|bodies| restitution(m, setup.options, bodies, setup.dt))
            .collect(),
    }
}

impl Prediction {
    /// The time step to retry an unstable run with: [`SAFETY_FACTOR`] x the prediction, and
    /// within the global-damping accuracy limit and the kinematic bound of impacts.
    pub fn suggested_dt(&self) -> f64 {
        SAFETY_FACTOR * self.max_dt.min(self.accuracy_limit).min(self.impact_dt)
    }

    /// Why no time step can run the scene, if none can: its suggested dt is not a positive
    /// normal number (a stiffness or a speed so large that the limit underflows to 0, as
    /// `kn = 1e308` or `vx = 1e308` gave): then `dem check` and `dem run` refuse it as bad
    /// input instead of suggesting dt = 0.
    pub fn unresolvable(&self) -> Option<String> {
        let dt = self.suggested_dt();
        (!(dt.is_normal() && dt > 0.0)).then(|| {
            format!(
                "no time step can run this scene: its predicted stable limit is {:e} s and \
                 its impact bound {:e} s (the stiffness material.kn and the particles' speeds \
                 leave no positive step); give a softer kn or slower particles",
                self.max_dt, self.impact_dt
            )
        })
    }

    /// The warning for a scene whose dt exceeds the prediction, if it does, before its run.
    pub fn warning(&self, dt: f64) -> Option<String> {
        self.limit_warning(
            dt,
            "the linearised step grows there, so the run is expected to blow up",
        )
    }

    /// [`Self::warning`] with `outcome` said of the run: what it expects before the run, what
    /// happened after one that finished.
    fn limit_warning(&self, dt: f64, outcome: &str) -> Option<String> {
        (dt > self.max_dt).then(|| {
            format!(
                "time.dt = {dt} s exceeds the predicted stable limit {} s of its dashpot \
                 method (damping = \"{}\") for persistent contacts ({:.3}x): {outcome} \
                 (suggested dt = {} s)",
                self.max_dt,
                self.damping.name(),
                dt / self.max_dt,
                self.suggested_dt()
            )
        })
    }

    /// The warnings of a run that finished (reached t_end, exit 0): [`Self::warnings`], but a
    /// dt beyond the limit is said to have stayed bounded, not to be expected to blow up (a
    /// no-tension contact whose dashpot overshoots lets go instead of pulling, which bounds
    /// it; or the contacts that bind did not persist).
    pub fn warnings_of_finished_run(&self, dt: f64) -> Vec<String> {
        let mut out = self.warnings(dt);
        if let Some(w) = self.limit_warning(
            dt,
            "this run stayed bounded to its end nonetheless (a no-tension contact whose \
             dashpot overshoots lets go instead of pulling, or the binding contacts did not \
             persist): bounded, but its transients are not verified",
        ) {
            out[0] = w;
        }
        out
    }

    /// `z = c dT / m` of the binding mode at `dt`: `(beta omega^2 + alpha) dT` for the implicit
    /// methods, `beta omega^2 dT` for the lagged one (whose alpha is centred apart).
    pub fn dashpot_z(&self, dt: f64) -> f64 {
        let w = self.limit.omega;
        let alpha = if self.damping == Damping::Lagged {
            0.0
        } else {
            self.alpha
        };
        (self.beta * w * w + alpha) * dt
    }

    /// Every warning about `dt`: beyond the stable limit ([`Self::warning`]), and the accuracy
    /// limits below it, where a run stays bounded but leaves the exact behaviour: the dashpot
    /// factor negative ([`overshoot_z`]), the global damping's centred factor negative
    /// (`alpha dT > 2`, lagged and trapezoidal), the spring under-resolved
    /// ([`RESOLVED_OMEGA_DT`]). What `dem check` prints and `dem run` writes into
    /// `summary.json`'s `warnings`.
    pub fn warnings(&self, dt: f64) -> Vec<String> {
        let mut out: Vec<String> = self.warning(dt).into_iter().collect();
        let name = self.damping.name();
        let z = self.dashpot_z(dt);
        if z > overshoot_z(self.damping) {
            let r = dashpot_factor(self.damping, z);
            out.push(format!(
                "c dT / m = {} in the stiffest mode: the {name} dashpot's factor per step is \
                 {} (exact e^-z = {}), so relative velocities in that mode flip sign every step \
                 instead of dying out and a no-tension contact can let go early: its transients \
                 (impacts, rebounds, the path to rest) are bounded but wrong, while a state at \
                 rest, where no velocity is left to flip, is not moved by it (scheme = \
                 \"second_order\" keeps the factor positive; or dt <= {} s)",
                sig(z, 3),
                sig(r, 3),
                sig((-z).exp(), 3),
                sig(dt * overshoot_z(self.damping) / z, 3)
            ));
        }
        if self.damping != Damping::LStable && dt > self.accuracy_limit {
            out.push(format!(
                "alpha dT = {} > 2: the centred global damping flips the velocity sign every \
                 step (bounded but wrong; dt <= {} s)",
                sig(self.alpha * dt, 3),
                sig(self.accuracy_limit, 3)
            ));
        }
        if dt > self.impact_dt {
            out.push(format!(
                "a particle falling onto a wall (or moving at its initial speed) would travel \
                 more than a quarter of its radius per step, which the kernel's step guard \
                 stops (too_fast): the impact bound is dt <= {} s",
                sig(self.impact_dt, 3)
            ));
        }
        let w = self.limit.omega * dt;
        if w > RESOLVED_OMEGA_DT {
            out.push(format!(
                "omega dT = {} > {RESOLVED_OMEGA_DT} in the stiffest mode: the contact spring \
                 is resolved by fewer than {:.0} steps per contact, so contact durations and \
                 the network's vibrations are off by several 1e-3 or more (dt <= {} s resolves \
                 it; the restitution of single impacts is measured apart)",
                sig(w, 3),
                std::f64::consts::PI / RESOLVED_OMEGA_DT,
                sig(RESOLVED_OMEGA_DT / self.limit.omega, 3)
            ));
        }
        out.extend(self.restitution.iter().filter_map(|e| e.warning(dt)));
        out
    }

    /// The human-readable detail printed by `dem check` after its first line.
    pub fn detail(&self, dt: f64) -> String {
        let l = &self.limit;
        let binds = match &self.binding {
            Binding::Network {
                contacts,
                link,
                method,
            } => {
                let how = match method {
                    Method::Dense => "dense eigenvalues",
                    Method::Gershgorin => "Gershgorin upper bound on omega",
                };
                format!(
                    "binding: top mode of the t = 0 contact network ({contacts} contacts, {} \
                     dof, {how}); largest strain-energy share in {}",
                    l.spectrum.dof,
                    link.map_or("-".to_string(), describe)
                )
            }
            Binding::SingleContact(link) => format!(
                "binding: a single contact that may form later, {} (t = 0 network limit: {} s)",
                describe(*link),
                self.network_dt
            ),
        };
        let mut s = format!(
            "{binds}\nomega = {} rad/s, zeta (contact dashpot, beta omega/2) = {}, zeta (with \
             global damping) = {}\n",
            l.omega, l.zeta_dashpot, l.zeta_total
        );
        s += &format!(
            "limit ({}): {}\nrule of thumb 2 sqrt(m_min/k_n) = {} s \
             (prediction = {:.4} of it)\naccuracy limit of global damping 2/alpha = {} s \
             (alpha = {} 1/s; beyond it velocities flip sign every step)\nscene dt = {dt} s \
             = {:.4} of the prediction; suggested dt = {} s (safety factor {SAFETY_FACTOR})\n",
            self.damping.name(),
            match self.damping {
                Damping::Lagged => {
                    "dt < (2/omega)(sqrt(1 + zeta^2) - zeta) with the dashpot's zeta; global \
                     damping (centred) does not move it"
                }
                Damping::Trapezoidal => {
                    "dt < 2/omega, the spring's own limit, whatever the damping (implicit \
                     dashpots and global damping)"
                }
                Damping::LStable => {
                    "dt < 2/omega, the spring's own limit: the damped limit (the root of \
                     2 (1 + R(z)) = Phi(z) (omega dT)^2, dem_oracles::amplification) is never \
                     below it, and its growth with the damping is not counted on"
                }
            },
            self.rule_of_thumb,
            self.max_dt / self.rule_of_thumb,
            self.accuracy_limit,
            self.alpha,
            dt / self.max_dt,
            self.suggested_dt()
        );
        s += "the limit is that of persistent contacts (their linearised step); contacts that \
              open and close are judged by the restitution of one impact per contact family \
              (frictionless, no gravity or global damping, the worst of five moments of touch \
              within a step) against the no-tension closed form, where e > 1 is energy an \
              impact adds:\n";
        for e in &self.restitution {
            s += &format!(
                "impact restitution ({}, m* = {} kg): e = {} at dt (largest {}), closed form \
                 {}, error {}; c dT / m* = {}, omega dT = {}\n",
                e.bodies.family.name(),
                sig(e.bodies.reduced_mass(), 4),
                sig(e.at_dt, 6),
                sig(e.largest, 6),
                sig(e.exact, 6),
                sig(e.error(), 2),
                sig(e.z, 3),
                sig(e.omega_dt, 3)
            );
        }
        for w in self.warnings(dt) {
            s += &format!("warning: {w}\n");
        }
        s
    }
}

fn describe(link: Link) -> String {
    match link.j {
        Some(j) => format!("contact particles[{}]-particles[{j}]", link.i),
        None => format!("contact of particles[{}] with a wall", link.i),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_oracles::discrete::LinearRecurrence;

    fn oracle(omega: f64, beta: f64) -> f64 {
        let omega2 = omega * omega;
        LinearRecurrence {
            omega2,
            c_over_m: beta * omega2,
            alpha: 0.0,
            f_over_m: 0.0,
            dt: 1.0,
        }
        .max_stable_dt()
    }

    #[test]
    fn mode_limit_is_the_oracle_limit_and_stays_positive_when_over_damped() {
        let omega = 210.26;
        for beta in [0.0, 1e-3, 0.15, 10.0] {
            let (a, b) = (mode_limit(omega, beta), oracle(omega, beta));
            assert!((a - b).abs() <= 1e-14 * b, "beta {beta}: {a} vs {b}");
        }
        // zeta = 1e9: the limit is 1/(zeta omega) to 1e-9 relative (the cancelling form
        // sqrt(1 + zeta^2) - zeta gives 0 here).
        let zeta = 1e9;
        let dt = mode_limit(omega, 2.0 * zeta / omega);
        assert!((dt * zeta * omega - 1.0).abs() < 1e-9, "{dt}");
        assert_eq!(2.0 * ((1.0f64 + zeta * zeta).sqrt() - zeta), 0.0);
        // beta omega^2 overflows f64: the oracle's form gives 0, the limit is still positive.
        let beta = 1e300;
        assert_eq!(oracle(omega, beta), 0.0);
        let dt = mode_limit(omega, beta);
        assert!(
            dt > 0.0 && (dt * 0.5 * beta * omega * omega - 1.0).abs() < 1e-9,
            "{dt}"
        );
    }
}
