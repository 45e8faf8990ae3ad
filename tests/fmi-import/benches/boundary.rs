//! What a master pays per FMI call: `fmi2DoStep`, `fmi2SetReal` of the full
//! input vector and `fmi2GetReal` of the full output vector of every packaged
//! FMU, through the exported C ABI of the `.so` in `dist/` (loaded by the
//! `fmi` importer crate), next to the same step through the pure Rust
//! instance logic (no C boundary), and the memory of one instance (bytes of the instance
//! value, heap it holds after initialization, allocations per doStep). Numbers only — run with
//! `cargo bench -p fmi-import-test --bench boundary` after packaging; on a
//! shared machine compare the ratios of one run. Last, issue 26's ratio in time: one closed-loop
//! step of `quadsim run` (the 30 s rotor-loss job, plant + QuadPID at 1 ms, no record) against the
//! two FMUs' own `fmi2DoStep` at 1 ms measured just before it in this process.

use std::time::Instant;

use fmi::fmi2::schema::Causality;
use fmi_import_test::{Kind, Slave, load};
use fmi2_testkit::CountingAllocator;
use packaging::{Fmu, ModelInstance};

// Counts this process's own allocations (the pure-Rust instances below; the `.so` files have
// their own allocator and are not seen).
#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// Hover thrust per rotor of the default plant, as a normalised command (m g / (4 T_max)).
const HOVER_CMD: f64 = 1.776 * 9.81 / 38.0;

fn ns(start: Instant, n: usize) -> f64 {
    start.elapsed().as_secs_f64() / n as f64 * 1e9
}

/// ns per doStep(h), per setReal(all Real inputs), per getReal(all Real outputs).
fn c_abi(name: &str, h: f64, steps: usize) -> (f64, f64, f64, usize, usize) {
    let mut s = Slave::instantiate(load(name), &format!("{name}_bench")).expect("instantiate");
    let inputs: Vec<u32> = s.names(&Causality::Input, Kind::Real).iter().map(|n| s.vars()[n].vr).collect();
    let outputs: Vec<u32> = s.names(&Causality::Output, Kind::Real).iter().map(|n| s.vars()[n].vr).collect();
    s.setup_and_enter_init(0.0, None).unwrap();
    if name == packaging::plant().identifier {
        s.set_real_array("motor_cmd", [HOVER_CMD; 4]).unwrap();
    }
    s.exit_init().unwrap();
    let mut values = vec![0.0; inputs.len()];
    s.get_reals_by_vr(&inputs, &mut values).unwrap_or(());
    let mut out = vec![0.0; outputs.len()];
    let mut t = 0.0;
    let start = Instant::now();
    for _ in 0..steps {
        s.do_step(t, h).unwrap();
        t += h;
    }
    let step = ns(start, steps);
    let start = Instant::now();
    for _ in 0..steps {
        s.set_reals_by_vr(&inputs, &values).unwrap();
    }
    let set = ns(start, steps);
    let start = Instant::now();
    for _ in 0..steps {
        s.get_reals_by_vr(&outputs, &mut out).unwrap();
    }
    let get = ns(start, steps);
    (step, set, get, inputs.len(), outputs.len())
}

/// A registry instance initialised at t = 0 (the plant at hover thrust), logging off.
fn ready(fmu: &Fmu) -> Box<dyn ModelInstance> {
    let mut m = fmu.instance();
    if fmu.kind == packaging::Kind::Plant {
        for k in 1..=4 {
            m.set(&format!("motor_cmd[{k}]"), HOVER_CMD);
        }
    }
    m.init(0.0);
    m.quiet();
    m
}

/// ns per doStep(h) through the instance logic, no C boundary.
fn pure(fmu: &Fmu, h: f64, steps: usize) -> f64 {
    let mut m = ready(fmu);
    let mut t = 0.0;
    let start = Instant::now();
    for _ in 0..steps {
        m.do_step(t, h);
        t += h;
    }
    ns(start, steps)
}

