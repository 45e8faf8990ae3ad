//! Variable metadata (the single source of truth for `modelDescription.xml`)
//! and the flat value store that the FMI layer reads and writes.
//!
//! A model declares its variables once, as a table of [`Variable`] rows
//! (through [`variables!`](crate::variables)). An array row `motor_cmd` with
//! `len = 4` becomes the scalar variables `motor_cmd[1]` … `motor_cmd[4]`
//! (FMI structured naming, 1-based). Value references are assigned in table
//! order, one per scalar, starting at 0, so the value reference of element
//! `k` of row `g` is `offset(g) + k`. The XML generator and the store both
//! derive from the same table, so they cannot disagree.

use std::ffi::{CStr, CString};

/// FMI base type of a variable. Real, Integer and Boolean values are stored
/// as `f64` (Integer and Boolean are exact in `f64`: |i| < 2^53, 0/1);
/// String values (scalar parameters only, e.g. a rule-base file name) as
/// C strings beside them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// A Model Exchange continuous state or its derivative (FMI `local`):
    /// written by the model, read by the master, never set with `fmi2Set*`.
    Local,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Set only before `fmi2ExitInitializationMode`.
    Fixed,
    /// May also be changed between steps.
    Tunable,
    Discrete,
    Continuous,
}

/// What happens to a value outside `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutOfRange {
    /// `fmi2Set*` fails with `fmi2Error` naming the variable and its range.
    Reject,
    /// The value is clamped into range (documented in the description).
    Clamp,
}

/// One row of a model's variable table: a scalar (`len == 1`) or an array.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub len: usize,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// Start values: empty for outputs, one value (broadcast to every
    /// element) or exactly `len` values.
    pub start: &'static [f64],
    /// Start value of a String variable (empty for the other types).
    pub start_text: &'static str,
    /// Unit name from [`crate::units::UNITS`]; `None` for dimensionless.
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub out_of_range: OutOfRange,
    pub description: &'static str,
    /// A derivative row: the name of the continuous-state row (same `len`)
    /// it is the time derivative of (Model Exchange).
    pub derivative_of: Option<&'static str>,
    /// Nominal value of a continuous state (`fmi2GetNominalsOfContinuousStates`
    /// and the `nominal` attribute); `None` = 1.
    pub nominal: Option<f64>,
    /// Rows (by name) this output or derivative depends on directly, for
    /// `<ModelStructure>` (every element of each row). Empty = none.
    pub depends_on: &'static [&'static str],
}

/// A struct whose fields are FMI variables, each declared once with `#[derive(VariableGroup)]`
/// (see the `fmi2-derive` crate): its rows of the variable table, and the struct read from and
/// written into the value store from the value reference `at` of its first field. A table takes
/// a group with a `Row => group Type` line of [`variables!`](crate::variables).
pub trait VariableGroup: Sized {
    /// The group's rows, in field order.
    const ROWS: &'static [Variable];
    /// The value references the rows take (the sum of their lengths).
    const SIZE: usize;
    /// The struct from the store (parameters at initialization, inputs at a step).
    fn read(vars: &Vars, at: usize) -> Self;
    /// Every field into the store (outputs; model side, not "set by the master").
    fn write(&self, vars: &mut Vars, at: usize);
    /// Every field the master has not set (a preset filling in defaults).
    fn write_defaults(&self, vars: &mut Vars, at: usize);
}

/// The rows of `parts` one after the other, as one array of `N` rows (`N` must be their total):
/// how a table is assembled from single rows and [`VariableGroup`]s at compile time.
pub const fn concat_rows<const N: usize>(parts: &[&[Variable]]) -> [Variable; N] {
    let mut out = [Variable::BLANK; N];
    let (mut i, mut p) = (0, 0);
    while p < parts.len() {
        let part = parts[p];
        let mut k = 0;
        while k < part.len() {
            out[i] = part[k];
            i += 1;
            k += 1;
        }
        p += 1;
    }
    assert!(i == N, "concat_rows: N is not the number of rows");
    out
}

