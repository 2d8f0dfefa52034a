//! Newmark-β and HHT-α time integration: the constants ([`Integrator`]) and the state of one
//! set of DOFs with its history terms ([`Motion`]), which together form the inertia and
//! damping part of each step's right-hand side and advance u, u̇, ü after the solve.
//!
//! **Newmark-β** with average acceleration (β = 1/4, γ = 1/2): unconditionally stable, no
//! numerical damping, second order. With the history terms h_v = a₁x + a₄ẋ + a₅ẍ and
//! h_a = a₀x + a₂ẋ + a₃ẍ of the last step, the new step's velocity and acceleration are affine
//! in its displacement: ẋ = a₁x′ − h_v, ẍ = a₀x′ − h_a.
//!
//! **HHT-α** (`solver.spectral_radius` ρ∞ < 1; Hilber, Hughes & Taylor 1977): every equation
//! of the coupled system (track, wheels, bodies) is balanced as
//! M·ẍₙ₊₁ + (1 − α)·gₙ₊₁ + α·gₙ = 0, with g the stiffness, damping, contact and external forces,
//! α = (1 − ρ∞)/(1 + ρ∞), and Newmark's relations with γ = 1/2 + α, β = (1 + α)²/4; the wheel
//! constraint w = N·u holds at tₙ₊₁. Divided by (1 − α) it is the average-acceleration step with
//! the inertia scaled by s = 1/(1 − α) (so Â = K + a₁C + s·a₀M, still constant) and a known
//! history force −α·s·gₙ. The balance at tₙ gives gₙ = −s·(M·ẍₙ + α·gₙ₋₁), so gₙ = M·Eₙ
//! with Eₙ = −s·(ẍₙ + α·Eₙ₋₁) and E₀ = 0 (static start: g₀ = 0), carried per DOF: no product
//! with K or with the contact forces is needed, only vector updates
//! (docs/architecture.md, "Time integration").

use crate::linalg::banded::SymBanded;

/// Newmark-β constants (β = 1/4, γ = 1/2: average acceleration, unconditionally stable,
/// no numerical damping, second order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newmark {
    /// 1/(β dt²) [1/s²].
    pub a0: f64,
    /// γ/(β dt) [1/s].
    pub a1: f64,
    /// 1/(β dt) [1/s].
    pub a2: f64,
    /// 1/(2β) − 1 [-].
    pub a3: f64,
    /// γ/β − 1 [-].
    pub a4: f64,
    /// dt (γ/(2β) − 1) \[s\].
    pub a5: f64,
}

impl Newmark {
    /// Average-acceleration constants for step `dt` \[s\].
    pub fn average_acceleration(dt: f64) -> Self {
        Self::hht(dt, 0.0)
    }

    /// HHT-α constants for step `dt` \[s\] and α in [0, 1/3]: γ = 1/2 + α, β = (1 + α)²/4
    /// (α = 0: average acceleration).
    pub fn hht(dt: f64, alpha: f64) -> Self {
        let (beta, gamma) = (0.25 * (1.0 + alpha) * (1.0 + alpha), 0.5 + alpha);
        Newmark {
            a0: 1.0 / (beta * dt * dt),
            a1: gamma / (beta * dt),
            a2: 1.0 / (beta * dt),
            a3: 0.5 / beta - 1.0,
            a4: gamma / beta - 1.0,
            a5: dt * (0.5 * gamma / beta - 1.0),
        }
    }

    /// History terms h_v = a₁x + a₄ẋ + a₅ẍ and h_a = a₀x + a₂ẋ + a₃ẍ, so that at the next
    /// step ẋ = a₁x′ − h_v and ẍ = a₀x′ − h_a.
    pub fn history(&self, x: &[f64], xd: &[f64], xdd: &[f64], hv: &mut [f64], ha: &mut [f64]) {
        for i in 0..x.len() {
            hv[i] = self.a1 * x[i] + self.a4 * xd[i] + self.a5 * xdd[i];
            ha[i] = self.a0 * x[i] + self.a2 * xd[i] + self.a3 * xdd[i];
        }
    }

