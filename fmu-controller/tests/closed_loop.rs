//! Plant + PID closed loop at model level (no C ABI), connected by name the
//! way a master connects the FMUs. Metrics are printed (`--nocapture`).

use QuadPID::QuadPid;
use QuadrotorPlant::QuadrotorPlant;
use fmi2_cs::testing::Harness;

const SIGNALS: [&str; 5] = ["position_measured", "velocity_measured", "attitude_measured", "gyro", "accelerometer"];

struct Loop {
    plant: Harness<QuadrotorPlant>,
    pid: Harness<QuadPid>,
}

impl Loop {
    fn new(plant_params: &[(&str, f64)], pid_params: &[(&str, f64)]) -> Self {
        let mut plant = Harness::<QuadrotorPlant>::new();
        plant.set_all(plant_params);
        let mut pid = Harness::<QuadPid>::new();
        pid.set_all(pid_params);
        plant.init(0.0);
        let mut l = Loop { plant, pid };
        l.connect_measurements();
        l.pid.init(0.0);
        l.connect_commands();
        l
    }

    fn connect_measurements(&mut self) {
        for s in SIGNALS {
            let v = self.plant.get_array::<3>(s);
            self.pid.set_array(s, &v);
        }
    }

    fn connect_commands(&mut self) {
        let u = self.pid.get_array::<4>("motor_cmd");
        self.plant.set_array("motor_cmd", &u);
    }

    /// Gauss–Seidel: controller sees the plant at t, plant then steps with
    /// the controller's new command.
    fn step(&mut self, h: f64) {
        self.connect_measurements();
        self.pid.step(h);
        self.connect_commands();
        self.plant.step(h);
    }
}

#[test]
fn hover_holds_and_a_1_m_x_step_settles() {
    let h = 0.01;
    let mut l = Loop::new(&[], &[]);
    let mut hover_err: f64 = 0.0;
    while l.plant.time() < 5.0 - 1e-9 {
        l.step(h);
        let p = l.plant.get_array::<3>("position");
        hover_err = hover_err.max(p[0].abs()).max(p[1].abs()).max((p[2] - 1.0).abs());
    }
    println!("hover 5 s: max position error {hover_err:.3e} m");
    assert!(hover_err < 1e-6, "{hover_err}");

    l.pid.set("position_ref[1]", 1.0);
    let (t_step, mut t10, mut t90, mut peak, mut max_tilt, mut max_dz) = (5.0, None, None, 0.0f64, 0.0f64, 0.0f64);
    let mut settled_at = t_step;
    while l.plant.time() < 15.0 - 1e-9 {
        l.step(h);
        let t = l.plant.time();
        let p = l.plant.get_array::<3>("position");
        let a = l.plant.get_array::<3>("attitude");
        if t10.is_none() && p[0] >= 0.1 {
            t10 = Some(t);
        }
        if t90.is_none() && p[0] >= 0.9 {
            t90 = Some(t);
        }
        if (p[0] - 1.0).abs() > 0.05 {
            settled_at = t;
        }
        peak = peak.max(p[0]);
        max_tilt = max_tilt.max(a[0].abs()).max(a[1].abs());
        max_dz = max_dz.max((p[2] - 1.0).abs());
    }
    let rise = t90.unwrap() - t10.unwrap();
    let overshoot = (peak - 1.0).max(0.0) * 100.0;
    let final_x = l.plant.get("position[1]");
    println!(
        "1 m x step: rise time (10-90 %) {rise:.3} s, overshoot {overshoot:.1} %, 5 % settling {:.2} s, max tilt {:.1} deg, max altitude deviation {max_dz:.4} m, x(15 s) = {final_x:.4}",
        settled_at - t_step,
        max_tilt.to_degrees()
    );
    assert!(rise < 2.5 && overshoot < 15.0 && settled_at - t_step < 6.0);
    // The slow integral mode (xy_ki = 0.05) leaves a ~2 % tail at 10 s.
    assert!((final_x - 1.0).abs() < 0.05 && max_dz < 0.05);
    assert!(l.plant.get("crashed") == 0.0);
}

#[test]
fn yaw_step_and_altitude_step_track() {
    let mut l = Loop::new(&[], &[]);
    l.pid.set("yaw_ref", 0.5).set("position_ref[3]", 2.0);
    // Table 1's altitude gains put a pole pair at −0.28 ± 0.85j (ζ ≈ 0.31,
    // the ~30 % overshoot paper 000 reports for PID): give it 15 s.
    while l.plant.time() < 15.0 - 1e-9 {
        l.step(0.01);
    }
    let yaw = l.plant.get("attitude[3]");
    let z = l.plant.get("position[3]");
    println!("after 15 s: yaw {yaw:.4} rad (ref 0.5), z {z:.4} m (ref 2)");
    assert!((yaw - 0.5).abs() < 0.02 && (z - 2.0).abs() < 0.03);
}
