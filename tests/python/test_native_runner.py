"""The native runner (`quadsim`, crate quadsim/): the packaged FMUs through their C ABI with the
`fmi` crate's importer, driven by a scenario file. Its trajectories must be bit-identical to the
Python master's (quadfmu.master via quadfmu.scenario) for every shipped scenario and
every controller; a bad scenario file is refused naming the field; `quadsim batch` answers one
line per case, errors included, without stopping."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmu_helpers import from_registry

from quadfmu import campaign, registry, scenario
from quadfmu import master as cosim

ROOT = Path(__file__).resolve().parents[2]

SHIPPED = sorted(p for p in (ROOT / "scenarios").glob("*.json") if p.name != "schema.json")


def quadsim() -> str:
    b = campaign.quadsim_binary()
    if not b.is_file():
        pytest.fail(f"native runner not built at {b}: cargo build --release -p quadsim", pytrace=False)
    return str(b)


def native(args: list[str], cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([quadsim(), *args], capture_output=True, text=True, cwd=cwd,
                          env={"QUAD_FMU_DIR": str(cosim.fmu_dir()), "PATH": "/usr/bin:/bin"})


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {n: data[:, j] for j, n in enumerate(rows[0])}


# (scenario, controller, seconds): every shipped scenario once, every controller of the registry
# once, each long enough for its fault or reference change to act (rotor loss at 12 s: 13 s).
def cases() -> list[tuple[str, str, float]]:
    controllers = registry.controllers()
    out = [(p.stem, controllers[k % len(controllers)], 4.0) for k, p in enumerate(SHIPPED)]
    return out + [("rotor_loss_12s", "QuadFaultTolerant", 13.0), ("rotor_loss_12s", "QuadFuzzyPID", 13.0)]


CASES = from_registry(cases, arity=3)


@pytest.mark.parametrize("name,controller,duration", CASES)
def test_native_runner_is_bit_identical_to_the_python_master(fmus, tmp_path, name, controller, duration):
    path = ROOT / "scenarios" / f"{name}.json"
    p = native(["run", str(path), "--controller", f"{controller}.fmu", "--duration", str(duration),
                "--out", str(tmp_path), "--quiet"])
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout.splitlines()[-1])
    assert summary["controller"] == controller and summary["steps"] > 0
    n = read_csv(tmp_path / f"{controller}.csv")

    s = scenario.load(path)
    s["duration"] = duration
    r = scenario.run(s, fmus.by_file(f"{controller}.fmu"), fmus.plant, progress=False)
    assert np.array_equal(n["time"], r.t)
    assert set(n) - {"time"} == set(r.data), "the runners record the same signals"
    for k, v in r.data.items():
        a = np.asarray(v, dtype=float)
        assert np.array_equal(a, n[k], equal_nan=True), \
            f"{k}: max |native - python| = {np.nanmax(np.abs(a - n[k]))}"
    # One definition of the metrics (quadsim's, which quadfmu.scenario asks): equal to the bit.
    m_py = scenario.metrics(s, r)
    m_native = json.loads((tmp_path / "metrics.json").read_text())["metrics"][controller]
    assert set(m_native) == set(m_py)
    for k, v in m_py.items():
        if isinstance(v, float) and not np.isfinite(v):
            assert m_native[k] is None, k  # JSON has no NaN: serde_json writes null
        else:
            assert m_native[k] == v, k


@pytest.mark.parametrize("edit,field", [
    ({"step": 0.5}, "step: 0.5 must be in (0, 0.1]"),
    ({"reference": {"kind": "circle", "radius": 2}}, "reference: missing field `omega`"),
    ({"faults": [{"time": 1, "input": "wind", "value": [1, 2]}]}, "faults[0].value: wind has 3 elements, got 2"),
    ({"colour": "red"}, "unknown field `colour`"),
])
def test_a_bad_scenario_file_is_refused_naming_the_field(tmp_path, edit, field):
    s = json.loads((ROOT / "scenarios" / "rotor_loss_12s.json").read_text()) | edit
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(s))
    p = native(["run", str(bad), "--out", str(tmp_path), "--quiet"])
    assert p.returncode == 2
    assert f"{bad}: " in p.stderr and field in p.stderr, p.stderr
    assert not (tmp_path / "metrics.json").exists()


def test_batch_answers_every_line_and_reports_bad_cases_without_stopping(tmp_path):
    good = json.loads((ROOT / "scenarios" / "rotor_loss_12s.json").read_text()) | {"duration": 1.0}
    lines = [json.dumps({"id": "a", "scenario": good}), "{not json", json.dumps({"id": "b", "scenario": good | {"seed": 99}}),
             json.dumps({"id": "c", "scenario": good | {"controller": "QuadPID.fmu"}})]
    cases = tmp_path / "cases.jsonl"
    cases.write_text("\n".join(lines) + "\n")
    p = native(["batch", str(cases)])
    assert p.returncode == 0, p.stderr
    out = [json.loads(x) for x in p.stdout.splitlines()]
    assert [o.get("id") for o in out] == ["a", None, "b", "c"]
    assert out[0]["controller"] == "QuadFuzzyPID" and out[0]["steps"] == 1000 and "error" not in out[0]
    assert "line 2: not valid JSON" in out[1]["error"]
    assert "line 3: scenario: seed: 99 is not in 0..15" in out[2]["error"]
    assert out[3]["controller"] == "QuadPID" and out[3]["metrics"]["crashed"] is False
