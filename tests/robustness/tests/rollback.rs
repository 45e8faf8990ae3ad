//! Rollback and determinism, for every FMU in dist/ that declares canGetAndSetFMUstate:
//! * an FMU state taken before every step (overwriting one state in place), a look-ahead of one
//!   to three steps with other inputs, fmi2SetFMUstate back and the step again: the outputs are
//!   bit-identical to a run that never looked ahead;
//! * communication steps that share the internal step (the plant's `integration_step`, a
//!   controller's `sample_period`: whichever Real parameter of that name the model declares) give
//!   the same bits at the common communication points whether the master takes one step of the
//!   default size or several steps of the internal size, inputs held in between -- required
//!   where the parameter's description promises it ("any communication step size works"),
//!   otherwise the difference is printed (the plant's RK4 sub-steps of h/n and of h differ in
//!   the last bits).
//!
//! (Serialized states continuing bit-identically in the same and in a fresh instance is
//! state_bytes.rs.) Each FMU runs in a child process.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use fmi_robustness::{Causality, Fmu, FmuState, Inst, OK, State, Tally, Ty, status_name};

#[test]
fn rollback() {
    fmi_robustness::per_fmu_in_children("rollback", "rollback", run);
}

const STEPS: usize = 200;

fn step_with_inputs(inst: &mut Inst, h: f64, variant: usize) -> Result<Vec<u64>, String> {
    inst.set_scenario_inputs(inst.t, variant)?;
    let s = inst.step(h);
    if s != OK {
        return Err(format!("fmi2DoStep at t = {} -> {}: {:?}", inst.t, status_name(s), inst.take_messages()));
    }
    inst.output_bits()
}

fn first_difference(a: &[Vec<u64>], b: &[Vec<u64>]) -> Option<String> {
    let k = a.iter().zip(b).position(|(x, y)| x != y)?;
    let i = a[k].iter().zip(&b[k]).position(|(x, y)| x != y).unwrap_or(0);
    Some(format!(
        "first difference after step {}: output {i} is {} vs {} ({} of {} steps differ)",
        k + 1,
        f64::from_bits(a[k][i]),
        f64::from_bits(b[k][i]),
        a.iter().zip(b).filter(|(x, y)| x != y).count(),
        a.len()
    ))
}

fn look_ahead(fmu: &Fmu, reference: &[Vec<u64>]) -> Result<(), String> {
    let h = fmu.md.step_size;
    let mut inst = fmu.instantiate("rollback");
    inst.drive(State::StepComplete)?;
    let mut st: FmuState = std::ptr::null_mut();
    let mut trace = Vec::with_capacity(STEPS);
    for k in 0..STEPS {
        // The state before step k, taken into the same FMU state each time (in place).
        inst.expect_ok("fmi2GetFMUstate", inst.get_state(&mut st))?;
        let t = inst.t;
        for _ in 0..1 + k % 3 {
            step_with_inputs(&mut inst, h, 5)?;
        }
        inst.expect_ok("fmi2SetFMUstate", inst.set_state(st))?;
        inst.t = t;
        trace.push(step_with_inputs(&mut inst, h, 0)?);
    }
    inst.free_state(&mut st);
    match first_difference(reference, &trace) {
        None => Ok(()),
        Some(d) => Err(format!("restored and re-stepped run differs from the straight run: {d}")),
    }
}

/// The Real parameter that sets the model's internal step, by this project's two names, and
/// whether its description promises that the communication step size does not matter ("any
/// communication step size works"): then the bits must agree; otherwise the difference is
/// reported, not hidden behind a tolerance.
fn internal_step(fmu: &Fmu) -> Option<(String, f64, bool)> {
    let v = fmu.md.first(|v| {
        v.causality == Causality::Parameter
            && v.ty == Ty::Real
            && (v.name == "integration_step" || v.name == "sample_period")
    })?;
    Some((v.name.clone(), v.start_f64()?, v.description.contains("any communication step size works")))
}

/// The largest difference in units in the last place between two runs' Real outputs.
fn max_ulps(a: &[Vec<u64>], b: &[Vec<u64>]) -> u64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (*x as i64).wrapping_sub(*y as i64).unsigned_abs())
        .max()
        .unwrap_or(0)
}

fn shared_internal_step(fmu: &Fmu, name: &str, internal: f64, promised: bool) -> Result<String, String> {
    let coarse = fmu.md.step_size;
    let m = (coarse / internal).round() as usize;
    if m < 2 || (m as f64 * internal - coarse).abs() > 1e-12 * coarse {
        return Ok(format!("{name} = {internal} does not divide the step {coarse}: nothing to compare"));
    }
    let points = (2.0 / coarse).round() as usize;
    let run = |pieces: usize| -> Result<Vec<Vec<u64>>, String> {
        let mut inst = fmu.instantiate("shared");
        inst.drive(State::StepComplete)?;
        let h = coarse / pieces as f64;
        let mut trace = Vec::with_capacity(points);
        for j in 0..points {
            // Inputs change at the common communication points only.
            inst.set_scenario_inputs(j as f64 * coarse, 0)?;
            for _ in 0..pieces {
                let s = inst.step(h);
                if s != OK {
                    return Err(format!(
                        "fmi2DoStep({}, {h}) -> {}: {:?}",
                        inst.t,
                        status_name(s),
                        inst.take_messages()
                    ));
                }
            }
            trace.push(inst.output_bits()?);
        }
        Ok(trace)
    };
    let one = run(1)?;
    let many = run(m)?;
    match first_difference(&one, &many) {
        None => Ok(format!("1 x {coarse} s and {m} x {internal} s ({name}) agree bit for bit over {points} points")),
        Some(d) if promised => Err(format!("1 x {coarse} s vs {m} x {internal} s ({name}): {d}")),
        Some(d) => Ok(format!(
            "NOT bit-identical (the model does not promise it): 1 x {coarse} s vs {m} x {internal} s ({name}): {d}; largest difference {} ulp",
            max_ulps(&one, &many)
        )),
    }
}

fn run(fmu: &Fmu, _other: Option<&Fmu>) -> Tally {
    let mut t = Tally::default();
    if !fmu.md.can_get_and_set_fmu_state {
        println!("REPORT does not declare canGetAndSetFMUstate: rollback skipped");
    } else {
        let mut reference = Vec::new();
        t.case("straight run", || {
            let mut inst = fmu.instantiate("straight");
            inst.drive(State::StepComplete)?;
            for _ in 0..STEPS {
                reference.push(step_with_inputs(&mut inst, fmu.md.step_size, 0)?);
            }
            Ok(())
        });
        t.case("state before every step, look ahead, restore, re-step: identical bits", || look_ahead(fmu, &reference));
    }
    match internal_step(fmu) {
        None => println!("REPORT no integration_step / sample_period parameter: shared-step comparison skipped"),
        Some((name, internal, promised)) => t.case("communication steps sharing the internal step", || {
            let what = shared_internal_step(fmu, &name, internal, promised)?;
            println!("REPORT {what}");
            Ok(())
        }),
    }
    println!("REPORT rollback: {STEPS} steps restored and re-stepped, {} cases", t.tried);
    t
}
