//! The plant as an FMI model: its variable table (the single source of
//! truth for `modelDescription.xml`) and the glue between the value store
//! and the physics.

use serde::{Deserialize, Serialize};

use fmi2_cs::{
    Context, DefaultExperiment, EventUpdate, Log, Model, ModelExchange, ModelExchangeInfo, ModelResult, Variable as V,
    VariableGroup, Vars,
};

use crate::physics::{self, Input, Layout, Params, State, Vec3};
use crate::sensors::{self, GyroAxisFault, GyroFault, Rng};

fmi2_cs::variables! {
    pub enum PlantVar;
    // ---- inputs
    MotorCmd => V::input("motor_cmd", 4, &[0.0],
        "Normalized throttle of motor i (plus layout: 1 front, 2 right, 3 rear, 4 left; 1 and 3 clockwise seen from above); values outside [0, 1] are clamped")
        .range(0.0, 1.0).clamped(),
    RotorEffectiveness => V::input("rotor_effectiveness", 4, &[1.0],
        "Rotor effectiveness l_i (paper 000 eq. 5-6): 1 healthy, 0 complete rotor loss; scales the rotor's demanded thrust before the motor lag")
        .range(0.0, 1.0),
    GyroBias => V::input("gyro_bias", 3, &[0.0],
        "Gyro bias fault d_h per body axis (paper 001), added to the gyro reading from gyro_fault_time on").unit("rad/s"),
    GyroDrift => V::input("gyro_drift", 3, &[0.0],
        "Gyro drift rate lambda per body axis (paper 001): the reading drifts by gyro_drift*(t - gyro_fault_time)").unit("rad/s2"),
    GyroScale => V::input("gyro_scale", 3, &[1.0],
        "Gyro scale factor K_h per body axis (paper 001): 1 healthy, 0 dead axis; applied from gyro_fault_time on"),
    ForceDisturbance => V::input("force_disturbance", 3, &[0.0],
        "External force on the vehicle, world frame (z up)").unit("N").range(-1e4, 1e4),
    TorqueDisturbance => V::input("torque_disturbance", 3, &[0.0],
        "External torque on the vehicle, body frame (x forward, y left, z up)").unit("N.m").range(-1e3, 1e3),
    Wind => V::input("wind", 3, &[0.0],
        "Wind velocity, world frame (z up); drag acts on the velocity relative to it").unit("m/s").range(-100.0, 100.0),
    // ---- outputs
    Position => V::output("position", 3, "True position, world frame (z up, altitude above the ground plane)").unit("m").depends_on(&["state.position"]),
    Velocity => V::output("velocity", 3, "True velocity, world frame (z up)").unit("m/s").depends_on(&["state.velocity"]),
    Attitude => V::output("attitude", 3,
        "True attitude as ZYX Euler angles [roll, pitch, yaw]. Positive roll lifts the left side (accelerates toward -y); positive pitch is nose DOWN (accelerates toward +x); positive yaw turns the nose left (counter-clockwise seen from above)")
        .unit("rad").depends_on(&["state.attitude"]),
    BodyRate => V::output("body_rate", 3, "True body angular rates p, q, r about body x (forward), y (left), z (up)").unit("rad/s").depends_on(BODY_RATE_STATES),
    PositionMeasured => V::output("position_measured", 3, "Measured position, world frame: truth plus Gaussian noise (position_noise_std)").unit("m").depends_on(&["state.position"]),
    VelocityMeasured => V::output("velocity_measured", 3, "Measured velocity, world frame: truth plus Gaussian noise (velocity_noise_std)").unit("m/s").depends_on(&["state.velocity"]),
    AttitudeMeasured => V::output("attitude_measured", 3, "Measured roll, pitch, yaw (same signs as attitude) plus Gaussian noise (attitude_noise_std); yaw wrapped to (-pi, pi]").unit("rad").depends_on(&["state.attitude"]),
    Gyro => V::output("gyro", 3, "Gyro reading, body frame: gyro_scale*body_rate + gyro_bias + gyro_drift*(t - gyro_fault_time) + noise (faults from gyro_fault_time on)").unit("rad/s").depends_on(GYRO_DEPENDENCIES),
    Accelerometer => V::output("accelerometer", 3, "Specific force in the body frame, R^T (a - g): +gravity on body z at rest or in hover, 0 in free fall; plus noise").unit("m/s2").depends_on(ACCELEROMETER_DEPENDENCIES),
    RotorThrust => V::output("rotor_thrust", 4, "Actual thrust of each rotor after the motor lag, saturation and effectiveness (out of ground effect: the ground's gain, rotor_radius, multiplies it on the body)").unit("N").depends_on(&["state.rotor_thrust"]),
    RotorSpeed => V::output("rotor_speed", 4,
        "Rotor speed of each rotor: the motor state with rotor_model = 2; max_rotor_speed*sqrt(rotor_thrust/max_rotor_thrust) with rotor_model = 1")
        .unit("rad/s").depends_on(&["state.rotor_thrust"]),
    RotorHealth => V::output("rotor_health", 4,
        "Rotor effectiveness actually applied in the last sub-step (rotor_effectiveness times the fault schedule), clamped to [0, 1]: 1 healthy, 0 complete loss. Ground truth for fault detection studies; a controller's input of the same name connects by name").depends_on(&["rotor_effectiveness"]),
    TouchdownSpeed => V::output("touchdown_speed", 1,
        "Full speed (horizontal included) at the last touch-down on the ground plane (0 before any). A lift-off is not a touch-down: returns to z = 0 within 1e-6 m of a lift-off leave it unchanged")
        .unit("m/s"),
    Crashed => V::boolean_output("crashed",
        "Latched: touched down with a full speed (horizontal included) above crash_speed or tilted more than crash_tilt. A crashed vehicle stays on the ground; a touch-down that does not crash settles level, keeping its heading"),
    // ---- parameters: airframe
    Airframe => V::integer_parameter("airframe", 1,
        "Airframe preset: 1 = paper 002 (1.776 kg), 2 = paper 001 (1.2 kg), 3 = RotorPy's AscTec Hummingbird (0.5 kg, X layout) with rotor speed as the motor state, rotor and induced drag, parasitic drag and ground effect on. Sets the defaults of the airframe parameters (mass, inertia, arm_length, max_rotor_thrust, translational_drag, rotational_damping, rotor_inertia, and with 3 also rotor_layout, rotor_time_constant, yaw_moment_coefficient, max_rotor_speed and the aerodynamic ones); parameters set explicitly keep their value")
        .range(1.0, 3.0),
    Physics => group Params,
    // ---- parameters: initial conditions
    InitialPosition => V::parameter("initial_position", 3, &[0.0, 0.0, 1.0],
        "Initial position, world frame (z up). z <= 0 starts on the ground with rotors stopped; z > 0 starts in the air at hover thrust").unit("m").range(-1e5, 1e5),
    InitialVelocity => V::parameter("initial_velocity", 3, &[0.0], "Initial velocity, world frame").unit("m/s").range(-100.0, 100.0),
    InitialAttitude => V::parameter("initial_attitude", 3, &[0.0], "Initial roll, pitch, yaw (ZYX; signs as attitude)").unit("rad").range(-7.0, 7.0),
    InitialBodyRate => V::parameter("initial_body_rate", 3, &[0.0], "Initial body rates p, q, r").unit("rad/s").range(-100.0, 100.0),
    InitialRotorThrust => V::parameter("initial_rotor_thrust", 1, &[-1.0],
        "Initial thrust of each rotor, at most max_rotor_thrust; negative (-1) = automatic (mass*gravity/4, at most max_rotor_thrust, in the air; 0 on the ground)").unit("N").min(-1.0),
    // ---- parameters: ground, integration
    CrashSpeed => V::parameter("crash_speed", 1, &[1.0], "Touch-down speed above which crashed latches").unit("m/s").range(0.0, 1e3),
    CrashTilt => V::parameter("crash_tilt", 1, &[std::f64::consts::FRAC_PI_3], "Tilt at touch-down above which crashed latches (default 60 deg)").unit("rad").range(0.0, std::f64::consts::PI),
    IntegrationStep => V::parameter("integration_step", 1, &[0.001],
        "Largest internal RK4 step; each communication step is split into equal sub-steps that end exactly on the communication point. The plant also keeps sub-steps at most half its fastest time constant (rotor_time_constant, inertia/rotational_damping, mass/translational_drag), so RK4 stays stable for any parameter values (not binding for the presets unless integration_step > 0.01 s)")
        .unit("s").range(1e-6, 0.1),
    MaxSubsteps => V::integer_parameter("max_substeps", 1,
        "Most RK4 sub-steps one communication step may take; a longer step is refused with an error naming this parameter (a 1e6 s step at 1 ms would otherwise run 1e9 sub-steps)")
        .start(&[1_000_000.0]).range(1.0, 1e9),
    // ---- parameters: sensors
    NoiseSeed => V::integer_parameter("noise_seed", 0, "Seed of the sensor-noise generator (same seed, same noise)"),
    Noise => group NoiseStd,
    // ---- parameters: fault schedule (so simulate_fmu alone can inject faults)
    FaultRotor => V::integer_parameter("fault_rotor", 0, "Rotor whose effectiveness drops to fault_effectiveness at fault_time (0 = no scheduled fault)").range(0.0, 4.0),
    FaultTime => V::parameter("fault_time", 1, &[12.0], "Time of the scheduled rotor fault (paper 000: 12 s)").unit("s"),
    FaultEffectiveness => V::parameter("fault_effectiveness", 1, &[0.0], "Effectiveness of fault_rotor after fault_time (multiplies rotor_effectiveness); 0 = complete loss").range(0.0, 1.0),
    GyroFaultTime => V::parameter("gyro_fault_time", 1, &[0.0], "Time from which gyro_bias, gyro_drift and gyro_scale act").unit("s"),
    GyroAxisFault => V { len: 3, ..V::integer_parameter("gyro_axis_fault", 0,
        "Scheduled gyro axis failure from gyro_axis_fault_time on, per body axis (p, q, r): 0 healthy, 1 dead (senses no rate, as gyro_scale = 0: reads gyro_bias + gyro_drift*(t - gyro_fault_time) once those act, plus noise), 2 stuck (reads gyro_stuck_value exactly: no bias, drift, scale or noise). Takes precedence over the gyro_* inputs") }
        .range(0.0, 2.0),
    GyroStuckValue => V::parameter("gyro_stuck_value", 3, &[0.0], "Reading of an axis with gyro_axis_fault = 2 (stuck)").unit("rad/s").range(-100.0, 100.0),
    GyroAxisFaultTime => V::parameter("gyro_axis_fault_time", 1, &[0.0],
        "Time from which gyro_axis_fault acts (separate from gyro_fault_time, so e.g. a bias from t = 0 and a dead roll axis from t = 5 s combine)").unit("s"),
    // ---- Model Exchange: continuous states and their derivatives (local;
    // last in the table, so the value references above stay as they were)
    StatePosition => V::state("state.position", 3, "Model Exchange state: position, world frame (z up)").unit("m"),
    StateVelocity => V::state("state.velocity", 3, "Model Exchange state: velocity, world frame (z up)").unit("m/s"),
    StateAttitude => V::state("state.attitude", 4,
        "Model Exchange state: attitude quaternion [w, x, y, z], body to world. The model uses it normalized and renormalizes the state at every event"),
    StateBodyRate => V::state("state.body_rate", 2, "Model Exchange state: body rates p, q").unit("rad/s"),
    StateYawMomentumRate => V::state("state.yaw_momentum_rate", 1,
        "Model Exchange state: total yaw-momentum rate r - (J_r/J_z)*sum_i s_i*Omega_i, from which the body rate r follows (r itself when rotor_inertia = 0). On the ground it is held and set again at lift-off")
        .unit("rad/s"),
    StateRotorThrust => V::state("state.rotor_thrust", 4, "Model Exchange state: the motor state of each rotor, its thrust after the motor lag in N (with rotor_model = 2: its rotor speed in rad/s, the unit declared here notwithstanding)").unit("N").nominal(5.0),
    DerPosition => V::derivative("der(state.position)", "state.position", 3, "Derivative of state.position").unit("m/s").depends_on(DYNAMICS),
    DerVelocity => V::derivative("der(state.velocity)", "state.velocity", 3, "Derivative of state.velocity").unit("m/s2").depends_on(DYNAMICS),
    DerAttitude => V::derivative("der(state.attitude)", "state.attitude", 4, "Derivative of state.attitude").unit("1/s").depends_on(DYNAMICS),
    DerBodyRate => V::derivative("der(state.body_rate)", "state.body_rate", 2, "Derivative of state.body_rate").unit("rad/s2").depends_on(DYNAMICS),
    DerYawMomentumRate => V::derivative("der(state.yaw_momentum_rate)", "state.yaw_momentum_rate", 1, "Derivative of state.yaw_momentum_rate")
        .unit("rad/s2").depends_on(DYNAMICS),
    DerRotorThrust => V::derivative("der(state.rotor_thrust)", "state.rotor_thrust", 4, "Derivative of state.rotor_thrust").unit("N/s").depends_on(DYNAMICS),
}

