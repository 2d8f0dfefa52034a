//! The wheel–rail contact law (docs/contact.md).
//!
//! With the rigid law (the report's formulation, the default) the wheel follows the rail
//! surface and the contact force is whatever keeps it there. Every other law puts a contact
//! spring between the wheel and the rail: the wheel's mass becomes a body DOF z_w of its own,
//! and the rail is loaded by F = f(δ), with δ = z_w − w − r the contact compression (wheel
//! displacement less the rail's under it and the irregularity, all positive downward), zero
//! with the wheel just touching the nominal rail.
//!
//! The Hertz coefficient from the wheel radius follows Jenkins, Stephenson, Clayton, Morland &
//! Lyon (1974), "The effect of track and vehicle parameters on wheel/rail vertical dynamic
//! forces", Railway Engineering Journal 3(1), 2–16: δ = G·F^(2/3), so C_H = G^(−3/2), with
//! G = 4.57e-8·R^(−0.149) m/N^(2/3) for a new conical tread and G = 3.86e-8·R^(−0.115) for a
//! worn one (R the rolling radius \[m\]); the same formulas as in Zhai, Vehicle–Track Coupled
//! Dynamics (Springer, 2020), section 2.4.
//!
//! **One contact per wheelset.** The model lumps both rails into one beam, and each wheel mass
//! of a vehicle is a whole wheelset (the report's unsprung mass m_w = 1.78 t), loaded by the
//! wheelset's share of the vehicle. Its two wheel–rail contacts act in parallel with equal
//! loads, each F/2 = C_H·δ^(3/2), so the modelled contact is F = 2·C_H·δ^(3/2): the coefficient
//! derived from `wheel_radius` is [`WHEELS_PER_CONTACT`] times Jenkins et al.'s per-wheel C_H.
//! A `coefficient` given is the modelled (wheelset) contact's, used as it is, and so is a
//! linear `stiffness`.

use crate::error::Checker;
use crate::params::{ContactParams, Tread};

/// Wheel radii the G(R) formulas are given for \[m\] (Jenkins et al. fit wheels of about
/// 0.4–0.55 m; outside this range the fit is not a model of anything).
pub const WHEEL_RADIUS_RANGE: (f64, f64) = (0.2, 1.0);

/// Softest linear contact spring accepted [N/m]: 1 cm of compression under a 100 kN wheel
/// load, a hundred times softer than the linearised Hertz contact of a real wheel (about
/// 1.5e9 N/m, docs/contact.md). Softer is not a contact: 1e-3 N/m compressed by 1.3e8 m.
pub const MIN_LINEAR_STIFFNESS: f64 = 1.0e7;

/// Smallest Hertz coefficient accepted [N/m^1.5]: 1 cm of compression under a 100 kN wheel
/// load, where a real wheel's C_H (6e10 to 1.2e11 N/m^1.5 over the radii of the G(R) fit; a
/// wheelset's contact twice that) gives 0.05 mm.
pub const MIN_HERTZ_COEFFICIENT: f64 = 1.0e8;

/// Wheels whose contacts one modelled contact stands for: the two of a wheelset, in parallel
/// (module docs).
pub const WHEELS_PER_CONTACT: f64 = 2.0;

/// A validated contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLaw {
    /// The wheel follows the rail surface.
    Rigid,
    /// F = k·δ, and F = 0 for δ <= 0 when `separation` is set.
    Linear {
        /// k [N/m].
        stiffness: f64,
        /// Loss of contact allowed.
        separation: bool,
    },
    /// F = C_H·δ^(3/2) for δ > 0, else 0.
    Hertz {
        /// C_H [N/m^1.5].
        coefficient: f64,
    },
}

impl ContactLaw {
    /// True for the rigid law (no contact spring, no wheel DOF).
    pub fn is_rigid(&self) -> bool {
        matches!(self, ContactLaw::Rigid)
    }

