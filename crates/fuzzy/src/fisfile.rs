//! Reading and writing MATLAB `.fis` files.
//!
//! The reader accepts the variations found in real files (MATLAB's and the
//! Octave fuzzy-logic-toolkit's examples): blank lines, `%` and `#` comment
//! lines, spaces around `=`, `:` and `,`, leading indentation, extra keys
//! (kept verbatim for the writer), `Version=2.0`. It refuses what the engine
//! cannot evaluate — Sugeno systems, custom or Sugeno-only MF types
//! (`constant`, `linear`), methods other than MATLAB's built-ins, Octave's
//! hedges (fractional rule indices) — with a message naming the feature.
//!
//! The writer emits MATLAB's layout with numbers in Rust's shortest
//! round-trip form, so `read(write(fis)) == fis` bit for bit.

use crate::fis::{
    AggMethod, AndMethod, Connective, DefuzzMethod, Fis, ImpMethod, MAX_OUTPUT_RANGE, OrMethod, Rule, Term, Variable,
};
use crate::mf::Mf;
use std::fmt::{self, Write as _};
use std::path::Path;

/// What went wrong reading or writing a `.fis` file.
#[derive(Debug, Clone, PartialEq)]
pub enum FisErrorKind {
    /// The file could not be read.
    Io(String),
    /// The text does not have the expected form.
    Syntax {
        /// What the reader expected at that point.
        expected: String,
        /// What it found instead.
        found: String,
    },
    /// A feature the engine does not implement (named in the message).
    Unsupported(String),
    /// Well-formed but inconsistent (counts that do not match, bad ranges,
    /// invalid MF parameters, rule indices out of range).
    Invalid(String),
}

/// A `.fis` read or write error naming the file and, when it applies, the
/// 1-based line number.
#[derive(Debug, Clone, PartialEq)]
pub struct FisError {
    /// The file name as given to the reader (or `<string>`).
    pub file: String,
    /// 1-based line number, if the error belongs to one line.
    pub line: Option<usize>,
    /// What is wrong.
    pub kind: FisErrorKind,
}

impl fmt::Display for FisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: ", self.file, l)?,
            None => write!(f, "{}: ", self.file)?,
        }
        match &self.kind {
            FisErrorKind::Io(e) => write!(f, "cannot read file: {e}"),
            FisErrorKind::Syntax { expected, found } => write!(f, "expected {expected}, found {found}"),
            FisErrorKind::Unsupported(what) => write!(f, "unsupported: {what}"),
            FisErrorKind::Invalid(what) => write!(f, "invalid: {what}"),
        }
    }
}

impl std::error::Error for FisError {}

struct Ctx<'a> {
    file: &'a str,
}

impl Ctx<'_> {
    fn err(&self, line: Option<usize>, kind: FisErrorKind) -> FisError {
        FisError { file: self.file.to_string(), line, kind }
    }
    fn syntax(&self, line: usize, expected: impl Into<String>, found: &str) -> FisError {
        let found = if found.is_empty() { "end of line".to_string() } else { format!("'{found}'") };
        self.err(Some(line), FisErrorKind::Syntax { expected: expected.into(), found })
    }
    fn unsupported(&self, line: usize, what: String) -> FisError {
        self.err(Some(line), FisErrorKind::Unsupported(what))
    }
    fn invalid(&self, line: Option<usize>, what: String) -> FisError {
        self.err(line, FisErrorKind::Invalid(what))
    }
}

#[derive(Default)]
struct Section {
    line: usize,
    keys: Vec<(String, String, usize)>,
}

impl Section {
    fn get(&self, key: &str) -> Option<(&str, usize)> {
        self.keys.iter().find(|(k, _, _)| k.eq_ignore_ascii_case(key)).map(|(_, v, l)| (v.as_str(), *l))
    }
}

fn unquote<'a>(ctx: &Ctx, line: usize, v: &'a str) -> Result<&'a str, FisError> {
    let v = v.trim();
    if v.len() >= 2 && v.starts_with('\'') && v.ends_with('\'') {
        Ok(&v[1..v.len() - 1])
    } else {
        Err(ctx.syntax(line, "a quoted string like 'name'", v))
    }
}

