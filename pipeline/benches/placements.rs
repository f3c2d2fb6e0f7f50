//! Benchmark of the placements stage on the eight objects of `assets/objects.toml` (loaded,
//! validated and converted from mm as the stage does) at the reference cell, with the grasps the
//! grasp stage plans for each object (their planning is not timed).
//!
//! Per object it times the whole stage in its widest form, which covers every k: plane and pin
//! placements, one gripper placement per grasp (any k's representatives are a subset of them),
//! and the usable robot grasps, all grasps at every placement. It then times the per-k form the
//! graph needs (the k representatives as fixed grasps and as robot grasps, for each k of `KS`).
//! Counts per support, rejection reasons, and the best of two runs in ms.
//!
//! Then the whole stage on a 200,000-triangle part ([`big_part`]).
//!
//! Run: `cargo bench -p regrasp-pipeline --bench placements` (append `-- name=value` to override
//! a parameter of `PlacementParams`, `-- big` for the 200,000-triangle part alone).

use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::clusters::{cluster_grasps, ClusterParams};
use regrasp_pipeline::grasps::{plan_grasps, GraspParams};
use regrasp_pipeline::mesh::{load_mesh, Mesh};
use regrasp_pipeline::placements::{
    gripper_placements, pin_placements, plane_placements, usable_grasps, GraspRef, Part, Placement,
    PlacementParams, Support,
};
use regrasp_query::cell::Cell;
use std::path::Path;
use std::time::Instant;

const KS: [usize; 6] = [8, 16, 24, 32, 48, 64];

fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> (T, f64) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs {
        let start = Instant::now();
        let v = f();
        best = best.min(start.elapsed().as_secs_f64());
        out = Some(v);
    }
    (out.expect("at least one run"), best)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cell = Cell::from_file(&root.join("assets/cells/default.toml")).expect("cell file");
    let params: PlacementParams = regrasp_pipeline::params::from_words(std::env::args().skip(1))
        .unwrap_or_else(|e| panic!("{e}"));
    println!("params: {:?}", params.describe());
    println!("rayon threads: {}", rayon::current_num_threads());
    let manifest =
        Manifest::from_file(&root.join("assets/objects.toml")).expect("objects manifest");
    println!(
        "{:<8} {:>6} {:>6} {:>6} {:>5} {:>5} {:>6} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>9}",
        "object",
        "tris",
        "facets",
        "grasps",
        "plane",
        "pin",
        "grip",
        "use/plane",
        "use/pin",
        "use/grip",
        "plane ms",
        "pin ms",
        "grip ms",
        "usable ms"
    );
    let (mut total, mut total_k) = (0.0, 0.0);
    let mut details = Vec::new();
    // `-- big` times the 200,000-triangle part alone.
    let big_only = std::env::args().any(|a| a == "big");
    for entry in manifest.objects().iter().filter(|_| !big_only) {
        let v = match load_mesh(&entry.mesh_path, entry.unit) {
            Ok(v) => v,
            Err(e) => {
                println!("{}: skipped: {e}", entry.name);
                continue;
            }
        };
        let grasps =
            plan_grasps(&v.mesh, &cell.gripper, &GraspParams::default()).expect("grasps plan");
        let refs = GraspRef::all(&grasps.grasps);
        // The fixed gripper holds at the pads' centre, as the stage does.
        let fixed = GraspRef::fixed_holds(&grasps.grasps);
        let (part, t_part) = best_of(2, || Part::new(&v.mesh, &v.mass, &params).expect("part"));
        let ((plane, plane_stats), t_plane) = best_of(2, || plane_placements(&part, &params));
        let ((pin, pin_stats), t_pin) =
            best_of(2, || pin_placements(&part, &cell.station, &params));
        let ((grip, grip_stats), t_grip) = best_of(2, || {
            gripper_placements(&part, &cell, &fixed, &params).expect("grasps valid")
        });
        let all: Vec<Placement> = plane.iter().chain(&pin).chain(&grip).cloned().collect();
        let ((usable, use_stats), t_use) = best_of(2, || {
            usable_grasps(&cell, &all, &refs, &params).expect("grasps valid")
        });
        let per = |s: Support| {
            let n = all.iter().filter(|p| p.support == s).count().max(1);
            usable
                .iter()
                .filter(|u| all[u.placement as usize].support == s)
                .count() as f64
                / n as f64
        };
        let t = t_part + t_plane + t_pin + t_grip + t_use;
        total += t;
        println!(
            "{:<8} {:>6} {:>6} {:>6} {:>5} {:>5} {:>6} {:>9.1} {:>9.1} {:>9.1} {:>8.2} {:>8.1} {:>8.1} {:>9.1}",
            entry.name,
            v.mesh.triangles.len(),
            part.facets.len(),
            refs.len(),
            plane.len(),
            pin.len(),
            grip.len(),
            per(Support::Plane),
            per(Support::Pin),
            per(Support::Gripper),
            (t_part + t_plane) * 1e3,
            t_pin * 1e3,
            t_grip * 1e3,
            t_use * 1e3
        );
        details.push(format!(
            "{}: {plane_stats:?}\n    {pin_stats:?}\n    {grip_stats:?}\n    {use_stats:?}",
            entry.name
        ));
        // The per-k form: k representatives as fixed and robot grasps, plane and pin reused.
        let poses: Vec<_> = refs.iter().map(|g| g.object_t_tcp).collect();
        let (lo, hi) = v.mesh.aabb();
        let clusterings = cluster_grasps(&poses, (hi - lo).norm(), &KS, &ClusterParams::default())
            .expect("clusters");
        let mut line = String::from("    per k (placements grip/usable pairs, ms):");
        for c in &clusterings {
            let reps: Vec<GraspRef> = c.representative.iter().map(|&i| refs[i]).collect();
            let start = Instant::now();
            let (g, _) = gripper_placements(&part, &cell, &reps, &params).expect("valid");
            let placed: Vec<Placement> = plane.iter().chain(&pin).chain(&g).cloned().collect();
            let (u, _) = usable_grasps(&cell, &placed, &reps, &params).expect("valid");
            let dt = start.elapsed().as_secs_f64();
            total_k += dt;
            line += &format!(" k={}: {}/{} {:.1}", c.k, g.len(), u.len(), dt * 1e3);
        }
        println!("{line}");
    }
    println!("whole stage, all grasps at every placement: {:.2} s", total);
    big_part(&cell, &params);
    println!(
        "per-k stage for k in {KS:?} (plane and pin not recomputed): {:.2} s",
        total_k
    );
    for d in details {
        println!("{d}");
    }
}

