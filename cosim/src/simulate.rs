//! One FMU on its own, as `fmpy simulate` and the FMI Cross-Check's `fmusim` run it: times from
//! the options or the FMU's DefaultExperiment, inputs from a cross-check `_in.csv` (Reals
//! interpolated, other types held), every output (or the chosen ones) recorded at every output
//! interval, the last step shortened to end at the stop time where the FMU can vary its step.
//! An FMU that asks to end (fmi2Discard with fmi2Terminated) ends the run normally.
//!
//! A Model Exchange FMU (`fmi_type`, or an FMU that declares only Model Exchange) is
//! integrated by the importer instead, and recorded as FMPy records it
//! ([`crate::model_exchange::simulate`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use actccs_fmi2_spec::{VarType, Variability};

use crate::algorithm::{self, Termination};
use crate::csv_io::InputTable;
use crate::error::RunError;
use crate::fmu_cache::FmuCache;
use crate::import::{AnyFmu, CallLogger, Causality, FmiType, LogRecord, ModelDescription};
use crate::model_exchange::SolverOptions;
use crate::spec::{InstanceSpec, StartValue, SystemSpec};
use crate::system::{Logging, Signal, System};

/// What to run; `None` takes the DefaultExperiment's value (FMPy's defaults where it has none:
/// start 0, stop start + 1, step (stop - start) / 500).
#[derive(Debug, Clone, Default)]
pub struct SimulateOptions {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
    /// A multiple of the step; default: every step.
    pub output_interval: Option<f64>,
    /// Start values by variable name.
    pub start_values: BTreeMap<String, StartValue>,
    pub input: Option<PathBuf>,
    /// Variables to record; empty: every output but the String ones (as FMPy records them).
    pub outputs: Vec<String>,
    /// With no `outputs` chosen, record the String outputs too.
    pub keep_strings: bool,
    /// fmi2Instantiate with loggingOn and fmi2SetDebugLogging(on, all categories), as FMPy's
    /// `--debug-logging`.
    pub debug_logging: bool,
    /// Told of every FMI call after fmi2Instantiate, as FMPy's `--fmi-logging`.
    pub call_logger: Option<CallLogger>,
    /// The interface to import by; None: Co-Simulation where declared, else Model Exchange.
    pub fmi_type: Option<FmiType>,
    /// How a Model Exchange FMU is integrated (its fixed step: `solver.step`, else `step`).
    pub solver: SolverOptions,
}

/// How the run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ending {
    Completed,
    Terminated(Termination),
}

/// The recorded run.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub model_name: String,
    /// The CoSimulation modelIdentifier (the default CSV is `<modelIdentifier>_out.csv`).
    pub model_identifier: String,
    /// The recorded variables (CSV columns after `time`).
    pub names: Vec<String>,
    /// `(time, fields)`: the fields as [`crate::system::Bus::write_field`] writes them.
    pub rows: Vec<(f64, Vec<String>)>,
    pub ending: Ending,
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    /// What the FMU logged during calls that succeeded.
    pub log: Vec<LogRecord>,
}

/// The times of a run: (start, stop, step), from the options, else the DefaultExperiment.
pub fn experiment_times(
    md: &ModelDescription,
    start: Option<f64>,
    stop: Option<f64>,
    step: Option<f64>,
) -> (f64, f64, f64) {
    let de = md.default_experiment.as_ref();
    let start = start.or(de.and_then(|d| d.start_time)).unwrap_or(0.0);
    let stop = stop.or(de.and_then(|d| d.stop_time)).unwrap_or(start + 1.0);
    let step = step.or(de.and_then(|d| d.step_size)).unwrap_or((stop - start) / 500.0);
    (start, stop, step)
}

pub use crate::model_exchange::simulate::Side;

/// The value of an input column at a time, in the variable's type.
struct InputColumn {
    column: usize,
    vr: u32,
    var_type: VarType,
    interpolate: bool,
}

