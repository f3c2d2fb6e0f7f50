//! The stage binaries end to end on a small input, in a temporary folder: they run, their
//! artifacts read back, the output does not depend on the thread count, and a stale input is
//! refused with a message naming the file.

use regrasp::{run, run_ok, workspace};
use regrasp_pipeline::artifacts::clusters::read_clusters;
use regrasp_pipeline::artifacts::grasps::read_grasps;
use regrasp_query::check::{CheckTask, Goal, PlanChecker};
use regrasp_query::ids::PlacementId;
use regrasp_query::planner::TablePose;
use regrasp_query::support::SupportSet;

const COMMON: [&str; 4] = ["--manifest", "assets/objects.toml", "--data", "data"];

fn args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    COMMON
        .iter()
        .copied()
        .chain(extra.iter().copied())
        .collect()
}

/// The usable grasps of each plane placement, from the placements artifacts under `dir`.
fn plane_usable(
    dir: &std::path::Path,
    grasp_count: usize,
) -> Vec<(u32, std::collections::BTreeSet<u32>)> {
    use regrasp_pipeline::artifacts::placements::{read_placement_grasps, read_placements};
    let (placements, _) = read_placements(&dir.join("placements.parquet"), grasp_count).unwrap();
    let (pairs, _) = read_placement_grasps(
        &dir.join("placement_grasps.parquet"),
        placements.len(),
        grasp_count,
    )
    .unwrap();
    (0..placements.len() as u32)
        .filter(|&p| placements[p as usize].support == regrasp_query::support::Support::Plane)
        .map(|p| {
            (
                p,
                pairs
                    .iter()
                    .filter(|(q, _)| q.0 == p)
                    .map(|(_, g)| g.0)
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn grasps_placements_then_clusters_write_readable_artifacts_that_cover_every_resting_pose() {
    let ws = workspace();
    let only = ["--only", "el", "--cell", "assets/cells/default.toml"];
    let out = run_ok("grasps", &args(&only), ws.path());
    assert!(out.contains("el"), "{out}");
    let dir = ws.path().join("data/el");
    let (grasps, prov) = read_grasps(&dir.join("grasps.parquet")).unwrap();
    assert!(grasps.len() > 100, "{} grasps on the L", grasps.len());
    assert_eq!(prov.object, "el");
    // Clusters needs the placements first, and says so.
    let early = run("clusters", &args(&["--only", "el"]), ws.path());
    let err = String::from_utf8_lossy(&early.stderr);
    assert_eq!(early.status.code(), Some(1), "{err}");
    assert!(
        err.contains("placements.parquet") && err.contains("make placements"),
        "{err}"
    );
    run_ok(
        "placements",
        &args(&[&only[..], &["--param", "pin_azimuth_step=45"]].concat()),
        ws.path(),
    );
    let summary = run_ok(
        "clusters",
        &args(&["--only", "el", "--ks", "4,24"]),
        ws.path(),
    );
    let (clusterings, cprov) = read_clusters(&dir.join("clusters.parquet"), grasps.len()).unwrap();
    assert_eq!(
        clusterings.iter().map(|c| c.k).collect::<Vec<_>>(),
        vec![4, 24]
    );
    assert_eq!(clusterings[1].representatives.len(), 24);
    assert_eq!(cprov.upstream["grasps"], prov.digest());
    assert!(
        cprov.upstream.contains_key("placements")
            && cprov.upstream.contains_key("placement_grasps")
    );
    assert_eq!(cprov.params["coverage_min"], "3");
    // Every plane placement keeps min(3, its usable count) usable grasps in the set of each k,
    // and the summary counts the extras.
    let usable = plane_usable(&dir, grasps.len());
    assert!(usable.iter().any(|(_, u)| u.len() >= 3), "{usable:?}");
    for c in &clusterings {
        let set: std::collections::BTreeSet<u32> = c.grasp_set().into_iter().collect();
        for (p, u) in &usable {
            let kept = u.intersection(&set).count();
            assert!(
                kept >= u.len().min(3),
                "k = {}: plane placement {p} keeps {kept} of {}",
                c.k,
                u.len()
            );
        }
        assert!(
            summary.contains(&format!(
                "{}: {}+{}",
                c.k,
                c.representatives.len(),
                c.coverage.len()
            )),
            "{summary}"
        );
    }
    assert!(
        !clusterings[0].coverage.is_empty(),
        "k = 4 cannot cover every resting pose of the L with 4 grasps"
    );
    // Coverage off: the same clustering, no extras.
    run_ok(
        "clusters",
        &args(&["--only", "el", "--ks", "4,24", "--coverage-min", "0"]),
        ws.path(),
    );
    let (off, oprov) = read_clusters(&dir.join("clusters.parquet"), grasps.len()).unwrap();
    assert_eq!(oprov.params["coverage_min"], "0");
    for (a, b) in off.iter().zip(&clusterings) {
        assert!(a.coverage.is_empty());
        assert_eq!(
            (&a.cluster, &a.representatives),
            (&b.cluster, &b.representatives),
            "k = {}",
            a.k
        );
    }
}

#[test]
fn the_clusters_summary_names_the_plane_placements_no_grasp_serves() {
    let ws = workspace();
    // The screw lying on its side: its shank is too low for the pads (issue 13), today.
    run_ok("grasps", &args(&["--only", "screw"]), ws.path());
    run_ok(
        "placements",
        &args(&["--only", "screw", "--param", "pin_azimuth_step=45"]),
        ws.path(),
    );
    let summary = run_ok(
        "clusters",
        &args(&["--only", "screw", "--ks", "24"]),
        ws.path(),
    );
    let dir = ws.path().join("data/screw");
    let (grasps, _) = read_grasps(&dir.join("grasps.parquet")).unwrap();
    let usable = plane_usable(&dir, grasps.len());
    let none: Vec<String> = usable
        .iter()
        .filter(|(_, u)| u.is_empty())
        .map(|(p, _)| p.to_string())
        .collect();
    let expected = if none.is_empty() {
        "every plane placement has a usable grasp".to_string()
    } else {
        format!(
            "{} of {} plane placements have no usable grasp even with every grasp (placement {})",
            none.len(),
            usable.len(),
            none.join(", ")
        )
    };
    assert!(
        summary.contains(&expected),
        "expected `{expected}` in:\n{summary}"
    );
}

#[test]
fn clusters_refuse_placements_made_from_other_grasps() {
    let ws = workspace();
    run_ok("grasps", &args(&["--only", "el"]), ws.path());
    run_ok(
        "placements",
        &args(&["--only", "el", "--param", "pin_azimuth_step=45"]),
        ws.path(),
    );
    // A new grasps artifact (another seed; the L has no curved surface, so the same grasps): the
    // placements were made from another one.
    run_ok(
        "grasps",
        &args(&["--only", "el", "--param", "seed=2"]),
        ws.path(),
    );
    let out = run("clusters", &args(&["--only", "el"]), ws.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("placements.parquet") && err.contains("stale") && err.contains("grasps"),
        "{err}"
    );
    assert!(
        !ws.path().join("data/el/clusters.parquet").exists(),
        "nothing written for the stale object"
    );
}

#[test]
fn grasps_are_the_same_bytes_whatever_the_thread_count() {
    let ws = workspace();
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let data = format!("data{threads}");
        run_ok(
            "grasps",
            &[
                "--manifest",
                "assets/objects.toml",
                "--data",
                &data,
                "--only",
                "screw",
                "--threads",
                threads,
            ],
            ws.path(),
        );
        files.push(std::fs::read(ws.path().join(&data).join("screw/grasps.parquet")).unwrap());
    }
    assert!(
        files[0] == files[1],
        "1 and 2 threads wrote different grasps"
    );
}

#[test]
fn clusters_refuse_grasps_made_from_another_mesh() {
    let ws = workspace();
    run_ok("grasps", &args(&["--only", "el"]), ws.path());
    run_ok(
        "placements",
        &args(&["--only", "el", "--param", "pin_azimuth_step=45"]),
        ws.path(),
    );
    // The part changes after its grasps were computed: scale every float of the STL by 1.1 (the
    // normals too; the loader ignores the stored normals, so only the geometry matters).
    let stl = ws.path().join("assets/objects/el.stl");
    let mut bytes = std::fs::read(&stl).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    for t in 0..n {
        for f in 0..12 {
            let at = 84 + t * 50 + f * 4;
            let v = f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) * 1.1;
            bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(&stl, bytes).unwrap();
    let out = run("clusters", &args(&["--only", "el"]), ws.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("grasps.parquet") && err.contains("stale"),
        "{err}"
    );
    assert!(
        !ws.path().join("data/el/clusters.parquet").exists(),
        "nothing written for the stale object"
    );
}

#[test]
fn a_part_too_large_for_the_stroke_gets_zero_grasps_and_exit_code_3() {
    let ws = workspace();
    // A 20 cm cube, in millimetres: no pair of faces fits the 85 mm stroke.
    let mut stl = vec![0u8; 80];
    let corners = |i: usize| {
        [
            (i & 1) as f32 * 200.0,
            ((i >> 1) & 1) as f32 * 200.0,
            ((i >> 2) & 1) as f32 * 200.0,
        ]
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    stl.extend(12u32.to_le_bytes());
    for q in quads {
        for tri in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            stl.extend([0u8; 12]);
            for v in tri {
                for c in corners(v) {
                    stl.extend(c.to_le_bytes());
                }
            }
            stl.extend([0u8; 2]);
        }
    }
    std::fs::write(ws.path().join("assets/objects/crate.stl"), stl).unwrap();
    let mut manifest = std::fs::read_to_string(ws.path().join("assets/objects.toml")).unwrap();
    manifest += "\n[[object]]\nname = \"crate\"\nmesh = \"objects/crate.stl\"\nunit = \"mm\"\n";
    std::fs::write(ws.path().join("assets/objects.toml"), manifest).unwrap();
    let out = run("grasps", &args(&["--only", "crate"]), ws.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("crate") && err.contains("zero grasps"),
        "{err}"
    );
    let (grasps, _) = read_grasps(&ws.path().join("data/crate/grasps.parquet")).unwrap();
    assert!(grasps.is_empty());
}

#[test]
fn the_whole_chain_on_one_part_gives_a_database_the_planner_uses() {
    let ws = workspace();
    let only = ["--only", "el", "--cell", "assets/cells/default.toml"];
    let out = regrasp::build_chain(ws.path(), "el");
    assert!(out.contains("wrote data/regrasp.sqlite"), "{out}");

    // The stored edge counts equal a brute-force count from the Parquet files.
    use regrasp_pipeline::artifacts::clusters::read_clusters;
    use regrasp_pipeline::artifacts::placements::read_placements;
    use regrasp_pipeline::artifacts::reach::read_reach;
    let dir = ws.path().join("data/el");
    let (grasps, _) = read_grasps(&dir.join("grasps.parquet")).unwrap();
    let (clusters, _) = read_clusters(&dir.join("clusters.parquet"), grasps.len()).unwrap();
    let (placements, _) = read_placements(&dir.join("placements.parquet"), grasps.len()).unwrap();
    let (reach, _) =
        read_reach(&dir.join("reach.parquet"), placements.len(), grasps.len()).unwrap();
    let k24 = clusters.iter().find(|c| c.k == 24).unwrap();
    // The grasp set of k: the representatives and the coverage representatives.
    let rep: std::collections::BTreeSet<u32> = k24
        .representatives
        .iter()
        .chain(&k24.coverage)
        .copied()
        .collect();
    use regrasp_query::support::Support;
    // Nodes of the k = 24 graph with the plane and the gripper: (placement, sample) pairs at the
    // station with a usable grasp, gripper ones only when their fixed grasp is in the set.
    let mut feasible: std::collections::BTreeMap<(u32, u32), std::collections::BTreeSet<u32>> =
        Default::default();
    let mut nodes = std::collections::BTreeSet::new();
    for r in &reach {
        let p = &placements[r.placement.0 as usize];
        let in_graph = match p.support {
            Support::Plane => true,
            Support::Pin => false,
            Support::Gripper => rep.contains(&p.fixed_grasp.unwrap().0),
        };
        if in_graph {
            nodes.insert((r.placement.0, r.sample));
            if r.reason.is_none() && rep.contains(&r.grasp.0) {
                feasible
                    .entry((r.placement.0, r.sample))
                    .or_default()
                    .insert(r.grasp.0);
            }
        }
    }
    let list: Vec<_> = nodes.iter().collect();
    let mut edges = 0;
    for (i, a) in list.iter().enumerate() {
        for b in &list[..i] {
            let (fa, fb) = (feasible.get(a), feasible.get(b));
            if let (Some(fa), Some(fb)) = (fa, fb) {
                edges += (!fa.is_disjoint(fb)) as i64;
            }
        }
    }
    let db_path = ws.path().join("data/regrasp.sqlite");
    let db = rusqlite::Connection::open(&db_path).unwrap();
    // The pair-level views are built over the packed lower layer (as `query sql` does).
    regrasp_query::store::sql::expand_reach(&db, &db_path, &[]).unwrap();
    let (n, e): (i64, i64) = db
        .query_row(
            "SELECT nodes, edges FROM graph_complexity WHERE object = 'el' AND support_set = 'plane+gripper' AND k = 24",
            [],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .unwrap();
    assert_eq!(
        (n, e),
        (nodes.len() as i64, edges),
        "graph_complexity against a brute force from Parquet"
    );
    let view: i64 = db
        .query_row(
            "SELECT COUNT(*) FROM edges WHERE object_id = 0 AND k = 24 AND (mask & 5) = mask",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(view, edges, "the edges view agrees");
    // The plane placements' usable grasps in the database (derived from reach by the graph
    // stage) are those of placement_grasps.parquet.
    let stored: Vec<(u32, std::collections::BTreeSet<u32>)> = plane_usable(&dir, grasps.len())
        .into_iter()
        .map(|(p, _)| {
            let mut st = db
                .prepare("SELECT grasp_id FROM placement_grasps WHERE object_id = 0 AND placement_id = ?1")
                .unwrap();
            let ids = st
                .query_map([p], |r| r.get::<_, u32>(0))
                .unwrap()
                .map(Result::unwrap)
                .collect();
            (p, ids)
        })
        .collect();
    assert_eq!(stored, plane_usable(&dir, grasps.len()));
    assert!(stored.iter().any(|(_, g)| !g.is_empty()));

    // The planner plans on it: a task whose start equals its goal is one pick and place.
    let start = "0,0.5,0.0,0.3";
    let out = regrasp::run(
        "query",
        &[
            "plan",
            "--db",
            "data/regrasp.sqlite",
            "--cell",
            "assets/cells/default.toml",
            "--object",
            "el",
            "--supports",
            "plane,gripper",
            "--k",
            "0",
            "--start",
            start,
            "--goal",
            start,
        ],
        ws.path(),
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (out.status.code(), &json["found"], &json["regrasps"]),
        (Some(0), &serde_json::json!(true), &serde_json::json!(0)),
        "{json}"
    );
    let db_path = ws.path().join("data/regrasp.sqlite");
    let cell =
        regrasp_query::cell::Cell::from_file(&ws.path().join("assets/cells/default.toml")).unwrap();
    // The query crate's independent plan checker (its own SQL, FK and collide primitives), here
    // on a database the real stages built.
    let checker = PlanChecker::open(&db_path, &cell).unwrap();
    let at = |v: &serde_json::Value| TablePose {
        placement: PlacementId(v["placement"].as_u64().unwrap() as u32),
        x: v["table_pose"][0].as_f64().unwrap(),
        y: v["table_pose"][1].as_f64().unwrap(),
        yaw: v["table_pose"][2].as_f64().unwrap(),
    };
    let el = |supports: &str, k: u32, start: TablePose, goal: Goal| CheckTask {
        object: "el".into(),
        supports: SupportSet::from_name(supports).unwrap(),
        k,
        start,
        goal,
    };
    let there = TablePose {
        placement: PlacementId(0),
        x: 0.5,
        y: 0.0,
        yaw: 0.3,
    };
    checker
        .check_json(&el("plane+gripper", 0, there, Goal::Table(there)), &json)
        .unwrap();
    // The example task files (a measured start to a set of goals; a free goal held above the
    // table) plan on it, and their plans pass the independent checker.
    for file in ["el_measured_start.json", "el_free_goal.json"] {
        let task = format!("assets/tasks/{file}");
        let out = regrasp::run(
            "query",
            &[
                "plan",
                "--db",
                "data/regrasp.sqlite",
                "--cell",
                "assets/cells/default.toml",
                "--task",
                &task,
            ],
            ws.path(),
        );
        let json: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{file}: {e}: {}", String::from_utf8_lossy(&out.stderr)));
        assert_eq!(
            (out.status.code(), &json["found"]),
            (Some(0), &serde_json::json!(true)),
            "{file}: {json}"
        );
        let file_task = serde_json::from_str::<serde_json::Value>(
            &std::fs::read_to_string(ws.path().join(&task)).unwrap(),
        )
        .unwrap();
        let (supports, k) = (
            file_task["supports"].as_str().unwrap(),
            file_task["k"].as_u64().unwrap() as u32,
        );
        // A free goal is the file's pose; a table goal the one of the file's goals the plan chose.
        let goal = match file_task["goal"].get("pose") {
            Some(rows) => {
                let rows: [[f64; 4]; 4] = serde_json::from_value(rows.clone()).unwrap();
                Goal::Free(regrasp_query::task::pose_from_rows(&rows).unwrap())
            }
            None => Goal::Table(at(&json["goal"])),
        };
        checker
            .check_json(&el(supports, k, at(&json["start"]), goal), &json)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
    }

    // The database is readable by the cell's other users (0644 subject to the umask, 022 here).
    use std::os::unix::fs::PermissionsExt;
    let mode = std::fs::metadata(ws.path().join("data/regrasp.sqlite"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode & 0o644, 0o644, "mode {mode:o}");
    // The planner refuses another cell than the one the database was built with (a 20 mm pin).
    let cell = std::fs::read_to_string(ws.path().join("assets/cells/default.toml")).unwrap();
    std::fs::write(
        ws.path().join("assets/cells/pin20.toml"),
        cell.replacen("radius = 0.008", "radius = 0.020", 1),
    )
    .unwrap();
    let out = regrasp::run(
        "query",
        &[
            "plan",
            "--db",
            "data/regrasp.sqlite",
            "--cell",
            "assets/cells/pin20.toml",
            "--object",
            "el",
            "--supports",
            "plane,gripper",
            "--k",
            "0",
            "--start",
            start,
            "--goal",
            start,
        ],
        ws.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cell digest") && err.contains("pin20.toml") && err.contains("make graph"),
        "{err}"
    );

    // New placements: the coverage representatives were chosen from the old ones, so the graph
    // refuses the clusters (and keeps the old database).
    run_ok(
        "placements",
        &args(&[&only[..], &["--param", "pin_azimuth_step=60"]].concat()),
        ws.path(),
    );
    let out = run(
        "graph",
        &args(&[&only[..], &["--out", "data/regrasp.sqlite"]].concat()),
        ws.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("clusters.parquet")
            && err.contains("stale")
            && err.contains("placement_grasps"),
        "{err}"
    );
}

/// A manifest entry's `density` reaches the placements stage: its artifact records the part's
/// density, the others' the default; a bad one is refused naming the file, the entry and the field.
#[test]
fn a_density_in_the_manifest_is_the_parts_in_the_placements_artifact() {
    use regrasp_pipeline::artifacts::placements::read_placements;
    let ws = workspace();
    let manifest = ws.path().join("assets/objects.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let steel = text.replacen(
        "mesh = \"objects/el.stl\"\nunit = \"mm\"\n",
        "mesh = \"objects/el.stl\"\nunit = \"mm\"\ndensity = 7850.0\n",
        1,
    );
    assert_ne!(steel, text, "the el entry is where the test expects it");
    std::fs::write(&manifest, &steel).unwrap();
    for (name, density) in [("el", "7850"), ("cross", "2700")] {
        let only = ["--only", name, "--cell", "assets/cells/default.toml"];
        run_ok("grasps", &args(&only), ws.path());
        run_ok(
            "placements",
            &args(&[&only[..], &["--param", "pin_azimuth_step=45"]].concat()),
            ws.path(),
        );
        let dir = ws.path().join("data").join(name);
        let (grasps, _) = read_grasps(&dir.join("grasps.parquet")).unwrap();
        let (_, prov) = read_placements(&dir.join("placements.parquet"), grasps.len()).unwrap();
        assert_eq!(prov.params["density"], density, "{name}");
    }
    std::fs::write(
        &manifest,
        steel.replacen("density = 7850.0", "density = -1.0", 1),
    )
    .unwrap();
    let bad = run("placements", &args(&["--only", "el"]), ws.path());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_ne!(bad.status.code(), Some(0), "{err}");
    assert!(
        err.contains("objects.toml")
            && err.contains("`el`")
            && err.contains("density")
            && err.contains("-1"),
        "{err}"
    );
}
