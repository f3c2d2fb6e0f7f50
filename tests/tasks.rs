//! Measured poses of the real parts snap to their resting pose: every plane placement of the
//! paper's eight objects and of the catalogue, carried to seeded table poses and disturbed by up
//! to 2 mm and 2 degrees (a camera's error), snaps back to its placement; tilted by 10 degrees
//! it is refused, naming the nearest placement, unless another resting pose really is within the
//! tolerance (judged here from the placements' down directions, by brute force).

use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::mesh::load_mesh;
use regrasp_pipeline::placements::{plane_placements, Part, PlacementParams, Support};
use regrasp_pipeline::reach::part_box;
use regrasp_query::ids::PlacementId;
use regrasp_query::math::{Point3, Pose, Vector3};
use regrasp_query::planner::TablePose;
use regrasp_query::rng::SplitMix64;
use regrasp_query::store::{ObjectData, PlacementData};
use regrasp_query::task::{snap, Tolerance};
use std::f64::consts::{PI, TAU};

/// The part's plane placements as the planner holds them.
fn object_data(manifest: &Manifest, name: &str) -> ObjectData {
    let entry = manifest.get(name).unwrap();
    let solid = load_mesh(&entry.mesh_path, entry.unit).expect("the committed mesh loads");
    let params = PlacementParams::default();
    let part = Part::new(&solid.mesh, &solid.mass, &params).expect("the part is placeable");
    let placements = plane_placements(&part, &params)
        .0
        .iter()
        .map(|p| PlacementData {
            support: Support::Plane,
            station_t_object: p.station_t_object,
            fixed_grasp: None,
        })
        .collect();
    ObjectData {
        id: 0,
        name: name.into(),
        part_box: part_box(&solid.mesh),
        grasps: Vec::new(),
        placements,
        usable: Vec::new(),
        ks: vec![0],
    }
}

fn unit(rng: &mut SplitMix64) -> Vector3 {
    loop {
        let v = Vector3::new(
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
        );
        if (0.1..=1.0).contains(&v.norm()) {
            return v.normalize();
        }
    }
}

/// `pose` turned by `angle` about `axis` through the part box's centre.
fn turned(pose: &Pose, centre: &Point3, axis: Vector3, angle: f64) -> Pose {
    let c = pose * centre;
    Pose::translation(c.x, c.y, c.z)
        * Pose::rotation(axis * angle)
        * Pose::translation(-c.x, -c.y, -c.z)
        * pose
}

fn down(pose: &Pose) -> Vector3 {
    pose.rotation.inverse() * -Vector3::z()
}

#[test]
fn disturbed_resting_poses_of_every_part_snap_back_and_tilted_ones_are_refused() {
    let tol = Tolerance::default();
    let mut rng = SplitMix64(2026);
    let (mut snapped, mut refused, mut near_other) = (0usize, 0usize, 0usize);
    for file in ["assets/objects.toml", "assets/catalogue.toml"] {
        let manifest = Manifest::from_file(&regrasp::root().join(file)).unwrap();
        for entry in manifest.objects() {
            let o = object_data(&manifest, &entry.name);
            let centre = Point3::from(o.part_box.pose.translation.vector);
            for (i, p) in o.placements.iter().enumerate() {
                for _ in 0..25 {
                    let truth = TablePose {
                        placement: PlacementId(i as u32),
                        x: 0.2 + 0.6 * rng.next_f64(),
                        y: -0.4 + 0.8 * rng.next_f64(),
                        yaw: (rng.next_f64() * 2.0 - 1.0) * PI,
                    };
                    let rest = truth.world_t_object(&p.station_t_object);
                    let shift = unit(&mut rng) * 0.002 * rng.next_f64();
                    let axis = unit(&mut rng);
                    let measured = Pose::translation(shift.x, shift.y, shift.z)
                        * turned(&rest, &centre, axis, 2f64.to_radians() * rng.next_f64());
                    let s = snap(&o, &measured, &tol).unwrap_or_else(|n| {
                        panic!("{} placement {i}: refused, nearest {n:?}", entry.name)
                    });
                    assert_eq!(
                        s.pose.placement, truth.placement,
                        "{} placement {i}",
                        entry.name
                    );
                    // The snapped pose is the measured one to within the disturbance: its box
                    // centre within 2 mm plus the tilt's effect on height, its rotation within 2 deg
                    // (the tilt removed, the yaw kept).
                    let back = s.pose.world_t_object(&p.station_t_object);
                    assert!(
                        (back * centre - measured * centre).norm() < 0.002 + 0.004,
                        "{} placement {i}: {s:?}",
                        entry.name
                    );
                    assert!(
                        back.rotation.angle_to(&measured.rotation) <= 2f64.to_radians() + 1e-9,
                        "{} placement {i}",
                        entry.name
                    );
                    assert!(
                        back.rotation.angle_to(&rest.rotation) <= 2f64.to_radians() + 1e-9,
                        "{} placement {i}",
                        entry.name
                    );
                    snapped += 1;
                }
                // Tilted 10 degrees about a horizontal axis: refused, unless another resting pose
                // is within the tolerance (then it snaps to that one).
                for _ in 0..10 {
                    let rest = TablePose {
                        placement: PlacementId(i as u32),
                        x: 0.5,
                        y: 0.0,
                        yaw: rng.next_f64() * TAU,
                    }
                    .world_t_object(&p.station_t_object);
                    let a = rng.next_f64() * TAU;
                    let tilted = turned(
                        &rest,
                        &centre,
                        Vector3::new(a.cos(), a.sin(), 0.0),
                        10f64.to_radians(),
                    );
                    let d = down(&tilted);
                    let angles: Vec<f64> = o
                        .placements
                        .iter()
                        .map(|q| d.angle(&down(&q.station_t_object)))
                        .collect();
                    let nearest = (0..angles.len())
                        .min_by(|&x, &y| angles[x].total_cmp(&angles[y]))
                        .unwrap();
                    match snap(&o, &tilted, &tol) {
                        Err(Some(n)) => {
                            assert!(
                                angles[nearest] > tol.angle - 1e-9 || (n.height.abs() > tol.height),
                                "{} placement {i}: refused though {nearest} is {:.2} deg away",
                                entry.name,
                                angles[nearest].to_degrees()
                            );
                            assert_eq!(
                                n.placement,
                                PlacementId(nearest as u32),
                                "{} placement {i}",
                                entry.name
                            );
                            refused += 1;
                        }
                        Ok(s) => {
                            assert_ne!(
                                s.pose.placement,
                                PlacementId(i as u32),
                                "{} placement {i}: a 10 deg tilt snapped back",
                                entry.name
                            );
                            assert!(angles[s.pose.placement.0 as usize] <= tol.angle + 1e-9);
                            near_other += 1;
                        }
                        Err(None) => panic!("{} has plane placements", entry.name),
                    }
                }
            }
        }
    }
    assert!(snapped > 1500, "{snapped} disturbed poses");
    // Most 10-degree tilts land near no other resting pose.
    assert!(
        refused > 9 * near_other,
        "{refused} refused, {near_other} near another placement"
    );
}
