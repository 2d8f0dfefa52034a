//! Progress of a batch on stderr: an indicatif bar on a terminal that can draw one; otherwise
//! (not a terminal, or `TERM` unset or `dumb`, where indicatif draws nothing) a plain line at
//! the start and every [`LINE_INTERVAL`]; nothing with `--quiet`.
//!
//! The bar is one line that never wraps: its label (the study, or the `refine` round) is the
//! part that gives way, truncated to what the terminal's width leaves after the fixed-width
//! parts (elapsed time, a 16-column bar, runs done / to do and failures, ETA). It counts the
//! runs of this batch only (runs already done by an earlier invocation are named in the label,
//! never appended to it), and its fill and ETA are weighted by time steps, not by the number of
//! runs: the runner starts the longest runs first, so a count of runs would make the early ETA
//! far too long; and the steps counted are those the lane pools have taken, runs in flight
//! included (the runs that ended, where more), so that the long runs in flight count as they
//! go. The ETA follows the runner's schedule as the plan plays it out ([`Forecast`]): a batch
//! whose longest runs end alone on one thread takes its last time steps far slower than its
//! first, which a rate of time steps would not foresee. The lines come every
//! [`LINE_INTERVAL`] while runs are in flight, not only as runs end.
//! With nothing left to run it is not drawn at all.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trackdyn_study::estimate::Forecast;
use trackdyn_study::{Batch, Progress};

/// Interval of the summary lines when stderr is not a terminal.
pub const LINE_INTERVAL: Duration = Duration::from_secs(10);

/// The bar's line: the label fills what is left of the width and is cut first.
/// The prefix holds the runs' counts and the ETA ([`Count::bar_text`]).
const TEMPLATE: &str = "{wide_msg} {elapsed_precise} {bar:16} {prefix}";

/// The progress display of `trackdyn run`.
pub enum Reporter {
    /// On a terminal.
    Bar {
        /// The bar; its length and position are time steps.
        bar: ProgressBar,
        /// The study's label.
        label: String,
        /// This batch's counts.
        count: Count,
        /// Whether it draws on stderr (a batch with nothing to run hides it).
        draws: bool,
    },
    /// Periodic lines.
    Lines {
        /// The study's label.
        label: String,
        /// This batch's counts.
        count: Count,
        /// When the last line was printed.
        last: Instant,
    },
    /// Nothing.
    Quiet,
}

/// The counts of one batch.
#[derive(Debug, Clone)]
pub struct Count {
    /// Runs to run in this batch.
    pub runs: usize,
    /// Of those, finished.
    pub done: usize,
    /// Of those, failed.
    pub failed: usize,
    /// Time steps of the runs to run.
    pub steps: u64,
    /// Time steps of the finished runs.
    pub steps_done: u64,
    /// Time steps the lane pools have taken, runs in flight included.
    pub steps_taken: u64,
    /// When the batch started.
    pub start: Instant,
    /// The runner's schedule of the batch, played out.
    pub forecast: Forecast,
}

impl Count {
    fn new(batch: &Batch) -> Count {
        let runs = batch.total.saturating_sub(batch.done);
        let steps = batch.steps.iter().sum();
        let forecast = batch.forecast.clone();
        Count { runs, done: 0, failed: 0, steps, steps_done: 0, steps_taken: 0, start: Instant::now(), forecast }
    }

    fn advance(&mut self, ok: bool, steps: u64) {
        self.done += 1;
        self.failed += usize::from(!ok);
        self.steps_done += steps;
    }

    /// Runs done / to do and failures, e.g. `3/6 runs, 0 failed`.
    pub fn runs_text(&self) -> String {
        let noun = if self.runs == 1 { "run" } else { "runs" };
        format!("{}/{} {noun}, {} failed", self.done, self.runs, self.failed)
    }

    /// The time steps done: those the pools have taken, or of the finished runs where more
    /// (a run stepped outside a pool), at most the batch's.
    pub fn progress(&self) -> u64 {
        self.steps_done.max(self.steps_taken).min(self.steps)
    }

    /// Seconds left: the schedule's time left at the pace the batch has kept against it
    /// ([`Forecast::eta_s`]), or without a forecast the time steps left at the rate of those
    /// done so far; `None` before any.
    pub fn eta_s(&self) -> Option<f64> {
        let elapsed = self.start.elapsed().as_secs_f64();
        let done = self.progress();
        if done == 0 {
            return None;
        }
        let at_rate = || self.steps.saturating_sub(done) as f64 * elapsed / done as f64;
        Some(self.forecast.eta_s(done, elapsed).unwrap_or_else(at_rate))
    }