fn parse_f64(ctx: &Ctx, line: usize, s: &str, what: &str) -> Result<f64, FisError> {
    s.trim().parse::<f64>().map_err(|_| ctx.syntax(line, format!("a number ({what})"), s.trim()))
}

fn parse_usize(ctx: &Ctx, line: usize, s: &str, what: &str) -> Result<usize, FisError> {
    s.trim().parse::<usize>().map_err(|_| ctx.syntax(line, format!("a non-negative integer ({what})"), s.trim()))
}

/// `[a b c]` (spaces and/or commas between numbers).
fn parse_vector(ctx: &Ctx, line: usize, s: &str, what: &str) -> Result<Vec<f64>, FisError> {
    let t = s.trim();
    let inner = t
        .strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .ok_or_else(|| ctx.syntax(line, format!("a bracketed vector like [0 1] ({what})"), t))?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|p| !p.is_empty())
        .map(|p| parse_f64(ctx, line, p, what))
        .collect()
}

/// `'name':'type',[params]`
fn parse_mf(ctx: &Ctx, line: usize, v: &str) -> Result<Term, FisError> {
    let expected = "an MF definition like 'name':'trimf',[a b c]";
    let v = v.trim();
    let rest = v.strip_prefix('\'').ok_or_else(|| ctx.syntax(line, expected, v))?;
    let end = rest.find('\'').ok_or_else(|| ctx.syntax(line, "a closing quote after the MF name", v))?;
    let name = &rest[..end];
    let rest = rest[end + 1..].trim_start();
    let rest = rest.strip_prefix(':').ok_or_else(|| ctx.syntax(line, "':' after the MF name", rest))?.trim_start();
    let rest = rest.strip_prefix('\'').ok_or_else(|| ctx.syntax(line, "a quoted MF type like 'trimf'", rest))?;
    let end = rest.find('\'').ok_or_else(|| ctx.syntax(line, "a closing quote after the MF type", rest))?;
    let kind = &rest[..end];
    let rest = rest[end + 1..].trim_start();
    let rest = rest.strip_prefix(',').ok_or_else(|| ctx.syntax(line, "',' after the MF type", rest))?;
    let params = parse_vector(ctx, line, rest, "MF parameters")?;
    let mf = Mf::new(kind, &params).map_err(|e| match e {
        crate::mf::MfError::UnknownType(_) => ctx.unsupported(line, e.to_string()),
        _ => ctx.invalid(Some(line), format!("MF '{name}': {e}")),
    })?;
    Ok(Term { name: name.to_string(), mf })
}

fn parse_rule_index(ctx: &Ctx, line: usize, s: &str) -> Result<i32, FisError> {
    if let Ok(k) = s.parse::<i32>() {
        return Ok(k);
    }
    if s.parse::<f64>().is_ok() {
        return Err(ctx.unsupported(
            line,
            format!("rule index {s}: fractional indices are hedges (an Octave extension), not supported"),
        ));
    }
    Err(ctx.syntax(line, "an integer term index", s))
}

/// `1 -2, 3 0 (0.5) : 1`
fn parse_rule(ctx: &Ctx, line: usize, text: &str, n_in: usize, n_out: usize) -> Result<Rule, FisError> {
    let form = "a rule like '1 2, 3 (1) : 1'";
    let (body, conn) =
        text.split_once(':').ok_or_else(|| ctx.syntax(line, format!("':' and a connective in {form}"), text))?;
    let connective = match conn.trim() {
        "1" => Connective::And,
        "2" => Connective::Or,
        other => return Err(ctx.syntax(line, "connective 1 (AND) or 2 (OR) after ':'", other)),
    };
    let (lists, weight) =
        body.split_once('(').ok_or_else(|| ctx.syntax(line, format!("a weight in parentheses in {form}"), text))?;
    let weight = weight.trim();
    let weight = weight.strip_suffix(')').ok_or_else(|| ctx.syntax(line, "')' after the rule weight", weight))?;
    let weight = parse_f64(ctx, line, weight, "rule weight")?;
    let (ante, cons) = lists
        .split_once(',')
        .ok_or_else(|| ctx.syntax(line, format!("',' between antecedents and consequents in {form}"), text))?;
    let idx = |s: &str| -> Result<Vec<i32>, FisError> {
        s.split(|c: char| c.is_whitespace() || c == ',')
            .filter(|p| !p.is_empty())
            .map(|p| parse_rule_index(ctx, line, p))
            .collect()
    };
    let antecedents = idx(ante)?;
    let consequents = idx(cons)?;
    if antecedents.len() != n_in {
        let found = format!("{} ('{}')", antecedents.len(), ante.trim());
        return Err(ctx.syntax(line, format!("{n_in} antecedent indices (NumInputs={n_in})"), &found));
    }
    if consequents.len() != n_out {
        let found = format!("{} ('{}')", consequents.len(), cons.trim());
        return Err(ctx.syntax(line, format!("{n_out} consequent indices (NumOutputs={n_out})"), &found));
    }
    Ok(Rule { antecedents, consequents, weight, connective })
}

