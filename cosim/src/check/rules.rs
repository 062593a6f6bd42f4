//! The modelDescription.xml rules: those of FMPy's validator (fmpy/validation.py) and of the
//! FMI 2.0 standard (§2.2.7 ScalarVariable, its table of causality/variability/initial
//! combinations, §2.2.8 ModelStructure, §2.2.2 UnitDefinitions, §2.2.5 DefaultExperiment).
//! Each rule is one check, listing every offender.

use std::collections::{BTreeMap, HashMap, HashSet};

use actccs_fmi2_spec::{combination, Case, Causality, FmiName, Initial, Variability};

use super::xml::{Md, Variable};
use super::{Finding, Outcome};

/// One check from its problems: pass with `ok` when there are none.
pub(crate) fn verdict(id: &str, problems: Vec<String>, ok: impl Into<String>) -> Finding {
    if problems.is_empty() {
        return Finding::pass(id, ok);
    }
    let n = problems.len();
    let mut shown: Vec<String> = problems.into_iter().take(8).collect();
    if n > 8 {
        shown.push(format!("and {} more", n - 8));
    }
    Finding::fail(id, shown.join("; "))
}

pub(crate) fn var_label(v: &Variable) -> String {
    format!("\"{}\" (line {})", v.name(), v.line())
}

/// The §2.2.7 case of a variable as written, by the one table of `actccs-fmi2-spec`: `Err`
/// with the footnote letter for a combination it forbids, or `'?'` for a value that is no FMI
/// name (reported by md.causality-variability).
fn case(causality: &str, variability: &str) -> Result<Case, char> {
    match (Causality::from_name(causality), Variability::from_name(variability)) {
        (Some(c), Some(v)) => combination(c, v),
        _ => Err('?'),
    }
}

/// The effective `initial` of a variable (written, or the table's default).
fn effective_initial(v: &Variable) -> Option<&str> {
    v.initial().or_else(|| {
        case(v.causality(), v.variability()).ok().and_then(Case::default_initial).map(Initial::name)
    })
}

pub(crate) fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// FMI 2.0 §2.2.9 "structured" names, simplified: identifier(.identifier)* with optional
/// `[i,j]` indices, quoted names, or der(name[, n]).
fn is_structured_name(s: &str) -> bool {
    fn identifier(s: &str) -> bool {
        let mut rest = s;
        loop {
            let end = if let Some(q) = rest.strip_prefix('\'') {
                match q.find('\'') {
                    Some(i) if i > 0 => i + 2,
                    _ => return false,
                }
            } else {
                let n = rest.find(['.', '[']).unwrap_or(rest.len());
                if !is_c_identifier(&rest[..n]) {
                    return false;
                }
                n
            };
            rest = &rest[end..];
            if let Some(r) = rest.strip_prefix('[') {
                let Some(close) = r.find(']') else { return false };
                if !r[..close]
                    .split(',')
                    .all(|i| !i.trim().is_empty() && i.trim().bytes().all(|b| b.is_ascii_digit()))
                {
                    return false;
                }
                rest = &r[close + 1..];
            }
            if rest.is_empty() {
                return true;
            }
            match rest.strip_prefix('.') {
                Some(r) => rest = r,
                None => return false,
            }
        }
    }
    match s.strip_prefix("der(").and_then(|r| r.strip_suffix(')')) {
        Some(inner) => {
            let (name, order) = inner.rsplit_once(',').map_or((inner, None), |(n, o)| (n, Some(o)));
            identifier(name.trim()) && order.is_none_or(|o| o.trim().parse::<u32>().is_ok())
        }
        None => identifier(s),
    }
}

fn parses_as(kind: &str, value: &str) -> bool {
    let v = value.trim();
    match kind {
        "Real" => v.parse::<f64>().is_ok(),
        "Integer" | "Enumeration" => v.parse::<i32>().is_ok(),
        "Boolean" => matches!(v, "true" | "false" | "1" | "0"),
        _ => true,
    }
}

