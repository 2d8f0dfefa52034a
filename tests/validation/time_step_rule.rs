//! The automatic time-step rule (`solver.time_step` in the model schema:
//! dt = min(h/(V·n_e), 1/(n_p·f_max)), n_e = 4 steps per element, n_p = 80 steps per period of
//! the highest frequency of interest; with the rigid contact of the report the same under both
//! `solver.accuracy` settings) keeps the peaks of the report's example within 1% of a
//! run at dt/4 (the contact-force maximum within 1.5%, see below), at the first and second
//! resonance estimates and at a high speed where the pad-passing frequency V/L_spr sets f_max;
//! the step is rounded down onto the grid 2^(−k/16) s.

use crate::common;
use common::rel;
use std::path::PathBuf;
use trackdyn_solver::{ModelParams, Results, simulate};

fn run(speed: f64, refine: f64) -> Results {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/seed-report/model.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["train"]["speed"] = speed.into();
    let auto = ModelParams::from_json_value(&v).unwrap().validate().unwrap().solver().dt();
    if refine > 1.0 {
        v["solver"]["time_step"] = (auto / refine).into();
    }
    let m = ModelParams::from_json_value(&v).unwrap().validate().unwrap();
    simulate(&m).unwrap().results
}

/// The peaks that the study tables report: the dynamic rail deflection R_d and the contact-force
/// maximum and minimum in the evaluation window, within 1%: the accuracy the performance
/// targets are stated at (docs/performance.md: settings converged to 1% in the peaks). The
/// sprung-mass acceleration (~0.1 m/s², riding comfort) is carried by the 60–200 Hz pad-passing ripple that
/// the suspension damper transmits and converges slowest: measured 0.85%, 1.3% and 0.8% off at
/// 37, 74 and 120 m/s against dt/4 (3.2%, 3.3% and 1.2% with 40 steps per period), so it is held
/// to 2%. The contact-force maximum is held to 1.5%: it is the peak of a ripple sampled at dt,
/// and at 120 m/s the dt/4 reference itself moves by 0.82% between the quarter of the rule's
/// unrounded step (6.25e-5 s: 137 627 N) and that of the step on the 2^(−k/16) s grid
/// (6.1035e-5 s: 138 758 N); the automatic step gives 137 339 N, 1.02% off its own dt/4 and
/// 0.21% off the other (37 and 74 m/s: 0.07% and 0.06%). The impact factor I = R_d/R_s − 1
/// needs no check of its own: R_s comes from the static influence line, which does not depend
/// on the time step (checked: equal to the bit), so ΔI = ΔR_d/R_s is bounded by the R_d check
/// above.
#[test]
#[allow(clippy::print_stderr)] // the measured differences, shown with --nocapture
fn automatic_time_step_converged_to_one_percent() {
    for speed in [37.0, 74.0, 120.0] {
        let (a, b) = (run(speed, 1.0), run(speed, 4.0));
        let pairs = [
            ("rail_deflection_max_m", a.rail_deflection_max_m, b.rail_deflection_max_m, 0.01),
            ("contact_force_max_n", a.contact_force_max_n, b.contact_force_max_n, 0.015),
            ("contact_force_min_n", a.contact_force_min_n, b.contact_force_min_n, 0.01),
            ("sprung_acceleration_max_m_s2", a.sprung_acceleration_max_m_s2, b.sprung_acceleration_max_m_s2, 0.02),
        ];
        for (name, x, r, tol) in pairs {
            eprintln!("V = {speed} m/s: {name} {x:.6e} vs {r:.6e} at dt/4: {:.3}%", 100.0 * rel(x, r));
            assert!(rel(x, r) < tol, "V = {speed} m/s: {name} {x:.6e} vs {r:.6e} at dt/4");
        }
        eprintln!("V = {speed} m/s: impact factor {:.5} vs {:.5}", a.impact_factor, b.impact_factor);
        assert_eq!(
            a.rail_deflection_static_m.to_bits(),
            b.rail_deflection_static_m.to_bits(),
            "V = {speed} m/s: R_s must not depend on the time step"
        );
    }
}

