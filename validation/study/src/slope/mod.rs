//! The parametric study of thesis 5.2 on the slope model ([`dem_scene::slope`]): its runs
//! ([`study`]; with the copies and reruns, [`catalog`]), perturbed copies and the implicit scheme's ensemble check ([`ensemble`]), the
//! thesis's numbers beside ours ([`findings`]), its directional claims ([`claims`]), the silent
//! choices rerun ([`ablation`]), the specimens' slopes against their targets ([`specimens`]),
//! the analysis ([`analysis`]), figures and the page ([`page`],
//! [`figures`]), and synthetic heaps for tests ([`synthetic`]).

pub mod ablation;
pub mod analysis;
pub mod catalog;
pub mod claims;
pub mod ensemble;
pub mod figures;
pub mod findings;
pub mod page;
pub mod specimens;
pub mod study;
pub mod synthetic;
