"""Fault campaigns: cases (a grid or a seeded random sample of rotor, gyro and wind faults over
controller FMUs), the scenario file of a case, and ``run_campaign``, which runs the cases with the
native runner (``quadsim batch``, one process per batch) on a local pool or a Dask cluster and
writes results.jsonl (resumable) and results.csv. The command line is ``studies/campaign.py``.
"""

from __future__ import annotations

import csv
import itertools
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from .master import REPO_ROOT
from .scenario import quadsim_binary

DEFAULT_GRID = {
    "rotor": [1, 2, 3, 4],
    "fault_time": [2.0],
    "effectiveness": [0.75, 0.5, 0.25, 0.0],
    "gyro": ["none", "bias"],
    "wind": [0.0, 3.0],
    "seed": [0],
}
# What a random sample draws from (uniform over each list; effectiveness uniform in [0, 1]).
SAMPLE_SPACE = {
    "rotor": [1, 2, 3, 4],
    "fault_time": [1.0, 2.0, 5.0],
    "gyro": ["none", "bias", "drift"],
    "wind": [0.0, 1.0, 3.0, 5.0],
    "seed": list(range(16)),
}
GYRO_FAULTS = {"none": None, "bias": ("gyro_bias", 0.2), "drift": ("gyro_drift", 0.05)}
# The combined-fault sample (`--space combined`): effectiveness 0 with
# probability 1/3, else uniform in [0, 1]; fault time uniform in [2, 6] s; gyro none, bias or
# drift with every axis uniform in [-0.3, 0.3] rad/s or [-0.03, 0.03] rad/s^2 from the fault; wind
# of a speed uniform in [0, 5] m/s from a uniform horizontal direction; sensor noise always on
# (seed >= 1); the plant's parameters off by one of `mismatch` (default: none).
COMBINED = {"complete_share": 1.0 / 3.0, "fault_time": (2.0, 6.0), "bias": 0.3, "drift": 0.03, "wind": 5.0}
FACTORS = ["controller", "rotor", "fault_time", "effectiveness", "gyro", "gyro_value", "wind", "wind_direction",
           "mismatch", "seed"]
# Factors newer than the first campaigns, with the value that leaves a case as it was (and its id).
DEFAULTS = {"gyro_value": None, "wind_direction": 0.0, "mismatch": "none"}
METRICS = ["outcome", "crashed", "crashed_at_s", "max_position_error_m", "final_position_error_m",
           "rms_position_error_m", "peak_tilt_deg", "max_altitude_loss_after_fault_m", "stop_reason"]
# "survived" is quadsim's outcome, the one definition (quadsim/src/metrics.rs, README
# "Outcome"): never crashed, the altitude never more than 1 m below the reference after the
# first fault, and the position error below 1 m at the end of the run (`after` s after the fault).


class CampaignError(RuntimeError):
    """A campaign that cannot run; the message says what to do."""


# --------------------------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------------------------

def case_id(case: dict) -> str:
    """A stable, readable identifier of a case's factors (the newer factors appear only when set)."""
    base = (f"{Path(case['controller']).stem}_r{case['rotor']}_t{case['fault_time']:g}_e{case['effectiveness']:g}"
            f"_{case['gyro']}")
    if case.get("gyro_value") is not None:
        base += "[" + ",".join(f"{v:g}" for v in case["gyro_value"]) + "]"
    base += f"_w{case['wind']:g}"
    if case.get("wind_direction", 0.0):
        base += f"@{case['wind_direction']:g}"
    if case.get("mismatch", "none") != "none":
        base += f"_m{case['mismatch']}"
    return base + f"_s{case['seed']}"