/// Model Exchange: the continuous states (state-vector order).
const STATES: [&str; 6] = [
    "state.position",
    "state.velocity",
    "state.attitude",
    "state.body_rate",
    "state.yaw_momentum_rate",
    "state.rotor_thrust",
];
/// What the derivatives are computed from: every state and the inputs of
/// the dynamics (not the gyro fault inputs, which act on the reading only).
const DYNAMICS: &[&str] = &[
    STATES[0],
    STATES[1],
    STATES[2],
    STATES[3],
    STATES[4],
    STATES[5],
    "motor_cmd",
    "rotor_effectiveness",
    "force_disturbance",
    "torque_disturbance",
    "wind",
];
/// r follows from the yaw-momentum rate and the rotor speeds.
const BODY_RATE_STATES: &[&str] = &["state.body_rate", "state.yaw_momentum_rate", "state.rotor_thrust"];
const GYRO_DEPENDENCIES: &[&str] =
    &["state.body_rate", "state.yaw_momentum_rate", "state.rotor_thrust", "gyro_bias", "gyro_drift", "gyro_scale"];
/// Specific force R^T (a - g): thrust, attitude, drag on the velocity
/// relative to the wind, the force disturbance.
const ACCELEROMETER_DEPENDENCIES: &[&str] =
    &["state.velocity", "state.attitude", "state.rotor_thrust", "force_disturbance", "wind"];

