//! Symmetric banded matrices and their LDLᵀ factorisation.
//!
//! The track's DOFs are numbered along x, so its matrices are banded with a half-bandwidth
//! of a few DOFs. faer 0.24 has no banded solver, and one forward/back substitution of a
//! banded factor is the whole cost of a time step, so this small kernel is hand-written; it
//! is tested against faer's dense solve (below) and benchmarked against faer's sparse
//! Cholesky (`cargo bench -p trackdyn-solver`).
//!
//! Besides the full solve, [`BandedLdlt::solve_local`] computes A⁻¹b for a right-hand side
//! with a few adjacent nonzeros, and stops where the solution has decayed below a relative
//! tolerance: the track's dynamic Green's function decays exponentially away from the load,
//! so the columns the moving contact needs cost only their support.

use crate::error::SolverError;

/// A symmetric matrix of order `n` with half-bandwidth `b`, lower band stored by rows:
/// `data[i*(b+1) + k]` = A\[i\]\[i−k\] for k = 0..=b.
#[derive(Debug, Clone, PartialEq)]
pub struct SymBanded {
    n: usize,
    b: usize,
    data: Vec<f64>,
}

impl SymBanded {
    /// A zero matrix.
    pub fn zeros(n: usize, b: usize) -> Self {
        SymBanded { n, b, data: vec![0.0; n * (b + 1)] }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Half-bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.b
    }

