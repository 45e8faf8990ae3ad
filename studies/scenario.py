"""Run a scenario file against one or more controller FMUs.

    cargo run --release -p packaging
    .venv/bin/python studies/scenario.py scenarios/rotor_loss_12s.json
    .venv/bin/python studies/scenario.py scenarios/rotor_loss_12s.json --controller dist/QuadPID.fmu
    .venv/bin/python studies/scenario.py scenarios/climb_10m.json --compare QuadPID.fmu QuadFuzzyPID.fmu

A scenario (JSON, schema in scenarios/schema.json) names the airframe, the
controller, the reference (hold, steps, square, circle, or a CSV table), the
fault schedule (rotor effectiveness, gyro bias/drift/scale, disturbances,
wind: each with a start time and a value that holds from then on), noise and
seed, duration and communication step. A bad file is refused with the field
that is wrong. Writes into --out (default studies/out/<scenario name>/):
<controller>.csv (every recorded signal), metrics.json, and <name>.png; with
several controllers one table and one figure compare them.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import jsonschema
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

import cosim  # noqa: E402

SCHEMA = ROOT / "scenarios" / "schema.json"
INPUT_LEN = {"rotor_effectiveness": 4, "gyro_bias": 3, "gyro_drift": 3, "gyro_scale": 3, "force_disturbance": 3,
             "torque_disturbance": 3, "wind": 3}


class ScenarioError(ValueError):
    """A scenario file that does not follow the schema; the message names the file and the field."""


def _field(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def load(path: str | Path) -> dict:
    """Reads and validates a scenario file."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ScenarioError(f"{path}: line {e.lineno}, column {e.colno}: not valid JSON ({e.msg})") from None
    schema = json.loads(SCHEMA.read_text())
    # best_match descends into oneOf/anyOf to the error of the branch that
    # fits best (the reference's kind, a fault value's list form), so the
    # message names the field the user got wrong.
    error = jsonschema.exceptions.best_match(jsonschema.Draft202012Validator(schema).iter_errors(data))
    if error is not None:
        raise ScenarioError(f"{path}: {_field(error.absolute_path)}: {error.message}")
    for k, f in enumerate(data.get("faults", [])):
        n = INPUT_LEN[f["input"]]
        v = f.get("value")
        if v is None:
            raise ScenarioError(f"{path}: faults[{k}].value: missing")
        if isinstance(v, list) and len(v) != n:
            raise ScenarioError(f"{path}: faults[{k}].value: {f['input']} has {n} elements, got {len(v)}")
        if not isinstance(v, list) and "index" not in f:
            raise ScenarioError(f"{path}: faults[{k}].index: a single value needs the element (1..{n})")
        if f.get("index", 1) > n:
            raise ScenarioError(f"{path}: faults[{k}].index: {f['input']} has elements 1..{n}")
    if data["reference"]["kind"] == "table":
        table = (path.parent / data["reference"]["csv"])
        if not table.is_file():
            raise ScenarioError(f"{path}: reference.csv: {table} does not exist")
    data["_dir"] = str(path.parent)
    return data