def parse_mismatch(text: str) -> tuple[str, int | None, float]:
    """`name*factor` or `name[k]*factor` (k 1-based) -> (name, k or None, factor)."""
    try:
        name, factor = text.rsplit("*", 1)
        index = None
        if name.endswith("]"):
            name, k = name[:-1].split("[")
            index = int(k)
        return name, index, float(factor)
    except ValueError:
        raise CampaignError(f"mismatch {text!r}: write name*factor or name[k]*factor, e.g. inertia*0.7, "
                            f"inertia[3]*0.7, rotor_inertia*2") from None


def mismatch_parameters(mismatch: str, plant_defaults: dict[str, float]) -> dict:
    """The plant parameters of a mismatch (scalar names and `name[k]` elements, as the scenario
    files name them), from the plant's default values."""
    if mismatch == "none":
        return {}
    name, index, factor = parse_mismatch(mismatch)
    elements = sorted((k for k in plant_defaults if k.startswith(name + "[")), key=lambda k: int(k[len(name) + 1:-1]))
    if index is None and name in plant_defaults:
        return {name: plant_defaults[name] * factor}
    if not elements:
        raise CampaignError(f"mismatch {mismatch!r}: the plant has no parameter {name!r}")
    if index is None:
        return {k: plant_defaults[k] * factor for k in elements}
    if not 1 <= index <= len(elements):
        raise CampaignError(f"mismatch {mismatch!r}: {name} has {len(elements)} elements")
    return {elements[index - 1]: plant_defaults[elements[index - 1]] * factor}


def plant_defaults(fmu_dir: str) -> dict[str, float]:
    """The plant FMU's parameter start values (Real), by name."""
    from fmpy import read_model_description

    md = read_model_description(str(Path(fmu_dir) / "QuadrotorPlant.fmu"))
    return {v.name: float(v.start) for v in md.modelVariables
            if v.causality == "parameter" and v.type == "Real" and v.start is not None}


def grid_cases(controllers: list[str], grid: dict) -> list[dict]:
    known = {*DEFAULT_GRID, "mismatch"}
    unknown = set(grid) - known
    if unknown:
        raise CampaignError(f"--grid: unknown factor(s) {sorted(unknown)}; the factors are {sorted(known)}")
    g = {**DEFAULT_GRID, "mismatch": ["none"], **grid}
    for m in g["mismatch"]:
        if m != "none":
            parse_mismatch(m)
    cases = []
    for c in controllers:
        for rotor, tf, eff, gyro, wind, mismatch, seed in itertools.product(
                g["rotor"], g["fault_time"], g["effectiveness"], g["gyro"], g["wind"], g["mismatch"], g["seed"]):
            cases.append({"controller": c, "rotor": int(rotor), "fault_time": float(tf), "effectiveness": float(eff),
                          "gyro": gyro, "gyro_value": None, "wind": float(wind), "wind_direction": 0.0,
                          "mismatch": mismatch, "seed": int(seed)})
    return cases


def sample_cases(controllers: list[str], n: int, seed: int) -> list[dict]:
    """n cases drawn with a seeded generator; every controller flies the same n cases."""
    import numpy as np

    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(n):
        draws.append({k: v[int(rng.integers(len(v)))] for k, v in SAMPLE_SPACE.items()}
                     | {"effectiveness": round(float(rng.uniform(0.0, 1.0)), 3)})
    return [{"controller": c, **DEFAULTS, **{k: d[k] for k in FACTORS if k in d}} for c in controllers for d in draws]


