#!/usr/bin/env python3
"""Double rotor faults against what physics allows (issue 27's table). Writes
docs/studies/double_faults.md.

Each case: hover at 10 m, a first rotor fault at 2-4 s and a second on another rotor 1-4 s later
(partial then complete, complete then partial, or both partial, any pair; a partial fault leaves
an effectiveness of 0.3-0.9), not told, sensor noise on, a steady wind of up to 5 m/s from any
direction, 5 ms steps, flown to 20 s (long enough to touch down from 10 m at a controlled speed).
The feasibility oracle (crates/feasibility, ``quadsim feasible``) says for each case whether a
steady flight state that holds altitude exists on the rotor effectiveness left after both faults;
every shipped controller flies every case through ``quadsim batch``, and each run's outcome is
quadsim's (the one definition, README "Outcome"). The score: survived among the feasible cases,
landed (or survived) among the infeasible ones.

Three samples, each drawn from its own seed fixed here: DEV and DEV-LARGE (200 rotor cases; for
choosing parameters) and TEST (reported below; no parameter was chosen on it). QuadFaultTolerant's
double-fault parameters were chosen on `fmu-fault-tolerant/tests/double_faults.rs`'s DEV sample,
another draw, and, since the four-rotor hold (`model::four_rotors_hold`, `HOLD_MAX_SPIN`), on
this study's DEV and DEV-LARGE samples as well.

For the cases with a steady hover the oracle also bounds the spin-up transient after the second
fault (``quadsim feasible``'s ``transient``, ``feasibility::double_fault_transient``): the altitude
ANY law must lose while the yaw spin changes, from the most favourable steady state of the first
fault's effectiveness that the first fault's transient can have reached by the second (or, if
none, any spin within reach), the altitude lost before counted as 0. A case is feasible through
the transient if that bound stays within the 1 m band.

    cargo run --release -p packaging && cargo build --release -p quadsim
    .venv/bin/python studies/double_faults.py [--docs DIR] [--sample dev|dev-large|test]   # about 30 s (dev-large: 200 cases, about 2 min)
    .venv/bin/python studies/double_faults.py --oracle-only [--sample ...]  # the oracle's counts, no flying
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from quadfmu import bench
from quadfmu import scenario

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = {"dev": 0x27DE7, "dev-large": 0x27DE8, "test": 0x27E57}
# Rotor cases per sample: dev-large, a larger DEV draw for choices the 60 cases cannot tell apart
# (model::four_rotors_hold was chosen on it).
CASES_OF = {"dev": 60, "dev-large": 200, "test": 60}
CONTROLLERS = bench.SHIPPED
ALTITUDE = 10.0
DURATION = 20.0
STEP = 0.005
PARTIAL = (0.3, 0.9)
FIRST = (2.0, 4.0)
GAP = (1.0, 4.0)
WIND = (0.0, 5.0)
KINDS = ("partial then complete", "complete then partial", "two partial")


def cases(sample: str) -> list[dict]:
    """The sample's cases: {"id", "kind", "faults", "scenario"} in a fixed order."""
    rng = np.random.default_rng(SAMPLES[sample])
    noise = bench.load_suite()["noise"]
    out = []
    for k in range(CASES_OF[sample]):
        kind = KINDS[int(rng.integers(0, len(KINDS)))]
        r1 = int(rng.integers(1, 5))
        r2 = int(rng.choice([r for r in (1, 2, 3, 4) if r != r1]))
        e1 = 0.0 if kind == "complete then partial" else round(float(rng.uniform(*PARTIAL)), 3)
        e2 = 0.0 if kind == "partial then complete" else round(float(rng.uniform(*PARTIAL)), 3)
        t1 = round(float(rng.uniform(*FIRST)), 3)
        t2 = round(t1 + float(rng.uniform(*GAP)), 3)
        speed, heading = float(rng.uniform(*WIND)), float(rng.uniform(0.0, 2.0 * math.pi))
        wind = [round(speed * math.cos(heading), 3), round(speed * math.sin(heading), 3), 0.0]
        faults = [{"time": t1, "input": "rotor_effectiveness", "index": r1, "value": e1},
                  {"time": t2, "input": "rotor_effectiveness", "index": r2, "value": e2}]
        name = f"{sample}-{k:03d}"
        s = {"name": name, "description": f"studies/double_faults.py: {kind}", "duration": DURATION, "step": STEP,
             "initial_position": [0.0, 0.0, ALTITUDE], "reference": {"kind": "hold", "position": [0.0, 0.0, ALTITUDE]},
             "seed": int(rng.integers(1, 16)), "noise": noise,
             "faults": [{"time": 0.0, "input": "wind", "value": wind}, *faults]}
        out.append({"id": name, "kind": kind, "faults": faults, "wind": math.hypot(wind[0], wind[1]), "scenario": s})
    return out


