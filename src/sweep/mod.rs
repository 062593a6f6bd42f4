//! `actccs sweep`: a parameter study over a grid of scenario overrides, each cell one ordinary
//! `run` (plots off, quiet), in parallel over the machine's cores; with `--shard I/N` a
//! deterministic subset for job arrays, joined again by `actccs sweep merge`. Without axes: the
//! risk map of thesis 4.4.4 (docs/model.md §8 S5) — passive pantograph, v = 14…22 m/s × rigid
//! hardware L_rh ∈ {0, 1.5, 6.5, 10, 12.5, 15} m. Documented in docs/sweep.md.

pub mod axes;
pub mod journal;
pub mod merge;
pub mod output;

use std::collections::BTreeSet;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::exit_code::Exit;
use crate::fmu_cache::FmuCache;
use crate::interrupt;
use crate::observer::statistics::Summary;
use crate::run::{run, RunOptions};
use crate::scenario::{from_text, Loaded, ScenarioError};

pub use axes::{cell_coordinates, parse_axes_file, parse_axis, Axis};
pub use journal::Journal;
pub use output::{CellResult, Metrics};

/// The default base scenario, compiled in so the default sweep runs from any folder.
pub const DEFAULT_BASE: &str = include_str!("../../examples/passive_v20.toml");
pub const DEFAULT_BASE_FILE: &str = "examples/passive_v20.toml";
/// Thesis Table 4.4.4 speeds and Table 4.4.3 hardware lengths.
pub const DEFAULT_AXES: [&str; 2] =
    ["trolleybus.v=14:22:1", "catenary.hardware_length=0,1.5,6.5,10,12.5,15"];
/// Version tag of the sweep files; part of the definition hash.
pub const FORMAT: &str = "actccs-sweep/1";
/// Most cells one sweep may have.
pub const MAX_CELLS: usize = 10_000_000;

/// A sweep that cannot be set up, run or merged.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepError(pub String);

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SweepError {}

impl From<RunError> for SweepError {
    fn from(e: RunError) -> Self {
        SweepError(e.to_string())
    }
}

impl From<ScenarioError> for SweepError {
    fn from(e: ScenarioError) -> Self {
        SweepError(e.to_string())
    }
}

impl From<String> for SweepError {
    fn from(e: String) -> Self {
        SweepError(e)
    }
}

pub(crate) fn io_error(path: &Path, e: impl fmt::Display) -> SweepError {
    SweepError(format!("{}: {e}", path.display()))
}

/// 64-bit FNV-1a, as 16 hex digits: stable across builds and platforms.
pub fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// What identifies a sweep: shards of one sweep have equal definitions (and hashes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Definition {
    pub format: String,
    /// The base scenario's file name (shown) and the hash of its text (compared).
    pub base: String,
    pub base_hash: String,
    /// `--set` overrides applied to every cell before the axis values.
    pub set: Vec<String>,
    pub axes: Vec<Axis>,
}

impl Definition {
    pub fn n_cells(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// FNV-1a of the definition's JSON.
    pub fn hash(&self) -> String {
        fnv1a(serde_json::to_string(self).unwrap_or_default().as_bytes())
    }

    /// The overrides of cell `index`: the global ones, then one per axis.
    pub fn overrides(&self, index: usize) -> Vec<String> {
        let coords = cell_coordinates(&self.axes, index);
        let mut o = self.set.clone();
        o.extend(self.axes.iter().zip(&coords).map(|(a, &i)| format!("{}={}", a.key, a.values[i])));
        o
    }

    /// `key=label` of each axis for cell `index`, for messages.
    pub fn describe(&self, index: usize) -> String {
        let coords = cell_coordinates(&self.axes, index);
        self.axes
            .iter()
            .zip(&coords)
            .map(|(a, &i)| format!("{}={}", a.key, a.label(i)))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The base scenario as text, so that each cell parses it with its own overrides.
#[derive(Debug, Clone)]
pub struct Base {
    pub text: String,
    pub file: String,
    pub base_dir: PathBuf,
}

impl Base {
    pub fn embedded() -> Base {
        Base {
            text: DEFAULT_BASE.to_string(),
            file: DEFAULT_BASE_FILE.to_string(),
            base_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("examples"),
        }
    }

    pub fn read(path: &Path) -> Result<Base, SweepError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| io_error(path, format!("cannot read: {e}")))?;
        Ok(Base {
            text,
            file: path.display().to_string(),
            base_dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        })
    }

    pub fn load(&self, overrides: &[String]) -> Result<Loaded, ScenarioError> {
        from_text(&self.text, self.file.clone(), self.base_dir.clone(), overrides)
    }
}

/// A sweep ready to run: the base and its definition.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub base: Base,
    pub definition: Definition,
}

