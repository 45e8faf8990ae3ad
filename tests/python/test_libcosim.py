"""Every packaged closed loop (dist/QuadrotorClosedLoop*.ssp) through libcosim (libcosimpy), as shipped.

``CosimExecution.from_ssp_file(ssp)`` with no step size takes the fixed step
from the SSD's OSP annotation (``ssd:DefaultExperiment`` / ``ssc:Annotation
type="com.opensimulationplatform"`` / ``osp:Algorithm`` /
``osp:FixedStepAlgorithm baseStepSize``). Without that annotation libcosim
has no algorithm and the process dies with a segmentation fault, so the run
happens in a subprocess (libcosim_run.py, which prints JSON): a crash is a
test failure that names the return code, not a dead pytest.

libcosim's initialization transfers the plant's outputs while both FMUs are in
initialization mode. The FMUs report their initial values there (FMI 2.0.4
§4.2.4), so the controller starts from the hover command and the hover holds
exactly: |z - 1| < 1e-6 m throughout. (When the outputs were still 0 in
initialization mode, the controller started with motor_cmd = 0.5286 for z = 0
instead of the hover value 0.4585 and z swung by 5.2 mm; the test guards that.)

No fmpy in this file, on purpose (fmpy keeps one global logger); the SSD and the
FMUs' modelDescription.xml are read straight from the zip.
"""

from __future__ import annotations

import functools
import io
import json
import signal
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

import cosim

RUNNER = Path(__file__).resolve().parent / "libcosim_run.py"
STOP_TIME = 10.0
STEP = 0.01  # the FMUs' default experiment step, which the SSP annotation must carry
SSD_NS = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC_NS = "http://ssp-standard.org/SSP1/SystemStructureCommon"
OSP_NS = "http://opensimulationplatform.com/SSP/OSPAnnotations"


def ssp_path(ssp: str) -> Path:
    try:
        return cosim.fmu_path(ssp)
    except cosim.FmuMissingError as e:
        pytest.fail(str(e), pytrace=False)


@functools.cache
def _run(ssp: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(RUNNER), str(ssp), str(STOP_TIME)],
        capture_output=True, text=True, timeout=300,
    )


def libcosim_run(ssp: str) -> dict:
    """A shipped SSP run through libcosim for STOP_TIME s in a subprocess (once per file).
    Called inside the tests, so a crash is a test FAILURE, not a setup error."""
    proc = _run(ssp_path(ssp))
    if proc.returncode != 0:
        rc = proc.returncode
        how = f"killed by {signal.Signals(-rc).name}, signal {-rc}" if rc < 0 else f"exit code {rc}"
        pytest.fail(
            f"libcosim run of {ssp} failed ({how}; SIGSEGV is a segmentation fault)\n"
            f"stdout tail:\n{proc.stdout[-2000:]}\nstderr tail:\n{proc.stderr[-2000:]}",
            pytrace=False,
        )
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("ssp_file", cosim.SSP_FILES)
def test_ssd_carries_the_osp_fixed_step_of_the_fmus(ssp_file):
    """The base step libcosim reads is the step both FMUs declare in their DefaultExperiment."""
    with zipfile.ZipFile(ssp_path(ssp_file)) as ssp:
        ssd = ET.fromstring(ssp.read("SystemStructure.ssd"))
        experiment = ssd.find(f"{{{SSD_NS}}}DefaultExperiment")
        assert experiment is not None
        annotations = [
            a for a in experiment.iterfind(f"{{{SSD_NS}}}Annotations/{{{SSC_NS}}}Annotation")
            if a.get("type") == "com.opensimulationplatform"
        ]
        assert len(annotations) == 1
        algorithm = annotations[0].find(f"{{{OSP_NS}}}Algorithm")
        assert algorithm is not None
        # libcosim rejects any other child of osp:Algorithm ("Unknown algorithm").
        assert [c.tag for c in algorithm] == [f"{{{OSP_NS}}}FixedStepAlgorithm"]
        base_step = float(algorithm[0].get("baseStepSize"))
        assert base_step == STEP
        assert float(experiment.get("startTime")) == 0.0
        assert float(experiment.get("stopTime")) == 20.0

        fmus = [n for n in ssp.namelist() if n.startswith("resources/") and n.endswith(".fmu")]
        assert len(fmus) == 2
        for name in fmus:
            with zipfile.ZipFile(io.BytesIO(ssp.read(name))) as fmu:
                md = ET.fromstring(fmu.read("modelDescription.xml"))
            assert float(md.find("DefaultExperiment").get("stepSize")) == base_step, name


@pytest.mark.parametrize("ssp", cosim.SSP_FILES)
def test_libcosim_runs_the_shipped_ssp_at_the_annotated_step(ssp):
    r = libcosim_run(ssp)
    print(f"\nlibcosim: {r['steps']} steps to t = {r['time'][-1]} s in {r['wall_s']:.3f} s wall")
    assert sorted(r["slaves"]) == ["controller", "plant"]
    t = np.array(r["time"])
    assert r["steps"] == round(STOP_TIME / STEP)
    assert np.allclose(np.diff(t), STEP, rtol=0, atol=1e-9)
    assert abs(t[-1] - STOP_TIME) < 1e-9


@pytest.mark.parametrize("ssp", cosim.SSP_FILES)
def test_libcosim_closed_loop_holds_hover(ssp):
    """|z - 1| < 1e-6 m throughout, every controller (the initial outputs are
    right, see the module docstring; a zero initial measurement gave 5.2 mm
    with QuadPID); x, y stay 0; no crash."""
    r = libcosim_run(ssp)
    t, z = np.array(r["time"]), np.array(r["z"])
    xy = np.hypot(r["x"], r["y"])
    late = t >= STOP_TIME - 1.0
    print(f"\nlibcosim hover: z in [{z.min():.4f}, {z.max():.4f}] m, max|z-1| = {np.abs(z - 1).max():.2e} m, "
          f"last 1 s max|z-1| = {np.abs(z[late] - 1).max():.2e} m, final {z[-1]:.5f} m, max |xy| {xy.max():.2e} m")
    assert np.all(np.abs(z - 1.0) < 1e-6)
    assert np.all(np.abs(z[late] - 1.0) < 1e-6)
    assert xy.max() < 1e-6
    assert not any(r["crashed"])
