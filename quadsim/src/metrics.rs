//! The metrics of one run, defined as in `studies/scenario.py` (`metrics`): position error
//! against the reference, tilt, crash; and the one definition of a run's [`Outcome`]
//! (survived / landed / lost / crashed) that `quadsim run`, `batch` and `metrics` report and
//! the benchmark (`quadfmu bench`) scores.

#![forbid(unsafe_code)]

use serde::Serialize;

use crate::closed_loop::Record;
use crate::scenario::{FaultInput, Reference, Scenario};

/// The outcome's thresholds (README, "Outcome"; docs/benchmark.md).
/// Survived: the altitude never more than this below the reference after the first fault, m ...
pub const OUTCOME_ALTITUDE_BAND_M: f64 = 1.0;
/// ... and the position error at the end below this, m.
pub const OUTCOME_FINAL_ERROR_M: f64 = 1.0;
/// Landed: on the ground at the end (altitude below this, m) without the crashed flag, which the
/// plant latches at a touch-down faster than its `crash_speed` (1 m/s) or tilted more than its
/// `crash_tilt` (60 deg): so the touch-down speed was below `crash_speed`.
pub const OUTCOME_GROUND_Z_M: f64 = 0.05;
/// A motor command at most this far from 0 or 1 counts as saturated.
pub const SATURATION_TOLERANCE: f64 = 1e-6;

/// How a run ended, in one place:
/// * `crashed`: the plant's crashed flag latched;
/// * `survived`: not crashed, the run flew to its end (no discarded step), the altitude never
///   more than [`OUTCOME_ALTITUDE_BAND_M`] below the reference after the first fault (any
///   fault, [`first_fault_time`]; no fault: not checked) and the
///   position error at the end below [`OUTCOME_FINAL_ERROR_M`];
/// * `landed`: not crashed and on the ground (z < [`OUTCOME_GROUND_Z_M`]) at the end, so touched
///   down slower than `crash_speed` (an infeasible case's best outcome);
/// * `lost`: neither.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Survived,
    Landed,
    Lost,
    Crashed,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
    /// See [`Outcome`].
    pub outcome: Outcome,
    pub mean_position_error_m: f64,
    pub rms_position_error_m: f64,
    pub max_position_error_m: f64,
    /// Over the last min(10 s, half the run).
    pub mean_position_error_late_m: f64,
    pub final_position_error_m: f64,
    /// Largest tilt `acos(cos roll cos pitch)` before a crash, degrees (NaN if crashed at once).
    pub peak_tilt_deg: f64,
    pub crashed: bool,
    pub crashed_at_s: Option<f64>,
    /// A "steps" reference: the axis whose set point moves most (x, y, z, yaw) ...
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_axis: Option<&'static str>,
    /// ... its 10-90 % rise time, overshoot (% of the step) and 2 % settling time after the last
    /// set-point change (NaN, written as null, when it does not rise or settle).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rise_time_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overshoot_pct: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settling_time_2pct_s: Option<f64>,
    /// A rotor fault: the most altitude lost below the reference after it ...
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_altitude_loss_after_fault_m: Option<f64>,
    /// ... and the position error 5 s after it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_5s_after_fault_m: Option<f64>,
    /// The first fault's time ([`first_fault_time`]) ...
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_fault_s: Option<f64>,
    /// ... and the most altitude lost below the reference from then on (≥ 0), m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_loss_m: Option<f64>,
    /// The mean motor command over the run and the four rotors (recorded `motor_cmd[1..4]`) ...
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_motor_cmd: Option<f64>,
    /// ... and the share of communication points with a motor command at 0 or 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub saturation_share: Option<f64>,
    /// A controller reporting `detection_time` (QuadFaultTolerant): its last value when ≥ 0, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detection_time_s: Option<f64>,
}

