//! Unidirectional path tracing with next-event estimation and multiple
//! importance sampling (power heuristic), as Mitsuba 3's `path` integrator:
//!
//! ```text
//! L = 0, β = 1
//! for segment = 1, 2, …:
//!     hit = closest intersection of the ray   (none → β·w·L_env, stop)
//!     L += β · w_bsdf · L_e(hit)              (w_bsdf = 1 after a delta lobe or for the camera ray)
//!     stop if segment = max_depth
//!     light sample: L += β · f·cos · L_light · w_light / pdf_light   (unless the BSDF is all delta)
//!     BSDF sample:  β *= f·cos / pdf, the ray leaves the hit
//!     from segment rr_depth on: survive with q = min(max(β)·η², 0.95), β /= q
//! ```
//!
//! Depth follows Mitsuba's convention: a path has at most `max_depth` ray
//! segments, the camera ray being the first, so `max_depth = 1` shows only
//! emitters seen directly and `max_depth = 2` is direct lighting.

use super::RayCounts;
use super::cone::Cone;
use super::surface::Surface;
use crate::light::EmitterSample;
use crate::material::Volume;
use crate::math::{Color, OFFSET_SCALE, Ray, Vec3, max_abs, offset_origin};
use crate::sampler::Sampler;
use crate::scene::Scene;
use crate::settings::Settings;

/// The power heuristic with β = 2 for a sample of density `a` against `b`.
#[inline]
pub fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 && a2.is_finite() {
        a2 / (a2 + b2)
    } else if a2.is_infinite() {
        1.0
    } else {
        0.0
    }
}

/// Shadow rays to a light point stop this fraction short of it.
const SHADOW_SHORTEN: f32 = 1e-4;

/// The shadow ray from `origin` (the shading point moved off its surface)
/// towards a light sample. To an area light it aims at the sampled point
/// moved off the light's surface towards the origin (pbrt-v4's `SpawnRayTo`
/// from both ends), so that neither surface can stop it, however near the
/// light and however far from the world's origin.
#[inline]
fn shadow_ray(origin: Vec3, ls: &EmitterSample) -> Ray {
    match shadow_target(origin, ls) {
        Some(t) => Ray::new(origin, (t - origin).normalize()),
        None => Ray::new(origin, ls.wi),
    }
}

/// How far [`shadow_ray`] may go before something blocks it.
#[inline]
fn shadow_t_max(origin: Vec3, ls: &EmitterSample) -> f32 {
    match shadow_target(origin, ls) {
        Some(t) => (t - origin).length() * (1.0 - SHADOW_SHORTEN),
        None if ls.dist.is_finite() => ls.dist * (1.0 - SHADOW_SHORTEN),
        None => f32::INFINITY,
    }
}

#[inline]
fn shadow_target(origin: Vec3, ls: &EmitterSample) -> Option<Vec3> {
    let (p, n) = ls.surface?;
    Some(offset_origin(p, n, max_abs(p) * OFFSET_SCALE, origin - p))
}

