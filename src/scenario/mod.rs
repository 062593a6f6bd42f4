//! The scenario file (TOML): which FMUs, their parameters, how they connect, how long and how
//! finely to run, and what to record. Documented key by key in docs/scenario.md.

pub mod experiment;
pub mod import_as;
pub mod names;

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use actccs_cosim::error::RunError;
use actccs_cosim::run_loop::Grid;
use actccs_cosim::spec::{self, StartValue, SystemSpec};
use serde::{Deserialize, Serialize};

/// The co-simulation algorithm a scenario (or `--algorithm`) names, mapped to the library's
/// implementations of `actccs_cosim::algorithm::Algorithm` by [`Algorithm::build`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Sequential: each FMU steps with the outputs its predecessors produced this step.
    #[default]
    GaussSeidel,
    /// Parallel: every FMU steps with the outputs of the previous communication point.
    Jacobi,
}

impl Algorithm {
    /// The library's algorithm of this name, not yet set up for a system.
    pub fn build(self) -> Box<dyn actccs_cosim::algorithm::Algorithm> {
        match self {
            Algorithm::GaussSeidel => Box::new(actccs_cosim::algorithm::GaussSeidel::default()),
            Algorithm::Jacobi => Box::new(actccs_cosim::algorithm::Jacobi::default()),
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Algorithm::GaussSeidel => "gauss-seidel",
            Algorithm::Jacobi => "jacobi",
        })
    }
}

fn default_stop_time() -> f64 {
    30.0
}
fn default_step() -> f64 {
    1e-3
}
fn default_stats_from() -> f64 {
    5.0
}
fn default_true() -> bool {
    true
}
fn default_init_iterations() -> u32 {
    20
}
fn default_fmi_version() -> u8 {
    2
}

/// The keys of a scenario file's top level, as [`Scenario`] names its fields (a unit test
/// holds the two together): what `--set KEY=VALUE` can set besides instances' parameters.
pub const KEYS: [&str; 14] = [
    "name",
    "description",
    "start_time",
    "stop_time",
    "step",
    "algorithm",
    "output_interval",
    "stats_from",
    "outputs",
    "standard_connections",
    "connections",
    "init_iterations",
    "fmi_version",
    "instances",
];

/// One co-simulation run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A short name: results and plots carry it.
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub start_time: f64,
    #[serde(default = "default_stop_time")]
    pub stop_time: f64,
    /// Communication step (s); kept internally as integer nanoseconds.
    #[serde(default = "default_step")]
    pub step: f64,
    #[serde(default)]
    pub algorithm: Algorithm,
    /// Interval of the CSV rows (s); a multiple of `step`. Default: every step.
    #[serde(default)]
    pub output_interval: Option<f64>,
    /// Statistics start here (s).
    #[serde(default = "default_stats_from")]
    pub stats_from: f64,
    /// CSV columns as `instance.variable`; empty: every connected signal and the catenary
    /// monitors.
    #[serde(default)]
    pub outputs: Vec<String>,
    /// Add the connections of docs/model.md §2 between the instances present (by instance name).
    #[serde(default = "default_true")]
    pub standard_connections: bool,
    /// More connections, `["from_instance.output", "to_instance.input"]`.
    #[serde(default)]
    pub connections: Vec<(String, String)>,
    /// Bound on the passes that make initial values consistent before
    /// fmi2ExitInitializationMode.
    #[serde(default = "default_init_iterations")]
    pub init_iterations: u32,
    /// Which of our FMUs an instance naming one by model identifier gets: 2, the FMI 2.0 ones
    /// (target/fmu/), or 3, the FMI 3.0 ones (target/fmu3/). FMUs named by path are what they
    /// are.
    #[serde(default = "default_fmi_version")]
    pub fmi_version: u8,
    /// The instances by name.
    pub instances: BTreeMap<String, InstanceSpec>,
    /// Which of start_time, stop_time and step the file (with --set) leaves out: until
    /// [`Loaded::new`] takes them from the FMUs' DefaultExperiment (scenario::experiment).
    #[serde(skip)]
    pub unset_times: Vec<String>,
}

