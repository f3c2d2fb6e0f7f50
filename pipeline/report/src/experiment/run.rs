//! Running trials: one planner and one plan checker per worker thread (each caches what it
//! reads), every found plan re-checked, results collected in trial order so that they do not
//! depend on the number of threads (only the measured times do).

use super::trials::Trial;
use super::ExperimentError;
use crate::artifacts::results::TrialRow;
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::check::PlanChecker;
use regrasp_query::ids::PlacementId;
use regrasp_query::plan::FailureCode;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::support::{Support, SupportSet};
use std::path::Path;
use std::sync::Mutex;

/// One configuration of the study: an object planned with a support set and a grasp set.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Config {
    /// The object.
    pub object: String,
    /// The supports at the station.
    pub supports: SupportSet,
    /// k (0: every grasp).
    pub k: u32,
}

/// What a worker thread owns.
struct Worker {
    planner: Planner,
    checker: PlanChecker,
}

/// The trial runner over one database and cell.
pub struct Runner {
    pool: rayon::ThreadPool,
    workers: Vec<Mutex<Worker>>,
}

impl Runner {
    /// Opens one planner and one checker per thread (`threads` 0: one per core).
    /// The planners refuse a database built for another cell (its recorded digest).
    pub fn new(db: &Path, cell_path: &Path, threads: usize) -> Result<Runner, ExperimentError> {
        let cell = Cell::from_file(cell_path).map_err(regrasp_query::planner::QueryError::from)?;
        Runner::with_cell(db, &cell, threads)
    }

    /// A runner over a database built for `cell`, a cell that may exist only in memory (an
    /// ablation's variant of a cell file); refused when the database records another cell.
    pub fn with_cell(db: &Path, cell: &Cell, threads: usize) -> Result<Runner, ExperimentError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let mut workers = Vec::new();
        for _ in 0..pool.current_num_threads() {
            let planner = Planner::open_cell(db, cell.clone())?;
            let checker = PlanChecker::open(db, cell)?;
            workers.push(Mutex::new(Worker { planner, checker }));
        }
        Ok(Runner { pool, workers })
    }

    /// The number of worker threads.
    pub fn threads(&self) -> usize {
        self.workers.len()
    }

    /// The pool, for other parallel work of the experiment.
    pub fn pool(&self) -> &rayon::ThreadPool {
        &self.pool
    }

    fn worker(&self) -> std::sync::MutexGuard<'_, Worker> {
        let i = rayon::current_thread_index().unwrap_or(0) % self.workers.len();
        // A panic in another trial poisons nothing we rely on: the planner holds only caches.
        self.workers[i].lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The object names in the database, sorted.
    pub fn object_names(&self) -> Vec<String> {
        let mut w = self.worker();
        w.planner
            .db()
            .object_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// An object's plane placements and its k values (0 first).
    pub fn object_info(
        &self,
        object: &str,
    ) -> Result<(Vec<PlacementId>, Vec<u32>), ExperimentError> {
        let mut w = self.worker();
        let o = w
            .planner
            .db()
            .object(object)
            .map_err(regrasp_query::planner::QueryError::from)?;
        let planes = (0..o.placements.len() as u32)
            .filter(|&i| o.placements[i as usize].support == Support::Plane)
            .map(PlacementId)
            .collect();
        Ok((planes, o.ks.clone()))
    }

    /// Plans and checks every trial of one configuration; rows in trial order. `progress` is
    /// called once per finished trial (from any thread). The planners' caches are emptied
    /// afterwards, so memory holds one configuration's graphs at a time.
    pub fn run(
        &self,
        config: &Config,
        trials: &[Trial],
        progress: &(dyn Fn() + Sync),
    ) -> Vec<TrialRow> {
        let rows = self.pool.install(|| {
            trials
                .par_iter()
                .with_min_len(4)
                .map(|t| {
                    let row = self.run_one(config, t);
                    progress();
                    row
                })
                .collect()
        });
        for w in &self.workers {
            w.lock()
                .unwrap_or_else(|e| e.into_inner())
                .planner
                .db()
                .clear_cache();
        }
        rows
    }

    fn run_one(&self, c: &Config, t: &Trial) -> TrialRow {
        let req = PlanRequest {
            object: c.object.clone(),
            supports: c.supports,
            k: c.k,
            start: t.start,
            goal: t.goal,
        };
        let mut row = TrialRow {
            object: c.object.clone(),
            supports: c.supports.name(),
            k: c.k,
            grid: t.square,
            position: (t.start.x, t.start.y),
            trial: t.trial,
            start: (t.start.placement.0, t.start.yaw),
            goal: (t.goal.placement.0, t.goal.yaw),
            found: false,
            regrasps: None,
            reason: String::new(),
            detail: String::new(),
            latency_us: 0.0,
            load_us: 0.0,
            search_us: 0.0,
            lazy_checks: 0,
            re_searches: 0,
            steps: 0,
            checked_ok: false,
            check_error: String::new(),
            transit_us: 0.0,
            transit_failures: 0,
            planned_transits: 0,
            execution_time_s: None,
        };
        let mut w = self.worker();
        match w.planner.plan(&req) {
            Ok(plan) => {
                let tm = &plan.timing;
                row.latency_us = (tm.total_us - tm.load_us).max(0.0);
                (row.load_us, row.search_us, row.lazy_checks, row.re_searches) =
                    (tm.load_us, tm.search_us, tm.lazy_checks, tm.re_searches);
                row.found = plan.found;
                row.regrasps = plan.regrasps.filter(|_| plan.found);
                row.steps = plan.steps.len() as u32;
                (row.transit_us, row.transit_failures, row.planned_transits) =
                    (tm.transit_us, tm.transit_failures, tm.planned_transits);
                row.execution_time_s = plan.execution_time_s.filter(|_| plan.found);
                if plan.found {
                    match w.checker.check(&req, &plan) {
                        Ok(()) => row.checked_ok = true,
                        Err(e) => row.check_error = e,
                    }
                } else {
                    row.reason = plan.reason_code.map_or("unknown", failure_name).to_string();
                    row.detail = plan.reason.unwrap_or_default();
                }
            }
            Err(e) => {
                row.reason = "query_error".into();
                row.detail = e.to_string();
            }
        }
        row
    }
}

/// The failure code's name as in the plan's JSON.
pub fn failure_name(code: FailureCode) -> &'static str {
    match code {
        FailureCode::NoUsableGraspAtStart => "no_usable_grasp_at_start",
        FailureCode::NoUsableGraspAtGoal => "no_usable_grasp_at_goal",
        FailureCode::StartUnreachable => "start_unreachable",
        FailureCode::GoalUnreachable => "goal_unreachable",
        FailureCode::Disconnected => "disconnected",
    }
}
