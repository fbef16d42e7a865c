//! The Cundall–Strack contact law of thesis section 3.5, as a pure function of geometry,
//! physics and history.
//!
//! Sign convention of the thesis: forces are those on body i, `F = F_n n + F_t t`; a compressed
//! contact has `F_n < 0`. With relative velocities of j with respect to i,
//!
//! - `dV_n = (V(j) - V(i)) . n`, `dV_t = (V(j) - V(i)) . t + omega(i) r(i) + omega(j) r(j)`,
//! - springs, incremental: `F_n = F^T . n + K_n dV_n dT`, `F_t = F^T . t + K_t dV_t dT`,
//! - dashpots: `D_n = beta K_n dV_n`, `D_t = beta K_t dV_t`,
//! - no tension: the total normal force `F_n + D_n` is clamped so it never pulls (never > 0);
//!   the contact and its spring history stay (a reading of the thesis, which is silent);
//!   under [`crate::NormalLaw::DashpotPulls`] it is not clamped (the dashpot pulls while the
//!   disks overlap, the thesis's analytic model of 5.1),
//! - Coulomb: `|F_t + D_t| <= |F_n + D_n| tan(phi) + c` (see [`TangentialLaw`]),
//! - torque on i: `-(F_t + D_t) r(i)`; on j: `-(F_t + D_t) r(j)`.
//!
//! The velocities are the latest half-step values `V^{T - dT/2}`, so the dashpot reads the
//! velocity lagged by half a step (the thesis reading of section 3.7).

use super::relative::RelativeVelocity;
use super::store::SpringHistory;
use super::tangential::TangentialLaw;
use super::ContactGeometry;
use crate::material::ContactPhysics;
use crate::scheme::{HistoryUpdate, Onset};

/// The applied contact force on body i, split into its spring and dashpot parts.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactForces {
    /// Applied normal spring force on i along n.
    pub spring_n: f64,
    /// Applied tangential spring force on i along t.
    pub spring_t: f64,
    /// Applied normal dashpot force on i along n.
    pub dashpot_n: f64,
    /// Applied tangential dashpot force on i along t.
    pub dashpot_t: f64,
    /// Elastic energy the tangential spring lost by sliding this step, J.
    pub slip_loss: f64,
    /// Whether the no-tension clamp acted (the total normal force would have pulled).
    pub clamped: bool,
    /// Whether the contact slides (the Coulomb limit binds; the tangential dashpot is off).
    pub sliding: bool,
}

impl ContactForces {
    /// Total normal force on i along n.
    #[inline(always)]
    pub fn normal(&self) -> f64 {
        self.spring_n + self.dashpot_n
    }

    /// Total tangential force on i along t.
    #[inline(always)]
    pub fn tangential(&self) -> f64 {
        self.spring_t + self.dashpot_t
    }
}

/// The trial springs of a contact before the no-tension and Coulomb limits: the previous
/// history carried onto the current normal and tangent plus the increment `K dV dT`.
///
/// `previous` is the history of the last step (`None` for a contact that starts now);
/// `increment_dt` is the time over which `dv` moved the bodies since the history was written
/// (dT, or 0 on the very first step, where the history of contacts present at t = 0 already
/// describes the initial positions). A contact that starts now starts from zero, so its first
/// increment includes the gap closed during the step (the thesis's onset), unless `onset` is
/// [`Onset::Overlap`], which starts the normal spring at `-K_n overlap` and the tangential one
/// at `K_t dV_t` times the time since the touch ([`since_touch`]) instead.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn trial_springs<T: TangentialLaw>(
    phys: &ContactPhysics,
    geo: &ContactGeometry,
    dv: RelativeVelocity,
    previous: Option<SpringHistory>,
    increment_dt: f64,
    update: HistoryUpdate,
    onset: Onset,
) -> (f64, f64) {
    match previous {
        None if onset == Onset::Overlap => {
            let f_t = if T::ACTIVE {
                phys.kt * dv.tangential * since_touch(geo.overlap, dv.normal, increment_dt)
            } else {
                0.0
            };
            (-phys.kn * geo.overlap, f_t)
        }
        None => (
            phys.kn * dv.normal * increment_dt,
            if T::ACTIVE {
                phys.kt * dv.tangential * increment_dt
            } else {
                0.0
            },
        ),
        Some(h) => {
            let (old_n, old_t) = carried_components::<T>(&h, geo, update);
            let f_t = if T::ACTIVE {
                old_t + phys.kt * dv.tangential * increment_dt
            } else {
                0.0
            };
            (old_n + phys.kn * dv.normal * increment_dt, f_t)
        }
    }
}

