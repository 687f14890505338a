//! `KHR_draco_mesh_compression`: a primitive whose vertices and triangles
//! are a Draco stream in a buffer view, decoded with `draco-core` (pure Rust).
//!
//! The extension's `attributes` map glTF attribute names to the stream's
//! attribute ids; the primitive's own accessors still say each attribute's
//! count, type and normalization (their buffer views, where present, are the
//! uncompressed fallback and are not read). Attributes the map leaves out are
//! read from their accessors. The decode is bounded before it starts: at most
//! the POSITION accessor's count of points and the index accessor's count of
//! triangles (both charged to the file's element budget), so a small stream
//! that claims millions of points is refused without the memory.

use super::accessor::{Accessor, Component, Tables, accessor, view};
use super::attributes::{self, QUANTIZED, SNORM};
use super::json::{Obj, R};
use super::primitive::{Geometry, assemble, check_indices};
use super::{finite, same_count};
use draco_core::{DecodeLimits, DecoderBuffer, Mesh, MeshDecoder, PointAttribute, PointIndex};
use prism::{AttributeKind, MeshAttribute};

/// Decodes the Draco stream `ext` (the primitive's `KHR_draco_mesh_compression`)
/// of primitive `prim` of `mode`, whose `attributes` are `attrs`.
pub(super) fn decode(t: &Tables, prim: &Obj, attrs: &Obj, ext: &Obj, mode: u64) -> R<Geometry> {
    let cx = t.cx;
    if mode != 4 {
        return Err(cx.at(
            &prim.key_path("mode"),
            format!("{mode}: a Draco-compressed primitive holds TRIANGLES (4), the extension's one mode"),
        ));
    }
    let v = ext.index("bufferView", "bufferViews", t.views.len())?;
    let map = ext.opt_obj("attributes")?.ok_or_else(|| cx.at(&ext.key_path("attributes"), "missing (required)"))?;
    let n_acc = t.accessors.len();
    let Some(p) = attrs.opt_index("POSITION", "accessors", n_acc)? else {
        return Err(cx.at(&attrs.path, "the primitive has no POSITION attribute"));
    };
    let pos_path = attrs.key_path("POSITION");
    let pos = accessor(t, p)?;
    if !attributes::float_or_quantized(&pos) || pos.type_name != "VEC3" {
        return Err(cx.at(&pos_path, format!("{}; POSITION must be VEC3 of {QUANTIZED}", pos.describe())));
    }
    let n = pos.count;
    let index_acc = match prim.opt_index("indices", "accessors", n_acc)? {
        Some(a) => {
            let acc = accessor(t, a)?;
            check_indices(&acc, &prim.key_path("indices"), cx)?;
            Some(acc)
        }
        None => None,
    };
    let max_faces = index_acc.as_ref().map_or(n, |a| a.count / 3) as u64;
    // Charged before anything is decoded: a huge declared count in a small file is refused here.
    t.charge(&pos, &pos_path)?;
    if let Some(acc) = &index_acc {
        t.charge(acc, &prim.key_path("indices"))?;
    }
    let stream_at = ext.key_path("bufferView");
    let bytes = view(t, v)?.0;
    // Up to 64 f32 components per point over every attribute the stream holds.
    let limits = DecodeLimits::default()
        .with_max_points(n as u64)
        .with_max_faces(max_faces)
        .with_max_decoded_bytes((n as u64).saturating_mul(256).saturating_add(1 << 16));
    let mut mesh = Mesh::new();
    MeshDecoder::new()
        .decode(&mut DecoderBuffer::new(bytes).with_limits(limits), &mut mesh)
        .map_err(|e| cx.at(&stream_at, format!("the Draco stream (bufferViews[{v}]) does not decode: {e}")))?;
    if mesh.num_points() != n {
        return Err(cx.at(
            &stream_at,
            format!(
                "the Draco stream decodes {} points, but POSITION (accessors[{}]) has {n}",
                mesh.num_points(),
                pos.index
            ),
        ));
    }
    let source = Source { t, attrs, map: &map, mesh: &mesh, pos: &pos };

    let positions = match source.decoded::<3>("POSITION", &pos)? {
        Some(v) => finite_rows(t, v, &pos_path)?,
        None => finite::<3>(t, &pos, &pos_path)?,
    };
    let normals = match source.accessor("NORMAL")? {
        Some(acc) => {
            let at = attrs.key_path("NORMAL");
            if !attributes::float_or_snorm(&acc) || acc.type_name != "VEC3" {
                return Err(cx.at(&at, format!("{}; NORMAL must be VEC3 of {SNORM}", acc.describe())));
            }
            Some(match source.decoded::<3>("NORMAL", &acc)? {
                Some(v) => finite_rows(t, v, &at)?,
                None => finite::<3>(t, &acc, &at)?,
            })
        }
        None => None,
    };
    let mut uv_sets = [None, None];
    for (set, uvs) in uv_sets.iter_mut().enumerate() {
        let key = format!("TEXCOORD_{set}");
        *uvs = match source.accessor(&key)? {
            Some(acc) => match source.decoded::<2>(&key, &acc)? {
                Some(v) => {
                    let at = attrs.key_path(&key);
                    if !attributes::float_or_quantized(&acc) || acc.type_name != "VEC2" {
                        return Err(cx.at(&at, format!("{}; {key} must be VEC2 of {QUANTIZED}", acc.describe())));
                    }
                    Some(finite_rows(t, v, &at)?.into_iter().map(|[u, v]| [u, 1.0 - v]).collect())
                }
                None => Some(attributes::texcoords(t, attrs, set as u32, acc.index, &pos)?),
            },
            None => None,
        };
    }
    let [uvs, uvs1] = uv_sets;
    let colors = match source.accessor("COLOR_0")? {
        Some(acc) if source.mapped("COLOR_0") => {
            let at = attrs.key_path("COLOR_0");
            let rgb: Vec<[f32; 3]> = match acc.type_name {
                "VEC3" => finite_rows(t, source.decoded::<3>("COLOR_0", &acc)?.unwrap_or_default(), &at)?,
                "VEC4" => finite_rows(t, source.decoded::<4>("COLOR_0", &acc)?.unwrap_or_default(), &at)?
                    .into_iter()
                    .map(|[r, g, b, _]| [r, g, b])
                    .collect(),
                _ => return Err(cx.at(&at, format!("{}; COLOR_0 must be VEC3 or VEC4", acc.describe()))),
            };
            if let Some(k) = rgb.iter().position(|c| c.iter().any(|&x| !(0.0..=1.0).contains(&x))) {
                return Err(cx.at(&at, format!("decoded colour {k} is {:?}: colours are from 0 to 1", rgb[k])));
            }
            let values = rgb.into_iter().flatten().collect();
            vec![MeshAttribute { name: "vertex_color".into(), kind: AttributeKind::Vertex, channels: 3, values }]
        }
        Some(acc) => attributes::colors(t, attrs, acc.index, &pos)?,
        None => Vec::new(),
    };
    let tangents = match source.accessor("TANGENT")? {
        Some(acc) => match source.decoded::<4>("TANGENT", &acc)? {
            Some(v) => {
                let at = attrs.key_path("TANGENT");
                if !attributes::float_or_snorm(&acc) || acc.type_name != "VEC4" {
                    return Err(cx.at(&at, format!("{}; TANGENT must be VEC4 of {SNORM}", acc.describe())));
                }
                let raw = finite_rows(t, v, &at)?;
                if let Some(k) = raw.iter().position(|v| v[3].abs() != 1.0) {
                    return Err(
                        cx.at(&at, format!("decoded tangent {k} has w = {}: a tangent's w is +1 or -1", raw[k][3]))
                    );
                }
                Some(raw)
            }
            None => Some(attributes::tangents(t, attrs, acc.index, &pos)?),
        },
        None => None,
    };

    let faces = mesh.faces();
    if let Some(acc) = &index_acc
        && acc.count != 3 * faces.len()
    {
        return Err(cx.at(
            &prim.key_path("indices"),
            format!(
                "accessors[{}] has {} indices, but the Draco stream decodes {} triangles ({} indices)",
                acc.index,
                acc.count,
                faces.len(),
                3 * faces.len()
            ),
        ));
    }
    let mut indices = Vec::with_capacity(3 * faces.len());
    for (f, face) in faces.iter().enumerate() {
        for PointIndex(i) in face {
            if *i as usize >= n {
                return Err(cx.at(&stream_at, format!("decoded triangle {f} uses point {i} of {n}")));
            }
            indices.push(*i);
        }
    }
    let triangles = assemble(cx, &indices, mode, &stream_at, "decoded indices")?;
    Ok(Geometry { positions, normals, uvs, uvs1, tangents, attributes: colors, triangles })
}

