//! The model file: plain named-field structs, deserialised from JSON, SI units throughout.
//!
//! These are the *raw* parameters as a user writes them. [`ModelParams::validate`] checks every
//! value once and builds the validated [`crate::model::Model`]; nothing downstream re-checks.
//! Unknown keys are rejected (`deny_unknown_fields`), so a typo never silently falls back to a
//! default.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

mod zones;

pub use zones::{
    BallastParams, SleeperParams, ZoneBallastParams, ZoneBeamParams, ZoneFoundationParams, ZonePadParams, ZoneParams,
    ZoneSleeperParams,
};

/// A complete model: the track, the train running over it, solver settings and outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelParams {
    /// The track structure (rail, pads, slab, foundation, ends, mesh).
    pub track: TrackParams,
    /// The vehicles and their common speed.
    pub train: TrainParams,
    /// Time integration settings.
    #[serde(default)]
    pub solver: SolverParams,
    /// What to evaluate and report.
    #[serde(default)]
    pub output: OutputParams,
}

/// The track, from the rail down to the foundation (report Fig. 3). Deflection is positive
/// downward; x runs along the track from 0 to `length`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackParams {
    /// Length of the meshed track \[m\]; > 0. Semi-infinite elements extend it at both ends.
    pub length: f64,
    /// The rail beam (the pair of rails lumped into one beam, as in the report).
    pub rail: BeamParams,
    /// Discrete rail pads joining the rail to the slab (or to rigid ground when there is no
    /// slab). Omit for a rail resting directly on the continuous foundation.
    #[serde(default)]
    pub pads: Option<PadParams>,
    /// The track slab beam. Omit for a rail on pads on rigid ground, or on the foundation.
    #[serde(default)]
    pub slab: Option<SlabParams>,
    /// Continuous viscoelastic Winkler foundation under the slab (CA mortar), or under the
    /// rail when there is no slab. Omit for none.
    #[serde(default)]
    pub foundation: Option<FoundationParams>,
    /// Boundary conditions at x = 0 and x = length.
    #[serde(default)]
    pub ends: EndParams,
    /// Finite-element mesh density.
    #[serde(default)]
    pub mesh: MeshParams,
    /// Vertical rail irregularity (roughness) under the wheels, positive = a dip (the rail
    /// surface below nominal). Omit for a smooth rail. See docs/irregularity.md.
    #[serde(default)]
    pub irregularity: Option<IrregularityParams>,
    /// Stretches of track whose layers take other values (transitions, voids under the slab,
    /// failed pads), in any order, not overlapping; see docs/zones.md. Omit for a uniform
    /// track.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub zones: Vec<ZoneParams>,
    /// Ballasted track: a sleeper under every pad on its ballast to fixed ground, instead of
    /// `slab` and `foundation` (docs/model.md, "Ballasted track"). Omit for none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sleepers: Option<SleeperParams>,
}

/// A vertical rail irregularity r(x), positive downward (a dip), as the wheels see it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum IrregularityParams {
    /// One cosine-shaped dip: r = (depth/2)(1 − cos(2π(x − centre + length/2)/length)) for
    /// |x − centre| < length/2, 0 elsewhere.
    CosineDip {
        /// Depth of the dip a \[m\]; > 0 and at most 0.05 (docs/irregularity.md).
        depth: f64,
        /// Length of the dip L_d \[m\]; > 0.
        length: f64,
        /// Position of the dip's centre x_c \[m\]; finite.
        centre: f64,
    },
    /// A measured or designed profile: a CSV file with the header `x_m,z_m` (position \[m\],
    /// irregularity \[m\], positive = a dip), x strictly increasing, linearly interpolated, 0
    /// outside the file's range; z must be 0 at the first and the last point. A relative path
    /// is relative to where it is written (docs/irregularity.md, "Profile files"). The solver
    /// reads no files: the reader of the model (the study layer) loads the file into `points`
    /// before validation.
    Profile {
        /// Path of the CSV file.
        file: String,
        /// The file's points as its reader parsed them, or why it could not (a constraint and
        /// the value, for the message under `track.irregularity.file`); `None` until it is
        /// loaded, which validation refuses. Not part of the model file (nor of a run's id).
        #[serde(skip)]
        #[schemars(skip)]
        points: Option<Result<std::sync::Arc<ProfilePoints>, (String, String)>>,
    },
    /// A random profile drawn from a one-sided PSD by harmonic superposition (random phases),
    /// reproducible from its seed on any machine.
    Random {
        /// The PSD it is drawn from.
        #[serde(deserialize_with = "spectrum_name")]
        spectrum: Spectrum,
        /// Shortest wavelength of the band λ_min \[m\]; > 0.
        wavelength_min: f64,
        /// Longest wavelength of the band λ_max \[m\]; > wavelength_min.
        wavelength_max: f64,
        /// Seed of the random generator [-]; integer >= 0. A Monte Carlo study sweeps it.
        #[serde(deserialize_with = "integer_seed")]
        seed: u64,
        /// Number of harmonics [-]; integer >= 1, at most 100000 and at most 2e9 harmonic
        /// evaluations with the grid's nodes. Default 1000.
        #[serde(default)]
        components: Option<u32>,
        /// Length of the smooth ramp that fades the profile in after x = 0 and out before
        /// x = track.length \[m\]; > 0, at most track.length/2. Default min(λ_max, track.length/4).
        #[serde(default)]
        ramp_length: Option<f64>,
    },
}

/// The points of a profile file: positions x \[m\], strictly increasing, and irregularities
/// z \[m\] (positive = a dip), as many as there are positions.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfilePoints {
    /// Positions \[m\].
    pub x: Vec<f64>,
    /// Irregularity at each position \[m\].
    pub z: Vec<f64>,
}

