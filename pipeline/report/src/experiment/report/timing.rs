//! The report's Table I (build and search times), Table II (graph complexity), the k sweep and
//! the grid section.

use super::super::complexity::{mean_complexity, mean_placement_complexity};
use super::super::stats::{grid_success, median_mean, paired_rows, quantile};
use super::super::study::{gripper_set, Study};
use super::comparison::{counts, diff_ci, p_text, rate_ci, verdict_text};
use super::{heat_map_object, k_label, pct, table, Tallies, SECTIONS};
use regrasp_query::ids::GraspSet;
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

/// The paper's Table I: (support set, build s, search s).
pub const PAPER_TABLE_I: [(&str, f64, f64); 3] = [
    ("plane", 41.1284, 0.0735),
    ("plane+pin", 84.4023, 0.2248),
    ("plane+gripper", 359.6374, 0.3794),
];
/// The paper's Table II (gripper support, k = 24): nodes and edges before and after clustering.
pub const PAPER_TABLE_II: [f64; 4] = [169.7, 29974.2, 25.2, 582.7];

fn paper_row(set: SupportSet) -> Option<(f64, f64)> {
    PAPER_TABLE_I
        .iter()
        .find(|(n, _, _)| *n == set.name())
        .map(|(_, b, s)| (*b, *s))
}

/// Latencies (µs) of every trial of a support set at k.
pub fn latencies(study: &Study, set: SupportSet, k: u32) -> Vec<f64> {
    let name = set.name();
    study
        .rows
        .iter()
        .filter(|r| r.supports == name && r.k == k)
        .map(|r| r.latency_us)
        .collect()
}

