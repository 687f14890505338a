//! The timed region of RAYS.md section 9: pre-generated rays traced over 16×16
//! tiles handed out dynamically to T threads, results stored per pixel.
//!
//! Tiles go out in row-major tile order from one atomic counter (OpenMP's
//! `schedule(dynamic, 1)`); inside a tile, pixels go in row-major order. The
//! calling thread traces too, beside T − 1 scoped workers. Results go into
//! arrays of relaxed atomics: each pixel is written by exactly one thread, and a
//! relaxed store compiles to a plain store, so the safe code costs nothing over
//! the C++ harness's unsynchronised writes. Unlike the harness, tracing threads
//! do not set FTZ/DAZ (that needs `unsafe`, which the workspace keeps to SIMD code); the
//! contract says it changes no result.

use super::rays::{NO_HIT, RayRecord};
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

/// Tile edge in pixels.
pub const TILE: usize = 16;

/// Wall-clock and CPU seconds of one pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassTime {
    /// Wall-clock seconds.
    pub wall: f64,
    /// Seconds the tracing threads ran on a CPU, summed; `None` where the
    /// system does not say (Linux's `/proc/thread-self/schedstat`).
    pub cpu: Option<f64>,
}

impl PassTime {
    /// The share of its threads' wall time that the pass got a CPU for: well
    /// under 1 means other processes took the CPUs and the time is not the
    /// tracer's.
    pub fn cpu_share(&self, threads: usize) -> Option<f64> {
        self.cpu.map(|c| c / (self.wall * threads as f64))
    }
}

/// Nanoseconds the calling thread has run on a CPU. The kernel brings that
/// count up to date only at a tick or a reschedule, and `sched_yield` is one:
/// yielding first makes it exact to the microsecond rather than to the tick.
fn thread_cpu_ns() -> Option<u64> {
    std::thread::yield_now();
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Runs `pixel(i)` for every pixel `i = y * width + x`, tile by tile on
/// `threads` threads. `width` and `height` must be multiples of [`TILE`].
pub fn run_tiles(threads: usize, width: usize, height: usize, pixel: impl Fn(usize) + Sync) -> PassTime {
    debug_assert!(width.is_multiple_of(TILE) && height.is_multiple_of(TILE));
    let tiles_x = width / TILE;
    let tiles = tiles_x * (height / TILE);
    let next = AtomicUsize::new(0);
    let work = || {
        let cpu0 = thread_cpu_ns();
        loop {
            let tile = next.fetch_add(1, Relaxed);
            if tile >= tiles {
                break;
            }
            let (x0, y0) = ((tile % tiles_x) * TILE, (tile / tiles_x) * TILE);
            for y in y0..y0 + TILE {
                for i in y * width + x0..y * width + x0 + TILE {
                    pixel(i);
                }
            }
        }
        Some(thread_cpu_ns()?.saturating_sub(cpu0?))
    };
    let start = Instant::now();
    let cpu_ns = std::thread::scope(|s| {
        let workers: Vec<_> = (1..threads.max(1)).map(|_| s.spawn(work)).collect();
        let mine = work();
        workers.into_iter().map(|w| w.join().expect("a tracing thread panicked")).fold(mine, |a, b| Some(a? + b?))
    });
    PassTime { wall: start.elapsed().as_secs_f64(), cpu: cpu_ns.map(|ns| ns as f64 * 1e-9) }
}

/// One cache line of per-pixel results: the 16 pixels of one row of a tile
/// (row-major arrays of a width that is a multiple of [`TILE`]), so threads
/// tracing neighbouring tiles never write to the same line.
#[repr(C, align(64))]
struct Line([AtomicU32; TILE]);

const _: () = assert!(std::mem::size_of::<Line>() == 64);

/// `len` per-pixel `u32`s in row-major order, cache-line aligned.
struct PixelArray {
    lines: Vec<Line>,
    len: usize,
}

impl PixelArray {
    fn new(len: usize, value: u32) -> Self {
        let lines = (0..len.div_ceil(TILE)).map(|_| Line(std::array::from_fn(|_| AtomicU32::new(value)))).collect();
        Self { lines, len }
    }

    #[inline(always)]
    fn store(&self, i: usize, v: u32) {
        self.lines[i / TILE].0[i % TILE].store(v, Relaxed);
    }

    fn values(&self) -> impl Iterator<Item = u32> + '_ {
        self.lines.iter().flat_map(|l| l.0.iter().map(|v| v.load(Relaxed))).take(self.len)
    }
}

/// Per-pixel closest-hit results: `t` (+inf for a miss or no ray) and primID
/// ([`NO_HIT`] for a miss or no ray).
pub struct Hits {
    t: PixelArray,
    prim: PixelArray,
}

impl Hits {
    /// `n` pixels, all misses.
    pub fn new(n: usize) -> Self {
        Self { t: PixelArray::new(n, f32::INFINITY.to_bits()), prim: PixelArray::new(n, NO_HIT) }
    }

    #[inline(always)]
    fn store(&self, i: usize, hit: Option<(f32, u32)>) {
        let (t, p) = hit.unwrap_or((f32::INFINITY, NO_HIT));
        self.t.store(i, t.to_bits());
        self.prim.store(i, p);
    }

    /// The distances, per pixel.
    pub fn t(&self) -> Vec<f32> {
        self.t.values().map(f32::from_bits).collect()
    }

