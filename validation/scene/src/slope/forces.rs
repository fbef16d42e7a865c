//! The slope scene's external forces: drag on the surface particles and the reinforcement
//! springs, composed as one [`ExternalForces`] (thesis 3.7's `sum F_E`). The kernel knows
//! neither; it calls [`SlopeForces::accumulate`] once per step with the positions of the step.
//!
//! Order within a step: (1) update the surface set if the rule says so at this step,
//! (2) drag `H r(i) min(t/1 s, 1)` along +x on each surface particle, (3) springs (break
//! check, then forces). The drag forces and the velocities the step starts from are kept so
//! the scene can book the drag's work over the step once the kernel has updated the velocities
//! ([`SlopeForces::drag_work`], the same `h F . (V- + V+)/2` as the kernel's ledger).

use dem_kernel::{ExternalForces, Particles, StepClock, Vec2};

use super::drag::Drag;
use super::springs::Springs;
use super::surface::SurfaceRule;

/// Drag on the surface set plus reinforcement springs.
#[derive(Clone, Debug)]
pub struct SlopeForces {
    /// Surface rule.
    pub rule: SurfaceRule,
    /// Box width, m (the linear rule's side strips).
    pub width: f64,
    /// Time step, s (for the envelope rule's update interval).
    pub dt: f64,
    /// Drag law.
    pub drag: Drag,
    /// Reinforcement springs.
    pub springs: Springs,
    /// Current surface set (sorted indices).
    pub surface: Vec<usize>,
    /// This step's drag forces `(particle, F_x)` and the x velocity the step started from.
    applied: Vec<(usize, f64, f64)>,
}

impl SlopeForces {
    /// The forces of a run starting at positions `pos`, with the surface set `surface` at t = 0.
    pub fn new(
        rule: SurfaceRule,
        width: f64,
        dt: f64,
        drag: Drag,
        springs: Springs,
        surface: Vec<usize>,
    ) -> Self {
        SlopeForces {
            rule,
            width,
            dt,
            drag,
            springs,
            surface,
            applied: Vec::new(),
        }
    }

    /// Work of this step's drag over the velocity step `h`, given the particles after the
    /// step: `h sum F_x (V-_x + V+_x) / 2`, J.
    pub fn drag_work(&self, after: &Particles, h: f64) -> f64 {
        let w: f64 = self
            .applied
            .iter()
            .map(|&(i, f, v0)| f * 0.5 * (v0 + after.vel[i].x))
            .sum();
        h * w
    }

    /// Total drag force of this step, N.
    pub fn drag_total(&self) -> f64 {
        self.applied.iter().map(|a| a.1).sum()
    }
}

impl ExternalForces for SlopeForces {
    const ACTIVE: bool = true;

    fn accumulate(&mut self, clock: StepClock, p: &Particles, force: &mut [Vec2]) {
        let t = clock.t;
        if self.rule.updates_at(clock.step, self.dt) {
            self.surface = self.rule.select(&p.pos, &p.radius, self.width);
        }
        self.applied.clear();
        for &i in &self.surface {
            let f = self.drag.magnitude(p.radius[i], t);
            force[i].x += f;
            self.applied.push((i, f, p.vel[i].x));
        }
        self.springs.accumulate(t, p, force);
    }
}
