//! What every controller FMU of this project shares, written once:
//!
//! * [`interface`] and [`rows`] — the variables: the common inputs (named as
//!   the plant's outputs) and `motor_cmd`, the diagnostics, the sample
//!   period, the assumed airframe, and the cascaded PID's gains;
//!   [`controller_variables!`] puts them first in every controller's table.
//! * [`pid`] — the cascaded PID (position → attitude → body rate), its two
//!   gain presets, the gain schedule hook, and the thrust/torque → motor
//!   [`pid::Mixer`] with its saturation priorities.
//! * [`position`] — the position loop (with optional reference
//!   feed-forward) the cascaded PID and QuadAdaptiveFuzzy share.
//! * [`sampled`] — [`sampled::Sampled`], the generic FMI model of a
//!   sampled controller: a controller crate supplies a [`ControlLaw`] and
//!   its extra rows, and `Sampled<Law>` does the sampling, the step bound,
//!   reading the measurements and writing the outputs.
//!
//! Adding a controller FMU: see ARCHITECTURE.md, "How to add a controller
//! FMU".
#![forbid(unsafe_code)]

pub mod gyro_fdi;
pub mod interface;
pub mod pid;
pub mod position;
pub mod rows;
pub mod rule_base;
pub mod sampled;

pub use pid::{CascadedPid, Diagnostics, Gains, LoopGains, Measurement, Mixer, Reference, Schedule};
pub use position::{Feedforward, PositionCommand, PositionLoop};
pub use sampled::{ControlLaw, Sampled};

/// The FMI layer, for [`controller_variables!`] expansions.
#[doc(hidden)]
pub use fmi2_cs as __fmi2_cs;

use airframe::{Layout, PAPER_002, Params};
use fmi2_cs::{ModelResult, VariableGroup, Vars};

