//! Instance lifecycles, for every FMU in dist/: `FMI_ROBUSTNESS_CYCLES` (default 10 000)
//! instantiate -> initialize -> step -> free cycles, each leaving FMU states live for
//! fmi2FreeInstance to free (one from fmi2GetFMUstate, one from fmi2DeSerializeFMUstate), every
//! other one ending with fmi2Terminate before fmi2FreeInstance and the rest freed straight from
//! StepComplete, every 10th with an fmi2Reset and a second start. Every instance gets the
//! unzipped FMU's resource location, so the fuzzy controllers read their `.fis` rule bases at
//! each instantiation. And `FMI_ROBUSTNESS_RELOADS` (default 50) times per FMU: unzip, dlopen,
//! one instance run and freed, dlclose, delete. In one process, no children:
//! scripts/memcheck.sh runs this test under valgrind (smaller counts), which reports any leak or
//! invalid access.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use fmi_robustness::{Fmu, FmuState, State};

fn reloads() -> usize {
    std::env::var("FMI_ROBUSTNESS_RELOADS").ok().and_then(|v| v.parse().ok()).unwrap_or(50)
}

fn cycles() -> usize {
    std::env::var("FMI_ROBUSTNESS_CYCLES").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000)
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
    if k.is_multiple_of(2) {
        inst.expect_ok("fmi2Terminate", inst.terminate())?;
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

/// The library loaded and unloaded again and again, with an instance each time: whatever the
/// FMU allocates per load (its statics, thread-locals) must not pile up or leak.
#[test]
fn library_load_unload() {
    let n = reloads();
    let mut failures = Vec::new();
    for path in fmi_robustness::fmu_paths() {
        let mut done = 0;
        let mut name = String::new();
        for k in 0..n {
            // Unzip + dlopen; dropped at the end of the iteration: dlclose, then the folder.
            let fmu = Fmu::load(&path);
            name = fmu.name().to_string();
            let result = (|| {
                let mut inst = fmu.instantiate(&format!("reload{k}"));
                inst.drive(State::StepComplete)?;
                inst.run_scenario(2, k % 8)?;
                inst.free();
                Ok::<(), String>(())
            })();
            match result {
                Ok(()) => done += 1,
                Err(e) => failures.push(format!("{name} load {k}: {e}")),
            }
        }
        println!("{name:<20} library loads: {done}/{n} dlopen/instance/dlclose");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
