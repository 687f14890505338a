//! Films of f64 block sums: interrupted, resumed, split by samples and by
//! crops, and merged, they are bit-identical to one uninterrupted render,
//! whether each sample adds to its own pixel or is splatted over its
//! neighbours.

mod common;
use common::*;
use prism::film::blocks_of;
use prism::*;

const SPP: u32 = 11; // not a power of two: the last blocks are small

fn scene() -> TestScene {
    scene_with(|_| {})
}

/// [`scene`], and the same with its samples splatted through the tent.
fn scenes() -> [TestScene; 2] {
    [scene(), scene_with(|b| b.settings.splat = true)]
}

/// [`scene`] with an environment light of constant radiance `sky`.
fn scene_with_sky(sky: Color) -> TestScene {
    scene_with(|b| b.lights.push(Light::Environment(Box::new(prism::light::Environment::constant(sky)))))
}

fn scene_with(edit: impl Fn(&mut Builder)) -> TestScene {
    let cam = sphere_camera();
    let mut b = Builder::new(37, 21, cam); // not a multiple of the tile size
    b.settings.spp = SPP;
    b.settings.pattern = Pattern::Independent;
    b.settings.filter = Filter::Tent;
    b.settings.seed = 9;
    b.background = Vec3::new(0.5, 0.7, 1.0);
    let ground = b.material(Vec3::splat(0.8), diffuse(0.9));
    let mir = b.material(Vec3::ONE, mirror(0.8));
    b.object(plane(Vec3::ZERO, Vec3::Y), Transform::IDENTITY, ground);
    b.object(sphere(Vec3::new(0.3, 0.6, 0.0), 0.6), Transform::IDENTITY, mir);
    b.lights.push(Light::Point { position: Vec3::new(3.0, 5.0, 4.0), intensity: Vec3::ONE, falloff: Falloff::None });
    edit(&mut b);
    b.build()
}

fn threads(n: usize) -> Threads {
    Threads::new(n).unwrap()
}

/// The scene's settings for samples `range` of `crop`.
fn part(s: &TestScene, crop: Crop, range: std::ops::Range<u32>) -> Settings {
    Settings { crop: Some(crop), samples: Some(range), ..s.settings.clone() }
}

/// Renders `range` of `crop` in passes of `pass` samples, uninterrupted.
fn film(s: &TestScene, crop: Crop, range: std::ops::Range<u32>, pass: u32) -> Film {
    let mut session = Session::new(&s.scene, part(s, crop, range), &threads(2)).unwrap().passes(Passes::Fixed(pass));
    assert_eq!(session.run(&mut ()).unwrap().finish, Finish::Complete);
    let f = session.into_film();
    assert!(f.is_consistent());
    f
}

fn full(s: &TestScene) -> Crop {
    Crop::full(s.settings.width, s.settings.height)
}

fn bits(i: &Image) -> Vec<u32> {
    i.pixels.iter().flat_map(|c| c.to_array().map(f32::to_bits)).collect()
}

/// Records the films' sample ends after each pass; stops after `stop_after` passes.
struct Watch {
    ends: Vec<u32>,
    stop_after: Option<usize>,
    handle: Option<SessionHandle>,
}

impl Observer for Watch {
    fn pass(&mut self, r: &PassReport) -> Flow {
        self.ends.push(r.film.samples.end);
        if Some(self.ends.len()) == self.stop_after {
            match &self.handle {
                Some(h) => h.cancel(),
                None => return Flow::Stop,
            }
        }
        Flow::Continue
    }
}

