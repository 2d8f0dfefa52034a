//! The time step of a run: the whole automatic rule (the highest frequency the step must
//! resolve, the element-crossing bound, the rounding onto a geometric grid so that runs with
//! nearby steps share one operator), the checks of a user's step, and the number of steps.
//!
//! **Time-step grid.** [`grid_time_step`] rounds a time step down onto the geometric grid
//! 2^(−k/16) s, so that runs whose automatic steps differ by less than 4.4 % can share one
//! track operator and be stepped together as lanes ([`crate::linalg::lanes`]).

use crate::error::{SolverError, compact};
use crate::model::layers::{Beam, FoundationProps, PadProps};
use crate::model::resonance::Resonance;
use crate::model::track::Track;
use crate::model::vehicle::Train;
use crate::params::{Accuracy, SolverParams};

/// Most time steps one run may take.
pub const MAX_STEPS: usize = 20_000_000;

/// Shortest time step a run may take \[s\]: a run of [`MAX_STEPS`] steps of 1e-12 s covers
/// 2e-5 s, no train passage, and below it Newmark's a₀ = 4/dt² grows towards overflow.
pub const MIN_TIME_STEP: f64 = 1e-12;

/// The velocity error \[m/s\] one automatic step may put into a wheel held on the rail (the
/// rigid law) where its imposed acceleration V²·r″ jumps (the ends of a cosine dip): the step
/// meets the jump somewhere inside it, so the impulse is misplaced by up to Δr̈·dt. Measured on
/// the report's sprung mass over the matrix's 0.5 mm, 1 m dip (docs/contact.md, "Accuracy of
/// the automatic step"): the impact factor's error grows as Δr̈·dt, from 0.0006 at 1.1e-3 m/s
/// to 0.0042 at 4.4e-3 m/s (150 m/s, dt = 5e-6 and 2e-5 s), against the 0.002 a result must
/// reach; 1e-3 m/s keeps it within that at a quarter of the step too.
const RIGID_VELOCITY_ERROR: f64 = 1e-3;

/// Steps per period the rigid law's [`Frequencies::kink`] is defined with; the rule divides it
/// by `steps_per_period` like every other term, so that a quarter of the step is exactly a
/// quarter.
const KINK_REFERENCE_STEPS: f64 = 80.0;

/// How far above the wheel–rail contact frequency the rail's pinned–pinned mode still sets the
/// automatic step under the `fine` accuracy [-] ([`Frequencies::pinned`]).
const PINNED_PINNED_REACH: f64 = 4.0;

/// The frequencies the time step resolves \[Hz\], by what sets them (0 where the model has
/// none).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frequencies {
    /// The track's modes: the loaded-track frequency (report eq. 5, with the heaviest unsprung
    /// mass, over the track and the zones that keep its supports), the pad-passing frequency
    /// V/L_spr, the first bending frequency (π/2L²)·√(EI/m) of a beam on neither pads nor a
    /// foundation as simply supported over the track length, and on ballasted track a
    /// sleeper's between its pad and its ballast.
    track: f64,
    /// With a contact spring, the wheel–rail contact frequency √(k_t·(1/m_w + 1/m_r))/2π of
    /// each wheel of mass m_w on its spring linearised at its static load, against the rail
    /// mass m_r it presses on: the rail between two pads (m·L_spr), or the effective track mass
    /// of eq. 5 on a foundation (the wheel alone on a rigid rail when the track has neither).
    /// On the report's track with the wheelset's Hertz contact (R = 0.43 m) this is 1296 Hz.
    contact: f64,
    /// The rail's pinned–pinned frequency between two pads f_pp = (π/2L_spr²)·√(EI/m), with a
    /// contact spring on pads, where f_pp <= 4·f_contact (else 0): resolved by the `fine`
    /// accuracy only. The spring passes the wheel's force into the rail's bending between the
    /// pads; on the report's track (f_pp = 1999 Hz) the contact-force *increase* at 110–150 m/s
    /// is within max(0.002, 2 %) of its dt/4 value only once that mode is resolved too, while
    /// the peak force is within 1 % without it (docs/contact.md, "The time step"). A mode far
    /// above the contact resonance is barely driven through the spring (a spring–mass passes
    /// (f_c/f)²/(1 − (f_c/f)²) of a force at f: 7 % at 4·f_c). A user's step need not resolve
    /// it: it is an accuracy margin, not a mode the step must not miss.
    pinned: f64,
    /// The rate V/λ_min at which the wheels meet the irregularity's shortest wavelength.
    irregularity: f64,
    /// With the rigid law, the rate V²·Δr″/(80·δv) that makes 80 steps of 1/(80·f) put at most
    /// [`RIGID_VELOCITY_ERROR`] δv into a wheel at the largest jump Δr″ of the irregularity's
    /// curvature ([`crate::model::irregularity::Irregularity::curvature_jump`]; 0 for a smooth
    /// rail or a contact spring). An accuracy term like the pinned–pinned mode: a user's step
    /// need not resolve it.
    kink: f64,
    /// The same rate at the largest curvature jump of a wheel flat's profile
    /// ([`crate::model::wheel_defect::WheelDefects::curvature_jump`]), which its wheel meets
    /// like a cosine dip of the flat's depth and length.
    flat_kink: f64,
    /// The rate V/l at which the shortest wheel flat passes under its wheel.
    flat: f64,
}