/// The first rotor fault's time (infinite without one): a scheduled `rotor_effectiveness` input,
/// or the plant's scheduled rotor fault (`fault_rotor` > 0 at `fault_time`, default 12 s, to an
/// effectiveness `fault_effectiveness` < 1), start values as paper 000's study sets them.
pub fn rotor_fault_time(s: &Scenario) -> f64 {
    let p = &s.plant_parameters;
    let num = |k: &str, default: f64| p.get(k).and_then(serde_json::Value::as_f64).unwrap_or(default);
    let scheduled = s
        .faults
        .iter()
        .filter(|f| f.input == FaultInput::RotorEffectiveness)
        .map(|f| f.time)
        .fold(f64::INFINITY, f64::min);
    if num("fault_rotor", 0.0) > 0.0 && num("fault_effectiveness", 0.0) < 1.0 {
        scheduled.min(num("fault_time", 12.0))
    } else {
        scheduled
    }
}

/// The first fault's time in a scenario (infinite without one): any scheduled fault input, the
/// first rotor fault ([`rotor_fault_time`]), a gyro axis failure (`gyro_axis_fault` ≠ 0 at `gyro_axis_fault_time`) or a
/// gyro bias, drift or scale fault given as start values (at `gyro_fault_time`, default 0 s, as
/// `gyro_axis_fault_time`'s).
pub fn first_fault_time(s: &Scenario) -> f64 {
    let p = &s.plant_parameters;
    let num = |k: &str, default: f64| p.get(k).and_then(serde_json::Value::as_f64).unwrap_or(default);
    // Any element `name[i]` (or the scalar `name`) set to a value other than `idle`.
    let set = |name: &str, idle: f64| {
        p.iter().any(|(k, v)| {
            (k == name || k.strip_prefix(name).is_some_and(|r| r.starts_with('[')))
                && v.as_f64().is_some_and(|x| x != idle)
        })
    };
    let mut tf = s.faults.iter().map(|f| f.time).fold(rotor_fault_time(s), f64::min);
    if set("gyro_axis_fault", 0.0) {
        tf = tf.min(num("gyro_axis_fault_time", 0.0));
    }
    if set("gyro_bias", 0.0) || set("gyro_drift", 0.0) || set("gyro_scale", 1.0) {
        tf = tf.min(num("gyro_fault_time", 0.0));
    }
    tf
}

/// Step-response numbers of `y` after `t_step` for a step `y0 -> y1` (`cosim.step_metrics`):
/// (rise time, overshoot as a fraction, settling time into `band`).
fn step_metrics(t: &[f64], y: &[f64], t_step: f64, y0: f64, y1: f64, band: f64) -> (f64, f64, f64) {
    let first = t.partition_point(|&x| x < t_step - 1e-12);
    let (ts, ys) = (&t[first..], &y[first..]);
    let frac = |k: usize| (ys[k] - y0) / (y1 - y0);
    let reach = |level: f64| (0..ys.len()).find(|&k| frac(k) >= level);
    let rise = match (reach(0.1), reach(0.9)) {
        (Some(a), Some(b)) => ts[b] - ts[a],
        _ => f64::NAN,
    };
    let overshoot = (0..ys.len()).map(frac).fold(f64::NEG_INFINITY, f64::max) - 1.0;
    let settle = match (0..ys.len()).rev().find(|&k| (ys[k] - y1).abs() > band) {
        None => 0.0,
        Some(k) if k == ys.len() - 1 => f64::NAN,
        Some(k) => ts[k + 1] - t_step,
    };
    (rise, overshoot.max(0.0), settle)
}

