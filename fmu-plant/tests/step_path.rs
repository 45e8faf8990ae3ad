//! The plant's own step path through the FMI layer: outputs valid right after
//! initialization, presets. (No allocation per step, with faults, noise and events
//! active: `packaging/tests/every_fmu.rs`, for every FMU.) The layer's generic behaviour (call sequence,
//! atomic sets, codec, reset) is tested in `crates/fmi2-cs/tests/layer.rs`.

use QuadrotorPlant::QuadrotorPlant as Plant;
use fmi2_cs::Fmi2Status;
use fmi2_testkit::Harness;

#[test]
fn outputs_are_valid_right_after_initialization() {
    let mut h = Harness::<Plant>::new();
    h.set_array("initial_position", &[1.0, 2.0, 3.0]).set("initial_attitude[3]", 0.5);
    h.init(0.0);
    assert_eq!(h.get_array::<3>("position"), [1.0, 2.0, 3.0]);
    assert_eq!(h.get_array::<3>("position_measured"), [1.0, 2.0, 3.0]);
    // measured 0 (the yaw through the quaternion and back, exact); bound 1e-15, 9 ulps of 0.5.
    assert!((h.get("attitude[3]") - 0.5).abs() < 1e-15);
    assert_eq!(h.get_array::<4>("rotor_thrust"), [1.776 * 9.81 / 4.0; 4]);
}

#[test]
fn an_unknown_airframe_preset_is_refused_and_changes_nothing() {
    let mut h = Harness::<Plant>::new();
    h.set("mass", 2.5);
    // airframe's declared range is [1, 3], so 4 never reaches on_set; the
    // preset mechanism itself is tested in fmi2-cs. Here: presets fill only
    // what the user did not set.
    assert_eq!(h.try_set("airframe", 4.0), Fmi2Status::Error);
    h.set("airframe", 2.0);
    assert_eq!(h.get("mass"), 2.5, "explicit mass wins");
    assert_eq!(h.get("inertia[3]"), 0.02, "paper 001 inertia filled in");
}

#[test]
fn a_scheduled_rotor_fault_inside_a_long_step_scales_the_masters_effectiveness_once() {
    // One 10 ms communication step of ten 1 ms sub-steps, the fault from 5 ms on. The inputs
    // are read once per communication step and the fault applied per sub-step on the master's
    // value: the last sub-step flies 0.5 x 0.8 = 0.4 (exact), not 0.8 x 0.5^5.
    let mut h = Harness::<Plant>::new();
    h.set_array("motor_cmd", &[0.46; 4]).set_array("rotor_effectiveness", &[1.0, 0.8, 1.0, 1.0]);
    h.set("fault_rotor", 2.0).set("fault_time", 0.005).set("fault_effectiveness", 0.5);
    h.init(0.0);
    h.step(0.01);
    assert_eq!(h.get_array::<4>("rotor_health"), [1.0, 0.4, 1.0, 1.0]);
    assert!(h.last_log_containing("scheduled fault").contains("rotor 2"));
}
