//! Numbers and lines quoted in the thesis (2017), SI units, each with its section, and
//! the two mass models (and the NBS row mapping) needed to check them. The tests of this
//! module verify by computation the errata that `reports/errata.md` lists, each test named
//! there.

use std::f64::consts::PI;

/// Particle density `rho = 2.56 g/cm^3 = 2560 kg/m^3` (section 4.5, Table 4-1).
pub const PARTICLE_DENSITY: f64 = 2560.0;
/// Normal contact stiffness `K_n = 2.0 N/cm = 200 N/m` (section 4.5, Table 4-1; 5.1.1).
pub const NORMAL_STIFFNESS: f64 = 200.0;
/// Gravitational acceleration (m/s^2). Not printed; implied by the weight
/// and sphere mass of section 5.1.1 (`4.44e-2 N / 4.524e-3 kg = 9.81`).
pub const GRAVITY: f64 = 9.81;

/// Radius of the smallest particle, 5 mm (abstract and section 4.1: radii 5–10 mm).
pub const SMALLEST_RADIUS: f64 = 5e-3;
/// Time step of the packing simulations, `1e-6 s` (section 3.3, Table 4-1).
pub const TIME_STEP: f64 = 1e-6;
/// Quoted ratio `dt / sqrt(m/k) = 0.003` for the smallest particle (section 3.3).
pub const QUOTED_DT_RATIO: f64 = 0.003;

/// Radius of the largest particle, 10 mm (section 4.5).
pub const LARGEST_RADIUS: f64 = 10e-3;
/// Quoted self-weight deflection of the largest particle, `4e-4 r` (section 4.5).
pub const QUOTED_DEFLECTION_RATIO: f64 = 4e-4;

/// Radius of the wall-test particle, 7.5 mm (section 5.1.1).
pub const WALL_RADIUS: f64 = 7.5e-3;
/// Weight of the wall-test particle, `4.44e-2 N` (section 5.1.1).
pub const WALL_WEIGHT: f64 = 4.44e-2;
/// Static deflection `m g / K_n = 2.22e-2 cm` (section 5.1.1).
pub const WALL_STATIC_DEFLECTION: f64 = 2.22e-4;
/// The same deflection quoted as a fraction of the radius, `0.03 r` (section 5.1.1).
pub const WALL_DEFLECTION_RATIO: f64 = 0.03;
/// Quoted critical contact damping `beta = 0.095 (s)` (section 5.1.1).
pub const WALL_CRITICAL_BETA: f64 = 0.095;
/// Time step of the wall test, `1e-4 s` (section 5.1.1).
pub const WALL_TIME_STEP: f64 = 1e-4;
/// `beta = 0.01 s`, called under-damped (section 5.1.1, Figure 5-4).
pub const WALL_BETA_CALLED_UNDER_DAMPED: f64 = 0.01;
/// `beta = 0.1 s`, called over-damped (section 5.1.1, Figures 5-3 and 5-5).
pub const WALL_BETA_CALLED_OVER_DAMPED: f64 = 0.1;

/// Initial velocity of the two-disk test, `1 cm/s` (section 5.1.2).
pub const COLLISION_V0: f64 = 0.01;

/// Mass of a sphere of radius `r`: `4/3 pi r^3 rho` (kg), the model that
/// reproduces the thesis's quoted weight and static deflection (5.1.1).
pub fn sphere_mass(radius: f64) -> f64 {
    4.0 / 3.0 * PI * radius.powi(3) * PARTICLE_DENSITY
}

/// Mass of a disk of radius `r` and unit (1 m) thickness: `pi r^2 rho` (kg),
/// the model that reproduces the thesis's quoted `beta_c = 0.095` (5.1.1).
pub fn disk_mass(radius: f64) -> f64 {
    PI * radius * radius * PARTICLE_DENSITY
}

/// Sampling interval of the section 5.1 figures: "Data points for every 0.02 sec were used to
/// create the figures" (section 5.1.1).
pub const FIGURE_SAMPLING_INTERVAL: f64 = 0.02;
/// Figure 5-3: "Once the system was over-damped, beta = 0.1, [...] the particle settled into its
/// quasi-static equilibrium within about 0.5 seconds" (section 5.1.1), s.
pub const FIG_5_3_OVER_DAMPED_SETTLING_TIME: f64 = 0.5;
/// Figure 5-9: "the error increases to a maximum value of 3% for beta = 0.001" (section 5.1.2), %.
pub const FIG_5_9_PEAK_ERROR_BETA_0_001: f64 = 3.0;
/// Figure 5-9: "[...] and 8% for beta = 0.01" (section 5.1.2), %.
pub const FIG_5_9_PEAK_ERROR_BETA_0_01: f64 = 8.0;
/// Figure 5-9: "[...] and then decreases to about 1%" (section 5.1.2, the two under-damped
/// cases beta = 0.001 and 0.01), %.
pub const FIG_5_9_LATE_ERROR_UNDER_DAMPED: f64 = 1.0;
/// Figure 5-9: "The final error in calculating particle velocity after collision decreased from
/// about 6%" at beta = 0 (section 5.1.2), %.
pub const FIG_5_9_FINAL_ERROR_UNDAMPED: f64 = 6.0;
/// Figure 5-9: "[...] to 0.01% as the damping coefficient, beta, increased from zero to 0.1"
/// (section 5.1.2), %.
pub const FIG_5_9_FINAL_ERROR_BETA_0_1: f64 = 0.01;
/// Figure 5-9: for the over-damped contact the difference from the analytical solution "was
/// negligible, less than 0.16%, throughout the collision" (section 5.1.2), %.
pub const FIG_5_9_OVER_DAMPED_MAX_ERROR: f64 = 0.16;
/// The largest beta of Figures 5-9 to 5-12, 0.1 s, the over-damped collision (section 5.1.2).
pub const COLLISION_BETA_CALLED_OVER_DAMPED: f64 = 0.1;
/// Figure 5-11: "Change in momentum of the system was negligible in all simulations, less than
/// 10^-12 %" (section 5.1.2), %.
pub const FIG_5_11_MOMENTUM_CHANGE_BOUND: f64 = 1e-12;
/// Figure 5-12: the kinetic-energy change "increased from 0% to about 50%" (section 5.1.2), %.
pub const FIG_5_12_KINETIC_ENERGY_CHANGE: f64 = 50.0;
/// Figure 5-12: "[...] as the contact damping coefficient, beta, was increased from zero to
/// 0.05. The dissipation of the kinetic energy of the system did not change as beta increased
/// from 0.05 to 0.1" (section 5.1.2), s.
pub const FIG_5_12_PLATEAU_BETA: f64 = 0.05;

// Section 4.3-4.4 and 5.2: the reinforced-slope study.

