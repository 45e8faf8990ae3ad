//! Scenario files (`scenarios/*.json`, schema `scenarios/schema.json`) read with serde_json.
//!
//! The one definition of what a scenario file means. A bad file is refused with an error that
//! names the file and the field (`faults[1].index: ...`), or the line and column for text that is
//! not JSON. Everything a master needs from a scenario is computed here: the reference at each
//! communication point, the sticky fault events with their 1e-9 s tolerance, the plant start
//! values. The Python package asks for them (`quadsim expand`, `quadfmu.scenario`) instead of
//! computing them, so both runners drive the FMUs with the same bits. The schema
//! (`scenarios/schema.json`) documents the format; a test checks that it refuses what this
//! reader refuses.

#![forbid(unsafe_code)]

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// A scenario file that cannot be used; the message names the file and the field.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError(pub String);

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ScenarioError {}

/// One closed-loop run: plant + a controller FMU, a reference trajectory, a fault schedule.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<String>,
    /// Default controller FMU file name (the command line's `--controller` overrides it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    /// 1 = paper 002 (1.776 kg), 2 = paper 001 (1.2 kg).
    #[serde(default = "default_airframe")]
    pub airframe: i64,
    /// Simulated time, s.
    pub duration: f64,
    /// Communication step, s.
    pub step: f64,
    #[serde(default = "default_initial_position")]
    pub initial_position: [f64; 3],
    /// The plant's `noise_seed` (0..15).
    #[serde(default)]
    pub seed: i64,
    /// The exchange order at each communication point (quadsim only; the Python master flies
    /// `jacobi`).
    #[serde(default, skip_serializing_if = "Order::is_jacobi")]
    pub order: Order,
    #[serde(default)]
    pub noise: Noise,
    /// Further plant start values by name.
    #[serde(default)]
    pub plant_parameters: BTreeMap<String, Value>,
    /// Controller start values by name.
    #[serde(default)]
    pub controller_parameters: BTreeMap<String, Value>,
    pub reference: Reference,
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// A study's variants (label, controller, parameters merged over the file's).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compare: Vec<Variant>,
    /// The folder of the scenario file (a table reference's CSV is relative to it).
    #[serde(skip)]
    pub dir: PathBuf,
    /// A table reference's rows `[time, x, y, z, yaw]`, read when the file is loaded.
    #[serde(skip)]
    pub table: Vec<[f64; 5]>,
}

fn default_airframe() -> i64 {
    1
}

fn default_initial_position() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

/// How the FMUs exchange values at a communication point t_k.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Order {
    /// Both FMUs step from t_k on the values exchanged at t_k (the Python master's sequence).
    #[default]
    Jacobi,
    /// The controller steps first; its output at t_{k+1} drives the plant's step from t_k.
    GaussSeidel,
}

impl Order {
    pub fn is_jacobi(&self) -> bool {
        *self == Self::Jacobi
    }
}

/// Standard deviations of the plant's sensor noise (`<name>_noise_std`).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyro: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accelerometer: Option<f64>,
}

impl Noise {
    /// `(name, std)` in the order a master sets them (the file's order there; the
    /// plant does not depend on the order).
    fn entries(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        [
            ("position", self.position),
            ("velocity", self.velocity),
            ("attitude", self.attitude),
            ("gyro", self.gyro),
            ("accelerometer", self.accelerometer),
        ]
        .into_iter()
        .filter_map(|(n, v)| v.map(|v| (n, v)))
    }
}

/// One variant of a study: a controller FMU and parameters merged over the scenario's.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    pub label: String,
    pub controller: String,
    #[serde(default)]
    pub controller_parameters: BTreeMap<String, Value>,
    #[serde(default)]
    pub plant_parameters: BTreeMap<String, Value>,
}

