//! The peak envelope of a run: an observer that keeps the extremes of every reported quantity
//! over the committed steps and turns them into the [`Results`].

use crate::linalg::banded::BandedLdlt;
use crate::model::Model;
use crate::model::track::RailPoint;
use crate::model::vehicle::{BodyRole, DofKind};
use crate::run::observe::{Butterworth, Observer};
use crate::run::peak::Peak;
use crate::run::results::{Results, Span, VehicleResult, WHEEL_MAXIMA, WheelMaxima, WheelResult};
use crate::run::view::StepView;
use crate::run::zone_envelope::ZoneEnvelope;

/// Running maximum and minimum.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extremes {
    pub max: f64,
    pub min: f64,
}

impl Default for Extremes {
    fn default() -> Self {
        Extremes { max: f64::NEG_INFINITY, min: f64::INFINITY }
    }
}

impl Extremes {
    pub fn push(&mut self, v: f64) {
        self.max = self.max.max(v);
        self.min = self.min.min(v);
    }
    pub fn max_or_nan(&self) -> f64 {
        if self.max.is_finite() { self.max } else { f64::NAN }
    }
    pub fn min_or_nan(&self) -> f64 {
        if self.min.is_finite() { self.min } else { f64::NAN }
    }
    pub fn abs_max_or_nan(&self) -> f64 {
        if self.max.is_finite() { self.max.abs().max(self.min.abs()) } else { f64::NAN }
    }
}

/// Which of the envelope's peaks over many places a run watches at every step (each is a
/// pass over the window's pads or nodes, or over the zones'). A result not watched is NaN
/// (absent for the zones and sleepers); the rest are the same, bit for bit. A study watches
/// what its `outputs` keep and its refinement reads ([`Watch::for_columns`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Watch {
    /// `pad_force_max_n`: every pad in the window.
    pub pad_force: bool,
    /// `slab_deflection_max_m`: every slab node in the window.
    pub slab_deflection: bool,
    /// `foundation_load_max_n_m`: every foundation node in the window.
    pub foundation_load: bool,
    /// The zones' columns (`zone_{i}.…`) and the sleepers' (`sleeper_displacement_max_m`,
    /// `ballast_force_max_n`).
    pub parts: bool,
}

impl Watch {
    /// Every result.
    pub const ALL: Watch = Watch { pad_force: true, slab_deflection: true, foundation_load: true, parts: true };

    /// What the result columns for which `needed(name)` holds need: the three peaks of the
    /// window by their columns, and the zones and sleepers when `needed` holds for one of the
    /// sleepers' columns or for `"zone_"`, which stands for any zone column.
    pub fn for_columns(needed: impl Fn(&str) -> bool) -> Watch {
        Watch {
            pad_force: needed("pad_force_max_n"),
            slab_deflection: needed("slab_deflection_max_m"),
            foundation_load: needed("foundation_load_max_n_m"),
            parts: needed("sleeper_displacement_max_m") || needed("ballast_force_max_n") || needed("zone_"),
        }
    }
}

impl Default for Watch {
    fn default() -> Self {
        Watch::ALL
    }
}

/// A pad in the evaluation window: its rail DOF, the slab DOFs under it with their weights,
/// and its (stiffness \[N/m\], damping \[N·s/m\]).
type WindowPad = (usize, Vec<(usize, f64)>, (f64, f64));