    /// The primIDs, per pixel.
    pub fn prim(&self) -> Vec<u32> {
        self.prim.values().collect()
    }
}

/// Per-pixel occlusion flags (false where there is no ray).
pub struct Occlusion(Vec<AtomicBool>);

impl Occlusion {
    /// `n` pixels, none occluded.
    pub fn new(n: usize) -> Self {
        Self((0..n).map(|_| AtomicBool::new(false)).collect())
    }

    /// The flags, per pixel.
    pub fn flags(&self) -> Vec<bool> {
        self.0.iter().map(|f| f.load(Relaxed)).collect()
    }
}

/// One timed pass of closest-hit queries: `hit(ray, tfar)` gives `(t, primID)`.
/// Pixels with `active[i] == false` are skipped (`None`: all pixels).
pub fn trace_closest(
    threads: usize,
    width: usize,
    rays: &[RayRecord],
    active: Option<&[bool]>,
    out: &Hits,
    hit: impl Fn(&RayRecord) -> Option<(f32, u32)> + Sync,
) -> PassTime {
    let height = rays.len() / width;
    run_tiles(threads, width, height, |i| {
        if active.is_some_and(|a| !a[i]) {
            return;
        }
        out.store(i, hit(&rays[i]));
    })
}

/// One timed pass of occlusion queries over the pixels with `active[i]`.
pub fn trace_occluded(
    threads: usize,
    width: usize,
    rays: &[RayRecord],
    active: &[bool],
    out: &Occlusion,
    occluded: impl Fn(&RayRecord) -> bool + Sync,
) -> PassTime {
    let height = rays.len() / width;
    run_tiles(threads, width, height, |i| {
        if active[i] {
            out.0[i].store(occluded(&rays[i]), Relaxed);
        }
    })
}

/// Each timed pass's time: `pass()` runs once untimed, then `reps` times.
pub fn measure(reps: usize, mut pass: impl FnMut() -> PassTime) -> Vec<PassTime> {
    pass();
    (0..reps).map(|_| pass()).collect()
}

/// Best and median throughput in Mrays/s of `rays` rays over the passes'
/// wall-clock seconds `secs` (the median of an even count is the mean of the
/// middle two, as in the harness).
pub fn mrays(rays: u64, secs: &[f64]) -> (f64, f64) {
    let mut s = secs.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n % 2 == 1 { s[n / 2] } else { 0.5 * (s[n / 2 - 1] + s[n / 2]) };
    let rate = |secs: f64| rays as f64 / secs / 1e6;
    (rate(s[0]), rate(median))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn every_pixel_once_tiles_in_order_pixels_row_major_in_a_tile() {
        for threads in [1, 2, 3] {
            let seen = Mutex::new(Vec::new());
            run_tiles(threads, 48, 32, |i| seen.lock().unwrap().push(i));
            let seen = seen.into_inner().unwrap();
            let mut sorted = seen.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..48 * 32).collect::<Vec<_>>(), "{threads} threads");
            if threads == 1 {
                // tile 1 is x 16..32 of rows 0..16
                assert_eq!(&seen[256..259], &[16, 17, 18]);
                assert_eq!(seen[256 + 16], 48 + 16);
                assert_eq!(seen[3 * 256], 16 * 48);
            }
        }
    }

    #[test]
    fn cpu_time_is_counted_on_every_thread() {
        let t = run_tiles(2, 64, 64, |i| {
            let start = Instant::now();
            while start.elapsed().as_micros() < 50 {
                std::hint::black_box(i);
            }
        });
        if let Some(share) = t.cpu_share(2) {
            assert!(share > 0.0 && share < 1.05, "{t:?}");
        }
    }

    #[test]
    fn inactive_pixels_keep_no_ray_values() {
        let rays: Vec<RayRecord> = (0..32 * 16).map(|i| [i as f32; 8]).collect();
        let active: Vec<bool> = (0..rays.len()).map(|i| i % 3 == 0).collect();
        let hits = Hits::new(rays.len());
        trace_closest(2, 32, &rays, Some(&active), &hits, |r| (r[0] > 10.0).then_some((r[0], r[0] as u32)));
        let (t, p) = (hits.t(), hits.prim());
        for i in 0..rays.len() {
            if active[i] && i > 10 {
                assert_eq!((t[i], p[i]), (i as f32, i as u32));
            } else {
                assert_eq!((t[i], p[i]), (f32::INFINITY, NO_HIT));
            }
        }
        let occ = Occlusion::new(rays.len());
        trace_occluded(2, 32, &rays, &active, &occ, |_| true);
        assert_eq!(occ.flags(), active);
    }

    #[test]
    fn warm_up_is_not_timed_and_the_median_is_the_harness_median() {
        let mut calls = 0;
        let secs = measure(3, || {
            calls += 1;
            PassTime { wall: calls as f64, cpu: None }
        });
        assert_eq!(secs.iter().map(|p| p.wall).collect::<Vec<_>>(), [2.0, 3.0, 4.0]);
        assert_eq!(mrays(6_000_000, &[3.0, 1.0, 2.0]), (6.0, 3.0));
        assert_eq!(mrays(6_000_000, &[4.0, 1.0, 2.0, 3.0]), (6.0, 6.0 / 2.5));
    }
}
