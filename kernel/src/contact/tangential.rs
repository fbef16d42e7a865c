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
/// What F_t and D_t become when the limit binds, on which the thesis is silent, follows the
/// sliding contact of Cundall and Strack here: the total is set to the limit with the sign of the
/// trial total, carried entirely by the spring (`F_t = +-limit`, which is also the new history),
/// and the tangential dashpot acts only while the contact sticks. The friction loss of the step
/// is the limit force times the slip the spring could not take, `F_t (F_t,trial - F_t) / K_t`.
/// (The drop of elastic energy `(F_t,trial^2 - F_t^2) / (2 K_t)` exceeds it by
/// `(F_t,trial - F_t)^2 / (2 K_t)`, a first-order artefact of the trial stretch.)
///
/// Known defect: when the dashpot, not the spring, carries the total over the limit (the usual
/// case at the thesis's beta = 0.15 s), the spring is loaded up to the limit or reversed, and
/// stored energy appears that no force did work for; the loss above is then negative. See
/// [`DissipativeCoulomb`] for a split that cannot gain energy.
#[derive(Clone, Copy, Debug, Default)]
pub struct Coulomb;

impl TangentialLaw for Coulomb {
    const ACTIVE: bool = true;

    #[inline(always)]
    fn limit(phys: &ContactPhysics, f_t: f64, d_t: f64, normal: f64) -> TangentialForce {
        coulomb_limit(phys, f_t, d_t, normal, |cap, total| {
            (cap.copysign(total), 0.0)
        })
    }
}

/// The Coulomb limit of thesis 3.5, `|F_t + D_t| <= |F_n + D_n| tan(phi) + c`: the trial forces
/// while it holds, else the sliding forces `split(cap, total) = (spring, dashpot)`. The friction
/// work of a sliding step is the spring force times the slip the spring could not take,
/// `F_t (F_t,trial - F_t) / K_t`.
#[inline(always)]
fn coulomb_limit(
    phys: &ContactPhysics,
    f_t: f64,
    d_t: f64,
    normal: f64,
    split: impl FnOnce(f64, f64) -> (f64, f64),
) -> TangentialForce {
    let cap = phys.coulomb_cap(normal);
    let total = f_t + d_t;
    if total.abs() <= cap {
        return TangentialForce {
            spring: f_t,
            dashpot: d_t,
            slip_loss: 0.0,
            sliding: false,
        };
    }
    let (spring, dashpot) = split(cap, total);
    let loss = if phys.kt > 0.0 {
        spring * (f_t - spring) / phys.kt
    } else {
        0.0
    };
    TangentialForce {
        spring,
        dashpot,
        slip_loss: loss,
        sliding: true,
    }
}

/// The Coulomb limit of [`Coulomb`] with an energy-consistent split of the sliding force.
///
/// The total is capped as in [`Coulomb`] (`s cap`, `s` the sign of the trial total), but the
/// spring only gives up load: `F_t = F_t,trial` clamped to `[-cap, cap]` (also the new
/// history), and the dashpot carries the rest, `D_t = s cap - F_t`. Then the spring never gains
/// energy by sliding and the dashpot part is dissipative in each case: spring-dominated
/// (`|F_t,trial| > cap`, same sign as the total) gives `D_t = 0`; otherwise the trial dashpot
/// `D_t,trial = total - F_t,trial` has the sign `s` and `|s cap - F_t| < |D_t,trial|`.
/// The friction loss is `F_t (F_t,trial - F_t) / K_t >= 0`, as in [`Coulomb`].
///
/// Section 3.5 is silent on the split; this is the one the scene files, the packings and the
/// slope study use ([`Coulomb`] stays selectable). In a CLI fuzz of 300 scenes it removed 4
/// of the 5 energy-guard stops below the predicted dt that [`Coulomb`] shows.
#[derive(Clone, Copy, Debug, Default)]
pub struct DissipativeCoulomb;

impl TangentialLaw for DissipativeCoulomb {
    const ACTIVE: bool = true;

    #[inline(always)]
    fn limit(phys: &ContactPhysics, f_t: f64, d_t: f64, normal: f64) -> TangentialForce {
        coulomb_limit(phys, f_t, d_t, normal, |cap, total| {
            // max/min rather than clamp: a NaN cap must not panic (the guards report it).
            let spring = f_t.max(-cap).min(cap);
            (spring, cap.copysign(total) - spring)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Material;

    /// Over a grid of trial springs and dashpots around the limit: the total is capped, the
    /// spring never grows, the dashpot part has the trial dashpot's sign and is no larger,
    /// and the slip loss is not negative. [`Coulomb`] fails the spring and loss parts.
    #[test]
    fn dissipative_split_never_gains_energy() {
        let phys = Material::table_4_1().contact_physics();
        let normal: f64 = -0.05;
        let cap = phys.coulomb_cap(normal);
        let values = [-3.0, -1.5, -1.0, -0.5, -0.1, 0.0, 0.1, 0.5, 1.0, 1.5, 3.0].map(|x| x * cap);
        let mut coulomb_gains = 0;
        for &f_t in &values {
            for &d_t in &values {
                let f = DissipativeCoulomb::limit(&phys, f_t, d_t, normal);
                let total = f.spring + f.dashpot;
                assert!(
                    total.abs() <= cap * (1.0 + 1e-15) + 1e-300,
                    "{f_t} {d_t}: {f:?}"
                );
                assert!(
                    f.spring.abs() <= f_t.abs(),
                    "{f_t} {d_t}: spring grew {f:?}"
                );
                assert!(f.dashpot * d_t >= 0.0, "{f_t} {d_t}: dashpot sign {f:?}");
                assert!(
                    f.dashpot.abs() <= d_t.abs() * (1.0 + 1e-15),
                    "{f_t} {d_t}: {f:?}"
                );
                assert!(f.slip_loss >= 0.0, "{f_t} {d_t}: loss {f:?}");
                let c = Coulomb::limit(&phys, f_t, d_t, normal);
                assert_eq!(c.sliding, f.sliding);
                assert!((c.spring + c.dashpot - total).abs() <= 1e-15 * cap);
                coulomb_gains += (c.spring.abs() > f_t.abs()) as usize;
            }
        }
        assert!(
            coulomb_gains > 0,
            "the grid must contain the cases Coulomb gets wrong"
        );
    }
}
