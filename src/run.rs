//! One scenario run: build the system, initialize, step, and write what an engineer looks at —
//! `results.csv`, `summary.json` (docs/model.md §7) and the plots. A failure mid-run still leaves a
//! valid CSV up to the last completed step and a summary that says why the run stopped.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use crate::algorithm::{self, seconds};
use crate::error::RunError;
use crate::fmu_cache::FmuCache;
use crate::observer::statistics::{Sample, Statistics, StatsConfig, Summary};
use crate::report;
use crate::scenario::Loaded;
use crate::system::{Signal, System};

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    /// No progress bar.
    pub quiet: bool,
    /// Write the PNG figures.
    pub plots: bool,
    /// Where to take unpacked FMUs from (a sweep's, shared by its runs); None: this run
    /// unpacks its own.
    pub fmus: Option<Arc<FmuCache>>,
}

/// The recorded series the figures are drawn from (at the CSV's output interval).
#[derive(Debug, Clone, Default)]
pub struct Recorded {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}

impl Recorded {
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.columns[i].as_slice())
    }
}

/// What a completed run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub summary: Summary,
    pub recorded: Recorded,
    pub out_dir: PathBuf,
}

/// The catenary monitors recorded by default, beside every connected signal.
const MONITORS: &[&str] = &[
    "F_contact",
    "contact",
    "gap",
    "risk",
    "dewired",
    "n_separations",
    "n_arcs",
    "t_loss",
    "t_arcing",
    "gap_max",
];

/// Variables the statistics read at every communication point, when the instance exists.
const STATS_VARIABLES: &[&str] = &[
    "catenary.F_contact",
    "catenary.contact",
    "catenary.wire_present",
    "catenary.gap",
    "catenary.risk",
    "catenary.dewired",
    "trolleybus.x",
    "controller.F_act",
    "controller.mode",
    "pantograph.v_head",
    "pantograph.v_act",
    "trolleybus.a2",
];

/// The CSV columns: the scenario's, or every connected signal and the catenary monitors.
fn csv_columns(loaded: &Loaded) -> Vec<String> {
    let s = &loaded.scenario;
    if !s.outputs.is_empty() {
        return s.outputs.clone();
    }
    let mut cols: Vec<String> = Vec::new();
    for (from, _) in s.all_connections() {
        if !cols.contains(&from) {
            cols.push(from);
        }
    }
    if s.instances.contains_key("catenary") {
        for m in MONITORS {
            let name = format!("catenary.{m}");
            if !cols.contains(&name) {
                cols.push(name);
            }
        }
    }
    cols
}

/// Reads the statistics' variables off the bus.
struct StatsProbe {
    f_contact: Signal,
    contact: Signal,
    wire_present: Signal,
    gap: Signal,
    risk: Signal,
    f_act: Option<Signal>,
    mode: Option<Signal>,
    v_head: Option<Signal>,
    v_act: Option<Signal>,
    a2: Option<Signal>,
    x: Option<Signal>,
    dewired: Option<Signal>,
}

impl StatsProbe {
    fn new(system: &System, vehicle_moves: bool) -> Option<StatsProbe> {
        let get = |n: &str| system.signals.get(n).copied();
        Some(StatsProbe {
            f_contact: get("catenary.F_contact")?,
            contact: get("catenary.contact")?,
            wire_present: get("catenary.wire_present")?,
            gap: get("catenary.gap")?,
            risk: get("catenary.risk")?,
            f_act: get("controller.F_act"),
            mode: get("controller.mode"),
            v_head: get("pantograph.v_head"),
            v_act: get("pantograph.v_act"),
            a2: get("trolleybus.a2").filter(|_| vehicle_moves),
            x: get("trolleybus.x"),
            dewired: get("catenary.dewired"),
        })
    }

