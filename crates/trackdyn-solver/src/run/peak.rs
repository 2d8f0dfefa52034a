//! Running maxima of the quantities an envelope watches over many places at every step (the
//! pads, slab nodes and foundation nodes of the evaluation window, of each zone): the largest
//! over the places of a step folded into the largest so far, on four dependency chains.

/// A running maximum (NaN when nothing was pushed).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Peak {
    max: f64,
}

impl Default for Peak {
    fn default() -> Self {
        Peak { max: f64::NEG_INFINITY }
    }
}

impl Peak {
    /// Fold in `value(x)` of every x of `items`: four running maxima over the items taken in
    /// turn, held in registers and combined at the end, instead of one chain of `f64::max` (m = m.max(v) per item)
    /// (whose latency bounds the loop) through memory. `f64::max` returns one of its operands
    /// and ignores NaNs, so the result is the same value, bit for bit, as pushing the items
    /// one by one, unless the largest is a zero held with both signs (then its sign may
    /// differ; a passage's maxima are of loaded pads and nodes, never zero).
    pub fn push_all<T>(&mut self, items: &[T], value: impl Fn(&T) -> f64) {
        let mut acc = [self.max, f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        let mut quads = items.chunks_exact(4);
        for q in &mut quads {
            for k in 0..4 {
                acc[k] = acc[k].max(value(&q[k]));
            }
        }
        for x in quads.remainder() {
            acc[0] = acc[0].max(value(x));
        }
        self.max = acc[0].max(acc[1]).max(acc[2].max(acc[3]));
    }

    /// The maximum, NaN when nothing (but NaNs) was pushed.
    pub fn max_or_nan(&self) -> f64 {
        if self.max.is_finite() { self.max } else { f64::NAN }
    }
}

#[cfg(test)]
mod tests {
    use super::Peak;

    /// `push_all` against one chain of `f64::max` over the same values, bit for bit: lengths 0
    /// to 9 (every remainder), the largest in each position, NaNs among the values, all NaN.
    #[test]
    fn push_all_is_pushing_one_by_one() {
        for n in 0..10 {
            for at in 0..n.max(1) {
                let mut v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() - 2.0).collect();
                if n > 0 {
                    v[at] = 5.0 + at as f64;
                }
                if n > 2 {
                    v[(at + 1) % n] = f64::NAN;
                }
                let chain = v.iter().fold(-1.5_f64, |m, &x| m.max(x));
                let mut b = Peak { max: -1.5 };
                b.push_all(&v, |&x| x);
                assert_eq!(chain.to_bits(), b.max.to_bits(), "n {n}, largest at {at}");
                let want = if n > 0 { 5.0 + at as f64 } else { -1.5 };
                assert_eq!(b.max_or_nan(), want);
            }
        }
        let mut p = Peak::default();
        p.push_all(&[f64::NAN; 5], |&x| x);
        assert!(p.max_or_nan().is_nan());
        // The maximum so far wins over a step's smaller values.
        p.push_all(&[9.0], |&x| x);
        p.push_all(&[1.0, 2.0, 3.0, 4.0, 5.0], |&x| x);
        assert_eq!(p.max_or_nan(), 9.0);
    }
}
