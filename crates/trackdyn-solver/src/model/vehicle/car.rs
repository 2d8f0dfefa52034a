//! The four-axle car (10 DOF): a rigid car body in bounce z_c and pitch θ_c about its centre
//! of mass, on two identical [bogies](super::bogie) through one secondary spring–dashpot per
//! bogie, each bogie on two wheelsets.
//!
//! Geometry along the car, measured backwards from its front end (coupling plane): the leading
//! bogie centre at `front_overhang`, the trailing one `bogie_spacing` = 2·l behind it, and the
//! body's centre of mass `centre_of_mass_offset` = e ahead of the midpoint between them. The
//! body point above the leading bogie centre is (l − e) ahead of the centre of mass and moves
//! z_c + (l − e)·θ_c; the one above the trailing bogie moves z_c − (l + e)·θ_c.
//!
//! Statics (rigid track): the body weight M_c·g splits by the lever rule, (1/2 + e/(2l)) on
//! the leading bogie and (1/2 − e/(2l)) on the trailing one; each bogie passes its share plus
//! its own weight equally to its two wheelsets.

use super::bogie;
use super::{Body, BodyRole, Builder, Dof, DofKind};
use crate::error::Checker;
use crate::params::CarParams;

/// Check the car's parameters; errors name `{path}.field`. True when all are valid.
pub(crate) fn check(ck: &mut Checker, path: &str, c: &CarParams) -> bool {
    let before = ck.count();
    let p = |f: &str| format!("{path}.{f}");
    ck.non_negative(&p("offset"), c.offset);
    ck.positive(&p("length"), c.length);
    ck.non_negative(&p("front_overhang"), c.front_overhang);
    ck.positive(&p("bogie_spacing"), c.bogie_spacing);
    ck.positive(&p("body_mass"), c.body_mass);
    ck.positive(&p("body_pitch_inertia"), c.body_pitch_inertia);
    ck.finite(&p("centre_of_mass_offset"), c.centre_of_mass_offset);
    ck.positive(&p("secondary_stiffness"), c.secondary_stiffness);
    ck.non_negative(&p("secondary_damping"), c.secondary_damping);
    bogie::check(ck, &p("bogie"), &c.bogie);
    if ck.count() > before {
        return false;
    }
    let lb = c.bogie.wheelbase;
    if c.front_overhang < 0.5 * lb {
        ck.push(
            &p("front_overhang"),
            &format!("must be >= bogie.wheelbase/2 ({} m): the leading wheelset lies within the car", 0.5 * lb),
            c.front_overhang,
        );
    }
    if c.bogie_spacing < lb {
        ck.push(
            &p("bogie_spacing"),
            &format!("must be >= bogie.wheelbase ({lb} m): the bogies must not overlap"),
            c.bogie_spacing,
        );
    }
    let need = c.front_overhang + c.bogie_spacing + 0.5 * lb;
    if c.length < need {
        ck.push(
            &p("length"),
            &format!("must be >= front_overhang + bogie_spacing + bogie.wheelbase/2 ({need} m): the wheels lie within the car"),
            c.length,
        );
    }
    if c.centre_of_mass_offset.abs() >= 0.5 * c.bogie_spacing {
        ck.push(
            &p("centre_of_mass_offset"),
            &format!(
                "must satisfy |e| < bogie_spacing/2 ({} m): the centre of mass lies between the bogies",
                0.5 * c.bogie_spacing
            ),
            c.centre_of_mass_offset,
        );
    }
    ck.count() == before
}

/// Add the car with its front end `front` [m] behind the train front, as the next vehicle.
pub(crate) fn add(b: &mut Builder, c: &CarParams, front: f64, g: f64) {
    let n = b.next_vehicle();
    let (w0, _) = b.counts();
    let c1 = front + c.front_overhang;
    let c2 = c1 + c.bogie_spacing;
    let b1 = bogie::add(b, n, &c.bogie, c1, g, format!("vehicle_{n}.bogie_0"), 0.0);
    let b2 = bogie::add(b, n, &c.bogie, c2, g, format!("vehicle_{n}.bogie_1"), 0.0);
    let (w1, _) = b.counts();
    let wheels: Vec<Dof> = (w0..w1).map(Dof::Wheel).collect();
    let l = 0.5 * c.bogie_spacing;
    let e = c.centre_of_mass_offset;
    let name = format!("vehicle_{n}.sprung");
    let (vehicle, role) = (n, BodyRole::Sprung);
    let pitch_name = format!("{name}_pitch");
    let z =
        b.body(Body { vehicle, kind: DofKind::Bounce, role, name, mass: c.body_mass, load: c.body_mass * g }, &wheels);
    let pitch = Body { vehicle, kind: DofKind::Pitch, role, name: pitch_name, mass: c.body_pitch_inertia, load: 0.0 };
    let th = b.body(pitch, &wheels);
    b.spring(c.secondary_stiffness, c.secondary_damping, vec![(z, 1.0), (th, l - e), (b1, -1.0)]);
    b.spring(c.secondary_stiffness, c.secondary_damping, vec![(z, 1.0), (th, -(l + e)), (b2, -1.0)]);
}
