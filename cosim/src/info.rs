//! `actccs info FILE.fmu`: what `fmpy info` prints about an FMU, read from the archive alone
//! (its binary is not loaded): FMI version, the kinds it implements, the platforms it has
//! binaries for, the default experiment, and the variables with causality, type, start and
//! unit. Text as FMPy lays it out, or JSON. FMI 3.0 descriptions: [`crate::info3`].

use std::path::Path;

use serde::Serialize;

use crate::check::xml::{self, Md, Variable};

/// What `info` reports.
#[derive(Debug, Clone, Serialize)]
pub struct Info {
    pub fmi_version: String,
    /// "Co-Simulation", "Model Exchange" (both when both are declared).
    pub kinds: Vec<String>,
    pub model_name: String,
    pub description: String,
    pub generation_tool: String,
    pub generation_date: String,
    /// The folders under binaries/ (linux64, win64, …).
    pub platforms: Vec<String>,
    pub continuous_states: usize,
    pub event_indicators: String,
    /// startTime, stopTime, tolerance, stepSize as declared (absent ones left out).
    pub default_experiment: Vec<(String, String)>,
    pub variables: Vec<VariableInfo>,
}

#[derive(Debug, Clone, Serialize)]
pub struct VariableInfo {
    pub name: String,
    pub causality: String,
    pub variability: String,
    /// Real, Integer, Boolean, String, Enumeration.
    #[serde(rename = "type")]
    pub var_type: String,
    pub start: Option<String>,
    pub unit: Option<String>,
    pub description: String,
}

/// Reads `fmu`'s modelDescription.xml and archive listing.
pub fn read(fmu: &Path) -> Result<Info, String> {
    let shown = fmu.display();
    let file = std::fs::File::open(fmu).map_err(|e| format!("{shown}: {e}"))?;
    let mut zip =
        zip::ZipArchive::new(file).map_err(|e| format!("{shown}: not a zip archive: {e}"))?;
    let mut platforms: Vec<String> = zip
        .file_names()
        .filter_map(|n| n.strip_prefix("binaries/")?.split_once('/').map(|(p, _)| p.to_string()))
        .filter(|p| !p.is_empty())
        .collect();
    platforms.sort();
    platforms.dedup();
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut zip
            .by_name("modelDescription.xml")
            .map_err(|_| format!("{shown}: no modelDescription.xml at the root: not an FMU"))?,
        &mut text,
    )
    .map_err(|e| format!("{shown}/modelDescription.xml: {e}"))?;
    if crate::fmi_version::declared(fmu).is_some_and(|v| v.starts_with("3.")) {
        return crate::info3::describe(&text, &fmu.join("modelDescription.xml"), platforms);
    }
    let md = xml::parse(&text).map_err(|e| format!("{shown}/modelDescription.xml: {e}"))?;
    Ok(describe(&md, platforms))
}

/// The interfaces an FMU declares, named and ordered as FMPy's `fmpy info` prints them (Model
/// Exchange, Co-Simulation, Scheduled Execution).
pub(crate) fn kinds(model_exchange: bool, co_simulation: bool, scheduled: bool) -> Vec<String> {
    [
        (model_exchange, "Model Exchange"),
        (co_simulation, "Co-Simulation"),
        (scheduled, "Scheduled Execution"),
    ]
    .into_iter()
    .filter(|(declared, _)| *declared)
    .map(|(_, name)| name.to_string())
    .collect()
}

fn describe(md: &Md, platforms: Vec<String>) -> Info {
    let root = |a: &str| md.root.get(a).unwrap_or("").to_string();
    let kinds = kinds(md.model_exchange.is_some(), md.co_simulation.is_some(), false);
    let default_experiment = ["startTime", "stopTime", "tolerance", "stepSize"]
        .iter()
        .filter_map(|a| {
            let v = md.default_experiment.as_ref()?.get(a)?;
            Some((a.to_string(), v.to_string()))
        })
        .collect();
    Info {
        fmi_version: root("fmiVersion"),
        kinds,
        model_name: root("modelName"),
        description: root("description"),
        generation_tool: root("generationTool"),
        generation_date: root("generationDateAndTime"),
        platforms,
        continuous_states: md.derivatives.len(),
        event_indicators: md.root.get("numberOfEventIndicators").unwrap_or("0").to_string(),
        default_experiment,
        variables: md.variables.iter().map(|v| variable(md, v)).collect(),
    }
}

fn variable(md: &Md, v: &Variable) -> VariableInfo {
    // A unit not on the variable comes from its declared type (FMI 2.0 §2.2.3).
    let declared = v.type_attr("declaredType").and_then(|t| {
        md.types.iter().find(|s| s.element.get("name") == Some(t)).and_then(|s| s.kind.first())
    });
    let unit = v
        .type_attr("unit")
        .or_else(|| declared.and_then(|(_, e)| e.get("unit")))
        .map(str::to_string);
    VariableInfo {
        name: v.name().to_string(),
        causality: v.causality().to_string(),
        variability: v.variability().to_string(),
        var_type: v.kind().to_string(),
        start: v.start().map(str::to_string),
        unit,
        description: v.element.get("description").unwrap_or("").to_string(),
    }
}

impl Info {
    /// The text `fmpy info` prints; `all` lists every variable, else (as FMPy) the inputs and
    /// outputs.
    pub fn text(&self, all: bool) -> String {
        use std::fmt::Write as _;
        let mut s = String::from("\nModel Info\n\n");
        let dash = |t: &str| if t.is_empty() { "-".to_string() } else { t.to_string() };
        for (k, v) in [
            ("FMI Version", self.fmi_version.clone()),
            ("FMI Type", self.kinds.join(", ")),
            ("Model Name", self.model_name.clone()),
            ("Description", dash(&self.description)),
            ("Platforms", dash(&self.platforms.join(", "))),
            ("Continuous States", self.continuous_states.to_string()),
            ("Event Indicators", self.event_indicators.clone()),
            ("Variables", self.variables.len().to_string()),
            ("Generation Tool", dash(&self.generation_tool)),
            ("Generation Date", dash(&self.generation_date)),
        ] {
            let _ = writeln!(s, "  {k:<18} {v}");
        }
        s.push_str("\nDefault Experiment\n\n");
        if self.default_experiment.is_empty() {
            s.push_str("  (none)\n");
        }
        for (k, v) in &self.default_experiment {
            let label = match k.as_str() {
                "startTime" => "Start Time",
                "stopTime" => "Stop Time",
                "tolerance" => "Tolerance",
                _ => "Step Size",
            };
            let _ = writeln!(s, "  {label:<18} {v}");
        }
        let shown: Vec<&VariableInfo> = self
            .variables
            .iter()
            .filter(|v| all || matches!(v.causality.as_str(), "input" | "output"))
            .collect();
        let _ = writeln!(s, "\nVariables ({})\n", if all { "all" } else { "input, output" });
        let _ = writeln!(
            s,
            "{:<24} {:<12} {:<11} {:>12} {:<8} Description",
            "Name", "Causality", "Type", "Start Value", "Unit"
        );
        for v in shown {
            let _ = writeln!(
                s,
                "{:<24} {:<12} {:<11} {:>12} {:<8} {}",
                v.name,
                v.causality,
                v.var_type,
                v.start.as_deref().unwrap_or(""),
                v.unit.as_deref().unwrap_or(""),
                v.description
            );
        }
        s
    }
}
