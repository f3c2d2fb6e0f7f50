//! Stage-level tests: the clustering of grasp poses.

use super::*;
use crate::clusters::synthetic::box_grasps;
use regrasp_query::math::{Quat, Vector3};
use std::f64::consts::PI;

fn grasps(n: usize, seed: u64) -> (Vec<Pose>, f64) {
    let half = Vector3::new(0.02, 0.03, 0.015);
    (box_grasps(half, n, seed), 2.0 * half.norm())
}

fn with_algorithm(algorithm: Algorithm) -> ClusterParams {
    ClusterParams::default().with_algorithm(algorithm)
}

#[test]
fn elkan_equals_lloyd_on_grasp_sets() {
    for seed in 0..3 {
        let (poses, size) = grasps(600, seed);
        let lloyd =
            cluster_grasps(&poses, size, &DEFAULT_KS, &with_algorithm(Algorithm::Lloyd)).unwrap();
        let elkan =
            cluster_grasps(&poses, size, &DEFAULT_KS, &with_algorithm(Algorithm::Elkan)).unwrap();
        for (a, b) in lloyd.iter().zip(&elkan) {
            assert_eq!(a.assignment, b.assignment, "seed {seed} k {}", a.k);
            assert_eq!(a.representative, b.representative, "seed {seed} k {}", a.k);
            assert_eq!(
                a.distance_to_centre, b.distance_to_centre,
                "seed {seed} k {}",
                a.k
            );
            assert_eq!(a.stats.iterations, b.stats.iterations);
        }
    }
}

#[test]
fn representative_is_the_member_nearest_its_centre() {
    let (poses, size) = grasps(500, 8);
    let params = ClusterParams::default();
    let points = embed_poses(&poses, size, params.position_weight);
    for c in cluster_grasps(&poses, size, &DEFAULT_KS, &params).unwrap() {
        let clusters = c.representative.len();
        assert_eq!(
            clusters,
            c.k.min(poses.len()),
            "no empty cluster with distinct grasps"
        );
        for (cluster, &rep) in c.representative.iter().enumerate() {
            let members: Vec<usize> = (0..poses.len())
                .filter(|&i| c.assignment[i] as usize == cluster)
                .collect();
            assert!(members.contains(&rep), "k {} cluster {cluster}", c.k);
            // The centre again, by a sum in a different order, and every member's distance to it.
            let mut centre = [0.0; EMBED_DIM];
            for &i in members.iter().rev() {
                for (s, v) in centre.iter_mut().zip(points.row(i)) {
                    *s += v / members.len() as f64;
                }
            }
            let d = |i: usize| distance(points.row(i), &centre);
            for &i in &members {
                assert!((d(i) - c.distance_to_centre[i]).abs() < 1e-12);
                assert!(
                    d(rep) <= d(i) + 1e-12,
                    "k {} cluster {cluster}: {i} nearer than {rep}",
                    c.k
                );
            }
            // Ties go to the lowest index.
            let dist = &c.distance_to_centre;
            assert!(members
                .iter()
                .all(|&i| dist[rep] < dist[i] || (dist[rep] == dist[i] && rep <= i)));
        }
    }
}

#[test]
fn half_turned_grasps_cluster_the_same() {
    let (poses, size) = grasps(400, 2);
    let flipped: Vec<Pose> = poses
        .iter()
        .map(|p| {
            Pose::from_parts(
                p.translation,
                p.rotation * Quat::from_axis_angle(&Vector3::z_axis(), PI),
            )
        })
        .collect();
    let params = ClusterParams::default();
    for (a, b) in poses.iter().zip(&flipped) {
        assert!(grasp_distance(a, b, size, params.position_weight) < 1e-12);
    }
    let ks = [4, 16, 48];
    let a = cluster_grasps(&poses, size, &ks, &params).unwrap();
    let b = cluster_grasps(&flipped, size, &ks, &params).unwrap();
    for (a, b) in a.iter().zip(&b) {
        assert_eq!(a.assignment, b.assignment, "k {}", a.k);
    }
    // A half turn about x is a different grasp (the approach flips): distance √(1−s) n √3.
    let x_turn = Pose::from_parts(
        poses[0].translation,
        poses[0].rotation * Quat::from_axis_angle(&Vector3::x_axis(), PI),
    );
    let expected = (1.0 - params.position_weight).sqrt() * size * 3f64.sqrt();
    assert!(
        (grasp_distance(&poses[0], &x_turn, size, params.position_weight) - expected).abs() < 1e-12
    );
}