def combined_cases(controllers: list[str], n: int, seed: int, mismatches: list[str] | None = None) -> list[dict]:
    """n cases of the combined-fault space (COMBINED); every controller flies the same n cases.
    With `mismatches`, each case also draws one of them (uniformly)."""
    import numpy as np

    mismatches = mismatches or ["none"]
    for m in mismatches:
        if m != "none":
            parse_mismatch(m)
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(n):
        rotor = int(rng.integers(1, 5))
        complete = bool(rng.uniform() < COMBINED["complete_share"])
        eff = 0.0 if complete else round(float(rng.uniform(0.0, 1.0)), 3)
        tf = round(float(rng.uniform(*COMBINED["fault_time"])), 3)
        gyro = ("none", "bias", "drift")[int(rng.integers(3))]
        size = {"none": 0.0, "bias": COMBINED["bias"], "drift": COMBINED["drift"]}[gyro]
        value = [round(float(v), 4) for v in rng.uniform(-size, size, 3)]
        wind = round(float(rng.uniform(0.0, COMBINED["wind"])), 3)
        direction = round(float(rng.uniform(0.0, 360.0)), 1)
        mismatch = mismatches[int(rng.integers(len(mismatches)))]
        draws.append({"rotor": rotor, "fault_time": tf, "effectiveness": eff, "gyro": gyro,
                      "gyro_value": value if gyro != "none" else None, "wind": wind, "wind_direction": direction,
                      "mismatch": mismatch, "seed": int(rng.integers(1, 16))})
    return [{"controller": c, **d} for c in controllers for d in draws]


def scenario(case: dict, after: float, step: float, noise: dict, plant: dict | None = None) -> dict:
    """The scenario file (scenarios/schema.json) of one case; `plant`: the plant's default
    parameter values (needed by a case with a mismatch)."""
    import math

    faults = [{"time": case["fault_time"], "input": "rotor_effectiveness", "index": case["rotor"],
               "value": case["effectiveness"]}]
    gyro = GYRO_FAULTS[case["gyro"]]
    if gyro:
        value = case.get("gyro_value") or [gyro[1]] * 3
        faults.append({"time": case["fault_time"], "input": gyro[0], "value": list(value)})
    if case["wind"]:
        d = math.radians(case.get("wind_direction", 0.0))
        value = [case["wind"], 0.0, 0.0] if d == 0.0 else [case["wind"] * math.cos(d), case["wind"] * math.sin(d), 0.0]
        faults.append({"time": 0.0, "input": "wind", "value": value})
    s = {"name": case_id(case), "controller": case["controller"], "duration": case["fault_time"] + after,
         "step": step, "initial_position": [0, 0, 10], "reference": {"kind": "hold", "position": [0, 0, 10]},
         "faults": faults, "seed": case["seed"]}
    if case.get("mismatch", "none") != "none":
        if plant is None:
            raise CampaignError("a case with a mismatch needs the plant's default parameters")
        s["plant_parameters"] = mismatch_parameters(case["mismatch"], plant)
    if case["seed"] > 0:
        s["noise"] = noise
    return s


# --------------------------------------------------------------------------------------------
# Running batches with the native runner
# --------------------------------------------------------------------------------------------

def run_batch(lines: list[str], binary: str, fmu_dir: str) -> list[dict]:
    """Runs `quadsim batch` on cases given as JSON lines; returns its answers (one per case).

    Self-contained (standard library only) so a Dask worker can run it from a pickled copy."""
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
        f.write("\n".join(lines) + "\n")
        path = f.name
    try:
        env = {**os.environ, "QUAD_FMU_DIR": fmu_dir}
        p = subprocess.run([binary, "batch", path, "--jobs", "1"], capture_output=True, text=True, env=env)
    finally:
        os.unlink(path)
    if p.returncode != 0:
        raise RuntimeError(f"quadsim batch failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    return [json.loads(line) for line in p.stdout.splitlines() if line.strip()]


def run_batch_shipped(lines: list[str], files: dict[str, bytes], runner: str | None) -> list[dict]:
    """`run_batch` on a worker that shares no folder with the client: the FMUs (and, unless
    `runner` names the binary on the worker, the runner itself, as ``"quadsim"``) come in
    `files` (name → bytes). They are written once per worker into a folder of the worker's own
    temporary directory named after their contents' hash, which the batch then reads.

    Self-contained (standard library only), pickled by value like `run_batch`."""
    import hashlib

    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + hashlib.sha256(files[name]).digest())
    folder = Path(tempfile.gettempdir()) / f"quadfmu-campaign-{digest.hexdigest()[:16]}"
    if not folder.is_dir():
        staging = Path(tempfile.mkdtemp(prefix="quadfmu-staging-"))
        for name, data in files.items():
            (staging / name).write_bytes(data)
        if "quadsim" in files:
            (staging / "quadsim").chmod(0o755)
        try:
            staging.rename(folder)  # atomic: two tasks of one worker may race here
        except OSError:
            if not folder.is_dir():
                raise
    binary = runner if runner else str(folder / "quadsim")
    return run_batch(lines, binary, str(folder))


