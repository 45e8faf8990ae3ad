//! `QuadMamdani`: paper 002's six-loop Mamdani fuzzy flight controller (no
//! PID) as a controller FMU with the project's shared interface.
//!
//! * [`model`] — the variable table and the law: FLC X / FLC Y → desired
//!   pitch / roll, FLC θ / FLC φ / FLC Z / FLC ψ → PWM terms, the paper's
//!   mixing with documented saturation priorities, PWM → `motor_cmd`. Each
//!   FLC's `.fis` rule base is a `controller_core::rule_base::RuleBase<1>`
//!   (shared with QuadFuzzyPID), serialized as its text with the FMU state.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod model;

pub use model::{MamdaniLaw, MamdaniVar, QuadMamdani};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadMamdani);
}
