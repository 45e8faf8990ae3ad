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

/// One communication point as the metrics read it: the plant's `position[1..3]` and
/// `attitude[1..3]`, the reference `position_ref[1..3]` and `yaw_ref` as the controller takes it,
/// `crashed`, `motor_cmd[1..4]` and `detection_time` (each read only where the scorer was told
/// the run has it).
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub position: [f64; 3],
    pub reference: [f64; 4],
    pub attitude: [f64; 3],
    pub crashed: bool,
    pub motor_cmd: [f64; 4],
    pub detection_time: f64,
}

/// The metrics of a run, accumulated one communication point at a time ([`Scorer::push`]) and
/// taken at its end ([`Scorer::finish`]): the closed loop scores as it flies, so a run that writes
/// no record keeps none (issue 26: "records only what is asked"); [`Metrics::of`] feeds a recorded
/// run through the same scorer, so both give the same bits. What it keeps per point: the position
/// error (the late window, the last min(10 s, half the run), is known only at the end) and, for a
/// "steps" reference, the four tracked signals (the step's axis and its last set-point change are
/// known only at the end).
#[derive(Debug, Clone)]
pub struct Scorer {
    n: usize,
    errors: Vec<f64>,
    /// A "steps" reference: x, y, z and yaw of every point.
    tracked: Option<[Vec<f64>; 4]>,
    /// A "steps" reference: the last point's reference ...
    target: [f64; 4],
    /// ... and the last point whose reference differs from the one before.
    last_change: Option<usize>,
    sum: f64,
    sum_sq: f64,
    max: f64,
    last: f64,
    last_z: f64,
    peak_tilt: f64,
    any_flying: bool,
    crashed_at: Option<f64>,
    min_c: f64,
    skip_s: f64,
    /// The first fault (any) and the first rotor fault, less the 1e-9 s by which a point at the
    /// fault's time counts as after it; the altitude lost after each.
    first_fault: f64,
    fault_from: f64,
    fault_loss: f64,
    rotor_from: f64,
    after_rotor_fault: bool,
    rotor_loss: f64,
    /// The first point 5 s after the rotor fault: its position error.
    rotor_5s_from: f64,
    error_5s: Option<f64>,
    /// `motor_cmd[1..4]` recorded: their sum and the points with one saturated.
    effort: Option<(f64, usize)>,
    /// `detection_time` recorded: its last value.
    detection: Option<f64>,
}

impl Scorer {
    /// A scorer for a run of `s` of about `capacity` points (reserved up front: no allocation
    /// while it stays within), with or without `motor_cmd[1..4]` and `detection_time`.
    pub fn new(s: &Scenario, capacity: usize, motor_cmd: bool, detection_time: bool) -> Self {
        let steps = matches!(s.reference, Reference::Steps { .. });
        let (first, rotor) = (first_fault_time(s), rotor_fault_time(s));
        Scorer {
            n: 0,
            errors: Vec::with_capacity(capacity),
            tracked: steps.then(|| std::array::from_fn(|_| Vec::with_capacity(capacity))),
            target: [f64::NAN; 4],
            last_change: None,
            sum: 0.0,
            sum_sq: 0.0,
            max: 0.0,
            last: 0.0,
            last_z: f64::NAN,
            peak_tilt: 0.0,
            any_flying: false,
            crashed_at: None,
            min_c: 1.0,
            skip_s: -1.0,
            first_fault: first,
            fault_from: first - 1e-9,
            fault_loss: 0.0,
            rotor_from: rotor - 1e-9,
            after_rotor_fault: false,
            rotor_loss: f64::NEG_INFINITY,
            rotor_5s_from: rotor + 5.0 - 1e-9,
            error_5s: None,
            effort: motor_cmd.then_some((0.0, 0)),
            detection: detection_time.then_some(f64::NAN),
        }
    }

