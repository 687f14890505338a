//! The recursive (Whitted) ray tracer, as in the course:
//!
//! ```text
//! raytrace(ray):
//!   hit = closest intersection          (none → background)
//!   local = ka·C·ambient + Σ visible lights I·(kd·C·(n·l) + ks·(r·l)^e)
//!   colour = local + k2·raytrace(reflected) + k3·raytrace(refracted)
//! ```
//!
//! Branches end when a ray leaves the scene, hits a diffuse surface (no
//! secondary weight), its accumulated weight falls below the contribution
//! threshold, or it would exceed the maximum depth.

use super::RayCounts;
use super::cone::Cone;
use super::tree::{HitRecord, RayKind, RayNode, ShadowRecord, Stop};
use crate::material::Phong;
use crate::math::{Color, Ray, Vec3, offset_origin};
use crate::optics::{fresnel_dielectric, reflect, refract};
use crate::scene::{Hit, Scene};

/// Where a ray is in its path.
#[derive(Clone, Copy, Debug)]
pub struct Path {
    /// Segment number of this ray (camera ray = 1).
    pub depth: u32,
    /// Largest segment number allowed.
    pub max_depth: u32,
    /// Product of weights from the camera.
    pub weight: Color,
    /// Children whose weight (largest channel) falls below this are not traced.
    pub threshold: f32,
    /// The ray's cone, for the footprint of mipmapped textures (zero: none).
    pub cone: Cone,
}

impl Path {
    /// A camera ray, without a cone (textures read their finest level).
    pub fn primary(max_depth: u32, threshold: f32) -> Self {
        Self { depth: 1, max_depth, weight: Color::ONE, threshold, cone: Cone::default() }
    }
}

/// Radiance along `ray`; records the tree into `rec` when given.
pub fn trace(scene: &Scene, ray: &Ray, path: &Path, counts: &mut RayCounts, mut rec: Option<&mut RayNode>) -> Color {
    let Some(mut hit) = scene.intersect(ray, f32::INFINITY) else {
        if let Some(r) = rec {
            r.stop = Stop::LeftScene;
        }
        return scene.escaped(ray.dir);
    };
    path.cone.mark(&mut hit, ray.dir);
    let obj = &scene.objects[hit.object as usize];
    let m = scene.whitted_material(obj.material);
    let inside = ray.dir.dot(hit.n) > 0.0;
    // Normals turned to face the incoming ray; shading happens in world space.
    let n = if inside { -hit.n } else { hit.n };
    let ns = if inside { -hit.ns } else { hit.ns };
    let base = scene.texture_at(m.base, &hit);
    let local = local_colour(scene, m, base, &hit, n, ns, ray.dir, counts, rec.as_deref_mut());
    if let Some(r) = rec.as_deref_mut() {
        r.hit = Some(HitRecord {
            object: hit.object,
            name: obj.name.clone(),
            material: obj.material.0,
            t: hit.t,
            point: hit.p,
            normal: ns,
            inside,
        });
        r.local = local;
    }

    // Secondary weights: k2 for reflection, k3 for refraction, split by Fresnel
    // where the material asks, all to reflection on total internal reflection.
    let (n_i, n_t) = if inside { (m.ior, 1.0) } else { (1.0, m.ior) };
    let refracted = if m.kt.max_element() > 0.0 { refract(ray.dir, ns, n_i / n_t) } else { None };
    let (mut kr, mut kt) = (m.kr, m.kt);
    if m.fresnel && m.kt.max_element() > 0.0 {
        let f = fresnel_dielectric(-ray.dir.dot(ns), n_i, n_t);
        kr += f * m.kt;
        kt = (1.0 - f) * m.kt;
    }
    if refracted.is_none() {
        kr += kt;
        kt = Color::ZERO;
    }

    let mut colour = local;
    let mut any = false;
    let children = [(RayKind::Reflected, kr, Some(reflect(ray.dir, ns))), (RayKind::Refracted, kt, refracted)];
    for (kind, k, dir) in children {
        let Some(dir) = dir else { continue };
        if k.max_element() <= 0.0 {
            continue;
        }
        any = true;
        let weight = path.weight * k;
        let child_ray = Ray::new(offset_origin(hit.p, hit.n, hit.err, dir), dir);
        let stop = if path.depth + 1 > path.max_depth {
            Some(Stop::MaxDepth)
        } else if weight.max_element() < path.threshold {
            Some(Stop::Threshold)
        } else {
            None
        };
        let mut node = rec.as_ref().map(|_| RayNode::new(kind, path.depth + 1, weight, child_ray));
        let l = match stop {
            Some(s) => {
                if let Some(nd) = node.as_mut() {
                    nd.stop = s;
                }
                Color::ZERO
            }
            None => {
                counts.secondary += 1;
                // Mirror and refraction are delta lobes: the spread stays.
                let next = Path { depth: path.depth + 1, weight, cone: path.cone.bounce(&hit, 1.0, true), ..*path };
                let l = trace(scene, &child_ray, &next, counts, node.as_mut());
                if let Some(nd) = node.as_mut() {
                    nd.radiance = l;
                }
                l
            }
        };
        colour += k * l;
        if let (Some(r), Some(nd)) = (rec.as_deref_mut(), node) {
            r.children.push(nd);
        }
    }
    if let Some(r) = rec {
        r.stop = if any { Stop::Recursed } else { Stop::Diffuse };
    }
    colour
}

/// Phong local colour with one shadow ray per light. POV-Ray's convention:
/// a light on the back side of the surface (n·l ≤ 0) contributes nothing.
#[allow(clippy::too_many_arguments)]
pub(crate) fn local_colour(
    scene: &Scene,
    m: &Phong,
    base: Color,
    hit: &Hit,
    n: Vec3,
    ns: Vec3,
    dir: Vec3,
    counts: &mut RayCounts,
    mut rec: Option<&mut RayNode>,
) -> Color {
    let mut c = m.ka * base * scene.ambient;
    if m.kd == 0.0 && m.ks == 0.0 {
        return c;
    }
    let r = reflect(dir, ns);
    for (i, light) in scene.lights.iter().enumerate() {
        let ls = light.sample(hit.p);
        let cos = ns.dot(ls.wi);
        if cos <= 0.0 || n.dot(ls.wi) <= 0.0 || ls.intensity.max_element() <= 0.0 {
            continue;
        }
        counts.shadow += 1;
        let origin = offset_origin(hit.p, hit.n, hit.err, ls.wi);
        let shadow = Ray::new(origin, ls.wi);
        let dist = if ls.dist.is_finite() { (ls.dist - hit.err).max(0.0) } else { f32::INFINITY };
        let visible = !scene.occluded(&shadow, dist);
        let mut add = Color::ZERO;
        if visible {
            let spec = if m.ks > 0.0 {
                let s = if m.blinn { ns.dot((ls.wi - dir).normalize()) } else { r.dot(ls.wi) };
                m.ks * phong_power(s.max(0.0), m.exponent)
            } else {
                0.0
            };
            add = ls.intensity * (m.kd * cos * base + Vec3::splat(spec));
            c += add;
        }
        if let Some(r) = rec.as_deref_mut() {
            r.shadows.push(ShadowRecord { light: i, ray: shadow, dist: ls.dist, cos, visible, contribution: add });
        }
    }
    c
}

/// `x^e`, by repeated multiplication for the usual integral exponents.
#[inline]
fn phong_power(x: f32, e: f32) -> f32 {
    if e.fract() == 0.0 && (0.0..=256.0).contains(&e) { x.powi(e as i32) } else { x.powf(e) }
}
