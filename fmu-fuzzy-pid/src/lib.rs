//! `QuadFuzzyPID`: paper 000's fuzzy gain-scheduled PID as a controller
//! FMU with the project's shared interface.
//!
//! * [`scheduler`] — the fuzzy gain scheduler: per loop, a Mamdani rule
//!   base (a MATLAB `.fis` file) maps the error and its rate to increments
//!   of Kp, Ki, Kd (paper 000, Table 2).
//! * [`model`] — the variable table and the law: the shared cascaded PID
//!   (`controller_core`) with the altitude, roll and pitch gains scheduled.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod model;
#[forbid(unsafe_code)]
pub mod scheduler;

pub use model::{FuzzyPidLaw, FuzzyPidVar, QuadFuzzyPid};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadFuzzyPid);
}
