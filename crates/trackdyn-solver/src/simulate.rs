//! The time loop: Newmark-β average acceleration (or HHT-α) over the coupled vehicle–track
//! system.
//!
//! The integrator owns time: it forms Â = K + a₁C + a₀M once, factors it, starts from the
//! static equilibrium of the train standing at its start position, and at every step hands
//! the right-hand side and the wheels' rail points to [`crate::interaction::solve_step`],
//! then tells the observers.
//!
//! **HHT-α** (`solver.spectral_radius` ρ∞ < 1; Hilber, Hughes & Taylor 1977): every equation
//! of the coupled system (track, wheels, bodies) is balanced as
//! M·ẍₙ₊₁ + (1 − α)·gₙ₊₁ + α·gₙ = 0, with g the stiffness, damping, contact and external forces,
//! α = (1 − ρ∞)/(1 + ρ∞), and Newmark's relations with γ = 1/2 + α, β = (1 + α)²/4; the wheel
//! constraint w = N·u holds at tₙ₊₁. Divided by (1 − α) it is the average-acceleration step with
//! the inertia scaled by s = 1/(1 − α) (so Â = K + a₁C + s·a₀M, still constant) and a known
//! history force −α·s·gₙ. The balance at tₙ gives gₙ = −s·(M·ẍₙ + α·gₙ₋₁), so gₙ = M·Eₙ
//! with Eₙ = −s·(ẍₙ + α·Eₙ₋₁) and E₀ = 0 (static start: g₀ = 0), carried per DOF: no product
//! with K or with the contact forces is needed, only vector updates.

use crate::banded::BandedLdlt;
use crate::interaction::{Discretisation, History, Workspace, solve_step};
use crate::observe::{Envelope, HistoryRecorder, Observer, StepView};
use crate::results::{Results, VehicleResult, WheelResult};
use crate::track::RailPoint;
use crate::{Model, SolverError};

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

/// The per-step solver of one path (one value per run, so the size of the variants does not
/// matter).
#[allow(clippy::large_enum_variant)]
enum Stepper<'a> {
    Fast(BandedLdlt, Workspace),
    Reference(&'a crate::banded::SymBanded, crate::reference::StepOut),
}

impl Stepper<'_> {
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        sys: &crate::vehicle::TrainSystem,
        pts: &[RailPoint],
        d: Discretisation,
        h: &History<'_>,
        rq: &[f64],
        u: &mut [f64],
    ) -> Result<(), SolverError> {
        match self {
            Stepper::Fast(fac, ws) => solve_step(fac, sys, pts, d, h, rq, u, ws),
            Stepper::Reference(a, out) => crate::reference::solve_step(a, sys, pts, d, h, rq, u, out),
        }
    }

    fn force(&self) -> &[f64] {
        match self {
            Stepper::Fast(_, ws) => &ws.force,
            Stepper::Reference(_, out) => &out.force,
        }
    }

    fn q(&self) -> &[f64] {
        match self {
            Stepper::Fast(_, ws) => &ws.q,
            Stepper::Reference(_, out) => &out.q,
        }
    }
}

/// Newmark-β constants (β = 1/4, γ = 1/2: average acceleration, unconditionally stable,
/// no numerical damping, second order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newmark {
    /// 1/(β dt²).
    pub a0: f64,
    /// γ/(β dt).
    pub a1: f64,
    /// 1/(β dt).
    pub a2: f64,
    /// 1/(2β) − 1.
    pub a3: f64,
    /// γ/β − 1.
    pub a4: f64,
    /// dt (γ/(2β) − 1).
    pub a5: f64,
}

impl Newmark {
    /// Average-acceleration constants for step `dt` [s].
    pub fn average_acceleration(dt: f64) -> Self {
        Self::hht(dt, 0.0)
    }

