//! The runner's stepping loop allocates nothing: a run of 2 s and a run of 4 s of the same
//! scenario make the same number of heap allocations (everything is reserved before the loop),
//! with every controller of dist/fmus.json, for a held reference with a fault event inside the
//! runs and for a steps reference (set points sorted once, before the loop), recording nothing
//! but the metrics (the batch, `run --no-csv`) and everything (`run`).

use std::path::Path;

use fmi2_testkit::CountingAllocator;
use quadsim::{Fmu, Options, Scenario};

mod common;
use common::dist;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn scenario(file: &str) -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios").join(file)).unwrap()
}

#[test]
fn the_stepping_loop_allocates_nothing() {
    let dir = dist();
    let plant = Fmu::load(&dir.join("QuadrotorPlant.fmu")).expect("dist/: run `cargo run --release -p packaging`");
    let mut hold = scenario("rotor_loss_12s.json");
    // The fault inside both runs, so its event is applied in the loop too.
    hold.faults[0].time = 0.5;
    // A steps reference (set points at 0 and 1 s) with a wind gust event at 1.5 s.
    let steps = scenario("x_step_5m_wind.json");
    assert!(matches!(steps.reference, quadsim::scenario::Reference::Steps { .. }));
    let mut steps = steps;
    steps.faults[0].time = 1.5;
    let controllers: Vec<_> = quadsim::registry(&dir).unwrap().into_iter().filter(|e| e.kind == "controller").collect();
    assert!(controllers.len() >= 6, "dist/fmus.json lists {} controllers", controllers.len());
    for entry in controllers {
        let id = &entry.identifier;
        let controller = Fmu::load(&dir.join(&entry.file)).unwrap();
        for (what, s) in [("hold", &mut hold), ("steps", &mut steps)] {
            for record_all in [false, true] {
                let mut count = |duration: f64| {
                    s.duration = duration;
                    let before = ALLOCATOR.allocations();
                    let r = quadsim::run(
                        s,
                        &plant,
                        &controller,
                        Options { progress: false, record_all, ..Options::default() },
                    )
                    .unwrap();
                    assert_eq!(r.stop_reason, "");
                    assert!(r.metrics.is_some(), "{id}, {what}: scored");
                    (ALLOCATOR.allocations() - before, r.steps)
                };
                let (short, short_steps) = count(2.0);
                let (long, long_steps) = count(4.0);
                assert_eq!(long_steps, 2 * short_steps);
                assert_eq!(
                    long,
                    short,
                    "{id}, {what} reference, record_all {record_all}: {} more allocations for {} more steps",
                    long - short,
                    long_steps - short_steps
                );
            }
        }
    }
}
