//! `fis-eval`: evaluate a MATLAB `.fis` Mamdani system from the command line.
//!
//! ```text
//! fis-eval [OPTIONS] FILE.fis [x1 x2 ...]
//! ```
//!
//! With input values: prints the outputs on one line, separated by spaces.
//! With `--grid N`: CSV of an N-per-input grid over the input ranges.
//! Otherwise: reads input rows (numbers separated by spaces or commas) from
//! standard input and writes CSV. Numbers are printed in Rust's shortest
//! round-trip form, so a reader gets the exact f64. Warnings (inputs out of
//! range, outputs set to mid-range because no rule fired) go to stderr.

#![forbid(unsafe_code)]

use fuzzy::{AggMethod, AndMethod, DefuzzMethod, Engine, Fis, ImpMethod, Mode, Options, OrMethod, Scratch};
use std::io::{BufRead, BufWriter, Write};
use std::process::ExitCode;

const USAGE: &str = "\
usage: fis-eval [OPTIONS] FILE.fis [x1 x2 ...]

Evaluates a Mamdani .fis system. With input values, prints the outputs.
With --grid N, writes CSV over an N-per-input grid of the input ranges.
Otherwise reads input rows from stdin (numbers separated by spaces or commas)
and writes CSV (header: input names, then output names).

options:
  --mode exact|matlab|octave   defuzzification mode (default matlab)
  --points N                   output samples in matlab/octave mode (default 101)
  --fallback-points N          samples of the exact-mode fallback (default 20001)
  --defuzz METHOD              override DefuzzMethod: centroid bisector mom som lom
  --and min|prod               override AndMethod
  --or max|probor              override OrMethod
  --imp min|prod               override ImpMethod
  --agg max|sum|probor         override AggMethod
  --grid N                     grid mode (N >= 2 points per input)
  --flags                      CSV: add columns out_of_range and no_rule_fired (0/1)
  --write                      print the system as a .fis file (round trip) and exit
  -h, --help                   this text";

struct Args {
    file: String,
    values: Vec<f64>,
    options: Options,
    defuzz: Option<DefuzzMethod>,
    and: Option<AndMethod>,
    or: Option<OrMethod>,
    imp: Option<ImpMethod>,
    agg: Option<AggMethod>,
    grid: Option<usize>,
    flags: bool,
    write: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut a = Args {
        file: String::new(),
        values: Vec::new(),
        options: Options::default(),
        defuzz: None,
        and: None,
        or: None,
        imp: None,
        agg: None,
        grid: None,
        flags: false,
        write: false,
    };
    let mut file = None;
    fn value(it: &mut impl Iterator<Item = String>, flag: &str) -> Result<String, String> {
        it.next().ok_or_else(|| format!("{flag} needs a value"))
    }
    fn named<T>(v: String, flag: &str, f: fn(&str) -> Option<T>) -> Result<T, String> {
        f(&v).ok_or_else(|| format!("{flag}: unknown value '{v}'"))
    }
    fn count(v: String, flag: &str) -> Result<usize, String> {
        v.parse::<usize>()
            .ok()
            .filter(|&n| n >= 2)
            .ok_or_else(|| format!("{flag}: expected an integer >= 2, got '{v}'"))
    }
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => return Err(String::new()),
            "--mode" => a.options.mode = named(value(&mut it, &arg)?, &arg, Mode::from_name)?,
            "--points" => a.options.points = count(value(&mut it, &arg)?, &arg)?,
            "--fallback-points" => a.options.fallback_points = count(value(&mut it, &arg)?, &arg)?,
            "--defuzz" => a.defuzz = Some(named(value(&mut it, &arg)?, &arg, DefuzzMethod::from_name)?),
            "--and" => a.and = Some(named(value(&mut it, &arg)?, &arg, AndMethod::from_name)?),
            "--or" => a.or = Some(named(value(&mut it, &arg)?, &arg, OrMethod::from_name)?),
            "--imp" => a.imp = Some(named(value(&mut it, &arg)?, &arg, ImpMethod::from_name)?),
            "--agg" => a.agg = Some(named(value(&mut it, &arg)?, &arg, AggMethod::from_name)?),
            "--grid" => a.grid = Some(count(value(&mut it, &arg)?, &arg)?),
            "--flags" => a.flags = true,
            "--write" => a.write = true,
            _ if file.is_none() && !(arg.starts_with("--") && arg.len() > 2) => file = Some(arg),
            _ if file.is_some() => {
                a.values.push(arg.parse::<f64>().map_err(|_| format!("not a number or option: '{arg}'"))?)
            }
            _ => return Err(format!("unknown option '{arg}'")),
        }
    }
    a.file = file.ok_or("missing FILE.fis")?;
    Ok(a)
}

struct Runner<'a> {
    engine: &'a Engine,
    scratch: Scratch,
    out: Vec<f64>,
    rows_out_of_range: usize,
    outputs_mid_range: usize,
}

