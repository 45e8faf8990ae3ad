//! Instance lifecycles, for every FMU in dist/: `FMI_ROBUSTNESS_CYCLES` (default 200)
//! instantiate -> initialize -> step -> free cycles, each leaving FMU states live for
//! fmi2FreeInstance to free (one from fmi2GetFMUstate, one from fmi2DeSerializeFMUstate), every
//! 10th with an fmi2Reset and a second start. In one process, no children: scripts/memcheck.sh
//! runs this test under valgrind, which reports any leak or invalid access.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use fmi_robustness::{Fmu, FmuState, State};

fn cycles() -> usize {
    std::env::var("FMI_ROBUSTNESS_CYCLES").ok().and_then(|v| v.parse().ok()).unwrap_or(200)
}

fn cycle(fmu: &Fmu, k: usize) -> Result<(), String> {
    let mut inst = fmu.instantiate(&format!("cycle{k}"));
    inst.drive(State::StepComplete)?;
    inst.run_scenario(2, k % 8)?;
    if fmu.md.can_get_and_set_fmu_state {
        let mut st: FmuState = std::ptr::null_mut();
        inst.expect_ok("fmi2GetFMUstate", inst.get_state(&mut st))?;
        if fmu.md.can_serialize_fmu_state {
            let bytes = inst.snapshot_bytes()?;
            let mut copy: FmuState = std::ptr::null_mut();
            inst.expect_ok("fmi2DeSerializeFMUstate", inst.deserialize(&bytes, &mut copy))?;
            // A refused buffer must not leak what it allocated either.
            let _ = inst.deserialize(&bytes[..bytes.len() / 2], &mut std::ptr::null_mut());
        }
        // Both states stay live: fmi2FreeInstance must free them.
    }
    if k.is_multiple_of(10) {
        let s = inst.reset();
        inst.expect_ok("fmi2Reset", s)?;
        inst.drive(State::StepComplete)?;
        inst.run_scenario(1, 0)?;
    }
    inst.free();
    Ok(())
}

#[test]
fn lifecycle_cycles() {
    let n = cycles();
    let fmus = Fmu::load_all();
    let mut failures = Vec::new();
    for fmu in &fmus {
        let mut done = 0;
        for k in 0..n {
            match cycle(fmu, k) {
                Ok(()) => done += 1,
                Err(e) => failures.push(format!("{} cycle {k}: {e}", fmu.name())),
            }
        }
        println!("{:<20} lifecycle: {done}/{n} cycles", fmu.name());
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