fn watch(stop_after: Option<usize>, handle: Option<SessionHandle>) -> Watch {
    Watch { ends: Vec::new(), stop_after, handle }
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
    for s in scenes() {
        let one = film(&s, full(&s), 0..SPP, 1);
        for pass in [2, 3, 4, 16] {
            assert_eq!(film(&s, full(&s), 0..SPP, pass), one, "pass {pass}");
        }
        let mut session = Session::new(&s.scene, s.settings.clone(), &threads(1)).unwrap().passes(Passes::Fixed(4));
        session.run(&mut ()).unwrap();
        assert_eq!(session.film(), &one);
        // Timed passes start at one sample and grow by up to 16× (aligned), and change nothing either.
        let timed = Passes::Timed(std::time::Duration::from_secs(3600));
        let mut session = Session::new(&s.scene, s.settings.clone(), &threads(2)).unwrap().passes(timed);
        let mut w = watch(None, None);
        session.run(&mut w).unwrap();
        let ends = w.ends;
        assert_eq!(ends[0], 1);
        assert!(ends.len() >= 2 && ends.windows(2).all(|w| w[1] > w[0] && w[1] <= 17 * w[0].max(1)), "{ends:?}");
        assert_eq!(*ends.last().unwrap(), SPP);
        assert_eq!(session.film(), &one);
    }
}

#[test]
fn a_one_shot_render_and_one_pixel_are_the_films_bits() {
    // One loop: `render`, a session in passes and `render_pixel` agree exactly.
    for s in scenes() {
        let a = film(&s, full(&s), 0..SPP, 4).image();
        let b = render_image(&s, 2);
        assert_eq!(bits(&a), bits(&b));
        for (x, y) in [(0, 0), (18, 10), (36, 20)] {
            let (c, n) = render_pixel(&s.scene, &s.settings, x, y).unwrap();
            assert_eq!(c.to_array().map(f32::to_bits), a.get(x, y).to_array().map(f32::to_bits), "pixel {x},{y}");
            assert_eq!(n, SPP);
        }
    }
}

#[test]
fn cancelled_and_resumed_at_any_pass_is_bit_identical() {
    for s in scenes() {
        let reference = film(&s, full(&s), 0..SPP, 2);
        for stop_after in 1..=5 {
            for by_handle in [false, true] {
                let mut session =
                    Session::new(&s.scene, s.settings.clone(), &threads(2)).unwrap().passes(Passes::Fixed(2));
                let handle = by_handle.then(|| session.handle());
                let outcome = session.run(&mut watch(Some(stop_after), handle)).unwrap();
                let want = if by_handle { Finish::Cancelled } else { Finish::Stopped };
                assert_eq!(outcome.finish, want);
                // Cancelled between passes: the pass in progress finished first.
                let done = 2 * stop_after as u32;
                assert_eq!(session.film().samples, 0..done);
                assert_eq!(session.handle().progress().done, u64::from(done) * full(&s).area() as u64);
                // Resume (with another pass size and thread count: they do not matter).
                let f = session.into_film();
                let mut resumed =
                    Session::resume(&s.scene, s.settings.clone(), f, &threads(1)).unwrap().passes(Passes::Fixed(3));
                assert_eq!(resumed.run(&mut ()).unwrap().finish, Finish::Complete);
                assert_eq!(resumed.film(), &reference, "stopped after {stop_after} passes");
                assert_eq!(bits(&resumed.film().image()), bits(&reference.image()));
            }
        }
    }
}

#[test]
fn a_time_limit_stops_after_a_pass_and_saves_come_between_passes() {
    let s = scene();
    let zero = Some(std::time::Duration::ZERO);
    let mut session =
        Session::new(&s.scene, s.settings.clone(), &threads(2)).unwrap().passes(Passes::Fixed(3)).time_limit(zero);
    assert_eq!(session.run(&mut ()).unwrap().finish, Finish::TimeLimit);
    assert_eq!(session.film().samples, 0..3);
    // Saves after every pass but the last.
    struct Saves(Vec<u32>);
    impl Observer for Saves {
        fn save(&mut self, film: &Film) -> Flow {
            self.0.push(film.samples.end);
            Flow::Continue
        }
    }
    let mut session =
        Session::new(&s.scene, s.settings.clone(), &threads(2)).unwrap().passes(Passes::Fixed(3)).save_every(zero);
    let mut saves = Saves(Vec::new());
    assert_eq!(session.run(&mut saves).unwrap().finish, Finish::Complete);
    assert_eq!(saves.0, [3, 6, 9]);
}