GYRO_CASES = 48
GYRO_DURATION = 16.0
GYRO_BASES = ("hover", "step_x", "circle", "forward")
GYRO_WITH = ("alone", "partial rotor loss first", "partial rotor loss after")
GYRO_PARTIAL = (0.5, 0.9)
STUCK = (0.05, 0.5)


def gyro_cases(sample: str) -> list[dict]:
    """A dead or stuck roll, pitch or yaw gyro, alone or with a partial rotor loss (0.5-0.9 left,
    four-rotor flight still possible) before or after it, 1-3 s apart, in hover, a 1-4 m x step
    (1 s after the last fault), a circle or 1.5 m/s forward flight (bench/suite.json's bases),
    sensor noise on: {"id", "kind", "base", "faults", "scenario"}."""
    rng = np.random.default_rng([SAMPLES[sample], 2])
    suite = bench.load_suite()
    suite = {**suite, "duration": GYRO_DURATION}
    out = []
    for k in range(GYRO_CASES):
        base = GYRO_BASES[int(rng.integers(0, len(GYRO_BASES)))]
        with_ = GYRO_WITH[int(rng.integers(0, len(GYRO_WITH)))]
        axis = int(rng.integers(1, 4))
        stuck = rng.uniform() < 0.5
        value = round(float(rng.uniform(*STUCK)) * (1 if rng.uniform() < 0.5 else -1), 3)
        t1 = round(float(rng.uniform(*FIRST)), 3)
        t2 = round(t1 + float(rng.uniform(1.0, 3.0)), 3)
        rotor, eff = int(rng.integers(1, 5)), round(float(rng.uniform(*GYRO_PARTIAL)), 3)
        t_gyro, t_rotor = {"alone": (t1, None), "partial rotor loss first": (t2, t1),
                           "partial rotor loss after": (t1, t2)}[with_]
        ref, start = bench.reference(suite, "hover" if base == "step_x" else base, rng)
        if base == "step_x":
            size = round(float(rng.uniform(1.0, 4.0)), 3)
            t_step = round(max(t_gyro, t_rotor or 0.0) + 1.0, 3)
            ref = {"kind": "steps", "steps": [{"time": 0.0, "position": start},
                                              {"time": t_step, "position": [start[0] + size, start[1], start[2]]}]}
        pp = {f"gyro_axis_fault[{axis}]": 2 if stuck else 1, "gyro_axis_fault_time": t_gyro}
        if stuck:
            pp[f"gyro_stuck_value[{axis}]"] = value
        faults = [] if t_rotor is None else [
            {"time": t_rotor, "input": "rotor_effectiveness", "index": rotor, "value": eff}]
        name = f"{sample}-gyro-{k:03d}"
        what = f"{'roll pitch yaw'.split()[axis - 1]} gyro " + (f"stuck at {value:g} rad/s" if stuck else "dead")
        what += f" ({t_gyro:g} s)"
        if t_rotor is not None:
            rotor_text = f"rotor {rotor} at {eff:g} ({t_rotor:g} s)"
            what = f"{rotor_text}, then {what}" if t_rotor < t_gyro else f"{what}, then {rotor_text}"
        s = {"name": name, "description": f"studies/double_faults.py: gyro, {with_}", "duration": GYRO_DURATION,
             "step": STEP, "initial_position": start, "reference": ref, "seed": int(rng.integers(1, 16)),
             "noise": suite["noise"], "plant_parameters": pp, "faults": faults}
        out.append({"id": name, "kind": with_, "base": base, "what": what, "scenario": s})
    return out


