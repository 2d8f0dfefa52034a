//! Vertical rail irregularity r(x): what the wheels see on top of the rail's deflection.
//!
//! Sign: r > 0 is a **dip**, the rail surface below its nominal level (the model's downward
//! positive deflection), so a wheel that follows the rail sits at w(x) + r(x). Three kinds
//! (see docs/irregularity.md for the formulas and the sources):
//! - a cosine dip, evaluated from its closed form;
//! - a profile file (CSV `x_m,z_m`), linearly interpolated: r″ is a train of impulses there,
//!   so [`Irregularity::has_curvature`] is false;
//! - a random profile drawn from a one-sided PSD by harmonic superposition, evaluated once on
//!   a uniform grid finer than λ_min/16 (r, r′, r″ exact at the nodes) and interpolated by
//!   quintic Hermite polynomials: C², and O(1) per evaluation.
//!
//! The random generator is [`crate::rng::SplitMix64`], so a seed gives the same phases on
//! every machine; the profile then needs only IEEE basic operations and `f64::cos`/`sin`
//! (whose last bit may differ between platforms' math libraries: the values agree to about
//! 1e-15 relative, not bit for bit).

use crate::rng::SplitMix64;
use std::f64::consts::PI;

use crate::error::SolverError;
use crate::error::{Checker, compact};
use crate::params::{IrregularityParams, Spectrum};

/// Default number of harmonics of a random profile.
pub const DEFAULT_COMPONENTS: u32 = 1000;
/// Grid cells per shortest wavelength of a random profile (the grid is finer than λ_min/16).
pub const CELLS_PER_WAVELENGTH: f64 = 16.0;
/// Most grid nodes a random profile may need (track.length·16/λ_min).
pub const MAX_GRID_NODES: f64 = 4.0e6;
/// Most harmonics of a random profile (24 bytes each): far more than a PSD needs to be
/// reproduced (the default 1000 matches the shipped spectra's variance to a few per cent).
pub const MAX_COMPONENTS: u32 = 100_000;
/// Most harmonic evaluations (components × grid nodes) drawing a random profile may take:
/// some seconds of one core.
pub const MAX_HARMONIC_WORK: f64 = 2.0e9;
/// Largest irregularity accepted \[m\], |r| of a dip, of a profile file's points and of a
/// random profile: 5 cm, beyond the deviations from the nominal level that track geometry
/// standards tolerate on a line in service (tens of millimetres at the lowest speeds), and
/// a hundred times the rail deflections the linear model is made for. A dip of 1e300 m or
/// 1 km is not a rail.
pub const MAX_IRREGULARITY: f64 = 0.05;
/// Most points a profile file may hold.
pub const MAX_PROFILE_POINTS: usize = 1_000_000;

/// r \[m\], dr/dx [-] and d²r/dx² [1/m] at one position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Irregularity r \[m\], positive = a dip.
    pub r: f64,
    /// Slope dr/dx [-].
    pub r1: f64,
    /// Curvature d²r/dx² [1/m].
    pub r2: f64,
}

/// A validated rail irregularity, ready to evaluate. Built by [`Irregularity::new`] (and by
/// the track's validation).
#[derive(Debug, Clone, PartialEq)]
pub struct Irregularity {
    kind: Kind,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    CosineDip { depth: f64, length: f64, centre: f64 },
    Profile { x: Vec<f64>, z: Vec<f64> },
    Random(Box<RandomProfile>),
}

/// The harmonics of a random profile and its interpolation grid on [0, L].
#[derive(Debug, Clone, PartialEq)]
struct RandomProfile {
    lambda_min: f64,
    /// Wavenumbers Ω_k [rad/m], amplitudes [m] and phases [rad] of the harmonics.
    omega: Vec<f64>,
    amp: Vec<f64>,
    phase: Vec<f64>,
    /// The ramps at both ends [m] and the track length [m].
    ramp: f64,
    length: f64,
    /// Grid step [m] and the samples at the nodes x_i = i·h.
    h: f64,
    nodes: Vec<Sample>,
}

