use super::*;
use crate::params::ModelParams;
use crate::run::results::Value as Cell;
use crate::run::simulate::{RunOptions, simulate, simulate_with, simulate_with_history};
use serde_json::{Value, json};

fn report() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../studies/seed-report/model.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("report model")).expect("JSON")
}

/// The report's model with `edit` applied, cut to `steps` steps.
fn model(steps: usize, edit: impl FnOnce(&mut Value)) -> Model {
    let mut v = report();
    v["solver"]["time_step"] = json!(1e-4);
    edit(&mut v);
    ModelParams::from_json_value(&v).expect("parses").validate().expect("validates").with_steps_at_most(steps)
}

fn car() -> Value {
    json!({"length": 25.0, "front_overhang": 3.75, "bogie_spacing": 17.5, "body_mass": 40750.0,
           "body_pitch_inertia": 2.08e6, "secondary_stiffness": 5.3e5, "secondary_damping": 9.02e4,
           "bogie": {"mass": 3040.0, "pitch_inertia": 3930.0, "wheelbase": 2.5, "primary_stiffness": 1.18e6,
                     "primary_damping": 3.92e4, "wheel_mass": 1780.0}})
}

/// Two operators, each shared by several runs with different vehicles, speeds, convective
/// terms, outputs and step counts: (a) the report track at dt = 1e-4 s with average
/// acceleration: the report's sprung mass at 37 and (no convective terms) 55 m/s, a moving
/// mass with an extra history point, a moving force, a load of 1e13 N that the track cannot
/// carry (refused at the static start), and the sprung mass on a Hertzian contact spring over
/// a 0.2 mm cosine dip (the contact law and the rail irregularity act inside the per-run
/// coupling, not on the operator); (b) the track with pad damping (C in every
/// element, not only the end elements) with HHT-α (ρ∞ = 0.9): a two-car consist (8 wheels,
/// HHT-α by default) and a sprung mass with ρ∞ = 0.9 set.
fn models() -> Vec<Model> {
    let start = |v: &mut Value| v["train"]["start_position"] = json!(-1.0);
    let damped = |v: &mut Value| {
        v["track"]["pads"]["damping"] = json!(2e4);
        v["solver"]["spectral_radius"] = json!(0.9);
    };
    vec![
        model(600, start),
        model(450, |v| {
            start(v);
            v["train"]["speed"] = json!(55.0);
            v["solver"]["convective_terms"] = json!(false);
        }),
        model(700, |v| {
            start(v);
            v["train"]["speed"] = json!(30.0);
            v["train"]["vehicles"] = json!([{"type": "moving_mass", "mass": 2000.0}]);
            v["output"]["history_points"] = json!([20.0]);
        }),
        model(500, |v| {
            start(v);
            v["train"]["speed"] = json!(45.0);
            v["train"]["vehicles"] = json!([{"type": "moving_force", "load": 1e5}]);
        }),
        model(500, |v| v["train"]["vehicles"] = json!([{"type": "moving_force", "load": 1e13}])),
        model(600, |v| {
            start(v);
            v["train"]["speed"] = json!(50.0);
            v["train"]["contact"] = json!({"law": "hertz", "coefficient": 9.0e10});
            v["track"]["irregularity"] = json!({"kind": "cosine_dip", "depth": 2e-4, "length": 0.6, "centre": 1.0});
        }),
        model(400, |v| {
            damped(v);
            v["train"]["speed"] = json!(40.0);
            v["train"]["start_position"] = json!(60.0);
            v["train"]["vehicles"] = json!([{"type": "consist", "count": 2, "car": car()}]);
        }),
        model(650, |v| {
            damped(v);
            start(v);
            v["train"]["speed"] = json!(60.0);
        }),
    ]
}

/// Every result column, every per-wheel and per-vehicle column and every history sample of
/// an outcome as bits (an error as its message), for bitwise comparison.
fn bits(o: &Result<Outcome, SolverError>) -> Vec<(String, u64)> {
    let o = match o {
        Ok(o) => o,
        Err(e) => return vec![(e.to_string(), 0)],
    };
    let mut v: Vec<(String, u64)> = o
        .results
        .columns()
        .into_iter()
        .map(|c| {
            let b = match c.value {
                Cell::F64(x) => x.to_bits(),
                Cell::U64(n) => n,
                Cell::Bool(f) => f as u64,
            };
            (c.name.to_string(), b)
        })
        .collect();
    v.extend(o.results.extra_columns().into_iter().map(|(n, _, x)| (n, x.to_bits())));
    for (name, _, samples) in o.history.iter().flatten() {
        v.extend(samples.iter().enumerate().map(|(i, x)| (format!("{name}[{i}]"), x.to_bits())));
    }
    v
}