impl Frequencies {
    /// The highest frequency a step must resolve, the user's with at least 4 steps per period:
    /// every one but the two accuracy terms, the pinned–pinned mode and the rigid law's kinks
    /// (at a dip, at a flat).
    fn highest(&self) -> f64 {
        [self.track, self.contact, self.irregularity, self.flat].into_iter().fold(0.0f64, f64::max)
    }
}

/// The frequencies of the model (see [`Frequencies`]). Refused when the loaded-track frequency
/// is not finite.
fn frequencies(track: &Track, train: &Train) -> Result<Frequencies, SolverError> {
    let sys = &train.system;
    let mw = (0..sys.nw).map(|j| sys.wheel_mass(j)).fold(0.0f64, f64::max);
    let (ei, m) = (track.rail.ei, track.rail.m);
    let loaded = loaded_track(track.rail, track.pad_props, track.foundation, track.slab, mw);
    let (f_res, f_pass) = loaded.as_ref().map_or((0.0, 0.0), |(r, sp)| (r.frequency, train.speed / sp));
    if !f_res.is_finite() {
        return Err(SolverError::invalid(
            "track.rail.bending_stiffness",
            format!(
                "gives a loaded-track frequency of {f_res} Hz, not a finite number (with mass per length {m} kg/m and the support's stiffness)"
            ),
            compact(ei),
        ));
    }
    let m_r = match (track.pad_props, &loaded) {
        (Some(p), _) => m * p.spacing,
        (None, Some((r, _))) => r.m_tr,
        (None, None) => f64::INFINITY,
    };
    let contact = (0..sys.nw)
        .filter(|&j| sys.contact_body[j].is_some() && sys.wheel_mass(j) > 0.0)
        .map(|j| {
            let kt = sys.contact_law.stiffness_at(sys.contact_load[j]);
            (kt * (1.0 / sys.wheel_mass(j) + 1.0 / m_r)).sqrt() / (2.0 * std::f64::consts::PI)
        })
        .fold(0.0f64, f64::max);
    let pinned = match track.pad_props {
        Some(p) if contact > 0.0 => {
            let f_pp = simply_supported_frequency(ei, m, p.spacing);
            if f_pp <= PINNED_PINNED_REACH * contact { f_pp } else { 0.0 }
        }
        _ => 0.0,
    };
    let irregularity = track.irregularity().and_then(|i| i.shortest_wavelength()).map_or(0.0, |l| train.speed / l);
    // Under the rigid law a wheel with a mass follows the rail itself (no contact body).
    let held = (0..sys.nw).any(|j| sys.wheel_mass(j) > 0.0);
    let rigid = held && sys.contact_law.is_rigid();
    let kink_of = |jump: f64| {
        if rigid { train.speed * train.speed * jump / (KINK_REFERENCE_STEPS * RIGID_VELOCITY_ERROR) } else { 0.0 }
    };
    let kink = track.irregularity().map_or(0.0, |i| kink_of(i.curvature_jump()));
    let flat_kink = train.defects.curvature_jump().map_or(0.0, |(_, jump)| kink_of(jump));
    let f_beam = if track.pad_props.is_none() && track.foundation.is_none() {
        simply_supported_frequency(ei, m, track.length)
    } else {
        0.0
    };
    let f_zones = zone_loaded_frequency(track, mw);
    let track_modes = [f_res, f_pass, f_beam, f_zones, sleeper_frequency(track)].into_iter().fold(0.0f64, f64::max);
    let flat = train.defects.shortest().map_or(0.0, |(_, l)| train.speed / l);
    Ok(Frequencies { track: track_modes, contact, pinned, irregularity, kink, flat_kink, flat })
}

