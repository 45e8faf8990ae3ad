//! Plant + controller closed loop at model level (no C ABI), connected by
//! name as a master connects the FMUs, with the metrics of the rotor-loss
//! study.
#![allow(dead_code)]

use QuadFaultTolerant::QuadFaultTolerant;
use QuadPID::QuadPid;
use QuadrotorPlant::QuadrotorPlant;
use fmi2_cs::Model;
use fmi2_testkit::Harness;

pub const SIGNALS: [&str; 5] = ["position_measured", "velocity_measured", "attitude_measured", "gyro", "accelerometer"];

/// Sensor noise of the "noise on" runs: 1 cm position, 2 cm/s velocity,
/// 0.3 deg attitude, 0.01 rad/s gyro (0.6 deg/s, a MEMS gyro at 100 Hz),
/// 0.05 m/s2 accelerometer.
pub const NOISE: [(&str, f64); 5] = [
    ("position_noise_std", 0.01),
    ("velocity_noise_std", 0.02),
    ("attitude_noise_std", 0.005),
    ("gyro_noise_std", 0.01),
    ("accelerometer_noise_std", 0.05),
];

pub trait Controller: Model {
    /// Whether the table has the rotor_health input.
    const TOLD_INPUT: bool;
}
impl Controller for QuadFaultTolerant {
    const TOLD_INPUT: bool = true;
}
impl Controller for QuadPid {
    const TOLD_INPUT: bool = false;
}

pub struct Loop<C: Controller> {
    pub plant: Harness<QuadrotorPlant>,
    pub ctrl: Harness<C>,
}

impl<C: Controller> Loop<C> {
    pub fn new(plant_params: &[(&str, f64)], ctrl_params: &[(&str, f64)]) -> Self {
        let mut plant = Harness::<QuadrotorPlant>::new();
        plant.set_all(plant_params);
        let mut ctrl = Harness::<C>::new();
        ctrl.set_all(ctrl_params);
        plant.init(0.0);
        let mut l = Loop { plant, ctrl };
        l.connect_measurements();
        l.ctrl.init(0.0);
        l.connect_commands();
        l
    }

    fn connect_measurements(&mut self) {
        for s in SIGNALS {
            let v = self.plant.get_array::<3>(s);
            self.ctrl.set_array(s, &v);
        }
        if C::TOLD_INPUT {
            let v = self.plant.get_array::<4>("rotor_health");
            self.ctrl.set_array("rotor_health", &v);
        }
    }

    fn connect_commands(&mut self) {
        let u = self.ctrl.get_array::<4>("motor_cmd");
        self.plant.set_array("motor_cmd", &u);
    }

    /// The exchange of tests/python/cosim.py (fmpy): at t the controller
    /// gets the plant's outputs and the plant the controller's outputs of
    /// the last step, then both step. (One communication step more delay
    /// than a Gauss–Seidel loop: what a master like fmpy's gives.)
    pub fn step(&mut self, h: f64) {
        self.connect_measurements();
        self.connect_commands();
        self.ctrl.step(h);
        self.plant.step(h);
    }

    /// Gauss-Seidel: the controller sees the plant's outputs at t and steps; the plant then gets
    /// the controller's fresh command and steps.
    pub fn step_gauss_seidel(&mut self, h: f64) {
        self.connect_measurements();
        self.ctrl.step(h);
        self.connect_commands();
        self.plant.step(h);
    }
}

/// A rotor-loss scenario: hover (or forward flight) at 10 m, `rotor` loses
/// all but `effectiveness` at `fault_time`.
#[derive(Clone, Copy, Debug)]
pub struct Scenario {
    pub rotor: u8,
    pub fault_time: f64,
    pub effectiveness: f64,
    /// Forward speed at the fault (m/s, along x; 0 = hover).
    pub speed: f64,
    pub told: bool,
    pub noise: bool,
    pub max_rotor_thrust: f64,
    pub duration_after: f64,
    pub h: f64,
    /// Exchange order: false = the Jacobi order of fmpy.ssp / libcosim (`Loop::step`), true =
    /// Gauss-Seidel (the controller steps first, the plant gets its fresh command).
    pub gauss_seidel: bool,
}

impl Scenario {
    pub fn hover_loss(rotor: u8, told: bool) -> Self {
        Scenario {
            rotor,
            fault_time: 5.0,
            effectiveness: 0.0,
            speed: 0.0,
            told,
            noise: false,
            max_rotor_thrust: 9.5,
            duration_after: 10.0,
            h: 0.005,
            gauss_seidel: false,
        }
    }
}

