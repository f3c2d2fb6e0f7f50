//! Pin placements: the part stands on one hull edge on the table and leans against the pin.
//!
//! Candidates are enumerated systematically. For every hull facet and every edge of it, the part
//! is turned so that the facet lies on the table, then tilted about the edge by the sampled tilts
//! (only while the edge stays the lowest feature: below the angle to the neighbouring facet).
//! Edges blunter than `pin_min_edge_angle` are skipped: they are the seams of a tessellated curved
//! surface, where the faceted mesh would stand but the real part rolls. The part falls towards the
//! side of the edge its centre of mass is on, so the pin must stand on that side: for each sampled direction within 90° of it, the pin slides in from far
//! away along the ray from the projected centre of mass until it first touches the part (exact:
//! [`contact::first_contact`]). A candidate is kept when the contact is below the pin top, static
//! equilibrium holds with both friction coefficients divided by the safety factor (table contacts:
//! the hull vertices on the table; pin contacts: the touching points, pushed away from the axis),
//! no triangle of the part comes inside the pin, and gravity cannot move it
//! ([`tipping`]): the pin blocks the tipping about the standing edge with a margin
//! (`pin_min_tip_block`), and equilibrium holds with the pin frictionless (pin friction needs a
//! push that nothing gives a part released at rest). On a chord of a tessellated curved rim
//! (both ends continued by sharp hull edges within `pin_min_edge_angle`: a 64-gon's rim) the part
//! stands on one point, the chord's middle, and may roll about any axis through it.
//! Near-duplicates are dropped in candidate order.

pub mod contact;
pub mod equilibrium;
pub mod tipping;

use super::plane::rotation_edge_down;
use super::{Origin, Part, Placement, PlacementParams, Support};
use crate::geom2d::P2;
use equilibrium::{equilibrium_forces, largest_divisor, Contact};
use rayon::prelude::*;
use regrasp_query::cell::Station;
use regrasp_query::math::{Point3, Pose, Real, Vector3};
use std::collections::HashMap;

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
    /// How firmly the pin blocks the tipping gravity drives ([`tipping::tip_block`]): the cosine
    /// between a pin contact's motion in that tipping and the pin's push, at least
    /// `pin_min_tip_block`.
    pub tip_block: Real,
    /// The part stands on a chord of a tessellated curved rim: one table contact, at the chord's
    /// middle.
    pub curved_stand: bool,
}

/// Which of a pin placement's margins is the closest to its threshold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PinLimit {
    /// The friction divisor over `pin_safety_factor`.
    Friction,
    /// The tipping block over `pin_min_tip_block`.
    Tipping,
}

impl Lean {
    /// The limiting margin and its ratio to its threshold (at least 1 for a kept placement):
    /// the friction divisor over the safety factor, or the tipping block over its minimum.
    pub fn limit(&self, divisor: Real, params: &PlacementParams) -> (PinLimit, Real) {
        let friction = divisor / params.pin_safety_factor;
        let tipping = if params.pin_min_tip_block > 0.0 {
            self.tip_block / params.pin_min_tip_block
        } else {
            Real::INFINITY
        };
        if tipping < friction {
            (PinLimit::Tipping, tipping)
        } else {
            (PinLimit::Friction, friction)
        }
    }
}

