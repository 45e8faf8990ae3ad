//! One FMU instance: the call-sequence state machine, value-reference loops,
//! `doStep` and the Model Exchange calls, in safe Rust. [`crate::ffi`] turns C arguments into the
//! slices and values these methods take.

use crate::log::Log;
use crate::types::Fmi2Status as Status;
use crate::vars::{Causality, OutOfRange, VarType, Variability, Vars};
use crate::{Context, EventUpdate, Model};

/// The FMI 2.0 call states (Co-Simulation FMI 2.0.4 §4.2.4, Model Exchange
/// §3.2.3), as bits so that each function's allowed states are one mask.
/// (The values are stored in serialized FMU states: never renumber.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u16)]
pub enum CallState {
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    StepComplete = 1 << 3,
    StepFailed = 1 << 5,
    Terminated = 1 << 7,
    Error = 1 << 8,
    Fatal = 1 << 9,
    /// Model Exchange: discrete states may change (event iteration).
    EventMode = 1 << 10,
    /// Model Exchange: the master integrates the continuous states.
    ContinuousTimeMode = 1 << 11,
}

impl CallState {
    /// Every state, in bit order.
    pub const ALL: [CallState; 9] = {
        use CallState::*;
        [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
            Fatal,
            EventMode,
            ContinuousTimeMode,
        ]
    };

    pub fn from_bits(bits: u16) -> Option<Self> {
        Self::ALL.into_iter().find(|s| *s as u16 == bits)
    }
}

const INSTANTIATED: u16 = CallState::Instantiated as u16;
const INIT: u16 = CallState::InitializationMode as u16;
const STEP_COMPLETE: u16 = CallState::StepComplete as u16;
const STEP_FAILED: u16 = CallState::StepFailed as u16;
const TERMINATED: u16 = CallState::Terminated as u16;
const ERROR: u16 = CallState::Error as u16;
const FATAL: u16 = CallState::Fatal as u16;
const EVENT_MODE: u16 = CallState::EventMode as u16;
const CONTINUOUS_TIME: u16 = CallState::ContinuousTimeMode as u16;
const ANY_BUT_FATAL: u16 =
    INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR | EVENT_MODE | CONTINUOUS_TIME;
const AFTER_INIT: u16 = INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR | EVENT_MODE | CONTINUOUS_TIME;
/// Not a state: marks the Model Exchange functions, refused for an instance
/// instantiated for Co-Simulation (whatever its state).
const ME_ONLY: u16 = 1 << 15;

/// Functions that run without an instance (no state check).
const NO_INSTANCE: u16 = 0;
/// Functions never allowed (fmi2CancelStep: no step is ever pending).
const NEVER: u16 = 0;
const STATUS_QUERY: u16 = STEP_COMPLETE | STEP_FAILED | TERMINATED;

crate::__fmi2_function_table!(__fmi2_func_enum);

