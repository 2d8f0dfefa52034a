//! The vehicle–track interaction at one time step (Yang & Yau 1997, generalised).
//!
//! Yang & Yau discretise the vehicle equations with Newmark's formulas and condense the
//! vehicle DOFs into the beam element under each wheel. Here the same elimination is done
//! through the contact forces, which keeps the track's factorisation constant:
//!
//! 1. The track equation at t+dt is Â·u = r + Σₖ Nₖᵀ Fₖ, with Â = K + a₁C + a₀M constant
//!    (factored once) and Fₖ the unknown contact force of wheel k (downward on the rail).
//!    So u = u₀ + Σₖ gₖ Fₖ with u₀ = Â⁻¹r and gₖ = Â⁻¹Nₖᵀ, a dynamic Green's function that
//!    decays within a few metres of the wheel ([`crate::banded::BandedLdlt::solve_local`]).
//!    Since Â is constant, gₖ = Σ_d Nₖ[d]·Â⁻¹e_d is a combination of the columns of Â⁻¹ at
//!    the four DOFs of the wheel's element: those columns are computed when a wheel enters
//!    an element and reused for every step it spends there (two of them carry over to the
//!    next element), so the local solves cost a fraction of one per step.
//! 2. Each wheel follows the rail at the moving point x = Vt: w = N·u,
//!    ẇ = N·u̇ + V·N′·u, ẅ = N·ü + 2V·N′·u̇ + V²·N″·u (the convective terms can be switched
//!    off), with u̇, ü affine in u through Newmark.
//! 3. Substituting u into the wheel kinematics and those into the vehicle equations gives a
//!    small dense system in the body DOFs q and the contact forces F, solved directly; then
//!    u follows from step 1. The result is the exact solution of the coupled, banded VTI
//!    system (non-symmetric with the convective terms), for any number of wheels and
//!    vehicles, at the cost of one banded substitution plus work local to the wheels.

use crate::SolverError;
use crate::banded::{BandedLdlt, LocalVector};
use crate::dense::DenseLu;
use crate::track::RailPoint;
use crate::vehicle::TrainSystem;

/// Newmark-discretisation constants of one solve: ẋ = a₁x − h_v, ẍ = a₀x − h_a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretisation {
    /// a₀ = 1/(β dt²) [1/s²]; 0 for a static solve.
    pub a0: f64,
    /// a₁ = γ/(β dt) [1/s]; 0 for a static solve.
    pub a1: f64,
    /// Speed entering the convective terms [m/s]: V, or 0 to drop them.
    pub v_conv: f64,
    /// Factor on the vehicle's inertia forces [-]: 1/(1 − α) for HHT-α, 1 for Newmark's average
    /// acceleration and for a static solve. (The track's is already in Â.)
    pub inertia: f64,
}

impl Discretisation {
    /// The static solve: no inertia, no damping, no convective terms.
    pub const STATIC: Discretisation = Discretisation { a0: 0.0, a1: 0.0, v_conv: 0.0, inertia: 1.0 };
}

/// History terms of the step: ẋ = a₁x − h_v and ẍ = a₀x − h_a for track (u) and bodies (q).
pub struct History<'a> {
    /// Track h_v.
    pub hv: &'a [f64],
    /// Track h_a.
    pub ha: &'a [f64],
    /// Body h_v.
    pub hqv: &'a [f64],
    /// Body h_a.
    pub hqa: &'a [f64],
    /// HHT-α history of each wheel's equation, α/(1 − α)·(its non-inertial forces at the last
    /// step) [N]; empty for Newmark's average acceleration (α = 0).
    pub ew: &'a [f64],
}

impl History<'_> {
    /// The HHT-α history force of wheel `j` [N] (0 when there is none).
    pub fn wheel_force(&self, j: usize) -> f64 {
        self.ew.get(j).copied().unwrap_or(0.0)
    }
}

/// Reusable buffers of the coupled solve.
#[derive(Debug, Default)]
pub struct Workspace {
    /// Per wheel, the columns Â⁻¹e_d of the DOFs d of its element that its shape weights.
    columns: Vec<[Option<(usize, LocalVector)>; 4]>,
    /// Address of the factor the columns belong to (they are dropped when it changes).
    factor: usize,
    active: Vec<usize>,
    mat: Vec<f64>,
    rhs: Vec<f64>,
    pw: Vec<f64>,
    pd: Vec<f64>,
    pdd: Vec<f64>,
    bw: Vec<f64>,
    bv: Vec<f64>,
    ba: Vec<f64>,
    /// Contact forces of all wheels after the solve [N].
    pub force: Vec<f64>,
    /// Body DOFs after the solve.
    pub q: Vec<f64>,
}

