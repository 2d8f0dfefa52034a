//! Progress of `trackdyn.run` on Python's `sys.stderr` (so that a notebook shows it under the
//! cell): one line rewritten in place (`\r`) at most every [`INTERVAL`], and a last one with a
//! newline at the end. It counts the runs, the share of the batch's time steps taken (runs in
//! flight included, so that it moves while long runs are under way) and the time left, as the
//! CLI does ([`Tally`]).

use std::time::{Duration, Instant};

use pyo3::prelude::*;
use trackdyn_study::estimate::duration;
use trackdyn_study::tally::Tally;
use trackdyn_study::{Batch, Progress};

/// Shortest interval between two updates.
const INTERVAL: Duration = Duration::from_millis(250);

/// The progress line of one batch.
pub struct Line {
    label: String,
    count: Tally,
    last: Option<Instant>,
}

impl Line {
    /// A line headed `label`.
    pub fn new(label: &str) -> Line {
        Line { label: label.to_string(), count: Tally::idle(), last: None }
    }

    /// E.g. `fig67: 12/29 runs (0 already done), 0 failed, 42 % of the time steps, about 15 s
    /// left`; the time left is left out at the end and before any step.
    fn text(&self, end: &str) -> String {
        let c = &self.count;
        let left = match c.eta_s() {
            Some(s) if end.is_empty() && c.share() < 1.0 => format!(", about {} left", duration(s)),
            _ => String::new(),
        };
        format!(
            "\r{}: {}/{} runs ({} already done), {} failed, {:.0} % of the time steps{left}{end}",
            self.label,
            c.done + c.resumed,
            c.runs + c.resumed,
            c.resumed,
            c.failed,
            100.0 * c.share()
        )
    }

    fn show(&mut self, end: &str) {
        self.last = Some(Instant::now());
        let text = self.text(end);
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
        self.count = Tally::new(batch);
        if batch.round > 0 {
            self.label = format!("refine round {}", batch.round);
        }
        self.show("");
    }

    fn advance(&mut self, ok: bool, steps: u64) {
        self.count.advance(ok, steps);
        if self.last.is_none_or(|t| t.elapsed() >= INTERVAL) {
            self.show("");
        }
    }

    fn tick(&mut self, steps_taken: u64) {
        self.count.steps_taken = steps_taken;
        if self.last.is_none_or(|t| t.elapsed() >= INTERVAL) {
            self.show("");
        }
    }

    fn finish(&mut self) {
        self.show("\n");
    }
}
