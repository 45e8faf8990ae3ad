//! The C boundary of quadsim: every `unsafe` of the crate is in this module.
//!
//! quadsim is an FMI 2.0 master. It loads an FMU's shared library (`libloading`), resolves the
//! FMI 2.0 Co-Simulation functions it calls, and wraps them in a safe API: [`Library`] (the
//! loaded binary and its function pointers) and [`Instance`] (one `fmi2Component`, freed on
//! drop). The rest of the crate is `#![forbid(unsafe_code)]`.
//!
//! The rules every `SAFETY:` comment below rests on:
//!
//! * **Signatures.** Each symbol is resolved with the signature of the FMI 2.0 standard
//!   (`fmi2Functions.h`, `fmi2FunctionTypes.h`); statuses and booleans are read as C `int`, so a
//!   foreign FMU answering a value outside `fmi2Status` is reported, never undefined behaviour.
//! * **Lifetime.** An [`Instance`] holds an `Arc` of its [`Library`], so the code its function
//!   pointers point into stays loaded until the last instance is freed; the component is used
//!   only between a successful `fmi2Instantiate` and the `fmi2FreeInstance` of `Drop`, which
//!   runs once.
//! * **Exclusivity.** Every call on a component takes `&mut Instance`, and an `Instance` is
//!   neither `Send` nor `Sync` (it holds a raw pointer): one thread calls one component at a
//!   time, as FMI 2.0 requires. Separate instances of one library may be used on separate
//!   threads only because this project's FMUs keep all state in the instance (no globals); a
//!   foreign FMU that is not thread-safe must be run with `--jobs 1`.
//! * **Buffers.** Value-reference and value slices are passed with their common length (checked
//!   before the call); strings are NUL-terminated `CStr`s borrowed for the call.
//! * **The callbacks** (`fmi2CallbackFunctions`) are boxed in the instance, so the pointer the
//!   FMU may keep stays valid until `fmi2FreeInstance`; memory comes from the C library's
//!   `calloc` / `free`, as the standard asks.

#![allow(unsafe_code)]

use std::ffi::{CStr, c_char, c_int, c_void};
use std::fmt;
use std::io::Write;
use std::path::Path;
use std::ptr::NonNull;
use std::sync::Arc;

use fmi2_cs::types::{FMI2_COSIMULATION, Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Status};

/// `fmi2Component`.
type Component = *mut c_void;

type InstantiateFn = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Fmi2CallbackFunctions,
    c_int,
    c_int,
) -> Component;
type FreeInstanceFn = unsafe extern "C" fn(Component);
type SetupExperimentFn = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int;
type ComponentFn = unsafe extern "C" fn(Component) -> c_int;
type GetRealFn = unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> c_int;
type SetRealFn = unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> c_int;
type GetIntFn = unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int;
type SetIntFn = unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int;
type SetStringFn = unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char) -> c_int;
type DoStepFn = unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int;

// SAFETY: the C library's `calloc` and `free` (linked by std on every Unix target), declared with
// their C signatures; FMI 2.0's `allocateMemory` / `freeMemory` callbacks have exactly these.
unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// What an FMI function answered: the `int` itself, an `fmi2Status` ([`Status::Ok`] ..
/// [`Status::Pending`]) or a number outside it. A plain `int` rather than an enum, so the step
/// path's check of each call is one comparison ([`Status::is_ok`]) with nothing converted.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Status(c_int);

#[allow(non_upper_case_globals)]
impl Status {
    pub const Ok: Self = Self(0);
    pub const Warning: Self = Self(1);
    pub const Discard: Self = Self(2);
    pub const Error: Self = Self(3);
    pub const Fatal: Self = Self(4);
    pub const Pending: Self = Self(5);

    #[inline(always)]
    fn from_c(code: c_int) -> Self {
        Self(code)
    }

    /// `fmi2OK` or `fmi2Warning`: the call did what was asked.
    #[inline(always)]
    pub fn is_ok(self) -> bool {
        (self.0 as u32) <= 1
    }

    /// The `int` the function answered.
    pub fn code(self) -> c_int {
        self.0
    }

    fn name(self) -> Option<&'static str> {
        ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"].get(self.0 as usize).copied()
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name() {
            Some(name) => f.write_str(name),
            None => write!(f, "{} (not an fmi2Status)", self.0),
        }
    }
}

impl fmt::Debug for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// The FMI 2.0 functions quadsim calls, resolved once per library.
#[derive(Clone, Copy)]
struct Functions {
    instantiate: InstantiateFn,
    free_instance: FreeInstanceFn,
    setup_experiment: SetupExperimentFn,
    enter_initialization_mode: ComponentFn,
    exit_initialization_mode: ComponentFn,
    terminate: ComponentFn,
    get_real: GetRealFn,
    set_real: SetRealFn,
    get_boolean: GetIntFn,
    set_integer: SetIntFn,
    set_boolean: SetIntFn,
    set_string: SetStringFn,
    do_step: DoStepFn,
}

