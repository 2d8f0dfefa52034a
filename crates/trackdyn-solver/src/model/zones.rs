//! Zones along the track (docs/zones.md): stretches from ≤ x < to whose layers take other
//! values than the uniform track's. Validated here once; the assembly asks [`Zones::at`] for
//! the layers at a pad, [`Zones::at_element`] for those of an element, and [`Zones::at_end`]
//! for those of a semi-infinite end.

use crate::error::Checker;
use crate::model::layers::{Beam, FoundationProps, Layers, PadProps, SleeperProps};
use crate::model::mesh::MERGE_TOL;
use crate::params::{EndKind, TrackParams, ZoneParams};

/// One validated zone: its extent and every layer's values inside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    /// Its position in `track.zones` (the list is kept in increasing x).
    pub index: usize,
    /// Start \[m\].
    pub from: f64,
    /// End \[m\] (exclusive, except at the track end).
    pub to: f64,
    /// The layers inside it.
    pub layers: Layers,
}

/// The track's zones and its uniform layers, which hold outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct Zones {
    /// The uniform track's layers.
    pub base: Layers,
    /// The zones, in increasing x.
    pub list: Vec<Zone>,
    /// Track length \[m\].
    pub length: f64,
}

/// Which track end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// x = 0.
    Start,
    /// x = track length.
    End,
}

impl Zones {
    /// The index of the zone holding x \[m\] (a point within the mesh's merge tolerance,
    /// 1e-6 m, of a zone's start belongs to it; the track end belongs to a zone that ends
    /// there), if any.
    pub fn index_at(&self, x: f64) -> Option<usize> {
        self.list.iter().position(|z| {
            z.to > z.from
                && x >= z.from - MERGE_TOL
                && (x < z.to - MERGE_TOL || (z.to >= self.length && x <= self.length + MERGE_TOL))
        })
    }

    /// The layers at x \[m\]: a pad's, a node's.
    pub fn at(&self, x: f64) -> &Layers {
        self.index_at(x).map_or(&self.base, |i| &self.list[i].layers)
    }

    /// The layers of the element from `a` to `b` \[m\]: those at its midpoint.
    pub fn at_element(&self, a: f64, b: f64) -> &Layers {
        let mid = 0.5 * (a + b);
        self.list.iter().find(|z| mid >= z.from && mid < z.to).map_or(&self.base, |z| &z.layers)
    }

    /// The layers a semi-infinite end takes: those at its track end (at x = 0, and at
    /// x = length as the last element sees them).
    pub fn at_end(&self, end: End) -> &Layers {
        self.end_zone(end).map_or(&self.base, |z| &z.layers)
    }

    /// The zone at a track end, if any.
    pub fn end_zone(&self, end: End) -> Option<&Zone> {
        let mut held = self.list.iter().filter(|z| z.to > z.from);
        match end {
            End::Start => held.find(|z| z.from <= 0.0),
            End::End => held.find(|z| z.to >= self.length),
        }
    }

    /// The boundaries of the zones that hold something, inside the track, where the mesh puts
    /// nodes \[m\].
    pub fn boundaries(&self) -> Vec<f64> {
        let held = self.list.iter().filter(|z| z.to > z.from);
        held.flat_map(|z| [z.from, z.to]).filter(|&x| x > 0.0 && x < self.length).collect()
    }
}

/// The layers of zone `zp`: the base values, overridden by what the zone gives.
fn zone_layers(base: &Layers, zp: &ZoneParams) -> Layers {
    let beam = |b: Beam, o: &Option<crate::params::ZoneBeamParams>| match o {
        Some(o) => Beam { ei: o.bending_stiffness.unwrap_or(b.ei), m: o.mass_per_length.unwrap_or(b.m) },
        None => b,
    };
    Layers {
        rail: beam(base.rail, &zp.rail),
        slab: base.slab.map(|s| beam(s, &zp.slab)),
        pads: base.pads.map(|p| match &zp.pads {
            Some(o) => PadProps {
                stiffness: o.stiffness.unwrap_or(p.stiffness),
                damping: o.damping.unwrap_or(p.damping),
                spacing: p.spacing,
            },
            None => p,
        }),
        foundation: base.foundation.map(|f| match &zp.foundation {
            Some(o) => FoundationProps {
                stiffness: o.stiffness.unwrap_or(f.stiffness),
                damping: o.damping.unwrap_or(f.damping),
            },
            None => f,
        }),
        sleepers: base.sleepers.map(|s| match &zp.sleepers {
            Some(o) => {
                let b = o.ballast.clone().unwrap_or_default();
                SleeperProps {
                    mass: o.mass.unwrap_or(s.mass),
                    ballast_stiffness: b.stiffness.unwrap_or(s.ballast_stiffness),
                    ballast_damping: b.damping.unwrap_or(s.ballast_damping),
                }
            }
            None => s,
        }),
    }
}

