//! Zones along the track, against references the zones code does not produce:
//! - a zone that repeats the track's own values changes nothing, to the bit (the uniform
//!   track's run is the reference);
//! - the static deflection of a rail on a Winkler foundation with a stiffness step (a zone of
//!   the other modulus reaching the track end), under a point load at several distances from
//!   the step, against the closed-form solution of a beam on a two-modulus foundation: the
//!   exponential–trigonometric solution on each side of the step and of the load, with w, w′,
//!   w″, w‴ continuous at the step and the shear jump P at the load (docs/zones.md, "The
//!   two-modulus beam"), its eight constants solved here by Gaussian elimination.

use crate::common;
use common::model;
use serde_json::json;
use trackdyn_solver::{ModelParams, simulate};

const EI: f64 = 1.26e7; // report rail [N·m²]
const M: f64 = 60.0; // [kg/m]
const K1: f64 = 1.177e8 / 0.6; // report pads smeared [N/m²], x < step
const P: f64 = 1.0e5; // [N]

/// The four homogeneous solutions of EI·w⁗ + k·w = 0 about the origin `o`, with their first
/// three derivatives: e^{±λξ}cos λξ, e^{±λξ}sin λξ (ξ = x − o), as rows [w, w′, w″, w‴].
fn basis(l: f64, o: f64, x: f64) -> [[f64; 4]; 4] {
    let xi = x - o;
    let mut out = [[0.0; 4]; 4];
    for (b, (s, trig)) in [(1.0, 0), (1.0, 1), (-1.0, 0), (-1.0, 1)].into_iter().enumerate() {
        // f = e^{sλξ}·(cos λξ | sin λξ) written as Re/Im of e^{(s + i)λξ}: the n-th
        // derivative is Re/Im of ((s + i)λ)^n e^{(s + i)λξ}.
        let (mut zr, mut zi) = (1.0, 0.0); // ((s + i)λ)^n
        let (er, ei) = ((s * l * xi).exp() * (l * xi).cos(), (s * l * xi).exp() * (l * xi).sin());
        for row in &mut out {
            let (vr, vi) = (zr * er - zi * ei, zr * ei + zi * er);
            row[b] = if trig == 0 { vr } else { vi };
            let (nr, ni) = (zr * s * l - zi * l, zr * l + zi * s * l);
            zr = nr;
            zi = ni;
        }
    }
    out
}

/// Deflection of an infinite beam EI on a foundation of modulus k1 for x < 0 and k2 for
/// x > 0 under a point load P at x = a, at x. Three stretches: beyond the load and the step on
/// either side only the two decaying solutions, between them all four; eight constants from
/// w, w′, w″, w‴ continuous at the step and w, w′, w″ continuous with w‴ jumping by P/EI at the
/// load.
fn two_modulus(k1: f64, k2: f64, a: f64, x: f64) -> f64 {
    let (l1, l2) = ((k1 / (4.0 * EI)).powf(0.25), (k2 / (4.0 * EI)).powf(0.25));
    // Stretches: left of min(0, a), between, right of max(0, a); the middle one has the
    // modulus of the side the load is on.
    let (lo, hi) = (a.min(0.0), a.max(0.0));
    let lm = if a >= 0.0 { l2 } else { l1 };
    // Unknowns: [left: e^{+}cos, e^{+}sin][middle: 4][right: e^{−}cos, e^{−}sin].
    let left = |x: f64| basis(l1, lo, x).map(|r| [r[0], r[1]]);
    let mid = |x: f64| basis(lm, lo, x);
    let right = |x: f64| basis(l2, hi, x).map(|r| [r[2], r[3]]);
    let mut a_mat = vec![vec![0.0; 8]; 8];
    let mut rhs = vec![0.0; 8];
    // At lo: left = middle (4 rows); at hi: middle = right, with the jump at the load.
    let (ll, ml) = (left(lo), mid(lo));
    let (mh, rh) = (mid(hi), right(hi));
    let load_at_lo = a < 0.0;
    for d in 0..4 {
        a_mat[d][..2].copy_from_slice(&ll[d]);
        for k in 0..4 {
            a_mat[d][2 + k] = -ml[d][k];
            a_mat[4 + d][2 + k] = mh[d][k];
        }
        a_mat[4 + d][6] = -rh[d][0];
        a_mat[4 + d][7] = -rh[d][1];
    }
    // w‴(right of load) − w‴(left of load) = P/EI: rows are (left − right) at lo and
    // (middle − right) at hi.
    if load_at_lo {
        rhs[3] = -P / EI;
    } else {
        rhs[7] = -P / EI;
    }
    let c = common::solve_dense(a_mat, rhs);
    if x < lo {
        left(x)[0][0] * c[0] + left(x)[0][1] * c[1]
    } else if x <= hi {
        (0..4).map(|k| mid(x)[0][k] * c[2 + k]).sum()
    } else {
        right(x)[0][0] * c[6] + right(x)[0][1] * c[7]
    }
}

