use super::*;
use crate::linalg::banded::SymBanded;
use crate::params::ModelParams;
use faer::Mat;
use faer::linalg::solvers::Solve;

/// The crate's SplitMix64, so the tests need no random-number crate.
struct Rng(crate::rng::SplitMix64);

impl Rng {
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.next_f64()
    }

    fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
}

/// A random symmetric positive definite banded matrix: off-diagonal entries uniform in
/// [−1, 1) (a quarter of them structural zeros), the diagonal above the row's absolute sum by
/// 1 to 2 (so the eigenvalues lie in [1, 4b + 2] by Gershgorin), then scaled symmetrically by
/// factors in [0.5, 2): D·A·D stays SPD with condition number below 16·(4b + 2).
fn random_spd(rng: &mut Rng, n: usize, b: usize) -> SymBanded {
    let mut a = SymBanded::zeros(n, b);
    let mut rowsum = vec![0.0; n];
    for i in 0..n {
        for k in 1..=b.min(i) {
            if rng.next_u64().is_multiple_of(4) {
                continue;
            }
            let v = rng.uniform(-1.0, 1.0);
            a.add(i, i - k, v);
            rowsum[i] += v.abs();
            rowsum[i - k] += v.abs();
        }
    }
    for i in 0..n {
        a.add(i, i, rowsum[i] + rng.uniform(1.0, 2.0));
    }
    let d: Vec<f64> = (0..n).map(|_| rng.uniform(0.5, 2.0)).collect();
    let mut s = SymBanded::zeros(n, b);
    for i in 0..n {
        for j in i.saturating_sub(b)..=i {
            s.add(i, j, d[i] * a.get(i, j) * d[j]);
        }
    }
    s
}

fn random_vector(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect()
}

fn block(n: usize, lanes: &[Vec<f64>], level: SimdLevel) -> LaneBlock {
    let mut x = LaneBlock::zeros_at(n, lanes.len(), level).expect("available level");
    for (l, v) in lanes.iter().enumerate() {
        x.set_lane(l, v);
    }
    x
}

fn assert_bitwise(got: &[f64], want: &[f64], what: &str) {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.to_bits(), w.to_bits(), "{what}, entry {i}: {g:e} vs {w:e}");
    }
}

/// Every lane of the lane substitution is bitwise the scalar substitution of that lane alone,
/// at every level this CPU runs, for every bandwidth the scalar kernel specialises (1..=16)
/// and two it does not (17, 20), for orders below, at and just above the bandwidth (the
/// short-row paths) and larger, and for 1..=9 lanes (9 is no multiple of any SIMD width).
#[test]
fn lane_solve_is_bitwise_the_scalar_solve() {
    let mut rng = Rng(crate::rng::SplitMix64::new(1));
    let levels = SimdLevel::available();
    for b in (1..=17usize).chain([20]) {
        for n in [1, b.div_ceil(2), b, b + 1, 3 * b + 5, 97] {
            let f = random_spd(&mut rng, n, b).ldlt().expect("SPD");
            for lanes in 1..=9 {
                let rhs: Vec<Vec<f64>> = (0..lanes).map(|_| random_vector(&mut rng, n)).collect();
                let want: Vec<Vec<f64>> = rhs
                    .iter()
                    .map(|r| {
                        let mut x = r.clone();
                        f.solve_in_place(&mut x);
                        x
                    })
                    .collect();
                for &level in &levels {
                    let mut x = block(n, &rhs, level);
                    f.solve_lanes(&mut x);
                    for l in 0..lanes {
                        assert_bitwise(&x.lane(l), &want[l], &format!("{level:?} b={b} n={n} lanes={lanes} lane {l}"));
                    }
                }
            }
        }
    }
}

/// The lane solve agrees with faer's dense LU solve. The test matrices have condition numbers
/// below 16·(4b + 2) ≈ 1100 for b = 17 (see `random_spd`), so two backward-stable solves
/// agree to about cond·n·ε ≈ 3e-11 in the worst case and to ~1e-14 in practice; 1e-12 of the
/// solution's largest entry leaves a margin of 100 over the observed differences while
/// catching any wrong band entry (an O(1) error).
#[test]
fn lane_solve_matches_dense_solve() {
    let mut rng = Rng(crate::rng::SplitMix64::new(2));
    let level = SimdLevel::detect();
    for b in [1, 2, 5, 9, 16, 17] {
        let n = 120;
        let a = random_spd(&mut rng, n, b);
        let f = a.ldlt().expect("SPD");
        let lu = Mat::from_fn(n, n, |i, j| a.get(i, j)).partial_piv_lu();
        let rhs: Vec<Vec<f64>> = (0..5).map(|_| random_vector(&mut rng, n)).collect();
        let mut x = block(n, &rhs, level);
        f.solve_lanes(&mut x);
        for (l, r) in rhs.iter().enumerate() {
            let xr = lu.solve(Mat::from_fn(n, 1, |i, _| r[i]));
            let scale = (0..n).fold(0.0f64, |m, i| m.max(xr[(i, 0)].abs()));
            for i in 0..n {
                let err = (x.get(i, l) - xr[(i, 0)]).abs();
                assert!(err <= 1e-12 * scale, "b={b} lane {l} entry {i}: error {err:e}, scale {scale:e}");
            }
        }
    }
}

