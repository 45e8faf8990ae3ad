//! `QuadPID`: the baseline cascaded PID controller FMU.
//!
//! * [`interface`] — the variables every controller FMU shares.
//! * [`pid`] — the controller itself (pure Rust).
//! * [`model`] — its variable table and the glue to the FMI layer.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod interface;
#[forbid(unsafe_code)]
pub mod model;
#[forbid(unsafe_code)]
pub mod pid;

pub use model::{PidVar, QuadPid};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadPid);
}
