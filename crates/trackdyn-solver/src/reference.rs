//! The reference path: each time step assembles the whole coupled vehicle–track system, the
//! Yang & Yau (1997) way, and factors it from scratch with faer's sparse LU.
//!
//! The vehicle's wheel equations are substituted into the track equations of the elements
//! under the wheels (the wheel mass, the suspension springs and dampers and the convective
//! terms become element matrices, non-symmetric with the convective terms), and the body DOFs
//! are kept as unknowns beside the track DOFs. Nothing is reused between steps, no Green's
//! function is truncated and no small system is eliminated: it is the straightforward method
//! that [`crate::interaction::solve_step`] must reproduce to round-off (tests/validation/
//! fast_path.rs), and the baseline of the benchmark (`scripts/bench.sh`).

use crate::SolverError;
use crate::banded::SymBanded;
use crate::interaction::{Discretisation, History};
use crate::track::RailPoint;
use crate::vehicle::TrainSystem;
use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};

/// Results of one reference step besides the track displacements.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct StepOut {
    /// Contact force of each wheel [N] (downward on the rail).
    pub force: Vec<f64>,
    /// Body DOFs.
    pub q: Vec<f64>,
}

/// Solve one coupled step with the same contract as [`crate::interaction::solve_step`], but
/// from the effective track matrix `a_hat` = K + a₁C + a₀M itself. On entry `u` holds the track
/// right-hand side r (no wheel forces), on exit the displacements.
#[allow(clippy::too_many_arguments)]
pub fn solve_step(
    a_hat: &SymBanded,
    train: &TrainSystem,
    points: &[RailPoint],
    d: Discretisation,
    hist: &History<'_>,
    rq: &[f64],
    u: &mut [f64],
    out: &mut StepOut,
) -> Result<(), SolverError> {
    let (n, nq, nw) = (a_hat.n(), train.nq, train.nw);
    let b = a_hat.bandwidth();
    let dim = n + nq;
    let vc = d.v_conv;
    let mut t: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(n * (2 * b + 1) + 64 * nw + nq * nq);
    for i in 0..n {
        for j in i.saturating_sub(b)..(i + b + 1).min(n) {
            let v = a_hat.get(i, j);
            if v != 0.0 {
                t.push(Triplet::new(i, j, v));
            }
        }
    }
    let mut rhs = vec![0.0; dim];
    rhs[..n].copy_from_slice(u);
    rhs[n..].copy_from_slice(rq);
    // Wheel kinematics in terms of u: ẇ = Wv·u − bv, ẅ = Wa·u − ba (element rows).
    let active: Vec<usize> = (0..nw).filter(|&j| points[j].active).collect();
    let kin: Vec<([f64; 4], [f64; 4], f64, f64)> = active
        .iter()
        .map(|&j| {
            let p = &points[j];
            let s = &p.shape;
            let dot = |row: &[f64; 4], v: &[f64]| (0..4).map(|k| row[k] * v[p.dofs[k]]).sum::<f64>();
            let wv: [f64; 4] = std::array::from_fn(|k| d.a1 * s.n[k] + vc * s.dn[k]);
            let wa: [f64; 4] = std::array::from_fn(|k| d.a0 * s.n[k] + 2.0 * vc * d.a1 * s.dn[k] + vc * vc * s.ddn[k]);
            let bv = dot(&s.n, hist.hv);
            let ba = dot(&s.n, hist.ha) + 2.0 * vc * dot(&s.dn, hist.hv);
            (wv, wa, bv, ba)
        })
        .collect();
    // The contact force of wheel j in the unknowns:
    // F_j = fw_j − s·m_j ẅ_j − e_j − Σ_l (K_jl q_l + C_jl q̇_l) − Σ_k (K_jk w_k + C_jk ẇ_k)
    // (s = 1/(1 − α) and e_j the HHT-α history; s = 1, e_j = 0 for average acceleration),
    // with q̇ = a₁q − h_qv. The track rows get + Nⱼᵀ·(m_j ẅ_j + … ) on the left and
    // Nⱼᵀ·(fw_j + m_j ba_j + Σ C_jl h_qv,l + Σ C_jk bv_k) on the right.
    for (a, &j) in active.iter().enumerate() {
        let p = &points[j];
        let nj = &p.shape.n;
        let wj = train.w_index(j);
        let (_, wa, _, ba) = kin[a];
        let mj = train.mw[j] * d.inertia;
        let mut r = train.fw[j] + mj * ba - hist.wheel_force(j);
        // Coefficients of F_j's negative over u (per element DOF of each active wheel k).
        let mut over_u: Vec<(usize, f64)> = Vec::with_capacity(4 * active.len());
        for m in 0..4 {
            over_u.push((p.dofs[m], mj * wa[m]));
        }
        for (a2, &k) in active.iter().enumerate() {
            let wk = train.w_index(k);
            let (kjk, cjk) = (train.kij(wj, wk), train.cij(wj, wk));
            if kjk == 0.0 && cjk == 0.0 {
                continue;
            }
            let pk = &points[k];
            let (wv, _, bv, _) = kin[a2];
            for m in 0..4 {
                over_u.push((pk.dofs[m], kjk * pk.shape.n[m] + cjk * wv[m]));
            }
            r += cjk * bv;
        }
        for l in 0..nq {
            let (kjl, cjl) = (train.kij(wj, l), train.cij(wj, l));
            if kjl == 0.0 && cjl == 0.0 {
                continue;
            }
            for row in 0..4 {
                t.push(Triplet::new(p.dofs[row], n + l, nj[row] * (kjl + d.a1 * cjl)));
            }
            r += cjl * hist.hqv[l];
        }
        for row in 0..4 {
            for &(col, v) in &over_u {
                t.push(Triplet::new(p.dofs[row], col, nj[row] * v));
            }
            rhs[p.dofs[row]] += nj[row] * r;
        }
    }
    // Body rows: (K_qq + a₁C_qq + a₀M_qq) q + Σ_j (K_qj w_j + C_qj ẇ_j) = r_q + Σ_j C_qj bv_j.
    for i in 0..nq {
        for l in 0..nq {
            let m = if i == l { train.mq[i] } else { 0.0 };
            let v = train.kij(i, l) + d.a1 * train.cij(i, l) + d.a0 * d.inertia * m;
            if v != 0.0 {
                t.push(Triplet::new(n + i, n + l, v));
            }
        }
        for (a, &j) in active.iter().enumerate() {
            let wj = train.w_index(j);
            let (k, c) = (train.kij(i, wj), train.cij(i, wj));
            if k == 0.0 && c == 0.0 {
                continue;
            }
            let p = &points[j];
            let (wv, _, bv, _) = kin[a];
            for m in 0..4 {
                t.push(Triplet::new(n + i, p.dofs[m], k * p.shape.n[m] + c * wv[m]));
            }
            rhs[n + i] += c * bv;
        }
    }
    let mat = SparseColMat::<usize, f64>::try_new_from_triplets(dim, dim, &t)
        .map_err(|e| SolverError::Singular(format!("reference path: cannot assemble the coupled matrix: {e:?}")))?;
    let lu = mat.sp_lu().map_err(|e| SolverError::Singular(format!("reference path: sparse LU failed: {e:?}")))?;
    let x = lu.solve(Mat::from_fn(dim, 1, |i, _| rhs[i]));
    for i in 0..n {
        u[i] = x[(i, 0)];
    }
    out.q.clear();
    out.q.extend((0..nq).map(|l| x[(n + l, 0)]));
    // Contact forces from the solved state.
    out.force.clear();
    out.force.resize(nw, 0.0);
    let qd: Vec<f64> = (0..nq).map(|l| d.a1 * out.q[l] - hist.hqv[l]).collect();
    let wdot = |a: usize| {
        let (wv, _, bv, _) = kin[a];
        let p = &points[active[a]];
        (0..4).map(|m| wv[m] * u[p.dofs[m]]).sum::<f64>() - bv
    };
    let wpos = |j: usize| {
        let p = &points[j];
        (0..4).map(|m| p.shape.n[m] * u[p.dofs[m]]).sum::<f64>()
    };
    for j in 0..nw {
        let wj = train.w_index(j);
        let mut f = train.fw[j] - hist.wheel_force(j);
        for l in 0..nq {
            f -= train.kij(wj, l) * out.q[l] + train.cij(wj, l) * qd[l];
        }
        if let Some(a) = active.iter().position(|&k| k == j) {
            let (_, wa, _, ba) = kin[a];
            let p = &points[j];
            let acc = (0..4).map(|m| wa[m] * u[p.dofs[m]]).sum::<f64>() - ba;
            f -= train.mw[j] * d.inertia * acc;
            for (a2, &k) in active.iter().enumerate() {
                let wk = train.w_index(k);
                f -= train.kij(wj, wk) * wpos(k) + train.cij(wj, wk) * wdot(a2);
            }
        }
        out.force[j] = f;
    }
    Ok(())
}
