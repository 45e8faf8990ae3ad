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

/// Writes the record as CSV: `time` then every recorded signal, shortest round-trip decimals
/// (the bytes of `{:?}`, see [`push_f64`]). A row is built in one buffer and written at once (the
/// formatting machinery of `write!` per value cost more than the run itself: 30 000 rows of 27
/// values took 80 ms of a 105 ms `quadsim run`), and a value equal to the one above it in its
/// column (a held command, the reference, a flag) reuses that one's text.
pub fn write_csv(path: &Path, r: &Record) -> std::io::Result<()> {
    /// The last value of a column and its text (`{:?}` of an f64 is at most 24 bytes).
    #[derive(Clone, Copy)]
    struct Last {
        bits: u64,
        len: usize,
        text: [u8; 32],
    }
    let mut w = std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(path)?);
    write!(w, "time")?;
    for n in &r.names {
        write!(w, ",{n}")?;
    }
    writeln!(w)?;
    let columns: Vec<&[f64]> = r.columns().collect();
    // len 0: nothing written yet (every value writes at least one byte)
    let mut last = vec![Last { bits: 0, len: 0, text: [0; 32] }; columns.len()];
    let mut row = Vec::with_capacity(32 * (columns.len() + 1));
    let mut digits = zmij::Buffer::new();
    for k in 0..r.time.len() {
        row.clear();
        push_f64(&mut row, &mut digits, r.time[k]);
        for (c, l) in columns.iter().zip(last.iter_mut()) {
            row.push(b',');
            let x = c[k];
            if l.len == 0 || l.bits != x.to_bits() {
                let at = row.len();
                push_f64(&mut row, &mut digits, x);
                let text = &row[at..];
                l.bits = x.to_bits();
                l.len = text.len();
                l.text[..text.len()].copy_from_slice(text);
            } else {
                row.extend_from_slice(&l.text[..l.len]);
            }
        }
        row.push(b'\n');
        w.write_all(&row)?;
    }
    w.flush()
}

/// Appends `x` as `format!("{x:?}")` does: the shortest decimal that reads back to the same bits,
/// positional for 0 and 1e-4 <= |x| < 1e16, else in exponent form, by `zmij` (Schubfach, in
/// ryu's layout). The two choose the same digits (shortest, then closest) except on an exact tie
/// between two closest candidates, which `zmij` breaks to even and the standard library upwards;
/// [`tie_free`] tells the values where none can happen (every recorded value but a few short
/// binary fractions). The layouts agree but for 1e-5 <= |x| < 1e-4, which `zmij` writes
/// positionally (`0.0000123`) and the standard library as `1.23e-5`: rewritten here. The rest (a
/// possible tie, subnormals, NaN, inf) goes through `{:?}`.
fn push_f64(out: &mut Vec<u8>, digits: &mut zmij::Buffer, x: f64) {
    let a = x.abs();
    if a == 0.0 || (a.is_finite() && a >= f64::MIN_POSITIVE && tie_free(x)) {
        let text = digits.format_finite(x).as_bytes();
        if (1e-5..1e-4).contains(&a) {
            // `[-]0.0000d[ddd]` -> `[-]d[.ddd]e-5`
            let (sign, rest) = if x < 0.0 { (&b"-"[..], &text[7..]) } else { (&b""[..], &text[6..]) };
            out.extend_from_slice(sign);
            out.push(rest[0]);
            if rest.len() > 1 {
                out.push(b'.');
                out.extend_from_slice(&rest[1..]);
            }
            out.extend_from_slice(b"e-5");
        } else {
            out.extend_from_slice(text);
        }
    } else {
        use std::io::Write as _;
        let _ = write!(out, "{x:?}");
    }
}

