//! Allocation-free evaluation of a [`Fis`].
//!
//! [`Engine::new`] precomputes everything that depends only on the system
//! (flattened rule tables, output sample grids and the output membership
//! values on them); [`Engine::scratch`] allocates the working buffers once;
//! [`Engine::evaluate`] then runs without touching the heap.
//!
//! # Inference (MATLAB `evalfis` semantics)
//!
//! 1. Fuzzify: mu = MF(x) for every input term. Inputs outside their
//!    `Range` are evaluated as given (MATLAB warns and does the same); the
//!    caller gets [`EvalStatus::input_out_of_range`] and per-input flags in
//!    the [`Scratch`]. A NaN input has membership 0 in all its terms.
//! 2. Firing strength of each rule: AND (min/prod) or OR (max/probor) over
//!    its antecedents; a negative index means NOT (1 - mu); 0 (don't care)
//!    leaves the input out of the premise. Multiplied by the rule weight.
//! 3. Implication (min/prod) of each rule's consequent set (negative index:
//!    1 - mu; 0: the rule says nothing about that output).
//! 4. Aggregation (max/sum/probor) over the rules.
//! 5. Defuzzification, by [`Mode`].
//!
//! # No rule fired
//!
//! When the aggregated set of an output is empty (all rules that mention it
//! have firing strength 0, or the sampled set is zero everywhere), every mode
//! returns the middle of the output range, which is what MathWorks documents
//! for evalfis in that case (with a warning controlled by its
//! `NoRuleFiredMessage` option). Octave's toolkit returns NaN there (0/0);
//! this engine never returns NaN. The case is reported in
//! [`EvalStatus::no_rule_fired`] and [`Scratch::no_rule_fired`].

use crate::defuzz::{Seg, defuzz_samples, defuzz_segments, fold, upper_envelope};
use crate::fis::{AggMethod, AndMethod, Connective, Fis, ImpMethod, OrMethod};
use crate::mf::Mf;
use std::fmt;

/// Defuzzification mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Analytic integration of the aggregated set, with no sampling error,
    /// when it is piecewise linear: every term of the output is `trimf` or
    /// `trapmf`, ImpMethod is `min` or `prod`, AggMethod is `max` or `sum`.
    /// All five defuzzification methods are then exact (up to rounding):
    /// centroid and bisector from the exact area of each linear piece, and
    /// mom/som/lom from the exact set where the maximum is attained (mom is
    /// the centre of that set; if it has no length, the mean of its points).
    ///
    /// Any other combination (smooth output MFs, `probor` aggregation) falls
    /// back to the same computation on the piecewise-linear interpolant of the
    /// aggregated set sampled at [`Options::fallback_points`] points (default
    /// 20001), i.e. trapezoid-rule accuracy, O(h^2): the kinks where a
    /// clipped smooth set meets its clipping level dominate (5e-8 of the
    /// output range at worst on `tests/data/mixed.fis` with min/max, 10001
    /// samples gave 1e-6).
    /// [`Engine::output_is_exact`] tells which applies.
    Exact,
    /// MATLAB's documented evalfis: the output range is sampled at
    /// [`Options::points`] points (default 101, `linspace`), centroid =
    /// sum(mu x) / sum(mu) over the samples, bisector = first sample where the
    /// running sum of mu reaches half the total (MATLAB defuzz.m), mom = mean
    /// of the samples where mu is maximal, som/lom = smallest/largest such
    /// sample.
    Matlab,
    /// The Octave fuzzy-logic-toolkit convention on the same samples:
    /// centroid = trapz(x, x mu) / trapz(x, mu). The other methods are as in
    /// [`Mode::Matlab`] (toolkit 0.4.6's bisector returns a sample *index*, a
    /// bug we do not reproduce; its mom/som/lom equal MATLAB's).
    Octave,
}

impl Mode {
    /// Parses `exact`, `matlab` or `octave`.
    pub fn from_name(s: &str) -> Option<Mode> {
        match s {
            "exact" => Some(Mode::Exact),
            "matlab" => Some(Mode::Matlab),
            "octave" => Some(Mode::Octave),
            _ => None,
        }
    }
}

/// Evaluation options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Defuzzification mode.
    pub mode: Mode,
    /// Number of output samples in [`Mode::Matlab`] and [`Mode::Octave`]
    /// (MATLAB's `NumSamplePoints`, default 101). At least 2.
    pub points: usize,
    /// Number of output samples of the [`Mode::Exact`] fallback (default
    /// 20001). At least 2.
    pub fallback_points: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options { mode: Mode::Matlab, points: 101, fallback_points: 20001 }
    }
}

impl Options {
    /// Options for `mode` with the default sample counts.
    pub fn with_mode(mode: Mode) -> Self {
        Options { mode, ..Options::default() }
    }
}

/// Why an [`Engine`] could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum EngineError {
    /// The system is inconsistent (see [`Fis::validate`]).
    Invalid(String),
    /// `points` or `fallback_points` below 2.
    BadOptions(String),
}

impl fmt::Display for EngineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineError::Invalid(m) => write!(f, "invalid fuzzy system: {m}"),
            EngineError::BadOptions(m) => write!(f, "invalid options: {m}"),
        }
    }
}

impl std::error::Error for EngineError {}

/// Why one evaluation was refused (nothing was written to the outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EvalError {
    /// `inputs.len()` differs from the number of inputs.
    #[allow(missing_docs)]
    InputCount { expected: usize, found: usize },
    /// `outputs.len()` differs from the number of outputs.
    #[allow(missing_docs)]
    OutputCount { expected: usize, found: usize },
    /// The scratch was made by a different engine.
    ForeignScratch,
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::InputCount { expected, found } => write!(f, "{found} inputs given, the system has {expected}"),
            EvalError::OutputCount { expected, found } => {
                write!(f, "room for {found} outputs given, the system has {expected}")
            }
            EvalError::ForeignScratch => f.write_str("the scratch was created by another engine"),
        }
    }
}

impl std::error::Error for EvalError {}

/// Summary of the warnings of one evaluation (details in the [`Scratch`]).
/// Evaluation never fails for these; they are MATLAB's evalfis warnings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EvalStatus {
    /// Some input was outside its `Range` (evaluated as given).
    pub input_out_of_range: bool,
    /// Some input was NaN (membership 0 in all its terms).
    pub input_nan: bool,
    /// Some output had an empty aggregated set and was set to the middle of
    /// its range.
    pub no_rule_fired: bool,
}

impl EvalStatus {
    /// True if any warning was raised.
    pub fn any(&self) -> bool {
        self.input_out_of_range || self.input_nan || self.no_rule_fired
    }
}

