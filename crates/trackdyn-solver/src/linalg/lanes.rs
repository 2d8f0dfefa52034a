//! Lanes: several right-hand sides that share one operator, advanced in one pass.
//!
//! Runs that share the track operator Â = K + a₁C + a₀M (same track, same time step, same
//! integrator) can share each pass over its banded factor: a [`LaneBlock`] holds one vector
//! per run ("lane"), interleaved by row, so that one SIMD instruction does a row's work for
//! several lanes and the factor is read once for all of them.
//!
//! **Bit-identity.** Each lane of [`BandedLdlt::solve_lanes`] is bitwise equal to
//! [`BandedLdlt::solve_in_place`] of that lane alone, and each lane of
//! [`SparseRows::mul_lanes`] / [`SparseRows::mul_add_lanes`] to [`SparseRows::mul`] /
//! [`SparseRows::mul_add`]: the lane kernels do, per lane, the same IEEE operations in the same
//! order as the scalar kernels (each row's band terms subtracted from the farthest to the
//! nearest, separate multiplies and adds, never a fused multiply-add). A run's results
//! therefore never depend on its batch-mates, nor on the instruction set: every [`SimdLevel`]
//! gives the same bits.
//!
//! **Instruction set.** The level is detected at run time ([`SimdLevel::detect`]) and the
//! kernels are compiled for each level through `pulp`, in safe code: AVX-512 (8 doubles per
//! instruction), AVX2 (4), SSE4.2 (2) or scalar code.
//!
//! Which runs share an operator is the run room's business ([`crate::run::batch`]); the
//! automatic time step is rounded onto a grid so that nearby runs do
//! ([`crate::model::time_step::grid_time_step`]).

use crate::linalg::banded::{BandedLdlt, RowClass, SparseRows};
use pulp::{Simd, WithSimd};

/// An instruction-set level of the lane kernels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimdLevel {
    /// Scalar code, one lane per instruction (every CPU).
    Scalar,
    /// x86-64-v2 (SSE up to 4.2): 2 doubles per instruction.
    Sse,
    /// x86-64-v3 (AVX2, FMA): 4 doubles per instruction.
    Avx2,
    /// x86-64-v4 (AVX-512 F, BW, CD, DQ, VL): 8 doubles per instruction.
    Avx512,
}

impl SimdLevel {
    /// Every level, narrowest first.
    pub const ALL: [SimdLevel; 4] = [SimdLevel::Scalar, SimdLevel::Sse, SimdLevel::Avx2, SimdLevel::Avx512];

    /// The widest level this CPU runs.
    pub fn detect() -> SimdLevel {
        Self::ALL.into_iter().rev().find(|l| l.is_available()).unwrap_or(SimdLevel::Scalar)
    }

    /// The narrowest level this CPU runs that holds `lanes` lanes in one vector, else the
    /// widest: wider vectors would only compute padding. All levels give the same bits.
    pub fn for_lanes(lanes: usize) -> SimdLevel {
        let levels = Self::available();
        let widest = *levels.last().expect("scalar is always available");
        levels.into_iter().find(|l| l.width() >= lanes).unwrap_or(widest)
    }

    /// The levels this CPU runs, narrowest first.
    pub fn available() -> Vec<SimdLevel> {
        Self::ALL.into_iter().filter(|l| l.is_available()).collect()
    }

    /// Whether this CPU runs the level.
    pub fn is_available(self) -> bool {
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        {
            use pulp::x86::{V2, V3, V4};
            match self {
                SimdLevel::Scalar => true,
                SimdLevel::Sse => V2::try_new().is_some(),
                SimdLevel::Avx2 => V3::try_new().is_some(),
                SimdLevel::Avx512 => V4::try_new().is_some(),
            }
        }
        #[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
        {
            self == SimdLevel::Scalar
        }
    }

    /// Doubles per instruction.
    pub fn width(self) -> usize {
        match self {
            SimdLevel::Scalar => 1,
            SimdLevel::Sse => 2,
            SimdLevel::Avx2 => 4,
            SimdLevel::Avx512 => 8,
        }
    }

