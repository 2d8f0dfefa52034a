//! Rail irregularity profiles (`track.irregularity`): the cosine dip against its formula, the
//! random profile's PSD (Welch) and variance against the target spectra, its C² grid
//! interpolation, a committed regression vector, and the profile file's reading and errors.

use std::f64::consts::PI;
use std::path::Path;

use serde_json::json;
use trackdyn_solver::model::irregularity::Irregularity;
use trackdyn_solver::params::IrregularityParams;

/// The parameters of `v`, a profile file loaded into them as the study layer does (the
/// solver reads no files).
fn params(v: serde_json::Value) -> IrregularityParams {
    let mut p = serde_json::from_value(v).expect("irregularity parses");
    if let IrregularityParams::Profile { file, points } = &mut p {
        *points = Some(trackdyn_study::profile::read_profile(file));
    }
    p
}

fn build(v: serde_json::Value, track_length: f64) -> Irregularity {
    Irregularity::new(&params(v), track_length).expect("irregularity validates")
}

/// The error text of an invalid irregularity on a track of `track_length`.
fn invalid(v: serde_json::Value, track_length: f64) -> String {
    Irregularity::new(&params(v), track_length).unwrap_err().to_string()
}

// ---------------------------------------------------------------------------------------
// Cosine dip

/// At two dip lengths (1 m alone cannot tell the length from its inverse in k = 2π/length or
/// in the offset length/2).
#[test]
fn cosine_dip_matches_its_formula_and_its_own_finite_differences() {
    for ld in [1.0, 2.4] {
        cosine_dip_of_length(ld);
    }
}

fn cosine_dip_of_length(ld: f64) {
    let (a, xc) = (0.5e-3, 40.0);
    let irr = build(json!({"kind": "cosine_dip", "depth": a, "length": ld, "centre": xc}), 80.0);
    let k = 2.0 * PI / ld;
    // The formula of docs/irregularity.md, written out here.
    let r = |x: f64| if (x - xc).abs() < ld / 2.0 { a / 2.0 * (1.0 - (k * (x - xc + ld / 2.0)).cos()) } else { 0.0 };
    for f in [-0.4, -0.5 + 1e-9, -0.2, 0.0, 0.25, 0.49] {
        let x = xc + f * ld;
        let s = irr.at(x);
        let phase = k * (x - xc + ld / 2.0);
        // Round-off only: the same closed form evaluated in two ways.
        assert!((s.r - r(x)).abs() <= 1e-18, "ld {ld}: r({x}) = {} vs {}", s.r, r(x));
        assert!((s.r1 - a / 2.0 * k * phase.sin()).abs() <= 1e-15, "ld {ld}: r'({x})");
        assert!((s.r2 - a / 2.0 * k * k * phase.cos()).abs() <= 1e-13, "ld {ld}: r''({x})");
        // Central differences (away from the dip's ends, where r″ jumps): error h²/6·r‴ ≈
        // 1e-10·a·k³ with h = 1e-5 m, far below 1e-8·a·k.
        let h = 1e-5;
        if ((x - xc).abs() - ld / 2.0).abs() < 2.0 * h {
            continue;
        }
        let fd1 = (irr.at(x + h).r - irr.at(x - h).r) / (2.0 * h);
        assert!((fd1 - s.r1).abs() <= 1e-8 * a * k, "ld {ld}: r'({x}) = {} vs FD {fd1}", s.r1);
        let fd2 = (irr.at(x + h).r1 - irr.at(x - h).r1) / (2.0 * h);
        assert!((fd2 - s.r2).abs() <= 1e-8 * a * k * k, "ld {ld}: r''({x}) = {} vs FD {fd2}", s.r2);
    }
    // Outside the dip the rail is nominal; the dip's peak is its depth.
    for x in [0.0, xc - ld / 2.0 - 1e-9, xc + ld / 2.0, 80.0, -3.0] {
        assert_eq!(irr.at(x), Default::default(), "ld {ld}: x = {x}");
    }
    assert!((irr.at(xc).r - a).abs() < 1e-18);
    assert_eq!(irr.shortest_wavelength(), Some(ld));
    assert!(irr.has_curvature());
    // Mean of r² over the dip: a²/4·(1 + 1/2) (mean of (1 − cos)²), so RMS = a·√(3/8).
    let rms = irr.rms(xc - ld / 2.0, xc + ld / 2.0);
    assert!((rms / (a * (3.0_f64 / 8.0).sqrt()) - 1.0).abs() < 1e-12, "ld {ld}: rms {rms}");
    // Over a window 10 times longer the mean square is 10 times smaller.
    let rms10 = irr.rms(xc - 5.0 * ld, xc + 5.0 * ld);
    assert!((rms10 / (a * (3.0_f64 / 80.0).sqrt()) - 1.0).abs() < 1e-12, "ld {ld}: rms {rms10}");
}

