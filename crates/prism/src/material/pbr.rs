//! The physically based materials of the path tracer, as a scene describes
//! them: every parameter is a texture. [`crate::bsdf`] holds the BSDFs they
//! become at a hit (`crate::integrator::surface` makes one).

use super::Emission;
use crate::bsdf::{Distribution, Microfacet, RoughCoat};
use crate::texture::TextureId;

/// Lambertian reflection (Mitsuba's `diffuse`).
#[derive(Clone, Debug, PartialEq)]
pub struct DiffuseMaterial {
    /// Albedo.
    pub reflectance: TextureId,
    /// Reflects on both sides (else a back face is black, as in Mitsuba).
    pub two_sided: bool,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// A metal: exact conductor Fresnel of a complex index of refraction, smooth
/// or rough (GGX or Beckmann; Mitsuba's `conductor` and `roughconductor`).
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorMaterial {
    /// Real part of the index of refraction (per channel).
    pub eta: TextureId,
    /// Imaginary part, the absorption coefficient (per channel).
    pub k: TextureId,
    /// Tint multiplied into the reflection.
    pub specular: TextureId,
    /// Roughness α (Mitsuba's `alpha`; its `alpha_u`, along the first
    /// tangent, when `alpha_v` is given); 0 is a perfect mirror.
    pub alpha: TextureId,
    /// Roughness along the second tangent (Mitsuba's `alpha_v`) of an
    /// anisotropic metal; `None` for an isotropic one.
    pub alpha_v: Option<TextureId>,
    /// The microfacet distribution where rough.
    pub distribution: Distribution,
    /// Reflects on both sides.
    pub two_sided: bool,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// Glass: a smooth or rough dielectric interface (Mitsuba's `dielectric` and
/// `roughdielectric`).
#[derive(Clone, Debug, PartialEq)]
pub struct DielectricMaterial {
    /// Index of refraction inside.
    pub int_ior: f32,
    /// Index of refraction outside.
    pub ext_ior: f32,
    /// Roughness α (along the first tangent when `alpha_v` is given); 0 is smooth.
    pub alpha: TextureId,
    /// Roughness along the second tangent of an anisotropic interface;
    /// `None` for an isotropic one.
    pub alpha_v: Option<TextureId>,
    /// The microfacet distribution where rough.
    pub distribution: Distribution,
    /// Tint of the reflection.
    pub specular_reflectance: TextureId,
    /// Tint of the transmission.
    pub specular_transmittance: TextureId,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// Plastic: a diffuse base under a dielectric coat, smooth or rough
/// (Mitsuba's `plastic` and `roughplastic`).
///
/// The roughness is one number, not a texture, as in Mitsuba: a rough coat's
/// transmittance and internal reflectance are tabulated once per material
/// ([`PlasticMaterial::rough_coat`], which the scene calls when it is built).
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticMaterial {
    /// Albedo of the base.
    pub diffuse: TextureId,
    /// Tint of the coat's reflection (Mitsuba's `specular_reflectance`); 1
    /// for physical realism.
    pub specular: TextureId,
    /// Index of refraction of the coat.
    pub int_ior: f32,
    /// Index of refraction outside.
    pub ext_ior: f32,
    /// Roughness α of the coat; 0 (or less) is smooth.
    pub alpha: f32,
    /// The microfacet distribution of a rough coat.
    pub distribution: Distribution,
    /// Account for the colour shift of light scattered inside the coat
    /// (Mitsuba's `nonlinear`): the base's albedo `R` becomes `R/(1 − R·Fdr)`
    /// instead of `R/(1 − Fdr)`.
    pub nonlinear: bool,
    /// Reflects on both sides.
    pub two_sided: bool,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

impl PlasticMaterial {
    /// Whether the coat is rough (Mitsuba's `roughplastic`).
    pub fn is_rough(&self) -> bool {
        self.alpha > 0.0
    }

    /// The rough coat's tables, `None` for a smooth coat. This integrates
    /// about a million visible-normal samples: the scene does it once per
    /// material, not per hit.
    pub fn rough_coat(&self) -> Option<RoughCoat> {
        self.is_rough()
            .then(|| RoughCoat::new(Microfacet::new(self.distribution, self.alpha), self.int_ior / self.ext_ior))
    }
}

/// What is under a [`CoatedMaterial`]'s coat.
#[derive(Clone, Debug, PartialEq)]
pub enum CoatedBase {
    /// Lambertian, of this albedo (pbrt's `coateddiffuse`).
    Diffuse {
        /// Albedo of the base.
        reflectance: TextureId,
    },
    /// A metal (pbrt's `coatedconductor`): its complex index against air,
    /// which the BSDF divides by the coat's index.
    Conductor {
        /// Real part of the metal's index of refraction (per channel).
        eta: TextureId,
        /// Imaginary part (per channel).
        k: TextureId,
        /// GGX α of the metal's surface; 0 is a mirror.
        alpha: TextureId,
    },
}

/// pbrt-v4's `coateddiffuse` and `coatedconductor`: a dielectric coat over
/// a diffuse or metal base with a scattering slab between, rendered with
/// pbrt's stochastic layered BSDF ([`crate::bsdf::Layered`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CoatedMaterial {
    /// The base.
    pub base: CoatedBase,
    /// Index of refraction of the coat (against the outside).
    pub eta: f32,
    /// GGX α of the coat; below 10⁻³ smooth.
    pub alpha: TextureId,
    /// Optical depth of the slab between coat and base.
    pub thickness: TextureId,
    /// Single-scattering albedo of the slab (0: it only absorbs).
    pub albedo: TextureId,
    /// Henyey–Greenstein asymmetry of the slab (a texture's first channel,
    /// clamped to [−1, 1]).
    pub g: TextureId,
    /// Scattering events a walk between the layers may take.
    pub max_depth: u32,
    /// Walks averaged per evaluation.
    pub samples: u32,
    /// Reflects on both sides (pbrt's are two-sided).
    pub two_sided: bool,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// A thin glass sheet (Mitsuba's `thindielectric`, pbrt-v4's
/// `thindielectric`): mirror reflection of the sheet's reflectance, the rest
/// straight through ([`crate::bsdf::ThinDielectric`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectricMaterial {
    /// Index of refraction of the sheet.
    pub int_ior: f32,
    /// Index of refraction around it.
    pub ext_ior: f32,
    /// Tint of the reflection.
    pub specular_reflectance: TextureId,
    /// Tint of the transmission.
    pub specular_transmittance: TextureId,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// Lambertian reflection and transmission (pbrt-v4's `diffusetransmission`,
/// [`crate::bsdf::DiffuseTransmission`]): each albedo is `scale` times its
/// texture, clamped to [0, 1], as pbrt reads them.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffuseTransmissionMaterial {
    /// Albedo of reflection.
    pub reflectance: TextureId,
    /// Albedo of transmission.
    pub transmittance: TextureId,
    /// Factor on both.
    pub scale: f32,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}
