"""Run an SSP through libcosim (libcosimpy) and print the plant trajectory as JSON.

    python libcosim_run.py SSP_FILE [STOP_TIME_S] [--step S] [--initial SLAVE VARIABLE VALUE ...]
                           [--event TIME VARIABLE VALUE ...] [--until]

By default the execution is created exactly as a user would: ``CosimExecution.from_ssp_file(path)``
with no step size, so libcosim takes its fixed step from the SSP's OSP annotation
(``osp:FixedStepAlgorithm baseStepSize``); ``--step S`` overrides it (``from_ssp_file(path, step_ns)``).
It is run in its own process by test_libcosim.py (and benches/closed_loop.py) because libcosim may
crash the process (segmentation fault) on an SSP it cannot handle; the caller then reports the
return code instead of dying.

``--event TIME VARIABLE VALUE`` (repeatable) overrides a Real variable of the plant from TIME (s) on
through libcosim's own scenario mechanism: the events go into a libcosim scenario file (JSON,
``action: override``) loaded with ``CosimExecution.load_scenario`` on a scenario-manager manipulator,
e.g. ``--event 2 'rotor_effectiveness[1]' 0.5`` for a rotor losing half its effectiveness at 2 s.

``--initial SLAVE VARIABLE VALUE`` (repeatable) sets a Real start value before initialization
(``CosimExecution.real_initial_value``), e.g. ``--initial plant 'initial_position[3]' 10``.

``--until`` runs ``simulate_until(STOP_TIME)`` in one call (no Python per step, for timing) and
records only the final state.

Output (one JSON object on the last stdout line): the time of each step (s), the plant's
``position[1..3]`` and ``crashed`` after each step, the slave names, the step size (s), the wall-clock
time of the run (``wall_s``: from creating the execution to the last step; ``run_wall_s``: the
stepping alone; ``run_cpu_s`` its process CPU time) and the step count. No fmpy here, on purpose.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver

PLANT = "plant"
POSITION = [f"position[{k}]" for k in (1, 2, 3)]
CRASHED = "crashed"
NANOS = 1_000_000_000


def references(execution: CosimExecution, slave: int) -> dict[str, int]:
    """Variable name -> value reference, for one slave."""
    return {v.name.decode(): v.reference for v in execution.slave_variables(slave)}


def scenario_file(events: list[tuple[float, str, float]], stop_time: float, folder: str) -> str:
    """A libcosim scenario (JSON) overriding plant variables at the given times."""
    path = os.path.join(folder, "scenario.json")
    with open(path, "w") as f:
        json.dump({
            "description": "plant input overrides from libcosim_run.py --event",
            "defaults": {"model": PLANT, "action": "override"},
            "events": [{"time": t, "variable": name, "value": value} for t, name, value in events],
            "end": stop_time,
        }, f)
    return path


def run(ssp: str, stop_time: float, step: float | None = None, events=(), until: bool = False,
        initial=()) -> dict:
    log_output_level(CosimLogLevel.WARNING)  # libcosim logs to stdout; keep it to warnings
    with tempfile.TemporaryDirectory() as folder:
        wall = time.perf_counter()
        if step is None:
            execution = CosimExecution.from_ssp_file(ssp)
        else:
            execution = CosimExecution.from_ssp_file(ssp, step_size=round(step * NANOS))
        observer = CosimObserver.create_last_value()
        execution.add_observer(observer)
        names = [s.name.decode() for s in execution.slave_infos()]
        plant = execution.slave_index_from_instance_name(PLANT)
        if plant is None:
            raise SystemExit(f"no slave named {PLANT!r} in {names}")
        vr = references(execution, plant)
        position_vr = [vr[n] for n in POSITION]
        crashed_vr = [vr[CRASHED]]
        for slave_name, name, value in initial:
            slave = execution.slave_index_from_instance_name(slave_name)
            if slave is None:
                raise SystemExit(f"no slave named {slave_name!r} in {names}")
            refs = references(execution, slave)
            if name not in refs:
                raise SystemExit(f"{slave_name} has no variable {name!r}")
            if not execution.real_initial_value(slave, refs[name], value):
                raise SystemExit(f"libcosim refused the initial value {slave_name}.{name} = {value}")
        if events:
            for _, name, _ in events:
                if name not in vr:
                    raise SystemExit(f"the plant has no variable {name!r}")
            manager = CosimManipulator.create_scenario_manager()
            if not execution.add_manipulator(manager):
                raise SystemExit("could not add libcosim's scenario manager")
            # libcosim counts a scenario's times from when it is loaded: here, before the first step
            if not execution.load_scenario(manager, scenario_file(list(events), stop_time, folder)):
                raise SystemExit("libcosim refused the scenario file")

        t, x, y, z, crashed = [], [], [], [], []
        stop_ns = round(stop_time * NANOS)

        def sample(now):
            p = observer.last_real_values(plant, position_vr)
            t.append(now / NANOS)
            x.append(p[0])
            y.append(p[1])
            z.append(p[2])
            crashed.append(bool(observer.last_boolean_values(plant, crashed_vr)[0]))

        start, cpu = time.perf_counter(), time.process_time()
        if until:
            if not execution.simulate_until(stop_ns):
                raise SystemExit("simulate_until failed")
            sample(execution.status().current_time)
        else:
            while True:
                if not execution.step():
                    raise SystemExit(f"step failed at t = {t[-1] if t else 0.0} s")
                now = execution.status().current_time
                sample(now)
                if now >= stop_ns:
                    break
        end, cpu = time.perf_counter(), time.process_time() - cpu
    return {
        "slaves": names,
        # simulate_until records only the end: the steps are the simulated time over the step
        "steps": (round(stop_ns / round(step * NANOS)) if step else None) if until else len(t),
        "time": t,
        "x": x,
        "y": y,
        "z": z,
        "crashed": crashed,
        "wall_s": end - wall,
        "run_wall_s": end - start,
        "run_cpu_s": cpu,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ssp")
    ap.add_argument("stop_time", nargs="?", type=float, default=10.0)
    ap.add_argument("--step", type=float, help="communication step (s); default: the SSP's OSP annotation")
    ap.add_argument("--initial", nargs=3, action="append", default=[], metavar=("SLAVE", "VARIABLE", "VALUE"),
                    help="a Real start value, set before initialization")
    ap.add_argument("--event", nargs=3, action="append", default=[], metavar=("TIME", "VARIABLE", "VALUE"),
                    help="override a plant variable from TIME (s) on, through a libcosim scenario file")
    ap.add_argument("--until", action="store_true", help="one simulate_until call, record only the end")
    args = ap.parse_args()
    events = [(float(t), name, float(v)) for t, name, v in args.event]
    initial = [(slave, name, float(v)) for slave, name, v in args.initial]
    result = run(args.ssp, args.stop_time, args.step, events, args.until, initial)
    print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
