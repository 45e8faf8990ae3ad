//! Bad numbers, for every Real input and parameter of every FMU in dist/: NaN, +inf and -inf are
//! refused with fmi2Error and a message naming the variable, and nothing is stored; every finite
//! declared bound is accepted and the FMU then initializes and steps 10 times with finite
//! outputs; values just outside a bound (the next double, and one unit further) are refused --
//! or clamped to the bound where the variable's description says "clamped". Each FMU runs in a
//! child process.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use fmi_robustness::{Causality, ERROR, Fmu, Inst, State, Tally, Ty, Var, expect};

#[test]
fn bad_numbers() {
    fmi_robustness::per_fmu_in_children("bad_numbers", "bad numbers", run);
}

fn get(inst: &Inst, v: &Var) -> Result<f64, String> {
    let mut x = [0.0];
    inst.expect_ok(&format!("fmi2GetReal({})", v.name), inst.get_real(&[v.vr], &mut x))?;
    Ok(x[0])
}

/// In initialization mode (where every input and parameter may be set and read back): `x` is
/// refused naming the variable, and the stored value is unchanged.
fn refused(inst: &Inst, v: &Var, x: f64, why: &str) -> Result<(), String> {
    let before = get(inst, v)?;
    inst.take_messages();
    let s = inst.set_real(&[v.vr], &[x]);
    let msgs = inst.take_messages();
    let line = format!("{} (value reference {})", v.name, v.vr);
    expect(s, ERROR, &msgs, &["fmi2SetReal", &line, why])?;
    let after = get(inst, v)?;
    if after.to_bits() != before.to_bits() {
        return Err(format!("refused, but the stored value changed from {before} to {after}"));
    }
    Ok(())
}

/// `x` outside the range is clamped to `bound`; the old value is put back afterwards.
fn clamped(inst: &Inst, v: &Var, x: f64, bound: f64) -> Result<(), String> {
    let before = get(inst, v)?;
    inst.expect_ok(&format!("fmi2SetReal({} = {x}), a clamped variable", v.name), inst.set_real(&[v.vr], &[x]))?;
    let stored = get(inst, v)?;
    inst.expect_ok("restoring", inst.set_real(&[v.vr], &[before]))?;
    if stored.to_bits() != bound.to_bits() {
        return Err(format!("{x} was stored as {stored}, not clamped to {bound}"));
    }
    Ok(())
}

/// A new instance with `v = x` set before initialization (by `set`, checked by `kept` after
/// initialization): initializes and steps 10 times with finite outputs. A step bound set at its
/// bound (max_substeps = 1 ...) refuses the default step with an error naming the parameter and
/// the largest step it allows ("pieces of at most X s", documented); the run is then repeated
/// with steps of X.
fn bound_run(
    fmu: &Fmu,
    v: &Var,
    x: &str,
    set: impl Fn(&Inst) -> i32,
    kept: impl Fn(&Inst) -> Result<bool, String>,
) -> Result<(), String> {
    let mut h = fmu.md.step_size;
    for attempt in 0..2 {
        let mut inst = fmu.instantiate("bound");
        inst.expect_ok(&format!("setting {} = {x}", v.name), set(&inst))?;
        inst.drive(State::StepComplete)?;
        if !kept(&inst)? {
            return Err(format!("{} = {x} was not kept", v.name));
        }
        let mut smaller = None;
        for k in 0..10 {
            let s = inst.step(h);
            if s == ERROR && attempt == 0 && k == 0 {
                let msgs = inst.take_messages();
                let piece = msgs.iter().filter(|m| m.text.contains(&v.name)).find_map(|m| {
                    let rest = m.text.split("pieces of at most ").nth(1)?;
                    rest.split(' ').next()?.parse::<f64>().ok()
                });
                match piece {
                    Some(p) if p > 0.0 && p < h => {
                        smaller = Some(p);
                        break;
                    }
                    _ => return Err(format!("step 1 -> fmi2Error: {msgs:?}")),
                }
            }
            inst.expect_ok(&format!("step {} of {h} s", k + 1), s)?;
            inst.outputs_finite().map_err(|e| format!("after step {}: {e}", k + 1))?;
        }
        match smaller {
            Some(p) => h = p,
            None => return Ok(()),
        }
    }
    Ok(())
}

