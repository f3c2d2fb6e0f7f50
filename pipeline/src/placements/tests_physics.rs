//! A physics check of the placements, independent of the stage's own stability criteria: the part
//! is released at rest at its placement pose in a rigid-body simulator (rapier3d, of the parry3d
//! family; a dev-dependency only) on the table, and against the vertical cylinder of the pin for pin
//! placements, with the cell's frictions, and is judged after [`SIM_SECONDS`]: it stayed put when
//! it turned by less than [`MAX_ROTATION_DEG`] and its centre of mass moved less than
//! [`MAX_DRIFT`].
//!
//! The part is a rigid body of uniform density (aluminium) with the mass properties computed from
//! its mesh by `mesh::MassProperties`. For contact with the table it is its convex hull (on a plane
//! only the hull can touch: exact), with the pin its real mesh (parry's triangle mesh: the exact
//! geometry, no convex decomposition that would round its corners). The harness is
//! validated on controls with known answers: a box on a face stays, a box tipped past its edge
//! falls, a slab leaning on the pin stays above the ladder's friction angle and slides below it.

use crate::mesh::{MassProperties, Mesh};
use rapier3d::prelude as rp;
use regrasp_query::cell::Station;
use regrasp_query::math::{Pose, Real};

/// Simulated time after release, s.
pub const SIM_SECONDS: f32 = 2.0;
/// Time step, s: small enough for centimetre parts (the contact solver's error per step scales
/// with dt² g, 0.04 mm here).
pub const DT: f32 = 1.0 / 240.0;
/// A part that turned by at least this has moved, deg.
pub const MAX_ROTATION_DEG: f64 = 5.0;
/// A part whose centre of mass moved by at least this has moved, m.
pub const MAX_DRIFT: f64 = 0.005;
/// The parts' density, kg/m³ (aluminium); stability under gravity alone does not depend on it,
/// only the contact solver's stiffness relative to the weight does.
pub const DENSITY: f64 = 2700.0;

/// What the simulator did with a released part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settle {
    /// Rotation from the release pose to the final one, deg.
    pub rotation_deg: f64,
    /// Distance the centre of mass moved, m.
    pub drift: f64,
    /// Angle between the part's down direction (object frame) at release and at the end, deg:
    /// the rotation less any turn about the vertical.
    pub tilt_deg: f64,
    /// The part's down direction, object frame, at release and at the end.
    pub down: [regrasp_query::math::Vector3; 2],
}

impl Settle {
    /// Stayed put: turned and moved less than the limits.
    pub fn stayed(&self) -> bool {
        self.rotation_deg < MAX_ROTATION_DEG && self.drift < MAX_DRIFT
    }

    /// Stayed put on the table: tilted (turned, less any turn about the vertical, which is free
    /// for a plane placement: its yaw at the station is sampled) and moved less than the limits.
    /// A part of revolution resting on a cone, where rolling is neutral, may roll a little about
    /// the vertical through the cone's apex: its pose on the table is the same.
    pub fn stayed_on_table(&self) -> bool {
        self.tilt_deg < MAX_ROTATION_DEG && self.drift < MAX_DRIFT
    }

    /// Stayed put on the table up to rolling about `axis` (object frame), for a part of
    /// revolution: its down direction kept its angle to the axis (the resting pose of a body of
    /// revolution rolled about its axis is the same pose), and the centre of mass moved less than
    /// the limit.
    pub fn stayed_rolling_about(&self, axis: &regrasp_query::math::Vector3) -> bool {
        let polar = |d: &regrasp_query::math::Vector3| d.angle(axis).to_degrees();
        (polar(&self.down[1]) - polar(&self.down[0])).abs() < MAX_ROTATION_DEG
            && self.drift < MAX_DRIFT
    }
}

/// The supports present in the simulated cell.
#[derive(Clone, Copy, Debug)]
pub struct World<'a> {
    /// The station: its table friction always; its pin when `pin` is set.
    pub station: &'a Station,
    /// Whether the pin stands at the station origin.
    pub pin: bool,
}

