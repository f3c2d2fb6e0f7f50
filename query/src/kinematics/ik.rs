//! Analytic inverse kinematics: every solution of a flange pose within the joint limits.

use super::fk::r0c;
use super::solutions::{Branch, Elbow, IkFailure, IkSolution, IkSolutions, Shoulder, Wrist};
use super::Arm;
use crate::math::{Matrix3, Pose};
use std::f64::consts::{PI, TAU};

/// How far `cos(θ3 + ψ3)` may exceed ±1 from rounding and still count as reached (the arm fully
/// stretched or folded); 1e-10 moves the wrist centre by about 1e-11 m.
const REACH_TOLERANCE: f64 = 1e-10;
/// A wrist centre closer than this to the J1 axis (m, with `b` = 0) leaves θ1 free.
const SHOULDER_SINGULAR: f64 = 1e-12;
/// Below this `sin θ5` the wrist is treated as singular and J4 is pinned (robot q4 = 0).
const WRIST_SINGULAR: f64 = 1e-12;
/// Joint-limit tolerance, rad (as `JointLimits::contains`).
const LIMIT_TOLERANCE: f64 = 1e-9;
/// The most ±2π copies of one joint kept per analytic solution (a 4-turn range).
const MAX_COPIES: usize = 5;

impl Arm {
    /// All IK solutions of `base_t_flange` within the joint limits (see `ik_into`).
    pub fn ik(&self, base_t_flange: &Pose) -> IkSolutions {
        let mut out = IkSolutions::default();
        self.ik_into(base_t_flange, &mut out);
        out
    }

    /// Solves IK for `base_t_flange` into `out` (cleared first), reusing its buffer.
    ///
    /// Behaviour: computes the up to eight analytic OPW solutions (shoulder front/back, elbow
    /// up/down, wrist flip or not), maps them to robot joint values, and stores every ±2π copy of
    /// each that lies within the joint limits (tolerance 1e-9 rad), tagged with its branch.
    ///
    /// Singular poses give valid solutions, never NaN: a wrist centre within 1e-12 m of the J1
    /// axis (any θ1 reaches it) takes the θ1 that minimises |θ5| (the back shoulder tag gets
    /// that θ1 + π); a
    /// wrist with `sin θ5 < 1e-12` takes robot q4 = 0 (J6 then carries the whole turn), and the
    /// fully stretched or folded elbow returns both elbow tags with equal values.
    ///
    /// Returns nothing for a non-finite pose or an unreachable one; `out.failure()` says which,
    /// or that all analytic solutions broke the limits.
    ///
    /// Performance: no allocation; about a microsecond (see `benches/kinematics.rs`).
    pub fn ik_into(&self, base_t_flange: &Pose, out: &mut IkSolutions) {
        out.clear();
        let t = base_t_flange.translation.vector;
        let q = base_t_flange.rotation.quaternion();
        if !(t.iter().all(|v| v.is_finite()) && q.coords.iter().all(|v| v.is_finite())) {
            out.set_failure(IkFailure::NonFinitePose);
            return;
        }
        let p = &self.opw;
        let r: Matrix3 = *base_t_flange.rotation.to_rotation_matrix().matrix();
        let c = t - r.column(2) * p.c4;
        let wrist_centre = [c.x, c.y, c.z];
        // Distance of the wrist centre from the J1 axis, in the turned frame where it has y = b.
        let rho2 = c.x * c.x + c.y * c.y;
        let n2 = rho2 - p.b * p.b;
        if n2 < -REACH_TOLERANCE * p.b * p.b {
            out.finish(wrist_centre);
            return;
        }
        let n = n2.max(0.0).sqrt();
        let on_axis =
            rho2 <= SHOULDER_SINGULAR * SHOULDER_SINGULAR && p.b.abs() <= SHOULDER_SINGULAR;
        let direction = c.y.atan2(c.x);
        for (shoulder, x1) in [(Shoulder::Front, n), (Shoulder::Back, -n)] {
            let dx = x1 - p.a1;
            let dz = c.z - p.c1;
            let cos_phi =
                (dx * dx + dz * dz - p.c2 * p.c2 - self.k * self.k) / (2.0 * p.c2 * self.k);
            if cos_phi.abs() > 1.0 + REACH_TOLERANCE {
                continue;
            }
            let cos_phi = cos_phi.clamp(-1.0, 1.0);
            let sin_abs = (1.0 - cos_phi * cos_phi).sqrt();
            // The two elbows mirror each other: φ and the bend angle change sign (atan2 is odd
            // in its first argument), the direction to the wrist and, off the J1 axis, θ1 are
            // the same. Computed once per shoulder: the pick checks spend most of their time in
            // these transcendental functions.
            let phi_up = sin_abs.atan2(cos_phi);
            let bend_up = (self.k * sin_abs).atan2(p.c2 + self.k * cos_phi);
            let towards = dx.atan2(dz);
            let off_axis = (!on_axis).then(|| {
                let t1 = direction - p.b.atan2(x1);
                (t1, t1.sin_cos())
            });
            for (elbow, sign) in [(Elbow::Up, 1.0), (Elbow::Down, -1.0)] {
                let t3 = sign * phi_up - self.psi3;
                // θ2 from the direction to the wrist minus the angle the elbow bend adds.
                let t2 = towards - sign * bend_up;
                let (s23, c23) = (t2 + t3).sin_cos();
                let (t1, (s1, c1)) = match off_axis {
                    Some(t1) => t1,
                    None => {
                        let back = if shoulder == Shoulder::Back { PI } else { 0.0 };
                        let t1 = self.on_axis_t1(s23, &r) + back;
                        (t1, t1.sin_cos())
                    }
                };
                let rce = r0c(s1, c1, s23, c23).transpose() * r;
                let [t4, t5, t6] = self.wrist_angles(&rce);
                let arm = [t1, t2, t3];
                for (wrist, w) in [
                    (Wrist::NoFlip, [t4, t5, t6]),
                    (Wrist::Flip, [t4 + PI, -t5, t6 + PI]),
                ] {
                    out.count_analytic();
                    let theta = [arm[0], arm[1], arm[2], w[0], w[1], w[2]];
                    self.push_copies(
                        &theta,
                        Branch {
                            shoulder,
                            elbow,
                            wrist,
                        },
                        out,
                    );
                }
            }
        }
        out.finish(wrist_centre);
    }

