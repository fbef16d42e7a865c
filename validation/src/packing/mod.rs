//! Granular packings for the slope study (thesis sections 4.1 and 4.5): specimen generation
//! by the triangulation method of Cui & O'Sullivan (2003) ([`generate`]), settling under
//! gravity to a stated rest criterion ([`settle`]), the horizontal body-force procedure that
//! flattens a heap ([`body_force`]), measurements ([`measure`]), packing files that resume
//! exactly ([`file`]), pictures ([`svg`]), ParaView output ([`vtk`]) and the twelve packings of
//! the thesis with their report page ([`study`], [`page`]).

pub mod body_force;
pub mod clearance;
pub mod design;
pub mod domain;
pub mod figures;
pub mod file;
pub mod generate;
pub mod measure;
pub mod page;
pub mod settle;
pub mod state;
pub mod study;
pub mod svg;
pub mod vtk;

pub use body_force::HorizontalBodyForce;
pub use domain::Domain;
pub use generate::{generate, Disk, DiskKind, Dropped, GenerationError, GenerationSpec, Specimen};
pub use settle::{settle, Criterion, Residual, SettleError, Settled};
pub use state::{
    box_walls, particles_at_rest, settling_sim, PackingSim, PackingState, SettlingLaw,
};
