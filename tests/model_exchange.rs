//! Model Exchange FMUs of another exporter (tests/fixtures/me, C, built at test time) run by
//! the importer's own integrator: `actccs simulate` against closed forms (the bouncing ball's
//! impacts, Dahlquist's exp(-t), step events at the step that crosses the threshold, the
//! stair's time events and its request to end), and a system of one Model Exchange and two
//! Co-Simulation FMUs stepped by the master, the Model Exchange one FMI 2.0 or FMI 3.0 (the
//! same C built with -DFMI3, tests/fixtures/me/me3_fmu.h). tests/python/test_model_exchange.py
//! compares the same FMUs, both editions, with FMPy's CVode.

use std::path::{Path, PathBuf};
use std::process::Command;

use actccs::algorithm::{self, Algorithm, GaussSeidel};
use actccs::model_exchange::{SolverKind, SolverOptions};
use actccs::run_loop::{self, Grid, Observer};
use actccs::spec::{InstanceSpec, StartValue, SystemSpec};
use actccs::system::{Bus, Signal, System};

mod common;
use common::{c_fmu, c_fmu3_with};

/// The model `id` of tests/fixtures/me as an FMI 2.0 FMU in `dir`.
fn me_fmu(dir: &Path, id: &str) -> PathBuf {
    let xml = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/me/{id}.xml"));
    c_fmu(dir, &format!("me/{id}.c"), id, &std::fs::read_to_string(xml).unwrap())
}

/// The model `id` of tests/fixtures/me as an FMI 3.0 FMU in `dir` (`<id>3.xml`).
fn me3_fmu(dir: &Path, id: &str) -> PathBuf {
    let xml = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/me/{id}3.xml"));
    c_fmu3_with(dir, &format!("me/{id}.c"), id, &std::fs::read_to_string(xml).unwrap(), &["-DFMI3"])
}

/// `actccs simulate ARGS --output-file dir/out.csv`: the exit code, stdout+stderr, the rows.
fn simulate(dir: &Path, args: &[&str]) -> (Option<i32>, String, Vec<Vec<f64>>) {
    let csv = dir.join("out.csv");
    let _ = std::fs::remove_file(&csv);
    let out = Command::new(env!("CARGO_BIN_EXE_actccs"))
        .arg("simulate")
        .args(args)
        .arg("--output-file")
        .arg(&csv)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    let rows = std::fs::read_to_string(&csv)
        .map(|t| {
            t.lines().skip(1).map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect()
        })
        .unwrap_or_default();
    (out.status.code(), text, rows)
}

/// The times recorded twice in a row: the events (before and after the event iteration).
fn event_times(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.windows(2).filter(|w| w[0][0] == w[1][0]).map(|w| w[0][0]).collect()
}

#[test]
fn the_bouncing_balls_impacts_are_the_closed_forms() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "BouncingBall");
    let fmu = fmu.to_str().unwrap();
    // A Model-Exchange-only FMU is imported as one without --fmi-type (as FMPy chooses).
    for solver in ["bdf", "rk4"] {
        let (code, text, rows) =
            simulate(tmp.path(), &[fmu, "--solver", solver, "--rtol", "1e-10", "--step", "0.001"]);
        assert_eq!(code, Some(0), "{text}");
        let events = event_times(&rows);
        let (g, e) = (9.81f64, 0.7f64);
        let v1 = (2.0 * g).sqrt();
        let mut exact = vec![v1 / g];
        while exact.len() < 6 {
            exact.push(exact.last().unwrap() + 2.0 * e.powi(exact.len() as i32) * v1 / g);
        }
        assert!(events.len() >= 6, "{solver}: {events:?}");
        for (got, want) in events.iter().zip(&exact) {
            assert!((got - want).abs() < 1e-6, "{solver}: impact at {got}, closed form {want}");
        }
        // After each impact the ball rises at e times its impact speed (h is column 1, v 2).
        let after = rows.windows(2).find(|w| w[0][0] == w[1][0]).unwrap();
        assert!((after[1][2] - e * v1).abs() < 1e-6 * v1, "{solver}: {after:?}");
        assert!(after[0][1].abs() < 1e-9 && after[0][2] < 0.0, "{solver}: {after:?}");
    }
}

