//! The generated reports of `dem report`: Markdown pages with embedded SVG figures. Every
//! number in them is computed here, except quotations, which come from
//! [`dem_oracles::thesis_quotes`] and are labelled as quotes.

pub mod amplification;
pub mod chung_ooi;
pub mod collision;
pub mod column;
pub mod convergence;
pub mod discrete;
pub mod errata;
pub mod figures;
pub mod friction;
pub mod modes;
pub mod restitution;
pub mod work_precision;

use dem_pages::page::{assemble, Page, Provenance, Section};

/// The sections of the validation page.
pub fn validation_sections() -> Vec<Box<dyn Fn() -> Section + Send + Sync>> {
    vec![
        Box::new(discrete::section),
        Box::new(convergence::section),
        Box::new(collision::section),
        Box::new(column::section),
        Box::new(amplification::section),
        Box::new(restitution::section),
        Box::new(friction::section),
        Box::new(chung_ooi::section),
        Box::new(modes::section),
        Box::new(figures::sweep_tables::section),
        Box::new(figures::settling::section),
        Box::new(figures::time_step::section),
        Box::new(figures::global_damping::section),
        Box::new(figures::velocity_error::section),
        Box::new(figures::velocities::section),
        Box::new(figures::conservation::section),
        Box::new(work_precision::section),
        Box::new(errata::pointer),
    ]
}

/// The validation page (`reports/validation.md`).
pub fn validation_page(prov: &Provenance, tick: &(dyn Fn() + Sync)) -> Page {
    assemble(
        "validation.md",
        "Validation of the DEM kernel against closed-form solutions",
        INTRO,
        prov,
        validation_sections(),
        tick,
    )
}

/// The errata page (`reports/errata.md`): every erratum of the thesis the project has found.
pub fn errata_page(prov: &Provenance, tick: &(dyn Fn() + Sync)) -> Page {
    assemble(
        "errata.md",
        "Thesis errata",
        errata::INTRO,
        prov,
        vec![Box::new(errata::section)],
        tick,
    )
}

const INTRO: &str =
    "The scenes are those of thesis section 5.1: a 7.5 mm disk settling on a rigid \
wall from rest, just touching (5.1.1), and two 7.5 mm disks in a head-on collision at 1 cm/s \
(5.1.2), with Table 4-1's density and K_n = 200 N/m. Mass model: sphere (m = 4/3 pi r^3 rho = \
4.524e-3 kg) unless a table says otherwise. The kernel implements the no-tension contact: the \
total normal force F_n + D_n is clamped so it never pulls, so collisions are compared with the \
no-tension oracle (Schwager & Pöschel 2007) unless stated; the thesis's own analytic model, where \
the dashpot may pull and the contact ends at zero overlap, is shown beside it.";
