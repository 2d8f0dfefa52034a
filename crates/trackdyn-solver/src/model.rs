//! The validated model: track, train, resolved time step and output settings.

use crate::SolverError;
use crate::error::{Checker, compact};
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

/// Shortest time step a run may take [s]: a run of [`MAX_STEPS`] steps of 1e-12 s covers
/// 2e-5 s, no train passage, and below it Newmark's a₀ = 4/dt² grows towards overflow.
pub const MIN_TIME_STEP: f64 = 1e-12;

/// How far above the wheel–rail contact frequency the rail's pinned–pinned mode still sets the
/// automatic step [-] (`highest_frequency`).
const PINNED_PINNED_REACH: f64 = 4.0;

/// Resolved time-integration settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Solver {
    pub(crate) dt: f64,
    pub(crate) steps: usize,
    pub(crate) convective: bool,
    pub(crate) alpha: f64,
    pub(crate) spectral_radius: f64,
    pub(crate) f_max: f64,
}

impl Solver {
    /// Time step [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Number of steps.
    pub fn steps(&self) -> usize {
        self.steps
    }
    /// Convective terms of the moving contact on.
    pub fn convective(&self) -> bool {
        self.convective
    }
    /// HHT-α parameter α = (1 − ρ∞)/(1 + ρ∞) [-], in [0, 1/3]; 0 is Newmark's average
    /// acceleration.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// The high-frequency spectral radius ρ∞ α comes from [-].
    pub fn spectral_radius(&self) -> f64 {
        self.spectral_radius
    }
    /// Highest frequency the automatic rule resolves [Hz]: loaded-track, pad-passing,
    /// wheel–rail contact, rail pinned–pinned (with a contact spring on pads, up to 4 times the
    /// contact frequency), irregularity or beam frequency, whichever is highest.
    pub fn f_max(&self) -> f64 {
        self.f_max
    }
}

/// Resolved output settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    pub(crate) probe: f64,
    pub(crate) window: (f64, f64),
    pub(crate) lowpass: Option<f64>,
    pub(crate) history_points: Vec<f64>,
}

impl Output {
    /// Probe position [m].
    pub fn probe(&self) -> f64 {
        self.probe
    }
    /// Evaluation window [m].
    pub fn window(&self) -> (f64, f64) {
        self.window
    }
    /// Contact-force low-pass cut-off [Hz].
    pub fn lowpass(&self) -> Option<f64> {
        self.lowpass
    }
    /// Extra history positions [m].
    pub fn history_points(&self) -> &[f64] {
        &self.history_points
    }
}

/// A validated model, ready to simulate. It cannot exist with an invalid value: it is built
/// only by [`ModelParams::validate`] and read through its accessors.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) params: ModelParams,
    pub(crate) track: Track,
    pub(crate) train: Train,
    pub(crate) solver: Solver,
    pub(crate) output: Output,
}

impl Model {
    /// The parameters it was built from.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }
    /// The meshed track with its matrices.
    pub fn track(&self) -> &Track {
        &self.track
    }
    /// The assembled train.
    pub fn train(&self) -> &Train {
        &self.train
    }
    /// Time integration.
    pub fn solver(&self) -> &Solver {
        &self.solver
    }
    /// Outputs.
    pub fn output(&self) -> &Output {
        &self.output
    }
    /// The same model stopped after at most `steps` time steps (at least one): the first part
    /// of the passage, for benchmarks and tests that need only its start.
    pub fn with_steps_at_most(&self, steps: usize) -> Model {
        let mut m = self.clone();
        m.solver.steps = self.solver.steps.min(steps).max(1);
        m
    }
}

/// Check the output settings against the track of length `len` [m].
fn check_output(ck: &mut Checker, o: &crate::params::OutputParams, len: f64) {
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
}

/// Check the solver settings.
fn check_solver(ck: &mut Checker, s: &crate::params::SolverParams) {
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
}

