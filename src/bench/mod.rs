//! `actccs bench`: how fast the co-simulation is, side by side in one run on one machine, for
//! the PA-I run at 20 m/s (examples/active_v20.toml: 30 s, 1 ms communication step, 0.1 ms
//! internal step):
//!
//! 1. the co-simulation through the four FMUs with the Rust master against its limit: the same
//!    models stepped in-process with the same arithmetic and no FMI ([`limit`]; the fused
//!    monolithic RK4 of [`fused`] is timed beside it as the accuracy reference);
//! 2. the Rust master against libcosim (libcosimpy) running the exported SSP;
//! 3. the Rust master against a plain FMPy master loop on the same FMUs;
//! 4. the Rust master against ecos (ecospy) running the exported SSP;
//! 5. the risk-map sweep (54 runs) on 2 threads against 1, and against 54 single runs;
//!
//! and how the master's cost grows with the simulated time, the communication step, and the
//! dynamic wire's spans and elements. The
//! Python contenders run as subprocesses (tools/bench/*.py) and time themselves; every time
//! is the best of N repetitions. Results go to stdout (`--json`: one JSON object) and into
//! the generated section of docs/performance.md. See docs/performance.md.

pub mod fused;
pub mod limit;
pub mod measure;
pub mod report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde::Serialize;

use crate::scenario::{self, Algorithm, Loaded};
use measure::{GrowthKind, GrowthPoint, GrowthRow, InProcess, MasterPhases, SweepTimes, Timing};

/// The thesis risk map (the default `actccs sweep`).
const SWEEP_AXES: [&str; 2] =
    ["trolleybus.v=14:22:1", "catenary.hardware_length=0,1.5,6.5,10,12.5,15"];
/// `--quick`: 6 cells.
const QUICK_SWEEP_AXES: [&str; 2] = ["trolleybus.v=14,18,22", "catenary.hardware_length=0,10"];
const QUICK_STOP: f64 = 3.0;
/// The quick sweep's statistics start here, inside its 3 s cells: the base scenario's own
/// `stats_from` (5–6 s) lies past their end and would leave every cell an empty window.
const QUICK_STATS_FROM: f64 = 1.0;

#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// The scenario [default: examples/active_v20.toml].
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Repetitions of each contender (the best counts) [default: 3; --quick: 1].
    #[arg(long)]
    pub repeat: Option<usize>,
    /// Repetitions of the sweep measurements (each: 1 thread, 2 threads, single runs).
    #[arg(long, default_value_t = 1)]
    pub sweep_repeat: usize,
    /// Under a minute: 3 s simulated, 6 sweep cells of 3 s, 1 repetition, a small growth
    /// table; docs/performance.md is not written unless --doc is given.
    #[arg(long)]
    pub quick: bool,
    /// Print one JSON object (the ratios and their timings) to stdout; the table goes to stderr.
    #[arg(long)]
    pub json: bool,
    /// Python with fmpy, libcosimpy and ecospy [default: $ACTCCS_PYTHON, else ./.venv/bin/python].
    #[arg(long)]
    pub python: Option<PathBuf>,
    /// Folder of libcosim_run.py, fmpy_run.py and ecos_run.py [default: ./tools/bench, else the
    /// source tree's].
    #[arg(long)]
    pub tools: Option<PathBuf>,
    /// Markdown file whose generated section is replaced [default: docs/performance.md; not
    /// written with --quick unless given].
    #[arg(long)]
    pub doc: Option<PathBuf>,
    /// Do not write the markdown file.
    #[arg(long)]
    pub no_doc: bool,
    /// Parts to leave out: python, sweep, growth (comma-separated or repeated).
    #[arg(long, value_delimiter = ',')]
    pub skip: Vec<String>,
}

