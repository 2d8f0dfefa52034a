//! The report's own numbers (seed report §5): the loaded-track resonance estimate of eq. 5–7
//! (after Dong & Dukkipati 1994) and the static wheel deflection of the report track against the
//! two-layer Winkler estimate w = Pλ/(2k_f) + Pλ_s/(2K_CA).

mod common;
use common::rel;
use std::path::PathBuf;
use trackdyn_solver::{Model, ModelParams};

fn study_model(name: &str) -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/seed-report").join(name);
    let text = std::fs::read_to_string(&path).expect("model file");
    ModelParams::from_json_str(&text).expect("parses").validate().expect("validates")
}

/// The report prints V_res = 37.17, 74.33 and 111.50 m/s for n = 1, 2, 3 (two decimals): the
/// estimate from the shipped model must give them to the printed precision (±0.005 m/s, plus
/// rounding of the report's input data: we allow 0.01 m/s).
#[test]
fn resonance_speeds_match_the_report() {
    let r = study_model("model.json").resonance().expect("track has pads");
    for (n, expected) in [(1, 37.17), (2, 74.33), (3, 111.50)] {
        let v = r.speed(n);
        assert!((v - expected).abs() < 0.01, "n = {n}: {v:.4} m/s, report {expected}");
    }
    // The harmonic V = L_spr·f/n is the same line seen from the excitation side: n = 1 equals
    // eq. 7's n = 1.
    assert!((r.harmonic_speed(1) - r.speed(1)).abs() < 1e-12);
}

/// Static wheel deflection on the continuous slab against the two-layer estimate. The estimate
/// treats the rail on smeared pads and the slab on the mortar as two independent Hetényi beams,
/// each carrying the full wheel load: it neglects the spreading of the load by the rail onto a
/// length of slab (which lowers the slab's share) and the discreteness of the pads (which raises
/// the rail's share a little). Both are small for this track: the slab term is ~3% of the total,
/// and the discrete-pad correction of the rail term is ~1% (hetenyi_static.rs), so the FE value
/// must agree within 3%.
#[test]
fn static_wheel_deflection_matches_two_layer_estimate() {
    let m = study_model("model-continuous-slab.json");
    let p = m.train().static_loads()[0];
    let tr = m.track();
    let pads = tr.pad_props().unwrap();
    let (kp, sp) = (pads.stiffness, pads.spacing);
    let k_f = kp / sp;
    let lambda = (k_f / (4.0 * tr.rail().ei)).powf(0.25);
    let slab = tr.slab().unwrap();
    let k_ca = tr.foundation().unwrap().stiffness;
    let lambda_s = (k_ca / (4.0 * slab.ei)).powf(0.25);
    let estimate = p * lambda / (2.0 * k_f) + p * lambda_s / (2.0 * k_ca);

    // The wheel at midspan, which is midway between two pads.
    let x = 0.5 * tr.length();
    let u = tr.static_response(&[(x, p)]).unwrap();
    let w = tr.rail_deflection(&u, x);
    assert!(rel(w, estimate) < 0.03, "FE {w:.4e} m, estimate {estimate:.4e} m, {:.2}%", 100.0 * rel(w, estimate));
}

/// The impact factor's R_s comes from the static influence line at the probe under the moving
/// wheel: with one wheel it is the static deflection at the probe with the wheel at the probe.
#[test]
fn static_reference_of_impact_factor_is_the_influence_line_peak() {
    let m = study_model("model-continuous-slab.json").with_steps_at_most(50); // only R_s is checked; skip most of the passage
    let out = trackdyn_solver::simulate::run(&m, false).unwrap();
    let p = m.train().static_loads()[0];
    let x = m.output().probe();
    let direct = m.track().rail_deflection(&m.track().static_response(&[(x, p)]).unwrap(), x);
    let rs = out.results.rail_deflection_static_m;
    // Sampling of the influence line at h/32 around its peak: the peak's curvature gives an error
    // below (h/64)²·w''/w ≈ 1e-5 relative.
    assert!(rel(rs, direct) < 1e-4, "R_s {rs:.6e} m, direct {direct:.6e} m");
}
