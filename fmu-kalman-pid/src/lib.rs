//! `QuadKalmanPID`: paper 001's "traditional Kalman filter-based approach"
//! — the project's cascaded PID (`controller-core`) fed by a multiplicative
//! extended Kalman filter ([`filter::Mekf`]) that estimates the attitude
//! and the gyro bias from the faulty `gyro`, `attitude_measured` and
//! (optionally) the `accelerometer`.
#![deny(unsafe_code)]
#![allow(non_snake_case)] // the library (and so the crate) is named after the modelIdentifier

#[forbid(unsafe_code)]
pub mod filter;
#[forbid(unsafe_code)]
pub mod model;

pub use model::{KalmanPidLaw, KalmanPidVar, QuadKalmanPid};

#[cfg(feature = "fmi-export")]
#[allow(unsafe_code)]
mod exports {
    fmi2_cs::export_fmi2!(crate::model::QuadKalmanPid);
}