/// Peak envelope of every reported quantity; [`Envelope::finish`] turns it into the
/// [`Results`].
pub struct Envelope {
    probe: RailPoint,
    /// R_s, set by [`Observer::start`].
    probe_static: Option<f64>,
    probe_defl: Extremes,
    wheel_window: Vec<Extremes>,
    wheel_whole: Vec<Extremes>,
    wheel_filtered: Vec<Extremes>,
    /// Per wheel, one per [`WHEEL_MAXIMA`] column.
    wheel_maxima: Vec<Vec<Extremes>>,
    filters: Vec<Butterworth>,
    sprung_window: Extremes,
    sprung_whole: Extremes,
    bogie_window: Extremes,
    /// Per vehicle: sprung-body (car body, sprung mass) acceleration in the window and over the
    /// whole passage, and bogie acceleration in the window.
    vehicle_sprung_window: Vec<Extremes>,
    vehicle_sprung_whole: Vec<Extremes>,
    vehicle_bogie_window: Vec<Extremes>,
    bounce_dofs: Vec<BounceDof>,
    /// Each pad in the window: its rail DOF, the slab DOFs under it with their weights, and
    /// its stiffness and damping.
    pads: Vec<WindowPad>,
    pad_force: Peak,
    slab_nodes: Vec<usize>,
    slab_defl: Peak,
    /// Each foundation node in the window with the foundation's stiffness and damping there.
    found_nodes: Vec<(usize, (f64, f64))>,
    found_load: Peak,
    contact: ContactLoss,
    /// The zones' and the sleepers' maxima.
    parts: ZoneEnvelope,
    /// Σr² and the number of samples of the irregularity under the wheels in the window.
    surface_sq: (f64, u64),
}

/// Loss-of-contact bookkeeping per wheel: a wheel has lost contact at a step when its
/// contact spring is not compressed (δ <= 0) or its contact force is negative (a rigid
/// contact, or a linear spring that pulls, holding a wheel that would lift off).
#[derive(Debug, Clone, Default)]
struct ContactLoss {
    /// Steps out of contact in the window, per wheel.
    window_steps: Vec<u64>,
    /// Losses (contact → no contact) in the window, per wheel.
    window_count: Vec<u64>,
    /// Out of contact at the last step, per wheel.
    lost: Vec<bool>,
    /// Some wheel lost contact somewhere in the passage.
    any_whole: bool,
}

impl ContactLoss {
    fn new(nw: usize) -> Self {
        ContactLoss { window_steps: vec![0; nw], window_count: vec![0; nw], lost: vec![false; nw], any_whole: false }
    }

    fn push(&mut self, j: usize, force: f64, compression: f64, within: bool) {
        let lost = force < 0.0 || compression <= 0.0;
        if lost && within {
            self.window_steps[j] += 1;
            if !self.lost[j] {
                self.window_count[j] += 1;
            }
        }
        self.any_whole |= lost;
        self.lost[j] = lost;
    }
}

/// A bounce DOF whose acceleration is reported.
struct BounceDof {
    dof: usize,
    vehicle: usize,
    is_bogie: bool,
    /// The wheels whose mean position locates the body.
    wheels: Vec<usize>,
}

impl Envelope {
    /// An envelope for `model` that watches what `watch` asks for (the places of a peak not
    /// watched are dropped, so its pass costs nothing and its result is NaN).
    pub fn watching(model: &Model, watch: Watch) -> Self {
        let mut env = Envelope::new(model);
        if !watch.pad_force {
            env.pads.clear();
        }
        if !watch.slab_deflection {
            env.slab_nodes.clear();
        }
        if !watch.foundation_load {
            env.found_nodes.clear();
        }
        if !watch.parts {
            env.parts = ZoneEnvelope::default();
        }
        env
    }