/// The highest frequency the time step must resolve [Hz], the largest of:
/// - the loaded-track frequency (report eq. 5, with the heaviest unsprung mass);
/// - the pad-passing frequency V/L_spr;
/// - with a contact spring, the wheel–rail contact frequency √(k_t·(1/m_w + 1/m_r))/2π of each
///   wheel of mass m_w on its spring linearised at its static load, against the rail mass m_r
///   it presses on: the rail between two pads (m·L_spr), or the effective track mass of eq. 5
///   on a foundation (the wheel alone on a rigid rail when the track has neither). On the
///   report's track with a Hertz contact (R = 0.43 m) this is 1029 Hz, and at 130 m/s its step
///   gives a contact-force increase within 1 % of that at a quarter of it, where the 744 Hz of
///   eq. 5's m_tr (64 kg) gave 4.3 % (docs/contact.md, "The time step");
/// - with an irregularity, the rate V/λ_min at which the wheels meet its shortest wavelength;
/// - for a beam on neither pads nor a foundation, its first bending frequency
///   (π/2L²)·√(EI/m) as simply supported over the track length.
///
/// Returned with it, for the automatic step only: the rail's pinned–pinned frequency between
/// two pads f_pp = (π/2L_spr²)·√(EI/m), with a contact spring on pads, where f_pp <= 4·f_contact
/// (else 0). The spring passes the wheel's force into the rail's bending between the pads, and
/// on the report's track (f_pp = 1999 Hz, 1.94·f_contact) the contact force at 110–150 m/s is not
/// within max(0.002, 2 %) of its dt/4 value until that mode is resolved too (docs/contact.md,
/// "The time step"). A mode far above the contact resonance is barely driven through the
/// spring (a spring–mass passes (f_c/f)²/(1 − (f_c/f)²) of a force at f: 7 % at 4·f_c), and
/// resolving it would only cost steps: a rail stiff enough to be rigid for the wheel keeps the
/// contact frequency's step. A user's step need not resolve it: it is an accuracy margin, not
/// a mode the step must not miss.
///
/// Refused when it is not finite.
fn highest_frequency(track: &Track, train: &Train) -> Result<(f64, f64), SolverError> {
    let sys = &train.system;
    let mw = (0..sys.nw).map(|j| sys.wheel_mass(j)).fold(0.0f64, f64::max);
    let (ei, m) = (track.rail.ei, track.rail.m);
    let loaded = match (track.pad_props, track.foundation, track.slab) {
        (Some(p), _, _) => Some((Resonance::new(ei, m, p.stiffness / p.spacing, mw, p.spacing), p.spacing)),
        (None, Some(fd), None) => Some((Resonance::new(ei, m, fd.stiffness, mw, 1.0), f64::INFINITY)),
        _ => None,
    };
    let (f_res, f_pass) = loaded.as_ref().map_or((0.0, 0.0), |(r, sp)| (r.frequency, train.speed / sp));
    if !f_res.is_finite() {
        return Err(SolverError::invalid(
            "track.rail.bending_stiffness",
            format!(
                "gives a loaded-track frequency of {f_res} Hz, not a finite number (with mass per length {m} kg/m and the support's stiffness)"
            ),
            compact(ei),
        ));
    }
    let m_r = match (track.pad_props, &loaded) {
        (Some(p), _) => m * p.spacing,
        (None, Some((r, _))) => r.m_tr,
        (None, None) => f64::INFINITY,
    };
    let f_contact = (0..sys.nw)
        .filter(|&j| sys.contact_body[j].is_some() && sys.wheel_mass(j) > 0.0)
        .map(|j| {
            let kt = sys.contact_law.stiffness_at(sys.contact_load[j]);
            (kt * (1.0 / sys.wheel_mass(j) + 1.0 / m_r)).sqrt() / (2.0 * std::f64::consts::PI)
        })
        .fold(0.0f64, f64::max);
    let f_pinned = match track.pad_props {
        Some(p) if f_contact > 0.0 => {
            let f_pp = simply_supported_frequency(ei, m, p.spacing);
            if f_pp <= PINNED_PINNED_REACH * f_contact { f_pp } else { 0.0 }
        }
        _ => 0.0,
    };
    let f_irr = track.irregularity().and_then(|i| i.shortest_wavelength()).map_or(0.0, |l| train.speed / l);
    let f_beam = if track.pad_props.is_none() && track.foundation.is_none() {
        simply_supported_frequency(ei, m, track.length)
    } else {
        0.0
    };
    Ok(([f_res, f_pass, f_contact, f_irr, f_beam].into_iter().fold(0.0f64, f64::max), f_pinned))
}

/// First bending frequency of a simply supported span of length `l` [m] [Hz]:
/// (π/2l²)·√(EI/m), with `ei` in N·m² and `m` in kg/m.
fn simply_supported_frequency(ei: f64, m: f64, l: f64) -> f64 {
    std::f64::consts::PI / (2.0 * l * l) * (ei / m).sqrt()
}

/// The user's time step, checked against what it must resolve.
fn check_time_step(dt: f64, v: f64, h: f64, f_max: f64) -> Result<f64, SolverError> {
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
                "must resolve the {f_max:.1} Hz highest frequency of the model (loaded-track, pad-passing, wheel–rail contact, irregularity or beam) with >= 4 steps per period, i.e. dt <= {:.3e} s",
                0.25 / f_max
            ),
            dt,
        ));
    }
    Ok(dt)
}

