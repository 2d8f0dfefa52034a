//! LU with partial pivoting for the small dense systems of the wheel–vehicle coupling
//! (a few to a few hundred unknowns per time step). faer's dense LU is the reference it is
//! tested against; for systems this small the hand-written loop avoids faer's per-call
//! workspace set-up, which would dominate a time step.

/// An LU factorisation with row pivoting of a dense row-major matrix, equilibrated first.
///
/// The coupled systems mix units (body inertias a₀·J of 1e15 N·m beside contact-force
/// coefficients of 1), so the matrix is scaled to unit row and column maxima before the
/// elimination, A' = R·A·C: pivoting and the singularity test are then relative to each
/// row's and column's own size, not to the largest entry of the whole matrix.
#[derive(Debug, Clone)]
pub struct DenseLu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
    row: Vec<f64>,
    col: Vec<f64>,
}

/// The matrix is singular to working precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singular;

impl DenseLu {
    /// Factorise the row-major n×n matrix `a`.
    pub fn new(n: usize, mut a: Vec<f64>) -> Result<Self, Singular> {
        assert_eq!(a.len(), n * n);
        let mut piv = vec![0; n];
        let inv_max = |m: f64| if m > 0.0 && m.is_finite() { 1.0 / m } else { 1.0 };
        let row: Vec<f64> =
            (0..n).map(|i| inv_max(a[i * n..(i + 1) * n].iter().fold(0.0f64, |m, v| m.max(v.abs())))).collect();
        for i in 0..n {
            a[i * n..(i + 1) * n].iter_mut().for_each(|v| *v *= row[i]);
        }
        let col: Vec<f64> = (0..n).map(|j| inv_max((0..n).fold(0.0f64, |m, i| m.max(a[i * n + j].abs())))).collect();
        for i in 0..n {
            a[i * n..(i + 1) * n].iter_mut().zip(&col).for_each(|(v, c)| *v *= c);
        }
        // Entries are now at most 1 with a 1 in every row and column.
        let scale = 1.0;
        for k in 0..n {
            let (mut p, mut best) = (k, a[k * n + k].abs());
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 1e-300_f64.max(1e-15 * scale)) {
                return Err(Singular);
            }
            piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let f = a[i * n + k] * inv;
                if f != 0.0 {
                    a[i * n + k] = f;
                    for j in k + 1..n {
                        a[i * n + j] -= f * a[k * n + j];
                    }
                } else {
                    a[i * n + k] = 0.0;
                }
            }
        }
        Ok(DenseLu { n, a, piv, row, col })
    }

    /// Solve A·x = b in place.
    pub fn solve(&self, b: &mut [f64]) {
        let (n, a) = (self.n, &self.a);
        b.iter_mut().zip(&self.row).for_each(|(v, r)| *v *= r);
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 0..n {
            let mut s = b[i];
            for j in 0..i {
                s -= a[i * n + j] * b[j];
            }
            b[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s -= a[i * n + j] * b[j];
            }
            b[i] = s / a[i * n + i];
        }
        b.iter_mut().zip(&self.col).for_each(|(v, c)| *v *= c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    #[test]
    fn matches_faer_partial_pivot_lu() {
        let n = 9;
        let f = |i: usize, j: usize| ((i * 31 + j * 17) % 13) as f64 - 6.0 + if i == j { 0.5 } else { 0.0 };
        let a: Vec<f64> = (0..n * n).map(|e| f(e / n, e % n)).collect();
        let lu = DenseLu::new(n, a).unwrap();
        let mut x: Vec<f64> = (0..n).map(|i| i as f64 + 1.0).collect();
        let rhs = Mat::from_fn(n, 1, |i, _| i as f64 + 1.0);
        lu.solve(&mut x);
        let xr = Mat::from_fn(n, n, f).partial_piv_lu().solve(&rhs);
        for i in 0..n {
            assert!((x[i] - xr[(i, 0)]).abs() < 1e-11 * xr[(i, 0)].abs().max(1.0));
        }
    }

    /// Rows and columns of very different size (a body inertia term of 1e15 beside contact-force
    /// coefficients of 1) are solved to round-off, not declared singular.
    #[test]
    fn badly_scaled_system_is_solved() {
        let a = vec![3.3e15, 2.0e6, 0.0, 4.0e6, 1.0, 0.5, 0.0, 0.25, 2.0e-3];
        let lu = DenseLu::new(3, a.clone()).unwrap();
        let x = [1.0e-9, 2.0, -3.0];
        let mut b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum()).collect();
        lu.solve(&mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-12 * x[i].abs(), "{i}: {} vs {}", b[i], x[i]);
        }
    }

    #[test]
    fn singular_is_detected() {
        assert_eq!(DenseLu::new(2, vec![1.0, 2.0, 2.0, 4.0]).unwrap_err(), Singular);
    }
}
