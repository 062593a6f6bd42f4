//! The modelDescription.xml rules of Model Exchange (FMI 2.0 §3.3 the ModelExchange element,
//! §3.1 the continuous states, §2.2.8 Derivatives): what an importer that integrates the FMU
//! itself relies on beyond the common rules of [`crate::check::rules`] (which already check
//! that every Derivatives entry names a variable with a valid `derivative` attribute, and the
//! InitialUnknowns of states and derivatives).

use std::collections::HashMap;

use crate::check::rules::{is_c_identifier, var_label, verdict};
use crate::check::xml::{Md, Variable};
use crate::check::Finding;

/// The ModelExchange element's boolean attributes (FMI 2.0 §3.3).
const FLAGS: [&str; 7] = [
    "needsExecutionTool",
    "completedIntegratorStepNotNeeded",
    "canBeInstantiatedOnlyOncePerProcess",
    "canNotUseMemoryManagementFunctions",
    "canGetAndSetFMUstate",
    "canSerializeFMUstate",
    "providesDirectionalDerivative",
];

/// The findings (ids without the "me." prefix the report gives them); none for an FMU
/// without a ModelExchange element.
pub fn check(md: &Md) -> Vec<Finding> {
    let Some(me) = &md.model_exchange else { return Vec::new() };
    let mut out = Vec::new();

    let mut p = Vec::new();
    match me.get("modelIdentifier") {
        Some(id) if is_c_identifier(id) => {}
        other => {
            p.push(format!("ModelExchange modelIdentifier = {other:?}: must be a C identifier"))
        }
    }
    for name in FLAGS {
        if let Some(value) = me.get(name) {
            if !matches!(value.trim(), "true" | "false" | "1" | "0") {
                p.push(format!("ModelExchange {name} = \"{value}\" is not a boolean"));
            }
        }
    }
    for name in me.attrs.keys() {
        if name != "modelIdentifier" && !FLAGS.contains(&name.as_str()) {
            p.push(format!("ModelExchange has no attribute \"{name}\" in FMI 2.0"));
        }
    }
    out.push(verdict(
        "md.interface",
        p,
        format!(
            "ModelExchange modelIdentifier \"{}\", capability flags are booleans",
            me.get("modelIdentifier").unwrap_or("")
        ),
    ));

    let mut p = Vec::new();
    let nz = match md.root.get("numberOfEventIndicators") {
        None => "none declared (0)".to_string(),
        Some(n) => match n.trim().parse::<u32>() {
            Ok(n) => n.to_string(),
            Err(_) => {
                p.push(format!("numberOfEventIndicators = \"{n}\" is not an unsigned integer"));
                String::new()
            }
        },
    };
    out.push(verdict("md.event-indicators", p, format!("numberOfEventIndicators {nz}")));

    out.push(states(md));
    out
}

/// md.states: each Derivatives entry is a continuous Real computed by the FMU, and its
/// `derivative` names a distinct continuous Real state that is not a parameter, input or the
/// independent variable (FMI 2.0 §3.1: x are the continuous-time states; §2.2.7 derivative).
fn states(md: &Md) -> Finding {
    let vars = &md.variables;
    let by_index = |s: &str| {
        s.trim().parse::<usize>().ok().filter(|i| (1..=vars.len()).contains(i)).map(|i| i - 1)
    };
    let mut p = Vec::new();
    let mut state_of: HashMap<usize, usize> = HashMap::new();
    let continuous_real = |v: &Variable, role: &str, p: &mut Vec<String>| {
        if v.kind() != "Real" {
            p.push(format!("{} is a {} {role}: must be a Real", var_label(v), v.kind()));
        }
        if v.variability() != "continuous" {
            p.push(format!(
                "{} is a {role} with variability=\"{}\": must be continuous",
                var_label(v),
                v.variability()
            ));
        }
        if matches!(v.causality(), "parameter" | "calculatedParameter" | "input" | "independent") {
            p.push(format!(
                "{} is a {role} with causality=\"{}\": a {role} is local or output",
                var_label(v),
                v.causality()
            ));
        }
    };
    for e in &md.derivatives {
        // An entry without a valid reference or derivative attribute is md.derivatives' finding.
        let Some(d) = e.get("index").and_then(by_index) else { continue };
        let Some(s) = vars[d].type_attr("derivative").and_then(by_index) else { continue };
        continuous_real(&vars[d], "state derivative", &mut p);
        continuous_real(&vars[s], "continuous state", &mut p);
        if s == d {
            p.push(format!("{} is declared the derivative of itself", var_label(&vars[d])));
        }
        if let Some(other) = state_of.insert(s, d) {
            p.push(format!(
                "{} is the state of two Derivatives entries, {} and {}",
                var_label(&vars[s]),
                vars[other].name(),
                vars[d].name()
            ));
        }
    }
    verdict(
        "md.states",
        p,
        format!(
            "{} continuous states, each a continuous Real with one derivative in Derivatives",
            state_of.len()
        ),
    )
}
