//! PLY (the Stanford polygon format): ASCII and binary in either byte order.
//!
//! Our own reader over the file's bytes, without a per-line allocation, so the
//! 34 MB ASCII Stanford dragon parses in a fraction of a second. What it takes:
//!
//! - `element vertex N` with scalar properties `x`, `y`, `z` of any type, and
//!   optionally `nx ny nz` and a uv pair (`u v`, `s t`, `texture_u texture_v`
//!   or `texture_s texture_t`);
//! - `element face N` with `property list <count type> <index type>
//!   vertex_indices` (or `vertex_index`); polygons are fan-triangulated in file
//!   order, `(v0, v1, v2), (v0, v2, v3), …`; faces of fewer than 3 vertices are
//!   dropped with a warning; degenerate triangles are kept, so a triangle's
//!   position in [`MeshData::triangles`] is its primitive id;
//! - every other element and property is skipped by its declared type.
//!
//! ASCII numbers are parsed straight to `f32` with correct rounding
//! (`str::parse::<f32>`), `double` values are rounded with `as f32`. In ASCII
//! each element instance is one line, so a wrong count in the header shows up
//! at the line where the data stops matching it. Errors give the line (ASCII
//! and the header) or the byte offset (binary body).

use super::{ImportError, ImportedScene, Instance, Location, MeshData};
use std::path::Path;

/// Reads a PLY file into one mesh with one identity instance.
pub fn read_ply(path: &Path) -> Result<ImportedScene, ImportError> {
    super::read_mesh(path, &super::ReadOptions::default())
}

/// Parses PLY data; `file` names it in errors and gives the mesh its name.
pub fn parse_ply(bytes: &[u8], file: &Path) -> Result<ImportedScene, ImportError> {
    let fail = |f: Fail| ImportError { file: file.to_owned(), location: f.at, message: f.msg };
    let header = header(bytes).map_err(fail)?;
    let body = &bytes[header.body_start..];
    let mut out = match header.format {
        Format::Ascii => read_body(&header, &mut Ascii { bytes: body, pos: 0, line: header.body_line }),
        Format::BinaryLe => {
            read_body(&header, &mut Binary::<false> { bytes: body, pos: 0, last: 0, base: header.body_start })
        }
        Format::BinaryBe => {
            read_body(&header, &mut Binary::<true> { bytes: body, pos: 0, last: 0, base: header.body_start })
        }
    }
    .map_err(fail)?;
    out.mesh.name = super::stem(file);
    Ok(ImportedScene {
        meshes: vec![out.mesh],
        materials: Vec::new(),
        instances: vec![Instance { mesh: 0, matrix: super::IDENTITY, name: super::stem(file) }],
        warnings: out.warnings,
        files: Vec::new(),
    })
}

/// An error before it is tied to the file.
struct Fail {
    at: Location,
    msg: String,
}

fn fail_at(at: Location, msg: impl Into<String>) -> Fail {
    Fail { at, msg: msg.into() }
}

// ---------------------------------------------------------------- header

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

const SCALARS: &[(&str, Scalar)] = &[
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
    fn parse(s: &str) -> Option<Self> {
        SCALARS.iter().find(|(n, _)| *n == s).map(|&(_, t)| t)
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    fn is_int(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }
}

#[derive(Clone, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Kind,
    line: usize,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    line: usize,
}

impl Element {
    /// Fewest bytes one instance can take (binary), for capping allocations.
    fn min_size(&self) -> usize {
        let each = self.props.iter().map(|p| match p.kind {
            Kind::Scalar(s) => s.size(),
            Kind::List { count, .. } => count.size(),
        });
        each.sum::<usize>().max(1)
    }

