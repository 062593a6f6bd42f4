//! Measurements behind the README's "Why not rust-fmi": what fmi-schema 0.8 (the `fmi` crate's
//! model-description layer) and `fmi` 0.8 do with our modelDescription.xml files and with an
//! FMU that answers fmi2Pending, the reasons the export layer and our importer do not build on
//! them. Each test pins the behaviour as measured, so when a rust-fmi release changes it, the
//! test fails and the README's section is out of date.
//! `cargo test --release -p actccs-rust-fmi --test probes -- --nocapture` prints the numbers
//! the README quotes.

use std::io::Write;
use std::path::Path;
use std::process::Command;

use actccs_rust_fmi::{import, repository_root};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::schema::Fmi2ModelDescription;
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;

const MODELS: [&str; 4] = ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"];

/// The modelDescription.xml of a packaged FMU, as written by our describer.
fn original_xml(import: &Fmi2Import) -> String {
    std::fs::read_to_string(import.archive_path().join("modelDescription.xml")).unwrap()
}

/// fmi-schema's parse of `xml`, written back by fmi-schema.
fn round_trip(xml: &str) -> String {
    let md: Fmi2ModelDescription =
        FmiModelDescription::deserialize(xml).expect("fmi-schema reads it");
    md.serialize().expect("fmi-schema writes it")
}

/// The names of the root element's children, in document order (our files and fmi-schema's
/// output both put one element per tag, so a scan of the tags at depth 1 is enough).
fn top_level_elements(xml: &str) -> Vec<String> {
    let mut depth = 0usize;
    let mut names = Vec::new();
    let mut rest = xml;
    while let Some(open) = rest.find('<') {
        rest = &rest[open + 1..];
        let end = rest.find('>').unwrap();
        let tag = &rest[..end];
        if tag.starts_with('/') {
            depth -= 1;
        } else if !tag.starts_with('?') && !tag.starts_with('!') {
            if depth == 1 {
                names.push(tag.split([' ', '/', '\n']).next().unwrap().to_owned());
            }
            if !tag.ends_with('/') {
                depth += 1;
            }
        }
        rest = &rest[end + 1..];
    }
    names
}

/// How often ` attribute="` occurs inside <ModelVariables>.
fn count_in_variables(xml: &str, attribute: &str) -> usize {
    let start = xml.find("<ModelVariables").unwrap();
    let end = xml.find("</ModelVariables>").unwrap();
    xml[start..end].matches(&format!(" {attribute}=\"")).count()
}

/// FMI 2.0 §2.2, fmiModelDescription's sequence.
const SCHEMA_ORDER: [&str; 9] = [
    "ModelExchange",
    "CoSimulation",
    "UnitDefinitions",
    "TypeDefinitions",
    "LogCategories",
    "DefaultExperiment",
    "VendorAnnotations",
    "ModelVariables",
    "ModelStructure",
];

fn in_schema_order(names: &[String]) -> bool {
    let rank = |n: &String| SCHEMA_ORDER.iter().position(|s| s == n).unwrap();
    names.windows(2).all(|w| rank(&w[0]) < rank(&w[1]))
}

#[test]
fn fmi_schema_writes_the_elements_out_of_the_schemas_order() {
    let import = import("Pantograph");
    let ours = top_level_elements(&original_xml(&import));
    let written = top_level_elements(&round_trip(&original_xml(&import)));
    eprintln!("ours:       {}", ours.join(", "));
    eprintln!("fmi-schema: {}", written.join(", "));
    assert!(in_schema_order(&ours), "{ours:?}");
    // Measured: LogCategories and DefaultExperiment come before UnitDefinitions, which the
    // FMI 2.0 XSD (and FMPy's validator) reject.
    assert!(!in_schema_order(&written), "fmi-schema now writes {written:?}: update the README");
}

