//! Films of f64 block sums: interrupted, resumed, split by samples and by
//! crops, and merged, they are bit-identical to one uninterrupted render.

mod common;
use common::*;
use prism::film::blocks_of;
use prism::*;
use std::sync::atomic::{AtomicBool, Ordering};

const SPP: u32 = 11; // not a power of two: the last blocks are small

fn scene() -> Scene {
    let cam = sphere_camera();
    let mut b = Builder::new(37, 21, cam); // not a multiple of the tile size
    b.settings.spp = SPP;
    b.settings.pattern = Pattern::Independent;
    b.settings.filter = Filter::Tent;
    b.settings.seed = 9;
    b.settings.background = Vec3::new(0.5, 0.7, 1.0);
    let ground = b.material(Vec3::splat(0.8), diffuse(0.9));
    let mir = b.material(Vec3::ONE, mirror(0.8));
    b.object(plane(Vec3::ZERO, Vec3::Y), Transform::IDENTITY, ground);
    b.object(sphere(Vec3::new(0.3, 0.6, 0.0), 0.6), Transform::IDENTITY, mir);
    b.lights.push(Light::Point { position: Vec3::new(3.0, 5.0, 4.0), intensity: Vec3::ONE, falloff: Falloff::None });
    b.build()
}

fn opts(threads: usize) -> RenderOptions {
    RenderOptions { threads }
}

/// Renders `range` of `crop` in passes of `pass` samples, uninterrupted.
fn film(s: &Scene, crop: Crop, range: std::ops::Range<u32>, pass: u32) -> Film {
    let mut f = Film::new(s.settings.width, s.settings.height, crop, range.start);
    let never = AtomicBool::new(false);
    let (finish, _) = render_film(s, &mut f, range.end, Passes::Fixed(pass), &opts(2), &never, &mut |_, _| {}).unwrap();
    assert_eq!(finish, Finish::Complete);
    assert!(f.is_consistent());
    f
}

fn full(s: &Scene) -> Crop {
    Crop::full(s.settings.width, s.settings.height)
}

fn bits(i: &Image) -> Vec<u32> {
    i.pixels.iter().flat_map(|c| c.to_array().map(f32::to_bits)).collect()
}

#[test]
fn blocks_are_the_canonical_aligned_decomposition() {
    let b = |v: &[(u64, u64)]| v.iter().map(|&(start, len)| film::Block { start, len }).collect::<Vec<_>>();
    assert_eq!(blocks_of(0..11), b(&[(0, 8), (8, 2), (10, 1)]));
    assert_eq!(blocks_of(3..8), b(&[(3, 1), (4, 4)]));
    assert_eq!(blocks_of(5..5), b(&[]));
    for r in [0..1u32, 1..17, 6..30] {
        let bl = blocks_of(r.clone());
        assert_eq!(bl.first().unwrap().start, r.start as u64);
        assert!(bl.windows(2).all(|w| w[0].end() == w[1].start));
        assert!(bl.iter().all(|b| b.len.is_power_of_two() && b.start % b.len == 0));
        assert_eq!(bl.last().unwrap().end(), r.end as u64);
    }
}

#[test]
fn the_pass_size_and_thread_count_do_not_change_the_film() {
    let s = scene();
    let one = film(&s, full(&s), 0..SPP, 1);
    for pass in [2, 3, 4, 16] {
        assert_eq!(film(&s, full(&s), 0..SPP, pass), one, "pass {pass}");
    }
    let mut f = Film::new(37, 21, full(&s), 0);
    render_film(&s, &mut f, SPP, Passes::Fixed(4), &opts(1), &AtomicBool::new(false), &mut |_, _| {}).unwrap();
    assert_eq!(f, one);
    // Timed passes start at one sample and grow by up to 16× (aligned), and change nothing either.
    let mut f = Film::new(37, 21, full(&s), 0);
    let mut ends = Vec::new();
    let timed = Passes::Timed(std::time::Duration::from_secs(3600));
    render_film(&s, &mut f, SPP, timed, &opts(2), &AtomicBool::new(false), &mut |f, _| ends.push(f.samples.end))
        .unwrap();
    assert_eq!(ends[0], 1);
    assert!(ends.len() >= 2 && ends.windows(2).all(|w| w[1] > w[0] && w[1] <= 17 * w[0].max(1)), "{ends:?}");
    assert_eq!(*ends.last().unwrap(), SPP);
    assert_eq!(f, one);
}

#[test]
fn the_film_mean_is_close_to_the_f32_render() {
    let s = scene();
    let a = film(&s, full(&s), 0..SPP, 4).image();
    let b = render_image(&s, 2);
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        assert!((*p - *q).abs().max_element() <= 1e-6 * q.abs().max_element().max(1.0), "{p} vs {q}");
    }
}

#[test]
fn cancelled_and_resumed_at_any_pass_is_bit_identical() {
    let s = scene();
    let reference = film(&s, full(&s), 0..SPP, 2);
    for stop_after in 1..=5 {
        let cancel = AtomicBool::new(false);
        let mut f = Film::new(37, 21, full(&s), 0);
        let mut passes = 0;
        let (finish, _) = render_film(&s, &mut f, SPP, Passes::Fixed(2), &opts(2), &cancel, &mut |_, _| {
            passes += 1;
            if passes == stop_after {
                cancel.store(true, Ordering::SeqCst);
            }
        })
        .unwrap();
        assert_eq!(finish, Finish::Cancelled);
        assert_eq!(f.samples, 0..2 * stop_after);
        // Resume (with another pass size and thread count: they do not matter).
        let (finish, _) =
            render_film(&s, &mut f, SPP, Passes::Fixed(3), &opts(1), &AtomicBool::new(false), &mut |_, _| {}).unwrap();
        assert_eq!(finish, Finish::Complete);
        assert_eq!(f, reference, "stopped after {stop_after} passes");
        assert_eq!(bits(&f.image()), bits(&reference.image()));
    }
}