    /// θ1 for a wrist centre on the J1 axis, where every θ1 reaches it: the one that turns the
    /// forearm axis `(c1 s23, s1 s23, c23)` closest to the flange's approach axis, which makes
    /// |θ5| smallest and so keeps the wrist within its limits whenever any θ1 would.
    fn on_axis_t1(&self, s23: f64, r: &Matrix3) -> f64 {
        let (zx, zy) = (r[(0, 2)], r[(1, 2)]);
        if zx.hypot(zy) < WRIST_SINGULAR {
            return 0.0;
        }
        let t1 = zy.atan2(zx);
        if s23 < 0.0 {
            t1 + PI
        } else {
            t1
        }
    }

    /// ZYZ angles (θ4, θ5 >= 0, θ6) of the wrist rotation `rce = Rz(θ4) Ry(θ5) Rz(θ6)`.
    fn wrist_angles(&self, rce: &Matrix3) -> [f64; 3] {
        let s5 = rce[(0, 2)].hypot(rce[(1, 2)]);
        let c5 = rce[(2, 2)];
        let t5 = s5.atan2(c5);
        let t4 = if s5 < WRIST_SINGULAR {
            -self.opw.offsets[3]
        } else {
            rce[(1, 2)].atan2(rce[(0, 2)])
        };
        // θ6 from what is left after undoing θ4 and θ5: this stays accurate near the
        // singularity, where θ4 alone is ill-conditioned but θ4 + θ6 is not.
        let (s4, c4) = t4.sin_cos();
        let (s5, c5) = t5.sin_cos();
        let n00 = c4 * rce[(0, 0)] + s4 * rce[(1, 0)];
        let n10 = -s4 * rce[(0, 0)] + c4 * rce[(1, 0)];
        let t6 = n10.atan2(c5 * n00 - s5 * rce[(2, 0)]);
        [t4, t5, t6]
    }

    /// Maps OPW angles to joint values and pushes every in-limit ±2π copy.
    fn push_copies(&self, theta: &[f64; 6], branch: Branch, out: &mut IkSolutions) {
        let q = self.from_opw(theta);
        let mut copies = [[0.0; MAX_COPIES]; 6];
        let mut counts = [0usize; 6];
        for i in 0..6 {
            let base = (q[i] + PI).rem_euclid(TAU) - PI;
            let lo = self.limits.min[i] - LIMIT_TOLERANCE;
            let hi = self.limits.max[i] + LIMIT_TOLERANCE;
            let mut v = base + TAU * ((lo - base) / TAU).ceil();
            while v <= hi && counts[i] < MAX_COPIES {
                if v >= lo {
                    copies[i][counts[i]] = v;
                    counts[i] += 1;
                }
                v += TAU;
            }
            if counts[i] == 0 {
                return;
            }
        }
        let mut idx = [0usize; 6];
        loop {
            let joints = std::array::from_fn(|i| copies[i][idx[i]]);
            out.push(IkSolution { joints, branch });
            // Odometer over the copy lists, last joint fastest.
            let mut j = 5;
            loop {
                idx[j] += 1;
                if idx[j] < counts[j] {
                    break;
                }
                idx[j] = 0;
                if j == 0 {
                    return;
                }
                j -= 1;
            }
        }
    }
}
