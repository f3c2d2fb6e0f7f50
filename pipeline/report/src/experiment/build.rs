//! The offline build cost per support (the paper's Table I, "build graph time"), measured by
//! re-running the pipeline's library functions in process: for each support, its placements,
//! their usable grasps and the reach checks at the station; for each support set, the graph of
//! the set's nodes (every k). The grasps and clusters, shared by every support, are read, not
//! recomputed, and are not counted.
//!
//! The same run assembles the object's whole graph ([`ObjectBuild::graph`]), as the graph stage
//! would from the artifacts, so small test databases are made by this very code.

use crate::artifacts::reach::ReachColumns;
use crate::clusters::StoredClustering;
use crate::graph::{build_graphs, Node, ObjectGraph};
use crate::grasps::Grasp;
use crate::mesh::Validated;
use crate::placements::PlacementRow;
use crate::placements::{
    place_on, usable_grasps, usable_pairs, GraspRef, Part, PlacementError, PlacementParams,
};
use crate::reach::ReachRow;
use crate::reach::{reach_rows, ReachError, ReachGrasp, ReachInput, ReachParams};
use crate::stage::timings::StageTimes;
use regrasp_query::cell::Cell;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::support::{Support, SupportSet};
use std::collections::BTreeMap;
use std::time::Instant;

/// The cost of one support for one object, s, and what it produced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SupportBuild {
    /// Preparing the part (hull, facets; shared, counted in every support) and finding the
    /// support's placements.
    pub placements_s: f64,
    /// Usable grasps of those placements.
    pub usable_s: f64,
    /// Reach checks at the station.
    pub reach_s: f64,
    /// Placements.
    pub placements: usize,
    /// Usable (placement, grasp) pairs.
    pub usable: usize,
    /// Reach rows, and how many are feasible.
    pub reach_rows: usize,
    /// Feasible reach rows.
    pub feasible: usize,
}

impl SupportBuild {
    /// Total, s.
    pub fn total_s(&self) -> f64 {
        self.placements_s + self.usable_s + self.reach_s
    }
}

/// One object's build times: per support (in `Support::ALL` order) and the graph time of each of
/// the paper's support sets.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildTimes {
    /// The object.
    pub name: String,
    /// Per support.
    pub supports: [SupportBuild; 3],
    /// Per support set of `SupportSet::PAPER`: building its graph (nodes and edges, every k), s.
    pub graph_s: Vec<(SupportSet, f64)>,
    /// Whether the reach times are the reach stage's own (`reach.times.json`), not a re-run's.
    pub reach_by_stage: bool,
}

impl BuildTimes {
    /// The build time of a support set: its supports' placements, usable grasps and reach, plus
    /// its graph, s.
    pub fn set_total_s(&self, set: SupportSet) -> f64 {
        let own: f64 = Support::ALL
            .iter()
            .filter(|s| set.contains(**s))
            .map(|s| self.supports[*s as usize].total_s())
            .sum();
        own + self
            .graph_s
            .iter()
            .find(|(s, _)| *s == set)
            .map_or(0.0, |(_, t)| *t)
    }
}

/// One object's build: its times and the assembled graph.
#[derive(Clone, Debug)]
pub struct ObjectBuild {
    /// The times.
    pub times: BuildTimes,
    /// The whole graph (every support), as the graph stage stores it.
    pub graph: ObjectGraph,
}

