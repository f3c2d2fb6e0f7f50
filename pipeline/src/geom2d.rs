//! Geometry in a plane, for every stage that needs it: convex hulls, areas, polygon distances, a
//! ray against a disc-swept segment (the placements' facets and the pin), and convex clipping
//! with covered areas (the grasps' facet overlaps, kept as convex pieces so that non-convex
//! facets such as the cap of an L are handled exactly).
//!
//! Points are `P2` (nalgebra's `Vector2`); polygons are counter-clockwise unless a function says
//! otherwise.

use nalgebra::Vector2;
use regrasp_query::math::Real;

/// A point in the plane.
pub type P2 = Vector2<Real>;

fn sub(a: P2, b: P2) -> P2 {
    P2::new(a[0] - b[0], a[1] - b[1])
}

fn dot(a: P2, b: P2) -> Real {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: P2, b: P2) -> Real {
    a[0] * b[1] - a[1] * b[0]
}

fn norm(a: P2) -> Real {
    dot(a, a).sqrt()
}

/// The convex hull of `points` as indices, counter-clockwise, starting from the lowest-x (then
/// lowest-y) point. A point within `tol` of the chord between its hull neighbours is dropped, so
/// the hull is strictly convex up to `tol`.
pub fn convex_hull_2d(points: &[P2], tol: Real) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    // Lexicographic (x, then y); an incomparable (NaN) coordinate counts as equal.
    order.sort_by(|&i, &j| {
        let (p, q) = (points[i], points[j]);
        match p[0].partial_cmp(&q[0]) {
            Some(std::cmp::Ordering::Equal) => p[1].partial_cmp(&q[1]),
            other => other,
        }
        .unwrap_or(std::cmp::Ordering::Equal)
        .then(i.cmp(&j))
    });
    order.dedup_by(|a, b| points[*a] == points[*b]);
    if order.len() < 3 {
        return order;
    }
    // Turning left by more than `tol` (distance of the middle point from the chord) keeps it.
    let keeps = |a: P2, b: P2, c: P2| cross(sub(b, a), sub(c, a)) > tol * norm(sub(c, a));
    let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
    for pass in 0..2 {
        let start = hull.len();
        let seq: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(order.iter())
        } else {
            Box::new(order.iter().rev())
        };
        for &i in seq {
            while hull.len() >= start + 2
                && !keeps(
                    points[hull[hull.len() - 2]],
                    points[hull[hull.len() - 1]],
                    points[i],
                )
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    hull
}

/// Twice the signed area of a polygon (positive when counter-clockwise).
pub fn area2(poly: &[P2]) -> Real {
    (0..poly.len())
        .map(|i| cross(poly[i], poly[(i + 1) % poly.len()]))
        .sum()
}