impl Metrics {
    /// Computes the metrics from a record holding `position[1..3]`, `position_ref[1..3]`,
    /// `attitude[1..2]` and `crashed`.
    pub fn of(s: &Scenario, r: &Record) -> Option<Self> {
        let col = |n: &str| r.column(n);
        let (px, py, pz) = (col("position[1]")?, col("position[2]")?, col("position[3]")?);
        let (rx, ry, rz) = (col("position_ref[1]")?, col("position_ref[2]")?, col("position_ref[3]")?);
        let (roll, pitch, crashed) = (col("attitude[1]")?, col("attitude[2]")?, col("crashed")?);
        let n = r.time.len();
        if n == 0 {
            return None;
        }
        // Every column cut to the record's length up front: the loop below indexes them without
        // a bounds check each.
        let (time, px, py, pz) = (&r.time[..n], &px[..n], &py[..n], &pz[..n]);
        let (rx, ry, rz, roll, pitch, crashed) = (&rx[..n], &ry[..n], &rz[..n], &roll[..n], &pitch[..n], &crashed[..n]);
        let t_last = time[n - 1];
        let late_from = t_last - (t_last / 2.0).min(10.0);
        let (mut sum, mut sum_sq, mut max, mut late_sum, mut late_n) = (0.0, 0.0, 0.0_f64, 0.0, 0_usize);
        let (mut peak_tilt, mut any_flying, mut crashed_at) = (0.0_f64, false, None);
        let mut last = 0.0;
        // The tilt's cosine `c = cos(roll) cos(pitch)` only raises the peak below the smallest
        // one so far, `min_c`. With `s = roll² + pitch² ≤ 2` (so both factors below are ≥ 0):
        // `c ≥ (1 − roll²/2)(1 − pitch²/2) ≥ 1 − s/2`, and the computed c is within 4e-16 of it
        // (s's own rounding is far below that); so `s ≤ skip_s = min(2, 2 (1 − min_c)) − 4e-15`
        // proves `c > min_c` by more than the rounding: such a sample cannot move the peak and
        // its two cosines and arccosine are skipped (the others are computed as before, so the
        // peak is the same bits). Only samples tilted about as far as the peak so far are computed.
        let (mut min_c, mut skip_s) = (1.0_f64, -1.0_f64);
        for k in 0..n {
            let e = ((px[k] - rx[k]).powi(2) + (py[k] - ry[k]).powi(2) + (pz[k] - rz[k]).powi(2)).sqrt();
            sum += e;
            sum_sq += e * e;
            max = max.max(e);
            if time[k] >= late_from {
                late_sum += e;
                late_n += 1;
            }
            last = e;
            if crashed[k] != 0.0 {
                crashed_at.get_or_insert(time[k]);
            } else {
                any_flying = true;
                let s = roll[k] * roll[k] + pitch[k] * pitch[k];
                // (a NaN sample leaves the peak alone either way: f64::max drops the NaN). A level
                // sample (roll and pitch ±0, a hover before any disturbance) has c = cos 0 cos 0 = 1
                // and a tilt of 0, which moves neither the peak (≥ 0) nor `min_c` (≤ 1): skipped too.
                if s > skip_s && (roll[k] != 0.0 || pitch[k] != 0.0) {
                    let c = (roll[k].cos() * pitch[k].cos()).clamp(-1.0, 1.0);
                    peak_tilt = peak_tilt.max(c.acos().to_degrees());
                    if c < min_c {
                        min_c = c;
                        skip_s = (2.0 * (1.0 - min_c)).min(2.0) - 4e-15;
                    }
                }
            }
        }
        let mut m = Self {
            outcome: Outcome::Lost,
            mean_position_error_m: sum / n as f64,
            rms_position_error_m: (sum_sq / n as f64).sqrt(),
            max_position_error_m: max,
            mean_position_error_late_m: late_sum / late_n.max(1) as f64,
            final_position_error_m: last,
            peak_tilt_deg: if any_flying { peak_tilt } else { f64::NAN },
            crashed: crashed_at.is_some(),
            crashed_at_s: crashed_at,
            step_axis: None,
            rise_time_s: None,
            overshoot_pct: None,
            settling_time_2pct_s: None,
            max_altitude_loss_after_fault_m: None,
            error_5s_after_fault_m: None,
            first_fault_s: None,
            altitude_loss_m: None,
            mean_motor_cmd: None,
            saturation_share: None,
            detection_time_s: None,
        };
        m.step_response(s, r)?;
        m.after_fault(s, r, &[px, py, pz], rz)?;
        m.effort(r);
        m.detection_time_s = r.column("detection_time").and_then(|d| d.last().copied()).filter(|&d| d >= 0.0);
        m.outcome(s, r, pz, rz);
        Some(m)
    }

