//! The observers (`run/observe.rs`, `run/envelope.rs`) against what they observe: a run's contact-force results
//! against its own contact-force history (the window and whole-passage extremes, the increases
//! over the static wheel load (M_s + M_w)·g written here, the low-pass-filtered peak with a
//! Butterworth filter written here from its analog prototype), the solver's filter against its
//! exact frequency response, a car's body accelerations against its body-acceleration
//! histories, the rms of the irregularity under the wheel against the dip at the wheel's
//! recorded positions, the window and whole-passage deflections under the wheel against a soft
//! zone ahead of the window, a rigid wheel's loss-of-contact results against the sign of its
//! recorded force, and the track results (pad force, slab deflection, foundation load) of states set
//! by hand against the spring-dashpot formulas.

use crate::common;
use common::{column, model, rel, short_track};
use serde_json::json;
use std::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2};
use trackdyn_solver::run::observe::Butterworth;

const MS: f64 = 4000.0; // sprung mass [kg]
const MW: f64 = 800.0; // wheel mass [kg]
const G: f64 = 9.81; // [m/s²]
const FC: f64 = 20.0; // cut-off [Hz]

/// The bilinear transform of H(s) = ω²/(s² + √2ωs + ω²) with s = K(1 − z⁻¹)/(1 + z⁻¹),
/// K = 2/dt, and ω pre-warped to K·tan(π·fc·dt) so that the digital filter's cut-off is fc:
/// y[n] = (ω²(x[n] + 2x[n−1] + x[n−2]) − (2ω² − 2K²) y[n−1] − (K² − √2Kω + ω²) y[n−2]) / D,
/// D = K² + √2Kω + ω². Started at rest at x0 (every past input and output x0).
fn reference_filter(x: &[f64], fc: f64, dt: f64, x0: f64) -> Vec<f64> {
    let k = 2.0 / dt;
    let w = k * (PI * fc * dt).tan();
    let d = k * k + SQRT_2 * k * w + w * w;
    let (mut x1, mut x2, mut y1, mut y2) = (x0, x0, x0, x0);
    x.iter()
        .map(|&xn| {
            let y = (w * w * (xn + 2.0 * x1 + x2)
                - (2.0 * w * w - 2.0 * k * k) * y1
                - (k * k - SQRT_2 * k * w + w * w) * y2)
                / d;
            (x2, x1, y2, y1) = (x1, xn, y1, y);
            y
        })
        .collect()
}

fn largest(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(f64::NEG_INFINITY, f64::max)
}

/// Gain and phase [rad] of the solver's filter in the steady state under sin(2πft), by
/// projection on sin and cos over whole periods after the transient has died out (the
/// poles' decay, e^{−ζω·t} with ζ = 1/√2, leaves < 1e-30 after 60 periods of fc).
fn response(f: f64, dt: f64) -> (f64, f64) {
    let per = (1.0 / (f * dt)).round() as usize;
    let mut flt = Butterworth::new(FC, dt, 0.0);
    let (mut s, mut c) = (0.0, 0.0);
    for n in 0..per * 80 {
        let t = n as f64 * dt;
        let y = flt.push((2.0 * PI * f * t).sin());
        if n >= per * 60 {
            s += y * (2.0 * PI * f * t).sin();
            c += y * (2.0 * PI * f * t).cos();
        }
    }
    let (s, c) = (2.0 * s / (per * 20) as f64, 2.0 * c / (per * 20) as f64);
    (s.hypot(c), c.atan2(s))
}

/// A second-order Butterworth low-pass passes a constant unchanged (gain 1 at 0 Hz: started at
/// rest at x0 it stays at x0), and at its cut-off has gain 1/√2 and phase −90°, exactly for
/// the bilinear transform with the cut-off pre-warped; at any f, |H| = 1/√(1 + r⁴) with the
/// warped ratio r = tan(πf·dt)/tan(πfc·dt) (the analog 1/√(1 + (f/fc)⁴) on the warped axis).
/// The projections are exact up to round-off for whole periods (1e-9).
#[test]
fn solver_filter_has_the_butterworth_response() {
    let dt = 1.0 / (FC * 160.0);
    let mut flt = Butterworth::new(FC, dt, 3.5);
    for _ in 0..100 {
        assert!((flt.push(3.5) - 3.5).abs() < 1e-12);
    }
    let (gain, phase) = response(FC, dt);
    assert!((gain - FRAC_1_SQRT_2).abs() < 1e-9, "gain at fc {gain}");
    assert!((phase + 0.5 * PI).abs() < 1e-9, "phase at fc {phase}");
    for f in [0.5 * FC, 2.0 * FC] {
        let r = (PI * f * dt).tan() / (PI * FC * dt).tan();
        let exact = 1.0 / (1.0 + r.powi(4)).sqrt();
        let (gain, _) = response(f, dt);
        assert!(rel(gain, exact) < 1e-9, "gain at {f} Hz {gain} vs {exact}");
    }
}

