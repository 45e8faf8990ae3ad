//! Serialized FMU states, for every FMU in dist/ that declares canSerializeFMUstate: a mid-run
//! state's every truncation, 2000 random single- and multi-byte mutations (fixed seed) and a
//! state of another FMU are refused with fmi2Error (an accepted mutation -- the checksum makes
//! it practically impossible -- must still step with finite outputs); a refused buffer leaves a
//! live target state and the instance unchanged; the good buffer restores and continues
//! bit-identically, in the same instance and in a new one. Each FMU runs in a child process.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use fmi_robustness::{ERROR, Fmu, FmuState, Inst, OK, Rng, State, Tally, status_name};

#[test]
fn state_bytes() {
    fmi_robustness::per_fmu_in_children("state_bytes", "state bytes", run);
}

const WARMUP: usize = 50;
const CONTINUE: usize = 30;
const MUTATIONS: usize = 2000;

/// Deserializes `bytes` into a new state; `Ok(true)` when refused as documented (fmi2Error, the
/// master's variable left NULL, a "rejected" log line), `Ok(false)` when accepted (the state is
/// then checked and freed), `Err` for any other answer.
fn refused(inst: &Inst, scratch: &mut Inst, bytes: &[u8]) -> Result<bool, String> {
    let mut st: FmuState = std::ptr::null_mut();
    let s = inst.deserialize(bytes, &mut st);
    let msgs = inst.take_messages();
    if s == ERROR {
        if !st.is_null() {
            return Err("fmi2Error but a state was returned".into());
        }
        if !msgs.iter().any(|m| m.status == ERROR && m.text.contains("fmi2DeSerializeFMUstate: rejected")) {
            return Err(format!("refused without a log line saying why: {msgs:?}"));
        }
        return Ok(true);
    }
    if s != OK || st.is_null() {
        return Err(format!("answered {} (state {st:?}): {msgs:?}", status_name(s)));
    }
    // Accepted: the state must be usable in an instance -- it steps with finite outputs, or
    // refuses to with fmi2Error and a reason; nothing crashes.
    inst.free_state(&mut st);
    let mut st2: FmuState = std::ptr::null_mut();
    scratch.expect_ok("deserialize into the scratch instance", scratch.deserialize(bytes, &mut st2))?;
    scratch.expect_ok("set the accepted state", scratch.set_state(st2))?;
    scratch.free_state(&mut st2);
    let mut t = f64::NAN;
    // SAFETY: a live instance; `t` is a valid double.
    let s = unsafe { (scratch.api().get_real_status)(scratch.raw(), 2, &mut t) };
    if s == OK && t.is_finite() {
        scratch.t = t;
        for _ in 0..10 {
            let s = scratch.step(scratch.fmu.md.step_size);
            let msgs = scratch.take_messages();
            if s == ERROR && msgs.iter().any(|m| m.status == ERROR) {
                break;
            }
            if s != OK {
                return Err(format!("an accepted mutated state stepped with {}: {msgs:?}", status_name(s)));
            }
            scratch.outputs_finite()?;
        }
    }
    scratch.check_usable()?;
    Ok(false)
}