    /// HHT-α constants for step `dt` [s] and α in [0, 1/3]: γ = 1/2 + α, β = (1 + α)²/4
    /// (α = 0: average acceleration).
    pub fn hht(dt: f64, alpha: f64) -> Self {
        let (beta, gamma) = (0.25 * (1.0 + alpha) * (1.0 + alpha), 0.5 + alpha);
        Newmark {
            a0: 1.0 / (beta * dt * dt),
            a1: gamma / (beta * dt),
            a2: 1.0 / (beta * dt),
            a3: 0.5 / beta - 1.0,
            a4: gamma / beta - 1.0,
            a5: dt * (0.5 * gamma / beta - 1.0),
        }
    }

    /// History terms h_v = a₁x + a₄ẋ + a₅ẍ and h_a = a₀x + a₂ẋ + a₃ẍ, so that at the next
    /// step ẋ = a₁x′ − h_v and ẍ = a₀x′ − h_a.
    pub fn history(&self, x: &[f64], xd: &[f64], xdd: &[f64], hv: &mut [f64], ha: &mut [f64]) {
        for i in 0..x.len() {
            hv[i] = self.a1 * x[i] + self.a4 * xd[i] + self.a5 * xdd[i];
            ha[i] = self.a0 * x[i] + self.a2 * xd[i] + self.a3 * xdd[i];
        }
    }