/// The time since a contact first detected with `overlap` while closing at `dv_n < 0` began:
/// `overlap / |dV_n|` (the normal displacement's linear estimate, the one that starts the
/// normal spring at `-K_n overlap`), at most the increment `dt` it moved over. A new contact's
/// tangential spring `K_t dV_t` times it is the tangential displacement since the touch, so
/// both springs start from the same moment: a whole step's `K_t dV_t dT` instead makes the
/// onset of a sticking contact a first-order error in proportion to where in the step the
/// touch fell (the v_x error of an oblique impact that sticks fell 10x per decade of dt;
/// `kernel/tests/tangential_onset.rs`). A contact met while not closing has no estimate and
/// takes the whole increment.
#[inline(always)]
pub fn since_touch(overlap: f64, dv_n: f64, dt: f64) -> f64 {
    if dv_n < 0.0 {
        (overlap / -dv_n).min(dt)
    } else {
        dt
    }
}

/// The applied forces from the trial springs and the dashpots at relative velocity `dv`, with
/// the no-tension clamp on the total normal force and the Coulomb limit (module doc).
#[inline(always)]
pub fn limits<T: TangentialLaw>(
    phys: &ContactPhysics,
    f_n: f64,
    f_t: f64,
    dv: RelativeVelocity,
) -> ContactForces {
    let d_n = phys.cn * dv.normal;
    // No tension: the total normal force on i never points from i to j (unless it may pull).
    let clamped = !phys.pulls && f_n + d_n > 0.0;
    let (spring_n, dashpot_n) = if clamped { (0.0, 0.0) } else { (f_n, d_n) };
    let tangential = T::limit(phys, f_t, phys.ct * dv.tangential, spring_n + dashpot_n);
    ContactForces {
        spring_n,
        spring_t: tangential.spring,
        dashpot_n,
        dashpot_t: tangential.dashpot,
        slip_loss: tangential.slip_loss,
        clamped,
        sliding: tangential.sliding,
    }
}

/// One contact resolved from its previous history: the trial springs and the applied forces.
/// What the serial and the threaded contact pass of the kernel, the implicit scheme's first
/// status guess and the unit tests all compute, with [`resolve`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolved {
    /// Trial normal spring force, before the no-tension clamp: the new history's `f_n`.
    pub f_n: f64,
    /// Trial tangential spring force, before the Coulomb limit.
    pub f_t: f64,
    /// The applied forces (the dashpots at the relative velocity passed to [`resolve`]).
    pub forces: ContactForces,
}

impl Resolved {
    /// The spring history the contact carries into the next step: the trial normal spring
    /// (kept even when the clamp acts) and the applied tangential spring, on the current normal.
    #[inline(always)]
    pub fn history(&self, geo: &ContactGeometry) -> SpringHistory {
        SpringHistory {
            f_n: self.f_n,
            f_t: self.forces.spring_t,
            n: geo.n,
        }
    }
}

/// Resolves one contact: [`trial_springs`] then [`limits`], the dashpots reading `dv` (the
/// explicit thesis scheme: the same lagged velocity as the spring increment).
#[inline(always)]
pub fn resolve<T: TangentialLaw>(
    phys: &ContactPhysics,
    geo: &ContactGeometry,
    dv: RelativeVelocity,
    previous: Option<SpringHistory>,
    increment_dt: f64,
    update: HistoryUpdate,
    onset: Onset,
) -> Resolved {
    let (f_n, f_t) = trial_springs::<T>(phys, geo, dv, previous, increment_dt, update, onset);
    Resolved {
        f_n,
        f_t,
        forces: limits::<T>(phys, f_n, f_t, dv),
    }
}

/// The stored energy the history gains by being carried onto the current frame, J:
/// `(F_n'^2 - F_n^2) / (2 K_n) + (F_t'^2 - F_t^2) / (2 K_t)` with `(F_n', F_t')` the carried
/// components. Zero for [`HistoryUpdate::Rotate`]; for [`HistoryUpdate::Project`] the turn
/// `dtheta` of the normal moves force between the two springs, to first order
/// `F_n F_t dtheta (1/K_t - 1/K_n)`, which no force works for (with `K_t != K_n` the carried
/// spring is not conservative). The energy ledger records it.
#[inline(always)]
pub fn carried_energy<T: TangentialLaw>(
    phys: &ContactPhysics,
    h: &SpringHistory,
    geo: &ContactGeometry,
    update: HistoryUpdate,
) -> f64 {
    carried_change::<T>(h, geo, update).energy(phys)
}

