//! Elkan against Lloyd, and Lloyd against brute-force checks of its fixed point.

use super::*;
use crate::clusters::rng::SplitMix64;

/// Blobs of random spread in R^dim, optionally on an integer grid (many exactly equal
/// distances) and with every point repeated `copies` times.
fn blobs(n: usize, dim: usize, seed: u64, grid: bool, copies: usize) -> Points {
    let mut rng = SplitMix64::new(seed);
    let centres: Vec<Vec<f64>> = (0..6)
        .map(|_| (0..dim).map(|_| rng.next_f64() * 20.0 - 10.0).collect())
        .collect();
    let mut flat = Vec::new();
    for _ in 0..n {
        let c = &centres[rng.below(centres.len())];
        let spread = 0.2 + 3.0 * rng.next_f64();
        let row: Vec<f64> = c
            .iter()
            .map(|v| {
                let x = v + spread * (rng.next_f64() - 0.5);
                if grid {
                    x.round()
                } else {
                    x
                }
            })
            .collect();
        for _ in 0..copies {
            flat.extend_from_slice(&row);
        }
    }
    Points::from_flat(dim, flat)
}

fn assert_same(points: &Points, k: usize, seed: u64, cap: usize) -> (KMeansResult, KMeansResult) {
    assert_same_from(points, &kmeans_pp(points, k, seed), cap)
}

fn assert_same_from(points: &Points, init: &Points, cap: usize) -> (KMeansResult, KMeansResult) {
    let k = init.len();
    let lloyd = run(points, init, Algorithm::Lloyd, cap);
    let elkan = run(points, init, Algorithm::Elkan, cap);
    let what = format!(
        "n {} dim {} k {k} init {:?}",
        points.len(),
        points.dim(),
        &init.as_flat()[..init.dim()]
    );
    assert_eq!(lloyd.assignment, elkan.assignment, "{what}");
    assert_eq!(lloyd.centres, elkan.centres, "centres bit for bit: {what}");
    assert_eq!(lloyd.stats.iterations, elkan.stats.iterations, "{what}");
    assert_eq!(lloyd.stats.converged, elkan.stats.converged, "{what}");
    assert_eq!(lloyd.stats.reseeded, elkan.stats.reseeded, "{what}");
    let budget = (points.len() * init.len() * lloyd.stats.iterations) as u64;
    assert_eq!(lloyd.stats.point_centre_computed, budget);
    assert_eq!(
        elkan.stats.point_centre_computed + elkan.stats.point_centre_skipped,
        budget
    );
    (lloyd, elkan)
}

#[test]
fn elkan_equals_lloyd_on_random_data() {
    let mut skipped = 0.0;
    let mut runs = 0.0;
    for (dim, n) in [(1, 60), (2, 300), (3, 500), (12, 400), (30, 200)] {
        for seed in 0..4 {
            let points = blobs(n, dim, 100 + seed, false, 1);
            for k in [1, 2, 5, 17, n / 3, n - 1] {
                let (_, elkan) = assert_same(&points, k, seed, 300);
                if k > 2 {
                    skipped += elkan.stats.skipped_share();
                    runs += 1.0;
                }
            }
        }
    }
    // Not a speed test: a sign that the bounds do their job at all.
    assert!(
        skipped / runs > 0.3,
        "mean skipped share {}",
        skipped / runs
    );
}

#[test]
fn elkan_equals_lloyd_with_ties_and_duplicates() {
    for dim in [1, 2, 3, 5] {
        for seed in 0..5 {
            // Integer coordinates: distances tie exactly, so the tie rule decides assignments.
            let grid = blobs(150, dim, 7 + seed, true, 1);
            // Each point three times, k near the number of distinct points.
            let dup = blobs(40, dim, 70 + seed, seed % 2 == 0, 3);
            for k in [2, 3, 8, 25, 39, 41, 60, 119] {
                assert_same(&grid, k, seed, 300);
                assert_same(&dup, k, seed, 300);
            }
        }
    }
}

#[test]
fn elkan_equals_lloyd_from_poor_starts_with_empty_clusters() {
    // Centres drawn anywhere in a box three times wider than the data: many start empty, so the
    // empty-cluster rule runs often, also on data with duplicates.
    let mut reseeded = 0;
    for seed in 0..6 {
        let mut rng = SplitMix64::new(seed);
        for (dim, points) in [
            (2, blobs(300, 2, seed, false, 1)),
            (3, blobs(60, 3, seed, true, 4)),
        ] {
            for k in [3, 10, 30, 59] {
                let flat = (0..k * dim).map(|_| rng.next_f64() * 60.0 - 30.0).collect();
                let (lloyd, _) = assert_same_from(&points, &Points::from_flat(dim, flat), 300);
                reseeded += lloyd.stats.reseeded;
            }
        }
    }
    assert!(reseeded > 50, "the empty-cluster rule ran {reseeded} times");
}

