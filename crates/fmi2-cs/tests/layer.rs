//! The shared FMI layer tested on its own, with a toy model (the way
//! modelica/Reference-FMUs test their shared layer with `Dahlquist`):
//! call sequence, value-reference checks, atomic sets, step checks, the
//! state codec, reset, zero allocations. The C entry points themselves are
//! tested in `src/ffi.rs`; every model crate only tests its own behaviour.

use fmi2_cs::instance::{CallState, Func, Incoming};
use fmi2_cs::{Context, DefaultExperiment, Fmi2Status, Log, Model, ModelResult, VarType, Variable as V, Vars, codec};
use fmi2_testkit::toy::{DVar, Dahlquist};
use fmi2_testkit::{CountingAllocator, Harness};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn last<M: Model>(h: &Harness<M>) -> String {
    h.log().last().cloned().unwrap_or_default()
}

#[test]
fn the_toy_model_steps_to_the_exact_solution() {
    let mut h = Harness::<Dahlquist>::new();
    h.set("k", 2.0).set("u", 1.0).init(0.0).run_until(1.0, 0.01);
    // x(t) = u/k + (x0 − u/k) e^(−kt)
    let exact = 0.5 + 0.5 * (-2.0f64).exp();
    assert!((h.get("x") - exact).abs() < 1e-14, "{} vs {exact}", h.get("x"));
    assert_eq!(h.get("positive"), 1.0);
}

#[test]
fn call_sequence_is_checked_against_the_function_table() {
    let mut h = Harness::<Dahlquist>::new();
    assert_eq!(h.instance.check_state(Func::DoStep), Err(Fmi2Status::Error));
    assert!(last(&h).contains("fmi2DoStep: not allowed in state Instantiated"), "{}", last(&h));
    assert_eq!(h.instance.check_state(Func::ExitInitializationMode), Err(Fmi2Status::Error));
    assert_eq!(h.instance.check_state(Func::GetReal), Err(Fmi2Status::Error), "outputs are unknown before init");
    h.init(0.0);
    assert_eq!(h.instance.core.state, CallState::StepComplete);
    assert_eq!(h.instance.check_state(Func::EnterInitializationMode), Err(Fmi2Status::Error));
    // A fixed parameter cannot change once running; a tunable one and an
    // input can; an output never.
    assert_eq!(h.try_set("x0", 2.0), Fmi2Status::Error);
    assert!(last(&h).contains("x0") && last(&h).contains("fixed parameter"), "{}", last(&h));
    assert_eq!(h.try_set("k", 3.0), Fmi2Status::Ok);
    assert_eq!(h.try_set("u", 2.0), Fmi2Status::Ok);
    assert_eq!(h.try_set("x", 2.0), Fmi2Status::Error, "outputs are not settable");
    assert_eq!(h.instance.terminate(), Fmi2Status::Ok);
    assert_eq!(h.instance.check_state(Func::DoStep), Err(Fmi2Status::Error));
    assert_eq!(h.instance.check_state(Func::CancelStep), Err(Fmi2Status::Error));
    assert_eq!(h.instance.check_state(Func::GetReal), Ok(()), "outputs stay readable after terminate");
}

#[test]
fn one_table_names_every_function_once() {
    let names = fmi2_cs::FMI2_FUNCTIONS;
    assert_eq!(names.len(), 34 + 10, "FMI 2.0 common + Co-Simulation API + the 10 Model Exchange functions");
    let mut sorted = names.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len(), "a name appears twice");
    assert_eq!(Func::ALL.len(), names.len());
    for (f, name) in Func::ALL.iter().zip(names) {
        assert_eq!(f.name(), *name);
        assert!(name.starts_with("fmi2"));
    }
    assert!(names.contains(&"fmi2GetTypesPlatform") && names.contains(&"fmi2DeSerializeFMUstate"));
    assert!(names.contains(&"fmi2GetDerivatives") && names.contains(&"fmi2GetNominalsOfContinuousStates"));
}

#[test]
fn do_step_checks_the_communication_point_and_step_size() {
    let mut h = Harness::<Dahlquist>::new();
    h.init(0.0).step(0.01);
    let i = &mut h.instance;
    assert_eq!(i.do_step(0.5, 0.01), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("is not the expected 0.01"));
    assert_eq!(i.do_step(0.01, 0.0), Fmi2Status::Error);
    assert_eq!(i.do_step(0.01, -0.01), Fmi2Status::Error);
    assert_eq!(i.do_step(0.01, f64::NAN), Fmi2Status::Error);
    assert_eq!(i.do_step(0.01, f64::INFINITY), Fmi2Status::Error);
    // Refused steps change nothing; variable step sizes are fine.
    h.step(0.003).step(0.017).step(0.01);
    // measured 0 (exact); bound 3e-17, four ulps of 0.04.
    assert!((h.time() - 0.04).abs() < 3e-17, "{}", h.time());
}