    fn scalar(&self, name: &str) -> Option<usize> {
        self.props.iter().position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

struct Header {
    format: Format,
    elements: Vec<Element>,
    /// Byte offset of the first byte after `end_header`'s newline.
    body_start: usize,
    /// Line number of the body's first line.
    body_line: usize,
    end_line: usize,
}

/// Splits off the next line (without `\n` or `\r`), or `None` at the end.
fn next_line(bytes: &[u8], pos: &mut usize) -> Option<(usize, usize)> {
    if *pos >= bytes.len() {
        return None;
    }
    let start = *pos;
    let end = bytes[start..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| start + i);
    *pos = if end < bytes.len() { end + 1 } else { end };
    let text_end = if end > start && bytes[end - 1] == b'\r' { end - 1 } else { end };
    Some((start, text_end))
}

fn header(bytes: &[u8]) -> Result<Header, Fail> {
    let mut pos = 0;
    let mut line = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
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
                return Err(fail_at(
                    at,
                    format!(
                        "unexpected `{other}` in the PLY header: expected `format`, `element`, `property`, \
                         `comment`, `obj_info` or `end_header`"
                    ),
                ));
            }
        }
    }
    let end_at = Location::Line(line);
    let Some(format) = format else {
        return Err(fail_at(end_at, "the header has no `format` line"));
    };
    // A file that stops right after `end_header`, without its newline, has no line after it.
    let body_line = if bytes[..pos].ends_with(b"\n") { line + 1 } else { line };
    Ok(Header { format, elements, body_start: pos, body_line, end_line: line })
}

fn type_name(t: Scalar) -> &'static str {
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

// ---------------------------------------------------------------- body sources

/// Why a value could not be read.
enum Why {
    /// The data ends (binary) or the line ends (ASCII) before the value.
    End,
    /// Text that is not a number of the declared type.
    Malformed(String),
}

/// The body, value by value.
trait Source {
    /// Moves to the next element instance; false when the data has ended.
    fn start(&mut self) -> bool;
    /// A value of type `t` as `f32` (ASCII floats correctly rounded).
    fn float(&mut self, t: Scalar) -> Result<f32, Why>;
    /// A value of integer type `t`.
    fn int(&mut self, t: Scalar) -> Result<i64, Why>;
    /// Skips one value of type `t`.
    fn skip(&mut self, t: Scalar) -> Result<(), Why>;
    /// Ends the element instance; `Err` with the surplus text when an ASCII
    /// line holds more values than the element declares.
    fn finish(&mut self) -> Result<(), String>;
    /// Where the last value read (or the next, after `start`) is.
    fn here(&self) -> Location;
    /// Where the data ended.
    fn end_location(&self) -> Location;
    /// Bytes that could hold the rest of the data, for capping allocations.
    fn remaining(&self) -> usize;
    /// Bytes per element instance at least, given its binary minimum.
    fn min_size(&self, binary: usize) -> usize;
    /// A description of data after the last element, if any.
    fn trailing(&mut self) -> Option<String>;
}

struct Ascii<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl Ascii<'_> {
    fn token(&mut self) -> Option<&[u8]> {
        let b = self.bytes;
        while self.pos < b.len() && matches!(b[self.pos], b' ' | b'\t' | b'\r') {
            self.pos += 1;
        }
        if self.pos >= b.len() || b[self.pos] == b'\n' {
            return None;
        }
        let start = self.pos;
        while self.pos < b.len() && !matches!(b[self.pos], b' ' | b'\t' | b'\r' | b'\n') {
            self.pos += 1;
        }
        Some(&b[start..self.pos])
    }
}

fn text(tok: &[u8]) -> String {
    String::from_utf8_lossy(tok).into_owned()
}

/// A decimal integer with an optional sign, by hand: the hot loop of ASCII faces.
fn parse_int(tok: &[u8]) -> Option<i64> {
    let (neg, digits) = match tok.first()? {
        b'-' => (true, &tok[1..]),
        b'+' => (false, &tok[1..]),
        _ => (false, tok),
    };
    if digits.is_empty() || digits.len() > 18 {
        // 18 digits always fit; longer is refused rather than checked.
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + i64::from(d - b'0');
    }
    Some(if neg { -v } else { v })
}