    /// The contact force \[N\] and its tangent dF/dδ [N/m] at compression `delta` \[m\].
    pub fn force(&self, delta: f64) -> (f64, f64) {
        match *self {
            ContactLaw::Rigid => (f64::NAN, f64::NAN),
            ContactLaw::Linear { stiffness, separation } => {
                if separation && delta <= 0.0 {
                    (0.0, 0.0)
                } else {
                    (stiffness * delta, stiffness)
                }
            }
            ContactLaw::Hertz { coefficient } => {
                if delta <= 0.0 {
                    (0.0, 0.0)
                } else {
                    let s = delta.sqrt();
                    (coefficient * delta * s, 1.5 * coefficient * s)
                }
            }
        }
    }

    /// The compression \[m\] at which the spring carries `load` \[N\] (the static compression
    /// under a static wheel load); 0 for a load that does not compress it.
    pub fn compression(&self, load: f64) -> f64 {
        match *self {
            ContactLaw::Rigid => 0.0,
            ContactLaw::Linear { stiffness, separation } => {
                if separation && load <= 0.0 {
                    0.0
                } else {
                    load / stiffness
                }
            }
            ContactLaw::Hertz { coefficient } => {
                if load <= 0.0 {
                    0.0
                } else {
                    (load / coefficient).powf(2.0 / 3.0)
                }
            }
        }
    }

    /// The tangent stiffness [N/m] under `load` \[N\]: the linearised law at the static
    /// compression (1.5·C_H^(2/3)·P^(1/3) for Hertz); infinite for the rigid law.
    pub fn stiffness_at(&self, load: f64) -> f64 {
        match *self {
            ContactLaw::Rigid => f64::INFINITY,
            _ => self.force(self.compression(load)).1,
        }
    }
}

/// C_H = G^(−3/2) of Jenkins et al. (1974), of one wheel on one rail, for rolling radius `r`
/// \[m\] and tread `tread` [N/m^1.5] (module docs). The modelled contact of a wheelset has
/// [`WHEELS_PER_CONTACT`] times it.
pub fn hertz_coefficient(r: f64, tread: Tread) -> f64 {
    let g = match tread {
        Tread::Conical => 4.57e-8 * r.powf(-0.149),
        Tread::Worn => 3.86e-8 * r.powf(-0.115),
    };
    g.powf(-1.5)
}

impl ContactParams {
    /// Check the law (errors name `{path}.field`) and resolve the Hertz coefficient.
    pub(crate) fn validate(&self, ck: &mut Checker, path: &str) -> ContactLaw {
        let p = |f: &str| format!("{path}.{f}");
        match *self {
            ContactParams::Rigid {} => ContactLaw::Rigid,
            ContactParams::Linear { stiffness, separation } => {
                at_least(ck, &p("stiffness"), stiffness, MIN_LINEAR_STIFFNESS, "N/m");
                ContactLaw::Linear { stiffness, separation }
            }
            ContactParams::Hertz { coefficient, wheel_radius, tread } => match (coefficient, wheel_radius) {
                (Some(c), None) => {
                    at_least(ck, &p("coefficient"), c, MIN_HERTZ_COEFFICIENT, "N/m^1.5");
                    if tread != Tread::default() {
                        let c = "applies only with wheel_radius (a coefficient given is used as it is): leave it out";
                        ck.push(&p("tread"), c, "`worn`");
                    }
                    ContactLaw::Hertz { coefficient: c }
                }
                (None, Some(r)) => {
                    let (lo, hi) = WHEEL_RADIUS_RANGE;
                    if !(r.is_finite() && (lo..=hi).contains(&r)) {
                        ck.push(&p("wheel_radius"), &format!("must be a number in [{lo}, {hi}] m"), r);
                    }
                    ContactLaw::Hertz { coefficient: WHEELS_PER_CONTACT * hertz_coefficient(r, tread) }
                }
                (Some(_), Some(_)) => {
                    ck.push(&p("coefficient"), "must not be given together with wheel_radius (give one)", "both");
                    ContactLaw::Rigid
                }
                (None, None) => {
                    ck.push(path, "a hertz law needs coefficient [N/m^1.5] or wheel_radius [m]", "neither");
                    ContactLaw::Rigid
                }
            },
        }
    }
}

