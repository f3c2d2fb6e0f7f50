//! k-means on points in R^m: k-means++ seeding, Lloyd's iterations (the reference) and Elkan's
//! triangle-inequality acceleration (Elkan 2003), which gives the same result as Lloyd.
//!
//! Both algorithms run in one driver ([`run`]) that owns everything except the assignment step:
//! the centre update (a mean summed in point order), the rule for empty clusters and the stopping
//! test. Only the assignment differs, and both assignments pick, for every point, the centre with
//! the smallest [`distance`], the lowest centre index among equal distances. Elkan computes the
//! distances it cannot rule out with the same function as Lloyd, and rules a centre out only when
//! its bound proves that centre strictly farther (with a margin covering rounding, see
//! `elkan.rs`), so from the same start both give bit-identical assignments and centres at every
//! iteration.

mod elkan;
mod init;
mod lloyd;
mod points;
#[cfg(test)]
mod tests;

pub use init::kmeans_pp;
pub use points::{distance, distance_sq, Points};

/// Which assignment step the driver uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    /// Every point against every centre each iteration (the reference).
    Lloyd,
    /// Elkan's bounds skip the distances that cannot change the assignment.
    Elkan,
}

impl Algorithm {
    /// The name recorded in artifacts (`lloyd`, `elkan`).
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Lloyd => "lloyd",
            Algorithm::Elkan => "elkan",
        }
    }
}

/// Counters of one k-means run. A "point–centre" distance is one call of [`distance`] between a
/// point and a centre in an assignment step; Lloyd computes `n · k` of them per iteration, and
/// `point_centre_skipped` counts the ones Elkan's bounds made unnecessary out of that budget.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KMeansStats {
    /// Assignment steps run (the last one changed nothing when `converged`).
    pub iterations: usize,
    /// Whether the run stopped because an assignment step changed nothing (else: iteration cap).
    pub converged: bool,
    /// Point–centre distances computed in assignment steps.
    pub point_centre_computed: u64,
    /// Point–centre distances of the `n · k` per iteration budget that were not computed.
    pub point_centre_skipped: u64,
    /// Other distances: Elkan's centre–centre and centre-drift distances, and the point–centre
    /// distances of the empty-cluster rule (both algorithms).
    pub other_computed: u64,
    /// Clusters re-seeded by the empty-cluster rule.
    pub reseeded: usize,
}

impl KMeansStats {
    /// The share of the Lloyd budget of point–centre distances that was skipped, in [0, 1].
    pub fn skipped_share(&self) -> f64 {
        let total = self.point_centre_computed + self.point_centre_skipped;
        if total == 0 {
            0.0
        } else {
            self.point_centre_skipped as f64 / total as f64
        }
    }
}

/// The result of [`run`].
#[derive(Clone, Debug, PartialEq)]
pub struct KMeansResult {
    /// The cluster of each point, in `0..centres.len()`.
    pub assignment: Vec<u32>,
    /// The centres: the mean of each cluster's members (an empty cluster keeps its last centre).
    pub centres: Points,
    /// Counters.
    pub stats: KMeansStats,
}

/// What an assignment step works on.
struct Assignment<'a> {
    /// The points.
    points: &'a Points,
    /// The centres to assign them to.
    centres: &'a Points,
    /// Each point's cluster, updated in place.
    assignment: &'a mut [u32],
    /// True on the first call, when `assignment` holds no previous value.
    first: bool,
}

/// How the centres moved after an assignment step.
struct Moves<'a> {
    /// The points.
    points: &'a Points,
    /// The centres before.
    old: &'a Points,
    /// The centres after.
    new: &'a Points,
    /// Each point's cluster.
    assignment: &'a [u32],
    /// The points given a new cluster by the empty-cluster rule after the assignment step.
    moved: &'a [usize],
}