/// The reference trajectory (`position_ref`, `yaw_ref`).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Reference {
    /// Hold one point (default: the initial position), yaw 0 unless given.
    Hold {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        position: Option<[f64; 3]>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        yaw: Option<f64>,
    },
    /// Set points that hold from their time on.
    Steps { steps: Vec<Step> },
    /// Hold `climb_to` (default `altitude`) until `start`, then the corners of a square of side
    /// `side` at `altitude`, `leg_time` seconds each, ending at the first corner.
    Square {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
        side: f64,
        leg_time: f64,
        altitude: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        climb_to: Option<f64>,
    },
    /// `x = cx + r sin(ω t + φ)`, `y = cy + r cos(ω t + φ)`, `z = cz` (paper 001's circle).
    Circle {
        radius: f64,
        omega: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        phase: Option<f64>,
        center: [f64; 3],
    },
    /// A CSV table with columns `time, x, y, z[, yaw]`, held between rows.
    Table { csv: String },
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    pub time: f64,
    pub position: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<f64>,
}

/// A plant input that takes `value` from `time` on.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    pub time: f64,
    pub input: FaultInput,
    /// Rotor (1..4) or axis (1..3) for a single value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub index: Option<i64>,
    pub value: Option<FaultValue>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultInput {
    RotorEffectiveness,
    GyroBias,
    GyroDrift,
    GyroScale,
    ForceDisturbance,
    TorqueDisturbance,
    Wind,
}

impl FaultInput {
    /// The plant input's name and its number of elements.
    pub fn name_and_len(self) -> (&'static str, usize) {
        match self {
            Self::RotorEffectiveness => ("rotor_effectiveness", 4),
            Self::GyroBias => ("gyro_bias", 3),
            Self::GyroDrift => ("gyro_drift", 3),
            Self::GyroScale => ("gyro_scale", 3),
            Self::ForceDisturbance => ("force_disturbance", 3),
            Self::TorqueDisturbance => ("torque_disturbance", 3),
            Self::Wind => ("wind", 3),
        }
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum FaultValue {
    One(f64),
    All(Vec<f64>),
}

/// A start value for a parameter: what the file said, typed when it meets the variable.
pub type StartValue = Value;

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text =
            std::fs::read(path).map_err(|e| ScenarioError(format!("{}: cannot read the file: {e}", path.display())))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_slice(&text, &path.display().to_string(), &dir)
    }

    /// Parses and checks scenario text; `origin` names it in errors, `dir` resolves a table's CSV.
    pub fn from_slice(text: &[u8], origin: &str, dir: &Path) -> Result<Self, ScenarioError> {
        // First as a plain JSON value: a syntax error is reported with its line and column,
        // before the field-by-field reading names the field.
        let value: Value = serde_json::from_slice(text).map_err(|e| {
            ScenarioError(format!(
                "{origin}: line {}, column {}: not valid JSON ({})",
                e.line(),
                e.column(),
                strip_position(&e.to_string())
            ))
        })?;
        Self::from_value(value, origin, dir)
    }

