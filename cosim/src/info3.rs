//! `actccs info` of an FMI 3.0 FMU: the [`Info`] `fmpy info` prints, from the FMI 3.0 reader
//! ([`crate::import::fmi3::model_description`]). Variables are listed as declared (an array is
//! one variable, its start values as written), types by their FMI 3.0 names.

use std::path::Path;

use crate::import::fmi3::model_description::{Fmi3ModelDescription, UnknownKind};
use crate::info::{Info, VariableInfo};

/// The Info of an FMI 3.0 modelDescription.xml `text` (`shown` names it in errors).
pub fn describe(text: &str, shown: &Path, platforms: Vec<String>) -> Result<Info, String> {
    let md = Fmi3ModelDescription::parse(text, shown).map_err(|e| e.to_string())?;
    let kinds = crate::info::kinds(
        md.model_exchange.is_some(),
        md.co_simulation.is_some(),
        md.scheduled_execution.is_some(),
    );
    let count = |kind: UnknownKind| md.model_structure.iter().filter(|u| u.kind == kind).count();
    let default_experiment = md
        .default_experiment
        .as_ref()
        .map(|d| {
            [
                ("startTime", d.start_time),
                ("stopTime", d.stop_time),
                ("tolerance", d.tolerance),
                ("stepSize", d.step_size),
            ]
            .into_iter()
            .filter_map(|(k, v)| Some((k.to_string(), v?.to_string())))
            .collect()
        })
        .unwrap_or_default();
    let variables = md
        .variables
        .iter()
        .map(|v| {
            let declared = v.declared_type.as_deref().and_then(|t| md.type_definition(t));
            VariableInfo {
                name: v.name.clone(),
                causality: v.causality.name().to_string(),
                variability: v.variability.name().to_string(),
                var_type: v.var_type.name().to_string(),
                start: (!v.start.is_empty()).then(|| v.start.join(" ")),
                unit: v.unit.clone().or_else(|| declared.and_then(|d| d.unit.clone())),
                description: v.description.clone().unwrap_or_default(),
            }
        })
        .collect();
    Ok(Info {
        fmi_version: md.fmi_version.clone(),
        kinds,
        model_name: md.model_name.clone(),
        description: md.description.clone().unwrap_or_default(),
        generation_tool: md.generation_tool.clone().unwrap_or_default(),
        generation_date: md.generation_date_and_time.clone().unwrap_or_default(),
        platforms,
        continuous_states: count(UnknownKind::ContinuousStateDerivative),
        event_indicators: count(UnknownKind::EventIndicator).to_string(),
        default_experiment,
        variables,
    })
}
