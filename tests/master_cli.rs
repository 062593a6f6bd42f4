//! The `actccs` command line end to end: every example, `--set`, the error messages, SSP
//! round trips and hostile packages, the default study, and that no temporary folder is left.
//! Needs target/fmu/*.fmu: `cargo build --release` first.
//!
//! Each test works in its own temporary folder. Every child process gets its own `TMPDIR`
//! (checked empty after each run: the unzipped FMUs and SSPs are removed) and, via
//! `ACTCCS_FMU_DIR`, a snapshot of target/fmu, so a rebuild of the FMUs by a concurrent
//! `cargo build` cannot change them under a test.
//!
//! Not tested here (manual check): the progress bar. It appears on stderr only for runs over
//! ~1 s, without `--quiet`, and only when stderr is a terminal:
//! `actccs run examples/passive_v20.toml` in a terminal shows it; with `--quiet` it does not.
//! The tests check that a successful `--quiet` run writes nothing to stderr.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_actccs");

/// The summary keys every run writes (docs/scenario.md): the results' and the run's.
fn summary_keys() -> impl Iterator<Item = &'static str> {
    actccs::summary::keys()
}

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples")
}

fn example(name: &str) -> String {
    examples_dir().join(name).display().to_string()
}

/// target/fmu, found beside the binary as the master itself looks for it.
fn built_fmus() -> PathBuf {
    let dir = Path::new(BIN)
        .ancestors()
        .skip(1)
        .take(3)
        .map(|d| d.join("fmu"))
        .find(|d| d.join("Catenary.fmu").is_file())
        .unwrap_or_else(|| panic!("no target/fmu beside {BIN}: run `cargo build --release` first (it packages the FMUs)"));
    for id in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        assert!(
            dir.join(format!("{id}.fmu")).is_file(),
            "{}/{id}.fmu is missing: run `cargo build --release`",
            dir.display()
        );
    }
    dir
}

/// What a child process did.
struct Output {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Output {
    fn ok(&self) -> bool {
        self.code == Some(0)
    }
}

impl std::fmt::Debug for Output {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "exit {:?}\n--- stdout\n{}\n--- stderr\n{}", self.code, self.stdout, self.stderr)
    }
}

/// One test's folder: the working directory, the children's TMPDIR and the FMU snapshot.
struct Case {
    dir: TempDir,
    tmp: PathBuf,
    fmus: PathBuf,
}

impl Case {
    fn new() -> Case {
        let dir = tempfile::Builder::new().prefix("master_cli-").tempdir().unwrap();
        let tmp = dir.path().join("tmp");
        std::fs::create_dir(&tmp).unwrap();
        let fmus = dir.path().join("fmu");
        std::fs::create_dir(&fmus).unwrap();
        // The build replaces the archives by rename, so a hard link is a stable snapshot. The
        // FMI 3.0 archives go beside, in fmu3/, where `fmi_version = 3` looks for them.
        let fmus3 = dir.path().join("fmu3");
        std::fs::create_dir(&fmus3).unwrap();
        let built3 = built_fmus().with_file_name("fmu3");
        for (from_dir, to_dir) in [(built_fmus(), &fmus), (built3, &fmus3)] {
            for entry in std::fs::read_dir(from_dir).unwrap() {
                let from = entry.unwrap().path();
                if from.extension().is_some_and(|e| e == "fmu") {
                    let to = to_dir.join(from.file_name().unwrap());
                    if std::fs::hard_link(&from, &to).is_err() {
                        std::fs::copy(&from, &to).unwrap();
                    }
                }
            }
        }
        Case { dir, tmp, fmus }
    }

    fn path(&self, rel: &str) -> PathBuf {
        self.dir.path().join(rel)
    }

    fn write(&self, rel: &str, text: &str) -> String {
        let p = self.path(rel);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(BIN);
        c.args(args)
            .current_dir(self.dir.path())
            .env("TMPDIR", &self.tmp)
            .env("ACTCCS_FMU_DIR", &self.fmus)
            .env_remove("TMP")
            .env_remove("TEMP");
        c
    }

    /// Runs `actccs ARGS` and checks that it left nothing in its TMPDIR.
    fn actccs(&self, args: &[&str]) -> Output {
        let out = self.command(args).output().expect("running actccs");
        let out = Output {
            code: out.status.code(),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        };
        let left: Vec<_> =
            std::fs::read_dir(&self.tmp).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "actccs {args:?} left temporary files behind: {left:?}\n{out:?}");
        out
    }

    /// Runs and expects success with nothing on stderr (all runs here use --quiet).
    fn run_ok(&self, args: &[&str]) -> Output {
        let out = self.actccs(args);
        assert!(out.ok(), "actccs {args:?} failed:\n{out:?}");
        assert!(out.stderr.is_empty(), "actccs {args:?} wrote to stderr with --quiet:\n{out:?}");
        out
    }

    /// Runs and expects failure; returns stderr.
    fn run_err(&self, args: &[&str]) -> String {
        let out = self.actccs(args);
        assert!(
            !out.ok() && out.code.is_some(),
            "actccs {args:?} should have failed with an exit code:\n{out:?}"
        );
        assert!(out.stderr.contains("error"), "no error message for {args:?}:\n{out:?}");
        out.stderr
    }
}

