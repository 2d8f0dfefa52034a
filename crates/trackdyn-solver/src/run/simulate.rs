//! The time loop over the coupled vehicle–track system (docs/architecture.md, "Time
//! integration").
//!
//! A run factors the track's static stiffness K once (the static start and the observers'
//! static response use it), starts from the static equilibrium of the train standing at its
//! start position, forms and factors Â = K + a₁C + s·a₀M once ([`crate::step::integrator`]), and at
//! every step builds the right-hand sides (the track's from its [`Motion`], the bodies' by the
//! train), solves the step through a [`StepSolver`] (the fast path or the reference path),
//! advances the motion and tells the observers.

use std::borrow::Borrow;

use crate::error::SolverError;
use crate::linalg::banded::{BandedLdlt, SparseRows};
use crate::model::Model;
use crate::model::irregularity::Sample;
use crate::model::track::RailPoint;
use crate::run::envelope::{Envelope, Watch};
use crate::run::observe::{HistoryRecorder, Observer};
use crate::run::results::Results;
use crate::run::view::StepView;
use crate::step::assemble::{body_rhs, point_acceleration, wheel_history_forces};
use crate::step::fast::FastStep;
use crate::step::integrator::{Discretisation, Integrator, Motion};
use crate::step::reference::ReferenceStep;
use crate::step::{Capabilities, History, StepInput, StepOut, StepSolver, Surface, check_capabilities};

/// How each step's coupled system is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolvePath {
    /// The track factored once, the wheels coupled through cached Green's function columns
    /// ([`crate::step::fast`]): the default.
    #[default]
    Fast,
    /// The whole coupled system assembled and factored by faer's sparse LU at every step
    /// ([`crate::step::reference`]): the baseline the fast path is tested and benchmarked against.
    Reference,
}

impl SolvePath {
    /// What the step solver of this path implements.
    pub fn capabilities(self) -> Capabilities {
        match self {
            SolvePath::Fast => FastStep::CAPABILITIES,
            SolvePath::Reference => ReferenceStep::CAPABILITIES,
        }
    }
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Peak results.
    pub results: Results,
    /// Time histories (name, unit, samples), when asked for.
    pub history: Option<Vec<(String, &'static str, Vec<f64>)>>,
}

/// What a run records and how it solves its steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunOptions {
    /// Record the time histories ([`Outcome::history`]) besides the peak results.
    pub history: bool,
    /// How each step's coupled system is solved.
    pub path: SolvePath,
    /// Which peaks over many places the envelope watches (all by default).
    pub watch: Watch,
}

impl RunOptions {
    /// Peak results and time histories, on the fast path.
    pub const WITH_HISTORY: RunOptions = RunOptions { history: true, path: SolvePath::Fast, watch: Watch::ALL };
}

/// Run the model on the fast path: its peak results (no time histories).
pub fn simulate(model: &Model) -> Result<Outcome, SolverError> {
    simulate_with(model, RunOptions::default())
}

/// Run the model on the fast path: its peak results and its time histories.
pub fn simulate_with_history(model: &Model) -> Result<Outcome, SolverError> {
    simulate_with(model, RunOptions::WITH_HISTORY)
}

/// Run the model as `options` say.
pub fn simulate_with(model: &Model, options: RunOptions) -> Result<Outcome, SolverError> {
    let mut env = Envelope::watching(model, options.watch);
    let mut rec = options.history.then(|| HistoryRecorder::new(model));
    {
        let mut obs: Vec<&mut dyn Observer> = vec![&mut env];
        if let Some(r) = rec.as_mut() {
            obs.push(r);
        }
        integrate_with(model, &mut obs, options.path)?;
    }
    Ok(Outcome { results: env.finish(model), history: rec.map(|r| r.columns) })
}

/// A run whose rail deflection under a wheel grows beyond this multiple of the static scale
/// (the larger of the static deflection under the wheels at the start and that at the probe
/// under the heaviest wheel load) is refused as blown up [-]. Physical responses stay close to
/// the static one (the largest rail deflection under a wheel is at most 1.3 times R_s over the
/// shipped models at 5 to 150 m/s, docs/architecture.md, "Blown-up runs"); the blow-ups of an unstable step reach 1e7
/// and more (rail deflection 8545 m against 5e-4 m static with 4 steps per period and one step
/// per element at 90 m/s).
pub const GROWTH_LIMIT: f64 = 1e3;

