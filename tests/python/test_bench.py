"""The benchmark (python/quadfmu/bench.py, docs/benchmark.md): the held-out leaderboard
regenerates from the committed results, a sample of the committed per-case results flies again
to the same numbers, the suite still draws the committed cases, the outcome is quadsim's, a
broken FMU gives one clear error and a crashing runner loses no result; and the campaign
results.jsonl's torn last line is dropped, not glued to the next result."""

from __future__ import annotations

import json
import os
import stat
import sys
import zipfile
from pathlib import Path

import pytest

from quadfmu import bench, campaign
from quadfmu.master import REPO_ROOT

DIST = Path(os.environ.get("QUAD_FMU_DIR") or REPO_ROOT / "dist")


@pytest.fixture(scope="module")
def suite_cases():
    return bench.cases()


def test_docs_benchmark_md_is_the_regenerated_held_out_leaderboard():
    assert (REPO_ROOT / "docs" / "benchmark.md").read_text() == bench.leaderboard(), \
        "docs/benchmark.md is stale: run `quadfmu bench --regenerate` (or write bench.leaderboard())"


def test_the_committed_results_are_of_this_suite(suite_cases):
    suite = bench.load_suite()
    want = [(c["id"], c["category"], c["feasible"]) for c in suite_cases]
    for name in bench.SHIPPED:
        card = bench.committed(name)
        assert card is not None, f"bench/results/{name}.json is missing"
        assert card["suite_version"] == suite["version"]
        assert [(r["id"], r["category"], r["feasible"]) for r in card["cases"]] == want, name
        assert all(r["outcome"] in ("survived", "landed", "lost", "crashed") for r in card["cases"]), name
    # Both splits, every category, some infeasible cases.
    assert {c["split"] for c in suite_cases} == {"public", "heldout"}
    assert len(suite_cases) >= 1000 and not all(c["feasible"] for c in suite_cases)


@pytest.mark.parametrize("name", ["QuadPID", "QuadFaultTolerant"])
def test_a_sample_of_the_committed_cases_flies_to_the_same_results(name, suite_cases, tmp_path):
    sample = suite_cases[::60]
    rows = bench.fly(DIST / f"{name}.fmu", tmp_path, sample, jobs=2, quiet=True)
    committed = {r["id"]: r for r in bench.committed(name)["cases"]}
    for r in rows:
        assert r == committed[r["id"]], r["id"]


def test_the_outcome_is_the_runners(suite_cases, tmp_path):
    by_id = {c["id"]: c for c in suite_cases}
    hover = {"id": "hover", "category": "healthy", "feasible": True,
             "scenario": {"name": "hover", "duration": 4.0, "step": 0.005, "initial_position": [0, 0, 10],
                          "reference": {"kind": "hold", "position": [0, 0, 10]}}}
    two = {"id": "two", "category": "rotor", "feasible": False,
           "scenario": {**hover["scenario"], "name": "two", "faults": [
               {"time": 1.0, "input": "rotor_effectiveness", "value": [0.0, 0.0, 1.0, 1.0]}]}}
    rows = bench.fly(DIST / "QuadPID.fmu", tmp_path, [hover, two], quiet=True)
    assert [r["outcome"] for r in rows] == ["survived", "crashed"]
    assert by_id  # the suite is there
    s = bench.score(rows)["overall"]
    assert s["survival_rate"] == 1.0 and s["landing_rate"] == 0.0 and s["score"] == 0.5


def test_a_controller_without_the_interface_is_one_clear_error(suite_cases, tmp_path):
    with pytest.raises(bench.BenchError, match=r"is not a controller: it has no input position_ref\[1\.\.3\].*mapping file"):
        bench.fly(DIST / "QuadrotorPlant.fmu", tmp_path, suite_cases[:20], quiet=True)


def test_a_wrong_guid_is_one_clear_error(suite_cases, tmp_path):
    bad = tmp_path / "QuadPID.fmu"
    with zipfile.ZipFile(DIST / "QuadPID.fmu") as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                start = text.index('guid="') + 6
                data = (text[:start] + "{00000000-0000-0000-0000-000000000000}" + text[text.index('"', start):]).encode()
            dst.writestr(item, data)
    with pytest.raises(bench.BenchError, match="(?i)guid|instantiate"):
        bench.fly(bad, tmp_path / "out", suite_cases[:5], quiet=True)


