//! The cache of unpacked FMUs (`quadsim::fmu::Unpack`): a second load reuses the entry, a
//! changed FMU gets a new one, an entry without its complete-marker is never used, racing
//! loads (threads and processes) all succeed on one entry, the least recently used entries
//! beyond `CACHE_ENTRIES` are removed, the opt-out unpacks into a temporary folder removed
//! afterwards, and a cache folder that cannot be written falls back to that with one line on
//! stderr. Every test has its own cache folder (never the user's).

use std::io::Write;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::Command;

use quadsim::Fmu;
use quadsim::fmu::{CACHE_ENTRIES, CACHE_MARKER, Unpack, Unpacked};

mod common;
use common::*;

/// The names in a folder, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| r.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// The FMU can be instantiated and initialized (its binary and resources are whole).
fn works(fmu: &Fmu) {
    let mut slave = fmu.instantiate("check").unwrap();
    slave.initialize(fmu, &[], &[], 0.0, 1.0).unwrap();
    slave.do_step(0.0, 0.001).unwrap();
    slave.terminate().unwrap();
}

/// A copy of `from` at `to` with one more (stored) file: the same FMU, other content.
fn with_extra_file(from: &Path, to: &Path, name: &str, text: &str) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(from).unwrap()).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(to).unwrap());
    for i in 0..archive.len() {
        out.raw_copy_file(archive.by_index_raw(i).unwrap()).unwrap();
    }
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    out.start_file(name, options).unwrap();
    out.write_all(text.as_bytes()).unwrap();
    out.finish().unwrap();
}

#[test]
fn a_second_load_reuses_the_entry_the_first_filled() {
    let scratch = Scratch::new("hit");
    let cache = Unpack::cache(scratch.0.join("cache"));
    let path = dist().join("QuadrotorPlant.fmu");
    let first = Fmu::load_with(&path, &cache).unwrap();
    assert_eq!(first.unpacked(), Unpacked::CacheFilled);
    let entry = first.unpacked_dir().to_path_buf();
    assert!(entry.starts_with(scratch.0.join("cache")), "{}", entry.display());
    // What the runner reads, not the documentation.
    let files = names(&entry);
    for want in [CACHE_MARKER, "binaries", "modelDescription.xml", "resources"] {
        assert!(files.iter().any(|f| f == want), "{want} not in {files:?}");
    }
    assert!(!entry.join("documentation").exists());
    works(&first);
    let inode = std::fs::metadata(&entry).unwrap().ino();
    let so = entry.join("binaries/linux64/QuadrotorPlant.so");
    let so_inode = std::fs::metadata(&so).unwrap().ino();
    drop(first);
    assert!(entry.is_dir(), "an entry stays after its FMU is dropped");

    let second = Fmu::load_with(&path, &cache).unwrap();
    assert_eq!(second.unpacked(), Unpacked::CacheHit);
    assert_eq!(second.unpacked_dir(), entry);
    assert_eq!(std::fs::metadata(&entry).unwrap().ino(), inode);
    assert_eq!(std::fs::metadata(&so).unwrap().ino(), so_inode, "the binary was not written again");
    assert_eq!(names(&scratch.0.join("cache")).len(), 1);
    works(&second);
}

#[test]
fn a_hit_reads_the_same_model_description_as_a_fresh_unpack_for_every_fmu() {
    let scratch = Scratch::new("same-md");
    let cache = Unpack::cache(scratch.0.join("cache"));
    for entry in quadsim::registry(&dist()).unwrap() {
        let path = dist().join(&entry.file);
        drop(Fmu::load_with(&path, &cache).unwrap());
        let hit = Fmu::load_with(&path, &cache).unwrap();
        assert_eq!(hit.unpacked(), Unpacked::CacheHit, "{}", entry.file);
        let fresh = Fmu::load_with(&path, &Unpack::Temp).unwrap();
        assert_eq!((&hit.guid, &hit.model_identifier), (&fresh.guid, &fresh.model_identifier));
        assert_eq!(hit.variables.len(), fresh.variables.len());
        for (a, b) in hit.variables.iter().zip(&fresh.variables) {
            assert_eq!((&a.name, a.vr, a.kind, a.causality), (&b.name, b.vr, b.kind, b.causality));
            assert_eq!(a.start.map(f64::to_bits), b.start.map(f64::to_bits), "{}: {}", entry.file, a.name);
        }
        // The resources (rule bases, variables.json) are all there.
        for file in names(&fresh.unpacked_dir().join("resources")) {
            assert_eq!(
                std::fs::read(hit.unpacked_dir().join("resources").join(&file)).unwrap(),
                std::fs::read(fresh.unpacked_dir().join("resources").join(&file)).unwrap(),
                "{}: resources/{file}",
                entry.file
            );
        }
    }
}

