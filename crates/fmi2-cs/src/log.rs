//! Logging through the master's `fmi2CallbackLogger`, by category.
//!
//! Messages are formatted into a buffer the instance keeps, so logging on
//! the step path allocates only when a message outgrows it; a disabled
//! category formats nothing. The message always reaches the C logger as the
//! argument of a `"%s"` format, never as the format string itself.

use std::ffi::{CStr, CString};
use std::fmt::{self, Write as _};

use crate::types::Fmi2Status;

/// Where log messages go: the master's `fmi2CallbackLogger` (implemented
/// at the C boundary, [`crate::ffi`]), or nowhere. The message is already
/// formatted; the sink passes it to the C logger as the argument of `"%s"`.
pub trait Sink {
    fn emit(&self, instance_name: &CStr, status: Fmi2Status, category: &CStr, message: &CStr);
}

/// Log categories declared in `<LogCategories>` and honoured by
/// `fmi2SetDebugLogging`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Faults switching on, touch-down, crash, lift-off, presets applied.
    Events = 0,
    Warning = 1,
    Error = 2,
    Fatal = 3,
    /// Every FMI call with its arguments (verbose).
    Calls = 4,
}

pub const CATEGORIES: [(Category, &CStr, &str); 5] = [
    (Category::Events, c"logEvents", "Model events: fault injection, touch-down, crash, presets"),
    (Category::Warning, c"logStatusWarning", "Calls that return fmi2Warning"),
    (Category::Error, c"logStatusError", "Calls that return fmi2Error, with the reason"),
    (Category::Fatal, c"logStatusFatal", "Calls that return fmi2Fatal (caught panics)"),
    (Category::Calls, c"logCalls", "Every FMI function call (verbose)"),
];

/// Name accepted by `fmi2SetDebugLogging` that switches every category.
pub const ALL_CATEGORIES: &str = "logAll";

pub struct Log {
    sink: Option<Box<dyn Sink>>,
    instance_name: CString,
    enabled: [bool; 5],
    buf: String,
    cbuf: Vec<u8>,
    /// For tests of model code without a C logger: messages are kept here.
    captured: Option<Vec<String>>,
}

impl Log {
    /// Errors and fatal errors are always on (a master that passes
    /// `loggingOn = false` still learns why a call failed); events and
    /// warnings follow `logging_on`; call tracing is off until
    /// `fmi2SetDebugLogging` asks for it.
    pub fn new(sink: Option<Box<dyn Sink>>, instance_name: CString, logging_on: bool) -> Self {
        Log {
            sink,
            instance_name,
            enabled: [logging_on, logging_on, true, true, false],
            buf: String::with_capacity(512),
            cbuf: Vec::with_capacity(512),
            captured: None,
        }
    }

    /// A log that keeps its messages (every category on), for tests.
    pub fn capture() -> Self {
        let mut log = Log::new(None, CString::from(c"test"), true);
        log.enabled = [true; 5];
        log.captured = Some(Vec::new());
        log
    }

    pub fn captured(&self) -> &[String] {
        self.captured.as_deref().unwrap_or(&[])
    }

    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    pub fn set_enabled(&mut self, category: Category, on: bool) {
        self.enabled[category as usize] = on;
    }

    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; 5];
    }

    /// Switches off every category but errors and fatal errors, returning
    /// what was on for [`Log::unmute`].
    pub fn mute(&mut self) -> [bool; 5] {
        let was = self.enabled;
        self.enabled = [false, false, true, true, false];
        was
    }

    pub fn unmute(&mut self, was: [bool; 5]) {
        self.enabled = was;
    }

    pub fn event(&mut self, args: fmt::Arguments) {
        self.write(Category::Events, Fmi2Status::Ok, args);
    }

    pub fn warning(&mut self, args: fmt::Arguments) {
        self.write(Category::Warning, Fmi2Status::Warning, args);
    }

    pub fn error(&mut self, args: fmt::Arguments) {
        self.write(Category::Error, Fmi2Status::Error, args);
    }

    pub fn fatal(&mut self, args: fmt::Arguments) {
        self.write(Category::Fatal, Fmi2Status::Fatal, args);
    }

    pub fn call(&mut self, args: fmt::Arguments) {
        self.write(Category::Calls, Fmi2Status::Ok, args);
    }

    /// The enabled test inline (every FMI call passes here with `logCalls` off); the
    /// formatting out of line.
    #[inline]
    fn write(&mut self, category: Category, status: Fmi2Status, args: fmt::Arguments) {
        if self.is_enabled(category) {
            self.emit(category, status, args);
        }
    }

    #[inline(never)]
    fn emit(&mut self, category: Category, status: Fmi2Status, args: fmt::Arguments) {
        self.buf.clear();
        // Writing into a String cannot fail.
        let _ = self.buf.write_fmt(args);
        if let Some(captured) = &mut self.captured {
            captured.push(self.buf.clone());
        }
        let Some(sink) = &self.sink else { return };
        self.cbuf.clear();
        // An interior NUL would cut the C string short; show it instead.
        self.cbuf.extend(self.buf.bytes().map(|b| if b == 0 { b'?' } else { b }));
        self.cbuf.push(0);
        let message = CStr::from_bytes_with_nul(&self.cbuf).unwrap_or(c"(message lost)");
        sink.emit(&self.instance_name, status, CATEGORIES[category as usize].1, message);
    }
}
