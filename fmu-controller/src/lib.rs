//! `QuadPID`: the baseline cascaded PID controller FMU.
//!
//! Everything but its identity lives in `controller-core` (the shared rows,
//! the cascaded PID with its presets, the mixer, the sampling); [`model`]
//! only names the FMU and picks the law.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod model;

pub use controller_core::{interface, pid};
pub use model::{PidLaw, PidVar, QuadPid};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadPid);
}