fn run(fmu: &Fmu, other: Option<&Fmu>) -> Tally {
    let mut t = Tally::default();
    if !fmu.md.can_serialize_fmu_state {
        println!("REPORT does not declare canSerializeFMUstate: skipped");
        return t;
    }
    let mut a = fmu.instantiate("bytes");
    let mut scratch = fmu.instantiate("scratch");
    let setup = a.drive(State::StepComplete).and_then(|()| a.run_scenario(WARMUP, 0));
    let good = setup.and_then(|_| a.snapshot_bytes());
    let good = match good {
        Ok(g) => g,
        Err(e) => {
            t.case("a mid-run state", || Err(e));
            return t;
        }
    };
    let t_mid = a.t;
    let reference = a.run_scenario(CONTINUE, 0);
    let Ok(reference) = reference else {
        t.case("the reference continuation", || reference.map(|_| ()));
        return t;
    };
    let state_after_run = a.snapshot_bytes().unwrap_or_default();
    let mut tried = 0usize;
    let mut refusals = 0usize;
    let mut accepted = 0usize;

    t.case(&format!("every truncation 0..{} of a {}-byte state is refused", good.len(), good.len()), || {
        for len in 0..good.len() {
            tried += 1;
            match refused(&a, &mut scratch, &good[..len]) {
                Ok(true) => refusals += 1,
                Ok(false) => return Err(format!("a truncation to {len} bytes was accepted")),
                Err(e) => return Err(format!("truncation to {len} bytes: {e}")),
            }
        }
        Ok(())
    });

    t.case(&format!("{MUTATIONS} random mutations (seed fixed) are refused or harmless"), || {
        let mut rng = Rng(0x5eed_2026_1213);
        let mut bad = good.clone();
        for i in 0..MUTATIONS {
            bad.copy_from_slice(&good);
            let flips = if i < MUTATIONS / 2 { 1 } else { 2 + rng.below(7) };
            for _ in 0..flips {
                let pos = rng.below(bad.len());
                bad[pos] ^= 1 + rng.below(255) as u8;
            }
            if bad == good {
                continue; // two flips of one byte cancelled out
            }
            tried += 1;
            match refused(&a, &mut scratch, &bad) {
                Ok(true) => refusals += 1,
                Ok(false) => accepted += 1,
                Err(e) => return Err(format!("mutation {i}: {e}")),
            }
        }
        Ok(())
    });

    if let Some(other) = other.filter(|o| o.md.guid != fmu.md.guid && o.md.can_serialize_fmu_state) {
        t.case(&format!("a state of {} is refused", other.name()), || {
            let mut b = other.instantiate("other");
            b.drive(State::StepComplete)?;
            let bytes = b.snapshot_bytes()?;
            tried += 1;
            let mut st: FmuState = std::ptr::null_mut();
            let s = a.deserialize(&bytes, &mut st);
            let msgs = a.take_messages();
            fmi_robustness::expect(s, ERROR, &msgs, &["fmi2DeSerializeFMUstate: rejected", "another model"])?;
            refusals += 1;
            Ok(())
        });
    }

    t.case("a refused buffer leaves a live target state intact (in-place deserialization)", || {
        let mut live: FmuState = std::ptr::null_mut();
        a.expect_ok("get", a.get_state(&mut live))?;
        let before = serialized(&a, live)?;
        let s = a.deserialize(&good[..good.len() - 1], &mut live);
        let msgs = a.take_messages();
        fmi_robustness::expect(s, ERROR, &msgs, &["fmi2DeSerializeFMUstate: rejected"])?;
        let after = serialized(&a, live)?;
        a.free_state(&mut live);
        if before != after {
            return Err("the live state changed".into());
        }
        Ok(())
    });

    t.case("refused buffers changed nothing in the instance", || {
        let now = a.snapshot_bytes()?;
        if now != state_after_run {
            return Err("the instance's state differs after the refused buffers".into());
        }
        Ok(())
    });

    t.case("the good buffer restores and continues bit-identically (same instance)", || {
        let mut st: FmuState = std::ptr::null_mut();
        a.expect_ok("deserialize", a.deserialize(&good, &mut st))?;
        if serialized(&a, st)? != good {
            return Err("serializing the deserialized state gives other bytes".into());
        }
        a.expect_ok("set", a.set_state(st))?;
        a.free_state(&mut st);
        a.t = t_mid;
        compare(&reference, &a.run_scenario(CONTINUE, 0)?)
    });

    t.case("the good buffer restores and continues bit-identically (new instance)", || {
        let mut c = fmu.instantiate("fresh");
        let mut st: FmuState = std::ptr::null_mut();
        c.expect_ok("deserialize", c.deserialize(&good, &mut st))?;
        c.expect_ok("set", c.set_state(st))?;
        c.free_state(&mut st);
        c.t = t_mid;
        compare(&reference, &c.run_scenario(CONTINUE, 0)?)
    });

    println!("REPORT state buffers: {} bytes, tried {tried}, refused {refusals}, accepted {accepted}", good.len());
    t
}

fn serialized(inst: &Inst, st: FmuState) -> Result<Vec<u8>, String> {
    let mut size = 0;
    inst.expect_ok("size", inst.state_size(st, &mut size))?;
    let mut bytes = vec![0u8; size];
    inst.expect_ok("serialize", inst.serialize(st, &mut bytes))?;
    Ok(bytes)
}

fn compare(reference: &[Vec<u64>], run: &[Vec<u64>]) -> Result<(), String> {
    match reference.iter().zip(run).position(|(a, b)| a != b) {
        None if reference.len() == run.len() => Ok(()),
        None => Err("different lengths".into()),
        Some(k) => Err(format!("outputs differ after step {} of the continuation", k + 1)),
    }
}
