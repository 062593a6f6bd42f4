//! `actccs check`: FMI 2.0 and FMI 3.0 Co-Simulation conformance of any .fmu (ours or not).
//!
//! Static checks read the archive and modelDescription.xml (the rules of FMPy's validator and
//! of the standard's §2.2). Dynamic checks load the binary and call it: the lifecycle, every
//! call the §4.2.4 state machine forbids in every state the checker can reach, and the FMU
//! state round trips. Each dynamic group runs in a child process (`actccs check-child`), so an
//! FMU that crashes or hangs becomes a finding instead of taking the checker down.
//!
//! The result is one [`Finding`] per check: pass, fail or skip with the reason.
//!
//! FMI 3.0 takes the same path: the archive checks, the lenient reader ([`xml`]), the child
//! processes and the groups are shared; the description rules, the sections and the driver of
//! an instance are FMI 3.0's own ([`fmi3`]), the groups reach the driver of either standard
//! through [`drive::Driver`].

pub mod child_trace;
pub mod drive;
pub mod driver;
pub mod fmi3;
pub mod groups;
pub mod me;
pub mod rules;
pub mod sections;
pub mod table;
pub mod xml;

use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::import::fmu::{file_uri, first_alias, platform, safe_relative_path, unzip_into};
use crate::import::raw::{RawFmu, RawLoadError};
use child_trace::{ChildTrace, Ending};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Pass,
    /// An error: the standard's wording is broken and an importer can fail on it.
    Fail,
    /// A strictness point: the standard's letter is not met, but FMPy and the published tools
    /// accept it (fails only with `--strict`).
    Warn,
    Skip,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Pass => "pass",
            Outcome::Fail => "fail",
            Outcome::Warn => "warn",
            Outcome::Skip => "skip",
        }
    }
}

/// The result of one check, with the section of the standard it checks.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Finding {
    pub id: String,
    pub outcome: Outcome,
    pub detail: String,
    /// The section of the FMU's standard the check is about, quoted ([`sections::section`],
    /// [`fmi3::sections::section`]).
    #[serde(default)]
    pub section: String,
}

impl Finding {
    fn new(id: &str, outcome: Outcome, detail: String) -> Finding {
        Finding { id: id.to_string(), outcome, detail, section: sections::section(id).into() }
    }

    pub fn pass(id: &str, detail: impl Into<String>) -> Finding {
        Finding::new(id, Outcome::Pass, detail.into())
    }

    pub fn fail(id: &str, detail: impl Into<String>) -> Finding {
        Finding::new(id, Outcome::Fail, detail.into())
    }

    pub fn warn(id: &str, detail: impl Into<String>) -> Finding {
        Finding::new(id, Outcome::Warn, detail.into())
    }

    pub fn skip(id: &str, detail: impl Into<String>) -> Finding {
        Finding::new(id, Outcome::Skip, detail.into())
    }
}

/// How to run the dynamic checks.
#[derive(Debug, Clone)]
pub struct Options {
    /// The `actccs` executable, run as `actccs check-child FMU GROUP` per group; `None` runs
    /// the groups in this process (no protection against a crashing FMU).
    pub child_exe: Option<PathBuf>,
    /// A group that takes longer is killed and reported as hanging.
    pub timeout: Duration,
    /// NAME=VALUE start values applied after every fmi2Instantiate of the dynamic checks.
    pub start_values: Vec<String>,
    /// The interface to check an FMI 2.0 FMU as; `None`: every interface it declares
    /// (Co-Simulation and Model Exchange).
    pub fmi_type: Option<crate::import::FmiType>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            child_exe: std::env::current_exe().ok(),
            timeout: Duration::from_secs(120),
            start_values: Vec::new(),
            fmi_type: None,
        }
    }
}

/// Every finding for one FMU.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    pub fmu: String,
    pub model: String,
    pub guid: String,
    pub platform: String,
    /// "FMI 2.0" or "FMI 3.0": the standard the FMU declares and is checked against.
    #[serde(default)]
    pub standard: String,
    /// The interfaces checked: "Co-Simulation", "Model Exchange" or both ("Co-Simulation and
    /// Model Exchange"; the Model Exchange findings' ids start with "me.").
    #[serde(default)]
    pub interfaces: String,
    /// The start values the dynamic checks set (`--set`).
    pub start_values: Vec<String>,
    pub findings: Vec<Finding>,
}

