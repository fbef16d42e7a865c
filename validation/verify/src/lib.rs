//! The verification harness: the section 5.1 scenes recorded step by step ([`cases`]), their
//! errors against the oracles ([`compare`]), the dt / beta / alpha / mass-model sweeps
//! ([`sweep`]), the validation and errata pages ([`report`]) and the measured stable steps
//! with their page ([`stability`]).

pub mod cases;
pub mod compare;
pub mod report;
pub mod stability;
pub mod sweep;
