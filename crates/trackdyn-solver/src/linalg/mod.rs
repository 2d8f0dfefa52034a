//! # The linear-algebra room
//!
//! **Holds** the kernels the solver's numbers pass through: symmetric banded matrices and
//! their LDLᵀ factor with local solves ([`banded`]), a small dense LU ([`dense`]), and the
//! lane kernels that run the banded products and substitutions of several runs at once
//! ([`lanes`]). Nothing here knows a rail, a wheel or a time step: the kernels take matrices
//! and vectors.
//!
//! **May import** [`crate::error`] only (and external crates).

pub mod banded;
pub mod dense;
pub mod lanes;
