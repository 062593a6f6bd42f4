//! Helpers shared by the integration tests (each test file that needs them has `mod common;`).

use std::path::{Path, PathBuf};

/// `<target>/fmu/<id>.fmu` as `cargo build --release` packages it (under CARGO_TARGET_DIR when
/// set), asserting that it is there.
pub fn fmu_path(id: &str) -> PathBuf {
    let target = match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => Path::new(env!("CARGO_MANIFEST_DIR")).join(dir),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("target"),
    };
    let path = target.join("fmu").join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: run `cargo build --release` in {} first (it packages the FMUs)",
        path.display(),
        env!("CARGO_MANIFEST_DIR")
    );
    path
}