/// Number of continuous states (Model Exchange): position 3, velocity 3,
/// quaternion 4, p and q 2, yaw-momentum rate 1, rotor thrusts 4.
pub const NUMBER_OF_STATES: usize = 17;
/// Event indicators: 0 touch-down (altitude while flying), 1 lift-off (net
/// upward force at rest while on the ground) or, just after a lift-off,
/// the altitude above [`LIFTOFF_CLEARANCE`].
pub const NUMBER_OF_EVENT_INDICATORS: usize = 2;

use PlantVar as P;

/// Height the vehicle must have exceeded since its last lift-off before a
/// return to z ≤ 0 counts as a touch-down. Far above the numerical noise of
/// z just after a lift-off (the net force there is zero to round-off, so z
/// is ~1e-20 m after one sub-step), far below any physical hop (from 1 µm
/// the vehicle lands at ≤ 4.5 mm/s).
pub const LIFTOFF_CLEARANCE: f64 = 1e-6;

/// The standard deviations of the sensor noise: the plant's FMI parameters, declared here once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct NoiseStd {
    /// Standard deviation of position_measured noise
    #[fmi(name = "position_noise_std", start = 0.0, unit = "m", range = (0.0, 100.0))]
    position: f64,
    /// Standard deviation of velocity_measured noise
    #[fmi(name = "velocity_noise_std", start = 0.0, unit = "m/s", range = (0.0, 100.0))]
    velocity: f64,
    /// Standard deviation of attitude_measured noise
    #[fmi(name = "attitude_noise_std", start = 0.0, unit = "rad", range = (0.0, 3.2))]
    attitude: f64,
    /// Standard deviation of gyro noise
    #[fmi(name = "gyro_noise_std", start = 0.0, unit = "rad/s", range = (0.0, 100.0))]
    gyro: f64,
    /// Standard deviation of accelerometer noise
    #[fmi(name = "accelerometer_noise_std", start = 0.0, unit = "m/s2", range = (0.0, 1000.0))]
    accelerometer: f64,
}

