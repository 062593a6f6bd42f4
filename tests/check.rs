//! `actccs check` (cosim/src/check) on our four FMUs, on deliberately broken copies of one, and
//! on a C FMU that crashes in fmi2DoStep. Needs target/fmu/*.fmu: `cargo build --release` first.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use actccs::check::{check, Options, Outcome, Report};

mod common;
use common::{c_fmu, fmu_path, rewrite};

fn options(start_values: &[&str]) -> Options {
    Options {
        child_exe: Some(PathBuf::from(env!("CARGO_BIN_EXE_actccs"))),
        timeout: Duration::from_secs(60),
        start_values: start_values.iter().map(|s| s.to_string()).collect(),
        fmi_type: None,
    }
}

fn failed_ids(report: &Report) -> BTreeSet<String> {
    report.failures().iter().map(|f| f.id.clone()).collect()
}

#[test]
/// With their own defaults, the Pantograph included (its inputs start as a static wire at a
/// support, issue 13), no --set needed.
fn our_four_fmus_pass_every_check() {
    for id in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        let report = check(&fmu_path(id), &options(&[]));
        assert!(report.passed(), "{id}:\n{}", report.markdown());
        assert_eq!(report.count(Outcome::Skip), 0, "{id}:\n{}", report.markdown());
        // Every group ran: the state checks including the Error state, and FMU states.
        for must in [
            "md.start",
            "binary.symbols",
            "lifecycle.reset-repeat",
            "illegal.StepComplete",
            "illegal.Error",
            "fmustate.other-instance",
        ] {
            assert_eq!(report.get(must).map(|f| f.outcome), Some(Outcome::Pass), "{id} {must}");
        }
        assert_eq!(report.model, id);
        assert!(report.markdown().lines().filter(|l| l.starts_with("| ")).count() > 35);
    }
}

fn replace_once(xml: String, from: &str, to: &str) -> String {
    assert_eq!(xml.matches(from).count(), 1, "{from}");
    xml.replacen(from, to, 1)
}

/// The three description defects: a duplicate name, a start on a calculated output, a unit
/// that is not defined.
fn break_description(xml: String) -> String {
    let xml = replace_once(xml, r#"name="k_max""#, r#"name="k_min""#);
    let xml = replace_once(
        xml,
        "description=\"Force of the wire on the head\" causality=\"output\" variability=\"continuous\" initial=\"calculated\">\n      <Real unit=\"N\"/>",
        "description=\"Force of the wire on the head\" causality=\"output\" variability=\"continuous\" initial=\"calculated\">\n      <Real unit=\"N\" start=\"1.0\"/>",
    );
    replace_once(
        xml,
        r#"<Real unit="kg/m" min="1e-300" start="0.95"/>"#,
        r#"<Real unit="furlong" min="1e-300" start="0.95"/>"#,
    )
}

fn break_guid(xml: String) -> String {
    let at = xml.find("guid=\"{").unwrap() + 7;
    let mut xml = xml;
    xml.replace_range(at..at + 8, "00000000");
    xml
}

#[test]
fn a_broken_fmu_gets_exactly_its_failures() {
    let tmp = tempfile::tempdir().unwrap();
    let source = fmu_path("Catenary");

    // The three description defects alone: the dynamic checks still run and pass.
    let bad = rewrite(&source, tmp.path(), "BadDescription.fmu", break_description);
    let report = check(&bad, &options(&[]));
    assert_eq!(
        failed_ids(&report),
        BTreeSet::from(["md.unique-names".into(), "md.start".into(), "md.units".into()]),
        "{}",
        report.markdown()
    );
    let detail = |id: &str| report.get(id).unwrap().detail.clone();
    assert!(
        detail("md.unique-names").contains("\"k_min\" is declared twice"),
        "{}",
        detail("md.unique-names")
    );
    assert!(
        detail("md.start").contains("\"F_applied\"")
            && detail("md.start").contains("initial=\"calculated\""),
        "{}",
        detail("md.start")
    );
    assert!(detail("md.units").contains("\"furlong\" of \"rho\""), "{}", detail("md.units"));
    assert_eq!(report.get("illegal.Error").unwrap().outcome, Outcome::Pass);

    // Plus a GUID that is not the binary's: fmi2Instantiate refuses, the rest is skipped.
    let bad = rewrite(&source, tmp.path(), "BadAll.fmu", |xml| break_guid(break_description(xml)));
    let report = check(&bad, &options(&[]));
    assert_eq!(
        failed_ids(&report),
        BTreeSet::from([
            "md.unique-names".into(),
            "md.start".into(),
            "md.units".into(),
            "lifecycle.instantiate".into(),
            // The Catenary declares Model Exchange too: its side is refused alike.
            "me.lifecycle.instantiate".into()
        ]),
        "{}",
        report.markdown()
    );
    let instantiate = report.get("lifecycle.instantiate").unwrap();
    assert!(
        instantiate.detail.contains("fmuGUID") && instantiate.detail.contains("does not match"),
        "{}",
        instantiate.detail
    );
    for id in ["lifecycle.run", "illegal.Instantiated", "fmustate.get-set"] {
        assert_eq!(report.get(id).unwrap().outcome, Outcome::Skip, "{id}");
    }
    assert!(!report.passed());
}

#[test]
fn the_command_line_writes_the_report_and_fails_on_a_failure() {
    let tmp = tempfile::tempdir().unwrap();
    let exe = env!("CARGO_BIN_EXE_actccs");
    let md = tmp.path().join("Catenary.md");
    let ok = std::process::Command::new(exe)
        .arg("check")
        .arg(fmu_path("Catenary"))
        .arg("--report")
        .arg(&md)
        .output()
        .unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stdout));
    let text = std::fs::read_to_string(&md).unwrap();
    assert!(text.contains("**PASS**") && text.contains("| illegal.Error | pass |"), "{text}");

    let bad = rewrite(&fmu_path("Catenary"), tmp.path(), "Bad.fmu", break_description);
    let out = std::process::Command::new(exe)
        .current_dir(tmp.path())
        .arg("check")
        .arg(&bad)
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let fails: Vec<&str> = json[0]["findings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["outcome"] == "fail")
        .map(|f| f["id"].as_str().unwrap())
        .collect();
    assert_eq!(fails, ["md.unique-names", "md.start", "md.units"]);
    // The default report path: ./actccs-out/check/<model>.md.
    assert!(tmp.path().join("actccs-out/check/Catenary.md").is_file());
}

