//! The FMI 3.0 modelDescription.xml of an FMU, from the same table as FMI 2.0's
//! ([`crate::model_description`]): typed variable elements (Float64, Int32, Boolean, String),
//! the arrays of `Model::ARRAYS` with their `<Dimension>`, and a ModelStructure by value
//! reference. Units, log categories and the default experiment are FMI 2.0's elements; a Float64
//! with a unit names it through a TypeDefinitions entry (`declaredType`), as the Reference FMUs
//! do, which every FMI 3.0 importer reads (fmi-schema 0.8, rust-fmi's, has no `unit` attribute on
//! a variable). With a Model Exchange side (`Model::MODEL_EXCHANGE`) it also has
//! `<ModelExchange>`, the states' derivatives and the event indicators as Float64 variables.

use actccs_fmi2::fmi3::{layout, variables3, Variable3};
use actccs_fmi2::{validate_arrays, validate_table, Causality, Initial, Model, Start, Variable};

use crate::{
    categories_experiment, close, document, empty, finish, is_initial_unknown, open, real,
    root_attributes, unit_definitions, Xml,
};

/// The Float64Type a variable with a unit is declared with: its name, unit and display unit.
fn float_type(v: &Variable) -> Option<(String, &'static str, Option<&'static str>)> {
    let unit = v.unit.filter(|_| matches!(v.start, Start::Real(_)))?;
    let name = match v.display_unit {
        None => unit.to_string(),
        Some(d) => format!("{unit} [{d}]"),
    };
    Some((name, unit, v.display_unit))
}

/// TypeDefinitions: one Float64Type per unit (and display unit) the variables use, in the order
/// they first appear.
fn type_definitions(w: &mut Xml, heads: &[Variable]) -> std::io::Result<()> {
    let mut types: Vec<(String, &str, Option<&str>)> = Vec::new();
    for t in heads.iter().filter_map(float_type) {
        if !types.iter().any(|u| u.0 == t.0) {
            types.push(t);
        }
    }
    if types.is_empty() {
        return Ok(());
    }
    open(w, "TypeDefinitions", &[])?;
    for (name, unit, display) in types {
        let mut attrs = vec![("name", name), ("unit", unit.to_string())];
        if let Some(d) = display {
            attrs.push(("displayUnit", d.to_string()));
        }
        empty(w, "Float64Type", &attrs)?;
    }
    close(w, "TypeDefinitions")
}

/// The capability flags FMI 3.0's CoSimulation and ModelExchange elements share (FMI 3.0
/// §2.4.1's common attributes), with the interface's own flags after them.
fn interface3(
    info: &actccs_fmi2::ModelInfo,
    own: &[(&'static str, &'static str)],
) -> Vec<(&'static str, String)> {
    let common = [
        ("needsExecutionTool", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
        ("providesDirectionalDerivatives", "false"),
        ("providesAdjointDerivatives", "false"),
        ("providesPerElementDependencies", "false"),
    ];
    std::iter::once(("modelIdentifier", info.identifier.to_string()))
        .chain(common.iter().chain(own).map(|&(name, value)| (name, value.to_string())))
        .collect()
}

/// The attributes of FMI 3.0's CoSimulation element: the FMU's capability flags. The
/// documentation lists the same pairs.
pub(crate) fn co_simulation3(info: &actccs_fmi2::ModelInfo) -> Vec<(&'static str, String)> {
    interface3(
        info,
        &[
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ],
    )
}

/// The attributes of FMI 3.0's ModelExchange element (FMI 3.0 §3.3): fmi3CompletedIntegratorStep
/// never asks for a step event (`actccs_fmi2`'s `me::completed_step` says why), so the importer
/// need not call it.
pub(crate) fn model_exchange3(info: &actccs_fmi2::ModelInfo) -> Vec<(&'static str, String)> {
    interface3(
        info,
        &[("needsCompletedIntegratorStep", "false"), ("providesEvaluateDiscreteStates", "false")],
    )
}

/// The value references of the Model Exchange states and their derivatives, in the order of
/// the state vector (the rows of `me_structure`, 1-based, checked there). Each must be a scalar
/// of FMI 3.0: a row of an array variable has no value reference of its own.
fn states3(
    me: &actccs_fmi2::MeInfo,
    table: &[Variable],
    variables: &[Variable3],
) -> Result<Vec<(u32, u32)>, String> {
    let scalar = |index: usize| {
        let row = index - 1;
        variables
            .iter()
            .find(|v| v.value_reference as usize == row && !v.is_array)
            .map(|v| v.value_reference)
            .ok_or_else(|| {
                format!(
                    "Model Exchange state or derivative {:?} lies in an array variable, which \
                     FMI 3.0 Model Exchange export does not support",
                    table[row].name
                )
            })
    };
    crate::me_structure(me, table)?
        .into_iter()
        .map(|(x, dx)| Ok((scalar(x)?, scalar(dx)?)))
        .collect()
}

/// The event indicators as FMI 3.0 variables (Float64 locals after time, FMI 3.0 §3.3's
/// `<EventIndicator>` names them by value reference), as `actccs_fmi2::fmi3::layout` serves them.
fn event_indicator_variables<M: Model>(w: &mut Xml) -> std::io::Result<()> {
    for k in 0..layout::indicator_count::<M>() {
        let vr = M::VARIABLES.len() + 1 + k;
        let description = format!(
            "Event indicator {} of Model Exchange: its sign changes where the model switches",
            k + 1
        );
        empty(
            w,
            "Float64",
            &[
                ("name", layout::indicator_name(k)),
                ("valueReference", vr.to_string()),
                ("description", description),
                ("causality", "local".into()),
                ("variability", "continuous".into()),
                ("initial", "calculated".into()),
            ],
        )?;
    }
    Ok(())
}

/// The FMI 3.0 element name of a table type.
pub(crate) fn element_name(start: &Start) -> &'static str {
    match start {
        Start::Real(_) => "Float64",
        Start::Integer(_) => "Int32",
        Start::Boolean(_) => "Boolean",
        Start::String(_) => "String",
    }
}

