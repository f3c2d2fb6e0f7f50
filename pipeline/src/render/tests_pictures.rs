//! Tests of the shape meshes, the glTF export, the graph drawings and the picture scenes.

use super::meshes::*;
use super::pictures::graph::{graph_png, graph_svg, layout, support_colour, GraphEdge, GraphNode};
use super::pictures::placements::{placement_scene, PlacementView, StationView};
use super::pictures::plan::{moving_scene, plan_glb, PlanCell, PlanFrame};
use super::*;
use crate::mesh::Mesh;
use regrasp_query::cell::Cell;
use regrasp_query::math::{Point3, Pose, Vector3};
use regrasp_query::shapes::Capsule;
use regrasp_query::support::Support;
use serde_json::Value;
use std::collections::BTreeMap;

/// Every directed edge once and its reverse once (closed, consistently wound), and the signed
/// volume by the divergence theorem.
fn closed_volume(m: &Mesh) -> f64 {
    let mut edges: BTreeMap<(u32, u32), i32> = BTreeMap::new();
    for t in &m.triangles {
        for k in 0..3 {
            *edges.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &edges {
        assert_eq!(n, 1, "edge {a}-{b} used {n} times in one direction");
        assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} has no twin");
    }
    (0..m.triangles.len()).map(|t| {
        let [a, b, c] = m.corners(t);
        a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
    }).sum()
}

#[test]
fn shape_meshes_are_closed_outward_and_of_the_right_volume() {
    let v = closed_volume(&box_mesh(Vector3::new(0.1, 0.2, 0.3)));
    assert!((v - 0.048).abs() < 1e-12, "box volume {v}");
    let pi = std::f64::consts::PI;
    let v = closed_volume(&cylinder_mesh(0.5, -1.0, 1.0, 64));
    // A 64-gon inscribed in the circle: area 0.5 n r² sin(2π/n).
    let exact = 0.5 * 64.0 * 0.25 * (2.0 * pi / 64.0).sin() * 2.0;
    assert!((v - exact).abs() < 1e-9, "cylinder {v} vs {exact}");
    let cap = Capsule { a: Point3::new(0.1, 0.2, 0.3), b: Point3::new(0.5, -0.1, 0.9), radius: 0.05 };
    let m = capsule_mesh(&cap, 32);
    let len = (cap.b - cap.a).norm();
    let analytic = pi * 0.05f64.powi(2) * len + 4.0 / 3.0 * pi * 0.05f64.powi(3);
    let v = closed_volume(&m);
    assert!(v > 0.0 && (v - analytic).abs() < 0.03 * analytic, "capsule {v} vs {analytic}");
    // Every vertex lies on the capsule's surface: at `radius` from the core segment.
    for p in &m.vertices {
        let t = ((p - cap.a).dot(&(cap.b - cap.a)) / len.powi(2)).clamp(0.0, 1.0);
        let d = (p - (cap.a + (cap.b - cap.a) * t)).norm();
        assert!((d - 0.05).abs() < 1e-12, "vertex {p:?} at {d}");
    }
    let e = box_edges(&regrasp_query::shapes::Obb { pose: Pose::identity(), half: Vector3::new(1.0, 2.0, 3.0) });
    let total: f64 = e.iter().map(|(a, b)| (b - a).norm()).sum();
    assert!((total - 4.0 * (2.0 + 4.0 + 6.0)).abs() < 1e-12);
}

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
    assert_eq!(doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize, bin_len);
    let views = doc["bufferViews"].as_array().unwrap();
    for v in views {
        let (o, l) = (v["byteOffset"].as_u64().unwrap() as usize, v["byteLength"].as_u64().unwrap() as usize);
        assert!(o % 4 == 0 && o + l <= bin_len);
    }
    let accessors = doc["accessors"].as_array().unwrap();
    for a in accessors {
        let v = &views[a["bufferView"].as_u64().unwrap() as usize];
        let width = match a["type"].as_str().unwrap() { "SCALAR" => 1, "VEC3" => 3, t => panic!("type {t}") };
        let count = a["count"].as_u64().unwrap() as usize;
        assert!(count >= 1);
        assert_eq!(count * width * 4, v["byteLength"].as_u64().unwrap() as usize);
        if let Some(min) = a.get("min") {
            // The bounds must be those of the stored floats.
            let o = v["byteOffset"].as_u64().unwrap() as usize;
            for c in 0..width {
                let vals: Vec<f32> = (0..count).map(|i| f32::from_le_bytes(bin[o + 4 * (i * width + c)..][..4].try_into().unwrap())).collect();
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
        assert!((p["material"].as_u64().unwrap() as usize) < doc["materials"].as_array().unwrap().len());
    }
    for n in nodes {
        for c in n.get("children").and_then(Value::as_array).into_iter().flatten() {
            assert!((c.as_u64().unwrap() as usize) < nodes.len());
        }
    }
    doc
}

#[test]
fn glb_export_has_valid_chunks_accessors_and_step_nodes() {
    let mut fixed = Scene::new();
    add_obb(&mut fixed, "table", &regrasp_query::shapes::Obb { pose: Pose::identity(), half: Vector3::new(1.0, 1.0, 0.01) }, Rgb::WHITE);
    let steps: Vec<(String, Scene)> = (0..3)
        .map(|i| {
            let mut s = Scene::new();
            let cap = Capsule { a: Point3::new(0.0, 0.0, 0.1 * i as f64), b: Point3::new(0.3, 0.0, 0.5), radius: 0.04 };
            add_capsule(&mut s, "link", &cap, Rgb::hex(0xff8800));
            add_obb(&mut s, "part", &regrasp_query::shapes::Obb { pose: Pose::translation(0.2, 0.1, 0.05), half: Vector3::new(0.05, 0.05, 0.05) }, Rgb::WHITE);
            (format!("step {}", i + 1), s)
        })
        .collect();
    let bytes = glb::scenes_glb(&fixed, &steps).unwrap();
    assert_eq!(bytes, glb::scenes_glb(&fixed, &steps).unwrap(), "deterministic");
    let doc = check_glb(&bytes);
    assert_eq!(doc["meshes"].as_array().unwrap().len(), 1 + 3 * 2);
    assert_eq!(doc["materials"].as_array().unwrap().len(), 2, "one material per colour");
    assert_eq!(doc["scenes"].as_array().unwrap().len(), 4);
    let names: Vec<&str> = doc["nodes"].as_array().unwrap().iter().map(|n| n["name"].as_str().unwrap()).collect();
    for want in ["static", "static/table", "step 1", "step 2/link", "step 3/part"] {
        assert!(names.contains(&want), "no node {want} in {names:?}");
    }
    let anim = &doc["animations"][0];
    assert_eq!(anim["channels"].as_array().unwrap().len(), 3);
    assert!(glb::scenes_glb(&Scene::new(), &[]).is_err());
}

fn cell() -> Cell {
    Cell::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml")).unwrap()
}

#[test]
fn key_frame_scene_puts_the_gripper_at_the_forward_kinematics_tcp() {
    let cell = cell();
    let pc = PlanCell::from_cell(&cell, &[Support::Plane, Support::Gripper]).unwrap();
    let part = box_mesh(Vector3::new(0.02, 0.02, 0.02));
    let frame = PlanFrame { label: "pick plane".into(), joints: [0.0; 6], world_t_object: Pose::translation(0.7, 0.0, 0.02), jaw_width: 0.04, support: Some(Support::Plane) };
    let s = moving_scene(&pc, &part, &frame);
    // All joints zero: flange at (0.515, 0, 0.712) pointing along +x, so the TCP is tcp_offset further.
    let pad = s.meshes.iter().find(|m| m.name == "gripper/pad+").unwrap();
    let centre = pad.pose.translation.vector;
    assert!((centre.x - (0.515 + cell.gripper.tcp_offset)).abs() < 1e-9, "{centre:?}");
    assert!((centre.z - 0.712).abs() < 0.03 && (centre.y.abs() - (0.02 + cell.gripper.pad_thickness / 2.0)).abs() < 1e-9);
    let forearm = s.meshes.iter().find(|m| m.name == "forearm").unwrap();
    let (lo, hi) = super::scene::bounds_of(forearm.mesh.vertices.iter().copied()).unwrap();
    assert!(lo.x < 0.07 && hi.x > 0.45 && (hi.z - (0.712 + 0.06)).abs() < 1e-9);
    let glb = plan_glb(&pc, &part, &[frame.clone(), frame]).unwrap();
    let doc = check_glb(&glb);
    let names: Vec<&str> = doc["nodes"].as_array().unwrap().iter().map(|n| n["name"].as_str().unwrap()).collect();
    assert!(names.contains(&"step 2: pick plane/upper_arm") && names.contains(&"static/mount"), "{names:?}");
}

#[test]
fn placement_scenes_draw_their_support() {
    let cell = cell();
    let station = StationView::from_cell(&cell);
    let part = box_mesh(Vector3::new(0.02, 0.03, 0.01));
    let at = |support, jaw| PlacementView { id: 3, support, station_t_object: Pose::translation(0.0, 0.0, 0.01), fixed_jaw: jaw };
    let names = |s: &Scene| s.meshes.iter().map(|m| m.name.clone()).collect::<Vec<_>>();
    let (plane, _) = placement_scene(&part, &at(Support::Plane, None), &station).unwrap();
    assert_eq!(names(&plane), ["table", "part"]);
    let (pin, frame) = placement_scene(&part, &at(Support::Pin, None), &station).unwrap();
    assert!(names(&pin).contains(&"pin".to_string()));
    assert!(frame.iter().any(|p| p.z >= cell.station.pin.height), "the pin's top is framed");
    let (g, _) = placement_scene(&part, &at(Support::Gripper, Some(0.04)), &station).unwrap();
    assert!(names(&g).contains(&"fixed_gripper/pad-".to_string()) && names(&g).contains(&"mount".to_string()));
    let e = placement_scene(&part, &at(Support::Gripper, None), &station).unwrap_err();
    assert!(e.to_string().contains("placement 3"), "{e}");
}

fn graph() -> (Vec<GraphNode>, Vec<GraphEdge>) {
    let sup = [Support::Plane, Support::Gripper, Support::Plane, Support::Pin, Support::Gripper];
    let nodes = sup.iter().enumerate().map(|(i, s)| GraphNode { support: *s, label: format!("p{i} <{}>", s.name()) }).collect();
    let edges = vec![GraphEdge { a: 0, b: 1, weight: 9 }, GraphEdge { a: 1, b: 2, weight: 1 }, GraphEdge { a: 3, b: 4, weight: 4 }];
    (nodes, edges)
}

#[test]
fn graph_svg_has_one_circle_per_node_and_one_line_per_edge() {
    let (nodes, edges) = graph();
    let svg = graph_svg(&nodes, &edges, "el plane+pin+gripper k=24", 400, 300).unwrap();
    assert_eq!(svg.matches("<circle").count(), 5);
    assert_eq!(svg.matches("<line").count(), 3);
    assert_eq!(svg.matches("<svg").count(), 1);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("&lt;plane&gt;") && !svg.contains("<plane>"), "labels are escaped");
    assert_eq!(svg.matches("<rect").count(), 1 + 3, "background and one swatch per support");
    let l = layout(&nodes, &edges, 400, 300).unwrap();
    assert!(l.edge_widths[0] > l.edge_widths[2] && l.edge_widths[2] > l.edge_widths[1]);
    let bad = [GraphEdge { a: 0, b: 7, weight: 1 }];
    assert!(graph_svg(&nodes, &bad, "", 400, 300).unwrap_err().to_string().contains("0-7"));
}

#[test]
fn graph_png_draws_nodes_in_their_support_colour_and_edges_between() {
    let (nodes, edges) = graph();
    let img = graph_png(&nodes, &edges, "g", 400, 300).unwrap();
    let l = layout(&nodes, &edges, 400, 300).unwrap();
    for (n, c) in nodes.iter().zip(&l.centres) {
        assert_eq!(img.get(c[0] as u32, c[1] as u32).unwrap(), support_colour(n.support).to_u8());
    }
    let (p, q) = (l.centres[0], l.centres[1]);
    let mid = img.get(((p[0] + q[0]) / 2.0) as u32, ((p[1] + q[1]) / 2.0) as u32).unwrap();
    assert!(mid[0] < 200, "the heavy edge passes through its midpoint: {mid:?}");
}

#[test]
fn panels_are_spread_over_long_lists() {
    use super::pictures::placements::spread;
    assert_eq!(spread(3, 24), [0, 1, 2]);
    let s = spread(1000, 4);
    assert_eq!(s, [0, 250, 500, 750]);
    assert!(spread(25, 24).windows(2).all(|w| w[0] < w[1]));
}