fn method<T>(ctx: &Ctx, sys: &Section, key: &str, names: &str, parse: fn(&str) -> Option<T>) -> Result<T, FisError> {
    let (v, l) = sys.get(key).ok_or_else(|| {
        ctx.err(
            Some(sys.line),
            FisErrorKind::Syntax { expected: format!("a {key}= line in [System]"), found: "none".into() },
        )
    })?;
    let name = unquote(ctx, l, v)?;
    parse(name).ok_or_else(|| ctx.unsupported(l, format!("{key}='{name}' (supported: {})", names.trim_end())))
}

fn variable(ctx: &Ctx, sec: &Section, title: &str) -> Result<Variable, FisError> {
    let need = |key: &str| {
        sec.get(key).ok_or_else(|| {
            ctx.err(
                Some(sec.line),
                FisErrorKind::Syntax { expected: format!("a {key}= line in [{title}]"), found: "none".into() },
            )
        })
    };
    let (v, l) = need("Name")?;
    let name = unquote(ctx, l, v)?.to_string();
    let (v, l) = need("Range")?;
    let r = parse_vector(ctx, l, v, "Range")?;
    if r.len() != 2 {
        return Err(ctx.syntax(l, "Range=[lo hi] with two numbers", v.trim()));
    }
    if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
        return Err(ctx.invalid(Some(l), format!("[{title}] Range must be finite with lo < hi, got {}", v.trim())));
    }
    if title.starts_with("Output") && !(r[0].abs() <= MAX_OUTPUT_RANGE && r[1].abs() <= MAX_OUTPUT_RANGE) {
        return Err(ctx.invalid(
            Some(l),
            format!("[{title}] Range must lie within ±{MAX_OUTPUT_RANGE:e} (an engine limit), got {}", v.trim()),
        ));
    }
    let (v, nl) = need("NumMFs")?;
    let n = parse_usize(ctx, nl, v, "NumMFs")?;
    let mut terms: Vec<(usize, Term)> = Vec::new();
    let mut extra = Vec::new();
    for (k, v, l) in &sec.keys {
        let lower = k.to_ascii_lowercase();
        if ["name", "range", "nummfs"].contains(&lower.as_str()) {
            continue;
        }
        if let Some(idx) = lower.strip_prefix("mf").and_then(|d| d.parse::<usize>().ok()) {
            if idx == 0 || idx > n {
                return Err(ctx.invalid(Some(*l), format!("{k} in [{title}] but NumMFs={n}")));
            }
            if terms.iter().any(|(i, _)| *i == idx) {
                return Err(ctx.invalid(Some(*l), format!("{k} defined twice in [{title}]")));
            }
            terms.push((idx, parse_mf(ctx, *l, v)?));
        } else {
            extra.push((k.clone(), v.clone()));
        }
    }
    if terms.len() != n {
        return Err(ctx.invalid(Some(nl), format!("NumMFs={n} but [{title}] defines {} MFs", terms.len())));
    }
    terms.sort_by_key(|(i, _)| *i);
    Ok(Variable { name, range: [r[0], r[1]], terms: terms.into_iter().map(|(_, t)| t).collect(), extra })
}

