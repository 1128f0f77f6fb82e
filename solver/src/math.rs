//! The one place that names nalgebra types. Everything else uses these aliases.

/// Floating-point type of the solver.
pub type Real = f64;
/// A 2D vector (positions, velocities, forces), in metres or the quantity's SI unit.
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2×2 matrix (deformation gradients, stresses, second moments).
pub type Mat2 = nalgebra::Matrix2<Real>;

/// Builds a vector from its components.
#[inline(always)]
pub fn vec2(x: Real, y: Real) -> Vec2 {
    Vec2::new(x, y)
}

/// Builds a matrix from its rows.
#[inline(always)]
pub fn mat2(a11: Real, a12: Real, a21: Real, a22: Real) -> Mat2 {
    Mat2::new(a11, a12, a21, a22)
}

/// 2D cross product `a × b` (the z component).
#[inline(always)]
pub fn cross(a: &Vec2, b: &Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// The vector `a` turned by +90°.
#[inline(always)]
pub fn perp(a: &Vec2) -> Vec2 {
    Vec2::new(-a.y, a.x)
}

/// Rotation matrix by angle `theta` (radians, counter-clockwise).
#[inline(always)]
pub fn rotation(theta: Real) -> Mat2 {
    let (s, c) = theta.sin_cos();
    Mat2::new(c, -s, s, c)
}

/// Outer product `a bᵀ`.
#[inline(always)]
pub fn outer(a: &Vec2, b: &Vec2) -> Mat2 {
    Mat2::new(a.x * b.x, a.x * b.y, a.y * b.x, a.y * b.y)
}

/// Double contraction `A : B = Σ A_ij B_ij`.
#[inline(always)]
pub fn ddot(a: &Mat2, b: &Mat2) -> Real {
    a.m11 * b.m11 + a.m12 * b.m12 + a.m21 * b.m21 + a.m22 * b.m22
}

/// Polar decomposition `F = R U` of a 2×2 matrix with positive determinant, in closed form.
///
/// Returns the rotation `R` as `(cos θ, sin θ)` and the symmetric stretch `U = Rᵀ F`.
/// In 2D the rotation angle is `atan2(F21 − F12, F11 + F22)`, so no iteration is needed.
/// For `det F ≤ 0` the result is still a rotation, but `U` is then not positive definite; callers
/// detect inversion from the determinant.
#[inline(always)]
pub fn polar(f: &Mat2) -> (Real, Real, Mat2) {
    let a = f.m11 + f.m22;
    let b = f.m21 - f.m12;
    // sqrt of the sum of squares, not hypot: hypot's overflow care costs more than the whole
    // rest of the decomposition, and |F| is of order 1 here.
    let r = (a * a + b * b).sqrt();
    let (c, s) = if r > 0.0 { (a / r, b / r) } else { (1.0, 0.0) };
    // U = Rᵀ F, symmetrised against round-off.
    let u11 = c * f.m11 + s * f.m21;
    let u22 = -s * f.m12 + c * f.m22;
    let u12 = 0.5 * ((c * f.m12 + s * f.m22) + (-s * f.m11 + c * f.m21));
    (c, s, Mat2::new(u11, u12, u12, u22))
}

/// A symmetric positive-definite stretch `U` in the form the logarithmic strain needs: its
/// eigenvalues and axes, and the factor `β = (ln λ₁ − ln λ₂)/(λ₁ − λ₂)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogStretch {
    /// Eigenvalues `λ₁ ≥ λ₂` of `U`.
    pub lambda: [Real; 2],
    /// `(cos 2θ, sin 2θ)` of the first eigenvector's angle θ.
    pub axes: (Real, Real),
    /// `(ln λ₁ − ln λ₂)/(λ₁ − λ₂)`, and `1/λ` where the eigenvalues coincide.
    pub beta: Real,
}