/// Where a Draco primitive's attributes come from.
struct Source<'s, 'a> {
    t: &'s Tables<'a>,
    attrs: &'s Obj<'a>,
    map: &'s Obj<'a>,
    mesh: &'s Mesh,
    pos: &'s Accessor<'a>,
}

impl<'a> Source<'_, 'a> {
    /// Whether the stream holds attribute `name`.
    fn mapped(&self, name: &str) -> bool {
        self.map.has(name)
    }

    /// The accessor of attribute `name`, if the primitive has it, with POSITION's count.
    fn accessor(&self, name: &str) -> R<Option<Accessor<'a>>> {
        let Some(a) = self.attrs.opt_index(name, "accessors", self.t.accessors.len())? else { return Ok(None) };
        let at = self.attrs.key_path(name);
        Ok(Some(same_count(self.t.cx, accessor(self.t, a)?, self.pos, &at)?))
    }

    /// Attribute `name` decoded from the stream as `acc` describes it
    /// (normalized integers mapped to 0..1 or −1..1), or `None` when the
    /// stream does not hold it.
    fn decoded<const N: usize>(&self, name: &str, acc: &Accessor) -> R<Option<Vec<[f32; N]>>> {
        let cx = self.t.cx;
        if !self.map.has(name) {
            return Ok(None);
        }
        let at = self.map.key_path(name);
        let id = self.map.uint(name)?;
        let found: Option<&PointAttribute> = u32::try_from(id).ok().and_then(|id| self.mesh.attribute_by_unique_id(id));
        let Some(attribute) = found else {
            return Err(cx.at(&at, format!("the Draco stream has no attribute with id {id}")));
        };
        let have = usize::from(attribute.num_components());
        if have != N {
            return Err(cx.at(&at, format!("the Draco attribute {id} has {have} components, but {name} is {N}")));
        }
        let n = self.mesh.num_points();
        let values = attribute.read_f32s(n, N);
        let scale = match (acc.normalized, acc.component) {
            (true, Component::U8) => Some(1.0 / 255.0),
            (true, Component::U16) => Some(1.0 / 65535.0),
            (true, Component::I8) => Some(1.0 / 127.0),
            (true, Component::I16) => Some(1.0 / 32767.0),
            _ => None,
        };
        let mut out = Vec::with_capacity(n);
        for row in values.chunks_exact(N) {
            let mut v = [0.0f32; N];
            for (o, &x) in v.iter_mut().zip(row) {
                *o = match scale {
                    Some(s) => (f64::from(x) * s).max(-1.0) as f32,
                    None => x,
                };
            }
            out.push(v);
        }
        Ok(Some(out))
    }
}

/// Refuses a decoded row that is not finite.
fn finite_rows<const N: usize>(t: &Tables, rows: Vec<[f32; N]>, at: &str) -> R<Vec<[f32; N]>> {
    if let Some(k) = rows.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(t.cx.at(at, format!("decoded element {k} is not finite: {:?}", rows[k])));
    }
    Ok(rows)
}