#[test]
fn operator_classes_are_exact() {
    let ms = models();
    let key: Vec<OperatorKey> = ms.iter().map(operator_key).collect();
    for i in 0..ms.len() {
        for j in 0..ms.len() {
            let same = (i < 6) == (j < 6);
            assert_eq!(same_operator(&ms[i], &ms[j]), same, "models {i} and {j}");
            assert_eq!(key[i] == key[j], same, "keys of models {i} and {j}");
        }
    }
    // One unit in the last place of the time step is another operator.
    let mut v = report();
    v["solver"]["time_step"] = json!(f64::from_bits(1e-4f64.to_bits() + 1));
    let m = ModelParams::from_json_value(&v).unwrap().validate().unwrap();
    assert!(!same_operator(&m, &ms[0]) && operator_key(&m) != key[0]);
}

/// A run's outcome is bit for bit the same alone (`simulate`), in a group of one, and in
/// groups of every shape: all runs together (two operators, split inside), in reverse order,
/// and three at a time in a rotated order (so each run meets different batch-mates, lanes
/// retire at different steps, and the failing run retires at the start).
#[test]
fn a_run_is_bit_identical_alone_and_in_any_group() {
    let ms = models();
    let alone: Vec<_> = ms.iter().map(|m| bits(&simulate_with_history(m))).collect();
    // The comparison has something to compare: the runs moved the track, the 1e13 N run failed.
    let peak =
        |o: &Result<Outcome, SolverError>| o.as_ref().map(|o| o.results.contact_force_max_whole_n).unwrap_or(0.0);
    assert!(simulate(&ms[6]).is_ok_and(|o| o.results.contact_force_max_whole_n > 1e4));
    assert!(alone[4][0].0.contains("does not carry the load"), "{:?}", alone[4][0]);
    let refs: Vec<&Model> = ms.iter().collect();
    let check = |order: &[usize], chunk: usize| {
        for group in order.chunks(chunk) {
            let members: Vec<&Model> = group.iter().map(|&i| refs[i]).collect();
            for (k, o) in run_group(&members, RunOptions::WITH_HISTORY).iter().enumerate() {
                let i = group[k];
                assert!(i == 4 || peak(o) > 1e4, "run {i}: {:?}", o.as_ref().err());
                assert_eq!(bits(o), alone[i], "run {i} in the group {group:?}");
            }
        }
    };
    let n = ms.len();
    check(&(0..n).collect::<Vec<_>>(), 1);
    check(&(0..n).collect::<Vec<_>>(), n);
    check(&(0..n).rev().collect::<Vec<_>>(), n);
    check(&(0..n).map(|i| (i + 2) % n).collect::<Vec<_>>(), 3);
}

/// Lanes against the reference path (the whole coupled system factored by sparse LU at every
/// step) for the HHT-α consist and the report's sprung mass, 300 steps each, run as one group
/// with their batch-mates: deflections and contact forces within 1e-9 of each history's
/// largest magnitude. The two paths differ only in the order of the floating-point
/// operations (tests/validation/fast_path.rs measures up to 4.4e-10 for the single-run fast
/// path, the lanes equal it bitwise). Body accelerations are recovered as ẍ = a₀x − h_a,
/// which cancels about eight digits (a₀x ≈ 1e7 m/s² against ẍ ≈ 0.1 m/s²): they are held to
/// 1e-6 of max(scale, 1 m/s²), as in fast_path.rs.
#[test]
fn lanes_agree_with_the_reference_path() {
    let ms: Vec<Model> = models().into_iter().map(|m| m.with_steps_at_most(300)).collect();
    let lanes = run_group(&ms.iter().collect::<Vec<_>>(), RunOptions::WITH_HISTORY);
    for i in [0, 6] {
        let a = lanes[i].as_ref().expect("runs").history.as_ref().expect("history");
        let b = simulate_with(&ms[i], RunOptions { history: true, path: SolvePath::Reference, ..Default::default() })
            .expect("runs")
            .history
            .expect("history");
        for ((name, _, x), (_, _, y)) in a.iter().zip(&b) {
            let accel = name.contains("acceleration");
            let mut scale = y.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
            if accel {
                scale = scale.max(1.0);
            }
            let worst = x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max) / scale;
            let tol = if accel { 1e-6 } else { 1e-9 };
            assert!(worst < tol, "run {i}: {name} differs by {worst:e} of its scale");
        }
    }
}