#[derive(Clone, Copy, Debug, Default)]
pub struct Outcome {
    pub crashed: bool,
    pub touched_down: bool,
    pub max_altitude_loss: f64,
    pub max_altitude_deviation: f64,
    /// Horizontal distance from the reference 5 s after the fault (m).
    pub position_error_5s: f64,
    /// Largest horizontal distance from the reference in the last half of the run after the fault.
    pub late_position_error: f64,
    pub yaw_rate: f64,
    pub detection_delay: Option<f64>,
    pub detected_rotor: u8,
    pub lost_rotor: u8,
}

impl Outcome {
    pub fn survived(&self) -> bool {
        !self.crashed && !self.touched_down && self.max_altitude_deviation < 1.0
    }
}

pub const ALTITUDE: f64 = 10.0;

/// Reference at time t: hover at (0, 0, 10), or flight along x at `speed`
/// (reference moving, vehicle started at speed) until the fault, then hold
/// the point the reference had reached at the fault.
pub fn reference(s: &Scenario, t: f64) -> [f64; 3] {
    let x = s.speed * t.min(s.fault_time);
    [x, 0.0, ALTITUDE]
}

pub fn run<C: Controller>(s: &Scenario, extra_ctrl: &[(&str, f64)]) -> Outcome {
    run_with::<C>(s, &[], extra_ctrl)
}

/// [`run`] with the plant's parameters changed by `extra_plant` (model error: the controller
/// keeps its defaults).
pub fn run_with<C: Controller>(s: &Scenario, extra_plant: &[(&str, f64)], extra_ctrl: &[(&str, f64)]) -> Outcome {
    let mut plant: Vec<(&str, f64)> = vec![
        ("initial_position[3]", ALTITUDE),
        ("initial_velocity[1]", s.speed),
        ("fault_rotor", f64::from(s.rotor)),
        ("fault_time", s.fault_time),
        ("fault_effectiveness", s.effectiveness),
        ("max_rotor_thrust", s.max_rotor_thrust),
    ];
    if s.noise {
        plant.extend_from_slice(&NOISE);
        plant.push(("noise_seed", 7.0));
    }
    plant.extend_from_slice(extra_plant);
    let mut ctrl: Vec<(&str, f64)> = vec![("position_ref[3]", ALTITUDE), ("max_rotor_thrust", s.max_rotor_thrust)];
    if C::TOLD_INPUT {
        ctrl.push(("fault_information", if s.told { 1.0 } else { 0.0 }));
    }
    ctrl.extend_from_slice(extra_ctrl);
    let mut l = Loop::<C>::new(&plant, &ctrl);
    let mut o = Outcome::default();
    let end = s.fault_time + s.duration_after;
    let mut z_ref_at_fault = ALTITUDE;
    let mut spin_sum = 0.0;
    let mut spin_n = 0usize;
    while l.plant.time() < end - 1e-9 {
        let t = l.plant.time();
        let r = reference(s, t);
        l.ctrl.set("position_ref[1]", r[0]).set("position_ref[2]", r[1]).set("position_ref[3]", r[2]);
        if s.gauss_seidel {
            l.step_gauss_seidel(s.h);
        } else {
            l.step(s.h);
        }
        let t = l.plant.time();
        let p = l.plant.get_array::<3>("position");
        if l.plant.get("crashed") != 0.0 {
            o.crashed = true;
        }
        if p[2] <= 0.0 {
            o.touched_down = true;
        }
        if t >= s.fault_time {
            z_ref_at_fault = r[2];
            o.max_altitude_loss = o.max_altitude_loss.max(z_ref_at_fault - p[2]);
            o.max_altitude_deviation = o.max_altitude_deviation.max((p[2] - z_ref_at_fault).abs());
            let e = ((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2)).sqrt();
            if (t - (s.fault_time + 5.0)).abs() < 0.5 * s.h {
                o.position_error_5s = e;
            }
            if t >= s.fault_time + 0.5 * s.duration_after {
                o.late_position_error = o.late_position_error.max(e);
                spin_sum += l.plant.get("body_rate[3]");
                spin_n += 1;
            }
            if C::TOLD_INPUT && o.detection_delay.is_none() && l.ctrl.get("detected_rotor") > 0.0 {
                o.detection_delay = Some(l.ctrl.get("detection_time") - s.fault_time);
                o.detected_rotor = l.ctrl.get("detected_rotor") as u8;
            }
        }
        if o.crashed || o.touched_down {
            break;
        }
    }
    let _ = z_ref_at_fault;
    if C::TOLD_INPUT {
        o.lost_rotor = l.ctrl.get("lost_rotor") as u8;
    }
    o.yaw_rate = if spin_n > 0 { spin_sum / spin_n as f64 } else { 0.0 };
    o
}
