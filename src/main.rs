//! `actccs`: the ACTCCS co-simulation master and the thesis's studies.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use actccs::error::RunError;
use actccs::exit_code::Exit;
use actccs::out_lock::take as lock;
use actccs::run::{run, RunOptions};
use actccs::scenario::{self, Algorithm, Loaded};
use actccs::studies;

#[derive(Parser)]
#[command(
    name = "actccs",
    version,
    about = "Co-simulation of the ACTCCS trolleybus current-collection FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (TOML); without one, the default study: passive and PA-I at 20 m/s.
    Run {
        /// The scenario file; omitted: the default study into ./actccs-out/.
        scenario: Option<PathBuf>,
        /// Output folder (default: ./actccs-out/<scenario name>, or ./actccs-out for the study).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a parameter or scenario key: instance.parameter=value or key=value.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Co-simulation algorithm (overrides the scenario's).
        #[arg(long, value_enum)]
        algorithm: Option<Algorithm>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Skip the PNG figures.
        #[arg(long)]
        no_plots: bool,
        /// Write wire-shape snapshots (wire_shape_<k>.png) at these times (s, comma-separated);
        /// without times: near mid-span and at the next support once the statistics begin.
        #[arg(long, value_delimiter = ',', num_args = 0.., value_name = "T")]
        wire_shapes: Option<Vec<f64>>,
    },
    /// Simulate a scenario's standard system monolithically (physics crate only, one RK4 at a
    /// fine step, no FMI stepping) and print its summary as JSON.
    Monolithic {
        /// The scenario file (TOML) or SSP package (.ssp) whose standard system to simulate.
        scenario: PathBuf,
        /// Override a parameter or scenario key: instance.parameter=value or key=value.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// The RK4 step (s).
        #[arg(long, default_value_t = actccs::monolithic::DEFAULT_FINE_STEP)]
        fine_step: f64,
        /// The bench's accuracy reference: the fused fine step (the same result, faster).
        #[arg(long, conflicts_with = "limit")]
        fused: bool,
        /// The bench's limit instead: the four models stepped as the co-simulation steps them
        /// (the scenario's step and algorithm, the FMUs' hold and substeps) without FMI; the
        /// summary equals `actccs run`'s (src/bench/limit.rs). Ignores --fine-step.
        #[arg(long)]
        limit: bool,
    },
    /// Parameter sweep, one ordinary run per cell, in parallel (default: the thesis 4.4.4
    /// risk map, v = 14…22 m/s × L_rh); `sweep merge` joins --shard outputs. See docs/sweep.md.
    Sweep(actccs::sweep::SweepArgs),
    /// Benchmark: the co-simulation against the monolithic simulation, libcosim and an FMPy
    /// loop, the sweep's parallel speed-up, and how the cost grows; writes the generated
    /// section of docs/performance.md. See docs/performance.md.
    Bench(actccs::bench::BenchArgs),
    /// Practical controller design (thesis 5.3.4 / 6.3.4) on the linearized mid-span plant:
    /// margins, closed-loop poles and steps of P, PA, PA-I; the gain procedure. See
    /// src/design/mod.rs.
    Design {
        /// Force (contact-force loop) or position (de-wired head).
        #[arg(long, value_enum, default_value = "force")]
        mode: actccs::design::Mode,
        /// Output folder (default ./actccs-out/design).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print one JSON object per analysed controller to stdout.
        #[arg(long)]
        json: bool,
        /// K_wire, c_w, tau_meas, K_f, Kr_f, Tl_f, Ti_f, K_p, …, wc, Kr_design, delta, …
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Phase δ (deg) the integrator may cost at ωc: 7.8 (Table 5.3.2, force default) or 4
        /// (6.3.4, position default).
        #[arg(long)]
        delta: Option<f64>,
        /// Skip the PNG figures.
        #[arg(long)]
        no_plots: bool,
        /// Instead: size the actuator (force, speed, stroke) that meets thesis 6.2's
        /// requirements in this de-wiring scenario, by a search over runs (--set applies to it).
        #[arg(long, value_name = "SCENARIO")]
        actuator: Option<PathBuf>,
        /// Instead: the force loop's designs side by side (today's gains and those sized to
        /// Table 6.4.2's 575 N actuator: gains, measured PM/GM on the quasi-static and dynamic
        /// wire, F_act range, saturation share) from validate's S6 runs (--set applies to them;
        /// docs/model.md E23). Writes designs.md into --out.
        #[arg(long, conflicts_with = "actuator")]
        compare: bool,
        /// With --compare: validate's --quick runs (10 s).
        #[arg(long, requires = "compare")]
        quick: bool,
    },
    /// Write a scenario as an SSP 1.0 package (SystemStructure.ssd and the FMUs in resources/).
    ExportSsp {
        /// The scenario file (TOML) to export.
        scenario: PathBuf,
        /// The SSP package to write (a .ssp file).
        out: PathBuf,
        /// Override a parameter or scenario key before exporting: instance.parameter=value or
        /// key=value.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Simulate one FMU on its own (any FMI 2.0 Co-Simulation FMU), as `fmpy simulate` does:
    /// times from the options or the FMU's DefaultExperiment, inputs from a cross-check style
    /// CSV, results as DIR/<model>_out.csv in the FMI Cross-Check's CSV format.
    Simulate(actccs::simulate_cli::SimulateArgs),
    /// What `fmpy info` prints about an FMU: FMI version, kinds, platforms, the default
    /// experiment, the variables with causality, type, start and unit (text or --json).
    Info(actccs::info_cli::InfoArgs),
    /// The FMI Cross-Check: `export DIR` writes our FMUs as a vendor tree with reference
    /// results; `run TREE` imports every test FMU of a tree and writes passed/failed results.
    CrossCheck(actccs::cross_check::CrossCheckArgs),
    /// Check FMI 2.0 Co-Simulation and Model Exchange conformance of .fmu files (ours or any other): the
    /// modelDescription rules, the lifecycle, every illegal call in every state, FMU states.
    /// Exits non-zero if any check fails.
    Check(actccs::check_cli::CheckArgs),
    /// Internal: one group of `check` in a child process.
    #[command(hide = true)]
    CheckChild(actccs::check_cli::ChildArgs),
    /// Reproduce the thesis's studies S1–S7 and write DIR/report.md (thesis | ours | difference |
    /// why, one table per thesis table) with its figures; exits non-zero if a physical check of
    /// the planned de-wirement fails.
    Validate(actccs::validate::ValidateArgs),
}