/// What carrying a history onto the current frame changes: `F_n'^2 - F_n^2` and
/// `F_t'^2 - F_t^2`, N^2 (zero for [`HistoryUpdate::Rotate`]). Kept apart from the
/// stiffnesses so a ledger can sum the changes of many contacts and divide once
/// ([`CarriedChange::energy`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CarriedChange {
    /// `F_n'^2 - F_n^2`, N^2.
    pub normal: f64,
    /// `F_t'^2 - F_t^2`, N^2.
    pub tangential: f64,
}

impl CarriedChange {
    /// The stored energy of the change, `normal / (2 K_n) + tangential / (2 K_t)`, J
    /// (no tangential term without a tangential spring).
    #[inline(always)]
    pub fn energy(&self, phys: &ContactPhysics) -> f64 {
        let normal = 0.5 * self.normal / phys.kn;
        let tangential = if phys.kt > 0.0 {
            0.5 * self.tangential / phys.kt
        } else {
            0.0
        };
        normal + tangential
    }

    /// The sum of two changes.
    #[inline(always)]
    pub fn add(&mut self, other: CarriedChange) {
        self.normal += other.normal;
        self.tangential += other.tangential;
    }
}

/// The change [`carried_energy`] reads: history `h` carried onto the frame of `geo`.
#[inline(always)]
pub fn carried_change<T: TangentialLaw>(
    h: &SpringHistory,
    geo: &ContactGeometry,
    update: HistoryUpdate,
) -> CarriedChange {
    if update == HistoryUpdate::Rotate {
        return CarriedChange::default();
    }
    let (n, t) = carried_components::<T>(h, geo, update);
    CarriedChange {
        normal: n * n - h.f_n * h.f_n,
        tangential: t * t - h.f_t * h.f_t,
    }
}

