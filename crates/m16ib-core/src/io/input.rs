//! Bounded reads of input text files (`.trj`, CSV, limits, URDF and any
//! other file m16ib reads) and the line walk their strict parsers share.
//!
//! Every file goes through [`read_bounded`] with the bound of its kind:
//!
//! | kind | bound | why |
//! |---|---|---|
//! | `.trj`, CSV ([`MAX_FILE_BYTES`]) | 1 GiB | [`crate::math::consts::MAX_POINTS`] rows of a `.trj` take about 0.8 GB |
//! | URDF ([`MAX_URDF_BYTES`]) | 4 MiB | real robot descriptions hold < 1 MB (meshes are separate files); parsing one costs about 95 bytes of memory per byte (4 MB: 0.37 GB, 3.6 s) |
//! | settings: the limits and drives files ([`MAX_SETTINGS_BYTES`]) | 1 MiB | a few keys of six numbers |
//!
//! A file larger than its bound is refused ([`Error::FileTooLarge`]) before
//! anything is read when its size is known, and the read itself stops one
//! byte past the bound (a special file such as `/dev/zero`, or a file growing
//! while it is read, is refused too). Text must be UTF-8; the error names the
//! line of the first invalid byte.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::math::error::{Error, Result};

/// Largest trajectory file (`.trj`, CSV) accepted: 1 GiB.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Largest URDF accepted: 4 MiB.
pub const MAX_URDF_BYTES: u64 = 4 << 20;

/// Largest settings file (the limits and drives files) accepted: 1 MiB.
pub const MAX_SETTINGS_BYTES: u64 = 1 << 20;

/// The whole text of the trajectory file `path`, at most [`MAX_FILE_BYTES`] long.
pub fn read_text(path: &Path) -> Result<String> {
    read_bounded(path, MAX_FILE_BYTES)
}

/// The whole text of `path`, at most `max_bytes` long: [`Error::Io`] when it
/// cannot be read, [`Error::FileTooLarge`] beyond the bound, [`Error::Parse`]
/// naming the line of the first byte that is not UTF-8. The one way m16ib
/// reads an input file.
pub fn read_bounded(path: &Path, max_bytes: u64) -> Result<String> {
    let io = |source| Error::Io { action: "read", path: path.to_path_buf(), source };
    let too_big = || Error::FileTooLarge { path: path.to_path_buf(), limit: max_bytes };
    refuse_special(path)?;
    let file = File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    if len > max_bytes {
        return Err(too_big());
    }
    // Capacity from the file system's length, itself bounded above; never from the content.
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(max_bytes + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big());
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

/// Refuses a FIFO, socket or device where a file is read (opening a FIFO would wait for a
/// writer forever); a folder is left to the read, which names it.
pub fn refuse_special(path: &Path) -> Result<()> {
    let Ok(meta) = std::fs::metadata(path) else { return Ok(()) }; // the open names what is missing
    if meta.is_file() || meta.is_dir() {
        return Ok(());
    }
    Err(Error::Io {
        action: "read",
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file (a FIFO, socket or device)"),
    })
}

/// The lines of `text` with their 1-based numbers, each without its trailing
/// spaces, tabs and `\r` (CRLF files read as LF ones), and without the blank
/// lines that end the file (a final newline, blank lines). Blank lines before
/// the last non-blank one are kept: the parsers refuse them.
pub fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let end = text.trim_end_matches([' ', '\t', '\r', '\n']).len();
    let body = &text[..end];
    body.split('\n').enumerate().filter(move |_| end > 0).map(|(i, l)| (i + 1, l.trim_end_matches([' ', '\t', '\r'])))
}

/// The fields of `line` separated by runs of spaces and tabs, the only
/// separators the text formats allow: any other whitespace (no-break space
/// U+00A0, ideographic space U+3000, vertical tab, form feed, …) or control
/// character in the line is refused, naming it.
pub fn fields(line: &str) -> std::result::Result<impl Iterator<Item = &str>, String> {
    check_chars(line)?;
    Ok(line.split([' ', '\t']).filter(|f| !f.is_empty()))
}

/// Refuses a character of `line` that is whitespace other than a space or a
/// tab, or a control character (see [`fields`]).
pub fn check_chars(line: &str) -> std::result::Result<(), String> {
    match line.chars().position(|c| (c.is_whitespace() || c.is_control()) && c != ' ' && c != '\t') {
        None => Ok(()),
        Some(at) => {
            let c = line.chars().nth(at).unwrap_or_default();
            Err(format!(
                "character {} is U+{:04X}, not allowed here: fields are separated by spaces and tabs only",
                at + 1,
                c as u32
            ))
        }
    }
}

/// Parses one field as a finite f64; `what` names the field in the message.
pub fn finite(field: &str, what: impl FnOnce() -> String) -> std::result::Result<f64, String> {
    match field.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => Err(format!("{} is {x}, not a finite number", what())),
        Err(_) => Err(format!("{} `{field}` is not a number", what())),
    }
}