/// A sprung mass crosses a short track on pads at 40 m/s; the run's contact-force results
/// equal what its recorded history of the contact force gives: the extremes in the window
/// (the wheel is at the train front, so in the window while front_position_m is) and over the
/// whole passage, the increases over the static load, and the filtered peak with the filter
/// above run over every step from the static state. The extremes are the same samples
/// (1e-12); the filter differs from the solver's by round-off in its coefficients (1e-9).
#[test]
fn contact_force_results_match_the_recorded_history() {
    let m = model(json!({
        "track": short_track(12.0),
        "train": {"speed": 40.0, "gravity": G, "vehicles": [{"type": "sprung_mass", "load": 0.0,
                  "sprung_mass": MS, "stiffness": 1.0e6, "damping": 2.0e4, "wheel_mass": MW}]},
        "output": {"contact_force_lowpass": FC}
    }));
    let out = trackdyn_solver::simulate_with_history(&m).unwrap();
    let h = out.history.unwrap();
    let (front, force) = (column(&h, "front_position_m"), column(&h, "wheel_0.contact_force_n"));
    let (a, b) = m.output().window();
    let window: Vec<usize> = (0..force.len()).filter(|&i| front[i] >= a && front[i] <= b).collect();
    assert!(window.len() > 100, "{} steps in the window", window.len());
    let r = &out.results;
    let w = &r.wheels[0];
    let f0 = (MS + MW) * G;
    assert!(rel(w.contact_force_static_n, f0) < 1e-12, "static {} N vs {f0} N", w.contact_force_static_n);
    assert!(rel(force[0], f0) < 1e-9, "the history starts at the static load: {} N", force[0]);

    let fmax = largest(window.iter().map(|&i| force[i]));
    let fmin = -largest(window.iter().map(|&i| -force[i]));
    let whole_max = largest(force.iter().copied());
    let whole_min = -largest(force.iter().map(|f| -f));
    assert!(fmax > 1.0001 * f0 && fmin < 0.9999 * f0, "the pads make the force vary: {fmin}..{fmax} N");
    let filtered = reference_filter(force, FC, m.solver().dt(), f0);
    let filt_max = largest(window.iter().map(|&i| filtered[i]));
    assert!(filt_max < fmax, "the filter lowers the peak: {filt_max} vs {fmax} N");

    let cases = [
        ("contact_force_max_n", w.contact_force_max_n, r.contact_force_max_n, fmax, 1e-12),
        ("contact_force_min_n", w.contact_force_min_n, r.contact_force_min_n, fmin, 1e-12),
        ("contact_force_increase", w.contact_force_increase, r.contact_force_increase, fmax / f0 - 1.0, 1e-9),
        ("contact_force_max_whole_n", w.contact_force_max_whole_n, r.contact_force_max_whole_n, whole_max, 1e-12),
        (
            "contact_force_max_filtered_n",
            w.contact_force_max_filtered_n,
            r.contact_force_max_filtered_n,
            filt_max,
            1e-9,
        ),
    ];
    for (name, per_wheel, run, want, tol) in cases {
        assert!(rel(per_wheel, want) < tol, "wheel_0.{name} {per_wheel} vs {want}");
        assert!(rel(run, want) < tol, "{name} {run} vs {want}");
    }
    assert!(rel(r.contact_force_min_whole_n, whole_min) < 1e-12, "min whole {}", r.contact_force_min_whole_n);
    let inc_whole = whole_max / f0 - 1.0;
    assert!(rel(r.contact_force_increase_whole, inc_whole) < 1e-9, "{} vs {inc_whole}", r.contact_force_increase_whole);
    let inc_filt = filt_max / f0 - 1.0;
    assert!(
        rel(r.contact_force_increase_filtered, inc_filt) < 1e-6,
        "{} vs {inc_filt}",
        r.contact_force_increase_filtered
    );
    assert_eq!(r.loss_of_contact, whole_min < 0.0);
}