/// A scenario file (TOML) or an SSP package (.ssp, or an unpacked SystemStructure.ssd's
/// folder is not supported: pack it); the second part keeps an SSP's unpacked FMUs alive.
fn load_any(
    path: &std::path::Path,
    set: &[String],
) -> Result<(Loaded, Option<actccs::ssp::OpenedSsp>), RunError> {
    if actccs::input_file::is_missing(path) {
        let (file, message) = (path.display().to_string(), actccs::input_file::NOT_FOUND.into());
        return Err(RunError::Scenario { file, message });
    }
    if path.extension().is_some_and(|e| e == "ssp") {
        let opened = actccs::ssp::open(path, set)?;
        Ok((opened.loaded.clone(), Some(opened)))
    } else {
        let loaded = scenario::load(path, set)?;
        Ok((loaded, None))
    }
}

/// The subcommands whose `--set KEY=VALUE` sets a scenario's keys.
const SCENARIO_COMMANDS: [&str; 3] = ["run", "monolithic", "export-ssp"];

/// For `actccs run X.toml --stop-time 2`: a scenario key given as an option is set with
/// `--set stop_time=2`, not (as clap's own tip says) passed on after `--`.
fn scenario_key_hint(e: &clap::Error, args: &[String]) -> Option<String> {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() != ErrorKind::UnknownArgument
        || !args.get(1).is_some_and(|c| SCENARIO_COMMANDS.contains(&c.as_str()))
    {
        return None;
    }
    let Some(ContextValue::String(flag)) = e.get(ContextKind::InvalidArg) else { return None };
    let (option, inline) = match flag.split_once('=') {
        Some((o, v)) => (o, Some(v.to_string())),
        None => (flag.as_str(), None),
    };
    let key = option.strip_prefix("--")?.replace('-', "_");
    if !scenario::KEYS.contains(&key.as_str()) {
        return None;
    }
    let joined = format!("{option}=");
    let value = inline
        .or_else(|| args.iter().find_map(|a| a.strip_prefix(&joined).map(String::from)))
        .or_else(|| {
            let at = args.iter().position(|a| a == option)?;
            args.get(at + 1).filter(|v| !v.starts_with("--")).cloned()
        })
        .unwrap_or_else(|| "VALUE".into());
    Some(format!(
        "unexpected argument '{option}': {key} is a scenario key; set it with --set {key}={value}"
    ))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => match scenario_key_hint(&e, &args) {
            Some(hint) => {
                eprintln!("error: {hint}");
                return Exit::Refused.into();
            }
            None => e.exit(),
        },
    };
    // check's child speaks its own exit codes to its parent, which judges its crashes. It keeps
    // SIGINT/SIGTERM's default action, so a child stuck inside an FMU call still ends.
    if let Command::CheckChild(args) = &cli.command {
        return actccs::check_cli::child(args);
    }
    actccs::in_progress::arm();
    // `check` has no step boundary to stop at either: its signals keep their default action, so
    // a check ends at once, and its children die with it.
    let graceful_stop = !matches!(cli.command, Command::Check(_));
    if let Some(Err(e)) = graceful_stop.then(actccs::interrupt::install) {
        eprintln!("warning: SIGINT/SIGTERM handlers not installed ({e}): a signal kills the run");
    }
    // A panic is a bug of ours: its own exit status, not that of a failed run.
    let code = std::panic::catch_unwind(|| command(cli)).unwrap_or(Exit::Internal);
    actccs::in_progress::disarm();
    // A command stopped by SIGINT or SIGTERM ends with 128 + the signal, as shells report it.
    let code = actccs::interrupt::exit_status().map_or(code, Exit::Interrupted);
    end_without_library_teardown(code)
}

