//! Latin-hypercube sampling with a portable seeded generator.
//!
//! `num` samples of `d` parameters: each parameter's range is cut into `num` equal strata, a
//! random permutation assigns one stratum to each sample, and a uniform offset places the value
//! inside its stratum. The generator is SplitMix64 (Steele, Lea and Flood 2014), written out
//! here: integer arithmetic only, so a seed gives the same bits on any machine. Draw order: for
//! each parameter in turn, a Fisher–Yates shuffle of the strata, then one offset per sample.
//! Values are `start + t (stop - start)` (or the same on the logarithms with `log`), rounded to
//! 12 significant digits like every generated sweep value, which also hides any last-bit
//! difference between platforms' `ln`/`exp`.

use crate::spec::LhsSpec;
use crate::sweep::{MAX_RUNS, StudyError, invalid_at};

/// The SplitMix64 generator.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1), from the top 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// An integer in `0..n` (n >= 1), by Lemire's multiply-shift (bias below 2^-40 for the
    /// sizes a study allows).
    pub fn below(&mut self, n: u64) -> u64 {
        ((u128::from(self.next_u64()) * u128::from(n)) >> 64) as u64
    }
}

/// Check a Latin-hypercube node at `loc`; its number of runs.
pub fn check(l: &LhsSpec, loc: &str) -> Result<usize, StudyError> {
    if l.parameters.is_empty() {
        return Err(invalid_at(format!("{loc}.parameters"), "is empty"));
    }
    if l.num == 0 || l.num as usize > MAX_RUNS {
        return Err(invalid_at(format!("{loc}.num"), format!("must be from 1 to {MAX_RUNS}, got {}", l.num)));
    }
    for (i, p) in l.parameters.iter().enumerate() {
        let at = format!("{loc}.parameters[{i}]");
        if !(p.start.is_finite() && p.stop.is_finite() && p.start < p.stop) {
            return Err(invalid_at(
                at,
                format!("start and stop must be finite with start < stop, got {} and {}", p.start, p.stop),
            ));
        }
        if p.log && !(p.start > 0.0) {
            return Err(invalid_at(at, format!("a log range needs start > 0, got {}", p.start)));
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
            let t = (s as f64 + rng.unit()) / n as f64;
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
    fn splitmix64_matches_the_reference_sequence() {
        // First outputs for seed 0 of the reference C implementation (Vigna's splitmix64.c),
        // as published with it and in many ports.
        let mut g = SplitMix64::new(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(g.next_u64(), 0x06C4_5D18_8009_454F);
    }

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
