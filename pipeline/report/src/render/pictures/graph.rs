//! The regrasp graph of an object for one support set: nodes (placements) on a circle, grouped and
//! coloured by support, edges as lines whose width grows with the number of shared grasps. As SVG
//! (for documents) and as PNG (the same layout through the rasteriser).

use super::TEXT_COLOUR;
use crate::render::meshes::disc_mesh;
use crate::render::{
    bad, draw_text, render, Camera, Image, Projection, RenderError, RenderOptions, Rgb, Scene,
    Shading,
};
use crate::render::{Line, SceneMesh};
use regrasp_query::math::{Point3, Pose, Vector3};
use regrasp_query::support::Support;
use std::fmt::Write;

/// A node: a placement on a support.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphNode {
    /// The support it is on.
    pub support: Support,
    /// A short label (shown as a tooltip in the SVG).
    pub label: String,
}

/// An edge between nodes `a` and `b` (indices into the node list) carrying `weight` grasps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GraphEdge {
    /// One end.
    pub a: u32,
    /// The other end.
    pub b: u32,
    /// Grasps valid at both ends.
    pub weight: u32,
}

/// The colour of a support.
pub fn support_colour(s: Support) -> Rgb {
    match s {
        Support::Plane => Rgb::hex(0x1f77b4),
        Support::Pin => Rgb::hex(0xff7f0e),
        Support::Gripper => Rgb::hex(0x2ca02c),
    }
}

/// Node centres (image pixels, y down), node radius and edge widths of a drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphLayout {
    /// Centre of each node, in node order.
    pub centres: Vec<[f64; 2]>,
    /// Radius of every node, px.
    pub node_radius: f64,
    /// Stroke width of each edge, px, in edge order.
    pub edge_widths: Vec<f64>,
    /// Colour of each edge: pale grey for few grasps, dark for the most.
    pub edge_colours: Vec<Rgb>,
}

/// Lays the graph out on a `width` x `height` image: nodes on a circle, clockwise from the top,
/// in the order of their supports (plane, pin, gripper) and then of their index; edge widths from
/// 0.75 px to 4.75 px, and edge colours from pale to dark grey, by the square root of weight over
/// the largest weight.
///
/// Fails when an edge names a node that does not exist or joins a node to itself.
pub fn layout(
    nodes: &[GraphNode],
    edges: &[GraphEdge],
    width: u32,
    height: u32,
) -> Result<GraphLayout, RenderError> {
    for e in edges {
        if e.a as usize >= nodes.len() || e.b as usize >= nodes.len() {
            return Err(RenderError::BadInput(format!(
                "edge {}-{}: the graph has {} nodes",
                e.a,
                e.b,
                nodes.len()
            )));
        }
        if e.a == e.b {
            return Err(RenderError::BadInput(format!(
                "edge {}-{}: joins a node to itself",
                e.a, e.b
            )));
        }
    }
    if width < 64 || height < 64 {
        return Err(bad(
            "graph image size",
            format!("{width}x{height}"),
            "must be at least 64x64 px",
        ));
    }
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&i| (nodes[i].support, i));
    let (cx, cy) = (width as f64 / 2.0, height as f64 / 2.0 + 8.0);
    let ring = (width.min(height) as f64 / 2.0 - 24.0).max(8.0);
    let n = nodes.len().max(1) as f64;
    let mut centres = vec![[0.0; 2]; nodes.len()];
    for (k, &i) in order.iter().enumerate() {
        let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * k as f64 / n;
        centres[i] = [cx + ring * a.cos(), cy + ring * a.sin()];
    }
    let node_radius = (std::f64::consts::PI * ring / n * 0.45).clamp(1.5, 9.0);
    let max_w = edges.iter().map(|e| e.weight).max().unwrap_or(1).max(1) as f64;
    let edge_widths = edges
        .iter()
        .map(|e| 0.75 + 4.0 * (e.weight as f64 / max_w).sqrt())
        .collect();
    let edge_colours = edges
        .iter()
        .map(|e| edge_colour((e.weight as f64 / max_w) as f32))
        .collect();
    Ok(GraphLayout {
        centres,
        node_radius,
        edge_widths,
        edge_colours,
    })
}

/// Edge indices from the lightest to the heaviest, so that heavy edges are drawn on top.
fn draw_order(edges: &[GraphEdge]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..edges.len()).collect();
    order.sort_by_key(|&i| (edges[i].weight, i));
    order
}

/// Edge grey by relative weight in [0, 1]: pale for the lightest, dark for the heaviest.
fn edge_colour(relative: f32) -> Rgb {
    Rgb::hex(0x303030).mix(Rgb::hex(0xd8d8d8), 1.0 - relative.clamp(0.0, 1.0).sqrt())
}