/// Counts of the pin placement search.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PinStats {
    /// (facet, edge) pairs with a neighbouring facet across the edge.
    pub edges: u64,
    /// Of those, edges blunter than `pin_min_edge_angle` (curved surface), not stood on.
    pub blunt_edges: u64,
    /// Tilted orientations not tried: within `pin_duplicate_angle` of an earlier one (a finely
    /// tessellated rim's neighbouring chords), their placements near-copies of its.
    pub orientation_copies: u64,
    /// Tilted orientations (facet, edge, tilt) below the dihedral limit.
    pub orientations: u64,
    /// Orientations with the centre of mass right above the edge (no falling side).
    pub balanced: u64,
    /// Orientations whose centre of mass is beyond the standing edge (or point) by less than
    /// `pin_min_lean` of its height: they lean on the pin too little.
    pub barely_leaning: u64,
    /// Candidates: orientations times azimuths.
    pub candidates: u64,
    /// The pin passes beside the part.
    pub no_contact: u64,
    /// The first contact is on the pin's rim (within `pin_top_margin` of its top).
    pub rim_contact: u64,
    /// No equilibrium with the reduced friction.
    pub unstable: u64,
    /// In equilibrium, but the pin does not block the tipping about the standing edge (or point)
    /// by `pin_min_tip_block`: released, the part tips.
    pub tipping: u64,
    /// In equilibrium only with friction at the pin: no equilibrium with the pin frictionless
    /// (table friction reduced by the safety factor); released, the part tips or rolls.
    pub needs_pin_friction: u64,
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
        self.barely_leaning += o.barely_leaning;
        self.candidates += o.candidates;
        self.no_contact += o.no_contact;
        self.rim_contact += o.rim_contact;
        self.unstable += o.unstable;
        self.tipping += o.tipping;
        self.needs_pin_friction += o.needs_pin_friction;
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
    let sharp = sharp_edges(part, params.pin_min_edge_angle.to_radians());
    let (tried, copies) = sample_orientations(part, params, &pairs);
    let results: Vec<(Vec<Placement>, PinStats)> = pairs
        .par_iter()
        .zip(&tried)
        .map(|(&(f, k), tilts)| lean_on_edge(part, station, params, &sharp, f, k, tilts))
        .collect();
    let mut stats = PinStats {
        edges: pairs.len() as u64,
        orientation_copies: copies,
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
    sharp: &HashMap<u32, Vec<u32>>,
    f: u32,
    k: u32,
    tried: &[bool],
) -> (Vec<Placement>, PinStats) {
    let mut stats = PinStats::default();
    let mut out = Vec::new();
    let facet = &part.facets[f as usize];
    let Some(frame) = pair_frame(part, f, k) else {
        return (out, stats);
    };
    if frame.dihedral < params.pin_min_edge_angle.to_radians() {
        stats.blunt_edges += 1;
        return (out, stats);
    }
    let edge = EdgeLean {
        part,
        station,
        params,
        facet: f,
        edge: k,
        // The weaker criterion of the ablation (`pin_strict` = 0) skips the tipping tests.
        strict: params.pin_strict >= 0.5,
        curved: params.pin_curved_rims >= 0.5
            && rim_chord(
                part,
                sharp,
                facet.polygon[k as usize],
                facet.polygon[(k as usize + 1) % facet.polygon.len()],
                params.pin_min_edge_angle.to_radians(),
            ),
    };
    for (tilt, _) in params.tilts().into_iter().zip(tried).filter(|(_, &t)| t) {
        stats.orientations += 1;
        let Some(tilted) = edge.tilted(&frame, tilt, &mut stats) else {
            continue;
        };
        let h = station.pin.height;
        let segs =
            contact::slab_segments(&tilted.verts, &part.feature_edges, &part.mesh.triangles, h);
        for azimuth in params.azimuths() {
            stats.candidates += 1;
            match edge.at_azimuth(&tilted, &segs, azimuth) {
                Ok(p) => out.push(p),
                Err(reject) => reject.count(&mut stats),
            }
        }
    }
    (out, stats)
}

/// One (facet, edge) pair being leaned on the pin, with what all its candidates share.
struct EdgeLean<'a> {
    part: &'a Part,
    station: &'a Station,
    params: &'a PlacementParams,
    facet: u32,
    edge: u32,
    /// The strict criterion (lean margin, tipping block, pin frictionless).
    strict: bool,
    /// The edge is a chord of a curved rim: the part stands on the chord's middle.
    curved: bool,
}

/// The part tilted about the edge, resting on the table, before the pin comes in.
struct Tilted {
    tilt: Real,
    /// Object frame to the leaning frame (the edge along x, the table at z = 0).
    lean: Pose,
    /// The centre of mass, leaning frame.
    com: Point3,
    /// The side the part falls to: the sign of y towards which its centre of mass lies.
    w: Real,
    /// The mesh's vertices, leaning frame.
    verts: Vec<Point3>,
    /// The table contacts, leaning frame.
    table: Vec<Point3>,
}

/// Why a pin candidate was dropped (each counted in [`PinStats`]).
enum Reject {
    NoContact,
    RimContact,
    Unstable,
    Penetrating,
    Tipping,
    NeedsPinFriction,
}

impl Reject {
    fn count(self, stats: &mut PinStats) {
        *match self {
            Reject::NoContact => &mut stats.no_contact,
            Reject::RimContact => &mut stats.rim_contact,
            Reject::Unstable => &mut stats.unstable,
            Reject::Penetrating => &mut stats.penetrating,
            Reject::Tipping => &mut stats.tipping,
            Reject::NeedsPinFriction => &mut stats.needs_pin_friction,
        } += 1;
    }
}

