//! `QuadFaultTolerant` as an FMI model: the shared controller rows and PID
//! gains, its own rows (fault information, the three-rotor law's gains, the
//! detector's settings, the assumed rotor model), and the law that switches
//! from the cascaded PID to the three-rotor law when a rotor is lost.

use airframe::{PAPER_002, Params};
use controller_core::{CascadedPid, ControlLaw, Diagnostics, Measurement, Reference, Sampled};
use fmi2_cs::{Context, Log, ModelResult, Variable as V, VariableGroup, Vars};
use serde::{Deserialize, Serialize};

use crate::detect::{Detector, DetectorConfig};
use crate::ftc::{FtGains, FtOutput, ThreeRotorControl};
use crate::indi::{Indi, IndiConfig};

controller_core::controller_variables! {
    pub enum FtVar;
    // The reference feed-forward on (QuadPID's and the papers' controllers keep it off): without it
    // the position loop lags a moving reference by about v kd/kp, 1.5 m at 1.5 m/s, which leaves a
    // circle or forward flight outside the outcome's 1 m at the end (docs/studies/double_faults.md).
    with_pid_gains(reference_feedforward = 1.0);
    gyro_fdi_bias;
    // ---- fault information
    RotorHealth => V::input("rotor_health", 4, &[1.0],
        "Effectiveness of each rotor as the plant applies it (connect to the plant's rotor_health: ground truth); used only with fault_information = 1")
        .range(0.0, 1.0),
    Settings => group FaultSettings,
    Indi => group IndiConfig,
    ThreeRotorGains => group FtGains,
    CouplingEstimation => V::integer_parameter("coupling_estimation", 1,
        "Three-rotor law: 1 = estimate the roll/pitch rate coupling r (J_z - J_x) + h_r online (least squares on the measured angular acceleration, the assumed inertia and rotor inertia as the prior) and fly on the estimate; 0 = the assumed airframe's. With the yaw inertia or rotor_inertia off the assumption the model's coupling has the wrong size and, during the spin-up, the wrong sign")
        .range(0.0, 1.0),
    Rotors => group AssumedRotors,
    Detector => group DetectorConfig,
    // ---- outputs
    RotorHealthEstimate => V::output("rotor_health_estimate", 4,
        "Estimated effectiveness of each rotor from the torque/thrust residual (1 for rotors not isolated); latched once the isolated rotor is no longer driven")
        .discrete(),
    DetectedRotor => V::integer_output("detected_rotor",
        "Rotor declared faulty by the detector (1..4), 0 while none"),
    DetectionTime => V::output("detection_time", 1,
        "Time since initialization at which the detector declared the fault (-1 before)").unit("s").discrete(),
    LostRotor => V::integer_output("lost_rotor",
        "Rotor the three-rotor law treats as lost (1..4; from rotor_health when told, from the detector when not), 0 while the cascaded PID flies and while the spinning law still flies a rotor weakened below the four-rotor limit (not told: commanded to a share of its estimated thrust, counted on in the allocation and the relaxed-hover equilibrium)"),
    FlightMode => V::integer_output("flight_mode",
        "Mode the law flies: 0 four rotors (the cascaded PID, weakened rotors compensated), 1 spinning (three rotors, one lost; or, not told, four with one weakened below the four-rotor limit flown at a share of its estimate, lost_rotor 0), 2 two opposite rotors, 3 emergency landing (no steady state on what is left: a controlled descent to touch-down)"),
    ResidualTorque => V::output("residual", 3,
        "Filtered detection residual: roll and pitch torque residual divided by the arm length, and thrust residual (all in N)")
        .unit("N").discrete(),
    ThrustDirectionError => V::output("thrust_direction_error", 1,
        "Three-rotor law: distance of the desired thrust direction in body axes from the target spin axis (about the angle)")
        .unit("rad").discrete(),
}

/// How the law learns about faults and which inner loop it flies: QuadFaultTolerant's FMI
/// parameters, declared here once.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct FaultSettings {
    /// 1 = told: use the rotor_health input; 0 = not told (the default): detect and isolate a lost rotor from the measurements (rotor_health_estimate)
    #[fmi(start = 0, range = (0.0, 1.0))]
    pub fault_information: i32,
    /// Told: a rotor whose rotor_health is below this is treated as lost: commanded to 0, the three-rotor law takes over (latched). Above it the cascaded PID flies on, its command to that rotor divided by the effectiveness. Not told, the three-rotor law takes over when the detector declares a fault (detection_threshold), and a rotor below the four-rotor limit is still flown in its spin (at a share of its estimate) while its estimate stays above this
    #[fmi(start = 0.35, range = (0.0, 1.0))]
    pub loss_threshold: f64,
    /// Not told: after a rotor is declared faulty, the vehicle stays on four rotors (the cascaded PID, that rotor's command divided by its effectiveness estimate) while the estimate e keeps four-rotor hover feasible, e*max_rotor_thrust >= (1 + four_rotor_margin) * the hover thrust per rotor (yaw still balanced); below that the three-rotor law takes over (latched). Larger: three-rotor flight sooner
    #[fmi(start = 0.05, range = (0.0, 10.0))]
    pub four_rotor_margin: f64,
    /// Not told, before a fault is declared: when the detector's effectiveness estimate of a rotor is below this, its opposite rotor is capped at the thrust the failing one still makes (limits the pitch/roll rate built up while the detection is confirmed); 0 = off
    #[fmi(start = 0.8, range = (0.0, 1.0))]
    pub reflex_threshold: f64,
    /// Not told, the reflex: the opposite rotor is capped at (1 - reflex_gain*(1 - e)) times its thrust, e the failing rotor's effectiveness estimate (1 = the thrust the failing rotor still makes; larger anticipates the rest of a loss still in the rotor lag)
    #[fmi(start = 5.0, range = (0.0, 100.0))]
    pub reflex_gain: f64,
    // Chosen on issue 27's DEV set (tests/transient_dev.rs, with small_rotor_thrust_priority
    // 0.3): 1, 1.5, 2 sum 41.8, 40.8, 40.7 m of altitude loss over its 28 flights of rotors 2 and
    // 3 (44.9 without it). Gated to small rotors: on 9.5 N rotors (the rotor-loss campaign's
    // cases, this harness) it raised the not-told partial losses' horizontal error at +5 s
    // (effectiveness 0.5 at 2 m/s: 0.07 to 0.32 m); with the gate those cases fly as before.
    /// Not told, rotors small for the airframe only (as small_rotor_thrust_priority): while the reflex acts, the thrust the failing rotor no longer makes (1 - e times its command) and the thrust the reflex takes off its opposite rotor are put, this many times over and shared equally, on the two rotors next to it (the loss's lift at once, before the detection is confirmed; their yaw torque is the way the loss spins the body anyway). 0 = off (the law before)
    #[fmi(start = 1.5, range = (0.0, 2.0))]
    pub reflex_collective: f64,
    /// Rotational inner loop, healthy flight and three-rotor law alike: 1 = model inversion (the default) (the torque from the full rigid-body model: inertia, Coriolis, rotor gyroscopic momentum, damping), 2 = incremental NDI (the torque increment that turns the measured angular acceleration into the desired one; needs only the inertia as control effectiveness; Smeur, Chu & de Croon 2016, Sun, Wang, Chu & de Visser 2021)
    #[fmi(start = 1, range = (1.0, 2.0))]
    pub inner_loop: i32,
}

