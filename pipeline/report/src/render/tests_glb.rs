//! Tests of the glTF export (structure checked by parsing the bytes back) and of the plan key
//! frames it exports.

use super::meshes::*;
use super::pictures::plan::{motion_glb, moving_scene, plan_glb, PlanCell, PlanFrame};
use super::*;
use regrasp_query::cell::Cell;
use regrasp_query::math::{Point3, Pose, Vector3};
use regrasp_query::shapes::Capsule;
use regrasp_query::support::Support;
use serde_json::Value;

fn u32_at(b: &[u8], i: usize) -> usize {
    u32::from_le_bytes(b[i..i + 4].try_into().unwrap()) as usize
}

/// Parses a GLB and checks its structure; returns the JSON document.
fn check_glb(bytes: &[u8]) -> Value {
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(bytes, 4), 2);
    assert_eq!(u32_at(bytes, 8), bytes.len());
    let json_len = u32_at(bytes, 12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let doc: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    let bin_len = u32_at(bytes, bin_at);
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_len % 4, 0);
    assert_eq!(bin_at + 8 + bin_len, bytes.len());
    let bin = &bytes[bin_at + 8..];
    assert_eq!(doc["asset"]["version"], "2.0");
    assert_eq!(
        doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        bin_len
    );
    let views = doc["bufferViews"].as_array().unwrap();
    for v in views {
        let (o, l) = (
            v["byteOffset"].as_u64().unwrap() as usize,
            v["byteLength"].as_u64().unwrap() as usize,
        );
        assert!(o % 4 == 0 && o + l <= bin_len);
    }
    let accessors = doc["accessors"].as_array().unwrap();
    for a in accessors {
        let v = &views[a["bufferView"].as_u64().unwrap() as usize];
        let width = match a["type"].as_str().unwrap() {
            "SCALAR" => 1,
            "VEC3" => 3,
            "VEC4" => 4,
            t => panic!("type {t}"),
        };
        let count = a["count"].as_u64().unwrap() as usize;
        assert!(count >= 1);
        assert_eq!(
            count * width * 4,
            v["byteLength"].as_u64().unwrap() as usize
        );
        if let Some(min) = a.get("min") {
            // The bounds must be those of the stored floats.
            let o = v["byteOffset"].as_u64().unwrap() as usize;
            for c in 0..width {
                let vals: Vec<f32> = (0..count)
                    .map(|i| {
                        f32::from_le_bytes(bin[o + 4 * (i * width + c)..][..4].try_into().unwrap())
                    })
                    .collect();
                let lo = vals.iter().copied().fold(f32::INFINITY, f32::min);
                let hi = vals.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                assert_eq!(min[c].as_f64().unwrap() as f32, lo);
                assert_eq!(a["max"][c].as_f64().unwrap() as f32, hi);
            }
        }
    }
    let nodes = doc["nodes"].as_array().unwrap();
    for m in doc["meshes"].as_array().unwrap() {
        let p = &m["primitives"][0];
        let pos = &accessors[p["attributes"]["POSITION"].as_u64().unwrap() as usize];
        let nor = &accessors[p["attributes"]["NORMAL"].as_u64().unwrap() as usize];
        assert!(pos.get("min").is_some() && pos["count"] == nor["count"]);
        assert_eq!(pos["count"].as_u64().unwrap() % 3, 0);
        assert!(
            (p["material"].as_u64().unwrap() as usize) < doc["materials"].as_array().unwrap().len()
        );
    }
    // Animation data lives in views without a vertex-buffer target (the validator's
    // BUFFER_VIEW_TARGET_OVERRIDE); vertex attributes in views with one.
    for anim in doc
        .get("animations")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        for sm in anim["samplers"].as_array().unwrap() {
            for key in ["input", "output"] {
                let a = &accessors[sm[key].as_u64().unwrap() as usize];
                assert!(views[a["bufferView"].as_u64().unwrap() as usize]
                    .get("target")
                    .is_none());
            }
        }
    }
    for n in nodes {
        for c in n
            .get("children")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            assert!((c.as_u64().unwrap() as usize) < nodes.len());
        }
    }
    doc
}