/// y + A·x formed from the band directly, row by row: each row's nonzero entries in ascending
/// columns, summed left to right from −0.0 (`Iterator::sum`), in the order of the rows. The
/// products stored by row classes must give these bits whatever the order of their classes.
fn band_product(a: &SymBanded, x: &[f64], y: &[f64]) -> Vec<f64> {
    let (n, b) = (a.n(), a.bandwidth());
    (0..n)
        .map(|i| {
            let cols = i.saturating_sub(b)..(i + b + 1).min(n);
            let row: Vec<(usize, f64)> = cols.map(|j| (j, a.get(i, j))).filter(|e| e.1 != 0.0).collect();
            if row.is_empty() {
                return y[i];
            }
            let s: f64 = row.iter().map(|&(j, v)| v * x[j]).sum();
            y[i] + s
        })
        .collect()
}

/// The lane products M·x and y + C·x are bitwise the scalar products per lane, including the
/// signs of zero (zero rows, −0.0 entries, −0.0 in y), for matrices with an empty row and
/// without; and the scalar products are bitwise the products formed from the band row by row.
#[test]
fn lane_products_are_bitwise_the_scalar_products() {
    let mut rng = Rng(crate::rng::SplitMix64::new(3));
    for (b, empty_row) in [1, 3, 9, 16].into_iter().flat_map(|b| [(b, true), (b, false)]) {
        let n = 4 * b + 11;
        let mut a = random_spd(&mut rng, n, b);
        if empty_row {
            a.fix(n / 2, 0.0); // an empty row and column
        }
        let sp = a.to_sparse();
        assert_eq!(!sp.empty.is_empty(), empty_row, "b={b}: the case meant");
        for lanes in 1..=9 {
            let vec_with_zeros = |rng: &mut Rng| {
                let mut v = random_vector(rng, n);
                v[0] = -0.0;
                v[n - 1] = 0.0;
                v
            };
            let xs: Vec<Vec<f64>> = (0..lanes).map(|_| vec_with_zeros(&mut rng)).collect();
            let ys: Vec<Vec<f64>> = (0..lanes).map(|_| vec_with_zeros(&mut rng)).collect();
            for level in SimdLevel::available() {
                let x = block(n, &xs, level);
                let mut y = block(n, &ys, level);
                sp.mul_add_lanes(&x, &mut y);
                let mut z = block(n, &ys, level);
                sp.mul_lanes(&x, &mut z);
                for l in 0..lanes {
                    let mut want = ys[l].clone();
                    sp.mul_add(&xs[l], &mut want);
                    assert_bitwise(&want, &band_product(&a, &xs[l], &ys[l]), &format!("scalar mul_add b={b}"));
                    assert_bitwise(&y.lane(l), &want, &format!("mul_add {level:?} b={b} lanes={lanes}"));
                    sp.mul(&xs[l], &mut want);
                    assert_bitwise(&want, &band_product(&a, &xs[l], &vec![0.0; n]), &format!("scalar mul b={b}"));
                    assert_bitwise(&z.lane(l), &want, &format!("mul {level:?} b={b} lanes={lanes}"));
                }
            }
        }
    }
}

/// The sign of an all-zero row sum follows the scalar sum's start: with positive entries and
/// x = y = −0.0, y + A·x is −0.0 exactly when the sum starts at −0.0 as `Iterator::sum` does;
/// and A·x is +0.0 there (the cleared y's +0.0 plus the −0.0 sum), not the sum.
#[test]
fn lane_products_keep_the_sign_of_zero_sums() {
    let mut a = SymBanded::zeros(7, 2);
    for i in 0..7 {
        a.add(i, i, 1.0 + i as f64);
    }
    let sp = a.to_sparse();
    let minus_zero = vec![-0.0; 7];
    let mut want = minus_zero.clone();
    sp.mul_add(&minus_zero, &mut want);
    let mut want_mul = minus_zero.clone();
    sp.mul(&minus_zero, &mut want_mul);
    assert!(want_mul.iter().all(|v| v.to_bits() == 0.0f64.to_bits()), "the scalar M·(−0) is +0");
    for level in SimdLevel::available() {
        for lanes in 1..=9 {
            let xs = vec![minus_zero.clone(); lanes];
            let x = block(7, &xs, level);
            let mut y = block(7, &xs, level);
            sp.mul_add_lanes(&x, &mut y);
            let mut z = block(7, &xs, level);
            sp.mul_lanes(&x, &mut z);
            for l in 0..lanes {
                assert_bitwise(&y.lane(l), &want, &format!("{level:?} lanes={lanes}"));
                assert_bitwise(&z.lane(l), &want_mul, &format!("mul {level:?} lanes={lanes}"));
            }
        }
    }
}

