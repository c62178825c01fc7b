//! The strict scan of a URDF's XML, in one streaming pass without recursion,
//! before any tree is built (the tree builders of `urdf-rs` recurse and
//! would overflow the stack on deep nesting):
//!
//! - at most [`MAX_DEPTH`] levels of nested elements (a real robot
//!   description needs about 5) and [`MAX_ELEMENTS`] elements;
//! - no control character other than tab, line feed and carriage return
//!   (U+0000–U+001F, U+007F–U+009F), anywhere;
//! - well-formed XML, one root element `<robot>` and nothing after it but
//!   whitespace, comments and processing instructions;
//! - every number list of URDF (`xyz`, `rpy`, `size`, `scale`: 3 numbers;
//!   `rgba`, `quat_xyzw`: 4) holds exactly that many numbers separated by
//!   XML whitespace, each a whole token (`0 0 0.1 junk` and `1e 0.05 0` are
//!   refused, where `urdf-rs` drops the tokens it cannot read).
//!
//! The same pass hands over, one at a time, the parts of the file the dynamics
//! read: each `<link>` with its `<inertial>` only and each `<joint>` whole, as
//! the text of a small element; visuals, collisions, materials, `<gazebo>`,
//! `<transmission>`, comments, text and every element or attribute with a
//! namespace prefix are left out. The caller builds one link or joint from each
//! (`urdf-rs` on a document of one element), so that memory follows the links
//! and joints, never a tree of the whole file (which cost some 300 times its size).
//!
//! Errors are [`Error::Urdf`] with the element `XML` and the problem `line L: what is wrong`.

use std::collections::HashSet;
use std::path::PathBuf;

use xmlrs::common::Position;
use xmlrs::reader::{EventReader, XmlEvent};

use crate::math::error::{Error, Result};

/// Deepest nesting of elements accepted.
pub const MAX_DEPTH: usize = 256;

/// Most elements accepted in one file.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// The URDF attributes that hold a list of numbers, and how many.
const NUMBER_LISTS: [(&str, usize); 6] =
    [("xyz", 3), ("rpy", 3), ("size", 3), ("scale", 3), ("rgba", 4), ("quat_xyzw", 4)];

/// What the scan keeps of a URDF besides the elements it hands over.
#[derive(Debug)]
pub struct Scanned {
    /// The root's start tag, `<robot name="…" …>` (its attributes without a prefix).
    pub root: String,
    /// The links that have an `<inertial>` element (`urdf-rs` reads a missing one as zero mass).
    pub has_inertial: HashSet<String>,
}

/// What an open element is to the scan.
#[derive(Clone, Copy, PartialEq)]
enum Open {
    /// Left out, with everything in it.
    Dropped,
    /// Written out: the root, a link's `<inertial>` and what it holds, a joint and what it holds.
    Kept,
    /// A `<link>`, written out without its children other than `<inertial>`.
    Link,
}

