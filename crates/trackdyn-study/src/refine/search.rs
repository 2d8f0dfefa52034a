//! The one-dimensional peak search of refinement, on sampled points `(x, y)` sorted by `x`:
//! pure functions, used by the refinement driver to place new runs and by the summary to
//! report the peaks a study located.
//!
//! An interior local extremum is a point whose value beats its left neighbour's and is not
//! beaten by its right neighbour's; its bracket `a < b < c` is the best point `b` and its
//! neighbours. The next `x` inside a bracket is the vertex of the parabola through the three
//! points; where that lands closer than `tolerance / 2` to `b`, the point `tolerance / 2`
//! beyond `b` on the wider side (which confirms `b` or replaces it); where it lands that close
//! to `a` or `c`, the golden-section point of the wider side (at least `tolerance / 2` from
//! `b`). It is rounded to a multiple of `tolerance / 10` and to 12 significant digits. An
//! extremum is located when `c - a <= tolerance`: it then lies within
//! `max(b - a, c - b) <= tolerance` of the best point `b`. Only IEEE arithmetic is used, so
//! the same points give the same bits on any machine.

use crate::decimal::clean;

/// 1 - 1/φ, the golden-section fraction.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A located (or partly located) extremum of sampled points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Maximum (true) or minimum.
    pub max: bool,
    /// Index, in the sorted points, of the best point `b`.
    pub at: usize,
    /// `x` of the best point.
    pub location: f64,
    /// Its value.
    pub height: f64,
    /// The extremum lies within `location ± half_width` (the farther of the neighbours).
    pub half_width: f64,
    /// Bracket width `c - a`.
    pub bracket: f64,
}

/// The interior local extrema of `points` (sorted by x, finite): index `i` with a value that
/// beats `i - 1` and is not beaten by `i + 1`; for `top`, only the `top` most extreme of them
/// (ties: the lower x), returned in x order.
pub fn extrema(points: &[(f64, f64)], max: bool, top: Option<u64>) -> Vec<Peak> {
    let s = |i: usize| if max { points[i].1 } else { -points[i].1 };
    let mut found: Vec<usize> =
        (1..points.len().saturating_sub(1)).filter(|&i| s(i) > s(i - 1) && s(i) >= s(i + 1)).collect();
    if let Some(t) = top {
        found.sort_by(|&i, &j| s(j).total_cmp(&s(i)).then(i.cmp(&j)));
        found.truncate(t as usize);
        found.sort_unstable();
    }
    found
        .into_iter()
        .map(|i| {
            let (a, b, c) = (points[i - 1].0, points[i].0, points[i + 1].0);
            Peak { max, at: i, location: b, height: points[i].1, half_width: (b - a).max(c - b), bracket: c - a }
        })
        .collect()
}

/// Is the bracket no wider than `tol` (with room for the rounding of the values)?
pub fn located(p: &Peak, tol: f64) -> bool {
    p.bracket <= tol * (1.0 + 1e-9)
}

