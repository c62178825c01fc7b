//! The strict pre-scan of a URDF's XML, in one pass without recursion,
//! before the tree is built (the tree builders of `urdf-rs` recurse and
//! would overflow the stack on deep nesting):
//!
//! - at most [`MAX_DEPTH`] levels of nested elements (a real robot
//!   description needs about 5) and [`MAX_ELEMENTS`] elements;
//! - no control character other than tab, line feed and carriage return
//!   (U+0000–U+001F, U+007F–U+009F), anywhere;
//! - well-formed XML, one root element and nothing after it but
//!   whitespace, comments and processing instructions;
//! - every number list of URDF (`xyz`, `rpy`, `size`, `scale`: 3 numbers;
//!   `rgba`, `quat_xyzw`: 4) holds exactly that many numbers separated by
//!   XML whitespace, each a whole token (`0 0 0.1 junk` and `1e 0.05 0` are
//!   refused, where `urdf-rs` drops the tokens it cannot read).
//!
//! Errors are [`Error::Urdf`] with the element `XML` and the problem `line L: what is wrong`.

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

/// Checks `xml` (the text of `file`) as the module header says.
pub fn check_urdf_xml(xml: &str, file: &Option<PathBuf>) -> Result<()> {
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
    let (mut depth, mut elements, mut closed) = (0usize, 0usize, false);
    let mut reader = EventReader::new(xml.as_bytes());
    loop {
        let event = reader.next();
        let line = reader.position().row as usize + 1;
        match event {
            Err(e) => return Err(err(e.position().row as usize + 1, format!("malformed XML: {}", e.msg()))),
            Ok(XmlEvent::EndDocument) => return Ok(()),
            Ok(XmlEvent::StartElement { name, attributes, .. }) => {
                if closed {
                    return Err(err(
                        line,
                        format!("<{}> after the end of the root element: a URDF holds one <robot>", name.local_name),
                    ));
                }
                depth += 1;
                elements += 1;
                if depth > MAX_DEPTH {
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
            }
            Ok(XmlEvent::EndElement { .. }) => {
                depth -= 1;
                closed = depth == 0;
            }
            Ok(_) => {}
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
