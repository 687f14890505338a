//! Edit and see: the scene file and every file it read (`Loaded::files`)
//! polled for a new modification time or size; a change loads the scene
//! again and renders it, and a scene error goes to the page (the last good
//! image stays). Polling needs no dependency and sees every editor's way of
//! saving (in place, or a new file renamed over the old).

use super::live::Live;
use prism_scene::{Loaded, Overrides};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime};

/// How often the files are looked at.
const POLL: Duration = Duration::from_millis(250);

/// The files a loaded scene read, as paths to look at.
pub fn paths(base: &Path, loaded: &Loaded) -> Vec<PathBuf> {
    loaded.files.iter().map(|f| base.join(&f.path)).collect()
}

/// What a file looks like from outside: its modification time and size
/// (`None`: missing or unreadable, which is a change too).
fn stamp(p: &Path) -> Option<(SystemTime, u64)> {
    let m = std::fs::metadata(p).ok()?;
    Some((m.modified().ok()?, m.len()))
}

/// The polling thread.
pub struct Watcher {
    stop: Arc<AtomicBool>,
    thread: Mutex<Option<JoinHandle<()>>>,
}

impl Watcher {
    /// Watches `files` (the scene file first) and reloads `scene` into `live`
    /// with the render's current `overrides` when one changes.
    pub fn start(scene: PathBuf, files: Vec<PathBuf>, live: Arc<Live>, overrides: Arc<Mutex<Overrides>>) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let thread = std::thread::spawn(move || {
            let base = scene.parent().map(Path::to_path_buf).unwrap_or_default();
            let mut files = if files.is_empty() { vec![scene.clone()] } else { files };
            let mut stamps: Vec<_> = files.iter().map(|f| stamp(f)).collect();
            while !flag.load(Ordering::SeqCst) {
                std::thread::sleep(POLL);
                let now: Vec<_> = files.iter().map(|f| stamp(f)).collect();
                if now == stamps {
                    continue;
                }
                // Only scene text changed (no mesh or image): maybe only values.
                let texts_only = files
                    .iter()
                    .zip(now.iter().zip(&stamps))
                    .all(|(f, (a, b))| a == b || prism_scene::Format::from_path(f).is_some());
                stamps = now;
                let o = overrides.lock().unwrap_or_else(|e| e.into_inner()).clone();
                if texts_only {
                    let params = live.view().loaded.params.clone();
                    match prism_scene::reload_params(&scene, &o, &params) {
                        Ok(Some(changed)) if live.edit(&changed) => continue,
                        Ok(_) => {}
                        Err(e) => {
                            live.scene_error(e.to_string());
                            continue;
                        }
                    }
                }
                match prism_scene::load_file(&scene, &o) {
                    Ok(loaded) => {
                        files = paths(&base, &loaded);
                        stamps = files.iter().map(|f| stamp(f)).collect();
                        let settings = loaded.settings.clone();
                        live.replace(loaded, settings);
                    }
                    // The same file:line:col text the CLI prints.
                    Err(e) => live.scene_error(e.to_string()),
                }
            }
        });
        Self { stop, thread: Mutex::new(Some(thread)) }
    }

    /// Stops watching.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.lock().unwrap_or_else(|e| e.into_inner()).take() {
            let _ = t.join();
        }
    }
}