def reference(s: dict):
    """t -> {'position_ref': [x, y, z], 'yaw_ref': yaw}."""
    r = s["reference"]
    kind = r["kind"]
    if kind == "hold":
        pos, yaw = r.get("position", s.get("initial_position", [0, 0, 1])), r.get("yaw", 0.0)
        return lambda t: {"position_ref": pos, "yaw_ref": yaw}
    if kind == "steps":
        steps = sorted(r["steps"], key=lambda x: x["time"])
        def f(t):
            cur = steps[0]
            for st in steps:
                if st["time"] <= t + 1e-12:
                    cur = st
            return {"position_ref": cur["position"], "yaw_ref": cur.get("yaw", 0.0)}
        return f
    if kind == "square":
        start, side, leg, z = r.get("start", 0.0), r["side"], r["leg_time"], r["altitude"]
        corners = [(0, 0), (side, 0), (side, side), (0, side), (0, 0)]
        def f(t):
            if t < start:
                return {"position_ref": [0.0, 0.0, r.get("climb_to", z)], "yaw_ref": 0.0}
            k = min(int((t - start) // leg), 4)
            x, y = corners[k]
            return {"position_ref": [x, y, z], "yaw_ref": 0.0}
        return f
    if kind == "circle":
        a, w, ph, c = r["radius"], r["omega"], r.get("phase", 0.0), r["center"]
        return lambda t: {"position_ref": [c[0] + a * math.sin(w * t + ph), c[1] + a * math.cos(w * t + ph), c[2]],
                          "yaw_ref": 0.0}
    table = np.genfromtxt(Path(s["_dir"]) / r["csv"], delimiter=",", names=True)
    def f(t):
        k = max(int(np.searchsorted(table["time"], t + 1e-12, side="right")) - 1, 0)
        row = table[k]
        yaw = float(row["yaw"]) if "yaw" in table.dtype.names else 0.0
        return {"position_ref": [float(row["x"]), float(row["y"]), float(row["z"])], "yaw_ref": yaw}
    return f


def plant_events(s: dict) -> list:
    events = []
    for f in s.get("faults", []):
        v = f["value"]
        if isinstance(v, list):
            values = {f"{f['input']}[{k + 1}]": x for k, x in enumerate(v)}
        else:
            values = {f"{f['input']}[{f['index']}]": v}
        events.append((f["time"], values))
    return sorted(events, key=lambda e: e[0])


def plant_parameters(s: dict) -> dict:
    p = {"airframe": s.get("airframe", 1), "initial_position": s.get("initial_position", [0, 0, 1]),
         "noise_seed": s.get("seed", 0)}
    for k, v in s.get("noise", {}).items():
        p[f"{k}_noise_std"] = v
    p.update(s.get("plant_parameters", {}))
    return p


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


def run(s: dict, controller: cosim.Model, plant: cosim.Model, progress: bool = True) -> cosim.Result:
    ref = reference(s)
    bar = Progress(controller.model_identifier, s["duration"]) if progress else None
    def reference_with_progress(t):
        if bar:
            bar(t)
        return ref(t)
    return cosim.run_closed_loop(
        s["duration"], s["step"], plant=plant, controller=controller,
        plant_parameters=plant_parameters(s), controller_parameters=s.get("controller_parameters", {}),
        reference=reference_with_progress, plant_inputs=plant_events(s) or None,
        record=["position", "velocity", "attitude", "body_rate", "motor_cmd", "rotor_thrust", "crashed",
                "position_ref", "yaw_ref"])


def metrics(s: dict, r: cosim.Result) -> dict:
    t = r.t
    pos, ref = r["position"], r["position_ref"]
    err = np.linalg.norm(pos - ref, axis=1)
    att = r["attitude"]
    tilt = np.degrees(np.arccos(np.clip(np.cos(att[:, 0]) * np.cos(att[:, 1]), -1, 1)))
    crashed = np.asarray(r["crashed"], dtype=bool)
    late = t >= t[-1] - min(10.0, t[-1] / 2)
    return {
        "mean_position_error_m": float(err.mean()),
        "rms_position_error_m": float(np.sqrt(np.mean(err ** 2))),
        "max_position_error_m": float(err.max()),
        "mean_position_error_late_m": float(err[late].mean()),
        "final_position_error_m": float(err[-1]),
        "peak_tilt_deg": float(tilt[~crashed].max()) if (~crashed).any() else float("nan"),
        "crashed": bool(crashed.any()),
        "crashed_at_s": float(t[np.argmax(crashed)]) if crashed.any() else None,
    }


def write_csv(path: Path, r: cosim.Result):
    names = list(r.data)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", *names])
        for k in range(len(r.t)):
            w.writerow([repr(float(r.t[k]))] + [repr(float(r.data[n][k])) for n in names])


def plot(s: dict, runs: dict, path: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    for label, r in runs.items():
        p = r["position"]
        ax[0, 0].plot(p[:, 0], p[:, 1], label=label)
        ax[0, 1].plot(r.t, p[:, 2], label=label)
        ax[1, 0].plot(r.t, np.linalg.norm(p - r["position_ref"], axis=1), label=label)
        ax[1, 1].plot(r.t, np.degrees(r["attitude"][:, :2]), lw=0.8)
    first = next(iter(runs.values()))
    ax[0, 0].plot(first["position_ref"][:, 0], first["position_ref"][:, 1], "k--", lw=0.8, label="reference")
    ax[0, 1].plot(first.t, first["position_ref"][:, 2], "k--", lw=0.8)
    for a, (x, y) in zip(ax.flat, [("x (m)", "y (m)"), ("t (s)", "altitude (m)"), ("t (s)", "|position error| (m)"),
                                   ("t (s)", "roll, pitch (deg)")]):
        a.set_xlabel(x)
        a.set_ylabel(y)
        a.grid(True, alpha=0.3)
    ax[0, 0].legend(fontsize=8)
    ax[0, 0].set_aspect("equal", adjustable="datalim")
    fig.suptitle(f"{s['name']}: {s.get('description', '')}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--controller", help="controller FMU (path or file name in dist/); default: the scenario's")
    ap.add_argument("--compare", nargs="+", metavar="FMU", help="run several controllers, one table and figure")
    ap.add_argument("--duration", type=float, help="override the scenario's duration (s)")
    ap.add_argument("--out", help="output folder (default studies/out/<scenario name>)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    try:
        s = load(args.scenario)
    except ScenarioError as e:
        print(f"scenario: {e}", file=sys.stderr)
        return 2
    if args.duration:
        s["duration"] = args.duration
    files = args.compare or [args.controller or s.get("controller", "QuadPID.fmu")]
    out = Path(args.out) if args.out else ROOT / "studies" / "out" / s["name"]
    out.mkdir(parents=True, exist_ok=True)

    def model(f):
        p = Path(f)
        return cosim.Model(p if p.is_file() else cosim.fmu_path(p.name))

    plant = model(cosim.PLANT_FILE)
    runs, table = {}, {}
    try:
        for f in files:
            c = model(f)
            try:
                r = run(s, c, plant, progress=not args.quiet)
            finally:
                c.cleanup()
            label = c.model_identifier
            runs[label] = r
            table[label] = metrics(s, r)
            write_csv(out / f"{label}.csv", r)
    finally:
        plant.cleanup()
    (out / "metrics.json").write_text(json.dumps({"scenario": s["name"], "paper": s.get("paper"), "metrics": table},
                                                 indent=2))
    plot(s, runs, out / f"{s['name']}.png")
    keys = list(next(iter(table.values())))
    print(f"\n{s['name']}" + (f" (paper {s['paper']})" if s.get("paper") else ""))
    print("| controller | " + " | ".join(keys) + " |")
    print("|" + " --- |" * (len(keys) + 1))
    for label, m in table.items():
        print(f"| {label} | " + " | ".join("-" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))
                                          for v in m.values()) + " |")
    print(f"\nwrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