/// The rms of the irregularity under the wheel (`irregularity_rms_m`) is that of the surface
/// at the wheel's recorded positions over the steps in the window: a 0.5 mm cosine dip 1.2 m
/// long, centred in the window of a 12 m track, crossed by a sprung mass at 40 m/s, against
/// the dip's formula (docs/irregularity.md) written here, at the same samples (1e-12); and,
/// the steps being uniform in x, against the spatial rms a·√(3/8)·√(ℓ/W) over the window W
/// (within 1 %: the samples are a few mm apart, the dip hundreds of them long).
#[test]
fn irregularity_rms_is_that_of_the_surface_under_the_wheel_in_the_window() {
    let (depth, ld, xc) = (0.5e-3, 1.2, 6.0);
    let mut track = short_track(12.0);
    track["irregularity"] = json!({"kind": "cosine_dip", "depth": depth, "length": ld, "centre": xc});
    let m = model(json!({
        "track": track,
        "train": {"speed": 40.0, "gravity": G, "vehicles": [{"type": "sprung_mass", "load": 0.0,
                  "sprung_mass": MS, "stiffness": 1.0e6, "damping": 2.0e4, "wheel_mass": MW}]}
    }));
    let out = trackdyn_solver::simulate_with_history(&m).unwrap();
    let h = out.history.unwrap();
    let front = column(&h, "front_position_m");
    let (a, b) = m.output().window();
    let r = |x: f64| {
        if (x - xc).abs() < ld / 2.0 { depth / 2.0 * (1.0 - (2.0 * PI * (x - xc + ld / 2.0) / ld).cos()) } else { 0.0 }
    };
    let inside: Vec<f64> = front.iter().copied().filter(|&x| x >= a && x <= b).collect();
    assert!(inside.len() > 500, "{} steps in the window", inside.len());
    let want = (inside.iter().map(|&x| r(x) * r(x)).sum::<f64>() / inside.len() as f64).sqrt();
    let got = out.results.irregularity_rms_m;
    assert!(rel(got, want) < 1e-12, "irregularity_rms_m {got} m vs {want} m at the recorded positions");
    let spatial = depth * (3.0_f64 / 8.0).sqrt() * (ld / (b - a)).sqrt();
    assert!(rel(got, spatial) < 0.01, "irregularity_rms_m {got} m vs the spatial rms {spatial} m");
}

