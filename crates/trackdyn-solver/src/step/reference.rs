//! The reference path: each time step assembles the whole coupled vehicle–track system, the
//! Yang & Yau (1997) way, and factors it from scratch with faer's sparse LU.
//!
//! The vehicle's wheel equations are substituted into the track equations of the elements
//! under the wheels (the wheel mass, the suspension springs and dampers and the convective
//! terms become element matrices, non-symmetric with the convective terms), and the body DOFs
//! are kept as unknowns beside the track DOFs. Nothing is reused between steps, no Green's
//! function is truncated and no small system is eliminated: it is the straightforward method
//! that [`crate::step::fast::FastStep`] must reproduce to round-off (the conformance test,
//! `tests/validation/step_conformance.rs`), and the baseline of the benchmark
//! (`scripts/bench.sh`). Each wheel follows the rail surface (the irregularity) like on the
//! fast path; contact springs it does not implement, and its capabilities say so.

use crate::error::SolverError;
use crate::linalg::banded::SymBanded;
use crate::step::{Capabilities, StepInput, StepOut, StepSolver, contact_force};
use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};

/// Wheel kinematics in terms of u over the DOFs of its element, on the rail surface r under
/// it: w = N·u + rw, ẇ = Wv·u − bv, ẅ = Wa·u − ba (bv and ba carry −ṙ and −r̈).
#[derive(Debug, Clone, Copy)]
struct Kinematics {
    wv: [f64; 4],
    wa: [f64; 4],
    bv: f64,
    ba: f64,
    rw: f64,
}

/// The reference path over the effective track matrix Â = K + a₁C + s·a₀M itself.
pub struct ReferenceStep<'a> {
    a_hat: &'a SymBanded,
    out: StepOut,
}

impl<'a> ReferenceStep<'a> {
    /// The reference path over `a_hat`.
    pub fn new(a_hat: &'a SymBanded) -> Self {
        ReferenceStep { a_hat, out: StepOut::default() }
    }
}

type Triplets = Vec<Triplet<usize, usize, f64>>;

fn kinematics(input: &StepInput<'_>, active: &[usize]) -> Vec<Kinematics> {
    let (d, hist) = (input.d, &input.hist);
    let vc = d.v_conv;
    active
        .iter()
        .map(|&j| {
            let p = &input.points[j];
            let s = &p.shape;
            let dot = |row: &[f64; 4], v: &[f64]| (0..4).map(|k| row[k] * v[p.dofs[k]]).sum::<f64>();
            let wv: [f64; 4] = std::array::from_fn(|k| d.a1 * s.n[k] + vc * s.dn[k]);
            let wa: [f64; 4] = std::array::from_fn(|k| d.a0 * s.n[k] + 2.0 * vc * d.a1 * s.dn[k] + vc * vc * s.ddn[k]);
            let r = input.surface(j);
            let bv = dot(&s.n, hist.hv) - r.rd;
            let ba = dot(&s.n, hist.ha) + 2.0 * vc * dot(&s.dn, hist.hv) - r.rdd;
            Kinematics { wv, wa, bv, ba, rw: r.r }
        })
        .collect()
}