/// The rotor and damping model the law assumes (defaults = the plant's): QuadFaultTolerant's
/// FMI parameters, declared here once.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct AssumedRotors {
    /// Assumed motor lag time constant (the plant's rotor_time_constant)
    #[fmi(start = PAPER_002.rotor_time_constant, unit = "s", range = (1e-3, 1.0))]
    pub rotor_time_constant: f64,
    /// Assumed rotational damping per body axis (the plant's rotational_damping)
    #[fmi(start = PAPER_002.rotational_damping, unit = "N.m.s/rad", range = (0.0, 10.0))]
    pub rotational_damping: [f64; 3],
    /// Assumed moment of inertia of one rotor (gyroscopic term)
    #[fmi(start = PAPER_002.rotor_inertia, unit = "kg.m2", range = (0.0, 1.0))]
    pub rotor_inertia: f64,
    /// Assumed rotor speed at max_rotor_thrust
    #[fmi(start = PAPER_002.max_rotor_speed, unit = "rad/s", range = (0.0, 1e5))]
    pub max_rotor_speed: f64,
}

/// Not told: how long a declared rotor's effectiveness estimate settles (three rotor time
/// constants of the default plant) before a partial loss is flown on four rotors (s). A complete
/// loss falls below the four-rotor limit within it and goes to the three-rotor law at once.
pub const DECISION_WINDOW: f64 = 0.06;

/// See [`FtLaw::flip_inverted_axes`] (chosen on the DEV sample of tests/double_faults.rs): the
/// leak (s), the attitude motion it judges from (rad) and how long the gyro must point against
/// it (s).
pub const SIGN_WINDOW: f64 = 0.1;
pub const SIGN_MOTION: f64 = 0.1;
pub const SIGN_CONFIRM: f64 = 0.02;

/// Not told: a roll or pitch gyro axis whose angle (its Euler rate integrated, high-passed over
/// SIGN_WINDOW) differs from the measured attitude's (the same high-pass) by more than
/// SUSPECT_ANGLE (rad) is left out of the rotor detector's torque fit for SUSPECT_HOLD (s), before
/// the gyro FDI has declared it (a dead axis in hover: the FDI has had no motion to judge it by,
/// and the detector's torque residual of that axis is then the law's own command; chosen on the
/// DEV sample of tests/double_faults.rs).
pub const SUSPECT_ANGLE: f64 = 0.04;
pub const SUSPECT_HOLD: f64 = 0.3;

/// See [`FtLaw::hysteresis`] (chosen on the DEV sample of tests/double_faults.rs).
pub const LOSS_HYSTERESIS: f64 = 0.1;
/// Not told, on three rotors: the equilibrium margin (N) below which the estimate leaves no
/// steady state, and how long it must stay there (s) before the emergency landing latches (chosen
/// on the DEV sample of tests/double_faults.rs).
pub const EMERGENCY_MARGIN: f64 = 0.2;
pub const EMERGENCY_CONFIRM: f64 = 0.3;
/// Not told: the share of what a rotor weakened below the four-rotor limit still makes (its
/// estimate times max_rotor_thrust) that the spinning law asks of it
/// ([`FtLaw::weakened_rotor_thrust`]). 0.3: the feasibility oracle's best relaxed hover at 0.42
/// on the default airframe asks 1.22 N of the 3.99 N it makes (chosen on the DEV sample of
/// tests/double_faults.rs).
pub const WEAK_SHARE: f64 = 0.15;
/// Not told: how long (s) the estimate of that rotor must stay below loss_threshold before it is
/// given up ([`FtLaw::weakened_rotor_thrust`]; set once: six 5 ms samples).
pub const WEAK_CONFIRM: f64 = 0.03;
/// Not told: the share of loss_threshold below which that rotor is given up at once (a complete
/// loss reads 0 within DECISION_WINDOW; a partial one at 0.45 dipped to 0.25 when the law
/// switched; chosen on the DEV sample of tests/double_faults.rs). Applied with a gyro axis declared
/// failed only within DECISION_WINDOW of the spinning law engaging ([`FtLaw::weakened_rotor_thrust`]).
pub const WEAK_FLOOR: f64 = 0.5;

