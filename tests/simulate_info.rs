//! `actccs simulate` and `actccs info` as an FMPy user expects them (issue 26 item 2): the
//! output file named after the modelIdentifier and choosable, a plot, the FMU's own messages
//! when it refuses to instantiate, every FMI call with `--fmi-logging`, what `fmpy info` prints,
//! and "checking FMI 3.0 is not supported yet" from check. Needs `cargo build --release` first.

use std::path::Path;
use std::process::Command;

mod common;
use common::{fmu_path, rewrite};

fn actccs(cwd: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_actccs")).current_dir(cwd).args(args).output();
    let out = out.unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The Pantograph under a modelName with spaces (its modelIdentifier stays "Pantograph").
fn renamed(dir: &Path) -> std::path::PathBuf {
    rewrite(&fmu_path("Pantograph"), dir, "renamed.fmu", |xml| {
        xml.replacen("modelName=\"Pantograph\"", "modelName=\"Van der Pol oscillator\"", 1)
    })
}

#[test]
fn the_default_csv_is_named_after_the_model_identifier_and_output_file_chooses_another() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = renamed(tmp.path());
    let fmu = fmu.to_str().unwrap();
    let (code, stdout, stderr) = actccs(tmp.path(), &["simulate", fmu, "--stop-time", "0.01"]);
    assert_eq!(code, Some(0), "{stderr}");
    let default = tmp.path().join("actccs-out/Pantograph/Pantograph_out.csv");
    assert!(default.is_file(), "{stdout}");
    assert!(stdout.contains("wrote actccs-out/Pantograph/Pantograph_out.csv ("), "{stdout}");
    assert!(!tmp.path().join("actccs-out/Van der Pol oscillator").exists());

    let (code, stdout, stderr) = actccs(
        tmp.path(),
        &["simulate", fmu, "--stop-time", "0.01", "--output-file", "results/run 1.csv"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    let chosen = tmp.path().join("results/run 1.csv");
    assert_eq!(std::fs::read(&chosen).unwrap(), std::fs::read(&default).unwrap());
    assert!(stdout.contains("wrote results/run 1.csv ("), "{stdout}");
}

#[test]
fn plot_writes_a_png_of_the_recorded_variables() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fmu_path("Pantograph");
    let (code, stdout, stderr) = actccs(
        tmp.path(),
        &["simulate", fmu.to_str().unwrap(), "--stop-time", "0.05", "--plot", "p/run.png"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("plotted p/run.png"), "{stdout}");
    let png = std::fs::read(tmp.path().join("p/run.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 10_000, "{}", png.len());
}

#[test]
/// A GUID that is not the binary's: fmi2Instantiate refuses, and the error quotes what the FMU
/// logged about it (simulate instantiates again with logging on to hear it).
fn a_refused_instantiation_shows_the_fmus_own_messages() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = rewrite(&fmu_path("Pantograph"), tmp.path(), "badguid.fmu", |xml| {
        let at = xml.find("guid=\"{").unwrap() + 7;
        let mut xml = xml;
        xml.replace_range(at..at + 8, "00000000");
        xml
    });
    let (code, _, stderr) = actccs(tmp.path(), &["simulate", fmu.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("fmi2Instantiate") && stderr.contains("fmuGUID"),
        "the FMU's own message is missing: {stderr}"
    );
    assert!(!stderr.contains("without logging a reason"), "{stderr}");
}

#[test]
fn debug_logging_runs_with_every_category_on() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fmu_path("Pantograph");
    let (code, stdout, stderr) = actccs(
        tmp.path(),
        &["simulate", fmu.to_str().unwrap(), "--stop-time", "0.01", "--debug-logging"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("completed at t = 0.01 s"), "{stdout}");
}

#[test]
/// `--fmi-logging` prints each call as FMPy's fmiCallLogger does (fmpy/fmi1.py
/// `_log_fmi_args`): `fmi2GetReal(c=0x…, vr=[…], nvr=n, value=[…]) -> OK`, with FMPy's names
/// for the arguments and, for a getter, the values it returned.
fn fmi_logging_prints_every_call_with_its_arguments_as_fmpy_does() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fmu_path("Pantograph");
    let args = ["simulate", fmu.to_str().unwrap(), "--stop-time", "0.01", "--step", "0.001"];
    let (code, _, quiet) = actccs(tmp.path(), &args);
    assert_eq!(code, Some(0), "{quiet}");
    assert!(!quiet.contains("[FMI]"), "no call log without --fmi-logging: {quiet}");

    let (code, _, stderr) = actccs(tmp.path(), &[&args[..], &["--fmi-logging"]].concat());
    assert_eq!(code, Some(0), "{stderr}");
    let calls: Vec<&str> = stderr.lines().filter_map(|l| l.strip_prefix("[FMI] ")).collect();
    let all = calls.join("\n");
    let position = |function: &str| {
        calls
            .iter()
            .position(|l| l.starts_with(&format!("{function}(")) && l.ends_with(") -> OK"))
            .unwrap_or_else(|| panic!("no successful {function} in the call log:\n{all}"))
    };
    // The FMI 2.0 order of a co-simulation, each call with its status.
    assert!(position("fmi2SetupExperiment") < position("fmi2EnterInitializationMode"));
    assert!(position("fmi2EnterInitializationMode") < position("fmi2ExitInitializationMode"));
    assert!(position("fmi2ExitInitializationMode") < position("fmi2DoStep"));
    // One instance, one address, named as FMPy names it.
    let c = calls[0].split_once("(c=0x").and_then(|(_, r)| r.split([',', ')']).next()).unwrap();
    assert!(u64::from_str_radix(c, 16).unwrap() != 0, "{}", calls[0]);
    assert!(calls.iter().all(|l| l.contains(&format!("(c=0x{c}"))), "{all}");
    assert!(calls.contains(&format!("fmi2EnterInitializationMode(c=0x{c}) -> OK").as_str()));
    assert!(
        calls.contains(
            &format!(
                "fmi2SetupExperiment(c=0x{c}, toleranceDefined=0, tolerance=0.0, \
                 startTime=0.0, stopTimeDefined=1, stopTime=0.01) -> OK"
            )
            .as_str()
        ),
        "{all}"
    );
    // Every step with its communication point and size, in Python's notation.
    let steps: Vec<&&str> = calls.iter().filter(|l| l.starts_with("fmi2DoStep(")).collect();
    assert_eq!(steps.len(), 10, "{all}");
    for (k, step) in steps.iter().enumerate() {
        // The communication points 0, 0.001, …, 0.009 s, each the double nearest to it.
        let t = if k == 0 { "0.0".to_string() } else { format!("0.00{k}") };
        assert_eq!(
            **step,
            format!(
                "fmi2DoStep(c=0x{c}, currentCommunicationPoint={t}, communicationStepSize=0.001, \
                 noSetFMUStatePriorToCurrentPoint=0) -> OK"
            )
        );
    }
    // A getter with the value references it asked for, their count and the values it gave.
    let get = calls.iter().find(|l| l.starts_with("fmi2GetReal(")).expect("an fmi2GetReal");
    let (_, rest) = get.split_once(", vr=[").unwrap();
    let (vrs, rest) = rest.split_once("], nvr=").unwrap();
    let (nvr, rest) = rest.split_once(", value=[").unwrap();
    let (values, status) = rest.split_once("])").unwrap();
    assert_eq!(status, " -> OK", "{get}");
    let n = vrs.split(", ").count();
    assert_eq!(nvr.parse::<usize>().unwrap(), n, "{get}");
    assert_eq!(values.split(", ").filter(|v| v.parse::<f64>().is_ok()).count(), n, "{get}");
}

#[test]
fn info_prints_what_fmpy_info_prints() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = renamed(tmp.path());
    let fmu = fmu.to_str().unwrap();
    let (code, text, stderr) = actccs(tmp.path(), &["info", fmu]);
    assert_eq!(code, Some(0), "{stderr}");
    for line in [
        "Model Info",
        "  FMI Version        2.0",
        // FMPy's order; the Pantograph declares both interfaces (issue 25).
        "  FMI Type           Model Exchange, Co-Simulation",
        "  Model Name         Van der Pol oscillator",
        &format!("  Platforms          {}", actccs::import::fmu::platform().0),
        "Default Experiment",
        "Variables (input, output)",
    ] {
        assert!(text.lines().any(|l| l == line), "no line {line:?} in\n{text}");
    }
    let header = text.lines().find(|l| l.starts_with("Name ")).unwrap();
    for column in ["Causality", "Type", "Start Value", "Unit", "Description"] {
        assert!(header.contains(column), "{header}");
    }
    // Only inputs and outputs by default; --all lists the parameters too.
    assert!(text.lines().any(|l| l.starts_with("z_head ") && l.contains(" output ")), "{text}");
    assert!(text.lines().any(|l| l.starts_with("K_wire ") && l.contains(" 3000.0 N/m ")), "{text}");
    assert!(!text.contains(" parameter "), "{text}");
    let (_, all, _) = actccs(tmp.path(), &["info", fmu, "--all"]);
    assert!(all.contains(" parameter ") && all.contains("Variables (all)"), "{all}");

    let (code, json, _) = actccs(tmp.path(), &["info", fmu, "--json"]);
    assert_eq!(code, Some(0));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["fmi_version"], "2.0");
    assert_eq!(v["kinds"], serde_json::json!(["Model Exchange", "Co-Simulation"]));
    assert_eq!(v["model_name"], "Van der Pol oscillator");
    let vars = v["variables"].as_array().unwrap();
    let k = vars.iter().find(|x| x["name"] == "K_wire").unwrap();
    assert_eq!(
        (&k["causality"], &k["type"], &k["start"], &k["unit"]),
        (&"input".into(), &"Real".into(), &"3000.0".into(), &"N/m".into())
    );
    assert!(v["default_experiment"].as_array().unwrap().iter().any(|p| p[0] == "stopTime"));
}

#[test]
/// An FMI 2.0 description relabelled fmiVersion="3.0": `check` checks it against FMI 3.0's
/// rules (since issue 24) and names what FMI 3.0 wants instead, with the section.
fn a_relabelled_fmi2_description_fails_check_against_fmi3() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = rewrite(&fmu_path("Pantograph"), tmp.path(), "fmi3.fmu", |xml| {
        xml.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1)
    });
    let fmu = fmu.to_str().unwrap();
    let (code, stdout, stderr) = actccs(tmp.path(), &["check", fmu]);
    assert_eq!(code, Some(1), "{stdout}{stderr}");
    assert!(
        stdout.contains(
            "FAIL md.attributes: <fmiModelDescription> has no instantiationToken; guid is FMI \
             2.0's attribute; FMI 3.0 names it instantiationToken [FMI 3.0 §2.4.1"
        ),
        "{stdout}"
    );
    assert!(stdout.contains("FAIL md.independent: 0 independent variables"), "{stdout}");
    // simulate reads it as FMI 3.0 (an FMI 2.0 description under fmiVersion="3.0" is not a
    // valid FMI 3.0 one): the FMI 3.0 reader's error, not findings or an FMI 2.0 import.
    let (code, _, stderr) = actccs(tmp.path(), &["simulate", fmu]);
    assert!(code.is_some_and(|c| c != 0), "{stderr}");
    assert!(stderr.contains("<ScalarVariable> is not an FMI 3.0 variable type"), "{stderr}");
    // check wrote its report (actccs-out/check/); simulate wrote nothing.
    assert!(tmp.path().join("actccs-out/check/Pantograph.md").is_file());
    assert!(!tmp.path().join("actccs-out/Pantograph").exists());
}