impl Fis {
    /// Reads a `.fis` file. Errors name the file and the line.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Fis, FisError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| FisError {
            file: file.clone(),
            line: None,
            kind: FisErrorKind::Io(e.to_string()),
        })?;
        Fis::from_fis_bytes(&bytes, &file)
    }

    /// Parses the bytes of a `.fis` file, which must be UTF-8 text (ASCII in
    /// practice); a byte that is not is reported with its line and column.
    pub fn from_fis_bytes(bytes: &[u8], file: &str) -> Result<Fis, FisError> {
        match std::str::from_utf8(bytes) {
            Ok(text) => Fis::from_fis_str(text, file),
            Err(e) => {
                let at = e.valid_up_to();
                let start = bytes[..at].iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
                let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
                Err(FisError {
                    file: file.to_string(),
                    line: Some(line),
                    kind: FisErrorKind::Syntax {
                        expected: "UTF-8 text".into(),
                        found: format!("byte 0x{:02x} at column {}", bytes[at], at - start + 1),
                    },
                })
            }
        }
    }

    /// Parses the text of a `.fis` file; `file` is the name used in errors.
    ///
    /// About 110 lines: one pass over the file's sections ([System], [Input*], [Output*],
    /// [Rules]) that keeps the line number for every error; the per-section work is in helpers.
    pub fn from_fis_str(text: &str, file: &str) -> Result<Fis, FisError> {
        let ctx = Ctx { file };
        let Sections { system, inputs, outputs, rule_lines } = split_sections(&ctx, text)?;

        let sys = system.ok_or_else(|| {
            ctx.err(None, FisErrorKind::Syntax { expected: "a [System] section".into(), found: "none".into() })
        })?;
        let name = match sys.get("Name") {
            Some((v, l)) => unquote(&ctx, l, v)?.to_string(),
            None => String::new(),
        };
        match sys.get("Type") {
            Some((v, l)) => {
                let ty = unquote(&ctx, l, v)?;
                if !ty.eq_ignore_ascii_case("mamdani") {
                    return Err(ctx.unsupported(l, format!("Type='{ty}' (only 'mamdani' systems are supported)")));
                }
            }
            None => {
                return Err(ctx.err(
                    Some(sys.line),
                    FisErrorKind::Syntax { expected: "a Type= line in [System]".into(), found: "none".into() },
                ));
            }
        }
        let version = sys.get("Version").map(|(v, _)| v.to_string());
        let count = |key: &str| -> Result<(usize, usize), FisError> {
            let (v, l) = sys.get(key).ok_or_else(|| {
                ctx.err(
                    Some(sys.line),
                    FisErrorKind::Syntax { expected: format!("a {key}= line in [System]"), found: "none".into() },
                )
            })?;
            Ok((parse_usize(&ctx, l, v, key)?, l))
        };
        let (n_in, l_in) = count("NumInputs")?;
        let (n_out, l_out) = count("NumOutputs")?;
        let n_rules = match sys.get("NumRules") {
            Some((v, l)) => Some((parse_usize(&ctx, l, v, "NumRules")?, l)),
            None => None,
        };
        let and_method = method(&ctx, &sys, "AndMethod", AndMethod::NAMES, AndMethod::from_name)?;
        let or_method = method(&ctx, &sys, "OrMethod", OrMethod::NAMES, OrMethod::from_name)?;
        let imp_method = method(&ctx, &sys, "ImpMethod", ImpMethod::NAMES, ImpMethod::from_name)?;
        let agg_method = method(&ctx, &sys, "AggMethod", AggMethod::NAMES, AggMethod::from_name)?;
        let defuzz_method = method(&ctx, &sys, "DefuzzMethod", DefuzzMethod::NAMES, DefuzzMethod::from_name)?;
        const KNOWN: [&str; 11] = [
            "name",
            "type",
            "version",
            "numinputs",
            "numoutputs",
            "numrules",
            "andmethod",
            "ormethod",
            "impmethod",
            "aggmethod",
            "defuzzmethod",
        ];
        let extra = sys
            .keys
            .iter()
            .filter(|(k, _, _)| !KNOWN.contains(&k.to_ascii_lowercase().as_str()))
            .map(|(k, v, _)| (k.clone(), v.clone()))
            .collect();

        let vars = |secs: Vec<(usize, Section)>, n: usize, l: usize, kind: &str, key: &str| {
            let mut secs = secs;
            secs.sort_by_key(|(i, _)| *i);
            for (want, (i, sec)) in secs.iter().enumerate() {
                if *i != want + 1 {
                    return Err(ctx.invalid(
                        Some(sec.line),
                        format!("[{kind}{i}] out of sequence, expected [{kind}{}]", want + 1),
                    ));
                }
            }
            if secs.len() != n {
                return Err(
                    ctx.invalid(Some(l), format!("{key}={n} but the file has {} [{kind}N] sections", secs.len()))
                );
            }
            secs.iter().map(|(i, sec)| variable(&ctx, sec, &format!("{kind}{i}"))).collect::<Result<Vec<_>, _>>()
        };
        let inputs = vars(inputs, n_in, l_in, "Input", "NumInputs")?;
        let outputs = vars(outputs, n_out, l_out, "Output", "NumOutputs")?;

        let rules = check_rules(&ctx, &rule_lines, &inputs, &outputs)?;
        if let Some((n, l)) = n_rules
            && n != rules.len()
        {
            return Err(ctx.invalid(Some(l), format!("NumRules={n} but [Rules] has {} rule lines", rules.len())));
        }
        let fis = Fis {
            name,
            version,
            and_method,
            or_method,
            imp_method,
            agg_method,
            defuzz_method,
            inputs,
            outputs,
            rules,
            extra,
        };
        fis.validate().map_err(|e| ctx.invalid(None, e.to_string()))?;
        Ok(fis)
    }

    /// Writes the system in MATLAB's `.fis` layout. Fails only for names that
    /// cannot be written (containing a quote or a line break).
    pub fn to_fis_string(&self) -> Result<String, FisError> {
        let bad = |what: String| FisError { file: "<output>".into(), line: None, kind: FisErrorKind::Invalid(what) };
        let check = |s: &str| {
            if s.contains(['\'', '\n', '\r']) {
                Err(bad(format!("name {s:?} contains a quote or line break and cannot be written to a .fis file")))
            } else {
                Ok(())
            }
        };
        let mut o = String::new();
        check(&self.name)?;
        // Writing to a String cannot fail.
        let _ = writeln!(o, "[System]\nName='{}'\nType='mamdani'", self.name);
        if let Some(v) = &self.version {
            let _ = writeln!(o, "Version={v}");
        }
        let _ = writeln!(
            o,
            "NumInputs={}\nNumOutputs={}\nNumRules={}\nAndMethod='{}'\nOrMethod='{}'\nImpMethod='{}'\nAggMethod='{}'\nDefuzzMethod='{}'",
            self.inputs.len(),
            self.outputs.len(),
            self.rules.len(),
            self.and_method,
            self.or_method,
            self.imp_method,
            self.agg_method,
            self.defuzz_method
        );
        for (k, v) in &self.extra {
            let _ = writeln!(o, "{k}={v}");
        }
        for (kind, vars) in [("Input", &self.inputs), ("Output", &self.outputs)] {
            for (i, v) in vars.iter().enumerate() {
                check(&v.name)?;
                let _ = writeln!(o, "\n[{kind}{}]\nName='{}'", i + 1, v.name);
                let _ = writeln!(o, "Range=[{} {}]\nNumMFs={}", num(v.range[0]), num(v.range[1]), v.terms.len());
                for (k, t) in v.terms.iter().enumerate() {
                    check(&t.name)?;
                    let p: Vec<String> = t.mf.params().iter().map(|&x| num(x)).collect();
                    let _ = writeln!(o, "MF{}='{}':'{}',[{}]", k + 1, t.name, t.mf.type_name(), p.join(" "));
                }
                for (k, val) in &v.extra {
                    let _ = writeln!(o, "{k}={val}");
                }
            }
        }
        o.push_str("\n[Rules]\n");
        for r in &self.rules {
            let a: Vec<String> = r.antecedents.iter().map(|k| k.to_string()).collect();
            let c: Vec<String> = r.consequents.iter().map(|k| k.to_string()).collect();
            let conn = match r.connective {
                Connective::And => 1,
                Connective::Or => 2,
            };
            let _ = writeln!(o, "{}, {} ({}) : {}", a.join(" "), c.join(" "), num(r.weight), conn);
        }
        Ok(o)
    }

    /// Writes the system to a file (see [`Fis::to_fis_string`]).
    pub fn write_path(&self, path: impl AsRef<Path>) -> Result<(), FisError> {
        let path = path.as_ref();
        let text = self.to_fis_string()?;
        std::fs::write(path, text).map_err(|e| FisError {
            file: path.display().to_string(),
            line: None,
            kind: FisErrorKind::Io(e.to_string()),
        })
    }
}

