//! Grasps on pairs of antiparallel planar facets (the paper's method for low-curvature parts):
//! pair facets, intersect their projections along the closing axis, sample grasp centres on a
//! grid in the overlap and hand rotations about the closing axis, keep the poses whose pads
//! cover enough of both facets and whose hand does not hit the part.

use super::closure::force_closure;
use super::facets::Facet;
use super::frame::{at_depth, rotation_angles, tcp_pose};
use super::{Context, Grasp, GraspFamily, GraspParams, GraspStats};
use crate::geom2d::{ccw_triangle, clip_convex, contains_convex, covered_area, Piece, P2};
use crate::mesh::Mesh;
use regrasp_query::cell::GripperModel;
use regrasp_query::math::{Point3, Real, Vector3};

/// A facet pair that passed the cheap pair-level tests, with its plane coordinates.
pub struct PairJob {
    /// The pair's index among all pairs considered (the grasps' `source`).
    pub index: u32,
    /// Facet touched by pad- (contacts[0]).
    pub a: usize,
    /// Facet touched by pad+ (contacts[1]).
    pub b: usize,
    /// Closing axis, from facet a towards facet b.
    pub axis: Vector3,
}

/// Enumerates the unordered pairs of planar facets and keeps those whose normals are
/// antiparallel within the friction cone, that face each other, and whose separation range
/// along the closing axis meets the stroke.
pub fn pair_jobs(
    mesh: &Mesh,
    facets: &[Facet],
    gripper: &GripperModel,
    params: &GraspParams,
    stats: &mut GraspStats,
) -> Vec<PairJob> {
    let cos_cone = params.cone_half_angle().cos();
    let planar: Vec<usize> = (0..facets.len())
        .filter(|&f| !facets[f].curved && facets[f].area > 0.0)
        .collect();
    let mut jobs = Vec::new();
    for (k, &a) in planar.iter().enumerate() {
        for &b in &planar[k + 1..] {
            let index = stats.facet_pairs as u32;
            stats.facet_pairs += 1;
            let (fa, fb) = (&facets[a], &facets[b]);
            let axis = fb.normal - fa.normal;
            // Antiparallel within the cone, and facing each other (not the two walls of a slot).
            if -fa.normal.dot(&fb.normal) < cos_cone
                || (fb.centroid - fa.centroid).dot(&axis) <= 0.0
            {
                stats.pairs_rejected_cone += 1;
                continue;
            }
            let axis = axis.normalize();
            let along = |f: &Facet| {
                let mut r = (Real::INFINITY, Real::NEG_INFINITY);
                for &t in &f.triangles {
                    for p in mesh.corners(t) {
                        let s = p.coords.dot(&axis);
                        r = (r.0.min(s), r.1.max(s));
                    }
                }
                r
            };
            let (ra, rb) = (along(fa), along(fb));
            if rb.0 - ra.1 > params.max_width(gripper) || rb.1 - ra.0 < gripper.stroke_min {
                stats.pairs_rejected_stroke += 1;
                continue;
            }
            jobs.push(PairJob { index, a, b, axis });
        }
    }
    jobs
}

/// The reference direction of a pair's plane coordinates: the longest boundary edge of facet
/// a, so that the grid and the rotations line up with the part's edges.
fn reference_direction(mesh: &Mesh, facet: &Facet, axis: &Vector3) -> Vector3 {
    let mut best = (0.0, super::frame::any_orthogonal(axis));
    for [i, j] in facet.boundary_edges(mesh) {
        let e = mesh.vertices[j as usize] - mesh.vertices[i as usize];
        let e = e - axis * axis.dot(&e);
        if e.norm() > best.0 * (1.0 + 1e-9) {
            best = (e.norm(), e / e.norm());
        }
    }
    best.1
}

