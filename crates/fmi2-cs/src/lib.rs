//! The one FMI 2.0 layer shared by every FMU of this project: Co-Simulation
//! for every model, Model Exchange for the models that offer it
//! ([`ModelExchange`]).
//!
//! A model implements [`Model`] — plain safe Rust that never sees an
//! `fmi2*` type — and its `cdylib` crate calls [`export_fmi2!`] once. This
//! crate supplies everything between the C caller and the model:
//!
//! * [`ffi`] — the `#[repr(C)]` types and the generic entry points behind
//!   every exported `fmi2*` symbol: pointer checks, the panic boundary
//!   (`catch_unwind` → `fmi2Fatal`), string conversion, the logger call.
//!   **All `unsafe` code of the project lives in that module.**
//! * [`instance`] — one FMU instance: the call-sequence state machine (a
//!   table of allowed states per function, as in modelica/Reference-FMUs),
//!   value-reference loops with type, causality and range checks, `doStep`
//!   time checks, FMU state snapshots.
//! * [`vars`] — the variable table (single source of truth for the model
//!   description) and the flat value store.
//! * [`xml`] — `modelDescription.xml` and the HTML variable table generated
//!   from the variable table.
//! * [`codec`] — the versioned, checksummed serialized FMU state.

pub mod codec;
pub mod ffi;
pub mod instance;
pub mod log;
pub mod types;
pub mod units;
pub mod vars;
pub mod xml;

pub use fmi2_derive::VariableGroup;
pub use instance::{FMI2_CS_FUNCTIONS, FMI2_FUNCTIONS};
pub use log::Log;
pub use types::Fmi2Status;
pub use vars::{Causality, OutOfRange, VarType, Variability, Variable, VariableGroup, Vars};

/// What a model tells the master about a failed step or initialization.
pub type ModelResult = Result<(), String>;

/// How many equal pieces of at most `max_piece` cover a communication step
/// of length `step` (RK4 sub-steps of the plant, sample instants of a
/// controller), refused when more than `limit`: a step of 1e6 s must not
/// hang the host for hours. `limit_name` is the parameter the user raises to
/// allow it, named in the error.
#[inline]
pub fn step_pieces(step: f64, max_piece: f64, limit: f64, limit_name: &str) -> Result<usize, String> {
    // A step no longer than one piece is one piece (the formula below gives 1 there too: the
    // ratio is at most 1 before the 1e-12 shave), without the division and `ceil` in every step.
    if step <= max_piece && limit >= 1.0 {
        return Ok(1);
    }
    pieces_of(step, max_piece, limit, limit_name)
}

#[inline(never)]
fn pieces_of(step: f64, max_piece: f64, limit: f64, limit_name: &str) -> Result<usize, String> {
    let pieces = ((step / max_piece) * (1.0 - 1e-12)).ceil().max(1.0);
    // NaN (0/0 cannot happen: step and max_piece are positive) or too many.
    if pieces.is_nan() || pieces > limit {
        return Err(format!(
            "a communication step of {step} s needs {pieces:.0} pieces of at most {max_piece} s, more than {limit_name} = {limit}; take smaller steps or raise {limit_name}"
        ));
    }
    Ok(pieces as usize)
}

/// Where an instance runs: what `fmi2Instantiate` learned, handed to the
/// model when it is created ([`Model::new`], also on `fmi2Reset`) and when
/// it initializes. The fuzzy controllers load their `.fis` rule bases from
/// `resource_dir`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Context {
    /// The instance name the master chose (for messages).
    pub instance_name: String,
    /// The unzipped FMU's `resources/` folder, from `fmuResourceLocation`;
    /// `None` when the master gave none, or a location that is not a
    /// `file:` URI on this machine (logged as a warning at instantiation).
    pub resource_dir: Option<std::path::PathBuf>,
}

/// What a model offering Model Exchange declares statically (the model
/// description's `numberOfEventIndicators`). Its continuous states are the
/// rows of its variable table that a derivative row names
/// ([`Variable::derivative`], [`vars::state_rows`]).
#[derive(Clone, Copy, Debug)]
pub struct ModelExchangeInfo {
    pub event_indicators: usize,
}

