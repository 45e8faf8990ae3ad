//! A packaged FMU, loaded by quadsim's own importer, and its co-simulation instances.
//!
//! Loading unpacks what the runner reads of the `.fmu` (a zip, read by the pure-Rust `zip` crate:
//! `modelDescription.xml`, `binaries/linux64/`, `resources/`), reads `modelDescription.xml`
//! (`roxmltree`: the GUID, the Co-Simulation `modelIdentifier`, every scalar variable's name, value
//! reference, causality, type and start) and `dlopen`s `binaries/linux64/<modelIdentifier>.so`
//! ([`crate::ffi`], the crate's only unsafe code). It unpacks into a persistent cache ([`Unpack`]:
//! one entry per FMU content, filled once, never modified, shared by processes and threads; a hit
//! reads quadsim's summary of the model description instead of the XML) or, without the cache,
//! into a temporary folder removed when the [`Fmu`] is dropped. Value references and types come from the FMU's own model description;
//! nothing is hard-coded. Every FMI call goes through the FMU's exported C ABI, as any importer's
//! would, and a failing call is reported naming the FMU file, the instance, the function and the
//! status it answered.
//!
//! An [`Fmu`] is `Send + Sync`: the batch runner shares one between threads, each thread with its
//! own [`Slave`]s (see [`crate::ffi`] on why separate instances may run concurrently).

#![forbid(unsafe_code)]

use std::collections::HashMap;
use std::ffi::{CString, c_int};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::ffi::{Instance, Library, Status};
use crate::scenario::StartValue;

/// A failure with the FMU, the call and what it answered.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuError(pub String);

impl std::fmt::Display for FmuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FmuError {}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// A scalar variable's `causality` (FMI 2.0; `local` when the attribute is absent).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "parameter" => Self::Parameter,
            "calculatedParameter" => Self::CalculatedParameter,
            "input" => Self::Input,
            "output" => Self::Output,
            "local" => Self::Local,
            "independent" => Self::Independent,
            _ => return None,
        })
    }
}

#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
    /// The start value of a Real, Integer or Boolean, as a number.
    pub start: Option<f64>,
}

/// What quadsim reads of a `modelDescription.xml`.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    pub guid: String,
    /// The Co-Simulation interface's `modelIdentifier` (the binary's file name).
    pub model_identifier: String,
    /// Every scalar variable, in document order.
    pub variables: Vec<Var>,
}

impl ModelDescription {
    /// Parses FMI 2.0 model-description text; the error says what is missing or malformed.
    pub fn parse(text: &str) -> Result<Self, String> {
        let doc = roxmltree::Document::parse(text).map_err(|e| format!("not XML: {e}"))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(format!("root element <{}>, not <fmiModelDescription>", root.tag_name().name()));
        }
        let version = root.attribute("fmiVersion").unwrap_or("");
        if !version.starts_with("2.") {
            return Err(format!("fmiVersion \"{version}\": this runner imports FMI 2.0"));
        }
        let guid = root.attribute("guid").ok_or("no guid attribute")?.to_owned();
        let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
        let model_identifier = child("CoSimulation")
            .ok_or("no CoSimulation interface")?
            .attribute("modelIdentifier")
            .ok_or("<CoSimulation> has no modelIdentifier")?
            .to_owned();
        let mut variables = Vec::new();
        if let Some(list) = child("ModelVariables") {
            for (k, sv) in list.children().filter(|n| n.has_tag_name("ScalarVariable")).enumerate() {
                variables.push(scalar_variable(sv).map_err(|e| format!("ScalarVariable {}: {e}", k + 1))?);
            }
        }
        Ok(Self { guid, model_identifier, variables })
    }

    /// `modelDescription.xml`'s bytes, parsed; errors start with the file's name.
    fn parse_bytes(bytes: &[u8]) -> Result<Self, String> {
        let text = std::str::from_utf8(bytes).map_err(|e| format!("modelDescription.xml: not UTF-8 ({e})"))?;
        Self::parse(text).map_err(|e| format!("modelDescription.xml: {e}"))
    }

    /// What quadsim read, as the text a cache entry keeps beside the XML ([`CACHE_SUMMARY`]):
    /// reading it back is [`ModelDescription::from_summary`], some hundred times cheaper than
    /// parsing the XML again. A line per variable: name, value reference, kind, causality, start
    /// (the f64's bits, exact, or `-`), tab-separated. `None` when a text holds a tab or a line
    /// break (the entry then has no summary, and the XML is parsed on every load).
    fn to_summary(&self) -> Option<String> {
        let plain = |t: &str| !t.contains(['\t', '\n', '\r']);
        if !plain(&self.guid) || !plain(&self.model_identifier) || !self.variables.iter().all(|v| plain(&v.name)) {
            return None;
        }
        let mut out = format!("{SUMMARY_HEADER}\n{}\n{}\n{}\n", self.guid, self.model_identifier, self.variables.len());
        for v in &self.variables {
            let kind = match v.kind {
                Kind::Real => 'R',
                Kind::Integer => 'I',
                Kind::Boolean => 'B',
                Kind::String => 'S',
                Kind::Enumeration => 'E',
            };
            let causality = match v.causality {
                Causality::Parameter => 'p',
                Causality::CalculatedParameter => 'c',
                Causality::Input => 'i',
                Causality::Output => 'o',
                Causality::Local => 'l',
                Causality::Independent => 't',
            };
            let start = v.start.map_or_else(|| "-".to_owned(), |x| format!("{:016x}", x.to_bits()));
            out.push_str(&format!("{}\t{}\t{kind}\t{causality}\t{start}\n", v.name, v.vr));
        }
        Some(out)
    }

    /// The text of [`ModelDescription::to_summary`]; `None` if it is not that.
    fn from_summary(text: &str) -> Option<Self> {
        let mut lines = text.split('\n');
        if lines.next()? != SUMMARY_HEADER {
            return None;
        }
        let guid = lines.next()?.to_owned();
        let model_identifier = lines.next()?.to_owned();
        let n: usize = lines.next()?.parse().ok()?;
        let mut variables = Vec::with_capacity(n.min(1 << 20));
        for _ in 0..n {
            let mut f = lines.next()?.split('\t');
            let name = f.next()?.to_owned();
            let vr = f.next()?.parse().ok()?;
            let kind = match f.next()? {
                "R" => Kind::Real,
                "I" => Kind::Integer,
                "B" => Kind::Boolean,
                "S" => Kind::String,
                "E" => Kind::Enumeration,
                _ => return None,
            };
            let causality = match f.next()? {
                "p" => Causality::Parameter,
                "c" => Causality::CalculatedParameter,
                "i" => Causality::Input,
                "o" => Causality::Output,
                "l" => Causality::Local,
                "t" => Causality::Independent,
                _ => return None,
            };
            let start = match f.next()? {
                "-" => None,
                bits => Some(f64::from_bits(u64::from_str_radix(bits, 16).ok()?)),
            };
            if f.next().is_some() {
                return None;
            }
            variables.push(Var { name, vr, kind, causality, start });
        }
        (lines.next() == Some("") && lines.next().is_none()).then_some(Self { guid, model_identifier, variables })
    }
}

