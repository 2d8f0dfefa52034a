//! Wheel flats: defects on a wheel's tread that the wheel sees as a dip in the rail surface,
//! once every turn (docs/model.md, "Wheel flats").
//!
//! A flat of length l on a wheel of radius R has the depth d = l²/(16R) and, in Zhai's
//! formulation (W. Zhai, *Vehicle–Track Coupled Dynamics: Theory and Applications*, Springer
//! 2020), lowers the wheel by (d/2)(1 − cos(2πs/l)) while it rolls over it, s the distance rolled
//! into the flat (0 <= s < l). Its leading edge meets the rail first at x = `at`, then every
//! 2πR: at a wheel position x >= `at` the flat is under the wheel when s = (x − at) mod 2πR < l.
//! The profile adds to the rail irregularity r under that wheel only (positive = a dip, as r),
//! with its rates ṙ = V·r′ and r̈ = V²·r″ as the wheel runs at V.

use std::f64::consts::PI;

use crate::error::{Checker, compact};
use crate::model::irregularity::Sample;
use crate::params::WheelDefectParams;

/// Largest depth of a flat against its wheel's radius [-]: d = l²/(16R) <= R/100, i.e.
/// l <= 0.4·R (172 mm on a 0.43 m wheel, beyond the 60–100 mm at which flat wheels are taken
/// out of service). The profile is the small-depth form of the flat's geometry.
pub const MAX_DEPTH_PER_RADIUS: f64 = 0.01;

/// One validated flat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelFlat {
    /// The wheel it is on (global wheel index).
    wheel: usize,
    /// Length l \[m\].
    length: f64,
    /// Depth d = l²/(16R) \[m\].
    depth: f64,
    /// Circumference 2πR \[m\].
    circumference: f64,
    /// Where its leading edge first meets the rail \[m\].
    at: f64,
}

impl WheelFlat {
    /// The wheel it is on.
    pub fn wheel(&self) -> usize {
        self.wheel
    }
    /// Length l \[m\].
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Depth d = l²/(16R) \[m\].
    pub fn depth(&self) -> f64 {
        self.depth
    }

    /// The profile r, r′, r″ its wheel sees at wheel position x \[m\] (zeros off the flat).
    pub fn at(&self, x: f64) -> Sample {
        let s = x - self.at;
        if !(s >= 0.0) {
            return Sample::default();
        }
        let s = if s < self.circumference { s } else { s.rem_euclid(self.circumference) };
        if !(s < self.length) {
            return Sample::default();
        }
        let k = 2.0 * PI / self.length;
        let (sn, c) = (k * s).sin_cos();
        let half = 0.5 * self.depth;
        Sample { r: half * (1.0 - c), r1: half * k * sn, r2: half * k * k * c }
    }
}

/// The validated wheel defects of a train (empty for round wheels).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WheelDefects {
    flats: Vec<WheelFlat>,
}

impl WheelDefects {
    /// Whether the train has none.
    pub fn is_empty(&self) -> bool {
        self.flats.is_empty()
    }

    /// The flats, in the order of `train.wheel_defects`.
    pub fn flats(&self) -> &[WheelFlat] {
        &self.flats
    }

    /// Add the profile of every flat of wheel `j` at wheel position x \[m\] to `r`.
    pub fn add_under(&self, j: usize, x: f64, r: &mut Sample) {
        for f in self.flats.iter().filter(|f| f.wheel == j) {
            let p = f.at(x);
            r.r += p.r;
            r.r1 += p.r1;
            r.r2 += p.r2;
        }
    }

