//! # The run room
//!
//! **Holds** the time loop over a [`crate::model::Model`] ([`simulate`]: static start, one
//! step solve per time step through [`crate::step::StepSolver`], the blow-up checks), the lane
//! groups that step runs sharing one track operator together ([`batch`]), the view of a
//! committed step ([`view`]), the observers ([`observe`]), the peak envelope ([`envelope`],
//! its running maxima in `peak`) and the results it produces ([`results`]).
//!
//! **May import** [`crate::step`], [`crate::model`], [`crate::linalg`] and the crate's top
//! ([`crate::error`], [`crate::params`]). Nothing below imports it.

pub mod batch;
pub mod envelope;
pub mod observe;
pub(crate) mod peak;
pub mod results;
pub mod simulate;
pub mod view;
pub mod zone_envelope;