    /// A short name ("avx512", "avx2", "sse4.2", "scalar").
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Scalar => "scalar",
            SimdLevel::Sse => "sse4.2",
            SimdLevel::Avx2 => "avx2",
            SimdLevel::Avx512 => "avx512",
        }
    }
}

/// Run `op` compiled for the widest level this CPU runs: a plain loop inside
/// `op.with_simd` is then vectorised by the compiler for that level's registers. Elementwise
/// products and sums (never fused: Rust does not contract a·b + c) give the same bits at
/// every level, so this is for speed only.
pub fn widest<Op: WithSimd>(op: Op) -> Op::Output {
    dispatch(SimdLevel::detect(), op)
}

/// Run `op` compiled for `level` (scalar code where the CPU lacks it: every level gives the
/// same bits, and a block's stride is a multiple of every narrower width).
fn dispatch<Op: WithSimd>(level: SimdLevel, op: Op) -> Op::Output {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    {
        use pulp::x86::{V2, V3, V4};
        match level {
            SimdLevel::Avx512 => {
                if let Some(s) = V4::try_new() {
                    return Simd::vectorize(s, op);
                }
            }
            SimdLevel::Avx2 => {
                if let Some(s) = V3::try_new() {
                    return Simd::vectorize(s, op);
                }
            }
            SimdLevel::Sse => {
                if let Some(s) = V2::try_new() {
                    return Simd::vectorize(s, op);
                }
            }
            SimdLevel::Scalar => {}
        }
    }
    #[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
    let _ = level;
    Simd::vectorize(pulp::Scalar::new(), op)
}

/// `lanes` vectors of length `n`, interleaved by row: entry i of lane l is at
/// `data[i·stride + l]`, with `stride` the lane count rounded up to the level's width. The
/// padding lanes are zero on creation and carry no meaning; the kernels compute them along.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneBlock {
    n: usize,
    lanes: usize,
    stride: usize,
    level: SimdLevel,
    data: Vec<f64>,
}

impl LaneBlock {
    /// A zero block at [`SimdLevel::for_lanes`].
    pub fn zeros(n: usize, lanes: usize) -> LaneBlock {
        Self::zeros_at(n, lanes, SimdLevel::for_lanes(lanes)).expect("the chosen level is available")
    }

    /// A zero block whose kernels run at `level`; `None` if this CPU lacks the level.
    pub fn zeros_at(n: usize, lanes: usize, level: SimdLevel) -> Option<LaneBlock> {
        if !level.is_available() {
            return None;
        }
        let stride = lanes.div_ceil(level.width()) * level.width();
        Some(LaneBlock { n, lanes, stride, level, data: vec![0.0; n * stride] })
    }

    /// Length of each vector.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of lanes.
    pub fn lanes(&self) -> usize {
        self.lanes
    }

    /// The level the kernels run at.
    pub fn level(&self) -> SimdLevel {
        self.level
    }

    /// Entry `i` of lane `lane`.
    pub fn get(&self, i: usize, lane: usize) -> f64 {
        assert!(lane < self.lanes, "lane {lane} of {}", self.lanes);
        self.data[i * self.stride + lane]
    }

    /// Set entry `i` of lane `lane`.
    pub fn set(&mut self, i: usize, lane: usize, v: f64) {
        assert!(lane < self.lanes, "lane {lane} of {}", self.lanes);
        self.data[i * self.stride + lane] = v;
    }

