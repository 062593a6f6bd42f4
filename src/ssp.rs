//! SSP 1.0 packages: `actccs export-ssp` writes a scenario as SystemStructure.ssd (components,
//! connectors, connections, parameter values) with the FMUs in resources/; `actccs run X.ssp`
//! reads one back. Run settings SSP 1.0 has no element for (communication step, algorithm,
//! statistics window, outputs) travel in an annotation of type `org.actccs.scenario`; libcosim's
//! own annotation carries the step size for libcosim.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use actccs_fmi2::VarType;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::error::RunError;
use crate::import::{read_description, Causality, ImportError, ModelDescription};
use crate::scenario::{Algorithm, InstanceSpec, Loaded, Scenario};

const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const OSP: &str = "https://opensimulationplatform.com/xsd/OspSystemStructure";
const ACTCCS_ANNOTATION: &str = "org.actccs.scenario";

type Xml = Writer<Vec<u8>>;

fn start(w: &mut Xml, name: &str, attrs: &[(&str, &str)]) -> std::io::Result<()> {
    let mut e = BytesStart::new(name);
    for a in attrs {
        e.push_attribute(*a);
    }
    w.write_event(Event::Start(e))
}

fn empty(w: &mut Xml, name: &str, attrs: &[(&str, &str)]) -> std::io::Result<()> {
    let mut e = BytesStart::new(name);
    for a in attrs {
        e.push_attribute(*a);
    }
    w.write_event(Event::Empty(e))
}

fn end(w: &mut Xml, name: &str) -> std::io::Result<()> {
    w.write_event(Event::End(BytesEnd::new(name)))
}