/// All modelDescription rules, in report order.
pub fn check(md: &Md) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.attributes: the root, fmiVersion, modelName, guid, CoSimulation with a valid
    // modelIdentifier (§2.2.1, §4.3.1).
    let mut p = Vec::new();
    if md.root_name != "fmiModelDescription" {
        p.push(format!("the root element is <{}>, not <fmiModelDescription>", md.root_name));
    }
    match md.root.get("fmiVersion") {
        Some("2.0") => {}
        other => p.push(format!("fmiVersion = {other:?}, not \"2.0\"")),
    }
    for a in ["modelName", "guid"] {
        if md.root.get(a).is_none_or(|v| v.trim().is_empty()) {
            p.push(format!("<fmiModelDescription> has no {a}"));
        }
    }
    p.extend(interface_problems(md));
    out.push(verdict(
        "md.attributes",
        p,
        format!(
            "fmiVersion 2.0, modelName \"{}\", {} modelIdentifier \"{}\", {} log categories",
            md.root.get("modelName").unwrap_or(""),
            if md.co_simulation.is_none() && md.model_exchange.is_some() {
                "ModelExchange"
            } else {
                "CoSimulation"
            },
            md.model_identifier()
                .or_else(|| md.model_exchange.as_ref().and_then(|e| e.get("modelIdentifier")))
                .unwrap_or(""),
            md.log_categories.len()
        ),
    ));
    out.extend(unique_names(md));
    out.extend(variable_names(md));
    // md.value-references: a u32 each; aliases (same type, same vr) have at most one start
    // among non-constant variables (§2.2.7 valueReference).
    let mut p = Vec::new();
    let mut sets: BTreeMap<(String, u32), Vec<&Variable>> = BTreeMap::new();
    for v in vars {
        match v.value_reference() {
            None => p.push(format!(
                "{}: valueReference = {:?} is not an unsigned 32-bit integer",
                var_label(v),
                v.element.get("valueReference")
            )),
            Some(vr) => {
                let base = if v.kind() == "Enumeration" { "Integer" } else { v.kind() };
                sets.entry((base.to_string(), vr)).or_default().push(v);
            }
        }
    }
    let mut aliases = 0;
    for ((kind, vr), set) in &sets {
        if set.len() > 1 {
            aliases += set.len() - 1;
            let starts =
                set.iter().filter(|v| v.start().is_some() && v.variability() != "constant").count();
            if starts > 1 {
                let names: Vec<_> = set.iter().map(|v| v.name()).collect();
                p.push(format!(
                    "aliases {} ({kind} vr {vr}) have {starts} start values (at most one allowed)",
                    names.join(", ")
                ));
            }
        }
    }
    out.push(verdict(
        "md.value-references",
        p,
        format!("{} value references, {aliases} aliases", sets.len()),
    ));

    // md.types: exactly one type element, declaredType defined with the same kind, start
    // parses for the type.
    let simple: HashMap<&str, &str> = md
        .types
        .iter()
        .map(|t| {
            (
                t.element.get("name").unwrap_or(""),
                t.kind.first().map(|(k, _)| k.as_str()).unwrap_or(""),
            )
        })
        .collect();
    let mut p = Vec::new();
    for v in vars {
        match v.types.len() {
            1 => {}
            0 => p.push(format!("{} has no type element", var_label(v))),
            n => p.push(format!("{} has {n} type elements", var_label(v))),
        }
        p.extend(declared_type_problem(v, &simple, ""));
        if let Some(s) = v.start() {
            if !parses_as(v.kind(), s) {
                p.push(format!("{}: start = \"{s}\" is not a valid {}", var_label(v), v.kind()));
            }
        }
    }
    out.push(verdict(
        "md.types",
        p,
        "one type element each; declared types exist; start values parse",
    ));

    out.extend(variability_type(md));
    // md.causality-variability: the §2.2.7 table of allowed combinations.
    let mut p = Vec::new();
    for v in vars {
        let (c, var) = (v.causality(), v.variability());
        if Causality::from_name(c).is_none() {
            p.push(format!("{}: unknown causality \"{c}\"", var_label(v)));
        } else if Variability::from_name(var).is_none() {
            p.push(format!("{}: unknown variability \"{var}\"", var_label(v)));
        } else if let Err(note) = case(c, var) {
            p.push(format!("{}: causality=\"{c}\" with variability=\"{var}\" is not allowed (§2.2.7 table, note ({note}))", var_label(v)));
        }
    }
    out.push(verdict(
        "md.causality-variability",
        p,
        "every causality/variability combination is in the §2.2.7 table",
    ));

    // md.initial: the allowed values of initial for the combination (cases A-E); none for
    // inputs and the independent variable.
    let mut p = Vec::new();
    for v in vars {
        let Some(initial) = v.initial() else { continue };
        let Some(typed) = Initial::from_name(initial) else {
            p.push(format!("{}: unknown initial \"{initial}\"", var_label(v)));
            continue;
        };
        match case(v.causality(), v.variability()) {
            Ok(k) if !k.allows(typed) => p.push(format!(
                "{}: initial=\"{initial}\" is not allowed for {}/{} (case {k:?})",
                var_label(v),
                v.causality(),
                v.variability()
            )),
            _ => {}
        }
    }
    out.push(verdict(
        "md.initial",
        p,
        "every initial is allowed for its causality and variability",
    ));

    // md.start: required for initial exact/approx and inputs, forbidden for calculated and the
    // independent variable (§2.2.7 start; FMPy).
    let mut p = Vec::new();
    for v in vars {
        let has = v.start().is_some();
        let initial = effective_initial(v);
        if v.causality() == "independent" && has {
            p.push(format!(
                "{}: the independent variable must not have a start value",
                var_label(v)
            ));
        } else if initial == Some("calculated") && has {
            p.push(format!(
                "{}: initial=\"calculated\" ({}) but a start value is given",
                var_label(v),
                v.causality()
            ));
        } else if (matches!(initial, Some("exact" | "approx")) || v.causality() == "input") && !has
        {
            p.push(format!(
                "{}: no start value, required for {} with initial={}",
                var_label(v),
                v.causality(),
                initial.unwrap_or("(none)")
            ));
        }
    }
    out.push(verdict("md.start", p, "start values present exactly where required"));

    out.extend(min_max(md));
    out.extend(units(md));
    out.extend(default_experiment(md));
    out.extend(model_structure(md, &Refs::by_index(md), effective_initial));
    out
}