/// The reference reduces to Hetényi's w = Pλ/(2k)·e^{−λ|x|}(cos λx + sin λ|x|) for one
/// modulus, to round-off (1e-12 of the peak: eight-by-eight elimination of O(1) entries).
#[test]
fn two_modulus_reference_reduces_to_hetenyi() {
    let l = (K1 / (4.0 * EI)).powf(0.25);
    let het = |x: f64| {
        let a = l * x.abs();
        P * l / (2.0 * K1) * (-a).exp() * (a.cos() + a.sin())
    };
    for a in [-1.3, 0.0, 0.7] {
        for x in [-3.0, -1.0, 0.0, 0.4, 2.5] {
            let w = two_modulus(K1, K1, a, x);
            assert!((w - het(x - a)).abs() < 1e-12 * het(0.0), "a = {a}, x = {x}: {w} vs {}", het(x - a));
        }
    }
}

/// A rail on the foundation K1 with a zone of modulus `k2` from the step to the track end.
fn stepped_rail(k2: f64, h: f64) -> trackdyn_solver::Model {
    model(json!({
        "track": {"length": 40.0, "rail": {"bending_stiffness": EI, "mass_per_length": M},
                  "foundation": {"stiffness": K1}, "mesh": {"max_element_length": h},
                  "zones": [{"from": 20.0, "to": 40.0, "foundation": {"stiffness": k2}}]},
        "train": {"speed": 10.0, "vehicles": [{"type": "moving_force", "load": P}]}
    }))
}

/// Static deflection across a stiffness step (ten times softer, and four times stiffer,
/// beyond x = 20 m), a point load at −2, −0.5, 0, 0.3 and 1.5 m from the step: the FE line
/// (semi-infinite ends of each modulus, elements of 0.05 m) matches the two-modulus closed
/// form. Hermite cubics with consistent foundation matrices converge as (λh)⁴: λh ≤ 0.1 here,
/// and the error falls below 1e-4 of the peak (measured: at most 4.1e-7 of the peak), the
/// tolerance of the uniform Hetényi test.
#[test]
fn stiffness_step_matches_two_modulus_beam() {
    for k2 in [K1 / 10.0, 4.0 * K1] {
        let m = stepped_rail(k2, 0.05);
        for a in [-2.0, -0.5, 0.0, 0.3, 1.5] {
            let u = m.track().static_response(&[(20.0 + a, P)]).unwrap();
            let peak = two_modulus(K1, k2, a, a);
            for dx in [-4.0, -1.0, -0.25, 0.0, 0.1, 0.6, 2.0, 5.0] {
                let x = a + dx;
                let w = m.track().rail_deflection(&u, 20.0 + x);
                let r = two_modulus(K1, k2, a, x);
                assert!((w - r).abs() < 1e-4 * peak, "k2 = {k2}, load at {a}, x = {x}: {w} vs {r}");
            }
        }
    }
}

/// The step matters: the deflection under the load on the soft side, 0.3 m past the step, is
/// far (> 20 %) from either uniform track's, so the test above cannot pass with the zone
/// ignored.
#[test]
fn the_step_changes_the_deflection() {
    let soft = two_modulus(K1 / 10.0, K1 / 10.0, 0.3, 0.3);
    let stiff = two_modulus(K1, K1, 0.3, 0.3);
    let m = stepped_rail(K1 / 10.0, 0.05);
    let u = m.track().static_response(&[(20.3, P)]).unwrap();
    let w = m.track().rail_deflection(&u, 20.3);
    assert!((w - soft).abs() > 0.2 * soft && (w - stiff).abs() > 0.2 * stiff, "{w} vs {soft}, {stiff}");
}

