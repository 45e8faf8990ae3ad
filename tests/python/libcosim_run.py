"""Run an SSP through libcosim (libcosimpy) and print the plant trajectory as JSON.

    python libcosim_run.py SSP_FILE [STOP_TIME_S]

The execution is created exactly as a user would: ``CosimExecution.from_ssp_file(path)``
with no step size, so libcosim takes its fixed step from the SSP's OSP annotation
(``osp:FixedStepAlgorithm baseStepSize``). It is run in its own process by
test_libcosim.py because libcosim may crash the process (segmentation fault) on an
SSP it cannot handle; the test then reports the return code instead of dying.

Output (one JSON object on the last stdout line): the time of each step (s), the plant's
``position[1..3]`` and ``crashed`` after each step, the slave names, the wall-clock
time of the run (s, from creating the execution to the last step) and the step count. No fmpy here, on purpose.
"""

from __future__ import annotations

import json
import sys
import time

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

PLANT = "plant"
POSITION = [f"position[{k}]" for k in (1, 2, 3)]
CRASHED = "crashed"
NANOS = 1_000_000_000


def references(execution: CosimExecution, slave: int) -> dict[str, int]:
    """Variable name -> value reference, for one slave."""
    return {v.name.decode(): v.reference for v in execution.slave_variables(slave)}


def run(ssp: str, stop_time: float) -> dict:
    log_output_level(CosimLogLevel.WARNING)  # libcosim logs to stdout; keep it to warnings
    wall = time.perf_counter()
    execution = CosimExecution.from_ssp_file(ssp)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    names = [s.name.decode() for s in execution.slave_infos()]
    plant = execution.slave_index_from_instance_name(PLANT)
    if plant is None:
        raise SystemExit(f"no slave named {PLANT!r} in {names}")
    vr = references(execution, plant)
    position_vr = [vr[n] for n in POSITION]
    crashed_vr = [vr[CRASHED]]

    t, x, y, z, crashed = [], [], [], [], []
    stop_ns = round(stop_time * NANOS)
    while True:
        if not execution.step():
            raise SystemExit(f"step failed at t = {t[-1] if t else 0.0} s")
        now = execution.status().current_time
        p = observer.last_real_values(plant, position_vr)
        t.append(now / NANOS)
        x.append(p[0])
        y.append(p[1])
        z.append(p[2])
        crashed.append(bool(observer.last_boolean_values(plant, crashed_vr)[0]))
        if now >= stop_ns:
            break
    return {
        "slaves": names,
        "steps": len(t),
        "time": t,
        "x": x,
        "y": y,
        "z": z,
        "crashed": crashed,
        "wall_s": time.perf_counter() - wall,
    }


def main() -> None:
    ssp = sys.argv[1]
    stop_time = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    result = run(ssp, stop_time)
    print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
