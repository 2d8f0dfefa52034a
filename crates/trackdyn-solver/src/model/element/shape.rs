//! Hermite cubic shape functions of the Euler–Bernoulli beam element.
//!
//! With ξ = s/h ∈ [0, 1] along an element of length h, the deflection inside the element is
//! w(s) = N(s)·(w₁, θ₁, w₂, θ₂). [`hermite`] returns N and its first and second derivatives
//! with respect to s, which the moving contact needs for its convective terms.

/// Shape function row N and its derivatives N′ [1/m] and N″ [1/m²] at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeRow {
    /// N: deflection per unit nodal DOF [-, m/rad].
    pub n: [f64; 4],
    /// dN/ds.
    pub dn: [f64; 4],
    /// d²N/ds².
    pub ddn: [f64; 4],
}

impl ShapeRow {
    /// Dot product with a 4-vector of element DOFs.
    pub fn dot(row: &[f64; 4], u: &[f64; 4]) -> f64 {
        row[0] * u[0] + row[1] * u[1] + row[2] * u[2] + row[3] * u[3]
    }
}

/// Hermite cubic shape functions at local coordinate `s` \[m\] in an element of length `h` \[m\].
pub fn hermite(s: f64, h: f64) -> ShapeRow {
    let x = s / h;
    let x2 = x * x;
    let x3 = x2 * x;
    ShapeRow {
        n: [1.0 - 3.0 * x2 + 2.0 * x3, h * (x - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)],
        dn: [(-6.0 * x + 6.0 * x2) / h, 1.0 - 4.0 * x + 3.0 * x2, (6.0 * x - 6.0 * x2) / h, 3.0 * x2 - 2.0 * x],
        ddn: [(-6.0 + 12.0 * x) / (h * h), (-4.0 + 6.0 * x) / h, (6.0 - 12.0 * x) / (h * h), (6.0 * x - 2.0) / h],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_interpolates_nodal_values_and_slopes() {
        let h = 0.15;
        let a = hermite(0.0, h);
        let b = hermite(h, h);
        assert_eq!(a.n, [1.0, 0.0, 0.0, 0.0]);
        assert!((b.n[2] - 1.0).abs() < 1e-15 && b.n[0].abs() < 1e-15);
        assert!((a.dn[1] - 1.0).abs() < 1e-15 && (b.dn[3] - 1.0).abs() < 1e-15);
        // A cubic w = s³ is reproduced exactly: w₁ = 0, θ₁ = 0, w₂ = h³, θ₂ = 3h².
        let u = [0.0, 0.0, h * h * h, 3.0 * h * h];
        let s = 0.37 * h;
        let r = hermite(s, h);
        assert!((ShapeRow::dot(&r.n, &u) - s * s * s).abs() < 1e-15);
        assert!((ShapeRow::dot(&r.dn, &u) - 3.0 * s * s).abs() < 1e-14);
        assert!((ShapeRow::dot(&r.ddn, &u) - 6.0 * s).abs() < 1e-12);
    }

    /// Any cubic w = c₀ + c₁s + c₂s² + c₃s³ is reproduced with its slope and curvature from
    /// its four nodal values, every one of them nonzero (so each term of the interpolation
    /// counts), at points across the element. The tolerances are a few ulps of the
    /// magnitudes involved (w, w′ and w″ of order 1, 1/m and 10/m² on a 0.6 m element).
    #[test]
    fn hermite_reproduces_a_general_cubic() {
        let (h, c) = (0.6, [0.7, -1.3, 2.9, -1.1]);
        let w = |s: f64| c[0] + c[1] * s + c[2] * s * s + c[3] * s * s * s;
        let dw = |s: f64| c[1] + 2.0 * c[2] * s + 3.0 * c[3] * s * s;
        let ddw = |s: f64| 2.0 * c[2] + 6.0 * c[3] * s;
        let u = [w(0.0), dw(0.0), w(h), dw(h)];
        assert!(u.iter().all(|&v| v.abs() > 0.1), "every nodal value counts: {u:?}");
        for k in 0..=8 {
            let s = h * k as f64 / 8.0;
            let r = hermite(s, h);
            assert!((ShapeRow::dot(&r.n, &u) - w(s)).abs() < 1e-14, "w at s = {s}");
            assert!((ShapeRow::dot(&r.dn, &u) - dw(s)).abs() < 1e-13, "w' at s = {s}");
            assert!((ShapeRow::dot(&r.ddn, &u) - ddw(s)).abs() < 1e-12, "w'' at s = {s}");
        }
    }
}