/// Everything an FMU state snapshot holds: the whole simulation state,
/// without the logger and the instance's identity.
#[derive(Clone, Debug)]
pub struct Core<M: Model> {
    pub state: CallState,
    pub vars: Vars,
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl<M: Model> Core<M> {
    pub fn new(ctx: &Context) -> Self {
        Core {
            state: CallState::Instantiated,
            vars: Vars::new(M::VARIABLES),
            model: M::new(ctx),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
        }
    }

    /// Copies `other` into `self` reusing `self`'s buffers.
    pub fn copy_from(&mut self, other: &Self) {
        self.state = other.state;
        self.vars.copy_from(&other.vars);
        self.model.clone_from(&other.model);
        self.time = other.time;
        self.start_time = other.start_time;
        self.stop_time = other.stop_time;
    }
}

/// Tolerance on the communication point: the master's `t + h` and ours are
/// the same floating-point sum when it steps as FMI intends; masters that
/// compute `t = n h` differ by rounding only.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// A value handed to `fmi2Set*`, before it is checked against its variable.
#[derive(Clone, Copy)]
pub enum Incoming {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// What the value-reference loops need of one value reference, flat: one load per value
/// instead of a row lookup and five fields of the row. A value that passes these checks is
/// one the full check ([`Instance::check_set`]'s slow path) would store unchanged; anything
/// else takes the full check, which gives the answer and the log line.
#[derive(Clone, Copy, Debug)]
struct Access {
    /// `min` and `max`, ±`f64::MAX` where the variable has none: `lo <= x <= hi` also refuses
    /// NaN and ±∞, so one comparison pair is the whole finiteness and range check.
    lo: f64,
    hi: f64,
    /// `set_states` for a Real variable, 0 for the others: the Real fast path's type and
    /// state check in one mask test.
    real_set_states: u16,
    /// A Real variable that is not a lazily written state or derivative row: the Real read
    /// fast path's type check.
    real_plain: bool,
    ty: VarType,
    /// An element of a continuous-state or derivative row: written lazily after a step
    /// ([`Model::write_state_and_derivative_rows`]).
    lazy: bool,
    /// The call states in which this variable may be set (by causality, variability and
    /// the continuous-time-mode rule), as a mask of [`CallState`] bits.
    set_states: u16,
}

/// [`Access::lo`], [`Access::hi`] and [`Access::real_set_states`] of one value reference: the
/// whole test of `fmi2SetReal`'s fast path, 24 bytes.
#[derive(Clone, Copy, Debug)]
struct RealSet {
    lo: f64,
    hi: f64,
    states: u16,
}

/// Why a variable of this causality and variability cannot be set in `state`, if it cannot
/// (FMI 2.0.4 §2.2.7 and §3.2.3, Table 'Variability × causality').
fn not_settable(causality: Causality, variability: Variability, state: CallState) -> Option<&'static str> {
    match causality {
        Causality::Output => return Some("is an output and cannot be set"),
        Causality::Parameter => {
            let before_run = matches!(state, CallState::Instantiated | CallState::InitializationMode);
            if !before_run && variability != Variability::Tunable {
                return Some("is a fixed parameter; set it before fmi2ExitInitializationMode");
            }
        }
        Causality::Input => {}
        Causality::Local => return Some("is a local variable (a state or derivative) and cannot be set"),
    }
    if state == CallState::ContinuousTimeMode
        && !(causality == Causality::Input && variability == Variability::Continuous)
    {
        return Some("only continuous inputs may be set in continuous-time mode");
    }
    None
}

/// The most values [`Instance::set_reals`] sets in one pass in step-complete mode (the replaced
/// values are kept on the stack, 192 bytes); a longer call checks all, then stores. Every controller's input call of
/// this project's runners fits.
const SET_UNDO: usize = 24;

/// The most values [`Instance::set_reals_plain`] checks all before it stores any (no undo list:
/// a short call is cheaper read twice than with the replaced values kept).
const SET_CHECK_FIRST: usize = 8;

/// The fewest value references [`consecutive`] takes: a shorter call is cheaper value by value
/// (its check of the references is vectorized 8 at a time, and the slices have a fixed cost).
const RUN_MIN: usize = 8;

/// `vrs[0]..vrs[0] + vrs.len()` if `vrs` is that range (value references declared together, as
/// a master passes an array's or a connection's), at least [`RUN_MIN`] long, and it ends at or
/// below `n`. Without an early exit, so that it compiles to a few vector operations for the whole
/// slice.
#[inline]
fn consecutive(vrs: &[u32], n: usize) -> Option<std::ops::Range<usize>> {
    if vrs.len() < RUN_MIN {
        return None;
    }
    let (&first, &last) = (vrs.first()?, vrs.last()?);
    // The ends first: most calls that are not a run are refused without reading the rest.
    if last.wrapping_sub(first) as usize != vrs.len() - 1 {
        return None;
    }
    // (`k as u32` wraps only for a slice longer than any store, which `end <= n` refuses.)
    let gaps = vrs.iter().enumerate().fold(0, |acc, (k, &vr)| acc | (vr ^ first.wrapping_add(k as u32)));
    let start = first as usize;
    let end = start + vrs.len();
    (gaps == 0 && end <= n).then_some(start..end)
}

/// Whether every value is finite, by a finite sum (NaN and ±∞ propagate through it; a sum that
/// overflows from finite values says no, and the caller's slower path answers): four independent
/// sums, two vector additions per four values, so that the additions are not one chain of
/// dependent ones (~4 cycles each; one sum of the 19 values of a controller's call was a visible
/// share of the closed loop's time). The last four values start the sums (for four or more): the
/// fours before them are added to them, so the values of an incomplete four are in the sum with
/// no loop of their own, some of them twice (which changes nothing of what the test says).
/// Fewer than four: one test per value.
#[inline(always)]
fn all_finite(values: &[f64]) -> bool {
    let Some(&last) = values.last_chunk::<4>() else { return values.iter().fold(true, |ok, &x| ok & x.is_finite()) };
    let mut sums = last;
    for c in values.as_chunks::<4>().0 {
        sums[0] += c[0];
        sums[1] += c[1];
        sums[2] += c[2];
        sums[3] += c[3];
    }
    ((sums[0] + sums[2]) + (sums[1] + sums[3])).is_finite()
}

/// `dst[k] = src[k]` for every `k` of both: a short copy of the step lane, inline rather than a
/// call of `memcpy`. For equal lengths of four or more, four at a time and then the last four
/// (which may copy a few values twice: no loop for the rest); else one by one. Panic-free: no
/// length to assert, the last fours taken with `last_chunk`.
#[inline(always)]
fn copy(dst: &mut [f64], src: &[f64]) {
    if dst.len() != src.len() || src.len() < 4 {
        for (d, &x) in dst.iter_mut().zip(src) {
            *d = x;
        }
        return;
    }
    for (d, s) in dst.as_chunks_mut::<4>().0.iter_mut().zip(src.as_chunks::<4>().0) {
        *d = *s;
    }
    if let (Some(d), Some(s)) = (dst.last_chunk_mut::<4>(), src.last_chunk::<4>()) {
        *d = *s;
    }
}

/// For each value reference and one past the last: how many rows before it `counted` is true of.
fn prefix_counts(access: &[Access], counted: impl Fn(&Access) -> bool) -> Box<[u32]> {
    std::iter::once(0)
        .chain(access.iter().scan(0_u32, |n, a| {
            *n += u32::from(counted(a));
            Some(*n)
        }))
        .collect()
}

/// Runs of consecutive value references, `[start, end)`.
type Runs = Box<[(usize, usize)]>;

/// The [`Access`] row of every value reference, and the runs of consecutive output value
/// references (the finiteness check after each step reads them as slices).
fn access_table(vars: &Vars) -> (Box<[Access]>, Runs) {
    let lazy: std::collections::HashSet<u32> = vars.state_vrs().iter().chain(vars.derivative_vrs()).copied().collect();
    let access = (0..vars.len() as u32)
        .map(|vr| {
            let (row, _) = vars.locate(vr).unwrap_or((0, 0));
            let var = &vars.table()[row];
            let set_states = CallState::ALL
                .iter()
                .filter(|&&s| not_settable(var.causality, var.variability, s).is_none())
                .fold(0, |mask, &s| mask | s as u16);
            let lazy = lazy.contains(&vr);
            Access {
                lo: var.min.unwrap_or(f64::NEG_INFINITY).max(-f64::MAX),
                hi: var.max.unwrap_or(f64::INFINITY).min(f64::MAX),
                ty: var.ty,
                lazy,
                set_states,
                real_set_states: if var.ty == VarType::Real { set_states } else { 0 },
                real_plain: var.ty == VarType::Real && !lazy,
            }
        })
        .collect();
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &vr in vars.output_vrs() {
        let vr = vr as usize;
        match runs.last_mut() {
            Some((_, end)) if *end == vr => *end += 1,
            _ => runs.push((vr, vr + 1)),
        }
    }
    (access, runs.into_boxed_slice())
}

pub struct Instance<M: Model> {
    pub log: Log,
    pub core: Core<M>,
    pub ctx: Context,
    /// In initialization mode: whether the outputs in the store were
    /// computed from the current parameters (see [`Instance::get`]).
    outputs_current: bool,
    /// Instantiated with `fmuType = fmi2ModelExchange`.
    pub model_exchange: bool,
    /// Model Exchange: time, states or inputs changed since the last
    /// [`crate::ModelExchange::evaluate`].
    stale: bool,
    /// Model Exchange: the event indicators of the last evaluation.
    indicators: Vec<f64>,
    /// Per value reference: what the set and get loops check (fixed by the table).
    access: Box<[Access]>,
    /// Consecutive output value references `[start, end)`.
    output_runs: Runs,
    /// Per value reference: 0 where [`Access::real_plain`], NaN elsewhere. The read fast path's
    /// one test per value: `x · plain_zero` is ±0 for a plain Real with a finite value and NaN
    /// for anything else, so one sum of them says whether every value read is both.
    plain_zero: Box<[f64]>,
    /// Per value reference: a Boolean variable (never a lazily written row), dense (the Boolean
    /// read fast path's one test).
    boolean: Box<[bool]>,
    /// Per value reference: what the Real write fast path tests, compact.
    real_set: Box<[RealSet]>,
    /// Per value reference: [`RealSet::lo`] and [`RealSet::hi`] of a Real variable settable in
    /// step-complete mode (where a Co-Simulation master sets its inputs), NaN for any other (NaN
    /// fails both comparisons): there, the whole test of the write fast path is the comparison
    /// pair, two loads by value reference.
    step_lo: Box<[f64]>,
    step_hi: Box<[f64]>,
    /// Per value reference `vr` (and one past the last): how many value references below `vr`
    /// are not a Real input settable in step-complete mode without bounds, so that a run of
    /// value references is all such inputs when the counts at its ends are equal.
    step_bounded_before: Box<[u32]>,
    /// Co-Simulation: a step ended since the state and derivative rows were last written.
    local_rows_pending: bool,
    /// The outputs in the store passed the finiteness check after a step, and nothing but the
    /// model's steps has written them since (see [`Model::step_wrote_outputs`]).
    outputs_checked: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(log: Log, ctx: Context) -> Self {
        let core = Core::new(&ctx);
        let (access, output_runs) = access_table(&core.vars);
        let plain_zero = access.iter().map(|a| if a.real_plain { 0.0 } else { f64::NAN }).collect();
        let boolean = access.iter().map(|a| a.ty == VarType::Boolean && !a.lazy).collect();
        let real_set = access.iter().map(|a| RealSet { lo: a.lo, hi: a.hi, states: a.real_set_states }).collect();
        let in_step = |a: &Access| a.real_set_states & CallState::StepComplete as u16 != 0;
        let step_lo = access.iter().map(|a| if in_step(a) { a.lo } else { f64::NAN }).collect();
        let step_hi = access.iter().map(|a| if in_step(a) { a.hi } else { f64::NAN }).collect();
        let free = |a: &Access| in_step(a) && a.lo == -f64::MAX && a.hi == f64::MAX;
        let step_bounded_before = prefix_counts(&access, |a| !free(a));
        Instance {
            log,
            core,
            ctx,
            outputs_current: false,
            model_exchange: false,
            stale: true,
            indicators: Vec::new(),
            access,
            output_runs,
            plain_zero,
            boolean,
            real_set,
            step_lo,
            step_hi,
            step_bounded_before,
            local_rows_pending: false,
            outputs_checked: false,
        }
    }

