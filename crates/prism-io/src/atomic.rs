//! Atomic file writes: a temporary file next to the target, fsynced, then
//! renamed over it, so that a crash or a full disk leaves the previous good
//! file or the new one, never half of one.

use crate::Error;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A temporary file next to a target, removed on drop unless kept.
pub(crate) struct Temp {
    path: PathBuf,
    keep: bool,
}

impl Temp {
    pub(crate) fn create(target: &Path) -> Result<(Self, File), Error> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let name = target.file_name().ok_or_else(|| Error::write(target, "not a file name"))?;
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !dir.is_dir() {
            return Err(Error::write(target, format!("directory '{}' does not exist", dir.display())));
        }
        let tmp_name = format!(
            ".{}.tmp-{}-{}",
            name.to_string_lossy(),
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        );
        let path = dir.join(tmp_name);
        let file = File::create_new(&path).map_err(|e| Error::write(target, crate::io_reason(&e)))?;
        Ok((Self { path, keep: false }, file))
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        if !self.keep {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// Writes `bytes` to `path` atomically: a temporary file next to it, fsynced,
/// then renamed over it.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_atomic(path, |w| w.write_all(bytes).map_err(|e| crate::io_reason(&e)))
}

/// Whether `name` is one of the temporary files [`write_bytes_atomic`] and
/// the image writers use for `target_name` (`.NAME.tmp-PID-N`), and the
/// process id in it.
pub fn temp_file_pid(name: &str, target_name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?.strip_prefix(target_name)?.strip_prefix(".tmp-")?;
    let (pid, n) = rest.split_once('-')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Removes the temporary files a killed process left for `target` (their
/// process no longer runs, as /proc tells on Linux; elsewhere nothing is
/// removed). They never carry the target's name, so they cannot be taken for
/// it; this only keeps the directory tidy.
pub fn remove_stale_temps(target: &Path) {
    let (Some(name), true) = (target.file_name(), Path::new("/proc/self").exists()) else { return };
    let name = name.to_string_lossy();
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let Ok(entries) = fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let file = e.file_name();
        let Some(pid) = temp_file_pid(&file.to_string_lossy(), &name) else { continue };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = fs::remove_file(e.path());
        }
    }
}

/// Writes through `fill` into a temporary file, then renames it over
/// `target`; `fill`'s error says why it failed.
pub fn write_atomic(target: &Path, fill: impl FnOnce(&mut BufWriter<File>) -> Result<(), String>) -> Result<(), Error> {
    let fail = |why: String| Error::write(target, why);
    let io = |e: std::io::Error| fail(crate::io_reason(&e));
    let (mut tmp, file) = Temp::create(target)?;
    let mut w = BufWriter::new(file);
    fill(&mut w).map_err(fail)?;
    let file = w.into_inner().map_err(|e| io(e.into_error()))?;
    file.sync_all().map_err(io)?;
    drop(file);
    fs::rename(&tmp.path, target).map_err(io)?;
    tmp.keep = true;
    // Make the rename itself durable; not every platform can sync a directory.
    if let Some(dir) = target.parent().filter(|p| !p.as_os_str().is_empty())
        && let Ok(d) = File::open(dir)
    {
        let _ = d.sync_all();
    }
    Ok(())
}
