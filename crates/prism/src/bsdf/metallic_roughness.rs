//! glTF 2.0's metallic-roughness BRDF, as the specification's Appendix B
//! defines it (and not as any one renderer approximates it):
//!
//! ```text
//! material        = mix(dielectric_brdf, metal_brdf, metallic)
//! metal_brdf      = conductor_fresnel(f0 = baseColor, bsdf = specular_brdf(α = roughness²))
//! dielectric_brdf = fresnel_mix(ior = 1.5, base = diffuse_brdf(baseColor), layer = specular_brdf(α))
//! ```
//!
//! - `specular_brdf(α) = D·V`: GGX `D = α²χ⁺(n·h)/(π((n·h)²(α² − 1) + 1)²)` and
//!   the height-correlated Smith visibility
//!   `V = G₂/(4|n·l||n·v|)`, `G₂ = χ⁺(h·l)χ⁺(h·v)/(1 + Λ(l) + Λ(v))`,
//!   `Λ(w) = (√(1 + α²tan²θ_w) − 1)/2`, which is Appendix B's
//!   `V = χ⁺χ⁺/(|n·l|√(α² + (1 − α²)(n·v)²) + |n·v|√(α² + (1 − α²)(n·l)²))`;
//! - `diffuse_brdf(c) = c/π` (Lambert);
//! - Schlick's Fresnel `F = f0 + (1 − f0)(1 − |v·h|)⁵` with the half vector:
//!   `conductor_fresnel(f0, b) = b·F(f0)` and
//!   `fresnel_mix(ior, base, layer) = (1 − F)·base + F·layer` with
//!   `f0 = ((1 − ior)/(1 + ior))²` (0.04 for glTF's 1.5; `KHR_materials_ior`
//!   gives another).
//!
//! The specification warns that `fresnel_mix` is not energy conserving (the
//! diffuse base is weighted by `1 − F` of the half vector of each pair of
//! directions, not by what the specular layer leaves over): seen at grazing
//! angles a white dielectric reflects slightly more than it receives, and a
//! rough one loses what GGX's single scattering loses. Prism renders the
//! model as written (Blender's importer gives Cycles its own Principled BSDF
//! instead); the test `white_furnace_of_appendix_b` measures both effects.
//!
//! `KHR_materials_transmission` replaces a share `transmission` of the
//! dielectric's diffuse base by a specular transmission tinted by the base
//! colour, `fresnel_mix(ior, base = mix(diffuse_brdf(baseColor),
//! specular_btdf(α)·baseColor, transmission), layer = specular_brdf(α))`.
//! Without `KHR_materials_volume` the surface is a thin wall (the
//! extension's default): light passes through unbent, so `specular_btdf` of
//! a direction below the surface is `specular_brdf` of that direction
//! mirrored to the front (the extension's thin-walled BTDF).
//!
//! Sampling: the specular layer by GGX's visible normals (Heitz 2018, the
//! normal mirrored into `wi`; for the transmission, that direction mirrored
//! below the surface), the diffuse base by the cosine, chosen with
//! probability by the share each would carry seen along `wo`'s own Fresnel
//! (`F(n·wo)`); the pdf of every direction is the sum of the lobes' pdfs so
//! weighted (one-sample MIS), and the weight is `f·|cos|/pdf`.
//!
//! The material extensions layer over that `material`, each as its
//! specification writes it (all absent leaves the value above bit for bit):
//!
//! ```text
//! KHR_materials_specular:  dielectric_brdf = fresnel_mix(f0_color = specularColor, weight = specular, …)
//!     f0 = min(f0(ior)·specularColor, 1), F = f0 + (1 − f0)(1 − |v·h|)⁵,
//!     dielectric_brdf = (1 − specular·max(F))·base + specular·F·layer
//! KHR_materials_sheen:     sheen_material = sheenColor·sheen_brdf + material·sheen_albedo_scaling
//!     sheen_albedo_scaling = min(1 − max(sheenColor)·E(n·v), 1 − max(sheenColor)·E(n·l))
//! KHR_materials_clearcoat: coated = mix(sheen_material, clearcoat_brdf, clearcoat·Fc),
//!     Fc = 0.04 + 0.96(1 − |v·n_c|)⁵, clearcoat_brdf = specular_brdf(n_c, α = clearcoatRoughness²)
//! ```
//!
//! `sheen_brdf` is the "Charlie" lobe with Conty Estevez and Kulla's
//! visibility ([`super::sheen`], with its albedo table); the coat's normal
//! `n_c` is its own normal map's, in this BSDF's frame. The coat's Fresnel
//! of `n·v` (not `v·h`, as the extension says, so that the mix conserves
//! energy) makes the coated BSDF non-reciprocal. The sheen is sampled with
//! the diffuse lobe (by the cosine), the coat by its own visible normals,
//! each chosen by its share seen along `wo`.

