//! A material at a hit, made concrete for the path tracer: its textures read,
//! its BSDF in the shading frame, one- or two-sided.

use super::blend::Blend;
use crate::bsdf::{self, Bsdf, BsdfSample};
use crate::material::{BlendMode, CoatedBase, Material, Phong};
use crate::math::Frame;
use crate::math::{Color, Vec2, Vec3};
use crate::sampler::Sampler;
use crate::scene::{Hit, Scene};

/// The BSDF at one hit, in world space; it borrows what the scene `'s`
/// precomputed for its material.
#[derive(Clone, Debug)]
pub struct Surface<'s> {
    /// The probability that the surface is there (a mask's opacity; 1 for
    /// every other material).
    opacity: f32,
    /// One BSDF, or a mixture of two surfaces.
    body: Body<'s>,
}

/// What a [`Surface`] is made of. The leaf stays inline: it is every hit's
/// surface, made on the stack; only a blend allocates.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
enum Body<'s> {
    Leaf(Leaf<'s>),
    /// Mitsuba's `blendbsdf` (a blend of [`BlendMode::Mixture`]).
    Blend(Box<Blend<'s>>),
}

/// One BSDF in its frame.
#[derive(Clone, Debug)]
pub(super) struct Leaf<'s> {
    /// Local frame around the shading normal (flipped for the back of a
    /// two-sided surface).
    frame: Frame,
    /// The BSDF in that frame.
    bsdf: Bsdf<'s>,
    /// Factor on every value (a Phong component's weight over its
    /// probability, times the opacity).
    scale: Color,
    /// The direction the surface is seen from, in the local frame.
    wo: Vec3,
    /// A normal or bump map's tilted frame: `frame` is the tilted one, this
    /// the unperturbed one and the factor it needs.
    perturbed: Option<Perturbed>,
}

/// What a normal or bump map adds to a surface (Mitsuba's `PerturbedBSDF`):
/// the unperturbed shading frame, in which a direction must lie on the same
/// side as in the tilted one, and the shadowing term of the tilt.
#[derive(Clone, Copy, Debug)]
struct Perturbed {
    /// The shading frame before the tilt.
    base: Frame,
    /// `α²` of Estevez et al.'s shadowing term (`min(tan²θ_n/8, 1)` of the
    /// tilted normal in the base frame).
    alpha2: f32,
}

impl Perturbed {
    /// The factor on `f` towards world direction `wi`, 0 where `wi` (local
    /// `wi_p` in the tilted frame) is on opposite sides of the two frames:
    /// Estevez et al. 2019, "A Microfacet-Based Shadowing Function to Solve
    /// the Bump Terminator Problem", `2/(1 + √(1 + α² tan²θ))` of `wi` in the
    /// base frame.
    #[inline]
    fn factor(&self, wi: Vec3, wi_p: Vec3) -> f32 {
        let z = self.base.n.dot(wi);
        if !(z * wi_p.z > 0.0) {
            return 0.0;
        }
        let z2 = z * z;
        let tan2 = (1.0 - z2).max(0.0) / z2;
        2.0 / (1.0 + (1.0 + self.alpha2 * tan2).sqrt())
    }
}

/// A perturbation of the shading normal, in the base frame.
#[derive(Clone, Copy)]
enum Tilt {
    /// A normal map's `2c − 1`.
    Normal(Vec3),
    /// A bump map's texture gradient times its scale.
    Bump(Vec2),
}

impl<'s> Surface<'s> {
    /// The surface of `hit` seen from direction `wo` (unit, away from the
    /// surface). It takes one dimension of `sampler` for each BSDF it is
    /// made of, which chooses one component of a Phong material and keys a
    /// coated material's walks (for other materials it is passed over
    /// uncomputed), and one more for each stochastic blend it passes.
    pub fn new(scene: &'s Scene, hit: &Hit, wo: Vec3, sampler: &mut Sampler) -> Self {
        let material_id = scene.objects[hit.object as usize].material.0 as usize;
        Self::of(scene, hit, wo, sampler, &scene.materials[material_id], Some(material_id), [None, None])
    }