/// One FMU instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceSpec {
    /// One of our FMUs by model identifier (`Catenary`, `Pantograph`, `HalfTrolleybus`,
    /// `PAIController`), or a path to any FMI 2.0 Co-Simulation `.fmu` (relative to the
    /// scenario file).
    pub fmu: String,
    /// Start values of parameters and inputs, by variable name.
    #[serde(default)]
    pub parameters: BTreeMap<String, toml::Value>,
    /// "co-simulation" or "model-exchange": the interface to import the FMU by (default:
    /// Co-Simulation where declared, else Model Exchange); [`import_as`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fmi_type: Option<String>,
    /// A Model Exchange instance's solver: bdf, rk4 or euler (default bdf).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<String>,
    /// Its relative and absolute tolerances (the adaptive solver), and the fixed solvers' step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
}

/// The connections of docs/model.md §2: (from, to).
pub const STANDARD_CONNECTIONS: &[(&str, &str)] = &[
    ("trolleybus.x", "catenary.x"),
    ("trolleybus.x", "controller.x"),
    ("trolleybus.v_travel", "catenary.v"),
    ("trolleybus.z_base", "pantograph.z_base"),
    ("trolleybus.v_base", "pantograph.v_base"),
    ("trolleybus.a_base", "pantograph.a_base"),
    ("trolleybus.beta2", "pantograph.beta_base"),
    ("trolleybus.w2", "pantograph.w_base"),
    ("pantograph.F_base", "trolleybus.F_pantograph"),
    ("pantograph.z_head", "catenary.z_head"),
    ("pantograph.v_head", "catenary.v_head"),
    ("pantograph.F_static", "catenary.F_static"),
    ("catenary.F_applied", "pantograph.F_applied"),
    ("catenary.F_contact", "controller.F_contact"),
    ("catenary.h_wire", "pantograph.h_wire"),
    ("catenary.Z_wire", "pantograph.Z_wire"),
    ("catenary.K_wire", "pantograph.K_wire"),
    ("catenary.v_wire", "pantograph.v_wire"),
    ("catenary.z_touch", "controller.z_touch"),
    ("catenary.wire_present", "controller.wire_present"),
    ("pantograph.z_head", "controller.z_head"),
    ("controller.F_act", "pantograph.F_act"),
    ("pantograph.v_act", "controller.v_act"),
];

/// A scenario that cannot be used, with where the problem is.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    pub file: String,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "{}:{l}:{c}: {}", self.file, self.message),
            _ => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// A scenario as loaded: the scenario, and the folder that relative FMU paths start from.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub scenario: Scenario,
    pub file: String,
    pub base_dir: PathBuf,
}

/// 1-based line and column of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column =
        before.rfind('\n').map_or(before.chars().count(), |nl| before[nl + 1..].chars().count())
            + 1;
    (line, column)
}

/// Parses a scenario from TOML text, with `--set` overrides applied first.
pub fn parse(text: &str, file: &str, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    let error = |message: String, span: Option<std::ops::Range<usize>>| {
        let (line, column) = span
            .map(|s| line_column(text, s.start))
            .map_or((None, None), |(l, c)| (Some(l), Some(c)));
        ScenarioError { file: file.to_string(), line, column, message }
    };
    let original: toml::Table =
        text.parse().map_err(|e: toml::de::Error| error(e.message().to_string(), e.span()))?;
    let mut table = original.clone();
    for o in overrides {
        apply_override(&mut table, o).map_err(|m| ScenarioError {
            file: file.to_string(),
            line: None,
            column: None,
            message: m,
        })?;
    }
    // Deserializing the edited table loses the spans; if it fails, deserialize the text again
    // (without overrides) for a located message, else name the first override after which the
    // scenario no longer deserializes (the error alone, e.g. "invalid type: string", does not
    // say which key).
    let unset_times: Vec<String> = experiment::TIME_KEYS
        .iter()
        .filter(|k| !table.contains_key(**k))
        .map(|k| k.to_string())
        .collect();
    let mut scenario: Scenario = match Scenario::deserialize(table) {
        Ok(s) => s,
        Err(e) => {
            return Err(match toml::from_str::<Scenario>(text) {
                Err(located) => error(located.message().to_string(), located.span()),
                Ok(_) => {
                    let mut partial = original;
                    let culprit = overrides.iter().find_map(|o| {
                        let _ = apply_override(&mut partial, o);
                        Scenario::deserialize(partial.clone()).err().map(|e| (o, e))
                    });
                    match culprit {
                        Some((o, e)) => error(format!("--set {o}: {}", e.message()), None),
                        None => error(format!("after --set: {}", e.message()), None),
                    }
                }
            })
        }
    };
    check(&scenario).map_err(|m| error(m, None))?;
    scenario.unset_times = unset_times;
    Ok(scenario)
}

