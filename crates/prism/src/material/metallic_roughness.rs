//! glTF 2.0's metallic-roughness material as a scene describes it: every
//! parameter a texture. [`crate::bsdf::MetallicRoughness`] is what it
//! becomes at a hit.

use super::Emission;
use crate::bsdf::MetallicRoughness;
use crate::math::Color;
use crate::texture::TextureId;

/// glTF's metallic-roughness material (`pbrMetallicRoughness`, with its
/// emissive and normal textures): a Lambertian base under a Schlick-weighted
/// GGX layer, mixed with a GGX metal by `metallic` (the specification's
/// Appendix B). Shaded alike from both sides.
///
/// The channels follow glTF's packing so that one texture serves both
/// scalars: `metallic` is read from a texture's **blue** channel and
/// `roughness` from its **green** one (a constant, the same in every
/// channel, gives its value to both); a glTF file's factors are the
/// texture's tint.
#[derive(Clone, Debug, PartialEq)]
pub struct MetallicRoughnessMaterial {
    /// Base colour (linear RGB): glTF's `baseColorTexture` (sRGB-decoded)
    /// times `baseColorFactor`.
    pub base_color: TextureId,
    /// Multiply the base colour by the mesh's vertex colours (glTF's
    /// `COLOR_0`) where the mesh has them.
    pub vertex_color: bool,
    /// Metalness, from the texture's blue channel.
    pub metallic: TextureId,
    /// Perceptual roughness (GGX α = roughness²), from the texture's green channel.
    pub roughness: TextureId,
    /// Index of refraction of the dielectric (1.5; `KHR_materials_ior`).
    pub ior: f32,
    /// Thin-wall transmission of the dielectric, from the texture's **red**
    /// channel (`KHR_materials_transmission`'s factor × texture).
    pub transmission: TextureId,
    /// Emitted radiance (linear RGB): glTF's `emissiveFactor` times
    /// `KHR_materials_emissive_strength`, from both sides (as Cycles' mesh
    /// lights emit); `None` when the surface does not emit.
    pub emission: Option<Emission>,
    /// What multiplies the emission over the surface: glTF's
    /// `emissiveTexture` (sRGB-decoded), read by uv.
    pub emission_texture: Option<TextureId>,
    /// A tangent-space normal map (glTF's `normalTexture`, raw values
    /// `(n + 1)/2`, +Y along the bitangent, OpenGL's convention).
    pub normal_map: Option<TextureId>,
    /// The normal map's `scale`: its X and Y are multiplied by it.
    pub normal_scale: f32,
    /// The glTF material extensions layered over the model (none by default).
    pub layers: MetallicRoughnessLayers,
}

/// glTF's material extensions on a [`MetallicRoughnessMaterial`], each
/// parameter a texture (a glTF file's factor is its tint) or absent, which
/// is the extension's default. The scalars are read from a texture's **red**
/// channel, except the clear coat's roughness, from its **green** one
/// (glTF's packing; the importer moves `specularTexture`'s and
/// `sheenRoughnessTexture`'s alpha into all three channels).
#[derive(Clone, Debug, PartialEq)]
pub struct MetallicRoughnessLayers {
    /// `KHR_materials_specular`'s `specular` (1 when absent).
    pub specular: Option<TextureId>,
    /// `KHR_materials_specular`'s `specularColor`, linear RGB (white when absent).
    pub specular_color: Option<TextureId>,
    /// `KHR_materials_sheen`'s colour, linear RGB (no sheen when absent).
    pub sheen_color: Option<TextureId>,
    /// `KHR_materials_sheen`'s roughness (0 when absent).
    pub sheen_roughness: Option<TextureId>,
    /// `KHR_materials_clearcoat`'s intensity (no coat when absent).
    pub clearcoat: Option<TextureId>,
    /// The coat's roughness, from the **green** channel (0 when absent).
    pub clearcoat_roughness: Option<TextureId>,
    /// The coat's own tangent-space normal map, in the convention of
    /// [`MetallicRoughnessMaterial::normal_map`] (the coat is flat, along the
    /// interpolated normal, when absent, whatever the base's map).
    pub clearcoat_normal_map: Option<TextureId>,
    /// That map's `scale`.
    pub clearcoat_normal_scale: f32,
    /// `KHR_materials_unlit`: the surface scatters nothing (it shows the
    /// emission its builder gives it, the base colour).
    pub unlit: bool,
    /// `KHR_materials_volume` with a thickness: the transmission refracts
    /// into the closed volume the surface bounds, which absorbs (`None`: a
    /// thin wall, the extension's default).
    pub volume: Option<Volume>,
}