/// Every result column of a run, bitwise.
fn bits(p: &ModelParams) -> Vec<(String, u64)> {
    result_bits(&simulate(&p.validate().unwrap()).unwrap().results)
}

/// Every result column of `r` but the wall time and the zones', bitwise, in column order.
fn result_bits(r: &trackdyn_solver::Results) -> Vec<(String, u64)> {
    let mut v: Vec<(String, u64)> = r
        .columns()
        .into_iter()
        .filter(|c| c.name != "wall_time_s")
        .map(|c| {
            let bits = match c.value {
                trackdyn_solver::Value::F64(x) => x.to_bits(),
                trackdyn_solver::Value::U64(n) => n,
                trackdyn_solver::Value::Bool(b) => u64::from(b),
            };
            (c.name.to_string(), bits)
        })
        .collect();
    v.extend(r.extra_columns().into_iter().filter(|c| !c.0.starts_with("zone_")).map(|(n, _, x)| (n, x.to_bits())));
    v
}

/// The report's slab track model (studies/seed-report/model.json) with a time step of 2e-4 s.
fn report_model_coarse() -> serde_json::Value {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../studies/seed-report/model.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["solver"]["time_step"] = json!(2.0e-4);
    v
}

/// A zone that repeats the track's own values, its boundaries at pads (so the mesh is the
/// same), gives bit for bit the results of the track without it: the report's slab track at
/// 37 m/s, over the probe's panel (joint to joint), every layer repeated, and one at the start of the track, which the semi-infinite end takes.
#[test]
fn a_zone_of_the_base_values_changes_nothing() {
    let mut v = report_model_coarse();
    let base = ModelParams::from_json_value(&v).unwrap();
    v["track"]["zones"] = json!([
        {"from": 38.375, "to": 43.175,
         "pads": {"stiffness": 1.177e8, "damping": 0.0},
         "foundation": {"stiffness": 2.823e9, "damping": 0.0},
         "slab": {"bending_stiffness": 2.06e10, "mass_per_length": 1067.0},
         "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0}},
        {"from": 0.0, "to": 2.075, "pads": {"stiffness": 1.177e8}}
    ]);
    let zoned = ModelParams::from_json_value(&v).unwrap();
    assert_eq!(base.validate().unwrap().track().ndof(), zoned.validate().unwrap().track().ndof());
    assert_eq!(bits(&base), bits(&zoned));
}

/// A run that watches none of the peaks over many places (a study whose `outputs` leave them
/// out) gives NaN for those three, no zone or sleeper results, and every other result bit for
/// bit as the run that watches everything: the report's slab track at 37 m/s with a soft zone
/// under the probe.
#[test]
fn a_run_watching_fewer_peaks_keeps_the_others_bit_for_bit() {
    use trackdyn_solver::{RunOptions, Watch, simulate_with};
    let mut v = report_model_coarse();
    v["track"]["zones"] = json!([{"from": 38.375, "to": 43.175, "pads": {"stiffness": 6.0e7}}]);
    let m = ModelParams::from_json_value(&v).unwrap().validate().unwrap();
    let all = simulate_with(&m, RunOptions::default()).unwrap().results;
    let none = Watch { pad_force: false, slab_deflection: false, foundation_load: false, parts: false };
    let few = simulate_with(&m, RunOptions { watch: none, ..RunOptions::default() }).unwrap().results;
    assert_eq!(all.zones.len(), 1, "the zone is watched when asked for");
    assert!(all.pad_force_max_n > 0.0 && all.slab_deflection_max_m > 0.0 && all.foundation_load_max_n_m > 0.0);
    assert!(few.zones.is_empty() && few.sleepers.is_none());
    let dropped = ["pad_force_max_n", "slab_deflection_max_m", "foundation_load_max_n_m"];
    let (a, f) = (result_bits(&all), result_bits(&few));
    assert_eq!(a.len(), f.len());
    for ((name, ba), (name_f, bf)) in a.iter().zip(&f) {
        assert_eq!(name, name_f);
        if dropped.contains(&name.as_str()) {
            assert!(f64::from_bits(*bf).is_nan(), "{name} not watched: NaN");
        } else {
            assert_eq!(ba, bf, "{name}");
        }
    }
}
