"""Every generated table in docs/studies/ equals what its study writes now (studies/reproduce.py
lists them): regenerated into a temporary folder and compared byte for byte, so the docs'
numbers cannot drift from the FMUs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TABLES = [
    ("studies/gyro_fault_study.py", ["--no-plots", "--docs"], "paper001_gyro_faults.md"),
    ("studies/paper000.py", ["--out"], "paper000.md"),
    ("studies/mamdani_scenarios.py", ["--no-plots", "--docs"], "paper002.md"),
    ("studies/rotor_loss_campaign.py", ["--docs"], "rotor_loss_campaign.md"),
    ("studies/fault_campaigns.py", ["--docs"], "fault_campaigns.md"),
    ("studies/aero_study.py", ["--docs"], "aero.md"),
    ("studies/double_faults.py", ["--docs"], "double_faults.md"),
]


@pytest.mark.parametrize("script,args,table", TABLES, ids=[t[2] for t in TABLES])
def test_the_committed_table_is_what_the_study_writes(tmp_path, script, args, table):
    p = subprocess.run([sys.executable, str(ROOT / script), *args, str(tmp_path)], cwd=ROOT, capture_output=True,
                       text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    fresh = (tmp_path / table).read_text()
    committed = (ROOT / "docs" / "studies" / table).read_text()
    assert fresh == committed, f"docs/studies/{table} is stale: run `.venv/bin/python studies/reproduce.py`"


def test_the_readme_shows_the_table_the_demo_prints(tmp_path):
    """The README's first table is `scripts/demo.sh`'s, as demo/demo.py writes it now."""
    p = subprocess.run([sys.executable, str(ROOT / "demo" / "demo.py"), "--table-only", "--out", str(tmp_path)],
                       cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    table = (tmp_path / "table.md").read_text()
    assert table in (ROOT / "README.md").read_text(), (
        "README.md's demo table is stale: paste dist/demo/table.md (written by scripts/demo.sh):\n" + table)


def test_the_readme_shows_the_combined_fault_campaign_as_generated():
    """The README's campaign table is the combined-fault table of docs/studies/fault_campaigns.md
    (itself checked against a fresh run above)."""
    text = (ROOT / "docs" / "studies" / "fault_campaigns.md").read_text()
    lines = text.split("## Combined faults\n", 1)[1].splitlines()
    first = next(k for k, line in enumerate(lines) if line.startswith("|"))
    end = next((k for k in range(first, len(lines)) if not lines[k].startswith("|")), len(lines))
    table = "\n".join(lines[first:end])
    assert table.count("\n") >= 3, table
    assert table in (ROOT / "README.md").read_text(), f"README.md's campaign table is stale; paste:\n{table}"