    /// The bar's counts and ETA, e.g. `3/6 runs, 0 failed ETA 00:01:05` (`?` before any step).
    pub fn bar_text(&self) -> String {
        let eta = self.eta_s().map_or("?".to_string(), |s| {
            let s = s.round() as u64;
            format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
        });
        format!("{} ETA {eta}", self.runs_text())
    }
}

/// What the batch is, e.g. `fig67: 141 runs`, `fig67: 125 runs (16 of 141 done before)`,
/// `refine round 2: 6 runs (fig67)`.
pub fn batch_label(label: &str, batch: &Batch) -> String {
    let runs = batch.total.saturating_sub(batch.done);
    let noun = if runs == 1 { "run" } else { "runs" };
    if batch.round > 0 {
        format!("refine round {}: {runs} {noun} ({label})", batch.round)
    } else if batch.done > 0 {
        format!("{label}: {runs} {noun} ({} of {} done before)", batch.done, batch.total)
    } else {
        format!("{label}: {runs} {noun}")
    }
}

impl Reporter {
    /// A bar or lines, by whether stderr is a terminal; nothing when `quiet`.
    pub fn new(label: &str, quiet: bool) -> Reporter {
        let empty = Batch { total: 0, done: 0, round: 0, steps: &[], forecast: &Forecast::NONE };
        if quiet {
            Reporter::Quiet
        } else if draws_bar(std::io::stderr().is_terminal(), std::env::var("TERM").ok().as_deref()) {
            let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(TEMPLATE).unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            Reporter::Bar { bar, label: label.to_string(), count: Count::new(&empty), draws: true }
        } else {
            Reporter::Lines { label: label.to_string(), count: Count::new(&empty), last: Instant::now() }
        }
    }
}

impl Progress for Reporter {
    fn start(&mut self, batch: &Batch) {
        match self {
            Reporter::Bar { bar, label, count, draws } => {
                *count = Count::new(batch);
                let target =
                    if *draws && count.runs > 0 { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
                bar.set_draw_target(target);
                bar.set_message(batch_label(label, batch));
                bar.set_prefix(count.bar_text());
                bar.set_length(count.steps.max(1));
                bar.reset();
                bar.enable_steady_tick(Duration::from_secs(1));
            }
            Reporter::Lines { label, count, last } => {
                *count = Count::new(batch);
                *last = Instant::now();
                eprintln!("{}", batch_label(label, batch));
            }
            Reporter::Quiet => {}
        }
    }

    fn advance(&mut self, ok: bool, steps: u64) {
        match self {
            Reporter::Bar { bar, count, .. } => {
                count.advance(ok, steps);
                bar.set_prefix(count.bar_text());
                bar.set_position(count.progress());
            }
            Reporter::Lines { count, .. } => count.advance(ok, steps),
            Reporter::Quiet => {}
        }
        self.line_if_due();
    }

    fn tick(&mut self, steps_taken: u64) {
        match self {
            Reporter::Bar { bar, count, .. } => {
                count.steps_taken = steps_taken;
                bar.set_prefix(count.bar_text());
                bar.set_position(count.progress());
            }
            Reporter::Lines { count, .. } => count.steps_taken = steps_taken,
            Reporter::Quiet => {}
        }
        self.line_if_due();
    }

    fn finish(&mut self) {
        if let Reporter::Bar { bar, .. } = self {
            bar.disable_steady_tick();
            bar.finish_and_clear();
        }
    }
}

impl Reporter {
    /// Without a bar: the line of runs done and ETA, once every [`LINE_INTERVAL`].
    fn line_if_due(&mut self) {
        if let Reporter::Lines { label, count, last } = self
            && last.elapsed() >= LINE_INTERVAL
        {
            *last = Instant::now();
            let eta = count.eta_s().map_or("?".to_string(), |s| format!("{s:.0} s"));
            eprintln!("{label}: {}, ETA {eta}", count.runs_text());
        }
    }
}

/// Whether to draw a bar: on a terminal whose `TERM` says it can (indicatif draws nothing
/// where `TERM` is unset or `dumb`, which would leave a long batch silent).
fn draws_bar(is_terminal: bool, term: Option<&str>) -> bool {
    is_terminal && term.is_some_and(|t| !t.is_empty() && t != "dumb")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_where_no_bar_would_show() {
        assert!(draws_bar(true, Some("xterm-256color")));
        assert!(!draws_bar(true, Some("dumb")));
        assert!(!draws_bar(true, None));
        assert!(!draws_bar(false, Some("xterm")));
    }

    fn bar() -> Reporter {
        let count = Count::new(&batch(0, 0, 0, &[]));
        Reporter::Bar { bar: ProgressBar::hidden(), label: "fig67".into(), count, draws: false }
    }

    fn batch(total: usize, done: usize, round: u32, steps: &[u64]) -> Batch<'_> {
        Batch { total, done, round, steps, forecast: &NO_FORECAST }
    }