/// Declares a controller's variable table: the common rows first (the
/// interface, diagnostics, sampling, the assumed airframe, the gyro FDI —
/// [`Common`]), then, after `with_pid_gains;`, the cascaded PID's gain rows
/// ([`WithPidGains`]), then the controller's own rows. `gyro_fdi_on;` (after
/// `with_pid_gains;` if both) makes the gyro FDI's default on (`gyro_fdi = 1`;
/// the rows are in every table, off by default). `with_pid_gains(reference_feedforward = 1.0);`
/// (before `gyro_fdi_bias;`) starts the position loop's reference feed-forward at that scale
/// instead of the group's 0:
///
/// ```ignore
/// controller_core::controller_variables! {
///     pub enum FuzzyPidVar;
///     with_pid_gains;
///     KpAltitude => V::output("kp_altitude", 1, "…").discrete(),
/// }
/// ```
///
/// Because the shared rows come first and in one order, the indices of
/// [`Common`] and [`WithPidGains`] are valid rows of every table declared
/// with them, and the shared code reads them by those names.
#[macro_export]
macro_rules! controller_variables {
    (@common $fdi:ident, $vis:vis enum $name:ident; $($rest:tt)*) => {
        $crate::__fmi2_cs::variables! {
            $vis enum $name;
            PositionRef => $crate::interface::POSITION_REF,
            YawRef => $crate::interface::YAW_REF,
            PositionMeasured => $crate::interface::POSITION_MEASURED,
            VelocityMeasured => $crate::interface::VELOCITY_MEASURED,
            AttitudeMeasured => $crate::interface::ATTITUDE_MEASURED,
            Gyro => $crate::interface::GYRO,
            Accelerometer => $crate::interface::ACCELEROMETER,
            MotorCmd => $crate::interface::MOTOR_CMD,
            ThrustCmd => $crate::rows::THRUST_CMD,
            TorqueCmd => $crate::rows::TORQUE_CMD,
            AttitudeRef => $crate::rows::ATTITUDE_REF,
            MixerSaturated => $crate::rows::MIXER_SATURATED,
            SamplePeriod => $crate::rows::SAMPLE_PERIOD,
            MaxSamplesPerStep => $crate::rows::MAX_SAMPLES_PER_STEP,
            AssumedAirframe => group $crate::AssumedAirframe,
            GyroFdi => $crate::rows::$fdi,
            GyroFdiExcitation => $crate::rows::GYRO_FDI_EXCITATION,
            GyroFdiScaleThreshold => $crate::rows::GYRO_FDI_SCALE_THRESHOLD,
            GyroFdiConfirmTime => $crate::rows::GYRO_FDI_CONFIRM_TIME,
            GyroFdiAttitudeStd => $crate::rows::GYRO_FDI_ATTITUDE_STD,
            GyroFdiAccelNoise => $crate::rows::GYRO_FDI_ACCEL_NOISE,
            GyroFdiBiasTimeConstant => $crate::rows::GYRO_BIAS_TIME_CONSTANT,
            GyroFdiBiasEstimate => $crate::rows::GYRO_BIAS_ESTIMATE,
            GyroFaultDetected => $crate::rows::GYRO_FAULT_DETECTED,
            GyroFaultTime => $crate::rows::GYRO_FAULT_TIME,
            GyroRateEstimate => $crate::rows::GYRO_RATE_ESTIMATE,
            GyroScaleEstimate => $crate::rows::GYRO_SCALE_ESTIMATE,
            $($rest)*
        }
    };
    (@pid $fdi:ident, $vis:vis enum $name:ident; $($rest:tt)*) => {
        $crate::controller_variables! {
            @common $fdi, $vis enum $name;
            GainPreset => $crate::rows::GAIN_PRESET,
            Gains => group $crate::Gains,
            Feedforward => group $crate::Feedforward,
            $($rest)*
        }
    };
    (@pid_ff $ff:expr, $fdi:ident, $vis:vis enum $name:ident; $($rest:tt)*) => {
        $crate::controller_variables! {
            @common $fdi, $vis enum $name;
            GainPreset => $crate::rows::GAIN_PRESET,
            Gains => group $crate::Gains,
            Feedforward => group $crate::Feedforward where { "reference_feedforward" = $ff },
            $($rest)*
        }
    };
    ($vis:vis enum $name:ident; with_pid_gains(reference_feedforward = $ff:expr); gyro_fdi_bias; $($rest:tt)*) => {
        $crate::controller_variables! { @pid_ff $ff, GYRO_FDI_BIAS, $vis enum $name; $($rest)* }
    };
    ($vis:vis enum $name:ident; with_pid_gains; gyro_fdi_bias; $($rest:tt)*) => {
        $crate::controller_variables! { @pid GYRO_FDI_BIAS, $vis enum $name; $($rest)* }
    };
    ($vis:vis enum $name:ident; with_pid_gains; gyro_fdi_on; $($rest:tt)*) => {
        $crate::controller_variables! { @pid GYRO_FDI_ON, $vis enum $name; $($rest)* }
    };
    ($vis:vis enum $name:ident; with_pid_gains; $($rest:tt)*) => {
        $crate::controller_variables! { @pid GYRO_FDI_OFF, $vis enum $name; $($rest)* }
    };
    ($vis:vis enum $name:ident; gyro_fdi_on; $($rest:tt)*) => {
        $crate::controller_variables! { @common GYRO_FDI_ON, $vis enum $name; $($rest)* }
    };
    ($vis:vis enum $name:ident; $($rest:tt)*) => {
        $crate::controller_variables! { @common GYRO_FDI_OFF, $vis enum $name; $($rest)* }
    };
}

// `Common`: the rows every controller table starts with.
controller_variables! {
    pub enum Common;
}

// `WithPidGains`: the rows of a table declared `with_pid_gains` — `Common`,
// then the cascaded PID's gains.
controller_variables! {
    pub enum WithPidGains;
    with_pid_gains;
}

/// Whether `table` starts with the rows of `prefix` (names and order): a
/// check each controller crate's tests run on its table.
pub fn starts_with(table: &[fmi2_cs::Variable], prefix: &[fmi2_cs::Variable]) -> bool {
    table.len() >= prefix.len() && table.iter().zip(prefix).all(|(a, b)| a.name == b.name && a.len == b.len)
}