/// The problems of the root's variableNamingConvention, the CoSimulation element's
/// modelIdentifier and capability flags, and the log categories (FMI 2.0 and FMI 3.0 alike).
pub(crate) fn interface_problems(md: &Md) -> Vec<String> {
    let mut p = Vec::new();
    match md.root.get("variableNamingConvention") {
        None | Some("flat" | "structured") => {}
        Some(other) => {
            p.push(format!("variableNamingConvention = \"{other}\" (flat or structured)"))
        }
    }
    match &md.co_simulation {
        // A Model Exchange FMU: its element is checked by the Model Exchange rules
        // (check/me/rules.rs, FMI 2.0; FMI 3.0 Model Exchange is not checked).
        None if md.model_exchange.is_some() && !md.is_fmi3() => {}
        None if md.model_exchange.is_some() => p.push(
            "no <CoSimulation> element: checking FMI 3.0 Model Exchange FMUs is not supported \
             yet"
            .into(),
        ),
        None => p.push(
            "no <CoSimulation> or <ModelExchange> element: neither a \
             Co-Simulation nor a Model Exchange FMU"
                .into(),
        ),
        Some(cs) => {
            match cs.get("modelIdentifier") {
                Some(id) if is_c_identifier(id) => {}
                other => p.push(format!(
                    "CoSimulation modelIdentifier = {other:?}: must be a C identifier"
                )),
            }
            for (name, value) in &cs.attrs {
                let flag = name.starts_with("can")
                    || name.starts_with("needs")
                    || name.starts_with("provides");
                if flag && !matches!(value.trim(), "true" | "false" | "1" | "0") {
                    p.push(format!("CoSimulation {name} = \"{value}\" is not a boolean"));
                }
            }
            if let Some(order) = cs.get("maxOutputDerivativeOrder") {
                if order.trim().parse::<u32>().is_err() {
                    p.push(format!(
                        "maxOutputDerivativeOrder = \"{order}\" is not an unsigned integer"
                    ));
                }
            }
        }
    }
    let mut seen = HashSet::new();
    for c in &md.log_categories {
        let name = c.get("name").unwrap_or("");
        if name.is_empty() || !seen.insert(name.to_string()) {
            p.push(format!("log category \"{name}\" (line {}) is empty or not unique", c.line));
        }
    }
    p
}