impl NoiseStd {
    /// Every standard deviation is 0 (the default; −0 counts as 0): no draws. On the bits, one
    /// test for all five (a value is ±0 when its bits but the sign are 0) instead of a
    /// comparison and two branches each; the outputs check it every step.
    #[inline]
    fn is_off(&self) -> bool {
        let n = self;
        let bits = n.position.to_bits()
            | n.velocity.to_bits()
            | n.attitude.to_bits()
            | n.gyro.to_bits()
            | n.accelerometer.to_bits();
        bits << 1 == 0
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuadrotorPlant {
    pub params: Params,
    /// What the integrator derives from `params`, once per initialization.
    coefficients: physics::Coefficients,
    pub state: State,
    pub on_ground: bool,
    pub crashed: bool,
    pub touchdown_speed: f64,
    /// Lifted off and not yet higher than [`LIFTOFF_CLEARANCE`] since.
    pub lifting_off: bool,
    rng: Rng,
    noise: NoiseStd,
    /// Largest sub-step: integration_step, capped by [`physics::stable_step`].
    integration_step: f64,
    max_substeps: f64,
    crash_speed: f64,
    crash_tilt: f64,
    fault_rotor: usize,
    fault_time: f64,
    fault_effectiveness: f64,
    gyro_fault_time: f64,
    gyro_axis_fault: GyroAxisFault,
    rotor_fault_announced: bool,
    gyro_fault_announced: bool,
    /// Input of the last sub-step (for the accelerometer at the step end);
    /// in Model Exchange the input of the last evaluation.
    last_input: Input,
    /// Model Exchange: the first event iteration has run (it warns once
    /// that sensor noise is not applied).
    me_started: bool,
}

fn v3(vars: &Vars, row: PlantVar) -> Vec3 {
    vars.array::<3>(row)
}

/// Reads the physical parameters from the store.
pub fn params_from(vars: &Vars) -> Params {
    Params::read(vars, vars.vr_of(P::Physics))
}

/// Fills the airframe parameters of a preset, leaving alone what the
/// master set explicitly.
pub fn apply_airframe(vars: &mut Vars, p: &Params) {
    p.write_defaults(vars, vars.vr_of(P::Physics));
}

impl QuadrotorPlant {
    fn input_from(vars: &Vars) -> Input {
        Input {
            motor_cmd: vars.take(const { P::MotorCmd.vr() }),
            rotor_effectiveness: vars.take(const { P::RotorEffectiveness.vr() }),
            force_disturbance: vars.take(const { P::ForceDisturbance.vr() }),
            torque_disturbance: vars.take(const { P::TorqueDisturbance.vr() }),
            wind: vars.take(const { P::Wind.vr() }),
        }
    }

    /// [`Self::input_from`] into `u`, field by field (each at most 32 bytes: moves, where a
    /// whole `Input` returned and stored is a `memcpy` call).
    /// The wind first: the last of these rows, so its bounds check covers the others.
    #[inline]
    fn read_input(vars: &Vars, u: &mut Input) {
        u.wind = vars.take(const { P::Wind.vr() });
        u.motor_cmd = vars.take(const { P::MotorCmd.vr() });
        u.rotor_effectiveness = vars.take(const { P::RotorEffectiveness.vr() });
        u.force_disturbance = vars.take(const { P::ForceDisturbance.vr() });
        u.torque_disturbance = vars.take(const { P::TorqueDisturbance.vr() });
    }

    /// Advances one sub-step of length `dt` under the input `self.last_input`, with the ground
    /// plane.
    fn advance(&mut self, dt: f64, time: f64, log: &mut Log) {
        if self.on_ground {
            let u = self.last_input;
            self.advance_on_ground(&u, dt, time, log);
        } else {
            self.fly(dt, time, log);
        }
    }

    /// Resting on the ground with friction: the body does not move or turn;
    /// only the motors spin up or down (the lag in closed form under the
    /// sub-step's constant demand). When the net vertical force at rest
    /// turns positive inside the sub-step, the crossing time is solved for
    /// exactly — it is `a ΣT(t) + b` with `ΣT(t) = ΣTc + (ΣT0 − ΣTc)
    /// e^(−t/τ)`, monotone in t — the ground phase ends there, and the rest
    /// of the sub-step is free flight from z = 0, v = 0, ω = 0 with the
    /// attitude the vehicle rested at (a tilted ground start keeps its tilt).
    fn advance_on_ground(&mut self, u: &Input, dt: f64, time: f64, log: &mut Log) {
        if self.coefficients.general() {
            return self.advance_on_ground_general(u, dt, time, log);
        }
        let p = &self.params;
        let demanded = physics::demanded_thrust(p, u);
        let t0 = self.state.rotor_thrust;
        let end = physics::lag_exact(p, &t0, &demanded, dt);
        let (a, b) = physics::vertical_force_at_rest(p, self.state.attitude, u);
        let lift = |t: &[f64; 4]| a * t.iter().sum::<f64>() + b;
        let (lift0, lift_end, lift_c) = (lift(&t0), lift(&end), lift(&demanded));
        if self.crashed || (lift0 <= 0.0 && lift_end <= 0.0) {
            self.state.rotor_thrust = end;
            return;
        }
        // Lifting already at the start (e.g. initial_rotor_thrust above the
        // weight), or lift(t) = lift_c + (lift0 − lift_c) e^(−t/τ) crosses 0
        // at t = τ ln((lift_c − lift0) / lift_c); lift_c ≥ lift_end > 0 then.
        let crossing =
            if lift0 > 0.0 { 0.0 } else { (p.rotor_time_constant * ((lift_c - lift0) / lift_c).ln()).clamp(0.0, dt) };
        self.state.rotor_thrust = physics::lag_exact(p, &t0, &demanded, crossing);
        self.lift_off(dt, crossing, time, log);
    }

    /// [`Self::advance_on_ground`] with the aerodynamic terms or the rotor-speed state on:
    /// the motor states follow the same exact lag, but the net force at rest is no longer
    /// linear in one exponential (thrust k_T ω², ground effect per hub, the air's forces), so
    /// the lift-off instant is found by bisection (60 halvings of the sub-step).
    fn advance_on_ground_general(&mut self, u: &Input, dt: f64, time: f64, log: &mut Log) {
        let p = &self.params;
        let c = self.coefficients;
        let demanded = c.demanded_motor_state(u);
        let t0 = self.state.rotor_thrust;
        let at = |t: f64| State { rotor_thrust: physics::lag_exact(p, &t0, &demanded, t), ..self.state };
        let lift = |t: f64| c.lift_at_rest(&at(t), u);
        let (lift0, lift_end) = (lift(0.0), lift(dt));
        if self.crashed || (lift0 <= 0.0 && lift_end <= 0.0) {
            self.state.rotor_thrust = at(dt).rotor_thrust;
            return;
        }
        let crossing = if lift0 > 0.0 {
            0.0
        } else {
            let (mut lo, mut hi) = (0.0, dt);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if lift(mid) > 0.0 { hi = mid } else { lo = mid }
            }
            hi
        };
        self.state.rotor_thrust = at(crossing).rotor_thrust;
        self.lift_off(dt, crossing, time, log);
    }

    /// Leaves the ground `crossing` into a sub-step of length `dt` that starts at `time` (the
    /// rotor thrusts already set for that instant): at rest, then free flight for the rest of it.
    /// The input is `self.last_input`.
    fn lift_off(&mut self, dt: f64, crossing: f64, time: f64, log: &mut Log) {
        self.state.velocity = [0.0; 3];
        self.state.body_rate = [0.0; 3];
        self.on_ground = false;
        self.lifting_off = true;
        log.event(format_args!("lift-off at t = {:.9} s", time + crossing));
        if dt - crossing > 0.0 {
            self.fly(dt - crossing, time + crossing, log);
        }
    }

    /// Free flight over `dt` under the input `self.last_input` (read in place: no copy of the
    /// input per step), with touch-down detection. Inlined into the sub-step loop (its one
    /// caller per sub-step): as a call it saved and restored registers every step.
    #[inline(always)]
    fn fly(&mut self, dt: f64, time: f64, log: &mut Log) {
        let p = &self.params;
        let u = &self.last_input;
        let vz_before = self.state.velocity[2];
        physics::rk4_advance(&self.coefficients, &mut self.state, u, dt);
        let next = &self.state;
        if next.position[2] > 0.0 {
            if self.lifting_off && next.position[2] > LIFTOFF_CLEARANCE {
                self.lifting_off = false;
            }
            return;
        }
        if self.lifting_off {
            // z ≤ 0 before the vehicle has ever been more than
            // LIFTOFF_CLEARANCE above the ground since its lift-off. Right
            // after the crossing the net upward force is zero up to
            // round-off (~1e-15 N) and z grows like t³, so such a z is
            // numerical noise or the thrust falling back below the weight
            // before the vehicle left: not a touch-down (no log, no
            // touchdown_speed, no crash check, no levelling).
            let lifting = if self.coefficients.general() {
                self.coefficients.lift_at_rest(&self.state, u) > 0.0
            } else {
                let (a, b) = physics::vertical_force_at_rest(p, self.state.attitude, u);
                a * self.state.rotor_thrust.iter().sum::<f64>() + b > 0.0
            };
            self.back_at_zero_while_lifting_off(lifting, time + dt, log);
            return;
        }
        // Touch-down inside this sub-step. The vertical speed at the
        // crossing, with the sub-step's mean vertical acceleration a:
        // v_end² = v_c² + 2 a z_end. The touch-down speed is the full speed
        // (horizontal included), and so is the crash check.
        let az = (next.velocity[2] - vz_before) / dt;
        let vz_c2 = (next.velocity[2].powi(2) - 2.0 * az * next.position[2]).max(0.0);
        let vh2 = next.velocity[0].powi(2) + next.velocity[1].powi(2);
        let speed = (vh2 + vz_c2).sqrt();
        self.touch_down(speed, time + dt, log);
    }

    /// The touch-down rule of both interfaces, at the crossing of z = 0 with full speed `speed`
    /// (horizontal included) at time `at`: above crash_speed or tilted more than crash_tilt it
    /// crashes (latched, stays on the ground); else it settles level on its legs, keeping its
    /// heading. Returns whether it crashed.
    fn touch_down(&mut self, speed: f64, at: f64, log: &mut Log) -> bool {
        let tilt = physics::rotation(self.state.attitude)[2][2].clamp(-1.0, 1.0).acos();
        self.touchdown_speed = speed;
        let crash = speed > self.crash_speed || tilt > self.crash_tilt;
        self.state.position[2] = 0.0;
        self.state.velocity = [0.0; 3];
        self.state.body_rate = [0.0; 3];
        self.on_ground = true;
        if crash {
            self.crashed = true;
            log.event(format_args!(
                "CRASH at t = {at:.4} s: touch-down speed {speed:.3} m/s (crash_speed {}), tilt {:.1} deg",
                self.crash_speed,
                tilt.to_degrees()
            ));
        } else {
            let yaw = physics::euler_from_quat(self.state.attitude)[2];
            self.state.attitude = physics::quat_from_euler([0.0, 0.0, yaw]);
            log.event(format_args!("touch-down at t = {at:.4} s, {speed:.3} m/s"));
        }
        crash
    }

    /// Back at z ≤ 0 before ever clearing LIFTOFF_CLEARANCE since the lift-off (both
    /// interfaces): not a touch-down (no touchdown_speed, no crash check, no levelling). Still
    /// lifting (`lifting`: net upward force at rest): keep flying without the downward speed;
    /// else rest again where it stands (it moved < 1 µm).
    fn back_at_zero_while_lifting_off(&mut self, lifting: bool, at: f64, log: &mut Log) {
        self.state.position[2] = 0.0;
        if lifting {
            self.state.velocity[2] = self.state.velocity[2].max(0.0);
        } else {
            self.state.velocity = [0.0; 3];
            self.state.body_rate = [0.0; 3];
            self.on_ground = true;
            self.lifting_off = false;
            log.event(format_args!(
                "back on the ground at t = {at:.9} s: thrust fell below the weight within {LIFTOFF_CLEARANCE:e} m of lift-off"
            ));
        }
    }

    /// Writes every output for the state at `time`, with the sensor noise
    /// of the parameters.
    #[inline(always)]
    fn write_outputs(&mut self, vars: &mut Vars, time: f64) {
        self.write_outputs_with(vars, time, true);
    }

    /// The input of the dynamics at a time in Model Exchange: the master's
    /// inputs with the scheduled rotor fault once its time event has passed.
    fn me_input(&self, vars: &Vars) -> Input {
        let mut u = Self::input_from(vars);
        if self.fault_rotor > 0 && self.rotor_fault_announced {
            u.rotor_effectiveness[self.fault_rotor - 1] *= self.fault_effectiveness;
        }
        u
    }

    /// The Model Exchange state vector of the current state ([`NUMBER_OF_STATES`],
    /// table order): the yaw slot holds the total yaw-momentum rate.
    fn me_states(&self) -> [f64; NUMBER_OF_STATES] {
        let s = &self.state;
        let r_tilde = s.body_rate[2] - self.coefficients.spin_rate_offset(&s.rotor_thrust);
        let mut x = [0.0; NUMBER_OF_STATES];
        x[0..3].copy_from_slice(&s.position);
        x[3..6].copy_from_slice(&s.velocity);
        x[6..10].copy_from_slice(&s.attitude);
        x[10..12].copy_from_slice(&s.body_rate[..2]);
        x[12] = r_tilde;
        x[13..17].copy_from_slice(&s.rotor_thrust);
        x
    }

    /// Writes the state rows from the current state.
    fn write_states(&self, vars: &mut Vars) {
        let x = self.me_states();
        vars.set(P::StatePosition, &x[0..3]);
        vars.set(P::StateVelocity, &x[3..6]);
        vars.set(P::StateAttitude, &x[6..10]);
        vars.set(P::StateBodyRate, &x[10..12]);
        vars.set(P::StateYawMomentumRate, &x[12..13]);
        vars.set(P::StateRotorThrust, &x[13..17]);
    }

    /// Writes the derivative rows for the current state and input `u`: the
    /// momentum-form dynamics in flight (as the RK4 integrates them, with
    /// the quaternion normalized), only the motor lag on the ground.
    fn write_derivatives(&self, vars: &mut Vars, u: &Input) {
        let c = &self.coefficients;
        let demanded = c.demanded_motor_state(u);
        let d = if self.on_ground {
            let lag: [f64; 4] =
                std::array::from_fn(|i| (demanded[i] - self.state.rotor_thrust[i]) / self.params.rotor_time_constant);
            State { attitude: [0.0; 4], rotor_thrust: lag, ..State::default() }
        } else {
            let mut y = self.state;
            y.normalize_attitude();
            y.body_rate[2] -= c.spin_rate_offset(&y.rotor_thrust);
            physics::momentum_form_derivatives_with(c, &y, u, &demanded)
        };
        vars.set(P::DerPosition, &d.position);
        vars.set(P::DerVelocity, &d.velocity);
        vars.set(P::DerAttitude, &d.attitude);
        vars.set(P::DerBodyRate, &d.body_rate[..2]);
        vars.set(P::DerYawMomentumRate, &d.body_rate[2..]);
        vars.set(P::DerRotorThrust, &d.rotor_thrust);
    }

    /// The next scheduled time event after `time`: the rotor fault and the
    /// gyro fault times (the gyro reading switches there).
    fn next_time_event(&self, time: f64) -> Option<f64> {
        let rotor = (self.fault_rotor > 0 && !self.rotor_fault_announced).then_some(self.fault_time);
        let gyro = Some(self.gyro_fault_time);
        let axis = self.gyro_axis_fault.mode.iter().any(|&m| m != 0).then_some(self.gyro_axis_fault.time);
        [rotor, gyro, axis].into_iter().flatten().filter(|&t| t > time).reduce(f64::min)
    }

    /// [`Self::write_outputs`] with the sensor noise of the parameters (`with_noise`) or none
    /// (Model Exchange). A flag rather than the standard deviations by value: no copy of them
    /// per step. Inlined into its callers (the step's end among them): no call per step.
    #[inline(always)]
    fn write_outputs_with(&mut self, vars: &mut Vars, time: f64, with_noise: bool) {
        let s = &self.state;
        let p = &self.params;
        let rotation = physics::rotation(s.attitude);
        let attitude = physics::euler_from_rotation(&rotation);
        // The last output row first: its bounds check covers every row below it (the outputs
        // are one block of value references), so the writes after it need none.
        vars.put(const { P::Crashed.vr() }, [f64::from(u8::from(self.crashed))]);
        vars.put(const { P::TouchdownSpeed.vr() }, [self.touchdown_speed]);
        vars.put(const { P::Position.vr() }, s.position);
        vars.put(const { P::Velocity.vr() }, s.velocity);
        vars.put(const { P::Attitude.vr() }, attitude);
        vars.put(const { P::BodyRate.vr() }, s.body_rate);
        vars.put(const { P::RotorThrust.vr() }, self.coefficients.rotor_thrusts(&s.rotor_thrust));
        vars.put(const { P::RotorSpeed.vr() }, self.coefficients.rotor_speeds(&s.rotor_thrust));
        vars.put(const { P::RotorHealth.vr() }, self.last_input.rotor_effectiveness.map(|e| e.clamp(0.0, 1.0)));

        // The gyro fault inputs by their constant value references (no row lookup); the healthy
        // defaults (scale 1, bias 0, drift 0) leave the rate as it is.
        let fault = GyroFault {
            bias: vars.take(const { P::GyroBias.vr() }),
            drift: vars.take(const { P::GyroDrift.vr() }),
            scale: vars.take(const { P::GyroScale.vr() }),
        };
        // Without a scheduled axis failure (every mode 0) the rate is sensed as it is and no
        // reading is held: one comparison instead of two per-axis schedule checks.
        let axis_faults = self.gyro_axis_fault.mode != [0; 3];
        let sensed = if axis_faults { self.gyro_axis_fault.sensed_rate(s.body_rate, time) } else { s.body_rate };
        let hold_stuck =
            |reading: Vec3| if axis_faults { self.gyro_axis_fault.hold_stuck(reading, time) } else { reading };
        let gyro_true = if fault == GyroFault::NONE {
            sensed
        } else {
            sensors::gyro_reading(sensed, &fault, time, self.gyro_fault_time)
        };
        let accel_world = if self.on_ground {
            [0.0; 3]
        } else {
            physics::acceleration_with_rotation(&self.coefficients, &rotation, s, &self.last_input)
        };
        let specific_force = sensors::specific_force(&rotation, accel_world, p.gravity);

        let n = self.noise;
        if !with_noise || n.is_off() {
            // No noise: the measurements are the true values (no draw, no check per signal),
            // written straight from where they are.
            let mut attitude_m = attitude;
            attitude_m[2] = airframe::wrap_angle(attitude_m[2]);
            vars.put(const { P::PositionMeasured.vr() }, s.position);
            vars.put(const { P::VelocityMeasured.vr() }, s.velocity);
            vars.put(const { P::AttitudeMeasured.vr() }, attitude_m);
            vars.put(const { P::Gyro.vr() }, hold_stuck(gyro_true));
            vars.put(const { P::Accelerometer.vr() }, specific_force);
            return;
        }
        let position = self.rng.perturb(s.position, n.position);
        let velocity = self.rng.perturb(s.velocity, n.velocity);
        let mut attitude_m = self.rng.perturb(attitude, n.attitude);
        attitude_m[2] = airframe::wrap_angle(attitude_m[2]);
        let gyro = hold_stuck(self.rng.perturb(gyro_true, n.gyro));
        let accel = self.rng.perturb(specific_force, n.accelerometer);
        vars.put(const { P::PositionMeasured.vr() }, position);
        vars.put(const { P::VelocityMeasured.vr() }, velocity);
        vars.put(const { P::AttitudeMeasured.vr() }, attitude_m);
        vars.put(const { P::Gyro.vr() }, gyro);
        vars.put(const { P::Accelerometer.vr() }, accel);
    }
}

impl Model for QuadrotorPlant {
    const MODEL_IDENTIFIER: &'static str = "QuadrotorPlant";
    const MODEL_NAME: &'static str = "QuadrotorPlant";
    const DESCRIPTION: &'static str = "6-DOF quadrotor (Newton-Euler, quaternion attitude) with first-order rotor lag, rotor-effectiveness faults, gyro bias/drift/scale/dead/stuck faults, disturbances, wind, sensor noise and a ground plane. World z up; body x forward, y left, z up; positive pitch is nose down.";
    const VARIABLES: &'static [fmi2_cs::Variable] = PlantVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 20.0, step_size: 0.01 };