/// The loaded track of report eq. 5 under the heaviest unsprung mass `mw` \[kg\], and the
/// spacing of its supports \[m\]: the rail on its pads (the spacing theirs), or on the
/// foundation alone when it has neither pads nor a slab (no spacing: infinite); `None` for a
/// rail on neither.
fn loaded_track(
    rail: Beam,
    pads: Option<PadProps>,
    foundation: Option<FoundationProps>,
    slab: Option<Beam>,
    mw: f64,
) -> Option<(Resonance, f64)> {
    match (pads, foundation, slab) {
        (Some(p), _, _) => Some((Resonance::new(rail.ei, rail.m, p.stiffness / p.spacing, mw, p.spacing), p.spacing)),
        (None, Some(fd), None) => Some((Resonance::new(rail.ei, rail.m, fd.stiffness, mw, 1.0), f64::INFINITY)),
        _ => None,
    }
}

/// The highest loaded-track frequency (report eq. 5) of the zones \[Hz\] (0 without zones): a
/// zone of stiffer pads, or of a stiffer foundation on a track without pads, raises the
/// frequency the step must resolve. A zone whose support is removed (a void, failed pads:
/// stiffness 0) has the frequency 0, and one whose frequency is not finite adds nothing.
fn zone_loaded_frequency(track: &Track, mw: f64) -> f64 {
    track
        .zones
        .list
        .iter()
        .filter_map(|z| {
            let l = &z.layers;
            loaded_track(l.rail, l.pads, l.foundation, l.slab, mw).map(|(r, _)| r.frequency)
        })
        .filter(|f| f.is_finite())
        .fold(0.0f64, f64::max)
}

/// On a ballasted track, the highest frequency of a sleeper between its pad and its ballast
/// with the rail held, √((k_p + k_b)/m_s)/2π over the track and its zones \[Hz\] (0 without
/// sleepers): the mode the sleepers add, which the step must resolve like the others.
fn sleeper_frequency(track: &Track) -> f64 {
    let zones = &track.zones;
    let layers = std::iter::once(&zones.base).chain(zones.list.iter().map(|z| &z.layers));
    layers
        .filter_map(|l| Some((l.pads?, l.sleepers?)))
        .map(|(p, s)| ((p.stiffness + s.ballast_stiffness) / s.mass).sqrt() / (2.0 * std::f64::consts::PI))
        .fold(0.0f64, f64::max)
}

/// First bending frequency of a simply supported span of length `l` [m] [Hz]:
/// (π/2l²)·√(EI/m), with `ei` in N·m² and `m` in kg/m.
fn simply_supported_frequency(ei: f64, m: f64, l: f64) -> f64 {
    std::f64::consts::PI / (2.0 * l * l) * (ei / m).sqrt()
}

/// The user's time step, checked against what it must resolve.
fn check_time_step(dt: f64, v: f64, h: f64, f_max: f64) -> Result<f64, SolverError> {
    if v * dt > h * (1.0 + 1e-9) {
        return Err(SolverError::invalid(
            "solver.time_step",
            format!(
                "must not let a wheel skip an element: V·dt <= shortest element ({h:.4} m), i.e. dt <= {:.3e} s",
                h / v
            ),
            dt,
        ));
    }
    if f_max > 0.0 && dt > 0.25 / f_max {
        return Err(SolverError::invalid(
            "solver.time_step",
            format!(
                "must resolve the {f_max:.1} Hz highest frequency of the model (loaded-track, pad-passing, wheel–rail contact, irregularity, wheel flat or beam) with >= 4 steps per period, i.e. dt <= {:.3e} s",
                0.25 / f_max
            ),
            dt,
        ));
    }
    Ok(dt)
}

