//! The contact laws against the rigid law they must approach, and against themselves:
//! - a linear contact spring k_H → ∞ approaches the rigid contact, with the difference falling
//!   like 1/k_H (the contact spring in series with the track's much softer dynamic stiffness
//!   shifts the coupled response by about k_track/k_H);
//! - the linear law's compression is F/k_H at every step, so its largest compression is the
//!   largest force over k_H;
//! - the Hertz law: the largest force is C_H·δ^(3/2) of the largest compression, which lies
//!   above the static compression (P/C_H)^(2/3) of the static wheel load P.

use serde_json::{Value, json};
use trackdyn_solver::{ModelParams, Results, simulate};

/// The report's track cut to two slab panels (9.6 m) with a 0.2 mm × 1 m cosine dip at its
/// midpoint (a strong dynamic response, so that the laws' differences stand out of the time
/// discretisation's), the report's quarter car at 50 m/s, one fixed time step for every law (5e-6 s: 7 steps per period of the stiffest spring's 26.8 kHz
/// contact mode, 400 per period of the 1 kHz one of k_H = 1e9 N/m).
fn model(contact: Value) -> Value {
    json!({
        "track": {"length": 9.6,
                  "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "damping": 0.0, "spacing": 0.6},
                  "slab": {"bending_stiffness": 2.06e10, "mass_per_length": 1067.0, "panel_length": 4.8},
                  "foundation": {"stiffness": 2.823e9, "damping": 0.0},
                  "irregularity": {"kind": "cosine_dip", "depth": 2.0e-4, "length": 1.0, "centre": 4.8}},
        "train": {"speed": 50.0, "contact": contact, "vehicles": [
            {"type": "sprung_mass", "load": 99939.375, "sprung_mass": 1520.0, "stiffness": 1.18e6,
             "damping": 3.92e4, "wheel_mass": 1780.0}]},
        "solver": {"time_step": 5.0e-6},
        "output": {"evaluation_window": [0.25, 0.75]}
    })
}

fn run(contact: Value) -> Results {
    let m = ModelParams::from_json_value(&model(contact)).unwrap().validate().unwrap();
    simulate(&m).unwrap().results
}

#[test]
#[allow(clippy::print_stderr)] // the measured differences, shown with --nocapture
fn a_stiff_linear_spring_approaches_the_rigid_contact_like_one_over_k() {
    let rigid = run(json!({"law": "rigid"}));
    let mut diffs = vec![];
    for k in [1e9, 1e10, 1e11, 1e12] {
        let r = run(json!({"law": "linear", "stiffness": k, "separation": false}));
        let d_force = (r.contact_force_max_n - rigid.contact_force_max_n).abs() / rigid.contact_force_static_n;
        let d_defl = (r.rail_deflection_max_m - rigid.rail_deflection_max_m).abs() / rigid.rail_deflection_static_m;
        eprintln!("k_H = {k:e} N/m: |ΔF max|/F static = {d_force:.3e}, |ΔR_d|/R_s = {d_defl:.3e}");
        diffs.push((d_force, d_defl));
        // δ = F/k at every step: the largest compression is the largest force over k (to the
        // round-off of the small system's solve, ~1e-12 of the compression).
        let dmax = r.wheel_maxima.contact_compression_max_m;
        assert!((dmax * k / r.contact_force_max_n - 1.0).abs() < 1e-9, "k = {k:e}: δ max {dmax:e}");
    }
    // 1/k while the spring is the softer part: from 1e9 to 1e10 N/m the differences fall by
    // about ten (measured 11 and 13; at least 5 asked). From 1e11 N/m on they reach the floor of
    // the time discretisation, the two formulations' own difference at this step (the stiff
    // spring's 8–27 kHz mode is resolved by only 7–23 steps; measured 1.4e-3 and 2.9e-3 of the
    // static load in the peak force, 5e-5 and 3e-4 of R_s in the deflection): below 3e-3 and 1e-3.
    assert!(diffs[1].0 < diffs[0].0 / 5.0 && diffs[1].1 < diffs[0].1 / 5.0, "not converging like 1/k: {diffs:?}");
    for d in &diffs[2..] {
        assert!(d.0 < 3e-3 && d.1 < 1e-3, "a stiff spring is not rigid: {diffs:?}");
    }
}

#[test]
fn the_hertz_law_holds_between_the_largest_force_and_compression() {
    let c_h = 8.0e10;
    let r = run(json!({"law": "hertz", "coefficient": c_h}));
    let w = &r.wheels[0];
    let p = w.contact_force_static_n;
    // The static wheel load of the quarter car: the carried load and both masses' weights.
    assert!((p - (99939.375 + (1520.0 + 1780.0) * 9.81)).abs() < 1e-6 * p);
    // The compression oscillates about (P/C_H)^(2/3): the largest one, over the dip, is above it
    // and below the 1.3·d0 of a force 1.5 times the static load (the dip's peak force here is
    // 1.2 times it).
    let d0 = (p / c_h).powf(2.0 / 3.0);
    let dmax = w.maxima.contact_compression_max_m;
    assert!(dmax > d0 && dmax < 1.5f64.powf(2.0 / 3.0) * d0, "δ max {dmax:e} vs static {d0:e}");
    // At every step δ and F obey the law: the largest force is C_H·δmax^(3/2) (Newton's
    // tolerance: 1e-10 of the wheel load).
    assert!((c_h * dmax.powf(1.5) / w.contact_force_max_n - 1.0).abs() < 1e-8, "{w:?}");
    assert!(!r.loss_of_contact);
}