/// A part in the simulated cell, stepped by [`Sim::step`].
pub struct Sim {
    bodies: rp::RigidBodySet,
    colliders: rp::ColliderSet,
    body: rp::RigidBodyHandle,
    params: rp::IntegrationParameters,
    pipeline: rp::PhysicsPipeline,
    islands: rp::IslandManager,
    broad: rp::BroadPhaseBvh,
    narrow: rp::NarrowPhase,
    joints: rp::ImpulseJointSet,
    multibody: rp::MultibodyJointSet,
    ccd: rp::CCDSolver,
}

impl Sim {
    /// The part (its mesh, object frame, and mass properties for unit density) at rest at
    /// `station_t_object` in `world`.
    pub fn new(mesh: &Mesh, mass: &MassProperties, station_t_object: &Pose, world: World) -> Sim {
        let mut bodies = rp::RigidBodySet::new();
        let mut colliders = rp::ColliderSet::new();
        // The table: a thick box whose top is z = 0.
        colliders.insert(
            rp::ColliderBuilder::cuboid(1.0, 1.0, 0.05)
                .translation(rp::vector![0.0, 0.0, -0.05])
                .friction(world.station.table_friction as f32)
                .collision_groups(TABLE)
                .build(),
        );
        if world.pin {
            let pin = &world.station.pin;
            // rapier's cylinders stand on their y axis: turn it onto z.
            let up = rp::Isometry::new(
                rp::vector![0.0, 0.0, (pin.height / 2.0) as f32],
                rp::vector![std::f32::consts::FRAC_PI_2, 0.0, 0.0],
            );
            colliders.insert(
                rp::ColliderBuilder::cylinder((pin.height / 2.0) as f32, pin.radius as f32)
                    .position(up)
                    .friction(pin.friction as f32)
                    .collision_groups(PIN)
                    .build(),
            );
        }
        let m = (mass.volume * DENSITY) as f32;
        let com = mass.centre_of_mass.cast::<f32>();
        let inertia = (mass.inertia * DENSITY).cast::<f32>();
        let body = bodies.insert(
            rp::RigidBodyBuilder::dynamic()
                .pose(station_t_object.cast::<f32>())
                .additional_mass_properties(rp::MassProperties::with_inertia_matrix(
                    com, m, inertia,
                ))
                .can_sleep(false)
                .build(),
        );
        let vertices: Vec<rp::Point<f32>> = mesh.vertices.iter().map(|p| p.cast::<f32>()).collect();
        // The part's own coefficient is huge and combined by `Min`, which takes precedence over
        // the supports' `Average`: the contact's friction is the support's, as the cell gives it.
        let part = |shape: rp::SharedShape, groups: rp::InteractionGroups| {
            rp::ColliderBuilder::new(shape)
                .density(0.0)
                .friction(1e3)
                .friction_combine_rule(rp::CoefficientCombineRule::Min)
                .restitution(0.0)
                .collision_groups(groups)
                .build()
        };
        // Against the table plane only the convex hull can touch (exact, and cheap: a triangle
        // mesh against the table tests every triangle every step); against the pin the real
        // surface.
        let hull = rp::SharedShape::convex_hull(&vertices).expect("the part spans a volume");
        colliders.insert_with_parent(part(hull, PART_HULL), body, &mut bodies);
        if world.pin {
            let surface = rp::SharedShape::trimesh(vertices, mesh.triangles.clone())
                .expect("the part's mesh is a valid triangle mesh");
            colliders.insert_with_parent(part(surface, PART_SURFACE), body, &mut bodies);
        }
        let mut params = rp::IntegrationParameters {
            dt: DT,
            // Centimetre parts: tolerances (allowed penetration, prediction distance) scale with it.
            length_unit: 0.01,
            ..Default::default()
        };
        params.num_solver_iterations = 8;
        Sim {
            bodies,
            colliders,
            body,
            params,
            pipeline: rp::PhysicsPipeline::new(),
            islands: rp::IslandManager::new(),
            broad: rp::BroadPhaseBvh::new(),
            narrow: rp::NarrowPhase::new(),
            joints: rp::ImpulseJointSet::new(),
            multibody: rp::MultibodyJointSet::new(),
            ccd: rp::CCDSolver::new(),
        }
    }

