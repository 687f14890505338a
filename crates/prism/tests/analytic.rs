//! Analytic images: the renderer against closed-form shading.

mod common;
use common::*;
use prism::*;

/// A Lambert sphere under a directional light, seen by an orthographic camera:
/// every pixel equals kd·C·E·max(0, n·l), with n from the closed-form hit.
#[test]
fn lambert_sphere_matches_closed_form() {
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Orthographic { height: 2.5 })
        .unwrap();
    let (w, h) = (48, 48);
    let mut b = Builder::new(w, h, cam);
    let (kd, c, e) = (0.8, Vec3::new(0.5, 0.25, 1.0), Vec3::new(1.0, 0.9, 0.8));
    let m = b.material(c, diffuse(kd));
    b.object(sphere(Vec3::ZERO, 1.0), Transform::IDENTITY, m);
    let l = Vec3::new(1.0, 1.0, 1.0).normalize();
    b.lights.push(Light::Directional { direction: -l, intensity: e });
    b.settings.integrator = IntegratorKind::Raycast;
    let scene = b.build();
    let img = render_image(&scene, 2);
    let mut lit = 0;
    for y in 0..h {
        for x in 0..w {
            // The pixel centre on the image plane (height 2.5, square image).
            let px = ((x as f32 + 0.5) / w as f32 - 0.5) * 2.5;
            let py = (0.5 - (y as f32 + 0.5) / h as f32) * 2.5;
            let r2 = px * px + py * py;
            let expected = if r2 < 1.0 {
                let n = Vec3::new(px, py, (1.0 - r2).sqrt());
                kd * c * e * n.dot(l).max(0.0)
            } else {
                Vec3::ZERO
            };
            if expected.max_element() > 0.0 {
                lit += 1;
            }
            let got = img.get(x, y);
            assert!((got - expected).abs().max_element() < 2e-4, "pixel ({x},{y}): {got} vs {expected}");
        }
    }
    assert!(lit > 500, "only {lit} lit pixels");
}

/// The same sphere under a transform with non-uniform scale: an ellipsoid whose
/// shading uses the inverse-transpose normal.
#[test]
fn ellipsoid_normals_under_non_uniform_scale() {
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Orthographic { height: 5.0 })
        .unwrap();
    let (w, h) = (40, 40);
    let mut b = Builder::new(w, h, cam);
    let m = b.material(Vec3::ONE, diffuse(1.0));
    let s = Vec3::new(2.0, 1.0, 0.5);
    b.object(sphere(Vec3::ZERO, 1.0), Transform::scale(s).unwrap(), m);
    let l = Vec3::new(0.3, 0.5, 1.0).normalize();
    b.lights.push(Light::Directional { direction: -l, intensity: Vec3::ONE });
    b.settings.integrator = IntegratorKind::Raycast;
    let img = render_image(&b.build(), 1);
    for y in 0..h {
        for x in 0..w {
            let px = ((x as f32 + 0.5) / w as f32 - 0.5) * 5.0;
            let py = (0.5 - (y as f32 + 0.5) / h as f32) * 5.0;
            // Ellipsoid (x/a)² + (y/b)² + (z/c)² = 1; normal ∝ (x/a², y/b², z/c²).
            let q = (px / s.x).powi(2) + (py / s.y).powi(2);
            let expected = if q < 1.0 {
                let pz = s.z * (1.0 - q).sqrt();
                let n = Vec3::new(px / (s.x * s.x), py / (s.y * s.y), pz / (s.z * s.z)).normalize();
                n.dot(l).max(0.0)
            } else {
                0.0
            };
            let got = img.get(x, y).x;
            assert!((got - expected).abs() < 1e-3, "pixel ({x},{y}): {got} vs {expected}");
        }
    }
}

/// Ambient + Phong highlight closed form at the centre of a sphere facing the light.
#[test]
fn phong_terms_add_up_at_the_mirror_direction() {
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Orthographic { height: 0.01 })
        .unwrap();
    let mut b = Builder::new(1, 1, cam);
    let c = Vec3::new(0.2, 0.4, 0.6);
    let m = b.material(c, Phong { ka: 0.1, kd: 0.5, ks: 0.7, exponent: 20.0, ..Phong::default() });
    b.object(sphere(Vec3::ZERO, 1.0), Transform::IDENTITY, m);
    b.lights.push(Light::Point {
        position: Vec3::new(0.0, 0.0, 10.0),
        intensity: Vec3::splat(0.9),
        falloff: Falloff::None,
    });
    b.ambient = Vec3::splat(0.5);
    b.settings.integrator = IntegratorKind::Raycast;
    let got = render_image(&b.build(), 1).get(0, 0);
    // n = l = r at the centre: ka·C·A + I·(kd·C + ks).
    let expected = 0.1 * c * 0.5 + 0.9 * (0.5 * c + Vec3::splat(0.7));
    assert!((got - expected).abs().max_element() < 1e-4, "{got} vs {expected}");
}
