//! Tests of the pin placements: every kept placement re-checked by independent paths (contacts
//! re-derived from the posed mesh, the wrench balance and the friction cones recomputed, point
//! sampling of every triangle against the pin and the table), the stability figure re-solved,
//! and the output independent of the thread count.

use super::pin::equilibrium::{equilibrium_forces, Contact};
use super::tests::part_of;
use super::tests_support::{box_solid, default_cell, el_outline, star_prism, stepped_cylinder};
use super::*;
use crate::mesh::Validated;
use regrasp_query::cell::Station;
use regrasp_query::math::{Point3, Real, Vector3};

fn lean_solids() -> Vec<(&'static str, Validated)> {
    vec![
        (
            "box",
            box_solid(0.03, 0.04, 0.05, Vector3::new(0.0, 0.01, 0.0)),
        ),
        ("plate", box_solid(0.06, 0.04, 0.006, Vector3::zeros())),
        ("el", star_prism(&el_outline(0.012), [0.006, 0.006], 0.012)),
        (
            "screw",
            stepped_cylinder(&[(0.004, 0.0, 0.06), (0.008, 0.06, 0.066)], 24),
        ),
    ]
}

/// Samples of a triangle: a barycentric grid with `n` steps per edge.
fn triangle_samples(t: &[Point3; 3], n: usize) -> Vec<Point3> {
    let mut out = Vec::new();
    for i in 0..=n {
        for j in 0..=(n - i) {
            let (u, v) = (i as Real / n as Real, j as Real / n as Real);
            out.push(Point3::from(
                t[0].coords * (1.0 - u - v) + t[1].coords * u + t[2].coords * v,
            ));
        }
    }
    out
}