/// The FMI model.
pub type QuadFaultTolerant = Sampled<FtLaw>;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Parts {
    pid: CascadedPid,
    ftc: ThreeRotorControl,
    detector: Detector,
    /// The incremental inner loop, with `inner_loop = 2`.
    indi: Option<Indi>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FtLaw {
    parts: Option<Parts>,
    told: bool,
    loss_threshold: f64,
    reflex_threshold: f64,
    reflex_gain: f64,
    reflex_collective: f64,
    /// Effectiveness below which a detected rotor leaves four-rotor hover infeasible.
    four_rotor_limit: f64,
    /// Not told: since when a rotor has been seen weakened without being declared.
    weakened_since: Option<f64>,
    /// Rotor (0-based) flown without, once lost.
    lost: Option<usize>,
    /// Told: the rotor opposite `lost`, once it is lost too (the two-rotor law flies); not told,
    /// the same from the detector's estimate of every rotor ([`FtLaw::rejudge`]).
    second_lost: Option<usize>,
    /// Not told: no steady state on what is left (two adjacent rotors lost, or the rotors left
    /// too weak for the law that would fly them): the emergency landing, latched.
    emergency: bool,
    /// Not told, on three rotors: since when the three-rotor law's equilibrium on the estimate of
    /// every rotor has had no steady state (margin below -EMERGENCY_MARGIN).
    infeasible_since: Option<f64>,
    /// Time since initialization (s).
    clock: f64,
    /// Not told: the rotor flown without has been given up ([`FtLaw::weakened_rotor_thrust`]),
    /// and how long its estimate has been below loss_threshold.
    weak_given_up: bool,
    weak_below_for: f64,
    /// Not told: when the three-rotor law engaged, and the thrust (N) it asks of the rotor flown
    /// without (0: lost).
    weak_since: Option<f64>,
    weak_thrust: f64,
    /// ... and the estimate of that rotor it is flown on (1 before).
    weak_estimate: f64,
    last_ft: FtOutput,
    /// Gyro axes read with their sign inverted (the gyro FDI's scale estimate below
    /// INVERTED_SCALE for INVERTED_CONFIRM), latched, and how long each has looked so.
    inverted: [bool; 3],
    inverted_for: [f64; 3],
    /// Roll and pitch: the measured attitude low-passed over SIGN_WINDOW, and the Euler rates the
    /// gyro implies integrated with the same leak (both the attitude through the same high-pass).
    attitude_lp: [f64; 2],
    gyro_angle: [f64; 2],
    /// Roll and pitch: how long more the axis stays suspected (SUSPECT_ANGLE), s.
    suspect_for: [f64; 2],
}

impl ControlLaw for FtLaw {
    const MODEL_IDENTIFIER: &'static str = "QuadFaultTolerant";
    const DESCRIPTION: &'static str = "Fault-tolerant quadrotor controller: the cascaded PID in healthy flight; after the complete loss of any one rotor (told through rotor_health, or detected and isolated from the measurements), or of two opposite rotors (told), it gives up yaw and controls the thrust direction while spinning (reduced-attitude dynamic inversion with the full rigid-body model, allocation over the three remaining rotors; Mueller & D'Andrea, ICRA 2014 and IJRR 2016; Sun, Wang, Chu & de Visser, IEEE T-RO 2021), holds position and lands on command. A second rotor fault is estimated jointly with the first and every rotor flown on its estimate (flight_mode: four, three, two opposite rotors, emergency landing); a gyro failure is not taken for a rotor loss. Shares the project's common controller interface.";
    const VARIABLES: &'static [fmi2_cs::Variable] = FtVar::TABLE;

    fn new(_ctx: &Context) -> Self {
        FtLaw {
            parts: None,
            told: false,
            loss_threshold: 0.35,
            reflex_threshold: 0.8,
            reflex_gain: 5.0,
            reflex_collective: 1.5,
            four_rotor_limit: 0.5,
            weakened_since: None,
            lost: None,
            second_lost: None,
            emergency: false,
            infeasible_since: None,
            clock: 0.0,
            weak_given_up: false,
            weak_below_for: 0.0,
            weak_since: None,
            weak_thrust: 0.0,
            weak_estimate: 1.0,
            last_ft: FtOutput::default(),
            inverted: [false; 3],
            inverted_for: [0.0; 3],
            attitude_lp: [0.0; 2],
            gyro_angle: [0.0; 2],
            suspect_for: [0.0; 2],
        }
    }

    fn on_set(&mut self, vars: &mut Vars, row: usize) -> ModelResult {
        controller_core::on_set_gain_preset(vars, row)
    }

    fn initialize(&mut self, vars: &Vars, _ctx: &Context, airframe: Params, _log: &mut Log) -> ModelResult {
        use FtVar as F;
        let rotors = AssumedRotors::read(vars, vars.vr_of(F::Rotors));
        let airframe = Params {
            rotor_time_constant: rotors.rotor_time_constant,
            rotational_damping: rotors.rotational_damping,
            rotor_inertia: rotors.rotor_inertia,
            max_rotor_speed: rotors.max_rotor_speed,
            ..airframe
        };
        let gains = FtGains::read(vars, vars.vr_of(F::ThreeRotorGains));
        let settings = FaultSettings::read(vars, vars.vr_of(F::Settings));
        self.four_rotor_limit = (1.0 + settings.four_rotor_margin) * airframe.hover_thrust_per_rotor()
            / airframe.max_rotor_thrust.max(1e-9);
        let cfg = DetectorConfig::read(vars, vars.vr_of(F::Detector));
        self.parts = Some(Parts {
            pid: controller_core::pid_from(vars, airframe.clone())?,
            ftc: {
                let mut ftc = ThreeRotorControl::new(gains, airframe.clone())?;
                ftc.estimate_coupling(vars.integer(F::CouplingEstimation) == 1);
                ftc
            },
            detector: Detector::new(cfg, airframe),
            indi: (settings.inner_loop == 2).then(|| Indi::new(IndiConfig::read(vars, vars.vr_of(F::Indi)))),
        });
        self.told = settings.fault_information == 1;
        self.loss_threshold = settings.loss_threshold;
        self.reflex_threshold = settings.reflex_threshold;
        self.reflex_gain = settings.reflex_gain;
        self.reflex_collective = settings.reflex_collective;
        self.lost = None;
        self.second_lost = None;
        self.emergency = false;
        self.infeasible_since = None;
        self.weakened_since = None;
        self.clock = 0.0;
        self.weak_given_up = false;
        self.weak_below_for = 0.0;
        self.weak_since = None;
        self.weak_thrust = 0.0;
        self.weak_estimate = 1.0;
        self.inverted = [false; 3];
        self.inverted_for = [0.0; 3];
        self.attitude_lp = [0.0; 2];
        self.gyro_angle = [0.0; 2];
        self.suspect_for = [0.0; 2];
        Ok(())
    }

    fn update(&mut self, m: &Measurement, r: &Reference, dt: f64, vars: &mut Vars) -> Diagnostics {
        use FtVar as F;
        // Taken out for the update (a move, no allocation), so the steps below can borrow both.
        let Some(mut parts) = self.parts.take() else { return Diagnostics::default() };
        let time = self.clock;
        self.clock += dt;
        // Judged in healthy flight only (after a rotor fault the scale estimate of the spin is
        // not the sensor's).
        let healthy = self.lost.is_none() && parts.detector.detected.is_none();
        let m = &self.flip_inverted_axes(m, dt, healthy);
        let accel = vars.array::<3>(F::Accelerometer);
        let told_health = vars.array::<4>(F::RotorHealth);

        // --- INDI's filters see the gyro and the torque the rotor model makes now
        if let Some(indi) = &mut parts.indi {
            indi.observe(m.gyro, parts.ftc.rotor_torque(), dt);
        }
        parts.ftc.observe_coupling(m.gyro, dt, self.lost.is_some() && self.second_lost.is_none());
        // --- detection (runs in both modes; decides only when not told)
        if dt > 0.0 {
            // The reading itself: the detector differentiates between fresh readings of the
            // master (a corrected rate would change at every sample).
            // Suspected only while the FDI has declared no axis (one torque axis is always kept)
            // and no rotor is declared lost: in the spin after a loss the Euler-rate integral
            // drifts from the attitude's high-pass by more than SUSPECT_ANGLE with a healthy
            // gyro (a 15-60 rad/s yaw rate, 1 ms samples), and an axis left out of the fit then
            // lets the isolation move the loss to a healthy rotor (RotorPy's Hummingbird, rotor
            // 1 lost at 12 s: docs/studies/aero.md).
            let mut failed = m.gyro_failed;
            if !m.gyro_failed.iter().any(|&f| f) && self.lost.is_none() {
                for k in 0..2 {
                    failed[k] |= self.suspect_for[k] > 0.0;
                }
                if failed[0] && failed[1] {
                    failed = [false; 3];
                }
            }
            parts.detector.update(m.gyro_reading, m.gyro, failed, accel[2], dt, time);
        }
        let flight = self.judge(&parts, told_health, time);
        if self.lost.is_none() {
            self.declare_loss(&mut parts, &flight.health);
        }
        if !self.told {
            self.rejudge(&mut parts, &flight.health);
        }
        // The emergency landing: the same laws, the reference on the ground below.
        let landing = Reference { position: [m.position[0], m.position[1], 0.0], ..*r };
        let r = if self.emergency { &landing } else { r };
        let d = match self.lost {
            None => self.four_rotors(&mut parts, m, r, dt, &flight),
            Some(lost) => {
                // Told, the rotor opposite the lost one lost as well: the two-rotor law.
                let o = (lost + 2) % 4;
                if self.told && self.second_lost.is_none() && flight.health[o] < self.loss_threshold {
                    self.second_lost = Some(o);
                }
                match self.second_lost {
                    Some(o) => self.two_rotors(&mut parts, [lost, o], m, r, dt, &flight.health),
                    None => self.three_rotors(&mut parts, lost, m, r, dt, &flight.health),
                }
            }
        };

        let det = &parts.detector;
        vars.set(F::RotorHealthEstimate, &det.health);
        vars.set_scalar(F::DetectedRotor, det.detected.map_or(0.0, |i| (i + 1) as f64));
        vars.set_scalar(F::DetectionTime, det.detection_time);
        // A weakened rotor still flown (asked for a thrust) is not lost.
        let flown = self.second_lost.is_none() && self.weak_thrust > 0.0;
        vars.set_scalar(F::LostRotor, self.lost.filter(|_| !flown).map_or(0.0, |i| (i + 1) as f64));
        vars.set_scalar(F::FlightMode, self.flight_mode() as f64);
        vars.set(F::ResidualTorque, &det.residual());
        vars.set_scalar(F::ThrustDirectionError, self.last_ft.direction_error);
        self.parts = Some(parts);
        d
    }
}

