"""Instruction profile of the closed loop (issue 26, part 1): where the instructions of one step go.

    python3 benches/profile.py            # prints the tables
    python3 benches/profile.py --write    # and writes them into docs/benchmarks.md (between the markers)

run from the repository root, after `cargo run --release -p packaging` (dist/) and
`CARGO_PROFILE_RELEASE_DEBUG=line-tables-only cargo build --release -p quadsim` (target/release/quadsim
with line tables, for the importer row; a plain `cargo build --release -p quadsim` works too, with the
importer counted in the runner loop row, see below). Needs valgrind (callgrind); only the standard
library of Python.

The job is the issue's: plant + QuadPID, hover at 10 m, rotor 1 at 50 % from 12 s, 30 s at 1 kHz:
scenarios/rotor_loss_12s.json (the script checks that the file still says so) flown by

    valgrind --tool=callgrind target/release/quadsim run scenarios/rotor_loss_12s.json \
        --plant dist/QuadrotorPlant.fmu --controller dist/QuadPID.fmu --out TMP --quiet --no-csv

(`--quadsim BIN` and `--dist DIR` for another binary or FMU folder; the plant is passed by path,
since quadsim looks for a bare file name in dist/ of the working directory)

once for the 30 s and once with `--duration 0.01` (10 steps). Every per-step number of the first
table is the difference of the two runs divided by the difference of their step counts, so
unpacking the FMUs, parsing the model descriptions, instantiation and initialization drop out.
callgrind counts instructions (Ir), not time: the numbers do not depend on the machine's load.

The parts, from the inclusive costs of functions picked by name and object (benches/callgrind_parse.py
reads callgrind's file: callgrind_annotate merges same-named functions of different libraries, and
every FMU exports fmi2DoStep). The release profile has debug = false, but the symbol tables are
there, so every function that is not inlined has its (demangled) name:

* plant model: `<QuadrotorPlant as fmi2_cs::Model>::do_step` inside the plant's `fmi2DoStep`;
  plant FMI layer: the rest of the plant's `fmi2DoStep` (fmi2_cs: handle and state checks, the
  step pieces, the finite-output check).
* controller law: the controller's `<... as fmi2_cs::Model>::do_step` (for QuadPID
  `controller_core::sampled::Sampled<PidLaw>`: the law runs every `sample_period` = 5 ms, so one
  step in five); controller FMI layer: the rest of its `fmi2DoStep`.
* FMI layer, connections: `fmi2SetReal` / `fmi2GetReal` inside both libraries for the values the
  loop passes (plant outputs to the controller with the reference; motor_cmd to the plant; the
  fault input from 12 s on).
* importer: quadsim's own layer between the loop and the libraries' exported functions, for every
  call above and both `fmi2DoStep`s: `quadsim::fmu::Slave` (`get_reals`, `set_reals`, `do_step`:
  the status check, `quadsim::fmu::check`) over `quadsim::ffi::Instance` (`get_real`, `set_real`,
  `do_step`: the length check, the call through the library's function pointer, `Status::from_c`).
  In the release build all of it is inlined into the loop, which calls the libraries' `fmi2*`
  directly, so no function of it is on the step path: with plain symbol tables its instructions are
  part of the runner loop row, and the importer row says so (`–`). With line tables
  (`CARGO_PROFILE_RELEASE_DEBUG=line-tables-only cargo build --release -p quadsim`, the same code)
  callgrind puts the inlined instructions on their own source lines, and the row is the loop's own
  instructions on lines of `quadsim/src/ffi.rs` and `fmu.rs` (a lower bound: the standard library's
  helpers inlined into it, `NonNull::as_ptr` say, are on the standard library's lines and stay in the
  runner loop row). Any of its functions that a build does not inline and the loop calls (picked
  by the module paths, by the FMI call in the name) count too: their inclusive cost minus the
  libraries' functions they call.
* recording: the reads for the metrics, both sides of the ABI: `fmi2GetBoolean` of `crashed`, and
  their share of each FMU's `fmi2GetReal`. `quadsim run --no-csv` keeps no record: the loop scores
  the run as it flies (`quadsim::metrics::Scorer`) from what it reads of `RECORD_FOR_METRICS`
  (with the CSV, all of `RECORD` and the fault inputs). The loop reads each FMU once
  per step, the connection's values and then the recorded ones the connection does not take
  (quadsim/src/closed_loop.rs), so the record's share of the libraries' cost is in proportion to
  those values (counted from the model descriptions as closed_loop.rs selects them); no call is the
  record's alone, so the importer's instructions of the getters stay in the importer row but for
  `fmi2GetBoolean` (inlined lines: by the FMI calls of a step, every call taken as the same path).
  Writing a record row (with the CSV: the recorded values of the loop's buffer into one
  column-major buffer) is the loop's own, in the runner loop row.
* scoring: `Scorer::push`, inlined into the loop: the loop's own instructions on lines of
  `quadsim/src/metrics.rs` (with line tables; without, in the runner loop row). Keeping no record
  for `--no-csv` took the run from 1,103 to 282 page faults (`perf stat -e page-faults`): the
  columns of every step were fresh memory the kernel had to clear. (Writing the whole buffer as rows and taking the columns out
  after the loop counted about 100 fewer instructions per step, but the run took 1.37x the wall
  time, 0.0213 s against 0.0156 s for `quadsim run --no-csv`: the rows of the whole run do not
  stay in cache.)
* runner loop: the rest of `quadsim::closed_loop::run`'s loop (its closure): the reference
  (`Trajectory::at`), the fault schedule, the record's pushes, the progress bar check; without line
  tables also the inlined importer.
* after the loop: the rest of the program's difference (the scorer's end: the late window's mean
  over the position errors it kept; it grows with the steps).

The second table: one `fmi2DoStep` of each FMU of dist/ (the mean over the 30 000 calls of the same
job, each controller flying the plant; the controllers that crash fly a different trajectory), its
model and FMI-layer parts, and one `fmi2SetReal` (controller: the 19 inputs at once; plant:
motor_cmd, the fault input) and one `fmi2GetReal`.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import callgrind_parse  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "rotor_loss_12s.json"
DOC = ROOT / "docs" / "benchmarks.md"
BEGIN, END = "<!-- profile:begin -->", "<!-- profile:end -->"
SHORT = 0.01  # s: the run whose cost is subtracted
# quadsim/src/closed_loop.rs RECORD_FOR_METRICS: what `quadsim run --no-csv` reads besides the
# connection, to score the run (it keeps no record)
RECORD = ["position", "attitude", "crashed", "position_ref", "yaw_ref", "motor_cmd", "detection_time"]
MODEL_DO_STEP = r"as fmi2_cs::Model>::do_step$"
INSTANCE_DO_STEP = r"^fmi2_cs::instance::Instance<M>::do_step$"
# the stepping loop (quadsim::closed_loop::run's closure; the other closure of that name is not
# called from it)
LOOP = r"^quadsim::closed_loop::run::\{\{closure\}\}$"
# quadsim's importer: quadsim::fmu (Slave: the checked calls) over quadsim::ffi (Instance: the
# calls through the libraries' function pointers, Status)
IMPORTER = re.compile(r"^<?quadsim::(fmu|ffi)::")
IMPORTER_NOT_ON_THE_STEP = re.compile(r"::(Fmu|Library|ModelDescription|TempDir)\b|"
                                      r"Slave::(initialize|set_values|terminate)|Instance::new|::logger|::fmt$")
IMPORTER_FILES = r"quadsim/src/(ffi|fmu)\.rs$"
SCORER_FILES = r"quadsim/src/metrics\.rs$"
IMPORTER_KINDS = ("dostep", "set", "get", "getb", "check")


def importer_kind(fn: str) -> str | None:
    """Which FMI call of the step an importer function serves (None: not an importer function of the step)."""
    if not IMPORTER.search(fn) or IMPORTER_NOT_ON_THE_STEP.search(fn):
        return None
    for kind, rx in (("dostep", r"do_step"), ("set", r"set_real"), ("getb", r"get_boolean"), ("get", r"get_real")):
        if re.search(rx, fn):
            return kind
    return "check"  # quadsim::fmu::check, Status::from_c / is_ok, anything else of the two modules


def check_scenario() -> dict:
    s = json.loads(SCENARIO.read_text())
    want = {"duration": 30.0, "step": 0.001, "initial_position": [0, 0, 10]}
    for k, v in want.items():
        assert s[k] == v, f"{SCENARIO.name}: {k} = {s[k]}, the issue's job has {v}"
    assert s["reference"] == {"kind": "hold", "position": [0, 0, 10]}, s["reference"]
    assert s["faults"] == [{"time": 12.0, "input": "rotor_effectiveness", "index": 1, "value": 0.5}], s["faults"]
    return s


def variables(fmu: Path) -> list[tuple[str, str, str]]:
    """(name, causality, type) of every variable of the FMU's model description."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = []
    for sv in root.iter("ScalarVariable"):
        kind = next((c.tag for c in sv if c.tag in ("Real", "Integer", "Boolean", "String", "Enumeration")), "")
        out.append((sv.get("name"), sv.get("causality", "local"), kind))
    return out


