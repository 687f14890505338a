//! The one render loop: camera samples, the bands of a pass, the thread pool.
//!
//! Every render goes through one function, `render_pass`: it adds a range of samples to
//! every pixel of a [`Film`]'s crop, band by band on a [`Threads`] pool, each
//! pixel's samples summed along the film's fixed tree of blocks. Each
//! pixel's samples depend only on (seed, pixel, sample index), so any thread
//! count, pass split, crop or merge gives the same bits. A
//! [`Session`] schedules the passes; [`render()`] is one
//! session of one pass, and [`render_pixel`] runs the same per-pixel code for
//! one pixel.

use crate::camera::Camera;
use crate::film::{Block, Crop, Film, Stack, mean_of};
use crate::image::Image;
use crate::integrator::{RayCounts, radiance};
use crate::math::{Color, Ray, Vec2};
use crate::sampler::{Filter, FilterSampler, Pattern, PixelStream, Sampler, grid_dims};
use crate::scene::Scene;
use crate::session::{Passes, Session};
use crate::settings::{Settings, SettingsError};
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// Rows of pixels a thread renders at a time: a band is one contiguous run
/// of the film's row-major sums.
pub const BAND: u32 = 4;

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
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// A film to continue is not of the settings' image size, crop and
    /// sample range, or breaks its invariants ([`Film::is_consistent`]).
    #[error("the film does not fit the render: {0}")]
    Film(String),
}

/// The render threads: one pool, made once and shared by every render of a
/// session (and by sessions that clone it).
#[derive(Clone)]
pub struct Threads {
    pool: Arc<rayon::ThreadPool>,
}

impl Threads {
    /// A pool of `threads` threads; 0 uses every core.
    pub fn new(threads: usize) -> Result<Self, RenderError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("prism-render-{i}"))
            .build()
            .map_err(|source| RenderError::Threads { threads, source })?;
        Ok(Self { pool: Arc::new(pool) })
    }

    /// How many threads it has.
    pub fn count(&self) -> usize {
        self.pool.current_num_threads()
    }

    pub(crate) fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.install(f)
    }
}

impl std::fmt::Debug for Threads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Threads").field("count", &self.count()).finish()
    }
}

/// Renders `settings`' samples of its crop in one pass and returns the whole
/// image (black outside the crop): a [`Session`] that runs to the end.
pub fn render(scene: &Scene, settings: &Settings, threads: &Threads) -> Result<(Image, RenderStats), RenderError> {
    let mut session = Session::new(scene, settings.clone(), threads)?.passes(Passes::Whole);
    let outcome = session.run(&mut ())?;
    Ok((session.film().image(), outcome.stats))
}

/// How the samples of a render's pixels are placed: the pixel filter's
/// sampler, the grid of stratified patterns, the seed. Made once per render.
#[derive(Clone, Debug)]
pub struct Sampling {
    filter: FilterSampler,
    /// The filter samples are splatted with, and how far they reach (0: not splatted).
    splat: (Filter, u32),
    grid: (u32, u32),
    pattern: Pattern,
    seed: u64,
    width: u32,
    height: u32,
}

/// Camera samples made at once by a pixel's loop.
const CAMERA_BATCH: usize = 16;

impl Sampling {
    /// The sampling of a render with `settings`.
    pub fn new(settings: &Settings) -> Self {
        let reach = settings.splat_reach();
        // A splatted sample is uniform in its pixel; the filter weighs it.
        let sampled = if reach > 0 { Filter::Box } else { settings.filter };
        Self {
            filter: FilterSampler::new(sampled),
            splat: (settings.filter, reach),
            grid: grid_dims(settings.spp),
            pattern: settings.pattern,
            seed: settings.seed,
            width: settings.width,
            height: settings.height,
        }
    }

    /// The camera ray of sample `index` of pixel `(x, y)`.
    pub fn camera_ray(&self, camera: &Camera, x: u32, y: u32, index: u32) -> Ray {
        self.camera_sample(camera, x, y, index).0
    }

    /// The camera ray of sample `index` of pixel `(x, y)` and the sampler for
    /// the rest of the sample's random numbers.
    pub fn camera_sample(&self, camera: &Camera, x: u32, y: u32, index: u32) -> (Ray, Sampler) {
        self.camera_sample_in(camera, &self.pixel_stream(x, y), x, y, index)
    }

    /// The samples of pixel `(x, y)`.
    #[inline]
    fn pixel_stream(&self, x: u32, y: u32) -> PixelStream {
        PixelStream::new(self.pattern, self.seed, y as u64 * self.width as u64 + x as u64)
    }