/// Table I.
pub fn table_one(study: &Study, _t: &Tallies) -> String {
    let k = study.options.k;
    let mut s = format!("{}\n\n", SECTIONS[6]);
    let ok: Vec<_> = study
        .builds
        .iter()
        .filter_map(|b| b.as_ref().ok())
        .collect();
    let header = super::header(&[
        "support set",
        "paper build (s)",
        "build (s, mean per object)",
        "placements",
        "usable grasps",
        "reach",
        "graph",
    ]);
    let rows: Vec<Vec<String>> = super::per_set(|set| {
        let pb = paper_row(set).map_or("–".into(), |(b, _)| format!("{b:.1}"));
        let mean = |f: &dyn Fn(&super::super::build::BuildTimes) -> f64| {
            if ok.is_empty() {
                "–".to_string()
            } else {
                format!(
                    "{:.2}",
                    ok.iter().map(|b| f(b)).sum::<f64>() / ok.len() as f64
                )
            }
        };
        let part = |g: fn(&super::super::build::SupportBuild) -> f64| {
            mean(&|b| {
                Support::ALL
                    .iter()
                    .filter(|x| set.contains(**x))
                    .map(|x| g(&b.supports[*x as usize]))
                    .sum()
            })
        };
        vec![
            set.name(),
            pb,
            mean(&|b| b.set_total_s(set)),
            part(|x| x.placements_s),
            part(|x| x.usable_s),
            part(|x| x.reach_s),
            mean(&|b| {
                b.graph_s
                    .iter()
                    .find(|(x, _)| *x == set)
                    .map_or(0.0, |(_, v)| *v)
            }),
        ]
    });
    s += "Offline build, seconds (placements, usable grasps and reach of the set's supports, then its graph):\n\n";
    s += &table(&header, &rows);
    if study.builds.is_empty() {
        s += "\nBuild times were not measured in this run (the binary's `--skip-build-times`).\n";
    }
    for (name, b) in study.objects.iter().zip(&study.builds) {
        if let Err(e) = b {
            let _ = writeln!(s, "\n- `{name}`: build not measured: {e}");
        }
    }
    if !ok.is_empty() {
        s += "\nPer object and support (placements + usable grasps + reach, s; reach rows checked, feasible share). The last column says whether the timed reach rows (checked and feasible, per support: the reach stage's, or the re-run's) are exactly the database's, i.e. whether the timed work is the work that built the database:\n\n";
        let header = super::header(&[
            "object",
            "plane (s)",
            "pin (s)",
            "gripper (s)",
            "plane rows",
            "pin rows",
            "gripper rows",
            "same as the database",
        ]);
        let rows: Vec<Vec<String>> = ok
            .iter()
            .map(|b| {
                let mut r = vec![b.name.clone()];
                r.extend(b.supports.iter().map(|x| format!("{:.2}", x.total_s())));
                r.extend(b.supports.iter().map(|x| {
                    format!(
                        "{} ({})",
                        x.reach_rows,
                        pct(x.feasible as f64 / x.reach_rows.max(1) as f64)
                    )
                }));
                let same = Support::ALL.iter().all(|sp| {
                    let x = &b.supports[*sp as usize];
                    let db = study
                        .reach_counts
                        .iter()
                        .find(|c| c.0 == b.name && c.1 == sp.name())
                        .map_or((0, 0), |c| (c.2, c.3));
                    db == (x.reach_rows as u64, x.feasible as u64)
                });
                r.push(if same { "yes".into() } else { "**no**".into() });
                r
            })
            .collect();
        s += &table(&header, &rows);
    }
    let _ = writeln!(s, "\nOnline search, per query over every object's trials at k = {k} (lazy checks: pick checks at the start and goal; re-searches: searches after a found path failed validation):\n");
    let header = super::header(&[
        "support set",
        "paper search (s)",
        "median (ms)",
        "mean (ms)",
        "p99 (ms)",
        "max (ms)",
        "lazy checks",
        "re-searches",
    ]);
    let rows: Vec<Vec<String>> = super::per_set(|set| {
        let lat = latencies(study, set, k);
        let (med, avg) = median_mean(&lat);
        let mine: Vec<_> = study
            .rows
            .iter()
            .filter(|r| r.supports == set.name() && r.k == k)
            .collect();
        let per = |f: fn(&crate::artifacts::results::TrialRow) -> u32| {
            format!(
                "{:.1}",
                mine.iter().map(|r| f(r) as f64).sum::<f64>() / mine.len().max(1) as f64
            )
        };
        vec![
            set.name(),
            paper_row(set).map_or("–".into(), |(_, s)| format!("{s:.4}")),
            format!("{:.3}", med / 1e3),
            format!("{:.3}", avg / 1e3),
            format!("{:.3}", quantile(&lat, 0.99) / 1e3),
            format!("{:.1}", quantile(&lat, 1.0) / 1e3),
            per(|r| r.lazy_checks),
            per(|r| r.re_searches),
        ]
    });
    s += &table(&header, &rows);
    s.push('\n');
    s
}

