//! Which part of the FMI 3.0 standard (3.0.1) each check is about, as
//! [`crate::check::sections`] is for FMI 2.0: the check ids are the same where the question
//! is, and the section is the FMI 3.0 one.

/// The section of FMI 3.0 that check `id` tests; "" for an id the table does not know.
pub fn section(id: &str) -> &'static str {
    // A child's crash outside any planned check is `<group>.process` (`illegal:<state>.process`).
    let group = id.split(['.', ':']).next().unwrap_or("");
    match id {
        "archive.zip" | "archive.paths" => {
            "FMI 3.0 §2.5 FMU Distribution: one zip file with extension '.fmu', \
             modelDescription.xml at its root"
        }
        "md.xml" => "FMI 3.0 §2.4 FMI Description Schema",
        "md.attributes" => {
            "FMI 3.0 §2.4.1 Definition of an FMU (fmiModelDescription: fmiVersion, modelName, \
             instantiationToken); §4.4 Description Schema (CoSimulation)"
        }
        "md.unique-names" | "md.variable-names" => {
            "FMI 3.0 §2.4.7 Definition of Model Variables; §2.4.9 Variable Naming Conventions"
        }
        "md.value-references" => {
            "FMI 3.0 §2.4.7 Definition of Model Variables: valueReference, \"unique\" for every \
             variable (aliases are <Alias> elements)"
        }
        "md.types" | "md.variability-type" | "md.start" | "md.min-max" | "md.independent" => {
            "FMI 3.0 §2.4.7 Definition of Model Variables (ModelVariables)"
        }
        "md.causality-variability" => {
            "FMI 3.0 §2.4.7.4 Definition of Model Variables: the table of combinations of \
             variability, causality and initial"
        }
        "md.dimensions" => "FMI 3.0 §2.4.7 Definition of Model Variables: arrays (<Dimension>)",
        "md.units" => "FMI 3.0 §2.4.2 Definition of Units (UnitDefinitions)",
        "md.default-experiment" => "FMI 3.0 §2.4.5 Definition of a Default Experiment",
        "md.outputs" | "md.derivatives" | "md.initial-unknowns" => {
            "FMI 3.0 §2.4.8 Definition of the Model Structure (ModelStructure: Output, \
             ContinuousStateDerivative, InitialUnknown)"
        }
        "md.dependencies" => {
            "FMI 3.0 §2.4.8 Definition of the Model Structure: dependencies are value \
             references of knowns (inputs, continuous states, the independent variable)"
        }
        "binary.present" => {
            "FMI 3.0 §2.5 FMU Distribution (binaries/<arch>-<sys>/<modelIdentifier>.so)"
        }
        "binary.symbols" => {
            "FMI 3.0 §2.2 FMI Application Programming Interface; §4.2 Co-Simulation"
        }
        "binary.version" => {
            "FMI 3.0 §2.2.4 Inquire Version Number of Header Files (fmi3GetVersion)"
        }
        "lifecycle.instantiate" => {
            "FMI 3.0 §2.2.5 Creation, Destruction and Logging of FMU Instances \
             (fmi3InstantiateCoSimulation with the instantiationToken)"
        }
        "lifecycle.run" => "FMI 3.0 §4.2 State Machine for Co-Simulation",
        "lifecycle.reset-repeat" => {
            "FMI 3.0 §2.2.6 fmi3Reset: \"resets the FMU ... to the same state as after \
             fmi3InstantiateXXX\""
        }
        "lifecycle.two-instances" => {
            "FMI 3.0 §2.2.5 fmi3InstantiateCoSimulation (several instances unless \
             canBeInstantiatedOnlyOncePerProcess)"
        }
        "lifecycle.free" => "FMI 3.0 §2.2.5 fmi3FreeInstance",
        _ => match group {
            "illegal" => {
                "FMI 3.0 §4.2 State Machine for Co-Simulation; §2.2.3: \"When detecting illegal \
                 arguments or a function call not allowed in the current state according to the \
                 respective state machine, the FMU must return fmi3Error\"; §2.3.1 \
                 (fmi3InstantiateCoSimulation, which the checker calls with eventModeUsed = \
                 fmi3False): \"If eventModeUsed == fmi3True the importer can handle events, \
                 otherwise fmi3EnterEventMode must not be called\"; fmi3EnterConfigurationMode: \
                 \"If the importer needs to change structural parameters, it must move the FMU \
                 into Configuration Mode\" (from Instantiated: only for an FMU with structural \
                 parameters), and from Step Mode it \"must not be called if the FMU contains no \
                 tunable structural parameters\""
            }
            "lifecycle" => "FMI 3.0 §4.2 State Machine for Co-Simulation",
            "fmustate" => "FMI 3.0 §2.2 Getting and Setting the Complete FMU State",
            _ => "",
        },
    }
}

#[cfg(test)]
mod tests {
    use super::section;
    use crate::check::groups;

    #[test]
    fn every_planned_dynamic_check_and_rule_names_its_fmi3_section() {
        for g in groups::all() {
            for id in groups::planned(&g) {
                assert!(section(&id).starts_with("FMI 3.0 §"), "{id}");
            }
        }
        let md = crate::check::xml::parse(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{1}">
  <CoSimulation modelIdentifier="m"/><ModelVariables/><ModelStructure/></fmiModelDescription>"#,
        )
        .unwrap();
        for f in super::super::rules::check(&md) {
            assert!(section(&f.id).starts_with("FMI 3.0 §"), "{}", f.id);
        }
    }
}
