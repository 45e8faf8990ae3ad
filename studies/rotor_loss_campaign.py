"""Rotor-loss campaign: QuadFaultTolerant (told and not told) and QuadPID on
the full nonlinear plant, each case a scenario flown by the native runner (quadfmu.scenario.fly,
``quadsim run``).

Also the project's other controller FMUs (those dist/fmus.json lists: QuadFuzzyPID, QuadMamdani,
QuadKalmanPID, QuadAdaptiveFuzzy, ...) found next to them, with their defaults, and paper 000's
fixed-gain control (QuadPID at every gain QuadFuzzyPID schedules in hover, quadfmu.controls).

Grid: rotor 1-4 x fault time {2, 5, 12} s x effectiveness {0.5, 0.25, 0} x
{hover, 2 m/s forward flight}, at 10 m, 0.005 s communication step, the run
ending 8 s after the fault.  Forward flight: the vehicle starts at 2 m/s
along x with the reference moving at 2 m/s; at the fault the reference
stops where it is (hold that point).

Metrics per run (after the fault): the outcome as quadsim scores it (the one
definition, README "Outcome": survived = no crash, never more than 1 m below
the reference after the fault and within 1 m of it at the end); max altitude
loss; position error 5 s after the fault; steady yaw rate (mean over the last
2 s); detection time (detection_time - fault_time, where the controller
reports one).

Also: the smallest max_rotor_thrust (plant and controller's assumed value)
at which a complete loss of rotor 1 at 5 s in hover is still survived,
with |altitude loss| and error at +5 s, for both modes (the grid of
max_rotor_thrust values is printed).

Run (after `cargo run --release -p packaging`):
    .venv/bin/python studies/rotor_loss_campaign.py [--quick]
Writes studies/out/rotor_loss_campaign.csv, .png (survival plot) and
max_rotor_thrust.csv.  QUAD_FMU_DIR selects the FMU folder (default dist/).
"""

from __future__ import annotations

import argparse
import csv
import os
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from quadfmu import controls
from quadfmu import master as cosim
from quadfmu import registry
from quadfmu import scenario

HERE = Path(__file__).resolve().parent

H = 0.005
ALTITUDE = 10.0
AFTER = 8.0
SPEED = 2.0

CONTROLLERS = [
    # (label, FMU file, controller parameters)
    ("QuadFaultTolerant told", "QuadFaultTolerant.fmu", {"fault_information": 1}),
    ("QuadFaultTolerant not told", "QuadFaultTolerant.fmu", {"fault_information": 0}),
    ("QuadPID", "QuadPID.fmu", {}),
]


def case_scenario(ctrl_file, ctrl_params, rotor, fault_time, effectiveness, speed, max_thrust=None) -> dict:
    """One case as a scenario for the native runner: hover at 10 m (or 2 m/s along x, the
    reference moving with it until the fault, then holding that point: a steps reference with one
    row per communication point, which is the ramp exactly where the controller reads it), the
    rotor fault as a scheduled input."""
    pp, cp = {}, dict(ctrl_params)
    if speed:
        pp["initial_velocity[1]"] = speed
    if max_thrust is not None:
        pp["max_rotor_thrust"] = max_thrust
        cp["max_rotor_thrust"] = max_thrust
    if speed:
        n = int(round(fault_time / H))
        reference = {"kind": "steps", "steps": [{"time": k * H, "position": [speed * k * H, 0.0, ALTITUDE]}
                                                for k in range(n + 1)]}
    else:
        reference = {"kind": "hold", "position": [0.0, 0.0, ALTITUDE]}
    return {"name": f"rotor_loss_{rotor}_{fault_time:g}_{effectiveness:g}_{speed:g}", "controller": ctrl_file,
            "duration": fault_time + AFTER, "step": H, "initial_position": [0.0, 0.0, ALTITUDE],
            "reference": reference, "plant_parameters": pp, "controller_parameters": cp,
            "faults": [{"time": fault_time, "input": "rotor_effectiveness", "index": rotor,
                        "value": effectiveness}]}