#[test]
/// `--show-plot` where there is no viewer (no xdg-open on PATH): the PNG is written, and the
/// message says where it is.
fn show_plot_without_a_viewer_says_where_the_png_is() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fmu_path("Pantograph");
    let out = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .current_dir(tmp.path())
        .env("PATH", tmp.path().join("no-such-dir"))
        .args(["simulate", fmu.to_str().unwrap(), "--stop-time", "0.02", "--show-plot"])
        .output()
        .unwrap();
    let (stdout, stderr) =
        (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let png = "actccs-out/Pantograph/Pantograph_out.png";
    assert!(stdout.contains(&format!("plotted {png}")), "{stdout}");
    assert!(tmp.path().join(png).is_file());
    assert!(
        stderr.contains(&format!("cannot show {png} (xdg-open: "))
            && stderr.trim_end().ends_with("): open it yourself"),
        "{stderr}"
    );
}

#[test]
fn info_names_the_file_that_is_not_an_fmu() {
    let tmp = tempfile::tempdir().unwrap();
    let text = tmp.path().join("notes.fmu");
    std::fs::write(&text, "not a zip").unwrap();
    let (code, _, stderr) = actccs(tmp.path(), &["info", text.to_str().unwrap()]);
    assert_eq!(code, Some(2));
    assert!(stderr.starts_with(&format!("error: {}: not a zip archive: ", text.display())));

    let empty = tmp.path().join("empty.fmu");
    zip::ZipWriter::new(std::fs::File::create(&empty).unwrap()).finish().unwrap();
    let (code, _, stderr) = actccs(tmp.path(), &["info", empty.to_str().unwrap()]);
    assert_eq!(code, Some(2));
    assert_eq!(
        stderr.trim(),
        format!("error: {}: no modelDescription.xml at the root: not an FMU", empty.display())
    );
}

