//! Benchmark of the clusters stage on seeded synthetic grasp sets (boxes of 3–8 cm, 1,000–3,000
//! grasps each): time of the stage per object for all default k, and Elkan against Lloyd per k
//! (time, iterations, share of point–centre distances Elkan skipped).
//!
//! Run: `cargo bench -p regrasp-pipeline --bench clusters`

use regrasp_pipeline::clusters::kmeans::{self, Algorithm};
use regrasp_pipeline::clusters::rng::SplitMix64;
use regrasp_pipeline::clusters::synthetic::box_grasps;
use regrasp_pipeline::clusters::{cluster_grasps, embed_poses, ClusterParams, DEFAULT_KS};
use regrasp_query::math::Vector3;
use std::time::Instant;

fn main() {
    let params = ClusterParams::default();
    let mut rng = SplitMix64::new(2024);
    let objects: Vec<(Vector3, usize)> = (0..8)
        .map(|_| {
            let half = Vector3::from_fn(|_, _| 0.015 + 0.025 * rng.next_f64());
            (half, 1000 + rng.below(2001))
        })
        .collect();
    println!("rayon threads: {}", rayon::current_num_threads());

    // The stage as the binary will call it: Elkan, the k runs in parallel.
    let mut stage_total = 0.0;
    for (o, &(half, n)) in objects.iter().enumerate() {
        let poses = box_grasps(half, n, o as u64);
        let size = 2.0 * half.norm();
        let start = Instant::now();
        let out = cluster_grasps(&poses, size, &DEFAULT_KS, &params).expect("valid input");
        let t = start.elapsed().as_secs_f64();
        stage_total += t;
        let skipped: u64 = out.iter().map(|c| c.stats.point_centre_skipped).sum();
        let computed: u64 = out.iter().map(|c| c.stats.point_centre_computed).sum();
        println!(
            "object {o}: {n:5} grasps, box {:.0}x{:.0}x{:.0} mm: all k in {:7.1} ms, Elkan skipped {:.1}%",
            2e3 * half.x,
            2e3 * half.y,
            2e3 * half.z,
            1e3 * t,
            100.0 * skipped as f64 / (skipped + computed).max(1) as f64
        );
    }
    println!(
        "stage total, 8 objects x {} k: {:.1} ms\n",
        DEFAULT_KS.len(),
        1e3 * stage_total
    );

    // Elkan against Lloyd from the same start, one thread, per k over all objects.
    println!(
        "   k | Lloyd ms | Elkan ms | speed-up | iterations | Elkan skipped | other dist/iter"
    );
    let (mut lloyd_all, mut elkan_all) = (0.0, 0.0);
    for &k in &DEFAULT_KS {
        let (mut tl, mut te, mut iters, mut skipped, mut budget, mut other) =
            (0.0, 0.0, 0, 0u64, 0u64, 0u64);
        for (o, &(half, n)) in objects.iter().enumerate() {
            let poses = box_grasps(half, n, o as u64);
            let points = embed_poses(&poses, 2.0 * half.norm(), params.position_weight);
            let init = kmeans::kmeans_pp(&points, k, params.seed_for(k));
            let start = Instant::now();
            let lloyd = kmeans::run(&points, &init, Algorithm::Lloyd, params.max_iterations());
            tl += start.elapsed().as_secs_f64();
            let start = Instant::now();
            let elkan = kmeans::run(&points, &init, Algorithm::Elkan, params.max_iterations());
            te += start.elapsed().as_secs_f64();
            assert_eq!(
                lloyd.assignment, elkan.assignment,
                "object {o} k {k}: Elkan differs"
            );
            iters += elkan.stats.iterations;
            skipped += elkan.stats.point_centre_skipped;
            budget += lloyd.stats.point_centre_computed;
            other += elkan.stats.other_computed;
        }
        lloyd_all += tl;
        elkan_all += te;
        println!(
            "{k:4} | {:8.2} | {:8.2} | {:7.1}x | {:10} | {:12.1}% | {:8.0}",
            1e3 * tl,
            1e3 * te,
            tl / te.max(1e-12),
            iters,
            100.0 * skipped as f64 / budget.max(1) as f64,
            other as f64 / iters.max(1) as f64
        );
    }
    println!(
        "all k, 8 objects, one thread: Lloyd {:.1} ms, Elkan {:.1} ms",
        1e3 * lloyd_all,
        1e3 * elkan_all
    );
}