#[derive(Debug, Clone)]
struct OutputPlan {
    lo: f64,
    hi: f64,
    mfs: Vec<Mf>,
    /// Analytic path (Exact mode and piecewise-linear system).
    analytic: bool,
    /// Sample grid (empty on the analytic path).
    grid: Vec<f64>,
    /// `table[t * grid.len() + k]` = mu_t(grid[k]).
    table: Vec<f64>,
    /// Per term: the grid indices `[first, end)` outside which its samples
    /// are 0, so a rule with a positive consequent touches only those (an
    /// implied sample imp(w, 0) is 0 and leaves every aggregation unchanged).
    support: Vec<(usize, usize)>,
}

/// A fuzzy system prepared for repeated, allocation-free evaluation.
#[derive(Debug, Clone)]
pub struct Engine {
    fis: Fis,
    options: Options,
    id: u64,
    in_offset: Vec<usize>,
    in_mfs: Vec<Fuzzifier>,
    in_range: Vec<[f64; 2]>,
    /// `ante[r * inputs + j]`: where rule r reads its membership of input j
    /// in the mu buffer, which holds mu at `2 t` and 1 - mu (NOT) at
    /// `2 t + 1` for input term `t`, then the constants 1 and 0 that a
    /// don't-care input reads under AND and OR (their identity elements,
    /// so it drops out exactly, as in MATLAB). One fixed-size row per rule:
    /// the firing loop has no branch on negation or don't-care.
    ante: Vec<usize>,
    weight: Vec<f64>,
    conn: Vec<Connective>,
    /// The connective of every rule, if they all have the same.
    connective: Option<Connective>,
    premise_masks: Option<PremiseMasks>,
    /// `cons[r * outputs + o]`: rule r's consequent index for output o.
    cons: Vec<i32>,
    outputs: Vec<OutputPlan>,
    cap_entries: usize,
    cap_points: usize,
    cap_segs: usize,
    cap_grid: usize,
    cap_levels: usize,
}

/// An input membership function as the fuzzification step evaluates it.
/// `trimf` and `trapmf` with finite break points take a branch-free form
/// (where an input falls among the terms changes from one evaluation to the
/// next, so the branches of [`Mf::eval`] would be mispredicted); it computes
/// the same expressions on the same operands as `Mf::eval`, hence the same
/// bits, except that a zero membership is always +0 (trapmf.m's ramp gives
/// -0 just left of a foot at +0; no result depends on the sign of a zero
/// membership). The `fast_fuzzifier_matches_mf_eval` test checks it.
#[derive(Debug, Clone, Copy)]
enum Fuzzifier {
    /// Rising edge on [a, b], falling edge on [c, d] (a trimf [a b d] has
    /// c = b); `rise`/`fall` false for a vertical edge (a == b / c == d).
    Linear {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
        rise: bool,
        fall: bool,
    },
    Other(Mf),
}

impl Fuzzifier {
    fn new(mf: Mf) -> Fuzzifier {
        let (a, b, c, d) = match mf {
            Mf::Trimf([a, b, c]) => (a, b, b, c),
            Mf::Trapmf([a, b, c, d]) => (a, b, c, d),
            other => return Fuzzifier::Other(other),
        };
        // Finite edges only: then no operation below can give NaN for a
        // non-NaN x (an overflowing x - a is an infinity over a finite width).
        if [a, b, c, d, b - a, d - c].iter().all(|v| v.is_finite()) {
            Fuzzifier::Linear { a, b, c, d, rise: b > a, fall: d > c }
        } else {
            Fuzzifier::Other(mf)
        }
    }

    #[inline]
    fn eval(&self, x: f64) -> f64 {
        match *self {
            Fuzzifier::Linear { a, b, c, d, rise, fall } if !x.is_nan() => {
                // MATLAB trimf.m / trapmf.m: (x - a) / (b - a) on the rising
                // edge, (d - x) / (d - c) on the falling one, 1 between, 0
                // outside, exactly 1 at a trimf's peak (both ratios are 1 there).
                let up = if rise {
                    (x - a) / (b - a)
                } else if x >= b {
                    1.0
                } else {
                    0.0
                };
                let down = if fall {
                    (d - x) / (d - c)
                } else if x <= c {
                    1.0
                } else {
                    0.0
                };
                let v = if up < down { up } else { down };
                let v = if v < 1.0 { v } else { 1.0 };
                if v > 0.0 { v } else { 0.0 }
            }
            Fuzzifier::Linear { .. } => 0.0,
            Fuzzifier::Other(mf) => mf.eval(x),
        }
    }
}

/// For a rule base of at most 64 rules, all AND: which rules can fire at
/// all. Under min or prod a rule whose premise needs a term with membership
/// 0 has firing strength exactly 0, so only the others are computed.
#[derive(Debug, Clone)]
struct PremiseMasks {
    /// Per input term: the rules whose antecedent on that input is the term
    /// (not negated).
    term: Vec<u64>,
    /// Per input: the rules that need no positive term of it (don't care
    /// or NOT).
    free: Vec<u64>,
}

#[derive(Debug, Clone, Copy, Default)]
struct Entry {
    term: usize,
    neg: bool,
    level: f64,
}

/// Working memory of one evaluation, created once by [`Engine::scratch`].
/// After an evaluation it also holds per-input and per-output warning flags.
#[derive(Debug, Clone)]
pub struct Scratch {
    id: u64,
    mu: Vec<f64>,
    fire: Vec<f64>,
    /// `fired[..n_fired]`: the rules with a positive firing strength, in
    /// rule order.
    fired: Vec<usize>,
    n_fired: usize,
    agg: Vec<f64>,
    levels: Vec<f64>,
    keys: Vec<usize>,
    entries: Vec<Entry>,
    points: Vec<f64>,
    lines: Vec<(f64, f64)>,
    segs: Vec<Seg>,
    out_of_range: Vec<bool>,
    nan_input: Vec<bool>,
    no_rule_fired: Vec<bool>,
}

impl Scratch {
    /// Was input `i` outside its range in the last evaluation?
    pub fn input_out_of_range(&self, i: usize) -> bool {
        self.out_of_range[i]
    }
    /// Was input `i` NaN in the last evaluation?
    pub fn input_nan(&self, i: usize) -> bool {
        self.nan_input[i]
    }
    /// Was output `o` set to the middle of its range because no rule fired?
    pub fn no_rule_fired(&self, o: usize) -> bool {
        self.no_rule_fired[o]
    }
    /// Firing strengths (weight included) of the last evaluation, per rule.
    pub fn firing_strengths(&self) -> &[f64] {
        &self.fire
    }
}

fn next_id() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// `linspace(lo, hi, n)` as NumPy and MATLAB compute it: lo + k*step, with the
/// last sample exactly hi.
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let step = (hi - lo) / (n - 1) as f64;
    let mut v: Vec<f64> = (0..n).map(|k| lo + k as f64 * step).collect();
    v[n - 1] = hi;
    v
}

