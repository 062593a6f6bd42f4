//! Which FMI version an archive declares, read before anything else: `simulate`, `info` and
//! the master read FMI 2.0 and FMI 3.0 (the importer opens each with its own reader,
//! [`crate::import::AnyFmu::open`]); `check` checks both, and refuses up front, naming the
//! feature, an FMI 3.0 FMU that uses what it does not check (Model Exchange only, Scheduled
//! Execution, clocks) instead of findings about calls it never makes.

use std::path::Path;

/// The root's fmiVersion attribute of `fmu`'s modelDescription.xml; None when the archive or
/// the attribute cannot be read (the commands' own checks then report what is wrong).
pub fn declared(fmu: &Path) -> Option<String> {
    let md = crate::check::xml::read_archive(fmu)?;
    md.root.get("fmiVersion").map(str::to_string)
}

fn major(fmu: &Path) -> Option<(String, String)> {
    let version = declared(fmu)?;
    let major = version.split('.').next().unwrap_or("").to_string();
    Some((major, version))
}

/// The error for an FMU of a version the importer does not read (FMI 1.0, anything but 2 and
/// 3); None for FMI 2.0, FMI 3.0 and an archive whose version cannot be read.
pub fn unsupported(fmu: &Path) -> Option<String> {
    let (major, version) = major(fmu)?;
    match major.as_str() {
        "2" | "3" => None,
        _ => Some(format!(
            "{}: fmiVersion=\"{version}\" is not supported; only FMI 2.0 and FMI 3.0 \
             Co-Simulation FMUs can be read",
            fmu.display()
        )),
    }
}

/// [`unsupported`] for `actccs check`, and for an FMI 3.0 FMU what the importer refuses
/// ([`crate::import::fmi3::support::refusal`] of Co-Simulation: Model Exchange only, Scheduled
/// Execution, clocks).
/// A description the FMI 3.0 reader cannot read is left to the checker to report.
pub fn unsupported_by_check(fmu: &Path) -> Option<String> {
    let (major, _) = major(fmu)?;
    if major != "3" {
        return unsupported(fmu);
    }
    let xml = crate::check::xml::read_archive_text(fmu)?;
    let md = crate::import::fmi3::Fmi3ModelDescription::parse(&xml, fmu).ok()?;
    crate::import::fmi3::support::refusal(&md, crate::import::FmiType::CoSimulation)
        .map(|why| format!("{}: cannot be checked: {why}", fmu.display()))
}
