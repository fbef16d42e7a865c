//! The scene-and-run layer: what `dem run` is made of. A scene file ([`scene`]) is validated
//! and run ([`run`]) with the pair detection its size calls for ([`detection`]); a `[slope]`
//! scene runs the slope model ([`slope`]) on a packing file ([`packing`]); every scene is
//! checked against its predicted stable step ([`limits`]); a settling scene runs
//! until at rest ([`settle`]). [`heap`] is a small falling heap
//! for tests and benchmarks. Depends on the kernel (and the page crate's number format) only:
//! the products, verification, the study and the bench, are built on it.

pub mod detection;
pub mod heap;
pub mod limits;
pub mod packing;
pub mod perturb;
pub mod run;
pub mod run_loop;
pub mod scene;
pub mod settle;
pub mod slope;
