//! `actccs check` on FMI 3.0: the calls whose legality is more than the state. The checker
//! instantiates with eventModeUsed = fmi3False, so fmi3EnterEventMode is illegal in every state
//! (Step Mode included); fmi3EnterConfigurationMode is illegal from Instantiated for an FMU
//! without structural parameters and from Step Mode for one without tunable ones (FMI 3.0
//! §2.3.1; docs/conformance.md). tests/fixtures/check3_fmu.c built with -DACCEPT_ILLEGAL accepts
//! both: the check must report them.

mod common;

use std::path::Path;

use common::case::{Case, BIN};

/// The findings of `actccs check <fmu> --json` by id: (outcome, detail, section).
fn findings(case: &Case, fmu: &Path) -> Vec<(String, String, String, String)> {
    let out = std::process::Command::new(BIN)
        .args(["check", fmu.to_str().unwrap(), "--json", "--report"])
        .arg(case.path("r.md"))
        .current_dir(case.dir.path())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let report: serde_json::Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{e}: {text} {}", String::from_utf8_lossy(&out.stderr)));
    report[0]["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let s = |k: &str| f[k].as_str().unwrap_or_default().to_string();
            (s("id"), s("outcome"), s("detail"), s("section"))
        })
        .collect()
}

#[test]
fn event_and_configuration_mode_entered_against_the_rules_are_reported() {
    let case = Case::new("actccs-check3-modes-");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let xml = std::fs::read_to_string(fixtures.join("check3_fmu.xml")).unwrap();
    assert!(!xml.contains("structuralParameter"), "Check3 has no structural parameter");
    let fmu =
        common::c_fmu3_with(case.dir.path(), "check3_fmu.c", "Check3", &xml, &["-DACCEPT_ILLEGAL"]);
    let all = findings(&case, &fmu);
    let find = |id: &str| all.iter().find(|f| f.0 == id).unwrap_or_else(|| panic!("{id}: {all:?}"));

    let step = find("illegal.StepMode");
    assert_eq!(step.1, "warn", "{step:?}");
    for call in ["fmi3EnterEventMode returned fmi3OK", "fmi3EnterConfigurationMode returned fmi3OK"]
    {
        assert!(step.2.contains(call), "{call}: {}", step.2);
    }
    assert!(step.3.contains("otherwise fmi3EnterEventMode must not be called"), "{}", step.3);
    assert!(step.3.contains("no tunable structural parameters"), "{}", step.3);

    let instantiated = find("illegal.Instantiated");
    assert!(
        instantiated.2.contains("fmi3EnterConfigurationMode returned fmi3OK"),
        "{}",
        instantiated.2
    );
}

#[test]
fn a_conforming_fmu_refuses_them_and_passes() {
    let case = Case::new("actccs-check3-modes-ok-");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let xml = std::fs::read_to_string(fixtures.join("check3_fmu.xml")).unwrap();
    let fmu = common::c_fmu3(case.dir.path(), "check3_fmu.c", "Check3", &xml);
    let all = findings(&case, &fmu);
    for state in ["Instantiated", "StepMode"] {
        let f = all.iter().find(|f| f.0 == format!("illegal.{state}")).unwrap();
        assert_eq!(f.1, "pass", "{f:?}");
    }
}