/// `value` must be finite and at least `min` [`unit`]: softer is no contact spring.
fn at_least(ck: &mut Checker, path: &str, value: f64, min: f64, unit: &str) {
    if !(value.is_finite() && value >= min) {
        let c = format!("must be a finite number >= {min:e} {unit} (1 cm of compression under a 100 kN wheel)");
        ck.push(path, &c, crate::error::compact(value));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_force_tangent_and_compression_agree() {
        let law = ContactLaw::Hertz { coefficient: 8.0e10 };
        let load = 1.0e5;
        let d = law.compression(load);
        let (f, k) = law.force(d);
        assert!((f - load).abs() < 1e-9 * load, "{f}");
        // The tangent against a central difference (the truncation error is O(h²·F‴) ~ 1e-8 k).
        let h = 1e-4 * d;
        let fd = (law.force(d + h).0 - law.force(d - h).0) / (2.0 * h);
        assert!((k - fd).abs() < 1e-6 * k, "{k} vs {fd}");
        assert!((law.stiffness_at(load) - 1.5 * 8.0e10f64.powf(2.0 / 3.0) * load.powf(1.0 / 3.0)).abs() < 1e-6 * k);
        assert_eq!(law.force(-1e-6), (0.0, 0.0));
    }

    /// Only the rigid law is rigid; it has no spring (force NaN, no compression) and is
    /// infinitely stiff under any load, as its docs say.
    #[test]
    fn the_rigid_law_alone_is_rigid_and_infinitely_stiff() {
        let springs =
            [ContactLaw::Linear { stiffness: 2.0e9, separation: true }, ContactLaw::Hertz { coefficient: 8.0e10 }];
        assert!(ContactLaw::Rigid.is_rigid());
        assert!(springs.iter().all(|l| !l.is_rigid()), "{springs:?}");
        for load in [0.0, 1.0e5] {
            assert_eq!(ContactLaw::Rigid.stiffness_at(load), f64::INFINITY);
            assert_eq!(ContactLaw::Rigid.compression(load), 0.0);
        }
        let (f, k) = ContactLaw::Rigid.force(1e-6);
        assert!(f.is_nan() && k.is_nan(), "{f} {k}");
    }

    #[test]
    fn linear_law_pulls_only_without_separation() {
        let pulls = ContactLaw::Linear { stiffness: 1e9, separation: false };
        let lifts = ContactLaw::Linear { stiffness: 1e9, separation: true };
        assert_eq!(pulls.force(-1e-6), (-1e3, 1e9));
        assert_eq!(lifts.force(-1e-6), (0.0, 0.0));
        assert_eq!(lifts.force(2e-6), (2e3, 1e9));
    }

    #[test]
    fn jenkins_coefficient_for_a_typical_wheel() {
        // R = 0.43 m, conical: G = 4.57e-8·0.43^-0.149 = 5.1824e-8 m/N^(2/3) (by hand:
        // ln 0.43 = −0.84397, e^0.12575 = 1.13400), C_H = G^-1.5 = 8.4763e10 N/m^1.5; the
        // tolerance covers the five digits carried by hand.
        let c = hertz_coefficient(0.43, Tread::Conical);
        assert!((c / 8.4763e10 - 1.0).abs() < 1e-4, "{c:e}");
        assert!(hertz_coefficient(0.43, Tread::Worn) > c, "a worn tread conforms better: stiffer");
    }

    /// Each tread's G(R) of Jenkins et al. (1974) at three radii: C_H = G^(-3/2) with
    /// G = 4.57e-8·R^(-0.149) (conical) and 3.86e-8·R^(-0.115) (worn), evaluated from the
    /// published formula outside this code (Python, double precision) and written here to
    /// seven digits; a mistyped constant of either tread moves C_H by far more than 1e-6.
    #[test]
    fn each_tread_matches_the_published_formula_at_several_radii() {
        let cases = [
            (Tread::Conical, 0.30, 7.821000e10),
            (Tread::Conical, 0.43, 8.476292e10),
            (Tread::Conical, 0.60, 9.131508e10),
            (Tread::Worn, 0.30, 1.071328e11),
            (Tread::Worn, 0.43, 1.139967e11),
            (Tread::Worn, 0.60, 1.207397e11),
        ];
        for (tread, r, want) in cases {
            let c = hertz_coefficient(r, tread);
            assert!((c / want - 1.0).abs() < 1e-6, "{tread:?} at R = {r} m: {c:e}, want {want:e}");
        }
    }

    /// A wheelset's two contacts in parallel, each carrying half the load P/2 at the same
    /// compression: (P/2) = C_H·δ^1.5 per wheel, so the modelled law is P = 2·C_H·δ^1.5 and the
    /// static compression under P is (P/(2·C_H))^(2/3), 2^(-2/3) = 0.63 of a single wheel's
    /// under the whole load. A given coefficient is the modelled contact's, unchanged.
    #[test]
    fn a_wheel_radius_gives_the_wheelsets_two_contacts_in_parallel() {
        let mut ck = Checker::default();
        let from_radius = ContactParams::Hertz { coefficient: None, wheel_radius: Some(0.43), tread: Tread::Conical }
            .validate(&mut ck, "train.contact");
        let given = ContactParams::Hertz { coefficient: Some(8.476292e10), wheel_radius: None, tread: Tread::Conical }
            .validate(&mut ck, "train.contact");
        assert!(ck.finish().is_ok());
        let ContactLaw::Hertz { coefficient } = from_radius else { panic!("{from_radius:?}") };
        // 2 × 8.476292e10 (the per-wheel value of the published formula, test below).
        assert!((coefficient / 1.6952584e11 - 1.0).abs() < 1e-6, "{coefficient:e}");
        assert_eq!(given, ContactLaw::Hertz { coefficient: 8.476292e10 });
        let p = 1.323e5;
        let one_wheel = (p / 8.476292e10f64).powf(2.0 / 3.0);
        assert!((from_radius.compression(p) / one_wheel - 2f64.powf(-2.0 / 3.0)).abs() < 1e-6);
        // Each wheel of the pair: half the load at that compression.
        let d = from_radius.compression(p);
        assert!((8.476292e10 * d.powf(1.5) / (p / 2.0) - 1.0).abs() < 1e-6);
    }

    /// The linear law's static compression is the load over the stiffness, positive for a
    /// wheel pressing on the rail (δ > 0 is compression), and the force at it is the load.
    #[test]
    fn linear_static_compression_is_load_over_stiffness() {
        for separation in [false, true] {
            let law = ContactLaw::Linear { stiffness: 2.0e9, separation };
            let d = law.compression(1.0e5);
            assert_eq!(d, 5.0e-5, "separation {separation}");
            assert_eq!(law.force(d), (1.0e5, 2.0e9));
            assert_eq!(law.stiffness_at(1.0e5), 2.0e9);
        }
    }

    #[test]
    fn bad_laws_name_the_field() {
        let mut ck = Checker::default();
        ContactParams::Linear { stiffness: -1.0, separation: true }.validate(&mut ck, "train.contact");
        ContactParams::Hertz { coefficient: None, wheel_radius: Some(5.0), tread: Tread::Conical }
            .validate(&mut ck, "train.contact");
        ContactParams::Hertz { coefficient: None, wheel_radius: None, tread: Tread::Conical }
            .validate(&mut ck, "train.contact");
        // Absurdly soft springs: not a contact (1e-3 N/m compressed by 1.3e8 m).
        ContactParams::Linear { stiffness: 1e-3, separation: true }.validate(&mut ck, "train.a");
        ContactParams::Hertz { coefficient: Some(1e-300), wheel_radius: None, tread: Tread::Conical }
            .validate(&mut ck, "train.b");
        // A tread with a coefficient would change nothing.
        ContactParams::Hertz { coefficient: Some(8e10), wheel_radius: None, tread: Tread::Worn }
            .validate(&mut ck, "train.c");
        let e = ck.finish().unwrap_err().to_string();
        assert!(e.contains("train.contact.stiffness: must be a finite number >= 1e7 N/m"), "{e}");
        assert!(e.contains("train.a.stiffness: must be a finite number >= 1e7 N/m") && e.contains("got 0.001"), "{e}");
        assert!(e.contains("train.b.coefficient: must be a finite number >= 1e8 N/m^1.5"), "{e}");
        assert!(e.contains("train.c.tread: applies only with wheel_radius"), "{e}");
        assert!(e.contains("train.contact.wheel_radius: must be a number in [0.2, 1] m, got 5"), "{e}");
        assert!(e.contains("train.contact: a hertz law needs coefficient"), "{e}");
    }
}