    fn sample(&self, t: f64, system: &System) -> Sample {
        let bus = &system.bus;
        let opt = |s: Option<Signal>| s.map(|s| bus.value(s));
        Sample {
            t,
            f_contact: bus.value(self.f_contact),
            contact: bus.value(self.contact) != 0.0,
            wire_present: bus.value(self.wire_present) != 0.0,
            gap: bus.value(self.gap),
            risk: bus.value(self.risk) as i32,
            f_act: opt(self.f_act),
            mode: opt(self.mode).map(|m| m as i32),
            v_head: opt(self.v_head).unwrap_or(0.0),
            v_act: opt(self.v_act),
            a2: opt(self.a2),
            x: opt(self.x).unwrap_or(0.0),
            dewired: opt(self.dewired).is_some_and(|d| d != 0.0),
        }
    }
}

fn progress_bar(quiet: bool, steps: u64) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar
}

/// Writes the summary file, with the scenario and how the run ended.
pub fn write_summary(
    out_dir: &Path,
    loaded: &Loaded,
    summary: &Summary,
    failure: Option<&str>,
    t_end: f64,
) -> Result<(), RunError> {
    let path = out_dir.join("summary.json");
    let mut value = serde_json::to_value(summary).map_err(|e| RunError::io(&path, e))?;
    if let Some(map) = value.as_object_mut() {
        map.insert("status".into(), json!(if failure.is_some() { "failed" } else { "ok" }));
        map.insert("error".into(), json!(failure));
        map.insert("t_end".into(), json!(t_end));
        map.insert("scenario_file".into(), json!(loaded.file));
        map.insert(
            "scenario".into(),
            serde_json::to_value(&loaded.scenario).map_err(|e| RunError::io(&path, e))?,
        );
    }
    let text = serde_json::to_string_pretty(&value).map_err(|e| RunError::io(&path, e))?;
    std::fs::write(&path, text + "\n").map_err(|e| RunError::io(&path, e))
}

