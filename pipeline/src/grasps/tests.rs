//! Tests on hand-built solids with known answers; every grasp is re-checked by `check`.

use super::check::recheck;
use super::facets::segment_facets;
use super::solids::{cuboid, cylinder, el, screw, tube};
use super::*;
use crate::mesh::{validate, Mesh};
use regrasp_query::math::{Point3, Vector3};

pub(super) fn gripper() -> GripperModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/grippers/robotiq_2f85.toml");
    GripperModel::from_file(&path).expect("the reference gripper file parses")
}

/// Plans with `params` and re-checks every grasp; returns the set.
/// The curved grasps of a set.
fn curved(set: &GraspSet) -> Vec<&Grasp> {
    set.grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Curved)
        .collect()
}

pub(super) fn plan_checked(mesh: &Mesh, params: &GraspParams) -> GraspSet {
    let g = gripper();
    let set = plan_grasps(mesh, &g, params).expect("valid inputs");
    for (i, grasp) in set.grasps.iter().enumerate() {
        if let Err(e) = recheck(mesh, &g, params, grasp) {
            panic!(
                "grasp {i} ({:?}, source {}) fails the re-check: {e}",
                grasp.family, grasp.source
            );
        }
    }
    let s = &set.stats;
    assert_eq!(s.kept_facet + s.kept_curved, set.grasps.len() as u64);
    assert_eq!(
        s.candidates,
        s.rejected_coverage
            + s.rejected_collision
            + s.rejected_duplicate
            + s.kept_facet
            + s.kept_curved,
        "every candidate pose is kept or rejected once: {s:?}"
    );
    set
}

fn axis_y(g: &Grasp) -> Vector3 {
    g.object_t_tcp.rotation * Vector3::y()
}

fn axis_z(g: &Grasp) -> Vector3 {
    g.object_t_tcp.rotation * Vector3::z()
}

#[test]
fn solids_are_closed_and_outward() {
    for (name, mesh, volume) in [
        ("box", cuboid(0.04, 0.05, 0.06), 0.04 * 0.05 * 0.06),
        (
            "el",
            el(0.08, 0.06, 0.02, 0.03),
            (0.08 * 0.02 + 0.04 * 0.02) * 0.03,
        ),
        ("screw", screw(0.024, 0.01, 0.008, 0.1, 64), 0.0),
    ] {
        let v = validate(mesh).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!v.flipped, "{name} is outward-oriented");
        if volume > 0.0 {
            assert!(
                (v.mass.volume - volume).abs() < 1e-12,
                "{name} volume {}",
                v.mass.volume
            );
        }
    }
}

#[test]
fn facets_merge_coplanar_triangles_and_strips_of_a_cylinder_are_curved() {
    let p = GraspParams::default();
    let (f, of) = segment_facets(&cuboid(0.04, 0.05, 0.06), &p);
    assert_eq!(f.len(), 6);
    assert!(f.iter().all(|f| f.triangles.len() == 2 && !f.curved));
    assert_eq!(of.len(), 12);
    let (f, _) = segment_facets(&el(0.08, 0.06, 0.02, 0.03), &p);
    assert_eq!(f.len(), 8, "two L caps and six sides");
    let cap = f.iter().find(|f| f.normal.z > 0.99).unwrap();
    assert!((cap.area - 0.0024).abs() < 1e-12);
    let (f, _) = segment_facets(&cylinder(0.008, 0.1, 64), &p);
    assert_eq!(f.len(), 66);
    assert_eq!(
        f.iter().filter(|f| f.curved).count(),
        64,
        "side strips are 0.8 mm wide"
    );
}