#[test]
/// What `simulate` says to a wrong `--input` CSV or `--set`: the file and the column at fault,
/// before any FMI call (exit 1 for the input, 2 for the usage error), and nothing written.
fn simulate_names_the_input_column_at_fault() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = fmu_path("Pantograph");
    let fmu = fmu.to_str().unwrap();
    let out = tmp.path().join("out");
    let out = out.to_str().unwrap();
    for (columns, message) in [
        ("time,nope", "column 'nope': Pantograph has no such variable"),
        ("time,h_head", "column 'h_head': an output Real, not an input"),
    ] {
        let csv = tmp.path().join("in.csv");
        std::fs::write(&csv, format!("{columns}\n0,1\n")).unwrap();
        let csv = csv.to_str().unwrap();
        let (code, _, stderr) =
            actccs(tmp.path(), &["simulate", fmu, "--input", csv, "--out", out]);
        assert_eq!(code, Some(1), "{stderr}");
        assert_eq!(stderr.trim_end(), format!("error: {csv}: {message}"));
    }
    let (code, _, stderr) = actccs(tmp.path(), &["simulate", fmu, "--set", "nope", "--out", out]);
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(stderr.trim_end(), "error: --set nope: expected NAME=VALUE");
    assert!(!Path::new(out).join("Pantograph_out.csv").exists());
}