#[test]
fn small_k_cases_and_bad_inputs() {
    let (poses, size) = grasps(10, 4);
    let params = ClusterParams::default();
    let out = cluster_grasps(&poses, size, &[10, 50], &params).unwrap();
    for c in &out {
        assert_eq!(c.assignment, (0..10).collect::<Vec<u32>>());
        assert_eq!(c.representative, (0..10).collect::<Vec<usize>>());
        assert!(c.distance_to_centre.iter().all(|&d| d == 0.0));
    }
    let one = &cluster_grasps(&poses, size, &[1], &params).unwrap()[0];
    assert!(one.assignment.iter().all(|&a| a == 0));
    assert_eq!(one.representative.len(), 1);

    let none = cluster_grasps(&[], size, &DEFAULT_KS, &params).unwrap();
    assert_eq!(none.len(), DEFAULT_KS.len());
    assert!(none
        .iter()
        .all(|c| c.assignment.is_empty() && c.representative.is_empty()));

    assert_eq!(
        cluster_grasps(&poses, size, &[3, 0], &params),
        Err(ClusterError::ZeroK { position: 1 })
    );
    assert_eq!(
        cluster_grasps(&poses, 0.0, &[3], &params),
        Err(ClusterError::ObjectSize { value: 0.0 })
    );
    let mut bad = poses.clone();
    bad[7].translation.vector.x = f64::NAN;
    assert_eq!(
        cluster_grasps(&bad, size, &[3], &params),
        Err(ClusterError::NonFinitePose { index: 7 })
    );
    let bad_s = ClusterParams {
        position_weight: 0.6,
        ..params
    };
    assert_eq!(
        cluster_grasps(&poses, size, &[3], &bad_s),
        Err(ClusterError::PositionWeight { value: 0.6 })
    );
}

#[test]
fn duplicate_grasps_give_fewer_clusters_not_empty_ones() {
    let (mut poses, size) = grasps(3, 6);
    let copies = poses.clone();
    for _ in 0..4 {
        poses.extend_from_slice(&copies);
    }
    for c in cluster_grasps(&poses, size, &[2, 3, 5, 8], &ClusterParams::default()).unwrap() {
        assert_eq!(c.representative.len(), c.k.min(3), "k {}", c.k);
        for i in 0..poses.len() {
            assert_eq!(
                c.assignment[i],
                c.assignment[i % 3],
                "copies together, k {}",
                c.k
            );
        }
    }
}

#[test]
fn output_is_deterministic_across_runs_and_thread_counts() {
    let (poses, size) = grasps(800, 12);
    let params = ClusterParams::default();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| cluster_grasps(&poses, size, &DEFAULT_KS, &params).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(1));
    // A different seed gives a different (valid) clustering for a k > 1.
    let other = cluster_grasps(
        &poses,
        size,
        &[16],
        &ClusterParams {
            seed: 1.0,
            ..params
        },
    )
    .unwrap();
    assert_ne!(other[0].assignment, one[5].assignment);
}

