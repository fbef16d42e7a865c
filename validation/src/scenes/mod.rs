//! The scene-and-run layer: what `dem run` is made of. A scene file ([`scene`]) is validated
//! and run ([`run`]); a `[slope]` scene runs the slope model ([`slope`]) on a packing file
//! ([`packing`]); every scene is checked against its predicted stable step ([`limits`]).

pub mod limits;
pub mod packing;
pub mod run;
pub mod scene;
pub mod slope;