/// A run whose rail deflection under a wheel, static or dynamic, exceeds this is refused \[m\]:
/// the linear small-deflection model means nothing there (a foundation of 1e-300 N/m² gives
/// 3e63 m).
pub const DEFLECTION_LIMIT: f64 = 1.0;

/// The wheels' positions and rail points at one train position.
struct Wheels {
    x: Vec<f64>,
    points: Vec<RailPoint>,
    /// The rail surface under each wheel: the irregularity plus the wheel's flats (empty for a
    /// smooth rail under round wheels).
    surface: Vec<Surface>,
    /// Each wheel's last element, so that locating is O(1).
    hints: Vec<usize>,
}

impl Wheels {
    fn new(model: &Model) -> Self {
        let nw = model.train.system.nw;
        let blank = model.track.rail_point(0.0, 0).0;
        let rough = model.track.irregularity().is_some() || !model.train.defects.is_empty();
        let surface = if rough { vec![Surface::default(); nw] } else { vec![] };
        Wheels { x: vec![0.0; nw], points: vec![blank; nw], surface, hints: vec![0; nw] }
    }

    /// Place the wheels with the leading one at `front` [m], running at `speed` [m/s] (0 for
    /// the static state: the surface's rates vanish).
    fn locate(&mut self, model: &Model, front: f64, speed: f64) {
        let off = &model.train.system.wheel_offset;
        for j in 0..off.len() {
            self.x[j] = front - off[j];
            let (p, e) = model.track.rail_point(self.x[j], self.hints[j]);
            self.points[j] = p;
            self.hints[j] = e;
        }
        let (irr, defects) = (model.track.irregularity(), &model.train.defects);
        if defects.is_empty() {
            if let Some(irr) = irr {
                for (s, &x) in self.surface.iter_mut().zip(&self.x) {
                    let r = irr.at(x);
                    *s = Surface { r: r.r, rd: speed * r.r1, rdd: speed * speed * r.r2 };
                }
            }
            return;
        }
        // The wheel's flats add to the irregularity under it.
        for (j, (s, &x)) in self.surface.iter_mut().zip(&self.x).enumerate() {
            let mut r = irr.map_or_else(Sample::default, |i| i.at(x));
            defects.add_under(j, x, &mut r);
            *s = Surface { r: r.r, rd: speed * r.r1, rdd: speed * speed * r.r2 };
        }
    }
}

/// Integrate the model from its static initial state, calling the observers at each step.
pub fn integrate(model: &Model, observers: &mut [&mut dyn Observer]) -> Result<(), SolverError> {
    integrate_with(model, observers, SolvePath::Fast)
}

/// [`integrate`] on a chosen solve path.
pub fn integrate_with(model: &Model, observers: &mut [&mut dyn Observer], path: SolvePath) -> Result<(), SolverError> {
    let tr = &model.track;
    let int = Integrator::new(model.solver.dt, model.solver.alpha);
    let a_hat = int.effective_matrix(&tr.k, &tr.m, &tr.c);
    let lp = Loop::start(model, int, observers, path)?;
    match path {
        SolvePath::Fast => lp.run(observers, FastStep::new(&a_hat.ldlt()?)),
        SolvePath::Reference => lp.run(observers, ReferenceStep::new(&a_hat)),
    }
}

/// The static rail deflection at the probe under the heaviest static wheel load standing there
/// [m] (one solve with K): the scale of the run's response wherever the train starts (a wheel
/// starting next to a pinned end deflects the rail far less than at mid-span).
fn probe_reference(model: &Model, k: &BandedLdlt) -> f64 {
    let probe = model.track.rail_point(model.output.probe, 0).0;
    let mut y = vec![0.0; model.track.ndof];
    for j in 0..4 {
        y[probe.dofs[j]] += probe.shape.n[j];
    }
    k.solve_in_place(&mut y);
    let load = model.train.static_loads.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    load * probe.value(&y)
}

