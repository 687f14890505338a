//! Physically based BSDFs for the path tracer, matching Mitsuba 3's plugins
//! (and pbrt-v4's layered BSDF, [`Layered`]).
//!
//! Pure math in a local shading frame (z = shading normal): no textures, no
//! scene. The integrator turns world directions into this frame with
//! [`Frame`](crate::math::Frame), evaluates or samples a [`Bsdf`], and turns the sampled direction
//! back.
//!
//! Conventions (pbrt's names): `wo` points away from the surface towards where
//! light goes (the viewer), `wi` towards where light comes from; both are unit
//! vectors in the local frame. Mitsuba 3 names them the other way round: its
//! `si.wi` is the direction towards the viewer and the `wo` its BSDF samples
//! points towards the light, so Prism's `eval(wo, wi)` is Mitsuba's
//! `eval(si.wi = wo, wo = wi)`. [`Bsdf::eval`] returns `f(wo, wi)·|cos θi|`.
//! Diffuse, conductor and the plastics are **one-sided**: they are black when
//! `wo.z ≤ 0` or `wi.z ≤ 0` (a caller makes a surface two-sided by flipping
//! both vectors' z). Dielectrics are two-sided by nature: `wo.z < 0` means the
//! ray is inside the medium of index `eta`; so are thin sheets and diffuse
//! transmitters, whose faces are alike.
//!
//! Radiance transport: light refracted into a denser medium is compressed
//! into a smaller solid angle, so radiance transmitted across an interface is
//! scaled by `1/η²` where η is the relative index crossed (Mitsuba's
//! `TransportMode::Radiance`, Veach's thesis §5.2). [`BsdfSample::eta`]
//! reports that η so an integrator can undo the factor for Russian roulette.

mod conductor;
mod dielectric;
mod diffuse;
mod diffuse_transmission;
mod layer;
mod layered;
mod metallic_roughness;
pub mod microfacet;
mod plastic;
mod principled;
mod principled_parts;
mod principled_thin;
mod roughplastic;
mod sheen;
mod special;
mod thin_dielectric;

#[cfg(test)]
pub(crate) mod chi2;
#[cfg(test)]
mod layered_tests;
#[cfg(test)]
mod metallic_roughness_ext_tests;
#[cfg(test)]
mod metallic_roughness_tests;
#[cfg(test)]
mod metallic_roughness_volume_tests;
#[cfg(test)]
mod microfacet_tests;
#[cfg(test)]
mod principled_tests;
#[cfg(test)]
mod roughplastic_tests;
#[cfg(test)]
mod tests;

pub use conductor::{Conductor, METALS, fresnel_conductor, metal};
pub use dielectric::{Dielectric, fresnel};
pub use diffuse::Diffuse;
pub use diffuse_transmission::DiffuseTransmission;
pub use layer::LayerBase;
pub use layered::Layered;
pub use metallic_roughness::MetallicRoughness;
pub use microfacet::{Distribution, Microfacet};
pub use plastic::{Plastic, fresnel_diffuse_reflectance};
pub use principled::{Principled, PrincipledRates, specular_to_eta};
pub use principled_thin::{PrincipledThin, PrincipledThinRates};
pub use roughplastic::{COAT_TABLE_SIZE, RoughCoat, RoughPlastic};
pub use thin_dielectric::{ThinDielectric, sheet_reflectance, sheet_reflectance_pbrt};

use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// The result of [`Bsdf::sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// Sampled direction towards the light, local frame, unit.
    pub wi: Vec3,
    /// `f(wo, wi)·|cos θi| / pdf`: the path throughput factor.
    pub weight: Color,
    /// Solid-angle pdf of `wi`; for a delta lobe the discrete probability of
    /// having chosen that lobe.
    pub pdf: f32,
    /// Whether `wi` came from a delta (specular) lobe.
    pub delta: bool,
    /// Relative index of refraction crossed: 1 for reflection, η (entering)
    /// or 1/η (leaving) for transmission. The weight of a transmission
    /// contains `1/eta²` (radiance transport).
    pub eta: f32,
}