/// Not told: a rotor below the four-rotor limit is still flown on four rotors when a rotor next to
/// it is weakened too (its estimate below `detect::PAIR_ESTIMATE`: the three-rotor law would fly
/// on a weakened neighbour) and level four-rotor hover exists on the estimates with a spin the
/// four-rotor law can fly. Level hover on four rotors: opposite rotors equal (no roll or pitch
/// torque, any layout), T₁ = T₃ = x and T₂ = T₄ = m g/2 − x, each within its rotor's limit (A
/// and B the weaker rotor's limit in each pair: m g/2 − B ≤ x ≤ A); the split nearest the
/// balanced one (x = m g/4) leaves the yaw torque 2 k (2x − m g/2), which the damping settles as a
/// spin r = |τ_z| / D_z (the oracle's four-rotor mode, crates/feasibility); held only while
/// r ≤ HOLD_MAX_SPIN.
fn four_rotors_hold(p: &airframe::Params, health: &[f64; 4], worst: usize) -> bool {
    if ![(worst + 1) % 4, (worst + 3) % 4].iter().any(|&n| health[n] < crate::detect::PAIR_ESTIMATE) {
        return false;
    }
    let t = p.max_rotor_thrust;
    let (a, b) = (health[0].min(health[2]) * t, health[1].min(health[3]) * t);
    let w = 0.5 * p.mass * p.gravity;
    // (an estimate that is not a number holds nothing)
    let level = (a + b).partial_cmp(&w).is_some_and(|o| o.is_ge());
    if !level || p.rotational_damping[2].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return false;
    }
    // The balanced split moved into [m g/2 - B, A] (max, then min: no panic at a rounding edge).
    let x = (0.5 * w).max(w - b).min(a);
    let spin = 2.0 * p.yaw_moment_coefficient * (2.0 * x - w).abs() / p.rotational_damping[2];
    spin <= HOLD_MAX_SPIN
}