/// `rows` (a group's, [`VariableGroup::ROWS`]) with other start values: `starts` pairs a row's
/// name with its new start, for a table whose model starts elsewhere than the group's declaration
/// (`Row => group Type where { "name" = value }` in [`variables!`](crate::variables)). Evaluated
/// at compile time; a name that is not a row of the group fails the build.
pub const fn with_starts<const N: usize>(rows: &[Variable], starts: &[(&str, &'static [f64])]) -> [Variable; N] {
    let mut out = [Variable::BLANK; N];
    let mut i = 0;
    while i < N {
        out[i] = rows[i];
        i += 1;
    }
    let mut s = 0;
    while s < starts.len() {
        let (name, start) = starts[s];
        let mut found = false;
        let mut i = 0;
        while i < N {
            if const_str_eq(out[i].name, name) {
                out[i].start = start;
                found = true;
            }
            i += 1;
        }
        assert!(found, "with_starts: a name is not a row of the group");
        s += 1;
    }
    out
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The value reference of element 0 of row `row` of `table` (the sum of the lengths before it).
pub const fn first_vr(table: &[Variable], row: usize) -> usize {
    let (mut vr, mut g) = (0, 0);
    while g < row {
        vr += table[g].len;
        g += 1;
    }
    vr
}

impl Variable {
    /// A placeholder row (for building tables at compile time).
    pub const BLANK: Variable = Variable::base("", 1, VarType::Real, Causality::Parameter, Variability::Fixed, &[], "");

    const fn base(
        name: &'static str,
        len: usize,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        start: &'static [f64],
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            len,
            ty,
            causality,
            variability,
            start,
            start_text: "",
            unit: None,
            min: None,
            max: None,
            out_of_range: OutOfRange::Reject,
            description,
            derivative_of: None,
            nominal: None,
            depends_on: &[],
        }
    }

    /// A fixed Real parameter.
    pub const fn parameter(name: &'static str, len: usize, start: &'static [f64], description: &'static str) -> Self {
        Self::base(name, len, VarType::Real, Causality::Parameter, Variability::Fixed, start, description)
    }

    /// A fixed Integer parameter.
    pub const fn integer_parameter(name: &'static str, start: i32, description: &'static str) -> Self {
        let start: &'static [f64] = match start {
            // `&[start as f64]` is not promotable to 'static in a const fn,
            // so small integers are looked up in a static table.
            0..=15 => std::slice::from_ref(&SMALL_INTEGERS[start as usize]),
            _ => panic!("integer_parameter start must be in 0..=15"),
        };
        Self::base(name, 1, VarType::Integer, Causality::Parameter, Variability::Fixed, start, description)
    }

    /// A fixed String parameter (scalar), e.g. the path of a rule-base file.
    pub const fn string_parameter(name: &'static str, start: &'static str, description: &'static str) -> Self {
        let mut v = Self::base(name, 1, VarType::String, Causality::Parameter, Variability::Fixed, &[], description);
        v.start_text = start;
        v
    }

    /// A continuous Real input.
    pub const fn input(name: &'static str, len: usize, start: &'static [f64], description: &'static str) -> Self {
        Self::base(name, len, VarType::Real, Causality::Input, Variability::Continuous, start, description)
    }

    /// A continuous Real output.
    pub const fn output(name: &'static str, len: usize, description: &'static str) -> Self {
        Self::base(name, len, VarType::Real, Causality::Output, Variability::Continuous, &[], description)
    }

    /// A discrete Integer output.
    pub const fn integer_output(name: &'static str, description: &'static str) -> Self {
        Self::base(name, 1, VarType::Integer, Causality::Output, Variability::Discrete, &[], description)
    }

    /// A discrete Boolean output.
    pub const fn boolean_output(name: &'static str, description: &'static str) -> Self {
        Self::base(name, 1, VarType::Boolean, Causality::Output, Variability::Discrete, &[], description)
    }

    /// A Model Exchange continuous state (Real, `local`, continuous, no
    /// start: its initial value is calculated at initialization).
    pub const fn state(name: &'static str, len: usize, description: &'static str) -> Self {
        Self::base(name, len, VarType::Real, Causality::Local, Variability::Continuous, &[], description)
    }

    /// The time derivative of the continuous-state row `of` (same `len`),
    /// named `der(...)` element by element.
    pub const fn derivative(name: &'static str, of: &'static str, len: usize, description: &'static str) -> Self {
        let mut v = Self::state(name, len, description);
        v.derivative_of = Some(of);
        v
    }

    pub const fn nominal(mut self, nominal: f64) -> Self {
        self.nominal = Some(nominal);
        self
    }

    /// The rows (by name) an output or a derivative depends on directly.
    pub const fn depends_on(mut self, rows: &'static [&'static str]) -> Self {
        self.depends_on = rows;
        self
    }

    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub const fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// Out-of-range values are clamped instead of rejected.
    pub const fn clamped(mut self) -> Self {
        self.out_of_range = OutOfRange::Clamp;
        self
    }

    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    /// Replaces the start values (e.g. an Integer parameter whose start is
    /// outside the small table [`Variable::integer_parameter`] looks up).
    pub const fn start(mut self, start: &'static [f64]) -> Self {
        self.start = start;
        self
    }

    /// Start value of element `k` (0-based), if the variable has one.
    pub fn start_of(&self, k: usize) -> Option<f64> {
        match self.start.len() {
            0 => None,
            1 => Some(self.start[0]),
            _ => Some(self.start[k]),
        }
    }

    /// FMI name of element `k` (0-based): `name` or `name[k+1]`; a
    /// derivative row's elements are `der(state[k+1])` (FMI structured
    /// naming puts the index inside `der(...)`).
    pub fn element_name(&self, k: usize) -> String {
        match self.derivative_of {
            Some(of) if self.len > 1 => format!("der({of}[{}])", k + 1),
            Some(of) => format!("der({of})"),
            None if self.len == 1 => self.name.to_string(),
            None => format!("{}[{}]", self.name, k + 1),
        }
    }
}