#[test]
fn dahlquist_is_exp_of_minus_t_and_step_events_reset_it() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "Dahlquist");
    let fmu = fmu.to_str().unwrap();
    for args in [
        &["--solver", "bdf", "--rtol", "1e-12", "--atol", "1e-14"][..],
        &["--solver", "rk4", "--step", "0.001", "--output-interval", "0.1"][..],
    ] {
        let (code, text, rows) = simulate(tmp.path(), &[&[fmu][..], args].concat());
        assert_eq!(code, Some(0), "{text}");
        assert_eq!(rows.len(), 101, "{args:?}");
        for r in &rows {
            assert!((r[1] - (-r[0]).exp()).abs() < 1e-8, "{args:?}: x({}) = {}", r[0], r[1]);
        }
    }
    // Euler at 0.01: the step event comes at the first step end with x < 0.5.
    let (code, text, rows) = simulate(
        tmp.path(),
        &[
            fmu,
            "--solver",
            "euler",
            "--step",
            "0.01",
            "--stop-time",
            "3",
            "--set",
            "reset_below=0.5",
        ],
    );
    assert_eq!(code, Some(0), "{text}");
    let mut x = 1.0f64;
    let mut t = 0.0f64;
    let mut expected = Vec::new();
    while t < 3.0 - 1e-9 {
        x *= 1.0 - 0.01;
        t += 0.01;
        if x < 0.5 {
            expected.push(t);
            x = 1.0;
        }
    }
    let events = event_times(&rows);
    assert_eq!(events.len(), expected.len(), "{events:?} vs {expected:?}");
    for (got, want) in events.iter().zip(&expected) {
        assert!((got - want).abs() < 1e-9, "{events:?} vs {expected:?}");
    }
    let reset = rows.windows(2).find(|w| w[0][0] == w[1][0]).unwrap();
    assert!(reset[0][1] < 0.5 && reset[1][1] == 1.0, "{reset:?}");
}

#[test]
fn the_stairs_time_events_and_its_request_to_end() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "Stair");
    let fmu = fmu.to_str().unwrap();
    let (code, text, rows) = simulate(tmp.path(), &[fmu, "--step", "0.25"]);
    assert_eq!(code, Some(0), "{text}");
    // Every second, the stop time too (its time event is due there, as FMPy finds).
    assert_eq!(event_times(&rows), (1..=10).map(f64::from).collect::<Vec<_>>());
    for r in &rows {
        // The counter is 1 + the whole seconds passed (before an event, the older value).
        assert!(r[1] == 1.0 + r[0].floor() || r[1] == r[0], "{r:?}");
    }
    let (code, text, rows) = simulate(tmp.path(), &[fmu, "--step", "0.25", "--set", "stop_at=4"]);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("terminated") && text.contains("at t = 3 s"), "{text}");
    assert_eq!(rows.last().unwrap()[0], 3.0);
}

#[test]
fn wrong_interfaces_and_solvers_are_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me_fmu(tmp.path(), "Dahlquist");
    let fmu = fmu.to_str().unwrap();
    let (code, text, _) = simulate(tmp.path(), &[fmu, "--fmi-type", "co-simulation"]);
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("declares no <CoSimulation>"), "{text}");
    let (code, text, _) = simulate(tmp.path(), &[fmu, "--solver", "cvodes"]);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("--solver cvodes: expected one of euler, rk4, bdf"), "{text}");
    let (code, text, _) = simulate(tmp.path(), &[fmu, "--rtol", "-1"]);
    assert_eq!(code, Some(2), "{text}");
}

/// y = 2 u, a Co-Simulation FMU in C (tests/fixtures/strict_fmu.c).
fn gain_fmu(dir: &Path) -> PathBuf {
    c_fmu(
        dir,
        "strict_fmu.c",
        "Strict",
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Gain" guid="{7}">
  <CoSimulation modelIdentifier="Strict"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs><InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>"#,
    )
}

/// The sink's output at every communication point.
struct Record(Signal, Vec<(f64, f64)>);

impl Observer for Record {
    fn on_step(&mut self, _k: u64, t: f64, bus: &Bus) -> Result<(), actccs::error::RunError> {
        self.1.push((t, bus.value(self.0)));
        Ok(())
    }
}

/// Runs the mixed system (source -> plant -> sink, below) by Gauss-Seidel for 100 steps of
/// 0.01 s and checks sink.y = 2 x(t) = 2 (0.5 + 0.5 exp(-2 t)) at every communication point
/// within `tolerance`.
fn run_against_the_closed_form(system: &mut System, tolerance: f64) {
    let mut gs = GaussSeidel::default();
    gs.setup(system).unwrap();
    gs.initialize(system, 10).unwrap();
    let grid = Grid::new(0.0, 1.0, 0.01, false).unwrap();
    let mut record = Record(system.signals["sink.y"], Vec::new());
    let end = run_loop::run(system, &mut gs, &grid, &mut [&mut record], None).unwrap();
    algorithm::terminate(system).unwrap();
    assert_eq!((end.steps, record.1.len()), (100, 100));
    for &(t, y) in &record.1 {
        let exact = 2.0 * (0.5 + 0.5 * (-2.0 * t).exp());
        assert!((y - exact).abs() < tolerance, "sink.y({t}) = {y}, closed form {exact}");
    }
}