/// The first line of a [`CACHE_SUMMARY`] file.
const SUMMARY_HEADER: &str = "quadsim model description summary 1";

fn scalar_variable(sv: roxmltree::Node) -> Result<Var, String> {
    let name = sv.attribute("name").ok_or("no name")?.to_owned();
    let vr = sv
        .attribute("valueReference")
        .and_then(|v| v.trim().parse::<u32>().ok())
        .ok_or_else(|| format!("`{name}`: no valueReference"))?;
    let causality = match sv.attribute("causality") {
        None => Causality::Local,
        Some(c) => Causality::parse(c).ok_or_else(|| format!("`{name}`: causality \"{c}\""))?,
    };
    let elem = sv.children().find(|n| n.is_element()).ok_or_else(|| format!("`{name}`: no type element"))?;
    let start = elem.attribute("start").map(str::trim);
    let bad_start = |s: &str| format!("`{name}`: start \"{s}\"");
    let (kind, start) = match elem.tag_name().name() {
        "Real" => (Kind::Real, start.map(|s| s.parse::<f64>().map_err(|_| bad_start(s))).transpose()?),
        "Integer" => {
            (Kind::Integer, start.map(|s| s.parse::<i32>().map(f64::from).map_err(|_| bad_start(s))).transpose()?)
        }
        "Boolean" => {
            let b = start
                .map(|s| match s {
                    "true" | "1" => Ok(1.0),
                    "false" | "0" => Ok(0.0),
                    _ => Err(bad_start(s)),
                })
                .transpose()?;
            (Kind::Boolean, b)
        }
        "String" => (Kind::String, None),
        "Enumeration" => (Kind::Enumeration, None),
        other => return Err(format!("`{name}`: type <{other}>")),
    };
    Ok(Var { name, vr, kind, causality, start })
}

/// A fresh folder (`<prefix><pid>-<nanos>-<n>` in `parent`), removed with its contents on drop
/// unless [`TempDir::keep`] took it.
#[derive(Debug)]
struct TempDir(Option<PathBuf>);

