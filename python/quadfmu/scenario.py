"""Scenario files (scenarios/*.json, schema scenarios/schema.json): reading, expansion, runs, metrics.

The native runner (quadsim/, ``quadsim expand`` and ``quadsim metrics``) is the one definition of
what a scenario file means: its checks, the reference at each communication point, the plant's
start values and input events, and the metrics of a run. This module asks it and flies the
answer with the Python master, so the two runners cannot drift apart (the trajectories are
bit-identical, tests/python/test_native_runner.py).

``load`` reads and checks a file (``ScenarioError`` names the file and the field, or the line and
column of invalid JSON); ``reference``, ``plant_events`` and ``plant_parameters`` give what the
master takes; ``fly`` flies a scenario (its study variants, or one controller) with the native
runner, ``quadsim run`` -- the engine of the studies --, and reads back its CSVs and metrics;
``run`` flies one closed loop with the Python master (``quadfmu.master.run_closed_loop``, the
readable cross-check of the runner); ``metrics`` scores a run of either. ``step_response`` is the
one Python step-response definition, for a signal or a window the runner's metrics do not score.
The command line is ``studies/scenario.py``. Needs the runner built:
``cargo build --release -p quadsim`` (or ``$QUADSIM``).
"""

from __future__ import annotations

import bisect
import functools
import json
import os
import math
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import master
from .master import REPO_ROOT

SCHEMA = REPO_ROOT / "scenarios" / "schema.json"


class ScenarioError(ValueError):
    """A scenario file that does not follow the schema; the message names the file and the field."""


def quadsim_binary() -> Path:
    """$QUADSIM, else <cargo target dir>/release/quadsim."""
    if os.environ.get("QUADSIM"):
        return Path(os.environ["QUADSIM"])
    target = Path(os.environ.get("CARGO_TARGET_DIR") or REPO_ROOT / "target")
    return (target if target.is_absolute() else REPO_ROOT / target) / "release" / "quadsim"


def _quadsim(args: list[str], stdin: str | None = None) -> str:
    binary = quadsim_binary()
    if not binary.is_file():
        raise ScenarioError(f"the native runner, which reads scenario files, is not built at {binary}: "
                            "cargo build --release -p quadsim (or set QUADSIM)")
    p = subprocess.run([str(binary), *args], input=stdin, capture_output=True, text=True)
    if p.returncode != 0:
        raise ScenarioError(p.stderr.strip().removeprefix("quadsim: "))
    return p.stdout


