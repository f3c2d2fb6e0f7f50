//! IK checked against FK: round trips on random poses, singular and unreachable poses.

use super::*;
use crate::math::{Pose, Quat, Vector3};
use crate::rng::SplitMix64;
use std::f64::consts::{FRAC_PI_2, TAU};

/// The project's SplitMix64, so that the samples are the same on every run.
struct Rng(SplitMix64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }
    fn joints(&mut self, limits: &JointLimits) -> [f64; 6] {
        std::array::from_fn(|i| self.uniform(limits.min[i], limits.max[i]))
    }
    fn rotation(&mut self) -> Quat {
        self.0.rotation()
    }
}

/// Position error (m) and rotation error (rad) between two poses.
fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    let d = (a.translation.vector - b.translation.vector).norm();
    let r = a.rotation.inverse() * b.rotation;
    (d, 2.0 * r.imag().norm().atan2(r.w.abs()))
}

/// Checks every solution of `target`: within limits, tagged with its own branch, FK within 1e-9.
fn check_solutions(arm: &Arm, target: &Pose, sols: &IkSolutions) {
    assert_eq!(sols.dropped(), 0);
    for s in sols {
        assert!(
            arm.limits().contains(&s.joints),
            "{:?} outside the limits",
            s.joints
        );
        let (dp, dr) = pose_error(&arm.fk(&s.joints), target);
        assert!(
            dp <= 1e-9 && dr <= 1e-9,
            "{:?}: errors {dp:e} m, {dr:e} rad",
            s.joints
        );
    }
}

/// The distance between two angles modulo a turn, rad.
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// How close `q` is to one of the three OPW singularities (the smallest of |sin θ5|,
/// |sin(θ3 + ψ3)| and the wrist centre's distance from the J1 axis in m).
fn singularity_distance(arm: &Arm, q: &[f64; 6]) -> f64 {
    let t = arm.to_opw(q);
    let axis = arm.chain_points(q).wrist.coords.xy().norm();
    t[4].sin()
        .abs()
        .min((t[2] + arm.psi3).sin().abs())
        .min(axis)
}

#[test]
fn ik_round_trips_100k_random_poses_and_finds_the_source_configuration() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0001));
    let (mut singular, mut total_solutions) = (0usize, 0usize);
    let samples = 100_000;
    for _ in 0..samples {
        let q = rng.joints(arm.limits());
        let target = arm.fk(&q);
        let sols = arm.ik(&target);
        check_solutions(&arm, &target, &sols);
        total_solutions += sols.len();
        if singularity_distance(&arm, &q) < 1e-6 {
            singular += 1;
            continue;
        }
        for s in &sols {
            assert_eq!(s.branch, arm.branch_of(&s.joints), "{:?}", s.joints);
        }
        let found = sols.iter().any(|s| {
            s.branch == arm.branch_of(&q) && (0..6).all(|i| (s.joints[i] - q[i]).abs() < 1e-7)
        });
        assert!(
            found,
            "source configuration {q:?} not among {:?}",
            sols.as_slice()
        );
    }
    eprintln!("{samples} poses: {total_solutions} solutions, {singular} near-singular skipped");
    assert!(singular < samples / 100, "{singular} near-singular samples");
}

#[test]
fn every_in_limit_turn_copy_of_a_solution_is_returned() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0002));
    let mut copies_seen = 0;
    for _ in 0..3_000 {
        let sols = arm.ik(&arm.fk(&rng.joints(arm.limits())));
        for s in &sols {
            for i in 0..6 {
                for step in [-TAU, TAU] {
                    let mut c = s.joints;
                    c[i] += step;
                    if !arm.limits().contains(&c) {
                        continue;
                    }
                    copies_seen += 1;
                    let same = |o: &IkSolution| (0..6).all(|j| (o.joints[j] - c[j]).abs() < 1e-9);
                    assert!(
                        sols.iter().any(same),
                        "copy {c:?} of {:?} missing",
                        s.joints
                    );
                }
            }
        }
    }
    assert!(
        copies_seen > 10_000,
        "J4 and J6 copies must occur often ({copies_seen})"
    );
}