fn premise_masks(fis: &Fis, in_offset: &[usize], n_terms: usize) -> Option<PremiseMasks> {
    if fis.inputs.is_empty() || fis.rules.len() > 64 || fis.rules.iter().any(|r| r.connective != Connective::And) {
        return None;
    }
    let mut term = vec![0u64; n_terms];
    let mut free = vec![0u64; fis.inputs.len()];
    for (r, rule) in fis.rules.iter().enumerate() {
        for (j, &k) in rule.antecedents.iter().enumerate() {
            if k > 0 {
                term[in_offset[j] + k as usize - 1] |= 1 << r;
            } else {
                free[j] |= 1 << r;
            }
        }
    }
    Some(PremiseMasks { term, free })
}

impl Engine {
    /// Prepares `fis` for evaluation with `options`.
    ///
    /// About 100 lines: every check a rule base must pass before evaluation (each with its
    /// error) and the precomputed tables, in one place so nothing is evaluated unchecked.
    pub fn new(fis: Fis, options: Options) -> Result<Engine, EngineError> {
        fis.validate().map_err(|e| EngineError::Invalid(e.to_string()))?;
        if options.points < 2 || options.fallback_points < 2 {
            return Err(EngineError::BadOptions("points and fallback_points must be at least 2".into()));
        }
        let mut in_offset = Vec::new();
        let mut in_mfs = Vec::new();
        for v in &fis.inputs {
            in_offset.push(in_mfs.len());
            in_mfs.extend(v.terms.iter().map(|t| Fuzzifier::new(t.mf)));
        }
        let in_range = fis.inputs.iter().map(|v| v.range).collect();
        let (one, zero) = (2 * in_mfs.len(), 2 * in_mfs.len() + 1);
        let mut ante = Vec::new();
        for r in &fis.rules {
            for (j, &k) in r.antecedents.iter().enumerate() {
                ante.push(match (k, r.connective) {
                    (0, Connective::And) => one,
                    (0, Connective::Or) => zero,
                    _ => 2 * (in_offset[j] + k.unsigned_abs() as usize - 1) + usize::from(k < 0),
                });
            }
        }
        let pl_methods = matches!(fis.imp_method, ImpMethod::Min | ImpMethod::Prod)
            && matches!(fis.agg_method, AggMethod::Max | AggMethod::Sum);
        let mut outputs = Vec::new();
        let (mut cap_entries, mut cap_points, mut cap_segs, mut cap_grid, mut cap_levels) = (1, 2, 1, 0, 1);
        for (o, v) in fis.outputs.iter().enumerate() {
            let mfs: Vec<Mf> = v.terms.iter().map(|t| t.mf).collect();
            let rules: Vec<(usize, i32)> = fis
                .rules
                .iter()
                .enumerate()
                .filter(|(_, r)| r.consequents[o] != 0)
                .map(|(i, r)| (i, r.consequents[o]))
                .collect();
            let analytic = options.mode == Mode::Exact && pl_methods && mfs.iter().all(Mf::is_piecewise_linear);
            let [lo, hi] = v.range;
            let (grid, table, support) = if analytic {
                (Vec::new(), Vec::new(), Vec::new())
            } else {
                let n = if options.mode == Mode::Exact { options.fallback_points } else { options.points };
                let grid = linspace(lo, hi, n);
                let mut table = Vec::with_capacity(n * mfs.len());
                let mut support = Vec::with_capacity(mfs.len());
                for m in &mfs {
                    let start = table.len();
                    table.extend(grid.iter().map(|&x| m.eval(x)));
                    let col = &table[start..];
                    // `!= 0.0` keeps a NaN sample inside, where it would act.
                    let first = col.iter().position(|&v| v != 0.0).unwrap_or(n);
                    let end = col.iter().rposition(|&v| v != 0.0).map_or(first, |k| k + 1);
                    support.push((first, end));
                }
                (grid, table, support)
            };
            // Buffer bounds (see evaluate_analytic): entries are merged per
            // (term, negated) for max aggregation, one per rule for sum.
            let e = match fis.agg_method {
                AggMethod::Max => rules.len().min(2 * mfs.len()),
                _ => rules.len(),
            }
            .max(1);
            // Per entry: at most 5 break points and 4 level crossings.
            let p = 2 + 9 * e;
            let s = if analytic { (p - 1) * e } else { grid.len() };
            cap_entries = cap_entries.max(e);
            cap_points = cap_points.max(p);
            cap_segs = cap_segs.max(s);
            cap_grid = cap_grid.max(grid.len());
            cap_levels = cap_levels.max(2 * mfs.len());
            outputs.push(OutputPlan { lo, hi, mfs, analytic, grid, table, support });
        }
        Ok(Engine {
            premise_masks: premise_masks(&fis, &in_offset, in_mfs.len()),
            connective: match fis.rules.first() {
                Some(r0) if fis.rules.iter().all(|r| r.connective == r0.connective) => Some(r0.connective),
                _ => None,
            },
            conn: fis.rules.iter().map(|r| r.connective).collect(),
            cons: fis.rules.iter().flat_map(|r| r.consequents.iter().copied()).collect(),
            weight: fis.rules.iter().map(|r| r.weight).collect(),
            fis,
            options,
            id: next_id(),
            in_offset,
            in_mfs,
            in_range,
            ante,
            outputs,
            cap_entries,
            cap_points,
            cap_segs,
            cap_grid,
            cap_levels,
        })
    }

    /// Reads a `.fis` file and prepares it (convenience for controllers).
    pub fn from_path(
        path: impl AsRef<std::path::Path>,
        options: Options,
    ) -> Result<Engine, Box<dyn std::error::Error>> {
        Ok(Engine::new(Fis::from_path(path)?, options)?)
    }

    /// The system being evaluated.
    pub fn fis(&self) -> &Fis {
        &self.fis
    }

    /// The options in force.
    pub fn options(&self) -> Options {
        self.options
    }

    /// Number of inputs.
    pub fn num_inputs(&self) -> usize {
        self.fis.inputs.len()
    }

    /// Number of outputs.
    pub fn num_outputs(&self) -> usize {
        self.fis.outputs.len()
    }

    /// True if output `o` is integrated analytically (see [`Mode::Exact`]).
    pub fn output_is_exact(&self, o: usize) -> bool {
        self.outputs[o].analytic
    }

    /// Allocates the working memory for [`Engine::evaluate`]. One per thread
    /// or per caller; reuse it for every evaluation.
    pub fn scratch(&self) -> Scratch {
        Scratch {
            id: self.id,
            mu: {
                let mut mu = vec![0.0; 2 * self.in_mfs.len() + 2];
                // The constants don't-care inputs read (see Engine::ante).
                mu[2 * self.in_mfs.len()] = 1.0;
                mu
            },
            fire: vec![0.0; self.fis.rules.len()],
            fired: vec![0; self.fis.rules.len()],
            n_fired: 0,
            agg: vec![0.0; self.cap_grid],
            levels: vec![0.0; self.cap_levels],
            keys: Vec::with_capacity(self.cap_levels),
            entries: Vec::with_capacity(self.cap_entries),
            points: Vec::with_capacity(self.cap_points),
            lines: Vec::with_capacity(self.cap_entries),
            segs: Vec::with_capacity(self.cap_segs),
            out_of_range: vec![false; self.num_inputs()],
            nan_input: vec![false; self.num_inputs()],
            no_rule_fired: vec![false; self.num_outputs()],
        }
    }