    /// Row `i`: entry i of every lane.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.stride..i * self.stride + self.lanes]
    }

    /// Row `i`, mutable.
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.data[i * self.stride..i * self.stride + self.lanes]
    }

    /// Copy `values` (length n) into lane `lane`.
    pub fn set_lane(&mut self, lane: usize, values: &[f64]) {
        assert!(lane < self.lanes && values.len() == self.n, "set_lane: lane {lane}, {} values", values.len());
        for (i, v) in values.iter().enumerate() {
            self.data[i * self.stride + lane] = *v;
        }
    }

    /// Copy lane `lane` into `out` (length n).
    pub fn copy_lane(&self, lane: usize, out: &mut [f64]) {
        assert!(lane < self.lanes && out.len() == self.n, "copy_lane: lane {lane}, {} values", out.len());
        for (i, v) in out.iter_mut().enumerate() {
            *v = self.data[i * self.stride + lane];
        }
    }

    /// Set every lane at once: lane l from `sources[l]` (length n each), eight rows of a lane
    /// at a time, so that the rows a block of eight touches stay in the first-level cache
    /// (at a stride of eight on AVX2 or AVX-512, as 8 × 8 transposes in registers, which also
    /// set the padding lanes past `lanes` to 0; no kernel reads them into a lane's result).
    ///
    /// # Panics
    /// If there is not one source of length n per lane.
    pub fn gather(&mut self, sources: &[&[f64]]) {
        assert!(
            sources.len() == self.lanes && sources.iter().all(|s| s.len() == self.n),
            "gather: {} sources for {} lanes of length {}",
            sources.len(),
            self.lanes,
            self.n
        );
        match self.stride {
            8 if self.isa().is_some_and(|isa| transpose::gather8(isa, &mut self.data, sources)) => {}
            8 => transpose_in::<8>(&mut self.data, sources),
            4 => transpose_in::<4>(&mut self.data, sources),
            2 => transpose_in::<2>(&mut self.data, sources),
            _ => {
                for (l, src) in sources.iter().enumerate() {
                    self.set_lane(l, src);
                }
            }
        }
    }

    /// Copy every lane out at once: lane l into `targets[l]` (length n each), as
    /// [`LaneBlock::gather`] the other way.
    ///
    /// # Panics
    /// If there is not one target of length n per lane.
    pub fn scatter(&self, targets: &mut [&mut [f64]]) {
        assert!(
            targets.len() == self.lanes && targets.iter().all(|t| t.len() == self.n),
            "scatter: {} targets for {} lanes of length {}",
            targets.len(),
            self.lanes,
            self.n
        );
        match self.stride {
            8 if self.isa().is_some_and(|isa| transpose::scatter8(isa, &self.data, targets)) => {}
            8 => transpose_out::<8>(&self.data, targets),
            4 => transpose_out::<4>(&self.data, targets),
            2 => transpose_out::<2>(&self.data, targets),
            _ => {
                for (l, t) in targets.iter_mut().enumerate() {
                    self.copy_lane(l, t);
                }
            }
        }
    }

    /// Lane `lane` as a vector.
    pub fn lane(&self, lane: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.n];
        self.copy_lane(lane, &mut out);
        out
    }

    /// The instruction set of the block's register transposes, if its level has one.
    fn isa(&self) -> Option<transpose::Isa> {
        match self.level {
            SimdLevel::Avx512 => Some(transpose::Isa::Avx512),
            SimdLevel::Avx2 => Some(transpose::Isa::Avx2),
            SimdLevel::Sse | SimdLevel::Scalar => None,
        }
    }

    fn same_shape(&self, other: &LaneBlock) -> bool {
        (self.lanes, self.stride, self.level) == (other.lanes, other.stride, other.level)
    }
}

/// [`LaneBlock::gather`] for a stride of `S` lanes: block by block of eight rows (512 bytes at
/// eight lanes, in the first-level cache while every lane writes into it), each lane's
/// eight values read in sequence.
fn transpose_in<const S: usize>(data: &mut [f64], sources: &[&[f64]]) {
    let (rows, _) = data.as_chunks_mut::<S>();
    let mut blocks = rows.chunks_exact_mut(8);
    for (b, rb) in (&mut blocks).enumerate() {
        for (l, src) in sources.iter().enumerate().take(S) {
            let vals: &[f64; 8] = src[8 * b..8 * b + 8].try_into().expect("eight rows");
            for r in 0..8 {
                rb[r][l] = vals[r];
            }
        }
    }
    let tail = blocks.into_remainder();
    let done = rows_before(sources, tail.len());
    for (r, row) in tail.iter_mut().enumerate() {
        for (l, src) in sources.iter().enumerate().take(S) {
            row[l] = src[done + r];
        }
    }
}