    /// A\[i\]\[j\] (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.b { 0.0 } else { self.data[i * (self.b + 1) + (i - j)] }
    }

    /// A\[i\]\[j\] += v (and A\[j\]\[i\], by symmetry).
    ///
    /// # Panics
    /// If (i, j) is outside the band: the DOF numbering guarantees it never is.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        assert!(i - j <= self.b, "entry ({i}, {j}) outside half-bandwidth {}", self.b);
        self.data[i * (self.b + 1) + (i - j)] += v;
    }

    /// Zero row and column `i` and put `diag` on the diagonal (a fixed DOF).
    pub fn fix(&mut self, i: usize, diag: f64) {
        let b = self.b;
        for k in 0..=b.min(i) {
            self.data[i * (b + 1) + k] = 0.0;
        }
        for r in i + 1..(i + b + 1).min(self.n) {
            self.data[r * (b + 1) + (r - i)] = 0.0;
        }
        self.data[i * (b + 1)] = diag;
    }

    /// self·ca + other·cb, entrywise (same shape).
    pub fn combine(&self, ca: f64, other: &SymBanded, cb: f64) -> SymBanded {
        assert_eq!((self.n, self.b), (other.n, other.b));
        let data = self.data.iter().zip(&other.data).map(|(a, b)| ca * a + cb * b).collect();
        SymBanded { n: self.n, b: self.b, data }
    }

    /// The same matrix with both triangles stored by rows, structural zeros dropped, for fast
    /// products: the band is as wide as the widest element (rail and slab DOFs interleaved),
    /// while a row of the mass matrix couples only the DOFs of one beam, and the damping of a
    /// track without pad or foundation damping lives in the end elements alone.
    pub fn to_sparse(&self) -> SparseRows {
        let (n, b) = (self.n, self.b);
        let mut sp = SparseRows { n, classes: vec![], empty: vec![] };
        let mut row: Vec<(usize, f64)> = Vec::with_capacity(2 * b + 1);
        for i in 0..n {
            row.clear();
            row.extend((i.saturating_sub(b)..(i + b + 1).min(n)).map(|j| (j, self.get(i, j))).filter(|e| e.1 != 0.0));
            if row.is_empty() {
                sp.empty.push(i);
                continue;
            }
            let class = match sp.classes.iter().position(|c| c.len == row.len()) {
                Some(k) => &mut sp.classes[k],
                None => {
                    sp.classes.push(RowClass { len: row.len(), rows: vec![], cols: vec![], vals: vec![] });
                    sp.classes.last_mut().expect("just pushed")
                }
            };
            class.rows.push(i);
            class.cols.extend(row.iter().map(|e| e.0));
            class.vals.extend(row.iter().map(|e| e.1));
        }
        sp.classes.sort_by_key(|c| c.len);
        sp
    }

    /// y += A·x.
    pub fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let row = &self.data[i * (b + 1)..(i + 1) * (b + 1)];
            let mut s = row[0] * x[i];
            let xi = x[i];
            for k in 1..=b.min(i) {
                let a = row[k];
                s += a * x[i - k];
                y[i - k] += a * xi;
            }
            y[i] += s;
        }
    }

    /// Quadratic form xᵀAx.
    pub fn quadratic(&self, x: &[f64]) -> f64 {
        let mut y = vec![0.0; self.n];
        self.mul_add(x, &mut y);
        x.iter().zip(&y).map(|(a, b)| a * b).sum()
    }

    /// LDLᵀ factorisation (no pivoting: the matrix must be symmetric positive definite).
    pub fn ldlt(&self) -> Result<BandedLdlt, SolverError> {
        let (n, b) = (self.n, self.b);
        let w = b + 1;
        // l[i*w + k] = L[i][i−k] for k >= 1; d[i] = D[i].
        let mut l = vec![0.0; n * w];
        let mut d = vec![0.0; n];
        let mut tmp = vec![0.0; w]; // tmp[k] = L[i][i−k]·D[i−k]
        for i in 0..n {
            let kmax = b.min(i);
            // Off-diagonal entries L[i][j], j = i−kmax .. i−1, left to right.
            for k in (1..=kmax).rev() {
                let j = i - k;
                let mut s = self.data[i * w + k];
                // Σ_p L[i][p]·D[p]·L[j][p], p from max(i−b, j−b) to j−1 = i−b .. j−1.
                for kk in (k + 1)..=kmax {
                    // p = i − kk; L[j][p] = l[j*w + (j − p)] = l[j*w + kk − k]
                    s -= tmp[kk] * l[j * w + (kk - k)];
                }
                let lij = s / d[j];
                l[i * w + k] = lij;
                tmp[k] = lij * d[j];
            }
            let mut s = self.data[i * w];
            for k in 1..=kmax {
                s -= tmp[k] * l[i * w + k];
            }
            // A pivot that lost all but 14 digits of its diagonal entry signals a mechanism.
            if !(s > 1e-14 * self.data[i * w]) || !s.is_finite() {
                return Err(SolverError::Singular(format!(
                    "the track matrix is singular or not positive definite at DOF {i} (pivot {s:e}): \
                     is the track supported (ends, pads, foundation)?"
                )));
            }
            d[i] = s;
        }
        // Transposed copy for the backward pass: lt[j*w + k] = L[j+k][j].
        let mut lt = vec![0.0; n * w];
        for i in 0..n {
            for k in 1..=b.min(i) {
                lt[(i - k) * w + k] = l[i * w + k];
            }
        }
        let dinv = d.iter().map(|v| 1.0 / v).collect();
        Ok(BandedLdlt { n, b, l, lt, dinv })
    }
}

/// A square matrix of order `n` stored by its nonempty rows, grouped by their number of
/// entries: the rows of a row class hold `len` entries each, in ascending columns. A row's
/// product is its entries' products summed left to right from −0.0 (as `Iterator::sum`), and the
/// rows are independent, so the order of the classes changes no bit of a product. Rows of one
/// length let the lane kernels take two rows at a time with no branch on a row's length (the
/// report track's mass matrix has 72 rows of 4 entries, 944 of 5 and 1196 of 6).
#[derive(Debug, Clone, PartialEq)]
pub struct SparseRows {
    pub(crate) n: usize,
    /// The nonempty rows, by length, shortest first.
    pub(crate) classes: Vec<RowClass>,
    /// The rows without entries, ascending.
    pub(crate) empty: Vec<usize>,
}

