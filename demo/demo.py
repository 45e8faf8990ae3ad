#!/usr/bin/env python3
"""Closed-loop demo of the quadrotor FMUs (QuadrotorPlant + QuadPID).

Runs a few scenarios with the fixed-step master in tests/python/cosim.py,
prints a metrics table and writes a PNG (position, attitude and motor
commands per run).

    python demo/demo.py [--out dist/demo.png] [--fmu-dir DIR] [--h 0.01]

The FMUs are taken from --fmu-dir, else $QUAD_FMU_DIR, else <repo>/dist
(build them with `cargo run --release -p packaging`).

Exit status: 0 when all scenarios ran (a vehicle crashing in a fault scenario
is a result, not a failure); 1 when an FMU is missing, fails to load, or an
FMI call fails; 2 for bad command-line arguments.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "python"))

import numpy as np  # noqa: E402

import cosim  # noqa: E402


@dataclass
class Scenario:
    name: str
    t_end: float
    reference: Callable[[float], dict]
    plant_parameters: dict = field(default_factory=dict)
    plant_inputs: list = field(default_factory=list)   # [(t, {input: value})]
    events: list = field(default_factory=list)         # [(t, label)] for the plot


def hold(x=0.0, y=0.0, z=1.0, yaw=0.0):
    return lambda t: {"position_ref": [x, y, z], "yaw_ref": yaw}


def scenarios() -> list[Scenario]:
    t_step = 1.0
    return [
        Scenario("hover", 10.0, hold()),
        Scenario("x step 1 m @1 s", 12.0,
                 lambda t: {"position_ref": [1.0 if t >= t_step - 1e-9 else 0.0, 0.0, 1.0],
                            "yaw_ref": 0.0},
                 events=[(t_step, "step")]),
        Scenario("rotor 1 loss @12 s", 20.0, hold(),
                 plant_parameters={"fault_rotor": 1, "fault_time": 12.0, "fault_effectiveness": 0.0},
                 events=[(12.0, "rotor 1 lost")]),
        # bias set through the input at 5 s; gyro_fault_time = 5 s as well, so the
        # fault starts at 5 s whether the plant gates gyro faults by time or not
        Scenario("gyro bias 0.5 rad/s @5 s", 15.0, hold(),
                 plant_parameters={"gyro_fault_time": 5.0},
                 plant_inputs=[(5.0, {"gyro_bias": [0.5, 0.5, 0.5]})],
                 events=[(5.0, "gyro bias")]),
    ]


def metrics(res: cosim.Result) -> dict:
    pos = res["position"]
    ref = res["position_ref"]
    err = np.linalg.norm(pos - ref, axis=1)
    att = res["attitude"]
    tilt = np.degrees(np.arccos(np.clip(np.cos(att[:, 0]) * np.cos(att[:, 1]), -1.0, 1.0)))
    crashed = bool(np.any(res["crashed"])) if "crashed" in res else False
    t_crash = float(res.t[np.argmax(res["crashed"])]) if crashed else math.nan
    return {
        "rms_pos_err": float(np.sqrt(np.mean(err**2))),
        "max_alt_dev": float(np.max(np.abs(pos[:, 2] - ref[:, 2]))),
        "max_tilt_deg": float(np.max(tilt)),
        "crashed": crashed,
        "t_crash": t_crash,
        "touchdown": float(res["touchdown_speed"][-1]) if "touchdown_speed" in res else math.nan,
        "final_pos_err": float(err[-1]),
    }


def print_table(rows: list[tuple[str, dict | None, str]]):
    head = (f"{'scenario':<26} {'RMS pos err':>11} {'max |dz|':>9} {'max tilt':>9} "
            f"{'crashed':>8} {'t crash':>8} {'final err':>10}")
    print(head)
    print("-" * len(head))
    for name, m, note in rows:
        if m is None:
            print(f"{name:<26} {'FAILED: ' + note}")
            continue
        tc = f"{m['t_crash']:.2f} s" if m["crashed"] else "-"
        print(f"{name:<26} {m['rms_pos_err']:>9.4f} m {m['max_alt_dev']:>7.4f} m "
              f"{m['max_tilt_deg']:>7.2f} ° {str(m['crashed']):>8} {tc:>8} "
              f"{m['final_pos_err']:>8.4f} m" + (f"  ({note})" if note else ""))


def plot(results: list[tuple[Scenario, cosim.Result]], out: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(results)
    fig, axes = plt.subplots(n, 3, figsize=(16, 3.2 * n), squeeze=False, sharex="row")
    for row, (sc, res) in enumerate(results):
        t = res.t
        ax_p, ax_a, ax_m = axes[row]
        pos, ref = res["position"], res["position_ref"]
        for i, (lbl, c) in enumerate(zip("xyz", ("C0", "C1", "C2"))):
            ax_p.plot(t, pos[:, i], c, label=lbl)
            ax_p.plot(t, ref[:, i], c, ls="--", lw=0.8)
        ax_p.set_ylabel(f"{sc.name}\nposition [m]")
        att = np.degrees(res["attitude"])
        for i, lbl in enumerate(("roll", "pitch", "yaw")):
            ax_a.plot(t, att[:, i], label=lbl)
        ax_a.set_ylabel("attitude [deg]")
        cmd = res["motor_cmd"]
        for i in range(cmd.shape[1]):
            ax_m.plot(t, cmd[:, i], label=f"motor {i + 1}", lw=0.9)
        ax_m.set_ylabel("motor_cmd [-]")
        ax_m.set_ylim(-0.05, 1.05)
        # keep round-off-level wiggles (e.g. 1e-13 deg in hover) from filling the axes
        for ax, span in ((ax_p, 0.2), (ax_a, 2.0)):
            lo, hi = ax.get_ylim()
            if hi - lo < span:
                mid = 0.5 * (hi + lo)
                ax.set_ylim(mid - span / 2, mid + span / 2)
        for ax in (ax_p, ax_a, ax_m):
            ax.grid(True, alpha=0.3)
            for te, label in sc.events:
                ax.axvline(te, color="k", ls=":", lw=0.8)
            if "crashed" in res and np.any(res["crashed"]):
                ax.axvline(res.t[np.argmax(res["crashed"])], color="r", ls="-", lw=0.8)
        if row == 0:
            ax_p.set_title("position (dashed: reference)")
            ax_a.set_title("attitude (ZYX)")
            ax_m.set_title("motor commands (red line: crash)")
        if row == n - 1:
            for ax in (ax_p, ax_a, ax_m):
                ax.set_xlabel("t [s]")
        for ax in (ax_p, ax_a, ax_m):
            ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=REPO / "dist" / "demo.png",
                    help="PNG to write (default: <repo>/dist/demo.png)")
    ap.add_argument("--fmu-dir", type=Path, default=None,
                    help="directory with QuadrotorPlant.fmu and QuadPID.fmu")
    ap.add_argument("--h", type=float, default=0.01, help="communication step [s]")
    args = ap.parse_args(argv)
    if not args.h > 0:
        ap.error("--h must be > 0")
    if args.fmu_dir is not None:
        os.environ["QUAD_FMU_DIR"] = str(args.fmu_dir)

    try:
        plant = cosim.Model(cosim.fmu_path(cosim.PLANT_FILE))
        controller = cosim.Model(cosim.fmu_path(cosim.CONTROLLER_FILE))
    except Exception as e:  # missing file, unreadable model description, ...
        print(f"error: cannot load the FMUs: {e}", file=sys.stderr)
        return 1

    print(f"FMUs: {plant.path}, {controller.path}; h = {args.h} s; "
          f"hover motor_cmd = {cosim.hover_command(plant):.4f}\n")
    failed = False
    rows, results = [], []
    try:
        for sc in scenarios():
            try:
                res = cosim.run_closed_loop(sc.t_end, args.h, plant=plant, controller=controller,
                                            plant_parameters=sc.plant_parameters,
                                            reference=sc.reference,
                                            plant_inputs=sc.plant_inputs or None)
            except Exception as e:
                failed = True
                traceback.print_exc()
                rows.append((sc.name, None, f"{type(e).__name__}: {e}"))
                continue
            rows.append((sc.name, metrics(res), res.stop_reason))
            results.append((sc, res))
    finally:
        plant.cleanup()
        controller.cleanup()

    print_table(rows)
    if results:
        try:
            plot(results, args.out)
            print(f"\nwrote {args.out}")
        except Exception:
            traceback.print_exc()
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
