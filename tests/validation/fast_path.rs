//! The fast path (track factored once, wheels coupled through cached Green's-function columns
//! and a small dense system) against the reference path (the whole coupled Yang & Yau system
//! assembled and factored by faer's sparse LU at every step). Both solve the same linear
//! equations at every step, so they must agree to round-off.

mod common;

/// Agreement of deflections and forces, relative to the column's largest magnitude (see
/// `assert_paths_agree`).
const TOL: f64 = 1e-8;
/// Agreement of body accelerations, relative to max(scale, 1 m/s²).
const ACCEL_TOL: f64 = 1e-6;

use serde_json::{Value, json};
use std::path::PathBuf;
use trackdyn_solver::simulate::{SolvePath, run_with};
use trackdyn_solver::{Model, ModelParams};

fn report_model(overrides: &[(&str, Value)], steps: usize) -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/seed-report/model.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (p, x) in overrides {
        let mut cur = &mut v;
        for part in p.split('.') {
            cur = cur.as_object_mut().unwrap().entry(part).or_insert(json!({}));
        }
        *cur = x.clone();
    }
    ModelParams::from_json_value(&v).unwrap().validate().unwrap().with_steps_at_most(steps)
}

/// Every history column (probe deflection, contact forces, body accelerations) agrees to 1e-8
/// of the column's largest magnitude. The two paths differ only in the order of floating-point
/// operations (a banded LDLᵀ with truncated Green's columns at 1e-17 vs a pivoted sparse LU of
/// the coupled matrix); with cond(K̂) ≈ 1e6 at these time steps, and the Newmark recursion
/// carrying errors forward without growth (it is unconditionally stable), the differences are
/// round-off. Measured over the tests below: up to 4.4e-10, in the probe deflection (in these
/// 400-step runs the wheel is still far from the probe, so the probe's largest deflection is
/// small against the round-off of the whole displacement vector); contact forces up to 3e-10.
/// 1e-8 leaves a margin of 20 for other matrices and platforms while still failing on any
/// modelling difference (a dropped convective term moves the contact force by 1e-3).
/// Body accelerations are recovered as ẍ = a₀x − h_a, which cancels about eight digits here
/// (a₀·x ≈ 1e7 m/s² for a suspension deflection of 0.085 m, ẍ ≈ 0.1 m/s²): the round-off of x
/// appears at ~1e-8–1e-7 of their scale (measured up to 6e-8), and as an absolute floor of
/// ≈ a₀·|x|·ε·√steps ≈ 2e-7 m/s² at dt = 7.5e-5 s (a body standing on the rigid rail ahead of
/// the mesh has only that noise): they are held to 1e-6 of max(scale, 1 m/s²).
#[allow(clippy::print_stderr)] // the measured differences, shown with --nocapture
fn assert_paths_agree(m: &Model, what: &str) {
    let fast = run_with(m, true, SolvePath::Fast).unwrap().history.unwrap();
    let refr = run_with(m, true, SolvePath::Reference).unwrap().history.unwrap();
    assert_eq!(fast.len(), refr.len());
    for ((name, _, a), (_, _, b)) in fast.iter().zip(&refr) {
        let accel = name.contains("acceleration");
        let mut scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
        if accel {
            scale = scale.max(1.0); // the absolute round-off floor below, in m/s² or rad/s²
        }
        let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale;
        let tol = if accel { ACCEL_TOL } else { TOL };
        eprintln!("{what}: {name} differs by {worst:.2e} of its scale");
        assert!(worst < tol, "{what}: {name} differs by {worst:e} of its scale");
    }
}

/// The report's model over its speed range, with and without the convective terms; 400 steps
/// each, the wheel starting in the semi-infinite end zone ahead of the mesh.
#[test]
fn fast_path_equals_reference_over_the_report_speeds() {
    for speed in [10.0, 37.0, 74.0, 150.0] {
        for convective in [true, false] {
            let m = report_model(
                &[
                    ("train.speed", json!(speed)),
                    ("train.start_position", json!(-1.0)),
                    ("solver.convective_terms", json!(convective)),
                ],
                400,
            );
            assert_paths_agree(&m, &format!("V = {speed} m/s, convective {convective}"));
        }
    }
}

/// Several vehicles, two wheels in one element, wheels entering the mesh from the
/// semi-infinite end: the coupling terms between wheels and bodies are exercised.
#[test]
fn fast_path_equals_reference_with_several_wheels() {
    let sprung = |offset: f64| {
        json!({"type": "sprung_mass", "offset": offset, "load": 99939.375, "sprung_mass": 1520.0,
               "stiffness": 1.18e6, "damping": 3.92e4, "wheel_mass": 1780.0})
    };
    let vehicles = json!([
        sprung(0.0),
        {"type": "moving_mass", "offset": 0.05, "mass": 900.0},
        sprung(2.5),
        {"type": "moving_force", "offset": 3.1, "load": 5.0e4}
    ]);
    // Several wheels default to HHT-α with ρ∞ = 0.9; average acceleration (1) and strong
    // dissipation (0.6) are held to the same agreement.
    for rho in [None, Some(1.0), Some(0.6)] {
        let mut o = vec![("train.speed", json!(60.0)), ("train.vehicles", vehicles.clone())];
        if let Some(r) = rho {
            o.push(("solver.spectral_radius", json!(r)));
        }
        let m = report_model(&o, 600);
        assert_paths_agree(&m, &format!("four vehicles, spectral radius {rho:?}"));
    }
}

/// Two full cars (10 DOF each, four wheelsets coupled through bogies and the body), entering
/// from the semi-infinite zone: the path that couples several wheels to one rigid body.
#[test]
fn fast_path_equals_reference_for_a_two_car_train() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/trains/report-car.json");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut train = v["train"].clone();
    train["vehicles"][0]["count"] = json!(2);
    train["speed"] = json!(60.0);
    let m = report_model(&[("train", train)], 800);
    assert_paths_agree(&m, "two cars");
}
