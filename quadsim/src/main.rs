//! `quadsim`: run a scenario file (or a campaign's batch of cases) against controller FMUs
//! through their C ABI, at the Python master's call sequence.
//!
//! ```sh
//! cargo build --release -p quadsim
//! target/release/quadsim run scenarios/rotor_loss_12s.json --controller dist/QuadFuzzyPID.fmu
//! target/release/quadsim batch cases.jsonl --jobs 2 > results.jsonl
//! ```

#![forbid(unsafe_code)]

use std::collections::{BTreeMap, HashMap};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError, mpsc};

use quadsim::fmu::Unpack;
use quadsim::{Fmu, Metrics, Options, Scenario};
use serde_json::json;

const USAGE: &str = "\
usage:
  quadsim run SCENARIO.json [--controller FMU] [--plant FMU] [--duration S] [--out DIR] [--no-csv] [--quiet]
              [--no-timing] [--dir DIR] [--origin NAME] [--mapping FILE] [--no-fmu-cache]
      Runs one scenario (a study file's \"compare\" variants, unless --controller is given). Writes
      OUT/<label>.csv (every recorded signal) and OUT/metrics.json (default OUT:
      studies/out/<scenario name>), prints one JSON line per run: scenario, label, controller,
      steps, simulated_s, wall_s, real_time_factor, stop_reason, metrics (--no-timing: without
      wall_s and real_time_factor, so equal runs print equal lines).
  quadsim batch CASES.jsonl [--plant FMU] [--jobs N] [--no-timing] [--quiet] [--mapping FILE] [--no-fmu-cache]
      Runs a campaign's cases: each input line is {\"id\": ..., \"scenario\": {...}} with the
      scenario inline (its \"controller\" names the FMU); prints one JSON line per case, in the
      order of the input: {\"id\", \"scenario\", \"controller\", \"steps\", \"simulated_s\", \"wall_s\",
      \"real_time_factor\", \"stop_reason\", \"metrics\"} or {\"id\", \"error\"} (--no-timing: without
      wall_s and real_time_factor). Flies the cases on N threads in this process (default: the
      number of cores), each with its own FMU instances; each FMU is loaded once for the whole
      batch. The output does not depend on N. A case line may carry \"mapping\" (a mapping file's
      contents), over --mapping.
  --mapping FILE: connect a controller with other names or conventions through a mapping file
      (bench/mappings/README.md); metrics include \"outcome\": survived, landed, lost or crashed.
  quadsim expand SCENARIO.json [--check] [--duration S] [--dir DIR] [--origin NAME]
      Checks a scenario (--check: only that) and prints what a master needs, as one JSON object: the scenario,
      \"time\" (the communication points), \"reference\" ([x, y, z, yaw] at each), \"plant_start_values\"
      ([name, value] in the order to set them), \"events\" ([time, [[input, value], ...]]) and
      \"variants\" (each study variant's label, controller, plant_start_values and
      controller_parameters). The Python package (quadfmu.scenario) asks this instead of
      expanding the file itself.
  quadsim metrics SCENARIO.json --csv RUN.csv [--duration S] [--dir DIR] [--origin NAME]
      Prints the metrics (as `run` writes them) of a run recorded in RUN.csv: a `time` column
      and at least position[1..3], position_ref[1..3], attitude[1..3], yaw_ref and crashed (0/1).
  quadsim feasible SCENARIO.json [--dir DIR] [--origin NAME]
  quadsim feasible --batch CASES.jsonl [--jobs N]
      The feasibility oracle's verdict (crates/feasibility) for the scenario's airframe (its preset and
      plant parameters) with the rotor effectiveness left after every scheduled rotor fault:
      {\"effectiveness\", \"verdict\": {\"feasible\", \"mode\", \"margin\", \"thrusts\", ...}}; --batch: one
      line {\"id\", \"effectiveness\", \"verdict\"} (or {\"id\", \"error\"}) per input line {\"id\", \"scenario\"},
      in input order. A scenario with rotor faults at two times also gets \"transient\": the lower bound
      on the altitude any law loses through the spin-up after the second (\"loss_m\", \"within_band\").
SCENARIO.json may be `-` (run, expand, metrics, feasible): the scenario on standard input, named NAME in
errors, a table reference's CSV relative to DIR (default: the working directory).
FMU arguments are paths, or file names in $QUAD_FMU_DIR (default: dist/).
FMUs are unpacked once into a cache and reused while their content is the same (keyed by the zip's
central directory and size): $QUADSIM_CACHE_DIR, else $XDG_CACHE_HOME/quadsim/fmus, else
~/.cache/quadsim/fmus (none set: no cache); entries are never modified, the least recently used
beyond 32 are removed.
--no-fmu-cache or QUADSIM_CACHE_DIR=off: each FMU unpacked into a temporary folder removed at exit
(as when the cache folder cannot be written, which one line on stderr says).";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("run") => run(&args[1..]),
        Some("batch") => batch(&args[1..]),
        Some("expand") => expand(&args[1..]),
        Some("metrics") => metrics(&args[1..]),
        Some("feasible") => feasible(&args[1..]),
        Some("-h" | "--help") => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        _ => Err(format!("expected a command\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadsim: {e}");
            ExitCode::from(2)
        }
    }
}

struct Flags {
    positional: Vec<String>,
    values: HashMap<String, String>,
    switches: Vec<String>,
}

fn parse_flags(args: &[String], with_value: &[&str], switches: &[&str]) -> Result<Flags, String> {
    let mut f = Flags { positional: Vec::new(), values: HashMap::new(), switches: Vec::new() };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if with_value.contains(&a.as_str()) {
            let v = it.next().ok_or_else(|| format!("{a} needs a value"))?;
            f.values.insert(a.clone(), v.clone());
        } else if switches.contains(&a.as_str()) {
            f.switches.push(a.clone());
        } else if a.starts_with("--") {
            return Err(format!("unknown option {a}\n{USAGE}"));
        } else {
            f.positional.push(a.clone());
        }
    }
    Ok(f)
}