impl EdgeLean<'_> {
    /// The part tilted by `tilt` about the edge onto the table, or `None` (counted) when it
    /// balances on the edge or leans too little to stay against the pin.
    fn tilted(&self, frame: &PairFrame, tilt: Real, stats: &mut PinStats) -> Option<Tilted> {
        let (part, params) = (self.part, self.params);
        let (a, b) = (frame.a, frame.b);
        let c = part.centre_of_mass;
        let q = rotation_edge_down(&frame.edge, &frame.down(tilt));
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
            return None;
        }
        // On a chord of a curved rim the real part stands on one point, the chord's middle.
        let table: Vec<Point3> = if self.curved {
            vec![lean * Point3::from((a.coords + b.coords) / 2.0)]
        } else {
            part.hull
                .points
                .iter()
                .map(|p| lean * p)
                .filter(|p| p.z <= TABLE_CONTACT)
                .collect()
        };
        // The part must lean on the pin with a margin: the centre of mass beyond the standing
        // edge (or point) by pin_min_lean of its height, else a small rocking away from the pin
        // tips it over the edge the other way (the plane margin's twin).
        let beyond = if self.curved {
            (table[0] - com).xy().norm()
        } else {
            side.abs()
        };
        if self.strict && beyond < params.pin_min_lean * com.z {
            stats.barely_leaning += 1;
            return None;
        }
        Some(Tilted {
            tilt,
            lean,
            com,
            // The part falls away from the edge, towards its centre of mass: w = sign(0 - side) y.
            w: -side.signum(),
            verts: part.mesh.vertices.iter().map(|p| lean * p).collect(),
            table,
        })
    }

    /// The candidate with the pin coming in at `azimuth` from the side the part falls to: its
    /// placement, or why it is dropped.
    fn at_azimuth(
        &self,
        t: &Tilted,
        segs: &[contact::Segment],
        azimuth: Real,
    ) -> Result<Placement, Reject> {
        let (part, params, pin) = (self.part, self.params, &self.station.pin);
        let h = pin.height;
        let dir = P2::new(azimuth.sin(), t.w * azimuth.cos());
        let (s, touch) =
            contact::first_contact(segs, dir, pin.radius, 1e-9).ok_or(Reject::NoContact)?;
        if touch.iter().any(|p| p.z > h - params.pin_top_margin) {
            return Err(Reject::RimContact);
        }
        let axis = Vector3::new(s * dir[0], s * dir[1], 0.0);
        let contacts = self.contacts(&t.table, &touch, &axis);
        let (sides, safety) = (params.pin_cone_sides as usize, params.pin_safety_factor);
        let forces = equilibrium_forces(&contacts, &t.com, part.size, sides, safety)
            .ok_or(Reject::Unstable)?;
        let clear =
            contact::clearance_to_axis(&t.verts, &part.mesh.triangles, P2::new(axis.x, axis.y), h);
        if clear < pin.radius - 1e-9 || t.verts.iter().any(|p| p.z < -1e-9) {
            return Err(Reject::Penetrating);
        }
        let block = self.tip_block(t, &contacts);
        if self.strict && block < params.pin_min_tip_block {
            return Err(Reject::Tipping);
        }
        if self.strict && !self.holds_without_pin_friction(t, &contacts) {
            return Err(Reject::NeedsPinFriction);
        }
        let divisor = largest_divisor(
            &contacts,
            &t.com,
            part.size,
            sides,
            safety,
            MAX_FRICTION_DIVISOR,
        );
        // Pin at the origin, then the projected centre of mass turned onto +x.
        let yaw = -(-dir[1]).atan2(-dir[0]);
        let place = Pose::rotation(Vector3::z() * yaw) * Pose::translation(-axis.x, -axis.y, 0.0);
        Ok(Placement {
            support: Support::Pin,
            station_t_object: place * t.lean,
            stability: Some(divisor),
            origin: Origin::Lean(Lean {
                facet: self.facet,
                edge: self.edge,
                tilt: t.tilt,
                azimuth,
                table_contacts: t.table.iter().map(|p| place * p).collect(),
                pin_contacts: touch.iter().map(|p| place * p).collect(),
                forces: forces.iter().map(|v| place * v).collect(),
                tip_block: block,
                curved_stand: self.curved,
            }),
        })
    }

    /// The table contacts then the pin contacts (pushed away from the pin's `axis`), with
    /// pyramids aligned with the geometry: along the table edge (+x here), along the pin axis.
    fn contacts(&self, table: &[Point3], touch: &[Point3], axis: &Vector3) -> Vec<Contact> {
        let mut contacts: Vec<Contact> = table
            .iter()
            .map(|&p| Contact {
                point: p,
                normal: Vector3::z(),
                tangent: Vector3::x(),
                friction: self.station.table_friction,
            })
            .collect();
        for p in touch {
            let n = Vector3::new(p.x - axis.x, p.y - axis.y, 0.0).normalize();
            contacts.push(Contact {
                point: *p,
                normal: n,
                tangent: Vector3::z(),
                friction: self.station.pin.friction,
            });
        }
        contacts
    }

    /// How firmly the pin blocks gravity's tipping: about the standing edge (along +x here), or
    /// on a point about the horizontal axis across the fall; -1 when there is no such axis.
    fn tip_block(&self, t: &Tilted, contacts: &[Contact]) -> Real {
        let pushes: Vec<(Point3, Vector3)> = contacts[t.table.len()..]
            .iter()
            .map(|c| (c.point, c.normal))
            .collect();
        let tip_axis = if self.curved {
            tipping::fall_axis(&t.table[0], &t.com)
        } else {
            Some(Vector3::x())
        };
        tip_axis.map_or(-1.0, |ax| {
            tipping::tip_block(&t.table[0], &ax, &t.com, &pushes)
        })
    }

    /// Whether the pin's push alone holds the part: equilibrium with the pin frictionless (and
    /// the table's friction reduced). Pin friction holds only while something presses the part
    /// against the pin, and released at rest nothing does. With the table's friction unbounded,
    /// this fails exactly when a small motion exists that lowers the centre of mass, leaves the
    /// table contacts in place and moves no pin contact into the pin (Farkas): the test for
    /// every tipping and rolling at once, about the standing edge, about either end of it, and
    /// on a curved rim's point about any axis. With it reduced, slipping on the table is
    /// covered too.
    fn holds_without_pin_friction(&self, t: &Tilted, contacts: &[Contact]) -> bool {
        let frictionless: Vec<Contact> = contacts
            .iter()
            .enumerate()
            .map(|(i, c)| Contact {
                friction: if i < t.table.len() { c.friction } else { 0.0 },
                ..*c
            })
            .collect();
        let p = self.params;
        let sides = p.pin_cone_sides as usize;
        equilibrium_forces(
            &frictionless,
            &t.com,
            self.part.size,
            sides,
            p.pin_safety_factor,
        )
        .is_some()
    }
}