    /// The surface of `material` at `hit`, inside the tilts of the normal
    /// and bump maps around it; `id` is its index in the scene's materials,
    /// where the scene made its coat tables if it is a rough plastic (none
    /// for the materials of a blend: a rough plastic finds its tables among
    /// those made for them).
    fn of(
        scene: &'s Scene,
        hit: &Hit,
        wo: Vec3,
        sampler: &mut Sampler,
        material: &'s Material,
        mut id: Option<usize>,
        mut tilts: [Option<Tilt>; 2],
    ) -> Self {
        let tex = |id: crate::texture::TextureId| scene.texture_at(id, hit);
        let scalar = |id| tex(id).x.max(0.0);
        // Masks around the material: their opacities multiply. Normal and
        // bump maps: their tilts apply in turn, the outermost first. A
        // stochastic blend: one of its materials, as pbrt-v4 chooses it.
        let (mut wrapped, mut opacity) = (material, 1.0f32);
        let material = loop {
            wrapped = match wrapped {
                Material::Mask { opacity: o, inner } => {
                    opacity *= tex(*o).x.clamp(0.0, 1.0);
                    inner
                }
                // Coverage was tested where the ray met the surface: here it is there.
                Material::Alpha { inner, .. } => inner,
                Material::NormalMap { normals, inner } => {
                    push_tilt(&mut tilts, Tilt::Normal(tex(*normals) * 2.0 - Vec3::ONE));
                    inner
                }
                Material::BumpMap { height, scale, inner } => {
                    push_tilt(&mut tilts, Tilt::Bump(*scale * scene.textures[height.0 as usize].gradient(hit.uv)));
                    inner
                }
                Material::Blend(b) if b.mode == BlendMode::Stochastic => {
                    id = None;
                    b.choose(tex(b.weight).x, sampler.next_1d())
                }
                m => break m,
            };
        };
        if let Material::Blend(b) = material {
            // Mitsuba's blendbsdf: both surfaces, each in the frame its own
            // material makes inside the tilts around the blend.
            let weight = tex(b.weight).x.clamp(0.0, 1.0);
            let first = Self::of(scene, hit, wo, sampler, &b.materials[0], None, tilts);
            let second = Self::of(scene, hit, wo, sampler, &b.materials[1], None, tilts);
            return Self { opacity, body: Body::Blend(Box::new(Blend { weight, parts: [first, second], wo })) };
        }
        // A Phong material chooses a component by it; a layered BSDF takes
        // its bits as the key of its walks (so they follow the pixel's stream).
        let u = sampler.next_1d_if(matches!(material, Material::Phong(_) | Material::Coated(_)));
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
                    alpha_v: m.alpha_v.map(scalar),
                    distribution: m.distribution,
                }),
                m.two_sided,
                Color::ONE,
            ),
            Material::Dielectric(m) => (
                Bsdf::Dielectric(bsdf::Dielectric {
                    eta: m.int_ior / m.ext_ior,
                    alpha: scalar(m.alpha),
                    alpha_v: m.alpha_v.map(scalar),
                    distribution: m.distribution,
                    specular_reflectance: tex(m.specular_reflectance),
                    specular_transmittance: tex(m.specular_transmittance),
                }),
                false,
                Color::ONE,
            ),
            Material::Plastic(m) => {
                let (diffuse_reflectance, specular_reflectance) = (tex(m.diffuse), tex(m.specular));
                let coat = match id {
                    Some(id) => scene.coats[id].as_ref(),
                    None if m.is_rough() => scene.nested_coat(m),
                    None => None,
                };
                let bsdf = match coat {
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
            Material::Coated(m) => {
                let base = match m.base {
                    CoatedBase::Diffuse { reflectance } => {
                        bsdf::LayerBase::Diffuse { reflectance: tex(reflectance).clamp(Color::ZERO, Color::ONE) }
                    }
                    // pbrt-v4 takes the metal's index relative to the coat.
                    CoatedBase::Conductor { eta, k, alpha } => {
                        bsdf::LayerBase::Conductor { eta: tex(eta) / m.eta, k: tex(k) / m.eta, alpha: scalar(alpha) }
                    }
                };
                let layered = bsdf::Layered {
                    eta: m.eta,
                    alpha: scalar(m.alpha),
                    base,
                    thickness: scalar(m.thickness),
                    albedo: tex(m.albedo).clamp(Color::ZERO, Color::ONE),
                    g: tex(m.g).x.clamp(-1.0, 1.0),
                    max_depth: m.max_depth,
                    samples: m.samples,
                    key: u.to_bits(),
                };
                (Bsdf::Layered(layered), m.two_sided, Color::ONE)
            }
            // Both see their own back (two-sided by nature): the frame stays
            // on the front.
            Material::Principled(m) => (Bsdf::Principled(m.bsdf(tex)), false, Color::ONE),
            Material::PrincipledThin(m) => (Bsdf::PrincipledThin(m.bsdf(tex)), false, Color::ONE),
            Material::MetallicRoughness(m) => {
                let vertex = if m.vertex_color { scene.vertex_color(hit) } else { Color::ONE };
                // Two-sided unless it bounds a volume, whose inside is its own.
                (Bsdf::MetallicRoughness(m.bsdf(tex, vertex)), m.layers.volume.is_none(), Color::ONE)
            }
            Material::ThinDielectric(m) => (
                Bsdf::ThinDielectric(bsdf::ThinDielectric {
                    eta: m.int_ior / m.ext_ior,
                    specular_reflectance: tex(m.specular_reflectance),
                    specular_transmittance: tex(m.specular_transmittance),
                }),
                false,
                Color::ONE,
            ),
            // pbrt-v4 clamps each albedo, after its scale, to [0, 1].
            Material::DiffuseTransmission(m) => {
                let albedo = |id| (tex(id) * m.scale).clamp(Color::ZERO, Color::ONE);
                let b = bsdf::DiffuseTransmission {
                    reflectance: albedo(m.reflectance),
                    transmittance: albedo(m.transmittance),
                };
                (Bsdf::DiffuseTransmission(b), false, Color::ONE)
            }
            Material::Phong(m) => phong(m, tex(m.base), u),
            Material::Mask { .. }
            | Material::Alpha { .. }
            | Material::NormalMap { .. }
            | Material::BumpMap { .. }
            | Material::Blend(_) => {
                unreachable!("unwrapped above")
            }
        };
        let flip = two_sided && wo.dot(hit.ns) < 0.0;
        let scale = scale * opacity;
        if !scene.aux[hit.object as usize].needs_tangents {
            let frame = Frame::from_normal(if flip { -hit.ns } else { hit.ns });
            let leaf = Leaf { frame, bsdf, scale, wo: frame.to_local(wo), perturbed: None };
            return Self { opacity, body: Body::Leaf(leaf) };
        }
        // Mitsuba's shading frame: `dp/du` made orthogonal to the shading
        // normal (a basis around it where `dp/du` is zero), the second
        // tangent `n × s`; a two-sided surface seen from behind mirrors z.
        let n = hit.ns;
        let s = if hit.dp_du == Vec3::ZERO {
            crate::math::basis(n).0
        } else {
            (hit.dp_du - n * n.dot(hit.dp_du)).normalize()
        };
        let mut frame = Frame { s, t: n.cross(s), n };
        if flip {
            frame.n = -n;
        }
        if let Material::MetallicRoughness(m) = material
            && let Some(map) = m.normal_map
        {
            push_tilt(&mut tilts, Tilt::Normal(gltf_normal(tex(map), m.normal_scale, frame.t.dot(hit.dp_dv), flip)));
        }
        // KHR_materials_clearcoat's own normal map tilts the coat alone, in
        // the same tangent frame as the base's map.
        let coat_normal = match material {
            Material::MetallicRoughness(m) if !m.layers.unlit => m.layers.clearcoat_normal_map.map(|map| {
                let n = gltf_normal(tex(map), m.layers.clearcoat_normal_scale, frame.t.dot(hit.dp_dv), flip);
                tilted_frame(&frame, hit, Tilt::Normal(n), frame.to_local(wo)).0.n
            }),
            _ => None,
        };
        let mut perturbed = None;
        for tilt in tilts.into_iter().flatten() {
            let wo_local = frame.to_local(wo);
            let tilted = tilted_frame(&frame, hit, tilt, wo_local);
            perturbed = Some(Perturbed { base: frame, alpha2: tilted.1 });
            frame = tilted.0;
        }
        let mut bsdf = bsdf;
        if let (Some(n), Bsdf::MetallicRoughness(b)) = (coat_normal, &mut bsdf) {
            b.clearcoat_normal = frame.to_local(n).normalize();
        }
        Self { opacity, body: Body::Leaf(Leaf { frame, bsdf, scale, wo: frame.to_local(wo), perturbed }) }
    }

    /// Whether [`Surface::sample`] reads its `u_lobe`.
    #[inline]
    pub fn chooses_lobe(&self) -> bool {
        self.opacity < 1.0
            || match &self.body {
                Body::Leaf(l) => l.bsdf.chooses_lobe(),
                Body::Blend(_) => true,
            }
    }

    /// Whether every lobe is a delta, so that no light can be sampled
    /// towards it (a blend: every lobe of both parts; a mask's pass-through
    /// is not counted).
    #[inline]
    pub fn is_delta(&self) -> bool {
        match &self.body {
            Body::Leaf(l) => l.bsdf.is_delta(),
            Body::Blend(b) => b.parts.iter().all(Surface::is_delta),
        }
    }

    /// `f(wo, wi)·|cos θi|` for world direction `wi`, `wo` as given to [`Surface::new`].
    #[inline]
    pub fn eval(&self, wi: Vec3) -> Color {
        match &self.body {
            Body::Leaf(l) => l.eval(wi),
            Body::Blend(b) => b.eval(wi) * self.opacity,
        }
    }

    /// Solid-angle density of [`Surface::sample`] returning world direction `wi`.
    #[inline]
    pub fn pdf(&self, wi: Vec3) -> f32 {
        let p = match &self.body {
            Body::Leaf(l) => l.pdf(wi),
            Body::Blend(b) => b.pdf(wi),
        };
        p * self.opacity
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
                let wi = match &self.body {
                    Body::Leaf(l) => l.frame.to_world(-l.wo),
                    Body::Blend(b) => -b.wo,
                };
                return Some(BsdfSample { wi, weight: Color::ONE, pdf: 1.0 - self.opacity, delta: true, eta: 1.0 });
            }
            let u_lobe = u_lobe / self.opacity;
            let mut s = match &self.body {
                // The opacity in the scale cancels its probability.
                Body::Leaf(l) => l.sample(u_lobe, u, l.scale / self.opacity)?,
                Body::Blend(b) => b.sample(u_lobe, u)?,
            };
            s.pdf *= self.opacity;
            return Some(s);
        }
        match &self.body {
            Body::Leaf(l) => l.sample(u_lobe, u, l.scale),
            Body::Blend(b) => b.sample(u_lobe, u),
        }
    }
}