    /// [`Sampling::camera_sample`] with the pixel's samples hashed once.
    #[inline]
    fn camera_sample_in(&self, camera: &Camera, stream: &PixelStream, x: u32, y: u32, index: u32) -> (Ray, Sampler) {
        self.camera_sample_at(camera, stream, x, y, index).0
    }

    /// [`Sampling::camera_sample_in`] and the sample's offset from the
    /// pixel's top-left corner.
    #[inline]
    fn camera_sample_at(
        &self,
        camera: &Camera,
        stream: &PixelStream,
        x: u32,
        y: u32,
        index: u32,
    ) -> ((Ray, Sampler), Vec2) {
        let off = self.filter.offset(stream.offset(index, self.grid));
        let f = Vec2::new(x as f32, y as f32) + off;
        let mut sampler = stream.sampler(index);
        let ray = if camera.has_lens() {
            let lens = sampler.next_2d();
            camera.ray_lens(f.x, f.y, self.width, self.height, lens)
        } else {
            camera.ray(f.x, f.y, self.width, self.height)
        };
        ((ray, sampler), off)
    }

    /// Appends the sums a sample of radiance `l` at offset `off` in its
    /// pixel adds: its RGB, or splatted, for each neighbour `(dx, dy)`
    /// row-major the filter's weight `w = f(off.x − ½ − dx)·f(off.y − ½ − dy)`
    /// times the RGB, then `w` (Mitsuba's `ImageBlock::put` without
    /// normalisation).
    #[inline]
    fn leaf(&self, l: [f64; 3], off: Vec2, out: &mut Vec<f64>) {
        let (filter, reach) = self.splat;
        if reach == 0 {
            out.extend_from_slice(&l);
            return;
        }
        let r = reach as i32;
        let mut wx = [0.0f64; 2 * crate::film::MAX_SPLAT as usize + 1];
        for (w, dx) in wx.iter_mut().zip(-r..=r) {
            *w = filter.eval(off.x - 0.5 - dx as f32) as f64;
        }
        for dy in -r..=r {
            let wy = filter.eval(off.y - 0.5 - dy as f32) as f64;
            for &x in &wx[..2 * reach as usize + 1] {
                let w = wy * x;
                out.extend_from_slice(&[w * l[0], w * l[1], w * l[2], w]);
            }
        }
    }
}

/// What a render pass reads: the scene, the settings and their sampling.
pub(crate) struct Job<'a> {
    pub scene: &'a Scene,
    pub settings: Settings,
    pub sampling: Sampling,
}

/// One thread's scratch and tallies while it renders pixels.
struct Scratch {
    /// The blocks of the pixel being rendered.
    stack: Stack,
    /// Camera samples made ahead, with their offsets in the pixel.
    buf: Vec<((Ray, Sampler), Vec2)>,
    rays: RayCounts,
    nonfinite: u64,
}

impl Scratch {
    fn new(c: usize) -> Self {
        Self { stack: Stack::new(c), buf: Vec::with_capacity(CAMERA_BATCH), rays: RayCounts::default(), nonfinite: 0 }
    }
}

impl Job<'_> {
    /// Adds samples `from..to` of pixel `(x, y)` to its blocks, which
    /// `scratch.stack` holds on entry (those of `film.samples.start..from`)
    /// and on return; returns the pixel's finite-sample count, from `n`.
    ///
    /// The camera samples are made a batch at a time before their paths are
    /// traced: each is a long chain of dependent hashing, filter inversion
    /// and normalisation, and made together the CPU overlaps them (made one
    /// before each path, each waited for the previous path's end). The loop
    /// is written out, not a closure handed to a helper: a closure that big
    /// is not inlined, and its calls cost about 25 instructions a sample.
    #[inline(always)]
    fn pixel(&self, x: u32, y: u32, samples: std::ops::Range<u32>, mut n: u32, scratch: &mut Scratch) -> u32 {
        let Scratch { stack, buf, rays, nonfinite } = scratch;
        let (scene, sampling) = (self.scene, &self.sampling);
        let stream = sampling.pixel_stream(x, y);
        let mut start = samples.start;
        while start < samples.end {
            let end = samples.end.min(start + CAMERA_BATCH as u32);
            buf.clear();
            buf.extend((start..end).map(|i| sampling.camera_sample_at(&scene.camera, &stream, x, y, i)));
            for (i, ((ray, sampler), off)) in (start..end).zip(buf.iter_mut()) {
                let l = radiance(scene, &self.settings, ray, sampler, rays);
                let block = Block { start: i as u64, len: 1 };
                if l.is_finite() {
                    n += 1;
                    stack.push_with(block, |s| sampling.leaf([l.x as f64, l.y as f64, l.z as f64], *off, s));
                } else {
                    // Left out: no radiance and no weight.
                    *nonfinite += 1;
                    stack.push_zeros(block);
                }
            }
            start = end;
        }
        n
    }
}

