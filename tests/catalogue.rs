//! The planner finds a part through a catalogue database: shards built by the real stages (one
//! `graph --only <part>` database per part), indexed by `regrasp_pipeline::catalogue`, opened by
//! `GraphDb::open_part` and by the `query` binary; failed, unknown and missing parts are errors
//! naming the catalogue and the part.

use regrasp::{run, small_database, workspace};
use regrasp_pipeline::catalogue::{write_catalogue, PartRecord};
use regrasp_query::store::{resolve, Catalogue, GraphDb, StoreError};
use std::collections::BTreeMap;
use std::path::Path;

/// Builds shards of `el` and `cross` under `ws/cat/shards/` and the catalogue `ws/cat/catalogue.sqlite`
/// listing them, with `tmodel` as a part whose grasps stage failed.
fn catalogue(ws: &Path) -> std::path::PathBuf {
    let cat = ws.join("cat");
    std::fs::create_dir_all(cat.join("shards")).unwrap();
    let mut parts = Vec::new();
    for part in ["el", "cross"] {
        small_database(ws, part);
        std::fs::copy(
            ws.join("data/regrasp.sqlite"),
            cat.join(format!("shards/{part}.sqlite")),
        )
        .unwrap();
        parts.push(PartRecord {
            name: part.into(),
            status: "ok".into(),
            shard: Some(format!("shards/{part}.sqlite")),
            wall_s: [("grasps".to_string(), 1.0), ("graph".to_string(), 0.5)].into(),
            attempts: 5,
            mesh_sha256: Some("ab".repeat(32)),
            ..PartRecord::default()
        });
    }
    parts.push(PartRecord {
        name: "tmodel".into(),
        status: "failed".into(),
        failed_stage: Some("grasps".into()),
        exit_code: Some(1),
        error: Some("grasps: error: meshes/tmodel.stl: not a mesh\n".into()),
        attempts: 2,
        ..PartRecord::default()
    });
    let out = cat.join("catalogue.sqlite");
    let written = write_catalogue(&out, &parts, &BTreeMap::new()).unwrap();
    assert_eq!((written.parts, written.ok), (3, 2));
    assert!(written.complexity_rows > 0);
    assert_eq!(written.failed[0].0, "tmodel");
    out
}

#[test]
fn the_planner_opens_a_part_through_the_catalogue_and_names_a_failed_or_unknown_one() {
    let ws = workspace();
    let cat = catalogue(ws.path());
    let shown = cat.display().to_string();

    // The library: each part's own shard.
    let mut db = GraphDb::open_part(&cat, "el").unwrap();
    assert!(db.path().ends_with("shards/el.sqlite"));
    assert_eq!(db.object_names(), ["el"]);
    assert!(!db.object("el").unwrap().placements.is_empty());
    let db = GraphDb::open_part(&cat, "cross").unwrap();
    assert_eq!(db.object_names(), ["cross"]);
    // A plain regrasp database resolves to itself.
    let shard = cat.parent().unwrap().join("shards/el.sqlite");
    assert_eq!(resolve(&shard, "el").unwrap(), shard);

    // The catalogue itself holds no graph.
    let e = GraphDb::open(&cat).err().unwrap();
    assert!(matches!(e, StoreError::IsCatalogue { parts: 3, .. }), "{e}");
    assert!(e.to_string().contains(&shown), "{e}");
    // A failed part: its stage, exit code and error.
    let e = GraphDb::open_part(&cat, "tmodel").err().unwrap();
    let msg = e.to_string();
    assert!(matches!(e, StoreError::FailedPart { .. }), "{msg}");
    for needle in [
        &shown,
        "`tmodel`",
        "grasps stage",
        "exit code 1",
        "not a mesh",
    ] {
        assert!(msg.contains(needle), "{needle}: {msg}");
    }
    // A part the catalogue does not list.
    let msg = GraphDb::open_part(&cat, "el_2").err().unwrap().to_string();
    assert!(
        msg.contains(&shown) && msg.contains("`el_2`") && msg.contains("3 parts"),
        "{msg}"
    );

    // The catalogue's rows: parts and the graph complexity of every part, by SQL.
    let c = Catalogue::open(&cat).unwrap().unwrap();
    let statuses: Vec<(String, String)> = c
        .parts()
        .unwrap()
        .into_iter()
        .map(|p| (p.name, p.status))
        .collect();
    assert_eq!(
        statuses,
        [
            ("cross".to_string(), "ok".to_string()),
            ("el".into(), "ok".into()),
            ("tmodel".into(), "failed".into())
        ]
    );
    let shard_rows: i64 = GraphDb::open(&shard)
        .unwrap()
        .connection()
        .query_row(
            "SELECT COUNT(*) FROM graph_complexity WHERE object = 'el'",
            [],
            |r| r.get(0),
        )
        .unwrap();
    let (rows, objects): (i64, i64) = c
        .connection()
        .query_row(
            "SELECT COUNT(*), COUNT(DISTINCT object) FROM graph_complexity",
            [],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .unwrap();
    assert_eq!(objects, 2);
    assert!(
        rows >= 2 * shard_rows && shard_rows > 0,
        "{rows} {shard_rows}"
    );

    // The query binary, on the catalogue.
    let db_arg = cat.to_str().unwrap();
    let out = run(
        "query",
        &["inspect", "--db", db_arg, "--object", "el"],
        ws.path(),
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.starts_with("object el:"), "{text}");
    let plan = [
        "plan",
        "--db",
        db_arg,
        "--cell",
        "assets/cells/default.toml",
        "--object",
        "el",
        "--supports",
        "plane,gripper",
        "--k",
        "24",
        "--start",
        "2,0.5,0.0,0.0",
        "--goal",
        "3,0.5,0.0,1.57",
    ];
    let out = run("query", &plan, ws.path());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(matches!(out.status.code(), Some(0 | 3)), "{json}");
    assert_eq!(json["object"], "el");
    let mut failed = plan;
    failed[6] = "tmodel";
    let out = run("query", &failed, ws.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains(&shown) && err.contains("`tmodel`"), "{err}");

    // A listed shard that is gone.
    std::fs::remove_file(cat.parent().unwrap().join("shards/cross.sqlite")).unwrap();
    let e = GraphDb::open_part(&cat, "cross").err().unwrap();
    assert!(matches!(e, StoreError::ShardMissing { .. }), "{e}");
    assert!(e.to_string().contains("shards/cross.sqlite"), "{e}");
}