/// Whether no two shortest decimals of `x` (normal, non-zero) can be equally close to it. A tie
/// puts `x` exactly halfway between two L-digit decimals, so `x`'s exact decimal has L + 1
/// significant digits, and two such neighbours both read back to `x` only for L >= 16 (their
/// distance, half a unit of the 16th digit, is below half an ulp, 2^-53 |x|, only there): a tie
/// needs an exact expansion of 17 or 18 digits. With `x = m 2^-f` (`m` odd) that expansion is
/// `m 5^f` (shifted): counted exactly when it can be that short (f <= 25 fits in u128), else it
/// has at least `(bits(m) - 1) log10 2 + f log10 5 >= 18` orders. An integer below 2^53 is its
/// own unique shortest decimal; above, left to `{:?}`.
fn tie_free(x: f64) -> bool {
    let bits = x.to_bits();
    let mut m = (bits & ((1 << 52) - 1)) | (1 << 52);
    let mut e = ((bits >> 52) & 0x7ff) as i32 - 1075;
    let tz = m.trailing_zeros();
    m >>= tz;
    e += tz as i32;
    if e >= 0 {
        return x.abs() < 9_007_199_254_740_992.0;
    }
    let f = -e;
    if f > 25 {
        // m 5^f >= 5^26 > 10^18: 19 digits or more
        return true;
    }
    let n = u128::from(m) * 5u128.pow(f as u32);
    let digits = n.ilog10() + 1;
    !(17..=18).contains(&digits)
}

#[cfg(test)]
mod csv_tests {
    use super::push_f64;

    /// The file `write_csv` writes (held values reusing their text) is the text of `{:?}` row by
    /// row.
    #[test]
    fn write_csv_is_the_debug_text_row_by_row() {
        let rows = 10_001_usize;
        let time: Vec<f64> = (0..rows).map(|k| k as f64 * 0.001).collect();
        let held: Vec<f64> = (0..rows).map(|k| ((k / 5) as f64 * 0.37).sin()).collect();
        let tiny: Vec<f64> = (0..rows).map(|k| (k as f64 - 500.0) * 3.3e-7).collect();
        let odd: Vec<f64> = (0..rows).map(|k| [f64::NAN, 0.5, -0.0, 1e300][k % 4]).collect();
        let columns = vec![held, tiny, odd];
        let names = vec!["held".to_string(), "tiny".to_string(), "odd".to_string()];
        let record = crate::Record::from_columns("c".into(), names, time.clone(), &columns);
        let path = std::env::temp_dir().join(format!("quadsim-csv-test-{}.csv", std::process::id()));
        super::write_csv(&path, &record).unwrap();
        let written = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let mut expected = String::from("time,held,tiny,odd\n");
        for k in 0..rows {
            expected += &format!("{:?},{:?},{:?},{:?}\n", time[k], columns[0][k], columns[1][k], columns[2][k]);
        }
        assert!(written == expected, "the CSV differs from the Debug text");
    }

    /// Every layout boundary and a million random bit patterns: the bytes of `{:?}`.
    #[test]
    // the exact ties are written out whole: they are the point
    #[allow(clippy::excessive_precision)]
    fn push_f64_writes_the_bytes_of_debug() {
        let mut special = vec![0.0, -0.0, 1.0, -1.0, 10.0, 0.1, 1e-4, 9.999999999999999e-5, 1e16, 9.999999999999998e15];
        special.extend([1e15, 1e-5, 1e-7, 123456789.0, f64::MIN_POSITIVE, 5e-324, f64::MAX, f64::MIN]);
        special.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.4584884210526316, 4.35564]);
        // exact ties of two 17-digit candidates (zmij: to even; the standard library: upwards)
        special.extend([31244434427182.5625, -1308548795726862.25, 2249764875225732.25, 0.125, 1024.5]);
        special.extend([0.5, -0.25, 1.5e-5, -2e-5, 1e-5, 9.99e-5, 3.0517578125e-5, 1.52587890625e-5]);
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..1_000_000 {
            // splitmix64: every exponent and mantissa alike
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            special.push(f64::from_bits(z ^ (z >> 31)));
            // and values of the magnitudes a flight records
            special.push(((z >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi((z % 24) as i32 - 12));
            // and short binary fractions k / 2^n, where the ties are
            special.push((z >> (z % 40 + 10)) as f64 / (1u64 << (z % 31)) as f64);
        }
        let mut digits = zmij::Buffer::new();
        let mut out = Vec::new();
        for x in special {
            out.clear();
            push_f64(&mut out, &mut digits, x);
            assert_eq!(std::str::from_utf8(&out).unwrap(), format!("{x:?}"), "{:#x}", x.to_bits());
        }
    }
}
