//! The runner's stepping loop allocates nothing: a run of 2 s and a run of 4 s of the same
//! scenario make the same number of heap allocations (everything is reserved before the loop),
//! with every FMU in dist/ as the controller.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use quadsim::{Fmu, Options, Scenario};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract for `alloc` is passed on as it is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout (above).
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as for `dealloc`; the caller's contract for `realloc` is passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn dist() -> std::path::PathBuf {
    match std::env::var_os("QUAD_FMU_DIR") {
        Some(d) if !d.is_empty() => d.into(),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist"),
    }
}

#[test]
fn the_stepping_loop_allocates_nothing() {
    let dir = dist();
    let plant = Fmu::load(&dir.join("QuadrotorPlant.fmu")).expect("dist/: run `cargo run --release -p packaging`");
    let scenario_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/rotor_loss_12s.json");
    let mut s = Scenario::load(&scenario_file).unwrap();
    // The fault inside both runs, so its event is applied in the loop too.
    s.faults[0].time = 0.5;
    for id in ["QuadPID", "QuadFuzzyPID", "QuadMamdani", "QuadKalmanPID", "QuadAdaptiveFuzzy", "QuadFaultTolerant"] {
        let controller = Fmu::load(&dir.join(format!("{id}.fmu"))).unwrap();
        let mut count = |duration: f64| {
            s.duration = duration;
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            let r = quadsim::run(&s, &plant, &controller, Options::default()).unwrap();
            assert_eq!(r.stop_reason, "");
            (ALLOCATIONS.load(Ordering::Relaxed) - before, r.steps)
        };
        let (short, short_steps) = count(2.0);
        let (long, long_steps) = count(4.0);
        assert_eq!(long_steps, 2 * short_steps);
        assert_eq!(long, short, "{id}: {} more allocations for {} more steps", long - short, long_steps - short_steps);
    }
}