/// A vertical track irregularity PSD (one-sided, per rad/m: S(Ω) in m²/(rad/m)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Spectrum {
    /// German high-speed spectrum, low disturbance (A_v = 4.032e-7 m·rad).
    GermanLow,
    /// German high-speed spectrum, high disturbance (A_v = 1.080e-6 m·rad).
    GermanHigh,
    /// FRA vertical profile spectrum, track class 1 (A_v = 1.2107 cm²·rad/m).
    #[serde(rename = "fra_class_1")]
    FraClass1,
    /// FRA class 2 (A_v = 1.0181 cm²·rad/m).
    #[serde(rename = "fra_class_2")]
    FraClass2,
    /// FRA class 3 (A_v = 0.6816 cm²·rad/m).
    #[serde(rename = "fra_class_3")]
    FraClass3,
    /// FRA class 4 (A_v = 0.5376 cm²·rad/m).
    #[serde(rename = "fra_class_4")]
    FraClass4,
    /// FRA class 5 (A_v = 0.2095 cm²·rad/m).
    #[serde(rename = "fra_class_5")]
    FraClass5,
    /// FRA class 6 (A_v = 0.0339 cm²·rad/m).
    #[serde(rename = "fra_class_6")]
    FraClass6,
}

/// A seed: a JSON integer, or a number with no fractional part (a `range` sweep writes
/// `3.0`), in [0, 2^53] for a float.
fn integer_seed<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    let v = serde_json::Value::deserialize(d)?;
    if let Some(n) = v.as_u64() {
        return Ok(n);
    }
    match v.as_f64() {
        Some(x) if x >= 0.0 && x.fract() == 0.0 && x <= 9_007_199_254_740_992.0 => Ok(x as u64),
        _ => Err(serde::de::Error::custom(format!("seed: must be an integer >= 0, got {v}"))),
    }
}

/// The names of the spectra, as the model file writes them.
pub const SPECTRUM_NAMES: [&str; 8] = [
    "german_low",
    "german_high",
    "fra_class_1",
    "fra_class_2",
    "fra_class_3",
    "fra_class_4",
    "fra_class_5",
    "fra_class_6",
];

/// A spectrum by name; an unknown name is refused with the field's name and the known ones
/// (serde's own message would not name the field inside the tagged irregularity).
fn spectrum_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Spectrum, D::Error> {
    let v = serde_json::Value::deserialize(d)?;
    serde_json::from_value(v.clone()).map_err(|_| {
        serde::de::Error::custom(format!("spectrum: must be one of {}, got {v}", SPECTRUM_NAMES.join(", ")))
    })
}

/// An Euler–Bernoulli beam.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BeamParams {
    /// Flexural rigidity EI [N·m²]; > 0.
    pub bending_stiffness: f64,
    /// Mass per unit length [kg/m]; > 0.
    pub mass_per_length: f64,
}

/// Rail pads: discrete spring–dashpots at regular spacing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PadParams {
    /// Stiffness of one pad [N/m]; > 0.
    pub stiffness: f64,
    /// Viscous damping of one pad [N·s/m]; >= 0.
    #[serde(default)]
    pub damping: f64,
    /// Distance between adjacent pads \[m\]; > 0.
    pub spacing: f64,
    /// Position of the first pad \[m\]; in [0, spacing]. Default: the layout symmetric about the
    /// track midpoint, with the midpoint half-way between two pads (the report's layout:
    /// 0.275 m for L = 81.55 m, spacing 0.6 m).
    #[serde(default)]
    pub first_position: Option<f64>,
}

/// The track slab.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SlabParams {
    /// Flexural rigidity EpIp [N·m²]; > 0.
    pub bending_stiffness: f64,
    /// Mass per unit length [kg/m]; > 0.
    pub mass_per_length: f64,
    /// Length of the separate free–free slab panels \[m\]; > 0. Omit for a continuous slab.
    #[serde(default)]
    pub panel_length: Option<f64>,
    /// Position of the first panel joint \[m\]; in (0, panel_length]. Default: the central
    /// panel centred on the track midpoint (the report's layout: 4.775 m for L = 81.55 m,
    /// panels of 4.8 m).
    #[serde(default)]
    pub first_joint: Option<f64>,
}

/// A continuous viscoelastic (Winkler) foundation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FoundationParams {
    /// Stiffness per unit length of beam [N/m per m = N/m²]; > 0.
    pub stiffness: f64,
    /// Viscous damping per unit length of beam [N·s/m per m = N·s/m²]; >= 0.
    #[serde(default)]
    pub damping: f64,
}

/// Boundary condition at both track ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum EndKind {
    /// Semi-infinite beam-on-elastic-foundation elements (Yin 1997, corrected): the finite mesh
    /// behaves like an infinite track. The default.
    #[default]
    SemiInfinite,
    /// No support.
    Free,
    /// Deflection held at zero, rotation free (simply supported).
    Pinned,
    /// Deflection and rotation held at zero.
    Clamped,
}

/// Track ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct EndParams {
    /// The boundary condition, applied to the rail and the slab at both ends.
    #[serde(default)]
    pub kind: EndKind,
    /// Overrides of the rail's semi-infinite element. Defaults: k = pad stiffness / spacing
    /// (pads smeared) or the rail foundation's stiffness, m = rail mass per length, c = pad
    /// damping / spacing or the foundation's damping.
    #[serde(default)]
    pub rail: Option<SemiInfiniteParams>,
    /// Overrides of the slab's semi-infinite element. Defaults: the foundation's stiffness
    /// and damping and the slab mass per length.
    #[serde(default)]
    pub slab: Option<SemiInfiniteParams>,
}