/// [`LaneBlock::scatter`] for a stride of `S` lanes, as [`transpose_in`] the other way.
fn transpose_out<const S: usize>(data: &[f64], targets: &mut [&mut [f64]]) {
    let (rows, _) = data.as_chunks::<S>();
    let mut blocks = rows.chunks_exact(8);
    for (b, rb) in (&mut blocks).enumerate() {
        for (l, t) in targets.iter_mut().enumerate().take(S) {
            let vals: &mut [f64; 8] = (&mut t[8 * b..8 * b + 8]).try_into().expect("eight rows");
            for r in 0..8 {
                vals[r] = rb[r][l];
            }
        }
    }
    let tail = blocks.remainder();
    let done = rows.len() - tail.len();
    for (r, row) in tail.iter().enumerate() {
        for (l, t) in targets.iter_mut().enumerate().take(S) {
            t[done + r] = row[l];
        }
    }
}

/// The rows before a tail of `tail` rows (the sources' common length less the tail).
fn rows_before(sources: &[&[f64]], tail: usize) -> usize {
    sources.first().map_or(0, |s| s.len() - tail)
}

impl BandedLdlt {
    /// Solve A·x = rhs in place for every lane of `x`: each lane is bitwise equal to
    /// [`BandedLdlt::solve_in_place`] of that lane.
    ///
    /// # Panics
    /// If the block's length is not the order of the matrix.
    pub fn solve_lanes(&self, x: &mut LaneBlock) {
        assert_eq!(x.n, self.n, "solve_lanes: vectors of length {} for order {}", x.n, self.n);
        let (level, stride) = (x.level, x.stride);
        dispatch(level, LaneSolve { f: self, data: &mut x.data, stride });
    }
}

impl SparseRows {
    /// y = A·x for every lane (overwrites y); each lane bitwise equal to [`SparseRows::mul`].
    ///
    /// # Panics
    /// If the blocks are shorter than the order or differ in lanes or level.
    pub fn mul_lanes(&self, x: &LaneBlock, y: &mut LaneBlock) {
        self.product_lanes(x, y, true);
    }

    /// y += A·x for every lane; each lane bitwise equal to [`SparseRows::mul_add`].
    ///
    /// # Panics
    /// If the blocks are shorter than the order or differ in lanes or level.
    pub fn mul_add_lanes(&self, x: &LaneBlock, y: &mut LaneBlock) {
        self.product_lanes(x, y, false);
    }

    /// y = A·x (`clear`) or y += A·x. Clearing writes each row once, 0 + its sum (as the
    /// scalar product adds its sum onto the cleared entry) and 0 where the row is empty,
    /// instead of a pass that clears the block before the sums.
    fn product_lanes(&self, x: &LaneBlock, y: &mut LaneBlock, clear: bool) {
        let name = if clear { "mul_lanes" } else { "mul_add_lanes" };
        assert!(x.n >= self.n && y.n >= self.n, "{name}: vectors shorter than the order {}", self.n);
        assert!(x.same_shape(y), "{name}: blocks of different lanes or level");
        let (level, stride) = (x.level, x.stride);
        dispatch(level, LaneMulAdd { a: self, x: &x.data, y: &mut y.data[..self.n * stride], stride, clear });
    }
}

/// The starting value of `Iterator::sum` for f64 (−0.0 in current Rust): the scalar product
/// starts its row sums there, and so must the lane kernel for equal signs of zero.
fn sum_start() -> f64 {
    std::iter::empty::<f64>().sum()
}

struct LaneMulAdd<'a> {
    a: &'a SparseRows,
    x: &'a [f64],
    y: &'a mut [f64],
    stride: usize,
    clear: bool,
}

impl WithSimd for LaneMulAdd<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let LaneMulAdd { a, x, y, stride, clear } = self;
        let (xv, _) = S::as_simd_f64s(x);
        let (yv, _) = S::as_mut_simd_f64s(y);
        let nc = stride / S::F64_LANES;
        if clear {
            let zero = simd.splat_f64s(0.0);
            for &i in &a.empty {
                yv[i * nc..(i + 1) * nc].fill(zero);
            }
        }
        for class in &a.classes {
            match (nc, clear) {
                (1, false) => class_rows::<S, 1, false>(simd, class, xv, yv),
                (1, true) => class_rows::<S, 1, true>(simd, class, xv, yv),
                (2, false) => class_rows::<S, 2, false>(simd, class, xv, yv),
                (2, true) => class_rows::<S, 2, true>(simd, class, xv, yv),
                (nc, clear) => class_any(simd, class, xv, yv, nc, clear),
            }
        }
    }
}

