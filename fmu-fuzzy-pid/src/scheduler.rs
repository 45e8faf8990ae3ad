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

use std::path::{Path, PathBuf};

use fuzzy::{Engine, Fis, Mode, Options, Scratch};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use controller_core::LoopGains;

/// A loaded rule base: the engine with its scratch memory, and the `.fis`
/// text it was built from. The FMU state serializes the text and rebuilds
/// the engine when it is deserialized (in `fmi2DeSerializeFMUstate`, never
/// in `fmi2DoStep`), so a restored state evaluates exactly like the saved one.
#[derive(Clone, Debug)]
pub struct RuleBase {
    /// Where it was read from (for messages).
    pub source: String,
    text: String,
    mode: Mode,
    points: usize,
    engine: Engine,
    scratch: Scratch,
}

fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Exact => "exact",
        Mode::Matlab => "matlab",
        Mode::Octave => "octave",
    }
}

impl RuleBase {
    /// Parses and prepares a rule base from `.fis` text; the error names
    /// the file and the line (the engine's parse errors do).
    pub fn from_text(source: &str, text: &str, mode: Mode, points: usize) -> Result<Self, String> {
        let fis = Fis::from_fis_str(text, source).map_err(|e| e.to_string())?;
        let (ni, no) = (fis.inputs.len(), fis.outputs.len());
        if ni != 2 || no != 3 {
            return Err(format!(
                "{source}: a gain-scheduling rule base needs 2 inputs (e, de) and 3 outputs (dKp, dKi, dKd); this one has {ni} inputs and {no} outputs"
            ));
        }
        let engine =
            Engine::new(fis, Options { mode, points, ..Options::default() }).map_err(|e| format!("{source}: {e}"))?;
        let scratch = engine.scratch();
        Ok(RuleBase { source: source.to_string(), text: text.to_string(), mode, points, engine, scratch })
    }

    /// Reads a rule base file.
    pub fn load(path: &Path, mode: Mode, points: usize) -> Result<Self, String> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read rule base {shown}: {e}"))?;
        Self::from_text(&shown, &text, mode, points)
    }

    /// `[ΔKp, ΔKi, ΔKd]` in the rule base's output units for inputs that are
    /// clamped into its input ranges first. Allocation-free.
    pub fn evaluate(&mut self, e: f64, de: f64) -> [f64; 3] {
        let fis = self.engine.fis();
        let clamp = |x: f64, k: usize| {
            let [lo, hi] = fis.inputs[k].range;
            if x.is_nan() { lo } else { x.clamp(lo, hi) }
        };
        let inputs = [clamp(e, 0), clamp(de, 1)];
        let mut out = [0.0; 3];
        // Errors are impossible here: 2 inputs and 3 outputs were checked at
        // load and the scratch belongs to this engine; keep zeros if not.
        if self.engine.evaluate(&inputs, &mut out, &mut self.scratch).is_err() {
            return [0.0; 3];
        }
        out
    }
}

impl Serialize for RuleBase {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (&self.source, &self.text, mode_name(self.mode), self.points).serialize(s)
    }
}

impl<'de> Deserialize<'de> for RuleBase {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (source, text, mode, points) = <(String, String, String, usize)>::deserialize(d)?;
        let mode = Mode::from_name(&mode).ok_or_else(|| serde::de::Error::custom(format!("unknown mode {mode}")))?;
        RuleBase::from_text(&source, &text, mode, points).map_err(serde::de::Error::custom)
    }
}

/// One scheduled loop: its rule base, input normalization and increment
/// ranges.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LoopScheduler {
    pub rule_base: RuleBase,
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
        let fis = self.rule_base.engine.fis();
        // Map each output universe [lo, hi] onto [0, max_increment].
        let inc: [f64; 3] = std::array::from_fn(|k| {
            let [lo, hi] = fis.outputs[k].range;
            let unit = if hi > lo { (y[k] - lo) / (hi - lo) } else { 0.0 };
            self.max_increment[k] * unit
        });
        LoopGains { kp: base.kp + inc[0], ki: base.ki + inc[1], kd: base.kd + inc[2] }
    }
}

/// Where a `rule_base_*` String parameter points: empty = the shipped file
/// `default_name` in the FMU's resources; a relative path is taken inside
/// the resources folder; an absolute path as it is.
pub fn resolve(
    value: &str,
    default_name: &str,
    resource_dir: Option<&Path>,
    parameter: &str,
) -> Result<PathBuf, String> {
    let name = if value.is_empty() { default_name } else { value };
    let path = Path::new(name);
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    match resource_dir {
        Some(dir) => Ok(dir.join(path)),
        None => Err(format!(
            "{parameter} = {name:?} is relative, but the master gave no resource location; set {parameter} to an absolute path"
        )),
    }
}