/// The assignment step of one algorithm, with the hooks its bookkeeping needs.
trait Assigner {
    /// Assigns every point to its nearest centre (lowest index on ties); `first` is true on the
    /// first call, when `assignment` holds no previous value. Returns how many points changed.
    fn assign(&mut self, step: Assignment<'_>, stats: &mut KMeansStats) -> usize;

    /// Centres moved from `old` to `new`; the points in `moved` were given a new cluster by the
    /// empty-cluster rule after the assignment step.
    fn centres_moved(&mut self, moves: Moves<'_>, stats: &mut KMeansStats);
}

/// Runs k-means from `initial` centres for at most `max_iterations` assignment steps.
///
/// Behaviour: alternate assignment (nearest centre, lowest index on ties) and update (each centre
/// becomes the mean of its members, summed in point order). When an update leaves a cluster empty,
/// the empty-cluster rule re-seeds it (see `reseed_empty`). Stops after an assignment step that
/// changes nothing, or after `max_iterations` steps (at least one); either way the returned
/// centres are the means of the returned assignment.
///
/// # Panics
/// When `initial` and `points` differ in dimension (a programming error).
///
/// Performance: Lloyd costs `n · k` distances per iteration; Elkan usually a small fraction of
/// that after the first iteration, plus `k²/2` centre–centre distances, and `n · k` lower bounds
/// of memory.
pub fn run(
    points: &Points,
    initial: &Points,
    algorithm: Algorithm,
    max_iterations: usize,
) -> KMeansResult {
    assert_eq!(
        points.dim(),
        initial.dim(),
        "centres of another dimension than the points"
    );
    let n = points.len();
    let k = initial.len();
    let mut stats = KMeansStats::default();
    let mut assignment = vec![0u32; n];
    let mut centres = initial.clone();
    if n == 0 || k == 0 {
        return KMeansResult {
            assignment,
            centres,
            stats,
        };
    }
    let mut assigner: Box<dyn Assigner> = match algorithm {
        Algorithm::Lloyd => Box::new(lloyd::Lloyd),
        Algorithm::Elkan => Box::new(elkan::Elkan::new(n, k)),
    };
    for iteration in 0..max_iterations.max(1) {
        let changed = assigner.assign(
            Assignment {
                points,
                centres: &centres,
                assignment: &mut assignment,
                first: iteration == 0,
            },
            &mut stats,
        );
        stats.iterations += 1;
        if changed == 0 {
            stats.converged = true;
            break;
        }
        let mut new = means(points, &assignment, &centres);
        let moved = reseed_empty(points, &mut assignment, &mut new, &centres, &mut stats);
        assigner.centres_moved(
            Moves {
                points,
                old: &centres,
                new: &new,
                assignment: &assignment,
                moved: &moved,
            },
            &mut stats,
        );
        centres = new;
    }
    KMeansResult {
        assignment,
        centres,
        stats,
    }
}

/// The mean of each cluster's members, summed in point order so that the bits do not depend on
/// anything but the assignment; an empty cluster keeps its centre from `previous`.
pub(crate) fn means(points: &Points, assignment: &[u32], previous: &Points) -> Points {
    let dim = points.dim();
    let k = previous.len();
    let mut sums = vec![0.0; k * dim];
    let mut counts = vec![0usize; k];
    for (i, &a) in assignment.iter().enumerate() {
        let a = a as usize;
        counts[a] += 1;
        for (s, v) in sums[a * dim..(a + 1) * dim].iter_mut().zip(points.row(i)) {
            *s += v;
        }
    }
    for c in 0..k {
        let row = &mut sums[c * dim..(c + 1) * dim];
        if counts[c] == 0 {
            row.copy_from_slice(previous.row(c));
        } else {
            let count = counts[c] as f64;
            row.iter_mut().for_each(|s| *s /= count);
        }
    }
    Points::from_flat(dim, sums)
}

/// The empty-cluster rule, the same for both algorithms: each empty cluster, in index order,
/// takes the point farthest from its own cluster's new mean (ties: lowest point index) among the
/// points at a positive distance whose cluster keeps at least one other member; then the means
/// are recomputed. A cluster for which no such point exists stays empty (this happens only when
/// the points have fewer distinct positions than there are centres). Returns the moved points.
fn reseed_empty(
    points: &Points,
    assignment: &mut [u32],
    centres: &mut Points,
    previous: &Points,
    stats: &mut KMeansStats,
) -> Vec<usize> {
    let k = centres.len();
    let mut counts = vec![0usize; k];
    assignment.iter().for_each(|&a| counts[a as usize] += 1);
    if counts.iter().all(|&c| c > 0) {
        return Vec::new();
    }
    let mut far: Vec<(f64, usize)> = (0..points.len())
        .map(|i| {
            (
                distance(points.row(i), centres.row(assignment[i] as usize)),
                i,
            )
        })
        .filter(|&(d, _)| d > 0.0)
        .collect();
    stats.other_computed += points.len() as u64;
    far.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut candidates = far.into_iter().map(|(_, i)| i);
    let mut moved = Vec::new();
    for c in 0..k {
        if counts[c] > 0 {
            continue;
        }
        let Some(i) = candidates.find(|&i| counts[assignment[i] as usize] > 1) else {
            break;
        };
        counts[assignment[i] as usize] -= 1;
        counts[c] = 1;
        assignment[i] = c as u32;
        moved.push(i);
        stats.reseeded += 1;
    }
    if !moved.is_empty() {
        *centres = means(points, assignment, previous);
    }
    moved
}