/// What one event-iteration step ([`ModelExchange::event_update`],
/// `fmi2NewDiscreteStates`) tells the master.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventUpdate {
    /// Another iteration is needed at the same time instant.
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    /// The model changed its continuous states (a reset at the event); the
    /// master reads them again with `fmi2GetContinuousStates`.
    pub values_of_continuous_states_changed: bool,
    /// The next time event, if one is scheduled.
    pub next_event_time: Option<f64>,
}

/// Model Exchange (FMI 2.0 §3) in the model's own terms. A model opts in
/// by setting [`Model::MODEL_EXCHANGE`] and returning itself from
/// [`Model::model_exchange`]; the layer does the call sequence, pointer and
/// length checks. The continuous-state vector is the model's state rows in
/// table order ([`vars::state_rows`]); the layer keeps its values in those
/// rows of the store, and reads derivatives from the derivative rows.
/// Nothing here may allocate (it runs on every integrator evaluation).
pub trait ModelExchange {
    /// The master's new continuous states (length: the number of states).
    fn set_continuous_states(&mut self, x: &[f64]);

    /// Everything at `time` for the current continuous states, discrete
    /// states and inputs: every output, the state rows and the derivative
    /// rows of `vars`, and the event indicators into `z`.
    fn evaluate(&mut self, vars: &mut Vars, time: f64, z: &mut [f64]);

    /// One step of event iteration at `time` (`fmi2NewDiscreteStates`):
    /// state events (an indicator changed sign), time events, and the
    /// first iteration after initialization. An error puts the instance in
    /// the Error state.
    fn event_update(&mut self, vars: &mut Vars, time: f64, log: &mut Log) -> Result<EventUpdate, String>;
}

/// The default experiment written into the model description.
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// A co-simulation model, in the domain's own terms.
///
/// The FMI layer owns a [`Vars`] store holding every parameter, input and
/// output; the model reads parameters and inputs from it and writes its
/// outputs into it. Internal state (integrator state, controller memory,
/// random generators) lives in the model struct itself, which must be
/// `Clone` (FMU state snapshots) and serde-serializable (serialized FMU
/// state).
pub trait Model: Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    const MODEL_IDENTIFIER: &'static str;
    const MODEL_NAME: &'static str;
    /// The GUID: by default a hash of what the model description says (identifier, name,
    /// description, every variable), computed at compile time, so it changes whenever the model
    /// description does. Override only for a test model that must claim another GUID.
    const GUID: &'static str = xml::guid_text(&Self::GUID_BYTES);
    #[doc(hidden)]
    const GUID_BYTES: [u8; 38] =
        xml::guid_bytes(&[Self::MODEL_IDENTIFIER, Self::MODEL_NAME, Self::DESCRIPTION], Self::VARIABLES);
    const DESCRIPTION: &'static str;
    const VARIABLES: &'static [Variable];
    const DEFAULT_EXPERIMENT: DefaultExperiment;

    /// The model as just instantiated (before any parameter is set).
    fn new(ctx: &Context) -> Self;

    /// Called after the master set element `element` of row `row`, before
    /// initialization ends; lets a preset parameter fill in the defaults of
    /// others ([`Vars::set_default`]). Errors are reported as `fmi2Error`.
    fn on_set(&mut self, _vars: &mut Vars, _row: usize) -> ModelResult {
        Ok(())
    }

    /// Called by `fmi2ExitInitializationMode`: validate parameters, set up
    /// the internal state at `start_time`, and write every output (masters
    /// read outputs before the first step).
    fn initialize(&mut self, vars: &mut Vars, ctx: &Context, start_time: f64, log: &mut Log) -> ModelResult;

    /// Advances from `time` by `step` (> 0) and writes the outputs at
    /// `time + step`. Must not allocate.
    fn do_step(&mut self, vars: &mut Vars, time: f64, step: f64, log: &mut Log) -> ModelResult;

    /// `Some` for a model that also offers Model Exchange (then
    /// [`Model::model_exchange`] returns the model); Co-Simulation only by
    /// default, and an instantiation for Model Exchange is refused.
    const MODEL_EXCHANGE: Option<ModelExchangeInfo> = None;

    /// The model's Model Exchange interface (see [`ModelExchange`]).
    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange> {
        None
    }

    /// Co-Simulation: writes the continuous-state and derivative rows (locals, for Model
    /// Exchange: [`Variable::state`], [`Variable::derivative`]) for the state [`Model::do_step`]
    /// reached. The layer calls it on the first read of one of those rows after a step
    /// (`fmi2GetReal`, or a state snapshot), not in every step: few Co-Simulation masters read
    /// them, and the derivative costs one more evaluation of the right-hand side. It must write
    /// nothing else (values read before it in the same `fmi2GetReal` are not read again). A model
    /// that writes them in `do_step`, or has none, keeps the default.
    fn write_state_and_derivative_rows(&mut self, _vars: &mut Vars) {}

    /// Whether the [`Model::do_step`] from `time` that just returned `Ok` may have written an
    /// output. The layer checks that every output is finite after a step only then (and after
    /// anything else that replaced the outputs, a restored state say): a model whose step often
    /// writes none (a sampled law between its sample instants) answers `false` for those, and
    /// the outputs it kept are the ones checked before. Must not answer `false` for a step that
    /// wrote one.
    fn step_wrote_outputs(&self, _time: f64) -> bool {
        true
    }
}

