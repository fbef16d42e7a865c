//! Granular packings for the slope study (thesis sections 4.1 and 4.5): specimen generation
//! by the triangulation method of Cui & O'Sullivan (2003) ([`generate`]), settled under
//! gravity to a stated rest criterion as scenes with a `[settle]` table ([`study`]), pictures
//! ([`svg`]), ParaView output ([`vtk`]) and the twelve packings of the thesis with their report
//! page ([`study`], [`page`]). The state, its file, its measurements, the rest criterion and
//! the body force are in [`dem_scene::packing`].

pub mod clearance;
pub mod design;
pub mod domain;
pub mod figures;
pub mod generate;
pub mod page;
pub mod study;
pub mod svg;
pub mod vtk;

pub use domain::Domain;
pub use generate::{generate, Disk, DiskKind, Dropped, GenerationError, GenerationSpec, Specimen};