/// The next `x` inside the bracket of the extremum at `i` of `points` (see the module doc).
pub fn next_x(points: &[(f64, f64)], i: usize, max: bool, tol: f64) -> f64 {
    let sg = if max { 1.0 } else { -1.0 };
    let (x1, y1) = (points[i - 1].0, sg * points[i - 1].1);
    let (x2, y2) = (points[i].0, sg * points[i].1);
    let (x3, y3) = (points[i + 1].0, sg * points[i + 1].1);
    let (l, r) = (x2 - x1, x3 - x2);
    let h = tol / 2.0;
    let wide_right = r >= l;
    let golden = if wide_right { x2 + GOLDEN * r } else { x2 - GOLDEN * l };
    // y2 > y1 and y2 >= y3 with l, r > 0 make the denominator positive: a concave parabola
    // whose vertex lies in [x1, x3].
    let den = l * (y2 - y3) + r * (y2 - y1);
    let mut u = x2 - 0.5 * (l * l * (y2 - y3) - r * r * (y2 - y1)) / den;
    let near = |u: f64, x: f64| (u - x).abs() < h;
    let beside_b = if wide_right { x2 + h } else { x2 - h };
    if near(u, x2) {
        // The parabola says `b` is the extremum: a run `tolerance / 2` beyond it on the wider
        // side confirms it (or moves the best run there).
        u = beside_b;
    } else if !u.is_finite() || near(u, x1) || near(u, x3) {
        u = if near(golden, x2) { beside_b } else { golden };
    }
    let q = tol / 10.0;
    clean((u / q).round() * q)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Refine `f` sampled at `xs` the way the driver's `propose` does for one group and one column:
    /// the located extrema and the number of added points.
    fn refine_fn(f: impl Fn(f64) -> f64, xs: &[f64], max: bool, tol: f64, budget: usize) -> (Vec<Peak>, usize) {
        let mut pts: Vec<(f64, f64)> = xs.iter().map(|&x| (x, f(x))).collect();
        let mut added = 0;
        loop {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut next: Vec<f64> = extrema(&pts, max, None)
                .iter()
                .filter(|p| !located(p, tol))
                .map(|p| next_x(&pts, p.at, max, tol))
                .collect();
            next.dedup();
            next.truncate(budget - added);
            if next.is_empty() {
                return (extrema(&pts, max, None), added);
            }
            added += next.len();
            pts.extend(next.into_iter().map(|x| (x, f(x))));
        }
    }

    fn grid5() -> Vec<f64> {
        (0..29).map(|i| 10.0 + 5.0 * i as f64).collect()
    }

    #[test]
    fn sharp_and_broad_peaks_are_located_within_the_tolerance() {
        // Lorentzian resonances of half-width g at x0 on a 5-unit grid: the maximum is at x0
        // exactly, so the located peak must be within `tol` of it and its height within the
        // drop of a Lorentzian `tol` off its centre (1 - 1/(1 + (tol/g)^2)).
        let tol = 0.05;
        for &x0 in &[33.1, 35.02, 36.3, 37.77, 38.9] {
            for &g in &[0.3, 1.0, 3.0] {
                let f = |x: f64| 1.0 / (1.0 + ((x - x0) / g).powi(2));
                let (peaks, added) = refine_fn(f, &grid5(), true, tol, 40);
                assert_eq!(peaks.len(), 1, "x0 {x0} g {g}: {peaks:?}");
                let p = peaks[0];
                assert!(located(&p, tol), "x0 {x0} g {g}: {p:?} after {added} runs");
                assert!((p.location - x0).abs() <= p.half_width && p.half_width <= tol, "x0 {x0} g {g}: {p:?}");
                let drop = 1.0 - 1.0 / (1.0 + (tol / g).powi(2));
                assert!(1.0 - p.height <= drop, "x0 {x0} g {g}: {p:?}");
                // Halving both sides of the 10-unit bracket down to 0.05 would take ~2 x 8 runs;
                // the parabolic steps must do better than 12.
                assert!(added <= 12, "x0 {x0} g {g}: {added} runs");
            }
        }
    }

    #[test]
    fn minima_and_the_budget() {
        let f = |x: f64| (x - 61.37).powi(2) / 100.0 - 3.0;
        let (peaks, added) = refine_fn(f, &grid5(), false, 0.1, 40);
        assert_eq!(peaks.len(), 1);
        assert!((peaks[0].location - 61.37).abs() <= 0.1 && located(&peaks[0], 0.1), "{peaks:?} {added}");
        // A parabola: the vertex step lands on it at once, then one run on each side closes
        // the bracket.
        assert!(added <= 3, "{added}");
        let (_, added) = refine_fn(f, &grid5(), false, 0.1, 2);
        assert_eq!(added, 2);
        // No interior extremum (monotone): nothing to refine.
        let (peaks, added) = refine_fn(|x| x, &grid5(), true, 0.1, 40);
        assert!(peaks.is_empty() && added == 0);
    }

    #[test]
    fn top_keeps_the_most_extreme() {
        let pts: Vec<(f64, f64)> =
            [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 5.0), (4.0, 0.0), (5.0, 3.0), (6.0, 0.0)].to_vec();
        let all: Vec<f64> = extrema(&pts, true, None).iter().map(|p| p.location).collect();
        assert_eq!(all, vec![1.0, 3.0, 5.0]);
        let top: Vec<f64> = extrema(&pts, true, Some(2)).iter().map(|p| p.location).collect();
        assert_eq!(top, vec![3.0, 5.0]);
        let minima: Vec<f64> = extrema(&pts, false, None).iter().map(|p| p.location).collect();
        assert_eq!(minima, vec![2.0, 4.0]);
    }
}