/// The automatic time step lies on the grid 2^(−k/16) s, so neighbouring speeds share it and
/// an operator. Above 37 m/s the report's rule is its pad-passing term L_spr/(80·V) =
/// 0.0075 m/V (pads 0.6 m apart; the element term h/(4V) with h = 0.15 m is 0.0375 m/V,
/// longer): 40 and 41 m/s give 1.875e-4 and 1.829e-4 s, both rounded down to
/// 2^(−199/16) = 1.8028e-4 s; 39 m/s (1.923e-4 s) to 2^(−198/16) = 1.8826e-4 s and 42 m/s
/// (1.786e-4 s) to 2^(−200/16) = 1.7263e-4 s. A given `solver.time_step` is used as given.
#[test]
fn the_automatic_time_step_is_on_the_grid_and_shared_by_neighbouring_speeds() {
    let at = |speed: f64| {
        let mut v = report();
        v["train"]["speed"] = json!(speed);
        ModelParams::from_json_value(&v).unwrap().validate().unwrap()
    };
    let (m39, m40, m41, m42) = (at(39.0), at(40.0), at(41.0), at(42.0));
    let grid = |k: f64| 2f64.powf(-k / 16.0);
    for (m, k, speed) in [(&m39, 198.0, 39.0), (&m40, 199.0, 40.0), (&m41, 199.0, 41.0), (&m42, 200.0, 42.0)] {
        let dt = m.solver().dt();
        assert!((dt / grid(k) - 1.0).abs() < 1e-15, "{speed} m/s: dt = {dt:e}, grid point {:e}", grid(k));
        assert!(dt <= 0.0075 / speed, "{speed} m/s: dt = {dt:e} above the rule");
    }
    assert!(same_operator(&m40, &m41) && operator_key(&m40) == operator_key(&m41));
    assert!(!same_operator(&m39, &m40) && !same_operator(&m41, &m42));
    let mut v = report();
    v["solver"]["time_step"] = json!(1.9e-4);
    assert_eq!(ModelParams::from_json_value(&v).unwrap().validate().unwrap().solver().dt(), 1.9e-4);
}

/// Lanes that fail in the same step are each reported as themselves, whatever their places:
/// two failing runs around a healthy one, and three among two healthy ones (a deep short dip
/// under the rigid law at 100 m/s: the contact force passes 1000 times the static load at
/// the same step in every copy). Each outcome is bit for bit the run's alone, and the healthy
/// runs finish.
#[test]
fn two_and_three_lanes_failing_in_one_step_are_each_their_own() {
    let ms = models();
    let failing = model(600, |v| {
        v["train"]["start_position"] = json!(-1.0);
        // At 120 m/s the 5 cm dip (at the depth bound) drives the rigid wheel's contact force
        // past 1000 times the static load at step 248 (measured with `trackdyn simulate`); at
        // 100 m/s it peaks at 860 times and the run ends ok.
        v["train"]["speed"] = json!(120.0);
        v["track"]["irregularity"] = json!({"kind": "cosine_dip", "depth": 0.05, "length": 0.05, "centre": 2.0});
    });
    let alone = simulate(&failing);
    let msg = alone.as_ref().err().map(ToString::to_string).unwrap_or_default();
    assert!(msg.contains("blew up") && !msg.contains("step 0 "), "the dip must fail the run mid-way: {msg}");
    assert!(same_operator(&failing, &ms[0]) && same_operator(&failing, &ms[3]));
    let groups: [Vec<&Model>; 2] =
        [vec![&failing, &ms[0], &failing], vec![&ms[0], &failing, &ms[3], &failing, &failing]];
    for group in groups {
        let out = run_group(&group, RunOptions::default());
        assert_eq!(out.len(), group.len());
        for (k, o) in out.iter().enumerate() {
            assert_eq!(bits(o), bits(&simulate(group[k])), "member {k} of a group of {}", group.len());
        }
        assert_eq!(out.iter().filter(|o| o.is_err()).count(), group.len() - if group.len() == 3 { 1 } else { 2 });
    }
}