/// Sets the inputs at `t`: `Side::After` all of them, a step at `t` taken (what a
/// Co-Simulation step starts with, and a Model Exchange event iteration at an input event);
/// `Side::Before` the interpolated ones only, before a step at `t` (what a Model Exchange
/// FMU sees at the end of an integration, as FMPy's `simulateME` sets them).
fn set_inputs(
    system: &mut System,
    table: &InputTable,
    inputs: &[InputColumn],
    t: f64,
    side: Side,
) -> Result<(), RunError> {
    let slave = &mut system.instances[0].slave;
    for i in inputs {
        let v = match side {
            Side::After => table.value(i.column, t, i.interpolate),
            Side::Before if i.interpolate => table.value_before(i.column, t),
            Side::Before => continue,
        };
        let vr = [i.vr];
        let result = match i.var_type {
            VarType::Real => slave.set_real(&vr, &[v]),
            VarType::Integer => slave.set_integer(&vr, &[v.round() as i32]),
            VarType::Boolean => slave.set_boolean(&vr, &[v != 0.0]),
            VarType::String => slave.set_string(&vr, &[table.text_value(i.column, t)]),
        };
        result.map_err(|e| RunError::Fmi { time: Some(t), error: e })?;
    }
    Ok(())
}

/// The input CSV: String inputs as text, Enumeration inputs by item name or value (FMPy's
/// input CSV carries both).
fn read_inputs(md: &ModelDescription, path: &Path) -> Result<InputTable, RunError> {
    let text = |name: &str| {
        md.variable(name).is_some_and(|v| {
            v.causality == Causality::Input
                && (v.var_type == VarType::String || md.enumeration_of(v).is_some())
        })
    };
    let mut table = InputTable::read_with_text(path, &text)?;
    for (c, name) in table.names.clone().iter().enumerate() {
        let Some(e) = md.variable(name).and_then(|v| md.enumeration_of(v)) else { continue };
        let values = table.text[c]
            .iter()
            .map(|field| {
                field.parse::<i32>().ok().or_else(|| e.value_of(field)).ok_or_else(|| {
                    let items: Vec<&str> = e.items.iter().map(|i| i.name.as_str()).collect();
                    RunError::Scenario {
                        file: path.display().to_string(),
                        message: format!(
                            "column '{name}': \"{field}\" is not an item of Enumeration '{}' ({})",
                            e.name,
                            items.join(", ")
                        ),
                    }
                })
            })
            .collect::<Result<Vec<i32>, RunError>>()?;
        table.columns[c] = values.into_iter().map(f64::from).collect();
    }
    Ok(table)
}

/// The inputs of `table`, each checked to be an input of the FMU that a CSV can carry.
fn input_columns(
    md: &ModelDescription,
    table: &InputTable,
    file: &str,
) -> Result<Vec<InputColumn>, RunError> {
    let refuse = |message: String| RunError::Scenario { file: file.to_string(), message };
    table
        .names
        .iter()
        .enumerate()
        .map(|(column, name)| {
            let var = md.variable(name).ok_or_else(|| {
                refuse(format!("column '{name}': {} has no such variable", md.model_name))
            })?;
            if var.causality != Causality::Input {
                let causality = var.causality.name();
                // "an output", "a parameter".
                let a = if causality.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
                return Err(refuse(format!(
                    "column '{name}': {a} {causality} {}, not an input",
                    var.var_type.name()
                )));
            }
            Ok(InputColumn {
                column,
                vr: var.value_reference,
                var_type: var.var_type,
                interpolate: var.var_type == VarType::Real
                    && var.variability == Variability::Continuous,
            })
        })
        .collect()
}

