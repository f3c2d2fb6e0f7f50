//! The static obstacles of a pick: the table, the cell's obstacles and the geometry of the
//! support in use.

use crate::cell::{Cell, GRIPPER_PARTS};
use crate::collide::aabb::Aabb;
use crate::collide::{
    capsule_capsule, capsule_obb, halfspace::HalfSpace, obb_cylinder::obb_cylinder, obb_obb,
};
use crate::math::{Real, Vector3};
use crate::shapes::{Capsule, Obb, VerticalCylinder};
use crate::support::Support;
use std::sync::Arc;

/// The geometry of an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// An oriented box.
    Obb(Obb),
    /// A capsule.
    Capsule(Capsule),
    /// A vertical cylinder.
    Cylinder(VerticalCylinder),
}

impl Shape {
    /// Whether the capsule `c` comes within `margin` (m) of this shape.
    ///
    /// Exact for boxes and capsules. A cylinder is tested as its capsule hull intersected with its
    /// z slab: never "free" when the capsule meets the cylinder; it may report contact near the
    /// rims, up to one radius above the top (or below the bottom) face. (Arm links rarely come
    /// near the pin; the gripper's boxes, which do, are tested exactly.)
    pub fn hits_capsule(&self, c: &Capsule, margin: Real) -> bool {
        match self {
            Shape::Obb(b) => capsule_obb::intersects(c, b, margin),
            Shape::Capsule(k) => capsule_capsule::intersects(c, k, margin),
            Shape::Cylinder(y) => {
                y.slab_meets(c.min_z(), c.a.z.max(c.b.z) + c.radius, margin)
                    && capsule_capsule::intersects(c, &y.hull(), margin)
            }
        }
    }

    /// Whether the box `b` comes within `margin` (m) of this shape: box–box as
    /// `obb_obb::intersects`, box–capsule exact, box–cylinder exact at margin 0 (with a margin the
    /// grown cylinder is tested, see `obb_cylinder`).
    pub fn hits_obb(&self, b: &Obb, margin: Real) -> bool {
        match self {
            Shape::Obb(o) => obb_obb::intersects(b, o, margin),
            Shape::Capsule(k) => capsule_obb::intersects(k, b, margin),
            Shape::Cylinder(y) => obb_cylinder(b, y, margin),
        }
    }

    fn bounds(&self) -> Aabb {
        match self {
            Shape::Obb(b) => Aabb::of_obb(b),
            Shape::Capsule(c) => Aabb::of_capsule(c),
            Shape::Cylinder(y) => {
                let r = Vector3::new(y.radius, y.radius, 0.0);
                let [x, yy] = y.centre;
                Aabb {
                    min: Vector3::new(x, yy, y.bottom) - r,
                    max: Vector3::new(x, yy, y.top) + r,
                }
            }
        }
    }

    fn is_valid(&self) -> bool {
        let finite = |v: &Vector3| v.iter().all(|x| x.is_finite());
        match self {
            Shape::Obb(b) => {
                finite(&b.pose.translation.vector)
                    && b.pose.rotation.coords.iter().all(|x| x.is_finite())
                    && finite(&b.half)
                    && b.half.iter().all(|h| *h >= 0.0)
            }
            Shape::Capsule(c) => {
                finite(&c.a.coords)
                    && finite(&c.b.coords)
                    && c.radius.is_finite()
                    && c.radius >= 0.0
            }
            Shape::Cylinder(y) => {
                y.centre
                    .iter()
                    .chain([&y.bottom, &y.top, &y.radius])
                    .all(|v| v.is_finite())
                    && y.radius >= 0.0
                    && y.bottom <= y.top
            }
        }
    }
}

/// A named obstacle with its bounding box (for the cheap rejection).
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// The name used in infeasibility reasons (`pin`, `mount`, `fixed-pad+`, a cell obstacle's
    /// name, ...).
    pub name: Arc<str>,
    /// The geometry, world frame.
    pub shape: Shape,
    /// Whether the part being picked, resting or carried, must clear it too: true for the cell's
    /// obstacles, false for a support's fixtures (the part stands against the pin or in the fixed
    /// gripper's jaws by design).
    pub blocks_part: bool,
    pub(super) bounds: Aabb,
}

/// A bad scene description.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The fixed-gripper support needs the jaw width of the grasp that holds the part.
    #[error("the gripper support needs the fixed gripper's jaw width")]
    MissingJawWidth,
    /// The fixed gripper's jaw width is outside its stroke.
    #[error("fixed gripper jaw width {value} m is outside the stroke [{min}, {max}] m")]
    JawWidth {
        /// The bad width, m.
        value: Real,
        /// Smallest stroke, m.
        min: Real,
        /// Largest stroke, m.
        max: Real,
    },
    /// An obstacle has a non-finite coordinate or a negative size.
    #[error("obstacle `{name}`: not finite or of negative size")]
    BadShape {
        /// The obstacle's name.
        name: String,
    },
}

/// The static obstacles of a pick, world frame: the table (the half-space `z <= 0`) and any number
/// of named boxes, capsules and vertical cylinders (the cell's obstacles, the support's fixtures).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub(super) table: HalfSpace,
    pub(super) obstacles: Vec<Obstacle>,
}

