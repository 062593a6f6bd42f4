//! `actccs check` on FMUs as other exporters write them (tests/fixtures/strict_fmu.c, built at
//! test time): no failure the standard does not support, a hang on a value the checker chose
//! told apart from a hang, children that never outlive `check`, and the exit code that follows
//! the errors (`--strict`: the warnings too). Needs `cargo build --release` first.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use actccs::check::{check, Options, Outcome};

mod common;
use common::c_fmu;

/// strict_fmu.c's description: y = 2 u; `u_attributes` go on u's <Real> (e.g. a declared max).
fn strict_xml(u_attributes: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Strict" guid="{{7}}" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Strict"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0" {u_attributes}/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs><InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>"#
    )
}

fn strict_fmu(dir: &Path, u_attributes: &str) -> PathBuf {
    c_fmu(dir, "strict_fmu.c", "Strict", &strict_xml(u_attributes))
}

fn options(timeout: u64) -> Options {
    Options {
        child_exe: Some(PathBuf::from(env!("CARGO_BIN_EXE_actccs"))),
        timeout: Duration::from_secs(timeout),
        start_values: Vec::new(),
        fmi_type: None,
    }
}

fn actccs(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_actccs")).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
/// An FMU that answers fmi2Fatal to a getter with nvr = 0 (and loops on u = 1e308, a value it
/// does not declare legal): every check passes or is skipped with the reason, and the whole
/// check takes seconds. Before issue 26 the empty fmi2GetInteger read failed lifecycle.run and
/// every illegal.* check, and 1e308 on u hung the Error state for the whole timeout.
fn an_fmu_that_answers_an_empty_read_with_fatal_passes() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = strict_fmu(tmp.path(), "");
    let started = Instant::now();
    let report = check(&fmu, &options(10));
    let elapsed = started.elapsed();
    let md = report.markdown();
    assert!(report.passed(), "{md}");
    assert_eq!(report.count(Outcome::Warn), 0, "{md}");
    assert_eq!(report.get("lifecycle.run").unwrap().outcome, Outcome::Pass, "{md}");
    for state in ["Instantiated", "InitializationMode", "StepComplete", "Terminated"] {
        let f = report.get(&format!("illegal.{state}")).unwrap();
        assert_eq!(f.outcome, Outcome::Pass, "{state}: {}", f.detail);
    }
    // The getters and setters of types it has no variable of are named, not called.
    let detail = |id: &str| report.get(id).unwrap().detail.clone();
    assert!(
        detail("illegal.Instantiated").ends_with(
            "; not called, no variable to pass (nvr = 0): fmi2GetInteger, fmi2GetBoolean, \
             fmi2GetString"
        ),
        "{}",
        detail("illegal.Instantiated")
    );
    assert!(
        detail("illegal.Terminated").ends_with(
            "; not called, no variable to pass (nvr = 0): fmi2SetInteger, fmi2SetBoolean, \
             fmi2SetString"
        ),
        "{}",
        detail("illegal.Terminated")
    );
    // No legal value makes it fail: the Error state is skipped with the reason.
    let error = report.get("illegal.Error").unwrap();
    assert_eq!(error.outcome, Outcome::Skip, "{}", error.detail);
    assert!(
        error.detail.contains("no legal way to provoke fmi2Error found")
            && error.detail.contains("no Real input declares a max"),
        "{}",
        error.detail
    );
    assert!(elapsed < Duration::from_secs(10), "a whole check took {elapsed:?}");
    // Every finding names its section of the standard.
    assert!(report.findings.iter().all(|f| f.section.starts_with("FMI 2.0 §")), "{md}");
    assert!(md.contains("| FMI 2.0 §4.2.4 State Machine"), "{md}");
}

