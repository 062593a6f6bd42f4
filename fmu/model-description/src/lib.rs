//! Writes an FMU's modelDescription.xml from its variable table (`actccs_fmi2::Model`), so the
//! XML and the binary cannot disagree: both read the same table, and the GUID is a hash of it.
//!
//! Each FMU crate has a tiny binary (`<name>-model-description`) that calls [`main_for`]; the
//! workspace build script runs it and puts the output into the `.fmu`: the XML, and with
//! `--documentation` the FMU's documentation/index.html ([`documentation`]), with `--icon` its
//! model.png ([`icon`]), all from the same table.

mod documentation;
mod fmi3;
mod icon;

pub use documentation::{documentation, documentation3, About};
pub use fmi3::model_description3;
pub use icon::icon;

use std::io::Write;

use actccs_fmi2::{
    guid_of, validate_table, Causality, Initial, LogCategory, Model, Start, Variable, UNITS,
};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

/// Shortest text that reads back as the same f64 (Rust's Display is round-trip exact).
pub(crate) fn real(x: f64) -> String {
    format!("{x:?}").replace("inf", "INF")
}

pub(crate) type Xml = Writer<Vec<u8>>;

pub(crate) fn empty(w: &mut Xml, name: &str, attrs: &[(&str, String)]) -> std::io::Result<()> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Empty(e))
}

pub(crate) fn open(w: &mut Xml, name: &str, attrs: &[(&str, String)]) -> std::io::Result<()> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Start(e))
}

pub(crate) fn close(w: &mut Xml, name: &str) -> std::io::Result<()> {
    w.write_event(Event::End(BytesEnd::new(name)))
}

/// `derivative_of`: the 1-based index of the state this variable is the derivative of (Model
/// Exchange), written as the Real's `derivative` attribute.
fn variable(
    w: &mut Xml,
    vr: usize,
    v: &Variable,
    derivative_of: Option<usize>,
) -> std::io::Result<()> {
    let mut attrs = vec![("name", v.name.to_string()), ("valueReference", vr.to_string())];
    if !v.description.is_empty() {
        attrs.push(("description", v.description.to_string()));
    }
    attrs.push(("causality", v.causality.name().to_string()));
    attrs.push(("variability", v.variability.name().to_string()));
    if let Some(i) = v.initial {
        attrs.push(("initial", i.name().to_string()));
    }
    open(w, "ScalarVariable", &attrs)?;
    let mut type_attrs = Vec::new();
    let type_name = match v.start {
        Start::Real(start) => {
            if let Some(unit) = v.unit {
                type_attrs.push(("unit", unit.to_string()));
            }
            if let Some(d) = v.display_unit {
                type_attrs.push(("displayUnit", d.to_string()));
            }
            if let Some(min) = v.min {
                type_attrs.push(("min", real(min)));
            }
            if let Some(max) = v.max {
                type_attrs.push(("max", real(max)));
            }
            if let Some(s) = start {
                type_attrs.push(("start", real(s)));
            }
            if let Some(state) = derivative_of {
                type_attrs.push(("derivative", state.to_string()));
            }
            "Real"
        }
        Start::Integer(start) => {
            if let Some(min) = v.min {
                type_attrs.push(("min", (min as i64).to_string()));
            }
            if let Some(max) = v.max {
                type_attrs.push(("max", (max as i64).to_string()));
            }
            if let Some(s) = start {
                type_attrs.push(("start", s.to_string()));
            }
            "Integer"
        }
        Start::Boolean(start) => {
            if let Some(s) = start {
                type_attrs.push(("start", s.to_string()));
            }
            "Boolean"
        }
        Start::String(start) => {
            if let Some(s) = start {
                type_attrs.push(("start", s.to_string()));
            }
            "String"
        }
    };
    empty(w, type_name, &type_attrs)?;
    close(w, "ScalarVariable")
}

/// The project's copyright, shown by tools from the modelDescription's `copyright` attribute.
pub const COPYRIGHT: &str = "Copyright (c) 2026 the ACTCCS FMU suite authors";

/// The project's license (the workspace's `license` field), the `license` attribute.
pub const LICENSE: &str = env!("CARGO_PKG_LICENSE");

/// The attributes of the CoSimulation element: the FMU's capability flags. The documentation
/// lists the same pairs.
pub(crate) fn co_simulation(info: &actccs_fmi2::ModelInfo) -> Vec<(&'static str, String)> {
    vec![
        ("modelIdentifier", info.identifier.into()),
        ("needsExecutionTool", "false".into()),
        ("canHandleVariableCommunicationStepSize", "true".into()),
        ("canInterpolateInputs", "false".into()),
        ("maxOutputDerivativeOrder", "0".into()),
        ("canRunAsynchronuously", "false".into()),
        ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
        ("canNotUseMemoryManagementFunctions", "true".into()),
        ("canGetAndSetFMUstate", "true".into()),
        ("canSerializeFMUstate", "true".into()),
        ("providesDirectionalDerivative", "false".into()),
    ]
}