/// source (Co-Simulation, y = 2 * 0.5) -> u of Dahlquist (Model Exchange, k = 2) -> x ->
/// sink (Co-Simulation, y = 2 x): the input held over each step is the constant 1, so
/// x(t) = 0.5 + 0.5 exp(-2 t) and sink.y = 2 x(t) at every communication point, the Model
/// Exchange instance integrated by the master's own BDF inside each fmi2DoStep.
#[test]
fn model_exchange_and_co_simulation_fmus_mix_in_one_system() {
    let tmp = tempfile::tempdir().unwrap();
    let dahlquist = me_fmu(tmp.path(), "Dahlquist");
    let gain = gain_fmu(tmp.path());
    let instance = |name: &str, fmu: &Path, start: &[(&str, f64)]| InstanceSpec {
        name: name.into(),
        fmu: fmu.to_path_buf(),
        not_found_hint: String::new(),
        start_values: start.iter().map(|(n, v)| (n.to_string(), StartValue::Real(*v))).collect(),
        import: Default::default(),
    };
    let spec = SystemSpec {
        file: "model_exchange.rs".into(),
        start_time: 0.0,
        stop_time: 1.0,
        instances: vec![
            instance("sink", &gain, &[]),
            instance("plant", &dahlquist, &[("k", 2.0)]),
            instance("source", &gain, &[("u", 0.5)]),
        ],
        connections: vec![
            ("source.y".into(), "plant.u".into()),
            ("plant.x".into(), "sink.u".into()),
        ],
    };
    let mut system = System::build(&spec, &["sink.y".to_string()]).unwrap();
    let plant = system.instance_index("plant").unwrap();
    assert!(system.instances[plant].slave.is_model_exchange());
    assert!(!system.instances[0].slave.is_model_exchange());
    let tight =
        SolverOptions { kind: SolverKind::Bdf, rtol: Some(1e-10), atol: Some(1e-12), step: None };
    system.instances[plant].slave.set_solver_options(tight, None).unwrap();
    run_against_the_closed_form(&mut system, 1e-7);
    let integrator = system.instances[plant].slave.integrator().unwrap();
    assert!((integrator.t - 1.0).abs() < 1e-12, "{}", integrator.t);
}

/// A scenario that writes the mixed system of the test above: the Model Exchange instance
/// chosen and its integrator set by the instance's keys.
fn mixed_scenario(plant_keys: &str, sink_keys: &str) -> String {
    format!(
        r#"name = "mixed"
start_time = 0.0
stop_time = 1.0
step = 0.01
standard_connections = false
connections = [["source.y", "plant.u"], ["plant.x", "sink.u"]]
[instances.sink]
fmu = "Strict.fmu"
{sink_keys}
[instances.plant]
fmu = "Dahlquist.fmu"
parameters = {{ k = 2.0 }}
{plant_keys}
[instances.source]
fmu = "Strict.fmu"
parameters = {{ u = 0.5 }}
"#
    )
}

/// The scenario in `dir`, loaded and built (or the first error's message).
fn build_scenario(dir: &Path, text: &str) -> Result<System, String> {
    let file = dir.join("mixed.toml");
    std::fs::write(&file, text).unwrap();
    let loaded = actccs::scenario::load(&file, &[]).map_err(|e| e.to_string())?;
    System::build(&loaded.system_spec(), &["sink.y".to_string()]).map_err(|e| e.to_string())
}

/// `fmi_type = "model-exchange"` with `solver = "rk4"` and its step: the instance is
/// integrated by the master's RK4 at that step, and sink.y is the closed form 2 x(t).
#[test]
fn a_scenario_instance_chooses_model_exchange_and_its_solver() {
    let tmp = tempfile::tempdir().unwrap();
    me_fmu(tmp.path(), "Dahlquist");
    gain_fmu(tmp.path());
    let text = mixed_scenario("fmi_type = \"model-exchange\"\nsolver = \"rk4\"\nstep = 1e-4", "");
    let mut system = build_scenario(tmp.path(), &text).unwrap();
    let plant = system.instance_index("plant").unwrap();
    let integrator = system.instances[plant].slave.integrator().unwrap();
    assert_eq!(integrator.options.kind, SolverKind::Rk4);
    assert_eq!(integrator.options.step, Some(1e-4));
    run_against_the_closed_form(&mut system, 1e-9);
    // 100 communication steps of 0.01 s at RK4's 1e-4: 10,000 solver steps.
    let steps = system.instances[plant].slave.integrator().unwrap().steps;
    assert!((9_900..=10_100).contains(&steps), "{steps} RK4 steps");
}