impl Source for Ascii<'_> {
    fn start(&mut self) -> bool {
        // Skip blank lines.
        let b = self.bytes;
        let mut p = self.pos;
        let mut line = self.line;
        loop {
            while p < b.len() && matches!(b[p], b' ' | b'\t' | b'\r') {
                p += 1;
            }
            if p < b.len() && b[p] == b'\n' {
                p += 1;
                line += 1;
                continue;
            }
            break;
        }
        self.pos = p;
        self.line = line;
        p < b.len()
    }

    fn float(&mut self, t: Scalar) -> Result<f32, Why> {
        let tok = self.token().ok_or(Why::End)?;
        let s = std::str::from_utf8(tok).map_err(|_| Why::Malformed(text(tok)))?;
        let v = match t {
            Scalar::F32 => s.parse::<f32>().ok(),
            Scalar::F64 => s.parse::<f64>().ok().map(|v| v as f32),
            _ => parse_int(tok).map(|v| v as f32),
        };
        v.ok_or_else(|| Why::Malformed(s.to_owned()))
    }

    fn int(&mut self, _t: Scalar) -> Result<i64, Why> {
        let tok = self.token().ok_or(Why::End)?;
        parse_int(tok).ok_or_else(|| Why::Malformed(text(tok)))
    }

    fn skip(&mut self, _t: Scalar) -> Result<(), Why> {
        self.token().map(|_| ()).ok_or(Why::End)
    }

    fn finish(&mut self) -> Result<(), String> {
        if let Some(tok) = self.token() {
            let extra = text(tok);
            return Err(extra);
        }
        if self.pos < self.bytes.len() {
            self.pos += 1; // the newline
            self.line += 1;
        }
        Ok(())
    }

    fn here(&self) -> Location {
        Location::Line(self.line)
    }

    fn end_location(&self) -> Location {
        Location::Line(self.line)
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn min_size(&self, _binary: usize) -> usize {
        2 // one digit and a newline
    }

    fn trailing(&mut self) -> Option<String> {
        self.start().then(|| format!("ignored text after the last element, from line {}", self.line))
    }
}

/// A binary body; `BE` selects big-endian. Offsets in errors count from the
/// start of the file (`base` is the header's length).
struct Binary<'a, const BE: bool> {
    bytes: &'a [u8],
    pos: usize,
    last: usize,
    base: usize,
}

impl<const BE: bool> Binary<'_, BE> {
    #[inline(always)]
    fn take<const N: usize>(&mut self) -> Result<[u8; N], Why> {
        self.last = self.pos;
        let Some(b) = self.bytes.get(self.pos..self.pos + N) else {
            return Err(Why::End);
        };
        self.pos += N;
        let mut a: [u8; N] = b.try_into().expect("N bytes");
        if BE {
            a.reverse();
        }
        Ok(a)
    }

    #[inline(always)]
    fn value(&mut self, t: Scalar) -> Result<f64, Why> {
        Ok(match t {
            Scalar::I8 => f64::from(i8::from_le_bytes(self.take()?)),
            Scalar::U8 => f64::from(u8::from_le_bytes(self.take()?)),
            Scalar::I16 => f64::from(i16::from_le_bytes(self.take()?)),
            Scalar::U16 => f64::from(u16::from_le_bytes(self.take()?)),
            Scalar::I32 => f64::from(i32::from_le_bytes(self.take()?)),
            Scalar::U32 => f64::from(u32::from_le_bytes(self.take()?)),
            Scalar::F32 => f64::from(f32::from_le_bytes(self.take()?)),
            Scalar::F64 => f64::from_le_bytes(self.take()?),
        })
    }
}

impl<const BE: bool> Source for Binary<'_, BE> {
    fn start(&mut self) -> bool {
        self.last = self.pos;
        self.pos < self.bytes.len()
    }

    #[inline]
    fn float(&mut self, t: Scalar) -> Result<f32, Why> {
        match t {
            Scalar::F32 => Ok(f32::from_le_bytes(self.take()?)),
            _ => self.value(t).map(|v| v as f32),
        }
    }

    #[inline]
    fn int(&mut self, t: Scalar) -> Result<i64, Why> {
        Ok(match t {
            Scalar::I8 => i64::from(i8::from_le_bytes(self.take()?)),
            Scalar::U8 => i64::from(u8::from_le_bytes(self.take()?)),
            Scalar::I16 => i64::from(i16::from_le_bytes(self.take()?)),
            Scalar::U16 => i64::from(u16::from_le_bytes(self.take()?)),
            Scalar::I32 => i64::from(i32::from_le_bytes(self.take()?)),
            Scalar::U32 => i64::from(u32::from_le_bytes(self.take()?)),
            // The header refuses float counts and indices; a float read as an
            // integer elsewhere is truncated.
            Scalar::F32 | Scalar::F64 => self.value(t)? as i64,
        })
    }

    fn skip(&mut self, t: Scalar) -> Result<(), Why> {
        self.last = self.pos;
        if self.bytes.len() - self.pos < t.size() {
            return Err(Why::End);
        }
        self.pos += t.size();
        Ok(())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn here(&self) -> Location {
        Location::Byte((self.base + self.last) as u64)
    }

    fn end_location(&self) -> Location {
        Location::Byte((self.base + self.bytes.len()) as u64)
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn min_size(&self, binary: usize) -> usize {
        binary
    }

    fn trailing(&mut self) -> Option<String> {
        let n = self.bytes.len() - self.pos;
        (n > 0).then(|| format!("ignored {n} bytes after the last element"))
    }
}

// ---------------------------------------------------------------- body

/// What a property of the vertex or face element is used for.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Position(usize),
    Normal(usize),
    Uv(usize),
    Indices,
    Unused,
}

