//! A render session: one render of a built scene with its settings, run in
//! passes into a [`Film`] on a long-lived thread pool, which every front end
//! drives the same way (the command line, a Python binding, a preview
//! server, a farm worker).
//!
//! ```text
//! let threads = Threads::new(0)?;                       // once per program
//! let mut session = Session::new(&scene, settings, &threads)?
//!     .passes(Passes::Timed(Duration::from_secs(1)))
//!     .time_limit(Some(Duration::from_secs(600)))
//!     .save_every(Some(Duration::from_secs(60)));
//! let handle = session.handle();                        // cancel or watch from any thread
//! let outcome = session.run(&mut observer)?;            // Complete, Cancelled, Stopped or TimeLimit
//! let image = session.film().image();
//! ```
//!
//! Passes decide only where a render can stop and how often its observer
//! hears of it: the film's sums do not depend on them. A session stopped
//! early holds the passes finished; [`Session::resume`] continues such a
//! film (from a checkpoint) to the same bits an uninterrupted render gives.

use crate::film::Film;
use crate::render::{Job, RenderError, RenderStats, Sampling, Threads, render_pass};
use crate::scene::Scene;
use crate::settings::Settings;
use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// How a session splits its samples into passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Passes {
    /// Every remaining sample in one pass.
    Whole,
    /// Passes of this many samples (at least 1) whose boundaries are multiples
    /// of it (the first and last pass may be shorter).
    Fixed(u32),
    /// Passes of a power of two of samples, aligned to it, starting at one
    /// sample; after each pass the next is the largest power of two that the
    /// measured time per sample fits in this long (at most 16× the last), so
    /// a pass takes about this long or less, except that a pass of one sample
    /// may take longer, and a short render needs few passes.
    Timed(Duration),
}

/// How [`Session::run`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Finish {
    /// Every sample of the session's range is in the film.
    Complete,
    /// [`SessionHandle::cancel`] was called; the film holds the passes finished.
    Cancelled,
    /// The observer asked to stop ([`Flow::Stop`]).
    Stopped,
    /// The time limit was reached after a pass.
    TimeLimit,
}

/// What [`Session::run`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// How it ended.
    pub finish: Finish,
    /// What this run did (not earlier runs of a resumed film).
    pub stats: RenderStats,
}

/// Whether a session goes on after its observer was told of a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Flow {
    /// Go on.
    #[default]
    Continue,
    /// Stop after this pass ([`Finish::Stopped`]).
    Stop,
}

/// What an observer hears after a pass.
#[derive(Clone, Copy, Debug)]
pub struct PassReport<'a> {
    /// The film so far.
    pub film: &'a Film,
    /// What this run has done so far.
    pub stats: &'a RenderStats,
    /// Samples per pixel in the film, of the session's range.
    pub done: u32,
    /// Samples per pixel in the session's range.
    pub total: u32,
}

/// Hears of a session's passes. Called on the thread that runs the session,
/// between passes (never while one renders).
pub trait Observer {
    /// After every pass.
    fn pass(&mut self, _report: &PassReport) -> Flow {
        Flow::Continue
    }

    /// When [`Session::save_every`] has passed since the last save (or the
    /// start), after a pass that leaves samples to do: the time to write the
    /// film so far somewhere safe.
    fn save(&mut self, _film: &Film) -> Flow {
        Flow::Continue
    }
}

/// The observer that hears nothing.
impl Observer for () {}

/// Shared between a session and its handles.
#[derive(Debug, Default)]
struct Shared {
    cancel: AtomicBool,
    /// Samples per pixel of the session's range in the film.
    done: AtomicU32,
    /// Samples per pixel of the pass in progress.
    pass_samples: AtomicU32,
    /// Pixels the pass in progress has finished.
    pass_pixels: AtomicU64,
}

/// Cancels or watches a session from any thread.
#[derive(Clone, Debug)]
pub struct SessionHandle {
    shared: Arc<Shared>,
    area: u64,
    total: u32,
}