/// About the most of an overlap (total area `area`) that one pad can cover: the overlap has a
/// longest extent L and a mean width m = area / L, and a pad of sides a × b laid along it covers
/// at most max(min(a, m) · min(b, L), min(b, m) · min(a, L)), and never more than `area`. A long
/// strip (the 10 mm side of a plate) can then be gripped over its whole width, though half the
/// strip's area is more than any pad covers.
fn best_cover(pieces: &[Piece], area: Real, gripper: &GripperModel) -> Real {
    let pts: Vec<&P2> = pieces.iter().flat_map(|p| p.pts.iter()).collect();
    let mut longest: Real = 0.0;
    for (i, a) in pts.iter().enumerate() {
        for b in &pts[i + 1..] {
            longest = longest.max((*a - *b).norm());
        }
    }
    if longest <= 0.0 {
        return area;
    }
    let m = area / longest;
    let (a, b) = (gripper.pad_width, gripper.pad_length);
    let lay = (a.min(m) * b.min(longest)).max(b.min(m) * a.min(longest));
    lay.min(area)
}

/// Samples the grasps of one facet pair; adds its counts to `stats`.
pub fn plan_pair(
    job: &PairJob,
    facets: &[Facet],
    cx: &Context,
    stats: &mut GraspStats,
) -> Vec<Grasp> {
    let (fa, fb) = (&facets[job.a], &facets[job.b]);
    let y = job.axis;
    let u = reference_direction(cx.mesh, fa, &y);
    let plane = PairPlane {
        origin: fa.centroid,
        u,
        v: y.cross(&u),
    };
    let pieces = overlap_pieces(cx.mesh, &plane, fa, fb);
    if pieces.is_empty() {
        stats.pairs_rejected_no_overlap += 1;
        return Vec::new();
    }
    let (params, gripper) = (cx.params, cx.gripper);
    let overlap: Real = pieces.iter().map(|p| p.area).sum();
    let centre2 = pieces
        .iter()
        .map(|p| p.pts.iter().sum::<P2>() / p.pts.len() as Real * p.area)
        .sum::<P2>()
        / overlap;
    let lo = pieces
        .iter()
        .fold(P2::repeat(Real::INFINITY), |m, p| m.inf(&p.lo));
    let hi = pieces
        .iter()
        .fold(P2::repeat(Real::NEG_INFINITY), |m, p| m.sup(&p.hi));
    // A small overlap (a nut's face, a short stub) gets a finer grid, so that it still offers
    // about `facet_min_points` grasp centres.
    let s = params
        .facet_spacing
        .min((overlap / params.facet_min_points).sqrt());
    let range =
        |l: Real, h: Real, c: Real| ((l - c) / s).ceil() as i64..=((h - c) / s).floor() as i64;
    let pad_area = gripper.pad_width * gripper.pad_length;
    let pair = Pair {
        job,
        fa,
        fb,
        plane,
        need: params.min_coverage
            * pad_area.min(best_cover(&pieces, overlap, gripper))
            * (1.0 - 1e-9),
        pieces,
        angles: rotation_angles(params.rotation_step),
        cx,
    };
    let mut out = Vec::new();
    for i in range(lo.x, hi.x, centre2.x) {
        for j in range(lo.y, hi.y, centre2.y) {
            let g = centre2 + P2::new(i as Real * s, j as Real * s);
            pair.grasps_at(g, stats, &mut out);
        }
    }
    out
}

/// The plane coordinates of a facet pair: `origin` (the first facet's centroid) and the axes
/// `u`, `v` across the closing axis.
struct PairPlane {
    origin: Point3,
    u: Vector3,
    v: Vector3,
}

impl PairPlane {
    fn to2(&self, p: &Point3) -> P2 {
        P2::new(
            (p - self.origin).dot(&self.u),
            (p - self.origin).dot(&self.v),
        )
    }
}

/// The overlap of the two facets seen along the closing axis: the convex pieces where a
/// triangle of one covers a triangle of the other (slivers below a square micrometre dropped).
fn overlap_pieces(mesh: &Mesh, plane: &PairPlane, fa: &Facet, fb: &Facet) -> Vec<Piece> {
    let project = |f: &Facet| -> Vec<[P2; 3]> {
        f.triangles
            .iter()
            .map(|&t| {
                let [p, q, r] = mesh.corners(t);
                ccw_triangle(plane.to2(&p), plane.to2(&q), plane.to2(&r))
            })
            .collect()
    };
    let (ta, tb) = (project(fa), project(fb));
    let mut pieces = Vec::new();
    for s in &ta {
        let sp = Piece::new(s.to_vec());
        for c in &tb {
            let cp = Piece::new(c.to_vec());
            if sp.boxes_overlap(&cp.lo, &cp.hi) {
                let piece = Piece::new(clip_convex(s, c));
                // Slivers below a square micrometre are rounding, not overlap.
                if piece.pts.len() >= 3 && piece.area > 1e-12 {
                    pieces.push(piece);
                }
            }
        }
    }
    pieces
}