/// Relative truncation of the Green's functions: contributions below 1e-17 of the peak are
/// dropped, far below the 1e-16 round-off of the solution itself.
pub const GREEN_TOL: f64 = 1e-17;

fn row_dot(row: &[f64; 4], p: &RailPoint, v: &[f64]) -> f64 {
    (0..4).map(|k| row[k] * v[p.dofs[k]]).sum()
}

/// Solve the coupled step. The workspace keeps columns of `fac⁻¹` between calls: use one
/// workspace per factor (a change of factor is detected by its address and drops them).
/// On entry `u` holds the track right-hand side r (no wheel forces); on exit the track
/// displacements. `rq` is the body right-hand side F_q + M_qq h_qa + C_qq h_qv (with HHT-α,
/// h_qa also carries the α history, see [`crate::simulate`]). Body DOFs and contact forces are
/// left in `ws`.
#[allow(clippy::too_many_arguments)]
pub fn solve_step(
    fac: &BandedLdlt,
    train: &TrainSystem,
    points: &[RailPoint],
    d: Discretisation,
    hist: &History<'_>,
    rq: &[f64],
    u: &mut [f64],
    ws: &mut Workspace,
) -> Result<(), SolverError> {
    let (nq, nw) = (train.nq, train.nw);
    fac.solve_in_place(u); // u₀
    ws.active.clear();
    ws.active.extend((0..nw).filter(|&j| points[j].active));
    let na = ws.active.len();
    // Columns of Â⁻¹ at the DOFs under each active wheel, reused from the previous step when
    // it solved with the same factor.
    let id = std::ptr::from_ref(fac) as usize;
    if ws.factor != id {
        ws.columns.clear();
        ws.factor = id;
    }
    ws.columns.resize_with(nw, Default::default);
    for &j in &ws.active {
        let p = &points[j];
        let mut old = std::mem::take(&mut ws.columns[j]);
        let mut new: [Option<(usize, LocalVector)>; 4] = Default::default();
        for k in 0..4 {
            if p.shape.n[k] == 0.0 {
                continue;
            }
            let d = p.dofs[k];
            let found = new.iter().flatten().find(|c| c.0 == d).cloned();
            new[k] = Some(match found {
                Some(c) => c,
                None => match old.iter_mut().find(|c| c.as_ref().is_some_and(|c| c.0 == d)) {
                    Some(c) => c.take().expect("matched"),
                    None => (d, fac.solve_local(d, &[1.0], GREEN_TOL)),
                },
            });
        }
        ws.columns[j] = new;
    }
    // Receptances P_ab = N_a·g_b (and with N′, N″), and the free kinematics β.
    ws.pw.resize(na * na, 0.0);
    ws.pd.resize(na * na, 0.0);
    ws.pdd.resize(na * na, 0.0);
    ws.bw.resize(na, 0.0);
    ws.bv.resize(na, 0.0);
    ws.ba.resize(na, 0.0);
    let vc = d.v_conv;
    for (a, &j) in ws.active.iter().enumerate() {
        let p = &points[j];
        let s = &p.shape;
        for (b, &jb) in ws.active.iter().enumerate() {
            let nb = &points[jb].shape.n;
            let cols = &ws.columns[jb];
            // g_b at the DOFs of wheel a.
            let mut g = [0.0; 4];
            for (l, gl) in g.iter_mut().enumerate() {
                *gl = (0..4).filter_map(|k| cols[k].as_ref().map(|c| nb[k] * c.1.get(p.dofs[l]))).sum();
            }
            let dot = |row: &[f64; 4]| (0..4).map(|l| row[l] * g[l]).sum::<f64>();
            ws.pw[a * na + b] = dot(&s.n);
            ws.pd[a * na + b] = dot(&s.dn);
            ws.pdd[a * na + b] = dot(&s.ddn);
        }
        let (n0, n1, n2) = (row_dot(&s.n, p, u), row_dot(&s.dn, p, u), row_dot(&s.ddn, p, u));
        let (nhv, nha, dhv) = (row_dot(&s.n, p, hist.hv), row_dot(&s.n, p, hist.ha), row_dot(&s.dn, p, hist.hv));
        ws.bw[a] = n0;
        ws.bv[a] = d.a1 * n0 + vc * n1 - nhv;
        ws.ba[a] = d.a0 * n0 + 2.0 * vc * d.a1 * n1 + vc * vc * n2 - nha - 2.0 * vc * dhv;
    }
    // Small system in [q; F_active].
    let ns = nq + na;
    ws.mat.clear();
    ws.mat.resize(ns * ns, 0.0);
    ws.rhs.clear();
    ws.rhs.resize(ns, 0.0);
    let (pw, pd, pdd) = (&ws.pw, &ws.pd, &ws.pdd);
    let vv = |a: usize, b: usize| d.a1 * pw[a * na + b] + vc * pd[a * na + b];
    let aa = |a: usize, b: usize| d.a0 * pw[a * na + b] + 2.0 * vc * d.a1 * pd[a * na + b] + vc * vc * pdd[a * na + b];
    for i in 0..nq {
        for l in 0..nq {
            let m = if i == l { train.mq[i] } else { 0.0 };
            ws.mat[i * ns + l] = train.kij(i, l) + d.a1 * train.cij(i, l) + d.a0 * d.inertia * m;
        }
        let mut r = rq[i];
        for (a, &j) in ws.active.iter().enumerate() {
            let wi = train.w_index(j);
            let (cqw, kqw) = (train.cij(i, wi), train.kij(i, wi));
            if cqw == 0.0 && kqw == 0.0 {
                continue;
            }
            r -= cqw * ws.bv[a] + kqw * ws.bw[a];
            for b in 0..na {
                ws.mat[i * ns + nq + b] += cqw * vv(a, b) + kqw * pw[a * na + b];
            }
        }
        ws.rhs[i] = r;
    }
    for (a, &j) in ws.active.iter().enumerate() {
        let row = nq + a;
        let wj = train.w_index(j);
        let mj = train.mw[j] * d.inertia;
        ws.mat[row * ns + nq + a] += 1.0;
        let mut r = train.fw[j] - mj * ws.ba[a] - hist.wheel_force(j);
        for b in 0..na {
            ws.mat[row * ns + nq + b] += mj * aa(a, b);
        }
        for l in 0..nq {
            let (cwq, kwq) = (train.cij(wj, l), train.kij(wj, l));
            ws.mat[row * ns + l] += d.a1 * cwq + kwq;
            r += cwq * hist.hqv[l];
        }
        for (a2, &k) in ws.active.iter().enumerate() {
            let wk = train.w_index(k);
            let (cww, kww) = (train.cij(wj, wk), train.kij(wj, wk));
            if cww == 0.0 && kww == 0.0 {
                continue;
            }
            r -= cww * ws.bv[a2] + kww * ws.bw[a2];
            for b in 0..na {
                ws.mat[row * ns + nq + b] += cww * vv(a2, b) + kww * pw[a2 * na + b];
            }
        }
        ws.rhs[row] = r;
    }
    if ns > 0 {
        let lu = DenseLu::new(ns, std::mem::take(&mut ws.mat))
            .map_err(|_| SolverError::Singular("the coupled vehicle–track system is singular".into()))?;
        lu.solve(&mut ws.rhs);
    }
    ws.q.clear();
    ws.q.extend_from_slice(&ws.rhs[..nq]);
    // Track displacements, and contact forces of all wheels (inactive ones on a rigid rail).
    ws.force.clear();
    ws.force.resize(nw, 0.0);
    for (a, &j) in ws.active.iter().enumerate() {
        let f = ws.rhs[nq + a];
        ws.force[j] = f;
        let nb = &points[j].shape.n;
        for (k, c) in ws.columns[j].iter().enumerate() {
            if let Some((_, g)) = c {
                let coef = f * nb[k];
                u[g.start..g.start + g.values.len()].iter_mut().zip(&g.values).for_each(|(x, v)| *x += coef * v);
            }
        }
    }
    for j in 0..nw {
        if !points[j].active {
            let wj = train.w_index(j);
            let mut f = train.fw[j] - hist.wheel_force(j);
            for l in 0..nq {
                let qd = d.a1 * ws.q[l] - hist.hqv[l];
                f -= train.kij(wj, l) * ws.q[l] + train.cij(wj, l) * qd;
            }
            ws.force[j] = f;
        }
    }
    Ok(())
}