#[test]
fn elkan_equals_lloyd_when_capped_early() {
    let points = blobs(500, 4, 3, false, 1);
    for cap in 1..6 {
        let (lloyd, _) = assert_same(&points, 20, 1, cap);
        assert!(lloyd.stats.iterations <= cap);
    }
}

#[test]
fn lloyd_fixed_point_is_nearest_centre_and_mean() {
    let points = blobs(400, 3, 42, false, 1);
    let init = kmeans_pp(&points, 9, 5);
    let result = run(&points, &init, Algorithm::Lloyd, 1000);
    assert!(result.stats.converged);
    let k = result.centres.len();
    for i in 0..points.len() {
        let d: Vec<f64> = (0..k)
            .map(|c| distance(points.row(i), result.centres.row(c)))
            .collect();
        let nearest = (0..k).fold(0, |b, c| if d[c] < d[b] { c } else { b });
        assert_eq!(result.assignment[i] as usize, nearest, "point {i}");
    }
    for c in 0..k {
        let members: Vec<usize> = (0..points.len())
            .filter(|&i| result.assignment[i] as usize == c)
            .collect();
        assert!(!members.is_empty(), "cluster {c} empty");
        for j in 0..3 {
            let mean =
                members.iter().map(|&i| points.row(i)[j]).sum::<f64>() / members.len() as f64;
            assert!((mean - result.centres.row(c)[j]).abs() < 1e-12);
        }
    }
}

#[test]
fn empty_cluster_takes_the_farthest_point_in_both() {
    // Two tight groups and one centre far from everything: it is nearest to nobody.
    let mut flat = Vec::new();
    for i in 0..10 {
        flat.extend_from_slice(&[i as f64 * 0.01, 0.0]);
        flat.extend_from_slice(&[5.0 + i as f64 * 0.01, 0.0]);
    }
    flat.extend_from_slice(&[5.5, 0.0]); // the point farthest from its group's mean
    let points = Points::from_flat(2, flat);
    let init = Points::from_flat(2, vec![0.0, 0.0, 5.0, 0.0, 100.0, 100.0]);
    for algorithm in [Algorithm::Lloyd, Algorithm::Elkan] {
        let r = run(&points, &init, algorithm, 100);
        assert!(r.stats.reseeded >= 1, "{algorithm:?}");
        assert_eq!(
            r.assignment[20], 2,
            "{algorithm:?}: the outlier got the empty cluster"
        );
        assert_eq!(r.centres.row(2), points.row(20));
        assert!(r.stats.converged);
    }
    let (lloyd, elkan) = (
        run(&points, &init, Algorithm::Lloyd, 100),
        run(&points, &init, Algorithm::Elkan, 100),
    );
    assert_eq!(
        (lloyd.assignment, lloyd.centres),
        (elkan.assignment, elkan.centres)
    );
}

#[test]
fn kmeans_pp_is_seeded_and_picks_distinct_points() {
    let points = blobs(300, 3, 1, false, 1);
    let a = kmeans_pp(&points, 12, 99);
    assert_eq!(a, kmeans_pp(&points, 12, 99));
    assert_ne!(a, kmeans_pp(&points, 12, 100));
    assert_eq!(a.len(), 12);
    for c in 0..a.len() {
        assert!(
            (0..points.len()).any(|i| points.row(i) == a.row(c)),
            "centre {c} is a point"
        );
        assert!((0..c).all(|b| a.row(b) != a.row(c)), "centre {c} repeated");
    }
    // Two distinct positions only: seeding stops at two centres.
    let two = Points::from_flat(1, [1.0, 1.0, 3.0, 3.0, 1.0].to_vec());
    assert_eq!(kmeans_pp(&two, 4, 0).len(), 2);
}

#[test]
fn equal_distances_go_to_the_lowest_index_in_both() {
    // After the first update the centres are -1.5 and 1.5, and the point 0, assigned to centre 1
    // so far, is exactly 1.5 from both: it must move to centre 0 in both algorithms.
    let points = Points::from_flat(1, vec![-1.5, 0.0, 3.0]);
    let init = Points::from_flat(1, vec![-1.5, 0.5]);
    for algorithm in [Algorithm::Lloyd, Algorithm::Elkan] {
        let r = run(&points, &init, algorithm, 100);
        assert_eq!(r.assignment, vec![0, 0, 1], "{algorithm:?}");
        assert_eq!(r.centres.as_flat(), &[-0.75, 3.0]);
    }
}

#[test]
fn elkan_equals_lloyd_on_small_integer_grids() {
    // Few distinct integer positions, many copies, k near their number: centres often sit on
    // grid points, so points at equal distances from two centres are common.
    for dim in [1, 2] {
        for seed in 0..20 {
            let mut rng = SplitMix64::new(seed);
            let flat: Vec<f64> = (0..120 * dim).map(|_| rng.below(7) as f64).collect();
            let points = Points::from_flat(dim, flat);
            for k in [3, 5, 7, 10, 14] {
                assert_same(&points, k, seed, 300);
            }
        }
    }
}
