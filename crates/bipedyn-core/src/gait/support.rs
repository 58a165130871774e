//! Support polygons and the stability margin of a ZMP.

use alloc::vec::Vec;

use crate::math::{sqrt, Real};

/// A point of the floor plane (x forward, y left).
pub type Point2 = [Real; 2];

/// Most points [`convex_hull_fixed`] takes (two feet of four corners).
pub(crate) const MAX_HULL_POINTS: usize = 8;

/// The convex hull of `points` in counter-clockwise order (Andrew's monotone chain); collinear points dropped.
pub fn convex_hull(points: &[Point2]) -> Vec<Point2> {
    if points.len() <= MAX_HULL_POINTS {
        let mut out = [[0.0; 2]; 2 * MAX_HULL_POINTS];
        let n = convex_hull_fixed(points, &mut out);
        return out[..n].to_vec();
    }
    let mut p: Vec<Point2> = points.to_vec();
    sort_points(&mut p);
    p.dedup();
    let mut hull: Vec<Point2> = alloc::vec![[0.0; 2]; 2 * p.len()];
    let n = monotone_chain(&p, &mut hull);
    hull.truncate(n);
    hull
}

/// [`convex_hull`] of at most [`MAX_HULL_POINTS`] points into a fixed-size buffer, without allocating; returns
/// the number of hull vertices written to `out` (the same vertices in the same order). Points beyond
/// [`MAX_HULL_POINTS`] are ignored (callers pass at most that many).
pub(crate) fn convex_hull_fixed(
    points: &[Point2],
    out: &mut [Point2; 2 * MAX_HULL_POINTS],
) -> usize {
    let m = points.len().min(MAX_HULL_POINTS);
    let mut buf = [[0.0; 2]; MAX_HULL_POINTS];
    buf[..m].copy_from_slice(&points[..m]);
    sort_points(&mut buf[..m]);
    // Drop consecutive duplicates (as `Vec::dedup`).
    let mut len = 0;
    for i in 0..m {
        if len == 0 || buf[i] != buf[len - 1] {
            buf[len] = buf[i];
            len += 1;
        }
    }
    monotone_chain(&buf[..len], out)
}

/// Sorts by x, then y (a total order on the bits, as `total_cmp`); insertion sort: stable and allocation-free.
fn sort_points(p: &mut [Point2]) {
    let less = |a: &Point2, b: &Point2| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])).is_lt();
    for i in 1..p.len() {
        let mut j = i;
        while j > 0 && less(&p[j], &p[j - 1]) {
            p.swap(j, j - 1);
            j -= 1;
        }
    }
}

/// Andrew's monotone chain over sorted, deduplicated points `p` into `hull` (length ≥ 2 `p.len()`); returns the
/// vertex count. Fewer than three points are returned as they are.
fn monotone_chain(p: &[Point2], hull: &mut [Point2]) -> usize {
    if p.len() < 3 {
        hull[..p.len()].copy_from_slice(p);
        return p.len();
    }
    let cross = |o: &Point2, a: &Point2, b: &Point2| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut len = 0;
    for pass in 0..2 {
        let start = len;
        for k in 0..p.len() {
            let q = if pass == 0 { p[k] } else { p[p.len() - 1 - k] };
            while len >= start + 2 && cross(&hull[len - 2], &hull[len - 1], &q) <= 0.0 {
                len -= 1;
            }
            hull[len] = q;
            len += 1;
        }
        len -= 1;
    }
    len
}

/// Signed distance from `p` to the boundary of the convex polygon `poly` (counter-clockwise): positive inside,
/// negative outside (then the distance to the nearest edge or vertex).
pub fn signed_margin(poly: &[Point2], p: &Point2) -> Real {
    let n = poly.len();
    if n == 0 {
        return Real::NEG_INFINITY;
    }
    let mut inside = n >= 3;
    let mut min_edge = Real::INFINITY;
    let mut min_dist = Real::INFINITY;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = sqrt(ex * ex + ey * ey);
        if len == 0.0 {
            continue;
        }
        // Distance to the edge's line, positive on the inner (left) side.
        let d_line = (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / len;
        if d_line < 0.0 {
            inside = false;
        }
        min_edge = min_edge.min(d_line);
        // Distance to the segment.
        let t = (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (len * len)).clamp(0.0, 1.0);
        let (dx, dy) = (p[0] - a[0] - t * ex, p[1] - a[1] - t * ey);
        min_dist = min_dist.min(sqrt(dx * dx + dy * dy));
    }
    if inside {
        min_edge
    } else {
        -min_dist
    }
}