#[test]
fn glb_export_has_valid_chunks_accessors_and_step_nodes() {
    let mut fixed = Scene::new();
    add_obb(
        &mut fixed,
        "table",
        &regrasp_query::shapes::Obb {
            pose: Pose::identity(),
            half: Vector3::new(1.0, 1.0, 0.01),
        },
        Rgb::WHITE,
    );
    let steps: Vec<(String, Scene)> = (0..3)
        .map(|i| {
            let mut s = Scene::new();
            let cap = Capsule {
                a: Point3::new(0.0, 0.0, 0.1 * i as f64),
                b: Point3::new(0.3, 0.0, 0.5),
                radius: 0.04,
            };
            add_capsule(&mut s, "link", &cap, Rgb::hex(0xff8800));
            add_obb(
                &mut s,
                "part",
                &regrasp_query::shapes::Obb {
                    pose: Pose::translation(0.2, 0.1, 0.05),
                    half: Vector3::new(0.05, 0.05, 0.05),
                },
                Rgb::WHITE,
            );
            (format!("step {}", i + 1), s)
        })
        .collect();
    let bytes = glb::scenes_glb(&fixed, &steps).unwrap();
    assert_eq!(
        bytes,
        glb::scenes_glb(&fixed, &steps).unwrap(),
        "deterministic"
    );
    let doc = check_glb(&bytes);
    assert_eq!(doc["meshes"].as_array().unwrap().len(), 1 + 3 * 2);
    assert_eq!(
        doc["materials"].as_array().unwrap().len(),
        2,
        "one material per colour"
    );
    assert_eq!(doc["scenes"].as_array().unwrap().len(), 4);
    let names = node_names(&doc);
    for want in [
        "static",
        "static/table",
        "step 1",
        "step 2/link",
        "step 3/part",
    ] {
        assert!(names.contains(&want), "no node {want} in {names:?}");
    }
    let anim = &doc["animations"][0];
    assert_eq!(anim["channels"].as_array().unwrap().len(), 3);
    assert!(glb::scenes_glb(&Scene::new(), &[]).is_err());
}

/// The names of a glTF document's nodes.
fn node_names(doc: &Value) -> Vec<&str> {
    doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["name"].as_str().unwrap())
        .collect()
}

pub(super) fn cell() -> Cell {
    Cell::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cells/default.toml"),
    )
    .unwrap()
}

#[test]
fn key_frame_scene_puts_the_gripper_at_the_forward_kinematics_tcp() {
    let cell = cell();
    let pc = PlanCell::from_cell(&cell, &[Support::Plane, Support::Gripper]).unwrap();
    let part = box_mesh(Vector3::new(0.02, 0.02, 0.02));
    let frame = PlanFrame {
        label: "pick plane".into(),
        joints: [0.0; 6],
        world_t_object: Pose::translation(0.7, 0.0, 0.02),
        jaw_width: 0.04,
        support: Some(Support::Plane),
    };
    let s = moving_scene(&pc, &part, &frame);
    // All joints zero: flange at (0.515, 0, 0.712) pointing along +x, so the TCP is tcp_offset further.
    let pad = s.meshes.iter().find(|m| m.name == "gripper/pad+").unwrap();
    let centre = pad.pose.translation.vector;
    assert!(
        (centre.x - (0.515 + cell.gripper.tcp_offset)).abs() < 1e-9,
        "{centre:?}"
    );
    assert!(
        (centre.z - 0.712).abs() < 0.03
            && (centre.y.abs() - (0.02 + cell.gripper.pad_thickness / 2.0)).abs() < 1e-9
    );
    let forearm = s.meshes.iter().find(|m| m.name == "forearm").unwrap();
    let (lo, hi) = super::scene::bounds_of(forearm.mesh.vertices.iter().copied()).unwrap();
    assert!(lo.x < 0.07 && hi.x > 0.45 && (hi.z - (0.712 + 0.06)).abs() < 1e-9);
    let glb = plan_glb(&pc, &part, &[frame.clone(), frame]).unwrap();
    let doc = check_glb(&glb);
    let names = node_names(&doc);
    assert!(
        names.contains(&"step 2: pick plane/upper_arm") && names.contains(&"static/mount"),
        "{names:?}"
    );
}