/// One facet pair being sampled, with what all its grasp centres share.
struct Pair<'a> {
    job: &'a PairJob,
    fa: &'a Facet,
    fb: &'a Facet,
    plane: PairPlane,
    pieces: Vec<Piece>,
    /// The least pad area on both facets.
    need: Real,
    angles: Vec<Real>,
    cx: &'a Context<'a>,
}

impl Pair<'_> {
    /// The grasps centred at `g` (plane coordinates) of the grid, when it lies in the overlap:
    /// the contacts on both facets, the stroke and force-closure checks, then every hand
    /// rotation and contact depth.
    fn grasps_at(&self, g: P2, stats: &mut GraspStats, out: &mut Vec<Grasp>) {
        if !self
            .pieces
            .iter()
            .any(|p| contains_convex(&p.pts, &g, 1e-12))
        {
            return;
        }
        let (params, gripper) = (self.cx.params, self.cx.gripper);
        let (fa, fb, y) = (self.fa, self.fb, self.job.axis);
        let base = self.plane.origin + self.plane.u * g.x + self.plane.v * g.y;
        let hit = |f: &Facet| base + y * (f.normal.dot(&(f.centroid - base)) / f.normal.dot(&y));
        let (c0, c1) = (hit(fa), hit(fb));
        let w = (c1 - c0).dot(&y);
        if w < gripper.stroke_min || w > params.max_width(gripper) {
            stats.rejected_stroke += 1;
            return;
        }
        let Some(quality) = force_closure(&c0, &fa.normal, &c1, &fb.normal, params.friction) else {
            stats.samples_rejected_cone += 1;
            return;
        };
        let centre = Point3::from((c0.coords + c1.coords) * 0.5);
        for &angle in &self.angles {
            let Some(pose) = tcp_pose(&centre, &y, &self.plane.u, angle) else {
                continue;
            };
            let grasp = Grasp {
                object_t_tcp: pose,
                jaw_width: w,
                contact_depth: 0.0,
                contacts: [c0, c1],
                normals: [fa.normal, fb.normal],
                quality,
                family: GraspFamily::Facet,
                source: self.job.index,
            };
            self.at_depths(g, angle, &grasp, stats, out);
        }
    }

    /// `grasp` (at the pads' centre, the hand turned by `angle`) at every contact depth whose
    /// pad rectangle covers enough of both facets and whose hand does not collide.
    fn at_depths(
        &self,
        g: P2,
        angle: Real,
        grasp: &Grasp,
        stats: &mut GraspStats,
        out: &mut Vec<Grasp>,
    ) {
        let gripper = self.cx.gripper;
        let (hw, hl) = (gripper.pad_width / 2.0, gripper.pad_length / 2.0);
        // The pad rectangle in plane coordinates: x2 across the pad, z2 along the approach.
        let z2 = P2::new(angle.cos(), angle.sin());
        let x2 = P2::new(-angle.sin(), angle.cos());
        for &depth in self.cx.depths {
            stats.candidates += 1;
            let c = g - z2 * depth;
            let rect = [
                c - x2 * hw - z2 * hl,
                c - x2 * hw + z2 * hl,
                c + x2 * hw + z2 * hl,
                c + x2 * hw - z2 * hl,
            ];
            if covered_area(&self.pieces, &rect) < self.need {
                stats.rejected_coverage += 1;
                continue;
            }
            let pose = at_depth(&grasp.object_t_tcp, depth);
            if self.cx.collider.collides(&pose, grasp.jaw_width) {
                stats.rejected_collision += 1;
                continue;
            }
            out.push(Grasp {
                object_t_tcp: pose,
                contact_depth: depth,
                ..grasp.clone()
            });
        }
    }
}