/// A car (body on two bogies, four wheels) crosses a 50 m track at 50 m/s; the run's body
/// accelerations equal what the recorded body-acceleration histories give: the largest |a| of
/// the car body while its centre, the mean position of its four wheels, is in the window and
/// over the whole passage, and of the bogies while each one's centre (its two wheels) is. The
/// same samples, so equal to round-off (1e-12).
#[test]
fn body_acceleration_results_match_the_recorded_history() {
    use trackdyn_solver::model::vehicle::{BodyRole, DofKind};
    let bogie = json!({"mass": 2400.0, "pitch_inertia": 1700.0, "wheelbase": 2.5,
                       "primary_stiffness": 1.18e6, "primary_damping": 3.92e4, "wheel_mass": 1900.0});
    let car = json!({"type": "car", "length": 25.0, "front_overhang": 3.75, "bogie_spacing": 17.5,
                     "body_mass": 41_750.0, "body_pitch_inertia": 2.08e6, "secondary_stiffness": 5.32e5,
                     "secondary_damping": 9.02e4, "bogie": bogie});
    let m = model(json!({"track": short_track(50.0), "train": {"speed": 50.0, "vehicles": [car]}}));
    let out = trackdyn_solver::simulate_with_history(&m).unwrap();
    let h = out.history.unwrap();
    let front = column(&h, "front_position_m");
    let sys = m.train().system();
    let (a, b) = m.output().window();
    let mut body = (f64::NAN, f64::NAN); // (window, whole) of the car body
    let mut bogie_window = f64::NAN;
    let mut bogies = 0;
    for d in sys.bodies.iter().filter(|d| d.kind == DofKind::Bounce) {
        let acc = column(&h, &format!("{}_acceleration_m_s2", d.name));
        let mean_offset = d.wheels.iter().map(|&j| sys.wheel_offset[j]).sum::<f64>() / d.wheels.len() as f64;
        let inside = |i: usize| (a..=b).contains(&(front[i] - mean_offset));
        let window = (0..acc.len()).filter(|&i| inside(i)).map(|i| acc[i].abs()).fold(f64::NAN, f64::max);
        let whole = acc.iter().map(|v| v.abs()).fold(f64::NAN, f64::max);
        assert!(window > 0.0 && window <= whole, "{}: window {window}, whole {whole}", d.name);
        match d.role {
            BodyRole::Bogie => {
                assert_eq!(d.wheels.len(), 2, "a bogie is located by its two wheels");
                bogie_window = bogie_window.max(window);
                bogies += 1;
            }
            _ => {
                assert_eq!(d.wheels.len(), 4, "a car body is located by its four wheels");
                body = (window, whole);
            }
        }
    }
    assert_eq!(bogies, 2);
    let r = &out.results;
    let v = &r.vehicles[0];
    for (name, got, want) in [
        ("sprung_acceleration_max_m_s2", r.sprung_acceleration_max_m_s2, body.0),
        ("vehicle_0.sprung_acceleration_max_m_s2", v.sprung_acceleration_max_m_s2, body.0),
        ("sprung_acceleration_max_whole_m_s2", r.sprung_acceleration_max_whole_m_s2, body.1),
        ("vehicle_0.sprung_acceleration_max_whole_m_s2", v.sprung_acceleration_max_whole_m_s2, body.1),
        ("bogie_acceleration_max_m_s2", r.bogie_acceleration_max_m_s2, bogie_window),
        ("vehicle_0.bogie_acceleration_max_m_s2", v.bogie_acceleration_max_m_s2, bogie_window),
    ] {
        assert!(rel(got, want) < 1e-12, "{name} {got} vs {want}");
    }
}

/// The observer's track results from states set by hand: every rail node down by w_r at
/// speed v_r and every slab node down by w_s at v_s (each layer translated rigidly, so the
/// slab under every pad is at w_s whatever the pad's weights, a joint's ½/½ included). A pad
/// is a spring and a dashpot between the layers and the foundation one under the slab, so the
/// peaks over the states are max k_p(w_r − w_s) + c_p(v_r − v_s), max w_s and
/// max k_f w_s + c_f v_s: sums of a few products, equal up to round-off (1e-12 relative). The
/// damping terms are 2–20% of the spring terms here, so a lost or sign-flipped dashpot fails.
#[test]
fn observer_track_results_match_a_state_set_by_hand() {
    use trackdyn_solver::run::envelope::Envelope;
    use trackdyn_solver::run::observe::Observer;
    use trackdyn_solver::run::view::StepView;
    const EI_R: f64 = 1.26e7; // rail [N·m²]
    const KP: f64 = 1.177e8; // pad stiffness [N/m]
    const CP: f64 = 5.0e4; // pad damping [N·s/m]
    const SP: f64 = 0.6; // pad spacing [m]
    const EI_S: f64 = 2.06e10; // slab [N·m²]
    const KF: f64 = 2.823e9; // mortar stiffness [N/m²]
    const CF: f64 = 1.0e6; // mortar damping [N·s/m²]
    const P: f64 = 1.0e5; // [N]
    let m = model(json!({
        "track": {"length": 12.0, "rail": {"bending_stiffness": EI_R, "mass_per_length": 60.0},
                  "pads": {"stiffness": KP, "damping": CP, "spacing": SP},
                  "slab": {"bending_stiffness": EI_S, "mass_per_length": 1067.0,
                           "panel_length": 4.8},
                  "foundation": {"stiffness": KF, "damping": CF},
                  "ends": {"kind": "semi_infinite"}},
        "train": {"speed": 10.0, "vehicles": [{"type": "moving_force", "load": P}]}
    }));
    let tr = m.track();
    assert!(!tr.joints().is_empty(), "the panel slab has joints");
    let x = 0.5 * (m.output().window().0 + m.output().window().1);
    let point = [tr.rail_point(x, 0).0];
    let mut env = Envelope::new(&m);
    // (w_r [m], v_r [m/s], w_s [m], v_s [m/s]); the second state has the larger peaks.
    let states = [(1.0e-3, -0.05, 2.0e-4, 0.01), (2.0e-3, 0.1, 5.0e-4, 0.03), (1.5e-3, 0.0, 3.0e-4, -0.02)];
    for (step, &(wr, vr, ws, vs)) in states.iter().enumerate() {
        let (mut u, mut ud) = (vec![0.0; tr.ndof()], vec![0.0; tr.ndof()]);
        for d in tr.rail_dofs() {
            (u[d[0]], ud[d[0]]) = (wr, vr);
        }
        for s in tr.slab_dofs() {
            for d in [s.left, s.right] {
                (u[d[0]], ud[d[0]]) = (ws, vs);
            }
        }
        let s = StepView {
            step,
            time: step as f64 * 1e-3,
            front: x,
            u: &u,
            ud: &ud,
            q: &[],
            qdd: &[],
            wheel_x: &[x],
            points: &point,
            force: &[P],
            compression: &[],
            surface: &[],
        };
        env.observe(&m, &s);
    }
    let r = env.finish(&m);
    let pad_ref = states.iter().map(|&(wr, vr, ws, vs)| KP * (wr - ws) + CP * (vr - vs)).fold(f64::MIN, f64::max);
    let slab_ref = states.iter().map(|s| s.2).fold(f64::MIN, f64::max);
    let found_ref = states.iter().map(|&(_, _, ws, vs)| KF * ws + CF * vs).fold(f64::MIN, f64::max);
    assert!(rel(r.pad_force_max_n, pad_ref) < 1e-12, "pad force {:e} N vs {pad_ref:e} N", r.pad_force_max_n);
    assert!(rel(r.slab_deflection_max_m, slab_ref) < 1e-12, "slab {:e} m vs {slab_ref:e} m", r.slab_deflection_max_m);
    assert!(
        rel(r.foundation_load_max_n_m, found_ref) < 1e-12,
        "foundation load {:e} N/m vs {found_ref:e} N/m",
        r.foundation_load_max_n_m
    );
}

