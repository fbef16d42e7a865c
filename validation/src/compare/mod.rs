//! Kernel runs held against the oracles: error norms and observed orders.

pub mod discrete;
pub mod wall;
pub mod collision;
