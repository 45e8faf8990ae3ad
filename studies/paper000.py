#!/usr/bin/env python3
"""Paper 000 (fuzzy gain-scheduled PID) on the full plant: every comparison its claims rest on, with
the controls a reviewer asks for. Writes docs/studies/paper000.md:

* a 1 m altitude step from hover at 10 m, and the complete loss of rotor 1 at 12 s (the paper's
  headline: altitude overshoot 20 % fuzzy PID vs 30 % PID), for QuadPID and QuadFuzzyPID under both
  gain presets (1 tuned, 2 paper 000's Table 1 gains inside this project's cascade);
* the fixed-gain control: QuadPID at every gain the fuzzy PID schedules in hover -- its scheduled
  altitude Kp/Ki/Kd and roll/pitch Kp/Ki/Kd (`tilt_kd` on the measured rate), read from QuadFuzzyPID's
  outputs after 10 s of hover -- so the difference left is the scheduling itself;
* the effectiveness sweep (rotor 1 at 1.0 ... 0.0 from 12 s) of all of them, the control included;
* the universe-scale sweep: QuadFuzzyPID with every `*_error_scale` and `*_rate_scale` multiplied by
  0.25 ... 4 (the universes decide which rules fire; in hover every choice gives rule (Z, Z), so the
  control is the same for all), on the step and at 50 % and 25 % effectiveness;
* the yaw-coupling ablation of the complete loss: the plant's `yaw_moment_coefficient = 0` (the
  paper's decoupled model, no reaction torque), and a larger thrust margin (`max_rotor_thrust`
  15 N, plant and controllers).

Metrics: the step's overshoot (%) and 2 % settling time; after the loss the largest altitude
deviation (m, and in % of the 10 m hover height -- the reading of the paper's "overshoot" used
here), crash time, the time the altitude is back within 5 cm, and the run's outcome as quadsim
scores it (survived / landed / lost / crashed: the one definition, README "Outcome").

Every run is a scenario (hover at 10 m, the step or the hold, the rotor fault as the plant's
fault_rotor/fault_time/fault_effectiveness start values, the variant's controller parameters),
flown by the native runner (quadfmu.scenario.fly: ``quadsim run``) and written to
studies/out/paper000/<run>.json so that ``target/release/quadsim run FILE`` reruns it. Only the
fixed-gain control's gains come from the Python master (QuadFuzzyPID's scheduled gains are
controller outputs, which the runner does not record).

    cargo run --release -p packaging
    cargo build --release -p quadsim
    .venv/bin/python studies/paper000.py   # writes docs/studies/paper000.md (about 20 s)
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from quadfmu import controls
from quadfmu import master as cosim
from quadfmu import scenario

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "studies"
H = 0.005
HOVER = 10.0
FAULT_TIME = 12.0
# The sweep: rotor 1 effectiveness from 1.0 to 0.0 (and the campaign's 0.25), each flown this long
# after the fault.
SWEEP = sorted({round(1.0 - 0.1 * k, 1) for k in range(11)} | {0.25}, reverse=True)
SWEEP_AFTER = 10.0
UNIVERSE_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)


def model(name: str, cache: dict) -> cosim.Model:
    if name not in cache:
        cache[name] = cosim.Model(cosim.fmu_path(name))
    return cache[name]


def scheduled_hover_gains(cache: dict, preset: int) -> tuple[dict, dict]:
    """QuadFuzzyPID's scheduled gains after 10 s of hover, as QuadPID parameters (the control)."""
    return controls.fuzzy_pid_hover_gains(model("QuadrotorPlant.fmu", cache), model("QuadFuzzyPID.fmu", cache),
                                          preset, step=H, hover=HOVER)


# The two references: hold the hover, or the 1 m altitude step at 1 s.
HOLD = {"kind": "hold", "position": [0.0, 0.0, HOVER]}
STEP = {"kind": "steps", "steps": [{"time": 0.0, "position": [0.0, 0.0, HOVER]},
                                   {"time": 1.0, "position": [0.0, 0.0, HOVER + 1.0]}]}
RUNS = ROOT / "studies" / "out" / "paper000"


