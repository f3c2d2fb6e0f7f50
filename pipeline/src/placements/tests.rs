//! Tests of the plane placements against independent paths: half-plane stability, the exit face
//! of the gravity ray, and a quasi-static descent of the centre of mass from random orientations.

use super::tests_support::{
    box_solid, el_outline, solid, star_prism, stepped_cylinder, tee_outline, Rng,
};
use super::*;
use crate::mesh::{Mesh, Validated};
use regrasp_query::math::{Point3, Real, Vector3};
use std::collections::BTreeSet;

pub(super) fn part_of(v: &Validated) -> Part {
    Part::new(&v.mesh, &v.mass, &PlacementParams::default()).unwrap()
}

/// A random convex polytope: the hull of random points, as a closed mesh.
fn random_polytope(rng: &mut Rng, n: usize) -> Validated {
    let pts: Vec<Point3> = (0..n)
        .map(|_| {
            Point3::new(
                rng.uniform(-0.03, 0.03),
                rng.uniform(-0.02, 0.02),
                rng.uniform(-0.01, 0.015),
            )
        })
        .collect();
    let hull = hull::convex_hull(&pts).unwrap();
    solid(Mesh {
        vertices: hull.points,
        triangles: hull.triangles,
    })
}

/// The test solids: box, L and T prisms, a stepped cylinder (a screw-like part), random polytopes.
fn solids() -> Vec<(&'static str, Validated)> {
    let mut rng = Rng::new(42);
    vec![
        (
            "box",
            box_solid(0.04, 0.05, 0.06, Vector3::new(0.01, -0.02, 0.03)),
        ),
        ("el", star_prism(&el_outline(0.01), [0.005, 0.005], 0.01)),
        ("tee", star_prism(&tee_outline(0.01), [0.015, 0.025], 0.01)),
        (
            "screw",
            stepped_cylinder(&[(0.004, 0.0, 0.06), (0.008, 0.06, 0.066)], 24),
        ),
        ("poly1", random_polytope(&mut rng, 30)),
        ("poly2", random_polytope(&mut rng, 60)),
    ]
}

/// Stability by half-planes: the projected centre of mass is inside every edge's half-plane,
/// the margin is the smallest edge-line distance over the height.
fn half_plane_margin(part: &Part, f: &Facet) -> Real {
    let c = part.centre_of_mass;
    let corners = f.corners(&part.hull);
    let height = f.offset - f.normal.dot(&c.coords);
    let p = c + f.normal * height;
    let m = corners.len();
    (0..m)
        .map(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % m]);
            // Inward direction in the facet plane: normal × edge for a counter-clockwise polygon.
            let inward = f.normal.cross(&(b - a)).normalize();
            inward.dot(&(p - a))
        })
        .fold(Real::INFINITY, Real::min)
        / height
}

/// The facet through which the ray from the centre of mass along `dir` leaves the hull: the
/// hull plane with the smallest positive hit distance.
fn exit_facet(part: &Part, dir: &Vector3) -> usize {
    let c = part.centre_of_mass.coords;
    let mut best = (usize::MAX, Real::INFINITY);
    for (i, f) in part.facets.iter().enumerate() {
        let along = f.normal.dot(dir);
        if along > 1e-12 {
            let t = (f.offset - f.normal.dot(&c)) / along;
            if t < best.1 {
                best = (i, t);
            }
        }
    }
    best.0
}

#[test]
fn plane_placements_match_half_planes_and_gravity_ray_exit() {
    // Every facet judged flat (the screw-like part's shank is a ring, judged on its smooth side:
    // `smooth::tests`).
    let params = PlacementParams {
        plane_curved_angle: 0.0,
        ..Default::default()
    };
    for (name, v) in solids() {
        let part = part_of(&v);
        let (placed, stats) = plane_placements(&part, &params);
        let found: BTreeSet<u32> = placed
            .iter()
            .map(|p| match p.origin {
                Origin::Facet { facet } => facet,
                _ => panic!("plane placement from a facet"),
            })
            .collect();
        let mut expect = BTreeSet::new();
        for (i, f) in part.facets.iter().enumerate() {
            let m = half_plane_margin(&part, f);
            // The gravity ray through a facet whose projection is strictly inside leaves by it.
            if m > 1e-9 {
                assert_eq!(exit_facet(&part, &f.normal), i, "{name}: facet {i}");
            }
            if m >= params.plane_min_margin {
                expect.insert(i as u32);
            }
            assert!(
                (m - plane::facet_margin(&part, f)).abs() < 1e-9 || m < 0.0,
                "{name}: facet {i} margins differ"
            );
        }
        assert_eq!(found, expect, "{name}");
        assert_eq!(stats.kept as usize, found.len());
        assert!(!found.is_empty(), "{name} has a stable facet");
    }
}

#[test]
fn box_gets_six_el_five_and_tee_six_plane_placements() {
    let params = PlacementParams::default();
    let counts: Vec<(&str, usize)> = solids()
        .into_iter()
        .take(3)
        .map(|(n, v)| (n, plane_placements(&part_of(&v), &params).0.len()))
        .collect();
    // L: both caps, the two long sides and the diagonal of the hull; the short ends tip over.
    // T: both caps, the stem's foot, the bar's top and the two slanted hull sides.
    assert_eq!(counts, vec![("box", 6), ("el", 5), ("tee", 6)]);
}

