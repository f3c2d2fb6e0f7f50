//! Checks of the generated objects by paths independent of the builders: an edge count for
//! closedness, the divergence theorem for the volume against formulas from the dimensions, the
//! bounding box against the dimensions, per-plane cap areas (overlapping or folded cap triangles
//! would add area), and a brute-force T-junction search.

use super::Shape;
use crate::assets::Manifest;
use crate::mesh::Mesh;
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

fn manifest() -> Manifest {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/objects.toml");
    Manifest::from_file(&path).unwrap()
}

fn shapes() -> Vec<(String, Shape)> {
    manifest().objects().iter().map(|o| (o.name.clone(), o.shape.clone().unwrap())).collect()
}

/// Area of a regular n-gon with vertices on a circle of radius r.
fn ngon(n: u32, r: f64) -> f64 {
    0.5 * n as f64 * r * r * (TAU / n as f64).sin()
}

/// (volume mm³, bbox size mm, per-height horizontal area mm² as (z from the bottom, area)).
fn analytic(shape: &Shape) -> (f64, [f64; 3], Vec<(f64, f64)>) {
    let prism = |a: f64, size: [f64; 3]| (a * size[2], size, vec![(0.0, a), (size[2], a)]);
    match shape {
        Shape::El(s) => {
            let a = s.long_leg * s.width + (s.short_leg - s.width) * s.width;
            prism(a, [s.long_leg, s.short_leg, s.thickness])
        }
        Shape::Tee(s) => {
            let a = s.bar_length * s.bar_width + s.stem_length * s.stem_width;
            prism(a, [s.bar_length, s.stem_length + s.bar_width, s.thickness])
        }
        Shape::Cross(s) => prism(2.0 * s.span * s.width - s.width * s.width, [s.span, s.span, s.thickness]),
        Shape::Star(s) => {
            assert_eq!(s.arms, 3, "the bbox formula below is for three arms");
            let (w, l, n) = (s.arm_width, s.arm_length, 3.0);
            let c = w / 2.0 / (PI / n).tan();
            let mut a = n * w * (l - c / 2.0);
            if let Some(stub) = s.stub {
                a += n * 0.5 * (l - stub - c).powi(2) * (TAU / n).sin();
            }
            let h = w / 2.0;
            prism(a, [l * 3f64.sqrt() + h, 1.5 * l + h * 3f64.sqrt() / 2.0, s.thickness])
        }
        Shape::Lid(s) => {
            let (big, small) = (ngon(s.segments, s.disc_diameter / 2.0), ngon(s.segments, s.knob_diameter / 2.0));
            let top = s.disc_thickness + s.knob_height;
            let v = big * s.disc_thickness + small * s.knob_height;
            let levels = vec![(0.0, big), (s.disc_thickness, big - small), (top, small)];
            (v, [s.disc_diameter, s.disc_diameter, top], levels)
        }
        Shape::Screw(s) => {
            let hex = 2.0 * 3f64.sqrt() * (s.head_across_flats / 2.0).powi(2);
            let shank = ngon(s.segments, s.shank_diameter / 2.0);
            let top = s.shank_length + s.head_height;
            let v = hex * s.head_height + shank * s.shank_length;
            let x = s.head_across_flats / (PI / 6.0).cos();
            let levels = vec![(0.0, shank), (s.shank_length, hex - shank), (top, hex)];
            (v, [x, s.head_across_flats, top], levels)
        }
    }
}