impl Leaf<'_> {
    #[inline]
    fn eval(&self, wi: Vec3) -> Color {
        let local = self.frame.to_local(wi);
        let f = self.bsdf.eval(self.wo, local) * self.scale;
        match &self.perturbed {
            None => f,
            Some(p) => f * p.factor(wi, local),
        }
    }

    /// The density without the opacity.
    #[inline]
    fn pdf(&self, wi: Vec3) -> f32 {
        let local = self.frame.to_local(wi);
        if let Some(p) = &self.perturbed
            && !(p.base.n.dot(wi) * local.z > 0.0)
        {
            return 0.0;
        }
        self.bsdf.pdf(self.wo, local)
    }

    /// A sample of the BSDF in world space, its weight times `factor`; the
    /// pdf without the opacity.
    #[inline]
    fn sample(&self, u_lobe: f32, u: Vec2, factor: Color) -> Option<BsdfSample> {
        let mut s = self.bsdf.sample(self.wo, u_lobe, u)?;
        let local = s.wi;
        s.wi = self.frame.to_world(local);
        s.weight *= factor;
        self.unperturb(s, local)
    }

    /// A sample of the tilted frame's BSDF as Mitsuba's perturbed BSDFs
    /// return it: none where the direction changes side between the tilted
    /// and the base frame, else its weight times the shadowing term.
    #[inline]
    fn unperturb(&self, mut s: BsdfSample, local: Vec3) -> Option<BsdfSample> {
        if let Some(p) = &self.perturbed {
            let k = p.factor(s.wi, local);
            if k == 0.0 {
                return None;
            }
            s.weight *= k;
        }
        Some(s)
    }
}