def run_case(s: dict) -> dict:
    """Flies one case (``quadsim run``) and scores it: the outcome is quadsim's (the one
    definition, README "Outcome": survived = no crash, never more than 1 m below the reference
    after the fault, within 1 m of it at the end); the rest from its metrics and record."""
    res = next(iter(scenario.fly(s).values()))
    m = res.metrics
    fault_time = s["faults"][0]["time"]
    t = res.t
    late = t >= t[-1] - 2.0
    det = m.get("detection_time_s")
    return {
        "outcome": m["outcome"], "survived": m["outcome"] == "survived", "crashed": bool(m["crashed"]),
        "max_altitude_loss": float(m["max_altitude_loss_after_fault_m"]),
        "position_error_5s": float("nan") if m.get("error_5s_after_fault_m") is None
        else float(m["error_5s_after_fault_m"]),
        "final_position_error": float(m["final_position_error_m"]),
        "yaw_rate": float(np.mean(res["body_rate"][late, 2])),
        "detection_delay": float("nan") if det is None else float(det - fault_time),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fault time 5 s only")
    ap.add_argument("--docs", type=Path, default=HERE.parent / "docs" / "studies",
                    help="folder of the committed table, rotor_loss_campaign.md (default docs/studies)")
    args = ap.parse_args()
    out = HERE / "out"
    out.mkdir(exist_ok=True)
    lines = ["<!-- generated by studies/rotor_loss_campaign.py: do not edit -->", "# Rotor-loss campaign", ""]

    def say(text=""):
        print(text)
        lines.append(text)
    # The project's other controllers (dist/fmus.json), with their defaults, when their FMUs are there.
    for f in (registry.entry(c)["file"] for c in registry.controllers()):
        if (cosim.fmu_dir() / f).is_file() and all(c[1] != f for c in CONTROLLERS):
            CONTROLLERS.append((f.removesuffix(".fmu"), f, {}))
    # Paper 000's fixed-gain control: QuadPID at every gain QuadFuzzyPID schedules in hover
    # (altitude and roll/pitch Kp, Ki, Kd), so its row against QuadFuzzyPID's isolates the scheduling.
    if (cosim.fmu_dir() / "QuadFuzzyPID.fmu").is_file():
        plant = cosim.Model(cosim.fmu_path(cosim.PLANT_FILE))
        fuzzy = cosim.Model(cosim.fmu_path("QuadFuzzyPID.fmu"))
        hover_gains, _ = controls.fuzzy_pid_hover_gains(plant, fuzzy, 1, step=H, hover=ALTITUDE)
        fuzzy.cleanup()
        plant.cleanup()
        at = next(k for k, c in enumerate(CONTROLLERS) if c[1] == "QuadFuzzyPID.fmu") + 1
        CONTROLLERS.insert(at, ("QuadPID at QuadFuzzyPID's hover gains", "QuadPID.fmu", hover_gains))
    times = [5.0] if args.quick else [2.0, 5.0, 12.0]
    t0 = time.time()
    keys = [(label, fname, cp, speed, eff, ft, rotor) for label, fname, cp in CONTROLLERS for speed in (0.0, SPEED)
            for eff in (0.5, 0.25, 0.0) for ft in times for rotor in (1, 2, 3, 4)]
    # Each case is one quadsim process: two at a time on the two cores.
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        results = list(pool.map(lambda k: run_case(case_scenario(k[1], k[2], k[6], k[5], k[4], k[3])), keys))
    rows = [{"controller": label, "flight": "hover" if speed == 0 else "2 m/s forward", "effectiveness": eff,
             "fault_time": ft, "rotor": rotor, **m}
            for (label, _, _, speed, eff, ft, rotor), m in zip(keys, results)]
    print(f"{len(rows)} cases flown ({time.time() - t0:.0f} s)", flush=True)

    with open(out / "rotor_loss_campaign.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    # ---- table: per controller x flight x effectiveness (over rotors and fault times)
    say(f"Rotor 1-4 x fault at {', '.join(f'{t:g}' for t in times)} s x effectiveness left, in hover at 10 m and "
        f"in 2 m/s forward flight (the reference stops at the fault), {H * 1000:g} ms steps, {AFTER:g} s flown "
        "after the fault, each case a scenario flown by `quadsim run`. The outcome is quadsim's, the one "
        "definition (README, \"Outcome\"): survived = no crash, never more than 1 m below the reference after the "
        "fault and within 1 m of it at the end; landed = on the ground without a crash; lost = neither. The "
        "medians are over the survivors; the error at +5 s is the distance to the reference 5 s after the fault.")
    say()
    say("| controller | flight | effectiveness | survived | lost / landed / crashed | max altitude loss (median / max, m) "
          "| error at +5 s (median / max, m) | steady yaw rate (median |r|, rad/s) | detection (median / max, s) |")
    say("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, _, _ in CONTROLLERS:
        for flight in ("hover", "2 m/s forward"):
            for eff in (0.5, 0.25, 0.0):
                sel = [r for r in rows if r["controller"] == label and r["flight"] == flight
                       and r["effectiveness"] == eff]
                n_ok = sum(r["survived"] for r in sel)
                others = " / ".join(str(sum(r["outcome"] == o for r in sel)) for o in ("lost", "landed", "crashed"))
                ok = [r for r in sel if r["survived"]]
                alt = np.array([r["max_altitude_loss"] for r in ok])
                err = np.array([r["position_error_5s"] for r in ok])
                yaw = np.array([abs(r["yaw_rate"]) for r in ok])
                det = np.array([r["detection_delay"] for r in sel if np.isfinite(r["detection_delay"])])
                f2 = lambda a: f"{np.median(a):.3f} / {np.max(a):.3f}" if len(a) else "-"  # noqa: E731
                dets = f"{np.median(det):.3f} / {np.max(det):.3f} ({len(det)}/{len(sel)})" if len(det) else "-"
                say(f"| {label} | {flight} | {eff} | {n_ok}/{len(sel)} | {others} | {f2(alt)} | {f2(err)} | "
                      f"{np.median(yaw):.1f} | {dets} |" if len(yaw) else
                      f"| {label} | {flight} | {eff} | {n_ok}/{len(sel)} | {others} | - | - | - | {dets} |")

    # ---- targets (complete loss in hover)
    say()
    for label in ("QuadFaultTolerant told", "QuadFaultTolerant not told"):
        sel = [r for r in rows if r["controller"] == label and r["flight"] == "hover" and r["effectiveness"] == 0.0]
        good = [r for r in sel if r["survived"] and r["max_altitude_loss"] < 0.5 and r["position_error_5s"] < 0.5]
        say(f"target check, {label}, complete loss in hover: {len(good)}/{len(sel)} survived with altitude loss "
              f"< 0.5 m and error at +5 s < 0.5 m")

    # ---- smallest max_rotor_thrust
    thrust_rows = []
    say()
    for label, cp in (("told", {"fault_information": 1}), ("not told", {"fault_information": 0})):
        smallest = None
        for tmax in np.round(np.arange(9.5, 6.95, -0.25), 2):
            m = run_case(case_scenario("QuadFaultTolerant.fmu", cp, 1, 5.0, 0.0, 0.0, max_thrust=float(tmax)))
            thrust_rows.append({"mode": label, "max_rotor_thrust": float(tmax), **m})
            say(f"max_rotor_thrust {tmax:5.2f} N ({label}): survived {m['survived']}, altitude loss "
                  f"{m['max_altitude_loss']:.3f} m, error at +5 s {m['position_error_5s']:.3f} m")
            if m["survived"]:
                smallest = float(tmax)
            else:
                break
        say(f"smallest max_rotor_thrust surviving (0.25 N grid, rotor 1 lost at 5 s in hover, {label}): {smallest} N")
    with open(out / "max_rotor_thrust.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(thrust_rows[0]))
        w.writeheader()
        w.writerows(thrust_rows)

    # ---- survival plot
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    width = 0.8 / len(CONTROLLERS)
    for ax, flight in zip(axes, ("hover", "2 m/s forward")):
        for k, (label, _, _) in enumerate(CONTROLLERS):
            rates = []
            for eff in (0.5, 0.25, 0.0):
                sel = [r for r in rows if r["controller"] == label and r["flight"] == flight
                       and r["effectiveness"] == eff]
                rates.append(100.0 * sum(r["survived"] for r in sel) / max(1, len(sel)))
            ax.bar(np.arange(3) + (k - (len(CONTROLLERS) - 1) / 2) * width, rates, width, label=label)
        ax.set_xticks(np.arange(3), ["50 % left", "25 % left", "complete loss"])
        ax.set_title(f"{flight}: rotor 1-4, fault at {', '.join(f'{t:g}' for t in times)} s")
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("survived (%)")
    axes[0].legend(loc="lower left", fontsize=8)
    fig.suptitle("Single-rotor loss on the full nonlinear plant (paper 002 airframe, 9.5 N per rotor)")
    fig.tight_layout()
    fig.savefig(out / "rotor_loss_campaign.png", dpi=120)
    if not args.quick:
        args.docs.mkdir(parents=True, exist_ok=True)
        (args.docs / "rotor_loss_campaign.md").write_text("\n".join(lines) + "\n")
    print(f"\nwrote {out / 'rotor_loss_campaign.csv'}, {out / 'rotor_loss_campaign.png'}, "
          f"{out / 'max_rotor_thrust.csv'} ({time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
