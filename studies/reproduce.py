#!/usr/bin/env python3
"""Regenerates every generated table of docs/studies/ (each study writes its own file):

    cargo run --release -p packaging
    .venv/bin/python studies/reproduce.py

tests/python/test_studies_docs.py regenerates them into a temporary folder and fails on any
difference from the committed files, so a number in the docs cannot drift from what the FMUs do.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# (script, its arguments): each writes docs/studies/<table>.md (or --docs/--out DIR).
STUDIES = [
    ("studies/gyro_fault_study.py", ["--no-plots"]),
    ("studies/paper000.py", []),
    ("studies/mamdani_scenarios.py", ["--no-plots"]),
    ("studies/rotor_loss_campaign.py", []),
    ("studies/fault_campaigns.py", []),
    ("studies/aero_study.py", []),
    ("studies/double_faults.py", []),
]


def main() -> int:
    for script, args in STUDIES:
        print(f"== {script}", flush=True)
        p = subprocess.run([sys.executable, str(ROOT / script), *args], cwd=ROOT)
        if p.returncode != 0:
            print(f"reproduce: {script} failed ({p.returncode})", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