#[test]
fn plane_poses_put_the_facet_on_the_table_under_the_centre_of_mass() {
    for (name, v) in solids() {
        let part = part_of(&v);
        for p in plane_placements(&part, &PlacementParams::default()).0 {
            let Origin::Facet { facet } = p.origin else {
                unreachable!()
            };
            let f = &part.facets[facet as usize];
            let t = &p.station_t_object;
            let low = v
                .mesh
                .vertices
                .iter()
                .map(|q| (t * q).z)
                .fold(Real::INFINITY, Real::min);
            assert!(low.abs() < 1e-12, "{name}: lowest point at {low}");
            for c in f.corners(&part.hull) {
                assert!((t * c).z.abs() < 1e-12);
            }
            let com = t * part.centre_of_mass;
            assert!(com.x.abs() < 1e-12 && com.y.abs() < 1e-12 && com.z > 0.0);
            assert!((t.rotation * f.normal + Vector3::z()).norm() < 1e-12);
            assert!(p.stability.unwrap() >= 0.05);
        }
    }
}

/// Quasi-static descent: from a random orientation (gravity direction `g` in the object frame),
/// the part turns so that its centre of mass goes down: steepest descent, with backtracking, of
/// the centre of mass height h(g) = max over hull vertices of g · (v - com) on the sphere. The
/// steepest direction is minus the shortest vector in the hull of the tangential parts of the
/// nearly lowest vertices' offsets (found by NNLS); it vanishes exactly where the projected
/// centre of mass is inside the hull of the lowest vertices. Uses only the hull vertices.
fn settle(part: &Part, mut g: Vector3) -> Vector3 {
    let c = part.centre_of_mass.coords;
    let r: Vec<Vector3> = part.hull.points.iter().map(|p| p.coords - c).collect();
    let reach = r.iter().map(|v| v.norm()).fold(0.0, Real::max);
    let h = |g: &Vector3| {
        r.iter()
            .map(|v| g.dot(v))
            .fold(Real::NEG_INFINITY, Real::max)
    };
    let mut step = 0.05;
    for _ in 0..20_000 {
        let top = h(&g);
        let active: Vec<Vector3> = r
            .iter()
            .filter(|v| g.dot(v) >= top - 2.0 * step * reach - 1e-12)
            .map(|v| v - g * g.dot(v))
            .collect();
        let k = active.len();
        let w = 1e3 * reach;
        let a =
            nalgebra::DMatrix::from_fn(4, k, |row, col| if row < 3 { active[col][row] } else { w });
        let b = nalgebra::DVector::from_column_slice(&[0.0, 0.0, 0.0, w]);
        let lambda = nnls::nnls(&a, &b).x;
        let d: Vector3 = (0..k).map(|i| active[i] * lambda[i]).sum::<Vector3>() / lambda.sum();
        if d.norm() < 1e-9 * reach {
            if step < 1e-9 {
                break;
            }
            // Stationary for this active set: shrink it to see whether a descent remains.
            step *= 0.5;
            continue;
        }
        let next = (g - d.normalize() * step).normalize();
        if h(&next) < top - 1e-15 {
            g = next;
            step = (step * 1.5).min(0.1);
        } else if step < 1e-9 {
            break;
        } else {
            step *= 0.5;
        }
    }
    g
}

/// The facet whose normal is nearest `g`, checking that `g` has settled on one.
fn settled_facet(part: &Part, g: &Vector3, name: &str) -> usize {
    let (i, f) = part
        .facets
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.normal.dot(g).total_cmp(&b.1.normal.dot(g)))
        .unwrap();
    assert!(
        f.normal.dot(g) > (0.01f64).to_radians().cos(),
        "{name}: descent ended {} deg off facet {i}",
        f.normal.dot(g).clamp(-1.0, 1.0).acos().to_degrees()
    );
    i
}

#[test]
fn random_drops_settle_only_on_stable_facets_and_stable_facets_hold() {
    let params = PlacementParams::default();
    let mut rng = Rng::new(9);
    for (name, v) in solids() {
        let part = part_of(&v);
        let placed: BTreeSet<u32> = plane_placements(&part, &params)
            .0
            .iter()
            .map(|p| {
                if let Origin::Facet { facet } = p.origin {
                    facet
                } else {
                    unreachable!()
                }
            })
            .collect();
        let mut reached = BTreeSet::new();
        for _ in 0..400 {
            let i = settled_facet(&part, &settle(&part, rng.unit_vector()), name);
            assert!(
                half_plane_margin(&part, &part.facets[i]) > 0.0,
                "{name}: settled on unstable facet {i}"
            );
            reached.insert(i as u32);
        }
        assert!(reached.iter().any(|i| placed.contains(i)), "{name}");
        // Tipped by less than atan(margin) from a kept facet, the part falls back onto it; an
        // unstable facet with the part on it rolls away.
        let tip = (0.8 * params.plane_min_margin).atan();
        for (i, f) in part.facets.iter().enumerate() {
            for _ in 0..3 {
                let side = rng.unit_vector().cross(&f.normal).normalize();
                let start = (f.normal * tip.cos() + side * tip.sin()).normalize();
                let end = settled_facet(&part, &settle(&part, start), name);
                if placed.contains(&(i as u32)) {
                    assert_eq!(
                        end, i,
                        "{name}: tipped off stable facet {i}, settled on {end}"
                    );
                }
            }
            if half_plane_margin(&part, f) < -1e-6 {
                assert_ne!(
                    settled_facet(&part, &settle(&part, f.normal), name),
                    i,
                    "{name}: unstable facet {i} held"
                );
            }
        }
    }
}

#[test]
fn mass_properties_of_another_mesh_are_refused() {
    let b = box_solid(0.04, 0.05, 0.06, Vector3::zeros());
    let mut mass = b.mass;
    mass.centre_of_mass = Point3::new(0.5, 0.0, 0.0);
    assert!(matches!(
        Part::new(&b.mesh, &mass, &PlacementParams::default()),
        Err(PlacementError::BadMass { .. })
    ));
}
