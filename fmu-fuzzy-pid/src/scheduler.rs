//! The fuzzy gain scheduler of paper 000 ("Fuzzy PID control", Fig. 3-4,
//! Table 2): for each scheduled loop a Mamdani system with inputs `e` and
//! `de` (five terms Z, VS, S, M, B each) and outputs ΔKp, ΔKi, ΔKd (the same
//! five terms), whose crisp outputs are added to the base PID gains.
//!
//! Choices where the paper is silent (all parameters of the FMU):
//! * **Inputs are magnitudes, normalized**: the terms Z … B are ordered
//!   magnitudes, so the rule base sees `|e| / error_scale` and
//!   `|de| / rate_scale`, clamped to its [0, 1] universe. The error rate is
//!   the measured one (−v_z for altitude, −p / −q for roll / pitch: the
//!   reference is constant between samples), not a numerical derivative
//!   of a noisy error.
//! * **Outputs** live on [0, 1]; the increment is `max_increment · y`.
//! * The rule bases ship as `.fis` files (`resources/fuzzy_pid_*.fis`,
//!   Table 2 read as ΔKp, ΔKi, ΔKd per row, triangular terms at
//!   0, 0.25, 0.5, 0.75, 1, min/max, centroid) and can be replaced by the
//!   user's own (String parameters `rule_base_*`), so a rule base tuned in
//!   MATLAB runs unchanged.

use serde::{Deserialize, Serialize};

use controller_core::LoopGains;
use controller_core::rule_base::RuleBase;

/// What a gain-scheduling rule base must be (checked when it is loaded).
pub const SHAPE: &str = "a gain-scheduling rule base needs 2 inputs (e, de) and 3 outputs (dKp, dKi, dKd)";

/// One scheduled loop: its rule base, input normalization and increment
/// ranges.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LoopScheduler {
    pub rule_base: RuleBase<3>,
    /// |e| that maps to the top of the `e` universe (m or rad).
    pub error_scale: f64,
    /// |de| that maps to the top of the `de` universe (m/s or rad/s).
    pub rate_scale: f64,
    /// ΔKp, ΔKi, ΔKd at the top of the output universe.
    pub max_increment: [f64; 3],
}

impl LoopScheduler {
    /// The scheduled gains for error `e` and error rate `de`: `base` plus
    /// the increments.
    pub fn gains(&mut self, base: LoopGains, e: f64, de: f64) -> LoopGains {
        let y = self.rule_base.evaluate(e.abs() / self.error_scale, de.abs() / self.rate_scale);
        let fis = self.rule_base.fis();
        // Map each output universe [lo, hi] onto [0, max_increment].
        let inc: [f64; 3] = std::array::from_fn(|k| {
            let [lo, hi] = fis.outputs[k].range;
            let unit = if hi > lo { (y[k] - lo) / (hi - lo) } else { 0.0 };
            self.max_increment[k] * unit
        });
        LoopGains { kp: base.kp + inc[0], ki: base.ki + inc[1], kd: base.kd + inc[2] }
    }
}