fn run(args: &[String]) -> Result<(), String> {
    let f = parse_flags(
        args,
        &["--controller", "--plant", "--duration", "--out", "--dir", "--origin", "--mapping"],
        &["--no-csv", "--quiet", "--no-timing", "--no-fmu-cache"],
    )?;
    let unpack = unpack(&f);
    let s = read_scenario(&f)?;
    let mapping = f.values.get("--mapping").map(|m| quadsim::Mapping::load(Path::new(m))).transpose()?;
    let timing = !f.switches.iter().any(|s| s == "--no-timing");
    let plant_arg = f.values.get("--plant").cloned().unwrap_or_else(|| "QuadrotorPlant.fmu".into());
    let plant = Fmu::load_with(&quadsim::resolve_fmu(&plant_arg), &unpack).map_err(|e| e.to_string())?;
    // A study file's variants unless a controller is named (as studies/scenario.py does).
    let runs: Vec<(String, Scenario)> = match f.values.get("--controller") {
        Some(c) => vec![(String::new(), Scenario { controller: Some(c.clone()), compare: Vec::new(), ..s.clone() })],
        None if !s.compare.is_empty() => s.compare.iter().map(|v| (v.label.clone(), s.with_variant(v))).collect(),
        None => vec![(String::new(), s.clone())],
    };
    let quiet = f.switches.iter().any(|s| s == "--quiet");
    let out = f.values.get("--out").map(PathBuf::from).unwrap_or_else(|| Path::new("studies/out").join(&s.name));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut table = serde_json::Map::new();
    // Without the CSV nothing is recorded but the times: the run scores itself as it flies.
    let csv = !f.switches.iter().any(|s| s == "--no-csv");
    for (label, run) in &runs {
        let controller_arg = run.controller.clone().unwrap_or_else(|| "QuadPID.fmu".into());
        let controller = Fmu::load_with(&quadsim::resolve_fmu(&controller_arg), &unpack).map_err(|e| e.to_string())?;
        let record = quadsim::run(
            run,
            &plant,
            &controller,
            Options { progress: !quiet, record_all: csv, mapping: mapping.as_ref() },
        )
        .map_err(|e| e.to_string())?;
        let metrics = record.metrics.clone();
        let label = if label.is_empty() { record.controller.clone() } else { label.clone() };
        if csv {
            let csv = out.join(format!("{}.csv", label.replace([' ', '/'], "_")));
            remove_previous(&csv);
            quadsim::write_csv(&csv, &record).map_err(|e| format!("{}: {e}", csv.display()))?;
        }
        let mut line = summary(run, &record, metrics.as_ref(), timing);
        line["label"] = label.clone().into();
        println!("{line}");
        table.insert(label, serde_json::to_value(&metrics).expect("plain data"));
    }
    let doc = json!({"scenario": s.name, "paper": s.paper, "metrics": table});
    let mpath = out.join("metrics.json");
    remove_previous(&mpath);
    std::fs::write(&mpath, serde_json::to_string_pretty(&doc).expect("plain data"))
        .map_err(|e| format!("{}: {e}", mpath.display()))?;
    Ok(())
}