    /// One step of [`DT`] under gravity.
    pub fn step(&mut self) {
        self.pipeline.step(
            &rp::vector![0.0, 0.0, -9.81],
            &self.params,
            &mut self.islands,
            &mut self.broad,
            &mut self.narrow,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.joints,
            &mut self.multibody,
            &mut self.ccd,
            &(),
            &(),
        );
    }

    /// The part's pose now.
    pub fn pose(&self) -> Pose {
        self.bodies[self.body].position().cast::<Real>()
    }
}

/// Releases the part (its mesh, object frame, and mass properties for unit density) at rest at
/// `station_t_object` and simulates [`SIM_SECONDS`].
pub fn settle(mesh: &Mesh, mass: &MassProperties, station_t_object: &Pose, world: World) -> Settle {
    let mut sim = Sim::new(mesh, mass, station_t_object, world);
    let start_com = station_t_object * mass.centre_of_mass;
    let steps = (SIM_SECONDS / DT).round() as usize;
    let judge = |sim: &Sim| {
        let end = sim.pose();
        let down = |p: &Pose| p.rotation.inverse() * -regrasp_query::math::Vector3::z();
        Settle {
            rotation_deg: end
                .rotation
                .angle_to(&station_t_object.rotation)
                .to_degrees(),
            drift: (end * mass.centre_of_mass - start_com).norm(),
            tilt_deg: down(&end).angle(&down(station_t_object)).to_degrees(),
            down: [down(station_t_object), down(&end)],
        }
    };
    for step in 0..steps {
        // Judged every 0.1 s: a part that has moved past the limits has not stayed put (it
        // would not come back to its pose): stop there.
        if step % 24 == 0 && !judge(&sim).stayed() {
            break;
        }
        sim.step();
    }
    judge(&sim)
}

/// [`settle`] of a solid at a pose on the station's table against its pin.
pub fn settle_on_the_pin(solid: &crate::mesh::Validated, pose: &Pose, station: &Station) -> Settle {
    settle(&solid.mesh, &solid.mass, pose, World { station, pin: true })
}

/// The height of the mesh's lowest vertex once turned by `rotation`.
pub fn lowest_z(mesh: &Mesh, rotation: &regrasp_query::math::Quat) -> Real {
    mesh.vertices
        .iter()
        .map(|p| (rotation * p.coords).z)
        .fold(Real::INFINITY, Real::min)
}

/// Releases the part turned by `rotation` just above the table (its lowest vertex 0.5 mm up, at
/// rest) and lets it come to rest. First heavily damped, so that it pivots down into the nearest
/// resting pose nearly quasi-statically (a round part does not roll or spin like a coin for
/// seconds; damping changes which pose a release ends in, not whether a pose holds), until it
/// creeps by less than 0.05 deg and 0.05 mm in 0.25 s (at most `max_seconds`); then stopped and
/// released undamped for 1.5 s, where a creeping part falls into its pose. Returns the final pose
/// (whether the simulator keeps it is [`settle`]'s to say).
pub fn drop_to_rest(
    mesh: &Mesh,
    mass: &MassProperties,
    rotation: &regrasp_query::math::Quat,
    station: &Station,
    max_seconds: f32,
) -> Pose {
    let lowest = lowest_z(mesh, rotation);
    let pose = Pose::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, 0.0005 - lowest),
        *rotation,
    );
    let mut sim = Sim::new(
        mesh,
        mass,
        &pose,
        World {
            station,
            pin: false,
        },
    );
    let b = &mut sim.bodies[sim.body];
    b.set_linear_damping(5.0);
    b.set_angular_damping(10.0);
    let still = |a: &Pose, b: &Pose| {
        a.rotation.angle_to(&b.rotation).to_degrees() < 0.05
            && (a * mass.centre_of_mass - b * mass.centre_of_mass).norm() < 0.00005
    };
    let mut before = sim.pose();
    for step in 1..=(max_seconds / DT).round() as usize {
        sim.step();
        if step % 60 == 0 {
            let now = sim.pose();
            if step >= 240 && still(&now, &before) {
                break;
            }
            before = now;
        }
    }
    let b = &mut sim.bodies[sim.body];
    b.set_linear_damping(0.0);
    b.set_angular_damping(0.0);
    b.set_linvel(rp::vector![0.0, 0.0, 0.0], true);
    b.set_angvel(rp::vector![0.0, 0.0, 0.0], true);
    for _ in 0..360 {
        sim.step();
    }
    sim.pose()
}

