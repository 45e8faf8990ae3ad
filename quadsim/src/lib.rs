//! `quadsim`: the native co-simulation runner.
//!
//! A scenario file ([`scenario`]), the packaged plant and controller FMUs loaded by quadsim's
//! own FMI 2.0 importer ([`fmu`]: a pure-Rust unzip and XML reader, `dlopen` through
//! `libloading`; the C calls themselves in [`ffi`], the crate's only unsafe code), the Python
//! master's call sequence at a fixed step ([`closed_loop`]), and the metrics of
//! `studies/scenario.py` ([`metrics`]). The command-line front end is `src/main.rs`:
//! `quadsim run` for one scenario, `quadsim batch` for a campaign's cases (one JSON object per
//! line in, one per line out, on as many threads as asked).
//!
//! Nothing here compiles C or needs libclang: `cargo build -p quadsim` works with Rust alone
//! (`tests/no_c_toolchain.rs` checks the dependency tree).

#![deny(unsafe_code)]

pub mod closed_loop;
pub mod feasible;
pub mod ffi;
pub mod fmu;
pub mod mapping;
pub mod metrics;
pub mod scenario;

pub use closed_loop::{Options, Record, run};
pub use fmu::{Fmu, FmuError};
pub use mapping::Mapping;
pub use metrics::{Metrics, Outcome};
pub use scenario::{Scenario, ScenarioError};

use std::io::Write;
use std::path::{Path, PathBuf};

/// Folder holding the packaged FMUs: `$QUAD_FMU_DIR` if set, else `dist` (relative to the
/// working directory, the repository root in the documented commands).
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("QUAD_FMU_DIR") {
        Some(d) if !d.is_empty() => PathBuf::from(d),
        _ => PathBuf::from("dist"),
    }
}

/// An FMU argument: a path to an existing file, else a file name in [`fmu_dir`].
pub fn resolve_fmu(arg: &str) -> PathBuf {
    let p = Path::new(arg);
    if p.is_file() {
        return p.to_path_buf();
    }
    let name = p.file_name().map(PathBuf::from).unwrap_or_else(|| p.to_path_buf());
    fmu_dir().join(name)
}

/// One entry of `dist/fmus.json`, the FMU registry packaging writes.
#[derive(Clone, Debug, serde::Deserialize)]
pub struct RegistryEntry {
    pub identifier: String,
    /// The `.fmu` file name in the same folder.
    pub file: String,
    /// `"plant"` or `"controller"`.
    pub kind: String,
}

/// The FMUs packaging wrote into `dir` (`dir/fmus.json`), in registry order.
pub fn registry(dir: &Path) -> Result<Vec<RegistryEntry>, String> {
    #[derive(serde::Deserialize)]
    struct File {
        fmus: Vec<RegistryEntry>,
    }
    let path = dir.join("fmus.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("{}: {e} (run `cargo run --release -p packaging` first)", path.display()))?;
    let f: File = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(f.fmus)
}

/// Writes the record as CSV: `time` then every recorded signal, shortest round-trip decimals.
pub fn write_csv(path: &Path, r: &Record) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    write!(w, "time")?;
    for n in &r.names {
        write!(w, ",{n}")?;
    }
    writeln!(w)?;
    for k in 0..r.time.len() {
        write!(w, "{:?}", r.time[k])?;
        for c in r.columns() {
            write!(w, ",{:?}", c[k])?;
        }
        writeln!(w)?;
    }
    w.flush()
}
