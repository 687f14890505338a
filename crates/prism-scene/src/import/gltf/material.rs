//! glTF metallic-roughness materials, mapped to Prism's metallic-roughness
//! material ([`ImportedPbr`]): the base colour factor and texture, the
//! metallic and roughness factors and their texture, the emissive factor
//! (times `KHR_materials_emissive_strength`) and texture, the normal texture
//! and its scale, `KHR_materials_ior`, `KHR_materials_transmission`'s factor
//! and texture (a thin wall: the extension's default without
//! `KHR_materials_volume`), `alphaMode` and `alphaCutoff` with the base
//! colour's alpha. The occlusion texture is not read: a path tracer
//! computes occlusion itself. Each texture's sampler (wrap modes, filters),
//! `texCoord` and `KHR_texture_transform` are read (`sampler.rs`). The
//! extensions layered over the model (specular, sheen, clearcoat, unlit)
//! are read in `layers.rs`.

use super::super::{EmbeddedImage, ImageRef, ImportedLayers, ImportedMaterial, ImportedPbr};
use super::Warnings;
use super::accessor::{Tables, view};
use super::container::{Uri, resolve_uri};
use super::json::{Obj, R, element};
use super::sampler::Sampled;
use prism::material::AlphaMode;
use serde_json::Value;
use std::path::Path;

/// The arrays a base colour texture is found through.
pub(super) struct Images<'a> {
    pub textures: &'a [Value],
    pub images: &'a [Value],
    pub samplers: &'a [Value],
    pub dir: &'a Path,
}

pub(super) fn unit(obj: &Obj, key: &str, default: f64) -> R<f64> {
    let x = obj.opt_f64(key)?.unwrap_or(default);
    if !(0.0..=1.0).contains(&x) {
        return Err(obj.cx.at(&obj.key_path(key), format!("{x} must be from 0 to 1")));
    }
    Ok(x)
}

/// Reads `materials[i]` and maps it to Phong weights; with it, the uv sets
/// past the first its textures read, each with its `texCoord`'s JSON path.
pub(super) fn material(
    t: &Tables,
    imgs: &Images,
    materials: &[Value],
    i: usize,
    warn: &mut Warnings,
) -> R<(ImportedMaterial, Vec<(String, u64)>)> {
    let mat = element(t.cx, materials, i, "materials")?;
    let mut sampled = Sampled::default();
    let mut out = ImportedMaterial {
        name: mat.opt_str("name")?.map_or_else(|| format!("material{i}"), str::to_owned),
        ..ImportedMaterial::default()
    };
    // The specification's defaults when pbrMetallicRoughness or a factor is absent.
    let (mut base, mut base_alpha, mut metallic, mut roughness) = ([1.0; 3], 1.0, 1.0, 1.0);
    let (mut metallic_roughness, mut normal, mut normal_scale) = (None, None, 1.0);
    if let Some(pbr) = mat.opt_obj("pbrMetallicRoughness")? {
        if let Some(f) = pbr.opt_floats::<4>("baseColorFactor")? {
            if let Some(k) = f.iter().position(|x| !(0.0..=1.0).contains(x)) {
                return Err(t.cx.at(&pbr.key_path(&format!("baseColorFactor[{k}]")), "must be from 0 to 1"));
            }
            base = [f[0], f[1], f[2]];
            base_alpha = f[3];
        }
        metallic = unit(&pbr, "metallicFactor", 1.0)?;
        roughness = unit(&pbr, "roughnessFactor", 1.0)?;
        match texture_at(t, imgs, &pbr, "baseColorTexture", "base colour", &mut sampled, warn)? {
            Some(ImageRef::File(p)) => out.base_texture = Some(p),
            Some(ImageRef::Embedded(e)) => out.base_texture_data = Some(e),
            None => {}
        }
        metallic_roughness =
            texture_at(t, imgs, &pbr, "metallicRoughnessTexture", "metallic-roughness", &mut sampled, warn)?;
    }
    if let Some(info) = mat.opt_obj("normalTexture")? {
        normal_scale = info.opt_f64("scale")?.unwrap_or(1.0);
        if !normal_scale.is_finite() {
            return Err(t.cx.at(&info.key_path("scale"), format!("{normal_scale} must be finite")));
        }
        sampled.read(t, imgs, &info, "normalTexture", warn)?;
        normal = texture(t, imgs, &info, "normal", warn)?;
    }
    let mut emissive = mat.opt_floats::<3>("emissiveFactor")?.unwrap_or([0.0; 3]);
    if emissive.iter().any(|&x| !(x.is_finite() && x >= 0.0)) {
        return Err(t.cx.at(&mat.key_path("emissiveFactor"), format!("{emissive:?} must be finite and >= 0")));
    }
    let emissive_texture = texture_at(t, imgs, &mat, "emissiveTexture", "emissive", &mut sampled, warn)?;
    let alpha_mode = match mat.opt_str("alphaMode")? {
        None | Some("OPAQUE") => AlphaMode::Opaque,
        Some("MASK") => AlphaMode::Mask,
        Some("BLEND") => AlphaMode::Blend,
        Some(other) => {
            return Err(t.cx.at(&mat.key_path("alphaMode"), format!("{other:?}: must be OPAQUE, MASK or BLEND")));
        }
    };
    let alpha_cutoff = mat.opt_f64("alphaCutoff")?;
    if let Some(c) = alpha_cutoff {
        if !(c.is_finite() && c >= 0.0) {
            return Err(t.cx.at(&mat.key_path("alphaCutoff"), format!("{c} must be finite and >= 0")));
        }
        if alpha_mode != AlphaMode::Mask {
            warn.add("alphaCutoff of material(s) whose alphaMode is not MASK ignored");
        }
    }
    let (mut transmission, mut ior, mut transmission_texture) = (0.0, 1.5, None);
    let mut layers = ImportedLayers::default();
    if let Some(ext) = mat.opt_obj("extensions")? {
        for name in ext.map.keys() {
            match name.as_str() {
                "KHR_materials_transmission" | "KHR_materials_ior" | "KHR_materials_emissive_strength" => {}
                n if super::layers::READ.contains(&n) => {}
                other => warn.extension(other),
            }
        }
        layers = super::layers::layers(t, imgs, &ext, &mut sampled, warn)?;
        if let Some(tr) = ext.opt_obj("KHR_materials_transmission")? {
            transmission = unit(&tr, "transmissionFactor", 0.0)?;
            transmission_texture = texture_at(t, imgs, &tr, "transmissionTexture", "transmission", &mut sampled, warn)?;
        }
        if let Some(x) = ext.opt_obj("KHR_materials_emissive_strength")? {
            let k = x.opt_f64("emissiveStrength")?.unwrap_or(1.0);
            if !(k.is_finite() && k >= 0.0) {
                return Err(t.cx.at(&x.key_path("emissiveStrength"), format!("{k} must be finite and >= 0")));
            }
            emissive = emissive.map(|e| e * k);
        }
        if let Some(x) = ext.opt_obj("KHR_materials_ior")? {
            ior = x.opt_f64("ior")?.unwrap_or(1.5);
            if ior < 1.0 {
                return Err(t.cx.at(&x.key_path("ior"), format!("{ior} must be at least 1")));
            }
        }
    }
    out.base_color = base.map(|x| x as f32);
    out.emission = emissive.map(|x| x as f32);
    out.ior = ior as f32;
    out.pbr = Some(ImportedPbr {
        metallic: metallic as f32,
        roughness: roughness as f32,
        metallic_roughness_texture: metallic_roughness,
        emissive_texture,
        normal_texture: normal,
        normal_scale: normal_scale as f32,
        transmission: transmission as f32,
        transmission_texture,
        alpha_mode,
        alpha_cutoff: alpha_cutoff.unwrap_or(0.5) as f32,
        base_alpha: base_alpha as f32,
        layers,
    });
    out.samplers = sampled.samplers;
    Ok((out, sampled.texcoords))
}

