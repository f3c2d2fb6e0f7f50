//! Property tests on seeded random boxes and prisms in random poses: every grasp passes the
//! independent re-check, and box axes are grasped exactly when their width fits the stroke.

use super::solids::{cuboid, prism, regular_polygon};
use super::tests::plan_checked;
use super::GraspParams;
use crate::mesh::Mesh;
use regrasp_query::math::{Pose, Vector3};
use regrasp_query::rng::SplitMix64;

fn moved(mesh: Mesh, pose: &Pose) -> Mesh {
    Mesh {
        vertices: mesh.vertices.iter().map(|v| pose * v).collect(),
        triangles: mesh.triangles,
    }
}

fn random_pose(r: &mut SplitMix64) -> Pose {
    let mut u = || r.next_f64() * 2.0 - 1.0;
    Pose::new(
        Vector3::new(u(), u(), u()) * 0.05,
        Vector3::new(u(), u(), u()) * 3.0,
    )
}

#[test]
fn random_boxes_are_grasped_along_exactly_the_axes_that_fit() {
    let mut r = SplitMix64::new(20240611);
    let p = GraspParams::default();
    let max_width = 0.085 - p.clearance;
    for case in 0..10 {
        let sides = [0; 3].map(|_| 0.012 + r.next_f64() * 0.09);
        let pose = random_pose(&mut r);
        let set = plan_checked(&moved(cuboid(sides[0], sides[1], sides[2]), &pose), &p);
        for (k, &side) in sides.iter().enumerate() {
            let axis = pose.rotation * Vector3::ith(k, 1.0);
            let n = set
                .grasps
                .iter()
                .filter(|g| (g.object_t_tcp.rotation * Vector3::y()).dot(&axis).abs() > 1.0 - 1e-9)
                .count();
            if side <= max_width - 1e-9 {
                assert!(
                    n > 0,
                    "case {case}: sides {sides:?}: no grasp across axis {k}"
                );
            } else {
                assert_eq!(
                    n, 0,
                    "case {case}: sides {sides:?}: axis {k} is wider than the stroke"
                );
            }
        }
        assert_eq!(
            set.grasps.len() as u64,
            set.stats.kept_facet,
            "a box has no curved region"
        );
    }
}

#[test]
fn random_prisms_give_only_grasps_that_pass_the_recheck() {
    let mut r = SplitMix64::new(77);
    let p = GraspParams::default();
    let mut total = 0;
    for _ in 0..8 {
        let sides = 3 + (r.next_f64() * 6.0) as usize;
        let radius = 0.01 + r.next_f64() * 0.04;
        let height = 0.01 + r.next_f64() * 0.08;
        let outline = regular_polygon(radius, sides, r.next_f64());
        let mesh = prism(&outline, 0.0, height).expect("a regular polygon is simple");
        let set = plan_checked(&moved(mesh, &random_pose(&mut r)), &p);
        if height <= 0.085 - p.clearance {
            assert!(
                set.grasps
                    .iter()
                    .any(|g| (g.jaw_width - height).abs() < 1e-9),
                "caps of height {height}"
            );
        }
        total += set.grasps.len();
    }
    assert!(total > 100, "{total} grasps over all prisms");
}