#[test]
fn a_box_of_40_50_60_mm_is_grasped_across_all_three_axis_pairs() {
    let set = plan_checked(&cuboid(0.04, 0.05, 0.06), &GraspParams::default());
    for (k, width) in [(0, 0.04), (1, 0.05), (2, 0.06)] {
        let along: Vec<&Grasp> = set
            .grasps
            .iter()
            .filter(|g| axis_y(g)[k].abs() > 1.0 - 1e-9)
            .collect();
        assert!(along.len() >= 12, "axis {k}: {} grasps", along.len());
        assert!(along.iter().all(|g| (g.jaw_width - width).abs() < 1e-12));
        // Approaching perpendicular to a face is among the rotations sampled.
        assert!(along
            .iter()
            .any(|g| axis_z(g).iter().any(|c| (c.abs() - 1.0).abs() < 1e-9)));
    }
    assert!(set.grasps.iter().all(|g| g.family == GraspFamily::Facet));
    assert!(set
        .grasps
        .iter()
        .all(|g| (g.quality - 0.5f64.atan()).abs() < 1e-12));
    assert_eq!(set.stats.facet_pairs, 15);
    assert_eq!(set.stats.pairs_rejected_cone, 12);
}

#[test]
fn a_box_too_big_for_the_stroke_gets_no_grasp() {
    let set = plan_checked(&cuboid(0.084, 0.09, 0.1), &GraspParams::default());
    assert!(set.grasps.is_empty());
    assert_eq!(set.stats.pairs_rejected_stroke, 3);
    // The clearance counts: 84 mm fits an 85 mm stroke only without it.
    let p = GraspParams {
        clearance: 0.0,
        ..GraspParams::default()
    };
    let set = plan_checked(&cuboid(0.084, 0.09, 0.1), &p);
    assert!(
        !set.grasps.is_empty()
            && set
                .grasps
                .iter()
                .all(|g| (g.jaw_width - 0.084).abs() < 1e-12)
    );
}

#[test]
fn full_coverage_puts_every_pad_wholly_on_the_faces() {
    let g = gripper();
    let p = GraspParams {
        min_coverage: 1.0,
        ..GraspParams::default()
    };
    let (a, b, c) = (0.04, 0.05, 0.06);
    let set = plan_checked(&cuboid(a, b, c), &p);
    assert!(!set.grasps.is_empty());
    for grasp in &set.grasps {
        let w = grasp.jaw_width;
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let corner = Point3::new(
                        sx * g.pad_width / 2.0,
                        sy * w / 2.0,
                        sz * g.pad_length / 2.0,
                    );
                    let q = grasp.object_t_tcp * corner;
                    let inside = q.x.abs() <= a / 2.0 + 1e-9
                        && q.y.abs() <= b / 2.0 + 1e-9
                        && q.z.abs() <= c / 2.0 + 1e-9;
                    assert!(inside, "pad corner {q:?} leaves the box");
                }
            }
        }
    }
    let half = plan_checked(&cuboid(a, b, c), &GraspParams::default());
    assert!(
        half.grasps.len() > set.grasps.len(),
        "a lower coverage admits more poses"
    );
}

#[test]
fn an_l_is_grasped_across_its_caps_only_over_material() {
    let mesh = el(0.08, 0.06, 0.02, 0.03);
    let set = plan_checked(&mesh, &GraspParams::default());
    let caps: Vec<&Grasp> = set
        .grasps
        .iter()
        .filter(|g| axis_y(g).z.abs() > 1.0 - 1e-9)
        .collect();
    assert!(!caps.is_empty());
    let mid = |g: &Grasp| (g.contacts[0].coords + g.contacts[1].coords) * 0.5;
    for g in &caps {
        let c = mid(g);
        assert!(
            c.x <= 0.02 + 1e-9 || c.y <= 0.02 + 1e-9,
            "contacts' midpoint {c:?} lies in the notch"
        );
    }
    // Both arms are used.
    assert!(caps.iter().any(|g| mid(g).x > 0.04));
    assert!(caps.iter().any(|g| mid(g).y > 0.04));
}

