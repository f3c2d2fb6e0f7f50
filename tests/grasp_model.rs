//! The grasp model as a real 2F-85 makes it, re-checked on the parts of the manifests without the
//! stages' own tests: for every usable (plane placement, grasp) pair the hand's pads and fingers,
//! closed and open on the approach, are sampled densely as points and every point must be above
//! the table; the contacts lie on the pads at the recorded depth; every plane placement that a
//! parallel gripper can pick keeps enough usable grasps.

use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::grasps::check::recheck;
use regrasp_pipeline::grasps::{plan_grasps, Grasp, GraspParams};
use regrasp_pipeline::mesh::load_mesh;
use regrasp_pipeline::placements::unpickable::{closing_lines, why_unpickable};
use regrasp_pipeline::placements::{
    plane_placements, usable_grasps, GraspRef, Part, PlacementParams,
};
use regrasp_query::cell::Cell;
use regrasp_query::math::{Point3, Pose, Real, Vector3};

fn cell() -> Cell {
    Cell::from_file(&regrasp::root().join("assets/cells/default.toml"))
        .expect("the default cell loads")
}

/// The hand of a grasp as axis-aligned boxes (min, max) in the TCP frame, built from the gripper's
/// dimensions alone: the two pads and the two fingers closed at `w`, and the same four open to the
/// pre-grasp width and drawn back along the approach by `approach`, and the base.
fn hand_boxes(cell: &Cell, w: Real) -> Vec<(Vector3, Vector3)> {
    let g = &cell.gripper;
    let palm = g.base_z - g.tcp_offset;
    let h = g.pad_length / 2.0;
    let d = cell.approach_distance;
    let mut out = vec![(
        Vector3::new(-g.base_x / 2.0, -g.base_y / 2.0, -g.tcp_offset - d),
        Vector3::new(g.base_x / 2.0, g.base_y / 2.0, palm),
    )];
    let open = (w + g.pregrasp_opening).min(g.stroke_max);
    for (width, back) in [(w, 0.0), (open, d)] {
        for s in [-1.0, 1.0] {
            let side = |a: Real, b: Real| if s > 0.0 { (a, b) } else { (-b, -a) };
            let (p0, p1) = side(width / 2.0, width / 2.0 + g.pad_thickness);
            out.push((
                Vector3::new(-g.pad_width / 2.0, p0, -h - back),
                Vector3::new(g.pad_width / 2.0, p1, h),
            ));
            let (f0, f1) = side(
                width / 2.0 + g.pad_thickness,
                width / 2.0 + g.pad_thickness + g.finger_thickness,
            );
            out.push((
                Vector3::new(-g.finger_width / 2.0, f0, palm - back),
                Vector3::new(g.finger_width / 2.0, f1, h),
            ));
        }
    }
    out
}

/// The lowest point of a dense grid (9 per axis, faces and inside) over the hand boxes at
/// `world_t_tcp`, m above the table.
fn lowest_sample(cell: &Cell, world_t_tcp: &Pose, w: Real) -> Real {
    let n = 8;
    let mut lowest = Real::INFINITY;
    for (lo, hi) in hand_boxes(cell, w) {
        for i in 0..=n {
            for j in 0..=n {
                for k in 0..=n {
                    let f = |m: usize, a: Real, b: Real| a + (b - a) * m as Real / n as Real;
                    let p = Point3::new(f(i, lo.x, hi.x), f(j, lo.y, hi.y), f(k, lo.z, hi.z));
                    lowest = lowest.min((world_t_tcp * p).z);
                }
            }
        }
    }
    lowest
}

/// One part's grasps and the usable grasps of each of its plane placements.
struct Planned {
    mesh: regrasp_pipeline::mesh::Mesh,
    grasps: Vec<Grasp>,
    /// Usable grasp ids, per plane placement.
    per_placement: Vec<Vec<usize>>,
    /// Why each placement without a usable grasp has none.
    unpickable: Vec<String>,
}

/// Plans the grasps and plane placements of `name` from `manifest`; every usable pair is
/// re-checked against the table by dense sampling.
fn plane_usable(manifest: &str, name: &str) -> Planned {
    let manifest =
        Manifest::from_file(&regrasp::root().join(manifest)).expect("the manifest parses");
    let entry = manifest
        .get(name)
        .unwrap_or_else(|| panic!("{name} is in the manifest"));
    let solid = load_mesh(&entry.mesh_path, entry.unit).expect("the committed mesh loads");
    let cell = cell();
    let params = GraspParams::default();
    let set = plan_grasps(&solid.mesh, &cell.gripper, &params).expect("grasps plan");
    let pp = PlacementParams::default();
    let part = Part::new(&solid.mesh, &solid.mass, &pp).expect("the part is placeable");
    let (placements, _) = plane_placements(&part, &pp);
    let refs = GraspRef::all(&set.grasps);
    let (usable, _) = usable_grasps(&cell, &placements, &refs, &pp).expect("usable grasps");
    let mut per = vec![Vec::new(); placements.len()];
    for u in &usable {
        let g = &set.grasps[u.grasp as usize];
        let world_t_tcp = placements[u.placement as usize].station_t_object * g.object_t_tcp;
        let low = lowest_sample(&cell, &world_t_tcp, g.jaw_width);
        assert!(
            low > 0.0,
            "{name}: placement {} grasp {}: a hand sample is {low} m above the table",
            u.placement,
            u.grasp
        );
        per[u.placement as usize].push(u.grasp as usize);
    }
    let lines = closing_lines(&set.grasps);
    let unpickable = (0..placements.len())
        .filter(|&i| per[i].is_empty())
        .map(|i| why_unpickable(i as u32, &placements[i], &solid.mesh.vertices, &lines).to_string())
        .collect();
    Planned {
        mesh: solid.mesh,
        grasps: set.grasps,
        per_placement: per,
        unpickable,
    }
}