/// The rows of a [`SparseRows`] with `len` entries each: row `rows[k]` holds the entries
/// `vals[k·len..(k + 1)·len]` in the columns `cols[..]`, ascending.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RowClass {
    pub(crate) len: usize,
    pub(crate) rows: Vec<usize>,
    pub(crate) cols: Vec<usize>,
    pub(crate) vals: Vec<f64>,
}

impl SparseRows {
    /// Stored (nonzero) entries.
    pub fn nnz(&self) -> usize {
        self.classes.iter().map(|c| c.vals.len()).sum()
    }

    /// The columns that hold an entry in some row, ascending.
    pub fn columns(&self) -> Vec<usize> {
        let mut cols: Vec<usize> = self.classes.iter().flat_map(|c| c.cols.iter().copied()).collect();
        cols.sort_unstable();
        cols.dedup();
        cols
    }

    /// y = A·x (overwrites y).
    ///
    /// # Panics
    /// If `x` or `y` is shorter than the order.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        assert!(x.len() >= self.n && y.len() >= self.n, "mul: vectors shorter than the order {}", self.n);
        y[..self.n].fill(0.0);
        self.mul_add(x, y);
    }

    /// y += A·x.
    ///
    /// # Panics
    /// If `x` or `y` is shorter than the order.
    pub fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        assert!(x.len() >= self.n && y.len() >= self.n, "mul_add: vectors shorter than the order {}", self.n);
        for c in &self.classes {
            let entries = c.cols.chunks_exact(c.len).zip(c.vals.chunks_exact(c.len));
            for (&i, (cols, vals)) in c.rows.iter().zip(entries) {
                let s: f64 = cols.iter().zip(vals).map(|(&j, &a)| a * x[j]).sum();
                y[i] += s;
            }
        }
    }
}

/// The LDLᵀ factor of a [`SymBanded`] matrix.
#[derive(Debug, Clone)]
pub struct BandedLdlt {
    pub(crate) n: usize,
    pub(crate) b: usize,
    pub(crate) l: Vec<f64>,
    pub(crate) lt: Vec<f64>,
    pub(crate) dinv: Vec<f64>,
}

/// A vector that is zero outside `start .. start + values.len()`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LocalVector {
    /// Index of the first stored entry.
    pub start: usize,
    /// The entries from `start` on.
    pub values: Vec<f64>,
}

impl LocalVector {
    /// Entry `i` (zero outside the support).
    pub fn get(&self, i: usize) -> f64 {
        if i >= self.start { self.values.get(i - self.start).copied().unwrap_or(0.0) } else { 0.0 }
    }
}

impl BandedLdlt {
    /// Order of the factored matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solve A·x = rhs in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, w) = (self.n, self.b + 1);
        let b = self.b;
        assert_eq!(x.len(), n, "solve: vector of length {} for order {n}", x.len());
        // Forward: L y = rhs. The first b rows have short bands.
        for i in 0..b.min(n) {
            let row = &self.l[i * w..(i + 1) * w];
            let mut s = x[i];
            for k in (1..=i).rev() {
                s -= row[k] * x[i - k];
            }
            x[i] = s;
        }
        // D z = y, then Lᵀ x = z; the last b rows have short bands.
        let tail = n.saturating_sub(b);
        macro_rules! fixed {
            ($($bb:literal),*) => {
                match b {
                    $($bb => interior_solve::<$bb, { $bb + 1 }>(self, x),)*
                    _ => interior_solve_any(self, x),
                }
            };
        }
        if n > b {
            fixed!(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
        } else {
            self.back_short_rows(x, tail);
        }
    }

    /// D z = y, Lᵀ x = z for the rows `from..n` (backwards), whose bands are cut short by the
    /// end of the matrix.
    fn back_short_rows(&self, x: &mut [f64], from: usize) {
        let (n, w) = (self.n, self.b + 1);
        for i in (from..n).rev() {
            let col = &self.lt[i * w..(i + 1) * w];
            let mut s = x[i] * self.dinv[i];
            for k in (1..=n - 1 - i).rev() {
                s -= col[k] * x[i + k];
            }
            x[i] = s;
        }
    }