def shipped_files(cases: list[dict], fmu_dir: str, binary: Path | None) -> dict[str, bytes]:
    """What a worker with no shared folder needs: the plant, every controller the cases fly, and
    the runner binary (unless None)."""
    names = {"QuadrotorPlant.fmu", *(Path(c["controller"]).name for c in cases)}
    files = {}
    for name in sorted(names):
        path = Path(fmu_dir) / name
        if not path.is_file():
            raise CampaignError(f"{path} is missing: run `cargo run --release -p packaging`")
        files[name] = path.read_bytes()
    if binary is not None:
        files["quadsim"] = binary.read_bytes()
    return files


def row(case: dict, answer: dict) -> dict:
    if "error" in answer:
        raise CampaignError(f"case {case_id(case)}: {answer['error']}")
    m = answer.get("metrics") or {}
    survived = m.get("outcome") == "survived"
    return {"id": case_id(case), **case, "controller": Path(case["controller"]).stem, "survived": survived,
            **{k: m.get(k) for k in METRICS if k in m}, "stop_reason": answer.get("stop_reason", "")}


def load_log(log: Path) -> dict[str, dict]:
    """The results of a results.jsonl by id. A last line without its newline (a run killed while
    writing it) is cut off the file, so the next result appended starts on a line of its own
    instead of being glued to it; that case runs again."""
    done: dict[str, dict] = {}
    if not log.exists():
        return done
    data = log.read_bytes()
    if data and not data.endswith(b"\n"):
        data = data[:data.rfind(b"\n") + 1]
        with open(log, "r+b") as f:
            f.truncate(len(data))
    for line in data.decode(errors="replace").splitlines():
        try:
            r = json.loads(line)
            done[r["id"]] = r
        except (json.JSONDecodeError, KeyError, TypeError):
            continue  # not a result line: that case runs again
    return done


class Bar:
    """cases done / total, rate and time left, on stderr."""

    def __init__(self, total: int, done: int, quiet: bool):
        self.total, self.done, self.start, self.quiet, self.first = total, done, time.perf_counter(), quiet, done

    def add(self, n: int):
        self.done += n
        if self.quiet:
            return
        el = time.perf_counter() - self.start
        rate = (self.done - self.first) / el if el > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        frac = self.done / max(self.total, 1)
        sys.stderr.write(f"\rcampaign [{'#' * int(20 * frac):<20}] {self.done}/{self.total} cases "
                         f"{rate:6.1f}/s, {left:5.0f} s left ")
        sys.stderr.flush()
        if self.done >= self.total:
            sys.stderr.write("\n")