/// Segments of the finely tessellated lid (8 triangles each), before two subdivisions (4 each):
/// 1,600 x 8 x 16 = 204,800 triangles.
const BIG_SEGMENTS: usize = 1600;

/// Splits every triangle into four at its edges' midpoints (shared between neighbours, so the
/// mesh stays closed): a finer tessellation of the same solid.
fn subdivide(mesh: &Mesh) -> Mesh {
    let mut vertices = mesh.vertices.clone();
    let mut mid = std::collections::HashMap::new();
    let mut at = |a: u32, b: u32, vertices: &mut Vec<regrasp_query::math::Point3>| {
        *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
            vertices.push(nalgebra::center(
                &vertices[a as usize],
                &vertices[b as usize],
            ));
            vertices.len() as u32 - 1
        })
    };
    let mut triangles = Vec::with_capacity(4 * mesh.triangles.len());
    for &[a, b, c] in &mesh.triangles {
        let (ab, bc, ca) = (
            at(a, b, &mut vertices),
            at(b, c, &mut vertices),
            at(c, a, &mut vertices),
        );
        triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    Mesh {
        vertices,
        triangles,
    }
}

/// The whole stage on a 200,000-triangle part: the paper's pot lid (120 mm disc, 10 mm thick, a
/// 24 mm knob 25 mm tall) revolved with 1,600 segments instead of 64 and subdivided twice, so
/// that its hull has thousands of vertices on three fine rims and every triangle is a candidate
/// of the pin's contact search. The part, plane, pin, gripper and usable-grasp times; the grasps
/// (of the 64-segment lid) are planned in between, not timed.
fn big_part(cell: &Cell, params: &PlacementParams) {
    use regrasp_pipeline::assets::shapes::revolve::{revolve, Ring};
    let n = BIG_SEGMENTS;
    let profile = [
        Ring {
            sides: n,
            circumradius: 0.06,
            z: 0.0,
        },
        Ring {
            sides: n,
            circumradius: 0.06,
            z: 0.01,
        },
        Ring {
            sides: n,
            circumradius: 0.012,
            z: 0.01,
        },
        Ring {
            sides: n,
            circumradius: 0.012,
            z: 0.035,
        },
    ];
    let v = regrasp_pipeline::mesh::validate(subdivide(&subdivide(&revolve(&profile))))
        .expect("the lid is a valid solid");
    let (part, t_part) = best_of(1, || Part::new(&v.mesh, &v.mass, params).expect("part"));
    println!("200k-triangle lid: part {t_part:.2} s");
    let ((plane, plane_stats), t_plane) = best_of(1, || plane_placements(&part, params));
    println!("200k-triangle lid: plane {t_plane:.2} s");
    let ((pin, pin_stats), t_pin) = best_of(1, || pin_placements(&part, &cell.station, params));
    println!("200k-triangle lid: pin {t_pin:.2} s");
    // The grasps of the same lid at the paper's 64 segments: the grasp planner's time grows with
    // the facets (minutes on this mesh; not this stage's), and a grasp of the solid is a grasp
    // of its finer tessellation.
    let coarse: Vec<Ring> = profile.iter().map(|r| Ring { sides: 64, ..*r }).collect();
    let start = Instant::now();
    let grasps = plan_grasps(&revolve(&coarse), &cell.gripper, &GraspParams::default())
        .expect("grasps plan");
    let t_grasps = start.elapsed().as_secs_f64();
    let refs = GraspRef::all(&grasps.grasps);
    let fixed = GraspRef::fixed_holds(&grasps.grasps);
    let ((grip, _), t_grip) = best_of(1, || {
        gripper_placements(&part, cell, &fixed, params).expect("grasps valid")
    });
    let all: Vec<Placement> = plane.iter().chain(&pin).chain(&grip).cloned().collect();
    let ((usable, _), t_use) = best_of(1, || {
        usable_grasps(cell, &all, &refs, params).expect("grasps valid")
    });
    println!(
        "200k-triangle lid: {} triangles, {} hull points, {} facets, {} grasps ({:.1} s to plan, not timed); \
         plane {} (ring facets, rolled copies, rolling away: {:?}), pin {} ({:?}), gripper {}, usable {}",
        v.mesh.triangles.len(),
        part.hull.points.len(),
        part.facets.len(),
        refs.len(),
        t_grasps,
        plane.len(),
        (plane_stats.ring_facets, plane_stats.roll_copies, plane_stats.rejected_rolls_away),
        pin.len(),
        pin_stats,
        grip.len(),
        usable.len()
    );
    let t = t_part + t_plane + t_pin + t_grip + t_use;
    println!(
        "200k-triangle lid: whole stage {t:.2} s (part {t_part:.2}, plane {t_plane:.2}, pin {t_pin:.2}, gripper {t_grip:.2}, usable {t_use:.2} s)"
    );
}