/// Properties of a semi-infinite element; any field left out takes the default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct SemiInfiniteParams {
    /// Foundation stiffness per unit length k [N/m²]; > 0.
    #[serde(default)]
    pub stiffness: Option<f64>,
    /// Mass per unit length m [kg/m]; >= 0.
    #[serde(default)]
    pub mass: Option<f64>,
    /// Foundation damping per unit length c [N·s/m²]; >= 0.
    #[serde(default)]
    pub damping: Option<f64>,
}

/// Mesh density. Nodes are placed at every pad, panel joint and track end; each interval
/// between them is divided into equal elements no longer than the target length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshParams {
    /// Target element length as a fraction of the pad spacing: elements per pad bay [-];
    /// integer >= 1. Default 4 (elements of L_spr/4).
    #[serde(default = "default_elements_per_bay")]
    pub elements_per_pad_spacing: u32,
    /// Target element length \[m\] when there are no pads, or to override the rule above; > 0.
    #[serde(default)]
    pub max_element_length: Option<f64>,
}

fn default_elements_per_bay() -> u32 {
    4
}

impl Default for MeshParams {
    fn default() -> Self {
        MeshParams { elements_per_pad_spacing: default_elements_per_bay(), max_element_length: None }
    }
}

/// The train: vehicles at fixed offsets, all moving at one speed in +x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrainParams {
    /// Train speed V [m/s]; > 0.
    pub speed: f64,
    /// Position of the train front at t = 0 \[m\]; finite and < track.length. The front is the
    /// point the vehicle offsets are measured from: the leading wheel when its offset is 0, the
    /// front end of the first car for cars. Default 0: the train enters the mesh.
    #[serde(default)]
    pub start_position: f64,
    /// Acceleration of gravity g [m/s²]; >= 0. Turns masses into static loads.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// The vehicles, in any order; each at its offset behind the train's front. A `consist`
    /// expands into its cars, each a vehicle of its own in the per-vehicle results.
    pub vehicles: Vec<VehicleParams>,
    /// The wheel–rail contact law of every wheel that carries a mass (moving forces and the
    /// HSLM-A point forces stay forces). Default: rigid, the wheel follows the rail surface.
    #[serde(default)]
    pub contact: ContactParams,
    /// Defects on the wheels' treads (wheel flats), each on one wheel; several on one wheel
    /// add their profiles. Omit for round wheels (docs/model.md, "Wheel flats").
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel_defects: Vec<WheelDefectParams>,
}

/// A defect on the tread of one wheel, seen by that wheel as a dip in the rail surface that
/// comes back every turn of the wheel (docs/model.md, "Wheel flats").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WheelDefectParams {
    /// A wheel flat of length l on a wheel of radius R, of depth d = l²/(16R), in Zhai's
    /// formulation: where its leading edge meets the rail (first at x = `at`, then every 2πR of
    /// rolling) the wheel sees the profile (d/2)(1 − cos(2πs/l)) for 0 <= s < l, s the distance
    /// rolled into the flat, added to the rail irregularity under it.
    Flat {
        /// Index of the wheel [-]: the j of the `wheel_{j}` result columns (the wheels of the
        /// whole train in the order its vehicles list them, front to back within a vehicle);
        /// a wheel with a mass, not a moving force or an HSLM-A axle.
        #[serde(deserialize_with = "integer_index")]
        wheel: u32,
        /// Length of the flat l \[m\]; > 0, shorter than the circumference 2πR, and with a depth
        /// l²/(16R) of at most R/100 (l <= 0.4·R).
        #[serde(deserialize_with = "flat_length")]
        length: f64,
        /// Radius of the wheel R \[m\]; > 0.
        #[serde(deserialize_with = "flat_radius")]
        radius: f64,
        /// Where the flat's leading edge first meets the rail \[m\]; finite. Before it the wheel
        /// rolls as a round one.
        #[serde(deserialize_with = "flat_at")]
        at: f64,
    },
}

/// A number read inside an internally tagged object, whose serde errors name only the object:
/// the message names the field.
macro_rules! named_number {
    ($fn_name:ident, $field:literal) => {
        fn $fn_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
            let v = serde_json::Value::deserialize(d)?;
            v.as_f64().ok_or_else(|| serde::de::Error::custom(format!("{}: must be a number, got {v}", $field)))
        }
    };
}
named_number!(flat_length, "length");
named_number!(flat_radius, "radius");
named_number!(flat_at, "at");

/// A wheel index: a JSON integer, or a number with no fractional part (a `range` sweep writes
/// `3.0`), in [0, 2^32).
fn integer_index<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = serde_json::Value::deserialize(d)?;
    if let Some(n) = v.as_u64().and_then(|n| u32::try_from(n).ok()) {
        return Ok(n);
    }
    match v.as_f64() {
        Some(x) if x >= 0.0 && x.fract() == 0.0 && x < 4_294_967_296.0 => Ok(x as u32),
        _ => Err(serde::de::Error::custom(format!("wheel: must be an integer >= 0 (a wheel index), got {v}"))),
    }
}

