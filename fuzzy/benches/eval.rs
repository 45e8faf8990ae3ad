//! `cargo bench -p fuzzy`: nanoseconds per evaluation (numbers, not a test).
//!
//! Prints one line per system and mode:
//! `bench <system> <mode> <ns> ns/eval`
//! which `fuzzy/bench/compare.py` parses.

use fuzzy::{Engine, Fis, Mode, Options};
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

fn inputs(fis: &Fis, n: usize) -> Vec<f64> {
    // Deterministic points spread over the input ranges (golden-ratio sequence).
    let mut v = Vec::with_capacity(n * fis.inputs.len());
    for k in 0..n {
        for (i, var) in fis.inputs.iter().enumerate() {
            let t = ((k as f64 + 1.0) * (0.618_033_988_749_895 + 0.1 * i as f64)).fract();
            v.push(var.range[0] + t * (var.range[1] - var.range[0]));
        }
    }
    v
}

fn bench(name: &str, mode: Mode) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("data").join(name);
    let fis = Fis::from_path(&path).expect("read .fis");
    let n_in = fis.inputs.len();
    let xs = inputs(&fis, 1024);
    let engine = Engine::new(fis, Options::with_mode(mode)).expect("engine");
    let mut scratch = engine.scratch();
    let mut out = vec![0.0; engine.num_outputs()];
    let mut run = |iters: usize| {
        let t = Instant::now();
        for k in 0..iters {
            let x = &xs[(k % 1024) * n_in..(k % 1024 + 1) * n_in];
            engine.evaluate(black_box(x), &mut out, &mut scratch).expect("evaluate");
            black_box(&out);
        }
        t.elapsed()
    };
    // Calibrate to about 0.3 s per sample, then take the best of 5 samples
    // (least disturbed by other load on the machine).
    let mut iters = 1000;
    while run(iters) < Duration::from_millis(30) {
        iters *= 2;
    }
    iters *= 10;
    let best = (0..5).map(|_| run(iters)).min().expect("samples");
    let ns = best.as_secs_f64() * 1e9 / iters as f64;
    let mode = format!("{mode:?}").to_lowercase();
    println!("bench {name} {mode} {ns:.1} ns/eval");
}

fn main() {
    for name in ["gain_scheduler.fis", "mixed.fis"] {
        for mode in [Mode::Exact, Mode::Matlab, Mode::Octave] {
            bench(name, mode);
        }
    }
}
