//! Alpha coverage (`Material::Alpha`, glTF's `alphaMode`) against closed
//! forms: a cut-out's shadow has its shape, camera rays see through it, the
//! cutoff is inclusive, a stochastic blend's mean is the alpha blend, and a
//! cut-out emitter lights like the emitter made of its present parts only.

mod common;

use common::*;
use prism::material::{Alpha, AlphaMode, DiffuseMaterial, Emission};
use prism::math::Ray;
use prism::*;

fn constant(b: &mut Builder, c: Color) -> TextureId {
    b.textures.push(Texture::Constant(c));
    TextureId(b.textures.len() as u32 - 1)
}

fn add(b: &mut Builder, m: Material) -> MaterialId {
    b.materials.push(m);
    MaterialId(b.materials.len() as u32 - 1)
}

/// A two-sided Lambertian material of albedo `rho`, emitting `emission`
/// (from both sides) where given, inside `alpha` where given.
fn surface(b: &mut Builder, rho: f32, emission: Option<f32>, alpha: Option<Alpha>) -> MaterialId {
    let reflectance = constant(b, Color::splat(rho));
    let emission = emission.map(|e| Emission { radiance: Color::splat(e), two_sided: true });
    let m = Material::Diffuse(DiffuseMaterial { reflectance, two_sided: true, emission });
    add(
        b,
        match alpha {
            Some(alpha) => Material::Alpha { alpha, inner: Box::new(m) },
            None => m,
        },
    )
}

/// A 2 × 2 checkerboard of coverage 1 (cells whose indices sum to an even
/// number: u, v both below or both above 1/2) and 0 over the unit square.
fn checker(b: &mut Builder) -> TextureId {
    b.textures.push(Texture::Checker2d { even: Color::ONE, odd: Color::ZERO, scale: 2.0 });
    TextureId(b.textures.len() as u32 - 1)
}

fn mask(coverage: TextureId, cutoff: f32) -> Alpha {
    Alpha { coverage, vertex_alpha: false, mode: AlphaMode::Mask, cutoff }
}

/// Whether the checker's cell at `(u, v)` is there, and how far the point is
/// from a cell edge (in uv).
fn checker_there(u: f32, v: f32) -> (bool, f32) {
    let edge = [u, v].iter().map(|&x| (x - 0.5).abs().min(x.abs()).min((x - 1.0).abs())).fold(1.0f32, f32::min);
    ((u < 0.5) == (v < 0.5), edge)
}

/// The blocker: the square [−1, 1]² at height `h`, u along +x and v along +z.
fn blocker(h: f32) -> Shape {
    quad(Vec3::new(-1.0, h, -1.0), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 2.0))
}

fn top_camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, Vec3::Z, Projection::Orthographic { height: 4.0 }).unwrap()
}

/// A point light at height `H` over a floor at y = 0, a checker cut-out at
/// height `h` between: a floor point `p` is in shadow exactly where the
/// segment to the light crosses a present cell, at `p·(1 − h/H)` in x and z
/// (the leaf's shadow has the leaf's shape, magnified by `H/(H − h)`); under
/// the blocker's footprint half the floor is lit.
#[test]
fn a_cut_out_casts_the_shadow_of_its_shape() {
    let (big_h, h) = (4.0f32, 1.0f32);
    let mut b = Builder::new(4, 4, top_camera());
    let floor = surface(&mut b, 0.5, None, None);
    let c = checker(&mut b);
    let leaf = surface(&mut b, 0.5, None, Some(mask(c, 0.5)));
    b.object(
        quad(Vec3::new(-4.0, 0.0, -4.0), Vec3::new(8.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 8.0)),
        Transform::IDENTITY,
        floor,
    );
    b.object(blocker(h), Transform::IDENTITY, leaf);
    let scene = b.build().scene;
    let light = Vec3::new(0.0, big_h, 0.0);
    let (mut checked, mut lit, mut under) = (0, 0, 0);
    let n = 60;
    for i in 0..n {
        for j in 0..n {
            // Floor points over the shadow's footprint (±H/(H − h) = ±4/3) and beyond.
            let p = Vec3::new(-2.0 + 4.0 * (i as f32 + 0.5) / n as f32, 0.0, -2.0 + 4.0 * (j as f32 + 0.5) / n as f32);
            let q = p * (1.0 - h / big_h);
            let (u, v) = ((q.x + 1.0) / 2.0, (q.z + 1.0) / 2.0);
            let inside = (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v);
            let (there, edge) = checker_there(u, v);
            if edge < 0.01 {
                continue;
            }
            let origin = p + Vec3::Y * 1e-4;
            let to = light - origin;
            let occluded = scene.occluded(&Ray::new(origin, to.normalize()), to.length() * 0.999);
            assert_eq!(occluded, inside && there, "floor point {p}: blocker uv ({u}, {v})");
            checked += 1;
            if inside {
                under += 1;
                lit += usize::from(!occluded);
            }
        }
    }
    assert!(checked > n * n * 8 / 10, "{checked}");
    let fraction = lit as f32 / under as f32;
    assert!((fraction - 0.5).abs() < 0.02, "lit fraction under the blocker {fraction}");
}