/// The wheel–rail contact law (docs/contact.md). The contact compression δ = z_w − w − r is the
/// wheel's displacement z_w less the rail's w under it and the irregularity r (all positive
/// downward), measured from the wheel just touching the nominal rail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum ContactParams {
    /// The wheel follows the rail surface: no contact spring, the contact force is whatever
    /// keeps it there (negative when the real wheel would lift off). The default.
    // A struct variant with no fields, so that `deny_unknown_fields` refuses
    // `{"law": "rigid", "stiffness": 1e9}` (serde lets a unit variant of an internally
    // tagged enum ignore extra keys); it reads and writes as `{"law": "rigid"}` all the same.
    Rigid {},
    /// A linear contact spring F = k_H·δ.
    Linear {
        /// Contact stiffness k_H [N/m] of the modelled contact (per wheelset); >= 1e7 (softer is no contact: 1 cm of compression under a
        /// 100 kN wheel).
        stiffness: f64,
        /// Whether the wheel can lose contact (F = 0 for δ <= 0); without it the spring also
        /// pulls. Default true.
        #[serde(default = "default_true")]
        separation: bool,
    },
    /// Hertz's non-linear contact spring F = C_H·δ^(3/2) for δ > 0 and F = 0 otherwise (loss
    /// of contact). Give either `coefficient` or `wheel_radius`.
    Hertz {
        /// Hertz coefficient [N/m^1.5] of the modelled contact (one per wheel mass, i.e. per
        /// wheelset: both wheels' contacts together), used as given; >= 1e8 (softer is no
        /// contact: 1 cm of compression under a 100 kN wheel).
        #[serde(default)]
        coefficient: Option<f64>,
        /// Wheel rolling radius R \[m\], in [0.2, 1.0]: each wheel's C_H = G^(-3/2) with Jenkins
        /// et al.'s (1974) G(R) for the tread `tread`, and the modelled contact of the wheelset
        /// (two wheels in parallel) 2·C_H.
        #[serde(default)]
        wheel_radius: Option<f64>,
        /// Tread of the G(R) formula with `wheel_radius`: conical (new) or worn. Default conical;
        /// `worn` is refused together with `coefficient`, which it would not change.
        #[serde(default)]
        tread: Tread,
    },
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams::Rigid {}
    }
}

/// Wheel tread profile of the Hertz coefficient formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum Tread {
    /// A new conical tread: G = 4.57e-8·R^(-0.149) m/N^(2/3).
    #[default]
    Conical,
    /// A worn tread: G = 3.86e-8·R^(-0.115) m/N^(2/3).
    Worn,
}

fn default_gravity() -> f64 {
    9.81
}

/// One vehicle. `offset` is the distance \[m\] behind the front of the train of its first
/// (leading) wheel, or for a car of its front end; >= 0.
///
/// Sign conventions of the body DOFs: bounce positive downward, pitch positive when points
/// ahead (towards the train front) move down. Suspension forces are linear spring–dashpots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum VehicleParams {
    /// A constant force moving with the train (no inertia).
    MovingForce {
        /// Offset of the wheel behind the train front \[m\]; >= 0.
        #[serde(default)]
        offset: f64,
        /// The force, downward \[N\]; > 0.
        load: f64,
    },
    /// A mass moving in contact with the rail; its weight is the load.
    MovingMass {
        /// Offset of the wheel behind the train front \[m\]; >= 0.
        #[serde(default)]
        offset: f64,
        /// The moving mass \[kg\]; > 0.
        mass: f64,
    },
    /// The report's vehicle model: a static load on a sprung mass, suspended by a
    /// spring–dashpot on an unsprung wheel mass that follows the rail.
    SprungMass {
        /// Offset of the wheel behind the train front \[m\]; >= 0.
        #[serde(default)]
        offset: f64,
        /// Static load carried by the sprung mass, e.g. the car-body share W_car/4·g \[N\]; >= 0.
        load: f64,
        /// Sprung mass M_s \[kg\]; > 0.
        sprung_mass: f64,
        /// Suspension stiffness k_s [N/m]; > 0.
        stiffness: f64,
        /// Suspension damping c_s [N·s/m]; >= 0.
        damping: f64,
        /// Unsprung (wheel) mass m_w \[kg\]; >= 0.
        wheel_mass: f64,
    },
    /// A bogie on its own (the report's year-2 model): a rigid frame in bounce and pitch that
    /// carries a static load at its centre (its share of the car-body weight), on two
    /// wheelsets `wheelbase` apart through a primary suspension per wheelset. The frame couples
    /// its two wheels. Its weight is added to the carried load.
    Bogie {
        /// Offset of the leading wheelset behind the train front \[m\]; >= 0. The bogie centre is
        /// `wheelbase`/2 behind it.
        #[serde(default)]
        offset: f64,
        /// Static load carried at the bogie centre, e.g. half the car-body weight W_car/2·g \[N\];
        /// >= 0. It carries no mass.
        load: f64,
        /// Bogie frame mass M_b \[kg\]; > 0.
        mass: f64,
        /// Pitch moment of inertia of the frame about its centre [kg·m²]; > 0.
        pitch_inertia: f64,
        /// Distance between the two wheelsets L_b \[m\]; > 0.
        wheelbase: f64,
        /// Primary suspension stiffness, per wheelset [N/m]; > 0.
        primary_stiffness: f64,
        /// Primary suspension damping, per wheelset [N·s/m]; >= 0.
        primary_damping: f64,
        /// Unsprung mass of one wheelset m_w \[kg\]; >= 0.
        wheel_mass: f64,
    },
    /// A four-axle car (10 DOF): a rigid car body in bounce and pitch on two identical bogies
    /// through a secondary suspension per bogie; each bogie as in `bogie`.
    Car(CarParams),
    /// `count` identical cars coupled one behind another: car k (k = 0, 1, …) is the `car`
    /// with its front end at `car.offset + k·car.length`. Each car is a vehicle of its own in
    /// the results.
    Consist {
        /// Number of cars [-]; integer >= 1.
        count: u32,
        /// The car, with the offset of the first car's front end.
        car: CarParams,
    },
    /// One of the ten HSLM-A universal trains of EN 1991-2 (high-speed load model A, §6.4.6.1.1
    /// Table 6.3 and Figure 6.12; Annex E gives its limits of validity) as moving forces: two
    /// power cars, two end coaches and N intermediate coaches on shared (articulated) bogies,
    /// every axle a point force P. The table, the axle layout and their source are in the
    /// solver's `model/vehicle/hslm.rs`.
    HslmA {
        /// Offset of the leading axle behind the train front \[m\]; >= 0.
        #[serde(default)]
        offset: f64,
        /// Which train: HSLM-A1 … HSLM-A10 [-]; integer in 1..=10.
        number: u32,
    },
}

