//! The Phong / Whitted material of the recursive ray tracer.

use super::Emission;
use crate::math::{Color, Vec3};
use crate::texture::TextureId;

/// The Phong / Whitted material: `k1·local + k2·reflect + k3·refract`.
///
/// `local = ka·C·ambient + Σ I·(kd·C·max(0, n·l) + ks·max(0, r·l)^exponent)`
/// with base colour `C` from a texture; the specular term is not tinted by `C`.
#[derive(Clone, Debug, PartialEq)]
pub struct Phong {
    /// Base colour texture `C`.
    pub base: TextureId,
    /// Ambient weight.
    pub ka: f32,
    /// Diffuse weight.
    pub kd: f32,
    /// Specular weight.
    pub ks: f32,
    /// Specular exponent.
    pub exponent: f32,
    /// Use the Blinn half-vector `(n·h)^exponent` instead of `(r·l)^exponent`.
    pub blinn: bool,
    /// Reflection weight k2 (per channel).
    pub kr: Color,
    /// Refraction weight k3 (per channel).
    pub kt: Color,
    /// Index of refraction inside the surface (outside is 1).
    pub ior: f32,
    /// Split `kt` by exact dielectric Fresnel: `F·kt` is added to reflection and
    /// `(1 − F)·kt` refracts; on total internal reflection all of it reflects.
    pub fresnel: bool,
    /// Whether the surface blocks shadow rays.
    pub casts_shadow: bool,
    /// Light emitted by the surface (path tracer only).
    pub emission: Option<Emission>,
}

impl Default for Phong {
    fn default() -> Self {
        Self {
            base: TextureId(0),
            ka: 0.1,
            kd: 0.9,
            ks: 0.0,
            exponent: 50.0,
            blinn: false,
            kr: Vec3::ZERO,
            kt: Vec3::ZERO,
            ior: 1.5,
            fresnel: false,
            casts_shadow: true,
            emission: None,
        }
    }
}