#[test]
fn units_bounds_and_nominals_are_lost_on_a_read_write_round_trip() {
    let attributes = ["unit", "displayUnit", "min", "max", "nominal", "start"];
    let mut lost_any = false;
    for model in MODELS {
        let xml = original_xml(&import(model));
        let written = round_trip(&xml);
        let counts: Vec<String> = attributes
            .iter()
            .map(|a| {
                let (before, after) =
                    (count_in_variables(&xml, a), count_in_variables(&written, a));
                lost_any |= after < before && *a != "start";
                format!("{a} {before} -> {after}")
            })
            .collect();
        eprintln!("{model}: {}", counts.join(", "));
        // fmi-schema's <Real> has declaredType, start, derivative and reinit only: unit, min,
        // max and nominal are dropped on read, without an error.
        assert_eq!(count_in_variables(&written, "unit"), 0, "{model}: update the README");
        assert_eq!(count_in_variables(&written, "min"), 0, "{model}: update the README");
    }
    assert!(lost_any);
}

#[test]
fn dependencies_none_and_dependencies_absent_read_the_same() {
    // FMI 2.0 §2.2.8: dependencies="" means "depends on no known", an absent attribute means
    // "depends on all knowns". Our FMUs with Model Exchange list their continuous states in
    // every output's dependencies, so the PAIController's description is taken with its first
    // output's list emptied, as a Co-Simulation-only FMU declares an output that reads no
    // input (its InitialUnknowns carry no attribute).
    let original = original_xml(&import("PAIController"));
    let outputs = original.find("<Outputs>").unwrap();
    let attribute = "dependencies=\"";
    let from = outputs + original[outputs..].find(attribute).unwrap() + attribute.len();
    let to = from + original[from..].find('"').unwrap();
    let xml = format!("{}{}", &original[..from], &original[to..]);
    let md: Fmi2ModelDescription = FmiModelDescription::deserialize(&xml).unwrap();
    let structure = &md.model_structure;
    let none = structure.outputs.unknowns.iter().find(|u| u.dependencies.is_empty()).unwrap();
    let all = structure.initial_unknowns.unknowns.iter().find(|u| u.index == none.index).unwrap();
    let declared_none = xml.matches("dependencies=\"\"").count();
    let written_none = round_trip(&xml).matches("dependencies=\"\"").count();
    eprintln!(
        "output index {}: Outputs (dependencies=\"\") {:?}, InitialUnknowns (absent) {:?}; \
         dependencies=\"\" declared {declared_none}, written back {written_none}",
        none.index, none.dependencies, all.dependencies
    );
    assert!(xml.contains(&format!("<Unknown index=\"{}\" dependencies=\"\"/>", none.index)));
    assert!(xml.contains(&format!("<Unknown index=\"{}\"/>", all.index)));
    assert_eq!(none.dependencies, all.dependencies, "fmi-schema now tells them apart");
    assert!(declared_none > 0);
    assert_eq!(written_none, 0, "fmi-schema now writes dependencies=\"\": update the README");
}

#[test]
fn schema_errors_carry_no_line_or_position_only_syntax_errors_do() {
    let xml = original_xml(&import("Catenary"));
    let line_of = |needle: &str| xml[..xml.find(needle).unwrap()].matches('\n').count() + 1;
    let message_for = |needle: &str, replacement: &str| {
        let broken = xml.replacen(needle, replacement, 1);
        let err = <Fmi2ModelDescription as FmiModelDescription>::deserialize(&broken)
            .expect_err("an error");
        let message = err.to_string();
        eprintln!("line {}: {replacement:?} -> {message:?}", line_of(needle));
        (line_of(needle), message)
    };
    // A value that is not a number, an attribute FMI 2.0 does not have, a misspelt closing
    // tag: no line, no column, no variable name (only the element type, at best).
    for (needle, replacement) in [
        ("valueReference=\"3\"", "valueReference=\"three\""),
        ("causality=\"parameter\"", "causality=\"parameter\" colour=\"red\""),
        ("</ModelVariables>", "</ModelVariable>"),
    ] {
        let (line, message) = message_for(needle, replacement);
        assert!(!message.contains(&line.to_string()), "now with a position: {message}");
    }
    // A syntax error (an unquoted attribute value) is xmlparser's, which has a line:column.
    let (line, message) = message_for("valueReference=\"3\"", "valueReference=3");
    assert!(message.contains(&format!(" {line}:")), "{message}");
}