/// A four-axle car: car body on two identical bogies. The car body's centre of mass lies
/// `centre_of_mass_offset` ahead of the midpoint between the bogie centres, so the static
/// body weight splits between the bogies by the lever rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CarParams {
    /// Offset of the car's front end (coupling plane) behind the train front \[m\]; >= 0.
    /// Default 0.
    #[serde(default)]
    pub offset: f64,
    /// Car length over couplers \[m\]; > 0, >= front_overhang + bogie_spacing +
    /// bogie.wheelbase/2 (the wheels lie within the car). In a consist, the next car's front
    /// end is this far behind.
    pub length: f64,
    /// Distance from the car's front end to the centre of the leading bogie \[m\];
    /// >= bogie.wheelbase/2 (the leading wheelset lies within the car).
    pub front_overhang: f64,
    /// Distance between the two bogie centres \[m\]; >= bogie.wheelbase (the bogies do not
    /// overlap).
    pub bogie_spacing: f64,
    /// Car body mass M_c \[kg\]; > 0. Its weight is the static load the body puts on the bogies.
    pub body_mass: f64,
    /// Pitch moment of inertia of the car body about its centre of mass [kg·m²]; > 0.
    pub body_pitch_inertia: f64,
    /// Distance of the car body's centre of mass ahead of the midpoint between the bogie
    /// centres \[m\]; |e| < bogie_spacing/2. Default 0 (equal bogie loads).
    #[serde(default)]
    pub centre_of_mass_offset: f64,
    /// Secondary suspension stiffness, per bogie [N/m]; > 0.
    pub secondary_stiffness: f64,
    /// Secondary suspension damping, per bogie [N·s/m]; >= 0.
    pub secondary_damping: f64,
    /// The two bogies (identical).
    pub bogie: BogieParams,
}

/// A bogie of a car: rigid frame (bounce and pitch), primary suspension per wheelset, two
/// wheelsets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BogieParams {
    /// Bogie frame mass M_b \[kg\]; > 0.
    pub mass: f64,
    /// Pitch moment of inertia of the frame about its centre [kg·m²]; > 0.
    pub pitch_inertia: f64,
    /// Distance between the two wheelsets L_b \[m\]; > 0.
    pub wheelbase: f64,
    /// Primary suspension stiffness, per wheelset [N/m]; > 0.
    pub primary_stiffness: f64,
    /// Primary suspension damping, per wheelset [N·s/m]; >= 0.
    pub primary_damping: f64,
    /// Unsprung mass of one wheelset m_w \[kg\]; >= 0.
    pub wheel_mass: f64,
}

/// Time integration: Newmark-β with average acceleration (β = 1/4, γ = 1/2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SolverParams {
    /// Explicit time step \[s\]; > 0, taken as given. Omit for the automatic rule: the smallest
    /// of (shortest element / V / `steps_per_element`) and, for each frequency f the model has,
    /// 1 / (n · f) with n steps per period of f. The frequencies: the track's modes (the
    /// loaded-track frequency of report eq. 5 over the track and its zones, the pad-passing
    /// frequency V/L_spr, the first frequency of a beam on neither pads nor a foundation, on
    /// ballasted track a sleeper's between its pad and its ballast), the wheel–rail contact
    /// frequency (with a contact spring), V/λ_min of the irregularity, V/l of the shortest
    /// wheel flat, and with the rigid law over a cosine dip or a wheel flat the jump of its
    /// curvature (80 steps per V²·Δr″/(80 · 1e-3 m/s)). n is `steps_per_period` for the
    /// track's modes, and for the others as `accuracy` says. The step is then rounded down onto
    /// the grid 2^(−k/16) s, so that neighbouring speeds share a step.
    #[serde(default)]
    pub time_step: Option<f64>,
    /// How finely the automatic step resolves a contact spring: `"standard"` (the default: 64
    /// steps per period of the contact frequency at the default `steps_per_period`) or `"fine"`
    /// (the rule before: 80, and the rail's pinned–pinned mode between pads too, about twice
    /// the steps); docs/contact.md, "The time step". Ignored when `time_step` is given.
    #[serde(default)]
    pub accuracy: Accuracy,
    /// Time steps while a wheel crosses the shortest element [-]; >= 1. Default 4.
    #[serde(default = "default_steps_per_element")]
    pub steps_per_element: f64,
    /// Time steps per period of the track's modes and the excitation [-] (loaded track, pad
    /// passing, beam, sleeper, irregularity, wheel flat), and under `accuracy` `"fine"` of
    /// every frequency (`"standard"` gives the contact frequency `steps_per_period`/1.25); a
    /// number >= 4. Default 80: the report's peaks (R_d, contact force, sprung acceleration)
    /// then agree with dt/4 to about 1% (tests/validation/time_step_rule.rs); 40 leaves the
    /// sprung acceleration 3% off at 37 m/s.
    #[serde(default = "default_steps_per_period")]
    pub steps_per_period: f64,
    /// Include the convective terms of the moving contact point (the wheel follows
    /// w(Vt, t): acceleration N·ü + 2V·N′·u̇ + V²·N″·u). Default true; false gives the
    /// simplified symmetric formulation.
    #[serde(default = "default_true")]
    pub convective_terms: bool,
    /// High-frequency spectral radius ρ∞ of the time integrator [-]; in [0.5, 1]. 1: Newmark's
    /// average acceleration (β = 1/4, γ = 1/2) as in the report, second order and without
    /// numerical dissipation. Below 1: the HHT-α method (Hilber, Hughes & Taylor 1977) with
    /// α = (1 − ρ∞)/(1 + ρ∞), still second order, which damps the modes the step cannot
    /// resolve. Omit for the default: 1 for a train of one wheel (the report's model), 0.9 for
    /// more wheels, whose moving contacts pump energy into those unresolved modes under average
    /// acceleration until the response grows without bound (docs/vehicles.md, "Numerical
    /// stability").
    #[serde(default)]
    pub spectral_radius: Option<f64>,
    /// Simulated time after the last wheel has left the meshed track \[s\]; >= 0. Default 0.
    #[serde(default)]
    pub extra_time: f64,
}