#[test]
fn a_long_shank_gets_curved_grasps_across_its_axis_and_none_on_its_ends() {
    let mesh = cylinder(0.008, 0.1, 64);
    let set = plan_checked(&mesh, &GraspParams::default());
    let curved = curved(&set);
    assert!(curved.len() > 50, "{} curved grasps", curved.len());
    assert!(curved
        .iter()
        .all(|g| axis_y(g).z.abs() < 1e-9 && (g.jaw_width - 0.016).abs() < 2e-4));
    assert!(
        curved.iter().any(|g| axis_z(g).z.abs() < 1e-9),
        "approach orthogonal to the axis"
    );
    assert!(
        curved.iter().any(|g| axis_z(g).z < -1.0 + 1e-9),
        "approach along the axis from the top end"
    );
    assert!(
        curved.iter().any(|g| axis_z(g).z > 1.0 - 1e-9),
        "approach along the axis from the bottom end"
    );
    // Orthogonal approaches are spread around the axis.
    let mut sectors = [false; 8];
    for g in curved.iter().filter(|g| axis_z(g).z.abs() < 1e-9) {
        let z = axis_z(g);
        sectors[((z.y.atan2(z.x) + std::f64::consts::PI) / std::f64::consts::TAU * 8.0) as usize
            % 8] = true;
    }
    assert!(
        sectors.iter().all(|&s| s),
        "approach directions around the axis: {sectors:?}"
    );
    assert!(
        set.grasps.iter().all(|g| axis_y(g).z.abs() < 0.5),
        "no pads on the two end faces (100 mm)"
    );
    let short = plan_checked(&cylinder(0.008, 0.05, 64), &GraspParams::default());
    let ends = short
        .grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Facet && axis_y(g).z.abs() > 1.0 - 1e-9);
    assert!(
        ends.count() > 0,
        "a 50 mm shank is grasped by its end faces"
    );
}

#[test]
fn a_screw_gets_head_and_shank_grasps_and_the_shank_is_not_approached_through_the_head() {
    // Head corners at 17 mm from the axis: wider than the gap between the closed fingers.
    let mesh = screw(0.03, 0.01, 0.008, 0.1, 64);
    let set = plan_checked(&mesh, &GraspParams::default());
    assert!(
        set.stats.kept_facet > 0 && set.stats.kept_curved > 0,
        "{:?}",
        set.stats
    );
    for g in set
        .grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Curved)
    {
        let z = axis_z(g);
        // An approach along the axis from below would put the head between the fingers.
        assert!(z.z < 0.9, "shank grasp approached from the head end");
    }
    assert!(set
        .grasps
        .iter()
        .any(|g| g.family == GraspFamily::Curved && axis_z(g).z < -1.0 + 1e-9));
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let mesh = screw(0.024, 0.01, 0.008, 0.1, 64);
    let g = gripper();
    let p = GraspParams::default();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| plan_grasps(&mesh, &g, &p).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert!(!one.grasps.is_empty());
    assert_eq!(one, two);
    let other_seed = plan_grasps(&mesh, &g, &GraspParams { seed: 2.0, ..p }).unwrap();
    assert_ne!(
        one.grasps, other_seed.grasps,
        "the seed drives the curved sampler"
    );
}

#[test]
fn duplicates_and_pad_swapped_twins_are_dropped() {
    let set = plan_checked(&cuboid(0.04, 0.05, 0.06), &GraspParams::default());
    let n = set.grasps.len();
    let mut twice = set.grasps.clone();
    for g in &set.grasps {
        let mut t = g.clone();
        t.contacts.swap(0, 1);
        t.normals.swap(0, 1);
        t.object_t_tcp *= regrasp_query::math::Pose::rotation(Vector3::z() * std::f64::consts::PI);
        twice.push(t);
    }
    let (kept, dropped) = dedup::dedup(twice, 0.001, 0.05);
    assert_eq!((kept.len(), dropped as usize), (n, n));
    assert_eq!(kept, set.grasps);
}

