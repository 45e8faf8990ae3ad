//! `quadsim run` into the folder of an earlier run: metrics.json and the CSV are replaced (removed,
//! then written anew: cheaper on ext4 than truncating them), with the same bytes; an output that
//! is a symbolic link is written through, not replaced.

use std::path::Path;
use std::process::Command;

mod common;
use common::dist;

fn run(out: &Path, cache: &Path) {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/rotor_loss_12s.json");
    let o = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(["run", scenario.to_str().unwrap(), "--controller", "QuadPID.fmu", "--duration", "0.2", "--quiet"])
        .arg("--out")
        .arg(out)
        .env("QUAD_FMU_DIR", dist())
        .env("QUADSIM_CACHE_DIR", cache)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_second_run_into_the_same_folder_writes_the_same_files() {
    let dir = std::env::temp_dir().join(format!("quadsim-outputs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (out, cache) = (dir.join("out"), dir.join("cache"));
    run(&out, &cache);
    let csv = std::fs::read(out.join("QuadPID.csv")).unwrap();
    let metrics = std::fs::read(out.join("metrics.json")).unwrap();
    assert!(csv.len() > 1000 && metrics.len() > 100);
    // metrics.json a symbolic link to a file elsewhere, the CSV a longer file of other bytes.
    let elsewhere = dir.join("elsewhere.json");
    std::fs::write(&elsewhere, b"old").unwrap();
    std::fs::remove_file(out.join("metrics.json")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, out.join("metrics.json")).unwrap();
    std::fs::write(out.join("QuadPID.csv"), vec![b'x'; csv.len() * 2]).unwrap();
    run(&out, &cache);
    assert_eq!(std::fs::read(out.join("QuadPID.csv")).unwrap(), csv);
    assert!(std::fs::symlink_metadata(out.join("metrics.json")).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read(&elsewhere).unwrap(), metrics);
    let _ = std::fs::remove_dir_all(&dir);
}