/// Removes a previous run's output file (a regular file; a symbolic link is written through) before
/// it is written again: truncating a file that holds data makes ext4 write that data out first
/// (`auto_da_alloc`), 2 to 4 ms for the 616 bytes of metrics.json on a busy disk, where creating
/// it anew takes 0.2 ms. The bytes written are the same.
fn remove_previous(path: &Path) {
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        let _ = std::fs::remove_file(path);
    }
}

/// Where FMUs are unpacked: the cache of the environment, or temporary folders (--no-fmu-cache).
fn unpack(f: &Flags) -> Unpack {
    if f.switches.iter().any(|s| s == "--no-fmu-cache") { Unpack::Temp } else { Unpack::from_env() }
}

/// The longest grid `expand` writes (points): 10^7, a day at 10 ms steps.
const MAX_EXPANDED_POINTS: f64 = 1e7;

/// The scenario of `run`, `expand` and `metrics`: a file, or `-` for standard input.
fn read_scenario(f: &Flags) -> Result<Scenario, String> {
    let [file] = f.positional.as_slice() else {
        return Err(format!("expects one scenario file (or -)\n{USAGE}"));
    };
    let mut s = if file == "-" {
        let mut text = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut text).map_err(|e| format!("stdin: {e}"))?;
        let origin = f.values.get("--origin").map_or("-", String::as_str);
        let dir = f.values.get("--dir").map(PathBuf::from).unwrap_or_default();
        Scenario::from_slice(&text, origin, &dir).map_err(|e| e.to_string())?
    } else {
        Scenario::load(Path::new(file)).map_err(|e| e.to_string())?
    };
    if let Some(d) = f.values.get("--duration") {
        s.duration = d.parse().map_err(|_| format!("--duration {d}: not a number"))?;
    }
    Ok(s)
}

fn expand(args: &[String]) -> Result<(), String> {
    let f = parse_flags(args, &["--duration", "--dir", "--origin"], &["--check"])?;
    let s = read_scenario(&f)?;
    if f.switches.iter().any(|x| x == "--check") {
        return Ok(());
    }
    // The grid is as long as the run; refuse one no master could fly rather than exhaust memory.
    let points = s.duration / s.step;
    if points > MAX_EXPANDED_POINTS {
        return Err(format!(
            "{}: duration {} s at step {} s is {points:.3e} communication points, more than the {MAX_EXPANDED_POINTS:e} \
             `expand` writes out",
            f.positional[0], s.duration, s.step
        ));
    }
    let time = s.time_grid();
    let reference: Vec<[f64; 4]> = time.iter().map(|&t| s.reference_at(t)).collect();
    let pairs = |v: Vec<(String, quadsim::scenario::StartValue)>| -> Vec<serde_json::Value> {
        v.into_iter().map(|(n, x)| json!([n, x])).collect()
    };
    let variants: Vec<serde_json::Value> = s
        .compare
        .iter()
        .map(|v| {
            let w = s.with_variant(v);
            json!({"label": v.label, "controller": v.controller, "plant_start_values": pairs(w.plant_start_values()),
                   "controller_parameters": w.controller_parameters})
        })
        .collect();
    let doc = json!({
        "scenario": s,
        "time": time,
        "reference": reference,
        "plant_start_values": pairs(s.plant_start_values()),
        "events": s.fault_events().into_iter().map(|(t, v)| json!([t, v])).collect::<Vec<_>>(),
        "variants": variants,
    });
    writeln!(std::io::stdout().lock(), "{doc}").map_err(|e| format!("stdout: {e}"))
}

fn metrics(args: &[String]) -> Result<(), String> {
    let f = parse_flags(args, &["--csv", "--duration", "--dir", "--origin"], &[])?;
    let s = read_scenario(&f)?;
    let csv = f.values.get("--csv").ok_or_else(|| format!("metrics needs --csv RUN.csv\n{USAGE}"))?;
    let record = read_record(Path::new(csv))?;
    let m = serde_json::to_string(&Metrics::of(&s, &record)).expect("plain data");
    writeln!(std::io::stdout().lock(), "{m}").map_err(|e| format!("stdout: {e}"))
}

