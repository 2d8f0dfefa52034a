//! Per-step cost of the fast and the reference path, and its scaling with track length and
//! wheel count (run by `scripts/bench.sh`, which prints the table).
//!
//! `cargo run --release -p trackdyn-solver --example bench -- MODEL.json [REPEATS]`
#![allow(missing_docs, clippy::print_stdout)]

use serde_json::{Value, json};
use std::time::Instant;
use trackdyn_solver::{Model, ModelParams, RunOptions, SolvePath, simulate_with};

fn build(v: &Value) -> Model {
    ModelParams::from_json_value(v).expect("model parses").validate().expect("model validates")
}

/// Wall time of a run of `steps` steps [s].
fn wall(m: &Model, path: SolvePath, steps: usize) -> f64 {
    let m = m.with_steps_at_most(steps);
    let t0 = Instant::now();
    simulate_with(&m, RunOptions { history: false, path, ..Default::default() }).expect("run");
    t0.elapsed().as_secs_f64()
}

/// Median over `repeats` of the cost per time step [µs]: the difference of a run of `steps`
/// and one of `steps / 2` steps, so that the set-up (factorisation, static start, the
/// influence line for R_s) cancels out.
fn per_step(m: &Model, path: SolvePath, steps: usize, repeats: usize) -> f64 {
    let steps = steps.min(m.solver().steps()).max(2);
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| (wall(m, path, steps) - wall(m, path, steps / 2)) / (steps - steps / 2) as f64 * 1e6)
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = args.get(1).map_or("studies/seed-report/model.json", String::as_str);
    let repeats: usize = args.get(2).map_or(5, |s| s.parse().expect("REPEATS is a number"));
    let base: Value = serde_json::from_str(&std::fs::read_to_string(file).expect("model file")).expect("JSON");
    let m = build(&base);
    println!("| case | DOF | wheels | steps | fast µs/step | reference µs/step |");
    println!("|---|---|---|---|---|---|");
    let fast = per_step(&m, SolvePath::Fast, usize::MAX, repeats);
    let refr = per_step(&m, SolvePath::Reference, 300, 3);
    println!(
        "| report model, 37 m/s (whole run) | {} | {} | {} | {fast:.2} | {refr:.0} (300 steps) |",
        m.track().ndof(),
        m.train().system().nw,
        m.solver().steps()
    );
    for len in [80.0, 320.0, 1280.0] {
        let mut v = base.clone();
        v["track"]["length"] = json!(len);
        let m = build(&v);
        let f = per_step(&m, SolvePath::Fast, 4000, repeats);
        println!("| length {len} m | {} | {} | 4000 | {f:.2} | |", m.track().ndof(), m.train().system().nw);
    }
    for nw in [1usize, 4, 32] {
        let mut v = base.clone();
        v["track"]["length"] = json!(320.0);
        let proto = v["train"]["vehicles"][0].clone();
        let vehicles: Vec<Value> = (0..nw)
            .map(|i| {
                let mut p = proto.clone();
                p["offset"] = json!(2.5 * i as f64);
                p
            })
            .collect();
        v["train"]["vehicles"] = json!(vehicles);
        v["train"]["start_position"] = json!(2.5 * nw as f64);
        let m = build(&v);
        let f = per_step(&m, SolvePath::Fast, 4000, repeats);
        println!("| 320 m, {nw} wheels 2.5 m apart | {} | {nw} | 4000 | {f:.2} | |", m.track().ndof());
    }
}