#[test]
fn singular_wrist_gives_q4_zero_and_exact_poses() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0003));
    for q5 in [0.0, 1e-300, 1e-14, 1e-10, 1e-8, 1e-6, 1e-4, -1e-9] {
        for _ in 0..2_000 {
            let mut q = rng.joints(arm.limits());
            q[4] = q5;
            let target = arm.fk(&q);
            let sols = arm.ik(&target);
            check_solutions(&arm, &target, &sols);
            assert!(!sols.is_empty(), "{q:?}");
            if q5.abs() < 1e-13 {
                // Only q4 + q6 is defined: the solver pins q4 = 0 and J6 takes the sum.
                let sum = q[3] + q[5];
                let hit = sols.iter().any(|s| {
                    s.joints[3] == 0.0
                        && angle_gap(s.joints[5], sum) < 1e-9
                        && (0..3).all(|i| (s.joints[i] - q[i]).abs() < 1e-7)
                });
                assert!(hit, "{q:?}: no q4 = 0 solution in {:?}", sols.as_slice());
            }
        }
    }
}

#[test]
fn wrist_centre_on_the_j1_axis_still_solves() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0004));
    // θ2 = 0 and sin(θ2 + θ3 + ψ3) = -a1 / k put the wrist centre on the J1 axis.
    let t3 = (-0.070f64 / 0.380).asin();
    let mut solved = 0;
    for _ in 0..2_000 {
        let mut q = rng.joints(arm.limits());
        q[1] = 0.0;
        q[2] = t3 - FRAC_PI_2;
        assert!(arm.chain_points(&q).wrist.coords.xy().norm() < 1e-15);
        let target = arm.fk(&q);
        let sols = arm.ik(&target);
        check_solutions(&arm, &target, &sols);
        solved += !sols.is_empty() as usize;
    }
    assert_eq!(
        solved, 2_000,
        "the source configuration's pose is always reachable"
    );
}

#[test]
fn stretched_elbow_solves_and_beyond_it_nothing() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0005));
    for _ in 0..1_000 {
        let mut q = rng.joints(arm.limits());
        // θ3 = 0: upper arm and forearm in line; q2 >= 0 keeps the wrist centre ahead of the
        // shoulder, so the back-shoulder branch is no nearer to it.
        q[1] = rng.uniform(0.0, arm.limits().max[1]);
        q[2] = -FRAC_PI_2;
        let target = arm.fk(&q);
        let sols = arm.ik(&target);
        check_solutions(&arm, &target, &sols);
        assert!(!sols.is_empty());
        // One millimetre further along the stretched arm is out of reach for every branch.
        let c = arm.chain_points(&q);
        let out = (c.elbow - c.shoulder).normalize() * 1e-3;
        let beyond = Pose::from_parts((target.translation.vector + out).into(), target.rotation);
        let none = arm.ik(&beyond);
        assert!(none.is_empty(), "{:?}", none.as_slice());
        assert!(matches!(none.failure(), Some(IkFailure::OutOfReach { .. })));
    }
}

#[test]
fn unreachable_and_invalid_poses_give_no_solution() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0006));
    // The wrist centre is never farther than a1 + c2 + c3 = 0.81 m from (0, 0, c1).
    for _ in 0..10_000 {
        let dir = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        if dir.norm() < 1e-3 {
            continue;
        }
        let centre = Vector3::new(0.0, 0.0, 0.352) + dir.normalize() * rng.uniform(0.8101, 5.0);
        let rot = rng.rotation();
        let flange = centre + rot * Vector3::z() * 0.065;
        let sols = arm.ik(&Pose::from_parts(flange.into(), rot));
        assert!(sols.is_empty());
        let Some(IkFailure::OutOfReach { wrist_centre }) = sols.failure() else {
            panic!("{:?}", sols.failure());
        };
        assert!((Vector3::from(wrist_centre) - centre).norm() < 1e-12);
    }
    let mut nan = Pose::identity();
    nan.translation.vector.x = f64::NAN;
    assert_eq!(arm.ik(&nan).failure(), Some(IkFailure::NonFinitePose));
    assert!(arm.ik(&nan).is_empty());
}