    /// [`Scenario::from_slice`] for a scenario already read as a JSON value (a campaign's case
    /// line): the same checks and messages, without writing it out and reading it again.
    pub fn from_value(value: Value, origin: &str, dir: &Path) -> Result<Self, ScenarioError> {
        let err = |field: &str, msg: &str| ScenarioError(format!("{origin}: {field}: {msg}"));
        let mut s: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." { "(top level)".to_owned() } else { path };
            err(&field, &e.into_inner().to_string())
        })?;
        s.dir = dir.to_path_buf();
        s.check(origin)?;
        if let Reference::Table { csv } = &s.reference {
            let file = s.dir.join(csv);
            s.table = read_table(&file).map_err(|m| err("reference.csv", &m))?;
        }
        Ok(s)
    }

    /// The schema's ranges and the rules it cannot express (the same as `studies/scenario.py`).
    /// JSON numbers are finite (serde_json refuses NaN, Infinity and out-of-range literals), so
    /// plain comparisons suffice.
    fn check(&self, origin: &str) -> Result<(), ScenarioError> {
        let err = |field: String, msg: String| Err(ScenarioError(format!("{origin}: {field}: {msg}")));
        if self.name.is_empty() {
            return err("name".into(), "must not be empty".into());
        }
        if ![1, 2].contains(&self.airframe) {
            return err("airframe".into(), format!("{} is not one of [1, 2]", self.airframe));
        }
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return err("duration".into(), format!("{} must be a positive number of seconds", self.duration));
        }
        if !(self.step > 0.0 && self.step <= 0.1) {
            return err("step".into(), format!("{} must be in (0, 0.1] s", self.step));
        }
        for (k, v) in self.compare.iter().enumerate() {
            if v.label.is_empty() {
                return err(format!("compare[{k}].label"), "must not be empty".into());
            }
        }
        if !(0..=15).contains(&self.seed) {
            return err("seed".into(), format!("{} is not in 0..15", self.seed));
        }
        for (name, v) in self.noise.entries() {
            if v < 0.0 {
                return err(format!("noise.{name}"), format!("{v} must be ≥ 0"));
            }
        }
        for (group, map) in
            [("plant_parameters", &self.plant_parameters), ("controller_parameters", &self.controller_parameters)]
        {
            for (k, v) in map {
                if !(v.is_number() || v.is_boolean() || v.is_string()) {
                    return err(format!("{group}.{k}"), format!("{v} is not a number, boolean or string"));
                }
            }
        }
        match &self.reference {
            Reference::Steps { steps } => {
                if steps.is_empty() {
                    return err("reference.steps".into(), "needs at least one step".into());
                }
                for (k, st) in steps.iter().enumerate() {
                    if st.time < 0.0 {
                        return err(format!("reference.steps[{k}].time"), format!("{} must be ≥ 0", st.time));
                    }
                }
            }
            Reference::Square { start, side, leg_time, .. } => {
                if let Some(start) = start
                    && *start < 0.0
                {
                    return err("reference.start".into(), format!("{start} must be ≥ 0"));
                }
                if *side <= 0.0 {
                    return err("reference.side".into(), format!("{side} must be > 0"));
                }
                if *leg_time <= 0.0 {
                    return err("reference.leg_time".into(), format!("{leg_time} must be > 0"));
                }
            }
            Reference::Circle { radius, .. } => {
                if *radius <= 0.0 {
                    return err("reference.radius".into(), format!("{radius} must be > 0"));
                }
            }
            Reference::Hold { .. } | Reference::Table { .. } => {}
        }
        for (k, f) in self.faults.iter().enumerate() {
            let (input, n) = f.input.name_and_len();
            if f.time < 0.0 {
                return err(format!("faults[{k}].time"), format!("{} must be ≥ 0", f.time));
            }
            if let Some(i) = f.index
                && !(1..=4).contains(&i)
            {
                return err(format!("faults[{k}].index"), format!("{i} is not in 1..4"));
            }
            match &f.value {
                None => return err(format!("faults[{k}].value"), "missing".into()),
                Some(FaultValue::All(v)) if v.len() != n => {
                    return err(format!("faults[{k}].value"), format!("{input} has {n} elements, got {}", v.len()));
                }
                Some(FaultValue::One(_)) if f.index.is_none() => {
                    return err(format!("faults[{k}].index"), format!("a single value needs the element (1..{n})"));
                }
                _ => {}
            }
            if f.index.unwrap_or(1) > n as i64 {
                return err(format!("faults[{k}].index"), format!("{input} has elements 1..{n}"));
            }
        }
        Ok(())
    }

    /// The scenario with one of its variants applied (its controller, its parameters winning).
    pub fn with_variant(&self, v: &Variant) -> Scenario {
        let mut s = self.clone();
        s.controller = Some(v.controller.clone());
        s.controller_parameters.extend(v.controller_parameters.clone());
        s.plant_parameters.extend(v.plant_parameters.clone());
        s.compare.clear();
        s
    }

    /// The plant's start values, in the order a master sets them: airframe, initial position,
    /// noise seed, noise standard deviations, then `plant_parameters` (which win).
    pub fn plant_start_values(&self) -> Vec<(String, StartValue)> {
        let mut out: Vec<(String, StartValue)> = vec![("airframe".into(), self.airframe.into())];
        for (k, x) in self.initial_position.iter().enumerate() {
            out.push((format!("initial_position[{}]", k + 1), (*x).into()));
        }
        out.push(("noise_seed".into(), self.seed.into()));
        for (name, v) in self.noise.entries() {
            out.push((format!("{name}_noise_std"), v.into()));
        }
        for (k, v) in &self.plant_parameters {
            out.retain(|(n, _)| n != k);
            out.push((k.clone(), v.clone()));
        }
        out
    }

    /// `(time, [(input name, value)])`, sorted by time (stable: equal times keep file order).
    pub fn fault_events(&self) -> Vec<(f64, Vec<(String, f64)>)> {
        let mut events: Vec<(f64, Vec<(String, f64)>)> = self
            .faults
            .iter()
            .map(|f| {
                let (input, _) = f.input.name_and_len();
                let values = match f.value.as_ref().expect("checked when loaded") {
                    FaultValue::All(v) => {
                        v.iter().enumerate().map(|(k, x)| (format!("{input}[{}]", k + 1), *x)).collect()
                    }
                    FaultValue::One(x) => vec![(format!("{input}[{}]", f.index.expect("checked when loaded")), *x)],
                };
                (f.time, values)
            })
            .collect();
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        events
    }

    /// The communication points a master steps through, `0, h, 2h, ...` accumulated as the
    /// closed loop does (the last step shortened to end on `duration`): [`next_step`] for each.
    pub fn time_grid(&self) -> Vec<f64> {
        let mut t = 0.0;
        let mut out = vec![t];
        while let Some(h) = next_step(t, self.duration, self.step) {
            t += h;
            out.push(t);
        }
        out
    }

    /// `[x, y, z, yaw]` of the reference at `t`. Builds the [`Trajectory`] for this one call
    /// (a steps reference sorts its set points): a loop over many `t` uses [`Self::trajectory`].
    pub fn reference_at(&self, t: f64) -> [f64; 4] {
        self.trajectory().at(t)
    }

    /// The reference, prepared once to be evaluated at any `t` without allocating.
    pub fn trajectory(&self) -> Trajectory<'_> {
        let shape = match &self.reference {
            Reference::Hold { position, yaw } => {
                let p = position.unwrap_or(self.initial_position);
                Shape::Hold([p[0], p[1], p[2], yaw.unwrap_or(0.0)])
            }
            Reference::Steps { steps } => {
                // `sorted(steps, key=time)` (stable: equal times keep file order) as rows
                // `[time, x, y, z, yaw]`, then looked up as a table.
                let mut rows: Vec<[f64; 5]> = steps
                    .iter()
                    .map(|st| [st.time, st.position[0], st.position[1], st.position[2], st.yaw.unwrap_or(0.0)])
                    .collect();
                rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
                Shape::Rows(std::borrow::Cow::Owned(rows))
            }
            Reference::Square { start, side, leg_time, altitude, climb_to } => Shape::Square {
                start: start.unwrap_or(0.0),
                side: *side,
                leg_time: *leg_time,
                altitude: *altitude,
                climb_to: climb_to.unwrap_or(*altitude),
            },
            Reference::Circle { radius, omega, phase, center } => {
                Shape::Circle { radius: *radius, omega: *omega, phase: phase.unwrap_or(0.0), center: *center }
            }
            Reference::Table { .. } => Shape::Rows(std::borrow::Cow::Borrowed(&self.table)),
        };
        let monotone = match &shape {
            Shape::Rows(rows) => rows.windows(2).all(|w| w[0][0] <= w[1][0]),
            _ => false,
        };
        Trajectory { shape, monotone }
    }
}

