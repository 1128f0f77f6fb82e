//! Reference values for the reports: the paper's peak pressures and the field pressure–area
//! curves (for the log–log plot only: the paper's values are process pressures, 5–6× higher, of
//! the order of measured high-pressure zones).

/// The paper's peak average contact pressures: (indenter width B in m, pressure in MPa). At unit
/// thickness the contact area is B m². They imply roughly `p ∝ B^-0.56`.
pub const PAPER: [(f64, f64); 3] = [(1.0, 42.5), (0.6, 72.0), (0.2, 110.0)];

/// ISO 19906 local pressure–area curve `p = 7.40 A^-0.7`, MPa (A in m²).
pub fn iso19906(area: f64) -> f64 {
    7.40 * area.powf(-0.7)
}

/// Sanderson/Masterson-type pressure–area curve `p ≈ 8.1 A^-0.5`, MPa (A in m²).
pub fn masterson(area: f64) -> f64 {
    8.1 * area.powf(-0.5)
}

/// Least-squares exponent k of `y = c x^k` through the points with positive x and y; `None` with
/// fewer than two distinct x.
pub fn power_law_exponent(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Observed order of convergence from three meshes, coarse to fine: sizes `h` and values `f`.
/// Solves `(f0 − f1)/(f1 − f2) = (h0^p − h1^p)/(h1^p − h2^p)` for p (closed form for a constant
/// refinement ratio, bisection otherwise). `None` if the differences change sign (no monotone
/// convergence) or vanish.
pub fn observed_order(h: [f64; 3], f: [f64; 3]) -> Option<f64> {
    let (d01, d12) = (f[0] - f[1], f[1] - f[2]);
    if d01 == 0.0 || d12 == 0.0 || (d01 > 0.0) != (d12 > 0.0) {
        return None;
    }
    let target = d01 / d12;
    let ratio = |p: f64| (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p));
    let (r01, r12) = (h[0] / h[1], h[1] / h[2]);
    if (r01 - r12).abs() < 1e-9 * r01 {
        return Some(target.ln() / r01.ln());
    }
    let (mut lo, mut hi) = (1e-3, 10.0);
    if (ratio(lo) - target) * (ratio(hi) - target) > 0.0 {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (ratio(lo) - target) * (ratio(mid) - target) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Richardson extrapolation of the finest value `f2` from `f1` (coarser by ratio `r`) at order
/// `p`.
pub fn richardson(f1: f64, f2: f64, r: f64, p: f64) -> f64 {
    f2 + (f2 - f1) / (r.powf(p) - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f = 1 + h² sampled at h = 0.4, 0.2, 0.1 (ratio 2) and at 0.4, 0.25, 0.1 gives order 2.
    #[test]
    fn observed_order_of_a_quadratic_is_two() {
        let f = |h: f64| 1.0 + h * h;
        let p = observed_order([0.4, 0.2, 0.1], [f(0.4), f(0.2), f(0.1)]).unwrap();
        assert!((p - 2.0).abs() < 1e-9, "{p}");
        let p = observed_order([0.4, 0.25, 0.1], [f(0.4), f(0.25), f(0.1)]).unwrap();
        assert!((p - 2.0).abs() < 1e-6, "{p}");
        assert!((richardson(f(0.2), f(0.1), 2.0, 2.0) - 1.0).abs() < 1e-12);
    }

    /// The paper's three points imply p ∝ A^-0.56 or so (DESIGN.md).
    #[test]
    fn paper_exponent_is_about_minus_0_56() {
        let k = power_law_exponent(&PAPER).unwrap();
        assert!((k + 0.56).abs() < 0.05, "{k}");
    }
}