fn feasible(args: &[String]) -> Result<(), String> {
    let f = parse_flags(args, &["--dir", "--origin", "--batch", "--jobs"], &[])?;
    let Some(file) = f.values.get("--batch") else {
        let s = read_scenario(&f)?;
        let mut v = quadsim::feasible::of(&s)?;
        v["scenario"] = s.name.clone().into();
        return writeln!(std::io::stdout().lock(), "{v}").map_err(|e| format!("stdout: {e}"));
    };
    let jobs = match f.values.get("--jobs") {
        Some(j) => j.parse::<usize>().ok().filter(|&n| n >= 1).ok_or_else(|| format!("--jobs {j}: not a count ≥ 1"))?,
        None => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
    };
    let text = if file == "-" {
        let mut t = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin().lock(), &mut t).map_err(|e| format!("stdin: {e}"))?;
        t
    } else {
        std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?
    };
    let lines: Vec<(usize, &str)> = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()).collect();
    let answers: Vec<Mutex<String>> = lines.iter().map(|_| Mutex::new(String::new())).collect();
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(lines.len()) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((n, line)) = lines.get(i) else { break };
                    let origin = format!("{file}: line {}", n + 1);
                    let answer = (|| -> Result<serde_json::Value, (serde_json::Value, String)> {
                        let mut v: serde_json::Value = serde_json::from_str(line)
                            .map_err(|e| (serde_json::Value::Null, format!("{origin}: not valid JSON ({e})")))?;
                        let id = v.get("id").cloned().unwrap_or(serde_json::Value::Null);
                        let sc = v
                            .get_mut("scenario")
                            .map(serde_json::Value::take)
                            .ok_or_else(|| (id.clone(), format!("{origin}: scenario: missing")))?;
                        let s = Scenario::from_value(sc, &format!("{origin}: scenario"), Path::new("."))
                            .map_err(|e| (id.clone(), e.to_string()))?;
                        let mut out = quadsim::feasible::of(&s).map_err(|e| (id.clone(), e))?;
                        out["id"] = id;
                        Ok(out)
                    })()
                    .unwrap_or_else(|(id, e)| json!({"id": id, "error": e}));
                    *answers[i].lock().unwrap_or_else(PoisonError::into_inner) = answer.to_string();
                }
            });
        }
    });
    let mut out = std::io::stdout().lock();
    for a in answers {
        writeln!(out, "{}", a.into_inner().unwrap_or_else(PoisonError::into_inner))
            .map_err(|e| format!("stdout: {e}"))?;
    }
    Ok(())
}

/// A run from its CSV (`time`, then one column per signal), as [`quadsim::write_csv`] writes it.
fn read_record(path: &Path) -> Result<quadsim::Record, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or_else(|| format!("{}: empty", path.display()))?.split(',').collect();
    if header.first() != Some(&"time") {
        return Err(format!("{}: the first column must be `time`", path.display()));
    }
    let mut time = Vec::new();
    let mut columns = vec![Vec::new(); header.len() - 1];
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != header.len() {
            return Err(format!(
                "{}: line {}: {} cells, the header has {}",
                path.display(),
                i + 2,
                cells.len(),
                header.len()
            ));
        }
        let number = |c: &str| {
            c.trim().parse::<f64>().map_err(|_| format!("{}: line {}: `{c}` is not a number", path.display(), i + 2))
        };
        time.push(number(cells[0])?);
        for (col, c) in columns.iter_mut().zip(&cells[1..]) {
            col.push(number(c)?);
        }
    }
    Ok(quadsim::Record::from_columns(
        String::new(),
        header[1..].iter().map(|n| n.to_string()).collect(),
        time,
        &columns,
    ))
}

/// One run's line; without `timing`, no wall_s and real_time_factor (the only fields that
/// differ between two runs of the same case).
fn summary(s: &Scenario, r: &quadsim::Record, m: Option<&Metrics>, timing: bool) -> serde_json::Value {
    let simulated = r.time.last().copied().unwrap_or(0.0);
    let mut line = json!({
        "scenario": s.name,
        "controller": r.controller,
        "steps": r.steps,
        "simulated_s": simulated,
        "wall_s": r.wall_s,
        "real_time_factor": simulated / r.wall_s,
        "stop_reason": r.stop_reason,
        "metrics": m,
    });
    if !timing {
        let map = line.as_object_mut().expect("an object");
        map.remove("wall_s");
        map.remove("real_time_factor");
    }
    line
}

/// The controller FMUs of a batch, each unpacked once and shared by the threads, and where they
/// are unpacked.
struct Controllers {
    loaded: Mutex<HashMap<String, Arc<Fmu>>>,
    unpack: Unpack,
}