    /// Velocity and acceleration at the new step from its displacement `x` and the history
    /// terms of the last step (ẋ = a₁x − h_v, ẍ = a₀x − h_a); the velocity is stored in `xd`,
    /// and `hv`, `ha` are overwritten with the history terms of the new step, in one pass (the
    /// acceleration of every DOF is needed only there). `each(i, ẍᵢ, h_a,ᵢ)` sees each DOF's
    /// acceleration and new h_a.
    #[inline(always)]
    pub fn advance(
        &self,
        x: &[f64],
        xd: &mut [f64],
        hv: &mut [f64],
        ha: &mut [f64],
        mut each: impl FnMut(usize, f64, f64),
    ) {
        let n = x.len();
        let (xd, hv, ha) = (&mut xd[..n], &mut hv[..n], &mut ha[..n]);
        for i in 0..n {
            let v = self.a1 * x[i] - hv[i];
            let a = self.a0 * x[i] - ha[i];
            xd[i] = v;
            hv[i] = self.a1 * x[i] + self.a4 * v + self.a5 * a;
            ha[i] = self.a0 * x[i] + self.a2 * v + self.a3 * a;
            each(i, a, ha[i]);
        }
    }
}

/// Newmark-discretisation constants of one solve: ẋ = a₁x − h_v, ẍ = a₀x − h_a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretisation {
    /// a₀ = 1/(β dt²) [1/s²]; 0 for a static solve.
    pub a0: f64,
    /// a₁ = γ/(β dt) [1/s]; 0 for a static solve.
    pub a1: f64,
    /// Speed entering the convective terms [m/s]: V, or 0 to drop them.
    pub v_conv: f64,
    /// Factor on the vehicle's inertia forces [-]: 1/(1 − α) for HHT-α, 1 for Newmark's average
    /// acceleration and for a static solve. (The track's is already in Â.)
    pub inertia: f64,
}

impl Discretisation {
    /// The static solve: no inertia, no damping, no convective terms.
    pub const STATIC: Discretisation = Discretisation { a0: 0.0, a1: 0.0, v_conv: 0.0, inertia: 1.0 };
}

/// The time integrator of a run: Newmark's constants for its step, and HHT-α's α and inertia
/// factor s = 1/(1 − α) (α = 0, s = 1: average acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrator {
    /// Newmark constants of the step.
    pub newmark: Newmark,
    /// HHT-α parameter α [-], in [0, 1/3].
    pub alpha: f64,
    /// Inertia factor s = 1/(1 − α) [-].
    pub inertia: f64,
}

impl Integrator {
    /// The integrator for time step `dt` \[s\] and HHT-α parameter `alpha` [-].
    pub fn new(dt: f64, alpha: f64) -> Self {
        Integrator { newmark: Newmark::hht(dt, alpha), alpha, inertia: 1.0 / (1.0 - alpha) }
    }

    /// True for HHT-α (α > 0), which carries the history Eₙ of every equation.
    pub fn is_hht(&self) -> bool {
        self.alpha > 0.0
    }

    /// The effective matrix Â = K + s·a₀M + a₁C of the track's step equation.
    pub fn effective_matrix(&self, k: &SymBanded, m: &SymBanded, c: &SymBanded) -> SymBanded {
        k.combine(1.0, m, self.newmark.a0 * self.inertia).combine(1.0, c, self.newmark.a1)
    }

    /// The constants a step solve needs, with `v_conv` [m/s] the speed of the convective
    /// terms (0 to drop them).
    pub fn discretisation(&self, v_conv: f64) -> Discretisation {
        Discretisation { a0: self.newmark.a0, a1: self.newmark.a1, v_conv, inertia: self.inertia }
    }

    /// Advance an HHT-α history E ← −s·(ẍ + α·E) for the new acceleration `acc`.
    #[inline(always)]
    pub fn next_history(&self, acc: f64, e: f64) -> f64 {
        -self.inertia * (acc + self.alpha * e)
    }
}

/// Displacements, velocities and Newmark/HHT-α history of one set of DOFs (the track's, or the
/// vehicles' bodies').
#[derive(Debug, Clone)]
pub struct Motion {
    x: Vec<f64>,
    xd: Vec<f64>,
    /// Accelerations, kept only when asked for (empty otherwise).
    xdd: Vec<f64>,
    hv: Vec<f64>,
    ha: Vec<f64>,
    /// HHT-α history E (empty for average acceleration).
    e: Vec<f64>,
    /// s·(h_a − α·E), what the mass matrix multiplies in the right-hand side with HHT-α
    /// (empty for average acceleration, where it is h_a).
    xa: Vec<f64>,
}

