//! `fmi_version = 3` wherever a scenario goes, beyond `run` (tests/fmi3_standard_system.rs):
//! `actccs export-ssp` packs our FMI 3.0 FMUs and the package runs as the scenario does;
//! `actccs cross-check export --fmi-version 3` writes a `fmus/3.0/cs/x86_64-linux/` tree that
//! `cross-check run` passes; a sweep's and a run's parameter checks read the FMI 3.0 FMUs'
//! descriptions. And an FMI 3.0 FMU that ends the run by terminateSimulation is reported in
//! FMI 3.0's words (tests/fixtures/check3_fmu.c built with -DTERMINATE_AT).

mod common;

use std::io::Read as _;
use std::path::{Path, PathBuf};

use common::case::{example, Case};

fn ok(out: &std::process::Output) -> (String, String) {
    let (o, e) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(out.status.success(), "exit {:?}\nstdout: {o}\nstderr: {e}", out.status);
    (o, e)
}

/// The fmiVersion attribute of the FMU archive's modelDescription.xml read from `bytes`.
fn fmi_version_of(bytes: &[u8]) -> String {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml").unwrap().read_to_string(&mut xml).unwrap();
    let at = xml.find("fmiVersion=\"").expect("an fmiVersion") + "fmiVersion=\"".len();
    xml[at..].split('"').next().unwrap().to_string()
}

#[test]
fn an_ssp_exported_with_fmi_version_3_packs_our_fmi3_fmus_and_runs_as_its_scenario() {
    let case = Case::new("actccs-fmi3-ssp-");
    let toml = example("active_v20.toml");
    let sets = ["--set", "fmi_version=3", "--set", "stop_time=0.3", "--set", "stats_from=0"];
    let ssp = case.path("active3.ssp");
    ok(&case.run(&[&["export-ssp", &toml, ssp.to_str().unwrap()][..], &sets].concat()));

    let mut zip = zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap();
    let mut ssd = String::new();
    zip.by_name("SystemStructure.ssd").unwrap().read_to_string(&mut ssd).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    for id in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        let entry = format!("resources/{id}.fmu");
        assert!(ssd.contains(&format!("source=\"{entry}\"")), "{id} referenced: {ssd}");
        assert!(names.contains(&entry), "{entry} packed: {names:?}");
        let mut bytes = Vec::new();
        zip.by_name(&entry).unwrap().read_to_end(&mut bytes).unwrap();
        assert_eq!(fmi_version_of(&bytes), "3.0", "{entry}");
        assert!(bytes == std::fs::read(common::fmu3_path(id)).unwrap(), "{entry} is target/fmu3's");
    }

    let (a, b) = (case.path("from_toml"), case.path("from_ssp"));
    let quiet = ["--no-plots", "--quiet"];
    ok(&case.run(&[&["run", &toml, "--out", a.to_str().unwrap()][..], &sets, &quiet].concat()));
    ok(&case.run(
        &[&["run", ssp.to_str().unwrap(), "--out", b.to_str().unwrap()][..], &quiet].concat(),
    ));
    let (ra, rb) = (
        std::fs::read(a.join("results.csv")).unwrap(),
        std::fs::read(b.join("results.csv")).unwrap(),
    );
    assert!(ra.len() > 1000, "results written");
    assert!(ra == rb, "results.csv of the FMI 3.0 SSP differs from its scenario's");
}

#[test]
fn cross_check_export_of_the_fmi3_fmus_writes_a_3_0_tree_that_cross_check_run_passes() {
    let case = Case::new("actccs-fmi3-xc-");
    let tree = case.path("tree");
    let (stdout, _) =
        ok(&case.run(&["cross-check", "export", tree.to_str().unwrap(), "--fmi-version", "3"]));
    let version = env!("CARGO_PKG_VERSION");
    let root = tree.join("fmus/3.0/cs/x86_64-linux/ACTCCS").join(version);
    for id in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        let dir = root.join(id);
        let bytes = std::fs::read(dir.join(format!("{id}.fmu"))).unwrap();
        assert_eq!(fmi_version_of(&bytes), "3.0", "{id}");
        for suffix in ["_ref.opt", "_ref.csv"] {
            assert!(dir.join(format!("{id}{suffix}")).is_file(), "{id}{suffix}");
        }
        let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
        assert!(
            readme.contains("FMI 3.0 Co-Simulation FMUs") && !readme.contains("fmi2"),
            "{readme}"
        );
        assert!(stdout.contains(&dir.display().to_string()), "{stdout}");
    }
    assert!(!tree.join("fmus/2.0").exists(), "only the FMI 3.0 tree");

    let (stdout, stderr) = ok(&case.run(&["cross-check", "run", tree.to_str().unwrap()]));
    let results = tree.join("results/3.0/cs/x86_64-linux/actccs");
    for id in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        let dir = results.join(version).join("ACTCCS").join(version).join(id);
        assert!(dir.join("passed").is_file(), "{id} passed: {stdout} {stderr}");
    }
}

