//! The physics check over the eight objects of `assets/objects.toml`: their plane and pin
//! placements released in the simulator of [`super::tests_physics`].

pub(super) mod objects {
    use super::super::tests_physics::*;
    use crate::assets::Manifest;
    use crate::mesh::{load_mesh, Validated};
    use crate::placements::tests_support::default_cell;
    use crate::placements::{
        limiting_margin, pin_placements, plane_placements, smooth, Origin, Part, Placement,
        PlacementParams,
    };
    use rayon::prelude::*;

    pub(super) const OBJECTS: [&str; 8] = [
        "el", "tmodel", "cross", "3t", "3ts", "3t2s", "screw", "1t1p",
    ];

    pub(crate) fn object(name: &str) -> Validated {
        object_in("objects", name)
    }

    /// The part `name` of `assets/<manifest>.toml`, loaded as the stage loads it.
    pub(crate) fn object_in(manifest: &str, name: &str) -> Validated {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../assets/{manifest}.toml"));
        let manifest = Manifest::from_file(&path).expect("the manifest parses");
        let entry = manifest
            .get(name)
            .unwrap_or_else(|| panic!("{name} is in the manifest"));
        load_mesh(&entry.mesh_path, entry.unit).expect("the committed mesh loads")
    }

    /// (manifest, name) of the eight objects and of the catalogue's parts.
    pub(crate) fn all_parts() -> Vec<(&'static str, String)> {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/catalogue.toml");
        let catalogue = Manifest::from_file(&path).expect("the catalogue parses");
        OBJECTS
            .iter()
            .map(|n| ("objects", n.to_string()))
            .chain(
                catalogue
                    .objects()
                    .iter()
                    .map(|o| ("catalogue", o.name.clone())),
            )
            .collect()
    }

    /// A placement's margins as the stage found them, for the list of the ones that moved.
    fn margins(p: &Placement, params: &PlacementParams) -> String {
        let s = p.stability.unwrap_or(f64::NAN);
        match &p.origin {
            Origin::Lean(l) => {
                let (limit, ratio) = l.limit(s, params);
                format!(
                    "pin (facet {}, edge {}, tilt {:.0} deg, azimuth {:.0} deg{}): friction divisor {s:.2}, tipping block {:.3}; limited by {limit:?} at {ratio:.2} x its threshold",
                    l.facet,
                    l.edge,
                    l.tilt.to_degrees(),
                    l.azimuth.to_degrees(),
                    if l.curved_stand { ", on a curved rim" } else { "" },
                    l.tip_block
                )
            }
            _ => format!("{:?}, margin {s:.3}", p.support),
        }
    }

    /// Open failures, (object, plane placements, pin placements) that move, listed so that the test
    /// still fails on any other or any more: the screw standing upright on its shank's end (a
    /// 64-gon, margin 0.11) creeps over and falls, as a plain 64-sided prism of the same margin
    /// does in this simulator while a square one stays (the control
    /// `a_64_sided_prism_falls_in_the_simulator_where_a_square_one_of_the_same_margin_stays`): the
    /// simulator's limit, not the stand's. (Its pin stands on a hex edge of its head, 4 of 12 of
    /// which turned by 7 to 9 deg, lean 0.020 on the pin and are dropped by `pin_min_lean`.)
    const KNOWN: [(&str, usize, usize); 1] = [("screw", 1, 0)];

    fn simulate(v: &Validated, placements: &[Placement], world: World) -> Vec<Settle> {
        placements
            .par_iter()
            .map(|p| settle(&v.mesh, &v.mass, &p.station_t_object, world))
            .collect()
    }

