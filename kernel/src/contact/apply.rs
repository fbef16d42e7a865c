//! Applying one contact's force and torque to its particles (thesis 3.5): the force
//! `F = F_n n + F_t t` acts on particle i and `-F` on j, and the tangential part turns each,
//! `tau(i, j) = -F_t r(i)` and `tau(j, i) = tau(i, j) r(j) / r(i) = -F_t r(j)` (both disks turn
//! the same way: the tangential force acts at each one's contact point, in opposite
//! directions, on opposite sides). The one place the kernel sums a contact into the
//! per-particle totals: the explicit pass, the implicit scheme's force sum and the energy
//! ledger's accumulators all call it.

use crate::math::Vec2;

/// The other body of a contact: a particle with its index and radius, or a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Other {
    /// Particle `j` of radius `r`.
    Particle(usize, f64),
    /// A rigid wall (takes no force).
    Wall,
}

/// Adds the force `f_n n + f_t t` (`frame` = `(n, t)`, `f` = `(f_n, f_t)`) to `force[i]` and
/// its reaction to the other particle, and the torques `-f_t r` to each (`torque` empty: a
/// frictionless composition, no torques). The two halves are [`load_first`] and
/// [`load_second`], which the threaded pass calls on its own range of particles.
#[inline(always)]
pub fn apply(
    force: &mut [Vec2],
    torque: &mut [f64],
    (i, ri): (usize, f64),
    other: Other,
    (n, t): (Vec2, Vec2),
    (f_n, f_t): (f64, f64),
) {
    let on_i = on_first(n, t, f_n, f_t);
    let turns = !torque.is_empty();
    load_first(&mut force[i], turns.then(|| &mut torque[i]), on_i, f_t, ri);
    if let Other::Particle(j, rj) = other {
        load_second(&mut force[j], turns.then(|| &mut torque[j]), on_i, f_t, rj);
    }
}

/// The force of a contact on its first body i, `f_n n + f_t t` (thesis 3.5).
#[inline(always)]
pub fn on_first(n: Vec2, t: Vec2, f_n: f64, f_t: f64) -> Vec2 {
    n * f_n + t * f_t
}

/// Adds a contact's load on its first body i: the force `on_i` ([`on_first`]) and, with a
/// torque sum, `-f_t r(i)`.
#[inline(always)]
pub fn load_first(force: &mut Vec2, torque: Option<&mut f64>, on_i: Vec2, f_t: f64, ri: f64) {
    *force += on_i;
    if let Some(tau) = torque {
        *tau -= f_t * ri;
    }
}

/// Adds a contact's load on its second particle j: the reaction `-on_i` and, with a torque
/// sum, `-f_t r(j)` (the same sense as on i, 3.5).
#[inline(always)]
pub fn load_second(force: &mut Vec2, torque: Option<&mut f64>, on_i: Vec2, f_t: f64, rj: f64) {
    *force -= on_i;
    if let Some(tau) = torque {
        *tau -= f_t * rj;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair's forces cancel, its torques follow 3.5 (both `-F_t r`, so their ratio is
    /// `r(j) / r(i)`); a wall contact loads particle i only; an empty torque list stays empty.
    #[test]
    fn pair_forces_cancel_and_torques_follow_section_3_5() {
        let (n, t) = (Vec2::new(0.6, 0.8), Vec2::new(-0.8, 0.6));
        let mut force = vec![Vec2::zeros(); 2];
        let mut torque = vec![0.0; 2];
        apply(
            &mut force,
            &mut torque,
            (0, 0.01),
            Other::Particle(1, 0.005),
            (n, t),
            (-2.0, 0.5),
        );
        assert_eq!(force[0] + force[1], Vec2::zeros());
        assert_eq!(force[0], n * -2.0 + t * 0.5);
        assert_eq!(torque, vec![-0.5 * 0.01, -0.5 * 0.005]);
        let mut wall_force = vec![Vec2::zeros(); 2];
        let mut no_torque: Vec<f64> = Vec::new();
        apply(
            &mut wall_force,
            &mut no_torque,
            (1, 0.01),
            Other::Wall,
            (n, t),
            (-2.0, 0.5),
        );
        assert_eq!(wall_force[0], Vec2::zeros());
        assert_eq!(wall_force[1], n * -2.0 + t * 0.5);
        assert!(no_torque.is_empty());
    }
}
