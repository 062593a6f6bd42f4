//! Writes an FMU's documentation/index.html (FMI 2.0 §2.3) from its variable table, the same
//! table the modelDescription.xml and the binary read, so the page cannot list a variable, a
//! unit, a range or a default the FMU does not have.
//!
//! The prose (what the model is, where its equations come from, its assumptions) is the FMU
//! crate's [`About`]; everything else is generated. The markup is HTML5 that is also well-formed
//! XML (every element closed, every text escaped), so a strict parser of either kind reads it.

use std::fmt::Write;

use actccs_fmi2::fmi3::{variables3, Variable3};
use actccs_fmi2::{
    guid_of, validate_arrays, validate_table, Causality, LogCategory, Model, Standard, Start,
};
use quick_xml::escape::escape;

use crate::fmi3::co_simulation3;
use crate::{co_simulation, real, COPYRIGHT, LICENSE};

/// The hand-written part of an FMU's documentation.
pub struct About {
    /// What the model is: paragraphs.
    pub summary: &'static [&'static str],
    /// Where its equations come from: thesis sections and docs/model.md sections.
    pub sources: &'static [&'static str],
    /// What it assumes and where it stops being valid.
    pub assumptions: &'static [&'static str],
    /// The start values the FMPy example sets, as (variable, Python literal): ones that let the
    /// FMU run on its own (without the other FMUs feeding its inputs).
    pub example: &'static [(&'static str, &'static str)],
}

/// The documentation/index.html of `M`. `binaries` says which binaries the archive carries
/// (the packaging knows, the table does not).
pub fn documentation<M: Model>(about: &About, binaries: &str) -> Result<String, String> {
    page::<M>(about, binaries, Standard::Fmi2)
}

/// The documentation/index.html of `M`'s FMI 3.0 archive: the same page, with FMI 3.0's types,
/// arrays, instantiation token and capability flags.
pub fn documentation3<M: Model>(about: &About, binaries: &str) -> Result<String, String> {
    page::<M>(about, binaries, Standard::Fmi3)
}

fn page<M: Model>(about: &About, binaries: &str, standard: Standard) -> Result<String, String> {
    let id = M::INFO.identifier;
    validate_table(M::VARIABLES).map_err(|e| format!("{id}: {e}"))?;
    validate_arrays(M::VARIABLES, M::ARRAYS).map_err(|e| format!("{id}: {e}"))?;
    if let Some((name, _)) =
        about.example.iter().find(|(n, _)| !M::VARIABLES.iter().any(|v| v.name == *n))
    {
        return Err(format!("{id}: the FMPy example sets {name}, which the FMU does not have"));
    }
    let mut page = Page::default();
    page.write::<M>(about, binaries, standard);
    Ok(page.html)
}

/// The sections of the variable list, in the order a user sets up a simulation.
const SECTIONS: [(Causality, &str); 5] = [
    (Causality::Parameter, "Parameters"),
    (Causality::CalculatedParameter, "Calculated parameters"),
    (Causality::Input, "Inputs"),
    (Causality::Output, "Outputs"),
    (Causality::Local, "Local variables"),
];

/// The columns of every variable table; tests/fmu_documentation.rs reads them by these names.
const COLUMNS: [&str; 8] =
    ["name", "value reference", "type", "unit", "range", "default", "variability", "description"];

const STYLE: &str = "body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em}\
table{border-collapse:collapse;margin-bottom:1.5em}\
th,td{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}\
th{background:#eee}code,pre{background:#f6f6f6}pre{padding:.5em}";

#[derive(Default)]
struct Page {
    html: String,
}

impl Page {
    /// Appends text, escaped.
    fn text(&mut self, text: &str) {
        self.html.push_str(&escape(text));
    }

    /// Appends `<tag>text</tag>`, the text escaped.
    fn element(&mut self, tag: &str, text: &str) {
        let _ = write!(self.html, "<{tag}>{}</{tag}>", escape(text));
    }

    /// A block element on its own line.
    fn block(&mut self, tag: &str, text: &str) {
        self.element(tag, text);
        self.html.push('\n');
    }

    fn list(&mut self, items: &[&str]) {
        self.html.push_str("<ul>\n");
        for item in items {
            self.block("li", item);
        }
        self.html.push_str("</ul>\n");
    }

