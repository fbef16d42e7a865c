//! Kernel runs held against the oracles: error norms and observed orders.

pub mod collision;
pub mod discrete;
pub mod wall;