/// Reads and parses a scenario file.
pub fn load(path: &Path, overrides: &[String]) -> Result<Loaded, ScenarioError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        file: file.clone(),
        line: None,
        column: None,
        message: if e.kind() == std::io::ErrorKind::NotFound {
            crate::input_file::NOT_FOUND.to_string()
        } else {
            format!("cannot read: {e}")
        },
    })?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    from_text(&text, file, base_dir, overrides)
}

/// A scenario from its file's `text` (named `file`, relative FMU paths from `base_dir`), with
/// `--set` overrides: parsed, its times and outputs filled in, its names checked.
pub fn from_text(
    text: &str,
    file: String,
    base_dir: PathBuf,
    overrides: &[String],
) -> Result<Loaded, ScenarioError> {
    let scenario = parse(text, &file, overrides)?;
    let loaded = Loaded::new(scenario, file, base_dir)?;
    names::check(&loaded, text)?;
    Ok(loaded)
}

/// `--set instance.parameter=value`, `--set instances.<name>.<key>=value` (an instance's own
/// key: `fmi_type`, `solver`, ...) or `--set key=value` (a scenario key). The value is read as
/// TOML (`2`, `0.5`, `true`, `"text"`); anything that is not TOML is taken as a string.
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (key, raw) = assignment.split_once('=').ok_or_else(|| {
        format!("--set {assignment}: expected KEY=VALUE or INSTANCE.PARAMETER=VALUE")
    })?;
    let key = key.trim();
    let value = parse_value(raw.trim());
    if let Some(instance_key) = key.strip_prefix("instances.") {
        let (instance, name) = instance_key.split_once('.').ok_or_else(|| {
            format!("--set {assignment}: expected instances.<instance>.<key>=VALUE")
        })?;
        instance_table(table, assignment, instance)?.insert(name.to_string(), value);
        return Ok(());
    }
    match key.split_once('.') {
        None => {
            table.insert(key.to_string(), value);
        }
        Some((instance, parameter)) => {
            let parameters = instance_table(table, assignment, instance)?
                .entry("parameters")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                .as_table_mut()
                .ok_or_else(|| {
                    format!("--set {assignment}: instances.{instance}.parameters is not a table")
                })?;
            parameters.insert(parameter.to_string(), value);
        }
    }
    Ok(())
}

/// The table of `[instances.<instance>]`, or the error naming the instances there are.
fn instance_table<'t>(
    table: &'t mut toml::Table,
    assignment: &str,
    instance: &str,
) -> Result<&'t mut toml::Table, String> {
    let instances = table
        .get_mut("instances")
        .and_then(toml::Value::as_table_mut)
        .ok_or_else(|| format!("--set {assignment}: the scenario has no instances"))?;
    let known: Vec<_> = instances.keys().cloned().collect();
    instances.get_mut(instance).and_then(toml::Value::as_table_mut).ok_or_else(|| {
        format!(
            "--set {assignment}: unknown instance '{instance}' (instances: {})",
            known.join(", ")
        )
    })
}

fn parse_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