    /// An instance for Model Exchange (only for a model whose
    /// [`Model::MODEL_EXCHANGE`] is `Some`).
    pub fn new_model_exchange(log: Log, ctx: Context) -> Self {
        let ni = M::MODEL_EXCHANGE.map_or(0, |me| me.event_indicators);
        Instance { model_exchange: true, indicators: vec![0.0; ni], ..Self::new(log, ctx) }
    }

    /// FMI 2.0.4 §4.2.4: in initialization mode a master may read outputs
    /// (libcosim and fmpy.ssp do, to pass them on before the first step),
    /// and they must be the initial values the current parameters give --
    /// not zeros. They are computed here, on the first read after a change,
    /// by a trial initialization of a copy of the model (events it logs are
    /// not repeated: logging is muted for it); `fmi2ExitInitializationMode`
    /// initializes for real.
    fn refresh_initial_outputs(&mut self) {
        if self.core.state != CallState::InitializationMode || self.outputs_current {
            return;
        }
        let mut trial = self.core.model.clone();
        let muted = self.log.mute();
        let result = trial.initialize(&mut self.core.vars, &self.ctx, self.core.start_time, &mut self.log);
        self.log.unmute(muted);
        if let Err(message) = result {
            self.log.warning(format_args!(
                "initial outputs requested in initialization mode could not be computed yet: {message}"
            ));
        }
        self.outputs_current = true;
    }

    /// The call-sequence check every function runs first.
    #[inline]
    pub fn check_state(&mut self, func: Func) -> Result<(), Status> {
        let allowed = func.allowed_states();
        // The common case inline: a function allowed in this state (and not Model Exchange only).
        if allowed & ME_ONLY == 0 && allowed & self.core.state as u16 != 0 {
            return Ok(());
        }
        self.check_state_in_full(func)
    }

    /// Whether the entry of `func` would pass straight to its body: call logging off (no
    /// `logCalls` line to write) and a state `func` is allowed in (as [`Instance::check_state`]
    /// passes it). The exported getters' step lane ([`crate::ffi`]) asks this before anything
    /// that can call out.
    #[inline(always)]
    pub fn entry_is_plain(&self, func: Func) -> bool {
        let allowed = func.allowed_states();
        !self.log.is_enabled(crate::log::Category::Calls)
            && allowed & ME_ONLY == 0
            && allowed & self.core.state as u16 != 0
    }

    #[cold]
    #[inline(never)]
    fn check_state_in_full(&mut self, func: Func) -> Result<(), Status> {
        let allowed = func.allowed_states();
        if allowed & ME_ONLY != 0 && !self.model_exchange {
            self.log.error(format_args!(
                "{}: a Model Exchange function, but this instance was instantiated for Co-Simulation",
                func.name()
            ));
            return Err(Status::Error);
        }
        if allowed & self.core.state as u16 != 0 {
            return Ok(());
        }
        let state = self.core.state;
        self.log.error(format_args!("{}: not allowed in state {:?}", func.name(), state));
        Err(Status::Error)
    }

    /// `tolerance` is `Some` when the master defined one. These FMUs step
    /// with fixed internal steps and ignore it, but a NaN or negative value
    /// is a master bug worth refusing rather than silently accepting.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if let Some(tol) = tolerance
            && !(tol >= 0.0 && tol.is_finite())
        {
            self.log.error(format_args!(
                "fmi2SetupExperiment: tolerance {tol} is not a finite non-negative number (toleranceDefined = fmi2True)"
            ));
            return Status::Error;
        }
        if !start.is_finite() || stop.is_some_and(|s| !s.is_finite() || s < start) {
            self.log.error(format_args!(
                "fmi2SetupExperiment: start time {start} and stop time {stop:?} are not a valid interval"
            ));
            return Status::Error;
        }
        self.core.start_time = start;
        self.core.time = start;
        self.core.stop_time = stop;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.core.state = CallState::InitializationMode;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let core = &mut self.core;
        core.time = core.start_time;
        match core.model.initialize(&mut core.vars, &self.ctx, core.start_time, &mut self.log) {
            Ok(()) => {}
            Err(message) => {
                self.log.error(format_args!("fmi2ExitInitializationMode: {message}"));
                return Status::Error;
            }
        }
        if let Err(s) = self.check_outputs_finite("fmi2ExitInitializationMode") {
            return s;
        }
        if self.model_exchange {
            // FMI 2.0.4 §3.2.3: event mode follows; the master iterates
            // fmi2NewDiscreteStates before continuous time starts.
            self.core.state = CallState::EventMode;
            self.stale = true;
        } else {
            self.core.state = CallState::StepComplete;
        }
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.core.state = CallState::Terminated;
        Status::Ok
    }

    /// Back to the just-instantiated state; the logger settings stay.
    pub fn reset(&mut self) -> Status {
        self.core = Core::new(&self.ctx);
        self.stale = true;
        self.local_rows_pending = false;
        self.outputs_checked = false;
        Status::Ok
    }

    /// Brings the state and derivative rows up to date after a step (see
    /// [`Model::write_state_and_derivative_rows`]); before a read of one and before a state snapshot.
    pub fn write_state_and_derivative_rows(&mut self) {
        if self.local_rows_pending {
            self.local_rows_pending = false;
            let core = &mut self.core;
            core.model.write_state_and_derivative_rows(&mut core.vars);
        }
    }

    /// A restored snapshot carries up-to-date state and derivative rows (it was taken after
    /// [`Instance::write_state_and_derivative_rows`]).
    pub fn restored(&mut self) {
        self.local_rows_pending = false;
        self.outputs_checked = false;
        self.invalidate();
    }

    fn unknown_vr(&mut self, func: Func, vr: u32) -> Status {
        self.log.error(format_args!("{}: unknown value reference {vr}", func.name()));
        Status::Error
    }

