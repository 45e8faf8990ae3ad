//! One loaded Mamdani rule base of a flight-control loop: two inputs (the
//! normalized error and error rate), one output (the normalized command).
//!
//! Adapted from `fmu-fuzzy-pid`'s `scheduler::RuleBase` (same serde scheme:
//! the FMU state keeps the `.fis` text and rebuilds the engine when it is
//! deserialized — in `fmi2DeSerializeFMUstate`, never in `fmi2DoStep`); it
//! differs in the shape it checks (2 inputs, 1 output instead of 2 and 3)
//! and in returning one value, so it is a separate type rather than a
//! shared one.

use std::path::{Path, PathBuf};

use fuzzy::{Engine, Fis, Mode, Options, Scratch};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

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
        if ni != 2 || no != 1 {
            return Err(format!(
                "{source}: a flight-control rule base needs 2 inputs (error, errordot) and 1 output; this one has {ni} inputs and {no} outputs"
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

    /// The crisp output for inputs clamped into the rule base's input
    /// ranges first (NaN → the lower bound). Allocation-free.
    pub fn evaluate(&mut self, e: f64, de: f64) -> f64 {
        let fis = self.engine.fis();
        let clamp = |x: f64, k: usize| {
            let [lo, hi] = fis.inputs[k].range;
            if x.is_nan() { lo } else { x.clamp(lo, hi) }
        };
        let inputs = [clamp(e, 0), clamp(de, 1)];
        let mut out = [0.0; 1];
        // Errors are impossible here: the shape was checked at load and the
        // scratch belongs to this engine; 0 if not.
        if self.engine.evaluate(&inputs, &mut out, &mut self.scratch).is_err() {
            return 0.0;
        }
        out[0]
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