/// The PSD of `spectrum` at wavenumber `omega` [rad/m]: one-sided, S(Ω) in m²/(rad/m), so
/// that the variance is ∫₀^∞ S dΩ.
///
/// - German high-speed spectra: S = A_v·Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)), Ω_c = 0.8246 rad/m,
///   Ω_r = 0.0206 rad/m, A_v = 4.032e-7 m·rad (low disturbance) or 1.080e-6 m·rad (high);
///   as tabulated by W. Zhai, *Vehicle–Track Coupled Dynamics: Theory and Applications*,
///   Springer 2020, §2 (track irregularity spectra), and X. Lei, *High Speed Railway Track
///   Dynamics*, Springer 2017, ch. 5.
/// - FRA (US Federal Railroad Administration) vertical profile spectrum of track classes 1–6:
///   S = k·A_v·Ω_c² / (Ω²(Ω² + Ω_c²)) in cm²/(rad/m), k = 0.25, Ω_c = 0.8245 rad/m, A_v =
///   1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm²·rad/m for classes 1…6; from the FRA
///   final report of A. Hamid, K. Rasmussen, M. Baluja and T.-L. Yang, *Analytical
///   Descriptions of Track Geometry Variations* (work of 1976–1981;
///   <https://www.fra.dot.gov/eLib/details/L16793>), in the form of the two books above.
pub fn psd(spectrum: Spectrum, omega: f64) -> f64 {
    let w2 = omega * omega;
    let german = |a_v: f64| {
        let (oc, or) = (0.8246_f64, 0.0206_f64);
        a_v * oc * oc / ((w2 + or * or) * (w2 + oc * oc))
    };
    let fra = |a_v_cm2: f64| {
        let (k, oc) = (0.25, 0.8245_f64);
        // cm² → m².
        1e-4 * k * a_v_cm2 * oc * oc / (w2 * (w2 + oc * oc))
    };
    match spectrum {
        Spectrum::GermanLow => german(4.032e-7),
        Spectrum::GermanHigh => german(1.080e-6),
        Spectrum::FraClass1 => fra(1.2107),
        Spectrum::FraClass2 => fra(1.0181),
        Spectrum::FraClass3 => fra(0.6816),
        Spectrum::FraClass4 => fra(0.5376),
        Spectrum::FraClass5 => fra(0.2095),
        Spectrum::FraClass6 => fra(0.0339),
    }
}

/// The quintic smoothstep w(s) = 10s³ − 15s⁴ + 6s⁵ and its first two derivatives in s:
/// 0 → 1 on [0, 1] with w′ = w″ = 0 at both ends.
fn smoothstep(s: f64) -> (f64, f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let s2 = s * s;
    (s2 * s * (10.0 - 15.0 * s + 6.0 * s2), 30.0 * s2 * (1.0 - s) * (1.0 - s), 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s))
}

impl RandomProfile {
    /// Draw the harmonics: N equal bins over [2π/λ_max, 2π/λ_min], one wavenumber uniformly
    /// at random inside each bin (so the profile never repeats) with amplitude
    /// √(2·S(Ω_k)·ΔΩ) and a uniform random phase. The expected variance is ∫ S dΩ over the
    /// band exactly.
    fn draw(spectrum: Spectrum, lambda: (f64, f64), seed: u64, n: u32, ramp: f64, length: f64) -> Self {
        let (w1, w2) = (2.0 * PI / lambda.1, 2.0 * PI / lambda.0);
        let dw = (w2 - w1) / f64::from(n);
        let mut rng = SplitMix64::new(seed);
        let (mut omega, mut amp, mut phase) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            let w = w1 + (f64::from(k) + rng.next_f64()) * dw;
            omega.push(w);
            amp.push((2.0 * psd(spectrum, w) * dw).sqrt());
            phase.push(2.0 * PI * rng.next_f64());
        }
        let cells = (CELLS_PER_WAVELENGTH * length / lambda.0).floor() + 1.0;
        let h = length / cells;
        let mut p = RandomProfile { lambda_min: lambda.0, omega, amp, phase, ramp, length, h, nodes: Vec::new() };
        p.nodes = p.grid(cells as usize);
        p
    }

    /// r, r′, r″ at the nodes x_i = i·h, i = 0..=cells: each harmonic's cos and sin advanced
    /// node to node by a rotation (basic operations), restarted from `sin_cos` every
    /// [`RESTART`] nodes so that the round-off stays near 1e-15 of the amplitude.
    fn grid(&self, cells: usize) -> Vec<Sample> {
        const RESTART: usize = 64;
        let n = cells + 1;
        let (mut g, mut g1, mut g2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for k in 0..self.omega.len() {
            let (a, w, ph) = (self.amp[k], self.omega[k], self.phase[k]);
            let (rs, rc) = (w * self.h).sin_cos();
            let (mut s, mut c) = (0.0, 0.0);
            for i in 0..n {
                if i % RESTART == 0 {
                    (s, c) = (w * (i as f64 * self.h) + ph).sin_cos();
                } else {
                    (s, c) = (s * rc + c * rs, c * rc - s * rs);
                }
                g[i] += a * c;
                g1[i] -= a * w * s;
                g2[i] -= a * w * w * c;
            }
        }
        (0..n).map(|i| self.windowed(i as f64 * self.h, g[i], g1[i], g2[i])).collect()
    }

    /// The harmonic sum (g, g′, g″ at x) times the end ramps.
    fn windowed(&self, x: f64, g: f64, g1: f64, g2: f64) -> Sample {
        let (u, u1, u2) = smoothstep(x / self.ramp);
        let (v, v1, v2) = smoothstep((self.length - x) / self.ramp);
        // Window W = u(x/R)·v((L − x)/R) and its derivatives in x.
        let r = self.ramp;
        let (w, w1, w2) = (u * v, (u1 * v - u * v1) / r, (u2 * v - 2.0 * u1 * v1 + u * v2) / (r * r));
        Sample { r: w * g, r1: w1 * g + w * g1, r2: w2 * g + 2.0 * w1 * g1 + w * g2 }
    }

    /// The harmonic sum times the end ramps, evaluated directly (N terms).
    fn exact(&self, x: f64) -> Sample {
        if !(0.0..=self.length).contains(&x) {
            return Sample::default();
        }
        let (mut g, mut g1, mut g2) = (0.0, 0.0, 0.0);
        for k in 0..self.omega.len() {
            let (s, c) = (self.omega[k] * x + self.phase[k]).sin_cos();
            let (a, w) = (self.amp[k], self.omega[k]);
            g += a * c;
            g1 -= a * w * s;
            g2 -= a * w * w * c;
        }
        self.windowed(x, g, g1, g2)
    }

    /// Quintic Hermite interpolation between the two nodes around x: matches r, r′, r″ at
    /// both, so the interpolant is C² across nodes.
    fn interpolate(&self, x: f64) -> Sample {
        if !(0.0..=self.length).contains(&x) {
            return Sample::default();
        }
        let last = self.nodes.len() - 2;
        let i = ((x / self.h) as usize).min(last);
        let (a, b, h) = (self.nodes[i], self.nodes[i + 1], self.h);
        let t = x / h - i as f64;
        let dy = b.r - a.r;
        let (d0, d1, s0, s1) = (h * a.r1, h * b.r1, h * h * a.r2, h * h * b.r2);
        let c = [
            a.r,
            d0,
            0.5 * s0,
            10.0 * dy - 6.0 * d0 - 4.0 * d1 - 1.5 * s0 + 0.5 * s1,
            -15.0 * dy + 8.0 * d0 + 7.0 * d1 + 1.5 * s0 - s1,
            6.0 * dy - 3.0 * d0 - 3.0 * d1 - 0.5 * s0 + 0.5 * s1,
        ];
        let r = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
        let r1 = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
        let r2 = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
        Sample { r, r1: r1 / h, r2: r2 / (h * h) }
    }
}