#[test]
fn parameters_are_declared_once_and_checked() {
    let p = GraspParams::default();
    let names: Vec<&str> = p.describe().iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        DECLARATIONS.iter().map(|d| d.name).collect::<Vec<_>>()
    );
    assert!(DECLARATIONS
        .iter()
        .all(|d| d.default >= d.min && d.default <= d.max && !d.doc.is_empty()));
    let mut q = p;
    q.set("facet_spacing", 0.004).unwrap();
    assert_eq!(q.facet_spacing, 0.004);
    assert!(matches!(
        q.set("spacing", 1.0),
        Err(GraspError::UnknownParam { .. })
    ));
    q.set("facet_spacing", -1.0).unwrap();
    q.set("seed", 1.5).unwrap();
    let err = plan_grasps(&cuboid(0.04, 0.05, 0.06), &gripper(), &q)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("facet_spacing = -1") && err.contains("seed = 1.5"),
        "{err}"
    );
    let bad = Mesh {
        vertices: vec![Point3::new(f64::NAN, 0.0, 0.0)],
        triangles: vec![[0, 0, 0]],
    };
    assert!(matches!(
        plan_grasps(&bad, &gripper(), &p),
        Err(GraspError::BadMesh { .. })
    ));
    assert!(plan_grasps(&Mesh::default(), &gripper(), &p)
        .unwrap()
        .grasps
        .is_empty());
}

#[test]
fn the_open_fingers_must_pass_the_neighbouring_prong_of_a_u() {
    // A U in the xy plane, 30 mm thick: prongs 10 mm wide, `gap` apart, on a 15 mm base.
    let u = |gap: f64| {
        let w = 0.02 + gap;
        let poly = [
            (0.0, 0.0),
            (w, 0.0),
            (w, 0.06),
            (w - 0.01, 0.06),
            (w - 0.01, 0.015),
            (0.01, 0.015),
            (0.01, 0.06),
            (0.0, 0.06),
        ];
        super::solids::prism(&poly, 0.0, 0.03).unwrap()
    };
    let across_left_prong = |set: &GraspSet| {
        set.grasps
            .iter()
            .filter(|g| axis_y(g).x.abs() > 1.0 - 1e-9 && (g.jaw_width - 0.01).abs() < 1e-9)
            .filter(|g| g.object_t_tcp.translation.vector.x < 0.01)
            .count()
    };
    // The hand opens 20 mm wider than the 10 mm prong before it closes: its fingers then reach
    // 15 to 33.35 mm from the TCP at the prong's middle, and 5 to 23.35 mm once closed. A 20 mm
    // gap puts the far prong 25 mm from the TCP: where the fingers open, not where they close.
    assert_eq!(gripper().pregrasp_opening, 0.02);
    let narrow = plan_checked(&u(0.02), &GraspParams::default());
    assert_eq!(across_left_prong(&narrow), 0);
    assert!(
        narrow
            .grasps
            .iter()
            .any(|g| g.object_t_tcp.translation.vector.x < 0.01),
        "the prong is still grasped"
    );
    let wide = plan_checked(&u(0.035), &GraspParams::default());
    assert!(
        across_left_prong(&wide) > 0,
        "with a 35 mm gap the open fingers pass"
    );
}

#[test]
fn contacts_are_sampled_from_the_pads_centre_to_near_the_fingertips() {
    let g = gripper();
    let p = GraspParams::default();
    let depths = p.contact_depths(&g);
    assert_eq!(depths.len(), 3);
    assert!((depths[2] - (g.pad_length / 2.0 - p.tip_margin)).abs() < 1e-15);
    let set = plan_checked(&cuboid(0.04, 0.05, 0.06), &p);
    for &d in &depths {
        let at: Vec<&Grasp> = set
            .grasps
            .iter()
            .filter(|x| (x.contact_depth - d).abs() < 1e-12)
            .collect();
        assert!(!at.is_empty(), "no grasp at depth {d}");
        // The TCP lies `d` behind the contacts' midpoint along the approach.
        for x in at {
            let mid = Point3::from((x.contacts[0].coords + x.contacts[1].coords) * 0.5);
            let back = mid - axis_z(x) * d;
            assert!((back.coords - x.object_t_tcp.translation.vector).norm() < 1e-12);
        }
    }
    // One depth gives the pads' centre only, and a third of the candidates.
    let one = plan_checked(
        &cuboid(0.04, 0.05, 0.06),
        &GraspParams {
            depth_samples: 1.0,
            ..p
        },
    );
    assert!(one.grasps.iter().all(|x| x.contact_depth == 0.0));
    assert_eq!(one.stats.candidates * 3, set.stats.candidates);
}

