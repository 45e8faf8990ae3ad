//! Plant + PID closed loop at model level (no C ABI), connected by name the
//! way a master connects the FMUs. Metrics are printed (`--nocapture`).

use QuadPID::QuadPid;
use QuadPID::pid::Gains;
use QuadrotorPlant::QuadrotorPlant;
use fmi2_testkit::Harness;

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

/// Paper 000 Table 1 preset: the tests that encode its behaviour set it.
const TABLE_1: (&str, f64) = ("gain_preset", 2.0);

#[test]
fn hover_holds_and_a_1_m_x_step_settles() {
    let h = 0.01;
    let mut l = Loop::new(&[], &[TABLE_1]);
    let mut hover_err: f64 = 0.0;
    while l.plant.time() < 5.0 - 1e-9 {
        l.step(h);
        let p = l.plant.get_array::<3>("position");
        hover_err = hover_err.max(p[0].abs()).max(p[1].abs()).max((p[2] - 1.0).abs());
    }
    println!("hover 5 s: max position error {hover_err:.3e} m");
    // measured 0 (exact: hover thrust at the reference); bound 1e-15, a few ulps of 1 m.
    assert!(hover_err < 1e-15, "{hover_err}");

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
    let mut l = Loop::new(&[], &[TABLE_1]);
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

/// Step response metrics of one axis, from hover at [0, 0, 1] with the
/// reference stepped by 1 m at t = 0 (axis 0 = x, 2 = altitude).
#[derive(Debug)]
struct StepMetrics {
    overshoot_percent: f64,
    /// Last time outside ±5 cm of the target: from then on it stays inside.
    time_into_5cm: f64,
    peak_tilt_deg: f64,
    error_at_8s: f64,
    error_at_15s: f64,
    /// Largest deviation of the other two position axes.
    cross_deviation: f64,
}

fn step_metrics(pid_params: &[(&str, f64)], axis: usize) -> StepMetrics {
    let h = 0.01;
    let mut l = Loop::new(&[], pid_params);
    let start = l.plant.get_array::<3>("position");
    l.pid.set(&format!("position_ref[{}]", axis + 1), start[axis] + 1.0);
    let mut m = StepMetrics {
        overshoot_percent: 0.0,
        time_into_5cm: 0.0,
        peak_tilt_deg: 0.0,
        error_at_8s: f64::NAN,
        error_at_15s: f64::NAN,
        cross_deviation: 0.0,
    };
    let mut peak = f64::NEG_INFINITY;
    while l.plant.time() < 15.0 - 1e-9 {
        l.step(h);
        let t = l.plant.time();
        let p = l.plant.get_array::<3>("position");
        let a = l.plant.get_array::<3>("attitude");
        let y = p[axis] - start[axis];
        peak = peak.max(y);
        if (y - 1.0).abs() > 0.05 {
            m.time_into_5cm = t;
        }
        m.peak_tilt_deg = m.peak_tilt_deg.max(a[0].abs().to_degrees()).max(a[1].abs().to_degrees());
        if (t - 8.0).abs() < 0.5 * h {
            m.error_at_8s = (y - 1.0).abs();
        }
        for k in (0..3).filter(|&k| k != axis) {
            m.cross_deviation = m.cross_deviation.max((p[k] - start[k]).abs());
        }
    }
    m.error_at_15s = (l.plant.get_array::<3>("position")[axis] - start[axis] - 1.0).abs();
    m.overshoot_percent = (peak - 1.0).max(0.0) * 100.0;
    assert!(l.plant.get("crashed") == 0.0);
    m
}

/// Yaw step of 0.5 rad from hover: (time into ±0.02 rad, overshoot %).
fn yaw_step_metrics(pid_params: &[(&str, f64)]) -> (f64, f64) {
    let mut l = Loop::new(&[], pid_params);
    l.pid.set("yaw_ref", 0.5);
    let (mut t_in, mut peak) = (0.0, 0.0f64);
    while l.plant.time() < 8.0 - 1e-9 {
        l.step(0.01);
        let yaw = l.plant.get("attitude[3]");
        peak = peak.max(yaw);
        if (yaw - 0.5).abs() > 0.02 {
            t_in = l.plant.time();
        }
    }
    (t_in, (peak - 0.5).max(0.0) / 0.5 * 100.0)
}

/// The tuned preset's step specification. Measured (0.01 s communication
/// step, 5 ms sample period): altitude 0.6 % overshoot, inside 5 cm after
/// 1.6 s, error 1e-7 m at 8 s; x 0.6 %, 2.3 s, 19° peak tilt, 3e-4 m at 8 s,
/// 6e-6 m at 15 s. The assertions are the specification itself: the margins
/// are overshoot 10 % vs 0.6 %, 4 s vs 1.6/2.3 s, 25° vs 19°, 5 mm vs 0.3 mm,
/// 2 mm vs 0.006 mm.
fn assert_step_spec(what: &str, m: &StepMetrics) {
    println!("tuned {what}: {m:?}");
    assert!(m.overshoot_percent <= 10.0, "{what}: {m:?}");
    assert!(m.time_into_5cm <= 4.0, "{what}: {m:?}");
    assert!(m.peak_tilt_deg <= 25.0, "{what}: {m:?}");
    // No slow integrator tail.
    assert!(m.error_at_8s < 5e-3 && m.error_at_15s < 2e-3, "{what}: {m:?}");
    assert!(m.cross_deviation < 0.05, "{what}: {m:?}");
}

#[test]
fn tuned_default_altitude_step_meets_the_spec() {
    assert_step_spec("1 m altitude step", &step_metrics(&[], 2));
}

#[test]
fn tuned_default_x_step_meets_the_spec() {
    assert_step_spec("1 m x step", &step_metrics(&[], 0));
}

#[test]
fn tuned_default_yaw_step_meets_the_spec() {
    // Measured: inside ±0.02 rad after 0.95 s (spec 3 s).
    let (t_in, overshoot) = yaw_step_metrics(&[]);
    println!("tuned 0.5 rad yaw step: inside 0.02 rad after {t_in:.2} s, overshoot {overshoot:.1} %");
    assert!(t_in <= 3.0, "{t_in}");
}

/// The README's table: `cargo test --release -p fmu-controller --test
/// closed_loop -- --nocapture step_metrics_of_both_presets`.
#[test]
fn step_metrics_of_both_presets() {
    // The table docs/controllers.md shows: printed here, and the docs must show it as printed.
    let mut table = String::from(
        "| preset | step | overshoot | inside ±5 cm after | peak tilt | error at 8 s | error at 15 s |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for (preset, code) in [("tuned (1)", 1.0), ("Table 1 (2)", 2.0)] {
        for (label, axis) in [("1 m altitude", 2), ("1 m x", 0)] {
            let m = step_metrics(&[("gain_preset", code)], axis);
            table += &format!(
                "| {preset} | {label} | {:.1} % | {:.2} s | {:.1}° | {:.1e} m | {:.1e} m |\n",
                m.overshoot_percent, m.time_into_5cm, m.peak_tilt_deg, m.error_at_8s, m.error_at_15s
            );
        }
        let (t_in, overshoot) = yaw_step_metrics(&[("gain_preset", code)]);
        table += &format!("| {preset} | 0.5 rad yaw | {overshoot:.1} % | {t_in:.2} s (±0.02 rad) | | | |\n");
    }
    print!("{table}");
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/controllers.md")).unwrap();
    assert!(docs.contains(&table), "docs/controllers.md's QuadPID preset table is stale; paste:\n{table}");
    // Table 1 stays as weak as the paper's PID (ζ ≈ 0.31): the preset is
    // kept exactly, so its altitude step overshoots far beyond 10 %.
    assert!(step_metrics(&[TABLE_1], 2).overshoot_percent > 30.0);
}

/// Paper 000's scenario at 10 m: rotor 1 loses 50 % at t = 12 s.
/// Returns (peak altitude dip, altitude error and xy error 13 s after the
/// fault).
fn rotor_loss_metrics(pid_params: &[(&str, f64)]) -> (f64, f64, f64) {
    let plant =
        [("fault_rotor", 1.0), ("fault_time", 12.0), ("fault_effectiveness", 0.5), ("initial_position[3]", 10.0)];
    let mut pid = vec![("position_ref[3]", 10.0)];
    pid.extend_from_slice(pid_params);
    let mut l = Loop::new(&plant, &pid);
    let mut dip: f64 = 0.0;
    while l.plant.time() < 25.0 - 1e-9 {
        l.step(0.01);
        if l.plant.time() > 12.0 {
            dip = dip.max(10.0 - l.plant.get("position[3]"));
        }
    }
    assert!(l.plant.get("crashed") == 0.0);
    let p = l.plant.get_array::<3>("position");
    (dip, (p[2] - 10.0).abs(), p[0].hypot(p[1]))
}

#[test]
fn half_rotor_loss_at_10_m_both_presets() {
    let (dip, dz, dxy) = rotor_loss_metrics(&[]);
    println!("50 % rotor-1 loss, tuned: dip {dip:.3} m; 13 s later altitude error {dz:.4} m, xy error {dxy:.4} m");
    let (dip1, dz1, dxy1) = rotor_loss_metrics(&[TABLE_1]);
    println!("50 % rotor-1 loss, Table 1: dip {dip1:.3} m; 13 s later altitude error {dz1:.4} m, xy error {dxy1:.4} m");
    // Measured tuned: dip 0.16 m, then < 1 mm and ≈ 4 mm; Table 1: 1.2 m,
    // 0.30 m, 0.87 m. Margins: 0.3 m, 1 cm, 5 cm.
    assert!(dip < 0.3 && dz < 0.01 && dxy < 0.05, "{dip} {dz} {dxy}");
    assert!(dip1 > 1.0 && dz1 > 0.1, "Table 1 preset changed: {dip1} {dz1} {dxy1}");
}

/// Every gain row with its Table 1 value and its tuned value.
fn gain_rows() -> Vec<(&'static str, f64, f64)> {
    let (t, p) = (Gains::TUNED, Gains::PAPER_000_TABLE_1);
    vec![
        ("position_kp", t.xy_kp, p.xy_kp),
        ("position_ki", t.xy_ki, p.xy_ki),
        ("position_kd", t.xy_kd, p.xy_kd),
        ("position_i_velocity_weight", t.xy_i_velocity_weight, p.xy_i_velocity_weight),
        ("altitude_kp", t.z_kp, p.z_kp),
        ("altitude_ki", t.z_ki, p.z_ki),
        ("altitude_kd", t.z_kd, p.z_kd),
        ("altitude_i_velocity_weight", t.z_i_velocity_weight, p.z_i_velocity_weight),
        ("tilt_kp", t.tilt_kp, p.tilt_kp),
        ("tilt_ki", t.tilt_ki, p.tilt_ki),
        ("yaw_kp", t.yaw_kp, p.yaw_kp),
        ("rate_kp", t.rate_kp, p.rate_kp),
        ("yaw_rate_kp", t.yaw_rate_kp, p.yaw_rate_kp),
        ("max_tilt", t.max_tilt, p.max_tilt),
        ("max_tilt_rate", t.max_tilt_rate, p.max_tilt_rate),
        ("max_yaw_rate", t.max_yaw_rate, p.max_yaw_rate),
        ("max_vertical_accel", t.max_vertical_accel, p.max_vertical_accel),
        ("integral_limit", t.integral_limit, p.integral_limit),
    ]
}

#[test]
fn table_1_preset_gives_exactly_the_table_1_gains() {
    // Paper 000, Table 1: altitude Kp 1.5, Ki 1, Kd 1.8; roll/pitch Kp 10,
    // Ki 0.05, Kd 0 (no velocity weighting: a plain PID).
    let p = Gains::PAPER_000_TABLE_1;
    assert_eq!((p.z_kp, p.z_ki, p.z_kd, p.z_i_velocity_weight), (1.5, 1.0, 1.8, 0.0));
    assert_eq!((p.tilt_kp, p.tilt_ki), (10.0, 0.05));
    assert_eq!(p.xy_i_velocity_weight, 0.0);
    let mut pid = Harness::<QuadPid>::new();
    for (name, tuned, _) in gain_rows() {
        assert_eq!(pid.get(name), tuned, "default of {name}");
    }
    pid.set("gain_preset", 2.0);
    for (name, _, table_1) in gain_rows() {
        assert_eq!(pid.get(name), table_1, "{name} under gain_preset = 2");
    }
    pid.init(0.0).step(0.01);
    for (name, _, table_1) in gain_rows() {
        assert_eq!(pid.get(name), table_1, "{name} after initialization");
    }
    // Back to the tuned preset before initialization.
    let mut pid = Harness::<QuadPid>::new();
    pid.set("gain_preset", 2.0).set("gain_preset", 1.0);
    for (name, tuned, _) in gain_rows() {
        assert_eq!(pid.get(name), tuned, "{name} under gain_preset = 1");
    }
    assert_ne!(Harness::<QuadPid>::new().try_set("gain_preset", 3.0), fmi2_cs::Fmi2Status::Ok);
}

#[test]
fn the_gain_preset_description_states_what_each_preset_gives() {
    let description = QuadPID::PidVar::TABLE.iter().find(|v| v.name == "gain_preset").unwrap().description;
    for g in [Gains::TUNED, Gains::PAPER_000_TABLE_1] {
        for phrase in [
            format!("altitude Kp {}, Ki {}, Kd {}", g.z_kp, g.z_ki, g.z_kd),
            format!("position Kp {}, Ki {}, Kd {}", g.xy_kp, g.xy_ki, g.xy_kd),
            format!("roll/pitch Kp {}, Ki {}", g.tilt_kp, g.tilt_ki),
            format!("integral_limit {}", g.integral_limit),
        ] {
            assert!(description.contains(&phrase), "{phrase:?} missing from {description:?}");
        }
    }
    let t = Gains::TUNED;
    for w in [t.z_i_velocity_weight, t.xy_i_velocity_weight] {
        assert!(description.contains(&format!("velocity weight {w} s")), "{w}");
    }
}

#[test]
fn explicitly_set_gains_win_over_the_preset_in_both_orders() {
    let before = {
        let mut pid = Harness::<QuadPid>::new();
        pid.set("altitude_kp", 3.0).set("tilt_ki", 0.5).set("gain_preset", 2.0);
        pid
    };
    let after = {
        let mut pid = Harness::<QuadPid>::new();
        pid.set("gain_preset", 2.0).set("altitude_kp", 3.0).set("tilt_ki", 0.5);
        pid
    };
    for mut pid in [before, after] {
        pid.init(0.0);
        for (name, _, table_1) in gain_rows() {
            let expected = match name {
                "altitude_kp" => 3.0,
                "tilt_ki" => 0.5,
                _ => table_1,
            };
            assert_eq!(pid.get(name), expected, "{name}");
        }
    }
    // And the controller uses them: altitude_kp = 3 on a 1 m altitude error
    // with the Table 1 preset commands m (g + 3).
    let mut pid = Harness::<QuadPid>::new();
    pid.set("altitude_kp", 3.0).set("gain_preset", 2.0).set("position_ref[3]", 2.0).init(0.0);
    let expected = airframe::PAPER_002.mass * (airframe::PAPER_002.gravity + 3.0);
    // measured 0 (exact, 22.75 N); bound 1e-14, a few ulps.
    assert!((pid.get("thrust_cmd") - expected).abs() < 1e-14, "{}", pid.get("thrust_cmd"));
}

#[test]
fn a_step_needing_too_many_samples_is_refused_before_any_work() {
    let mut pid = Harness::<QuadPid>::new();
    pid.init(0.0).step(0.01);
    let (before, t) = (pid.model().clone(), pid.time());
    let status = pid.instance.do_step(pid.time(), 1e6);
    assert_ne!(status, fmi2_cs::Fmi2Status::Ok);
    // No sample ran (2e8 would have): the controller and its time are as before.
    assert_eq!(pid.model(), &before);
    assert_eq!(pid.time(), t);
    let log = pid.log().join("\n");
    assert!(log.contains("max_samples_per_step"), "{log}");

    // The limit is the parameter: 10 samples of 5 ms fit, 11 do not.
    let mut pid = Harness::<QuadPid>::new();
    pid.set("max_samples_per_step", 10.0).init(0.0).step(0.05);
    let status = pid.instance.do_step(pid.time(), 0.055);
    assert_ne!(status, fmi2_cs::Fmi2Status::Ok);
    assert!(pid.log().join("\n").contains("max_samples_per_step = 10"));
}

/// The layer skips the outputs' finiteness check after a step whose model says it wrote none:
/// the sampled law says so exactly for the steps between its sample instants (5 ms here).
#[test]
fn a_step_between_sample_instants_says_it_wrote_no_output() {
    use fmi2_cs::Model;
    let mut pid = Harness::<QuadPid>::new();
    pid.set("position_ref[3]", 2.0).init(0.0);
    let mut written = 0;
    for k in 0..50 {
        let t = pid.time();
        let before = (pid.get_array::<4>("motor_cmd"), pid.get("thrust_cmd"));
        pid.step(0.001);
        if pid.model().step_wrote_outputs(t) {
            written += 1;
            assert_eq!(k % 5, 0, "a sample instant at step {k}");
        } else {
            assert_eq!((pid.get_array::<4>("motor_cmd"), pid.get("thrust_cmd")), before, "step {k}");
        }
    }
    assert_eq!(written, 10);
}