/// The executable plans: per support set at k, the found plans' execution times (home to home,
/// the exported trajectory's timing), how many needed a transit other than the straight joint
/// line, the transit planning time and the paths rejected for a transit.
pub fn executable(study: &Study) -> String {
    let k = study.options.k;
    let mut s = String::from(
        "### Executable plans: transits and execution times

",
    );
    let header = super::header(&[
        "support set",
        "found plans",
        "execution time median (s)",
        "p90 (s)",
        "plans with a planned transit",
        "transit planning median (ms)",
        "p99 (ms)",
        "paths rejected for a transit",
    ]);
    let rows: Vec<Vec<String>> = super::per_set(|set| {
        let name = set.name();
        let found: Vec<_> = study
            .rows
            .iter()
            .filter(|r| r.supports == name && r.k == k && r.found)
            .collect();
        let exec: Vec<f64> = found.iter().filter_map(|r| r.execution_time_s).collect();
        let transit: Vec<f64> = found.iter().map(|r| r.transit_us / 1e3).collect();
        let planned = found.iter().filter(|r| r.planned_transits > 0).count();
        let rejected: u64 = study
            .rows
            .iter()
            .filter(|r| r.supports == name && r.k == k)
            .map(|r| r.transit_failures as u64)
            .sum();
        let f = |v: f64, d: usize| {
            if v.is_finite() {
                format!("{v:.d$}")
            } else {
                "–".into()
            }
        };
        vec![
            name,
            found.len().to_string(),
            f(median_mean(&exec).0, 1),
            f(quantile(&exec, 0.9), 1),
            format!(
                "{planned} ({})",
                pct(planned as f64 / found.len().max(1) as f64)
            ),
            f(median_mean(&transit).0, 2),
            f(quantile(&transit, 0.99), 2),
            rejected.to_string(),
        ]
    });
    s += &table(&header, &rows);
    let _ = writeln!(s, "
At k = {k}. Every found plan carries collision-checked transits (`regrasp_query::motion`): home to the first approach, between the steps, and back home; the execution time is that of its exported trajectory (joint moves rest to rest on trapezoids at the motion file's speed fraction of the axis speeds, linear moves at most 0.1 m/s, 0.6 s a gripper action). A *planned* transit needed vias or a sampled path instead of the straight joint line (counted over the query, rejected paths included). Transit planning time is part of the search time above.\n");
    s
}

/// Table II, both ways: the paper's (distinct placements) and our graph's (placement and rotation
/// sample pairs).
pub fn table_two(study: &Study) -> String {
    let k = study.options.k;
    let mut s = format!("{}\n\n", SECTIONS[7]);
    let c = &study.complexity;
    let fmt = |v: Option<(f64, f64)>| {
        v.map_or(("–".to_string(), "–".to_string()), |(n, e)| {
            (format!("{n:.1}"), format!("{e:.1}"))
        })
    };
    let reduction = |before: Option<(f64, f64)>, after: Option<(f64, f64)>| match (before, after) {
        (Some((_, b)), Some((_, a))) if a > 0.0 => format!("{:.0}x", b / a),
        _ => "–".into(),
    };
    let header: Vec<String> = [
        "support set".to_string(),
        "placements before (k = all)".into(),
        "placement edges before".into(),
        format!("placements after (k = {k})"),
        "placement edges after".into(),
        "graph nodes before".into(),
        "graph edges before".into(),
        "graph nodes after".into(),
        "graph edges after".into(),
        "edge reduction (placements / graph)".into(),
    ]
    .to_vec();
    let p = PAPER_TABLE_II;
    let mut rows = vec![vec![
        "paper: gripper".to_string(),
        format!("{}", p[0]),
        format!("{}", p[1]),
        format!("{}", p[2]),
        format!("{}", p[3]),
        "–".into(),
        "–".into(),
        "–".into(),
        "–".into(),
        format!("{:.0}x", p[1] / p[3]),
    ]];
    for set in SupportSet::PAPER {
        let (pb, pa) = (
            mean_placement_complexity(c, &study.objects, set, 0),
            mean_placement_complexity(c, &study.objects, set, k),
        );
        let (gb, ga) = (
            mean_complexity(c, &study.objects, set, 0),
            mean_complexity(c, &study.objects, set, k),
        );
        let ((pnb, peb), (pna, pea), (gnb, geb), (gna, gea)) = (fmt(pb), fmt(pa), fmt(gb), fmt(ga));
        rows.push(vec![
            set.name(),
            pnb,
            peb,
            pna,
            pea,
            gnb,
            geb,
            gna,
            gea,
            format!("{} / {}", reduction(pb, pa), reduction(gb, ga)),
        ]);
    }
    s += &table(&header, &rows);
    let _ = writeln!(s, "\nMeans over the objects. *Placements* count the graph as the paper does: each distinct placement once, two placements joined when a grasp of the k set is feasible at both (at some rotation of each); the paper's gripper graph is our plane+gripper one (its start and goal are plane placements too). *Graph nodes* are what our planner searches: a placement with one sampled rotation about the station's axis (the reach stage's `yaw_samples` rotations of each plane placement and `azimuth_samples` of each pin placement, one of a gripper placement), joined when a grasp of the k set is feasible at both (the database's `graph_complexity` view). Before clustering is k = all (every grasp); after is k = {k}, whose gripper placements are those of the k set's grasps.\n\nPer object, plane+gripper:\n");
    let header: Vec<String> = [
        "object",
        "placements (all)",
        "placement edges (all)",
        "placements (k)",
        "placement edges (k)",
        "graph nodes (all)",
        "graph edges (all)",
        "graph nodes (k)",
        "graph edges (k)",
    ]
    .iter()
    .map(|x| x.replace("(k)", &format!("(k = {k})")))
    .collect();
    let rows: Vec<Vec<String>> = study
        .objects
        .iter()
        .map(|o| {
            let one = std::slice::from_ref(o);
            let count = |v: Option<(f64, f64)>| {
                v.map_or(("–".to_string(), "–".to_string()), |(n, e)| {
                    (format!("{n:.0}"), format!("{e:.0}"))
                })
            };
            let ((pnb, peb), (pna, pea)) = (
                count(mean_placement_complexity(c, one, gripper_set(), 0)),
                count(mean_placement_complexity(c, one, gripper_set(), k)),
            );
            let ((gnb, geb), (gna, gea)) = (
                count(mean_complexity(c, one, gripper_set(), 0)),
                count(mean_complexity(c, one, gripper_set(), k)),
            );
            vec![o.clone(), pnb, peb, pna, pea, gnb, geb, gna, gea]
        })
        .collect();
    s += &table(&header, &rows);
    s.push('\n');
    s
}

/// The k values of the sweep in plotting order: the clustered ones as the study lists them
/// (ascending), every grasp last ("before clustering" is the most grasps).
pub fn sweep_order(study: &Study) -> Vec<u32> {
    let sets: Vec<GraspSet> = study.ks.iter().map(|&k| GraspSet::from_k(k)).collect();
    let mut ks: Vec<u32> = sets.iter().filter(|s| !s.is_all()).map(|s| s.k()).collect();
    if sets.contains(&GraspSet::All) {
        ks.push(GraspSet::All.k());
    }
    ks
}

/// The k sweep table, with Wilson intervals, and the paired steps from one k to the next.
pub fn k_sweep(study: &Study, _t: &Tallies) -> String {
    let mut s = format!("{}\n\n", SECTIONS[8]);
    let ks = sweep_order(study);
    if ks.is_empty() {
        s += "The k sweep was not run.\n\n";
        return s;
    }
    let name = gripper_set().name();
    let header: Vec<String> = std::iter::once("object".to_string())
        .chain(ks.iter().map(|&k| format!("k = {}", k_label(k))))
        .collect();
    let line = |label: String, object: Option<&str>| -> Vec<String> {
        std::iter::once(label)
            .chain(ks.iter().map(|&k| {
                let (f, n) = counts(&study.rows, object, &name, k);
                rate_ci(f, n)
            }))
            .collect()
    };
    let mut rows: Vec<Vec<String>> = study
        .objects
        .iter()
        .map(|o| line(o.clone(), Some(o)))
        .collect();
    rows.push(line("**all objects**".into(), None));
    let _ = writeln!(s, "Success of plane+gripper with 95 % Wilson intervals (*all objects*: every object's trials together):\n");
    s += &table(&header, &rows);
    s += "\n![success against k](success_vs_k.svg)\n\nPaper: success increases with k for every object, but slowly after k = 8.\n\n";
    let _ = writeln!(s, "Each step in k against the one before, on the same tasks, over every object (the rule of the paired comparisons above; B is the larger grasp set):\n");
    let header = super::header(&[
        "step (A → B)",
        "A",
        "B",
        "difference (points) [95 % CI]",
        "A only",
        "B only",
        "McNemar p",
        "verdict",
    ]);
    let rows: Vec<Vec<String>> = ks
        .windows(2)
        .map(|w| {
            let p = paired_rows(&study.rows, None, (&name, w[0]), (&name, w[1]));
            let rate = |k: u32| {
                let (f, n) = counts(&study.rows, None, &name, k);
                rate_ci(f, n)
            };
            vec![
                format!("k = {} → {}", k_label(w[0]), k_label(w[1])),
                rate(w[0]),
                rate(w[1]),
                diff_ci(&p),
                p.a_only.to_string(),
                p.b_only.to_string(),
                p_text(p.ln_p()),
                verdict_text(p.verdict()).into(),
            ]
        })
        .collect();
    s += &table(&header, &rows);
    s.push('\n');
    s += &k_against_all(study, &ks);
    s
}

/// The study's k against every grasp per object, on the same tasks (those the k = all sweep
/// ran): how much success the clustering costs each object. Empty unless both were run.
fn k_against_all(study: &Study, ks: &[u32]) -> String {
    let (k, all) = (study.options.k, GraspSet::All.k());
    if k == all || !ks.contains(&k) || !ks.contains(&all) {
        return String::new();
    }
    let name = gripper_set().name();
    let header = super::header(&[
        "object",
        &format!("k = {k} on these tasks"),
        "every grasp",
        "difference (points) [95 % CI]",
        "within 3 points",
    ]);
    let mut rows: Vec<Vec<String>> = Vec::new();
    for object in &study.objects {
        let name = name.as_str();
        let of = |k: u32| {
            study
                .rows
                .iter()
                .filter(move |r| r.supports == name && r.k == k && &r.object == object)
        };
        let tasks: std::collections::BTreeMap<((u32, u32), u32), bool> =
            of(all).map(|r| ((r.grid, r.trial), r.found)).collect();
        let here: Vec<bool> = of(k)
            .filter(|r| tasks.contains_key(&(r.grid, r.trial)))
            .map(|r| r.found)
            .collect();
        let found_all = tasks.values().filter(|&&f| f).count() as u64;
        let found_k = here.iter().filter(|&&f| f).count() as u64;
        let p = paired_rows(&study.rows, Some(object), (name, k), (name, all));
        rows.push(vec![
            object.clone(),
            rate_ci(found_k, here.len() as u64),
            rate_ci(found_all, tasks.len() as u64),
            diff_ci(&p),
            if p.n == 0 {
                "–".into()
            } else if p.diff.abs() <= 0.03 {
                "yes".into()
            } else {
                "**no**".into()
            },
        ]);
    }
    let mut s = format!(
        "k = {k} against every grasp for each object, on the tasks of the k = all sweep (B is every grasp; the difference is every grasp's success less k = {k}'s):\n\n"
    );
    s += &table(&header, &rows);
    s.push('\n');
    s
}

/// The grid section: the heat map and success by distance from the robot.
pub fn grid_section(study: &Study, t: &Tallies) -> String {
    let k = study.options.k;
    let mut s = format!("{}\n\n", SECTIONS[9]);
    let Some(object) = heat_map_object(study, t) else {
        return s;
    };
    let _ = writeln!(s, "![success over the grid](success_grid_{object}.svg)\n\n`{object}` has the lowest mean success over the support sets, so its maps show the most failures. Success by distance of the task position from the robot's base axis, in thirds of the squares (near, middle, far), and squares where no trial succeeded:\n");
    let g = &study.grid;
    let mut squares: Vec<(f64, u32, u32)> = (0..g.nx)
        .flat_map(|i| (0..g.ny).map(move |j| (i, j)))
        .map(|(i, j)| {
            let [x, y] = g.position(i, j);
            ((x * x + y * y).sqrt(), i, j)
        })
        .collect();
    squares.sort_by(|a, b| a.0.total_cmp(&b.0));
    let third = squares.len().div_ceil(3).max(1);
    let header = super::header(&[
        "support set",
        "near",
        "middle",
        "far",
        "squares with no success",
    ]);
    let rows: Vec<Vec<String>> = super::per_set(|set| {
        let map = grid_success(&study.rows, &(object.clone(), set.name(), k), g.nx, g.ny);
        let share = |part: &[(f64, u32, u32)]| {
            let v: Vec<f64> = part
                .iter()
                .filter_map(|&(_, i, j)| map[j as usize][i as usize])
                .collect();
            if v.is_empty() {
                f64::NAN
            } else {
                v.iter().sum::<f64>() / v.len() as f64
            }
        };
        let zero = map.iter().flatten().filter(|v| **v == Some(0.0)).count();
        let mut r = vec![set.name()];
        r.extend(squares.chunks(third).map(|c| pct(share(c))));
        r.resize(4, "–".into());
        r.push(format!("{zero} of {}", g.nx * g.ny));
        r
    });
    s += &table(&header, &rows);
    s.push('\n');
    s
}