/// Shortest decimal text that parses back to the same f64 (Rust's float
/// formatting guarantees the round trip); exponent form for very large or
/// small magnitudes, `Inf`/`-Inf` as MATLAB spells them.
fn num(x: f64) -> String {
    if x.is_infinite() {
        return if x > 0.0 { "Inf".into() } else { "-Inf".into() };
    }
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) { format!("{x:?}") } else { format!("{x}") }
}

/// The sections of a `.fis` text in file order, each with its `Key=Value` lines, and the rule
/// lines; syntax errors name the line.
struct Sections<'a> {
    system: Option<Section>,
    inputs: Vec<(usize, Section)>,
    outputs: Vec<(usize, Section)>,
    rule_lines: Vec<(usize, &'a str)>,
}

fn split_sections<'a>(ctx: &Ctx, text: &'a str) -> Result<Sections<'a>, FisError> {
    let mut system: Option<Section> = None;
    let mut inputs: Vec<(usize, Section)> = Vec::new();
    let mut outputs: Vec<(usize, Section)> = Vec::new();
    let mut rules_line: Option<usize> = None;
    let mut rule_lines: Vec<(usize, &str)> = Vec::new();
    #[derive(Clone, Copy)]
    enum Cur {
        None,
        System,
        Input,
        Output,
        Rules,
    }
    let mut cur = Cur::None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim();
        if t.is_empty() || t.starts_with('%') || t.starts_with('#') {
            continue;
        }
        if t.starts_with('[') && t.ends_with(']') && !matches!(cur, Cur::Rules) || t.eq_ignore_ascii_case("[rules]") {
            let title = &t[1..t.len() - 1];
            let lower = title.trim().to_ascii_lowercase();
            let sec = Section { line, keys: Vec::new() };
            let numbered = |prefix: &str| lower.strip_prefix(prefix).and_then(|d| d.parse::<usize>().ok());
            if lower == "system" {
                if system.is_some() {
                    return Err(ctx.invalid(Some(line), "second [System] section".into()));
                }
                system = Some(sec);
                cur = Cur::System;
            } else if lower == "rules" {
                if rules_line.is_some() {
                    return Err(ctx.invalid(Some(line), "second [Rules] section".into()));
                }
                rules_line = Some(line);
                cur = Cur::Rules;
            } else if let Some(n) = numbered("input") {
                inputs.push((n, sec));
                cur = Cur::Input;
            } else if let Some(n) = numbered("output") {
                outputs.push((n, sec));
                cur = Cur::Output;
            } else {
                return Err(ctx.syntax(line, "a section [System], [InputN], [OutputN] or [Rules]", t));
            }
            continue;
        }
        let sec = match cur {
            Cur::None => return Err(ctx.syntax(line, "a section header such as [System]", t)),
            Cur::Rules => {
                rule_lines.push((line, t));
                continue;
            }
            Cur::System => system.as_mut(),
            Cur::Input => inputs.last_mut().map(|(_, s)| s),
            Cur::Output => outputs.last_mut().map(|(_, s)| s),
        };
        let sec = sec.expect("current section exists");
        let (k, v) = t.split_once('=').ok_or_else(|| ctx.syntax(line, "Key=Value", t))?;
        let k = k.trim();
        if k.is_empty() || !k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(ctx.syntax(line, "a key name before '='", k));
        }
        if sec.get(k).is_some() {
            return Err(ctx.invalid(Some(line), format!("key {k} given twice in the same section")));
        }
        sec.keys.push((k.to_string(), v.trim().to_string(), line));
    }

    Ok(Sections { system, inputs, outputs, rule_lines })
}

