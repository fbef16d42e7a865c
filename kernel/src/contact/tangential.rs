//! Tangential contact laws, chosen at compile time.

use crate::material::ContactPhysics;

/// The applied tangential force of a contact, split into spring and dashpot.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentialForce {
    /// Applied spring force on i along t (also the new history), N.
    pub spring: f64,
    /// Applied dashpot force on i along t, N.
    pub dashpot: f64,
    /// Elastic energy the spring lost by sliding, J.
    pub slip_loss: f64,
    /// Whether the Coulomb limit binds.
    pub sliding: bool,
}

/// A tangential law: how the tangential spring, dashpot and Coulomb limit act.
pub trait TangentialLaw: Copy + Default + Send + Sync + 'static {
    /// Whether the law produces tangential forces at all. When `false` the kernel skips the
    /// tangential relative velocity, the tangential history and the torques.
    const ACTIVE: bool;

    /// Given the trial spring force `f_t` (history plus increment), the trial dashpot `d_t` and
    /// the applied normal force, returns the applied tangential force.
    fn limit(phys: &ContactPhysics, f_t: f64, d_t: f64, normal: f64) -> TangentialForce;
}

/// No tangential force: frictionless contacts, no tangential history, no torque.
#[derive(Clone, Copy, Debug, Default)]
pub struct Frictionless;

impl TangentialLaw for Frictionless {
    const ACTIVE: bool = false;

    #[inline(always)]
    fn limit(_: &ContactPhysics, _: f64, _: f64, _: f64) -> TangentialForce {
        TangentialForce::default()
    }
}

/// Linear tangential spring-dashpot with the Coulomb limit of thesis section 3.5,
/// `|F_t + D_t| <= |F_n + D_n| tan(phi) + c`.
///
/// Where the thesis is silent (what F_t and D_t become when the limit binds) we choose the
/// sliding contact of Cundall and Strack: the total is set to the limit with the sign of the
/// trial total, carried entirely by the spring (`F_t = +-limit`, which is also the new history),
/// and the tangential dashpot acts only while the contact sticks. The friction loss of the step
/// is the limit force times the slip the spring could not take, `F_t (F_t,trial - F_t) / K_t`.
/// (The drop of elastic energy `(F_t,trial^2 - F_t^2) / (2 K_t)` exceeds it by
/// `(F_t,trial - F_t)^2 / (2 K_t)`, a first-order artefact of the trial stretch.)
#[derive(Clone, Copy, Debug, Default)]
pub struct Coulomb;

impl TangentialLaw for Coulomb {
    const ACTIVE: bool = true;

    #[inline(always)]
    fn limit(phys: &ContactPhysics, f_t: f64, d_t: f64, normal: f64) -> TangentialForce {
        let cap = normal.abs() * phys.tan_phi + phys.cohesion;
        let total = f_t + d_t;
        if total.abs() <= cap {
            return TangentialForce {
                spring: f_t,
                dashpot: d_t,
                slip_loss: 0.0,
                sliding: false,
            };
        }
        let sliding = cap.copysign(total);
        // Friction work of the step: the limit force times the slip the spring could not take,
        // (f_t - F_t) / K_t.
        let loss = if phys.kt > 0.0 {
            sliding * (f_t - sliding) / phys.kt
        } else {
            0.0
        };
        TangentialForce {
            spring: sliding,
            dashpot: 0.0,
            slip_loss: loss,
            sliding: true,
        }
    }
}