/// The declaredType of `v` is not in `declared` (type name → kind), is of another kind, or is
/// missing for an Enumeration. `suffix` is how the standard names a type's kind (FMI 3.0:
/// "Type", as in Float64Type).
pub(crate) fn declared_type_problem(
    v: &Variable,
    declared: &HashMap<&str, &str>,
    suffix: &str,
) -> Option<String> {
    match v.type_attr("declaredType") {
        Some(t) => match declared.get(t) {
            None => {
                Some(format!("{}: declaredType \"{t}\" is not in TypeDefinitions", var_label(v)))
            }
            Some(k) if *k != v.kind() => Some(format!(
                "{}: declaredType \"{t}\" is a {k}{suffix}, the variable a {}",
                var_label(v),
                v.kind()
            )),
            Some(_) => None,
        },
        None if v.kind() == "Enumeration" => {
            Some(format!("{}: an Enumeration needs a declaredType", var_label(v)))
        }
        None => None,
    }
}

/// md.unique-names: every variable has a name, none twice.
pub(crate) fn unique_names(md: &Md) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.unique-names (FMI 2.0 §2.2.7; FMPy).
    let mut first: HashMap<&str, usize> = HashMap::new();
    let mut p = Vec::new();
    for v in vars {
        if v.name().is_empty() {
            p.push(format!("the variable on line {} has no name", v.line()));
        } else if let Some(line) = first.get(v.name()) {
            p.push(format!("\"{}\" is declared twice (lines {line} and {})", v.name(), v.line()));
        } else {
            first.insert(v.name(), v.line());
        }
    }
    out.push(verdict("md.unique-names", p, format!("{} variables, all names unique", vars.len())));

    out
}

/// md.variable-names: the naming convention.
pub(crate) fn variable_names(md: &Md) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.variable-names: the naming convention (FMPy _validate_variable_names).
    let structured = md.root.get("variableNamingConvention") == Some("structured");
    let mut p = Vec::new();
    for v in vars {
        let name = v.name();
        if structured {
            if !name.is_empty() && !is_structured_name(name) {
                p.push(format!("{} is not a legal \"structured\" name", var_label(v)));
            }
        } else if name.contains(['\r', '\n', '\t']) {
            p.push(format!("{} contains a carriage return, line feed or tab", var_label(v)));
        }
    }
    out.push(verdict(
        "md.variable-names",
        p,
        if structured { "structured names are legal" } else { "flat names without CR, LF or tab" },
    ));

    out
}

/// md.variability-type: only floating-point variables are continuous.
pub(crate) fn variability_type(md: &Md) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.variability-type: only Real may be continuous (FMPy; §2.2.7 variability).
    let p = vars
        .iter()
        .filter(|v| v.variability() == "continuous" && !v.kind().is_empty())
        .filter(|v| !matches!(v.kind(), "Real" | "Float32" | "Float64"))
        .map(|v| format!("{} is {} and continuous", var_label(v), v.kind()))
        .collect();
    out.push(verdict("md.variability-type", p, "only floating-point variables are continuous"));

    out
}

