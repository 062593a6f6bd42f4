//! What of FMI 3.0 this importer runs, and the up-front refusal, naming the feature, of what it
//! does not: clocks (Clock variables and clocked variables) and Scheduled Execution. Model
//! Exchange is run when asked for (or when it is the only interface):
//! `crate::model_exchange` integrates it. Event mode in Co-Simulation is not refused: the
//! importer instantiates with eventModeUsed = false, which every FMU with hasEventMode must
//! accept (FMI 3.0 §4.1.1), and then the FMU handles its events internally.

use super::model_description::{Fmi3ModelDescription, Fmi3Type};
use crate::import::model_description::FmiType;

/// Why the importer cannot run `md` as `interface` (None: it can): the interface, then
/// [`feature_refusal`].
pub fn refusal(md: &Fmi3ModelDescription, interface: FmiType) -> Option<String> {
    if interface == FmiType::ModelExchange && md.model_exchange.is_none() {
        return Some(if md.co_simulation.is_some() {
            format!("{} declares no <ModelExchange>: it is a Co-Simulation FMU only", md.model_name)
        } else {
            "the FMU declares no interface (no <CoSimulation> or <ModelExchange> element)".into()
        });
    }
    if interface == FmiType::CoSimulation && md.co_simulation.is_none() {
        let offered: Vec<&str> = [
            md.model_exchange.as_ref().map(|_| "Model Exchange"),
            md.scheduled_execution.as_ref().map(|_| "Scheduled Execution"),
        ]
        .into_iter()
        .flatten()
        .collect();
        return Some(if offered.is_empty() {
            "the FMU declares no interface (no <CoSimulation> element)".to_string()
        } else {
            format!(
                "{} is not supported here: only FMI 3.0 Co-Simulation FMUs can be run (the FMU has no <CoSimulation> element)",
                offered.join(" and ")
            )
        });
    }
    feature_refusal(md)
}

/// Why the importer cannot run `md` whatever the interface: clocks.
pub fn feature_refusal(md: &Fmi3ModelDescription) -> Option<String> {
    if let Some(v) = md.variables.iter().find(|v| v.var_type == Fmi3Type::Clock) {
        return Some(format!("clocks are not supported: variable '{}' is a Clock", v.name));
    }
    if let Some(v) = md.variables.iter().find(|v| !v.clocks.is_empty()) {
        return Some(format!(
            "clocks are not supported: variable '{}' is clocked (clocks=\"{}\")",
            v.name,
            v.clocks.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
        ));
    }
    None
}
