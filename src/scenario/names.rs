//! The names a scenario gives its instances' FMUs and parameters, checked against what exists
//! when the scenario is read, so that a typo is answered with where it is (file:line:column,
//! by the same [`super::line_column`] as the scenario's other errors) and what was meant: an
//! FMU name that is none of ours lists ours; a parameter no variable of the FMU has names the
//! closest variable. An FMU that cannot be read is left to the system's build to report.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use super::{line_column, Loaded, ScenarioError};
use crate::suggest::did_you_mean;

/// The model identifiers of the FMUs we ship (built into target/fmu/ by `cargo build`).
pub const OUR_FMUS: [&str; 4] = ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"];

/// Where each instance's `fmu` value and parameter names are in the scenario's text.
#[derive(Deserialize)]
struct Positions {
    #[serde(default)]
    instances: BTreeMap<String, InstancePositions>,
}

#[derive(Deserialize)]
struct InstancePositions {
    fmu: Option<Spanned<String>>,
    #[serde(default)]
    parameters: BTreeMap<Spanned<String>, toml::Value>,
}

/// Whether a scenario's `fmu` names one of ours by identifier rather than a file.
pub fn is_identifier(fmu: &str) -> bool {
    !(fmu.ends_with(".fmu") || fmu.contains('/'))
}

/// Refuses an unknown FMU identifier or parameter name in `loaded` (read from `text`; values
/// that come from `--set` have no position).
pub fn check(loaded: &Loaded, text: &str) -> Result<(), ScenarioError> {
    let positions: Positions =
        toml::from_str(text).unwrap_or(Positions { instances: BTreeMap::new() });
    let at = |span: Option<std::ops::Range<usize>>, message: String| {
        let (line, column) = span.map(|s| line_column(text, s.start)).unzip();
        ScenarioError { file: loaded.file.clone(), line, column, message }
    };
    for (name, spec) in &loaded.scenario.instances {
        let here = positions.instances.get(name);
        let path = loaded.fmu_file(&spec.fmu);
        if is_identifier(&spec.fmu) && !OUR_FMUS.contains(&spec.fmu.as_str()) && !path.exists() {
            let span = here.and_then(|h| h.fmu.as_ref()).map(Spanned::span);
            return Err(at(
                span,
                format!(
                    "instance '{name}': no FMU {} (fmu = \"{}\" is none of ours: {}; a file \
                     of your own is a path ending in .fmu){}",
                    path.display(),
                    spec.fmu,
                    OUR_FMUS.join(", "),
                    did_you_mean(&spec.fmu, OUR_FMUS),
                ),
            ));
        }
        let Ok(md) = crate::import::read_description(&path) else { continue };
        for parameter in spec.parameters.keys() {
            if md.variable(parameter).is_some() {
                continue;
            }
            let span = here.and_then(|h| {
                h.parameters.keys().find(|k| k.get_ref() == parameter).map(Spanned::span)
            });
            let names = md.variables.iter().map(|v| v.name.as_str());
            return Err(at(
                span,
                format!(
                    "instance '{name}' ({}) has no variable '{parameter}'{}",
                    md.co_simulation.model_identifier,
                    did_you_mean(parameter, names)
                ),
            ));
        }
    }
    Ok(())
}
