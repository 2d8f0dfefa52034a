//! Work off the Python thread: the work runs on a thread of its own while the calling thread,
//! the GIL released, waits for it and every 100 ms takes the GIL back to run Python's signal
//! handlers, so that Ctrl-C is seen while a run steps.

use std::sync::mpsc;
use std::time::Duration;

use pyo3::prelude::*;

/// How often the waiting thread checks for signals.
const POLL: Duration = Duration::from_millis(100);

/// Run `work` on a new thread and wait for its result. At the first pending Python exception
/// from a signal handler (`KeyboardInterrupt` at Ctrl-C) `on_signal` is called once (to ask
/// the work to stop) and, if it returns true, the wait goes on until the work returns, which
/// is then returned beside the exception; if false, the exception is returned at once and the
/// work's result, when it comes, is dropped.
pub fn wait<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send + 'static,
    mut on_signal: impl FnMut() -> bool,
) -> PyResult<(Option<T>, Option<PyErr>)> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("trackdyn-work".into())
        .spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
            let _ = tx.send(r.map_err(|p| panic_message(p.as_ref())));
        })
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
    let mut signal: Option<PyErr> = None;
    let mut rx = rx;
    loop {
        // The receiver is not Sync: it travels into the GIL-free closure and back.
        let (back, got) = py.detach(move || {
            let got = rx.recv_timeout(POLL);
            (rx, got)
        });
        rx = back;
        match got {
            Ok(Ok(v)) => return Ok((Some(v), signal)),
            Ok(Err(msg)) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
                    "internal error (a bug in trackdyn): {msg}"
                )));
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err("the work thread ended without a result"));
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        if signal.is_none()
            && let Err(e) = py.check_signals()
        {
            if !on_signal() {
                return Ok((None, Some(e)));
            }
            signal = Some(e);
        }
    }
}

/// The message of a caught panic.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    let msg = p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned());
    format!("panic: {}", msg.unwrap_or_else(|| "unknown panic".to_string()))
}
