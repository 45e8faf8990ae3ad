"""Shared fixtures for the FMU test suite.

The FMUs are looked up in $QUAD_FMU_DIR, else <repo>/dist.  A missing FMU is a
test FAILURE (not a skip, not a setup error): the ``fmus`` fixture itself never
raises, the tests fail when they first touch ``fmus.plant`` / ``fmus.controller``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cosim  # noqa: E402


class Fmus:
    """Lazily loaded (and cached) plant / controller models."""

    def __init__(self):
        self._models: dict[str, cosim.Model] = {}

    def _get(self, filename: str) -> cosim.Model:
        if filename not in self._models:
            try:
                self._models[filename] = cosim.Model(cosim.fmu_path(filename))
            except cosim.FmuMissingError as e:
                pytest.fail(str(e), pytrace=False)
        return self._models[filename]

    @property
    def plant(self) -> cosim.Model:
        return self._get(cosim.PLANT_FILE)

    @property
    def controller(self) -> cosim.Model:
        return self._get(cosim.CONTROLLER_FILE)

    def by_file(self, filename: str) -> cosim.Model:
        return self._get(filename)

    def cleanup(self):
        for m in self._models.values():
            m.cleanup()


@pytest.fixture(scope="session")
def fmus():
    f = Fmus()
    yield f
    f.cleanup()


def pytest_report_header(config):
    d = cosim.fmu_dir()
    found = sorted(p.name for p in d.glob("*.fmu")) if d.is_dir() else []
    return [f"quadrotor FMU dir: {d} (found: {', '.join(found) or 'none'})"]
