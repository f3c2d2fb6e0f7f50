//! The online planner: given an object, a support set, k and a task (start and goal poses on the
//! table, or as `crate::task` states them: a measured start, free or several goals), finds the
//! plan with the fewest regrasps.
//!
//! Behaviour:
//! 1. The graph of (object, supports, k) is read from the database once and cached.
//! 2. Start and goal become vertices of the upper layer (a measured start first snapped to its
//!    resting pose, `resolve`). The candidate grasps of an end on the table are the usable
//!    grasps of its plane placement in the k set (`placement_grasps`, valid wherever the
//!    placement sits on the table); those of a free goal pose are every grasp of the k set.
//!    Whether the arm can actually pick (or place) there is checked lazily, only for the grasps
//!    a found path uses, and remembered for the rest of the query.
//! 3. The search minimises the number of regrasps, then the IK branch changes (`cost`),
//!    assuming unchecked start and goal grasps feasible with no change.
//! 4. The found path is validated step by step (`validate`); any failing option is ruled out
//!    and the search runs again. Only a validated plan is returned. After 8 failed validations
//!    the ends are settled (`settle`): the answer is that of every candidate checked, though a
//!    candidate is checked only when a found path uses it.
//! 5. When no path remains, the reason is found by checking the remaining candidates: start
//!    unreachable, goal unreachable, or a graph that does not connect them.
//! 6. A validated path gets its transits (`crate::motion`): collision-checked joint paths from
//!    home to the first approach, between the steps and back home, and its timing. A transit
//!    that cannot be found rules out an option of the path as a failed validation does (the
//!    station option at the transit's station end, else the start or goal candidate; counted
//!    in `Timing::transit_failures`) and the search runs again.
//! 7. With several goals, steps 3-6 run for each, sharing the start's checks and the ruled-out
//!    station options; the best plan wins (`Planner::plan_task`): fewest regrasps, then the
//!    shortest execution time.
//!
//! Bad input (unknown object or k, a placement out of range or not on the plane, a NaN or
//! off-table pose) is a `QueryError`, not a plan.

mod checker;
pub mod cost;
mod ends;
mod layers;
mod programme;
#[cfg(test)]
mod programme_reference;
mod request;
mod resolve;
mod search;
#[cfg(test)]
mod search_tests;
pub mod tasks;
mod validate;

pub use checker::{CellPickCheck, CheckedPick, PickCheck, PickQuery, PickScene};
pub use request::{PlanRequest, QueryError, TablePose};
pub use resolve::FREE_GOAL_TABLE_SLACK;

use crate::cell::{Cell, CellDigests};
use crate::export::MotionSettings;
use crate::ids::{self, GraspSet};
use crate::kinematics::Arm;
use crate::motion::{PartModel, TransitPlanner};
use crate::plan::{self, FailureCode, GoalChoice, Plan, Timing};
use crate::store::GraphDb;
use crate::support::Support;
use crate::task::{GoalPose, StartPose, Task};
use ends::End;
use search::{search, Removed};
use std::time::Instant;
use validate::Ctx;

/// The planner: an open database, the cell, and a pick checker.
pub struct Planner<C: PickCheck = CellPickCheck> {
    db: GraphDb,
    cell: Cell,
    arm: Arm,
    checker: C,
    /// The transit planner; `None` plans without transits (`Planner::without_transits`).
    transit: Option<TransitPlanner>,
    settings: MotionSettings,
    /// Check every end candidate at once instead of settling the ends (`eager_end_checks`).
    eager_ends: bool,
}

fn micros(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e6
}

impl Planner<CellPickCheck> {
    /// Opens the database and the cell file, with the cell's real pick check.
    pub fn open(
        db_path: &std::path::Path,
        cell_path: &std::path::Path,
    ) -> Result<Self, QueryError> {
        Planner::open_cell(db_path, Cell::from_file(cell_path)?)
    }

