"""Every code block of the README runs as a new user pastes it, from the repository root: each
```python block in its own interpreter (the venv's, where the README's commands put fmpy and
libcosimpy), each ```sh block line by line in bash. The two commands of the first block are the
suite itself and the demo, which CI runs anyway, so that block only has its scripts checked for
existence. A block that fails shows its output."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
# The first block: `scripts/demo.sh` and `scripts/test.sh` (this suite), run by CI as they stand.
SELF = ("scripts/test.sh", "scripts/demo.sh")


def blocks(lang: str) -> list[tuple[int, str]]:
    text = README.read_text()
    out = []
    for m in re.finditer(r"^```" + lang + r"\n(.*?)^```", text, re.S | re.M):
        out.append((text[:m.start()].count("\n") + 1, m.group(1)))
    return out


PYTHON = blocks("python")
SHELL = blocks("sh")


def test_the_readme_has_examples_to_run():
    assert len(PYTHON) >= 4 and SHELL, (len(PYTHON), len(SHELL))


@pytest.mark.parametrize("line,code", PYTHON, ids=[f"python@{n}" for n, _ in PYTHON])
def test_python_example_runs_as_pasted(line, code):
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, f"README.md line {line}:\n{code}\n--- stdout\n{p.stdout[-2000:]}\n--- stderr\n{p.stderr[-3000:]}"
    assert "Traceback" not in p.stderr


@pytest.mark.parametrize("line,code", SHELL, ids=[f"sh@{n}" for n, _ in SHELL])
def test_shell_example_runs_as_pasted(line, code):
    commands = [c.split("#")[0].strip() for c in code.splitlines()]
    commands = [c for c in commands if c]
    if all(c in SELF for c in commands):
        assert all((ROOT / c).is_file() for c in commands)
        return
    for command in commands:
        p = subprocess.run(["bash", "-euo", "pipefail", "-c", command], cwd=ROOT, capture_output=True, text=True,
                           timeout=600)
        assert p.returncode == 0, f"README.md line {line}: {command}\n{p.stdout[-2000:]}\n{p.stderr[-3000:]}"
