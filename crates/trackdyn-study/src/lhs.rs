//! Latin-hypercube sampling with a portable seeded generator.
//!
//! `num` samples of `d` parameters: each parameter's range is cut into `num` equal strata, a
//! random permutation assigns one stratum to each sample, and a uniform offset places the value
//! inside its stratum. The generator is the solver's SplitMix64 (Steele, Lea and Flood 2014,
//! `trackdyn_solver::rng`): integer arithmetic only, so a seed gives the same bits on any
//! machine. Draw order: for each parameter in turn, a Fisher–Yates shuffle of the strata, then one offset per sample.
//! Values are `start + t (stop - start)` (or the same on the logarithms with `log`), rounded to
//! 12 significant digits like every generated sweep value, which also hides any last-bit
//! difference between platforms' `ln`/`exp`.

use crate::error::{StudyError, invalid};
use crate::run::MAX_RUNS;
use crate::spec::LhsSpec;
use trackdyn_solver::rng::SplitMix64;

/// Check a Latin-hypercube node at `loc`; its number of runs.
pub fn check(l: &LhsSpec, loc: &str) -> Result<usize, StudyError> {
    if l.parameters.is_empty() {
        return Err(invalid(format!("{loc}.parameters"), "is empty"));
    }
    if l.num == 0 || l.num as usize > MAX_RUNS {
        return Err(invalid(format!("{loc}.num"), format!("must be from 1 to {MAX_RUNS}, got {}", l.num)));
    }
    for (i, p) in l.parameters.iter().enumerate() {
        let at = format!("{loc}.parameters[{i}]");
        if !(p.start.is_finite() && p.stop.is_finite() && p.start < p.stop) {
            return Err(invalid(
                at,
                format!("start and stop must be finite with start < stop, got {} and {}", p.start, p.stop),
            ));
        }
        if p.log && !(p.start > 0.0) {
            return Err(invalid(at, format!("a log range needs start > 0, got {}", p.start)));
        }
    }
    Ok(l.num as usize)
}

/// The samples of a checked node: one row per run, one value per parameter (unrounded).
pub fn sample(l: &LhsSpec) -> Vec<Vec<f64>> {
    let n = l.num as usize;
    let mut rng = SplitMix64::new(l.seed);
    let mut rows = vec![Vec::with_capacity(l.parameters.len()); n];
    for p in &l.parameters {
        let mut strata: Vec<u64> = (0..n as u64).collect();
        for i in (1..n).rev() {
            let j = rng.below(i as u64 + 1) as usize;
            strata.swap(i, j);
        }
        for (row, &s) in rows.iter_mut().zip(&strata) {
            let t = (s as f64 + rng.next_f64()) / n as f64;
            let x = if p.log {
                (p.start.ln() + t * (p.stop.ln() - p.start.ln())).exp()
            } else {
                p.start + t * (p.stop - p.start)
            };
            row.push(x);
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::LhsParameter;

    #[test]
    fn every_stratum_is_used_once_per_parameter() {
        let l = LhsSpec {
            parameters: vec![
                LhsParameter { parameter: "a".into(), start: 10.0, stop: 20.0, log: false },
                LhsParameter { parameter: "b".into(), start: 1e6, stop: 1e9, log: true },
            ],
            num: 50,
            seed: 7,
        };
        let rows = sample(&l);
        assert_eq!(rows.len(), 50);
        for (k, p) in l.parameters.iter().enumerate() {
            let mut seen = [false; 50];
            for r in &rows {
                let t = if p.log {
                    (r[k].ln() - p.start.ln()) / (p.stop.ln() - p.start.ln())
                } else {
                    (r[k] - p.start) / (p.stop - p.start)
                };
                assert!((0.0..1.0).contains(&t), "{t}");
                let s = (t * 50.0).floor() as usize;
                assert!(!seen[s], "stratum {s} of {} used twice", p.parameter);
                seen[s] = true;
            }
        }
        // Same seed, same samples; another seed, others.
        assert_eq!(sample(&l), rows);
        assert_ne!(sample(&LhsSpec { seed: 8, ..l.clone() }), rows);
    }
}