impl TempDir {
    fn new_in(parent: &Path, prefix: &str) -> std::io::Result<Self> {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        loop {
            let dir = parent.join(format!("{prefix}{}", unique_suffix(nanos)));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(Self(Some(dir))),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
    }

    fn path(&self) -> &Path {
        self.0.as_deref().expect("a TempDir's path is taken only by keep")
    }

    /// The folder, no longer removed on drop (it was renamed into the cache).
    fn keep(mut self) -> PathBuf {
        self.0.take().expect("kept once")
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if let Some(dir) = &self.0 {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

/// `<pid>-<nanos>-<n>`: unique among this process's folders and, with the pid, among processes.
fn unique_suffix(nanos: u128) -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    format!("{}-{nanos}-{}", std::process::id(), NEXT.fetch_add(1, Ordering::Relaxed))
}

/// The platform folder under `binaries/` this build loads.
const PLATFORM: Option<&str> =
    if cfg!(all(target_os = "linux", target_arch = "x86_64")) { Some("linux64") } else { None };

/// `file:` URI of a directory (absolute path, percent-encoded, with a trailing `/`).
fn file_uri(dir: &Path) -> String {
    let mut uri = String::from("file://");
    for &b in dir.to_string_lossy().as_bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(char::from(b));
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    if !uri.ends_with('/') {
        uri.push('/');
    }
    uri
}

/// The environment variable naming the FMU cache folder (`off`: no cache).
pub const CACHE_DIR_ENV: &str = "QUADSIM_CACHE_DIR";

/// The most entries the FMU cache keeps: after an FMU is added, the least recently used entries
/// beyond this many are removed.
pub const CACHE_ENTRIES: usize = 32;

/// The file that marks a cache entry complete (written last, before the entry is renamed into
/// place); an entry without it is never used.
pub const CACHE_MARKER: &str = ".quadsim-complete";

/// The file of a cache entry with what quadsim read of `modelDescription.xml`
/// ([`ModelDescription::to_summary`]), written before the marker.
pub const CACHE_SUMMARY: &str = ".quadsim-model-description";

/// A hit refreshes the marker's time (the LRU order) when it is older than this.
const TOUCH_AFTER: std::time::Duration = std::time::Duration::from_secs(600);

/// What of an FMU is unpacked, and where the cache keeps it: part of every entry's key, so a
/// change here never reads an entry laid out another way.
const CACHE_LAYOUT: &str = "quadsim fmu cache 3: modelDescription.xml, binaries/<platform>/, resources/";

/// Where [`Fmu::load_with`] unpacks an FMU.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Unpack {
    /// Into the persistent cache in this (absolute) folder, or reused from it: one entry per FMU
    /// content, shared by processes and threads, never modified once complete. If the folder
    /// cannot be written, a temporary folder instead (one line on stderr says so).
    Cache(PathBuf),
    /// Into a fresh temporary folder, removed when the [`Fmu`] is dropped.
    Temp,
}

impl Unpack {
    /// The cache in `dir` (made absolute: the FMUs are given a `file:` URI into it).
    pub fn cache(dir: impl Into<PathBuf>) -> Self {
        let dir = dir.into();
        Self::Cache(std::path::absolute(&dir).unwrap_or(dir))
    }

    /// `$QUADSIM_CACHE_DIR` (`off`: [`Unpack::Temp`]), else `$XDG_CACHE_HOME/quadsim/fmus`, else
    /// `$HOME/.cache/quadsim/fmus`; [`Unpack::Temp`] when none is set.
    pub fn from_env() -> Self {
        let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
        if let Some(dir) = var(CACHE_DIR_ENV) {
            return if dir == "off" { Self::Temp } else { Self::cache(dir) };
        }
        // The XDG base-directory spec ignores a relative XDG_CACHE_HOME.
        if let Some(xdg) = var("XDG_CACHE_HOME").map(PathBuf::from).filter(|p| p.is_absolute()) {
            return Self::cache(xdg.join("quadsim").join("fmus"));
        }
        match var("HOME") {
            Some(home) => Self::cache(PathBuf::from(home).join(".cache").join("quadsim").join("fmus")),
            None => Self::Temp,
        }
    }
}

/// Where a loaded FMU's files came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unpacked {
    /// A complete cache entry, unpacked earlier (or by a concurrent load that won the race).
    CacheHit,
    /// Unpacked by this load into a new cache entry.
    CacheFilled,
    /// A temporary folder of this [`Fmu`]'s own, removed on drop.
    Temp,
}

/// The FNV-1a hash (128 bits) of some byte strings, each preceded by its length.
fn fnv128(parts: &[&[u8]]) -> u128 {
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013B;
    let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    for part in parts {
        for &b in (part.len() as u64).to_le_bytes().iter().chain(part.iter()) {
            h = (h ^ u128::from(b)).wrapping_mul(PRIME);
        }
    }
    h
}

/// The cache key of an FMU's content: a hash of what its zip central directory says of every
/// entry (name, CRC-32, sizes, compression method, offset), read with the `zip` crate that
/// unpacks it, the archive's size, the platform and [`CACHE_LAYOUT`]. `None` for a file the
/// `zip` crate does not read: the temporary unpacking then reports why.
fn content_key(file: &std::fs::File, len: u64, platform: &str) -> Option<u128> {
    let mut archive = zip::ZipArchive::new(file).ok()?;
    let mut entries = Vec::new();
    for i in 0..archive.len() {
        let e = archive.by_index_raw(i).ok()?;
        let mut row = e.name_raw().to_vec();
        for x in [u64::from(e.crc32()), e.compressed_size(), e.size(), e.header_start()] {
            row.extend_from_slice(&x.to_le_bytes());
        }
        row.extend_from_slice(format!("{:?}", e.compression()).as_bytes());
        entries.push(row);
    }
    let mut parts: Vec<&[u8]> = vec![CACHE_LAYOUT.as_bytes(), platform.as_bytes()];
    let len = len.to_le_bytes();
    parts.push(&len);
    parts.extend(entries.iter().map(Vec::as_slice));
    Some(fnv128(&parts))
}

/// Unpacks what the runner reads of the FMU into `dir` (`modelDescription.xml`,
/// `binaries/<platform>/`, `resources/`, the last created if absent; not `documentation/`,
/// `sources/` nor other platforms' binaries) and answers `modelDescription.xml`'s bytes. Every
/// entry's CRC-32 is checked as it is read. `sync`: the files reach the disk before this returns.
fn unpack(file: &std::fs::File, dir: &Path, platform: &str, sync: bool) -> Result<Vec<u8>, String> {
    use std::io::{Read, Write};
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("not an FMU (zip archive): {e}"))?;
    let binaries = format!("binaries/{platform}/");
    let mut description = None;
    let mut buffer = vec![0; 1 << 17];
    for i in 0..archive.len() {
        let wanted = match archive.name_for_index(i) {
            Some(Ok(name)) => {
                !name.ends_with('/')
                    && (name == "modelDescription.xml" || name.starts_with(&binaries) || name.starts_with("resources/"))
            }
            _ => false,
        };
        if !wanted {
            continue;
        }
        let mut entry = archive.by_index(i).map_err(|e| format!("cannot unpack: {e}"))?;
        let name = entry.name().map(|n| n.into_owned()).unwrap_or_default();
        let relative = entry.enclosed_name().ok_or_else(|| format!("cannot unpack: unsafe entry name {name:?}"))?;
        let bad = |e: std::io::Error| format!("cannot unpack {name}: {e}");
        let target = dir.join(&relative);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(bad)?;
        }
        let mut out = std::fs::File::create(&target).map_err(bad)?;
        if name == "modelDescription.xml" {
            let mut bytes = Vec::with_capacity(usize::try_from(entry.size()).unwrap_or(0).min(1 << 24));
            entry.read_to_end(&mut bytes).map_err(bad)?;
            out.write_all(&bytes).map_err(bad)?;
            description = Some(bytes);
        } else {
            // Through one buffer, zeroed once (read_to_end, or io::copy's BufWriter, zero as much
            // as the binary's size: a million instructions per FMU).
            loop {
                let n = entry.read(&mut buffer).map_err(bad)?;
                if n == 0 {
                    break;
                }
                out.write_all(&buffer[..n]).map_err(bad)?;
            }
        }
        if sync {
            out.sync_all().map_err(bad)?;
        }
    }
    std::fs::create_dir_all(dir.join("resources")).map_err(|e| format!("cannot unpack: resources/: {e}"))?;
    description.ok_or_else(|| "modelDescription.xml: not in the FMU".to_owned())
}

