//! A small element tree over quick-xml's reader: FMI 3.0 puts each variable type in an element
//! of its own name (`<Float64>`, `<Int8>`, …) in document order, with `<Dimension>` and `<Start>`
//! children, which a tree walks more plainly than serde's mapping does. Errors carry the line
//! and column of the fault.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::import::model_description::line_column;

/// One element: its name, attributes in document order, children, and the 1-based line it
/// starts on (for messages).
#[derive(Debug, Clone, Default)]
pub struct Node {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Node>,
    pub line: usize,
}

impl Node {
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }

    /// The first child named `name`.
    pub fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }

    /// The children named `name`, in document order.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// A syntax error: 1-based line and column (in characters) and the reader's message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyntaxError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

/// The root element of `xml` (a leading byte-order mark is skipped).
pub fn parse(xml: &str) -> Result<Node, SyntaxError> {
    let xml = xml.strip_prefix('\u{feff}').unwrap_or(xml);
    let error = |pos: u64, message: String| {
        let (line, column) = line_column(xml, usize::try_from(pos).unwrap_or(usize::MAX));
        SyntaxError { line, column, message }
    };
    let mut reader = Reader::from_str(xml);
    let mut lines = Lines::default();
    let mut open: Vec<Node> = Vec::new();
    let mut root: Option<Node> = None;
    loop {
        let start = reader.buffer_position();
        let event =
            reader.read_event().map_err(|e| error(reader.error_position(), e.to_string()))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let node = element(e, &reader, lines.at(xml, start as usize))
                    .map_err(|m| error(start, m))?;
                if open.is_empty() && root.is_some() {
                    return Err(error(
                        start,
                        format!("element <{}> after the root element", node.name),
                    ));
                }
                if matches!(event, Event::Start(_)) {
                    open.push(node);
                } else {
                    attach(&mut open, &mut root, node);
                }
            }
            Event::End(_) => {
                // quick-xml checks that the end tag matches.
                if let Some(node) = open.pop() {
                    attach(&mut open, &mut root, node);
                }
            }
            Event::Text(ref t) if open.is_empty() && !t.iter().all(u8::is_ascii_whitespace) => {
                return Err(error(start, "text outside the root element".into()));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(node) = open.last() {
        return Err(SyntaxError {
            line: node.line,
            column: 1,
            message: format!(
                "element <{}> is not closed before the end of the document",
                node.name
            ),
        });
    }
    root.ok_or_else(|| error(0, "no root element (empty document?)".into()))
}

/// The line of a position, counted on from the previous position asked for: the elements come
/// in document order, so the document is scanned once (`line_column` from its start for every
/// element was quadratic: a third of opening an FMI 3.0 FMU).
#[derive(Debug)]
struct Lines {
    pos: usize,
    line: usize,
}

impl Default for Lines {
    fn default() -> Self {
        Lines { pos: 0, line: 1 }
    }
}

impl Lines {
    /// `line_column(xml, pos).0`.
    fn at(&mut self, xml: &str, pos: usize) -> usize {
        let pos = pos.min(xml.len());
        if pos < self.pos {
            *self = Lines::default();
        }
        self.line += xml.as_bytes()[self.pos..pos].iter().filter(|&&b| b == b'\n').count();
        self.pos = pos;
        self.line
    }
}

fn attach(open: &mut [Node], root: &mut Option<Node>, node: Node) {
    match open.last_mut() {
        Some(parent) => parent.children.push(node),
        None => *root = Some(node),
    }
}

fn element(e: &BytesStart<'_>, reader: &Reader<&[u8]>, line: usize) -> Result<Node, String> {
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("in <{name}>: {err}"))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .decode_and_unescape_value(reader.decoder())
            .map_err(|err| format!("in <{name}>: {err}"))?
            .into_owned();
        attrs.push((key, value));
    }
    Ok(Node { name, attrs, children: Vec::new(), line })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_counted_on_equal_lines_counted_from_the_start() {
        let xml = "<a>\n\n <b/>\n<c>\u{e9}\n</c></a>\n";
        let mut lines = Lines::default();
        for pos in (0..=xml.len() + 2).chain([3, 0, 9]) {
            assert_eq!(lines.at(xml, pos), line_column(xml, pos).0, "position {pos}");
        }
    }

    #[test]
    fn a_tree_with_attributes_children_and_lines() {
        let root = parse("<a x=\"1 &amp; 2\">\n <b/>\n <c y='z'><b/></c>\n</a>").unwrap();
        assert_eq!((root.name.as_str(), root.attr("x"), root.line), ("a", Some("1 & 2"), 1));
        assert_eq!(root.children.len(), 2);
        assert_eq!(root.child("c").unwrap().line, 3);
        assert_eq!(root.child("c").unwrap().children_named("b").count(), 1);
    }

    #[test]
    fn syntax_errors_have_positions() {
        let e = parse("<a>\n<b></c></a>").unwrap_err();
        assert_eq!(e.line, 2, "{e:?}");
        let e = parse("<a>\n<b>").unwrap_err();
        assert!(e.message.contains("not closed"), "{e:?}");
        assert!(parse("").is_err());
        assert!(parse("<a/><b/>").unwrap_err().message.contains("after the root"));
    }
}