struct Body {
    mesh: MeshData,
    warnings: Vec<String>,
}

const UV_NAMES: &[[&str; 2]] = &[["u", "v"], ["s", "t"], ["texture_u", "texture_v"], ["texture_s", "texture_t"]];

/// Roles of the vertex element's properties, or why it cannot be read.
fn vertex_roles(e: &Element) -> Result<(Vec<Role>, bool, bool), Fail> {
    let mut roles = vec![Role::Unused; e.props.len()];
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let Some(i) = e.scalar(name) else {
            let hint = match e.props.iter().find(|p| p.name == *name) {
                Some(_) => format!("property `{name}` of the vertex element must be a scalar, not a list"),
                None => format!("the vertex element has no `{name}` property: positions need x, y and z"),
            };
            return Err(fail_at(Location::Line(e.line), hint));
        };
        roles[i] = Role::Position(axis);
    }
    let normals = match (e.scalar("nx"), e.scalar("ny"), e.scalar("nz")) {
        (Some(a), Some(b), Some(c)) => {
            roles[a] = Role::Normal(0);
            roles[b] = Role::Normal(1);
            roles[c] = Role::Normal(2);
            true
        }
        _ => false,
    };
    let mut uvs = false;
    for [u, v] in UV_NAMES {
        if let (Some(a), Some(b)) = (e.scalar(u), e.scalar(v)) {
            roles[a] = Role::Uv(0);
            roles[b] = Role::Uv(1);
            uvs = true;
            break;
        }
    }
    Ok((roles, normals, uvs))
}

fn face_roles(e: &Element) -> Result<Vec<Role>, Fail> {
    let mut roles = vec![Role::Unused; e.props.len()];
    let Some(i) = e
        .props
        .iter()
        .position(|p| p.name == "vertex_indices")
        .or_else(|| e.props.iter().position(|p| p.name == "vertex_index"))
    else {
        return Err(fail_at(
            Location::Line(e.line),
            "the face element has no `vertex_indices` list: write `property list uchar int vertex_indices`",
        ));
    };
    let p = &e.props[i];
    match p.kind {
        Kind::List { item, .. } if item.is_int() => {}
        Kind::List { item, .. } => {
            return Err(fail_at(
                Location::Line(p.line),
                format!("vertex indices must have an integer type, found `{}`", type_name(item)),
            ));
        }
        Kind::Scalar(_) => {
            return Err(fail_at(
                Location::Line(p.line),
                format!("`{}` must be a list: `property list uchar int {}`", p.name, p.name),
            ));
        }
    }
    roles[i] = Role::Indices;
    Ok(roles)
}