impl Report {
    pub fn count(&self, outcome: Outcome) -> usize {
        self.findings.iter().filter(|f| f.outcome == outcome).count()
    }

    /// No error (warnings allowed).
    pub fn passed(&self) -> bool {
        self.count(Outcome::Fail) == 0
    }

    /// No error and, with `strict`, no warning either.
    pub fn passed_with(&self, strict: bool) -> bool {
        self.passed() && !(strict && self.count(Outcome::Warn) > 0)
    }

    pub fn failures(&self) -> Vec<&Finding> {
        self.findings.iter().filter(|f| f.outcome == Outcome::Fail).collect()
    }

    pub fn get(&self, id: &str) -> Option<&Finding> {
        self.findings.iter().find(|f| f.id == id)
    }

    /// One Markdown line per check.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let interfaces =
            if self.interfaces.is_empty() { "Co-Simulation" } else { self.interfaces.as_str() };
        let _ = writeln!(s, "# {} {interfaces} conformance: {}\n", self.standard, self.model);
        let _ = writeln!(s, "- FMU: `{}`", self.fmu);
        let _ = writeln!(s, "- GUID: `{}`; platform {}", self.guid, self.platform);
        if !self.start_values.is_empty() {
            let _ = writeln!(
                s,
                "- start values set after fmi2Instantiate: {}",
                self.start_values.join(", ")
            );
        }
        let _ = writeln!(
            s,
            "- result: **{}**: {} pass, {} fail, {} warn, {} skip\n",
            if self.passed() { "PASS" } else { "FAIL" },
            self.count(Outcome::Pass),
            self.count(Outcome::Fail),
            self.count(Outcome::Warn),
            self.count(Outcome::Skip)
        );
        s.push_str("| check | result | detail | standard |\n| --- | --- | --- | --- |\n");
        let cell = |t: &str| t.replace('|', "\\|").replace('\n', " ");
        for f in &self.findings {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                f.id,
                f.outcome.name(),
                cell(&f.detail),
                cell(&f.section)
            );
        }
        s
    }
}

/// An FMU unzipped into a temporary folder, with its description read leniently.
pub struct Unpacked {
    dir: tempfile::TempDir,
    pub md: xml::Md,
}

impl Unpacked {
    pub fn open(fmu: &Path) -> Result<Unpacked, String> {
        let dir = tempfile::Builder::new()
            .prefix("actccs-check-")
            .tempdir()
            .map_err(|e| e.to_string())?;
        unzip_into(fmu, dir.path()).map_err(|e| e.to_string())?;
        let text = std::fs::read(dir.path().join("modelDescription.xml"))
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        let md = xml::parse(&String::from_utf8_lossy(&text))?;
        Ok(Unpacked { dir, md })
    }

    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    pub fn library_path(&self) -> Option<PathBuf> {
        let (platform, suffix) = binaries_platform(self.md.is_fmi3());
        self.md
            .model_identifier()
            .map(|id| self.dir.path().join("binaries").join(platform).join(format!("{id}{suffix}")))
    }

    pub fn load(&self) -> Result<RawFmu, RawLoadError> {
        let path =
            self.library_path().ok_or_else(|| RawLoadError::Load("no modelIdentifier".into()))?;
        RawFmu::load(&path)
    }

    pub fn resource_uri(&self) -> String {
        file_uri(&self.dir.path().join("resources"))
    }

    /// FMI 3.0's resource path: a native path ending in a separator (§2.3.1... fmi3Instantiate).
    pub fn resource_path(&self) -> String {
        let mut path = self.dir.path().join("resources").display().to_string();
        path.push(std::path::MAIN_SEPARATOR);
        path
    }

    /// The FMI 3.0 library of an FMI 3.0 FMU.
    pub fn load3(&self) -> Result<fmi3::instance::Library3, RawLoadError> {
        let path =
            self.library_path().ok_or_else(|| RawLoadError::Load("no modelIdentifier".into()))?;
        fmi3::instance::Library3::load(&path)
    }
}

/// Checks one .fmu, against the standard it declares.
pub fn check(fmu: &Path, options: &Options) -> Report {
    relabel(check_archive(fmu, options))
}