/// Every BSDF the path tracer knows: a closed set, dispatched by `match`.
/// It borrows, for `'a`, what the scene precomputed for it (a rough
/// plastic's coat tables), so making one at a hit copies no table.
#[derive(Clone, Debug, PartialEq)]
pub enum Bsdf<'a> {
    /// Lambertian reflection.
    Diffuse(Diffuse),
    /// Metal: smooth mirror or GGX/Beckmann microfacets with complex-IOR Fresnel.
    Conductor(Conductor),
    /// Glass-like interface: smooth or rough (Walter et al. 2007).
    Dielectric(Dielectric),
    /// Smooth dielectric coat over a Lambertian base (Mitsuba's `plastic`).
    Plastic(Plastic),
    /// Rough dielectric coat over a Lambertian base (Mitsuba's `roughplastic`).
    RoughPlastic(RoughPlastic<'a>),
    /// pbrt-v4's stochastic layered BSDF: a dielectric coat over a diffuse
    /// or conductor base (`coateddiffuse`, `coatedconductor`).
    Layered(Layered),
    /// Disney's principled BSDF (Mitsuba's `principled`).
    Principled(Principled),
    /// Disney's thin-sheet principled BSDF (Mitsuba's `principledthin`).
    PrincipledThin(PrincipledThin),
    /// glTF 2.0's metallic-roughness BRDF (the specification's Appendix B).
    MetallicRoughness(MetallicRoughness),
    /// A thin glass sheet: mirror reflection and straight transmission
    /// (Mitsuba's `thindielectric`, pbrt-v4's `thindielectric`).
    ThinDielectric(ThinDielectric),
    /// Lambertian reflection and transmission (pbrt-v4's `diffusetransmission`).
    DiffuseTransmission(DiffuseTransmission),
}

