//! The time loop over the coupled vehicle–track system (docs/architecture.md, "The step
//! loop").
//!
//! A run factors the track's static stiffness K once (the static start and the observers'
//! static response use it), starts from the static equilibrium of the train standing at its
//! start position, forms and factors Â = K + a₁C + s·a₀M once ([`crate::integrator`]), and at
//! every step builds the right-hand sides (the track's from its [`Motion`], the bodies' by the
//! train), solves the step through a [`StepSolver`] (the fast path or the reference path),
//! advances the motion and tells the observers.

use crate::banded::SparseRows;
use crate::integrator::{Integrator, Motion};
use crate::interaction::FastStep;
use crate::observe::{Envelope, HistoryRecorder, Observer, StepView};
use crate::reference::ReferenceStep;
use crate::results::Results;
use crate::step::{Discretisation, History, StepInput, StepOut, StepSolver};
use crate::track::RailPoint;
use crate::{Model, SolverError};

pub use crate::integrator::Newmark;

/// How each step's coupled system is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolvePath {
    /// The track factored once, the wheels coupled through cached Green's function columns
    /// ([`crate::interaction`]): the default.
    #[default]
    Fast,
    /// The whole coupled system assembled and factored by faer's sparse LU at every step
    /// ([`crate::reference`]): the baseline the fast path is tested and benchmarked against.
    Reference,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Peak results.
    pub results: Results,
    /// Time histories (name, unit, samples), when asked for.
    pub history: Option<Vec<(String, &'static str, Vec<f64>)>>,
}

/// Run the model: its results, and its time histories when `history` is set.
pub fn run(model: &Model, history: bool) -> Result<Outcome, SolverError> {
    run_with(model, history, SolvePath::Fast)
}

/// [`run`] on a chosen solve path.
pub fn run_with(model: &Model, history: bool, path: SolvePath) -> Result<Outcome, SolverError> {
    let mut env = Envelope::new(model);
    let mut rec = history.then(|| HistoryRecorder::new(model));
    {
        let mut obs: Vec<&mut dyn Observer> = vec![&mut env];
        if let Some(r) = rec.as_mut() {
            obs.push(r);
        }
        integrate_with(model, &mut obs, path)?;
    }
    Ok(Outcome { results: env.finish(model), history: rec.map(|r| r.columns) })
}

/// The wheels' positions and rail points at one train position.
struct Wheels {
    x: Vec<f64>,
    points: Vec<RailPoint>,
    /// Each wheel's last element, so that locating is O(1).
    hints: Vec<usize>,
}

impl Wheels {
    fn new(model: &Model) -> Self {
        let nw = model.train.system.nw;
        let blank = model.track.rail_point(0.0, 0).0;
        Wheels { x: vec![0.0; nw], points: vec![blank; nw], hints: vec![0; nw] }
    }

    /// Place the wheels with the leading one at `front` [m].
    fn locate(&mut self, model: &Model, front: f64) {
        let off = &model.train.system.wheel_offset;
        for j in 0..off.len() {
            self.x[j] = front - off[j];
            let (p, e) = model.track.rail_point(self.x[j], self.hints[j]);
            self.points[j] = p;
            self.hints[j] = e;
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
    let k_fac = tr.k.ldlt()?;
    for o in observers.iter_mut() {
        o.start(model, &k_fac);
    }
    let mut wheels = Wheels::new(model);
    wheels.locate(model, model.train.start_position);
    let stat = match path {
        SolvePath::Fast => static_state(model, &wheels, FastStep::new(&k_fac))?,
        SolvePath::Reference => static_state(model, &wheels, ReferenceStep::new(&tr.k))?,
    };
    let int = Integrator::new(model.solver.dt, model.solver.alpha);
    let a_hat = int.effective_matrix(&tr.k, &tr.m, &tr.c);
    let lp = Loop::new(model, int, wheels, stat);
    match path {
        SolvePath::Fast => lp.run(observers, FastStep::new(&a_hat.ldlt()?)),
        SolvePath::Reference => lp.run(observers, ReferenceStep::new(&a_hat)),
    }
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
        d: Discretisation::STATIC,
        hist: History { hv: &zeros_n, ha: &zeros_n, hqv: &zeros_q, hqa: &zeros_q, ew: &[] },
        rq: &sys.fq,
    };
    let mut u = zeros_n.clone();
    solver.solve(&input, &mut u)?;
    Ok((u, solver.out().clone()))
}

/// The state of the time loop.
struct Loop<'m> {
    model: &'m Model,
    int: Integrator,
    d: Discretisation,
    wheels: Wheels,
    track: Motion,
    bodies: Motion,
    static_force: Vec<f64>,
    /// HHT-α histories E of the wheels' equations and their forces (empty for average
    /// acceleration).
    wheel_e: Vec<f64>,
    wheel_f: Vec<f64>,
    m_sp: SparseRows,
    c_sp: SparseRows,
}