    fn new(_ctx: &Context) -> Self {
        QuadrotorPlant {
            params: Params::paper_002(),
            coefficients: physics::Coefficients::new(&Params::paper_002()),
            state: State { attitude: [1.0, 0.0, 0.0, 0.0], ..State::default() },
            on_ground: false,
            crashed: false,
            touchdown_speed: 0.0,
            lifting_off: false,
            rng: Rng::new(0),
            noise: NoiseStd::default(),
            integration_step: 0.001,
            max_substeps: 1e6,
            crash_speed: 1.0,
            crash_tilt: std::f64::consts::FRAC_PI_3,
            fault_rotor: 0,
            fault_time: 12.0,
            fault_effectiveness: 0.0,
            gyro_fault_time: 0.0,
            gyro_axis_fault: GyroAxisFault::default(),
            rotor_fault_announced: false,
            gyro_fault_announced: false,
            last_input: Input::default(),
            me_started: false,
        }
    }

    fn on_set(&mut self, vars: &mut Vars, row: usize) -> ModelResult {
        if row == P::Airframe as usize {
            let preset = match vars.integer(P::Airframe) {
                1 => Params::paper_002(),
                2 => Params::paper_001(),
                3 => Params::hummingbird(),
                other => return Err(format!("unknown airframe {other}")),
            };
            apply_airframe(vars, &preset);
        }
        Ok(())
    }

