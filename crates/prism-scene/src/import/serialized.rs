//! Mitsuba's `.serialized` meshes: one or more triangle meshes, each a small
//! header and a zlib stream, and a table of where each starts at the end.
//!
//! Each mesh: `u16` 0x041C, `u16` version (3 or 4), then zlib: `u32` flags
//! (0x1 vertex normals, 0x2 texture coordinates, 0x8 vertex colours, 0x10
//! face normals, 0x1000 single / 0x2000 double precision), a NUL-terminated
//! name (version 4), `u64` vertex and triangle counts, positions, then
//! normals, uvs and colours as the flags say, then the triangles' indices
//! (`u32`, or `u64` past 2³² vertices). The file ends with the meshes'
//! offsets (`u64` in version 4, `u32` in 3) and a `u32` mesh count. All
//! little-endian. Counts are checked against the bytes inflated before
//! anything is allocated from them.

use super::{ImportError, ImportedScene, Instance, Location, MeshData, stem};
use std::io::Read;
use std::path::Path;

const MAGIC: u16 = 0x041C;
const HAS_NORMALS: u32 = 0x0001;
const HAS_UVS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const FACE_NORMALS: u32 = 0x0010;
const SINGLE: u32 = 0x1000;
const DOUBLE: u32 = 0x2000;

/// Every mesh of a `.serialized` file, each placed once as it is.
pub fn parse_serialized(bytes: &[u8], path: &Path) -> Result<ImportedScene, ImportError> {
    let fail = |at: u64, message: String| ImportError { file: path.to_owned(), location: Location::Byte(at), message };
    if bytes.len() < 8 {
        return Err(fail(
            0,
            format!("the file has {} bytes; a serialized mesh needs a header and a table", bytes.len()),
        ));
    }
    let u16_at = |o: usize| u16::from_le_bytes([bytes[o], bytes[o + 1]]);
    if u16_at(0) != MAGIC {
        return Err(fail(0, format!("expected the serialized-mesh identifier 0x041C, found 0x{:04X}", u16_at(0))));
    }
    let version = u16_at(2);
    if version != 3 && version != 4 {
        return Err(fail(2, format!("expected version 3 or 4, found {version}")));
    }
    let count_at = bytes.len() - 4;
    let count = u32::from_le_bytes(bytes[count_at..].try_into().expect("4 bytes")) as usize;
    let width = if version == 4 { 8 } else { 4 };
    let table_len = count.checked_mul(width).filter(|&l| l <= count_at).ok_or_else(|| {
        fail(count_at as u64, format!("the file claims {count} meshes, more than its {} bytes hold", bytes.len()))
    })?;
    let table = count_at - table_len;
    let mut offsets = Vec::with_capacity(count);
    for i in 0..count {
        let o = table + i * width;
        let off = if width == 8 {
            u64::from_le_bytes(bytes[o..o + 8].try_into().expect("8 bytes"))
        } else {
            u64::from(u32::from_le_bytes(bytes[o..o + 4].try_into().expect("4 bytes")))
        };
        if off + 4 > table as u64 {
            return Err(fail(o as u64, format!("mesh {i} starts at byte {off}, past the meshes' data")));
        }
        offsets.push(off as usize);
    }
    let mut scene = ImportedScene::default();
    for (i, &start) in offsets.iter().enumerate() {
        let end = offsets.get(i + 1).copied().unwrap_or(table).max(start);
        let mesh = mesh(&bytes[start..end], start, i, path)?;
        scene.instances.push(Instance { mesh: i, matrix: super::IDENTITY, name: mesh.name.clone() });
        scene.meshes.push(mesh);
    }
    if scene.meshes.is_empty() {
        return Err(fail(count_at as u64, "the file holds no mesh".into()));
    }
    Ok(scene)
}

