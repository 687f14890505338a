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
//!   position in [`MeshData::triangles`](crate::import::MeshData::triangles) is its primitive id;
//! - the other vertex and face properties as Mitsuba 3.9.1 groups them into
//!   attributes (`vertex_color`, `face_color`, `vertex_<prefix>`…: see
//!   `attributes.rs`), face values once per triangle of the face;
//! - every other element and property is skipped by its declared type;
//! - a header line of an unknown keyword (`Created by …`) is skipped, a
//!   repair ([`ImportedScene::repairs`]) with a count.
//!
//! ASCII numbers are parsed straight to `f32` with correct rounding
//! (`str::parse::<f32>`), `double` values are rounded with `as f32`. In ASCII
//! each element instance is one line, so a wrong count in the header shows up
//! at the line where the data stops matching it. Errors give the line (ASCII
//! and the header) or the byte offset (binary body).

mod attributes;
mod body;
mod header;
mod source;

use super::{ImportError, ImportedScene, Instance, Location};
use body::read_body;
use header::{Format, header};
use source::{Ascii, Binary};
use std::path::Path;

/// Reads a PLY file into one mesh with one identity instance.
pub fn read_ply(path: &Path) -> Result<ImportedScene, ImportError> {
    super::read_as(path, super::MeshFormat::Ply, &super::ReadOptions::default())
}

/// Parses PLY data; `file` names it in errors and gives the mesh its name.
pub fn parse_ply(bytes: &[u8], file: &Path) -> Result<ImportedScene, ImportError> {
    let fail = |f: Fail| ImportError { file: file.to_owned(), location: f.at, message: f.msg };
    let header = header(bytes).map_err(fail)?;
    // A skipped line may have been meant as an `element` or a `property`:
    // an error it leads to says so.
    let fail = |f: Fail| {
        let mut e = fail(f);
        if header.unknown.count > 0 {
            e.message += &format!(
                " (the header's unknown line {}, `{}`, was skipped)",
                header.unknown.line, header.first_unknown
            );
        }
        e
    };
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
    let repair = header.unknown.repair(file, |t| {
        let what = match t.names.len() {
            1 => format!("of an unknown keyword, {}", t.listed()),
            _ => format!("of unknown keywords, {}", t.listed()),
        };
        format!(
            "skipped {} {what} ({}: `{}`)",
            super::counted(t.count, "header line", "header lines"),
            t.at(),
            header.first_unknown
        )
    });
    Ok(ImportedScene {
        meshes: vec![out.mesh],
        materials: Vec::new(),
        instances: vec![Instance { mesh: 0, matrix: super::IDENTITY, name: super::stem(file) }],
        warnings: out.warnings,
        repairs: repair.into_iter().collect(),
        cameras: Vec::new(),
        lights: Vec::new(),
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

/// `n` of a thing: "1 face", "3 faces".
fn plural(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

#[cfg(test)]
mod tests {
    use super::header::next_line;
    use super::source::parse_int;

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