    /// Evaluates the system: `outputs[o]` receives the crisp value of output
    /// `o`. Never allocates, never returns NaN in `outputs` (see the module
    /// documentation for the no-rule-fired convention).
    pub fn evaluate(&self, inputs: &[f64], outputs: &mut [f64], s: &mut Scratch) -> Result<EvalStatus, EvalError> {
        if inputs.len() != self.num_inputs() {
            return Err(EvalError::InputCount { expected: self.num_inputs(), found: inputs.len() });
        }
        if outputs.len() != self.num_outputs() {
            return Err(EvalError::OutputCount { expected: self.num_outputs(), found: outputs.len() });
        }
        if s.id != self.id {
            return Err(EvalError::ForeignScratch);
        }
        let mut status = EvalStatus::default();
        // 1. Fuzzification.
        for (i, &x) in inputs.iter().enumerate() {
            let [lo, hi] = self.in_range[i];
            let nan = x.is_nan();
            let out = !nan && !(lo..=hi).contains(&x);
            s.out_of_range[i] = out;
            s.nan_input[i] = nan;
            status.input_out_of_range |= out;
            status.input_nan |= nan;
            let end = self.in_offset.get(i + 1).copied().unwrap_or(self.in_mfs.len());
            for t in self.in_offset[i]..end {
                let m = self.in_mfs[t].eval(x);
                s.mu[2 * t] = m;
                s.mu[2 * t + 1] = 1.0 - m;
            }
        }
        // 2. Firing strengths. The identity element of the connective is the
        // start value (1 for AND, 0 for OR) and what a don't-care input
        // reads, so don't-care inputs drop out exactly as in MATLAB and Octave.
        // Specialized for the usual input counts so the row length is a
        // constant the compiler unrolls.
        match (&self.premise_masks, self.num_inputs()) {
            (Some(pm), 2) => self.fire_candidates(pm, 2, s),
            (Some(pm), n) => self.fire_candidates(pm, n, s),
            (None, 1) => self.fire_rules(1, s),
            (None, 2) => self.fire_rules(2, s),
            (None, 3) => self.fire_rules(3, s),
            (None, n) => self.fire_rules(n, s),
        }
        // 3.-5. Per output.
        for (o, plan) in self.outputs.iter().enumerate() {
            let value = if plan.analytic { self.output_analytic(o, plan, s) } else { self.output_sampled(o, plan, s) };
            let empty = value.is_none();
            s.no_rule_fired[o] = empty;
            status.no_rule_fired |= empty;
            // 0.5 lo + 0.5 hi: the same value as 0.5 (lo + hi) (halving is
            // exact), without overflow for ranges near f64::MAX.
            outputs[o] = value.unwrap_or(0.5 * plan.lo + 0.5 * plan.hi);
        }
        Ok(status)
    }

    /// Firing strengths of every rule into `s.fire`, and the list of the
    /// rules that fired into `s.fired`. The accumulator is never NaN and a
    /// NaN membership would be ignored by f64::min/max and by these
    /// comparisons alike: same result, without the NaN bookkeeping.
    #[inline(always)]
    fn fire_rules(&self, n_in: usize, s: &mut Scratch) {
        let min = |a: f64, m: f64| if m < a { m } else { a };
        let max = |a: f64, m: f64| if m > a { m } else { a };
        let prod = |a: f64, m: f64| a * m;
        let probor = |a: f64, m: f64| a + m - a * m;
        // One loop per operator when every rule has the same connective
        // (the usual case), the operator chosen per rule otherwise.
        match (self.connective, self.fis.and_method, self.fis.or_method) {
            (Some(Connective::And), AndMethod::Min, _) => self.fire_with(n_in, s, |_| (1.0, min)),
            (Some(Connective::And), AndMethod::Prod, _) => self.fire_with(n_in, s, |_| (1.0, prod)),
            (Some(Connective::Or), _, OrMethod::Max) => self.fire_with(n_in, s, |_| (0.0, max)),
            (Some(Connective::Or), _, OrMethod::Probor) => self.fire_with(n_in, s, |_| (0.0, probor)),
            (None, and, or) => self.fire_with(n_in, s, |conn| -> (f64, fn(f64, f64) -> f64) {
                match (conn, and, or) {
                    (Connective::And, AndMethod::Min, _) => (1.0, min),
                    (Connective::And, AndMethod::Prod, _) => (1.0, prod),
                    (Connective::Or, _, OrMethod::Max) => (0.0, max),
                    (Connective::Or, _, OrMethod::Probor) => (0.0, probor),
                }
            }),
        }
    }

    /// Firing strengths of an AND rule base (see [`PremiseMasks`]): only
    /// the rules whose positive antecedents all have a nonzero membership
    /// are computed, the others keep the 0 they have. `s.fire` is nonzero
    /// only for the rules in `s.fired`, so those are reset first.
    #[inline(always)]
    fn fire_candidates(&self, pm: &PremiseMasks, n_in: usize, s: &mut Scratch) {
        for &r in &s.fired[..s.n_fired] {
            s.fire[r] = 0.0;
        }
        let mut cand = u64::MAX;
        for i in 0..n_in {
            let end = self.in_offset.get(i + 1).copied().unwrap_or(self.in_mfs.len());
            let mut m = pm.free[i];
            for t in self.in_offset[i]..end {
                // Branch-free: all ones where the membership is positive.
                m |= pm.term[t] & 0u64.wrapping_sub(u64::from(s.mu[2 * t] > 0.0));
            }
            cand &= m;
        }
        let prod = self.fis.and_method == AndMethod::Prod;
        let mut n_fired = 0;
        while cand != 0 {
            let r = cand.trailing_zeros() as usize;
            cand &= cand - 1;
            let Some(row) = self.ante.get(r * n_in..(r + 1) * n_in) else { continue };
            let acc = if prod {
                row.iter().fold(1.0, |a, &t| a * s.mu[t])
            } else {
                row.iter().fold(1.0, |a, &t| if s.mu[t] < a { s.mu[t] } else { a })
            };
            let w = self.weight[r] * acc;
            s.fire[r] = w;
            s.fired[n_fired] = r;
            n_fired += usize::from(w > 0.0);
        }
        s.n_fired = n_fired;
    }