impl Scene {
    /// The table alone: the cell's table top at world z = 0 (DESIGN.md), as a half-space, so the
    /// arm and the gripper may not go below the table top anywhere (also past its rectangle).
    /// Without the cell's obstacles: see [`Scene::of_cell`].
    pub fn table_only(_cell: &Cell) -> Scene {
        Scene {
            table: HalfSpace::table(0.0),
            obstacles: Vec::new(),
        }
    }

    /// What stands in the cell whatever the support: the table and the cell's obstacles
    /// (`cell.obstacles`, boxes named as in the cell file, which the part must clear too).
    pub fn of_cell(cell: &Cell) -> Result<Scene, SceneError> {
        let mut scene = Scene::table_only(cell);
        for o in &cell.obstacles {
            scene.add_blocking_part(&o.name, Shape::Obb(o.obb()))?;
        }
        Ok(scene)
    }

    /// The cell ([`Scene::of_cell`]) and the station geometry of `support`
    /// ([`Scene::add_support`]).
    pub fn for_station(
        cell: &Cell,
        support: Support,
        fixed_jaw_width: Option<Real>,
    ) -> Result<Scene, SceneError> {
        let mut scene = Scene::of_cell(cell)?;
        scene.add_support(cell, support, fixed_jaw_width)?;
        Ok(scene)
    }

    /// Adds the station geometry of `support`:
    /// - plane: nothing;
    /// - pin: `pin`, a vertical cylinder from the table to the pin's height at the station;
    /// - gripper: the fixed gripper's five boxes closed to `fixed_jaw_width` at
    ///   `station.world_t_fixed_tcp()` (named `fixed-palm`, `fixed-finger+`, `fixed-finger-`,
    ///   `fixed-pad+`, `fixed-pad-`) and `mount`, the column of `Station::mount_box`.
    ///
    /// `fixed_jaw_width` is used only by the gripper support, which fails without it or when it
    /// lies outside the stroke.
    pub fn add_support(
        &mut self,
        cell: &Cell,
        support: Support,
        fixed_jaw_width: Option<Real>,
    ) -> Result<(), SceneError> {
        let st = &cell.station;
        match support {
            Support::Plane => {}
            Support::Pin => self.add_cylinder(
                "pin",
                VerticalCylinder {
                    centre: st.position,
                    bottom: 0.0,
                    top: st.pin.height,
                    radius: st.pin.radius,
                },
            )?,
            Support::Gripper => {
                let w = fixed_jaw_width.ok_or(SceneError::MissingJawWidth)?;
                let g = &cell.gripper;
                if !(w.is_finite() && w >= g.stroke_min && w <= g.stroke_max) {
                    return Err(SceneError::JawWidth {
                        value: w,
                        min: g.stroke_min,
                        max: g.stroke_max,
                    });
                }
                let tcp = st.world_t_fixed_tcp();
                for (b, part) in g.boxes(w).iter().zip(GRIPPER_PARTS) {
                    let name = format!("fixed-{}", super::gripper_part_name(part));
                    self.add_obb(&name, b.transformed(&tcp))?;
                }
                self.add_obb(
                    "mount",
                    st.mount_box(g.tcp_offset)
                        .transformed(&st.world_t_station()),
                )?;
            }
        }
        Ok(())
    }

    /// Adds a named obstacle for the arm and the gripper (not the part: see
    /// [`Scene::add_blocking_part`]); fails on a non-finite coordinate or a negative size.
    pub fn add(&mut self, name: &str, shape: Shape) -> Result<(), SceneError> {
        self.push(name, shape, false)
    }

    /// Adds a named obstacle that the part being picked, resting and carried, must clear as well
    /// as the arm and the gripper (see [`Scene::add`]).
    pub fn add_blocking_part(&mut self, name: &str, shape: Shape) -> Result<(), SceneError> {
        self.push(name, shape, true)
    }

    fn push(&mut self, name: &str, shape: Shape, blocks_part: bool) -> Result<(), SceneError> {
        if !shape.is_valid() {
            return Err(SceneError::BadShape {
                name: name.to_string(),
            });
        }
        self.obstacles.push(Obstacle {
            name: Arc::from(name),
            shape,
            blocks_part,
            bounds: shape.bounds(),
        });
        Ok(())
    }

    /// Adds a box (see [`Scene::add`]).
    pub fn add_obb(&mut self, name: &str, obb: Obb) -> Result<(), SceneError> {
        self.add(name, Shape::Obb(obb))
    }

    /// Adds a capsule (see [`Scene::add`]).
    pub fn add_capsule(&mut self, name: &str, capsule: Capsule) -> Result<(), SceneError> {
        self.add(name, Shape::Capsule(capsule))
    }

    /// Adds a vertical cylinder (see [`Scene::add`]).
    pub fn add_cylinder(
        &mut self,
        name: &str,
        cylinder: VerticalCylinder,
    ) -> Result<(), SceneError> {
        self.add(name, Shape::Cylinder(cylinder))
    }

    /// The table half-space.
    pub fn table(&self) -> &HalfSpace {
        &self.table
    }

    /// The obstacles besides the table, in the order they were added.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }
}