#[test]
fn cosine_dip_bad_values_are_named() {
    let e = invalid(json!({"kind": "cosine_dip", "depth": -1e-3, "length": 0.0, "centre": 3.0}), 10.0);
    assert!(e.contains("track.irregularity.depth: must be a finite number > 0, got -0.001"), "{e}");
    assert!(e.contains("track.irregularity.length: must be a finite number > 0, got 0"), "{e}");
    let e = trackdyn_solver::ModelParams::from_json_value(&json!({
        "track": {"length": 10.0, "rail": {"bending_stiffness": 1.0, "mass_per_length": 1.0},
                  "pads": {"stiffness": 1.0, "spacing": 0.6},
                  "irregularity": {"kind": "cosine_dip", "depth": 1e-3, "length": 1.0, "centre": 3.0, "width": 1}},
        "train": {"speed": 1.0, "vehicles": []}
    }))
    .unwrap_err()
    .to_string();
    assert!(e.contains("track.irregularity") && e.contains("width"), "{e}");
}

// ---------------------------------------------------------------------------------------
// Random profiles

/// The target PSDs, written out here from docs/irregularity.md (one-sided, m²/(rad/m)).
fn german(a_v: f64, w: f64) -> f64 {
    let (oc, or) = (0.8246_f64, 0.0206_f64);
    a_v * oc * oc / ((w * w + or * or) * (w * w + oc * oc))
}

fn fra(a_v_cm2: f64, w: f64) -> f64 {
    let oc = 0.8245_f64;
    1e-4 * 0.25 * a_v_cm2 * oc * oc / (w * w * (w * w + oc * oc))
}

/// ∫ S dΩ over [w1, w2] in closed form (partial fractions of the two spectra).
fn german_variance(a_v: f64, w1: f64, w2: f64) -> f64 {
    let (oc, or) = (0.8246_f64, 0.0206_f64);
    let prim = |w: f64| (w / or).atan() / or - (w / oc).atan() / oc;
    a_v * oc * oc / (oc * oc - or * or) * (prim(w2) - prim(w1))
}

fn fra_variance(a_v_cm2: f64, w1: f64, w2: f64) -> f64 {
    let oc = 0.8245_f64;
    let prim = |w: f64| -1.0 / w - (w / oc).atan() / oc;
    1e-4 * 0.25 * a_v_cm2 * (prim(w2) - prim(w1))
}

fn random(spectrum: &str, l1: f64, l2: f64, seed: u64, length: f64, ramp: f64) -> Irregularity {
    build(
        json!({"kind": "random", "spectrum": spectrum, "wavelength_min": l1, "wavelength_max": l2,
               "seed": seed, "ramp_length": ramp}),
        length,
    )
}

/// One-sided PSD per rad/m by Welch's method: Hann window, 50 % overlap, segments of `m`
/// samples spaced `dx`; (Ω_k, S_k) for 0 < k < m/2. A plain O(m²) DFT (m is a few hundred).
fn welch(y: &[f64], dx: f64, m: usize) -> Vec<(f64, f64)> {
    let win: Vec<f64> = (0..m).map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / m as f64).cos()).collect();
    let u: f64 = win.iter().map(|w| w * w).sum();
    let (cos, sin): (Vec<f64>, Vec<f64>) =
        (0..m).map(|j| 2.0 * PI * j as f64 / m as f64).map(|a| (a.cos(), a.sin())).unzip();
    let mut acc = vec![0.0; m / 2];
    let mut segments = 0;
    let mut start = 0;
    while start + m <= y.len() {
        for (k, a) in acc.iter_mut().enumerate().skip(1) {
            let (mut re, mut im) = (0.0, 0.0);
            for n in 0..m {
                let v = win[n] * y[start + n];
                re += v * cos[(k * n) % m];
                im -= v * sin[(k * n) % m];
            }
            // One-sided per cycles/m: 2·dx·|Y|²/Σw²; per rad/m: divided by 2π.
            *a += 2.0 * dx * (re * re + im * im) / u / (2.0 * PI);
        }
        segments += 1;
        start += m / 2;
    }
    (1..m / 2).map(|k| (2.0 * PI * k as f64 / (m as f64 * dx), acc[k] / segments as f64)).collect()
}