/// Six-point Gauss–Legendre abscissae on [-1, 1] and weights (exact for polynomials of
/// degree 11: r² of a quintic or of a linear piece).
const GAUSS6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170),
    (-0.661_209_386_466_265, 0.360_761_573_048_139),
    (-0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.661_209_386_466_265, 0.360_761_573_048_139),
    (0.932_469_514_203_152, 0.171_324_492_379_170),
];

impl Irregularity {
    /// Validate `p` for a track of length `track_length` \[m\] (a profile file's points loaded
    /// into it) with the field paths under `track.irregularity`.
    pub fn new(p: &IrregularityParams, track_length: f64) -> Result<Irregularity, SolverError> {
        let mut ck = Checker::default();
        ck.positive("track.length", track_length);
        let irr = Irregularity::validate(p, track_length, "track.irregularity", &mut ck);
        ck.finish()?;
        irr.ok_or_else(|| SolverError::invalid("track.irregularity", "could not be built", "an invalid value"))
    }

    /// Check every field into `ck` and build the irregularity when they are valid.
    pub(crate) fn validate(
        p: &IrregularityParams,
        track_length: f64,
        path: &str,
        ck: &mut Checker,
    ) -> Option<Irregularity> {
        let at = |f: &str| format!("{path}.{f}");
        let before = ck.count();
        let kind = match p {
            IrregularityParams::CosineDip { depth, length, centre } => {
                ck.positive(&at("depth"), *depth);
                if *depth > MAX_IRREGULARITY {
                    ck.push(
                        &at("depth"),
                        &format!("must be at most {MAX_IRREGULARITY} m (docs/irregularity.md)"),
                        compact(*depth),
                    );
                }
                ck.positive(&at("length"), *length);
                ck.finite(&at("centre"), *centre);
                Kind::CosineDip { depth: *depth, length: *length, centre: *centre }
            }
            IrregularityParams::Profile { file, points } => profile_kind(file, points.as_ref(), &at("file"), ck)?,
            IrregularityParams::Random { spectrum, wavelength_min, wavelength_max, seed, components, ramp_length } => {
                let (l1, l2) = (*wavelength_min, *wavelength_max);
                ck.positive(&at("wavelength_min"), l1);
                ck.positive(&at("wavelength_max"), l2);
                if l1.is_finite() && l2.is_finite() && l1 > 0.0 && !(l2 > l1) {
                    ck.push(
                        &at("wavelength_max"),
                        &format!("must be > wavelength_min ({} m)", compact(l1)),
                        compact(l2),
                    );
                }
                let n = components.unwrap_or(DEFAULT_COMPONENTS);
                if !(1..=MAX_COMPONENTS).contains(&n) {
                    ck.push(&at("components"), &format!("must be an integer in [1, {MAX_COMPONENTS}]"), n);
                }
                let ramp = ramp_length.unwrap_or((0.25 * track_length).min(l2));
                if !(ramp.is_finite() && ramp > 0.0 && ramp <= 0.5 * track_length) {
                    let c = format!("must be > 0 and at most track.length/2 ({} m)", compact(0.5 * track_length));
                    ck.push(&at("ramp_length"), &c, compact(ramp));
                }
                let nodes = CELLS_PER_WAVELENGTH * track_length / l1;
                if l1 > 0.0 && nodes > MAX_GRID_NODES {
                    let c = format!(
                        "is too short for track.length ({} m): the grid would need {} nodes (at most {})",
                        compact(track_length),
                        compact(nodes.ceil()),
                        compact(MAX_GRID_NODES)
                    );
                    ck.push(&at("wavelength_min"), &c, compact(l1));
                }
                if ck.count() == before && beyond_work_bound(n, nodes) {
                    let work = f64::from(n) * nodes;
                    let c = format!(
                        "times the {} grid nodes of track.length/wavelength_min gives {} harmonic evaluations (at most {})",
                        compact(nodes.ceil()),
                        compact(work.ceil()),
                        compact(MAX_HARMONIC_WORK)
                    );
                    ck.push(&at("components"), &c, n);
                }
                if ck.count() > before || !(track_length.is_finite() && track_length > 0.0) {
                    return None;
                }
                let p = RandomProfile::draw(*spectrum, (l1, l2), *seed, n, ramp, track_length);
                let peak = p.nodes.iter().map(|s| s.r.abs()).fold(0.0, f64::max);
                if !(peak <= MAX_IRREGULARITY) {
                    let c = format!(
                        "gives a profile reaching {} m, beyond {MAX_IRREGULARITY} m (docs/irregularity.md): shorten the band",
                        compact(peak)
                    );
                    ck.push(&at("wavelength_max"), &c, compact(l2));
                    return None;
                }
                Kind::Random(Box::new(p))
            }
        };
        (ck.count() == before).then_some(Irregularity { kind })
    }

