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
    /// 64-gon, margin 0.11) tips by 5.7 deg. (Its pin stands on a hex edge of its head, 4 of 12 of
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