/// The random profile's spectrum, by Welch averaged over 32 seeds, against the target, in
/// eight sub-bands of the inner band.
///
/// Setup: λ in [2, 40] m (Ω in [0.157, 3.14] rad/m), a 1200 m track sampled every 0.25 m
/// (Nyquist wavelength 0.5 m, below λ_min: no aliasing), ramps of 20 m excluded, segments of
/// 640 samples = 160 m (bins of 0.039 rad/m, 12 segments per seed). Tested band: Ω in
/// [0.35, 2.9] rad/m, at least 5 bins inside each band edge: the Hann window's main lobe is
/// 4 bins wide, so a bin closer to an edge mixes the zero outside the band with the inside.
/// Each sub-band averages 8 bins; the spread of the band means over the seeds is measured
/// below and the 10 % tolerance is at least 4 of their standard errors.
#[test]
fn random_profile_psd_matches_the_target_by_welch() {
    let (l1, l2, length, ramp, dx, m) = (2.0, 40.0, 1200.0, 20.0, 0.25, 640);
    let seeds = 32;
    for (name, target) in [
        ("german_low", Box::new(|w| german(4.032e-7, w)) as Box<dyn Fn(f64) -> f64>),
        ("fra_class_4", Box::new(|w| fra(0.5376, w))),
    ] {
        let mut per_seed: Vec<Vec<(f64, f64)>> = Vec::new();
        for seed in 0..seeds {
            let irr = random(name, l1, l2, seed, length, ramp);
            let y: Vec<f64> =
                (0..).map(|i| ramp + i as f64 * dx).take_while(|&x| x <= length - ramp).map(|x| irr.at(x).r).collect();
            per_seed.push(welch(&y, dx, m));
        }
        let bins: Vec<usize> = (0..per_seed[0].len()).filter(|&k| (0.35..=2.9).contains(&per_seed[0][k].0)).collect();
        // Sub-bands of 8 bins, the remainder joined to the last one.
        let mut bands: Vec<&[usize]> = bins.chunks_exact(8).collect();
        let rest = bins.len() % 8;
        if rest > 0 {
            let n = bands.len();
            bands[n - 1] = &bins[bins.len() - 8 - rest..];
        }
        for band in bands {
            let ratio_of = |est: &[(f64, f64)]| {
                band.iter().map(|&k| est[k].1).sum::<f64>() / band.iter().map(|&k| target(est[k].0)).sum::<f64>()
            };
            let ratios: Vec<f64> = per_seed.iter().map(|e| ratio_of(e)).collect();
            let mean = ratios.iter().sum::<f64>() / seeds as f64;
            let sd = (ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (seeds - 1) as f64).sqrt();
            let se = sd / (seeds as f64).sqrt();
            let w = per_seed[0][band[0]].0;
            assert!(se < 0.025, "{name}: band from {w:.3} rad/m: standard error {se:.4} too large for a 10 % test");
            assert!((mean - 1.0).abs() < 0.10, "{name}: band from {w:.3} rad/m: PSD ratio {mean:.4} (se {se:.4})");
        }
    }
}

/// The variance of the profile over the track (ramps excluded), averaged over 64 seeds,
/// against ∫ S dΩ over the band in closed form, with 500 harmonics (the default's 1000 would
/// only make the test slower). The variance of one seed scatters (the
/// longest waves over a finite window, and the random wavenumbers within each bin); the test
/// measures that scatter and needs the 5 % tolerance to be at least 3 standard errors of the
/// mean, so a pass is not luck.
#[test]
fn random_profile_variance_matches_the_integral_of_the_spectrum() {
    let (l1, l2, length, ramp) = (2.0, 50.0, 1000.0, 25.0);
    let (w1, w2) = (2.0 * PI / l2, 2.0 * PI / l1);
    let seeds = 64;
    for (name, expected) in [
        ("german_high", german_variance(1.080e-6, w1, w2)),
        ("german_low", german_variance(4.032e-7, w1, w2)),
        ("fra_class_6", fra_variance(0.0339, w1, w2)),
    ] {
        let v: Vec<f64> = (0..seeds)
            .map(|seed| {
                let irr = build(
                    json!({"kind": "random", "spectrum": name, "wavelength_min": l1, "wavelength_max": l2,
                           "seed": seed + 100, "ramp_length": ramp, "components": 500}),
                    length,
                );
                irr.rms(ramp, length - ramp).powi(2) / expected
            })
            .collect();
        let mean = v.iter().sum::<f64>() / seeds as f64;
        let sd = (v.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (seeds - 1) as f64).sqrt();
        let se = sd / (seeds as f64).sqrt();
        assert!(3.0 * se < 0.05, "{name}: standard error {se:.4} of the mean variance ratio too large for 5 %");
        assert!((mean - 1.0).abs() < 0.05, "{name}: variance / ∫S dΩ = {mean:.4} (se {se:.4})");
    }
}