/// The `n` heaviest edges (ties broken by order), in their original order: a graph of hundreds of
/// thousands of edges draws as a solid disc, its strongest links do not.
pub fn heaviest_edges(edges: &[GraphEdge], n: usize) -> Vec<GraphEdge> {
    let mut idx: Vec<usize> = (0..edges.len()).collect();
    idx.sort_by_key(|&i| (std::cmp::Reverse(edges[i].weight), i));
    idx.truncate(n);
    idx.sort_unstable();
    idx.into_iter().map(|i| edges[i]).collect()
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The supports present, in order.
fn supports_of(nodes: &[GraphNode]) -> Vec<Support> {
    Support::ALL
        .into_iter()
        .filter(|s| nodes.iter().any(|n| n.support == *s))
        .collect()
}

/// The graph as an SVG document: one `<line>` per edge (with a `<title>` giving its weight), one
/// `<circle>` per node, a title and a legend of the supports (as `<rect>` swatches).
pub fn graph_svg(
    nodes: &[GraphNode],
    edges: &[GraphEdge],
    title: &str,
    width: u32,
    height: u32,
) -> Result<String, RenderError> {
    let l = layout(nodes, edges, width, height)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    let _ = writeln!(
        s,
        r##"<rect x="0" y="0" width="{width}" height="{height}" fill="#ffffff"/>"##
    );
    let _ = writeln!(
        s,
        r#"<text x="8" y="18" font-family="sans-serif" font-size="14">{}</text>"#,
        xml_escape(title)
    );
    let _ = writeln!(s, r#"<g stroke-linecap="round">"#);
    for i in draw_order(edges) {
        let (e, w) = (&edges[i], l.edge_widths[i]);
        let (p, q) = (l.centres[e.a as usize], l.centres[e.b as usize]);
        let colour = l.edge_colours[i].css();
        let _ = writeln!(
            s,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{colour}" stroke-width="{w:.2}"><title>{} - {}: {} grasps</title></line>"#,
            p[0], p[1], q[0], q[1], e.a, e.b, e.weight
        );
    }
    let _ = writeln!(s, "</g>");
    for (i, (n, c)) in nodes.iter().zip(&l.centres).enumerate() {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="{}" stroke="#222222" stroke-width="0.5"><title>{i}: {}</title></circle>"##,
            c[0],
            c[1],
            l.node_radius,
            support_colour(n.support).css(),
            xml_escape(&n.label)
        );
    }
    for (k, sup) in supports_of(nodes).iter().enumerate() {
        let y = height as f64 - 16.0 - 16.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<rect x="8" y="{:.0}" width="10" height="10" fill="{}"/>"#,
            y - 9.0,
            support_colour(*sup).css()
        );
        let _ = writeln!(
            s,
            r#"<text x="24" y="{y:.0}" font-family="sans-serif" font-size="12">{}</text>"#,
            sup.name()
        );
    }
    s.push_str("</svg>\n");
    Ok(s)
}

/// The same drawing as [`graph_svg`], rasterised: edges as lines, nodes as discs, the title and
/// legend in the bitmap font.
pub fn graph_png(
    nodes: &[GraphNode],
    edges: &[GraphEdge],
    title: &str,
    width: u32,
    height: u32,
) -> Result<Image, RenderError> {
    let l = layout(nodes, edges, width, height)?;
    let (w, h) = (width as f64, height as f64);
    // World x = image x, world y = height - image y; nodes lie nearer the camera than the edges.
    let at = |c: [f64; 2], z: f64| Point3::new(c[0], h - c[1], z);
    let mut scene = Scene::new();
    for i in draw_order(edges) {
        let e = &edges[i];
        let (a, b) = (
            at(l.centres[e.a as usize], 0.0),
            at(l.centres[e.b as usize], 0.0),
        );
        scene.lines.push(Line {
            a,
            b,
            colour: l.edge_colours[i],
            width: l.edge_widths[i],
            hidden_alpha: 0.0,
        });
    }
    for (i, (n, c)) in nodes.iter().zip(&l.centres).enumerate() {
        let mut disc = |r: f64, z: f64, colour: Rgb| {
            scene.meshes.push(SceneMesh {
                name: format!("node{i}"),
                mesh: disc_mesh(r, 20),
                pose: Pose::translation(c[0], h - c[1], z),
                colour,
                shading: Shading::Unlit,
            })
        };
        disc(l.node_radius + 0.6, 1.0, Rgb::hex(0x222222));
        disc(l.node_radius, 2.0, support_colour(n.support));
    }
    let camera = Camera::look_at(
        Point3::new(w / 2.0, h / 2.0, 10.0),
        Point3::new(w / 2.0, h / 2.0, 0.0),
        Vector3::y(),
        Projection::Orthographic {
            half_height: h / 2.0,
        },
        width,
        height,
    )?;
    let mut image = render(&scene, &camera, &RenderOptions::default())?;
    draw_text(&mut image, 8, 6, title, TEXT_COLOUR, 2);
    for (k, sup) in supports_of(nodes).iter().enumerate() {
        let y = height as i64 - 24 - 16 * k as i64;
        let c = support_colour(*sup).to_u8();
        for dy in 0..10 {
            for dx in 0..10 {
                image.set(8 + dx, y + dy, c);
            }
        }
        draw_text(&mut image, 24, y + 1, sup.name(), TEXT_COLOUR, 1);
    }
    Ok(image)
}