    /// An envelope for `model`.
    pub fn new(model: &Model) -> Self {
        let tr = &model.track;
        let sys = &model.train.system;
        let (a, b) = model.output.window;
        let nw = sys.nw;
        let pads = tr
            .pads
            .iter()
            .filter(|p| p.x >= a && p.x <= b)
            .map(|p| {
                let comb = p
                    .slab_w
                    .map(|s| s.iter().filter(|e| e.1 != 0.0).map(|&(d, w)| (d, w)).collect())
                    .unwrap_or_default();
                (p.rail_w, comb, (p.stiffness, p.damping))
            })
            .collect();
        let slab_nodes = tr.slab_w_dofs_in(a, b);
        let found_nodes = tr.foundation_nodes_in(a, b);
        let bounce_dofs = sys
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, d)| d.kind == DofKind::Bounce && d.role != BodyRole::Wheel)
            .map(|(i, d)| BounceDof {
                dof: i,
                vehicle: d.vehicle,
                is_bogie: d.role == BodyRole::Bogie,
                wheels: d.wheels.clone(),
            })
            .collect();
        let nv = sys.vehicles.len();
        let filters = match model.output.lowpass {
            Some(fc) => model.train.static_loads.iter().map(|&f| Butterworth::new(fc, model.solver.dt, f)).collect(),
            None => vec![],
        };
        Envelope {
            probe: tr.rail_point(model.output.probe, 0).0,
            probe_static: None,
            probe_defl: Extremes::default(),
            wheel_window: vec![Extremes::default(); nw],
            wheel_whole: vec![Extremes::default(); nw],
            wheel_filtered: vec![Extremes::default(); nw],
            wheel_maxima: vec![vec![Extremes::default(); WHEEL_MAXIMA.len()]; nw],
            filters,
            sprung_window: Extremes::default(),
            sprung_whole: Extremes::default(),
            bogie_window: Extremes::default(),
            vehicle_sprung_window: vec![Extremes::default(); nv],
            vehicle_sprung_whole: vec![Extremes::default(); nv],
            vehicle_bogie_window: vec![Extremes::default(); nv],
            bounce_dofs,
            pads,
            pad_force: Peak::default(),
            slab_nodes,
            slab_defl: Peak::default(),
            found_nodes,
            found_load: Peak::default(),
            contact: ContactLoss::new(nw),
            parts: ZoneEnvelope::new(model),
            surface_sq: (0.0, 0),
        }
    }

    fn observe_wheels(&mut self, inside: impl Fn(f64) -> bool, s: &StepView<'_>) {
        for (j, &f) in s.force.iter().enumerate() {
            self.wheel_whole[j].push(f);
            let filtered = self.filters.get_mut(j).map(|flt| flt.push(f));
            let within = inside(s.wheel_x[j]);
            self.contact.push(j, f, s.compression.get(j).copied().unwrap_or(f64::NAN), within);
            if within {
                if let Some(r) = s.surface.get(j) {
                    self.surface_sq.0 += r.r * r.r;
                    self.surface_sq.1 += 1;
                }
                self.wheel_window[j].push(f);
                if let Some(y) = filtered {
                    self.wheel_filtered[j].push(y);
                }
            }
            for (e, c) in self.wheel_maxima[j].iter_mut().zip(WHEEL_MAXIMA) {
                if within || c.span == Span::Whole {
                    e.push((c.sample)(s, j));
                }
            }
        }
    }

    /// Body accelerations, each while its body (the mean position of its wheels) is in the
    /// window.
    fn observe_bodies(&mut self, inside: impl Fn(f64) -> bool, s: &StepView<'_>) {
        for bd in &self.bounce_dofs {
            let acc = s.qdd[bd.dof];
            let centre = bd.wheels.iter().map(|&j| s.wheel_x[j]).sum::<f64>() / bd.wheels.len() as f64;
            let inside = inside(centre);
            if bd.is_bogie {
                if inside {
                    self.bogie_window.push(acc);
                    self.vehicle_bogie_window[bd.vehicle].push(acc);
                }
            } else {
                self.sprung_whole.push(acc);
                self.vehicle_sprung_whole[bd.vehicle].push(acc);
                if inside {
                    self.sprung_window.push(acc);
                    self.vehicle_sprung_window[bd.vehicle].push(acc);
                }
            }
        }
    }

    fn observe_track(&mut self, s: &StepView<'_>) {
        self.pad_force.push_all(&self.pads, |(rw, comb, (kp, cp))| s.pad_force(*rw, comb, *kp, *cp));
        self.slab_defl.push_all(&self.slab_nodes, |&d| s.u[d]);
        self.found_load.push_all(&self.found_nodes, |&(d, (kf, cf))| kf * s.u[d] + cf * s.ud[d]);
    }

    /// Per-wheel results.
    fn wheel_results(&self, model: &Model) -> Vec<WheelResult> {
        let loads = &model.train.static_loads;
        (0..model.train.system.nw)
            .map(|j| {
                let (w, wh, wf) = (self.wheel_window[j], self.wheel_whole[j], self.wheel_filtered[j]);
                let maxima: Vec<f64> = self.wheel_maxima[j].iter().map(Extremes::max_or_nan).collect();
                WheelResult {
                    offset_m: model.train.system.wheel_offset[j],
                    contact_force_static_n: loads[j],
                    contact_force_max_n: w.max_or_nan(),
                    contact_force_min_n: w.min_or_nan(),
                    contact_force_increase: w.max_or_nan() / loads[j] - 1.0,
                    contact_force_max_whole_n: wh.max_or_nan(),
                    contact_force_max_filtered_n: wf.max_or_nan(),
                    contact_loss_duration_s: self.contact.window_steps[j] as f64 * model.solver.dt,
                    contact_losses: self.contact.window_count[j],
                    maxima: WheelMaxima::from_values(&maxima),
                }
            })
            .collect()
    }

    /// Per-vehicle results.
    fn vehicle_results(&self, model: &Model) -> Vec<VehicleResult> {
        let vehicles = model.train.system.vehicles.iter().enumerate();
        vehicles
            .map(|(i, v)| VehicleResult {
                kind: v.kind,
                offset_m: v.offset,
                sprung_acceleration_max_m_s2: self.vehicle_sprung_window[i].abs_max_or_nan(),
                sprung_acceleration_max_whole_m_s2: self.vehicle_sprung_whole[i].abs_max_or_nan(),
                bogie_acceleration_max_m_s2: self.vehicle_bogie_window[i].abs_max_or_nan(),
            })
            .collect()
    }

    /// The results of the run this envelope watched.
    pub fn finish(&self, model: &Model) -> Results {
        let rs = self.probe_static.unwrap_or(f64::NAN);
        let rd = self.probe_defl.max_or_nan();
        let loads = &model.train.static_loads;
        let nw = model.train.system.nw;
        let wheels = self.wheel_results(model);
        let fold_max =
            |f: &dyn Fn(&WheelResult) -> f64| wheels.iter().map(f).filter(|v| !v.is_nan()).fold(f64::NAN, f64::max);
        let fold_min =
            |f: &dyn Fn(&WheelResult) -> f64| wheels.iter().map(f).filter(|v| !v.is_nan()).fold(f64::NAN, f64::min);
        let whole_min = self.wheel_whole.iter().map(|e| e.min_or_nan()).fold(f64::NAN, f64::min);
        let whole_inc = (0..nw).map(|j| self.wheel_whole[j].max_or_nan() / loads[j] - 1.0).fold(f64::NAN, f64::max);
        let filt_inc = (0..nw).map(|j| self.wheel_filtered[j].max_or_nan() / loads[j] - 1.0).fold(f64::NAN, f64::max);
        let maxima: Vec<f64> = WHEEL_MAXIMA.iter().map(|c| fold_max(&|w| (c.get)(&w.maxima))).collect();
        Results {
            impact_factor: (rd - rs) / rs,
            rail_deflection_max_m: rd,
            rail_deflection_static_m: rs,
            contact_force_max_n: fold_max(&|w| w.contact_force_max_n),
            contact_force_min_n: fold_min(&|w| w.contact_force_min_n),
            contact_force_static_n: loads.iter().copied().fold(f64::NAN, f64::max),
            contact_force_increase: fold_max(&|w| w.contact_force_increase),
            contact_force_max_whole_n: fold_max(&|w| w.contact_force_max_whole_n),
            contact_force_min_whole_n: whole_min,
            contact_force_increase_whole: whole_inc,
            contact_force_max_filtered_n: fold_max(&|w| w.contact_force_max_filtered_n),
            contact_force_increase_filtered: filt_inc,
            loss_of_contact: self.contact.any_whole,
            contact_loss_duration_s: fold_max(&|w| w.contact_loss_duration_s),
            contact_losses: wheels.iter().map(|w| w.contact_losses).sum(),
            irregularity_rms_m: if self.surface_sq.1 > 0 {
                (self.surface_sq.0 / self.surface_sq.1 as f64).sqrt()
            } else {
                0.0
            },
            sprung_acceleration_max_m_s2: self.sprung_window.abs_max_or_nan(),
            sprung_acceleration_max_whole_m_s2: self.sprung_whole.abs_max_or_nan(),
            bogie_acceleration_max_m_s2: self.bogie_window.abs_max_or_nan(),
            pad_force_max_n: self.pad_force.max_or_nan(),
            slab_deflection_max_m: self.slab_defl.max_or_nan(),
            foundation_load_max_n_m: self.found_load.max_or_nan(),
            window_start_m: model.output.window.0,
            window_end_m: model.output.window.1,
            steps: model.solver.steps as u64,
            dt_s: model.solver.dt,
            spectral_radius: model.solver.spectral_radius,
            dof: model.track.ndof as u64,
            wheel_maxima: WheelMaxima::from_values(&maxima),
            vehicles: self.vehicle_results(model),
            wheels,
            zones: self.parts.zones(model),
            sleepers: self.parts.sleepers(),
        }
    }
}