/// Checks what the types cannot: times, steps, names.
pub(crate) fn check(s: &Scenario) -> Result<(), String> {
    let finite = |name: &str, v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(format!("{name} = {v}: must be finite"))
        }
    };
    if !matches!(s.fmi_version, 2 | 3) {
        return Err(format!(
            "fmi_version = {}: must be 2 (our FMI 2.0 FMUs, target/fmu) or 3 (our FMI 3.0 FMUs, target/fmu3)",
            s.fmi_version
        ));
    }
    finite("start_time", s.start_time)?;
    finite("stop_time", s.stop_time)?;
    finite("stats_from", s.stats_from)?;
    if s.stop_time <= s.start_time {
        return Err(format!(
            "stop_time = {} must be after start_time = {}",
            s.stop_time, s.start_time
        ));
    }
    if !(s.step.is_finite() && s.step >= 1e-9) {
        return Err(format!("step = {}: must be at least 1 ns", s.step));
    }
    if s.step > s.stop_time - s.start_time {
        return Err(format!(
            "step = {} is longer than the run ({} s)",
            s.step,
            s.stop_time - s.start_time
        ));
    }
    Grid::new(s.start_time, s.stop_time, s.step, true)?;
    let steps = (s.stop_time - s.start_time) / s.step;
    if steps > 1e10 {
        return Err(format!("{steps:.3e} steps of {} s: too many", s.step));
    }
    if let Some(dt) = s.output_interval {
        let ratio = dt / s.step;
        if !(dt.is_finite() && ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() < 1e-6) {
            return Err(format!(
                "output_interval = {dt}: must be a positive multiple of step = {}",
                s.step
            ));
        }
    }
    // The name becomes the default output folder: one made only of dots (or nothing) would
    // be the parent or the folder itself.
    if s.name.trim().is_empty() || s.name.chars().all(|c| c == '.') {
        return Err(format!(
            "name = {:?}: required, and not only dots (it names the output folder)",
            s.name
        ));
    }
    if s.instances.is_empty() {
        return Err("no instances".into());
    }
    for (name, instance) in &s.instances {
        if name.is_empty() || name.contains('.') || name.contains(char::is_whitespace) {
            return Err(format!(
                "instance name '{name}': must be non-empty, without dots or spaces"
            ));
        }
        import_as::import_as(name, instance)?;
    }
    for (from, to) in &s.connections {
        for end in [from, to] {
            if end.split_once('.').is_none() {
                return Err(format!("connection {from} -> {to}: '{end}' is not instance.variable"));
            }
        }
    }
    Ok(())
}

impl Scenario {
    /// The connections to make: the standard ones among the present instances, then the
    /// scenario's own (duplicates removed, order kept).
    pub fn all_connections(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = Vec::new();
        if self.standard_connections {
            for (from, to) in STANDARD_CONNECTIONS {
                let present = |end: &str| {
                    end.split_once('.').is_some_and(|(i, _)| self.instances.contains_key(i))
                };
                if present(from) && present(to) {
                    out.push((from.to_string(), to.to_string()));
                }
            }
        }
        for c in &self.connections {
            if !out.contains(c) {
                out.push(c.clone());
            }
        }
        out
    }

    /// The communication points of a run: whole steps from start_time and, where stop_time is
    /// not on the step grid, one last shorter step onto it — [`Grid::new`]'s rule, the one the
    /// run loop uses (a system whose FMUs cannot vary their step refuses that remainder before
    /// it starts, src/run.rs). The scenario's check made sure of this grid when it was loaded.
    pub fn grid(&self) -> Grid {
        Grid::new(self.start_time, self.stop_time, self.step, true)
            .expect("a checked scenario has a grid (scenario::check)")
    }

    /// Every how many steps a CSV row is written.
    pub fn output_every(&self) -> u64 {
        self.output_interval.map_or(1, |dt| (dt / self.step).round().max(1.0) as u64)
    }
}

/// Where our FMUs are: $ACTCCS_FMU_DIR, else `target/fmu` beside the running binary's folder
/// (target/release/actccs → target/fmu), else this source tree's target/fmu.
pub fn fmu_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("ACTCCS_FMU_DIR") {
        return PathBuf::from(dir);
    }
    if let Some(dir) = std::env::current_exe().ok().and_then(|exe| {
        exe.ancestors()
            .skip(1)
            .take(3)
            .map(|d| d.join("fmu"))
            .find(|d| d.join("Catenary.fmu").is_file())
    }) {
        return dir;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("fmu")
}

/// Where our FMI 3.0 FMUs are: `fmu3` beside [`fmu_dir`] (target/fmu3).
pub fn fmu3_dir() -> PathBuf {
    let dir = fmu_dir();
    dir.parent().map_or_else(|| PathBuf::from("fmu3"), |p| p.join("fmu3"))
}

/// [`resolve_fmu`] for a scenario's `fmi_version`: our FMUs by model identifier from
/// target/fmu3 for 3.
pub fn resolve_fmu_version(spec: &str, base_dir: &Path, fmi_version: u8) -> PathBuf {
    if fmi_version == 3 && names::is_identifier(spec) {
        fmu3_dir().join(format!("{spec}.fmu"))
    } else {
        resolve_fmu(spec, base_dir)
    }
}