#[test]
fn a_crashing_fmu_is_a_finding_not_a_crash_of_the_checker() {
    let tmp = tempfile::tempdir().unwrap();
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Crashing" guid="{1}" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Crashing" canGetAndSetFMUstate="false"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2"/></Outputs><InitialUnknowns><Unknown index="2"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>"#;
    let fmu = c_fmu(tmp.path(), "crashing_fmu.c", "Crashing", xml);

    let report = check(&fmu, &options(&[]));
    let run = report.get("lifecycle.run").unwrap();
    assert_eq!(run.outcome, Outcome::Fail, "{}", report.markdown());
    assert!(
        run.detail.contains("SIGSEGV") && run.detail.contains("in fmi2DoStep"),
        "{}",
        run.detail
    );
    assert_eq!(report.get("lifecycle.reset-repeat").unwrap().outcome, Outcome::Skip);
    // The checker went on: the static checks passed, the FMU accepts calls it must refuse.
    assert_eq!(report.get("md.outputs").unwrap().outcome, Outcome::Pass);
    assert_eq!(report.get("binary.symbols").unwrap().outcome, Outcome::Pass);
    // The illegal fmi2DoStep in Instantiated crashes too; the calls it wrongly accepted before
    // are kept in the finding.
    let illegal = report.get("illegal.Instantiated").unwrap();
    assert_eq!(illegal.outcome, Outcome::Fail);
    assert!(
        illegal.detail.contains("SIGSEGV") && illegal.detail.contains("in fmi2DoStep"),
        "{}",
        illegal.detail
    );
    assert!(illegal.detail.contains("fmi2Terminate returned fmi2OK"), "{}", illegal.detail);
    let step_complete = report.get("illegal.StepComplete").unwrap();
    assert!(
        // Accepting an illegal call is a strictness point (a warning), not an error.
        step_complete.outcome == Outcome::Warn
            && step_complete.detail.contains("fmi2EnterInitializationMode returned fmi2OK"),
        "{}",
        step_complete.detail
    );
    assert_eq!(report.get("fmustate.get-set").unwrap().outcome, Outcome::Skip);
}

#[test]
fn usage_errors_exit_2_not_as_a_failing_fmu() {
    let fmu = fmu_path("Pantograph");
    let path = fmu.display().to_string();
    let no_variable = format!("error: --set nope=1: {path} has no variable named 'nope'");
    for (args, message) in [
        (&["--set", "nope"][..], "error: --set nope: expected NAME=VALUE"),
        (&["--set", "K_wire=abc"], "error: --set K_wire=abc: 'abc' is not a valid Real for K_wire"),
        (&["--set", "nope=1"], no_variable.as_str()),
        (&["--timeout", "0"], "error: --timeout 0: an FMI call needs at least 1 s"),
        (
            &[path.as_str(), "--report", "r.md"],
            "error: --report takes one FMU; with several, each report goes to \
             ./actccs-out/check/<model>.md",
        ),
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_actccs"))
            .arg("check")
            .arg(&fmu)
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end(), message, "{args:?}");
        // Nothing was checked: no FAIL lines.
        assert!(!String::from_utf8_lossy(&out.stdout).contains("FAIL"), "{args:?}");
    }
}