#[test]
fn a_scenario_interface_the_fmu_does_not_declare_names_the_instance_and_file() {
    let tmp = tempfile::tempdir().unwrap();
    me_fmu(tmp.path(), "Dahlquist");
    gain_fmu(tmp.path());
    let build = |plant: &str, sink: &str| {
        build_scenario(tmp.path(), &mixed_scenario(plant, sink)).err().unwrap_or_default()
    };
    let e = build("", "fmi_type = \"model-exchange\"");
    assert!(e.contains("instance 'sink'") && e.contains("Strict.fmu"), "{e}");
    assert!(e.contains("<ModelExchange>"), "{e}");
    let e = build("fmi_type = \"co-simulation\"", "");
    assert!(e.contains("instance 'plant'") && e.contains("<CoSimulation>"), "{e}");
    // Solver options on an instance imported as Co-Simulation.
    let e = build("", "rtol = 1e-6");
    assert!(e.contains("instance 'sink'") && e.contains("imported as Co-Simulation"), "{e}");
    // Keys checked when the scenario is read, each named.
    let e = build("fmi_type = \"model-exchange\"\nsolver = \"dopri\"", "");
    assert!(e.contains("instances.plant.solver = \"dopri\"") && e.contains("mixed.toml"), "{e}");
    let e = build("fmi_type = \"me\"", "");
    assert!(e.contains("instances.plant.fmi_type = \"me\""), "{e}");
    let e = build("fmi_type = \"co-simulation\"\nsolver = \"rk4\"", "");
    assert!(e.contains("instances.plant") && e.contains("fmi_type = \"co-simulation\""), "{e}");
    let e = build("rtol = -1", "");
    assert!(e.contains("instances.plant.rtol = -1: must be positive"), "{e}");
}

/// The mixed scenario with the FMI 3.0 Dahlquist as the plant: `fmi_type = "model-exchange"`
/// makes it a unit the master integrates (fmi3UpdateDiscreteStates' event iteration,
/// fmi3GetContinuousStateDerivatives into the BDF) between the two FMI 2.0 Co-Simulation
/// gains, and sink.y is the closed form 2 x(t).
#[test]
fn a_scenario_mixes_an_fmi3_model_exchange_unit_with_co_simulation() {
    let tmp = tempfile::tempdir().unwrap();
    me3_fmu(tmp.path(), "Dahlquist");
    gain_fmu(tmp.path());
    let keys = "fmi_type = \"model-exchange\"\nrtol = 1e-10\natol = 1e-12";
    let mut system = build_scenario(tmp.path(), &mixed_scenario(keys, "")).unwrap();
    let plant = system.instance_index("plant").unwrap();
    assert!(matches!(system.instances[plant].slave, actccs::import::AnySlave::Fmi3(_)));
    assert!(system.instances[plant].slave.is_model_exchange());
    run_against_the_closed_form(&mut system, 1e-7);
    let integrator = system.instances[plant].slave.integrator().unwrap();
    assert!((integrator.t - 1.0).abs() < 1e-12, "{}", integrator.t);
    assert!(integrator.steps > 100, "{} BDF steps", integrator.steps);
}

/// Dahlquist's step events through fmi3CompletedIntegratorStep (the description declares
/// needsCompletedIntegratorStep): with Euler at 0.01 the reset comes at the first step end
/// with x < 0.5, as for FMI 2.0; and the FMI 3.0 bouncing ball's impacts are the closed forms.
#[test]
fn fmi3_step_and_state_events_are_the_closed_forms() {
    let tmp = tempfile::tempdir().unwrap();
    let fmu = me3_fmu(tmp.path(), "Dahlquist");
    let fmu = fmu.to_str().unwrap();
    let args = [fmu, "--solver", "euler", "--step", "0.01", "--stop-time", "1", "--set"];
    let (code, text, rows) = simulate(tmp.path(), &[&args[..], &["reset_below=0.5"]].concat());
    assert_eq!(code, Some(0), "{text}");
    // (1 - 0.01)^n < 0.5 first at n = 69.
    let n = (0..).find(|&n| 0.99f64.powi(n) < 0.5).unwrap();
    let events = event_times(&rows);
    assert!((events[0] - 0.01 * f64::from(n)).abs() < 1e-9, "{events:?}, n = {n}");
    let sub = tempfile::tempdir().unwrap();
    let ball = me3_fmu(sub.path(), "BouncingBall");
    let (code, text, rows) =
        simulate(sub.path(), &[ball.to_str().unwrap(), "--rtol", "1e-10", "--step", "0.001"]);
    assert_eq!(code, Some(0), "{text}");
    let v1 = (2.0f64 * 9.81).sqrt();
    let first = event_times(&rows)[0];
    assert!((first - v1 / 9.81).abs() < 1e-6, "first impact at {first}");
}
