//! Tests of the experiment on a small database made by the pipeline's code (`tests_fixture`):
//! the shared checker (`regrasp_query::check`, whose own tests tamper with plans in every way)
//! passes the planner's plans on this database and is live on it; a whole study runs, every
//! found plan passes the checker, results round-trip, the report has every section, and the
//! results do not depend on the thread count.

use super::study::{run_study, write_outputs, Options, Progress};
use super::tests_fixture::{bar_db, cell_path};
use super::trials::paper_trials;
use crate::artifacts::results::read_trials;
use regrasp_query::cell::Cell;
use regrasp_query::check::PlanChecker;
use regrasp_query::plan::Plan;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::support::{Support, SupportSet};
use std::sync::OnceLock;

/// The fixture database, built once for every test of this file.
fn fixture() -> &'static (tempfile::TempDir, std::path::PathBuf) {
    static DB: OnceLock<(tempfile::TempDir, std::path::PathBuf)> = OnceLock::new();
    DB.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let (path, _) = bar_db(dir.path());
        (dir, path)
    })
}

struct Quiet;
impl Progress for Quiet {
    fn start(&self, _: u64) {}
    fn tick(&self) {}
    fn note(&self, _: &str) {}
}

/// Found plans (with a regrasp when possible) of the fixture, with their requests.
fn found_plans(n: usize) -> Vec<(PlanRequest, Plan)> {
    let db = &fixture().1;
    let mut planner = Planner::open(db, &cell_path()).unwrap();
    let cell = Cell::from_file(&cell_path()).unwrap();
    let object = planner.db().object("bar").unwrap();
    let planes: Vec<_> = (0..object.placements.len() as u32)
        .filter(|&i| object.placements[i as usize].support == Support::Plane)
        .map(regrasp_query::ids::PlacementId)
        .collect();
    let set = SupportSet::of(&[Support::Plane, Support::Gripper]);
    let mut out: Vec<(PlanRequest, Plan)> = Vec::new();
    for t in paper_trials(&cell.grid, "bar", &planes, 1, 11) {
        let req = PlanRequest {
            object: "bar".into(),
            supports: set,
            k: 0,
            start: t.start,
            goal: t.goal,
        };
        let plan = planner.plan(&req).unwrap();
        if plan.found && (plan.regrasps > Some(0) || out.len() + 1 < n) {
            out.push((req, plan));
        }
        if out.len() >= n && out.iter().any(|(_, p)| p.regrasps > Some(0)) {
            break;
        }
    }
    assert!(out.len() >= n, "the fixture gives {} plans", out.len());
    out
}

#[test]
fn the_shared_checker_passes_the_planners_plans_on_a_pipeline_database_and_is_live_on_it() {
    let cell = Cell::from_file(&cell_path()).unwrap();
    let checker = PlanChecker::open(&fixture().1, &cell).unwrap();
    let plans = found_plans(4);
    for (req, plan) in &plans {
        checker
            .check(req, plan)
            .unwrap_or_else(|e| panic!("{e}: {}", plan.to_json_pretty()));
    }
    let (req, plan) = plans
        .iter()
        .find(|(_, p)| p.regrasps > Some(0))
        .expect("a plan with a regrasp");
    // A station step's joint moved, and the request of another k: this database's rows are read.
    let mut moved = plan.clone();
    moved.steps[1].joints[0] += 0.01;
    let e = checker.check(req, &moved).unwrap_err();
    assert!(
        e.contains("step 1") && e.contains("FK of the grasp joints"),
        "{e}"
    );
    let mut other_req = req.clone();
    other_req.k = 4;
    let e = checker.check(&other_req, plan).unwrap_err();
    assert!(e.contains("request for"), "{e}");
}

fn options(threads: usize) -> Options {
    Options {
        db: fixture().1.clone(),
        cell: cell_path(),
        trials: 1,
        objects: None,
        threads,
        seed: 5,
        k: 12,
        sweep: true,
        all_trials: 1,
        build_inputs: None,
    }
}

/// The study of `options(2)`, run once for every test of this file that reads it.
fn shared_study() -> &'static super::Study {
    static STUDY: OnceLock<super::Study> = OnceLock::new();
    STUDY.get_or_init(|| run_study(options(2), &Quiet).unwrap())
}

