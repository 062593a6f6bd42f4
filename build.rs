//! Builds the four FMU cdylibs and packages each into `target/fmu/<Identifier>.fmu`.
//!
//! A nested `cargo build` compiles the FMU crates (with their `-model-description` binaries)
//! into `target/fmu-build`: its own target directory, because the outer build holds the lock on
//! its own. The FMUs are always built with the release profile, whatever the outer profile: they
//! are the shipped product, and debug FMUs would make every system test ten times slower.
//! Each binary writes its modelDescription.xml from the same variable table the code uses.
//! The zip is written with fixed timestamps and only replaced when its bytes change, and cargo
//! reruns this script only when a source under fmu/ or modelDescription/ changes (or an .fmu
//! is missing), so an unchanged tree does not rebuild.

use std::env;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// (crate directory under fmu/, library name, model identifier)
const FMUS: [(&str, &str, &str); 4] = [
    ("catenary", "catenary", "Catenary"),
    ("pantograph", "pantograph", "Pantograph"),
    ("trolleybus", "trolleybus", "HalfTrolleybus"),
    ("controller", "controller", "PAIController"),
];

fn main() {
    if let Err(e) = run() {
        // A build script reports failure by panicking; the message is what the user sees.
        panic!("packaging the FMUs failed: {e}");
    }
}

fn run() -> Result<(), String> {
    let root = PathBuf::from(env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    let target_dir = match env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir),
        None => root.join("target"),
    };
    let build_dir = target_dir.join("fmu-build");
    let fmu_dir = target_dir.join("fmu");

    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=Cargo.lock");
    println!("cargo:rerun-if-changed=fmu");
    println!("cargo:rerun-if-changed=modelDescription");
    println!("cargo:rerun-if-env-changed=CARGO_TARGET_DIR");
    println!("cargo:rerun-if-env-changed=ACTCCS_FMU_DEBUGINFO");
    for (_, _, id) in FMUS {
        println!("cargo:rerun-if-changed={}", fmu_dir.join(format!("{id}.fmu")).display());
    }

    let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .arg("build")
        .arg("--release")
        .arg("--target-dir")
        .arg(&build_dir)
        .env_remove("CARGO_TARGET_DIR")
        // Under `cargo clippy` the outer build runs rustc through clippy-driver; the shipped
        // FMUs are built with plain rustc either way (clippy lints them as workspace members).
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS");
    // The shipped binaries carry no debug info (the workspace's release profile keeps line
    // tables for profiling the master): it made each .so 6.4 MB instead of about 1 MB, and
    // every run unpacks all four, which was half the cost of a sweep cell. The symbol table
    // stays, so backtraces and valgrind still name functions. ACTCCS_FMU_DEBUGINFO=1 keeps
    // the line tables, to profile inside the FMUs (docs/performance.md).
    if env::var_os("ACTCCS_FMU_DEBUGINFO").is_some_and(|v| v == "1") {
        cmd.env("CARGO_PROFILE_RELEASE_DEBUG", "1").env("CARGO_PROFILE_RELEASE_STRIP", "none");
    } else {
        cmd.env("CARGO_PROFILE_RELEASE_DEBUG", "0").env("CARGO_PROFILE_RELEASE_STRIP", "debuginfo");
    }
    if env::var_os("CARGO_NET_OFFLINE").is_some() {
        cmd.arg("--offline");
    }
    for (dir, _, _) in FMUS {
        cmd.arg("-p").arg(format!("{dir}-fmu"));
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("the nested cargo build of the FMU crates failed ({status})"));
    }

    let (platform, prefix, suffix) = platform()?;
    fs::create_dir_all(&fmu_dir).map_err(|e| format!("{}: {e}", fmu_dir.display()))?;
    let release = build_dir.join("release");
    for (dir, lib, id) in FMUS {
        let library = release.join(format!("{prefix}{lib}{suffix}"));
        let describer = release.join(format!("{dir}-model-description{}", env::consts::EXE_SUFFIX));
        let output = Command::new(&describer)
            .output()
            .map_err(|e| format!("{}: {e}", describer.display()))?;
        if !output.status.success() {
            return Err(format!(
                "{} failed: {}",
                describer.display(),
                String::from_utf8_lossy(&output.stderr)
            ));
        }
        let binary = fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
        let archive = package(&output.stdout, platform, id, suffix, &binary)?;
        write_if_changed(&fmu_dir.join(format!("{id}.fmu")), &archive)?;
    }
    Ok(())
}

/// The FMI 2.0 platform folder and the shared-library naming of the target.
fn platform() -> Result<(&'static str, &'static str, &'static str), String> {
    let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let bits = env::var("CARGO_CFG_TARGET_POINTER_WIDTH").unwrap_or_default();
    match (os.as_str(), bits.as_str()) {
        ("linux", "64") => Ok(("linux64", "lib", ".so")),
        ("linux", "32") => Ok(("linux32", "lib", ".so")),
        ("macos", "64") => Ok(("darwin64", "lib", ".dylib")),
        ("windows", "64") => Ok(("win64", "", ".dll")),
        ("windows", "32") => Ok(("win32", "", ".dll")),
        _ => Err(format!("no FMI 2.0 platform name for {os} {bits}-bit")),
    }
}

/// The .fmu zip: modelDescription.xml and binaries/<platform>/<Identifier><suffix>.
fn package(
    xml: &[u8],
    platform: &str,
    id: &str,
    suffix: &str,
    binary: &[u8],
) -> Result<Vec<u8>, String> {
    use zip::write::SimpleFileOptions;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    // Fixed timestamps (the zip default, 1980-01-01) keep the archive reproducible.
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let mut add = |name: &str, data: &[u8]| -> Result<(), String> {
        zip.start_file(name, options).map_err(|e| format!("{id}.fmu: {e}"))?;
        zip.write_all(data).map_err(|e| format!("{id}.fmu: {e}"))
    };
    add("modelDescription.xml", xml)?;
    add(&format!("binaries/{platform}/{id}{suffix}"), binary)?;
    let cursor = zip.finish().map_err(|e| format!("{id}.fmu: {e}"))?;
    Ok(cursor.into_inner())
}

fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<(), String> {
    if fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    let tmp = path.with_extension("fmu.tmp");
    fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}