fn recheck(
    name: &str,
    v: &Validated,
    part: &Part,
    station: &Station,
    params: &PlacementParams,
    p: &Placement,
) {
    let Origin::Lean(lean) = &p.origin else {
        panic!("{name}: a pin placement leans")
    };
    let (r, h) = (station.pin.radius, station.pin.height);
    let pose = &p.station_t_object;
    let com = pose * part.centre_of_mass;
    assert!(
        com.y.abs() < 1e-9 && com.x > 0.0,
        "{name}: canonical yaw puts the centre of mass on +x"
    );
    // Table contacts: re-derived from the posed mesh.
    let posed: Vec<Point3> = v.mesh.vertices.iter().map(|q| pose * q).collect();
    let on_table: Vec<&Point3> = posed.iter().filter(|q| q.z <= 1e-6).collect();
    assert!(on_table.len() >= 2, "{name}: stands on an edge");
    // The chord of two posed table vertices whose middle is `c`, if any.
    let chord = |c: &Point3| {
        on_table.iter().find_map(|q| {
            on_table
                .iter()
                .find(|s| {
                    (s.coords - q.coords).norm() > 1e-9
                        && (Point3::from((q.coords + s.coords) / 2.0) - c).norm() < 1e-9
                })
                .map(|s| *s - *q)
        })
    };
    if lean.curved_stand {
        // On a curved rim: one contact, the middle of two posed vertices on the table.
        assert_eq!(lean.table_contacts.len(), 1, "{name}: a point stand");
        assert!(
            chord(&lean.table_contacts[0]).is_some(),
            "{name}: the rim stand is the middle of a chord"
        );
    } else {
        for c in &lean.table_contacts {
            assert!(
                on_table.iter().any(|q| (*q - c).norm() < 1e-9),
                "{name}: table contact is a posed vertex"
            );
        }
    }
    // It leans on the pin: the centre of mass beyond the standing edge (line through the first
    // and last table contacts) or point by pin_min_lean of its height.
    let (t0, t1) = (
        lean.table_contacts[0],
        lean.table_contacts[lean.table_contacts.len() - 1],
    );
    let beyond = if lean.curved_stand {
        (com - t0).xy().norm()
    } else {
        let e = (t1 - t0).xy().normalize();
        let r = (com - t0).xy();
        (r.x * e.y - r.y * e.x).abs()
    };
    assert!(
        params.pin_strict < 0.5 || beyond >= params.pin_min_lean * com.z - 1e-12,
        "{name}: leans {} of its height",
        beyond / com.z
    );
    // The tipping block, by a small finite rotation about the standing edge (through the first
    // and last table contacts) in the sense that lowers the centre of mass: some pin contact
    // moves into the pin, at the recorded cosine with its push.
    if !lean.curved_stand {
        let (a0, a1) = (
            lean.table_contacts[0],
            lean.table_contacts[lean.table_contacts.len() - 1],
        );
        let axis = nalgebra::Unit::new_normalize(a1 - a0);
        let turn = |delta: Real, q: &Point3| {
            a0 + nalgebra::UnitQuaternion::from_axis_angle(&axis, delta) * (q - a0)
        };
        let delta = if turn(1e-6, &com).z < com.z {
            1e-6
        } else {
            -1e-6
        };
        let best = lean
            .pin_contacts
            .iter()
            .map(|c| {
                let d = turn(delta, c) - c;
                let n = Vector3::new(c.x, c.y, 0.0).normalize();
                -d.dot(&n) / d.norm()
            })
            .fold(-1.0, Real::max);
        assert!(
            (best - lean.tip_block).abs() < 1e-4
                && (params.pin_strict < 0.5 || best >= params.pin_min_tip_block),
            "{name}: tipping block {best} recomputed, {} recorded",
            lean.tip_block
        );
    }
    // The table edge's direction, for the pyramids (the stage aligns one generator with it).
    let (first, last) = (
        lean.table_contacts[0],
        lean.table_contacts[lean.table_contacts.len() - 1],
    );
    let along = if lean.curved_stand {
        let d = chord(&first).expect("the rim stand is the middle of a chord");
        Vector3::new(d.x, d.y, 0.0).normalize()
    } else {
        Vector3::new(last.x - first.x, last.y - first.y, 0.0).normalize()
    };
    let mut contacts: Vec<Contact> = lean
        .table_contacts
        .iter()
        .map(|&q| Contact {
            point: q,
            normal: Vector3::z(),
            tangent: along,
            friction: station.table_friction,
        })
        .collect();
    for c in &lean.pin_contacts {
        let d = c.x.hypot(c.y);
        assert!(
            (d - r).abs() < 1e-7,
            "{name}: pin contact at {d} m from the axis"
        );
        assert!(
            c.z >= -1e-9 && c.z <= h - params.pin_top_margin,
            "{name}: pin contact at z = {}",
            c.z
        );
        let normal = Vector3::new(c.x / d, c.y / d, 0.0);
        contacts.push(Contact {
            point: *c,
            normal,
            tangent: Vector3::z(),
            friction: station.pin.friction,
        });
    }
    // Forces: balance unit gravity at the centre of mass, each in its reduced friction cone.
    assert_eq!(lean.forces.len(), contacts.len());
    let mut f = Vector3::new(0.0, 0.0, -1.0);
    let mut t = Vector3::zeros();
    for (c, force) in contacts.iter().zip(&lean.forces) {
        f += force;
        t += (c.point - com).cross(force);
        let normal = force.dot(&c.normal);
        let tangential = (force - c.normal * normal).norm();
        assert!(normal >= -1e-12, "{name}: pulling contact");
        assert!(
            tangential <= c.friction / params.pin_safety_factor * normal + 1e-12,
            "{name}: force outside its cone"
        );
    }
    assert!(
        f.norm() < 1e-9 && t.norm() < 1e-9,
        "{name}: unbalanced by {} N, {} N m",
        f.norm(),
        t.norm()
    );
    assert!(
        lean.forces[lean.table_contacts.len()..]
            .iter()
            .any(|x| x.norm() > 1e-6),
        "{name}: the pin carries load"
    );
    // No penetration: every sample of every triangle above the table and outside the pin.
    for tri in &v.mesh.triangles {
        let corners = tri.map(|i| posed[i as usize]);
        for q in triangle_samples(&corners, 12) {
            assert!(q.z >= -1e-9, "{name}: below the table");
            if q.z <= h {
                assert!(
                    q.x.hypot(q.y) >= r - 1e-9,
                    "{name}: inside the pin at {q:?}"
                );
            }
        }
    }
    // The stability figure (bisected to 1 % of its range): equilibrium a little below it, none
    // a little beyond it. At the figure itself equilibrium is borderline by construction.
    let k = p.stability.unwrap();
    let step = 0.01 * (MAX_FRICTION_DIVISOR - params.pin_safety_factor);
    assert!(k >= params.pin_safety_factor);
    let below = (k - 0.2 * step).max(1.0);
    assert!(
        equilibrium_forces(&contacts, &com, part.size, 8, below).is_some(),
        "{name}: infeasible below its figure {k}"
    );
    if k < MAX_FRICTION_DIVISOR {
        let beyond = k + 2.0 * step;
        assert!(
            equilibrium_forces(&contacts, &com, part.size, 8, beyond).is_none(),
            "{name}: feasible beyond {k}"
        );
    }
}