/// Radiance along a camera ray.
pub fn radiance(scene: &Scene, s: &Settings, camera_ray: &Ray, sampler: &mut Sampler, counts: &mut RayCounts) -> Color {
    let lights = scene.emitters();
    let mut l = Color::ZERO;
    let mut beta = Color::ONE;
    let mut eta = 1.0f32;
    let mut ray = *camera_ray;
    let mut segment = 1u32;
    // The previous vertex and how its BSDF sampled this ray, for MIS.
    let mut prev_p = ray.origin;
    let mut prev_pdf = 1.0f32;
    let mut prev_delta = true;
    let mut cone = Cone::camera(&scene.camera, s.height, s.spp);
    // The absorbing volume the path is inside (volumes do not nest: leaving
    // one leaves every one).
    let mut inside: Option<Volume> = None;
    loop {
        let found = scene.intersect(&ray, f32::INFINITY);
        if let Some(v) = inside {
            beta *= v.transmittance(found.as_ref().map_or(f32::INFINITY, |h| h.t));
        }
        let Some(mut hit) = found else {
            if let Some(env) = lights.environment() {
                let w = if prev_delta { 1.0 } else { power_heuristic(prev_pdf, lights.pdf_environment(ray.dir)) };
                l += beta * env.eval(ray.dir) * w;
            }
            break;
        };
        if let Some((area, _)) = lights.area_of(hit.object) {
            let mut le = area.radiance_towards(hit.n, -ray.dir);
            if let Some(t) = area.texture {
                le *= scene.textures[t.0 as usize].eval(hit.uv, hit.p_obj);
            }
            if le.max_element() > 0.0 {
                let w = if prev_delta {
                    1.0
                } else {
                    power_heuristic(prev_pdf, lights.pdf_area(hit.object, prev_p, hit.p, hit.n))
                };
                l += beta * le * w;
            }
        }
        if segment >= s.max_depth {
            break;
        }
        let wo = -ray.dir;
        cone.mark(&mut hit, ray.dir);
        // Random numbers a material or the lights do not use are passed over
        // uncomputed (the image is the same).
        let surface = Surface::new(scene, &hit, wo, sampler);

        // Next-event estimation.
        let (u_pick, u_light) = (sampler.next_1d_if(lights.uses_pick()), sampler.next_2d());
        if !surface.is_delta()
            && let Some(mut ls) = lights.sample(hit.p, u_pick, u_light)
            && ls.radiance.max_element() > 0.0
        {
            if let Some((t, uv)) = ls.texture {
                ls.radiance *= scene.textures[t.0 as usize].eval(uv, crate::math::Vec3::ZERO);
            }
            if let Some((alpha, uv)) = ls.coverage {
                ls.radiance *= alpha.expected(scene.textures[alpha.coverage.0 as usize].eval(uv, Vec3::ZERO).x);
            }
            let f = surface.eval(ls.wi);
            if f.max_element() > 0.0 {
                let origin = offset_origin(hit.p, hit.n, hit.err, ls.wi);
                counts.shadow += 1;
                if !scene.occluded(&shadow_ray(origin, &ls), shadow_t_max(origin, &ls)) {
                    let w = if ls.delta { 1.0 } else { power_heuristic(ls.pdf, surface.pdf(ls.wi)) };
                    l += beta * f * ls.radiance * (w / ls.pdf);
                }
            }
        }

        // BSDF sampling.
        let (u_lobe, u_dir) = (sampler.next_1d_if(surface.chooses_lobe()), sampler.next_2d());
        let Some(bs) = surface.sample(u_lobe, u_dir) else { break };
        beta *= bs.weight;
        eta *= bs.eta;
        prev_p = hit.p;
        prev_pdf = bs.pdf;
        prev_delta = bs.delta;
        cone = cone.bounce(&hit, bs.pdf, bs.delta);
        if bs.wi.dot(hit.n) * wo.dot(hit.n) < 0.0 {
            // Crossed the surface: into its volume from outside, out of it from inside.
            inside = if wo.dot(hit.n) > 0.0 {
                scene.materials[scene.objects[hit.object as usize].material.0 as usize].interior()
            } else {
                None
            };
        }
        ray = Ray::new(offset_origin(hit.p, hit.n, hit.err, bs.wi), bs.wi);
        segment += 1;
        counts.secondary += 1;

        // Russian roulette, on the throughput with the η² of refraction undone.
        let b = beta.max_element();
        if !(b > 0.0) {
            break;
        }
        if segment > s.rr_depth {
            let q = (b * eta * eta).min(0.95);
            if sampler.next_1d() >= q {
                break;
            }
            beta /= q;
        }
    }
    if s.clamp > 0.0 {
        let m = l.max_element();
        if m > s.clamp {
            l *= s.clamp / m;
        }
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_heuristic_weights_sum_to_one() {
        for (a, b) in [(1.0, 1.0), (0.3, 2.0), (5.0, 0.0), (0.0, 0.0)] {
            let s = power_heuristic(a, b) + power_heuristic(b, a);
            assert!(s == 0.0 && a == 0.0 && b == 0.0 || (s - 1.0).abs() < 1e-6, "{a} {b}");
        }
        assert_eq!(power_heuristic(1.0, 0.0), 1.0);
        assert_eq!(power_heuristic(f32::INFINITY, 1.0), 1.0);
    }
}
