//! `KHR_materials_volume` in [`MetallicRoughness`]: the transmission
//! refracts into a closed volume instead of passing a thin wall
//! ([`MetallicRoughness::volume`]).
//!
//! From outside (`wo.z > 0`) the transmission is Walter et al.'s rough
//! BTDF of GGX (α = roughness²) with the index `ior`, weighted as the
//! extension's `specular_btdf` is, by the base's Fresnel weight `kd(|wo·m|)`
//! (`fresnel_mix`'s `1 − specular·max(F)`), the base colour and
//! `(1 − metallic)·transmission`; the other lobes are the thin wall's.
//! From inside (`wo.z < 0`) the surface is the interface seen from the
//! glass: a rough dielectric of index `1/ior` with exact Fresnel (total
//! internal reflection included), its reflection weighted by
//! `(1 − metallic)·transmission` and its refraction by that times the base
//! colour (the opaque share of the surface absorbs what reaches it from
//! inside). Radiance convention as [`crate::bsdf::Dielectric`]'s: a
//! crossing's weight carries `1/η²`, and the sample's `eta` says which η.
//! What the volume absorbs on the way is the path tracer's
//! ([`crate::material::Volume`]).

use super::super::dielectric::{fresnel, refract_about};
use super::super::microfacet::Distribution;
use super::super::{BsdfSample, Dielectric};
use super::{MetallicRoughness, ggx_d};
use crate::math::{Color, Vec2, Vec3};

impl MetallicRoughness {
    /// The share of the dielectric that refracts, `(1 − metallic)·transmission`.
    fn refracting(&self) -> f32 {
        let (_, metallic, transmission) = self.clamped();
        (1.0 - metallic) * transmission
    }

    /// The interface seen from inside, its factors set as the module says.
    fn inside(&self) -> Dielectric {
        let s = self.refracting();
        let (base, ..) = self.clamped();
        Dielectric {
            eta: self.ior,
            alpha: self.distribution().alpha(),
            alpha_v: None,
            distribution: Distribution::Ggx,
            specular_reflectance: Color::splat(s),
            specular_transmittance: base * s,
        }
    }

    /// The microfacet normal (up) between `wo` above and `wi` below for
    /// refraction into the index `ior`, with `wo·m` and `wi·m`; `None` where
    /// no facet refracts one into the other.
    fn refraction_normal(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, f32, f32)> {
        let h = wo + wi * self.ior;
        let len = h.length();
        if !(len > 0.0) {
            return None;
        }
        let m = h / len * h.z.signum();
        let (om, im) = (wo.dot(m), wi.dot(m));
        (om > 0.0 && im < 0.0 && m.z > 0.0).then_some((m, om, im))
    }

    /// `f·|cos θi|` of the refraction from `wo` above to `wi` below.
    pub(super) fn refraction_eval(&self, wo: Vec3, wi: Vec3) -> Color {
        let Some((m, om, im)) = self.refraction_normal(wo, wi) else { return Color::ZERO };
        let (base, ..) = self.clamped();
        let mf = self.distribution();
        let (_, kd, _) = self.fresnels(base, om);
        let denom = om + self.ior * im;
        // D in the form that stays exact for the smallest α (`ggx_d`).
        let d = ggx_d(mf.alpha().powi(2), m);
        let value = kd * d * mf.g(wo, wi, m) * (om * im).abs() / (wo.z * denom * denom);
        base * (self.refracting() * value)
    }

    /// The refraction lobe's density of `wi` below from `wo` above (visible
    /// normals times the Jacobian of refraction), before its lobe's share.
    pub(super) fn refraction_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some((m, om, im)) = self.refraction_normal(wo, wi) else { return 0.0 };
        let denom = om + self.ior * im;
        // Visible normals' density, `G1(wo, m)·(wo·m)·D(m)/wo.z`, with `ggx_d`.
        let mf = self.distribution();
        let visible = mf.g1(wo, m) * om * ggx_d(mf.alpha().powi(2), m) / wo.z;
        visible * self.ior * self.ior * im.abs() / (denom * denom)
    }

    /// A direction refracted about a visible normal from `wo` above.
    pub(super) fn refraction_sample(&self, wo: Vec3, u: Vec2) -> Option<Vec3> {
        let m = self.distribution().sample_visible(wo, u);
        let (_, cos_t, _, eta_ti) = fresnel(wo.dot(m), self.ior);
        let wi = refract_about(wo, m, cos_t, eta_ti);
        (cos_t != 0.0 && wi.z < 0.0).then_some(wi)
    }

    /// `f·|cos θi|` from inside (`wo.z < 0`).
    pub(super) fn eval_inside(&self, wo: Vec3, wi: Vec3) -> Color {
        self.inside().eval(wo, wi)
    }

    /// The density of [`MetallicRoughness::sample`] from inside.
    pub(super) fn pdf_inside(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.inside().pdf(wo, wi)
    }

    /// A sample from inside: reflected with the interface's Fresnel
    /// probability, else refracted out.
    pub(super) fn sample_inside(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if !(self.refracting() > 0.0) {
            return None;
        }
        self.inside().sample(wo, u_lobe, u)
    }
}