/// Ends the process with `code` once everything of ours is written and dropped, without running
/// the loaded FMU libraries' destructors at exit.
///
/// Why: a library that cannot be unloaded (pythonfmu 0.7's, marked NODELETE by its C++ unique
/// symbols) runs its destructors in the C library's exit path, and pythonfmu's there resets a
/// static it already destroyed (a use-after-free that aborts the process in about one run in
/// five with numpy loaded: issue 26, docs/conformance.md). A run that had finished, its results
/// written and every instance freed, then exited 134. Every file and lock of ours is closed by
/// now (`command` returned, its values dropped) and the streams are flushed here, so `_exit`
/// loses nothing; the check child keeps the normal exit, where its parent judges the teardown.
fn end_without_library_teardown(code: Exit) -> ExitCode {
    use std::io::Write as _;
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    // SAFETY: `_exit` ends the process at once; no Rust value is used after it, and everything
    // that needed its destructor (files, locks, temporary folders) was dropped before.
    unsafe { libc::_exit(i32::from(code.code())) }
}

fn command(cli: Cli) -> Exit {
    let result = match cli.command {
        // The sweep takes its folder's lock itself, once its definition is known to be good.
        Command::Sweep(args) => return actccs::sweep::main(args),
        Command::Bench(args) => {
            let _lock = match args.doc_path().map(|doc| lock(&folder_of(&doc))).transpose() {
                Ok(l) => l,
                Err(e) => return e,
            };
            return exit_of(actccs::bench::main(&args));
        }
        Command::Check(args) => return exit_of(actccs::check_cli::main(&args)),
        Command::CheckChild(args) => return exit_of(actccs::check_cli::child(&args)),
        Command::Validate(args) => {
            let _lock = match lock(&actccs::validate::out_dir(&args)) {
                Ok(l) => l,
                Err(e) => return e,
            };
            return exit_of(actccs::validate::main(args));
        }
        Command::Simulate(args) => return exit_of(actccs::simulate_cli::main(&args)),
        Command::Info(args) => return exit_of(actccs::info_cli::main(&args)),
        Command::CrossCheck(args) => {
            let _lock = match lock(&actccs::cross_check::out_dir(&args)) {
                Ok(l) => l,
                Err(e) => return e,
            };
            return exit_of(actccs::cross_check::main(&args));
        }
        Command::Run { scenario: file, out, mut set, algorithm, quiet, no_plots, wire_shapes } => {
            if let Some(a) = algorithm {
                set.push(format!("algorithm=\"{a}\""));
            }
            let base = RunOptions {
                out_dir: PathBuf::new(),
                quiet,
                plots: !no_plots,
                fmus: None,
                record_all: false,
            };
            match file {
                None => {
                    let out = out.unwrap_or_else(|| PathBuf::from("actccs-out"));
                    let _lock = match lock(&out) {
                        Ok(l) => l,
                        Err(e) => return e,
                    };
                    studies::passive_vs_active(&out, &set, &base).map(|table| {
                        actccs::outln!("{table}");
                        actccs::outln!("results, summaries and plots in {}/", out.display());
                    })
                }
                Some(path) => return run_scenario(&path, out, &set, wire_shapes, base),
            }
        }
        Command::Monolithic { scenario: file, set, fine_step, fused, limit } => {
            let simulate = |loaded: &actccs::scenario::Loaded| match (fused, limit) {
                (_, true) => actccs::bench::limit::simulate(loaded),
                (true, false) => actccs::bench::fused::simulate(loaded, fine_step),
                (false, false) => actccs::monolithic::simulate(loaded, fine_step),
            };
            load_any(&file, &set).and_then(|opened| {
                simulate(&opened.0).map(|summary| {
                    actccs::outln!("{}", serde_json::to_string_pretty(&summary).unwrap_or_default())
                })
            })
        }
        Command::Design { actuator: Some(file), out, set, .. } => {
            let out = out.unwrap_or_else(|| PathBuf::from("actccs-out").join("design"));
            actccs::design::actuator::write(&file, &set, &out).map(|(md, path)| {
                actccs::out!("{md}");
                eprintln!("wrote {}", path.display());
            })
        }
        Command::Design { compare: true, quick, out, set, .. } => {
            let out = out.unwrap_or_else(|| PathBuf::from("actccs-out").join("design"));
            actccs::validate::design_compare::run(&set, quick, &out).map(|text| {
                actccs::out!("{text}");
                eprintln!("wrote {}", out.join("designs.md").display());
            })
        }
        Command::Design { mode, out, json, set, delta, no_plots, actuator: None, .. } => {
            let out = out.unwrap_or_else(|| PathBuf::from("actccs-out").join("design"));
            actccs::design::run(mode, &out, &set, delta, !no_plots).map(|w| {
                if json {
                    actccs::outln!("{}", w.json);
                } else {
                    actccs::out!("{}", w.summary);
                }
                for f in &w.files {
                    eprintln!("wrote {}", f.display());
                }
            })
        }
        Command::ExportSsp { scenario: file, out, set } => {
            load_any(&file, &set).and_then(|opened| {
                actccs::ssp::export(&opened.0, &out)
                    .map(|()| actccs::outln!("wrote {}", out.display()))
            })
        }
    };
    match result {
        Ok(()) => Exit::Ok,
        Err(e) => {
            eprintln!("error: {e}");
            Exit::of_error(&e)
        }
    }
}