/// The rows of one class with `NC` vectors per row, at a row length fixed at compile time
/// where it is a short one (the report track's rows of M hold 4 to 6 entries, of K 4 to 7).
#[inline(always)]
fn class_rows<S: Simd, const NC: usize, const CLEAR: bool>(simd: S, c: &RowClass, x: &[S::f64s], y: &mut [S::f64s]) {
    match c.len {
        1 => rows_fixed::<S, 1, NC, CLEAR>(simd, c, x, y),
        2 => rows_fixed::<S, 2, NC, CLEAR>(simd, c, x, y),
        3 => rows_fixed::<S, 3, NC, CLEAR>(simd, c, x, y),
        4 => rows_fixed::<S, 4, NC, CLEAR>(simd, c, x, y),
        5 => rows_fixed::<S, 5, NC, CLEAR>(simd, c, x, y),
        6 => rows_fixed::<S, 6, NC, CLEAR>(simd, c, x, y),
        7 => rows_fixed::<S, 7, NC, CLEAR>(simd, c, x, y),
        8 => rows_fixed::<S, 8, NC, CLEAR>(simd, c, x, y),
        _ => class_any(simd, c, x, y, NC, CLEAR),
    }
}

/// The lane product over the rows of `L` entries, as [`SparseRows::mul_add`] per lane: each
/// row sum starts at [`sum_start`] and adds the products left to right, then adds onto y (onto
/// 0 with `CLEAR`, as [`SparseRows::mul`]). The rows go two at a time, with no branch on a
/// row's length: their chains of additions are independent (four at a time measured no
/// faster). No closures here: a closure is not compiled for the SIMD level of the function
/// around it (one made the AVX2 product take 62 µs instead of 2.2).
#[inline(always)]
fn rows_fixed<S: Simd, const L: usize, const NC: usize, const CLEAR: bool>(
    simd: S,
    c: &RowClass,
    x: &[S::f64s],
    y: &mut [S::f64s],
) {
    let (xr, _) = x.as_chunks::<NC>();
    let (yr, _) = y.as_chunks_mut::<NC>();
    let (cols, _) = c.cols.as_chunks::<L>();
    let (vals, _) = c.vals.as_chunks::<L>();
    let pairs = c.rows.len() / 2;
    for p in 0..pairs {
        let (r0, r1) = (2 * p, 2 * p + 1);
        let s0 = row_sum::<S, L, NC>(simd, &cols[r0], &vals[r0], xr);
        let s1 = row_sum::<S, L, NC>(simd, &cols[r1], &vals[r1], xr);
        put_row::<S, NC, CLEAR>(simd, &mut yr[c.rows[r0]], s0);
        put_row::<S, NC, CLEAR>(simd, &mut yr[c.rows[r1]], s1);
    }
    if c.rows.len() % 2 == 1 {
        let r = c.rows.len() - 1;
        let s = row_sum::<S, L, NC>(simd, &cols[r], &vals[r], xr);
        put_row::<S, NC, CLEAR>(simd, &mut yr[c.rows[r]], s);
    }
}

/// One row's sums of [`rows_fixed`], from [`sum_start`], left to right.
#[inline(always)]
fn row_sum<S: Simd, const L: usize, const NC: usize>(
    simd: S,
    cols: &[usize; L],
    vals: &[f64; L],
    xr: &[[S::f64s; NC]],
) -> [S::f64s; NC] {
    let mut s = [simd.splat_f64s(sum_start()); NC];
    for t in 0..L {
        let (av, xj) = (simd.splat_f64s(vals[t]), &xr[cols[t]]);
        for k in 0..NC {
            s[k] = simd.add_f64s(s[k], simd.mul_f64s(av, xj[k]));
        }
    }
    s
}

/// A row's sums `s` added onto its entry of y (onto 0 with `CLEAR`).
#[inline(always)]
fn put_row<S: Simd, const NC: usize, const CLEAR: bool>(simd: S, yi: &mut [S::f64s; NC], s: [S::f64s; NC]) {
    let zero = simd.splat_f64s(0.0);
    for k in 0..NC {
        yi[k] = simd.add_f64s(if CLEAR { zero } else { yi[k] }, s[k]);
    }
}