/// What sets the automatic step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Binding {
    /// The elements, the track's modes, the contact or the pinned–pinned mode: blamed on the
    /// train speed.
    Speed,
    /// The irregularity's shortest wavelength.
    Irregularity,
    /// The jump of a cosine dip's curvature under the rigid law ([`Frequencies::kink`]): blamed
    /// on the dip's length, with a hint.
    Kink,
    /// The shortest wheel flat.
    Flat,
    /// The curvature jump of a wheel flat under the rigid law: blamed on the flat's length.
    FlatKink,
}

/// Steps per period of the contact frequency under [`Accuracy::Standard`]:
/// `steps_per_period` / this (64 at the default 80). Measured: on the report's undamped track
/// with the Hertz wheelset, the peak contact force at 110–150 m/s moves by up to 2 % between
/// steps of 12 to 40 per period of the contact frequency, and lies within 1 % of its value at a
/// quarter of the step from about 40 steps per period on (docs/contact.md, "Accuracy of the
/// automatic step"); 64 keeps a margin over that.
const STANDARD_CONTACT_DIVISOR: f64 = 1.25;

/// How the rule treats a contact spring under the accuracy it applies: the steps per period of
/// the contact frequency, and the pinned–pinned frequency it resolves with as many (0 for
/// none). Under [`Accuracy::Fine`] `steps_per_period` and the pinned–pinned mode; under
/// [`Accuracy::Standard`] `steps_per_period`/1.25 and no pinned–pinned mode.
fn contact_terms(s: &SolverParams, f: &Frequencies) -> (f64, f64) {
    match effective_accuracy(s.accuracy, f) {
        Accuracy::Fine => (s.steps_per_period, f.pinned),
        Accuracy::Standard => (s.steps_per_period / STANDARD_CONTACT_DIVISOR, 0.0),
    }
}

/// The automatic step before its rounding onto the grid, and what sets it: the smallest of the
/// element-crossing bound `dt_elem` and 1/(n·f) over the frequencies, with `steps_per_period`
/// for the track's modes, the irregularity (its wavelength and, with the rigid law, its kink)
/// and the flat, and `n_contact` for the contact and
/// the pinned–pinned frequency `pinned` ([`contact_terms`]). Under [`Accuracy::Fine`] every n
/// is `steps_per_period`, so the smallest 1/(n·f) is 1/(n·f_max), the rule of one highest
/// frequency. On a tie the flat is blamed before the irregularity, and both before the speed.
fn automatic_step(s: &SolverParams, f: &Frequencies, (n_contact, pinned): (f64, f64), dt_elem: f64) -> (f64, Binding) {
    let n = s.steps_per_period;
    let terms = [
        (f.flat, n, Binding::Flat),
        (f.flat_kink, n, Binding::FlatKink),
        (f.irregularity, n, Binding::Irregularity),
        (f.kink, n, Binding::Kink),
        (f.track, n, Binding::Speed),
        (f.contact, n_contact, Binding::Speed),
        (pinned, n_contact, Binding::Speed),
    ];
    let mut best = (dt_elem, Binding::Speed);
    for (freq, per_period, binding) in terms {
        let dt = 1.0 / (per_period * freq);
        if freq > 0.0 && dt < best.0 {
            best = (dt, binding);
        }
    }
    best
}

/// The accuracy the rule applies: `standard` becomes `fine` for a train with a wheel flat. A
/// flat's impacts, with the wheel leaving the rail and landing again, make the peak contact
/// force depend on the step by tens of per cent (the 40–80 mm flats of
/// `studies/roughness/wheel-flat.json` at 30–60 m/s: 497.5 against 596.5 kN, 1170 against
/// 865 kN between the two rules' steps), outside the matrix the standard rule was sized on, so
/// flats keep the finer step (docs/contact.md, "The time step").
fn effective_accuracy(accuracy: Accuracy, f: &Frequencies) -> Accuracy {
    if f.flat > 0.0 { Accuracy::Fine } else { accuracy }
}

