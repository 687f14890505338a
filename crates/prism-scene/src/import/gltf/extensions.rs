//! Extension bookkeeping: the one table of the extensions this reader
//! honours, the refusal of a file that requires any other, and the one
//! warning for each other extension a file uses.
//!
//! glTF 2.0 (3.12): `extensionsRequired` lists extensions a reader must
//! understand to load the file at all; `extensionsUsed` lists every one the
//! file uses, the others having a fallback (an uncompressed accessor, a PNG
//! or JPEG `source` beside a KTX2 one) that a reader without them reads.

use super::json::{Obj, R};
use serde_json::Value;

/// The extensions Prism reads, one name a line (several engineers add to it).
pub(super) const SUPPORTED: &[&str] = &[
    "EXT_meshopt_compression",
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_materials_clearcoat",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_sheen",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_unlit",
    "KHR_materials_volume",
    "KHR_mesh_quantization",
    "KHR_meshopt_compression",
    "KHR_texture_transform",
];

/// What Prism does instead, for extensions it leaves to their fallback.
const FALLBACKS: &[(&str, &str)] = &[
    ("KHR_texture_basisu", "KTX2 images are not decoded; textures are read from their PNG or JPEG source"),
    ("EXT_texture_webp", "WebP images are not decoded; textures are read from their PNG or JPEG source"),
    ("KHR_materials_variants", "each primitive has its default material"),
    ("KHR_animation_pointer", "the file is drawn unanimated"),
];

/// What Prism does instead of extension `name`, where it has a fallback.
pub(super) fn instead(name: &str) -> Option<&'static str> {
    FALLBACKS.iter().find(|(n, _)| *n == name).map(|(_, w)| *w)
}

/// Why a file that requires `name` cannot be read, when there is more to say.
fn refusal(name: &str) -> &'static str {
    match name {
        "KHR_texture_basisu" => ": its textures are KTX2 (Basis Universal) images, which Prism does not decode",
        "EXT_texture_webp" => ": its textures are WebP images, which Prism does not decode",
        _ => "",
    }
}

/// Whether Prism reads extension `name`.
pub(super) fn supported(name: &str) -> bool {
    SUPPORTED.contains(&name)
}

/// Refuses the file's first required extension that Prism lacks.
pub(super) fn check_required(root: &Obj) -> R<()> {
    for (k, ext) in root.array("extensionsRequired")?.iter().enumerate() {
        let at = format!("extensionsRequired[{k}]");
        let Some(name) = ext.as_str() else {
            return Err(root.cx.at(&at, "expected an extension name (a string)"));
        };
        if !supported(name) {
            return Err(root.cx.at(
                &at,
                format!("the file requires extension {name}, which Prism does not support{}", refusal(name)),
            ));
        }
    }
    Ok(())
}

/// The names in `extensionsUsed` that Prism does not read, each with what
/// it does instead (where there is something to say).
pub(super) fn ignored_used(root: &Obj) -> R<Vec<(String, Option<&'static str>)>> {
    let mut out: Vec<(String, Option<&'static str>)> = Vec::new();
    for (k, ext) in root.array("extensionsUsed")?.iter().enumerate() {
        let Some(name) = ext.as_str() else {
            return Err(root.cx.at(&format!("extensionsUsed[{k}]"), "expected an extension name (a string)"));
        };
        if !supported(name) && !out.iter().any(|(n, _)| n == name) {
            let why = instead(name);
            out.push((name.to_owned(), why));
        }
    }
    Ok(out)
}

/// Refuses a texture whose only image is in a format an extension adds
/// (`KHR_texture_basisu`'s KTX2, `EXT_texture_webp`'s WebP): without a
/// `source` there is nothing Prism can draw.
pub(super) fn texture_without_source(tex: &Obj) -> R<()> {
    let Some(ext) = tex.opt_obj("extensions")? else { return Ok(()) };
    for (name, format) in
        [("KHR_texture_basisu", "a KTX2 (Basis Universal) image"), ("EXT_texture_webp", "a WebP image")]
    {
        if let Some(Value::Object(e)) = ext.map.get(name)
            && e.contains_key("source")
        {
            return Err(tex.cx.at(
                &format!("{}.{name}.source", ext.path),
                format!(
                    "the texture's only image is {format}, which Prism does not decode, and it has no PNG or JPEG \
                     `source` to fall back on"
                ),
            ));
        }
    }
    Ok(())
}
