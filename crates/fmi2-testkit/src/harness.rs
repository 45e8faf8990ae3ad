//! Drives a model through the same [`Instance`] logic the C boundary uses,
//! by variable name, without the C ABI: for model tests and Rust-side
//! closed loops. Every call panics with the logged reason on failure.

use std::collections::HashMap;

use fmi2_cs::instance::{Func, Incoming, Instance};
use fmi2_cs::{Causality, Context, Fmi2Status, Log, Model, VarType, Variable};

pub struct Harness<M: Model> {
    pub instance: Instance<M>,
    /// Scalar name → value reference, built once: closed-loop tests look names up at every step
    /// (a linear search over the names was most of their run time).
    names: HashMap<String, u32>,
}

impl<M: Model> Default for Harness<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// Every finite declared bound of every scalar parameter of a table, as
/// `(scalar name, value)`: the inputs of the "every value inside a declared
/// range works" test each model runs (set one, initialize, step).
pub fn parameter_bounds(table: &[Variable]) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for v in table.iter().filter(|v| v.causality == Causality::Parameter) {
        for bound in [v.min, v.max].into_iter().flatten().filter(|b| b.is_finite()) {
            for k in 0..v.len {
                out.push((v.element_name(k), bound));
            }
        }
    }
    out
}

impl<M: Model> Harness<M> {
    pub fn new() -> Self {
        Self::with_context(Context { instance_name: "test".into(), resource_dir: None })
    }

    /// A harness whose instance sees `ctx` (e.g. a resource folder).
    pub fn with_context(ctx: Context) -> Self {
        let instance = Instance::<M>::new(Log::capture(), ctx);
        let vars = &instance.core.vars;
        let names = (0..vars.len() as u32).map(|vr| (vars.name_of(vr), vr)).collect();
        Harness { instance, names }
    }

    /// Value reference of a scalar variable name such as `motor_cmd[2]`.
    pub fn vr(&self, name: &str) -> u32 {
        *self.names.get(name).unwrap_or_else(|| panic!("{} has no variable {name}", M::MODEL_IDENTIFIER))
    }

    fn last_log(&self) -> String {
        self.instance.log.captured().last().cloned().unwrap_or_default()
    }

    /// Sets a variable (Real, Integer or Boolean by its declared type);
    /// returns the status instead of panicking, for tests of refusals.
    pub fn try_set(&mut self, name: &str, value: f64) -> Fmi2Status {
        let vr = self.vr(name);
        let (row, _) = self.instance.core.vars.locate(vr).unwrap_or((0, 0));
        let (func, incoming) = match self.instance.core.vars.table()[row].ty {
            VarType::Real => (Func::SetReal, Incoming::Real(value)),
            VarType::Integer => (Func::SetInteger, Incoming::Integer(value as i32)),
            VarType::Boolean => (Func::SetBoolean, Incoming::Boolean(value != 0.0)),
            VarType::String => panic!("{name} is a String variable: use set_text"),
        };
        if let Err(s) = self.instance.check_state(func) {
            return s;
        }
        self.instance.set(func, &[vr], |_| incoming)
    }

    /// Sets a String variable; returns the status, for tests of refusals.
    pub fn try_set_text(&mut self, name: &str, value: &str) -> Fmi2Status {
        let vr = self.vr(name);
        if let Err(s) = self.instance.check_state(Func::SetString) {
            return s;
        }
        self.instance.set_text(Func::SetString, &[vr], &[value])
    }

    pub fn set_text(&mut self, name: &str, value: &str) -> &mut Self {
        let status = self.try_set_text(name, value);
        assert_eq!(status, Fmi2Status::Ok, "setting {name} = {value:?}: {}", self.last_log());
        self
    }

    pub fn get_text(&mut self, name: &str) -> String {
        let vr = self.vr(name);
        match self.instance.get_text(Func::GetString, vr) {
            Ok(text) => text.to_string_lossy().into_owned(),
            Err(_) => panic!("getting {name}: {}", self.last_log()),
        }
    }

    pub fn set(&mut self, name: &str, value: f64) -> &mut Self {
        let status = self.try_set(name, value);
        assert_eq!(status, Fmi2Status::Ok, "setting {name} = {value}: {}", self.last_log());
        self
    }

    pub fn set_all(&mut self, names_values: &[(&str, f64)]) -> &mut Self {
        for (n, v) in names_values {
            self.set(n, *v);
        }
        self
    }

    pub fn get(&self, name: &str) -> f64 {
        self.instance.core.vars.raw(self.vr(name) as usize)
    }

    /// `[name[1], …, name[N]]`.
    pub fn get_array<const N: usize>(&self, name: &str) -> [f64; N] {
        std::array::from_fn(|k| self.get(&format!("{name}[{}]", k + 1)))
    }

    pub fn set_array(&mut self, name: &str, values: &[f64]) -> &mut Self {
        for (k, v) in values.iter().enumerate() {
            self.set(&format!("{name}[{}]", k + 1), *v);
        }
        self
    }

    /// setupExperiment(start) → enter → exit initialization, returning the
    /// exit's status instead of panicking (for tests of refused set-ups).
    pub fn try_init(&mut self, start_time: f64) -> Fmi2Status {
        let i = &mut self.instance;
        assert_eq!(i.setup_experiment(None, start_time, None), Fmi2Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Fmi2Status::Ok);
        i.exit_initialization_mode()
    }

    /// The last logged message that contains `needle` ("" if none).
    pub fn last_log_containing(&self, needle: &str) -> String {
        self.log().iter().rev().find(|m| m.contains(needle)).cloned().unwrap_or_default()
    }

    /// setupExperiment(start) → enter → exit initialization.
    pub fn init(&mut self, start_time: f64) -> &mut Self {
        let i = &mut self.instance;
        assert_eq!(i.setup_experiment(None, start_time, None), Fmi2Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Fmi2Status::Ok);
        let status = i.exit_initialization_mode();
        assert_eq!(status, Fmi2Status::Ok, "initialization: {}", self.last_log());
        self
    }

    pub fn time(&self) -> f64 {
        self.instance.core.time
    }

    pub fn step(&mut self, h: f64) -> &mut Self {
        let t = self.time();
        let status = self.instance.do_step(t, h);
        assert_eq!(status, Fmi2Status::Ok, "doStep({t}, {h}): {}", self.last_log());
        // `get` reads the store directly, as a master reading every variable would see it.
        self.instance.write_state_and_derivative_rows();
        self
    }

    /// Steps with `h` until `time() >= until` (within rounding).
    pub fn run_until(&mut self, until: f64, h: f64) -> &mut Self {
        while self.time() < until - 1e-9 {
            self.step(h.min(until - self.time()));
        }
        self
    }

    /// Panics naming the first output that is not finite (`what` says
    /// which run it was).
    pub fn assert_outputs_finite(&self, what: &str) {
        for v in M::VARIABLES.iter().filter(|v| v.causality == Causality::Output) {
            for k in 0..v.len {
                let name = v.element_name(k);
                let x = self.get(&name);
                assert!(x.is_finite(), "{what}: {} output {name} = {x}", M::MODEL_IDENTIFIER);
            }
        }
    }

    pub fn model(&self) -> &M {
        &self.instance.core.model
    }

    pub fn log(&self) -> &[String] {
        self.instance.log.captured()
    }
}