    /// Opens the database for a cell already read (and perhaps changed in memory, as an ablation
    /// does), with the cell's real pick check. The database must have been built for this cell
    /// as it is now: its digest covers the values in memory (`Cell::digests`).
    pub fn open_cell(db_path: &std::path::Path, cell: Cell) -> Result<Self, QueryError> {
        let db = GraphDb::open(db_path)?;
        // A plan is only valid for the cell the graph was built with. A database without the
        // record (built by hand, e.g. test fixtures) is not checked.
        if let Some(recorded) = db.meta(CellDigests::CELL_KEY)? {
            let current = cell.digests()?.cell;
            if recorded != current {
                return Err(QueryError::CellMismatch {
                    db: db_path.to_path_buf(),
                    cell: cell.path.clone(),
                    recorded_file: db
                        .meta("cell_file")?
                        .unwrap_or_else(|| "cell file not recorded".into()),
                    recorded,
                    current,
                });
            }
        }
        let check = CellPickCheck::new(&cell)?;
        Planner::new(db, cell, check)
    }
}

impl<C: PickCheck> Planner<C> {
    /// A planner over an open database for a cell, with a pick checker.
    pub fn new(db: GraphDb, cell: Cell, checker: C) -> Result<Self, QueryError> {
        let arm = Arm::from_model(&cell.robot)?;
        let transit = Some(TransitPlanner::new(&cell)?);
        let settings = MotionSettings::for_cell(&cell)?;
        Ok(Planner {
            db,
            cell,
            arm,
            checker,
            transit,
            settings,
            eager_ends: false,
        })
    }

    /// The same planner without transits: plans keep the pick checks of their steps only, with
    /// no transits, timing or trajectory (as plans were before `crate::motion`; for studies of
    /// the graph alone, and tests whose checker is not the cell's).
    pub fn without_transits(mut self) -> Self {
        self.transit = None;
        self
    }

    /// The same planner checking every start and goal candidate at once where it would settle
    /// the ends, as it did before settled ends: the same plans with more pick checks. For the
    /// tests and measurements that compare the two.
    #[doc(hidden)]
    pub fn eager_end_checks(mut self) -> Self {
        self.eager_ends = true;
        self
    }

    /// The transit planner, if transits are planned.
    pub fn transit_planner(&self) -> Option<&TransitPlanner> {
        self.transit.as_ref()
    }

    /// The database.
    pub fn db(&mut self) -> &mut GraphDb {
        &mut self.db
    }

    /// The cell.
    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    /// Plans a task between two table poses (see the module documentation).
    ///
    /// Errors: bad input or an unreadable database (`QueryError`). A task without a plan is a
    /// `Plan` with `found: false` and a reason.
    pub fn plan(&mut self, req: &PlanRequest) -> Result<Plan, QueryError> {
        let mut plan = self.plan_task(&Task::of_request(req))?;
        (plan.start_end, plan.goal_choice) = (None, None);
        Ok(plan)
    }