/// A modelDescription of `n` variables (half parameters, half outputs) in an FMU with no binary.
fn large_description(dir: &Path, n: usize) -> PathBuf {
    use std::fmt::Write as _;
    let mut xml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"Big\" guid=\"{b}\">\n  <CoSimulation modelIdentifier=\"Big\"/>\n  <ModelVariables>\n",
    );
    for i in 0..n {
        if i % 2 == 0 {
            let _ = writeln!(xml, "    <ScalarVariable name=\"p{i}\" valueReference=\"{i}\" causality=\"parameter\" variability=\"fixed\">\n      <Real start=\"1\"/>\n    </ScalarVariable>");
        } else {
            let _ = writeln!(xml, "    <ScalarVariable name=\"y{i}\" valueReference=\"{i}\" causality=\"output\">\n      <Real/>\n    </ScalarVariable>");
        }
    }
    xml.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for i in (1..n).step_by(2) {
        let _ = writeln!(xml, "      <Unknown index=\"{}\" dependencies=\"\"/>", i + 1);
    }
    xml.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in (1..n).step_by(2) {
        let _ = writeln!(xml, "      <Unknown index=\"{}\" dependencies=\"\"/>", i + 1);
    }
    xml.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    let path = dir.join("Big.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    zip.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    zip.write_all(xml.as_bytes()).unwrap();
    zip.finish().unwrap();
    path
}

#[test]
fn a_large_model_description_checks_in_linear_time() {
    // 100,000 variables: the rules and line numbers are one pass each (measured: 200,000
    // variables, 36 MB, in about 6 s on the 2-core CI machine; counting lines from the start
    // for every element took minutes for 20,000).
    let dir = tempfile::tempdir().unwrap();
    let fmu = large_description(dir.path(), 100_000);
    let started = std::time::Instant::now();
    let report = check(&fmu, &options(&[]));
    let elapsed = started.elapsed();
    // The rules ran (only the missing binary fails) and took seconds, not minutes.
    assert_eq!(
        failed_ids(&report),
        BTreeSet::from(["binary.present".to_string()]),
        "{}",
        report.markdown()
    );
    assert!(elapsed < Duration::from_secs(60), "{elapsed:?}");
}

#[test]
/// A state the FMU cannot be brought into is a skip with the reason, never a FAIL: the Catenary
/// given a `line` it refuses at fmi2ExitInitializationMode never reaches StepComplete or
/// Terminated. The one FAIL is lifecycle.run, quoting what the FMU logged.
fn states_the_fmu_cannot_be_brought_into_are_skipped_with_the_reason() {
    let report = check(&fmu_path("Catenary"), &options(&["line=not a layout"]));
    let md = report.markdown();
    // The Co-Simulation side and the Model Exchange one (the Catenary declares both).
    let runs = ["lifecycle.run", "me.lifecycle.run"];
    assert_eq!(failed_ids(&report), BTreeSet::from(runs.map(String::from)), "{md}");
    for id in runs {
        let run = report.get(id).unwrap();
        assert!(run.detail.contains("line"), "{id}: {}", run.detail);
    }
    for id in [
        "illegal.StepComplete",
        "illegal.Terminated",
        "fmustate.get-set",
        "fmustate.serialize",
        "fmustate.corrupted",
    ] {
        let f = report.get(id).unwrap_or_else(|| panic!("{id} missing:\n{md}"));
        assert_eq!(f.outcome, Outcome::Skip, "{id}: {}", f.detail);
        assert!(f.detail.contains("cannot bring the FMU into"), "{id}: {}", f.detail);
    }
    // The states before initialization are reached and checked as usual.
    for id in ["illegal.Instantiated", "illegal.InitializationMode", "illegal.Error"] {
        assert_eq!(report.get(id).map(|f| f.outcome), Some(Outcome::Pass), "{id}:\n{md}");
    }
}

#[test]
fn an_entry_that_aliases_another_once_normalized_is_reported() {
    // Catenary.fmu with a second description at "./modelDescription.xml" (issue 20): unpacked,
    // the later would replace the first.
    let tmp = tempfile::tempdir().unwrap();
    let copy = rewrite(&fmu_path("Catenary"), tmp.path(), "Copy.fmu", |x| x);
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&copy).unwrap()).unwrap();
    let aliased = tmp.path().join("Aliased.fmu");
    let mut w = zip::ZipWriter::new(std::fs::File::create(&aliased).unwrap());
    for i in 0..zip.len() {
        w.raw_copy_file(zip.by_index_raw(i).unwrap()).unwrap();
    }
    w.start_file("./modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    w.write_all(b"<fmiModelDescription/>").unwrap();
    w.finish().unwrap();
    let report = check(&aliased, &options(&[]));
    let paths = report.get("archive.paths").unwrap();
    assert_eq!(paths.outcome, Outcome::Fail, "{}", report.markdown());
    assert!(
        paths.detail.contains("\"modelDescription.xml\" and \"./modelDescription.xml\""),
        "{}",
        paths.detail
    );
    // The importer refuses it too, before anything is unpacked.
    let err = actccs::import::Fmu::open(&aliased).unwrap_err().to_string();
    assert!(err.contains("same path once normalized"), "{err}");
}