/// Why a build failed.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The placements stage refused its input.
    #[error(transparent)]
    Placements(#[from] PlacementError),
    /// The reach stage refused its input.
    #[error(transparent)]
    Reach(#[from] ReachError),
    /// The reach stage's rows of a support are not those its times were measured with.
    #[error("reach.parquet holds {rows} {support} rows ({feasible} feasible) for the placements recomputed here, but reach.times.json timed {timed:?} (rerun `make reach`)")]
    StageMismatch {
        /// The support.
        support: &'static str,
        /// Rows found.
        rows: u64,
        /// Feasible rows found.
        feasible: u64,
        /// (rows, feasible) in the times file.
        timed: (u64, u64),
    },
}

fn secs(t: Instant) -> f64 {
    t.elapsed().as_secs_f64()
}

/// What the reach rows of a support leave for the graph: the node keys (placement, sample) with
/// their yaw, and the feasible (placement, sample, grasp) triples (a few bytes per row, so the
/// largest objects' tens of millions of rows need not stay in memory).
#[derive(Default)]
struct Lean {
    keys: BTreeMap<(u32, u32), f64>,
    feasible: Vec<(u32, u32, GraspId)>,
}

/// Builds one object support by support (see the module doc) and assembles its whole graph,
/// keeping every reach row (for small objects: the tests' databases).
pub fn build_object(
    cell: &Cell,
    name: &str,
    mesh_sha256: &str,
    solid: &Validated,
    grasps: &[Grasp],
    clusterings: &[StoredClustering],
) -> Result<ObjectBuild, BuildError> {
    build_object_with(
        cell,
        &Params::default(),
        name,
        mesh_sha256,
        solid,
        grasps,
        clusterings,
        None,
    )
}

/// The stage parameters a build uses (the stages' defaults unless an ablation changes them).
#[derive(Clone, Debug, Default)]
pub struct Params {
    /// The placements stage's.
    pub placements: PlacementParams,
    /// The reach stage's.
    pub reach: ReachParams,
}

/// [`build_object`] with the given stage parameters, and, when `only` is given, for the grasps
/// it marks only (`only[g]`): robot grasps at every placement, and the fixed gripper's holds, are
/// restricted to them, so reach is checked for those grasps alone. A graph built for the grasp set
/// of one k with `only` = that set has the same graph at that k as the whole build (the graph of
/// k keeps only its set's grasps and the gripper placements held by them).
#[allow(clippy::too_many_arguments)]
pub fn build_object_with(
    cell: &Cell,
    params: &Params,
    name: &str,
    mesh_sha256: &str,
    solid: &Validated,
    grasps: &[Grasp],
    clusterings: &[StoredClustering],
    only: Option<&[bool]>,
) -> Result<ObjectBuild, BuildError> {
    let mut kept = Some(Kept::default());
    let times = run(
        cell,
        params,
        name,
        solid,
        grasps,
        clusterings,
        only,
        &mut kept,
        ReachTiming::Rerun,
    )?;
    let k = kept.expect("kept above");
    let mass = solid.mass;
    let graph = ObjectGraph::assemble(
        name.to_string(),
        mesh_sha256.to_string(),
        solid.mesh.aabb(),
        mass.volume,
        mass.centre_of_mass,
        grasps.to_vec(),
        clusterings.to_vec(),
        k.rows,
        k.usable,
        ReachColumns::from_rows(&k.reach),
    );
    Ok(ObjectBuild { times, graph })
}

/// Where the reach checks' rows and times come from.
#[derive(Clone, Copy)]
pub enum ReachTiming<'a> {
    /// Re-run the checks in process and time them.
    Rerun,
    /// The reach stage's: its rows (`reach.parquet`, outcomes only; placement ids of the
    /// placements stage, which this build recomputes in the same order) and the times it measured
    /// while checking them (`reach.times.json`).
    Stage {
        /// The rows.
        rows: &'a [ReachRow],
        /// The times.
        times: &'a StageTimes,
    },
}

/// Times the build of one object support by support (see the module doc), keeping only what the
/// graph needs of the reach rows.
pub fn time_object(
    cell: &Cell,
    name: &str,
    solid: &Validated,
    grasps: &[Grasp],
    clusterings: &[StoredClustering],
    reach: ReachTiming<'_>,
) -> Result<BuildTimes, BuildError> {
    run(
        cell,
        &Params::default(),
        name,
        solid,
        grasps,
        clusterings,
        None,
        &mut None,
        reach,
    )
}

/// The rows [`build_object`] keeps.
#[derive(Default)]
struct Kept {
    rows: Vec<PlacementRow>,
    usable: Vec<(PlacementId, GraspId)>,
    reach: Vec<ReachRow>,
}