#[test]
fn a_whole_study_on_the_fixture_checks_every_plan_writes_every_output_and_ignores_threads() {
    let study = shared_study();
    // 300 squares x 1 trial x (4 support sets + the sweep's other k: 0 and 4).
    assert_eq!(study.ks, vec![0, 4, 12]);
    assert_eq!(study.rows.len(), 300 * 6);
    let found = study.rows.iter().filter(|r| r.found).count();
    assert!(found > 100, "{found} found");
    let failed: Vec<_> = study
        .rows
        .iter()
        .filter(|r| r.found && !r.checked_ok)
        .collect();
    assert!(
        failed.is_empty(),
        "{} plans failed the checker, e.g. {:?}",
        failed.len(),
        failed.first().map(|r| &r.check_error)
    );
    assert!(study.rows.iter().all(|r| r.found || !r.reason.is_empty()));
    let dir = tempfile::tempdir().unwrap();
    let font = std::path::Path::new(super::plot::DEFAULT_FONT);
    let written = write_outputs(study, dir.path(), font, "experiment --test").unwrap();
    let (back, prov) = read_trials(&dir.path().join("trials.parquet")).unwrap();
    assert_eq!(back, study.rows);
    assert_eq!(prov.params["trials"], "1");
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    let mut at = 0;
    for section in super::report::SECTIONS {
        let i = report[at..]
            .find(section)
            .unwrap_or_else(|| panic!("no `{section}` after byte {at}:\n{report}"));
        at += i + section.len();
    }
    assert!(
        report.contains(&format!("**{found} plans checked, 0 failed.**")),
        "{report}"
    );
    for stem in ["success_by_support", "success_vs_k", "success_grid_bar"] {
        assert!(
            dir.path().join(format!("{stem}.svg")).is_file(),
            "{stem}.svg"
        );
        assert_eq!(
            dir.path().join(format!("{stem}.png")).is_file(),
            written.png_error.is_none(),
            "{stem}.png"
        );
        assert!(
            report.contains(&format!("({stem}.svg)")),
            "the report shows {stem}"
        );
    }
    // One thread: the same rows but for the measured times.
    let one = run_study(options(1), &Quiet).unwrap();
    let strip = |rows: &[crate::artifacts::results::TrialRow]| -> Vec<_> {
        rows.iter()
            .map(|r| crate::artifacts::results::TrialRow {
                latency_us: 0.0,
                load_us: 0.0,
                search_us: 0.0,
                transit_us: 0.0,
                ..r.clone()
            })
            .collect()
    };
    assert_eq!(strip(&one.rows), strip(&study.rows));
}

#[test]
fn build_times_cover_each_support_and_add_up_per_set() {
    let dir = tempfile::tempdir().unwrap();
    let (_, build) = bar_db(dir.path());
    let t = &build.times;
    let [plane, _pin, gripper] = &t.supports;
    assert!(
        plane.placements >= 4 && plane.reach_rows > 0 && plane.feasible > 0,
        "{plane:?}"
    );
    assert!(
        gripper.placements > 0 && gripper.reach_rows > 0,
        "{gripper:?}"
    );
    let set = SupportSet::of(&[Support::Plane, Support::Gripper]);
    let graph = t.graph_s.iter().find(|(s, _)| *s == set).unwrap().1;
    assert!((t.set_total_s(set) - plane.total_s() - gripper.total_s() - graph).abs() < 1e-12);
    // The assembled graph has every support's placements, plane first, as the stage orders them.
    let supports: Vec<Support> = build.graph.placements.iter().map(|p| p.support).collect();
    assert!(supports.windows(2).all(|w| w[0] <= w[1]), "{supports:?}");
    assert_eq!(
        supports.iter().filter(|s| **s == Support::Gripper).count(),
        gripper.placements
    );
}