#[test]
fn a_changed_fmu_at_the_same_path_gets_a_new_entry() {
    let scratch = Scratch::new("changed");
    let cache = Unpack::cache(scratch.0.join("cache"));
    let path = scratch.0.join("Controller.fmu");
    std::fs::copy(dist().join("QuadPID.fmu"), &path).unwrap();
    let first = Fmu::load_with(&path, &cache).unwrap();
    let old = first.unpacked_dir().to_path_buf();
    drop(first);
    with_extra_file(&dist().join("QuadPID.fmu"), &path, "resources/extra.txt", "changed");
    let second = Fmu::load_with(&path, &cache).unwrap();
    assert_eq!(second.unpacked(), Unpacked::CacheFilled);
    assert_ne!(second.unpacked_dir(), old);
    assert_eq!(std::fs::read_to_string(second.unpacked_dir().join("resources/extra.txt")).unwrap(), "changed");
    assert!(!old.join("resources/extra.txt").exists(), "the old entry was not modified");
    works(&second);
    // Back to the first content: the first entry again.
    std::fs::copy(dist().join("QuadPID.fmu"), &path).unwrap();
    let third = Fmu::load_with(&path, &cache).unwrap();
    assert_eq!((third.unpacked(), third.unpacked_dir()), (Unpacked::CacheHit, old.as_path()));
}

#[test]
fn an_entry_without_its_marker_is_never_used() {
    let scratch = Scratch::new("half");
    let cache = Unpack::cache(scratch.0.join("cache"));
    let path = dist().join("QuadPID.fmu");
    let entry = Fmu::load_with(&path, &cache).unwrap().unpacked_dir().to_path_buf();
    let so = entry.join("binaries/linux64/QuadPID.so");
    let size = std::fs::metadata(&so).unwrap().len();
    // As a process killed half-way through writing it would leave it.
    std::fs::remove_file(entry.join(CACHE_MARKER)).unwrap();
    std::fs::write(&so, b"").unwrap();
    let fmu = Fmu::load_with(&path, &cache).unwrap();
    assert_eq!(fmu.unpacked(), Unpacked::CacheFilled);
    assert_eq!(fmu.unpacked_dir(), entry);
    assert_eq!(std::fs::metadata(&so).unwrap().len(), size);
    assert!(entry.join(CACHE_MARKER).is_file());
    works(&fmu);
    assert_eq!(names(&scratch.0.join("cache")).len(), 1, "the half-written entry was removed");
}

