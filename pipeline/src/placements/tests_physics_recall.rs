//! Recall of the plane placements against an enumeration that does not use the stage: the part
//! is released in the simulator of [`super::tests_physics`] from many seeded orientations, the
//! poses it ends in are released again at rest (kept when they stay put on the table, [`Settle::stayed_on_table`], or on a
//! cone of a part of revolution roll about its axis in place, [`Settle::stayed_rolling_about`]), and the kept
//! ones are grouped by the part's down direction. Every such resting pose must be a plane
//! placement, the rolled copy of one, or a facet the stage rejects for a reason the simulator
//! cannot see (a margin below the threshold, or rolling away on a round side): a pose the
//! simulator holds that the stage calls outside, or that rests on no hull facet, fails the test.

use super::tests_physics::*;
use super::tests_physics_objects::objects::object_in;
use crate::placements::tests_support::{default_cell, Rng};
use crate::placements::{plane_outcomes, smooth, FacetOutcome, Part, PlacementParams};
use rayon::prelude::*;
use regrasp_query::math::{Quat, Real, Vector3};

/// Drops per part.
const DROPS: usize = 96;
/// Resting poses whose down directions are closer than this are one, deg.
const SAME_POSE_DEG: Real = 3.0;

/// A uniformly distributed rotation (Shoemake's method).
fn random_rotation(rng: &mut Rng) -> Quat {
    let (u1, u2, u3) = (
        rng.uniform(0.0, 1.0),
        rng.uniform(0.0, 1.0),
        rng.uniform(0.0, 1.0),
    );
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Quat::from_quaternion(nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ))
}

#[test]
fn every_resting_pose_the_simulator_keeps_is_placed_or_rejected_with_a_reason() {
    let cell = default_cell();
    let params = PlacementParams::default();
    let mut report = Vec::new();
    let mut failures = Vec::new();
    let mut lid_tilted_kept = 0;
    for (manifest, name) in super::tests_physics_objects::objects::all_parts() {
        let v = object_in(manifest, &name);
        let part = Part::new(&v.mesh, &v.mass, &params).unwrap();
        let (placed, outcomes, _) = plane_outcomes(&part, &params);
        let mut rng = Rng::new(0x5eed ^ name.len() as u64);
        let rotations: Vec<Quat> = (0..DROPS).map(|_| random_rotation(&mut rng)).collect();
        // Down directions, object frame, of the drops that came to rest and stay put.
        // A part of revolution resting on one of its cones may roll about its axis (neutral):
        // the axes of the hull's rings, and whether a down direction is on one.
        let rings = smooth::rings(&part, params.plane_curved_angle.to_radians());
        let nearest = |d: &Vector3| {
            part.facets
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.normal.dot(d).total_cmp(&b.1.normal.dot(d)))
                .map(|(f, _)| f)
                .unwrap()
        };
        let rests: Vec<Option<Vector3>> = rotations
            .par_iter()
            .map(|q| {
                let pose = drop_to_rest(&v.mesh, &v.mass, q, &cell.station, 4.0);
                let s = settle(
                    &v.mesh,
                    &v.mass,
                    &pose,
                    World {
                        station: &cell.station,
                        pin: false,
                    },
                );
                let f = nearest(&s.down[0]) as u32;
                let stays = match rings.iter().find(|r| r.members.contains(&f)) {
                    Some(r) => s.stayed_rolling_about(&r.axis),
                    None => s.stayed_on_table(),
                };
                stays.then_some(s.down[0])
            })
            .collect();
        let mut poses: Vec<(Vector3, usize)> = Vec::new();
        for d in rests.iter().flatten() {
            match poses
                .iter_mut()
                .find(|(e, _)| e.dot(d) > SAME_POSE_DEG.to_radians().cos())
            {
                Some(p) => p.1 += 1,
                None => poses.push((*d, 1)),
            }
        }
        let mut line = format!(
            "{name}: {} plane placements; {} of {DROPS} drops rest and stay, in {} poses:",
            placed.len(),
            rests.iter().flatten().count(),
            poses.len()
        );
        for (d, count) in &poses {
            let (f, facet) = part
                .facets
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.normal.dot(d).total_cmp(&b.1.normal.dot(d)))
                .unwrap();
            let off = facet.normal.dot(d).clamp(-1.0, 1.0).acos().to_degrees();
            let tilt = (-facet.normal.z).clamp(-1.0, 1.0).acos().to_degrees();
            let o = outcomes[f];
            line += &format!("\n    {count} x facet {f} ({off:.1} deg off its normal, {tilt:.0} deg from the base's): {o:?}");
            let ok = off < SAME_POSE_DEG
                && matches!(
                    o,
                    FacetOutcome::Kept(_)
                        | FacetOutcome::RollCopy { .. }
                        | FacetOutcome::Margin
                        | FacetOutcome::RollsAway
                );
            if !ok {
                failures.push(format!("{name}: facet {f}, {off:.1} deg off, {o:?}"));
            }
            // The lid tilted onto its knob's edge and its rim (the cone between them).
            if name == "1t1p" && (20.0..35.0).contains(&(180.0 - tilt)) {
                lid_tilted_kept +=
                    matches!(o, FacetOutcome::Kept(_) | FacetOutcome::RollCopy { .. }) as usize;
            }
        }
        report.push(line);
    }
    let report = report.join("\n");
    eprintln!("{report}");
    assert!(
        failures.is_empty(),
        "resting poses the stage misses: {failures:?}\n{report}"
    );
    assert!(
        lid_tilted_kept > 0,
        "the lid tilted onto its knob and rim is found and placed:\n{report}"
    );
}