/// The automatic step of a contact spring on a rail resting on the foundation alone (no pads,
/// no slab), against the contact frequency computed here: the wheel mass m_w on the spring
/// k_H against the rail's participating mass m_tr = 3m·(EI/k_tr)^⅓ with
/// k_tr = 2·(4·EI·k_f³)^¼ (docs/contact.md; the two masses in series),
/// f_c = √(k_H·(1/m_w + 1/m_tr))/2π, which is the highest frequency of this model (the
/// loaded-track frequency √(k_tr/(m_tr + m_w))/2π is far lower, no pads pass). The step is
/// 1/(n·f_c) rounded down onto the grid 2^(−k/16) s, so it lies within a factor 2^(1/16) below
/// it, with n = 64 steps per period under the default `"standard"` accuracy and 80 under
/// `"fine"` (docs/contact.md, "The time step"): forgetting the rail mass (f_c 5 times lower)
/// or dividing by π (twice higher) is far outside.
#[test]
fn contact_step_on_a_foundation_track_resolves_wheel_against_rail_mass() {
    let (ei, m, k_f, k_h, m_w): (f64, f64, f64, f64, f64) = (1.26e7, 60.0, 1.0e8, 1.0e9, 1780.0);
    let v = serde_json::json!({
        "track": {"length": 30.0, "rail": {"bending_stiffness": ei, "mass_per_length": m},
                  "foundation": {"stiffness": k_f, "damping": 0.0}, "mesh": {"max_element_length": 0.15}},
        "train": {"speed": 10.0, "contact": {"law": "linear", "stiffness": k_h, "separation": false},
                  "vehicles": [{"type": "sprung_mass", "load": 99939.375, "sprung_mass": 1520.0,
                                "stiffness": 1.18e6, "damping": 3.92e4, "wheel_mass": m_w}]},
        "solver": {"steps_per_period": 80.0, "steps_per_element": 4.0}
    });
    let k_tr = 2.0 * (4.0 * ei * k_f.powi(3)).powf(0.25);
    let m_tr = 3.0 * m * (ei / k_tr).cbrt();
    let f_c = (k_h * (1.0 / m_w + 1.0 / m_tr)).sqrt() / (2.0 * std::f64::consts::PI);
    let f_loaded = (k_tr / (m_tr + m_w)).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(f_c > 4.0 * f_loaded, "the contact frequency {f_c} Hz is the highest ({f_loaded} Hz loaded)");
    for (accuracy, n) in [("standard", 64.0), ("fine", 80.0)] {
        let mut v = v.clone();
        v["solver"]["accuracy"] = serde_json::json!(accuracy);
        let model = ModelParams::from_json_value(&v).unwrap().validate().unwrap();
        let want = 1.0 / (n * f_c);
        let dt = model.solver().dt();
        assert!(
            dt <= want * (1.0 + 1e-12) && dt > want * 2f64.powf(-1.0 / 16.0) * (1.0 - 1e-12),
            "{accuracy}: dt {dt:e} for 1/({n} f_c) = {want:e} (f_c = {f_c:.1} Hz)"
        );
    }
}

/// A zone of pads ten times stiffer than the track's raises the loaded-track frequency the step
/// must resolve: on the report's model at 20 m/s (rigid contact, so the loaded track sets the
/// step) the step is 1/(80·f) rounded down onto the grid, with f the zone's loaded-track
/// frequency computed here from report eq. 5 (k_f = K/L_spr, k_tr = 2·(4·EI·k_f³)^¼,
/// m_tr = 3m·(EI/k_tr)^⅓, f = √(k_tr/(m_tr + m_w))/2π), within a factor 2^(1/16) below it;
/// a zone of failed pads (stiffness 0) adds no frequency: the step is the uniform track's, to
/// the bit.
#[test]
fn a_stiffer_zone_shortens_the_automatic_step_and_a_failed_one_does_not() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/seed-report/model.json");
    let base: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let step = |pads: Option<serde_json::Value>| {
        let mut v = base.clone();
        v["train"]["speed"] = 20.0.into();
        if let Some(p) = pads {
            v["track"]["zones"] = serde_json::json!([{"from": 40.0, "to": 41.6, "pads": p}]);
        }
        ModelParams::from_json_value(&v).unwrap().validate().unwrap().solver().dt()
    };
    let (ei, m, k_pad, spacing, m_w): (f64, f64, f64, f64, f64) = (1.26e7, 60.0, 1.177e9, 0.6, 1780.0);
    assert_eq!(base["track"]["pads"]["stiffness"].as_f64(), Some(k_pad / 10.0), "the report's pad");
    let k_f = k_pad / spacing;
    let k_tr = 2.0 * (4.0 * ei * k_f.powi(3)).powf(0.25);
    let m_tr = 3.0 * m * (ei / k_tr).cbrt();
    let f = (k_tr / (m_tr + m_w)).sqrt() / (2.0 * std::f64::consts::PI);
    let want = 1.0 / (80.0 * f);
    let dt = step(Some(serde_json::json!({"stiffness": k_pad})));
    assert!(
        dt <= want * (1.0 + 1e-12) && dt > want * 2f64.powf(-1.0 / 16.0) * (1.0 - 1e-12),
        "dt {dt:e} for 1/(80 f) = {want:e} (f = {f:.1} Hz in the stiff zone)"
    );
    let uniform = step(None);
    assert!(dt < 0.6 * uniform, "the stiff zone's step {dt:e} s against the track's {uniform:e} s");
    let failed = step(Some(serde_json::json!({"stiffness": 0.0, "damping": 0.0})));
    assert_eq!(failed.to_bits(), uniform.to_bits());
}