/// Says once per process that the cache could not be used.
fn warn_cache_unusable(root: &Path, e: &std::io::Error) {
    use std::sync::atomic::{AtomicBool, Ordering};
    static WARNED: AtomicBool = AtomicBool::new(false);
    if !WARNED.swap(true, Ordering::Relaxed) {
        eprintln!(
            "quadsim: FMU cache {}: {e}; unpacking to a temporary folder instead (set {CACHE_DIR_ENV} to a writable \
             folder, or to off)",
            root.display()
        );
    }
}

/// A cache entry's folder, the name of a key.
fn entry_name(key: u128) -> String {
    format!("{key:032x}")
}

fn is_entry_name(name: &str) -> bool {
    name.len() == 32 && name.bytes().all(|b| b.is_ascii_hexdigit())
}

/// Removes a cache folder: first renamed aside (atomic: a concurrent load sees the whole entry
/// or none), then deleted.
fn discard(root: &Path, dir: &Path) {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    let trash = root.join(format!(".trash-{}", unique_suffix(nanos)));
    if std::fs::rename(dir, &trash).is_ok() {
        let _ = std::fs::remove_dir_all(&trash);
    }
}

/// After an entry was added: removes the least recently used complete entries beyond
/// [`CACHE_ENTRIES`] (never `keep`), and what killed processes left an hour or more ago
/// (unfinished `.tmp-*` folders, `.trash-*` ones, entries without the marker).
fn prune(root: &Path, keep: &str) {
    let Ok(list) = std::fs::read_dir(root) else { return };
    let now = std::time::SystemTime::now();
    let stale = |t: std::io::Result<std::time::SystemTime>| {
        t.ok().and_then(|t| now.duration_since(t).ok()).is_some_and(|age| age.as_secs() >= 3600)
    };
    let mut complete = Vec::new();
    for item in list.flatten() {
        let name = item.file_name();
        let Some(name) = name.to_str() else { continue };
        let path = item.path();
        if name.starts_with(".tmp-") || name.starts_with(".trash-") {
            if stale(item.metadata().and_then(|m| m.modified())) {
                let _ = std::fs::remove_dir_all(&path);
            }
        } else if is_entry_name(name) && name != keep {
            match std::fs::metadata(path.join(CACHE_MARKER)).and_then(|m| m.modified()) {
                Ok(used) => complete.push((used, path)),
                Err(_) if stale(item.metadata().and_then(|m| m.modified())) => discard(root, &path),
                Err(_) => {}
            }
        }
    }
    // `keep` is one of the CACHE_ENTRIES kept.
    if complete.len() >= CACHE_ENTRIES {
        complete.sort();
        for (_, path) in &complete[..=complete.len() - CACHE_ENTRIES] {
            discard(root, path);
        }
    }
}