fn check_archive(fmu: &Path, options: &Options) -> Report {
    let standard = match crate::fmi_version::declared(fmu) {
        Some(v) if v.trim().starts_with('3') => "FMI 3.0",
        _ => "FMI 2.0",
    };
    let (platform_dir, _) = binaries_platform(standard == "FMI 3.0");
    let mut report = Report {
        fmu: fmu.display().to_string(),
        model: fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        guid: String::new(),
        platform: platform_dir.to_string(),
        standard: standard.into(),
        interfaces: String::new(),
        start_values: options.start_values.clone(),
        findings: Vec::new(),
    };

    // The archive.
    let entries = match std::fs::File::open(fmu)
        .map_err(|e| e.to_string())
        .and_then(|f| zip::ZipArchive::new(f).map_err(|e| e.to_string()))
    {
        Ok(mut zip) => (0..zip.len())
            .filter_map(|i| zip.by_index_raw(i).ok().map(|e| e.name().to_string()))
            .collect::<Vec<_>>(),
        Err(e) => {
            report
                .findings
                .push(Finding::fail("archive.zip", format!("not a readable zip archive: {e}")));
            return report;
        }
    };
    if entries.iter().any(|e| e == "modelDescription.xml") {
        report.findings.push(Finding::pass(
            "archive.zip",
            format!("{} entries, modelDescription.xml at the root", entries.len()),
        ));
    } else {
        report.findings.push(Finding::fail(
            "archive.zip",
            "no modelDescription.xml at the root of the archive",
        ));
        return report;
    }
    let bad: Vec<String> = entries
        .iter()
        .filter(|e| e.contains('\\') || safe_relative_path(e).is_none())
        .map(|e| format!("\"{e}\""))
        .collect();
    let alias = first_alias(entries.iter().map(String::as_str));
    report.findings.push(if let Some((a, b)) = alias {
        Finding::fail(
            "archive.paths",
            format!("entries \"{a}\" and \"{b}\" are one path once normalized (an alias)"),
        )
    } else if bad.is_empty() {
        Finding::pass("archive.paths", "no backslashes, absolute or '..' paths, no aliases")
    } else {
        Finding::fail(
            "archive.paths",
            format!("entries with a backslash or an unsafe path: {}", bad.join(", ")),
        )
    });

    // The description.
    let unpacked = match Unpacked::open(fmu) {
        Ok(u) => u,
        Err(e) => {
            report.findings.push(Finding::fail("md.xml", e));
            let groups = groups::all_of(report.standard == "FMI 3.0");
            skip_dynamic(
                &mut report,
                &groups,
                "the FMU cannot be unpacked or its modelDescription.xml read",
            );
            return report;
        }
    };
    report.findings.push(Finding::pass("md.xml", "well-formed XML"));
    let md = &unpacked.md;
    if let Some(name) = md.root.get("modelName") {
        report.model = name.to_string();
    }
    report.guid = md.guid().unwrap_or("").to_string();
    if md.is_fmi3() {
        report.standard = "FMI 3.0".into();
        report.findings.extend(fmi3::rules::check(md));
    } else {
        report.findings.extend(rules::check(md));
    }
    let interfaces = Interfaces::of(md, options.fmi_type);
    report.interfaces = interfaces.names();
    if let Some(problem) = interfaces.problem(md, options.fmi_type) {
        report.findings.push(Finding::fail("fmi-type", problem));
    }
    if interfaces.model_exchange {
        report.findings.extend(me::description_findings(md));
    }
    dynamic(fmu, &unpacked, &entries, report, options, &interfaces)
}

/// Which interfaces of an FMU the checks cover: those it declares, or the one `--fmi-type`
/// chose (FMI 3.0: Co-Simulation, the only one the checker knows for it).
pub struct Interfaces {
    pub co_simulation: bool,
    pub model_exchange: bool,
}

impl Interfaces {
    pub fn of(md: &xml::Md, chosen: Option<crate::import::FmiType>) -> Interfaces {
        use crate::import::FmiType;
        if md.is_fmi3() {
            return Interfaces { co_simulation: true, model_exchange: false };
        }
        let wants = |t: FmiType| chosen.is_none_or(|c| c == t);
        let me = md.model_exchange.is_some() && wants(FmiType::ModelExchange);
        // An FMU that declares neither is checked (and fails) as Co-Simulation.
        let cs = (md.co_simulation.is_some() || md.model_exchange.is_none())
            && wants(FmiType::CoSimulation);
        Interfaces { co_simulation: cs, model_exchange: me }
    }