/// The logarithmic (Hencky) strain `ln U` of a symmetric stretch `U`, with what
/// [`LogStretch::biot`] needs to turn a stress conjugate to `ln U` into the one conjugate to `U`.
///
/// `ln U = ½ ln(det U) I + β (U − ½ tr U I)`: two logarithms and no trigonometry. Unlike
/// `U − I`, its trace is `ln det U`, so an isochoric deformation has no volumetric strain at any
/// size; the Biot strain `U − I` of a simple shear γ has trace ≈ γ²/4, which a plastic flow that
/// conserves volume turns into spurious elastic compaction. A non-positive eigenvalue (an inverted
/// element, which the step reports as degenerate) is floored at `1e-12` so the strain stays finite.
#[inline(always)]
pub fn log_strain(u: &Mat2) -> (Mat2, LogStretch) {
    const FLOOR: Real = 1e-12;
    let m = 0.5 * (u.m11 + u.m22);
    let dx = 0.5 * (u.m11 - u.m22);
    let off = 0.5 * (u.m12 + u.m21);
    let r = (dx * dx + off * off).sqrt();
    let l1 = (m + r).max(FLOOR);
    let l2 = (m - r).max(FLOOR);
    let (axes, beta) = if r > 1e-12 * m.abs() {
        // β = ln(1 + x)/(x λ₂) with x = (λ₁ − λ₂)/λ₂: accurate as the eigenvalues approach
        // each other.
        ((dx / r, off / r), ln_1p_over_x((l1 - l2) / l2) / l2)
    } else {
        ((1.0, 0.0), 1.0 / l1)
    };
    let det_minus_one = l1 * l2 - 1.0;
    let alpha = 0.5 * det_minus_one * ln_1p_over_x(det_minus_one);
    let eps = Mat2::new(alpha + beta * dx, beta * off, beta * off, alpha - beta * dx);
    (
        eps,
        LogStretch {
            lambda: [l1, l2],
            axes,
            beta,
        },
    )
}

/// Below this |x|, [`ln_1p_over_x`] sums its series.
const LN_SERIES: Real = 1.0 / 64.0;

/// `ln(1 + x) / x` (1 at x = 0). For `|x| ≤ 1/64`, the strains of an ice layer, its Taylor
/// series to `x⁸/9`: the first term left out, `x⁹/10`, is below 6e-18, under a tenth of the
/// last bit, and nine multiply-adds cost a fraction of a logarithm (the log strain's two
/// logarithms were a fifth of a step). Beyond, `ln_1p(x) / x`.
#[inline(always)]
pub fn ln_1p_over_x(x: Real) -> Real {
    if x.abs() <= LN_SERIES {
        const C: [Real; 9] = [
            1.0,
            -1.0 / 2.0,
            1.0 / 3.0,
            -1.0 / 4.0,
            1.0 / 5.0,
            -1.0 / 6.0,
            1.0 / 7.0,
            -1.0 / 8.0,
            1.0 / 9.0,
        ];
        let mut sum = C[8];
        for c in C[..8].iter().rev() {
            sum = sum * x + c;
        }
        sum
    } else {
        x.ln_1p() / x
    }
}