fn batch(args: &[String]) -> Result<(), String> {
    let f = parse_flags(args, &["--plant", "--jobs", "--mapping"], &["--quiet", "--no-timing", "--no-fmu-cache"])?;
    let mapping = f.values.get("--mapping").map(|m| quadsim::Mapping::load(Path::new(m))).transpose()?;
    let [file] = f.positional.as_slice() else {
        return Err(format!("batch takes one cases file\n{USAGE}"));
    };
    let jobs = match f.values.get("--jobs") {
        Some(j) => j.parse::<usize>().ok().filter(|&n| n >= 1).ok_or_else(|| format!("--jobs {j}: not a count ≥ 1"))?,
        None => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
    };
    let timing = !f.switches.iter().any(|s| s == "--no-timing");
    let reader: Box<dyn BufRead> = if file == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        Box::new(std::io::BufReader::new(std::fs::File::open(file).map_err(|e| format!("{file}: {e}"))?))
    };
    // (origin, line) of every case, in input order.
    let mut cases = Vec::new();
    for (i, line) in reader.lines().enumerate() {
        let line = line.map_err(|e| format!("{file}: line {}: {e}", i + 1))?;
        if !line.trim().is_empty() {
            cases.push((format!("{file}: line {}", i + 1), line));
        }
    }
    let plant_arg = f.values.get("--plant").cloned().unwrap_or_else(|| "QuadrotorPlant.fmu".into());
    let unpack = unpack(&f);
    let plant = Fmu::load_with(&quadsim::resolve_fmu(&plant_arg), &unpack).map_err(|e| e.to_string())?;
    let controllers = Controllers { loaded: Mutex::new(HashMap::new()), unpack };

    // Workers take the next case and send its line back; this thread writes the lines in input
    // order as soon as each one's predecessors are out (a campaign resumes from what was written).
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, String)>();
    let stdout = std::io::stdout();
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(cases.len()) {
            let tx = tx.clone();
            let (cases, plant, controllers, next, stop, mapping) =
                (&cases, &plant, &controllers, &next, &stop, mapping.as_ref());
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((origin, line)) = cases.get(i) else { break };
                    let answer = match case(line, origin, plant, controllers, mapping, timing) {
                        Ok(v) => v,
                        Err((id, e)) => json!({"id": id, "error": e}),
                    };
                    if tx.send((i, answer.to_string())).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut out = stdout.lock();
        let mut waiting = BTreeMap::new();
        let mut written = 0;
        for (i, answer) in rx {
            waiting.insert(i, answer);
            while let Some(answer) = waiting.remove(&written) {
                if let Err(e) = writeln!(out, "{answer}").and_then(|()| out.flush()) {
                    stop.store(true, Ordering::Relaxed);
                    return Err(format!("stdout: {e}"));
                }
                written += 1;
            }
        }
        Ok(())
    })
}

/// The controller FMU `name`, loaded on first use.
fn controller(controllers: &Controllers, name: &str) -> Result<Arc<Fmu>, String> {
    let mut map = controllers.loaded.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(fmu) = map.get(name) {
        return Ok(Arc::clone(fmu));
    }
    let fmu = Arc::new(Fmu::load_with(&quadsim::resolve_fmu(name), &controllers.unpack).map_err(|e| e.to_string())?);
    map.insert(name.to_owned(), Arc::clone(&fmu));
    Ok(fmu)
}

fn case(
    line: &str,
    origin: &str,
    plant: &Fmu,
    controllers: &Controllers,
    mapping: Option<&quadsim::Mapping>,
    timing: bool,
) -> Result<serde_json::Value, (serde_json::Value, String)> {
    let mut v: serde_json::Value =
        serde_json::from_str(line).map_err(|e| (serde_json::Value::Null, format!("{origin}: not valid JSON ({e})")))?;
    let id = v.get("id").cloned().unwrap_or(serde_json::Value::Null);
    // The scenario taken out of the line's value (read once; no text in between).
    let scenario = v
        .get_mut("scenario")
        .map(serde_json::Value::take)
        .ok_or_else(|| (id.clone(), format!("{origin}: scenario: missing")))?;
    let s = Scenario::from_value(scenario, &format!("{origin}: scenario"), Path::new("."))
        .map_err(|e| (id.clone(), e.to_string()))?;
    let name = s.controller.clone().unwrap_or_else(|| "QuadPID.fmu".into());
    let controller = controller(controllers, &name).map_err(|e| (id.clone(), e))?;
    // A case's own "mapping" (the mapping file's contents) over the batch's --mapping.
    let own = match v.get("mapping") {
        Some(m) => Some(quadsim::Mapping::from_value(m, &format!("{origin}: mapping")).map_err(|e| (id.clone(), e))?),
        None => None,
    };
    let options = Options { mapping: own.as_ref().or(mapping), ..Options::default() };
    let record = quadsim::run(&s, plant, &controller, options).map_err(|e| (id.clone(), e.to_string()))?;
    let mut answer = summary(&s, &record, record.metrics.as_ref(), timing);
    answer["id"] = id;
    Ok(answer)
}
