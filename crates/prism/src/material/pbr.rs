//! The physically based materials of the path tracer, as a scene describes
//! them: every parameter is a texture. [`crate::bsdf`] holds the BSDFs they
//! become at a hit (`crate::integrator::surface` makes one).

use super::Emission;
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
/// or rough (GGX).
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorMaterial {
    /// Real part of the index of refraction (per channel).
    pub eta: TextureId,
    /// Imaginary part, the absorption coefficient (per channel).
    pub k: TextureId,
    /// Tint multiplied into the reflection.
    pub specular: TextureId,
    /// GGX roughness α (Mitsuba's `alpha`); 0 is a perfect mirror.
    pub alpha: TextureId,
    /// Reflects on both sides.
    pub two_sided: bool,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// Glass: a smooth or rough dielectric interface.
#[derive(Clone, Debug, PartialEq)]
pub struct DielectricMaterial {
    /// Index of refraction inside.
    pub int_ior: f32,
    /// Index of refraction outside.
    pub ext_ior: f32,
    /// GGX roughness α; 0 is smooth.
    pub alpha: TextureId,
    /// Tint of the reflection.
    pub specular_reflectance: TextureId,
    /// Tint of the transmission.
    pub specular_transmittance: TextureId,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}

/// Plastic: a diffuse base under a dielectric coat (Mitsuba's `plastic`, and a
/// rough variant).
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticMaterial {
    /// Albedo of the base.
    pub diffuse: TextureId,
    /// Index of refraction of the coat.
    pub int_ior: f32,
    /// Index of refraction outside.
    pub ext_ior: f32,
    /// GGX roughness α of the coat; 0 is smooth.
    pub alpha: TextureId,
    /// Reflects on both sides.
    pub two_sided: bool,
    /// Light the surface emits.
    pub emission: Option<Emission>,
}