/// See [`four_rotors_hold`] (rad/s). Chosen on DEV: rotors weakened in turn, a neighbour at
/// 0.7-0.9 and then a rotor at 0.1-0.33 (constructed cases, the hover of studies/double_faults.py's
/// dev-large-197): held at the spins 5.6 and 6.9 rad/s they survived (landed and crashed on three
/// rotors); at 9.1 and 11.2 rad/s they crashed (lost and landed on three rotors). Without a bound
/// (any spin), studies/double_faults.py dev-large flew 114 of its 156 feasible cases.
pub const HOLD_MAX_SPIN: f64 = 8.0;

/// What one update flies on, from the detector (not told) or `rotor_health` (told).
struct Flight {
    /// The effectiveness each rotor's command is compensated for.
    health: [f64; 4],
    /// Not told: a declared rotor still inside its DECISION_WINDOW (the reflex stays on).
    deciding: bool,
    /// Not told: a rotor seen weakened, never declared, for DECISION_WINDOW already.
    reflex_over: bool,
}

impl FtLaw {
    /// A roll or pitch gyro axis whose sign is inverted (gyro_scale = -1) keeps its amplitude, so
    /// the gyro FDI's amplitude test does not see it, and the FDI's scale estimate does not
    /// either (its attitude filter is driven by the commanded acceleration, which follows the
    /// inverted reading). The law compares the measured attitude, high-passed over SIGN_WINDOW,
    /// with the gyro's Euler rates integrated with the same leak: when the attitude has moved
    /// more than SIGN_MOTION and the gyro's angle points the other way (their product below
    /// -1/2 of the attitude's square) for SIGN_CONFIRM, the axis is latched inverted and read
    /// with its sign turned back (the reading, without the FDI's bias correction, which the
    /// inverted reading corrupts). Judged in healthy flight only. A scale of 0.3-0.7 is flown
    /// through (the rate loops keep their margin).
    fn flip_inverted_axes(&mut self, m: &Measurement, dt: f64, judge: bool) -> Measurement {
        let mut out = *m;
        if dt <= 0.0 {
            self.attitude_lp = [m.attitude[0], m.attitude[1]];
            self.gyro_angle = [0.0; 2];
        } else {
            let e = controller_core::gyro_fdi::euler_rates_of(m.attitude, m.gyro);
            let a = (-dt / SIGN_WINDOW).exp();
            for k in 0..2 {
                self.attitude_lp[k] += (1.0 - a) * (m.attitude[k] - self.attitude_lp[k]);
                self.gyro_angle[k] = a * self.gyro_angle[k] + e[k] * dt;
                let hp = m.attitude[k] - self.attitude_lp[k];
                let against = hp * hp > SIGN_MOTION * SIGN_MOTION && self.gyro_angle[k] * hp < -0.5 * hp * hp;
                self.suspect_for[k] = if (hp - self.gyro_angle[k]).abs() > SUSPECT_ANGLE && !self.inverted[k] {
                    SUSPECT_HOLD
                } else {
                    (self.suspect_for[k] - dt).max(0.0)
                };
                if !self.inverted[k] && judge {
                    self.inverted_for[k] = if against { self.inverted_for[k] + dt } else { 0.0 };
                    self.inverted[k] = self.inverted_for[k] >= SIGN_CONFIRM && !m.gyro_failed[k];
                }
            }
        }
        for k in 0..2 {
            if self.inverted[k] && !m.gyro_failed[k] {
                out.gyro[k] = -m.gyro_reading[k];
                out.gyro_reading[k] = -m.gyro_reading[k];
            }
        }
        out
    }

    /// The `flight_mode` output.
    fn flight_mode(&self) -> i32 {
        if self.emergency {
            return 3;
        }
        match (self.lost, self.second_lost) {
            (None, _) => 0,
            (Some(_), None) => 1,
            (Some(_), Some(_)) => 2,
        }
    }

    fn judge(&mut self, parts: &Parts, told_health: [f64; 4], time: f64) -> Flight {
        // Not told, a declared rotor is judged for DECISION_WINDOW (its estimate settles with the
        // rotor lag) before it is flown on four rotors; meanwhile the reflex stays on.
        let deciding =
            !self.told && parts.detector.detected.is_some() && time - parts.detector.detection_time < DECISION_WINDOW;
        // A rotor the estimate sees weakened but never declared (a loss between
        // detection_threshold and reflex_threshold): the reflex acts for DECISION_WINDOW, then
        // that rotor is flown on four rotors with its command compensated.
        let weakened = !self.told
            && parts.detector.detected.is_none()
            && parts.detector.health.iter().any(|&h| h < self.reflex_threshold);
        if !weakened {
            self.weakened_since = None;
        } else if self.weakened_since.is_none() {
            self.weakened_since = Some(time);
        }
        let reflex_over = self.weakened_since.is_some_and(|t0| time - t0 >= DECISION_WINDOW);
        let health = if self.told {
            told_health
        } else if (parts.detector.detected.is_some() && !deciding) || reflex_over {
            parts.detector.health
        } else {
            [1.0; 4]
        };
        Flight { health, deciding, reflex_over }
    }

    /// Latches the lost rotor once four-rotor flight is no longer feasible, and engages the
    /// three-rotor law.
    fn declare_loss(&mut self, parts: &mut Parts, health: &[f64; 4]) {
        if self.told {
            let worst = (0..4).min_by(|&a, &b| health[a].total_cmp(&health[b])).unwrap_or(0);
            if health[worst] < self.loss_threshold {
                self.lost = Some(worst);
            }
        } else if let Some(i) = parts.detector.detected {
            // Not told: once a rotor is declared, its effectiveness estimate keeps being
            // refined while it is driven (its command divided by the estimate, below). The
            // three-rotor law takes over as soon as the estimate leaves four-rotor hover
            // infeasible — a complete loss within a few milliseconds of the declaration —
            // while a partial loss the other rotors can still balance (yaw included) is
            // flown on four rotors, without the spin.
            if parts.detector.health[i] < self.four_rotor_limit - self.hysteresis(parts)
                && !four_rotors_hold(&parts.pid.mixer.airframe, &parts.detector.health, i)
            {
                self.lost = Some(i);
            }
        }
        if self.lost.is_some() {
            parts.ftc.engage(parts.ftc.thrust_estimate);
        }
    }

