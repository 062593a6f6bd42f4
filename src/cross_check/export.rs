//! `actccs cross-check export DIR`: our four FMUs as an FMI Cross-Check vendor tree,
//! `DIR/fmus/2.0/cs/linux64/ACTCCS/<version>/<Model>/` with the `.fmu`, `_ref.opt`, `_in.csv`,
//! `_ref.csv` and `README.md`; with `--fmi-version 3`, our FMI 3.0 FMUs (target/fmu3) in
//! `DIR/fmus/3.0/cs/x86_64-linux/ACTCCS/...`, the coupled run made with them
//! (`fmi_version = 3`).
//!
//! The input signals are what each FMU really receives in the coupled system: the default
//! study's active run (examples/active_v20.toml: the trolleybus at 20 m/s, the Catenary's
//! hybrid contact, the PA-I controller at 110 N) is run by our master and every connection's
//! source is recorded at each step; an FMU's `_in.csv` holds the signals that drive its inputs
//! (the Catenary driven along the line past a support with the pantograph head pressing the
//! wire, the Pantograph pressed by the wire and pushed by the actuator, and so on). Its
//! `_ref.csv` is then computed by `actccs simulate`'s code path on the FMU alone with its own
//! defaults, as any importer is asked to run it.

use std::path::{Path, PathBuf};

use actccs_cosim::cross_check::import::simulate_options;
use actccs_cosim::cross_check::layout::{self, RefOpt};
use actccs_cosim::csv_io;
use actccs_cosim::import::{read_description, Causality};
use actccs_cosim::simulate::simulate;

use crate::error::RunError;
use crate::run::{run, Recorded, RunOptions};
use crate::scenario::Loaded;
use crate::studies::{embedded, ACTIVE_V20};

/// Our tool's ID in the cross-check's tools table.
pub const TOOL_ID: &str = "ACTCCS";
/// The run the exported files describe (s): long enough for the head to pass a support
/// (x = 30 m at 1.5 s) and the controller to settle its first transient.
pub const STOP_TIME: f64 = 2.0;
const STEP: f64 = 0.001;
/// Not used by our fixed-step FMUs (RK4 at solver_step); a value the rules' example gives.
const REL_TOL: f64 = 1e-4;

/// The outputs in each `_ref.csv` (the rules recommend at most 10 important variables).
const REFERENCE_OUTPUTS: &[(&str, &[&str])] = &[
    (
        "Catenary",
        &[
            "F_contact",
            "F_applied",
            "Z_wire",
            "K_wire",
            "h_wire",
            "z_touch",
            "gap",
            "contact",
            "wire_present",
            "risk",
        ],
    ),
    (
        "Pantograph",
        &[
            "z_head", "v_head", "a_head", "z_boom", "v_boom", "h_head", "theta", "F_static",
            "F_base", "v_act",
        ],
    ),
    (
        "HalfTrolleybus",
        &["x", "v_travel", "z_base", "v_base", "a_base", "z2", "a2", "beta2", "z1f", "z1r"],
    ),
    ("PAIController", &["F_act", "mode", "z_demand", "error", "saturated"]),
];

/// One exported model.
#[derive(Debug, Clone)]
pub struct Exported {
    pub model: String,
    pub dir: PathBuf,
    /// The inputs in `_in.csv` (empty: no file).
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub rows: usize,
}

/// The coupled run whose signals drive the exported FMUs, every connection's source recorded.
fn coupled_run(work: &Path, fmi_version: u8) -> Result<(Loaded, Recorded), RunError> {
    let mut loaded = embedded(
        ACTIVE_V20,
        "examples/active_v20.toml",
        &[format!("stop_time={STOP_TIME}"), format!("fmi_version={fmi_version}")],
    )?;
    let mut sources: Vec<String> = Vec::new();
    for (from, _) in loaded.scenario.all_connections() {
        if !sources.contains(&from) {
            sources.push(from);
        }
    }
    loaded.scenario.outputs = sources;
    loaded.scenario.step = STEP;
    loaded.scenario.output_interval = None;
    let opts = RunOptions {
        out_dir: work.to_path_buf(),
        quiet: true,
        plots: false,
        fmus: None,
        record_all: true,
    };
    let outcome = run(&loaded, &opts)?;
    Ok((loaded, outcome.recorded))
}

