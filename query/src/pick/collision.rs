//! Collisions of the arm and the gripper at one configuration.

use super::checker::{Link, PickChecker};
use super::{Collision, Scene};
use crate::collide::aabb::Aabb;
use crate::collide::capsule_obb;
use crate::kinematics::ChainPoints;
use crate::math::{Point3, Pose, Vector3};
use crate::shapes::{Capsule, Obb};
use std::sync::Arc;

/// The part being picked, as a box in the world frame, and how it relates to the gripper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PartBox<'a> {
    /// No part (only the scene is tested).
    None,
    /// The part rests in the scene (approach, grasp): every link is tested against it.
    Resting(&'a Obb),
    /// The part moves with the gripper (lift): the links rigid with the flange keep the relative
    /// pose they had at the grasp, so only the other links are tested.
    Carried(&'a Obb),
}

impl Link {
    /// The link's capsule at `chain`, lengthened by `extend` at both ends (as
    /// `ChainPoints::capsule`, without the name lookup).
    fn capsule(&self, chain: &ChainPoints) -> Capsule {
        let (a, b) = (chain.get(self.from), chain.get(self.to));
        let d = b - a;
        let len = d.norm();
        if len <= 0.0 || self.extend == 0.0 {
            return Capsule {
                a,
                b,
                radius: self.radius,
            };
        }
        let step = d * (self.extend / len);
        Capsule {
            a: a - step,
            b: b + step,
            radius: self.radius,
        }
    }
}

impl PickChecker {
    /// The chain points of `q` when its flange pose is known: the wrist centre and the flange
    /// from the pose, the shoulder and the elbow from θ1 and θ2 (as `Arm::chain_points`, which
    /// runs the whole FK again).
    pub(super) fn chain_at(&self, q: &[f64; 6], world_t_flange: &Pose) -> ChainPoints {
        let t = self.arm.to_opw(q);
        let p = self.arm.opw();
        let (s1, c1) = t[0].sin_cos();
        let (s2, c2) = t[1].sin_cos();
        let turn = |x: f64, z: f64| Point3::new(x * c1, x * s1, z);
        let flange: Point3 = world_t_flange.translation.vector.into();
        let approach = world_t_flange.rotation * Vector3::z();
        ChainPoints {
            base: Point3::origin(),
            shoulder_base: Point3::new(0.0, 0.0, p.c1),
            shoulder: turn(p.a1, p.c1),
            elbow: turn(p.a1 + p.c2 * s2, p.c1 + p.c2 * c2),
            wrist: flange - approach * p.c4,
            flange,
        }
    }

    /// The first contact of the arm at joints `q` (rad) and of the gripper at jaw width
    /// `jaw_width` (m) with the table, the scene's obstacles or the part, with the clearances of
    /// [`PickChecker::params`]; `None` when the configuration is free.
    ///
    /// Order: link by link (table, obstacles, part), then the gripper's boxes (palm, fingers,
    /// pads; table, obstacles). Gripper against part is not tested (the grasp stage did that).
    pub fn collision_at(
        &self,
        scene: &Scene,
        q: &[f64; 6],
        jaw_width: f64,
        part: PartBox<'_>,
    ) -> Option<Collision> {
        let tcp = self.arm.fk(q) * self.flange_t_tcp;
        self.collision_at_tcp(scene, q, &tcp, &self.gripper.boxes(jaw_width), part)
    }

    /// [`PickChecker::collision_at`] with the TCP pose (`fk(q) * flange_T_tcp`) and the gripper's
    /// boxes (TCP frame) already known.
    pub(super) fn collision_at_tcp(
        &self,
        scene: &Scene,
        q: &[f64; 6],
        world_t_tcp: &Pose,
        boxes: &[Obb; 5],
        part: PartBox<'_>,
    ) -> Option<Collision> {
        let p = &self.params;
        let hit = |part: &Arc<str>, obstacle: &Arc<str>| {
            Some(Collision {
                part: part.clone(),
                obstacle: obstacle.clone(),
            })
        };
        let chain = self.chain_at(q, &(world_t_tcp * self.tcp_t_flange));
        for link in &self.links {
            let cap = link.capsule(&chain);
            if !link.on_base && scene.table.intersects_capsule(&cap, p.link_clearance) {
                return hit(&link.name, &self.table_name);
            }
            let bounds = Aabb::of_capsule(&cap);
            for o in &scene.obstacles {
                if bounds.overlaps(&o.bounds, p.link_clearance)
                    && o.shape.hits_capsule(&cap, p.link_clearance)
                {
                    return hit(&link.name, &o.name);
                }
            }
            let part_box = match part {
                PartBox::Resting(b) => Some(b),
                PartBox::Carried(b) if !link.on_flange => Some(b),
                _ => None,
            };
            if part_box.is_some_and(|b| capsule_obb::intersects(&cap, b, p.link_clearance)) {
                return hit(&link.name, &self.part_name);
            }
        }
        for (b, name) in boxes.iter().zip(&self.gripper_names) {
            let w = b.transformed(world_t_tcp);
            if scene.table.intersects_obb(&w, p.gripper_table_clearance) {
                return hit(name, &self.table_name);
            }
            if scene.obstacles.is_empty() {
                continue;
            }
            let bounds = Aabb::of_obb(&w);
            for o in &scene.obstacles {
                let m = p.gripper_obstacle_clearance;
                if bounds.overlaps(&o.bounds, m) && o.shape.hits_obb(&w, m) {
                    return hit(name, &o.name);
                }
            }
        }
        None
    }
}

/// What a transit configuration carries and passes, and which contacts it is allowed (see
/// [`PickChecker::transit_collision`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitBodies<'a> {
    /// The gripper's jaw width, m.
    pub jaw_width: f64,
    /// The carried part's box in the TCP frame (`tcp_T_object * part_box`), or `None` for an
    /// empty hand.
    pub held: Option<&'a Obb>,
    /// The part's box where it rests in the world (empty hand), or `None`.
    pub resting: Option<&'a Obb>,
    /// Skip the gripper against the resting part: on the exit line of an approach pose, where
    /// the grasp stage proved the open hand clear of the part's mesh along the approach axis
    /// (the box is only a loose model of it there).
    pub skip_gripper_resting: bool,
    /// Skip the carried part against the support's fixtures: on the exit line of a lift pose,
    /// the vertical line along which the pin or the fixed gripper releases the part.
    pub skip_held_fixtures: bool,
    /// Skip the carried part against the table: on the lift from the grasp pose, where the part
    /// rests on the table at the start.
    pub skip_held_table: bool,
}