/// A glTF normal map's texel `c` as a normal in the shading frame `(s, n × s,
/// n)`: `2c − 1` with X and Y times `scale`, its Y along the bitangent
/// `w·(n × s)`, `w` the sign of `bitangent` (the frame's second axis dotted
/// with the mesh's bitangent: its handedness). On the back of the surface
/// (`flip`, the frame's normal negated) glTF reverses the tangent, bitangent
/// and normal together, which in the flipped frame turns X and Y.
fn gltf_normal(c: Color, scale: f32, bitangent: f32, flip: bool) -> Vec3 {
    let n = c * 2.0 - Vec3::ONE;
    let w = if bitangent < 0.0 { -1.0 } else { 1.0 };
    let side = if flip { -1.0 } else { 1.0 };
    Vec3::new(side * scale * n.x, side * w * scale * n.y, n.z)
}

/// Records a tilt; a third nested map is left out (two are kept).
fn push_tilt(tilts: &mut [Option<Tilt>; 2], tilt: Tilt) {
    if let Some(slot) = tilts.iter_mut().find(|t| t.is_none()) {
        *slot = Some(tilt);
    }
}

/// The frame `base` tilted by a normal or bump map, and the `α²` of its
/// shadowing term, as Mitsuba's `PerturbedBSDF::frames`: the perturbed
/// normal in the base frame, mirrored about the base normal where `wo`
/// (local) would see its back (`flip_invalid_normals`), normalised (the base
/// normal where it cannot be), its first tangent the base's first tangent
/// made orthogonal to it.
fn tilted_frame(base: &Frame, hit: &Hit, tilt: Tilt, wo: Vec3) -> (Frame, f32) {
    let mut n = match tilt {
        Tilt::Normal(n) => n,
        Tilt::Bump(grad) => {
            // The bumped surface's tangents: the base normal's component of
            // dp/du and dp/dv replaced by the height's slope, in world space.
            let bn = base.n;
            let du = hit.dp_du + bn * (grad.x - bn.dot(hit.dp_du));
            let dv = hit.dp_dv + bn * (grad.y - bn.dot(hit.dp_dv));
            let mut cr = du.cross(dv);
            if hit.n.dot(cr) < 0.0 {
                cr = -cr;
            }
            base.to_local(cr)
        }
    };
    if wo.z * wo.dot(n) <= 0.0 {
        n = Vec3::new(-n.x, -n.y, n.z);
    }
    let inv_len = 1.0 / n.length();
    n = if inv_len > 0.0 && inv_len.is_finite() { n * inv_len } else { Vec3::Z };
    let s = Vec3::X - n * n.x;
    let inv_st = 1.0 / s.length();
    let s = if inv_st.is_finite() { s * inv_st } else { Vec3::Y };
    let t = n.cross(s);
    let frame = Frame { s: base.to_world(s), t: base.to_world(t), n: base.to_world(n) };
    let z2 = n.z * n.z;
    let alpha2 = (0.125 * (1.0 - z2).max(0.0) / z2).min(1.0);
    (frame, if alpha2.is_nan() { 1.0 } else { alpha2 })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(dp_du: Vec3, dp_dv: Vec3) -> Hit {
        Hit {
            t: 1.0,
            p: Vec3::ZERO,
            n: Vec3::Z,
            ns: Vec3::Z,
            uv: Vec2::ZERO,
            p_obj: Vec3::ZERO,
            object: 0,
            prim: 0,
            b: Vec2::ZERO,
            err: 0.0,
            dp_du,
            dp_dv,
            footprint: 0.0,
            uv_density: [0.0; 2],
        }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).abs().max_element() < 1e-6
    }

    const BASE: Frame = Frame { s: Vec3::X, t: Vec3::Y, n: Vec3::Z };

    /// The identity normal map `(0.5, 0.5, 1)` and a flat bump map leave
    /// the frame as it is, with no shadowing.
    #[test]
    fn untilted_maps_keep_the_frame() {
        let h = hit(Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 3.0, 0.0));
        let wo = Vec3::new(0.3, -0.2, 0.9).normalize();
        for tilt in [Tilt::Normal(Vec3::new(0.5, 0.5, 1.0) * 2.0 - Vec3::ONE), Tilt::Bump(Vec2::ZERO)] {
            let (f, alpha2) = tilted_frame(&BASE, &h, tilt, wo);
            assert!(close(f.s, Vec3::X) && close(f.t, Vec3::Y) && close(f.n, Vec3::Z), "{f:?}");
            assert_eq!(alpha2, 0.0);
            let p = Perturbed { base: BASE, alpha2 };
            assert_eq!(p.factor(wo, f.to_local(wo)), 1.0);
        }
    }

    /// A height rising by `g` per unit of u on a plane with dp/du = x,
    /// dp/dv = y tilts the normal to `(−g, 0, 1)/√(1 + g²)`; the normal map
    /// of that normal gives the same frame; its back, seen from `wo`, is
    /// mirrored about the shading normal.
    #[test]
    fn a_slope_tilts_the_normal_against_it() {
        let g = 0.75f32;
        let h = hit(Vec3::X, Vec3::Y);
        let wo = Vec3::new(-0.2, 0.1, 0.97).normalize();
        let expected = Vec3::new(-g, 0.0, 1.0).normalize();
        let (bump, alpha2) = tilted_frame(&BASE, &h, Tilt::Bump(Vec2::new(g, 0.0)), wo);
        assert!(close(bump.n, expected), "{:?}", bump.n);
        assert!(close(bump.s, Vec3::new(1.0, 0.0, g).normalize()) && close(bump.t, Vec3::Y));
        // tan²θ of the tilt is g², α² = g²/8.
        assert!((alpha2 - g * g / 8.0).abs() < 1e-6);
        let (normal, _) = tilted_frame(&BASE, &h, Tilt::Normal(Vec3::new(-g, 0.0, 1.0)), wo);
        assert!(close(normal.n, bump.n) && close(normal.s, bump.s) && close(normal.t, bump.t));
        // Seen from far along +x, the tilted normal faces away: mirrored.
        let grazing = Vec3::new(0.99, 0.0, 0.1).normalize();
        let (mirrored, _) = tilted_frame(&BASE, &h, Tilt::Normal(Vec3::new(-5.0, 0.0, 1.0)), grazing);
        assert!(close(mirrored.n, Vec3::new(5.0, 0.0, 1.0).normalize()), "{:?}", mirrored.n);
    }

    /// Estevez et al.'s term: 1 along the base normal, `2/(1 + √(1 + α²tan²θ))`
    /// elsewhere, 0 where the two frames disagree on the side.
    #[test]
    fn shadowing_term_closed_form() {
        let p = Perturbed { base: BASE, alpha2: 0.1 };
        assert_eq!(p.factor(Vec3::Z, Vec3::Z), 1.0);
        let wi = Vec3::new(0.6, 0.0, 0.8);
        let expected = 2.0 / (1.0 + (1.0 + 0.1 * (0.6f32 / 0.8).powi(2)).sqrt());
        assert!((p.factor(wi, wi) - expected).abs() < 1e-6);
        assert_eq!(p.factor(wi, Vec3::new(0.8, 0.0, -0.6)), 0.0);
    }
}