/// The contacts of `g` in its TCP frame sit on the pads at the recorded depth.
fn assert_on_pads(cell: &Cell, name: &str, i: usize, g: &Grasp) {
    let inv = g.object_t_tcp.inverse();
    for (c, y) in [
        (g.contacts[0], -g.jaw_width / 2.0),
        (g.contacts[1], g.jaw_width / 2.0),
    ] {
        let l = inv * c;
        assert!(
            (l - Point3::new(0.0, y, g.contact_depth)).norm() < 1e-9,
            "{name}: grasp {i}: contact at {l:?}"
        );
        assert!(
            l.z.abs() <= cell.gripper.pad_length / 2.0 && l.x.abs() <= cell.gripper.pad_width / 2.0,
            "{name}: grasp {i}: contact off the pad at {l:?}"
        );
    }
}

/// Plans every part of `manifest` and returns, per part, the usable-grasp count of each plane
/// placement; asserts the per-grasp properties on the way.
fn counts_of(manifest: &str, names: &[&str]) -> Vec<(String, Vec<usize>)> {
    let cell = cell();
    let mut out = Vec::new();
    for &name in names {
        let Planned {
            mesh,
            grasps,
            per_placement,
            unpickable,
        } = plane_usable(manifest, name);
        for u in &unpickable {
            eprintln!("{name}: {u}");
        }
        for (i, g) in grasps.iter().enumerate() {
            assert_on_pads(&cell, name, i, g);
        }
        // The independent contact, normal, cone and hand re-check on a spread of the grasps.
        let step = (grasps.len() / 200).max(1);
        for (i, grasp) in grasps.iter().enumerate().step_by(step) {
            if let Err(e) = recheck(&mesh, &cell.gripper, &GraspParams::default(), grasp) {
                panic!("{name}: grasp {i} fails the re-check: {e}");
            }
        }
        if manifest.contains("catalogue") {
            assert!(grasps.len() >= 100, "{name}: {} grasps", grasps.len());
        }
        out.push((
            name.to_string(),
            per_placement.iter().map(|u| u.len()).collect(),
        ));
    }
    out
}

/// The resting poses that the 2F-85 cannot pick from the table, with the geometric reason; any
/// other plane placement must keep at least 20 usable grasps.
const UNPICKABLE: &[(&str, u32, &str)] = &[
    ("3t2s", 0, "lying flat: the arms' parallel sides are 5 mm stubs with the webs right behind them, so no pad reaches them from above; only side approaches close level, and the hand's base then meets the table"),
    ("3t2s", 1, "the same, on its other face"),
    ("1t1p", 4, "upside down on its knob: the rim is 25 mm above the table, and a finger under it, opened 10 mm beyond the rim for the approach, needs 28 mm"),
    ("washer_m16", 0, "lying flat: 3 mm thick, so its contacts are lower than the 3 mm tip margin plus the 1 mm table clearance that the fingertips need"),
    ("washer_m16", 1, "the same, on its other face"),
    ("door_wedge", 2, "lying on a triangular side: its only faces that close level are the two tapered faces, 20.6 deg apart, which a flat pad touches only at its edge (not modelled)"),
    ("door_wedge", 3, "the same, on its other side"),
];

/// Asserts the floors over `counts`: a placement is in [`UNPICKABLE`] exactly when it has no
/// usable grasp, and every other one has at least 20.
fn assert_floors(counts: &[(String, Vec<usize>)]) {
    let mut wrong = Vec::new();
    for (name, per) in counts {
        for (p, &n) in per.iter().enumerate() {
            let exempt = UNPICKABLE
                .iter()
                .any(|(o, q, _)| o == name && *q as usize == p);
            if (exempt && n != 0) || (!exempt && n < 20) {
                wrong.push(format!(
                    "{name} plane placement {p}: {n} usable grasps{}",
                    if exempt {
                        " (listed as unpickable)"
                    } else {
                        ""
                    }
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}\nall: {counts:?}");
}

#[test]
fn every_plane_placement_of_the_paper_objects_keeps_twenty_usable_grasps_clear_of_the_table() {
    let names = [
        "el", "tmodel", "cross", "3t", "3ts", "3t2s", "1t1p", "screw",
    ];
    assert_floors(&counts_of("assets/objects.toml", &names));
}

#[test]
fn the_catalogue_parts_get_a_hundred_grasps_and_every_pickable_resting_pose_is_picked() {
    let names = [
        "nut_m16",
        "washer_m16",
        "tube_40x2",
        "angle_bracket",
        "stepped_shaft",
        "door_wedge",
    ];
    let counts = counts_of("assets/catalogue.toml", &names);
    assert_floors(&counts);
}