/// Everything one bench run measured.
#[derive(Debug, Clone, Serialize)]
pub struct Results {
    pub quick: bool,
    pub scenario: String,
    pub stop_time: f64,
    pub step: f64,
    pub internal_step: f64,
    pub repeat: usize,
    pub cores: usize,
    pub cpu: String,
    /// 1-, 5-, 15-minute load averages before and after.
    pub load_before: [f64; 3],
    pub load_after: [f64; 3],
    pub date_utc: String,
    /// The command line, and this process's scheduling priority (nice; with autogroup
    /// scheduling the session's autogroup nice is what counts against other sessions).
    pub command: String,
    pub priority: String,
    /// Ratio 1: `run()` over the limit ([`limit::simulate`]).
    pub cosim_over_limit: f64,
    /// The accuracy reference (the fused RK4, [`fused::simulate`]) over the limit: what the
    /// more accurate method costs, for comparison (no target).
    pub accuracy_reference_over_limit: f64,
    /// The same run with the dynamic wire (`catenary.wire_model=1`) over the quasi-static one.
    pub dynamic_wire_over_quasi_static: f64,
    /// The same run with our FMI 3.0 FMUs (`fmi_version=3`, target/fmu3) over FMI 2.0's
    /// (issue 24: at most 1.05).
    pub fmi3_over_fmi2: f64,
    /// The same run with the Pantograph and the HalfTrolleybus imported as Model Exchange (the
    /// master's BDF integrates them) over all Co-Simulation (issue 25: measured, no target).
    pub model_exchange_over_co_simulation: f64,
    pub libcosim_over_ours: Option<f64>,
    pub fmpy_over_ours: Option<f64>,
    pub ecos_over_ours: Option<f64>,
    pub sweep_speedup_2cores: Option<f64>,
    pub sweep_over_singles: Option<f64>,
    pub timings: Timings,
    pub growth: Vec<GrowthRow>,
    /// c(h) = a + b/h seconds per simulated second: [a, b].
    pub growth_fit: Option<[f64; 2]>,
    /// The dynamic wire: c = a + b·elements seconds per simulated second: [a, b].
    pub growth_element_fit: Option<[f64; 2]>,
    pub notes: Vec<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Timings {
    /// Ratio 1, ours: `run` with statistics (CSV: first and last row only).
    pub ours_run: Timing,
    /// `ours_run` with the dynamic wire (`catenary.wire_model=1`, docs/model.md §3.6).
    pub ours_run_dynamic_wire: Timing,
    /// `ours_run` with our FMI 3.0 FMUs (`fmi_version=3`).
    pub ours_run_fmi3: Timing,
    /// `ours_run` with the Pantograph and HalfTrolleybus as Model Exchange
    /// (`instances.<name>.fmi_type = "model-exchange"`).
    pub ours_run_model_exchange: Timing,
    /// `run` as `actccs run --no-plots` does it by default: a CSV row every step.
    pub ours_run_csv_every_step: Timing,
    /// Ratio 1, the limit: the co-simulation's arithmetic without FMI (`bench::limit`).
    pub limit: Timing,
    /// The accuracy reference: the fused monolithic RK4 (`bench::fused`), for comparison.
    pub accuracy_reference: Timing,
    /// The reference monolithic simulation the fused one equals (`monolithic::simulate`).
    pub monolithic_reference: Timing,
    /// Ratios 2 and 3, ours: the master's initialization and steps (Jacobi, as libcosim).
    pub ours_master_jacobi: Timing,
    pub ours_master_jacobi_phases: MasterPhases,
    pub ours_master_gauss_seidel: Timing,
    pub ours_master_gauss_seidel_phases: MasterPhases,
    pub libcosim: Option<Timing>,
    pub libcosim_timed: Option<String>,
    pub fmpy: Option<Timing>,
    pub fmpy_timed: Option<String>,
    pub ecos: Option<Timing>,
    pub ecos_timed: Option<String>,
    pub sweep: Option<SweepTimes>,
}

fn load_average() -> [f64; 3] {
    let text = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let mut it = text.split_whitespace().map(|w| w.parse::<f64>().unwrap_or(f64::NAN));
    [it.next().unwrap_or(f64::NAN), it.next().unwrap_or(f64::NAN), it.next().unwrap_or(f64::NAN)]
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

/// UTC date and time of now, `YYYY-MM-DD HH:MM`.
fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil from days (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02}", rem / 3600, rem % 3600 / 60)
}

/// "nice N" of this process, and its autogroup's where the kernel has them.
fn priority() -> String {
    let nice = std::fs::read_to_string("/proc/self/stat").ok().and_then(|s| {
        s.rsplit_once(')').and_then(|(_, rest)| rest.split_whitespace().nth(16).map(str::to_string))
    });
    let autogroup =
        std::fs::read_to_string("/proc/self/autogroup").ok().map(|s| s.trim().to_string());
    match (nice, autogroup) {
        (Some(n), Some(a)) => format!("nice {n}; {a}"),
        (Some(n), None) => format!("nice {n}"),
        _ => "unknown".into(),
    }
}

/// A file of the source tree, relative to the working directory if it is there.
fn source_path(relative: &str) -> PathBuf {
    let here = PathBuf::from(relative);
    if here.exists() {
        here
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
    }
}

fn python_interpreter(args: &BenchArgs) -> Option<PathBuf> {
    if let Some(p) = &args.python {
        return Some(p.clone());
    }
    if let Some(p) = std::env::var_os("ACTCCS_PYTHON") {
        return Some(PathBuf::from(p));
    }
    [
        PathBuf::from(".venv/bin/python"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"),
    ]
    .into_iter()
    .find(|p| p.is_file())
}

/// The growth table's points: the simulated time and the communication step, then the dynamic
/// wire (`catenary.wire_model=1`) with more spans meshed ahead of the head (the element
/// length kept) and with shorter elements (the spans kept). Elements of the dynamic wire:
/// spans meshed (behind + the head's + ahead) × span_length / wire_element.
fn growth_points(base: &Loaded, quick: bool) -> Result<Vec<GrowthPoint>, String> {
    let step_points: Vec<(f64, f64)> = if quick {
        vec![(1.0, 1e-3), (3.0, 1e-3), (3.0, 5e-4), (3.0, 2e-3), (3.0, 5e-3)]
    } else {
        vec![(3.0, 1e-3), (10.0, 1e-3), (30.0, 1e-3), (30.0, 5e-4), (30.0, 2e-3), (30.0, 5e-3)]
    };
    let mut points: Vec<GrowthPoint> = step_points
        .into_iter()
        .map(|(stop_time, step)| GrowthPoint {
            kind: GrowthKind::Step,
            stop_time,
            step,
            set: Vec::new(),
            elements: None,
            label: String::new(),
        })
        .collect();
    let (span, wire) =
        (crate::instance_params::span(base)?.span_length, crate::instance_params::wire(base)?);
    let (element, behind, ahead) = (wire.element, wire.behind as f64, wire.ahead as f64);
    let stop = if quick { 1.0 } else { 3.0 };
    let dynamic = |kind, ahead: f64, element: f64| {
        let spans = behind + 1.0 + ahead;
        GrowthPoint {
            kind,
            stop_time: stop,
            step: 1e-3,
            set: vec![
                "catenary.wire_model=1".to_string(),
                format!("catenary.wire_spans_ahead={ahead}"),
                format!("catenary.wire_element={element}"),
            ],
            elements: Some((spans * span / element).round()),
            label: format!("dynamic wire, {spans} spans, {element} m"),
        }
    };
    for ahead in [1.0, 3.0, 6.0] {
        points.push(dynamic(GrowthKind::Spans, ahead, element));
    }
    for e in [2.0 * element, element / 2.0] {
        points.push(dynamic(GrowthKind::ElementLength, ahead, e));
    }
    Ok(points)
}

fn say(json: bool, text: &str) {
    if json {
        eprintln!("{text}");
    } else {
        crate::outln!("{text}");
    }
}

/// Runs the bench.
pub fn bench(args: &BenchArgs) -> Result<Results, String> {
    let skip = |what: &str| args.skip.iter().any(|s| s.trim() == what);
    let repeat = args.repeat.unwrap_or(if args.quick { 1 } else { 3 }).max(1);
    let scenario_path =
        args.scenario.clone().unwrap_or_else(|| source_path("examples/active_v20.toml"));
    let base = scenario::load(&scenario_path, &[]).map_err(|e| e.to_string())?;
    let stop = if args.quick { QUICK_STOP } else { base.scenario.stop_time };
    let load = |extra: &[String]| -> Result<Loaded, String> {
        let mut o = vec![format!("stop_time={stop}")];
        o.extend(extra.iter().cloned());
        scenario::load(&scenario_path, &o).map_err(|e| e.to_string())
    };
    let span = stop - base.scenario.start_time;
    let stats_only = load(&[format!("output_interval={span}")])?;
    let dynamic_wire =
        load(&[format!("output_interval={span}"), "catenary.wire_model=1".to_string()])?;
    let fmi3 = load(&[format!("output_interval={span}"), "fmi_version=3".to_string()])?;
    let model_exchange = load(&[
        format!("output_interval={span}"),
        "instances.pantograph.fmi_type=\"model-exchange\"".to_string(),
        "instances.trolleybus.fmi_type=\"model-exchange\"".to_string(),
    ])?;
    let with_csv = load(&[])?;
    let jacobi = load(&["algorithm=\"jacobi\"".to_string()])?;
    let gauss_seidel = load(&["algorithm=\"gauss-seidel\"".to_string()])?;
    let fine_step = crate::instance_params::solver(&base, "pantograph")?.solver_step;
    let grid = stats_only.scenario.grid();
    let (step_ns, n_steps) = (grid.step_ns, grid.n_steps);
    let mut notes = Vec::new();
    let load_before = load_average();
    let json = args.json;
    say(json, &format!(
        "actccs bench: {} — {stop} s at {} ms ({n_steps} steps), internal step {} ms, best of {repeat}; load average {:.2} {:.2} {:.2}",
        scenario_path.display(),
        step_ns as f64 / 1e6,
        fine_step * 1e3,
        load_before[0],
        load_before[1],
        load_before[2]
    ));

    // Ratio 1 and the master's own times, interleaved so that load changes hit all alike.
    let (mut dyn_t, mut fmi3_t, mut me_t) =
        (Vec::<(f64, f64)>::new(), Vec::<(f64, f64)>::new(), Vec::<(f64, f64)>::new());
    let (mut run_t, mut csv_t, mut limit_t, mut accuracy_t, mut mono_ref_t) = (
        Vec::<(f64, f64)>::new(),
        Vec::<(f64, f64)>::new(),
        Vec::<(f64, f64)>::new(),
        Vec::<(f64, f64)>::new(),
        Vec::<(f64, f64)>::new(),
    );
    let (mut jac, mut gs): (Vec<MasterPhases>, Vec<MasterPhases>) = (Vec::new(), Vec::new());
    for _ in 0..repeat {
        run_t.push(measure::time_run(&stats_only)?);
        dyn_t.push(measure::time_run(&dynamic_wire)?);
        fmi3_t.push(measure::time_run(&fmi3)?);
        me_t.push(measure::time_run(&model_exchange)?);
        limit_t.push(measure::time_in_process(&stats_only, fine_step, InProcess::Limit)?);
        accuracy_t.push(measure::time_in_process(
            &stats_only,
            fine_step,
            InProcess::AccuracyReference,
        )?);
        mono_ref_t.push(measure::time_in_process(
            &stats_only,
            fine_step,
            InProcess::MonolithicReference,
        )?);
        jac.push(measure::time_master(&jacobi, Algorithm::Jacobi)?);
        gs.push(measure::time_master(&gauss_seidel, Algorithm::GaussSeidel)?);
        csv_t.push(measure::time_run(&with_csv)?);
    }
    let best_phases = |v: &[MasterPhases]| {
        *v.iter().min_by(|a, b| a.timed().total_cmp(&b.timed())).expect("one run")
    };
    let ours_run = Timing::from_samples(&run_t);
    let limit = Timing::from_samples(&limit_t);
    let ours_master_jacobi =
        Timing::from_samples(&jac.iter().map(|p| (p.timed(), p.cpu)).collect::<Vec<_>>());
    let ours_master_gauss_seidel =
        Timing::from_samples(&gs.iter().map(|p| (p.timed(), p.cpu)).collect::<Vec<_>>());
    let mut timings = Timings {
        ours_run_csv_every_step: Timing::from_samples(&csv_t),
        ours_master_jacobi_phases: best_phases(&jac),
        ours_master_gauss_seidel_phases: best_phases(&gs),
        ours_run,
        ours_run_dynamic_wire: Timing::from_samples(&dyn_t),
        ours_run_fmi3: Timing::from_samples(&fmi3_t),
        ours_run_model_exchange: Timing::from_samples(&me_t),
        limit,
        accuracy_reference: Timing::from_samples(&accuracy_t),
        monolithic_reference: Timing::from_samples(&mono_ref_t),
        ours_master_jacobi,
        ours_master_gauss_seidel,
        libcosim: None,
        libcosim_timed: None,
        fmpy: None,
        fmpy_timed: None,
        ecos: None,
        ecos_timed: None,
        sweep: None,
    };
    say(
        json,
        &format!(
            "  ours: a whole run (unpack, load, initialize, step, statistics) {:.3} s; \
             the limit {:.3} s; the accuracy reference {:.3} s; the master alone \
             (initialization and steps, what the Python contenders' times cover) is timed \
             apart, rows 2–4",
            timings.ours_run.best, timings.limit.best, timings.accuracy_reference.best
        ),
    );

    // Ratios 2 and 3.
    if skip("python") {
        notes.push("Python contenders skipped (--skip python).".into());
    } else {
        match python_interpreter(args) {
            None => notes.push("Python contenders skipped: no interpreter ($ACTCCS_PYTHON, ./.venv/bin/python; tests/run.sh makes .venv).".into()),
            Some(py) => {
                let tools = args.tools.clone().unwrap_or_else(|| source_path("tools/bench"));
                let tmp = measure::scratch("actccs-bench-ssp-")?;
                let ssp = tmp.path().join(format!("{}.ssp", jacobi.scenario.name));
                crate::ssp::export(&jacobi, &ssp).map_err(|e| e.to_string())?;
                let common = vec![
                    ssp.display().to_string(),
                    "--stop".into(),
                    format!("{stop}"),
                    "--step-ns".into(),
                    step_ns.to_string(),
                    "--repeat".into(),
                    repeat.to_string(),
                ];
                let lc = measure::python(&py, &tools.join("libcosim_run.py"), &common)?;
                say(json, &format!("  libcosim {:.3} s", lc.timing.best));
                let mut fa = common.clone();
                fa.extend(["--init-iterations".to_string(), jacobi.scenario.init_iterations.to_string()]);
                let fp = measure::python(&py, &tools.join("fmpy_run.py"), &fa)?;
                say(json, &format!("  FMPy loop {:.3} s", fp.timing.best));
                // ecos is optional in an older venv: without it the row says why.
                let ec = match measure::python(&py, &tools.join("ecos_run.py"), &common) {
                    Ok(ec) => {
                        say(json, &format!("  ecos {:.3} s", ec.timing.best));
                        Some(ec)
                    }
                    Err(e) => {
                        notes.push(format!("ecos not measured: {e}"));
                        None
                    }
                };
                let mut raws = vec![&lc.raw, &fp.raw];
                raws.extend(ec.as_ref().map(|e| &e.raw));
                let versions: Vec<String> = raws
                    .iter()
                    .filter_map(|r| r.get("versions").and_then(|v| v.as_object()))
                    .flat_map(|v| v.iter().map(|(k, v)| format!("{k} {}", v.as_str().unwrap_or("?"))))
                    .collect();
                notes.push(format!("Python {}: {}", py.display(), versions.join(", ")));
                timings.libcosim_timed = Some(lc.timed);
                timings.libcosim = Some(lc.timing);
                timings.fmpy_timed = Some(fp.timed);
                timings.fmpy = Some(fp.timing);
                if let Some(ec) = ec {
                    timings.ecos_timed = Some(ec.timed);
                    timings.ecos = Some(ec.timing);
                }
            }
        }
    }

    // Ratio 4.
    if !skip("sweep") {
        let (axes, set) = if args.quick {
            (
                &QUICK_SWEEP_AXES,
                vec![format!("stop_time={QUICK_STOP}"), format!("stats_from={QUICK_STATS_FROM}")],
            )
        } else {
            let stop = crate::sweep::Base::embedded()
                .load(&[])
                .map_err(|e| e.to_string())?
                .scenario
                .stop_time;
            (&SWEEP_AXES, vec![format!("stop_time={stop}")])
        };
        let axes: Vec<String> = axes.iter().map(|s| s.to_string()).collect();
        let s = measure::sweep_times(&axes, &set, args.sweep_repeat)?;
        say(
            json,
            &format!(
                "  sweep of {} runs (--set {}): 1 thread {:.2} s, 2 threads {:.2} s, single runs {:.2} s",
                s.cells,
                set.join(" "),
                s.one_core.best,
                s.two_cores.best,
                s.singles.best
            ),
        );
        timings.sweep = Some(s);
    }

    // Growth.
    let mut growth = Vec::new();
    let (mut growth_fit, mut growth_element_fit) = (None, None);
    if !skip("growth") {
        let points = growth_points(&base, args.quick)?;
        let load_any = |o: &[String]| scenario::load(&scenario_path, o).map_err(|e| e.to_string());
        growth = measure::growth(&load_any, &points, repeat)?;
        growth_fit = measure::fit_step_cost(&growth).map(|(a, b)| [a, b]);
        growth_element_fit = measure::fit_element_cost(&growth).map(|(a, b)| [a, b]);
    }

    let ratio = |a: Option<f64>, b: f64| a.map(|a| a / b);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if cores < 2 {
        notes.push(format!("only {cores} core(s) available: the 2-thread sweep cannot speed up"));
    }
    let results = Results {
        quick: args.quick,
        scenario: scenario_path.display().to_string(),
        stop_time: stop,
        step: step_ns as f64 / 1e9,
        internal_step: fine_step,
        repeat,
        cores,
        cpu: cpu_model(),
        load_before,
        load_after: load_average(),
        date_utc: now_utc(),
        command: std::iter::once("actccs".to_string())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" "),
        priority: priority(),
        cosim_over_limit: timings.ours_run.best / timings.limit.best,
        accuracy_reference_over_limit: timings.accuracy_reference.best / timings.limit.best,
        dynamic_wire_over_quasi_static: timings.ours_run_dynamic_wire.best / timings.ours_run.best,
        fmi3_over_fmi2: timings.ours_run_fmi3.best / timings.ours_run.best,
        model_exchange_over_co_simulation: timings.ours_run_model_exchange.best
            / timings.ours_run.best,
        libcosim_over_ours: ratio(
            timings.libcosim.as_ref().map(|t| t.best),
            timings.ours_master_jacobi.best,
        ),
        fmpy_over_ours: ratio(
            timings.fmpy.as_ref().map(|t| t.best),
            timings.ours_master_jacobi.best,
        ),
        ecos_over_ours: ratio(
            timings.ecos.as_ref().map(|t| t.best),
            timings.ours_master_jacobi.best,
        ),
        sweep_speedup_2cores: timings.sweep.as_ref().map(|s| s.one_core.best / s.two_cores.best),
        sweep_over_singles: timings.sweep.as_ref().map(|s| s.two_cores.best / s.singles.best),
        timings,
        growth,
        growth_fit,
        growth_element_fit,
        notes,
    };
    Ok(results)
}

impl BenchArgs {
    /// The Markdown file whose generated section this bench replaces, if any.
    pub fn doc_path(&self) -> Option<PathBuf> {
        if self.no_doc {
            return None;
        }
        match (&self.doc, self.quick) {
            (Some(p), _) => Some(p.clone()),
            (None, false) => Some(source_path("docs/performance.md")),
            (None, true) => None,
        }
    }
}

/// Why a run at the 1-minute load average `load` on `cores` cores may not become the
/// documented one: above one runnable task per core every wall time stretches with the other
/// work (a run at load 14 on 2 cores took 4–5 × its quiet times, docs/performance.md).
pub fn too_loaded(load: f64, cores: usize) -> Option<String> {
    (load > cores as f64).then(|| {
        format!(
            "the load average {load:.2} exceeds the {cores} core(s): the wall times would measure \
             the other work as well"
        )
    })
}

/// The refusal to write `path` for the load `load`, if any.
fn refuse_doc(path: &Path, load: f64, cores: usize) -> Option<String> {
    too_loaded(load, cores).map(|why| {
        format!(
            "not writing {}: {why}; run it on a quiet machine (see `uptime`), or pass --no-doc \
             (or --quick) to measure without documenting",
            path.display()
        )
    })
}

/// The `bench` subcommand.
pub fn main(args: &BenchArgs) -> ExitCode {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(path) = args.doc_path() {
        // Refused before the minutes of measuring, and again after them (below).
        if let Some(refusal) = refuse_doc(&path, load_average()[0], cores) {
            eprintln!("error: {refusal}");
            return ExitCode::FAILURE;
        }
    }
    let results = match bench(args) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let table = report::text(&results);
    if args.json {
        eprint!("{table}");
        crate::outln!(
            "{}",
            serde_json::to_string_pretty(&report::json(&results)).unwrap_or_default()
        );
    } else {
        crate::out!("{table}");
    }
    if let Some(path) = args.doc_path() {
        let worst = results.load_before[0].max(results.load_after[0]);
        if let Some(refusal) = refuse_doc(&path, worst, results.cores) {
            eprintln!("error: {refusal}");
            return ExitCode::FAILURE;
        }
        match report::write_doc(&path, &results) {
            Ok(()) => eprintln!("wrote the results into {}", path.display()),
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_loaded_machine_is_named_and_refused() {
        assert_eq!(too_loaded(1.9, 2), None);
        assert_eq!(too_loaded(2.0, 2), None);
        let why = too_loaded(9.94, 2).expect("refused");
        assert!(why.contains("9.94") && why.contains("2 core"), "{why}");
        let r = refuse_doc(Path::new("docs/performance.md"), 3.5, 2).expect("refused");
        assert!(r.contains("not writing docs/performance.md") && r.contains("--no-doc"), "{r}");
    }
}