/// A scenario's reference, ready to evaluate ([`Scenario::trajectory`]): what the closed loop
/// asks at every communication point, without looking anything up or allocating.
#[derive(Debug, Clone)]
pub struct Trajectory<'a> {
    shape: Shape<'a>,
    /// Rows whose times never decrease (no NaN): [`Trajectory::at_forward`] may walk them.
    monotone: bool,
}

#[derive(Debug, Clone)]
enum Shape<'a> {
    Hold([f64; 4]),
    /// Rows `[time, x, y, z, yaw]` sorted by time, each holding from its time on (the first
    /// also before it): a steps reference or a table.
    Rows(std::borrow::Cow<'a, [[f64; 5]]>),
    Square {
        start: f64,
        side: f64,
        leg_time: f64,
        altitude: f64,
        climb_to: f64,
    },
    Circle {
        radius: f64,
        omega: f64,
        phase: f64,
        center: [f64; 3],
    },
}

impl Trajectory<'_> {
    /// `[x, y, z, yaw]` at `t`.
    pub fn at(&self, t: f64) -> [f64; 4] {
        match &self.shape {
            Shape::Hold(r) => *r,
            Shape::Rows(rows) => {
                // The last row with time <= t + 1e-12, else the first (numpy.searchsorted(time,
                // t + 1e-12, side="right") - 1, at least 0).
                let k = rows.partition_point(|row| row[0] <= t + 1e-12).saturating_sub(1);
                let row = rows[k];
                [row[1], row[2], row[3], row[4]]
            }
            &Shape::Square { start, side, leg_time, altitude, climb_to } => {
                if t < start {
                    return [0.0, 0.0, climb_to, 0.0];
                }
                // Leg k from start + k leg_time on; after the fourth leg, the first corner.
                let k = (((t - start) / leg_time).floor() as i64).min(4);
                let corners = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side), (0.0, 0.0)];
                let (x, y) = corners[k as usize];
                [x, y, altitude, 0.0]
            }
            &Shape::Circle { radius, omega, phase, center } => {
                let arg = omega * t + phase;
                [center[0] + radius * arg.sin(), center[1] + radius * arg.cos(), center[2], 0.0]
            }
        }
    }

    /// [`Trajectory::at`] for times that never go back (the closed loop): `row` is the row a
    /// previous call stopped at (0 at first), so a steps reference or a table walks forward
    /// from it instead of a binary search. The same row, hence the same value, as `at(t)`: the
    /// last row with time <= t + 1e-12, else the first (a table whose times are not sorted, which
    /// a file may be, takes `at`'s search).
    #[inline]
    pub fn at_forward(&self, t: f64, row: &mut usize) -> [f64; 4] {
        match &self.shape {
            Shape::Rows(rows) if self.monotone => {
                let mut k = *row;
                while k + 1 < rows.len() && rows[k + 1][0] <= t + 1e-12 {
                    k += 1;
                }
                *row = k;
                let r = rows[k];
                [r[1], r[2], r[3], r[4]]
            }
            _ => self.at(t),
        }
    }
}

