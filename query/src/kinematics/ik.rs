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
        self.ik_into_branches(base_t_flange, ALL_BRANCHES, out);
    }

    /// [`Arm::ik_into`] restricted to the branches whose bit (`1 << Branch::index`) is set in
    /// `branches`: the same solutions of those branches, in the same order, without computing
    /// the others. A pick check solves its approach and lift poses only in the branches its grasp
    /// pose has. `out.failure()` then speaks of the computed branches only (an empty result may
    /// be the mask's doing), so a caller wanting the reason solves again with every branch.
    pub fn ik_into_branches(&self, base_t_flange: &Pose, branches: u8, out: &mut IkSolutions) {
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
            let shoulder_mask = if shoulder == Shoulder::Back {
                0xF0
            } else {
                0x0F
            };
            if branches & shoulder_mask == 0 {
                continue;
            }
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
                let first = Branch {
                    shoulder,
                    elbow,
                    wrist: Wrist::NoFlip,
                }
                .index();
                let pair = branches >> first & 0b11;
                if pair == 0 {
                    continue;
                }
                let t3 = sign * phi_up - self.psi3;
                // θ2 from the direction to the wrist minus the angle the elbow bend adds.
                let t2 = towards - sign * bend_up;
                // The wrist only matters when θ2 and θ3 have a copy within their limits (θ1 is
                // checked below, once known): most rejected picks stop here.
                let mut arm_copies = ArmCopies::default();
                if !self.copies_into(1, t2, &mut arm_copies)
                    || !self.copies_into(2, t3, &mut arm_copies)
                {
                    out.count_analytic();
                    out.count_analytic();
                    continue;
                }
                let (s23, c23) = (t2 + t3).sin_cos();
                let (t1, (s1, c1)) = match off_axis {
                    Some(t1) => t1,
                    None => {
                        let back = if shoulder == Shoulder::Back { PI } else { 0.0 };
                        let t1 = self.on_axis_t1(s23, &r) + back;
                        (t1, t1.sin_cos())
                    }
                };
                if !self.copies_into(0, t1, &mut arm_copies) {
                    out.count_analytic();
                    out.count_analytic();
                    continue;
                }
                let rce = r0c(s1, c1, s23, c23).transpose() * r;
                let [t4, t5, t6] = self.wrist_angles(&rce);
                for (bit, wrist, w) in [
                    (1, Wrist::NoFlip, [t4, t5, t6]),
                    (2, Wrist::Flip, [t4 + PI, -t5, t6 + PI]),
                ] {
                    out.count_analytic();
                    if pair & bit == 0 {
                        continue;
                    }
                    let mut copies = arm_copies;
                    if (3..6).all(|i| self.copies_into(i, w[i - 3], &mut copies)) {
                        copies.push_all(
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

    /// Maps OPW angle `theta` of joint `i` to its joint value and stores every ±2π copy of it
    /// within the joint's limits in `copies`; false when there is none.
    fn copies_into(&self, i: usize, theta: f64, copies: &mut ArmCopies) -> bool {
        let base = wrap_pi(self.joint_from_opw(i, theta));
        let lo = self.limits.min[i] - LIMIT_TOLERANCE;
        let hi = self.limits.max[i] + LIMIT_TOLERANCE;
        let mut v = base + TAU * ((lo - base) / TAU).ceil();
        let mut count = 0;
        while v <= hi && count < MAX_COPIES {
            if v >= lo {
                copies.values[i][count] = v;
                count += 1;
            }
            v += TAU;
        }
        copies.counts[i] = count;
        count > 0
    }
}

/// Every branch of [`Arm::ik_into_branches`].
pub const ALL_BRANCHES: u8 = 0xFF;

/// `(q + π).rem_euclid(2π) - π`, bit for bit, without the division when `q + π` is within one
/// turn of [0, 2π) (every analytic IK angle but a wrapped sum): the remainder of such a value is
/// itself or the value plus 2π, and both are what `rem_euclid` returns.
#[inline]
fn wrap_pi(q: f64) -> f64 {
    let x = q + PI;
    let r = if (0.0..TAU).contains(&x) {
        x
    } else if x < 0.0 && x > -TAU {
        x + TAU
    } else {
        x.rem_euclid(TAU)
    };
    r - PI
}

/// The in-limit ±2π copies of each joint of one analytic solution.
#[derive(Clone, Copy, Default)]
struct ArmCopies {
    values: [[f64; MAX_COPIES]; 6],
    counts: [usize; 6],
}

impl ArmCopies {
    /// Pushes every combination of the copies (an odometer, last joint fastest).
    fn push_all(&self, branch: Branch, out: &mut IkSolutions) {
        let mut idx = [0usize; 6];
        loop {
            let joints = std::array::from_fn(|i| self.values[i][idx[i]]);
            out.push(IkSolution { joints, branch });
            let mut j = 5;
            loop {
                idx[j] += 1;
                if idx[j] < self.counts[j] {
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

#[cfg(test)]
mod wrap_tests {
    use super::*;

    #[test]
    fn wrap_pi_is_rem_euclid_bit_for_bit() {
        let mut rng = crate::rng::SplitMix64::new(7);
        let special = [
            0.0,
            -0.0,
            PI,
            -PI,
            TAU,
            -TAU,
            3.0 * PI,
            -3.0 * PI,
            1e-300,
            -1e-300,
        ];
        let samples = (0..200_000).map(|k| {
            let u = rng.next_f64();
            match k % 4 {
                0 => (u - 0.5) * 4.0 * TAU,
                1 => (u - 0.5) * 40.0 * TAU,
                2 => PI - 1e-12 * u,
                _ => -PI - TAU + 1e-9 * (u - 0.5),
            }
        });
        for q in special.into_iter().chain(samples) {
            let want = (q + PI).rem_euclid(TAU) - PI;
            assert_eq!(wrap_pi(q).to_bits(), want.to_bits(), "q = {q:e}");
        }
    }
}
