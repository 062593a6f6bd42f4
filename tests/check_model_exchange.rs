//! `actccs check` on FMI 2.0 Model Exchange FMUs of another exporter: the C models of
//! tests/fixtures/me (built here) pass every Model Exchange check (the description rules, the
//! §3.2.3 state machine in every state the checker reaches, the event iteration and an
//! integration that meets their state, time and step events); broken variants get the finding
//! named: an illegal call that returns fmi2OK (-DLAX_STATE_MACHINE), an event iteration
//! without a fixed point (-DNEVER_CONVERGES), a Derivatives entry that names no derivative, a
//! state that is not a continuous Real. tests/python/test_check_model_exchange.py compares the
//! description verdicts with FMPy's validate_fmu.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use actccs::check::{check, Options, Outcome, Report};
use actccs::import::FmiType;

mod common;
use common::c_fmu_with;

const MODELS: [&str; 4] = ["BouncingBall", "Dahlquist", "Stair", "VanDerPol"];

fn xml(id: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/me/{id}.xml")),
    )
    .unwrap()
}

fn me_fmu(dir: &Path, id: &str, xml: &str, flags: &[&str]) -> PathBuf {
    c_fmu_with(dir, &format!("me/{id}.c"), id, xml, flags)
}

fn options(start_values: &[&str], fmi_type: Option<FmiType>) -> Options {
    Options {
        child_exe: Some(PathBuf::from(env!("CARGO_BIN_EXE_actccs"))),
        timeout: Duration::from_secs(60),
        start_values: start_values.iter().map(|s| s.to_string()).collect(),
        fmi_type,
    }
}

fn finding<'r>(report: &'r Report, id: &str) -> &'r actccs::check::Finding {
    report.get(id).unwrap_or_else(|| panic!("no {id} in {}", report.markdown()))
}

fn outcome(report: &Report, id: &str) -> Outcome {
    finding(report, id).outcome
}

#[test]
fn the_c_model_exchange_fixtures_pass_every_model_exchange_check() {
    let tmp = tempfile::tempdir().unwrap();
    for id in MODELS {
        let fmu = me_fmu(tmp.path(), id, &xml(id), &[]);
        let report = check(&fmu, &options(&[], None));
        let md = report.markdown();
        assert!(report.passed_with(true), "{id}: {md}");
        assert_eq!(report.interfaces, "Model Exchange", "{id}");
        // No Co-Simulation group runs on a Model-Exchange-only FMU.
        assert!(report.get("lifecycle.run").is_none(), "{id}: {md}");
        for check in [
            "me.md.interface",
            "me.md.event-indicators",
            "me.md.states",
            "me.binary.symbols",
            "me.lifecycle.run",
            "me.lifecycle.reset-repeat",
            "me.lifecycle.two-instances",
            "me.lifecycle.free",
            "me.events.initial",
            "me.events.integration",
            "me.illegal.Instantiated",
            "me.illegal.InitializationMode",
            "me.illegal.EventMode",
            "me.illegal.ContinuousTimeMode",
            "me.illegal.Terminated",
        ] {
            assert_eq!(outcome(&report, check), Outcome::Pass, "{id} {check}: {md}");
            assert!(finding(&report, check).section.starts_with("FMI 2.0 §"), "{id} {check}");
        }
        assert!(finding(&report, "me.illegal.EventMode").section.contains("§3.2.3"));
        // The fixtures cannot be driven into fmi2Error by legal means: a skip with the reason.
        assert_eq!(outcome(&report, "me.illegal.Error"), Outcome::Skip, "{id}: {md}");
        assert!(finding(&report, "me.illegal.Error").detail.contains("no legal way"), "{md}");
    }
}

/// The integration meets the events each model raises (counted in the finding).
#[test]
fn the_integration_meets_state_time_and_step_events() {
    let tmp = tempfile::tempdir().unwrap();
    let events = |id: &str, set: &[&str]| {
        let fmu = me_fmu(tmp.path(), id, &xml(id), &[]);
        let report = check(&fmu, &options(set, Some(FmiType::ModelExchange)));
        let f = finding(&report, "me.events.integration").clone();
        assert_eq!(f.outcome, Outcome::Pass, "{id}: {}", report.markdown());
        f.detail
    };
    // "…: 9 state, 0 time and 0 step events, …": the number before `kind`.
    let count = |detail: &str, kind: &str| -> usize {
        let words: Vec<&str> = detail.split([' ', ',']).collect();
        words
            .windows(2)
            .find_map(|w| (w[1] == kind).then(|| w[0].parse().ok()).flatten())
            .unwrap_or_else(|| panic!("no count of {kind} events in {detail}"))
    };
    // The ball (h0 = 1, e = 0.7) hits the floor about 9 times within 3 s.
    let ball = events("BouncingBall", &[]);
    assert!(count(&ball, "state") >= 5, "{ball}");
    assert!(ball.contains("300 fmi2CompletedIntegratorStep calls"), "{ball}");
    // The stair steps at every whole second.
    let stair = events("Stair", &[]);
    assert!(count(&stair, "time") >= 9, "{stair}");
    // Dahlquist with reset_below asks for a step event whenever x falls below it.
    let dahlquist = events("Dahlquist", &["reset_below=0.5"]);
    assert!(count(&dahlquist, "step") >= 5, "{dahlquist}");
    assert_eq!(count(&events("Dahlquist", &[]), "step"), 0);
}