/// An unpacked FMU's folder and `modelDescription.xml`.
struct Unpacking {
    dir: PathBuf,
    unpacked: Unpacked,
    /// The folder to remove on drop ([`Unpacked::Temp`]).
    temp: Option<TempDir>,
    md: ModelDescription,
}

/// Into a fresh temporary folder.
fn unpack_temp(file: &std::fs::File, platform: &str) -> Result<Unpacking, String> {
    let parent = std::env::temp_dir();
    let parent = std::path::absolute(&parent).unwrap_or(parent);
    let temp = TempDir::new_in(&parent, "quadsim-").map_err(|e| format!("cannot create a temporary folder: {e}"))?;
    let md = ModelDescription::parse_bytes(&unpack(file, temp.path(), platform, false)?)?;
    Ok(Unpacking { dir: temp.path().to_path_buf(), unpacked: Unpacked::Temp, temp: Some(temp), md })
}

/// From the cache in `root`, unpacking into it on a miss.
fn unpack_cached(file: &std::fs::File, len: u64, root: &Path, platform: &str) -> Result<Unpacking, String> {
    let Some(key) = content_key(file, len, platform) else { return unpack_temp(file, platform) };
    let name = entry_name(key);
    let entry = root.join(&name);
    let marker = entry.join(CACHE_MARKER);
    if let Ok(meta) = std::fs::metadata(&marker) {
        // A hit. The LRU time, refreshed now and then (not on every load: that is a write).
        let old = meta.modified().ok().and_then(|t| t.elapsed().ok()).is_none_or(|age| age > TOUCH_AFTER);
        if old {
            let _ = std::fs::File::options()
                .write(true)
                .open(&marker)
                .and_then(|f| f.set_modified(std::time::SystemTime::now()));
        }
        // The summary, else (an FMU whose names hold a tab or line break) the XML.
        let md = match std::fs::read_to_string(entry.join(CACHE_SUMMARY))
            .ok()
            .and_then(|t| ModelDescription::from_summary(&t))
        {
            Some(md) => Some(md),
            None => match std::fs::read(entry.join("modelDescription.xml")) {
                Ok(bytes) => Some(ModelDescription::parse_bytes(&bytes)?),
                // Pruned by another process since the marker was seen: unpacked again below.
                Err(_) if !marker.exists() => None,
                Err(e) => {
                    return Err(format!(
                        "{}: {e} (a damaged FMU cache entry: remove its folder, or set {CACHE_DIR_ENV}=off)",
                        entry.join("modelDescription.xml").display()
                    ));
                }
            },
        };
        if let Some(md) = md {
            return Ok(Unpacking { dir: entry, unpacked: Unpacked::CacheHit, temp: None, md });
        }
    }
    // A miss: unpacked into a folder of the cache's own, then renamed into place whole.
    let temp = match std::fs::create_dir_all(root).and_then(|()| TempDir::new_in(root, ".tmp-")) {
        Ok(t) => t,
        Err(e) => {
            warn_cache_unusable(root, &e);
            return unpack_temp(file, platform);
        }
    };
    // A broken FMU never enters the cache: the folder is removed with the error.
    let md = ModelDescription::parse_bytes(&unpack(file, temp.path(), platform, true)?)?;
    let write = |name: &str, text: &str| {
        std::fs::File::create(temp.path().join(name))
            .and_then(|mut f| std::io::Write::write_all(&mut f, text.as_bytes()).and_then(|()| f.sync_all()))
    };
    let summary = md.to_summary().map_or(Ok(()), |t| write(CACHE_SUMMARY, &t));
    let mark = summary.and_then(|()| write(CACHE_MARKER, CACHE_LAYOUT));
    if let Err(e) = mark {
        warn_cache_unusable(root, &e);
        let dir = temp.path().to_path_buf();
        return Ok(Unpacking { dir, unpacked: Unpacked::Temp, temp: Some(temp), md });
    }
    for _ in 0..3 {
        if std::fs::rename(temp.path(), &entry).is_ok() {
            temp.keep();
            prune(root, &name);
            return Ok(Unpacking { dir: entry, unpacked: Unpacked::CacheFilled, temp: None, md });
        }
        if marker.is_file() {
            // Another load won the race: its entry is this one's content. Ours is removed.
            return Ok(Unpacking { dir: entry, unpacked: Unpacked::CacheHit, temp: None, md });
        }
        // An incomplete entry (a killed process's, from before entries were renamed whole):
        // moved aside, then this one renamed in.
        discard(root, &entry);
    }
    // Still not in place: this load keeps its own copy (removed on drop).
    let dir = temp.path().to_path_buf();
    Ok(Unpacking { dir, unpacked: Unpacked::Temp, temp: Some(temp), md })
}

