//! Gripper-versus-part collision with parry3d-f64: the part as a TriMesh, the hand as boxes.
//!
//! parry3d-f64 works in f64 like the rest of the geometry, so the poses, boxes and rays go to it
//! as they are. A box that does not cross the surface may still lie wholly inside the solid, so a
//! box that could fit inside the part (its bounding box within the part's) is also tested for
//! containment (pseudo-normal inside test).

use super::GraspParams;
use crate::mesh::Mesh;
use parry3d_f64::math::{Point as PPoint, Vector as PVec};
use parry3d_f64::query::details::intersection_test_cuboid_triangle;
use parry3d_f64::query::{PointQuery, Ray, RayCast};
use parry3d_f64::shape::{Cuboid, TriMesh, TriMeshFlags};
use regrasp_query::cell::{GripperModel, Obb};
use regrasp_query::math::{Point3, Pose, Real, Vector3};

/// The part, ready for box and ray queries, and the hand's fixed boxes.
pub struct HandCollider {
    mesh: TriMesh,
    lo: Vector3,
    hi: Vector3,
    /// The length of the approach, m: the open hand is swept back along -z by it.
    approach: Real,
    gripper: GripperModel,
    tolerance: Real,
}

/// The box `b` lengthened towards -z by `d` (its sweep along +z over the distance d).
fn swept(b: &Obb, d: Real) -> Obb {
    let mut out = *b;
    out.half.z += d / 2.0;
    out.pose.translation.vector -= out.pose.rotation * Vector3::new(0.0, 0.0, d / 2.0);
    out
}

/// The corners (min, max) of a box that is axis-aligned in its parent frame (the gripper's boxes in
/// the TCP frame are).
fn min_max(b: &Obb) -> (Vector3, Vector3) {
    let c = b.pose.translation.vector;
    (c - b.half, c + b.half)
}

impl HandCollider {
    /// Builds the TriMesh of `mesh` (`None` when it has no triangles or parry refuses it).
    pub fn new(mesh: &Mesh, gripper: &GripperModel, params: &GraspParams) -> Option<HandCollider> {
        let vertices: Vec<PPoint<Real>> = mesh.vertices.clone();
        let trimesh =
            TriMesh::with_flags(vertices, mesh.triangles.clone(), TriMeshFlags::ORIENTED).ok()?;
        let (lo, hi) = mesh.aabb();
        Some(HandCollider {
            mesh: trimesh,
            lo: lo.coords,
            hi: hi.coords,
            approach: params.open_approach_length,
            gripper: gripper.clone(),
            tolerance: params.contact_tolerance,
        })
    }

    /// The hand open to its pre-grasp width for jaw width `w`, swept back along the approach: base,
    /// fingers and pads (TCP frame).
    fn open(&self, w: Real) -> [Obb; 5] {
        self.gripper
            .boxes(self.gripper.open_width(w))
            .map(|b| swept(&b, self.approach))
    }

    /// The fingers and pads as they close from the pre-grasp width to jaw width `w`, without the base
    /// (the swept open base covers it): each box spans along y from its open to its closed place,
    /// the pads pulled back by the contact tolerance off their contact faces. A part anywhere in
    /// these boxes would stop a jaw before it reaches its contact, so the jaws close from outside:
    /// each pad touches the part where the closing line first meets it from that pad's side.
    fn closing(&self, w: Real) -> [Obb; 4] {
        let (closed, open) = (
            self.gripper.boxes(w),
            self.gripper.boxes(self.gripper.open_width(w)),
        );
        let sweep = |i: usize, pull: Real| {
            let (a, b) = (min_max(&closed[i]), min_max(&open[i]));
            let (mut lo, mut hi) = (a.0.inf(&b.0), a.1.sup(&b.1));
            // The contact face is the one nearer y = 0; pull it back by `pull`.
            if lo.y >= 0.0 {
                lo.y = (lo.y + pull).min(hi.y);
            } else {
                hi.y = (hi.y - pull).max(lo.y);
            }
            Obb::from_min_max(lo, hi)
        };
        let t = self.tolerance;
        [sweep(1, 0.0), sweep(2, 0.0), sweep(3, t), sweep(4, t)]
    }

    /// True when the hand at `object_t_tcp` hits the part: open on the approach, closing from
    /// the pre-grasp width, or closed at jaw width `w`.
    pub fn collides(&self, object_t_tcp: &Pose, w: Real) -> bool {
        let (open, closing) = (self.open(w), self.closing(w));
        open.iter()
            .chain(closing.iter())
            .any(|b| self.box_hits(&b.transformed(object_t_tcp)))
    }

    /// True when the box (object frame) crosses the surface or lies inside the part.
    ///
    /// The BVH is walked with an oriented-box-versus-node test (the six face axes): parry's own
    /// query culls with the box's axis-aligned bounds, which for a tilted box next to a
    /// tessellated cylinder admits dozens of long strip triangles per query.
    fn box_hits(&self, b: &Obb) -> bool {
        let r = b.pose.rotation.to_rotation_matrix();
        let reach = r.matrix().abs() * b.half;
        let c = b.pose.translation.vector;
        let (blo, bhi) = (c - reach, c + reach);
        if (0..3).any(|k| bhi[k] < self.lo[k] || blo[k] > self.hi[k]) {
            return false;
        }
        let cuboid = Cuboid::new(b.half);
        let mesh_in_box = b.pose.inverse();
        let axes = *r.matrix();
        let (cf, hf, reachf) = (c, b.half, reach);
        let overlaps = |node: &parry3d_f64::partitioning::BvhNode| {
            let (mins, maxs) = (node.mins(), node.maxs());
            let (nc, ne) = (
                (mins.coords + maxs.coords) * 0.5,
                (maxs.coords - mins.coords) * 0.5,
            );
            let d = nc - cf;
            (0..3).all(|k| d[k].abs() <= ne[k] + reachf[k])
                && (0..3).all(|k| {
                    let a = axes.column(k);
                    d.dot(&a).abs()
                        <= hf[k] + ne.x * a.x.abs() + ne.y * a.y.abs() + ne.z * a.z.abs()
                })
        };
        let crosses = self.mesh.bvh().leaves(overlaps).any(|t| {
            intersection_test_cuboid_triangle(&mesh_in_box, &cuboid, &self.mesh.triangle(t))
        });
        if crosses {
            return true;
        }
        let fits_inside = (0..3).all(|k| blo[k] >= self.lo[k] && bhi[k] <= self.hi[k]);
        fits_inside && self.mesh.contains_local_point(&PPoint::from(c))
    }

    /// The first surface hit along the ray from `origin` in direction `dir` (unit), within
    /// `max_dist`: (distance, triangle index).
    pub fn cast_ray(
        &self,
        origin: &Point3,
        dir: &Vector3,
        max_dist: Real,
    ) -> Option<(Real, usize)> {
        let ray = Ray::new(*origin, PVec::from(*dir));
        let hit = self
            .mesh
            .cast_local_ray_and_get_normal(&ray, max_dist, false)?;
        let n = self.mesh.indices().len() as u32;
        let tri = match hit.feature {
            parry3d_f64::shape::FeatureId::Face(id) => (id % n) as usize,
            _ => return None,
        };
        Some((hit.time_of_impact, tri))
    }
}