/// Reinforcing spring stiffness as a multiple of K_n, `K_r = 0.2 K_n` (sections 4.3, 5.2.1).
pub const REINFORCEMENT_STIFFNESS_RATIO: f64 = 0.2;
/// Stiff, unbreakable variant `K_r = 100 K_n` (section 5.2.2, second set).
pub const STIFF_REINFORCEMENT_RATIO: f64 = 100.0;
/// Springs break when either end's speed exceeds 2 cm/s (section 4.3), m/s.
pub const REINFORCEMENT_BREAK_SPEED: f64 = 0.02;
/// Drag ramp duration, 1 s (sections 4.4, 5.2.1), s.
pub const DRAG_RAMP: f64 = 1.0;
/// Run length, 3 s (section 5.2.1), s.
pub const SLOPE_RUN_TIME: f64 = 3.0;
/// Drag coefficients H = 3.2, 4.0, 4.4 N/m (section 4.4).
pub const DRAG_H: [f64; 3] = [3.2, 4.0, 4.4];
/// The flow velocities stated for those H, 0.65, 0.73, 0.76 m/s (section 4.4).
pub const STATED_FLOW_VELOCITY: [f64; 3] = [0.65, 0.73, 0.76];
/// Water density of the drag equation, 1000 kg/m^3 (section 4.4).
pub const WATER_DENSITY: f64 = 1000.0;
/// Drag coefficient C_d = 0.75 (section 4.4).
pub const DRAG_COEFFICIENT: f64 = 0.75;
/// Surface-rule side strips: x < 4 cm and x > 48 cm (section 5.2.2), m.
pub const SURFACE_STRIPS: [f64; 2] = [0.04, 0.48];
/// Envelope ("more advanced") surface update interval, 0.01 s (section 5.2.2), s.
pub const SURFACE_UPDATE_INTERVAL: f64 = 0.01;
/// Linear fit `Delta-S = 0.52 x slope` (cm, degrees) at 0.65 m/s, H = 3.2 (section 6).
pub const FIT_H32_SLOPE: f64 = 0.52;
/// Linear fit `Delta-S = 0.74 x slope + 0.12` (cm, degrees) at 0.73 m/s, H = 4.0 (section 6).
pub const FIT_H40: (f64, f64) = (0.74, 0.12);
/// Reductions by reinforcement, 10 % to 65 % (identical packings, envelope rule, H = 3.2;
/// section 5.2.2, Fig. 5-28), %.
pub const REDUCTION_H32: (f64, f64) = (10.0, 65.0);
/// Reductions on the 8.7 degree packing, 29 % to 65 % (section 5.2.2), %.
pub const REDUCTION_H32_LOWEST_SLOPE: (f64, f64) = (29.0, 65.0);
/// Reductions at H = 4.0, 11 % to 64 % (section 5.2.2, Fig. 5-31), %.
pub const REDUCTION_H40: (f64, f64) = (11.0, 64.0);
/// 25 % deep and 50 % shallow: the most effective patterns, 32 % to 65 % (section 6), %.
pub const REDUCTION_BEST_PATTERNS: (f64, f64) = (32.0, 65.0);
/// Increase of displacements for +25 % drag (3.2 -> 4.0), 35 % to 96 % (Fig. 5-32), %.
pub const INCREASE_25_PERCENT_DRAG: (f64, f64) = (35.0, 96.0);
/// Maximum spring forces 0.24 to 0.67 N (section 5.2.2, Fig. 5-29), N.
pub const MAX_SPRING_FORCE: (f64, f64) = (0.24, 0.67);
/// Linear rule, 8.7 and 12.9 degree packings: reinforcement reduced displacements 2 % to 24 %
/// (section 5.2.2, Fig. 5-24), %.
pub const REDUCTION_LINEAR_RULE: (f64, f64) = (2.0, 24.0);
/// +10 % drag (4.0 -> 4.4), linear rule: 3 % to 45 % increase (section 5.2.2, Fig. 5-25), %.
pub const INCREASE_10_PERCENT_DRAG: (f64, f64) = (3.0, 45.0);
/// ... except the unreinforced 12.9 degree packing, 7 % decrease (section 5.2.2), %.
pub const DECREASE_10_PERCENT_DRAG_12_9: f64 = -7.0;
/// Random packings: reinforcement reduced displacements in 35 of 40 runs (section 6).
pub const RANDOM_REDUCED_RUNS: (usize, usize) = (35, 40);

/// The example row of the NBS mapping: "if a row contains particles 5, 18 and 9" (section 4.2).
pub const NBS_EXAMPLE_ROW: [usize; 3] = [5, 18, 9];
/// "... the list for that row would be 18 -> 9 -> 5" (section 4.2).
pub const NBS_EXAMPLE_LIST: [usize; 3] = [18, 9, 5];

/// The row lists of the NBS mapping as the text of section 4.2 describes it: the particles are
/// "mapped into each row using a loop in ascending order"; each becomes the head of its row's
/// list (`A(row) = i`) and points to the previous head (`B(i)`; `None` is the "negative value"
/// that ends a list). `rows[i]` is the row of the particle with identification number `i`;
/// returns each row's list as read from `A` and `B`.
pub fn nbs_row_lists(rows: &[usize], n_rows: usize) -> Vec<Vec<usize>> {
    let mut head: Vec<Option<usize>> = vec![None; n_rows];
    let mut next: Vec<Option<usize>> = vec![None; rows.len()];
    for (i, &row) in rows.iter().enumerate() {
        next[i] = head[row];
        head[row] = Some(i);
    }
    head.iter()
        .map(|&h| std::iter::successors(h, |&i| next[i]).collect())
        .collect()
}

/// The thesis's printed solutions of 5.1, as printed, in `tau = omega t`, for the errata's
/// checks: the wall's height over its static deflection `y / (m g / k)` (5.1.1), the
/// collision's overlap over its initial rate `omega Delta / Delta'(0)` and disk 1's velocity
/// over its initial one (5.1.2). Each divides by `sqrt(|1 - zeta^2|)`, so none is defined at
/// `zeta = 1`.
pub mod printed {
    /// 5.1.1, `zeta < 1`, `s = sqrt(1 - zeta^2)`: `e^{-zeta tau} (zeta/s sin(s tau) + cos(s tau))`
    pub fn wall_height_under_damped(zeta: f64, tau: f64) -> f64 {
        let s = (1.0 - zeta * zeta).sqrt();
        (-zeta * tau).exp() * (zeta / s * (s * tau).sin() + (s * tau).cos())
    }

    /// 5.1.1, `zeta > 1` (`s = sqrt(zeta^2 - 1)`):
    /// `(zeta + s)/(2 s) e^{(-zeta + s) tau} - (zeta - s)/(2 s) e^{(-zeta - s) tau}`.
    pub fn wall_height_over_damped(zeta: f64, tau: f64) -> f64 {
        let s = (zeta * zeta - 1.0).sqrt();
        (zeta + s) / (2.0 * s) * ((-zeta + s) * tau).exp()
            - (zeta - s) / (2.0 * s) * ((-zeta - s) * tau).exp()
    }

    /// 5.1.2, `zeta < 1`: `e^{-zeta tau} sin(sqrt(1 - zeta^2) tau) / sqrt(1 - zeta^2)`.
    pub fn overlap_under_damped(zeta: f64, tau: f64) -> f64 {
        let s = (1.0 - zeta * zeta).sqrt();
        (-zeta * tau).exp() * (s * tau).sin() / s
    }

