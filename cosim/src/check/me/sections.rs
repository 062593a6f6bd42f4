//! Which part of FMI 2.0 each Model Exchange check is about (as [`crate::check::sections`]
//! does for Co-Simulation): the report's "me." findings quote these.

/// The section of FMI 2.0 (2.0.4) that Model Exchange check `id` ("me.…") tests; the common
/// checks (instantiation, reset, FMU states) are cited as for Co-Simulation.
pub fn section(id: &str) -> &'static str {
    let id = id.strip_prefix("me.").unwrap_or(id);
    let group = id.split(['.', ':']).next().unwrap_or("");
    match id {
        "md.interface" => {
            "FMI 2.0 §3.3 Description Schema (the ModelExchange element: modelIdentifier, \
             \"Short class name according to C syntax\", and its capability flags)"
        }
        "md.event-indicators" => {
            "FMI 2.0 §2.2.1 Definition of an FMU: numberOfEventIndicators, \"The (fixed) number \
             of event indicators for an FMU based on FMI for Model Exchange\""
        }
        "md.states" => {
            "FMI 2.0 §3.1 Mathematical Description (x: the continuous-time states, Reals); \
             §2.2.8 ModelStructure/Derivatives and §2.2.7 the derivative attribute"
        }
        "binary.symbols" => {
            "FMI 2.0 §2.1 Application Programming Interface; §3.2 the Model Exchange functions"
        }
        "lifecycle.run" => "FMI 2.0 §3.2.3 State Machine of Calling Sequence (Model Exchange)",
        "events.initial" => {
            "FMI 2.0 §3.2.2 fmi2NewDiscreteStates: \"If return argument \
             fmi2EventInfo->newDiscreteStatesNeeded = fmi2True, the FMU should stay in Event \
             Mode ... and to call fmi2NewDiscreteStates again\"; §3.2.3, after \
             fmi2ExitInitializationMode"
        }
        "events.integration" => {
            "FMI 2.0 §3.2.2 fmi2CompletedIntegratorStep: \"This function must be called by the \
             environment after every completed step of the integrator provided the capability \
             flag completedIntegratorStepNotNeeded = false\"; fmi2GetEventIndicators, \
             fmi2EnterEventMode; §3.2.3"
        }
        _ => match group {
            "illegal" => {
                "FMI 2.0 §3.2.3 State Machine of Calling Sequence (Model Exchange: the table of \
                 functions allowed in each state)"
            }
            "lifecycle" if id.ends_with(".process") => {
                "FMI 2.0 §3.2.3 State Machine of Calling Sequence (Model Exchange)"
            }
            "events" => "FMI 2.0 §3.2.2 Evaluation of Model Equations; §3.2.3",
            _ => crate::check::sections::section(id),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::section;

    #[test]
    fn every_planned_model_exchange_check_names_its_section() {
        for g in super::super::groups() {
            for id in crate::check::groups::planned(&g) {
                assert!(id.starts_with("me."), "{id}");
                assert!(section(&id).starts_with("FMI 2.0 §"), "{id}");
            }
        }
        for id in ["me.md.interface", "me.md.event-indicators", "me.md.states"] {
            assert!(section(id).starts_with("FMI 2.0 §"), "{id}");
        }
        assert!(section("me.illegal.EventMode").contains("§3.2.3"));
        assert!(section("me.lifecycle.free").contains("§2.1.5"));
    }
}