/// The .fmu file an instance spec names: a path (relative to the scenario's folder), or one of
/// our FMI 2.0 FMUs by model identifier.
pub fn resolve_fmu(spec: &str, base_dir: &Path) -> PathBuf {
    if !names::is_identifier(spec) {
        let p = Path::new(spec);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            base_dir.join(p)
        }
    } else {
        fmu_dir().join(format!("{spec}.fmu"))
    }
}

/// A scenario value as a start value; TOML structure (e.g. the catenary's `line` as an array
/// of tables) is passed on as JSON text, for String parameters.
fn start_value(value: &toml::Value) -> StartValue {
    match value {
        toml::Value::Float(f) => StartValue::Real(*f),
        toml::Value::Integer(i) => StartValue::Integer(*i),
        toml::Value::Boolean(b) => StartValue::Boolean(*b),
        toml::Value::String(s) => StartValue::String(s.clone()),
        other => {
            StartValue::String(serde_json::to_string(other).unwrap_or_else(|_| other.to_string()))
        }
    }
}

impl Loaded {
    /// The loaded scenario, with what it leaves to its FMUs filled in: the times from their
    /// DefaultExperiment and, without outputs or connections, every output recorded
    /// (scenario::experiment).
    pub fn new(
        scenario: Scenario,
        file: String,
        base_dir: PathBuf,
    ) -> Result<Loaded, ScenarioError> {
        let mut loaded = Loaded { scenario, file, base_dir };
        experiment::fill(&mut loaded)?;
        Ok(loaded)
    }

    /// The .fmu file an instance's `fmu` names for this scenario's `fmi_version` (ours from
    /// target/fmu3 for 3): what `run` opens, and so what `export-ssp`, `cross-check export`,
    /// a sweep's checks and the parameter-name check read.
    pub fn fmu_file(&self, spec: &str) -> PathBuf {
        resolve_fmu_version(spec, &self.base_dir, self.scenario.fmi_version)
    }

    /// The system this scenario describes, for the general co-simulation library: FMU files
    /// resolved, the standard connections of model.md §2 expanded.
    pub fn system_spec(&self) -> SystemSpec {
        let s = &self.scenario;
        let instances = s
            .instances
            .iter()
            .map(|(name, i)| spec::InstanceSpec {
                name: name.clone(),
                fmu: self.fmu_file(&i.fmu),
                not_found_hint: if !names::is_identifier(&i.fmu) {
                    String::new()
                } else {
                    " (build ours with `cargo build --release`)".to_string()
                },
                start_values: i
                    .parameters
                    .iter()
                    .map(|(k, v)| (k.clone(), start_value(v)))
                    .collect(),
                // Checked when the scenario was parsed ([`check`]).
                import: import_as::import_as(name, i).unwrap_or_default(),
            })
            .collect();
        SystemSpec {
            file: self.file.clone(),
            start_time: s.start_time,
            stop_time: s.stop_time,
            instances,
            connections: s.all_connections(),
        }
    }
}

