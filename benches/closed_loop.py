"""Closed-loop benchmark (issues 12, 26): the 30 s rotor-loss scenario at 1 kHz through every engine.

    .venv/bin/python benches/closed_loop.py

run from the repository root (the FMUs and SSPs come from dist/, so `cargo run --release -p packaging`
first). It prints `nproc` and one table, every row measured in this run:

* Python master -- quadfmu.master's `run_closed_loop` on scenarios/rotor_loss_12s.json (built
  with quadfmu.scenario's helpers), plant + QuadPID and plant + QuadFuzzyPID, step 1 ms, 30 s,
  recording every output of both FMUs.
* libcosim -- the same closed loop through libcosimpy: dist/QuadrotorClosedLoop_<id>.ssp with the
  step overridden to 1 ms, the start values of the scenario (initial_position, position_ref at 10 m)
  as libcosim initial values and the rotor loss at 12 s as a libcosim scenario file (override of
  rotor_effectiveness[1]); one `simulate_until` call. It runs in a subprocess
  (tests/python/libcosim_run.py), because libcosim can kill its process.
* Ecos -- the same closed loop through Ecos (PyPI `ecospy`, its Python binding over the native
  libecosc): `EcosSimulation(ssp_path=dist/QuadrotorClosedLoop_<id>.ssp, step_size=0.001)`, the
  scenario's start values (`plant::initial_position[3]`, `controller::position_ref[3]`) set before
  `init()`, then `step(12000)`, `set_real("plant::rotor_effectiveness[1]", 0.5)`, `step(18000)`:
  three native calls, no Python per step; the wall time is that of the stepping. (ecospy 0.7.2's own
  scenario, `add_scenario(real_actions=...)`, does not fire its action here, so the event is set
  between the two `step` calls, before the doStep that starts at 12 s, where quadsim sets it.) A
  second run, not timed, steps from the fault on 10 steps at a time for the altitude lost.
  It runs in a subprocess (`--ecos-worker`), in the running interpreter if ecospy imports there, else
  in ECOS_PYTHON, else in ROTORPY_PYTHON (benches/requirements.txt installs both). ecospy's
  libecosc.so needs Intel TBB's runtime, which the wheel does not ship: Debian/Ubuntu
  `apt-get install libtbb12` (/usr/lib/x86_64-linux-gnu/libtbb.so.12); without it the row says so.
* native runner -- `target/release/quadsim run SCENARIO --controller FMU --out DIR --quiet`, which
  prints one JSON line with wall_s, steps and simulated_s (and the metrics: the altitude lost; the
  final z is the last line of the CSV it writes). Not built: the row says so.
* RotorPy -- RotorPy's own hover (its Multirotor, SE3Control, HoverTraj at 10 m, no wind), 30 s at
  1 kHz, on the airframe closest to ours (preset 1, paper 002's airframe: mass, inertia, plus layout
  with 0.30 m arms, thrust and yaw-moment coefficients for 9.5 N and 0.016 N m/N at 1000 rad/s, motor
  time constant 0.02 s). Not matched: RotorPy has quadratic parasitic drag and rotor drag instead of
  our linear translational drag and rotational damping, and a thrust quadratic in rotor speed, not
  linear in the command; no rotor loss (its controller has no fault input); the wall time is that of
  `Environment.run` (its `simulate`). RotorPy (and ecospy) need their own venv:

      apt-get install libtbb12    # ecospy's native library
      python3 -m venv <venv> && <venv>/bin/pip install -r benches/requirements.txt
      ROTORPY_PYTHON=<venv>/bin/python .venv/bin/python benches/closed_loop.py

  If `rotorpy` imports in the running interpreter it runs in-process; else ROTORPY_PYTHON names the
  interpreter that has it; with neither the row says how to get it.

After the table, the whole job as the issue measures it, load and run: quadsim's process from its
start to its exit (both FMUs loaded, the CSV of every signal written) against Ecos from creating
the EcosSimulation to the last step and libcosim from creating the execution to the last step; then
the same for `quadsim run --no-csv`, which records per step only what the metrics read, as the
other two record nothing per step. quadsim loads the FMUs from its cache of unpacked FMUs
(`QUADSIM_CACHE_DIR`, else `~/.cache/quadsim/fmus`): a first quadsim run, not timed, fills it, so
the process times are those with the cache warm (as they are for any run after the first).

Wall times are the best of --repeat runs (the fast engines; RotorPy runs once): on a shared machine the
minimum is the least disturbed. Real-time factor = simulated / wall; "x Python master" = wall / wall
of the Python master with QuadPID (above 1: slower). CPU s is the process CPU time of the run, which
other load disturbs less than the wall time. "alt. lost m" is the largest altitude loss after the
fault (10 m - min z; quadsim's max_altitude_loss_after_fault_m), the check that an engine flew the same job (libcosim's one-call run
records only the end; RotorPy has no fault). Below the table: quadsim against Ecos and libcosim
("x faster" = their wall time / quadsim's, QuadPID), and each engine's real-time factor. Not part
of the pytest suite (timings never are).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "rotor_loss_12s.json"
LIBCOSIM_RUNNER = ROOT / "tests" / "python" / "libcosim_run.py"
QUADSIM = ROOT / "target" / "release" / "quadsim"
CONTROLLERS = ["QuadPID", "QuadFuzzyPID"]
DURATION = 30.0
STEP = 0.001


# --------------------------------------------------------------------------
# RotorPy (runs in whichever interpreter has it)
# --------------------------------------------------------------------------

def rotorpy_hover(duration: float, rate: float, altitude: float) -> dict:
    """RotorPy flying its own hover on our airframe; returns wall/CPU time of Environment.run."""
    import numpy as np
    from rotorpy.controllers.quadrotor_control import SE3Control
    from rotorpy.environments import Environment
    from rotorpy.trajectories.hover_traj import HoverTraj
    from rotorpy.vehicles.hummingbird_params import quad_params as base
    from rotorpy.vehicles.multirotor import Multirotor
    from rotorpy.wind.default_winds import NoWind
    from rotorpy.world import World

    # airframe preset 1 (crates/airframe/src/lib.rs, PAPER_002): 1.776 kg, J = diag(0.0296, 0.0296, 0.0566),
    # plus layout with 0.30 m arms, 9.5 N per rotor at full command, 0.016 N m of yaw per N of thrust,
    # motor time constant 0.02 s. RotorPy's thrust is k_eta w^2: 9.5 N at its maximum speed 1000 rad/s.
    arm, speed_max, thrust_max = 0.30, 1000.0, 9.5
    p = dict(base)
    p.update({
        "mass": 1.776, "Ixx": 0.0296, "Iyy": 0.0296, "Izz": 0.0566, "Ixy": 0.0, "Iyz": 0.0, "Ixz": 0.0,
        "rotor_pos": {"r1": np.array([arm, 0, 0]), "r2": np.array([0, arm, 0]),
                      "r3": np.array([-arm, 0, 0]), "r4": np.array([0, -arm, 0])},
        "rotor_directions": np.array([1, -1, 1, -1]),
        "k_eta": thrust_max / speed_max**2, "k_m": 0.016 * thrust_max / speed_max**2,
        "tau_m": 0.02, "rotor_speed_min": 0.0, "rotor_speed_max": speed_max, "motor_noise_std": 0.0,
    })
    hover_speed = float(np.sqrt(p["mass"] * 9.81 / (4 * p["k_eta"])))
    x0 = np.array([0.0, 0.0, altitude])
    initial = {"x": x0, "v": np.zeros(3), "q": np.array([0, 0, 0, 1.0]), "w": np.zeros(3),
               "wind": np.zeros(3), "rotor_speeds": np.full(4, hover_speed)}
    # a world large enough for the 10 m hover (the default empty world is +-3 m)
    world = World.empty((-20, 20, -20, 20, -20, 20))
    env = Environment(vehicle=Multirotor(p, initial_state=initial), controller=SE3Control(p),
                      trajectory=HoverTraj(x0=x0), wind_profile=NoWind(), world=world, sim_rate=rate)
    wall, cpu = time.perf_counter(), time.process_time()
    result = env.run(t_final=duration, use_mocap=False, terminate=False, plot=False, animate_bool=False,
                     verbose=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    t = result["time"]
    return {"wall_s": wall, "cpu_s": cpu, "steps": len(t) - 1, "simulated_s": float(t[-1]),
            "final_z": float(result["state"]["x"][-1][2]), "exit": str(result["exit"].value)}


def rotorpy_row(altitude: float) -> tuple[dict | None, str]:
    try:
        import rotorpy  # noqa: F401
        return rotorpy_hover(DURATION, 1.0 / STEP, altitude), "in-process"
    except ImportError:
        pass
    python = os.environ.get("ROTORPY_PYTHON")
    if not python:
        return None, ("skipped: rotorpy not importable here and ROTORPY_PYTHON not set "
                      "(see this script's docstring)")
    proc = subprocess.run([python, __file__, "--rotorpy-worker", str(altitude)], capture_output=True, text=True)
    if proc.returncode != 0:
        return None, f"failed ({python}): {proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else proc.returncode}"
    return json.loads(proc.stdout.strip().splitlines()[-1]), f"ROTORPY_PYTHON={python}"


# --------------------------------------------------------------------------
# Ecos (runs in a subprocess, in whichever interpreter has ecospy)
# --------------------------------------------------------------------------

def ecos_closed_loop(controller: str, repeat: int, altitude: float, fault: tuple[float, str, float]) -> dict:
    """The closed loop through Ecos from the SSP; best wall time of the stepping over `repeat` runs."""
    from ecospy import EcosSimulation

    ssp = ROOT / "dist" / f"QuadrotorClosedLoop_{controller}.ssp"
    n_total = round(DURATION / STEP)
    n_fault = round(fault[0] / STEP)
    fault_var = f"plant::{fault[1]}"

    def start():
        sim = EcosSimulation(ssp_path=str(ssp), step_size=STEP)
        sim.set_real("plant::initial_position[3]", altitude)
        sim.set_real("controller::position_ref[3]", altitude)
        if not sim.init():
            raise RuntimeError("ecos: init failed")
        return sim

    best = None
    load_run = None
    for _ in range(repeat):
        loaded = time.perf_counter()
        sim = start()
        try:
            wall, cpu = time.perf_counter(), time.process_time()
            sim.step(n_fault)
            sim.set_real(fault_var, fault[2])
            sim.step(n_total - n_fault)
            end = time.perf_counter()
            wall, cpu = end - wall, time.process_time() - cpu
            load_run = min(load_run or float("inf"), end - loaded)
            row = {"wall_s": wall, "cpu_s": cpu, "steps": n_total, "simulated_s": sim.get_time(),
                   "final_z": sim.get_real("plant::position[3]"),
                   "final_position": [sim.get_real(f"plant::position[{k}]") for k in (1, 2, 3)],
                   "rotor_health_1": sim.get_real("plant::rotor_health[1]")}
            sim.terminate()
        finally:
            sim.free()
        if best is None or row["wall_s"] < best["wall_s"]:
            best = row
    # not timed: from the fault to the end 10 steps at a time, for the altitude lost
    sim = start()
    try:
        sim.step(n_fault)
        sim.set_real(fault_var, fault[2])
        z_min = sim.get_real("plant::position[3]")
        for _ in range((n_total - n_fault) // 10):
            sim.step(10)
            z_min = min(z_min, sim.get_real("plant::position[3]"))
        sim.terminate()
    finally:
        sim.free()
    best["altitude_lost"] = altitude - z_min
    best["load_run_s"] = load_run
    return best


def ecos_python() -> str | None:
    import importlib.util
    if importlib.util.find_spec("ecospy") is not None:
        return sys.executable
    return os.environ.get("ECOS_PYTHON") or os.environ.get("ROTORPY_PYTHON")


def ecos_row(controller: str, repeat: int, altitude: float, fault: tuple[float, str, float]) -> tuple[dict | None, str]:
    python = ecos_python()
    if python is None:
        return None, "skipped: ecospy not importable here and neither ECOS_PYTHON nor ROTORPY_PYTHON set"
    if not (ROOT / "dist" / f"QuadrotorClosedLoop_{controller}.ssp").is_file():
        return None, f"QuadrotorClosedLoop_{controller}.ssp not found (cargo run --release -p packaging)"
    cmd = [python, __file__, "--ecos-worker", controller, "--repeat", str(repeat), "--altitude", str(altitude),
           "--fault", str(fault[0]), fault[1], str(fault[2])]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        err = proc.stderr.strip()
        if "libtbb" in err:
            return None, "failed: ecospy needs libtbb.so.12 (apt-get install libtbb12)"
        return None, f"failed ({python}): {err.splitlines()[-1] if err else proc.returncode}"
    return json.loads(proc.stdout.strip().splitlines()[-1]), ""


# --------------------------------------------------------------------------
# Our engines
# --------------------------------------------------------------------------

def python_master(controller: str, repeat: int) -> dict:
    from quadfmu import master as cosim
    from quadfmu import scenario

    s = scenario.load(SCENARIO)
    plant = cosim.Model(cosim.fmu_path(cosim.PLANT_FILE))
    ctrl = cosim.Model(cosim.fmu_path(f"{controller}.fmu"))
    best = None
    try:
        for _ in range(repeat):
            wall, cpu = time.perf_counter(), time.process_time()
            r = cosim.run_closed_loop(s["duration"], s["step"], plant=plant, controller=ctrl,
                                      plant_parameters=scenario.plant_parameters(s),
                                      controller_parameters=s.get("controller_parameters", {}),
                                      reference=scenario.reference(s), plant_inputs=scenario.plant_events(s))
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            if best is None or wall < best["wall_s"]:
                z = r["position"][:, 2]
                after = r.t >= s["faults"][0]["time"] - 1e-9
                best = {"wall_s": wall, "cpu_s": cpu, "steps": len(r.t) - 1, "simulated_s": float(r.t[-1]),
                        "final_z": float(z[-1]), "signals": len(r.data),
                        "altitude_lost": float(s["initial_position"][2] - z[after].min())}
    finally:
        plant.cleanup()
        ctrl.cleanup()
    return best


def libcosim(controller: str, repeat: int, altitude: float, fault: tuple[float, str, float]) -> dict:
    ssp = ROOT / "dist" / f"QuadrotorClosedLoop_{controller}.ssp"
    if not ssp.is_file():
        raise RuntimeError(f"{ssp.name} not found (cargo run --release -p packaging)")
    cmd = [sys.executable, str(LIBCOSIM_RUNNER), str(ssp), str(DURATION), "--step", str(STEP), "--until",
           "--initial", "plant", "initial_position[3]", str(altitude),
           "--initial", "controller", "position_ref[3]", str(altitude),
           "--event", str(fault[0]), fault[1], str(fault[2])]
    best = None
    for _ in range(repeat):
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if proc.returncode != 0:
            raise RuntimeError(f"libcosim_run.py exit {proc.returncode}: {proc.stderr.strip()[-300:]}")
        r = json.loads(proc.stdout.strip().splitlines()[-1])
        row = {"wall_s": r["run_wall_s"], "cpu_s": r["run_cpu_s"], "steps": r["steps"],
               "simulated_s": r["time"][-1], "final_z": r["z"][-1], "load_run_s": r["wall_s"]}
        if best is None or row["wall_s"] < best["wall_s"]:
            best = row
    return best


def native(controller: str, repeat: int) -> dict:
    best = None
    process = None
    fmu = str(ROOT / "dist" / f"{controller}.fmu")
    with tempfile.TemporaryDirectory() as out:
        # Not timed: fills quadsim's FMU cache (if it is not already), so every timed run finds it warm.
        warm = subprocess.run([str(QUADSIM), "run", str(SCENARIO), "--controller", fmu, "--duration", "0.01",
                               "--no-csv", "--out", out, "--quiet"], capture_output=True, text=True, timeout=600)
        if warm.returncode != 0:
            raise RuntimeError(f"quadsim exit {warm.returncode}: {warm.stderr.strip()[-300:]}")
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as out:
            began = time.perf_counter()
            proc = subprocess.run([str(QUADSIM), "run", str(SCENARIO), "--controller", fmu, "--out", out, "--quiet"],
                                  capture_output=True, text=True, timeout=600)
            process = min(process or float("inf"), time.perf_counter() - began)
            if proc.returncode != 0:
                raise RuntimeError(f"quadsim exit {proc.returncode}: {proc.stderr.strip()[-300:]}")
            r = json.loads(proc.stdout.strip().splitlines()[-1])
            final_z = None
            csv = Path(out) / f"{r['label']}.csv"
            if csv.is_file():
                lines = csv.read_text().splitlines()
                header = lines[0].split(",")
                if "position[3]" in header:
                    final_z = float(lines[-1].split(",")[header.index("position[3]")])
        metrics = r.get("metrics") or {}
        row = {"wall_s": float(r["wall_s"]), "cpu_s": r.get("cpu_s"), "steps": r["steps"],
               "simulated_s": float(r["simulated_s"]), "final_z": final_z,
               "altitude_lost": metrics.get("max_altitude_loss_after_fault_m")}
        if best is None or row["wall_s"] < best["wall_s"]:
            best = row
    best["load_run_s"] = process
    # The same process without the CSV (--no-csv: what the metrics read is recorded, nothing written
    # per step), as Ecos and libcosim record nothing per step.
    no_csv = None
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as out:
            began = time.perf_counter()
            proc = subprocess.run([str(QUADSIM), "run", str(SCENARIO), "--controller", fmu, "--no-csv", "--out", out,
                                   "--quiet"], capture_output=True, text=True, timeout=600)
            no_csv = min(no_csv or float("inf"), time.perf_counter() - began)
            if proc.returncode != 0:
                raise RuntimeError(f"quadsim --no-csv exit {proc.returncode}: {proc.stderr.strip()[-300:]}")
    best["load_run_no_csv_s"] = no_csv
    return best


# --------------------------------------------------------------------------

def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per fast engine; the best wall time counts")
    ap.add_argument("--skip-rotorpy", action="store_true", help="leave RotorPy out (it takes tens of seconds)")
    ap.add_argument("--skip-ecos", action="store_true", help="leave Ecos out")
    ap.add_argument("--rotorpy-worker", type=float, metavar="ALTITUDE", help=argparse.SUPPRESS)
    ap.add_argument("--ecos-worker", metavar="CONTROLLER", help=argparse.SUPPRESS)
    ap.add_argument("--altitude", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--fault", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.rotorpy_worker is not None:  # the subprocess in RotorPy's venv
        print(json.dumps(rotorpy_hover(DURATION, 1.0 / STEP, args.rotorpy_worker)))
        return 0
    if args.ecos_worker is not None:  # the subprocess in an interpreter with ecospy
        fault = (float(args.fault[0]), args.fault[1], float(args.fault[2]))
        print(json.dumps(ecos_closed_loop(args.ecos_worker, args.repeat, args.altitude, fault)))
        return 0

    s = json.loads(SCENARIO.read_text())
    altitude = float(s["initial_position"][2])
    fault = s["faults"][0]
    fault = (float(fault["time"]), f"{fault['input']}[{fault['index']}]", float(fault["value"]))
    assert s["duration"] == DURATION and s["step"] == STEP, "the scenario is the benchmark's definition"
    print(f"nproc: {os.cpu_count()} (usable: {len(os.sched_getaffinity(0))}), load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(f"scenario: {SCENARIO.relative_to(ROOT)}: {DURATION:g} s at {1 / STEP:g} Hz "
          f"({round(DURATION / STEP)} steps), hover at {altitude:g} m, {fault[1]} = {fault[2]} at {fault[0]:g} s; "
          f"best of {args.repeat}\n", flush=True)

    rows: list[tuple[str, dict | None, str]] = []
    master = None

    def row(label: str, r: dict | None, note: str = ""):
        """Print one row as soon as it is measured (RotorPy takes minutes)."""
        nonlocal master
        rows.append((label, r, note))
        if r is None:
            print(f"| {label:<36} | {note}", flush=True)
            return
        master = master or r["wall_s"]  # the first row is the Python master with QuadPID
        rt = r["simulated_s"] / r["wall_s"]
        per_step = r["wall_s"] / r["steps"] * 1e6 if r.get("steps") else None
        print(f"| {label:<36} | {r['wall_s']:8.3f} | {rt:16.1f} | {r['wall_s'] / master:15.2f} | "
              f"{fmt(r.get('cpu_s'), '7.3f'):>7} | {fmt(per_step, '7.1f'):>7} | {fmt(r.get('final_z'), '9.4f'):>9} | "
              f"{fmt(r.get('altitude_lost'), '11.4f'):>11} |", flush=True)

    print(f"| {'engine':<36} | {'wall s':>8} | {'real-time factor':>16} | {'x Python master':>15} | "
          f"{'CPU s':>7} | {'us/step':>7} | {'final z m':>9} | {'alt. lost m':>11} |")
    print(f"|{'-' * 38}|{'-' * 10}|{'-' * 18}|{'-' * 17}|{'-' * 9}|{'-' * 9}|{'-' * 11}|{'-' * 13}|", flush=True)
    for c in CONTROLLERS:
        row(f"Python master, plant + {c}", python_master(c, args.repeat))
    for c in CONTROLLERS:
        try:
            row(f"libcosim, plant + {c}", libcosim(c, args.repeat, altitude, fault))
        except RuntimeError as e:
            row(f"libcosim, plant + {c}", None, str(e))
    for c in CONTROLLERS:
        label = f"Ecos, plant + {c}"
        if args.skip_ecos:
            row(label, None, "skipped (--skip-ecos)")
            continue
        r, note = ecos_row(c, args.repeat, altitude, fault)
        row(label, r, note)
    for c in CONTROLLERS:
        label = f"native runner, plant + {c}"
        if not QUADSIM.is_file():
            row(label, None, "native runner: not built (cargo build --release -p quadsim)")
            continue
        try:
            row(label, native(c, args.repeat))
        except (RuntimeError, ValueError, KeyError) as e:
            row(label, None, f"failed: {e}")
    if args.skip_rotorpy:
        row("RotorPy hover, SE3Control", None, "skipped (--skip-rotorpy)")
    else:
        r, note = rotorpy_row(altitude)
        row("RotorPy hover, SE3Control", r, note if r is None else "")

    def find(prefix):
        return next((r for label, r, _ in rows if label.startswith(prefix) and r is not None), None)

    print()
    pm = rows[0][1]
    print(f"Python master (QuadPID) real-time factor: {DURATION / master:.1f}x (target >= 60x); "
          f"on CPU time {DURATION / pm['cpu_s']:.1f}x")
    lc = find("libcosim, plant + QuadPID")
    print("libcosim (QuadPID) real-time factor: " + (f"{lc['simulated_s'] / lc['wall_s']:.1f}x" if lc else "-"))
    ec = find("Ecos, plant + QuadPID")
    print("Ecos (QuadPID) real-time factor: " + (f"{ec['simulated_s'] / ec['wall_s']:.1f}x" if ec else "-"))
    nat = find("native runner, plant + QuadPID")
    print("native runner (QuadPID) real-time factor: " + (f"{nat['simulated_s'] / nat['wall_s']:.0f}x" if nat else "-"))
    rp_ = find("RotorPy")
    print("RotorPy real-time factor: " + (f"{rp_['simulated_s'] / rp_['wall_s']:.2f}x" if rp_ else "-"))
    for name, other in (("Ecos", ec), ("libcosim", lc)):
        if nat and other:
            cpu = (f"; on CPU time {other['cpu_s'] / nat['cpu_s']:.1f}x"
                   if other.get("cpu_s") and nat.get("cpu_s") else "")
            print(f"native runner vs {name} (QuadPID): {other['wall_s'] / nat['wall_s']:.1f}x faster{cpu}")
        else:
            print(f"native runner vs {name} (QuadPID): -")
    # The issue's measure: the whole job, load and run. quadsim: the process from its start to its exit
    # (loading both FMUs, from its FMU cache, warm: native() ran once untimed first; the run, the CSV
    # of every signal and metrics.json written); Ecos: from creating the EcosSimulation of the SSP to
    # the last step; libcosim: from creating the execution to the last step
    # (tests/python/libcosim_run.py's wall_s). Best of the repeats, like the rows. Then the same with
    # `quadsim run --no-csv`: nothing written per step, as the other two.
    if nat and nat.get("load_run_s"):
        print(f"whole job: quadsim's FMU cache warm (a first run, not timed, fills it), best of {args.repeat}")
        for title, key in (("", "load_run_s"), (", no CSV", "load_run_no_csv_s")):
            if not nat.get(key):
                continue
            parts = [f"quadsim process {nat[key]:.3f} s"]
            for name, other, target in (("Ecos", ec, 15), ("libcosim", lc, 30)):
                if other and other.get("load_run_s"):
                    parts.append(f"{name} {other['load_run_s']:.3f} s: quadsim {other['load_run_s'] / nat[key]:.1f}x "
                                 f"faster (target >= {target}x)")
            print(f"whole job, load and run{title} (QuadPID): " + "; ".join(parts))
    if ec:
        pos = ", ".join(f"{x:.4f}" for x in ec["final_position"])
        print(f"Ecos (QuadPID) final position: [{pos}] m, rotor_health[1] = {ec['rotor_health_1']:g}")
    rp = find("RotorPy")
    print("Python master vs RotorPy: " + (f"{rp['wall_s'] / master:.0f}x faster (target >= 100x); on CPU time "
                                          f"{rp['cpu_s'] / pm['cpu_s']:.0f}x" if rp else "-"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