/// One unpacked and loaded FMU: its variables in the order of the model description.
pub struct Fmu {
    pub path: PathBuf,
    pub model_identifier: String,
    pub guid: String,
    pub variables: Vec<Var>,
    by_name: HashMap<String, usize>,
    library: Arc<Library>,
    guid_c: CString,
    /// `file:` URI of the unpacked `resources/` folder, given to `fmi2Instantiate`.
    resources: CString,
    /// The unpacked FMU's folder (a cache entry or a temporary folder).
    dir: PathBuf,
    unpacked: Unpacked,
    // Last: a temporary folder goes after the library handle above.
    _temp: Option<TempDir>,
}

impl Fmu {
    /// Unpacks (or finds in the cache of [`Unpack::from_env`]), parses and loads an `.fmu` file.
    pub fn load(path: &Path) -> Result<Self, FmuError> {
        Self::load_with(path, &Unpack::from_env())
    }

    /// Loads an `.fmu` file, unpacked as `how` says.
    pub fn load_with(path: &Path, how: &Unpack) -> Result<Self, FmuError> {
        let fail = |what: String| FmuError(format!("{}: {what}", path.display()));
        let file = match std::fs::File::open(path) {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(fail("no such FMU file".into())),
            Err(e) => return Err(fail(format!("cannot open: {e}"))),
        };
        let meta = file.metadata().map_err(|e| fail(format!("cannot open: {e}")))?;
        if !meta.is_file() {
            return Err(fail("no such FMU file".into()));
        }
        let platform =
            PLATFORM.ok_or_else(|| fail("this build of quadsim loads binaries/linux64 (x86-64 Linux) only".into()))?;
        let u = match how {
            // Absolute, as Unpack::cache makes it (the resources' file: URI points into it).
            Unpack::Cache(root) => {
                let root = std::path::absolute(root).unwrap_or_else(|_| root.clone());
                unpack_cached(&file, meta.len(), &root, platform)
            }
            Unpack::Temp => unpack_temp(&file, platform),
        }
        .map_err(fail)?;
        drop(file);
        let md = u.md;
        let so = format!("binaries/{platform}/{}.so", md.model_identifier);
        let binary = u.dir.join(&so);
        let library = Library::load(&binary).map_err(|e| {
            let what = if binary.is_file() { format!("{so}: {e}") } else { format!("no {so} in the FMU") };
            match u.unpacked {
                Unpacked::CacheHit => {
                    fail(format!("{what} (its cache entry {}: remove it, or set {CACHE_DIR_ENV}=off)", u.dir.display()))
                }
                _ => fail(what),
            }
        })?;
        let resources = CString::new(file_uri(&u.dir.join("resources")))
            .map_err(|_| fail("NUL in the unpacked folder's path".into()))?;
        let guid_c = CString::new(md.guid.clone()).map_err(|_| fail("NUL in the guid".into()))?;
        let by_name = md.variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        Ok(Self {
            path: path.to_path_buf(),
            model_identifier: md.model_identifier,
            guid: md.guid,
            variables: md.variables,
            by_name,
            library,
            guid_c,
            resources,
            dir: u.dir,
            unpacked: u.unpacked,
            _temp: u.temp,
        })
    }

    /// The unpacked FMU's folder: a cache entry (never to be written) or a temporary folder.
    pub fn unpacked_dir(&self) -> &Path {
        &self.dir
    }

    /// Where this load found the FMU's files.
    pub fn unpacked(&self) -> Unpacked {
        self.unpacked
    }

    pub fn var(&self, name: &str) -> Result<&Var, FmuError> {
        self.by_name
            .get(name)
            .map(|&i| &self.variables[i])
            .ok_or_else(|| FmuError(format!("{}: no variable named `{name}`", self.path.display())))
    }

    /// Is `name` a variable of this causality?
    pub fn has(&self, name: &str, causality: Causality) -> bool {
        self.by_name.get(name).is_some_and(|&i| self.variables[i].causality == causality)
    }

    /// Names with this causality, in model-description order.
    pub fn names(&self, causality: Causality) -> Vec<String> {
        self.variables.iter().filter(|v| v.causality == causality).map(|v| v.name.clone()).collect()
    }

    /// The elements `base[1]..base[n]` ordered by index, or `[base]` for a scalar (as the
    /// Python master's `Model.array`); empty when the FMU has neither.
    pub fn array(&self, base: &str) -> Vec<String> {
        let mut found: Vec<(usize, String)> = self
            .variables
            .iter()
            .filter_map(|v| {
                let rest = v.name.strip_prefix(base)?.strip_prefix('[')?.strip_suffix(']')?;
                rest.parse::<usize>().ok().map(|i| (i, v.name.clone()))
            })
            .collect();
        if found.is_empty() {
            return if self.by_name.contains_key(base) { vec![base.to_owned()] } else { Vec::new() };
        }
        found.sort();
        found.into_iter().map(|(_, n)| n).collect()
    }

    /// A start value as a number (`None` for String variables and those without a start).
    pub fn start(&self, name: &str) -> Result<Option<f64>, FmuError> {
        Ok(self.var(name)?.start)
    }