    /// Not told, after any declaration: the best mode the estimate of every rotor leaves. A rotor
    /// whose estimate leaves four-rotor hover infeasible is flown without (the first: the
    /// three-rotor law; one opposite it: the two-rotor law, if the pair left carries half the
    /// weight each); two adjacent ones, or a pair too weak, leave no steady state: the emergency
    /// landing. Partly effective rotors are flown on their estimate in every law.
    fn rejudge(&mut self, parts: &mut Parts, health: &[f64; 4]) {
        if parts.detector.detected.is_none() || self.emergency {
            return;
        }
        let p = &parts.pid.mixer.airframe;
        // The hysteresis is for the first declared rotor flown on four rotors only.
        let first = parts.detector.detected;
        let hysteresis = if self.lost.is_none() { self.hysteresis(parts) } else { 0.0 };
        let limit = self.four_rotor_limit;
        let weak = |i: usize| health[i] < limit - if Some(i) == first { hysteresis } else { 0.0 };
        match (self.lost, self.second_lost) {
            (None, _) => {
                let worst = (0..4).min_by(|&a, &b| health[a].total_cmp(&health[b])).unwrap_or(0);
                if weak(worst) && !four_rotors_hold(p, health, worst) {
                    self.lost = Some(worst);
                    parts.ftc.engage(parts.ftc.thrust_estimate);
                }
            }
            (Some(a), None) => {
                // A weakened neighbour too weak for any relaxed hover (the law's equilibrium
                // search on the estimate, ftc::ThreeRotorControl::weakened_equilibrium) for
                // EMERGENCY_CONFIRM: the emergency landing, on the steady state that lifts most.
                if parts.ftc.equilibrium_margin < -EMERGENCY_MARGIN {
                    let since = *self.infeasible_since.get_or_insert(self.clock);
                    if self.clock - since >= EMERGENCY_CONFIRM {
                        self.emergency = true;
                        return;
                    }
                } else {
                    self.infeasible_since = None;
                }
                let o = (a + 2) % 4;
                if let Some(k) = (0..4).find(|&k| k != a && k != o && weak(k)) {
                    // Two adjacent rotors below the four-rotor limit: the weaker is flown
                    // without, the other as a weakened neighbour (the three-rotor law on its
                    // estimate); both practically lost leave no steady state.
                    if health[k].max(health[a]) < self.loss_threshold {
                        self.emergency = true;
                    } else if health[k] < health[a] {
                        self.lost = Some(k);
                        parts.ftc.engage(parts.ftc.thrust_estimate);
                    }
                } else if weak(o) {
                    let half = 0.5 * p.mass * p.gravity;
                    if (0..4).filter(|&k| k != a && k != o).all(|k| health[k] * p.max_rotor_thrust >= half) {
                        self.second_lost = Some(o);
                    } else {
                        self.emergency = true;
                    }
                }
            }
            (Some(a), Some(o)) => {
                if (0..4).any(|k| k != a && k != o && weak(k)) {
                    self.emergency = true;
                }
            }
        }
    }

    /// Not told: once a declared rotor has been flown on four rotors past its DECISION_WINDOW,
    /// its estimate must fall LOSS_HYSTERESIS below the four-rotor limit to leave four-rotor
    /// flight (a partial loss near the limit, 50 % on the default airframe, is not switched to
    /// three rotors by the estimate's drift when a gyro axis fails after it).
    fn hysteresis(&self, parts: &Parts) -> f64 {
        if parts.detector.detected.is_some() && self.clock - parts.detector.detection_time > DECISION_WINDOW {
            LOSS_HYSTERESIS
        } else {
            0.0
        }
    }

