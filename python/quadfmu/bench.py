"""The benchmark: ``quadfmu bench CONTROLLER.fmu ...`` flies the versioned fault suite
(bench/suite.json) through ``quadsim batch --jobs N`` and writes a scorecard per controller
(JSON, markdown, a self-contained HTML page) beside the six shipped controllers' committed
results (bench/results/). docs/benchmark.md describes the suite, the outcome, the splits and
how to submit a controller; ``quadfmu bench --regenerate`` rewrites the committed results and
that page.

The outcome of a case (survived / landed / lost / crashed) is quadsim's (quadsim/src/metrics.rs,
``Outcome``): this file only counts it.
"""

from __future__ import annotations

import argparse
import html
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .campaign import Bar, CampaignError, load_log, mismatch_parameters, plant_defaults
from .master import REPO_ROOT
from . import scenario
from .scenario import quadsim_binary

BENCH = REPO_ROOT / "bench"
SUITE = BENCH / "suite.json"
VERDICTS = BENCH / "verdicts.json"
RESULTS = BENCH / "results"
SHIPPED = ["QuadPID", "QuadFuzzyPID", "QuadKalmanPID", "QuadAdaptiveFuzzy", "QuadMamdani", "QuadFaultTolerant"]
OUTCOMES = ["survived", "landed", "lost", "crashed", "error"]
# What a per-case row keeps of quadsim's metrics (rounded to 6 significant digits).
ROW_METRICS = ["rms_position_error_m", "max_position_error_m", "final_position_error_m", "altitude_loss_m",
               "first_fault_s", "detection_time_s", "mean_motor_cmd", "saturation_share", "crashed_at_s"]


class _Bar(Bar):
    """The campaign's progress line, redrawn at most 5 times a second."""

    def __init__(self, total: int, done: int, quiet: bool):
        super().__init__(total, done, quiet)
        self.drawn = 0.0

    def add(self, n: int):
        now = time.perf_counter()
        if self.quiet or (now - self.drawn < 0.2 and self.done + n < self.total):
            self.done += n
            return
        self.drawn = now
        super().add(n)


class BenchError(RuntimeError):
    """A bench that cannot run; the message says what to do."""


def load_suite(path: Path = SUITE) -> dict:
    return json.loads(Path(path).read_text())


# --------------------------------------------------------------------------------------------
# The suite: cases drawn from bench/suite.json with each split's fixed seed
# --------------------------------------------------------------------------------------------

def _u(rng, lo_hi):
    lo, hi = lo_hi
    return round(float(rng.uniform(lo, hi)), 4)


def _pick(rng, items):
    return items[int(rng.integers(len(items)))]


def reference(suite: dict, base: str, rng) -> tuple[dict, list[float]]:
    """(reference, initial position) of a base trajectory, its free numbers drawn from rng."""
    b = suite["bases"][base]
    start = list(suite["start"])
    x0, y0, z0 = start
    kind = b["kind"]
    if kind == "hold":
        return {"kind": "hold", "position": start}, start
    if kind == "step":
        size = _u(rng, b["size"]) * (1 if rng.uniform() < 0.5 else -1)
        p, yaw = list(start), None
        if b["axis"] == "yaw":
            yaw = size
        else:
            p["xyz".index(b["axis"])] += size
        st = {"time": b["time"], "position": p, **({"yaw": yaw} if yaw is not None else {})}
        return {"kind": "steps", "steps": [{"time": 0.0, "position": start}, st]}, start
    if kind == "circle":
        r, w = _u(rng, b["radius"]), _u(rng, b["omega"])
        # Starts on the circle (phase 0: x = cx, y = cy + r).
        return {"kind": "circle", "radius": r, "omega": w, "phase": 0.0, "center": [x0, y0 - r, z0]}, start
    # Dense set points held between rows (a table reference written inline, so a case needs no file).
    dt, duration = b.get("row_s", 0.02), suite["duration"]
    if kind == "line":
        d = math.radians(_u(rng, b["direction_deg"]))
        v = b["speed"]
        f = lambda t: (x0 + v * t * math.cos(d), y0 + v * t * math.sin(d), z0)  # noqa: E731
    elif kind == "figure_eight":
        a, period = _u(rng, b["size"]), _u(rng, b["period"])
        w = 2 * math.pi / period
        f = lambda t: (x0 + a * math.sin(w * t), y0 + 0.5 * a * math.sin(2 * w * t), z0)  # noqa: E731
    else:
        raise BenchError(f"bench/suite.json: base {base!r}: unknown kind {kind!r}")
    n = int(round(duration / dt))
    steps = [{"time": round(k * dt, 6), "position": [round(c, 6) for c in f(k * dt)]} for k in range(n + 1)]
    return {"kind": "steps", "steps": steps}, start


def rule_feasible(suite: dict, effectiveness: list[float], params: dict, defaults: dict) -> bool:
    """The simple rule the suite used before the oracle (suite["feasibility"]["rule"]), on the plant's
    actual parameters; kept to compare with the oracle's verdicts (docs/benchmark.md)."""
    rule = suite["feasibility"]
    lost = {i + 1 for i, e in enumerate(effectiveness) if e <= rule["lost_below"]}
    if any(a in lost and b in lost for a, b in rule["adjacent"]):
        return False
    mass = params.get("mass", defaults["mass"])
    thrust = params.get("max_rotor_thrust", defaults["max_rotor_thrust"])
    return sum(effectiveness) * thrust >= mass * defaults["gravity"]