/// results.csv: the header and the rows as numbers. Every row must be complete and every value
/// a finite float.
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(text.ends_with('\n'), "{}: the last row is incomplete", path.display());
        let mut lines = text.lines();
        let header: Vec<String> =
            lines.next().expect("a header").split(',').map(String::from).collect();
        assert_eq!(header[0], "time", "{}", path.display());
        assert!(header.len() > 1, "{}: no columns", path.display());
        let rows: Vec<Vec<f64>> = lines
            .enumerate()
            .map(|(i, line)| {
                let row: Vec<f64> = line
                    .split(',')
                    .map(|v| {
                        v.parse::<f64>().unwrap_or_else(|_| {
                            panic!("{} row {}: '{v}' is not a number", path.display(), i + 2)
                        })
                    })
                    .collect();
                assert_eq!(
                    row.len(),
                    header.len(),
                    "{} row {}: {} fields for {} columns",
                    path.display(),
                    i + 2,
                    row.len(),
                    header.len()
                );
                assert!(
                    row.iter().all(|v| v.is_finite()),
                    "{} row {}: a value is not finite: {line}",
                    path.display(),
                    i + 2
                );
                row
            })
            .collect();
        assert!(!rows.is_empty(), "{}: no rows", path.display());
        Csv { header, rows }
    }

    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[i]).collect()
    }

    fn times(&self) -> Vec<f64> {
        self.col("time")
    }

    /// The rows are at start + k·interval, k = 0..n, to rounding.
    fn assert_grid(&self, start: f64, interval: f64, n: usize) {
        let t = self.times();
        assert_eq!(
            t.len(),
            n + 1,
            "rows: expected {} (t = {start} .. by {interval}), last t = {:?}",
            n + 1,
            t.last()
        );
        for (k, tk) in t.iter().enumerate() {
            let want = start + k as f64 * interval;
            assert!((tk - want).abs() < 1e-9, "row {k}: t = {tk}, expected {want}");
        }
    }
}

