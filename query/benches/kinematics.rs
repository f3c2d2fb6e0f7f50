//! Times FK, IK and the collision primitives on fixed seeded inputs and prints a table.
//!
//! Run: `cargo bench -p regrasp-query --bench kinematics`. Each figure is the median over seven
//! passes of the mean time per call over a fixed set of inputs.

use regrasp_query::cell::RobotModel;
use regrasp_query::collide::{capsule_capsule, capsule_obb, halfspace::HalfSpace, obb_obb};
use regrasp_query::kinematics::{Arm, IkSolutions};
use regrasp_query::math::{Point3, Pose, Quat, Vector3};
use regrasp_query::rng::SplitMix64;
use regrasp_query::shapes::{Capsule, Obb};
use std::hint::black_box;
use std::time::Instant;

/// The project's SplitMix64: the same inputs on every run.
struct Rng(SplitMix64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }
    fn point(&mut self, r: f64) -> Point3 {
        self.0.point(r)
    }
    fn rotation(&mut self) -> Quat {
        self.0.rotation()
    }
    fn obb(&mut self) -> Obb {
        let half = Vector3::new(
            self.uniform(0.02, 0.2),
            self.uniform(0.02, 0.2),
            self.uniform(0.02, 0.2),
        );
        Obb {
            pose: Pose::from_parts(self.point(0.2).coords.into(), self.rotation()),
            half,
        }
    }
    fn capsule(&mut self) -> Capsule {
        let a = self.point(0.3);
        Capsule {
            a,
            b: a + self.point(0.3).coords,
            radius: self.uniform(0.02, 0.1),
        }
    }
}

/// Median over seven passes of the mean time per call, µs; `f` runs one call on input `i`.
fn time_per_call(n: usize, mut f: impl FnMut(usize)) -> f64 {
    for i in 0..n.min(1000) {
        f(i); // warm caches and branch predictors
    }
    let mut passes: Vec<f64> = (0..7)
        .map(|_| {
            let start = Instant::now();
            for i in 0..n {
                f(i);
            }
            start.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .collect();
    passes.sort_by(f64::total_cmp);
    passes[3]
}

fn main() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/irb140.toml");
    let model = RobotModel::from_file(&path).expect("robot file");
    let arm = Arm::from_model(&model).expect("valid arm");
    let mut rng = Rng(SplitMix64(0xBE_4C4));
    let n = 20_000;
    let qs: Vec<[f64; 6]> = (0..n)
        .map(|_| std::array::from_fn(|j| rng.uniform(arm.limits().min[j], arm.limits().max[j])))
        .collect();
    let poses: Vec<Pose> = qs.iter().map(|q| arm.fk(q)).collect();
    let caps: Vec<Capsule> = (0..n).map(|_| rng.capsule()).collect();
    let boxes: Vec<Obb> = (0..n).map(|_| rng.obb()).collect();
    let others: Vec<Obb> = (0..n).map(|_| rng.obb()).collect();
    let table = HalfSpace::table(0.0);

    let mut rows: Vec<(&str, f64, String)> = Vec::new();
    let t = time_per_call(n, |i| {
        black_box(arm.fk(black_box(&qs[i])));
    });
    rows.push(("fk", t, String::new()));
    let t = time_per_call(n, |i| {
        black_box(arm.chain_points(black_box(&qs[i])));
    });
    rows.push(("chain_points", t, String::new()));
    let mut buf = IkSolutions::default();
    let t = time_per_call(n, |i| {
        arm.ik_into(black_box(&poses[i]), &mut buf);
        black_box(buf.len());
    });
    let per_pose = poses.iter().map(|p| arm.ik(p).len()).sum::<usize>() as f64 / n as f64;
    rows.push((
        "ik_into (reused buffer)",
        t,
        format!("{per_pose:.1} solutions per pose"),
    ));
    let t = time_per_call(n, |i| {
        black_box(arm.ik(black_box(&poses[i])));
    });
    rows.push(("ik (returns the set)", t, String::new()));

    let share = |hit: &dyn Fn(usize) -> bool| {
        let hits = (0..n).filter(|&i| hit(i)).count();
        format!("{:.0}% of pairs intersect", 100.0 * hits as f64 / n as f64)
    };
    let t = time_per_call(n, |i| {
        black_box(capsule_obb::intersects(&caps[i], &boxes[i], 0.01));
    });
    let note = share(&|i| capsule_obb::intersects(&caps[i], &boxes[i], 0.01));
    rows.push(("capsule_obb::intersects", t, note));
    let t = time_per_call(n, |i| {
        black_box(capsule_obb::distance(&caps[i], &boxes[i]));
    });
    rows.push(("capsule_obb::distance", t, String::new()));
    let t = time_per_call(n, |i| {
        black_box(obb_obb::intersects(&boxes[i], &others[i], 0.01));
    });
    let note = share(&|i| obb_obb::intersects(&boxes[i], &others[i], 0.01));
    rows.push(("obb_obb::intersects", t, note));
    let next = |i: usize| (i + 1) % n;
    let t = time_per_call(n, |i| {
        black_box(capsule_capsule::intersects(&caps[i], &caps[next(i)], 0.01));
    });
    let note = share(&|i| capsule_capsule::intersects(&caps[i], &caps[next(i)], 0.01));
    rows.push(("capsule_capsule::intersects", t, note));
    let t = time_per_call(n, |i| {
        black_box(table.intersects_obb(&boxes[i], 0.0));
    });
    rows.push(("HalfSpace::intersects_obb", t, String::new()));

    println!("{:<30} {:>10}  note", "operation", "µs/call");
    for (name, us, note) in rows {
        println!("{name:<30} {us:>10.4}  {note}");
    }
}