def test_a_runner_that_crashes_loses_no_result(suite_cases, tmp_path, monkeypatch):
    """A stand-in runner that dies (SIGSEGV) at the case "CRASH": the cases before it are kept,
    it is an error row, the cases after it fly in a new process."""
    real = bench.quadsim_binary()
    wrapper = tmp_path / "quadsim"
    wrapper.write_text(f"""#!{sys.executable}
import json, os, signal, subprocess, sys
path = sys.argv[2]
lines = [l for l in open(path) if l.strip()]
ids = [json.loads(l)["id"] for l in lines]
cut = ids.index("CRASH") if "CRASH" in ids else len(lines)
if cut:
    with open(path, "w") as f:
        f.writelines(lines[:cut])
    out = subprocess.run([{str(real)!r}, *sys.argv[1:]], capture_output=True, text=True).stdout
    sys.stdout.write(out)
    sys.stdout.flush()
if cut < len(lines):
    os.kill(os.getpid(), signal.SIGSEGV)
""")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("QUADSIM", str(wrapper))
    short = [{**c, "scenario": {**c["scenario"], "duration": 1.0}} for c in suite_cases[:6]]
    short[3] = {**short[3], "id": "CRASH"}
    rows = bench.fly(DIST / "QuadPID.fmu", tmp_path / "out", short, jobs=2, quiet=True)
    assert [r["id"] for r in rows] == [c["id"] for c in short]
    assert rows[3]["outcome"] == "error" and "crashed the runner" in rows[3]["error"]
    assert all(r["outcome"] != "error" for i, r in enumerate(rows) if i != 3)
    lines = (tmp_path / "out" / "results.jsonl").read_text().splitlines()
    assert len(lines) == 6 and all(json.loads(line) for line in lines)


def test_results_of_another_fmu_are_refused_unless_fresh(suite_cases, tmp_path):
    """A rerun resumes only the same FMU (and suite, mapping): another FMU's results in the folder
    are refused with the way out named, and --fresh discards them."""
    short = [{**c, "scenario": {**c["scenario"], "duration": 0.5}} for c in suite_cases[:2]]
    out = tmp_path / "out"
    bench.fly(DIST / "QuadPID.fmu", out, short, quiet=True)
    with pytest.raises(bench.BenchError, match="--fresh"):
        bench.fly(DIST / "QuadFuzzyPID.fmu", out, short, quiet=True)
    rows = bench.fly(DIST / "QuadFuzzyPID.fmu", out, short, quiet=True, fresh=True)
    assert [r["id"] for r in rows] == [c["id"] for c in short]
    assert len((out / "results.jsonl").read_text().splitlines()) == 2


def test_a_torn_last_line_is_dropped_and_the_case_runs_again(suite_cases, tmp_path):
    short = [{**c, "scenario": {**c["scenario"], "duration": 1.0}} for c in suite_cases[:3]]
    out = tmp_path / "out"
    rows = bench.fly(DIST / "QuadPID.fmu", out, short[:2], quiet=True)
    log = out / "results.jsonl"
    text = log.read_text()
    log.write_text(text[: len(text) - len(text.splitlines()[-1]) // 2 - 1])  # the second line cut in half
    again = bench.fly(DIST / "QuadPID.fmu", out, short, quiet=True)
    assert again[0] == rows[0] and again[1] == rows[1]
    lines = log.read_text().splitlines()
    assert len(lines) == 3 and [json.loads(line)["id"] for line in lines] == [c["id"] for c in short]


def test_campaign_log_drops_a_torn_last_line(tmp_path):
    log = tmp_path / "results.jsonl"
    log.write_text('{"id": "a", "x": 1}\n{"id": "b", "x"')
    assert list(campaign.load_log(log)) == ["a"]
    assert log.read_text() == '{"id": "a", "x": 1}\n'
    with open(log, "a") as f:
        f.write('{"id": "b", "x": 2}\n')
    assert campaign.load_log(log) == {"a": {"id": "a", "x": 1}, "b": {"id": "b", "x": 2}}


def test_the_scorecard_is_written_in_three_forms(tmp_path):
    card = bench.cards_for_split(bench.committed("QuadPID"), "public")
    others = [bench.cards_for_split(bench.committed(n), "public") for n in bench.SHIPPED]
    bench.write_card(tmp_path, card, others)
    page = (tmp_path / "scorecard.html").read_text()
    assert "<svg" in page and "<table>" in page and "http" not in page.replace('http://www.w3.org/2000/svg', "")
    assert all(n in page for n in bench.SHIPPED)
    assert "| QuadFaultTolerant |" in (tmp_path / "scorecard.md").read_text()
    assert json.loads((tmp_path / "scorecard.json").read_text())["overall"]["cases"] == card["overall"]["cases"]


def test_the_console_command_is_declared():
    assert 'quadfmu = "quadfmu.cli:main"' in (REPO_ROOT / "python" / "pyproject.toml").read_text()


def test_the_committed_verdicts_are_the_oracles(suite_cases):
    """A sample of bench/verdicts.json recomputed by `quadsim feasible` (the whole file: quadfmu bench --verdicts)."""
    infeasible = [c for c in suite_cases if not c["feasible"]][:4]
    sample = infeasible + [c for c in suite_cases if c["category"] in ("rotor", "mismatch")][:: 80][:4]
    fresh = bench.oracle(sample)
    for c in sample:
        assert fresh[c["id"]] == c["verdict"], c["id"]
    assert infeasible and all(not fresh[c["id"]]["feasible"] for c in infeasible)


def test_on_a_dask_cluster_the_results_are_the_same(suite_cases, tmp_path):
    from dask.distributed import LocalCluster

    sample = suite_cases[::100]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        rows = bench.fly(DIST / "QuadPID.fmu", tmp_path, sample, scheduler=cluster.scheduler_address, quiet=True)
    committed = {r["id"]: r for r in bench.committed("QuadPID")["cases"]}
    assert rows == [committed[c["id"]] for c in sample]