#[test]
/// The same FMU declaring max = 1e308 on u: the checker sets that legal bound to provoke
/// fmi2Error, the FMU never returns from fmi2DoStep, and the finding says that the checker
/// chose the value: a warning (exit 0), an error only with --strict (exit 1).
fn a_hang_on_a_value_the_checker_chose_is_told_apart() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = strict_fmu(tmp.path(), r#"max="1e308""#);
    let report = check(&fmu, &options(1));
    let error = report.get("illegal.Error").unwrap();
    assert_eq!(error.outcome, Outcome::Warn, "{}", report.markdown());
    assert!(
        error.detail.contains("the FMU hung on a value the checker chose (u = 1e308")
            && error.detail.contains("killed after 1 s without returning from fmi2DoStep"),
        "{}",
        error.detail
    );
    assert!(report.passed(), "{}", report.markdown());

    let report_path = tmp.path().join("Strict.md");
    let fmu_arg = fmu.to_str().unwrap();
    let report_arg = report_path.to_str().unwrap();
    let (code, stdout, _) = actccs(&["check", fmu_arg, "--timeout", "1", "--report", report_arg]);
    assert_eq!(code, Some(0), "{stdout}");
    assert!(stdout.contains("WARN illegal.Error: the FMU hung on a value the checker chose"));
    assert!(stdout.contains("[FMI 2.0 §4.2.4"), "{stdout}");
    assert!(stdout.contains(": PASS (") && stdout.contains(" 1 warn, "), "{stdout}");
    let (code, stdout, _) =
        actccs(&["check", fmu_arg, "--timeout", "1", "--report", report_arg, "--strict"]);
    assert_eq!(code, Some(1), "{stdout}");
    assert!(stdout.contains(": FAIL (") && stdout.contains("--strict: warnings fail"), "{stdout}");
}

#[test]
/// A hang on a value the user chose (`--set u=1e308`), not the checker, is the FMU's: an
/// error, "the FMU hung", in the call it did not return from.
fn a_hang_on_a_value_the_user_chose_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = strict_fmu(tmp.path(), "");
    let report = check(&fmu, &Options { start_values: vec!["u=1e308".into()], ..options(1) });
    let run = report.get("lifecycle.run").unwrap();
    assert_eq!(run.outcome, Outcome::Fail, "{}", report.markdown());
    assert_eq!(
        run.detail, "the FMU hung: killed after 1 s without returning from fmi2DoStep",
        "{}",
        run.detail
    );
}

/// The pids of the live processes whose command line contains `needle`.
fn processes_with(needle: &str) -> Vec<i32> {
    std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse::<i32>().ok())
        .filter(|pid| {
            let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
            let state = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
            // A zombie (Z) has ended; only its exit status waits for the parent.
            String::from_utf8_lossy(&cmdline).contains(needle) && !state.contains(") Z ")
        })
        .collect()
}