    /// 5.1.2, `zeta > 1`: `(e^{(-zeta + s) tau} - e^{(-zeta - s) tau}) / (2 s)`.
    pub fn overlap_over_damped(zeta: f64, tau: f64) -> f64 {
        let s = (zeta * zeta - 1.0).sqrt();
        (((-zeta + s) * tau).exp() - ((-zeta - s) * tau).exp()) / (2.0 * s)
    }

    /// 5.1.2, `zeta < 1`, disk 1's velocity with the printed `zeta / (2 sqrt(1 - zeta^2))`:
    /// `1/2 [e^{-zeta tau} cos(sqrt(1 - zeta^2) tau)
    ///  - zeta/(2 sqrt(1 - zeta^2)) e^{-zeta tau} sin(sqrt(1 - zeta^2) tau)] + 1/2`.
    pub fn disk_1_velocity_under_damped(zeta: f64, tau: f64) -> f64 {
        let s = (1.0 - zeta * zeta).sqrt();
        let decay = (-zeta * tau).exp();
        0.5 * (decay * (s * tau).cos() - zeta / (2.0 * s) * decay * (s * tau).sin()) + 0.5
    }
}

/// One line of the thesis text (`thesis/000_8e79418228121302.txt`, lines counted from 1),
/// quoted verbatim with runs of spaces collapsed to one; `text` may be an excerpt of the line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Line {
    /// Line number in the text file.
    pub number: usize,
    /// The quoted words.
    pub text: &'static str,
}

/// The lines of the thesis that the errata (`reports/errata.md`) quote, in the order of the
/// text.
pub mod lines {
    use super::Line;