/// [`signed_margin`] of many points against polygons that change rarely (the support polygon of a walk changes
/// at the phase switches only): each edge's direction and inverse length are kept until the polygon changes,
/// so a point inside costs no square root and no division. Equal to [`signed_margin`] to rounding (a
/// multiplication by the inverse length instead of a division); points outside go to [`signed_margin`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MarginCache {
    poly: Vec<Point2>,
    /// Per edge of non-zero length: its start, direction and inverse length.
    edges: Vec<(Point2, Point2, Real)>,
}

impl MarginCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// [`signed_margin`]`(poly, p)`.
    pub fn margin(&mut self, poly: &[Point2], p: &Point2) -> Real {
        if poly.len() < 3 {
            return signed_margin(poly, p);
        }
        if self.poly != poly {
            self.poly.clear();
            self.poly.extend_from_slice(poly);
            self.edges.clear();
            let n = poly.len();
            for i in 0..n {
                let (a, b) = (poly[i], poly[(i + 1) % n]);
                let e = [b[0] - a[0], b[1] - a[1]];
                let len = sqrt(e[0] * e[0] + e[1] * e[1]);
                if len != 0.0 {
                    self.edges.push((a, e, 1.0 / len));
                }
            }
        }
        let mut min_edge = Real::INFINITY;
        for (a, e, inv) in &self.edges {
            let d_line = (e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])) * inv;
            if d_line < 0.0 || d_line.is_nan() {
                return signed_margin(poly, p);
            }
            min_edge = min_edge.min(d_line);
        }
        min_edge
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn cached_margin_equals_the_margin() {
        let mut cache = MarginCache::new();
        let polys = [
            convex_hull(&[[0.0, 0.0], [0.2, 0.0], [0.2, 0.1], [0.0, 0.1]]),
            convex_hull(&[
                [0.0, 0.0],
                [0.2, 0.0],
                [0.2, 0.1],
                [0.0, 0.1],
                [0.3, -0.2],
                [0.5, -0.2],
                [0.5, -0.1],
                [0.3, -0.1],
            ]),
            alloc::vec![[0.0, 0.0], [0.1, 0.0]],
        ];
        for k in 0..600 {
            let poly = &polys[(k / 50) % 3];
            let x = k as Real;
            let p = [
                0.25 * crate::math::sin(1.7 * x) + 0.2,
                0.2 * crate::math::cos(0.9 * x),
            ];
            let (fast, slow) = (cache.margin(poly, &p), signed_margin(poly, &p));
            assert!((fast - slow).abs() <= 1e-15, "{k}: {fast} vs {slow}");
        }
        assert_eq!(cache.margin(&[], &[0.0, 0.0]), Real::NEG_INFINITY);
    }

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn hull_and_margin_of_two_feet() {
        let foot = |x: Real, y: Real| {
            [
                [x - 0.1, y - 0.05],
                [x + 0.1, y - 0.05],
                [x + 0.1, y + 0.05],
                [x - 0.1, y + 0.05],
            ]
        };
        let mut pts = foot(0.0, 0.1).to_vec();
        pts.extend(foot(0.3, -0.1));
        let hull = convex_hull(&pts);
        assert_eq!(hull.len(), 6);
        assert!(signed_margin(&hull, &[0.15, 0.0]) > 0.0);
        let sq = convex_hull(&foot(0.0, 0.0));
        assert!((signed_margin(&sq, &[0.0, 0.0]) - 0.05).abs() < 1e-15);
        assert!((signed_margin(&sq, &[0.0, 0.08]) + 0.03).abs() < 1e-15);
        assert!((signed_margin(&sq, &[0.13, 0.09]) + 0.05).abs() < 1e-15);
    }
}
