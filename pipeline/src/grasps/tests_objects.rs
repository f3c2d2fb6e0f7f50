//! The eight objects of `assets/objects.toml`, loaded as the stage loads them: every grasp passes
//! the independent re-check, and the screw and the lid are grasped the way the paper describes.

use super::tests::plan_checked;
use super::{GraspFamily, GraspParams, GraspSet};
use crate::assets::Manifest;
use crate::mesh::{load_mesh, Mesh};
use regrasp_query::math::Vector3;

fn object(name: &str) -> Mesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/objects.toml");
    let manifest = Manifest::from_file(&path).expect("the object manifest parses");
    let entry = manifest
        .get(name)
        .unwrap_or_else(|| panic!("{name} is in the manifest"));
    load_mesh(&entry.mesh_path, entry.unit)
        .expect("the committed mesh loads")
        .mesh
}

fn y_of(g: &super::Grasp) -> Vector3 {
    g.object_t_tcp.rotation * Vector3::y()
}

fn z_of(g: &super::Grasp) -> Vector3 {
    g.object_t_tcp.rotation * Vector3::z()
}

#[test]
fn every_object_gets_grasps_that_pass_the_recheck() {
    for name in ["el", "tmodel", "cross", "3t", "3ts", "3t2s"] {
        let set = plan_checked(&object(name), &GraspParams::default());
        assert!(
            set.grasps.len() > 300,
            "{name}: {} grasps",
            set.grasps.len()
        );
        assert_eq!(set.stats.kept_curved, 0, "{name} has no curved region");
    }
}

#[test]
fn the_screw_shank_is_grasped_around_its_axis_and_from_its_tip_but_not_through_the_head() {
    let mesh = object("screw");
    let set: GraspSet = plan_checked(&mesh, &GraspParams::default());
    // The head is the end whose vertices lie farthest from the axis.
    let widest = mesh
        .vertices
        .iter()
        .max_by(|a, b| a.coords.xy().norm().total_cmp(&b.coords.xy().norm()))
        .unwrap();
    let head_side = widest.z.signum();
    let shank: Vec<_> = set
        .grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Curved)
        .collect();
    assert!(shank.len() > 500, "{} shank grasps", shank.len());
    assert!(
        set.stats.kept_facet > 0,
        "the hexagon head is grasped across its flats"
    );
    assert!(
        shank.iter().all(|g| y_of(g).z.abs() < 1e-6),
        "shank contacts face each other radially"
    );
    assert!(
        shank.iter().any(|g| z_of(g).z.abs() < 1e-6),
        "approach orthogonal to the axis"
    );
    // From the tip the hand moves towards the head: approach z has the head's sign.
    assert!(
        shank.iter().any(|g| z_of(g).z * head_side > 1.0 - 1e-6),
        "approach from the tip end"
    );
    assert!(
        !shank.iter().any(|g| z_of(g).z * head_side < -0.9),
        "approach from the head end"
    );
    let (lo, hi) = mesh.aabb();
    assert!(hi.z - lo.z > 0.085, "the screw is longer than the stroke");
    assert!(set.grasps.iter().all(|g| g.jaw_width < 0.085));
}

#[test]
fn the_lid_is_grasped_by_its_rim_and_by_its_knob() {
    let set = plan_checked(&object("1t1p"), &GraspParams::default());
    let rim = set
        .grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Facet && (g.jaw_width - 0.01).abs() < 1e-6);
    assert!(
        rim.count() > 100,
        "pads on the disc's two faces near the rim"
    );
    let knob: Vec<_> = set
        .grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Curved)
        .collect();
    assert!(
        !knob.is_empty() && knob.iter().all(|g| (g.jaw_width - 0.024).abs() < 3e-4),
        "across the knob"
    );
}
