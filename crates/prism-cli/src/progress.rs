//! The progress bar: a render session's progress, with an ETA, on a terminal.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use prism::{Observer, Outcome, Session, SessionHandle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The bar `prism` shows on a terminal.
pub fn bar() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("rendering [{bar:40}] {percent:>3}%  {elapsed} elapsed, {eta} left")
        .expect("a valid progress template")
        .progress_chars("=> ");
    bar.set_style(style);
    bar
}

/// Runs `session` with `observer`, showing a progress bar on a terminal
/// (unless `quiet`) that follows the session's handle.
pub fn run(session: &mut Session, observer: &mut dyn Observer, quiet: bool) -> Result<Outcome> {
    let bar = (!quiet && std::io::stderr().is_terminal()).then(bar);
    let handle = session.handle();
    let done = AtomicBool::new(false);
    let result = std::thread::scope(|s| {
        if let Some(bar) = &bar {
            s.spawn(|| follow(bar, &handle, &done));
        }
        let r = session.run(observer);
        done.store(true, Ordering::SeqCst);
        r
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    result.context("render failed")
}

/// Moves `bar` with the session's progress until `done`.
fn follow(bar: &ProgressBar, handle: &SessionHandle, done: &AtomicBool) {
    while !done.load(Ordering::SeqCst) {
        let p = handle.progress();
        bar.set_length(p.total);
        bar.set_position(p.done);
        std::thread::sleep(Duration::from_millis(100));
    }
}