/// How finely the automatic time step resolves a contact spring (docs/contact.md, "Accuracy of
/// the automatic step"). Both keep `steps_per_period` steps per period of the track's modes
/// (loaded track, pad passing, beam, sleeper) and over the passage of the shortest
/// irregularity wavelength and wheel flat, so a run with the rigid contact has the same step
/// under both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Accuracy {
    /// The step a result needs: the peak contact force and the peak rail deflection at the
    /// probe within 1 % of a run at a quarter of the step, the peak body accelerations within
    /// 1 % or 0.005 m/s², and the impact factor within 0.002, over the matrix of
    /// docs/contact.md. The contact frequency gets `steps_per_period`/1.25 steps per period
    /// (64 at the default 80), and the rail's pinned–pinned mode between pads is not resolved.
    /// A train with a wheel flat keeps the `fine` rule: its impacts are outside that matrix.
    #[default]
    Standard,
    /// The earlier, stricter rule: `steps_per_period` steps per period of every frequency,
    /// and of the rail's pinned–pinned mode between pads too when it is within 4 times the
    /// contact frequency. With a Hertz contact on the report's track, about twice the steps of
    /// `standard`.
    Fine,
}

fn default_steps_per_element() -> f64 {
    4.0
}
fn default_steps_per_period() -> f64 {
    80.0
}
fn default_true() -> bool {
    true
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            time_step: None,
            accuracy: Accuracy::default(),
            steps_per_element: default_steps_per_element(),
            steps_per_period: default_steps_per_period(),
            convective_terms: true,
            spectral_radius: None,
            extra_time: 0.0,
        }
    }
}

/// What to evaluate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputParams {
    /// Position of the probe where the impact factor is evaluated \[m\]; in [0, length].
    /// Default: the track midpoint.
    #[serde(default)]
    pub probe: Option<f64>,
    /// Evaluation window as fractions of the track length [-]: wheel and vehicle maxima are
    /// taken while the wheel (vehicle centre) is inside it, track maxima (pad force, slab
    /// deflection, foundation load) over the pads and nodes inside it. Default [0.25, 0.75],
    /// the central half, which keeps the entry transient at x = 0 out of the maxima.
    #[serde(default = "default_window")]
    pub evaluation_window: [f64; 2],
    /// Cut-off of a second-order Butterworth low-pass applied to the contact force before
    /// its filtered maximum is taken \[Hz\]; > 0. Omit for none (the filtered columns are then
    /// empty).
    #[serde(default)]
    pub contact_force_lowpass: Option<f64>,
    /// Extra positions \[m\] where the rail deflection history is recorded when histories are
    /// asked for (the probe is always recorded).
    #[serde(default)]
    pub history_points: Vec<f64>,
}

fn default_window() -> [f64; 2] {
    [0.25, 0.75]
}

impl Default for OutputParams {
    fn default() -> Self {
        OutputParams {
            probe: None,
            evaluation_window: default_window(),
            contact_force_lowpass: None,
            history_points: Vec::new(),
        }
    }
}

impl ModelParams {
    /// Parse a model from JSON text. Syntax errors carry line and column; format errors
    /// (unknown keys, wrong types) carry the path of the field.
    pub fn from_json_str(text: &str) -> Result<Self, crate::error::SolverError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| format_error(&e))
    }

    /// Build a model from an already parsed JSON value; format errors carry the field path.
    pub fn from_json_value(value: &serde_json::Value) -> Result<Self, crate::error::SolverError> {
        serde_path_to_error::deserialize(value).map_err(|e| format_error(&e))
    }
}

