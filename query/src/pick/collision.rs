//! Collisions of the arm and the gripper at one configuration.

use super::bounds::Aabb;
use super::checker::{Link, PickChecker};
use super::{Collision, Scene};
use crate::collide::capsule_obb;
use crate::kinematics::ChainPoints;
use crate::math::Pose;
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
            return Capsule { a, b, radius: self.radius };
        }
        let step = d * (self.extend / len);
        Capsule { a: a - step, b: b + step, radius: self.radius }
    }
}

impl PickChecker {
    /// The first contact of the arm at joints `q` (rad) and of the gripper at jaw width
    /// `jaw_width` (m) with the table, the scene's obstacles or the part, with the clearances of
    /// [`PickChecker::params`]; `None` when the configuration is free.
    ///
    /// Order: link by link (table, obstacles, part), then the gripper's boxes (palm, fingers,
    /// pads; table, obstacles). Gripper against part is not tested (the grasp stage did that).
    pub fn collision_at(&self, scene: &Scene, q: &[f64; 6], jaw_width: f64, part: PartBox<'_>) -> Option<Collision> {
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
        let hit = |part: &Arc<str>, obstacle: &Arc<str>| Some(Collision { part: part.clone(), obstacle: obstacle.clone() });
        let chain = self.arm.chain_points(q);
        for link in &self.links {
            let cap = link.capsule(&chain);
            if !link.on_base && scene.table.intersects_capsule(&cap, p.link_clearance) {
                return hit(&link.name, &self.table_name);
            }
            let bounds = Aabb::of_capsule(&cap);
            for o in &scene.obstacles {
                if bounds.overlaps(&o.bounds, p.link_clearance) && o.shape.hits_capsule(&cap, p.link_clearance) {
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