/// The step from `t` toward `t_end` (`None` once there, within 1e-9 relative): `step`, or what
/// is left. The one rule of the time grid, for [`Scenario::time_grid`] and the closed loop.
pub fn next_step(t: f64, t_end: f64, step: f64) -> Option<f64> {
    let remaining = t_end - t;
    if remaining <= 1e-9 * t_end.abs().max(1.0) { None } else { Some(step.min(remaining)) }
}

/// serde_json appends " at line L column C" to its messages; the caller reports them itself.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_owned(),
        None => msg.to_owned(),
    }
}

/// Reads a reference table: a header naming `time, x, y, z` (and optionally `yaw`), then rows.
fn read_table(file: &Path) -> Result<Vec<[f64; 5]>, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| format!("{}: empty", file.display()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| names.iter().position(|c| *c == n);
    let need = |n: &str| col(n).ok_or_else(|| format!("{}: no column `{n}` in the header", file.display()));
    let (ct, cx, cy, cz) = (need("time")?, need("x")?, need("y")?, need("z")?);
    let cyaw = col("yaw");
    let mut rows = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let cell = |c: usize| -> Result<f64, String> {
            cells
                .get(c)
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or_else(|| format!("{}: line {}: column {} is not a number", file.display(), i + 1, c + 1))
        };
        let yaw = match cyaw {
            Some(c) => cell(c)?,
            None => 0.0,
        };
        rows.push([cell(ct)?, cell(cx)?, cell(cy)?, cell(cz)?, yaw]);
    }
    if rows.is_empty() {
        return Err(format!("{}: no rows", file.display()));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_slice(text.as_bytes(), "s.json", Path::new("."))
    }

    const MINIMAL: &str = r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "hold"}}"#;

    #[test]
    fn walking_the_reference_forward_gives_what_the_search_gives() {
        let text = r#"{"name": "n", "duration": 3, "step": 0.01, "reference": {"kind": "steps", "steps": [
            {"time": 1.0, "position": [1, 0, 5]}, {"time": 0.0, "position": [0, 0, 5]},
            {"time": 1.0, "position": [2, 0, 5], "yaw": 0.5}, {"time": 2.5, "position": [3, 1, 5]}]}}"#;
        let s = parse(text).unwrap();
        let r = s.trajectory();
        for probes in [s.time_grid(), vec![0.5, 1.0 - 1e-13, 1.0, 2.5 + 5e-13, 10.0]] {
            let mut row = 0;
            for t in probes {
                assert_eq!(r.at_forward(t, &mut row), r.at(t), "t = {t}");
            }
        }
    }

    #[test]
    fn the_time_grid_ends_on_the_duration_with_a_shortened_last_step() {
        // 0.1 + 0.1 = 0.2; 0.3 - 0.2 = 0.09999999999999998 is the last step, ending on 0.3 exactly.
        let s = Scenario { duration: 0.3, step: 0.1, ..parse(MINIMAL).unwrap() };
        assert_eq!(s.time_grid(), vec![0.0, 0.1, 0.2, 0.3]);
        // 0.25 s at 0.1: two full steps and one of 0.05.
        let s = Scenario { duration: 0.25, step: 0.1, ..parse(MINIMAL).unwrap() };
        let g = s.time_grid();
        assert_eq!(g.len(), 4);
        assert_eq!(*g.last().unwrap(), 0.25);
        // 1 s at 1 ms: 1001 points, the accumulated sum stopping within 1e-9 of 1.
        let g = parse(MINIMAL).map(|s| Scenario { step: 0.001, ..s }).unwrap().time_grid();
        assert_eq!(g.len(), 1001);
        assert!((g[1000] - 1.0).abs() < 1e-9, "{}", g[1000]);
    }

    #[test]
    fn defaults_are_the_python_runners() {
        let s = parse(MINIMAL).unwrap();
        assert_eq!(s.airframe, 1);
        assert_eq!(s.initial_position, [0.0, 0.0, 1.0]);
        assert_eq!(s.reference_at(3.0), [0.0, 0.0, 1.0, 0.0]);
        let names: Vec<String> = s.plant_start_values().into_iter().map(|(n, _)| n).collect();
        assert_eq!(
            names,
            ["airframe", "initial_position[1]", "initial_position[2]", "initial_position[3]", "noise_seed"]
        );
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            (r#"{"name": "n", "duration": 1, "step": 0.01}"#, "(top level): missing field `reference`"),
            (r#"{"name": "n", "duration": 1, "step": 0.5, "reference": {"kind": "hold"}}"#, "step:"),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "hold"}, "extra": 1}"#,
                "unknown field `extra`",
            ),
            (
                r#"{"name": "n", "duration": "1", "step": 0.01, "reference": {"kind": "hold"}}"#,
                "duration: invalid type",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "spiral"}}"#,
                "reference.kind: unknown variant `spiral`",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "hold"}, "faults": [{"time": 1, "input": "wind", "value": [1, 2]}]}"#,
                "faults[0].value: wind has 3 elements, got 2",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "hold"}, "faults": [{"time": 1, "input": "wind", "value": 1}]}"#,
                "faults[0].index: a single value needs the element",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "hold"}, "faults": [{"time": 1, "input": "gyro_bias", "index": 4, "value": 1}]}"#,
                "faults[0].index: gyro_bias has elements 1..3",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "hold"}, "faults": [{"time": 1, "input": "heat", "value": 1}]}"#,
                "faults[0].input: unknown variant `heat`",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "circle", "radius": 0, "omega": 1, "center": [0, 0, 1]}}"#,
                "reference.radius",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "steps", "steps": []}}"#,
                "reference.steps: needs at least one",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "table", "csv": "no-such.csv"}}"#,
                "reference.csv:",
            ),
            (
                r#"{"name": "n", "duration": 1, "step": 0.01, "seed": 16, "reference": {"kind": "hold"}}"#,
                "seed: 16 is not in 0..15",
            ),
            ("{\"name\": \"n\",\n \"duration\": 1,,}", "s.json: line 2, column 16: not valid JSON"),
        ];
        for (text, want) in cases {
            let e = parse(text).expect_err(text).to_string();
            assert!(e.starts_with("s.json: "), "{e}");
            assert!(e.contains(want), "{text}\n  gave {e}\n  wanted {want}");
        }
    }

    #[test]
    fn references_follow_their_definitions() {
        let steps = parse(
            r#"{"name": "n", "duration": 9, "step": 0.01, "reference": {"kind": "steps", "steps": [
                {"time": 5, "position": [1, 2, 3], "yaw": 0.5}, {"time": 0, "position": [0, 0, 1]}]}}"#,
        )
        .unwrap();
        assert_eq!(steps.reference_at(4.9), [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(steps.reference_at(5.0 - 1e-13), [1.0, 2.0, 3.0, 0.5]);
        let square = parse(
            r#"{"name": "n", "duration": 9, "step": 0.01, "reference": {"kind": "square", "start": 10, "side": 5, "leg_time": 8, "altitude": 10, "climb_to": 4}}"#,
        )
        .unwrap();
        assert_eq!(square.reference_at(9.0), [0.0, 0.0, 4.0, 0.0]);
        assert_eq!(square.reference_at(10.0), [0.0, 0.0, 10.0, 0.0]);
        assert_eq!(square.reference_at(18.5), [5.0, 0.0, 10.0, 0.0]);
        assert_eq!(square.reference_at(34.0), [0.0, 5.0, 10.0, 0.0]);
        assert_eq!(square.reference_at(100.0), [0.0, 0.0, 10.0, 0.0]);
        // The leg is floor((t - start) / leg_time): 0.4 / 0.1 rounds to 4.000000000000001, the
        // fourth leg done (Python's 0.4 // 0.1 would say 3.0).
        let tight = parse(
            r#"{"name": "n", "duration": 1, "step": 0.01, "reference": {"kind": "square", "side": 1, "leg_time": 0.1, "altitude": 2}}"#,
        )
        .unwrap();
        assert_eq!(tight.reference_at(0.4), [0.0, 0.0, 2.0, 0.0]);
        assert_eq!(tight.reference_at(0.25), [1.0, 1.0, 2.0, 0.0]);
        // A steps reference prepared once answers as the per-call one, equal times in file order.
        let equal = parse(
            r#"{"name": "n", "duration": 9, "step": 0.01, "reference": {"kind": "steps", "steps": [
                {"time": 2, "position": [1, 0, 1]}, {"time": 2, "position": [2, 0, 1]}, {"time": 0, "position": [0, 0, 1]}]}}"#,
        )
        .unwrap();
        let tr = equal.trajectory();
        for t in [0.0, 1.0, 2.0 - 1e-13, 2.0, 5.0] {
            assert_eq!(tr.at(t), equal.reference_at(t));
        }
        assert_eq!(tr.at(2.0), [2.0, 0.0, 1.0, 0.0]);
        assert_eq!(tr.at(1.0), [0.0, 0.0, 1.0, 0.0]);
        let circle = parse(
            r#"{"name": "n", "duration": 9, "step": 0.01, "reference": {"kind": "circle", "radius": 2, "omega": 0.5, "phase": 4, "center": [0, 0, 2]}}"#,
        )
        .unwrap();
        let r = circle.reference_at(1.0);
        assert!((r[0] - 2.0 * 4.5f64.sin()).abs() < 1e-15 && (r[1] - 2.0 * 4.5f64.cos()).abs() < 1e-15);
    }

    #[test]
    fn fault_events_are_sorted_and_expanded() {
        let s = parse(
            r#"{"name": "n", "duration": 9, "step": 0.01, "reference": {"kind": "hold"}, "faults": [
                {"time": 5, "input": "rotor_effectiveness", "index": 2, "value": 0.5},
                {"time": 1, "input": "gyro_bias", "value": [0.1, 0.2, 0.3]}]}"#,
        )
        .unwrap();
        let e = s.fault_events();
        assert_eq!(e[0].0, 1.0);
        assert_eq!(e[0].1[2], ("gyro_bias[3]".to_owned(), 0.3));
        assert_eq!(e[1].1, vec![("rotor_effectiveness[2]".to_owned(), 0.5)]);
    }
}
