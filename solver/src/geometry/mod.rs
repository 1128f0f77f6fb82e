//! Convex polygon geometry: area, centroid and second moment, bounding boxes, point and convexity
//! tests, and splitting by lines.
//!
//! Polygons are plain slices of vertices, m, counter-clockwise, without a repeated closing vertex.
//! Collinear (hanging) vertices, as in a 2:1 quadtree mesh, are legal everywhere.

mod clip;
mod polygon;

pub use clip::{clip_by_line, split_through_centroid};
pub use polygon::{
    Aabb, PolygonProps, aabb, centroid, contains_point, is_convex, min_interior_angle, properties,
    signed_area,
};