/// Which tilts of each (facet, edge) pair to try: all below the edge's dihedral, but those whose
/// orientation of the part is within `pin_duplicate_angle` of an earlier one's (in pair then tilt
/// order): their placements would be near-copies of the earlier one's, most of which the
/// duplicate test drops. The neighbouring chords of a finely tessellated rim (a 1,600-gon's turn
/// by 0.2 deg) stand the part in nearly the same orientations: a 200,000-triangle lid's 6,684
/// orientations become 534. The six polyhedral objects lose none (their tilts are 15 deg apart
/// and their facets' edges farther); the 64-gon lid and screw 832 and 394, and keep no pin
/// placement either way. With `pin_curved_rims` = 0 every orientation is tried. Returns, per
/// pair, a flag per sampled tilt, and how many orientations were left out.
fn sample_orientations(
    part: &Part,
    params: &PlacementParams,
    pairs: &[(u32, u32)],
) -> (Vec<Vec<bool>>, u64) {
    let tilts = params.tilts();
    // The faceted chords (`pin_curved_rims` = 0, the ablation's) stand on two points each, and
    // neighbouring chords' poses are not copies: all tried.
    let sample = params.pin_curved_rims >= 0.5;
    let near = (params.pin_duplicate_angle.to_radians() / 2.0).cos();
    let mut tried: Vec<regrasp_query::math::Quat> = Vec::new();
    let mut left_out = 0;
    let mut out = Vec::with_capacity(pairs.len());
    for &(f, k) in pairs {
        let Some(frame) = pair_frame(part, f, k) else {
            out.push(vec![false; tilts.len()]);
            continue;
        };
        let mut flags = vec![false; tilts.len()];
        if frame.dihedral >= params.pin_min_edge_angle.to_radians() {
            for (i, &tilt) in tilts
                .iter()
                .enumerate()
                .take_while(|(_, &t)| t < frame.dihedral - 1e-9)
            {
                let q = rotation_edge_down(&frame.edge, &frame.down(tilt));
                // |cos| of half the angle between the rotations.
                if sample && tried.iter().any(|p| p.coords.dot(&q.coords).abs() > near) {
                    left_out += 1;
                } else {
                    tried.push(q);
                    flags[i] = true;
                }
            }
        }
        out.push(flags);
    }
    (out, left_out)
}