/// What happened in a pool, in order: a run drawn from the source, or a run reported.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    Drawn(usize),
    Done(usize),
}

/// An outcome as bits ([`bits`]).
type Bits = Vec<(String, u64)>;

/// Run `order` (indices into `ms`) through one pool: each run's outcome as bits, by index,
/// and the pool's events.
fn pooled(ms: &[Model], order: &[usize], opts: PoolOptions) -> (Vec<Option<Bits>>, Vec<Event>) {
    let events = std::cell::RefCell::new(Vec::new());
    let mut out = vec![None; ms.len()];
    let mut source = order.iter().map(|&i| (i, &ms[i]));
    run_pool(
        opts,
        || {
            let next = source.next();
            if let Some((i, _)) = next {
                events.borrow_mut().push(Event::Drawn(i));
            }
            next
        },
        |i, o| {
            events.borrow_mut().push(Event::Done(i));
            assert!(out[i].replace(bits(&o)).is_none(), "run {i} reported twice");
        },
    );
    (out, events.into_inner())
}

/// Whether some run was drawn while another lane was in flight and after a lane that had
/// taken steps retired: a run entering a pool under way, at its own step 1, beside lanes at
/// a later step. `refused` fails at its static start (it never takes a step).
fn entered_mid_group(events: &[Event], refused: &[usize]) -> bool {
    (0..events.len()).any(|p| {
        let Event::Drawn(_) = events[p] else { return false };
        let before = &events[..p];
        let done: Vec<usize> =
            before.iter().filter_map(|e| if let Event::Done(i) = e { Some(*i) } else { None }).collect();
        let alive = before.iter().any(|e| matches!(e, Event::Drawn(i) if !done.contains(i)));
        alive && done.iter().any(|i| !refused.contains(i))
    })
}

/// Continuous batching: pools of 2 and 3 slots fed from a queue of each operator class
/// (in order, reversed and rotated), so that runs of different lengths retire at different
/// steps and the next run of the queue enters mid-group in the freed slot, at every SIMD level
/// this CPU runs. Every outcome (results and histories) is bit for bit the run's alone, and the
/// test checks that runs did enter mid-group.
#[test]
fn a_run_is_bit_identical_whatever_its_slot_entry_step_and_simd_level() {
    let ms = models();
    let alone: Vec<_> = ms.iter().map(|m| bits(&simulate_with_history(m))).collect();
    let classes: [Vec<usize>; 2] = [(0..6).collect(), vec![6, 7]];
    let mut mid = 0;
    for level in SimdLevel::available() {
        for width in [2, 3] {
            for class in &classes {
                let n = class.len();
                let orders = [
                    class.clone(),
                    class.iter().rev().copied().collect(),
                    (0..n).map(|k| class[(k + 2) % n]).collect(),
                ];
                for order in orders {
                    let opts = PoolOptions { history: true, simd: Some(level), ..PoolOptions::new(width) };
                    let (out, events) = pooled(&ms, &order, opts);
                    for &i in &order {
                        let got = out[i].as_ref().unwrap_or_else(|| panic!("run {i} not reported"));
                        assert_eq!(got, &alone[i], "run {i}, order {order:?}, {width} slots, {}", level.name());
                    }
                    mid += entered_mid_group(&events, &[4]) as usize;
                }
            }
        }
    }
    // Each level: width 2 and 3 over the six runs of the first class in three orders at least.
    assert!(mid >= 6 * SimdLevel::available().len(), "runs entered mid-group in only {mid} pools");
}

