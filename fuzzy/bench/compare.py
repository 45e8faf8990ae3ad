#!/usr/bin/env python3
"""Times scikit-fuzzy (and pyfuzzylite, if importable) on the 2-input 5x5
25-rule gain scheduler (fuzzy/tests/data/gain_scheduler.fis) and prints the
ratio against the Rust engine's `cargo bench -p fuzzy` numbers.

    python fuzzy/bench/compare.py            # runs cargo bench itself
    python fuzzy/bench/compare.py --rust-ns 520 --rust-exact-ns 530

Numbers, not a test: nothing here asserts a timing.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import skfuzzy as fz
from skfuzzy import control as ctrl

REPO = Path(__file__).resolve().parents[2]
FIS = REPO / "fuzzy" / "tests" / "data" / "gain_scheduler.fis"


def read_fis(path: Path):
    """Minimal reader for the trimf/trapmf gain scheduler."""
    inputs, outputs, rules, section, cur = [], [], [], None, None
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if not line or line[0] in "%#":
            continue
        if line.startswith("["):
            section = line[1:-1]
            if section.startswith(("Input", "Output")):
                cur = {"mfs": []}
                (inputs if section.startswith("Input") else outputs).append(cur)
            continue
        if section == "Rules":
            m = re.fullmatch(r"([-\d\s]+),([-\d\s]+)\(([^)]*)\)\s*:\s*(\d)", line)
            rules.append(([int(v) for v in m[1].split()], [int(v) for v in m[2].split()]))
            continue
        key, val = (s.strip() for s in line.split("=", 1))
        if cur is None:
            continue
        if key == "Name":
            cur["name"] = val.strip("'")
        elif key == "Range":
            cur["range"] = [float(v) for v in val.strip("[]").split()]
        elif key.startswith("MF"):
            m = re.fullmatch(r"'([^']*)'\s*:\s*'(\w+)'\s*,\s*\[([^\]]*)\]", val)
            cur["mfs"].append((m[1], m[2], [float(v) for v in m[3].split()]))
    return inputs, outputs, rules


def mf(kind, universe, p):
    return fz.trimf(universe, p) if kind == "trimf" else fz.trapmf(universe, p)


def time_per_call(fn, points, min_time=1.0):
    n, t0 = 0, time.perf_counter()
    while True:
        for x in points:
            fn(x)
        n += len(points)
        dt = time.perf_counter() - t0
        if dt >= min_time:
            return dt / n


def skfuzzy_controlsystem(inputs, outputs, rules):
    ants, cons = [], []
    for v in inputs:
        a = ctrl.Antecedent(np.linspace(*v["range"], 101), v["name"])
        for name, kind, p in v["mfs"]:
            a[name] = mf(kind, a.universe, p)
        ants.append(a)
    for v in outputs:
        c = ctrl.Consequent(np.linspace(*v["range"], 101), v["name"], defuzzify_method="centroid")
        for name, kind, p in v["mfs"]:
            c[name] = mf(kind, c.universe, p)
        cons.append(c)
    crules = []
    for ante, cq in rules:
        term = None
        for j, k in enumerate(ante):
            t = ants[j][inputs[j]["mfs"][k - 1][0]]
            term = t if term is None else term & t
        crules.append(ctrl.Rule(term, cons[0][outputs[0]["mfs"][cq[0] - 1][0]]))
    # cache=False: the default cache would return stored results for repeated inputs.
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(crules), cache=False)

    def run(x):
        for j, v in enumerate(inputs):
            sim.input[v["name"]] = x[j]
        sim.compute()
        return sim.output[outputs[0]["name"]]

    return run


def skfuzzy_manual(inputs, outputs, rules):
    """The documented 'manual' scikit-fuzzy pipeline: interp_membership,
    fmin/fmax, defuzz (centroid) on 101 samples."""
    uy = np.linspace(*outputs[0]["range"], 101)
    out_mfs = [mf(k, uy, p) for _, k, p in outputs[0]["mfs"]]
    in_u = [np.linspace(*v["range"], 101) for v in inputs]
    in_mfs = [[mf(k, u, p) for _, k, p in v["mfs"]] for v, u in zip(inputs, in_u)]

    def run(x):
        mus = [[fz.interp_membership(u, m, x[j]) for m in ms] for j, (u, ms) in enumerate(zip(in_u, in_mfs))]
        agg = np.zeros_like(uy)
        for ante, cq in rules:
            w = min(mus[j][k - 1] for j, k in enumerate(ante))
            agg = np.fmax(agg, np.fmin(w, out_mfs[cq[0] - 1]))
        return fz.defuzz(uy, agg, "centroid") if agg.sum() > 0 else 0.5

    return run


def rust_numbers():
    p = subprocess.run(["cargo", "bench", "-p", "fuzzy"], cwd=REPO, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"cargo bench failed:\n{p.stderr}")
    res = {}
    for m in re.finditer(r"^bench (\S+) (\w+) ([\d.]+) ns/eval$", p.stdout, re.M):
        res[(m[1], m[2])] = float(m[3])
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rust-ns", type=float, help="Rust MATLAB-mode ns/eval (skip cargo bench)")
    ap.add_argument("--rust-exact-ns", type=float, help="Rust exact-mode ns/eval")
    args = ap.parse_args()
    if args.rust_ns is None:
        r = rust_numbers()
        rust_matlab = r[("gain_scheduler.fis", "matlab")]
        rust_exact = r[("gain_scheduler.fis", "exact")]
    else:
        rust_matlab = args.rust_ns
        rust_exact = args.rust_exact_ns or args.rust_ns

    inputs, outputs, rules = read_fis(FIS)
    rng = np.random.default_rng(0)
    points = rng.uniform(0.0, 1.0, size=(50, 2))
    rows = [("Rust fuzzy, exact mode", rust_exact * 1e-9), ("Rust fuzzy, MATLAB mode (101 pts)", rust_matlab * 1e-9)]
    cs = skfuzzy_controlsystem(inputs, outputs, rules)
    man = skfuzzy_manual(inputs, outputs, rules)
    # Same system as a sanity check (both interpolate on 101-point universes,
    # differently, so they agree only to about 1e-5).
    for x in points[:5]:
        assert abs(cs(x) - man(x)) < 1e-3, (cs(x), man(x))
    rows.append(("scikit-fuzzy ControlSystem", time_per_call(cs, points)))
    rows.append(("scikit-fuzzy manual pipeline", time_per_call(man, points)))
    fl = pyfuzzylite_runner(inputs, outputs, rules)
    if fl is not None:
        rows.append(("pyfuzzylite " + fl[0], time_per_call(fl[1], points)))
    else:
        print("(pyfuzzylite not installed; note pyfuzzylite 8.0.6 requires numpy<2, so use a separate venv for it)")
    print(f"{'engine':40s} {'time/eval':>12s} {'x Rust MATLAB':>14s} {'x Rust exact':>13s}")
    for name, t in rows:
        print(f"{name:40s} {t * 1e6:10.3f} us {t / (rust_matlab * 1e-9):14.1f} {t / (rust_exact * 1e-9):13.1f}")


def pyfuzzylite_runner(inputs, outputs, rules):
    """pyfuzzylite with the same system (min/max/min/max, centroid, resolution 101)."""
    try:
        import fuzzylite as fl
    except ImportError:
        return None
    eng = fl.Engine(name="gain_scheduler")
    ivars = []
    for v in inputs:
        iv = fl.InputVariable(name=v["name"], minimum=v["range"][0], maximum=v["range"][1])
        for name, kind, p in v["mfs"]:
            iv.terms.append(fl.Triangle(name, *p) if kind == "trimf" else fl.Trapezoid(name, *p))
        ivars.append(iv)
    ov = outputs[0]
    out = fl.OutputVariable(
        name=ov["name"],
        minimum=ov["range"][0],
        maximum=ov["range"][1],
        aggregation=fl.Maximum(),
        defuzzifier=fl.Centroid(101),
        default_value=0.5,
    )
    for name, kind, p in ov["mfs"]:
        out.terms.append(fl.Triangle(name, *p) if kind == "trimf" else fl.Trapezoid(name, *p))
    eng.input_variables = ivars
    eng.output_variables = [out]
    rb = fl.RuleBlock(conjunction=fl.Minimum(), disjunction=fl.Maximum(), implication=fl.Minimum(), activation=fl.General())
    for ante, cq in rules:
        cond = " and ".join(f"{inputs[j]['name']} is {inputs[j]['mfs'][k - 1][0]}" for j, k in enumerate(ante))
        rb.rules.append(fl.Rule.create(f"if {cond} then {ov['name']} is {ov['mfs'][cq[0] - 1][0]}", eng))
    eng.rule_blocks = [rb]

    def run(x):
        for iv, xv in zip(ivars, x):
            iv.value = float(xv)
        eng.process()
        return out.value

    return (fl.__version__ if hasattr(fl, "__version__") else "", run)


if __name__ == "__main__":
    main()