/// The field (and its value) blamed for a failing automatic step.
fn blame(track: &Track, train: &Train, binding: Binding) -> (String, f64) {
    match binding {
        Binding::Flat => {
            if let Some((i, l)) = train.defects.shortest() {
                return (format!("train.wheel_defects[{i}].length"), l);
            }
        }
        Binding::FlatKink => {
            if let Some((i, _)) = train.defects.curvature_jump() {
                return (format!("train.wheel_defects[{i}].length"), train.defects.flats()[i].length());
            }
        }
        Binding::Irregularity | Binding::Kink => {
            if let Some(irr) = track.irregularity()
                && let Some(l) = irr.shortest_wavelength()
            {
                return (format!("track.irregularity.{}", irr.wavelength_field()), l);
            }
        }
        Binding::Speed => {}
    }
    ("train.speed".into(), train.speed)
}

/// The time step, the number of steps and the highest frequency resolved \[Hz\]: the automatic
/// rule, or the user's step. Errors blame the field that sets the failing quantity:
/// `solver.time_step` when the user set it, the irregularity (or the flat) when its shortest
/// wavelength sets the automatic step, otherwise the train speed (or the rail, for a
/// non-finite frequency).
pub(crate) fn time_stepping(s: &SolverParams, track: &Track, train: &Train) -> Result<(f64, usize, f64), SolverError> {
    let v = train.speed;
    let h = track.min_element_length();
    let f = frequencies(track, train)?;
    let f_max = f.highest();
    let contact = contact_terms(s, &f);
    let f_auto = f_max.max(contact.1);
    let dt_elem = h / (v * s.steps_per_element);
    let (dt_auto, binding) = automatic_step(s, &f, contact, dt_elem);
    let blamed = blame(track, train, binding);
    let (dt, path, value) = match s.time_step {
        None => (grid_time_step(dt_auto).map_or(dt_auto, |g| g.0), blamed.0.as_str(), blamed.1),
        Some(dt) => (check_time_step(dt, v, h, f_max)?, "solver.time_step", dt),
    };
    // The hint of a refusal caused by the rigid law's kink, formed only for a refusal.
    let hint = || {
        let held_to = match binding {
            _ if s.time_step.is_some() => return String::new(),
            Binding::Kink => "the dip",
            Binding::FlatKink => "the flat's profile",
            _ => return String::new(),
        };
        format!(
            " (the rigid law holds the wheel to {held_to}, whose curvature jumps at its ends; a contact \
             spring, train.contact, smooths the jump, or set solver.time_step)"
        )
    };
    if dt.is_nan() || dt < MIN_TIME_STEP {
        return Err(SolverError::invalid(
            path,
            format!("gives a time step of {dt:.3e} s, shorter than the {MIN_TIME_STEP:e} s allowed{}", hint()),
            compact(value),
        ));
    }
    let travel = track.length - train.start_position + train.system.wheelbase_total();
    let t_end = travel / v + s.extra_time;
    let steps = (t_end / dt - 1e-9).ceil().max(1.0);
    if steps.is_nan() || steps > MAX_STEPS as f64 {
        return Err(SolverError::invalid(
            path,
            format!(
                "gives {steps:.3e} steps of {dt:.3e} s for {t_end:.3e} s of travel, more than the {MAX_STEPS} allowed{}",
                hint()
            ),
            compact(value),
        ));
    }
    Ok((dt, steps as usize, f_auto))
}

/// Grid points per octave of [`grid_time_step`].
pub const DT_GRID_PER_OCTAVE: u32 = 16;

/// 2^(j/16) for j = 0..16, correctly rounded (computed to 60 digits, then rounded once).
const OCTAVE: [f64; 16] = [
    1.0,
    1.0442737824274138,
    1.0905077326652577,
    1.1387886347566916,
    1.189207115002721,
    1.241857812073484,
    1.2968395546510096,
    1.3542555469368927,
    std::f64::consts::SQRT_2,
    1.4768261459394993,
    1.5422108254079407,
    1.6104903319492543,
    1.681792830507429,
    1.7562521603732995,
    1.8340080864093424,
    1.9152065613971474,
];