    fn names(&self) -> String {
        match (self.co_simulation, self.model_exchange) {
            (true, true) => "Co-Simulation and Model Exchange",
            (false, true) => "Model Exchange",
            _ => "Co-Simulation",
        }
        .into()
    }

    /// The interface `--fmi-type` chose, when the FMU does not declare it.
    fn problem(&self, md: &xml::Md, chosen: Option<crate::import::FmiType>) -> Option<String> {
        let chosen = chosen?;
        let (declared, element) = match chosen {
            crate::import::FmiType::CoSimulation => (md.co_simulation.is_some(), "CoSimulation"),
            crate::import::FmiType::ModelExchange => {
                (md.model_exchange.is_some() && !md.is_fmi3(), "ModelExchange")
            }
        };
        (!declared).then(|| {
            format!(
                "--fmi-type {}: the FMU declares no <{element}> the checker can check{}",
                chosen.name(),
                if md.is_fmi3() { " (FMI 3.0: Co-Simulation only)" } else { "" }
            )
        })
    }

    /// The dynamic groups, in report order.
    pub fn groups(&self, fmi3: bool) -> Vec<String> {
        let mut g = Vec::new();
        if self.co_simulation {
            g.extend(groups::all_of(fmi3));
        }
        if self.model_exchange {
            g.extend(me::groups());
        }
        g
    }
}

/// The binaries/ folder and library suffix of this platform: FMI 2.0's (linux64) or FMI 3.0's
/// (x86_64-linux) name for it.
fn binaries_platform(fmi3: bool) -> (&'static str, &'static str) {
    if fmi3 {
        crate::import::fmi3::fmu::platform()
    } else {
        platform()
    }
}

/// Every dynamic check of `groups`, skipped for `reason`.
fn skip_dynamic(report: &mut Report, groups: &[String], reason: &str) {
    for g in groups {
        for id in groups::planned(g) {
            report.findings.push(Finding::skip(&id, reason));
        }
    }
}

/// For an FMI 3.0 FMU every finding quotes FMI 3.0's section (the ids are shared); the
/// Model Exchange findings quote the Model Exchange sections.
fn relabel(mut report: Report) -> Report {
    for f in &mut report.findings {
        if report.standard == "FMI 3.0" {
            f.section = fmi3::sections::section(&f.id).into();
        } else if f.id.starts_with(me::ID_PREFIX) {
            f.section = me::sections::section(&f.id).into();
        }
    }
    report
}

/// The platforms an FMU has binaries for, each named once, as the binary's FAIL lists them: a
/// zip lists the folder `binaries/linux64/` and each file in it as entries of their own.
fn platforms_packaged(entries: &[String]) -> String {
    let platforms: std::collections::BTreeSet<&str> = entries
        .iter()
        .filter_map(|e| e.strip_prefix("binaries/"))
        .filter_map(|e| e.split('/').next())
        .filter(|platform| !platform.is_empty())
        .collect();
    if platforms.is_empty() {
        "it has no binaries".to_string()
    } else {
        format!("binaries for: {}", platforms.into_iter().collect::<Vec<_>>().join(", "))
    }
}

