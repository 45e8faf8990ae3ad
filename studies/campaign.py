"""Fault campaign: a grid or a random sample of fault cases over controller FMUs, each case an
independent co-simulation run by the native runner (`quadsim batch`), on a local pool of runner
processes or on a Dask cluster.

    cargo run --release -p packaging && cargo build --release -p quadsim
    .venv/bin/python studies/campaign.py --controllers QuadPID.fmu QuadFuzzyPID.fmu QuadFaultTolerant.fmu
    .venv/bin/python studies/campaign.py --sample 200 --seed 1 --workers 2
    .venv/bin/python studies/campaign.py --scheduler tcp://10.0.0.5:8786      # an existing Dask cluster
    .venv/bin/python studies/campaign.py --local-cluster 2                    # a Dask LocalCluster

Factors (grid: every combination of the lists in --grid FILE.json or the defaults below; sample:
--sample N cases drawn with --seed): fault rotor (1..4), fault time (s), rotor effectiveness after
the fault (0 = complete loss), gyro fault (none, or a bias/drift on every axis from the fault
time), wind (m/s along x, from t = 0), plant mismatch (`mismatch`: a plant parameter off while
the controllers keep their defaults, written name*factor or name[k]*factor, e.g. inertia*0.7,
inertia[3]*0.7, rotor_inertia*2; default none), noise seed (the plant's sensor noise is on with
the standard deviations of --noise when a case has a seed > 0). Every case hovers at 10 m and
runs until `after` seconds past the fault.

--space combined draws the combined-fault sample instead (quadfmu.campaign.COMBINED): a complete
loss in a third of the cases, else an effectiveness uniform in [0, 1]; fault time uniform in
[2, 6] s; gyro none, bias (each axis uniform in +-0.3 rad/s) or drift (+-0.03 rad/s^2) from the
fault; wind up to 5 m/s from any horizontal direction; sensor noise always on; with --mismatch
M ..., each case also draws one plant mismatch.

Writes into --out (default studies/out/campaign/):
  results.jsonl   one line per finished case as it arrives (the campaign resumes from it: cases
                  already there are not run again);
  results.csv     every case in case order, its factors and metrics (the same bytes whichever
                  engine and however many workers ran it: the runs are deterministic);
  survival.png    survival rate per controller over fault rotor x effectiveness, and the mean
                  position error of the survivors;
and prints a summary table per controller. A case's survival is quadsim's outcome (README,
"Outcome"): no crash, the altitude never more than 1 m below the reference after the fault, and the
position error below 1 m at the end (--after seconds after the fault).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from quadfmu.campaign import CampaignError, combined_cases, grid_cases, run_campaign, sample_cases

ROOT = Path(__file__).resolve().parents[1]


# --------------------------------------------------------------------------------------------
# Summary
# --------------------------------------------------------------------------------------------

def summary_table(rows: list[dict]) -> str:
    by: dict[str, list[dict]] = {}
    for r in rows:
        by.setdefault(r["controller"], []).append(r)
    lines = ["| controller | cases | survived | survival rate | mean max error of survivors (m) |",
             "| --- | --- | --- | --- | --- |"]
    for c, rs in by.items():
        s = [r for r in rs if r["survived"]]
        err = sum(r["max_position_error_m"] for r in s) / len(s) if s else float("nan")
        lines.append(f"| {c} | {len(rs)} | {len(s)} | {len(s) / len(rs):.0%} | {err:.3f} |")
    return "\n".join(lines)


def plot(rows: list[dict], path: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    rotors = sorted({r["rotor"] for r in rows})
    effs = sorted({r["effectiveness"] for r in rows}, reverse=True)
    fig, axes = plt.subplots(2, len(controllers), figsize=(3.2 * len(controllers) + 1, 6.5), squeeze=False)
    for j, c in enumerate(controllers):
        surv = np.full((len(effs), len(rotors)), np.nan)
        err = np.full_like(surv, np.nan)
        for a, e in enumerate(effs):
            for b, rot in enumerate(rotors):
                rs = [r for r in rows if r["controller"] == c and r["rotor"] == rot and r["effectiveness"] == e]
                if rs:
                    surv[a, b] = np.mean([r["survived"] for r in rs])
                    ok = [r["max_position_error_m"] for r in rs if r["survived"]]
                    err[a, b] = np.mean(ok) if ok else np.nan
        for i, (data, cmap, label) in enumerate([(surv, "RdYlGn", "survival rate"),
                                                 (err, "viridis_r", "max position error of survivors (m)")]):
            ax = axes[i, j]
            im = ax.imshow(data, cmap=cmap, vmin=0 if i == 0 else None, vmax=1 if i == 0 else None, aspect="auto")
            ax.set_xticks(range(len(rotors)), [str(r) for r in rotors])
            ax.set_yticks(range(len(effs)), [f"{e:g}" for e in effs])
            ax.set_xlabel("failed rotor")
            if j == 0:
                ax.set_ylabel("effectiveness after the fault")
            ax.set_title(f"{c}\n{label}" if i == 0 else label, fontsize=8)
            for a in range(data.shape[0]):
                for b in range(data.shape[1]):
                    if not np.isnan(data[a, b]):
                        ax.text(b, a, f"{data[a, b]:.2g}", ha="center", va="center", fontsize=7)
            fig.colorbar(im, ax=ax, fraction=0.046)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controllers", nargs="+", default=["QuadPID.fmu", "QuadFuzzyPID.fmu", "QuadFaultTolerant.fmu"],
                    metavar="FMU", help="controller FMUs (file names in dist/ or paths)")
    ap.add_argument("--grid", help="JSON file: factor -> list of values (missing factors take the defaults)")
    ap.add_argument("--sample", type=int, help="draw this many random cases instead of the grid")
    ap.add_argument("--seed", type=int, default=0, help="seed of the random sample")
    ap.add_argument("--space", choices=["default", "combined"], default="default",
                    help="what --sample draws from (combined: the combined-fault space, see above)")
    ap.add_argument("--mismatch", nargs="+", metavar="M", help="plant mismatches --space combined draws from")
    ap.add_argument("--markdown", type=Path, metavar="FILE",
                    help="also write the summary table (and what was run) into FILE")
    ap.add_argument("--after", type=float, default=6.0, help="seconds simulated after the fault")
    ap.add_argument("--step", type=float, default=0.005, help="communication step, s")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local pool size")
    ap.add_argument("--batch-size", type=int, default=4, help="cases per quadsim process / Dask task")
    ap.add_argument("--scheduler", help="Dask scheduler address: run on that cluster")
    ap.add_argument("--local-cluster", type=int, metavar="N", help="run on a Dask LocalCluster of N workers")
    ap.add_argument("--out", default=str(ROOT / "studies" / "out" / "campaign"))
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    try:
        if args.space == "combined" and not args.sample:
            raise CampaignError("--space combined needs --sample N")
        if args.sample and args.space == "combined":
            cases = combined_cases(args.controllers, args.sample, args.seed, args.mismatch)
        elif args.sample:
            cases = sample_cases(args.controllers, args.sample, args.seed)
        else:
            grid = json.loads(Path(args.grid).read_text()) if args.grid else {}
            cases = grid_cases(args.controllers, grid)
        res = run_campaign(cases, Path(args.out), workers=args.workers, scheduler=args.scheduler,
                           local_cluster=args.local_cluster, batch_size=args.batch_size, after=args.after,
                           step=args.step, quiet=args.quiet)
    except CampaignError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    plot(res["rows"], Path(args.out) / "survival.png")
    print(summary_table(res["rows"]))
    if args.markdown:
        what = (f"{args.sample} cases of the combined-fault space (seed {args.seed}"
                + (f"; mismatches {', '.join(args.mismatch)}" if args.mismatch else "") + ")"
                if args.space == "combined" else
                f"{args.sample} random cases (seed {args.seed})" if args.sample else
                f"the grid {args.grid or '(defaults)'}")
        args.markdown.parent.mkdir(parents=True, exist_ok=True)
        args.markdown.write_text(
            f"<!-- generated by studies/campaign.py: do not edit -->\n\n"
            f"`studies/campaign.py {' '.join(argv if argv is not None else sys.argv[1:])}`: {what}, "
            f"{args.step * 1000:g} ms steps, {args.after:g} s after the fault; survived = "
            + "no crash, the altitude never 1 m below the reference after the fault, and the position error "
            f"below 1 m {args.after:g} s after it (quadsim's outcome)" + ".\n\n" + summary_table(res["rows"]) + "\n")
    rate = res["ran"] / res["wall_s"] if res["wall_s"] > 0 else float("nan")
    print(f"\n{res['cases']} cases ({res['ran']} run now, the rest from {args.out}/results.jsonl) on {res['engine']}: "
          f"{res['wall_s']:.1f} s, {rate:.1f} cases/s; wrote {args.out}/results.csv and survival.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