/// The airframe a controller assumes (defaults: the plant's, paper 002's airframe): the same
/// FMI parameters in every controller, declared here once.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, fmi2_cs::VariableGroup)]
pub struct AssumedAirframe {
    /// Assumed vehicle mass
    #[fmi(start = PAPER_002.mass, unit = "kg", range = (1e-3, 1e4))]
    pub mass: f64,
    /// Assumed gravitational acceleration
    #[fmi(start = PAPER_002.gravity, unit = "m/s2", range = (0.0, 100.0))]
    pub gravity: f64,
    /// Assumed principal moments of inertia
    #[fmi(start = PAPER_002.inertia, unit = "kg.m2", range = (1e-6, 1e4))]
    pub inertia: [f64; 3],
    /// Assumed arm length
    #[fmi(start = PAPER_002.arm_length, unit = "m", range = (1e-3, 100.0))]
    pub arm_length: f64,
    /// Assumed thrust of one rotor at motor_cmd = 1
    #[fmi(start = PAPER_002.max_rotor_thrust, unit = "N", range = (1e-3, 1e6))]
    pub max_rotor_thrust: f64,
    /// Assumed thrust curve shape a (thrust = max*((1-a) cmd + a cmd^2)); the mixer inverts it
    #[fmi(start = PAPER_002.thrust_curve_quadratic, range = (0.0, 1.0))]
    pub thrust_curve_quadratic: f64,
    /// Assumed reaction torque per newton of thrust
    #[fmi(start = PAPER_002.yaw_moment_coefficient, unit = "m", range = (1e-6, 10.0))]
    pub yaw_moment_coefficient: f64,
    /// Assumed layout: 1 = plus, 2 = X (as the plant)
    #[fmi(integer, start = 1, range = (1.0, 2.0))]
    pub rotor_layout: Layout,
}

impl AssumedAirframe {
    /// As airframe parameters; what a controller does not assume is paper 002's.
    pub fn params(&self) -> Params {
        Params {
            mass: self.mass,
            gravity: self.gravity,
            inertia: self.inertia,
            arm_length: self.arm_length,
            layout: self.rotor_layout,
            max_rotor_thrust: self.max_rotor_thrust,
            thrust_curve_quadratic: self.thrust_curve_quadratic,
            yaw_moment_coefficient: self.yaw_moment_coefficient,
            ..PAPER_002
        }
    }
}

/// The airframe the controller assumes, from the [`Common`] rows.
pub fn airframe_from(vars: &Vars) -> Params {
    AssumedAirframe::read(vars, vars.vr_of(Common::AssumedAirframe)).params()
}

/// The cascaded PID's gains, from the [`WithPidGains`] rows.
pub fn gains_from(vars: &Vars) -> Gains {
    Gains::read(vars, vars.vr_of(WithPidGains::Gains))
}

/// The cascaded PID of a table declared `with_pid_gains`: its gains and the position loop's
/// reference feed-forward from the rows.
pub fn pid_from(vars: &Vars, airframe: Params) -> Result<CascadedPid, String> {
    let feedforward = Feedforward::read(vars, vars.vr_of(WithPidGains::Feedforward));
    Ok(CascadedPid::new(gains_from(vars), airframe)?.with_feedforward(feedforward))
}

/// Fills the gain rows the master has not set with `g` (a preset).
pub fn apply_gains(vars: &mut Vars, g: &Gains) {
    g.write_defaults(vars, vars.vr_of(WithPidGains::Gains));
}

/// The `gain_preset` hook of a table declared `with_pid_gains`: call it
/// from [`ControlLaw::on_set`].
pub fn on_set_gain_preset(vars: &mut Vars, row: usize) -> ModelResult {
    if row == WithPidGains::GainPreset as usize {
        let code = vars.integer(WithPidGains::GainPreset);
        let preset = Gains::preset(code).ok_or_else(|| format!("unknown gain_preset {code}"))?;
        apply_gains(vars, &preset);
    }
    Ok(())
}