/// The attributes of the ModelExchange element (FMI 2.0 §3.3). fmi2CompletedIntegratorStep
/// does nothing (no step events), so the importer need not call it.
pub(crate) fn model_exchange(info: &actccs_fmi2::ModelInfo) -> Vec<(&'static str, String)> {
    vec![
        ("modelIdentifier", info.identifier.into()),
        ("needsExecutionTool", "false".into()),
        ("completedIntegratorStepNotNeeded", "true".into()),
        ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
        ("canNotUseMemoryManagementFunctions", "true".into()),
        ("canGetAndSetFMUstate", "true".into()),
        ("canSerializeFMUstate", "true".into()),
        ("providesDirectionalDerivative", "false".into()),
    ]
}

/// The 1-based ModelVariables indices of `me`'s (state, derivative) pairs, or the name that
/// is missing or no continuous Real.
pub(crate) fn me_structure(
    me: &actccs_fmi2::MeInfo,
    table: &[Variable],
) -> Result<Vec<(usize, usize)>, String> {
    let index = |name: &str| {
        table
            .iter()
            .position(|v| {
                v.name == name
                    && v.var_type() == actccs_fmi2::VarType::Real
                    && v.variability == actccs_fmi2::Variability::Continuous
            })
            .map(|i| i + 1)
            .ok_or_else(|| {
                format!(
                    "Model Exchange state or derivative {name:?} is no continuous Real variable"
                )
            })
    };
    if me.nominals.len() != me.states.len() {
        return Err(format!(
            "{} nominals for {} Model Exchange states",
            me.nominals.len(),
            me.states.len()
        ));
    }
    let pairs: Vec<(usize, usize)> = me
        .states
        .iter()
        .map(|(x, dx)| Ok((index(x)?, index(dx)?)))
        .collect::<Result<_, String>>()?;
    // <Derivatives> lists its Unknowns by ascending index (as every ModelStructure list), and
    // its order is the state vector's: so the states must be declared in that order.
    if let Some(w) = pairs.windows(2).find(|w| w[0].1 >= w[1].1) {
        return Err(format!(
            "Model Exchange states must be in the table order of their derivatives: {:?} comes after {:?}",
            table[w[1].1 - 1].name,
            table[w[0].1 - 1].name
        ));
    }
    Ok(pairs)
}

/// The elements between CoSimulation and ModelVariables, which FMI 2.0 and FMI 3.0 spell
/// alike: UnitDefinitions (only the units the FMU uses, in the order of UNITS), LogCategories
/// and DefaultExperiment; FMI 3.0 puts its TypeDefinitions between the first two.
pub(crate) fn units_categories_experiment(
    w: &mut Xml,
    info: &actccs_fmi2::ModelInfo,
    table: &[Variable],
) -> std::io::Result<()> {
    unit_definitions(w, table)?;
    categories_experiment(w, info)
}

/// UnitDefinitions: only the units the variables use, in the order of UNITS.
pub(crate) fn unit_definitions(w: &mut Xml, table: &[Variable]) -> std::io::Result<()> {
    let used: Vec<_> =
        UNITS.iter().filter(|u| table.iter().any(|v| v.unit == Some(u.name))).collect();
    if !used.is_empty() {
        open(w, "UnitDefinitions", &[])?;
        for unit in used {
            open(w, "Unit", &[("name", unit.name.into())])?;
            let exponents = [("kg", unit.kg), ("m", unit.m), ("s", unit.s), ("rad", unit.rad)];
            let base: Vec<_> = exponents
                .iter()
                .filter(|(_, e)| *e != 0)
                .map(|(k, e)| (*k, e.to_string()))
                .collect();
            empty(w, "BaseUnit", &base)?;
            for (name, factor) in unit.display {
                empty(w, "DisplayUnit", &[("name", name.to_string()), ("factor", real(*factor))])?;
            }
            close(w, "Unit")?;
        }
        close(w, "UnitDefinitions")?;
    }
    Ok(())
}

