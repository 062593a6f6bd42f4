//! Helpers shared by the integration tests (each test file that needs them has `mod common;`).

use std::path::{Path, PathBuf};

pub mod case;

/// `<target>/fmu/<id>.fmu` as `cargo build --release` packages it (under CARGO_TARGET_DIR when
/// set), asserting that it is there.
// Not every test file that includes this module uses it.
#[allow(dead_code)]
pub fn fmu_path(id: &str) -> PathBuf {
    packaged("fmu", id)
}

/// target/fmu3/<id>.fmu, the FMI 3.0 archive of the same FMU, as [`fmu_path`].
#[allow(dead_code)]
pub fn fmu3_path(id: &str) -> PathBuf {
    packaged("fmu3", id)
}

#[allow(dead_code)]
fn packaged(folder: &str, id: &str) -> PathBuf {
    let target = match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => Path::new(env!("CARGO_MANIFEST_DIR")).join(dir),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("target"),
    };
    let path = target.join(folder).join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: run `cargo build --release` in {} first (it packages the FMUs)",
        path.display(),
        env!("CARGO_MANIFEST_DIR")
    );
    path
}

/// Copies `fmu` to `dir/name` with `edit` applied to modelDescription.xml.
// Not every test file that includes this module uses it.
#[allow(dead_code)]
pub fn rewrite(fmu: &Path, dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    use std::io::{Read, Write};
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let out = dir.join(name);
    let mut w = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..zip.len() {
        let mut e = zip.by_index(i).unwrap();
        let mut data = Vec::new();
        e.read_to_end(&mut data).unwrap();
        if e.name() == "modelDescription.xml" {
            data = edit(String::from_utf8(data).unwrap()).into_bytes();
        }
        w.start_file(e.name(), zip::write::SimpleFileOptions::default()).unwrap();
        w.write_all(&data).unwrap();
    }
    w.finish().unwrap();
    out
}

/// An FMU of another exporter, built at test time: `tests/fixtures/<source>` compiled with the
/// system C compiler (CC, else cc) as `binaries/<platform>/<identifier>.so`, and `xml` as its
/// modelDescription.xml, packed into `dir/<identifier>.fmu`.
#[allow(dead_code)]
pub fn c_fmu(dir: &Path, source: &str, identifier: &str, xml: &str) -> PathBuf {
    c_fmu_with(dir, source, identifier, xml, &[])
}

/// [`c_fmu`] with extra compiler and linker flags (`-DNAME`, `-Wl,-z,nodelete`).
#[allow(dead_code)]
pub fn c_fmu_with(
    dir: &Path,
    source: &str,
    identifier: &str,
    xml: &str,
    flags: &[&str],
) -> PathBuf {
    use std::io::Write;
    let so = dir.join(format!("{identifier}.so"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = std::process::Command::new(&cc)
        .args(["-shared", "-fPIC", "-O0"])
        .args(flags)
        .arg("-o")
        .arg(&so)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(source))
        .status();
    match built {
        Ok(s) if s.success() => {}
        other => panic!("building {source} with {cc} failed: {other:?}"),
    }
    let fmu = dir.join(format!("{identifier}.fmu"));
    let mut w = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    w.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    w.write_all(xml.as_bytes()).unwrap();
    w.start_file(
        format!("binaries/{}/{identifier}.so", actccs::import::fmu::platform().0),
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    w.write_all(&std::fs::read(&so).unwrap()).unwrap();
    w.finish().unwrap();
    fmu
}

/// An FMI 3.0 FMU of another exporter, built at test time: `tests/fixtures/<source>` compiled
/// against the FMI 3.0 headers (fmi-sys/headers/fmi3) with the system C compiler as
/// `binaries/<FMI 3.0 platform>/<identifier>.so`, and `xml` as its modelDescription.xml.
#[allow(dead_code)]
pub fn c_fmu3(dir: &Path, source: &str, identifier: &str, xml: &str) -> PathBuf {
    c_fmu3_with(dir, source, identifier, xml, &[])
}

/// [`c_fmu3`] with extra compiler flags (`-DNAME=value`).
#[allow(dead_code)]
pub fn c_fmu3_with(
    dir: &Path,
    source: &str,
    identifier: &str,
    xml: &str,
    flags: &[&str],
) -> PathBuf {
    use std::io::Write;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let so = dir.join(format!("{identifier}.so"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = std::process::Command::new(&cc)
        .args(["-shared", "-fPIC", "-O0", "-I"])
        .arg(root.join("fmi-sys/headers/fmi3"))
        .args(flags)
        .arg("-o")
        .arg(&so)
        .arg(root.join("tests/fixtures").join(source))
        .status();
    match built {
        Ok(s) if s.success() => {}
        other => panic!("building {source} with {cc} failed: {other:?}"),
    }
    let fmu = dir.join(format!("{identifier}.fmu"));
    let mut w = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    w.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    w.write_all(xml.as_bytes()).unwrap();
    w.start_file(
        format!("binaries/{}/{identifier}.so", actccs::import::fmi3::fmu::platform().0),
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    w.write_all(&std::fs::read(&so).unwrap()).unwrap();
    w.finish().unwrap();
    fmu
}
