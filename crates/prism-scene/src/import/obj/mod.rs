//! Wavefront OBJ and its MTL material libraries.
//!
//! Our own reader (the common crates cannot report line numbers). It takes
//! `v x y z [w]` (extra values such as vertex colours are ignored), `vt u [v
//! [w]]`, `vn x y z`, and `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` groups,
//! indices 1-based or negative (relative to the end of the list so far);
//! polygons are fan-triangulated in file order and faces of fewer than 3
//! vertices are dropped with a warning. `o` and `g` name the current object,
//! `usemtl` picks a material, `mtllib` loads libraries relative to the OBJ
//! file. `s` is ignored (shading uses the file's `vn`); other statements are
//! ignored with a warning count. Text is UTF-8 (a byte-order mark is
//! skipped) or UTF-16 with its byte-order mark.
//!
//! What other tools open and this reader repairs, one warning per kind with
//! a count and the first line ([`ImportedScene::repairs`]; `--strict` refuses
//! them): faces whose `usemtl` names a material no library defines get the
//! default material; a material library that cannot be read defines nothing;
//! a missing texture file leaves its material untextured (`mtl.rs`).
//!
//! For rendering, faces go to one mesh per (object or group name, material),
//! and a vertex becomes one mesh vertex per distinct (`v`, `vt`, `vn`)
//! combination it is used with. [`Layout::FileOrder`] instead gives all faces in
//! file order as one mesh over the file's `v` list, reading only `v` and `f`
//! lines, as the ray benchmark's contract requires.
//!
//! MTL → [`ImportedMaterial`] (the build step maps that to Phong):
//! `Kd` → base colour, `map_Kd` → base texture (multiplied by `Kd`), `Ks` →
//! `ks` (its largest channel), `Ns` → exponent, `illum 3` or `5` → `kr = Ks`,
//! `d < 1` (or `Tr > 0`) → `kt = 1 − d` with `Ni` → ior, `illum 4`, `6` or `7`
//! → Fresnel; `Ka` is ignored (ambient comes from the scene).

mod libraries;
mod mtl;

use super::{ImportError, ImportedMaterial, ImportedScene, Instance, Layout, Location, MeshData, Tally, counted};
use crate::FileDigest;
use std::borrow::Cow;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Reads an OBJ file with its materials.
pub fn read_obj(path: &Path) -> Result<ImportedScene, ImportError> {
    super::read_as(path, super::MeshFormat::Obj, &super::ReadOptions::default())
}

/// Parses OBJ data; `file` names it in errors and `mtllib` paths are relative
/// to its folder.
pub fn parse_obj(bytes: &[u8], file: &Path) -> Result<ImportedScene, ImportError> {
    parse(bytes, file, Mode::Materials)
}

/// Parses OBJ data for `layout`: with [`Layout::Geometry`], `mtllib` and
/// `usemtl` are ignored (the scene overrides the file's materials); with
/// [`Layout::FileOrder`] only `v` and `f` lines are read, all faces in file
/// order as one mesh (the first index of each `f` group).
pub(crate) fn parse_as(bytes: &[u8], file: &Path, layout: Layout) -> Result<ImportedScene, ImportError> {
    let mode = match layout {
        Layout::Render => Mode::Materials,
        Layout::Geometry => Mode::Geometry,
        Layout::FileOrder => Mode::Raw,
    };
    parse(bytes, file, mode)
}

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// Positions and triangles only, one mesh.
    Raw,
    /// Meshes per group, no materials.
    Geometry,
    /// Meshes per (group, material), with MTL files.
    Materials,
}

/// No `vt` or `vn` in a face corner.
const NONE: u32 = u32::MAX;

/// One mesh being collected.
struct Group {
    name: String,
    slot: Option<usize>,
    vertex_of: HashMap<[u32; 3], u32>,
    corners: Vec<[u32; 3]>,
    triangles: Vec<[u32; 3]>,
    without_uv: usize,
    without_normal: usize,
}