/// Declares a model's variable table and the plain enum that names its
/// rows, from one list: single rows, and groups of rows declared once as
/// the fields of a struct (`#[derive(VariableGroup)]`):
///
/// ```ignore
/// fmi2_cs::variables! {
///     pub enum PlantVar;
///     MotorCmd => Variable::input("motor_cmd", 4, &[0.0], "…").range(0.0, 1.0).clamped(),
///     Airframe => group airframe::Params,
/// }
/// ```
///
/// `PlantVar::TABLE` is the table; `PlantVar::MotorCmd` indexes its row in
/// [`Vars`] accessors, and a group's variant its first row
/// (`Params::read(vars, vars.vr_of(PlantVar::Airframe))`).
///
/// A table whose model starts a group's variable elsewhere than the group declares names the
/// new start values after `where`, everything else still the group's:
/// `Feedforward => group Feedforward where { "reference_feedforward" = 1.0 }`.
#[macro_export]
macro_rules! variables {
    ($vis:vis enum $name:ident; $($rows:tt)*) => {
        $crate::__variables_rows! { @rows $vis $name [] [] [0usize] $($rows)* }
    };
}

/// The row list of [`variables!`], one row or group at a time: the enum's variants with their
/// row indices, the table's parts and the running row count.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_rows {
    (@rows $vis:vis $name:ident [$($v:tt)*] [$($p:tt)*] [$n:expr] $row:ident => group $g:ty where { $($sn:literal = $sv:expr),+ $(,)? } $(, $($rest:tt)*)?) => {
        $crate::__variables_rows! { @rows $vis $name [$($v)* $row = $n,]
            [$($p)* &$crate::vars::with_starts::<{ <$g as $crate::VariableGroup>::ROWS.len() }>(
                <$g as $crate::VariableGroup>::ROWS, &[$(($sn, &[$sv])),+]),]
            [$n + <$g as $crate::VariableGroup>::ROWS.len()] $($($rest)*)? }
    };
    (@rows $vis:vis $name:ident [$($v:tt)*] [$($p:tt)*] [$n:expr] $row:ident => group $g:ty $(, $($rest:tt)*)?) => {
        $crate::__variables_rows! { @rows $vis $name [$($v)* $row = $n,] [$($p)* <$g as $crate::VariableGroup>::ROWS,]
            [$n + <$g as $crate::VariableGroup>::ROWS.len()] $($($rest)*)? }
    };
    (@rows $vis:vis $name:ident [$($v:tt)*] [$($p:tt)*] [$n:expr] $row:ident => $def:expr $(, $($rest:tt)*)?) => {
        $crate::__variables_rows! { @rows $vis $name [$($v)* $row = $n,] [$($p)* &[$def],] [$n + 1] $($($rest)*)? }
    };
    (@rows $vis:vis $name:ident [$($v:tt)*] [$($p:tt)*] [$n:expr]) => {
        /// Rows of the variable table, in value-reference order (a group's variant: its first row).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(usize)]
        $vis enum $name { $($v)* }

        impl $name {
            pub const TABLE: &'static [$crate::Variable] = &$crate::vars::concat_rows::<{ $n }>(&[$($p)*]);

            /// The value reference of the row's first element, at compile time with `const { … }`
            /// (a step path writes its outputs at fixed value references, [`Vars::put`]).
            #[allow(dead_code)]
            pub const fn vr(self) -> usize {
                $crate::vars::first_vr(Self::TABLE, self as usize)
            }
        }

        impl ::core::convert::From<$name> for usize {
            fn from(row: $name) -> usize {
                row as usize
            }
        }
    };
}