def fly(controller, params, plant_params, reference, t_end, name):
    """One run as a scenario (the hover at 10 m, ``reference``; the rotor fault as the plant's
    fault_* start values), flown by the native runner up to the crash, if any; the scenario is
    written to studies/out/paper000/<name>.json, to rerun it with ``quadsim run``."""
    s = {"name": name, "description": f"studies/paper000.py: {name}", "paper": "000",
         "controller": controller, "duration": t_end, "step": H, "initial_position": [0.0, 0.0, HOVER],
         "reference": reference, "plant_parameters": dict(plant_params), "controller_parameters": dict(params)}
    RUNS.mkdir(parents=True, exist_ok=True)
    (RUNS / f"{name}.json").write_text(json.dumps(s, indent=2) + "\n")
    return next(iter(scenario.fly(s).values())).until_crash()


def slug(text: str) -> str:
    return "".join(c if c.isalnum() or c in ".-" else "_" for c in text)


def step_response(res) -> dict:
    """The 1 m step at 1 s: quadfmu.scenario's step response (2 % band) of the altitude."""
    return scenario.step_response(res.t, res["position"][:, 2], 1.0, HOVER, HOVER + 1.0, band=0.02)


def overshoot(res) -> float:
    """The 1 m step's overshoot, % of the step."""
    return step_response(res)["overshoot_pct"]


def step_metrics(res) -> str:
    m = step_response(res)
    if math.isinf(m["settle_s"]):
        return f"{m['overshoot_pct']:.1f} % | not within {res.t[-1] - 1.0:.0f} s"
    return f"{m['overshoot_pct']:.1f} % | {m['settle_s']:.2f} s"


def loss_result(res, fault_time=FAULT_TIME) -> dict:
    """Crash time (or None), largest altitude deviation after the fault, back within 5 cm after
    (None while outside at the end), and the run's outcome as quadsim scores it (the one
    definition: README, "Outcome"), survived when it is "survived"."""
    z, t = res["position"][:, 2], res.t
    crashed = bool(np.any(res["crashed"]))
    after = t >= fault_time
    dev = float(np.abs(z[after] - HOVER).max())
    outside = np.nonzero((np.abs(z - HOVER) > 0.05) & after)[0]
    back = None if crashed or (len(outside) and outside[-1] + 1 >= len(t)) else (
        float(t[outside[-1] + 1] - fault_time) if len(outside) else 0.0)
    outcome = res.metrics["outcome"]
    return {"crash": float(t[-1]) if crashed else None, "dev": dev, "back": back, "outcome": outcome,
            "survived": outcome == "survived"}


def loss_metrics(res) -> str:
    r = loss_result(res)
    if r["crash"] is not None:
        return f"crashed at {r['crash']:.2f} s | {r['dev']:.2f} m | -"
    back = "not within the run" if r["back"] is None else f"{r['back']:.2f} s"
    return f"{r['outcome']} | {r['dev']:.3f} m ({100 * r['dev'] / HOVER:.1f} %) | {back}"


def loss_cell(res) -> str:
    """A sweep cell: the largest altitude deviation, marked when the case is lost."""
    r = loss_result(res)
    if r["crash"] is not None:
        return f"crash at +{r['crash'] - FAULT_TIME:.1f} s"
    return f"{r['dev']:.3f}" + ("" if r["survived"] else f" ({r['outcome']})")


