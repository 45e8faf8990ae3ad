//! Concurrency, for every FMU in dist/: 8 instances on 8 threads, each running a 2 s scenario
//! (`FMI_CONCURRENCY_SECONDS`; its own input variant), give outputs bit-identical to the same 8 runs one after another.
//! FMI 2.0 allows concurrent calls on different instances; the FMUs keep no global state.
//! Each FMU runs in a child process.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::sync::Barrier;

use fmi_robustness::{Fmu, State, Tally};

#[test]
fn concurrency() {
    fmi_robustness::per_fmu_in_children("concurrency", "concurrency", run);
}

const THREADS: usize = 8;

/// Simulated seconds per run: `FMI_CONCURRENCY_SECONDS` (default 2; scripts/memcheck.sh runs
/// this test under helgrind with less).
fn seconds() -> f64 {
    std::env::var("FMI_CONCURRENCY_SECONDS").ok().and_then(|v| v.parse().ok()).unwrap_or(2.0)
}

fn scenario(fmu: &Fmu, variant: usize, barrier: Option<&Barrier>) -> Result<Vec<Vec<u64>>, String> {
    let steps = ((seconds() / fmu.md.step_size).round() as usize).max(1);
    let mut inst = fmu.instantiate(&format!("thread{variant}"));
    inst.drive(State::StepComplete)?;
    if let Some(b) = barrier {
        b.wait();
    }
    inst.run_scenario(steps, variant)
}

fn run(fmu: &Fmu, _other: Option<&Fmu>) -> Tally {
    let mut t = Tally::default();
    let sequential: Vec<Result<Vec<Vec<u64>>, String>> = (0..THREADS).map(|k| scenario(fmu, k, None)).collect();
    let barrier = Barrier::new(THREADS);
    let concurrent: Vec<Result<Vec<Vec<u64>>, String>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|k| {
                let barrier = &barrier;
                s.spawn(move || scenario(fmu, k, Some(barrier)))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err("thread panicked".into()))).collect()
    });
    let mut values = 0usize;
    for (k, (a, b)) in sequential.iter().zip(&concurrent).enumerate() {
        t.case(&format!("instance {k}: concurrent run equals sequential run"), || {
            let (a, b) = (a.as_ref()?, b.as_ref()?);
            values += a.iter().map(Vec::len).sum::<usize>();
            match a.iter().zip(b).position(|(x, y)| x != y) {
                None if a.len() == b.len() => Ok(()),
                None => Err("different lengths".into()),
                Some(step) => Err(format!("outputs differ after step {}", step + 1)),
            }
        });
    }
    println!("REPORT concurrency: {THREADS} threads x {} s, {values} output values compared bit for bit", seconds());
    t
}