/// The deflection under the wheel has two maxima, one while the wheel is in the evaluation
/// window and one over the whole passage. A zone of failed pads (stiffness 0) ahead of the
/// window, on a 24 m track crossed by a sprung mass at 30 m/s, bends the rail under the wheel
/// far more there than anywhere in the window: the whole-passage maximum takes it (more than
/// 1.5 times the uniform track's), the window's stays that of the uniform track (within 2 %:
/// the zone ends a few metres before the window, where the wheel's own transient from it has
/// died out under the pads' damping).
#[test]
fn a_soft_zone_outside_the_window_raises_only_the_whole_passage_deflection() {
    let run = |zones: serde_json::Value| {
        let mut track = short_track(24.0);
        track["zones"] = zones;
        let m = model(json!({
            "track": track,
            "train": {"speed": 30.0, "gravity": G, "vehicles": [{"type": "sprung_mass", "load": 0.0,
                      "sprung_mass": MS, "stiffness": 1.0e6, "damping": 2.0e4, "wheel_mass": MW}]}
        }));
        let (a, _) = m.output().window();
        (a, trackdyn_solver::simulate(&m).unwrap().results.wheel_maxima)
    };
    let (a, uniform) = run(json!([]));
    let (zone_from, zone_to) = (1.2, 2.7);
    assert!(zone_to + 3.0 < a, "the zone {zone_from}..{zone_to} m lies well before the window, from {a} m");
    let (_, failed) = run(json!([{"from": zone_from, "to": zone_to, "pads": {"stiffness": 0.0, "damping": 0.0}}]));
    let (w, whole) = (failed.rail_deflection_under_wheel_max_m, failed.rail_deflection_under_wheel_max_whole_m);
    assert!(whole > 1.5 * uniform.rail_deflection_under_wheel_max_whole_m, "whole passage {whole} m");
    assert!(rel(w, uniform.rail_deflection_under_wheel_max_m) < 0.02, "window {w} m");
    assert!(whole > 1.5 * w, "whole {whole} m against window {w} m");
}