fn type_element(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// A TOML scenario value as the text of an SSV value attribute for a variable of type `t`.
fn value_text(value: &toml::Value, t: VarType) -> Option<String> {
    match (value, t) {
        (toml::Value::Float(f), VarType::Real) => Some(format!("{f:?}")),
        (toml::Value::Integer(i), VarType::Real) => Some(format!("{:?}", *i as f64)),
        (toml::Value::Integer(i), VarType::Integer) => Some(i.to_string()),
        (toml::Value::Boolean(b), VarType::Boolean) => Some(b.to_string()),
        (toml::Value::String(s), VarType::String) => Some(s.clone()),
        (other, VarType::String) => serde_json::to_string(other).ok(),
        _ => None,
    }
}

/// A parameter's SSV element and value text: an Enumeration's is its item's name (SSP 1.0
/// ssv:Enumeration; given by name or value in the scenario), others as [`value_text`]. None:
/// the value does not fit the variable.
fn parameter_value(
    desc: &crate::import::ModelDescription,
    var: &crate::import::ScalarVariable,
    value: &toml::Value,
) -> Option<(&'static str, String)> {
    match desc.enumeration_of(var) {
        Some(e) => {
            let name = match value {
                toml::Value::String(item) => e.value_of(item).map(|_| item.clone()),
                toml::Value::Integer(i) => {
                    i32::try_from(*i).ok().and_then(|i| e.name_of(i)).map(str::to_string)
                }
                _ => None,
            };
            name.map(|n| ("Enumeration", n))
        }
        None => value_text(value, var.var_type).map(|t| (type_element(var.var_type), t)),
    }
}

/// Writes `out` (a .ssp zip) for the scenario.
pub fn export(loaded: &Loaded, out: &Path) -> Result<(), RunError> {
    let s = &loaded.scenario;
    let file = loaded.file.as_str();
    let scenario_error = |message: String| RunError::Scenario { file: file.to_string(), message };
    // Open each FMU once to know its identifier and variables.
    // Read each FMU's description once (FMI 3.0's in its version-neutral view): its identifier
    // and variables.
    let mut fmus: BTreeMap<String, (PathBuf, ModelDescription)> = BTreeMap::new();
    for (name, spec) in &s.instances {
        let path = loaded.fmu_file(&spec.fmu);
        let md = read_description(&path).map_err(RunError::Import)?;
        fmus.insert(name.clone(), (path, md));
    }
    // Every parameter must reach the SSD: one that names no variable or whose value does not fit
    // its type would otherwise be dropped without a word, and the package would run differently
    // from the scenario (which refuses it).
    for (name, (_, desc)) in &fmus {
        for (pname, value) in &s.instances[name].parameters {
            let var = desc.variable(pname).ok_or_else(|| {
                scenario_error(format!(
                    "instance '{name}' ({}) has no variable '{pname}'",
                    desc.co_simulation.model_identifier
                ))
            })?;
            if parameter_value(desc, var, value).is_none() {
                return Err(scenario_error(format!(
                    "{name}.{pname} is {}; {value} does not fit",
                    var.var_type.name()
                )));
            }
        }
    }
    let connections = s.all_connections();
    let xml = (|| -> std::io::Result<Vec<u8>> {
        let mut enumerations: Vec<crate::import::EnumerationType> = Vec::new();
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        start(
            &mut w,
            "ssd:SystemStructureDescription",
            &[
                ("xmlns:ssd", SSD),
                ("xmlns:ssc", SSC),
                ("xmlns:ssv", SSV),
                ("xmlns:osp", OSP),
                ("version", "1.0"),
                ("name", &s.name),
            ],
        )?;
        start(&mut w, "ssd:System", &[("name", &s.name), ("description", &s.description)])?;
        start(&mut w, "ssd:Elements", &[])?;
        for (name, (_, desc)) in &fmus {
            let source = format!("resources/{}.fmu", desc.co_simulation.model_identifier);
            start(
                &mut w,
                "ssd:Component",
                &[("name", name), ("type", "application/x-fmu-sharedlibrary"), ("source", &source)],
            )?;
            start(&mut w, "ssd:Connectors", &[])?;
            let params = &s.instances[name].parameters;
            for v in &desc.variables {
                let connected = connections.iter().any(|(f, t)| {
                    *f == format!("{name}.{}", v.name) || *t == format!("{name}.{}", v.name)
                });
                let kind = match v.causality {
                    Causality::Input => "input",
                    Causality::Output => "output",
                    Causality::Parameter => "parameter",
                    _ => continue,
                };
                if connected || params.contains_key(&v.name) {
                    start(&mut w, "ssd:Connector", &[("name", &v.name), ("kind", kind)])?;
                    match &v.enumeration {
                        // SSP 1.0: an Enumeration connector names its ssd:Enumerations entry.
                        Some(e) => empty(&mut w, "ssc:Enumeration", &[("name", e)])?,
                        None => empty(&mut w, &format!("ssc:{}", type_element(v.var_type)), &[])?,
                    }
                    end(&mut w, "ssd:Connector")?;
                    if let Some(e) = v.enumeration.as_ref().and_then(|_| desc.enumeration_of(v)) {
                        if !enumerations
                            .iter()
                            .any(|x: &crate::import::EnumerationType| x.name == e.name)
                        {
                            enumerations.push(e.clone());
                        }
                    }
                }
            }
            end(&mut w, "ssd:Connectors")?;
            if !params.is_empty() {
                start(&mut w, "ssd:ParameterBindings", &[])?;
                start(&mut w, "ssd:ParameterBinding", &[])?;
                start(&mut w, "ssd:ParameterValues", &[])?;
                // One name for every component's set, the scenario's: importers that treat
                // sets as named alternatives (ecos applies only the set init() names, none by
                // default) then apply all of them with one name (docs/fmi.md, "ecos").
                start(&mut w, "ssv:ParameterSet", &[("version", "1.0"), ("name", &s.name)])?;
                start(&mut w, "ssv:Parameters", &[])?;
                for (pname, value) in params {
                    let Some(var) = desc.variable(pname) else { continue };
                    let Some((element, text)) = parameter_value(desc, var, value) else {
                        continue;
                    };
                    start(&mut w, "ssv:Parameter", &[("name", pname)])?;
                    empty(&mut w, &format!("ssv:{element}"), &[("value", &text)])?;
                    end(&mut w, "ssv:Parameter")?;
                }
                end(&mut w, "ssv:Parameters")?;
                end(&mut w, "ssv:ParameterSet")?;
                end(&mut w, "ssd:ParameterValues")?;
                end(&mut w, "ssd:ParameterBinding")?;
                end(&mut w, "ssd:ParameterBindings")?;
            }
            end(&mut w, "ssd:Component")?;
        }
        end(&mut w, "ssd:Elements")?;
        start(&mut w, "ssd:Connections", &[])?;
        for (from, to) in &connections {
            let (fe, fc) = from.split_once('.').unwrap_or_default();
            let (te, tc) = to.split_once('.').unwrap_or_default();
            empty(
                &mut w,
                "ssd:Connection",
                &[
                    ("startElement", fe),
                    ("startConnector", fc),
                    ("endElement", te),
                    ("endConnector", tc),
                ],
            )?;
        }
        end(&mut w, "ssd:Connections")?;
        end(&mut w, "ssd:System")?;
        if !enumerations.is_empty() {
            start(&mut w, "ssd:Enumerations", &[])?;
            for e in &enumerations {
                start(&mut w, "ssc:Enumeration", &[("name", &e.name)])?;
                for item in &e.items {
                    let value = item.value.to_string();
                    empty(&mut w, "ssc:Item", &[("name", &item.name), ("value", &value)])?;
                }
                end(&mut w, "ssc:Enumeration")?;
            }
            end(&mut w, "ssd:Enumerations")?;
        }
        let (t0, t1, step) =
            (format!("{:?}", s.start_time), format!("{:?}", s.stop_time), format!("{:?}", s.step));
        start(&mut w, "ssd:DefaultExperiment", &[("startTime", &t0), ("stopTime", &t1)])?;
        start(&mut w, "ssd:Annotations", &[])?;
        start(&mut w, "ssc:Annotation", &[("type", "com.opensimulationplatform")])?;
        start(&mut w, "osp:Algorithm", &[])?;
        empty(&mut w, "osp:FixedStepAlgorithm", &[("baseStepSize", &step)])?;
        end(&mut w, "osp:Algorithm")?;
        end(&mut w, "ssc:Annotation")?;
        start(&mut w, "ssc:Annotation", &[("type", ACTCCS_ANNOTATION)])?;
        let outputs = s.outputs.join(" ");
        let (algorithm, stats_from) = (s.algorithm.to_string(), format!("{:?}", s.stats_from));
        let interval = s.output_interval.map(|d| format!("{d:?}")).unwrap_or_default();
        let init_iterations = s.init_iterations.to_string();
        let mut attrs = vec![
            ("step", step.as_str()),
            ("algorithm", algorithm.as_str()),
            ("stats_from", stats_from.as_str()),
            ("outputs", outputs.as_str()),
            ("init_iterations", init_iterations.as_str()),
        ];
        if !interval.is_empty() {
            attrs.push(("output_interval", interval.as_str()));
        }
        empty(
            &mut w,
            "actccs:Scenario",
            &[&[("xmlns:actccs", "urn:actccs:scenario")][..], &attrs].concat(),
        )?;
        end(&mut w, "ssc:Annotation")?;
        end(&mut w, "ssd:Annotations")?;
        end(&mut w, "ssd:DefaultExperiment")?;
        end(&mut w, "ssd:SystemStructureDescription")?;
        Ok(w.into_inner())
    })()
    .map_err(|e| scenario_error(format!("cannot write the SSD: {e}")))?;

    let write = || -> Result<(), String> {
        let file = std::fs::File::create(out).map_err(|e| e.to_string())?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("SystemStructure.ssd", options).map_err(|e| e.to_string())?;
        zip.write_all(&xml).map_err(|e| e.to_string())?;
        let mut added: Vec<String> = Vec::new();
        for (path, desc) in fmus.values() {
            let id = &desc.co_simulation.model_identifier;
            if added.contains(id) {
                continue;
            }
            added.push(id.clone());
            let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
            zip.start_file(
                format!("resources/{id}.fmu"),
                options.compression_method(zip::CompressionMethod::Stored),
            )
            .map_err(|e| e.to_string())?;
            zip.write_all(&bytes).map_err(|e| e.to_string())?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        Ok(())
    };
    write().map_err(|e| RunError::io(out, e))
}

/// An SSP opened for running: the scenario it describes, and the folder its FMUs were unpacked
/// into (removed when this is dropped).
pub struct OpenedSsp {
    pub loaded: Loaded,
    _dir: tempfile::TempDir,
}

fn attr(e: &BytesStart<'_>, name: &str) -> Option<String> {
    e.try_get_attribute(name)
        .ok()
        .flatten()
        .and_then(|a| a.unescape_value().ok())
        .map(|v| v.into_owned())
}

fn local(name: &[u8]) -> &[u8] {
    name.iter().rposition(|b| *b == b':').map_or(name, |i| &name[i + 1..])
}

/// Reads a .ssp (zip) or an SSD file: instances, parameters, connections, experiment.
pub fn open(path: &Path, overrides: &[String]) -> Result<OpenedSsp, RunError> {
    let file = path.display().to_string();
    let err = |message: String| RunError::Scenario { file: file.clone(), message };
    let dir = crate::import::scratch::temp_dir("actccs-ssp-").map_err(|e| RunError::io(path, e))?;
    crate::import::fmu::unzip_into(path, dir.path()).map_err(RunError::Import)?;
    let ssd_path = dir.path().join("SystemStructure.ssd");
    let xml = std::fs::read_to_string(&ssd_path)
        .map_err(|e| err(format!("no SystemStructure.ssd in the package: {e}")))?;

    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut scenario = Scenario {
        name: path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        description: String::new(),
        start_time: 0.0,
        stop_time: 30.0,
        step: 1e-3,
        algorithm: Algorithm::default(),
        output_interval: None,
        stats_from: 5.0,
        outputs: Vec::new(),
        standard_connections: false,
        connections: Vec::new(),
        init_iterations: 20,
        fmi_version: 2,
        instances: BTreeMap::new(),
        unset_times: Vec::new(),
    };
    let mut component: Option<String> = None;
    let mut parameter: Option<String> = None;
    let number = |s: Option<String>, what: &str| -> Result<Option<f64>, RunError> {
        s.map(|v| {
            v.trim().parse::<f64>().map_err(|_| err(format!("{what} = '{v}' is not a number")))
        })
        .transpose()
    };
    loop {
        let event = reader.read_event().map_err(|e| {
            let pos = reader.buffer_position() as usize;
            let line = xml[..pos.min(xml.len())].matches('\n').count() + 1;
            err(format!("SystemStructure.ssd line {line}: {e}"))
        })?;
        let (e, is_start) = match &event {
            Event::Start(e) => (e.clone(), true),
            Event::Empty(e) => (e.clone(), false),
            Event::End(e) => {
                match local(e.name().as_ref()) {
                    b"Component" => component = None,
                    b"Parameter" => parameter = None,
                    _ => {}
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        match local(e.name().as_ref()) {
            b"System" => {
                if let Some(n) = attr(&e, "name") {
                    scenario.name = n;
                }
                scenario.description = attr(&e, "description").unwrap_or_default();
            }
            b"Component" => {
                let name = attr(&e, "name").ok_or_else(|| err("a Component has no name".into()))?;
                let source = attr(&e, "source")
                    .ok_or_else(|| err(format!("component '{name}' has no source")))?;
                let fmu = crate::import::fmu::safe_relative_path(&source)
                    .map(|p| dir.path().join(p))
                    .ok_or_else(|| {
                        RunError::Import(ImportError::UnsafePath {
                            path: path.to_path_buf(),
                            entry: source.clone(),
                        })
                    })?;
                scenario.instances.insert(
                    name.clone(),
                    InstanceSpec {
                        fmu: fmu.display().to_string(),
                        parameters: BTreeMap::new(),
                        fmi_type: None,
                        solver: None,
                        rtol: None,
                        atol: None,
                        step: None,
                    },
                );
                if is_start {
                    component = Some(name);
                }
            }
            b"Parameter" => parameter = attr(&e, "name"),
            t @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration")
                if parameter.is_some() =>
            {
                let (Some(c), Some(p)) = (&component, &parameter) else { continue };
                let raw = attr(&e, "value").ok_or_else(|| err(format!("{c}.{p}: no value")))?;
                let value = match t {
                    b"Real" => toml::Value::Float(
                        number(Some(raw), &format!("{c}.{p}"))?.unwrap_or_default(),
                    ),
                    b"Integer" => toml::Value::Integer(
                        raw.trim()
                            .parse()
                            .map_err(|_| err(format!("{c}.{p} = '{raw}' is not an integer")))?,
                    ),
                    b"Boolean" => toml::Value::Boolean(matches!(raw.trim(), "true" | "1")),
                    _ => toml::Value::String(raw),
                };
                if let Some(spec) = scenario.instances.get_mut(c) {
                    spec.parameters.insert(p.clone(), value);
                }
            }
            b"Connection" => {
                let get =
                    |k: &str| attr(&e, k).ok_or_else(|| err(format!("a Connection has no {k}")));
                scenario.connections.push((
                    format!("{}.{}", get("startElement")?, get("startConnector")?),
                    format!("{}.{}", get("endElement")?, get("endConnector")?),
                ));
            }
            b"DefaultExperiment" => {
                if let Some(t) = number(attr(&e, "startTime"), "startTime")? {
                    scenario.start_time = t;
                }
                if let Some(t) = number(attr(&e, "stopTime"), "stopTime")? {
                    scenario.stop_time = t;
                }
            }
            b"FixedStepAlgorithm" => {
                if let Some(h) = number(attr(&e, "baseStepSize"), "baseStepSize")? {
                    scenario.step = h;
                }
            }
            b"Scenario" => {
                if let Some(h) = number(attr(&e, "step"), "step")? {
                    scenario.step = h;
                }
                if let Some(a) = attr(&e, "algorithm") {
                    scenario.algorithm = match a.as_str() {
                        "jacobi" => Algorithm::Jacobi,
                        "gauss-seidel" => Algorithm::GaussSeidel,
                        other => {
                            return Err(err(format!(
                                "algorithm '{other}' is not gauss-seidel or jacobi"
                            )))
                        }
                    };
                }
                if let Some(t) = number(attr(&e, "stats_from"), "stats_from")? {
                    scenario.stats_from = t;
                }
                scenario.output_interval = number(attr(&e, "output_interval"), "output_interval")?;
                if let Some(n) = attr(&e, "init_iterations") {
                    scenario.init_iterations = n
                        .trim()
                        .parse()
                        .map_err(|_| err(format!("init_iterations = '{n}' is not a count")))?;
                }
                scenario.outputs = attr(&e, "outputs")
                    .unwrap_or_default()
                    .split_whitespace()
                    .map(String::from)
                    .collect();
            }
            _ => {}
        }
    }
    // Apply --set and the scenario checks through the same path as a TOML scenario.
    let text =
        toml::to_string(&scenario).map_err(|e| err(format!("cannot convert the SSD: {e}")))?;
    let scenario = crate::scenario::parse(&text, &file, overrides).map_err(|e| err(e.message))?;
    Ok(OpenedSsp {
        loaded: Loaded::new(scenario, file.clone(), dir.path().to_path_buf())
            .map_err(|e| err(e.message))?,
        _dir: dir,
    })
}