fn wait_for(what: &str, timeout: Duration, mut done: impl FnMut() -> bool) {
    let started = Instant::now();
    while !done() {
        assert!(started.elapsed() < timeout, "{what} after {timeout:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
#[cfg(target_os = "linux")]
/// `check` killed (SIGKILL: no handler can run) while its child hangs inside fmi2DoStep: the
/// child dies with it. And a child stuck inside an FMU call ends on SIGTERM.
fn no_check_child_outlives_check() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = strict_fmu(tmp.path(), r#"max="1e308""#);
    // A name no other test's processes carry.
    let fmu = {
        let unique = tmp.path().join("OutlivesTest.fmu");
        std::fs::rename(&fmu, &unique).unwrap();
        unique
    };
    let needle = format!("{}\0illegal:Error", fmu.display());
    let mut parent = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .arg("check")
        .arg(&fmu)
        .args(["--timeout", "600", "--report"])
        .arg(tmp.path().join("r.md"))
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut child = Vec::new();
    wait_for("no hanging check-child", Duration::from_secs(30), || {
        child = processes_with(&needle);
        !child.is_empty()
    });
    std::thread::sleep(Duration::from_millis(300));
    parent.kill().unwrap();
    parent.wait().unwrap();
    wait_for("the check-child outlived check", Duration::from_secs(5), || {
        processes_with(&needle).is_empty()
    });

    // SIGTERM to a child stuck inside fmi2DoStep ends it.
    let mut child = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .arg("check-child")
        .arg(&fmu)
        .arg("illegal:Error")
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    // Until it announces the fmi2DoStep that never returns.
    let mut seen_chosen = false;
    loop {
        line.clear();
        assert!(std::io::BufRead::read_line(&mut out, &mut line).unwrap() > 0, "child ended");
        seen_chosen |= line.starts_with("CALL CHOSE u = 1e308");
        if seen_chosen && line.trim() == "CALL fmi2DoStep" {
            break;
        }
    }
    std::thread::sleep(Duration::from_millis(200));
    let sent = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    let started = Instant::now();
    let status = child.wait().unwrap();
    assert!(started.elapsed() < Duration::from_secs(5));
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(status.signal(), Some(15), "{status:?}"); // SIGTERM
}

#[test]
/// An FMU whose library crashes the process in its own teardown, once every instance is freed
/// and every FMI call has returned (strict_fmu.c with STRICT_TEARDOWN_DOUBLE_FREE: pythonfmu
/// 0.7's use-after-free at exit, made deterministic). Each group's checks are complete and
/// pass; the crash is a warning of its own per group, "<group>.teardown", that says it was
/// the library's teardown and no FMI call (before, each group FAILed "crashed in
/// fmi2FreeInstance"); `--strict` fails on it.
fn a_crash_in_the_library_teardown_is_told_apart_from_a_crash_in_a_call() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = common::c_fmu_with(
        tmp.path(),
        "strict_fmu.c",
        "Strict",
        &strict_xml(""),
        &["-DSTRICT_TEARDOWN_DOUBLE_FREE", "-Wl,-z,nodelete"],
    );
    let report = check(&fmu, &options(10));
    let md = report.markdown();
    assert!(report.passed(), "{md}");
    assert_eq!(report.count(Outcome::Fail), 0, "{md}");
    // The groups that instantiate: each one's own checks as without the teardown crash.
    assert_eq!(report.get("lifecycle.run").unwrap().outcome, Outcome::Pass, "{md}");
    for state in ["Instantiated", "InitializationMode", "StepComplete", "Terminated"] {
        assert_eq!(report.get(&format!("illegal.{state}")).unwrap().outcome, Outcome::Pass);
    }
    // glibc names the corruption as its heap checks find it ("double free detected", "corrupted
    // size vs. prev_size", ...): the detail quotes the FMU's stderr, whichever it is.
    for group in ["lifecycle", "illegal:Instantiated", "illegal:StepComplete", "fmustate"] {
        let f = report.get(&format!("{group}.teardown")).unwrap_or_else(|| panic!("{group}: {md}"));
        assert_eq!(f.outcome, Outcome::Warn, "{group}: {}", f.detail);
        assert!(
            f.detail.starts_with(
                "the process crashed (SIGABRT, signal 6) after the group had \
                                  finished: every instance was freed and the last FMI call \
                                  (fmi2FreeInstance) had returned, so it was the FMU library's \
                                  own teardown"
            ) && f.detail.contains("(stderr: "),
            "{group}: {}",
            f.detail
        );
        assert!(f.section.starts_with("FMI 2.0 §2.1.5 fmi2FreeInstance"), "{}", f.section);
    }
    // The binary group loads the library and instantiates nothing: no teardown to crash.
    assert!(report.get("binary.teardown").is_none(), "{md}");

    let fmu_arg = fmu.to_str().unwrap();
    let report_path = tmp.path().join("Strict.md");
    let report_arg = report_path.to_str().unwrap();
    let (code, stdout, _) = actccs(&["check", fmu_arg, "--report", report_arg]);
    assert_eq!(code, Some(0), "{stdout}");
    assert!(stdout.contains("WARN lifecycle.teardown: the process crashed (SIGABRT"), "{stdout}");
    let (code, stdout, _) = actccs(&["check", fmu_arg, "--report", report_arg, "--strict"]);
    assert_eq!(code, Some(1), "{stdout}");
}

#[test]
/// A finished `simulate` exits 0 although the FMU's library crashes the process in its own
/// teardown at exit (strict_fmu.c with STRICT_TEARDOWN_DOUBLE_FREE: pythonfmu 0.7's
/// use-after-free in small). The master ends with `_exit` once its results are written and
/// every instance is freed (src/main.rs); before, the run's exit status was 134 (SIGABRT) with
/// its results complete.
fn a_library_that_crashes_in_its_teardown_does_not_fail_a_finished_simulate() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = common::c_fmu_with(
        tmp.path(),
        "strict_fmu.c",
        "Strict",
        &strict_xml(""),
        &["-DSTRICT_TEARDOWN_DOUBLE_FREE", "-Wl,-z,nodelete"],
    );
    let csv = tmp.path().join("strict_out.csv");
    let (code, stdout, stderr) =
        actccs(&["simulate", fmu.to_str().unwrap(), "--output-file", csv.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    let written = std::fs::read_to_string(&csv).unwrap();
    // stopTime 1 at stepSize 0.1: the header and 11 rows.
    assert_eq!(written.lines().count(), 12, "{written}");
    assert!(!stderr.contains("double free"), "{stderr}");
}