    /// Four rotors: the cascaded PID (with INDI's increment, `inner_loop = 2`), a weakened
    /// rotor's command compensated, and (not told, before a decision) the reflex.
    fn four_rotors(&mut self, parts: &mut Parts, m: &Measurement, r: &Reference, dt: f64, f: &Flight) -> Diagnostics {
        let p = parts.pid.mixer.airframe.clone();
        let mut d = parts.pid.update(m, r, dt);
        if let Some(indi) = &parts.indi {
            // The PID's rate loops ask for J ν; INDI makes ν with the increment.
            let j = p.inertia;
            let nu: [f64; 3] = std::array::from_fn(|k| d.torque[k] / j[k]);
            d.torque = indi.torque(nu, j);
            let (cmd, saturated) = parts.pid.mixer.mix(d.thrust, d.torque);
            d.motor_cmd = cmd;
            d.saturated = saturated;
        }
        // A partly effective rotor (above loss_threshold): ask it for
        // the thrust the PID wants from a healthy one.
        let mut thrust = [0.0; 4];
        for i in 0..4 {
            let h = f.health[i].max(self.loss_threshold).max(1e-3);
            let wanted = p.thrust_curve(d.motor_cmd[i]);
            if h < 1.0 {
                d.motor_cmd[i] = p.command_for_thrust(wanted / h);
            }
            thrust[i] = p.thrust_curve(d.motor_cmd[i]);
        }
        // Not told, before a fault is declared: a rotor the residual
        // already sees losing thrust gets its opposite rotor capped at
        // the thrust it still makes, so the pitch/roll rate the loss
        // builds up while the detector confirms stays small (the
        // opposite rotor's torque is one-sided after a loss).
        if !self.told && ((parts.detector.detected.is_none() && !f.reflex_over) || f.deciding) {
            let est = parts.detector.health;
            if est.iter().any(|&h| h < self.reflex_threshold) {
                // ... and the yaw loop, which would speed up the
                // failing rotor's opposite (same spin), is dropped.
                let (cmd, saturated) = parts.pid.mixer.mix(d.thrust, [d.torque[0], d.torque[1], 0.0]);
                d.motor_cmd = cmd;
                d.saturated = saturated;
                for i in 0..4 {
                    thrust[i] = p.thrust_curve(cmd[i]);
                }
            }
            for i in 0..4 {
                if est[i] < self.reflex_threshold {
                    let o = (i + 2) % 4;
                    let cap = (1.0 - self.reflex_gain * (1.0 - est[i])).max(0.0) * thrust[i];
                    let mut deficit = thrust[i] * (1.0 - est[i].clamp(0.0, 1.0));
                    if thrust[o] > cap {
                        deficit += thrust[o] - cap;
                        thrust[o] = cap;
                        d.motor_cmd[o] = p.command_for_thrust(cap);
                    }
                    // Rotors small for the airframe: the lift the loss takes is put on the
                    // neighbours at once (reflex_collective).
                    if self.reflex_collective > 0.0 && parts.ftc.small_rotors() {
                        for n in [(i + 1) % 4, (i + 3) % 4] {
                            thrust[n] = (thrust[n] + 0.5 * self.reflex_collective * deficit).min(p.max_rotor_thrust);
                            d.motor_cmd[n] = p.command_for_thrust(thrust[n]);
                        }
                    }
                }
            }
        }
        // A rotor flown on its estimate: the torque reported (to the gyro FDI, whose attitude
        // filter takes it as the known input) is the one the rotors make on the estimate, not
        // the one asked for (a compensated rotor at its limit makes less; the FDI then read the
        // motion that did not come as a failed gyro axis).
        if f.health.iter().any(|&h| h < 1.0) {
            let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
            let made: [f64; 4] = std::array::from_fn(|i| thrust[i] * f.health[i].clamp(0.0, 1.0));
            d.torque = std::array::from_fn(|k| (0..4).map(|i| b[k + 1][i] * made[i]).sum());
        }
        // The rotor model the detector compares with: healthy rotors.
        parts.ftc.advance_rotor_model(&thrust, &[1.0; 4], dt);
        if dt > 0.0 {
            parts.detector.command(&thrust, dt);
        }
        self.last_ft = FtOutput::default();
        d
    }

    /// Two opposite rotors lost (told): the two-rotor law ([`crate::ftc::ThreeRotorControl::update_two`]).
    fn two_rotors(
        &mut self,
        parts: &mut Parts,
        lost: [usize; 2],
        m: &Measurement,
        r: &Reference,
        dt: f64,
        health: &[f64; 4],
    ) -> Diagnostics {
        let out = parts.ftc.update_two(lost, m, r.position, dt);
        self.fly_without(parts, &lost, out, dt, health)
    }

    /// Three rotors: the reduced-attitude law flies without `lost`.
    fn three_rotors(
        &mut self,
        parts: &mut Parts,
        lost: usize,
        m: &Measurement,
        r: &Reference,
        dt: f64,
        health: &[f64; 4],
    ) -> Diagnostics {
        let t_max = parts.ftc.airframe.max_rotor_thrust;
        parts.ftc.rotor_limit = std::array::from_fn(|i| health[i].max(self.loss_threshold).min(1.0) * t_max);
        let t_w = self.weakened_rotor_thrust(parts, lost, m.gyro_failed, dt);
        // Counted on by the law (its allocation and equilibrium) only from DECISION_WINDOW after
        // the three-rotor law engaged: until then a complete loss may still read partial, so the
        // rotor is asked for t_w on top of the three-rotor law's allocation (a complete loss then
        // leaves the law as it was without it).
        let since = *self.weak_since.get_or_insert(self.clock);
        let counted = self.clock - since >= DECISION_WINDOW;
        parts.ftc.lost_rotor_thrust = if counted { t_w } else { 0.0 };
        let mut out = parts.ftc.update(lost, m, r.position, dt, parts.indi.as_ref());
        if !counted && out.thrust_cmd[lost] <= 0.0 {
            out.thrust_cmd[lost] = t_w;
        }
        self.weak_thrust = t_w;
        self.fly_without(parts, &[lost], out, dt, health)
    }

    /// Not told: the thrust (N) asked of the rotor the spinning law flies without when it is only
    /// weakened (its estimate at least loss_threshold, below the four-rotor limit): WEAK_SHARE of
    /// what the estimate says it makes, so the law flies a four-rotor relaxed hover (the
    /// feasibility oracle's best steady state there, Mueller & D'Andrea IJRR 2016) instead of a
    /// three-rotor one (with a second rotor weakened too, in the weakened-neighbour
    /// equilibrium). Not in the emergency landing. The rotor is given up for good (flown
    /// without, `lost_rotor`) once its estimate has stayed below loss_threshold for WEAK_CONFIRM
    /// (a complete loss); until then it is asked for WEAK_SHARE of loss_threshold at least (the
    /// estimate dips for a few samples when the law switches), at once below WEAK_FLOOR of it. While a gyro axis is declared
    /// failed the estimate rests on a failed sensor and does not give the rotor up: not through
    /// WEAK_CONFIRM, and not through WEAK_FLOOR once DECISION_WINDOW has passed since the spinning
    /// law engaged (a complete loss reads below the floor within it, as without a gyro failure).
    /// The residual is INDI's (Smeur, Chu & de Croon, J. Guidance 2016: the measured angular
    /// acceleration against the modelled torque, through the Euler equations), and with a roll or
    /// pitch axis failed none of its parts is free of the failed rate in the spin: the other torque
    /// axis carries it through the gyroscopic term, `(ω × (J ω + h_r e_z))_y = −p ((J_z − J_x) r +
    /// h_r)` (the coupling of Sun et al., T-RO 2021, large at 9-12 rad/s: a roll gyro stuck at
    /// -0.22 rad/s against a true -0.8 read a rotor at 0.42 as 0.17), and the thrust residual
    /// alone (all that is left for the pair on the failed axis) takes the transient's unmodelled
    /// force (0.3 N at a 0.75 rad tilt: 0.42 read 0.1-0.35, 0.15 at the lowest). Measured on the
    /// DEV gyro sample of tests/double_faults.rs, 40 -> 41/42.
    fn weakened_rotor_thrust(&mut self, parts: &Parts, lost: usize, gyro_failed: [bool; 3], dt: f64) -> f64 {
        let det = &parts.detector;
        // The detector's estimate itself (also inside DECISION_WINDOW, where the flight's health is
        // not yet it); while it reads 1 (the detector starting its estimate again, as when a gyro
        // axis fails) the last one is held.
        let h = if det.health[lost] < 1.0 { det.health[lost] } else { self.weak_estimate };
        if self.told || self.emergency || self.weak_given_up || det.detected != Some(lost) || h >= 1.0 {
            return 0.0;
        }
        let gyro_failed = gyro_failed.iter().any(|&f| f);
        if h >= self.loss_threshold {
            self.weak_below_for = 0.0;
        } else if !gyro_failed {
            self.weak_below_for += dt;
        }
        let settled = self.weak_since.is_some_and(|t0| self.clock - t0 >= DECISION_WINDOW);
        let floor = h < WEAK_FLOOR * self.loss_threshold && !(settled && gyro_failed);
        if self.weak_below_for >= WEAK_CONFIRM || floor {
            self.weak_given_up = true;
            return 0.0;
        }
        self.weak_estimate = h.max(self.loss_threshold);
        WEAK_SHARE * self.weak_estimate * parts.ftc.airframe.max_rotor_thrust
    }