    /// Solve A·x = r for r zero outside `first .. first + r.len()`, returning x where it is
    /// above `rel_tol` times its largest entry (zero is returned beyond). The passes stop once
    /// `b` consecutive entries beyond the support are all below the tolerance, which for a
    /// matrix whose inverse decays away from the diagonal changes the result by less than
    /// `rel_tol` relative. `rel_tol` = 0 gives the full solve. Each row's terms are
    /// subtracted from the farthest to the nearest, as in the full solve, so that the entry
    /// just computed enters last.
    pub fn solve_local(&self, first: usize, r: &[f64], rel_tol: f64) -> LocalVector {
        let (n, w, b) = (self.n, self.b + 1, self.b);
        let last = first + r.len(); // exclusive
        // Forward pass from `first`: y = L⁻¹ r, zero before `first`.
        let mut y: Vec<f64> = Vec::with_capacity(64);
        let mut ymax = 0.0f64;
        let mut quiet = 0usize;
        let mut i = first;
        while i < n {
            let row = &self.l[i * w..(i + 1) * w];
            let mut s = if i < last { r[i - first] } else { 0.0 };
            for k in (1..=b.min(i - first)).rev() {
                s -= row[k] * y[i - k - first];
            }
            y.push(s);
            ymax = ymax.max(s.abs());
            i += 1;
            if i > last {
                if s.abs() <= rel_tol * ymax {
                    quiet += 1
                } else {
                    quiet = 0
                }
                if quiet >= b.max(1) && rel_tol > 0.0 {
                    break;
                }
            }
        }
        let end = i; // exclusive: y is zero from here on
        // Scale by D⁻¹, then backward pass x = L⁻ᵀ z from `end − 1` down.
        let mut x = vec![0.0; end - first];
        let mut below: Vec<f64> = Vec::new(); // entries below `first`, in reverse order
        let mut xmax = 0.0f64;
        for i in (first..end).rev() {
            let col = &self.lt[i * w..(i + 1) * w];
            let mut s = y[i - first] * self.dinv[i];
            for k in (1..=b.min(end - 1 - i)).rev() {
                s -= col[k] * x[i + k - first];
            }
            x[i - first] = s;
            xmax = xmax.max(s.abs());
        }
        // Below the support the right-hand side is zero; continue while the solution matters.
        let mut quiet = 0usize;
        let mut i = first;
        while i > 0 {
            i -= 1;
            let col = &self.lt[i * w..(i + 1) * w];
            let mut s = 0.0;
            for k in (1..=b.min(n - 1 - i)).rev() {
                let j = i + k;
                let xj = if j >= first { if j < end { x[j - first] } else { 0.0 } } else { below[first - 1 - j] };
                s -= col[k] * xj;
            }
            below.push(s);
            if s.abs() <= rel_tol * xmax {
                quiet += 1
            } else {
                quiet = 0
            }
            if quiet >= b.max(1) && rel_tol > 0.0 {
                break;
            }
        }
        let start = first - below.len();
        let mut values = Vec::with_capacity(below.len() + x.len());
        values.extend(below.iter().rev());
        values.extend_from_slice(&x);
        LocalVector { start, values }
    }
}