/// The static influence line y = K⁻¹Nₚᵀ of the probe deflection (Maxwell–Betti: the
/// deflection at the probe under a unit load at x is N(x)·y), and R_s, its largest value
/// under the static wheel loads over all train positions, sampled at 1/32 of the shortest
/// element.
fn static_probe_max(model: &Model, fac: &BandedLdlt) -> f64 {
    let tr = &model.track;
    let probe = tr.rail_point(model.output.probe, 0).0;
    let mut y = vec![0.0; tr.ndof];
    for k in 0..4 {
        y[probe.dofs[k]] += probe.shape.n[k];
    }
    fac.solve_in_place(&mut y);
    let sys = &model.train.system;
    let loads = &model.train.static_loads;
    let ds = tr.min_element_length() / 32.0;
    let x0 = model.train.start_position;
    let x1 = tr.length + sys.wheelbase_total();
    let ns = ((x1 - x0) / ds).ceil() as usize;
    let mut hints = vec![0usize; sys.nw];
    let mut best = f64::NEG_INFINITY;
    for i in 0..=ns {
        let front = x0 + (x1 - x0) * i as f64 / ns as f64;
        let mut w = 0.0;
        for j in 0..sys.nw {
            let (p, e) = tr.rail_point(front - sys.wheel_offset[j], hints[j]);
            hints[j] = e;
            w += loads[j] * p.value(&y);
        }
        best = best.max(w);
    }
    best
}