    fn initialize(&mut self, vars: &mut Vars, ctx: &Context, start_time: f64, log: &mut Log) -> ModelResult {
        *self = Self::new(ctx);
        self.params = params_from(vars);
        self.coefficients = physics::Coefficients::new(&self.params);
        let p = &self.params;
        if p.rotor_model == 2 && p.max_rotor_speed <= 0.0 {
            return Err("rotor_model = 2 (rotor speed as the motor state) needs max_rotor_speed > 0".into());
        }
        let hover = p.hover_thrust_per_rotor();
        if 4.0 * p.max_rotor_thrust < p.mass * p.gravity {
            log.warning(format_args!(
                "4 x max_rotor_thrust = {} N cannot lift mass*gravity = {} N",
                4.0 * p.max_rotor_thrust,
                p.mass * p.gravity
            ));
        }
        let mut position = v3(vars, P::InitialPosition);
        self.on_ground = position[2] <= 0.0;
        if self.on_ground {
            position[2] = 0.0;
        }
        let initial_thrust = match vars.scalar(P::InitialRotorThrust) {
            t if t < 0.0 => {
                if self.on_ground {
                    0.0
                } else {
                    hover.min(p.max_rotor_thrust)
                }
            }
            t => t.min(p.max_rotor_thrust),
        };
        self.state = State {
            position,
            velocity: if self.on_ground { [0.0; 3] } else { v3(vars, P::InitialVelocity) },
            attitude: physics::quat_from_euler(v3(vars, P::InitialAttitude)),
            body_rate: if self.on_ground { [0.0; 3] } else { v3(vars, P::InitialBodyRate) },
            rotor_thrust: [self.coefficients.aero.motor_state_for_thrust(initial_thrust); 4],
        };
        self.rng = Rng::new(vars.integer(P::NoiseSeed) as i64 as u64);
        self.noise = NoiseStd::read(vars, vars.vr_of(P::Noise));
        let stable = physics::stable_step(&self.params);
        self.integration_step = vars.scalar(P::IntegrationStep).min(stable);
        if self.integration_step < vars.scalar(P::IntegrationStep) {
            log.event(format_args!(
                "sub-steps of at most {stable} s (half the fastest time constant of rotor_time_constant, inertia/rotational_damping, mass/translational_drag), below integration_step = {} s",
                vars.scalar(P::IntegrationStep)
            ));
        }
        self.max_substeps = f64::from(vars.integer(P::MaxSubsteps));
        self.crash_speed = vars.scalar(P::CrashSpeed);
        self.crash_tilt = vars.scalar(P::CrashTilt);
        self.fault_rotor = vars.integer(P::FaultRotor) as usize;
        self.fault_time = vars.scalar(P::FaultTime);
        self.fault_effectiveness = vars.scalar(P::FaultEffectiveness);
        self.gyro_fault_time = vars.scalar(P::GyroFaultTime);
        let mode = vars.array::<3>(P::GyroAxisFault);
        self.gyro_axis_fault = GyroAxisFault {
            mode: mode.map(|m| m as i32),
            stuck_value: v3(vars, P::GyroStuckValue),
            time: vars.scalar(P::GyroAxisFaultTime),
        };
        self.last_input = Self::input_from(vars);
        log.event(format_args!(
            "initialized at t = {start_time}: {} kg, {} layout, {}, rotor thrust {initial_thrust} N",
            self.params.mass,
            if self.params.layout == Layout::Plus { "plus" } else { "X" },
            if self.on_ground { "on the ground" } else { "in the air" }
        ));
        self.write_outputs(vars, start_time);
        self.write_states(vars);
        let u = self.last_input;
        self.write_derivatives(vars, &u);
        Ok(())
    }