    /// r, r′, r″ at track position x \[m\]; 0 outside where the irregularity is defined.
    pub fn at(&self, x: f64) -> Sample {
        match &self.kind {
            Kind::CosineDip { depth, length, centre } => {
                if !((x - centre).abs() < 0.5 * length) {
                    return Sample::default();
                }
                let k = 2.0 * PI / length;
                let (s, c) = (k * (x - centre + 0.5 * length)).sin_cos();
                Sample { r: 0.5 * depth * (1.0 - c), r1: 0.5 * depth * k * s, r2: 0.5 * depth * k * k * c }
            }
            Kind::Profile { x: xs, z } => {
                if !(x >= xs[0] && x <= xs[xs.len() - 1]) {
                    return Sample::default();
                }
                let i = xs.partition_point(|&xi| xi <= x).clamp(1, xs.len() - 1) - 1;
                let slope = (z[i + 1] - z[i]) / (xs[i + 1] - xs[i]);
                Sample { r: z[i] + slope * (x - xs[i]), r1: slope, r2: 0.0 }
            }
            Kind::Random(p) => p.interpolate(x),
        }
    }

    /// r, r′, r″ at x \[m\] from the definition: for a random profile the harmonic sum itself
    /// (N terms, slow; the reference the grid interpolation is checked against), otherwise
    /// [`Irregularity::at`].
    pub fn at_exact(&self, x: f64) -> Sample {
        match &self.kind {
            Kind::Random(p) => p.exact(x),
            _ => self.at(x),
        }
    }

    /// The shortest wavelength \[m\] the time step must resolve: the dip's length, λ_min of a
    /// random profile, twice the smallest point spacing of a profile file (its Nyquist
    /// wavelength).
    pub fn shortest_wavelength(&self) -> Option<f64> {
        match &self.kind {
            Kind::CosineDip { length, .. } => Some(*length),
            Kind::Profile { x, .. } => Some(2.0 * x.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min)),
            Kind::Random(p) => Some(p.lambda_min),
        }
    }

    /// The largest jump of the curvature r″ along the rail \[1/m\]: 2π²·depth/length² at a
    /// cosine dip's two ends, where r″ steps between 0 and its extreme. A wheel held on the rail
    /// (the rigid law) is given the acceleration V²·r″, so the jump is one of its imposed
    /// acceleration, which a step places only to within its length. 0 for a random profile
    /// (a sum of smooth harmonics) and for a profile file (linear between its points, r″ = 0).
    pub fn curvature_jump(&self) -> f64 {
        match &self.kind {
            Kind::CosineDip { depth, length, .. } => 2.0 * PI * PI * depth / (length * length),
            Kind::Profile { .. } | Kind::Random(_) => 0.0,
        }
    }

    /// The field under `track.irregularity` that sets [`Irregularity::shortest_wavelength`]:
    /// the dip's `length`, the profile's `file` (its point spacing), the random profile's
    /// `wavelength_min`.
    pub fn wavelength_field(&self) -> &'static str {
        match &self.kind {
            Kind::CosineDip { .. } => "length",
            Kind::Profile { .. } => "file",
            Kind::Random(_) => "wavelength_min",
        }
    }

    /// Whether r″ is a function (bounded): false for a linearly interpolated profile file,
    /// whose r″ is a train of impulses at its points. The cosine dip's r″ is bounded but
    /// jumps at the dip's ends.
    pub fn has_curvature(&self) -> bool {
        !matches!(self.kind, Kind::Profile { .. })
    }

    /// Spacing of the random profile's interpolation grid \[m\]; `None` for the other kinds.
    pub fn grid_step(&self) -> Option<f64> {
        match &self.kind {
            Kind::Random(p) => Some(p.h),
            _ => None,
        }
    }

    /// RMS of r over [x0, x1] \[m\] (|r(x0)| when x1 <= x0), integrated piecewise between
    /// the points where r is not smooth (Gauss–Legendre: exact on the profile's linear
    /// pieces and the random profile's quintic cells).
    pub fn rms(&self, x0: f64, x1: f64) -> f64 {
        if !(x1 > x0) {
            return self.at(x0).r.abs();
        }
        let mut cuts = vec![x0, x1];
        match &self.kind {
            Kind::CosineDip { length, centre, .. } => {
                let a = centre - 0.5 * length;
                cuts.extend((0..=64).map(|k| a + length * f64::from(k) / 64.0));
            }
            Kind::Profile { x, .. } => cuts.extend_from_slice(x),
            Kind::Random(p) => cuts.extend((0..p.nodes.len()).map(|i| i as f64 * p.h)),
        }
        cuts.retain(|&c| c >= x0 && c <= x1);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut sum = 0.0;
        for w in cuts.windows(2) {
            let (m, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            sum += GAUSS6.iter().map(|&(t, wt)| wt * half * self.at(m + half * t).r.powi(2)).sum::<f64>();
        }
        (sum / (x1 - x0)).sqrt()
    }
}