impl PickChecker {
    /// The first contact of one transit configuration `q` (see
    /// [`PickChecker::transit_clearance`]), or `None` when it is free.
    pub fn transit_collision(
        &self,
        scene: &Scene,
        q: &[f64; 6],
        bodies: &TransitBodies<'_>,
    ) -> Option<Collision> {
        self.transit_clearance(scene, q, bodies, 0.0).err()
    }

    /// How far one transit configuration `q` is from violating a clearance, m, as a lower bound
    /// capped at `cap` (so a motion on which no point travels farther stays clear), or its
    /// first contact. Tested, with the clearances of [`PickChecker::params`]:
    /// - the arm's link capsules against the table (not the links on the base), the scene's
    ///   obstacles and the part (resting; or carried, the links rigid with the flange excepted);
    /// - the gripper's boxes against the table and the obstacles (as at a pick), and against the
    ///   resting part's box (no clearance);
    /// - the carried part's box against the table (`gripper_table_clearance`) and every obstacle
    ///   of the scene, the support's fixtures included (no clearance).
    ///
    /// Distances to the table are exact; to a box, capsule or cylinder the bound is `cap` when
    /// the pair is clear at `cap` beyond its clearance (`2 cap` for a link against the carried
    /// part, which both move), else 0 (clear, but near).
    pub fn transit_clearance(
        &self,
        scene: &Scene,
        q: &[f64; 6],
        bodies: &TransitBodies<'_>,
        cap: f64,
    ) -> Result<f64, Collision> {
        let tcp = self.arm.fk(q) * self.flange_t_tcp;
        let boxes = self.gripper.boxes(bodies.jaw_width);
        let held = bodies.held.map(|b| b.transformed(&tcp));
        let p = &self.params;
        let hit = |part: &Arc<str>, obstacle: &Arc<str>| Collision {
            part: part.clone(),
            obstacle: obstacle.clone(),
        };
        let mut least = cap;
        // One pair: `hits(margin)` says whether the pair comes within `margin`. `both` when both
        // bodies move (a link and the carried part): they may close in twice as fast.
        let mut pair = |hits: &dyn Fn(f64) -> bool, clearance: f64, both: bool| -> bool {
            let reach = if both { 2.0 * cap } else { cap };
            if cap > 0.0 && !hits(clearance + reach) {
                return true;
            }
            if hits(clearance) {
                return false;
            }
            least = 0.0;
            true
        };
        let chain = self.chain_at(q, &(tcp * self.tcp_t_flange));
        let mut table_least = f64::INFINITY;
        for link in &self.links {
            let cap_ = link.capsule(&chain);
            if !link.on_base {
                let d = scene.table.capsule_signed_distance(&cap_) - p.link_clearance;
                if d <= 0.0 {
                    return Err(hit(&link.name, &self.table_name));
                }
                table_least = table_least.min(d);
            }
            let bounds = Aabb::of_capsule(&cap_);
            for o in &scene.obstacles {
                let near = |m: f64| bounds.overlaps(&o.bounds, m) && o.shape.hits_capsule(&cap_, m);
                if !pair(&near, p.link_clearance, false) {
                    return Err(hit(&link.name, &o.name));
                }
            }
            let part_box = match (&held, bodies.resting) {
                (Some(h), _) if !link.on_flange => Some(h),
                (None, Some(r)) => Some(r),
                _ => None,
            };
            if let Some(b) = part_box {
                let near = |m: f64| capsule_obb::intersects(&cap_, b, m);
                if !pair(&near, p.link_clearance, held.is_some()) {
                    return Err(hit(&link.name, &self.part_name));
                }
            }
        }
        for (b, name) in boxes.iter().zip(&self.gripper_names) {
            let w = b.transformed(&tcp);
            let d = scene.table.obb_signed_distance(&w) - p.gripper_table_clearance;
            if d <= 0.0 {
                return Err(hit(name, &self.table_name));
            }
            table_least = table_least.min(d);
            let bounds = Aabb::of_obb(&w);
            for o in &scene.obstacles {
                let near = |m: f64| bounds.overlaps(&o.bounds, m) && o.shape.hits_obb(&w, m);
                if !pair(&near, p.gripper_obstacle_clearance, false) {
                    return Err(hit(name, &o.name));
                }
            }
            if let (Some(r), false) = (bodies.resting, bodies.skip_gripper_resting) {
                let near = |m: f64| crate::collide::obb_obb::intersects(&w, r, m);
                if !pair(&near, 0.0, false) {
                    return Err(hit(name, &self.part_name));
                }
            }
        }
        if let Some(h) = &held {
            if !bodies.skip_held_table {
                let d = scene.table.obb_signed_distance(h) - p.gripper_table_clearance;
                if d <= 0.0 {
                    return Err(hit(&self.part_name, &self.table_name));
                }
                table_least = table_least.min(d);
            }
            let bounds = Aabb::of_obb(h);
            for o in &scene.obstacles {
                if !o.blocks_part && bodies.skip_held_fixtures {
                    continue;
                }
                let near = |m: f64| bounds.overlaps(&o.bounds, m) && o.shape.hits_obb(h, m);
                if !pair(&near, 0.0, false) {
                    return Err(hit(&self.part_name, &o.name));
                }
            }
        }
        Ok(least.min(table_least))
    }
}
