//! Splatting films (Mitsuba 3's): every sample adds to the pixels its filter
//! reaches, each pixel its weighted sum over its sum of weights. What it
//! must give: the same image as importance sampling the filter, less noise at
//! equal samples, exact constants, and crops whose inside is the whole
//! render's. (That splatted films resume and merge bit for bit is tested with
//! every other film in `progressive.rs`.)

mod common;
use common::*;
use prism::*;

fn scene(filter: Filter, splat: bool, spp: u32, integrator: IntegratorKind) -> TestScene {
    let mut b = Builder::new(24, 16, sphere_camera());
    b.settings.spp = spp;
    b.settings.pattern = Pattern::Independent;
    b.settings.filter = filter;
    b.settings.splat = splat;
    b.settings.integrator = integrator;
    b.settings.max_depth = 3;
    b.settings.seed = 3;
    b.background = Vec3::new(0.5, 0.7, 1.0);
    let ground = b.material(Vec3::splat(0.8), diffuse(0.9));
    let mir = b.material(Vec3::ONE, mirror(0.8));
    b.object(plane(Vec3::ZERO, Vec3::Y), Transform::IDENTITY, ground);
    b.object(sphere(Vec3::new(0.3, 0.6, 0.0), 0.6), Transform::IDENTITY, mir);
    b.lights.push(Light::Point { position: Vec3::new(3.0, 5.0, 4.0), intensity: Vec3::ONE, falloff: Falloff::None });
    b.build()
}

fn rmse(a: &Image, b: &Image) -> f64 {
    let n = a.pixels.len() as f64 * 3.0;
    let s: f64 = a.pixels.iter().zip(&b.pixels).map(|(p, q)| (*p - *q).length_squared() as f64).sum();
    (s / n).sqrt()
}

#[test]
fn the_reach_is_every_pixel_whose_centre_the_filter_can_touch() {
    assert_eq!(Filter::Box.splat_reach(), 0);
    assert_eq!(Filter::Tent.splat_reach(), 1);
    assert_eq!(Filter::GAUSSIAN.splat_reach(), 2);
    assert_eq!(
        Filter::Gaussian { stddev: 0.3 }.splat_reach(),
        1,
        "radius 1.2: centres up to 1.7 px from the pixel's corners"
    );
    assert_eq!(film::channels(0), 3);
    assert_eq!(film::channels(1), 36);
    // Splatting with the box is each sample in its own pixel: the plain film.
    let s = Settings { splat: true, ..Settings::default() };
    assert_eq!(s.splat_reach(), 0);
    let wide = Settings { splat: true, filter: Filter::Gaussian { stddev: 4.0 }, ..Settings::default() };
    assert!(wide.check().unwrap_err().to_string().contains("reaches 16 pixels"), "refused, not allocated");
}

#[test]
fn a_constant_image_stays_exactly_constant_to_its_edges() {
    let sky = Vec3::new(0.25, 0.5, 0.75);
    let camera = sphere_camera();
    let mut b = Builder::new(13, 9, camera);
    b.background = sky;
    b.settings.integrator = IntegratorKind::Path;
    b.settings.filter = Filter::GAUSSIAN;
    b.settings.splat = true;
    b.settings.spp = 5;
    let s = b.build();
    let image = render_image(&s, 2);
    for p in &image.pixels {
        assert_eq!(p.to_array().map(f32::to_bits), sky.to_array().map(f32::to_bits));
    }
}

#[test]
fn splatting_converges_to_the_filter_sampled_image_with_less_noise() {
    let path = IntegratorKind::Path;
    for filter in [Filter::Tent, Filter::GAUSSIAN] {
        let reference = render_image(&scene(filter, false, 2048, path), 2);
        let splat = render_image(&scene(filter, true, 2048, path), 2);
        // Both estimate the filter-weighted image: they agree to their noise.
        let mean = |i: &Image| i.pixels.iter().map(|p| p.x as f64 + p.y as f64 + p.z as f64).sum::<f64>();
        let rel = mean(&splat) / mean(&reference) - 1.0;
        assert!(rel.abs() < 2e-3, "{filter:?}: mean {rel:+.5}");
        let e = rmse(&splat, &reference);
        assert!(e < 0.01, "{filter:?}: RMSE {e}");
        // At 4 samples a pixel the splatted image is nearer the converged one:
        // each pixel averages the samples of its neighbours too.
        let few = |splat| render_image(&scene(filter, splat, 4, path), 2);
        let (sampled, splatted) = (rmse(&few(false), &reference), rmse(&few(true), &reference));
        assert!(splatted < 0.8 * sampled, "{filter:?}: splatted RMSE {splatted} vs sampled {sampled}");
    }
}

#[test]
fn a_crop_is_the_whole_render_inside_and_misses_its_outer_neighbours_at_its_edge() {
    let s = scene(Filter::Tent, true, 8, IntegratorKind::Path);
    let whole = render_image(&s, 2);
    let crop = Crop { x0: 5, y0: 4, x1: 17, y1: 12 };
    let part = Settings { crop: Some(crop), ..s.settings.clone() };
    let cropped = prism::render(&s.scene, &part, &Threads::new(2).unwrap()).unwrap().0;
    let mut edge_differs = false;
    for y in crop.y0..crop.y1 {
        for x in crop.x0..crop.x1 {
            let inside = x > crop.x0 && y > crop.y0 && x + 1 < crop.x1 && y + 1 < crop.y1;
            let same = cropped.get(x, y).to_array().map(f32::to_bits) == whole.get(x, y).to_array().map(f32::to_bits);
            if inside {
                assert!(same, "pixel {x},{y}");
            } else {
                edge_differs |= !same;
            }
        }
    }
    assert!(edge_differs, "the edge pixels lack the samples from outside the crop");
}

#[test]
fn films_that_splat_differently_are_not_merged_or_resumed() {
    let plain = scene(Filter::Tent, false, 4, IntegratorKind::Path);
    let splat = scene(Filter::Tent, true, 4, IntegratorKind::Path);
    let threads = Threads::new(1).unwrap();
    let run = |s: &TestScene, samples| {
        let settings = Settings { samples: Some(samples), ..s.settings.clone() };
        let mut session = Session::new(&s.scene, settings, &threads).unwrap();
        session.run(&mut ()).unwrap();
        session.into_film()
    };
    let (a, b) = (run(&plain, 0..2), run(&splat, 2..4));
    assert_eq!(Film::merge(&[&a, &b]), Err(MergeError::Splat(1, 1, 0)));
    let resumed = Session::resume(&splat.scene, splat.settings.clone(), a, &threads).err();
    assert!(matches!(resumed, Some(RenderError::Film(m)) if m.contains("reach")));
}