def transients(todo: list[dict]) -> dict[str, dict | None]:
    """`quadsim feasible --batch`'s `transient` of each case (two rotor faults: always there)."""
    lines = [json.dumps({"id": c["id"], "scenario": c["scenario"]}) for c in todo]
    command = ["feasible", "--batch", "CASES", "--jobs", str(os.cpu_count() or 1)]
    return {r["id"]: r.get("transient") for r in scenario.quadsim_lines(command, lines, error=SystemExit)}


def through(verdict: dict, transient: dict | None) -> bool:
    """Feasible through the transient: a steady hover, and the transient bound within the band."""
    return bool(verdict["feasible"] and transient and transient["within_band"])


def through_from_slowest(verdict: dict, transient: dict | None) -> bool:
    """The same from the first fault's steady state with the spin nearest 0 (`slowest_start`): not a
    bound on every law, but on one that holds the yaw as still as the first fault allows."""
    s = transient and transient["slowest_start"]
    return bool(verdict["feasible"] and s and s["recovered"] and s["loss_m"] <= transient["band_m"])


def fly(todo: list[dict], controller: str) -> dict[str, dict]:
    """`quadsim batch` of the cases with `controller`: {id: metrics}."""
    lines = [json.dumps({"id": c["id"], "scenario": {**c["scenario"], "controller": controller}}) for c in todo]
    command = ["batch", "CASES", "--jobs", str(os.cpu_count() or 1), "--no-timing"]
    return {r["id"]: r["metrics"] for r in scenario.quadsim_lines(command, lines, error=SystemExit)}


def describe(c: dict) -> str:
    return ", then ".join(f"rotor {f['index']} at {f['value']:g} ({f['time']:g} s)" for f in c["faults"])


MODES = {"FourRotors": "four rotors", "ThreeRotors": "three rotors", "TwoOpposite": "two opposite rotors",
         "TwoAdjacent": "two adjacent rotors", "OneRotor": "one rotor", "None": "none"}