/// [`rows_fixed`] for any row length and any number of vectors per row.
#[inline(always)]
fn class_any<S: Simd>(simd: S, c: &RowClass, x: &[S::f64s], y: &mut [S::f64s], nc: usize, clear: bool) {
    let start = simd.splat_f64s(sum_start());
    let zero = simd.splat_f64s(0.0);
    let entries = c.cols.chunks_exact(c.len).zip(c.vals.chunks_exact(c.len));
    for (&i, (cols, vals)) in c.rows.iter().zip(entries) {
        for k in 0..nc {
            let mut s = start;
            for (&j, &v) in cols.iter().zip(vals) {
                s = simd.add_f64s(s, simd.mul_f64s(simd.splat_f64s(v), x[j * nc + k]));
            }
            let yi = &mut y[i * nc + k];
            *yi = simd.add_f64s(if clear { zero } else { *yi }, s);
        }
    }
}

struct LaneSolve<'a> {
    f: &'a BandedLdlt,
    data: &'a mut [f64],
    stride: usize,
}

impl WithSimd for LaneSolve<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let LaneSolve { f, data, stride } = self;
        let k = Kernel { simd, f, nc: stride / S::F64_LANES };
        let (v, _) = S::as_mut_simd_f64s(data);
        let (n, b) = (f.n, f.b);
        k.forward_short_rows(v, b.min(n));
        macro_rules! fixed {
            ($($bb:literal),*) => {
                match (b, k.nc) {
                    $(($bb, 1) => k.interior_fixed::<$bb, { $bb + 1 }, 1>(v),)*
                    $(($bb, 2) => k.interior_fixed::<$bb, { $bb + 1 }, 2>(v),)*
                    _ => k.interior_any(v),
                }
            };
        }
        if n > b {
            fixed!(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
        } else {
            k.back_short_rows(v, 0);
        }
    }
}

/// The substitution passes of [`BandedLdlt::solve_in_place`] on lane vectors: row i, chunk c
/// of a block is `v[i·nc + c]`. Each function mirrors its scalar counterpart in banded.rs
/// operation by operation.
struct Kernel<'a, S: Simd> {
    simd: S,
    f: &'a BandedLdlt,
    nc: usize,
}

