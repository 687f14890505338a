//! The render behind the page: a [`Session`] on a background thread over a
//! scene the server keeps alive (`Arc<Loaded>`), paused by cancelling it and
//! resumed from its film (the same bits as an uninterrupted render, as
//! `prism render --resume` gives), restarted with other settings, and
//! swapped for a reloaded scene.
//!
//! The render thread only clones the film after a pass while someone watches
//! (a memcpy); the server thread makes the PNG from that copy.

use prism::{Film, Finish, Flow, Observer, PassReport, Passes, Session, SessionHandle, Settings, Threads};
use prism_scene::Loaded;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a pass aims to take: at least two frames a second.
pub const PASS_TIME: Duration = Duration::from_millis(400);

/// A viewer that asked for nothing for this long no longer counts as
/// watching: the render stops copying its film.
const WATCH_TIMEOUT: Duration = Duration::from_secs(3);

/// Where the render stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunState {
    /// Passes are running.
    Rendering,
    /// Paused: the film holds the passes finished.
    Paused,
    /// Every sample is in the film.
    Complete,
    /// The render failed (the message is in [`View::error`]).
    Failed,
}

impl RunState {
    /// The name the page reads.
    pub fn name(self) -> &'static str {
        match self {
            RunState::Rendering => "rendering",
            RunState::Paused => "paused",
            RunState::Complete => "complete",
            RunState::Failed => "failed",
        }
    }
}

/// The film after a pass, copied for the server thread.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Counts up with every copy, across restarts.
    pub id: u64,
    /// The film.
    pub film: Film,
    /// Rays traced in this render (all runs since its start).
    pub rays: u64,
    /// Seconds spent rendering (all runs since its start).
    pub elapsed: f64,
    /// What copying the film cost the render thread, in seconds.
    pub copy: f64,
}

/// What the server and the render thread share.
pub struct View {
    /// The scene rendered (the last that loaded).
    pub loaded: Arc<Loaded>,
    /// The settings of the render (the scene's, with the page's restart choices).
    pub settings: Settings,
    /// The latest frame.
    pub frame: Option<Arc<Frame>>,
    /// Where the render stands.
    pub state: RunState,
    /// The last render or scene error, shown by the page until the next good load.
    pub error: Option<String>,
    /// Counts scene loads, so the page can tell a reload.
    pub generation: u64,
    /// When a viewer last asked for something.
    pub watched: Option<Instant>,
    /// How the last edit of the scene file was taken: `"params"` (set on the
    /// built scene, its meshes kept) or `"load"` (loaded afresh).
    pub last_reload: Option<&'static str>,
    handle: Option<SessionHandle>,
    /// A pause asked for before the render thread made its session (and
    /// its handle): the thread cancels the session as soon as it has one.
    cancel_pending: bool,
    /// Time and rays of the earlier runs of this render (before a pause).
    earlier: (f64, u64),
}

impl View {
    /// How far the running pass is, in samples per pixel done and total.
    pub fn progress(&self) -> (f64, u32) {
        let total = self.settings.spp;
        match (&self.handle, &self.frame) {
            (Some(h), _) => {
                let p = h.progress();
                (if p.total == 0 { 0.0 } else { p.done as f64 / p.total as f64 * f64::from(total) }, total)
            }
            (None, Some(f)) => (f64::from(f.film.samples.end), total),
            (None, None) => (0.0, total),
        }
    }
}

/// The render behind the page.
pub struct Live {
    view: Arc<(Mutex<View>, Condvar)>,
    threads: Threads,
    worker: Mutex<Option<JoinHandle<()>>>,
}

impl Live {
    /// Starts rendering `loaded` with its settings.
    pub fn start(loaded: Loaded, threads: Threads) -> Arc<Self> {
        let settings = loaded.settings.clone();
        let view = View {
            loaded: Arc::new(loaded),
            settings,
            frame: None,
            state: RunState::Paused,
            error: None,
            generation: 1,
            watched: None,
            last_reload: None,
            handle: None,
            cancel_pending: false,
            earlier: (0.0, 0),
        };
        let live = Arc::new(Self { view: Arc::new((view.into(), Condvar::new())), threads, worker: Mutex::new(None) });
        live.run(None);
        live
    }

