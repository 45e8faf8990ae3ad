//! What every FMU of the registry must do, tested once for all of them (a new FMU crate is
//! covered by the one line that adds it to `packaging/Cargo.toml`):
//!
//! * its committed `modelDescription/<id>.xml` is what its variable table generates, and its
//!   GUID is the table's;
//! * every parameter has a finite range, a description, and every value of it works: each
//!   finite declared bound, and interior points, set alone, initialize and step with finite
//!   outputs, alone and closed loop with the plant through a rotor fault and a gyro bias;
//! * the closed-loop step path (`fmi2GetReal` → `fmi2SetReal` → `fmi2DoStep`, plant and
//!   controller) allocates nothing, with noise, a rotor fault, a gyro bias and moving references,
//!   under every value of each mode parameter (an Integer parameter with at most 4 values).
//!
//! The model-level instances run the FMI layer's logic (no C ABI); the packaged libraries are
//! tested at the C ABI by `tests/robustness`.

use fmi2_cs::{Causality, Fmi2Status, VarType, Variable};
use fmi2_testkit::{CountingAllocator, parameter_bounds};
use packaging::registry::{Fmu, ModelInstance, real_names};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// The communication step of the closed loops (one default controller sample).
const H: f64 = 0.005;

#[test]
fn every_fmu_has_generated_metadata_and_a_current_guid() {
    let dir = packaging::workspace_root().join("modelDescription");
    let fmus = packaging::fmus();
    assert!(fmus.len() >= 2, "the registry has {} FMUs", fmus.len());
    for f in &fmus {
        f.ops.check_metadata(&dir, env!("CARGO_PKG_VERSION")).unwrap_or_else(|e| panic!("{}: {e}", f.identifier));
        assert!(!f.prose.trim().is_empty(), "{}: doc/description.html is empty", f.identifier);
    }
    let ids: std::collections::BTreeSet<_> = fmus.iter().map(|f| f.identifier).collect();
    assert_eq!(ids.len(), fmus.len(), "model identifiers are unique");
}

#[test]
fn every_variable_has_a_description_and_every_controller_parameter_a_finite_range() {
    for f in packaging::fmus() {
        for v in f.variables {
            assert!(!v.description.is_empty(), "{}: {} has no description", f.identifier, v.name);
        }
    }
    // The plant's open ranges (an initial position, a step size) are checked by its own tests.
    for f in packaging::controllers() {
        for v in f.variables.iter().filter(|v| v.causality == Causality::Parameter && v.ty != VarType::String) {
            let (Some(lo), Some(hi)) = (v.min, v.max) else {
                panic!("{}: {} has no declared lower and upper bound", f.identifier, v.name)
            };
            assert!(lo.is_finite() && hi.is_finite() && lo < hi, "{}: {} range [{lo}, {hi}]", f.identifier, v.name);
        }
    }
}

/// The controller inputs the plant has as outputs of the same name (how a master connects them).
fn links(plant: &dyn ModelInstance, controller: &dyn ModelInstance) -> Vec<String> {
    real_names(controller.variables(), Causality::Input).into_iter().filter(|n| plant.has(n)).collect()
}

/// The plant of the closed-loop checks: at 10 m, rotor 1 at 30 % from 0.3 s, a gyro bias of
/// 0.5 rad/s on every axis from 0.3 s (paper 001's) and sensor noise, so fault detection,
/// estimators and three-rotor laws run, not only hover.
fn demanding_plant(plant: &Fmu) -> Box<dyn ModelInstance> {
    let mut p = plant.instance();
    p.set("initial_position[3]", 10.0);
    for (name, value) in [
        ("fault_rotor", 1.0),
        ("fault_time", 0.3),
        ("fault_effectiveness", 0.3),
        ("gyro_fault_time", 0.3),
        ("position_noise_std", 0.01),
        ("gyro_noise_std", 0.01),
        ("attitude_noise_std", 0.005),
    ] {
        p.set(name, value);
    }
    for k in 1..=3 {
        p.set(&format!("gyro_bias[{k}]"), 0.5);
    }
    p
}

