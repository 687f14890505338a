//! Self-intersection offsets that work at any scene scale: no shadow acne and no
//! light leaks at 1e-3 and 1e3, near and far from the origin.

mod common;
use common::*;
use prism::*;

type D3 = [f64; 3];
fn sub(a: D3, b: D3) -> D3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: D3, b: D3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn sphere_t(o: D3, d: D3, c: D3, r: f64) -> Option<f64> {
    let f = sub(o, c);
    let b = dot(f, d);
    let disc = b * b - (dot(f, f) - r * r);
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 0.0).then_some(t)
}

/// Sphere of radius s resting on the plane y = oy, lit by a low directional
/// light, seen from above by an orthographic camera; compared with the same
/// scene traced in f64 closed form.
fn sphere_on_ground(s: f64, offset: f64) -> (usize, usize) {
    let o = [offset, offset, offset];
    let c = [o[0], o[1] + s, o[2]];
    let l = {
        let v = [0.6, 0.35, 0.2];
        let n = dot(v, v).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    let f = |v: D3| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32);
    let eye = [o[0], o[1] + 10.0 * s, o[2] + 4.0 * s];
    let (w, h) = (64usize, 64usize);
    let cam = Camera::look_at(f(eye), f(o), Vec3::Y, Projection::Orthographic { height: (6.0 * s) as f32 }).unwrap();
    let mut b = Builder::new(w as u32, h as u32, cam);
    b.settings.integrator = IntegratorKind::Raycast;
    let m = b.material(Vec3::ONE, diffuse(1.0));
    b.object(sphere(f(c), s as f32), Transform::IDENTITY, m);
    b.object(plane(f(o), Vec3::Y), Transform::IDENTITY, m);
    b.lights.push(Light::Directional { direction: -f(l), intensity: Vec3::ONE });
    let img = render_image(&b.build(), 2);

    let fwd = {
        let d = sub(o, eye);
        let n = dot(d, d).sqrt();
        [d[0] / n, d[1] / n, d[2] / n]
    };
    // right = fwd × up, up' = right × fwd (the camera's frame), in f64.
    let right = {
        let r = [-fwd[2], 0.0, fwd[0]];
        let n = dot(r, r).sqrt();
        [r[0] / n, r[1] / n, r[2] / n]
    };
    let up = [
        right[1] * fwd[2] - right[2] * fwd[1],
        right[2] * fwd[0] - right[0] * fwd[2],
        right[0] * fwd[1] - right[1] * fwd[0],
    ];
    let (mut bad, mut lit) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let px = ((x as f64 + 0.5) / w as f64 - 0.5) * 6.0 * s;
            let py = (0.5 - (y as f64 + 0.5) / h as f64) * 6.0 * s;
            let org = [0, 1, 2].map(|i| eye[i] + px * right[i] + py * up[i]);
            let expected = if let Some(t) = sphere_t(org, fwd, c, s) {
                let p = [0, 1, 2].map(|i| org[i] + t * fwd[i]);
                let n = [0, 1, 2].map(|i| (p[i] - c[i]) / s);
                dot(n, l).max(0.0)
            } else {
                let t = (org[1] - o[1]) / -fwd[1];
                let p = [0, 1, 2].map(|i| org[i] + t * fwd[i]);
                if sphere_t(p, l, c, s).is_some() { 0.0 } else { l[1] }
            };
            if expected > 0.0 {
                lit += 1;
            }
            if (img.get(x as u32, y as u32).x as f64 - expected).abs() > 2e-3 {
                bad += 1;
            }
        }
    }
    (bad, lit)
}

#[test]
fn no_acne_at_any_scale_or_distance() {
    for s in [1e-3, 1.0, 1e3] {
        for offset in [0.0, 50.0 * s] {
            let (bad, lit) = sphere_on_ground(s, offset);
            // Only silhouette and shadow-boundary pixels may differ (a pixel
            // centre within float error of an edge); acne would be hundreds.
            assert!(bad <= 12, "scale {s}, offset {offset}: {bad} pixels differ from the closed form");
            assert!(lit > 1500, "scale {s}: only {lit} lit pixels");
        }
    }
}

/// A closed room of six quads with the only light outside: nothing inside may
/// be lit, at any scale.
#[test]
fn closed_room_leaks_no_light() {
    for s in [1e-3f32, 1.0, 1e3] {
        let cam = Camera::look_at(
            Vec3::new(0.3, 0.2, 0.9) * s,
            Vec3::new(-1.0, -1.0, -1.0) * s,
            Vec3::Y,
            Projection::Perspective { vfov: 100.0 },
        )
        .unwrap();
        let mut b = Builder::new(48, 48, cam);
        b.settings.integrator = IntegratorKind::Raycast;
        let m = b.material(Vec3::ONE, diffuse(1.0));
        let (lo, e) = (Vec3::splat(-s), 2.0 * s);
        let (x, y, z) = (Vec3::X * e, Vec3::Y * e, Vec3::Z * e);
        for (o, u, v) in [(lo, x, z), (lo + y, z, x), (lo, z, y), (lo + x, y, z), (lo, y, x), (lo + z, x, y)] {
            b.object(quad(o, u, v), Transform::IDENTITY, m);
        }
        // Light outside, beyond a corner, so shadow rays cross edges and corners.
        b.lights.push(Light::Point {
            position: Vec3::new(3.0, 3.0, 3.0) * s,
            intensity: Vec3::ONE,
            falloff: Falloff::None,
        });
        let img = render_image(&b.build(), 2);
        let leaks = img.pixels.iter().filter(|p| p.max_element() > 0.0).count();
        assert_eq!(leaks, 0, "scale {s}: {leaks} pixels lit through the walls");
    }
}
