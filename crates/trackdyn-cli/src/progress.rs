//! Progress of a batch on stderr: an indicatif bar on a terminal that can draw one; otherwise
//! (not a terminal, or `TERM` unset or `dumb`, where indicatif draws nothing) a plain line at
//! the start and every [`LINE_INTERVAL`]; nothing with `--quiet`.
//!
//! The bar counts the runs of this invocation only (runs already done by an earlier one are
//! named in its prefix), so its rate and ETA are those of this invocation, not inflated by a
//! resume; with nothing left to run it is not drawn at all.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trackdyn_study::Progress;

/// Interval of the summary lines when stderr is not a terminal.
pub const LINE_INTERVAL: Duration = Duration::from_secs(10);

/// The progress display of `trackdyn run`.
pub enum Reporter {
    /// On a terminal.
    Bar { bar: ProgressBar, failed: usize },
    /// Periodic lines.
    Lines { label: String, total: usize, done: usize, failed: usize, start: Instant, last: Instant, resumed: usize },
    /// Nothing.
    Quiet,
}

impl Reporter {
    /// A bar or lines, by whether stderr is a terminal; nothing when `quiet`.
    pub fn new(label: &str, quiet: bool) -> Reporter {
        if quiet {
            Reporter::Quiet
        } else if draws_bar(std::io::stderr().is_terminal(), std::env::var("TERM").ok().as_deref()) {
            let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, {msg} {per_sec} ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_prefix(label.to_string());
            bar.set_message("0 failed,");
            Reporter::Bar { bar, failed: 0 }
        } else {
            let now = Instant::now();
            Reporter::Lines {
                label: label.to_string(),
                total: 0,
                done: 0,
                failed: 0,
                start: now,
                last: now,
                resumed: 0,
            }
        }
    }
}

impl Progress for Reporter {
    fn start(&mut self, total: usize, done: usize) {
        match self {
            Reporter::Bar { bar, .. } => {
                let pending = total.saturating_sub(done);
                if pending == 0 {
                    bar.set_draw_target(ProgressDrawTarget::hidden());
                }
                if done > 0 {
                    bar.set_prefix(format!("{} ({done} of {total} already done)", bar.prefix()));
                }
                bar.set_length(pending as u64);
                bar.set_position(0);
                bar.reset();
            }
            Reporter::Lines { total: t, done: d, resumed, label, .. } => {
                *t = total;
                *d = done;
                *resumed = done;
                eprintln!("{label}: {total} runs, {done} already done");
            }
            Reporter::Quiet => {}
        }
    }

    fn advance(&mut self, ok: bool) {
        match self {
            Reporter::Bar { bar, failed } => {
                if !ok {
                    *failed += 1;
                    bar.set_message(format!("{failed} failed,"));
                }
                bar.inc(1);
            }
            Reporter::Lines { label, total, done, failed, start, last, resumed } => {
                *done += 1;
                *failed += usize::from(!ok);
                if last.elapsed() >= LINE_INTERVAL {
                    *last = Instant::now();
                    let rate = (*done - *resumed) as f64 / start.elapsed().as_secs_f64().max(1e-9);
                    let eta = (*total - *done) as f64 / rate.max(1e-9);
                    eprintln!("{label}: {done}/{total} runs, {failed} failed, {rate:.2} runs/s, ETA {eta:.0} s");
                }
            }
            Reporter::Quiet => {}
        }
    }

    fn finish(&mut self) {
        if let Reporter::Bar { bar, .. } = self {
            bar.finish_and_clear();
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

    #[test]
    fn the_bar_counts_this_invocation_only() {
        let mut r = Reporter::Bar { bar: ProgressBar::hidden(), failed: 0 };
        r.start(10, 7);
        r.advance(true);
        let Reporter::Bar { bar, .. } = &r else { unreachable!() };
        assert_eq!((bar.position(), bar.length()), (1, Some(3)));
        assert!(bar.prefix().contains("7 of 10 already done"), "{}", bar.prefix());
    }
}