def model_identifier(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return root.find("CoSimulation").get("modelIdentifier")


def value_counts(plant: Path, controller: Path) -> dict:
    """Values per call of the loop's reads, as quadsim/src/closed_loop.rs selects them."""
    pv, cv = variables(plant), variables(controller)
    p_out = [n for n, c, _ in pv if c == "output"]
    p_in = {n for n, c, _ in pv if c == "input"}
    c_in = {n for n, c, _ in cv if c == "input"}
    c_out = [n for n, c, _ in cv if c == "output"]
    base = lambda n: n.split("[")[0]  # noqa: E731
    p2c = [n for n in p_out if n in c_in]
    c2p = [n for n in c_out if n in p_in]
    rec_p = [n for n, c, k in pv if c == "output" and k == "Real" and base(n) in RECORD]
    rec_b = [n for n, c, k in pv if c == "output" and k == "Boolean" and base(n) in RECORD]
    rec_c = [n for n, c, k in cv if c == "output" and k == "Real" and base(n) in RECORD and n not in rec_p]
    # one read per FMU and step serves the connection and the record: the connection's values, then the
    # recorded ones it does not take
    rec_p_only = [n for n in rec_p if n not in p2c]
    rec_c_only = [n for n in rec_c if n not in c2p]
    return {"p2c": len(p2c), "c2p": len(c2p), "rec_plant_real": len(rec_p), "rec_plant_bool": len(rec_b),
            "rec_ctrl_real": len(rec_c), "ctrl_set": len(c_in), "rec_plant_only": len(rec_p_only),
            "rec_ctrl_only": len(rec_c_only)}


def callgrind(quadsim: Path, plant: Path, controller: Path, out_dir: Path, tag: str,
              duration: float | None) -> tuple[Path, int]:
    """One callgrind run of quadsim; returns the output file and the step count quadsim printed."""
    cg = out_dir / f"callgrind.{tag}.out"
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", str(quadsim), "run", str(SCENARIO),
           "--plant", str(plant), "--controller", str(controller), "--out", str(out_dir / f"run.{tag}"), "--quiet",
           "--no-csv"]
    if duration is not None:
        cmd += ["--duration", repr(duration)]
    # Without quadsim's FMU cache, so both runs unpack the FMUs the same way and the difference
    # does not depend on which of them found the cache empty (a fill costs about 3,000 per step).
    env = {**os.environ, "QUADSIM_CACHE_DIR": "off"}
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {proc.returncode}\n{proc.stderr[-2000:]}")
    line = json.loads(proc.stdout.strip().splitlines()[-1])
    return cg, int(line["steps"])


