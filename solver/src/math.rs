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
}
