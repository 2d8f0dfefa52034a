//! Regression tests of the solver's hardening: a blown-up run is an error, never ok; a huge
//! mesh or train is refused from its fields before it is allocated; the messages of extreme
//! speeds and stiffnesses name the field that causes them.

use serde_json::{Value, json};
use trackdyn_solver::run::simulate::GROWTH_LIMIT;
use trackdyn_solver::simulate;
use trackdyn_solver::{ModelParams, SolverError};

/// A shipped model file with dotted-path overrides.
fn shipped(file: &str, overrides: &[(&str, Value)]) -> ModelParams {
    let path = format!("{}/../../studies/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (p, x) in overrides {
        let mut cur = &mut v;
        for part in p.split('.') {
            cur = match part.split_once('[') {
                Some((name, idx)) => &mut cur[name][idx.trim_end_matches(']').parse::<usize>().unwrap()],
                None => cur.as_object_mut().unwrap().entry(part).or_insert(json!({})),
            };
        }
        *cur = x.clone();
    }
    ModelParams::from_json_value(&v).unwrap()
}

fn run_error(p: &ModelParams) -> String {
    let m = p.validate().unwrap();
    match simulate(&m) {
        Err(e @ SolverError::Numerical { .. }) => e.to_string(),
        Err(e) => panic!("expected a numerical failure, got {e}"),
        Ok(o) => panic!("a blown-up run passed: impact factor {}", o.results.impact_factor),
    }
}

/// The first blown-up case found: 4 steps per period, one step per element, undamped pads, two cars
/// at 90 m/s gave impact factor 1.8e7 and 8545 m of rail deflection, recorded as ok.
#[test]
fn unstable_step_is_a_failure() {
    let p = shipped(
        "trains/report-car.json",
        &[
            ("track.length", json!(38.4)),
            ("track.pads.damping", json!(0.0)),
            ("train.vehicles[0].count", json!(2)),
            ("solver.spectral_radius", json!(1.0)),
            ("solver.steps_per_period", json!(4.0)),
            ("solver.steps_per_element", json!(1.0)),
            ("train.speed", json!(90.0)),
        ],
    );
    let e = run_error(&p);
    assert!(e.contains("blew up"), "{e}");
}

/// A foundation of 1e-300 N/m² (3.2e63 m of deflection before) and a rail of EI = 1e-12 N·m²
/// (2.6e17 m) are refused too.
#[test]
fn absurd_stiffnesses_are_failures() {
    let e = run_error(&shipped("seed-report/model.json", &[("track.foundation.stiffness", json!(1e-300))]));
    assert!(e.contains("rail deflection"), "{e}");
    let e = run_error(&shipped("seed-report/model.json", &[("track.rail.bending_stiffness", json!(1e-12))]));
    assert!(e.contains("rail deflection"), "{e}");
}

/// The check does not fire on a physical run at the top of the report's speed range, whose
/// response is the largest of the shipped studies; its deflection stays far below the limit.
#[test]
fn physical_run_passes_the_check() {
    let m = shipped("seed-report/model.json", &[("train.speed", json!(150.0))]).validate().unwrap();
    let r = simulate(&m).unwrap().results;
    let ratio = r.wheel_maxima.rail_deflection_under_wheel_max_whole_m / r.rail_deflection_static_m;
    assert!(ratio > 0.5 && ratio < 0.01 * GROWTH_LIMIT, "deflection ratio {ratio}");
}

fn invalid(p: &ModelParams) -> String {
    match p.validate() {
        Err(e @ SolverError::Invalid(_)) => e.to_string(),
        Err(e) => panic!("expected a validation error, got {e}"),
        Ok(_) => panic!("validated"),
    }
}

/// Each of these used to abort with "memory allocation of … failed"; each is refused from
/// the fields, naming the one that makes the mesh too large.
#[test]
fn huge_meshes_are_refused_before_allocation() {
    let cases: [(&str, Value); 5] = [
        ("track.mesh.max_element_length", json!(1e-9)),
        ("track.mesh.elements_per_pad_spacing", json!(1_000_000_000u32)),
        ("track.length", json!(1e9)),
        ("track.pads.spacing", json!(1e-9)),
        ("track.slab.panel_length", json!(1e-9)),
    ];
    for (path, value) in cases {
        let e = invalid(&shipped("seed-report/model.json", &[(path, value)]));
        assert!(e.contains("more than the 2 000 000 allowed"), "{path}: {e}");
    }
    // A mesh just over the limit, counted exactly: 2 000 000 elements of 1 m, 2 000 001 nodes.
    let p = json!({"track": {"length": 2_000_000.0, "rail": {"bending_stiffness": 1.0, "mass_per_length": 1.0},
                   "foundation": {"stiffness": 1.0}, "mesh": {"max_element_length": 1.0}},
                   "train": {"speed": 1.0, "vehicles": [{"type": "moving_force", "load": 1.0}]}});
    let e = invalid(&ModelParams::from_json_value(&p).unwrap());
    assert!(e.contains("track.mesh: gives more than 2 000 000 nodes, got 2000001"), "{e}");
}

#[test]
fn huge_consist_is_refused_before_allocation() {
    let e = invalid(&shipped("trains/report-car.json", &[("train.vehicles[0].count", json!(4_000_000_000u32))]));
    assert!(e.contains("train.vehicles[0].count: must be an integer in 1..=1000, got 4000000000"), "{e}");
}

/// speed = 1e-300 blamed `solver.time_step` (not set) with a 300-digit number.
#[test]
fn crawling_train_blames_the_speed_briefly() {
    let e = invalid(&shipped("seed-report/model.json", &[("train.speed", json!(1e-300))]));
    assert!(e.starts_with("invalid model: train.speed: gives "), "{e}");
    assert!(!e.contains("solver.time_step") && e.len() < 200, "{e}");
}

/// bending_stiffness = 1e308 said "gives inf steps … got 0".
#[test]
fn overflowing_stiffness_names_the_stiffness() {
    let e = invalid(&shipped("seed-report/model.json", &[("track.rail.bending_stiffness", json!(1e308))]));
    assert!(e.contains("track.rail.bending_stiffness: gives a loaded-track frequency of inf Hz"), "{e}");
    assert!(!e.contains("inf steps"), "{e}");
}

/// speed = 1e300 passed validation (so `plan`) and failed in the run.
#[test]
fn supersonic_train_is_refused_at_validation() {
    let e = invalid(&shipped("seed-report/model.json", &[("train.speed", json!(1e300))]));
    assert!(e.contains("train.speed: gives a time step of"), "{e}");
}