    /// The firing loop; `op(connective)` gives the identity element and the
    /// operator of a rule.
    #[inline(always)]
    fn fire_with<F: Fn(f64, f64) -> f64>(&self, n_in: usize, s: &mut Scratch, op: impl Fn(Connective) -> (f64, F)) {
        let mu = &s.mu;
        let mut n_fired = 0;
        for r in 0..self.weight.len() {
            // A system without inputs: every premise is empty (the identity).
            let row = self.ante.get(r * n_in..(r + 1) * n_in).unwrap_or(&[]);
            let conn = self.conn[r];
            let weight = self.weight[r];
            let (init, f) = op(conn);
            let acc = row.iter().fold(init, |a, &t| f(a, mu[t]));
            let w = weight * acc;
            s.fire[r] = w;
            // Branch-free: which rules fire changes from one input to the
            // next, so a branch here would be mispredicted.
            s.fired[n_fired] = r;
            n_fired += usize::from(w > 0.0);
        }
        s.n_fired = n_fired;
    }

    /// Collects the (term, negated, level) sets of the fired rules. For max
    /// aggregation rules with the same consequent merge exactly:
    /// max(imp(w1, mu), imp(w2, mu)) == imp(max(w1, w2), mu) for min and prod,
    /// because rounding is monotone.
    /// Only the fired rules are visited (typically 4 of 25 in a 5 x 5
    /// partition), in rule order.
    fn collect_entries(&self, o: usize, s: &mut Scratch) {
        s.entries.clear();
        let n_out = self.outputs.len();
        match self.fis.agg_method {
            AggMethod::Max => {
                // `levels` is all zero between calls: only the (term,
                // negated) keys touched here are read and then reset, so no
                // pass over every term is needed.
                s.keys.clear();
                for &r in &s.fired[..s.n_fired] {
                    let c = self.cons[r * n_out + o];
                    if c != 0 {
                        let k = 2 * (c.unsigned_abs() as usize - 1) + usize::from(c < 0);
                        if s.levels[k] == 0.0 {
                            debug_assert!(s.keys.len() < s.keys.capacity());
                            s.keys.push(k);
                        }
                        s.levels[k] = s.levels[k].max(s.fire[r]);
                    }
                }
                // Term order, as a pass over all terms would give (a few keys:
                // insertion sort, no allocation).
                s.keys.sort_unstable();
                for &k in &s.keys {
                    debug_assert!(s.entries.len() < s.entries.capacity());
                    s.entries.push(Entry { term: k / 2, neg: k % 2 == 1, level: s.levels[k] });
                    s.levels[k] = 0.0;
                }
            }
            AggMethod::Sum | AggMethod::Probor => {
                // Kept per rule, in rule order, as MATLAB accumulates them.
                for &r in &s.fired[..s.n_fired] {
                    let c = self.cons[r * n_out + o];
                    if c != 0 {
                        debug_assert!(s.entries.len() < s.entries.capacity());
                        s.entries.push(Entry { term: c.unsigned_abs() as usize - 1, neg: c < 0, level: s.fire[r] });
                    }
                }
            }
        }
    }

    /// Sampled aggregation, then the mode's defuzzifier. Only the grid
    /// indices where some fired set can be nonzero are aggregated and
    /// defuzzified (plus one zero sample on each side, which the trapezoid
    /// rule needs): every other sample of the aggregated set is exactly 0 and
    /// adds nothing to any sum.
    fn output_sampled(&self, o: usize, plan: &OutputPlan, s: &mut Scratch) -> Option<f64> {
        self.collect_entries(o, s);
        let n = plan.grid.len();
        let span = |e: &Entry| if e.neg { (0, n) } else { plan.support[e.term] };
        let (mut first, mut end) = (n, 0);
        for e in &s.entries {
            let (a, b) = span(e);
            first = first.min(a);
            end = end.max(b);
        }
        if first >= end {
            // No rule fired, or only on sets that are 0 on every sample.
            return None;
        }
        let (lo, hi) = (first.saturating_sub(1), (end + 1).min(n));
        s.agg[lo..hi].fill(0.0);
        for e in &s.entries {
            let (a, b) = span(e);
            let col = &plan.table[e.term * n + a..e.term * n + b];
            let agg = &mut s.agg[a..b];
            // One monomorphized loop per (aggregation, implication, negated)
            // so the inner loop has no branch and vectorizes. The samples and
            // levels are never NaN (levels are > 0), so the comparisons
            // select what f64::min/max would, without their NaN handling.
            macro_rules! imp {
                ($agg:expr) => {
                    match (self.fis.imp_method, e.neg) {
                        (ImpMethod::Min, false) => {
                            fold(agg, col, e.level, $agg, |w: f64, m: f64| if m < w { m } else { w })
                        }
                        (ImpMethod::Min, true) => {
                            fold(agg, col, e.level, $agg, |w: f64, m: f64| if 1.0 - m < w { 1.0 - m } else { w })
                        }
                        (ImpMethod::Prod, false) => fold(agg, col, e.level, $agg, |w: f64, m: f64| w * m),
                        (ImpMethod::Prod, true) => fold(agg, col, e.level, $agg, |w: f64, m: f64| w * (1.0 - m)),
                    }
                };
            }
            match self.fis.agg_method {
                AggMethod::Max => imp!(|a: f64, v: f64| if v > a { v } else { a }),
                AggMethod::Sum => imp!(|a: f64, v: f64| a + v),
                AggMethod::Probor => imp!(|a: f64, v: f64| a + v - a * v),
            }
        }
        let x = &plan.grid[lo..hi];
        let agg = &s.agg[lo..hi];
        match self.options.mode {
            Mode::Exact => {
                // Fallback: exact defuzzification of the piecewise-linear
                // interpolant of the samples.
                s.segs.clear();
                for k in 0..x.len() - 1 {
                    if agg[k] != 0.0 || agg[k + 1] != 0.0 {
                        s.segs.push(Seg { x0: x[k], x1: x[k + 1], f0: agg[k], f1: agg[k + 1] });
                    }
                }
                defuzz_segments(&s.segs, self.fis.defuzz_method)
            }
            Mode::Matlab | Mode::Octave => defuzz_samples(x, agg, self.fis.defuzz_method, self.options.mode),
        }
    }

