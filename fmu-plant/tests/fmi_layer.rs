//! FMI behaviour of the shared layer, exercised on the plant through the
//! instance logic the C boundary calls (the fmpy and `fmi`-crate tests
//! cover the same ground through the real C ABI).

use QuadrotorPlant::QuadrotorPlant as Plant;
use fmi2_cs::Model;
use fmi2_cs::codec;
use fmi2_cs::ffi::{CountingAllocator, Fmi2Status};
use fmi2_cs::instance::{CallState, Func, Incoming};
use fmi2_cs::testing::Harness;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn hovering() -> Harness<Plant> {
    let mut h = Harness::<Plant>::new();
    h.set_array("motor_cmd", &[1.776 * 9.81 / 38.0; 4]);
    h
}

#[test]
fn do_step_set_real_and_get_real_do_not_allocate() {
    let mut h = hovering();
    h.set("gyro_noise_std", 0.01).set("fault_rotor", 2.0).set("fault_time", 0.5);
    h.set("fault_effectiveness", 0.5);
    h.init(0.0);
    h.step(0.01);
    let vr_cmd = h.vr("motor_cmd[1]");
    let vr_out: Vec<u32> = (0..4).map(|k| h.vr(&format!("rotor_thrust[{}]", k + 1))).collect();
    let mut out = [0.0; 4];
    let i = &mut h.instance;
    // Events (the scheduled fault) are logged at most once; switch logging
    // off as a master normally runs.
    i.log.set_all(false);
    let before = ALLOCATOR.allocations();
    let mut t = 0.01;
    for k in 0..1000 {
        let u = 0.45 + 1e-4 * (k % 10) as f64;
        assert_eq!(i.set(Func::SetReal, &[vr_cmd], |_| Incoming::Real(u)), Fmi2Status::Ok);
        assert_eq!(i.do_step(t, 0.01), Fmi2Status::Ok);
        assert_eq!(i.get(Func::GetReal, fmi2_cs::VarType::Real, &vr_out, &mut out, |x| x), Fmi2Status::Ok);
        t += 0.01;
    }
    let allocations = ALLOCATOR.allocations() - before;
    println!("allocations in 1000 x (setReal + doStep + getReal): {allocations}");
    assert_eq!(allocations, 0);
}

#[test]
fn call_sequence_is_checked() {
    let mut h = hovering();
    // doStep before initialization
    assert_eq!(h.instance.check_state(Func::DoStep), Err(Fmi2Status::Error));
    assert!(h.log().last().unwrap().contains("fmi2DoStep: not allowed in state Instantiated"));
    assert_eq!(h.instance.check_state(Func::ExitInitializationMode), Err(Fmi2Status::Error));
    h.init(0.0);
    assert_eq!(h.instance.core.state, CallState::StepComplete);
    assert_eq!(h.instance.check_state(Func::EnterInitializationMode), Err(Fmi2Status::Error));
    // A fixed parameter cannot change once running; an input can.
    assert_eq!(h.try_set("mass", 2.0), Fmi2Status::Error);
    assert!(h.log().last().unwrap().contains("mass"));
    assert_eq!(h.try_set("wind[1]", 2.0), Fmi2Status::Ok);
    assert_eq!(h.try_set("position[1]", 2.0), Fmi2Status::Error, "outputs are not settable");
    assert_eq!(h.instance.terminate(), Fmi2Status::Ok);
    assert_eq!(h.instance.check_state(Func::DoStep), Err(Fmi2Status::Error));
    assert_eq!(h.instance.check_state(Func::CancelStep), Err(Fmi2Status::Error));
}

#[test]
fn do_step_checks_the_communication_point_and_step_size() {
    let mut h = hovering();
    h.init(0.0);
    h.step(0.01);
    assert_eq!(h.instance.do_step(0.5, 0.01), Fmi2Status::Error);
    assert!(h.log().last().unwrap().contains("is not the expected 0.01"));
    assert_eq!(h.instance.do_step(0.01, 0.0), Fmi2Status::Error);
    assert_eq!(h.instance.do_step(0.01, -0.01), Fmi2Status::Error);
    assert_eq!(h.instance.do_step(0.01, f64::NAN), Fmi2Status::Error);
    // Refused steps change nothing; variable step sizes are fine.
    h.step(0.003).step(0.017).step(0.01);
    assert!((h.time() - 0.04).abs() < 1e-15);
}

#[test]
fn unknown_and_mistyped_value_references_are_errors_that_name_them() {
    let mut h = hovering();
    h.init(0.0);
    let i = &mut h.instance;
    let mut out = [0.0];
    assert_eq!(i.get(Func::GetReal, fmi2_cs::VarType::Real, &[99_999], &mut out, |x| x), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("unknown value reference 99999"));
    let crashed = h.vr("crashed");
    let i = &mut h.instance;
    assert_eq!(i.get(Func::GetReal, fmi2_cs::VarType::Real, &[crashed], &mut out, |x| x), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("crashed"));
}

