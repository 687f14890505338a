//! The PLY header: the format line and the elements with their properties.
//! A line of another keyword (`Created by …`, as old Blender exporters
//! wrote) is skipped and counted, a repair that `--strict` refuses.

use super::{Fail, fail_at};
use crate::import::{Location, Tally};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

pub(super) const SCALARS: &[(&str, Scalar)] = &[
    ("char", Scalar::I8),
    ("int8", Scalar::I8),
    ("uchar", Scalar::U8),
    ("uint8", Scalar::U8),
    ("short", Scalar::I16),
    ("int16", Scalar::I16),
    ("ushort", Scalar::U16),
    ("uint16", Scalar::U16),
    ("int", Scalar::I32),
    ("int32", Scalar::I32),
    ("uint", Scalar::U32),
    ("uint32", Scalar::U32),
    ("float", Scalar::F32),
    ("float32", Scalar::F32),
    ("double", Scalar::F64),
    ("float64", Scalar::F64),
];

impl Scalar {
    pub(super) fn parse(s: &str) -> Option<Self> {
        SCALARS.iter().find(|(n, _)| *n == s).map(|&(_, t)| t)
    }

    pub(super) fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    pub(super) fn is_int(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }
}

#[derive(Clone, Debug)]
pub(super) enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
pub(super) struct Property {
    pub name: String,
    pub kind: Kind,
    pub line: usize,
}

#[derive(Clone, Debug)]
pub(super) struct Element {
    pub name: String,
    pub count: u64,
    pub props: Vec<Property>,
    pub line: usize,
}

impl Element {
    /// Fewest bytes one instance can take (binary), for capping allocations.
    pub(super) fn min_size(&self) -> usize {
        let each = self.props.iter().map(|p| match p.kind {
            Kind::Scalar(s) => s.size(),
            Kind::List { count, .. } => count.size(),
        });
        each.sum::<usize>().max(1)
    }

    pub(super) fn scalar(&self, name: &str) -> Option<usize> {
        self.props.iter().position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

pub(super) struct Header {
    pub format: Format,
    pub elements: Vec<Element>,
    /// Byte offset of the first byte after `end_header`'s newline.
    pub body_start: usize,
    /// Line number of the body's first line.
    pub body_line: usize,
    pub end_line: usize,
    /// Lines of unknown keywords, skipped, and the first one's text.
    pub unknown: Tally,
    pub first_unknown: String,
}

/// Splits off the next line (without `\n` or `\r`), or `None` at the end.
pub(super) fn next_line(bytes: &[u8], pos: &mut usize) -> Option<(usize, usize)> {
    if *pos >= bytes.len() {
        return None;
    }
    let start = *pos;
    let end = bytes[start..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| start + i);
    *pos = if end < bytes.len() { end + 1 } else { end };
    let text_end = if end > start && bytes[end - 1] == b'\r' { end - 1 } else { end };
    Some((start, text_end))
}

pub(super) fn header(bytes: &[u8]) -> Result<Header, Fail> {
    let mut pos = 0;
    let mut line = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let (mut unknown, mut first_unknown) = (Tally::default(), String::new());
    loop {
        let Some((start, end)) = next_line(bytes, &mut pos) else {
            let what = if line == 0 { "the file is empty" } else { "the header has no `end_header` line" };
            return Err(fail_at(Location::Line(line.max(1)), format!("{what}: not a complete PLY file (truncated?)")));
        };
        line += 1;
        let Ok(text) = std::str::from_utf8(&bytes[start..end]) else {
            return Err(fail_at(Location::Line(line), "the PLY header must be ASCII text"));
        };
        let mut words = text.split_ascii_whitespace();
        let Some(key) = words.next() else {
            if line == 1 {
                return Err(fail_at(Location::Line(1), "not a PLY file: the first line must be `ply`"));
            }
            continue;
        };
        if line == 1 {
            if key != "ply" || words.next().is_some() {
                return Err(fail_at(Location::Line(1), "not a PLY file: the first line must be `ply`"));
            }
            continue;
        }
        let at = Location::Line(line);
        match key {
            "comment" | "obj_info" => {}
            "format" => {
                let f = match words.next() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLe,
                    Some("binary_big_endian") => Format::BinaryBe,
                    other => {
                        return Err(fail_at(
                            at,
                            format!(
                                "unknown PLY format `{}`: expected `ascii`, `binary_little_endian` or \
                                 `binary_big_endian`",
                                other.unwrap_or("")
                            ),
                        ));
                    }
                };
                match words.next() {
                    Some("1.0" | "1") => {}
                    v => {
                        return Err(fail_at(
                            at,
                            format!("unsupported PLY version `{}`: only 1.0 exists", v.unwrap_or("")),
                        ));
                    }
                }
                format = Some(f);
            }
            "element" => {
                let (Some(name), Some(count)) = (words.next(), words.next()) else {
                    return Err(fail_at(at, "an `element` line needs a name and a count: `element vertex 8`"));
                };
                let Ok(count) = count.parse::<u64>() else {
                    return Err(fail_at(
                        at,
                        format!("the count of element `{name}` must be an integer >= 0, found `{count}`"),
                    ));
                };
                if elements.iter().any(|e| e.name == name) {
                    return Err(fail_at(at, format!("element `{name}` is declared twice")));
                }
                elements.push(Element { name: name.to_owned(), count, props: Vec::new(), line });
            }
            "property" => {
                let Some(el) = elements.last_mut() else {
                    return Err(fail_at(at, "a `property` line before any `element` line"));
                };
                let ty = words.next().unwrap_or("");
                let kind = if ty == "list" {
                    let (count, item) = (words.next().unwrap_or(""), words.next().unwrap_or(""));
                    let count = scalar_type(count, &at)?;
                    if !count.is_int() {
                        return Err(fail_at(
                            at,
                            format!("the count type of a list must be an integer type, found `{}`", type_name(count)),
                        ));
                    }
                    Kind::List { count, item: scalar_type(item, &at)? }
                } else {
                    Kind::Scalar(scalar_type(ty, &at)?)
                };
                let Some(name) = words.next() else {
                    return Err(fail_at(at, "the property has no name"));
                };
                if el.props.iter().any(|p| p.name == name) {
                    return Err(fail_at(at, format!("property `{name}` of element `{}` is declared twice", el.name)));
                }
                el.props.push(Property { name: name.to_owned(), kind, line });
            }
            "end_header" => break,
            other => {
                if unknown.count == 0 {
                    first_unknown = text.trim().chars().take(60).collect();
                }
                unknown.add(line, Some(other));
            }
        }
    }
    let end_at = Location::Line(line);
    let Some(format) = format else {
        return Err(fail_at(end_at, "the header has no `format` line"));
    };
    // A file that stops right after `end_header`, without its newline, has no line after it.
    let body_line = if bytes[..pos].ends_with(b"\n") { line + 1 } else { line };
    Ok(Header { format, elements, body_start: pos, body_line, end_line: line, unknown, first_unknown })
}

pub(super) fn type_name(t: Scalar) -> &'static str {
    SCALARS.iter().find(|(_, s)| *s == t).map_or("?", |(n, _)| n)
}

fn scalar_type(s: &str, at: &Location) -> Result<Scalar, Fail> {
    Scalar::parse(s).ok_or_else(|| {
        fail_at(
            at.clone(),
            format!(
                "unknown property type `{s}`: expected char, uchar, short, ushort, int, uint, float or double \
                 (or int8 … float64)"
            ),
        )
    })
}