#[test]
fn a_step_too_small_to_advance_time_is_refused() {
    let mut h = Harness::<Dahlquist>::new();
    h.init(1.0);
    let x = h.get("x");
    let i = &mut h.instance;
    // 5e-324 is the smallest positive double: 1 + 5e-324 == 1.
    assert_eq!(i.do_step(1.0, 5e-324), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("too small to advance time"));
    assert_eq!(i.do_step(1.0, 1e-17), Fmi2Status::Error, "1 + 1e-17 == 1 as well");
    assert_eq!(h.get("x"), x);
    assert_eq!(h.instance.core.state, CallState::StepComplete, "a refused step is not a failed step");
    h.step(1e-15);
    assert!(h.time() > 1.0);
}

#[test]
fn a_nan_or_negative_tolerance_is_refused_an_undefined_one_ignored() {
    let mut h = Harness::<Dahlquist>::new();
    let i = &mut h.instance;
    assert_eq!(i.setup_experiment(Some(f64::NAN), 0.0, None), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("tolerance NaN"));
    assert_eq!(i.setup_experiment(Some(-1e-6), 0.0, None), Fmi2Status::Error);
    assert_eq!(i.setup_experiment(Some(1e-6), 0.0, Some(1.0)), Fmi2Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
}

#[test]
fn steps_past_the_stop_time_are_refused() {
    let mut h = Harness::<Dahlquist>::new();
    let i = &mut h.instance;
    assert_eq!(i.setup_experiment(None, 0.0, Some(0.05)), Fmi2Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(i.do_step(0.0, 0.05), Fmi2Status::Ok);
    assert_eq!(i.do_step(0.05, 0.01), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("passes the stop time"));
    assert_eq!(i.setup_experiment(None, 1.0, Some(0.5)), Fmi2Status::Error, "stop before start");
}

#[test]
fn a_model_error_moves_the_instance_to_the_error_state() {
    let mut h = Harness::<Dahlquist>::new();
    h.set("limit", 1.5).set("k", 0.0).set("u", 10.0).init(0.0);
    assert_eq!(h.instance.do_step(0.0, 0.1), Fmi2Status::Error);
    assert!(last(&h).contains("exceeds limit"), "{}", last(&h));
    assert_eq!(h.instance.core.state, CallState::Error);
    assert_eq!(h.instance.check_state(Func::DoStep), Err(Fmi2Status::Error));
    assert_eq!(h.instance.reset(), Fmi2Status::Ok, "reset is the way out of Error");
}

#[test]
fn unknown_and_mistyped_value_references_are_errors_that_name_them() {
    let mut h = Harness::<Dahlquist>::new();
    h.init(0.0);
    let positive = h.vr("positive");
    let i = &mut h.instance;
    let mut out = [0.0];
    assert_eq!(i.get(Func::GetReal, VarType::Real, &[99_999], &mut out, |x| x), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("unknown value reference 99999"));
    assert_eq!(i.get(Func::GetReal, VarType::Real, &[positive], &mut out, |x| x), Fmi2Status::Error);
    assert!(i.log.captured().last().unwrap().contains("positive (value reference"));
    assert_eq!(i.set(Func::SetReal, &[99_999], |_| Incoming::Real(1.0)), Fmi2Status::Error);
    assert_eq!(i.set(Func::SetInteger, &[0], |_| Incoming::Integer(1)), Fmi2Status::Error, "u is Real");
}

#[test]
fn range_and_finiteness_are_checked() {
    let mut h = Harness::<Dahlquist>::new();
    assert_eq!(h.try_set("k", 101.0), Fmi2Status::Error);
    assert!(last(&h).contains("outside [0, 100]"), "{}", last(&h));
    assert_eq!(h.try_set("k", f64::INFINITY), Fmi2Status::Error);
    assert_eq!(h.try_set("u", f64::NAN), Fmi2Status::Error);
    assert!(last(&h).contains("u (value reference 0): value NaN is not finite"), "{}", last(&h));
    assert_eq!(h.try_set("preset", 4.0), Fmi2Status::Error);
}

#[test]
fn set_is_atomic() {
    let mut h = Harness::<Dahlquist>::new();
    let (u, k) = (h.vr("u"), h.vr("k"));
    let status = h.instance.set(Func::SetReal, &[u, k], |i| Incoming::Real([3.0, f64::NAN][i]));
    assert_eq!(status, Fmi2Status::Error);
    assert_eq!(h.get("u"), 0.0, "the valid first value must not be stored either");
}

/// The step path's `fmi2SetReal` stores as it checks; a refused value puts back what it stored,
/// a value reference given twice included, and a value to clamp or refuse gets the full answer.
#[test]
fn set_reals_in_a_step_is_atomic() {
    let mut h = Harness::<Dahlquist>::new();
    h.init(0.0);
    let (u, k, x) = (h.vr("u"), h.vr("k"), h.vr("x"));
    assert_eq!(h.instance.set_reals(Func::SetReal, &[u, k], &[2.0, 3.0]), Fmi2Status::Ok);
    assert_eq!((h.get("u"), h.get("k")), (2.0, 3.0));
    let refused: [(&[u32], &[f64]); 4] = [
        (&[u, u, k, u], &[5.0, 6.0, 7.0, f64::NAN]),
        (&[u, k, k], &[5.0, 7.0, 101.0]),
        (&[u, x], &[5.0, 1.0]),
        (&[k, u, 1000], &[7.0, 5.0, 1.0]),
    ];
    for (vrs, values) in refused {
        assert_eq!(h.instance.set_reals(Func::SetReal, vrs, values), Fmi2Status::Error, "{vrs:?} {values:?}");
        assert_eq!((h.get("u"), h.get("k")), (2.0, 3.0), "{vrs:?} {values:?}: nothing of it stored");
    }
    // Many values (past the one-pass room) take the check-then-store loop, with the same answer.
    let (vrs, mut values) = (vec![u; 40], vec![9.0; 40]);
    assert_eq!(h.instance.set_reals(Func::SetReal, &vrs, &values), Fmi2Status::Ok);
    assert_eq!(h.get("u"), 9.0);
    values[39] = f64::INFINITY;
    assert_eq!(h.instance.set_reals(Func::SetReal, &vrs, &values), Fmi2Status::Error);
    assert_eq!(h.get("u"), 9.0);
}

#[test]
fn set_is_atomic_when_the_models_hook_refuses() {
    let mut h = Harness::<Dahlquist>::new();
    let (x0, preset) = (h.vr("x0"), h.vr("preset"));
    // x0 is stored first, then preset 3 passes the range check but on_set
    // refuses it: neither may remain, and no explicit flag either.
    let status = h.instance.set(Func::SetInteger, &[preset], |_| Incoming::Integer(3));
    assert_eq!(status, Fmi2Status::Error);
    assert!(last(&h).contains("unknown preset 3"), "{}", last(&h));
    assert_eq!(h.get("preset"), 1.0);
    let mixed = [x0, preset];
    // Two types cannot go in one call; do it as a master would, Real then
    // Integer, and check the Integer call undoes only itself.
    assert_eq!(h.instance.set(Func::SetReal, &mixed[..1], |_| Incoming::Real(5.0)), Fmi2Status::Ok);
    assert_eq!(h.instance.set(Func::SetInteger, &mixed[1..], |_| Incoming::Integer(3)), Fmi2Status::Error);
    assert_eq!(h.get("x0"), 5.0);
    assert_eq!(h.get("preset"), 1.0);
    assert!(!h.instance.core.vars.is_explicit(preset as usize));
    // A good preset fills k unless k was set explicitly.
    h.set("preset", 2.0);
    assert_eq!(h.get("k"), 2.0);
    let mut g = Harness::<Dahlquist>::new();
    g.set("k", 7.0).set("preset", 2.0);
    assert_eq!(g.get("k"), 7.0, "explicitly set values win over a preset");
}

#[test]
fn string_parameters_are_set_read_checked_and_kept_in_states() {
    let mut h = Harness::<Dahlquist>::new();
    assert_eq!(h.get_text("label"), "default label", "readable from instantiation on");
    h.set_text("label", "rule base ä.fis");
    assert_eq!(h.get_text("label"), "rule base ä.fis");
    assert_eq!(h.try_set_text("label", "reject"), Fmi2Status::Error);
    assert_eq!(h.get_text("label"), "rule base ä.fis", "a refused set changes nothing");
    assert_eq!(h.try_set_text("label", "a\0b"), Fmi2Status::Error);
    assert_eq!(h.try_set_text("x0", "1.0"), Fmi2Status::Error);
    assert!(last(&h).contains("x0 (value reference") && last(&h).contains("is a Real variable"), "{}", last(&h));
    let label = h.vr("label");
    let mut out = [0.0];
    assert_eq!(h.instance.get(Func::GetReal, VarType::Real, &[label], &mut out, |x| x), Fmi2Status::Error);
    h.init(0.0);
    assert_eq!(h.try_set_text("label", "late"), Fmi2Status::Error, "fixed once running");
    assert!(last(&h).contains("fixed parameter"), "{}", last(&h));
    let bytes = codec::serialize(&h.instance.core).unwrap();
    let core = codec::deserialize::<Dahlquist>(&bytes, &Context::default()).unwrap();
    assert_eq!(core.vars.text(DVar::Label), "rule base ä.fis");
    assert!(h.instance.reset() == Fmi2Status::Ok && h.get_text("label") == "default label");
}

#[test]
fn outputs_read_in_initialization_mode_are_the_initial_values() {
    // libcosim and fmpy.ssp read outputs between enter and exit of
    // initialization mode and pass them on: they must not be zeros.
    let mut h = Harness::<Dahlquist>::new();
    let i = &mut h.instance;
    assert_eq!(i.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Fmi2Status::Ok);
    let x = h.vr("x");
    let mut out = [0.0];
    let i = &mut h.instance;
    assert_eq!(i.get(Func::GetReal, VarType::Real, &[x], &mut out, |v| v), Fmi2Status::Ok);
    assert_eq!(out[0], 1.0, "x0's start value");
    h.set("x0", 4.0);
    let i = &mut h.instance;
    assert_eq!(i.get(Func::GetReal, VarType::Real, &[x], &mut out, |v| v), Fmi2Status::Ok);
    assert_eq!(out[0], 4.0, "recomputed after a parameter changed");
    assert_eq!(i.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(h.get("x"), 4.0);
}

#[test]
fn serialized_state_round_trips_bit_for_bit_and_garbage_is_refused() {
    let ctx = Context::default();
    let mut h = Harness::<Dahlquist>::new();
    h.set("k", 0.7).set("u", 0.3).init(0.0).run_until(1.0, 0.01);
    let bytes = codec::serialize(&h.instance.core).unwrap();
    h.run_until(2.0, 0.01);
    let reference: Vec<u64> = h.instance.core.vars.values().iter().map(|x| x.to_bits()).collect();

    let mut other = Harness::<Dahlquist>::new();
    other.instance.core = codec::deserialize::<Dahlquist>(&bytes, &ctx).unwrap();
    other.run_until(2.0, 0.01);
    let again: Vec<u64> = other.instance.core.vars.values().iter().map(|x| x.to_bits()).collect();
    assert_eq!(reference, again);

    assert!(codec::deserialize::<Dahlquist>(b"garbage", &ctx).unwrap_err().contains("bad magic"));
    assert!(codec::deserialize::<Dahlquist>(&bytes[..bytes.len() - 3], &ctx).is_err());
    let mut flipped = bytes.clone();
    flipped[40] ^= 0x40;
    assert!(codec::deserialize::<Dahlquist>(&flipped, &ctx).unwrap_err().contains("checksum"));
    let mut version = bytes.clone();
    version[8] = 99;
    assert!(codec::deserialize::<Dahlquist>(&version, &ctx).unwrap_err().contains("format version"));
    assert!(codec::deserialize::<Other>(&bytes, &ctx).unwrap_err().contains("another model"));
}

/// A second model type with a different GUID, to prove states do not cross models.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Other(Dahlquist);

impl Model for Other {
    const MODEL_IDENTIFIER: &'static str = "Other";
    const MODEL_NAME: &'static str = "Other";
    const GUID: &'static str = "{other}";
    const DESCRIPTION: &'static str = "";
    const VARIABLES: &'static [V] = DVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment = Dahlquist::DEFAULT_EXPERIMENT;
    fn new(ctx: &Context) -> Self {
        Other(Dahlquist::new(ctx))
    }
    fn initialize(&mut self, v: &mut Vars, ctx: &Context, t: f64, l: &mut Log) -> ModelResult {
        self.0.initialize(v, ctx, t, l)
    }
    fn do_step(&mut self, v: &mut Vars, t: f64, h: f64, l: &mut Log) -> ModelResult {
        self.0.do_step(v, t, h, l)
    }
}

#[test]
fn reset_returns_to_the_just_instantiated_state_with_the_same_context() {
    let dir = std::path::PathBuf::from("resources-of-this-instance");
    let mut h =
        Harness::<Dahlquist>::with_context(Context { instance_name: "a".into(), resource_dir: Some(dir.clone()) });
    assert_eq!(h.model().resource_dir.as_ref(), Some(&dir), "the model sees the resource folder");
    h.set("x0", 2.0).init(0.0).run_until(0.5, 0.01);
    assert_eq!(h.instance.reset(), Fmi2Status::Ok);
    assert_eq!(h.instance.core.state, CallState::Instantiated);
    assert_eq!(h.get("x0"), 1.0);
    assert_eq!(h.time(), 0.0);
    assert_eq!(h.model().resource_dir.as_ref(), Some(&dir));
}

#[test]
fn outputs_are_valid_right_after_initialization() {
    let mut h = Harness::<Dahlquist>::new();
    h.set("x0", -3.0).init(0.0);
    assert_eq!(h.get("x"), -3.0);
    assert_eq!(h.get("positive"), 0.0);
}

#[test]
fn do_step_set_real_and_get_real_do_not_allocate() {
    let mut h = Harness::<Dahlquist>::new();
    h.init(0.0).step(0.01);
    let (vr_u, vr_x) = (h.vr("u"), h.vr("x"));
    let mut out = [0.0];
    let i = &mut h.instance;
    i.log.set_all(false);
    let before = ALLOCATOR.allocations();
    let mut t = 0.01;
    for k in 0..1000 {
        assert_eq!(i.set(Func::SetReal, &[vr_u], |_| Incoming::Real(k as f64 * 1e-3)), Fmi2Status::Ok);
        assert_eq!(i.do_step(t, 0.01), Fmi2Status::Ok);
        assert_eq!(i.get(Func::GetReal, VarType::Real, &[vr_x], &mut out, |x| x), Fmi2Status::Ok);
        t += 0.01;
    }
    assert_eq!(ALLOCATOR.allocations() - before, 0);
}

/// StepFailed and Fatal, every function: the call-sequence check every C entry point runs first
/// (`ffi::with_handle`), against the FMI 2.0.4 §4.2.4 Co-Simulation table written out here.
/// Neither state is reachable from outside the packaged FMUs: no model step answers
/// fmi2Discard (a step a model refuses goes to Error), so nothing enters StepFailed; Fatal needs a
/// panic caught at the boundary (provoked in src/ffi.rs's tests). So the states are set here.
#[test]
fn every_function_in_step_failed_and_fatal() {
    const IN_STEP_FAILED: &[&str] = &[
        "fmi2SetDebugLogging",
        "fmi2FreeInstance",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2GetString",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative",
        "fmi2GetRealOutputDerivatives",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ];
    const IN_FATAL: &[&str] = &["fmi2FreeInstance"];
    // Model Exchange functions: a Co-Simulation instance refuses them in every state, saying so.
    const MODEL_EXCHANGE: &[&str] = &[
        "fmi2SetTime",
        "fmi2SetContinuousStates",
        "fmi2EnterEventMode",
        "fmi2NewDiscreteStates",
        "fmi2EnterContinuousTimeMode",
        "fmi2CompletedIntegratorStep",
        "fmi2GetDerivatives",
        "fmi2GetEventIndicators",
        "fmi2GetContinuousStates",
        "fmi2GetNominalsOfContinuousStates",
    ];
    // No instance, so no state check.
    const NO_INSTANCE: &[&str] = &["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate"];
    let mut checked = 0;
    for (state, allowed) in [(CallState::StepFailed, IN_STEP_FAILED), (CallState::Fatal, IN_FATAL)] {
        for &f in Func::ALL {
            if NO_INSTANCE.contains(&f.name()) {
                assert_eq!(f.allowed_states(), 0, "{}", f.name());
                continue;
            }
            let mut h = Harness::<Dahlquist>::new();
            h.init(0.0).step(0.1);
            h.instance.core.state = state;
            let answer = h.instance.check_state(f);
            if allowed.contains(&f.name()) {
                assert_eq!(answer, Ok(()), "{} in {state:?}", f.name());
            } else {
                assert_eq!(answer, Err(Fmi2Status::Error), "{} in {state:?}", f.name());
                let line = if MODEL_EXCHANGE.contains(&f.name()) {
                    format!(
                        "{}: a Model Exchange function, but this instance was instantiated for Co-Simulation",
                        f.name()
                    )
                } else {
                    format!("{}: not allowed in state {state:?}", f.name())
                };
                assert!(last(&h).contains(&line), "{}: {}", f.name(), last(&h));
                assert_eq!(h.instance.core.state, state, "a refused call leaves the state");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 2 * (Func::ALL.len() - NO_INSTANCE.len()));
    // The ways out of StepFailed work: fmi2Terminate, fmi2Reset; outputs stay readable.
    let mut h = Harness::<Dahlquist>::new();
    h.init(0.0).step(0.1);
    h.instance.core.state = CallState::StepFailed;
    let mut x = [f64::NAN];
    assert_eq!(h.instance.get(Func::GetReal, VarType::Real, &[h.vr("x")], &mut x, |v| v), Fmi2Status::Ok);
    assert!(x[0].is_finite());
    assert_eq!(h.instance.terminate(), Fmi2Status::Ok);
    assert_eq!(h.instance.core.state, CallState::Terminated);
    h.instance.core.state = CallState::StepFailed;
    assert_eq!(h.instance.reset(), Fmi2Status::Ok);
    assert_eq!(h.instance.core.state, CallState::Instantiated);
}

fmi2_cs::variables! {
    pub enum SqVar;
    SqU => V::input("u", 1, &[0.0], "Input (no range: any finite value is accepted)"),
    SqY => V::output("y", 1, "u squared: overflows to inf for |u| > 1.3e154"),
}

/// `y = u²`: an accepted input makes the output infinite.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Square;

impl Model for Square {
    const MODEL_IDENTIFIER: &'static str = "Square";
    const MODEL_NAME: &'static str = "Square";
    const GUID: &'static str = "{square-test}";
    const DESCRIPTION: &'static str = "y = u^2";
    const VARIABLES: &'static [V] = SqVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 };

    fn new(_: &Context) -> Self {
        Square
    }

    fn initialize(&mut self, vars: &mut Vars, _: &Context, _: f64, _: &mut Log) -> ModelResult {
        let u = vars.scalar(SqVar::SqU);
        vars.set_scalar(SqVar::SqY, u * u);
        Ok(())
    }

    fn do_step(&mut self, vars: &mut Vars, _: f64, _: f64, _: &mut Log) -> ModelResult {
        let u = vars.scalar(SqVar::SqU);
        vars.set_scalar(SqVar::SqY, u * u);
        Ok(())
    }
}

/// An output made non-finite by an accepted input is never handed out with fmi2OK: not the
/// trial initial output read in initialization mode, not the one a refused step left behind.
#[test]
fn a_non_finite_output_is_never_read_with_fmi2_ok() {
    let mut h = Harness::<Square>::new();
    let (u, y) = (h.vr("u"), h.vr("y"));
    let mut out = [0.0];
    h.set("u", 1e200);
    assert_eq!(h.instance.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(h.instance.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(h.instance.get(Func::GetReal, VarType::Real, &[y], &mut out, |v| v), Fmi2Status::Error);
    assert!(last(&h).contains("y (value reference 1) is inf; the model state is invalid"), "{}", last(&h));
    assert_eq!(h.instance.exit_initialization_mode(), Fmi2Status::Error, "{}", last(&h));
    assert_eq!(h.instance.set(Func::SetReal, &[u], |_| Incoming::Real(2.0)), Fmi2Status::Ok);
    assert_eq!(h.instance.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(h.instance.get(Func::GetReal, VarType::Real, &[y], &mut out, |v| v), Fmi2Status::Ok);
    assert_eq!(out[0], 4.0);
    assert_eq!(h.instance.set(Func::SetReal, &[u], |_| Incoming::Real(-1e300)), Fmi2Status::Ok);
    assert_eq!(h.instance.do_step(0.0, 0.1), Fmi2Status::Error);
    assert_eq!(h.instance.core.state, CallState::Error);
    out[0] = 0.0;
    assert_eq!(h.instance.get(Func::GetReal, VarType::Real, &[y], &mut out, |v| v), Fmi2Status::Error);
    assert_eq!(out[0], 0.0, "nothing written");
}

fmi2_cs::variables! {
    pub enum DecayVar;
    DecayX => V::state("x", 1, "State"),
    DecayDerX => V::derivative("der(x)", "x", 1, "Derivative of x"),
    DecayWrites => V::output("writes", 1, "How often write_state_and_derivative_rows ran"),
}

/// `ẋ = −x`, stepped exactly, with its derivative row written only on demand.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Decay {
    x: f64,
    writes: f64,
}

impl Model for Decay {
    const MODEL_IDENTIFIER: &'static str = "Decay";
    const MODEL_NAME: &'static str = "Decay";
    const GUID: &'static str = "{decay-test}";
    const DESCRIPTION: &'static str = "x' = -x";
    const VARIABLES: &'static [V] = DecayVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 };

    fn new(_: &Context) -> Self {
        Decay { x: 1.0, writes: 0.0 }
    }

    fn initialize(&mut self, vars: &mut Vars, _: &Context, _: f64, _: &mut Log) -> ModelResult {
        vars.set_scalar(DecayVar::DecayX, self.x);
        vars.set_scalar(DecayVar::DecayDerX, -self.x);
        Ok(())
    }

    fn do_step(&mut self, _: &mut Vars, _: f64, h: f64, _: &mut Log) -> ModelResult {
        self.x *= (-h).exp();
        Ok(())
    }

    fn write_state_and_derivative_rows(&mut self, vars: &mut Vars) {
        self.writes += 1.0;
        vars.set_scalar(DecayVar::DecayWrites, self.writes);
        vars.set_scalar(DecayVar::DecayX, self.x);
        vars.set_scalar(DecayVar::DecayDerX, -self.x);
    }
}

/// State and derivative rows after a Co-Simulation step are written on the first read of one
/// (or a snapshot), once, and hold the reached state and its derivative: `x(t) = e^(−t)`,
/// `−x(t)`.
#[test]
fn state_and_derivative_rows_are_written_when_read_once_per_step() {
    let mut h = Harness::<Decay>::new();
    h.init(0.0);
    let (x, der, writes) = (h.vr("x"), h.vr("der(x)"), h.vr("writes"));
    let i = &mut h.instance;
    let mut out = [0.0; 3];
    for k in 0..3 {
        assert_eq!(i.do_step(0.1 * k as f64, 0.1), Fmi2Status::Ok);
    }
    assert_eq!(i.get(Func::GetReal, VarType::Real, &[writes], &mut out[..1], |v| v), Fmi2Status::Ok);
    assert_eq!(out[0], 0.0, "three steps, no state or derivative read: nothing written");
    for _ in 0..2 {
        assert_eq!(i.get(Func::GetReal, VarType::Real, &[der, x, writes], &mut out, |v| v), Fmi2Status::Ok);
        assert!((out[1] - (-0.3_f64).exp()).abs() < 1e-15, "x = {} at t = 0.3", out[1]);
        assert_eq!(out[0], -out[1], "der(x) = -x");
        assert_eq!(out[2], 1.0, "written once for two reads");
    }
    assert_eq!(i.do_step(0.3, 0.1), Fmi2Status::Ok);
    let mut snapshot = i.core.clone();
    i.write_state_and_derivative_rows();
    snapshot.copy_from(&i.core);
    let x_04 = snapshot.vars.raw(x as usize);
    assert!((x_04 - (-0.4_f64).exp()).abs() < 1e-15);
    assert_eq!(snapshot.vars.raw(der as usize), -x_04, "a snapshot holds the current derivative");
    assert_eq!(i.do_step(0.4, 0.1), Fmi2Status::Ok);
    i.core.copy_from(&snapshot);
    i.restored();
    assert_eq!(i.get(Func::GetReal, VarType::Real, &[der, writes], &mut out[..2], |v| v), Fmi2Status::Ok);
    assert_eq!(out[..2], [-x_04, 2.0], "restored rows are current: not rewritten");
}

fmi2_cs::variables! {
    pub enum WideVar;
    WideFree => V::input("free", 10, &[0.0], "Inputs without bounds"),
    WideBounded => V::input("bounded", 8, &[0.0], "Inputs in [-1, 1], refused outside").range(-1.0, 1.0),
    WideClamped => V::input("clamped", 8, &[0.0], "Inputs in [-1, 1], clamped").range(-1.0, 1.0).clamped(),
    WideY => V::output("y", 1, "Always 0"),
}

/// Enough inputs, declared together, for `fmi2SetReal`'s path for consecutive value references.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Wide;

impl Model for Wide {
    const MODEL_IDENTIFIER: &'static str = "Wide";
    const MODEL_NAME: &'static str = "Wide";
    const GUID: &'static str = "{wide-test}";
    const DESCRIPTION: &'static str = "many inputs";
    const VARIABLES: &'static [V] = WideVar::TABLE;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 };

    fn new(_: &Context) -> Self {
        Wide
    }

    fn initialize(&mut self, _: &mut Vars, _: &Context, _: f64, _: &mut Log) -> ModelResult {
        Ok(())
    }

    fn do_step(&mut self, _: &mut Vars, _: f64, _: f64, _: &mut Log) -> ModelResult {
        Ok(())
    }
}

/// A call of consecutive value references (checked as slices, stored in one copy) answers as the
/// value-by-value loop does: refused calls change nothing and are logged, values to clamp are
/// clamped, a sum of finite values that overflows is still accepted.
#[test]
fn set_reals_of_consecutive_value_references_answers_as_value_by_value() {
    let mut h = Harness::<Wide>::new();
    h.init(0.0);
    let vrs = |name: &str, n: usize| -> Vec<u32> { (1..=n).map(|k| h.vr(&format!("{name}[{k}]"))).collect() };
    let (free, bounded, clamped) = (vrs("free", 10), vrs("bounded", 8), vrs("clamped", 8));
    assert!(free.windows(2).chain(bounded.windows(2)).all(|w| w[1] == w[0] + 1), "declared together");
    let ten: Vec<f64> = (1..=10).map(f64::from).collect();
    assert_eq!(h.instance.set_reals(Func::SetReal, &free, &ten), Fmi2Status::Ok);
    assert_eq!(h.get_array::<10>("free").to_vec(), ten);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut values = vec![0.5; 10];
        values[7] = bad;
        assert_eq!(h.instance.set_reals(Func::SetReal, &free, &values), Fmi2Status::Error);
        assert!(last(&h).contains("free[8]") && last(&h).contains("not finite"), "{}", last(&h));
        assert_eq!(h.get_array::<10>("free").to_vec(), ten, "nothing of a refused call stored");
    }
    let huge = vec![f64::MAX; 10];
    assert_eq!(h.instance.set_reals(Func::SetReal, &free, &huge), Fmi2Status::Ok, "{}", last(&h));
    assert_eq!(h.get_array::<10>("free").to_vec(), huge);

    let inside = [0.5, -0.5, 1.0, -1.0, 0.0, 0.25, -0.25, 0.75];
    assert_eq!(h.instance.set_reals(Func::SetReal, &bounded, &inside), Fmi2Status::Ok);
    assert_eq!(h.get_array::<8>("bounded"), inside);
    let mut outside = inside;
    outside[3] = -1.5;
    assert_eq!(h.instance.set_reals(Func::SetReal, &bounded, &outside), Fmi2Status::Error);
    assert!(last(&h).contains("bounded[4]") && last(&h).contains("outside [-1, 1]"), "{}", last(&h));
    assert_eq!(h.get_array::<8>("bounded"), inside, "nothing of a refused call stored");
    assert_eq!(h.instance.set_reals(Func::SetReal, &clamped, &outside), Fmi2Status::Ok);
    let mut expected = inside;
    expected[3] = -1.0;
    assert_eq!(h.get_array::<8>("clamped"), expected);

    // Consecutive, but into the output (y follows clamped[8]) or past the last value reference.
    let into_output: Vec<u32> = (clamped[0] + 1..=clamped[7] + 1).collect();
    assert_eq!(h.instance.set_reals(Func::SetReal, &into_output, &[0.0; 8]), Fmi2Status::Error);
    assert!(last(&h).contains("is an output"), "{}", last(&h));
    let past_the_end: Vec<u32> = (clamped[7] + 2..clamped[7] + 10).collect();
    assert_eq!(h.instance.set_reals(Func::SetReal, &past_the_end, &[0.0; 8]), Fmi2Status::Error);
    assert!(last(&h).contains("unknown value reference"), "{}", last(&h));
    assert_eq!(h.get_array::<8>("clamped"), expected);
}

/// The step lane's run path for `fmi2SetReal` ([`Instance::set_reals_plain`]): a call of one run
/// is answered there and stored; a run with a NaN, ±∞ or a value outside its bounds, at any
/// position (the finiteness test and the copy treat the last four values apart), is not, and
/// nothing of it is stored (the full path then refuses it, as value by value); a call of two runs
/// is left to the per-value path, which stores it.
#[test]
fn set_reals_plain_answers_a_run_and_declines_what_it_must_not_store() {
    let mut h = Harness::<Wide>::new();
    h.init(0.0);
    let vrs = |name: &str, n: usize| -> Vec<u32> { (1..=n).map(|k| h.vr(&format!("{name}[{k}]"))).collect() };
    let (free, bounded) = (vrs("free", 10), vrs("bounded", 8));
    let ten: Vec<f64> = (1..=10).map(f64::from).collect();
    assert!(h.instance.set_reals_plain(&free, &ten), "one run");
    assert_eq!(h.get_array::<10>("free").to_vec(), ten);
    let eight = [0.5, -0.5, 1.0, -1.0, 0.0, 0.25, -0.25, 0.75];
    assert!(h.instance.set_reals_plain(&bounded, &eight), "one run with bounds");
    assert_eq!(h.get_array::<8>("bounded"), eight);
    for k in 0..10 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut values = ten.clone();
            values[k] = bad;
            assert!(!h.instance.set_reals_plain(&free, &values), "free[{}] = {bad}", k + 1);
            assert_eq!(h.get_array::<10>("free").to_vec(), ten, "nothing stored");
            assert_eq!(h.instance.set_reals(Func::SetReal, &free, &values), Fmi2Status::Error);
            assert_eq!(h.get_array::<10>("free").to_vec(), ten, "nothing stored");
        }
    }
    for k in 0..8 {
        for bad in [f64::NAN, 1.0 + 1e-12, -1.5] {
            let mut values = eight;
            values[k] = bad;
            assert!(!h.instance.set_reals_plain(&bounded, &values), "bounded[{}] = {bad}", k + 1);
            assert_eq!(h.get_array::<8>("bounded"), eight, "nothing stored");
        }
    }
    // Two runs: free[1..=6] then bounded[3..=6].
    let two: Vec<u32> = free[..6].iter().chain(&bounded[2..6]).copied().collect();
    let values = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 0.5, -0.5, 0.25, -0.25];
    assert_eq!(h.instance.set_reals(Func::SetReal, &two, &values), Fmi2Status::Ok);
    assert_eq!(h.get_array::<10>("free")[..6], values[..6]);
    assert_eq!(h.get_array::<8>("bounded")[2..6], values[6..]);
}

/// The Real read fast path ([`Instance::get_reals_plain`], four values at a time into four sums)
/// answers every call of plain Reals as the per-value loop does, whatever its length and order,
/// and declines a call with an unknown value reference at any position.
#[test]
fn get_reals_plain_reads_as_value_by_value() {
    let mut h = Harness::<Wide>::new();
    h.init(0.0);
    assert_eq!(h.vr("y"), 26, "the inputs are value references 0..26, the output 26");
    let inputs: Vec<u32> = (0..26).collect();
    let values: Vec<f64> = (0..26).map(|k| if k < 10 { 1e3 * k as f64 - 0.5 } else { 0.05 * k as f64 - 1.0 }).collect();
    assert_eq!(h.instance.set_reals(Func::SetReal, &inputs, &values), Fmi2Status::Ok);
    for len in 0..=27_u32 {
        let orders: [Vec<u32>; 3] =
            [(0..len).collect(), (0..len).rev().collect(), (0..len).map(|k| (k * 7) % 27).collect()];
        for vrs in orders {
            let mut fast = vec![f64::NAN; vrs.len()];
            assert!(h.instance.get_reals_plain(&vrs, &mut fast), "{vrs:?}");
            let mut slow = vec![f64::NAN; vrs.len()];
            assert_eq!(h.instance.get(Func::GetReal, VarType::Real, &vrs, &mut slow, |v| v), Fmi2Status::Ok);
            assert_eq!(fast, slow, "{vrs:?}");
        }
    }
    for k in 0..9 {
        let mut vrs: Vec<u32> = (0..9).collect();
        vrs[k] = 27;
        assert!(!h.instance.get_reals_plain(&vrs, &mut [0.0; 9]), "unknown value reference at {k}");
    }
}

/// A call of five or more values with a state or derivative row still to be written after a step
/// (not plain) is declined by the fast path at any position, and `fmi2GetReal` answers it as
/// before: the rows written once, the values of the reached state.
#[test]
fn get_reals_plain_declines_rows_to_be_written() {
    let mut h = Harness::<Decay>::new();
    h.init(0.0);
    let (x, der, writes) = (h.vr("x"), h.vr("der(x)"), h.vr("writes"));
    for k in 0..6 {
        assert_eq!(h.instance.do_step(0.1 * k as f64, 0.1), Fmi2Status::Ok);
        let mut vrs = vec![writes; 6];
        vrs[k] = if k % 2 == 0 { x } else { der };
        assert!(!h.instance.get_reals_plain(&vrs, &mut [0.0; 6]), "{vrs:?}");
        let mut out = [0.0; 6];
        assert_eq!(h.instance.get_reals(Func::GetReal, &vrs, &mut out), Fmi2Status::Ok);
        let reached = (-0.1 * (k + 1) as f64).exp();
        let expected = if k % 2 == 0 { reached } else { -reached };
        assert!((out[k] - expected).abs() < 1e-15, "{out:?}");
        let before = if k == 0 { 0.0 } else { k as f64 };
        assert!(out.iter().enumerate().all(|(j, &v)| j == k || v == before || v == before + 1.0), "{out:?}");
    }
}