/// `actccs run SCENARIO`: the run, then on stdout exactly what summary.json says.
fn run_scenario(
    path: &Path,
    out: Option<PathBuf>,
    set: &[String],
    wire_shapes: Option<Vec<f64>>,
    base: RunOptions,
) -> Exit {
    let ran = load_any(path, set).and_then(|opened| {
        if let Some(times) = &wire_shapes {
            actccs::wire_shape::check_times(&opened.0, times)?;
        }
        // Snapshots need the wire-shape outputs recorded, every row.
        let loaded = match &wire_shapes {
            Some(_) => actccs::wire_shape::with_columns(&opened.0),
            None => opened.0.clone(),
        };
        let out = out.unwrap_or_else(|| {
            let name = actccs::files::folder_name(&loaded.scenario.name);
            PathBuf::from("actccs-out").join(name)
        });
        Ok((loaded, out, opened.1))
    });
    let (loaded, out, _ssp) = match ran {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return Exit::of_error(&e);
        }
    };
    let _lock = match lock(&out) {
        Ok(l) => l,
        Err(e) => return e,
    };
    let options = RunOptions { out_dir: out.clone(), record_all: wire_shapes.is_some(), ..base };
    let result = run(&loaded, &options).and_then(|o| {
        // The file itself, so that nothing printed can differ from it (nulls included).
        let summary_path = out.join("summary.json");
        let text = std::fs::read_to_string(&summary_path)
            .map_err(|e| actccs::error::RunError::io(&summary_path, e))?;
        actccs::out!("{text}");
        if let Some(times) = &wire_shapes {
            let times = (!times.is_empty()).then_some(times.as_slice());
            let shapes = actccs::wire_shape::write(&loaded, &o.recorded, times, &out)?;
            for (s, file) in shapes {
                actccs::outln!("wire shape at t = {} s: {}", s.t, file.display());
            }
        }
        actccs::outln!("results, summary and plots in {}/", out.display());
        Ok(o.no_statistics)
    });
    match result {
        Ok(None) => Exit::Ok,
        Ok(Some(why)) => {
            eprintln!("error: {}: {why}", loaded.file);
            Exit::EmptyWindow
        }
        Err(e) => {
            eprintln!("error: {e}");
            Exit::of_error(&e)
        }
    }
}

