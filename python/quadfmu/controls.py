"""Controls the studies share: the runs that isolate what a comparison claims.

`fuzzy_pid_hover_gains` turns QuadFuzzyPID's scheduled gains in a steady hover into QuadPID
parameters: the fixed-gain PID that has everything the fuzzy PID has in hover except the
scheduling (paper 000's comparison then isolates the scheduling from the higher gains)."""

from __future__ import annotations

from . import master

SCHEDULED = ["kp_altitude", "ki_altitude", "kd_altitude", "kp_roll", "ki_roll", "kd_roll", "kp_pitch", "ki_pitch",
             "kd_pitch"]


def fuzzy_pid_hover_gains(plant: master.Model, fuzzy: master.Model, preset: int, step: float = 0.005,
                          hover: float = 10.0, settle: float = 10.0) -> tuple[dict, dict]:
    """(QuadPID parameters, QuadFuzzyPID's scheduled gains) after `settle` s of hover at `hover` m
    with `gain_preset = preset`. QuadPID has one angle loop for roll and pitch: their scheduled gains
    are equal in hover with the shipped rule bases; the mean is taken should they differ. Roll/pitch
    Kd is QuadPID's `tilt_kd` (on the measured body rate, as the fuzzy PID's)."""
    res = master.run_closed_loop(settle, step, plant=plant, controller=fuzzy,
                                 plant_parameters={"initial_position": [0.0, 0.0, hover]},
                                 controller_parameters={"gain_preset": preset}, record=SCHEDULED)
    g = {n: float(res[n][-1]) for n in SCHEDULED}
    params = {"gain_preset": preset, "altitude_kp": g["kp_altitude"], "altitude_ki": g["ki_altitude"],
              "altitude_kd": g["kd_altitude"], "tilt_kp": 0.5 * (g["kp_roll"] + g["kp_pitch"]),
              "tilt_ki": 0.5 * (g["ki_roll"] + g["ki_pitch"]), "tilt_kd": 0.5 * (g["kd_roll"] + g["kd_pitch"])}
    return params, g