/// Integer parameters with at most 4 values in their range (presets, modes, switches): each
/// value, one parameter at a time, besides the defaults (`None`).
fn mode_variants(table: &[Variable]) -> Vec<Option<(String, f64)>> {
    let mut out = vec![None];
    for v in table.iter().filter(|v| v.causality == Causality::Parameter && v.ty == VarType::Integer && v.len == 1) {
        if let (Some(lo), Some(hi)) = (v.min, v.max)
            && hi - lo <= 3.0
        {
            let mut x = lo;
            while x <= hi {
                out.push(Some((v.name.to_string(), x)));
                x += 1.0;
            }
        }
    }
    out
}

fn set_references(c: &mut dyn ModelInstance, t: f64) {
    // Hover at 10 m, then x, altitude and yaw steps (every loop acts).
    let stepped = t >= 0.5;
    c.set("position_ref[1]", if stepped { 1.0 } else { 0.0 });
    c.set("position_ref[3]", if stepped { 11.0 } else { 10.0 });
    c.set("yaw_ref", if stepped { 0.5 } else { 0.0 });
}

/// One controller with `setting` applied, closed loop with the demanding plant for `duration`,
/// references set after initialization as a master does; every output finite all along.
fn fly(plant: &Fmu, controller: &Fmu, setting: &[(&str, f64)], duration: f64, what: &str) {
    let mut p = demanding_plant(plant);
    p.init(0.0);
    let mut c = controller.instance();
    for (n, v) in setting {
        c.set(n, *v);
    }
    let links = links(p.as_ref(), c.as_ref());
    for n in &links {
        c.set(n, p.get(n));
    }
    set_references(c.as_mut(), 0.0);
    c.init(0.0);
    c.assert_outputs_finite(what);
    while p.time() < duration - 1e-9 {
        let t = p.time();
        for n in &links {
            c.set(n, p.get(n));
        }
        set_references(c.as_mut(), t);
        c.step(H);
        c.assert_outputs_finite(what);
        for k in 1..=4 {
            let name = format!("motor_cmd[{k}]");
            let u = c.get(&name);
            assert!((0.0..=1.0).contains(&u), "{what}: {name} = {u}");
            p.set(&name, u);
        }
        p.step(H);
    }
}

/// For each finite bound of each parameter of every controller (and interior points: a
/// thousandth of the way in, half way, the geometric middle of a positive range), set alone:
/// five steps alone with reference errors and, for the bounds, 0.8 s closed loop with the plant
/// through the fault and the bias. The plant's own bounds fly in `fmu-plant/tests/parameter_ranges.rs`
/// (its equilibria need their own checks).
/// `EVERY_FMU_ONLY=<model identifier>` restricts the two closed-loop sweeps below to that FMU
/// (the new-controller walkthrough checks its scratch FMU without re-flying the others).
fn selected(identifier: &str) -> bool {
    std::env::var("EVERY_FMU_ONLY").map_or(true, |only| only.is_empty() || only == identifier)
}

