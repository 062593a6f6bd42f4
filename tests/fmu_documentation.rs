//! The documentation inside each packaged FMU (FMI 2.0 §2.3): documentation/index.html lists
//! every variable of the modelDescription.xml beside it, with the same value reference, type,
//! unit, range and default, read back by the master's own parser of the XML; the page is
//! well-formed markup; model.png is a real image. tests/python/test_documentation.py parses the
//! page with a strict HTML5 parser and runs its FMPy example.
//!
//! Needs target/fmu/*.fmu (`cargo build --release`).

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use actccs::import::{ModelDescription, ScalarVariable, VarType};
use quick_xml::events::Event;
use quick_xml::Reader;

mod common;
use common::fmu_path;

const FMUS: [&str; 4] = ["Catenary", "Pantograph", "HalfTrolleybus", "PAIController"];

fn entry(id: &str, name: &str) -> Vec<u8> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu_path(id)).unwrap()).unwrap();
    let mut file = zip.by_name(name).unwrap_or_else(|e| panic!("{id}.fmu has no {name}: {e}"));
    let mut data = Vec::new();
    file.read_to_end(&mut data).unwrap();
    data
}

/// The tables of a page: (class, rows of cell texts, the header row first).
type Tables = Vec<(String, Vec<Vec<String>>)>;

/// Reads the page as XML, which fails on an unclosed or mismatched element or a bad escape;
/// returns its <title> text and its tables.
fn read_page(html: &str) -> Result<(String, Tables), String> {
    let body = html.strip_prefix("<!DOCTYPE html>\n").ok_or("no <!DOCTYPE html> first")?;
    let mut reader = Reader::from_str(body);
    let (mut title, mut tables, mut text) = (String::new(), Tables::new(), String::new());
    let mut depth = 0usize;
    loop {
        let event =
            reader.read_event().map_err(|e| format!("at {}: {e}", reader.error_position()))?;
        match event {
            Event::Start(e) => {
                depth += 1;
                let class = e
                    .try_get_attribute("class")
                    .map_err(|e| e.to_string())?
                    .map(|a| String::from_utf8_lossy(&a.value).into_owned());
                match e.name().as_ref() {
                    b"html" if e.try_get_attribute("lang").ok().flatten().is_none() => {
                        return Err("<html> has no lang".into());
                    }
                    b"table" => tables.push((class.unwrap_or_default(), Vec::new())),
                    b"tr" => tables.last_mut().ok_or("<tr> outside a table")?.1.push(Vec::new()),
                    _ => {}
                }
                text.clear();
            }
            Event::Text(t) => text.push_str(&t.unescape().map_err(|e| e.to_string())?),
            Event::End(e) => {
                depth = depth.checked_sub(1).ok_or("an end tag too many")?;
                match e.name().as_ref() {
                    b"title" => title = text.clone(),
                    b"td" | b"th" => {
                        let row = tables.last_mut().and_then(|t| t.1.last_mut());
                        row.ok_or("a cell outside a row")?.push(text.trim().to_string());
                    }
                    // A cell's text may be inside <code>: keep it for the cell.
                    b"code" => continue,
                    _ => {}
                }
                text.clear();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if depth != 0 {
        return Err(format!("{depth} elements not closed"));
    }
    Ok((title, tables))
}

/// The rows of the tables of a class, keyed by their first cell, each a {column: cell} map.
fn rows_by_key(tables: &Tables, class: &str) -> BTreeMap<String, BTreeMap<String, String>> {
    let mut rows = BTreeMap::new();
    for (_, table) in tables.iter().filter(|(c, _)| c == class) {
        let (header, body) = table.split_first().expect("a table without a header row");
        for row in body {
            let cells: BTreeMap<_, _> = header.iter().cloned().zip(row.iter().cloned()).collect();
            assert!(rows.insert(row[0].clone(), cells).is_none(), "{} listed twice", row[0]);
        }
    }
    rows
}

/// The bounds of a range cell "[a, b]", "(a, ∞)", "(-∞, b]": `None` for an infinite side.
fn bounds(range: &str) -> (Option<f64>, Option<f64>) {
    let inner = range.trim_matches(|c| "[]()".contains(c));
    let (lo, hi) = inner.split_once(", ").unwrap_or_else(|| panic!("range {range:?}"));
    let number = |s: &str| (!s.contains('∞')).then(|| s.parse::<f64>().unwrap());
    (number(lo), number(hi))
}

fn check_variable(id: &str, v: &ScalarVariable, row: &BTreeMap<String, String>) {
    let cell = |column: &str| {
        row.get(column)
            .map(String::as_str)
            .unwrap_or_else(|| panic!("{id}: {}: no {column}", v.name))
    };
    assert_eq!(cell("value reference"), v.value_reference.to_string(), "{id}: {}", v.name);
    assert_eq!(cell("type"), v.var_type.name(), "{id}: {}", v.name);
    if let Some(unit) = &v.unit {
        assert_eq!(cell("unit"), unit, "{id}: {}", v.name);
    }
    let default = cell("default");
    match (&v.start, v.var_type) {
        (None, _) => assert_eq!(default, "", "{id}: {} has no start", v.name),
        (Some(s), VarType::Real) => {
            assert_eq!(default.parse::<f64>().ok(), s.parse::<f64>().ok(), "{id}: {}", v.name)
        }
        (Some(s), VarType::String) => assert_eq!(default, format!("\"{s}\""), "{id}: {}", v.name),
        (Some(s), _) => assert_eq!(default, s, "{id}: {}", v.name),
    }
    match (v.min, v.max) {
        (None, None) => assert_eq!(cell("range"), "", "{id}: {}", v.name),
        (min, max) => assert_eq!(bounds(cell("range")), (min, max), "{id}: {}", v.name),
    }
    if let Some(description) = &v.description {
        assert!(cell("description").starts_with(description.as_str()), "{id}: {}", v.name);
    }
}

/// The value of an attribute of the root element of modelDescription.xml.
fn root_attribute(xml: &str, name: &str) -> Option<String> {
    let mut reader = Reader::from_str(xml);
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) if e.name().as_ref() == b"fmiModelDescription" => {
                let a = e.try_get_attribute(name).unwrap()?;
                return Some(a.unescape_value().unwrap().into_owned());
            }
            Event::Eof => return None,
            _ => {}
        }
    }
}