impl<S: Simd> Kernel<'_, S> {
    /// x[i] − a·y, as the scalar `s -= a * y`.
    #[inline(always)]
    fn sub_prod(&self, s: S::f64s, a: S::f64s, y: S::f64s) -> S::f64s {
        self.simd.sub_f64s(s, self.simd.mul_f64s(a, y))
    }

    /// The first `rows` forward rows, whose bands are cut short by the start of the matrix.
    #[inline(always)]
    fn forward_short_rows(&self, v: &mut [S::f64s], rows: usize) {
        let (w, nc) = (self.f.b + 1, self.nc);
        for i in 0..rows {
            let row = &self.f.l[i * w..(i + 1) * w];
            for c in 0..nc {
                let mut s = v[i * nc + c];
                for k in (1..=i).rev() {
                    s = self.sub_prod(s, self.simd.splat_f64s(row[k]), v[(i - k) * nc + c]);
                }
                v[i * nc + c] = s;
            }
        }
    }

    /// D z = y, Lᵀ x = z for the rows `from..n` (backwards), as `back_short_rows`.
    #[inline(always)]
    fn back_short_rows(&self, v: &mut [S::f64s], from: usize) {
        let (n, w, nc) = (self.f.n, self.f.b + 1, self.nc);
        for i in (from..n).rev() {
            let col = &self.f.lt[i * w..(i + 1) * w];
            let d = self.simd.splat_f64s(self.f.dinv[i]);
            for c in 0..nc {
                let mut s = self.simd.mul_f64s(v[i * nc + c], d);
                for k in (1..=n - 1 - i).rev() {
                    s = self.sub_prod(s, self.simd.splat_f64s(col[k]), v[(i + k) * nc + c]);
                }
                v[i * nc + c] = s;
            }
        }
    }

    /// The interior forward rows and the backward pass of `interior_solve` with the bandwidth
    /// and the number of chunks per row known at compile time: the rows a step reads are one
    /// fixed-size window (no bounds checks), and the two entries just computed stay in
    /// registers, as in banded.rs.
    #[inline(always)]
    fn interior_fixed<const B: usize, const W: usize, const NC: usize>(&self, v: &mut [S::f64s]) {
        let (simd, f) = (self.simd, self.f);
        let n = f.n;
        let zero = simd.splat_f64s(0.0);
        let (rows, _) = v.as_chunks_mut::<NC>();
        let (mut y2, mut y1) = (if B >= 2 { rows[B - 2] } else { [zero; NC] }, rows[B - 1]);
        for i in B..n {
            let l: &[f64; W] = f.l[i * W..(i + 1) * W].try_into().expect("row width");
            let a: [S::f64s; W] = std::array::from_fn(|k| simd.splat_f64s(l[k]));
            let win: &mut [[S::f64s; NC]; W] = (&mut rows[i - B..=i]).try_into().expect("window");
            for c in 0..NC {
                let mut s = win[B][c];
                for k in (3..W).rev() {
                    s = self.sub_prod(s, a[k], win[B - k][c]);
                }
                if B >= 2 {
                    s = self.sub_prod(s, a[2], y2[c]);
                }
                s = self.sub_prod(s, a[1], y1[c]);
                win[B][c] = s;
                (y2[c], y1[c]) = (y1[c], s);
            }
        }
        let tail = n - B;
        self.back_short_rows(v, tail);
        let (rows, _) = v.as_chunks_mut::<NC>();
        let (mut y2, mut y1) = (if B >= 2 { rows[tail + 1] } else { [zero; NC] }, rows[tail]);
        for i in (0..tail).rev() {
            let l: &[f64; W] = f.lt[i * W..(i + 1) * W].try_into().expect("row width");
            let a: [S::f64s; W] = std::array::from_fn(|k| simd.splat_f64s(l[k]));
            let d = simd.splat_f64s(f.dinv[i]);
            let win: &mut [[S::f64s; NC]; W] = (&mut rows[i..i + W]).try_into().expect("window");
            for c in 0..NC {
                let mut s = simd.mul_f64s(win[0][c], d);
                for k in (3..W).rev() {
                    s = self.sub_prod(s, a[k], win[k][c]);
                }
                if B >= 2 {
                    s = self.sub_prod(s, a[2], y2[c]);
                }
                s = self.sub_prod(s, a[1], y1[c]);
                win[0][c] = s;
                (y2[c], y1[c]) = (y1[c], s);
            }
        }
    }

    /// The interior rows for the shapes not compiled in [`Kernel::interior_fixed`] (a
    /// bandwidth above 16, or more than two vectors per row), as `interior_solve_any`: the
    /// same operations in the same order, read from memory.
    #[inline(always)]
    fn interior_any(&self, v: &mut [S::f64s]) {
        let (simd, f, nc) = (self.simd, self.f, self.nc);
        let (n, b, w) = (f.n, f.b, f.b + 1);
        let splat = |x: f64| simd.splat_f64s(x);
        for i in b..n {
            let row = &f.l[i * w..(i + 1) * w];
            for c in 0..nc {
                let mut s = v[i * nc + c];
                for k in (2..=b).rev() {
                    s = self.sub_prod(s, splat(row[k]), v[(i - k) * nc + c]);
                }
                v[i * nc + c] = self.sub_prod(s, splat(row[1]), v[(i - 1) * nc + c]);
            }
        }
        let tail = n - b;
        for i in (0..n).rev() {
            let col = &f.lt[i * w..(i + 1) * w];
            let d = splat(f.dinv[i]);
            let kmax = if i >= tail { n - 1 - i } else { b };
            for c in 0..nc {
                let mut s = simd.mul_f64s(v[i * nc + c], d);
                for k in (2..=kmax).rev() {
                    s = self.sub_prod(s, splat(col[k]), v[(i + k) * nc + c]);
                }
                if kmax >= 1 {
                    s = self.sub_prod(s, splat(col[1]), v[(i + 1) * nc + c]);
                }
                v[i * nc + c] = s;
            }
        }
    }
}

#[cfg(test)]
mod tests;
mod transpose;
