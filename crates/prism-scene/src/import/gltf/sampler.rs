//! How a texture info is sampled: its texture's `sampler` (wrap modes and
//! filters, glTF 2.0 5.26), its `texCoord`, and `KHR_texture_transform`
//! (offset, rotation, scale, a `texCoord` override).
//!
//! A sampler without `minFilter` is filtered "automatically" (the
//! specification leaves it to the renderer): trilinear, so a far-away
//! texture does not shimmer. The transform is written in glTF's uv space (v
//! down, the origin at the image's top left); Prism's uvs are flipped
//! (`v' = 1 − v`), so the importer conjugates it by the flip.

use super::Warnings;
use super::accessor::Tables;
use super::json::{Obj, R, element};
use super::material::Images;
use prism::math::{Affine2, Mat2, Vec2};
use prism::{ImageSampler, TexelFilter, Wrap};

/// What a material's texture infos ask for, as they are read.
#[derive(Default)]
pub(super) struct Sampled {
    /// Per texture info key, its sampler.
    pub samplers: Vec<(String, ImageSampler)>,
    /// The uv sets past the first read, each with its `texCoord`'s path.
    pub texcoords: Vec<(String, u64)>,
}

impl Sampled {
    /// Reads the sampler of texture info `info` (under key `key`).
    pub fn read(&mut self, t: &Tables, imgs: &Images, info: &Obj, key: &str, warn: &mut Warnings) -> R<()> {
        let cx = t.cx;
        let mut s = ImageSampler::default();
        let ti = info.index("index", "textures", imgs.textures.len())?;
        let tex = element(cx, imgs.textures, ti, "textures")?;
        match tex.opt_index("sampler", "samplers", imgs.samplers.len())? {
            Some(k) => sampler(&element(cx, imgs.samplers, k, "samplers")?, &mut s)?,
            // No sampler: repeat and automatic filtering.
            None => s.mip = Some(TexelFilter::Linear),
        }
        let mut texcoord = (info.key_path("texCoord"), info.opt_uint("texCoord")?.unwrap_or(0));
        if let Some(x) = info.opt_obj("extensions")?.map(|e| e.opt_obj("KHR_texture_transform")).transpose()?.flatten()
        {
            s.transform = transform(&x)?;
            if let Some(set) = x.opt_uint("texCoord")? {
                texcoord = (x.key_path("texCoord"), set);
            }
        }
        if texcoord.1 > 1 {
            warn.add("texture(s) on TEXCOORD_2 or later read with TEXCOORD_0");
        }
        s.uv_set = u8::from(texcoord.1 == 1);
        if texcoord.1 > 0 {
            self.texcoords.push(texcoord);
        }
        self.samplers.push((key.to_owned(), s));
        Ok(())
    }
}

/// `samplers[k]`'s filters and wrap modes into `s`.
fn sampler(obj: &Obj, s: &mut ImageSampler) -> R<()> {
    let bad = |key: &str, v: u64, allowed: &str| obj.cx.at(&obj.key_path(key), format!("{v} is not {allowed}"));
    if let Some(v) = obj.opt_uint("magFilter")? {
        s.mag = match v {
            9728 => TexelFilter::Nearest,
            9729 => TexelFilter::Linear,
            _ => return Err(bad("magFilter", v, "a glTF magFilter (9728 NEAREST, 9729 LINEAR)")),
        };
    }
    (s.min, s.mip) = match obj.opt_uint("minFilter")? {
        None => (TexelFilter::Linear, Some(TexelFilter::Linear)),
        Some(9728) => (TexelFilter::Nearest, None),
        Some(9729) => (TexelFilter::Linear, None),
        Some(9984) => (TexelFilter::Nearest, Some(TexelFilter::Nearest)),
        Some(9985) => (TexelFilter::Linear, Some(TexelFilter::Nearest)),
        Some(9986) => (TexelFilter::Nearest, Some(TexelFilter::Linear)),
        Some(9987) => (TexelFilter::Linear, Some(TexelFilter::Linear)),
        Some(v) => {
            return Err(bad(
                "minFilter",
                v,
                "a glTF minFilter (9728 NEAREST, 9729 LINEAR, 9984 NEAREST_MIPMAP_NEAREST, 9985 \
                 LINEAR_MIPMAP_NEAREST, 9986 NEAREST_MIPMAP_LINEAR, 9987 LINEAR_MIPMAP_LINEAR)",
            ));
        }
    };
    for (axis, key) in ["wrapS", "wrapT"].into_iter().enumerate() {
        if let Some(v) = obj.opt_uint(key)? {
            s.wrap[axis] = match v {
                10497 => Wrap::Repeat,
                33648 => Wrap::Mirror,
                33071 => Wrap::Clamp,
                _ => {
                    return Err(bad(
                        key,
                        v,
                        "a glTF wrap mode (33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT, 10497 REPEAT)",
                    ));
                }
            };
        }
    }
    Ok(())
}

/// `KHR_texture_transform`'s `T·R·S` in glTF's uv space, conjugated by the
/// flip `(u, v) ↦ (u, 1 − v)` into Prism's. The rotation turns uv
/// counter-clockwise in glTF's (v down) space: `u' = cos·u + sin·v`,
/// `v' = −sin·u + cos·v`, as the extension's example (the lower left
/// quadrant turned clockwise) and the Khronos TextureTransformTest model
/// require (the GLSL listing in the extension reads its matrix row by row).
fn transform(x: &Obj) -> R<Affine2> {
    let offset = x.opt_floats::<2>("offset")?.unwrap_or([0.0, 0.0]);
    let rotation = x.opt_f64("rotation")?.unwrap_or(0.0);
    let scale = x.opt_floats::<2>("scale")?.unwrap_or([1.0, 1.0]);
    let (sin, cos) = rotation.sin_cos();
    let r = Mat2::from_cols(Vec2::new(cos as f32, -sin as f32), Vec2::new(sin as f32, cos as f32));
    let m = Affine2::from_translation(Vec2::new(offset[0] as f32, offset[1] as f32))
        * Affine2::from_mat2(r)
        * Affine2::from_scale(Vec2::new(scale[0] as f32, scale[1] as f32));
    let flip = Affine2::from_cols(Vec2::X, -Vec2::Y, Vec2::Y);
    let out = flip * m * flip;
    if !out.is_finite() {
        return Err(x.cx.at(&x.path, "the transform overflows f32"));
    }
    Ok(out)
}
