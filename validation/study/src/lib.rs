//! The slope study of thesis chapters 4 and 5.2: the twelve packings ([`packing`]) and the
//! parametric study of flow-generated displacement on reinforced slopes ([`slope`]), run on
//! the slope model of [`dem_scene::slope`]; the statistics both quote ([`stats`]).

pub mod packing;
pub mod slope;
pub mod stats;