/// A start value as FMI 3.0 writes it (an array's is the elements' list), `None` if the rows
/// have none. Strings are not here: theirs are `<Start>` elements.
fn start_attribute(var: &Variable3) -> Option<String> {
    let values: Option<Vec<String>> = var
        .rows
        .iter()
        .map(|row| match row.start {
            Start::Real(s) => s.map(real),
            Start::Integer(s) => s.map(|s| s.to_string()),
            Start::Boolean(s) => s.map(|s| s.to_string()),
            Start::String(_) => None,
        })
        .collect();
    values.map(|v| v.join(" "))
}

/// One variable; `derivative_of`: the value reference of the state it is the derivative of
/// (Model Exchange), its `derivative` attribute.
fn variable(w: &mut Xml, var: &Variable3, derivative_of: Option<u32>) -> std::io::Result<()> {
    let v = var.head();
    let mut attrs =
        vec![("name", var.name.to_string()), ("valueReference", var.value_reference.to_string())];
    if !var.description.is_empty() {
        attrs.push(("description", var.description.to_string()));
    }
    attrs.push(("causality", v.causality.name().to_string()));
    attrs.push(("variability", v.variability.name().to_string()));
    if let Some(i) = v.initial {
        attrs.push(("initial", i.name().to_string()));
    }
    match v.start {
        Start::Real(_) => {
            if let Some((name, _, _)) = float_type(v) {
                attrs.push(("declaredType", name));
            }
            if let Some(min) = v.min {
                attrs.push(("min", real(min)));
            }
            if let Some(max) = v.max {
                attrs.push(("max", real(max)));
            }
            if let Some(state) = derivative_of {
                attrs.push(("derivative", state.to_string()));
            }
        }
        Start::Integer(_) => {
            if let Some(min) = v.min {
                attrs.push(("min", (min as i64).to_string()));
            }
            if let Some(max) = v.max {
                attrs.push(("max", (max as i64).to_string()));
            }
        }
        Start::Boolean(_) | Start::String(_) => {}
    }
    if let Some(start) = start_attribute(var) {
        attrs.push(("start", start));
    }
    let name = element_name(&v.start);
    let string_starts: Vec<&str> = var
        .rows
        .iter()
        .filter_map(|row| match row.start {
            Start::String(s) => s,
            _ => None,
        })
        .collect();
    if !var.is_array && string_starts.is_empty() {
        return empty(w, name, &attrs);
    }
    open(w, name, &attrs)?;
    if var.is_array {
        empty(w, "Dimension", &[("start", var.rows.len().to_string())])?;
    }
    for s in string_starts {
        empty(w, "Start", &[("value", s.to_string())])?;
    }
    close(w, name)
}

/// The FMI 3.0 modelDescription.xml of `M`, after checking its table and its arrays.
pub fn model_description3<M: Model>() -> Result<String, String> {
    validate_table(M::VARIABLES).map_err(|e| format!("{}: {e}", M::INFO.identifier))?;
    validate_arrays(M::VARIABLES, M::ARRAYS).map_err(|e| format!("{}: {e}", M::INFO.identifier))?;
    write::<M>().map_err(|e| format!("{}: cannot write XML: {e}", M::INFO.identifier))
}