/// Camera rays pass through the absent cells to the floor and stop at the
/// present ones; the hit's `t` is along the ray given.
#[test]
fn camera_rays_see_through_a_cut_out() {
    let mut b = Builder::new(4, 4, top_camera());
    let floor = surface(&mut b, 0.5, None, None);
    let c = checker(&mut b);
    let leaf = surface(&mut b, 0.5, None, Some(mask(c, 0.5)));
    b.object(
        quad(Vec3::new(-4.0, 0.0, -4.0), Vec3::new(8.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 8.0)),
        Transform::IDENTITY,
        floor,
    );
    b.object(blocker(1.0), Transform::IDENTITY, leaf);
    let scene = b.build().scene;
    for (x, z) in [(-0.5f32, -0.5f32), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5), (0.2, -0.7)] {
        let hit = scene.intersect(&Ray::new(Vec3::new(x, 5.0, z), -Vec3::Y), f32::INFINITY).unwrap();
        let (there, _) = checker_there((x + 1.0) / 2.0, (z + 1.0) / 2.0);
        let (object, t) = if there { (1, 4.0) } else { (0, 5.0) };
        assert_eq!(hit.object, object, "({x}, {z})");
        assert!((hit.t - t).abs() < 1e-3 && hit.p.distance(Vec3::new(x, 5.0 - t, z)) < 1e-3, "{hit:?}");
    }
}

/// The raycast preview honours the cut-out too: a red blocker (ambient only)
/// over a blue floor shows red where its cells are there and blue elsewhere,
/// pixel by pixel.
#[test]
fn the_raycast_preview_shows_the_cut_out() {
    let mut b = Builder::new(16, 16, top_camera());
    b.settings.integrator = IntegratorKind::Raycast;
    let flat = Phong { ka: 1.0, kd: 0.0, ks: 0.0, ..Phong::default() };
    let floor = b.material(Vec3::new(0.0, 0.0, 1.0), flat.clone());
    let red = b.material(Vec3::new(1.0, 0.0, 0.0), flat);
    let c = checker(&mut b);
    let Material::Phong(p) = b.materials[red.0 as usize].clone() else { unreachable!() };
    let leaf = add(&mut b, Material::Alpha { alpha: mask(c, 0.5), inner: Box::new(Material::Phong(p)) });
    b.object(
        quad(Vec3::new(-4.0, 0.0, -4.0), Vec3::new(8.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 8.0)),
        Transform::IDENTITY,
        floor,
    );
    b.object(blocker(1.0), Transform::IDENTITY, leaf);
    let s = b.build();
    let img = render_image(&s, 2);
    let mut red_pixels = 0;
    for y in 0..16u32 {
        for x in 0..16u32 {
            // The pixel's centre in world x, z: the image's right is −x
            // (looking down −y with +z up the image), its top +z.
            let wx = -(-2.0 + 4.0 * (x as f32 + 0.5) / 16.0);
            let wz = 2.0 - 4.0 * (y as f32 + 0.5) / 16.0;
            let (u, v) = ((wx + 1.0) / 2.0, (wz + 1.0) / 2.0);
            let inside = (0.0..1.0).contains(&u) && (0.0..1.0).contains(&v);
            let there = inside && checker_there(u, v).0;
            let c = img.pixels[(y * 16 + x) as usize];
            let expected = if there { Vec3::new(1.0, 0.0, 0.0) } else { Vec3::new(0.0, 0.0, 1.0) };
            assert!((c - expected).abs().max_element() < 1e-4, "pixel ({x}, {y}): {c}, expected {expected}");
            red_pixels += usize::from(there);
        }
    }
    // A quarter of the footprint (8 × 8 pixels) is each present cell: two of them.
    assert_eq!(red_pixels, 2 * 16);
}

/// glTF's cutoff is inclusive: coverage equal to it is there, below it not.
#[test]
fn the_cutoff_is_inclusive() {
    for (cutoff, there) in [(0.5f32, true), (0.500_001, false), (0.0, true)] {
        let mut b = Builder::new(4, 4, top_camera());
        let half = constant(&mut b, Color::splat(0.5));
        let leaf = surface(&mut b, 0.5, None, Some(mask(half, cutoff)));
        b.object(blocker(1.0), Transform::IDENTITY, leaf);
        let scene = b.build().scene;
        let ray = Ray::new(Vec3::new(0.1, 5.0, 0.1), -Vec3::Y);
        assert_eq!(scene.intersect(&ray, f32::INFINITY).is_some(), there, "cutoff {cutoff}");
        assert_eq!(scene.occluded(&ray, 10.0), there, "cutoff {cutoff}");
    }
}