    /// The [`Outcome`] (and the first fault's time and the altitude lost after it).
    fn outcome(&mut self, s: &Scenario, r: &Record, z: &[f64], z_ref: &[f64]) {
        let tf = first_fault_time(s);
        let n = r.time.len();
        let mut band_ok = true;
        if tf.is_finite() {
            let first = r.time.partition_point(|&t| t < tf - 1e-9);
            let loss = (first..n).map(|k| z_ref[k] - z[k]).fold(0.0_f64, f64::max);
            self.first_fault_s = Some(tf);
            self.altitude_loss_m = Some(loss);
            band_ok = loss <= OUTCOME_ALTITUDE_BAND_M;
        }
        self.outcome = if self.crashed {
            Outcome::Crashed
        } else if r.stop_reason.is_empty() && band_ok && self.final_position_error_m < OUTCOME_FINAL_ERROR_M {
            Outcome::Survived
        } else if z[n - 1] < OUTCOME_GROUND_Z_M {
            Outcome::Landed
        } else {
            Outcome::Lost
        };
    }

    /// Control effort and saturation, when the record has `motor_cmd[1..4]`.
    fn effort(&mut self, r: &Record) {
        let cols: Vec<&[f64]> = (1..=4).filter_map(|i| r.column(&format!("motor_cmd[{i}]"))).collect();
        let n = r.time.len();
        let [c1, c2, c3, c4] = cols.as_slice() else { return };
        if n == 0 {
            return;
        }
        // Cut to the record's length up front (no bounds check per value); the same sums in the
        // same order.
        let cols = [&c1[..n], &c2[..n], &c3[..n], &c4[..n]];
        let (mut sum, mut saturated) = (0.0, 0_usize);
        for k in 0..n {
            let mut sat = false;
            for c in &cols {
                let x = c[k];
                sum += x;
                sat |= x <= SATURATION_TOLERANCE || x >= 1.0 - SATURATION_TOLERANCE;
            }
            saturated += usize::from(sat);
        }
        self.mean_motor_cmd = Some(sum / (4 * n) as f64);
        self.saturation_share = Some(saturated as f64 / n as f64);
    }

    /// As `studies/scenario.py`'s `step_response`.
    fn step_response(&mut self, s: &Scenario, r: &Record) -> Option<()> {
        if !matches!(s.reference, Reference::Steps { .. }) {
            return Some(());
        }
        let names = ["position_ref[1]", "position_ref[2]", "position_ref[3]", "yaw_ref"];
        let target: Vec<&[f64]> = names.iter().map(|n| r.column(n)).collect::<Option<_>>()?;
        let y: Vec<&[f64]> = ["position[1]", "position[2]", "position[3]", "attitude[3]"]
            .iter()
            .map(|n| r.column(n))
            .collect::<Option<_>>()?;
        let n = r.time.len();
        let start = [s.initial_position[0], s.initial_position[1], s.initial_position[2], 0.0];
        let moves: Vec<f64> = (0..4).map(|a| (target[a][n - 1] - start[a]).abs()).collect();
        // numpy.argmax: the first of equal maxima.
        let axis = (0..4).fold(0, |best, a| if moves[a] > moves[best] { a } else { best });
        if moves[axis] == 0.0 {
            return Some(());
        }
        let last_change = (0..n - 1).rev().find(|&k| (0..4).any(|a| target[a][k + 1] != target[a][k]));
        let (t_step, y0) = match last_change {
            Some(k) => {
                let t_step = r.time[k + 1];
                (t_step, y[axis][r.time.partition_point(|&t| t < t_step)])
            }
            None => (0.0, start[axis]),
        };
        let y1 = target[axis][n - 1];
        let (rise, overshoot, settle) = step_metrics(&r.time, y[axis], t_step, y0, y1, 0.02 * (y1 - y0).abs());
        self.step_axis = Some(["x", "y", "z", "yaw"][axis]);
        self.rise_time_s = Some(rise);
        self.overshoot_pct = Some(100.0 * overshoot);
        self.settling_time_2pct_s = Some(settle);
        Some(())
    }

