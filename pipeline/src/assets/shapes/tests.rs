//! Checks of the generated objects (the paper's eight and the catalogue's parts) by paths
//! independent of the builders: an edge count for closedness, the divergence theorem for the
//! volume against formulas from the dimensions (exact for the tessellated part, and within the
//! computed tessellation error of the true round part), the bounding box against the dimensions,
//! per-plane cap areas (overlapping or folded cap triangles would add area), a brute-force
//! T-junction search, and the refusal of bad parameters.

use super::{
    BracketShape, HexNutShape, ShaftStep, Shape, SteppedShaftShape, TubeShape, WasherShape,
    WedgeShape,
};
use crate::assets::Manifest;
use crate::mesh::Mesh;
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

fn manifest() -> Manifest {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/objects.toml");
    Manifest::from_file(&path).unwrap()
}

fn catalogue() -> Manifest {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/catalogue.toml");
    Manifest::from_file(&path).unwrap()
}

/// Every generated part of both committed manifests.
fn shapes() -> Vec<(String, Shape)> {
    let (paper, parts) = (manifest(), catalogue());
    paper
        .objects()
        .iter()
        .chain(parts.objects())
        .map(|o| (o.name.clone(), o.shape.clone().unwrap()))
        .collect()
}

/// Area of a regular n-gon with vertices on a circle of radius r.
fn ngon(n: u32, r: f64) -> f64 {
    0.5 * n as f64 * r * r * (TAU / n as f64).sin()
}

/// Area of a regular hexagon `af` across flats.
fn hexagon(af: f64) -> f64 {
    2.0 * 3f64.sqrt() * (af / 2.0).powi(2)
}

/// Horizontal faces at one height: (z from the bottom mm, area mm², facing up).
type Level = (f64, f64, bool);

/// (volume mm³, bbox size mm, the horizontal faces), for the part as tessellated: round surfaces
/// are `segments`-gons with their vertices on the diameter. The bounding boxes of round parts
/// assume `segments` divisible by 4 (a vertex on each of ±x and ±y).
fn analytic(shape: &Shape) -> (f64, [f64; 3], Vec<Level>) {
    let prism =
        |a: f64, size: [f64; 3]| (a * size[2], size, vec![(0.0, a, false), (size[2], a, true)]);
    let round = |segments: u32| {
        assert_eq!(
            segments % 4,
            0,
            "the bounding boxes below need a vertex on each of ±x and ±y"
        );
        segments
    };
    match shape {
        Shape::El(s) => {
            let a = s.long_leg * s.width + (s.short_leg - s.width) * s.width;
            prism(a, [s.long_leg, s.short_leg, s.thickness])
        }
        Shape::Tee(s) => {
            let a = s.bar_length * s.bar_width + s.stem_length * s.stem_width;
            prism(a, [s.bar_length, s.stem_length + s.bar_width, s.thickness])
        }
        Shape::Cross(s) => prism(
            2.0 * s.span * s.width - s.width * s.width,
            [s.span, s.span, s.thickness],
        ),
        Shape::Star(s) => {
            assert_eq!(s.arms, 3, "the bbox formula below is for three arms");
            let (w, l, n) = (s.arm_width, s.arm_length, 3.0);
            let c = w / 2.0 / (PI / n).tan();
            let mut a = n * w * (l - c / 2.0);
            if let Some(stub) = s.stub {
                a += n * 0.5 * (l - stub - c).powi(2) * (TAU / n).sin();
            }
            let h = w / 2.0;
            prism(
                a,
                [
                    l * 3f64.sqrt() + h,
                    1.5 * l + h * 3f64.sqrt() / 2.0,
                    s.thickness,
                ],
            )
        }
        Shape::Lid(s) => {
            let (big, small) = (
                ngon(s.segments, s.disc_diameter / 2.0),
                ngon(s.segments, s.knob_diameter / 2.0),
            );
            let top = s.disc_thickness + s.knob_height;
            let v = big * s.disc_thickness + small * s.knob_height;
            let levels = vec![
                (0.0, big, false),
                (s.disc_thickness, big - small, true),
                (top, small, true),
            ];
            (v, [s.disc_diameter, s.disc_diameter, top], levels)
        }
        Shape::Screw(s) => {
            let hex = 2.0 * 3f64.sqrt() * (s.head_across_flats / 2.0).powi(2);
            let shank = ngon(s.segments, s.shank_diameter / 2.0);
            let top = s.shank_length + s.head_height;
            let v = hex * s.head_height + shank * s.shank_length;
            let x = s.head_across_flats / (PI / 6.0).cos();
            let levels = vec![
                (0.0, shank, false),
                (s.shank_length, hex - shank, false),
                (top, hex, true),
            ];
            (v, [x, s.head_across_flats, top], levels)
        }
        Shape::HexNut(s) => {
            let a = hexagon(s.across_flats) - ngon(round(s.segments), s.bore / 2.0);
            prism(
                a,
                [
                    s.across_flats / (PI / 6.0).cos(),
                    s.across_flats,
                    s.thickness,
                ],
            )
        }
        Shape::Washer(s) => {
            let n = round(s.segments);
            let a = ngon(n, s.outside_diameter / 2.0) - ngon(n, s.inside_diameter / 2.0);
            prism(a, [s.outside_diameter, s.outside_diameter, s.thickness])
        }
        Shape::Tube(s) => {
            let (n, r) = (round(s.segments), s.outside_diameter / 2.0);
            let a = ngon(n, r) - ngon(n, r - s.wall);
            prism(a, [s.outside_diameter, s.outside_diameter, s.length])
        }
        Shape::Bracket(s) => {
            let a = s.leg_x * s.plate + (s.leg_y - s.plate) * s.plate;
            prism(a, [s.leg_x, s.leg_y, s.width])
        }
        Shape::SteppedShaft(s) => {
            let n = round(s.segments);
            let areas: Vec<f64> = s
                .steps
                .iter()
                .map(|st| ngon(n, st.diameter / 2.0))
                .collect();
            let (mut z, mut v, mut levels) = (0.0, 0.0, vec![(0.0, areas[0], false)]);
            for (i, st) in s.steps.iter().enumerate() {
                v += areas[i] * st.length;
                z += st.length;
                match areas.get(i + 1) {
                    // A shoulder: the annulus between the two sections, looking towards the thinner.
                    Some(&next) => levels.push((z, (next - areas[i]).abs(), next < areas[i])),
                    None => levels.push((z, areas[i], true)),
                }
            }
            let d = s.steps.iter().map(|st| st.diameter).fold(0.0, f64::max);
            (v, [d, d, z], levels)
        }
        Shape::Wedge(s) => prism(s.length * s.height / 2.0, [s.length, s.height, s.width]),
    }
}