/// Runs `fmu` alone. An error before the first step leaves nothing; a failing step returns the
/// error with the rows so far in [`SimulateFailure::partial`].
pub fn simulate(fmu: &Path, opts: &SimulateOptions) -> Result<Simulation, SimulateFailure> {
    let file = fmu.display().to_string();
    let opened = AnyFmu::open_as(fmu, opts.fmi_type)
        .map_err(|e| SimulateFailure::early(RunError::Import(e)))?;
    let md = opened.description().clone();
    let interface = opened.interface();
    let model_identifier = match (interface, &md.model_exchange) {
        (FmiType::ModelExchange, Some(me)) => me.model_identifier.clone(),
        _ => md.co_simulation.model_identifier.clone(),
    };
    // The system is built from this opened copy (so it has the interface chosen here).
    let cache = FmuCache::new();
    cache.insert(fmu, std::sync::Arc::new(opened));
    let (start, stop, step) = experiment_times(&md, opts.start_time, opts.stop_time, opts.step);
    let refuse = |message: String| {
        SimulateFailure::early(RunError::Scenario { file: file.clone(), message })
    };
    let grid = crate::run_loop::Grid::new(
        start,
        stop,
        step,
        // The importer's integration ends anywhere: the last output interval may be shorter.
        md.co_simulation.can_handle_variable_communication_step_size
            || interface == FmiType::ModelExchange,
    )
    .map_err(refuse)?;
    let every = match opts.output_interval {
        None => 1,
        Some(dt) => {
            let ratio = dt / step;
            if !(dt.is_finite() && ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() < 1e-6) {
                return Err(refuse(format!(
                    "output interval {dt}: must be a positive multiple of the step {step}"
                )));
            }
            ratio.round() as u64
        }
    };
    let table = opts
        .input
        .as_deref()
        .map(|path| read_inputs(&md, path))
        .transpose()
        .map_err(SimulateFailure::early)?;
    let inputs = match (&table, &opts.input) {
        // A column error names the input file, where the column is.
        (Some(t), Some(path)) => {
            input_columns(&md, t, &path.display().to_string()).map_err(SimulateFailure::early)?
        }
        _ => Vec::new(),
    };
    let names: Vec<String> = if opts.outputs.is_empty() {
        // FMPy records no String output by default: a text column would make the CSV
        // unreadable to fmpy.read_csv.
        md.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .filter(|v| opts.keep_strings || v.var_type != VarType::String)
            .map(|v| v.name.clone())
            .collect()
    } else {
        opts.outputs.clone()
    };
    let instance = md.model_name.clone();
    let mut start_values = opts.start_values.clone();
    if let Some(t) = &table {
        // The inputs' values at the start time are their start values (set before
        // initialization, as FMPy does).
        for i in &inputs {
            let v = t.value(i.column, start, i.interpolate);
            let value = match i.var_type {
                VarType::Real => StartValue::Real(v),
                VarType::Integer => StartValue::Integer(v.round() as i64),
                VarType::String => StartValue::String(t.text_value(i.column, start).to_string()),
                VarType::Boolean => StartValue::Boolean(v != 0.0),
            };
            start_values.insert(t.names[i.column].clone(), value);
        }
    }
    let spec = SystemSpec {
        file: file.clone(),
        start_time: start,
        stop_time: stop,
        instances: vec![InstanceSpec {
            name: instance.clone(),
            fmu: fmu.to_path_buf(),
            not_found_hint: String::new(),
            start_values,
            import: Default::default(),
        }],
        connections: Vec::new(),
    };
    let observed: Vec<String> = names.iter().map(|n| format!("{instance}.{n}")).collect();
    let mut system = build(&spec, &observed, opts, &cache).map_err(SimulateFailure::early)?;
    if opts.debug_logging {
        system.instances[0]
            .slave
            .set_debug_logging(true, &[])
            .map_err(|e| SimulateFailure::early(RunError::Fmi { time: None, error: e }))?;
    }
    if interface == FmiType::ModelExchange {
        system.instances[0]
            .slave
            .set_solver_options(opts.solver.clone(), Some(opts.solver.step.unwrap_or(step)))
            .map_err(|e| SimulateFailure::early(RunError::Fmi { time: None, error: e }))?;
    }
    algorithm::initialize(&mut system, &[0], 1).map_err(SimulateFailure::early)?;
    let signals: Vec<Signal> = observed.iter().map(|n| system.signals[n]).collect();
    let mut sim = Simulation {
        model_name: md.model_name.clone(),
        model_identifier,
        names,
        rows: Vec::new(),
        ending: Ending::Completed,
        start_time: start,
        stop_time: stop,
        step,
        log: Vec::new(),
    };
    let record = |system: &System, t: f64, rows: &mut Vec<(f64, Vec<String>)>| {
        rows.push((t, fields(&system.bus, &signals)));
    };
    let fail = |sim: Simulation, system: &mut System, error: RunError| {
        let mut sim = sim;
        sim.log = system.instances[0].slave.take_log();
        SimulateFailure { error, partial: Some(Box::new(sim)) }
    };
    record(&system, start, &mut sim.rows);
    let n = grid.n_steps;
    if interface == FmiType::ModelExchange {
        let times: Vec<f64> =
            (1..=n).filter(|k| k % every == 0 || *k == n).map(|k| grid.time(k)).collect();
        let mut set = |system: &mut System, t: f64, side: Side| match &table {
            Some(table) => set_inputs(system, table, &inputs, t, side),
            None => Ok(()),
        };
        let table_inputs = table.as_ref().map(|table| {
            let held: Vec<usize> =
                inputs.iter().filter(|i| !i.interpolate).map(|i| i.column).collect();
            crate::model_exchange::simulate::Inputs { set: &mut set, events: table.events(&held) }
        });
        match crate::model_exchange::simulate::run(
            &mut system,
            &times,
            &signals,
            &mut sim.rows,
            table_inputs,
        ) {
            Ok(ending) => sim.ending = ending,
            Err(e) => return Err(fail(sim, &mut system, e)),
        }
        if let Err(e) = algorithm::terminate(&mut system) {
            return Err(fail(sim, &mut system, e));
        }
        sim.log = system.instances[0].slave.take_log();
        return Ok(sim);
    }
    for k in 0..n {
        let (t_ns, h_ns) = grid.step(k);
        let t = algorithm::seconds(t_ns);
        if let Some(table) = &table {
            if let Err(e) = set_inputs(&mut system, table, &inputs, t, Side::After) {
                return Err(fail(sim, &mut system, e));
            }
        }
        let inst = &mut system.instances[0];
        if let Err(e) = inst.slave.do_step(t, algorithm::seconds(h_ns)) {
            match algorithm::termination(inst, t, e) {
                Ok(end) => {
                    // The outputs are valid at the last successful time: its row ends the CSV.
                    if let Err(e) = inst.read_outputs(&mut system.bus) {
                        return Err(fail(
                            sim,
                            &mut system,
                            RunError::Fmi { time: Some(t), error: e },
                        ));
                    }
                    if sim.rows.last().is_some_and(|(last, _)| *last >= end.time) {
                        sim.rows.pop();
                    }
                    record(&system, end.time, &mut sim.rows);
                    sim.ending = Ending::Terminated(end);
                    break;
                }
                Err(e) => return Err(fail(sim, &mut system, e)),
            }
        }
        let t_next = algorithm::seconds(t_ns + h_ns);
        if let Err(e) = system.instances[0].read_outputs(&mut system.bus) {
            return Err(fail(sim, &mut system, RunError::Fmi { time: Some(t_next), error: e }));
        }
        if (k + 1) % every == 0 || k + 1 == n {
            record(&system, t_next, &mut sim.rows);
        }
    }
    if let Err(e) = algorithm::terminate(&mut system) {
        return Err(fail(sim, &mut system, e));
    }
    sim.log = system.instances[0].slave.take_log();
    Ok(sim)
}