fn plural(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Which elements hold the mesh and what each property is for, checked
/// before any of the body is read.
struct Plan {
    vertex: usize,
    face: usize,
    vertex_roles: Vec<Role>,
    normals: bool,
    uvs: bool,
    face_roles: Vec<Role>,
}

fn plan(h: &Header) -> Result<Plan, Fail> {
    let end = Location::Line(h.end_line);
    let find = |name: &str| h.elements.iter().position(|e| e.name == name);
    let Some(vertex) = find("vertex") else {
        return Err(fail_at(end, "the header declares no `vertex` element"));
    };
    let Some(face) = find("face") else {
        return Err(fail_at(end, "the header declares no `face` element: a point cloud has nothing to render"));
    };
    let (v, f) = (&h.elements[vertex], &h.elements[face]);
    if face < vertex {
        return Err(fail_at(
            Location::Line(f.line),
            "the face element comes before the vertex element: this reader needs vertices first",
        ));
    }
    if v.count > u64::from(u32::MAX) {
        return Err(fail_at(Location::Line(v.line), format!("{} vertices are more than 2³² − 1", v.count)));
    }
    let (vertex_roles, normals, uvs) = vertex_roles(v)?;
    Ok(Plan { vertex, face, vertex_roles, normals, uvs, face_roles: face_roles(f)? })
}

/// "3 vertices", "1 face", "2 edge entries".
fn count_of(n: u64, element: &str) -> String {
    match (element, n) {
        ("vertex", 1) => "1 vertex".into(),
        ("vertex", n) => format!("{n} vertices"),
        ("face", n) => plural(n, "face", "faces"),
        (e, n) => plural(n, &format!("{e} entry"), &format!("{e} entries")),
    }
}

fn read_body<S: Source>(h: &Header, src: &mut S) -> Result<Body, Fail> {
    let plan = plan(h)?;
    let mut mesh = MeshData::default();
    let mut warnings = Vec::new();
    let mut unused: Vec<String> = Vec::new();
    let mut normals: Option<Vec<[f32; 3]>> = None;
    let mut uvs: Option<Vec<[f32; 2]>> = None;
    let mut dropped_faces = 0u64;
    for (index, e) in h.elements.iter().enumerate() {
        let cap = |s: &S| usize::try_from(e.count).unwrap_or(usize::MAX).min(s.remaining() / s.min_size(e.min_size()));
        let truncated = |s: &S, i: u64| {
            fail_at(
                s.end_location(),
                format!(
                    "the file ends after {i} of the {} declared by `element {} {}` (line {}): truncated, or \
                     the count is wrong",
                    count_of(e.count, &e.name),
                    e.name,
                    e.count,
                    e.line
                ),
            )
        };
        let value_fail = |s: &S, i: u64, p: &Property, why: Why| match why {
            Why::End if matches!(h.format, Format::Ascii) && s.remaining() > 0 => fail_at(
                s.here(),
                format!(
                    "{} {i} ends before its property `{}`: the line has fewer values than the header's `element {}` \
                     declares (a wrong count in the header?)",
                    e.name, p.name, e.name
                ),
            ),
            Why::End => truncated(s, i),
            Why::Malformed(t) => fail_at(
                s.here(),
                format!("`{t}` is not a valid {} for property `{}` of {} {i}", type_desc(&p.kind), p.name, e.name),
            ),
        };
        let too_many = |s: &S, i: u64, extra: String| {
            fail_at(
                s.here(),
                format!(
                    "{} {i} has more values than its {} declared properties (`{extra}` is extra): a wrong count \
                     in the header?",
                    e.name,
                    e.props.len()
                ),
            )
        };
        if index == plan.vertex {
            let roles = &plan.vertex_roles;
            for (p, r) in e.props.iter().zip(roles) {
                if *r == Role::Unused {
                    unused.push(format!("vertex.{}", p.name));
                }
            }
            mesh.positions.reserve_exact(cap(src));
            normals = plan.normals.then(|| Vec::with_capacity(cap(src)));
            uvs = plan.uvs.then(|| Vec::with_capacity(cap(src)));
            for i in 0..e.count {
                if !src.start() {
                    return Err(truncated(src, i));
                }
                let (mut p, mut n, mut uv) = ([0f32; 3], [0f32; 3], [0f32; 2]);
                for (prop, role) in e.props.iter().zip(roles) {
                    let slot = match *role {
                        Role::Position(k) => &mut p[k],
                        Role::Normal(k) => &mut n[k],
                        Role::Uv(k) => &mut uv[k],
                        _ => {
                            skip(src, &prop.kind).map_err(|w| value_fail(src, i, prop, w))?;
                            continue;
                        }
                    };
                    let Kind::Scalar(t) = prop.kind else { unreachable!("roles are scalars") };
                    let v = src.float(t).map_err(|w| value_fail(src, i, prop, w))?;
                    if !v.is_finite() {
                        return Err(fail_at(
                            src.here(),
                            format!(
                                "vertex {i} has a non-finite `{}` ({v}{}): NaN and infinite values are refused",
                                prop.name,
                                if t == Scalar::F64 { ", or a double beyond f32 range" } else { "" }
                            ),
                        ));
                    }
                    *slot = v;
                }
                src.finish().map_err(|x| too_many(src, i, x))?;
                mesh.positions.push(p);
                if let Some(ns) = &mut normals {
                    ns.push(n);
                }
                if let Some(us) = &mut uvs {
                    us.push(uv);
                }
            }
        } else if index == plan.face {
            let nv = mesh.positions.len();
            let roles = &plan.face_roles;
            for (p, r) in e.props.iter().zip(roles) {
                if *r == Role::Unused {
                    unused.push(format!("face.{}", p.name));
                }
            }
            mesh.triangles.reserve_exact(cap(src));
            for i in 0..e.count {
                if !src.start() {
                    return Err(truncated(src, i));
                }
                for (prop, role) in e.props.iter().zip(roles) {
                    if *role != Role::Indices {
                        skip(src, &prop.kind).map_err(|w| value_fail(src, i, prop, w))?;
                        continue;
                    }
                    let Kind::List { count, item } = prop.kind else { unreachable!("checked by face_roles") };
                    let n = src.int(count).map_err(|w| value_fail(src, i, prop, w))?;
                    if n < 0 {
                        return Err(fail_at(src.here(), format!("face {i} has a negative vertex count ({n})")));
                    }
                    if n < 3 {
                        dropped_faces += 1;
                    }
                    let (mut first, mut prev) = (0u32, 0u32);
                    for k in 0..n {
                        let v = src.int(item).map_err(|w| value_fail(src, i, prop, w))?;
                        if v < 0 || v >= nv as i64 {
                            let why = if v < 0 {
                                "negative".to_owned()
                            } else {
                                format!("out of range: the file has {}, numbered from 0", count_of(nv as u64, "vertex"))
                            };
                            return Err(fail_at(src.here(), format!("face {i}: vertex index {v} is {why}")));
                        }
                        let v = v as u32;
                        match k {
                            0 => first = v,
                            1 => {}
                            _ => mesh.triangles.push([first, prev, v]),
                        }
                        prev = v;
                    }
                }
                src.finish().map_err(|x| too_many(src, i, x))?;
            }
        } else {
            warnings.push(format!("skipped element `{}` ({}), unused", e.name, plural(e.count, "entry", "entries")));
            if e.props.is_empty() && !matches!(h.format, Format::Ascii) {
                // No bytes per entry in a binary body: nothing to read, however
                // large the count (looping over it would never end).
                continue;
            }
            for i in 0..e.count {
                if !src.start() {
                    return Err(truncated(src, i));
                }
                for prop in &e.props {
                    skip(src, &prop.kind).map_err(|w| value_fail(src, i, prop, w))?;
                }
                src.finish().map_err(|x| too_many(src, i, x))?;
            }
        }
    }
    if let Some(t) = src.trailing() {
        warnings.push(t);
    }
    if dropped_faces > 0 {
        warnings.push(format!("dropped {} with fewer than 3 vertices", plural(dropped_faces, "face", "faces")));
    }
    if !unused.is_empty() {
        let n = unused.len() as u64;
        warnings.push(format!(
            "skipped {} not used by Prism: {}",
            plural(n, "property", "properties"),
            unused.join(", ")
        ));
    }
    mesh.normals = normals;
    mesh.uvs = uvs;
    Ok(Body { mesh, warnings })
}

fn type_desc(k: &Kind) -> &'static str {
    match k {
        Kind::Scalar(t) | Kind::List { item: t, .. } if t.is_int() => "integer",
        _ => "number",
    }
}

/// Skips one property value (a whole list for list properties).
fn skip<S: Source>(src: &mut S, k: &Kind) -> Result<(), Why> {
    match *k {
        Kind::Scalar(t) => src.skip(t),
        Kind::List { count, item } => {
            let n = src.int(count)?;
            for _ in 0..n.max(0) {
                src.skip(item)?;
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_parse_by_hand() {
        assert_eq!(parse_int(b"0"), Some(0));
        assert_eq!(parse_int(b"-12"), Some(-12));
        assert_eq!(parse_int(b"+7"), Some(7));
        assert_eq!(parse_int(b"1.0"), None);
        assert_eq!(parse_int(b"-"), None);
        assert_eq!(parse_int(b"1234567890123456789"), None);
    }

    #[test]
    fn lines_strip_crlf() {
        let b = b"ab\r\ncd\nef";
        let mut pos = 0;
        assert_eq!(next_line(b, &mut pos), Some((0, 2)));
        assert_eq!(next_line(b, &mut pos), Some((4, 6)));
        assert_eq!(next_line(b, &mut pos), Some((7, 9)));
        assert_eq!(next_line(b, &mut pos), None);
    }
}