def _rotor_fault(rng, c: dict, tf: float, kind: str) -> tuple[list[dict], list[float]]:
    eff = [1.0] * 4
    r1 = int(rng.integers(1, 5))
    if kind == "complete" or (kind == "sequential" and rng.uniform() < 0.5):
        e1 = 0.0
    else:
        e1 = _u(rng, c["partial"])
    faults = [{"time": tf, "input": "rotor_effectiveness", "index": r1, "value": e1}]
    eff[r1 - 1] = e1
    if kind == "sequential":
        r2 = _pick(rng, [r for r in (1, 2, 3, 4) if r != r1])
        e2 = 0.0 if rng.uniform() < 0.5 else _u(rng, c["partial"])
        t2 = round(tf + _u(rng, c["second_after"]), 4)
        faults.append({"time": t2, "input": "rotor_effectiveness", "index": r2, "value": e2})
        eff[r2 - 1] = e2
    return faults, eff


def _gyro_fault(rng, c: dict, tf: float, kind: str, s: dict) -> list[dict]:
    axis = int(rng.integers(1, 4))
    pp = s.setdefault("plant_parameters", {})
    if kind in ("bias", "drift"):
        size = c[kind]
        pp["gyro_fault_time"] = tf
        return [{"time": tf, "input": f"gyro_{kind}", "value": [round(float(v), 4) for v in rng.uniform(-size, size, 3)]}]
    if kind in ("dead", "stuck"):
        pp[f"gyro_axis_fault[{axis}]"] = 1 if kind == "dead" else 2
        pp["gyro_axis_fault_time"] = tf
        if kind == "stuck":
            pp[f"gyro_stuck_value[{axis}]"] = _u(rng, (-c["stuck"], c["stuck"]))
        return []
    value = [1.0, 1.0, 1.0]
    value[axis - 1] = -1.0 if kind == "inverted" else _u(rng, c["scale"])
    pp["gyro_fault_time"] = tf
    return [{"time": tf, "input": "gyro_scale", "value": value}]


def _wind(rng, lo_hi) -> dict:
    speed, d = _u(rng, lo_hi), math.radians(_u(rng, (0.0, 360.0)))
    return {"time": 0.0, "input": "wind", "value": [round(speed * math.cos(d), 4), round(speed * math.sin(d), 4), 0.0]}


def cases(suite: dict | None = None, split: str | None = None, defaults: dict | None = None,
          verdicts: bool = True) -> list[dict]:
    """Every case of the suite (or of one split): {"id", "split", "category", "feasible",
    "verdict", "rule_feasible", "scenario"} (the scenario without its controller), in a fixed
    order; "feasible" is the oracle's verdict (bench/verdicts.json; `verdicts=False`: none)."""
    import numpy as np

    suite = suite or load_suite()
    defaults = defaults or plant_defaults(os.environ.get("QUAD_FMU_DIR") or str(REPO_ROOT / "dist"))
    out = []
    for split_name, sp in suite["splits"].items():
        if split and split != split_name:
            continue
        for ci, c in enumerate(suite["categories"]):
            rng = np.random.default_rng([sp["seed"], ci])
            for k in range(c["count"]):
                base = _pick(rng, c["bases"])
                ref, start = reference(suite, base, rng)
                s = {"name": f"{split_name}-{c['name']}-{k:03d}", "duration": suite["duration"],
                     "step": c.get("step", suite["step"]), "initial_position": start, "reference": ref, "faults": []}
                eff = [1.0] * 4
                tf = _u(rng, c["fault_time"]) if "fault_time" in c else None
                name = c["name"]
                if name == "rotor":
                    f, eff = _rotor_fault(rng, c, tf, _pick(rng, c["kinds"]))
                    s["faults"] += f
                elif name == "gyro":
                    s["faults"] += _gyro_fault(rng, c, tf, _pick(rng, c["kinds"]), s)
                elif name == "combined":
                    f, eff = _rotor_fault(rng, c, tf, "partial")
                    s["faults"] += f + _gyro_fault(rng, c, tf, _pick(rng, c["gyro"]), s) + [_wind(rng, c["wind"])]
                elif name == "mismatch":
                    p = _pick(rng, sorted(c["parameters"]))
                    s["plant_parameters"] = mismatch_parameters(f"{p}*{_u(rng, c['parameters'][p])}", defaults)
                    if rng.uniform() < c["rotor_share"]:
                        f, eff = _rotor_fault(rng, c, tf, "partial")
                        s["faults"] += f
                elif name == "wind_noise":
                    s["faults"].append(_wind(rng, c["wind"]))
                elif name in ("step_10ms", "gauss_seidel"):
                    if rng.uniform() < c["rotor_share"]:
                        f, eff = _rotor_fault(rng, c, tf, "partial")
                        s["faults"] += f
                if c.get("order"):
                    s["order"] = c["order"]
                if c.get("noise"):
                    s["seed"] = int(rng.integers(1, 16))
                    s["noise"] = suite["noise"]
                s["faults"].sort(key=lambda f: f["time"])
                out.append({"id": s["name"], "split": split_name, "category": name, "base": base,
                            "rule_feasible": rule_feasible(suite, eff, s.get("plant_parameters", {}), defaults),
                            "scenario": s})
    if verdicts:
        v = load_verdicts(suite)
        missing = [c["id"] for c in out if c["id"] not in v]
        if missing:
            raise BenchError(f"bench/verdicts.json has no verdict for {len(missing)} case(s) ({missing[0]}, ...): "
                             f"run `quadfmu bench --verdicts`")
        for c in out:
            c["feasible"], c["verdict"] = v[c["id"]]["feasible"], v[c["id"]]
    return out


