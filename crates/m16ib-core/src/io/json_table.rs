//! The JSON files of per-joint figures (the limits and the drives files): one
//! object whose keys each hold six entries, joint 1 first, each a number or
//! `null` (or, for a key of words such as `reducer_type`, one of its words or
//! `null`); a `comment` key holds any JSON value and is ignored.
//!
//! [`parse_table`] reads such text strictly: the object must be the whole
//! file, every key one of the expected ones and given once (a repeated key
//! would silently replace the first), every array six entries long, every
//! number finite. Errors are [`Error::Parse`] with the line of the offending
//! key or entry; the caller checks each value's domain with the line kept
//! for it ([`Entry::lines`]).

use std::fmt;

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::value::RawValue;

use crate::math::consts::NJ;
use crate::math::error::{Error, Result};

/// One key of the table and its six entries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// The key (one of the expected ones).
    pub key: &'static str,
    /// The line of the key's array.
    pub line: usize,
    /// Joints 1 … 6; `None` for `null`. For a key of words, the word's index in its list.
    pub values: [Option<f64>; NJ],
    /// The line of each entry.
    pub lines: [usize; NJ],
}

impl Entry {
    /// An [`Error::Parse`] about joint `j` (0-based) of this row: "`key`: joint j+1: reason".
    pub fn error(&self, j: usize, reason: impl fmt::Display) -> Error {
        Error::parse(self.lines[j], format!("`{}`: joint {}: {reason}", self.key, j + 1))
    }
}

/// The object's entries in file order, repeated keys included.
struct Entries<'a>(Vec<(String, &'a RawValue)>);

impl<'de> Deserialize<'de> for Entries<'de> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Collect;
        impl<'de> Visitor<'de> for Collect {
            type Value = Entries<'de>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a JSON object {\"key\": [six values], …}")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(entry) = map.next_entry::<String, &'de RawValue>()? {
                    out.push(entry);
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(Collect)
    }
}

/// 1-based line of byte `offset` of `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count()
}

/// Byte offset of `part` within `whole` (`part` is a sub-slice of it).
fn offset_in(whole: &str, part: &str) -> usize {
    (part.as_ptr() as usize).saturating_sub(whole.as_ptr() as usize)
}

/// serde_json's message without its " at line L column C" suffix, with the column.
fn json_message(e: &serde_json::Error) -> String {
    let s = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let msg = s.strip_suffix(&suffix).unwrap_or(&s);
    if e.column() > 0 {
        format!("{msg} (column {})", e.column())
    } else {
        msg.to_string()
    }
}

/// The keys of the JSON object that is the whole of `text` (a `what` file), each with its
/// raw value and the line the value starts on, in file order, repeated keys included.
pub fn object_entries<'a>(text: &'a str, what: &str) -> Result<Vec<(String, &'a RawValue, usize)>> {
    let entries: Entries = serde_json::from_str(text)
        .map_err(|e| Error::parse(e.line().max(1), format!("not a {what} file: {}", json_message(&e))))?;
    Ok(entries.0.into_iter().map(|(key, raw)| (key, raw, line_of(text, offset_in(text, raw.get())))).collect())
}

/// The rows of a `what` file (see the module doc) whose keys are `keys`, in file order.
///
/// ```
/// use m16ib_core::io::json_table::parse_table;
/// let rows = parse_table("{\"a\": [1, 2, 3, null, 5, 6]}", "test", &["a", "b"]).unwrap();
/// assert_eq!(rows[0].values[3], None);
/// assert!(parse_table("{\"a\": [1, 2, 3, 4, 5, 6], \"a\": [1, 2, 3, 4, 5, 6]}", "test", &["a"]).is_err());
/// ```
pub fn parse_table(text: &str, what: &str, keys: &[&'static str]) -> Result<Vec<Entry>> {
    parse_table_with_words(text, what, keys, &[])
}

/// [`parse_table`] where the keys listed in `words` hold words instead of numbers: each
/// entry one of the key's words (a JSON string) or `null`, read as the word's index.
///
/// ```
/// use m16ib_core::io::json_table::parse_table_with_words;
/// let words: &[(&str, &[&str])] = &[("kind", &["rv", "harmonic"])];
/// let rows = parse_table_with_words(r#"{"kind": ["rv", "rv", "harmonic", null, "rv", "rv"]}"#, "test", &["kind"], words).unwrap();
/// assert_eq!(rows[0].values[2..4], [Some(1.0), None]);
/// let e = parse_table_with_words(r#"{"kind": ["rv", "rv", "cyclo", null, "rv", "rv"]}"#, "test", &["kind"], words);
/// assert!(e.unwrap_err().to_string().contains("joint 3"));
/// ```
pub fn parse_table_with_words(
    text: &str,
    what: &str,
    keys: &[&'static str],
    words: &[(&str, &[&str])],
) -> Result<Vec<Entry>> {
    let mut rows: Vec<Entry> = Vec::new();
    let mut comment_seen = false;
    for (key, raw, line) in object_entries(text, what)? {
        if key == "comment" {
            if comment_seen {
                return Err(Error::parse(line, "the key `comment` is given twice"));
            }
            comment_seen = true;
            continue;
        }
        let Some(&name) = keys.iter().find(|k| **k == key) else {
            return Err(Error::parse(
                line,
                format!("unknown key `{key}`; the keys are `comment`, `{}`", keys.join("`, `")),
            ));
        };
        if let Some(first) = rows.iter().find(|r| r.key == name) {
            return Err(Error::parse(
                line,
                format!("the key `{name}` is given twice (first on line {}); give each key once", first.line),
            ));
        }
        let bad = |line, what: String| Error::parse(line, format!("`{name}`: {what}"));
        let items: Vec<&RawValue> = serde_json::from_str(raw.get())
            .map_err(|_| bad(line, format!("expected an array of {NJ} numbers or null, found `{}`", raw.get())))?;
        if items.len() != NJ {
            return Err(bad(line, format!("expected {NJ} entries (joints 1…6), found {}", items.len())));
        }
        let mut row = Entry { key: name, line, values: [None; NJ], lines: [line; NJ] };
        let choices = words.iter().find(|(k, _)| *k == name).map(|(_, w)| *w);
        for (j, item) in items.iter().enumerate() {
            let s = item.get();
            row.lines[j] = line_of(text, offset_in(text, s));
            if s == "null" {
                continue;
            }
            if let Some(choices) = choices {
                let word: Option<String> = serde_json::from_str(s).ok();
                match word.and_then(|w| choices.iter().position(|c| *c == w)) {
                    Some(k) => row.values[j] = Some(k as f64),
                    None => {
                        return Err(row
                            .error(j, format!("expected one of \"{}\" or null, found `{s}`", choices.join("\", \""))))
                    }
                }
                continue;
            }
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => row.values[j] = Some(x),
                _ => return Err(row.error(j, format!("expected a finite number or null, found `{s}`"))),
            }
        }
        rows.push(row);
    }
    Ok(rows)
}