#[test]
fn every_value_inside_a_declared_range_of_every_controller_works() {
    let plant = packaging::plant();
    for controller in packaging::controllers().into_iter().filter(|c| selected(c.identifier)) {
        let bounds = parameter_bounds(controller.variables);
        assert!(bounds.len() > 20, "{}: {} bounds", controller.identifier, bounds.len());
        let mut interior = Vec::new();
        for v in controller.variables.iter().filter(|v| v.causality == Causality::Parameter && v.ty == VarType::Real) {
            let (Some(lo), Some(hi)) = (v.min, v.max) else { continue };
            let mut values = vec![lo + 1e-3 * (hi - lo), 0.5 * (lo + hi)];
            if lo > 0.0 {
                values.push((lo * hi).sqrt());
            }
            for k in 0..v.len {
                for &x in &values {
                    interior.push((v.element_name(k), x));
                }
            }
        }
        for (name, value) in bounds.iter().chain(&interior) {
            let what = format!("{} {name} = {value}", controller.identifier);
            // max_samples_per_step = 1 allows one sample (the default 5 ms) per step.
            let mut c = controller.instance();
            c.set(name, *value);
            c.set("position_ref[1]", 1.0);
            c.set("position_ref[3]", 2.0);
            c.set("yaw_ref", 0.5);
            c.set("gyro[1]", 0.5);
            c.init(0.0);
            c.assert_outputs_finite(&what);
            for _ in 0..5 {
                c.step(H);
                c.assert_outputs_finite(&what);
            }
        }
        for (name, value) in &bounds {
            let what = format!("{} {name} = {value}, closed loop", controller.identifier);
            fly(&plant, &controller, &[(name.as_str(), *value)], 0.8, &what);
        }
        println!("{}: {} bounds and {} interior values", controller.identifier, bounds.len(), interior.len());
    }
}

/// 400 closed-loop steps of 5 ms (2 s: hover, the fault and the bias at 0.3 s, reference steps at
/// 0.5 s) through the raw calls a master makes, for every controller and every mode variant:
/// zero heap allocations in the plant and the controller together.
#[test]
fn the_closed_loop_step_path_of_every_fmu_allocates_nothing() {
    let plant = packaging::plant();
    for controller in packaging::controllers().into_iter().filter(|c| selected(c.identifier)) {
        for variant in mode_variants(controller.variables) {
            let what = format!("{} {variant:?}", controller.identifier);
            let mut p = demanding_plant(&plant);
            p.init(0.0);
            let mut c = controller.instance();
            if let Some((name, value)) = &variant {
                c.set(name, *value);
            }
            let names = links(p.as_ref(), c.as_ref());
            let from: Vec<u32> = names.iter().map(|n| p.vr(n)).collect();
            let to: Vec<u32> = names.iter().map(|n| c.vr(n)).collect();
            let refs: Vec<u32> = ["position_ref[1]", "position_ref[3]", "yaw_ref"].iter().map(|n| c.vr(n)).collect();
            let motors_c: Vec<u32> = (1..=4).map(|k| c.vr(&format!("motor_cmd[{k}]"))).collect();
            let motors_p: Vec<u32> = (1..=4).map(|k| p.vr(&format!("motor_cmd[{k}]"))).collect();
            let outputs: Vec<u32> = real_names(c.variables(), Causality::Output).iter().map(|n| c.vr(n)).collect();
            let mut y = vec![0.0; from.len()];
            let mut u = [0.0; 4];
            let mut out = vec![0.0; outputs.len()];
            c.init(0.0);
            p.quiet();
            c.quiet();
            let before = ALLOCATOR.allocations();
            let mut t = 0.0;
            for _ in 0..400 {
                let r = if t >= 0.5 { [1.0, 11.0, 0.5] } else { [0.0, 10.0, 0.0] };
                assert_eq!(p.get_reals(&from, &mut y), Fmi2Status::Ok, "{what}");
                assert_eq!(c.set_reals(&to, &y), Fmi2Status::Ok, "{what}");
                assert_eq!(c.set_reals(&refs, &r), Fmi2Status::Ok, "{what}");
                assert_eq!(c.get_reals(&motors_c, &mut u), Fmi2Status::Ok, "{what}");
                assert_eq!(p.set_reals(&motors_p, &u), Fmi2Status::Ok, "{what}");
                assert_eq!(c.get_reals(&outputs, &mut out), Fmi2Status::Ok, "{what}");
                assert_eq!(c.do_step(t, H), Fmi2Status::Ok, "{what}: {}", c.last_log());
                assert_eq!(p.do_step(t, H), Fmi2Status::Ok, "{what}: {}", p.last_log());
                t += H;
            }
            let allocations = ALLOCATOR.allocations() - before;
            assert_eq!(allocations, 0, "{what}: {allocations} allocations in 400 closed-loop steps");
        }
    }
}