/// The static equilibrium K·u = Σ Nⱼᵀ Fⱼ with the bodies' static loads: (u, body DOFs and
/// contact forces).
fn static_state(
    model: &Model,
    wheels: &Wheels,
    mut solver: impl StepSolver,
) -> Result<(Vec<f64>, StepOut), SolverError> {
    let sys = &model.train.system;
    let (zeros_n, zeros_q) = (vec![0.0; model.track.ndof], vec![0.0; sys.nq]);
    let input = StepInput {
        train: sys,
        points: &wheels.points,
        surface: &wheels.surface,
        d: Discretisation::STATIC,
        hist: History { hv: &zeros_n, ha: &zeros_n, hqv: &zeros_q, hqa: &zeros_q, ew: &[] },
        rq: &sys.fq,
    };
    let mut u = zeros_n.clone();
    solver.solve(&input, &mut u)?;
    Ok((u, solver.out().clone()))
}

/// The state of the time loop: `M` is the run's model, borrowed (a run alone) or owned (a run
/// that enters a lane pool while other runs are under way, [`crate::run::batch`]).
pub(crate) struct Loop<M: Borrow<Model>> {
    model: M,
    int: Integrator,
    d: Discretisation,
    wheels: Wheels,
    pub(crate) track: Motion,
    bodies: Motion,
    /// The static state's contact forces and compressions (step 0).
    static_out: StepOut,
    /// The largest |rail deflection| under a wheel that the run may reach [m].
    deflection_limit: f64,
    /// HHT-α histories E of the wheels' equations and their forces (empty for average
    /// acceleration).
    wheel_e: Vec<f64>,
    wheel_f: Vec<f64>,
    m_sp: SparseRows,
    c_sp: SparseRows,
    /// The bodies' right-hand side of the current step.
    rq: Vec<f64>,
}

impl<M: Borrow<Model>> Loop<M> {
    /// Check that `path` implements everything the model has ([`check_capabilities`]), factor
    /// K, start the observers, find the static state on `path` and build the loop from it.
    pub(crate) fn start(
        owner: M,
        int: Integrator,
        observers: &mut [&mut dyn Observer],
        path: SolvePath,
    ) -> Result<Self, SolverError> {
        let model = owner.borrow();
        check_capabilities(path.capabilities(), model)?;
        let tr = &model.track;
        let k_fac = tr.k.ldlt()?;
        for o in observers.iter_mut() {
            o.start(model, &k_fac);
        }
        let mut wheels = Wheels::new(model);
        wheels.locate(model, model.train.start_position, 0.0);
        let stat = match path {
            SolvePath::Fast => static_state(model, &wheels, FastStep::new(&k_fac))?,
            SolvePath::Reference => static_state(model, &wheels, ReferenceStep::new(&tr.k))?,
        };
        let reference = probe_reference(model, &k_fac);
        Loop::new(owner, int, wheels, stat, reference)
    }

    /// The run's model.
    pub(crate) fn model(&self) -> &Model {
        self.model.borrow()
    }

    /// The run's model, given back when the run is over.
    pub(crate) fn into_model(self) -> M {
        self.model
    }

    /// The loop from the static state `(u, out)`; `reference` is a static deflection of the
    /// run's scale [m] (with the largest static one under the wheels at the start, the base of
    /// the growth check).
    fn new(
        owner: M,
        int: Integrator,
        wheels: Wheels,
        (u, mut static_out): (Vec<f64>, StepOut),
        reference: f64,
    ) -> Result<Self, SolverError> {
        let model = owner.borrow();
        let tr = &model.track;
        // The body DOFs start the bodies' motion; the forces and compressions stay for step 0.
        let q = std::mem::take(&mut static_out.q);
        let v_conv = if model.solver.convective { model.train.speed } else { 0.0 };
        let nw = if int.is_hht() { model.train.system.nw } else { 0 };
        let static_max = wheels.points.iter().map(|p| p.value(&u).abs()).fold(0.0, f64::max);
        let scale = static_max.max(reference.abs());
        if scale.is_nan() || scale > DEFLECTION_LIMIT {
            return Err(SolverError::Numerical {
                step: 0,
                time_s: 0.0,
                what: format!(
                    "the static rail deflection under the train is {scale:.3e} m, beyond {DEFLECTION_LIMIT} m: the track does not carry the load; check its stiffnesses (the supports: track.rail.bending_stiffness, track.pads.stiffness, track.foundation.stiffness)"
                ),
            });
        }
        let deflection_limit = if scale > 0.0 { DEFLECTION_LIMIT.min(GROWTH_LIMIT * scale) } else { DEFLECTION_LIMIT };
        let (m_sp, c_sp, nq) = (tr.m.to_sparse(), tr.c.to_sparse(), model.train.system.nq);
        Ok(Loop {
            model: owner,
            int,
            d: int.discretisation(v_conv),
            wheels,
            track: Motion::at_rest(&int, u, false),
            bodies: Motion::at_rest(&int, q, true),
            static_out,
            deflection_limit,
            wheel_e: vec![0.0; nw],
            wheel_f: vec![0.0; nw],
            m_sp,
            c_sp,
            rq: vec![0.0; nq],
        })
    }

