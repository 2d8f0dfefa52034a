//! The validated model: track, train, resolved time step and output settings.

use crate::SolverError;
use crate::error::Checker;
use crate::params::ModelParams;
use crate::resonance::Resonance;
use crate::track::Track;
use crate::vehicle::Train;

/// Default high-frequency spectral radius ρ∞ for trains of more than one wheel (HHT-α with
/// α = 0.053): enough to stop the growth of unresolved modes that average acceleration shows
/// under several moving contacts (8 cars at 80 steps per period: contact-force increase 1.25
/// with ρ∞ = 1, 0.069 with 0.9, 0.070 at 320 steps per period), while changing the resolved
/// response by less than 0.1% (docs/vehicles.md, "Numerical stability").
pub const MULTI_WHEEL_SPECTRAL_RADIUS: f64 = 0.9;

/// Most time steps one run may take.
pub const MAX_STEPS: usize = 20_000_000;

/// Resolved time-integration settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Solver {
    /// Time step [s].
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
    /// Convective terms of the moving contact on.
    pub convective: bool,
    /// HHT-α parameter α = (1 − ρ∞)/(1 + ρ∞) [-], in [0, 1/3]; 0 is Newmark's average
    /// acceleration.
    pub alpha: f64,
    /// The high-frequency spectral radius ρ∞ it comes from [-].
    pub spectral_radius: f64,
    /// Highest frequency the automatic rule resolves [Hz] (loaded-track or pad-passing).
    pub f_max: f64,
}

/// Resolved output settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Probe position [m].
    pub probe: f64,
    /// Evaluation window [m].
    pub window: (f64, f64),
    /// Contact-force low-pass cut-off [Hz].
    pub lowpass: Option<f64>,
    /// Extra history positions [m].
    pub history_points: Vec<f64>,
}

/// A validated model, ready to simulate. It cannot exist with an invalid value.
#[derive(Debug, Clone)]
pub struct Model {
    /// The parameters it was built from.
    pub params: ModelParams,
    /// The meshed track with its matrices.
    pub track: Track,
    /// The assembled train.
    pub train: Train,
    /// Time integration.
    pub solver: Solver,
    /// Outputs.
    pub output: Output,
}

impl ModelParams {
    /// Check every value and build the model. Errors name the field path, the constraint
    /// and the value.
    pub fn validate(&self) -> Result<Model, SolverError> {
        let track = self.track.validate("track")?;
        let train = self.train.validate("train")?;
        let mut ck = Checker::default();
        let len = track.length;
        if train.start_position >= len {
            ck.push("train.start_position", &format!("must be < track.length ({len} m)"), train.start_position);
        }
        let o = &self.output;
        let probe = o.probe.unwrap_or(0.5 * len);
        if !(probe.is_finite() && (0.0..=len).contains(&probe)) {
            ck.push("output.probe", &format!("must lie on the track, in [0, {len}] m"), probe);
        }
        let [w0, w1] = o.evaluation_window;
        if !(w0.is_finite() && w1.is_finite() && 0.0 <= w0 && w0 < w1 && w1 <= 1.0) {
            ck.push("output.evaluation_window", "must be [a, b] with 0 <= a < b <= 1", format!("[{w0}, {w1}]"));
        }
        if let Some(f) = o.contact_force_lowpass {
            ck.positive("output.contact_force_lowpass", f);
        }
        for (i, &x) in o.history_points.iter().enumerate() {
            if !(x.is_finite() && (0.0..=len).contains(&x)) {
                ck.push(&format!("output.history_points[{i}]"), &format!("must lie in [0, {len}] m"), x);
            }
        }
        let s = &self.solver;
        if !(s.steps_per_element.is_finite() && s.steps_per_element >= 1.0) {
            ck.push("solver.steps_per_element", "must be a number >= 1", s.steps_per_element);
        }
        if !(s.steps_per_period.is_finite() && s.steps_per_period >= 4.0) {
            ck.push("solver.steps_per_period", "must be a number >= 4", s.steps_per_period);
        }
        ck.non_negative("solver.extra_time", s.extra_time);
        if let Some(r) = s.spectral_radius
            && !(r.is_finite() && (0.5..=1.0).contains(&r))
        {
            ck.push("solver.spectral_radius", "must be a number in [0.5, 1] (1: average acceleration)", r);
        }
        if let Some(dt) = s.time_step {
            ck.positive("solver.time_step", dt);
        }
        ck.finish()?;

        // Time step: the automatic rule, or the user's, checked against what it must resolve.
        let v = train.speed;
        let h = track.min_element_length();
        let mw = train.system.mw.iter().fold(0.0f64, |a, &b| a.max(b));
        let mut f_max = 0.0f64;
        if let Some((kp, _, sp)) = track.pad_props {
            f_max = f_max.max(Resonance::new(track.rail.ei, track.rail.m, kp / sp, mw, sp).frequency);
            f_max = f_max.max(v / sp);
        } else if let (Some((kf, _)), None) = (track.foundation, track.slab) {
            f_max = f_max.max(Resonance::new(track.rail.ei, track.rail.m, kf, mw, 1.0).frequency);
        }
        let dt_elem = h / (v * s.steps_per_element);
        let dt_auto = if f_max > 0.0 { dt_elem.min(1.0 / (s.steps_per_period * f_max)) } else { dt_elem };
        let dt = match s.time_step {
            None => dt_auto,
            Some(dt) => {
                if v * dt > h * (1.0 + 1e-9) {
                    return Err(SolverError::invalid(
                        "solver.time_step",
                        format!(
                            "must not let a wheel skip an element: V·dt <= shortest element ({h:.4} m), i.e. dt <= {:.3e} s",
                            h / v
                        ),
                        dt,
                    ));
                }
                if f_max > 0.0 && dt > 0.25 / f_max {
                    return Err(SolverError::invalid(
                        "solver.time_step",
                        format!(
                            "must resolve the {f_max:.1} Hz loaded-track/pad-passing frequency with >= 4 steps per period, i.e. dt <= {:.3e} s",
                            0.25 / f_max
                        ),
                        dt,
                    ));
                }
                dt
            }
        };
        let travel = len - train.start_position + train.system.wheelbase_total();
        let t_end = travel / v + s.extra_time;
        let steps = (t_end / dt - 1e-9).ceil().max(1.0);
        if steps > MAX_STEPS as f64 {
            return Err(SolverError::invalid(
                "solver.time_step",
                format!("gives {steps:.0} steps for {t_end:.3} s of travel, more than the {MAX_STEPS} allowed"),
                dt,
            ));
        }
        let rho = s.spectral_radius.unwrap_or(if train.system.nw > 1 { MULTI_WHEEL_SPECTRAL_RADIUS } else { 1.0 });
        let alpha = (1.0 - rho) / (1.0 + rho);
        let solver =
            Solver { dt, steps: steps as usize, convective: s.convective_terms, alpha, spectral_radius: rho, f_max };
        let output = Output {
            probe,
            window: (w0 * len, w1 * len),
            lowpass: o.contact_force_lowpass,
            history_points: o.history_points.clone(),
        };
        Ok(Model { params: self.clone(), track, train, solver, output })
    }
}