    /// The shared state, locked.
    pub fn view(&self) -> MutexGuard<'_, View> {
        self.view.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Marks a viewer as watching (the render copies its film after passes).
    pub fn watch(&self) {
        self.view().watched = Some(Instant::now());
    }

    /// Stops the render after its pass in progress and waits for it; the
    /// film stays for [`Live::resume`].
    pub fn pause(&self) {
        {
            // Under the lock the render thread takes to publish its handle,
            // so a pause right after a start is not lost.
            let mut v = self.view();
            match v.handle.clone() {
                Some(h) => h.cancel(),
                None => v.cancel_pending = true,
            }
        }
        let worker = self.worker.lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(w) = worker {
            let _ = w.join();
        }
        self.view().cancel_pending = false;
    }

    /// Continues a paused render from its film.
    pub fn resume(&self) {
        self.pause();
        let film = {
            let v = self.view();
            if v.state != RunState::Paused {
                return;
            }
            v.frame.as_ref().map(|f| f.film.clone())
        };
        self.run(film);
    }

    /// Starts the render again from an empty film with `settings`.
    pub fn restart(&self, settings: Settings) -> Result<(), String> {
        settings.check().map_err(|e| e.to_string())?;
        self.pause();
        {
            let mut v = self.view();
            v.settings = settings;
            v.frame = None;
            v.earlier = (0.0, 0);
        }
        self.run(None);
        Ok(())
    }

    /// Renders a newly loaded scene with `settings` (the page's choices
    /// applied to the new file's), from an empty film.
    pub fn replace(&self, loaded: Loaded, settings: Settings) {
        self.pause();
        {
            let mut v = self.view();
            v.loaded = Arc::new(loaded);
            v.settings = settings;
            v.earlier = (0.0, 0);
            v.error = None;
            v.generation += 1;
            v.last_reload = Some("load");
            // Set with the rest, so no status shows the new scene's error
            // cleared beside the old render's end.
            v.state = RunState::Rendering;
            // The last image stays on the page until the new one's first pass.
        }
        self.run(None);
    }

    /// Sets `changed` on the scene's parameters and applies them (the
    /// meshes and their BVHs kept), then renders afresh. `false` where they
    /// cannot be (a value the build refuses, the scene in use elsewhere):
    /// the caller loads the file instead, which reports the error as the CLI does.
    pub fn edit(&self, changed: &[prism_scene::Param]) -> bool {
        self.pause();
        let edited = {
            let mut v = self.view();
            let v = &mut *v;
            match Arc::get_mut(&mut v.loaded) {
                None => false,
                Some(l) => {
                    // On a copy: a refused value leaves nothing set.
                    let mut params = l.params.clone();
                    let set = changed.iter().try_for_each(|p| params.set(&p.name, p.value));
                    let ok = set.is_ok() && params.apply(&mut l.scene).is_ok();
                    if ok {
                        l.params = params;
                        v.earlier = (0.0, 0);
                        v.error = None;
                        v.generation += 1;
                        v.last_reload = Some("params");
                        v.state = RunState::Rendering;
                    }
                    ok
                }
            }
        };
        if edited {
            self.run(None);
        }
        edited
    }

    /// Records a scene error for the page; the render goes on with the last good scene.
    pub fn scene_error(&self, message: String) {
        let mut v = self.view();
        v.error = Some(message);
        v.generation += 1;
    }

    /// Waits until the state is not [`RunState::Rendering`] or `timeout` passed.
    pub fn wait_idle(&self, timeout: Duration) -> RunState {
        let (lock, cv) = &*self.view;
        let v = lock.lock().unwrap_or_else(|e| e.into_inner());
        let (v, _) =
            cv.wait_timeout_while(v, timeout, |v| v.state == RunState::Rendering).unwrap_or_else(|e| e.into_inner());
        v.state
    }