#[test]
fn the_fixture_database_keeps_every_plane_placement_covered_in_the_k_set() {
    let (_, path) = fixture();
    let db = rusqlite::Connection::open(path).unwrap();
    let rows = |sql: &str, k: u32| -> Vec<(i64, i64)> {
        let mut st = db.prepare(sql).unwrap();
        st.query_map([k], |r| Ok((r.get(0)?, r.get(1)?)))
            .unwrap()
            .map(Result::unwrap)
            .collect()
    };
    // Per plane placement: usable grasps with every grasp, and those in the k set.
    let sql = "SELECT pg.placement_id, COUNT(kg.grasp_id) FROM placement_grasps pg \
               LEFT JOIN k_grasps kg ON kg.object_id = pg.object_id AND kg.grasp_id = pg.grasp_id AND kg.k = ?1 \
               GROUP BY pg.placement_id ORDER BY pg.placement_id";
    let all = rows(sql, 0);
    assert!(all.len() >= 4, "{all:?}");
    let mut k_set = Vec::new();
    for k in [4, 12] {
        let kept = rows(sql, k);
        for ((p, n), (q, m)) in all.iter().zip(&kept) {
            assert_eq!(p, q);
            assert!(
                *m >= (*n).min(3),
                "k = {k}: plane placement {p} keeps {m} of {n} usable grasps"
            );
        }
        let n: i64 = db
            .query_row("SELECT COUNT(*) FROM k_grasps WHERE k = ?1", [k], |r| {
                r.get(0)
            })
            .unwrap();
        k_set.push(n);
    }
    // k = 4 cannot cover the bar's resting poses with its 4 nearest representatives alone.
    assert!(
        k_set[0] > 4,
        "k = 4 set of {} grasps: no coverage representative",
        k_set[0]
    );
}

