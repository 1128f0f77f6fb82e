//! Meshes of convex polygons, and the topology the solver needs from them: which edges are shared
//! (they become bonds) and which lie on the boundary.
//!
//! Meshers build on an integer lattice and scale at the end, so that shared vertices — including the
//! hanging vertices of a 2:1 quadtree — are bit-identical and edges can be matched exactly.

mod block;
mod quadtree;

pub use block::{graded_rectangles, irregular_hanging, structured_quads, structured_triangles};
pub use quadtree::{QuadtreeSpec, quadtree_layer};

use crate::math::{Real, Vec2};
use std::collections::HashMap;

/// A mesh: shared vertices and convex polygons given as counter-clockwise vertex indices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, m.
    pub vertices: Vec<Vec2>,
    /// Polygons as counter-clockwise lists of vertex indices. Collinear (hanging) vertices are
    /// listed, so that every shared edge piece is an edge of both polygons.
    pub polygons: Vec<Vec<u32>>,
}

/// An edge piece shared by two polygons of a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SharedEdge {
    /// The polygon that traverses the edge from `p0` to `p1` in its counter-clockwise order.
    pub a: u32,
    /// The polygon on the other side (it traverses the edge from `p1` to `p0`).
    pub b: u32,
    /// First end point, m.
    pub p0: Vec2,
    /// Second end point, m.
    pub p1: Vec2,
}

/// An edge that belongs to one polygon only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryEdge {
    /// The polygon that owns the edge (traversed from `p0` to `p1`, so its outward normal is the
    /// edge direction turned by −90°).
    pub element: u32,
    /// First end point, m.
    pub p0: Vec2,
    /// Second end point, m.
    pub p1: Vec2,
}

impl Mesh {
    /// Number of polygons.
    pub fn len(&self) -> usize {
        self.polygons.len()
    }

    /// True if the mesh has no polygons.
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }

    /// The vertex positions of polygon `i`, counter-clockwise.
    pub fn polygon(&self, i: usize) -> Vec<Vec2> {
        self.polygons[i]
            .iter()
            .map(|&k| self.vertices[k as usize])
            .collect()
    }

    /// Edge pieces shared by two polygons, in a deterministic order (by first polygon, then edge).
    pub fn shared_edges(&self) -> Vec<SharedEdge> {
        self.edge_topology().0
    }

    /// Edges owned by a single polygon, in a deterministic order.
    pub fn boundary_edges(&self) -> Vec<BoundaryEdge> {
        self.edge_topology().1
    }

    fn edge_topology(&self) -> (Vec<SharedEdge>, Vec<BoundaryEdge>) {
        // Key: (from, to) vertex indices in the owner's CCW order.
        let mut owner: HashMap<(u32, u32), u32> = HashMap::new();
        for (e, poly) in self.polygons.iter().enumerate() {
            for k in 0..poly.len() {
                let (i, j) = (poly[k], poly[(k + 1) % poly.len()]);
                owner.insert((i, j), e as u32);
            }
        }
        let mut shared = Vec::new();
        let mut boundary = Vec::new();
        for (e, poly) in self.polygons.iter().enumerate() {
            for k in 0..poly.len() {
                let (i, j) = (poly[k], poly[(k + 1) % poly.len()]);
                let (p0, p1) = (self.vertices[i as usize], self.vertices[j as usize]);
                match owner.get(&(j, i)) {
                    Some(&other) if (e as u32) < other => shared.push(SharedEdge {
                        a: e as u32,
                        b: other,
                        p0,
                        p1,
                    }),
                    Some(_) => {}
                    None => boundary.push(BoundaryEdge {
                        element: e as u32,
                        p0,
                        p1,
                    }),
                }
            }
        }
        (shared, boundary)
    }

    /// Every polygon fanned from its vertex mean into triangles: a square becomes four crossed
    /// triangles (the mesh of Nagtegaal, Parks & Rice 1974, whose constant-strain triangles can
    /// form fully plastic mechanisms), a pentagon with a hanging vertex five.
    ///
    /// The original vertices keep their indices and are shared exactly, so every original edge
    /// piece is still an edge of both neighbours; each polygon adds one vertex, its mean, shared
    /// only by its own triangles. Triangle `k` of polygon `p` is (mean, v_k, v_{k+1}), counter-
    /// clockwise; triangles are ordered by polygon, then by `k`.
    pub fn fanned(&self) -> Mesh {
        self.fanned_jittered(0.0)
    }

    /// As [`Mesh::fanned`], with each fan vertex moved from the vertex mean by a pseudo-random but
    /// reproducible offset (a hash of the vertex's index) of length up to `2 d · jitter`, `d` the
    /// distance from the mean to the polygon's nearest edge, so the triangles' edges are not all
    /// at 0°, 45° and 90°. A jitter up to 0.25 keeps the vertex within half of `d`, so every
    /// triangle stays well shaped; in a square of side a the offset is up to `jitter · a`.
    pub fn fanned_jittered(&self, jitter: Real) -> Mesh {
        let mut vertices = self.vertices.clone();
        let mut polygons = Vec::with_capacity(4 * self.polygons.len());
        for poly in &self.polygons {
            let n = poly.len();
            let mut mean = Vec2::zeros();
            for &k in poly {
                mean += self.vertices[k as usize];
            }
            mean /= n as Real;
            if jitter > 0.0 {
                // d: distance from the mean to the nearest edge line (the polygon is convex).
                let d = (0..n)
                    .map(|k| {
                        let a = self.vertices[poly[k] as usize];
                        let b = self.vertices[poly[(k + 1) % n] as usize];
                        let t = (b - a).normalize();
                        crate::math::cross(&t, &(mean - a)).abs()
                    })
                    .fold(Real::INFINITY, Real::min);
                let (u, w) = unit_pair(vertices.len() as u64);
                mean += Vec2::new(u, w) * (jitter * 2.0 * d * std::f64::consts::FRAC_1_SQRT_2);
            }
            let centre = vertices.len() as u32;
            vertices.push(mean);
            for k in 0..n {
                polygons.push(vec![centre, poly[k], poly[(k + 1) % n]]);
            }
        }
        Mesh { vertices, polygons }
    }

    /// Smallest and largest polygon area, m².
    pub fn area_range(&self) -> (Real, Real) {
        (0..self.len())
            .map(|i| crate::geometry::signed_area(&self.polygon(i)))
            .fold((Real::INFINITY, 0.0), |(lo, hi), a| (lo.min(a), hi.max(a)))
    }
}