/// The time step `dt_s` \[s\] rounded down onto the geometric grid 2^(−k/16) s (k an integer),
/// with k its grid index; `None` unless `dt_s` is finite, positive and normal.
///
/// The grid point is 2^e·c_j with 2^e the binade of `dt_s` and c_j the largest of the 16
/// correctly rounded constants 2^(j/16) not above its significand, so the result is exact
/// and the same on every platform (no `powf`): never above `dt_s`, above
/// 2^(−1/16)·`dt_s` up to the rounding of c_j (one unit in the last place), unchanged when
/// applied again, and monotone in `dt_s`. Runs whose automatic steps fall between the same two
/// grid points share a step, and so an operator.
pub fn grid_time_step(dt_s: f64) -> Option<(f64, i64)> {
    if !(dt_s > 0.0 && dt_s.is_normal()) {
        return None;
    }
    let bits = dt_s.to_bits();
    let biased = (bits >> 52) as i64; // sign bit is 0
    let e = biased - 1023;
    let significand = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    let j = OCTAVE.iter().rposition(|&c| c <= significand).expect("OCTAVE[0] = 1 is not above a significand");
    // 2^e exactly: biased exponent in 1..=2046.
    let scale = f64::from_bits((biased as u64) << 52);
    let k = -(DT_GRID_PER_OCTAVE as i64 * e + j as i64);
    Some((OCTAVE[j] * scale, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table entries are 2^(j/16) to within one unit in the last place of libm's exp2 (an
    /// independent evaluation), and strictly increasing within [1, 2).
    #[test]
    fn octave_table_is_two_to_the_sixteenths() {
        for (j, &c) in OCTAVE.iter().enumerate() {
            let r = (j as f64 / 16.0).exp2();
            assert!((c - r).abs() <= f64::EPSILON * r, "j={j}: {c} vs {r}");
            assert!((1.0..2.0).contains(&c));
            if j > 0 {
                assert!(c > OCTAVE[j - 1]);
            }
        }
    }

    /// Log-spaced time steps from 1e-7 s to 1 s, each with its neighbours one ulp away, and the
    /// grid points themselves.
    fn sample_steps() -> Vec<f64> {
        let mut v: Vec<f64> = (0..=7000).map(|i| 10f64.powf(-7.0 + i as f64 / 1000.0)).collect();
        for k in 0..=16 * 24 {
            let g = (-(k as f64) / 16.0).exp2();
            v.extend([g.next_down(), g, g.next_up()]);
        }
        v.sort_by(f64::total_cmp);
        v
    }

    /// The grid rounding never rounds up, loses at most a factor 2^(−1/16) (up to the table's
    /// rounding, ~1 ulp: the bound allows 1e-15 relative), is idempotent and monotone, and its
    /// index k agrees with the independent ⌈−16·log₂ dt⌉ away from grid points and with libm's
    /// 2^(−k/16) to 2 ulp.
    #[test]
    fn grid_time_step_rounds_down_onto_the_grid() {
        let factor = (-1.0f64 / 16.0).exp2();
        let mut prev = 0.0;
        for dt in sample_steps() {
            let (g, k) = grid_time_step(dt).expect("valid step");
            assert!(g <= dt, "{dt:e} rounded up to {g:e}");
            assert!(g >= dt * factor * (1.0 - 1e-15), "{dt:e} rounded down too far, to {g:e}");
            assert_eq!(grid_time_step(g), Some((g, k)), "not idempotent at {dt:e}");
            assert!(g >= prev, "not monotone at {dt:e}");
            prev = g;
            let r = (-(k as f64) / 16.0).exp2();
            assert!((g - r).abs() <= 2.0 * f64::EPSILON * r, "k={k}: {g:e} vs {r:e}");
            let x = -16.0 * dt.log2();
            if (x - x.round()).abs() > 1e-6 {
                assert_eq!(k, x.ceil() as i64, "index at {dt:e}");
            }
        }
        assert_eq!(grid_time_step(1.0), Some((1.0, 0)));
        assert_eq!(grid_time_step(0.5), Some((0.5, 16)));
        assert_eq!(grid_time_step(1.999), Some((OCTAVE[15], -15)));
        assert_eq!(grid_time_step(2.0), Some((2.0, -16)));
    }

    #[test]
    fn grid_time_step_rejects_invalid_steps() {
        for dt in [0.0, -0.0, -1e-4, f64::NAN, f64::INFINITY, f64::MIN_POSITIVE / 2.0] {
            assert_eq!(grid_time_step(dt), None, "{dt:e}");
        }
    }
}