    /// 3.3: the time step as a multiple of `sqrt(m/k)`.
    pub const DT_RATIO: Line = Line {
        number: 371,
        text: r"A time step of $10^{-6}$ sec was used in the present study, equal to $0.003\sqrt{m/k}$ for the smallest particle",
    };
    /// 3.5: the normal contact does not pull.
    pub const NO_TENSION: Line = Line {
        number: 391,
        text: "A no-tension linear spring-dashpot model is used in the normal direction",
    };
    /// 3.5: on which disk the force increments act.
    pub const FORCE_INCREMENTS: Line = Line {
        number: 435,
        text: r"Here $\Delta F_n$ and $\Delta F_t$ are the contact force increments applied to disk $j$ by disk $i$",
    };
    /// 3.5: the summed forces act on disk i.
    pub const FORCES_ON_I: Line = Line {
        number: 463,
        text: r"where $\vec{F}$ and $\vec{D}$ are respectively the spring and damping contact forces applied to particle $i$ due to contact with particle $j$",
    };
    /// 3.5: the torque formula.
    pub const TORQUE: Line = Line {
        number: 465,
        text: r"$$\tau(i, j) = -[F_t + D_t] r(i)$$",
    };
    /// 3.5: the torque's label.
    pub const TORQUE_LABEL: Line = Line {
        number: 467,
        text: r"where $\tau(j, i)$ is the torque applied to particle $i$ due to contact with particle $j$ .",
    };
    /// 3.5: the reaction torque on disk j.
    pub const TORQUE_ON_J: Line = Line {
        number: 475,
        text: r"$$\tau(j, i) = \tau(i, j) \frac{r(j)}{r(i)}$$",
    };
    /// 4.1: how the identical-particle packings were made.
    pub const IDENTICAL_FROM_J: Line = Line {
        number: 557,
        text: "the initial specimen used to produce the packing shown in Figure 4-3(j) was used and a body force in the positive $x$ direction was added to the gravitational settling simulation to create the two other packings with lower slopes.",
    };
    /// 4.2: the row lists descend.
    pub const NBS_DESCENDING: Line = Line {
        number: 576,
        text: "The particles are mapped into each row using a loop in ascending order. This results in a descending list of the identification numbers of the particles in each row.",
    };
    /// 4.2: the example row.
    pub const NBS_EXAMPLE: Line = Line {
        number: 582,
        text: r"be $18 \rightarrow 9 \rightarrow 5$ and $B(18) = 9$ and $B(9) = 5$ .",
    };
    /// 4.2: the text on Figure 4-6a.
    pub const NBS_FIGURE_TEXT: Line = Line {
        number: 584,
        text: "For each row, the descending list of the identification numbers of the particles within the row is written.",
    };
    /// 4.2: the caption of Figure 4-6.
    pub const NBS_CAPTION: Line = Line {
        number: 587,
        text: "(a) for each row of cells, the ascending list of the particle numbers is created",
    };
    /// 4.3: the four patterns.
    pub const PATTERNS: Line = Line {
        number: 597,
        text: "1) net reinforcing pattern, 2) 25% shallow reinforcing, 3) 25% deep reinforcing and 4) 50% shallow reinforcing.",
    };
    /// 4.4: H and the flow velocities.
    pub const FLOW_VELOCITIES: Line = Line {
        number: 605,
        text: "The coefficient $H$ was selected to be 3.2, 4.0 and 4.4 $N/m$ in the various simulations, that correspond to flow velocities of 0.65, 0.73, and 0.76 $m/sec$ .",
    };
    /// 4.4: the terms of the drag equation.
    pub const DRAG_TERMS: Line = Line {
        number: 609,
        text: r"where $F_d = Hr$ is the drag force applied to a particle, $\rho = 1000 \text{ Kg}/m^3$ is the density of water, $V$ is the velocity of flow, $C_d$ is the drag coefficient and is assumed to be 0.75, and $A = 2r$ is the projected particle surface area perpendicular to flow.",
    };
    /// 4.5: the static deflection that K_n was chosen for.
    pub const STATIC_DEFLECTION: Line = Line {
        number: 615,
        text: r"The normal contact spring stiffness $K_n = 2.0 \text{ N/cm}$ was selected in order to limit the static deflection of the largest particle with $r = 10 \text{ mm}$ under its self-weight to $(4 \times 10^{-4})r$ .",
    };
    /// 5.1.1: the announced three solutions.
    pub const THREE_SOLUTIONS: Line = Line {
        number: 673,
        text: "which has three different solutions based on the value of the damping coefficient.",
    };
    /// 5.1.1: the wall test's weight, deflection, critical damping and sampling.
    pub const WALL_PARTICLE: Line = Line {
        number: 691,
        text: r"The weight of the particle was $4.44 \times 10^{-2} \text{ N}$ and a normal spring stiffness of $K_n = 2 \text{ N/cm}$ was used. The static equilibrium deformation was $mg/K_n = 2.22 \times 10^{-2} \text{ cm} = 0.03 r$ and a time step of $10^{-4} \text{ sec}$ was used. The critical damping coefficient was $\beta = 0.095$ . Data points for every 0.02 sec were used to create the figures.",
    };
    /// 5.1.1: global damping and the analytic solutions.
    pub const GLOBAL_DAMPING_NOT_COMPARABLE: Line = Line {
        number: 712,
        text: "When global damping is applied, the simulation results cannot be directly compared with analytical solutions.",
    };
    /// 5.1.1: global damping and the frequency.
    pub const GLOBAL_DAMPING_FREQUENCY: Line = Line {
        number: 714,
        text: "However, unlike contact damping, global damping did not affect the frequency of the oscillations and could not produce non-oscillatory motion.",
    };
    /// 5.1.2: the initial velocity, in cm/s.
    pub const COLLISION_V0: Line = Line {
        number: 733,
        text: r"The first particle, with the initial velocity of $\dot{x}_1(0) = 1 \text{ cm/s}$",
    };
    /// 5.1.2: the equation of motion of disk 1.
    pub const EOM_DISK_1: Line = Line {
        number: 735,
        text: r"$$m\ddot{x}_1 = -k_n\ddot{\Delta} - \beta k_n\dot{\Delta}$$",
    };
    /// 5.1.2: the equation of motion of disk 2.
    pub const EOM_DISK_2: Line = Line {
        number: 737,
        text: r"$$m\ddot{x}_2 = -k_n\ddot{\Delta} - \beta k_n\dot{\Delta}$$",
    };
    /// 5.1.2: the initial conditions of the overlap.
    pub const UNIT_INITIAL_RATE: Line = Line {
        number: 747,
        text: r"With the initial conditions of $\Delta(0) = 0$ and $\dot{\Delta}(0) = 1$ , the solution is",
    };
    /// 5.1.2: the first case of the overlap's list.
    pub const CASE_UNDAMPED: Line = Line {
        number: 749,
        text: r"\quad \text{if } \beta = 0$$",
    };
    /// 5.1.2: the second case.
    pub const CASE_UNDER_DAMPED: Line = Line {
        number: 751,
        text: r"\quad \text{if } \zeta < 1$$",
    };
    /// 5.1.2: the third case.
    pub const CASE_OVER_DAMPED: Line = Line {
        number: 753,
        text: r"\quad \text{if } \zeta > 1$$",
    };
    /// 5.1.2: the under-damped velocity of disk 1.
    pub const UNDER_DAMPED_X1_DOT: Line = Line {
        number: 765,
        text: r"- \frac{\zeta}{2\sqrt{1-\zeta^2}} e^{-\zeta\omega t} \sin(\sqrt{1-\zeta^2} \omega t) \right] + \frac{1}{2} \quad \text{if } \zeta < 1$$",
    };
    /// 5.1.2: Fig. 5-9's over-damped error.
    pub const OVER_DAMPED_ERROR: Line = Line {
        number: 769,
        text: "the difference between the simulation results and the analytical solution was negligible, less than 0.16%, throughout the collision.",
    };
    /// 5.1.2: Fig. 5-10, the joint particle and the contact duration.
    pub const JOINT_PARTICLE: Line = Line {
        number: 776,
        text: r"If the contact model is over-damped, the two particles act as a single joint particle and proceed with the same velocity after the collision. The figure also shows that the duration of contact is increased as $\beta$ is increased.",
    };
    /// 5.2.1: the drag's ramp and hold.
    pub const RANDOM_SET_AND_DRAG: Line = Line {
        number: 795,
        text: "The applied flow-generated forces increased linearly from 0 to a maximum value of $4r(i)$ Newtons, from $t = 0$ to $t = 1$ sec and was kept constant from $t = 2$ to $t = 3$ sec.",
    };
    /// 5.2.1: the ten packings.
    pub const TEN_RANDOM_PACKINGS: Line = Line {
        number: 795,
        text: r"Ten packing samples with slopes ranging from $7.6^\circ$ to $16.5^\circ$ degrees were modeled.",
    };
    /// 5.2.1: the caption of Figure 5-15.
    pub const FIG_5_15_CAPTION: Line = Line {
        number: 814,
        text: "Figure 5-15 Average flow-generated displacement of surface particles of unreinforced packings with the same particle size distribution",
    };
    /// 5.2.1: the patterns, as listed there.
    pub const PATTERNS_5_2_1: Line = Line {
        number: 820,
        text: "shallow reinforcing of 25% of surface particles, deep reinforcing of 25% of surface particles and shallow reinforcing of 50% of surface particles were modeled and investigated.",
    };
    /// 5.2.1: the figure of the net pattern.
    pub const PATTERN_FIGURES: Line = Line {
        number: 822,
        text: "Figure 5-15 shows the reinforced packings at $t=0$ sec.",
    };
    /// 5.2.1: the figures of the other patterns.
    pub const PATTERN_FIGURES_2: Line = Line {
        number: 822,
        text: "Figures 5-16 to 5-18 show the 25% shallow, 25% deep and 50% shallow reinforced particle packings.",
    };
    /// 5.2.1: the caption of Figure 5-16.
    pub const FIG_5_16_CAPTION: Line = Line {
        number: 825,
        text: "Figure 5-16 Particle packings reinforced with the net pattern",
    };
    /// 5.2.1: the caption of Figure 5-19.
    pub const FIG_5_19_CAPTION: Line = Line {
        number: 834,
        text: "Figure 5-19 Particle packings reinforced with the 50% deep reinforcing pattern",
    };
    /// 5.2.2: the 16.5 degree packing is packing (j).
    pub const IDENTICAL_16_5_IS_J: Line = Line {
        number: 850,
        text: "The reinforcing patterns for the 16.5° slope were shown in the Figures 5-16(j) to 5-19(j).",
    };
    /// 5.2.2: Figure 5-24 compared with itself.
    pub const FIG_5_24_SELF_REFERENCE: Line = Line {
        number: 860,
        text: "The difference between the results shown here for the 16.5° packing, and the results shown in Figure5-21 and Figure5-24.",
    };
    /// 5.2.2: the caption of Figure 5-27 (the set at H = 3.2).
    pub const FIG_5_27_CAPTION: Line = Line {
        number: 882,
        text: r"Figure 5-27 Time-averaged flow-generated displacements of unreinforced and reinforced packings with the same particle size distribution for $H=3.2 \text{ N/m}$",
    };
    /// 5.2.2: the text on Figure 5-29.
    pub const FIG_5_29_TEXT: Line = Line {
        number: 889,
        text: "Figure 5-29 shows the maximum force developed in the reinforcing springs during the simulations that ranged from 0.24 to 0.67 Newtons.",
    };
    /// 5.2.2: the caption of Figure 5-29.
    pub const FIG_5_29_CAPTION: Line = Line {
        number: 892,
        text:
            "Figure 5-29 Maximum tension force in reinforcing springs for packings for $H=4.0$ N/m",
    };
    /// 5.2.2: the H = 4.0 set begins after Figure 5-29.
    pub const H40_SET_BEGINS: Line = Line {
        number: 894,
        text: "The same simulations were carried out with a 25% increase in drag force.",
    };
    /// 5.2.2: the comparison of effectiveness names Figure 5-30.
    pub const EFFECTIVENESS_COMPARISON: Line = Line {
        number: 898,
        text: r"5-28 for $H = 3.2 \text{ N/m}$ and Figure 5-30 for $H = 4.0 \text{ N/m}$ , shows that the effectiveness of each reinforcing pattern in reducing the displacements of each packing did not change significantly",
    };
    /// 5.2.2: the caption of Figure 5-30.
    pub const FIG_5_30_CAPTION: Line = Line {
        number: 901,
        text: r"Figure 5-30 Time-averaged flow-generated displacements of unreinforced and reinforced packings with the same particle size distribution for $H=4.0 \text{ N/m}$",
    };
    /// 5.2.2: the caption of Figure 5-31.
    pub const FIG_5_31_CAPTION: Line = Line {
        number: 904,
        text: r"Figure 5-31 Percent change in flow-generated displacements of packings with the same particle size distribution for $H=4.0 \text{ N/m}$",
    };
    /// 5.1.2: Fig. 5-9's final errors, from the undamped collision to beta = 0.1.
    pub const FINAL_ERRORS: Line = Line {
        number: 769,
        text: r"The final error in calculating particle velocity after collision decreased from about 6% to 0.01% as the damping coefficient, $\beta$ , increased from zero to 0.1.",
    };
    /// 6: the same final errors in the conclusions.
    pub const FINAL_ERRORS_CONCLUDED: Line = Line {
        number: 919,
        text: "The error in calculation of particle velocities after collision, decreased from 6% to 0.01% as the contact damping coefficient was increased from zero to 0.1.",
    };
    /// 6: the number of packings.
    pub const PACKING_COUNT: Line = Line {
        number: 913,
        text: "This study investigated the flow-generated displacements of 13 planar granular packings",
    };