    /// The point at time `t` (after every earlier one).
    #[inline]
    pub fn push(&mut self, t: f64, x: &Sample) {
        let (p, r) = (&x.position, &x.reference);
        let e = ((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2) + (p[2] - r[2]).powi(2)).sqrt();
        self.sum += e;
        self.sum_sq += e * e;
        self.max = self.max.max(e);
        self.last = e;
        self.last_z = p[2];
        self.errors.push(e);
        if x.crashed {
            self.crashed_at.get_or_insert(t);
        } else {
            self.any_flying = true;
            let [roll, pitch, _] = x.attitude;
            // The tilt's cosine `c = cos(roll) cos(pitch)` only raises the peak below the smallest
            // one so far, `min_c`. With `s = roll² + pitch² ≤ 2` (so both factors below are ≥ 0):
            // `c ≥ (1 − roll²/2)(1 − pitch²/2) ≥ 1 − s/2`, and the computed c is within 4e-16 of
            // it (s's own rounding is far below that); so `s ≤ skip_s = min(2, 2 (1 − min_c)) −
            // 4e-15` proves `c > min_c` by more than the rounding: such a sample cannot move the
            // peak and its two cosines and arccosine are skipped (the others are computed as
            // before, so the peak is the same bits). Only samples tilted about as far as the peak
            // so far are computed.
            let s = roll * roll + pitch * pitch;
            // (a NaN sample leaves the peak alone either way: f64::max drops the NaN). A level
            // sample (roll and pitch ±0, a hover before any disturbance) has c = cos 0 cos 0 = 1
            // and a tilt of 0, which moves neither the peak (≥ 0) nor `min_c` (≤ 1): skipped too.
            if s > self.skip_s && (roll != 0.0 || pitch != 0.0) {
                let c = (roll.cos() * pitch.cos()).clamp(-1.0, 1.0);
                self.peak_tilt = self.peak_tilt.max(c.acos().to_degrees());
                if c < self.min_c {
                    self.min_c = c;
                    self.skip_s = (2.0 * (1.0 - self.min_c)).min(2.0) - 4e-15;
                }
            }
        }
        // After a fault: from the first point at or after its time (`t ≥ t_fault − 1e-9`).
        let below = r[2] - p[2];
        if t >= self.fault_from {
            self.fault_loss = self.fault_loss.max(below);
        }
        if t >= self.rotor_from {
            self.after_rotor_fault = true;
            self.rotor_loss = self.rotor_loss.max(below);
            if self.error_5s.is_none() && t >= self.rotor_5s_from {
                self.error_5s = Some(e);
            }
        }
        if let Some((sum, saturated)) = &mut self.effort {
            let mut sat = false;
            for &u in &x.motor_cmd {
                *sum += u;
                // (both comparisons, no branch between them: the same answer)
                sat |= (u <= SATURATION_TOLERANCE) | (u >= 1.0 - SATURATION_TOLERANCE);
            }
            *saturated += usize::from(sat);
        }
        if let Some(d) = &mut self.detection {
            *d = x.detection_time;
        }
        if let Some(tracked) = &mut self.tracked {
            if self.n > 0 && (0..4).any(|a| r[a] != self.target[a]) {
                self.last_change = Some(self.n);
            }
            for (series, y) in tracked.iter_mut().zip([p[0], p[1], p[2], x.attitude[2]]) {
                series.push(y);
            }
            self.target = *r;
        }
        self.n += 1;
    }