    static NO_FORECAST: Forecast = Forecast::NONE;

    #[test]
    fn the_bar_counts_this_batch_only_and_its_label_does_not_pile_up() {
        let mut r = bar();
        r.start(&batch(10, 7, 0, &[100, 100, 100]));
        r.advance(true, 100);
        let Reporter::Bar { bar: b, .. } = &r else { unreachable!() };
        assert_eq!((b.position(), b.length()), (100, Some(300)));
        assert_eq!(b.message(), "fig67: 3 runs (7 of 10 done before)");
        assert!(b.prefix().starts_with("1/3 runs, 0 failed ETA "), "{}", b.prefix());
        // The next batch (a refine round) replaces the label; nothing is appended to it.
        r.start(&batch(16, 10, 2, &[50; 6]));
        r.advance(false, 50);
        let Reporter::Bar { bar: b, .. } = &r else { unreachable!() };
        assert_eq!(b.message(), "refine round 2: 6 runs (fig67)");
        assert!(b.prefix().starts_with("1/6 runs, 1 failed ETA "), "{}", b.prefix());
        assert_eq!((b.position(), b.length()), (50, Some(300)));
    }

    #[test]
    fn the_eta_is_weighted_by_steps() {
        // The runner starts the longest runs first: one run of 900 steps done out of 1000
        // steps in all leaves a ninth of the time spent so far, not the nine runs a count
        // of runs would predict (nine times the time spent).
        let mut c = Count::new(&batch(
            10,
            0,
            0,
            &[900, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9 + 1],
        ));
        assert_eq!(c.steps, 1000);
        assert_eq!(c.eta_s(), None);
        c.start = Instant::now() - Duration::from_secs(9);
        c.advance(true, 900);
        let eta = c.eta_s().unwrap();
        assert!((eta - 1.0).abs() < 0.01, "{eta}");
    }

    #[test]
    fn the_eta_follows_the_forecast_schedule() {
        // A schedule whose pools take 200 run-steps in its first second (two lanes of a
        // short run and a long one), then the long run's last 900 alone in 9 s: 1 s in, with
        // 200 taken, 9 s are left, not the 4.5 s the rate so far would give; a batch twice as
        // slow as the schedule (200 taken in 2 s) has 18 s left.
        let forecast = Forecast::of_moves(&[(0.0, 1.0, 200), (1.0, 10.0, 900)]);
        let batch = Batch { total: 2, done: 0, round: 0, steps: &[1000, 100], forecast: &forecast };
        let mut c = Count::new(&batch);
        c.start = Instant::now() - Duration::from_secs(1);
        c.steps_taken = 200;
        let eta = c.eta_s().unwrap();
        assert!((eta - 9.0).abs() < 0.05, "{eta}");
        c.start = Instant::now() - Duration::from_secs(2);
        let eta = c.eta_s().unwrap();
        assert!((eta - 18.0).abs() < 0.1, "{eta}");
        assert!(c.bar_text().starts_with("0/2 runs, 0 failed ETA 00:00:1"), "{}", c.bar_text());
    }

    #[test]
    fn the_eta_counts_the_steps_of_runs_in_flight() {
        // Two runs of 600 and 400 steps, 3 s in: no run has ended, but the pools have taken
        // 300 steps (the two lanes 150 each), so 700 are left at 100 a second; then the
        // short run ends with 500 taken in 5 s, and a pool's count below the finished runs'
        // (a run stepped alone) leaves the finished runs' steps.
        let mut c = Count::new(&batch(2, 0, 0, &[600, 400]));
        c.start = Instant::now() - Duration::from_secs(3);
        assert_eq!(c.eta_s(), None);
        c.steps_taken = 300;
        assert_eq!(c.progress(), 300);
        let eta = c.eta_s().unwrap();
        assert!((eta - 7.0).abs() < 0.05, "{eta}");
        c.start = Instant::now() - Duration::from_secs(5);
        c.advance(true, 400);
        c.steps_taken = 500;
        let eta = c.eta_s().unwrap();
        assert!((eta - 5.0).abs() < 0.05, "{eta}");
        c.steps_taken = 100;
        assert_eq!(c.progress(), 400);
        c.steps_taken = 5000;
        assert_eq!(c.progress(), 1000, "at most the batch's steps");
    }
}