static SMALL_INTEGERS: [f64; 16] =
    [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0];

/// Checks a variable table for the mistakes that would make a broken
/// model description: duplicate names, wrong start-value counts, start
/// values missing on inputs/parameters or present on outputs, unknown
/// units, start values outside their own range.
pub fn check_table(table: &[Variable]) -> Result<(), String> {
    for (i, v) in table.iter().enumerate() {
        if v.len == 0 {
            return Err(format!("{}: len must be at least 1", v.name));
        }
        if table[..i].iter().any(|w| w.name == v.name) {
            return Err(format!("{}: declared twice", v.name));
        }
        if v.ty == VarType::String {
            if v.len != 1 || v.unit.is_some() || v.min.is_some() || v.max.is_some() || !v.start.is_empty() {
                return Err(format!("{}: String variables are scalars without unit, range or numeric start", v.name));
            }
            if v.start_text.contains('\0') {
                return Err(format!("{}: start text contains NUL", v.name));
            }
            continue;
        }
        if let Some(of) = v.derivative_of {
            match table.iter().find(|w| w.name == of) {
                Some(w) if w.causality == Causality::Local && w.derivative_of.is_none() && w.len == v.len => {}
                _ => return Err(format!("{}: derivative_of {of:?} is not a state row of {} elements", v.name, v.len)),
            }
        }
        if let Some(dep) = v.depends_on.iter().find(|d| !table.iter().any(|w| w.name == **d)) {
            return Err(format!("{}: depends on unknown row {dep:?}", v.name));
        }
        if v.nominal.is_some_and(|n| !(n > 0.0 && n.is_finite())) {
            return Err(format!("{}: nominal must be positive", v.name));
        }
        let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter);
        match (needs_start, v.start.len()) {
            (true, 0) => return Err(format!("{}: inputs and parameters need a start value", v.name)),
            (false, n) if n > 0 => return Err(format!("{}: outputs have no start value", v.name)),
            (_, n) if n > 1 && n != v.len => {
                return Err(format!("{}: {} start values for {} elements", v.name, n, v.len));
            }
            _ => {}
        }
        if let Some(unit) = v.unit
            && crate::units::find(unit).is_none()
        {
            return Err(format!("{}: unit {unit:?} is not in units::UNITS", v.name));
        }
        for k in 0..v.len {
            if let Some(s) = v.start_of(k) {
                if !s.is_finite() || v.min.is_some_and(|m| s < m) || v.max.is_some_and(|m| s > m) {
                    return Err(format!("{}: start value {s} outside its range", v.element_name(k)));
                }
                if v.ty != VarType::Real && s.fract() != 0.0 {
                    return Err(format!("{}: start value {s} is not an integer", v.name));
                }
            }
        }
    }
    Ok(())
}

