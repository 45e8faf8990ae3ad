//! The generic FMI model of a sampled controller. A controller crate
//! supplies its law ([`ControlLaw`]); [`Sampled`] does what every
//! controller FMU does the same way: sample instants at
//! `start_time + k·sample_period` inside each `fmi2DoStep` (any
//! communication step works; outputs hold between updates), the bound on
//! updates per step, reading the measurements and references from the
//! [`Common`] rows, and writing `motor_cmd` and the diagnostics.

use fmi2_cs::{Context, DefaultExperiment, Log, Model, ModelResult, Variable, Vars};
use serde::{Deserialize, Serialize, de::DeserializeOwned};

use crate::gyro_fdi::{FdiConfig, GyroFdi};
use crate::pid::{Diagnostics, Measurement, Reference};
use crate::{Common as C, airframe_from};

/// The largest commanded angular acceleration the gyro FDI's attitude filter takes as input
/// (rad/s²): far beyond any airframe's (9.5 N at 0.2 m on 0.02 kg m² is 95 rad/s²).
const MAX_ANGULAR_ACCEL: f64 = 1e3;

/// A controller's law, in its own terms: no FMI types, no sampling logic.
pub trait ControlLaw: Clone + Send + Serialize + DeserializeOwned + 'static {
    const MODEL_IDENTIFIER: &'static str;
    const DESCRIPTION: &'static str;
    /// The whole table, declared with [`crate::controller_variables!`].
    const VARIABLES: &'static [Variable];

    /// The law before initialization.
    fn new(ctx: &Context) -> Self;

    /// After the master set `row` before initialization ends (presets;
    /// [`crate::on_set_gain_preset`] for tables with PID gains).
    fn on_set(&mut self, _vars: &mut Vars, _row: usize) -> ModelResult {
        Ok(())
    }

    /// Reads the law's parameters (the assumed airframe is already read
    /// into `airframe`), loads its resources from `ctx.resource_dir`.
    fn initialize(&mut self, vars: &Vars, ctx: &Context, airframe: airframe::Params, log: &mut Log) -> ModelResult;

    /// One update with sample time `dt` (0 at initialization: the outputs
    /// before the first step, nothing integrated). Writes the law's own
    /// outputs into `vars`; returns the common ones. Must not allocate.
    fn update(&mut self, m: &Measurement, r: &Reference, dt: f64, vars: &mut Vars) -> Diagnostics;
}

/// A sampled controller FMU: `fmi2_cs::export_fmi2!(Sampled<MyLaw>)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Sampled<L: ControlLaw> {
    pub law: L,
    sample_period: f64,
    /// `max_samples_per_step` (a count, kept as the f64 step_pieces takes).
    max_samples_per_step: f64,
    start_time: f64,
    /// Index of the next sample instant: start_time + k·sample_period.
    next_sample: u64,
    initialized: bool,
    /// Gyro fault detection and isolation, between the inputs and the law.
    fdi: GyroFdi,
    /// The assumed inertia (the FDI's commanded angular acceleration is torque / inertia).
    inertia: [f64; 3],
    /// The torque of the previous update.
    last_torque: [f64; 3],
}

impl<L: ControlLaw> Sampled<L> {
    fn update(&mut self, vars: &mut Vars, dt: f64) {
        let attitude = vars.array::<3>(C::AttitudeMeasured);
        let gyro = vars.array::<3>(C::Gyro);
        let t = self.start_time + self.next_sample as f64 * self.sample_period;
        // Clamped to what a quadrotor can do (an assumed inertia at its 1e-6 lower bound would
        // make the commanded acceleration of any torque astronomic).
        let accel_input: [f64; 3] = std::array::from_fn(|k| {
            (self.last_torque[k] / self.inertia[k]).clamp(-MAX_ANGULAR_ACCEL, MAX_ANGULAR_ACCEL)
        });
        let fdi = self.fdi.update(attitude, gyro, accel_input, t, dt);
        if self.fdi.cfg.enabled {
            vars.set(C::GyroFaultDetected, &fdi.detected.map(|d| f64::from(u8::from(d))));
            vars.set_scalar(C::GyroFaultTime, if fdi.any() { fdi.fault_time } else { -1.0 });
            vars.set(C::GyroScaleEstimate, &fdi.scale_estimate);
            vars.set(C::GyroFdiBiasEstimate, &fdi.bias_estimate);
        }
        vars.set(C::GyroRateEstimate, &fdi.rate);
        let m = Measurement {
            position: vars.array::<3>(C::PositionMeasured),
            velocity: vars.array::<3>(C::VelocityMeasured),
            attitude,
            gyro: fdi.rate,
            gyro_failed: fdi.detected,
            gyro_reading: gyro,
            accelerometer: vars.array::<3>(C::Accelerometer),
        };
        let r = Reference { position: vars.array::<3>(C::PositionRef), yaw: vars.scalar(C::YawRef) };
        let d = self.law.update(&m, &r, dt, vars);
        self.last_torque = d.torque;
        vars.set(C::MotorCmd, &d.motor_cmd);
        vars.set_scalar(C::ThrustCmd, d.thrust);
        vars.set(C::TorqueCmd, &d.torque);
        vars.set(C::AttitudeRef, &d.attitude_ref);
        vars.set_scalar(C::MixerSaturated, f64::from(u8::from(d.saturated)));
    }
}