def verdict(got: dict) -> list[str]:
    """The paper's claims beside what was measured above, and whether each holds here."""
    pid, fuz, ctl = "QuadPID", "QuadFuzzyPID", "fixed-gain control"

    def crash(label, pname):
        r = got["loss", label, pname]
        return f"crash at +{r['crash'] - FAULT_TIME:.1f} s" if r["crash"] is not None else f"{r['dev']:.3f} m"

    def dip(label, eff, pname="tuned"):
        r = got["sweep", label, pname, eff]
        return f"crash at +{r['crash'] - FAULT_TIME:.1f} s" if r["crash"] is not None else (
            f"{r['dev']:.3f} m" + ("" if r["survived"] else f" ({r['outcome']})"))

    complete_all_crash = all(got["loss", lab, p]["crash"] is not None for lab in (pid, fuz, ctl)
                             for p in ("tuned", "Table 1"))
    s_pid, s_fuz, s_ctl = (got["step", lab, "Table 1"] for lab in (pid, fuz, ctl))
    ordering = s_fuz < s_pid and s_fuz < s_ctl
    half = [got["sweep", lab, "tuned", 0.5]["dev"] for lab in (pid, fuz, ctl)]
    quarter = [got["sweep", lab, "tuned", 0.25] for lab in (pid, fuz, ctl)]
    ablation_crash = all(r["crash"] is not None for k, r in got.items() if k[0] == "ablation")
    # Does any universe factor change the rotor-loss verdicts (50 %: the scheduling beats the control by
    # more than 5 %; 25 %: another survival than with the default universes)?
    universe = {k: r for k, r in got.items() if k[0] == "universe loss" and k[1] != "control"}
    control = {(k[2], k[3]): r for k, r in got.items() if k[0] == "universe loss" and k[1] == "control"}
    universe_same = all(
        (r["dev"] >= 0.95 * control[k[2], 0.5]["dev"]) if k[3] == 0.5 else
        (r["survived"] == got["universe loss", "1", k[2], 0.25]["survived"]) for k, r in universe.items())
    factors = sorted((float(k[1]), got[k]) for k in got if k[0] == "universe step" and k[2] == "Table 1"
                     and k[1] != "control")
    monotonic = all(a[1] < b[1] for a, b in zip(factors, factors[1:]))
    best_factor = min((k for k in got if k[0] == "universe step" and k[2] == "Table 1" and k[1] != "control"),
                      key=lambda k: got[k])
    rows = [
        ("complete loss at 12 s: altitude overshoot 20 % (fuzzy PID) vs 30 % (PID), PID back after 6.0 s",
         f"{pid} {crash(pid, 'Table 1')}, {fuz} {crash(fuz, 'Table 1')} (Table 1); tuned: {crash(pid, 'tuned')}, "
         f"{crash(fuz, 'tuned')}",
         f"{crash(ctl, 'Table 1')}",
         ("does not hold: every controller crashes on the full plant"
          + ("; with the paper's decoupled model (`yaw_moment_coefficient = 0`) and with 15 N rotors they crash "
             "too (the ablation below), so neither the yaw reaction torque nor the thrust margin explains it; "
             "these runs do not isolate the cause" if ablation_crash else ""))
         if complete_all_crash else "see the table"),
        ("the fuzzy PID overshoots less than the PID (read on a 1 m altitude step, Table 1 gains)",
         f"{s_fuz:.1f} % vs {s_pid:.1f} %", f"{s_ctl:.1f} %",
         f"holds (the ordering, a gap of {s_pid - s_fuz:.0f} points; our levels are higher)" if ordering
         else "does not hold"),
        ("the scheduling, not the gains, is what helps after a partial loss (50 % left, tuned base)",
         f"{fuz} {half[1]:.3f} m vs {pid} {half[0]:.3f} m", f"{half[2]:.3f} m",
         "does not hold at 50 %: the control does as well, the gains explain it"
         if half[2] <= half[1] * 1.05 else "holds"),
        ("... at 25 % left (tuned base)",
         f"{fuz} {dip(fuz, 0.25)} vs {pid} {dip(pid, 0.25)}", dip(ctl, 0.25),
         "holds in part: the higher hover gains bring the control inside the 1 m band, the scheduling "
         "reduces the dip further" if quarter[2]["survived"] and quarter[1]["dev"] < quarter[2]["dev"]
         else "see the sweep"),
        ("(ours) the complete-loss crash comes from yaw coupling",
         "decoupled plant and a 15 N rotor: " + ", ".join(crash_text(r) for k, r in got.items() if k[0] == "ablation"),
         "-", "does not hold: both still crash" if ablation_crash else "holds in part"),
        ("(ours) the universes decide whether the scheduling matters (1 m step, Table 1)",
         f"factor {best_factor[1]}: {got[best_factor]:.1f} %; factor 1: {s_fuz:.1f} %",
         f"{s_ctl:.1f} %", ("the smaller the universe, the smaller the overshoot; " if monotonic else
                            "the overshoot depends on the universe (see the table); ")
         + ("no factor makes the scheduling beat the control at 50 % or changes who survives at 25 %" if universe_same else "a factor changes the rotor-loss "
            "rows: see the universe table")),
    ]
    out = ["", "## Verdict", "", "| paper 000's claim | measured here | fixed-gain control | verdict |",
           "| --- | --- | --- | --- |"]
    out += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return out


