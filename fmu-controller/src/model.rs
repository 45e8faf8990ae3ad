//! `QuadPID` as an FMI model: the common controller interface, the PID's
//! parameters, and the sampling logic.

use airframe::{Layout, PAPER_002, Params};
use fmi2_cs::{Context, DefaultExperiment, Log, Model, ModelResult, Variable as V, Vars};
use serde::{Deserialize, Serialize};

use crate::interface;
use crate::pid::{CascadedPid, Gains, Measurement, Reference};

const G: Gains = Gains::TUNED;

/// Upper bound of every gain: far beyond any stable tuning (0.02 s rotor
/// lag, millisecond sampling), and with it (and the other upper bounds)
/// every product the controller forms stays finite — unbounded gains or
/// inertias let a huge finite value make an infinite torque and 0·∞ = NaN
/// in the mixer.
const GAIN_MAX: f64 = 1e4;

fmi2_cs::variables! {
    pub enum PidVar;
    PositionRef => interface::POSITION_REF,
    YawRef => interface::YAW_REF,
    PositionMeasured => interface::POSITION_MEASURED,
    VelocityMeasured => interface::VELOCITY_MEASURED,
    AttitudeMeasured => interface::ATTITUDE_MEASURED,
    Gyro => interface::GYRO,
    Accelerometer => interface::ACCELEROMETER,
    MotorCmd => interface::MOTOR_CMD,
    // ---- diagnostics
    ThrustCmd => V::output("thrust_cmd", 1, "Total thrust the controller demands").unit("N").discrete(),
    TorqueCmd => V::output("torque_cmd", 3, "Body torque the controller demands (x forward, y left, z up)").unit("N.m").discrete(),
    AttitudeRef => V::output("attitude_ref", 3, "Roll and pitch references from the position loop, and yaw_ref").unit("rad").discrete(),
    MixerSaturated => V::boolean_output("mixer_saturated", "A rotor command hit 0 or 1 (yaw authority was reduced first)"),
    // ---- sampling
    SamplePeriod => V::parameter("sample_period", 1, &[0.005],
        "Controller sample period. Updates happen at start_time + k*sample_period inside each fmi2DoStep; outputs hold between updates; any communication step size works")
        .unit("s").range(1e-4, 1.0),
    MaxSamplesPerStep => V::integer_parameter("max_samples_per_step", 1,
        "Largest number of controller updates (sample instants) one fmi2DoStep may run; a longer communication step is refused with an error instead of hanging the host (a 1e6 s step at 5 ms would be 2e8 updates)")
        .start(&[1_000_000.0]).range(1.0, 1e9),
    // ---- the airframe the controller assumes (defaults = the plant's defaults)
    Mass => V::parameter("mass", 1, &[PAPER_002.mass], "Assumed vehicle mass").unit("kg").range(1e-3, 1e4),
    Gravity => V::parameter("gravity", 1, &[PAPER_002.gravity], "Assumed gravitational acceleration").unit("m/s2").range(0.0, 100.0),
    Inertia => V::parameter("inertia", 3, &PAPER_002.inertia, "Assumed principal moments of inertia").unit("kg.m2").range(1e-6, 1e4),
    ArmLength => V::parameter("arm_length", 1, &[PAPER_002.arm_length], "Assumed arm length").unit("m").range(1e-3, 100.0),
    MaxRotorThrust => V::parameter("max_rotor_thrust", 1, &[PAPER_002.max_rotor_thrust], "Assumed thrust of one rotor at motor_cmd = 1").unit("N").range(1e-3, 1e6),
    ThrustCurveQuadratic => V::parameter("thrust_curve_quadratic", 1, &[PAPER_002.thrust_curve_quadratic],
        "Assumed thrust curve shape a (thrust = max*((1-a) cmd + a cmd^2)); the mixer inverts it").range(0.0, 1.0),
    YawMomentCoefficient => V::parameter("yaw_moment_coefficient", 1, &[PAPER_002.yaw_moment_coefficient], "Assumed reaction torque per newton of thrust").unit("m").range(1e-6, 10.0),
    RotorLayout => V::integer_parameter("rotor_layout", 1, "Assumed layout: 1 = plus, 2 = X (as the plant)").range(1.0, 2.0),
    // ---- gains
    GainPreset => V::integer_parameter("gain_preset", 1,
        "Gain preset; sets the defaults of every gain, velocity weight and limit below (those set explicitly keep their value). 1 = tuned (the default): altitude Kp 6.25, Ki 10, Kd 6.1, velocity weight 0.72 s; position Kp 3.24, Ki 3.24, Kd 4.24, velocity weight 1 s; roll/pitch Kp 10, Ki 4; integral_limit 0.5 (1 m altitude and x steps: < 1 % overshoot, inside 5 cm within 2.3 s, no slow integral tail). 2 = paper 000 Table 1 exactly, for reproducing the paper: altitude Kp 1.5, Ki 1, Kd 1.8 (zeta ~ 0.31: 55 % overshoot on a 1 m step); roll/pitch Kp 10, Ki 0.05; position Kp 2.25, Ki 0.05, Kd 2.4; velocity weights 0; integral_limit 2. Both: rate_kp 25, yaw_kp 3, yaw_rate_kp 8, max_tilt 0.5 rad, max_tilt_rate 4 rad/s, max_yaw_rate 2 rad/s, max_vertical_accel 5 m/s2")
        .range(1.0, 2.0),
    PositionKp => V::parameter("position_kp", 1, &[G.xy_kp], "Horizontal position loop P gain (acceleration per metre)").unit("1/s2").range(0.0, GAIN_MAX),
    PositionKi => V::parameter("position_ki", 1, &[G.xy_ki], "Horizontal position loop I gain").unit("1/s3").range(0.0, GAIN_MAX),
    PositionKd => V::parameter("position_kd", 1, &[G.xy_kd], "Horizontal position loop D gain (on measured velocity)").unit("1/s").range(0.0, GAIN_MAX),
    PositionIVelocityWeight => V::parameter("position_i_velocity_weight", 1, &[G.xy_i_velocity_weight],
        "w: the horizontal integrators integrate (error - w * velocity) instead of the error; 0 = plain PID (Table 1). With w > 0 the integral holds only disturbance compensation and returns to 0 after a reference step, so a step has no slow integral tail (an outer P loop of gain 1/w on a velocity PI)").unit("s").range(0.0, 10.0),
    AltitudeKp => V::parameter("altitude_kp", 1, &[G.z_kp], "Altitude P gain (gain_preset 2, paper 000 Table 1: 1.5); output is vertical acceleration").unit("1/s2").range(0.0, GAIN_MAX),
    AltitudeKi => V::parameter("altitude_ki", 1, &[G.z_ki], "Altitude I gain (gain_preset 2, paper 000 Table 1: 1)").unit("1/s3").range(0.0, GAIN_MAX),
    AltitudeKd => V::parameter("altitude_kd", 1, &[G.z_kd], "Altitude D gain on measured vertical velocity (gain_preset 2, paper 000 Table 1: 1.8)").unit("1/s").range(0.0, GAIN_MAX),
    AltitudeIVelocityWeight => V::parameter("altitude_i_velocity_weight", 1, &[G.z_i_velocity_weight],
        "w: the altitude integrator integrates (error - w * vertical velocity) instead of the error; 0 = plain PID (Table 1), see position_i_velocity_weight").unit("s").range(0.0, 10.0),
    TiltKp => V::parameter("tilt_kp", 1, &[G.tilt_kp], "Roll/pitch angle P gain (gain_preset 2, paper 000 Table 1: 10); output is a body-rate reference").unit("1/s").range(0.0, GAIN_MAX),
    TiltKi => V::parameter("tilt_ki", 1, &[G.tilt_ki], "Roll/pitch angle I gain (gain_preset 2, paper 000 Table 1: 0.05)").unit("1/s2").range(0.0, GAIN_MAX),
    YawKp => V::parameter("yaw_kp", 1, &[G.yaw_kp], "Yaw angle P gain (rate reference per radian)").unit("1/s").range(0.0, GAIN_MAX),
    RateKp => V::parameter("rate_kp", 1, &[G.rate_kp],
        "Roll/pitch inner rate loop gain (angular acceleration per rad/s of rate error); added because Table 1's Kd = 0 leaves the rigid body undamped").unit("1/s").range(0.0, GAIN_MAX),
    YawRateKp => V::parameter("yaw_rate_kp", 1, &[G.yaw_rate_kp], "Yaw rate loop gain").unit("1/s").range(0.0, GAIN_MAX),
    MaxTilt => V::parameter("max_tilt", 1, &[G.max_tilt], "Limit on the roll and pitch references").unit("rad").range(0.0, 1.4),
    MaxTiltRate => V::parameter("max_tilt_rate", 1, &[G.max_tilt_rate], "Limit on the roll/pitch rate references").unit("rad/s").range(0.0, 100.0),
    MaxYawRate => V::parameter("max_yaw_rate", 1, &[G.max_yaw_rate], "Limit on the yaw rate reference").unit("rad/s").range(0.0, 100.0),
    MaxVerticalAccel => V::parameter("max_vertical_accel", 1, &[G.max_vertical_accel], "Limit on the vertical acceleration command").unit("m/s2").range(0.0, 1000.0),
    IntegralLimit => V::parameter("integral_limit", 1, &[G.integral_limit], "Anti-windup clamp on every integrator state (m s for position loops, rad s for angle loops)").range(0.0, 1000.0),
}

