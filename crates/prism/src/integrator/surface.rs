//! A material at a hit, made concrete for the path tracer: its textures read,
//! its BSDF in the shading frame, one- or two-sided.

use crate::bsdf::{self, Bsdf, BsdfSample};
use crate::material::{Material, Phong};
use crate::math::Frame;
use crate::math::{Color, Vec2, Vec3};
use crate::sampler::Sampler;
use crate::scene::{Hit, Scene};

/// The BSDF at one hit, in world space; it borrows what the scene `'s`
/// precomputed for its material.
#[derive(Clone, Debug)]
pub struct Surface<'s> {
    /// Local frame around the shading normal (flipped for the back of a
    /// two-sided surface).
    pub frame: Frame,
    /// The BSDF in that frame.
    pub bsdf: Bsdf<'s>,
    /// Factor on every value (a Phong component's weight over its probability).
    pub scale: Color,
    /// The direction the surface is seen from, in the local frame.
    wo: Vec3,
    /// The probability that the surface is there (a mask's opacity; 1 for
    /// every other material).
    opacity: f32,
}

impl<'s> Surface<'s> {
    /// The surface of `hit` seen from direction `wo` (unit, away from the
    /// surface). It takes one dimension of `sampler`, which chooses one
    /// component of a Phong material; for other materials it is passed over
    /// uncomputed.
    pub fn new(scene: &'s Scene, hit: &Hit, wo: Vec3, sampler: &mut Sampler) -> Self {
        let tex = |id: crate::texture::TextureId| scene.textures[id.0 as usize].eval(hit.uv, hit.p_obj);
        let scalar = |id| tex(id).x.max(0.0);
        let material_id = scene.objects[hit.object as usize].material.0 as usize;
        // A mask (or masks within masks) around the material: their opacities multiply.
        let (mut material, mut opacity) = (&scene.materials[material_id], 1.0f32);
        while let Material::Mask { opacity: o, inner } = material {
            opacity *= tex(*o).x.clamp(0.0, 1.0);
            material = inner;
        }
        let u = sampler.next_1d_if(matches!(material, Material::Phong(_)));
        let (bsdf, two_sided, scale) = match material {
            Material::Diffuse(m) => {
                (Bsdf::Diffuse(bsdf::Diffuse { reflectance: tex(m.reflectance) }), m.two_sided, Color::ONE)
            }
            Material::Conductor(m) => (
                Bsdf::Conductor(bsdf::Conductor {
                    eta: tex(m.eta),
                    k: tex(m.k),
                    specular_tint: tex(m.specular),
                    alpha: scalar(m.alpha),
                    alpha_v: None,
                    distribution: m.distribution,
                }),
                m.two_sided,
                Color::ONE,
            ),
            Material::Dielectric(m) => (
                Bsdf::Dielectric(bsdf::Dielectric {
                    eta: m.int_ior / m.ext_ior,
                    alpha: scalar(m.alpha),
                    alpha_v: None,
                    distribution: m.distribution,
                    specular_reflectance: tex(m.specular_reflectance),
                    specular_transmittance: tex(m.specular_transmittance),
                }),
                false,
                Color::ONE,
            ),
            Material::Plastic(m) => {
                let (diffuse_reflectance, specular_reflectance) = (tex(m.diffuse), tex(m.specular));
                let bsdf = match &scene.coats[material_id] {
                    Some(coat) => Bsdf::RoughPlastic(bsdf::RoughPlastic {
                        diffuse_reflectance,
                        specular_reflectance,
                        nonlinear: m.nonlinear,
                        coat,
                    }),
                    None => Bsdf::Plastic(bsdf::Plastic {
                        diffuse_reflectance,
                        specular_reflectance,
                        int_ior: m.int_ior,
                        ext_ior: m.ext_ior,
                        nonlinear: m.nonlinear,
                    }),
                };
                (bsdf, m.two_sided, Color::ONE)
            }
            // Both see their own back (two-sided by nature): the frame stays
            // on the front.
            Material::Principled(m) => (Bsdf::Principled(m.bsdf(tex)), false, Color::ONE),
            Material::PrincipledThin(m) => (Bsdf::PrincipledThin(m.bsdf(tex)), false, Color::ONE),
            Material::Phong(m) => phong(m, tex(m.base), u),
            Material::Mask { .. } => unreachable!("unwrapped above"),
        };
        let mut n = hit.ns;
        if two_sided && wo.dot(n) < 0.0 {
            n = -n;
        }
        let frame = Frame::from_normal(n);
        Self { frame, bsdf, scale: scale * opacity, wo: frame.to_local(wo), opacity }
    }