/// On the report model's operator Â = K + a₁C + a₀M (2212 rows, half-bandwidth 9, built from
/// studies/seed-report/model.json through the public API), eight lanes, each the load vector
/// of a unit wheel load at another position, are bitwise the scalar solves.
#[test]
fn report_operator_lanes_are_bitwise_the_scalar_solves() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../studies/seed-report/model.json");
    let text = std::fs::read_to_string(path).expect("report model");
    let model = ModelParams::from_json_str(&text).expect("parses").validate().expect("validates");
    let tr = &model.track;
    let dt = model.solver.dt;
    let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
    let f = tr.k.combine(1.0, &tr.m, a0).combine(1.0, &tr.c, a1).ldlt().expect("SPD");
    let n = tr.ndof;
    let rhs: Vec<Vec<f64>> = (0..8)
        .map(|l| {
            let (p, _) = tr.rail_point(10.0 + 7.3 * l as f64, 0);
            let mut r = vec![0.0; n];
            for k in 0..4 {
                r[p.dofs[k]] += p.shape.n[k];
            }
            r
        })
        .collect();
    for level in SimdLevel::available() {
        let mut x = block(n, &rhs, level);
        f.solve_lanes(&mut x);
        for (l, r) in rhs.iter().enumerate() {
            let mut want = r.clone();
            f.solve_in_place(&mut want);
            assert_bitwise(&x.lane(l), &want, &format!("{level:?} lane {l}"));
        }
    }
}

#[test]
fn lane_block_accessors_and_levels() {
    let levels = SimdLevel::available();
    assert_eq!(levels[0], SimdLevel::Scalar);
    assert!(levels.contains(&SimdLevel::detect()));
    assert_eq!(SimdLevel::for_lanes(1), SimdLevel::Scalar);
    assert_eq!(SimdLevel::for_lanes(9), SimdLevel::detect());
    for lanes in 1..=9 {
        let l = SimdLevel::for_lanes(lanes);
        assert!(l.width() >= lanes || l == SimdLevel::detect(), "{lanes} lanes at {l:?}");
        assert_eq!(LaneBlock::zeros(3, lanes).level(), l);
    }
    for level in levels {
        let mut x = LaneBlock::zeros_at(5, 3, level).expect("available");
        x.set_lane(1, &[1.0, 2.0, 3.0, 4.0, 5.0]);
        x.set(4, 2, -7.0);
        assert_eq!(x.lane(1), [1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(x.row(4), [0.0, 5.0, -7.0]);
        assert_eq!(x.lane(0), [0.0; 5]);
        assert_eq!((x.n(), x.lanes(), x.level()), (5, 3, level));
    }
}

/// `gather` and `scatter` move every lane at once exactly as `set_lane` and `copy_lane` one by
/// one: 1 to 9 lanes (strides 1 to 16 at the levels this CPU runs; five to eight lanes at
/// AVX2 and AVX-512, a stride of eight, take the register transposes of transpose.rs), lengths
/// that are and are not multiples of the block of eight rows.
#[test]
fn gather_and_scatter_equal_the_lane_by_lane_copies() {
    let mut rng = Rng(crate::rng::SplitMix64::new(7));
    for level in SimdLevel::available() {
        for lanes in 1..=9 {
            for n in [1, 7, 8, 9, 23, 64] {
                let src: Vec<Vec<f64>> = (0..lanes).map(|_| random_vector(&mut rng, n)).collect();
                let mut a = LaneBlock::zeros_at(n, lanes, level).unwrap();
                a.gather(&src.iter().map(Vec::as_slice).collect::<Vec<_>>());
                for (l, s) in src.iter().enumerate() {
                    assert_eq!(&a.lane(l), s, "{level:?}, {lanes} lanes, n = {n}, lane {l}");
                }
                let mut out = vec![vec![0.0; n]; lanes];
                a.scatter(&mut out.iter_mut().map(Vec::as_mut_slice).collect::<Vec<_>>());
                assert_eq!(out, src, "{level:?}, {lanes} lanes, n = {n}");
            }
        }
    }
}