/// Collision groups: the table meets the part's hull, the pin its surface.
const TABLE: rp::InteractionGroups =
    rp::InteractionGroups::new(rp::Group::GROUP_1, rp::Group::GROUP_3);
const PIN: rp::InteractionGroups =
    rp::InteractionGroups::new(rp::Group::GROUP_2, rp::Group::GROUP_4);
const PART_HULL: rp::InteractionGroups =
    rp::InteractionGroups::new(rp::Group::GROUP_3, rp::Group::GROUP_1);
const PART_SURFACE: rp::InteractionGroups =
    rp::InteractionGroups::new(rp::Group::GROUP_4, rp::Group::GROUP_2);

#[cfg(test)]
mod controls {
    use super::*;
    use crate::placements::tests_support::{box_solid, default_cell};
    use regrasp_query::math::{Quat, Vector3};

    /// The part turned by `rotation`, then lifted so its lowest vertex is on the table.
    fn on_table(v: &crate::mesh::Validated, rotation: Quat) -> Pose {
        let lowest = lowest_z(&v.mesh, &rotation);
        Pose::from_parts(nalgebra::Translation3::new(0.1, 0.1, -lowest), rotation)
    }

    #[test]
    fn a_box_on_a_face_stays_and_a_box_tipped_past_its_edge_falls() {
        let cell = default_cell();
        let world = World {
            station: &cell.station,
            pin: false,
        };
        // 2 x 2 x 6 cm, standing on its 2 x 2 face.
        let tall = box_solid(0.02, 0.02, 0.06, Vector3::zeros());
        let up = settle(
            &tall.mesh,
            &tall.mass,
            &on_table(&tall, Quat::identity()),
            world,
        );
        assert!(up.stayed(), "upright box: {up:?}");
        // Lying on its side.
        let side = Quat::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
        let lying = settle(&tall.mesh, &tall.mass, &on_table(&tall, side), world);
        assert!(lying.stayed(), "lying box: {lying:?}");
        // Tipped 25 deg onto its edge: past atan(1/3) = 18.4 deg, the centre of mass is beyond
        // the edge and it falls over; tipped 12 deg it falls back onto its face (also a move).
        for deg in [25.0f64, 12.0] {
            let q = Quat::from_axis_angle(&Vector3::x_axis(), deg.to_radians());
            let s = settle(&tall.mesh, &tall.mass, &on_table(&tall, q), world);
            assert!(!s.stayed(), "tipped {deg} deg: {s:?}");
        }
    }

