//! SIGINT and SIGTERM during `trackdyn run`: the first asks the runner to stop (it checkpoints
//! what is finished and returns), the second ends the process at once with the status of a
//! Unix tool stopped by that signal (130 for SIGINT, 143 for SIGTERM).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use signal_hook::consts::{SIGINT, SIGTERM};

/// The installed handlers' state.
pub struct Stop {
    flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

impl Stop {
    /// The flag the runner watches.
    pub fn flag(&self) -> Arc<AtomicBool> {
        self.flag.clone()
    }

    /// The signal that asked to stop (SIGINT if none did).
    pub fn signal(&self) -> i32 {
        match self.signal.load(Ordering::Relaxed) {
            0 => SIGINT,
            s => s as i32,
        }
    }
}

/// Install the handlers, and a thread that says on stderr what the first signal does.
pub fn install() -> anyhow::Result<Stop> {
    let flag = Arc::new(AtomicBool::new(false));
    let signal = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        // The shutdown is registered first, so it sees the flag as it was before this signal:
        // set (a second signal) means exit now.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, flag.clone())?;
        signal_hook::flag::register_usize(sig, signal.clone(), sig as usize)?;
        signal_hook::flag::register(sig, flag.clone())?;
    }
    let watched = flag.clone();
    std::thread::Builder::new().name("trackdyn-signals".into()).spawn(move || {
        while !watched.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(100));
        }
        eprintln!(
            "\nstopping: no new runs start; finished runs are checkpointed, and the runs in flight as they finish \
             (Ctrl-C again to stop now)"
        );
    })?;
    Ok(Stop { flag, signal })
}