#[allow(clippy::too_many_arguments)]
fn run(
    cell: &Cell,
    params: &Params,
    name: &str,
    solid: &Validated,
    grasps: &[Grasp],
    clusterings: &[StoredClustering],
    only: Option<&[bool]>,
    kept: &mut Option<Kept>,
    reach: ReachTiming<'_>,
) -> Result<BuildTimes, BuildError> {
    let (pp, rp) = (&params.placements, &params.reach);
    let keep = |r: &GraspRef| only.is_none_or(|o| o[r.id.0 as usize]);
    let refs: Vec<GraspRef> = GraspRef::all(grasps).into_iter().filter(keep).collect();
    let fixed: Vec<GraspRef> = GraspRef::fixed_holds(grasps)
        .into_iter()
        .filter(keep)
        .collect();
    let reach_grasps = ReachGrasp::of(grasps);
    let t = Instant::now();
    let part = Part::new(&solid.mesh, &solid.mass, pp)?;
    let part_s = secs(t);
    let mut supports: [SupportBuild; 3] = Default::default();
    let mut rows: Vec<PlacementRow> = Vec::new();
    let mut lean = Lean::default();
    for s in Support::ALL {
        let b = &mut supports[s as usize];
        let t = Instant::now();
        let placed = place_on(&part, cell, s, &fixed, pp)?;
        b.placements_s = part_s + secs(t);
        let t = Instant::now();
        let (pairs, _) = usable_grasps(cell, &placed, &refs, pp)?;
        b.usable_s = secs(t);
        let own: Vec<PlacementRow> = placed.iter().map(|p| p.row(grasps)).collect();
        let own_pairs = usable_pairs(&pairs);
        // Renumber into the object's placement ids (plane, pin, gripper: the stage's order).
        let offset = rows.len() as u32;
        let own_reach = match reach {
            ReachTiming::Rerun => {
                let t = Instant::now();
                let input = ReachInput::new(&own, &own_pairs, &reach_grasps, &solid.mesh);
                let own_reach = reach_rows(cell, &input, rp)?;
                b.reach_s = secs(t);
                own_reach
            }
            ReachTiming::Stage {
                rows: stage_rows,
                times,
            } => {
                b.reach_s = times.of(s).main_s;
                let range = offset..offset + own.len() as u32;
                let mine: Vec<ReachRow> = stage_rows
                    .iter()
                    .filter(|r| range.contains(&r.placement.0))
                    .map(|r| ReachRow {
                        placement: PlacementId(r.placement.0 - offset),
                        ..r.clone()
                    })
                    .collect();
                // The stage's rows of this support must be the ones its times were measured with.
                let feasible = mine.iter().filter(|r| r.reason.is_none()).count() as u64;
                if (mine.len() as u64, feasible) != (times.of(s).rows, times.of(s).kept) {
                    return Err(BuildError::StageMismatch {
                        support: s.name(),
                        rows: mine.len() as u64,
                        feasible,
                        timed: (times.of(s).rows, times.of(s).kept),
                    });
                }
                mine
            }
        };
        (b.placements, b.usable, b.reach_rows) = (own.len(), own_pairs.len(), own_reach.len());
        b.feasible = own_reach.iter().filter(|r| r.reason.is_none()).count();
        for r in &own_reach {
            let p = r.placement.0 + offset;
            lean.keys.entry((p, r.sample)).or_insert(r.yaw);
            if r.reason.is_none() {
                lean.feasible.push((p, r.sample, r.grasp));
            }
        }
        if let Some(k) = kept.as_mut() {
            k.usable.extend(
                own_pairs
                    .iter()
                    .map(|(p, g)| (PlacementId(p.0 + offset), *g)),
            );
            k.reach.extend(own_reach.into_iter().map(|mut r| {
                r.placement = PlacementId(r.placement.0 + offset);
                r
            }));
            k.rows.extend(own.iter().cloned());
        }
        rows.extend(own);
    }
    let graph_s = SupportSet::PAPER
        .iter()
        .map(|&set| {
            let t = Instant::now();
            let (nodes, feasible) = set_nodes(&rows, &lean, set);
            std::hint::black_box(build_graphs(
                &rows,
                grasps.len(),
                clusterings,
                &nodes,
                &feasible,
            ));
            (set, secs(t))
        })
        .collect();
    Ok(BuildTimes {
        name: name.to_string(),
        supports,
        graph_s,
        reach_by_stage: matches!(reach, ReachTiming::Stage { .. }),
    })
}

/// The station nodes of a support set's placements, in (placement, sample) order as the graph
/// stage numbers them (`graph::station_nodes`), and the feasible (node, grasp) pairs.
fn set_nodes(
    rows: &[PlacementRow],
    lean: &Lean,
    set: SupportSet,
) -> (Vec<Node>, Vec<(u32, GraspId)>) {
    let mut index = BTreeMap::new();
    let mut nodes = Vec::new();
    for (&(p, sample), &yaw) in lean
        .keys
        .iter()
        .filter(|((p, _), _)| set.contains(rows[*p as usize].support))
    {
        index.insert((p, sample), nodes.len() as u32);
        nodes.push(Node {
            placement: PlacementId(p),
            sample,
            yaw,
            support: rows[p as usize].support,
        });
    }
    let feasible = lean
        .feasible
        .iter()
        .filter_map(|&(p, s, g)| index.get(&(p, s)).map(|&n| (n, g)))
        .collect();
    (nodes, feasible)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::station_nodes;

    /// The lean node grouping of the timing path gives the graph stage's nodes and graphs.
    #[test]
    fn lean_nodes_match_the_graph_stage() {
        let dir = tempfile::tempdir().unwrap();
        let (_, build) = super::super::tests_fixture::bar_db(dir.path());
        let g = &build.graph;
        let mut lean = Lean::default();
        let rows = g.reach.rows();
        for r in &rows {
            lean.keys.entry((r.placement.0, r.sample)).or_insert(r.yaw);
            if r.reason.is_none() {
                lean.feasible.push((r.placement.0, r.sample, r.grasp));
            }
        }
        let all = SupportSet::of(&Support::ALL);
        let (nodes, feasible) = set_nodes(&g.placements, &lean, all);
        let (want, of_row) = station_nodes(&g.placements, &g.reach);
        assert_eq!(nodes, want);
        let want_feasible: Vec<(u32, GraspId)> = rows
            .iter()
            .zip(&of_row)
            .filter(|(r, _)| r.reason.is_none())
            .map(|(r, &n)| (n, r.grasp))
            .collect();
        assert_eq!(feasible, want_feasible);
        assert_eq!(
            build_graphs(
                &g.placements,
                g.grasps.len(),
                &g.clusterings,
                &nodes,
                &feasible
            ),
            g.graphs
        );
        // A smaller set keeps only its supports' nodes.
        let plane = SupportSet::of(&[Support::Plane]);
        let (mine, _) = set_nodes(&g.placements, &lean, plane);
        assert!(!mine.is_empty() && mine.iter().all(|n| n.support == Support::Plane));
        assert_eq!(
            mine.len(),
            want.iter().filter(|n| n.support == Support::Plane).count()
        );
    }
}
