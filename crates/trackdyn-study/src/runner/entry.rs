//! What the runner knows of a run before running it ([`Entry`]: its cost, its track
//! operator's key, its steps and its train's terms), and the lane groups that the runner's
//! queues and the plan's estimate form from them.

use std::panic::AssertUnwindSafe;

use trackdyn_solver::run::batch::{self, OperatorKey};

use crate::run::Run;

/// Estimated cost of a run [steps × DOFs]: its model is validated (a small part of a run); 0
/// for one that does not validate (it fails at once).
pub fn cost(run: &Run) -> f64 {
    plan_entry(run).cost
}

/// What the runner knows of a run before running it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Entry {
    /// Its cost ([`cost`]).
    pub(crate) cost: f64,
    /// The key of its track operator (`None` if it does not validate).
    pub(crate) key: Option<OperatorKey>,
    /// Its time steps (0 if it does not validate).
    pub(crate) steps: u64,
    /// Its wheels that carry a mass (each coupled to the track at every step).
    pub(crate) wheels: u32,
    /// Its wheels on a contact spring (their contact law solved by Newton's method).
    pub(crate) springs: u32,
    /// Its moving forces (wheels without a mass: HSLM axles, the report's moving force).
    pub(crate) forces: u32,
}

pub(crate) fn plan_entry(run: &Run) -> Entry {
    std::panic::catch_unwind(AssertUnwindSafe(|| {
        let model = run.params.validate().ok()?;
        let steps = model.solver().steps();
        let cost = steps as f64 * model.track().ndof() as f64;
        let sys = model.train().system();
        let count = |f: &dyn Fn(usize) -> bool| (0..sys.nw).filter(|&j| f(j)).count() as u32;
        let wheels = count(&|j| sys.wheel_mass(j) > 0.0);
        let springs = count(&|j| sys.contact_body[j].is_some());
        let key = Some(batch::operator_key(&model));
        Some(Entry { cost, key, steps: steps as u64, wheels, springs, forces: sys.nw as u32 - wheels })
    }))
    .ok()
    .flatten()
    .unwrap_or(Entry { cost: 0.0, key: None, steps: 0, wheels: 0, springs: 0, forces: 0 })
}

/// Split `entries` (cost, operator key; one per pending run) into groups of at most `width`
/// runs with the same key: walking the runs longest first, each joins the open group of its
/// key, or opens one when there is none or it is full. The groups come out in the order of
/// their longest runs; a run without a key is a group of its own.
pub(crate) fn plan_groups(entries: &[(f64, Option<OperatorKey>)], width: usize) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..entries.len()).collect();
    order.sort_by(|&a, &b| entries[b].0.total_cmp(&entries[a].0));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut open: std::collections::HashMap<OperatorKey, usize> = std::collections::HashMap::new();
    for k in order {
        let Some(key) = entries[k].1 else {
            groups.push(vec![k]);
            continue;
        };
        match open.get(&key) {
            Some(&g) if groups[g].len() < width => groups[g].push(k),
            _ => {
                open.insert(key, groups.len());
                groups.push(vec![k]);
            }
        }
    }
    groups
}