/// How far a session is, in pixel samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Pixel samples done (finished passes, and the finished tiles of the
    /// pass in progress).
    pub done: u64,
    /// Pixel samples in the session's range.
    pub total: u64,
}

impl SessionHandle {
    /// Asks the session to stop before its next pass ([`Finish::Cancelled`]).
    pub fn cancel(&self) {
        self.shared.cancel.store(true, Ordering::SeqCst);
    }

    /// Whether [`SessionHandle::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.shared.cancel.load(Ordering::SeqCst)
    }

    /// How far the session is.
    pub fn progress(&self) -> Progress {
        let s = &self.shared;
        let done = u64::from(s.done.load(Ordering::Relaxed)) * self.area
            + s.pass_pixels.load(Ordering::Relaxed) * u64::from(s.pass_samples.load(Ordering::Relaxed));
        let total = u64::from(self.total) * self.area;
        Progress { done: done.min(total), total }
    }
}

/// One render of a scene with its settings, in passes into a film.
pub struct Session<'s> {
    job: Job<'s>,
    film: Film,
    threads: Threads,
    passes: Passes,
    time_limit: Option<Duration>,
    save_every: Option<Duration>,
    shared: Arc<Shared>,
}

impl<'s> Session<'s> {
    /// A session for `settings`' samples and crop, starting with an empty film.
    pub fn new(scene: &'s Scene, settings: Settings, threads: &Threads) -> Result<Self, RenderError> {
        settings.check()?;
        let target = settings.samples();
        let film =
            Film::new(settings.width, settings.height, settings.crop(), target.start).splatted(settings.splat_reach());
        Self::with_film(scene, settings, film, threads)
    }

    /// A session that continues `film` (read from a checkpoint) to the end of
    /// `settings`' sample range. The film must be of the settings' image
    /// size and crop, and hold a start of their sample range.
    pub fn resume(scene: &'s Scene, settings: Settings, film: Film, threads: &Threads) -> Result<Self, RenderError> {
        settings.check()?;
        Self::with_film(scene, settings, film, threads)
    }

    fn with_film(scene: &'s Scene, settings: Settings, film: Film, threads: &Threads) -> Result<Self, RenderError> {
        let target = settings.samples();
        let why = if !film.is_consistent() {
            Some("it breaks its invariants".to_string())
        } else if (film.width, film.height) != (settings.width, settings.height) {
            Some(format!("it is {}x{}, the render {}x{}", film.width, film.height, settings.width, settings.height))
        } else if film.crop != settings.crop() {
            Some("it holds another crop".to_string())
        } else if film.splat != settings.splat_reach() {
            Some(format!("its samples reach {} pixels each way, the render's {}", film.splat, settings.splat_reach()))
        } else if film.samples.start != target.start || film.samples.end > target.end {
            Some(format!(
                "it holds samples {}..{}, not a start of {}..{}",
                film.samples.start, film.samples.end, target.start, target.end
            ))
        } else {
            None
        };
        if let Some(why) = why {
            return Err(RenderError::Film(why));
        }
        let shared = Shared::default();
        shared.done.store(film.samples.end - target.start, Ordering::Relaxed);
        let sampling = Sampling::new(&settings);
        Ok(Self {
            job: Job { scene, settings, sampling },
            film,
            threads: threads.clone(),
            passes: Passes::Timed(Duration::from_secs(1)),
            time_limit: None,
            save_every: None,
            shared: Arc::new(shared),
        })
    }

    /// How the samples are split into passes (default: timed, about a second each).
    pub fn passes(mut self, passes: Passes) -> Self {
        self.passes = passes;
        self
    }

    /// Stop after the first pass that ends this long after [`Session::run`] began.
    pub fn time_limit(mut self, limit: Option<Duration>) -> Self {
        self.time_limit = limit;
        self
    }