/// The binary's presence and the dynamic groups.
fn dynamic(
    fmu: &Path,
    unpacked: &Unpacked,
    entries: &[String],
    mut report: Report,
    options: &Options,
    interfaces: &Interfaces,
) -> Report {
    let md = &unpacked.md;
    let fmi3 = md.is_fmi3();
    let (platform_dir, suffix) = binaries_platform(fmi3);

    // The binary of each interface checked.
    let mut groups = Vec::new();
    let mut check_binary =
        |report: &mut Report, id: &str, relative: Option<String>, g: Vec<String>| {
            let Some(relative) = relative else {
                let element =
                    if id.starts_with(me::ID_PREFIX) { "ModelExchange" } else { "CoSimulation" };
                report.findings.push(Finding::fail(
                    id,
                    format!("no {element} modelIdentifier: the binary cannot be named"),
                ));
                skip_dynamic(report, &g, "no modelIdentifier");
                return;
            };
            if unpacked.path().join(&relative).is_file() {
                report.findings.push(Finding::pass(id, relative));
                groups.extend(g);
            } else {
                report.findings.push(Finding::fail(
                    id,
                    format!("{relative} is not in the FMU ({})", platforms_packaged(entries)),
                ));
                skip_dynamic(report, &g, &format!("no {platform_dir} binary"));
            }
        };
    if interfaces.co_simulation {
        let relative =
            md.model_identifier().map(|id| format!("binaries/{platform_dir}/{id}{suffix}"));
        check_binary(&mut report, "binary.present", relative, groups::all_of(fmi3));
    }
    if interfaces.model_exchange {
        check_binary(&mut report, "me.binary.present", me::library_relative(md), me::groups());
    }
    if groups.is_empty() {
        return report;
    }

    // Each group is its own child process: they run side by side, as many at once as the
    // machine has cores, which is what keeps a whole check of a fast FMU within seconds even
    // where every child starts an interpreter (pythonfmu). The report keeps the groups' order.
    if let Some(exe) = &options.child_exe {
        let standard = report.standard.clone();
        let found = side_by_side(&groups, |group| run_child(exe, fmu, group, options, &standard));
        report.findings.extend(found.into_iter().flatten());
        return report;
    }
    // In this process (no protection against a crashing FMU), one group after the other.
    for group in groups {
        let mut push = |f: Finding| report.findings.push(f);
        let mut sink = groups::Sink::new(&mut push);
        groups::run(&group, unpacked, &options.start_values, &mut sink);
    }
    report
}

/// `work` applied to every item on up to `available_parallelism` scoped threads (std only: the
/// library does not pull in a thread pool), the results in the items' order.
fn side_by_side<T: Sync, R: Send>(items: &[T], work: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len());
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let result = work(item);
                if let Ok(mut slots) = results.lock() {
                    slots[i] = Some(result);
                }
            });
        }
    });
    results.into_inner().unwrap_or_default().into_iter().flatten().collect()
}

/// Runs one group in `exe check-child`, turning a crash, an abort or a hang into findings.
/// `standard` ("FMI 2.0", "FMI 3.0") names the rules in the findings.
fn run_child(
    exe: &Path,
    fmu: &Path,
    group: &str,
    options: &Options,
    standard: &str,
) -> Vec<Finding> {
    let timeout = options.timeout;
    let planned = groups::planned(group);
    let mut command = Command::new(exe);
    command.arg("check-child").arg(fmu).arg(group);
    // The child unpacks into a folder of ours, so that a crash leaves nothing behind.
    let scratch = tempfile::Builder::new().prefix("actccs-check-child-").tempdir().ok();
    if let Some(dir) = &scratch {
        command.env("TMPDIR", dir.path());
    }
    for s in &options.start_values {
        command.arg(format!("--set={s}"));
    }
    child_dies_with_parent(&mut command);
    let spawned =
        command.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn();
    let mut child = match spawned {
        Ok(c) => c,
        Err(e) => {
            return planned
                .iter()
                .map(|id| {
                    Finding::skip(id, format!("cannot start {} check-child: {e}", exe.display()))
                })
                .collect()
        }
    };
    let stdout = child.stdout.take().expect("piped");
    let mut stderr = child.stderr.take().expect("piped");
    // Every line the child prints (one before each FMI call) is a sign of life: a call that
    // prints nothing for `timeout` is bounded there.
    let progress = Arc::new(Mutex::new((Vec::<String>::new(), Instant::now())));
    let out_reader = {
        let progress = Arc::clone(&progress);
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                let mut p = progress.lock().unwrap_or_else(|e| e.into_inner());
                p.0.push(line);
                p.1 = Instant::now();
            }
        })
    };
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let mut timed_out = false;
    let status = loop {
        let quiet_for = progress.lock().map(|p| p.1.elapsed()).unwrap_or_default();
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if quiet_for > timeout => {
                let _ = child.kill();
                timed_out = true;
                break child.wait().ok();
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let _ = out_reader.join();
    let lines = std::mem::take(&mut progress.lock().unwrap_or_else(|e| e.into_inner()).0);
    let stderr = err_reader.join().unwrap_or_default();
    let ending = match status {
        _ if timed_out => Ending::TimedOut(timeout),
        Some(s) if s.success() => Ending::Clean,
        Some(s) => Ending::Died(describe_exit(s)),
        None => Ending::Died("ended in an unknown way".into()),
    };
    let mut found = ChildTrace::parse(&lines).findings(group, &planned, &ending, &stderr, standard);
    // A child that ended cleanly but did not report a check (not the actccs binary?).
    for id in &planned {
        if !found.iter().any(|f| &f.id == id) {
            found.push(Finding::fail(
                id,
                format!(
                    "not reported by `{} check-child` (is it the actccs binary?)",
                    exe.display()
                ),
            ));
        }
    }
    // Keep the planned order; findings the plan does not know go last.
    let mut ordered: Vec<Finding> = Vec::new();
    for id in &planned {
        if let Some(pos) = found.iter().position(|f| &f.id == id) {
            ordered.push(found.remove(pos));
        }
    }
    ordered.extend(found);
    ordered
}

/// A check child must not outlive `check`: on Linux the kernel sends it SIGKILL when the
/// parent dies (PR_SET_PDEATHSIG), however the parent ends (a caller's timeout, a kill -9).
#[cfg(target_os = "linux")]
fn child_dies_with_parent(command: &mut Command) {
    use std::os::unix::process::CommandExt;
    // SAFETY: the closure runs in the forked child before exec and only makes async-signal-safe
    // calls (getpid/getppid/prctl/_exit), as `pre_exec` requires; it touches no memory of ours.
    let parent = unsafe { libc::getpid() };
    // SAFETY: see above: prctl, getppid and _exit are async-signal-safe.
    unsafe {
        command.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // The parent may have died between fork and prctl: then nobody signals us.
            if libc::getppid() != parent {
                libc::_exit(1);
            }
            Ok(())
        })
    };
}

