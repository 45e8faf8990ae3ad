//! `QuadMamdani`: paper 002's six-loop Mamdani fuzzy flight controller (no
//! PID) as a controller FMU with the project's shared interface.
//!
//! * [`rule_base`] — one loaded `.fis` rule base (2 inputs, 1 output) with
//!   its engine; serialized as its text with the FMU state.
//! * [`model`] — the variable table and the law: FLC X / FLC Y → desired
//!   pitch / roll, FLC θ / FLC φ / FLC Z / FLC ψ → PWM terms, the paper's
//!   mixing with documented saturation priorities, PWM → `motor_cmd`.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod model;
#[forbid(unsafe_code)]
pub mod rule_base;

pub use model::{MamdaniLaw, MamdaniVar, QuadMamdani};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadMamdani);
}