    /// Reads values; `convert` maps the stored `f64` into the C type.
    pub fn get<T>(
        &mut self,
        func: Func,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        convert: impl Fn(f64) -> T,
    ) -> Status {
        if self.core.state == CallState::InitializationMode {
            self.refresh_initial_outputs();
        }
        if self.model_exchange
            && let Err(s) = self.refresh_model_exchange(func)
        {
            return s;
        }
        // The common case first: a known value reference of the asked type, not a state or
        // derivative row waiting to be written, a finite value. The first value that is anything else
        // ends this loop and the full loop below takes over from it (answer and log line).
        let n = vrs.len().min(out.len());
        let pending = self.local_rows_pending;
        let mut done = 0;
        while done < n {
            let vr = vrs[done] as usize;
            let Some(a) = self.access.get(vr) else { break };
            if a.ty != ty || (a.lazy & pending) {
                break;
            }
            let x = self.core.vars.raw(vr);
            if ty == VarType::Real && !x.is_finite() {
                break;
            }
            out[done] = convert(x);
            done += 1;
        }
        for (&vr, slot) in vrs[done..n].iter().zip(out[done..n].iter_mut()) {
            if self.access.get(vr as usize).is_some_and(|a| a.lazy) {
                self.write_state_and_derivative_rows();
            }
            let Some((row, _)) = self.core.vars.locate(vr) else {
                return self.unknown_vr(func, vr);
            };
            let var = &self.core.vars.table()[row];
            if var.ty != ty {
                let name = self.core.vars.name_of(vr);
                self.log.error(format_args!(
                    "{}: {name} (value reference {vr}) is a {:?} variable, not {ty:?}",
                    func.name(),
                    var.ty
                ));
                return Status::Error;
            }
            let x = self.core.vars.raw(vr as usize);
            // Nothing non-finite reaches the master, also not an output the
            // trial initialization in initialization mode or a refused step
            // (state Error) left in the store.
            if ty == VarType::Real && !x.is_finite() {
                let name = self.core.vars.name_of(vr);
                self.log.error(format_args!(
                    "{}: {name} (value reference {vr}) is {x}; the model state is invalid",
                    func.name()
                ));
                return Status::Error;
            }
            *slot = convert(x);
        }
        Status::Ok
    }

    /// Checks one incoming value against its variable: type, causality,
    /// variability in the current state, finiteness, range. Returns the
    /// value to store (clamped where the variable says so).
    #[inline]
    fn check_set(&mut self, func: Func, vr: u32, value: Incoming) -> Result<f64, Status> {
        match self.accepts_unchanged(vr, value) {
            Some(x) => Ok(x),
            None => self.check_set_in_full(func, vr, value),
        }
    }

    /// The fast path of [`Instance::check_set`]: `Some(value)` when the value is of the
    /// variable's type, settable in this state, finite and inside its range — stored as it is.
    #[inline]
    fn accepts_unchanged(&self, vr: u32, value: Incoming) -> Option<f64> {
        let a = self.access.get(vr as usize)?;
        let x = match (a.ty, value) {
            (VarType::Real, Incoming::Real(x)) => x,
            (VarType::Integer, Incoming::Integer(i)) => f64::from(i),
            (VarType::Boolean, Incoming::Boolean(b)) => f64::from(u8::from(b)),
            _ => f64::NAN,
        };
        // NaN (also the type mismatch above) fails both comparisons; ±∞ passes them only
        // without a bound, hence is_finite.
        // NaN (also the type mismatch above) and ±∞ fail the comparisons (the bounds are finite).
        (a.set_states & self.core.state as u16 != 0 && x >= a.lo && x <= a.hi).then_some(x)
    }

    /// [`Instance::check_set`] for a value its fast path did not accept: the answer (clamped,
    /// or refused with the reason logged).
    #[cold]
    #[inline(never)]
    fn check_set_in_full(&mut self, func: Func, vr: u32, value: Incoming) -> Result<f64, Status> {
        let Some((row, _)) = self.core.vars.locate(vr) else {
            return Err(self.unknown_vr(func, vr));
        };
        let var = &self.core.vars.table()[row];
        let fail = |this: &mut Self, why: std::fmt::Arguments| {
            let name = this.core.vars.name_of(vr);
            this.log.error(format_args!("{}: {name} (value reference {vr}): {why}", func.name()));
            Err(Status::Error)
        };
        let x = match (var.ty, value) {
            (VarType::Real, Incoming::Real(x)) => x,
            (VarType::Integer, Incoming::Integer(i)) => f64::from(i),
            (VarType::Boolean, Incoming::Boolean(b)) => f64::from(u8::from(b)),
            (ty, _) => return fail(self, format_args!("is a {ty:?} variable; use the matching fmi2Set function")),
        };
        if let Some(why) = not_settable(var.causality, var.variability, self.core.state) {
            return fail(self, format_args!("{why}"));
        }
        if !x.is_finite() {
            return fail(self, format_args!("value {x} is not finite"));
        }
        let below = var.min.is_some_and(|m| x < m);
        let above = var.max.is_some_and(|m| x > m);
        if below || above {
            match var.out_of_range {
                OutOfRange::Clamp => {
                    return Ok(x.clamp(var.min.unwrap_or(f64::NEG_INFINITY), var.max.unwrap_or(f64::INFINITY)));
                }
                OutOfRange::Reject => {
                    return fail(
                        self,
                        format_args!(
                            "value {x} is outside [{}, {}]",
                            var.min.unwrap_or(f64::NEG_INFINITY),
                            var.max.unwrap_or(f64::INFINITY)
                        ),
                    );
                }
            }
        }
        Ok(x)
    }

    /// `fmi2SetReal` on the step path: every value a Real variable's, settable in this state and
    /// inside its range, so each is stored as it came — one comparison pair per value (and a mask
    /// test outside step-complete mode), and its store. Anything else (a value to clamp or
    /// refuse, a call before initialization ends, where presets run) takes [`Instance::set`],
    /// which gives the same answer as before with its log line.
    #[inline(always)]
    pub fn set_reals(&mut self, func: Func, vrs: &[u32], values: &[f64]) -> Status {
        let before_run = matches!(self.core.state, CallState::Instantiated | CallState::InitializationMode);
        if before_run {
            return self.set_reals_in_full(func, vrs, values);
        }
        if self.set_reals_plain(vrs, values) {
            return Status::Ok;
        }
        self.set_reals_value_by_value(func, vrs, values)
    }

    /// [`Instance::set_reals`]'s step-complete fast paths alone: whether they answered the call
    /// (every value stored). A call they do not answer is left unchanged (each path checks every
    /// value before it stores any). Nothing in it can panic (every index is tested or taken with
    /// `get`), so the exported `fmi2SetReal` runs it before its full entry ([`crate::ffi`]).
    #[inline(always)]
    pub fn set_reals_plain(&mut self, vrs: &[u32], values: &[f64]) -> bool {
        if self.core.state != CallState::StepComplete || values.len() != vrs.len() {
            return false;
        }
        let n = self.step_lo.len().min(self.step_hi.len());
        let done = if let Some(run) = consecutive(vrs, n) {
            // Consecutive value references (a master's inputs, declared together): the bounds
            // and the store are slices, the check one pass without an early exit, the store one
            // copy after it (a refused call changes nothing). A run of Real inputs settable here
            // and without bounds (a prefix count says so) needs only finiteness ([`all_finite`]:
            // no chain of dependent additions).
            let bounded = self.step_bounded_before.get(run.end).zip(self.step_bounded_before.get(run.start));
            let inside = if bounded.is_some_and(|(end, start)| end == start) {
                all_finite(values)
            } else {
                match (self.step_lo.get(run.clone()), self.step_hi.get(run.clone())) {
                    (Some(lo), Some(hi)) => {
                        values.iter().zip(lo).zip(hi).fold(true, |ok, ((&x, &l), &h)| ok & (x >= l) & (x <= h))
                    }
                    _ => false,
                }
            };
            match self.core.vars.values_mut().get_mut(run) {
                // (the lengths are equal by `consecutive`; `copy` cannot panic in any case)
                Some(store) if inside => {
                    copy(store, values);
                    true
                }
                _ => false,
            }
        } else if vrs.len() <= SET_CHECK_FIRST {
            // A short call (the plant's commands and fault inputs): every value checked, then
            // every value stored, in order (a value reference given twice keeps its last value,
            // as one store after the other).
            let store = self.core.vars.values_mut();
            let n = n.min(store.len());
            let (lo, hi) = (&self.step_lo[..n], &self.step_hi[..n]);
            let inside = vrs.iter().zip(values).all(|(&vr, &x)| {
                let vr = vr as usize;
                vr < n && x >= lo[vr] && x <= hi[vr]
            });
            if inside {
                for (&vr, &x) in vrs.iter().zip(values) {
                    if let Some(slot) = store.get_mut(vr as usize) {
                        *slot = x;
                    }
                }
            }
            inside
        } else {
            false
        };
        if done {
            self.outputs_current = false;
            self.stale = true;
        }
        done
    }

