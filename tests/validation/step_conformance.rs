//! The step contract's conformance matrix: the fast path (track factored once, wheels coupled
//! through cached Green's-function columns and a small dense system) against the reference
//! path (the whole coupled Yang & Yau system assembled and factored by faer's sparse LU at
//! every step) over every combination of
//! {smooth rail, cosine dip, random profile, wheel flat} × {rigid, linear, Hertz contact} ×
//! {Newmark average acceleration, HHT-α} × {sprung mass, car, two-car consist}.
//! Both solve the same linear equations at every step, so in every cell they either agree to
//! round-off or one of them refuses the model with the capability error before the first
//! step ([`SolverError::Unsupported`]): no cell may give a different answer silently.
//!
//! The runs are short (the wheels enter from the semi-infinite end zone and pass the
//! irregularity's first metre; about 600 steps) so that the whole matrix takes seconds.

use crate::common;

use serde_json::{Value, json};
use std::path::PathBuf;
use trackdyn_solver::{Model, ModelParams, RunOptions, SolvePath, SolverError, simulate_with};

/// Agreement of deflections and forces, relative to the column's largest magnitude (see
/// `assert_paths_agree`).
const TOL: f64 = 1e-8;
/// Agreement of body accelerations, relative to max(scale, 1 m/s²).
const ACCEL_TOL: f64 = 1e-6;

/// Distance the train's front travels in each run [m]: from 0.5 m ahead of the mesh over the
/// dip (centred at 0.5 m, 1 m long) and the random profile's ramp (0.5 m).
const TRAVEL: f64 = 1.5;

const SURFACES: [&str; 4] = ["smooth", "cosine dip", "random profile", "wheel flat"];
const CONTACTS: [&str; 3] = ["rigid", "linear", "hertz"];
/// (name, spectral radius ρ∞): 1 is Newmark's average acceleration.
const INTEGRATORS: [(&str, f64); 2] = [("Newmark", 1.0), ("HHT-α", 0.8)];

