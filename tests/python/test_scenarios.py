"""Scenario files (scenarios/*.json, schema scenarios/schema.json), their
library (quadfmu.scenario) and the one runner (studies/scenario.py): every
shipped scenario is valid, a bad file is refused naming the field, and a run
writes the CSV, the metrics and the figure with the fault applied when the
file says."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import jsonschema
import pytest

from quadfmu import scenario

ROOT = Path(__file__).resolve().parents[2]

SHIPPED = sorted((ROOT / "scenarios").glob("*.json"))
SHIPPED = [p for p in SHIPPED if p.name != "schema.json"]


def test_the_papers_scenarios_are_shipped_and_valid():
    names = {p.stem for p in SHIPPED}
    assert {"rotor_loss_12s", "circle_gyro_bias", "climb_10m", "coupled_step", "square_5m"} <= names
    for p in SHIPPED:
        s = scenario.load(p)
        assert s["name"] == p.stem
        # Every reference kind evaluates to a finite set point over the run.
        ref = scenario.reference(s)
        for t in np.linspace(0, s["duration"], 7):
            r = ref(t)
            assert len(r["position_ref"]) == 3 and all(np.isfinite(r["position_ref"]))


# A bad file is refused by the runner's reader (quadsim expand, which quadfmu.scenario asks), with
# the field; and by scenarios/schema.json, the format's documentation (so the schema cannot
# drift from what the reader accepts).
BAD = [
    ({"duration": "long"}, 'duration: invalid type: string "long", expected f64'),
    ({"step": 0.5}, "step: 0.5 must be in (0, 0.1] s"),
    ({"colour": "red"}, "colour: unknown field `colour`, expected one of `name`"),
    ({"reference": {"kind": "steps", "steps": [{"time": -1, "position": [0, 0, 1]}]}},
     "reference.steps[0].time: -1 must be ≥ 0"),
    ({"reference": {"kind": "circle", "radius": 2, "omega": 0.5}}, "reference: missing field `center`"),
    ({"faults": [{"time": 1, "input": "gyro_bias", "value": [0.5, 0.5]}]},
     "faults[0].value: gyro_bias has 3 elements, got 2"),
    ({"faults": [{"time": 1, "input": "wind", "value": 3.0}]}, "faults[0].index: a single value needs the element"),
    ({"faults": [{"time": 1, "input": "gyro_bias", "index": 4, "value": 0.1}]}, "faults[0].index: gyro_bias has elements 1..3"),
    ({"faults": [{"time": 1, "input": "rotor_power", "index": 1, "value": 0}]},
     "faults[0].input: unknown variant `rotor_power`"),
]
# What the schema alone cannot say (the element count of a single value's input).
SCHEMA_SILENT = {"faults[0].index: a single value needs the element", "faults[0].index: gyro_bias has elements 1..3"}


@pytest.mark.parametrize("change,message", BAD)
def test_a_bad_scenario_is_refused_naming_the_field(tmp_path, change, message):
    s = json.loads((ROOT / "scenarios" / "climb_10m.json").read_text())
    s.update(change)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(s))
    with pytest.raises(scenario.ScenarioError) as e:
        scenario.load(path)
    assert str(e.value).startswith(f"{path}: ") and message in str(e.value), str(e.value)
    if message not in SCHEMA_SILENT:
        schema = json.loads(scenario.SCHEMA.read_text())
        assert list(jsonschema.Draft202012Validator(schema).iter_errors(s)), "the schema accepts what the reader refuses"


def test_every_shipped_file_follows_the_schema():
    schema = json.loads(scenario.SCHEMA.read_text())
    for p in SHIPPED:
        errors = [e.message for e in jsonschema.Draft202012Validator(schema).iter_errors(json.loads(p.read_text()))]
        assert not errors, (p.name, errors)


def test_broken_json_names_the_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "name": "x",\n  "duration": 1,,\n}')
    with pytest.raises(scenario.ScenarioError, match=r"line 3, column 17: not valid JSON"):
        scenario.load(path)


def test_the_runner_compares_controllers_with_the_fault_applied(tmp_path):
    """The paper 000 scenario, cut to 13 s (the fault at 12 s), for QuadPID and
    QuadFuzzyPID: one CSV per controller, metrics.json, one figure. The fault
    is applied: rotor 1 keeps making its share of thrust only because its
    command doubles (effectiveness 0.5; measured 0.458 -> 0.963 with QuadPID)
    while rotor 2's barely moves."""
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, str(ROOT / "studies" / "scenario.py"),
                        str(ROOT / "scenarios" / "rotor_loss_12s.json"), "--compare", "QuadPID.fmu",
                        "QuadFuzzyPID.fmu", "--duration", "13", "--out", str(out), "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "| QuadPID |" in p.stdout and f"wrote {out}" in p.stdout, p.stdout
    assert (out / "rotor_loss_12s.png").stat().st_size > 10_000
    m = json.loads((out / "metrics.json").read_text())["metrics"]
    assert set(m) == {"QuadPID", "QuadFuzzyPID"}
    for label in m:
        assert not m[label]["crashed"] and m[label]["max_position_error_m"] < 0.3
        with open(out / f"{label}.csv") as f:
            rows = list(csv.DictReader(f))
        assert len(rows) == 13001
        before = [r for r in rows if 11.0 < float(r["time"]) < 11.9]
        after = [r for r in rows if 12.8 < float(r["time"]) < 13.0]
        def ratio(name):
            return np.mean([float(r[name]) for r in after]) / np.mean([float(r[name]) for r in before])
        assert ratio("motor_cmd[1]") > 1.8 and ratio("motor_cmd[2]") < 1.1, label
        assert 0.9 < ratio("rotor_thrust[1]") < 1.2, label
