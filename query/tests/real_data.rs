//! Random plans pass the independent checker: on the database `REGRASP_CHECK_DB` names (the
//! pipeline's, `data/regrasp.sqlite`, at k = 24), or else on the fixture database built afresh
//! (`support/fixture.rs`: the bar at every k it has), so the test always checks plans.
//! `REGRASP_CHECK_OBJECTS` (comma-separated) limits the objects.

mod support;

use regrasp_query::check::PlanChecker;
use regrasp_query::ids::GraspSet;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::support::SupportSet;
use std::path::PathBuf;
use support::fixture;

#[test]
fn random_plans_on_the_given_or_the_fixture_database_pass_the_checker() {
    // The fixture's folder lives until the end of the test.
    let (_fixture_dir, db, ks): (_, PathBuf, &[u32]) = match std::env::var_os("REGRASP_CHECK_DB") {
        Some(db) => {
            let db = PathBuf::from(db);
            assert!(
                db.is_file(),
                "REGRASP_CHECK_DB: {} is not a file",
                db.display()
            );
            (None, db, &[24])
        }
        None => {
            let (dir, f) = fixture::current();
            (Some(dir), f.path, &[0, 3, 6])
        }
    };
    let mut p = Planner::open(&db, &fixture::cell_path()).unwrap();
    let objects: Vec<String> = match std::env::var("REGRASP_CHECK_OBJECTS") {
        Ok(v) => v.split(',').map(str::to_string).collect(),
        Err(_) => p
            .db()
            .object_names()
            .iter()
            .map(|s| s.to_string())
            .collect(),
    };
    let cell = fixture::cell();
    let (mut checked, mut regrasping) = (0, 0);
    let checker = PlanChecker::open(&db, &cell).unwrap();
    for name in &objects {
        // Every paper support set at each k.
        for (k, set) in ks.iter().flat_map(|&k| SupportSet::PAPER.map(|s| (k, s))) {
            let Ok(loaded) = p.db().graph(name, set, GraspSet::from_k(k)) else {
                continue;
            };
            for t in random_tasks(&cell.grid, &loaded.object, 60, 7) {
                let r = PlanRequest {
                    object: name.clone(),
                    supports: set,
                    k,
                    start: t.start,
                    goal: t.goal,
                };
                let plan = p.plan(&r).unwrap();
                if !plan.found {
                    assert!(plan.reason.is_some() && plan.reason_code.is_some());
                    continue;
                }
                if let Err(e) = checker.check(&r, &plan) {
                    panic!(
                        "{name} {}: {r:?}: {e}\n{}",
                        set.name(),
                        plan.to_json_pretty()
                    );
                }
                checked += 1;
                regrasping += (plan.regrasps.unwrap() > 0) as usize;
            }
        }
    }
    eprintln!(
        "real_data: {checked} plans checked ({regrasping} with regrasps) on {}",
        db.display()
    );
    assert!(checked > 0, "no plan found at all on {}", db.display());
}
