//! The offline build cost per support (the paper's Table I, "build graph time"), measured by
//! re-running the pipeline's library functions in process: for each support, its placements,
//! their usable grasps and the reach checks at the station; for each support set, the graph of
//! the set's nodes (every k). The grasps and clusters, shared by every support, are read, not
//! recomputed, and are not counted.
//!
//! The same run assembles the object's whole graph ([`ObjectBuild::graph`]), as the graph stage
//! would from the artifacts, so small test databases are made by this very code.

use crate::artifacts::clusters::StoredClustering;
use crate::artifacts::placements::PlacementRow;
use crate::artifacts::reach::ReachRow;
use crate::graph::{build_graphs, station_nodes, ObjectGraph};
use crate::grasps::Grasp;
use crate::mesh::Validated;
use crate::placements::{gripper_placements, pin_placements, plane_placements, usable_grasps, GraspRef, Origin, Part, Placement, PlacementError, PlacementParams};
use crate::reach::{part_box, reach_rows, ReachError, ReachGrasp, ReachInput, ReachParams};
use regrasp_query::cell::Cell;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::support::{Support, SupportSet};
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
}

impl BuildTimes {
    /// The build time of a support set: its supports' placements, usable grasps and reach, plus
    /// its graph, s.
    pub fn set_total_s(&self, set: SupportSet) -> f64 {
        let own: f64 = Support::ALL.iter().filter(|s| set.contains(**s)).map(|s| self.supports[*s as usize].total_s()).sum();
        own + self.graph_s.iter().find(|(s, _)| *s == set).map_or(0.0, |(_, t)| *t)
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
}

fn secs(t: Instant) -> f64 {
    t.elapsed().as_secs_f64()
}

/// Builds one object support by support (see the module doc), with the stages' default
/// parameters. Placement ids come out in the placements stage's order: plane, pin, gripper.
pub fn build_object(cell: &Cell, name: &str, mesh_sha256: &str, solid: &Validated, grasps: &[Grasp], clusterings: &[StoredClustering]) -> Result<ObjectBuild, BuildError> {
    let pp = PlacementParams::default();
    let rp = ReachParams::default();
    let refs: Vec<GraspRef> = grasps.iter().enumerate().map(|(i, g)| GraspRef { id: GraspId(i as u32), object_t_tcp: g.object_t_tcp, jaw_width: g.jaw_width }).collect();
    let reach_grasps: Vec<ReachGrasp> = grasps.iter().map(|g| ReachGrasp { object_t_tcp: g.object_t_tcp, jaw_width: g.jaw_width }).collect();
    let t = Instant::now();
    let part = Part::new(&solid.mesh, &solid.mass, &pp)?;
    let part_s = secs(t);
    let pbox = part_box(&solid.mesh);
    let mut supports: [SupportBuild; 3] = Default::default();
    let (mut rows, mut usable, mut reach): (Vec<PlacementRow>, Vec<(PlacementId, GraspId)>, Vec<ReachRow>) = Default::default();
    for s in Support::ALL {
        let b = &mut supports[s as usize];
        let t = Instant::now();
        let placed: Vec<Placement> = match s {
            Support::Plane => plane_placements(&part, &pp).0,
            Support::Pin => pin_placements(&part, &cell.station, &pp).0,
            Support::Gripper => gripper_placements(&part, cell, &refs, &pp)?.0,
        };
        b.placements_s = part_s + secs(t);
        let t = Instant::now();
        let (pairs, _) = usable_grasps(cell, &placed, &refs, &pp)?;
        b.usable_s = secs(t);
        let own: Vec<PlacementRow> = placed.iter().map(|p| placement_row(p, grasps)).collect();
        let own_pairs: Vec<(PlacementId, GraspId)> = pairs.iter().map(|u| (PlacementId(u.placement), GraspId(u.grasp))).collect();
        let t = Instant::now();
        let input = ReachInput { placements: &own, usable: &own_pairs, grasps: &reach_grasps, part_box: pbox };
        let own_reach = reach_rows(cell, &input, &rp)?;
        b.reach_s = secs(t);
        (b.placements, b.usable, b.reach_rows) = (own.len(), own_pairs.len(), own_reach.len());
        b.feasible = own_reach.iter().filter(|r| r.reason.is_none()).count();
        // Renumber into the object's placement ids.
        let offset = rows.len() as u32;
        usable.extend(own_pairs.iter().map(|(p, g)| (PlacementId(p.0 + offset), *g)));
        reach.extend(own_reach.into_iter().map(|mut r| {
            r.placement = PlacementId(r.placement.0 + offset);
            r
        }));
        rows.extend(own);
    }
    let graph_s = SupportSet::PAPER
        .iter()
        .map(|&set| {
            let t = Instant::now();
            let mine: Vec<ReachRow> = reach.iter().filter(|r| set.contains(rows[r.placement.0 as usize].support)).cloned().collect();
            let (nodes, of_row) = station_nodes(&rows, &mine);
            let feasible: Vec<(u32, GraspId)> = mine.iter().zip(&of_row).filter(|(r, _)| r.reason.is_none()).map(|(r, &n)| (n, r.grasp)).collect();
            let graphs = build_graphs(&rows, grasps.len(), clusterings, &nodes, &feasible);
            std::hint::black_box(graphs);
            (set, secs(t))
        })
        .collect();
    let mass = solid.mass;
    let graph = ObjectGraph::assemble(
        name.to_string(),
        mesh_sha256.to_string(),
        solid.mesh.aabb(),
        mass.volume,
        mass.centre_of_mass,
        grasps.to_vec(),
        clusterings.to_vec(),
        rows,
        usable,
        reach,
    );
    Ok(ObjectBuild { times: BuildTimes { name: name.to_string(), supports, graph_s }, graph })
}

/// The stored row of a placement (as the placements stage writes it).
fn placement_row(p: &Placement, grasps: &[Grasp]) -> PlacementRow {
    let fixed_grasp = match p.origin {
        Origin::Grasp { grasp, .. } => Some(grasp),
        _ => None,
    };
    let stability = match (p.stability, fixed_grasp) {
        (Some(s), _) => s,
        (None, Some(g)) => grasps[g.0 as usize].quality,
        (None, None) => f64::NAN,
    };
    PlacementRow { support: p.support, fixed_grasp, station_t_object: p.station_t_object, stability }
}