use super::microfacet::Microfacet;
use super::sheen;

mod volume;
use super::{BsdfSample, cosine_hemisphere_pdf, mean, reflect_about, sample_cosine_hemisphere};
use crate::math::{Color, Frame, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// The metallic-roughness BRDF at one point: every parameter already read
/// from its texture (base colour × factor × vertex colour, metallic and
/// roughness × their factors).
#[derive(Clone, Debug, PartialEq)]
pub struct MetallicRoughness {
    /// Base colour, linear RGB in [0, 1]: the diffuse albedo of the
    /// dielectric and the normal-incidence reflectance of the metal.
    pub base_color: Color,
    /// Metalness in [0, 1] (the mix of the two BRDFs).
    pub metallic: f32,
    /// Perceptual roughness in [0, 1]; GGX's α is its square.
    pub roughness: f32,
    /// Index of refraction of the dielectric (1.5; `KHR_materials_ior`).
    pub ior: f32,
    /// Share of the dielectric's diffuse base that is a thin wall's specular
    /// transmission instead (`KHR_materials_transmission`), in [0, 1].
    pub transmission: f32,
    /// Whether the transmission refracts into a closed volume
    /// (`KHR_materials_volume` with a thickness) instead of passing a thin
    /// wall: the surface is then shaded from inside too (`metallic_roughness/volume.rs`).
    pub volume: bool,
    /// `KHR_materials_specular`'s `specular`: the weight of the dielectric's
    /// specular layer, in [0, 1] (1 without the extension).
    pub specular: f32,
    /// `KHR_materials_specular`'s `specularColor`: the factor on the
    /// dielectric's f0 (white without the extension; the product with f0 is
    /// clamped to 1).
    pub specular_color: Color,
    /// `KHR_materials_sheen`'s colour, linear RGB in [0, 1] (black: no sheen).
    pub sheen_color: Color,
    /// `KHR_materials_sheen`'s roughness in [0, 1]; the lobe's α is its square.
    pub sheen_roughness: f32,
    /// `KHR_materials_clearcoat`'s intensity in [0, 1] (0: no coat).
    pub clearcoat: f32,
    /// The coat's perceptual roughness in [0, 1] (GGX α is its square).
    pub clearcoat_roughness: f32,
    /// The coat's normal in this BSDF's local frame (unit; `Z` unless the
    /// coat has its own normal map).
    pub clearcoat_normal: Vec3,
}

impl Default for MetallicRoughness {
    /// glTF's defaults: white, metallic 1, roughness 1, ior 1.5, no
    /// transmission, no extension.
    fn default() -> Self {
        Self {
            base_color: Color::ONE,
            metallic: 1.0,
            roughness: 1.0,
            ior: 1.5,
            transmission: 0.0,
            volume: false,
            specular: 1.0,
            specular_color: Color::ONE,
            sheen_color: Color::ZERO,
            sheen_roughness: 0.0,
            clearcoat: 0.0,
            clearcoat_roughness: 0.0,
            clearcoat_normal: Vec3::Z,
        }
    }
}

/// The coat's normal-incidence reflectance (ior 1.5).
const COAT_F0: f32 = 0.04;

/// The lobe probabilities of [`MetallicRoughness::sample`] from one `wo`;
/// the diffuse lobe (and the sheen, sampled with it) has the rest.
#[derive(Clone, Copy, Debug)]
struct Lobes {
    spec: f32,
    trans: f32,
    coat: f32,
}

/// The clear coat at one `wo`: its frame, distribution, and the Fresnel
/// weight `clearcoat·Fc(|wo·n_c|)`.
struct Coat {
    frame: Option<Frame>,
    mf: Microfacet,
    weight: f32,
}

impl Coat {
    #[inline]
    fn to_local(&self, v: Vec3) -> Vec3 {
        self.frame.map_or(v, |f| f.to_local(v))
    }
}

/// Schlick's Fresnel `f0 + (1 − f0)(1 − c)⁵`.
#[inline]
fn schlick(f0: Color, c: f32) -> Color {
    let k = (1.0 - c.clamp(0.0, 1.0)).powi(5);
    f0 + (Color::ONE - f0) * k
}

/// GGX's `D(m) = α²/(π((m.z)²(α² − 1) + 1)²)` for a unit `m` above the
/// surface, its denominator written `m.x² + m.y² + m.z²α²` so that it does
/// not cancel to 0 in f32 for the smallest α near the normal (where
/// [`Microfacet::d`]'s `c²(α² − 1) + 1` does; the other BSDFs are smooth
/// mirrors there).
#[inline]
fn ggx_d(alpha2: f32, m: Vec3) -> f32 {
    if m.z <= 0.0 {
        return 0.0;
    }
    let t = m.x * m.x + m.y * m.y + m.z * m.z * alpha2;
    alpha2 * FRAC_1_PI / (t * t)
}

/// Smith's `Λ` of GGX at polar cosine `z`: `(√(1 + α²tan²θ) − 1)/2`.
#[inline]
fn lambda(alpha2: f32, z: f32) -> f32 {
    let z2 = z * z;
    0.5 * ((alpha2 * (1.0 - z2).max(0.0) / z2 + 1.0).sqrt() - 1.0)
}

impl MetallicRoughness {
    /// GGX's α (clamped away from 0 by [`Microfacet::new`], so a roughness of
    /// 0 is a very sharp lobe rather than a delta).
    fn distribution(&self) -> Microfacet {
        let r = self.roughness.clamp(0.0, 1.0);
        Microfacet::ggx(r * r)
    }

    /// The dielectric's normal-incidence reflectance `((1 − ior)/(1 + ior))²`.
    pub fn f0_dielectric(&self) -> f32 {
        let r = (1.0 - self.ior) / (1.0 + self.ior);
        r * r
    }

    /// Base colour, metallic and transmission clamped to their ranges.
    fn clamped(&self) -> (Color, f32, f32) {
        let base = self.base_color.clamp(Color::ZERO, Color::ONE);
        (base, self.metallic.clamp(0.0, 1.0), self.transmission.clamp(0.0, 1.0))
    }

    /// `(specular·F_dielectric, 1 − specular·max(F_dielectric), F_metal)` at
    /// `cos = |v·h|`: the dielectric layer's weight, its base's weight, and
    /// the metal's Fresnel (`KHR_materials_specular`'s `fresnel_mix`; without
    /// it `(F, 1 − F, F_metal)`).
    #[inline]
    fn fresnels(&self, base: Color, c: f32) -> (Color, f32, Color) {
        let f0 = (Color::splat(self.f0_dielectric()) * self.specular_color.max(Color::ZERO)).min(Color::ONE);
        let f = schlick(f0, c);
        let w = self.specular.clamp(0.0, 1.0);
        (f * w, 1.0 - w * f.max_element(), schlick(base, c))
    }

    /// The sheen colour clamped to [0, 1] and its largest channel.
    #[inline]
    fn sheen(&self) -> (Color, f32) {
        let c = self.sheen_color.clamp(Color::ZERO, Color::ONE);
        (c, c.max_element())
    }

    /// The clear coat seen from `wo`, `None` without one.
    fn coat(&self, wo: Vec3) -> Option<Coat> {
        let cc = self.clearcoat.clamp(0.0, 1.0);
        if !(cc > 0.0) {
            return None;
        }
        let n = self.clearcoat_normal;
        let frame = (n != Vec3::Z).then(|| Frame::from_normal(n));
        let r = self.clearcoat_roughness.clamp(0.0, 1.0);
        let fc = COAT_F0 + (1.0 - COAT_F0) * (1.0 - wo.dot(n).abs().min(1.0)).powi(5);
        Some(Coat { frame, mf: Microfacet::ggx(r * r), weight: cc * fc })
    }

    /// The coat's `clearcoat_brdf·|cos θi|` (without its weight), in its own
    /// frame; 0 unless both directions are above it and `wi` above the surface.
    fn coat_eval(coat: &Coat, wo: Vec3, wi: Vec3) -> f32 {
        if wi.z <= 0.0 {
            return 0.0;
        }
        let (o, i) = (coat.to_local(wo), coat.to_local(wi));
        if o.z <= 0.0 || i.z <= 0.0 {
            return 0.0;
        }
        let h = (o + i).normalize();
        ggx_specular(coat.mf.alpha().powi(2), o, i, h) * wi.z
    }

    /// The coat lobe's density of `wi`.
    fn coat_pdf(coat: &Coat, wo: Vec3, wi: Vec3) -> f32 {
        if wi.z <= 0.0 {
            return 0.0;
        }
        let (o, i) = (coat.to_local(wo), coat.to_local(wi));
        if o.z <= 0.0 || i.z <= 0.0 {
            return 0.0;
        }
        reflection_pdf(&coat.mf, o, i)
    }

    /// The sheen's albedo scaling of the layers below it towards `wo` and
    /// `wi` (1 without a sheen).
    #[inline]
    fn sheen_scaling(&self, max_sheen: f32, wo: Vec3, wi: Vec3) -> f32 {
        let r = self.sheen_roughness;
        let e = sheen::albedo(wo.z, r).max(sheen::albedo(wi.z, r));
        1.0 - max_sheen * e
    }

    /// [`MetallicRoughness::eval`] of the layers under the sheen and coat
    /// (the specification's `material`), with the cosine.
    fn eval_core(&self, wo: Vec3, wi: Vec3) -> Color {
        let (base, metallic, transmission) = self.clamped();
        if wi.z < 0.0 {
            // KHR_materials_transmission's thin wall: the specular lobe of
            // the light mirrored to the front, tinted by the base colour.
            if transmission == 0.0 || metallic == 1.0 {
                return Color::ZERO;
            }
            if self.volume {
                return self.refraction_eval(wo, wi);
            }
            let mirrored = Vec3::new(wi.x, wi.y, -wi.z);
            let h = (wo + mirrored).normalize();
            let (_, kd, _) = self.fresnels(base, wo.dot(h));
            let btdf = self.specular(wo, mirrored, h);
            return Color::splat(kd) * base * (btdf * transmission * (1.0 - metallic) * mirrored.z);
        }
        let h = (wo + wi).normalize();
        let c = wo.dot(h);
        let (f_d, kd, f_m) = self.fresnels(base, c);
        let spec = self.specular(wo, wi, h);
        let dielectric = Color::splat(kd) * base * (FRAC_1_PI * (1.0 - transmission)) + f_d * spec;
        let metal = f_m * spec;
        (dielectric * (1.0 - metallic) + metal * metallic) * wi.z
    }

    /// `f(wo, wi)·|cos θi|`; zero unless `wo` is above the surface (or
    /// inside a [`MetallicRoughness::volume`]), and below it (`wi.z < 0`)
    /// the transmission.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if self.volume && wo.z < 0.0 {
            return self.eval_inside(wo, wi);
        }
        if wo.z <= 0.0 || wi.z == 0.0 {
            return Color::ZERO;
        }
        let mut f = self.eval_core(wo, wi);
        let (sheen_color, max_sheen) = self.sheen();
        if max_sheen > 0.0 {
            f *= self.sheen_scaling(max_sheen, wo, Vec3::new(wi.x, wi.y, wi.z.abs()));
            if wi.z > 0.0 {
                f += sheen_color * (sheen::brdf(sheen::alpha(self.sheen_roughness), wo, wi) * wi.z);
            }
        }
        if let Some(coat) = self.coat(wo) {
            f = f * (1.0 - coat.weight) + Color::splat(coat.weight * Self::coat_eval(&coat, wo, wi));
        }
        f
    }

    /// `specular_brdf(α) = D(h)·V(wo, wi)` (without the cosine).
    #[inline]
    fn specular(&self, wo: Vec3, wi: Vec3, h: Vec3) -> f32 {
        ggx_specular(self.distribution().alpha().powi(2), wo, wi, h)
    }

    /// The probabilities of sampling the specular reflection and the thin
    /// wall's transmission from `wo` (the diffuse lobe has the rest): their
    /// shares of what the surface would scatter seen along the normal with
    /// `wo`'s Fresnel (all to the specular lobe where the others carry
    /// nothing).
    ///
    /// Under a sheen the core's shares shrink by its albedo scaling and the
    /// sheen's `max(sheenColor)·E(n·wo)` joins the diffuse lobe; under a coat
    /// they shrink by `1 − clearcoat·Fc` and the coat has `clearcoat·Fc`
    /// (none where `wo` is below the coat's normal).
    fn lobe_probabilities(&self, wo: Vec3, coat: Option<&Coat>) -> Lobes {
        let (base, metallic, transmission) = self.clamped();
        let (f_d, kd, f_m) = self.fresnels(base, wo.z);
        let spec = mean(f_d) * (1.0 - metallic) + mean(f_m) * metallic;
        let under = mean(Color::splat(kd) * base) * (1.0 - metallic);
        let (_, max_sheen) = self.sheen();
        let (scale, sheen_share) = if max_sheen > 0.0 {
            let e = sheen::albedo(wo.z, self.sheen_roughness);
            (1.0 - max_sheen * e, max_sheen * e)
        } else {
            (1.0, 0.0)
        };
        let (keep, coat_share) = match coat {
            Some(c) if c.to_local(wo).z > 0.0 => (1.0 - c.weight, c.weight),
            Some(c) => (1.0 - c.weight, 0.0),
            None => (1.0, 0.0),
        };
        let (spec, under) = (spec * scale * keep, under * scale * keep);
        let total = spec + under + sheen_share * keep + coat_share;
        if !(total > 0.0) {
            return Lobes { spec: 1.0, trans: 0.0, coat: 0.0 };
        }
        Lobes { spec: spec / total, trans: under * transmission / total, coat: coat_share / total }
    }

    /// The specular lobe's density of `wi` (above the surface) from `wo`.
    fn specular_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        reflection_pdf(&self.distribution(), wo, wi)
    }

    /// Solid-angle pdf of [`MetallicRoughness::sample`] producing `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.volume && wo.z < 0.0 {
            return self.pdf_inside(wo, wi);
        }
        if wo.z <= 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        let coat = self.coat(wo);
        let p = self.lobe_probabilities(wo, coat.as_ref());
        if wi.z < 0.0 {
            if self.volume {
                return p.trans * self.refraction_pdf(wo, wi);
            }
            return p.trans * self.specular_pdf(wo, Vec3::new(wi.x, wi.y, -wi.z));
        }
        let mut pdf = p.spec * self.specular_pdf(wo, wi);
        if let Some(c) = &coat
            && p.coat > 0.0
        {
            pdf += p.coat * Self::coat_pdf(c, wo, wi);
        }
        pdf + (1.0 - p.spec - p.trans - p.coat) * cosine_hemisphere_pdf(wi)
    }

    /// The specular reflection, the thin wall's transmission (the specular
    /// lobe mirrored below the surface), the coat or the diffuse lobe (with
    /// the sheen), chosen by `u_lobe` with the probabilities of
    /// `lobe_probabilities`; the weight is `f·|cos|/pdf` with the pdf of all
    /// of them.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if self.volume && wo.z < 0.0 {
            return self.sample_inside(wo, u_lobe, u);
        }
        if wo.z <= 0.0 {
            return None;
        }
        let coat = self.coat(wo);
        let p = self.lobe_probabilities(wo, coat.as_ref());
        let wi = if self.volume && u_lobe >= p.spec && u_lobe < p.spec + p.trans {
            self.refraction_sample(wo, u)?
        } else if u_lobe < p.spec + p.trans {
            let m = self.distribution().sample_visible(wo, u);
            let r = reflect_about(wo, m);
            if r.z <= 0.0 {
                return None;
            }
            if u_lobe < p.spec { r } else { Vec3::new(r.x, r.y, -r.z) }
        } else if u_lobe < p.spec + p.trans + p.coat
            && let Some(c) = &coat
        {
            let o = c.to_local(wo);
            let r = reflect_about(o, c.mf.sample_visible(o, u));
            let wi = c.frame.map_or(r, |f| f.to_world(r));
            if r.z <= 0.0 || wi.z <= 0.0 {
                return None;
            }
            wi
        } else {
            let d = sample_cosine_hemisphere(u);
            if d.z <= 0.0 {
                return None;
            }
            d
        };
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        let weight = self.eval(wo, wi) / pdf;
        let eta = if self.volume && wi.z < 0.0 { self.ior } else { 1.0 };
        Some(BsdfSample { wi, weight, pdf, delta: false, eta })
    }
}