/// Exports every FMI 2.0 function (common, Co-Simulation, Model Exchange)
/// for one model type; the Model Exchange functions refuse instances that
/// were not instantiated for Model Exchange. Call it once, at the root of the model's `cdylib` crate.
///
/// Each generated symbol is a one-line forward to the generic entry point
/// in [`ffi`], which does the pointer checks, catches panics and runs the
/// call-sequence table. The only `unsafe` token the expansion carries is
/// `#[unsafe(no_mangle)]`: the names are the FMI standard's and are unique
/// in the library because the macro is called once per `cdylib`. The
/// symbols, their signatures and the states each may be called in are
/// written once, in the function table (`__fmi2_function_table!`), which
/// also generates [`instance::Func`] and [`FMI2_CS_FUNCTIONS`].
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi2_function_table!(__fmi2_exports; $model);
    };
}

/// THE table of FMI 2.0 functions (common, Co-Simulation and Model
/// Exchange, FMI 2.0.4 §2.1, §4.2 and §3.2): variant of [`instance::Func`], C symbol, the call states
/// it is allowed in (as in modelica/Reference-FMUs `fmi2Functions.c`; the
/// masks are defined in [`instance`]), C signature, and the generic entry
/// point of [`ffi`] it forwards to. It hands the whole list to `$callback`,
/// after `[$($pre)*]`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_function_table {
    ($callback:ident $(; $($pre:tt)*)?) => {
        $crate::$callback! { [$($($pre)*)?]
            GetTypesPlatform fmi2GetTypesPlatform [NO_INSTANCE] () -> *const c_char
                => get_types_platform();
            GetVersion fmi2GetVersion [NO_INSTANCE] () -> *const c_char
                => get_version();
            SetDebugLogging fmi2SetDebugLogging [ANY_BUT_FATAL]
                (c: Fmi2Component, logging_on: c_int, n: usize, categories: *const *const c_char) -> Fmi2Status
                => set_debug_logging::<M>(c, logging_on, n, categories);
            Instantiate fmi2Instantiate [NO_INSTANCE]
                (instance_name: *const c_char, fmu_type: c_int, guid: *const c_char, resource_location: *const c_char,
                 functions: *const Fmi2CallbackFunctions, visible: c_int, logging_on: c_int) -> Fmi2Component
                => instantiate::<M>(instance_name, fmu_type, guid, resource_location, functions, visible, logging_on);
            FreeInstance fmi2FreeInstance [ANY_BUT_FATAL | FATAL] (c: Fmi2Component) -> ()
                => free_instance::<M>(c);
            SetupExperiment fmi2SetupExperiment [INSTANTIATED]
                (c: Fmi2Component, tolerance_defined: c_int, tolerance: f64, start_time: f64, stop_time_defined: c_int,
                 stop_time: f64) -> Fmi2Status
                => setup_experiment::<M>(c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time);
            EnterInitializationMode fmi2EnterInitializationMode [INSTANTIATED] (c: Fmi2Component) -> Fmi2Status
                => enter_initialization_mode::<M>(c);
            ExitInitializationMode fmi2ExitInitializationMode [INIT] (c: Fmi2Component) -> Fmi2Status
                => exit_initialization_mode::<M>(c);
            Terminate fmi2Terminate [STEP_COMPLETE | STEP_FAILED | EVENT_MODE | CONTINUOUS_TIME] (c: Fmi2Component) -> Fmi2Status
                => terminate::<M>(c);
            Reset fmi2Reset [ANY_BUT_FATAL] (c: Fmi2Component) -> Fmi2Status
                => reset::<M>(c);
            GetReal fmi2GetReal [AFTER_INIT] (c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut f64) -> Fmi2Status
                => get_real::<M>(c, vr, n, value);
            GetInteger fmi2GetInteger [AFTER_INIT]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut c_int) -> Fmi2Status
                => get_integer::<M>(c, vr, n, value);
            GetBoolean fmi2GetBoolean [AFTER_INIT]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut c_int) -> Fmi2Status
                => get_boolean::<M>(c, vr, n, value);
            // As every getter (FMI 2.0.4 §4.2.4): not in Instantiated.
            GetString fmi2GetString [AFTER_INIT]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut *const c_char) -> Fmi2Status
                => get_string::<M>(c, vr, n, value);
            // Continuous-time mode: Real inputs only (checked per variable).
            SetReal fmi2SetReal [INSTANTIATED | INIT | STEP_COMPLETE | EVENT_MODE | CONTINUOUS_TIME]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *const f64) -> Fmi2Status
                => set_real::<M>(c, vr, n, value);
            SetInteger fmi2SetInteger [INSTANTIATED | INIT | STEP_COMPLETE | EVENT_MODE]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *const c_int) -> Fmi2Status
                => set_integer::<M>(c, vr, n, value);
            SetBoolean fmi2SetBoolean [INSTANTIATED | INIT | STEP_COMPLETE | EVENT_MODE]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *const c_int) -> Fmi2Status
                => set_boolean::<M>(c, vr, n, value);
            SetString fmi2SetString [INSTANTIATED | INIT | STEP_COMPLETE | EVENT_MODE]
                (c: Fmi2Component, vr: *const c_uint, n: usize, value: *const *const c_char) -> Fmi2Status
                => set_string::<M>(c, vr, n, value);
            GetFmuState fmi2GetFMUstate [ANY_BUT_FATAL] (c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status
                => get_fmu_state::<M>(c, state);
            SetFmuState fmi2SetFMUstate [ANY_BUT_FATAL] (c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status
                => set_fmu_state::<M>(c, state);
            FreeFmuState fmi2FreeFMUstate [ANY_BUT_FATAL] (c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status
                => free_fmu_state::<M>(c, state);
            SerializedFmuStateSize fmi2SerializedFMUstateSize [ANY_BUT_FATAL]
                (c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status
                => serialized_fmu_state_size::<M>(c, state, size);
            SerializeFmuState fmi2SerializeFMUstate [ANY_BUT_FATAL]
                (c: Fmi2Component, state: Fmi2FmuState, bytes: *mut c_char, size: usize) -> Fmi2Status
                => serialize_fmu_state::<M>(c, state, bytes, size);
            DeSerializeFmuState fmi2DeSerializeFMUstate [ANY_BUT_FATAL]
                (c: Fmi2Component, bytes: *const c_char, size: usize, state: *mut Fmi2FmuState) -> Fmi2Status
                => deserialize_fmu_state::<M>(c, bytes, size, state);
            GetDirectionalDerivative fmi2GetDirectionalDerivative [AFTER_INIT]
                (c: Fmi2Component, unknown: *const c_uint, n_unknown: usize, known: *const c_uint, n_known: usize,
                 dv_known: *const f64, dv_unknown: *mut f64) -> Fmi2Status
                => unsupported::<M>(c, Func::GetDirectionalDerivative);
            SetRealInputDerivatives fmi2SetRealInputDerivatives [INSTANTIATED | INIT | STEP_COMPLETE]
                (c: Fmi2Component, vr: *const c_uint, n: usize, order: *const c_int, value: *const f64) -> Fmi2Status
                => unsupported::<M>(c, Func::SetRealInputDerivatives);
            GetRealOutputDerivatives fmi2GetRealOutputDerivatives [STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR]
                (c: Fmi2Component, vr: *const c_uint, n: usize, order: *const c_int, value: *mut f64) -> Fmi2Status
                => unsupported::<M>(c, Func::GetRealOutputDerivatives);
            DoStep fmi2DoStep [STEP_COMPLETE]
                (c: Fmi2Component, current: f64, step: f64, no_set_prior: c_int) -> Fmi2Status
                => do_step::<M>(c, current, step, no_set_prior);
            // No step is ever in progress: doStep is synchronous.
            CancelStep fmi2CancelStep [NEVER] (c: Fmi2Component) -> Fmi2Status
                => unsupported::<M>(c, Func::CancelStep);
            GetStatus fmi2GetStatus [STATUS_QUERY] (c: Fmi2Component, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status
                => get_status::<M>(c, kind, value);
            GetRealStatus fmi2GetRealStatus [STATUS_QUERY] (c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status
                => get_real_status::<M>(c, kind, value);
            GetIntegerStatus fmi2GetIntegerStatus [STATUS_QUERY]
                (c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status
                => get_integer_status::<M>(c, kind, value);
            GetBooleanStatus fmi2GetBooleanStatus [STATUS_QUERY]
                (c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status
                => get_boolean_status::<M>(c, kind, value);
            GetStringStatus fmi2GetStringStatus [STATUS_QUERY]
                (c: Fmi2Component, kind: c_int, value: *mut *const c_char) -> Fmi2Status
                => get_string_status::<M>(c, kind, value);
            // ---- Model Exchange (FMI 2.0.4 §3.2; masks as Reference-FMUs)
            SetTime fmi2SetTime [ME_ONLY | EVENT_MODE | CONTINUOUS_TIME] (c: Fmi2Component, time: f64) -> Fmi2Status
                => set_time::<M>(c, time);
            SetContinuousStates fmi2SetContinuousStates [ME_ONLY | CONTINUOUS_TIME]
                (c: Fmi2Component, x: *const f64, nx: usize) -> Fmi2Status
                => set_continuous_states::<M>(c, x, nx);
            EnterEventMode fmi2EnterEventMode [ME_ONLY | EVENT_MODE | CONTINUOUS_TIME] (c: Fmi2Component) -> Fmi2Status
                => enter_event_mode::<M>(c);
            NewDiscreteStates fmi2NewDiscreteStates [ME_ONLY | EVENT_MODE]
                (c: Fmi2Component, event_info: *mut Fmi2EventInfo) -> Fmi2Status
                => new_discrete_states::<M>(c, event_info);
            EnterContinuousTimeMode fmi2EnterContinuousTimeMode [ME_ONLY | EVENT_MODE] (c: Fmi2Component) -> Fmi2Status
                => enter_continuous_time_mode::<M>(c);
            CompletedIntegratorStep fmi2CompletedIntegratorStep [ME_ONLY | CONTINUOUS_TIME]
                (c: Fmi2Component, no_set_prior: c_int, enter_event_mode: *mut c_int, terminate_simulation: *mut c_int)
                -> Fmi2Status
                => completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate_simulation);
            GetDerivatives fmi2GetDerivatives [ME_ONLY | EVENT_MODE | CONTINUOUS_TIME | TERMINATED | ERROR]
                (c: Fmi2Component, derivatives: *mut f64, nx: usize) -> Fmi2Status
                => get_derivatives::<M>(c, derivatives, nx);
            GetEventIndicators fmi2GetEventIndicators [ME_ONLY | INIT | EVENT_MODE | CONTINUOUS_TIME | TERMINATED | ERROR]
                (c: Fmi2Component, indicators: *mut f64, ni: usize) -> Fmi2Status
                => get_event_indicators::<M>(c, indicators, ni);
            GetContinuousStates fmi2GetContinuousStates [ME_ONLY | INIT | EVENT_MODE | CONTINUOUS_TIME | TERMINATED | ERROR]
                (c: Fmi2Component, x: *mut f64, nx: usize) -> Fmi2Status
                => get_continuous_states::<M>(c, x, nx);
            GetNominalsOfContinuousStates fmi2GetNominalsOfContinuousStates
                [ME_ONLY | INSTANTIATED | EVENT_MODE | CONTINUOUS_TIME | TERMINATED | ERROR]
                (c: Fmi2Component, x_nominal: *mut f64, nx: usize) -> Fmi2Status
                => get_nominals_of_continuous_states::<M>(c, x_nominal, nx);
        }
    };
}

/// Callback of the function table: the exported symbols.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_exports {
    ([$model:ty]
     $($variant:ident $cname:ident [$($states:tt)*] ($($arg:ident : $argty:ty),*) -> $ret:ty => $body:expr;)*) => {
        #[allow(non_snake_case, unused_imports, unused_variables, clippy::missing_safety_doc, clippy::unused_unit)]
        pub mod fmi2_exports {
            use super::*;
            use ::core::ffi::{c_char, c_int, c_uint};
            use $crate::ffi::*;
            type M = $model;
            $(
                #[unsafe(no_mangle)]
                pub extern "C" fn $cname($($arg: $argty),*) -> $ret {
                    $body
                }
            )*
        }
    };
}

/// Callback of the function table: [`instance::Func`], its names and
/// allowed states, and [`FMI2_CS_FUNCTIONS`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_func_enum {
    ([] $($variant:ident $cname:ident [$($states:tt)*] ($($args:tt)*) -> $ret:ty => $body:expr;)*) => {
        /// Every FMI 2.0 function, from the function table.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Func {
            $($variant),*
        }

        impl Func {
            pub const ALL: &'static [Func] = &[$(Func::$variant),*];

            /// The call states (bit mask of [`CallState`]) the function may
            /// be called in.
            pub fn allowed_states(self) -> u16 {
                match self {
                    $(Func::$variant => $($states)*),*
                }
            }

            /// The C symbol.
            pub fn name(self) -> &'static str {
                match self {
                    $(Func::$variant => stringify!($cname)),*
                }
            }
        }

        /// Every function an FMU of this layer exports (common,
        /// Co-Simulation and Model Exchange); packaging checks the built
        /// library's dynamic symbols against this list.
        pub const FMI2_FUNCTIONS: &[&str] = &[$(stringify!($cname)),*];

        /// The former name of [`FMI2_FUNCTIONS`], kept for existing callers.
        pub const FMI2_CS_FUNCTIONS: &[&str] = FMI2_FUNCTIONS;
    };
}