impl Runner<'_> {
    fn row(&mut self, w: &mut impl Write, x: &[f64], flags: bool) -> Result<(), String> {
        let st = self.engine.evaluate(x, &mut self.out, &mut self.scratch).map_err(|e| e.to_string())?;
        self.rows_out_of_range += usize::from(st.input_out_of_range);
        self.outputs_mid_range += (0..self.out.len()).filter(|&o| self.scratch.no_rule_fired(o)).count();
        let cells: Vec<String> = x.iter().chain(self.out.iter()).map(|v| format!("{v:?}")).collect();
        let mut line = cells.join(",");
        if flags {
            line.push_str(&format!(",{},{}", u8::from(st.input_out_of_range), u8::from(st.no_rule_fired)));
        }
        writeln!(w, "{line}").map_err(|e| e.to_string())
    }
}

/// The command line, argument by argument (about 110 lines: each option's parsing and its
/// error message side by side, as the usage text lists them).
fn run() -> Result<(), (u8, String)> {
    let args = parse_args().map_err(|e| (2, e))?;
    let mut fis = Fis::from_path(&args.file).map_err(|e| (1, e.to_string()))?;
    if args.write {
        print!("{}", fis.to_fis_string().map_err(|e| (1, e.to_string()))?);
        return Ok(());
    }
    if let Some(d) = args.defuzz {
        fis.defuzz_method = d;
    }
    if let Some(m) = args.and {
        fis.and_method = m;
    }
    if let Some(m) = args.or {
        fis.or_method = m;
    }
    if let Some(m) = args.imp {
        fis.imp_method = m;
    }
    if let Some(m) = args.agg {
        fis.agg_method = m;
    }
    let engine = Engine::new(fis, args.options).map_err(|e| (1, e.to_string()))?;
    let n_in = engine.num_inputs();
    let mut r = Runner {
        engine: &engine,
        scratch: engine.scratch(),
        out: vec![0.0; engine.num_outputs()],
        rows_out_of_range: 0,
        outputs_mid_range: 0,
    };
    let fail = |e: String| (1, e);
    if !args.values.is_empty() {
        if args.values.len() != n_in {
            return Err((2, format!("{} input values given, the system has {n_in} inputs", args.values.len())));
        }
        engine.evaluate(&args.values, &mut r.out, &mut r.scratch).map_err(|e| (1, e.to_string()))?;
        let cells: Vec<String> = r.out.iter().map(|v| format!("{v:?}")).collect();
        println!("{}", cells.join(" "));
        for i in 0..n_in {
            if r.scratch.input_out_of_range(i) {
                let v = &engine.fis().inputs[i];
                eprintln!(
                    "warning: input {} ('{}') = {} is outside its range {:?}",
                    i + 1,
                    v.name,
                    args.values[i],
                    v.range
                );
            }
        }
        for o in 0..engine.num_outputs() {
            if r.scratch.no_rule_fired(o) {
                eprintln!("warning: no rule fired for output {}; set to the middle of its range", o + 1);
            }
        }
        return Ok(());
    }
    let stdout = std::io::stdout();
    let mut w = BufWriter::new(stdout.lock());
    let fis = engine.fis();
    let mut header: Vec<String> = fis.inputs.iter().chain(fis.outputs.iter()).map(|v| v.name.clone()).collect();
    if args.flags {
        header.push("out_of_range".into());
        header.push("no_rule_fired".into());
    }
    writeln!(w, "{}", header.join(",")).map_err(|e| fail(e.to_string()))?;
    if let Some(n) = args.grid {
        let total =
            n.checked_pow(n_in as u32).filter(|&t| t <= 100_000_000).ok_or((2, "grid too large".to_string()))?;
        let mut x = vec![0.0; n_in];
        for idx in 0..total {
            let mut k = idx;
            for (i, v) in fis.inputs.iter().enumerate().rev() {
                let j = k % n;
                k /= n;
                let [lo, hi] = v.range;
                x[i] = if j == n - 1 { hi } else { lo + j as f64 * (hi - lo) / (n - 1) as f64 };
            }
            r.row(&mut w, &x, args.flags).map_err(fail)?;
        }
    } else {
        let stdin = std::io::stdin();
        for (ln, line) in stdin.lock().lines().enumerate() {
            let line = line.map_err(|e| fail(e.to_string()))?;
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let x: Vec<f64> = t
                .split(|c: char| c.is_whitespace() || c == ',')
                .filter(|p| !p.is_empty())
                .map(|p| p.parse::<f64>().map_err(|_| (2, format!("stdin line {}: not a number: '{p}'", ln + 1))))
                .collect::<Result<_, _>>()?;
            if x.len() != n_in {
                return Err((2, format!("stdin line {}: {} values, the system has {n_in} inputs", ln + 1, x.len())));
            }
            r.row(&mut w, &x, args.flags).map_err(fail)?;
        }
    }
    w.flush().map_err(|e| fail(e.to_string()))?;
    if r.rows_out_of_range > 0 {
        eprintln!("warning: {} rows had inputs outside their ranges (evaluated as given)", r.rows_out_of_range);
    }
    if r.outputs_mid_range > 0 {
        eprintln!("warning: {} outputs set to the middle of their range (no rule fired)", r.outputs_mid_range);
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, msg)) => {
            if msg.is_empty() {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            eprintln!("fis-eval: {msg}");
            if code == 2 {
                eprintln!("{USAGE}");
            }
            ExitCode::from(code)
        }
    }
}