/// The unit of every numeric model field by dotted path (`[]` stands for any array index), as
/// its documentation above states it; `1` for dimensionless. Declared here, in code, so that
/// the study runner's Parquet metadata ([`unit_of`]) does not depend on the wording of a doc
/// comment; a unit test checks that the two agree.
pub const UNITS: &[(&str, &str)] = &[
    ("output.contact_force_lowpass", "Hz"),
    ("output.evaluation_window", "1"),
    ("output.history_points", "m"),
    ("output.probe", "m"),
    ("solver.extra_time", "s"),
    ("solver.spectral_radius", "1"),
    ("solver.steps_per_element", "1"),
    ("solver.steps_per_period", "1"),
    ("solver.time_step", "s"),
    ("track.ends.rail.damping", "N·s/m²"),
    ("track.ends.rail.mass", "kg/m"),
    ("track.ends.rail.stiffness", "N/m²"),
    ("track.ends.slab.damping", "N·s/m²"),
    ("track.ends.slab.mass", "kg/m"),
    ("track.ends.slab.stiffness", "N/m²"),
    ("track.foundation.damping", "N·s/m²"),
    ("track.foundation.stiffness", "N/m²"),
    ("track.irregularity.centre", "m"),
    ("track.irregularity.components", "1"),
    ("track.irregularity.depth", "m"),
    ("track.irregularity.length", "m"),
    ("track.irregularity.ramp_length", "m"),
    ("track.irregularity.seed", "1"),
    ("track.irregularity.wavelength_max", "m"),
    ("track.irregularity.wavelength_min", "m"),
    ("track.length", "m"),
    ("track.mesh.elements_per_pad_spacing", "1"),
    ("track.mesh.max_element_length", "m"),
    ("track.pads.damping", "N·s/m"),
    ("track.pads.first_position", "m"),
    ("track.pads.spacing", "m"),
    ("track.pads.stiffness", "N/m"),
    ("track.rail.bending_stiffness", "N·m²"),
    ("track.rail.mass_per_length", "kg/m"),
    ("track.slab.bending_stiffness", "N·m²"),
    ("track.slab.first_joint", "m"),
    ("track.slab.mass_per_length", "kg/m"),
    ("track.slab.panel_length", "m"),
    ("track.sleepers.ballast.damping", "N·s/m"),
    ("track.sleepers.ballast.stiffness", "N/m"),
    ("track.sleepers.mass", "kg"),
    ("track.zones[].foundation.damping", "N·s/m²"),
    ("track.zones[].foundation.stiffness", "N/m²"),
    ("track.zones[].from", "m"),
    ("track.zones[].pads.damping", "N·s/m"),
    ("track.zones[].pads.stiffness", "N/m"),
    ("track.zones[].rail.bending_stiffness", "N·m²"),
    ("track.zones[].rail.mass_per_length", "kg/m"),
    ("track.zones[].slab.bending_stiffness", "N·m²"),
    ("track.zones[].slab.mass_per_length", "kg/m"),
    ("track.zones[].sleepers.ballast.damping", "N·s/m"),
    ("track.zones[].sleepers.ballast.stiffness", "N/m"),
    ("track.zones[].sleepers.mass", "kg"),
    ("track.zones[].to", "m"),
    ("train.contact.coefficient", "N/m^1.5"),
    ("train.contact.stiffness", "N/m"),
    ("train.contact.wheel_radius", "m"),
    ("train.gravity", "m/s²"),
    ("train.speed", "m/s"),
    ("train.start_position", "m"),
    ("train.vehicles[].body_mass", "kg"),
    ("train.vehicles[].body_pitch_inertia", "kg·m²"),
    ("train.vehicles[].bogie.mass", "kg"),
    ("train.vehicles[].bogie.pitch_inertia", "kg·m²"),
    ("train.vehicles[].bogie.primary_damping", "N·s/m"),
    ("train.vehicles[].bogie.primary_stiffness", "N/m"),
    ("train.vehicles[].bogie.wheel_mass", "kg"),
    ("train.vehicles[].bogie.wheelbase", "m"),
    ("train.vehicles[].bogie_spacing", "m"),
    ("train.vehicles[].car.body_mass", "kg"),
    ("train.vehicles[].car.body_pitch_inertia", "kg·m²"),
    ("train.vehicles[].car.bogie.mass", "kg"),
    ("train.vehicles[].car.bogie.pitch_inertia", "kg·m²"),
    ("train.vehicles[].car.bogie.primary_damping", "N·s/m"),
    ("train.vehicles[].car.bogie.primary_stiffness", "N/m"),
    ("train.vehicles[].car.bogie.wheel_mass", "kg"),
    ("train.vehicles[].car.bogie.wheelbase", "m"),
    ("train.vehicles[].car.bogie_spacing", "m"),
    ("train.vehicles[].car.centre_of_mass_offset", "m"),
    ("train.vehicles[].car.front_overhang", "m"),
    ("train.vehicles[].car.length", "m"),
    ("train.vehicles[].car.offset", "m"),
    ("train.vehicles[].car.secondary_damping", "N·s/m"),
    ("train.vehicles[].car.secondary_stiffness", "N/m"),
    ("train.vehicles[].centre_of_mass_offset", "m"),
    ("train.vehicles[].count", "1"),
    ("train.vehicles[].damping", "N·s/m"),
    ("train.vehicles[].front_overhang", "m"),
    ("train.vehicles[].length", "m"),
    ("train.vehicles[].load", "N"),
    ("train.vehicles[].mass", "kg"),
    ("train.vehicles[].number", "1"),
    ("train.vehicles[].offset", "m"),
    ("train.vehicles[].pitch_inertia", "kg·m²"),
    ("train.vehicles[].primary_damping", "N·s/m"),
    ("train.vehicles[].primary_stiffness", "N/m"),
    ("train.vehicles[].secondary_damping", "N·s/m"),
    ("train.vehicles[].secondary_stiffness", "N/m"),
    ("train.vehicles[].sprung_mass", "kg"),
    ("train.vehicles[].stiffness", "N/m"),
    ("train.vehicles[].wheel_mass", "kg"),
    ("train.vehicles[].wheelbase", "m"),
    ("train.wheel_defects[].at", "m"),
    ("train.wheel_defects[].length", "m"),
    ("train.wheel_defects[].radius", "m"),
    ("train.wheel_defects[].wheel", "1"),
];

/// The unit of the model field at `dotted` (`train.vehicles[0].load` → `N`, `track.pads.stiffness`
/// → `N/m`); `None` for a field without one (a flag, a kind, an array element) or an unknown
/// path.
pub fn unit_of(dotted: &str) -> Option<&'static str> {
    // Every `[index]` becomes `[]`.
    let mut key = String::with_capacity(dotted.len());
    let mut in_index = false;
    for c in dotted.chars() {
        match c {
            '[' => {
                in_index = true;
                key.push('[');
            }
            ']' => {
                in_index = false;
                key.push(']');
            }
            _ if in_index => {}
            _ => key.push(c),
        }
    }
    UNITS.iter().find(|(p, _)| *p == key).map(|(_, u)| *u)
}