/// (volume mm³ of the true part, with round surfaces as circles; the tessellation's change of it,
/// mm³). A `segments`-gon inscribed in a circle of radius r misses (π - n/2 sin(2π/n)) r² of its
/// area, so a round wall of height h takes that deficit times h off the part, and a round bore of
/// height h leaves it on.
fn true_volume(shape: &Shape) -> (f64, f64) {
    let circle = |r: f64| PI * r * r;
    let deficit = |n: u32, r: f64| circle(r) - ngon(n, r);
    match shape {
        Shape::Lid(s) => {
            let (rd, rk, n) = (s.disc_diameter / 2.0, s.knob_diameter / 2.0, s.segments);
            let v = circle(rd) * s.disc_thickness + circle(rk) * s.knob_height;
            (
                v,
                -deficit(n, rd) * s.disc_thickness - deficit(n, rk) * s.knob_height,
            )
        }
        Shape::Screw(s) => {
            let r = s.shank_diameter / 2.0;
            let v = hexagon(s.head_across_flats) * s.head_height + circle(r) * s.shank_length;
            (v, -deficit(s.segments, r) * s.shank_length)
        }
        Shape::HexNut(s) => {
            let r = s.bore / 2.0;
            (
                (hexagon(s.across_flats) - circle(r)) * s.thickness,
                deficit(s.segments, r) * s.thickness,
            )
        }
        Shape::Washer(s) => {
            let (ro, ri, n) = (
                s.outside_diameter / 2.0,
                s.inside_diameter / 2.0,
                s.segments,
            );
            (
                (circle(ro) - circle(ri)) * s.thickness,
                (deficit(n, ri) - deficit(n, ro)) * s.thickness,
            )
        }
        Shape::Tube(s) => {
            let (ro, n) = (s.outside_diameter / 2.0, s.segments);
            let ri = ro - s.wall;
            (
                (circle(ro) - circle(ri)) * s.length,
                (deficit(n, ri) - deficit(n, ro)) * s.length,
            )
        }
        Shape::SteppedShaft(s) => s.steps.iter().fold((0.0, 0.0), |(v, e), st| {
            let r = st.diameter / 2.0;
            (
                v + circle(r) * st.length,
                e - deficit(s.segments, r) * st.length,
            )
        }),
        // Flat faces only: the tessellated part is the part.
        other => (analytic(other).0, 0.0),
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
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "{name}: edge {a}->{b} has no twin"
        );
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
        assert!(
            (got - v).abs() < 1e-9 * v,
            "{name}: volume {got} mm³, analytic {v} mm³"
        );
    }
}