/// The previous spring force re-expressed on the current normal and tangent.
#[inline(always)]
fn carried_components<T: TangentialLaw>(
    h: &SpringHistory,
    geo: &ContactGeometry,
    update: HistoryUpdate,
) -> (f64, f64) {
    match update {
        HistoryUpdate::Rotate => (h.f_n, h.f_t),
        HistoryUpdate::Project => {
            let old = h.n * h.f_n + crate::math::tangent_of(h.n) * h.f_t;
            let t_part = if T::ACTIVE { old.dot(&geo.t) } else { 0.0 };
            (old.dot(&geo.n), t_part)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::{Coulomb, Frictionless};
    use crate::material::Material;
    use crate::math::Vec2;

    /// The time since the touch is the overlap over the closing speed, at most the increment,
    /// and the whole increment where the bodies do not close.
    #[test]
    fn since_touch_is_the_overlap_over_the_closing_speed() {
        assert_eq!(since_touch(1e-6, -0.5, 1e-4), 2e-6);
        assert_eq!(since_touch(1e-4, -0.1, 1e-4), 1e-4);
        assert_eq!(since_touch(1e-6, 0.0, 1e-4), 1e-4);
        assert_eq!(since_touch(1e-6, -0.1, 0.0), 0.0);
    }

    fn geo() -> ContactGeometry {
        ContactGeometry::disks(Vec2::zeros(), 0.01, Vec2::new(0.019, 0.0), 0.01).unwrap()
    }

    #[test]
    fn new_contact_spring_starts_from_the_step_increment() {
        let phys = Material::table_4_1().contact_physics();
        let dv = RelativeVelocity {
            normal: -0.01,
            tangential: 0.0,
        };
        let res_h = resolve::<Frictionless>(
            &phys,
            &geo(),
            dv,
            None,
            1e-4,
            HistoryUpdate::Project,
            Onset::Increment,
        );
        let (f, h) = (res_h.forces, res_h.history(&geo()));
        assert_eq!(h.f_n, phys.kn * -0.01 * 1e-4);
        assert_eq!(f.dashpot_n, phys.cn * -0.01);
        assert_eq!(f.normal(), h.f_n + phys.cn * -0.01);
    }

    #[test]
    fn total_normal_force_never_pulls_and_history_is_kept() {
        let phys = Material::table_4_1().contact_physics();
        let prev = SpringHistory {
            f_n: -1e-3,
            f_t: 0.0,
            n: geo().n,
        };
        // Separating fast: the dashpot pulls more than the spring pushes.
        let dv = RelativeVelocity {
            normal: 0.1,
            tangential: 0.0,
        };
        let res_h = resolve::<Frictionless>(
            &phys,
            &geo(),
            dv,
            Some(prev),
            1e-6,
            HistoryUpdate::Project,
            Onset::Increment,
        );
        let (f, h) = (res_h.forces, res_h.history(&geo()));
        assert_eq!(f.normal(), 0.0);
        assert!(h.f_n < 0.0 && (h.f_n - (-1e-3 + phys.kn * 0.1 * 1e-6)).abs() < 1e-18);
    }

    #[test]
    fn coulomb_cap_binds_on_the_total_and_reports_the_spring_energy_lost() {
        let mut m = Material::table_4_1();
        m.beta = 0.0;
        let phys = m.contact_physics();
        let prev = SpringHistory {
            f_n: -0.1,
            f_t: 0.2,
            n: geo().n,
        };
        let dv = RelativeVelocity {
            normal: 0.0,
            tangential: 1.0,
        };
        let res_h = resolve::<Coulomb>(
            &phys,
            &geo(),
            dv,
            Some(prev),
            1e-3,
            HistoryUpdate::Project,
            Onset::Increment,
        );
        let (f, h) = (res_h.forces, res_h.history(&geo()));
        let cap = 0.1 * phys.tan_phi;
        assert!((f.tangential() - cap).abs() < 1e-15);
        assert_eq!(h.f_t, f.spring_t);
        let trial = 0.2 + phys.kt * 1e-3;
        assert!((f.slip_loss - cap * (trial - cap) / phys.kt).abs() < 1e-15);
    }

    #[test]
    fn projection_shrinks_a_turned_normal_force_by_the_cosine_rotation_keeps_it() {
        let phys = Material::table_4_1().contact_physics();
        let angle: f64 = 0.1;
        let prev = SpringHistory {
            f_n: -1.0,
            f_t: 0.0,
            n: Vec2::new(angle.cos(), -angle.sin()),
        };
        let dv = RelativeVelocity {
            normal: 0.0,
            tangential: 0.0,
        };
        let res_p = resolve::<Coulomb>(
            &phys,
            &geo(),
            dv,
            Some(prev),
            1e-6,
            HistoryUpdate::Project,
            Onset::Increment,
        );
        let (_, p) = (res_p.forces, res_p.history(&geo()));
        let res_r = resolve::<Coulomb>(
            &phys,
            &geo(),
            dv,
            Some(prev),
            1e-6,
            HistoryUpdate::Rotate,
            Onset::Increment,
        );
        let (_, r) = (res_r.forces, res_r.history(&geo()));
        assert!((p.f_n + angle.cos()).abs() < 1e-15 && (p.f_t.abs() - angle.sin()).abs() < 1e-15);
        assert_eq!((r.f_n, r.f_t), (-1.0, 0.0));
    }

    /// The carried energy is the stored energy of the carried components minus that of the
    /// history (here: the -1 N normal force turned by 0.1 rad), and to first order in a small
    /// turn `F_n F_t dtheta (1/K_t - 1/K_n)` up to the sign of the turn; zero when rotating.
    #[test]
    fn carried_energy_is_the_stored_energy_the_turn_moves_between_the_springs() {
        let phys = Material::table_4_1().contact_physics();
        let turned = |angle: f64, f_t: f64| SpringHistory {
            f_n: -1.0,
            f_t,
            n: Vec2::new(angle.cos(), -angle.sin()),
        };
        let e = |h: &SpringHistory, u| carried_energy::<Coulomb>(&phys, h, &geo(), u);
        let angle: f64 = 0.1;
        let expected =
            0.5 * (angle.cos().powi(2) - 1.0) / phys.kn + 0.5 * angle.sin().powi(2) / phys.kt;
        assert!((e(&turned(angle, 0.0), HistoryUpdate::Project) - expected).abs() < 1e-15);
        assert_eq!(e(&turned(angle, 0.3), HistoryUpdate::Rotate), 0.0);
        let small = 1e-6;
        let first_order = 1.0 * 0.3 * small * (1.0 / phys.kt - 1.0 / phys.kn);
        let got = e(&turned(small, 0.3), HistoryUpdate::Project);
        assert!(
            (got.abs() - first_order).abs() < 1e-3 * first_order,
            "{got} vs {first_order}"
        );
    }
}