/// The continuous states of a table: `(state row, derivative row)` for
/// every derivative row, in table order — the order of the state vector of
/// `fmi2GetContinuousStates` and `fmi2GetDerivatives` (each row's elements
/// in turn).
pub fn state_rows(table: &[Variable]) -> Vec<(usize, usize)> {
    table
        .iter()
        .enumerate()
        .filter_map(|(d, v)| {
            let of = v.derivative_of?;
            table.iter().position(|w| w.name == of).map(|s| (s, d))
        })
        .collect()
}

/// The number of continuous states of a table (elements of its state rows).
pub fn number_of_states(table: &[Variable]) -> usize {
    state_rows(table).iter().map(|&(s, _)| table[s].len).sum()
}

/// The flat value store of one instance: one `f64` per scalar variable,
/// indexed by value reference. Allocated once at instantiation; nothing on
/// the step/get/set path allocates.
#[derive(Clone, Debug)]
pub struct Vars {
    table: &'static [Variable],
    /// `offsets[g]` is the value reference of element 0 of row `g`.
    offsets: Box<[usize]>,
    /// Row index of each value reference.
    row_of: Box<[u16]>,
    /// Value references of the outputs (checked for finiteness each step).
    outputs: Box<[u32]>,
    /// Value references of the continuous states and of their derivatives,
    /// in state-vector order ([`state_rows`]).
    states: Box<[u32]>,
    derivatives: Box<[u32]>,
    values: Box<[f64]>,
    /// Whether the master has set this value reference since instantiation
    /// (used by presets, which fill only what the user did not set).
    explicit: Box<[bool]>,
    /// Value reference and value of every String variable, in order.
    texts: Box<[(u32, CString)]>,
}

impl Vars {
    pub fn new(table: &'static [Variable]) -> Self {
        let mut offsets = Vec::with_capacity(table.len());
        let mut row_of = Vec::new();
        for (g, v) in table.iter().enumerate() {
            offsets.push(row_of.len());
            row_of.extend(std::iter::repeat_n(g as u16, v.len));
        }
        let n = row_of.len();
        let outputs: Vec<u32> = (0..n)
            .filter(|&vr| table[row_of[vr] as usize].causality == Causality::Output)
            .map(|vr| vr as u32)
            .collect();
        let mut states = Vec::new();
        let mut derivatives = Vec::new();
        for (s, d) in state_rows(table) {
            for k in 0..table[s].len {
                states.push((offsets[s] + k) as u32);
                derivatives.push((offsets[d] + k) as u32);
            }
        }
        let texts: Vec<(u32, CString)> = (0..n)
            .filter(|&vr| table[row_of[vr] as usize].ty == VarType::String)
            .map(|vr| (vr as u32, CString::default()))
            .collect();
        let mut vars = Vars {
            table,
            offsets: offsets.into_boxed_slice(),
            row_of: row_of.into_boxed_slice(),
            outputs: outputs.into_boxed_slice(),
            states: states.into_boxed_slice(),
            derivatives: derivatives.into_boxed_slice(),
            values: vec![0.0; n].into_boxed_slice(),
            explicit: vec![false; n].into_boxed_slice(),
            texts: texts.into_boxed_slice(),
        };
        vars.reset();
        vars
    }

    /// Back to start values; forgets which values the master set.
    pub fn reset(&mut self) {
        for (g, v) in self.table.iter().enumerate() {
            for k in 0..v.len {
                self.values[self.offsets[g] + k] = v.start_of(k).unwrap_or(0.0);
            }
        }
        self.explicit.fill(false);
        for (vr, text) in self.texts.iter_mut() {
            let g = self.row_of[*vr as usize] as usize;
            // check_table refuses NUL in start texts.
            *text = CString::new(self.table[g].start_text).unwrap_or_default();
        }
    }