#[test]
fn every_bounding_box_matches_the_dimensions_and_is_centred() {
    for (name, shape) in shapes() {
        let (lo, hi) = shape.build().unwrap().aabb();
        let (_, size, _) = analytic(&shape);
        for k in 0..3 {
            let (l, h) = (lo[k] * 1e3, hi[k] * 1e3);
            assert!(
                (h - l - size[k]).abs() < 1e-9,
                "{name}: axis {k} size {} mm, want {}",
                h - l,
                size[k]
            );
            assert!(
                (h + l).abs() < 1e-9,
                "{name}: axis {k} not centred ({l}, {h})"
            );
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
                let e = levels
                    .entry(((a.z - bottom) * 1e6).round() as i64)
                    .or_default();
                e.0 += n.z.abs();
                e.1 += n.z;
            } else {
                assert!(
                    m.normal(t).z.abs() < 1e-9,
                    "{name}: triangle {t} neither horizontal nor vertical"
                );
            }
        }
        let (_, _, want) = analytic(&shape);
        assert_eq!(
            levels.len(),
            want.len(),
            "{name}: horizontal levels {levels:?}"
        );
        for (z, area, up) in want {
            let (abs, signed) = levels[&((z * 1e3).round() as i64)];
            assert!(
                (abs - area).abs() < 1e-9 * area,
                "{name}: z = {z}: area {abs} mm², want {area}"
            );
            // Every level (caps, the disc top, the shoulders, the annuli round a bore) looks up
            // or down as a whole: every triangle of the level faces the same way.
            assert!(
                (signed.abs() - abs).abs() < 1e-9 * abs,
                "{name}: z = {z}: mixed facing"
            );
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
                assert!(
                    !(s > 0.0 && s < 1.0 && off < 1e-9),
                    "{name}: T-junction: vertex {i} on edge {a}-{b}"
                );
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
    for (name, pairs_within, pairs_total, web_gap) in [
        ("3t", 4, 4, None),
        ("3ts", 4, 7, Some(88.49)),
        ("3t2s", 4, 7, Some(92.99)),
    ] {
        let mesh = m
            .get(name)
            .unwrap()
            .shape
            .as_ref()
            .unwrap()
            .build()
            .unwrap();
        let mut planes: Vec<(nalgebra::Vector3<f64>, f64)> = Vec::new();
        for t in 0..mesh.triangles.len() {
            let n = mesh.normal(t);
            let d = n.dot(&mesh.corners(t)[0].coords) * 1e3;
            if !planes
                .iter()
                .any(|(pn, pd)| (pn - n).norm() < 1e-9 && (pd - d).abs() < 1e-6)
            {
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
        assert_eq!(
            gaps.len(),
            pairs_total,
            "{name}: antiparallel pairs {gaps:?}"
        );
        assert_eq!(
            gaps.iter().filter(|&&g| g <= stroke).count(),
            pairs_within,
            "{name}: {gaps:?}"
        );
        assert!(
            gaps.iter()
                .filter(|&&g| g <= stroke)
                .all(|&g| (g - 30.0).abs() < 1e-6),
            "{name}: {gaps:?}"
        );
        if let Some(web) = web_gap {
            assert!(
                gaps.iter()
                    .filter(|&&g| g > stroke)
                    .all(|&g| (g - web).abs() < 0.01),
                "{name}: {gaps:?}"
            );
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

#[test]
fn every_part_is_within_its_tessellation_error_of_the_true_part() {
    for (name, shape) in shapes() {
        let got = signed_volume(&shape.build().unwrap()) * 1e9;
        let (v, shift) = true_volume(&shape);
        assert!(
            (got - v - shift).abs() < 1e-9 * v,
            "{name}: {got} mm³, true {v} shifted by {shift}"
        );
        // 64-gons are fine enough: the mesh is within 0.5 % of the true part.
        assert!(
            shift.abs() < 5e-3 * v,
            "{name}: the tessellation moves {v} mm³ by {shift}"
        );
        let round = !matches!(
            shape,
            Shape::El(_) | Shape::Tee(_) | Shape::Cross(_) | Shape::Star(_)
        );
        let flat = matches!(shape, Shape::Bracket(_) | Shape::Wedge(_));
        assert_eq!(shift != 0.0, round && !flat, "{name}: shift {shift}");
    }
    // The signs: a bore polygon inside its circle leaves material (the nut's mesh is heavier than
    // the nut), a wall polygon takes it away (the shaft's is lighter), and a tube's two walls
    // almost cancel (the outer, larger deficit wins).
    let parts = catalogue();
    let shift = |name: &str| true_volume(parts.get(name).unwrap().shape.as_ref().unwrap()).1;
    assert!(shift("nut_m16") > 0.0 && shift("stepped_shaft") < 0.0 && shift("tube_40x2") < 0.0);
}

#[test]
fn the_catalogue_parts_have_their_nominal_sizes_and_topology() {
    // name, bounding box mm, triangles, vertices, through-holes. Written out from the manifest's
    // dimensions, not computed: the nut is 24 / cos 30° = 16 √3 mm across corners.
    let want: [(&str, [f64; 3], usize, usize, i64); 6] = [
        ("nut_m16", [16.0 * 3f64.sqrt(), 24.0, 13.0], 280, 140, 1),
        ("washer_m16", [30.0, 30.0, 3.0], 512, 256, 1),
        ("tube_40x2", [40.0, 40.0, 60.0], 512, 256, 1),
        ("angle_bracket", [60.0, 40.0, 30.0], 20, 12, 0),
        ("stepped_shaft", [30.0, 30.0, 90.0], 768, 386, 0),
        ("door_wedge", [80.0, 30.0, 40.0], 8, 6, 0),
    ];
    let parts = catalogue();
    let names: Vec<&str> = parts.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, want.map(|w| w.0));
    for (name, size, triangles, vertices, holes) in want {
        let m = parts
            .get(name)
            .unwrap()
            .shape
            .as_ref()
            .unwrap()
            .build()
            .unwrap();
        let (lo, hi) = m.aabb();
        for k in 0..3 {
            assert!(
                ((hi[k] - lo[k]) * 1e3 - size[k]).abs() < 1e-9,
                "{name}: axis {k}: {lo} {hi}"
            );
        }
        assert_eq!(
            (m.triangles.len(), m.vertices.len()),
            (triangles, vertices),
            "{name}"
        );
        // Euler: V - E + F = 2 - 2 g for a closed surface of genus g (g through-holes).
        let edges = 3 * m.triangles.len() / 2;
        let chi = vertices as i64 - edges as i64 + triangles as i64;
        assert_eq!(chi, 2 - 2 * holes, "{name}: Euler characteristic");
    }
    // The walls lie on their diameters: every vertex of the tube, washer and nut bore sits on one
    // of the part's radii (the nut's hexagon corners on 8 √3 mm), measured from the centred axis.
    for (name, radii) in [
        ("tube_40x2", vec![18.0, 20.0]),
        ("washer_m16", vec![8.5, 15.0]),
        ("nut_m16", vec![8.0, 8.0 * 3f64.sqrt()]),
    ] {
        let m = parts
            .get(name)
            .unwrap()
            .shape
            .as_ref()
            .unwrap()
            .build()
            .unwrap();
        let mut count = vec![0; radii.len()];
        for v in &m.vertices {
            let r = v.x.hypot(v.y) * 1e3;
            let k = radii.iter().position(|&w| (r - w).abs() < 1e-9);
            count[k.unwrap_or_else(|| panic!("{name}: vertex at radius {r} mm"))] += 1;
        }
        assert!(count.iter().all(|&c| c > 0), "{name}: {count:?}");
    }
}

/// The message of a refused shape; `build` refuses it the same way.
fn refused(shape: Shape) -> String {
    let err = shape.check().unwrap_err();
    assert_eq!(shape.build().unwrap_err(), err);
    err.to_string()
}

#[test]
fn bad_catalogue_parameters_are_refused_naming_the_field_and_the_value() {
    let nut = HexNutShape {
        across_flats: 24.0,
        thickness: 13.0,
        bore: 16.0,
        segments: 64,
    };
    let washer = WasherShape {
        outside_diameter: 30.0,
        inside_diameter: 17.0,
        thickness: 3.0,
        segments: 64,
    };
    let tube = TubeShape {
        outside_diameter: 40.0,
        wall: 2.0,
        length: 60.0,
        segments: 64,
    };
    let bracket = BracketShape {
        leg_x: 60.0,
        leg_y: 40.0,
        plate: 3.0,
        width: 30.0,
    };
    let step = |diameter: f64, length: f64| ShaftStep { diameter, length };
    let shaft = SteppedShaftShape {
        steps: vec![step(20.0, 40.0), step(30.0, 20.0), step(14.0, 30.0)],
        segments: 64,
    };
    let wedge = WedgeShape {
        length: 80.0,
        height: 30.0,
        width: 40.0,
    };
    for good in [
        Shape::HexNut(nut.clone()),
        Shape::Washer(washer.clone()),
        Shape::Tube(tube.clone()),
        Shape::Bracket(bracket.clone()),
        Shape::SteppedShaft(shaft.clone()),
        Shape::Wedge(wedge.clone()),
    ] {
        good.check().unwrap();
    }
    let cases: Vec<(Shape, &str)> = vec![
        (
            Shape::HexNut(HexNutShape {
                bore: 24.0,
                ..nut.clone()
            }),
            "field `bore` = 24: must be below across_flats",
        ),
        (
            Shape::HexNut(HexNutShape {
                bore: 30.0,
                ..nut.clone()
            }),
            "field `bore` = 30: must be below across_flats",
        ),
        (
            Shape::HexNut(HexNutShape {
                bore: 0.0,
                ..nut.clone()
            }),
            "field `bore` = 0: must be a positive",
        ),
        (
            Shape::HexNut(HexNutShape {
                across_flats: -24.0,
                ..nut.clone()
            }),
            "field `across_flats` = -24: must be",
        ),
        (
            Shape::HexNut(HexNutShape {
                thickness: f64::NAN,
                ..nut.clone()
            }),
            "field `thickness` = NaN: must be",
        ),
        (
            Shape::HexNut(HexNutShape { segments: 6, ..nut }),
            "field `segments` = 6: must be 8 to 1024",
        ),
        (
            Shape::Washer(WasherShape {
                inside_diameter: 30.0,
                ..washer.clone()
            }),
            "field `inside_diameter` = 30: must be below outside_diameter",
        ),
        (
            Shape::Washer(WasherShape {
                inside_diameter: 31.5,
                ..washer.clone()
            }),
            "field `inside_diameter` = 31.5: must be below outside_diameter",
        ),
        (
            Shape::Washer(WasherShape {
                thickness: 0.0,
                ..washer.clone()
            }),
            "field `thickness` = 0: must be",
        ),
        (
            Shape::Washer(WasherShape {
                outside_diameter: f64::INFINITY,
                ..washer
            }),
            "field `outside_diameter` = inf",
        ),
        (
            Shape::Tube(TubeShape {
                wall: 20.0,
                ..tube.clone()
            }),
            "field `wall` = 20: must be below the outside radius 20 mm",
        ),
        (
            Shape::Tube(TubeShape {
                wall: 25.0,
                ..tube.clone()
            }),
            "field `wall` = 25: must be below the outside radius",
        ),
        (
            Shape::Tube(TubeShape {
                wall: -2.0,
                ..tube.clone()
            }),
            "field `wall` = -2: must be a positive",
        ),
        (
            Shape::Tube(TubeShape {
                length: 0.0,
                ..tube.clone()
            }),
            "field `length` = 0: must be a positive",
        ),
        (
            Shape::Tube(TubeShape {
                segments: 2000,
                ..tube
            }),
            "field `segments` = 2000",
        ),
        (
            Shape::Bracket(BracketShape {
                plate: 40.0,
                ..bracket.clone()
            }),
            "field `plate` = 40: must be below both leg",
        ),
        (
            Shape::Bracket(BracketShape {
                leg_x: 0.0,
                ..bracket.clone()
            }),
            "field `leg_x` = 0: must be a positive",
        ),
        (
            Shape::Bracket(BracketShape {
                width: -30.0,
                ..bracket
            }),
            "field `width` = -30: must be a positive",
        ),
        (
            Shape::SteppedShaft(SteppedShaftShape {
                steps: vec![step(20.0, 40.0)],
                ..shaft.clone()
            }),
            "field `steps` = a list of 1: must list 2 to 8 sections",
        ),
        (
            Shape::SteppedShaft(SteppedShaftShape {
                steps: (0..9).map(|i| step(20.0 + i as f64, 10.0)).collect(),
                ..shaft.clone()
            }),
            "field `steps` = a list of 9: must list 2 to 8",
        ),
        (
            Shape::SteppedShaft(SteppedShaftShape {
                steps: vec![step(20.0, 40.0), step(-30.0, 20.0)],
                ..shaft.clone()
            }),
            "field `steps[1].diameter` = -30: must be a positive",
        ),
        (
            Shape::SteppedShaft(SteppedShaftShape {
                steps: vec![step(20.0, 40.0), step(30.0, 20.0), step(14.0, 0.0)],
                ..shaft.clone()
            }),
            "field `steps[2].length` = 0: must be a positive",
        ),
        (
            Shape::SteppedShaft(SteppedShaftShape {
                steps: vec![step(20.0, 40.0), step(20.0, 20.0)],
                ..shaft.clone()
            }),
            "field `steps[1].diameter` = 20: must differ from steps[0].diameter",
        ),
        (
            Shape::SteppedShaft(SteppedShaftShape {
                segments: 0,
                ..shaft
            }),
            "field `segments` = 0",
        ),
        (
            Shape::Wedge(WedgeShape {
                height: 0.0,
                ..wedge.clone()
            }),
            "field `height` = 0: must be a positive",
        ),
        (
            Shape::Wedge(WedgeShape {
                length: f64::NAN,
                ..wedge.clone()
            }),
            "field `length` = NaN",
        ),
        (
            Shape::Wedge(WedgeShape {
                width: -40.0,
                ..wedge
            }),
            "field `width` = -40",
        ),
    ];
    for (shape, want) in cases {
        let kind = shape.kind();
        let msg = refused(shape);
        assert!(msg.starts_with(want), "{kind}: {msg:?}, want {want:?}");
    }
}

#[test]
fn a_bored_loop_is_closed_and_outward_whatever_the_segment_count() {
    // Odd and small counts too: the zipper joins a hexagon to any polygon inside it, and the
    // volume is exact for the tessellated part.
    for segments in [8, 9, 31, 64, 127] {
        let nut = Shape::HexNut(HexNutShape {
            across_flats: 24.0,
            thickness: 13.0,
            bore: 23.0,
            segments,
        });
        let washer = Shape::Washer(WasherShape {
            outside_diameter: 30.0,
            inside_diameter: 29.0,
            thickness: 1.0,
            segments,
        });
        for shape in [nut, washer] {
            let m = shape.build().unwrap();
            let name = format!("{} / {segments}", shape.kind());
            assert_closed(&name, &m);
            let checked = crate::mesh::validate(m.clone()).unwrap();
            assert!(!checked.flipped, "{name}");
            let v = signed_volume(&m) * 1e9;
            let want = match &shape {
                Shape::HexNut(s) => {
                    (hexagon(s.across_flats) - ngon(segments, s.bore / 2.0)) * s.thickness
                }
                Shape::Washer(s) => (ngon(segments, 15.0) - ngon(segments, 14.5)) * s.thickness,
                _ => unreachable!(),
            };
            assert!(
                (v - want).abs() < 1e-9 * want,
                "{name}: {v} mm³, want {want}"
            );
            // A folded annulus would keep the volume; it shows as more unsigned than signed area.
            let (mut abs, mut signed) = (0.0, 0.0);
            for t in 0..m.triangles.len() {
                let n = m.cross(t);
                if m.normal(t).z.abs() > 0.5 {
                    (abs, signed) = (abs + n.z.abs(), signed + n.z);
                }
            }
            assert!(
                signed.abs() < 1e-12 && abs > 0.0,
                "{name}: top and bottom do not cancel"
            );
            let area =
                want / (if matches!(shape, Shape::HexNut(_)) {
                    13.0
                } else {
                    1.0
                }) * 1e-6;
            assert!(
                (abs / 2.0 / 2.0 - area).abs() < 1e-9 * area,
                "{name}: annuli {} m², want {area}",
                abs / 4.0
            );
        }
    }
}

#[test]
fn a_stepped_shaft_in_the_manifest_names_the_bad_section() {
    let text = "[[object]]\nname = \"shaft\"\nmesh = \"shaft.stl\"\nunit = \"mm\"\n[object.shape]\n\
                kind = \"stepped_shaft\"\nsegments = 64\n\
                steps = [{ diameter = 20.0, length = 40.0 }, { diameter = 30.0, length = -20.0 }]\n";
    let err = Manifest::parse(Path::new("cat.toml"), text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("object[0] `shaft`: field `shape.steps[1].length` = -20: must be a positive"),
        "{err}"
    );
    let text = text.replace("length = -20.0", "length = 20.0, colour = 3");
    let err = Manifest::parse(Path::new("cat.toml"), &text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("object[0] `shaft`: [object.shape]") && err.contains("colour"),
        "{err}"
    );
}