    /// Every line above, for the test that finds each one in the thesis text.
    pub const ALL: &[Line] = &[
        DT_RATIO,
        NO_TENSION,
        FORCE_INCREMENTS,
        FORCES_ON_I,
        TORQUE,
        TORQUE_LABEL,
        TORQUE_ON_J,
        IDENTICAL_FROM_J,
        NBS_DESCENDING,
        NBS_EXAMPLE,
        NBS_FIGURE_TEXT,
        NBS_CAPTION,
        PATTERNS,
        FLOW_VELOCITIES,
        DRAG_TERMS,
        STATIC_DEFLECTION,
        THREE_SOLUTIONS,
        WALL_PARTICLE,
        GLOBAL_DAMPING_NOT_COMPARABLE,
        GLOBAL_DAMPING_FREQUENCY,
        COLLISION_V0,
        EOM_DISK_1,
        EOM_DISK_2,
        UNIT_INITIAL_RATE,
        CASE_UNDAMPED,
        CASE_UNDER_DAMPED,
        CASE_OVER_DAMPED,
        UNDER_DAMPED_X1_DOT,
        OVER_DAMPED_ERROR,
        FINAL_ERRORS,
        JOINT_PARTICLE,
        RANDOM_SET_AND_DRAG,
        TEN_RANDOM_PACKINGS,
        FIG_5_15_CAPTION,
        PATTERNS_5_2_1,
        PATTERN_FIGURES,
        PATTERN_FIGURES_2,
        FIG_5_16_CAPTION,
        FIG_5_19_CAPTION,
        IDENTICAL_16_5_IS_J,
        FIG_5_24_SELF_REFERENCE,
        FIG_5_27_CAPTION,
        FIG_5_29_TEXT,
        FIG_5_29_CAPTION,
        H40_SET_BEGINS,
        EFFECTIVENESS_COMPARISON,
        FIG_5_30_CAPTION,
        FIG_5_31_CAPTION,
        PACKING_COUNT,
        FINAL_ERRORS_CONCLUDED,
    ];
}

/// The lines of 5.2 and chapter 6 that state a direction or a trend rather than a number: the
/// claims the slopes page tests one by one (`validation::slope::claims`), in the order of the
/// text.
pub mod claim_lines {
    use super::Line;

    /// 5.2.1: displacement grows with slope (random packings).
    pub const STEEPER_MORE: Line = Line {
        number: 816,
        text: "The particle packings with steeper slopes generally experienced more flow-generated displacements.",
    };
    /// 5.2.2, linear rule: at 16.5 degrees only the net reduced the displacement.
    pub const STEEPEST_ONLY_NET: Line = Line {
        number: 865,
        text: "However, for the 16.5° packing, all reinforcing patterns, except for the net pattern, increased the flow-generated displacements, compared to the non-reinforced slope.",
    };
    /// 5.2.2, linear rule: the +10 % drag acts most on the 8.7 degree packing.
    pub const DRAG_MOST_ON_LOWEST: Line = Line {
        number: 867,
        text: "with the maximum effect on the lower slope of 8.7°",
    };
    /// 5.2.2, envelope rule, H = 3.2: every reinforced run reduced, most on the lowest slope,
    /// the two best patterns.
    pub const ALL_REDUCED_H32: Line = Line {
        number: 884,
        text: "the reinforcement was found to reduce the displacements in all cases",
    };
    /// 5.2.2, envelope rule, H = 3.2: most effective on the lowest slope.
    pub const LOWEST_MOST_H32: Line = Line {
        number: 884,
        text: r"were found to be most effective in the packing with the lowest slope ( $8.7^\circ$ )",
    };
    /// 5.2.2, envelope rule: the two best patterns.
    pub const BEST_TWO: Line = Line {
        number: 884,
        text: "The 25% deep and the 50% shallow reinforcing patterns were found to be the most effective pattern for the three packings.",
    };
    /// 5.2.2, envelope rule, H = 4.0: every reinforced run reduced.
    pub const ALL_REDUCED_H40: Line = Line {
        number: 894,
        text: "Again, packings with higher initial slopes experienced more flow-generated displacements and the reinforcement was found to reduce the displacements in all cases.",
    };
    /// 5.2.2, envelope rule, H = 4.0: most effective on the lowest slope.
    pub const LOWEST_MOST_H40: Line = Line {
        number: 896,
        text: "where found to be most effective in the packing with the lowest slope (8.7°)",
    };
    /// 6, random packings: more effective on lower slopes.
    pub const LOWER_MORE_EFFECTIVE: Line = Line {
        number: 923,
        text: "The reinforcement was found to be more effective in lower slopes.",
    };
    /// 6, random packings: the effectiveness varied.
    pub const EFFECTIVENESS_VARIED: Line = Line {
        number: 924,
        text: "The effectiveness of the different reinforcing patterns in reducing the flow-generated displacements varied significantly for packings with various particle size distributions.",
    };
    /// 6, envelope rule: the effectiveness does not depend on the drag.
    pub const INDEPENDENT_OF_DRAG: Line = Line {
        number: 930,
        text: "The effectiveness of the different reinforcing patterns in reducing the displacements was independent of the amount of drag force applied, for the two force magnitudes tested.",
    };

    /// Every claim line above, for the test that finds each one in the thesis text.
    pub const ALL: &[Line] = &[
        STEEPER_MORE,
        STEEPEST_ONLY_NET,
        DRAG_MOST_ON_LOWEST,
        ALL_REDUCED_H32,
        LOWEST_MOST_H32,
        BEST_TWO,
        ALL_REDUCED_H40,
        LOWEST_MOST_H40,
        LOWER_MORE_EFFECTIVE,
        EFFECTIVENESS_VARIED,
        INDEPENDENT_OF_DRAG,
    ];
}

