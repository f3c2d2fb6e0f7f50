//! Meshes of the cell's shapes for drawing: boxes, solids of revolution (cylinders, capsules),
//! discs; and scene helpers that place them (an `Obb`, a `Capsule`, the gripper at a TCP pose,
//! wireframe box edges, a grasp's contact line and approach axis).
//!
//! Closed meshes are wound counter-clockwise seen from outside (outward normals), like
//! [`crate::mesh::Mesh`] after validation.

use super::{Line, Rgb, Scene};
use crate::grasps::Grasp;
use crate::mesh::Mesh;
use regrasp_query::cell::GripperModel;
use regrasp_query::math::{Point3, Pose, Quat, Real, Vector3};
use regrasp_query::shapes::{Capsule, Obb};

/// Segments around a circle for cylinders and capsules.
pub const ROUND_SEGMENTS: usize = 24;

/// A box with half extents `half`, centred at the origin, axes along the frame's: 8 corners,
/// 12 triangles. Corner `i` has x, y, z signs from bits 0, 1, 2 of `i` (as `Obb::corners`).
pub fn box_mesh(half: Vector3) -> Mesh {
    let vertices = (0..8)
        .map(|i| {
            let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
            Point3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
        })
        .collect();
    let mut triangles = Vec::with_capacity(12);
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for positive in [false, true] {
            // Corners of the face in counter-clockwise order about its outward normal: e_u × e_v
            // = e_axis, so the order (u, v) turns positively on the + face and negatively on the -.
            let corner = |su: bool, sv: bool| {
                let mut i = 0u32;
                if positive {
                    i |= 1 << axis;
                }
                if su {
                    i |= 1 << u;
                }
                if sv {
                    i |= 1 << v;
                }
                i
            };
            let quad = [
                corner(false, false),
                corner(true, false),
                corner(true, true),
                corner(false, true),
            ];
            let q = if positive {
                quad
            } else {
                [quad[0], quad[3], quad[2], quad[1]]
            };
            triangles.push([q[0], q[1], q[2]]);
            triangles.push([q[0], q[2], q[3]]);
        }
    }
    Mesh {
        vertices,
        triangles,
    }
}

/// A solid of revolution about z from a profile of (radius, z) points, first and last on the
/// axis (radius 0), z increasing from the first to the last; `segments` around.
pub fn lathe_mesh(profile: &[(Real, Real)], segments: usize) -> Mesh {
    let n = segments.max(3);
    let rings = &profile[1..profile.len().saturating_sub(1).max(1)];
    let mut vertices = vec![Point3::new(0.0, 0.0, profile.first().map_or(0.0, |p| p.1))];
    for &(r, z) in rings {
        for i in 0..n {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    let top = vertices.len() as u32;
    vertices.push(Point3::new(0.0, 0.0, profile.last().map_or(0.0, |p| p.1)));
    let ring = |j: usize, i: usize| (1 + j * n + i % n) as u32;
    let mut triangles = Vec::new();
    if rings.is_empty() {
        return Mesh {
            vertices,
            triangles,
        };
    }
    for i in 0..n {
        triangles.push([0, ring(0, i + 1), ring(0, i)]);
    }
    for j in 0..rings.len() - 1 {
        for i in 0..n {
            triangles.push([ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)]);
            triangles.push([ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)]);
        }
    }
    let last = rings.len() - 1;
    for i in 0..n {
        triangles.push([top, ring(last, i), ring(last, i + 1)]);
    }
    Mesh {
        vertices,
        triangles,
    }
}

/// A closed cylinder of `radius` about z from z = `z0` to z = `z1`.
pub fn cylinder_mesh(radius: Real, z0: Real, z1: Real, segments: usize) -> Mesh {
    lathe_mesh(
        &[(0.0, z0), (radius, z0), (radius, z1), (0.0, z1)],
        segments,
    )
}

/// A capsule in the world frame (the mesh's vertices are already placed), `segments` around and
/// `segments / 4` rings per half sphere.
pub fn capsule_mesh(capsule: &Capsule, segments: usize) -> Mesh {
    let r = capsule.radius;
    let axis = capsule.b - capsule.a;
    let len = axis.norm();
    let m = (segments / 4).max(2);
    let mut profile = vec![(0.0, -r)];
    for k in 1..m {
        let phi = -std::f64::consts::FRAC_PI_2 * (1.0 - k as f64 / m as f64);
        profile.push((r * phi.cos(), r * phi.sin()));
    }
    profile.push((r, 0.0));
    if len > 0.0 {
        profile.push((r, len));
    }
    for k in 1..m {
        let phi = std::f64::consts::FRAC_PI_2 * k as f64 / m as f64;
        profile.push((r * phi.cos(), len + r * phi.sin()));
    }
    profile.push((0.0, len + r));
    let mesh = lathe_mesh(&profile, segments);
    let pose = Pose::from_parts(capsule.a.coords.into(), align_z(&axis));
    Mesh {
        vertices: mesh.vertices.iter().map(|p| pose * p).collect(),
        triangles: mesh.triangles,
    }
}