#[test]
fn an_illegal_call_that_succeeds_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "Dahlquist", &xml("Dahlquist"), &["-DLAX_STATE_MACHINE"]);
    let report = check(&fmu, &options(&[], None));
    let f = finding(&report, "me.illegal.ContinuousTimeMode");
    // A strictness point, as for Co-Simulation: the table says what a master may call.
    assert_eq!(f.outcome, Outcome::Warn, "{}", report.markdown());
    assert!(f.detail.contains("fmi2NewDiscreteStates returned fmi2OK"), "{}", f.detail);
    assert!(report.passed() && !report.passed_with(true));
    // The other states are not affected.
    assert_eq!(outcome(&report, "me.illegal.Terminated"), Outcome::Pass);
}

#[test]
fn an_event_iteration_without_a_fixed_point_fails() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "BouncingBall", &xml("BouncingBall"), &["-DNEVER_CONVERGES"]);
    let report = check(&fmu, &options(&[], None));
    let f = finding(&report, "me.events.initial");
    assert_eq!(f.outcome, Outcome::Fail, "{}", report.markdown());
    assert!(f.detail.contains("no fixed point"), "{}", f.detail);
    assert!(f.detail.contains("after 100 calls"), "{}", f.detail);
    assert_eq!(outcome(&report, "me.events.integration"), Outcome::Skip);
    assert_eq!(outcome(&report, "me.lifecycle.run"), Outcome::Fail);
    assert!(!report.passed());
}

#[test]
fn broken_derivatives_and_states_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    // Derivatives names the state x (index 1), which has no derivative attribute.
    let wrong_index = xml("Dahlquist")
        .replace("<Derivatives><Unknown index=\"2\"/>", "<Derivatives><Unknown index=\"1\"/>");
    assert_ne!(wrong_index, xml("Dahlquist"));
    let fmu = me_fmu(tmp.path(), "Dahlquist", &wrong_index, &[]);
    let report = check(&fmu, &options(&[], None));
    let f = finding(&report, "md.derivatives");
    assert_eq!(f.outcome, Outcome::Fail, "{}", report.markdown());
    assert!(f.detail.contains("\"x\"") && f.detail.contains("no valid derivative"), "{}", f.detail);

    // der(x) declared the derivative of the parameter k (index 3).
    let parameter_state = xml("Dahlquist").replace("derivative=\"1\"", "derivative=\"3\"");
    assert_ne!(parameter_state, xml("Dahlquist"));
    let fmu = me_fmu(tmp.path(), "Dahlquist", &parameter_state, &[]);
    let report = check(&fmu, &options(&[], None));
    let f = finding(&report, "me.md.states");
    assert_eq!(f.outcome, Outcome::Fail, "{}", report.markdown());
    assert!(
        f.detail.contains("\"k\"") && f.detail.contains("variability=\"fixed\""),
        "{}",
        f.detail
    );
    assert!(f.section.contains("§3.1"), "{}", f.section);

    // numberOfEventIndicators that is no unsigned integer.
    let bad_nz = xml("BouncingBall")
        .replace("numberOfEventIndicators=\"1\"", "numberOfEventIndicators=\"-1\"");
    let fmu = me_fmu(tmp.path(), "BouncingBall", &bad_nz, &[]);
    let report = check(&fmu, &options(&[], None));
    assert_eq!(outcome(&report, "me.md.event-indicators"), Outcome::Fail, "{}", report.markdown());
}

#[test]
fn fmi_type_chooses_the_interface_and_an_undeclared_one_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "Stair", &xml("Stair"), &[]);
    let report = check(&fmu, &options(&[], Some(FmiType::CoSimulation)));
    let f = finding(&report, "fmi-type");
    assert_eq!(f.outcome, Outcome::Fail);
    assert!(f.detail.contains("declares no <CoSimulation>"), "{}", f.detail);
    // The command line: the same, and the report's title names the interface.
    let out = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .args(["check", "--fmi-type", "model-exchange", "--report"])
        .arg(tmp.path().join("stair.md"))
        .arg(&fmu)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(tmp.path().join("stair.md")).unwrap();
    assert!(md.starts_with("# FMI 2.0 Model Exchange conformance: Stair"), "{md}");
    let out = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .args(["check", "--fmi-type", "model"])
        .arg(&fmu)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--fmi-type model: expected"));
}