    #[inline]
    pub fn table(&self) -> &'static [Variable] {
        self.table
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.values.len()
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Row and element of a value reference, or `None` if unknown.
    #[inline]
    pub fn locate(&self, vr: u32) -> Option<(usize, usize)> {
        let vr = vr as usize;
        let g = *self.row_of.get(vr)? as usize;
        Some((g, vr - self.offsets[g]))
    }

    #[inline]
    pub fn vr_of(&self, row: impl Into<usize>) -> usize {
        self.offsets[row.into()]
    }

    /// FMI name of a known value reference.
    pub fn name_of(&self, vr: u32) -> String {
        match self.locate(vr) {
            Some((g, k)) => self.table[g].element_name(k),
            None => format!("<unknown value reference {vr}>"),
        }
    }

    #[inline]
    pub fn raw(&self, vr: usize) -> f64 {
        self.values[vr]
    }

    /// The stored values of the value references `range`.
    #[inline]
    pub fn values_of(&self, range: std::ops::Range<usize>) -> &[f64] {
        &self.values[range]
    }

    #[inline]
    pub fn set_raw(&mut self, vr: usize, value: f64, by_master: bool) {
        self.values[vr] = value;
        if by_master {
            self.explicit[vr] = true;
        }
    }

    /// Stores `values[k]` at value reference `vrs[k]` (the checked step path of `fmi2SetReal`,
    /// after initialization: the "set by the master" flags matter only to presets, which run
    /// before it ends, so they are left as they are).
    #[inline]
    pub fn set_many(&mut self, vrs: &[u32], values: &[f64]) {
        for (&vr, &x) in vrs.iter().zip(values) {
            self.values[vr as usize] = x;
        }
    }

    #[inline]
    pub fn is_explicit(&self, vr: usize) -> bool {
        self.explicit[vr]
    }

    /// All values of a row.
    #[inline]
    pub fn get(&self, row: impl Into<usize>) -> &[f64] {
        let g = row.into();
        let o = self.offsets[g];
        &self.values[o..o + self.table[g].len]
    }

    /// Element 0 of a row (the value of a scalar).
    #[inline]
    pub fn scalar(&self, row: impl Into<usize>) -> f64 {
        self.values[self.offsets[row.into()]]
    }

    /// A row as a fixed-size array; panics (caught at the C boundary) on a
    /// length mismatch, which is a programming error in the model.
    #[inline]
    pub fn array<const N: usize>(&self, row: impl Into<usize>) -> [f64; N] {
        let s = self.get(row);
        let mut a = [0.0; N];
        a.copy_from_slice(s);
        a
    }

    #[inline]
    pub fn flag(&self, row: impl Into<usize>) -> bool {
        self.scalar(row) != 0.0
    }

    #[inline]
    pub fn integer(&self, row: impl Into<usize>) -> i32 {
        self.scalar(row) as i32
    }

    /// Writes a whole row (model side; outputs and presets).
    pub fn set(&mut self, row: impl Into<usize>, values: &[f64]) {
        let g = row.into();
        let o = self.offsets[g];
        self.values[o..o + self.table[g].len].copy_from_slice(values);
    }

    /// The `N` values from value reference `vr` on (with `vr` a constant, as [`Vars::put`]).
    #[inline]
    pub fn take<const N: usize>(&self, vr: usize) -> [f64; N] {
        let mut a = [0.0; N];
        a.copy_from_slice(&self.values[vr..vr + N]);
        a
    }

    /// Writes `N` values from value reference `vr` on (model side): with `vr` a constant
    /// (`const { Row.vr() }`) one bounds check and `N` moves, no row lookup.
    #[inline]
    pub fn put<const N: usize>(&mut self, vr: usize, values: [f64; N]) {
        self.values[vr..vr + N].copy_from_slice(&values);
    }

    pub fn set_scalar(&mut self, row: impl Into<usize>, value: f64) {
        let o = self.offsets[row.into()];
        self.values[o] = value;
    }

    /// Writes a row unless the master has set any of its elements: how a
    /// preset (airframe choice) fills in defaults without overriding what
    /// the user chose.
    pub fn set_default(&mut self, row: impl Into<usize>, values: &[f64]) {
        let g = row.into();
        let o = self.offsets[g];
        for (k, &v) in values.iter().enumerate() {
            if !self.explicit[o + k] {
                self.values[o + k] = v;
            }
        }
    }