/// LogCategories and DefaultExperiment.
pub(crate) fn categories_experiment(
    w: &mut Xml,
    info: &actccs_fmi2::ModelInfo,
) -> std::io::Result<()> {
    open(w, "LogCategories", &[])?;
    for c in LogCategory::ALL {
        empty(
            w,
            "Category",
            &[("name", c.name().into()), ("description", c.description().into())],
        )?;
    }
    close(w, "LogCategories")?;

    empty(
        w,
        "DefaultExperiment",
        &[
            ("startTime", real(info.start_time)),
            ("stopTime", real(info.stop_time)),
            ("stepSize", real(info.step_size)),
        ],
    )
}

/// Whether a variable is an initial unknown of the ModelStructure: an output computed at
/// initialization or a calculated parameter (FMI 2.0 §3.2.2 and FMI 3.0 §2.4.8 alike).
pub(crate) fn is_initial_unknown(v: &Variable) -> bool {
    (v.causality == Causality::Output
        && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
        || v.causality == Causality::CalculatedParameter
}

/// The modelDescription.xml of `M`, after checking its table.
pub fn model_description<M: Model>() -> Result<String, String> {
    validate_table(M::VARIABLES).map_err(|e| format!("{}: {e}", M::INFO.identifier))?;
    write::<M>().map_err(|e| format!("{}: cannot write XML: {e}", M::INFO.identifier))
}

fn write<M: Model>() -> std::io::Result<String> {
    let info = M::INFO;
    let table = M::VARIABLES;
    let me = M::MODEL_EXCHANGE;
    let structure = match &me {
        Some(me) => me_structure(me, table)
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?,
        None => Vec::new(),
    };
    let mut w = document()?;
    let mut root = root_attributes::<M>("2.0", "guid");
    let indicators = me.map_or(0, |me| me.event_indicators);
    root.push(("numberOfEventIndicators", indicators.to_string()));
    open(&mut w, "fmiModelDescription", &root)?;
    if me.is_some() {
        empty(&mut w, "ModelExchange", &model_exchange(&info))?;
    }
    empty(&mut w, "CoSimulation", &co_simulation(&info))?;
    units_categories_experiment(&mut w, &info, table)?;

    open(&mut w, "ModelVariables", &[])?;
    for (vr, v) in table.iter().enumerate() {
        let derivative_of = structure.iter().find(|(_, dx)| *dx == vr + 1).map(|(x, _)| *x);
        variable(&mut w, vr, v, derivative_of)?;
    }
    close(&mut w, "ModelVariables")?;

    // ModelStructure: indices are 1-based positions in ModelVariables.
    let index_of = |name: &str| table.iter().position(|v| v.name == name).map(|i| i + 1);
    open(&mut w, "ModelStructure", &[])?;
    let outputs: Vec<_> =
        table.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    if !outputs.is_empty() {
        open(&mut w, "Outputs", &[])?;
        // With Model Exchange the knowns of an output are the inputs and the continuous states
        // (FMI 2.0 §2.2.8); the tables do not say which states an output reads, so every state
        // is listed, which is conservative (an empty list would claim it reads none).
        let states = structure.iter().map(|(x, _)| *x);
        for (i, v) in &outputs {
            let mut deps: Vec<usize> = v.depends_on.iter().filter_map(|d| index_of(d)).collect();
            deps.extend(states.clone());
            deps.sort_unstable();
            deps.dedup();
            let deps: Vec<String> = deps.iter().map(usize::to_string).collect();
            empty(
                &mut w,
                "Unknown",
                &[("index", (i + 1).to_string()), ("dependencies", deps.join(" "))],
            )?;
        }
        close(&mut w, "Outputs")?;
    }
    // Model Exchange: the state derivatives, in the order of the state vector; each may
    // depend on every state and input (no dependency list).
    if !structure.is_empty() {
        open(&mut w, "Derivatives", &[])?;
        for (_, dx) in &structure {
            empty(&mut w, "Unknown", &[("index", dx.to_string())])?;
        }
        close(&mut w, "Derivatives")?;
    }
    // Outputs and calculated parameters computed at initialization, and with Model Exchange
    // the states and derivatives too (FMI 2.0 §3.3.1); they may depend on every parameter and
    // input, so no dependency list is given (FMI 2.0: "depends on all knowns").
    let mut initial_unknowns: Vec<usize> = table
        .iter()
        .enumerate()
        .filter(|(_, v)| is_initial_unknown(v))
        .map(|(i, _)| i + 1)
        .chain(structure.iter().flat_map(|(x, dx)| [*x, *dx]))
        .collect();
    initial_unknowns.sort_unstable();
    initial_unknowns.dedup();
    if !initial_unknowns.is_empty() {
        open(&mut w, "InitialUnknowns", &[])?;
        for i in initial_unknowns {
            empty(&mut w, "Unknown", &[("index", i.to_string())])?;
        }
        close(&mut w, "InitialUnknowns")?;
    }
    close(&mut w, "ModelStructure")?;
    finish(w)
}

/// A modelDescription.xml writer, after the XML declaration.
pub(crate) fn document() -> std::io::Result<Xml> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    Ok(w)
}

