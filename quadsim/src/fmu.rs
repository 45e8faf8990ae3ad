//! A packaged FMU loaded through the `fmi` crate's importer, and its co-simulation instances.
//!
//! Value references and types come from the FMU's own `modelDescription.xml`; nothing is
//! hard-coded. Every FMI call goes through the FMU's exported C ABI, as any importer's would.

use std::collections::HashMap;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use fmi::fmi2::Fmi2Error;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

use crate::scenario::StartValue;

/// A failure with the FMU, the call and what it answered.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuError(pub String);

impl std::fmt::Display for FmuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FmuError {}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
    /// The start value of a Real, Integer or Boolean, as a number.
    pub start: Option<f64>,
}

/// Every model variable of a parsed model description, in its order, with its type and start.
pub fn variables(import: &Fmi2Import) -> Vec<Var> {
    import
        .model_description()
        .get_model_variables()
        .map(|sv| {
            let (kind, start) = match &sv.elem {
                ScalarVariableElement::Real(r) => (Kind::Real, r.start),
                ScalarVariableElement::Integer(i) => (Kind::Integer, i.start.map(f64::from)),
                ScalarVariableElement::Boolean(b) => (Kind::Boolean, b.start.map(|b| f64::from(u8::from(b)))),
                ScalarVariableElement::String => (Kind::String, None),
                ScalarVariableElement::Enumeration => (Kind::Enumeration, None),
            };
            Var { name: sv.name.clone(), vr: sv.value_reference, kind, causality: sv.causality.clone(), start }
        })
        .collect()
}

/// One unpacked FMU: the importer (which owns the unpacked folder) and its variables in the
/// order of the model description.
pub struct Fmu {
    pub path: PathBuf,
    pub model_identifier: String,
    pub variables: Vec<Var>,
    by_name: HashMap<String, usize>,
    import: Rc<Fmi2Import>,
}

impl Fmu {
    /// Unpacks and parses an `.fmu` file.
    pub fn load(path: &Path) -> Result<Self, FmuError> {
        if !path.is_file() {
            return Err(FmuError(format!("{}: no such FMU file", path.display())));
        }
        let import = fmi::import::from_path::<Fmi2Import>(path)
            .map_err(|e| FmuError(format!("{}: cannot import: {e}", path.display())))?;
        let md = import.model_description();
        let model_identifier = md
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .ok_or_else(|| FmuError(format!("{}: no CoSimulation interface", path.display())))?;
        let variables = variables(&import);
        let by_name = variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        Ok(Self { path: path.to_path_buf(), model_identifier, variables, by_name, import: Rc::new(import) })
    }

    pub fn var(&self, name: &str) -> Result<&Var, FmuError> {
        self.by_name
            .get(name)
            .map(|&i| &self.variables[i])
            .ok_or_else(|| FmuError(format!("{}: no variable named `{name}`", self.model_identifier)))
    }

    /// Names with this causality, in model-description order.
    pub fn names(&self, causality: &Causality) -> Vec<String> {
        self.variables.iter().filter(|v| &v.causality == causality).map(|v| v.name.clone()).collect()
    }

    /// The elements `base[1]..base[n]` ordered by index, or `[base]` for a scalar (as the
    /// Python master's `Model.array`); empty when the FMU has neither.
    pub fn array(&self, base: &str) -> Vec<String> {
        let mut found: Vec<(usize, String)> = self
            .variables
            .iter()
            .filter_map(|v| {
                let rest = v.name.strip_prefix(base)?.strip_prefix('[')?.strip_suffix(']')?;
                rest.parse::<usize>().ok().map(|i| (i, v.name.clone()))
            })
            .collect();
        if found.is_empty() {
            return if self.by_name.contains_key(base) { vec![base.to_owned()] } else { Vec::new() };
        }
        found.sort();
        found.into_iter().map(|(_, n)| n).collect()
    }

    /// A start value as a number (`None` for String variables and those without a start).
    pub fn start(&self, name: &str) -> Result<Option<f64>, FmuError> {
        Ok(self.var(name)?.start)
    }

    /// `fmi2Instantiate` (Co-Simulation, not visible, logging off).
    pub fn instantiate(&self, instance_name: &str) -> Result<Slave, FmuError> {
        let instance = self
            .import
            .instantiate_cs(instance_name, false, false)
            .map_err(|e| FmuError(format!("{}: fmi2Instantiate failed: {e}", self.model_identifier)))?;
        Ok(Slave { name: format!("{} ({})", instance_name, self.model_identifier), instance, terminated: false })
    }
}

/// What `fmi2DoStep` answered, when it did not fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    Done,
    /// `fmi2Discard`: the FMU stopped (e.g. it asked to terminate); the run ends here.
    Discarded,
}