    /// As `studies/scenario.py`'s `after_fault`.
    fn after_fault(&mut self, s: &Scenario, r: &Record, p: &[&[f64]; 3], z_ref: &[f64]) -> Option<()> {
        let tf = rotor_fault_time(s);
        if tf == f64::INFINITY {
            return Some(());
        }
        let first = r.time.partition_point(|&t| t < tf - 1e-9);
        if first == r.time.len() {
            return Some(());
        }
        let loss = (first..r.time.len()).map(|k| z_ref[k] - p[2][k]).fold(f64::NEG_INFINITY, f64::max);
        let refs = [r.column("position_ref[1]")?, r.column("position_ref[2]")?, z_ref];
        let k5 = r.time.partition_point(|&t| t < tf + 5.0 - 1e-9);
        let err5 = if k5 < r.time.len() {
            ((p[0][k5] - refs[0][k5]).powi(2) + (p[1][k5] - refs[1][k5]).powi(2) + (p[2][k5] - refs[2][k5]).powi(2))
                .sqrt()
        } else {
            f64::NAN
        };
        self.max_altitude_loss_after_fault_m = Some(loss.max(0.0));
        self.error_5s_after_fault_m = Some(err5);
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scenario(extra: &str) -> Scenario {
        let text = format!(
            r#"{{"name": "t", "duration": 20, "step": 0.005, "reference": {{"kind": "hold", "position": [0, 0, 10]}}{extra}}}"#
        );
        Scenario::from_slice(text.as_bytes(), "t", Path::new(".")).unwrap()
    }

    /// Every way a scenario states a fault starts the outcome's altitude band; none, no band.
    #[test]
    fn first_fault_time_of_each_way_to_state_a_fault() {
        assert_eq!(first_fault_time(&scenario("")), f64::INFINITY);
        let rotor = r#", "plant_parameters": {"fault_rotor": 1, "fault_time": 3.5}"#;
        assert_eq!(first_fault_time(&scenario(rotor)), 3.5);
        assert_eq!(rotor_fault_time(&scenario(rotor)), 3.5);
        // The plant's default fault time (12 s); an effectiveness of 1 is no fault.
        assert_eq!(first_fault_time(&scenario(r#", "plant_parameters": {"fault_rotor": 2}"#)), 12.0);
        let none = r#", "plant_parameters": {"fault_rotor": 2, "fault_effectiveness": 1}"#;
        assert_eq!(first_fault_time(&scenario(none)), f64::INFINITY);
        let axis = r#", "plant_parameters": {"gyro_axis_fault[2]": 1, "gyro_axis_fault_time": 5}"#;
        assert_eq!(first_fault_time(&scenario(axis)), 5.0);
        assert_eq!(rotor_fault_time(&scenario(axis)), f64::INFINITY);
        let bias = r#", "plant_parameters": {"gyro_bias[2]": 0.1, "gyro_fault_time": 4}"#;
        assert_eq!(first_fault_time(&scenario(bias)), 4.0);
        let healthy_scale = r#", "plant_parameters": {"gyro_scale[1]": 1, "gyro_fault_time": 4}"#;
        assert_eq!(first_fault_time(&scenario(healthy_scale)), f64::INFINITY);
    }
}
