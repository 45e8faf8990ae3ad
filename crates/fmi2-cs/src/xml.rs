//! `modelDescription.xml` and the HTML variable table, generated from a
//! model's variable table — the only place variables are declared.

use std::fmt::Write as _;

use crate::Model;
use crate::log::CATEGORIES;
use crate::units::UNITS;
use crate::vars::{Causality, VarType, Variability, Variable};

pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Shortest text that reads back as the same `f64`.
pub fn real(x: f64) -> String {
    format!("{x:?}")
}

fn value_text(ty: VarType, x: f64) -> String {
    match ty {
        VarType::Real => real(x),
        VarType::Integer => format!("{}", x as i64),
        VarType::Boolean => (if x != 0.0 { "true" } else { "false" }).to_string(),
        // String values are not numbers; their start is `start_text`.
        VarType::String => String::new(),
    }
}

/// The XML element name of a type.
pub fn type_tag(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

fn causality(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: &Variable) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The model description of `M`, byte-for-byte deterministic.
///
/// Long (about 170 lines) on purpose: one writer walking modelDescription.xml's elements in
/// the order the FMI 2.0 schema fixes them, so the output reads against the standard top to
/// bottom.
pub fn model_description<M: Model>(version: &str) -> String {
    let table = M::VARIABLES;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" version="{}" generationTool="fmi2-cs {}" variableNamingConvention="structured" numberOfEventIndicators="{}" license="MIT OR Apache-2.0">"#,
        escape(M::MODEL_NAME),
        escape(M::GUID),
        escape(M::DESCRIPTION),
        escape(version),
        env!("CARGO_PKG_VERSION"),
        M::MODEL_EXCHANGE.map_or(0, |me| me.event_indicators),
    );
    if M::MODEL_EXCHANGE.is_some() {
        let _ = writeln!(
            w,
            r#"  <ModelExchange modelIdentifier="{}" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
            escape(M::MODEL_IDENTIFIER)
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        escape(M::MODEL_IDENTIFIER)
    );

    let _ = writeln!(w, "  <UnitDefinitions>");
    for unit in UNITS.iter().filter(|u| table.iter().any(|v| v.unit == Some(u.name))) {
        let mut base = String::new();
        for (name, exp) in [("kg", unit.kg), ("m", unit.m), ("s", unit.s), ("rad", unit.rad)] {
            if exp != 0 {
                let _ = write!(base, r#" {name}="{exp}""#);
            }
        }
        if unit.factor != 1.0 {
            let _ = write!(base, r#" factor="{:e}""#, unit.factor);
        }
        let _ = writeln!(w, r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#, escape(unit.name));
    }
    let _ = writeln!(w, "  </UnitDefinitions>");

    let _ = writeln!(w, "  <LogCategories>");
    for (_, name, description) in CATEGORIES {
        let _ = writeln!(
            w,
            r#"    <Category name="{}" description="{}"/>"#,
            name.to_str().unwrap_or_default(),
            escape(description)
        );
    }
    let _ = writeln!(w, "  </LogCategories>");

    let e = M::DEFAULT_EXPERIMENT;
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        real(e.start_time),
        real(e.stop_time),
        real(e.step_size)
    );

    let _ = writeln!(w, "  <ModelVariables>");
    // Index (1-based, = value reference + 1) of element 0 of each row.
    let mut first_index = Vec::with_capacity(table.len());
    let mut next = 1usize;
    for v in table {
        first_index.push(next);
        next += v.len;
    }
    let row_named = |name: &str| table.iter().position(|w| w.name == name);
    // The indices a row's `depends_on` names, ascending.
    let dependencies = |v: &Variable| {
        let mut deps: Vec<usize> = v
            .depends_on
            .iter()
            .filter_map(|d| row_named(d))
            .flat_map(|g| first_index[g]..first_index[g] + table[g].len)
            .collect();
        deps.sort_unstable();
        deps.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
    };
    let mut vr = 0usize;
    let mut outputs = Vec::new();
    let mut derivatives = Vec::new();
    let mut initial_unknowns = Vec::new();
    for v in table {
        for k in 0..v.len {
            let index = vr + 1;
            if v.causality == Causality::Output {
                outputs.push((index, dependencies(v)));
            }
            if v.derivative_of.is_some() {
                derivatives.push((index, dependencies(v)));
            }
            // Outputs, states and derivatives are calculated at initialization.
            if matches!(v.causality, Causality::Output | Causality::Local) {
                initial_unknowns.push(index);
            }
            let _ = writeln!(w, "    <!-- index {index} -->");
            let _ = writeln!(
                w,
                r#"    <ScalarVariable name="{}" valueReference="{vr}" description="{}" causality="{}" variability="{}">"#,
                escape(&v.element_name(k)),
                escape(v.description),
                causality(v),
                variability(v),
            );
            let tag = type_tag(v.ty);
            let mut attrs = String::new();
            if v.ty == VarType::String {
                let _ = write!(attrs, r#" start="{}""#, escape(v.start_text));
            }
            if let Some(unit) = v.unit {
                let _ = write!(attrs, r#" unit="{}""#, escape(unit));
            }
            if v.ty != VarType::Boolean {
                if let Some(m) = v.min {
                    let _ = write!(attrs, r#" min="{}""#, value_text(v.ty, m));
                }
                if let Some(m) = v.max {
                    let _ = write!(attrs, r#" max="{}""#, value_text(v.ty, m));
                }
            }
            if let Some(s) = v.start_of(k) {
                let _ = write!(attrs, r#" start="{}""#, value_text(v.ty, s));
            }
            if let Some(of) = v.derivative_of.and_then(row_named) {
                let _ = write!(attrs, r#" derivative="{}""#, first_index[of] + k);
            }
            if let Some(n) = v.nominal {
                let _ = write!(attrs, r#" nominal="{}""#, real(n));
            }
            let _ = writeln!(w, "      <{tag}{attrs}/>");
            let _ = writeln!(w, "    </ScalarVariable>");
            vr += 1;
        }
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // Co-Simulation: outputs are written only by fmi2DoStep and
    // fmi2ExitInitializationMode, never recomputed when an input is set: no
    // direct feed-through, hence empty dependency lists. A model offering
    // Model Exchange names, per output row, the states and inputs its value
    // is computed from (`depends_on`), and per derivative row those of the
    // derivative. Initial unknowns: every output, state and derivative
    // (calculated during initialization from parameters and inputs).
    let _ = writeln!(w, "  <ModelStructure>");
    let _ = writeln!(w, "    <Outputs>");
    for (i, deps) in &outputs {
        let _ = writeln!(w, r#"      <Unknown index="{i}" dependencies="{deps}"/>"#);
    }
    let _ = writeln!(w, "    </Outputs>");
    if !derivatives.is_empty() {
        let _ = writeln!(w, "    <Derivatives>");
        for (i, deps) in &derivatives {
            let _ = writeln!(w, r#"      <Unknown index="{i}" dependencies="{deps}"/>"#);
        }
        let _ = writeln!(w, "    </Derivatives>");
    }
    let _ = writeln!(w, "    <InitialUnknowns>");
    for i in &initial_unknowns {
        let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// An HTML table of every variable row (arrays collapsed to one row).
pub fn variables_html<M: Model>() -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<table>\n<tr><th>name</th><th>value references</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>"
    );
    let mut vr = 0usize;
    for v in M::VARIABLES {
        let name = if v.len == 1 { v.name.to_string() } else { format!("{}[1..{}]", v.name, v.len) };
        let vrs = if v.len == 1 { format!("{vr}") } else { format!("{}..{}", vr, vr + v.len - 1) };
        let start = match v.start.len() {
            0 if v.ty == VarType::String => format!("{:?}", v.start_text),
            0 => String::new(),
            _ => v.start.iter().map(|&s| value_text(v.ty, s)).collect::<Vec<_>>().join(", "),
        };
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (min, max) => format!(
                "[{}, {}]{}",
                min.map(|m| value_text(v.ty, m)).unwrap_or("-inf".into()),
                max.map(|m| value_text(v.ty, m)).unwrap_or("inf".into()),
                if v.out_of_range == crate::OutOfRange::Clamp { " clamped" } else { " else error" }
            ),
        };
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{} ({})</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&name),
            vrs,
            causality(v),
            variability(v),
            v.ty,
            escape(v.unit.unwrap_or("1")),
            escape(&start),
            escape(&range),
            escape(v.description)
        );
        vr += v.len;
    }
    let _ = writeln!(h, "</table>");
    h
}

/// The GUID a variable table calls for: a hash of everything in the table
/// that a master relies on (names, value references, types, causality,
/// variability, units, start values, ranges) and the model identifier.
/// Each model's `GUID` constant must equal it — a test in each model crate
/// checks this, so a change to the variables cannot ship with a stale GUID.
pub fn guid_for(model_identifier: &str, table: &[Variable]) -> String {
    let mut text = String::from(model_identifier);
    for v in table {
        let _ = write!(
            text,
            "|{}:{}:{:?}:{:?}:{:?}:{:?}:{:?}:{:?}:{:?}:{:?}",
            v.name, v.len, v.ty, v.causality, v.variability, v.unit, v.start, v.min, v.max, v.out_of_range
        );
        // Only String rows add their start text, so the GUIDs of tables
        // without String variables stay what they were; likewise the Model
        // Exchange attributes only where they are set.
        if v.ty == VarType::String {
            let _ = write!(text, ":{:?}", v.start_text);
        }
        if v.derivative_of.is_some() || v.nominal.is_some() || !v.depends_on.is_empty() {
            let _ = write!(text, ":{:?}:{:?}:{:?}", v.derivative_of, v.nominal, v.depends_on);
        }
    }
    let a = crate::codec::fnv1a64(text.as_bytes());
    let b = crate::codec::fnv1a64(format!("{text}#").as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// For each model crate's tests: the table is well-formed, the GUID is the
/// one the table calls for, and `modelDescription/<id>.xml` (committed) is
/// what the table generates.
pub fn check_metadata<M: Model>(model_description_dir: &std::path::Path, version: &str) -> Result<(), String> {
    crate::vars::check_table(M::VARIABLES)?;
    let guid = guid_for(M::MODEL_IDENTIFIER, M::VARIABLES);
    if M::GUID != guid {
        return Err(format!("the variables of {} changed: set its GUID to {guid}", M::MODEL_IDENTIFIER));
    }
    let path = model_description_dir.join(format!("{}.xml", M::MODEL_IDENTIFIER));
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != model_description::<M>(version) {
        return Err(format!(
            "{} is stale: run `cargo run --release -p packaging -- --write-model-descriptions`",
            path.display()
        ));
    }
    Ok(())
}
