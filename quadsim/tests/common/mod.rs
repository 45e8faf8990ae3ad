//! What quadsim's integration tests share: where the packaged FMUs are, and a scratch folder per
//! test. Each test file that uses it has `mod common;` (not every file uses every item).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The packaged FMUs: `$QUAD_FMU_DIR`, else the repository's dist/ (checked to hold them).
pub fn dist() -> PathBuf {
    let dir: PathBuf = match std::env::var_os("QUAD_FMU_DIR") {
        Some(d) if !d.is_empty() => d.into(),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist"),
    };
    assert!(
        dir.join("fmus.json").is_file(),
        "{}: no packaged FMUs: run `cargo run --release -p packaging`",
        dir.display()
    );
    dir
}

/// A fresh folder for one test (named after the test file, the process and `name`), removed
/// when dropped.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("quadsim-{}-{}-{name}", env!("CARGO_CRATE_NAME"), std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
