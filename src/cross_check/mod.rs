//! `actccs cross-check`: the FMI Cross-Check both ways. `export DIR` writes our four FMUs as a
//! vendor tree ([`export`]); `run TREE` imports every FMI 2.0 CS linux64 test FMU of a tree
//! (any vendor), judges each result by the cross-check's band rule and writes the results tree
//! (actccs_cosim::cross_check).

pub mod export;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use actccs_cosim::cross_check::import::{run_one, Outcome, Verdict};
use actccs_cosim::cross_check::layout::{test_fmus, RefOpt};

/// Our importer's ID in the results tree.
pub const IMPORTER_ID: &str = "actccs";

#[derive(clap::Args, Debug)]
pub struct CrossCheckArgs {
    #[command(subcommand)]
    pub action: Action,
}

#[derive(clap::Subcommand, Debug)]
pub enum Action {
    /// Write our four FMUs as a cross-check vendor tree: DIR/fmus/2.0/cs/linux64/ACTCCS/<version>/
    /// <Model>/ with the .fmu, _ref.opt, _in.csv, _ref.csv (computed by our master) and README.md
    /// (--fmi-version 3: our FMI 3.0 FMUs in DIR/fmus/3.0/cs/x86_64-linux/ACTCCS/...).
    Export {
        /// The vendor tree's root (created; its fmus/ subtree is written).
        dir: PathBuf,
        /// Which of our FMUs: 2 (target/fmu) or 3 (target/fmu3, the scenario key
        /// `fmi_version = 3`).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
        fmi_version: u8,
    },
    /// Run every FMI 2.0 CS linux64 and FMI 3.0 CS x86_64-linux test FMU of a cross-check tree (TREE/fmus/...), compare
    /// with its _ref.csv by the cross-check's band rule, write OUT/results/2.0/cs/linux64/
    /// actccs/<version>/<Tool>/<Version>/<Model>/; exits non-zero if any failed.
    Run {
        /// A cross-check repository (or a copy of its fmus/ tree) whose test FMUs to import.
        tree: PathBuf,
        /// The repository the results tree goes into (default: TREE, beside the FMUs, where the
        /// cross-check's validator looks for their references).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// The folder the command writes (its lock is taken before anything runs).
pub fn out_dir(args: &CrossCheckArgs) -> PathBuf {
    match &args.action {
        Action::Export { dir, .. } => dir.clone(),
        Action::Run { tree, out } => out.clone().unwrap_or_else(|| tree.clone()),
    }
}

pub fn main(args: &CrossCheckArgs) -> ExitCode {
    match &args.action {
        Action::Export { dir, fmi_version } => match export::export(dir, *fmi_version) {
            Ok(models) => {
                for m in &models {
                    println!(
                        "{}: {} inputs, {} outputs, {} rows in {}",
                        m.model,
                        m.inputs.len(),
                        m.outputs.len(),
                        m.rows,
                        m.dir.display()
                    );
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Action::Run { tree, out } => run_tree(tree, out.as_deref().unwrap_or(tree)),
    }
}

fn run_tree(tree: &Path, out: &Path) -> ExitCode {
    let fmus = test_fmus(tree);
    if fmus.is_empty() {
        eprintln!(
            "error: {}: no test FMU in fmus/2.0/cs/linux64/<tool>/<version>/<Model>/ or fmus/3.0/cs/x86_64-linux/…",
            tree.display()
        );
        return ExitCode::FAILURE;
    }
    let version = env!("CARGO_PKG_VERSION");
    let mut outcomes = Vec::new();
    for fmu in &fmus {
        let outcome = run_one(fmu, out, IMPORTER_ID, version);
        if let Some(dir) = &outcome.result_dir {
            if let Err(e) = std::fs::write(dir.join("README.md"), result_readme(&outcome)) {
                eprintln!("error: {}: {e}", dir.display());
            }
        }
        outcomes.push(outcome);
    }
    print!("{}", summary_table(&outcomes));
    let failed = outcomes.iter().filter(|o| matches!(o.verdict, Verdict::Failed(_))).count();
    let passed = outcomes.iter().filter(|o| o.verdict == Verdict::Passed).count();
    println!("\n{passed} passed, {failed} failed, {} skipped", outcomes.len() - passed - failed);
    if failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn verdict_words(v: &Verdict) -> (&'static str, &str) {
    match v {
        Verdict::Passed => ("passed", ""),
        Verdict::Failed(reason) => ("failed", reason),
        Verdict::Skipped(reason) => ("skipped", reason),
    }
}

/// The stdout table: one row per test FMU.
pub fn summary_table(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "| tool | version | model | result | reason |\n| --- | --- | --- | --- | --- |\n",
    );
    for o in outcomes {
        let (word, reason) = verdict_words(&o.verdict);
        let reason = reason.replace('|', "\\|").replace('\n', " ");
        s.push_str(&format!(
            "| {} | {} | {} | {word} | {reason} |\n",
            o.fmu.tool, o.fmu.tool_version, o.fmu.model
        ));
    }
    s
}

/// The result folder's README: how the FMU was imported (the command that repeats it) and, on
/// failure, why.
fn result_readme(o: &Outcome) -> String {
    let version = env!("CARGO_PKG_VERSION");
    let m = &o.fmu.model;
    let (word, reason) = verdict_words(&o.verdict);
    let command = match &o.opt {
        Some(RefOpt { start_time, stop_time, step_size, .. }) => {
            let step =
                if *step_size > 0.0 { format!(" --step {step_size}") } else { String::new() };
            let input = if o.with_input { format!(" --input {m}_in.csv") } else { String::new() };
            format!(
                "actccs simulate {m}.fmu --start-time {start_time} --stop-time {stop_time}{step}{input} \\\n    --outputs {}",
                o.outputs.join(",")
            )
        }
        None => format!("(not run: {m}_ref.opt could not be read)"),
    };
    let why = if reason.is_empty() { String::new() } else { format!(": {reason}") };
    format!(
        "# Import of {m}.fmu ({} {}) by actccs {version}\n\n\
         Imported by `actccs cross-check run`, the FMI 2.0 Co-Simulation master of the ACTCCS \
         suite, which runs the FMU as this command does (in the FMU's folder of the vendor \
         tree): the times and step of `{m}_ref.opt` (step 0: the FMU's DefaultExperiment), the \
         inputs of `{m}_in.csv` (Reals interpolated linearly, others held), every variable of \
         `{m}_ref.csv` recorded at every communication step into `{m}_out.csv`.\n\n\
         ```\n{command}\n```\n\n\
         The result is compared with `{m}_ref.csv` by the cross-check's band rule (FMPy's \
         `validate_result`: at most 10 % of the samples outside a band of 21 of 1000 samples \
         and 10 % of the reference's range).\n\n\
         Result: **{word}**{why}\n",
        o.fmu.tool, o.fmu.tool_version
    )
}
