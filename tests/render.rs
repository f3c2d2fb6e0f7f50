//! The `render` binary end to end on a small database the real stages built (one part, coarse
//! grasps): `render all` draws the grasps, the grasp set of k and the placements on each support,
//! `render graph` the regrasp graph as SVG and PNG, and `render plan` the key frames and the glTF
//! file of a plan the query CLI found; every picture is a PNG of the size asked for. An unknown
//! object or a missing plan file is an error naming it (exit code 1), a bad argument a usage error
//! (exit code 2).

use regrasp::{run, run_ok, small_database, workspace};
use std::path::Path;

/// The width and height of a PNG file, from its IHDR chunk; panics if it is not a PNG.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.len() > 24 && bytes.starts_with(b"\x89PNG\r\n\x1a\n") && &bytes[12..16] == b"IHDR",
        "{} is not a PNG",
        path.display()
    );
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn render_draws_grasps_placements_a_graph_and_a_plan_of_a_small_database() {
    let ws = workspace();
    small_database(ws.path(), "el");
    let common = [
        "--manifest",
        "assets/objects.toml",
        "--data",
        "data",
        "--cell",
        "assets/cells/default.toml",
        "--out",
        "render",
    ];
    let out = run_ok(
        "render",
        &[
            &["all"][..],
            &common,
            &["--only", "el", "--width", "320", "--height", "240"],
        ]
        .concat(),
        ws.path(),
    );
    let dir = ws.path().join("render/el");
    assert!(out.contains("-> render/el"), "{out}");
    for name in ["grasps.png", "representatives_k24.png"] {
        assert_eq!(png_size(&dir.join(name)), (320, 240), "{name}");
    }
    png_size(&dir.join("representatives_k24_sheet.png"));
    for support in ["plane", "pin", "gripper"] {
        let (w, h) = png_size(&dir.join(format!("placements_{support}.png")));
        assert!(w > 0 && h > 0);
        assert!(
            out.contains(&format!("placements_{support}.png (")),
            "{out}"
        );
    }

    let out = run_ok(
        "render",
        &[
            "graph",
            "--db",
            "data/regrasp.sqlite",
            "--object",
            "el",
            "--supports",
            "plane,gripper",
            "--k",
            "24",
            "--size",
            "300",
            "--out",
            "render",
        ],
        ws.path(),
    );
    assert!(out.contains("el plane+gripper k=24:"), "{out}");
    let svg = std::fs::read_to_string(dir.join("graph_plane+gripper_k24.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(
        png_size(&dir.join("graph_plane+gripper_k24.png")),
        (300, 300)
    );

    // The demo's task (`make demo`), planned by the query CLI on this database.
    let plan = run(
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
            "24",
            "--start",
            "2,0.5,0.0,0.0",
            "--goal",
            "3,0.5,0.0,1.57",
        ],
        ws.path(),
    );
    assert_eq!(
        plan.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&plan.stderr)
    );
    std::fs::write(ws.path().join("plan.json"), &plan.stdout).unwrap();
    let steps = serde_json::from_slice::<serde_json::Value>(&plan.stdout).unwrap()["steps"]
        .as_array()
        .unwrap()
        .len();
    let out = run_ok(
        "render",
        &[
            &["plan", "--plan", "plan.json", "--object", "el"][..],
            &common,
        ]
        .concat(),
        ws.path(),
    );
    assert!(
        out.contains(&format!(
            "{steps} steps -> render/el/plan_keyframes.png, plan.glb"
        )),
        "{out}"
    );
    png_size(&dir.join("plan_keyframes.png"));
    let glb = std::fs::read(dir.join("plan.glb")).unwrap();
    assert!(glb.starts_with(b"glTF"), "a binary glTF file");
    assert_eq!(
        u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize,
        glb.len(),
        "the glTF header's length is the file's"
    );
    // The plan carries its trajectory, so its motion is written too, as an animated glTF.
    assert!(out.contains("plan_motion.glb ("), "{out}");
    let motion = std::fs::read(dir.join("plan_motion.glb")).unwrap();
    let json_len = u32::from_le_bytes(motion[12..16].try_into().unwrap()) as usize;
    let doc: serde_json::Value = serde_json::from_slice(&motion[20..20 + json_len]).unwrap();
    assert_eq!(doc["animations"][0]["name"], "motion");
    assert!(doc["animations"][0]["channels"].as_array().unwrap().len() >= 2 * 6);
}

#[test]
fn render_names_what_it_cannot_draw_and_refuses_bad_arguments() {
    let ws = workspace();
    small_database(ws.path(), "el");
    let cases: [(&[&str], i32, &str); 4] = [
        (
            &["graph", "--db", "data/regrasp.sqlite", "--object", "nope"],
            1,
            "data/regrasp.sqlite: no object `nope`",
        ),
        (
            &["plan", "--plan", "missing.json", "--object", "el"],
            1,
            "missing.json",
        ),
        (&["grasps", "--k", "many"], 2, "'--k <K>'"),
        (&["frobnicate"], 2, "frobnicate"),
    ];
    for (args, code, says) in cases {
        let out = run("render", args, ws.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!ws.path().join("data/render").exists(), "nothing drawn");
}
