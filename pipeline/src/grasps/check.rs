//! An independent re-check of a grasp, by brute force and sharing no code with the generator
//! beyond the `Mesh` type: its own point-to-triangle distance, its own hand boxes derived from the
//! gripper's dimensions, its own box-triangle separating-axis test and its own ray-parity
//! inside test, all in f64 over every triangle. Slow (O(triangles) per grasp); for tests.

use super::{Grasp, GraspParams};
use crate::mesh::Mesh;
use regrasp_query::cell::GripperModel;
use regrasp_query::math::{Point3, Real, Vector3};

/// Why a grasp fails the re-check.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckFailure {
    /// A contact is not on the surface.
    #[error("contact {index} is {distance} m from the surface")]
    OffSurface {
        /// Which contact.
        index: usize,
        /// Its distance to the nearest triangle, m.
        distance: Real,
    },
    /// A recorded normal matches no triangle at its contact.
    #[error("normal {index} is {angle} rad from every triangle at the contact")]
    Normal {
        /// Which contact.
        index: usize,
        /// The smallest angle to a touching triangle's normal, rad.
        angle: Real,
    },
    /// The contact line leaves a friction cone, or the quality is not the cone margin.
    #[error("contact line is {angle} rad off an inward normal (cone {cone}), quality {quality}")]
    Cone {
        /// The larger angle between the line and an inward normal, rad.
        angle: Real,
        /// The cone half-angle, rad.
        cone: Real,
        /// The recorded quality, rad.
        quality: Real,
    },
    /// A contact is not at (0, ±w/2, depth) in the TCP frame.
    #[error(
        "contact {index} is at {local:?} in the TCP frame, expected (0, {expected_y}, {depth})"
    )]
    Frame {
        /// Which contact.
        index: usize,
        /// Its TCP-frame coordinates.
        local: [Real; 3],
        /// The expected y.
        expected_y: Real,
        /// The recorded contact depth.
        depth: Real,
    },
    /// The recorded depth puts the contacts off the pads (or within the tip margin of their edge).
    #[error("contact depth {depth} m: the contacts must lie on the pads, within [0, {max}] m")]
    Depth {
        /// The recorded depth, m.
        depth: Real,
        /// The deepest allowed, m.
        max: Real,
    },
    /// The jaw width is outside the stroke less the clearance.
    #[error("jaw width {width} m outside [{min}, {max}]")]
    Stroke {
        /// The width, m.
        width: Real,
        /// Smallest allowed, m.
        min: Real,
        /// Largest allowed, m.
        max: Real,
    },
    /// A hand box crosses a triangle of the part.
    #[error("hand box `{part}` hits triangle {triangle}")]
    Collision {
        /// The box's name.
        part: &'static str,
        /// The triangle it crosses.
        triangle: usize,
    },
    /// A hand box lies inside the solid.
    #[error("hand box `{part}` is inside the part")]
    Inside {
        /// The box's name.
        part: &'static str,
    },
}

/// Re-checks `grasp` on `mesh` for `gripper` with the tolerances of `params`.
pub fn recheck(
    mesh: &Mesh,
    gripper: &GripperModel,
    params: &GraspParams,
    grasp: &Grasp,
) -> Result<(), CheckFailure> {
    let w = grasp.jaw_width;
    let (min, max) = (gripper.stroke_min, gripper.stroke_max - params.clearance);
    if !(w >= min && w <= max + 1e-12) {
        return Err(CheckFailure::Stroke { width: w, min, max });
    }
    let tris: Vec<[Point3; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| mesh.vertices[i as usize]))
        .collect();
    for (index, (c, n)) in grasp.contacts.iter().zip(&grasp.normals).enumerate() {
        let distance = tris
            .iter()
            .map(|t| (closest_on_triangle(c, t) - c).norm())
            .fold(Real::INFINITY, Real::min);
        if distance >= 1e-6 {
            return Err(CheckFailure::OffSurface { index, distance });
        }
        let angle = tris
            .iter()
            .filter(|t| (closest_on_triangle(c, t) - c).norm() < 1e-6)
            .map(|t| unit_angle(&(t[1] - t[0]).cross(&(t[2] - t[0])).normalize(), n))
            .fold(Real::INFINITY, Real::min);
        if angle > params.coplanar_angle + 1e-9 {
            return Err(CheckFailure::Normal { index, angle });
        }
    }
    let d = (grasp.contacts[1] - grasp.contacts[0]).normalize();
    let cone = params.friction.atan();
    let angle = unit_angle(&d, &-grasp.normals[0]).max(unit_angle(&d, &grasp.normals[1]));
    if angle > cone + 1e-9 || (grasp.quality - (cone - angle)).abs() > 1e-9 {
        return Err(CheckFailure::Cone {
            angle,
            cone,
            quality: grasp.quality,
        });
    }
    let depth = grasp.contact_depth;
    let deepest = gripper.pad_length / 2.0 - params.tip_margin;
    if !(depth >= -1e-12 && depth <= deepest.max(0.0) + 1e-12) {
        return Err(CheckFailure::Depth {
            depth,
            max: deepest,
        });
    }
    let inv = grasp.object_t_tcp.inverse();
    for (index, y) in [(0, -w / 2.0), (1, w / 2.0)] {
        let l = inv * grasp.contacts[index];
        if (l - Point3::new(0.0, y, depth)).norm() > 1e-9 {
            return Err(CheckFailure::Frame {
                index,
                local: [l.x, l.y, l.z],
                expected_y: y,
                depth,
            });
        }
    }
    // The part in the TCP frame, where every hand box is axis-aligned.
    let local: Vec<[Point3; 3]> = tris.iter().map(|t| t.map(|p| inv * p)).collect();
    for (part, lo, hi) in hand_boxes(gripper, params, w) {
        if let Some(triangle) = local.iter().position(|t| box_meets_triangle(&lo, &hi, t)) {
            return Err(CheckFailure::Collision { part, triangle });
        }
        if inside_solid(&Point3::from((lo + hi) * 0.5), &local) {
            return Err(CheckFailure::Inside { part });
        }
    }
    Ok(())
}