#[test]
fn merged_sample_ranges_equal_one_render_in_any_order() {
    for s in scenes() {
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
}

#[test]
fn merged_crops_and_mixed_parts_equal_one_render() {
    for s in scenes() {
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
    // A film of another size, crop or samples, or a broken one, is refused
    // rather than rendered into.
    let resume = |f: Film, settings: Settings| Session::resume(&s.scene, settings, f, &threads(1)).err();
    let wrong = Film::new(36, 21, Crop::full(36, 21), 0);
    assert!(matches!(resume(wrong, s.settings.clone()), Some(RenderError::Film(_))));
    let mut broken = a.clone();
    broken.counts.pop();
    assert!(matches!(resume(broken, s.settings.clone()), Some(RenderError::Film(_))));
    assert!(matches!(resume(a.clone(), part(&s, full(&s), 1..SPP)), Some(RenderError::Film(_))));
    assert!(matches!(resume(left.clone(), s.settings.clone()), Some(RenderError::Film(_))));
    // The library refuses a sample range past spp (it would land in the pixel
    // below with stratified sampling) and a crop outside the image.
    let past = Session::new(&s.scene, part(&s, full(&s), 4..SPP + 1), &threads(1)).err();
    assert!(matches!(past, Some(RenderError::Settings(_))), "{past:?}");
    let outside = Session::new(&s.scene, part(&s, Crop { x0: 0, y0: 0, x1: 38, y1: 21 }, 0..SPP), &threads(1)).err();
    assert!(matches!(outside, Some(RenderError::Settings(_))));
    assert!(render_pixel(&s.scene, &part(&s, full(&s), 0..SPP + 1), 0, 0).is_err());
}

#[test]
fn nonfinite_samples_never_reach_the_film_on_any_path() {
    let s = scene();
    let mut b = Scene::builder(*s.scene.camera());
    b.background(Vec3::new(f32::NAN, 1.0, f32::INFINITY));
    assert!(matches!(b.build(), Err(SceneError::BadColour { what: "background", .. })), "refused by the builder");
    // A light that is not finite still gives non-finite samples.
    let s = scene_with_sky(Vec3::new(f32::NAN, 1.0, f32::INFINITY));
    let whole = film(&s, full(&s), 0..SPP, 4);
    let missing: u64 = whole.counts.iter().map(|&n| (SPP - n) as u64).sum();
    assert!(missing > 0, "the sky is visible");
    assert_eq!(whole.nonfinite, missing);
    assert!(whole.sums.iter().all(|v| v.is_finite()));
    assert!(whole.image().pixels.iter().all(|c| c.is_finite()));
    let parts = [film(&s, full(&s), 0..4, 4), film(&s, full(&s), 4..SPP, 4)];
    let merged = Film::merge(&[&parts[0], &parts[1]]).unwrap();
    assert_eq!(merged, whole);
    struct Seen(u64);
    impl Observer for Seen {
        fn pass(&mut self, r: &PassReport) -> Flow {
            self.0 = r.stats.nonfinite;
            Flow::Continue
        }
    }
    let mut seen = Seen(0);
    let mut session = Session::new(&s.scene, s.settings.clone(), &threads(2)).unwrap().passes(Passes::Fixed(4));
    let st = session.run(&mut seen).unwrap().stats;
    assert_eq!((st.nonfinite, seen.0), (whole.nonfinite, whole.nonfinite));
}

#[test]
fn rgb_is_the_image_without_padding() {
    let s = scene();
    let (w, h) = (s.settings.width, s.settings.height);
    // A crop, so that the black outside it is checked too.
    let f = film(&s, Crop { x0: 1, y0: 2, x1: w - 1, y1: h - 1 }, 0..2, 1);
    let rgb: Vec<u32> = f.rgb().iter().map(|v| v.to_bits()).collect();
    assert_eq!(rgb.len(), (w * h * 3) as usize);
    assert_eq!(rgb, bits(&f.image()));
    assert!(rgb.iter().any(|&b| b != 0));
}