#[cfg(not(target_os = "linux"))]
fn child_dies_with_parent(_command: &mut Command) {}

#[cfg(unix)]
fn describe_exit(s: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match s.signal() {
        Some(sig) => {
            let name = match sig {
                4 => "SIGILL",
                6 => "SIGABRT",
                7 => "SIGBUS",
                8 => "SIGFPE",
                9 => "SIGKILL",
                11 => "SIGSEGV",
                _ => "signal",
            };
            format!("crashed ({name}, signal {sig})")
        }
        None => format!("made the checker child exit with code {}", s.code().unwrap_or(-1)),
    }
}

#[cfg(not(unix))]
fn describe_exit(s: std::process::ExitStatus) -> String {
    format!("made the checker child exit with {s}")
}

/// Where the report goes by default: `./actccs-out/check/<model>.md`.
pub fn default_report_path(report: &Report) -> PathBuf {
    let name: String = report
        .model
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' })
        .collect();
    let name = if name.is_empty() || name.starts_with('.') { format!("fmu{name}") } else { name };
    PathBuf::from("actccs-out").join("check").join(format!("{name}.md"))
}

#[cfg(test)]
mod side_by_side_tests {
    use super::side_by_side;

    #[test]
    fn results_keep_the_items_order_and_every_item_runs_once() {
        let items: Vec<u64> = (0..37).collect();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let squares = side_by_side(&items, |&i| {
            calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            // Later items finish first, so the order is not the order of completion.
            std::thread::sleep(std::time::Duration::from_micros(40 - i));
            i * i
        });
        assert_eq!(squares, items.iter().map(|i| i * i).collect::<Vec<_>>());
        assert_eq!(calls.into_inner(), items.len());
        assert!(side_by_side(&[] as &[u64], |&i| i).is_empty());
    }
}

#[cfg(test)]
mod platforms_packaged_tests {
    use super::platforms_packaged;

    fn entries(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    #[test]
    fn each_platform_is_named_once_and_folder_entries_add_no_empty_name() {
        let listed = entries(&[
            "modelDescription.xml",
            "binaries/",
            "binaries/linux64/",
            "binaries/linux64/M.so",
            "binaries/win64/M.dll",
            "binaries/linux64/libextra.so",
        ]);
        assert_eq!(platforms_packaged(&listed), "binaries for: linux64, win64");
    }

    #[test]
    fn an_fmu_without_binaries_says_so() {
        assert_eq!(platforms_packaged(&entries(&["modelDescription.xml"])), "it has no binaries");
        assert_eq!(platforms_packaged(&entries(&["binaries/"])), "it has no binaries");
    }
}
