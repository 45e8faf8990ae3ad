//! `QuadPID` as an FMI model: the common controller interface, the PID's
//! parameters, and the sampling logic.

use airframe::{Layout, PAPER_002, Params};
use fmi2_cs::{Context, DefaultExperiment, Log, Model, ModelResult, Variable as V, Vars};
use serde::{Deserialize, Serialize};

use crate::interface;
use crate::pid::{CascadedPid, Gains, Measurement, Reference};

const G: Gains = Gains::DEFAULT;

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
    // ---- the airframe the controller assumes (defaults = the plant's defaults)
    Mass => V::parameter("mass", 1, &[PAPER_002.mass], "Assumed vehicle mass").unit("kg").min(1e-3),
    Gravity => V::parameter("gravity", 1, &[PAPER_002.gravity], "Assumed gravitational acceleration").unit("m/s2").min(0.0),
    Inertia => V::parameter("inertia", 3, &PAPER_002.inertia, "Assumed principal moments of inertia").unit("kg.m2").min(1e-6),
    ArmLength => V::parameter("arm_length", 1, &[PAPER_002.arm_length], "Assumed arm length").unit("m").min(1e-3),
    MaxRotorThrust => V::parameter("max_rotor_thrust", 1, &[PAPER_002.max_rotor_thrust], "Assumed thrust of one rotor at motor_cmd = 1").unit("N").min(1e-3),
    ThrustCurveQuadratic => V::parameter("thrust_curve_quadratic", 1, &[PAPER_002.thrust_curve_quadratic],
        "Assumed thrust curve shape a (thrust = max*((1-a) cmd + a cmd^2)); the mixer inverts it").range(0.0, 1.0),
    YawMomentCoefficient => V::parameter("yaw_moment_coefficient", 1, &[PAPER_002.yaw_moment_coefficient], "Assumed reaction torque per newton of thrust").unit("m").min(1e-6),
    RotorLayout => V::integer_parameter("rotor_layout", 1, "Assumed layout: 1 = plus, 2 = X (as the plant)").range(1.0, 2.0),
    // ---- gains
    PositionKp => V::parameter("position_kp", 1, &[G.xy_kp], "Horizontal position loop P gain (acceleration per metre)").unit("1/s2").min(0.0),
    PositionKi => V::parameter("position_ki", 1, &[G.xy_ki], "Horizontal position loop I gain").unit("1/s3").min(0.0),
    PositionKd => V::parameter("position_kd", 1, &[G.xy_kd], "Horizontal position loop D gain (on measured velocity)").unit("1/s").min(0.0),
    AltitudeKp => V::parameter("altitude_kp", 1, &[G.z_kp], "Altitude P gain (paper 000 Table 1: 1.5); output is vertical acceleration").unit("1/s2").min(0.0),
    AltitudeKi => V::parameter("altitude_ki", 1, &[G.z_ki], "Altitude I gain (paper 000 Table 1: 1)").unit("1/s3").min(0.0),
    AltitudeKd => V::parameter("altitude_kd", 1, &[G.z_kd], "Altitude D gain on measured vertical velocity (paper 000 Table 1: 1.8)").unit("1/s").min(0.0),
    TiltKp => V::parameter("tilt_kp", 1, &[G.tilt_kp], "Roll/pitch angle P gain (paper 000 Table 1: 10); output is a body-rate reference").unit("1/s").min(0.0),
    TiltKi => V::parameter("tilt_ki", 1, &[G.tilt_ki], "Roll/pitch angle I gain (paper 000 Table 1: 0.05)").unit("1/s2").min(0.0),
    YawKp => V::parameter("yaw_kp", 1, &[G.yaw_kp], "Yaw angle P gain (rate reference per radian)").unit("1/s").min(0.0),
    RateKp => V::parameter("rate_kp", 1, &[G.rate_kp],
        "Roll/pitch inner rate loop gain (angular acceleration per rad/s of rate error); added because Table 1's Kd = 0 leaves the rigid body undamped").unit("1/s").min(0.0),
    YawRateKp => V::parameter("yaw_rate_kp", 1, &[G.yaw_rate_kp], "Yaw rate loop gain").unit("1/s").min(0.0),
    MaxTilt => V::parameter("max_tilt", 1, &[G.max_tilt], "Limit on the roll and pitch references").unit("rad").range(0.0, 1.4),
    MaxTiltRate => V::parameter("max_tilt_rate", 1, &[G.max_tilt_rate], "Limit on the roll/pitch rate references").unit("rad/s").min(0.0),
    MaxYawRate => V::parameter("max_yaw_rate", 1, &[G.max_yaw_rate], "Limit on the yaw rate reference").unit("rad/s").min(0.0),
    MaxVerticalAccel => V::parameter("max_vertical_accel", 1, &[G.max_vertical_accel], "Limit on the vertical acceleration command").unit("m/s2").min(0.0),
    IntegralLimit => V::parameter("integral_limit", 1, &[G.integral_limit], "Anti-windup clamp on every integrator state (m s for position loops, rad s for angle loops)").min(0.0),
}

use PidVar as C;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuadPid {
    pid: Option<CascadedPid>,
    sample_period: f64,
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
        z_kp: vars.scalar(C::AltitudeKp),
        z_ki: vars.scalar(C::AltitudeKi),
        z_kd: vars.scalar(C::AltitudeKd),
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
    const GUID: &'static str = "{f30b1743-d12d-b984-2992-2f3c70b276c5}";
    const DESCRIPTION: &'static str = "Cascaded PID quadrotor controller (position -> attitude -> body rate -> mixer) with paper 000 Table 1 gains, an inner rate loop, anti-windup and output saturation. Shares the project's common controller interface.";
    const VARIABLES: &'static [fmi2_cs::Variable] = PidVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 20.0, step_size: 0.01 };

    fn new(_ctx: &Context) -> Self {
        QuadPid { pid: None, sample_period: 0.005, start_time: 0.0, next_sample: 0 }
    }

    fn initialize(&mut self, vars: &mut Vars, _ctx: &Context, start_time: f64, log: &mut Log) -> ModelResult {
        let airframe = airframe_from(vars);
        self.pid = Some(CascadedPid::new(gains_from(vars), airframe)?);
        self.sample_period = vars.scalar(C::SamplePeriod);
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
        // Sample instants in [time, end): each uses the inputs held over
        // this communication step.
        while self.start_time + self.next_sample as f64 * ts < end - 1e-9 * ts {
            self.update(vars, ts);
            self.next_sample += 1;
        }
        Ok(())
    }
}