/// One mesh, `bytes` from its header to the next mesh (or the table).
fn mesh(bytes: &[u8], start: usize, index: usize, path: &Path) -> Result<MeshData, ImportError> {
    let fail = |at: usize, message: String| ImportError {
        file: path.to_owned(),
        location: Location::Byte(at as u64),
        message: format!("mesh {index}: {message}"),
    };
    if bytes.len() < 4 || u16::from_le_bytes([bytes[0], bytes[1]]) != MAGIC {
        return Err(fail(start, "expected the serialized-mesh identifier 0x041C".into()));
    }
    let version = u16::from_le_bytes([bytes[2], bytes[3]]);
    // Inflate at most what the declared counts can need: bounded by the
    // input's size times deflate's best ratio, so a bomb cannot exhaust memory.
    let limit = (bytes.len() as u64).saturating_mul(1032).max(1 << 16);
    let mut data = Vec::new();
    flate2::read::ZlibDecoder::new(&bytes[4..])
        .take(limit)
        .read_to_end(&mut data)
        .map_err(|e| fail(start + 4, format!("the zlib stream is broken: {e}")))?;
    let mut r = Cursor { data: &data, pos: 0 };
    let at = |r: &Cursor| format!("at byte {} of the inflated stream", r.pos);
    let flags = r.u32().ok_or_else(|| fail(start + 4, "the stream ends before its flags".into()))?;
    let double = match (flags & SINGLE != 0, flags & DOUBLE != 0) {
        (true, false) => false,
        (false, true) => true,
        _ => {
            return Err(fail(
                start + 4,
                format!("flags 0x{flags:X} give no single precision (0x1000) or double precision (0x2000)"),
            ));
        }
    };
    let mut name = stem(path);
    if version == 4 {
        let end = data
            .iter()
            .skip(r.pos)
            .position(|&b| b == 0)
            .ok_or_else(|| fail(start + 4, "the mesh name is not terminated".into()))?;
        let n = String::from_utf8_lossy(&data[r.pos..r.pos + end]).into_owned();
        if !n.is_empty() {
            name = n;
        }
        r.pos += end + 1;
    }
    let (nv, nt) = match (r.u64(), r.u64()) {
        (Some(v), Some(t)) => (v, t),
        _ => return Err(fail(start + 4, format!("the stream ends before its counts ({})", at(&r)))),
    };
    let real = if double { 8u64 } else { 4 };
    let per_vertex = 3
        + if flags & HAS_NORMALS != 0 { 3 } else { 0 }
        + if flags & HAS_UVS != 0 { 2 } else { 0 }
        + if flags & HAS_COLORS != 0 { 3 } else { 0 };
    let index = if nv > u64::from(u32::MAX) { 8u64 } else { 4 };
    let need = nv.checked_mul(per_vertex * real).and_then(|v| nt.checked_mul(3 * index).and_then(|t| v.checked_add(t)));
    if need.is_none_or(|n| n > (data.len() - r.pos) as u64) {
        return Err(fail(
            start + 4,
            format!(
                "{nv} vertices and {nt} triangles need more than the {} bytes the stream holds",
                data.len() - r.pos
            ),
        ));
    }
    let (nv, nt) = (nv as usize, nt as usize);
    let mut reals = |n: usize| -> Vec<f32> { (0..n).map(|_| if double { r.f64() as f32 } else { r.f32() }).collect() };
    let p = reals(nv * 3);
    let n = (flags & HAS_NORMALS != 0).then(|| reals(nv * 3));
    let uv = (flags & HAS_UVS != 0).then(|| reals(nv * 2));
    if flags & HAS_COLORS != 0 {
        let _ = reals(nv * 3);
    }
    let positions = p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let normals =
        n.filter(|_| flags & FACE_NORMALS == 0).map(|n| n.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect());
    let uvs = uv.map(|t| t.chunks_exact(2).map(|c| [c[0], c[1]]).collect());
    let mut triangles = Vec::with_capacity(nt);
    for t in 0..nt {
        let mut tri = [0u32; 3];
        for v in &mut tri {
            let i = if index == 8 { r.u64_unchecked() } else { u64::from(r.u32_unchecked()) };
            if i >= nv as u64 {
                return Err(fail(start + 4, format!("triangle {t} uses vertex {i}, but the mesh has {nv}")));
            }
            *v = i as u32;
        }
        triangles.push(tri);
    }
    Ok(MeshData {
        name,
        positions,
        normals,
        uvs,
        uvs1: None,
        tangents: None,
        triangles,
        material: None,
        attributes: Vec::new(),
    })
}

