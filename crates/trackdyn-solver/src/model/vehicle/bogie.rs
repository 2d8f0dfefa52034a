//! The rigid bogie (the report's year-2 model): a frame in bounce z and pitch θ about its
//! centre, on two wheelsets `wheelbase` = L_b apart through one primary spring–dashpot each.
//!
//! With a = L_b/2, the frame point above the leading wheelset moves z + a·θ and the one above
//! the trailing wheelset z − a·θ; each primary suspension stretches by (frame point − wheel).
//! On a rigid track the bounce and pitch modes decouple:
//! ω_z² = 2k_p/M_b and ω_θ² = 2k_p·a²/J_b.
//! Static loads: the carried load (car-body share) and the frame weight at the centre, split
//! equally between the two wheelsets, plus each wheelset's own weight.

use super::{Body, BodyRole, Builder, Dof, DofKind};
use crate::error::Checker;
use crate::params::BogieParams;

/// Check the bogie's parameters; errors name `{path}.field`.
pub(crate) fn check(ck: &mut Checker, path: &str, b: &BogieParams) {
    let p = |f: &str| format!("{path}.{f}");
    ck.positive(&p("mass"), b.mass);
    ck.positive(&p("pitch_inertia"), b.pitch_inertia);
    ck.positive(&p("wheelbase"), b.wheelbase);
    ck.positive(&p("primary_stiffness"), b.primary_stiffness);
    ck.non_negative(&p("primary_damping"), b.primary_damping);
    ck.non_negative(&p("wheel_mass"), b.wheel_mass);
}

/// Add a bogie of vehicle `vehicle` with its centre `centre` [m] behind the train front,
/// carrying the static load `load` [N] at its centre; its body DOFs are named `name` and
/// `{name}_pitch`. Returns the frame's bounce DOF.
pub(crate) fn add(
    b: &mut Builder,
    vehicle: usize,
    p: &BogieParams,
    centre: f64,
    g: f64,
    name: String,
    load: f64,
) -> Dof {
    let role = BodyRole::Bogie;
    let a = 0.5 * p.wheelbase;
    let front = b.wheel(centre - a, p.wheel_mass, p.wheel_mass * g);
    let rear = b.wheel(centre + a, p.wheel_mass, p.wheel_mass * g);
    let wheels = [front, rear];
    let pitch_name = format!("{name}_pitch");
    let z = b.body(Body { vehicle, kind: DofKind::Bounce, role, name, mass: p.mass, load: load + p.mass * g }, &wheels);
    let pitch = Body { vehicle, kind: DofKind::Pitch, role, name: pitch_name, mass: p.pitch_inertia, load: 0.0 };
    let theta = b.body(pitch, &wheels);
    b.spring(p.primary_stiffness, p.primary_damping, vec![(z, 1.0), (theta, a), (front, -1.0)]);
    b.spring(p.primary_stiffness, p.primary_damping, vec![(z, 1.0), (theta, -a), (rear, -1.0)]);
    z
}