    fn do_step(&mut self, vars: &mut Vars, time: f64, step: f64, log: &mut Log) -> ModelResult {
        let n = fmi2_cs::step_pieces(step, self.integration_step, self.max_substeps, "max_substeps")?;
        // One piece (the usual case) is the step itself: step / 1 without the conversion and
        // the division.
        let dt = if n == 1 { step } else { step / n as f64 };
        // The sub-steps' input, built where it is kept (the accelerometer and the derivative
        // rows read it after the step): the master's inputs, unchanged over the step, so read
        // once, with the scheduled fault from its time on.
        Self::read_input(vars, &mut self.last_input);
        // The sub-step's index as a float, counted up (exact: at most max_substeps ≤ 1e9, far
        // below 2⁵³), not converted from the integer in every sub-step.
        let mut index = 0.0;
        for _ in 0..n {
            let t = time + index * dt;
            index += 1.0;
            if self.fault_rotor > 0 && t >= self.fault_time {
                let u = &mut self.last_input;
                // On the master's value (an earlier sub-step of this step may have applied it).
                u.rotor_effectiveness = vars.take(const { P::RotorEffectiveness.vr() });
                u.rotor_effectiveness[self.fault_rotor - 1] *= self.fault_effectiveness;
                if !self.rotor_fault_announced {
                    self.rotor_fault_announced = true;
                    log.event(format_args!(
                        "scheduled fault: rotor {} effectiveness x {} from t = {t:.4} s",
                        self.fault_rotor, self.fault_effectiveness
                    ));
                }
            }
            self.advance(dt, t, log);
        }
        let end = time + step;
        // gyro_fault_time > 0 first: with the default 0 the rest is not evaluated.
        if self.gyro_fault_time > 0.0 && !self.gyro_fault_announced && end >= self.gyro_fault_time {
            self.gyro_fault_announced = true;
            log.event(format_args!("gyro fault inputs active from t = {} s", self.gyro_fault_time));
        }
        if !self.state.is_finite() {
            return Err(format!(
                "the vehicle state became non-finite (position {:?}); check the parameters",
                self.state.position
            ));
        }
        self.write_outputs(vars, end);
        // The state and derivative rows follow when a master reads one
        // (write_state_and_derivative_rows).
        Ok(())
    }