    /// The metrics of the points pushed, at the times `time` (one per point); `stop_reason` as
    /// [`Record::stop_reason`]. `None` without a point.
    pub fn finish(self, s: &Scenario, time: &[f64], stop_reason: &str) -> Option<Metrics> {
        let n = self.n;
        if n == 0 || time.len() != n {
            return None;
        }
        let t_last = time[n - 1];
        let late_from = t_last - (t_last / 2.0).min(10.0);
        let (mut late_sum, mut late_n) = (0.0, 0_usize);
        for (&t, &e) in time.iter().zip(&self.errors) {
            if t >= late_from {
                late_sum += e;
                late_n += 1;
            }
        }
        let mut m = Metrics {
            outcome: Outcome::Lost,
            mean_position_error_m: self.sum / n as f64,
            rms_position_error_m: (self.sum_sq / n as f64).sqrt(),
            max_position_error_m: self.max,
            mean_position_error_late_m: late_sum / late_n.max(1) as f64,
            final_position_error_m: self.last,
            peak_tilt_deg: if self.any_flying { self.peak_tilt } else { f64::NAN },
            crashed: self.crashed_at.is_some(),
            crashed_at_s: self.crashed_at,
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
        if let Some(tracked) = &self.tracked {
            m.step_response(s, time, tracked, self.target, self.last_change);
        }
        if self.after_rotor_fault {
            m.max_altitude_loss_after_fault_m = Some(self.rotor_loss.max(0.0));
            m.error_5s_after_fault_m = Some(self.error_5s.unwrap_or(f64::NAN));
        }
        if let Some((sum, saturated)) = self.effort {
            m.mean_motor_cmd = Some(sum / (4 * n) as f64);
            m.saturation_share = Some(saturated as f64 / n as f64);
        }
        m.detection_time_s = self.detection.filter(|&d| d >= 0.0);
        // The outcome (and the first fault's time and the altitude lost after it).
        let mut band_ok = true;
        if self.first_fault.is_finite() {
            m.first_fault_s = Some(self.first_fault);
            m.altitude_loss_m = Some(self.fault_loss);
            band_ok = self.fault_loss <= OUTCOME_ALTITUDE_BAND_M;
        }
        m.outcome = if m.crashed {
            Outcome::Crashed
        } else if stop_reason.is_empty() && band_ok && m.final_position_error_m < OUTCOME_FINAL_ERROR_M {
            Outcome::Survived
        } else if self.last_z < OUTCOME_GROUND_Z_M {
            Outcome::Landed
        } else {
            Outcome::Lost
        };
        Some(m)
    }
}

impl Metrics {
    /// The metrics of a recorded run (a CSV file read back, say): the record's rows through a
    /// [`Scorer`]. It must hold `position[1..3]`, `position_ref[1..3]`, `attitude[1..2]` and
    /// `crashed` (for a "steps" reference also `attitude[3]` and `yaw_ref`); `motor_cmd[1..4]`
    /// and `detection_time` where it has them.
    pub fn of(s: &Scenario, r: &Record) -> Option<Self> {
        let col = |n: &str| r.column(n);
        let n = r.time.len();
        let p = [col("position[1]")?, col("position[2]")?, col("position[3]")?];
        let reference = [col("position_ref[1]")?, col("position_ref[2]")?, col("position_ref[3]")?];
        let (roll, pitch, crashed) = (col("attitude[1]")?, col("attitude[2]")?, col("crashed")?);
        let steps = matches!(s.reference, Reference::Steps { .. });
        let nan = vec![f64::NAN; n];
        let (yaw, yaw_ref) = match (col("attitude[3]"), col("yaw_ref")) {
            (Some(y), Some(r)) => (y, r),
            _ if steps => return None,
            (y, r) => (y.unwrap_or(&nan), r.unwrap_or(&nan)),
        };
        let cmd: Vec<&[f64]> = (1..=4).filter_map(|i| col(&format!("motor_cmd[{i}]"))).collect();
        let detection = col("detection_time");
        let mut scorer = Scorer::new(s, n, cmd.len() == 4, detection.is_some());
        for (k, &t) in r.time.iter().enumerate() {
            let cmd_k = |i: usize| cmd.get(i).map_or(f64::NAN, |c| c[k]);
            scorer.push(
                t,
                &Sample {
                    position: [p[0][k], p[1][k], p[2][k]],
                    reference: [reference[0][k], reference[1][k], reference[2][k], yaw_ref[k]],
                    attitude: [roll[k], pitch[k], yaw[k]],
                    crashed: crashed[k] != 0.0,
                    motor_cmd: [cmd_k(0), cmd_k(1), cmd_k(2), cmd_k(3)],
                    detection_time: detection.map_or(f64::NAN, |d| d[k]),
                },
            );
        }
        scorer.finish(s, &r.time, &r.stop_reason)
    }