/// Figures quoted from peer codes, not from the thesis: kept in this module so that every
/// quotation of the project lives in one place.
pub mod peer {
    /// LAMMPS `gran/hooke/history` with `limit_damping`, beta = 0.001 s, sphere mass: relative
    /// restitution error of the two-disk collision of 5.1.2 against the no-tension oracle at
    /// dt = 1e-4, 1e-5, 1e-6 s, measured on a machine of this project's kind (issue 3's text).
    pub const LAMMPS_RESTITUTION_ERROR: [(f64, f64); 3] =
        [(1e-4, 2.4e-3), (1e-5, 2.3e-4), (1e-6, 2.3e-5)];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{ContactModel, HeadOnCollision};
    use crate::derived::critical_beta;
    use crate::testutil::central;
    use crate::wall::WallSettling;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// Critical contact damping (5.1.1, `lines::WALL_PARTICLE`) and its consequence for the
    /// damping labels.
    #[test]
    fn critical_beta_holds_for_a_disk_not_for_the_quoted_sphere() {
        let m = sphere_mass(WALL_RADIUS);
        assert!(
            rel(m * GRAVITY, WALL_WEIGHT) < 2e-3,
            "quoted weight is the sphere's"
        );
        assert!(rel(m * GRAVITY / NORMAL_STIFFNESS, WALL_STATIC_DEFLECTION) < 2e-3);
        assert!(rel(WALL_STATIC_DEFLECTION / WALL_RADIUS, WALL_DEFLECTION_RATIO) < 0.02);
        let sphere_beta_c = critical_beta(NORMAL_STIFFNESS, m);
        assert!(
            rel(sphere_beta_c, 9.5e-3) < 2e-3,
            "beta_c = {sphere_beta_c}"
        );
        assert!(rel(sphere_beta_c, WALL_CRITICAL_BETA) > 0.8);
        let disk_beta_c = critical_beta(NORMAL_STIFFNESS, disk_mass(WALL_RADIUS));
        assert!(
            rel(disk_beta_c, WALL_CRITICAL_BETA) < 2e-3,
            "beta_c = {disk_beta_c}"
        );
        // With the sphere the "under-damped" beta = 0.01 is over-damped (zeta = 1.05).
        let wall = |beta| WallSettling {
            mass: m,
            kn: NORMAL_STIFFNESS,
            beta,
            gravity: GRAVITY,
        };
        assert!(wall(WALL_BETA_CALLED_UNDER_DAMPED).zeta() > 1.0);
        assert!(wall(WALL_BETA_CALLED_OVER_DAMPED).zeta() > 10.0);
        let disk = WallSettling {
            mass: disk_mass(WALL_RADIUS),
            ..wall(WALL_BETA_CALLED_UNDER_DAMPED)
        };
        assert!(disk.zeta() < 1.0);
    }

    /// Two equal disks, section 5.1.2 set-up, with `v0` in cm/s as printed.
    fn equal_disks(zeta: f64, v0: f64) -> HeadOnCollision {
        let m = sphere_mass(WALL_RADIUS);
        let beta = zeta * critical_beta(NORMAL_STIFFNESS, 0.5 * m);
        HeadOnCollision {
            m1: m,
            m2: m,
            kn: NORMAL_STIFFNESS,
            beta,
            v0,
            model: ContactModel::PullingDashpot,
        }
    }

    /// Under-damped disk-1 velocity (5.1.2): `x1-dot` has `zeta/sqrt(1-zeta^2)`, not
    /// `zeta/(2 sqrt(1-zeta^2))`.
    #[test]
    fn under_damped_velocity_formula_has_a_spurious_half() {
        let zeta: f64 = 0.3;
        let p = equal_disks(zeta, 1.0);
        let (w, z) = (p.omega(), p.zeta());
        let wd = w * (1.0 - z * z).sqrt();
        let formula = |t: f64, factor: f64| {
            let decay = (-z * w * t).exp();
            0.5 * (decay * (wd * t).cos()
                - factor * z / (1.0 - z * z).sqrt() * decay * (wd * t).sin())
                + 0.5
        };
        let t = 0.3 * std::f64::consts::PI / wd;
        assert!((p.v1(t) - formula(t, 1.0)).abs() <= 16.0 * f64::EPSILON);
        assert!((formula(t, 0.5) - printed::disk_1_velocity_under_damped(z, w * t)).abs() <= 1e-15);
        assert!((p.v1(t) - printed::disk_1_velocity_under_damped(z, w * t)).abs() > 0.02);
    }

    /// Equations of motion (5.1.2): the forces on the two disks are opposite (`m x1'' = -F`,
    /// `m x2'' = +F`, `F = k Delta + beta k Delta-dot`, not `Delta-double-dot`);
    /// with the printed equal signs `Delta'' = x1'' - x2''` would vanish. The
    /// printed result `m Delta'' = -2 k Delta - 2 beta k Delta'` is right.
    #[test]
    fn disk_forces_are_opposite() {
        let p = equal_disks(0.3, COLLISION_V0);
        let (w, m) = (p.omega(), p.m1);
        let t = 0.4 / w;
        let h = 0.1 / (w * 1.6);
        let noise = 32.0 * f64::EPSILON * p.v0;
        let mv = 1.6 * p.v0;
        let a1 = central(|s| p.v1(s), t, h, 1.6 * w, mv, noise);
        let a2 = central(|s| p.v2(s), t, h, 1.6 * w, mv, noise);
        let f = p.contact_force(t);
        assert!(f > 0.0);
        assert!((m * a1.d1 + f).abs() <= m * a1.tol1 && (m * a2.d1 - f).abs() <= m * a2.tol1);
        let dd = a1.d1 - a2.d1; // Delta'' (Delta' = v1 - v2), far from zero
        assert!(dd.abs() > 1e3 * (a1.tol1 + a2.tol1));
        let (k, c) = (p.kn, p.beta * p.kn);
        assert!(
            (m * dd + 2.0 * k * p.overlap(t) + 2.0 * c * p.overlap_rate(t)).abs()
                <= 2.0 * m * (a1.tol1 + a2.tol1)
        );
    }

    /// Initial rate (5.1.2): `Delta-dot(0) = 1` is `v0 = 1 cm/s`; in SI the printed
    /// unit-rate `Delta(t)` must be scaled by `v0 = 0.01 m/s`.
    #[test]
    fn printed_overlap_is_per_unit_initial_rate() {
        let p = equal_disks(0.3, COLLISION_V0);
        let (w, z) = (p.omega(), p.zeta());
        let wd = w * (1.0 - z * z).sqrt();
        for t in [0.1 / w, 1.0 / w, 2.0 / w] {
            let printed = (-z * w * t).exp() * (wd * t).sin() / wd;
            assert!(
                (p.overlap(t) - COLLISION_V0 * printed).abs()
                    <= 16.0 * f64::EPSILON * COLLISION_V0 / w
            );
        }
    }