    /// A table with a header row and rows of already escaped cells.
    fn table(&mut self, class: &str, header: &[&str], rows: &[Vec<String>]) {
        let _ = writeln!(self.html, "<table class=\"{class}\">");
        self.html.push_str("<tr>");
        for h in header {
            self.element("th", h);
        }
        self.html.push_str("</tr>\n");
        for row in rows {
            self.html.push_str("<tr>");
            for cell in row {
                let _ = write!(self.html, "<td>{cell}</td>");
            }
            self.html.push_str("</tr>\n");
        }
        self.html.push_str("</table>\n");
    }

    fn write<M: Model>(&mut self, about: &About, binaries: &str, standard: Standard) {
        let info = M::INFO;
        let id = info.identifier;
        let (version, token) = match standard {
            Standard::Fmi2 => ("2.0", "GUID"),
            Standard::Fmi3 => ("3.0", "instantiation token"),
        };
        // FMI 2.0 has no arrays: its variables are the rows.
        let variables = match standard {
            Standard::Fmi2 => variables3(M::VARIABLES, &[]),
            Standard::Fmi3 => variables3(M::VARIABLES, M::ARRAYS),
        };
        self.html
            .push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n");
        self.block("title", &format!("{id}: FMI {version} co-simulation FMU"));
        let _ = write!(self.html, "<style>{STYLE}</style>\n</head>\n<body>\n");
        self.block("h1", id);
        self.block("p", info.description);
        for paragraph in about.summary {
            self.block("p", paragraph);
        }
        self.block("h2", "Where the equations come from");
        self.list(about.sources);
        self.block("h2", "Assumptions and limits");
        self.list(about.assumptions);

        self.block("h2", "This FMU");
        let facts = [
            ("FMI version", format!("{version}, co-simulation")),
            ("model identifier", id.to_string()),
            ("version", info.version.to_string()),
            (token, guid_of::<M>()),
            ("binaries", binaries.to_string()),
            ("license", LICENSE.to_string()),
            ("copyright", COPYRIGHT.to_string()),
            (
                "default experiment",
                format!(
                    "start {} s, stop {} s, communication step {} s",
                    real(info.start_time),
                    real(info.stop_time),
                    real(info.step_size)
                ),
            ),
        ];
        let rows: Vec<_> = facts
            .iter()
            .map(|(k, v)| vec![escape(*k).into_owned(), escape(v).into_owned()])
            .collect();
        self.table("facts", &["property", "value"], &rows);

        for (causality_of_section, title) in SECTIONS {
            let rows: Vec<_> = variables
                .iter()
                .filter(|v| v.head().causality == causality_of_section)
                .map(|v| variable_row(v, standard))
                .collect();
            if !rows.is_empty() {
                self.block("h2", title);
                self.table("variables", &COLUMNS, &rows);
            }
        }

        self.block("h2", "Capabilities");
        let flags = match standard {
            Standard::Fmi2 => co_simulation(&info),
            Standard::Fmi3 => co_simulation3(&info),
        };
        let rows: Vec<_> = flags
            .into_iter()
            .filter(|(name, _)| *name != "modelIdentifier")
            .map(|(name, value)| vec![format!("<code>{name}</code>"), escape(&value).into_owned()])
            .collect();
        self.table("capabilities", &["flag", "value"], &rows);

        // The Model Exchange side: its flags, states and event indicators.
        if let Some(me) = M::MODEL_EXCHANGE {
            self.block("h2", "Model Exchange");
            let flags = match standard {
                Standard::Fmi2 => crate::model_exchange(&info),
                Standard::Fmi3 => crate::fmi3::model_exchange3(&info),
            };
            let mut rows: Vec<_> = flags
                .into_iter()
                .filter(|(name, _)| *name != "modelIdentifier")
                .map(|(name, value)| {
                    vec![format!("<code>{name}</code>"), escape(&value).into_owned()]
                })
                .collect();
            let states: Vec<String> = me
                .states
                .iter()
                .map(|(x, dx)| format!("<code>{x}</code> (d/dt: <code>{dx}</code>)"))
                .collect();
            rows.push(vec!["continuous states".into(), states.join(", ")]);
            let indicators = match standard {
                Standard::Fmi2 => "<code>numberOfEventIndicators</code>",
                Standard::Fmi3 => "event indicators (<code>eventIndicator_k</code>)",
            };
            rows.push(vec![indicators.into(), me.event_indicators.to_string()]);
            self.table("model-exchange", &["flag", "value"], &rows);
        }

        self.block("h2", "Log categories");
        let rows: Vec<_> = LogCategory::ALL
            .iter()
            .map(|c| {
                vec![format!("<code>{}</code>", c.name()), escape(c.description()).into_owned()]
            })
            .collect();
        self.table("log-categories", &["category", "what it logs"], &rows);

        self.block("h2", "A minimal FMPy example");
        self.html.push_str("<pre><code class=\"language-python\">");
        self.text(&fmpy_example::<M>(about.example, &variables));
        self.html.push_str("</code></pre>\n</body>\n</html>\n");
    }
}