    /// [`Instance::set_reals`] for a call its fast paths ([`Instance::set_reals_plain`]) do not
    /// answer, out of line (the fast paths inlined into `fmi2SetReal` keep its frame small).
    #[inline(never)]
    fn set_reals_value_by_value(&mut self, func: Func, vrs: &[u32], values: &[f64]) -> Status {
        let state = self.core.state as u16;
        if self.core.state == CallState::StepComplete && vrs.len() <= SET_UNDO {
            // One pass: each value checked and stored, the value it replaced kept. The first
            // value that is not plain puts the replaced values back (last first, so a value
            // reference given twice gets its first value back) and the full path answers the
            // call, so a refused call still changes nothing. (Checking everything before storing
            // anything reads every value reference twice.)
            let mut old = [0.0_f64; SET_UNDO];
            let store = self.core.vars.values_mut();
            let n = self.step_lo.len().min(self.step_hi.len()).min(store.len());
            let (lo, hi, store) = (&self.step_lo[..n], &self.step_hi[..n], &mut store[..n]);
            for (k, (&vr, &x)) in vrs.iter().zip(values).enumerate() {
                let vr = vr as usize;
                if vr < n && x >= lo[vr] && x <= hi[vr] {
                    old[k] = std::mem::replace(&mut store[vr], x);
                } else {
                    for j in (0..k).rev() {
                        store[vrs[j] as usize] = old[j];
                    }
                    return self.set_reals_in_full(func, vrs, values);
                }
            }
            self.outputs_current = false;
            self.stale = true;
            return Status::Ok;
        }
        let table = &self.real_set[..];
        let n = table.len();
        // Every value checked before any is stored (a refused call changes nothing); the first
        // value that is not plain ends the check (the full path below answers the call).
        let mut all_plain = true;
        for (&vr, &x) in vrs.iter().zip(values) {
            let vr = vr as usize;
            if !(vr < n && {
                let a = &table[vr];
                a.states & state != 0 && x >= a.lo && x <= a.hi
            }) {
                all_plain = false;
                break;
            }
        }
        if !all_plain {
            return self.set_reals_in_full(func, vrs, values);
        }
        self.outputs_current = false;
        self.stale = true;
        self.core.vars.set_many(vrs, values);
        Status::Ok
    }

    /// [`Instance::set_reals`] beyond its fast loops, out of line (the fast path's function stays
    /// small: no registers and stack to save for the full path, which copies the store to undo).
    #[cold]
    #[inline(never)]
    fn set_reals_in_full(&mut self, func: Func, vrs: &[u32], values: &[f64]) -> Status {
        self.set(func, vrs, |i| Incoming::Real(values[i]))
    }

    /// `fmi2GetReal`: [`Instance::get`] with a fast loop for what a step path reads — Real
    /// variables stored as they are (not a state or derivative row written lazily after a step),
    /// finite, outside initialization mode (where outputs are computed on demand) and in
    /// Co-Simulation (Model Exchange evaluates on demand). Anything else takes [`Instance::get`].
    pub fn get_reals(&mut self, func: Func, vrs: &[u32], out: &mut [f64]) -> Status {
        if self.get_reals_plain(vrs, out) {
            return Status::Ok;
        }
        if self.core.state != CallState::InitializationMode && !self.model_exchange {
            // What the fast loop wrote, cleared: nothing non-finite leaves even on the full path.
            out.fill(0.0);
        }
        self.get_reals_in_full(func, vrs, out)
    }

    /// [`Instance::get_reals`]'s fast loop alone: whether it answered the call (every value
    /// written to `out`). It only reads the instance and calls nothing, so the exported
    /// `fmi2GetReal` runs it before its full entry ([`crate::ffi`]). One pass without an early
    /// exit: every value copied, whether all are plain Reals with finite values four sums
    /// (`plain_zero`: each ±0 when they are); the value references in range one flag. A call
    /// that is not all plain and finite is answered by the full loop ([`Instance::get`]), from an
    /// output cleared first.
    #[inline(always)]
    pub fn get_reals_plain(&self, vrs: &[u32], out: &mut [f64]) -> bool {
        if self.core.state == CallState::InitializationMode || self.model_exchange {
            return false;
        }
        let values = self.core.vars.values();
        let n = self.plain_zero.len().min(values.len());
        let (plain_zero, values) = (&self.plain_zero[..n], &values[..n]);
        let mut all = vrs.len() == out.len();
        // Four sums of the `x · plain_zero` (value k into sum k mod 4 for the fours, the rest into
        // the first): no chain of dependent additions through the whole call (~4 cycles each).
        // (`j < 4` indexes arrays of four: no index to test.)
        let mut zeros = [0.0_f64; 4];
        let (vr4, vr_rest) = vrs.as_chunks::<4>();
        let (out4, out_rest) = out.as_chunks_mut::<4>();
        for (v4, o4) in vr4.iter().zip(out4) {
            for j in 0..4 {
                let vr = v4[j] as usize;
                if vr < n {
                    let x = values[vr];
                    o4[j] = x;
                    zeros[j] += x * plain_zero[vr];
                } else {
                    all = false;
                }
            }
        }
        for (&vr, slot) in vr_rest.iter().zip(out_rest.iter_mut()) {
            let vr = vr as usize;
            if vr < n {
                let x = values[vr];
                *slot = x;
                zeros[0] += x * plain_zero[vr];
            } else {
                all = false;
            }
        }
        all && (zeros[0] + zeros[1]) + (zeros[2] + zeros[3]) == 0.0
    }

    /// [`Instance::get_reals`] beyond its fast loop, out of line and cold (as
    /// [`Instance::set_reals_in_full`]).
    #[cold]
    #[inline(never)]
    fn get_reals_in_full(&mut self, func: Func, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get(func, VarType::Real, vrs, out, |x| x)
    }

    /// `fmi2GetBoolean`: [`Instance::get`] with a fast loop for what a step path reads — Boolean
    /// variables, outside initialization mode and in Co-Simulation (as [`Instance::get_reals`]).
    /// A call that is not all of them is answered by [`Instance::get`], from the start.
    pub fn get_booleans(&mut self, func: Func, vrs: &[u32], out: &mut [std::ffi::c_int]) -> Status {
        if self.get_booleans_plain(vrs, out) {
            return Status::Ok;
        }
        self.get_booleans_in_full(func, vrs, out)
    }

