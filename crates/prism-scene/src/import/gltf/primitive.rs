//! A primitive's vertices and triangles read from its accessors: POSITION,
//! NORMAL and the attributes of `attributes.rs`, its indices, and the
//! triangles of its mode (lists, strips and fans).

use super::accessor::{Accessor, Component, Tables, accessor};
use super::attributes;
use super::json::{Cx, Obj, R};
use super::{finite, same_count};

/// A primitive's vertices and triangles, from its accessors or its Draco stream.
pub(super) struct Geometry {
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    pub uvs: Option<Vec<[f32; 2]>>,
    pub uvs1: Option<Vec<[f32; 2]>>,
    pub tangents: Option<Vec<[f32; 4]>>,
    pub attributes: Vec<prism::MeshAttribute>,
    pub triangles: Vec<[u32; 3]>,
}

/// Refuses an index accessor of a type glTF does not allow indices.
pub(super) fn check_indices(acc: &Accessor, at: &str, cx: Cx<'_>) -> R<()> {
    if !matches!(acc.component, Component::U8 | Component::U16 | Component::U32)
        || acc.normalized
        || acc.type_name != "SCALAR"
    {
        return Err(cx.at(
            at,
            format!("{}; indices must be SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT", acc.describe()),
        ));
    }
    Ok(())
}

/// The triangles of a primitive of `mode` (4, 5 or 6) over `indices`; `what`
/// names them in the error for a triangle list whose length is not a multiple of 3.
pub(super) fn assemble(cx: Cx<'_>, indices: &[u32], mode: u64, at: &str, what: &str) -> R<Vec<[u32; 3]>> {
    let len = indices.len();
    Ok(match mode {
        4 => {
            if !len.is_multiple_of(3) {
                return Err(cx.at(at, format!("{len} {what} is not a multiple of 3 for TRIANGLES")));
            }
            indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()
        }
        // Strip and fan orders from the glTF specification (3.7.2.1), keeping front faces.
        5 => (0..len.saturating_sub(2)).map(|i| [indices[i], indices[i + 1 + i % 2], indices[i + 2 - i % 2]]).collect(),
        _ => (0..len.saturating_sub(2)).map(|i| [indices[i + 1], indices[i + 2], indices[0]]).collect(),
    })
}

/// A primitive's vertices and triangles, read from its accessors.
pub(super) fn read(t: &Tables, prim: &Obj, attrs: &Obj, mode: u64) -> R<Geometry> {
    let cx = t.cx;
    let n_acc = t.accessors.len();
    let attr = |key: &str| attrs.opt_index(key, "accessors", n_acc);
    let Some(pos) = attr("POSITION")? else {
        return Err(cx.at(&attrs.path, "the primitive has no POSITION attribute"));
    };
    let pos_path = attrs.key_path("POSITION");
    let pos = accessor(t, pos)?;
    if !attributes::float_or_quantized(&pos) || pos.type_name != "VEC3" {
        return Err(cx.at(&pos_path, format!("{}; POSITION must be VEC3 of {}", pos.describe(), attributes::QUANTIZED)));
    }
    let n = pos.count;
    let positions = finite::<3>(t, &pos, &pos_path)?;
    let mut normals = None;
    if let Some(a) = attr("NORMAL")? {
        let at = attrs.key_path("NORMAL");
        let acc = same_count(cx, accessor(t, a)?, &pos, &at)?;
        if !attributes::float_or_snorm(&acc) || acc.type_name != "VEC3" {
            return Err(cx.at(&at, format!("{}; NORMAL must be VEC3 of {}", acc.describe(), attributes::SNORM)));
        }
        normals = Some(finite::<3>(t, &acc, &at)?);
    }
    let uvs = attr("TEXCOORD_0")?.map(|a| attributes::texcoords(t, attrs, 0, a, &pos)).transpose()?;
    let uvs1 = attr("TEXCOORD_1")?.map(|a| attributes::texcoords(t, attrs, 1, a, &pos)).transpose()?;
    // COLOR_0 as the mesh attribute `vertex_color` (the name Mitsuba and
    // PLY give vertex colours), its alpha as `vertex_alpha`.
    let attributes = match attr("COLOR_0")? {
        Some(a) => attributes::colors(t, attrs, a, &pos)?,
        None => Vec::new(),
    };
    let tangents = attr("TANGENT")?.map(|a| attributes::tangents(t, attrs, a, &pos)).transpose()?;

    let (indices, idx_path) = match prim.opt_index("indices", "accessors", n_acc)? {
        Some(a) => {
            let at = prim.key_path("indices");
            let acc = accessor(t, a)?;
            check_indices(&acc, &at, cx)?;
            t.charge(&acc, &at)?;
            let mut indices = Vec::with_capacity(acc.count);
            for k in 0..acc.count {
                let i = acc.uint(k);
                if i as usize >= n {
                    return Err(cx.at(
                        &at,
                        format!(
                            "index {i} (element {k} of accessors[{a}]) is out of range of the {n} vertices \
                             of POSITION (accessors[{}])",
                            pos.index
                        ),
                    ));
                }
                indices.push(i);
            }
            (indices, at)
        }
        None => {
            let Ok(n32) = u32::try_from(n) else {
                return Err(cx.at(&pos_path, format!("{n} vertices: more than 32-bit indices can address")));
            };
            ((0..n32).collect(), pos_path)
        }
    };
    let what = if prim.has("indices") { "indices" } else { "vertices (no indices)" };
    let triangles = assemble(cx, &indices, mode, &idx_path, what)?;
    Ok(Geometry { positions, normals, uvs, uvs1, tangents, attributes, triangles })
}