def load_verdicts(suite: dict) -> dict:
    """The oracle's verdict of every case (bench/verdicts.json, written by `quadfmu bench --verdicts`)."""
    if not VERDICTS.is_file():
        raise BenchError("bench/verdicts.json is missing: run `quadfmu bench --verdicts`")
    doc = json.loads(VERDICTS.read_text())
    if doc["suite_version"] != suite["version"]:
        raise BenchError(f"bench/verdicts.json is of suite {doc['suite_version']}, not {suite['version']}: "
                         f"run `quadfmu bench --verdicts`")
    return doc["verdicts"]


def oracle(suite_cases: list[dict], jobs: int | None = None, descent: bool = False) -> dict:
    """`quadsim feasible --batch` on the cases: {id: {"feasible", "mode", "margin", "effectiveness"}};
    `descent`: also, for a case without a steady hover, "descent" (the most lift a steady state gives
    and the slowest steady sink it leaves, m/s)."""
    lines = [json.dumps({"id": c["id"], "scenario": c["scenario"]}) for c in suite_cases]
    jobs = str(jobs or os.cpu_count() or 1)
    out = {}
    for r in scenario.quadsim_lines(["feasible", "--batch", "CASES", "--jobs", jobs], lines, error=BenchError):
        v = r["verdict"]
        margin = v["margin"]
        out[r["id"]] = {"feasible": v["feasible"], "mode": v["mode"],
                        "margin": None if margin is None else float(f"{margin:.4g}"),
                        "effectiveness": r["effectiveness"]}
        if descent and "descent" in r:
            out[r["id"]]["descent"] = r["descent"]
    return out


# --------------------------------------------------------------------------------------------
# Flying the cases: quadsim batch --jobs N, streamed, resumable, a crashing FMU contained
# --------------------------------------------------------------------------------------------

def _row(case: dict, answer: dict) -> dict:
    r = {"id": case["id"], "category": case["category"], "feasible": case["feasible"]}
    if "error" in answer:
        return {**r, "outcome": "error", "error": answer["error"]}
    m = answer.get("metrics") or {}
    r["outcome"] = m.get("outcome", "error")
    for k in ROW_METRICS:
        v = m.get(k)
        if isinstance(v, float):
            v = float(f"{v:.6g}") if math.isfinite(v) else None
        r[k] = v
    r["stop_reason"] = answer.get("stop_reason", "")
    return r


def _batch_lines(todo: list[dict], controller: str, mapping: dict | None) -> list[str]:
    lines = []
    for c in todo:
        line = {"id": c["id"], "scenario": {**c["scenario"], "controller": controller}}
        if mapping is not None:
            line["mapping"] = mapping
        lines.append(json.dumps(line))
    return lines


def runner_env(controller: Path) -> dict:
    """The environment of the quadsim processes. A pythonfmu FMU (generationTool PythonFMU) runs
    Python inside the host: its library takes libpython's symbols from the process, which quadsim
    (not a Python program) has only when libpython is preloaded; so for such an FMU this
    interpreter's libpython is preloaded (LD_PRELOAD) and its sys.path passed on (PYTHONPATH, where
    the FMU's script finds the pythonfmu package)."""
    import sysconfig
    import zipfile

    env = {**os.environ, "QUAD_FMU_DIR": os.environ.get("QUAD_FMU_DIR") or str(REPO_ROOT / "dist")}
    try:
        with zipfile.ZipFile(controller) as z:
            md = z.read("modelDescription.xml").decode(errors="replace")
    except (OSError, KeyError, zipfile.BadZipFile):
        return env
    if 'generationTool="PythonFMU' not in md:
        return env
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    names = [sysconfig.get_config_var(k) for k in ("INSTSONAME", "LDLIBRARY")]
    dirs = [Path(libdir), Path(libdir) / (sysconfig.get_config_var("MULTIARCH") or ""), Path(sys.base_prefix) / "lib"]
    found = [d / n for d in dirs for n in names if n and ".so" in n and (d / n).is_file()]
    if not found:
        raise BenchError(f"{controller} is a pythonfmu FMU: it runs Python inside the runner, which needs this "
                         f"Python's shared libpython ({', '.join(n for n in names if n)} in {libdir}) to preload, "
                         f"and there is none (Debian: apt-get install libpython3.{sys.version_info.minor})")
    lib = found[0]
    env["LD_PRELOAD"] = " ".join(x for x in (str(lib), os.environ.get("LD_PRELOAD", "")) if x)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    env["PYTHONHOME"] = sys.base_prefix
    return env