    fn write_state_and_derivative_rows(&mut self, vars: &mut Vars) {
        self.write_states(vars);
        let u = self.last_input;
        self.write_derivatives(vars, &u);
    }

    const MODEL_EXCHANGE: Option<ModelExchangeInfo> =
        Some(ModelExchangeInfo { event_indicators: NUMBER_OF_EVENT_INDICATORS });

    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange> {
        Some(self)
    }
}

/// Model Exchange: the same vehicle, integrated by the master. Sensor
/// outputs are noise-free (the noise parameters are not applied: a random
/// value per evaluation would make the right-hand side of the integrator's
/// outputs discontinuous and the run depend on the solver's evaluation
/// points). The ground and the fault schedule become events: touch-down
/// (indicator 0, the altitude) resets the vehicle to rest with the
/// Co-Simulation rule (crash above crash_speed or crash_tilt, else level,
/// keeping the heading), lift-off (indicator 1, the net upward force at
/// rest) releases it; fault_time, gyro_fault_time and gyro_axis_fault_time
/// are time events. The quaternion is used normalized and renormalized at
/// every event.
impl ModelExchange for QuadrotorPlant {
    fn set_continuous_states(&mut self, x: &[f64]) {
        let s = &mut self.state;
        s.position.copy_from_slice(&x[0..3]);
        s.velocity.copy_from_slice(&x[3..6]);
        s.attitude.copy_from_slice(&x[6..10]);
        s.rotor_thrust.copy_from_slice(&x[13..17]);
        if self.on_ground {
            // Resting: the yaw-momentum slot is held (derivative 0) while
            // the rotors spin up; the body does not turn.
            s.body_rate = [0.0; 3];
        } else {
            s.body_rate = [x[10], x[11], x[12] + self.coefficients.spin_rate_offset(&s.rotor_thrust)];
        }
    }

    fn evaluate(&mut self, vars: &mut Vars, time: f64, z: &mut [f64]) {
        let u = self.me_input(vars);
        self.last_input = u;
        let mut unit = self.state;
        unit.normalize_attitude();
        let integrated = std::mem::replace(&mut self.state, unit);
        self.write_outputs_with(vars, time, false);
        self.write_derivatives(vars, &u);
        self.state = integrated;
        let p = &self.params;
        let lift = if self.coefficients.general() {
            self.coefficients.lift_at_rest(&unit, &u)
        } else {
            let (a, b) = physics::vertical_force_at_rest(p, unit.attitude, &u);
            a * unit.rotor_thrust.iter().sum::<f64>() + b
        };
        z[0] = if self.on_ground { 1.0 } else { unit.position[2] };
        z[1] = match (self.on_ground, self.crashed, self.lifting_off) {
            (true, false, _) => lift,
            (false, _, true) => unit.position[2] - LIFTOFF_CLEARANCE,
            _ => 1.0,
        };
    }

    fn event_update(&mut self, vars: &mut Vars, time: f64, log: &mut Log) -> Result<EventUpdate, String> {
        if !self.me_started {
            self.me_started = true;
            let n = self.noise;
            if [n.position, n.velocity, n.attitude, n.gyro, n.accelerometer].iter().any(|&s| s > 0.0) {
                log.warning(format_args!(
                    "Model Exchange: the *_noise_std parameters are not applied; the sensor outputs are noise-free"
                ));
            }
        }
        if !self.state.is_finite() {
            return Err(format!("the vehicle state is non-finite (position {:?})", self.state.position));
        }
        let before = self.state;
        self.state.normalize_attitude();
        if self.fault_rotor > 0 && !self.rotor_fault_announced && time >= self.fault_time {
            self.rotor_fault_announced = true;
            log.event(format_args!(
                "scheduled fault: rotor {} effectiveness x {} from t = {time:.4} s",
                self.fault_rotor, self.fault_effectiveness
            ));
        }
        if !self.gyro_fault_announced && time >= self.gyro_fault_time && self.gyro_fault_time > 0.0 {
            self.gyro_fault_announced = true;
            log.event(format_args!("gyro fault inputs active from t = {} s", self.gyro_fault_time));
        }
        let u = self.me_input(vars);
        let p = self.params.clone();
        let c = self.coefficients;
        let lift = |s: &State| {
            if c.general() {
                return c.lift_at_rest(s, &u);
            }
            let (a, b) = physics::vertical_force_at_rest(&p, s.attitude, &u);
            a * s.rotor_thrust.iter().sum::<f64>() + b
        };
        let mut again = false;
        let z = self.state.position[2];
        if self.on_ground {
            if !self.crashed && lift(&self.state) > 0.0 {
                self.state.velocity = [0.0; 3];
                self.state.body_rate = [0.0; 3];
                self.on_ground = false;
                self.lifting_off = true;
                log.event(format_args!("lift-off at t = {time:.9} s"));
            }
        } else if self.lifting_off && z > LIFTOFF_CLEARANCE {
            self.lifting_off = false;
        } else if z < 0.0 || (z <= GROUND_EVENT_TOLERANCE && self.state.velocity[2] < 0.0) {
            if self.lifting_off {
                // As in Co-Simulation: back at z = 0 before ever clearing
                // LIFTOFF_CLEARANCE is not a touch-down.
                let lifting = lift(&self.state) > 0.0; // attitude and rotor thrusts only
                self.back_at_zero_while_lifting_off(lifting, time, log);
            } else {
                // Touch-down: the state is at the crossing, so the speed is
                // the full speed there (horizontal included).
                let speed = physics::norm(self.state.velocity);
                // Thrust above the weight already: lift off in the next iteration.
                again = !self.touch_down(speed, time, log) && lift(&self.state) > 0.0;
            }
        }
        let changed = self.state != before;
        if changed {
            self.write_states(vars);
        }
        Ok(EventUpdate {
            new_discrete_states_needed: again,
            terminate_simulation: false,
            values_of_continuous_states_changed: changed,
            next_event_time: self.next_time_event(time),
        })
    }
}

/// Model Exchange: a vehicle descending at most this high above the ground
/// at an event counts as touching down (the integrator locates the
/// crossing of z = 0 to within its tolerance, from either side).
pub const GROUND_EVENT_TOLERANCE: f64 = 1e-9;