    /// [`Instance::get_booleans`]'s fast loop alone (as [`Instance::get_reals_plain`]).
    #[inline(always)]
    pub fn get_booleans_plain(&self, vrs: &[u32], out: &mut [std::ffi::c_int]) -> bool {
        if self.core.state == CallState::InitializationMode || self.model_exchange {
            return false;
        }
        let values = self.core.vars.values();
        let n = self.boolean.len().min(values.len());
        let (boolean, values) = (&self.boolean[..n], &values[..n]);
        let mut all = vrs.len() == out.len();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let vr = vr as usize;
            if vr < n {
                *slot = std::ffi::c_int::from(values[vr] != 0.0);
                all &= boolean[vr];
            } else {
                all = false;
            }
        }
        all
    }

    /// [`Instance::get_booleans`] beyond its fast loop, out of line (the fast path's function
    /// stays small: no registers and stack to save for the full loop).
    #[cold]
    #[inline(never)]
    fn get_booleans_in_full(&mut self, func: Func, vrs: &[u32], out: &mut [std::ffi::c_int]) -> Status {
        self.get(func, VarType::Boolean, vrs, out, |x| std::ffi::c_int::from(x != 0.0))
    }

    /// Sets values atomically: every value is checked before any is stored,
    /// and if a model's [`Model::on_set`] hook refuses one (an unknown
    /// preset, say) everything the call stored or the hook changed is put
    /// back, so a refused call changes nothing.
    pub fn set(&mut self, func: Func, vrs: &[u32], values: impl Fn(usize) -> Incoming) -> Status {
        let mut unchanged = true;
        for (i, &vr) in vrs.iter().enumerate() {
            if self.accepts_unchanged(vr, values(i)).is_none() {
                unchanged = false;
                if let Err(s) = self.check_set_in_full(func, vr, values(i)) {
                    return s;
                }
            }
        }
        let before_run = matches!(self.core.state, CallState::Instantiated | CallState::InitializationMode);
        if unchanged && !before_run {
            // The step path: every value checked and stored as it came, no hook to undo.
            self.outputs_current = false;
            self.stale = true;
            for (i, &vr) in vrs.iter().enumerate() {
                let x = match values(i) {
                    Incoming::Real(x) => x,
                    Incoming::Integer(k) => f64::from(k),
                    Incoming::Boolean(b) => f64::from(u8::from(b)),
                };
                self.core.vars.set_raw(vr as usize, x, true);
            }
            return Status::Ok;
        }
        // on_set runs only before initialization ends, where copying the
        // store to undo is affordable (the step path never gets here).
        let undo = before_run.then(|| (self.core.vars.clone(), self.core.model.clone()));
        self.outputs_current = false;
        self.stale = true;
        for (i, &vr) in vrs.iter().enumerate() {
            // Checked above: cannot fail now.
            let Ok(x) = self.check_set(func, vr, values(i)) else { return Status::Error };
            self.core.vars.set_raw(vr as usize, x, true);
            if before_run {
                let (row, _) = self.core.vars.locate(vr).unwrap_or((0, 0));
                let core = &mut self.core;
                if let Err(message) = core.model.on_set(&mut core.vars, row) {
                    let name = core.vars.name_of(vr);
                    self.log.error(format_args!("{}: {name}: {message}; nothing of this call was stored", func.name()));
                    if let Some((vars, model)) = undo {
                        self.core.vars = vars;
                        self.core.model = model;
                    }
                    return Status::Error;
                }
            }
        }
        Status::Ok
    }

    /// Checks a String value against its variable (known, String-typed,
    /// settable in this state), without storing it.
    fn check_set_text(&mut self, func: Func, vr: u32) -> Result<(), Status> {
        let Some((row, _)) = self.core.vars.locate(vr) else {
            return Err(self.unknown_vr(func, vr));
        };
        let var = &self.core.vars.table()[row];
        let why = if var.ty != VarType::String {
            Some(format!("is a {:?} variable; use the matching fmi2Set function", var.ty))
        } else if matches!(var.causality, Causality::Output | Causality::Local) {
            Some("is not a parameter or input and cannot be set".to_string())
        } else if var.variability != Variability::Tunable
            && !matches!(self.core.state, CallState::Instantiated | CallState::InitializationMode)
        {
            Some("is a fixed parameter; set it before fmi2ExitInitializationMode".to_string())
        } else {
            None
        };
        match why {
            None => Ok(()),
            Some(why) => {
                let name = self.core.vars.name_of(vr);
                self.log.error(format_args!("{}: {name} (value reference {vr}) {why}", func.name()));
                Err(Status::Error)
            }
        }
    }

    /// `fmi2SetString`: atomic like [`Instance::set`].
    pub fn set_text(&mut self, func: Func, vrs: &[u32], values: &[&str]) -> Status {
        for (&vr, value) in vrs.iter().zip(values) {
            if let Err(s) = self.check_set_text(func, vr) {
                return s;
            }
            if value.contains('\0') {
                self.log.error(format_args!("{}: {}: the text contains NUL", func.name(), self.core.vars.name_of(vr)));
                return Status::Error;
            }
        }
        let before_run = matches!(self.core.state, CallState::Instantiated | CallState::InitializationMode);
        let undo = self.core.vars.clone();
        self.outputs_current = false;
        self.stale = true;
        for (&vr, value) in vrs.iter().zip(values) {
            if let Err(message) = self.core.vars.set_text(vr, value, true) {
                self.core.vars = undo;
                self.log.error(format_args!("{}: {}: {message}", func.name(), self.core.vars.name_of(vr)));
                return Status::Error;
            }
            if before_run {
                let (row, _) = self.core.vars.locate(vr).unwrap_or((0, 0));
                let core = &mut self.core;
                if let Err(message) = core.model.on_set(&mut core.vars, row) {
                    let name = core.vars.name_of(vr);
                    self.log.error(format_args!("{}: {name}: {message}; nothing of this call was stored", func.name()));
                    self.core.vars = undo;
                    return Status::Error;
                }
            }
        }
        Status::Ok
    }

    /// `fmi2GetString`: the value, valid until the variable is set again
    /// (the FMU owns the text, as FMI 2.0 says).
    pub fn get_text(&mut self, func: Func, vr: u32) -> Result<&std::ffi::CStr, Status> {
        let Some((row, _)) = self.core.vars.locate(vr) else {
            return Err(self.unknown_vr(func, vr));
        };
        let ty = self.core.vars.table()[row].ty;
        if ty != VarType::String {
            let name = self.core.vars.name_of(vr);
            self.log
                .error(format_args!("{}: {name} (value reference {vr}) is a {ty:?} variable, not String", func.name()));
            return Err(Status::Error);
        }
        Ok(self.core.vars.text_of(vr).unwrap_or_default())
    }

    /// Not inlined into `fmi2DoStep`: benches/profile.py tells the model's `Model::do_step` from
    /// the layer's by this function's calls (inlined, it saved ~7 instructions per call).
    #[inline(never)]
    pub fn do_step(&mut self, current: f64, step: f64) -> Status {
        let expected = self.core.time;
        let end = expected + step;
        // The arguments a step takes, in one test; anything else is refused, with its message,
        // out of line (`refuse_step`). Comparisons rather than is_finite (which compiles to
        // integer classification here): NaN fails every `<=`, ±∞ fails `<= f64::MAX`.
        let plain = current.abs() <= f64::MAX
            && (current - expected).abs() <= time_tolerance(expected)
            && step > 0.0
            && step <= f64::MAX
            && end > expected
            && self.core.stop_time.is_none_or(|stop| end <= stop + time_tolerance(stop));
        if !plain && let Some(refused) = self.refuse_step(current, step) {
            return refused;
        }
        let core = &mut self.core;
        if let Err(message) = core.model.do_step(&mut core.vars, expected, step, &mut self.log) {
            self.log.error(format_args!("fmi2DoStep at t = {expected}: {message}"));
            self.core.state = CallState::Error;
            return Status::Error;
        }
        self.local_rows_pending = true;
        if !self.outputs_checked || self.core.model.step_wrote_outputs(expected) {
            if let Err(s) = self.check_outputs_finite("fmi2DoStep") {
                self.outputs_checked = false;
                self.core.state = CallState::Error;
                return s;
            }
            self.outputs_checked = true;
        }
        self.core.time = end;
        Status::Ok
    }

    /// The step's argument checks one by one, with the message of the first that fails (the
    /// refusal), `None` if all pass. Out of line and cold: [`Instance::do_step`] calls it only
    /// when its one test fails.
    #[cold]
    #[inline(never)]
    fn refuse_step(&mut self, current: f64, step: f64) -> Option<Status> {
        let expected = self.core.time;
        // Comparisons rather than is_finite (which compiles to integer classification here):
        // NaN fails every `<=`, ±∞ fails `<= f64::MAX`.
        let current_finite = current.abs() <= f64::MAX;
        if !current_finite || (current - expected).abs() > time_tolerance(expected) {
            self.log
                .error(format_args!("fmi2DoStep: currentCommunicationPoint {current} is not the expected {expected}"));
            return Some(Status::Error);
        }
        if !(step > 0.0 && step <= f64::MAX) {
            self.log.error(format_args!("fmi2DoStep: communicationStepSize {step} must be positive"));
            return Some(Status::Error);
        }
        let end = expected + step;
        if end <= expected {
            // t + h == t in floating point: the step would not advance time,
            // and the next call's communication point would be wrong.
            self.log.error(format_args!(
                "fmi2DoStep: communicationStepSize {step} is too small to advance time from {expected} (t + h == t)"
            ));
            return Some(Status::Error);
        }
        if let Some(stop) = self.core.stop_time
            && end > stop + time_tolerance(stop)
        {
            self.log.error(format_args!("fmi2DoStep: step to {end} passes the stop time {stop}"));
            return Some(Status::Error);
        }
        None
    }

    /// Nothing non-finite ever reaches an output.
    fn check_outputs_finite(&mut self, func: &str) -> Result<(), Status> {
        let vars = &self.core.vars;
        // The sum of the outputs is finite when every output is (NaN and ±∞ propagate through a
        // sum); a finite sum is the whole check, one addition per value. A sum that overflows
        // from finite values only sends the check to the search for the culprit, which finds none.
        let all_finite =
            self.output_runs.iter().map(|&(a, b)| vars.values_of(a..b).iter().sum::<f64>()).sum::<f64>().is_finite();
        if all_finite {
            return Ok(());
        }
        self.find_non_finite_output(func)
    }

    /// [`Instance::check_outputs_finite`] after a sum that is not finite: the output that is not,
    /// if any, logged. Out of line and cold (the check's function saves nothing for it).
    #[cold]
    #[inline(never)]
    fn find_non_finite_output(&mut self, func: &str) -> Result<(), Status> {
        let vars = &self.core.vars;
        let bad = vars.output_vrs().iter().copied().find(|&vr| !vars.raw(vr as usize).is_finite());
        if let Some(vr) = bad {
            let name = vars.name_of(vr);
            let value = vars.raw(vr as usize);
            self.log.error(format_args!("{func}: output {name} became {value}; the model state is invalid"));
            return Err(Status::Error);
        }
        Ok(())
    }
}