/// One input column of an `_in.csv`.
enum InputSignal<'r> {
    /// The recorded series of the output connected to it.
    Recorded(&'r [f64]),
    /// Not connected in the coupled system: its start value all along.
    Start(f64),
}

impl InputSignal<'_> {
    fn at(&self, k: usize) -> f64 {
        match self {
            InputSignal::Recorded(series) => series[k],
            InputSignal::Start(v) => *v,
        }
    }
}

/// Every input of the FMU at `fmu` (in declared order) with its signal when it is `instance`
/// of the coupled run: what is connected to it, else its start value (Booleans 0/1, as the
/// cross-check's CSV rules write them).
fn input_signals<'r>(
    loaded: &Loaded,
    recorded: &'r Recorded,
    instance: &str,
    fmu: &Path,
) -> Result<Vec<(String, InputSignal<'r>)>, RunError> {
    let md = read_description(fmu).map_err(RunError::Import)?;
    let connections = loaded.scenario.all_connections();
    let mut out = Vec::new();
    for var in md.variables.iter().filter(|v| v.causality == Causality::Input) {
        let to = format!("{instance}.{}", var.name);
        let from = connections.iter().find(|(_, t)| *t == to).map(|(f, _)| f);
        let signal = match from.and_then(|f| recorded.column(f)) {
            Some(series) => InputSignal::Recorded(series),
            None => {
                let start = var.start.as_deref().unwrap_or("0");
                let value = match start {
                    "true" => 1.0,
                    "false" => 0.0,
                    number => number.parse().map_err(|_| RunError::Scenario {
                        file: fmu.display().to_string(),
                        message: format!("input '{}': start {start:?} is not a number", var.name),
                    })?,
                };
                InputSignal::Start(value)
            }
        };
        out.push((var.name.clone(), signal));
    }
    Ok(out)
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
    move |e| RunError::io(path, e)
}

/// Writes the vendor tree of our FMUs of FMI `fmi_version` (2 or 3) under `root`; fails naming
/// any file over the rules' size limits.
pub fn export(root: &Path, fmi_version: u8) -> Result<Vec<Exported>, RunError> {
    let work = tempfile::tempdir().map_err(|e| RunError::io(std::env::temp_dir(), e))?;
    let (loaded, recorded) = coupled_run(work.path(), fmi_version)?;
    let version = env!("CARGO_PKG_VERSION");
    let opt = RefOpt { start_time: 0.0, stop_time: STOP_TIME, step_size: STEP, rel_tol: REL_TOL };
    let mut exported = Vec::new();
    for (instance, spec) in &loaded.scenario.instances {
        let model = spec.fmu.clone();
        let outputs = REFERENCE_OUTPUTS
            .iter()
            .find(|(m, _)| *m == model)
            .map(|(_, o)| o.iter().map(|s| s.to_string()).collect::<Vec<_>>())
            .ok_or_else(|| RunError::Scenario {
                file: loaded.file.clone(),
                message: format!("instance '{instance}': {model} is not one of our FMUs"),
            })?;
        let dir = layout::fmu_dir(root, layout::variant(fmi_version), TOOL_ID, version, &model);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let fmu = dir.join(format!("{model}.fmu"));
        let source = loaded.fmu_file(&spec.fmu);
        std::fs::copy(&source, &fmu).map_err(io(&source))?;
        std::fs::write(dir.join(format!("{model}_ref.opt")), opt.to_text()).map_err(io(&dir))?;
        let signals = input_signals(&loaded, &recorded, instance, &fmu)?;
        let in_csv = dir.join(format!("{model}_in.csv"));
        let inputs: Vec<String> = signals.iter().map(|(n, _)| n.clone()).collect();
        if !signals.is_empty() {
            let rows: Vec<(f64, Vec<String>)> = recorded
                .time
                .iter()
                .enumerate()
                .map(|(k, &t)| (t, signals.iter().map(|(_, s)| format!("{}", s.at(k))).collect()))
                .collect();
            csv_io::write(&in_csv, &inputs, &rows)?;
        }
        let input = (!signals.is_empty()).then(|| in_csv.clone());
        let sim =
            simulate(&fmu, &simulate_options(&opt, input, outputs.clone())).map_err(|f| f.error)?;
        csv_io::write(&dir.join(format!("{model}_ref.csv")), &sim.names, &sim.rows)?;
        let readme = readme(&model, instance, &inputs, &outputs, &opt, fmi_version);
        std::fs::write(dir.join("README.md"), readme).map_err(io(&dir))?;
        exported.push(Exported { model, dir, inputs, outputs, rows: sim.rows.len() });
    }
    let over = layout::oversized(&root.join("fmus"));
    if let Some((path, size)) = over.first() {
        return Err(RunError::io(
            path,
            format!("{size} bytes: over the cross-check's limit (.fmu 10 MB, other files 1 MB)"),
        ));
    }
    Ok(exported)
}