    /// The simulator's limit on many-sided faces, which is why the screw standing on its shank's
    /// end is listed as an open failure of the physics check: upright prisms 142 mm tall whose
    /// end has an 8 mm inradius (the screw's shank, and its stand's margin of 0.113 at the
    /// screw's centre-of-mass height of 71 mm; any rigid prism with its centre of mass above the
    /// middle of a flat end stays put). A square prism stays; the same prism with 64 sides (the
    /// screw's tessellation) creeps over and falls within 2 s, because the contact manifold keeps
    /// few of the polygon's points. If this starts to fail, the simulator has improved: drop the
    /// screw from `KNOWN` in the objects' physics check.
    #[test]
    fn a_64_sided_prism_falls_in_the_simulator_where_a_square_one_of_the_same_margin_stays() {
        use crate::assets::shapes::revolve::{revolve, Ring};
        let cell = default_cell();
        let world = World {
            station: &cell.station,
            pin: false,
        };
        let prism = |sides: usize, circumradius: Real| {
            let ring = |z| Ring {
                sides,
                circumradius,
                z,
            };
            crate::mesh::validate(revolve(&[ring(0.0), ring(0.142)])).expect("a prism")
        };
        let square = prism(4, 0.008 * std::f64::consts::SQRT_2);
        let round = prism(64, 0.008);
        for v in [&square, &round] {
            assert!((v.mass.centre_of_mass.z - 0.071).abs() < 1e-9);
        }
        let s = settle(
            &square.mesh,
            &square.mass,
            &on_table(&square, Quat::identity()),
            world,
        );
        assert!(s.stayed_on_table(), "square prism: {s:?}");
        let r = settle(
            &round.mesh,
            &round.mass,
            &on_table(&round, Quat::identity()),
            world,
        );
        assert!(!r.stayed_on_table(), "64-sided prism: {r:?}");
    }

    /// A slab (a ladder) standing on its lower edge and leaning with its upper edge on the pin.
    /// Statics of the ladder with floor friction mu1 and wall friction mu2 (the pin's side, whose
    /// normal at the contact is horizontal): it holds when tan(a) >= (1 - mu1 mu2) / (2 mu1), a
    /// the slab's angle from the table; 38.7 deg for the cell's 0.5 and 0.4.
    fn lean_on_pin(deg: f64) -> Settle {
        let cell = default_cell();
        let (l, t, w) = (0.07, 0.004, 0.04);
        let slab = box_solid(w, t, l, Vector3::zeros());
        // Lean towards -y: turn about x by (90 - deg), top towards -y.
        let q = Quat::from_axis_angle(&Vector3::x_axis(), (90.0 - deg).to_radians());
        let mut pose = on_table(&slab, q);
        // Slide along y so the vertex farthest towards -y touches the pin placed at the origin.
        let posed: Vec<_> = slab.mesh.vertices.iter().map(|p| pose * p).collect();
        let front = posed.iter().map(|p| p.y).fold(Real::INFINITY, Real::min);
        pose.translation.vector.x -= (pose * slab.mass.centre_of_mass).x;
        pose.translation.vector.y += -front + cell.station.pin.radius;
        let top = posed
            .iter()
            .map(|p| p.z)
            .fold(Real::NEG_INFINITY, Real::max);
        assert!(
            top < cell.station.pin.height,
            "the slab's top edge is below the pin top"
        );
        settle_on_the_pin(&slab, &pose, &cell.station)
    }

    #[test]
    fn a_slab_on_the_pin_stays_above_the_friction_angle_and_slides_below_it() {
        for deg in [44.0, 55.0, 65.0] {
            let s = lean_on_pin(deg);
            assert!(s.stayed(), "{deg} deg: {s:?}");
        }
        for deg in [25.0, 30.0, 34.0] {
            let s = lean_on_pin(deg);
            assert!(!s.stayed(), "{deg} deg: {s:?}");
        }
    }
}

/// The geometry of every measured pin fall, built by hand: a slab standing on its long bottom
/// edge, tipped past it, with the pin against its vertical side face (at right angles to the
/// edge). Static equilibrium over the friction pyramids holds (table friction along the edge
/// against the pin's push, pin friction holding the slab up), the tipping block is 0, there is
/// no equilibrium with the pin frictionless, and in the simulator the slab falls.
#[cfg(test)]
mod falling_geometry {
    use super::*;
    use crate::placements::pin::equilibrium::{equilibrium_forces, Contact};
    use crate::placements::pin::tipping::tip_block;
    use crate::placements::tests_support::{box_solid, default_cell};
    use regrasp_query::math::{Point3, Quat, Vector3};