/// One row of a variable table, cells escaped, in the order of [`COLUMNS`]: an FMI 3.0 array
/// is one row, its name with its length (`w_shape[31]`), its default its first element's.
fn variable_row(var: &Variable3, standard: Standard) -> Vec<String> {
    let v = var.head();
    let (type_name, default) = match v.start {
        Start::Real(s) => (["Real", "Float64"], s.map(real)),
        Start::Integer(s) => (["Integer", "Int32"], s.map(|s| s.to_string())),
        Start::Boolean(s) => (["Boolean", "Boolean"], s.map(|s| s.to_string())),
        Start::String(s) => (["String", "String"], s.map(|s| format!("\"{s}\""))),
    };
    let type_name = type_name[usize::from(standard == Standard::Fmi3)];
    let name = if var.is_array {
        format!("{}[{}]", var.name, var.rows.len())
    } else {
        var.name.to_string()
    };
    let unit = match (v.unit, v.unit_varies) {
        (Some(unit), _) => unit.to_string(),
        (None, true) => "varies with the mode".to_string(),
        (None, false) => String::new(),
    };
    let bound = |x: f64| match v.start {
        Start::Integer(_) => (x as i64).to_string(),
        _ => real(x),
    };
    let range = match (v.min, v.max) {
        (None, None) => String::new(),
        (min, max) => format!(
            "{}{}, {}",
            if min.is_none() { "(" } else { "[" },
            min.map_or("-∞".to_string(), bound),
            max.map_or("∞)".to_string(), |x| format!("{}]", bound(x)))
        ),
    };
    let mut description = var.description.to_string();
    if !v.depends_on.is_empty() {
        let _ = write!(description, " (depends on {})", v.depends_on.join(", "));
    }
    [
        format!("<code>{}</code>", escape(&name)),
        var.value_reference.to_string(),
        type_name.to_string(),
        escape(&unit).into_owned(),
        escape(&range).into_owned(),
        escape(default.unwrap_or_default()).into_owned(),
        v.variability.name().to_string(),
        escape(description.trim()).into_owned(),
    ]
    .into()
}

/// A simulation of the FMU alone with FMPy: one second of its default experiment with the
/// start values `start`, its outputs recorded.
fn fmpy_example<M: Model>(start: &[(&str, &str)], variables: &[Variable3]) -> String {
    let info = M::INFO;
    let outputs: Vec<String> = variables
        .iter()
        .filter(|v| v.head().causality == Causality::Output)
        .map(|v| format!("\"{}\"", v.name))
        .collect();
    let start: Vec<String> =
        start.iter().map(|(name, value)| format!("\"{name}\": {value}")).collect();
    let mut code = String::from("from fmpy import simulate_fmu\n\n");
    let _ = writeln!(code, "result = simulate_fmu(\n    \"{}.fmu\",", info.identifier);
    let _ = writeln!(
        code,
        "    stop_time={},\n    step_size={},\n    output_interval={},",
        real(info.start_time + 1.0f64.min(info.stop_time - info.start_time)),
        real(info.step_size),
        real(info.step_size * 10.0)
    );
    if !start.is_empty() {
        let _ = writeln!(code, "    start_values={{{}}},", start.join(", "));
    }
    let _ = writeln!(code, "    output=[{}],\n)", outputs.join(", "));
    code.push_str("print(result.dtype.names)\nprint(result[-1])\n");
    code
}