/// Whether `n` harmonics evaluated at `nodes` grid nodes exceed the work bound
/// [`MAX_HARMONIC_WORK`] (the draw evaluates every harmonic at every node).
fn beyond_work_bound(n: u32, nodes: f64) -> bool {
    f64::from(n) * nodes > MAX_HARMONIC_WORK
}

/// The profile of a file whose points the model's reader loaded (or the error it met),
/// checked against the amplitude bound; problems go into `ck` under `path`.
fn profile_kind(
    file: &str,
    points: Option<&Result<std::sync::Arc<crate::params::ProfilePoints>, (String, String)>>,
    path: &str,
    ck: &mut Checker,
) -> Option<Kind> {
    let quoted = format!("\"{file}\"");
    let p = match points {
        Some(Ok(p)) => p,
        Some(Err((c, v))) => {
            ck.push(path, c, v);
            return None;
        }
        None => {
            ck.push(path, "was not loaded: the solver reads no files, the model's reader loads them", quoted);
            return None;
        }
    };
    if let Some(z) = p.z.iter().find(|z| z.abs() > MAX_IRREGULARITY) {
        let c = format!("{quoted}: z_m must be at most {MAX_IRREGULARITY} m in magnitude (docs/irregularity.md)");
        ck.push(path, &c, compact(*z));
        return None;
    }
    Some(Kind::Profile { x: p.x.clone(), z: p.z.clone() })
}