/// The RMS the module integrates (Gauss–Legendre on the grid cells) against a plain
/// trapezoidal sum of r² on a sampling 64 times finer than the grid.
#[test]
fn random_profile_rms_agrees_with_a_sampled_rms() {
    let irr = random("german_low", 1.0, 30.0, 7, 100.0, 10.0);
    let (x0, x1) = (13.3, 87.1);
    let n = 64 * ((x1 - x0) / irr.grid_step().unwrap()).ceil() as usize;
    let dx = (x1 - x0) / n as f64;
    let sum: f64 =
        (0..=n).map(|i| irr.at(x0 + i as f64 * dx).r.powi(2) * if i == 0 || i == n { 0.5 } else { 1.0 }).sum();
    let sampled = (sum * dx / (x1 - x0)).sqrt();
    // Trapezoid error ~ dx²/12·(r²)'' / r² ~ (2π·dx/λ_min)²/12 ≈ 2e-5.
    assert!((irr.rms(x0, x1) / sampled - 1.0).abs() < 1e-4, "{} vs {sampled}", irr.rms(x0, x1));
}

/// The RMS against a composite Simpson sum aligned to the grid's nodes. Each cell of the
/// interpolation is one polynomial (r² of degree 10), so Simpson on 128 panels per cell errs by
/// at most about (k·Δx)⁴/180 relative, with k = 2·2π/λ_min the highest wavenumber of r² and
/// Δx = h/128 (h ≈ λ_min/16 here): 8e-12; the round-off of the sum (1.5e5 terms) is ~1e-14.
/// A tolerance of 1e-10 then sees a quadrature that straddles the nodes, where r‴ jumps
/// (cuts put off the nodes err by 8e-10).
#[test]
fn random_profile_rms_agrees_with_simpson_on_the_grid_cells() {
    let irr = random("german_low", 1.0, 30.0, 7, 100.0, 10.0);
    let h = irr.grid_step().unwrap();
    let (i0, i1) = ((13.3 / h).ceil(), (87.1 / h).floor());
    let (x0, x1) = (i0 * h, i1 * h);
    let panels = 128 * (i1 - i0) as usize;
    let dx = (x1 - x0) / panels as f64;
    let f = |i: usize| irr.at(x0 + i as f64 * dx).r.powi(2);
    let inner: f64 = (1..panels).map(|i| f(i) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    let simpson = ((f(0) + inner + f(panels)) * dx / 3.0 / (x1 - x0)).sqrt();
    let rms = irr.rms(x0, x1);
    assert!((rms / simpson - 1.0).abs() < 1e-10, "{rms} vs Simpson {simpson}");
}

/// Over an empty window the RMS is |r| at the point (the module's rule for x1 <= x0), not
/// the 0/0 of an integral over nothing.
#[test]
fn rms_over_an_empty_window_is_the_magnitude_at_the_point() {
    let irr = build(json!({"kind": "cosine_dip", "depth": 2e-3, "length": 4.0, "centre": 5.0}), 10.0);
    assert_eq!(irr.rms(5.0, 5.0), 2e-3);
    assert_eq!(irr.rms(6.0, 4.0), irr.at(6.0).r.abs());
}

/// The grid interpolation: C² across the nodes (r, r′, r″ from both sides agree to
/// round-off) and close to the harmonic sum between them.
#[test]
fn random_profile_interpolation_is_c2_and_follows_the_harmonic_sum() {
    let irr = random("german_high", 1.0, 40.0, 3, 60.0, 8.0);
    let h = irr.grid_step().unwrap();
    assert!(h < 1.0 / 16.0, "grid step {h} m not finer than λ_min/16");
    let nodes = (60.0 / h).round() as usize;
    let (mut max, mut jump) = ([0.0_f64; 3], [0.0_f64; 3]);
    for i in 1..nodes {
        let x = i as f64 * h;
        let (a, b) = (irr.at(x - 1e-9 * h), irr.at(x + 1e-9 * h));
        for (j, (u, v)) in [(a.r, b.r), (a.r1, b.r1), (a.r2, b.r2)].into_iter().enumerate() {
            max[j] = max[j].max(u.abs());
            jump[j] = jump[j].max((u - v).abs());
        }
    }
    // Across a node of spacing ε = 2e-9·h the true change is ε·r‴ ~ 1e-8 of r″'s scale; the
    // round-off of the quintic at t = 1 a few 1e-13 of it.
    for j in 0..3 {
        assert!(jump[j] <= 1e-7 * max[j], "derivative {j}: jump {:e} across a node vs scale {:e}", jump[j], max[j]);
    }
    // Between the nodes: quintic Hermite error ≤ (h/2)⁶/6!·max|r⁽⁶⁾| ≈ (πh/λ_min)⁶/720 of the
    // shortest wave's amplitude for r, (πh/λ)⁴/… for r″; bounds with margin.
    let (mut er, mut er2, mut sr, mut sr2) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..nodes {
        let x = (i as f64 + 0.37) * h;
        let (s, e) = (irr.at(x), irr.at_exact(x));
        er = er.max((s.r - e.r).abs());
        er2 = er2.max((s.r2 - e.r2).abs());
        sr = sr.max(e.r.abs());
        sr2 = sr2.max(e.r2.abs());
    }
    assert!(er < 1e-6 * sr, "r interpolation error {er:e} vs max |r| {sr:e}");
    assert!(er2 < 1e-2 * sr2, "r'' interpolation error {er2:e} vs max |r''| {sr2:e}");
    // The ramps bring r, r′, r″ to zero at both ends of the track, and it is zero outside.
    for x in [0.0, 60.0] {
        let s = irr.at_exact(x);
        assert!(s.r.abs() + s.r1.abs() + s.r2.abs() < 1e-15, "{s:?} at {x}");
    }
    assert_eq!(irr.at(-0.1), Default::default());
    assert_eq!(irr.at(60.1), Default::default());
    assert_eq!(irr.shortest_wavelength(), Some(1.0));
    assert!(irr.has_curvature());
}

/// At the middle of every grid cell (t = 1/2, where the quintic's interior coefficients
/// weigh most) the interpolant follows the harmonic sum: r within 1e-6 of max |r|, r′ within
/// 1e-4 of max |r′| and r″ within 1e-2 of max |r″| (the Hermite error bounds of the test
/// above, with margin); and a profile file at the middle of each of its cells is the mean of
/// the cell's two points, with the cell's slope.
#[test]
fn interpolation_at_mid_cell_follows_the_definition() {
    // λ_min = 0.8 m, not 1 m, where λ_min and 1/λ_min would give the same grid.
    let irr = random("fra_class_4", 0.8, 30.0, 11, 40.0, 6.0);
    let h = irr.grid_step().unwrap();
    let nodes = (40.0 / h).round() as usize;
    // The grid spans the 40 m track in whole cells, 16 or more to the shortest wave
    // (docs/irregularity.md): a grid of a few huge cells would pass the loop below vacuously.
    assert!(h > 0.0 && h <= 0.8 / 16.0, "grid step {h} m");
    assert!(nodes >= 800 && (nodes as f64 * h - 40.0).abs() < 1e-9, "{nodes} cells of {h} m");
    let (mut err, mut scale) = ([0.0_f64; 3], [0.0_f64; 3]);
    for i in 0..nodes {
        let x = (i as f64 + 0.5) * h;
        let (s, e) = (irr.at(x), irr.at_exact(x));
        for (j, (u, v)) in [(s.r, e.r), (s.r1, e.r1), (s.r2, e.r2)].into_iter().enumerate() {
            err[j] = err[j].max((u - v).abs());
            scale[j] = scale[j].max(v.abs());
        }
    }
    for (j, tol) in [1e-6, 1e-4, 1e-2].into_iter().enumerate() {
        assert!(err[j] < tol * scale[j], "derivative {j} at mid-cell: error {:e} vs scale {:e}", err[j], scale[j]);
    }
    let d = tempfile::tempdir().unwrap();
    let pts = [(0.0, 0.0), (1.0, 2e-3), (1.5, -1e-3), (3.0, 4e-3), (3.2, 0.0)];
    let text: String =
        std::iter::once("x_m,z_m\n".to_string()).chain(pts.iter().map(|(x, z)| format!("{x},{z}\n"))).collect();
    let f = csv(d.path(), "mid.csv", &text);
    let prof = build(json!({"kind": "profile", "file": f}), 10.0);
    for w in pts.windows(2) {
        let ((x0, z0), (x1, z1)) = (w[0], w[1]);
        let s = prof.at(0.5 * (x0 + x1));
        assert!((s.r - 0.5 * (z0 + z1)).abs() < 1e-15, "mid of [{x0}, {x1}]: {s:?}");
        assert!((s.r1 - (z1 - z0) / (x1 - x0)).abs() < 1e-12, "slope of [{x0}, {x1}]: {s:?}");
    }
}

#[test]
fn a_seed_gives_one_profile_and_different_seeds_different_ones() {
    let a = random("german_low", 1.0, 50.0, 11, 80.0, 10.0);
    let b = random("german_low", 1.0, 50.0, 11, 80.0, 10.0);
    let c = random("german_low", 1.0, 50.0, 12, 80.0, 10.0);
    let xs: Vec<f64> = (0..800).map(|i| i as f64 * 0.1).collect();
    assert!(xs.iter().all(|&x| a.at(x) == b.at(x)), "same seed, different profiles");
    let differ = xs.iter().filter(|&&x| (a.at(x).r - c.at(x).r).abs() > 1e-3 * a.rms(10.0, 70.0)).count();
    assert!(differ > 700, "seeds 11 and 12 agree at {} of 800 points", 800 - differ);
    // A float seed without a fraction (what a `range` sweep writes) is the same seed.
    let d = build(
        json!({"kind": "random", "spectrum": "german_low", "wavelength_min": 1.0, "wavelength_max": 50.0,
               "seed": 11.0, "ramp_length": 10.0}),
        80.0,
    );
    assert!(xs.iter().all(|&x| a.at(x) == d.at(x)));
}

/// A regression vector, not a validation: r at five positions for seed 20261215, committed
/// when the generator was written. It changes only if the generator, the bin layout or the
/// interpolation changes (then docs/irregularity.md's reproducibility promise is broken for
/// old seeds: say so in the change), or on a platform whose `cos`/`sin` differ in the last
/// bits (then the values agree to ~1e-13 relative, within the tolerance).
#[test]
fn committed_test_vector_for_one_seed() {
    let irr = build(
        json!({"kind": "random", "spectrum": "german_low", "wavelength_min": 1.0, "wavelength_max": 50.0,
               "seed": 20261215u64}),
        81.55,
    );
    let expected = [
        (10.0, 8.385900683286529e-4),
        (23.7, 3.209296655384557e-4),
        (40.775, -1.080933336188838e-3),
        (55.01, 3.048612847875405e-4),
        (70.3, -1.784935784530504e-3),
    ];
    let got: Vec<String> = expected.iter().map(|(x, _)| format!("({x}, {:.15e})", irr.at(*x).r)).collect();
    for (x, r) in expected {
        // 12 digits of a value of order 1 mm.
        assert!((irr.at(x).r - r).abs() <= 1e-15, "r({x}): got {}", got.join(", "));
    }
}

#[test]
fn random_profile_bad_values_are_named() {
    let base = |extra: serde_json::Value| {
        let mut v = json!({"kind": "random", "spectrum": "german_low", "wavelength_min": 1.0,
                           "wavelength_max": 50.0, "seed": 1});
        v.as_object_mut().unwrap().extend(extra.as_object().unwrap().clone());
        v
    };
    let e = invalid(base(json!({"wavelength_min": 60.0})), 100.0);
    assert!(e.contains("track.irregularity.wavelength_max: must be > wavelength_min (60 m), got 50"), "{e}");
    let e = invalid(base(json!({"wavelength_min": 0.0})), 100.0);
    assert!(e.contains("track.irregularity.wavelength_min: must be a finite number > 0, got 0"), "{e}");
    let e = invalid(base(json!({"components": 0})), 100.0);
    assert!(e.contains("track.irregularity.components: must be an integer in [1, 100000], got 0"), "{e}");
    let e = invalid(base(json!({"ramp_length": 60.0})), 100.0);
    assert!(e.contains("track.irregularity.ramp_length: must be > 0 and at most track.length/2 (50 m), got 60"), "{e}");
    let e = invalid(base(json!({"wavelength_min": 1e-4})), 1000.0);
    assert!(e.contains("track.irregularity.wavelength_min: is too short for track.length (1000 m)"), "{e}");
    // Format errors (serde) carry the path too.
    let model = |irr: serde_json::Value| {
        json!({"track": {"length": 10.0, "rail": {"bending_stiffness": 1.0, "mass_per_length": 1.0},
                         "pads": {"stiffness": 1.0, "spacing": 0.6}, "irregularity": irr},
               "train": {"speed": 1.0, "vehicles": []}})
    };
    let fmt = |irr| trackdyn_solver::ModelParams::from_json_value(&model(irr)).unwrap_err().to_string();
    let e = fmt(base(json!({"seed": 1.5})));
    assert!(e.contains("track.irregularity: seed: must be an integer >= 0, got 1.5"), "{e}");
    let e = fmt(base(json!({"seed": -3})));
    assert!(e.contains("must be an integer >= 0, got -3"), "{e}");
    let e = fmt(base(json!({"spectrum": "german_medium"})));
    assert!(e.contains("track.irregularity: spectrum: must be one of") && e.contains("got \"german_medium\""), "{e}");
    for known in ["german_low", "german_high", "fra_class_1", "fra_class_6"] {
        assert!(e.contains(known), "{e}: does not list {known}");
    }
}

// ---------------------------------------------------------------------------------------
// Profile files

fn csv(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn profile_file_round_trip_and_linear_interpolation() {
    let d = tempfile::tempdir().unwrap();
    let pts = [(2.0, 0.0), (2.5, 1e-3), (3.25, -0.5e-3), (4.0, 0.0)];
    let text: String =
        std::iter::once("x_m,z_m\n".to_string()).chain(pts.iter().map(|(x, z)| format!("{x},{z}\n"))).collect();
    let f = csv(d.path(), "p.csv", &format!("# a comment\n{text}\n"));
    let irr = build(json!({"kind": "profile", "file": f}), 10.0);
    for (x, z) in pts {
        assert_eq!(irr.at(x).r, z, "round trip at {x}");
    }
    // Between the points: the straight line; its slope; no curvature.
    let s = irr.at(2.9);
    let slope = (-0.5e-3 - 1e-3) / 0.75;
    assert!((s.r - (1e-3 + slope * 0.4)).abs() < 1e-18, "{s:?}");
    assert!((s.r1 - slope).abs() < 1e-15 && s.r2 == 0.0, "{s:?}");
    assert_eq!(irr.at(1.99), Default::default());
    assert_eq!(irr.at(4.01), Default::default());
    assert!(!irr.has_curvature());
    // Twice the smallest spacing (0.5 m).
    assert_eq!(irr.shortest_wavelength(), Some(1.0));
    // RMS of the piecewise-linear profile: ∫ of a linear piece squared is Δx·(a² + ab + b²)/3.
    let sq: f64 =
        pts.windows(2).map(|w| (w[1].0 - w[0].0) * (w[0].1 * w[0].1 + w[0].1 * w[1].1 + w[1].1 * w[1].1) / 3.0).sum();
    let want = (sq / 4.0).sqrt();
    assert!((irr.rms(1.0, 5.0) / want - 1.0).abs() < 1e-12, "{} vs {want}", irr.rms(1.0, 5.0));
}

#[test]
fn profile_file_errors_name_the_field_the_problem_and_the_line() {
    let d = tempfile::tempdir().unwrap();
    let err = |text: &str| {
        let f = csv(d.path(), "bad.csv", text);
        invalid(json!({"kind": "profile", "file": f}), 10.0)
    };
    let missing = d.path().join("none.csv").to_string_lossy().into_owned();
    let e = invalid(json!({"kind": "profile", "file": missing}), 10.0);
    assert!(e.contains("track.irregularity.file: cannot be read") && e.contains("none.csv"), "{e}");
    let e = err("x,z\n0,0\n1,0\n");
    assert!(e.contains("track.irregularity.file:") && e.contains("line 1: the header must be `x_m,z_m`"), "{e}");
    let e = err("x_m,z_m\n0,0\n1,1e-3\n1,0\n");
    assert!(e.contains("line 4: x_m must be strictly increasing (previous 1), got 1"), "{e}");
    let e = err("x_m,z_m\n0,0\n1,NaN\n2,0\n");
    assert!(e.contains("line 3: z_m must be a finite number, got `NaN`"), "{e}");
    let e = err("x_m,z_m\n0,0\ninf,0\n");
    assert!(e.contains("line 3: x_m must be a finite number, got `inf`"), "{e}");
    let e = err("x_m,z_m\n0,0\n1;0\n");
    assert!(e.contains("line 3: expected two numbers `x_m,z_m`"), "{e}");
    let e = err("x_m,z_m\n0,1e-3\n1,0\n");
    assert!(e.contains("z_m must be 0 at the first point") && e.contains("got 0.001"), "{e}");
    let e = err("x_m,z_m\n0,0\n");
    assert!(e.contains("must hold at least two points, got 1 point(s)"), "{e}");
    let e = err("");
    assert!(e.contains("must hold the header `x_m,z_m`"), "{e}");
    // The amplitude bound (0.05 m, docs/irregularity.md) on |z|: a point just beyond it, of
    // either sign, is refused with its value; a point exactly at it is taken.
    for z in ["-0.0500001", "0.0500001"] {
        let e = err(&format!("x_m,z_m\n0,0\n1,{z}\n2,0\n"));
        assert!(e.contains("z_m must be at most 0.05 m in magnitude") && e.contains(&format!("got {z}")), "{e}");
    }
    let f = csv(d.path(), "edge.csv", "x_m,z_m\n0,0\n1,-0.05\n2,0.05\n3,0\n");
    assert_eq!(build(json!({"kind": "profile", "file": f}), 10.0).at(2.0).r, 0.05);
}

/// Through the model-file reader: a relative `file` is found beside the model file, whatever
/// the current directory, and the track carries the profile.
#[test]
fn profile_file_path_is_relative_to_the_model_file() {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir(d.path().join("m")).unwrap();
    csv(&d.path().join("m"), "dip.csv", "x_m,z_m\n0,0\n5,1e-3\n10,0\n");
    let model = json!({
        "track": {"length": 20.0, "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "spacing": 0.6},
                  "irregularity": {"kind": "profile", "file": "dip.csv"}},
        "train": {"speed": 20.0, "contact": {"law": "linear", "stiffness": 1.0e9},
                  "vehicles": [{"type": "moving_force", "load": 1e5}]}
    });
    let file = d.path().join("m").join("model.json");
    std::fs::write(&file, model.to_string()).unwrap();
    let m = trackdyn_study::model_file::load_model(&file, &[]).expect("model loads");
    let irr = m.track().irregularity().expect("the track carries the irregularity");
    assert!((irr.at(2.5).r - 0.5e-3).abs() < 1e-18);
}

/// A study with an inline model: the file is found beside the study file, and a seed sweep
/// written as a `range` (floats) expands to one profile per seed.
#[test]
fn studies_resolve_profile_files_and_sweep_seeds() {
    let d = tempfile::tempdir().unwrap();
    csv(d.path(), "dip.csv", "x_m,z_m\n0,0\n5,1e-3\n10,0\n");
    let track = |irr: serde_json::Value| {
        json!({"length": 20.0, "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
               "pads": {"stiffness": 1.177e8, "spacing": 0.6}, "irregularity": irr})
    };
    // A profile file has no curvature: the rigid contact law refuses it, a contact spring not.
    let train = json!({"speed": 20.0, "contact": {"law": "linear", "stiffness": 1.0e9},
                       "vehicles": [{"type": "moving_force", "load": 1e5}]});
    let study =
        json!({"name": "p", "model": {"track": track(json!({"kind": "profile", "file": "dip.csv"})), "train": train}});
    let file = d.path().join("study.json");
    std::fs::write(&file, study.to_string()).unwrap();
    let s = trackdyn_study::sweep::Study::load(&file).expect("study loads");
    let m = s.runs[0].params.validate().expect("the profile is found beside the study file");
    assert!((m.track().irregularity().unwrap().at(2.5).r - 0.5e-3).abs() < 1e-18);

    let random =
        json!({"kind": "random", "spectrum": "fra_class_5", "wavelength_min": 1.0, "wavelength_max": 10.0, "seed": 0});
    let study = json!({"name": "mc", "model": {"track": track(random), "train": train},
                       "sweep": {"parameter": "track.irregularity.seed", "range": {"start": 1, "stop": 3, "step": 1}}});
    std::fs::write(&file, study.to_string()).unwrap();
    let s = trackdyn_study::sweep::Study::load(&file).expect("study loads");
    let profiles: Vec<f64> =
        s.runs.iter().map(|r| r.params.validate().unwrap().track().irregularity().unwrap().at(9.3).r).collect();
    assert_eq!(profiles.len(), 3);
    assert!(profiles[0] != profiles[1] && profiles[1] != profiles[2], "{profiles:?}");
}

/// A profile of more than 1,000,000 points is refused by its point count (and a file beyond
/// 64 MiB by its size, before it is read), naming the file, not the train speed.
#[test]
fn a_profile_with_too_many_points_names_the_file() {
    let mut text = String::from("x_m,z_m\n");
    for i in 0..=1_000_001u32 {
        text.push_str(&format!("{}e-3,0\n", i));
    }
    let d = tempfile::tempdir().unwrap();
    let f = csv(d.path(), "long.csv", &text);
    let e = invalid(json!({"kind": "profile", "file": f}), 2000.0);
    assert!(e.contains("track.irregularity.file") && e.contains("must hold at most 1000000 points"), "{e}");
    let big = d.path().join("big.csv");
    std::fs::File::create(&big).unwrap().set_len(65 << 20).unwrap();
    let e = invalid(json!({"kind": "profile", "file": big.to_string_lossy()}), 2000.0);
    assert!(e.contains("track.irregularity.file: cannot be read") && e.contains("more than the 67108864 bytes"), "{e}");
}