    fn tell(&self, observers: &mut [&mut dyn Observer], step: usize, time: f64, front: f64, out: &StepOut) {
        let s = StepView {
            step,
            time,
            front,
            u: self.track.x(),
            ud: self.track.xd(),
            q: self.bodies.x(),
            qdd: self.bodies.xdd(),
            wheel_x: &self.wheels.x,
            points: &self.wheels.points,
            force: &out.force,
            compression: &out.compression,
            surface: &self.wheels.surface,
        };
        for o in observers.iter_mut() {
            o.observe(self.model.borrow(), &s);
        }
    }

    /// Tell the observers the static initial state (step 0).
    pub(crate) fn tell_static(&self, observers: &mut [&mut dyn Observer]) {
        self.tell(observers, 0, 0.0, self.model().train.start_position, &self.static_out);
    }

    /// Start step `step`: place the wheels at the new time and form the bodies' right-hand
    /// side and the wheels' HHT-α history forces. Returns (t, front) [s, m].
    pub(crate) fn begin(&mut self, step: usize) -> (f64, f64) {
        let model: &Model = self.model.borrow();
        let sys = &model.train.system;
        let t = step as f64 * model.solver.dt;
        let front = model.train.start_position + model.train.speed * t;
        self.wheels.locate(model, front, model.train.speed);
        wheel_history_forces(sys, &self.int, &self.wheel_e, &mut self.wheel_f);
        body_rhs(sys, &self.bodies, &mut self.rq);
        (t, front)
    }

    /// The track's right-hand side r = M·h_a + C·h_v (h_a carrying the α history with
    /// HHT-α) into `un`.
    pub(crate) fn track_rhs(&self, un: &mut [f64]) {
        self.m_sp.mul(self.track.inertia_history(), un);
        self.c_sp.mul_add(self.track.hv(), un);
    }

