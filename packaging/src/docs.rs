//! `documentation/index.html` and `resources/variables.json` of each FMU.

use fmi2_cs::Model;
use fmi2_cs::xml::escape;

/// Hand-written prose per FMU (what it is, frames, signs, an example).
fn prose(identifier: &str) -> &'static str {
    match identifier {
        "QuadrotorPlant" => include_str!("../doc/QuadrotorPlant.html"),
        "QuadPID" => include_str!("../doc/QuadPID.html"),
        _ => "",
    }
}

pub fn index_html<M: Model>() -> String {
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{id}</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 90%; }}
td, th {{ border: 1px solid #ccc; padding: 0.2em 0.5em; vertical-align: top; }}
code, pre {{ background: #f4f4f4; }}
</style>
</head>
<body>
<h1>{id}</h1>
<p>{description}</p>
<p>FMI 2.0 Co-Simulation; GUID <code>{guid}</code>.</p>
{prose}
<h2>Variables</h2>
<p>Generated from the model's variable table (the same table that generates <code>modelDescription.xml</code>).
Arrays use FMI structured naming, 1-based: <code>name[1]</code> … <code>name[n]</code>, with consecutive value references.</p>
{table}
</body>
</html>
"#,
        id = escape(M::MODEL_IDENTIFIER),
        description = escape(M::DESCRIPTION),
        guid = escape(M::GUID),
        prose = prose(M::MODEL_IDENTIFIER),
        table = fmi2_cs::xml::variables_html::<M>(),
    )
}

/// The variable table as JSON, for tools that do not want to parse XML.
pub fn variables_json<M: Model>() -> serde_json::Value {
    let mut vr = 0usize;
    let variables: Vec<serde_json::Value> = M::VARIABLES
        .iter()
        .map(|v| {
            let first = vr;
            vr += v.len;
            serde_json::json!({
                "name": v.name,
                "length": v.len,
                "first_value_reference": first,
                "type": format!("{:?}", v.ty),
                "causality": format!("{:?}", v.causality).to_lowercase(),
                "variability": format!("{:?}", v.variability).to_lowercase(),
                "unit": v.unit,
                "start": if v.ty == fmi2_cs::VarType::String { serde_json::json!(v.start_text) } else { serde_json::json!(v.start) },
                "min": v.min,
                "max": v.max,
                "description": v.description,
            })
        })
        .collect();
    serde_json::json!({
        "modelIdentifier": M::MODEL_IDENTIFIER,
        "guid": M::GUID,
        "variables": variables,
    })
}
