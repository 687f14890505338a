//! Renders are bit-identical for any thread count and across runs.

mod common;
use common::*;
use prism::*;

fn scene() -> TestScene {
    let cam = sphere_camera();
    let mut b = Builder::new(53, 37, cam); // not a multiple of the tile size
    b.settings.spp = 5;
    b.settings.pattern = Pattern::Stratified;
    b.settings.filter = Filter::Tent;
    b.settings.seed = 42;
    b.background = Vec3::new(0.5, 0.7, 1.0);
    let ground = b.material(Vec3::splat(0.8), diffuse(0.9));
    let glass = b.material(
        Vec3::ONE,
        Phong { ka: 0.0, kd: 0.0, ks: 1.0, kt: Vec3::ONE, fresnel: true, casts_shadow: false, ..Phong::default() },
    );
    let mir = b.material(Vec3::ONE, mirror(0.8));
    b.object(plane(Vec3::ZERO, Vec3::Y), Transform::IDENTITY, ground);
    b.object(sphere(Vec3::new(-0.8, 0.6, 0.0), 0.6), Transform::IDENTITY, glass);
    b.object(sphere(Vec3::new(0.8, 0.6, 0.0), 0.6), Transform::IDENTITY, mir);
    b.lights.push(Light::Point { position: Vec3::new(3.0, 5.0, 4.0), intensity: Vec3::ONE, falloff: Falloff::None });
    b.build()
}

#[test]
fn one_and_many_threads_are_bit_identical() {
    let s = scene();
    let one = render_image(&s, 1);
    for threads in [2, 3, 4] {
        let many = render_image(&s, threads);
        let same = one
            .pixels
            .iter()
            .zip(&many.pixels)
            .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits));
        assert!(same, "{threads} threads differ from 1");
    }
    let again = render_image(&s, 2);
    assert!(
        one.pixels
            .iter()
            .zip(&again.pixels)
            .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits))
    );
}

#[test]
fn seed_changes_the_jitter() {
    // One built scene, rendered with two seeds.
    let a = scene();
    let b = TestScene { scene: a.scene.clone(), settings: Settings { seed: 43, ..a.settings.clone() } };
    assert_ne!(render_image(&a, 2).pixels, render_image(&b, 2).pixels);
}

/// One built scene renders with any settings exactly as a scene built for
/// each: nothing of a render's settings is cached in the scene.
#[test]
fn one_built_scene_serves_many_settings() {
    let built = scene();
    let threads = Threads::new(2).unwrap();
    let variants = [
        Settings { width: 20, height: 31, ..built.settings.clone() },
        Settings { integrator: IntegratorKind::Path, spp: 3, pattern: Pattern::Sobol, ..built.settings.clone() },
        Settings { integrator: IntegratorKind::Raycast, filter: Filter::GAUSSIAN, ..built.settings.clone() },
        Settings { integrator: IntegratorKind::Debug(DebugView::Normal), ..built.settings.clone() },
        built.settings.clone(),
    ];
    let bits = |i: &Image| i.pixels.iter().flat_map(|c| c.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    for s in variants {
        // The same scene, by reference, render after render.
        let (again, _) = render(&built.scene, &s, &threads).unwrap();
        let fresh = render_image(&TestScene { scene: scene().scene, settings: s.clone() }, 2);
        assert_eq!((again.width, again.height), (s.width, s.height));
        assert_eq!(bits(&again), bits(&fresh), "{s:?}");
    }
}