use PidVar as C;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuadPid {
    pid: Option<CascadedPid>,
    sample_period: f64,
    /// `max_samples_per_step` (a count, kept as the f64 step_pieces takes).
    max_samples_per_step: f64,
    start_time: f64,
    /// Index of the next sample instant: start_time + k·sample_period.
    next_sample: u64,
}

fn airframe_from(vars: &Vars) -> Params {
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

fn gains_from(vars: &Vars) -> Gains {
    Gains {
        xy_kp: vars.scalar(C::PositionKp),
        xy_ki: vars.scalar(C::PositionKi),
        xy_kd: vars.scalar(C::PositionKd),
        xy_i_velocity_weight: vars.scalar(C::PositionIVelocityWeight),
        z_kp: vars.scalar(C::AltitudeKp),
        z_ki: vars.scalar(C::AltitudeKi),
        z_kd: vars.scalar(C::AltitudeKd),
        z_i_velocity_weight: vars.scalar(C::AltitudeIVelocityWeight),
        tilt_kp: vars.scalar(C::TiltKp),
        tilt_ki: vars.scalar(C::TiltKi),
        yaw_kp: vars.scalar(C::YawKp),
        rate_kp: vars.scalar(C::RateKp),
        yaw_rate_kp: vars.scalar(C::YawRateKp),
        max_tilt: vars.scalar(C::MaxTilt),
        max_tilt_rate: vars.scalar(C::MaxTiltRate),
        max_yaw_rate: vars.scalar(C::MaxYawRate),
        max_vertical_accel: vars.scalar(C::MaxVerticalAccel),
        integral_limit: vars.scalar(C::IntegralLimit),
    }
}

/// Fills the gain rows the master has not set with `g` (a preset).
fn apply_gains(vars: &mut Vars, g: &Gains) {
    let rows = [
        (C::PositionKp, g.xy_kp),
        (C::PositionKi, g.xy_ki),
        (C::PositionKd, g.xy_kd),
        (C::PositionIVelocityWeight, g.xy_i_velocity_weight),
        (C::AltitudeKp, g.z_kp),
        (C::AltitudeKi, g.z_ki),
        (C::AltitudeKd, g.z_kd),
        (C::AltitudeIVelocityWeight, g.z_i_velocity_weight),
        (C::TiltKp, g.tilt_kp),
        (C::TiltKi, g.tilt_ki),
        (C::YawKp, g.yaw_kp),
        (C::RateKp, g.rate_kp),
        (C::YawRateKp, g.yaw_rate_kp),
        (C::MaxTilt, g.max_tilt),
        (C::MaxTiltRate, g.max_tilt_rate),
        (C::MaxYawRate, g.max_yaw_rate),
        (C::MaxVerticalAccel, g.max_vertical_accel),
        (C::IntegralLimit, g.integral_limit),
    ];
    for (row, value) in rows {
        vars.set_default(row, &[value]);
    }
}

impl QuadPid {
    fn update(&mut self, vars: &mut Vars, dt: f64) {
        let m = Measurement {
            position: vars.array::<3>(C::PositionMeasured),
            velocity: vars.array::<3>(C::VelocityMeasured),
            attitude: vars.array::<3>(C::AttitudeMeasured),
            gyro: vars.array::<3>(C::Gyro),
        };
        let r = Reference { position: vars.array::<3>(C::PositionRef), yaw: vars.scalar(C::YawRef) };
        let Some(pid) = &mut self.pid else { return };
        let d = pid.update(&m, &r, dt);
        vars.set(C::MotorCmd, &d.motor_cmd);
        vars.set_scalar(C::ThrustCmd, d.thrust);
        vars.set(C::TorqueCmd, &d.torque);
        vars.set(C::AttitudeRef, &d.attitude_ref);
        vars.set_scalar(C::MixerSaturated, f64::from(u8::from(d.saturated)));
    }
}

impl Model for QuadPid {
    const MODEL_IDENTIFIER: &'static str = "QuadPID";
    const MODEL_NAME: &'static str = "QuadPID";
    const GUID: &'static str = "{e90ddf34-c7a6-9261-a924-88af400a8626}";
    const DESCRIPTION: &'static str = "Cascaded PID quadrotor controller (position -> attitude -> body rate -> mixer) with two gain presets (tuned, the default; paper 000 Table 1), an inner rate loop, anti-windup and output saturation. Shares the project's common controller interface.";
    const VARIABLES: &'static [fmi2_cs::Variable] = PidVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 20.0, step_size: 0.01 };

    fn new(_ctx: &Context) -> Self {
        QuadPid { pid: None, sample_period: 0.005, max_samples_per_step: 1e6, start_time: 0.0, next_sample: 0 }
    }

    fn on_set(&mut self, vars: &mut Vars, row: usize) -> ModelResult {
        if row == C::GainPreset as usize {
            let code = vars.integer(C::GainPreset);
            let preset = Gains::preset(code).ok_or_else(|| format!("unknown gain_preset {code}"))?;
            apply_gains(vars, &preset);
        }
        Ok(())
    }

    fn initialize(&mut self, vars: &mut Vars, _ctx: &Context, start_time: f64, log: &mut Log) -> ModelResult {
        let airframe = airframe_from(vars);
        self.pid = Some(CascadedPid::new(gains_from(vars), airframe)?);
        self.sample_period = vars.scalar(C::SamplePeriod);
        self.max_samples_per_step = vars.scalar(C::MaxSamplesPerStep);
        self.start_time = start_time;
        self.next_sample = 0;
        // Outputs valid before the first step: the command for the initial
        // measurements, with no integration (dt = 0).
        self.update(vars, 0.0);
        log.event(format_args!("QuadPID initialized: sample period {} s", self.sample_period));
        Ok(())
    }

    fn do_step(&mut self, vars: &mut Vars, time: f64, step: f64, _log: &mut Log) -> ModelResult {
        let end = time + step;
        let ts = self.sample_period;
        // Refuse before doing any work: at most ceil(step / ts) sample
        // instants fall inside [time, end).
        fmi2_cs::step_pieces(step, ts, self.max_samples_per_step, "max_samples_per_step")?;
        // Sample instants in [time, end): each uses the inputs held over
        // this communication step.
        while self.start_time + self.next_sample as f64 * ts < end - 1e-9 * ts {
            self.update(vars, ts);
            self.next_sample += 1;
        }
        Ok(())
    }
}
