//! Materials: the Phong/Whitted material of the recursive ray tracer and the
//! physically based materials of the path tracer. Every parameter of a
//! physically based material is a texture ([`TextureId`]; constants are
//! constant textures, scalars read the texture's first channel). The BSDFs
//! themselves are in [`crate::bsdf`]; [`crate::integrator::surface`] turns a
//! material at a hit into one.

use crate::math::{Color, Vec3};
use crate::texture::TextureId;

/// Index of a material in [`crate::Scene::materials`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MaterialId(pub u32);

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

/// Light emitted by a surface: it becomes an area light under the path tracer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emission {
    /// Emitted radiance (linear RGB).
    pub radiance: Color,
    /// Emits from both sides; else only to the side its normal faces (Mitsuba's `area`).
    pub two_sided: bool,
}

/// Lambertian reflection (Mitsuba's `diffuse`).
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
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
pub struct Conductor {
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
pub struct Dielectric {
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
pub struct Plastic {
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

/// Every material Prism renders.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// Phong local colour with Whitted reflection and refraction.
    Phong(Phong),
    /// Lambertian.
    Diffuse(Diffuse),
    /// Metal.
    Conductor(Conductor),
    /// Glass.
    Dielectric(Dielectric),
    /// Coated diffuse.
    Plastic(Plastic),
}

impl Material {
    /// Whether surfaces with this material block shadow rays.
    #[inline]
    pub fn casts_shadow(&self) -> bool {
        match self {
            Material::Phong(m) => m.casts_shadow,
            _ => true,
        }
    }

    /// The light the surface emits.
    pub fn emission(&self) -> Option<Emission> {
        match self {
            Material::Phong(m) => m.emission,
            Material::Diffuse(m) => m.emission,
            Material::Conductor(m) => m.emission,
            Material::Dielectric(m) => m.emission,
            Material::Plastic(m) => m.emission,
        }
    }

    /// Every texture the material reads.
    pub fn textures(&self) -> Vec<TextureId> {
        match self {
            Material::Phong(m) => vec![m.base],
            Material::Diffuse(m) => vec![m.reflectance],
            Material::Conductor(m) => vec![m.eta, m.k, m.specular, m.alpha],
            Material::Dielectric(m) => vec![m.alpha, m.specular_reflectance, m.specular_transmittance],
            Material::Plastic(m) => vec![m.diffuse, m.alpha],
        }
    }

    /// What the recursive (Whitted) tracer renders for this material: Phong
    /// itself, or a Phong stand-in for a physically based material, with
    /// `constant(id)` giving a texture's value where the stand-in needs a
    /// number (documented in `docs/rendering.md`):
    /// - diffuse → `kd = 1`, no ambient, the reflectance as the base colour;
    /// - conductor → mirror reflection `kr` = the normal-incidence Fresnel
    ///   reflectance, with a highlight of exponent `2/α² − 2` when rough;
    /// - dielectric → Fresnel-split reflection and refraction at its IOR;
    /// - plastic → its base as `kd`, with a white highlight and a 4 % mirror.
    pub fn whitted(&self, constant: impl Fn(TextureId) -> Color) -> Phong {
        let exponent = |alpha: TextureId| {
            let a = constant(alpha).x.max(1e-3);
            (2.0 / (a * a) - 2.0).clamp(1.0, 1e4)
        };
        match self {
            Material::Phong(m) => m.clone(),
            Material::Diffuse(m) => {
                Phong { base: m.reflectance, ka: 0.0, kd: 1.0, ks: 0.0, emission: m.emission, ..Phong::default() }
            }
            Material::Conductor(m) => {
                let (eta, k) = (constant(m.eta), constant(m.k));
                let f0 = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
                let rough = constant(m.alpha).x > 0.0;
                Phong {
                    base: m.specular,
                    ka: 0.0,
                    kd: 0.0,
                    ks: if rough { f0.max_element() } else { 0.0 },
                    exponent: exponent(m.alpha),
                    kr: f0 * constant(m.specular),
                    emission: m.emission,
                    ..Phong::default()
                }
            }
            Material::Dielectric(m) => Phong {
                base: m.specular_transmittance,
                ka: 0.0,
                kd: 0.0,
                ks: 1.0,
                kt: constant(m.specular_transmittance),
                ior: m.int_ior / m.ext_ior,
                fresnel: true,
                emission: m.emission,
                ..Phong::default()
            },
            Material::Plastic(m) => Phong {
                base: m.diffuse,
                ka: 0.0,
                kd: 1.0,
                ks: 0.5,
                exponent: exponent(m.alpha),
                kr: Color::splat(0.04),
                emission: m.emission,
                ..Phong::default()
            },
        }
    }
}

/// Mirror direction of `d` about the unit normal `n`.
#[inline]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - 2.0 * d.dot(n) * n
}

/// Refraction of unit `d` through unit normal `n` (facing against `d`) with
/// relative index `eta = n_from / n_to`; `None` on total internal reflection.
#[inline]
pub fn refract(d: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -d.dot(n);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some((eta * d + (eta * cos_i - cos_t) * n).normalize())
}

/// Exact unpolarised Fresnel reflectance of a dielectric interface for a ray
/// arriving at `cos_i` (> 0) from a medium of index `n_i` into `n_t`; 1 on
/// total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, n_i: f32, n_t: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let eta = n_i / n_t;
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    let rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresnel_at_normal_incidence() {
        let f = fresnel_dielectric(1.0, 1.0, 1.5);
        assert!((f - 0.04).abs() < 1e-6, "{f}");
        assert!((fresnel_dielectric(1.0, 1.5, 1.0) - 0.04).abs() < 1e-6);
    }

    #[test]
    fn fresnel_grazing_is_one_and_brewster_has_no_p_part() {
        assert!((fresnel_dielectric(0.0, 1.0, 1.5) - 1.0).abs() < 1e-6);
        // At Brewster's angle rp = 0, so F = rs²/2.
        let tb = 1.5f32.atan();
        let ct = (std::f32::consts::FRAC_PI_2 - tb).cos();
        let rs = (tb.cos() - 1.5 * ct) / (tb.cos() + 1.5 * ct);
        assert!((fresnel_dielectric(tb.cos(), 1.0, 1.5) - 0.5 * rs * rs).abs() < 1e-6);
    }

    #[test]
    fn snell_law_holds() {
        let n = Vec3::Y;
        let theta = 30f32.to_radians();
        let d = Vec3::new(theta.sin(), -theta.cos(), 0.0);
        let t = refract(d, n, 1.0 / 1.5).unwrap();
        let sin_t = t.x;
        assert!((theta.sin() - 1.5 * sin_t).abs() < 1e-6);
        assert!(t.y < 0.0);
        assert!((t.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn total_internal_reflection_beyond_critical_angle() {
        let crit = (1.0f32 / 1.5).asin();
        let n = Vec3::Y;
        let below = crit - 0.01;
        let above = crit + 0.01;
        assert!(refract(Vec3::new(below.sin(), -below.cos(), 0.0), n, 1.5).is_some());
        assert!(refract(Vec3::new(above.sin(), -above.cos(), 0.0), n, 1.5).is_none());
        assert_eq!(fresnel_dielectric(above.cos(), 1.5, 1.0), 1.0);
        assert!(fresnel_dielectric(below.cos(), 1.5, 1.0) < 1.0);
    }

    #[test]
    fn reflect_mirrors() {
        assert_eq!(reflect(Vec3::new(1.0, -1.0, 0.0), Vec3::Y), Vec3::new(1.0, 1.0, 0.0));
    }
}
