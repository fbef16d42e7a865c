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
//! * [`derived`]: frequencies, damping ratio, critical damping, `dt` limit.
//! * [`discrete`]: the exact solution of the kernel's discrete cycle for the
//!   same linear problems, and its exact stability limit.
//! * [`thesis_quotes`]: the thesis's numbers, with the errata checks.
//!
//! # Thesis errata
//!
//! Each is checked by a computation in the test named in brackets
//! (module [`thesis_quotes`] unless stated). SI units; sphere mass
//! `4/3 pi r^3 rho`, disk mass `pi r^2 rho` per metre, `rho = 2560 kg/m^3`,
//! `k = 200 N/m`, `g = 9.81 m/s^2`.
//!
//! 1. Section 5.1.1 gives the critical contact damping of the 7.5 mm
//!    particle as `beta = 0.095 s`. Its stated weight `4.44e-2 N` and static
//!    deflection `2.22e-4 m = 0.03 r` are those of the sphere
//!    (`m = 4.524e-3 kg`), for which `beta_c = 2 sqrt(m/k) = 9.5e-3 s`;
//!    `0.095 s` holds for the disk mass `0.452 kg`. The labels of Figures
//!    5-3 to 5-5 follow `0.095`: with the sphere mass, `beta = 0.01`
//!    ("under-damped") is over-damped, `zeta = 1.05`
//!    [`critical_beta_holds_for_a_disk_not_for_the_quoted_sphere`].
//! 2. Section 5.1.2, under-damped `x1-dot`: the sine term's factor is
//!    `zeta/sqrt(1 - zeta^2)`, not `zeta/(2 sqrt(1 - zeta^2))`
//!    [`under_damped_velocity_formula_has_a_spurious_half`]. The `beta = 0`
//!    and over-damped forms are right.
//! 3. Section 5.1.2 writes `m x1'' = -k Delta'' - beta k Delta'` and the same
//!    for `x2`: `Delta''` should be `Delta`, and the two disks receive
//!    opposite forces (`m x2'' = +k Delta + beta k Delta'`); with equal signs
//!    `Delta''` would vanish. The result `m Delta'' = -2k Delta - 2 beta k Delta'`
//!    is right [`disk_forces_are_opposite`].
//! 4. Section 5.1.2's `Delta-dot(0) = 1` is `v0 = 1 cm/s`: its `Delta(t)`
//!    formulas are per unit initial rate and must be multiplied by
//!    `v0 = 0.01 m/s` in SI [`printed_overlap_is_per_unit_initial_rate`].
//! 5. Section 3.3: `dt = 1e-6 s` is said to be `0.003 sqrt(m/k)` for the
//!    smallest (5 mm) particle; with the sphere mass it is `3.9e-4 sqrt(m/k)`
//!    (disk mass: `3.2e-5`). The quote implies `k = 1.2e4 N/m`
//!    [`time_step_ratio_is_misquoted`].
//! 6. Section 4.5: `K_n = 200 N/m` is said to limit the self-weight
//!    deflection of the 10 mm particle to `4e-4 r`; it is `m g/k = 0.053 r`
//!    with the sphere mass. The quote implies `k = 2.6e4 N/m`
//!    [`static_deflection_ratio_is_misquoted`].
//! 7. Section 5.1.1 says that with global damping the simulation "cannot be
//!    directly compared with analytical solutions". For the wall the global
//!    damping force `-alpha m v` acts on the overlap rate, so it is one more
//!    dashpot: the discrete cycle converges at second order to the oscillator
//!    with `zeta = (c/m + alpha)/(2 omega)`
//!    [`discrete` test `global_damping_on_the_wall_is_a_centred_dashpot`].
//!    (For two disks the overlap likewise obeys
//!    `delta'' = -(k delta + c delta')/mu - alpha delta'`, with `v_cm` decaying as
//!    `e^{-alpha t}`; not used here.)
//!
//! The thesis's `y(t)` formulas of 5.1.1 and its `Delta(t)` formulas of
//! 5.1.2 are otherwise correct.
//!
//! [`critical_beta_holds_for_a_disk_not_for_the_quoted_sphere`]: thesis_quotes
//! [`under_damped_velocity_formula_has_a_spurious_half`]: thesis_quotes
//! [`disk_forces_are_opposite`]: thesis_quotes
//! [`printed_overlap_is_per_unit_initial_rate`]: thesis_quotes
//! [`time_step_ratio_is_misquoted`]: thesis_quotes
//! [`static_deflection_ratio_is_misquoted`]: thesis_quotes

#![warn(missing_docs)]

pub mod amplification;
pub mod collision;
pub mod column;
pub mod damped;
pub mod derived;
pub mod discrete;
pub mod thesis_quotes;
pub mod wall;

#[cfg(test)]
mod testutil;