/// Model Exchange (FMI 2.0.4 §3.2). The layer keeps the continuous states in
/// the model's state rows of the store and the event indicators in the
/// instance; the model recomputes outputs, derivatives and indicators in
/// [`crate::ModelExchange::evaluate`], lazily, when the master asks after
/// a change of time, states or inputs (as Reference-FMUs' `isDirtyValues`).
impl<M: Model> Instance<M> {
    /// Marks everything derived from time, states and inputs as stale
    /// (after `fmi2SetFMUstate`, say).
    pub fn invalidate(&mut self) {
        self.stale = true;
    }

    /// Recomputes the model's outputs, derivatives and indicators if time,
    /// states or inputs changed since the last evaluation. In initialization
    /// mode the model is not initialized yet: a trial copy is (as for the
    /// initial outputs) and evaluated at the start time.
    fn refresh_model_exchange(&mut self, func: Func) -> Result<(), Status> {
        if !self.model_exchange {
            return Ok(());
        }
        let core = &mut self.core;
        match core.state {
            CallState::InitializationMode => {
                let mut trial = core.model.clone();
                let muted = self.log.mute();
                let result = trial.initialize(&mut core.vars, &self.ctx, core.start_time, &mut self.log);
                self.log.unmute(muted);
                if let Err(message) = result {
                    self.log.error(format_args!("{}: the initial state cannot be computed: {message}", func.name()));
                    return Err(Status::Error);
                }
                let Some(me) = trial.model_exchange() else { return Err(self.no_model_exchange(func)) };
                me.evaluate(&mut core.vars, core.start_time, &mut self.indicators);
                self.stale = true;
            }
            CallState::EventMode | CallState::ContinuousTimeMode | CallState::Terminated | CallState::Error
                if self.stale =>
            {
                let Some(me) = core.model.model_exchange() else { return Err(self.no_model_exchange(func)) };
                me.evaluate(&mut core.vars, core.time, &mut self.indicators);
                self.stale = false;
            }
            _ => {}
        }
        Ok(())
    }

    fn no_model_exchange(&mut self, func: Func) -> Status {
        self.log.error(format_args!("{}: {} does not implement Model Exchange", func.name(), M::MODEL_IDENTIFIER));
        Status::Error
    }

    /// nx or ni as the master passed it against the model's number.
    fn check_count(&mut self, func: Func, what: &str, given: usize, expected: usize) -> Result<(), Status> {
        if given == expected {
            return Ok(());
        }
        self.log.error(format_args!("{}: {what} is {given}, but {} has {expected}", func.name(), M::MODEL_IDENTIFIER));
        Err(Status::Error)
    }

    fn number_of_states(&self) -> usize {
        self.core.vars.state_vrs().len()
    }

