//! Rectangular block meshers for verification problems.

use super::{LatticeBuilder, Mesh};
use crate::math::{Real, Vec2};

/// A `width × height` block with its lower-left corner at `origin`, cut into `nx × ny` equal
/// rectangles.
pub fn structured_quads(origin: Vec2, width: Real, height: Real, nx: usize, ny: usize) -> Mesh {
    let mut b = LatticeBuilder::default();
    for j in 0..ny as i64 {
        for i in 0..nx as i64 {
            b.polygon(&[(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]);
        }
    }
    b.finish(origin, width / nx as Real, height / ny as Real)
}

/// As [`structured_quads`], with every rectangle cut into two triangles along alternating
/// diagonals (a "union jack" pattern, which has no preferred direction on average).
pub fn structured_triangles(origin: Vec2, width: Real, height: Real, nx: usize, ny: usize) -> Mesh {
    let mut b = LatticeBuilder::default();
    for j in 0..ny as i64 {
        for i in 0..nx as i64 {
            let (p00, p10, p11, p01) = ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1));
            if (i + j) % 2 == 0 {
                b.polygon(&[p00, p10, p11]);
                b.polygon(&[p00, p11, p01]);
            } else {
                b.polygon(&[p00, p10, p01]);
                b.polygon(&[p10, p11, p01]);
            }
        }
    }
    b.finish(origin, width / nx as Real, height / ny as Real)
}

/// A tensor-product block with arbitrary column edges `xs` and row edges `ys` (both increasing):
/// rectangles of different sizes and aspect ratios, without hanging vertices.
pub fn graded_rectangles(xs: &[Real], ys: &[Real]) -> Mesh {
    let mut m = Mesh::default();
    for &y in ys {
        for &x in xs {
            m.vertices.push(Vec2::new(x, y));
        }
    }
    let nx = xs.len();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            let v = |i: usize, j: usize| (j * nx + i) as u32;
            m.polygons
                .push(vec![v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    m
}

/// An irregular block of `nx × ny` coarse cells of size `cell`: cells with `(i + j) % 3 == 0` are
/// refined into 2×2 squares, cells with `(i + j) % 3 == 1` are cut into two triangles, the rest stay
/// whole. Coarse neighbours of refined cells get hanging vertices (collinear polygon vertices), so
/// the mesh mixes squares, triangles, 5- and 6-gons and two element sizes.
pub fn irregular_hanging(origin: Vec2, cell: Real, nx: usize, ny: usize) -> Mesh {
    let mut b = LatticeBuilder::default();
    for j in 0..ny as i64 {
        for i in 0..nx as i64 {
            let (x, y) = (2 * i, 2 * j);
            match (i + j) % 3 {
                0 => {
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (x, y) = (x + dx, y + dy);
                        b.polygon(&[(x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1)]);
                    }
                }
                1 => {
                    b.polygon(&[(x, y), (x + 2, y), (x + 2, y + 2)]);
                    b.polygon(&[(x, y), (x + 2, y + 2), (x, y + 2)]);
                }
                _ => b.polygon(&[(x, y), (x + 2, y), (x + 2, y + 2), (x, y + 2)]),
            }
        }
    }
    b.insert_hanging_vertices();
    b.finish(origin, 0.5 * cell, 0.5 * cell)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{is_convex, signed_area};

    /// Every mesher tiles its block exactly: areas sum to the block's area (1e-12 relative), every
    /// polygon is convex and counter-clockwise, and each interior edge piece is shared by exactly two
    /// polygons (the boundary length equals the block perimeter).
    #[test]
    fn block_meshes_tile_the_block() {
        let o = Vec2::new(1.0, -2.0);
        let meshes = [
            (structured_quads(o, 3.0, 2.0, 6, 4), 6.0, 10.0),
            (structured_triangles(o, 3.0, 2.0, 6, 4), 6.0, 10.0),
            (
                graded_rectangles(&[0.0, 0.3, 1.0, 1.2, 3.0], &[0.0, 0.5, 0.6, 2.0]),
                6.0,
                10.0,
            ),
            (irregular_hanging(o, 0.5, 6, 4), 6.0, 10.0),
        ];
        for (m, area, perimeter) in meshes {
            let total: Real = (0..m.len()).map(|i| signed_area(&m.polygon(i))).sum();
            assert!((total - area).abs() < 1e-12 * area, "area {total}");
            for i in 0..m.len() {
                assert!(is_convex(&m.polygon(i), 1e-12), "polygon {i} not convex");
            }
            let boundary: Real = m
                .boundary_edges()
                .iter()
                .map(|e| (e.p1 - e.p0).norm())
                .sum();
            assert!(
                (boundary - perimeter).abs() < 1e-12 * perimeter,
                "boundary {boundary}"
            );
        }
    }

    /// The irregular mesh really has hanging vertices: some polygon has a 180° vertex.
    #[test]
    fn irregular_mesh_has_hanging_vertices() {
        let m = irregular_hanging(Vec2::zeros(), 1.0, 4, 4);
        let hanging = (0..m.len()).any(|i| {
            let p = m.polygon(i);
            (0..p.len()).any(|k| {
                let (a, b, c) = (p[k], p[(k + 1) % p.len()], p[(k + 2) % p.len()]);
                crate::math::cross(&(b - a), &(c - b)).abs() < 1e-12
            })
        });
        assert!(hanging);
    }
}