/// The rows of the first markdown table after `heading` (without the header and separator).
fn table_after(report: &str, heading: &str) -> Vec<Vec<String>> {
    let at = report
        .find(heading)
        .unwrap_or_else(|| panic!("no {heading}"));
    report[at..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// "59.4 % [58.8, 60.0]" as (59.4, 58.8, 60.0).
fn parse_rate(cell: &str) -> (f64, f64, f64) {
    let (rate, rest) = cell
        .split_once(" % [")
        .unwrap_or_else(|| panic!("not a rate with an interval: {cell}"));
    let (lo, hi) = rest
        .trim_end_matches(|c: char| c != ']')
        .trim_end_matches(']')
        .split_once(", ")
        .unwrap();
    (
        rate.parse().unwrap(),
        lo.parse().unwrap(),
        hi.parse().unwrap(),
    )
}

/// (found, trials) of a configuration, counted here from the rows.
fn recount(
    rows: &[crate::artifacts::results::TrialRow],
    object: Option<&str>,
    set: &str,
    k: u32,
) -> (u64, u64) {
    let mine: Vec<_> = rows
        .iter()
        .filter(|r| r.supports == set && r.k == k && object.is_none_or(|o| r.object == o))
        .collect();
    (
        mine.iter().filter(|r| r.found).count() as u64,
        mine.len() as u64,
    )
}

/// Checks a paired-comparison table against the rows: discordant counts recounted task by task,
/// the difference is the difference of the two rates on the paired tasks and lies in its
/// interval, and the verdict follows the p-value. Returns the number of significant verdicts.
fn check_paired_table(
    rows: &[crate::artifacts::results::TrialRow],
    k: u32,
    paired: &[Vec<String>],
) -> u32 {
    let within = |v: f64, lo: f64, hi: f64| lo <= v + 1e-9 && v <= hi + 1e-9;
    assert!(!paired.is_empty());
    let mut verdicts = 0;
    for row in paired {
        let object = (row[0] != "**all objects**").then_some(row[0].as_str());
        let (b, a) = row[1].split_once(" vs ").unwrap();
        let found = |set: &str| -> std::collections::BTreeMap<(String, (u32, u32), u32), bool> {
            rows.iter()
                .filter(|r| r.supports == set && r.k == k && object.is_none_or(|o| r.object == o))
                .map(|r| ((r.object.clone(), r.grid, r.trial), r.found))
                .collect()
        };
        let (fa, fb) = (found(a), found(b));
        assert_eq!(
            fa.keys().collect::<Vec<_>>(),
            fb.keys().collect::<Vec<_>>(),
            "every task is run with every set"
        );
        let a_only = fa.iter().filter(|(t, &x)| x && !fb[*t]).count();
        let b_only = fb.iter().filter(|(t, &x)| x && !fa[*t]).count();
        assert_eq!(
            (
                row[5].parse::<usize>().unwrap(),
                row[6].parse::<usize>().unwrap()
            ),
            (a_only, b_only),
            "{row:?}"
        );
        let rate = |m: &std::collections::BTreeMap<_, bool>| {
            m.values().filter(|&&x| x).count() as f64 / m.len() as f64
        };
        let diff = rate(&fb) - rate(&fa);
        assert!((diff - (b_only as f64 - a_only as f64) / fa.len() as f64).abs() < 1e-12);
        let (d, ci) = row[4].split_once(" [").unwrap();
        assert_eq!(d, super::report::comparison::points(diff), "{row:?}");
        let (lo, hi) = ci.trim_end_matches(']').split_once(", ").unwrap();
        let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
        assert!(within(100.0 * diff, lo - 0.05, hi + 0.05), "{row:?}");
        // The A and B columns are the rates of the success table.
        assert_eq!(parse_rate(&row[2]).0, (1000.0 * rate(&fa)).round() / 10.0);
        assert_eq!(parse_rate(&row[3]).0, (1000.0 * rate(&fb)).round() / 10.0);
        // p as printed (three decimals, or two significant digits below 0.001).
        let p: f64 = row[7].parse().unwrap();
        match row[8].as_str() {
            "**beats**" => assert!(p <= 0.0505 && b_only > a_only, "{row:?}"),
            "**is beaten**" => assert!(p <= 0.0505 && a_only > b_only, "{row:?}"),
            "ties" => assert!(p >= 0.0495, "{row:?}"),
            v => panic!("verdict {v}"),
        }
        verdicts += (row[8] != "ties") as u32;
        // The interval excludes 0 where the test is clearly significant.
        if p < 0.001 {
            assert!(lo > 0.0 || hi < 0.0, "{row:?}");
        }
    }
    verdicts
}

#[test]
fn the_report_shows_rates_with_wilson_intervals_and_paired_comparisons_that_add_up() {
    let study = shared_study();
    let k = study.options.k;
    let report = super::report::markdown(study, "experiment --test", None);
    let within = |v: f64, lo: f64, hi: f64| lo <= v + 1e-9 && v <= hi + 1e-9;
    // The success table: every cell is the recounted rate inside its Wilson interval.
    let success = table_after(&report, super::report::SECTIONS[2]);
    assert_eq!(success.len(), study.objects.len() + 1, "{success:?}");
    for row in &success {
        let object = (row[0] != "**all objects**").then_some(row[0].as_str());
        for (cell, set) in row[1..].iter().zip(SupportSet::PAPER) {
            let (f, n) = recount(&study.rows, object, &set.name(), k);
            let (rate, lo, hi) = parse_rate(cell);
            let (wl, wh) = super::stats::wilson(f, n);
            assert_eq!(
                format!("{rate:.1} {lo:.1} {hi:.1}"),
                format!(
                    "{:.1} {:.1} {:.1}",
                    100.0 * f as f64 / n as f64,
                    100.0 * wl,
                    100.0 * wh
                ),
                "{cell}"
            );
            assert!(within(rate, lo, hi) && hi - lo > 0.5, "{cell}");
        }
    }
    // The paired comparisons (on the fixture every set solves the same tasks at k, so they tie).
    assert!(report.contains(super::report::comparison::RULE));
    let paired = table_after(&report, super::report::SECTIONS[3]);
    assert_eq!(check_paired_table(&study.rows, k, &paired), 0);
    // Rows where the plane alone fails every task on the first five grid rows: the comparisons
    // against the plane are then significant, and everything still adds up.
    let worse: Vec<_> = study
        .rows
        .iter()
        .filter(|r| r.k == k)
        .map(|r| crate::artifacts::results::TrialRow {
            found: r.found && !(r.supports == "plane" && r.grid.0 < 5),
            ..r.clone()
        })
        .collect();
    let text = super::report::support_comparison(&worse, &study.objects, k);
    let paired = table_after(&text, "Paired comparisons");
    assert_eq!(check_paired_table(&worse, k, &paired), 4, "{text}");
    assert!(
        paired
            .iter()
            .filter(|r| r[1].ends_with("vs plane"))
            .all(|r| r[8] == "**beats**"),
        "{text}"
    );
    // The ablation report's entry point renders the same tables from the rows of the four sets
    // at k alone.
    let at_k: Vec<_> = study.rows.iter().filter(|r| r.k == k).cloned().collect();
    let alone = super::report::support_comparison(&at_k, &study.objects, k);
    assert!(alone.contains(&super::report::comparison::success_table(
        &study.rows,
        &study.objects,
        k
    )));
    assert!(alone.contains(&super::report::comparison::paired_table(
        &study.rows,
        &study.objects,
        k
    )));
    // The k sweep: every cell with its interval, and each step in k paired over every object.
    let sweep = table_after(&report, super::report::SECTIONS[8]);
    let ks = [4u32, 12, 0];
    for row in &sweep {
        let object = (row[0] != "**all objects**").then_some(row[0].as_str());
        for (cell, &kk) in row[1..].iter().zip(&ks) {
            let (f, n) = recount(&study.rows, object, "plane+gripper", kk);
            let (rate, lo, hi) = parse_rate(cell);
            assert!(
                (rate - (1000.0 * f as f64 / n as f64).round() / 10.0).abs() < 1e-9
                    && within(rate, lo, hi),
                "{cell}"
            );
        }
    }
    let at = report.find(super::report::SECTIONS[8]).unwrap();
    let steps = table_after(&report[at..], "Each step in k");
    assert_eq!(
        steps.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(),
        ["k = 4 → 12", "k = 12 → all"]
    );
    // The claims state their verdicts from the tests.
    let claims = &report[report.find(super::report::SECTIONS[10]).unwrap()..];
    assert!(
        claims.contains("plane+gripper against plane: ") && claims.contains(", p = "),
        "{claims}"
    );
}

#[test]
fn table_two_counts_each_placement_once_and_agrees_with_sql_over_the_edge_view() {
    let (_, path) = fixture();
    let rows = super::complexity::read_complexity(path).unwrap();
    let db = rusqlite::Connection::open(path).unwrap();
    regrasp_query::store::sql::expand_reach(&db, path, &[]).unwrap();
    let masks = [
        ("plane", 1i64),
        ("plane+pin", 3),
        ("plane+gripper", 5),
        ("plane+pin+gripper", 7),
    ];
    assert_eq!(rows.len(), 3 * 4, "{rows:?}");
    let get = |set: &str, k: u32| rows.iter().find(|r| r.supports == set && r.k == k).unwrap();
    for r in &rows {
        let mask = masks.iter().find(|m| m.0 == r.supports).unwrap().1;
        // Independently, in SQL: distinct placements of the graph's nodes, and distinct pairs of
        // placements over the grasps the edges carry (the self-join the code avoids).
        let placements: i64 = db
            .query_row(
                "SELECT COUNT(DISTINCT n.placement_id) FROM graph_nodes gn JOIN nodes n ON n.object_id = gn.object_id AND n.node_id = gn.node_id \
                 WHERE gn.k = ?1 AND (gn.mask & ~?2) = 0",
                [r.k as i64, mask],
                |x| x.get(0),
            )
            .unwrap();
        let edges: i64 = db
            .query_row(
                "SELECT COUNT(*) FROM (SELECT DISTINCT MIN(na.placement_id, nb.placement_id), MAX(na.placement_id, nb.placement_id) FROM edge_grasps e \
                 JOIN nodes na ON na.object_id = e.object_id AND na.node_id = e.node_a JOIN nodes nb ON nb.object_id = e.object_id AND nb.node_id = e.node_b \
                 WHERE e.k = ?1 AND ((na.mask | nb.mask) & ~?2) = 0 AND na.placement_id <> nb.placement_id)",
                [r.k as i64, mask],
                |x| x.get(0),
            )
            .unwrap();
        assert_eq!(
            (r.placements, r.placement_edges),
            (placements as u64, edges as u64),
            "{r:?}"
        );
        // The node count of the view is the edges view counted in SQL.
        let node_edges: i64 = db
            .query_row(
                "SELECT COUNT(*) FROM edges WHERE k = ?1 AND (mask & ~?2) = 0",
                [r.k as i64, mask],
                |x| x.get(0),
            )
            .unwrap();
        assert_eq!(r.edges, node_edges as u64, "{r:?}");
        assert!(
            r.placements <= r.nodes
                && r.placement_edges <= r.edges
                && r.placement_edges <= r.placements * r.placements.saturating_sub(1) / 2,
            "{r:?}"
        );
    }
    for k in [0, 4, 12] {
        let (plane, grip) = (get("plane", k), get("plane+gripper", k));
        // Plane placements are sampled at several rotations, each a node; a gripper placement is
        // one node: the multiplicity is the plane's alone.
        assert!(
            plane.nodes > plane.placements && plane.placements >= 4,
            "{plane:?}"
        );
        assert_eq!(
            grip.nodes - grip.placements,
            plane.nodes - plane.placements,
            "{grip:?} {plane:?}"
        );
        assert!(
            grip.placements > plane.placements && grip.placement_edges > plane.placement_edges,
            "{grip:?}"
        );
    }
    // Clustering keeps fewer gripper placements than every grasp.
    assert!(get("plane+gripper", 4).placements < get("plane+gripper", 0).placements);
}
