//! Element matrices. Elements own space: each returns its local matrices in the DOF order
//! (w₁, θ₁, w₂, θ₂) [m, rad]; the integrator owns time and never looks inside.

pub mod beam;
pub mod semi_infinite;
pub mod shape;
