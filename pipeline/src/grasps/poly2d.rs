//! Convex polygons in a plane: clipping, area and containment. The overlap of two facets seen
//! along the closing axis is kept as a list of convex pieces (triangle against triangle), which
//! handles non-convex facets such as the cap of an L exactly.

use nalgebra::Vector2;

/// A point in the plane.
pub type P2 = Vector2<f64>;

/// Twice the signed area of the triangle (a, b, c): positive when counter-clockwise.
fn cross(a: &P2, b: &P2, c: &P2) -> f64 {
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
        let sp = cross(a, b, p);
        let sq = cross(a, b, q);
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
    if cross(&a, &b, &c) >= 0.0 {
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
}