    #[test]
    fn a_slab_with_the_pin_on_its_side_face_balances_but_falls() {
        let cell = default_cell();
        let (r, mu_t, mu_p) = (
            cell.station.pin.radius,
            cell.station.table_friction,
            cell.station.pin.friction,
        );
        // 4 cm along x (the standing edge), 1 cm thick, 6 cm tall; tipped 15 deg about x towards
        // +y, past atan(1 / 6) = 9.5 deg, so the centre of mass is 2.9 mm beyond the edge.
        let slab = box_solid(0.04, 0.01, 0.06, Vector3::zeros());
        let q = Quat::from_axis_angle(&Vector3::x_axis(), -15f64.to_radians());
        let lowest = lowest_z(&slab.mesh, &q);
        let mut pose = Pose::from_parts(nalgebra::Translation3::new(0.0, 0.0, -lowest), q);
        let com0 = pose * slab.mass.centre_of_mass;
        // The pin on the +x side: the face x = 0.02 at x = -r, the pin axis at the centre of
        // mass's y.
        pose.translation.vector.x -= 0.02 + r;
        pose.translation.vector.y -= com0.y;
        let com = pose * slab.mass.centre_of_mass;
        let posed: Vec<Point3> = slab.mesh.vertices.iter().map(|p| pose * p).collect();
        let feet: Vec<Point3> = posed.iter().filter(|p| p.z < 1e-9).copied().collect();
        assert_eq!(feet.len(), 2, "stands on an edge");
        assert!(
            com.y > feet[0].y + 0.002,
            "the centre of mass is beyond the edge"
        );
        // Where the vertical line x = -r, y = 0 meets the side face: its z range.
        let face: Vec<&Point3> = posed.iter().filter(|p| (p.x + r).abs() < 1e-9).collect();
        assert_eq!(face.len(), 4);
        let mut zs = Vec::new();
        for (i, a) in face.iter().enumerate() {
            for b in &face[i + 1..] {
                if (a.y - b.y).abs() > 1e-12 && a.y.min(b.y) <= 0.0 && a.y.max(b.y) >= 0.0 {
                    let t = -a.y / (b.y - a.y);
                    zs.push(a.z + t * (b.z - a.z));
                }
            }
        }
        let (z0, z1) = (
            zs.iter().cloned().fold(Real::INFINITY, Real::min),
            zs.iter().cloned().fold(Real::NEG_INFINITY, Real::max),
        );
        let along = (feet[1] - feet[0]).normalize();
        let mut contacts: Vec<Contact> = feet
            .iter()
            .map(|&p| Contact {
                point: p,
                normal: Vector3::z(),
                tangent: along,
                friction: mu_t,
            })
            .collect();
        for z in [z0.max(0.0), z1.min(cell.station.pin.height - 0.002)] {
            contacts.push(Contact {
                point: Point3::new(-r, 0.0, z),
                normal: -Vector3::x(),
                tangent: Vector3::z(),
                friction: mu_p,
            });
        }
        let size = 0.073;
        assert!(
            equilibrium_forces(&contacts, &com, size, 8, 1.5).is_some(),
            "equilibrium holds"
        );
        let pushes: Vec<(Point3, Vector3)> =
            contacts[2..].iter().map(|c| (c.point, c.normal)).collect();
        let block = tip_block(&feet[0], &along, &com, &pushes);
        assert!(
            block.abs() < 1e-12,
            "the pin's push is along the edge: {block}"
        );
        let mut frictionless = contacts.clone();
        for c in &mut frictionless[2..] {
            c.friction = 0.0;
        }
        assert!(equilibrium_forces(&frictionless, &com, size, 8, 1.5).is_none());
        let s = settle_on_the_pin(&slab, &pose, &cell.station);
        assert!(!s.stayed(), "released, it falls: {s:?}");
    }
}