#[test]
fn a_thin_plate_lying_low_is_grasped_near_the_fingertips_but_not_at_the_pads_centre_from_its_top() {
    // A 10 mm thick, 60 x 60 mm plate; grasps across its 60 mm sides approached from its top face
    // (approach -z) have contacts 5 mm below the top: with the contacts at the pads' centre the
    // fingertips reach 18.75 mm below them, far under the plate's bottom face. The pads grip the
    // 10 mm side over its whole height: the coverage asked of them is of what a pad can cover.
    let set = plan_checked(&cuboid(0.06, 0.06, 0.01), &GraspParams::default());
    let from_top: Vec<&Grasp> = set
        .grasps
        .iter()
        .filter(|x| axis_z(x).z < -1.0 + 1e-9 && axis_y(x).z.abs() < 1e-9)
        .collect();
    assert!(!from_top.is_empty());
    let tip = |x: &Grasp| (x.object_t_tcp * Point3::new(0.0, 0.0, gripper().pad_length / 2.0)).z;
    let deepest = from_top.iter().map(|x| x.contact_depth).fold(0.0, f64::max);
    assert!(deepest > 0.015, "fingertip contacts are sampled: {deepest}");
    // The fingertips of the fingertip grasps reach less far below the plate than the centred ones.
    let reach = |d: f64| {
        from_top
            .iter()
            .filter(|x| (x.contact_depth - d).abs() < 1e-12)
            .map(|x| tip(x))
            .fold(f64::INFINITY, f64::min)
    };
    assert!(
        reach(deepest) > reach(0.0) + 0.015,
        "{} vs {}",
        reach(deepest),
        reach(0.0)
    );
}

#[test]
fn a_thin_walled_tube_is_grasped_from_outside_and_never_through_its_wall() {
    // 40 mm outside, 2 mm wall, 60 mm long, 64 sides: the first surface along an outer sample's
    // inward normal is the bore wall; the jaws close on the far outer wall instead.
    let (r, bore) = (0.02, 0.018);
    let mesh = tube(r, bore, 0.06, 64);
    let v = validate(mesh.clone()).expect("the tube is a closed solid");
    assert!(!v.flipped);
    let set = plan_checked(&mesh, &GraspParams::default());
    let curved = curved(&set);
    assert!(curved.len() >= 100, "{} curved grasps", curved.len());
    let radial = |p: &Point3| p.coords.xy().norm();
    for g in &set.grasps {
        for (c, n) in g.contacts.iter().zip(&g.normals) {
            // A contact on the bore wall (normal towards the axis) needs a pad in the 36 mm bore,
            // where the 22 mm wide pad does not fit.
            let on_bore = radial(c) < bore + 1e-4 && n.xy().dot(&c.coords.xy()) < 0.0;
            assert!(!on_bore, "a contact on the bore wall at {c:?}");
        }
    }
    assert!(
        curved.iter().all(|g| g.jaw_width > 2.0 * bore),
        "across the whole tube"
    );
}

#[test]
fn a_jaw_cannot_pass_through_material_to_reach_its_contact() {
    // Two 10 mm plates 20 mm apart along y (a "sandwich" joined by a bridge at one end): a grasp
    // of the near plate alone would need the far jaw to close through the far plate.
    let poly = [
        (0.0, 0.0),
        (0.06, 0.0),
        (0.06, 0.04),
        (0.0, 0.04),
        (0.0, 0.03),
        (0.05, 0.03),
        (0.05, 0.01),
        (0.0, 0.01),
    ];
    let mesh = super::solids::prism(&poly, 0.0, 0.03).unwrap();
    let set = plan_checked(&mesh, &GraspParams::default());
    let across_one_plate = set
        .grasps
        .iter()
        .filter(|g| axis_y(g).y.abs() > 1.0 - 1e-9 && (g.jaw_width - 0.01).abs() < 1e-9)
        .count();
    assert_eq!(across_one_plate, 0, "a pad would sit between the plates");
    assert!(
        set.grasps
            .iter()
            .any(|g| axis_y(g).y.abs() > 1.0 - 1e-9 && (g.jaw_width - 0.04).abs() < 1e-9),
        "across both plates"
    );
}