/// Every undirected edge in exactly two triangles, once each way.
fn assert_closed(name: &str, m: &Mesh) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &m.triangles {
        for i in 0..3 {
            *directed.entry((t[i], t[(i + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "{name}: edge {a}->{b} used {n} times");
        assert_eq!(directed.get(&(b, a)), Some(&1), "{name}: edge {a}->{b} has no twin");
    }
}

fn signed_volume(m: &Mesh) -> f64 {
    (0..m.triangles.len())
        .map(|t| {
            let [a, b, c] = m.corners(t);
            a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
        })
        .sum()
}

#[test]
fn every_object_is_closed_outward_and_of_the_analytic_volume() {
    for (name, shape) in shapes() {
        let m = shape.build().unwrap();
        assert_closed(&name, &m);
        let (v, _, _) = analytic(&shape);
        let got = signed_volume(&m) * 1e9;
        assert!(got > 0.0, "{name}: inside out ({got} mm³)");
        assert!((got - v).abs() < 1e-9 * v, "{name}: volume {got} mm³, analytic {v} mm³");
    }
}

#[test]
fn every_bounding_box_matches_the_dimensions_and_is_centred() {
    for (name, shape) in shapes() {
        let (lo, hi) = shape.build().unwrap().aabb();
        let (_, size, _) = analytic(&shape);
        for k in 0..3 {
            let (l, h) = (lo[k] * 1e3, hi[k] * 1e3);
            assert!((h - l - size[k]).abs() < 1e-9, "{name}: axis {k} size {} mm, want {}", h - l, size[k]);
            assert!((h + l).abs() < 1e-9, "{name}: axis {k} not centred ({l}, {h})");
        }
    }
}

#[test]
fn horizontal_faces_tile_the_caps_exactly_once_facing_out() {
    for (name, shape) in shapes() {
        let m = shape.build().unwrap();
        let bottom = m.aabb().0.z;
        // z level (µm) -> (sum of |area|, sum of signed area along z), mm².
        let mut levels: HashMap<i64, (f64, f64)> = HashMap::new();
        for t in 0..m.triangles.len() {
            let [a, b, c] = m.corners(t);
            if (a.z - b.z).abs() < 1e-12 && (a.z - c.z).abs() < 1e-12 {
                let n = m.cross(t) * 0.5e6;
                let e = levels.entry(((a.z - bottom) * 1e6).round() as i64).or_default();
                e.0 += n.z.abs();
                e.1 += n.z;
            } else {
                assert!(m.normal(t).z.abs() < 1e-9, "{name}: triangle {t} neither horizontal nor vertical");
            }
        }
        let (_, size, want) = analytic(&shape);
        assert_eq!(levels.len(), want.len(), "{name}: horizontal levels {levels:?}");
        for (z, area) in want {
            let (abs, signed) = levels[&((z * 1e3).round() as i64)];
            assert!((abs - area).abs() < 1e-9 * area, "{name}: z = {z}: area {abs} mm², want {area}");
            // Faces at the top of the part and on the disc or head shoulders look up or down as a
            // whole: every triangle of the level faces the same way.
            assert!((signed.abs() - abs).abs() < 1e-9 * abs, "{name}: z = {z}: mixed facing");
            let up = z == size[2] || (z > 0.0 && matches!(shape, Shape::Lid(_)));
            assert_eq!(signed > 0.0, up, "{name}: z = {z}: faces the wrong way");
        }
    }
}

#[test]
fn no_vertex_lies_inside_an_edge_or_on_another_vertex() {
    for (name, shape) in shapes() {
        let m = shape.build().unwrap();
        let mut edges: Vec<(u32, u32)> = m
            .triangles
            .iter()
            .flat_map(|t| (0..3).map(move |i| (t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3]))))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        for (i, p) in m.vertices.iter().enumerate() {
            for q in &m.vertices[i + 1..] {
                assert!((p - q).norm() > 1e-7, "{name}: duplicate vertex at {p}");
            }
            for &(a, b) in &edges {
                if a as usize == i || b as usize == i {
                    continue;
                }
                let (pa, pb) = (m.vertices[a as usize], m.vertices[b as usize]);
                let s = (p - pa).dot(&(pb - pa)) / (pb - pa).norm_squared();
                let off = (p - (pa + (pb - pa) * s)).norm();
                assert!(!(s > 0.0 && s < 1.0 && off < 1e-9), "{name}: T-junction: vertex {i} on edge {a}-{b}");
            }
        }
    }
}

#[test]
fn the_webs_of_the_star_series_face_the_tips_from_beyond_the_stroke() {
    // Planes of the mesh as (unit normal, offset); antiparallel pairs within 85 mm are grasp
    // directions. The webs must add volume but no such pair (the manifest's claim).
    let stroke = 85.0;
    let m = manifest();
    for (name, pairs_within, pairs_total, web_gap) in
        [("3t", 4, 4, None), ("3ts", 4, 7, Some(88.49)), ("3t2s", 4, 7, Some(92.99))]
    {
        let mesh = m.get(name).unwrap().shape.as_ref().unwrap().build().unwrap();
        let mut planes: Vec<(nalgebra::Vector3<f64>, f64)> = Vec::new();
        for t in 0..mesh.triangles.len() {
            let n = mesh.normal(t);
            let d = n.dot(&mesh.corners(t)[0].coords) * 1e3;
            if !planes.iter().any(|(pn, pd)| (pn - n).norm() < 1e-9 && (pd - d).abs() < 1e-6) {
                planes.push((n, d));
            }
        }
        let mut gaps = Vec::new();
        for (i, (n1, d1)) in planes.iter().enumerate() {
            for (n2, d2) in &planes[i + 1..] {
                if (n1 + n2).norm() < 1e-9 {
                    gaps.push(d1 + d2);
                }
            }
        }
        assert_eq!(gaps.len(), pairs_total, "{name}: antiparallel pairs {gaps:?}");
        assert_eq!(gaps.iter().filter(|&&g| g <= stroke).count(), pairs_within, "{name}: {gaps:?}");
        assert!(gaps.iter().filter(|&&g| g <= stroke).all(|&g| (g - 30.0).abs() < 1e-6), "{name}: {gaps:?}");
        if let Some(web) = web_gap {
            assert!(gaps.iter().filter(|&&g| g > stroke).all(|&g| (g - web).abs() < 0.01), "{name}: {gaps:?}");
        }
    }
}

#[test]
fn the_series_grows_in_volume() {
    let m = manifest();
    let v: Vec<f64> = ["3t", "3ts", "3t2s"]
        .iter()
        .map(|n| signed_volume(&m.get(n).unwrap().shape.as_ref().unwrap().build().unwrap()))
        .collect();
    assert!(v[0] < v[1] && v[1] < v[2], "{v:?}");
}