    pub fn set_time(&mut self, time: f64) -> Status {
        if !time.is_finite() {
            self.log.error(format_args!("fmi2SetTime: time {time} is not finite"));
            return Status::Error;
        }
        self.core.time = time;
        self.stale = true;
        Status::Ok
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let func = Func::SetContinuousStates;
        if let Err(s) = self.check_count(func, "nx", x.len(), self.number_of_states()) {
            return s;
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let name = self.core.vars.name_of(self.core.vars.state_vrs()[k]);
            self.log.error(format_args!("fmi2SetContinuousStates: x[{k}] ({name}) = {} is not finite", x[k]));
            return Status::Error;
        }
        let core = &mut self.core;
        let Some(me) = core.model.model_exchange() else { return self.no_model_exchange(func) };
        me.set_continuous_states(x);
        for (k, &value) in x.iter().enumerate() {
            let vr = core.vars.state_vrs()[k] as usize;
            core.vars.set_raw(vr, value, false);
        }
        self.stale = true;
        Status::Ok
    }

    pub fn enter_event_mode(&mut self) -> Status {
        self.core.state = CallState::EventMode;
        Status::Ok
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.core.state = CallState::ContinuousTimeMode;
        Status::Ok
    }

    /// One event-iteration step. A model error puts the instance in the
    /// Error state (FMI 2.0.4 §2.1.3: fmi2Error, only reading and freeing
    /// remain possible).
    pub fn new_discrete_states(&mut self) -> Result<EventUpdate, Status> {
        let func = Func::NewDiscreteStates;
        let core = &mut self.core;
        let time = core.time;
        let Some(me) = core.model.model_exchange() else { return Err(self.no_model_exchange(func)) };
        let result = me.event_update(&mut core.vars, time, &mut self.log);
        self.stale = true;
        match result {
            Ok(update) => {
                if let Some(t) = update.next_event_time
                    && !(t.is_finite() && t > time)
                {
                    self.log.error(format_args!(
                        "fmi2NewDiscreteStates at t = {time}: next event time {t} is not after the current time"
                    ));
                    self.core.state = CallState::Error;
                    return Err(Status::Error);
                }
                Ok(update)
            }
            Err(message) => {
                self.log.error(format_args!("fmi2NewDiscreteStates at t = {time}: {message}"));
                self.core.state = CallState::Error;
                Err(Status::Error)
            }
        }
    }

    /// The states are accepted as they are: no step event, no termination.
    /// The outputs at the accepted point must be finite (else Error state,
    /// as a failed `fmi2DoStep`).
    pub fn completed_integrator_step(&mut self) -> Status {
        let func = Func::CompletedIntegratorStep;
        if let Err(s) = self.refresh_model_exchange(func) {
            return s;
        }
        if let Err(s) = self.check_outputs_finite(func.name()) {
            self.core.state = CallState::Error;
            return s;
        }
        Status::Ok
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        let func = Func::GetDerivatives;
        if let Err(s) = self.check_count(func, "nx", dx.len(), self.number_of_states()) {
            return s;
        }
        if let Err(s) = self.refresh_model_exchange(func) {
            return s;
        }
        let vars = &self.core.vars;
        for (slot, &vr) in dx.iter_mut().zip(vars.derivative_vrs()) {
            *slot = vars.raw(vr as usize);
        }
        if let Some(k) = dx.iter().position(|v| !v.is_finite()) {
            let name = vars.name_of(vars.derivative_vrs()[k]);
            let time = self.core.time;
            self.log.error(format_args!(
                "fmi2GetDerivatives at t = {time}: {name} = {}; the model state is invalid",
                dx[k]
            ));
            self.core.state = CallState::Error;
            return Status::Error;
        }
        Status::Ok
    }

    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        let func = Func::GetEventIndicators;
        if let Err(s) = self.check_count(func, "ni", z.len(), self.indicators.len()) {
            return s;
        }
        if let Err(s) = self.refresh_model_exchange(func) {
            return s;
        }
        z.copy_from_slice(&self.indicators);
        Status::Ok
    }

    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        let func = Func::GetContinuousStates;
        if let Err(s) = self.check_count(func, "nx", x.len(), self.number_of_states()) {
            return s;
        }
        if let Err(s) = self.refresh_model_exchange(func) {
            return s;
        }
        let vars = &self.core.vars;
        for (slot, &vr) in x.iter_mut().zip(vars.state_vrs()) {
            *slot = vars.raw(vr as usize);
        }
        Status::Ok
    }

    /// From the table (`nominal`, default 1).
    pub fn get_nominals(&mut self, nominals: &mut [f64]) -> Status {
        let func = Func::GetNominalsOfContinuousStates;
        if let Err(s) = self.check_count(func, "nx", nominals.len(), self.number_of_states()) {
            return s;
        }
        let vars = &self.core.vars;
        for (slot, &vr) in nominals.iter_mut().zip(vars.state_vrs()) {
            let (row, _) = vars.locate(vr).unwrap_or((0, 0));
            *slot = vars.table()[row].nominal.unwrap_or(1.0);
        }
        Status::Ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vars::Variable as V;

    static TABLE: [V; 7] = [
        V::parameter("fixed", 1, &[1.0], "fixed parameter").range(0.0, 2.0),
        V::parameter("tunable", 2, &[1.0], "tunable parameter").tunable(),
        V::input("continuous", 1, &[0.0], "continuous input").range(-1.0, 1.0).clamped(),
        V::input("discrete", 1, &[0.0], "discrete input").discrete(),
        V::output("y", 3, "output"),
        V::state("x", 1, "state"),
        V::derivative("der_x", "x", 1, "derivative"),
    ];

    /// `all_finite` and `copy` treat the last four values apart from the fours before them: every
    /// length up to three fours and a half, every position of a value that is not finite.
    #[test]
    fn all_finite_and_copy_see_every_value() {
        for len in 0..=14 {
            let values: Vec<f64> = (0..len).map(|k| k as f64 - 3.5).collect();
            assert!(all_finite(&values), "{len} finite values");
            for k in 0..len {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut v = values.clone();
                    v[k] = bad;
                    assert!(!all_finite(&v), "{len} values, value {k} = {bad}");
                }
            }
            let mut dst = vec![f64::NAN; len];
            copy(&mut dst, &values);
            assert_eq!(dst, values, "copy of {len}");
        }
    }

    /// The settable states of each row, worked by hand from FMI 2.0.4 Table 'Variability ×
    /// causality' and §3.2.3: the fast path may accept a value only there.
    #[test]
    fn the_access_table_allows_what_the_standard_allows() {
        let vars = Vars::new(&TABLE);
        let (access, runs) = access_table(&vars);
        let all = CallState::ALL.iter().fold(0, |m, &s| m | s as u16);
        // Row per value reference: fixed 0, tunable 1-2, continuous 3, discrete 4, y 5-7, x 8, der_x 9.
        let rows = [0, 1, 1, 2, 3, 4, 4, 4, 5, 5];
        let by_row = [
            INSTANTIATED | INIT,    // fixed parameter: before the run only
            all & !CONTINUOUS_TIME, // tunable parameter: also during the run, but not in CT mode
            all,                    // continuous input: always
            all & !CONTINUOUS_TIME, // discrete input: not in CT mode
            0,                      // output
            0,                      // state and derivative (locals)
        ];
        for (vr, a) in access.iter().enumerate() {
            assert_eq!(a.set_states, by_row[rows[vr]], "value reference {vr}");
        }
        assert_eq!((access[0].lo, access[0].hi), (0.0, 2.0));
        assert_eq!((access[1].lo, access[1].hi), (-f64::MAX, f64::MAX));
        assert_eq!(&*runs, &[(5, 8)]);
    }
}
