//! Observers of the committed time steps (the OpenSees recorder idea): the time loop calls
//! each observer after every step; peak envelopes and time histories are observers, not
//! special cases in the loop.

use crate::Model;
use crate::track::RailPoint;
use crate::vehicle::{BodyRole, DofKind};

/// The state after one committed step. All slices are borrowed from the integrator.
pub struct StepView<'a> {
    /// Step index (0 = the static initial state).
    pub step: usize,
    /// Time [s].
    pub time: f64,
    /// Position of the train's front (leading wheel) [m].
    pub front: f64,
    /// Track displacements [m, rad].
    pub u: &'a [f64],
    /// Track velocities [m/s, rad/s].
    pub ud: &'a [f64],
    /// Body displacements [m, rad].
    pub q: &'a [f64],
    /// Body accelerations [m/s², rad/s²].
    pub qdd: &'a [f64],
    /// Wheel positions [m].
    pub wheel_x: &'a [f64],
    /// Rail points under the wheels.
    pub points: &'a [RailPoint],
    /// Contact forces [N], positive in compression.
    pub force: &'a [f64],
}

/// Something that watches the time integration.
pub trait Observer {
    /// Called once after the static initial state and after every committed step.
    fn observe(&mut self, model: &Model, s: &StepView<'_>);
}

/// Second-order Butterworth low-pass (bilinear transform with pre-warping), run causally.
#[derive(Debug, Clone)]
pub struct Butterworth {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
}

impl Butterworth {
    /// A filter with cut-off `fc` [Hz] at sampling step `dt` [s], started at rest at `x0`.
    pub fn new(fc: f64, dt: f64, x0: f64) -> Self {
        let k = (std::f64::consts::PI * fc * dt).tan();
        let r2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + r2 * k + k * k);
        let b0 = k * k * norm;
        Butterworth {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - r2 * k + k * k) * norm],
            x: [x0; 2],
            y: [x0; 2],
        }
    }

    /// Filter one sample.
    pub fn push(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }
}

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

/// Peak envelope of every reported quantity.
pub struct Envelope {
    pub(crate) probe: RailPoint,
    pub(crate) probe_defl: Extremes,
    pub(crate) wheel_window: Vec<Extremes>,
    pub(crate) wheel_whole: Vec<Extremes>,
    pub(crate) wheel_filtered: Vec<Extremes>,
    filters: Vec<Butterworth>,
    pub(crate) sprung_window: Extremes,
    pub(crate) sprung_whole: Extremes,
    pub(crate) bogie_window: Extremes,
    pub(crate) bogie_whole: Extremes,
    /// Per vehicle: sprung-body (car body, sprung mass) acceleration in the window and over the
    /// whole passage, and bogie acceleration in the window.
    pub(crate) vehicle_sprung_window: Vec<Extremes>,
    pub(crate) vehicle_sprung_whole: Vec<Extremes>,
    pub(crate) vehicle_bogie_window: Vec<Extremes>,
    // (body dof, vehicle, is bogie, wheels locating the body)
    bounce_dofs: Vec<(usize, usize, bool, Vec<usize>)>,
    pads: Vec<(usize, Vec<(usize, f64)>)>,
    pad_kc: (f64, f64),
    pub(crate) pad_force: Extremes,
    slab_nodes: Vec<usize>,
    pub(crate) slab_defl: Extremes,
    found_nodes: Vec<usize>,
    found_kc: (f64, f64),
    pub(crate) found_load: Extremes,
}

impl Envelope {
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
                (p.rail_w, comb)
            })
            .collect();
        let slab_nodes = tr.slab_w_dofs_in(a, b);
        let found_nodes = if tr.slab.is_some() {
            slab_nodes.clone()
        } else if tr.foundation.is_some() {
            tr.stations
                .iter()
                .enumerate()
                .filter(|&(_, &x)| x >= a && x <= b)
                .map(|(i, _)| tr.rail_dofs[i][0])
                .collect()
        } else {
            vec![]
        };
        let bounce_dofs = sys
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, d)| d.kind == DofKind::Bounce)
            .map(|(i, d)| (i, d.vehicle, d.role == BodyRole::Bogie, d.wheels.clone()))
            .collect();
        let nv = sys.vehicles.len();
        let filters = match model.output.lowpass {
            Some(fc) => model.train.static_loads.iter().map(|&f| Butterworth::new(fc, model.solver.dt, f)).collect(),
            None => vec![],
        };
        Envelope {
            probe: tr.rail_point(model.output.probe, 0).0,
            probe_defl: Extremes::default(),
            wheel_window: vec![Extremes::default(); nw],
            wheel_whole: vec![Extremes::default(); nw],
            wheel_filtered: vec![Extremes::default(); nw],
            filters,
            sprung_window: Extremes::default(),
            sprung_whole: Extremes::default(),
            bogie_window: Extremes::default(),
            bogie_whole: Extremes::default(),
            vehicle_sprung_window: vec![Extremes::default(); nv],
            vehicle_sprung_whole: vec![Extremes::default(); nv],
            vehicle_bogie_window: vec![Extremes::default(); nv],
            bounce_dofs,
            pads,
            pad_kc: tr.pad_props.map(|(k, c, _)| (k, c)).unwrap_or((0.0, 0.0)),
            pad_force: Extremes::default(),
            slab_nodes,
            slab_defl: Extremes::default(),
            found_nodes,
            found_kc: tr.foundation.unwrap_or((0.0, 0.0)),
            found_load: Extremes::default(),
        }
    }
}

