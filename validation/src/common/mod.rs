//! What every other group uses: the detection a run composes ([`detection`]), the heap
//! scene ([`heap`]), markdown tables and numbers ([`markdown`]), SVG plots ([`plot`]), fits
//! and orders ([`fit`]), cached timings ([`timing`]) and report pages ([`page`]).

pub mod detection;
pub mod fit;
pub mod heap;
pub mod markdown;
pub mod page;
pub mod plot;
pub mod timing;
