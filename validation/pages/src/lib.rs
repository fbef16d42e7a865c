//! Page writing shared by the products (verification, the slope study, the bench): markdown
//! tables and numbers ([`markdown`]), SVG plots ([`plot`]), fits and orders ([`fit`]), stored
//! run times ([`timing`]) and report pages with their provenance ([`page`]). Depends on no
//! crate of the workspace.

pub mod fit;
pub mod markdown;
pub mod page;
pub mod plot;
pub mod timing;