impl Observer for Envelope {
    fn observe(&mut self, model: &Model, s: &StepView<'_>) {
        let (a, b) = model.output.window;
        let inside = |x: f64| x >= a && x <= b;
        self.probe_defl.push(self.probe.value(s.u));
        for (j, &f) in s.force.iter().enumerate() {
            self.wheel_whole[j].push(f);
            let filtered = self.filters.get_mut(j).map(|flt| flt.push(f));
            if inside(s.wheel_x[j]) {
                self.wheel_window[j].push(f);
                if let Some(y) = filtered {
                    self.wheel_filtered[j].push(y);
                }
            }
        }
        // Body accelerations, each while its body (the mean position of its wheels) is in
        // the window.
        for (d, v, is_bogie, wh) in &self.bounce_dofs {
            let acc = s.qdd[*d];
            let centre = wh.iter().map(|&j| s.wheel_x[j]).sum::<f64>() / wh.len() as f64;
            let inside = inside(centre);
            if *is_bogie {
                self.bogie_whole.push(acc);
                if inside {
                    self.bogie_window.push(acc);
                    self.vehicle_bogie_window[*v].push(acc);
                }
            } else {
                self.sprung_whole.push(acc);
                self.vehicle_sprung_whole[*v].push(acc);
                if inside {
                    self.sprung_window.push(acc);
                    self.vehicle_sprung_window[*v].push(acc);
                }
            }
        }
        let (kp, cp) = self.pad_kc;
        for (rw, comb) in &self.pads {
            let mut dw = s.u[*rw];
            let mut dv = s.ud[*rw];
            for &(d, w) in comb {
                dw -= w * s.u[d];
                dv -= w * s.ud[d];
            }
            self.pad_force.push(kp * dw + cp * dv);
        }
        for &d in &self.slab_nodes {
            self.slab_defl.push(s.u[d]);
        }
        let (kf, cf) = self.found_kc;
        for &d in &self.found_nodes {
            self.found_load.push(kf * s.u[d] + cf * s.ud[d]);
        }
    }
}

/// Time histories: the probe (and extra points) deflection, every contact force and every
/// body acceleration, one sample per step.
pub struct HistoryRecorder {
    points: Vec<RailPoint>,
    /// Column name, unit, samples.
    pub columns: Vec<(String, &'static str, Vec<f64>)>,
}

impl HistoryRecorder {
    /// A recorder for `model`.
    pub fn new(model: &Model) -> Self {
        let tr = &model.track;
        let mut columns: Vec<(String, &'static str, Vec<f64>)> = vec![
            ("time_s".into(), "s", vec![]),
            ("front_position_m".into(), "m", vec![]),
            ("rail_deflection_m".into(), "m", vec![]),
        ];
        let mut points = vec![tr.rail_point(model.output.probe, 0).0];
        for &x in &model.output.history_points {
            points.push(tr.rail_point(x, 0).0);
            columns.push((format!("rail_deflection_at_{x}_m"), "m", vec![]));
        }
        for j in 0..model.train.system.nw {
            columns.push((format!("wheel_{j}.contact_force_n"), "N", vec![]));
        }
        for d in &model.train.system.bodies {
            let (name, unit) = match d.kind {
                DofKind::Bounce => (format!("{}_acceleration_m_s2", d.name), "m/s^2"),
                DofKind::Pitch => (format!("{}_acceleration_rad_s2", d.name), "rad/s^2"),
            };
            columns.push((name, unit, vec![]));
        }
        HistoryRecorder { points, columns }
    }
}

impl Observer for HistoryRecorder {
    fn observe(&mut self, _model: &Model, s: &StepView<'_>) {
        let mut c = self.columns.iter_mut();
        let mut push = |v: f64| c.next().expect("column").2.push(v);
        push(s.time);
        push(s.front);
        for p in &self.points {
            push(p.value(s.u));
        }
        for &f in s.force {
            push(f);
        }
        for &a in s.qdd {
            push(a);
        }
    }
}