impl Sweep {
    /// Builds and checks a sweep; nothing runs. Refuses duplicate axes, unknown scenario keys,
    /// unknown instances and parameters the instance's FMU does not have.
    pub fn new(base: Base, axes: Vec<Axis>, set: Vec<String>) -> Result<Sweep, SweepError> {
        if axes.is_empty() {
            return Err(SweepError("a sweep needs at least one axis".into()));
        }
        let mut seen = BTreeSet::new();
        for a in &axes {
            if !seen.insert(a.key.as_str()) {
                return Err(SweepError(format!("axis '{}' given twice", a.key)));
            }
        }
        // As a float: the product of a few axes can pass any integer type.
        let cells: f64 = axes.iter().map(|a| a.values.len() as f64).product();
        if cells > MAX_CELLS as f64 {
            let sizes: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
            return Err(SweepError(format!(
                "{cells} cells ({}), more than {MAX_CELLS}",
                sizes.join(" × ")
            )));
        }
        let name = Path::new(&base.file)
            .file_name()
            .map_or_else(|| base.file.clone(), |n| n.to_string_lossy().into_owned());
        let definition = Definition {
            format: FORMAT.into(),
            base: name,
            base_hash: fnv1a(base.text.as_bytes()),
            set,
            axes,
        };
        let sweep = Sweep { base, definition };
        sweep.validate()?;
        Ok(sweep)
    }

