//! glTF's material extensions layered over the metallic-roughness model
//! ([`ImportedLayers`]): `KHR_materials_specular`, `KHR_materials_sheen`,
//! `KHR_materials_clearcoat`, `KHR_materials_unlit` and
//! `KHR_materials_volume`. Each factor is
//! checked against its range with its JSON path; textures are read as the
//! base material's are.

use super::super::{ImportedClearcoat, ImportedLayers, ImportedSheen, ImportedSpecular, ImportedVolume};
use super::Warnings;
use super::accessor::Tables;
use super::json::{Obj, R};
use super::material::{Images, texture, texture_at, unit};
use super::sampler::Sampled;

/// The extensions this module reads, for the reader's list of those it ignores.
pub(super) const READ: [&str; 5] = [
    "KHR_materials_specular",
    "KHR_materials_sheen",
    "KHR_materials_clearcoat",
    "KHR_materials_unlit",
    "KHR_materials_volume",
];

/// `N` numbers at `key` of `obj`, each in `lo..=hi`, or `default`.
fn colour(t: &Tables, obj: &Obj, key: &str, default: [f64; 3], hi: f64) -> R<[f32; 3]> {
    let c = obj.opt_floats::<3>(key)?.unwrap_or(default);
    if let Some(k) = c.iter().position(|x| !(0.0..=hi).contains(x)) {
        let range = if hi.is_finite() { format!("from 0 to {hi}") } else { "at least 0".to_owned() };
        return Err(t.cx.at(&obj.key_path(&format!("{key}[{k}]")), format!("{} must be {range}", c[k])));
    }
    Ok(c.map(|x| x as f32))
}

/// The layers of material `ext` (its `extensions` object).
/// Each texture's sampler, `texCoord` and transform go to `sampled`, under
/// its glTF key.
pub(super) fn layers(
    t: &Tables,
    imgs: &Images,
    ext: &Obj,
    sampled: &mut Sampled,
    warn: &mut Warnings,
) -> R<ImportedLayers> {
    let mut out = ImportedLayers::default();
    if let Some(x) = ext.opt_obj("KHR_materials_specular")? {
        out.specular = Some(ImportedSpecular {
            factor: unit(&x, "specularFactor", 1.0)? as f32,
            texture: texture_at(t, imgs, &x, "specularTexture", "specular", sampled, warn)?,
            // May exceed 1: the product with f0 is clamped to 1.
            color: colour(t, &x, "specularColorFactor", [1.0; 3], f64::INFINITY)?,
            color_texture: texture_at(t, imgs, &x, "specularColorTexture", "specular colour", sampled, warn)?,
        });
    }
    if let Some(x) = ext.opt_obj("KHR_materials_sheen")? {
        out.sheen = Some(ImportedSheen {
            color: colour(t, &x, "sheenColorFactor", [0.0; 3], 1.0)?,
            color_texture: texture_at(t, imgs, &x, "sheenColorTexture", "sheen colour", sampled, warn)?,
            roughness: unit(&x, "sheenRoughnessFactor", 0.0)? as f32,
            roughness_texture: texture_at(t, imgs, &x, "sheenRoughnessTexture", "sheen roughness", sampled, warn)?,
        });
    }
    if let Some(x) = ext.opt_obj("KHR_materials_clearcoat")? {
        let (mut normal_texture, mut normal_scale) = (None, 1.0);
        if let Some(info) = x.opt_obj("clearcoatNormalTexture")? {
            normal_scale = info.opt_f64("scale")?.unwrap_or(1.0);
            sampled.read(t, imgs, &info, "clearcoatNormalTexture", warn)?;
            normal_texture = texture(t, imgs, &info, "clearcoat normal", warn)?;
        }
        out.clearcoat = Some(ImportedClearcoat {
            factor: unit(&x, "clearcoatFactor", 0.0)? as f32,
            texture: texture_at(t, imgs, &x, "clearcoatTexture", "clearcoat", sampled, warn)?,
            roughness: unit(&x, "clearcoatRoughnessFactor", 0.0)? as f32,
            roughness_texture: texture_at(
                t,
                imgs,
                &x,
                "clearcoatRoughnessTexture",
                "clearcoat roughness",
                sampled,
                warn,
            )?,
            normal_texture,
            normal_scale: normal_scale as f32,
        });
    }
    if let Some(x) = ext.opt_obj("KHR_materials_volume")? {
        let thickness = x.opt_f64("thicknessFactor")?.unwrap_or(0.0);
        if !(thickness >= 0.0 && thickness.is_finite()) {
            return Err(t.cx.at(&x.key_path("thicknessFactor"), format!("{thickness} must be a finite number >= 0")));
        }
        let distance = x.opt_f64("attenuationDistance")?.unwrap_or(f64::INFINITY);
        if !(distance > 0.0) {
            return Err(t.cx.at(&x.key_path("attenuationDistance"), format!("{distance} must be greater than 0")));
        }
        let attenuation_color = colour(t, &x, "attenuationColor", [1.0; 3], 1.0)?;
        // A thickness of 0 is the extension's thin wall; the thickness
        // texture only scales a rasteriser's stand-in for the distance a
        // ray measures.
        if thickness > 0.0 {
            out.volume = Some(ImportedVolume { attenuation_color, attenuation_distance: distance as f32 });
        }
    }
    if ext.opt_obj("KHR_materials_unlit")?.is_some() {
        out.unlit = true;
        if out.specular.is_some() || out.sheen.is_some() || out.clearcoat.is_some() {
            warn.add("unlit material(s) with lit extensions: the extensions ignored");
        }
    }
    Ok(out)
}