/// Bytes per instance: the instance value itself plus the heap it holds after initialization
/// (variable store, names, rule bases, filters), and the allocations of 1000 doSteps.
fn memory(fmu: &Fmu) -> (usize, isize, usize) {
    let before = ALLOCATOR.live_bytes();
    let mut m = ready(fmu);
    let heap = ALLOCATOR.live_bytes() - before;
    let inline = m.instance_bytes();
    let n = ALLOCATOR.allocations();
    let mut t = 0.0;
    for _ in 0..1000 {
        m.do_step(t, 0.001);
        t += 0.001;
    }
    (inline, heap, ALLOCATOR.allocations() - n)
}

fn main() {
    println!("nproc = {}", std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0));
    println!(
        "{:<18} {:>6} {:>12} {:>12} {:>8} {:>18} {:>18}",
        "FMU", "h (s)", "C doStep ns", "Rust ns", "C/Rust", "setReal(all) ns", "getReal(all) ns"
    );
    let fmus = packaging::fmus();
    for fmu in &fmus {
        let name = fmu.identifier;
        for h in [0.001, 0.01] {
            let steps = if h < 0.005 { 100_000 } else { 20_000 };
            let (step, set, get, ni, no) = c_abi(name, h, steps);
            let rust = pure(fmu, h, steps);
            println!(
                "{name:<18} {h:>6} {step:>12.0} {rust:>12.0} {:>8.2} {:>11.0} ({ni:>2} in) {:>11.0} ({no:>2} out)",
                step / rust,
                set,
                get
            );
        }
    }
    println!();
    closed_loop_ratio();
    println!();
    println!("{:<18} {:>16} {:>16} {:>24}", "FMU", "instance bytes", "heap bytes", "allocations / 1000 doSteps");
    for fmu in &fmus {
        let name = fmu.identifier;
        let (inline, heap, allocs) = memory(fmu);
        println!("{name:<18} {inline:>16} {heap:>16} {allocs:>24}");
    }
}

/// Issue 26's target in time: ns per closed-loop step of the native runner (`quadsim::run`, in
/// this process, the FMUs of dist/: the best of 5 runs of the 30 000 steps less the best of 5 of
/// the same job for 0.01 s, per step) over the sum of the plant's and QuadPID's own `fmi2DoStep`
/// at 1 ms (best of 5 runs of 100 000 calls, interleaved with them).
fn closed_loop_ratio() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dist = root.join("dist");
    let scenario = quadsim::Scenario::load(&root.join("scenarios/rotor_loss_12s.json")).expect("the job's scenario");
    let plant = quadsim::Fmu::load(&dist.join("QuadrotorPlant.fmu")).expect("dist/QuadrotorPlant.fmu");
    let controller = quadsim::Fmu::load(&dist.join("QuadPID.fmu")).expect("dist/QuadPID.fmu");
    // The run's wall_s includes instantiation and initialization: the same job for 0.01 s is
    // subtracted (as benches/profile.py does with instructions).
    let short = quadsim::Scenario { duration: 0.01, ..scenario.clone() };
    let fly = |s: &quadsim::Scenario| {
        let r = quadsim::run(s, &plant, &controller, quadsim::Options::default()).expect("the job runs");
        (r.wall_s, r.steps)
    };
    let (mut long_s, mut short_s, mut plant_ns, mut ctrl_ns) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let (mut long_n, mut short_n) = (0, 0);
    for _ in 0..5 {
        plant_ns = plant_ns.min(c_abi(packaging::plant().identifier, 0.001, 100_000).0);
        ctrl_ns = ctrl_ns.min(c_abi("QuadPID", 0.001, 100_000).0);
        let (w, n) = fly(&scenario);
        (long_s, long_n) = (long_s.min(w), n);
        let (w, n) = fly(&short);
        (short_s, short_n) = (short_s.min(w), n);
    }
    let loop_ns = (long_s - short_s) / (long_n - short_n) as f64 * 1e9;
    println!(
        "closed loop (quadsim::run, rotor_loss_12s, plant + QuadPID, 1 ms): {loop_ns:.0} ns per step; plant doStep \
         {plant_ns:.0} ns + QuadPID doStep {ctrl_ns:.0} ns = {:.0} ns; ratio {:.2} (issue 26: <= 1.5)",
        plant_ns + ctrl_ns,
        loop_ns / (plant_ns + ctrl_ns)
    );
}
