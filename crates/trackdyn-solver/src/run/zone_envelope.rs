//! The peak envelope of each zone along the track (docs/zones.md, "Results per zone"): the
//! largest pad force, foundation load and slab deflection (and on ballasted track the largest
//! sleeper displacement and ballast force) of the pads and nodes inside the zone and inside
//! the evaluation window, over the whole passage. Held by the run's envelope
//! ([`crate::run::envelope::Envelope`]), which calls it after every committed step.

use crate::model::Model;
use crate::run::peak::Peak;
use crate::run::results::{SleeperResult, ZoneResult};
use crate::run::view::StepView;

/// A pad watched: rail DOF, the DOFs under it with their weights, stiffness and damping.
type PadWatch = (usize, Vec<(usize, f64)>, (f64, f64));

/// What one zone watches, and its extremes.
#[derive(Debug, Clone, Default)]
struct ZoneWatch {
    pads: Vec<PadWatch>,
    slab_nodes: Vec<usize>,
    found_nodes: Vec<(usize, (f64, f64))>,
    /// Sleeper DOFs with their ballast stiffness and damping.
    sleepers: Vec<(usize, (f64, f64))>,
    pad_force: Peak,
    slab_defl: Peak,
    found_load: Peak,
    sleeper_disp: Peak,
    ballast_force: Peak,
}

/// The envelopes of every zone, in the order of `track.zones`, and of the sleepers in the
/// window.
#[derive(Debug, Clone, Default)]
pub(crate) struct ZoneEnvelope {
    zones: Vec<ZoneWatch>,
    /// Every sleeper in the window (a ballasted track).
    sleepers: Option<ZoneWatch>,
}

impl ZoneEnvelope {
    /// The watches of `model`'s zones (none for a uniform track).
    pub(crate) fn new(model: &Model) -> Self {
        let tr = &model.track;
        let zs = &tr.zones;
        let (a, b) = model.output.window;
        let sleepers = tr.sleepers.map(|_| {
            let inside = tr.pads.iter().filter(|p| p.x >= a && p.x <= b);
            let sleepers = inside.filter_map(|p| Some((p.sleeper_w?, ballast_of(model, p.x)))).collect();
            ZoneWatch { sleepers, ..ZoneWatch::default() }
        });
        let mut zones = vec![ZoneWatch::default(); zs.list.len()];
        if zones.is_empty() {
            return ZoneEnvelope { zones, sleepers };
        }
        let of = |x: f64| zs.index_at(x).map(|k| zs.list[k].index).filter(|_| x >= a && x <= b);
        for p in &tr.pads {
            if let Some(i) = of(p.x) {
                let comb = p.slab_w.map(|s| s.iter().filter(|e| e.1 != 0.0).copied().collect()).unwrap_or_default();
                zones[i].pads.push((p.rail_w, comb, (p.stiffness, p.damping)));
                if let Some(d) = p.sleeper_w {
                    zones[i].sleepers.push((d, ballast_of(model, p.x)));
                }
            }
        }
        for (d, x) in tr.slab_w_nodes_in(a, b) {
            if let Some(i) = of(x) {
                zones[i].slab_nodes.push(d);
            }
        }
        for (d, x, kc) in tr.foundation_nodes_at(a, b) {
            if let Some(i) = of(x) {
                zones[i].found_nodes.push((d, kc));
            }
        }
        ZoneEnvelope { zones, sleepers }
    }

    /// Watch one committed step.
    pub(crate) fn observe(&mut self, s: &StepView<'_>) {
        for z in self.zones.iter_mut().chain(self.sleepers.as_mut()) {
            z.pad_force.push_all(&z.pads, |(rw, comb, (kp, cp))| s.pad_force(*rw, comb, *kp, *cp));
            z.slab_defl.push_all(&z.slab_nodes, |&d| s.u[d]);
            z.found_load.push_all(&z.found_nodes, |&(d, (kf, cf))| kf * s.u[d] + cf * s.ud[d]);
            z.sleeper_disp.push_all(&z.sleepers, |&(d, _)| s.u[d]);
            z.ballast_force.push_all(&z.sleepers, |&(d, (kb, cb))| kb * s.u[d] + cb * s.ud[d]);
        }
    }

    /// The results of each zone, for the layers `model`'s track has.
    pub(crate) fn zones(&self, model: &Model) -> Vec<ZoneResult> {
        let tr = &model.track;
        let m = |e: &Peak, has: bool| has.then(|| e.max_or_nan());
        let sl = tr.sleepers.is_some();
        self.zones
            .iter()
            .map(|z| ZoneResult {
                pad_force_max_n: m(&z.pad_force, tr.pad_props.is_some()),
                foundation_load_max_n_m: m(&z.found_load, tr.foundation.is_some()),
                slab_deflection_max_m: m(&z.slab_defl, tr.slab.is_some()),
                sleeper_displacement_max_m: m(&z.sleeper_disp, sl),
                ballast_force_max_n: m(&z.ballast_force, sl),
            })
            .collect()
    }

    /// The sleepers' results on a ballasted track.
    pub(crate) fn sleepers(&self) -> Option<SleeperResult> {
        self.sleepers.as_ref().map(|z| SleeperResult {
            sleeper_displacement_max_m: z.sleeper_disp.max_or_nan(),
            ballast_force_max_n: z.ballast_force.max_or_nan(),
        })
    }
}

/// The ballast stiffness and damping under the sleeper at x \[m\].
fn ballast_of(model: &Model, x: f64) -> (f64, f64) {
    model.track.zones.at(x).sleepers.map_or((0.0, 0.0), |s| (s.ballast_stiffness, s.ballast_damping))
}
