//! µs per banded substitution and per sparse mass-matrix product, per right-hand side, on the
//! report model's operator Â = K + a₁C + a₀M: the scalar kernels against the lane kernels for
//! W = 1, 2, 4, 8 lanes at the SIMD level a block of W lanes gets at run time, and for 8 lanes
//! at every level this CPU runs (run by `scripts/bench.sh`, which prints the table).
//!
//! `cargo run --release -p trackdyn-solver --example bench_lanes -- [MODEL.json] [REPEATS]`
#![allow(missing_docs, clippy::print_stdout)]

use std::hint::black_box;
use std::time::Instant;
use trackdyn_solver::ModelParams;
use trackdyn_solver::linalg::banded::{BandedLdlt, SparseRows};
use trackdyn_solver::linalg::lanes::{LaneBlock, SimdLevel};

/// The fastest over `50·repeats` windows of about 1 ms of the wall time of one call of `f`
/// [µs]: on a shared machine the noise only adds time, and a window that short often runs
/// without being preempted.
fn time_us(repeats: usize, mut f: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    let mut calls = 0usize;
    while t0.elapsed().as_secs_f64() < 1e-3 {
        f();
        calls += 1;
    }
    (0..50 * repeats)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..calls {
                f();
            }
            t0.elapsed().as_secs_f64() * 1e6 / calls as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// Right-hand side number `l`: smooth and nonzero everywhere, different per lane.
fn rhs(n: usize, l: usize) -> Vec<f64> {
    (0..n).map(|i| 1.0 + 0.5 * ((i as f64) * 0.01 + l as f64).sin()).collect()
}

/// Substitution of a fresh right-hand side, the cost of the copy that refreshes it subtracted
/// (repeated solves in place would shrink the vector by the operator's ~1e10 each time, into
/// subnormal numbers).
fn solve_us(f: &BandedLdlt, n: usize, lanes: Option<(usize, SimdLevel)>, repeats: usize) -> f64 {
    match lanes {
        None => {
            let src = rhs(n, 0);
            let mut x = src.clone();
            let both = time_us(repeats, || {
                x.copy_from_slice(&src);
                f.solve_in_place(black_box(&mut x));
            });
            let copy = time_us(repeats, || x.copy_from_slice(black_box(&src)));
            both - copy
        }
        Some((w, level)) => {
            let mut src = LaneBlock::zeros_at(n, w, level).expect("available level");
            for l in 0..w {
                src.set_lane(l, &rhs(n, l));
            }
            let mut x = src.clone();
            let both = time_us(repeats, || {
                x.clone_from(&src);
                f.solve_lanes(black_box(&mut x));
            });
            let copy = time_us(repeats, || x.clone_from(black_box(&src)));
            (both - copy) / w as f64
        }
    }
}

/// y = M·x, per right-hand side.
fn product_us(m: &SparseRows, n: usize, lanes: Option<(usize, SimdLevel)>, repeats: usize) -> f64 {
    match lanes {
        None => {
            let x = rhs(n, 0);
            let mut y = vec![0.0; n];
            time_us(repeats, || m.mul(black_box(&x), &mut y))
        }
        Some((w, level)) => {
            let mut x = LaneBlock::zeros_at(n, w, level).expect("available level");
            for l in 0..w {
                x.set_lane(l, &rhs(n, l));
            }
            let mut y = x.clone();
            time_us(repeats, || m.mul_lanes(black_box(&x), &mut y)) / w as f64
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = args.get(1).map_or("studies/seed-report/model.json", String::as_str);
    let repeats: usize = args.get(2).map_or(5, |s| s.parse().expect("REPEATS is a number"));
    let text = std::fs::read_to_string(file).expect("model file");
    let model = ModelParams::from_json_str(&text).expect("model parses").validate().expect("model validates");
    let tr = model.track();
    let (n, dt) = (tr.ndof(), model.solver().dt());
    // Average-acceleration Newmark: a₀ = 4/dt², a₁ = 2/dt.
    let a_hat = tr.k().combine(1.0, tr.m(), 4.0 / (dt * dt)).combine(1.0, tr.c(), 2.0 / dt);
    let f = a_hat.ldlt().expect("operator factors");
    let m = tr.m().to_sparse();
    let detected = SimdLevel::detect();
    let available: Vec<&str> = SimdLevel::available().iter().map(|l| l.name()).collect();
    println!(
        "lanes kernels on {file}: {n} rows, half-bandwidth {}, SIMD level {} (available: {})",
        a_hat.bandwidth(),
        detected.name(),
        available.join(", ")
    );
    println!();
    println!("| kernel | SIMD | lanes W | substitution µs per RHS | vs scalar | M product µs per RHS | vs scalar |");
    println!("|---|---|---|---|---|---|---|");
    let s0 = solve_us(&f, n, None, repeats);
    let p0 = product_us(&m, n, None, repeats);
    println!("| scalar (solve_in_place, mul) | - | 1 | {s0:.2} | 1.00 | {p0:.2} | 1.00 |");
    // W lanes at the level a block of W lanes gets (the narrowest that holds them), then 8
    // lanes at every other level.
    let mut cases: Vec<(usize, SimdLevel)> = [1, 2, 4, 8].iter().map(|&w| (w, SimdLevel::for_lanes(w))).collect();
    cases.extend(SimdLevel::available().into_iter().filter(|&l| l != SimdLevel::for_lanes(8)).map(|l| (8, l)));
    for (w, level) in cases {
        let s = solve_us(&f, n, Some((w, level)), repeats);
        let p = product_us(&m, n, Some((w, level)), repeats);
        println!(
            "| lanes (solve_lanes, mul_lanes) | {} | {w} | {s:.2} | {:.2} | {p:.2} | {:.2} |",
            level.name(),
            s0 / s,
            p0 / p
        );
    }
}
