//! `QuadAdaptiveFuzzy`: paper 001's adaptive fuzzy fault-tolerant
//! controller for gyro faults — a backstepping attitude loop with a fuzzy
//! approximator and a command filter, a sliding-mode rate loop with a
//! second fuzzy approximator and a switching term — under a PID position
//! loop with reference feed-forward. See [`law`] for the equations as
//! implemented and [`fuzzy`] for the basis functions.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod fuzzy;
#[forbid(unsafe_code)]
pub mod law;
#[forbid(unsafe_code)]
pub mod model;

pub use model::{AdaptiveFuzzyLaw, AdaptiveFuzzyVar, QuadAdaptiveFuzzy};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadAdaptiveFuzzy);
}