impl Motion {
    /// At rest at `x` (ẋ = ẍ = 0, E₀ = 0); `keep_acceleration` keeps ẍ for [`Motion::xdd`].
    pub fn at_rest(int: &Integrator, x: Vec<f64>, keep_acceleration: bool) -> Self {
        let n = x.len();
        let zeros = vec![0.0; n];
        let (mut hv, mut ha) = (vec![0.0; n], vec![0.0; n]);
        int.newmark.history(&x, &zeros, &zeros, &mut hv, &mut ha);
        let hht = int.is_hht();
        let xa = if hht { ha.iter().map(|&h| int.inertia * h).collect() } else { vec![] };
        Motion {
            x,
            xd: zeros,
            xdd: if keep_acceleration { vec![0.0; n] } else { vec![] },
            hv,
            ha,
            e: if hht { vec![0.0; n] } else { vec![] },
            xa,
        }
    }

    /// Displacements.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Velocities.
    pub fn xd(&self) -> &[f64] {
        &self.xd
    }

    /// Accelerations (empty unless kept).
    pub fn xdd(&self) -> &[f64] {
        &self.xdd
    }

    /// History term h_v of the last step (ẋ = a₁x′ − h_v at the next).
    pub fn hv(&self) -> &[f64] {
        &self.hv
    }

    /// History term h_a of the last step (ẍ = a₀x′ − h_a at the next).
    pub fn ha(&self) -> &[f64] {
        &self.ha
    }

    /// The vector the mass matrix multiplies in the next step's right-hand side: h_a, or with
    /// HHT-α s·(h_a − α·E).
    pub fn inertia_history(&self) -> &[f64] {
        if self.xa.is_empty() { &self.ha } else { &self.xa }
    }

    /// Put the new step's displacements in place (the old ones are left in `x`). Call
    /// [`Motion::advance`] next.
    pub fn swap_x(&mut self, x: &mut Vec<f64>) {
        std::mem::swap(&mut self.x, x);
    }

    /// Copy the new step's displacements in place. Call [`Motion::advance`] next.
    pub fn set_x(&mut self, x: &[f64]) {
        self.x.copy_from_slice(x);
    }

    /// Velocities, accelerations and history terms of the step whose displacements were just
    /// put in place, in one pass over the DOFs.
    pub fn advance(&mut self, int: &Integrator) {
        crate::linalg::lanes::widest(Advance { motion: self, int });
    }

    /// [`Motion::advance`]'s loop, inlined into the code compiled for the CPU's widest vectors.
    #[inline(always)]
    fn advance_here(&mut self, int: &Integrator) {
        let (nm, s, alpha) = (&int.newmark, int.inertia, int.alpha);
        let (hht, keep) = (!self.e.is_empty(), !self.xdd.is_empty());
        let (e, xa, xdd) = (&mut self.e, &mut self.xa, &mut self.xdd);
        match (hht, keep) {
            (false, false) => nm.advance(&self.x, &mut self.xd, &mut self.hv, &mut self.ha, |_, _, _| {}),
            (false, true) => nm.advance(&self.x, &mut self.xd, &mut self.hv, &mut self.ha, |i, a, _| xdd[i] = a),
            (true, keep) => nm.advance(&self.x, &mut self.xd, &mut self.hv, &mut self.ha, |i, a, ha| {
                if keep {
                    xdd[i] = a;
                }
                e[i] = -s * (a + alpha * e[i]);
                xa[i] = s * (ha - alpha * e[i]);
            }),
        }
    }
}

/// [`Motion::advance`] as an operation compiled per SIMD level (the elementwise loop is the
/// same code at every level and gives the same bits; wider registers only take fewer
/// instructions).
struct Advance<'a> {
    motion: &'a mut Motion,
    int: &'a Integrator,
}

impl pulp::WithSimd for Advance<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        self.motion.advance_here(self.int);
    }
}