/// A scenario error as the run error the library reports, with its position in the file.
impl From<ScenarioError> for RunError {
    fn from(e: ScenarioError) -> RunError {
        let file = match (e.line, e.column) {
            (Some(l), Some(c)) => format!("{}:{l}:{c}", e.file),
            _ => e.file,
        };
        RunError::Scenario { file, message: e.message }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "t"
[instances.trolleybus]
fmu = "HalfTrolleybus"
parameters = { suspension = false }
[instances.catenary]
fmu = "Catenary"
"#;

    #[test]
    fn defaults_apply() {
        let s = parse(MINIMAL, "t.toml", &[]).unwrap();
        assert_eq!(s.stop_time, 30.0);
        assert_eq!(s.step, 1e-3);
        assert_eq!(s.stats_from, 5.0);
        assert_eq!(s.algorithm, Algorithm::GaussSeidel);
        let g = s.grid();
        assert_eq!((g.start_ns, g.step_ns, g.n_steps, g.last_ns), (0, 1_000_000, 30_000, 0));
        let c = s.all_connections();
        assert!(c.contains(&("trolleybus.x".into(), "catenary.x".into())));
        assert!(!c.iter().any(|(f, t)| f.starts_with("pantograph") || t.starts_with("pantograph")));
    }

    /// A stop time off the step grid: the scenario's grid is the run loop's (whole steps, then
    /// the shortened remainder onto stop_time), not round((stop − start)/step) steps, which
    /// would end at 1.000 s here.
    #[test]
    fn the_grid_is_the_run_loops() {
        let sets = ["stop_time=1.0004".to_string()];
        let s = parse(MINIMAL, "t.toml", &sets).unwrap();
        let g = s.grid();
        assert_eq!(g, Grid::new(0.0, 1.0004, 1e-3, true).unwrap());
        assert_eq!((g.n_steps, g.last_ns), (1001, 400_000));
        assert_eq!(g.time_ns(g.n_steps), 1_000_400_000);
        // A clock the run loop cannot hold is refused when the scenario is read.
        let far = ["stop_time=1e10".to_string(), "step=1".to_string()];
        let e = parse(MINIMAL, "t.toml", &far).unwrap_err().to_string();
        assert!(e.contains("outside the master's clock"), "{e}");
    }

    #[test]
    fn overrides_reach_instances_and_scenario_keys() {
        let s = parse(
            MINIMAL,
            "t.toml",
            &[
                "stop_time=2".into(),
                "catenary.c_w=0".into(),
                "algorithm=\"jacobi\"".into(),
                "catenary.line=[{\"spans\":1}]".into(),
            ],
        )
        .unwrap();
        assert_eq!(s.stop_time, 2.0);
        assert_eq!(s.algorithm, Algorithm::Jacobi);
        assert_eq!(s.instances["catenary"].parameters["c_w"], toml::Value::Integer(0));
        assert!(matches!(
            s.instances["catenary"].parameters["line"],
            toml::Value::String(_) | toml::Value::Array(_)
        ));
        let e = parse(MINIMAL, "t.toml", &["nobody.x=1".into()]).unwrap_err();
        assert!(e.message.contains("unknown instance 'nobody'"), "{e}");
    }

    #[test]
    fn instances_keys_set_an_instances_own_keys_not_its_parameters() {
        let sets = ["instances.trolleybus.fmi_type=model-exchange".to_string()];
        let s = parse(MINIMAL, "t.toml", &sets).unwrap();
        let trolleybus = &s.instances["trolleybus"];
        assert_eq!(trolleybus.fmi_type.as_deref(), Some("model-exchange"));
        assert!(!trolleybus.parameters.contains_key("fmi_type"));
        let e = parse(MINIMAL, "t.toml", &["instances.nobody.fmi_type=x".into()]).unwrap_err();
        assert!(e.message.contains("unknown instance 'nobody'"), "{e}");
        let e = parse(MINIMAL, "t.toml", &["instances.catenary=1".into()]).unwrap_err();
        assert!(e.message.contains("instances.<instance>.<key>"), "{e}");
        // A key the instance table does not have is refused as the file's own would be.
        let e = parse(MINIMAL, "t.toml", &["instances.catenary.bogus=1".into()]).unwrap_err();
        assert!(e.message.contains("bogus"), "{e}");
    }

    #[test]
    fn errors_have_line_and_column() {
        let bad = "name = \"t\"\nstop_time = 3\nbogus = 1\n[instances.a]\nfmu = \"x\"\n";
        let e = parse(bad, "bad.toml", &[]).unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.to_string().starts_with("bad.toml:3:1:"), "{e}");
        let syntax = "name = \"t\"\nstep = = 1\n";
        let e = parse(syntax, "s.toml", &[]).unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
    }

    #[test]
    fn keys_are_the_scenarios_fields() {
        let e = parse("name = \"t\"\nbogus = 1\n", "k.toml", &[]).unwrap_err().message;
        let expected = e.split("expected one of ").nth(1).unwrap_or_else(|| panic!("{e}"));
        let fields: Vec<&str> = expected.split(", ").map(|k| k.trim_matches('`')).collect();
        assert_eq!(fields, KEYS);
    }

    #[test]
    fn bad_steps_are_refused() {
        for o in
            ["step=-1", "step=0", "step=1e9", "stop_time=-5", "output_interval=0.0015", "step=nan"]
        {
            assert!(parse(MINIMAL, "t.toml", &[o.into()]).is_err(), "{o}");
        }
    }
}