fn summary(dir: &Path) -> Value {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn assert_summary_keys(s: &Value, what: &str) {
    let map = s.as_object().unwrap_or_else(|| panic!("{what}: summary.json is not an object"));
    let missing: Vec<_> = summary_keys().filter(|k| !map.contains_key(*k)).collect();
    assert!(missing.is_empty(), "{what}: summary.json lacks {missing:?}");
}

fn num(s: &Value, key: &str) -> f64 {
    s[key].as_f64().unwrap_or_else(|| panic!("{key} = {} is not a number", s[key]))
}

fn pngs(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    v.sort();
    v
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------------
// Running

#[test]
fn every_example_runs_and_writes_results_and_summary() {
    let case = Case::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "examples: {files:?}");
    for file in &files {
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let out = case.path(&stem);
        let args = [
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            "stop_time=1",
            // A window inside the run (the examples' stats_from is later than 1 s).
            "--set",
            "stats_from=0.5",
            "--no-plots",
            "--quiet",
        ];
        case.run_ok(&args);
        let csv = Csv::read(&out.join("results.csv"));
        csv.assert_grid(0.0, 0.001, 1000);
        for c in [
            "trolleybus.x",
            "pantograph.z_head",
            "catenary.F_contact",
            "catenary.contact",
            "catenary.gap",
        ] {
            csv.col(c);
        }
        let x = csv.col("trolleybus.x");
        assert!(x.last().unwrap() > &0.5, "{stem}: the vehicle did not travel: x = {:?}", x.last());
        let s = summary(&out);
        assert_summary_keys(&s, &stem);
        assert_eq!(s["status"], "ok", "{stem}");
        assert_eq!(s["scenario"]["name"], stem.as_str());
        assert_eq!(s["scenario"]["stop_time"], 1.0);
        assert!(pngs(&out).is_empty(), "{stem}: --no-plots wrote {:?}", pngs(&out));
    }
}

/// One example at its own parameters for the full 30 s: S6, PA-I at F_ref = 110 N.
#[test]
fn full_default_run_of_the_controlled_pantograph() {
    let case = Case::new();
    let out = case.path("active");
    case.run_ok(&[
        "run",
        &example("active_v20.toml"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
    ]);
    let csv = Csv::read(&out.join("results.csv"));
    csv.assert_grid(0.0, 0.001, 30_000);
    assert_eq!(*csv.times().last().unwrap(), 30.0);
    let s = summary(&out);
    assert_summary_keys(&s, "active_v20");
    assert_eq!(s["status"], "ok");
    assert_eq!(s["error"], Value::Null);
    assert_eq!(s["t_end"], 30.0);
    for k in [
        "F_contact_mean",
        "F_contact_std",
        "F_contact_rms",
        "F_contact_max",
        "F_contact_min",
        "F_contact_stat_max",
        "F_contact_stat_min",
    ] {
        assert!(num(&s, k).is_finite(), "{k}");
    }
    for k in [
        "contact_loss_pct",
        "gap_max_mm",
        "t_arcing",
        "F_act_min",
        "F_act_max",
        "dF_act_dt_max",
        "v_head_max",
        "v_act_max",
    ] {
        assert!(num(&s, k).is_finite(), "{k}");
    }
    let (mean, std) = (num(&s, "F_contact_mean"), num(&s, "F_contact_std"));
    assert!(
        (mean - 110.0).abs() < 5.0,
        "the controller holds F_ref = 110 N on average: mean = {mean}"
    );
    assert!((num(&s, "F_contact_stat_max") - (mean + 3.0 * std)).abs() < 1e-6 * mean);
    assert!((num(&s, "F_contact_stat_min") - (mean - 3.0 * std)).abs() < 1e-6 * mean);
    assert!(num(&s, "F_contact_min") <= mean && mean <= num(&s, "F_contact_max"));
    let rms = num(&s, "F_contact_rms");
    assert!(
        (rms * rms - (mean * mean + std * std)).abs() < 1e-6 * rms * rms,
        "rms² = mean² + std²"
    );
    assert!(num(&s, "F_act_min") <= num(&s, "F_act_max"));
    // No vehicle dynamics (suspension = false): the roof statistics do not apply.
    assert_eq!(s["a2_rms"], Value::Null);
    assert_eq!(s["a2_rms_wk"], Value::Null);
    // The CSV's contact force over the statistics window agrees with the summary (every row
    // is a step here, and the wire is present throughout).
    let (t, f) = (csv.times(), csv.col("catenary.F_contact"));
    let window: Vec<f64> = t.iter().zip(&f).filter(|(t, _)| **t >= 5.0).map(|(_, f)| *f).collect();
    let csv_mean = window.iter().sum::<f64>() / window.len() as f64;
    assert!((csv_mean - mean).abs() < 1e-6 * mean, "CSV mean {csv_mean} vs summary {mean}");
    // To 1e-15 relative, not bit-equal: with E24's defaults the CSV's maximum and the summary's
    // differ in the last bit (180.18632463454026 vs …023; not yet explained, reported).
    let csv_max = window.iter().copied().fold(f64::MIN, f64::max);
    let max = num(&s, "F_contact_max");
    assert!((csv_max - max).abs() <= 1e-15 * max, "CSV max {csv_max} vs summary {max}");
}

#[test]
fn plots_are_written_when_on() {
    let case = Case::new();
    let out = case.path("active");
    case.run_ok(&[
        "run",
        &example("active_v20.toml"),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "stop_time=3",
        "--set",
        "stats_from=0",
        "--quiet",
    ]);
    assert_eq!(
        pngs(&out),
        [
            "actuator_force.png",
            "contact_force_position.png",
            "contact_force_time.png",
            "head_vs_wire.png"
        ]
    );
    let bumps = case.path("bumps");
    case.run_ok(&[
        "run",
        &example("vehicle_bumps_v14.toml"),
        "--out",
        bumps.to_str().unwrap(),
        "--set",
        "stop_time=3",
        "--set",
        "stats_from=0",
        "--quiet",
    ]);
    assert_eq!(
        pngs(&bumps),
        [
            "body_motion.png",
            "contact_force_position.png",
            "contact_force_time.png",
            "head_vs_wire.png"
        ]
    );
    for (dir, name) in
        pngs(&out).iter().map(|n| (&out, n)).chain(pngs(&bumps).iter().map(|n| (&bumps, n)))
    {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert!(
            bytes.len() > 1000 && bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{name} is not a PNG"
        );
    }
}

#[test]
fn jacobi_from_the_command_line_differs_but_is_close() {
    let case = Case::new();
    let (gs, jac) = (case.path("gs"), case.path("jacobi"));
    let common = ["--set", "stop_time=3", "--set", "stats_from=1", "--no-plots", "--quiet"];
    case.run_ok(
        &[&["run", &example("passive_v20.toml"), "--out", gs.to_str().unwrap()][..], &common]
            .concat(),
    );
    case.run_ok(
        &[
            &[
                "run",
                &example("passive_v20.toml"),
                "--out",
                jac.to_str().unwrap(),
                "--algorithm",
                "jacobi",
            ][..],
            &common,
        ]
        .concat(),
    );
    assert_eq!(summary(&gs)["scenario"]["algorithm"], "gauss-seidel");
    assert_eq!(summary(&jac)["scenario"]["algorithm"], "jacobi");
    let (a, b) = (Csv::read(&gs.join("results.csv")), Csv::read(&jac.join("results.csv")));
    let d = max_abs_diff(&a.col("catenary.F_contact"), &b.col("catenary.F_contact"));
    assert!(d > 1e-6, "Jacobi and Gauss–Seidel gave the same contact force");
    let (ma, mb) = (num(&summary(&gs), "F_contact_mean"), num(&summary(&jac), "F_contact_mean"));
    assert!(
        (ma - mb).abs() < 0.01 * ma,
        "means {ma} (GS) and {mb} (Jacobi) differ by more than 1 %"
    );
}

// ---------------------------------------------------------------------------------------------
// --set

#[test]
fn set_changes_scenario_keys_and_parameters() {
    let case = Case::new();
    let file = example("passive_v20.toml");
    let run = |name: &str, sets: &[&str]| -> PathBuf {
        let out = case.path(name);
        let mut args =
            vec!["run", file.as_str(), "--out", out.to_str().unwrap(), "--no-plots", "--quiet"];
        // The runs are shorter than stats_from = 6 s: the window starts at 0, or a run exits 3
        // (an empty statistics window, issue 20).
        args.extend(["--set", "stats_from=0"]);
        for s in sets {
            args.extend(["--set", s]);
        }
        case.run_ok(&args);
        out
    };
    let two = run("stop2", &["stop_time=2"]);
    let csv = Csv::read(&two.join("results.csv"));
    csv.assert_grid(0.0, 0.001, 2000);
    assert_eq!(*csv.times().last().unwrap(), 2.0);
    assert_eq!(summary(&two)["t_end"], 2.0);

    let half = run("half", &["stop_time=1", "step=0.0005"]);
    Csv::read(&half.join("results.csv")).assert_grid(0.0, 0.0005, 2000);
    assert_eq!(summary(&half)["scenario"]["step"], 0.0005);

    let sparse = run("sparse", &["stop_time=1", "output_interval=0.01"]);
    Csv::read(&sparse.join("results.csv")).assert_grid(0.0, 0.01, 100);

    let only =
        run("only", &["stop_time=1", "outputs=[\"catenary.F_contact\", \"pantograph.a_head\"]"]);
    assert_eq!(
        Csv::read(&only.join("results.csv")).header,
        ["time", "catenary.F_contact", "pantograph.a_head"]
    );

    // The wire's damping matters: with E7's damper (default 0, E24) the contact force is another.
    let base = run("base", &["stop_time=1"]);
    let damped = run("damped", &["stop_time=1", "catenary.c_w=120"]);
    assert_eq!(summary(&damped)["scenario"]["instances"]["catenary"]["parameters"]["c_w"], 120);
    let (f0, f1) = (
        Csv::read(&base.join("results.csv")).col("catenary.F_contact"),
        Csv::read(&damped.join("results.csv")).col("catenary.F_contact"),
    );
    let d = max_abs_diff(&f0, &f1);
    assert!(d > 0.01, "catenary.c_w = 120 did not change F_contact (max difference {d} N)");

    // Faster travel: farther after the same time.
    let fast = run("fast", &["stop_time=1", "trolleybus.v=10"]);
    let x = Csv::read(&fast.join("results.csv")).col("trolleybus.x");
    assert!((x.last().unwrap() - 10.0).abs() < 1e-6, "x(1 s) at 10 m/s = {:?}", x.last());
}

#[test]
fn set_of_an_unknown_instance_or_key_is_refused() {
    let case = Case::new();
    let file = example("passive_v20.toml");
    let err = case.run_err(&["run", &file, "--out", "x", "--quiet", "--set", "nobody.x=1"]);
    assert!(err.contains("nobody"), "{err}");
    let err = case.run_err(&["run", &file, "--out", "x", "--quiet", "--set", "stoptime=1"]);
    assert!(err.contains("stoptime"), "{err}");
    let err = case.run_err(&[
        "run",
        &file,
        "--out",
        "x",
        "--quiet",
        "--set",
        "catenary.no_such_parameter=1",
    ]);
    assert!(err.contains("catenary") && err.contains("no_such_parameter"), "{err}");
    let err = case.run_err(&["run", &file, "--out", "x", "--quiet", "--set", "pantograph.m4=true"]);
    assert!(err.contains("pantograph.m4") && err.contains("Real"), "{err}");
    let err =
        case.run_err(&["run", &file, "--out", "x", "--quiet", "--set", "catenary.F_contact=1"]);
    assert!(err.contains("catenary.F_contact") && err.contains("cannot be set"), "{err}");
    let err = case.run_err(&["run", &file, "--out", "x", "--quiet", "--set", "novalue"]);
    assert!(err.contains("novalue"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// Errors

const TWO_INSTANCES: &str = r#"
name = "t"
stop_time = 1
standard_connections = false
[instances.catenary]
fmu = "Catenary"
[instances.controller]
fmu = "PAIController"
"#;

#[test]
fn missing_files_are_named() {
    let case = Case::new();
    let err = case.run_err(&["run", "no_such_scenario.toml", "--quiet"]);
    assert!(err.contains("no_such_scenario.toml"), "{err}");
    let err = case.run_err(&["run", "no_such_package.ssp", "--quiet"]);
    assert!(err.contains("no_such_package.ssp"), "{err}");

    let file = case.write(
        "missing_fmu.toml",
        "name = \"m\"\nstop_time = 1\n[instances.catenary]\nfmu = \"lib/Nowhere.fmu\"\n",
    );
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(
        err.contains("Nowhere.fmu") && err.contains("not found") && err.contains("catenary"),
        "{err}"
    );
    assert!(
        err.contains(&case.path("lib/Nowhere.fmu").display().to_string()),
        "the FMU's path is relative to the scenario: {err}"
    );

    // One of ours by identifier: the path looked for is in the message.
    let file = case.write(
        "missing_id.toml",
        "name = \"m\"\nstop_time = 1\n[instances.catenary]\nfmu = \"NoSuchModel\"\n",
    );
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(err.contains(&case.fmus.join("NoSuchModel.fmu").display().to_string()), "{err}");

    // Not an FMU at all.
    std::fs::create_dir(case.path("lib")).unwrap();
    case.write("lib/Nowhere.fmu", "this is not a zip archive");
    let file = case.path("missing_fmu.toml").display().to_string();
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(err.contains("Nowhere.fmu"), "{err}");
}

#[test]
fn bad_connections_are_refused_with_names() {
    let case = Case::new();
    let with = |name: &str, connection: &str| -> String {
        let file = case.write(
            &format!("{name}.toml"),
            &TWO_INSTANCES.replace(
                "standard_connections = false",
                &format!("standard_connections = false\nconnections = [{connection}]"),
            ),
        );
        case.run_err(&["run", &file, "--out", "x", "--quiet"])
    };
    let err = with("unknown_instance", r#"["nobody.x", "catenary.x"]"#);
    assert!(err.contains("unknown instance 'nobody'"), "{err}");
    let err = with("unknown_instance_to", r#"["catenary.F_contact", "nobody.F_contact"]"#);
    assert!(err.contains("unknown instance 'nobody'"), "{err}");
    let err = with("unknown_variable", r#"["catenary.no_such_output", "controller.F_contact"]"#);
    assert!(err.contains("'catenary'") && err.contains("'no_such_output'"), "{err}");
    let err = with("boolean_to_real", r#"["catenary.wire_present", "controller.F_contact"]"#);
    assert!(
        err.contains("catenary.wire_present is Boolean")
            && err.contains("controller.F_contact is Float64"),
        "{err}"
    );
    let err = with("input_to_input", r#"["controller.F_contact", "catenary.x"]"#);
    assert!(err.contains("controller.F_contact is not an output"), "{err}");
    let err = with("output_to_output", r#"["catenary.F_contact", "controller.F_act"]"#);
    assert!(err.contains("controller.F_act is not an input"), "{err}");
    let err = with("no_dot", r#"["catenary", "controller.F_contact"]"#);
    assert!(err.contains("'catenary' is not instance.variable"), "{err}");
    let file = case.write(
        "twice.toml",
        &TWO_INSTANCES.replace(
            "standard_connections = false",
            "standard_connections = false\nconnections = [[\"catenary.F_contact\", \"controller.F_contact\"], [\"catenary.F_applied\", \"controller.F_contact\"]]",
        ),
    );
    let err = case.run_err(&["run", &file, "--out", "x", "--quiet"]);
    assert!(err.contains("controller.F_contact is already connected"), "{err}");
}

#[test]
fn malformed_scenarios_report_file_line_and_column() {
    let case = Case::new();
    let file = case.write("syntax.toml", "name = \"s\"\nstop_time = = 1\n");
    let err = case.run_err(&["run", &file, "--quiet"]);
    let located = |err: &str, file: &str, line: usize| {
        let prefix = format!("{file}:{line}:");
        let at = err.find(&prefix).unwrap_or_else(|| panic!("no {prefix} in: {err}"));
        let rest = &err[at + prefix.len()..];
        let digits = rest.chars().take_while(char::is_ascii_digit).count();
        assert!(digits > 0 && rest[digits..].starts_with(':'), "no column after {prefix}: {err}");
    };
    located(&err, &file, 2);

    let file = case.write(
        "unknown_key.toml",
        "name = \"u\"\nstop_time = 1\nbogus = 3\n[instances.catenary]\nfmu = \"Catenary\"\n",
    );
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(err.contains(&format!("{file}:3:1:")) && err.contains("bogus"), "{err}");

    let file = case.write(
        "unknown_instance_key.toml",
        "name = \"u\"\nstop_time = 1\n[instances.catenary]\nfmu = \"Catenary\"\nparamters = {}\n",
    );
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(err.contains(&format!("{file}:5:1:")) && err.contains("paramters"), "{err}");

    let file = case.write(
        "wrong_type.toml",
        "name = \"w\"\nstop_time = \"long\"\n[instances.catenary]\nfmu = \"Catenary\"\n",
    );
    let err = case.run_err(&["run", &file, "--quiet"]);
    located(&err, &file, 2);

    let file =
        case.write("no_name.toml", "stop_time = 1\n[instances.catenary]\nfmu = \"Catenary\"\n");
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(err.contains(&format!("{file}:1:1:")) && err.contains("missing field `name`"), "{err}");

    let file = case
        .write("bad_instance_name.toml", "name = \"b\"\n[instances.\"a b\"]\nfmu = \"Catenary\"\n");
    let err = case.run_err(&["run", &file, "--quiet"]);
    assert!(err.contains("'a b'"), "{err}");
}

#[test]
fn bad_steps_and_times_are_refused() {
    let case = Case::new();
    let file = example("passive_v20.toml");
    for (set, word) in [
        ("step=-1", "step"),
        ("step=0", "step"),
        ("step=1e-12", "step"),
        ("step=1e9", "step"),
        ("step=31", "step"),
        ("step=nan", "step"),
        ("step=inf", "step"),
        ("step=1e-9", "steps"),
        ("stop_time=-1", "stop_time"),
        ("stop_time=nan", "stop_time"),
        ("output_interval=0.0015", "output_interval"),
        ("output_interval=-1", "output_interval"),
        ("step=\"fast\"", "step"),
    ] {
        let err = case.run_err(&["run", &file, "--out", "x", "--quiet", "--set", set]);
        assert!(err.contains(word), "--set {set}: {err}");
    }
    assert!(!case.path("x").exists(), "a refused scenario wrote results");
}

/// A head of 1e-9 kg makes the pantograph's RK4 blow up within two steps: the FMU refuses the
/// step that throws the boom out of its range (naming h_head) or reports the first non-finite
/// output, with fmi2Error. The run stops with the instance, the variable and
/// the time; the CSV keeps the completed rows; the summary says "failed".
#[test]
fn an_fmu_error_mid_run_stops_with_instance_variable_and_time() {
    let case = Case::new();
    let out = case.path("diverged");
    let args = [
        "run",
        &example("passive_v20.toml"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
        "--set",
        "stop_time=2",
        "--set",
        "pantograph.m4=1e-9",
    ];
    let err = case.run_err(&args);
    assert!(
        err.contains("pantograph") && err.contains("fmi2DoStep") && err.contains("fmi2Error"),
        "{err}"
    );
    let outputs = [
        "z_head", "v_head", "a_head", "z_boom", "v_boom", "h_head", "theta", "F_static", "F_base",
        "v_act",
    ];
    let variable = outputs
        .iter()
        .find(|v| err.contains(&format!("{v} = ")))
        .unwrap_or_else(|| panic!("no variable named: {err}"));
    assert!(err.contains("after the step"), "{err}");
    let at = err.find("at t = ").unwrap_or_else(|| panic!("no time: {err}"));
    let t: f64 = err[at + 7..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("time: {err}"));
    // The pantograph refuses the first step that leaves the boom's range (docs/model.md §4.2):
    // with m4 = 1e-9 that may be the step from t = 0.
    assert!((0.0..2.0).contains(&t), "{err}");

    let csv = Csv::read(&out.join("results.csv"));
    let times = csv.times();
    let last = *times.last().unwrap();
    assert!(last < 2.0, "the failed run's CSV reaches {last}");
    assert!((last - t).abs() < 1e-12, "the CSV ends at the last completed step {t}, not {last}");
    csv.assert_grid(0.0, 0.001, times.len() - 1);
    let s = summary(&out);
    assert_summary_keys(&s, "failed run");
    assert_eq!(s["status"], "failed");
    let message =
        s["error"].as_str().unwrap_or_else(|| panic!("no error in the summary: {}", s["error"]));
    assert!(
        message.contains("pantograph")
            && message.contains(variable)
            && message.contains(&format!("t = {t}")),
        "{message}"
    );
    assert_eq!(num(&s, "t_end"), last);
    assert!(pngs(&out).is_empty());
}

/// A run that fails before its first step leaves no stale results of an earlier run in its
/// folder, and its summary says why.
#[test]
fn a_setup_failure_replaces_earlier_results() {
    let case = Case::new();
    let out = case.path("o");
    let file = example("passive_v20.toml");
    case.run_ok(&[
        "run",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
        "--set",
        "stop_time=0.5",
        "--set",
        "stats_from=0.1",
    ]);
    assert_eq!(summary(&out)["status"], "ok");
    let err = case.run_err(&[
        "run",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
        "--set",
        "stop_time=0.5",
        "--set",
        "pantograph.m4=-1",
    ]);
    assert!(err.contains("pantograph") && err.contains("m4"), "{err}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert!(s["error"].as_str().unwrap().contains("m4"), "{}", s["error"]);
    assert!(!out.join("results.csv").exists(), "the earlier run's results.csv is still there");
}

// ---------------------------------------------------------------------------------------------
// SSP

#[test]
fn an_exported_ssp_runs_exactly_like_its_scenario() {
    let case = Case::new();
    let toml = example("dewire_v14.toml");
    let ssp = case.path("dewire.ssp");
    let out = case.actccs(&["export-ssp", &toml, ssp.to_str().unwrap()]);
    assert!(out.ok(), "{out:?}");
    let (a, b) = (case.path("from_toml"), case.path("from_ssp"));
    let sets = ["--no-plots", "--quiet"];
    case.run_ok(&[&["run", &toml, "--out", a.to_str().unwrap()][..], &sets].concat());
    case.run_ok(
        &[&["run", ssp.to_str().unwrap(), "--out", b.to_str().unwrap()][..], &sets].concat(),
    );
    let (ca, cb) = (
        std::fs::read(a.join("results.csv")).unwrap(),
        std::fs::read(b.join("results.csv")).unwrap(),
    );
    assert!(ca == cb, "results.csv from the SSP differs from the TOML's");
    Csv::read(&a.join("results.csv")).assert_grid(0.0, 0.001, 30_000);
    let (sa, sb) = (summary(&a), summary(&b));
    assert_eq!(sb["status"], "ok");
    assert_eq!(sb["scenario"]["name"], "dewire_v14");
    for k in summary_keys().filter(|k| !["scenario", "scenario_file"].contains(k)) {
        assert_eq!(sa[k], sb[k], "{k}");
    }
    assert!(
        sb["dewiring"].as_array().is_some_and(|events| !events.is_empty()),
        "the run crossed the gap: {}",
        sb["dewiring"]
    );
    assert_eq!(sb["scenario"]["stop_time"], 30.0);
}

fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, data) in entries {
        zip.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(data).unwrap();
    }
    zip.finish().unwrap();
}

/// The SSD of `ssp` with `edit` applied, packed again with its FMUs.
fn edited_ssp(ssp: &Path, out: &Path, edit: impl Fn(&str) -> String) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut entries: BTreeMap<String, Vec<u8>> = BTreeMap::new();
    for i in 0..zip.len() {
        let mut e = zip.by_index(i).unwrap();
        let mut bytes = Vec::new();
        std::io::copy(&mut e, &mut bytes).unwrap();
        entries.insert(e.name().to_string(), bytes);
    }
    let ssd = String::from_utf8(entries["SystemStructure.ssd"].clone()).unwrap();
    let edited = edit(&ssd);
    assert_ne!(edited, ssd, "the edit changed nothing");
    entries.insert("SystemStructure.ssd".into(), edited.into_bytes());
    let list: Vec<(&str, &[u8])> =
        entries.iter().map(|(k, v)| (k.as_str(), v.as_slice())).collect();
    write_zip(out, &list);
}

#[test]
fn hostile_ssp_packages_are_refused_and_write_nothing_outside() {
    let case = Case::new();
    let ssd = b"<?xml version=\"1.0\"?><ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\" name=\"evil\"/>";
    let outside = case.path("outside");
    std::fs::create_dir(&outside).unwrap();
    let absolute = outside.join("absolute_evil");
    let cases: [(&str, String); 3] = [
        ("dotdot.ssp", "../evil".to_string()),
        ("deep.ssp", "resources/../../../evil".to_string()),
        ("absolute.ssp", absolute.display().to_string()),
    ];
    for (file, entry) in &cases {
        let path = case.path(file);
        write_zip(
            &path,
            &[("SystemStructure.ssd", ssd.as_slice()), (entry.as_str(), b"pwned".as_slice())],
        );
        let err = case.run_err(&["run", path.to_str().unwrap(), "--out", "x", "--quiet"]);
        assert!(
            err.contains(file) && err.contains(entry.as_str()) && err.contains("refusing"),
            "{entry}: {err}"
        );
    }
    // ../evil from the extraction folder in TMPDIR, or further up, or the absolute path.
    for p in [case.path("evil"), case.dir.path().parent().unwrap().join("evil"), absolute] {
        assert!(!p.exists(), "{} was written", p.display());
    }
    assert!(std::fs::read_dir(&outside).unwrap().next().is_none());
    assert!(!case.path("x").exists());

    // A component whose source leaves the package.
    let good = case.path("good.ssp");
    let out = case.actccs(&["export-ssp", &example("passive_v20.toml"), good.to_str().unwrap()]);
    assert!(out.ok(), "{out:?}");
    for (name, source) in [
        ("escape.ssp", "../x.fmu"),
        ("escape2.ssp", "resources/../../Catenary.fmu"),
        ("abs.ssp", "/tmp/Catenary.fmu"),
        ("uri.ssp", "file:///tmp/Catenary.fmu"),
    ] {
        let bad = case.path(name);
        edited_ssp(&good, &bad, |ssd| {
            ssd.replace("source=\"resources/Catenary.fmu\"", &format!("source=\"{source}\""))
        });
        let err = case.run_err(&["run", bad.to_str().unwrap(), "--out", "x", "--quiet"]);
        assert!(err.contains(source), "{source}: {err}");
    }
    // Not a zip, no SSD, malformed SSD.
    case.write("text.ssp", "not a zip");
    let err = case.run_err(&["run", &case.path("text.ssp").display().to_string(), "--quiet"]);
    assert!(err.contains("text.ssp"), "{err}");
    write_zip(&case.path("empty.ssp"), &[("readme.txt", b"x".as_slice())]);
    let err = case.run_err(&["run", &case.path("empty.ssp").display().to_string(), "--quiet"]);
    assert!(err.contains("SystemStructure.ssd"), "{err}");
    write_zip(
        &case.path("broken.ssp"),
        &[(
            "SystemStructure.ssd",
            b"<ssd:System name=\"a\"><ssd:Elements></ssd:System>".as_slice(),
        )],
    );
    let err = case.run_err(&["run", &case.path("broken.ssp").display().to_string(), "--quiet"]);
    assert!(err.contains("SystemStructure.ssd"), "{err}");
    assert!(!case.path("x").exists());
}

#[test]
fn ssp_runs_take_set_overrides() {
    let case = Case::new();
    let ssp = case.path("p.ssp");
    let out = case.actccs(&[
        "export-ssp",
        &example("passive_v20.toml"),
        ssp.to_str().unwrap(),
        "--set",
        "catenary.c_w=120",
    ]);
    assert!(out.ok(), "{out:?}");
    let o = case.path("o");
    case.run_ok(&[
        "run",
        ssp.to_str().unwrap(),
        "--out",
        o.to_str().unwrap(),
        "--set",
        "stop_time=0.5",
        "--set",
        "stats_from=0",
        "--set",
        "step=0.0005",
        "--no-plots",
        "--quiet",
    ]);
    Csv::read(&o.join("results.csv")).assert_grid(0.0, 0.0005, 1000);
    assert_eq!(summary(&o)["scenario"]["instances"]["catenary"]["parameters"]["c_w"], 120.0);
    let err = case.run_err(&["run", ssp.to_str().unwrap(), "--quiet", "--set", "nobody.x=1"]);
    assert!(err.contains("nobody"), "{err}");
    // A parameter the export cannot represent is refused, not dropped.
    let err = case.run_err(&[
        "export-ssp",
        &example("passive_v20.toml"),
        case.path("q.ssp").to_str().unwrap(),
        "--set",
        "catenary.no_such=1",
    ]);
    assert!(err.contains("no_such"), "{err}");
    let err = case.run_err(&[
        "export-ssp",
        &example("passive_v20.toml"),
        case.path("q.ssp").to_str().unwrap(),
        "--set",
        "catenary.contact_model=1.5",
    ]);
    assert!(err.contains("contact_model"), "{err}");
    assert!(!case.path("q.ssp").exists());
}

// ---------------------------------------------------------------------------------------------
// Temporary folders

/// The children really put their unpacked FMUs into TMPDIR (so the emptiness checks after each
/// run mean something): with a TMPDIR that does not exist, a run cannot start.
#[test]
fn unpacked_fmus_live_in_tmpdir_and_are_removed() {
    let case = Case::new();
    let out = case
        .command(&[
            "run",
            &example("passive_v1.toml"),
            "--out",
            "o",
            "--quiet",
            "--no-plots",
            "--set",
            "stop_time=0.1",
        ])
        .env("TMPDIR", case.path("no_such_tmp"))
        .output()
        .unwrap();
    assert!(!out.status.success(), "the run did not need TMPDIR");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("no_such_tmp"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Success, failure mid-run, failure at setup, SSP: Case::actccs checks TMPDIR is empty after each.
    let ssp = case.path("p.ssp");
    assert!(case.actccs(&["export-ssp", &example("active_v20.toml"), ssp.to_str().unwrap()]).ok());
    case.run_ok(&[
        "run",
        ssp.to_str().unwrap(),
        "--out",
        "o1",
        "--quiet",
        "--no-plots",
        "--set",
        "stop_time=0.2",
        "--set",
        "stats_from=0",
    ]);
    case.run_err(&[
        "run",
        ssp.to_str().unwrap(),
        "--out",
        "o2",
        "--quiet",
        "--no-plots",
        "--set",
        "stop_time=0.2",
        "--set",
        "pantograph.m4=1e-9",
    ]);
    case.run_err(&[
        "run",
        ssp.to_str().unwrap(),
        "--out",
        "o3",
        "--quiet",
        "--no-plots",
        "--set",
        "pantograph.m4=-1",
    ]);
    case.run_ok(&[
        "run",
        &example("active_v20.toml"),
        "--out",
        "o4",
        "--quiet",
        "--set",
        "stop_time=0.2",
        "--set",
        "stats_from=0",
    ]);
}

// ---------------------------------------------------------------------------------------------
// The default study

#[test]
fn the_default_study_compares_passive_and_active() {
    let case = Case::new();
    let out = case.path("study");
    // Without ACTCCS_FMU_DIR: our FMUs are found beside the binary.
    let o = case
        .command(&[
            "run",
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--set",
            "stop_time=6",
            "--no-plots",
        ])
        .env_remove("ACTCCS_FMU_DIR")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_dir(&case.tmp).unwrap().next().is_none(), "temporary files left");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(stdout.contains("| F_contact mean [N] |"), "{stdout}");
    let (passive, active) = (summary(&out.join("passive_v20")), summary(&out.join("active_v20")));
    for (s, name) in [(&passive, "passive_v20"), (&active, "active_v20")] {
        assert_eq!(s["status"], "ok");
        assert_eq!(s["scenario"]["name"], name);
        assert_eq!(s["t_end"], 6.0);
        Csv::read(&out.join(name).join("results.csv")).assert_grid(0.0, 0.001, 6000);
    }
    let rows: BTreeMap<&str, Vec<&str>> = md
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| ---") && !l.starts_with("| statistic"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            (cells[0], cells[1..].to_vec())
        })
        .collect();
    let expected = [
        ("F_contact mean [N]", "F_contact_mean"),
        ("F_contact std [N]", "F_contact_std"),
        ("F_contact rms [N]", "F_contact_rms"),
        ("F_contact max [N]", "F_contact_max"),
        ("F_contact min [N]", "F_contact_min"),
        ("contact loss [%]", "contact_loss_pct"),
        ("separations", "n_separations"),
        ("largest gap [mm]", "gap_max_mm"),
        ("F_act min [N]", "F_act_min"),
        ("F_act max [N]", "F_act_max"),
    ];
    assert_eq!(rows.len(), expected.len(), "{md}");
    let shown = |v: &Value| v.as_f64().map_or_else(|| "–".to_string(), |x| format!("{x:.2}"));
    for (label, key) in expected {
        let cells = rows.get(label).unwrap_or_else(|| panic!("no row {label} in\n{md}"));
        assert_eq!(cells, &[shown(&passive[key]), shown(&active[key])], "{label}");
    }
    assert_eq!(rows["F_act min [N]"][0], "–", "the passive run has no actuator");
    assert_ne!(rows["F_contact mean [N]"][0], "–", "the passive window (t ≥ 6 s) has samples");
    // Each column's window is its own scenario's (passive 6 s, active 5 s), not one fixed label.
    let header = md.lines().find(|l| l.starts_with("| statistic")).expect("table header");
    let window = |s: &Value| s["scenario"]["stats_from"].as_f64().expect("stats_from");
    assert_eq!(
        header,
        format!(
            "| statistic | passive_v20 (t ≥ {} s) | active_v20 (t ≥ {} s) |",
            window(&passive),
            window(&active)
        ),
        "{md}"
    );
    assert_ne!(window(&passive), window(&active), "the example scenarios' windows differ");
    assert!(!out.join("comparison.png").exists(), "--no-plots");
}

/// Every path under `dir`, relative, sorted: what a command wrote there.
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap().to_path_buf());
        }
    }
    out.sort();
    out
}

/// A missing input file is a usage error (exit 2) that says "file not found" and writes
/// nothing: not a check FAIL about an unreadable archive with a report about it.
#[test]
fn a_missing_input_file_is_a_usage_error_that_writes_nothing() {
    let case = Case::new();
    let before = tree(case.dir.path());
    for args in [
        &["check", "nothere.fmu"][..],
        &["simulate", "nothere.fmu", "--out", "sim"],
        &["info", "nothere.fmu"],
        &["run", "nothere.toml", "--quiet"],
        &["run", "nothere.ssp", "--quiet"],
        &["monolithic", "nothere.toml"],
        &["export-ssp", "nothere.toml", "x.ssp"],
        &["design", "--actuator", "nothere.toml"],
    ] {
        let out = case.actccs(args);
        assert_eq!(out.code, Some(2), "actccs {args:?}:\n{out:?}");
        assert!(out.stderr.contains("nothere") && out.stderr.contains("file not found"), "{out:?}");
        assert!(!out.stdout.contains("FAIL"), "actccs {args:?}:\n{out:?}");
        assert_eq!(tree(case.dir.path()), before, "actccs {args:?} wrote something");
    }
}

/// The typos a newcomer makes in a scenario: an FMU name that is none of ours lists ours and
/// the closest; a parameter no variable has gets file:line:column and the closest variable.
#[test]
fn scenario_typos_get_where_and_did_you_mean() {
    let case = Case::new();
    let text = std::fs::read_to_string(examples_dir().join("normal_v20.toml")).unwrap();
    let line_of =
        |text: &str, needle: &str| text.lines().position(|l| l.contains(needle)).unwrap() + 1;

    let fmu = text.replace("fmu = \"Pantograph\"", "fmu = \"Pantograf\"");
    let file = case.write("pantograf.toml", &fmu);
    let err = case.run_err(&["run", &file, "--quiet"]);
    for name in ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"] {
        assert!(err.contains(name), "{name} listed: {err}");
    }
    assert!(err.contains("did you mean 'Pantograph'"), "{err}");
    assert!(err.contains(&format!("{file}:{}:", line_of(&fmu, "Pantograf"))), "{err}");

    let nested = text.replace("suspension = false", "suspention = false");
    let file = case.write("suspention.toml", &nested);
    let err = case.run_err(&["run", &file, "--quiet"]);
    let line = line_of(&nested, "suspention");
    let column = nested.lines().nth(line - 1).unwrap().find("suspention").unwrap() + 1;
    assert!(err.contains(&format!("{file}:{line}:{column}:")), "{err}");
    assert!(err.contains("'suspention'") && err.contains("did you mean 'suspension'"), "{err}");

    // From --set there is no position, but the suggestion still comes.
    let file = case.write("normal.toml", &text);
    let err = case.run_err(&["run", &file, "--quiet", "--set", "trolleybus.suspention=false"]);
    assert!(err.contains("did you mean 'suspension'"), "{err}");
}

/// `--stop-time 2` is no option of `run`: the answer is `--set stop_time=2`, not clap's
/// "use '-- --stop-time'".
#[test]
fn a_scenario_key_given_as_an_option_suggests_set() {
    let case = Case::new();
    let scenario = example("passive_v20.toml");
    for (args, want) in [
        (&["run", &scenario, "--stop-time", "2"][..], "--set stop_time=2"),
        (&["run", &scenario, "--step=0.002"], "--set step=0.002"),
        (&["monolithic", &scenario, "--start-time", "1"], "--set start_time=1"),
    ] {
        let out = case.actccs(args);
        assert_eq!(out.code, Some(2), "{out:?}");
        assert!(out.stderr.contains(want) && !out.stderr.contains("-- --"), "{out:?}");
    }
}

/// A snapshot time outside the run is refused before it runs, with both numbers.
#[test]
fn wire_shapes_outside_the_run_are_refused() {
    let case = Case::new();
    let scenario = example("passive_v20.toml");
    let args = ["run", &scenario, "--quiet", "--out", "ws", "--wire-shapes", "5"];
    let err = case.run_err(&[&args[..], &["--set", "stop_time=3"]].concat());
    assert!(err.contains("t = 5 s") && err.contains("3 s"), "{err}");
    assert!(!case.path("ws").exists(), "a refused run writes nothing");
}

/// The README's hint for a shorter run of examples/dewire_v14.toml gives a run with
/// statistics (exit 0), not an empty window (exit 3).
#[test]
fn the_readmes_stop_time_hint_works_on_its_example() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let at = readme.find("run examples/dewire_v14.toml").expect("the README's dewire example");
    let rest = &readme[at..];
    let hint = rest.find("--set stop_time=").map(|i| &rest[i + 6..]).expect("the stop_time hint");
    let set = hint.split('`').next().unwrap();
    let case = Case::new();
    let out = case.actccs(&[
        "run",
        &example("dewire_v14.toml"),
        "--set",
        set,
        "--quiet",
        "--no-plots",
        "--out",
        "d",
    ]);
    assert_eq!(out.code, Some(0), "--set {set}:\n{out:?}");
}

/// An SSP exported from a standard scenario lists its connections: the monolithic model takes
/// it as the standard system and gives the scenario's summary.
#[test]
fn monolithic_runs_an_exported_ssp_like_its_scenario() {
    let case = Case::new();
    let scenario = example("active_v20.toml");
    case.run_ok(&["export-ssp", &scenario, "s6.ssp"]);
    let sets = ["--set", "stop_time=0.3", "--set", "stats_from=0.1"];
    let ssp = case.run_ok(&[&["monolithic", "s6.ssp"][..], &sets].concat());
    let toml = case.run_ok(&[&["monolithic", &scenario][..], &sets].concat());
    assert_eq!(ssp.stdout, toml.stdout);
}

/// bench names what each of its times measures: a whole run, or the master alone.
#[test]
fn bench_says_what_each_time_measures() {
    let case = Case::new();
    let out = case.actccs(&["bench", "--quick", "--skip", "sweep", "--skip", "python"]);
    assert!(out.ok(), "{out:?}");
    let all = format!("{}{}", out.stdout, out.stderr);
    let header = all.lines().find(|l| l.trim_start().starts_with("ours")).expect("header");
    assert!(header.contains("whole run") && header.contains("master alone"), "{header}");
    for n in ["| 2 |", "| 3 |"] {
        let row = all.lines().find(|l| l.starts_with(n)).expect("row");
        assert!(row.contains("(master: init + steps)"), "{row}");
    }
    let row = all.lines().find(|l| l.starts_with("| 1 |")).expect("row 1");
    assert!(row.contains("(whole run)"), "{row}");
    // Issue 25: Model Exchange against Co-Simulation, a measured ratio.
    let row = all.lines().find(|l| l.starts_with("| 9 |")).expect("row 9");
    let ratio: f64 = row.split('|').nth(5).and_then(|c| c.trim().parse().ok()).expect(row);
    assert!(row.contains("Model Exchange") && ratio > 0.0, "{row}");
}