#[test]
fn every_fmu_documents_every_variable_as_its_model_description_declares_it() {
    for id in FMUS {
        let xml = String::from_utf8(entry(id, "modelDescription.xml")).unwrap();
        let md = ModelDescription::parse(&xml, Path::new("modelDescription.xml")).unwrap();
        let html = String::from_utf8(entry(id, "documentation/index.html")).unwrap();
        let (title, tables) = read_page(&html).unwrap_or_else(|e| panic!("{id}: index.html: {e}"));
        assert!(title.starts_with(id), "{id}: title {title:?}");

        let rows = rows_by_key(&tables, "variables");
        let declared: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
        let listed: Vec<&str> = rows.keys().map(String::as_str).collect();
        let mut sorted = declared.clone();
        sorted.sort_unstable();
        assert_eq!(listed, sorted, "{id}: the page lists other variables than the XML declares");
        for v in &md.variables {
            check_variable(id, v, &rows[&v.name]);
        }

        let categories = rows_by_key(&tables, "log-categories");
        let categories: Vec<&String> = categories.keys().collect();
        let mut declared = md.log_categories.iter().collect::<Vec<_>>();
        declared.sort_unstable();
        assert_eq!(categories, declared, "{id}: log categories");

        let capabilities = rows_by_key(&tables, "capabilities");
        let flag = |name: &str| capabilities[name]["value"] == "true";
        assert_eq!(flag("canGetAndSetFMUstate"), md.co_simulation.can_get_and_set_fmu_state);
        assert_eq!(flag("canSerializeFMUstate"), md.co_simulation.can_serialize_fmu_state);

        let facts = rows_by_key(&tables, "facts");
        assert_eq!(facts["GUID"]["value"], md.guid, "{id}");
        for attribute in ["license", "copyright"] {
            let value = root_attribute(&xml, attribute)
                .unwrap_or_else(|| panic!("{id}: modelDescription.xml has no {attribute}"));
            assert!(!value.is_empty(), "{id}: empty {attribute}");
            assert_eq!(facts[attribute]["value"], value, "{id}: {attribute}");
        }
        assert!(facts["binaries"]["value"].contains("linux64"), "{id}: {:?}", facts["binaries"]);
    }
}

#[test]
fn every_fmu_carries_an_icon() {
    for id in FMUS {
        let data = entry(id, "model.png");
        let decoder = png::Decoder::new(std::io::Cursor::new(data));
        let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{id}: model.png: {e}"));
        let mut pixels = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut pixels).unwrap();
        assert_eq!((info.width, info.height), (128, 128), "{id}");
        let colours: std::collections::HashSet<&[u8]> =
            pixels[..info.buffer_size()].chunks(info.color_type.samples()).collect();
        // A drawing (block, ports, pictogram, smoothed edges), not a flat square.
        assert!(colours.len() > 20, "{id}: model.png has {} colours", colours.len());
    }
}

#[test]
fn the_page_reader_rejects_broken_markup() {
    let page =
        |body: &str| format!("<!DOCTYPE html>\n<html lang=\"en\"><body>{body}</body></html>");
    assert!(read_page(&page("<p>fine</p>")).is_ok());
    assert!(read_page(&page("<p>unclosed")).is_err());
    assert!(read_page(&page("<p>a <b>mismatch</p></b>")).is_err());
    assert!(read_page(&page("<p>bad &nope; escape</p>")).is_err());
    assert!(read_page("<html lang=\"en\"></html>").is_err(), "no doctype");
    assert!(read_page("<!DOCTYPE html>\n<html></html>").is_err(), "no lang");
}