/// A folder of our FMUs for ACTCCS_FMU_DIR: fmu/ the FMI 2.0 ones as built, fmu3/ the FMI 3.0
/// ones with the Catenary's parameter `span_length` renamed in its description only, so that a check
/// that reads the FMI 3.0 description (and not the FMI 2.0 one) is told apart.
fn fmus_with_a_renamed_fmi3_parameter(case: &Case) -> PathBuf {
    let (two, three) = (case.path("fmus/fmu"), case.path("fmus/fmu3"));
    std::fs::create_dir_all(&two).unwrap();
    std::fs::create_dir_all(&three).unwrap();
    for id in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        std::fs::copy(common::fmu_path(id), two.join(format!("{id}.fmu"))).unwrap();
        let name = format!("{id}.fmu");
        if id == "Catenary" {
            common::rewrite(&common::fmu3_path(id), &three, &name, |xml| {
                assert!(
                    xml.contains("name=\"span_length\""),
                    "the Catenary has a parameter span_length"
                );
                xml.replace("name=\"span_length\"", "name=\"span_length_fmi3\"")
            });
        } else {
            std::fs::copy(common::fmu3_path(id), three.join(&name)).unwrap();
        }
    }
    two
}

#[test]
fn a_sweep_and_a_run_check_parameters_against_the_fmi3_fmus() {
    let case = Case::new("actccs-fmi3-names-");
    let fmus = fmus_with_a_renamed_fmi3_parameter(&case);
    let toml = example("passive_v20.toml");
    let run = |args: &[&str]| {
        let mut c = case.command(args);
        c.env("ACTCCS_FMU_DIR", &fmus);
        c.output().unwrap()
    };
    let out = case.path("sweep").display().to_string();
    let sweep = |version: &str| {
        run(&[
            "sweep",
            "--scenario",
            &toml,
            "--out",
            &out,
            "--quiet",
            "--set",
            version,
            "--set",
            "stop_time=0.2",
            "--set",
            "stats_from=0",
            "--axis",
            "catenary.span_length=30,31",
        ])
    };
    // FMI 2.0: the parameter is there; the sweep runs.
    ok(&sweep("fmi_version=2"));
    // FMI 3.0: the axis names a variable the FMI 3.0 Catenary does not have.
    let refused = sweep("fmi_version=3");
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success(), "the sweep ran: {err}");
    assert!(err.contains("has no variable 'span_length'"), "{err}");

    let run_out = case.path("run").display().to_string();
    let refused = run(&[
        "run",
        &toml,
        "--out",
        &run_out,
        "--quiet",
        "--no-plots",
        "--set",
        "fmi_version=3",
        "--set",
        "catenary.span_length=31",
    ]);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success() && err.contains("span"), "{err}");
}

#[test]
fn a_run_ended_by_fmi3_terminate_simulation_says_so_in_fmi3_words() {
    let case = Case::new("actccs-fmi3-term-");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let xml = std::fs::read_to_string(fixtures.join("check3_fmu.xml")).unwrap();
    let fmu = common::c_fmu3_with(
        case.dir.path(),
        "check3_fmu.c",
        "Check3",
        &xml,
        &["-DTERMINATE_AT=0.35"],
    );
    let scenario = case.write(
        "stopper3.toml",
        &format!(
            "name = \"stopper3\"\nstop_time = 1.0\nstep = 0.05\nstats_from = 0.0\n\
             outputs = [\"c.x\"]\n\n[instances.c]\nfmu = \"{}\"\n",
            fmu.display()
        ),
    );
    let out = case.path("out").display().to_string();
    let (stdout, stderr) = ok(&case.run(&["run", &scenario, "--out", &out, "--no-plots"]));
    let text = format!("{stdout}{stderr}");
    assert!(
        text.contains(
            "instance 'c' ended the simulation (fmi3DoStep returned fmi3OK with \
             terminateSimulation = true) at t = 0.35 s"
        ),
        "{text}"
    );
    assert!(!text.contains("fmi2"), "{text}");
    let summary = case.summary("out");
    assert_eq!(summary["status"], "terminated", "{summary}");
    assert_eq!(summary["terminated"]["time"], 0.35, "{summary}");
}