/// The hand as named axis-aligned boxes (min, max) in the TCP frame: the pads and fingers over
/// their whole closing travel from the pre-grasp width to `w` (the pads pulled back by the contact
/// tolerance), and open to the pre-grasp width, swept along the approach.
fn hand_boxes(g: &GripperModel, p: &GraspParams, w: Real) -> Vec<(&'static str, Vector3, Vector3)> {
    let (pw, pl, pt, ft, fw) = (
        g.pad_width,
        g.pad_length,
        g.pad_thickness,
        g.finger_thickness,
        g.finger_width,
    );
    let palm = g.base_z - g.tcp_offset;
    let (d, tol, s) = (
        p.open_approach_length,
        p.contact_tolerance,
        (w + g.pregrasp_opening).min(g.stroke_max),
    );
    let v = Vector3::new;
    let mut out = vec![(
        "base (open, swept)",
        v(-g.base_x / 2.0, -g.base_y / 2.0, -g.tcp_offset - d),
        v(g.base_x / 2.0, g.base_y / 2.0, palm),
    )];
    for sign in [1.0, -1.0] {
        let span = |a: Real, b: Real| if sign > 0.0 { (a, b) } else { (-b, -a) };
        let (p0, p1) = span(w / 2.0 + tol, s / 2.0 + pt);
        out.push((
            "pad (closing)",
            v(-pw / 2.0, p0, -pl / 2.0),
            v(pw / 2.0, p1, pl / 2.0),
        ));
        let (f0, f1) = span(w / 2.0 + pt, s / 2.0 + pt + ft);
        out.push((
            "finger (closing)",
            v(-fw / 2.0, f0, palm),
            v(fw / 2.0, f1, pl / 2.0),
        ));
        let (p0, p1) = span(s / 2.0, s / 2.0 + pt);
        out.push((
            "pad (open, swept)",
            v(-pw / 2.0, p0, -pl / 2.0 - d),
            v(pw / 2.0, p1, pl / 2.0),
        ));
        let (f0, f1) = span(s / 2.0 + pt, s / 2.0 + pt + ft);
        out.push((
            "finger (open, swept)",
            v(-fw / 2.0, f0, palm - d),
            v(fw / 2.0, f1, pl / 2.0),
        ));
    }
    out
}

/// The angle between two unit vectors (atan2 form: acos loses half the digits near 0).
fn unit_angle(a: &Vector3, b: &Vector3) -> Real {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The point of triangle `t` nearest to `p` (Ericson, Real-Time Collision Detection 5.1.5).
pub fn closest_on_triangle(p: &Point3, t: &[Point3; 3]) -> Point3 {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Separating-axis test of the axis-aligned box [lo, hi] against a triangle (13 axes); touching
/// within a nanometre counts as apart.
pub fn box_meets_triangle(lo: &Vector3, hi: &Vector3, t: &[Point3; 3]) -> bool {
    let c = (lo + hi) * 0.5;
    let h = (hi - lo) * 0.5;
    let v = t.map(|p| p.coords - c);
    let e = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let mut axes: Vec<Vector3> = vec![Vector3::x(), Vector3::y(), Vector3::z(), e[0].cross(&e[1])];
    for k in [Vector3::x(), Vector3::y(), Vector3::z()] {
        for ei in &e {
            axes.push(k.cross(ei));
        }
    }
    axes.iter().filter(|a| a.norm() > 1e-15).all(|a| {
        let a = a.normalize();
        let proj = v.map(|p| p.dot(&a));
        let r = h.x * a.x.abs() + h.y * a.y.abs() + h.z * a.z.abs();
        let (mn, mx) = (
            proj[0].min(proj[1]).min(proj[2]),
            proj[0].max(proj[1]).max(proj[2]),
        );
        mn < r - 1e-9 && mx > -r + 1e-9
    })
}

/// True when `p` is inside the closed surface: an odd number of crossings along a fixed,
/// generic direction (Möller–Trumbore).
pub fn inside_solid(p: &Point3, tris: &[[Point3; 3]]) -> bool {
    let dir = Vector3::new(0.5773, 0.5791, 0.5755).normalize();
    let crossings = tris
        .iter()
        .filter(|[a, b, c]| {
            let (e1, e2) = (b - a, c - a);
            let pv = dir.cross(&e2);
            let det = e1.dot(&pv);
            if det.abs() < 1e-18 {
                return false;
            }
            let s = p - a;
            let u = s.dot(&pv) / det;
            let q = s.cross(&e1);
            let v = dir.dot(&q) / det;
            u >= 0.0 && v >= 0.0 && u + v <= 1.0 && e2.dot(&q) / det > 0.0
        })
        .count();
    crossings % 2 == 1
}
