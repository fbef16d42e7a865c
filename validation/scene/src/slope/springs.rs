//! Reinforcement springs (thesis section 4.3): linear springs between particle centres that
//! stand for roots.
//!
//! A spring between disks `i` and `j` with rest length `L_0` (their centre distance at t = 0,
//! so the force is zero at the start and "develops over time-steps incrementally") pulls with
//!
//! `T = K_r (L - L_0)`, `L = |P_j - P_i|`, force `+T e` on i and `-T e` on j, `e = (P_j - P_i)/L`,
//!
//! applied at the centres (no torque), as an external force of the step (thesis 3.7's
//! `sum F_E`). The thesis computes it "very similar to the inter-particle normal contact
//! force", i.e. incrementally, `T += K_r dL`; summing the exact length increments `dL` gives
//! the total form above, which we use because it is path-independent (the spring stores exactly
//! `1/2 K_r (L - L_0)^2` and does no net work over a closed path).
//!
//! Choices the thesis leaves open: a root is a cable, so by default the spring resists
//! tension only, `T = K_r max(L - L_0, 0)` ([`SpringLaw::tension_only`]); the alternative that
//! also resists compression is selectable. A breakable spring (K_r = 0.2 K_n) breaks for good
//! at the first step at which the speed of either end, `|V(i)|` or `|V(j)|` (the half-step
//! velocities the step starts from), exceeds the breaking speed (thesis 4.3: "the absolute
//! velocity of either of the connected particles exceeded 2 cm/sec", a limit "arbitrarily
//! selected and ... adjusted based on simulation results"); its stored energy at that moment
//! is booked as the broken-spring loss. The later variant K_r = 100 K_n never breaks.

use dem_kernel::{Particles, Vec2};

/// Speed above which a breakable spring breaks, m/s (thesis 4.3: 2 cm/s).
pub const BREAK_SPEED: f64 = 0.02;

/// The constitutive law shared by a run's springs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpringLaw {
    /// Stiffness K_r, N/m.
    pub k: f64,
    /// Whether the springs break.
    pub breakable: bool,
    /// Speed of either end above which a breakable spring breaks, m/s ([`BREAK_SPEED`]).
    pub break_speed: f64,
    /// Whether the springs push back when shortened (default: no, a root is a cable).
    pub resists_compression: bool,
}

impl SpringLaw {
    /// Tension-only springs of stiffness `k`, breaking (if at all) at [`BREAK_SPEED`].
    pub fn tension_only(k: f64, breakable: bool) -> Self {
        SpringLaw {
            k,
            breakable,
            break_speed: BREAK_SPEED,
            resists_compression: false,
        }
    }

    /// Force along the line of centres for an elongation `e = L - L_0`, N (positive: tension).
    #[inline]
    pub fn tension(&self, e: f64) -> f64 {
        if e > 0.0 || self.resists_compression {
            self.k * e
        } else {
            0.0
        }
    }

    /// Stored energy at elongation `e`, J.
    #[inline]
    pub fn energy(&self, e: f64) -> f64 {
        if e > 0.0 || self.resists_compression {
            0.5 * self.k * e * e
        } else {
            0.0
        }
    }
}

/// One reinforcement spring and its state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spring {
    /// First end.
    pub i: usize,
    /// Second end.
    pub j: usize,
    /// Rest length L_0, m.
    pub rest: f64,
    /// Whether it has broken.
    pub broken: bool,
    /// Time at which it broke, s (NaN while intact).
    pub broke_at: f64,
    /// Largest tension so far, N.
    pub max_tension: f64,
}

/// The springs of a run, their law and the energy lost in breaks.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Springs {
    /// The law (stiffness, breaking, compression).
    pub law: Option<SpringLaw>,
    /// The springs.
    pub list: Vec<Spring>,
    /// Stored energy of the springs at the moments they broke, J.
    pub broken_energy: f64,
}

impl Springs {
    /// Springs between the given pairs, rest lengths from the positions.
    pub fn new(law: SpringLaw, pairs: &[(usize, usize)], pos: &[Vec2]) -> Self {
        let list = pairs
            .iter()
            .map(|&(i, j)| Spring {
                i,
                j,
                rest: (pos[j] - pos[i]).norm(),
                broken: false,
                broke_at: f64::NAN,
                max_tension: 0.0,
            })
            .collect();
        Springs {
            law: Some(law),
            list,
            broken_energy: 0.0,
        }
    }

