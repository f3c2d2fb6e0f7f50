//! Pin placements: the part stands on one hull edge on the table and leans against the pin.
//!
//! Candidates are enumerated systematically. For every hull facet and every edge of it, the part
//! is turned so that the facet lies on the table, then tilted about the edge by the sampled tilts
//! (only while the edge stays the lowest feature: below the angle to the neighbouring facet).
//! Edges blunter than `pin_min_edge_angle` are skipped: they are the seams of a tessellated curved
//! surface, where the faceted mesh would stand but the real part rolls. The part falls towards the side of the edge its centre of mass is on, so the pin must
//! stand on that side: for each sampled direction within 90° of it, the pin slides in from far
//! away along the ray from the projected centre of mass until it first touches the part (exact:
//! [`contact::first_contact`]). A candidate is kept when the contact is below the pin top, static
//! equilibrium holds with both friction coefficients divided by the safety factor (table contacts:
//! the hull vertices on the table; pin contacts: the touching points, pushed away from the axis),
//! and no triangle of the part comes inside the pin. Near-duplicates are dropped in candidate
//! order.

pub mod contact;
pub mod equilibrium;

use super::plane::rotation_edge_down;
use super::{Origin, Part, Placement, PlacementParams, Support};
use equilibrium::{equilibrium_forces, largest_divisor, Contact};
use rayon::prelude::*;
use regrasp_query::cell::Station;
use regrasp_query::math::{Point3, Pose, Real, Vector3};

/// The cap of the pin stability figure (the largest friction divisor tried).
pub const MAX_FRICTION_DIVISOR: Real = 20.0;

/// Hull vertices at most this high are table contacts, m.
const TABLE_CONTACT: Real = 1e-6;

/// How a pin placement stands: its enumeration indices and its contacts with the forces found.
#[derive(Clone, Debug, PartialEq)]
pub struct Lean {
    /// The facet tilted off the table (index into [`Part::facets`]).
    pub facet: u32,
    /// The facet's polygon edge on the table.
    pub edge: u32,
    /// The tilt of the facet from the table, rad.
    pub tilt: Real,
    /// The pin's direction from the projected centre of mass, relative to the side the part
    /// falls to, rad.
    pub azimuth: Real,
    /// Table contact points, station frame, m.
    pub table_contacts: Vec<Point3>,
    /// Pin contact points, station frame, m.
    pub pin_contacts: Vec<Point3>,
    /// The forces at the table contacts then the pin contacts, station frame, for a part of unit
    /// weight with both friction coefficients divided by the safety factor.
    pub forces: Vec<Vector3>,
}

/// Counts of the pin placement search.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PinStats {
    /// (facet, edge) pairs with a neighbouring facet across the edge.
    pub edges: u64,
    /// Of those, edges blunter than `pin_min_edge_angle` (curved surface), not stood on.
    pub blunt_edges: u64,
    /// Tilted orientations (facet, edge, tilt) below the dihedral limit.
    pub orientations: u64,
    /// Orientations with the centre of mass right above the edge (no falling side).
    pub balanced: u64,
    /// Candidates: orientations times azimuths.
    pub candidates: u64,
    /// The pin passes beside the part.
    pub no_contact: u64,
    /// The first contact is on the pin's rim (within `pin_top_margin` of its top).
    pub rim_contact: u64,
    /// No equilibrium with the reduced friction.
    pub unstable: u64,
    /// A triangle comes inside the pin or below the table (should not happen; a safety net).
    pub penetrating: u64,
    /// Near-duplicates of an earlier placement.
    pub duplicates: u64,
    /// Placements kept.
    pub kept: u64,
}

impl PinStats {
    fn add(&mut self, o: &PinStats) {
        self.blunt_edges += o.blunt_edges;
        self.orientations += o.orientations;
        self.balanced += o.balanced;
        self.candidates += o.candidates;
        self.no_contact += o.no_contact;
        self.rim_contact += o.rim_contact;
        self.unstable += o.unstable;
        self.penetrating += o.penetrating;
    }
}

/// The pin placements of `part` at the station's pin, in enumeration order.
///
/// Parallel over (facet, edge) pairs; the result does not depend on the number of threads.
pub fn pin_placements(
    part: &Part,
    station: &Station,
    params: &PlacementParams,
) -> (Vec<Placement>, PinStats) {
    let pairs: Vec<(u32, u32)> = part
        .facets
        .iter()
        .enumerate()
        .flat_map(|(f, facet)| {
            (0..facet.polygon.len() as u32)
                .filter(move |&k| facet.neighbours[k as usize].is_some())
                .map(move |k| (f as u32, k))
        })
        .collect();
    let results: Vec<(Vec<Placement>, PinStats)> = pairs
        .par_iter()
        .map(|&(f, k)| lean_on_edge(part, station, params, f, k))
        .collect();
    let mut stats = PinStats {
        edges: pairs.len() as u64,
        ..Default::default()
    };
    let mut kept: Vec<Placement> = Vec::new();
    let max_angle = params.pin_duplicate_angle.to_radians();
    for (found, s) in results {
        stats.add(&s);
        for p in found {
            let dup = kept.iter().any(|q| {
                let dt = (p.station_t_object.translation.vector
                    - q.station_t_object.translation.vector)
                    .norm();
                dt < params.pin_duplicate_distance
                    && p.station_t_object
                        .rotation
                        .angle_to(&q.station_t_object.rotation)
                        < max_angle
            });
            if dup {
                stats.duplicates += 1;
            } else {
                kept.push(p);
            }
        }
    }
    stats.kept = kept.len() as u64;
    (kept, stats)
}

