//! The C boundary. **Every `unsafe` block of the project is in this file.**
//!
//! Rules every entry point here follows (and the reason each `unsafe`
//! block is sound rests on them):
//!
//! 1. *Panic boundary.* The body runs inside [`std::panic::catch_unwind`];
//!    a panic is logged, puts the instance into the `Fatal` state and
//!    returns `fmi2Fatal`. Nothing unwinds into the C caller (the profiles
//!    keep `panic = "unwind"` so that this catch is possible). The one
//!    exception is the step lane of `fmi2GetReal`, `fmi2GetBoolean` and
//!    `fmi2SetReal` (`plain_entry`), which runs before that entry: it only
//!    moves plain values, every index in it is tested first and it calls
//!    nothing that can panic, so there is nothing to catch; a call it does
//!    not answer takes the full entry, inside the catch.
//! 2. *Null checks.* Every pointer argument is checked before use by the
//!    [`non_null!`] rule; an array pointer may be NULL only when its length
//!    is 0. A NULL component is answered with `fmi2Error` (there is no
//!    logger to tell).
//! 3. *Handles.* An `fmi2Component` is a `Box<Handle<M>>` leaked by
//!    `fmi2Instantiate` and reclaimed exactly once by `fmi2FreeInstance`;
//!    an `fmi2FMUstate` is a `Box<Snapshot<M>>` leaked by
//!    `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate`, **owned by the instance
//!    that made it**: the handle records it in its list of live states, and
//!    it is reclaimed by `fmi2FreeFMUstate` or, at the latest, by
//!    `fmi2FreeInstance` (FMI 2.0.4 §2.1.5: freeing the instance frees all
//!    memory its functions allocated). An FMU state pointer is dereferenced
//!    only after it was found in that list, so a freed, foreign or garbage
//!    state pointer is refused without being read. A component starts with
//!    a per-model tag checked before anything else is read, so a component
//!    of another FMU of this project, or one already freed (its tag is wiped
//!    before the memory is released), is refused instead of misread.
//!    The standard makes the master responsible for passing only components
//!    it got from this FMU and for not calling one instance from two threads
//!    at once; the tag check is a best effort beyond that contract.
//! 4. *Strings.* Incoming `fmi2String`s must be NUL-terminated (FMI
//!    contract); they are read with [`CStr::from_ptr`] only after the null
//!    check. Outgoing strings are `'static`.

// These are the C ABI entry points: their pointer arguments are checked
// here and the caller's obligations are the FMI standard's, so they are not
// `unsafe fn` (the exported symbols must be plain `extern "C" fn`).
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::Model;
use crate::codec::{self, fnv1a64};
pub use crate::instance::Func;
use crate::instance::{CallState, Core, Incoming, Instance};
use crate::log::{ALL_CATEGORIES, CATEGORIES, Category, Log, Sink};
use crate::vars::VarType;

pub use crate::types::*;

/// The master's logger and environment pointer, copied at instantiation
/// (the standard lets the master free its callback struct afterwards).
struct CLogger {
    logger: unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...),
    env: *mut c_void,
}

impl Sink for CLogger {
    fn emit(&self, instance_name: &CStr, status: Fmi2Status, category: &CStr, message: &CStr) {
        // SAFETY: `logger` is the non-null function pointer the master gave
        // to fmi2Instantiate with `env`, called with the signature FMI
        // defines. Every string is a valid NUL-terminated CStr borrowed for
        // the duration of the call, and the message travels as the argument
        // of a literal "%s" format, so '%' in it is never interpreted.
        unsafe {
            (self.logger)(
                self.env,
                instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

fn tag<M: Model>() -> u64 {
    fnv1a64(M::GUID.as_bytes())
}

fn snapshot_tag<M: Model>() -> u64 {
    tag::<M>() ^ 0x5354_4154_4553_4e50
}

/// What an `fmi2Component` points to. `repr(C)`: the tag must be the first
/// field, at offset 0, for rule 3's check (Rust's default layout does not
/// promise field order).
#[repr(C)]
struct Handle<M: Model> {
    tag: u64,
    instance: Instance<M>,
    /// Every FMU state this instance handed out and the master has not
    /// freed (rule 3); freed with the instance.
    states: Vec<*mut Snapshot<M>>,
}

/// What an `fmi2FMUstate` points to (`repr(C)`: tag first, as for
/// [`Handle`]).
#[repr(C)]
struct Snapshot<M: Model> {
    tag: u64,
    core: Core<M>,
}

/// Rule 2: leave the function with `fmi2Error` and a logged message if a
/// pointer is NULL (`$n` > 0 for arrays).
macro_rules! non_null {
    ($inst:expr, $func:expr, $ptr:ident) => {
        if $ptr.is_null() {
            null_argument(&mut $inst.log, $func, stringify!($ptr), None);
            return Fmi2Status::Error;
        }
    };
    ($inst:expr, $func:expr, $ptr:ident, $n:expr) => {
        if $n > 0 && $ptr.is_null() {
            null_argument(&mut $inst.log, $func, stringify!($ptr), Some($n));
            return Fmi2Status::Error;
        }
    };
}

/// [`non_null!`]'s message, out of line and cold: the entry points' step path keeps no
/// registers or stack for formatting it.
#[cold]
#[inline(never)]
fn null_argument(log: &mut Log, func: Func, arg: &str, n: Option<usize>) {
    match n {
        None => log.error(format_args!("{}: argument {arg} is NULL", func.name())),
        Some(n) => log.error(format_args!("{}: argument {arg} is NULL but its length is {n}", func.name())),
    }
}

/// The `logCalls` line of an entry point, out of line and cold (as [`null_argument`]).
#[cold]
#[inline(never)]
fn log_call(log: &mut Log, func: Func) {
    log.call(format_args!("{}", func.name()));
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "(non-string panic payload)"
    }
}

/// Rules 1 and 3 for every function that takes a component: tag check,
/// call-sequence check, panic boundary.
#[inline(always)]
fn with_instance<M: Model>(
    c: Fmi2Component,
    func: Func,
    body: impl FnOnce(&mut Instance<M>) -> Fmi2Status,
) -> Fmi2Status {
    with_handle::<M>(c, func, |inst, _| body(inst))
}

/// [`with_instance`] for the FMU-state functions, which also need the
/// instance's list of live states. Inline into each exported function, so its body is not a
/// closure called through a pointer.
#[inline(always)]
fn with_handle<M: Model>(
    c: Fmi2Component,
    func: Func,
    body: impl FnOnce(&mut Instance<M>, &mut Vec<*mut Snapshot<M>>) -> Fmi2Status,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    let handle = c.cast::<Handle<M>>();
    // SAFETY: `c` is non-null and, by the FMI contract, a component this
    // library returned from fmi2Instantiate and has not freed, so it points
    // to a live, aligned Handle<M>; `tag` is its first field. The master
    // does not call one instance concurrently, so no other reference exists.
    if unsafe { (*handle).tag } != tag::<M>() {
        return Fmi2Status::Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as above; the reference lives only for this call.
        let h = unsafe { &mut *handle };
        // The enabled test before the message is put together (logCalls is off on every step).
        if h.instance.log.is_enabled(Category::Calls) {
            log_call(&mut h.instance.log, func);
        }
        if let Err(status) = h.instance.check_state(func) {
            return status;
        }
        body(&mut h.instance, &mut h.states)
    }));
    match result {
        Ok(status) => status,
        Err(payload) => {
            // SAFETY: the closure's borrow ended when it unwound; the
            // handle itself is still live (nothing frees it but
            // fmi2FreeInstance).
            let inst = unsafe { &mut (*handle).instance };
            inst.core.state = CallState::Fatal;
            let message = panic_message(&*payload);
            inst.log.fatal(format_args!("{}: internal error (panic): {message}", func.name()));
            Fmi2Status::Fatal
        }
    }
}

/// The step lane of the exported getters: the instance behind `c` when its entry would pass
/// straight to the body (rule 3's tag matches, call logging is off, `func` is allowed in the
/// instance's state), else `None` and the caller takes its full entry ([`with_instance`]), which
/// checks and answers everything again. The lane and the body run in it only read the instance and
/// call nothing, so the function needs no frame of callee-saved registers and no panic boundary:
/// nothing in it can panic (every index is in range by a test before it).
#[inline(always)]
fn plain_entry<'a, M: Model>(c: Fmi2Component, func: Func) -> Option<&'a Instance<M>> {
    if c.is_null() {
        return None;
    }
    let handle = c.cast::<Handle<M>>();
    // SAFETY: as in `with_handle`: `c` is non-null and, by the FMI contract, a live Handle<M> of
    // this library; `tag` is its first field, read before anything else.
    if unsafe { (*handle).tag } != tag::<M>() {
        return None;
    }
    // SAFETY: as above; a shared reference for this call only (the master does not call one
    // instance concurrently, and the lane writes nothing of it).
    let inst = unsafe { &(*handle).instance };
    inst.entry_is_plain(func).then_some(inst)
}

/// [`plain_entry`] for a lane that stores (`fmi2SetReal`'s).
#[inline(always)]
fn plain_entry_mut<'a, M: Model>(c: Fmi2Component, func: Func) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    let handle = c.cast::<Handle<M>>();
    // SAFETY: as in `plain_entry`.
    if unsafe { (*handle).tag } != tag::<M>() {
        return None;
    }
    // SAFETY: as in `with_handle`: the master does not call one instance concurrently, so no
    // other reference exists; this one lives only for this call.
    let inst = unsafe { &mut (*handle).instance };
    if inst.entry_is_plain(func) { Some(inst) } else { None }
}