CRASH_SPEED = 1.0  # the plant's default crash_speed, m/s
MARK = {"survived": "S", "landed": "L", "lost": "-", "crashed": "X"}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", type=Path, default=ROOT / "docs" / "studies",
                    help="folder of double_faults.md (default docs/studies; a dev sample: double_faults_<sample>.md)")
    ap.add_argument("--sample", choices=sorted(SAMPLES), default="test",
                    help="the sample to fly (default test, the one the docs report)")
    ap.add_argument("--oracle-only", action="store_true",
                    help="print the oracle's counts (feasible, feasible through the transient) and every "
                         "feasible case's transient bound; fly nothing, write nothing")
    args = ap.parse_args(argv)
    todo = cases(args.sample)
    verdicts = bench.oracle(todo, descent=True)
    trans = transients(todo)
    feasible = [c for c in todo if verdicts[c["id"]]["feasible"]]
    infeasible = [c for c in todo if not verdicts[c["id"]]["feasible"]]
    passing = [c for c in feasible if through(verdicts[c["id"]], trans[c["id"]])]
    still = [c for c in feasible if through_from_slowest(verdicts[c["id"]], trans[c["id"]])]
    if args.oracle_only:
        for c in feasible:
            t = trans[c["id"]]
            slow = t["slowest_start"]
            over = "" if through(verdicts[c["id"]], t) else " >1 m"
            print(f"{c['id']} {c['kind']:22} {describe(c):48} bound {t['loss_m']:6.3f} m "
                  f"({t['start']}, spin {t['spin_before_rad_s']:+5.1f} rad/s){over}"
                  f"; slowest start {slow['spin_before_rad_s']:+5.1f} rad/s: {slow['loss_m']:6.2f} m")
        print(f"sample {args.sample}: {len(todo)} cases, {len(feasible)} feasible, {len(passing)} of them feasible "
              f"through the transient; {len(still)} from the slowest steady spin of the first fault")
        return 0
    results = {name: fly(todo, f"{name}.fmu") for name in CONTROLLERS}

    lines = ["<!-- generated by studies/double_faults.py: do not edit -->", "# Double rotor faults", "",
             " ".join(__doc__.split("\n\n")[1].split()).replace("``", "`"), "",
             f"Sample **{args.sample}** (seed {SAMPLES[args.sample]:#x}), {len(todo)} cases: the oracle calls "
             f"{len(feasible)} feasible and {len(infeasible)} infeasible. Of the infeasible, "
             f"{sum(verdicts[c['id']]['descent']['slowest_sink_m_s'] < CRASH_SPEED for c in infeasible)} could "
             f"touch down below the plant's crash_speed ({CRASH_SPEED:g} m/s) in a steady descent: for the rest "
             "the most lift of any steady state within the rotor limits (`quadsim feasible`'s `descent`) leaves a "
             "faster sink. This bounds steady descents only: a transient at touch-down (a flare on every rotor "
             "left, its torques unbalanced for a moment) could brake some of them, and no law here tries it.", "",
             f"Of the {len(feasible)} feasible, **{len(passing)} are feasible through the transient** (the "
             "transient bound after the second fault within the 1 m band) and "
             f"{len(feasible) - len(passing)} are steady-feasible but the transient alone loses more than 1 m. "
             "The bound (`feasibility::double_fault_transient`, crates/feasibility/src/transient.rs) is a lower "
             "bound for any law under its model's assumptions: the spin bounded through the yaw equation, the "
             "roll and pitch rates quasi-steady at the spin (the relaxed hover of Mueller & D'Andrea, ICRA 2014 "
             "and IJRR 2016), the spin and the lift relaxed independently, the start the most favourable steady "
             "state of the first fault within reach (or any spin within reach), no altitude lost before the "
             "second fault, no wind, noise or delay. From the first fault's steady state with the spin nearest 0 "
             f"instead (not a bound on every law: on one that holds the yaw as still as the first fault allows), "
             f"{len(still)} of the {len(feasible)} stay within the band.", "",
             "## Score", "",
             "| controller | survived (feasible) | survived (feasible through the transient) "
             "| landed or survived (infeasible) | lost | crashed |",
             "| --- | --- | --- | --- | --- | --- |"]
    for name in CONTROLLERS:
        m = results[name]
        surv = sum(m[c["id"]]["outcome"] == "survived" for c in feasible)
        land = sum(m[c["id"]]["outcome"] in ("landed", "survived") for c in infeasible)
        lost = sum(m[c["id"]]["outcome"] == "lost" for c in todo)
        crash = sum(m[c["id"]]["outcome"] == "crashed" for c in todo)
        through_surv = sum(m[c["id"]]["outcome"] == "survived" for c in passing)
        pct = lambda a, b: f"{a}/{b} ({100 * a / b:.0f} %)" if b else "-"  # noqa: E731
        lines.append(f"| {name} | {pct(surv, len(feasible))} | {pct(through_surv, len(passing))} "
                     f"| {pct(land, len(infeasible))} | {lost} | {crash} |")
    ft = results["QuadFaultTolerant"]
    ft_through = sum(ft[c["id"]]["outcome"] == "survived" for c in passing)
    ft_still = sum(ft[c["id"]]["outcome"] == "survived" for c in still)
    lines += ["", f"Of the {len(feasible)} feasible, {len(passing)} are feasible through the transient; "
              f"QuadFaultTolerant survives {ft_through} of those {len(passing)}. From the slowest steady spin of "
              f"the first fault, {len(still)} stay within the band; QuadFaultTolerant survives {ft_still} of those "
              f"and {sum(ft[c['id']]['outcome'] == 'survived' for c in feasible if c not in still)} of the other "
              f"{len(feasible) - len(still)}.",
              "", "## Per kind (QuadFaultTolerant)", "",
              "| kind | feasible: survived | feasible through the transient: survived "
              "| infeasible: landed or survived |", "| --- | --- | --- | --- |"]
    for kind in KINDS:
        f = [c for c in feasible if c["kind"] == kind]
        ft_ = [c for c in passing if c["kind"] == kind]
        i = [c for c in infeasible if c["kind"] == kind]
        fs = sum(ft[c["id"]]["outcome"] == "survived" for c in f)
        ts = sum(ft[c["id"]]["outcome"] == "survived" for c in ft_)
        il = sum(ft[c["id"]]["outcome"] in ("landed", "survived") for c in i)
        lines.append(f"| {kind} | {fs}/{len(f)} | {ts}/{len(ft_)} | {il}/{len(i)} |")
    lines += ["", "## Every case", "",
              "Outcome per controller: S survived, L landed, - lost, X crashed. Oracle: the mode of the steady "
              "state (four, three or two opposite rotors) and its margin (the smallest rotor headroom over "
              "`max_rotor_thrust`; negative: the share of `max_rotor_thrust` a rotor lacks in the best steady "
              "state). Transient: for a feasible case, the transient bound's altitude loss after the second "
              "fault and the spin it starts from (the most favourable steady spin of the first fault within "
              "reach, or *any* spin within reach when there is none), ✓ within the 1 m band; then the same "
              "from the first fault's steady spin nearest 0.", "",
              "| case | faults | wind m/s | oracle | transient | " + " | ".join(CONTROLLERS) + " |",
              "|" + " --- |" * (5 + len(CONTROLLERS))]
    for c in todo:
        v = verdicts[c["id"]]
        mode = MODES.get(v["mode"], v["mode"])
        if v["margin"] is None:
            oracle = "infeasible: no steady state even without rotor limits"
        elif v["feasible"]:
            oracle = f"feasible, {mode}, margin {v['margin']:.2f}"
        else:
            oracle = (f"infeasible, margin {v['margin']:.2f} (best: {mode}); slowest steady sink "
                      f"{v['descent']['slowest_sink_m_s']:.1f} m/s")
        t = trans[c["id"]]
        if not v["feasible"] or t is None:
            transient = "-"
        else:
            slow = t["slowest_start"]
            lo, hi = t["spin_range_before_rad_s"]
            start = (f"{t['spin_before_rad_s']:+.1f} rad/s" if t["start"] == "Steady"
                     else f"any of [{lo:+.1f}, {hi:+.1f}] rad/s")
            transient = (f"{'✓' if t['within_band'] else '✗'} {t['loss_m']:.2f} m from {start}; "
                         f"{slow['loss_m']:.2f} m from {slow['spin_before_rad_s']:+.1f}")
        marks = " | ".join(MARK[results[n][c["id"]]["outcome"]] for n in CONTROLLERS)
        lines.append(f"| {c['id']} | {describe(c)} | {c['wind']:.1f} | {oracle} | {transient} | {marks} |")
    gyro = gyro_cases(args.sample)
    gres = {name: fly(gyro, f"{name}.fmu") for name in CONTROLLERS}
    lines += ["", "## Gyro failures, alone or with a partial rotor loss", "",
              " ".join(gyro_cases.__doc__.split(": {")[0].split()) + ".", "",
              f"{len(gyro)} cases, from the same sample's seed; every one leaves a steady state on four rotors. "
              "Survived is the outcome. Survived cases per base trajectory:", "",
              "| controller | " + " | ".join(GYRO_BASES) + " | all |", "|" + " --- |" * (len(GYRO_BASES) + 2)]
    for name in CONTROLLERS:
        m = gres[name]
        cells = []
        for base in (*GYRO_BASES, None):
            sel = [c for c in gyro if base is None or c["base"] == base]
            cells.append(f"{sum(m[c['id']]['outcome'] == 'survived' for c in sel)}/{len(sel)}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "| case | base | faults | " + " | ".join(CONTROLLERS) + " |", "|" + " --- |" * (3 + len(CONTROLLERS))]
    for c in gyro:
        marks = " | ".join(MARK[gres[n][c["id"]]["outcome"]] for n in CONTROLLERS)
        lines.append(f"| {c['id']} | {c['base']} | {c['what']} | {marks} |")
    args.docs.mkdir(parents=True, exist_ok=True)
    # The DEV sample's table beside it, never in place of the reported one.
    out = args.docs / ("double_faults.md" if args.sample == "test" else f"double_faults_{args.sample}.md")
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:20]))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