/// The approach sectors, re-derived by another path: a grasp is in the top sector iff its world
/// approach is within 20° of straight down (angle by `acos`), else in the azimuth sector whose
/// bisector its horizontal approach is nearest (largest dot product).
#[test]
fn approach_sectors_agree_with_the_nearest_bisector() {
    let (poses, _) = grasps(400, 21);
    let mut rng = regrasp_query::rng::SplitMix64::new(5);
    let placements: Vec<Pose> = (0..6)
        .map(|_| Pose::from_parts(Vector3::zeros().into(), rng.rotation()))
        .collect();
    let usable: Vec<Vec<usize>> = (0..placements.len())
        .map(|p| (p..poses.len()).step_by(3).collect())
        .collect();
    for sectors in [1, 3, 4, 8] {
        let lists = approach_sectors(&poses, &placements, &usable, sectors);
        assert_eq!(lists.len(), placements.len() * (sectors + 1));
        let width = 2.0 * PI / sectors as f64;
        for (p, u) in usable.iter().enumerate() {
            let mine = &lists[p * (sectors + 1)..(p + 1) * (sectors + 1)];
            assert_eq!(mine.iter().map(Vec::len).sum::<usize>(), u.len());
            for &g in u {
                let a = placements[p].rotation * poses[g].rotation * Vector3::z();
                let expect = if (-a.z).clamp(-1.0, 1.0).acos() <= 20f64.to_radians() {
                    0
                } else {
                    let h = Vector3::new(a.x, a.y, 0.0).normalize();
                    1 + (0..sectors)
                        .max_by(|&i, &j| {
                            let bisector = |s: usize| {
                                let t = -PI + (s as f64 + 0.5) * width;
                                h.dot(&Vector3::new(t.cos(), t.sin(), 0.0))
                            };
                            bisector(i).total_cmp(&bisector(j))
                        })
                        .unwrap()
                };
                assert!(
                    mine[expect].contains(&g),
                    "sectors {sectors}, placement {p}, grasp {g}: not in sector {expect}"
                );
            }
        }
    }
    assert!(approach_sectors(&poses, &placements, &usable, 0).is_empty());
}

/// With coverage on, the grasp set keeps a usable grasp in every approach sector a plane
/// placement has one in, as well as min(coverage_min, usable) per placement; with sectors off
/// only the count holds, and the sectors cost extras.
#[test]
fn coverage_keeps_every_approach_sector_of_every_placement() {
    let (poses, size) = grasps(600, 3);
    let grasps: Vec<crate::grasps::Grasp> = poses
        .iter()
        .map(|&object_t_tcp| crate::grasps::Grasp {
            object_t_tcp,
            jaw_width: 0.03,
            contact_depth: 0.0,
            contacts: [regrasp_query::math::Point3::origin(); 2],
            normals: [Vector3::x(), -Vector3::x()],
            quality: 0.1,
            family: crate::grasps::GraspFamily::Facet,
            source: 0,
        })
        .collect();
    let mut rng = regrasp_query::rng::SplitMix64::new(9);
    let placements: Vec<Pose> = (0..5)
        .map(|_| Pose::from_parts(Vector3::zeros().into(), rng.rotation()))
        .collect();
    let usable: Vec<Vec<usize>> = (0..placements.len())
        .map(|p| (0..poses.len()).filter(|g| (g * 7 + p) % 5 < 2).collect())
        .collect();
    let input = ClusterInput {
        grasps: &grasps,
        plane_usable: &usable,
        plane_poses: &placements,
        object_size: size,
    };
    let mut extras = Vec::new();
    for sectors in [0.0, 4.0] {
        let params = ClusterParams {
            coverage_sectors: sectors,
            ..ClusterParams::default()
        };
        let out = run(&input, &[4, 24], &params).unwrap();
        for stored in &out.stored {
            let member = stored.member_mask();
            for u in &usable {
                let kept = u.iter().filter(|&&g| member[g]).count();
                assert!(kept >= 3.min(u.len()), "k {}", stored.k);
            }
            let lists = approach_sectors(&poses, &placements, &usable, 4);
            let missed = lists
                .iter()
                .filter(|l| !l.is_empty() && !l.iter().any(|&g| member[g]))
                .count();
            if sectors > 0.0 {
                assert_eq!(missed, 0, "k {}: a sector without a grasp", stored.k);
            } else if stored.k == 4 {
                assert!(
                    missed > 0,
                    "the test is too easy: k = 4 covers every sector"
                );
            }
            extras.push(stored.coverage.len());
        }
    }
    assert!(
        extras[2] > extras[0] && extras[3] >= extras[1],
        "{extras:?}"
    );
}