/// The attributes of fmiModelDescription both standards have, in their order: `token` names
/// the GUID's attribute ("guid", FMI 3.0's "instantiationToken").
pub(crate) fn root_attributes<M: Model>(
    fmi_version: &str,
    token: &'static str,
) -> Vec<(&'static str, String)> {
    let info = M::INFO;
    vec![
        ("fmiVersion", fmi_version.into()),
        ("modelName", info.identifier.into()),
        (token, guid_of::<M>()),
        ("description", info.description.into()),
        ("author", "ACTCCS FMU suite".into()),
        ("version", info.version.into()),
        ("copyright", COPYRIGHT.into()),
        ("license", LICENSE.into()),
        ("generationTool", format!("actccs-model-description {}", env!("CARGO_PKG_VERSION"))),
        ("variableNamingConvention", "flat".into()),
    ]
}

/// Closes fmiModelDescription and returns the document, ending in a newline.
pub(crate) fn finish(mut w: Xml) -> std::io::Result<String> {
    close(&mut w, "fmiModelDescription")?;
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    Ok(String::from_utf8(bytes).expect("quick-xml writes UTF-8"))
}

/// The body of an FMU's `<name>-model-description` binary. Without arguments it writes the XML
/// to stdout, with a path to that file; `--documentation NOTE` writes documentation/index.html
/// (NOTE: which binaries the FMU carries, from the packaging) and `--icon` model.png to stdout;
/// `--fmi3` the FMI 3.0 modelDescription.xml, `--fmi3 --documentation NOTE` its documentation.
pub fn main_for<M: Model>(about: &About) -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (bytes, path) = match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["--documentation", note] => {
            (documentation::<M>(about, note).map(String::into_bytes), None)
        }
        ["--icon"] => (icon::<M>(), None),
        ["--fmi3"] => (model_description3::<M>().map(String::into_bytes), None),
        ["--fmi3", "--documentation", note] => {
            (documentation3::<M>(about, note).map(String::into_bytes), None)
        }
        [] => (model_description::<M>().map(String::into_bytes), None),
        [path] if !path.starts_with("--") => {
            (model_description::<M>().map(String::into_bytes), Some(*path))
        }
        _ => {
            eprintln!(
                "usage: [PATH] | --documentation NOTE | --icon | --fmi3 [--documentation NOTE]"
            );
            return std::process::ExitCode::FAILURE;
        }
    };
    let bytes = match bytes {
        Ok(bytes) => bytes,
        Err(e) => {
            eprintln!("error: {e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    let result = match path {
        Some(path) => std::fs::write(path, &bytes),
        None => std::io::stdout().write_all(&bytes),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write the output: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod me_structure_tests {
    use super::me_structure;
    use actccs_fmi2::{MeInfo, Variable};

    const TABLE: &[Variable] = &[
        Variable::parameter("k", 1.0),
        Variable::output("x"),
        Variable::output("v"),
        Variable::local("a"),
        Variable::integer_output("n"),
    ];

    fn info(states: &'static [(&'static str, &'static str)], nominals: &'static [f64]) -> MeInfo {
        MeInfo { states, event_indicators: 0, nominals }
    }

    #[test]
    fn the_pairs_are_1_based_indices_in_state_order() {
        let me = info(&[("x", "v"), ("v", "a")], &[1.0, 1.0]);
        assert_eq!(me_structure(&me, TABLE), Ok(vec![(2, 3), (3, 4)]));
    }

    #[test]
    fn a_wrong_declaration_is_refused_by_name() {
        let out_of_order = info(&[("v", "a"), ("x", "v")], &[1.0, 1.0]);
        let e = me_structure(&out_of_order, TABLE).unwrap_err();
        assert!(e.contains("\"v\" comes after \"a\""), "{e}");
        let unknown = info(&[("x", "w")], &[1.0]);
        assert!(me_structure(&unknown, TABLE).unwrap_err().contains("\"w\""));
        let not_real = info(&[("x", "n")], &[1.0]);
        assert!(me_structure(&not_real, TABLE)
            .unwrap_err()
            .contains("\"n\" is no continuous Real"));
        let nominals = info(&[("x", "v")], &[]);
        assert!(me_structure(&nominals, TABLE).unwrap_err().contains("0 nominals for 1"));
    }
}