/// Rule 2 for arrays: a slice from a pointer and length (NULL is allowed
/// for an empty array).
///
/// # Safety
/// `ptr` must be NULL with `n == 0`, or point to `n` initialised `T`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> &'a [T] {
    if n == 0 {
        &[]
    } else {
        // SAFETY: the caller's contract, non-null checked by non_null!.
        unsafe { std::slice::from_raw_parts(ptr, n) }
    }
}

/// # Safety
/// `ptr` must be NULL with `n == 0`, or point to `n` writable `T`.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 {
        &mut []
    } else {
        // SAFETY: the caller's contract, non-null checked by non_null!.
        unsafe { std::slice::from_raw_parts_mut(ptr, n) }
    }
}

/// Why an incoming `fmi2String` could not be read as text.
enum BadText {
    Null,
    /// Not UTF-8; the text with invalid bytes replaced, for the message.
    NotUtf8(String),
}

impl std::fmt::Display for BadText {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BadText::Null => write!(f, "NULL"),
            BadText::NotUtf8(lossy) => write!(f, "{lossy:?}, which is not valid UTF-8"),
        }
    }
}

/// # Safety
/// `ptr` must be NULL or a NUL-terminated string.
unsafe fn text<'a>(ptr: *const c_char) -> Result<&'a str, BadText> {
    if ptr.is_null() {
        return Err(BadText::Null);
    }
    // SAFETY: non-null, NUL-terminated by the FMI contract.
    let c = unsafe { CStr::from_ptr(ptr) };
    c.to_str().map_err(|_| BadText::NotUtf8(c.to_string_lossy().into_owned()))
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`. About 90 lines: every argument's check (null pointers, the FMU type, the
/// GUID, the resource URI) with its logged refusal, inside the one panic boundary, before the
/// instance is boxed; kept together so the order of the checks is visible.
pub fn instantiate<M: Model>(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Fmi2Component {
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null; the master passes a valid fmi2CallbackFunctions
        // that lives for this call. It is copied, not kept.
        let functions = unsafe { *functions };
        let Some(logger) = functions.logger else {
            return std::ptr::null_mut();
        };
        let sink: Box<dyn Sink> = Box::new(CLogger { logger, env: functions.component_environment });
        // SAFETY: NULL or NUL-terminated strings by the FMI contract.
        let name = unsafe { text(instance_name) };
        let shown = match &name {
            Ok(n) => (*n).to_string(),
            Err(BadText::NotUtf8(lossy)) => lossy.clone(),
            Err(BadText::Null) => "?".to_string(),
        };
        let mut log = Log::new(Some(sink), CString::new(shown.clone()).unwrap_or_default(), logging_on != 0);
        if let Err(bad) = name {
            log.error(format_args!("fmi2Instantiate: instanceName is {bad}"));
            return std::ptr::null_mut();
        }
        let model_exchange = fmu_type == FMI2_MODEL_EXCHANGE && M::MODEL_EXCHANGE.is_some();
        if fmu_type != FMI2_COSIMULATION && !model_exchange {
            let what = if fmu_type == FMI2_MODEL_EXCHANGE {
                "Model Exchange, which is not supported".to_string()
            } else {
                format!(
                    "not an fmi2Type (fmi2ModelExchange = {FMI2_MODEL_EXCHANGE}, fmi2CoSimulation = {FMI2_COSIMULATION})"
                )
            };
            log.error(format_args!(
                "fmi2Instantiate: {} is a Co-Simulation FMU; fmuType {fmu_type} is {what}",
                M::MODEL_IDENTIFIER
            ));
            return std::ptr::null_mut();
        }
        // SAFETY: as above.
        match unsafe { text(guid) } {
            Ok(g) if g == M::GUID => {}
            other => {
                let given = match other {
                    Ok(g) => format!("{g:?}"),
                    Err(bad) => bad.to_string(),
                };
                log.error(format_args!(
                    "fmi2Instantiate: GUID {given} does not match {} of {}; the modelDescription.xml and the binary are from different builds",
                    M::GUID,
                    M::MODEL_IDENTIFIER
                ));
                return std::ptr::null_mut();
            }
        }
        // SAFETY: as above.
        let resource_dir = match unsafe { text(resource_location) } {
            Err(BadText::Null) => None,
            Err(bad) => {
                log.warning(format_args!("fmi2Instantiate: resource location {bad}; resources are unavailable"));
                None
            }
            Ok(uri) => match crate::parse_file_uri(uri) {
                Some(path) => Some(path),
                None => {
                    log.warning(format_args!(
                        "fmi2Instantiate: resource location {uri:?} is not a file URI; resources are unavailable"
                    ));
                    None
                }
            },
        };
        log.event(format_args!("fmi2Instantiate: {} {}", M::MODEL_IDENTIFIER, M::GUID));
        let ctx = crate::Context { instance_name: shown, resource_dir };
        let instance =
            if model_exchange { Instance::<M>::new_model_exchange(log, ctx) } else { Instance::<M>::new(log, ctx) };
        let handle = Box::new(Handle { tag: tag::<M>(), instance, states: Vec::new() });
        Box::into_raw(handle).cast::<c_void>()
    });
    result.unwrap_or(std::ptr::null_mut())
}

pub fn free_instance<M: Model>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let handle = c.cast::<Handle<M>>();
    // SAFETY: rule 3; the tag is read before anything else.
    if unsafe { (*handle).tag } != tag::<M>() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: rule 3: this pointer came from Box::into_raw in
        // fmi2Instantiate and the tag shows it is not freed yet. The tag is
        // wiped first so a second free of the same pointer is refused (best
        // effort: the master must not use a freed component).
        let handle = unsafe {
            (*handle).tag = 0;
            Box::from_raw(handle)
        };
        // The FMU states the master did not free are freed with their
        // instance (rule 3).
        for &state in &handle.states {
            // SAFETY: every pointer in the list came from Box::into_raw in
            // get/deserialize and was removed from the list when freed, so
            // each is live and reclaimed exactly once here.
            drop(unsafe { Box::from_raw(state) });
        }
        drop(handle);
    }));
}

pub fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    let func = Func::SetDebugLogging;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, categories, n);
        let on = logging_on != 0;
        // SAFETY: non-null (or n = 0); n category strings by FMI contract.
        let names = unsafe { slice(categories, n) };
        let mut chosen = [false; CATEGORIES.len()];
        let mut all = n == 0;
        for &p in names {
            // SAFETY: each entry is NULL or a NUL-terminated string.
            let name = unsafe { text(p) };
            match name {
                Ok(ALL_CATEGORIES) => all = true,
                Ok(name) => match CATEGORIES.iter().position(|(_, c, _)| c.to_str() == Ok(name)) {
                    Some(i) => chosen[i] = true,
                    None => {
                        inst.log.error(format_args!(
                            "fmi2SetDebugLogging: unknown log category {name:?}; known: logEvents, logStatusWarning, logStatusError, logStatusFatal, logCalls, logAll"
                        ));
                        return Fmi2Status::Error;
                    }
                },
                Err(bad) => {
                    inst.log.error(format_args!("fmi2SetDebugLogging: a category name is {bad}"));
                    return Fmi2Status::Error;
                }
            }
        }
        if all {
            inst.log.set_all(on);
        } else {
            for (i, (category, _, _)) in CATEGORIES.iter().enumerate() {
                if chosen[i] {
                    inst.log.set_enabled(*category, on);
                }
            }
        }
        Fmi2Status::Ok
    })
}

pub fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> Fmi2Status {
    with_instance::<M>(c, Func::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    })
}

pub fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Func::EnterInitializationMode, |inst| inst.enter_initialization_mode())
}

pub fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Func::ExitInitializationMode, |inst| inst.exit_initialization_mode())
}

pub fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Func::Terminate, |inst| inst.terminate())
}

pub fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Func::Reset, |inst| inst.reset())
}

fn get_values<M: Model, T>(
    c: Fmi2Component,
    func: Func,
    vr: *const c_uint,
    n: usize,
    value: *mut T,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Fmi2Status,
) -> Fmi2Status {
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, vr, n);
        non_null!(inst, func, value, n);
        // SAFETY: non-null (or n = 0); the master provides n value
        // references and room for n values (FMI contract).
        let (vrs, out) = unsafe { (slice(vr, n), slice_mut(value, n)) };
        get(inst, vrs, out)
    })
}

fn set_values<M: Model, T: Copy>(
    c: Fmi2Component,
    func: Func,
    vr: *const c_uint,
    n: usize,
    value: *const T,
    convert: impl Fn(T) -> Incoming,
) -> Fmi2Status {
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, vr, n);
        non_null!(inst, func, value, n);
        // SAFETY: non-null (or n = 0); n value references and n values.
        let (vrs, values) = unsafe { (slice(vr, n), slice(value, n)) };
        inst.set(func, vrs, |i| convert(values[i]))
    })
}

#[inline(always)]
pub fn get_real<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut f64) -> Fmi2Status {
    // The step lane ([`plain_entry`]); a call it does not answer takes the full entry.
    if !vr.is_null()
        && !value.is_null()
        && let Some(inst) = plain_entry::<M>(c, Func::GetReal)
    {
        // SAFETY: both non-null; the master provides n value references and room for n values
        // (FMI contract).
        let (vrs, out) = unsafe { (std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(value, n)) };
        if inst.get_reals_plain(vrs, out) {
            return Fmi2Status::Ok;
        }
    }
    get_real_in_full::<M>(c, vr, n, value)
}

#[inline(never)]
fn get_real_in_full<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut f64) -> Fmi2Status {
    let func = Func::GetReal;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, vr, n);
        non_null!(inst, func, value, n);
        // SAFETY: non-null (or n = 0); the master provides n value
        // references and room for n values (FMI contract).
        let (vrs, out) = unsafe { (slice(vr, n), slice_mut(value, n)) };
        inst.get_reals(func, vrs, out)
    })
}

pub fn get_integer<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut c_int) -> Fmi2Status {
    let func = Func::GetInteger;
    get_values::<M, c_int>(c, func, vr, n, value, |inst, vrs, out| {
        inst.get(func, VarType::Integer, vrs, out, |x| x as c_int)
    })
}

#[inline(always)]
pub fn get_boolean<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut c_int) -> Fmi2Status {
    // The step lane, as in `get_real`.
    if !vr.is_null()
        && !value.is_null()
        && let Some(inst) = plain_entry::<M>(c, Func::GetBoolean)
    {
        // SAFETY: both non-null; the master provides n value references and room for n values
        // (FMI contract).
        let (vrs, out) = unsafe { (std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(value, n)) };
        if inst.get_booleans_plain(vrs, out) {
            return Fmi2Status::Ok;
        }
    }
    get_boolean_in_full::<M>(c, vr, n, value)
}

#[inline(never)]
fn get_boolean_in_full<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut c_int) -> Fmi2Status {
    let func = Func::GetBoolean;
    get_values::<M, c_int>(c, func, vr, n, value, |inst, vrs, out| inst.get_booleans(func, vrs, out))
}

pub fn get_string<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *mut *const c_char) -> Fmi2Status {
    let func = Func::GetString;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, vr, n);
        non_null!(inst, func, value, n);
        // SAFETY: non-null (or n = 0); n value references and room for n
        // string pointers (FMI contract).
        let (vrs, out) = unsafe { (slice(vr, n), slice_mut(value, n)) };
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            match inst.get_text(func, vr) {
                // The text lives in the instance's store until the variable
                // is set again or the instance is freed (FMI 2.0.4 §2.1.7:
                // the FMU owns returned strings).
                Ok(text) => *slot = text.as_ptr(),
                Err(status) => return status,
            }
        }
        Fmi2Status::Ok
    })
}

#[inline(always)]
pub fn set_real<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *const f64) -> Fmi2Status {
    // The step lane, as in `get_real`: a call its fast paths do not answer is left unchanged and
    // takes the full entry.
    if !vr.is_null()
        && !value.is_null()
        && let Some(inst) = plain_entry_mut::<M>(c, Func::SetReal)
    {
        // SAFETY: both non-null; n value references and n values (FMI contract).
        let (vrs, values) = unsafe { (std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(value, n)) };
        if inst.set_reals_plain(vrs, values) {
            return Fmi2Status::Ok;
        }
    }
    set_real_in_full::<M>(c, vr, n, value)
}

#[inline(never)]
fn set_real_in_full<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *const f64) -> Fmi2Status {
    let func = Func::SetReal;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, vr, n);
        non_null!(inst, func, value, n);
        // SAFETY: non-null (or n = 0); n value references and n values.
        let (vrs, values) = unsafe { (slice(vr, n), slice(value, n)) };
        inst.set_reals(func, vrs, values)
    })
}

pub fn set_integer<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *const c_int) -> Fmi2Status {
    set_values::<M, c_int>(c, Func::SetInteger, vr, n, value, Incoming::Integer)
}

pub fn set_boolean<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *const c_int) -> Fmi2Status {
    set_values::<M, c_int>(c, Func::SetBoolean, vr, n, value, |b| Incoming::Boolean(b != 0))
}

pub fn set_string<M: Model>(c: Fmi2Component, vr: *const c_uint, n: usize, value: *const *const c_char) -> Fmi2Status {
    let func = Func::SetString;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, vr, n);
        non_null!(inst, func, value, n);
        // SAFETY: non-null (or n = 0); n value references and n string
        // pointers (FMI contract).
        let (vrs, ptrs) = unsafe { (slice(vr, n), slice(value, n)) };
        let mut texts = Vec::with_capacity(n);
        for (&vr, &p) in vrs.iter().zip(ptrs) {
            // SAFETY: each entry is NULL or a NUL-terminated string.
            match unsafe { text(p) } {
                Ok(t) => texts.push(t),
                Err(bad) => {
                    let name = inst.core.vars.name_of(vr);
                    inst.log.error(format_args!("fmi2SetString: {name} (value reference {vr}): the value is {bad}"));
                    return Fmi2Status::Error;
                }
            }
        }
        inst.set_text(func, vrs, &texts)
    })
}

/// Rule 3 for FMU states: the snapshot behind a state pointer, if it is
/// one of this instance's live states. Nothing is read through a pointer
/// that is not in the list, so freed, foreign and garbage pointers are
/// refused without being dereferenced.
fn live_state<'a, M: Model>(states: &[*mut Snapshot<M>], state: Fmi2FmuState) -> Option<&'a mut Snapshot<M>> {
    let snap = state.cast::<Snapshot<M>>();
    if snap.is_null() || !states.contains(&snap) {
        return None;
    }
    // SAFETY: the pointer is in the instance's list, so it came from
    // Box::into_raw in get/deserialize and has not been freed (freeing
    // removes it first); the master does not use one instance from two
    // threads, so no other reference to it exists during this call.
    let snap = unsafe { &mut *snap };
    debug_assert_eq!(snap.tag, snapshot_tag::<M>());
    Some(snap)
}

fn bad_state(inst: &mut Instance<impl Model>, func: Func) -> Fmi2Status {
    inst.log.error(format_args!(
        "{}: the FMUstate is not a live FMU state of this instance (freed, from another instance, or never returned by it)",
        func.name()
    ));
    Fmi2Status::Error
}

/// Stores a state in the master's `fmi2FMUstate` variable: when it holds
/// one of this instance's live states, `put(Some(old))` overwrites that in
/// place (FMI 2.0.4 §2.1.8: a non-NULL `*FMUstate` is a previously returned
/// state, to be overwritten); when it holds NULL, `put(None)` returns the
/// core of a new state. `Err` when it holds anything else.
fn store_state<M: Model>(
    states: &mut Vec<*mut Snapshot<M>>,
    state: *mut Fmi2FmuState,
    put: impl FnOnce(Option<&mut Core<M>>) -> Option<Core<M>>,
) -> Result<(), ()> {
    // SAFETY: `state` is non-null (checked by the callers) and points to
    // the master's fmi2FMUstate variable (FMI contract).
    let existing = unsafe { *state };
    if existing.is_null() {
        let core = put(None).ok_or(())?;
        let snap = Box::into_raw(Box::new(Snapshot { tag: snapshot_tag::<M>(), core }));
        states.push(snap);
        // SAFETY: as above; the new state is owned by this instance (rule 3)
        // and the master refers to it until fmi2FreeFMUstate.
        unsafe { *state = snap.cast() };
        return Ok(());
    }
    let snap = live_state::<M>(states, existing).ok_or(())?;
    put(Some(&mut snap.core));
    Ok(())
}

pub fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let func = Func::GetFmuState;
    with_handle::<M>(c, func, |inst, states| {
        non_null!(inst, func, state);
        inst.write_state_and_derivative_rows();
        let current = &inst.core;
        // In place reuses the old state's buffers.
        let put = |old: Option<&mut Core<M>>| match old {
            Some(old) => {
                old.copy_from(current);
                None
            }
            None => Some(current.clone()),
        };
        match store_state(states, state, put) {
            Ok(()) => Fmi2Status::Ok,
            Err(()) => bad_state(inst, func),
        }
    })
}

pub fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let func = Func::SetFmuState;
    with_handle::<M>(c, func, |inst, states| {
        non_null!(inst, func, state);
        match live_state::<M>(states, state) {
            Some(snap) => {
                inst.core.copy_from(&snap.core);
                inst.restored();
                Fmi2Status::Ok
            }
            None => bad_state(inst, func),
        }
    })
}

pub fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let func = Func::FreeFmuState;
    with_handle::<M>(c, func, |inst, states| {
        non_null!(inst, func, state);
        // SAFETY: non-null, points to the master's fmi2FMUstate variable.
        let handle = unsafe { *state };
        if handle.is_null() {
            return Fmi2Status::Ok;
        }
        let Some(k) = states.iter().position(|&s| s == handle.cast::<Snapshot<M>>()) else {
            return bad_state(inst, func);
        };
        let snap = states.swap_remove(k);
        // SAFETY: it was in the list, so it is live and came from
        // Box::into_raw; removed from the list first, it is reclaimed exactly
        // once. The master's variable is cleared so it cannot be passed
        // again through it.
        unsafe {
            (*snap).tag = 0;
            drop(Box::from_raw(snap));
            *state = std::ptr::null_mut();
        }
        Fmi2Status::Ok
    })
}

fn serialize_snapshot<M: Model>(
    inst: &mut Instance<M>,
    states: &[*mut Snapshot<M>],
    func: Func,
    state: Fmi2FmuState,
) -> Result<Vec<u8>, Fmi2Status> {
    if state.is_null() {
        inst.log.error(format_args!("{}: argument FMUstate is NULL", func.name()));
        return Err(Fmi2Status::Error);
    }
    let Some(snap) = live_state::<M>(states, state) else {
        return Err(bad_state(inst, func));
    };
    codec::serialize(&snap.core).map_err(|e| {
        inst.log.error(format_args!("{}: {e}", func.name()));
        Fmi2Status::Error
    })
}

pub fn serialized_fmu_state_size<M: Model>(c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status {
    let func = Func::SerializedFmuStateSize;
    with_handle::<M>(c, func, |inst, states| {
        non_null!(inst, func, size);
        match serialize_snapshot(inst, states, func, state) {
            Ok(bytes) => {
                // SAFETY: non-null, points to the master's size_t.
                unsafe { *size = bytes.len() };
                Fmi2Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    let func = Func::SerializeFmuState;
    with_handle::<M>(c, func, |inst, states| {
        non_null!(inst, func, bytes, size);
        let data = match serialize_snapshot(inst, states, func, state) {
            Ok(data) => data,
            Err(s) => return s,
        };
        if data.len() != size {
            inst.log.error(format_args!(
                "fmi2SerializeFMUstate: buffer is {size} bytes, the state needs {} (ask fmi2SerializedFMUstateSize)",
                data.len()
            ));
            return Fmi2Status::Error;
        }
        // SAFETY: non-null, the master provides `size` writable bytes.
        let out = unsafe { slice_mut(bytes.cast::<u8>(), size) };
        out.copy_from_slice(&data);
        Fmi2Status::Ok
    })
}

pub fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let func = Func::DeSerializeFmuState;
    with_handle::<M>(c, func, |inst, states| {
        non_null!(inst, func, bytes, size);
        non_null!(inst, func, state);
        // SAFETY: non-null (or size = 0); `size` readable bytes.
        let data = unsafe { slice(bytes.cast::<u8>(), size) };
        let core = match codec::deserialize::<M>(data, &inst.ctx) {
            Ok(core) => core,
            Err(e) => {
                inst.log.error(format_args!("fmi2DeSerializeFMUstate: rejected: {e}"));
                return Fmi2Status::Error;
            }
        };
        let put = |old: Option<&mut Core<M>>| match old {
            Some(old) => {
                *old = core;
                None
            }
            None => Some(core),
        };
        match store_state(states, state, put) {
            Ok(()) => Fmi2Status::Ok,
            Err(()) => bad_state(inst, func),
        }
    })
}

pub fn unsupported<M: Model>(c: Fmi2Component, func: Func) -> Fmi2Status {
    with_instance::<M>(c, func, |inst| {
        inst.log.error(format_args!("{}: not supported by {}", func.name(), M::MODEL_IDENTIFIER));
        Fmi2Status::Error
    })
}

pub fn do_step<M: Model>(c: Fmi2Component, current: f64, step: f64, _no_set_prior: c_int) -> Fmi2Status {
    with_instance::<M>(c, Func::DoStep, |inst| inst.do_step(current, step))
}

const DO_STEP_STATUS: c_int = FMI2_DO_STEP_STATUS;
const PENDING_STATUS: c_int = FMI2_PENDING_STATUS;
const LAST_SUCCESSFUL_TIME: c_int = FMI2_LAST_SUCCESSFUL_TIME;
const TERMINATED: c_int = FMI2_TERMINATED;

fn status_kind_ok(inst: &mut Instance<impl Model>, func: Func, kind: c_int) -> bool {
    if (DO_STEP_STATUS..=TERMINATED).contains(&kind) {
        return true;
    }
    inst.log.error(format_args!("{}: unknown fmi2StatusKind {kind}", func.name()));
    false
}

fn not_available(inst: &mut Instance<impl Model>, func: Func, kind: c_int) -> Fmi2Status {
    let what = match kind {
        DO_STEP_STATUS | PENDING_STATUS => {
            "only meaningful after fmi2DoStep returned fmi2Pending, which this FMU never does"
        }
        _ => "not provided for this status kind",
    };
    inst.log.warning(format_args!("{}: status kind {kind} is {what}", func.name()));
    Fmi2Status::Discard
}

/// The shared body of the five status functions: `answer` gives the value
/// for a status kind, or `None` where the status is not available
/// (`fmi2Discard`, as the standard says).
fn status_query<M: Model, T>(
    c: Fmi2Component,
    func: Func,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, c_int) -> Option<T>,
) -> Fmi2Status {
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, value);
        if !status_kind_ok(inst, func, kind) {
            return Fmi2Status::Error;
        }
        match answer(inst, kind) {
            Some(v) => {
                // SAFETY: non-null, points to the master's variable of the
                // function's value type.
                unsafe { *value = v };
                Fmi2Status::Ok
            }
            None => not_available(inst, func, kind),
        }
    })
}

pub fn get_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status {
    status_query::<M, _>(c, Func::GetStatus, kind, value, |_, _| None)
}

pub fn get_real_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    status_query::<M, _>(c, Func::GetRealStatus, kind, value, |inst, k| {
        (k == LAST_SUCCESSFUL_TIME).then_some(inst.core.time)
    })
}

pub fn get_integer_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status {
    status_query::<M, _>(c, Func::GetIntegerStatus, kind, value, |_, _| None)
}

/// `fmi2Terminated`: the models never ask the master to end the simulation.
pub fn get_boolean_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status {
    status_query::<M, _>(c, Func::GetBooleanStatus, kind, value, |_, k| (k == TERMINATED).then_some(0))
}

pub fn get_string_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut *const c_char) -> Fmi2Status {
    status_query::<M, _>(c, Func::GetStringStatus, kind, value, |_, _| None)
}

// ---- Model Exchange (FMI 2.0.4 §3.2). The length arguments nx and ni are
// checked against the model's numbers in `Instance` before any element is
// touched; the arrays are then exactly that long (FMI contract).

pub fn set_time<M: Model>(c: Fmi2Component, time: f64) -> Fmi2Status {
    with_instance::<M>(c, Func::SetTime, |inst| inst.set_time(time))
}

pub fn set_continuous_states<M: Model>(c: Fmi2Component, x: *const f64, nx: usize) -> Fmi2Status {
    let func = Func::SetContinuousStates;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, x, nx);
        // SAFETY: non-null (or nx = 0); the master provides nx states (FMI
        // contract). A wrong nx is refused before an element is read.
        let x = unsafe { slice(x, nx) };
        inst.set_continuous_states(x)
    })
}

pub fn enter_event_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Func::EnterEventMode, |inst| inst.enter_event_mode())
}

pub fn enter_continuous_time_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, Func::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode())
}

pub fn new_discrete_states<M: Model>(c: Fmi2Component, event_info: *mut Fmi2EventInfo) -> Fmi2Status {
    let func = Func::NewDiscreteStates;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, event_info);
        let update = match inst.new_discrete_states() {
            Ok(update) => update,
            Err(status) => return status,
        };
        let info = Fmi2EventInfo {
            new_discrete_states_needed: c_int::from(update.new_discrete_states_needed),
            terminate_simulation: c_int::from(update.terminate_simulation),
            nominals_of_continuous_states_changed: 0,
            values_of_continuous_states_changed: c_int::from(update.values_of_continuous_states_changed),
            next_event_time_defined: c_int::from(update.next_event_time.is_some()),
            next_event_time: update.next_event_time.unwrap_or(0.0),
        };
        // SAFETY: non-null; points to the master's fmi2EventInfo (FMI
        // contract), written as a whole.
        unsafe { *event_info = info };
        Fmi2Status::Ok
    })
}

pub fn completed_integrator_step<M: Model>(
    c: Fmi2Component,
    _no_set_prior: c_int,
    enter_event_mode: *mut c_int,
    terminate_simulation: *mut c_int,
) -> Fmi2Status {
    let func = Func::CompletedIntegratorStep;
    with_instance::<M>(c, func, |inst| {
        non_null!(inst, func, enter_event_mode);
        non_null!(inst, func, terminate_simulation);
        let status = inst.completed_integrator_step();
        // SAFETY: both non-null, pointing to the master's fmi2Boolean
        // variables (FMI contract). No step events, no termination.
        unsafe {
            *enter_event_mode = 0;
            *terminate_simulation = 0;
        }
        status
    })
}

/// The four functions that fill an array of nx or ni reals: null check of
/// the array (named in the message), then the instance's method, which
/// refuses an n that is not the model's before writing.
macro_rules! fill_reals {
    ($func:expr, $c:ident, $out:ident, $n:ident, $method:ident) => {{
        let func = $func;
        with_instance::<M>($c, func, |inst| {
            non_null!(inst, func, $out, $n);
            // SAFETY: non-null (or n = 0); the master provides room for n
            // reals (FMI contract), and nothing is written unless n is the
            // model's number.
            let out = unsafe { slice_mut($out, $n) };
            inst.$method(out)
        })
    }};
}

pub fn get_derivatives<M: Model>(c: Fmi2Component, derivatives: *mut f64, nx: usize) -> Fmi2Status {
    fill_reals!(Func::GetDerivatives, c, derivatives, nx, get_derivatives)
}

pub fn get_event_indicators<M: Model>(c: Fmi2Component, indicators: *mut f64, ni: usize) -> Fmi2Status {
    fill_reals!(Func::GetEventIndicators, c, indicators, ni, get_event_indicators)
}

pub fn get_continuous_states<M: Model>(c: Fmi2Component, x: *mut f64, nx: usize) -> Fmi2Status {
    fill_reals!(Func::GetContinuousStates, c, x, nx, get_continuous_states)
}

pub fn get_nominals_of_continuous_states<M: Model>(c: Fmi2Component, x_nominal: *mut f64, nx: usize) -> Fmi2Status {
    fill_reals!(Func::GetNominalsOfContinuousStates, c, x_nominal, nx, get_nominals)
}

#[cfg(all(test, target_arch = "x86_64", target_os = "linux"))]
mod tests {
    //! The C boundary itself: panics become fmi2Fatal, NULL pointers and
    //! foreign handles are refused, all through the generic entry points the
    //! exported symbols forward to.

    use super::*;
    use crate::vars::Variable;
    use crate::{DefaultExperiment, ModelResult, Vars};
    use std::sync::Mutex;

    static MESSAGES: Mutex<Vec<(i32, String)>> = Mutex::new(Vec::new());

    /// Non-variadic stand-in for the master's logger. Stable Rust cannot
    /// define a C-variadic function; on x86-64 System V the six arguments of
    /// the variadic call travel in the same registers as this function's
    /// parameters, so it reads exactly what the FMU passed.
    extern "C" fn logger(
        _env: *mut c_void,
        _name: *const c_char,
        status: Fmi2Status,
        _category: *const c_char,
        _format: *const c_char,
        message: *const c_char,
    ) {
        // SAFETY: the FMU passes a NUL-terminated message as the %s argument.
        let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
        MESSAGES.lock().unwrap().push((status as i32, text));
    }

    fn callbacks() -> Fmi2CallbackFunctions {
        type Plain = extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, *const c_char);
        type Variadic = unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...);
        // SAFETY: see `logger`; both are function pointers of the same size,
        // and the call convention matches for these argument types here.
        let variadic = unsafe { std::mem::transmute::<Plain, Variadic>(logger) };
        Fmi2CallbackFunctions {
            logger: Some(variadic),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        }
    }

    #[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
    struct Panicky;

    const TABLE: &[Variable] = &[
        Variable::input("u", 1, &[0.0], "input"),
        Variable::output("y", 1, "output"),
        Variable::string_parameter("label", "start", "a String parameter"),
    ];

    impl Model for Panicky {
        const MODEL_IDENTIFIER: &'static str = "Panicky";
        const MODEL_NAME: &'static str = "Panicky";
        const GUID: &'static str = "{panicky}";
        const DESCRIPTION: &'static str = "panics in doStep";
        const VARIABLES: &'static [Variable] = TABLE;
        const DEFAULT_EXPERIMENT: DefaultExperiment =
            DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 };
        fn new(_: &crate::Context) -> Self {
            Panicky
        }
        fn initialize(&mut self, _: &mut Vars, _: &crate::Context, _: f64, _: &mut Log) -> ModelResult {
            Ok(())
        }
        fn do_step(&mut self, vars: &mut Vars, _: f64, _: f64, _: &mut Log) -> ModelResult {
            if vars.scalar(0usize) > 0.5 {
                panic!("deliberate test panic");
            }
            Ok(())
        }
    }

    #[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
    struct Other;

    impl Model for Other {
        const MODEL_IDENTIFIER: &'static str = "Other";
        const MODEL_NAME: &'static str = "Other";
        const GUID: &'static str = "{other}";
        const DESCRIPTION: &'static str = "";
        const VARIABLES: &'static [Variable] = TABLE;
        const DEFAULT_EXPERIMENT: DefaultExperiment = Panicky::DEFAULT_EXPERIMENT;
        fn new(_: &crate::Context) -> Self {
            Other
        }
        fn initialize(&mut self, _: &mut Vars, _: &crate::Context, _: f64, _: &mut Log) -> ModelResult {
            Ok(())
        }
        fn do_step(&mut self, _: &mut Vars, _: f64, _: f64, _: &mut Log) -> ModelResult {
            Ok(())
        }
    }

    fn new_instance() -> Fmi2Component {
        let cb = callbacks();
        let c = instantiate::<Panicky>(c"p".as_ptr(), 1, c"{panicky}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(enter_initialization_mode::<Panicky>(c), Fmi2Status::Ok);
        assert_eq!(exit_initialization_mode::<Panicky>(c), Fmi2Status::Ok);
        c
    }

    #[test]
    fn a_panic_in_the_model_becomes_fmi2_fatal_and_is_logged() {
        let c = new_instance();
        let vr = [0u32];
        assert_eq!(set_real::<Panicky>(c, vr.as_ptr(), 1, [1.0].as_ptr()), Fmi2Status::Ok);
        assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 0), Fmi2Status::Fatal);
        assert!(MESSAGES.lock().unwrap().iter().any(|(s, m)| *s == 4 && m.contains("deliberate test panic")));
        // After fatal only fmi2FreeInstance is allowed.
        assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 0), Fmi2Status::Error);
        assert_eq!(reset::<Panicky>(c), Fmi2Status::Error);
        free_instance::<Panicky>(c);
    }

    #[test]
    fn null_pointers_and_foreign_handles_are_refused() {
        let c = new_instance();
        let mut out = [0.0];
        assert_eq!(get_real::<Panicky>(c, std::ptr::null(), 1, out.as_mut_ptr()), Fmi2Status::Error);
        assert_eq!(get_real::<Panicky>(c, [1u32].as_ptr(), 1, std::ptr::null_mut()), Fmi2Status::Error);
        // n = 0 with NULL arrays is fine.
        assert_eq!(get_real::<Panicky>(c, std::ptr::null(), 0, std::ptr::null_mut()), Fmi2Status::Ok);
        assert_eq!(get_real::<Panicky>(std::ptr::null_mut(), [1u32].as_ptr(), 1, out.as_mut_ptr()), Fmi2Status::Error);
        // String functions: a Real variable is refused, a NULL string too.
        let mut strings = [std::ptr::null::<c_char>()];
        assert_eq!(get_string::<Panicky>(c, [0u32].as_ptr(), 1, strings.as_mut_ptr()), Fmi2Status::Error);
        assert_eq!(set_string::<Panicky>(c, [2u32].as_ptr(), 1, [std::ptr::null()].as_ptr()), Fmi2Status::Error);
        assert!(
            MESSAGES.lock().unwrap().iter().any(|(_, m)| m.contains("label (value reference 2): the value is NULL"))
        );
        assert_eq!(get_string::<Panicky>(c, std::ptr::null(), 0, std::ptr::null_mut()), Fmi2Status::Ok);
        assert_eq!(get_string::<Panicky>(c, [9u32].as_ptr(), 1, strings.as_mut_ptr()), Fmi2Status::Error);
        assert!(
            MESSAGES.lock().unwrap().iter().any(|(_, m)| m.starts_with("fmi2GetString: unknown value reference 9"))
        );
        // A component of this model handed to another model's functions.
        assert_eq!(do_step::<Other>(c, 0.0, 0.1, 0), Fmi2Status::Error);
        assert_eq!(get_fmu_state::<Panicky>(c, std::ptr::null_mut()), Fmi2Status::Error);
        assert_eq!(set_fmu_state::<Panicky>(c, std::ptr::null_mut()), Fmi2Status::Error);
        let garbage = [0u8; 64];
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(
            deserialize_fmu_state::<Panicky>(c, garbage.as_ptr().cast(), garbage.len(), &mut state),
            Fmi2Status::Error
        );
        assert!(state.is_null());
        free_instance::<Panicky>(c);
        free_instance::<Panicky>(std::ptr::null_mut());
    }

    #[test]
    fn strings_travel_through_the_c_functions() {
        let cb = callbacks();
        let c = instantiate::<Panicky>(c"s".as_ptr(), 1, c"{panicky}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        let mut out = [std::ptr::null::<c_char>()];
        // As every getter: refused in Instantiated (FMI 2.0.4 §4.2.4), set is allowed.
        assert_eq!(get_string::<Panicky>(c, [2u32].as_ptr(), 1, out.as_mut_ptr()), Fmi2Status::Error);
        assert!(out[0].is_null());
        assert_eq!(set_string::<Panicky>(c, [2u32].as_ptr(), 1, [c"first.fis".as_ptr()].as_ptr()), Fmi2Status::Ok);
        assert_eq!(enter_initialization_mode::<Panicky>(c), Fmi2Status::Ok);
        assert_eq!(get_string::<Panicky>(c, [2u32].as_ptr(), 1, out.as_mut_ptr()), Fmi2Status::Ok);
        // SAFETY: the FMU returned a NUL-terminated string it owns.
        assert_eq!(unsafe { CStr::from_ptr(out[0]) }, c"first.fis");
        assert_eq!(set_string::<Panicky>(c, [2u32].as_ptr(), 1, [c"my.fis".as_ptr()].as_ptr()), Fmi2Status::Ok);
        assert_eq!(get_string::<Panicky>(c, [2u32].as_ptr(), 1, out.as_mut_ptr()), Fmi2Status::Ok);
        // SAFETY: as above.
        assert_eq!(unsafe { CStr::from_ptr(out[0]) }, c"my.fis");
        free_instance::<Panicky>(c);
    }

    #[test]
    fn instantiate_refuses_wrong_guid_type_and_missing_callbacks() {
        let cb = callbacks();
        let wrong = instantiate::<Panicky>(c"p".as_ptr(), 1, c"{nope}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(wrong.is_null());
        assert!(MESSAGES.lock().unwrap().iter().any(|(_, m)| m.contains("GUID \"{nope}\" does not match")));
        let me = instantiate::<Panicky>(c"p".as_ptr(), 0, c"{panicky}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(me.is_null(), "Model Exchange is not supported");
        let none =
            instantiate::<Panicky>(c"p".as_ptr(), 1, c"{panicky}".as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0);
        assert!(none.is_null());
        let no_logger = Fmi2CallbackFunctions { logger: None, ..cb };
        let c = instantiate::<Panicky>(c"p".as_ptr(), 1, c"{panicky}".as_ptr(), std::ptr::null(), &no_logger, 0, 0);
        assert!(c.is_null());
    }

    /// Counts live model values (every Core holds one), to see that FMU
    /// states are freed.
    static LIVE: std::sync::atomic::AtomicIsize = std::sync::atomic::AtomicIsize::new(0);

    #[derive(Debug)]
    struct Counted;

    // Every way a value comes into being counts: new, clone, deserialize.
    impl serde::Serialize for Counted {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.serialize_unit()
        }
    }
    impl<'de> serde::Deserialize<'de> for Counted {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            <() as serde::Deserialize>::deserialize(d)?;
            Ok(Counted::make())
        }
    }

    impl Counted {
        fn make() -> Self {
            LIVE.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            Counted
        }
        fn live() -> isize {
            LIVE.load(std::sync::atomic::Ordering::SeqCst)
        }
    }
    impl Clone for Counted {
        fn clone(&self) -> Self {
            Counted::make()
        }
    }
    impl Drop for Counted {
        fn drop(&mut self) {
            LIVE.fetch_sub(1, std::sync::atomic::Ordering::SeqCst);
        }
    }
    impl Model for Counted {
        const MODEL_IDENTIFIER: &'static str = "Counted";
        const MODEL_NAME: &'static str = "Counted";
        const GUID: &'static str = "{counted}";
        const DESCRIPTION: &'static str = "";
        const VARIABLES: &'static [Variable] = TABLE;
        const DEFAULT_EXPERIMENT: DefaultExperiment = Panicky::DEFAULT_EXPERIMENT;
        fn new(_: &crate::Context) -> Self {
            Counted::make()
        }
        fn initialize(&mut self, _: &mut Vars, _: &crate::Context, _: f64, _: &mut Log) -> ModelResult {
            Ok(())
        }
        fn do_step(&mut self, _: &mut Vars, _: f64, _: f64, _: &mut Log) -> ModelResult {
            Ok(())
        }
    }

    #[test]
    fn fmu_states_are_owned_by_their_instance_and_freed_with_it() {
        let cb = callbacks();
        let base = Counted::live();
        let c = instantiate::<Counted>(c"n".as_ptr(), 1, c"{counted}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(Counted::live(), base + 1, "the instance's own model");
        let mut a: Fmi2FmuState = std::ptr::null_mut();
        let mut b: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(get_fmu_state::<Counted>(c, &mut a), Fmi2Status::Ok);
        assert_eq!(get_fmu_state::<Counted>(c, &mut b), Fmi2Status::Ok);
        assert_eq!(Counted::live(), base + 3);
        // getFMUstate into a live state overwrites it in place.
        let a_before = a;
        assert_eq!(get_fmu_state::<Counted>(c, &mut a), Fmi2Status::Ok);
        assert_eq!(a, a_before);
        assert_eq!(Counted::live(), base + 3);
        // deSerialize into a live state overwrites it in place too: 100
        // calls allocate no new state (before: 100 states lost).
        let mut size = 0usize;
        assert_eq!(serialized_fmu_state_size::<Counted>(c, b, &mut size), Fmi2Status::Ok);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(serialize_fmu_state::<Counted>(c, b, bytes.as_mut_ptr(), size), Fmi2Status::Ok);
        let b_before = b;
        for _ in 0..100 {
            assert_eq!(deserialize_fmu_state::<Counted>(c, bytes.as_ptr(), size, &mut b), Fmi2Status::Ok);
        }
        assert_eq!(b, b_before);
        // A pointer that is not a live state of this instance is refused
        // without being read.
        let mut garbage = [0u64; 8];
        let mut fake: Fmi2FmuState = garbage.as_mut_ptr().cast();
        assert_eq!(set_fmu_state::<Counted>(c, fake), Fmi2Status::Error);
        assert_eq!(free_fmu_state::<Counted>(c, &mut fake), Fmi2Status::Error);
        assert_eq!(get_fmu_state::<Counted>(c, &mut fake), Fmi2Status::Error);
        assert_eq!(deserialize_fmu_state::<Counted>(c, bytes.as_ptr(), size, &mut fake), Fmi2Status::Error);
        // Freeing one state, then the instance with the other still live,
        // frees everything (before: the live state leaked).
        assert_eq!(free_fmu_state::<Counted>(c, &mut a), Fmi2Status::Ok);
        assert!(a.is_null());
        let mut stale = a_before;
        assert_eq!(free_fmu_state::<Counted>(c, &mut stale), Fmi2Status::Error, "a freed state is refused");
        assert_eq!(Counted::live(), base + 2, "the instance and state b");
        free_instance::<Counted>(c);
        assert_eq!(Counted::live(), base, "state b must be freed with its instance");
    }

    #[test]
    fn instantiate_messages_say_what_was_wrong() {
        let cb = callbacks();
        for fmu_type in [7, -1] {
            let c = instantiate::<Panicky>(c"p".as_ptr(), fmu_type, c"{panicky}".as_ptr(), std::ptr::null(), &cb, 0, 0);
            assert!(c.is_null());
            let log = MESSAGES.lock().unwrap();
            let m = log.iter().rev().find(|(_, m)| m.contains(&format!("fmuType {fmu_type} "))).unwrap();
            assert!(m.1.contains("not an fmi2Type") && !m.1.contains("Model Exchange,"), "{}", m.1);
        }
        let c = instantiate::<Panicky>(c"p".as_ptr(), 0, c"{panicky}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(c.is_null());
        assert!(MESSAGES.lock().unwrap().iter().any(|(_, m)| m.contains("fmuType 0 is Model Exchange")));
        let bad_guid = [b'{', 0xff, b'}', 0];
        let c = instantiate::<Panicky>(c"p".as_ptr(), 1, bad_guid.as_ptr().cast(), std::ptr::null(), &cb, 0, 0);
        assert!(c.is_null());
        assert!(
            MESSAGES.lock().unwrap().iter().any(|(_, m)| m.contains("GUID \"{\u{fffd}}\", which is not valid UTF-8")),
            "{:?}",
            MESSAGES.lock().unwrap().last()
        );
        let c = new_instance();
        let bad = [b'l', 0xfe, 0];
        let cats = [bad.as_ptr().cast::<c_char>()];
        assert_eq!(set_debug_logging::<Panicky>(c, 1, 1, cats.as_ptr()), Fmi2Status::Error);
        assert!(
            MESSAGES
                .lock()
                .unwrap()
                .iter()
                .any(|(_, m)| m.contains("category name is \"l\u{fffd}\", which is not valid UTF-8"))
        );
        assert_eq!(setup_experiment::<Panicky>(c, 1, f64::NAN, 0.0, 0, 0.0), Fmi2Status::Error, "state is past setup");
        free_instance::<Panicky>(c);
        let c = instantiate::<Panicky>(c"p".as_ptr(), 1, c"{panicky}".as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert_eq!(setup_experiment::<Panicky>(c, 1, f64::NAN, 0.0, 0, 0.0), Fmi2Status::Error);
        assert_eq!(setup_experiment::<Panicky>(c, 1, -1.0, 0.0, 0, 0.0), Fmi2Status::Error);
        assert_eq!(setup_experiment::<Panicky>(c, 0, f64::NAN, 0.0, 0, 0.0), Fmi2Status::Ok, "undefined: ignored");
        free_instance::<Panicky>(c);
    }

    #[test]
    fn fmu_states_round_trip_through_the_c_functions() {
        let c = new_instance();
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(get_fmu_state::<Panicky>(c, &mut state), Fmi2Status::Ok);
        let mut size = 0usize;
        assert_eq!(serialized_fmu_state_size::<Panicky>(c, state, &mut size), Fmi2Status::Ok);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(serialize_fmu_state::<Panicky>(c, state, bytes.as_mut_ptr(), size - 1), Fmi2Status::Error);
        assert_eq!(serialize_fmu_state::<Panicky>(c, state, bytes.as_mut_ptr(), size), Fmi2Status::Ok);
        let mut copy: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(deserialize_fmu_state::<Panicky>(c, bytes.as_ptr(), size, &mut copy), Fmi2Status::Ok);
        assert_eq!(set_fmu_state::<Panicky>(c, copy), Fmi2Status::Ok);
        assert_eq!(free_fmu_state::<Panicky>(c, &mut state), Fmi2Status::Ok);
        assert!(state.is_null());
        assert_eq!(free_fmu_state::<Panicky>(c, &mut copy), Fmi2Status::Ok);
        free_instance::<Panicky>(c);
    }
}
