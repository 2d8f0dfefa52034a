//! # trackdyn-solver
//!
//! Vertical dynamics of railway slab track under moving vehicles: the model of the seed
//! report (Tamkang University, "Dynamic response analysis of beam-type structures to moving
//! loads with high speeds (II)"), with its typos corrected.
//!
//! ## The model
//! All quantities SI (m, kg, s, N); deflection w positive downward, x along the track.
//! - **Rail**: Euler–Bernoulli beam EI, m on discrete **pads** (K_spr, C_spr at spacing L_spr)
//!   on a **slab** beam EpIp, mp — continuous, or free–free panels of length L_p — on a
//!   viscoelastic Winkler **foundation** K_CA, C (consistent element matrices).
//! - **Ends**: semi-infinite beam-on-elastic-foundation elements (Yin 1997, corrected: see
//!   [`model::element::semi_infinite`]) on the rail and slab, or free/pinned/clamped ends.
//! - **Vehicles** ([`model::vehicle`]): moving force, moving mass, sprung mass, bogie, car, consists,
//!   HSLM-A; the wheels follow the rail surface (rigid contact: a negative contact force is
//!   flagged, not hidden) or ride on contact springs that can lose contact ([`model::contact`]), over
//!   a smooth or irregular rail ([`model::irregularity`]).
//! - **Interaction** ([`step::fast`], [`step::reference`]): Yang & Yau's (1997) condensation of the Newmark-
//!   discretised vehicle equations into the track, with the convective terms of the moving
//!   contact point (on by default).
//! - **Time integration** ([`step::integrator`], [`run::simulate`]): Newmark-β average acceleration (or
//!   HHT-α) from static equilibrium; one step contract ([`step::StepSolver`]) for the fast and the
//!   reference path.
//! - **Results** ([`run::results`]): impact factor at a probe with R_s from the static influence
//!   line, contact forces, sprung-mass acceleration, pad force, slab deflection, foundation
//!   load, within an evaluation window that keeps the entry transient out.
//!
//! ## The rooms
//! The crate is four rooms, each a module whose docs open with its contract (what it holds,
//! what it may import): [`linalg`] (banded, dense and lane kernels), [`model`] (the validated
//! model and everything it is built of), [`step`] (one time step: the contract, the
//! integrator, the fast and the reference path) and [`run`] (the time loop, lane groups,
//! observers, the envelope, results), with the raw input ([`params`]), the errors and the
//! random generator beside them. This file is the door: the facade below is what a caller
//! needs; the rooms stay public for tests and benchmarks.
//!
//! The crate does no file I/O (except reading an irregularity profile file named in the
//! model, during validation), starts no threads and prints nothing: the study runner owns
//! those.
//!
//! ```
//! use trackdyn_solver::{ModelParams, simulate};
//! let text = r#"{
//!   "track": {"length": 30.0,
//!             "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
//!             "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
//!   "train": {"speed": 40.0, "vehicles": [{"type": "moving_force", "load": 1.0e5}]}
//! }"#;
//! let model = ModelParams::from_json_str(text)?.validate()?;
//! let out = simulate(&model)?;
//! assert!(out.results.impact_factor.abs() < 0.5);
//! # Ok::<(), trackdyn_solver::SolverError>(())
//! ```
#![deny(rustdoc::broken_intra_doc_links)]

pub mod error;
pub mod linalg;
pub mod model;
pub mod params;
pub mod rng;
pub mod run;
pub mod step;

pub use error::{InvalidField, SolverError};
pub use model::time_step::{MAX_STEPS, MIN_TIME_STEP};
pub use model::{Model, Output, Solver};
pub use params::ModelParams;
pub use run::batch::{PoolOptions, lane_width, run_group, run_group_with, run_pool, run_pool_counting};
pub use run::envelope::Watch;
pub use run::results::{Column, Results, SleeperResult, Value, VehicleResult, WheelResult, ZoneResult};
pub use run::simulate::{Outcome, RunOptions, SolvePath, simulate, simulate_with, simulate_with_history};