class Parts:
    """The named costs of one profile, for one plant and one controller library."""

    def __init__(self, prof: callgrind_parse.Profile, quadsim: Path, plant_id: str, ctrl_id: str):
        self.p = prof
        self.exe = str(quadsim.resolve())
        self.po, self.co = f"/{plant_id}.so", f"/{ctrl_id}.so"
        exe_objs = [o for o in prof.objects() if o == self.exe or o.endswith("/quadsim")]
        assert exe_objs, f"quadsim not among the profiled objects {sorted(prof.objects())}"
        self.eo = exe_objs[0]
        for o in (self.po, self.co):
            assert any(x.endswith(o) for x in prof.objects()), f"{o} not among the profiled objects"

    def incl(self, obj: str, fn: str) -> int:
        return self.p.incl(obj, fn)

    def calls(self, obj: str, fn: str) -> int:
        return self.p.ncalls(obj, fn)

    def model_step(self, obj: str) -> int:
        """The model's Model::do_step as called by fmi2_cs's Instance::do_step (0: inlined, not visible)."""
        total = 0
        for (caller, callee), (_, cost) in self.p.edges.items():
            if obj in caller[0] and re.search(INSTANCE_DO_STEP, caller[1] or "") and obj in callee[0] \
                    and re.search(MODEL_DO_STEP, callee[1] or ""):
                total += cost
        return total

    def values(self) -> dict:
        po, co, eo = self.po, self.co, self.eo
        v = {
            "total": self.p.total,
            "loop": self.incl(eo, LOOP),
            "plant_dostep": self.incl(po, r"^fmi2DoStep$"),
            "plant_model": self.model_step(po),
            "ctrl_dostep": self.incl(co, r"^fmi2DoStep$"),
            "ctrl_model": self.model_step(co),
            "plant_set": self.incl(po, r"^fmi2SetReal$"),
            "plant_get": self.incl(po, r"^fmi2GetReal$"),
            "plant_getb": self.incl(po, r"^fmi2GetBoolean$"),
            "plant_getb_calls": self.calls(po, r"^fmi2GetBoolean$"),
            "ctrl_set": self.incl(co, r"^fmi2SetReal$"),
            "ctrl_get": self.incl(co, r"^fmi2GetReal$"),
            "plant_get_calls": self.calls(po, r"^fmi2GetReal$"),
            "ctrl_get_calls": self.calls(co, r"^fmi2GetReal$"),
            "plant_dostep_calls": self.calls(po, r"^fmi2DoStep$"),
            "ctrl_dostep_calls": self.calls(co, r"^fmi2DoStep$"),
            "plant_set_calls": self.calls(po, r"^fmi2SetReal$"),
            "ctrl_set_calls": self.calls(co, r"^fmi2SetReal$"),
        }
        # the importer's side (quadsim::fmu::Slave, quadsim::ffi::Instance and their status checks)
        # where it is not inlined: the calls from the loop into its functions, minus what they
        # call in the libraries; by the FMI call each function serves
        lib_fns = {k for k in self.p.functions() if k[0].endswith(po) or k[0].endswith(co)}
        for kind in IMPORTER_KINDS:
            v[f"imp_{kind}"], v[f"imp_{kind}_calls"] = self.edge(LOOP, lambda f, k=kind: importer_kind(f) == k)
            v[f"imp_{kind}"] -= sum(c for (a, b), (_, c) in self.p.edges.items()
                                    if a[0] == eo and importer_kind(a[1] or "") == kind and b in lib_fns)
        # where it is inlined into the loop: the loop's own instructions on lines of
        # quadsim/src/ffi.rs and fmu.rs (only with line tables in the binary; 0 without)
        v["imp_inlined"] = self.p.self_in_files(eo, LOOP, IMPORTER_FILES)
        v["scoring"] = self.p.self_in_files(eo, LOOP, SCORER_FILES)
        v["lines"] = any(f not in (None, "???") for (o, _, f) in self.p.self_by_file if o == eo)
        return v

    def edge(self, caller: str, callee) -> tuple[int, int]:
        """(inclusive cost, calls) of the calls from quadsim's functions matching caller into those matching
        callee (a regex, or a predicate on the name)."""
        match = callee if callable(callee) else (lambda f: re.search(callee, f) is not None)
        cost = calls = 0
        for (a, b), (n, c) in self.p.edges.items():
            if a[0] == self.eo and b[0] == self.eo and re.search(caller, a[1] or "") and match(b[1] or ""):
                cost += c
                calls += n
        return cost, calls