/// Two numbers in [−1, 1) from a 64-bit hash of `seed` (splitmix64).
fn unit_pair(seed: u64) -> (Real, Real) {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    let a = (z >> 32) as Real / (1u64 << 32) as Real;
    let b = (z & 0xFFFF_FFFF) as Real / (1u64 << 32) as Real;
    (2.0 * a - 1.0, 2.0 * b - 1.0)
}

/// Builds meshes on an integer lattice: vertices are deduplicated by lattice coordinates, then scaled.
#[derive(Debug, Default)]
pub(crate) struct LatticeBuilder {
    index: HashMap<(i64, i64), u32>,
    points: Vec<(i64, i64)>,
    polygons: Vec<Vec<u32>>,
}

impl LatticeBuilder {
    pub(crate) fn vertex(&mut self, p: (i64, i64)) -> u32 {
        let next = self.points.len() as u32;
        *self.index.entry(p).or_insert_with(|| {
            self.points.push(p);
            next
        })
    }

    /// Adds a polygon given by lattice points in counter-clockwise order.
    pub(crate) fn polygon(&mut self, pts: &[(i64, i64)]) {
        let ids = pts.iter().map(|&p| self.vertex(p)).collect();
        self.polygons.push(ids);
    }

    /// Inserts every existing lattice vertex that lies on a polygon edge into that polygon
    /// (the hanging vertices of a 2:1 refinement), so shared edge pieces match exactly.
    pub(crate) fn insert_hanging_vertices(&mut self) {
        let points = self.points.clone();
        for poly in &mut self.polygons {
            let mut out = Vec::with_capacity(poly.len() + 4);
            for k in 0..poly.len() {
                let (a, b) = (
                    points[poly[k] as usize],
                    points[poly[(k + 1) % poly.len()] as usize],
                );
                out.push(poly[k]);
                // Axis-aligned edges only: that is all the block meshers make.
                let mut on_edge: Vec<(i64, u32)> = Vec::new();
                if a.1 == b.1 {
                    let (lo, hi) = (a.0.min(b.0), a.0.max(b.0));
                    for x in lo + 1..hi {
                        if let Some(&id) = self.index.get(&(x, a.1)) {
                            on_edge.push(((x - a.0).abs(), id));
                        }
                    }
                } else if a.0 == b.0 {
                    let (lo, hi) = (a.1.min(b.1), a.1.max(b.1));
                    for y in lo + 1..hi {
                        if let Some(&id) = self.index.get(&(a.0, y)) {
                            on_edge.push(((y - a.1).abs(), id));
                        }
                    }
                }
                on_edge.sort_unstable();
                out.extend(on_edge.into_iter().map(|(_, id)| id));
            }
            *poly = out;
        }
    }

    /// Scales lattice coordinates by `(sx, sy)` and offsets by `origin`.
    pub(crate) fn finish(self, origin: Vec2, sx: Real, sy: Real) -> Mesh {
        Mesh {
            vertices: self
                .points
                .iter()
                .map(|&(x, y)| Vec2::new(origin.x + x as Real * sx, origin.y + y as Real * sy))
                .collect(),
            polygons: self.polygons,
        }
    }
}