#[test]
fn every_pin_placement_holds_under_independent_rechecks() {
    let cell = default_cell();
    let params = PlacementParams::default();
    for (name, v) in lean_solids() {
        let part = part_of(&v);
        let (placed, stats) = pin_placements(&part, &cell.station, &params);
        assert_eq!(stats.kept as usize, placed.len());
        assert_eq!(
            stats.penetrating, 0,
            "{name}: the first contact never penetrates"
        );
        if name != "screw" {
            assert!(!placed.is_empty(), "{name} can lean on the pin: {stats:?}");
        }
        for p in &placed {
            recheck(name, &v, &part, &cell.station, &params, p);
        }
        // No two kept placements are near-duplicates.
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[..i] {
                let dt = (a.station_t_object.translation.vector
                    - b.station_t_object.translation.vector)
                    .norm();
                let da = a
                    .station_t_object
                    .rotation
                    .angle_to(&b.station_t_object.rotation);
                assert!(
                    dt >= params.pin_duplicate_distance
                        || da >= params.pin_duplicate_angle.to_radians()
                );
            }
        }
    }
}

#[test]
fn frictionless_supports_hold_nothing() {
    let mut cell = default_cell();
    cell.station.table_friction = 0.0;
    cell.station.pin.friction = 0.0;
    for (name, v) in lean_solids() {
        let (placed, stats) =
            pin_placements(&part_of(&v), &cell.station, &PlacementParams::default());
        assert!(
            placed.is_empty(),
            "{name}: without friction nothing leans: {stats:?}"
        );
        assert!(stats.candidates > 0);
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let cell = default_cell();
    let v = star_prism(&el_outline(0.012), [0.006, 0.006], 0.012);
    let part = part_of(&v);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| pin_placements(&part, &cell.station, &PlacementParams::default()))
    };
    let (a, b) = (run(1), run(3));
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
}

/// The ablation's weaker criterion (`pin_strict` = 0) keeps every strict placement and more,
/// each still in equilibrium with friction (the independent re-check's wrench balance).
#[test]
fn the_equilibrium_only_criterion_keeps_a_superset() {
    let cell = default_cell();
    // Without merging near-duplicates (merging in candidate order keeps other members).
    let strict = PlacementParams {
        pin_duplicate_distance: 0.0,
        pin_duplicate_angle: 0.0,
        ..PlacementParams::default()
    };
    let weak = PlacementParams {
        pin_strict: 0.0,
        ..strict
    };
    let mut more = 0;
    for (name, v) in lean_solids() {
        let part = part_of(&v);
        let (a, _) = pin_placements(&part, &cell.station, &strict);
        let (b, stats) = pin_placements(&part, &cell.station, &weak);
        assert_eq!(
            stats.tipping + stats.barely_leaning + stats.needs_pin_friction,
            0,
            "{name}: {stats:?}"
        );
        for p in &a {
            assert!(
                b.iter().any(|q| q.station_t_object == p.station_t_object),
                "{name}: a strict placement is missing from the weak set"
            );
        }
        for p in &b {
            recheck(name, &v, &part, &cell.station, &weak, p);
        }
        more += b.len().saturating_sub(a.len());
    }
    assert!(more > 0, "the strict tests reject nothing on these parts");
}
