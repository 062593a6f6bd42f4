//! `actccs simulate FILE.fmu`: the command line of [`actccs_cosim::simulate`].

use std::path::PathBuf;
use std::process::ExitCode;

use actccs_cosim::csv_io;
use actccs_cosim::import::{CallLogger, CallRecord, FmiType, LogRecord};
use actccs_cosim::model_exchange::{SolverKind, SolverOptions};
use actccs_cosim::simulate::{simulate, Ending, SimulateOptions, Simulation};
use actccs_cosim::spec::StartValue;

use crate::plot::{line_chart, Figure, Series};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// The .fmu file (FMI 2.0 Co-Simulation or Model Exchange).
    pub fmu: PathBuf,
    /// The interface to import by: co-simulation or model-exchange; default: Co-Simulation
    /// where the FMU declares it, else Model Exchange (as FMPy chooses).
    #[arg(long, value_name = "TYPE")]
    pub fmi_type: Option<String>,
    /// The Model Exchange solver: bdf (adaptive, stiff and non-stiff; the default), rk4 or
    /// euler (fixed step: --step).
    #[arg(long)]
    pub solver: Option<String>,
    /// Relative tolerance of the bdf solver; default: the DefaultExperiment's tolerance, else
    /// 1e-5.
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the bdf solver; default: rtol times each state's nominal value.
    #[arg(long)]
    pub atol: Option<f64>,
    /// Start time (s); default: the DefaultExperiment's, else 0.
    #[arg(long)]
    pub start_time: Option<f64>,
    /// Stop time (s); default: the DefaultExperiment's, else start + 1.
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// Communication step (s); default: the DefaultExperiment's stepSize, else (stop-start)/500.
    #[arg(long)]
    pub step: Option<f64>,
    /// Interval of the CSV rows (s), a multiple of the step; default: every step.
    #[arg(long)]
    pub output_interval: Option<f64>,
    /// A start value: NAME=VALUE (a number, true/false, text, an Enumeration item's name).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Inputs: a CSV with `time` and input names (Reals interpolated, others held).
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Variables to record, comma separated; default: every output.
    #[arg(long, value_delimiter = ',')]
    pub outputs: Vec<String>,
    /// Output folder (default ./actccs-out/<modelIdentifier>); the CSV is
    /// <modelIdentifier>_out.csv in it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The CSV to write instead of <out>/<modelIdentifier>_out.csv.
    #[arg(long)]
    pub output_file: Option<PathBuf>,
    /// Record the String outputs too (FMPy, and so the default, leaves them out: fmpy.read_csv
    /// cannot read a text column).
    #[arg(long)]
    pub keep_strings: bool,
    /// Instantiate with loggingOn and switch on every log category (fmi2SetDebugLogging).
    #[arg(long)]
    pub debug_logging: bool,
    /// Print every FMI call after fmi2Instantiate on stderr as it returns, with its arguments
    /// and status, as FMPy's --fmi-logging does: `[FMI] fmi2GetReal(c=0x…, vr=[3], nvr=1,
    /// value=[5.0]) -> OK`.
    #[arg(long)]
    pub fmi_logging: bool,
    /// Plot the recorded variables over time into FILE.png.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// Plot into <out>/<modelIdentifier>_out.png and open it with the desktop's viewer.
    #[arg(long)]
    pub show_plot: bool,
    /// No FMU log messages on stderr.
    #[arg(long)]
    pub quiet: bool,
}

fn print_log(log: &[LogRecord]) {
    for r in log {
        eprintln!("{}", r.line());
    }
}

/// The output folder: `--out`, else ./actccs-out/<modelIdentifier>.
fn out_dir(sim: &Simulation, args: &SimulateArgs) -> PathBuf {
    args.out.clone().unwrap_or_else(|| PathBuf::from("actccs-out").join(&sim.model_identifier))
}