/// What a test FMU's README says: the model, where its inputs come from, how the reference was
/// computed and how to reproduce it, in the words of FMI `fmi_version`.
fn readme(
    model: &str,
    instance: &str,
    inputs: &[String],
    outputs: &[String],
    opt: &RefOpt,
    fmi_version: u8,
) -> String {
    // libcosim imports FMI 2.0 only (docs/fmi.md).
    let (standard, do_step, runners) = if fmi_version == 3 {
        ("FMI 3.0", "fmi3DoStep", "FMPy")
    } else {
        ("FMI 2.0", "fmi2DoStep", "FMPy and libcosim")
    };
    let version = env!("CARGO_PKG_VERSION");
    let input_text = if inputs.is_empty() {
        "The FMU has no inputs.".to_string()
    } else {
        format!(
            "`{model}_in.csv` holds the inputs {}: the signals this FMU receives as instance \
             `{instance}` of the coupled system of `examples/active_v20.toml` (the half trolleybus \
             at 20 m/s, the catenary's hybrid contact law, the PA-I controller holding 110 N), \
             run by the actccs master over the same time and recorded at every 1 ms step (an \
             input that system leaves unconnected keeps its start value). Reals \
             are interpolated linearly between rows (the cross-check rules); the file has a row \
             at every communication point, so any importer gives the FMU the same values.",
            inputs.iter().map(|i| format!("`{i}`")).collect::<Vec<_>>().join(", ")
        )
    };
    let input_arg =
        if inputs.is_empty() { String::new() } else { format!(" --input {model}_in.csv") };
    format!(
        "# {model} (ACTCCS {version})\n\n\
         One of the four {standard} Co-Simulation FMUs of the ACTCCS suite, the trolleybus \
         current-collection system of the PhD thesis *Active Control of Trolleybus Current \
         Collection System*. `documentation/index.html` inside the FMU describes the model, \
         every variable and its equations.\n\n\
         ## Inputs\n\n{input_text}\n\n\
         ## Reference\n\n\
         `{model}_ref.csv` holds {outputs} from {start} s to {stop} s at every {step} s \
         communication step, computed by the actccs master (`actccs simulate`) on this FMU alone \
         with its own start values:\n\n\
         ```\nactccs simulate {model}.fmu --start-time {start} --stop-time {stop} --step {step}{input_arg} \\\n    --outputs {list}\n```\n\n\
         The FMU integrates with fixed-step RK4 at its `solver_step` parameter (0.1 ms) inside \
         every {do_step}: `RelTol` in `{model}_ref.opt` is not used by it. The FMU passes FMPy's \
         validator and `actccs check` ({standard} conformance), and runs in {runners}.\n\n\
         ## Contact\n\nThe ACTCCS FMU suite's repository (README.md, docs/fmi.md).\n",
        outputs = outputs.iter().map(|o| format!("`{o}`")).collect::<Vec<_>>().join(", "),
        start = opt.start_time,
        stop = opt.stop_time,
        step = opt.step_size,
        list = outputs.join(","),
    )
}