    /// Whether [`Surface::sample`] reads its `u_lobe`.
    #[inline]
    pub fn chooses_lobe(&self) -> bool {
        self.bsdf.chooses_lobe() || self.opacity < 1.0
    }

    /// `f(wo, wi)·|cos θi|` for world direction `wi`, `wo` as given to [`Surface::new`].
    #[inline]
    pub fn eval(&self, wi: Vec3) -> Color {
        self.bsdf.eval(self.wo, self.frame.to_local(wi)) * self.scale
    }

    /// Solid-angle density of [`Surface::sample`] returning world direction `wi`.
    #[inline]
    pub fn pdf(&self, wi: Vec3) -> f32 {
        self.bsdf.pdf(self.wo, self.frame.to_local(wi)) * self.opacity
    }

    /// A direction towards the light; `wi` of the result is in world space,
    /// unit to within rounding (the BSDF's local direction is, and the frame
    /// is orthonormal) and not normalised again: a square root and a division
    /// on the way to every next ray cost scene C 4 % of its time.
    #[inline]
    pub fn sample(&self, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if self.opacity < 1.0 {
            // A mask: straight through with probability 1 − opacity (Mitsuba's
            // null lobe, a delta), else the material with its own lobe choice.
            if u_lobe >= self.opacity {
                let wi = self.frame.to_world(-self.wo);
                return Some(BsdfSample { wi, weight: Color::ONE, pdf: 1.0 - self.opacity, delta: true, eta: 1.0 });
            }
            let mut s = self.bsdf.sample(self.wo, u_lobe / self.opacity, u)?;
            s.wi = self.frame.to_world(s.wi);
            // The opacity in the scale cancels its probability.
            s.weight *= self.scale / self.opacity;
            s.pdf *= self.opacity;
            return Some(s);
        }
        let mut s = self.bsdf.sample(self.wo, u_lobe, u)?;
        s.wi = self.frame.to_world(s.wi);
        s.weight *= self.scale;
        Some(s)
    }
}

/// Phong under the path tracer (documented in `docs/rendering.md`): the sum of
/// a Lambertian lobe of albedo `kd·C`, a perfect mirror of weight `kr` and a
/// smooth dielectric of weight `kt` (split by Fresnel when the material asks),
/// scaled down where the weights sum past 1 in a channel. The ambient and the
/// highlight (`ka`, `ks`) have no physical counterpart and are left out. One
/// component is chosen per hit in proportion to its weight, and its BSDF is
/// scaled by weight / probability: an unbiased estimate of the sum.
fn phong(m: &Phong, base: Color, u: f32) -> (Bsdf<'static>, bool, Color) {
    let diffuse = (base * m.kd).max(Color::ZERO);
    let (kr, kt) = (m.kr.max(Color::ZERO), m.kt.max(Color::ZERO));
    let norm = (diffuse + kr + kt).max_element().max(1.0);
    let w = [diffuse.max_element(), kr.max_element(), kt.max_element()];
    let total = w[0] + w[1] + w[2];
    if !(total > 0.0) {
        return (Bsdf::Diffuse(bsdf::Diffuse { reflectance: Color::ZERO }), true, Color::ZERO);
    }
    let pick = |i: usize| w[i] / total;
    let (i, p) = if u * total < w[0] {
        (0, pick(0))
    } else if u * total < w[0] + w[1] || w[2] == 0.0 {
        (1, pick(1))
    } else {
        (2, pick(2))
    };
    let scale = Color::ONE / (norm * p);
    match i {
        0 => (Bsdf::Diffuse(bsdf::Diffuse { reflectance: diffuse }), true, scale),
        // A perfect conductor: |k| so large that the Fresnel reflectance is 1.
        1 => (
            Bsdf::Conductor(bsdf::Conductor {
                eta: Color::ONE,
                k: Color::splat(1e4),
                specular_tint: kr,
                ..bsdf::Conductor::default()
            }),
            true,
            scale,
        ),
        _ => {
            let reflect = if m.fresnel { kt } else { Color::ZERO };
            (
                Bsdf::Dielectric(bsdf::Dielectric {
                    eta: m.ior,
                    specular_reflectance: reflect,
                    specular_transmittance: kt,
                    ..bsdf::Dielectric::default()
                }),
                false,
                scale,
            )
        }
    }
}