/// Check one zone's values (each a finite number in its range) and that the layers it
/// overrides exist.
fn check_values(ck: &mut Checker, tp: &TrackParams, zp: &ZoneParams, p: &dyn Fn(&str) -> String) {
    let absent = |ck: &mut Checker, layer: &str| {
        ck.push(&p(layer), &format!("overrides track.{layer}, which the track does not have"), "set");
    };
    if let Some(o) = &zp.pads {
        if tp.pads.is_none() {
            absent(ck, "pads");
        }
        o.stiffness.inspect(|&v| ck.non_negative(&p("pads.stiffness"), v));
        o.damping.inspect(|&v| ck.non_negative(&p("pads.damping"), v));
    }
    if let Some(o) = &zp.foundation {
        if tp.foundation.is_none() {
            absent(ck, "foundation");
        }
        o.stiffness.inspect(|&v| ck.non_negative(&p("foundation.stiffness"), v));
        o.damping.inspect(|&v| ck.non_negative(&p("foundation.damping"), v));
    }
    for (name, o, exists) in [("rail", &zp.rail, true), ("slab", &zp.slab, tp.slab.is_some())] {
        if let Some(o) = o {
            if !exists {
                absent(ck, name);
            }
            o.bending_stiffness.inspect(|&v| ck.positive(&p(&format!("{name}.bending_stiffness")), v));
            o.mass_per_length.inspect(|&v| ck.positive(&p(&format!("{name}.mass_per_length")), v));
        }
    }
    if let Some(o) = &zp.sleepers {
        if tp.sleepers.is_none() {
            absent(ck, "sleepers");
        }
        o.mass.inspect(|&v| ck.positive(&p("sleepers.mass"), v));
        if let Some(b) = &o.ballast {
            b.stiffness.inspect(|&v| ck.non_negative(&p("sleepers.ballast.stiffness"), v));
            b.damping.inspect(|&v| ck.non_negative(&p("sleepers.ballast.damping"), v));
        }
    }
}

/// Check the extents: each zone on the track, none overlapping another (both named).
fn check_extents(ck: &mut Checker, tp: &TrackParams, path: &str) {
    let len = tp.length;
    for (i, z) in tp.zones.iter().enumerate() {
        if !(z.from.is_finite() && z.from >= 0.0 && z.from < len) {
            ck.push(&format!("{path}[{i}].from"), &format!("must lie on the track, in [0, {len}) m"), z.from);
        }
        if !(z.to.is_finite() && z.to <= len) {
            ck.push(&format!("{path}[{i}].to"), &format!("must lie on the track, at most {len} m"), z.to);
        } else if z.to < z.from {
            ck.push(&format!("{path}[{i}].to"), &format!("must not be less than from ({} m)", z.from), z.to);
        }
    }
    let mut order: Vec<usize> = (0..tp.zones.len()).filter(|&i| tp.zones[i].from.is_finite()).collect();
    order.sort_by(|&a, &b| tp.zones[a].from.total_cmp(&tp.zones[b].from));
    for w in order.windows(2) {
        let (a, b) = (&tp.zones[w[0]], &tp.zones[w[1]]);
        if a.to > b.from {
            ck.push(
                &format!("{path}[{}]", w[1]),
                &format!("overlaps {path}[{}] ([{}, {}) m): zones may not overlap", w[0], a.from, a.to),
                format!("[{}, {}) m", b.from, b.to),
            );
        }
    }
}

/// A semi-infinite end needs a support under its end elements: refuse a zone at a track end
/// whose pads, foundation or ballast there would have zero stiffness.
fn check_ends(ck: &mut Checker, tp: &TrackParams, zones: &Zones, path: &str) {
    if tp.ends.kind != EndKind::SemiInfinite {
        return;
    }
    for end in [End::Start, End::End] {
        let Some(z) = zones.end_zone(end) else { continue };
        let (i, l) = (z.index, &z.layers);
        let rail_k = tp.ends.rail.as_ref().and_then(|o| o.stiffness).is_some();
        let slab_k = tp.ends.slab.as_ref().and_then(|o| o.stiffness).is_some();
        let mut zero = |field: &str, v: f64| {
            if v <= 0.0 {
                ck.push(
                    &format!("{path}[{i}].{field}"),
                    "must be > 0 in a zone at a semi-infinite track end (it supports the end element; or set track.ends)",
                    v,
                );
            }
        };
        match (l.pads, l.sleepers, l.slab, l.foundation) {
            (Some(p), Some(s), _, _) if !rail_k => {
                zero("pads.stiffness", p.stiffness);
                zero("sleepers.ballast.stiffness", s.ballast_stiffness);
            }
            (Some(p), None, _, _) if !rail_k => zero("pads.stiffness", p.stiffness),
            (None, _, None, Some(f)) if !rail_k => zero("foundation.stiffness", f.stiffness),
            _ => {}
        }
        if let (Some(_), Some(f)) = (l.slab, l.foundation)
            && !slab_k
        {
            zero("foundation.stiffness", f.stiffness);
        }
    }
}

/// Validate `track.zones` (errors under `path`, e.g. `track.zones`) and build them over the
/// uniform `base` layers.
pub(crate) fn validate(tp: &TrackParams, base: Layers, path: &str, ck: &mut Checker) -> Zones {
    check_extents(ck, tp, path);
    for (i, zp) in tp.zones.iter().enumerate() {
        check_values(ck, tp, zp, &|f: &str| format!("{path}[{i}].{f}"));
    }
    let mut list: Vec<Zone> = tp
        .zones
        .iter()
        .enumerate()
        .map(|(index, zp)| Zone { index, from: zp.from, to: zp.to, layers: zone_layers(&base, zp) })
        .collect();
    list.sort_by(|a, b| a.from.total_cmp(&b.from));
    let zones = Zones { base, list, length: tp.length };
    check_ends(ck, tp, &zones, path);
    zones
}