/// A loaded FMU binary and its FMI 2.0 functions. `Send + Sync`: the library handle and plain
/// function pointers (see the module's rule on separate instances).
pub struct Library {
    functions: Functions,
    // Declared after `functions` (plain pointers, nothing to drop): unloaded last, when the
    // last `Arc` (the last instance included) goes.
    _library: libloading::Library,
}

impl Library {
    /// `dlopen`s the binary and resolves the functions; the error names the missing symbol.
    pub fn load(path: &Path) -> Result<Arc<Self>, String> {
        // SAFETY: loading runs the library's initializers. An FMU's binary is code the user
        // chose to run, as with any importer; this project's FMUs (Rust cdylibs) have no
        // initializers beyond the Rust runtime's.
        let library = unsafe { libloading::Library::new(path) }.map_err(|e| format!("cannot load: {e}"))?;
        macro_rules! symbol {
            ($ty:ty, $name:literal) => {
                // SAFETY: the symbol is the FMI 2.0 function of this name, and the type it is
                // read as is that function's signature in the standard (statuses as `int`);
                // the copied pointer is only called while `_library` keeps the code loaded.
                *unsafe { library.get::<$ty>(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| format!("no function {}: {e}", $name))?
            };
        }
        let functions = Functions {
            instantiate: symbol!(InstantiateFn, "fmi2Instantiate"),
            free_instance: symbol!(FreeInstanceFn, "fmi2FreeInstance"),
            setup_experiment: symbol!(SetupExperimentFn, "fmi2SetupExperiment"),
            enter_initialization_mode: symbol!(ComponentFn, "fmi2EnterInitializationMode"),
            exit_initialization_mode: symbol!(ComponentFn, "fmi2ExitInitializationMode"),
            terminate: symbol!(ComponentFn, "fmi2Terminate"),
            get_real: symbol!(GetRealFn, "fmi2GetReal"),
            set_real: symbol!(SetRealFn, "fmi2SetReal"),
            get_boolean: symbol!(GetIntFn, "fmi2GetBoolean"),
            set_integer: symbol!(SetIntFn, "fmi2SetInteger"),
            set_boolean: symbol!(SetIntFn, "fmi2SetBoolean"),
            set_string: symbol!(SetStringFn, "fmi2SetString"),
            do_step: symbol!(DoStepFn, "fmi2DoStep"),
        };
        Ok(Arc::new(Self { functions, _library: library }))
    }
}

/// The logger quadsim gives every instance, as a plain (non-variadic) function.
///
/// `fmi2CallbackLogger` is C-variadic: `(env, instanceName, status, category, message, ...)`,
/// `message` a printf format. Stable Rust cannot define a C-variadic function, so this one takes
/// exactly one argument after the format and is stored as the variadic type (see [`callbacks`]).
/// That is sound where a variadic call passes its first six integer/pointer arguments exactly as
/// a call of this fixed signature does: on x86-64 System V (rdi, rsi, rdx, rcx, r8, r9; `al`,
/// the vector-register count of a variadic call, is ignored by a non-variadic callee) and on
/// AArch64 Linux (x0..x7). quadsim loads `binaries/linux64` only, i.e. x86-64 Linux.
///
/// This project's FMUs always call it with the format `"%s"` and the message as the one string
/// argument (`fmi2-cs`'s `CLogger`); then the argument is read and printed. For any other format
/// (a foreign FMU's `"%d steps"`, say) the argument is never read — nothing says it is a string,
/// or that it exists — and the format is printed as it is, directives uninterpreted. Only
/// warnings and worse are printed, to stderr, with the instance name; nothing here can panic
/// (write errors are ignored) and nothing allocates unless a string is not UTF-8.
extern "C" fn logger(
    _env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    _category: *const c_char,
    message: *const c_char,
    argument: *const c_char,
) {
    let status = Status::from_c(status);
    if matches!(status, Status::Ok | Status::Pending) {
        return;
    }
    let text = |p: *const c_char| -> Option<&CStr> {
        // SAFETY: a non-null string pointer an FMU passes to the logger is a NUL-terminated
        // string valid for the duration of the call (FMI 2.0, fmi2CallbackLogger).
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
    };
    let name = text(instance_name).map_or("?".into(), CStr::to_string_lossy);
    let format = text(message);
    let shown = match format {
        // SAFETY (of reading `argument`): the format is exactly "%s", so the caller passed one
        // `const char*` after it (the printf contract), which `text` reads as above.
        Some(f) if f == c"%s" => text(argument),
        other => other,
    };
    let shown = shown.map_or("".into(), CStr::to_string_lossy);
    let _ = writeln!(std::io::stderr().lock(), "[{status} {name}] {shown}");
}

/// The callback struct of every instance: [`logger`] as the variadic logger, the C allocator.
fn callbacks() -> Box<Fmi2CallbackFunctions> {
    type Plain = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);
    type Variadic = unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...);
    // SAFETY: both are `extern "C"` function pointers of the same size; the call through the
    // variadic type reaches `logger` with the arguments it reads (see `logger`: x86-64 System V
    // passes them in the same registers; `Fmi2Status` is a C `int`).
    let variadic: Variadic = unsafe { std::mem::transmute::<Plain, Variadic>(logger) };
    let logger: Fmi2CallbackLogger = Some(variadic);
    Box::new(Fmi2CallbackFunctions {
        logger,
        allocate_memory: Some(calloc),
        free_memory: Some(free),
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    })
}

