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
}

impl MetallicRoughnessMaterial {
    /// The BRDF at a point whose textures `tex` reads, with the vertex colour
    /// `vertex` there (white where the mesh has none or the material does
    /// not ask for it).
    pub fn bsdf(&self, tex: impl Fn(TextureId) -> Color, vertex: Color) -> MetallicRoughness {
        let base = tex(self.base_color);
        MetallicRoughness {
            base_color: if self.vertex_color { base * vertex } else { base },
            metallic: tex(self.metallic).z,
            roughness: tex(self.roughness).y,
            ior: self.ior,
            transmission: tex(self.transmission).x,
        }
    }

    /// Every texture the material reads.
    pub fn textures(&self) -> Vec<TextureId> {
        let mut t = vec![self.base_color, self.metallic, self.roughness, self.transmission];
        t.extend(self.emission_texture);
        t.extend(self.normal_map);
        t
    }
}
