//! A system of FMUs from two exporters, built and run through the actccs-cosim API alone: our
//! `HalfTrolleybus` and a third-party FMU exported by pythonfmu (`Signals`, built from
//! tests/fixtures/pythonfmu by its build.py).
//!
//! ```sh
//! cargo run --release -p actccs-cosim --example mixed_system -- \
//!     target/fmu/HalfTrolleybus.fmu Signals.fmu [OUT.csv]
//! ```
//!
//! pythonfmu's Linux runtime does not link libpython: a Rust host must load it itself, e.g.
//! `LD_PRELOAD=$(python3 -c 'import sysconfig as s; print(s.get_config_var("LIBDIR") + "/" +
//! s.get_config_var("LDLIBRARY"))')`.
//!
//! The trolleybus position `x` drives the input `u` of Signals, whose `mode` Enumeration is set
//! by its item name (`Linear`: y integrates gain·u with explicit Euler steps). Jacobi: every FMU
//! steps with the outputs of the previous communication point. The program writes
//! `time,trolleybus.x,signals.y,signals.count` at every communication point to OUT.csv (or
//! stdout) and tells how the run ended on stderr.

use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

use actccs_cosim::algorithm::{self, Algorithm, Jacobi};
use actccs_cosim::error::RunError;
use actccs_cosim::run_loop::{self, Grid, Observer};
use actccs_cosim::spec::{InstanceSpec, StartValue, SystemSpec};
use actccs_cosim::system::{Bus, Signal, System};

/// The signals the program records, `instance.variable`.
const RECORDED: [&str; 3] = ["trolleybus.x", "signals.y", "signals.count"];

/// An observer that keeps one CSV row per communication point.
struct Csv {
    signals: Vec<Signal>,
    text: String,
}

impl Csv {
    fn row(&mut self, t: f64, bus: &Bus) {
        let _ = write!(self.text, "{t}");
        for s in &self.signals {
            let _ = write!(self.text, ",{}", bus.value(*s));
        }
        self.text.push('\n');
    }
}

impl Observer for Csv {
    fn on_start(&mut self, grid: &Grid, system: &System) -> Result<(), RunError> {
        self.row(grid.time(0), &system.bus);
        Ok(())
    }

    fn on_step(&mut self, _k: u64, t: f64, bus: &Bus) -> Result<(), RunError> {
        self.row(t, bus);
        Ok(())
    }
}

fn instance(name: &str, fmu: PathBuf, start: &[(&str, StartValue)]) -> InstanceSpec {
    InstanceSpec {
        name: name.into(),
        fmu,
        not_found_hint: String::new(),
        start_values: start.iter().map(|(k, v)| (k.to_string(), v.clone())).collect(),
        import: Default::default(),
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(trolleybus), Some(signals)) = (args.first(), args.get(1)) else {
        return Err("usage: mixed_system HalfTrolleybus.fmu Signals.fmu [OUT.csv]".into());
    };
    let spec = SystemSpec {
        file: "examples/mixed_system.rs".into(),
        start_time: 0.0,
        stop_time: 1.0,
        instances: vec![
            instance(
                "trolleybus",
                trolleybus.into(),
                &[("suspension", StartValue::Boolean(false))],
            ),
            instance(
                "signals",
                signals.into(),
                &[
                    ("mode", StartValue::String("Linear".into())),
                    ("gain", StartValue::Real(3.0)),
                    ("label", StartValue::String("mixed".into())),
                ],
            ),
        ],
        connections: vec![("trolleybus.x".into(), "signals.u".into())],
    };
    let observed: Vec<String> = RECORDED.iter().map(|s| s.to_string()).collect();
    let mut system = System::build(&spec, &observed)?;
    let mut jacobi = Jacobi::default();
    jacobi.setup(&system)?;
    jacobi.initialize(&mut system, 10)?;
    let grid = Grid::new(spec.start_time, spec.stop_time, 0.01, false)?;
    let signals: Vec<Signal> = RECORDED.iter().map(|s| system.signals[*s]).collect();
    let mut csv = Csv { signals, text: format!("time,{}\n", RECORDED.join(",")) };
    let end = run_loop::run(&mut system, &mut jacobi, &grid, &mut [&mut csv], None)?;
    algorithm::terminate(&mut system)?;
    eprintln!("{} after {} steps, t = {} s", end.status.word(), end.steps, end.t_end);
    if let run_loop::Status::Failed(e) = end.status {
        return Err(e.into());
    }
    match args.get(2) {
        Some(path) => std::fs::write(path, &csv.text)?,
        None => print!("{}", csv.text),
    }
    Ok(())
}