/// One `fmi2Component` of a [`Library`]; dropping it calls `fmi2FreeInstance`.
pub struct Instance {
    library: Arc<Library>,
    component: NonNull<c_void>,
    _callbacks: Box<Fmi2CallbackFunctions>,
}

impl Instance {
    /// `fmi2Instantiate(name, fmi2CoSimulation, guid, resources, callbacks, visible = false,
    /// loggingOn)`; `None` when the FMU answers NULL (it has logged why).
    pub fn new(library: &Arc<Library>, name: &CStr, guid: &CStr, resources: &CStr, logging_on: bool) -> Option<Self> {
        let callbacks = callbacks();
        // SAFETY: the strings are NUL-terminated and outlive the call (the FMU copies what it
        // keeps); `callbacks` is boxed in the returned instance, so its address stays valid
        // until fmi2FreeInstance.
        let component = unsafe {
            (library.functions.instantiate)(
                name.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                0,
                c_int::from(logging_on),
            )
        };
        Some(Self { library: Arc::clone(library), component: NonNull::new(component)?, _callbacks: callbacks })
    }

    fn f(&self) -> &Functions {
        &self.library.functions
    }

    /// `fmi2SetupExperiment(toleranceDefined = false, 0, start, stopTimeDefined = true, stop)`.
    pub fn setup_experiment(&mut self, start: f64, stop: f64) -> Status {
        // SAFETY: a live component of this library (module rules), plain numbers.
        Status::from_c(unsafe { (self.f().setup_experiment)(self.component.as_ptr(), 0, 0.0, start, 1, stop) })
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: a live component of this library.
        Status::from_c(unsafe { (self.f().enter_initialization_mode)(self.component.as_ptr()) })
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: a live component of this library.
        Status::from_c(unsafe { (self.f().exit_initialization_mode)(self.component.as_ptr()) })
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: a live component of this library.
        Status::from_c(unsafe { (self.f().terminate)(self.component.as_ptr()) })
    }

    /// `fmi2GetReal`; `vrs` and `out` have the same length (panics otherwise: a caller's bug).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        assert_eq!(vrs.len(), out.len(), "fmi2GetReal: as many values as references");
        // SAFETY: a live component; both buffers hold `vrs.len()` elements, `out` writable.
        Status::from_c(unsafe {
            (self.f().get_real)(self.component.as_ptr(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len(), "fmi2SetReal: as many values as references");
        // SAFETY: a live component; both buffers hold `vrs.len()` elements.
        Status::from_c(unsafe {
            (self.f().set_real)(self.component.as_ptr(), vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetBoolean` (`fmi2Boolean` is a C `int`).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [c_int]) -> Status {
        assert_eq!(vrs.len(), out.len(), "fmi2GetBoolean: as many values as references");
        // SAFETY: a live component; both buffers hold `vrs.len()` elements, `out` writable.
        Status::from_c(unsafe {
            (self.f().get_boolean)(self.component.as_ptr(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[c_int]) -> Status {
        assert_eq!(vrs.len(), values.len(), "fmi2SetInteger: as many values as references");
        // SAFETY: a live component; both buffers hold `vrs.len()` elements.
        Status::from_c(unsafe {
            (self.f().set_integer)(self.component.as_ptr(), vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[c_int]) -> Status {
        assert_eq!(vrs.len(), values.len(), "fmi2SetBoolean: as many values as references");
        // SAFETY: a live component; both buffers hold `vrs.len()` elements.
        Status::from_c(unsafe {
            (self.f().set_boolean)(self.component.as_ptr(), vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetString` of one variable.
    pub fn set_string(&mut self, vr: u32, value: &CStr) -> Status {
        let p = [value.as_ptr()];
        // SAFETY: a live component; one reference, one NUL-terminated string borrowed for the
        // call (the FMU copies it).
        Status::from_c(unsafe { (self.f().set_string)(self.component.as_ptr(), &vr, 1, p.as_ptr()) })
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        // SAFETY: a live component of this library, plain numbers.
        Status::from_c(unsafe { (self.f().do_step)(self.component.as_ptr(), t, h, 1) })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the component came from this library's fmi2Instantiate and is freed once,
        // here; nothing uses it afterwards. The callbacks box is dropped after this call.
        unsafe { (self.library.functions.free_instance)(self.component.as_ptr()) }
    }
}