    /// As `studies/scenario.py`'s `step_response`: the axis whose set point moves most from the
    /// start, its step after the last set-point change (`last_change`, the first point of the
    /// last reference), over the tracked signals (x, y, z, yaw) at `time`; `target` is the last
    /// reference.
    fn step_response(
        &mut self,
        s: &Scenario,
        time: &[f64],
        tracked: &[Vec<f64>; 4],
        target: [f64; 4],
        last_change: Option<usize>,
    ) {
        let start = [s.initial_position[0], s.initial_position[1], s.initial_position[2], 0.0];
        let moves: [f64; 4] = std::array::from_fn(|a| (target[a] - start[a]).abs());
        // numpy.argmax: the first of equal maxima.
        let axis = (0..4).fold(0, |best, a| if moves[a] > moves[best] { a } else { best });
        if moves[axis] == 0.0 {
            return;
        }
        let y = &tracked[axis];
        let (t_step, y0) = match last_change {
            Some(k) => {
                let t_step = time[k];
                (t_step, y[time.partition_point(|&t| t < t_step)])
            }
            None => (0.0, start[axis]),
        };
        let y1 = target[axis];
        let (rise, overshoot, settle) = step_metrics(time, y, t_step, y0, y1, 0.02 * (y1 - y0).abs());
        self.step_axis = Some(["x", "y", "z", "yaw"][axis]);
        self.rise_time_s = Some(rise);
        self.overshoot_pct = Some(100.0 * overshoot);
        self.settling_time_2pct_s = Some(settle);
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

    /// A record of five points at t = 0..4 s, scored by hand: errors 0, 3, 4, 0.5, 0 m.
    fn hand_record(crashed: [f64; 5]) -> Record {
        let names = [
            "position[1]",
            "position[2]",
            "position[3]",
            "position_ref[1]",
            "position_ref[2]",
            "position_ref[3]",
            "yaw_ref",
            "attitude[1]",
            "attitude[2]",
            "attitude[3]",
            "crashed",
            "motor_cmd[1]",
            "motor_cmd[2]",
            "motor_cmd[3]",
            "motor_cmd[4]",
            "detection_time",
        ];
        let columns: Vec<Vec<f64>> = vec![
            vec![0.0, 3.0, 0.0, 0.0, 0.0],
            vec![0.0, 0.0, 4.0, 0.0, 0.0],
            vec![10.0, 10.0, 10.0, 9.5, 10.0],
            vec![0.0; 5],
            vec![0.0; 5],
            vec![10.0; 5],
            vec![0.0; 5],
            vec![0.0, 0.1, 0.0, 0.0, 0.0],
            vec![0.0, 0.0, 0.2, 0.0, 0.0],
            vec![0.0; 5],
            crashed.to_vec(),
            vec![0.5, 0.5, 1.0, 0.5, 0.5],
            vec![0.5; 5],
            vec![0.5; 5],
            vec![0.5; 5],
            vec![-1.0, -1.0, 2.5, 2.5, 2.5],
        ];
        let names = names.iter().map(|n| (*n).to_owned()).collect();
        Record::from_columns("hand".into(), names, vec![0.0, 1.0, 2.0, 3.0, 4.0], &columns)
    }

    /// Every metric of a hold with a rotor fault at 1 s, against hand-worked numbers.
    #[test]
    fn a_hand_worked_record() {
        let s = scenario(r#", "plant_parameters": {"fault_rotor": 1, "fault_time": 1.0}"#);
        let m = Metrics::of(&s, &hand_record([0.0; 5])).unwrap();
        assert_eq!(m.mean_position_error_m, 7.5 / 5.0);
        assert_eq!(m.rms_position_error_m, (25.25_f64 / 5.0).sqrt());
        assert_eq!(m.max_position_error_m, 4.0);
        // The last min(10 s, half the run) = t >= 2 s: 4, 0.5, 0.
        assert_eq!(m.mean_position_error_late_m, 4.5 / 3.0);
        assert_eq!(m.final_position_error_m, 0.0);
        assert!((m.peak_tilt_deg - 0.2_f64.to_degrees()).abs() < 1e-12, "{}", m.peak_tilt_deg);
        assert_eq!((m.crashed, m.crashed_at_s), (false, None));
        assert_eq!(m.max_altitude_loss_after_fault_m, Some(0.5));
        assert!(m.error_5s_after_fault_m.unwrap().is_nan(), "no point 5 s after the fault");
        assert_eq!((m.first_fault_s, m.altitude_loss_m), (Some(1.0), Some(0.5)));
        assert_eq!(m.mean_motor_cmd, Some(10.5 / 20.0));
        assert_eq!(m.saturation_share, Some(0.2));
        assert_eq!(m.detection_time_s, Some(2.5));
        assert_eq!(m.outcome, Outcome::Survived);
        assert!(m.step_axis.is_none());

        // Crashed from 3 s: the peak tilt only before.
        let m = Metrics::of(&s, &hand_record([0.0, 0.0, 0.0, 1.0, 1.0])).unwrap();
        assert_eq!((m.crashed, m.crashed_at_s, m.outcome), (true, Some(3.0), Outcome::Crashed));
        // A fault 5 s later than the run: no after-fault numbers; no fault at all: no band.
        let late = scenario(r#", "plant_parameters": {"fault_rotor": 1, "fault_time": 9.0}"#);
        let m = Metrics::of(&late, &hand_record([0.0; 5])).unwrap();
        assert_eq!((m.max_altitude_loss_after_fault_m, m.altitude_loss_m), (None, Some(0.0)));
        let m = Metrics::of(&scenario(""), &hand_record([0.0; 5])).unwrap();
        assert_eq!((m.first_fault_s, m.altitude_loss_m, m.outcome), (None, None, Outcome::Survived));
    }

    /// A step of x from 0 to 1 m at 2 s: x = 0, 0, 0.5, 1.2, 1.0 m; the step from 0.5 m (x at the
    /// set-point change): rise 0 s (10 % and 90 % both first reached at 3 s), overshoot 40 %,
    /// settled into 2 % of the 0.5 m step at 4 s, 2 s after the change.
    #[test]
    fn a_hand_worked_step() {
        let text = r#"{"name": "t", "duration": 4, "step": 0.1, "initial_position": [0, 0, 10],
            "reference": {"kind": "steps", "steps": [{"time": 0, "position": [0, 0, 10]}, {"time": 2, "position": [1, 0, 10]}]}}"#;
        let s = Scenario::from_slice(text.as_bytes(), "t", Path::new(".")).unwrap();
        let mut r = hand_record([0.0; 5]);
        let mut columns: Vec<Vec<f64>> = r.columns().map(<[f64]>::to_vec).collect();
        columns[0] = vec![0.0, 0.0, 0.5, 1.2, 1.0];
        columns[1] = vec![0.0; 5];
        columns[3] = vec![0.0, 0.0, 1.0, 1.0, 1.0];
        r = Record::from_columns(r.controller, r.names, r.time, &columns);
        let m = Metrics::of(&s, &r).unwrap();
        assert_eq!(m.step_axis, Some("x"));
        assert_eq!(m.rise_time_s, Some(0.0));
        assert!((m.overshoot_pct.unwrap() - 40.0).abs() < 1e-9, "{:?}", m.overshoot_pct);
        assert_eq!(m.settling_time_2pct_s, Some(2.0));
        // Without yaw_ref a steps record cannot be scored.
        let mut r2 = r.clone();
        r2.names[6] = "other".into();
        assert!(Metrics::of(&s, &r2).is_none());
    }
}