impl<'m> Loop<'m> {
    fn new(model: &'m Model, int: Integrator, wheels: Wheels, (u, out): (Vec<f64>, StepOut)) -> Self {
        let tr = &model.track;
        let v_conv = if model.solver.convective { model.train.speed } else { 0.0 };
        let nw = if int.is_hht() { model.train.system.nw } else { 0 };
        Loop {
            model,
            int,
            d: int.discretisation(v_conv),
            wheels,
            track: Motion::at_rest(&int, u, false),
            bodies: Motion::at_rest(&int, out.q, true),
            static_force: out.force,
            wheel_e: vec![0.0; nw],
            wheel_f: vec![0.0; nw],
            m_sp: tr.m.to_sparse(),
            c_sp: tr.c.to_sparse(),
        }
    }

    fn tell(&self, observers: &mut [&mut dyn Observer], step: usize, time: f64, front: f64, force: &[f64]) {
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
            force,
        };
        for o in observers.iter_mut() {
            o.observe(self.model, &s);
        }
    }

    fn run(mut self, observers: &mut [&mut dyn Observer], mut solver: impl StepSolver) -> Result<(), SolverError> {
        let model = self.model;
        let sys = &model.train.system;
        let (dt, v, front0) = (model.solver.dt, model.train.speed, model.train.start_position);
        self.tell(observers, 0, 0.0, front0, &self.static_force);
        let mut un = vec![0.0; model.track.ndof];
        let mut rq = vec![0.0; sys.nq];
        for step in 1..=model.solver.steps {
            let t = step as f64 * dt;
            let front = front0 + v * t;
            self.wheels.locate(model, front);
            // r = M·h_a + C·h_v (h_a carrying the α history with HHT-α).
            self.m_sp.mul(self.track.inertia_history(), &mut un);
            self.c_sp.mul_add(self.track.hv(), &mut un);
            sys.wheel_history_forces(&self.int, &self.wheel_e, &mut self.wheel_f);
            sys.body_rhs(&self.bodies, &mut rq);
            let (track, bodies) = (&self.track, &self.bodies);
            let input = StepInput {
                train: sys,
                points: &self.wheels.points,
                d: self.d,
                hist: History { hv: track.hv(), ha: track.ha(), hqv: bodies.hv(), hqa: bodies.ha(), ew: &self.wheel_f },
                rq: &rq,
            };
            solver.solve(&input, &mut un)?;
            self.track.swap_x(&mut un);
            // The wheels' accelerations first: advancing the track overwrites its history.
            for j in 0..self.wheel_e.len() {
                let acc = self.track.point_acceleration(&self.int, &self.wheels.points[j], self.d.v_conv);
                self.wheel_e[j] = self.int.next_history(acc, self.wheel_e[j]);
            }
            self.track.advance(&self.int);
            let out = solver.out();
            self.bodies.set_x(&out.q);
            self.bodies.advance(&self.int);
            if out.force.iter().any(|f| !f.is_finite()) || self.bodies.xdd().iter().any(|a| !a.is_finite()) {
                return Err(SolverError::Numerical {
                    step,
                    time_s: t,
                    what: "non-finite contact force or body acceleration".into(),
                });
            }
            self.tell(observers, step, t, front, &out.force);
        }
        Ok(())
    }
}
