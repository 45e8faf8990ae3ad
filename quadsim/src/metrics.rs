//! The metrics of one run, defined as in `studies/scenario.py` (`metrics`): position error
//! against the reference, tilt, crash.

use serde::Serialize;

use crate::closed_loop::Record;

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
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
}

impl Metrics {
    /// Computes the metrics from a record holding `position[1..3]`, `position_ref[1..3]`,
    /// `attitude[1..2]` and `crashed`.
    pub fn of(r: &Record) -> Option<Self> {
        let col = |n: &str| r.column(n);
        let (px, py, pz) = (col("position[1]")?, col("position[2]")?, col("position[3]")?);
        let (rx, ry, rz) = (col("position_ref[1]")?, col("position_ref[2]")?, col("position_ref[3]")?);
        let (roll, pitch, crashed) = (col("attitude[1]")?, col("attitude[2]")?, col("crashed")?);
        let n = r.time.len();
        if n == 0 {
            return None;
        }
        let t_last = r.time[n - 1];
        let late_from = t_last - (t_last / 2.0).min(10.0);
        let (mut sum, mut sum_sq, mut max, mut late_sum, mut late_n) = (0.0, 0.0, 0.0_f64, 0.0, 0_usize);
        let (mut peak_tilt, mut any_flying, mut crashed_at) = (0.0_f64, false, None);
        let mut last = 0.0;
        for k in 0..n {
            let e = ((px[k] - rx[k]).powi(2) + (py[k] - ry[k]).powi(2) + (pz[k] - rz[k]).powi(2)).sqrt();
            sum += e;
            sum_sq += e * e;
            max = max.max(e);
            if r.time[k] >= late_from {
                late_sum += e;
                late_n += 1;
            }
            last = e;
            if crashed[k] != 0.0 {
                crashed_at.get_or_insert(r.time[k]);
            } else {
                any_flying = true;
                let tilt = (roll[k].cos() * pitch[k].cos()).clamp(-1.0, 1.0).acos().to_degrees();
                peak_tilt = peak_tilt.max(tilt);
            }
        }
        Some(Self {
            mean_position_error_m: sum / n as f64,
            rms_position_error_m: (sum_sq / n as f64).sqrt(),
            max_position_error_m: max,
            mean_position_error_late_m: late_sum / late_n.max(1) as f64,
            final_position_error_m: last,
            peak_tilt_deg: if any_flying { peak_tilt } else { f64::NAN },
            crashed: crashed_at.is_some(),
            crashed_at_s: crashed_at,
        })
    }
}