    /// Velocity and acceleration at the new step from its displacement `x` and the history
    /// terms of the last step (ẋ = a₁x − h_v, ẍ = a₀x − h_a); the velocity is stored in `xd`,
    /// and `hv`, `ha` are overwritten with the history terms of the new step, in one pass (the
    /// acceleration of every DOF is needed only there). `each(i, ẍᵢ, h_a,ᵢ)` sees each DOF's
    /// acceleration and new h_a.
    #[inline(always)]
    pub fn advance(
        &self,
        x: &[f64],
        xd: &mut [f64],
        hv: &mut [f64],
        ha: &mut [f64],
        mut each: impl FnMut(usize, f64, f64),
    ) {
        let n = x.len();
        let (xd, hv, ha) = (&mut xd[..n], &mut hv[..n], &mut ha[..n]);
        for i in 0..n {
            let v = self.a1 * x[i] - hv[i];
            let a = self.a0 * x[i] - ha[i];
            xd[i] = v;
            hv[i] = self.a1 * x[i] + self.a4 * v + self.a5 * a;
            ha[i] = self.a0 * x[i] + self.a2 * v + self.a3 * a;
            each(i, a, ha[i]);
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
    let results = finish(model, &env)?;
    Ok(Outcome { results, history: rec.map(|r| r.columns) })
}

/// Rail points of all wheels with the leading wheel at `front`; `hints` carry each wheel's
/// last element so locating is O(1).
fn wheel_points(model: &Model, front: f64, xs: &mut [f64], pts: &mut [RailPoint], hints: &mut [usize]) {
    let off = &model.train.system.wheel_offset;
    for j in 0..off.len() {
        xs[j] = front - off[j];
        let (p, e) = model.track.rail_point(xs[j], hints[j]);
        pts[j] = p;
        hints[j] = e;
    }
}

/// Acceleration of a wheel following the rail at `p` [m/s²]: N·ü + 2V·N′·u̇ + V²·N″·u (V the
/// convective speed, 0 to drop those terms), with u̇ = a₁u − h_v and ü = a₀u − h_a from the
/// history terms `hv`, `ha` of the last step; 0 on a rigid rail.
fn wheel_acceleration(p: &RailPoint, u: &[f64], hv: &[f64], ha: &[f64], nm: &Newmark, vc: f64) -> f64 {
    if !p.active {
        return 0.0;
    }
    let s = &p.shape;
    (0..4)
        .map(|k| {
            let d = p.dofs[k];
            let (ud, udd) = (nm.a1 * u[d] - hv[d], nm.a0 * u[d] - ha[d]);
            s.n[k] * udd + 2.0 * vc * s.dn[k] * ud + vc * vc * s.ddn[k] * u[d]
        })
        .sum()
}

/// Integrate the model from its static initial state, calling the observers at each step.
pub fn integrate(model: &Model, observers: &mut [&mut dyn Observer]) -> Result<(), SolverError> {
    integrate_with(model, observers, SolvePath::Fast)
}

/// [`integrate`] on a chosen solve path.
pub fn integrate_with(model: &Model, observers: &mut [&mut dyn Observer], path: SolvePath) -> Result<(), SolverError> {
    let tr = &model.track;
    let sys = &model.train.system;
    let (n, nq, nw) = (tr.ndof, sys.nq, sys.nw);
    let dt = model.solver.dt;
    let v = model.train.speed;
    let alpha = model.solver.alpha;
    let nm = Newmark::hht(dt, alpha);
    // Inertia factor of HHT-α (1 for average acceleration).
    let s = 1.0 / (1.0 - alpha);
    let a_hat = tr.k.combine(1.0, &tr.m, nm.a0 * s).combine(1.0, &tr.c, nm.a1);

    let mut xs = vec![0.0; nw];
    let mut hints = vec![0usize; nw];
    let blank = tr.rail_point(0.0, 0).0;
    let mut pts = vec![blank; nw];

    // Static equilibrium at the start position.
    let front0 = model.train.start_position;
    wheel_points(model, front0, &mut xs, &mut pts, &mut hints);
    let mut u = vec![0.0; n];
    let zeros_n = vec![0.0; n];
    let zeros_q = vec![0.0; nq];
    let mut stat = match path {
        SolvePath::Fast => Stepper::Fast(tr.k.ldlt()?, Workspace::default()),
        SolvePath::Reference => Stepper::Reference(&tr.k, Default::default()),
    };
    stat.step(
        sys,
        &pts,
        Discretisation::STATIC,
        &History { hv: &zeros_n, ha: &zeros_n, hqv: &zeros_q, hqa: &zeros_q, ew: &[] },
        &sys.fq,
        &mut u,
    )?;
    let mut ud = vec![0.0; n];
    let mut q = stat.q().to_vec();
    let mut qd = vec![0.0; nq];
    let mut qdd = vec![0.0; nq];
    let static_force = stat.force().to_vec();
    drop(stat);
    let mut stepper = match path {
        SolvePath::Fast => Stepper::Fast(a_hat.ldlt()?, Workspace::default()),
        SolvePath::Reference => Stepper::Reference(&a_hat, Default::default()),
    };
    let mut view =
        |step, time, front, u: &[f64], ud: &[f64], q: &[f64], qdd: &[f64], xs: &[f64], pts: &[RailPoint], f: &[f64]| {
            let s = StepView { step, time, front, u, ud, q, qdd, wheel_x: xs, points: pts, force: f };
            for o in observers.iter_mut() {
                o.observe(model, &s);
            }
        };
    view(0, 0.0, front0, &u, &ud, &q, &qdd, &xs, &pts, &static_force);

    let vc = if model.solver.convective { v } else { 0.0 };
    let d = Discretisation { a0: nm.a0, a1: nm.a1, v_conv: vc, inertia: s };
    // History terms of the static start (at rest): h_v = a₁u, h_a = a₀u.
    let (mut hv, mut ha) = (vec![0.0; n], vec![0.0; n]);
    nm.history(&u, &zeros_n, &zeros_n, &mut hv, &mut ha);
    // HHT-α histories E of track, bodies and wheels (module docs), and the vectors the mass
    // matrices multiply; untouched (empty) for average acceleration.
    let hht = alpha > 0.0;
    let dim = |k: usize| if hht { k } else { 0 };
    let (mut et, mut xa) = (vec![0.0; dim(n)], vec![0.0; dim(n)]);
    let (mut eq, mut ew, mut ewf) = (vec![0.0; dim(nq)], vec![0.0; dim(nw)], vec![0.0; dim(nw)]);
    let (mut hqv, mut hqa) = (vec![0.0; nq], vec![0.0; nq]);
    let mut rq = vec![0.0; nq];
    let mut un = vec![0.0; n];
    nm.history(&q, &qd, &qdd, &mut hqv, &mut hqa);
    // M·(s·(h_a − α·E)) of the first step (E₀ = 0).
    for i in 0..dim(n) {
        xa[i] = s * ha[i];
    }
    let (m_sp, c_sp) = (tr.m.to_sparse(), tr.c.to_sparse());
    let cqq: Vec<f64> = (0..nq * nq).map(|e| sys.cij(e / nq.max(1), e % nq.max(1))).collect();
    for step in 1..=model.solver.steps {
        let t = step as f64 * dt;
        let front = front0 + v * t;
        wheel_points(model, front, &mut xs, &mut pts, &mut hints);
        // r = M·h_a + C·h_v (h_a carrying the α history with HHT-α).
        m_sp.mul(if hht { &xa } else { &ha }, &mut un);
        c_sp.mul_add(&hv, &mut un);
        for j in 0..dim(nw) {
            ewf[j] = alpha * s * sys.mw[j] * ew[j];
        }
        for i in 0..nq {
            let xq = if hht { s * (hqa[i] - alpha * eq[i]) } else { hqa[i] };
            rq[i] = sys.fq[i] + sys.mq[i] * xq + (0..nq).map(|l| cqq[i * nq + l] * hqv[l]).sum::<f64>();
        }
        let h = History { hv: &hv, ha: &ha, hqv: &hqv, hqa: &hqa, ew: &ewf };
        stepper.step(sys, &pts, d, &h, &rq, &mut un)?;
        std::mem::swap(&mut u, &mut un);
        // The wheels' accelerations first: the pass below overwrites the history terms.
        for j in 0..dim(nw) {
            ew[j] = -s * (wheel_acceleration(&pts[j], &u, &hv, &ha, &nm, vc) + alpha * ew[j]);
        }
        // ud, ü and the next step's history terms in one pass over the DOFs.
        if hht {
            nm.advance(&u, &mut ud, &mut hv, &mut ha, |i, udd, ha| {
                et[i] = -s * (udd + alpha * et[i]);
                xa[i] = s * (ha - alpha * et[i]);
            });
        } else {
            nm.advance(&u, &mut ud, &mut hv, &mut ha, |_, _, _| {});
        }
        q.copy_from_slice(stepper.q());
        // The bodies the same way; their accelerations are kept for the observers.
        nm.advance(&q, &mut qd, &mut hqv, &mut hqa, |i, a, _| {
            qdd[i] = a;
            if hht {
                eq[i] = -s * (a + alpha * eq[i]);
            }
        });
        let force = stepper.force();
        if force.iter().any(|f| !f.is_finite()) || qdd.iter().any(|a| !a.is_finite()) {
            return Err(SolverError::Numerical {
                step,
                time_s: t,
                what: "non-finite contact force or body acceleration".into(),
            });
        }
        view(step, t, front, &u, &ud, &q, &qdd, &xs, &pts, force);
    }
    Ok(())
}

/// The static influence line y = K⁻¹Nₚᵀ of the probe deflection (Maxwell–Betti: the
/// deflection at the probe under a unit load at x is N(x)·y), and R_s, its largest value
/// under the static wheel loads over all train positions, sampled at 1/32 of the shortest
/// element.
fn static_probe_max(model: &Model, fac: &BandedLdlt) -> f64 {
    let tr = &model.track;
    let probe = tr.rail_point(model.output.probe, 0).0;
    let mut y = vec![0.0; tr.ndof];
    for k in 0..4 {
        y[probe.dofs[k]] += probe.shape.n[k];
    }
    fac.solve_in_place(&mut y);
    let sys = &model.train.system;
    let loads = &model.train.static_loads;
    let ds = tr.min_element_length() / 32.0;
    let x0 = model.train.start_position;
    let x1 = tr.length + sys.wheelbase_total();
    let ns = ((x1 - x0) / ds).ceil() as usize;
    let mut hints = vec![0usize; sys.nw];
    let mut best = f64::NEG_INFINITY;
    for i in 0..=ns {
        let front = x0 + (x1 - x0) * i as f64 / ns as f64;
        let mut w = 0.0;
        for j in 0..sys.nw {
            let (p, e) = tr.rail_point(front - sys.wheel_offset[j], hints[j]);
            hints[j] = e;
            w += loads[j] * p.value(&y);
        }
        best = best.max(w);
    }
    best
}

fn finish(model: &Model, env: &Envelope) -> Result<Results, SolverError> {
    let fac_static = model.track.k.ldlt()?;
    let rs = static_probe_max(model, &fac_static);
    let rd = env.probe_defl.max_or_nan();
    let loads = &model.train.static_loads;
    let sys = &model.train.system;
    let wheels: Vec<WheelResult> = (0..sys.nw)
        .map(|j| {
            let (w, wh, wf) = (env.wheel_window[j], env.wheel_whole[j], env.wheel_filtered[j]);
            WheelResult {
                offset_m: sys.wheel_offset[j],
                contact_force_static_n: loads[j],
                contact_force_max_n: w.max_or_nan(),
                contact_force_min_n: w.min_or_nan(),
                contact_force_increase: w.max_or_nan() / loads[j] - 1.0,
                contact_force_max_whole_n: wh.max_or_nan(),
                contact_force_max_filtered_n: wf.max_or_nan(),
            }
        })
        .collect();
    let vehicles: Vec<VehicleResult> = sys
        .vehicles
        .iter()
        .enumerate()
        .map(|(i, v)| VehicleResult {
            kind: v.kind,
            offset_m: v.offset,
            sprung_acceleration_max_m_s2: env.vehicle_sprung_window[i].abs_max_or_nan(),
            sprung_acceleration_max_whole_m_s2: env.vehicle_sprung_whole[i].abs_max_or_nan(),
            bogie_acceleration_max_m_s2: env.vehicle_bogie_window[i].abs_max_or_nan(),
        })
        .collect();
    let fold_max =
        |f: &dyn Fn(&WheelResult) -> f64| wheels.iter().map(f).filter(|v| !v.is_nan()).fold(f64::NAN, f64::max);
    let fold_min =
        |f: &dyn Fn(&WheelResult) -> f64| wheels.iter().map(f).filter(|v| !v.is_nan()).fold(f64::NAN, f64::min);
    let whole_min = env.wheel_whole.iter().map(|e| e.min_or_nan()).fold(f64::NAN, f64::min);
    let whole_inc = (0..sys.nw).map(|j| env.wheel_whole[j].max_or_nan() / loads[j] - 1.0).fold(f64::NAN, f64::max);
    let filt_inc = (0..sys.nw).map(|j| env.wheel_filtered[j].max_or_nan() / loads[j] - 1.0).fold(f64::NAN, f64::max);
    Ok(Results {
        impact_factor: (rd - rs) / rs,
        rail_deflection_max_m: rd,
        rail_deflection_static_m: rs,
        contact_force_max_n: fold_max(&|w| w.contact_force_max_n),
        contact_force_min_n: fold_min(&|w| w.contact_force_min_n),
        contact_force_static_n: loads.iter().copied().fold(f64::NAN, f64::max),
        contact_force_increase: fold_max(&|w| w.contact_force_increase),
        contact_force_max_whole_n: fold_max(&|w| w.contact_force_max_whole_n),
        contact_force_min_whole_n: whole_min,
        contact_force_increase_whole: whole_inc,
        contact_force_max_filtered_n: fold_max(&|w| w.contact_force_max_filtered_n),
        contact_force_increase_filtered: filt_inc,
        loss_of_contact: whole_min < 0.0,
        sprung_acceleration_max_m_s2: env.sprung_window.abs_max_or_nan(),
        sprung_acceleration_max_whole_m_s2: env.sprung_whole.abs_max_or_nan(),
        bogie_acceleration_max_m_s2: env.bogie_window.abs_max_or_nan(),
        pad_force_max_n: env.pad_force.max_or_nan(),
        slab_deflection_max_m: env.slab_defl.max_or_nan(),
        foundation_load_max_n_m: env.found_load.max_or_nan(),
        window_start_m: model.output.window.0,
        window_end_m: model.output.window.1,
        steps: model.solver.steps as u64,
        dt_s: model.solver.dt,
        spectral_radius: model.solver.spectral_radius,
        dof: model.track.ndof as u64,
        wheels,
        vehicles,
    })
}