def crash_text(r: dict) -> str:
    return f"crash at +{r['crash'] - FAULT_TIME:.1f} s" if r["crash"] is not None else f"{r['dev']:.3f} m"


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DOCS, help="folder of the table (default docs/studies)")
    out = ap.parse_args(argv).out
    cache: dict = {}
    # Measured values the verdict below quotes: (what, controller label, preset name[, effectiveness]).
    got: dict = {}
    lines = ["<!-- generated by studies/paper000.py: do not edit -->",
             "# Paper 000: fuzzy gain-scheduled PID against PID", "",
             f"Hover at {HOVER:g} m, {H * 1000:g} ms communication steps, full nonlinear plant, "
             "paper 002 airframe, rotor 1 faulted at 12 s. Paper 000 reports, for the complete loss of one rotor "
             "at 12 s on its simplified model, altitude overshoot 20 % (fuzzy PID) vs 30 % (PID), the PID back "
             "6.0 s after the fault, and the fault 'barely noticeable' under the fuzzy PID. Every run is a scenario "
             "flown by the native runner (written to studies/out/paper000/, `quadsim run FILE` reruns it); the rotor "
             "fault is the plant's fault_rotor/fault_time/fault_effectiveness. Regenerate with "
             "`.venv/bin/python studies/paper000.py`.", "",
             "Preset 'Table 1' is `gain_preset = 2`: Table 1's gains (altitude Kp 1.5, Ki 1, Kd 1.8; roll/pitch Kp 10, "
             "Ki 0.05, Kd 0) inside this project's cascade, not the paper's controller as printed: the altitude PID "
             "outputs a vertical acceleration (the paper's, thrust), the roll/pitch PI a body-rate reference for an "
             "inner rate loop the paper does not have, and the position and yaw gains and the limits are this "
             "project's. Preset 'tuned' is `gain_preset = 1`, the default.", ""]
    fixed = {}
    for preset, name in ((1, "tuned"), (2, "Table 1")):
        fixed[preset], raw = scheduled_hover_gains(cache, preset)
        lines.append(f"QuadFuzzyPID's scheduled gains in hover, {name}: "
                     + ", ".join(f"{k} {v:.3f}" for k, v in raw.items()) + ".")
    lines += ["", "**The fixed-gain control** is QuadPID at all of those gains: altitude Kp/Ki/Kd, roll/pitch "
              "`tilt_kp`, `tilt_ki` and `tilt_kd` (the fuzzy PID's Kd on the measured roll/pitch rate). It has "
              "everything the fuzzy PID has in hover except the scheduling.", "",
              "## Altitude step and complete loss", "",
              "| controller | preset | 1 m step: overshoot | 2 % settling | rotor 1 lost at 12 s | largest altitude "
              "deviation | back within 5 cm after |", "| --- | --- | --- | --- | --- | --- | --- |"]
    loss = {"fault_rotor": 1, "fault_time": FAULT_TIME, "fault_effectiveness": 0.0}
    variants = []
    for preset, pname in ((1, "tuned"), (2, "Table 1")):
        variants += [("QuadPID", "QuadPID.fmu", {"gain_preset": preset}, pname),
                     ("QuadFuzzyPID", "QuadFuzzyPID.fmu", {"gain_preset": preset}, pname),
                     ("fixed-gain control", "QuadPID.fmu", fixed[preset], pname)]
    for label, file, params, pname in variants:
        step_run = fly(file, params, {}, STEP, 10.0, slug(f"step {label} {pname}"))
        loss_run = fly(file, params, loss, HOLD, 20.0, slug(f"loss {label} {pname}"))
        got["step", label, pname] = overshoot(step_run)
        got["loss", label, pname] = loss_result(loss_run)
        s, lo = step_metrics(step_run), loss_metrics(loss_run)
        lines.append(f"| {label} | {pname} | {s} | {lo} |")
        print(lines[-1], flush=True)

    lines += ["", "## Effectiveness sweep", "",
              f"Rotor 1 left with the effectiveness in the first column from 12 s, {SWEEP_AFTER:g} s flown after "
              "it. Each cell: the largest altitude deviation after the fault (m); '(lost)' marks a case that "
              "does not crash but is not survived by the one outcome (README, \"Outcome\": more than 1 m "
              "below the reference after the fault, or 1 m or more off at the end).", "",
              "| effectiveness | " + " | ".join(f"{lab} ({p})" for lab, _, _, p in variants) + " |",
              "|" + " --- |" * (len(variants) + 1)]
    for eff in SWEEP:
        cells = []
        for label, file, params, pname in variants:
            res = fly(file, params, {**loss, "fault_effectiveness": eff}, HOLD, FAULT_TIME + SWEEP_AFTER,
                      slug(f"sweep {eff:g} {label} {pname}"))
            got["sweep", label, pname, eff] = loss_result(res)
            cells.append(loss_cell(res))
        lines.append(f"| {eff:g} | " + " | ".join(cells) + " |")
        print(lines[-1], flush=True)

    lines += ["", "## Universe-scale sweep", "",
              "QuadFuzzyPID with every `*_error_scale` and `*_rate_scale` (altitude 1 m and 2 m/s, roll/pitch "
              "0.2 rad and 2 rad/s by default) multiplied by the factor in the first column. A small universe "
              "saturates the inputs at B sooner (larger increments on small errors); a large one keeps them near "
              "Z. The fixed-gain control does not depend on the factor (in hover every choice fires rule (Z, Z)); "
              "its row is repeated from above.", "",
              "| factor | preset | 1 m step: overshoot | 2 % settling | 50 %: largest altitude deviation | "
              "25 %: largest altitude deviation |", "| --- | --- | --- | --- | --- | --- |"]
    scales = {"altitude_error_scale": 1.0, "altitude_rate_scale": 2.0, "roll_error_scale": 0.2,
              "roll_rate_scale": 2.0, "pitch_error_scale": 0.2, "pitch_rate_scale": 2.0}
    for preset, pname in ((1, "tuned"), (2, "Table 1")):
        rows = [(f"{k:g}", "QuadFuzzyPID.fmu", {"gain_preset": preset, **{n: k * v for n, v in scales.items()}})
                for k in UNIVERSE_FACTORS] + [("control", "QuadPID.fmu", fixed[preset])]
        for label, file, params in rows:
            step_run = fly(file, params, {}, STEP, 10.0, slug(f"universe step {label} {pname}"))
            got["universe step", label, pname] = overshoot(step_run)
            s = step_metrics(step_run)
            cells = []
            for e in (0.5, 0.25):
                res = fly(file, params, {**loss, "fault_effectiveness": e}, HOLD, FAULT_TIME + SWEEP_AFTER,
                          slug(f"universe loss {e:g} {label} {pname}"))
                got["universe loss", label, pname, e] = loss_result(res)
                cells.append(loss_cell(res))
            half, quarter = cells
            lines.append(f"| {label} | {pname} | {s} | {half} | {quarter} |")
            print(lines[-1], flush=True)

    lines += ["", "## Yaw-coupling ablation", "",
              "The complete loss (tuned preset) with the paper's decoupled model (`yaw_moment_coefficient = 0` in "
              "the plant: a lost rotor takes no reaction torque with it) and with a larger thrust margin "
              "(`max_rotor_thrust` 15 N in plant and controller, thrust-to-weight 3.4).", "",
              "| controller | plant | rotor 1 lost at 12 s | largest altitude deviation | back within 5 cm after |",
              "| --- | --- | --- | --- | --- |"]
    for label, plant_params, ctrl_extra in (("yaw_moment_coefficient 0", {"yaw_moment_coefficient": 0.0}, {}),
                                            ("max_rotor_thrust 15 N", {"max_rotor_thrust": 15.0},
                                             {"max_rotor_thrust": 15.0})):
        for name, file in (("QuadPID", "QuadPID.fmu"), ("QuadFuzzyPID", "QuadFuzzyPID.fmu")):
            res = fly(file, {"gain_preset": 1, **ctrl_extra}, {**loss, **plant_params}, HOLD, 20.0,
                      slug(f"ablation {name} {label}"))
            got["ablation", name, label] = loss_result(res)
            lo = loss_metrics(res)
            lines.append(f"| {name} | {label} | {lo} |")
            print(lines[-1], flush=True)
    for m in cache.values():
        m.cleanup()
    lines += verdict(got)
    out.mkdir(parents=True, exist_ok=True)
    (out / "paper000.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'paper000.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