/// All kept candidates of one (facet, edge) pair.
fn lean_on_edge(
    part: &Part,
    station: &Station,
    params: &PlacementParams,
    f: u32,
    k: u32,
) -> (Vec<Placement>, PinStats) {
    let mut stats = PinStats::default();
    let mut out = Vec::new();
    let facet = &part.facets[f as usize];
    let Some(g_index) = facet.neighbours[k as usize] else {
        return (out, stats);
    };
    let nf = facet.normal;
    let ng = part.facets[g_index as usize].normal;
    let dihedral = nf.dot(&ng).clamp(-1.0, 1.0).acos();
    if dihedral < params.pin_min_edge_angle.to_radians() {
        stats.blunt_edges += 1;
        return (out, stats);
    }
    let corners = facet.corners(&part.hull);
    let (a, b) = (
        corners[k as usize],
        corners[(k as usize + 1) % corners.len()],
    );
    let edge = (b - a).normalize();
    let towards = (ng - nf * ng.dot(&nf)).normalize();
    let (pin, h) = (&station.pin, station.pin.height);
    let sides = params.pin_cone_sides as usize;
    let c = part.centre_of_mass;
    for tilt in params.tilts() {
        if tilt >= dihedral - 1e-9 {
            break;
        }
        stats.orientations += 1;
        let down = nf * tilt.cos() + towards * tilt.sin();
        let q = rotation_edge_down(&edge, &down);
        let rc = q * c.coords;
        // Lowest point on the table, measured after the rotation (the same, up to rounding, as
        // the largest `down · p`).
        let lowest = part
            .hull
            .points
            .iter()
            .map(|p| -(q * p.coords).z)
            .fold(Real::NEG_INFINITY, Real::max);
        let lean = Pose::from_parts(nalgebra::Translation3::new(-rc.x, -rc.y, lowest), q);
        let com = lean * c;
        let side = (lean * a).y;
        if side.abs() < 1e-9 * part.size {
            stats.balanced += 1;
            continue;
        }
        // The part falls away from the edge, towards its centre of mass: w = sign(0 - side) y.
        let w = -side.signum();
        let verts: Vec<Point3> = part.mesh.vertices.iter().map(|p| lean * p).collect();
        let table: Vec<Point3> = part
            .hull
            .points
            .iter()
            .map(|p| lean * p)
            .filter(|p| p.z <= TABLE_CONTACT)
            .collect();
        let segs = contact::slab_segments(&verts, &part.edges, &part.mesh.triangles, h);
        for azimuth in params.azimuths() {
            stats.candidates += 1;
            let dir = [azimuth.sin(), w * azimuth.cos()];
            let Some((s, touch)) = contact::first_contact(&segs, dir, pin.radius, 1e-9) else {
                stats.no_contact += 1;
                continue;
            };
            if touch.iter().any(|p| p.z > h - params.pin_top_margin) {
                stats.rim_contact += 1;
                continue;
            }
            let axis = Vector3::new(s * dir[0], s * dir[1], 0.0);
            // Pyramids aligned with the geometry: along the table edge (+x here), along the pin axis.
            let mut contacts: Vec<Contact> = table
                .iter()
                .map(|&p| Contact {
                    point: p,
                    normal: Vector3::z(),
                    tangent: Vector3::x(),
                    friction: station.table_friction,
                })
                .collect();
            for p in &touch {
                let n = Vector3::new(p.x - axis.x, p.y - axis.y, 0.0).normalize();
                contacts.push(Contact {
                    point: *p,
                    normal: n,
                    tangent: Vector3::z(),
                    friction: pin.friction,
                });
            }
            let safety = params.pin_safety_factor;
            let Some(forces) = equilibrium_forces(&contacts, &com, part.size, sides, safety) else {
                stats.unstable += 1;
                continue;
            };
            let clear =
                contact::clearance_to_axis(&verts, &part.mesh.triangles, [axis.x, axis.y], h);
            if clear < pin.radius - 1e-9 || verts.iter().any(|p| p.z < -1e-9) {
                stats.penetrating += 1;
                continue;
            }
            let divisor = largest_divisor(
                &contacts,
                &com,
                part.size,
                sides,
                safety,
                MAX_FRICTION_DIVISOR,
            );
            // Pin at the origin, then the projected centre of mass turned onto +x.
            let yaw = -(-dir[1]).atan2(-dir[0]);
            let place =
                Pose::rotation(Vector3::z() * yaw) * Pose::translation(-axis.x, -axis.y, 0.0);
            out.push(Placement {
                support: Support::Pin,
                station_t_object: place * lean,
                stability: Some(divisor),
                origin: Origin::Lean(Lean {
                    facet: f,
                    edge: k,
                    tilt,
                    azimuth,
                    table_contacts: table.iter().map(|p| place * p).collect(),
                    pin_contacts: touch.iter().map(|p| place * p).collect(),
                    forces: forces.iter().map(|v| place * v).collect(),
                }),
            });
        }
    }
    (out, stats)
}
