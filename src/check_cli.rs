//! The `actccs check` command line: the CLI of the library's checker (`actccs_cosim::check`),
//! kept in the application so that the library needs no clap.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use actccs_cosim::check::{check, default_report_path, groups, xml, Options, Outcome};
use actccs_cosim::import::FmiType;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The FMUs to check.
    #[arg(required = true)]
    pub fmus: Vec<PathBuf>,
    /// Markdown report (one FMU only); default `./actccs-out/check/<model>.md`.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print the findings as JSON on stdout (an array, one report per FMU).
    #[arg(long)]
    pub json: bool,
    /// A start value for the dynamic checks, set right after every fmi2Instantiate (as
    /// FMPy's start_values), for an FMU that cannot initialize with its own: NAME=VALUE.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Seconds an FMI call may take: a check child whose FMU does not return from a call
    /// within it is killed and the call reported as hanging.
    #[arg(long, default_value_t = 10)]
    pub timeout: u64,
    /// Warnings (strictness points FMPy and the published tools accept) fail the check too.
    #[arg(long)]
    pub strict: bool,
    /// The interface to check: co-simulation or model-exchange; default: every interface the
    /// FMU declares (an FMI 2.0 FMU with both gets both checked).
    #[arg(long = "fmi-type", value_name = "TYPE")]
    pub fmi_type: Option<String>,
}

/// A `--set NAME=VALUE` that cannot apply to `fmu` (no such variable, a value that does not
/// parse as its type): a usage error, not a finding about the FMU. An FMU whose
/// modelDescription cannot be read is left to the checker to report.
fn start_value_error(fmu: &std::path::Path, set: &[String]) -> Option<String> {
    let md = xml::read_archive(fmu)?;
    for sv in set {
        let Some((name, value)) = sv.split_once('=') else {
            return Some(format!("--set {sv}: expected NAME=VALUE"));
        };
        let (name, value) = (name.trim(), value.trim());
        let Some(v) = md.variables.iter().find(|v| v.name() == name) else {
            return Some(format!("--set {sv}: {} has no variable named '{name}'", fmu.display()));
        };
        let fits = match v.kind() {
            "Real" => value.parse::<f64>().is_ok(),
            "Integer" | "Enumeration" => value.parse::<i32>().is_ok(),
            "Boolean" => matches!(value, "true" | "false" | "1" | "0"),
            _ => true,
        };
        if !fits {
            return Some(format!("--set {sv}: '{value}' is not a valid {} for {name}", v.kind()));
        }
    }
    None
}

pub fn main(args: &CheckArgs) -> ExitCode {
    if args.report.is_some() && args.fmus.len() > 1 {
        eprintln!("error: --report takes one FMU; with several, each report goes to ./actccs-out/check/<model>.md");
        return ExitCode::from(2);
    }
    if args.timeout == 0 {
        eprintln!("error: --timeout 0: an FMI call needs at least 1 s");
        return ExitCode::from(2);
    }
    for fmu in &args.fmus {
        if let Some(e) = crate::input_file::missing(fmu) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        // Checked against FMI 2.0, an FMI 3.0 FMU would get FAILs that say nothing.
        if let Some(e) = actccs_cosim::fmi_version::unsupported_by_check(fmu) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        if let Some(e) = start_value_error(fmu, &args.set) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    }
    let fmi_type = match FmiType::from_arg(args.fmi_type.as_deref()) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let options = Options {
        timeout: std::time::Duration::from_secs(args.timeout),
        start_values: args.set.clone(),
        fmi_type,
        ..Options::default()
    };
    let mut all_passed = true;
    let mut reports = Vec::new();
    for fmu in &args.fmus {
        let report = check(fmu, &options);
        let path = args.report.clone().unwrap_or_else(|| default_report_path(&report));
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            let _ = std::fs::create_dir_all(dir);
        }
        if let Err(e) = std::fs::write(&path, report.markdown()) {
            eprintln!("error: writing {}: {e}", path.display());
            return ExitCode::from(2);
        }
        let passed = report.passed_with(args.strict);
        if !args.json {
            for f in &report.findings {
                let tag = match f.outcome {
                    Outcome::Fail => "FAIL",
                    Outcome::Warn => "WARN",
                    _ => continue,
                };
                println!("{tag} {}: {} [{}]", f.id, f.detail, f.section);
            }
            println!(
                "{}: {} ({} pass, {} fail, {} warn, {} skip{}); report {}",
                fmu.display(),
                if passed { "PASS" } else { "FAIL" },
                report.count(Outcome::Pass),
                report.count(Outcome::Fail),
                report.count(Outcome::Warn),
                report.count(Outcome::Skip),
                if args.strict && report.count(Outcome::Warn) > 0 {
                    ", --strict: warnings fail"
                } else {
                    ""
                },
                path.display()
            );
        }
        all_passed &= passed;
        reports.push(report);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&reports).unwrap_or_default());
    }
    if all_passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// `actccs check-child FMU GROUP [--set NAME=VALUE]...` (hidden: run by `check`).
#[derive(Debug, Args)]
pub struct ChildArgs {
    pub fmu: PathBuf,
    pub group: String,
    #[arg(long = "set")]
    pub set: Vec<String>,
}

pub fn child(args: &ChildArgs) -> ExitCode {
    ExitCode::from(groups::child_main(&args.fmu, &args.group, &args.set) as u8)
}