/// `D(h)·V(wo, wi)` of GGX with `α²` = `alpha2` (Appendix B's
/// `specular_brdf`, without the cosine), for `wo`, `wi` above the surface.
#[inline]
fn ggx_specular(alpha2: f32, wo: Vec3, wi: Vec3, h: Vec3) -> f32 {
    if wo.dot(h) <= 0.0 || wi.dot(h) <= 0.0 {
        return 0.0;
    }
    let g2 = 1.0 / (1.0 + lambda(alpha2, wo.z) + lambda(alpha2, wi.z));
    ggx_d(alpha2, h) * g2 / (4.0 * wo.z * wi.z)
}

/// The density of `wi` (above the surface) reflected about a visible
/// normal of `mf` from `wo`: `G1(wo, h)·max(0, wo·h)·D(h)/wo.z/(4 wo·h)`
/// ([`Microfacet::pdf_visible`] with [`ggx_d`]).
#[inline]
fn reflection_pdf(mf: &Microfacet, wo: Vec3, wi: Vec3) -> f32 {
    let h = (wo + wi).normalize();
    let c = wo.dot(h);
    if c > 0.0 {
        let visible = mf.g1(wo, h) * c.max(0.0) * ggx_d(mf.alpha().powi(2), h) / wo.z;
        visible / (4.0 * c)
    } else {
        0.0
    }
}
