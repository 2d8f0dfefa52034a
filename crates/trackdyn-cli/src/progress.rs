//! Progress of a batch on stderr: an indicatif bar on a terminal that can draw one; otherwise
//! (not a terminal, or `TERM` unset or `dumb`, where indicatif draws nothing) a plain line at
//! the start and every [`LINE_INTERVAL`]; nothing with `--quiet`.
//!
//! The bar is one line that never wraps: its label (the study, or the `refine` round) is the
//! part that gives way, truncated to what the terminal's width leaves after the fixed-width
//! parts (elapsed time, a 16-column bar, runs done / to do and failures, ETA). It counts the
//! runs of this batch only (runs already done by an earlier invocation are named in the label,
//! never appended to it). Its fill is the share of the batch's time steps taken and its ETA
//! follows the runner's schedule ([`Tally`], shared with the Python package's line). The lines
//! come every [`LINE_INTERVAL`] while runs are in flight, not only as runs end. With nothing
//! left to run it is not drawn at all.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trackdyn_study::tally::Tally;
use trackdyn_study::{Batch, Progress};

/// Interval of the summary lines when stderr is not a terminal.
pub const LINE_INTERVAL: Duration = Duration::from_secs(10);

/// The bar's line: the label fills what is left of the width and is cut first.
/// The prefix holds the runs' counts and the ETA ([`bar_text`]).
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
        count: Tally,
        /// Whether it draws on stderr (a batch with nothing to run hides it).
        draws: bool,
    },
    /// Periodic lines.
    Lines {
        /// The study's label.
        label: String,
        /// This batch's counts.
        count: Tally,
        /// When the last line was printed.
        last: Instant,
    },
    /// Nothing.
    Quiet,
}

/// Runs done / to do and failures, e.g. `3/6 runs, 0 failed`.
pub fn runs_text(count: &Tally) -> String {
    let noun = if count.runs == 1 { "run" } else { "runs" };
    format!("{}/{} {noun}, {} failed", count.done, count.runs, count.failed)
}

/// The bar's counts and ETA, e.g. `3/6 runs, 0 failed ETA 00:01:05` (`?` before any step).
pub fn bar_text(count: &Tally) -> String {
    let eta = count.eta_s().map_or("?".to_string(), |s| {
        let s = s.round() as u64;
        format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    });
    format!("{} ETA {eta}", runs_text(count))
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
        if quiet {
            Reporter::Quiet
        } else if draws_bar(std::io::stderr().is_terminal(), std::env::var("TERM").ok().as_deref()) {
            let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(TEMPLATE).unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            Reporter::Bar { bar, label: label.to_string(), count: Tally::idle(), draws: true }
        } else {
            Reporter::Lines { label: label.to_string(), count: Tally::idle(), last: Instant::now() }
        }
    }
}

impl Progress for Reporter {
    fn start(&mut self, batch: &Batch) {
        match self {
            Reporter::Bar { bar, label, count, draws } => {
                *count = Tally::new(batch);
                let target =
                    if *draws && count.runs > 0 { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
                bar.set_draw_target(target);
                bar.set_message(batch_label(label, batch));
                bar.set_prefix(bar_text(count));
                bar.set_length(count.steps.max(1));
                bar.reset();
                bar.enable_steady_tick(Duration::from_secs(1));
            }
            Reporter::Lines { label, count, last } => {
                *count = Tally::new(batch);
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
                bar.set_prefix(bar_text(count));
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
                bar.set_prefix(bar_text(count));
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
            eprintln!("{label}: {}, ETA {eta}", runs_text(count));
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
    use trackdyn_study::estimate::Forecast;

    #[test]
    fn plain_lines_where_no_bar_would_show() {
        assert!(draws_bar(true, Some("xterm-256color")));
        assert!(!draws_bar(true, Some("dumb")));
        assert!(!draws_bar(true, None));
        assert!(!draws_bar(false, Some("xterm")));
    }

    fn bar() -> Reporter {
        let count = Tally::new(&batch(0, 0, 0, &[]));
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
    fn the_bar_shows_the_forecast_eta() {
        // The schedule of the study crate's tally test: 1 s in, with 200 of its run-steps
        // taken, 9 s are left.
        let forecast = Forecast::of_moves(&[(0.0, 1.0, 200), (1.0, 10.0, 900)]);
        let batch = Batch { total: 2, done: 0, round: 0, steps: &[1000, 100], forecast: &forecast };
        let mut c = Tally::new(&batch);
        assert_eq!(bar_text(&c), "0/2 runs, 0 failed ETA ?");
        c.start = Instant::now() - Duration::from_secs(1);
        c.steps_taken = 200;
        assert_eq!(bar_text(&c), "0/2 runs, 0 failed ETA 00:00:09");
    }
}