/// Parse the text of a profile CSV: header `x_m,z_m`, then one `x,z` pair per line (blank
/// lines and lines starting with `#` skipped), x strictly increasing, at least two and at most
/// [`MAX_PROFILE_POINTS`] points, z = 0 at both ends. On error (constraint with its line
/// number, value), for the message under `track.irregularity.file`.
pub fn parse_profile(text: &str) -> Result<(Vec<f64>, Vec<f64>), (String, String)> {
    let mut lines =
        text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let header_ok = |l: &str| {
        let cols: Vec<&str> = l.trim_start_matches('\u{feff}').split(',').map(str::trim).collect();
        cols == ["x_m", "z_m"]
    };
    match lines.next() {
        Some((_, l)) if header_ok(l) => {}
        Some((n, l)) => return Err((format!("line {n}: the header must be `x_m,z_m`"), format!("`{l}`"))),
        None => return Err(("must hold the header `x_m,z_m` and at least two points".into(), "an empty file".into())),
    }
    let (mut x, mut z) = (Vec::new(), Vec::new());
    for (n, l) in lines {
        let cols: Vec<&str> = l.split(',').map(str::trim).collect();
        let [xs, zs] = cols[..] else {
            return Err((format!("line {n}: expected two numbers `x_m,z_m`"), format!("`{l}`")));
        };
        let num = |s: &str, name: &str| match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err((format!("line {n}: {name} must be a finite number"), format!("`{s}`"))),
        };
        let (xv, zv) = (num(xs, "x_m")?, num(zs, "z_m")?);
        if let Some(&prev) = x.last()
            && !(xv > prev)
        {
            return Err((format!("line {n}: x_m must be strictly increasing (previous {prev})"), xs.to_string()));
        }
        if x.len() == MAX_PROFILE_POINTS {
            return Err((format!("line {n}: must hold at most {MAX_PROFILE_POINTS} points"), "more".into()));
        }
        x.push(xv);
        z.push(zv);
    }
    if x.len() < 2 {
        return Err(("must hold at least two points".into(), format!("{} point(s)", x.len())));
    }
    for (end, zv) in [("first", z[0]), ("last", z[z.len() - 1])] {
        if zv != 0.0 {
            let c = format!(
                "z_m must be 0 at the {end} point (the rail is nominal outside the file's range; a step there would be an impact)"
            );
            return Err((c, zv.to_string()));
        }
    }
    Ok((x, z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::SPECTRUM_NAMES;

    /// A zero wavelength_min is refused once, as not > 0, and not also as "too short for the
    /// track" (its grid of infinitely many nodes is not a second fault of the user's).
    #[test]
    fn a_zero_shortest_wavelength_is_refused_once() {
        let p = IrregularityParams::Random {
            spectrum: Spectrum::GermanLow,
            wavelength_min: 0.0,
            wavelength_max: 30.0,
            seed: 1,
            components: None,
            ramp_length: None,
        };
        let e = refused(&p, 80.0);
        assert!(e.contains("track.irregularity.wavelength_min: must be a finite number > 0"), "{e}");
        assert_eq!(e.matches("wavelength_min").count(), 1, "{e}");
    }

    /// The bounds of `validate` at their edges: a dip of exactly the largest depth is taken and
    /// one just deeper is refused; a random profile's band must be wider than nothing
    /// (wavelength_max = wavelength_min is refused) and its ramp longer than nothing; two zero
    /// wavelengths are refused once each, on their own fields.
    #[test]
    fn the_bounds_hold_at_their_edges() {
        let check = |p: &IrregularityParams, length: f64| {
            let mut ck = Checker::default();
            let irr = Irregularity::validate(p, length, "track.irregularity", &mut ck);
            ck.finish().map(|()| irr.is_some()).map_err(|e| e.to_string())
        };
        let dip = |depth: f64| IrregularityParams::CosineDip { depth, length: 2.0, centre: 10.0 };
        assert_eq!(check(&dip(MAX_IRREGULARITY), 20.0), Ok(true));
        let e = check(&dip(MAX_IRREGULARITY * (1.0 + 1e-12)), 20.0).unwrap_err();
        assert!(e.contains("track.irregularity.depth: must be at most 0.05 m"), "{e}");
        let band = |l1: f64, l2: f64, ramp: Option<f64>| match random(l1, 50) {
            IrregularityParams::Random { spectrum, seed, components, .. } => IrregularityParams::Random {
                spectrum,
                wavelength_min: l1,
                wavelength_max: l2,
                seed,
                components,
                ramp_length: ramp,
            },
            _ => unreachable!(),
        };
        let e = check(&band(2.0, 2.0, None), 20.0).unwrap_err();
        assert!(e.contains("track.irregularity.wavelength_max: must be > wavelength_min (2 m), got 2"), "{e}");
        let e = check(&band(1.0, 5.0, Some(0.0)), 20.0).unwrap_err();
        assert!(e.contains("track.irregularity.ramp_length: must be > 0 and at most track.length/2"), "{e}");
        let e = check(&band(0.0, 0.0, None), 20.0).unwrap_err();
        assert_eq!((e.matches("wavelength_min").count(), e.matches("wavelength_max").count()), (1, 1), "{e}");
    }

    /// A grid of exactly the largest node count (16 nodes per λ_min of 0.0625 m over 15,625 m:
    /// 4e6, with 10 harmonics) is drawn, not refused.
    #[test]
    fn a_grid_of_exactly_the_node_bound_is_drawn() {
        valid(&random(0.0625, 10), 15_625.0);
    }

    /// The harmonics are one per bin of N equal bins over [2π/λ_max, 2π/λ_min]: between 2 and
    /// 40 m with 64 of them, Ω_k lies in its own bin (so none is shorter than λ_min), and each
    /// amplitude is √(2·S(Ω_k)·ΔΩ) with ΔΩ the bin's width (1e-12). The Welch and variance
    /// tests of the drawn profiles cannot see a band that runs past 2π/λ_min: the spectra fall
    /// so fast there that the extra harmonics add almost nothing to either.
    #[test]
    fn the_harmonics_fill_the_band_one_per_bin() {
        let mut p = random(2.0, 64);
        if let IrregularityParams::Random { wavelength_max, .. } = &mut p {
            *wavelength_max = 40.0;
        }
        let irr = valid(&p, 100.0);
        let Kind::Random(r) = &irr.kind else { unreachable!() };
        let (w1, w2) = (2.0 * PI / 40.0, 2.0 * PI / 2.0);
        let dw = (w2 - w1) / 64.0;
        assert_eq!(r.omega.len(), 64);
        for (k, (&w, &a)) in r.omega.iter().zip(&r.amp).enumerate() {
            let (lo, hi) = (w1 + k as f64 * dw, w1 + (k + 1) as f64 * dw);
            assert!(w >= lo * (1.0 - 1e-12) && w <= hi * (1.0 + 1e-12), "Ω_{k} = {w} outside [{lo}, {hi}]");
            let want = (2.0 * psd(Spectrum::GermanLow, w) * dw).sqrt();
            assert!((a / want - 1.0).abs() < 1e-12, "amplitude {k}: {a} against {want}");
        }
    }

    /// `at_exact` of a random profile is the harmonic sum itself, the reference the validation
    /// tests hold the grid's interpolation to: between the end ramps (5 m each on a 40 m track)
    /// r, r′ and r″ equal Σ a_k·cos(Ω_k·x + φ_k) and its derivatives written here, to 1e-12 of
    /// the sum of |terms| (round-off), at points off the grid's nodes.
    #[test]
    fn at_exact_of_a_random_profile_is_the_harmonic_sum() {
        let irr = valid(&random(1.0, 50), 40.0);
        let Kind::Random(p) = &irr.kind else { unreachable!() };
        for x in [7.013, 19.9871, 33.3333] {
            let (mut r, mut r1, mut r2, mut scale) = (0.0, 0.0, 0.0, [0.0f64; 3]);
            for k in 0..p.omega.len() {
                let (a, w) = (p.amp[k], p.omega[k]);
                let (sn, c) = (w * x + p.phase[k]).sin_cos();
                (r, r1, r2) = (r + a * c, r1 - a * w * sn, r2 - a * w * w * c);
                scale = [scale[0] + a, scale[1] + a * w, scale[2] + a * w * w];
            }
            let e = irr.at_exact(x);
            for (got, want, sc) in [(e.r, r, scale[0]), (e.r1, r1, scale[1]), (e.r2, r2, scale[2])] {
                assert!((got - want).abs() <= 1e-12 * sc, "at {x} m: {got} against {want}");
            }
        }
    }

    /// The field `wavelength_field` names for a too-fine step is the one whose value sets the
    /// shortest wavelength: the dip's `length` and the random profile's `wavelength_min`, the
    /// fields validate names when those values are bad.
    #[test]
    fn the_wavelength_field_is_the_one_that_sets_the_shortest_wavelength() {
        let dip = |length: f64| IrregularityParams::CosineDip { depth: 0.001, length, centre: 10.0 };
        let d = valid(&dip(1.0), 20.0);
        assert_eq!(d.shortest_wavelength(), Some(1.0));
        let e = refused(&dip(-1.0), 20.0);
        assert!(e.contains(&format!("track.irregularity.{}: ", d.wavelength_field())), "{e}");
        let r = valid(&random(1.0, 20), 20.0);
        assert_eq!(r.shortest_wavelength(), Some(1.0));
        let e = refused(&random(-1.0, 20), 20.0);
        assert!(e.contains(&format!("track.irregularity.{}: ", r.wavelength_field())), "{e}");
    }

    /// `p` validated under `track.irregularity` for a track `length` m long; panics if the
    /// checker refused anything.
    fn valid(p: &IrregularityParams, length: f64) -> Irregularity {
        let mut ck = Checker::default();
        let irr = Irregularity::validate(p, length, "track.irregularity", &mut ck);
        ck.finish().unwrap();
        irr.expect("validated")
    }

    /// The message of the checker refusing `p` for a track `length` m long (validate then
    /// gives no irregularity); panics if it is accepted.
    fn refused(p: &IrregularityParams, length: f64) -> String {
        let mut ck = Checker::default();
        assert!(Irregularity::validate(p, length, "track.irregularity", &mut ck).is_none(), "{p:?} was accepted");
        ck.finish().unwrap_err().to_string()
    }

    /// A random profile of German-low harmonics between 1 and 5 m, `components` of them.
    fn random(wavelength_min: f64, components: u32) -> IrregularityParams {
        IrregularityParams::Random {
            spectrum: Spectrum::GermanLow,
            wavelength_min,
            wavelength_max: 5.0,
            seed: 1,
            components: Some(components),
            ramp_length: None,
        }
    }

    /// The work bound is on the product: 100,000 harmonics (the most allowed) on the 32,000
    /// grid nodes of a 1 km track at λ_min = 0.5 m (16 per λ_min; at most 4e6 allowed) is
    /// 3.2e9 harmonic evaluations, over the 2e9 allowed, and refused on `components`.
    #[test]
    fn components_times_grid_nodes_beyond_the_work_bound_is_refused() {
        let e = refused(&random(0.5, MAX_COMPONENTS), 1000.0);
        assert!(e.contains("track.irregularity.components: times the 32000 grid nodes"), "{e}");
        assert!(e.contains("gives 3200000000 harmonic evaluations (at most 2000000000)"), "{e}");
    }

    /// The work bound at its edge: 500 harmonics on 4e6 nodes (the largest grid) or 100,000
    /// on 20,000 are exactly the 2e9 evaluations allowed; one more harmonic, or a grid a
    /// fraction of a node longer, is beyond it. (Drawing a profile at the edge takes seconds,
    /// so the edge is tested on the predicate `validate` uses.)
    #[test]
    fn the_work_bound_allows_exactly_its_evaluations() {
        assert!(!beyond_work_bound(500, MAX_GRID_NODES));
        assert!(beyond_work_bound(501, MAX_GRID_NODES));
        assert!(!beyond_work_bound(MAX_COMPONENTS, 20_000.0));
        assert!(beyond_work_bound(MAX_COMPONENTS, 20_000.5));
    }

    /// The grid bound is on 16 nodes per λ_min over the track: λ_min = 1 mm on a 1 km track
    /// needs 16 million nodes, over the 4 million allowed, and is refused on `wavelength_min`.
    #[test]
    fn a_grid_beyond_its_node_bound_is_refused() {
        let e = refused(&random(0.001, 10), 1000.0);
        assert!(e.contains("track.irregularity.wavelength_min: is too short for track.length (1000 m)"), "{e}");
        assert!(e.contains("the grid would need 16000000 nodes (at most 4000000)"), "{e}");
    }

    /// The grid's harmonics are advanced node to node by rotations, restarted from `sin_cos`
    /// every 64 nodes: at the nodes of the far end of a 2 km grid (128,000 cells) the profile
    /// agrees with the harmonic sum evaluated directly to 1e-12 of its largest value (measured
    /// 3.8e-13, most of it the direct sum's own round-off in arguments of some 1e4 rad). Without
    /// the restarts the rotations' round-off accumulates over the nodes: 3.0e-12.
    #[test]
    fn the_grid_keeps_its_round_off_small_to_the_far_end() {
        let irr = valid(&random(0.25, 200), 2000.0);
        let Kind::Random(p) = &irr.kind else { unreachable!() };
        let (n, h) = (p.nodes.len(), p.h);
        let (mut r_max, mut r_err) = (0.0f64, 0.0f64);
        for i in (n - 2000..n - 1).step_by(7) {
            let (g, e) = (p.nodes[i], p.exact(i as f64 * h));
            (r_max, r_err) = (r_max.max(e.r.abs()), r_err.max((g.r - e.r).abs()));
        }
        assert!(r_err < 1e-12 * r_max, "{r_err:e} m off, of {r_max:e} m");
    }

    /// At the track's far end, x = track.length (the grid's last node: 128 cells of exactly
    /// 0.0625 m on an 8 m track at λ_min = 1 m), the profile is the end ramp's zero, as its
    /// definition gives (to round-off: the profile's amplitude is about 1e-4 m), and the
    /// interpolation reads no node past the grid.
    #[test]
    fn a_random_profile_is_zero_at_the_far_end_of_the_track() {
        let irr = valid(&random(1.0, 50), 8.0);
        for s in [irr.at(8.0), irr.at_exact(8.0)] {
            assert!(s.r.abs() < 1e-20 && s.r1.abs() < 1e-18 && s.r2.abs() < 1e-16, "{s:?} at the end");
        }
        assert!(irr.at(7.9).r.abs() > 1e-12, "the profile is not zero before the end");
    }

    /// A cosine dip's curvature jumps at its start by what `curvature_jump` says: r″ just
    /// inside the dip, from `at` (the dip's own formula), less r″ just before it (0); and
    /// between two dips of the same depth the one half as long jumps four times as far. A
    /// random profile has no jump.
    #[test]
    fn a_cosine_dip_s_curvature_jump_is_that_of_its_profile() {
        let dip = |depth: f64, length: f64| valid(&IrregularityParams::CosineDip { depth, length, centre: 10.0 }, 20.0);
        let (long, short) = (dip(0.0005, 2.0), dip(0.0005, 1.0));
        let across = long.at(9.0 + 1e-9).r2 - long.at(9.0 - 1e-9).r2;
        assert!((long.curvature_jump() / across - 1.0).abs() < 1e-6, "{} against {across}", long.curvature_jump());
        assert!((short.curvature_jump() / long.curvature_jump() - 4.0).abs() < 1e-12);
        let rough = valid(&random(1.0, 50), 8.0);
        assert_eq!(rough.curvature_jump(), 0.0);
    }

    #[test]
    fn every_spectrum_name_parses_to_its_own_spectrum() {
        let parsed: Vec<Spectrum> =
            SPECTRUM_NAMES.iter().map(|n| serde_json::from_value(serde_json::json!(n)).unwrap()).collect();
        for (i, a) in parsed.iter().enumerate() {
            assert!(parsed[..i].iter().all(|b| b != a), "{} parses to a spectrum named before", SPECTRUM_NAMES[i]);
            assert!(psd(*a, 1.0) > 0.0 && psd(*a, 1.0).is_finite());
        }
    }

    /// Every spectrum at Ω = 0.5 rad/m against its formula with the constants as tabulated
    /// (module docs of [`psd`]; the German spectra S = A_v·Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²)), the
    /// FRA ones S = 1e-4·0.25·A_v·Ω_c²/(Ω²(Ω² + Ω_c²)) in m²/(rad/m)), evaluated outside this
    /// code (Python, double precision) and written to seven digits: a mistyped A_v, Ω_c or
    /// Ω_r of any one spectrum moves its value by far more than the 1e-6 allowed.
    #[test]
    fn every_spectrum_matches_its_formula_at_a_wavenumber() {
        let want = [
            (Spectrum::GermanLow, 1.177237e-06),
            (Spectrum::GermanHigh, 3.153314e-06),
            (Spectrum::FraClass1, 8.851731e-05),
            (Spectrum::FraClass2, 7.443584e-05),
            (Spectrum::FraClass3, 4.983348e-05),
            (Spectrum::FraClass4, 3.930528e-05),
            (Spectrum::FraClass5, 1.531707e-05),
            (Spectrum::FraClass6, 2.478514e-06),
        ];
        for (sp, v) in want {
            let got = psd(sp, 0.5);
            assert!((got / v - 1.0).abs() < 1e-6, "{sp:?}: S(0.5) = {got:e}, want {v:e}");
        }
    }

    /// The FRA classes are ordered: class 6 (the best track) is the smoothest.
    #[test]
    fn fra_classes_get_smoother_with_the_class() {
        let classes = [
            Spectrum::FraClass1,
            Spectrum::FraClass2,
            Spectrum::FraClass3,
            Spectrum::FraClass4,
            Spectrum::FraClass5,
            Spectrum::FraClass6,
        ];
        assert!(classes.windows(2).all(|w| psd(w[0], 0.5) > psd(w[1], 0.5)));
        assert!(psd(Spectrum::GermanHigh, 0.5) > psd(Spectrum::GermanLow, 0.5));
    }
}