/// The field (and its value) that sets the automatic step: the irregularity's shortest
/// wavelength (a dip's length, a profile's point spacing, a random profile's λ_min) when its
/// passing frequency V/λ is the highest one and sets the step rather than the elements,
/// otherwise the train speed.
fn automatic_step_blame(track: &Track, v: f64, f_auto: f64, per_period: f64, dt_elem: f64) -> (String, f64) {
    if let Some(irr) = track.irregularity()
        && let Some(l) = irr.shortest_wavelength()
        && v / l >= f_auto
        && 1.0 / (per_period * f_auto) < dt_elem
    {
        return (format!("track.irregularity.{}", irr.wavelength_field()), l);
    }
    ("train.speed".into(), v)
}

/// The time step and the number of steps: the automatic rule, or the user's step. Errors
/// blame the field that sets the failing quantity: `solver.time_step` when the user set it,
/// the irregularity when its shortest wavelength sets the automatic step, otherwise the
/// train speed (or the rail, for a non-finite frequency).
fn time_stepping(
    s: &crate::params::SolverParams,
    track: &Track,
    train: &Train,
) -> Result<(f64, usize, f64), SolverError> {
    let v = train.speed;
    let h = track.min_element_length();
    let (f_max, f_pinned) = highest_frequency(track, train)?;
    let f_auto = f_max.max(f_pinned);
    let dt_elem = h / (v * s.steps_per_element);
    let dt_auto = if f_auto > 0.0 { dt_elem.min(1.0 / (s.steps_per_period * f_auto)) } else { dt_elem };
    let blamed = automatic_step_blame(track, v, f_auto, s.steps_per_period, dt_elem);
    let (dt, path, value) = match s.time_step {
        None => (crate::lanes::grid_time_step(dt_auto).map_or(dt_auto, |g| g.0), blamed.0.as_str(), blamed.1),
        Some(dt) => (check_time_step(dt, v, h, f_max)?, "solver.time_step", dt),
    };
    if dt.is_nan() || dt < MIN_TIME_STEP {
        return Err(SolverError::invalid(
            path,
            format!("gives a time step of {dt:.3e} s, shorter than the {MIN_TIME_STEP:e} s allowed"),
            compact(value),
        ));
    }
    let travel = track.length - train.start_position + train.system.wheelbase_total();
    let t_end = travel / v + s.extra_time;
    let steps = (t_end / dt - 1e-9).ceil().max(1.0);
    if steps.is_nan() || steps > MAX_STEPS as f64 {
        return Err(SolverError::invalid(
            path,
            format!(
                "gives {steps:.3e} steps of {dt:.3e} s for {t_end:.3e} s of travel, more than the {MAX_STEPS} allowed"
            ),
            compact(value),
        ));
    }
    Ok((dt, steps as usize, f_auto))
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
        check_output(&mut ck, &self.output, len);
        // A train of moving forces only (no body, no wheel mass) does not feel r″.
        let sys = &train.system;
        let feels_curvature = sys.nq > 0 || (0..sys.nw).any(|j| sys.wheel_mass(j) > 0.0);
        if sys.contact_law.is_rigid() && feels_curvature && track.irregularity().is_some_and(|i| !i.has_curvature()) {
            ck.push(
                "track.irregularity",
                "must have a curvature r″ for the rigid contact law (the wheel follows the rail surface, so its acceleration is V²·r″): a linearly interpolated profile has none; use train.contact.law = \"hertz\" or \"linear\"",
                "a profile file",
            );
        }
        check_solver(&mut ck, &self.solver);
        ck.finish()?;
        let s = &self.solver;
        let (dt, steps, f_max) = time_stepping(s, &track, &train)?;
        let rho = s.spectral_radius.unwrap_or(if train.system.nw > 1 { MULTI_WHEEL_SPECTRAL_RADIUS } else { 1.0 });
        let alpha = (1.0 - rho) / (1.0 + rho);
        let solver = Solver { dt, steps, convective: s.convective_terms, alpha, spectral_radius: rho, f_max };
        let o = &self.output;
        let [w0, w1] = o.evaluation_window;
        let output = Output {
            probe: o.probe.unwrap_or(0.5 * len),
            window: (w0 * len, w1 * len),
            lowpass: o.contact_force_lowpass,
            history_points: o.history_points.clone(),
        };
        Ok(Model { params: self.clone(), track, train, solver, output })
    }
}
