//! SIGINT and SIGTERM: the first asks a render to stop after its pass (it
//! then writes its image and checkpoint); a second one exits at once (every
//! file on disk is whole either way, as writes are atomic).

use std::io::Write;
use std::sync::atomic::{AtomicU32, Ordering};

/// SIGINT and SIGTERM received.
static SIGNALS: AtomicU32 = AtomicU32::new(0);

/// Installs the handler (once per process).
pub fn catch() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if SIGNALS.fetch_add(1, Ordering::SeqCst) > 0 {
                let _ = writeln!(std::io::stderr(), "interrupted again: quitting without writing");
                std::process::exit(130);
            }
        });
    });
}

/// Whether a SIGINT or SIGTERM has arrived.
pub fn received() -> bool {
    SIGNALS.load(Ordering::SeqCst) > 0
}