#[test]
fn the_static_scene_draws_the_cell_obstacles_where_they_stand() {
    let cell = Cell::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cells/wall.toml"),
    )
    .unwrap();
    let pc = PlanCell::from_cell(&cell, &[Support::Plane]).unwrap();
    let s = super::pictures::plan::static_scene(&pc);
    for o in &cell.obstacles {
        let m = s
            .meshes
            .iter()
            .find(|m| m.name == format!("obstacle/{}", o.name))
            .unwrap_or_else(|| panic!("no obstacle/{}", o.name));
        // The drawn box's vertices are the obstacle's corners: centre +- half extents along its
        // turned axes.
        let (sn, cs) = o.yaw.sin_cos();
        let [hx, hy, hz] = o.half_extents;
        for v in &m.mesh.vertices {
            let p = m.pose * v;
            let (dx, dy) = (p.x - o.centre[0], p.y - o.centre[1]);
            let (u, w) = (cs * dx + sn * dy, -sn * dx + cs * dy);
            assert!(
                (u.abs() - hx).abs() < 1e-9
                    && (w.abs() - hy).abs() < 1e-9
                    && ((p.z - o.centre[2]).abs() - hz).abs() < 1e-9,
                "{p:?}"
            );
        }
    }
    assert!(
        PlanCell::from_cell(&super::tests_glb::cell(), &[Support::Plane])
            .unwrap()
            .obstacles
            .is_empty()
    );
}

