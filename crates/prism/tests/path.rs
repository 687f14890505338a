//! The path tracer against closed forms (furnace tests) and against itself
//! (a per-pixel z-test of two independent estimators).

mod common;

use common::*;
use prism::material::{ConductorMaterial, DielectricMaterial, DiffuseMaterial, Emission, PlasticMaterial};
use prism::*;

fn render_image(s: &TestScene) -> Image {
    common::render_image(s, 2)
}

fn mean(img: &Image) -> Color {
    img.pixels.iter().fold(Color::ZERO, |a, &c| a + c) / img.pixels.len() as f32
}

fn constant(b: &mut Builder, c: Color) -> TextureId {
    b.textures.push(Texture::Constant(c));
    TextureId(b.textures.len() as u32 - 1)
}

fn add(b: &mut Builder, m: Material) -> MaterialId {
    b.materials.push(m);
    MaterialId(b.materials.len() as u32 - 1)
}

/// A one-sided Lambertian surface of albedo texture `reflectance`.
fn matte(b: &mut Builder, reflectance: TextureId) -> MaterialId {
    add(b, Material::Diffuse(DiffuseMaterial { reflectance, two_sided: false, emission: None }))
}

/// Clear glass of index `ior` in vacuum with GGX roughness `alpha` (0: smooth).
fn clear_glass(b: &mut Builder, ior: f32, alpha: f32) -> MaterialId {
    let (alpha, one) = (constant(b, Color::splat(alpha)), constant(b, Color::ONE));
    let glass = DielectricMaterial {
        int_ior: ior,
        ext_ior: 1.0,
        alpha,
        alpha_v: None,
        distribution: bsdf::Distribution::Ggx,
        specular_reflectance: one,
        specular_transmittance: one,
        emission: None,
    };
    add(b, Material::Dielectric(glass))
}

fn path_settings(b: &mut Builder, spp: u32, pattern: Pattern) {
    b.settings.integrator = IntegratorKind::Path;
    b.settings.spp = spp;
    b.settings.pattern = pattern;
    b.settings.max_depth = settings::MAX_DEPTH;
}

/// Inside a closed sphere that emits `E` and reflects with albedo `ρ`, the
/// radiance everywhere is `E / (1 − ρ)`: here 0.5 / 0.5 = 1.
#[test]
fn furnace_inside_an_emissive_diffuse_sphere_is_one() {
    let emission = Some(Emission { radiance: Color::splat(0.5), two_sided: true });
    for (name, pattern) in [("independent", Pattern::Independent), ("sobol", Pattern::Sobol)] {
        for kind in 0..2 {
            let cam = Camera::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, Projection::Perspective { vfov: 90.0 }).unwrap();
            let mut b = Builder::new(8, 8, cam);
            path_settings(&mut b, 64, pattern);
            let half = constant(&mut b, Color::splat(0.5));
            let m = if kind == 0 {
                add(&mut b, Material::Diffuse(DiffuseMaterial { reflectance: half, two_sided: true, emission }))
            } else {
                // Phong under the path tracer: its kd·C is a Lambertian lobe.
                let one = constant(&mut b, Color::ONE);
                add(&mut b, Material::Phong(Phong { base: one, ka: 0.0, kd: 0.5, emission, ..Phong::default() }))
            };
            b.object(sphere(Vec3::ZERO, 1.0), Transform::translate(Vec3::new(0.1, -0.2, 0.05)), m);
            let img = render_image(&b.build());
            let mu = mean(&img);
            for c in mu.to_array() {
                assert!((c - 1.0).abs() < 0.01, "{name} kind {kind}: mean {mu}");
            }
        }
    }
}

/// A white (albedo 1) diffuse sphere, or a clear glass sphere, in a uniform
/// environment of radiance 1 is invisible: every pixel is 1.
#[test]
fn white_furnace_hides_lossless_objects() {
    for kind in 0..3 {
        let cam =
            Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 45.0 })
                .unwrap();
        let mut b = Builder::new(12, 12, cam);
        path_settings(&mut b, 64, Pattern::Sobol);
        b.background = Color::ONE;
        let m = match kind {
            0 => {
                let one = constant(&mut b, Color::ONE);
                matte(&mut b, one)
            }
            1 => clear_glass(&mut b, 1.5, 0.0),
            _ => clear_glass(&mut b, 1.33, 0.3),
        };
        b.object(sphere(Vec3::ZERO, 1.0), Transform::IDENTITY, m);
        let img = render_image(&b.build());
        let mu = mean(&img);
        for c in mu.to_array() {
            if kind == 2 {
                // A rough dielectric (single-scattering GGX) loses the energy of
                // light scattered more than once between microfacets, most of it
                // inside, where many facets reflect totally (measured: 0.86 over
                // the image); it must never gain any.
                assert!(c < 1.005 && c > 0.8, "rough glass: mean {mu}");
            } else {
                assert!((c - 1.0).abs() < 0.01, "kind {kind}: mean {mu}");
            }
        }
        if kind < 2 {
            let worst = img.pixels.iter().map(|p| (p.max_element() - 1.0).abs()).fold(0.0f32, f32::max);
            assert!(worst < 0.12, "kind {kind}: a pixel is {worst} away from 1");
        }
    }
}