def _fly_local(todo: list[dict], controller: str, mapping: dict | None, jobs: int, take) -> None:
    """Runs `todo` in `quadsim batch` processes; a process that dies (a crashing FMU) is replaced
    by a new one for the cases it left; a case that kills a process alone is an error row."""
    binary = quadsim_binary()
    if not binary.is_file():
        raise BenchError(f"native runner not found at {binary}: build it with `cargo build --release -p quadsim`")
    env = runner_env(Path(controller))
    alone = False
    while todo:
        batch = todo[:1] if alone else todo
        with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
            f.write("\n".join(_batch_lines(batch, controller, mapping)) + "\n")
            path = f.name
        try:
            p = subprocess.Popen([str(binary), "batch", path, "--jobs", str(1 if alone else jobs), "--no-timing"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=REPO_ROOT)
            n = 0
            for line in p.stdout:
                if not line.endswith("\n"):
                    break  # cut off by the process dying
                take(batch[n], json.loads(line))
                n += 1
            err = p.stderr.read()
            rc = p.wait()
        finally:
            os.unlink(path)
        todo = todo[n:]
        if rc > 0 and n == 0:  # quadsim's own error (a bad plant, a bad flag), not a crash
            raise BenchError(f"quadsim batch failed ({rc}): {err.strip()[-2000:]}")
        if n < len(batch):
            if alone:  # this case kills the process on its own
                take(todo[0], {"id": todo[0]["id"], "error": f"the controller crashed the runner process "
                                                          f"(exit {rc}): {err.strip()[-500:]}"})
                todo = todo[1:]
                alone = False
            elif n == 0:
                alone = True
        else:
            alone = False


def _fly_dask(todo: list[dict], controller: Path, mapping: dict | None, scheduler: str, take,
              batch_size: int = 25) -> None:
    """On a Dask cluster, as campaigns do (quadfmu.campaign.run_batch_shipped: the plant, the
    controller and the runner sent to every worker once)."""
    import cloudpickle
    from dask.distributed import Client, as_completed

    from . import campaign

    cloudpickle.register_pickle_by_value(campaign)
    fmu_dir = Path(os.environ.get("QUAD_FMU_DIR") or REPO_ROOT / "dist")
    files = {"QuadrotorPlant.fmu": (fmu_dir / "QuadrotorPlant.fmu").read_bytes(),
             controller.name: controller.read_bytes(), "quadsim": quadsim_binary().read_bytes()}
    runner = os.environ.get("QUADSIM_ON_WORKERS") or None
    if runner:
        del files["quadsim"]
    client = Client(scheduler)
    try:
        [shipped] = client.scatter([files], broadcast=True)
        batches = [todo[i:i + batch_size] for i in range(0, len(todo), batch_size)]
        futures = {client.submit(campaign.run_batch_shipped, _batch_lines(b, controller.name, mapping), shipped,
                                 runner, pure=False): b for b in batches}
        for fut in as_completed(futures):
            for c, a in zip(futures[fut], fut.result()):
                take(c, a)
    finally:
        client.close()


def fly(controller: Path, out: Path, suite_cases: list[dict], *, jobs: int | None = None,
        mapping: dict | None = None, scheduler: str | None = None, quiet: bool = False,
        fresh: bool = False) -> list[dict]:
    """Flies every case not yet in out/results.jsonl (appended line by line; a rerun resumes, a
    torn last line is dropped) and returns the rows of `suite_cases`. `fresh`: the results already
    in `out` are discarded first (needed when they are of another FMU, suite or mapping)."""
    import hashlib

    out.mkdir(parents=True, exist_ok=True)
    log = out / "results.jsonl"
    # What the results in `out` are of: a rerun resumes only the same suite, FMU and mapping.
    stamp = {"suite_version": load_suite()["version"], "fmu_sha256": hashlib.sha256(controller.read_bytes()).hexdigest(),
             "mapping": mapping}
    stamp_file = out / "stamp.json"
    if fresh:
        log.unlink(missing_ok=True)
    if log.exists() and stamp_file.exists() and json.loads(stamp_file.read_text()) != stamp:
        raise BenchError(f"{out} holds results of another suite version, FMU or mapping (a rebuilt FMU is another "
                         f"FMU): pass --fresh to start over there, or give another --out")
    stamp_file.write_text(json.dumps(stamp) + "\n")
    done = load_log(log)
    todo = [c for c in suite_cases if c["id"] not in done]
    bar = _Bar(len(suite_cases), len(suite_cases) - len(todo), quiet)
    jobs = jobs or os.cpu_count() or 1
    with open(log, "a") as sink:
        def take(case, answer):
            r = _row(case, answer)
            done[r["id"]] = r
            sink.write(json.dumps(r) + "\n")
            sink.flush()
            bar.add(1)

        if todo:
            # One case first: a controller that does not fit gives one clear error, not N.
            first = []
            _fly_local(todo[:1], str(controller.resolve()), mapping, 1, lambda c, a: first.append((c, a)))
            (c0, a0), = first
            if "error" in a0 and "crashed the runner" not in a0["error"]:
                raise BenchError(a0["error"])
            take(c0, a0)
            rest = todo[1:]
            if scheduler:
                _fly_dask(rest, controller.resolve(), mapping, scheduler, take)
            else:
                _fly_local(rest, str(controller.resolve()), mapping, jobs, take)
    # The verdict is the suite's, not the flight's: the current one.
    return [{**done[c["id"]], "category": c["category"], "feasible": c["feasible"]} for c in suite_cases]


# --------------------------------------------------------------------------------------------
# The score
# --------------------------------------------------------------------------------------------

def _mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def score(rows: list[dict]) -> dict:
    """Per category and overall: cases, feasible, survived among feasible (rate), landed among
    infeasible (rate), outcomes, tracking error (mean RMS, worst), altitude lost after a fault,
    detection delay, control effort, saturation share; the score is the share of cases with the
    best outcome their verdict allows (feasible: survived; infeasible: landed or survived)."""
    def one(rs):
        feas = [r for r in rs if r["feasible"]]
        infe = [r for r in rs if not r["feasible"]]
        good = sum(r["outcome"] == "survived" for r in feas) + sum(r["outcome"] in ("landed", "survived") for r in infe)
        det = [r["detection_time_s"] - r["first_fault_s"] for r in rs
               if r.get("detection_time_s") is not None and r.get("first_fault_s") is not None
               and r["detection_time_s"] >= r["first_fault_s"]]
        return {
            "cases": len(rs), "feasible": len(feas),
            "survival_rate": (sum(r["outcome"] == "survived" for r in feas) / len(feas)) if feas else None,
            "landing_rate": (sum(r["outcome"] in ("landed", "survived") for r in infe) / len(infe)) if infe else None,
            "score": good / len(rs) if rs else None,
            "outcomes": {o: sum(r["outcome"] == o for r in rs) for o in OUTCOMES},
            "rms_error_m": _mean(r.get("rms_position_error_m") for r in rs),
            "worst_error_m": max((r["max_position_error_m"] for r in rs if r.get("max_position_error_m") is not None),
                                 default=None),
            "altitude_loss_m": _mean(r.get("altitude_loss_m") for r in rs),
            "detection_delay_s": _mean(det), "detected": len(det),
            "mean_motor_cmd": _mean(r.get("mean_motor_cmd") for r in rs),
            "saturation_share": _mean(r.get("saturation_share") for r in rs),
        }
    cats = sorted({r["category"] for r in rows}, key=lambda c: [x["name"] for x in load_suite()["categories"]].index(c))
    return {"overall": one(rows), "categories": {c: one([r for r in rows if r["category"] == c]) for c in cats}}


def scorecard(controller: str, rows: list[dict], suite: dict, split: str | None) -> dict:
    return {"controller": controller, "suite": suite["name"], "suite_version": suite["version"],
            "split": split or "all", "feasibility": "the oracle's verdict (crates/feasibility via quadsim feasible, bench/verdicts.json)", **score(rows), "cases": rows}


# --------------------------------------------------------------------------------------------
# Scorecards: JSON, markdown, HTML
# --------------------------------------------------------------------------------------------

OUTCOME_TEXT = (
    "**Outcome** (one definition, quadsim's metrics: `quadsim/src/metrics.rs`): **crashed** — the plant's crashed "
    "flag latched (touch-down faster than `crash_speed` = 1 m/s or tilted more than 60°); **survived** — not crashed, "
    "flew to the end, the altitude never more than 1 m below the reference after the first fault and the position "
    "error < 1 m at the end; **landed** — not crashed and on the ground (z < 0.05 m) at the end, so touched down "
    "slower than `crash_speed` (an infeasible case's best outcome); **lost** — neither. **Score**: the share of cases "
    "with the best outcome their feasibility verdict allows (feasible: survived; infeasible: landed or survived).")

COLUMNS = [("score", "score", "pct"), ("survival_rate", "survived (feasible)", "pct"),
           ("landing_rate", "landed (infeasible)", "pct"), ("rms_error_m", "RMS error m", "f3"),
           ("worst_error_m", "worst error m", "f2"), ("altitude_loss_m", "alt. lost m", "f3"),
           ("detection_delay_s", "detection s", "f3"), ("mean_motor_cmd", "effort", "f3"),
           ("saturation_share", "saturated", "pct")]


def _fmt(v, kind):
    if v is None:
        return "–"
    if kind == "pct":
        return f"{100 * v:.1f} %"
    return f"{v:.{kind[1]}f}"


def markdown(cards: list[dict]) -> str:
    """One table per category (and overall), a row per controller."""
    out = []
    sections = ["overall", *cards[0]["categories"]]
    for sec in sections:
        st = cards[0]["overall"] if sec == "overall" else cards[0]["categories"][sec]
        out.append(f"### {sec} ({st['cases']} cases, {st['feasible']} feasible)\n")
        out.append("| controller | " + " | ".join(c[1] for c in COLUMNS) + " | crashed | lost |")
        out.append("|---" * (len(COLUMNS) + 3) + "|")
        for card in sorted(cards, key=lambda c: -(c["overall"]["score"] or 0)):
            st = card["overall"] if sec == "overall" else card["categories"][sec]
            out.append(f"| {card['controller']} | " + " | ".join(_fmt(st[k], f) for k, _, f in COLUMNS)
                       + f" | {st['outcomes']['crashed']} | {st['outcomes']['lost']} |")
        out.append("")
    return "\n".join(out)


def _bars(cards: list[dict], highlight: str) -> str:
    """An inline SVG bar chart of the score per category, a bar per controller."""
    cats = ["overall", *cards[0]["categories"]]
    w_bar, gap, h = 10, 18, 160
    width = max(len(cats) * (len(cards) * w_bar + gap) + 40, 40 + 130 * len(cards))
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h + 70}" font-size="10">']
    for y in (0, 0.5, 1):
        yy = 10 + h * (1 - y)
        parts.append(f'<line x1="30" x2="{width}" y1="{yy}" y2="{yy}" stroke="#ddd"/>'
                     f'<text x="0" y="{yy + 3}">{int(100 * y)} %</text>')
    x = 40
    for cat in cats:
        for i, card in enumerate(cards):
            st = card["overall"] if cat == "overall" else card["categories"][cat]
            v = st["score"] or 0
            stroke = ' stroke="black" stroke-width="2"' if card["controller"] == highlight else ""
            parts.append(f'<rect x="{x}" y="{10 + h * (1 - v):.1f}" width="{w_bar - 1}" height="{h * v:.1f}" '
                         f'fill="{palette[i % len(palette)]}"{stroke}><title>{html.escape(card["controller"])} '
                         f'{cat}: {100 * v:.1f} %</title></rect>')
            x += w_bar
        parts.append(f'<text x="{x - len(cards) * w_bar / 2}" y="{h + 25}" text-anchor="middle">{cat}</text>')
        x += gap
    y = h + 45
    for i, card in enumerate(cards):
        parts.append(f'<rect x="{40 + 130 * i}" y="{y}" width="10" height="10" fill="{palette[i % len(palette)]}"/>'
                     f'<text x="{54 + 130 * i}" y="{y + 9}">{html.escape(card["controller"])}</text>')
    parts.append("</svg>")
    return "".join(parts)