    fn validate(&self) -> Result<(), SweepError> {
        let loaded = self.base.load(&self.definition.set)?;
        let s = &loaded.scenario;
        let keys = serde_json::to_value(s).map_err(|e| SweepError(e.to_string()))?;
        let keys: Vec<String> = keys
            .as_object()
            .map(|m| m.keys().filter(|k| *k != "instances").cloned().collect())
            .unwrap_or_default();
        for axis in &self.definition.axes {
            match axis.key.split_once('.') {
                None if keys.contains(&axis.key) => {}
                None => {
                    return Err(SweepError(format!(
                        "axis '{}': not a scenario key ({})",
                        axis.key,
                        keys.join(", ")
                    )))
                }
                Some((instance, parameter)) => {
                    let Some(spec) = s.instances.get(instance) else {
                        let known: Vec<&str> = s.instances.keys().map(String::as_str).collect();
                        return Err(SweepError(format!(
                            "axis '{}': unknown instance '{instance}' (instances: {})",
                            axis.key,
                            known.join(", ")
                        )));
                    };
                    let path = loaded.fmu_file(&spec.fmu);
                    let md = crate::import::read_description(&path)
                        .map_err(|e| SweepError(format!("axis '{}': {e}", axis.key)))?;
                    if md.variable(parameter).is_none() {
                        return Err(SweepError(format!(
                            "axis '{}': instance '{instance}' ({}) has no variable '{parameter}'",
                            axis.key, md.co_simulation.model_identifier
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// The cells a shard runs: index % count == shard − 1; all cells without a shard.
    pub fn cells(&self, shard: Option<Shard>) -> Vec<usize> {
        let n = self.definition.n_cells();
        match shard {
            None => (0..n).collect(),
            Some(s) => (s.index - 1..n).step_by(s.count).collect(),
        }
    }
}

/// `--shard I/N`, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError(format!("--shard {text}: expected I/N with 1 <= I <= N"));
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    pub fn file_stem(&self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }
}

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    pub out_dir: PathBuf,
    pub jobs: usize,
    pub shard: Option<Shard>,
    /// Keep each run's folder (results.csv, summary.json, plots) in out_dir/runs/cell-NNNN.
    pub keep_runs: bool,
    pub quiet: bool,
    /// Go on from the journal of an interrupted run of the same sweep into the same folder.
    pub resume: bool,
}

/// The default number of parallel runs: the machine's available parallelism.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// One cell: the ordinary `run` of the base with the cell's overrides, taking the FMUs this
/// thread unpacked for earlier cells from `fmus`.
pub fn run_cell(
    sweep: &Sweep,
    index: usize,
    opts: &SweepOptions,
    fmus: &Arc<FmuCache>,
) -> CellResult {
    let attempt = || -> Result<Summary, String> {
        let mut loaded = sweep
            .base
            .load(&sweep.definition.overrides(index))
            .map_err(|e| RunError::from(e).to_string())?;
        if !opts.keep_runs {
            // Nobody reads the CSV of a run that is not kept (only its summary): write just its
            // first and last rows instead of one per step (a third of a 30 s cell's time).
            let s = &mut loaded.scenario;
            s.output_interval = Some(s.stop_time - s.start_time);
        }
        let (out_dir, _temp) = if opts.keep_runs {
            (opts.out_dir.join("runs").join(format!("cell-{index:04}")), None)
        } else {
            let t = crate::import::scratch::temp_dir("actccs-sweep-")
                .map_err(|e| format!("temporary folder: {e}"))?;
            (t.path().to_path_buf(), Some(t))
        };
        let run_opts = RunOptions {
            out_dir,
            quiet: true,
            plots: opts.keep_runs,
            fmus: Some(Arc::clone(fmus)),
            record_all: false,
        };
        run(&loaded, &run_opts)
            .and_then(|o| o.with_statistics(&loaded.file))
            .map(|o| o.summary)
            .map_err(|e| e.to_string())
    };
    match catch_unwind(AssertUnwindSafe(attempt)) {
        Ok(Ok(summary)) => CellResult::ok(index, &summary),
        Ok(Err(message)) => CellResult::failed(index, message),
        Err(payload) => {
            CellResult::failed(index, format!("panicked: {}", panic_message(payload.as_ref())))
        }
    }
}

/// Runs `cells` on `opts.jobs` threads; results in the order of `cells`, whatever the schedule.
/// Each finished cell goes to `journal` at once. After a stop request (SIGINT, SIGTERM) no
/// new cell starts, and the cells it interrupted are left out (a later `--resume` runs them).
pub fn run_cells(
    sweep: &Sweep,
    cells: &[usize],
    opts: &SweepOptions,
    journal: Option<&Journal>,
) -> Result<Vec<CellResult>, SweepError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .thread_name(|i| format!("sweep-{i}"))
        .build()
        .map_err(|e| SweepError(format!("thread pool: {e}")))?;
    let bar = if opts.quiet {
        ProgressBar::hidden()
    } else {
        let bar =
            ProgressBar::with_draw_target(Some(cells.len() as u64), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "sweep [{bar:40}] {pos}/{len} runs  {elapsed_precise}  eta {eta}  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar
    };
    let failed = AtomicUsize::new(0);
    let fmus = Arc::new(FmuCache::new());
    let results = pool.install(|| {
        cells
            .par_iter()
            .with_max_len(1)
            .map(|&i| {
                if interrupt::requested() {
                    return Ok(None);
                }
                let r = run_cell(sweep, i, opts, &fmus);
                if !r.ok && interrupt::requested() {
                    return Ok(None);
                }
                if let Some(j) = journal {
                    j.record(&sweep.definition, &r)?;
                }
                if !r.ok {
                    let n = failed.fetch_add(1, Ordering::Relaxed) + 1;
                    bar.set_message(format!("{n} failed"));
                    if !opts.quiet {
                        bar.println(format!(
                            "cell {i} ({}) failed: {}",
                            sweep.definition.describe(i),
                            r.error
                        ));
                    }
                }
                bar.inc(1);
                Ok(Some(r))
            })
            .collect::<Result<Vec<_>, SweepError>>()
    });
    bar.finish_and_clear();
    Ok(results?.into_iter().flatten().collect())
}

/// What a sweep or merge wrote.
#[derive(Debug, Clone)]
pub struct SweepReport {
    pub cells: usize,
    /// Cells an earlier, interrupted run had finished (`--resume`), not run again.
    pub from_journal: usize,
    pub failed: Vec<usize>,
    pub files: Vec<PathBuf>,
    pub seconds: f64,
}

/// Runs a sweep (or one shard of it) and writes its outputs into `opts.out_dir`.
pub fn execute(sweep: &Sweep, opts: &SweepOptions) -> Result<SweepReport, SweepError> {
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| io_error(&opts.out_dir, e))?;
    let cells = sweep.cells(opts.shard);
    let stem = opts.shard.map_or_else(|| "sweep".to_string(), |s| s.file_stem());
    let (journal, mut results) =
        Journal::open(&opts.out_dir, &stem, &sweep.definition, opts.resume)?;
    let wanted: BTreeSet<usize> = cells.iter().copied().collect();
    if let Some(r) = results.iter().find(|r| !wanted.contains(&r.index)) {
        return Err(SweepError(format!(
            "{}: cell {} is not one of this run's cells (another shard's journal?)",
            journal.path().display(),
            r.index
        )));
    }
    let finished: BTreeSet<usize> = results.iter().map(|r| r.index).collect();
    let from_journal = finished.len();
    let todo: Vec<usize> = cells.iter().copied().filter(|i| !finished.contains(i)).collect();
    let started = Instant::now();
    results.extend(run_cells(sweep, &todo, opts, Some(&journal))?);
    let seconds = started.elapsed().as_secs_f64();
    if interrupt::requested() {
        return Err(SweepError(format!(
            "interrupted: {} of {} cells finished, kept in {}; run the same command with \
             --resume to continue",
            results.len(),
            cells.len(),
            journal.path().display()
        )));
    }
    // Cell order, whatever order they finished in (or which run finished them).
    results.sort_by_key(|r| r.index);
    let failed: Vec<usize> = results.iter().filter(|r| !r.ok).map(|r| r.index).collect();
    let files = match opts.shard {
        Some(shard) => output::write_shard(&opts.out_dir, &sweep.definition, shard, &results)?,
        None => {
            let note = format!(
                "{} runs in {seconds:.1} s with {} parallel jobs.",
                results.len(),
                opts.jobs
            );
            output::write_outputs(&opts.out_dir, &sweep.definition, &results, &note)?
        }
    };
    journal.finish()?;
    Ok(SweepReport { cells: results.len(), from_journal, failed, files, seconds })
}

/// `actccs sweep` and `actccs sweep merge`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    #[command(flatten)]
    pub run: SweepRunArgs,
}

#[derive(clap::Args, Debug, Clone, Default)]
pub struct SweepRunArgs {
    /// Output folder [default: ./actccs-out/sweep].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Base scenario (TOML) [default: the compiled-in examples/passive_v20.toml].
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// An axis: NAME=START:STOP:STEP (inclusive) or NAME=V1,V2,... ; NAME is a scenario key or
    /// instance.parameter. Repeatable; the last axis varies fastest. Default: the thesis 4.4.4
    /// map, trolleybus.v=14:22:1 and catenary.hardware_length=0,1.5,6.5,10,12.5,15.
    #[arg(long = "axis", value_name = "NAME=VALUES")]
    pub axis: Vec<String>,
    /// Axes from a TOML file: [axes] "trolleybus.v" = [14, 15] (or "14:22:1"); before --axis.
    #[arg(long = "axes-file", value_name = "FILE")]
    pub axes_file: Option<PathBuf>,
    /// Override for every cell: instance.parameter=value or key=value.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Parallel runs [default: available parallelism].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only cells with index % N == I-1, into DIR/shard-I-of-N.csv (1-based I).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Keep each run's folder (results.csv, summary.json, plots) in DIR/runs/cell-NNNN.
    #[arg(long)]
    pub keep_runs: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Continue an interrupted sweep into the same --out: the cells its journal
    /// (DIR/sweep.csv.partial, or shard-I-of-N.csv.partial) holds are not run again.
    #[arg(long)]
    pub resume: bool,
}

#[derive(clap::Subcommand, Debug)]
pub enum SweepAction {
    /// Join shard results (folders holding shard-I-of-N.csv, or the CSV files) into one sweep.
    Merge {
        /// Shard folders or shard CSV files (a quoted glob such as 'dir/shard-*.csv' works too).
        #[arg(required = true, value_name = "DIR|CSV")]
        inputs: Vec<PathBuf>,
        /// Where the merged outputs go.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Builds the sweep the command line describes.
pub fn sweep_from_args(args: &SweepRunArgs) -> Result<Sweep, SweepError> {
    let base = match &args.scenario {
        Some(p) => Base::read(p)?,
        None => Base::embedded(),
    };
    let mut axes = match &args.axes_file {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).map_err(|e| io_error(p, format!("cannot read: {e}")))?;
            parse_axes_file(&text, &p.display().to_string())?
        }
        None => Vec::new(),
    };
    for a in &args.axis {
        axes.push(parse_axis(a)?);
    }
    if axes.is_empty() {
        axes = DEFAULT_AXES.iter().map(|a| parse_axis(a)).collect::<Result<_, _>>()?;
    }
    Sweep::new(base, axes, args.set.clone())
}

/// The folder a sweep command writes (its lock is taken before anything runs).
pub fn out_dir(args: &SweepArgs) -> PathBuf {
    match &args.action {
        Some(SweepAction::Merge { out, .. }) => out.clone(),
        None => args.run.out.clone().unwrap_or_else(|| PathBuf::from("actccs-out").join("sweep")),
    }
}

/// Prints the report; the exit status is `Failed` with a failed cell, `error_exit` on an
/// error.
fn finish(report: Result<SweepReport, SweepError>, what: &str, error_exit: Exit) -> Exit {
    match report {
        Ok(r) => {
            for f in &r.files {
                crate::outln!("wrote {}", f.display());
            }
            let resumed = match r.from_journal {
                0 => String::new(),
                n => format!(" ({n} from the journal)"),
            };
            crate::outln!(
                "{what}: {} cells{resumed}, {} failed, {:.1} s",
                r.cells,
                r.failed.len(),
                r.seconds
            );
            if r.failed.is_empty() {
                Exit::Ok
            } else {
                let list: Vec<String> = r.failed.iter().map(ToString::to_string).collect();
                eprintln!(
                    "error: {} cell(s) failed: {} (see the status and error columns)",
                    r.failed.len(),
                    list.join(", ")
                );
                Exit::Failed
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            error_exit
        }
    }
}

/// The `sweep` subcommand.
pub fn main(args: SweepArgs) -> Exit {
    let out_dir = out_dir(&args);
    match args.action {
        // A merge reads shards: what goes wrong is in them.
        Some(SweepAction::Merge { inputs, out }) => {
            let _lock = match crate::out_lock::take(&out_dir) {
                Ok(l) => l,
                Err(e) => return e,
            };
            finish(merge::merge(&inputs, &out), "merged", Exit::Refused)
        }
        None => {
            let a = args.run;
            let planned = (|| {
                let sweep = sweep_from_args(&a)?;
                let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
                let jobs = a.jobs.unwrap_or_else(default_jobs);
                if jobs == 0 {
                    return Err(SweepError("--jobs 0: at least one".into()));
                }
                Ok((sweep, shard, jobs))
            })();
            let (sweep, shard, jobs) = match planned {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: {e}");
                    return Exit::Refused;
                }
            };
            // Only now: a refused definition writes nothing, not even the folder. The shards of
            // one sweep write their own files into one folder at once (a job array): each takes
            // the lock of its own files, so only a second run of the same shard is refused.
            let lock_name = match &shard {
                Some(s) => format!(".actccs-shard-{}-of-{}.lock", s.index, s.count),
                None => crate::out_lock::LOCK_FILE.to_string(),
            };
            let _lock = match crate::out_lock::take_as(&out_dir, &lock_name) {
                Ok(l) => l,
                Err(e) => return e,
            };
            let options = SweepOptions {
                out_dir,
                jobs,
                shard,
                keep_runs: a.keep_runs,
                quiet: a.quiet,
                resume: a.resume,
            };
            finish(execute(&sweep, &options), "sweep", Exit::Failed)
        }
    }
}