/// The absorbing inside of a closed surface (`KHR_materials_volume`): white
/// light turns `attenuation_color` after `attenuation_distance` (Beer–Lambert,
/// the extension's `σ = −ln(c)/d`). The extension's thickness is a
/// rasteriser's stand-in for the distance a ray tracer measures, so it is not
/// kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume {
    /// The colour white light turns at `attenuation_distance`, each channel in [0, 1].
    pub attenuation_color: Color,
    /// The distance (world units, > 0; infinite: no absorption).
    pub attenuation_distance: f32,
}

impl Volume {
    /// The fraction of light left, per channel, after `t` inside:
    /// `c^(t/d)` (0 after an infinite distance unless `c` is 1; 1 at `t = 0`).
    #[inline]
    pub fn transmittance(&self, t: f32) -> Color {
        let d = self.attenuation_distance;
        if !(d < f32::INFINITY) {
            return Color::ONE;
        }
        let x = t / d;
        let c = self.attenuation_color.clamp(Color::ZERO, Color::ONE);
        Color::new(c.x.powf(x), c.y.powf(x), c.z.powf(x))
    }
}

impl Default for MetallicRoughnessLayers {
    fn default() -> Self {
        Self {
            specular: None,
            specular_color: None,
            sheen_color: None,
            sheen_roughness: None,
            clearcoat: None,
            clearcoat_roughness: None,
            clearcoat_normal_map: None,
            clearcoat_normal_scale: 1.0,
            unlit: false,
            volume: None,
        }
    }
}

impl MetallicRoughnessLayers {
    /// Every texture the extensions read.
    fn textures(&self) -> impl Iterator<Item = TextureId> {
        [
            self.specular,
            self.specular_color,
            self.sheen_color,
            self.sheen_roughness,
            self.clearcoat,
            self.clearcoat_roughness,
            self.clearcoat_normal_map,
        ]
        .into_iter()
        .flatten()
    }
}

impl MetallicRoughnessMaterial {
    /// The BRDF at a point whose textures `tex` reads, with the vertex colour
    /// `vertex` there (white where the mesh has none or the material does
    /// not ask for it).
    /// The coat's normal is the surface's (`Z`): the integrator tilts it by
    /// [`MetallicRoughnessLayers::clearcoat_normal_map`].
    pub fn bsdf(&self, tex: impl Fn(TextureId) -> Color, vertex: Color) -> MetallicRoughness {
        let l = &self.layers;
        if l.unlit {
            // Black, no specular layer, no metal: it scatters nothing.
            return MetallicRoughness { base_color: Color::ZERO, metallic: 0.0, specular: 0.0, ..Default::default() };
        }
        let base = tex(self.base_color);
        let d = MetallicRoughness::default();
        let or = |t: Option<TextureId>, f: fn(Color) -> f32, default: f32| t.map_or(default, |t| f(tex(t)));
        MetallicRoughness {
            base_color: if self.vertex_color { base * vertex } else { base },
            metallic: tex(self.metallic).z,
            roughness: tex(self.roughness).y,
            ior: self.ior,
            transmission: tex(self.transmission).x,
            volume: l.volume.is_some(),
            specular: or(l.specular, |c| c.x, d.specular),
            specular_color: l.specular_color.map_or(d.specular_color, &tex),
            sheen_color: l.sheen_color.map_or(d.sheen_color, &tex),
            sheen_roughness: or(l.sheen_roughness, |c| c.x, d.sheen_roughness),
            clearcoat: or(l.clearcoat, |c| c.x, d.clearcoat),
            clearcoat_roughness: or(l.clearcoat_roughness, |c| c.y, d.clearcoat_roughness),
            clearcoat_normal: d.clearcoat_normal,
        }
    }

    /// Every texture the material reads.
    pub fn textures(&self) -> Vec<TextureId> {
        let mut t = vec![self.base_color, self.metallic, self.roughness, self.transmission];
        t.extend(self.emission_texture);
        t.extend(self.normal_map);
        t.extend(self.layers.textures());
        t
    }
}