fn bound_runs(fmu: &Fmu, v: &Var, x: f64) -> Result<(), String> {
    bound_run(
        fmu,
        v,
        &x.to_string(),
        |inst| inst.set_real(&[v.vr], &[x]),
        |inst| Ok(get(inst, v)?.to_bits() == x.to_bits()),
    )
}

fn get_int(inst: &Inst, v: &Var) -> Result<i32, String> {
    let mut x = [0];
    inst.expect_ok(&format!("fmi2GetInteger({})", v.name), inst.get_integer(&[v.vr], &mut x))?;
    Ok(x[0])
}

fn refused_int(inst: &Inst, v: &Var, x: i32) -> Result<(), String> {
    let before = get_int(inst, v)?;
    inst.take_messages();
    let s = inst.set_integer(&[v.vr], &[x]);
    let msgs = inst.take_messages();
    let line = format!("{} (value reference {})", v.name, v.vr);
    expect(s, ERROR, &msgs, &["fmi2SetInteger", &line, "is outside"])?;
    let after = get_int(inst, v)?;
    if after != before {
        return Err(format!("refused, but the stored value changed from {before} to {after}"));
    }
    Ok(())
}

fn bound_runs_int(fmu: &Fmu, v: &Var, x: i32) -> Result<(), String> {
    bound_run(fmu, v, &x.to_string(), |inst| inst.set_integer(&[v.vr], &[x]), |inst| Ok(get_int(inst, v)? == x))
}

fn run(fmu: &Fmu, _other: Option<&Fmu>) -> Tally {
    let mut t = Tally::default();
    let vars = fmu.md.of(|v| v.ty == Ty::Real && matches!(v.causality, Causality::Input | Causality::Parameter));
    let mut m = fmu.instantiate("numbers");
    if let Err(e) = m.drive(State::InitializationMode) {
        t.case("initialization mode", || Err(e));
        return t;
    }
    let (mut non_finite, mut bounds, mut outside, mut clamps) = (0, 0, 0, 0);
    for v in &vars {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            non_finite += 1;
            t.case(&format!("{} = {x}", v.name), || refused(&m, v, x, "is not finite"));
        }
        let limits = [(v.min, -1.0), (v.max, 1.0)];
        for (bound, dir) in limits {
            let Some(b) = bound.filter(|b| b.is_finite()) else { continue };
            bounds += 1;
            t.case(&format!("{} = {b} (bound) initializes and steps", v.name), || bound_runs(fmu, v, b));
            let next = if dir < 0.0 { b.next_down() } else { b.next_up() };
            let further = b + dir * b.abs().max(1.0);
            for x in [next, further] {
                outside += 1;
                if v.clamped() {
                    clamps += 1;
                    t.case(&format!("{} = {x} (outside, clamped)", v.name), || clamped(&m, v, x, b));
                } else {
                    t.case(&format!("{} = {x} (outside)", v.name), || refused(&m, v, x, "is outside"));
                }
            }
        }
    }
    // Integer parameters and inputs: every bound initializes and steps, one past it is refused.
    let ints = fmu.md.of(|v| v.ty == Ty::Integer && matches!(v.causality, Causality::Input | Causality::Parameter));
    for v in &ints {
        for (bound, dir) in [(v.min, -1i64), (v.max, 1)] {
            let Some(b) = bound else { continue };
            let b = b as i64;
            bounds += 1;
            t.case(&format!("{} = {b} (Integer bound) initializes and steps", v.name), || {
                bound_runs_int(fmu, v, b as i32)
            });
            for x in [b + dir, b + dir * 1000, if dir < 0 { i64::from(i32::MIN) } else { i64::from(i32::MAX) }] {
                let Ok(x) = i32::try_from(x) else { continue };
                if x as i64 == b {
                    continue;
                }
                outside += 1;
                t.case(&format!("{} = {x} (Integer, outside)", v.name), || refused_int(&m, v, x));
            }
        }
    }
    t.case("the instance is still usable", || m.check_usable());
    println!(
        "REPORT bad numbers: {} Real and {} Integer inputs/parameters; NaN/inf {non_finite}, bounds {bounds}, outside {outside} (of them clamped {clamps})",
        vars.len(),
        ints.len()
    );
    t
}