    /// Time step ratio (3.3): `dt = 1e-6 s` is `3.9e-4 sqrt(m/k)` for the 5 mm sphere,
    /// not `0.003 sqrt(m/k)`; the quote implies `k = m (0.003/dt)^2 = 1.2e4 N/m`.
    #[test]
    fn time_step_ratio_is_misquoted() {
        let m = sphere_mass(SMALLEST_RADIUS);
        let ratio = TIME_STEP / (m / NORMAL_STIFFNESS).sqrt();
        assert!(rel(ratio, 3.86e-4) < 2e-3, "ratio = {ratio}");
        let disk_ratio = TIME_STEP / (disk_mass(SMALLEST_RADIUS) / NORMAL_STIFFNESS).sqrt();
        assert!(
            rel(disk_ratio, QUOTED_DT_RATIO) > 0.9,
            "neither mass model gives 0.003"
        );
        let implied_k = m * (QUOTED_DT_RATIO / TIME_STEP).powi(2);
        assert!(rel(implied_k, 1.21e4) < 5e-3, "k = {implied_k}");
    }

    /// Static deflection (4.5): `m g / k = 0.053 r` for the 10 mm sphere on 200 N/m, not
    /// `4e-4 r`; the quote implies `k = m g / (4e-4 r) = 2.6e4 N/m`.
    #[test]
    fn static_deflection_ratio_is_misquoted() {
        let weight = sphere_mass(LARGEST_RADIUS) * GRAVITY;
        let ratio = weight / NORMAL_STIFFNESS / LARGEST_RADIUS;
        assert!(rel(ratio, 0.0526) < 2e-3, "ratio = {ratio}");
        let implied_k = weight / (QUOTED_DEFLECTION_RATIO * LARGEST_RADIUS);
        assert!(rel(implied_k, 2.63e4) < 2e-3, "k = {implied_k}");
    }