    /// Analytic path: the aggregated set as exact linear segments.
    fn output_analytic(&self, o: usize, plan: &OutputPlan, s: &mut Scratch) -> Option<f64> {
        self.collect_entries(o, s);
        if s.entries.is_empty() {
            return None;
        }
        let (lo, hi) = (plan.lo, plan.hi);
        let min_imp = self.fis.imp_method == ImpMethod::Min;
        // Candidate break points: the range ends, the MF break points, and for
        // min implication the points where the (possibly negated) MF crosses
        // the clipping level. Between two consecutive candidates every
        // implied set is linear.
        s.points.clear();
        s.points.push(lo);
        s.points.push(hi);
        for e in &s.entries {
            let mf = &plan.mfs[e.term];
            let (bp, nb) = mf.breakpoints();
            for &p in &bp[..nb] {
                if p > lo && p < hi {
                    s.points.push(p);
                }
            }
            if min_imp {
                // mu = level (or 1 - mu = level) on each ramp.
                let w = if e.neg { 1.0 - e.level } else { e.level };
                let (up, down) = match *mf {
                    Mf::Trimf([a, b, c]) => ((a, b), (b, c)),
                    Mf::Trapmf([a, b, c, d]) => ((a, b), (c, d)),
                    _ => unreachable!("analytic path only for trimf/trapmf"),
                };
                for x in [up.0 + w * (up.1 - up.0), down.1 - w * (down.1 - down.0)] {
                    if x > lo && x < hi {
                        s.points.push(x);
                    }
                }
            }
        }
        debug_assert!(s.points.len() <= s.points.capacity());
        // In-place, allocation-free sort (sort_unstable never allocates).
        s.points.sort_unstable_by(f64::total_cmp);
        s.segs.clear();
        let agg_sum = self.fis.agg_method == AggMethod::Sum;
        for i in 0..s.points.len() - 1 {
            let (p, q) = (s.points[i], s.points[i + 1]);
            if q <= p {
                continue;
            }
            let mid = 0.5 * (p + q);
            s.lines.clear();
            for e in &s.entries {
                let piece = plan.mfs[e.term].piece(mid);
                let val = |x: f64| {
                    let m = piece.at(x);
                    if e.neg { 1.0 - m } else { m }
                };
                let (u, v) = if min_imp {
                    if val(mid) >= e.level { (e.level, e.level) } else { (e.level.min(val(p)), e.level.min(val(q))) }
                } else {
                    (e.level * val(p), e.level * val(q))
                };
                let (u, v) = (u.max(0.0), v.max(0.0));
                if u > 0.0 || v > 0.0 {
                    s.lines.push((u, v));
                }
            }
            if s.lines.is_empty() {
                continue;
            }
            if agg_sum {
                let (u, v) = s.lines.iter().fold((0.0, 0.0), |(a, b), &(u, v)| (a + u, b + v));
                s.segs.push(Seg { x0: p, x1: q, f0: u, f1: v });
            } else {
                upper_envelope(&s.lines, p, q, &mut s.segs);
            }
        }
        defuzz_segments(&s.segs, self.fis.defuzz_method)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fis::{DefuzzMethod, Rule, Term, Variable};

    fn var(name: &str, range: [f64; 2], mfs: &[(&str, &[f64])]) -> Variable {
        Variable {
            name: name.into(),
            range,
            terms: mfs.iter().map(|(k, p)| Term { name: k.to_string(), mf: Mf::new(k, p).unwrap() }).collect(),
            extra: vec![],
        }
    }

    fn rule(a: &[i32], c: &[i32], w: f64, conn: Connective) -> Rule {
        Rule { antecedents: a.to_vec(), consequents: c.to_vec(), weight: w, connective: conn }
    }

    /// One input x in [0, 1] with terms "low" = trimf[0 0 1], "high" = trimf[0 1 1];
    /// one output on [0, 10] with trimf [0 0 10] and trimf [0 10 10].
    fn simple(defuzz: DefuzzMethod) -> Fis {
        Fis {
            name: "t".into(),
            version: Some("2.0".into()),
            and_method: AndMethod::Min,
            or_method: OrMethod::Max,
            imp_method: ImpMethod::Min,
            agg_method: AggMethod::Max,
            defuzz_method: defuzz,
            inputs: vec![var("x", [0.0, 1.0], &[("trimf", &[0.0, 0.0, 1.0]), ("trimf", &[0.0, 1.0, 1.0])])],
            outputs: vec![var("y", [0.0, 10.0], &[("trimf", &[0.0, 0.0, 10.0]), ("trimf", &[0.0, 10.0, 10.0])])],
            rules: vec![rule(&[1], &[1], 1.0, Connective::And), rule(&[2], &[2], 1.0, Connective::And)],
            extra: vec![],
        }
    }

    fn eval1(fis: &Fis, mode: Mode, x: &[f64]) -> (f64, EvalStatus) {
        let e = Engine::new(fis.clone(), Options::with_mode(mode)).unwrap();
        let mut s = e.scratch();
        let mut out = [0.0];
        let st = e.evaluate(x, &mut out, &mut s).unwrap();
        (out[0], st)
    }

    #[test]
    fn exact_centroid_hand_worked() {
        // x = 1: only "high" fires with level 1: the set is the triangle
        // [0 10 10], centroid 20/3.
        let f = simple(DefuzzMethod::Centroid);
        let (y, st) = eval1(&f, Mode::Exact, &[1.0]);
        assert!((y - 20.0 / 3.0).abs() < 1e-12, "{y}");
        assert!(!st.any());
        // x = 0.5: both clipped at 0.5, symmetric: centroid 5.
        let (y, _) = eval1(&f, Mode::Exact, &[0.5]);
        assert!((y - 5.0).abs() < 1e-12, "{y}");
        // x = 0.25: low clipped at 0.75, high at 0.25. max(min(.75, 1-y/10), min(.25, y/10)):
        // 0.75 on [0, 2.5], 1 - y/10 on [2.5, 7.5], 0.25 on [7.5, 10].
        let area = 0.75 * 2.5 + 0.5 * (0.75 + 0.25) * 5.0 + 0.25 * 2.5;
        let mom = 0.75 * 2.5 * 1.25
            + (5.0 * (2.5 * (2.0 * 0.75 + 0.25) + 7.5 * (0.75 + 2.0 * 0.25)) / 6.0)
            + 0.25 * 2.5 * 8.75;
        let (y, _) = eval1(&f, Mode::Exact, &[0.25]);
        assert!((y - mom / area).abs() < 1e-12, "{y} vs {}", mom / area);
    }

    #[test]
    fn exact_other_defuzz_hand_worked() {
        // Same x = 0.25 set: max 0.75 on [0, 2.5].
        let (y, _) = eval1(&simple(DefuzzMethod::Som), Mode::Exact, &[0.25]);
        assert_eq!(y, 0.0);
        let (y, _) = eval1(&simple(DefuzzMethod::Lom), Mode::Exact, &[0.25]);
        assert!((y - 2.5).abs() < 1e-12, "{y}");
        let (y, _) = eval1(&simple(DefuzzMethod::Mom), Mode::Exact, &[0.25]);
        assert!((y - 1.25).abs() < 1e-12, "{y}");
        // Bisector of the full triangle [0 10 10] (x = 1): area 5, half 2.5:
        // y^2 / 20 = 2.5 -> y = sqrt(50).
        let (y, _) = eval1(&simple(DefuzzMethod::Bisector), Mode::Exact, &[1.0]);
        assert!((y - 50f64.sqrt()).abs() < 1e-12, "{y}");
        // Isolated maximum point (apex of the unclipped triangle): mom = som = lom = 10.
        for d in [DefuzzMethod::Mom, DefuzzMethod::Som, DefuzzMethod::Lom] {
            let (y, _) = eval1(&simple(d), Mode::Exact, &[1.0]);
            assert!((y - 10.0).abs() < 1e-12, "{d}: {y}");
        }
    }

    #[test]
    fn som_lom_are_signed_on_negative_universe() {
        // Output on [-10, 10], one plateau trapmf [-8 -6 -2 0]: som = -6
        // (smallest value), lom = -2 (largest value); the magnitude reading
        // would swap them.
        let mut f = simple(DefuzzMethod::Som);
        f.outputs =
            vec![var("y", [-10.0, 10.0], &[("trapmf", &[-8.0, -6.0, -2.0, 0.0]), ("trimf", &[0.0, 5.0, 10.0])])];
        for mode in [Mode::Exact, Mode::Matlab, Mode::Octave] {
            f.defuzz_method = DefuzzMethod::Som;
            assert!((eval1(&f, mode, &[0.0]).0 - -6.0).abs() < 1e-12, "{mode:?}");
            f.defuzz_method = DefuzzMethod::Lom;
            assert!((eval1(&f, mode, &[0.0]).0 - -2.0).abs() < 1e-12, "{mode:?}");
            f.defuzz_method = DefuzzMethod::Mom;
            assert!((eval1(&f, mode, &[0.0]).0 - -4.0).abs() < 1e-12, "{mode:?}");
        }
    }

    #[test]
    fn matlab_and_octave_centroid_hand_worked() {
        // x = 1: triangle [0 10 10] sampled at 0, 0.1, ..., 10 (mu_k = k/100):
        // sum(mu x) / sum(mu) = (sum k^2 / 10) / (sum k) * ... = 10 * (2*100+1)/(3*100).
        let f = simple(DefuzzMethod::Centroid);
        let (y, _) = eval1(&f, Mode::Matlab, &[1.0]);
        assert!((y - 10.0 * 201.0 / 300.0).abs() < 1e-12, "{y}");
        // trapz: exact integral of the linear interpolant of x*mu (quadratic):
        // trapz(x, x mu) = sum over intervals, den = 5 exactly.
        let (y, _) = eval1(&f, Mode::Octave, &[1.0]);
        let h: f64 = 0.1;
        let num: f64 = (0..100)
            .map(|k| {
                let (a, b) = (k as f64 * h, (k + 1) as f64 * h);
                h * (a * a / 10.0 + b * b / 10.0) / 2.0
            })
            .sum();
        assert!((y - num / 5.0).abs() < 1e-12, "{y} vs {}", num / 5.0);
    }

    #[test]
    fn no_rule_fired_gives_middle_in_every_mode() {
        // Rule 1 only, with an input term that is 0 at x = 1.
        let mut f = simple(DefuzzMethod::Centroid);
        f.rules.truncate(1);
        for d in
            [DefuzzMethod::Centroid, DefuzzMethod::Bisector, DefuzzMethod::Mom, DefuzzMethod::Som, DefuzzMethod::Lom]
        {
            f.defuzz_method = d;
            for mode in [Mode::Exact, Mode::Matlab, Mode::Octave] {
                let (y, st) = eval1(&f, mode, &[1.0]);
                assert_eq!(y, 5.0, "{d} {mode:?}");
                assert!(st.no_rule_fired);
            }
        }
        let (y, st) = eval1(&f, Mode::Matlab, &[f64::NAN]);
        assert_eq!(y, 5.0);
        assert!(st.input_nan);
    }

    #[test]
    fn out_of_range_input_is_evaluated_as_given_and_flagged() {
        let mut f = simple(DefuzzMethod::Centroid);
        // Make "high" extend beyond the range so the out-of-range value matters.
        f.inputs[0].terms[1].mf = Mf::Trimf([0.0, 2.0, 2.0]);
        let e = Engine::new(f, Options::default()).unwrap();
        let mut s = e.scratch();
        let mut out = [0.0];
        let st = e.evaluate(&[1.5], &mut out, &mut s).unwrap();
        assert!(st.input_out_of_range && s.input_out_of_range(0));
        assert!((s.firing_strengths()[1] - 0.75).abs() < 1e-15);
        let st = e.evaluate(&[0.5], &mut out, &mut s).unwrap();
        assert!(!st.input_out_of_range && !s.input_out_of_range(0));
    }

    #[test]
    fn operators_not_dont_care_weights() {
        // Two inputs; check firing strengths directly.
        let base = simple(DefuzzMethod::Centroid);
        let mut f = base.clone();
        f.inputs.push(var("z", [0.0, 1.0], &[("trimf", &[0.0, 0.0, 1.0]), ("trimf", &[0.0, 1.0, 1.0])]));
        f.rules = vec![
            rule(&[1, 2], &[1], 1.0, Connective::And),  // min(1-x, z)
            rule(&[1, 2], &[1], 1.0, Connective::Or),   // max(1-x, z)
            rule(&[-1, 0], &[2], 0.5, Connective::And), // 0.5 * x
            rule(&[0, -2], &[0], 1.0, Connective::Or),  // 1 - z
        ];
        let (x, z) = (0.3, 0.6);
        for (and, or) in [(AndMethod::Min, OrMethod::Max), (AndMethod::Prod, OrMethod::Probor)] {
            f.and_method = and;
            f.or_method = or;
            let e = Engine::new(f.clone(), Options::default()).unwrap();
            let mut s = e.scratch();
            let mut out = [0.0];
            e.evaluate(&[x, z], &mut out, &mut s).unwrap();
            let fs = s.firing_strengths();
            let (a, b) = (1.0 - x, z);
            let (and_v, or_v) = match and {
                AndMethod::Min => (a.min(b), a.max(b)),
                AndMethod::Prod => (a * b, a + b - a * b),
            };
            assert!((fs[0] - and_v).abs() < 1e-15);
            assert!((fs[1] - or_v).abs() < 1e-15);
            assert!((fs[2] - 0.5 * x).abs() < 1e-15);
            assert!((fs[3] - (1.0 - z)).abs() < 1e-15);
        }
    }

    #[test]
    fn implication_and_aggregation_variants_agree_with_fine_sampling() {
        // Exact analytic path vs the Octave trapezoid rule on a very fine
        // grid, for every implication/aggregation/defuzz combination,
        // including negated consequents. (No interior shoulder here: a jump
        // makes the trapezoid reference converge only like O(h).)
        let mut f = simple(DefuzzMethod::Centroid);
        f.outputs = vec![var(
            "y",
            [-3.0, 10.0],
            &[("trimf", &[-3.0, 0.0, 6.0]), ("trapmf", &[1.0, 4.0, 6.0, 12.0]), ("trimf", &[2.0, 2.5, 3.0])],
        )];
        f.rules = vec![
            rule(&[1], &[1], 1.0, Connective::And),
            rule(&[2], &[2], 0.8, Connective::And),
            rule(&[2], &[3], 1.0, Connective::And),
            rule(&[1], &[-3], 0.3, Connective::And),
        ];
        for imp in [ImpMethod::Min, ImpMethod::Prod] {
            for agg in [AggMethod::Max, AggMethod::Sum] {
                f.imp_method = imp;
                f.agg_method = agg;
                for x in [0.0, 0.2, 0.5, 0.77, 1.0] {
                    let exact = Engine::new(f.clone(), Options::with_mode(Mode::Exact)).unwrap();
                    assert!(exact.output_is_exact(0));
                    let fine =
                        Engine::new(f.clone(), Options { mode: Mode::Octave, points: 400_001, fallback_points: 2 })
                            .unwrap();
                    let (mut a, mut b) = ([0.0], [0.0]);
                    exact.evaluate(&[x], &mut a, &mut exact.scratch()).unwrap();
                    fine.evaluate(&[x], &mut b, &mut fine.scratch()).unwrap();
                    assert!((a[0] - b[0]).abs() < 1e-8, "{imp} {agg} x={x}: {} vs {}", a[0], b[0]);
                }
            }
        }
    }

    #[test]
    fn fallback_is_reported() {
        let mut f = simple(DefuzzMethod::Centroid);
        f.outputs[0].terms[0].mf = Mf::Gaussmf([2.0, 0.0]);
        let e = Engine::new(f.clone(), Options::with_mode(Mode::Exact)).unwrap();
        assert!(!e.output_is_exact(0));
        f.outputs[0].terms[0].mf = Mf::Trimf([0.0, 0.0, 10.0]);
        f.agg_method = AggMethod::Probor;
        let e = Engine::new(f, Options::with_mode(Mode::Exact)).unwrap();
        assert!(!e.output_is_exact(0));
    }

    #[test]
    fn and_rule_bases_skip_only_rules_that_cannot_fire() {
        // All-AND rules (the PremiseMasks path): NOT, don't care and weights,
        // at points where terms are 0, so rules are skipped and rules that
        // fired in the previous evaluation must read 0 again.
        let mut f = simple(DefuzzMethod::Centroid);
        f.inputs.push(var("z", [0.0, 1.0], &[("trimf", &[0.0, 0.0, 0.5]), ("trimf", &[0.5, 1.0, 1.0])]));
        f.rules = vec![
            rule(&[1, 2], &[1], 1.0, Connective::And),  // (1-x) ^ hi(z)
            rule(&[2, 1], &[2], 0.5, Connective::And),  // 0.5 x ^ lo(z)
            rule(&[-1, 0], &[2], 1.0, Connective::And), // x
            rule(&[0, -2], &[1], 1.0, Connective::And), // 1 - hi(z)
        ];
        let lo = |z: f64| if z < 0.5 { 1.0 - 2.0 * z } else { 0.0 };
        let hi = |z: f64| if z > 0.5 { 2.0 * z - 1.0 } else { 0.0 };
        for and in [AndMethod::Min, AndMethod::Prod] {
            f.and_method = and;
            let e = Engine::new(f.clone(), Options::default()).unwrap();
            assert!(e.premise_masks.is_some());
            let mut s = e.scratch();
            let mut out = [0.0];
            for (x, z) in [(0.3, 0.9), (1.0, 0.2), (0.0, 0.0), (0.5, 0.5), (0.7, 1.0), (0.3, 0.9), (1.0, 0.0)] {
                e.evaluate(&[x, z], &mut out, &mut s).unwrap();
                let op = |a: f64, b: f64| if and == AndMethod::Min { a.min(b) } else { a * b };
                let want = [op(1.0 - x, hi(z)), 0.5 * op(x, lo(z)), x, 1.0 - hi(z)];
                for (r, (&got, want)) in s.firing_strengths().iter().zip(want).enumerate() {
                    assert!((got - want).abs() < 1e-15, "{and} x={x} z={z} rule {}: {got} vs {want}", r + 1);
                }
            }
        }
    }

    #[test]
    fn fast_fuzzifier_matches_mf_eval() {
        // Bit for bit (up to the sign of a zero), on a dense sweep with every break point, its
        // neighbours and the infinities, for regular, shoulder, spike,
        // crossing and huge-but-finite shapes (and the fallbacks).
        let shapes: [(&str, &[f64]); 12] = [
            ("trimf", &[0.0, 0.25, 0.5]),
            ("trimf", &[0.0, 0.0, 0.25]),
            ("trimf", &[0.75, 1.0, 1.0]),
            ("trimf", &[2.0, 2.0, 2.0]),
            ("trimf", &[-1.5, -1.0, -0.5]),
            ("trimf", &[f64::NEG_INFINITY, 0.0, 1.0]),
            ("trapmf", &[-3.0, -2.0, -1.0, -0.5]),
            ("trapmf", &[0.0, 0.0, 2.0, 4.0]),
            ("trapmf", &[0.0, 2.0, 0.0, 2.0]),
            ("trapmf", &[1.0, 1.0, 1.0, 1.0]),
            ("trapmf", &[-1e300, -1e299, 1e299, 1e300]),
            ("trapmf", &[0.5, 1.0, 2.0, f64::INFINITY]),
        ];
        for (kind, p) in shapes {
            let mf = Mf::new(kind, p).unwrap();
            let fast = Fuzzifier::new(mf);
            let mut xs: Vec<f64> = (-400..=400).map(|k| k as f64 * 0.0137).collect();
            for &q in p.iter().filter(|q| q.is_finite()) {
                xs.extend([q, q.next_down(), q.next_up(), q + 1e-9, q - 1e-9]);
            }
            xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MAX, f64::MIN, 0.0, -0.0]);
            for x in xs {
                let (f, m) = (fast.eval(x), mf.eval(x));
                // Same bits, but a zero may be +0 for -0.
                assert!(
                    f.to_bits() == m.to_bits() || f == 0.0 && m == 0.0,
                    "{kind} {p:?} at x = {x:e}: {f:e} vs {m:e}"
                );
            }
        }
    }

    #[test]
    fn errors() {
        let e = Engine::new(simple(DefuzzMethod::Centroid), Options::default()).unwrap();
        let other = Engine::new(simple(DefuzzMethod::Centroid), Options::default()).unwrap();
        let mut s = e.scratch();
        let mut out = [0.0];
        assert_eq!(e.evaluate(&[1.0, 2.0], &mut out, &mut s), Err(EvalError::InputCount { expected: 1, found: 2 }));
        assert_eq!(e.evaluate(&[1.0], &mut [0.0; 2], &mut s), Err(EvalError::OutputCount { expected: 1, found: 2 }));
        assert_eq!(e.evaluate(&[1.0], &mut out, &mut other.scratch()), Err(EvalError::ForeignScratch));
        assert!(Engine::new(simple(DefuzzMethod::Centroid), Options { points: 1, ..Options::default() }).is_err());
    }
}