    /// Every plane placement and at least 99 % of the pin placements of each of the eight objects
    /// stay put in the simulator, but for the open failures of [`KNOWN`]; the ones that move are
    /// listed with the stage's figures.
    #[test]
    fn the_eight_objects_placements_stay_put_in_the_simulator() {
        let cell = default_cell();
        let params = PlacementParams::default();
        let mut report = Vec::new();
        let mut failed = Vec::new();
        for name in OBJECTS {
            let v = object(name);
            let part = Part::new(&v.mesh, &v.mass, &params).unwrap();
            let (plane, _) = plane_placements(&part, &params);
            let (pin, pin_stats) = pin_placements(&part, &cell.station, &params);
            eprintln!("{name}: {pin_stats:?}");
            for p in plane.iter().chain(&pin) {
                let (by, ratio) = limiting_margin(p, &params);
                assert!(
                    ratio >= 1.0 - 1e-12,
                    "{name}: kept with {by} at {ratio} x its threshold"
                );
            }
            let on_plane = simulate(
                &v,
                &plane,
                World {
                    station: &cell.station,
                    pin: false,
                },
            );
            let on_pin = simulate(
                &v,
                &pin,
                World {
                    station: &cell.station,
                    pin: true,
                },
            );
            // A placement on a ring (a cone of the part's hull) may roll about the part's axis.
            let rings = smooth::rings(&part, params.plane_curved_angle.to_radians());
            let stayed = |p: &Placement, s: &Settle| {
                let Origin::Facet { facet } = p.origin else {
                    unreachable!("a plane placement")
                };
                match rings.iter().find(|r| r.members.contains(&facet)) {
                    Some(r) => s.stayed_rolling_about(&r.axis),
                    None => s.stayed_on_table(),
                }
            };
            let (mp, mn) = (
                plane
                    .iter()
                    .zip(&on_plane)
                    .filter(|(p, s)| !stayed(p, s))
                    .count(),
                on_pin.iter().filter(|s| !s.stayed()).count(),
            );
            report.push(format!(
                "{name}: plane {} of {} move, pin {} of {} move",
                mp,
                plane.len(),
                mn,
                pin.len()
            ));
            for (p, s) in plane.iter().zip(&on_plane) {
                if stayed(p, s) && !s.stayed_on_table() {
                    eprintln!(
                        "  {name}: rolled in place {:.1} deg (tilted {:.1} deg) {:.1} mm: {}",
                        s.rotation_deg,
                        s.tilt_deg,
                        s.drift * 1e3,
                        margins(p, &params)
                    );
                }
            }
            let moved = plane.iter().zip(&on_plane).filter(|(p, s)| !stayed(p, s));
            for (p, s) in moved.chain(pin.iter().zip(&on_pin).filter(|(_, s)| !s.stayed())) {
                {
                    eprintln!(
                        "  {name}: moved {:.1} deg (tilted {:.1} deg) {:.1} mm: {}",
                        s.rotation_deg,
                        s.tilt_deg,
                        s.drift * 1e3,
                        margins(p, &params)
                    );
                }
            }
            let (known_plane, known_pin) = KNOWN
                .iter()
                .find(|k| k.0 == name)
                .map_or((0, 0), |k| (k.1, k.2));
            if mp > known_plane || (mn > known_pin && (mn as f64) > 0.01 * pin.len() as f64) {
                failed.push(name);
            }
        }
        eprintln!("{}", report.join("\n"));
        assert!(
            failed.is_empty(),
            "placements that do not stay put: {failed:?}\n{}",
            report.join("\n")
        );
    }
}

/// The fixed gripper holding the eight objects: every kept placement holds its part's weight
/// (in aluminium) with the safety factor, by the closed form recomputed here from the posed part;
/// a weaker grip drops more, and at the datasheet's least force (20 N) some of a heavy part's
/// grasps far from its centre of mass slip.
#[test]
fn fixed_gripper_placements_hold_the_weight() {
    use crate::grasps::{plan_grasps, GraspParams};
    use crate::placements::tests_support::default_cell;
    use crate::placements::{gripper_placements, GraspRef, Origin, Part, PlacementParams};
    use regrasp_query::math::{Point3, Vector3};
    let cell = default_cell();
    let mut report = Vec::new();
    let mut weak_drops = 0;
    for name in objects::OBJECTS {
        let v = objects::object(name);
        let set = plan_grasps(&v.mesh, &cell.gripper, &GraspParams::default()).unwrap();
        let refs = GraspRef::all(&set.grasps);
        let mut line = format!(
            "{name}: {} grasps, {:.3} kg;",
            refs.len(),
            v.mass.volume * 2700.0
        );
        let mut kept_at = Vec::new();
        for force in [235.0, 100.0, 20.0] {
            let params = PlacementParams {
                grip_force: force,
                ..PlacementParams::default()
            };
            let part = Part::new(&v.mesh, &v.mass, &params).unwrap();
            let (placed, stats) = gripper_placements(&part, &cell, &refs, &params).unwrap();
            for p in &placed {
                let Origin::Grasp { hold, .. } = p.origin else {
                    panic!("a gripper placement")
                };
                // Recomputed: gravity's load across the closing axis and its twist about it.
                let tcp = p.station_t_object
                    * refs
                        .iter()
                        .find(|r| Some(r.id) == grasp_of(p))
                        .unwrap()
                        .object_t_tcp;
                let y = tcp.rotation * Vector3::y();
                let w = Vector3::new(0.0, 0.0, -9.81 * part.volume * params.density);
                let com = p.station_t_object * part.centre_of_mass;
                let across = (w - y * w.dot(&y)).norm();
                let twist = (com - Point3::from(tcp.translation.vector))
                    .cross(&w)
                    .dot(&y)
                    .abs();
                let f = 2.0 * params.pad_friction * force;
                let want = 1.0 / (across / f + twist / (f * params.pad_torsion_radius));
                assert!(
                    (hold - want).abs() <= 1e-9 * want,
                    "{name}: hold {hold} vs {want}"
                );
                assert!(hold >= params.grip_safety_factor);
            }
            line += &format!(
                " {force} N: {} kept, {} slip;",
                stats.kept, stats.rejected_slip
            );
            kept_at.push(stats.kept);
            if force == 20.0 {
                weak_drops += stats.rejected_slip;
            }
        }
        assert!(
            kept_at[0] >= kept_at[1] && kept_at[1] >= kept_at[2],
            "{name}: {line}"
        );
        report.push(line);
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        weak_drops > 0,
        "at 20 N some grasp slips:\n{}",
        report.join("\n")
    );
}