/// Runs one scenario into `opts.out_dir`.
pub fn run(loaded: &Loaded, opts: &RunOptions) -> Result<RunOutcome, RunError> {
    let scenario = &loaded.scenario;
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| RunError::io(&opts.out_dir, e))?;
    let columns = csv_columns(loaded);
    let mut observed = columns.clone();
    for v in STATS_VARIABLES {
        let instance = v.split_once('.').map(|(i, _)| i).unwrap_or_default();
        if scenario.instances.contains_key(instance) && !observed.iter().any(|o| o == v) {
            observed.push(v.to_string());
        }
    }
    // A previous run's results in this folder must not pass for this one's: the CSV goes now,
    // and a run that fails before its first step still writes a summary that says why.
    let csv_path = opts.out_dir.join("results.csv");
    match std::fs::remove_file(&csv_path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(RunError::io(&csv_path, e))
        }
        _ => {}
    }
    report::remove_run_figures(&opts.out_dir)?;
    let setup = System::build_with(&loaded.system_spec(), &observed, opts.fmus.as_deref())
        .and_then(|mut system| {
            let order = system.gauss_seidel_order();
            algorithm::initialize(&mut system, &order, scenario.init_iterations)?;
            Ok((system, order))
        })
        .map_err(|e| e.in_scenario(&loaded.file));
    let (mut system, order) = match setup {
        Ok(ready) => ready,
        Err(e) => {
            let empty = Statistics::new(StatsConfig {
                stats_from: scenario.stats_from,
                step: scenario.step,
            })
            .summary();
            // The setup error is the one to report, even if the summary cannot be written.
            let _ = write_summary(
                &opts.out_dir,
                loaded,
                &empty,
                Some(&e.to_string()),
                scenario.start_time,
            );
            return Err(e);
        }
    };

    let vehicle_moves = scenario.instances.get("trolleybus").is_some_and(|t| {
        t.parameters.get("suspension").and_then(toml::Value::as_bool).unwrap_or(true)
    });
    let probe = StatsProbe::new(&system, vehicle_moves);
    let mut stats =
        Statistics::new(StatsConfig { stats_from: scenario.stats_from, step: scenario.step });

    let file = File::create(&csv_path).map_err(|e| RunError::io(&csv_path, e))?;
    let mut csv = csv::Writer::from_writer(BufWriter::new(file));
    let header: Vec<&str> =
        std::iter::once("time").chain(columns.iter().map(String::as_str)).collect();
    csv.write_record(&header).map_err(|e| RunError::io(&csv_path, e))?;
    let column_signals: Vec<Signal> = columns.iter().map(|c| system.signals[c]).collect();
    let (start_ns, step_ns, n_steps) = scenario.time_grid();
    let every = scenario.output_every();
    // Every row the loop records (t = start, every `every`-th step, the last), reserved up front
    // so that recording does not reallocate during the run.
    let rows = 1 + (n_steps / every + 1) as usize;
    let mut recorded = Recorded {
        names: columns.clone(),
        time: Vec::with_capacity(rows),
        columns: (0..columns.len()).map(|_| Vec::with_capacity(rows)).collect(),
    };
    // The row's fields, each formatted into its own reused String: no allocation per row.
    let mut row: Vec<String> = (0..=columns.len()).map(|_| String::with_capacity(32)).collect();
    let mut record_row = |t: f64,
                          system: &System,
                          csv: &mut csv::Writer<BufWriter<File>>,
                          recorded: &mut Recorded|
     -> Result<(), RunError> {
        use std::fmt::Write as _;
        row[0].clear();
        let _ = write!(row[0], "{t}");
        recorded.time.push(t);
        for (i, s) in column_signals.iter().enumerate() {
            let v = system.bus.value(*s);
            row[i + 1].clear();
            let _ = write!(row[i + 1], "{v}");
            recorded.columns[i].push(v);
        }
        csv.write_record(&row).map_err(|e| RunError::io(&csv_path, e))
    };

    record_row(seconds(start_ns), &system, &mut csv, &mut recorded)?;
    if let Some(p) = &probe {
        stats.push(&p.sample(seconds(start_ns), &system));
    }
    let bar = progress_bar(opts.quiet, n_steps);
    bar.set_prefix(scenario.name.clone());
    let started = Instant::now();
    let mut shown = false;
    let mut failure: Option<RunError> = None;
    let mut t_end = seconds(start_ns);
    for k in 0..n_steps {
        let t_ns = start_ns + k as i64 * step_ns;
        if let Err(e) = algorithm::step(&mut system, scenario.algorithm, &order, t_ns, step_ns) {
            failure = Some(e.in_scenario(&loaded.file));
            break;
        }
        let t = seconds(t_ns + step_ns);
        t_end = t;
        if let Some(p) = &probe {
            stats.push(&p.sample(t, &system));
        }
        if (k + 1) % every == 0 || k + 1 == n_steps {
            record_row(t, &system, &mut csv, &mut recorded)?;
        }
        if k % 256 == 0 {
            if !shown && !opts.quiet && started.elapsed() > Duration::from_secs(1) {
                bar.set_draw_target(ProgressDrawTarget::stderr());
                shown = true;
            }
            bar.set_position(k);
        }
    }
    bar.finish_and_clear();
    csv.flush().map_err(|e| RunError::io(&csv_path, e))?;
    let summary = stats.summary();
    let message = failure.as_ref().map(|e| e.to_string());
    write_summary(&opts.out_dir, loaded, &summary, message.as_deref(), t_end)?;
    if let Some(e) = failure {
        return Err(e);
    }
    algorithm::terminate(&mut system).map_err(|e| e.in_scenario(&loaded.file))?;
    let outcome = RunOutcome { summary, recorded, out_dir: opts.out_dir.clone() };
    if opts.plots {
        report::plot_run(&outcome, loaded, &mut system)?;
    }
    Ok(outcome)
}