#[test]
fn threads_racing_to_fill_the_entry_all_load_it() {
    let scratch = Scratch::new("threads");
    let cache = Unpack::cache(scratch.0.join("cache"));
    let path = dist().join("QuadrotorPlant.fmu");
    let barrier = std::sync::Barrier::new(6);
    let loads: Vec<(Unpacked, PathBuf)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..6)
            .map(|_| {
                s.spawn(|| {
                    barrier.wait();
                    let fmu = Fmu::load_with(&path, &cache).unwrap();
                    works(&fmu);
                    (fmu.unpacked(), fmu.unpacked_dir().to_path_buf())
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(loads.iter().filter(|(u, _)| *u == Unpacked::CacheFilled).count(), 1, "{loads:?}");
    assert!(loads.iter().all(|(u, d)| *u != Unpacked::Temp && d == &loads[0].1), "{loads:?}");
    // The losers' folders are gone.
    assert_eq!(names(&scratch.0.join("cache")).len(), 1, "{:?}", names(&scratch.0.join("cache")));
}

#[test]
fn processes_racing_to_fill_the_cache_all_run() {
    let scratch = Scratch::new("processes");
    let cache = scratch.0.join("cache");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/rotor_loss_12s.json");
    let children: Vec<_> = (0..4)
        .map(|i| {
            Command::new(env!("CARGO_BIN_EXE_quadsim"))
                .args(["run", scenario.to_str().unwrap(), "--controller", "QuadPID.fmu", "--duration", "0.05"])
                .args(["--no-csv", "--quiet", "--no-timing", "--out"])
                .arg(scratch.0.join(format!("out{i}")))
                .env("QUAD_FMU_DIR", dist())
                .env("QUADSIM_CACHE_DIR", &cache)
                .output()
        })
        .collect();
    let mut lines = Vec::new();
    for child in children {
        let out = child.unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
        lines.push(out.stdout);
    }
    assert!(lines.iter().all(|l| l == &lines[0]));
    // The plant and the controller, no leftovers.
    assert_eq!(names(&cache).len(), 2, "{:?}", names(&cache));
}

#[test]
fn the_least_recently_used_entries_beyond_the_bound_are_removed() {
    let scratch = Scratch::new("prune");
    let root = scratch.0.join("cache");
    let now = std::time::SystemTime::now();
    // Entries as earlier loads left them, used k hours ago.
    let fake = |k: u64| root.join(format!("{k:032x}"));
    for k in 1..=CACHE_ENTRIES as u64 + 3 {
        std::fs::create_dir_all(fake(k)).unwrap();
        let marker = std::fs::File::create(fake(k).join(CACHE_MARKER)).unwrap();
        marker.set_modified(now - std::time::Duration::from_secs(3600 * k)).unwrap();
    }
    let fmu = Fmu::load_with(&dist().join("QuadPID.fmu"), &Unpack::cache(&root)).unwrap();
    assert_eq!(fmu.unpacked(), Unpacked::CacheFilled);
    assert_eq!(names(&root).len(), CACHE_ENTRIES, "{:?}", names(&root));
    assert!(fmu.unpacked_dir().is_dir());
    // The most recently used kept, the oldest four gone.
    assert!(fake(1).is_dir() && fake(CACHE_ENTRIES as u64 - 1).is_dir());
    for k in CACHE_ENTRIES as u64..=CACHE_ENTRIES as u64 + 3 {
        assert!(!fake(k).exists(), "{k}");
    }
}

#[test]
fn the_opt_out_unpacks_into_a_temporary_folder_removed_afterwards() {
    let fmu = Fmu::load_with(&dist().join("QuadPID.fmu"), &Unpack::Temp).unwrap();
    assert_eq!(fmu.unpacked(), Unpacked::Temp);
    let dir = fmu.unpacked_dir().to_path_buf();
    assert!(dir.join("binaries/linux64/QuadPID.so").is_file());
    assert!(!dir.join(CACHE_MARKER).exists());
    works(&fmu);
    drop(fmu);
    assert!(!dir.exists(), "{} left behind", dir.display());

    // On the command line: --no-fmu-cache, or QUADSIM_CACHE_DIR=off, and nothing in the cache.
    let scratch = Scratch::new("opt-out");
    let cache = scratch.0.join("cache");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/rotor_loss_12s.json");
    for (flag, env) in [(Some("--no-fmu-cache"), cache.as_os_str()), (None, "off".as_ref())] {
        let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
            .args(["run", scenario.to_str().unwrap(), "--controller", "QuadPID.fmu", "--duration", "0.01"])
            .args(["--no-csv", "--quiet", "--out"])
            .arg(scratch.0.join("out"))
            .args(flag)
            .env("QUAD_FMU_DIR", dist())
            .env("QUADSIM_CACHE_DIR", env)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(!cache.exists());
        assert!(!Path::new("off").exists());
    }
}

#[test]
fn a_cache_folder_that_cannot_be_written_falls_back_with_one_line() {
    let scratch = Scratch::new("unwritable");
    // Under a file: no one can create it, root included.
    std::fs::write(scratch.0.join("file"), b"").unwrap();
    let cache = scratch.0.join("file/cache");
    let fmu = Fmu::load_with(&dist().join("QuadPID.fmu"), &Unpack::cache(&cache)).unwrap();
    assert_eq!(fmu.unpacked(), Unpacked::Temp);
    works(&fmu);
    let dir = fmu.unpacked_dir().to_path_buf();
    drop(fmu);
    assert!(!dir.exists());

    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/rotor_loss_12s.json");
    let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(["run", scenario.to_str().unwrap(), "--controller", "QuadPID.fmu", "--duration", "0.01"])
        .args(["--no-csv", "--quiet", "--out"])
        .arg(scratch.0.join("out"))
        .env("QUAD_FMU_DIR", dist())
        .env("QUADSIM_CACHE_DIR", &cache)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("FMU cache") && err.contains(cache.to_str().unwrap()), "{err}");
}

#[test]
fn a_broken_fmu_is_named_and_leaves_nothing_in_the_cache() {
    let scratch = Scratch::new("broken");
    let root = scratch.0.join("cache");
    let cache = Unpack::cache(&root);
    let not_zip = scratch.0.join("NotAZip.fmu");
    std::fs::write(&not_zip, b"not a zip archive at all").unwrap();
    let e = Fmu::load_with(&not_zip, &cache).err().unwrap().to_string();
    assert!(e.starts_with(not_zip.to_str().unwrap()) && e.contains("not an FMU"), "{e}");
    // A zip without a model description.
    let no_md = scratch.0.join("NoModelDescription.fmu");
    let mut out = zip::ZipWriter::new(std::fs::File::create(&no_md).unwrap());
    out.start_file("resources/x.txt", zip::write::SimpleFileOptions::default()).unwrap();
    out.write_all(b"x").unwrap();
    out.finish().unwrap();
    let e = Fmu::load_with(&no_md, &cache).err().unwrap().to_string();
    assert!(e.starts_with(no_md.to_str().unwrap()) && e.contains("modelDescription.xml"), "{e}");
    let e = Fmu::load_with(&scratch.0.join("Missing.fmu"), &cache).err().unwrap().to_string();
    assert!(e.contains("Missing.fmu: no such FMU file"), "{e}");
    assert_eq!(names(&root), Vec::<String>::new());
}

#[test]
fn a_complete_entry_damaged_by_hand_is_reported_naming_it() {
    let scratch = Scratch::new("damaged");
    let cache = Unpack::cache(scratch.0.join("cache"));
    let path = dist().join("QuadPID.fmu");
    let entry = Fmu::load_with(&path, &cache).unwrap().unpacked_dir().to_path_buf();
    std::fs::remove_file(entry.join(quadsim::fmu::CACHE_SUMMARY)).unwrap();
    // Without the summary the XML is read: the same FMU.
    let fmu = Fmu::load_with(&path, &cache).unwrap();
    assert_eq!(fmu.unpacked(), Unpacked::CacheHit);
    works(&fmu);
    drop(fmu);
    std::fs::remove_file(entry.join("modelDescription.xml")).unwrap();
    let e = Fmu::load_with(&path, &cache).err().unwrap().to_string();
    assert!(e.starts_with(path.to_str().unwrap()), "{e}");
    assert!(e.contains(entry.to_str().unwrap()) && e.contains("damaged FMU cache entry"), "{e}");
}

#[test]
fn a_cache_entry_without_its_binary_is_reported_naming_it() {
    let scratch = Scratch::new("no-binary");
    let cache = Unpack::cache(scratch.0.join("cache"));
    let path = dist().join("QuadPID.fmu");
    let entry = Fmu::load_with(&path, &cache).unwrap().unpacked_dir().to_path_buf();
    std::fs::remove_file(entry.join("binaries/linux64/QuadPID.so")).unwrap();
    let e = Fmu::load_with(&path, &cache).err().unwrap().to_string();
    assert!(e.contains("no binaries/linux64/QuadPID.so") && e.contains(entry.to_str().unwrap()), "{e}");
    // Without the cache the FMU itself is read: it loads.
    works(&Fmu::load_with(&path, &Unpack::Temp).unwrap());
}