/// The report's model with the matrix's damping and 0.5 mm, 1 m cosine dip (docs/contact.md,
/// "Accuracy of the automatic step"; a smooth rail without `dip`) under the contact law `law`, at
/// `speed` [m/s], its step rule's steps per period and per element multiplied by `refine`.
fn dip_model(law: serde_json::Value, dip: bool, speed: f64, refine: f64) -> trackdyn_solver::Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/seed-report/model.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["track"]["pads"]["damping"] = 1.0e5.into();
    v["track"]["foundation"]["damping"] = 1.5e5.into();
    if dip {
        v["track"]["irregularity"] =
            serde_json::json!({"kind": "cosine_dip", "depth": 0.0005, "length": 1.0, "centre": 40.775});
    }
    v["train"]["contact"] = law;
    v["train"]["speed"] = speed.into();
    v["solver"]["steps_per_period"] = (80.0 * refine).into();
    v["solver"]["steps_per_element"] = (4.0 * refine).into();
    ModelParams::from_json_value(&v).unwrap().validate().unwrap()
}

/// A wheel held on the rail (the rigid law) is given the acceleration V²·r″ of the surface, and
/// a cosine dip's r″ jumps by Δr″ = 2π²·d/L² at its two ends: a step puts that jump somewhere
/// inside it, so the rule bounds the velocity Δr″·V²·dt misplaced by one step to δv = 1e-3 m/s.
/// At 150 m/s over the 0.5 mm, 1 m dip that gives dt = δv/(V²·Δr″) = 4.5e-6 s (computed here),
/// rounded down onto the grid, where the track's modes alone gave 4.9e-5 s and an impact factor
/// 0.0086 off its value at dt/4 (docs/contact.md). The rule's own criterion, the impact factor
/// within 0.002 of a run at a quarter of the step (steps per period and per element times 4,
/// which divides every term by 4), now holds: measured 0.0008 at 150 m/s, the matrix's worst
/// speed. A contact spring filters the jump, so its step (set by the contact frequency) is that
/// of a smooth rail, to the bit.
#[test]
fn a_rigid_wheel_over_a_cosine_dip_resolves_its_curvature_jump() {
    let (speed, depth, length, dv): (f64, f64, f64, f64) = (150.0, 0.0005, 1.0, 1e-3);
    let jump = 2.0 * std::f64::consts::PI.powi(2) * depth / (length * length);
    let want = dv / (speed * speed * jump);
    let rigid = serde_json::json!({"law": "rigid"});
    let auto = dip_model(rigid.clone(), true, speed, 1.0);
    let dt = auto.solver().dt();
    assert!(
        dt <= want * (1.0 + 1e-12) && dt > want * 2f64.powf(-1.0 / 16.0) * (1.0 - 1e-12),
        "dt {dt:e} for δv/(V²·Δr″) = {want:e}"
    );
    let (a, b) = (simulate(&auto).unwrap().results, simulate(&dip_model(rigid, true, speed, 4.0)).unwrap().results);
    assert!(
        (a.impact_factor - b.impact_factor).abs() < 0.002,
        "impact factor {:.5} against {:.5} at dt/4",
        a.impact_factor,
        b.impact_factor
    );
    let hertz = serde_json::json!({"law": "hertz", "wheel_radius": 0.43});
    let (rough, smooth) = (dip_model(hertz.clone(), true, speed, 1.0), dip_model(hertz, false, speed, 1.0));
    assert_eq!(rough.solver().dt().to_bits(), smooth.solver().dt().to_bits(), "a contact spring's step");
}