/// Writes the CSV. With `--out` its lock is held already (`main`); the default folder (named
/// after the model identifier, known only now) is locked while the CSV is written.
fn write(sim: &Simulation, args: &SimulateArgs) -> Result<PathBuf, String> {
    let path = match &args.output_file {
        Some(file) => file.clone(),
        None => out_dir(sim, args).join(format!("{}_out.csv", sim.model_identifier)),
    };
    let _lock = match (&args.out, &args.output_file) {
        (None, None) => {
            Some(crate::out_lock::acquire(&out_dir(sim, args)).map_err(|e| e.to_string())?)
        }
        _ => None,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    csv_io::write(&path, &sim.names, &sim.rows).map_err(|e| e.to_string())?;
    Ok(path)
}

/// `--plot FILE.png` / `--show-plot`: the numeric columns over time, with the project's chart.
fn plot(sim: &Simulation, args: &SimulateArgs) -> Result<Option<PathBuf>, String> {
    let path = match (&args.plot, args.show_plot) {
        (Some(file), _) => file.clone(),
        (None, true) => out_dir(sim, args).join(format!("{}_out.png", sim.model_identifier)),
        (None, false) => return Ok(None),
    };
    let time: Vec<f64> = sim.rows.iter().map(|r| r.0).collect();
    let columns: Vec<(usize, Vec<f64>)> = (0..sim.names.len())
        .filter_map(|i| {
            let y: Option<Vec<f64>> = sim.rows.iter().map(|r| numeric(&r.1[i])).collect();
            y.map(|y| (i, y))
        })
        .collect();
    if columns.is_empty() {
        return Err(format!("--plot {}: no numeric variable was recorded", path.display()));
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let figure = Figure {
        title: &sim.model_name,
        x_label: "time (s)",
        y_label: "",
        series: columns
            .iter()
            .map(|(i, y)| Series { label: &sim.names[*i], x: &time, y })
            .collect(),
        vertical_markers: &[],
        shaded: &[],
    };
    line_chart(&path, &figure).map_err(|e| format!("--plot {}: {e}", path.display()))?;
    Ok(Some(path))
}

/// A CSV field as a number (Booleans as 0/1); None for text.
fn numeric(field: &str) -> Option<f64> {
    match field {
        "true" => Some(1.0),
        "false" => Some(0.0),
        f => f.parse().ok(),
    }
}

/// `--show-plot`: the desktop's viewer (xdg-open); where there is none, the PNG's path.
fn show(path: &std::path::Path) {
    match std::process::Command::new("xdg-open").arg(path).spawn() {
        Ok(_) => println!("opened {} with xdg-open", path.display()),
        Err(e) => eprintln!("cannot show {} (xdg-open: {e}): open it yourself", path.display()),
    }
}

/// `--fmi-logging`: one line on stderr per FMI call, as it returns, as FMPy prints it.
fn fmi_call_printer() -> CallLogger {
    CallLogger(std::sync::Arc::new(|call: &CallRecord<'_>| eprintln!("[FMI] {call}")))
}

pub fn main(args: &SimulateArgs) -> ExitCode {
    if let Some(e) = crate::input_file::missing(&args.fmu) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let _lock = match args.out.as_deref().map(crate::out_lock::acquire).transpose() {
        Ok(lock) => lock,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let fmi_type = match FmiType::from_arg(args.fmi_type.as_deref()) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let kind = match args.solver.as_deref().map(|s| (s, SolverKind::from_name(s))) {
        None => SolverKind::Bdf,
        Some((_, Some(kind))) => kind,
        Some((other, None)) => {
            eprintln!("error: --solver {other}: expected one of {}", SolverKind::NAMES.join(", "));
            return ExitCode::from(2);
        }
    };
    for (flag, value) in [("--rtol", args.rtol), ("--atol", args.atol)] {
        if value.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
            eprintln!("error: {flag} {}: must be a positive number", value.unwrap_or_default());
            return ExitCode::from(2);
        }
    }
    let mut opts = SimulateOptions {
        fmi_type,
        solver: SolverOptions { kind, rtol: args.rtol, atol: args.atol, step: None },
        start_time: args.start_time,
        stop_time: args.stop_time,
        step: args.step,
        output_interval: args.output_interval,
        input: args.input.clone(),
        outputs: args.outputs.clone(),
        keep_strings: args.keep_strings,
        debug_logging: args.debug_logging,
        call_logger: args.fmi_logging.then(fmi_call_printer),
        ..SimulateOptions::default()
    };
    if let Some(e) = actccs_cosim::fmi_version::unsupported(&args.fmu) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    for s in &args.set {
        let Some((name, value)) = s.split_once('=') else {
            eprintln!("error: --set {s}: expected NAME=VALUE");
            return ExitCode::from(2);
        };
        opts.start_values.insert(name.trim().to_string(), StartValue::parse(value));
    }
    match simulate(&args.fmu, &opts) {
        Ok(sim) => {
            if !args.quiet {
                print_log(&sim.log);
            }
            let path = match write(&sim, args) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            };
            let plotted = match plot(&sim, args) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            };
            let t_end = sim.rows.last().map_or(sim.start_time, |r| r.0);
            match &sim.ending {
                Ending::Completed => println!("completed at t = {t_end} s"),
                Ending::Terminated(t) => println!(
                    "terminated by instance '{}' at t = {} s: {}",
                    t.instance, t.time, t.message
                ),
            }
            println!("wrote {} ({} rows)", path.display(), sim.rows.len());
            if let Some(png) = plotted {
                println!("plotted {}", png.display());
                if args.show_plot {
                    show(&png);
                }
            }
            ExitCode::SUCCESS
        }
        Err(failure) => {
            if let Some(sim) = &failure.partial {
                if !args.quiet {
                    print_log(&sim.log);
                }
                match write(sim, args) {
                    Ok(p) => eprintln!("the rows before the failure are in {}", p.display()),
                    Err(e) => eprintln!("error: {e}"),
                }
            }
            eprintln!("error: {}", failure.error);
            ExitCode::FAILURE
        }
    }
}