    /// The law's thrusts as motor commands, the `lost` rotors at 0, a partly effective rotor
    /// asked for the law's thrust divided by its effectiveness (`health`, above
    /// loss_threshold); the rotor model follows the thrusts made, the detector the thrusts
    /// commanded.
    fn fly_without(
        &mut self,
        parts: &mut Parts,
        lost: &[usize],
        out: FtOutput,
        dt: f64,
        health: &[f64; 4],
    ) -> Diagnostics {
        // A rotor flown without is off unless the law still asks it for a thrust (weakened:
        // FtLaw::weakened_rotor_thrust); then it is commanded as any partly effective rotor.
        let off = |i: usize| lost.contains(&i) && out.thrust_cmd[i] <= 0.0;
        // The rotor model (INDI's and the coupling estimate's torque) counts on it only once the
        // law does (ThreeRotorControl::lost_rotor_thrust).
        let mut model_health = [1.0; 4];
        for i in 0..4 {
            if off(i) || lost.contains(&i) && parts.ftc.lost_rotor_thrust <= 0.0 {
                model_health[i] = 0.0;
            }
        }
        let p = parts.pid.mixer.airframe.clone();
        let commanded: [f64; 4] = std::array::from_fn(|i| {
            // A weakened rotor still flown: divided by the detector's estimate.
            let e = if lost.contains(&i) { self.weak_estimate } else { health[i] };
            let h = e.max(self.loss_threshold).max(1e-3);
            if off(i) || h >= 1.0 { out.thrust_cmd[i] } else { (out.thrust_cmd[i] / h).min(p.max_rotor_thrust) }
        });
        parts.ftc.advance_rotor_model(&out.thrust_cmd, &model_health, dt);
        if dt > 0.0 {
            parts.detector.command(&commanded, dt);
        }
        let motor_cmd = std::array::from_fn(|i| if off(i) { 0.0 } else { p.command_for_thrust(commanded[i]) });
        let d = Diagnostics {
            motor_cmd,
            thrust: out.total_thrust,
            torque: out.torque,
            attitude_ref: out.tilt_ref,
            rate_ref: [0.0; 3],
            saturated: out.saturated,
        };
        self.last_ft = out;
        d
    }
}

#[cfg(test)]
mod tests {
    use super::four_rotors_hold;
    use airframe::PAPER_002;

    /// Hand-worked on paper 002's airframe: m g / 2 = 1.776 * 9.81 / 2 = 8.7113 N, T_max 9.5 N,
    /// k = 0.016 m, D_z = 0.014 N m s/rad; A and B the weaker rotor's limit of pairs 1-3 and 2-4.
    #[test]
    fn the_four_rotor_hold_is_level_hover_with_a_bounded_spin() {
        let p = PAPER_002;
        // A = 3.99, B = 5.2725, A + B >= 8.7113; x = clamp(4.3556, 3.4388, 3.99) = 3.99:
        // spin 2 k |2x - m g/2| / D_z = 0.032 * 0.7313 / 0.014 = 1.67 rad/s.
        assert!(four_rotors_hold(&p, &[0.42, 0.555, 1.0, 1.0], 0));
        // A = 2.85, B = 6.65: x = 2.85, spin 0.032 * 3.0113 / 0.014 = 6.88 rad/s <= 8.
        assert!(four_rotors_hold(&p, &[0.3, 0.7, 1.0, 1.0], 0));
        // A = 1.9, B = 8.075: x = 1.9, spin 0.032 * 4.9113 / 0.014 = 11.23 rad/s > 8.
        assert!(!four_rotors_hold(&p, &[0.2, 0.85, 1.0, 1.0], 0));
        // A = 3.61, B = 4.75: A + B = 8.36 < 8.7113, no level hover.
        assert!(!four_rotors_hold(&p, &[0.38, 0.5, 1.0, 1.0], 0));
        // No weakened neighbour (a single partial loss; the opposite rotor weakened is not one).
        assert!(!four_rotors_hold(&p, &[0.42, 1.0, 1.0, 1.0], 0));
        assert!(!four_rotors_hold(&p, &[0.42, 1.0, 0.8, 1.0], 0));
        // A pair whose estimates are not numbers (A is NaN; f64::min drops one NaN, not two),
        // with a weakened neighbour: holds nothing, and does not panic.
        assert!(!four_rotors_hold(&p, &[f64::NAN, 0.555, f64::NAN, 1.0], 0));
    }
}