fn read_json(rel: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn irregularity(surface: &str) -> Option<Value> {
    match surface {
        "smooth" | "wheel flat" => None,
        // The 0.5 mm × 1 m dip at 40 m/s that once separated the paths (contact force max
        // 1.992e5 N fast against 1.363e5 N on a reference path that ignored the surface).
        "cosine dip" => Some(json!({"kind": "cosine_dip", "depth": 5.0e-4, "length": 1.0, "centre": 0.5})),
        "random profile" => Some(json!({"kind": "random", "spectrum": "german_high", "wavelength_min": 0.5,
                                        "wavelength_max": 10.0, "seed": 7, "components": 200,
                                        "ramp_length": 0.5})),
        _ => unreachable!(),
    }
}

fn vehicles(kind: &str) -> Value {
    let report = read_json("../studies/seed-report/model.json");
    let car = read_json("../studies/trains/report-car.json");
    match kind {
        "sprung mass" => report["train"]["vehicles"].clone(),
        "car" => car["train"]["vehicles"].clone(),
        "two-car consist" => {
            let mut v = car["train"]["vehicles"].clone();
            v[0]["count"] = json!(2);
            v
        }
        _ => unreachable!(),
    }
}

/// The report's model on its track cut to four slab panels (19.2 m).
fn short_report() -> Value {
    let mut v = read_json("../studies/seed-report/model.json");
    v["track"]["length"] = json!(19.2);
    v
}

/// The short track at 40 m/s, the leading wheel starting 0.5 m ahead of the mesh, cut to the
/// steps that take it `TRAVEL` metres.
fn cell(surface: &str, law: &str, rho: f64, vehicle: &str) -> Model {
    let mut v = short_report();
    if let Some(irr) = irregularity(surface) {
        v["track"]["irregularity"] = irr;
    }
    if surface == "wheel flat" {
        // A 60 mm flat on the leading wheel (R = 0.43 m, 0.52 mm deep), meeting the rail 0.3 m
        // into the mesh: one impact in the run.
        v["train"]["wheel_defects"] = json!([{"kind": "flat", "wheel": 0, "length": 0.06, "radius": 0.43, "at": 0.3}]);
        if law == "rigid" {
            // The step of the flat's passage, 1/(80·V/l) = 1.875e-5 s rounded down onto the
            // grid: 2^(−252/16) s. The automatic rule would also resolve the jump of the flat's
            // curvature, which the rigid law imposes on the wheel, with a step of about 2e-7 s:
            // the paths' round-off then grows with a₀ = 4/dt² past the tolerance below, which
            // holds for steps above about 1.2e-5 s; path agreement needs no accurate step.
            v["solver"]["time_step"] = json!(2f64.powf(-252.0 / 16.0));
        }
    }
    v["train"]["speed"] = json!(40.0);
    v["train"]["contact"] = common::contact(law);
    v["train"]["vehicles"] = vehicles(vehicle);
    v["solver"]["spectral_radius"] = json!(rho);
    let lead = common::model(v.clone()).train().system().wheel_offset.iter().copied().fold(f64::INFINITY, f64::min);
    v["train"]["start_position"] = json!(lead - 0.5);
    let m = ModelParams::from_json_value(&v).unwrap().validate().unwrap();
    let steps = (TRAVEL / (40.0 * m.solver().dt())).ceil() as usize;
    m.with_steps_at_most(steps)
}

/// A run's time histories: (name, unit, samples) per column.
type Histories = Vec<(String, &'static str, Vec<f64>)>;

fn history(m: &Model, path: SolvePath) -> Result<Histories, SolverError> {
    simulate_with(m, RunOptions { history: true, path, ..Default::default() })
        .map(|o| o.history.expect("history asked for"))
}

/// Every history column (probe deflection, contact forces, body accelerations) agrees to 1e-8
/// of the column's largest magnitude. The two paths differ only in the order of floating-point
/// operations (a banded LDLᵀ with truncated Green's columns at 1e-17 vs a pivoted sparse LU of
/// the coupled matrix); with cond(K̂) ≈ 1e6 at these time steps, and the Newmark recursion
/// carrying errors forward without growth (it is unconditionally stable), the differences are
/// round-off: measured up to 4.4e-10 on the smooth rail and the same order over the
/// irregularities. 1e-8 leaves a margin of 20 for other matrices and platforms while still
/// failing on any modelling difference (a dropped convective term moves the contact force by
/// 1e-3, an ignored 0.5 mm dip by 0.3). The wheel-flat cells of the car and the consist are the
/// exception, at 4.4e-9 to 5.1e-9 (a margin of 2): not because of the flat but because of the
/// time step it sets, dt = 1.8e-5 s against 1.5–1.8e-4 s in the other cells. Every wheel's
/// contact force then differs between the paths by about 6e-4 N, the lead wheel's under its
/// 3–5e5 N impacts (2e-9 of that scale) as much as the trailing bogie's, which stands on the
/// rigid rail ahead of the mesh at its static 132 kN and so has the smallest scale (4.4e-9);
/// the smooth rail run at the same dt gives the same, 5.1e-9 for the car and 5.0e-9 for the
/// consist (and 1.3e-10 at its own dt). The inertia terms enter through a₀ = 4/dt² times the
/// displacements of masses of up to 40.75 t, whose round-off grows as the step shrinks (about
/// as dt^-1.6 over this decade): a cell with these vehicles at a step below about 1.2e-5 s would
/// need a tolerance scaled by a₀, as the accelerations have below. Body accelerations are recovered as ẍ = a₀x − h_a,
/// which cancels about eight digits here (a₀·x ≈ 1e7 m/s² for a suspension deflection of
/// 0.085 m, ẍ ≈ 0.1 m/s²): the round-off of x appears at ~1e-8–1e-7 of their scale, and as an
/// absolute floor of ≈ a₀·|x|·ε·√steps ≈ 2e-7 m/s² (a body standing on the rigid rail ahead
/// of the mesh has only that noise): they are held to 1e-6 of max(scale, 1 m/s², 1e-8·a₀). The
/// last term is that floor at steps shorter than these (a₀ = 4/dt² grows as the step shrinks):
/// the wheel flat's 60 mm at 40 m/s sets dt = 1.9e-5 s, a₀ = 1.1e10 s⁻², and the recovered
/// accelerations then differ by quanta of a₀·|x|·ε ≈ 3e-6 m/s² (measured 2.9e-6 and 3.8e-6 m/s²
/// on the car and the consist).
#[allow(clippy::print_stderr)] // the measured differences, shown with --nocapture
fn assert_paths_agree(m: &Model, what: &str) -> Histories {
    let fast = history(m, SolvePath::Fast).unwrap();
    let refr = history(m, SolvePath::Reference).unwrap();
    assert_eq!(fast.len(), refr.len());
    let mut worst_of_cell = 0.0f64;
    for ((name, _, a), (_, _, b)) in fast.iter().zip(&refr) {
        let accel = name.contains("acceleration");
        let mut scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
        if accel {
            // The absolute round-off floor above, in m/s² or rad/s².
            scale = scale.max(1.0).max(1e-8 * 4.0 / m.solver().dt().powi(2));
        }
        let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale;
        let tol = if accel { ACCEL_TOL } else { TOL };
        assert!(worst < tol, "{what}: {name} differs by {worst:e} of its scale");
        if !accel {
            worst_of_cell = worst_of_cell.max(worst);
        }
    }
    eprintln!("{what}: agree, deflections and forces within {worst_of_cell:.2e} of their scale");
    fast
}

/// The largest difference of the leading wheel's contact force between two runs, relative to
/// its largest magnitude in `b` [-].
fn lead_force_difference(a: &Histories, b: &Histories) -> f64 {
    let (fa, fb) = (common::column(a, "wheel_0.contact_force_n"), common::column(b, "wheel_0.contact_force_n"));
    let scale = fb.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    fa.iter().zip(fb).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

/// The reference path refuses the model before the first step with the capability error
/// naming the field, and the fast path, which implements it, takes the same model.
#[allow(clippy::print_stderr)]
fn assert_refused(m: &Model, what: &str, field: &str) {
    match history(m, SolvePath::Reference) {
        Err(SolverError::Unsupported { solver: "reference path", field: f, .. }) if f == field => {}
        other => panic!("{what}: the reference path must refuse {field}, got {other:?}"),
    }
    assert!(history(&m.with_steps_at_most(20), SolvePath::Fast).is_ok(), "{what}: the fast path refused it");
    eprintln!("{what}: refused by the reference path ({field})");
}

/// One vehicle's part of the matrix: every surface, contact law and integrator. A cell over
/// an irregularity must also differ from the smooth rail's (the leading wheel's contact force
/// by more than 1 % of its largest value: the 0.5 mm dip moves it by tens of per cent, the
/// random profile by several), so that the matrix cannot pass with the wheels never meeting
/// the surface.
fn conformance(vehicle: &str) {
    for (integrator, rho) in INTEGRATORS {
        let mut smooth = None;
        for surface in SURFACES {
            for law in CONTACTS {
                let m = cell(surface, law, rho, vehicle);
                let what = format!("{vehicle}, {surface}, {law} contact, {integrator}");
                if law != "rigid" {
                    assert_refused(&m, &what, "train.contact.law");
                    continue;
                }
                let h = assert_paths_agree(&m, &what);
                match &smooth {
                    None => smooth = Some(h),
                    Some(s) => {
                        let d = lead_force_difference(&h, s);
                        assert!(d > 0.01, "{what}: the surface moved the contact force by only {d:e}");
                    }
                }
            }
        }
    }
}

#[test]
fn step_paths_conform_for_a_sprung_mass() {
    conformance("sprung mass");
}

#[test]
fn step_paths_conform_for_a_car() {
    conformance("car");
}

#[test]
fn step_paths_conform_for_a_two_car_consist() {
    conformance("two-car consist");
}

/// The report's model (on the short track) over its speed range, with and without the
/// convective terms, on the smooth rail: 400 steps each, the wheel starting in the
/// semi-infinite end zone ahead of the mesh (the speeds and the convective switch are not in
/// the matrix above).
#[test]
fn step_paths_agree_over_the_report_speeds() {
    for speed in [10.0, 37.0, 74.0, 150.0] {
        for convective in [true, false] {
            let mut v = short_report();
            v["train"]["speed"] = json!(speed);
            v["train"]["start_position"] = json!(-1.0);
            v["solver"]["convective_terms"] = json!(convective);
            let m = common::model(v).with_steps_at_most(400);
            assert_paths_agree(&m, &format!("V = {speed} m/s, convective {convective}"));
        }
    }
}

/// Several vehicles of different kinds, two wheels in one element, wheels entering the mesh
/// from the semi-infinite end: the coupling terms between wheels and bodies are exercised.
#[test]
fn step_paths_agree_with_mixed_vehicles() {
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
    for rho in [1.0, 0.6] {
        let mut v = short_report();
        v["train"]["speed"] = json!(60.0);
        v["train"]["vehicles"] = vehicles.clone();
        v["solver"]["spectral_radius"] = json!(rho);
        let m = common::model(v).with_steps_at_most(600);
        assert_paths_agree(&m, &format!("four vehicles, spectral radius {rho}"));
    }
}

/// The track as built: the ballasted track (a sleeper DOF under every pad, its ballast to the
/// ground) and the report's slab track with zones (a void under the slab, two failed pads, a
/// softer foundation towards the end), each on the short track with the sprung mass and the
/// two-car consist at 40 m/s, Newmark and HHT-α, from the semi-infinite end zone: the paths
/// agree to the round-off tolerances above.
#[test]
fn step_paths_agree_on_ballasted_and_zoned_tracks() {
    let ballasted = || {
        let mut v = read_json("../studies/ballasted/model.json");
        v["track"]["length"] = json!(19.2);
        v
    };
    let zoned = || {
        let mut v = short_report();
        v["track"]["zones"] = json!([
            {"from": 1.5, "to": 3.9, "foundation": {"stiffness": 0.0, "damping": 0.0}},
            {"from": 0.5, "to": 1.4, "pads": {"stiffness": 0.0, "damping": 0.0}},
            {"from": 9.6, "to": 19.2, "foundation": {"stiffness": 2.823e8}}
        ]);
        v
    };
    let ballasted_zone = || {
        let mut v = ballasted();
        v["track"]["zones"] = json!([{"from": 0.5, "to": 1.7, "sleepers": {"ballast": {"stiffness": 1.0e7}}}]);
        v
    };
    for (name, track) in
        [("ballasted", ballasted()), ("zoned slab", zoned()), ("ballasted, soft ballast zone", ballasted_zone())]
    {
        for vehicle in ["sprung mass", "two-car consist"] {
            for rho in [1.0, 0.8] {
                let mut v = track.clone();
                v["train"]["speed"] = json!(40.0);
                v["train"]["vehicles"] = vehicles(vehicle);
                v["solver"]["spectral_radius"] = json!(rho);
                let lead = common::model(v.clone())
                    .train()
                    .system()
                    .wheel_offset
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                v["train"]["start_position"] = json!(lead - 0.5);
                let m = common::model(v);
                let steps = (2.5 / (40.0 * m.solver().dt())).ceil() as usize;
                assert_paths_agree(&m.with_steps_at_most(steps), &format!("{name}, {vehicle}, ρ∞ = {rho}"));
            }
        }
    }
}