/// The static deflection at the probe R_s (the impact factor's denominator) is the largest of
/// the static influence line over the train's passage. A train that starts 4 m or 11.5 m
/// before a 12 m track passes the same probe (its midpoint) as one that starts at the track's
/// start, so R_s is the same (within 1e-4: each samples the influence line every h/32 from its
/// own start, and the sample sets differ where the line peaks). The longer lead-in checks that
/// the samples span the passage from the start, not a stretch of it.
#[test]
fn the_static_probe_deflection_does_not_depend_on_where_the_train_starts() {
    let rs = |start: f64| {
        let m = model(json!({
            "track": short_track(12.0),
            "train": {"speed": 30.0, "start_position": start, "vehicles": [{"type": "moving_force", "load": 1.0e5}]}
        }));
        trackdyn_solver::simulate(&m).unwrap().results.rail_deflection_static_m
    };
    let from_start = rs(0.0);
    assert!(from_start > 0.0);
    for start in [-4.0, -11.5] {
        let before = rs(start);
        assert!(rel(before, from_start) < 1e-4, "R_s {before} m from {start} m against {from_start} m from 0");
    }
}

/// A wheel held on the rail by the rigid law has lost contact wherever the rail must pull it
/// down (a negative contact force): a 2 mm, 1.2 m cosine dip crossed at 80 m/s asks the wheel
/// for V²·2π²d/L² ≈ 175 m/s² at the dip's ends, far more than the sprung mass's share of the
/// static load holds. The run's loss-of-contact results equal what its contact-force history
/// gives over the window: the steps with a negative force (times dt) and the number of times
/// the force turns negative there. The same samples, so exact.
#[test]
fn a_rigid_wheel_that_the_rail_must_pull_has_lost_contact() {
    let mut track = short_track(12.0);
    track["irregularity"] = json!({"kind": "cosine_dip", "depth": 2.0e-3, "length": 1.2, "centre": 6.0});
    let m = model(json!({
        "track": track,
        "train": {"speed": 80.0, "gravity": G, "contact": {"law": "rigid"},
                  "vehicles": [{"type": "sprung_mass", "load": 0.0, "sprung_mass": MS,
                                "stiffness": 1.0e6, "damping": 2.0e4, "wheel_mass": MW}]}
    }));
    let out = trackdyn_solver::simulate_with_history(&m).unwrap();
    let h = out.history.unwrap();
    let (front, force) = (column(&h, "front_position_m"), column(&h, "wheel_0.contact_force_n"));
    let (a, b) = m.output().window();
    let (mut steps, mut losses, mut before) = (0u64, 0u64, false);
    for (&x, &f) in front.iter().zip(force) {
        let lost = f < 0.0;
        if lost && x >= a && x <= b {
            steps += 1;
            losses += u64::from(!before);
        }
        before = lost;
    }
    assert!(steps > 0 && losses > 0, "the dip lifts the wheel: {steps} steps, {losses} losses");
    let w = &out.results.wheels[0];
    assert_eq!(w.contact_losses, losses);
    assert_eq!(w.contact_loss_duration_s, steps as f64 * m.solver().dt());
    assert!(out.results.loss_of_contact);
}

/// The impact factor is the increase of the largest rail deflection at the probe over R_s, its
/// static value: (max w − R_s)/R_s with max w read off the recorded history of the probe's
/// deflection (the same samples, 1e-12; the quotient to 1e-9). The sprung mass at 40 m/s on
/// the 12 m track deflects the probe more than R_s. The rail is smooth, so the rms of the
/// irregularity under the wheel is 0 (not undefined for want of samples).
#[test]
fn the_impact_factor_is_the_probe_deflection_s_increase_over_its_static_value() {
    let m = model(json!({
        "track": short_track(12.0),
        "train": {"speed": 40.0, "gravity": G, "vehicles": [{"type": "sprung_mass", "load": 0.0,
                  "sprung_mass": MS, "stiffness": 1.0e6, "damping": 2.0e4, "wheel_mass": MW}]}
    }));
    let out = trackdyn_solver::simulate_with_history(&m).unwrap();
    let h = out.history.unwrap();
    let w_max = largest(column(&h, "rail_deflection_m").iter().copied());
    let r = &out.results;
    let rs = r.rail_deflection_static_m;
    assert!(w_max > 1.0001 * rs && rs > 0.0, "max {w_max} m against R_s {rs} m");
    assert!(rel(r.rail_deflection_max_m, w_max) < 1e-12, "{} m vs {w_max} m", r.rail_deflection_max_m);
    let want = (w_max - rs) / rs;
    assert!(rel(r.impact_factor, want) < 1e-9, "impact factor {} vs {want}", r.impact_factor);
    assert_eq!(r.irregularity_rms_m, 0.0);
}
