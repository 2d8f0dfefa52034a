//! The new result `rail_deflection_under_wheel_max_m` against Hetényi's infinite beam on a
//! Winkler foundation: a force P moving slowly along it deflects the rail under itself by
//! w₀ = Pλ/(2k), λ = (k/4EI)^¼, times the dynamic factor 1/√(1 − (V/V_cr)²) of the undamped
//! moving load (Frýba 1999, ch. 18), V_cr = (4kEI/m²)^¼.

use serde_json::json;
use trackdyn_solver::{ModelParams, simulate};

#[test]
fn deflection_under_a_slow_moving_force_is_hetenyis() {
    let (ei, m, k, p, v): (f64, f64, f64, f64, f64) = (1.26e7, 60.0, 1.0e8, 1.0e5, 50.0);
    let model = json!({
        "track": {"length": 30.0, "rail": {"bending_stiffness": ei, "mass_per_length": m},
                  "foundation": {"stiffness": k}, "mesh": {"max_element_length": 0.1}},
        "train": {"speed": v, "start_position": -25.0, "vehicles": [{"type": "moving_force", "load": p}]}
    });
    let m_ = ModelParams::from_json_value(&model).unwrap().validate().unwrap();
    let r = simulate(&m_).unwrap().results;
    let lambda = (k / (4.0 * ei)).powf(0.25);
    let v_cr = (4.0 * k * ei / (m * m)).powf(0.25);
    let w0 = p * lambda / (2.0 * k) / (1.0 - (v / v_cr).powi(2)).sqrt();
    let w = r.wheel_maxima.rail_deflection_under_wheel_max_m;
    // Tolerance 2e-3 relative: Hermite elements of λh = 0.12 reproduce the static deflection
    // to ~1e-6 (tests/validation/hetenyi_static.rs) and the semi-infinite ends make the 30 m
    // mesh behave as an infinite beam; what remains is the undamped ringing of the entry (the
    // load starts 25 m out on the left semi-infinite element, so it enters smoothly; entering
    // at x = 0 it gives 1.2e-3 at 5 m/s) and the sampling of the maximum at the time steps:
    // measured 8.9e-4. A wrong sampling point (the probe, a node) or wheel is off by far more.
    assert!(((w - w0) / w0).abs() < 2e-3, "FE {w:.6e} m, Hetényi {w0:.6e} m");
    // One wheel: its own column is the overall one; the whole passage includes the window.
    assert_eq!(r.wheels[0].maxima.rail_deflection_under_wheel_max_m, w);
    assert!(r.wheel_maxima.rail_deflection_under_wheel_max_whole_m >= w);
}
