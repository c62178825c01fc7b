//! Bounded reads of input text files (`.trj`, CSV, limits) and the line
//! walk their strict parsers share.
//!
//! A file larger than [`MAX_FILE_BYTES`] is refused before anything is read,
//! and the read itself stops one byte past the bound (a file growing while
//! it is read is refused too). Text must be UTF-8; the error names the line
//! of the first invalid byte.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// Largest input file accepted (1 GiB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The whole text of `path`, at most [`MAX_FILE_BYTES`] long.
pub fn read_text(path: &Path) -> Result<String> {
    let io = |source| Error::Io { action: "read", path: path.to_path_buf(), source };
    let too_big = |len: u64| {
        io(std::io::Error::other(format!(
            "the file holds {len} bytes, more than the {MAX_FILE_BYTES} (1 GiB) accepted"
        )))
    };
    let file = File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    if len > MAX_FILE_BYTES {
        return Err(too_big(len));
    }
    // Capacity from the file system's length, itself bounded above; never from the content.
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
        Error::parse(
            line,
            format!("not UTF-8 text (invalid byte 0x{:02x})", e.as_bytes().get(at).copied().unwrap_or(0)),
        )
        .in_file(path)
    })
}

/// The lines of `text` with their 1-based numbers, without the trailing
/// whitespace-only lines that end the file (a final newline, blank lines).
/// Blank lines before the last non-blank one are kept: the parsers refuse them.
pub fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let end = text.trim_end().len();
    let body = &text[..end];
    body.split('\n').enumerate().filter(move |_| end > 0).map(|(i, l)| (i + 1, l))
}

/// Parses one field as a finite f64; `what` names the field in the message.
pub fn finite(field: &str, what: impl FnOnce() -> String) -> std::result::Result<f64, String> {
    match field.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => Err(format!("{} is {x}, not a finite number", what())),
        Err(_) => Err(format!("{} `{field}` is not a number", what())),
    }
}
