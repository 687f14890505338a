//! A primitive's vertex attributes: `TEXCOORD_0`, `TEXCOORD_1`, `COLOR_0`
//! and `TANGENT`, each checked against the types the glTF 2.0 specification
//! (3.7.2.1) and `KHR_mesh_quantization` allow for it, integers read as the
//! specification says (normalized ones mapped to 0..1 or −1..1,
//! `max(c / 127, −1)` for signed bytes; others as their value, which the
//! node's transform usually scales back).

use super::accessor::{Accessor, Component, Tables, accessor};
use super::json::{Obj, R};
use super::{finite, same_count};
use prism::{AttributeKind, MeshAttribute};

/// The attributes this reader takes; any other is counted in a warning.
pub(super) const READ: [&str; 6] = ["POSITION", "NORMAL", "TEXCOORD_0", "TEXCOORD_1", "COLOR_0", "TANGENT"];

/// Whether `acc` holds floats or normalized unsigned bytes or shorts, the
/// components glTF allows colours.
fn float_or_unorm(acc: &Accessor) -> bool {
    match acc.component {
        Component::F32 => !acc.normalized,
        Component::U8 | Component::U16 => acc.normalized,
        _ => false,
    }
}

/// Whether `acc` holds floats, or bytes or shorts of either sign,
/// normalized or not: what `KHR_mesh_quantization` allows positions and
/// texture coordinates.
pub(super) fn float_or_quantized(acc: &Accessor) -> bool {
    match acc.component {
        Component::F32 => !acc.normalized,
        Component::I8 | Component::U8 | Component::I16 | Component::U16 => true,
        Component::U32 => false,
    }
}

/// Whether `acc` holds floats or normalized signed bytes or shorts: what
/// `KHR_mesh_quantization` allows normals and tangents.
pub(super) fn float_or_snorm(acc: &Accessor) -> bool {
    match acc.component {
        Component::F32 => !acc.normalized,
        Component::I8 | Component::I16 => acc.normalized,
        _ => false,
    }
}

/// The types [`float_or_quantized`] allows, for messages.
pub(super) const QUANTIZED: &str =
    "FLOAT, or (KHR_mesh_quantization) BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT, normalized or not";

/// The types [`float_or_snorm`] allows, for messages.
pub(super) const SNORM: &str = "FLOAT, or (KHR_mesh_quantization) normalized BYTE or SHORT";

/// `TEXCOORD_<set>`, flipped to v up (`v' = 1 − v`).
pub(super) fn texcoords(t: &Tables, attrs: &Obj, set: u32, a: usize, pos: &Accessor) -> R<Vec<[f32; 2]>> {
    let key = format!("TEXCOORD_{set}");
    let at = attrs.key_path(&key);
    let acc = same_count(t.cx, accessor(t, a)?, pos, &at)?;
    if !float_or_quantized(&acc) || acc.type_name != "VEC2" {
        return Err(t.cx.at(&at, format!("{}; {key} must be VEC2 of {QUANTIZED}", acc.describe())));
    }
    let raw = finite::<2>(t, &acc, &at)?;
    Ok(raw.into_iter().map(|[u, v]| [u, 1.0 - v]).collect())
}

/// `COLOR_0` as linear RGB: the vertex attribute `vertex_color`, and its
/// alpha, where it has one below 1, as the 1-channel `vertex_alpha` (what
/// a material's alpha coverage is multiplied by).
pub(super) fn colors(t: &Tables, attrs: &Obj, a: usize, pos: &Accessor) -> R<Vec<MeshAttribute>> {
    let at = attrs.key_path("COLOR_0");
    let acc = same_count(t.cx, accessor(t, a)?, pos, &at)?;
    if !float_or_unorm(&acc) || !matches!(acc.type_name, "VEC3" | "VEC4") {
        return Err(t.cx.at(
            &at,
            format!(
                "{}; COLOR_0 must be VEC3 or VEC4 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
                acc.describe()
            ),
        ));
    }
    let rgba: Vec<[f32; 4]> = if acc.type_name == "VEC3" {
        finite::<3>(t, &acc, &at)?.into_iter().map(|[r, g, b]| [r, g, b, 1.0]).collect()
    } else {
        finite::<4>(t, &acc, &at)?
    };
    if let Some(k) = rgba.iter().position(|c| c.iter().any(|&x| !(0.0..=1.0).contains(&x))) {
        return Err(t.cx.at(&at, format!("element {k} of accessors[{a}] is {:?}: colours are from 0 to 1", rgba[k])));
    }
    let values = rgba.iter().flat_map(|c| [c[0], c[1], c[2]]).collect();
    let mut out = vec![MeshAttribute { name: "vertex_color".into(), kind: AttributeKind::Vertex, channels: 3, values }];
    if rgba.iter().any(|c| c[3] < 1.0) {
        let values = rgba.iter().map(|c| c[3]).collect();
        out.push(MeshAttribute { name: "vertex_alpha".into(), kind: AttributeKind::Vertex, channels: 1, values });
    }
    Ok(out)
}

/// `TANGENT`: unit xyz, `w` the bitangent's handedness ±1.
pub(super) fn tangents(t: &Tables, attrs: &Obj, a: usize, pos: &Accessor) -> R<Vec<[f32; 4]>> {
    let at = attrs.key_path("TANGENT");
    let acc = same_count(t.cx, accessor(t, a)?, pos, &at)?;
    if !float_or_snorm(&acc) || acc.type_name != "VEC4" {
        return Err(t.cx.at(&at, format!("{}; TANGENT must be VEC4 of {SNORM}", acc.describe())));
    }
    let raw = finite::<4>(t, &acc, &at)?;
    if let Some(k) = raw.iter().position(|v| v[3].abs() != 1.0) {
        return Err(t.cx.at(
            &at,
            format!("element {k} of accessors[{a}] has w = {}: a tangent's w is +1 or -1 (its handedness)", raw[k][3]),
        ));
    }
    Ok(raw)
}