/// The interior forward rows and the whole backward pass of [`BandedLdlt::solve_in_place`]
/// (n > B) with the bandwidth known at compile time. Each row's terms are subtracted from the
/// farthest to the nearest, as in [`interior_solve_any`]; the two entries computed last are
/// carried in registers, so that the chain from row to row (one multiply and one subtraction)
/// does not wait for a store to be read back (read from memory, they made the substitution
/// of the report's operator take about twice as long).
fn interior_solve<const B: usize, const W: usize>(f: &BandedLdlt, x: &mut [f64]) {
    let n = f.n;
    let (mut y2, mut y1) = (if B >= 2 { x[B - 2] } else { 0.0 }, x[B - 1]);
    for i in B..n {
        let row: &[f64; W] = f.l[i * W..(i + 1) * W].try_into().expect("row width");
        let xs: &[f64; B] = x[i - B..i].try_into().expect("window");
        let mut s = x[i];
        for k in (3..W).rev() {
            s -= row[k] * xs[B - k];
        }
        if B >= 2 {
            s -= row[2] * y2;
        }
        s -= row[1] * y1;
        x[i] = s;
        (y2, y1) = (y1, s);
    }
    let tail = n - B;
    f.back_short_rows(x, tail);
    let (mut y2, mut y1) = (if B >= 2 { x[tail + 1] } else { 0.0 }, x[tail]);
    for i in (0..tail).rev() {
        let col: &[f64; W] = f.lt[i * W..(i + 1) * W].try_into().expect("row width");
        let (head, rest) = x.split_at_mut(i + 1);
        let xs: &[f64; B] = rest[..B].try_into().expect("window");
        let mut s = head[i] * f.dinv[i];
        for k in (3..W).rev() {
            s -= col[k] * xs[k - 1];
        }
        if B >= 2 {
            s -= col[2] * y2;
        }
        s -= col[1] * y1;
        head[i] = s;
        (y2, y1) = (y1, s);
    }
}

