//! A general FMI 2.0 Co-Simulation master library: import any FMI 2.0 CS FMU ([`import`]),
//! check its conformance ([`check`]), connect instances into a [`system::System`] on a signal
//! bus from a [`spec::SystemSpec`], and step it with an [`algorithm::Algorithm`] (Gauss–Seidel,
//! Jacobi, or one of your own) on an integer nanosecond grid in one loop that observers watch
//! ([`run_loop`]). It knows
//! nothing of the trolleybus: the `actccs` CLI and its studies are built on top of it, and any
//! Rust program can co-simulate any FMUs with it. The FMI 2.0 names and the state machine it
//! reads and checks FMUs by are the standard's tables in `actccs-fmi2-spec`, the same ones our
//! exporter uses; the C types are `actccs-fmi-sys`'s, shared with the exporter too, so this
//! crate depends on neither the exporter nor a command-line parser.
//!
//! # Usage
//!
//! Describe the system (FMU files, start values, connections, times), build it, initialize,
//! run it over a grid with observers, terminate:
//!
//! ```no_run
//! use actccs_cosim::algorithm::{self, Algorithm, GaussSeidel};
//! use actccs_cosim::error::RunError;
//! use actccs_cosim::run_loop::{self, Grid, Observer};
//! use actccs_cosim::spec::{InstanceSpec, StartValue, SystemSpec};
//! use actccs_cosim::system::{Bus, System};
//!
//! /// Prints one signal at every communication point.
//! struct Print(actccs_cosim::system::Signal);
//!
//! impl Observer for Print {
//!     fn on_step(&mut self, _k: u64, t: f64, bus: &Bus) -> Result<(), RunError> {
//!         println!("{t} {}", bus.value(self.0));
//!         Ok(())
//!     }
//! }
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let instance = |name: &str, fmu: &str| InstanceSpec {
//!     name: name.into(),
//!     fmu: fmu.into(),
//!     not_found_hint: String::new(),
//!     start_values: Default::default(),
//!     import: Default::default(),
//! };
//! let mut producer = instance("producer", "Producer.fmu");
//! producer.start_values.insert("gain".into(), StartValue::Real(2.0));
//! let spec = SystemSpec {
//!     file: "my program".into(),
//!     start_time: 0.0,
//!     stop_time: 1.0,
//!     instances: vec![producer, instance("consumer", "Consumer.fmu")],
//!     connections: vec![("producer.y".into(), "consumer.u".into())],
//! };
//! // Signals to observe besides the connected ones, as "instance.variable".
//! let mut system = System::build(&spec, &["consumer.z".to_string()])?;
//! let mut gauss_seidel = GaussSeidel::default();
//! gauss_seidel.setup(&system)?;
//! gauss_seidel.initialize(&mut system, 10)?;
//! let grid = Grid::new(spec.start_time, spec.stop_time, 0.01, false)?;
//! let mut print = Print(system.signals["consumer.z"]);
//! let end = run_loop::run(&mut system, &mut gauss_seidel, &grid, &mut [&mut print], None)?;
//! algorithm::terminate(&mut system)?;
//! println!("{}: {} steps to t = {} s", end.status.word(), end.steps, end.t_end);
//! # Ok(())
//! # }
//! ```
//!
//! `examples/mixed_system.rs` runs our HalfTrolleybus with a third-party (pythonfmu) FMU this
//! way; tests/python/test_third_party.py checks its results against the third-party model.
//! The workspace's `tests/own_algorithm.rs` plugs in an algorithm of its own through the same
//! trait, from outside this crate.

pub mod algorithm;
pub mod check;
pub mod cross_check;
pub mod csv_io;
pub mod error;
pub mod fmi_version;
pub mod fmu_cache;
pub mod import;
pub mod info;
pub mod info3;
pub mod model_exchange;
pub mod run_loop;
pub mod simulate;
pub mod spec;
pub mod system;