def worst_runs(card: dict, n: int = 10) -> list[dict]:
    """The feasible cases the controller did not survive, largest position error first."""
    return sorted((r for r in card["cases"] if r["feasible"] and r["outcome"] != "survived"),
                  key=lambda r: -(r.get("max_position_error_m") or 0))[:n]


def flight_reports(controller: Path, card: dict, suite_cases: list[dict], out: Path, n: int,
                   mapping: dict | None = None) -> dict[str, str]:
    """Flight reports (quadfmu.report) of the `n` worst runs: {case id: path relative to out}."""
    from .report import Run, flight_report, read_csv

    by_id = {c["id"]: c for c in suite_cases}
    links = {}
    env = runner_env(controller)
    for r in worst_runs(card, n):
        c = by_id[r["id"]]
        run_dir = out / "runs" / r["id"]
        args = [str(quadsim_binary()), "run", "-", "--controller", str(controller.resolve()), "--out", str(run_dir),
                "--quiet", "--no-timing"]
        if mapping is not None:
            run_dir.mkdir(parents=True, exist_ok=True)
            (run_dir / "mapping.json").write_text(json.dumps(mapping))
            args += ["--mapping", str(run_dir / "mapping.json")]
        p = subprocess.run(args, input=json.dumps({**c["scenario"], "controller": controller.name}), text=True,
                           capture_output=True, env=env, cwd=REPO_ROOT)
        csv = run_dir / f"{controller.stem}.csv"
        if p.returncode != 0 or not csv.is_file():
            continue
        events = [(f["time"], f"{f['input']} {f.get('index', '')}".strip()) for f in c["scenario"].get("faults", [])]
        flight_report([Run(controller.stem, read_csv(csv))], out / "reports" / f"{r['id']}.html",
                      title=f"{controller.stem}: {r['id']} ({r['outcome']})", events=events,
                      description=f"benchmark case {r['id']}, category {r['category']}")
        links[r["id"]] = f"reports/{r['id']}.html"
    return links