    /// The value of a String row (model side).
    pub fn text(&self, row: impl Into<usize>) -> &str {
        let vr = self.offsets[row.into()] as u32;
        self.text_of(vr).and_then(|c| c.to_str().ok()).unwrap_or("")
    }

    /// The value of the String variable at value reference `vr` ("" if it is none).
    pub fn text_at(&self, vr: usize) -> &str {
        self.text_of(vr as u32).and_then(|c| c.to_str().ok()).unwrap_or("")
    }

    /// The value of a String variable by value reference (`None` if it is
    /// not a String variable).
    pub fn text_of(&self, vr: u32) -> Option<&CStr> {
        self.texts.iter().find(|(v, _)| *v == vr).map(|(_, t)| t.as_c_str())
    }

    /// Stores a String value; `Err` if `vr` is not a String variable or the
    /// text holds a NUL.
    pub fn set_text(&mut self, vr: u32, value: &str, by_master: bool) -> Result<(), String> {
        let slot = self.texts.iter_mut().find(|(v, _)| *v == vr).ok_or("not a String variable")?;
        slot.1 = CString::new(value).map_err(|_| "the text contains a NUL character".to_string())?;
        if by_master {
            self.explicit[vr as usize] = true;
        }
        Ok(())
    }

    /// Every String variable's value reference and value.
    pub fn texts(&self) -> &[(u32, CString)] {
        &self.texts
    }

    /// Value references of every output, in order.
    #[inline]
    pub fn output_vrs(&self) -> &[u32] {
        &self.outputs
    }

    /// Value references of the continuous states, in state-vector order.
    #[inline]
    pub fn state_vrs(&self) -> &[u32] {
        &self.states
    }

    /// Value references of the state derivatives, in state-vector order.
    #[inline]
    pub fn derivative_vrs(&self) -> &[u32] {
        &self.derivatives
    }

    #[inline]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values by value reference, to store into (the checked step path of `fmi2SetReal`,
    /// which leaves the "set by the master" flags as [`Vars::set_many`] does).
    #[inline]
    pub(crate) fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    #[inline]
    pub fn explicit_flags(&self) -> &[bool] {
        &self.explicit
    }

    /// Restores values and flags saved by [`Vars::values`] /
    /// [`Vars::explicit_flags`]; lengths are checked by the caller.
    pub fn restore(&mut self, values: &[f64], explicit: &[bool]) {
        self.values.copy_from_slice(values);
        self.explicit.copy_from_slice(explicit);
    }

    /// Copies values and flags from another store of the same table
    /// without allocating.
    pub fn copy_from(&mut self, other: &Vars) {
        self.values.copy_from_slice(&other.values);
        self.explicit.copy_from_slice(&other.explicit);
        for (mine, theirs) in self.texts.iter_mut().zip(other.texts.iter()) {
            mine.1.clone_from(&theirs.1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROWS: [Variable; 2] =
        [Variable::parameter("gain", 1, &[0.0], "A gain"), Variable::parameter("bandwidth", 1, &[20.0], "A bandwidth")];

    /// The named row takes the new start at compile time; every other attribute and row is the group's.
    #[test]
    fn with_starts_replaces_only_the_named_start() {
        const OVERRIDDEN: [Variable; 2] = with_starts::<2>(&ROWS, &[("gain", &[1.0])]);
        assert_eq!(OVERRIDDEN[0].start, &[1.0]);
        assert_eq!(OVERRIDDEN[0].name, "gain");
        assert_eq!(OVERRIDDEN[0].description, ROWS[0].description);
        assert_eq!(OVERRIDDEN[1].start, &[20.0]);
        assert_eq!(ROWS[0].start, &[0.0]);
    }

    /// A name that is not a row is refused (at compile time in a table; here at run time).
    #[test]
    #[should_panic(expected = "not a row of the group")]
    fn with_starts_refuses_an_unknown_name() {
        let _ = with_starts::<2>(&ROWS, &[("gian", &[1.0])]);
    }
}