    /// No springs.
    pub fn none() -> Self {
        Springs::default()
    }

    /// Breaks springs whose ends move too fast, then adds the forces of the intact ones.
    pub fn accumulate(&mut self, t: f64, p: &Particles, force: &mut [Vec2]) {
        let Some(law) = self.law else { return };
        let limit2 = law.break_speed * law.break_speed;
        for s in &mut self.list {
            if s.broken {
                continue;
            }
            let d = p.pos[s.j] - p.pos[s.i];
            let len = d.norm();
            let e = len - s.rest;
            if law.breakable
                && (p.vel[s.i].norm_squared() > limit2 || p.vel[s.j].norm_squared() > limit2)
            {
                s.broken = true;
                s.broke_at = t;
                self.broken_energy += law.energy(e);
                continue;
            }
            let tension = law.tension(e);
            if tension == 0.0 || len == 0.0 {
                continue;
            }
            s.max_tension = s.max_tension.max(tension);
            let f = d * (tension / len);
            force[s.i] += f;
            force[s.j] -= f;
        }
    }

    /// Elastic energy stored in the intact springs at the given positions, J.
    pub fn stored_energy(&self, pos: &[Vec2]) -> f64 {
        let Some(law) = self.law else { return 0.0 };
        self.list
            .iter()
            .filter(|s| !s.broken)
            .map(|s| law.energy((pos[s.j] - pos[s.i]).norm() - s.rest))
            .sum()
    }

    /// Largest tension any spring has carried, N.
    pub fn max_tension(&self) -> f64 {
        self.list.iter().map(|s| s.max_tension).fold(0.0, f64::max)
    }

    /// Number of broken springs.
    pub fn broken_count(&self) -> usize {
        self.list.iter().filter(|s| s.broken).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::MassModel;

    fn two(v: f64) -> Particles {
        let mut p = Particles::new();
        p.push(
            Vec2::new(0.0, 0.0),
            Vec2::zeros(),
            0.0,
            0.005,
            2560.0,
            MassModel::Sphere,
        );
        p.push(
            Vec2::new(0.02, 0.0),
            Vec2::new(v, 0.0),
            0.0,
            0.005,
            2560.0,
            MassModel::Sphere,
        );
        p
    }

    #[test]
    fn tension_only_pulls_and_breaks_on_speed() {
        let mut p = two(0.0);
        let mut s = Springs::new(SpringLaw::tension_only(40.0, true), &[(0, 1)], &p.pos);
        p.pos[1].x = 0.021;
        let mut f = vec![Vec2::zeros(); 2];
        s.accumulate(0.0, &p, &mut f);
        assert!((f[0].x - 0.04).abs() < 1e-12 && (f[1].x + 0.04).abs() < 1e-12);
        assert!((s.stored_energy(&p.pos) - 0.5 * 40.0 * 1e-6).abs() < 1e-15);
        // Compressed: no force.
        p.pos[1].x = 0.019;
        let mut f = vec![Vec2::zeros(); 2];
        s.accumulate(0.0, &p, &mut f);
        assert_eq!(f[0], Vec2::zeros());
        // Too fast: breaks, booking its energy.
        let mut q = two(0.03);
        q.pos[1].x = 0.021;
        s.accumulate(1.0, &q, &mut f);
        assert!(s.list[0].broken && s.list[0].broke_at == 1.0);
        assert!((s.broken_energy - 2e-5).abs() < 1e-15);
        assert!((s.max_tension() - 0.04).abs() < 1e-12);
    }

    /// The breaking speed is the law's: an end at 3 cm/s breaks a spring of the thesis's
    /// 2 cm/s and leaves one of 4 cm/s intact; an unbreakable spring never breaks.
    #[test]
    fn springs_break_above_their_own_breaking_speed() {
        let p = two(0.03);
        for (break_speed, breakable, broken) in [
            (0.02, true, true),
            (0.04, true, false),
            (0.01, false, false),
        ] {
            let law = SpringLaw {
                break_speed,
                ..SpringLaw::tension_only(40.0, breakable)
            };
            let mut s = Springs::new(law, &[(0, 1)], &p.pos);
            s.accumulate(0.0, &p, &mut [Vec2::zeros(); 2]);
            assert_eq!(s.list[0].broken, broken, "{break_speed} {breakable}");
        }
    }
}