/// md.min-max: min <= max, every start value within them.
pub(crate) fn min_max(md: &Md) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.min-max: min <= max and start within them.
    let mut p = Vec::new();
    for v in vars {
        let num = |a: &str| v.type_attr(a).and_then(|s| s.trim().parse::<f64>().ok());
        let (min, max) = (num("min"), num("max"));
        // An FMI 3.0 array's start lists its elements: each must be within the bounds.
        let starts: Vec<f64> = match v.type_attr("start") {
            Some(s) if v.kind() != "Boolean" => {
                s.split_whitespace().filter_map(|x| x.parse::<f64>().ok()).collect()
            }
            _ => Vec::new(),
        };
        if let (Some(lo), Some(hi)) = (min, max) {
            if lo > hi {
                p.push(format!("{}: min = {lo} > max = {hi}", var_label(v)));
            }
        }
        for s in starts {
            if min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi) {
                p.push(format!(
                    "{}: start = {s} outside [{}, {}]",
                    var_label(v),
                    min.unwrap_or(f64::NEG_INFINITY),
                    max.unwrap_or(f64::INFINITY)
                ));
            }
        }
    }
    out.push(verdict("md.min-max", p, "min <= max and every start within its bounds"));

    out
}

/// md.units: units and display units are defined.
pub(crate) fn units(md: &Md) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.units: units and display units exist in UnitDefinitions (§2.2.2; FMPy).
    let mut units: HashMap<&str, &[String]> = HashMap::new();
    let mut p = Vec::new();
    for u in &md.units {
        if units.insert(u.name.as_str(), &u.display_units).is_some() {
            p.push(format!("unit \"{}\" (line {}) is defined twice", u.name, u.line));
        }
    }
    let type_unit: HashMap<&str, &str> = md
        .types
        .iter()
        .filter_map(|t| {
            Some((t.element.get("name")?, t.kind.first().and_then(|(_, e)| e.get("unit"))?))
        })
        .collect();
    for t in &md.types {
        if let Some(unit) = t.kind.first().and_then(|(_, e)| e.get("unit")) {
            if !units.contains_key(unit) {
                p.push(format!(
                    "the unit \"{unit}\" of type \"{}\" (line {}) is not defined",
                    t.element.get("name").unwrap_or(""),
                    t.element.line
                ));
            }
        }
    }
    let mut used = 0;
    for v in vars {
        let unit = v
            .type_attr("unit")
            .or_else(|| v.type_attr("declaredType").and_then(|t| type_unit.get(t).copied()));
        if let Some(unit) = unit {
            used += 1;
            if !units.contains_key(unit) {
                p.push(format!("the unit \"{unit}\" of {} is not defined", var_label(v)));
            }
        }
        if let Some(display) = v.type_attr("displayUnit") {
            match unit.and_then(|u| units.get(u)) {
                Some(list) if list.iter().any(|d| d == display) => {}
                Some(_) => p.push(format!(
                    "the display unit \"{display}\" of {} is not defined for its unit",
                    var_label(v)
                )),
                None if unit.is_none() => {
                    p.push(format!("{} has displayUnit \"{display}\" but no unit", var_label(v)))
                }
                None => {}
            }
        }
    }
    out.push(verdict(
        "md.units",
        p,
        format!("{} units defined, {used} variables with a unit, all defined", md.units.len()),
    ));

    out
}

/// md.default-experiment: the DefaultExperiment's numbers.
pub(crate) fn default_experiment(md: &Md) -> Vec<Finding> {
    let mut out = Vec::new();
    // md.default-experiment: finite numbers, start < stop, step > 0 and not beyond the run,
    // tolerance > 0 (§2.2.5).
    let mut p = Vec::new();
    match &md.default_experiment {
        None => out.push(Finding::pass("md.default-experiment", "no DefaultExperiment (optional)")),
        Some(de) => {
            let mut num = BTreeMap::new();
            for a in ["startTime", "stopTime", "stepSize", "tolerance"] {
                if let Some(s) = de.get(a) {
                    match s.trim().parse::<f64>() {
                        Ok(x) if x.is_finite() => {
                            num.insert(a, x);
                        }
                        _ => p.push(format!("{a} = \"{s}\" is not a finite number")),
                    }
                }
            }
            let start = num.get("startTime").copied().unwrap_or(0.0);
            if let Some(stop) = num.get("stopTime") {
                if *stop <= start {
                    p.push(format!("stopTime = {stop} is not after startTime = {start}"));
                }
                if let Some(step) = num.get("stepSize") {
                    if *step > stop - start {
                        p.push(format!(
                            "stepSize = {step} is longer than the run ({})",
                            stop - start
                        ));
                    }
                }
            }
            if num.get("stepSize").is_some_and(|s| *s <= 0.0) {
                p.push("stepSize must be > 0".into());
            }
            if num.get("tolerance").is_some_and(|s| *s <= 0.0) {
                p.push("tolerance must be > 0".into());
            }
            let shown: Vec<String> = num.iter().map(|(k, v)| format!("{k}={v}")).collect();
            out.push(verdict("md.default-experiment", p, shown.join(", ")));
        }
    }

    out
}