    /// Waits until a frame newer than `id` exists or `timeout` passed.
    pub fn wait_frame(&self, id: u64, timeout: Duration) -> Option<Arc<Frame>> {
        let (lock, cv) = &*self.view;
        let v = lock.lock().unwrap_or_else(|e| e.into_inner());
        let (v, _) = cv
            .wait_timeout_while(v, timeout, |v| {
                v.frame.as_ref().is_none_or(|f| f.id <= id) && v.state == RunState::Rendering
            })
            .unwrap_or_else(|e| e.into_inner());
        v.frame.clone()
    }

    fn run(&self, film: Option<Film>) {
        let view = self.view.clone();
        let threads = self.threads.clone();
        let (loaded, settings) = {
            let mut v = self.view();
            v.state = RunState::Rendering;
            v.cancel_pending = false;
            (v.loaded.clone(), v.settings.clone())
        };
        let worker = std::thread::spawn(move || render(&view, &loaded, settings, film, &threads));
        *self.worker.lock().unwrap_or_else(|e| e.into_inner()) = Some(worker);
    }
}

/// Copies the film after a pass while someone watches.
struct Copier<'a> {
    view: &'a (Mutex<View>, Condvar),
    earlier: (f64, u64),
    /// Whether this run published a frame: its first pass always is, so a
    /// page opened at the start sees an image at once.
    published: bool,
}

impl Copier<'_> {
    fn publish(&self, film: &Film, time: f64, rays: u64) {
        let (lock, cv) = self.view;
        let start = Instant::now();
        let film = film.clone();
        let copy = start.elapsed().as_secs_f64();
        let mut v = lock.lock().unwrap_or_else(|e| e.into_inner());
        let id = v.frame.as_ref().map_or(0, |f| f.id) + 1;
        let frame = Frame { id, film, rays: self.earlier.1 + rays, elapsed: self.earlier.0 + time, copy };
        v.frame = Some(Arc::new(frame));
        cv.notify_all();
    }
}

impl Observer for Copier<'_> {
    fn pass(&mut self, r: &PassReport) -> Flow {
        let watched = self.view.0.lock().unwrap_or_else(|e| e.into_inner()).watched;
        if !self.published || watched.is_some_and(|t| t.elapsed() < WATCH_TIMEOUT) {
            self.published = true;
            self.publish(r.film, r.stats.time.as_secs_f64(), r.stats.rays.total());
        }
        Flow::Continue
    }
}

/// The render thread: one run of a session, its end recorded in the view.
fn render(
    view: &Arc<(Mutex<View>, Condvar)>,
    loaded: &Loaded,
    settings: Settings,
    film: Option<Film>,
    threads: &Threads,
) {
    let session = match film {
        Some(f) => Session::resume(&loaded.scene, settings, f, threads),
        None => Session::new(&loaded.scene, settings, threads),
    };
    let (lock, cv) = &**view;
    let fail = |e: String| {
        let mut v = lock.lock().unwrap_or_else(|e| e.into_inner());
        v.state = RunState::Failed;
        v.error = Some(e);
        cv.notify_all();
    };
    let mut session = match session {
        Ok(s) => s.passes(Passes::Timed(PASS_TIME)),
        Err(e) => return fail(format!("cannot render: {e}")),
    };
    let earlier = {
        let mut v = lock.lock().unwrap_or_else(|e| e.into_inner());
        let handle = session.handle();
        if v.cancel_pending {
            handle.cancel();
        }
        v.handle = Some(handle);
        v.earlier
    };
    let mut copier = Copier { view, earlier, published: false };
    match session.run(&mut copier) {
        Ok(outcome) => {
            let (time, rays) = (outcome.stats.time.as_secs_f64(), outcome.stats.rays.total());
            // The last film is always kept: a pause resumes from it, a save writes it.
            copier.publish(session.film(), time, rays);
            let mut v = lock.lock().unwrap_or_else(|e| e.into_inner());
            v.handle = None;
            v.earlier = (earlier.0 + time, earlier.1 + rays);
            v.state = if outcome.finish == Finish::Complete { RunState::Complete } else { RunState::Paused };
            cv.notify_all();
        }
        Err(e) => {
            lock.lock().unwrap_or_else(|e| e.into_inner()).handle = None;
            fail(format!("render failed: {e}"));
        }
    }
}