    /// Every quoted line is where the thesis has it: each text of [`lines::ALL`] and
    /// [`claim_lines::ALL`] occurs in
    /// its line of the thesis text, runs of spaces collapsed. The text lies outside this
    /// repository, and no test reads outside it unless asked:
    /// the check runs when `DEM_THESIS_TEXT` names the file (README, "Tests") and is skipped,
    /// with a note on stderr, otherwise. A named file that cannot be read fails the test.
    #[test]
    fn quoted_lines_are_where_the_thesis_has_them() {
        let Some(path) = std::env::var_os("DEM_THESIS_TEXT") else {
            eprintln!("DEM_THESIS_TEXT not set: quoted lines not checked against the thesis");
            return;
        };
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("DEM_THESIS_TEXT = {}: {e}", path.to_string_lossy()));
        let thesis: Vec<&str> = text.lines().collect();
        for q in lines::ALL.iter().chain(claim_lines::ALL) {
            let line = thesis[q.number - 1]
                .split(' ')
                .filter(|w| !w.is_empty())
                .collect::<Vec<_>>()
                .join(" ");
            assert!(line.contains(q.text), "line {}: {:?}", q.number, q.text);
        }
        for list in [lines::ALL, claim_lines::ALL] {
            assert!(list.windows(2).all(|w| w[0].number <= w[1].number));
        }
    }

    /// Force increments (3.5, `lines::FORCE_INCREMENTS`): disks approaching along `n` (from i
    /// to j) have `dV_n = (V(j) - V(i)) . n < 0`, so one step's `dF_n = k_n dV_n dT` is
    /// negative. As a force `dF_n n` on disk i it points away from j (repulsive) and the disks
    /// lose energy at the rate the spring stores it, `dF_n dV_n > 0`; as a force on disk j it
    /// would pull j toward i and feed the disks that energy a second time.
    #[test]
    fn force_increments_push_only_as_forces_on_disk_i() {
        let (pi, pj) = ([0.0, 0.0], [0.6, 0.8]);
        let n = [pj[0] - pi[0], pj[1] - pi[1]]; // unit length
        let (vi, vj) = ([0.3, 0.1], [-0.2, -0.4]);
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let dv_n = dot([vj[0] - vi[0], vj[1] - vi[1]], n);
        assert!(dv_n < 0.0, "approaching");
        let df_n = NORMAL_STIFFNESS * dv_n * TIME_STEP;
        let force = [df_n * n[0], df_n * n[1]];
        let towards_j = [pj[0] - pi[0], pj[1] - pi[1]];
        // On i, away from j; the same vector on j points toward i.
        assert!(dot(force, towards_j) < 0.0);
        // Power on the pair: force on i and reaction on j, then the other way round.
        let power = |on_i: f64| on_i * (dot(force, vi) - dot(force, vj));
        let stored = df_n * dv_n;
        let tol = 8.0 * f64::EPSILON * stored;
        assert!((power(1.0) + stored).abs() <= tol);
        assert!((power(-1.0) - stored).abs() <= tol);
    }

    /// Torque label (3.5, `lines::TORQUE_LABEL`): the torques of the tangential force, from the
    /// cross products, are `-F_t r(i)` on disk i and `-F_t r(j)` on disk j (ω counterclockwise,
    /// `t = (n_y, -n_x)`, contact point `r(i) n` from i's centre): the printed
    /// `tau(i, j) = -[F_t + D_t] r(i)` is the torque on i and `tau(j, i) = tau(i, j) r(j)/r(i)`
    /// the one on j, so the label "tau(j, i) is the torque applied to particle i" names the
    /// wrong one. With the printed assignment the contact's power on the pair is
    /// `-(F_n dV_n + F_t dV_t)`, the rate the springs store energy; with the label's it is off
    /// by `-F_t (r(j) - r(i)) (omega(i) - omega(j))`.
    #[test]
    fn torque_formula_is_the_torque_on_disk_i() {
        let angle: f64 = 0.7;
        let n = [angle.cos(), angle.sin()];
        let t = [n[1], -n[0]];
        let (ri, rj) = (SMALLEST_RADIUS, LARGEST_RADIUS);
        let (vi, vj) = ([0.03, -0.01], [-0.02, 0.015]);
        let (wi, wj) = (2.0, -3.0);
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
        let dv = [vj[0] - vi[0], vj[1] - vi[1]];
        let (dv_n, dv_t) = (dot(dv, n), dot(dv, t) + wi * ri + wj * rj);
        let kt = 0.1 * NORMAL_STIFFNESS;
        let (f_n, f_t) = (NORMAL_STIFFNESS * dv_n * TIME_STEP, kt * dv_t * TIME_STEP);
        let on_i = [f_n * n[0] + f_t * t[0], f_n * n[1] + f_t * t[1]];
        // Torques about each centre from the contact point and the force there.
        let tau_on_i = cross([ri * n[0], ri * n[1]], on_i);
        let tau_on_j = cross([-rj * n[0], -rj * n[1]], [-on_i[0], -on_i[1]]);
        let tau_ij = -f_t * ri;
        let tau_ji = tau_ij * rj / ri;
        let scale = f_t.abs() * rj;
        assert!((tau_on_i - tau_ij).abs() <= 8.0 * f64::EPSILON * scale);
        assert!((tau_on_j - tau_ji).abs() <= 8.0 * f64::EPSILON * scale);
        assert!(
            (tau_on_i - tau_ji).abs() > 1e6 * 8.0 * f64::EPSILON * scale,
            "the label's tau(j, i) is not the torque on i"
        );
        let power =
            |tau_i: f64, tau_j: f64| dot(on_i, vi) - dot(on_i, vj) + tau_i * wi + tau_j * wj;
        let stored = f_n * dv_n + f_t * dv_t;
        let tol = 16.0 * f64::EPSILON * (f_n.abs() + f_t.abs()) * (0.1 + 3.0 * rj);
        assert!((power(tau_ij, tau_ji) + stored).abs() <= tol);
        let off = -f_t * (rj - ri) * (wi - wj);
        assert!((power(tau_ji, tau_ij) + stored - off).abs() <= tol);
        assert!(off.abs() > 1e6 * tol);
    }

    /// Fig. 4-6 caption (4.2, `lines::NBS_CAPTION`): the mapping the text describes (a loop in
    /// ascending order, each particle becoming the head of its row's list) gives the text's
    /// example `18 -> 9 -> 5` for the row of 5, 18 and 9, and descending lists for every row,
    /// not the ascending lists the caption names.
    #[test]
    fn nbs_row_lists_descend_as_the_text_says() {
        let mut rows = vec![1; 19];
        for i in NBS_EXAMPLE_ROW {
            rows[i] = 0;
        }
        assert_eq!(nbs_row_lists(&rows, 2)[0], NBS_EXAMPLE_LIST);
        let rows: Vec<usize> = (0..40).map(|i| (7 * i + 3) % 5).collect();
        for (r, list) in nbs_row_lists(&rows, 5).iter().enumerate() {
            assert_eq!(list.len(), rows.iter().filter(|&&x| x == r).count());
            assert!(list.len() > 1 && list.windows(2).all(|w| w[0] > w[1]));
        }
    }

    /// Flow velocity (4.4, `lines::FLOW_VELOCITIES`): `H r = 1/2 rho V^2 C_d (2 r)` solved for V
    /// at both ends of the radius range. With H in N/m, as the simulations apply `H r` newtons,
    /// V is a tenth of the stated velocity; with H in N/cm (100 H N/m) it is the stated one to
    /// its last printed digit (0.766 is printed 0.76, so to within 0.01).
    #[test]
    fn flow_velocities_follow_h_in_newtons_per_centimetre() {
        for (h, stated) in DRAG_H.iter().zip(STATED_FLOW_VELOCITY) {
            for r in [SMALLEST_RADIUS, LARGEST_RADIUS] {
                let v = |h_si: f64| {
                    (2.0 * h_si * r / (WATER_DENSITY * DRAG_COEFFICIENT * 2.0 * r)).sqrt()
                };
                assert!((v(100.0 * h) - stated).abs() < 0.01, "H = {h}");
                assert!(rel(v(*h), stated) > 0.85, "H = {h}");
            }
        }
    }

    /// The missing critical case (5.1.1 `lines::THREE_SOLUTIONS`, 5.1.2 `lines::CASE_*`): 5.1.1
    /// announces three solutions and prints two; 5.1.2 lists `beta = 0`, `zeta < 1` and
    /// `zeta > 1`. At `zeta = 1` every printed form is 0/0. The critical solutions (double root
    /// `-omega`; `tau = omega t`) are `y / (m g / k) = (1 + tau) e^{-tau}` and
    /// `omega Delta / Delta'(0) = tau e^{-tau}`, which the oracle evaluates at `zeta = 1`; the
    /// printed forms tend to them from both sides with the zeta-derivatives, derived at
    /// `zeta = 1` from the oracle's entire form, `tau^3 e^{-tau}/3` and
    /// `(tau^3/3 - tau^2) e^{-tau}`. Remainder: the second zeta-derivative, a degree-4
    /// polynomial in tau times `e^{-tau}`, bounded here by `d^2 tau^4`; rounding of the
    /// over-damped forms `~ eps / sqrt(2 d)`.
    #[test]
    fn critically_damped_solution_is_missing_from_both_lists() {
        use printed::{
            overlap_over_damped as d_over, overlap_under_damped as d_under,
            wall_height_over_damped as y_over, wall_height_under_damped as y_under,
        };
        let d = 1e-4;
        for tau in [0.5, 1.3, 3.0] {
            for f in [y_under, y_over, d_under, d_over] {
                assert!(!f(1.0, tau).is_finite());
            }
            let osc = crate::damped::DampedOscillator {
                omega: 1.0,
                zeta: 1.0,
            };
            let decay = (-tau).exp();
            let (h, g) = (osc.unit_displacement(tau).pos, osc.unit_velocity(tau).pos);
            assert!((h - (1.0 + tau) * decay).abs() <= 8.0 * f64::EPSILON);
            assert!((g - tau * decay).abs() <= 8.0 * f64::EPSILON);
            let (dh, dg) = (
                tau.powi(3) / 3.0 * decay,
                (tau.powi(3) / 3.0 - tau * tau) * decay,
            );
            let tol = d * d * tau.powi(4) + 1e3 * f64::EPSILON;
            assert!((y_under(1.0 - d, tau) - (h - d * dh)).abs() <= tol);
            assert!((y_over(1.0 + d, tau) - (h + d * dh)).abs() <= tol);
            assert!((d_under(1.0 - d, tau) - (g - d * dg)).abs() <= tol);
            assert!((d_over(1.0 + d, tau) - (g + d * dg)).abs() <= tol);
        }
    }

    /// Over-damped collision (5.1.2, `lines::JOINT_PARTICLE`), disk mass, where the thesis's
    /// beta = 0.1 s is over-damped: the pulling-dashpot model never separates (a joint particle)
    /// and its contact lasts longer as beta grows; with no tension (3.5's contact) the disks part
    /// (`e > 0`) and the contact gets shorter as beta grows.
    #[test]
    fn over_damped_disks_part_unless_the_dashpot_pulls() {
        let m = disk_mass(WALL_RADIUS);
        let collision = |beta, model| HeadOnCollision {
            m1: m,
            m2: m,
            kn: NORMAL_STIFFNESS,
            beta,
            v0: COLLISION_V0,
            model,
        };
        let pulling = collision(
            COLLISION_BETA_CALLED_OVER_DAMPED,
            ContactModel::PullingDashpot,
        );
        assert!(pulling.zeta() > 1.0);
        assert_eq!(pulling.final_velocities(), None);
        let (v1, v2) = collision(COLLISION_BETA_CALLED_OVER_DAMPED, ContactModel::NoTension)
            .final_velocities()
            .unwrap();
        assert!(v2 - v1 > 0.01 * COLLISION_V0);
        let betas = [0.0, 0.001, 0.01, 0.05, COLLISION_BETA_CALLED_OVER_DAMPED];
        let durations = |model| -> Vec<Option<f64>> {
            betas
                .iter()
                .map(|&b| collision(b, model).contact_duration())
                .collect()
        };
        let nt: Vec<f64> = durations(ContactModel::NoTension)
            .into_iter()
            .flatten()
            .collect();
        assert!(nt.len() == betas.len() && nt.windows(2).all(|w| w[1] < w[0]));
        let pd: Vec<f64> = durations(ContactModel::PullingDashpot)
            .into_iter()
            .flatten()
            .collect();
        assert!(pd.len() == betas.len() - 1 && pd.windows(2).all(|w| w[1] > w[0]));
    }
}