struct Parser<'a> {
    file: &'a Path,
    mode: Mode,
    line: usize,
    positions: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    normals: Vec<[f32; 3]>,
    groups: Vec<Group>,
    group_of: HashMap<(String, Option<usize>), usize>,
    current: Option<usize>,
    name: String,
    slot: Option<usize>,
    /// `usemtl` names with the first line that uses each and the number of
    /// faces that use it.
    slots: Vec<(String, usize, usize)>,
    slot_of: HashMap<String, usize>,
    materials: Vec<ImportedMaterial>,
    libraries: usize,
    /// Material libraries that could not be read, with the first reason.
    unread_libraries: Tally,
    unread_reason: String,
    /// Materials defined again in a later library.
    redefined: Tally,
    /// The material libraries read.
    files: Vec<FileDigest>,
    repairs: Vec<ImportError>,
    ignored: BTreeMap<String, (usize, usize)>,
    dropped_faces: usize,
    warnings: Vec<String>,
    face: Vec<[u32; 3]>,
    raw: Vec<[u32; 3]>,
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0c' | b'\x0b')
}

/// The whitespace-separated tokens of a line.
fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| is_space(b)).filter(|t| !t.is_empty())
}

fn lossy(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The text after the keyword, trimmed.
fn rest_of(line: &[u8], keyword: &[u8]) -> String {
    let start = line.iter().position(|&b| !is_space(b)).unwrap_or(0) + keyword.len();
    lossy(line.get(start..).unwrap_or_default()).trim().to_owned()
}

/// The text as UTF-8 bytes: UTF-16 with a byte-order mark (big- or
/// little-endian, as some Windows tools write OBJ files) is converted, other
/// bytes are taken as they are.
fn utf8(bytes: &[u8]) -> Cow<'_, [u8]> {
    let unit: fn([u8; 2]) -> u16 = match bytes {
        [0xFE, 0xFF, ..] => u16::from_be_bytes,
        [0xFF, 0xFE, ..] => u16::from_le_bytes,
        _ => return Cow::Borrowed(bytes),
    };
    let units = bytes[2..].chunks_exact(2).map(|c| unit([c[0], c[1]]));
    let text: String = char::decode_utf16(units).map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER)).collect();
    Cow::Owned(text.into_bytes())
}

/// Splits `bytes` into lines, calling `each(line_number, text)` with comments
/// (from `#`) and a leading byte-order mark removed.
fn for_lines<E>(bytes: &[u8], mut each: impl FnMut(usize, &[u8]) -> Result<(), E>) -> Result<(), E> {
    let bytes = utf8(bytes);
    // Some editors start text files with a UTF-8 byte-order mark.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = match line.iter().position(|&b| b == b'#') {
            Some(c) => &line[..c],
            None => line,
        };
        each(i + 1, line)?;
    }
    Ok(())
}

/// An `f32` from text, correctly rounded; `None` for malformed text.
fn number(tok: &[u8]) -> Option<f32> {
    std::str::from_utf8(tok).ok()?.parse::<f32>().ok()
}

/// A signed integer index from text.
fn index(tok: &[u8]) -> Option<i64> {
    let s = std::str::from_utf8(tok).ok()?;
    s.parse::<i64>().ok()
}

fn parse(bytes: &[u8], file: &Path, mode: Mode) -> Result<ImportedScene, ImportError> {
    let mut p = Parser {
        file,
        mode,
        line: 0,
        positions: Vec::new(),
        uvs: Vec::new(),
        normals: Vec::new(),
        groups: Vec::new(),
        group_of: HashMap::new(),
        current: None,
        name: String::new(),
        slot: None,
        slots: Vec::new(),
        slot_of: HashMap::new(),
        materials: Vec::new(),
        libraries: 0,
        unread_libraries: Tally::default(),
        unread_reason: String::new(),
        redefined: Tally::default(),
        files: Vec::new(),
        repairs: Vec::new(),
        ignored: BTreeMap::new(),
        dropped_faces: 0,
        warnings: Vec::new(),
        face: Vec::new(),
        raw: Vec::new(),
    };
    for_lines(bytes, |n, line| {
        p.line = n;
        p.statement(line)
    })?;
    p.finish()
}

