//! The counts of a running batch that a progress display shows ([`Tally`]): runs done and
//! failed, the share of its time steps taken, and the time left. The CLI's bar and lines and
//! the Python package's line are built on it, so they count alike.
//!
//! The share is of time steps, not of runs: the runner starts the longest runs first, so a
//! count of runs would make the early ETA far too long; and the steps counted are those the
//! lane pools have taken, runs in flight included (or those of the runs that ended, where
//! more: a run stepped outside a pool), so that the long runs in flight count as they go. The
//! time left follows the runner's schedule as the plan plays it out ([`Forecast`]): a batch
//! whose longest runs end alone on one thread takes its last time steps far slower than its
//! first, which a rate of time steps would not foresee.

use std::time::Instant;

use crate::estimate::Forecast;
use crate::runner::Batch;

/// The counts of one batch ([`crate::Progress`] tells them).
#[derive(Debug, Clone)]
pub struct Tally {
    /// Runs to run in this batch.
    pub runs: usize,
    /// Of the batch's runs, those already done before it started (skipped).
    pub resumed: usize,
    /// Of the runs to run, finished.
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

impl Tally {
    /// The counts of `batch` at its start.
    pub fn new(batch: &Batch) -> Tally {
        Tally {
            runs: batch.total.saturating_sub(batch.done),
            resumed: batch.done,
            done: 0,
            failed: 0,
            steps: batch.steps.iter().sum(),
            steps_done: 0,
            steps_taken: 0,
            start: Instant::now(),
            forecast: batch.forecast.clone(),
        }
    }

    /// The counts before any batch: nothing to run.
    pub fn idle() -> Tally {
        Tally::new(&Batch { total: 0, done: 0, round: 0, steps: &[], forecast: &Forecast::NONE })
    }

    /// One more run finished, a run of `steps` time steps.
    pub fn advance(&mut self, ok: bool, steps: u64) {
        self.done += 1;
        self.failed += usize::from(!ok);
        self.steps_done += steps;
    }

    /// The time steps done: those the pools have taken, or of the finished runs where more
    /// (a run stepped outside a pool), at most the batch's.
    pub fn progress(&self) -> u64 {
        self.steps_done.max(self.steps_taken).min(self.steps)
    }

    /// The share of the batch's time steps done, 0 to 1 (1 for a batch without steps).
    pub fn share(&self) -> f64 {
        if self.steps == 0 { 1.0 } else { self.progress() as f64 / self.steps as f64 }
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
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    fn batch<'a>(steps: &'a [u64], forecast: &'a Forecast) -> Batch<'a> {
        Batch { total: steps.len(), done: 0, round: 0, steps, forecast }
    }

    #[test]
    fn the_eta_is_weighted_by_steps() {
        // The runner starts the longest runs first: one run of 900 steps done out of 1000
        // steps in all leaves a ninth of the time spent so far, not the nine runs a count
        // of runs would predict (nine times the time spent).
        let steps = [900, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9, 100 / 9 + 1];
        let mut c = Tally::new(&batch(&steps, &Forecast::NONE));
        assert_eq!(c.steps, 1000);
        assert_eq!(c.eta_s(), None);
        c.start = Instant::now() - Duration::from_secs(9);
        c.advance(true, 900);
        let eta = c.eta_s().unwrap();
        assert!((eta - 1.0).abs() < 0.01, "{eta}");
        assert!((c.share() - 0.9).abs() < 1e-12);
    }

    #[test]
    fn the_eta_counts_the_steps_of_runs_in_flight() {
        // Two runs of 600 and 400 steps, 3 s in: no run has ended, but the pools have taken
        // 300 steps (the two lanes 150 each), so 700 are left at 100 a second; then the
        // short run ends with 500 taken in 5 s, and a pool's count below the finished runs'
        // (a run stepped alone) leaves the finished runs' steps.
        let mut c = Tally::new(&batch(&[600, 400], &Forecast::NONE));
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

    #[test]
    fn the_eta_follows_the_forecast_schedule() {
        // A schedule whose pools take 200 run-steps in its first second (two lanes of a
        // short run and a long one), then the long run's last 900 alone in 9 s: 1 s in, with
        // 200 taken, 9 s are left, not the 4.5 s the rate so far would give; a batch twice as
        // slow as the schedule (200 taken in 2 s) has 18 s left.
        let forecast = Forecast::of_moves(&[(0.0, 1.0, 200), (1.0, 10.0, 900)]);
        let mut c = Tally::new(&batch(&[1000, 100], &forecast));
        c.start = Instant::now() - Duration::from_secs(1);
        c.steps_taken = 200;
        let eta = c.eta_s().unwrap();
        assert!((eta - 9.0).abs() < 0.05, "{eta}");
        c.start = Instant::now() - Duration::from_secs(2);
        let eta = c.eta_s().unwrap();
        assert!((eta - 18.0).abs() < 0.1, "{eta}");
    }
}