/// A stochastic blend of coverage `a` over a background: each pixel's mean
/// tends to `a·L + (1 − a)·B`, the alpha blend, under the path tracer, and
/// the blend's shadow lets `1 − a` of the light through.
#[test]
fn a_blend_converges_to_the_alpha_blend() {
    let a = 0.3f32;
    let (l, bg) = (1.0f32, 0.2f32);
    let cam =
        Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 20.0 }).unwrap();
    let mut b = Builder::new(16, 16, cam);
    b.settings.integrator = IntegratorKind::Path;
    b.settings.spp = 16;
    b.settings.pattern = Pattern::Independent;
    b.settings.max_depth = 1;
    b.background = Color::splat(bg);
    let cov = constant(&mut b, Color::splat(a));
    let alpha = Alpha { coverage: cov, vertex_alpha: false, mode: AlphaMode::Blend, cutoff: 0.5 };
    let glass = surface(&mut b, 0.0, Some(l), Some(alpha));
    b.object(
        quad(Vec3::new(-2.0, -2.0, 0.0), Vec3::new(4.0, 0.0, 0.0), Vec3::new(0.0, 4.0, 0.0)),
        Transform::IDENTITY,
        glass,
    );
    let s = b.build();
    let img = render_image(&s, 2);
    let n = img.pixels.len() as f32 * 16.0;
    let mean = img.pixels.iter().map(|c| c.x).sum::<f32>() / img.pixels.len() as f32;
    let expected = a * l + (1.0 - a) * bg;
    let sigma = (a * (1.0 - a) / n).sqrt() * (l - bg);
    assert!((mean - expected).abs() < 4.0 * sigma, "mean {mean}, expected {expected} ± {sigma}");

    // Shadow rays through the blend: blocked a fraction `a` of the time.
    let scene = &s.scene;
    let trials = 20_000;
    let blocked = (0..trials)
        .filter(|&i| {
            let p = Vec3::new((i % 200) as f32 * 0.01 - 1.0, (i / 200) as f32 * 0.01 - 0.5, -1.0);
            scene.occluded(&Ray::new(p, Vec3::Z), 2.0)
        })
        .count();
    let f = blocked as f32 / trials as f32;
    let sigma = (a * (1.0 - a) / trials as f32).sqrt();
    assert!((f - a).abs() < 4.0 * sigma, "blocked fraction {f}");
}

/// The floor under a light, by the path tracer (MIS of light and BSDF
/// samples), where the light is a checker cut-out emitter or the two
/// squares of it that are there, and (apart) where a checker cut-out or
/// those two squares block a large emitter: the images agree to within
/// their noise (the cut-out emits and shadows only where it is there).
#[test]
fn a_cut_out_lights_and_shadows_as_its_present_parts() {
    // Between the cut-out (y = 1) and the large emitter (y = 3).
    let cam = Camera::look_at(Vec3::new(0.0, 2.0, 0.0), Vec3::ZERO, Vec3::Z, Projection::Orthographic { height: 4.0 })
        .unwrap();
    let squares = [(-1.0f32, -1.0f32), (0.0, 0.0)];
    let render = |cut_out: bool, emits: bool| -> Image {
        let mut b = Builder::new(16, 16, cam);
        b.settings.integrator = IntegratorKind::Path;
        b.settings.spp = 256;
        b.settings.pattern = Pattern::Independent;
        b.settings.max_depth = 2;
        let floor = surface(&mut b, 0.8, None, None);
        let big = quad(Vec3::new(-4.0, 0.0, -4.0), Vec3::new(8.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 8.0));
        b.object(big, Transform::IDENTITY, floor);
        let e = emits.then_some(5.0);
        if cut_out {
            let c = checker(&mut b);
            let m = surface(&mut b, 0.0, e, Some(mask(c, 0.5)));
            b.object(blocker(1.0), Transform::IDENTITY, m);
        } else {
            let m = surface(&mut b, 0.0, e, None);
            for (x, z) in squares {
                b.object(
                    quad(Vec3::new(x, 1.0, z), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1.0)),
                    Transform::IDENTITY,
                    m,
                );
            }
        }
        if !emits {
            let sky = surface(&mut b, 0.0, Some(1.0), None);
            b.object(
                quad(Vec3::new(-3.0, 3.0, -3.0), Vec3::new(6.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 6.0)),
                Transform::IDENTITY,
                sky,
            );
        }
        render_image(&b.build(), 2)
    };
    for emits in [true, false] {
        let (a, b) = (render(true, emits), render(false, emits));
        // Compare 4 × 4-pixel blocks of the floor (the cut-out hides part
        // of the floor from above, as the squares do: the same pixels).
        let block = |img: &Image, bx: u32, by: u32| {
            let mut s = 0.0;
            for y in by * 4..by * 4 + 4 {
                for x in bx * 4..bx * 4 + 4 {
                    s += img.pixels[(y * 16 + x) as usize].x;
                }
            }
            s / 16.0
        };
        let mut worst = 0.0f32;
        for by in 0..4 {
            for bx in 0..4 {
                let (x, y) = (block(&a, bx, by), block(&b, bx, by));
                worst = worst.max((x - y).abs() / x.max(y).max(0.05));
            }
        }
        assert!(worst < 0.12, "emits {emits}: blocks differ by {worst}");
        // Not trivially equal: the lit floor is brighter than the dark.
        assert!(block(&a, 0, 0).max(block(&a, 3, 3)) > 0.05);
    }
}