/// Adds samples `film.samples.end .. to` to every pixel of the film's crop,
/// on the current thread pool, a band of [`BAND`] rows at a time. Each band
/// writes its pixels' new block sums straight into the film's sums (in
/// place when the pass leaves the number of blocks as it was, the usual
/// case, else into a new array): a splatting film is large, and a copy per
/// pass of it, or fresh memory, would cost more than its samples.
/// `pixels_done` counts the pixels finished in the pass, band by band, for
/// progress.
pub(crate) fn render_pass(job: &Job, film: &mut Film, to: u32, pixels_done: &AtomicU64) -> (RayCounts, u64) {
    let crop = film.crop;
    let from = film.samples.end;
    let new_blocks = crate::film::blocks_of(film.samples.start..to);
    let c = film.channels();
    let (old_nb, new_nb) = (film.blocks.len(), new_blocks.len());
    let w = crop.width() as usize;
    let band_pixels = BAND as usize * w;
    let old = std::mem::take(&mut film.sums);
    let (mut sums, old) = if old_nb == new_nb { (old, None) } else { (vec![0.0; crop.area() * new_nb * c], Some(old)) };
    // Each band's old sums: its part of the old array, or (`None`) in place.
    let bands = crop.height().div_ceil(BAND) as usize;
    let old_bands: Vec<Option<&[f64]>> = match &old {
        None => vec![None; bands],
        Some(_) if old_nb == 0 => vec![Some(&[][..]); bands],
        Some(o) => o.chunks(band_pixels * old_nb * c).map(Some).collect(),
    };
    let old_blocks = &film.blocks;
    let out: Vec<(RayCounts, u64)> = sums
        .par_chunks_mut(band_pixels * new_nb * c)
        .zip(film.counts.par_chunks_mut(band_pixels))
        .zip(old_bands.into_par_iter())
        .enumerate()
        .map(|(b, ((band, counts), old))| {
            let y0 = crop.y0 + b as u32 * BAND;
            let mut scratch = Scratch::new(c);
            for (i, n) in counts.iter_mut().enumerate() {
                let (x, y) = (crop.x0 + (i % w) as u32, y0 + (i / w) as u32);
                let slot = i * new_nb * c..(i + 1) * new_nb * c;
                scratch.stack.clear();
                scratch.stack.blocks.extend_from_slice(old_blocks);
                match old {
                    None => scratch.stack.sums.extend_from_slice(&band[slot.clone()]),
                    Some(o) => scratch.stack.sums.extend_from_slice(&o[i * old_nb * c..(i + 1) * old_nb * c]),
                }
                *n = job.pixel(x, y, from..to, *n, &mut scratch);
                debug_assert_eq!(scratch.stack.blocks, new_blocks);
                band[slot].copy_from_slice(&scratch.stack.sums);
            }
            pixels_done.fetch_add(counts.len() as u64, Ordering::Relaxed);
            (scratch.rays, scratch.nonfinite)
        })
        .collect();
    let mut rays = RayCounts::default();
    let mut nonfinite = 0;
    for (r, nf) in out {
        rays.add(&r);
        nonfinite += nf;
    }
    film.sums = sums;
    film.blocks = new_blocks;
    film.samples.end = to;
    film.nonfinite += nonfinite;
    (rays, nonfinite)
}

/// Pixel `(x, y)` as a render with `settings` gives it, bit for bit (the
/// same per-pixel code on the calling thread), with its count of finite
/// samples.
pub fn render_pixel(scene: &Scene, settings: &Settings, x: u32, y: u32) -> Result<(Color, u32), RenderError> {
    settings.check()?;
    let job = Job { scene, settings: settings.clone(), sampling: Sampling::new(settings) };
    let samples = settings.samples();
    let reach = settings.splat_reach();
    if reach == 0 {
        let mut scratch = Scratch::new(3);
        let n = job.pixel(x, y, samples, 0, &mut scratch);
        return Ok((mean_of(&scratch.stack.sums, n), n));
    }
    // Splatted: the pixels around it, in the crop, resolved as the film resolves them.
    let crop = settings.crop();
    let near = Crop {
        x0: x.saturating_sub(reach).max(crop.x0),
        y0: y.saturating_sub(reach).max(crop.y0),
        x1: (x + reach + 1).min(crop.x1),
        y1: (y + reach + 1).min(crop.y1),
    };
    let mut film = Film::new(settings.width, settings.height, near, samples.start).splatted(reach);
    render_pass(&job, &mut film, samples.end, &AtomicU64::new(0));
    let i = ((y - near.y0) * near.width() + x - near.x0) as usize;
    Ok((film.value(i), film.counts[i]))
}