fn format_error(e: &serde_path_to_error::Error<serde_json::Error>) -> crate::error::SolverError {
    let inner = e.inner();
    let path = e.path().to_string();
    let msg = if inner.is_syntax() || inner.is_eof() {
        format!("invalid JSON at line {} column {}: {inner}", inner.line(), inner.column())
    } else if path == "." || path.is_empty() {
        inner.to_string()
    } else {
        format!("{path}: {inner}")
    };
    crate::error::SolverError::Format(user_words(&msg))
}

/// A serde message in the model file's words: the Rust type names it gives for what was
/// expected (`internally tagged enum ContactParams`, `struct TrackParams`) become what the
/// file must hold there.
fn user_words(msg: &str) -> String {
    const TAGGED: [(&str, &str); 4] = [
        ("internally tagged enum ContactParams", "a contact law object such as {\"law\": \"hertz\", ...}"),
        ("internally tagged enum IrregularityParams", "an irregularity object such as {\"kind\": \"cosine_dip\", ...}"),
        ("internally tagged enum VehicleParams", "a vehicle object such as {\"type\": \"moving_force\", ...}"),
        ("internally tagged enum WheelDefectParams", "a wheel defect object such as {\"kind\": \"flat\", ...}"),
    ];
    let mut out = msg.to_string();
    for (rust, user) in TAGGED {
        out = out.replace(rust, user);
    }
    for (prefix, user) in [("struct ", "an object"), ("enum ", "one of the names listed in the schema")] {
        while let Some(i) = out.find(&format!("expected {prefix}")) {
            let start = i + "expected ".len();
            let name_end = out[start + prefix.len()..]
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .map_or(out.len(), |e| start + prefix.len() + e);
            out.replace_range(start..name_end, user);
        }
    }
    out
}

/// The field docs write a unit in escaped brackets (`\[m\]`), so that rustdoc does not read
/// it as a link; a schema made from them (`schemars::schema_for!`) carries the text users read,
/// `[m]`. Replaces `\[` and `\]` by `[` and `]` in every `description` of `schema`.
pub fn plain_descriptions(schema: &mut serde_json::Value) {
    match schema {
        serde_json::Value::Object(map) => {
            for (key, value) in map.iter_mut() {
                match value {
                    serde_json::Value::String(text) if key == "description" => {
                        *text = text.replace("\\[", "[").replace("\\]", "]");
                    }
                    _ => plain_descriptions(value),
                }
            }
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(plain_descriptions),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    /// The schema node of `dotted` (through `$ref`s and the vehicle variants).
    fn node<'a>(schema: &'a Value, dotted: &str) -> Option<&'a Value> {
        let defs = &schema["$defs"];
        let resolve = |mut s: &'a Value| {
            while let Some(r) = s.get("$ref").and_then(Value::as_str) {
                s = &defs[r.strip_prefix("#/$defs/")?];
            }
            Some(s)
        };
        fn child<'a>(
            s: &'a Value,
            key: Option<&str>,
            resolve: &dyn Fn(&'a Value) -> Option<&'a Value>,
        ) -> Option<&'a Value> {
            let s = resolve(s)?;
            let direct = match key {
                Some(k) => s.get("properties").and_then(|p| p.get(k)),
                None => s.get("items"),
            };
            direct.or_else(|| {
                ["oneOf", "anyOf", "allOf"]
                    .iter()
                    .flat_map(|c| s.get(*c).and_then(Value::as_array).into_iter().flatten())
                    .find_map(|v| child(v, key, resolve))
            })
        }
        let mut cur = schema;
        for part in dotted.split('.') {
            let (name, index) = part.strip_suffix("[]").map_or((part, false), |n| (n, true));
            cur = child(cur, Some(name), &resolve)?;
            if index {
                cur = child(cur, None, &resolve)?;
            }
        }
        Some(cur)
    }

    /// Each declared unit is the one the field's documentation states in brackets (`[N/m]`,
    /// `[N/m per m = N/m²]`, `[-]` for 1), so the docs, the schema and the Parquet metadata say
    /// the same.
    #[test]
    fn declared_units_match_the_field_docs() {
        let mut schema = serde_json::to_value(schemars::schema_for!(ModelParams)).unwrap();
        plain_descriptions(&mut schema);
        for (path, unit) in UNITS {
            let field = node(&schema, path).unwrap_or_else(|| panic!("{path}: not a model field"));
            let doc = field.get("description").and_then(Value::as_str).unwrap_or("");
            let stated = if *unit == "1" { "-".to_string() } else { (*unit).to_string() };
            let bracket = doc.find('[').and_then(|a| doc[a..].find(']').map(|b| &doc[a + 1..a + b]));
            let ok = bracket.is_some_and(|b| b == stated || b.ends_with(&format!("= {stated}")));
            assert!(ok, "{path}: declared [{unit}], documented {doc:?}");
        }
    }

    #[test]
    fn unit_of_reads_indices_as_any() {
        assert_eq!(unit_of("train.speed"), Some("m/s"));
        assert_eq!(unit_of("train.vehicles[3].load"), Some("N"));
        assert_eq!(unit_of("train.vehicles[0].car.bogie.primary_stiffness"), Some("N/m"));
        assert_eq!(unit_of("track.foundation.stiffness"), Some("N/m²"));
        assert_eq!(unit_of("solver.convective_terms"), None);
        assert_eq!(unit_of("track.no_such_field"), None);
    }
}