/// [`interior_solve`] for a bandwidth not specialised at compile time: the same operations in
/// the same order.
fn interior_solve_any(f: &BandedLdlt, x: &mut [f64]) {
    let (n, b, w) = (f.n, f.b, f.b + 1);
    for i in b..n {
        let row = &f.l[i * w..(i + 1) * w];
        let mut s = x[i];
        for k in (2..=b).rev() {
            s -= row[k] * x[i - k];
        }
        x[i] = s - row[1] * x[i - 1];
    }
    let tail = n - b;
    for i in (0..n).rev() {
        let col = &f.lt[i * w..(i + 1) * w];
        let mut s = x[i] * f.dinv[i];
        let kmax = if i >= tail { n - 1 - i } else { b };
        for k in (2..=kmax).rev() {
            s -= col[k] * x[i + k];
        }
        if kmax >= 1 {
            s -= col[1] * x[i + 1];
        }
        x[i] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    /// A banded SPD test matrix resembling a beam on springs: diagonally weighted, band 5.
    fn test_matrix(n: usize, b: usize) -> SymBanded {
        let mut a = SymBanded::zeros(n, b);
        for i in 0..n {
            a.add(i, i, 10.0 + (i % 3) as f64);
            for k in 1..=b.min(i) {
                a.add(i, i - k, -1.0 / (1.0 + k as f64) + 0.1 * ((i * 7 + k) % 5) as f64 / 5.0);
            }
        }
        a
    }

    fn dense(a: &SymBanded) -> Mat<f64> {
        Mat::from_fn(a.n(), a.n(), |i, j| a.get(i, j))
    }

    #[test]
    fn ldlt_solve_matches_faer_dense() {
        let (n, b) = (60, 5);
        let a = test_matrix(n, b);
        let f = a.ldlt().unwrap();
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        let dm = dense(&a);
        let r = Mat::from_fn(n, 1, |i, _| rhs[i]);
        let xr = dm.partial_piv_lu().solve(&r);
        for i in 0..n {
            assert!((x[i] - xr[(i, 0)]).abs() < 1e-13, "{i}: {} vs {}", x[i], xr[(i, 0)]);
        }
    }

    #[test]
    fn row_storage_product_matches_dense() {
        for n in [3, 7, 40] {
            let a = test_matrix(n, 5);
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
            let mut y = vec![0.0; n];
            a.to_sparse().mul(&x, &mut y);
            let dm = dense(&a);
            for i in 0..n {
                let r: f64 = (0..n).map(|j| dm[(i, j)] * x[j]).sum();
                assert!((y[i] - r).abs() < 1e-12, "n={n} i={i}");
            }
        }
    }

    /// The sparse product and the substitution kernels specialised per bandwidth (1..=16) and
    /// the generic fallback (17 here) agree with a dense reference.
    #[test]
    fn every_bandwidth_matches_dense() {
        for b in [1, 2, 3, 7, 9, 16, 17] {
            let n = 5 * b + 7;
            let a = test_matrix(n, b);
            let dm = dense(&a);
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.31).sin() + 0.2).collect();
            let z: Vec<f64> = (0..n).map(|i| (i as f64 * 0.13).cos()).collect();
            let rows = a.to_sparse();
            let mut y = vec![0.0; n];
            rows.mul(&x, &mut y);
            rows.mul_add(&z, &mut y);
            for i in 0..n {
                let r: f64 = (0..n).map(|j| dm[(i, j)] * (x[j] + z[j])).sum();
                assert!((y[i] - r).abs() < 1e-11, "b={b} i={i}: {} vs {r}", y[i]);
            }
            let f = a.ldlt().unwrap();
            let mut s = x.clone();
            f.solve_in_place(&mut s);
            let xr = dm.partial_piv_lu().solve(Mat::from_fn(n, 1, |i, _| x[i]));
            for i in 0..n {
                assert!((s[i] - xr[(i, 0)]).abs() < 1e-12, "b={b} i={i}");
            }
        }
    }

    /// Structural zeros inside the band are not stored, and rows without entries give zero.
    #[test]
    fn sparse_rows_drop_zeros() {
        let mut a = SymBanded::zeros(6, 3);
        a.add(1, 1, 2.0);
        a.add(4, 1, -1.0);
        let sp = a.to_sparse();
        assert_eq!(sp.nnz(), 3);
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mut y = [9.0; 6];
        sp.mul(&x, &mut y);
        assert_eq!(y, [0.0, 4.0 - 5.0, 0.0, 0.0, -2.0, 0.0]);
    }

    #[test]
    fn small_matrices_solve() {
        for n in [1, 2, 5, 6, 11] {
            let a = test_matrix(n, 5);
            let f = a.ldlt().unwrap();
            let rhs: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            let mut x = rhs.clone();
            f.solve_in_place(&mut x);
            let mut back = vec![0.0; n];
            a.mul_add(&x, &mut back);
            for i in 0..n {
                assert!((back[i] - rhs[i]).abs() < 1e-12, "n={n}");
            }
        }
    }

    #[test]
    fn mul_add_matches_dense() {
        let a = test_matrix(20, 3);
        let x: Vec<f64> = (0..20).map(|i| i as f64 - 4.5).collect();
        let mut y = vec![0.0; 20];
        a.mul_add(&x, &mut y);
        let dm = dense(&a);
        for i in 0..20 {
            let r: f64 = (0..20).map(|j| dm[(i, j)] * x[j]).sum();
            assert!((y[i] - r).abs() < 1e-12);
        }
    }

    /// The truncated local solve agrees with the full solve to far below round-off of the
    /// solution's scale, and its support is much shorter than the matrix.
    #[test]
    fn local_solve_matches_full_solve() {
        let (n, b) = (400, 5);
        let a = test_matrix(n, b);
        let f = a.ldlt().unwrap();
        let first = 200;
        let r = [1.0, -0.5, 0.25, 2.0];
        let mut full = vec![0.0; n];
        full[first..first + 4].copy_from_slice(&r);
        f.solve_in_place(&mut full);
        let loc = f.solve_local(first, &r, 1e-17);
        let xmax = full.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            assert!((loc.get(i) - full[i]).abs() <= 1e-15 * xmax, "{i}");
        }
        assert!(loc.values.len() < n / 2, "support {}", loc.values.len());
        let exact = f.solve_local(first, &r, 0.0);
        assert_eq!(exact.start, 0);
        for i in 0..n {
            assert!((exact.get(i) - full[i]).abs() <= 1e-15 * xmax);
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let mut a = SymBanded::zeros(3, 1);
        a.add(0, 0, 1.0);
        a.add(1, 1, 1.0);
        a.add(1, 0, 1.0);
        assert!(matches!(a.ldlt(), Err(SolverError::Singular(_))));
    }
}
