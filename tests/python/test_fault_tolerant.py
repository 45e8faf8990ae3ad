"""QuadFaultTolerant + QuadrotorPlant through fmpy (quadfmu.master):
complete loss of each rotor at t = 5 s in hover at 10 m, told
(fault_information = 1, the plant's rotor_health connected by name) and not
told (fault_information = 0, detection from the measurements alone).

Asserted for each of the 8 runs (0.005 s communication step, 5 s after the
fault): no crash and no touch-down, altitude within 1 m of the reference
(survival), horizontal position error below 0.5 m at fault + 5 s, the
three-rotor law flying without the right rotor; not told: detected the
right rotor within 0.2 s.  Measured at model level with the same exchange
(fmu-fault-tolerant/tests/closed_loop.rs): told 0.004 m altitude loss,
0.09 m error; not told 0.31 m, 0.12 m, detection after 0.02 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from quadfmu import master as cosim

H = 0.005
FAULT_TIME = 5.0
ALTITUDE = 10.0


@pytest.mark.parametrize("told", [1, 0], ids=["told", "not told"])
@pytest.mark.parametrize("rotor", [1, 2, 3, 4])
def test_complete_rotor_loss_in_hover(fmus, rotor, told):
    plant = fmus.plant
    ctrl = fmus.by_file("QuadFaultTolerant.fmu")
    res = cosim.run_closed_loop(
        FAULT_TIME + 5.0, H, plant=plant, controller=ctrl,
        plant_parameters={"initial_position": [0.0, 0.0, ALTITUDE], "fault_rotor": rotor,
                          "fault_time": FAULT_TIME, "fault_effectiveness": 0.0},
        controller_parameters={"fault_information": told},
        record=["position", "crashed", "body_rate", "rotor_health", "detected_rotor", "detection_time",
                "lost_rotor", "rotor_health_estimate"])
    assert "rotor_health" in res.meta["connections_p2c"][-4:] or any(
        n.startswith("rotor_health[") for n in res.meta["connections_p2c"]), "rotor_health connects by name"
    t, pos = res.t, res["position"]
    after = t >= FAULT_TIME
    altitude_dev = np.max(np.abs(pos[after, 2] - ALTITUDE))
    altitude_loss = max(0.0, ALTITUDE - pos[after, 2].min())
    error_5s = float(np.hypot(pos[-1, 0], pos[-1, 1]))
    spin = float(np.mean(res["body_rate"][t >= FAULT_TIME + 4.0, 2]))
    detected = int(res["detected_rotor"][-1])
    det_time = float(res["detection_time"][-1])
    print(f"\nrotor {rotor} lost, {'told' if told else 'not told'}: altitude loss {altitude_loss:.3f} m, "
          f"error at +5 s {error_5s:.3f} m, spin {spin:.2f} rad/s, detected rotor {detected} "
          f"after {det_time - FAULT_TIME:.3f} s, lost_rotor {int(res['lost_rotor'][-1])}")
    assert not res.stopped_early, res.stop_reason
    assert not np.any(res["crashed"])
    assert np.all(pos[:, 2] > 0.0)
    # Measured (this master, 0.005 s steps): altitude loss 0.004 m told, 0.038 m not told; error 5 s
    # after the fault 0.105 m / 0.184 m; spin 12.66 / 12.68 rad/s 4-5 s after the fault (still
    # rising toward ~17.5 rad/s, J_z/D_z = 4 s), clockwise (r < 0) after losing a clockwise rotor
    # (1, 3). Bounds: the measured values with 50 % margin (0.05 m for the told altitude loss,
    # numerical-noise sized), and the spin within 10 % of the measured. (Before the coupling
    # steering and estimate: 0.311 m not told, and errors of 0.092 / 0.119 m.)
    assert altitude_dev < 1.0
    assert altitude_loss < (0.05 if told else 0.06), altitude_loss
    assert error_5s < (0.16 if told else 0.28), error_5s
    sign = -1.0 if rotor % 2 == 1 else 1.0
    assert 11.4 < sign * spin < 14.0, spin
    assert int(res["lost_rotor"][-1]) == rotor
    # the plant's ground truth: rotor `rotor` at 0 after the fault
    assert res["rotor_health"][-1, rotor - 1] == 0.0
    if not told:
        assert detected == rotor
        assert 0.0 <= det_time - FAULT_TIME < 0.2


@pytest.mark.parametrize("vehicle", [0, 1], ids=["terms off", "aerodynamics on"])
def test_complete_loss_on_the_hummingbird_is_not_a_crash(tmp_path, vehicle):
    """docs/studies/aero.md's complete loss on RotorPy's Hummingbird (studies/aero_study.py, rotor 1
    lost at 12 s in hover, not told, 1 ms steps through `quadsim run`): no crash, the altitude loss
    bounded (measured 0.013 m terms off and 2.13 m with the aerodynamics; bounds +50 % and 0.05 m).
    The gyro disambiguation had left a roll or pitch axis out of the rotor detector's fit in the
    spin that follows (the Euler-rate integral drifts from the attitude with healthy gyros), the
    isolation moved to a healthy rotor and the vehicle crashed in both; this asserts it does not."""
    import importlib.util
    import json
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    spec = importlib.util.spec_from_file_location("aero_study", root / "studies" / "aero_study.py")
    aero = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(aero)
    scenario = json.loads((root / "scenarios" / "paper000_rotor_loss_complete.json").read_text())
    label, plant = aero.VEHICLES[vehicle]
    r = aero.run(scenario, str(cosim.fmu_path("QuadFaultTolerant.fmu")), plant, tmp_path)
    assert not r["crashed"], f"{label}: crashed at {r['crashed_at']} s"
    bound = [0.05, 3.2][vehicle]
    assert r["loss"] < bound, f"{label}: altitude loss {r['loss']:.3f} m (bound {bound})"