/// Turns an FMI resource location (`file:///C:/x`, `file:///home/a%20b/`,
/// `file:/home/x`, `file://localhost/home/x`) into a path, percent-decoded.
/// Returns `None` for other schemes or hosts.
pub fn parse_file_uri(uri: &str) -> Option<std::path::PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority follows: only empty or localhost refer to this machine.
        let slash = after.find('/')?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else if rest.starts_with('/') {
        rest
    } else {
        return None;
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let mut decoded = String::from_utf8(out).ok()?;
    // file:///C:/dir -> C:/dir on Windows-style paths.
    if decoded.len() >= 3 && decoded.as_bytes()[0] == b'/' && decoded.as_bytes()[2] == b':' {
        decoded.remove(0);
    }
    Some(std::path::PathBuf::from(decoded))
}

#[cfg(test)]
mod uri_tests {
    use super::parse_file_uri;
    use std::path::PathBuf;

    #[test]
    fn file_uris_in_the_forms_masters_send() {
        assert_eq!(parse_file_uri("file:///tmp/a%20b/resources/"), Some(PathBuf::from("/tmp/a b/resources/")));
        assert_eq!(parse_file_uri("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(parse_file_uri("file://localhost/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(parse_file_uri("file:///C:/fmu/res"), Some(PathBuf::from("C:/fmu/res")));
        assert_eq!(parse_file_uri("file://server/share"), None);
        assert_eq!(parse_file_uri("http://x/y"), None);
        assert_eq!(parse_file_uri("file:///bad%zz"), None);
    }
}

#[cfg(test)]
mod step_pieces_tests {
    use super::step_pieces;

    #[test]
    fn pieces_cover_the_step_and_the_limit_names_the_parameter() {
        assert_eq!(step_pieces(0.01, 0.001, 1e6, "max_substeps"), Ok(10));
        assert_eq!(step_pieces(0.0105, 0.001, 1e6, "max_substeps"), Ok(11));
        assert_eq!(step_pieces(1e-9, 0.001, 1e6, "max_substeps"), Ok(1));
        let err = step_pieces(1e6, 0.001, 1e6, "max_substeps").unwrap_err();
        assert!(err.contains("more than max_substeps = 1000000"), "{err}");
        assert!(step_pieces(f64::MAX, 1e-6, 1e6, "n").is_err());
    }
}