#[test]
fn reachable_poses_outside_the_limits_fail_on_limits() {
    let arm = irb140();
    // J5 at 150° (limit 115°) bends the flange back towards the forearm; every other branch
    // would need |J5| beyond its limit as well (checked by the solver finding none).
    let q = [0.0, 0.0, 0.0, 0.0, 150f64.to_radians(), 0.0];
    assert!(!arm.limits().contains(&q));
    let sols = arm.ik(&arm.fk(&q));
    assert!(sols.is_empty(), "{:?}", sols.as_slice());
    assert_eq!(sols.failure(), Some(IkFailure::JointLimits { analytic: 8 }));
    // Widening the limits makes the source configuration appear.
    let mut wide = arm.limits().clone();
    wide.max[4] = 160f64.to_radians();
    let wide_arm = Arm::new(arm.opw().clone(), wide).unwrap();
    let sols = wide_arm.ik(&wide_arm.fk(&q));
    assert!(sols
        .iter()
        .any(|s| (0..6).all(|i| (s.joints[i] - q[i]).abs() < 1e-9)));
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let arm = irb140();
    let mut opw = arm.opw().clone();
    opw.c2 = 0.0;
    let err = Arm::new(opw, arm.limits().clone()).unwrap_err();
    assert!(err.to_string().contains("opw.c2"), "{err}");
    let mut limits = arm.limits().clone();
    limits.max[5] = limits.min[5] + 30.0;
    let err = Arm::new(arm.opw().clone(), limits).unwrap_err();
    assert!(err.to_string().contains("limits.max[5]"), "{err}");
}

#[test]
fn a_branch_mask_gives_the_full_solve_s_solutions_of_those_branches_bit_for_bit() {
    let arm = irb140();
    let mut rng = Rng(SplitMix64(0x5EED_0007));
    let (mut compared, mut nonempty) = (0usize, 0usize);
    for k in 0..20_000 {
        // Reachable poses from FK, and poses anywhere in a box around the arm (many out of
        // reach or out of the limits).
        let target = if k % 2 == 0 {
            arm.fk(&rng.joints(arm.limits()))
        } else {
            let t = Vector3::new(
                rng.uniform(-0.9, 0.9),
                rng.uniform(-0.9, 0.9),
                rng.uniform(-0.4, 1.2),
            );
            Pose::from_parts(t.into(), rng.rotation())
        };
        let full = arm.ik(&target);
        let mask = (rng.uniform(0.0, 256.0) as u8).max(1);
        let mut masked = IkSolutions::default();
        arm.ik_into_branches(&target, mask, &mut masked);
        let want: Vec<_> = full
            .iter()
            .filter(|s| mask >> s.branch.index() & 1 == 1)
            .collect();
        assert_eq!(masked.len(), want.len(), "mask {mask:#010b}");
        for (a, b) in masked.iter().zip(want) {
            assert_eq!(a.branch, b.branch);
            assert_eq!(a.joints.map(f64::to_bits), b.joints.map(f64::to_bits));
        }
        let mut all = IkSolutions::default();
        arm.ik_into_branches(&target, ALL_BRANCHES, &mut all);
        assert_eq!(all.as_slice(), full.as_slice());
        assert_eq!(all.failure(), full.failure());
        compared += 1;
        nonempty += (!masked.is_empty()) as usize;
    }
    assert!(
        nonempty > compared / 4,
        "{nonempty} of {compared} masked solves non-empty"
    );
}