    /// Plans a task as a cell states it (`crate::task`): the start a table pose or a measured pose
    /// (snapped to its resting pose), the goals table poses, yaw ranges or free poses. Returns
    /// the best plan over the goals (fewest regrasps, then branch changes, then joint travel;
    /// the first goal on a tie) with how the start and the chosen goal were understood.
    ///
    /// The goals share the start's lazy checks and the station options ruled out, so a set of
    /// n goals costs less than n plans.
    ///
    /// Errors: as `plan`, and a measured start that is not a resting pose, or a goal pose that
    /// is neither a resting pose nor clear of the cell (`QueryError::NotResting`,
    /// `QueryError::GoalNotClear`), each naming the nearest placement.
    pub fn plan_task(&mut self, task: &Task) -> Result<Plan, QueryError> {
        let t0 = Instant::now();
        if Support::ALL.iter().all(|s| !task.supports.contains(*s)) {
            return Err(QueryError::EmptySupports);
        }
        if let Some(reason) = task.tolerance.invalid() {
            return Err(QueryError::BadTolerance(reason));
        }
        // Table poses are checked before the database is read, as the request's numbers are.
        let goals: Vec<(u32, GoalPose)> = task
            .goals
            .iter()
            .enumerate()
            .flat_map(|(i, g)| g.expand().into_iter().map(move |e| (i as u32, e)))
            .collect();
        if let StartPose::Table(p) = &task.start {
            request::check_pose("start", p, &self.cell.table)?;
        }
        for (_, g) in &goals {
            if let GoalPose::Table(p) = g {
                request::check_pose("goal", p, &self.cell.table)?;
            }
        }
        let loaded = self
            .db
            .graph(&task.object, task.supports, GraspSet::from_k(task.k))?;
        let mut timing = Timing {
            cached: loaded.cached,
            load_us: if loaded.cached { 0.0 } else { micros(t0) },
            ..Timing::default()
        };
        let (object, graph) = (&*loaded.object, &*loaded.graph);
        let (mut start, start_end) =
            resolve::start(&self.cell, object, graph, &task.start, &task.tolerance)?;
        let ends = goals
            .iter()
            .map(|(i, g)| {
                resolve::goal(&self.cell, object, graph, task.supports, g, &task.tolerance)
                    .map(|(e, r)| (*i, e, r))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let ctx = Ctx {
            cell: &self.cell,
            arm: &self.arm,
            checker: &self.checker,
            object,
            graph,
            supports: task.supports,
            world_t_station: self.cell.station.world_t_station(),
            eager_ends: self.eager_ends,
        };
        let motion = self.transit.as_ref().map(|t| Motion {
            planner: t,
            settings: &self.settings,
        });
        let mut plan = Plan {
            found: false,
            object: task.object.clone(),
            supports: task.supports.name(),
            k: task.k,
            regrasps: None,
            branch_changes: None,
            joint_travel: None,
            steps: Vec::new(),
            reason: None,
            reason_code: None,
            timing: Timing::default(),
            start_end: Some(start_end),
            goal_choice: None,
            execution_time_s: None,
            transits: Vec::new(),
            trajectory: Vec::new(),
        };
        let candidates = ends.len() as u32;
        let mut removed = Removed::new();
        let mut best: Option<(Found, u32, plan::ResolvedEnd)> = None;
        let mut failures: Vec<(FailureCode, String)> = Vec::new();
        for (index, mut goal, resolved) in ends {
            match solve(
                &ctx,
                motion.as_ref(),
                &plan,
                &mut start,
                &mut goal,
                &mut removed,
                &mut timing,
            ) {
                Ok(found) => {
                    if best.as_ref().is_none_or(|(b, ..)| found.beats(b)) {
                        best = Some((found, index, resolved));
                    }
                }
                Err(failure) => failures.push(failure),
            }
        }
        match best {
            Some((found, index, end)) => {
                plan.found = true;
                plan.regrasps = Some(found.regrasps);
                plan.branch_changes = Some(found.branch_changes);
                plan.joint_travel = Some(found.joint_travel);
                plan.steps = found.steps;
                plan.transits = found.transits;
                plan.trajectory = found.trajectory;
                plan.execution_time_s = found.execution_time_s;
                plan.goal_choice = Some(GoalChoice {
                    index,
                    candidates,
                    end,
                });
            }
            None => {
                let (code, reason) = summarise(failures);
                (plan.reason_code, plan.reason) = (Some(code), Some(reason));
            }
        }
        timing.total_us = micros(t0);
        plan.timing = timing;
        Ok(plan)
    }
}

/// A validated plan to one goal.
struct Found {
    regrasps: u32,
    branch_changes: u32,
    joint_travel: f64,
    steps: Vec<crate::plan::Step>,
    transits: Vec<crate::plan::Transit>,
    trajectory: Vec<crate::plan::TrajectoryPoint>,
    execution_time_s: Option<f64>,
}

impl Found {
    /// Whether this plan beats `other` among goals: fewer regrasps, then a shorter execution
    /// time (when planned with transits), then fewer branch changes, then less joint travel
    /// (`total_cmp`: finite sums).
    fn beats(&self, other: &Found) -> bool {
        let time = |f: &Found| f.execution_time_s.unwrap_or(0.0);
        self.regrasps
            .cmp(&other.regrasps)
            .then(time(self).total_cmp(&time(other)))
            .then(self.branch_changes.cmp(&other.branch_changes))
            .then(self.joint_travel.total_cmp(&other.joint_travel))
            .is_lt()
    }
}

/// What the transits of a query need.
struct Motion<'a> {
    planner: &'a TransitPlanner,
    settings: &'a MotionSettings,
}

/// The search and validation loop for one goal (module documentation, steps 3-5).
fn solve<C: PickCheck>(
    ctx: &Ctx<C>,
    motion: Option<&Motion>,
    shell: &Plan,
    start: &mut End,
    goal: &mut End,
    removed: &mut Removed,
    timing: &mut Timing,
) -> Result<Found, (FailureCode, String)> {
    // Searches whose path went to validation, and all searches.
    let (mut validated, mut searches) = (0u32, 0u32);
    // How many candidates a settling check of the start and of the goal runs (`settle`).
    let mut batch = [1usize; 2];
    let result = loop {
        if let Some(failure) = no_candidates(start, goal) {
            break Err(failure);
        }
        let t = Instant::now();
        let found = search(ctx.graph, start, goal, removed);
        timing.search_us += micros(t);
        searches += 1;
        let t = Instant::now();
        let Some(path) = found else {
            let failure = classify(ctx, start, goal, timing);
            timing.validation_us += micros(t);
            break Err(failure);
        };
        if settle(ctx, &path, start, goal, &mut batch, timing) {
            timing.validation_us += micros(t);
            continue;
        }
        validated += 1;
        let steps = ctx.validate(&path, start, goal, removed, timing);
        if steps.is_none() && validated == SETTLE_AFTER {
            // Guessing has failed a few times: from now on the ends are settled, the searches
            // answering as if every candidate of both ends were checked. On a large graph
            // (k = 0) an optimistic search can otherwise fail validation dozens of times.
            for end in [&mut *start, &mut *goal] {
                end.settled = true;
                if ctx.eager_ends {
                    let all: Vec<usize> = (0..end.candidates.len()).collect();
                    ctx.check_slots(end, &all, timing);
                }
            }
        }
        timing.validation_us += micros(t);
        if let Some(steps) = steps {
            let mut found = Found {
                regrasps: path.hops.len() as u32 - 1,
                branch_changes: steps
                    .windows(2)
                    .filter(|w| w[0].branch != w[1].branch)
                    .count() as u32,
                joint_travel: joint_travel(&steps),
                steps,
                transits: Vec::new(),
                trajectory: Vec::new(),
                execution_time_s: None,
            };
            let Some(m) = motion else {
                break Ok(found);
            };
            let t = Instant::now();
            let done = transits(
                ctx, m, shell, &path, &mut found, start, goal, removed, timing,
            );
            timing.transit_us += micros(t);
            if done {
                break Ok(found);
            }
        }
    };
    timing.re_searches += searches.saturating_sub(1);
    result
}

/// Plans the transits of a validated path and times it. On success fills `found` and returns
/// true; when a transit cannot be found, rules out an option of the path (the station option at
/// the transit's station end, else the start or goal candidate) and returns false.
#[allow(clippy::too_many_arguments)]
fn transits<C: PickCheck>(
    ctx: &Ctx<C>,
    m: &Motion,
    shell: &Plan,
    path: &search::Path,
    found: &mut Found,
    start: &mut End,
    goal: &mut End,
    removed: &mut Removed,
    timing: &mut Timing,
) -> bool {
    use search::Vertex;
    // Step 2h picks at hops[h].from, step 2h + 1 places at hops[h].to, both with hops[h].grasp.
    let vertex_of = |step: usize| {
        let hop = &path.hops[step / 2];
        (
            if step.is_multiple_of(2) {
                hop.from
            } else {
                hop.to
            },
            hop.grasp,
        )
    };
    let fixed_widths: Vec<Option<f64>> = (0..found.steps.len())
        .map(|i| match vertex_of(i) {
            (Vertex::Station(n), _) => {
                let node = &ctx.graph.nodes[n as usize];
                ctx.object.placements[node.placement.0 as usize]
                    .fixed_grasp
                    .map(|f| ctx.object.grasps[f.0 as usize].jaw_width)
            }
            _ => None,
        })
        .collect();
    let part = PartModel {
        part_box: &ctx.object.part_box,
        fixed_widths: &fixed_widths,
    };
    let hits = m.planner.cache_hits();
    let result = m
        .planner
        .plan_steps(ctx.cell, ctx.supports, &part, &found.steps);
    timing.transit_cache_hits += (m.planner.cache_hits() - hits) as u32;
    match result {
        Ok(transits) => {
            timing.transit_checks += transits.iter().map(|t| t.checks).sum::<u32>();
            timing.planned_transits += transits
                .iter()
                .filter(|t| t.kind != crate::motion::TransitKind::Straight)
                .count() as u32;
            let mut plan = Plan {
                found: true,
                steps: std::mem::take(&mut found.steps),
                transits,
                ..shell.clone()
            };
            match crate::export::trajectory_with(&plan, ctx.cell, m.settings.clone()) {
                Ok(traj) => {
                    let mut durations = vec![0.0; plan.steps.len()];
                    let mut last = 0.0;
                    for w in &traj.waypoints {
                        if let Some(i) = w.step {
                            durations[i] += w.time - last;
                        }
                        last = w.time;
                    }
                    for (s, d) in plan.steps.iter_mut().zip(durations) {
                        s.duration_s = Some(d);
                    }
                    found.execution_time_s = Some(traj.duration());
                    found.trajectory = traj
                        .waypoints
                        .iter()
                        .map(|w| crate::plan::TrajectoryPoint {
                            t: w.time,
                            joints: w.joints,
                            gripper_width: w.gripper_width,
                            segment: w.segment.name().to_string(),
                            step: w.step.map(|i| i as u32),
                        })
                        .collect();
                }
                Err(e) => {
                    // The planner's own steps always export; a failure here is a bug worth
                    // seeing, not a plan to return.
                    panic!("a validated plan did not time: {e}");
                }
            }
            found.steps = plan.steps;
            found.transits = std::mem::take(&mut plan.transits);
            true
        }
        Err(f) => {
            timing.transit_failures += 1;
            timing.transit_checks += f.failure.checks;
            let n = found.steps.len();
            let reason = format!("transit: {}", f.failure.reason);
            // The option to rule out: the station end of the failing transit, else an end.
            let candidates: Vec<(Vertex, ids::GraspId)> = match (f.step, f.index) {
                (Some(s), _) => vec![vertex_of(s)],
                (None, 0) => vec![vertex_of(0)],
                (None, i) if i == n => vec![vertex_of(n - 1)],
                (None, i) if i % 2 == 1 => vec![vertex_of(i), vertex_of(i - 1)],
                (None, i) => vec![vertex_of(i)],
            };
            let station = candidates
                .iter()
                .find(|(v, _)| matches!(v, Vertex::Station(_)));
            match station.or(candidates.last()) {
                Some(&(Vertex::Station(node), g)) => {
                    timing.rejected_station_options += removed.insert((node, g)) as u32;
                }
                Some(&(v, g)) => {
                    let end = if v == Vertex::Start { start } else { goal };
                    if let Some(slot) = end.slot(g) {
                        end.status[slot] = ends::Status::Infeasible(reason);
                    }
                }
                None => {}
            }
            false
        }
    }
}

/// The failure of a task none of whose goals has a plan: with one goal, its failure; with
/// several, the commonest code (the first goal's on a tie) and each goal's reason.
fn summarise(failures: Vec<(FailureCode, String)>) -> (FailureCode, String) {
    if failures.len() == 1 {
        return failures.into_iter().next().expect("one failure");
    }
    let count = |c: FailureCode| failures.iter().filter(|(f, _)| *f == c).count();
    let code = failures
        .iter()
        .map(|(c, _)| *c)
        .max_by_key(|&c| {
            (
                count(c),
                std::cmp::Reverse(failures.iter().position(|(f, _)| *f == c)),
            )
        })
        .expect("a goal");
    let listed: Vec<String> = failures
        .iter()
        .take(5)
        .enumerate()
        .map(|(i, (_, r))| format!("goal pose {i}: {r}"))
        .collect();
    let more = if failures.len() > 5 {
        format!("; and {} more", failures.len() - 5)
    } else {
        String::new()
    };
    (
        code,
        format!(
            "no plan to any of the {} goal poses ({}{more})",
            failures.len(),
            listed.join("; ")
        ),
    )
}

/// After this many searches whose path failed validation, the start and the goal are settled.
const SETTLE_AFTER: u32 = 8;

/// A path of a settled end may only use checked candidates of it: checks the start and goal
/// grasps the path uses on settled ends, and says whether the path must be searched again (a
/// newly checked one is infeasible or adds branch changes). A path whose changes stay is the
/// one the search returns with every candidate checked: every other path costs at least as
/// much with more known, and the tie-break is a fixed order of paths (docs/architecture.md,
/// "Search and ties").
///
/// The start is checked first, the goal only when the path survives it. With each check the
/// end's next unchecked candidates in grasp order are checked too, `batch` of them (per end,
/// doubling whenever its check made the path be searched again): neighbouring grasps tend to
/// fail together, and the next searches would try them one by one (starting again from one
/// when the paths change length was tried: 10 % fewer checks but more searches and smaller,
/// less parallel batches, 7 % more time over the k = 0 tail tasks). For a direct path those are the candidates the other
/// end shares and has alive: only they can make another direct path, so proving that none is
/// feasible at both ends (before a path with a regrasp may be returned) checks the shared
/// candidates, not every candidate of both ends.
fn settle<C: PickCheck>(
    ctx: &Ctx<C>,
    path: &search::Path,
    start: &mut End,
    goal: &mut End,
    batch: &mut [usize; 2],
    timing: &mut Timing,
) -> bool {
    let grasps = [path.hops[0].grasp, path.hops[path.hops.len() - 1].grasp];
    let direct = path.hops.len() == 1;
    for (i, &grasp) in grasps.iter().enumerate() {
        let (end, other) = if i == 0 {
            (&mut *start, &*goal)
        } else {
            (&mut *goal, &*start)
        };
        let Some(slot) = end.slot(grasp).filter(|_| end.settled) else {
            continue;
        };
        if !matches!(end.status[slot], ends::Status::Unchecked) {
            continue;
        }
        // For a direct path, only the candidates the other end shares (alive) could give
        // another direct one.
        let relevant = |g: ids::GraspId| !direct || other.slot(g).is_some_and(|t| other.alive(t));
        let n = end.candidates.len();
        let unchecked: Vec<usize> = (0..n)
            .map(|j| (slot + j) % n)
            .filter(|&s| {
                matches!(end.status[s], ends::Status::Unchecked) && relevant(end.candidates[s])
            })
            .take(batch[i])
            .collect();
        ctx.check_slots(end, &unchecked, timing);
        // The other end is left unchecked when this one already rules the path out.
        if search::changes(ctx.graph, start, goal, path) != Some(path.changes) {
            batch[i] *= 2;
            return true;
        }
    }
    false
}

/// The joint travel of a plan's configuration sequence, rad.
fn joint_travel(steps: &[crate::plan::Step]) -> f64 {
    let seq: Vec<&[f64; 6]> = steps
        .iter()
        .flat_map(|s| match s.action {
            crate::plan::Action::Pick => [&s.approach_joints, &s.joints, &s.lift_joints],
            crate::plan::Action::Place => [&s.lift_joints, &s.joints, &s.approach_joints],
        })
        .collect();
    seq.windows(2)
        .map(|w| cost::joint_distance(w[0], w[1]))
        .sum()
}

/// The failure when an end has no candidate grasp at all.
fn no_candidates(start: &End, goal: &End) -> Option<(FailureCode, String)> {
    let msg = |end: &str, e: &End| {
        match e.placement {
        Some(p) => format!("no usable grasp at the {end}: plane placement {p} has no grasp in the k set whose gripper clears the table"),
        None => format!("no grasp at the {end}: the k set is empty"),
    }
    };
    if start.candidates.is_empty() {
        return Some((FailureCode::NoUsableGraspAtStart, msg("start", start)));
    }
    if goal.candidates.is_empty() {
        return Some((FailureCode::NoUsableGraspAtGoal, msg("goal", goal)));
    }
    None
}

/// Why no path exists: checks candidates until one is feasible at each end.
fn classify<C: PickCheck>(
    ctx: &Ctx<C>,
    start: &mut End,
    goal: &mut End,
    timing: &mut Timing,
) -> (FailureCode, String) {
    let mut reachable =
        |end: &mut End| (0..end.candidates.len()).any(|s| ctx.ensure_checked(end, s, timing));
    let (s_ok, g_ok) = (reachable(start), reachable(goal));
    let unreachable = |name: &str, e: &End| {
        let why = e
            .commonest_reason()
            .map(|(r, n)| format!(" (commonest reason: {r}, {n} of {})", e.candidates.len()))
            .unwrap_or_default();
        format!("{name} unreachable: none of the {} candidate grasps of {} is feasible at the {name} pose{why}", e.candidates.len(), e.describe())
    };
    if !s_ok {
        return (FailureCode::StartUnreachable, unreachable("start", start));
    }
    if !g_ok {
        return (FailureCode::GoalUnreachable, unreachable("goal", goal));
    }
    let g = ctx.graph;
    (
        FailureCode::Disconnected,
        format!(
            "graph disconnected: start and goal are both reachable, but no sequence of station placements of {} at k = {} connects them ({} station nodes)",
            g.supports.name(),
            g.grasps.k(),
            g.nodes.len()
        ),
    )
}