/// A small closed room with an area light, a rough GGX conductor, a rough
/// Beckmann plastic (Mitsuba's `roughplastic`, its coat tabulated when the
/// scene is built) and smooth glass.
fn room(spp: u32, pattern: Pattern, seed: u64) -> TestScene {
    let cam =
        Camera::look_at(Vec3::new(0.0, 0.0, 2.8), Vec3::ZERO, Vec3::Y, Projection::Perspective { vfov: 45.0 }).unwrap();
    let mut b = Builder::new(12, 12, cam);
    path_settings(&mut b, spp, pattern);
    b.settings.max_depth = 6;
    b.settings.seed = seed;
    let white = constant(&mut b, Color::new(0.8, 0.75, 0.7));
    let red = constant(&mut b, Color::new(0.7, 0.1, 0.1));
    let one = constant(&mut b, Color::ONE);
    let rough = constant(&mut b, Color::splat(0.25));
    let (gold_eta, gold_k) = bsdf::metal("Au").unwrap();
    let (eta, k) = (constant(&mut b, gold_eta), constant(&mut b, gold_k));
    let wall = matte(&mut b, white);
    let left = matte(&mut b, red);
    let light = add(
        &mut b,
        Material::Diffuse(DiffuseMaterial {
            reflectance: white,
            two_sided: false,
            emission: Some(Emission { radiance: Color::splat(8.0), two_sided: false }),
        }),
    );
    let gold = add(
        &mut b,
        Material::Conductor(ConductorMaterial {
            eta,
            k,
            specular: one,
            alpha: rough,
            alpha_v: None,
            distribution: bsdf::Distribution::Ggx,
            two_sided: false,
            emission: None,
        }),
    );
    let plastic = add(
        &mut b,
        Material::Plastic(PlasticMaterial {
            diffuse: red,
            specular: one,
            int_ior: 1.49,
            ext_ior: 1.0,
            alpha: 0.2,
            distribution: bsdf::Distribution::Beckmann,
            nonlinear: false,
            two_sided: false,
            emission: None,
        }),
    );
    let glass = clear_glass(&mut b, 1.5, 0.0);
    let id = Transform::IDENTITY;
    // Walls facing inwards (normal = edge_u × edge_v).
    b.object(quad(Vec3::new(-1.0, -1.0, 1.0), Vec3::X * 2.0, -Vec3::Z * 2.0), id, wall); // floor, +y
    b.object(quad(Vec3::new(-1.0, 1.0, -1.0), Vec3::X * 2.0, Vec3::Z * 2.0), id, wall); // ceiling, -y
    b.object(quad(Vec3::new(-1.0, -1.0, -1.0), Vec3::X * 2.0, Vec3::Y * 2.0), id, wall); // back, +z
    b.object(quad(Vec3::new(-1.0, -1.0, 1.0), -Vec3::Z * 2.0, Vec3::Y * 2.0), id, left); // left, +x
    b.object(quad(Vec3::new(1.0, -1.0, -1.0), Vec3::Z * 2.0, Vec3::Y * 2.0), id, wall); // right, -x
    b.object(quad(Vec3::new(-0.3, 0.99, -0.3), Vec3::X * 0.6, Vec3::Z * 0.6), id, light); // light, -y
    b.object(sphere(Vec3::new(-0.45, -0.6, -0.3), 0.4), id, gold);
    b.object(sphere(Vec3::new(0.45, -0.65, 0.2), 0.35), id, glass);
    b.object(sphere(Vec3::new(0.2, 0.2, -0.5), 0.25), id, plastic);
    b.build()
}

/// Per-pixel mean and variance of the mean from `k` renders with different seeds.
fn estimate(k: u64, spp: u32, pattern: Pattern, seed0: u64) -> (Vec<Color>, Vec<Color>) {
    let imgs: Vec<Image> = (0..k).map(|s| render_image(&room(spp, pattern, seed0 + s))).collect();
    let n = imgs[0].pixels.len();
    let mut mean = vec![Color::ZERO; n];
    let mut var = vec![Color::ZERO; n];
    for i in 0..n {
        let m = imgs.iter().fold(Color::ZERO, |a, img| a + img.pixels[i]) / k as f32;
        let v = imgs.iter().fold(Color::ZERO, |a, img| a + (img.pixels[i] - m) * (img.pixels[i] - m)) / (k - 1) as f32;
        mean[i] = m;
        var[i] = v / k as f32;
    }
    (mean, var)
}