/// How the ModelStructure names variables: FMI 2.0 by their 1-based index in ModelVariables,
/// FMI 3.0 by value reference. Both give the 1-based index.
pub(crate) struct Refs {
    n: usize,
    by_vr: Option<HashMap<u32, usize>>,
}

impl Refs {
    pub(crate) fn by_index(md: &Md) -> Refs {
        Refs { n: md.variables.len(), by_vr: None }
    }

    pub(crate) fn by_value_reference(md: &Md) -> Refs {
        let mut by_vr = HashMap::new();
        for (i, v) in md.variables.iter().enumerate() {
            if let Some(vr) = v.value_reference() {
                by_vr.entry(vr).or_insert(i + 1);
            }
        }
        Refs { n: md.variables.len(), by_vr: Some(by_vr) }
    }

    /// The variable a reference (an index or a value reference) names.
    fn token(&self, s: &str) -> Option<usize> {
        let k = s.trim().parse::<usize>().ok()?;
        match &self.by_vr {
            None => Some(k).filter(|i| (1..=self.n).contains(i)),
            Some(map) => u32::try_from(k).ok().and_then(|vr| map.get(&vr).copied()),
        }
    }

    /// The variable an Unknown (FMI 2.0) or Output/InitialUnknown/... (FMI 3.0) element names.
    fn element(&self, e: &super::xml::Element) -> Option<usize> {
        e.get(if self.by_vr.is_some() { "valueReference" } else { "index" })
            .and_then(|s| self.token(s))
    }

    /// What a reference must be, for the findings.
    fn what(&self) -> String {
        match self.by_vr {
            None => format!("a variable index (1..={})", self.n),
            Some(_) => "the value reference of a variable".into(),
        }
    }
}

