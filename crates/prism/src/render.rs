//! Parallel rendering over tiles. Each pixel's samples depend only on
//! (seed, pixel, sample index), so any thread count gives the same image.

use crate::image::Image;
use crate::integrator::{RayCounts, radiance};
use crate::math::{Color, Ray, Vec2};
use crate::sampler::{PixelStream, Sampler};
use crate::scene::Scene;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Tile side in pixels.
pub const TILE: u32 = 16;

/// Options of one render call that do not change the image.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    /// Worker threads; 0 uses all cores.
    pub threads: usize,
}

/// What a render did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Wall time of the render.
    pub time: Duration,
    /// Rays traced.
    pub rays: RayCounts,
    /// Samples that were NaN or infinite and were left out of the film.
    pub nonfinite: u64,
    /// Threads used.
    pub threads: usize,
}

impl RenderStats {
    /// Millions of rays per second.
    pub fn mrays_per_s(&self) -> f64 {
        self.rays.total() as f64 / self.time.as_secs_f64().max(1e-9) / 1e6
    }
}

/// Why a render could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The thread pool could not be created.
    #[error("could not start {threads} render threads: {source}")]
    Threads {
        /// Requested threads.
        threads: usize,
        /// The cause.
        source: rayon::ThreadPoolBuildError,
    },
    /// A film given to [`render_film`](crate::render_film) is not of the
    /// scene's image size or breaks its invariants ([`Film::is_consistent`](crate::Film::is_consistent)).
    #[error("the film does not fit the scene or is inconsistent")]
    Film,
}

/// The camera ray of sample `index` of pixel `(x, y)`.
pub fn camera_ray(scene: &Scene, x: u32, y: u32, index: u32) -> Ray {
    camera_sample(scene, x, y, index).0
}

/// The camera ray of sample `index` of pixel `(x, y)` and the sampler for the
/// rest of the sample's random numbers.
pub fn camera_sample(scene: &Scene, x: u32, y: u32, index: u32) -> (Ray, Sampler) {
    camera_sample_in(scene, &pixel_stream(scene, x, y), x, y, index)
}

/// The samples of pixel `(x, y)`.
#[inline]
fn pixel_stream(scene: &Scene, x: u32, y: u32) -> PixelStream {
    let s = &scene.settings;
    PixelStream::new(s.pattern, s.seed, y as u64 * s.width as u64 + x as u64)
}

/// [`camera_sample`] with the pixel's samples hashed once.
#[inline]
fn camera_sample_in(scene: &Scene, stream: &PixelStream, x: u32, y: u32, index: u32) -> (Ray, Sampler) {
    let s = &scene.settings;
    let off = scene.filter.offset(stream.offset(index, scene.grid));
    let f = Vec2::new(x as f32, y as f32) + off;
    let mut sampler = stream.sampler(index);
    let ray = if scene.camera.has_lens() {
        let lens = sampler.next_2d();
        scene.camera.ray_lens(f.x, f.y, s.width, s.height, lens)
    } else {
        scene.camera.ray(f.x, f.y, s.width, s.height)
    };
    (ray, sampler)
}

/// Camera samples made at once by [`for_samples`].
const CAMERA_BATCH: usize = 16;

/// Calls `f(index, ray, sampler)` for each sample `index` in `samples` of
/// pixel `(x, y)`, in order, with [`camera_sample`]'s ray and sampler. The
/// camera samples are made a batch at a time before their paths are traced:
/// each is a long chain of dependent hashing, filter inversion and
/// normalisation, and made together the CPU overlaps them (made one before
/// each path, each waited for the previous path's end). `buf` is scratch.
#[inline]
pub(crate) fn for_samples(
    scene: &Scene,
    x: u32,
    y: u32,
    samples: std::ops::Range<u32>,
    buf: &mut Vec<(Ray, Sampler)>,
    mut f: impl FnMut(u32, &Ray, &mut Sampler),
) {
    let stream = pixel_stream(scene, x, y);
    let mut start = samples.start;
    while start < samples.end {
        let end = samples.end.min(start + CAMERA_BATCH as u32);
        buf.clear();
        buf.extend((start..end).map(|i| camera_sample_in(scene, &stream, x, y, i)));
        for (i, (ray, sampler)) in (start..end).zip(buf.iter_mut()) {
            f(i, ray, sampler);
        }
        start = end;
    }
}

/// Renders the scene. `progress(done, total)` is called (from any thread) as
/// pixels complete.
pub fn render(
    scene: &Scene,
    options: &RenderOptions,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<(Image, RenderStats), RenderError> {
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|source| RenderError::Threads { threads: options.threads, source })?;
    let threads = pool.current_num_threads();
    let (w, h) = (scene.settings.width, scene.settings.height);
    let (tx, ty) = (w.div_ceil(TILE), h.div_ceil(TILE));
    let total = w as u64 * h as u64;
    let done = AtomicU64::new(0);
    let tiles: Vec<(Vec<Color>, RayCounts, u64)> = pool.install(|| {
        (0..tx * ty)
            .into_par_iter()
            .map(|t| {
                let r = render_tile(scene, t % tx * TILE, t / tx * TILE);
                let n = done.fetch_add(r.0.len() as u64, Ordering::Relaxed) + r.0.len() as u64;
                progress(n, total);
                r
            })
            .collect()
    });
    let mut image = Image::new(w, h);
    let mut stats = RenderStats { threads, ..Default::default() };
    for (t, (pixels, counts, nonfinite)) in tiles.into_iter().enumerate() {
        let (x0, y0) = (t as u32 % tx * TILE, t as u32 / tx * TILE);
        let tw = TILE.min(w - x0);
        for (i, c) in pixels.into_iter().enumerate() {
            let (x, y) = (x0 + i as u32 % tw, y0 + i as u32 / tw);
            image.pixels[(y * w + x) as usize] = c;
        }
        stats.rays.add(&counts);
        stats.nonfinite += nonfinite;
    }
    stats.time = start.elapsed();
    Ok((image, stats))
}

fn render_tile(scene: &Scene, x0: u32, y0: u32) -> (Vec<Color>, RayCounts, u64) {
    let s = &scene.settings;
    let (x1, y1) = ((x0 + TILE).min(s.width), (y0 + TILE).min(s.height));
    let mut counts = RayCounts::default();
    let mut nonfinite = 0;
    let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
    let mut buf = Vec::with_capacity(CAMERA_BATCH);
    for y in y0..y1 {
        for x in x0..x1 {
            let mut sum = Color::ZERO;
            let mut n = 0u32;
            for_samples(scene, x, y, 0..s.spp, &mut buf, |_, ray, sampler| {
                let l = radiance(scene, ray, sampler, &mut counts);
                if l.is_finite() {
                    sum += l;
                    n += 1;
                } else {
                    nonfinite += 1;
                }
            });
            out.push(if n > 0 { sum / n as f32 } else { Color::ZERO });
        }
    }
    (out, counts, nonfinite)
}
