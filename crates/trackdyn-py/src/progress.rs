//! Progress of `trackdyn.run` on Python's `sys.stderr` (so that a notebook shows it under the
//! cell): one line rewritten in place (`\r`) at most every [`INTERVAL`], and a last one with a
//! newline at the end.

use std::time::{Duration, Instant};

use pyo3::prelude::*;
use trackdyn_study::{Batch, Progress};

/// Shortest interval between two updates.
const INTERVAL: Duration = Duration::from_millis(250);

/// The progress line of one batch.
pub struct Line {
    label: String,
    total: usize,
    resumed: usize,
    done: usize,
    failed: usize,
    last: Option<Instant>,
}

impl Line {
    /// A line headed `label`.
    pub fn new(label: &str) -> Line {
        Line { label: label.to_string(), total: 0, resumed: 0, done: 0, failed: 0, last: None }
    }

    fn show(&mut self, end: &str) {
        self.last = Some(Instant::now());
        let text = format!(
            "\r{}: {}/{} runs ({} already done), {} failed{end}",
            self.label,
            self.done + self.resumed,
            self.total,
            self.resumed,
            self.failed
        );
        // Called from the batch's thread, which holds no GIL: take it for the write. A failed
        // write (stderr closed) only loses the line.
        Python::attach(|py| {
            if let Ok(err) = py.import("sys").and_then(|s| s.getattr("stderr")) {
                let _ = err.call_method1("write", (text,));
                let _ = err.call_method0("flush");
            }
        });
    }
}

impl Progress for Line {
    fn start(&mut self, batch: &Batch) {
        self.total = batch.total;
        self.resumed = batch.done;
        self.done = 0;
        self.failed = 0;
        if batch.round > 0 {
            self.label = format!("refine round {}", batch.round);
        }
        self.show("");
    }

    fn advance(&mut self, ok: bool, _steps: u64) {
        self.done += 1;
        self.failed += usize::from(!ok);
        if self.last.is_none_or(|t| t.elapsed() >= INTERVAL) {
            self.show("");
        }
    }

    fn finish(&mut self) {
        self.show("\n");
    }
}