/// The independent sampler at low spp against a Sobol reference at 16× the
/// samples, pixel by pixel: |z| beyond 4 must be rare (a biased sampler, a
/// wrong pdf or a broken MIS weight shows up as a cluster of large z).
#[test]
fn independent_and_sobol_estimates_agree_per_pixel() {
    let (m_a, v_a) = estimate(12, 4, Pattern::Independent, 100);
    let (m_b, v_b) = estimate(12, 64, Pattern::Sobol, 200);
    let mut big = 0;
    let mut total = 0;
    for i in 0..m_a.len() {
        for c in 0..3 {
            let var = v_a[i][c] + v_b[i][c];
            if var <= 0.0 {
                assert!((m_a[i][c] - m_b[i][c]).abs() < 1e-6, "pixel {i}: zero variance but different means");
                continue;
            }
            let z = (m_a[i][c] - m_b[i][c]) / var.sqrt();
            total += 1;
            if z.abs() > 4.0 {
                big += 1;
            }
        }
    }
    assert!(total > 300, "too few pixels with variance: {total}");
    assert!(big * 100 <= total, "{big} of {total} pixel channels have |z| > 4");
    // And the images agree overall.
    let mean = |m: &[Color]| m.iter().fold(Color::ZERO, |a, &c| a + c) / m.len() as f32;
    let (a, b) = (mean(&m_a), mean(&m_b));
    assert!(((a - b) / b).abs().max_element() < 0.02, "{a} vs {b}");
}

/// Renders are bit-identical for any thread count under the path tracer too.
#[test]
fn path_tracing_is_deterministic_across_threads() {
    let scene = room(4, Pattern::Sobol, 3);
    let one = common::render_image(&scene, 1);
    let three = common::render_image(&scene, 3);
    assert_eq!(one, three);
}

/// The scene tabulates each rough plastic's coat once, when it is built, and
/// only for rough plastics.
#[test]
fn rough_plastics_get_their_coat_tables_at_build() {
    let s = room(1, Pattern::Sobol, 1);
    let mut rough = 0;
    for (i, m) in s.scene.materials().iter().enumerate() {
        let coat = s.scene.rough_coat(MaterialId(i as u32));
        match m {
            Material::Plastic(p) if p.is_rough() => {
                let coat = coat.expect("a rough plastic has its coat tables");
                assert_eq!(coat.microfacet(), bsdf::Microfacet::new(p.distribution, p.alpha));
                assert_eq!(coat, &p.rough_coat().unwrap());
                rough += 1;
            }
            _ => assert!(coat.is_none(), "material {i} is not a rough plastic"),
        }
    }
    assert_eq!(rough, 1);
}

/// A floor point right under a sphere light of radius `R` and radiance `L`,
/// centred `h` above it, sees the sphere as a cap of `sin θ = R / h`: its
/// irradiance is `π·L·(R/h)²`, so a Lambertian floor of albedo ρ shows
/// `ρ·L·(R/h)²`. Near the light and away from the world's origin, where the
/// error bounds of both points are large, shadow rays must still reach the
/// light without being stopped by its own surface.
#[test]
fn a_floor_just_under_a_sphere_light_far_from_the_origin_gets_its_closed_form() {
    let (r, h, radiance, rho) = (0.2f32, 0.45f32, 1.0f32, 0.5f32);
    for x0 in [2.5f32, 300.0] {
        let at = Vec3::new(x0, 0.0, 0.0);
        let camera =
            Camera::look_at(at + Vec3::new(3.0, 0.5, 0.0), at, Vec3::Y, Projection::Perspective { vfov: 0.5 }).unwrap();
        let mut b = Builder::new(3, 3, camera);
        path_settings(&mut b, 1 << 14, Pattern::Independent);
        b.settings.max_depth = 2;
        let albedo = constant(&mut b, Color::splat(rho));
        let floor = matte(&mut b, albedo);
        let black = constant(&mut b, Color::ZERO);
        let emission = Some(Emission { radiance: Color::splat(radiance), two_sided: false });
        let light = add(&mut b, Material::Diffuse(DiffuseMaterial { reflectance: black, two_sided: false, emission }));
        b.object(plane(at, Vec3::Y), Transform::IDENTITY, floor);
        b.object(sphere(at + Vec3::new(0.0, h, 0.0), r), Transform::IDENTITY, light);
        let s = b.build();
        let (c, _) = render_pixel(&s.scene, &s.settings, 1, 1).unwrap();
        let want = rho * radiance * (r / h) * (r / h);
        for v in c.to_array() {
            assert!((v / want - 1.0).abs() < 0.02, "x0 {x0}: {v} against {want}");
        }
    }
}