#[test]
fn merged_sample_ranges_equal_one_render_in_any_order() {
    let s = scene();
    let reference = film(&s, full(&s), 0..SPP, 4);
    for cuts in [vec![0, 5, SPP], vec![0, 3, 4, SPP], vec![0, 1, 7, 10, SPP]] {
        let parts: Vec<Film> = cuts.windows(2).map(|w| film(&s, full(&s), w[0]..w[1], 2)).collect();
        let mut refs: Vec<&Film> = parts.iter().collect();
        refs.reverse();
        let merged = Film::merge(&refs).unwrap();
        assert_eq!(merged, reference, "cuts {cuts:?}");
        assert_eq!(bits(&merged.image()), bits(&reference.image()));
    }
}

#[test]
fn merged_crops_and_mixed_parts_equal_one_render() {
    let s = scene();
    let reference = film(&s, full(&s), 0..SPP, 4);
    let q = |x0, y0, x1, y1| Crop { x0, y0, x1, y1 };
    let quads = [q(0, 0, 20, 9), q(20, 0, 37, 9), q(0, 9, 20, 21), q(20, 9, 37, 21)];
    let parts: Vec<Film> = quads.iter().map(|&c| film(&s, c, 0..SPP, 4)).collect();
    let merged = Film::merge(&parts.iter().collect::<Vec<_>>()).unwrap();
    assert_eq!(merged, reference);
    assert_eq!(bits(&merged.image()), bits(&reference.image()));
    // The left half in two sample ranges, the right half whole.
    let mixed = [
        film(&s, q(0, 0, 20, 21), 0..6, 4),
        film(&s, q(20, 0, 37, 21), 0..SPP, 4),
        film(&s, q(0, 0, 20, 21), 6..SPP, 4),
    ];
    assert_eq!(Film::merge(&mixed.iter().collect::<Vec<_>>()).unwrap(), reference);
}

#[test]
fn overlapping_or_incomplete_parts_are_refused() {
    let s = scene();
    let a = film(&s, full(&s), 0..6, 4);
    let b = film(&s, full(&s), 5..SPP, 4);
    assert_eq!(Film::merge(&[&a, &b]), Err(MergeError::Overlap(0, 1)));
    let c = film(&s, full(&s), 7..SPP, 4);
    assert!(matches!(Film::merge(&[&a, &c]), Err(MergeError::Gap { .. })), "samples 6..7 missing");
    let left = film(&s, Crop { x0: 0, y0: 0, x1: 20, y1: 21 }, 0..SPP, 4);
    let top = film(&s, Crop { x0: 0, y0: 0, x1: 37, y1: 5 }, 0..SPP, 4);
    assert_eq!(Film::merge(&[&left, &top]), Err(MergeError::Overlap(0, 1)));
    let right_top = film(&s, Crop { x0: 20, y0: 0, x1: 37, y1: 5 }, 0..SPP, 4);
    let err = Film::merge(&[&left, &right_top]).unwrap_err();
    assert!(err.to_string().contains("pixel (20, 5)"), "{err}");
    assert_eq!(Film::merge(&[]), Err(MergeError::Empty));
    // A film of another size, or a broken one, is refused rather than rendered into.
    let never = AtomicBool::new(false);
    let mut wrong = Film::new(36, 21, Crop::full(36, 21), 0);
    let e = render_film(&s, &mut wrong, SPP, Passes::Fixed(4), &opts(1), &never, &mut |_, _| {});
    assert!(matches!(e, Err(prism::render::RenderError::Film)));
    let mut broken = a.clone();
    broken.counts.pop();
    let e = render_film(&s, &mut broken, SPP, Passes::Fixed(4), &opts(1), &never, &mut |_, _| {});
    assert!(matches!(e, Err(prism::render::RenderError::Film)));
}

#[test]
fn nonfinite_samples_never_reach_the_film_on_any_path() {
    let mut s = scene();
    s.settings.background = Vec3::new(f32::NAN, 1.0, f32::INFINITY);
    let whole = film(&s, full(&s), 0..SPP, 4);
    let missing: u64 = whole.counts.iter().map(|&n| (SPP - n) as u64).sum();
    assert!(missing > 0, "the sky is visible");
    assert_eq!(whole.nonfinite, missing);
    assert!(whole.sums.iter().flatten().all(|v| v.is_finite()));
    assert!(whole.image().pixels.iter().all(|c| c.is_finite()));
    let parts = [film(&s, full(&s), 0..4, 4), film(&s, full(&s), 4..SPP, 4)];
    let merged = Film::merge(&[&parts[0], &parts[1]]).unwrap();
    assert_eq!(merged, whole);
    let mut seen = 0;
    let mut f = Film::new(37, 21, full(&s), 0);
    let (_, st) = render_film(&s, &mut f, SPP, Passes::Fixed(4), &opts(2), &AtomicBool::new(false), &mut |_, st| {
        seen = st.nonfinite;
    })
    .unwrap();
    assert_eq!((st.nonfinite, seen), (whole.nonfinite, whole.nonfinite));
}
