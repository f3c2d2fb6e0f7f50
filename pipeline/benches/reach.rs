//! Benchmark of the reach stage: µs per pick check and per arm-collision check on seeded inputs
//! at the station, then the stage on the real objects (grasps from `data/<object>/grasps.parquet`,
//! k = 24 representatives from `clusters.parquet`, placements computed by the placements stage's
//! `run` with the k = 24 set's holds in the fixed gripper), at k = 24 and with all grasps.
//!
//! Run: `cargo bench -p regrasp-pipeline --bench reach` (after `make clusters`).

use regrasp_pipeline::artifacts::clusters::read_clusters;
use regrasp_pipeline::artifacts::grasps::read_grasps;
use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::placements::{GraspRef, Part, PlacementParams};
use regrasp_pipeline::reach::{reach_rows, ReachGrasp, ReachInput, ReachParams, ReachSummary};
use regrasp_pipeline::stage::load_object;
use regrasp_query::cell::Cell;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::kinematics::IkSolutions;
use regrasp_query::math::{pose_xyz_yaw, Pose, Vector3};
use regrasp_query::pick::{PartBox, PickChecker, Scene, Workspace};
use regrasp_query::shapes::Obb;
use regrasp_query::support::Support;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// SplitMix64: the same inputs on every run.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        lo + (hi - lo) * (((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The median over `passes` of the mean time per call of `f` over `n` calls, µs.
fn time_per_call(passes: usize, n: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut t: Vec<f64> = (0..passes)
        .map(|_| {
            let start = Instant::now();
            for i in 0..n {
                f(i);
            }
            start.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[passes / 2]
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cell = Cell::from_file(&root.join("assets/cells/default.toml")).expect("default cell");
    println!("rayon threads: {}", rayon::current_num_threads());
    // `-- micro` or `-- stage` runs one part only.
    let only: Option<String> = std::env::args()
        .skip(1)
        .find(|a| a == "micro" || a == "stage");
    if only.as_deref() != Some("stage") {
        micro(&cell);
    }
    if only.as_deref() != Some("micro") {
        stage(&cell, &root);
    }
}

/// Pick checks and arm-collision checks, one thread.
fn micro(cell: &Cell) {
    let checker = PickChecker::new(cell).unwrap();
    let mut rng = Rng(11);
    let [sx, sy] = cell.station.position;
    let part = Obb::from_min_max(
        Vector3::new(-0.03, -0.02, -0.015),
        Vector3::new(0.03, 0.02, 0.015),
    );
    // Picks of a 6 x 4 x 3 cm box at the station, grasps from above and the side at random turns.
    let picks: Vec<(Pose, Pose, f64)> = (0..4096)
        .map(|_| {
            let object = pose_xyz_yaw(
                sx + rng.uniform(-0.05, 0.05),
                sy + rng.uniform(-0.05, 0.05),
                0.015,
                rng.uniform(-3.2, 3.2),
            );
            let tilt = rng.uniform(0.0, 1.2);
            let grasp = Pose::new(
                Vector3::new(0.0, 0.0, 0.012),
                Vector3::new(0.0, 0.0, rng.uniform(-3.2, 3.2)),
            ) * Pose::new(
                Vector3::zeros(),
                Vector3::new(std::f64::consts::PI - tilt, 0.0, 0.0),
            );
            (object, grasp, rng.uniform(0.02, 0.06))
        })
        .collect();
    let scenes = [
        (
            "plane",
            Scene::for_station(cell, Support::Plane, None).unwrap(),
        ),
        ("pin", Scene::for_station(cell, Support::Pin, None).unwrap()),
        (
            "gripper",
            Scene::for_station(cell, Support::Gripper, Some(0.03)).unwrap(),
        ),
    ];
    // The IK part alone: the three flange poses of each pick.
    let flanges: Vec<[Pose; 3]> = picks
        .iter()
        .map(|(o, g, _)| {
            checker
                .tcp_poses(o, g)
                .map(|t| t * cell.gripper.flange_t_tcp().inverse())
        })
        .collect();
    let mut sols = IkSolutions::default();
    let us = time_per_call(7, flanges.len(), |i| {
        for f in &flanges[i] {
            checker.arm().ik_into(f, &mut sols);
            black_box(sols.len());
        }
    });
    println!("IK of the three poses of a pick: {us:6.2} µs");
    let mut ws = Workspace::default();
    for (name, scene) in &scenes {
        let feasible = picks
            .iter()
            .filter(|(o, g, w)| checker.check(&mut ws, scene, o, &part, g, *w).is_ok())
            .count();
        let us = time_per_call(7, picks.len(), |i| {
            let (o, g, w) = &picks[i];
            black_box(checker.check(&mut ws, scene, o, &part, g, *w).is_ok());
        });
        println!(
            "pick check, {name:<7} scene: {us:6.2} µs per check ({:.0} % feasible)",
            100.0 * feasible as f64 / picks.len() as f64
        );
    }
    let limits = &cell.robot.limits;
    let qs: Vec<[f64; 6]> = (0..4096)
        .map(|_| std::array::from_fn(|i| rng.uniform(limits.min[i], limits.max[i])))
        .collect();
    let near_station = part.transformed(&Pose::translation(sx, sy, 0.015));
    for (name, scene) in &scenes {
        let hits = qs
            .iter()
            .filter(|q| {
                checker
                    .collision_at(scene, q, 0.04, PartBox::Resting(&near_station))
                    .is_some()
            })
            .count();
        let us = time_per_call(7, qs.len(), |i| {
            black_box(
                checker
                    .collision_at(scene, &qs[i], 0.04, PartBox::Resting(&near_station))
                    .is_some(),
            );
        });
        println!("arm+gripper collision at one configuration, {name:<7} scene: {us:6.3} µs ({:.0} % in contact)", 100.0 * hits as f64 / qs.len() as f64);
    }
}

/// The stage on every object of the manifest that has grasps and clusters.
fn stage(cell: &Cell, root: &Path) {
    let manifest = Manifest::from_file(&root.join("assets/objects.toml")).expect("manifest");
    let params = ReachParams::default();
    let (mut t24, mut tall, mut rows24, mut rowsall) = (0.0, 0.0, 0usize, 0usize);
    for entry in manifest.objects() {
        let dir = root.join("data").join(&entry.name);
        let (Ok((grasps, _)), true) = (
            read_grasps(&dir.join("grasps.parquet")),
            dir.join("clusters.parquet").exists(),
        ) else {
            println!(
                "{:<8} no grasps/clusters in {} (run `make clusters`): skipped",
                entry.name,
                dir.display()
            );
            continue;
        };
        let (clusterings, _) =
            read_clusters(&dir.join("clusters.parquet"), grasps.len()).expect("clusters");
        let Some(c24) = clusterings.iter().find(|c| c.k == 24) else {
            continue;
        };
        let object = load_object(entry).expect("mesh");
        let params_p = PlacementParams::default();
        let part = Part::new(&object.solid.mesh, &object.solid.mass, &params_p).expect("part");
        let refs = GraspRef::all(&grasps);
        // The fixed gripper holds the k = 24 set's grasps at the pads' centre, as the stage does.
        let set = c24.grasp_set();
        let reps: Vec<GraspRef> = GraspRef::fixed_holds(&grasps)
            .into_iter()
            .filter(|r| set.binary_search(&r.id.0).is_ok())
            .collect();
        let start = Instant::now();
        let set = regrasp_pipeline::placements::run(&part, cell, &reps, &refs, &params_p)
            .expect("placements");
        let (placements, all_pairs) = (set.rows(&grasps), set.pairs());
        let t_place = start.elapsed().as_secs_f64();
        let is_rep: Vec<bool> = c24.member_mask();
        let pairs24: Vec<_> = all_pairs
            .iter()
            .copied()
            .filter(|(_, g)| is_rep[g.0 as usize])
            .collect();
        let reach_grasps = ReachGrasp::of(&grasps);
        let run = |pairs: &[(PlacementId, GraspId)]| {
            let input = ReachInput::new(&placements, pairs, &reach_grasps, &object.solid.mesh);
            let start = Instant::now();
            let rows = reach_rows(cell, &input, &params).unwrap();
            (
                start.elapsed().as_secs_f64(),
                ReachSummary::of(&placements, &rows),
            )
        };
        let (a, s24) = run(&pairs24);
        let (b, sall) = run(&all_pairs);
        t24 += a;
        tall += b;
        rows24 += s24.rows();
        rowsall += sall.rows();
        println!(
            "{:<8} {:>5} grasps, {:>3} placements (placements lib {:.2} s) | k=24: {:.3} s {s24}\n{:<8} all grasps: {:.2} s {sall}",
            entry.name,
            grasps.len(),
            placements.len(),
            t_place,
            a,
            "",
            b
        );
    }
    println!("stage total, k = 24: {t24:.2} s for {rows24} rows; all grasps: {tall:.2} s for {rowsall} rows");
}