fn write<M: Model>() -> std::io::Result<String> {
    let info = M::INFO;
    let table = M::VARIABLES;
    let variables = variables3(table, M::ARRAYS);
    let states = match &M::MODEL_EXCHANGE {
        Some(me) => states3(me, table, &variables)
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?,
        None => Vec::new(),
    };
    let mut w = document()?;
    open(&mut w, "fmiModelDescription", &root_attributes::<M>("3.0", "instantiationToken"))?;
    if M::MODEL_EXCHANGE.is_some() {
        empty(&mut w, "ModelExchange", &model_exchange3(&info))?;
    }
    empty(&mut w, "CoSimulation", &co_simulation3(&info))?;
    // The units of the variables, time's "s" among them.
    let heads: Vec<Variable> = variables.iter().map(|v| *v.head()).collect();
    unit_definitions(&mut w, &heads)?;
    type_definitions(&mut w, &heads)?;
    categories_experiment(&mut w, &info)?;

    open(&mut w, "ModelVariables", &[])?;
    for var in &variables {
        let derivative_of =
            states.iter().find(|(_, dx)| *dx == var.value_reference).map(|(x, _)| *x);
        variable(&mut w, var, derivative_of)?;
    }
    event_indicator_variables::<M>(&mut w)?;
    close(&mut w, "ModelVariables")?;

    // ModelStructure: by value reference (FMI 3.0), an array once.
    let vr_of =
        |name: &str| variables.iter().find(|v| v.head().name == name).map(|v| v.value_reference);
    open(&mut w, "ModelStructure", &[])?;
    for var in variables.iter().filter(|v| v.head().causality == Causality::Output) {
        let mut deps: Vec<u32> = var.head().depends_on.iter().filter_map(|d| vr_of(d)).collect();
        // With Model Exchange an output's knowns include the continuous states (FMI 3.0
        // §2.4.8), and the tables do not say which it reads: all of them, as for FMI 2.0.
        deps.extend(states.iter().map(|(x, _)| *x));
        deps.sort_unstable();
        deps.dedup();
        let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
        empty(
            &mut w,
            "Output",
            &[
                ("valueReference", var.value_reference.to_string()),
                ("dependencies", deps.join(" ")),
            ],
        )?;
    }
    // Model Exchange: the state derivatives, in the order of the state vector; each may depend
    // on every state and input (no dependency list).
    for (_, dx) in &states {
        empty(&mut w, "ContinuousStateDerivative", &[("valueReference", dx.to_string())])?;
    }
    // Computed at initialization from every parameter and input: no dependency list ("depends
    // on all knowns"), as in FMI 2.0; with Model Exchange the states and derivatives computed
    // there too (initial approx or calculated, FMI 3.0 §2.4.8), by ascending value reference.
    let computed =
        |v: &Variable3| matches!(v.head().initial, Some(Initial::Approx | Initial::Calculated));
    let is_state =
        |v: &Variable3| states.iter().any(|(x, dx)| [*x, *dx].contains(&v.value_reference));
    for var in
        variables.iter().filter(|v| is_initial_unknown(v.head()) || (is_state(v) && computed(v)))
    {
        empty(&mut w, "InitialUnknown", &[("valueReference", var.value_reference.to_string())])?;
    }
    // Model Exchange: the event indicators, in the order of fmi3GetEventIndicators.
    for k in 0..layout::indicator_count::<M>() {
        let vr = table.len() + 1 + k;
        empty(&mut w, "EventIndicator", &[("valueReference", vr.to_string())])?;
    }
    close(&mut w, "ModelStructure")?;
    finish(w)
}

#[cfg(test)]
mod states3_tests {
    use super::states3;
    use actccs_fmi2::fmi3::variables3;
    use actccs_fmi2::{Array, MeInfo, Variable};

    const TABLE: &[Variable] = &[
        Variable::parameter("k", 1.0),
        Variable::output("x1"),
        Variable::output("x2"),
        Variable::output("v"),
        Variable::local("a"),
    ];
    const ARRAYS: &[Array] = &[Array { name: "x", first: "x1", len: 2, description: "" }];

    fn info(states: &'static [(&'static str, &'static str)]) -> MeInfo {
        MeInfo { states, event_indicators: 1, nominals: &[1.0, 1.0] }
    }

    #[test]
    fn the_pairs_are_value_references_in_state_order() {
        let variables = variables3(TABLE, &[]);
        let me = info(&[("x2", "v"), ("v", "a")]);
        assert_eq!(states3(&me, TABLE, &variables), Ok(vec![(2, 3), (3, 4)]));
    }

    #[test]
    fn a_state_inside_an_array_is_refused_by_name() {
        let variables = variables3(TABLE, ARRAYS);
        let me = info(&[("x2", "v"), ("v", "a")]);
        let e = states3(&me, TABLE, &variables).unwrap_err();
        assert!(e.contains("\"x2\" lies in an array variable"), "{e}");
        // The first row of an array is the array, not a scalar state either.
        let me = info(&[("x1", "v"), ("v", "a")]);
        assert!(states3(&me, TABLE, &variables).unwrap_err().contains("\"x1\""));
    }
}