/// A little-endian reader over the inflated stream (lengths checked first).
struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Cursor<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let b = self.data.get(self.pos..self.pos + N)?.try_into().ok()?;
        self.pos += N;
        Some(b)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }
    fn u64(&mut self) -> Option<u64> {
        self.take().map(u64::from_le_bytes)
    }
    fn u32_unchecked(&mut self) -> u32 {
        self.u32().unwrap_or(0)
    }
    fn u64_unchecked(&mut self) -> u64 {
        self.u64().unwrap_or(0)
    }
    fn f32(&mut self) -> f32 {
        self.take().map_or(0.0, f32::from_le_bytes)
    }
    fn f64(&mut self) -> f64 {
        self.take().map_or(0.0, f64::from_le_bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A version-4 file of one mesh (written here, as Mitsuba writes it).
    fn one_triangle(flags: u32, extra: &[f32]) -> Vec<u8> {
        use std::io::Write;
        let mut raw = Vec::new();
        raw.extend_from_slice(&(flags | SINGLE).to_le_bytes());
        raw.extend_from_slice(b"tri\0");
        raw.extend_from_slice(&3u64.to_le_bytes());
        raw.extend_from_slice(&1u64.to_le_bytes());
        for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().chain(extra) {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        for i in [0u32, 1, 2] {
            raw.extend_from_slice(&i.to_le_bytes());
        }
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&raw).unwrap();
        let mut out = Vec::new();
        out.extend_from_slice(&MAGIC.to_le_bytes());
        out.extend_from_slice(&4u16.to_le_bytes());
        out.extend_from_slice(&z.finish().unwrap());
        out.extend_from_slice(&0u64.to_le_bytes());
        out.extend_from_slice(&1u32.to_le_bytes());
        out
    }

    #[test]
    fn a_written_mesh_reads_back() {
        let uvs = [0.0f32, 0.0, 1.0, 0.0, 0.0, 1.0];
        let s = parse_serialized(&one_triangle(HAS_UVS, &uvs), Path::new("t.serialized")).unwrap();
        assert_eq!(s.meshes.len(), 1);
        let m = &s.meshes[0];
        assert_eq!((m.name.as_str(), m.positions.len(), m.triangles[0]), ("tri", 3, [0, 1, 2]));
        assert_eq!(m.uvs.as_ref().unwrap()[1], [1.0, 0.0]);
        assert!(m.normals.is_none());
    }

    #[test]
    fn bad_files_are_refused_with_a_place() {
        let good = one_triangle(0, &[]);
        for (bytes, phrase) in [
            (vec![0u8; 3], "needs a header"),
            ([&[0u8, 0][..], &good[2..]].concat(), "identifier"),
            ([&good[..good.len() - 4], &u32::MAX.to_le_bytes()[..]].concat(), "claims"),
            (good[..good.len() - 20].to_vec(), ""),
        ] {
            let e = parse_serialized(&bytes, Path::new("t.serialized")).unwrap_err();
            assert!(matches!(e.location, Location::Byte(_)), "{e}");
            assert!(e.message.contains(phrase), "{e}");
        }
    }

    #[test]
    fn mitsubas_own_files_read() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/interop/mitsuba-data/tests/serialized");
        let Ok(entries) = std::fs::read_dir(&dir) else { return };
        for e in entries {
            let p = e.unwrap().path();
            let s = parse_serialized(&std::fs::read(&p).unwrap(), &p).unwrap_or_else(|e| panic!("{e}"));
            assert!(s.meshes.iter().all(|m| !m.triangles.is_empty()), "{}", p.display());
        }
    }
}