    /// `fmi2Instantiate` (Co-Simulation, not visible, logging off; the FMU's warnings and
    /// errors still reach stderr through the logger, with the instance name).
    pub fn instantiate(&self, instance_name: &str) -> Result<Slave, FmuError> {
        let name = format!("{} [{instance_name}]", self.path.display());
        let c_name = CString::new(instance_name).map_err(|_| FmuError(format!("{name}: NUL in the instance name")))?;
        let instance = Instance::new(&self.library, &c_name, &self.guid_c, &self.resources, false)
            .ok_or_else(|| FmuError(format!("{name}: fmi2Instantiate answered NULL")))?;
        Ok(Slave { name, instance, initialized: false, terminated: false })
    }
}

/// What `fmi2DoStep` answered, when it did not fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    Done,
    /// `fmi2Discard`: the FMU stopped (e.g. it asked to terminate); the run ends here.
    Discarded,
}

/// One co-simulation instance; dropping it calls `fmi2FreeInstance`.
pub struct Slave {
    /// `<FMU file> [<instance name>]`, the start of every error message.
    pub name: String,
    instance: Instance,
    /// `fmi2ExitInitializationMode` succeeded: the instance may be terminated.
    initialized: bool,
    terminated: bool,
}

/// `Ok` for fmi2OK / fmi2Warning, else the error naming the instance, the call and the status
/// (formatted only then: nothing is allocated on the way through).
fn check(name: &str, call: impl std::fmt::Display, status: Status) -> Result<(), FmuError> {
    if status.is_ok() { Ok(()) } else { Err(FmuError(format!("{name}: {call} answered {status}"))) }
}

impl Slave {
    /// setupExperiment, the parameters (in the Instantiated state), enter initialization mode,
    /// the inputs, exit initialization mode: the Python master's `Instance.initialize`.
    pub fn initialize(
        &mut self,
        fmu: &Fmu,
        parameters: &[(String, StartValue)],
        inputs: &[(String, StartValue)],
        start_time: f64,
        stop_time: f64,
    ) -> Result<(), FmuError> {
        let status = self.instance.setup_experiment(start_time, stop_time);
        check(&self.name, "fmi2SetupExperiment", status)?;
        self.set_values(fmu, parameters)?;
        let status = self.instance.enter_initialization_mode();
        check(&self.name, "fmi2EnterInitializationMode", status)?;
        self.set_values(fmu, inputs)?;
        let status = self.instance.exit_initialization_mode();
        check(&self.name, "fmi2ExitInitializationMode", status)?;
        self.initialized = true;
        Ok(())
    }

    /// Sets values by name, typed by the model description as the Python master does
    /// (`float(x)`, `int(x)`, `bool(x)`, `str(x)`).
    pub fn set_values(&mut self, fmu: &Fmu, values: &[(String, StartValue)]) -> Result<(), FmuError> {
        for (name, value) in values {
            let var = fmu.var(name)?;
            let bad = || FmuError(format!("{}: `{name}` is {:?}, cannot take {value}", self.name, var.kind));
            let vr = [var.vr];
            let (call, status) = match var.kind {
                Kind::Real => {
                    let x = number(value).ok_or_else(bad)?;
                    ("fmi2SetReal", self.instance.set_real(&vr, &[x]))
                }
                Kind::Integer | Kind::Enumeration => {
                    let x = number(value).ok_or_else(bad)?;
                    // Python's int(): truncation toward zero.
                    let i = x.trunc();
                    if !(i >= f64::from(c_int::MIN) && i <= f64::from(c_int::MAX)) {
                        return Err(bad());
                    }
                    ("fmi2SetInteger", self.instance.set_integer(&vr, &[i as c_int]))
                }
                Kind::Boolean => {
                    let b = match value {
                        StartValue::Bool(b) => *b,
                        v => number(v).ok_or_else(bad)? != 0.0,
                    };
                    ("fmi2SetBoolean", self.instance.set_boolean(&vr, &[c_int::from(b)]))
                }
                Kind::String => {
                    let text = match value {
                        StartValue::String(s) => s.clone(),
                        v => v.to_string(),
                    };
                    let c = CString::new(text).map_err(|_| bad())?;
                    ("fmi2SetString", self.instance.set_string(var.vr, &c))
                }
            };
            check(&self.name, format_args!("{call}({name})"), status)?;
        }
        Ok(())
    }

    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmuError> {
        let status = self.instance.get_real(vrs, out);
        check(&self.name, "fmi2GetReal", status)
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmuError> {
        let status = self.instance.set_real(vrs, values);
        check(&self.name, "fmi2SetReal", status)
    }

    pub fn get_booleans(&mut self, vrs: &[u32], out: &mut [c_int]) -> Result<(), FmuError> {
        let status = self.instance.get_boolean(vrs, out);
        check(&self.name, "fmi2GetBoolean", status)
    }

    /// `fmi2DoStep(t, h, fmi2True)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, FmuError> {
        match self.instance.do_step(t, h) {
            s if s.is_ok() => Ok(StepOutcome::Done),
            Status::Discard => Ok(StepOutcome::Discarded),
            s => Err(FmuError(format!("{}: fmi2DoStep({t}, {h}) answered {s}", self.name))),
        }
    }

    /// `fmi2Terminate`, once, if the instance was initialized (FMI 2.0 allows it only after
    /// initialization; an instance whose initialization failed is only freed).
    pub fn terminate(&mut self) -> Result<(), FmuError> {
        if self.terminated || !self.initialized {
            return Ok(());
        }
        self.terminated = true;
        let status = self.instance.terminate();
        check(&self.name, "fmi2Terminate", status)
    }
}