/// Checks `xml` (the text of `file`) as the module header says, and hands each link and
/// joint to `each` with the line it starts on and the root's start tag.
pub fn scan_urdf_xml(
    xml: &str,
    file: &Option<PathBuf>,
    mut each: impl FnMut(usize, &str, &str) -> Result<()>,
) -> Result<Scanned> {
    let err = |line: usize, problem: String| Error::Urdf {
        file: file.clone(),
        element: "XML".into(),
        problem: format!("line {line}: {problem}"),
    };
    for (i, l) in xml.split('\n').enumerate() {
        if let Some(c) = l.chars().find(|&c| c.is_control() && !matches!(c, '\t' | '\r')) {
            return Err(err(
                i + 1,
                format!("holds the control character U+{:04X}, which XML does not allow", c as u32),
            ));
        }
    }
    let (mut elements, mut closed) = (0usize, false);
    let mut open: Vec<(Open, String)> = Vec::new();
    let mut out = Scanned { root: String::new(), has_inertial: HashSet::new() };
    let (mut element, mut element_line) = (String::new(), 0);
    let mut link_name: Option<String> = None;
    let mut reader = EventReader::new(xml.as_bytes());
    loop {
        let event = reader.next();
        let line = reader.position().row as usize + 1;
        match event {
            Err(e) => return Err(err(e.position().row as usize + 1, format!("malformed XML: {}", e.msg()))),
            Ok(XmlEvent::EndDocument) => return Ok(out),
            Ok(XmlEvent::StartElement { name, attributes, .. }) => {
                if closed {
                    return Err(err(
                        line,
                        format!("<{}> after the end of the root element: a URDF holds one <robot>", name.local_name),
                    ));
                }
                elements += 1;
                if open.len() + 1 > MAX_DEPTH {
                    return Err(err(line, format!("elements nested deeper than {MAX_DEPTH} levels")));
                }
                if elements > MAX_ELEMENTS {
                    return Err(err(line, format!("more than {MAX_ELEMENTS} elements")));
                }
                for a in &attributes {
                    let Some(&(_, n)) = NUMBER_LISTS.iter().find(|(k, _)| *k == a.name.local_name) else { continue };
                    number_list(&a.value, n).map_err(|problem| {
                        err(line, format!("<{} {}=\"{}\">: {problem}", name.local_name, a.name.local_name, a.value))
                    })?;
                }
                let local = name.local_name.as_str();
                let plain = name.prefix.is_none();
                let parent = open.last().map(|(o, _)| *o);
                let kind = match (open.len(), parent) {
                    (0, _) if plain && local == "robot" => Open::Kept,
                    (0, _) => return Err(err(line, format!("the root element is <{}>, not <robot>", name))),
                    (1, _) if plain && local == "link" => Open::Link,
                    (1, _) if plain && local == "joint" => Open::Kept,
                    (_, Some(Open::Link)) if plain && local == "inertial" => Open::Kept,
                    (n, Some(Open::Kept)) if n >= 2 && plain => Open::Kept,
                    _ => Open::Dropped,
                };
                if kind == Open::Link {
                    link_name = attributes
                        .iter()
                        .find(|a| a.name.prefix.is_none() && a.name.local_name == "name")
                        .map(|a| a.value.clone());
                }
                if parent == Some(Open::Link) && kind == Open::Kept {
                    out.has_inertial.extend(link_name.clone());
                }
                if open.len() == 1 {
                    element_line = line;
                }
                if kind != Open::Dropped {
                    let text = if open.is_empty() { &mut out.root } else { &mut element };
                    text.push('<');
                    text.push_str(local);
                    for a in attributes.iter().filter(|a| a.name.prefix.is_none()) {
                        text.push(' ');
                        text.push_str(&a.name.local_name);
                        text.push_str("=\"");
                        escape_into(text, &a.value);
                        text.push('"');
                    }
                    text.push('>');
                }
                open.push((kind, if kind == Open::Dropped { String::new() } else { local.to_string() }));
            }
            Ok(XmlEvent::EndElement { .. }) => {
                if let Some((kind, local)) = open.pop() {
                    if kind != Open::Dropped && !open.is_empty() {
                        element.push_str("</");
                        element.push_str(&local);
                        element.push('>');
                        if open.len() == 1 {
                            each(element_line, &out.root, &element)?;
                            element.clear();
                        }
                    }
                }
                closed = open.is_empty();
            }
            Ok(_) => {}
        }
    }
}

/// `value` into `out` as the text of a double-quoted attribute (the characters XML would
/// change or normalise written as references).
fn escape_into(out: &mut String, value: &str) {
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
}

/// Checks that `value` is exactly `n` numbers separated by XML whitespace.
fn number_list(value: &str, n: usize) -> std::result::Result<(), String> {
    let tokens: Vec<&str> = value.split([' ', '\t', '\n', '\r']).filter(|t| !t.is_empty()).collect();
    if let Some(bad) = tokens.iter().find(|t| t.parse::<f64>().is_err()) {
        return Err(format!("`{bad}` is not a number; expected {n} numbers separated by spaces"));
    }
    if tokens.len() != n {
        return Err(format!("expected {n} numbers separated by spaces, found {}", tokens.len()));
    }
    Ok(())
}