/// A rotation taking z to the direction of `d` (the identity for a zero vector).
pub fn align_z(d: &Vector3) -> Quat {
    match d.try_normalize(1e-12) {
        None => Quat::identity(),
        Some(u) => Quat::rotation_between(&Vector3::z(), &u)
            .unwrap_or_else(|| Quat::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)),
    }
}

/// A flat disc of `radius` in the z = 0 plane facing +z (not closed: for 2D drawings).
pub fn disc_mesh(radius: Real, segments: usize) -> Mesh {
    let n = segments.max(3);
    let mut vertices = vec![Point3::origin()];
    vertices.extend((0..n).map(|i| {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        Point3::new(radius * a.cos(), radius * a.sin(), 0.0)
    }));
    let triangles = (0..n as u32)
        .map(|i| [0, 1 + i, 1 + (i + 1) % n as u32])
        .collect();
    Mesh {
        vertices,
        triangles,
    }
}

/// The 12 edges of a box, in its parent frame.
pub fn box_edges(obb: &Obb) -> [(Point3, Point3); 12] {
    let c = obb.corners();
    let mut out = [(Point3::origin(), Point3::origin()); 12];
    let mut n = 0;
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            if i & bit == 0 {
                out[n] = (c[i], c[i | bit]);
                n += 1;
            }
        }
    }
    out
}

/// Adds a box as a shaded mesh.
pub fn add_obb(scene: &mut Scene, name: &str, obb: &Obb, colour: Rgb) {
    scene.add_mesh(name, box_mesh(obb.half), obb.pose, colour);
}

/// Adds a box's 12 edges as lines.
pub fn add_obb_wireframe(scene: &mut Scene, obb: &Obb, colour: Rgb, width: f64, hidden_alpha: f32) {
    for (a, b) in box_edges(obb) {
        scene.lines.push(Line {
            a,
            b,
            colour,
            width,
            hidden_alpha,
        });
    }
}

/// Adds a capsule as a shaded mesh.
pub fn add_capsule(scene: &mut Scene, name: &str, capsule: &Capsule, colour: Rgb) {
    scene.add_mesh(
        name,
        capsule_mesh(capsule, ROUND_SEGMENTS),
        Pose::identity(),
        colour,
    );
}

/// The gripper's five boxes (base, finger+, finger-, pad+, pad-) at jaw width `jaw`, placed with
/// its TCP at `world_t_tcp`.
pub fn gripper_boxes(gripper: &GripperModel, world_t_tcp: &Pose, jaw: Real) -> [Obb; 5] {
    gripper.boxes(jaw).map(|b| b.transformed(world_t_tcp))
}

/// Colours of the gripper's parts: base, fingers, pads.
pub const GRIPPER_COLOURS: [Rgb; 3] = [Rgb::hex(0x4a4f57), Rgb::hex(0x8a9099), Rgb::hex(0x2b2b2b)];

/// Adds the gripper as five shaded boxes named `<name>/base`, `<name>/finger+`, ...
pub fn add_gripper(
    scene: &mut Scene,
    name: &str,
    gripper: &GripperModel,
    world_t_tcp: &Pose,
    jaw: Real,
) {
    let parts = regrasp_query::cell::GRIPPER_PARTS;
    for (i, b) in gripper_boxes(gripper, world_t_tcp, jaw).iter().enumerate() {
        let colour = GRIPPER_COLOURS[match i {
            0 => 0,
            1 | 2 => 1,
            _ => 2,
        }];
        add_obb(scene, &format!("{name}/{}", parts[i]), b, colour);
    }
}

/// Adds the gripper as the edges of its five boxes.
pub fn add_gripper_wireframe(
    scene: &mut Scene,
    gripper: &GripperModel,
    world_t_tcp: &Pose,
    jaw: Real,
    colour: Rgb,
    width: f64,
    hidden_alpha: f32,
) {
    for b in gripper_boxes(gripper, world_t_tcp, jaw) {
        add_obb_wireframe(scene, &b, colour, width, hidden_alpha);
    }
}

/// Adds a grasp of a part posed at `world_t_object`: its contact line (contact 0 to contact 1)
/// and its approach axis, `approach` metres long, ending at the TCP and pointing along the TCP's
/// z (the direction the hand moves in).
pub fn add_grasp_lines(
    scene: &mut Scene,
    world_t_object: &Pose,
    grasp: &Grasp,
    approach: Real,
    colour: Rgb,
    width: f64,
    hidden_alpha: f32,
) {
    let [c0, c1] = grasp.contacts.map(|c| world_t_object * c);
    scene.lines.push(Line {
        a: c0,
        b: c1,
        colour,
        width,
        hidden_alpha,
    });
    let tcp = world_t_object * grasp.object_t_tcp;
    let z = tcp.rotation * Vector3::z();
    let end = Point3::from(tcp.translation.vector);
    let colour = colour.scale(0.7);
    scene.lines.push(Line {
        a: end - z * approach,
        b: end,
        colour,
        width: width * 0.7,
        hidden_alpha,
    });
}