/// A run whose operator is not the pool's is run alone at once, with the pool's options (its
/// histories, the peaks it watches): its outcome is bit for bit that of the run alone with
/// those options, and so is each run of the pool's own operator beside it.
#[test]
fn a_run_of_another_operator_runs_alone_with_the_pools_options() {
    let ms = models();
    let watch = Watch { pad_force: false, ..Watch::ALL };
    let options = RunOptions { history: true, path: SolvePath::Fast, watch };
    let order = [0, 6, 1, 7, 2];
    let (out, _) = pooled(&ms, &order, PoolOptions { history: true, watch, ..PoolOptions::new(3) });
    for &i in &order {
        let alone = simulate_with(&ms[i], options);
        let o = alone.as_ref().expect("runs");
        assert!(o.history.is_some() && o.results.pad_force_max_n.is_nan(), "run {i}: the options hold");
        assert_eq!(out[i].as_ref().unwrap_or_else(|| panic!("run {i} not reported")), &bits(&alone), "run {i}");
    }
}

/// A pool asked for no slots has one: every run it is given is run, one at a time, bit for
/// bit as alone.
#[test]
fn a_pool_of_no_slots_runs_one_run_at_a_time() {
    let ms = models();
    let order = [0, 1, 3];
    let (out, events) = pooled(&ms, &order, PoolOptions::new(0));
    for &i in &order {
        assert_eq!(
            out[i].as_ref().unwrap_or_else(|| panic!("run {i} not reported")),
            &bits(&simulate(&ms[i])),
            "run {i}"
        );
    }
    let one_at_a_time = order.iter().flat_map(|&i| [Event::Drawn(i), Event::Done(i)]).collect::<Vec<_>>();
    assert_eq!(events, one_at_a_time);
}

/// Lanes failing at the same step, then the next runs of the queue taking their slots at
/// the following step, at every SIMD level: three failing runs (a deep short dip at 120 m/s,
/// failing at their own step 248) in a pool of three, followed by two healthy runs that
/// enter together; and a queue of two failing runs beside a healthy one, then failing and
/// healthy runs entering as slots free up (two fail at once, later ones fail alone beside
/// lanes at other steps). Every outcome is bit for bit the run's alone.
#[test]
fn runs_take_the_slots_of_lanes_failing_together_as_alone() {
    let mut ms = models();
    ms.push(model(600, |v| {
        v["train"]["start_position"] = json!(-1.0);
        v["train"]["speed"] = json!(120.0);
        v["track"]["irregularity"] = json!({"kind": "cosine_dip", "depth": 0.05, "length": 0.05, "centre": 2.0});
    }));
    let f = ms.len() - 1;
    let alone: Vec<_> = ms.iter().map(|m| bits(&simulate(m))).collect();
    assert!(alone[f][0].0.contains("blew up"), "{:?}", alone[f][0]);
    let queues = [vec![f, f, f, 0, 3], vec![f, 0, f, f, 3, f, f, 1]];
    for level in SimdLevel::available() {
        for queue in &queues {
            let events = std::cell::RefCell::new(Vec::new());
            let mut source = queue.iter().map(|&i| (i, &ms[i]));
            run_pool(
                PoolOptions { simd: Some(level), ..PoolOptions::new(3) },
                || source.next(),
                |i, o| {
                    events.borrow_mut().push(i);
                    assert_eq!(bits(&o), alone[i], "run {i} of {queue:?} at {}", level.name());
                },
            );
            let mut got = events.into_inner();
            let mut want = queue.clone();
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!(got, want, "every run reported once");
        }
    }
}

/// The steps a counting pool reports are the steps its runs took: each run that ends its
/// passage adds its own `solver.steps`, whatever pool it shared; a run refused at its static
/// start adds none.
#[test]
fn a_counting_pool_counts_the_steps_its_lanes_take() {
    let ms = models();
    let one_operator = [0, 1, 2, 3, 4];
    assert!(one_operator.iter().all(|&i| same_operator(&ms[0], &ms[i])));
    let steps = AtomicU64::new(0);
    let mut source = one_operator.iter().map(|&i| (i, &ms[i]));
    let mut ok = Vec::new();
    run_pool_counting(PoolOptions::new(3), || source.next(), |i, o| ok.push((i, o.is_ok())), &steps);
    ok.sort();
    assert_eq!(ok, [(0, true), (1, true), (2, true), (3, true), (4, false)]);
    let taken: usize = [0, 1, 2, 3].iter().map(|&i| ms[i].solver.steps).sum();
    assert_eq!(steps.load(Ordering::Relaxed), taken as u64);
}