/// The floats of accessor `a` of a GLB.
fn accessor_floats(bytes: &[u8], doc: &Value, a: usize) -> Vec<f32> {
    let json_len = u32_at(bytes, 12);
    let bin = &bytes[20 + json_len + 8..];
    let acc = &doc["accessors"][a];
    let view = &doc["bufferViews"][acc["bufferView"].as_u64().unwrap() as usize];
    let (o, l) = (
        view["byteOffset"].as_u64().unwrap() as usize,
        view["byteLength"].as_u64().unwrap() as usize,
    );
    bin[o..o + l]
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn the_motion_animation_moves_each_node_where_the_trajectory_puts_it() {
    use regrasp_query::math::pose_to_rows;
    let cell = cell();
    let pc = PlanCell::from_cell(&cell, &[Support::Plane]).unwrap();
    let part = box_mesh(Vector3::new(0.02, 0.02, 0.02));
    let home = cell.robot.home;
    let grasp = [0.1, 0.5, 0.2, 0.0, 0.8, 0.0];
    let lift = [0.1, 0.45, 0.2, 0.0, 0.85, 0.0];
    let place = [-0.3, 0.5, 0.2, 0.0, 0.8, 0.0];
    let tcp = |q: &[f64; 6]| pc.world_t_tcp(q);
    // The part held 3 cm along the TCP's z from the TCP.
    let tcp_t_object = Pose::translation(0.0, 0.0, 0.03);
    let obj0 = tcp(&grasp) * tcp_t_object;
    let obj1 = tcp(&place) * tcp_t_object;
    let step = |action: &str, q: [f64; 6], obj: &Pose| {
        serde_json::json!({
            "action": action, "support": "start", "placement": 0, "node": null, "grasp": 0,
            "object_pose": pose_to_rows(obj), "tcp_pose": pose_to_rows(&tcp(&q)),
            "jaw_width": 0.04, "joints": q, "approach_joints": q, "lift_joints": q, "branch": 0,
        })
    };
    let point = |t: f64, q: [f64; 6], w: f64, segment: &str, step: Option<u32>| serde_json::json!({"t": t, "joints": q, "gripper_width": w, "segment": segment, "step": step});
    let plan: regrasp_query::plan::Plan = serde_json::from_value(serde_json::json!({
        "found": true, "object": "cube", "supports": "plane", "k": 0, "regrasps": 0,
        "steps": [step("pick", grasp, &obj0), step("place", place, &obj1)],
        "timing": regrasp_query::plan::Timing::default(),
        "execution_time_s": 5.0,
        "trajectory": [
            point(0.0, home, 0.06, "home", None),
            point(1.0, grasp, 0.06, "transit", Some(0)),
            point(1.6, grasp, 0.04, "close", Some(0)),
            point(2.0, lift, 0.04, "lift", Some(0)),
            point(3.0, place, 0.04, "transit", Some(1)),
            point(3.6, place, 0.06, "open", Some(1)),
            point(5.0, home, 0.06, "transit", None),
        ],
    }))
    .unwrap();
    let glb = motion_glb(&pc, &part, &plan, 0.25).unwrap();
    let doc = check_glb(&glb);
    let anim = &doc["animations"][0];
    assert_eq!(anim["name"], "motion");
    let nodes = doc["nodes"].as_array().unwrap();
    let node_of = |name: &str| {
        nodes
            .iter()
            .position(|n| n["name"] == format!("motion/{name}"))
            .unwrap_or_else(|| panic!("no node motion/{name}"))
    };
    // The animated pose of a node at the key time `t`.
    let animated = |node: usize, t: f32| -> Pose {
        let mut tr = None;
        let mut rot = None;
        for c in anim["channels"].as_array().unwrap() {
            if c["target"]["node"].as_u64().unwrap() as usize != node {
                continue;
            }
            let sampler = &anim["samplers"][c["sampler"].as_u64().unwrap() as usize];
            let times = accessor_floats(&glb, &doc, sampler["input"].as_u64().unwrap() as usize);
            let k = times
                .iter()
                .position(|x| (x - t).abs() < 1e-6)
                .expect("a key at t");
            let out = accessor_floats(&glb, &doc, sampler["output"].as_u64().unwrap() as usize);
            match c["target"]["path"].as_str().unwrap() {
                "translation" => {
                    tr = Some(Vector3::new(
                        out[3 * k] as f64,
                        out[3 * k + 1] as f64,
                        out[3 * k + 2] as f64,
                    ))
                }
                "rotation" => {
                    let q = nalgebra::Quaternion::new(
                        out[4 * k + 3] as f64,
                        out[4 * k] as f64,
                        out[4 * k + 1] as f64,
                        out[4 * k + 2] as f64,
                    );
                    rot = Some(nalgebra::UnitQuaternion::from_quaternion(q));
                }
                p => panic!("path {p}"),
            }
        }
        Pose::from_parts(nalgebra::Translation3::from(tr.unwrap()), rot.unwrap())
    };
    let close = |a: &Pose, b: &Pose| {
        (a.translation.vector - b.translation.vector).norm() < 1e-5
            && a.rotation.angle_to(&b.rotation) < 1e-5
    };
    // The part: resting at the start until the close, carried at the lift, resting where placed
    // after the open.
    let p = node_of("part");
    assert!(close(&animated(p, 1.0), &obj0));
    assert!(close(&animated(p, 2.0), &(tcp(&lift) * tcp_t_object)));
    assert!(close(&animated(p, 5.0), &obj1));
    // A link: its capsule's axis, moved by the node's animated transform from where it was baked
    // (home), lands on the chain points at each key (independent of the poses the export used).
    let link = &cell
        .robot
        .links
        .iter()
        .find(|l| l.name == "forearm")
        .unwrap();
    let axis = |q: &[f64; 6]| {
        let c = pc.arm.chain_points(q).capsule(link).unwrap();
        (c.a, c.b)
    };
    let f = node_of("forearm");
    let (a0, b0) = axis(&home);
    for (t, q) in [(1.0, grasp), (2.0, lift), (3.0, place)] {
        let m = animated(f, t);
        let (a, b) = axis(&q);
        assert!(
            (m * a0 - a).norm() < 1e-5 && (m * b0 - b).norm() < 1e-5,
            "forearm at {t} s"
        );
    }
    // The gripper's pads follow the TCP and the width.
    let pad = node_of("gripper/pad+");
    let expected = cell.gripper.boxes(0.04)[3].transformed(&tcp(&lift)).pose;
    assert!(close(&animated(pad, 2.0), &expected));
    // A plan without a trajectory has nothing to animate.
    let none = regrasp_query::plan::Plan {
        trajectory: Vec::new(),
        ..plan
    };
    assert!(motion_glb(&pc, &part, &none, 0.25)
        .unwrap_err()
        .to_string()
        .contains("no trajectory"));
}