/// A subcommand's own exit status: 0 stays 0, 2 (its usage errors) is a refusal, anything
/// else a failure.
fn exit_of(code: ExitCode) -> Exit {
    if code == ExitCode::SUCCESS {
        Exit::Ok
    } else if code == ExitCode::from(2) {
        Exit::Refused
    } else {
        Exit::Failed
    }
}

/// The folder a file is written into ("." for a bare name).
fn folder_of(file: &Path) -> PathBuf {
    match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// Every argument of every (visible) subcommand, with the path of commands that leads to it.
    fn arguments(cmd: &clap::Command, path: &str, out: &mut Vec<(String, clap::Arg)>) {
        for a in cmd.get_arguments() {
            out.push((path.to_string(), a.clone()));
        }
        for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
            arguments(sub, &format!("{path} {}", sub.get_name()), out);
        }
    }

    #[test]
    fn every_argument_has_help_and_says_its_default_once() {
        let mut cmd = Cli::command();
        cmd.build();
        let mut all = Vec::new();
        arguments(&cmd, "actccs", &mut all);
        assert!(all.len() > 50, "the walk found only {} arguments", all.len());
        let mut missing = Vec::new();
        let mut twice = Vec::new();
        for (path, a) in &all {
            let help = a.get_long_help().or(a.get_help()).map(|h| h.to_string());
            match help {
                None if !matches!(a.get_id().as_str(), "help" | "version") => {
                    missing.push(format!("{path} {}", a.get_id()))
                }
                Some(h) if h.contains("[default:") && !a.get_default_values().is_empty() => {
                    twice.push(format!("{path} {}", a.get_id()))
                }
                _ => {}
            }
        }
        assert!(missing.is_empty(), "arguments without help text: {missing:?}");
        assert!(twice.is_empty(), "defaults written in the help and shown by clap: {twice:?}");
    }

    #[test]
    fn a_scenario_key_given_as_an_option_suggests_set() {
        let args: Vec<String> =
            ["actccs", "run", "x.toml", "--stop-time", "2"].map(String::from).to_vec();
        let e = Cli::try_parse_from(&args).err().expect("--stop-time is no option of run");
        let hint = scenario_key_hint(&e, &args).expect("a hint");
        assert!(hint.contains("--set stop_time=2"), "{hint}");
        let args: Vec<String> =
            ["actccs", "run", "x.toml", "--step=0.01"].map(String::from).to_vec();
        let e = Cli::try_parse_from(&args).err().expect("--step is no option of run");
        assert!(scenario_key_hint(&e, &args).is_some_and(|h| h.contains("--set step=0.01")));
        let args: Vec<String> = ["actccs", "run", "x.toml", "--bogus"].map(String::from).to_vec();
        let e = Cli::try_parse_from(&args).err().expect("--bogus is no option");
        assert_eq!(scenario_key_hint(&e, &args), None);
    }
}
