"""Fuzzed scenario files: every scenarios/*.json mutated with a fixed seed (a key deleted, a
value of the wrong type, out of range, an unknown key, NaN or a huge number, the text
truncated, random bytes, deep nesting) and read with quadfmu.scenario's load(). Each read
either returns a scenario or raises ScenarioError whose message starts with the file's name and
names the field (or the line and column of invalid JSON); any other exception fails. A scenario
that load() accepts holds no NaN or infinity. The counts are printed.
"""

from __future__ import annotations

import copy
import json
import math
import random
import re
from pathlib import Path

import pytest

from quadfmu import scenario

ROOT = Path(__file__).resolve().parents[2]

SCENARIOS = sorted(p for p in (ROOT / "scenarios").glob("*.json") if p.name != "schema.json")
SEED = 20261213
MUTATIONS_PER_FILE = 25

# "<file>: line L, column C: ..." for invalid JSON, "<file>: <field>: ..." otherwise, where the
# field is "(top level)" or a path such as reference.steps[1].time.
FIELD = r"(line \d+, column \d+|\(top level\)|[A-Za-z_][\w]*(\.[A-Za-z_]\w*|\[\d+\])*)"


def paths(node, prefix=()):
    """Every (path, value) in a JSON tree, the root included."""
    yield prefix, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from paths(v, prefix + (i,))


def get(node, path):
    for p in path:
        node = node[p]
    return node


def other_type(rng: random.Random, value):
    choices = ["text", 1.5, 7, True, None, [1, 2], {"x": 1}]
    choices = [c for c in choices if type(c) is not type(value)]
    return rng.choice(choices)


NAN = object()  # placeholder: written as the bare literal NaN, which json.dumps cannot spell
HUGE = object()  # placeholder: a number far outside a double's range


TREE_KINDS = ["delete", "type", "range", "unknown", "nan", "huge"]
TEXT_KINDS = ["truncate", "flip", "bytes", "nesting"]


def mutate_tree(rng: random.Random, data, kind: str):
    """A structurally mutated copy of the parsed file."""
    data = copy.deepcopy(data)
    nodes = list(paths(data))
    containers = [(p, v) for p, v in nodes if isinstance(v, (dict, list)) and v]
    leaves = [(p, v) for p, v in nodes if p and not isinstance(v, (dict, list))]
    numbers = [(p, v) for p, v in leaves if isinstance(v, (int, float)) and not isinstance(v, bool)]
    if kind == "delete":
        path, node = rng.choice(containers)
        key = rng.choice(list(node.keys()) if isinstance(node, dict) else list(range(len(node))))
        del node[key]
    elif kind == "type":
        path, value = rng.choice(leaves + containers[1:])
        get(data, path[:-1])[path[-1]] = other_type(rng, value)
    elif kind == "range":
        path, _ = rng.choice(numbers)
        get(data, path[:-1])[path[-1]] = rng.choice([-1, -1e-9, 0, 1e9, 10**6, -(10**6), 16, 3])
    elif kind == "unknown":
        _, node = rng.choice([(p, v) for p, v in nodes if isinstance(v, dict)])
        node["not_a_field"] = 1
    else:
        path, _ = rng.choice(numbers)
        get(data, path[:-1])[path[-1]] = NAN if kind == "nan" else HUGE
    return data


def dumps(rng: random.Random, data) -> str:
    text = json.dumps(data, indent=2, default=lambda o: "__NAN__" if o is NAN else "__HUGE__")
    return text.replace('"__NAN__"', "NaN").replace('"__HUGE__"', rng.choice(["1e999", "-1e400", "9" * 5000]))


def mutate_text(rng: random.Random, text: str, kind: str) -> bytes:
    if kind == "truncate":
        return text[: rng.randrange(len(text))].encode()
    if kind == "bytes":
        return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200)))
    if kind == "nesting":
        depth = rng.choice([1000, 100_000])
        return ('{"name": ' + "[" * depth + "]" * depth + "}").encode()
    k = rng.randrange(len(text))
    return (text[:k] + rng.choice('{}[]",:x\\') + text[k + 1:]).encode()


def finite(node) -> bool:
    return all(not (isinstance(v, float) and not math.isfinite(v)) for _, v in paths(node))


# Mutations load() does not survive today (quadfmu/scenario.py, reported, not fixed here): the
# test stays strict, so it fails (XPASS) once load() is fixed and the mark must go.
# Once known bugs of load(), fixed: non-UTF-8 bytes, deep nesting, 1e999 / 5000-digit numbers, NaN.
KNOWN_BUGS: dict[str, str] = {}


def kinds():
    for kind in TREE_KINDS + TEXT_KINDS:
        marks = [pytest.mark.xfail(strict=True, reason=KNOWN_BUGS[kind])] if kind in KNOWN_BUGS else []
        yield pytest.param(kind, marks=marks, id=kind)


@pytest.mark.parametrize("kind", list(kinds()))
def test_mutated_scenario_files_are_read_or_refused_with_the_field(tmp_path, kind):
    rng = random.Random(f"{SEED}-{kind}")
    tried, accepted, refused = 0, 0, 0
    failures = []
    for source in SCENARIOS:
        text = source.read_text()
        data = json.loads(text)
        for k in range(MUTATIONS_PER_FILE):
            if kind in TREE_KINDS:
                raw = dumps(rng, mutate_tree(rng, data, kind)).encode()
            else:
                raw = mutate_text(rng, text, kind)
            path = tmp_path / f"{source.stem}_{k}.json"
            path.write_bytes(raw)
            tried += 1
            try:
                result = scenario.load(path)
            except scenario.ScenarioError as e:
                refused += 1
                message = str(e)
                # The field, or the line and column; an unknown key is named as it is, whatever
                # its characters (as quadsim's own fuzz test accepts).
                named = re.match(re.escape(str(path)) + ": " + FIELD + ": .", message) or re.match(
                    re.escape(str(path)) + r": \S.*?: unknown field `", message, re.S)
                if not named:
                    failures.append(f"{source.name} #{k}: message does not name file and field: {message[:200]}")
                continue
            except Exception as e:  # noqa: BLE001 -- any other exception is the failure under test
                failures.append(f"{source.name} #{k}: {type(e).__name__}: {str(e)[:200]}")
                continue
            accepted += 1
            if not finite(result):
                failures.append(f"{source.name} #{k}: accepted a scenario holding NaN or infinity")
    print(f"\nscenario fuzz ({kind}): {len(SCENARIOS)} files, {tried} mutated files read, {accepted} accepted, "
          f"{refused} refused naming file and field, {len(failures)} failures")
    assert not failures, "\n".join(failures[:20]) + f"\n({len(failures)} in all)"


@pytest.mark.parametrize("source", SCENARIOS, ids=lambda p: p.name)
def test_the_unmutated_files_are_accepted(source):
    # The mutations start from valid files: a refusal above is the mutation's doing.
    assert scenario.load(source)["name"]