/// md.outputs, md.derivatives, md.initial-unknowns, md.dependencies: the ModelStructure, with
/// `initial` the effective initial of the standard.
pub(crate) fn model_structure(
    md: &Md,
    refs: &Refs,
    initial: fn(&Variable) -> Option<&str>,
) -> Vec<Finding> {
    let vars = &md.variables;
    let mut out = Vec::new();
    // md.outputs: ModelStructure/Outputs = exactly the outputs, in ModelVariables order
    // (§2.2.8; FMPy).
    let index = |e: &super::xml::Element| refs.element(e);
    let expected: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality() == "output")
        .map(|(i, _)| i + 1)
        .collect();
    let listed: Vec<Option<usize>> = md.outputs.iter().map(index).collect();
    let mut p = Vec::new();
    if !expected.is_empty() && !md.model_structure {
        p.push("no <ModelStructure> although there are outputs".into());
    }
    if listed.iter().any(Option::is_none) {
        p.push(format!("an Output has no valid reference ({})", refs.what()));
    } else {
        let listed: Vec<usize> = listed.into_iter().flatten().collect();
        if listed != expected {
            let names = |l: &[usize]| {
                l.iter().map(|i| vars[i - 1].name().to_string()).collect::<Vec<_>>().join(" ")
            };
            p.push(format!(
                "Outputs lists [{}], expected the outputs in order [{}]",
                names(&listed),
                names(&expected)
            ));
        }
    }
    out.push(verdict(
        "md.outputs",
        p,
        format!("{} outputs, listed once each, in order", expected.len()),
    ));

    // md.derivatives: every Derivatives entry is a variable with a valid `derivative`.
    let mut p = Vec::new();
    let mut states = HashSet::new();
    for e in &md.derivatives {
        match index(e) {
            None => p.push(format!(
                "the Derivative on line {} has no valid reference ({})",
                e.line,
                refs.what()
            )),
            Some(i) => match vars[i - 1].type_attr("derivative").and_then(|d| refs.token(d)) {
                Some(s) => {
                    states.insert(s);
                }
                _ => p.push(format!(
                    "{} is listed in Derivatives but has no valid derivative attribute",
                    var_label(&vars[i - 1])
                )),
            },
        }
    }
    out.push(verdict("md.derivatives", p, format!("{} state derivatives", md.derivatives.len())));

    // md.initial-unknowns: exactly outputs with initial approx/calculated, calculated
    // parameters, and states/derivatives with initial approx/calculated, in index order
    // (§2.2.8; FMPy).
    let mut expected: Vec<usize> = Vec::new();
    let derivative_indices: HashSet<usize> = md.derivatives.iter().filter_map(index).collect();
    for (i, v) in vars.iter().enumerate() {
        let approx_or_calc = matches!(initial(v), Some("approx" | "calculated"));
        let wanted = (v.causality() == "output" && approx_or_calc)
            || v.causality() == "calculatedParameter"
            || ((states.contains(&(i + 1)) || derivative_indices.contains(&(i + 1)))
                && approx_or_calc);
        if wanted {
            expected.push(i + 1);
        }
    }
    let listed: Vec<Option<usize>> = md.initial_unknowns.iter().map(index).collect();
    let mut p = Vec::new();
    if listed.iter().any(Option::is_none) {
        p.push(format!("an InitialUnknown has no valid reference ({})", refs.what()));
    } else {
        let listed: Vec<usize> = listed.into_iter().flatten().collect();
        let (a, b): (HashSet<_>, HashSet<_>) =
            (listed.iter().copied().collect(), expected.iter().copied().collect());
        let names = |s: &HashSet<usize>| {
            let mut v: Vec<usize> = s.iter().copied().collect();
            v.sort();
            v.iter().map(|i| vars[i - 1].name().to_string()).collect::<Vec<_>>().join(" ")
        };
        if a != b {
            let missing: HashSet<usize> = b.difference(&a).copied().collect();
            let extra: HashSet<usize> = a.difference(&b).copied().collect();
            p.push(format!(
                "InitialUnknowns misses [{}] and has extra [{}]",
                names(&missing),
                names(&extra)
            ));
        } else if listed.windows(2).any(|w| w[0] >= w[1]) {
            p.push("InitialUnknowns are not in increasing index order (or repeated)".into());
        }
    }
    out.push(verdict(
        "md.initial-unknowns",
        p,
        format!("{} initial unknowns, the expected set in order", expected.len()),
    ));

    // md.dependencies: indices valid; dependenciesKind matches; Outputs depend only on inputs,
    // continuous states and the independent variable; InitialUnknowns only on inputs, the
    // independent variable and variables with initial exact or approx (§2.2.8).
    let mut p = Vec::new();
    let mut strict = Vec::new();
    let kinds = ["dependent", "constant", "fixed", "tunable", "discrete"];
    for (list, entries) in [
        ("Outputs", &md.outputs),
        ("Derivatives", &md.derivatives),
        ("InitialUnknowns", &md.initial_unknowns),
    ] {
        for e in entries.iter() {
            let Some(deps) = e.get("dependencies") else {
                if e.get("dependenciesKind").is_some() {
                    p.push(format!(
                        "{list}/Unknown line {}: dependenciesKind without dependencies",
                        e.line
                    ));
                }
                continue;
            };
            let deps: Vec<&str> = deps.split_whitespace().collect();
            let mut valid = Vec::new();
            for d in &deps {
                match refs.token(d) {
                    Some(i) => valid.push(i),
                    None => p.push(format!(
                        "{list}/Unknown line {}: dependency \"{d}\" is not {}",
                        e.line,
                        refs.what()
                    )),
                }
            }
            if let Some(k) = e.get("dependenciesKind") {
                let k: Vec<&str> = k.split_whitespace().collect();
                if k.len() != deps.len() {
                    p.push(format!(
                        "{list}/Unknown line {}: {} dependenciesKind for {} dependencies",
                        e.line,
                        k.len(),
                        deps.len()
                    ));
                }
                if let Some(bad) = k.iter().find(|k| !kinds.contains(k)) {
                    p.push(format!(
                        "{list}/Unknown line {}: unknown dependenciesKind \"{bad}\"",
                        e.line
                    ));
                }
            }
            for i in valid {
                let w = &vars[i - 1];
                let ok = match list {
                    "InitialUnknowns" => {
                        matches!(w.causality(), "input" | "independent")
                            || matches!(initial(w), Some("exact" | "approx"))
                    }
                    _ => matches!(w.causality(), "input" | "independent") || states.contains(&i),
                };
                if !ok {
                    let problem = format!(
                        "{list}/Unknown line {}: depends on {}, which is not a known of this list",
                        e.line,
                        var_label(w)
                    );
                    // A parameter (fixed or tunable) does not change during a run: naming it
                    // as a dependency over-states the structure, which FMPy and the tools that
                    // publish such FMUs (the Reference-FMUs' BouncingBall) accept.
                    if matches!(w.causality(), "parameter" | "calculatedParameter") {
                        strict.push(problem);
                    } else {
                        p.push(problem);
                    }
                }
            }
        }
    }
    let ok = "every dependency index is valid and a known";
    if !p.is_empty() {
        p.append(&mut strict);
    }
    out.push(match verdict("md.dependencies", p, ok) {
        f if f.outcome == Outcome::Fail || strict.is_empty() => f,
        _ => Finding::warn(
            "md.dependencies",
            format!("{} (a parameter is not a known)", verdict("", strict, "").detail),
        ),
    });

    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_of_combinations() {
        assert_eq!(case("parameter", "fixed"), Ok(Case::B));
        assert_eq!(case("output", "continuous"), Ok(Case::E));
        assert_eq!(case("input", "continuous"), Ok(Case::D));
        assert_eq!(case("output", "fixed"), Err('e'));
        assert_eq!(case("parameter", "continuous"), Err('b'));
        assert_eq!(case("local", "constant"), Ok(Case::A));
        assert_eq!(case("independent", "discrete"), Err('c'));
        assert_eq!(case("nonsense", "fixed"), Err('?'));
    }

    #[test]
    fn structured_names() {
        for ok in ["a", "a.b", "a[1].b[2,3]", "der(x)", "der(a.b, 2)", "'quoted name'.x"] {
            assert!(is_structured_name(ok), "{ok}");
        }
        for bad in ["", "1a", "a..b", "a[", "a[x]", "der(1)", "a b"] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }

    /// The Reference-FMUs' BouncingBall lists the fixed parameter g among the dependencies of
    /// its outputs: a warning (FMPy accepts it), while a dependency on a calculated output
    /// stays an error.
    fn dependencies_with(known: &str) -> Finding {
        let md = crate::check::xml::parse(&format!(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{{1}}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="h" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" {known}><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1" dependencies="2"/></Outputs></ModelStructure>
</fmiModelDescription>"#
        ))
        .unwrap();
        check(&md).into_iter().find(|f| f.id == "md.dependencies").unwrap()
    }

    #[test]
    fn a_dependency_on_a_parameter_is_a_warning_on_an_output_an_error() {
        let f = dependencies_with(r#"causality="parameter" variability="fixed""#);
        assert_eq!(f.outcome, Outcome::Warn, "{}", f.detail);
        assert_eq!(
            f.detail,
            "Outputs/Unknown line 7: depends on \"k\" (line 5), which is not a known of this \
             list (a parameter is not a known)"
        );
        let f = dependencies_with(r#"causality="local" variability="continuous" initial="exact""#);
        assert_eq!(f.outcome, Outcome::Fail, "{}", f.detail);
    }
}