impl Observer for Envelope {
    fn start(&mut self, model: &Model, k: &BandedLdlt) {
        self.probe_static = Some(static_probe_max(model, k));
    }

    fn observe(&mut self, model: &Model, s: &StepView<'_>) {
        let (a, b) = model.output.window;
        let inside = |x: f64| x >= a && x <= b;
        self.probe_defl.push(self.probe.value(s.u));
        self.observe_wheels(inside, s);
        self.observe_bodies(inside, s);
        self.observe_track(s);
        self.parts.observe(s);
    }
}

#[cfg(test)]
mod tests {
    use super::Watch;

    /// Each of the three window peaks is watched for its own column, and the zones and
    /// sleepers for any of their columns (`"zone_"` standing for every zone column): a study
    /// keeping one column watches that alone, none watches nothing, all watch everything.
    #[test]
    fn each_peak_is_watched_for_its_own_columns() {
        let only = |name: &'static str| Watch::for_columns(move |c| c == name);
        let none = Watch { pad_force: false, slab_deflection: false, foundation_load: false, parts: false };
        assert_eq!(Watch::for_columns(|_| false), none);
        assert_eq!(Watch::for_columns(|_| true), Watch::ALL);
        assert_eq!(only("pad_force_max_n"), Watch { pad_force: true, ..none });
        assert_eq!(only("slab_deflection_max_m"), Watch { slab_deflection: true, ..none });
        assert_eq!(only("foundation_load_max_n_m"), Watch { foundation_load: true, ..none });
        for part in ["sleeper_displacement_max_m", "ballast_force_max_n", "zone_"] {
            assert_eq!(only(part), Watch { parts: true, ..none }, "{part}");
        }
    }
}