/// One co-simulation instance; dropping it calls `fmi2FreeInstance`.
pub struct Slave {
    pub name: String,
    instance: InstanceCS,
    terminated: bool,
}

fn check(name: &str, call: &str, r: Result<fmi::fmi2::Fmi2Res, Fmi2Error>) -> Result<(), FmuError> {
    r.map(|_| ()).map_err(|e| FmuError(format!("{name}: {call} answered {e}")))
}

impl Slave {
    /// setupExperiment, the parameters (in the Instantiated state), enter initialization mode,
    /// the inputs, exit initialization mode: the Python master's `Instance.initialize`.
    pub fn initialize(
        &mut self,
        fmu: &Fmu,
        parameters: &[(String, StartValue)],
        inputs: &[(String, StartValue)],
        start_time: f64,
        stop_time: f64,
    ) -> Result<(), FmuError> {
        check(
            &self.name,
            "fmi2SetupExperiment",
            Common::setup_experiment(&mut self.instance, None, start_time, Some(stop_time)),
        )?;
        self.set_values(fmu, parameters)?;
        check(&self.name, "fmi2EnterInitializationMode", Common::enter_initialization_mode(&mut self.instance))?;
        self.set_values(fmu, inputs)?;
        check(&self.name, "fmi2ExitInitializationMode", Common::exit_initialization_mode(&mut self.instance))
    }

    /// Sets values by name, typed by the model description as the Python master does
    /// (`float(x)`, `int(x)`, `bool(x)`, `str(x)`).
    pub fn set_values(&mut self, fmu: &Fmu, values: &[(String, StartValue)]) -> Result<(), FmuError> {
        for (name, value) in values {
            let var = fmu.var(name)?;
            let bad = || FmuError(format!("{}: `{name}` is {:?}, cannot take {value}", self.name, var.kind));
            let vr = [var.vr];
            match var.kind {
                Kind::Real => {
                    let x = number(value).ok_or_else(bad)?;
                    check(
                        &self.name,
                        &format!("fmi2SetReal({name})"),
                        Common::set_real(&mut self.instance, &vr, &[x]),
                    )?;
                }
                Kind::Integer | Kind::Enumeration => {
                    let x = number(value).ok_or_else(bad)?;
                    // Python's int(): truncation toward zero.
                    let i = x.trunc();
                    if !(i >= f64::from(i32::MIN) && i <= f64::from(i32::MAX)) {
                        return Err(bad());
                    }
                    let r = Common::set_integer(&mut self.instance, &vr, &[i as i32]);
                    check(&self.name, &format!("fmi2SetInteger({name})"), r)?;
                }
                Kind::Boolean => {
                    let b = match value {
                        StartValue::Bool(b) => *b,
                        v => number(v).ok_or_else(bad)? != 0.0,
                    };
                    let r = Common::set_boolean(&mut self.instance, &vr, &[i32::from(b)]);
                    check(&self.name, &format!("fmi2SetBoolean({name})"), r)?;
                }
                Kind::String => {
                    let text = match value {
                        StartValue::String(s) => s.clone(),
                        v => v.to_string(),
                    };
                    let c = CString::new(text).map_err(|_| bad())?;
                    Common::set_string(&mut self.instance, &vr, &[c])
                        .map_err(|e| FmuError(format!("{}: fmi2SetString({name}) answered {e}", self.name)))?;
                }
            }
        }
        Ok(())
    }

    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        check(&self.name, "fmi2GetReal", Common::get_real(&mut self.instance, vrs, out))
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmuError> {
        check(&self.name, "fmi2SetReal", Common::set_real(&mut self.instance, vrs, values))
    }

    pub fn get_booleans(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmuError> {
        check(&self.name, "fmi2GetBoolean", Common::get_boolean(&mut self.instance, vrs, out))
    }

    /// `fmi2DoStep(t, h, fmi2True)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, FmuError> {
        match CoSimulation::do_step(&self.instance, t, h, true) {
            Ok(_) => Ok(StepOutcome::Done),
            Err(Fmi2Error::Discard) => Ok(StepOutcome::Discarded),
            Err(e) => Err(FmuError(format!("{}: fmi2DoStep({t}, {h}) answered {e}", self.name))),
        }
    }

    /// `fmi2Terminate`, once (also after an error, ignoring what it answers then).
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        if self.terminated {
            return Ok(());
        }
        self.terminated = true;
        check(&self.name, "fmi2Terminate", Common::terminate(&mut self.instance))
    }
}

fn number(v: &StartValue) -> Option<f64> {
    match v {
        StartValue::Number(n) => n.as_f64(),
        StartValue::Bool(b) => Some(f64::from(u8::from(*b))),
        _ => None,
    }
}