def run_campaign(cases: list[dict], out: Path, *, workers: int = 2, scheduler: str | None = None,
                 local_cluster: int | None = None, batch_size: int = 4, after: float = 6.0, step: float = 0.005,
                 noise: dict | None = None, quiet: bool = False,
                 worker_runner: str | None = None) -> dict:
    """Runs every case not yet in out/results.jsonl, then writes results.csv; returns a summary
    {"cases", "ran", "wall_s", "engine"}.

    On a cluster (`scheduler`) nothing is assumed shared: the FMUs the cases need and the runner
    binary are sent to every worker once (Dask scatter, broadcast), the scenarios travel in the
    tasks. `worker_runner` (or $QUADSIM_ON_WORKERS) names the runner binary on the workers
    instead of shipping the client's (workers of another platform)."""
    noise = noise if noise is not None else {"position": 0.01, "velocity": 0.01, "attitude": 0.002, "gyro": 0.005}
    binary = quadsim_binary()
    if not binary.is_file():
        raise CampaignError(f"native runner not found at {binary}: build it with `cargo build --release -p quadsim` "
                            f"(or set QUADSIM)")
    fmu_dir = os.environ.get("QUAD_FMU_DIR") or str(REPO_ROOT / "dist")
    ids = [case_id(c) for c in cases]
    if len(set(ids)) != len(ids):
        raise CampaignError("the cases are not distinct (a factor list repeats a value)")
    out.mkdir(parents=True, exist_ok=True)
    log = out / "results.jsonl"
    done = load_log(log)
    todo = [c for c in cases if case_id(c) not in done]
    batches = [todo[i:i + batch_size] for i in range(0, len(todo), batch_size)]
    plant = plant_defaults(fmu_dir) if any(c.get("mismatch", "none") != "none" for c in todo) else None
    lines = [[json.dumps({"id": case_id(c), "scenario": scenario(c, after, step, noise, plant)}) for c in b]
             for b in batches]
    bar = Bar(len(cases), len(cases) - len(todo), quiet)
    start = time.perf_counter()
    engine = "local pool"

    with open(log, "a") as sink:
        def take(batch, answers):
            if len(answers) != len(batch):
                raise CampaignError(f"quadsim answered {len(answers)} of {len(batch)} cases")
            for c, a in zip(batch, answers):
                r = row(c, a)
                done[r["id"]] = r
                sink.write(json.dumps(r) + "\n")
            sink.flush()
            bar.add(len(batch))

        if scheduler or local_cluster:
            import cloudpickle
            from dask.distributed import Client, LocalCluster, as_completed as dask_completed

            # Workers need not import this file: its functions travel by value.
            cloudpickle.register_pickle_by_value(sys.modules[__name__])
            cluster = None
            if scheduler:
                client, engine = Client(scheduler), f"dask {scheduler}"
            else:
                # Thread workers: a task only starts a quadsim process and waits for it, so worker
                # processes (and their nannies) would only compete with the runs for the CPUs
                # (measured with benches/campaign.py: 2 workers 1.58x -> 1.79x the speed of 1).
                cluster = LocalCluster(n_workers=local_cluster, threads_per_worker=1, processes=False,
                                       dashboard_address=None)
                client, engine = Client(cluster), f"dask LocalCluster({local_cluster})"
            try:
                if scheduler and batches:
                    runner = worker_runner or os.environ.get("QUADSIM_ON_WORKERS") or None
                    files = shipped_files(todo, fmu_dir, None if runner else binary)
                    [shipped] = client.scatter([files], broadcast=True)
                    futures = {client.submit(run_batch_shipped, ln, shipped, runner, pure=False): b
                               for b, ln in zip(batches, lines)}
                else:
                    futures = {client.submit(run_batch, ln, str(binary), fmu_dir, pure=False): b
                               for b, ln in zip(batches, lines)}
                for fut in dask_completed(futures):
                    take(futures[fut], fut.result())
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
        elif batches:
            engine = f"local pool({workers})"
            with ThreadPoolExecutor(max_workers=workers) as pool:  # each task is its own quadsim process
                futures = {pool.submit(run_batch, ln, str(binary), fmu_dir): b for b, ln in zip(batches, lines)}
                for fut in as_completed(futures):
                    take(futures[fut], fut.result())
    wall = time.perf_counter() - start

    rows = [done[i] for i in ids]
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["id", *FACTORS, *METRICS], extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else
                            ";".join(repr(x) for x in v) if isinstance(v, list) else v)
                        for k, v in {**DEFAULTS, **r}.items()})
    return {"cases": len(cases), "ran": len(todo), "wall_s": wall, "engine": engine, "rows": rows}
