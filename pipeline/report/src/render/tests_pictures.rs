//! Tests of the shape meshes, the graph drawings and the picture scenes.

use super::meshes::*;
use super::pictures::graph::{graph_png, graph_svg, layout, support_colour, GraphEdge, GraphNode};
use super::pictures::placements::{placement_scene, PlacementView, StationView};
use super::tests_glb::cell;
use super::*;
use crate::mesh::Mesh;
use regrasp_query::math::{Point3, Pose, Vector3};
use regrasp_query::shapes::Capsule;
use regrasp_query::support::Support;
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
    (0..m.triangles.len())
        .map(|t| {
            let [a, b, c] = m.corners(t);
            a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
        })
        .sum()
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
    let cap = Capsule {
        a: Point3::new(0.1, 0.2, 0.3),
        b: Point3::new(0.5, -0.1, 0.9),
        radius: 0.05,
    };
    let m = capsule_mesh(&cap, 32);
    let len = (cap.b - cap.a).norm();
    let analytic = pi * 0.05f64.powi(2) * len + 4.0 / 3.0 * pi * 0.05f64.powi(3);
    let v = closed_volume(&m);
    assert!(
        v > 0.0 && (v - analytic).abs() < 0.03 * analytic,
        "capsule {v} vs {analytic}"
    );
    // Every vertex lies on the capsule's surface: at `radius` from the core segment.
    for p in &m.vertices {
        let t = ((p - cap.a).dot(&(cap.b - cap.a)) / len.powi(2)).clamp(0.0, 1.0);
        let d = (p - (cap.a + (cap.b - cap.a) * t)).norm();
        assert!((d - 0.05).abs() < 1e-12, "vertex {p:?} at {d}");
    }
    let e = box_edges(&regrasp_query::shapes::Obb {
        pose: Pose::identity(),
        half: Vector3::new(1.0, 2.0, 3.0),
    });
    let total: f64 = e.iter().map(|(a, b)| (b - a).norm()).sum();
    assert!((total - 4.0 * (2.0 + 4.0 + 6.0)).abs() < 1e-12);
}

#[test]
fn placement_scenes_draw_their_support() {
    let cell = cell();
    let station = StationView::from_cell(&cell);
    let part = box_mesh(Vector3::new(0.02, 0.03, 0.01));
    let at = |support, jaw| PlacementView {
        id: 3,
        support,
        station_t_object: Pose::translation(0.0, 0.0, 0.01),
        fixed_jaw: jaw,
    };
    let names = |s: &Scene| s.meshes.iter().map(|m| m.name.clone()).collect::<Vec<_>>();
    let (plane, _) = placement_scene(&part, &at(Support::Plane, None), &station).unwrap();
    assert_eq!(names(&plane), ["table", "part"]);
    let (pin, frame) = placement_scene(&part, &at(Support::Pin, None), &station).unwrap();
    assert!(names(&pin).contains(&"pin".to_string()));
    assert!(
        frame.iter().any(|p| p.z >= cell.station.pin.height),
        "the pin's top is framed"
    );
    let (g, _) = placement_scene(&part, &at(Support::Gripper, Some(0.04)), &station).unwrap();
    assert!(
        names(&g).contains(&"fixed_gripper/pad-".to_string())
            && names(&g).contains(&"mount".to_string())
    );
    let e = placement_scene(&part, &at(Support::Gripper, None), &station).unwrap_err();
    assert!(e.to_string().contains("placement 3"), "{e}");
}

fn graph() -> (Vec<GraphNode>, Vec<GraphEdge>) {
    let sup = [
        Support::Plane,
        Support::Gripper,
        Support::Plane,
        Support::Pin,
        Support::Gripper,
    ];
    let nodes = sup
        .iter()
        .enumerate()
        .map(|(i, s)| GraphNode {
            support: *s,
            label: format!("p{i} <{}>", s.name()),
        })
        .collect();
    let edges = vec![
        GraphEdge {
            a: 0,
            b: 1,
            weight: 9,
        },
        GraphEdge {
            a: 1,
            b: 2,
            weight: 1,
        },
        GraphEdge {
            a: 3,
            b: 4,
            weight: 4,
        },
    ];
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
    assert!(
        svg.contains("&lt;plane&gt;") && !svg.contains("<plane>"),
        "labels are escaped"
    );
    assert_eq!(
        svg.matches("<rect").count(),
        1 + 3,
        "background and one swatch per support"
    );
    let l = layout(&nodes, &edges, 400, 300).unwrap();
    assert!(l.edge_widths[0] > l.edge_widths[2] && l.edge_widths[2] > l.edge_widths[1]);
    let bad = [GraphEdge {
        a: 0,
        b: 7,
        weight: 1,
    }];
    assert!(graph_svg(&nodes, &bad, "", 400, 300)
        .unwrap_err()
        .to_string()
        .contains("0-7"));
}

#[test]
fn graph_png_draws_nodes_in_their_support_colour_and_edges_between() {
    let (nodes, edges) = graph();
    let img = graph_png(&nodes, &edges, "g", 400, 300).unwrap();
    let l = layout(&nodes, &edges, 400, 300).unwrap();
    for (n, c) in nodes.iter().zip(&l.centres) {
        assert_eq!(
            img.get(c[0] as u32, c[1] as u32).unwrap(),
            support_colour(n.support).to_u8()
        );
    }
    let (p, q) = (l.centres[0], l.centres[1]);
    let mid = img
        .get(((p[0] + q[0]) / 2.0) as u32, ((p[1] + q[1]) / 2.0) as u32)
        .unwrap();
    assert!(
        mid[0] < 200,
        "the heavy edge passes through its midpoint: {mid:?}"
    );
}

#[test]
fn panels_are_spread_over_long_lists() {
    use super::pictures::placements::spread;
    assert_eq!(spread(3, 24), [0, 1, 2]);
    let s = spread(1000, 4);
    assert_eq!(s, [0, 250, 500, 750]);
    assert!(spread(25, 24).windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn heavy_edges_are_kept_and_drawn_darker() {
    use super::pictures::graph::heaviest_edges;
    let (nodes, edges) = graph();
    assert_eq!(
        heaviest_edges(&edges, 2),
        [edges[0], edges[2]],
        "weights 9 and 4, in input order"
    );
    assert_eq!(heaviest_edges(&edges, 10), edges);
    let l = layout(&nodes, &edges, 400, 300).unwrap();
    let grey = |i: usize| l.edge_colours[i].to_u8()[0];
    assert!(grey(0) < grey(2) && grey(2) < grey(1), "darker with weight");
}