/// The CSV fields of `signals` on `bus` (a row after its time).
pub(crate) fn fields(bus: &crate::system::Bus, signals: &[Signal]) -> Vec<String> {
    signals
        .iter()
        .map(|&s| {
            let mut field = String::new();
            bus.write_field(s, &mut field);
            field
        })
        .collect()
}

/// The system of one FMU. An FMU that refuses fmi2Instantiate with logging off often says
/// nothing (pythonfmu's, for one): then it is instantiated again with logging on, and the error
/// quotes what it logged.
fn build(
    spec: &SystemSpec,
    observed: &[String],
    opts: &SimulateOptions,
    cache: &FmuCache,
) -> Result<System, RunError> {
    let logging = Logging { logging_on: opts.debug_logging, calls: opts.call_logger.clone() };
    match System::build_logging(spec, observed, Some(cache), &logging) {
        Err(RunError::Fmi { error, .. })
            if !logging.logging_on && error.function == "fmi2Instantiate" =>
        {
            let again = Logging { logging_on: true, ..logging };
            match System::build_logging(spec, observed, Some(cache), &again) {
                Err(again @ RunError::Fmi { .. }) => Err(again),
                _ => Err(RunError::Fmi { time: None, error }),
            }
        }
        other => other,
    }
}

/// A failed [`simulate`]: the error, and what was recorded before it (None when the run did
/// not start).
#[derive(Debug)]
pub struct SimulateFailure {
    pub error: RunError,
    pub partial: Option<Box<Simulation>>,
}

impl SimulateFailure {
    fn early(error: RunError) -> SimulateFailure {
        SimulateFailure { error, partial: None }
    }
}
