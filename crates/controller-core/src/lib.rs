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
use fmi2_cs::{ModelResult, Vars};

/// Declares a controller's variable table: the common rows first (the
/// interface, diagnostics, sampling, the assumed airframe, the gyro FDI —
/// [`Common`]), then, after `with_pid_gains;`, the cascaded PID's gain rows
/// ([`WithPidGains`]), then the controller's own rows. `gyro_fdi_on;` (after
/// `with_pid_gains;` if both) makes the gyro FDI's default on (`gyro_fdi = 1`;
/// the rows are in every table, off by default):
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
            Mass => $crate::rows::MASS,
            Gravity => $crate::rows::GRAVITY,
            Inertia => $crate::rows::INERTIA,
            ArmLength => $crate::rows::ARM_LENGTH,
            MaxRotorThrust => $crate::rows::MAX_ROTOR_THRUST,
            ThrustCurveQuadratic => $crate::rows::THRUST_CURVE_QUADRATIC,
            YawMomentCoefficient => $crate::rows::YAW_MOMENT_COEFFICIENT,
            RotorLayout => $crate::rows::ROTOR_LAYOUT,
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
            PositionKp => $crate::rows::POSITION_KP,
            PositionKi => $crate::rows::POSITION_KI,
            PositionKd => $crate::rows::POSITION_KD,
            PositionIVelocityWeight => $crate::rows::POSITION_I_VELOCITY_WEIGHT,
            AltitudeKp => $crate::rows::ALTITUDE_KP,
            AltitudeKi => $crate::rows::ALTITUDE_KI,
            AltitudeKd => $crate::rows::ALTITUDE_KD,
            AltitudeIVelocityWeight => $crate::rows::ALTITUDE_I_VELOCITY_WEIGHT,
            TiltKp => $crate::rows::TILT_KP,
            TiltKi => $crate::rows::TILT_KI,
            TiltKd => $crate::rows::TILT_KD,
            YawKp => $crate::rows::YAW_KP,
            RateKp => $crate::rows::RATE_KP,
            YawRateKp => $crate::rows::YAW_RATE_KP,
            MaxTilt => $crate::rows::MAX_TILT,
            MaxTiltRate => $crate::rows::MAX_TILT_RATE,
            MaxYawRate => $crate::rows::MAX_YAW_RATE,
            MaxVerticalAccel => $crate::rows::MAX_VERTICAL_ACCEL,
            IntegralLimit => $crate::rows::INTEGRAL_LIMIT,
            ReferenceFeedforward => $crate::rows::REFERENCE_FEEDFORWARD,
            ReferenceBandwidth => $crate::rows::REFERENCE_BANDWIDTH,
            $($rest)*
        }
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

/// The airframe the controller assumes, from the [`Common`] rows.
pub fn airframe_from(vars: &Vars) -> Params {
    use Common as C;
    Params {
        mass: vars.scalar(C::Mass),
        gravity: vars.scalar(C::Gravity),
        inertia: vars.array::<3>(C::Inertia),
        arm_length: vars.scalar(C::ArmLength),
        layout: Layout::from_code(vars.integer(C::RotorLayout)).unwrap_or(Layout::Plus),
        max_rotor_thrust: vars.scalar(C::MaxRotorThrust),
        thrust_curve_quadratic: vars.scalar(C::ThrustCurveQuadratic),
        yaw_moment_coefficient: vars.scalar(C::YawMomentCoefficient),
        ..PAPER_002
    }
}

/// The cascaded PID's gains, from the [`WithPidGains`] rows.
pub fn gains_from(vars: &Vars) -> Gains {
    use WithPidGains as P;
    Gains {
        xy_kp: vars.scalar(P::PositionKp),
        xy_ki: vars.scalar(P::PositionKi),
        xy_kd: vars.scalar(P::PositionKd),
        xy_i_velocity_weight: vars.scalar(P::PositionIVelocityWeight),
        z_kp: vars.scalar(P::AltitudeKp),
        z_ki: vars.scalar(P::AltitudeKi),
        z_kd: vars.scalar(P::AltitudeKd),
        z_i_velocity_weight: vars.scalar(P::AltitudeIVelocityWeight),
        tilt_kp: vars.scalar(P::TiltKp),
        tilt_ki: vars.scalar(P::TiltKi),
        tilt_kd: vars.scalar(P::TiltKd),
        yaw_kp: vars.scalar(P::YawKp),
        rate_kp: vars.scalar(P::RateKp),
        yaw_rate_kp: vars.scalar(P::YawRateKp),
        max_tilt: vars.scalar(P::MaxTilt),
        max_tilt_rate: vars.scalar(P::MaxTiltRate),
        max_yaw_rate: vars.scalar(P::MaxYawRate),
        max_vertical_accel: vars.scalar(P::MaxVerticalAccel),
        integral_limit: vars.scalar(P::IntegralLimit),
    }
}

/// The cascaded PID of a table declared `with_pid_gains`: its gains and the position loop's
/// reference feed-forward from the rows.
pub fn pid_from(vars: &Vars, airframe: Params) -> Result<CascadedPid, String> {
    use WithPidGains as P;
    let feedforward =
        Feedforward { gain: vars.scalar(P::ReferenceFeedforward), bandwidth: vars.scalar(P::ReferenceBandwidth) };
    Ok(CascadedPid::new(gains_from(vars), airframe)?.with_feedforward(feedforward))
}

/// Fills the gain rows the master has not set with `g` (a preset).
pub fn apply_gains(vars: &mut Vars, g: &Gains) {
    use WithPidGains as P;
    let rows = [
        (P::PositionKp, g.xy_kp),
        (P::PositionKi, g.xy_ki),
        (P::PositionKd, g.xy_kd),
        (P::PositionIVelocityWeight, g.xy_i_velocity_weight),
        (P::AltitudeKp, g.z_kp),
        (P::AltitudeKi, g.z_ki),
        (P::AltitudeKd, g.z_kd),
        (P::AltitudeIVelocityWeight, g.z_i_velocity_weight),
        (P::TiltKp, g.tilt_kp),
        (P::TiltKi, g.tilt_ki),
        (P::TiltKd, g.tilt_kd),
        (P::YawKp, g.yaw_kp),
        (P::RateKp, g.rate_kp),
        (P::YawRateKp, g.yaw_rate_kp),
        (P::MaxTilt, g.max_tilt),
        (P::MaxTiltRate, g.max_tilt_rate),
        (P::MaxYawRate, g.max_yaw_rate),
        (P::MaxVerticalAccel, g.max_vertical_accel),
        (P::IntegralLimit, g.integral_limit),
    ];
    for (row, value) in rows {
        vars.set_default(row, &[value]);
    }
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