    /// The largest jump of the curvature r″ that a flat puts under its wheel, and the flat's
    /// index in `train.wheel_defects`: 2π²·d/l² \[1/m\] at the flat's two ends, as at a cosine
    /// dip of its depth and length; `None` without flats.
    pub fn curvature_jump(&self) -> Option<(usize, f64)> {
        let jumps = self.flats.iter().map(|f| 2.0 * PI * PI * f.depth / (f.length * f.length));
        jumps.enumerate().max_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The shortest flat (its index in `train.wheel_defects` and its length \[m\]), whose
    /// passage time l/V the time step must resolve; `None` without flats.
    pub fn shortest(&self) -> Option<(usize, f64)> {
        self.flats.iter().map(|f| f.length).enumerate().min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Check `list` (errors under `{path}[i].field`) for a train whose wheel j is a moving
    /// force (no wheel to carry a flat) when `forces[j]`, and build the defects.
    pub(crate) fn validate(list: &[WheelDefectParams], path: &str, forces: &[bool], ck: &mut Checker) -> WheelDefects {
        let mut flats = Vec::with_capacity(list.len());
        for (i, d) in list.iter().enumerate() {
            let at = |f: &str| format!("{path}[{i}].{f}");
            let WheelDefectParams::Flat { wheel, length, radius, at: x0 } = *d;
            let before = ck.count();
            check_wheel(ck, &at("wheel"), wheel as usize, forces);
            ck.positive(&at("length"), length);
            ck.positive(&at("radius"), radius);
            ck.finite(&at("at"), x0);
            if ck.count() > before {
                continue;
            }
            let circumference = 2.0 * PI * radius;
            let depth = length * length / (16.0 * radius);
            if !(length < circumference) {
                let c = format!("must be shorter than the wheel's circumference 2πR ({} m)", compact(circumference));
                ck.push(&at("length"), &c, compact(length));
            } else if !(depth <= MAX_DEPTH_PER_RADIUS * radius) {
                let c = format!(
                    "gives a depth l²/(16R) = {} m, more than R/100 ({} m): the flat's profile is a small-depth form (l <= 0.4·R = {} m)",
                    compact(depth),
                    compact(MAX_DEPTH_PER_RADIUS * radius),
                    compact(0.4 * radius)
                );
                ck.push(&at("length"), &c, compact(length));
            }
            flats.push(WheelFlat { wheel: wheel as usize, length, depth, circumference, at: x0 });
        }
        WheelDefects { flats }
    }
}

/// Wheel `j` must exist and carry a mass.
fn check_wheel(ck: &mut Checker, path: &str, j: usize, forces: &[bool]) {
    let n = forces.len();
    if j >= n {
        let c =
            format!("must be the index of a wheel of the train, 0..={} (the wheel_{{j}} result columns)", n.max(1) - 1);
        ck.push(path, &c, j);
    } else if forces[j] {
        ck.push(
            path,
            "must be a wheel with a mass: wheel j is a moving force (or an HSLM-A axle), which has no tread",
            j,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(length: f64, radius: f64, at: f64) -> WheelFlat {
        let mut ck = Checker::default();
        let p = WheelDefectParams::Flat { wheel: 0, length, radius, at };
        let d = WheelDefects::validate(&[p], "train.wheel_defects", &[false], &mut ck);
        ck.finish().unwrap();
        d.flats[0]
    }

    /// The profile at the flat's middle is its depth l²/(16R), it is zero outside it and comes
    /// back three circumferences later; r′ and r″ are its derivatives: central differences with
    /// h = 1e-6 m are exact to h²/6 times the next derivative (r‴ <= (d/2)(2π/l)³ = 300 m⁻²,
    /// r⁗ <= 3.2e4 m⁻³: 5e-11 and 5e-9) plus round-off (ε·r/h, 1e-13): tolerances 1e-8 and 1e-6.
    #[test]
    fn the_profile_repeats_every_turn_and_has_its_depth() {
        let f = flat(0.06, 0.43, 40.0);
        let d = 0.06 * 0.06 / (16.0 * 0.43);
        let c = 2.0 * PI * 0.43;
        assert_eq!(f.depth(), d);
        assert!((f.at(40.03).r - d).abs() < 1e-12 * d);
        assert_eq!(f.at(39.999), Sample::default());
        assert_eq!(f.at(40.061), Sample::default());
        assert_eq!(f.at(40.061 + c), Sample::default());
        assert!((f.at(40.03 + 3.0 * c).r - d).abs() < 1e-12 * d);
        let h = 1e-6;
        for x in [40.01, 40.02, 40.045, 40.01 + c] {
            let (a, b, m) = (f.at(x - h), f.at(x + h), f.at(x));
            assert!(((b.r - a.r) / (2.0 * h) - m.r1).abs() < 1e-8, "r′ at {x}");
            assert!(((b.r1 - a.r1) / (2.0 * h) - m.r2).abs() < 1e-6, "r″ at {x}");
        }
    }

    #[test]
    fn bad_flats_name_their_fields() {
        let mut ck = Checker::default();
        let list = [
            WheelDefectParams::Flat { wheel: 3, length: 0.06, radius: 0.43, at: 1.0 },
            WheelDefectParams::Flat { wheel: 1, length: 0.06, radius: 0.43, at: 1.0 },
            WheelDefectParams::Flat { wheel: 0, length: 3.0, radius: 0.43, at: 1.0 },
            WheelDefectParams::Flat { wheel: 0, length: 0.2, radius: 0.43, at: 1.0 },
            WheelDefectParams::Flat { wheel: 0, length: -0.1, radius: 0.0, at: f64::NAN },
        ];
        WheelDefects::validate(&list, "train.wheel_defects", &[false, true], &mut ck);
        let e = ck.finish().unwrap_err().to_string();
        for want in [
            "train.wheel_defects[0].wheel: must be the index of a wheel of the train, 0..=1",
            "train.wheel_defects[1].wheel: must be a wheel with a mass",
            "train.wheel_defects[2].length: must be shorter than the wheel's circumference",
            "train.wheel_defects[3].length: gives a depth",
            "train.wheel_defects[4].length: must be a finite number > 0",
            "train.wheel_defects[4].radius: must be a finite number > 0",
            "train.wheel_defects[4].at: must be a finite number",
        ] {
            assert!(e.contains(want), "{want} not in {e}");
        }
    }
}