/// A (facet, edge) pair's geometry: the edge on the table, the facets' normals, the dihedral.
struct PairFrame {
    a: Point3,
    b: Point3,
    edge: Vector3,
    nf: Vector3,
    towards: Vector3,
    dihedral: Real,
}

impl PairFrame {
    /// The down direction (object frame) with the facet tilted by `tilt` about the edge.
    fn down(&self, tilt: Real) -> Vector3 {
        self.nf * tilt.cos() + self.towards * tilt.sin()
    }
}

fn pair_frame(part: &Part, f: u32, k: u32) -> Option<PairFrame> {
    let facet = &part.facets[f as usize];
    let neighbour = facet.neighbours[k as usize]?;
    let nf = facet.normal;
    let ng = part.facets[neighbour as usize].normal;
    let corners = facet.corners(&part.hull);
    let (a, b) = (
        corners[k as usize],
        corners[(k as usize + 1) % corners.len()],
    );
    Some(PairFrame {
        a,
        b,
        edge: (b - a).normalize(),
        nf,
        towards: (ng - nf * ng.dot(&nf)).normalize(),
        dihedral: nf.dot(&ng).clamp(-1.0, 1.0).acos(),
    })
}

/// The hull's sharp edges (dihedral at least `blunt`, rad) as a map from a hull point to the
/// points it shares a sharp edge with.
fn sharp_edges(part: &Part, blunt: Real) -> HashMap<u32, Vec<u32>> {
    let mut adj: HashMap<u32, Vec<u32>> = HashMap::new();
    for facet in &part.facets {
        let m = facet.polygon.len();
        for k in 0..m {
            let Some(g) = facet.neighbours[k] else {
                continue;
            };
            let ng = part.facets[g as usize].normal;
            if facet.normal.dot(&ng).clamp(-1.0, 1.0).acos() < blunt {
                continue;
            }
            let (a, b) = (facet.polygon[k], facet.polygon[(k + 1) % m]);
            for (x, y) in [(a, b), (b, a)] {
                let list = adj.entry(x).or_default();
                if !list.contains(&y) {
                    list.push(y);
                }
            }
        }
    }
    adj
}

/// Whether the sharp hull edge from point `a` to point `b` is a chord of a tessellated curved
/// rim: at both of its ends another sharp edge goes on within `blunt` (rad) of its direction (a
/// 64-gon's rim turns by 5.6 deg at each corner, a box's edges meet at 90).
fn rim_chord(part: &Part, sharp: &HashMap<u32, Vec<u32>>, a: u32, b: u32, blunt: Real) -> bool {
    let p = |i: u32| part.hull.points[i as usize];
    let d = (p(b) - p(a)).normalize();
    let goes_on = |end: u32, other: u32, dir: Vector3| {
        sharp.get(&end).is_some_and(|next| {
            next.iter().any(|&c| {
                c != other && {
                    let e = (p(c) - p(end)).normalize();
                    e.dot(&dir).clamp(-1.0, 1.0).acos() < blunt
                }
            })
        })
    };
    goes_on(b, a, d) && goes_on(a, b, -d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests::part_of;
    use crate::placements::tests_support::{box_solid, stepped_cylinder};

    /// (sharp edges, of which chords of a curved rim), counting each hull edge once.
    fn chords(part: &Part) -> (usize, usize) {
        let blunt = PlacementParams::default().pin_min_edge_angle.to_radians();
        let sharp = sharp_edges(part, blunt);
        let mut n = (0, 0);
        for (&a, next) in &sharp {
            for &b in next.iter().filter(|&&b| b > a) {
                n.0 += 1;
                n.1 += rim_chord(part, &sharp, a, b, blunt) as usize;
            }
        }
        n
    }

    #[test]
    fn rims_of_a_tessellated_cylinder_are_curved_and_box_edges_are_not() {
        let b = part_of(&box_solid(0.03, 0.04, 0.05, Vector3::zeros()));
        assert_eq!(chords(&b), (12, 0));
        // A screw-like part of 24-gons: its hull's sharp edges are the shank end's rim and the
        // head top's, 24 chords each; the seams along the sides are blunt (15 deg), and so is the
        // head's bottom rim, where the hull's cone from the shank end meets the head's side at
        // atan(4 / 60) = 3.8 deg.
        let s = part_of(&stepped_cylinder(
            &[(0.004, 0.0, 0.06), (0.008, 0.06, 0.066)],
            24,
        ));
        assert_eq!(chords(&s), (48, 48));
    }
}
