//! The named points of the kinematic chain, for the link collision capsules.

use super::Arm;
use crate::cell::LinkCapsule;
use crate::math::{Point3, Vector3};
use crate::shapes::Capsule;

/// A named point of the chain (the names `LinkCapsule::from` and `to` use).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ChainPoint {
    /// The base origin (0, 0, 0).
    Base,
    /// The J1 axis at shoulder height: (0, 0, c1).
    ShoulderBase,
    /// The centre of the J2 axis: `a1` out from the J1 axis at height `c1`.
    Shoulder,
    /// The J3 axis, `c2` from the shoulder along the upper arm.
    Elbow,
    /// The wrist centre (where the J4, J5 and J6 axes meet).
    Wrist,
    /// The flange centre (mounting face), `c4` from the wrist centre.
    Flange,
}

impl ChainPoint {
    /// All points, in chain order.
    pub const ALL: [ChainPoint; 6] = [
        ChainPoint::Base,
        ChainPoint::ShoulderBase,
        ChainPoint::Shoulder,
        ChainPoint::Elbow,
        ChainPoint::Wrist,
        ChainPoint::Flange,
    ];

    /// The point named `base`, `shoulder_base`, `shoulder`, `elbow`, `wrist` or `flange`.
    pub fn from_name(name: &str) -> Option<ChainPoint> {
        ChainPoint::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The point's name in robot files.
    pub fn name(self) -> &'static str {
        match self {
            ChainPoint::Base => "base",
            ChainPoint::ShoulderBase => "shoulder_base",
            ChainPoint::Shoulder => "shoulder",
            ChainPoint::Elbow => "elbow",
            ChainPoint::Wrist => "wrist",
            ChainPoint::Flange => "flange",
        }
    }
}

/// The chain points of one configuration, in the base frame, m.
///
/// The lateral offset `b` is carried by the wrist centre only (as in the OPW model, which does not
/// say where along the arm it sits); with `a2 != 0` the forearm is an L whose corner is not a chain
/// point, so an `elbow`–`wrist` capsule then cuts the corner (IRB140: `a2 = b = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainPoints {
    /// See `ChainPoint::Base`.
    pub base: Point3,
    /// See `ChainPoint::ShoulderBase`.
    pub shoulder_base: Point3,
    /// See `ChainPoint::Shoulder`.
    pub shoulder: Point3,
    /// See `ChainPoint::Elbow`.
    pub elbow: Point3,
    /// See `ChainPoint::Wrist`.
    pub wrist: Point3,
    /// See `ChainPoint::Flange`.
    pub flange: Point3,
}

impl ChainPoints {
    /// The named point.
    pub fn get(&self, point: ChainPoint) -> Point3 {
        match point {
            ChainPoint::Base => self.base,
            ChainPoint::ShoulderBase => self.shoulder_base,
            ChainPoint::Shoulder => self.shoulder,
            ChainPoint::Elbow => self.elbow,
            ChainPoint::Wrist => self.wrist,
            ChainPoint::Flange => self.flange,
        }
    }

    /// The capsule of a link between two of these points, its segment lengthened by
    /// `link.extend` past both ends; `None` when the link names an unknown point.
    ///
    /// A zero-length segment is not lengthened (it has no direction).
    pub fn capsule(&self, link: &LinkCapsule) -> Option<Capsule> {
        let a = self.get(ChainPoint::from_name(&link.from)?);
        let b = self.get(ChainPoint::from_name(&link.to)?);
        Some(extended_capsule(a, b, link.radius, link.extend))
    }
}

/// The capsule around segment `a`–`b`, lengthened by `extend` at both ends.
pub(super) fn extended_capsule(a: Point3, b: Point3, radius: f64, extend: f64) -> Capsule {
    let d = b - a;
    let len = d.norm();
    if len <= 0.0 || extend == 0.0 {
        return Capsule { a, b, radius };
    }
    let step = d * (extend / len);
    Capsule {
        a: a - step,
        b: b + step,
        radius,
    }
}

impl Arm {
    /// The chain points of configuration `q` (rad), in the base frame.
    pub fn chain_points(&self, q: &[f64; 6]) -> ChainPoints {
        let t = self.to_opw(q);
        let p = &self.opw;
        let (s1, c1) = t[0].sin_cos();
        let turn = |x: f64, y: f64, z: f64| Point3::new(x * c1 - y * s1, x * s1 + y * c1, z);
        let (s2, c2) = t[1].sin_cos();
        let (wrist, rot) = self.fk_opw(&t);
        let flange: Vector3 = wrist + rot.column(2) * p.c4;
        ChainPoints {
            base: Point3::origin(),
            shoulder_base: Point3::new(0.0, 0.0, p.c1),
            shoulder: turn(p.a1, 0.0, p.c1),
            elbow: turn(p.a1 + p.c2 * s2, 0.0, p.c1 + p.c2 * c2),
            wrist: wrist.into(),
            flange: flange.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::irb140;

    #[test]
    fn chain_points_have_the_link_lengths_and_end_at_the_fk_flange() {
        let arm = irb140();
        let q = [0.4, -0.3, 0.7, 1.1, -0.9, 2.0];
        let c = arm.chain_points(&q);
        let dist = |a: Point3, b: Point3| (a - b).norm();
        assert!((dist(c.shoulder_base, c.shoulder) - 0.070).abs() < 1e-12);
        assert!((dist(c.shoulder, c.elbow) - 0.360).abs() < 1e-12);
        assert!((dist(c.elbow, c.wrist) - 0.380).abs() < 1e-12);
        assert!((dist(c.wrist, c.flange) - 0.065).abs() < 1e-12);
        assert!((c.flange - arm.fk(&q).translation.vector).coords.norm() < 1e-12);
        // The shoulder turns with J1 at a fixed height.
        assert!((c.shoulder.z - 0.352).abs() < 1e-12);
        assert!((c.shoulder.y.atan2(c.shoulder.x) - 0.4).abs() < 1e-12);
        // All joints zero: the datasheet layout.
        let z = arm.chain_points(&[0.0; 6]);
        assert!(dist(z.elbow, Point3::new(0.07, 0.0, 0.712)) < 1e-12);
        assert!(dist(z.wrist, Point3::new(0.45, 0.0, 0.712)) < 1e-12);
    }

    #[test]
    fn link_capsules_resolve_names_and_extend_both_ends() {
        let c = irb140().chain_points(&[0.0; 6]);
        let link = LinkCapsule {
            name: "forearm".into(),
            from: "elbow".into(),
            to: "wrist".into(),
            radius: 0.06,
            extend: 0.04,
        };
        let cap = c.capsule(&link).unwrap();
        assert!((cap.a - Point3::new(0.03, 0.0, 0.712)).norm() < 1e-12);
        assert!((cap.b - Point3::new(0.49, 0.0, 0.712)).norm() < 1e-12);
        assert_eq!(cap.radius, 0.06);
        let unknown = LinkCapsule {
            to: "hand".into(),
            ..link
        };
        assert!(c.capsule(&unknown).is_none());
        for p in ChainPoint::ALL {
            assert_eq!(ChainPoint::from_name(p.name()), Some(p));
        }
    }
}