/// The texture info at `key` of `x` (a material, its `pbrMetallicRoughness`
/// or an extension object): its image, with its sampler, `texCoord` and
/// transform read into `sampled` under that key.
pub(super) fn texture_at(
    t: &Tables,
    imgs: &Images,
    x: &Obj,
    key: &str,
    what: &str,
    sampled: &mut Sampled,
    warn: &mut Warnings,
) -> R<Option<ImageRef>> {
    match x.opt_obj(key)? {
        Some(info) => {
            sampled.read(t, imgs, &info, key, warn)?;
            texture(t, imgs, &info, what, warn)
        }
        None => Ok(None),
    }
}

/// The image a texture info (`baseColorTexture`, `normalTexture`, …) names:
/// a file beside the glTF, or embedded bytes; `None` where the texture has
/// no source Prism reads. `_what` (the slot, once used in a texCoord warning)
/// stays so the calls need not change; the sampler is read by [`Sampled`].
pub(super) fn texture(t: &Tables, imgs: &Images, info: &Obj, _what: &str, warn: &mut Warnings) -> R<Option<ImageRef>> {
    let cx = t.cx;
    let ti = info.index("index", "textures", imgs.textures.len())?;
    let tex = element(cx, imgs.textures, ti, "textures")?;
    let Some(s) = tex.opt_index("source", "images", imgs.images.len())? else {
        super::extensions::texture_without_source(&tex)?;
        warn.add("texture(s) without a PNG or JPEG source ignored");
        return Ok(None);
    };
    let img = element(cx, imgs.images, s, "images")?;
    let name = img.path.clone();
    let supported = |mime: &str| matches!(mime, "image/png" | "image/jpeg");
    match (img.opt_str("uri")?, img.opt_index("bufferView", "bufferViews", t.views.len())?) {
        (Some(_), Some(_)) => Err(cx.at(&img.path, "has both uri and bufferView: an image has one or the other")),
        (None, None) => Err(cx.at(&img.path, "needs a uri or a bufferView")),
        (Some(uri), None) => match resolve_uri(cx, &img.key_path("uri"), uri, imgs.dir)? {
            Uri::Data { mime, bytes } if supported(&mime) => {
                Ok(Some(ImageRef::Embedded(EmbeddedImage { name, mime, bytes })))
            }
            Uri::Data { mime, .. } => Err(
                cx.at(&img.key_path("uri"), format!("data URI of type {mime:?}: Prism reads image/png and image/jpeg"))
            ),
            Uri::File(path) if path.is_file() => Ok(Some(ImageRef::File(path))),
            Uri::File(path) => Err(cx.at(&img.key_path("uri"), format!("image file not found: {}", path.display()))),
        },
        (None, Some(v)) => {
            let mime = img.opt_str("mimeType")?.unwrap_or("");
            if !supported(mime) {
                return Err(cx.at(
                    &img.key_path("mimeType"),
                    format!("{mime:?}: an image in a bufferView needs mimeType image/png or image/jpeg"),
                ));
            }
            let bytes = view(t, v)?.0.to_vec();
            Ok(Some(ImageRef::Embedded(EmbeddedImage { name, mime: mime.to_owned(), bytes })))
        }
    }
}