impl Bsdf<'_> {
    /// `f(wo, wi)·|cos θi|` in the local frame; 0 for delta lobes.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        match self {
            Bsdf::Diffuse(b) => b.eval(wo, wi),
            Bsdf::Conductor(b) => b.eval(wo, wi),
            Bsdf::Dielectric(b) => b.eval(wo, wi),
            Bsdf::Plastic(b) => b.eval(wo, wi),
            Bsdf::RoughPlastic(b) => b.eval(wo, wi),
            Bsdf::Layered(b) => b.eval(wo, wi),
            Bsdf::Principled(b) => b.eval(wo, wi),
            Bsdf::PrincipledThin(b) => b.eval(wo, wi),
            Bsdf::MetallicRoughness(b) => b.eval(wo, wi),
            Bsdf::ThinDielectric(b) => b.eval(wo, wi),
            Bsdf::DiffuseTransmission(b) => b.eval(wo, wi),
        }
    }

    /// Solid-angle pdf of [`Bsdf::sample`] producing `wi`; delta lobes excluded.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(wo, wi),
            Bsdf::Conductor(b) => b.pdf(wo, wi),
            Bsdf::Dielectric(b) => b.pdf(wo, wi),
            Bsdf::Plastic(b) => b.pdf(wo, wi),
            Bsdf::RoughPlastic(b) => b.pdf(wo, wi),
            Bsdf::Layered(b) => b.pdf(wo, wi),
            Bsdf::Principled(b) => b.pdf(wo, wi),
            Bsdf::PrincipledThin(b) => b.pdf(wo, wi),
            Bsdf::MetallicRoughness(b) => b.pdf(wo, wi),
            Bsdf::ThinDielectric(b) => b.pdf(wo, wi),
            Bsdf::DiffuseTransmission(b) => b.pdf(wo, wi),
        }
    }

    /// Samples `wi` given `wo`: `u_lobe` picks a lobe, `u` the direction.
    /// `None` when the sample carries no energy (back face, shadowed, below
    /// the horizon).
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse(b) => b.sample(wo, u),
            Bsdf::Conductor(b) => b.sample(wo, u),
            Bsdf::Dielectric(b) => b.sample(wo, u_lobe, u),
            Bsdf::Plastic(b) => b.sample(wo, u_lobe, u),
            Bsdf::RoughPlastic(b) => b.sample(wo, u_lobe, u),
            Bsdf::Layered(b) => b.sample(wo, u_lobe, u),
            Bsdf::Principled(b) => b.sample(wo, u_lobe, u),
            Bsdf::PrincipledThin(b) => b.sample(wo, u_lobe, u),
            Bsdf::MetallicRoughness(b) => b.sample(wo, u_lobe, u),
            Bsdf::ThinDielectric(b) => b.sample(wo, u_lobe, u),
            Bsdf::DiffuseTransmission(b) => b.sample(wo, u_lobe, u),
        }
    }

    /// Whether [`Bsdf::sample`] reads its `u_lobe`.
    #[inline]
    pub fn chooses_lobe(&self) -> bool {
        matches!(
            self,
            Bsdf::Dielectric(_)
                | Bsdf::Plastic(_)
                | Bsdf::RoughPlastic(_)
                | Bsdf::Layered(_)
                | Bsdf::Principled(_)
                | Bsdf::PrincipledThin(_)
                | Bsdf::MetallicRoughness(_)
                | Bsdf::ThinDielectric(_)
                | Bsdf::DiffuseTransmission(_)
        )
    }

    /// Whether every lobe is a delta (no next-event estimation possible).
    pub fn is_delta(&self) -> bool {
        match self {
            Bsdf::Diffuse(_) => false,
            Bsdf::Conductor(b) => b.is_smooth(),
            Bsdf::Dielectric(b) => b.is_smooth(),
            Bsdf::Plastic(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::Principled(_)
            | Bsdf::PrincipledThin(_)
            | Bsdf::MetallicRoughness(_)
            | Bsdf::DiffuseTransmission(_) => false,
            Bsdf::Layered(b) => b.is_delta(),
            Bsdf::ThinDielectric(_) => true,
        }
    }

    /// Whether light can pass through the surface.
    pub fn has_transmission(&self) -> bool {
        match self {
            Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) => true,
            Bsdf::DiffuseTransmission(b) => b.transmittance.max_element() > 0.0,
            Bsdf::Principled(b) => b.spec_trans > 0.0 && b.metallic < 1.0,
            Bsdf::PrincipledThin(b) => b.spec_trans > 0.0 || b.diff_trans > 0.0,
            Bsdf::MetallicRoughness(b) => b.transmission > 0.0 && b.metallic < 1.0,
            _ => false,
        }
    }
}

/// Mirror of `v` about the local normal.
#[inline]
pub(crate) fn reflect_local(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, -v.y, v.z)
}

/// Mirror of `v` about the unit normal `m`, on `m`'s side (`2(v·m)m − v`).
#[inline]
pub(crate) fn reflect_about(v: Vec3, m: Vec3) -> Vec3 {
    2.0 * v.dot(m) * m - v
}

/// Cosine-weighted direction on the upper hemisphere (Shirley–Chiu concentric
/// disk, lifted), pdf `cos θ / π`.
pub(crate) fn sample_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = crate::sampler::square_to_disk(u);
    Vec3::new(d.x, d.y, (1.0 - d.x * d.x - d.y * d.y).max(0.0).sqrt())
}

/// Pdf of [`sample_cosine_hemisphere`].
#[inline]
pub(crate) fn cosine_hemisphere_pdf(v: Vec3) -> f32 {
    v.z.max(0.0) * FRAC_1_PI
}

/// Mean of a colour's channels (Mitsuba's `Texture::mean` for a constant).
#[inline]
pub(crate) fn mean(c: Color) -> f32 {
    (c.x + c.y + c.z) / 3.0
}