    /// Call [`Observer::save`] after the first pass that ends this long or
    /// more after the last save (zero: after every pass but the last).
    pub fn save_every(mut self, every: Option<Duration>) -> Self {
        self.save_every = every;
        self
    }

    /// A handle that cancels or watches the session from any thread.
    pub fn handle(&self) -> SessionHandle {
        SessionHandle {
            shared: self.shared.clone(),
            area: self.film.crop.area() as u64,
            total: self.target().len() as u32,
        }
    }

    /// The scene.
    pub fn scene(&self) -> &'s Scene {
        self.job.scene
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.job.settings
    }

    /// The sample range the session renders.
    pub fn target(&self) -> Range<u32> {
        self.job.settings.samples()
    }

    /// The threads it renders on.
    pub fn threads(&self) -> &Threads {
        &self.threads
    }

    /// The film so far.
    pub fn film(&self) -> &Film {
        &self.film
    }

    /// Whether every sample of the range is in the film.
    pub fn is_complete(&self) -> bool {
        self.film.samples.end >= self.target().end
    }

    /// The film, ending the session.
    pub fn into_film(self) -> Film {
        self.film
    }

    /// Renders passes until the film is complete, the session is cancelled,
    /// the observer stops it or the time limit is reached. Cancellation is
    /// checked before each pass, the rest after each.
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<Outcome, RenderError> {
        let start = Instant::now();
        let mut last_save = start;
        let mut stats = RenderStats { threads: self.threads.count(), ..Default::default() };
        let Range { start: first, end } = self.target();
        let mut pass_spp = match self.passes {
            Passes::Whole => u32::MAX,
            Passes::Fixed(n) => n.max(1),
            Passes::Timed(_) => 1,
        };
        let shared = self.shared.clone();
        let finish = |f: Finish, stats: &mut RenderStats| {
            stats.time = start.elapsed();
            Ok(Outcome { finish: f, stats: *stats })
        };
        while self.film.samples.end < end {
            if shared.cancel.load(Ordering::SeqCst) {
                return finish(Finish::Cancelled, &mut stats);
            }
            let from = self.film.samples.end;
            let to = match self.passes {
                Passes::Whole => end,
                _ => ((from / pass_spp + 1).saturating_mul(pass_spp)).min(end),
            };
            shared.pass_pixels.store(0, Ordering::Relaxed);
            shared.pass_samples.store(to - from, Ordering::Relaxed);
            let pass_start = Instant::now();
            let (job, film) = (&self.job, &mut self.film);
            let (rays, nonfinite) = self.threads.install(|| render_pass(job, film, to, &shared.pass_pixels));
            shared.pass_samples.store(0, Ordering::Relaxed);
            shared.done.store(to - first, Ordering::Relaxed);
            if let Passes::Timed(t) = self.passes {
                let per_sample = pass_start.elapsed().as_secs_f64() / f64::from((to - from).max(1));
                let fit = (t.as_secs_f64() / per_sample.max(1e-9)).min(f64::from(1u32 << 20)) as u32;
                let fit = if fit == 0 { 1 } else { 1 << fit.ilog2() };
                pass_spp = fit.clamp(1, pass_spp.saturating_mul(16));
            }
            stats.rays.add(&rays);
            stats.nonfinite += nonfinite;
            stats.time = start.elapsed();
            let report = PassReport { film: &self.film, stats: &stats, done: to - first, total: end - first };
            if observer.pass(&report) == Flow::Stop {
                return finish(Finish::Stopped, &mut stats);
            }
            if self.time_limit.is_some_and(|t| start.elapsed() >= t) && to < end {
                return finish(Finish::TimeLimit, &mut stats);
            }
            if to < end && self.save_every.is_some_and(|t| last_save.elapsed() >= t) {
                let flow = observer.save(&self.film);
                last_save = Instant::now();
                if flow == Flow::Stop {
                    return finish(Finish::Stopped, &mut stats);
                }
            }
        }
        finish(Finish::Complete, &mut stats)
    }
}
