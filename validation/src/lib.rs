//! Everything around the kernel, in five module groups, each importing only the groups listed
//! before it (checked by `tests/architecture.rs`):
//!
//! 1. [`common`]: detection choice, the heap scene, markdown, plots, fits, timings, pages;
//! 2. [`scenes`]: the scene-and-run layer `dem run` is made of: the scene file
//!    ([`scenes::scene`]), the run loop ([`scenes::run`]), the slope model a `[slope]` scene
//!    runs ([`scenes::slope`]: drag, surface rules, springs, patterns, the Delta-S measure, the
//!    run loop and its checkpoints), packing files ([`scenes::packing`]) and the stability
//!    limits a scene is checked against ([`scenes::limits`]);
//! 3. [`study`]: the slope study of thesis chapters 4 and 5.2 ([`study::packing`]: the twelve
//!    packings; [`study::slope`]: the parametric study, its uncertainties, claims, ablations and
//!    page);
//! 4. [`verify`]: the verification harness (the section 5.1 cases, their errors against the
//!    oracles, the sweeps, the validation and stability pages);
//! 5. [`bench`]: the `dem bench` tables and the LAMMPS side-by-side.

pub mod bench;
pub mod common;
pub mod scenes;
pub mod study;
pub mod verify;