def html_page(cards: list[dict], highlight: str, links: dict[str, str] | None = None) -> str:
    """A self-contained page in the flight report's style (quadfmu.report): a table per category."""
    def table(sec):
        st0 = cards[0]["overall"] if sec == "overall" else cards[0]["categories"][sec]
        rows = []
        for card in sorted(cards, key=lambda c: -(c["overall"]["score"] or 0)):
            st = card["overall"] if sec == "overall" else card["categories"][sec]
            cls = ' class="new"' if card["controller"] == highlight else ""
            rows.append(f"<tr{cls}><td>{html.escape(card['controller'])}</td>"
                        + "".join(f"<td>{_fmt(st[k], f)}</td>" for k, _, f in COLUMNS)
                        + f"<td>{st['outcomes']['crashed']}</td><td>{st['outcomes']['lost']}</td></tr>")
        head = "".join(f"<th>{html.escape(c[1])}</th>" for c in COLUMNS)
        return (f"<h2>{sec} <small>({st0['cases']} cases, {st0['feasible']} feasible)</small></h2><table>"
                f"<tr><th>controller</th>{head}<th>crashed</th><th>lost</th></tr>{''.join(rows)}</table>")

    mine = next((c for c in cards if c["controller"] == highlight), cards[0])
    links = links or {}
    worst = worst_runs(mine)

    def case_cell(r):
        if r["id"] in links:
            return f'<a href="{html.escape(links[r["id"]])}">{html.escape(r["id"])}</a> (flight report)'
        return html.escape(r["id"])
    worst_rows = "".join(f"<tr><td>{case_cell(r)}</td><td>{r['outcome']}</td>"
                         f"<td>{_fmt(r.get('max_position_error_m'), 'f2')}</td></tr>" for r in worst)
    outcome = html.escape(OUTCOME_TEXT.replace("**", "").replace("`", ""))
    sections = "".join(table(s) for s in ["overall", *cards[0]["categories"]])
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Benchmark: {html.escape(highlight)}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 2em; color: #222; max-width: 1100px; }}
h1 {{ font-size: 1.5em; }} h2 {{ font-size: 1.15em; margin-top: 1.5em; }}
table {{ border-collapse: collapse; margin: 0.5em 0; }}
td, th {{ border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; white-space: nowrap; }}
td:first-child, th:first-child {{ text-align: left; }}
tr.new {{ background: #fff3c4; font-weight: bold; }}
.meta {{ color: #555; }}
</style></head><body>
<h1>Benchmark scorecard: {html.escape(highlight)}</h1>
<p class="meta">suite {html.escape(mine['suite'])} {html.escape(mine['suite_version'])}, split {mine['split']},
{mine['overall']['cases']} cases; feasibility: {html.escape(mine['feasibility'])}.
Reproduce a case: <code>quadfmu bench --case ID CONTROLLER.fmu</code> writes its scenario file.</p>
<p>{outcome}</p>
{_bars(cards, highlight)}
{sections}
<h2>Worst feasible runs of {html.escape(highlight)}</h2>
<table><tr><th>case</th><th>outcome</th><th>worst error m</th></tr>{worst_rows}</table>
</body></html>
"""


def committed(name: str) -> dict | None:
    p = RESULTS / f"{name}.json"
    return json.loads(p.read_text()) if p.is_file() else None


def cards_for_split(card: dict, split: str | None) -> dict:
    """A committed scorecard restricted to one split (scores recomputed from its rows)."""
    rows = [r for r in card["cases"] if split in (None, "all") or r["id"].startswith(split + "-")]
    return {**card, "split": split or "all", **score(rows), "cases": rows}


def leaderboard(split: str = "heldout") -> str:
    """docs/benchmark.md: the suite, the outcome, the splits, how to submit; the table of the
    six shipped controllers on `split` from bench/results/*.json."""
    suite = load_suite()
    cards = [cards_for_split(c, split) for c in (committed(n) for n in SHIPPED) if c is not None]
    cats = "\n".join(f"| {c['name']} | {c['count']} | {', '.join(c['bases'])} | {c.get('step', suite['step'])} s |"
                     for c in suite["categories"])
    n_split = sum(c["count"] for c in suite["categories"])
    every = cases(suite)
    n_all, n_infeasible = len(every), sum(not c["feasible"] for c in every)
    n_differ = sum(c["feasible"] != c["rule_feasible"] for c in every)
    return f"""<!-- Generated by `quadfmu bench --regenerate` from bench/suite.json and bench/results/*.json; do not edit. -->
# Benchmark: any controller FMU against the fault suite

`quadfmu bench CONTROLLER.fmu` flies the versioned fault suite (`bench/suite.json`, {suite['name']}
version {suite['version']}) through the native runner (`quadsim batch --jobs N`, every core) and writes
a scorecard (JSON, markdown, a self-contained HTML page) with the controller beside the six shipped
ones. This page reports the **held-out** split ({n_split} cases per controller).

## The suite

Each split draws {n_split} cases from the spaces in `bench/suite.json` with its own fixed seed
(numpy's `default_rng([split seed, category index])`, `python/quadfmu/bench.py`, `cases`); every
case flies {suite['duration']:g} s from hover at {suite['start'][2]:g} m. A change of any number in the
suite is a new version.

| category | cases per split | trajectories | step |
|---|---|---|---|
{cats}

* **healthy**: steps of 1–4 m in x, y or z, of 0.3–1.5 rad in yaw, the circle, a figure of eight
  (dense set points written inline, so a case needs no file).
* **rotor**: partial (effectiveness 0.2–0.8), complete and sequential (a second rotor 1–3 s later)
  losses, in hover and in forward flight at 1.5 m/s.
* **gyro**: bias (±0.3 rad/s), drift (±0.05 rad/s²), a dead axis, a stuck axis (±0.5 rad/s), a
  scale error (0.5–1.5) and an inverted sign (`gyro_scale = -1`) on one axis.
* **combined**: a partial or complete rotor loss with a gyro bias or drift, wind up to 4 m/s and
  sensor noise.
* **mismatch**: the plant's mass, inertia, rotor thrust, rotor time constant or arm length off the
  controllers' assumption, half of the cases with a partial rotor loss.
* **wind_noise**: steady wind up to 6 m/s from any direction, sensor noise.
* **step_10ms**: 10 ms communication steps (the rest fly 5 ms), healthy or a partial loss.
* **gauss_seidel**: the other exchange order (the scenario's `order`): the controller steps first
  and its new output drives the plant's step; every other case flies the Jacobi order (both FMUs
  step from the values exchanged at the communication point, the Python master's sequence).

## The outcome

{OUTCOME_TEXT}

## Feasibility

Each case carries the verdict of the feasibility oracle (`crates/feasibility`: does a steady hover,
static or relaxed — spinning about the vertical with the remaining rotors — exist for the plant's
airframe and the rotor effectiveness left once every fault of the case has happened, with what
thrust margin), computed by `quadsim feasible` and committed in `bench/verdicts.json`
(`quadfmu bench --verdicts` recomputes it, a few minutes). {n_infeasible} of the {n_all} cases are
infeasible. The oracle differs from the simple rule used before it ("{suite['feasibility']['rule']}")
on {n_differ} cases, all of which the rule calls feasible and the oracle does not: two adjacent
rotors lost, one or both only partly, leaving too little thrust where it is needed (the reverse
never happens here). Survival is scored among feasible cases; infeasible cases
are scored on a controlled touch-down (landed).

## The splits

The suite has a **public** split (seed {suite['splits']['public']['seed']}: develop and tune on it) and a
**held-out** split (seed {suite['splits']['heldout']['seed']}), drawn from the same spaces. This page
reports the held-out split only; no controller was tuned on it (the six were tuned before the
benchmark existed).

## Leaderboard (held-out split)

{markdown(cards) if cards else '(no committed results)'}

## Submitting a controller

1. Build an FMI 2.0 Co-Simulation FMU with the project's interface (README, "Controller
   interface"): it runs as is. One with other names or conventions (NED/FRD signs, its own motor
   order, throttle in another range) runs through a mapping file (`bench/mappings/*.json`, see
   `bench/mappings/README.md`): `quadfmu bench MINE.fmu --mapping bench/mappings/mine.json`.
2. `quadfmu bench MINE.fmu` (all cases; `--split public` while tuning; `--jobs N`;
   `--scheduler ADDRESS` on a Dask cluster) writes `bench-out/MINE/scorecard.{{json,md,html}}`; an
   interrupted run resumes from `bench-out/MINE/results.jsonl`.
3. Send the scorecard's JSON with the FMU; the held-out numbers are the ones compared.

The six shipped controllers' results (`bench/results/<controller>.json`, every case of both splits)
are regenerated by `quadfmu bench --regenerate`, which also rewrites this page.
"""


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------

def write_card(out: Path, card: dict, others: list[dict], links: dict[str, str] | None = None) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / "scorecard.json").write_text(json.dumps(card, indent=1) + "\n")
    cards = [card, *[o for o in others if o["controller"] != card["controller"]]]
    (out / "scorecard.md").write_text(f"# Benchmark scorecard: {card['controller']}\n\n{OUTCOME_TEXT}\n\n"
                                      + markdown(cards))
    (out / "scorecard.html").write_text(html_page(cards, card["controller"], links))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="quadfmu bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("controllers", nargs="*", type=Path, help="controller FMUs (paths or names in dist/)")
    ap.add_argument("--split", choices=["public", "heldout"], help="one split only (default: both)")
    ap.add_argument("--limit", type=int, help="only the first N cases of each category (a quick subset)")
    ap.add_argument("--jobs", type=int, help="quadsim batch threads (default: every core)")
    ap.add_argument("--mapping", type=Path, help="a mapping file for a controller with other names (bench/mappings)")
    ap.add_argument("--scheduler", help="a Dask scheduler address (as the campaigns)")
    ap.add_argument("--out", type=Path, default=Path("bench-out"), help="folder of the scorecards (default bench-out)")
    ap.add_argument("--reports", type=int, default=3, metavar="N",
                    help="flight reports of the N worst feasible runs, linked from the scorecard (default 3; 0: none)")
    ap.add_argument("--case", help="print the scenario file of one case (to fly it with quadsim run)")
    ap.add_argument("--regenerate", action="store_true",
                    help="fly the six shipped controllers on the whole suite, rewrite bench/results and docs/benchmark.md")
    ap.add_argument("--verdicts", action="store_true",
                    help="rerun the feasibility oracle (quadsim feasible) on every case, rewrite bench/verdicts.json")
    ap.add_argument("--fresh", action="store_true",
                    help="discard the results already in OUT/<controller> instead of resuming them (a rerun resumes "
                         "only the same FMU, suite and mapping)")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    suite = load_suite()
    fmu_dir = Path(os.environ.get("QUAD_FMU_DIR") or REPO_ROOT / "dist")
    try:
        if a.verdicts:
            every = cases(suite, verdicts=False)
            t0 = time.perf_counter()
            v = oracle(every, a.jobs)
            VERDICTS.write_text(json.dumps({"suite_version": suite["version"],
                                            "source": "quadsim feasible (crates/feasibility), the final rotor "
                                                      "effectiveness of each case on its plant parameters",
                                            "verdicts": v}, indent=None, separators=(",", ":")) + "\n")
            if not a.quiet:
                sys.stderr.write(f"{len(v)} verdicts in {time.perf_counter() - t0:.1f} s\n")
            if not a.regenerate:
                return 0
        all_cases = cases(suite, a.split)
        if a.case:
            c = next((c for c in all_cases if c["id"] == a.case), None)
            if c is None:
                raise BenchError(f"no case {a.case!r} in the suite")
            print(json.dumps({**c["scenario"], "controller": str(a.controllers[0]) if a.controllers else "QuadPID.fmu"},
                             indent=1))
            return 0
        if a.limit:
            seen: dict = {}
            all_cases = [c for c in all_cases if seen.setdefault((c["split"], c["category"]), []).append(1) is None
                         and len(seen[(c["split"], c["category"])]) <= a.limit]
        mapping = json.loads(a.mapping.read_text()) if a.mapping else None
        if a.regenerate:
            RESULTS.mkdir(parents=True, exist_ok=True)
            for name in SHIPPED:
                t0 = time.perf_counter()
                if not a.quiet:
                    sys.stderr.write(f"{name}\n")
                rows = fly(fmu_dir / f"{name}.fmu", a.out / name, all_cases, jobs=a.jobs, quiet=a.quiet,
                           scheduler=a.scheduler, fresh=a.fresh)
                card = scorecard(name, rows, suite, a.split)
                (RESULTS / f"{name}.json").write_text(json.dumps(card, indent=None, separators=(",", ":")) + "\n")
                if not a.quiet:
                    sys.stderr.write(f"{name}: {len(rows)} cases in {time.perf_counter() - t0:.1f} s\n")
            (REPO_ROOT / "docs" / "benchmark.md").write_text(leaderboard())
            return 0
        if not a.controllers:
            ap.error("name at least one controller FMU (or --regenerate)")
        others = [cards_for_split(c, a.split) for c in (committed(n) for n in SHIPPED) if c is not None]
        for fmu in a.controllers:
            path = fmu if fmu.is_file() else fmu_dir / fmu.name
            if not path.is_file():
                raise BenchError(f"{fmu}: no such FMU (nor {path})")
            t0 = time.perf_counter()
            rows = fly(path, a.out / path.stem, all_cases, jobs=a.jobs, mapping=mapping, scheduler=a.scheduler,
                       quiet=a.quiet, fresh=a.fresh)
            wall = time.perf_counter() - t0
            card = scorecard(path.stem, rows, suite, a.split)
            if a.limit:
                ids = {r["id"] for r in rows}
                others_here = [{**o, **score([r for r in o["cases"] if r["id"] in ids]),
                                "cases": [r for r in o["cases"] if r["id"] in ids]} for o in others]
            else:
                others_here = others
            links = flight_reports(path, card, all_cases, a.out / path.stem, a.reports, mapping) if a.reports else {}
            write_card(a.out / path.stem, card, others_here, links)
            o = card["overall"]
            print(json.dumps({"controller": path.stem, "cases": o["cases"], "wall_s": round(wall, 2),
                              "score": o["score"], "survival_rate": o["survival_rate"],
                              "landing_rate": o["landing_rate"], "outcomes": o["outcomes"],
                              "scorecard": str(a.out / path.stem / "scorecard.html")}))
    except (BenchError, CampaignError) as e:
        print(f"quadfmu bench: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