/// The contact force of wheel j in the unknowns:
/// F_j = fw_j − s·m_j ẅ_j − e_j − Σ_l (K_jl q_l + C_jl q̇_l) − Σ_k (K_jk w_k + C_jk ẇ_k)
/// (s = 1/(1 − α) and e_j the HHT-α history; s = 1, e_j = 0 for average acceleration),
/// with q̇ = a₁q − h_qv and w_k, ẇ_k, ẅ_j on the rail surface ([`Kinematics`]). The track rows
/// get + Nⱼᵀ·(m_j ẅ_j + … ) on the left and
/// Nⱼᵀ·(fw_j + m_j ba_j + Σ C_jl h_qv,l + Σ (C_jk bv_k − K_jk rw_k)) on the right.
fn wheel_rows(
    input: &StepInput<'_>,
    n: usize,
    active: &[usize],
    kin: &[Kinematics],
    t: &mut Triplets,
    rhs: &mut [f64],
) {
    let (train, points, d, hist) = (input.train, input.points, input.d, &input.hist);
    for (a, &j) in active.iter().enumerate() {
        let p = &points[j];
        let nj = &p.shape.n;
        let wj = train.w_index(j);
        let Kinematics { wa, ba, .. } = kin[a];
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
            let Kinematics { wv, bv, rw, .. } = kin[a2];
            for m in 0..4 {
                over_u.push((pk.dofs[m], kjk * pk.shape.n[m] + cjk * wv[m]));
            }
            r += cjk * bv;
            r -= kjk * rw;
        }
        for l in 0..train.nq {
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
}

/// Body rows: (K_qq + a₁C_qq + s·a₀M_qq) q + Σ_j (K_qj N_j·u + C_qj Wv_j·u)
/// = r_q + Σ_j (C_qj bv_j − K_qj rw_j).
fn body_rows(input: &StepInput<'_>, n: usize, active: &[usize], kin: &[Kinematics], t: &mut Triplets, rhs: &mut [f64]) {
    let (train, d) = (input.train, input.d);
    for i in 0..train.nq {
        for l in 0..train.nq {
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
            let p = &input.points[j];
            let Kinematics { wv, bv, rw, .. } = kin[a];
            for m in 0..4 {
                t.push(Triplet::new(n + i, p.dofs[m], k * p.shape.n[m] + c * wv[m]));
            }
            rhs[n + i] += c * bv;
            rhs[n + i] -= k * rw;
        }
    }
}

impl ReferenceStep<'_> {
    /// The triplets of Â.
    fn track_triplets(&self, extra: usize) -> Triplets {
        let (n, b) = (self.a_hat.n(), self.a_hat.bandwidth());
        let mut t: Triplets = Vec::with_capacity(n * (2 * b + 1) + extra);
        for i in 0..n {
            for j in i.saturating_sub(b)..(i + b + 1).min(n) {
                let v = self.a_hat.get(i, j);
                if v != 0.0 {
                    t.push(Triplet::new(i, j, v));
                }
            }
        }
        t
    }

    /// Contact forces from the solved state.
    fn forces(&mut self, input: &StepInput<'_>, active: &[usize], kin: &[Kinematics], u: &[f64]) {
        let (train, points, d) = (input.train, input.points, input.d);
        let wdot = |a: usize| {
            let Kinematics { wv, bv, .. } = kin[a];
            let p = &points[active[a]];
            (0..4).map(|m| wv[m] * u[p.dofs[m]]).sum::<f64>() - bv
        };
        let wpos = |a: usize| {
            let p = &points[active[a]];
            (0..4).map(|m| p.shape.n[m] * u[p.dofs[m]]).sum::<f64>() + kin[a].rw
        };
        self.out.force.clear();
        for j in 0..train.nw {
            let wj = train.w_index(j);
            let rail = active.iter().position(|&k| k == j).map(|a| {
                let Kinematics { wa, ba, .. } = kin[a];
                let p = &points[j];
                let acc = (0..4).map(|m| wa[m] * u[p.dofs[m]]).sum::<f64>() - ba;
                let inertia = train.mw[j] * d.inertia * acc;
                let coupled = active.iter().enumerate().map(move |(a2, &k)| {
                    let wk = train.w_index(k);
                    train.kij(wj, wk) * wpos(a2) + train.cij(wj, wk) * wdot(a2)
                });
                std::iter::once(inertia).chain(coupled)
            });
            let f = contact_force(input, &self.out.q, j, rail.into_iter().flatten());
            self.out.force.push(f);
        }
    }
}

impl StepSolver for ReferenceStep<'_> {
    /// The wheels are assembled into the track elements as rigid contacts: no contact springs.
    const CAPABILITIES: Capabilities =
        Capabilities { name: "reference path", contact_springs: false, rail_surface: true };

    fn solve(&mut self, input: &StepInput<'_>, u: &mut [f64]) -> Result<(), SolverError> {
        let train = input.train;
        let (n, nq, nw) = (self.a_hat.n(), train.nq, train.nw);
        let dim = n + nq;
        let mut t = self.track_triplets(64 * nw + nq * nq);
        let mut rhs = vec![0.0; dim];
        rhs[..n].copy_from_slice(u);
        rhs[n..].copy_from_slice(input.rq);
        let active: Vec<usize> = (0..nw).filter(|&j| input.points[j].active).collect();
        let kin = kinematics(input, &active);
        wheel_rows(input, n, &active, &kin, &mut t, &mut rhs);
        body_rows(input, n, &active, &kin, &mut t, &mut rhs);
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(dim, dim, &t)
            .map_err(|e| SolverError::Singular(format!("reference path: cannot assemble the coupled matrix: {e:?}")))?;
        let lu = mat.sp_lu().map_err(|e| SolverError::Singular(format!("reference path: sparse LU failed: {e:?}")))?;
        let x = lu.solve(Mat::from_fn(dim, 1, |i, _| rhs[i]));
        for i in 0..n {
            u[i] = x[(i, 0)];
        }
        self.out.q.clear();
        self.out.q.extend((0..nq).map(|l| x[(n + l, 0)]));
        self.forces(input, &active, &kin, u);
        Ok(())
    }

    fn out(&self) -> &StepOut {
        &self.out
    }
}