def closed_loop_table(long: dict, short: dict, n_long: int, n_short: int, counts: dict) -> tuple[list, dict]:
    n = n_long - n_short
    d = {k: (long[k] - short[k]) / n for k in long}
    # the record's share of the libraries' fmi2GetReal (one call per FMU and step for the connection and
    # the record): by the values only the record asks for
    rec_p = counts["rec_plant_only"] / (counts["rec_plant_only"] + counts["p2c"])
    rec_c = counts["rec_ctrl_only"] / (counts["rec_ctrl_only"] + counts["c2p"])
    # the FMI calls of a step (2 fmi2GetReal, shared by connection and record, so none of them is the
    # record's alone; 1 or 2 fmi2SetReal on the plant)
    get_calls = d["plant_get_calls"] + d["ctrl_get_calls"]
    rec_get_calls = 0.0
    rec_calls = rec_get_calls + d["plant_getb_calls"]
    fmi_calls = (d["plant_dostep_calls"] + d["ctrl_dostep_calls"] + d["plant_set_calls"] + d["ctrl_set_calls"]
                 + get_calls + d["plant_getb_calls"])
    plant_model, ctrl_model = d["plant_model"], d["ctrl_model"]
    plant_layer = d["plant_dostep"] - plant_model
    ctrl_layer = d["ctrl_dostep"] - ctrl_model
    # the libraries' side
    recording = d["plant_getb"] + rec_p * d["plant_get"] + rec_c * d["ctrl_get"]
    connections = d["plant_set"] + d["ctrl_set"] + (1 - rec_p) * d["plant_get"] + (1 - rec_c) * d["ctrl_get"]
    # the importer's functions that are not inlined: the getters per call, the status checks per
    # check, the record's share of them to the record
    imp_get_per_call = d["imp_get"] / get_calls if get_calls else 0.0
    rec_checks = min(rec_calls / d["imp_check_calls"], 1.0) if d["imp_check_calls"] else 0.0
    imp_visible = sum(d[f"imp_{k}"] for k in IMPORTER_KINDS)
    rec_imp = d["imp_getb"] + rec_get_calls * imp_get_per_call + rec_checks * d["imp_check"]
    # the importer's instructions inlined into the loop (with line tables): by calls, the
    # record's calls to the record
    rec_inlined = d["imp_inlined"] * rec_calls / fmi_calls
    recording += rec_imp + rec_inlined
    importer = imp_visible - rec_imp + d["imp_inlined"] - rec_inlined
    in_loop = (d["plant_dostep"] + d["ctrl_dostep"] + d["plant_set"] + d["ctrl_set"] + d["plant_get"]
               + d["ctrl_get"] + d["plant_getb"] + imp_visible)
    runner = d["loop"] - in_loop - d["imp_inlined"] - d["scoring"]
    after = d["total"] - d["loop"]
    seen = long["lines"] or imp_visible != 0
    importer_label = ("importer (`quadsim::fmu::Slave` over `quadsim::ffi::Instance`: lengths, the call through "
                      "the library's function pointer, the status check) for the doSteps and connections")
    if long["lines"]:
        importer_label += ", inlined into the loop: its lines of `quadsim/src/ffi.rs` and `fmu.rs`"
    elif not seen:
        importer_label += ": inlined into the loop, counted in the runner loop row (no line tables)"
    rows = [
        ("plant model (`QuadrotorPlant`'s `Model::do_step`: rotor lag, RK4, sensors)", plant_model),
        ("plant FMI layer (the rest of its `fmi2DoStep`)", plant_layer),
        ("controller law (QuadPID's `Model::do_step`: `Sampled<PidLaw>`, the law every 5th step)", ctrl_model),
        ("controller FMI layer (the rest of its `fmi2DoStep`)", ctrl_layer),
        ("FMI layer, connections (`fmi2SetReal`/`fmi2GetReal` in both libraries)", connections),
        (importer_label, importer if seen else None),
        ("reads for the metrics (their share of `fmi2GetReal`, `fmi2GetBoolean` of `crashed`; both sides)",
         recording),
        ("scoring (`metrics::Scorer::push`, inlined into the loop: its lines of `quadsim/src/metrics.rs`)",
         d["scoring"] if long["lines"] else None),
        ("runner loop (`quadsim::closed_loop::run`'s own instructions: the loop, the times, "
         "`reference.at`, the fault schedule)" + ("" if seen else "; the importer and the scorer, inlined"), runner),
        ("after the loop (the scorer's end: the late window over the kept errors)", after),
    ]
    assert abs(sum(x or 0 for _, x in rows) - d["total"]) < 1e-6 * d["total"], "the parts do not add up"
    dosteps = d["plant_dostep"] + d["ctrl_dostep"]
    summary = {"total": d["total"], "dosteps": dosteps, "models": plant_model + ctrl_model,
               "ratio_dosteps": d["total"] / dosteps, "ratio_models": d["total"] / (plant_model + ctrl_model),
               "steps": n}
    return rows, summary


