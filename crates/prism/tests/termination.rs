//! The four termination criteria of the recursive tracer, seen in the ray tree.

mod common;
use common::*;
use prism::integrator::{RayKind, RayNode, Stop, explain};
use prism::math::Ray;
use prism::*;

fn cam() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 30.0 }).unwrap()
}

/// Two facing mirrors at z = ±1 with a hole for the camera ray: rays bounce
/// back and forth until something stops them.
fn mirrors(kr: f32, max_depth: u32, threshold: f32) -> TestScene {
    let mut b = Builder::new(8, 8, cam());
    b.settings.max_depth = max_depth;
    b.settings.threshold = threshold;
    b.background = Vec3::new(0.1, 0.2, 0.3);
    let m = b.material(Vec3::ONE, mirror(kr));
    b.object(quad(Vec3::new(-5.0, -5.0, -1.0), Vec3::X * 10.0, Vec3::Y * 10.0), Transform::IDENTITY, m);
    // The front mirror faces -z, and the camera ray enters at x = 0 through it:
    // use a ray that starts between the mirrors instead.
    b.object(quad(Vec3::new(-5.0, -5.0, 1.0), Vec3::Y * 10.0, Vec3::X * 10.0), Transform::IDENTITY, m);
    b.build()
}

fn chain(node: &RayNode) -> Vec<(u32, Stop, f32)> {
    let mut out = vec![(node.depth, node.stop, node.weight.x)];
    if let Some(c) = node.children.first() {
        out.extend(chain(c));
    }
    out
}

fn between() -> Ray {
    Ray::new(Vec3::ZERO, -Vec3::Z)
}

#[test]
fn ray_leaving_the_scene_returns_the_background() {
    let mut b = Builder::new(4, 4, cam());
    b.background = Vec3::new(0.5, 0.7, 1.0);
    let m = b.material(Vec3::ONE, diffuse(1.0));
    b.object(sphere(Vec3::new(0.0, 10.0, 0.0), 1.0), Transform::IDENTITY, m);
    let s = b.build();
    let tree = explain(&s.scene, &s.settings, &Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z));
    assert_eq!(tree.stop, Stop::LeftScene);
    assert_eq!(tree.radiance, Vec3::new(0.5, 0.7, 1.0));
    assert!(render_image(&s, 1).pixels.iter().all(|&p| p == Vec3::new(0.5, 0.7, 1.0)));
}

#[test]
fn diffuse_surface_spawns_no_secondary_ray() {
    let mut b = Builder::new(4, 4, cam());
    let m = b.material(Vec3::ONE, diffuse(1.0));
    b.object(sphere(Vec3::ZERO, 1.0), Transform::IDENTITY, m);
    b.lights.push(Light::Point { position: Vec3::new(0.0, 0.0, 5.0), intensity: Vec3::ONE, falloff: Falloff::None });
    let s = b.build();
    let tree = explain(&s.scene, &s.settings, &Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z));
    assert_eq!(tree.stop, Stop::Diffuse);
    assert!(tree.children.is_empty());
    assert_eq!(tree.shadows.len(), 1);
    assert!(tree.shadows[0].visible);
}

#[test]
fn max_depth_cuts_the_recursion() {
    let s = mirrors(1.0, 4, 0.0);
    let tree = explain(&s.scene, &s.settings, &between());
    let c = chain(&tree);
    assert_eq!(c.iter().map(|x| x.0).collect::<Vec<_>>(), [1, 2, 3, 4, 5]);
    assert_eq!(c[3].1, Stop::Recursed);
    assert_eq!(c[4].1, Stop::MaxDepth);
    // The 5th segment is never traced: it contributes black, the rest bounce
    // between perfect mirrors forever, so the colour is black.
    assert_eq!(tree.radiance, Vec3::ZERO);
    assert_eq!(tree.traced(), 4);
}

#[test]
fn contribution_threshold_stops_weak_rays() {
    // Weights 1, 0.5, 0.25, 0.125 < 0.2: the fourth ray is not traced.
    let s = mirrors(0.5, 100, 0.2);
    let tree = explain(&s.scene, &s.settings, &between());
    let c = chain(&tree);
    assert_eq!(c.len(), 4, "{c:?}");
    assert_eq!(c[3].1, Stop::Threshold);
    assert_eq!(c[3].2, 0.125);
    assert!(c[..3].iter().all(|x| x.1 == Stop::Recursed));
    assert_eq!(tree.children[0].kind, RayKind::Reflected);
}

#[test]
fn raycast_integrator_casts_only_the_first_ray() {
    let mut s = mirrors(1.0, 8, 0.0);
    s.settings.integrator = IntegratorKind::Raycast;
    let tree = explain(&s.scene, &s.settings, &between());
    assert_eq!(tree.children.len(), 1);
    assert_eq!(tree.children[0].stop, Stop::MaxDepth);
    assert_eq!(tree.traced(), 1);
}