/// Distance from `p` to the segment `a`-`b`, and the closest point.
pub fn segment_distance(p: P2, a: P2, b: P2) -> (Real, P2) {
    let ab = sub(b, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = P2::new(a[0] + t * ab[0], a[1] + t * ab[1]);
    (norm(sub(p, q)), q)
}

/// Whether `p` is inside the polygon (crossing rule; any simple polygon).
pub fn contains(poly: &[P2], p: P2) -> bool {
    let mut inside = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Signed distance from `p` to the boundary of a polygon: positive inside, negative outside.
pub fn signed_boundary_distance(poly: &[P2], p: P2) -> Real {
    let d = (0..poly.len())
        .map(|i| segment_distance(p, poly[i], poly[(i + 1) % poly.len()]).0)
        .fold(Real::INFINITY, Real::min);
    if contains(poly, p) {
        d
    } else {
        -d
    }
}

/// The reach of the chord of a convex counter-clockwise polygon along the line through `p` with
/// unit direction `dir`: the distance from `p` to the nearer end of the chord, negative when `p`
/// is outside (or the line misses the polygon).
pub fn chord_reach(poly: &[P2], p: P2, dir: P2) -> Real {
    let (mut lo, mut hi) = (Real::NEG_INFINITY, Real::INFINITY);
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let e = sub(b, a);
        let len = norm(e);
        if len == 0.0 {
            continue;
        }
        // Signed distance of p + t dir from the edge's line, inside positive: s0 + t s1.
        let (s0, s1) = (cross(e, sub(p, a)) / len, cross(e, dir) / len);
        if s1 > 1e-12 {
            lo = lo.max(-s0 / s1);
        } else if s1 < -1e-12 {
            hi = hi.min(s0 / -s1);
        } else if s0 < 0.0 {
            return s0;
        }
    }
    if lo > hi {
        return -(lo - hi).abs().max(Real::MIN_POSITIVE);
    }
    (-lo).min(hi)
}

/// The distance from `p` to a convex polygon (0 inside).
pub fn convex_distance(poly: &[P2], p: P2) -> Real {
    match poly.len() {
        0 => Real::INFINITY,
        1 => norm(sub(p, poly[0])),
        2 => segment_distance(p, poly[0], poly[1]).0,
        _ => signed_boundary_distance(poly, p).min(0.0).abs(),
    }
}

/// The largest `s >= 0` at which the point `s * dir` (unit `dir`) is within `r` of the segment
/// `a`-`b`, or `None` when no such `s` exists. This is where a disc of radius `r` sliding along
/// the ray from far away first touches the segment.
pub fn ray_last_within(dir: P2, a: P2, b: P2, r: Real) -> Option<Real> {
    let mut best: Option<Real> = None;
    let mut take = |s: Real| {
        if s >= 0.0 && best.is_none_or(|b| s > b) {
            best = Some(s);
        }
    };
    // The end discs: |s dir - c| = r.
    for c in [a, b] {
        let m = dot(dir, c);
        let disc = m * m - dot(c, c) + r * r;
        if disc >= 0.0 {
            take(m + disc.sqrt());
        }
    }
    // The two sides of the strip: offset lines at ±r, within the segment's span.
    let ab = sub(b, a);
    let len = norm(ab);
    if len > 0.0 {
        let n = P2::new(-ab[1] / len, ab[0] / len);
        let nd = dot(n, dir);
        if nd.abs() > 1e-15 {
            for side in [-r, r] {
                let s = (side + dot(n, a)) / nd;
                let q = P2::new(s * dir[0], s * dir[1]);
                let u = dot(sub(q, a), ab) / (len * len);
                if (0.0..=1.0).contains(&u) {
                    take(s);
                }
            }
        }
    }
    best
}

/// Twice the signed area of the triangle (a, b, c): positive when counter-clockwise.
fn turn(a: &P2, b: &P2, c: &P2) -> f64 {
    (b - a).perp(&(c - a))
}

/// The signed area of a polygon (positive when counter-clockwise).
pub fn area(poly: &[P2]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| poly[i].perp(&poly[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

/// Keeps the part of the convex polygon `poly` left of the directed line a → b.
fn clip_half_plane(poly: &[P2], a: &P2, b: &P2, out: &mut Vec<P2>) {
    out.clear();
    let n = poly.len();
    for i in 0..n {
        let p = &poly[i];
        let q = &poly[(i + 1) % n];
        let sp = turn(a, b, p);
        let sq = turn(a, b, q);
        if sp >= 0.0 {
            out.push(*p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            let t = sp / (sp - sq);
            out.push(p + (q - p) * t);
        }
    }
}

/// The intersection of two convex counter-clockwise polygons (Sutherland–Hodgman); empty when
/// they do not overlap.
pub fn clip_convex(subject: &[P2], clip: &[P2]) -> Vec<P2> {
    let mut cur = subject.to_vec();
    let mut next = Vec::with_capacity(subject.len() + clip.len());
    let m = clip.len();
    for i in 0..m {
        if cur.len() < 3 {
            return Vec::new();
        }
        clip_half_plane(&cur, &clip[i], &clip[(i + 1) % m], &mut next);
        std::mem::swap(&mut cur, &mut next);
    }
    if cur.len() < 3 {
        Vec::new()
    } else {
        cur
    }
}

/// True when `p` lies in the convex counter-clockwise polygon, boundary included up to `eps`
/// (a length, m).
pub fn contains_convex(poly: &[P2], p: &P2, eps: f64) -> bool {
    let n = poly.len();
    (0..n).all(|i| {
        let e = poly[(i + 1) % n] - poly[i];
        let len = e.norm();
        len == 0.0 || e.perp(&(p - poly[i])) >= -eps * len
    })
}

/// A convex piece of an overlap region, with its area and bounding box cached.
#[derive(Clone, Debug)]
pub struct Piece {
    /// Corners, counter-clockwise.
    pub pts: Vec<P2>,
    /// Area, m².
    pub area: f64,
    /// Lower corner of the bounding box.
    pub lo: P2,
    /// Upper corner of the bounding box.
    pub hi: P2,
}

impl Piece {
    /// A piece from a convex counter-clockwise polygon.
    pub fn new(pts: Vec<P2>) -> Piece {
        let mut lo = P2::repeat(f64::INFINITY);
        let mut hi = -lo;
        for p in &pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let area = area(&pts);
        Piece { pts, area, lo, hi }
    }

    /// True when the bounding boxes of the two overlap.
    pub fn boxes_overlap(&self, lo: &P2, hi: &P2) -> bool {
        self.lo.x <= hi.x && lo.x <= self.hi.x && self.lo.y <= hi.y && lo.y <= self.hi.y
    }
}

/// The triangle (a, b, c) as a counter-clockwise polygon.
pub fn ccw_triangle(a: P2, b: P2, c: P2) -> [P2; 3] {
    if turn(&a, &b, &c) >= 0.0 {
        [a, b, c]
    } else {
        [a, c, b]
    }
}

/// The area of the union of disjoint convex pieces that lies inside the convex polygon `clip`
/// (either orientation).
pub fn covered_area(pieces: &[Piece], clip: &[P2]) -> f64 {
    let reversed: Vec<P2>;
    let clip = if area(clip) < 0.0 {
        reversed = clip.iter().rev().copied().collect();
        &reversed[..]
    } else {
        clip
    };
    let mut lo = P2::repeat(f64::INFINITY);
    let mut hi = -lo;
    for p in clip {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    pieces
        .iter()
        .filter(|piece| piece.boxes_overlap(&lo, &hi))
        .map(|piece| {
            if piece.pts.iter().all(|p| contains_convex(clip, p, 0.0)) {
                piece.area
            } else {
                area(&clip_convex(&piece.pts, clip))
            }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> P2 {
        P2::new(x, y)
    }

    #[test]
    fn clipping_two_offset_squares_leaves_their_common_square() {
        let a = [p(0.0, 0.0), p(2.0, 0.0), p(2.0, 2.0), p(0.0, 2.0)];
        let b = [p(1.0, 1.0), p(3.0, 1.0), p(3.0, 3.0), p(1.0, 3.0)];
        let c = clip_convex(&a, &b);
        assert!((area(&c) - 1.0).abs() < 1e-12);
        assert!(c.iter().all(|q| q.x >= 1.0 - 1e-12 && q.y >= 1.0 - 1e-12));
        let far = [p(5.0, 5.0), p(6.0, 5.0), p(6.0, 6.0)];
        assert!(clip_convex(&a, &far).is_empty());
    }

    #[test]
    fn triangle_pieces_of_an_l_give_its_area_under_a_window() {
        // An L of area 3 as three unit squares split in triangles; a window over x in [0.5, 1.5].
        let sq = |x: f64, y: f64| {
            let t1 = ccw_triangle(p(x, y), p(x + 1.0, y), p(x + 1.0, y + 1.0));
            let t2 = ccw_triangle(p(x, y), p(x + 1.0, y + 1.0), p(x, y + 1.0));
            [Piece::new(t1.to_vec()), Piece::new(t2.to_vec())]
        };
        let pieces: Vec<Piece> = [sq(0.0, 0.0), sq(1.0, 0.0), sq(0.0, 1.0)].concat();
        let all = [p(-1.0, -1.0), p(9.0, -1.0), p(9.0, 9.0), p(-1.0, 9.0)];
        assert!((covered_area(&pieces, &all) - 3.0).abs() < 1e-12);
        let window = [p(0.5, -1.0), p(1.5, -1.0), p(1.5, 9.0), p(0.5, 9.0)];
        let clockwise: Vec<P2> = window.iter().rev().copied().collect();
        assert!((covered_area(&pieces, &clockwise) - 1.5).abs() < 1e-12);
        // Column x in [0.5, 1]: height 2; column x in [1, 1.5]: height 1.
        assert!((covered_area(&pieces, &window) - 1.5).abs() < 1e-12);
        assert!(contains_convex(&pieces[0].pts, &p(0.7, 0.2), 0.0));
        assert!(!contains_convex(&pieces[0].pts, &p(0.2, 0.7), 0.0));
    }

    #[test]
    fn hull_of_a_square_grid_is_its_four_corners_counter_clockwise() {
        let pts: Vec<P2> = (0..16).map(|i| p((i % 4) as f64, (i / 4) as f64)).collect();
        let h = convex_hull_2d(&pts, 1e-9);
        let poly: Vec<P2> = h.iter().map(|&i| pts[i]).collect();
        assert_eq!(
            poly,
            vec![p(0.0, 0.0), p(3.0, 0.0), p(3.0, 3.0), p(0.0, 3.0)]
        );
        assert!((area2(&poly) - 18.0).abs() < 1e-12);
    }

    #[test]
    fn boundary_distance_matches_half_planes_inside_a_triangle() {
        let tri = [p(0.0, 0.0), p(4.0, 0.0), p(0.0, 3.0)];
        let q = p(1.0, 1.0);
        // Half-plane distances: to x = 0, y = 0 and to 3x + 4y = 12.
        let expect = (1.0f64).min(1.0).min((12.0 - 3.0 - 4.0) / 5.0);
        assert!((signed_boundary_distance(&tri, q) - expect).abs() < 1e-12);
        assert!(signed_boundary_distance(&tri, p(5.0, 5.0)) < 0.0);
        assert_eq!(convex_distance(&tri, q), 0.0);
        assert!((convex_distance(&tri, p(-2.0, 0.0)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn ray_last_within_agrees_with_dense_sampling() {
        let cases = [
            (p(1.0, 0.0), p(2.0, -1.0), p(3.0, 1.0)),
            (p(0.6, 0.8), p(0.0, 2.0), p(2.0, 2.0)),
            (p(0.0, 1.0), p(0.2, -3.0), p(0.2, 3.0)),
        ];
        let r = 0.3;
        for (dir, a, b) in cases {
            let exact = ray_last_within(dir, a, b, r).unwrap();
            let mut sampled: f64 = -1.0;
            for k in 0..200_000 {
                let s = k as f64 * 1e-4;
                if segment_distance(p(s * dir[0], s * dir[1]), a, b).0 <= r {
                    sampled = s;
                }
            }
            assert!((exact - sampled).abs() < 2e-4, "{exact} vs {sampled}");
            let q = p(exact * dir[0], exact * dir[1]);
            assert!((segment_distance(q, a, b).0 - r).abs() < 1e-9);
        }
        assert!(ray_last_within(p(1.0, 0.0), p(0.0, 2.0), p(1.0, 2.0), 0.5).is_none());
    }
}