def per_fmu_rows(parts: dict[str, Parts]) -> list[tuple]:
    rows = []
    plant_done = False
    for ctrl_id, pp in parts.items():
        v = pp.values()
        if not plant_done:
            plant_done = True
            rows.append(("QuadrotorPlant", v["plant_dostep_calls"], v["plant_dostep"], v["plant_model"],
                         v["plant_set"] / max(v["plant_set_calls"], 1), v["plant_get"] / max(v["plant_get_calls"], 1)))
        rows.append((ctrl_id, v["ctrl_dostep_calls"], v["ctrl_dostep"], v["ctrl_model"],
                     v["ctrl_set"] / max(v["ctrl_set_calls"], 1), v["ctrl_get"] / max(v["ctrl_get_calls"], 1)))
    out = []
    for name, calls, dostep, model, set_, get in rows:
        per = dostep / calls
        m = model / calls
        out.append((name, calls, per, m if model else None, per - m if model else None, set_, get))
    return out


def render(rows, summary, fmu_rows, scenario_rel: str, valgrind: str, counts: dict) -> str:
    lines = [
        f"Generated by `python3 benches/profile.py --write` ({valgrind}, callgrind instruction counts, Ir): "
        f"`quadsim run {scenario_rel} --controller dist/QuadPID.fmu` (plant + QuadPID, hover at 10 m, rotor 1 at "
        f"50 % from 12 s, 30 s at 1 kHz) minus the same run for {SHORT:g} s, per step "
        f"({summary['steps']:.0f} steps). How each row is picked: the script's docstring.",
        "",
        "| part of one closed-loop step | instructions | share |",
        "| --- | ---: | ---: |",
    ]
    for label, x in rows:
        if x is None:
            lines.append(f"| {label} | – | – |")
        else:
            lines.append(f"| {label} | {x:,.0f} | {100 * x / summary['total']:.1f} % |")
    lines.append(f"| **total** | **{summary['total']:,.0f}** | 100 % |")
    lines += [
        "",
        f"total / (plant `fmi2DoStep` + controller `fmi2DoStep`) = {summary['total']:,.0f} / "
        f"{summary['dosteps']:,.0f} = **{summary['ratio_dosteps']:.2f}**; "
        f"total / (plant model + controller law) = {summary['ratio_models']:.2f}.",
        f"Values per call in the loop (from the model descriptions): controller `fmi2SetReal` {counts['ctrl_set']}, "
        f"plant `fmi2GetReal` {counts['p2c'] + counts['rec_plant_only']} in one call ({counts['p2c']} for the "
        f"connection, {counts['rec_plant_only']} more for the metrics), controller `fmi2GetReal` "
        f"{counts['c2p'] + counts['rec_ctrl_only']} in one call ({counts['c2p']} for the connection, "
        f"{counts['rec_ctrl_real']} recorded, {counts['rec_ctrl_only']} of them not connected), plant "
        f"`fmi2GetBoolean` {counts['rec_plant_bool']}.",
        "",
        "One `fmi2DoStep` of each FMU of `dist/` (mean over the calls of the same job; each controller flies "
        "the plant, the plant's row is from the QuadPID run; a controller that crashes flies another trajectory), "
        "and one `fmi2SetReal` / `fmi2GetReal` call:",
        "",
        "| FMU | `fmi2DoStep` calls | instructions per `fmi2DoStep` | model's `do_step` | FMI layer | "
        "per `fmi2SetReal` | per `fmi2GetReal` |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name, calls, per, m, layer, set_, get in fmu_rows:
        f = lambda x: "not visible" if x is None else f"{x:,.0f}"  # noqa: E731
        lines.append(f"| {name} | {calls:,} | {per:,.0f} | {f(m)} | {f(layer)} | {set_:,.0f} | {get:,.0f} |")
    return "\n".join(lines)


def write_doc(text: str) -> None:
    doc = DOC.read_text()
    block = f"{BEGIN}\n{text}\n{END}"
    if BEGIN in doc and END in doc:
        doc = re.sub(re.escape(BEGIN) + r".*?" + re.escape(END), lambda _: block, doc, flags=re.S)
    else:
        doc = doc.rstrip("\n") + "\n\n## Instruction profile of the closed loop\n\n" + block + "\n"
    DOC.write_text(doc)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"write the tables into {DOC.relative_to(ROOT)}")
    ap.add_argument("--quadsim", type=Path, default=ROOT / "target" / "release" / "quadsim")
    ap.add_argument("--dist", type=Path, default=ROOT / "dist")
    ap.add_argument("--keep", type=Path, help="keep the callgrind files in this folder")
    args = ap.parse_args(argv)
    if not shutil.which("valgrind"):
        print("valgrind not found (apt-get install valgrind)", file=sys.stderr)
        return 2
    for p in (args.quadsim, args.dist / "QuadrotorPlant.fmu", args.dist / "fmus.json"):
        if not p.exists():
            print(f"{p} not found (cargo build --release -p quadsim; cargo run --release -p packaging)",
                  file=sys.stderr)
            return 2
    check_scenario()
    valgrind = subprocess.run(["valgrind", "--version"], capture_output=True, text=True).stdout.strip()
    registry = json.loads((args.dist / "fmus.json").read_text())["fmus"]
    controllers = [f["file"] for f in registry if f["kind"] == "controller"]
    assert "QuadPID.fmu" in controllers
    controllers.remove("QuadPID.fmu")
    controllers.insert(0, "QuadPID.fmu")
    plant_fmu = args.dist / "QuadrotorPlant.fmu"
    plant_id = model_identifier(plant_fmu)

    work = Path(tempfile.mkdtemp(prefix="profile-")) if args.keep is None else args.keep
    work.mkdir(parents=True, exist_ok=True)
    try:
        parts: dict[str, Parts] = {}
        for c in controllers:
            fmu = args.dist / c
            cid = model_identifier(fmu)
            print(f"callgrind: {c} ...", file=sys.stderr, flush=True)
            cg, steps = callgrind(args.quadsim, plant_fmu, fmu, work, cid, None)
            parts[cid] = Parts(callgrind_parse.read(str(cg)), args.quadsim, plant_id, cid)
            if c == "QuadPID.fmu":
                long_steps = steps
                cg_s, short_steps = callgrind(args.quadsim, plant_fmu, fmu, work, cid + ".short", SHORT)
                short = Parts(callgrind_parse.read(str(cg_s)), args.quadsim, plant_id, cid)
        if not parts["QuadPID"].values()["lines"]:
            print(f"note: {args.quadsim} has no line tables: the importer, inlined into the loop, is counted in "
                  "the runner loop row (CARGO_PROFILE_RELEASE_DEBUG=line-tables-only cargo build --release -p "
                  "quadsim separates it)", file=sys.stderr)
        counts = value_counts(plant_fmu, args.dist / "QuadPID.fmu")
        rows, summary = closed_loop_table(parts["QuadPID"].values(), short.values(), long_steps, short_steps, counts)
        text = render(rows, summary, per_fmu_rows(parts), str(SCENARIO.relative_to(ROOT)), valgrind, counts)
    finally:
        if args.keep is None:
            shutil.rmtree(work, ignore_errors=True)
    print(text)
    if args.write:
        write_doc(text)
        print(f"\nwritten into {DOC.relative_to(ROOT)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
