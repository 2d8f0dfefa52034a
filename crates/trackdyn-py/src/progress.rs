//! Progress of `trackdyn.run` on Python's `sys.stderr` (so that a notebook shows it under the
//! cell): one line rewritten in place (`\r`) at most every [`INTERVAL`], and a last one with a
//! newline at the end. It counts the runs and the share of the batch's time steps taken, runs
//! in flight included, so that it moves while long runs are under way.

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
    /// Time steps of the batch, of its finished runs, and taken by the lane pools.
    steps: u64,
    steps_done: u64,
    steps_taken: u64,
    last: Option<Instant>,
}

impl Line {
    /// A line headed `label`.
    pub fn new(label: &str) -> Line {
        Line {
            label: label.to_string(),
            total: 0,
            resumed: 0,
            done: 0,
            failed: 0,
            steps: 0,
            steps_done: 0,
            steps_taken: 0,
            last: None,
        }
    }

    fn show(&mut self, end: &str) {
        self.last = Some(Instant::now());
        let text = format!(
            "\r{}: {}/{} runs ({} already done), {} failed, {}{end}",
            self.label,
            self.done + self.resumed,
            self.total,
            self.resumed,
            self.failed,
            self.share()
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

impl Line {
    /// `42 % of the time steps` of this batch: those the pools took, or of the finished runs
    /// where more (a run stepped alone), at most all.
    fn share(&self) -> String {
        let done = self.steps_done.max(self.steps_taken).min(self.steps);
        let pct = if self.steps == 0 { 100.0 } else { 100.0 * done as f64 / self.steps as f64 };
        format!("{pct:.0} % of the time steps")
    }
}

impl Progress for Line {
    fn start(&mut self, batch: &Batch) {
        self.total = batch.total;
        self.resumed = batch.done;
        self.done = 0;
        self.failed = 0;
        (self.steps, self.steps_done, self.steps_taken) = (batch.steps.iter().sum(), 0, 0);
        if batch.round > 0 {
            self.label = format!("refine round {}", batch.round);
        }
        self.show("");
    }

    fn advance(&mut self, ok: bool, steps: u64) {
        self.done += 1;
        self.failed += usize::from(!ok);
        self.steps_done += steps;
        if self.last.is_none_or(|t| t.elapsed() >= INTERVAL) {
            self.show("");
        }
    }

    fn tick(&mut self, steps_taken: u64) {
        self.steps_taken = steps_taken;
        if self.last.is_none_or(|t| t.elapsed() >= INTERVAL) {
            self.show("");
        }
    }

    fn finish(&mut self) {
        self.show("\n");
    }
}