impl<L: ControlLaw> Model for Sampled<L> {
    const MODEL_IDENTIFIER: &'static str = L::MODEL_IDENTIFIER;
    const MODEL_NAME: &'static str = L::MODEL_IDENTIFIER;
    const DESCRIPTION: &'static str = L::DESCRIPTION;
    const VARIABLES: &'static [Variable] = L::VARIABLES;
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 20.0, step_size: 0.01 };

    fn new(ctx: &Context) -> Self {
        Sampled {
            law: L::new(ctx),
            sample_period: 0.005,
            max_samples_per_step: 1e6,
            start_time: 0.0,
            next_sample: 0,
            initialized: false,
            fdi: GyroFdi::new(FdiConfig::DEFAULT),
            inertia: [1.0; 3],
            last_torque: [0.0; 3],
        }
    }

    fn on_set(&mut self, vars: &mut Vars, row: usize) -> ModelResult {
        self.law.on_set(vars, row)
    }

    fn initialize(&mut self, vars: &mut Vars, ctx: &Context, start_time: f64, log: &mut Log) -> ModelResult {
        let airframe = airframe_from(vars);
        self.inertia = airframe.inertia;
        self.last_torque = [0.0; 3];
        self.fdi = GyroFdi::new(FdiConfig {
            enabled: vars.integer(C::GyroFdi) >= 1,
            correct_bias: vars.integer(C::GyroFdi) == 2,
            bias_time_constant: vars.scalar(C::GyroFdiBiasTimeConstant),
            excitation: vars.scalar(C::GyroFdiExcitation),
            scale_threshold: vars.scalar(C::GyroFdiScaleThreshold),
            confirm_time: vars.scalar(C::GyroFdiConfirmTime),
            attitude_std: vars.scalar(C::GyroFdiAttitudeStd),
            accel_noise: vars.scalar(C::GyroFdiAccelNoise),
        });
        vars.set_scalar(C::GyroFaultTime, -1.0);
        vars.set(C::GyroScaleEstimate, &[1.0; 3]);
        self.law.initialize(vars, ctx, airframe, log)?;
        self.sample_period = vars.scalar(C::SamplePeriod);
        self.max_samples_per_step = vars.scalar(C::MaxSamplesPerStep);
        self.start_time = start_time;
        self.next_sample = 0;
        self.initialized = true;
        // Outputs valid before the first step: the command for the initial
        // measurements, with no integration (dt = 0).
        self.update(vars, 0.0);
        log.event(format_args!("{} initialized: sample period {} s", L::MODEL_IDENTIFIER, self.sample_period));
        Ok(())
    }

    fn do_step(&mut self, vars: &mut Vars, time: f64, step: f64, _log: &mut Log) -> ModelResult {
        if !self.initialized {
            return Err("the controller is not initialized".into());
        }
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

    /// Only an update writes outputs: whether the last sample instant run, `next_sample − 1`,
    /// is one of this step's. The step before ended at `time` and its loop stopped at the first
    /// instant not before `time − 1e-9 ts` (the same expression), so the last instant run is
    /// before that exactly when no instant fell in this step. No instant run yet: the outputs are
    /// initialization's.
    fn step_wrote_outputs(&self, time: f64) -> bool {
        let Some(last) = self.next_sample.checked_sub(1) else { return false };
        let ts = self.sample_period;
        let last_run = self.start_time + last as f64 * ts;
        // (A NaN comparison answers "written": the check runs.)
        !matches!(last_run.partial_cmp(&(time - 1e-9 * ts)), Some(std::cmp::Ordering::Less))
    }
}
