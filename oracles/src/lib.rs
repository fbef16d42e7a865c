//! Closed-form (analytic) solutions used to validate the DEM kernel.
//!
//! The specification is section 5.1 of the 2017 thesis (wall settling,
//! two-disk collision) together with its integration cycle (section 3.7).
//! This crate depends on no other crate of the workspace: every oracle is
//! derived from the equations of motion, never from kernel code.
//!
//! * [`damped`]: the linear damped oscillator, in functions entire in
//!   `omega_d^2`, valid and continuous for all damping ratios.
//! * [`wall`]: a particle settling on a rigid wall (section 5.1.1).
//! * [`collision`]: the head-on two-disk collision (section 5.1.2), with the
//!   thesis's pulling dashpot and the no-tension model.
//! * [`amplification`]: the per-mode factors of the kernel's three dashpot methods
//!   against the exact flow.
//! * [`column`]: a vertical column of disks of different radii on a floor: static
//!   overlaps and heights, and the chain's frequencies (Sturm bisection).
//! * [`oblique`]: a disk's oblique impact on a wall with friction (Chung & Ooi 2011, 2D
//!   linear form): onset, gross sliding, undamped sticking, and an RK4 reference.
//! * [`derived`]: frequencies, damping ratio, critical damping, `dt` limit.
//! * [`discrete`]: the exact solution of the kernel's discrete cycle for the
//!   same linear problems, and its exact stability limit.
//! * [`thesis_quotes`]: the thesis's numbers, with the errata checks.
//!
//! # Thesis errata
//!
//! The errata found by the project are numbered on one page, `reports/errata.md` (written by
//! `dem report` from `validation/verify/src/report/errata.rs`), each with the thesis's line, what is
//! wrong, the evidence and the test that checks it. The quoted lines are
//! [`thesis_quotes::lines`]; the checks by computation are tests of [`thesis_quotes`] (and, for
//! global damping on the wall, of [`discrete`]), named after what they show. The thesis's `y(t)`
//! formulas of 5.1.1 and its `Delta(t)` formulas of 5.1.2 are otherwise correct.

#![warn(missing_docs)]

pub mod amplification;
pub mod collision;
pub mod column;
pub mod damped;
pub mod derived;
pub mod discrete;
pub mod oblique;
pub mod thesis_quotes;
pub mod wall;

#[cfg(test)]
mod testutil;