def quadsim_lines(command: list[str], lines: list[str], error: type[Exception] = ScenarioError) -> list[dict]:
    """Runs quadsim on JSON lines written to a temporary file (`command`'s token "CASES" is its
    path, e.g. ["batch", "CASES", "--jobs", "2"]); returns the answer's lines, parsed. A failing
    run, or an answer line {"id", "error"}, raises `error` naming the command (and the case)."""
    binary = quadsim_binary()
    if not binary.is_file():
        raise ScenarioError(f"the native runner is not built at {binary}: cargo build --release -p quadsim "
                            "(or set QUADSIM)")
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
        f.write("\n".join(lines) + "\n")
        path = f.name
    try:
        p = subprocess.run([str(binary), *(path if a == "CASES" else a for a in command)],
                           capture_output=True, text=True)
    finally:
        os.unlink(path)
    if p.returncode != 0:
        raise error(f"quadsim {command[0]} failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    answers = [json.loads(line) for line in p.stdout.splitlines() if line.strip()]
    for r in answers:
        if "error" in r:
            raise error(f"quadsim {command[0]}: {r.get('id')}: {r['error']}")
    return answers


def _origin(s: dict) -> list[str]:
    return ["--dir", s.get("_dir", "."), "--origin", s.get("_path", "-")]


def _text(s: dict) -> str:
    """The scenario as the runner reads it (without this module's bookkeeping keys)."""
    return json.dumps({k: v for k, v in s.items() if not k.startswith("_")}, sort_keys=True)


@functools.lru_cache(maxsize=32)
def _expanded(text: str, dir_: str, origin: str) -> dict:
    return json.loads(_quadsim(["expand", "-", "--dir", dir_, "--origin", origin], stdin=text))


def expanded(s: dict) -> dict:
    """``quadsim expand`` of the scenario as it is now (a changed ``duration`` included)."""
    return _expanded(_text(s), s.get("_dir", "."), s.get("_path", "-"))


def load(path: str | Path) -> dict:
    """Reads and checks a scenario file: the file's JSON, as a dict, once the runner accepted it."""
    path = Path(path)
    _quadsim(["expand", "--check", str(path)])  # the checks (and their wording) are the runner's
    data = json.loads(path.read_text())
    data["_dir"] = str(path.parent)
    data["_path"] = str(path)
    return data


def reference(s: dict):
    """t -> {'position_ref': [x, y, z], 'yaw_ref': yaw}: the runner's reference at the
    communication point t (the nearest one, for a t between points)."""
    e = expanded(s)
    times, ref = e["time"], e["reference"]

    def f(t: float) -> dict:
        k = bisect.bisect_left(times, t)
        if k == len(times) or (k > 0 and t - times[k - 1] < times[k] - t):
            k -= 1
        x, y, z, yaw = ref[k]
        return {"position_ref": [x, y, z], "yaw_ref": yaw}
    return f


def plant_events(s: dict) -> list:
    """[(time, {input name: value})], sorted by time: the fault schedule."""
    return [(t, dict(values)) for t, values in expanded(s)["events"]]


def plant_parameters(s: dict, variant: dict | None = None) -> dict:
    """The plant's start values in the order to set them (a study variant's, given its entry)."""
    e = expanded(s)
    if variant is not None and variant.get("label") is not None:
        e = next(v for v in e["variants"] if v["label"] == variant["label"])
    return dict((n, v) for n, v in e["plant_start_values"])


def controller_parameters(s: dict, variant: dict | None = None) -> dict:
    """The controller's start values (a study variant's merged over the file's, given its entry)."""
    e = expanded(s)
    if variant is not None and variant.get("label") is not None:
        return next(v for v in e["variants"] if v["label"] == variant["label"])["controller_parameters"]
    return e["scenario"]["controller_parameters"]


class Progress:
    """A progress bar on stderr, driven by the reference function the master calls each step."""

    def __init__(self, label: str, duration: float):
        self.label, self.duration, self.shown = label, duration, -1
        self.tty = sys.stderr.isatty()

    def __call__(self, t: float):
        pct = int(100 * min(t / self.duration, 1.0))
        if pct != self.shown and (pct % 5 == 0 or self.tty):
            self.shown = pct
            bar = "#" * (pct // 5)
            sys.stderr.write(f"\r{self.label:<28} [{bar:<20}] {pct:3d} %")
            sys.stderr.flush()
            if pct == 100:
                sys.stderr.write("\n")


def run(s: dict, controller: master.Model, plant: master.Model, progress: bool = True,
        variant: dict | None = None) -> master.Result:
    """One closed-loop run; ``variant`` (an entry of the file's "compare") adds its parameters."""
    if s.get("order", "jacobi") != "jacobi":
        raise ScenarioError(f"{s.get('_path', '-')}: order {s['order']!r}: the Python master flies the jacobi order "
                            f"only; run it with quadsim (`target/release/quadsim run`)")
    ref = reference(s)
    variant = variant or {}
    bar = Progress(variant.get("label", controller.model_identifier), s["duration"]) if progress else None
    def reference_with_progress(t):
        if bar:
            bar(t)
        return ref(t)
    return master.run_closed_loop(
        s["duration"], s["step"], plant=plant, controller=controller,
        plant_parameters=plant_parameters(s, variant if variant else None),
        controller_parameters=controller_parameters(s, variant if variant else None),
        reference=reference_with_progress, plant_inputs=plant_events(s) or None,
        record=["position", "velocity", "attitude", "body_rate", "motor_cmd", "rotor_thrust", "crashed",
                "position_ref", "yaw_ref", "detection_time"])


def metrics(s: dict, r: master.Result) -> dict:
    """``quadsim metrics`` of the run: position error (mean, RMS, max, late mean, final), peak
    tilt, crash, the outcome (survived / landed / lost / crashed); for a "steps" reference the step response of the axis that moves most; for a
    rotor fault the altitude lost after it and the error 5 s after it; a controller's detection
    time where it reports one. NaN where the runner
    writes null (no crash: ``crashed_at_s`` is None)."""
    # motor_cmd when recorded: the control effort and saturation metrics (as the runner's).
    names = ["position", "position_ref", "attitude", *(["motor_cmd"] if "motor_cmd" in r else [])]
    columns = {"time": np.asarray(r.t, dtype=float)}
    for n in names:
        a = np.asarray(r[n], dtype=float)
        for k in range(a.shape[1]):
            columns[f"{n}[{k + 1}]"] = a[:, k]
    columns["yaw_ref"] = np.asarray(r["yaw_ref"], dtype=float)
    columns["crashed"] = np.asarray(r["crashed"], dtype=bool).astype(float)
    if "detection_time" in r:
        columns["detection_time"] = np.asarray(r["detection_time"], dtype=float)
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write(",".join(columns) + "\n")
        rows = np.column_stack(list(columns.values()))
        f.writelines(",".join(repr(float(x)) for x in row) + "\n" for row in rows)
        path = f.name
    try:
        m = json.loads(_quadsim(["metrics", "-", "--csv", path, *_origin(s)], stdin=_text(s)))
    finally:
        os.unlink(path)
    if m is None:
        raise ScenarioError(f"{s.get('_path', '-')}: the run recorded no signals to score")
    return {k: (float("nan") if v is None and k != "crashed_at_s" else v) for k, v in m.items()}


# --------------------------------------------------------------------------
# Flying a scenario with the native runner
# --------------------------------------------------------------------------

@dataclass
class Flight:
    """One run of ``quadsim run``: its label, controller, metrics (as the runner wrote them: None
    where it writes null), stop reason and recorded columns (``time`` and every signal, array
    elements as ``position[1]`` ...). ``f["position"]`` gives an (N, 3) array, as a master Result."""

    label: str
    controller: str
    metrics: dict
    stop_reason: str
    data: dict

    @property
    def t(self) -> np.ndarray:
        return self.data["time"]

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self.data:
            return self.data[name]
        cols = sorted((int(k[len(name) + 1:-1]), k) for k in self.data
                      if k.startswith(name + "[") and k.endswith("]"))
        if not cols:
            raise KeyError(name)
        return np.column_stack([self.data[k] for _, k in cols])

    def until_crash(self) -> "Flight":
        """The rows up to the first one where ``crashed`` is set (what the Python master records with
        ``stop_on_crash``: the runner flies on to the end)."""
        hit = np.nonzero(self.data["crashed"] != 0)[0]
        if not hit.size:
            return self
        n = int(hit[0]) + 1
        return Flight(self.label, self.controller, self.metrics, f"crashed at t={self.t[n - 1]:.3f} s",
                      {k: v[:n] for k, v in self.data.items()})


def _read_csv(path: Path) -> dict:
    with open(path) as f:
        names = f.readline().strip().split(",")
        values = np.loadtxt(f, delimiter=",", ndmin=2)
    return {n: values[:, j] for j, n in enumerate(names)}


def fly(s: dict | str | Path, controller: str | None = None, *, duration: float | None = None,
        out: str | Path | None = None, csv: bool = True) -> dict[str, Flight]:
    """Flies a scenario with the native runner:
    ``quadsim run FILE [--controller FMU] [--duration S] --out DIR --quiet``; every study variant of
    the file (its "compare" list), or ``controller`` alone. ``s`` is a file, or a scenario as
    ``load`` returns it (possibly edited: it is written to a file in the output folder first).
    Returns {label: Flight} in the runner's order; ``csv=False`` reads the metrics only. The
    CSVs stay in ``out`` if given, else in a temporary folder removed afterwards."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(out) if out is not None else Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        if isinstance(s, dict):
            ref = s.get("reference") or {}
            if ref.get("kind") == "table" and not Path(ref["csv"]).is_absolute():
                # a table is relative to the scenario file: to the file's folder, not the temporary one
                s = {**s, "reference": {**ref, "csv": str((Path(s.get("_dir", ".")) / ref["csv"]).resolve())}}
            path = Path(tmp) / f"{s.get('name', 'scenario')}.json"
            path.write_text(_text(s))
        else:
            path = Path(s)
        args = ["run", str(path), "--out", str(folder), "--quiet"]
        if controller is not None:
            args += ["--controller", controller]
        if duration is not None:
            args += ["--duration", repr(float(duration))]
        if not csv:
            args.append("--no-csv")
        flights = {}
        for line in _quadsim(args).splitlines():
            r = json.loads(line)
            label = r["label"]
            data = _read_csv(folder / f"{label.replace(' ', '_').replace('/', '_')}.csv") if csv else {}
            flights[label] = Flight(label, r["controller"], r["metrics"], r.get("stop_reason", ""), data)
        return flights


def step_response(t: np.ndarray, y: np.ndarray, t0: float, initial: float, target: float,
                  band: float = 0.02, t1: float | None = None) -> dict:
    """The step response of ``y`` from ``initial`` to ``target`` at ``t0`` (on ``t0 <= t <= t1``):
    rise time (10-90 %, s), settling time (s after ``t0`` from which ``|y - target| <= band *
    |target - initial|`` holds to the end of the window; inf if it never does), overshoot (% of
    the step), peak progress and the final value.

    The one Python definition of a step response, for what ``quadsim metrics`` does not score:
    it scores the axis of a "steps" reference that moves most over the whole run, and a study asks
    also for the yaw, for one leg of a square, or for a step at a band of its own."""
    t1 = t[-1] if t1 is None else t1
    sel = (t >= t0) & (t <= t1 + 1e-9)
    ts, ys = t[sel] - t0, y[sel]
    step = target - initial
    s = (ys - initial) / step  # 0 -> 1 progress

    def first(cond):
        k = np.nonzero(cond)[0]
        return float(ts[k[0]]) if k.size else math.inf
    out = np.nonzero(np.abs(ys - target) > band * abs(step))[0]
    settle = 0.0 if out.size == 0 else (float(ts[out[-1] + 1]) if out[-1] + 1 < ts.size else math.inf)
    return {"rise_s": first(s >= 0.9) - first(s >= 0.1), "settle_s": settle,
            "overshoot_pct": max(0.0, float(np.max(s) - 1.0)) * 100.0, "final": float(ys[-1])}


def feasibility(s: dict) -> dict:
    """``quadsim feasible`` of the scenario: the feasibility oracle's verdict (crates/feasibility) for
    its airframe (preset and plant parameters) with the rotor effectiveness left after every scheduled
    rotor fault — ``{"effectiveness", "verdict": {"feasible", "mode", "margin", "thrusts", "headroom",
    "spin_rate", "tilt", "binding", ...}}``. Does a steady flight state that holds altitude exist, and
    with what margin: the physics a controller is judged against."""
    return json.loads(_quadsim(["feasible", "-", *_origin(s)], stdin=_text(s)))