    /// What the step solve is given besides the track right-hand side.
    pub(crate) fn input(&self) -> StepInput<'_> {
        let (track, bodies) = (&self.track, &self.bodies);
        StepInput {
            train: &self.model().train.system,
            points: &self.wheels.points,
            surface: &self.wheels.surface,
            d: self.d,
            hist: History { hv: track.hv(), ha: track.ha(), hqv: bodies.hv(), hqa: bodies.ha(), ew: &self.wheel_f },
            rq: &self.rq,
        }
    }

    /// Finish step `step` once `un` holds the new track displacements and `out` the solve's
    /// body DOFs and contact forces: advance the motion (`un` gets the old displacements
    /// back, as scratch), check for a blow-up and tell the observers.
    pub(crate) fn finish(
        &mut self,
        (step, t, front): (usize, f64, f64),
        un: &mut Vec<f64>,
        out: &StepOut,
        observers: &mut [&mut dyn Observer],
    ) -> Result<(), SolverError> {
        self.track.swap_x(un);
        // The wheels' accelerations first: advancing the track overwrites its history.
        for j in 0..self.wheel_e.len() {
            let acc = point_acceleration(&self.track, &self.int, &self.wheels.points[j], self.d.v_conv);
            self.wheel_e[j] = self.int.next_history(acc, self.wheel_e[j]);
        }
        self.track.advance(&self.int);
        self.bodies.set_x(&out.q);
        self.bodies.advance(&self.int);
        self.check(step, t, &out.force)?;
        self.tell(observers, step, t, front, out);
        Ok(())
    }

    /// What can make a response blow up, with the fields that set it: the wheel flats or the
    /// irregularity first when there are.
    fn blow_up_causes(&self) -> &'static str {
        const STEP: &str = "a time step too long for the model (solver.steps_per_period, solver.steps_per_element, solver.time_step), or stiffnesses out of range (the supports: track.rail.bending_stiffness, track.pads.stiffness, track.foundation.stiffness)";
        if !self.model().train.defects.is_empty() {
            concat!(
                "a wheel flat too long for the contact (train.wheel_defects[].length), or an irregularity too rough (track.irregularity), ",
                "or a time step too long for the model (solver.steps_per_period, solver.steps_per_element, solver.time_step), or stiffnesses out of range (the supports: track.rail.bending_stiffness, track.pads.stiffness, track.foundation.stiffness)"
            )
        } else if self.model().track.irregularity().is_some() {
            concat!(
                "an irregularity too rough for the contact (track.irregularity: a dip too deep or too short, a profile too steep, a wavelength_min too short), ",
                "or a time step too long for the model (solver.steps_per_period, solver.steps_per_element, solver.time_step), or stiffnesses out of range (the supports: track.rail.bending_stiffness, track.pads.stiffness, track.foundation.stiffness)"
            )
        } else {
            STEP
        }
    }

    /// After the last step: refuse a non-finite final state.
    pub(crate) fn end(&self) -> Result<(), SolverError> {
        let model = self.model();
        if self.track.x().iter().chain(self.track.xd()).any(|v| !v.is_finite()) {
            let (step, time_s) = (model.solver.steps, model.solver.steps as f64 * model.solver.dt);
            return Err(SolverError::Numerical {
                step,
                time_s,
                what: "non-finite track displacement or velocity".into(),
            });
        }
        Ok(())
    }

    fn run(mut self, observers: &mut [&mut dyn Observer], mut solver: impl StepSolver) -> Result<(), SolverError> {
        self.tell_static(observers);
        let (ndof, steps) = (self.model().track.ndof, self.model().solver.steps);
        let mut un = vec![0.0; ndof];
        for step in 1..=steps {
            let (t, front) = self.begin(step);
            self.track_rhs(&mut un);
            solver.solve(&self.input(), &mut un).map_err(|e| e.at_step(step, t))?;
            self.finish((step, t, front), &mut un, solver.out(), observers)?;
        }
        self.end()
    }

    /// Refuse a step with a non-finite contact force or body acceleration, a contact force
    /// beyond [`GROWTH_LIMIT`] times the heaviest static wheel load, or a rail deflection under
    /// a wheel that is not finite or beyond the deflection limit (a blow-up: [`GROWTH_LIMIT`],
    /// [`DEFLECTION_LIMIT`]). The force catches the responses an irregularity drives, which
    /// load the wheel more than they deflect the rail.
    fn check(&self, step: usize, time_s: f64, force: &[f64]) -> Result<(), SolverError> {
        let fail = |what: String| Err(SolverError::Numerical { step, time_s, what });
        if force.iter().any(|f| !f.is_finite()) || self.bodies.xdd().iter().any(|a| !a.is_finite()) {
            return fail("non-finite contact force or body acceleration".into());
        }
        let load = self.model().train.static_loads.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        if let Some((j, f)) = force.iter().enumerate().find(|(_, f)| load > 0.0 && f.abs() > GROWTH_LIMIT * load) {
            return fail(format!(
                "the contact force of wheel {j} is {f:.3e} N, beyond {GROWTH_LIMIT:e} times the static wheel load ({load:.3e} N): the response blew up: {}",
                self.blow_up_causes()
            ));
        }
        for (j, p) in self.wheels.points.iter().enumerate() {
            let w = p.value(self.track.x());
            if w.is_nan() || w.abs() > self.deflection_limit {
                return fail(format!(
                    "the rail deflection under wheel {j} is {w:.3e} m, beyond {:.3e} m (the smaller of {GROWTH_LIMIT:e} times the static one and {DEFLECTION_LIMIT} m): the response blew up: {}",
                    self.deflection_limit,
                    self.blow_up_causes()
                ));
            }
        }
        Ok(())
    }
}