/// A Co-Simulation FMU whose fmi2DoStep answers fmi2Pending: tests/fixtures/crashing_fmu.c
/// built with `define`, packaged with a modelDescription.xml into `dir`/Pending.fmu.
fn pending_fmu(dir: &Path, define: &str) -> std::path::PathBuf {
    let so = dir.join("Pending.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O0", define, "-o"])
        .arg(&so)
        .arg(repository_root().join("tests/fixtures/crashing_fmu.c"))
        .status();
    assert!(matches!(built, Ok(s) if s.success()), "building the probe FMU with {cc}: {built:?}");
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Pending" guid="{2}" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Pending" canRunAsynchronuously="true"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs><InitialUnknowns><Unknown index="1"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>"#;
    let fmu = dir.join("Pending.fmu");
    let mut w = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    w.start_file("modelDescription.xml", options).unwrap();
    w.write_all(xml.as_bytes()).unwrap();
    w.start_file("binaries/linux64/Pending.so", options).unwrap();
    w.write_all(&std::fs::read(&so).unwrap()).unwrap();
    w.finish().unwrap();
    fmu
}

/// Imports the probe FMU, initializes it and calls fmi2DoStep once through rust-fmi.
fn step_pending(fmu: &Path) -> String {
    let import: Fmi2Import = fmi::import::from_path(fmu).unwrap();
    let mut inst = import.instantiate_cs("probe", false, true).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let outcome =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| inst.do_step(0.0, 0.1, true)));
    match outcome {
        Ok(result) => format!("returned {result:?}"),
        Err(payload) => format!(
            "panicked: {}",
            payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        ),
    }
}

#[cfg(target_os = "linux")]
#[test]
fn fmi2_pending_from_do_step_panics_in_rust_fmi() {
    let dir = tempfile::tempdir().unwrap();
    let outcome = step_pending(&pending_fmu(dir.path(), "-DACTCCS_DOSTEP_PENDING"));
    eprintln!("fmi2DoStep -> fmi2Pending: rust-fmi {outcome}");
    // Measured: Fmi2Status -> Result maps status 5 to unreachable!("Invalid status"), so
    // CoSimulation::do_step panics instead of returning Fmi2Res::Pending, which it documents.
    assert!(outcome.starts_with("panicked") && outcome.contains("Invalid status"), "{outcome}");
}

/// Run by the test below in a child process (the abort would end the test binary).
#[cfg(target_os = "linux")]
#[test]
fn child_logs_pending_through_rust_fmis_logger() {
    let Some(dir) = std::env::var_os("ACTCCS_PROBE_LOGGER_CHILD") else { return };
    let outcome = step_pending(&pending_fmu(Path::new(&dir), "-DACTCCS_DOSTEP_LOGS_PENDING"));
    println!("not aborted: rust-fmi {outcome}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_log_message_with_status_fmi2_pending_aborts_the_process() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    // Through sh for `ulimit -c 0`: the abort leaves no core file behind.
    let child = Command::new("sh")
        .args(["-c", "ulimit -c 0; exec \"$0\" \"$@\""])
        .arg(std::env::current_exe().unwrap())
        .args(["--exact", "child_logs_pending_through_rust_fmis_logger", "--nocapture"])
        .env("ACTCCS_PROBE_LOGGER_CHILD", dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&child.stderr);
    let last =
        stderr.lines().filter(|l| !l.trim().is_empty()).take(3).collect::<Vec<_>>().join(" | ");
    eprintln!("logger called with fmi2Pending: {} ({last})", child.status);
    // Measured: fmi-sys's logger callback hits unreachable!("Pending status is not allowed in
    // logger") inside an extern "C" function, which cannot unwind: the process aborts.
    assert_eq!(child.status.signal(), Some(6), "{}\n{stderr}", child.status);
    assert!(stderr.contains("Pending status is not allowed in logger"), "{stderr}");
}