#[test]
fn set_is_atomic() {
    let mut h = hovering();
    let (a, b) = (h.vr("wind[1]"), h.vr("wind[2]"));
    let status = h.instance.set(Func::SetReal, &[a, b], |k| Incoming::Real([3.0, f64::NAN][k]));
    assert_eq!(status, Fmi2Status::Error);
    assert_eq!(h.get("wind[1]"), 0.0, "the valid first value must not be stored either");
}

#[test]
fn serialized_state_round_trips_bit_for_bit_and_garbage_is_refused() {
    let mut h = hovering();
    h.set("gyro_noise_std", 0.05).set("noise_seed", 3.0);
    h.init(0.0);
    h.run_until(1.0, 0.01);
    let bytes = codec::serialize(&h.instance.core).unwrap();
    h.run_until(2.0, 0.01);
    let reference: Vec<u64> = h.instance.core.vars.values().iter().map(|x| x.to_bits()).collect();

    let mut other = Harness::<Plant>::new();
    other.instance.core = codec::deserialize::<Plant>(&bytes).unwrap();
    other.run_until(2.0, 0.01);
    let again: Vec<u64> = other.instance.core.vars.values().iter().map(|x| x.to_bits()).collect();
    assert_eq!(reference, again);

    assert!(codec::deserialize::<Plant>(b"garbage").unwrap_err().contains("bad magic"));
    assert!(codec::deserialize::<Plant>(&bytes[..bytes.len() - 3]).is_err());
    let mut flipped = bytes.clone();
    flipped[60] ^= 0x40;
    assert!(codec::deserialize::<Plant>(&flipped).unwrap_err().contains("checksum"));
    let mut version = bytes.clone();
    version[8] = 99;
    assert!(codec::deserialize::<Plant>(&version).unwrap_err().contains("format version"));
    assert!(codec::deserialize::<other_model::Other>(&bytes).unwrap_err().contains("another model"));
}

/// A second model type with a different GUID, to prove states do not cross models.
mod other_model {
    use super::*;
    #[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
    pub struct Other(Plant);
    impl Model for Other {
        const MODEL_IDENTIFIER: &'static str = "Other";
        const MODEL_NAME: &'static str = "Other";
        const GUID: &'static str = "{other}";
        const DESCRIPTION: &'static str = "";
        const VARIABLES: &'static [fmi2_cs::Variable] = Plant::VARIABLES;
        const DEFAULT_EXPERIMENT: fmi2_cs::DefaultExperiment = Plant::DEFAULT_EXPERIMENT;
        fn new() -> Self {
            Other(Plant::new())
        }
        fn initialize(&mut self, v: &mut fmi2_cs::Vars, t: f64, l: &mut fmi2_cs::Log) -> fmi2_cs::ModelResult {
            self.0.initialize(v, t, l)
        }
        fn do_step(&mut self, v: &mut fmi2_cs::Vars, t: f64, h: f64, l: &mut fmi2_cs::Log) -> fmi2_cs::ModelResult {
            self.0.do_step(v, t, h, l)
        }
    }
}

#[test]
fn reset_returns_to_the_just_instantiated_state() {
    let mut h = hovering();
    h.set("mass", 2.0);
    h.init(0.0);
    h.run_until(0.5, 0.01);
    assert_eq!(h.instance.reset(), Fmi2Status::Ok);
    assert_eq!(h.instance.core.state, CallState::Instantiated);
    assert_eq!(h.get("mass"), 1.776);
    assert_eq!(h.get("motor_cmd[1]"), 0.0);
    assert_eq!(h.time(), 0.0);
}

#[test]
fn outputs_are_valid_right_after_initialization() {
    let mut h = Harness::<Plant>::new();
    h.set_array("initial_position", &[1.0, 2.0, 3.0]).set("initial_attitude[3]", 0.5);
    h.init(0.0);
    assert_eq!(h.get_array::<3>("position"), [1.0, 2.0, 3.0]);
    assert_eq!(h.get_array::<3>("position_measured"), [1.0, 2.0, 3.0]);
    assert!((h.get("attitude[3]") - 0.5).abs() < 1e-15);
    assert_eq!(h.get_array::<4>("rotor_thrust"), [1.776 * 9.81 / 4.0; 4]);
}

#[test]
fn steps_past_the_stop_time_are_refused() {
    let mut h = hovering();
    let i = &mut h.instance;
    assert_eq!(i.setup_experiment(0.0, Some(0.05)), Fmi2Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(i.do_step(0.0, 0.05), Fmi2Status::Ok);
    assert_eq!(i.do_step(0.05, 0.01), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("passes the stop time"));
    assert_eq!(i.setup_experiment(1.0, Some(0.5)), Fmi2Status::Error, "stop before start");
}
