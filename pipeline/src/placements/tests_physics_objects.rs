//! The physics check over the eight objects of `assets/objects.toml`: their plane and pin
//! placements released in the simulator of [`super::tests_physics`].

mod objects {
    use super::super::tests_physics::*;
    use crate::assets::Manifest;
    use crate::mesh::{load_mesh, Validated};
    use crate::placements::tests_support::default_cell;
    use crate::placements::{pin_placements, plane_placements, Origin, Part, Placement, PlacementParams};
    use rayon::prelude::*;

    pub const OBJECTS: [&str; 8] = ["el", "tmodel", "cross", "3t", "3ts", "3t2s", "screw", "1t1p"];

    pub fn object(name: &str) -> Validated {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/objects.toml");
        let manifest = Manifest::from_file(&path).expect("the object manifest parses");
        let entry = manifest.get(name).unwrap_or_else(|| panic!("{name} is in the manifest"));
        load_mesh(&entry.mesh_path, entry.unit).expect("the committed mesh loads")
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
    /// still fails on any other or any more: the screw's hex head. Lying on one hull facet of its
    /// 64-sided shank and its head, it rolls over to the next (5.7 deg, one facet's turn); standing
    /// on a hex edge with the pin at 80 deg from the fall, on the shank's tessellation, it turns by
    /// 7 to 9 deg in 4 of the 12 equal poses (the hex edges differ only in the shank facets' phase
    /// against the pin). The stage's figures do not tell those from the 8 that stay.
    const KNOWN: [(&str, usize, usize); 1] = [("screw", 1, 4)];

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
            let on_plane = simulate(&v, &plane, World { station: &cell.station, pin: false });
            let on_pin = simulate(&v, &pin, World { station: &cell.station, pin: true });
            let moved = |s: &[Settle]| s.iter().filter(|s| !s.stayed()).count();
            let (mp, mn) = (moved(&on_plane), moved(&on_pin));
            report.push(format!(
                "{name}: plane {} of {} move, pin {} of {} move",
                mp,
                plane.len(),
                mn,
                pin.len()
            ));
            for (p, s) in plane.iter().zip(&on_plane).chain(pin.iter().zip(&on_pin)) {
                if !s.stayed() {
                    eprintln!("  {name}: moved {:.1} deg {:.1} mm: {}", s.rotation_deg, s.drift * 1e3, margins(p, &params));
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
        assert!(failed.is_empty(), "placements that do not stay put: {failed:?}\n{}", report.join("\n"));
    }
}