/// The rule lines parsed and checked against the variables (term indices, an antecedent,
/// weights in [0, 1]).
fn check_rules(
    ctx: &Ctx,
    rule_lines: &[(usize, &str)],
    inputs: &[Variable],
    outputs: &[Variable],
) -> Result<Vec<Rule>, FisError> {
    let (n_in, n_out) = (inputs.len(), outputs.len());
    let mut rules = Vec::with_capacity(rule_lines.len());
    for &(line, t) in rule_lines {
        let rule = parse_rule(ctx, line, t, n_in, n_out)?;
        for (kind, idx, vars) in [("input", &rule.antecedents, &inputs), ("output", &rule.consequents, &outputs)] {
            for (j, (&k, v)) in idx.iter().zip(vars.iter()).enumerate() {
                if k.unsigned_abs() as usize > v.terms.len() {
                    return Err(ctx.invalid(
                        Some(line),
                        format!(
                            "{kind} {} ('{}') has {} MFs, rule index {k} is out of range",
                            j + 1,
                            v.name,
                            v.terms.len()
                        ),
                    ));
                }
            }
        }
        if rule.antecedents.iter().all(|&k| k == 0) && n_in > 0 {
            return Err(ctx.invalid(Some(line), "rule has no antecedent (every input is 0 = don't care)".into()));
        }
        if !(0.0..=1.0).contains(&rule.weight) {
            return Err(ctx.invalid(Some(line), format!("rule weight {} is outside [0, 1]", rule.weight)));
        }
        rules.push(rule);
    }
    Ok(rules)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const TIPPER: &str = "\
% a comment
[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 2, 3 (1) : 2
";

    fn err_of(text: &str) -> FisError {
        Fis::from_fis_str(text, "t.fis").unwrap_err()
    }

    #[test]
    fn reads_tipper() {
        let f = Fis::from_fis_str(TIPPER, "tipper.fis").unwrap();
        assert_eq!(f.name, "tipper");
        assert_eq!(f.version.as_deref(), Some("2.0"));
        assert_eq!(f.inputs.len(), 2);
        assert_eq!(f.inputs[1].terms[1].mf, Mf::Trapmf([7.0, 9.0, 10.0, 10.0]));
        assert_eq!(
            f.rules[1],
            Rule { antecedents: vec![2, 0], consequents: vec![2], weight: 1.0, connective: Connective::And }
        );
        assert_eq!(f.rules[0].connective, Connective::Or);
    }

    #[test]
    fn accepts_octave_style_variations() {
        let t = TIPPER
            .replace("Name='tipper'", "  Name = 'tipper'\n# hash comment\nExtraKey=42")
            .replace("MF1='poor':'gaussmf',[1.5 0]", "MF1 = 'poor'  : 'gaussmf', [1.5, 0]")
            .replace("1 1, 1 (1) : 2", "1 1 , 1 ( 1 ) : 2")
            .replace("2 0, 2 (1) : 1", "-2 0, -2 (0.5) : 1");
        let f = Fis::from_fis_str(&t, "x.fis").unwrap();
        assert_eq!(f.extra, vec![("ExtraKey".to_string(), "42".to_string())]);
        assert_eq!(f.inputs[0].terms[0].mf, Mf::Gaussmf([1.5, 0.0]));
        assert_eq!(f.rules[1].antecedents, vec![-2, 0]);
        assert_eq!(f.rules[1].consequents, vec![-2]);
        assert_eq!(f.rules[1].weight, 0.5);
        // and the extra key survives a round trip
        let back = Fis::from_fis_str(&f.to_fis_string().unwrap(), "y.fis").unwrap();
        assert_eq!(back, f);
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let mut f = Fis::from_fis_str(TIPPER, "tipper.fis").unwrap();
        f.outputs[0].terms[0].mf = Mf::Trimf([0.1 + 0.2, 1.0 / 3.0, 7.123456789012345]);
        f.inputs[0].terms[0].mf = Mf::Gaussmf([1e-300, -0.0]);
        f.inputs[0].range = [-1.5e-7, 1e17];
        f.inputs[1].terms[0].mf = Mf::Trapmf([f64::NEG_INFINITY, f64::NEG_INFINITY, 1.0, 3.0]);
        f.rules[2].weight = 0.1;
        let text = f.to_fis_string().unwrap();
        let g = Fis::from_fis_str(&text, "rt.fis").unwrap();
        assert_eq!(f, g);
        for (a, b) in f.outputs[0].terms[0].mf.params().iter().zip(g.outputs[0].terms[0].mf.params()) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(g.inputs[0].terms[0].mf.params()[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!(text, g.to_fis_string().unwrap());
    }

    #[test]
    fn errors_name_file_line_and_expectation() {
        let e = err_of(&TIPPER.replace("Range=[0 30]", "Range=[0 30"));
        assert_eq!(e.line, Some(32));
        let msg = e.to_string();
        assert!(msg.starts_with("t.fis:32: expected a bracketed vector"), "{msg}");

        let e = err_of(&TIPPER.replace("MF2='average':'trimf',[10 15 20]", "MF2='average':'trimf',[10 x 20]"));
        assert_eq!(e.line, Some(35));
        assert!(e.to_string().contains("expected a number (MF parameters), found 'x'"), "{e}");

        let e = err_of(&TIPPER.replace("3 2, 3 (1) : 2", "3 2, 3 (1) 2"));
        assert_eq!(e.line, Some(41));
        assert!(e.to_string().contains("':' and a connective"), "{e}");

        let e = err_of(&TIPPER.replace("3 2, 3 (1) : 2", "3 2 1, 3 (1) : 2"));
        assert!(e.to_string().starts_with("t.fis:41: expected 2 antecedent indices"), "{e}");

        let e = err_of(&TIPPER.replace("3 2, 3 (1) : 2", "3 2, 3 (1) : 3"));
        assert!(e.to_string().contains("connective 1 (AND) or 2 (OR)"), "{e}");

        let e = err_of(&TIPPER.replace("3 2, 3 (1) : 2", "4 2, 3 (1) : 2"));
        assert_eq!(e.line, Some(41));
        assert!(e.to_string().contains("rule index 4 is out of range"), "{e}");

        let e = err_of(&TIPPER.replace("NumRules=3", "NumRules=4"));
        assert_eq!(e.line, Some(8));
        assert!(e.to_string().contains("NumRules=4 but [Rules] has 3"), "{e}");

        let e = err_of(&TIPPER.replace("NumMFs=2", "NumMFs=3"));
        assert_eq!(e.line, Some(26));

        let e = err_of(&TIPPER.replace("MF1='rancid'", "MF1 'rancid'"));
        assert!(matches!(e.kind, FisErrorKind::Syntax { .. }));
        assert_eq!(e.line, Some(27));

        let e = err_of(&TIPPER.replace("MF1='cheap':'trimf',[0 5 10]", "MF1='cheap':'trimf',[5 0 10]"));
        assert!(matches!(e.kind, FisErrorKind::Invalid(_)));
        assert_eq!(e.line, Some(34));

        let e = err_of(&TIPPER.replace("[Input2]", "[Inptu2]"));
        assert_eq!(e.line, Some(23));

        let e = err_of(&TIPPER.replace("Range=[0 30]", "Range=[30 0]"));
        assert!(e.to_string().contains("lo < hi"), "{e}");
    }

    #[test]
    fn refuses_unsupported_features_by_name() {
        let e = err_of(&TIPPER.replace("Type='mamdani'", "Type='sugeno'"));
        assert!(matches!(e.kind, FisErrorKind::Unsupported(_)));
        assert!(e.to_string().contains("sugeno"), "{e}");
        assert_eq!(e.line, Some(4));
        let e = err_of(&TIPPER.replace("AndMethod='min'", "AndMethod='einstein_product'"));
        assert!(e.to_string().contains("AndMethod='einstein_product'"), "{e}");
        let e = err_of(&TIPPER.replace("'trimf',[0 5 10]", "'mycustommf',[0 5 10]"));
        assert!(e.to_string().contains("unsupported membership function type 'mycustommf'"), "{e}");
        let e = err_of(&TIPPER.replace("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'"));
        assert!(e.to_string().contains("wtaver"), "{e}");
        let e = err_of(&TIPPER.replace("1 1, 1 (1) : 2", "1.3 1, 1 (1) : 2"));
        assert!(e.to_string().contains("hedges"), "{e}");
    }

    #[test]
    fn num_formatting_round_trips() {
        for x in [0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 1e-300, -2.5e-7, 1e16, 1.7976931348623157e308, 5e-324, 123456.789] {
            let s = num(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(num(4.0), "4");
        assert_eq!(num(f64::NEG_INFINITY), "-Inf");
        assert_eq!("-Inf".parse::<f64>().unwrap(), f64::NEG_INFINITY);
    }
}