fn number(v: &StartValue) -> Option<f64> {
    match v {
        StartValue::Number(n) => n.as_f64(),
        StartValue::Bool(b) => Some(f64::from(u8::from(*b))),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_description_is_read_with_defaults_and_starts() {
        let md = ModelDescription::parse(
            r#"<?xml version="1.0"?>
            <fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
              <CoSimulation modelIdentifier="M_cs"/>
              <ModelVariables>
                <ScalarVariable name="a[1]" valueReference="7" causality="input"><Real start="0.1"/></ScalarVariable>
                <ScalarVariable name="n" valueReference="8" causality="parameter" variability="fixed"><Integer start="-3"/></ScalarVariable>
                <ScalarVariable name="b" valueReference="9" causality="output"><Boolean/></ScalarVariable>
                <ScalarVariable name="on" valueReference="10" causality="parameter"><Boolean start="true"/></ScalarVariable>
                <ScalarVariable name="s" valueReference="11"><String start="x"/></ScalarVariable>
              </ModelVariables>
            </fmiModelDescription>"#,
        )
        .unwrap();
        assert_eq!((md.guid.as_str(), md.model_identifier.as_str()), ("{g}", "M_cs"));
        let v = &md.variables;
        assert_eq!((v[0].vr, v[0].kind, v[0].causality, v[0].start), (7, Kind::Real, Causality::Input, Some(0.1)));
        assert_eq!((v[1].kind, v[1].start), (Kind::Integer, Some(-3.0)));
        assert_eq!((v[2].kind, v[2].causality, v[2].start), (Kind::Boolean, Causality::Output, None));
        assert_eq!(v[3].start, Some(1.0));
        assert_eq!((v[4].kind, v[4].causality), (Kind::String, Causality::Local));
    }

    #[test]
    fn a_bad_model_description_says_what_is_wrong() {
        let e = ModelDescription::parse(r#"<fmiModelDescription fmiVersion="3.0" guid="g"/>"#).unwrap_err();
        assert!(e.contains("FMI 2.0"), "{e}");
        let e = ModelDescription::parse(r#"<fmiModelDescription fmiVersion="2.0" guid="g"/>"#).unwrap_err();
        assert!(e.contains("no CoSimulation"), "{e}");
        let e = ModelDescription::parse(
            r#"<fmiModelDescription fmiVersion="2.0" guid="g"><CoSimulation modelIdentifier="m"/>
               <ModelVariables><ScalarVariable name="x"><Real/></ScalarVariable></ModelVariables></fmiModelDescription>"#,
        )
        .unwrap_err();
        assert!(e.contains("`x`: no valueReference"), "{e}");
    }

    #[test]
    fn the_cache_summary_reads_back_what_the_xml_gave() {
        let md = ModelDescription::parse(
            r#"<fmiModelDescription fmiVersion="2.0" guid="{g h}"><CoSimulation modelIdentifier="m"/><ModelVariables>
               <ScalarVariable name="a b[1]" valueReference="4294967295" causality="calculatedParameter"><Real start="-0.0"/></ScalarVariable>
               <ScalarVariable name="n" valueReference="0" causality="independent"><Real start="NaN"/></ScalarVariable>
               <ScalarVariable name="x" valueReference="3"><Real start="0.1"/></ScalarVariable>
               <ScalarVariable name="e" valueReference="5" causality="output"><Enumeration declaredType="t"/></ScalarVariable>
               <ScalarVariable name="i" valueReference="6" causality="parameter"><Integer start="-7"/></ScalarVariable>
               <ScalarVariable name="s" valueReference="7" causality="input"><String start="q"/></ScalarVariable>
               <ScalarVariable name="b" valueReference="8" causality="output"><Boolean start="false"/></ScalarVariable>
            </ModelVariables></fmiModelDescription>"#,
        )
        .unwrap();
        let back = ModelDescription::from_summary(&md.to_summary().unwrap()).unwrap();
        assert_eq!((&back.guid, &back.model_identifier), (&md.guid, &md.model_identifier));
        assert_eq!(back.variables.len(), md.variables.len());
        for (a, b) in md.variables.iter().zip(&back.variables) {
            assert_eq!((&a.name, a.vr, a.kind, a.causality), (&b.name, b.vr, b.kind, b.causality));
            assert_eq!(a.start.map(f64::to_bits), b.start.map(f64::to_bits), "{}", a.name);
        }
        // A truncated or altered summary is not read (the XML is, then).
        let text = md.to_summary().unwrap();
        assert!(ModelDescription::from_summary(&text[..text.len() - 2]).is_none());
        assert!(ModelDescription::from_summary(&text.replace("\tR\t", "\tQ\t")).is_none());
        // A name with a tab has no summary.
        let mut tab = md.clone();
        tab.variables[0].name = "a\tb".into();
        assert!(tab.to_summary().is_none());
    }

    #[test]
    fn resource_uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/tmp/a b/resources")), "file:///tmp/a%20b/resources/");
    }
}