impl Parser<'_> {
    fn fail(&self, message: impl Into<String>) -> ImportError {
        ImportError { file: self.file.to_owned(), location: Location::Line(self.line), message: message.into() }
    }

    fn statement(&mut self, line: &[u8]) -> Result<(), ImportError> {
        let mut words = tokens(line);
        let Some(key) = words.next() else {
            return Ok(());
        };
        match (key, self.mode) {
            (b"v", _) => {
                let p = self.numbers::<3>(words, "v", "a position `v x y z`")?;
                self.positions.push(p);
            }
            (b"f", _) => self.face(words)?,
            (b"vt" | b"vn" | b"o" | b"g" | b"usemtl" | b"mtllib" | b"s", Mode::Raw) => {}
            (b"vt", _) => {
                let mut uv = [0.0; 2];
                let mut n = 0;
                for tok in words {
                    let v = self.finite(tok, "vt")?;
                    if n < 2 {
                        uv[n] = v;
                    }
                    n += 1;
                }
                if n == 0 {
                    return Err(self.fail("`vt` needs at least one number: `vt u v`"));
                }
                self.uvs.push(uv);
            }
            (b"vn", _) => {
                let n = self.numbers::<3>(words, "vn", "a normal `vn x y z`")?;
                self.normals.push(n);
            }
            (b"o" | b"g", _) => {
                self.name = rest_of(line, key);
                self.current = None;
            }
            (b"usemtl", Mode::Materials) => {
                // An empty name is a name: Blender writes `newmtl` and
                // `usemtl` with nothing after them for an unnamed material.
                let name = rest_of(line, key);
                let next = self.slots.len();
                let slot = *self.slot_of.entry(name.clone()).or_insert(next);
                if slot == next {
                    self.slots.push((name, self.line, 0));
                }
                self.slot = Some(slot);
                self.current = None;
            }
            (b"mtllib", Mode::Materials) => self.mtllib(line)?,
            (b"usemtl" | b"mtllib" | b"s", _) => {}
            (other, _) => {
                let e = self.ignored.entry(lossy(other)).or_insert((0, self.line));
                e.0 += 1;
            }
        }
        Ok(())
    }

    fn finite(&self, tok: &[u8], what: &str) -> Result<f32, ImportError> {
        let Some(v) = number(tok) else {
            return Err(self.fail(format!("`{}` in a `{what}` line is not a number", lossy(tok))));
        };
        if !v.is_finite() {
            return Err(self.fail(format!(
                "`{}` in a `{what}` line is not finite: NaN and infinite values are refused",
                lossy(tok)
            )));
        }
        Ok(v)
    }

    /// `N` finite numbers, then any further numbers (ignored).
    fn numbers<'t, const N: usize>(
        &self,
        words: impl Iterator<Item = &'t [u8]>,
        what: &str,
        form: &str,
    ) -> Result<[f32; N], ImportError> {
        let mut out = [0.0; N];
        let mut n = 0;
        for tok in words {
            if n < N {
                out[n] = self.finite(tok, what)?;
            } else if number(tok).is_none() {
                return Err(self.fail(format!("`{}` in a `{what}` line is not a number", lossy(tok))));
            }
            n += 1;
        }
        if n < N {
            return Err(self.fail(format!("`{what}` has {n} numbers, expected {N}: {form}")));
        }
        Ok(out)
    }

    /// A 1-based or negative index into a list of `count` entries.
    fn resolve(&self, tok: &[u8], count: usize, what: &str) -> Result<u32, ImportError> {
        let Some(i) = index(tok) else {
            return Err(self.fail(format!("`{}` in a face is not an index: expected an integer", lossy(tok))));
        };
        let r = match i {
            0 => return Err(self.fail(format!("{what} index 0 in a face: OBJ indices start at 1"))),
            i if i > 0 => i - 1,
            i => count as i64 + i,
        };
        if r < 0 || r >= count as i64 {
            let defined = match count {
                0 => format!("no `{what}` lines come before this face"),
                1 => format!("only 1 `{what}` line comes before this face"),
                n => format!("only {n} `{what}` lines come before this face"),
            };
            return Err(self.fail(format!("{what} index {i} in a face is out of range: {defined}")));
        }
        Ok(r as u32)
    }

    fn face<'t>(&mut self, words: impl Iterator<Item = &'t [u8]>) -> Result<(), ImportError> {
        let mut face = std::mem::take(&mut self.face);
        face.clear();
        for group in words {
            let mut parts = group.split(|&b| b == b'/');
            let v = self.resolve(parts.next().unwrap_or_default(), self.positions.len(), "v")?;
            if self.mode == Mode::Raw {
                face.push([v, NONE, NONE]);
                continue;
            }
            let vt = match parts.next() {
                None | Some(b"") => NONE,
                Some(t) => self.resolve(t, self.uvs.len(), "vt")?,
            };
            let vn = match parts.next() {
                None | Some(b"") => NONE,
                Some(t) => self.resolve(t, self.normals.len(), "vn")?,
            };
            if parts.next().is_some() {
                return Err(self.fail(format!(
                    "face vertex `{}` has more than three parts: expected v, v/vt, v//vn or v/vt/vn",
                    lossy(group)
                )));
            }
            face.push([v, vt, vn]);
        }
        if face.len() < 3 {
            self.dropped_faces += 1;
        } else if self.mode == Mode::Raw {
            for k in 1..face.len() - 1 {
                self.raw.push([face[0][0], face[k][0], face[k + 1][0]]);
            }
        } else {
            if let Some(s) = self.slot {
                self.slots[s].2 += 1;
            }
            let g = self.group();
            let first = vertex(g, face[0]);
            let mut prev = vertex(g, face[1]);
            for &c in &face[2..] {
                let v = vertex(g, c);
                g.triangles.push([first, prev, v]);
                prev = v;
            }
        }
        self.face = face;
        Ok(())
    }

    /// The mesh collecting faces under the current name and material.
    fn group(&mut self) -> &mut Group {
        let i = match self.current {
            Some(i) => i,
            None => {
                let key = (self.name.clone(), self.slot);
                let next = self.groups.len();
                let i = *self.group_of.entry(key).or_insert(next);
                if i == next {
                    self.groups.push(Group {
                        name: self.name.clone(),
                        slot: self.slot,
                        vertex_of: HashMap::new(),
                        corners: Vec::new(),
                        triangles: Vec::new(),
                        without_uv: 0,
                        without_normal: 0,
                    });
                }
                self.current = Some(i);
                i
            }
        };
        &mut self.groups[i]
    }

    fn finish(mut self) -> Result<ImportedScene, ImportError> {
        let file = self.file.to_owned();
        let at_file = |message: String| ImportError { file: file.clone(), location: Location::File, message };
        let stem = super::stem(self.file);
        if self.mode == Mode::Raw {
            if self.raw.is_empty() {
                return Err(at_file("the file has no faces (`f` lines with 3 or more vertices)".into()));
            }
            let mesh = MeshData { name: stem, positions: self.positions, triangles: self.raw, ..Default::default() };
            return Ok(ImportedScene { meshes: vec![mesh], ..Default::default() });
        }
        // Material names used by `usemtl` → indices of loaded materials.
        let material_of = self.resolve_materials();
        let mut meshes = Vec::new();
        // Meshes whose corners only partly have `vt` (`vn`): names, and corners without of all.
        let mut partial_uv = (Vec::new(), 0, 0);
        let mut partial_n = (Vec::new(), 0, 0);
        for g in std::mem::take(&mut self.groups) {
            if g.triangles.is_empty() {
                continue;
            }
            let name = if g.name.is_empty() { stem.clone() } else { g.name.clone() };
            let n = g.corners.len();
            let partial = |p: &mut (Vec<String>, usize, usize), missing: usize| {
                if missing > 0 && missing < n {
                    p.0.push(name.clone());
                    p.1 += missing;
                    p.2 += n;
                }
                missing == 0
            };
            let has_uv = partial(&mut partial_uv, g.without_uv);
            let has_n = partial(&mut partial_n, g.without_normal);
            let positions = g.corners.iter().map(|c| self.positions[c[0] as usize]).collect();
            let uvs = has_uv.then(|| g.corners.iter().map(|c| self.uvs[c[1] as usize]).collect());
            let normals = has_n.then(|| g.corners.iter().map(|c| self.normals[c[2] as usize]).collect());
            meshes.push(MeshData {
                name,
                positions,
                normals,
                uvs,
                uvs1: None,
                triangles: g.triangles,
                material: g.slot.and_then(|s| material_of[s]),
                attributes: Vec::new(),
                tangents: None,
            });
        }
        if meshes.is_empty() {
            let lines: usize = ["l", "p"].iter().filter_map(|k| self.ignored.get(*k)).map(|c| c.0).sum();
            let only = match (self.positions.len(), lines) {
                (0, _) => String::new(),
                (v, 0) => {
                    format!(", only {}: a point cloud has no surface to render", counted(v, "vertex", "vertices"))
                }
                (v, l) => format!(
                    ", only {} and {}: points and lines have no surface to render",
                    counted(v, "vertex", "vertices"),
                    counted(l, "`p`/`l` statement", "`p`/`l` statements")
                ),
            };
            return Err(at_file(format!("the file has no faces (`f` lines with 3 or more vertices){only}")));
        }
        for (what, (names, missing, of)) in [("vt", partial_uv), ("vn", partial_n)] {
            if !names.is_empty() {
                let (which, has, its) = match names.len() {
                    1 => (format!("mesh {}", super::listed(&names)), "has", "its"),
                    n => (format!("{n} meshes ({})", super::listed(&names)), "have", "their"),
                };
                self.warnings.push(format!(
                    "{which} {has} face vertices without `{what}` ({missing} of {of}); {its} `{what}` values are dropped"
                ));
            }
        }
        if let Some(t) = (self.redefined.count > 0).then_some(&self.redefined) {
            self.warnings.push(format!(
                "{} defined again in a later material library ({}); the first definition is used",
                counted(t.count, "material is", "materials are"),
                t.listed()
            ));
        }
        if self.dropped_faces > 0 {
            let n = self.dropped_faces;
            self.warnings.push(format!("dropped {n} face{} with fewer than 3 vertices", if n == 1 { "" } else { "s" }));
        }
        for (key, (count, first)) in &self.ignored {
            self.warnings.push(format!(
                "ignored {count} `{key}` statement{} (first at line {first})",
                if *count == 1 { "" } else { "s" }
            ));
        }
        let instances = meshes
            .iter()
            .enumerate()
            .map(|(i, m)| Instance { mesh: i, matrix: super::IDENTITY, name: m.name.clone() })
            .collect();
        Ok(ImportedScene {
            meshes,
            materials: self.materials,
            instances,
            warnings: self.warnings,
            repairs: self.repairs,
            cameras: Vec::new(),
            lights: Vec::new(),
            files: self.files,
        })
    }
}

/// The mesh vertex for a face corner, added on first use.
fn vertex(g: &mut Group, c: [u32; 3]) -> u32 {
    let next = g.corners.len() as u32;
    let id = *g.vertex_of.entry(c).or_insert(next);
    if id == next {
        g.corners.push(c);
        g.without_uv += usize::from(c[1] == NONE);
        g.without_normal += usize::from(c[2] == NONE);
    }
    id
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_of_line_keeps_inner_spaces() {
        assert_eq!(rest_of(b"  usemtl  red  glass \r", b"usemtl"), "red  glass");
        assert_eq!(rest_of(b"g", b"g"), "");
    }
}