fn grasp_of(p: &crate::placements::Placement) -> Option<regrasp_query::ids::GraspId> {
    match p.origin {
        crate::placements::Origin::Grasp { grasp, .. } => Some(grasp),
        _ => None,
    }
}

/// A second opinion on the screw's stand on its shank's end, the one plane placement the
/// simulator does not keep: from the posed mesh alone (not the stage's facets or hull), the
/// vertices on the table form the end's polygon, the centre of mass lies above it, and its
/// distance to the polygon's nearest edge over its height is the stage's stability figure.
#[test]
fn the_screw_end_stand_has_the_margin_the_stage_gives_it() {
    use crate::placements::{plane_placements, Part, PlacementParams};
    let params = PlacementParams::default();
    let v = objects::object("screw");
    let part = Part::new(&v.mesh, &v.mass, &params).unwrap();
    let (plane, _) = plane_placements(&part, &params);
    let stand = plane
        .iter()
        .min_by(|a, b| a.stability.unwrap().total_cmp(&b.stability.unwrap()))
        .unwrap();
    let posed: Vec<_> = v
        .mesh
        .vertices
        .iter()
        .map(|p| stand.station_t_object * p)
        .collect();
    let low = posed.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let on_table: Vec<_> = posed.iter().filter(|p| p.z < low + 1e-7).collect();
    let n = on_table.len() as f64;
    let (cx, cy) = (
        on_table.iter().map(|p| p.x).sum::<f64>() / n,
        on_table.iter().map(|p| p.y).sum::<f64>() / n,
    );
    // The end's rim (a fan's centre vertex, if any, is not a corner).
    let reach = |p: &&&regrasp_query::math::Point3| (p.x - cx).hypot(p.y - cy);
    let far = on_table.iter().map(|p| reach(&p)).fold(0.0, f64::max);
    let mut foot: Vec<_> = on_table
        .iter()
        .filter(|p| reach(p) > 0.5 * far)
        .copied()
        .collect();
    assert_eq!(foot.len(), 64, "the shank's end is a 64-gon on the table");
    let com = stand.station_t_object * v.mass.centre_of_mass;
    foot.sort_by(|a, b| {
        (a.y - cy)
            .atan2(a.x - cx)
            .total_cmp(&(b.y - cy).atan2(b.x - cx))
    });
    let inside = (0..64)
        .map(|i| {
            let (a, b) = (foot[i], foot[(i + 1) % 64]);
            let (ex, ey) = (b.x - a.x, b.y - a.y);
            // Signed distance of the centre of mass to the edge, positive inside (ccw order).
            (ex * (com.y - a.y) - ey * (com.x - a.x)) / ex.hypot(ey)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        inside > 0.0,
        "the centre of mass is above the end: {inside}"
    );
    let margin = inside / (com.z - low);
    assert!(
        (margin - stand.stability.unwrap()).abs() < 1e-6,
        "independent margin {margin} against the stage's {:?}",
        stand.stability
    );
    assert!(margin >= params.plane_min_margin, "{margin}");
}