impl LogStretch {
    /// The stress `T` conjugate to `U` (`T : dU = τ : d ln U`) of a symmetric stress `τ`
    /// conjugate to `ln U` (for an elastic energy of the logarithmic strain, the corotated
    /// Kirchhoff stress). In the eigenbasis of `U`: `T_ii = τ_ii / λ_i`, `T₁₂ = β τ₁₂`.
    #[inline(always)]
    pub fn biot(&self, tau: &Mat2) -> Mat2 {
        let (c2, s2) = self.axes;
        let half_diff = 0.5 * (tau.m11 - tau.m22);
        let p = 0.5 * (tau.m11 + tau.m22);
        let q = half_diff * c2 + tau.m12 * s2;
        let s = -half_diff * s2 + tau.m12 * c2;
        let t1 = (p + q) / self.lambda[0];
        let t2 = (p - q) / self.lambda[1];
        let (pp, qq, ss) = (0.5 * (t1 + t2), 0.5 * (t1 - t2), self.beta * s);
        let t12 = qq * s2 + ss * c2;
        Mat2::new(pp + qq * c2 - ss * s2, t12, t12, pp - qq * c2 + ss * s2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Polar decomposition recovers a known rotation and stretch to round-off.
    #[test]
    fn polar_recovers_rotation_and_stretch() {
        let u = mat2(1.1, 0.05, 0.05, 0.9);
        let r = rotation(0.7);
        let (c, s, u2) = polar(&(r * u));
        assert!((c - 0.7f64.cos()).abs() < 1e-14 && (s - 0.7f64.sin()).abs() < 1e-14);
        assert!((u2 - u).norm() < 1e-14);
    }

    /// `ln U` matches the spectral definition `Σ ln λᵢ nᵢ⊗nᵢ` to round-off, for a stretch far from
    /// and one close to isotropic, and its trace is `ln det U`.
    #[test]
    fn log_strain_is_the_spectral_logarithm() {
        for (l1, l2, th) in [(1.4, 0.6, 0.3), (1.0 + 1e-9, 1.0, -1.1), (0.9, 0.9, 0.0)] {
            let (c, s) = (Real::cos(th), Real::sin(th));
            let n1 = Vec2::new(c, s);
            let n2 = Vec2::new(-s, c);
            let u = outer(&n1, &n1) * l1 + outer(&n2, &n2) * l2;
            let want = outer(&n1, &n1) * Real::ln(l1) + outer(&n2, &n2) * Real::ln(l2);
            let (eps, _) = log_strain(&u);
            assert!((eps - want).norm() < 1e-14, "{eps} vs {want}");
            assert!((eps.trace() - u.determinant().ln()).abs() < 1e-14);
        }
    }

    /// `ln_1p_over_x` equals `ln_1p(x)/x` within 2 ulp (4.4e-16 relative) on both sides of its
    /// series' reach (|x| = 1/64) and at x = 0, and is continuous there: the series' error, its
    /// first omitted term x⁹/10 < 6e-18, is below a tenth of the last bit.
    #[test]
    fn ln_1p_over_x_matches_the_logarithm() {
        let mut worst: Real = 0.0;
        for k in -2000..=2000 {
            let x = Real::from(k) * (1.2 * LN_SERIES / 2000.0);
            let want = if x == 0.0 { 1.0 } else { x.ln_1p() / x };
            let got = ln_1p_over_x(x);
            worst = worst.max((got - want).abs() / want);
        }
        assert!(worst <= 4.4e-16, "worst relative error {worst:e}");
        let edge = LN_SERIES;
        let jump = (ln_1p_over_x(edge) - ln_1p_over_x(edge * (1.0 + Real::EPSILON))).abs();
        assert!(jump <= 4.4e-16, "jump at the series' reach {jump:e}");
    }

    /// `LogStretch::biot` is the chain rule of `ln U`: for a symmetric τ and a symmetric
    /// perturbation dU, `T : dU` equals the central difference of `τ : ln U` to 1e-9 relative,
    /// for distinct and for nearly equal eigenvalues.
    #[test]
    fn biot_stress_is_conjugate_to_the_stretch() {
        let tau = mat2(3.0, -1.2, -1.2, 0.7);
        let du = mat2(0.3, 0.8, 0.8, -0.5);
        for u in [mat2(1.3, 0.2, 0.2, 0.8), mat2(1.0, 1e-7, 1e-7, 1.0 + 1e-7)] {
            let h = 1e-6;
            let f = |x: &Mat2| ddot(&tau, &log_strain(x).0);
            let fd = (f(&(u + du * h)) - f(&(u - du * h))) / (2.0 * h);
            let t = log_strain(&u).1.biot(&tau);
            let an = ddot(&t, &du);
            assert!((an - fd).abs() < 1e-9 * an.abs().max(1.0), "{an} vs {fd}");
        }
    }
}
