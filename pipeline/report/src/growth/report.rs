//! The growth curves' figures and summary, from the CSV files of a run (so `growth --plot-only`
//! redraws them without measuring): per axis a log-log figure of wall time and one of peak
//! memory, the fitted log-log slope of each curve, and `summary.md` with the tables and slopes.

use super::csv::{parse, Table};
use super::fit::{loglog_fit, PowerFit};
use super::planner::PLANNER_COLUMNS;
use crate::experiment::plot::loglog::{loglog_chart, Curve, PALETTE};
use crate::experiment::plot::write_figure;
use anyhow::Context;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// A curve's points and its fit.
#[derive(Clone, Debug)]
pub struct Fitted {
    /// The curve's name (a stage, a latency statistic).
    pub name: String,
    /// Its points.
    pub points: Vec<(f64, f64)>,
    /// The fit (None: fewer than two points).
    pub fit: Option<PowerFit>,
}

fn float(s: &str) -> f64 {
    s.trim().parse().unwrap_or(f64::NAN)
}

/// The curves of `y` against `x` in `table`, one per distinct value of `group` (in first-seen
/// order), from the rows whose `status` column (if any) is `ok`.
pub fn curves(table: &Table, group: &str, x: &str, y: &str) -> anyhow::Result<Vec<Fitted>> {
    let (g, xi, yi) = (table.column(group)?, table.column(x)?, table.column(y)?);
    let status = table.column("status").ok();
    let mut out: Vec<Fitted> = Vec::new();
    for r in &table.rows {
        if status.is_some_and(|s| r[s] != "ok") {
            continue;
        }
        let p = (float(&r[xi]), float(&r[yi]));
        if !(p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        match out.iter_mut().find(|c| c.name == r[g]) {
            Some(c) => c.points.push(p),
            None => out.push(Fitted {
                name: r[g].clone(),
                points: vec![p],
                fit: None,
            }),
        }
    }
    for c in &mut out {
        c.points.sort_by(|a, b| a.0.total_cmp(&b.0));
        c.fit = loglog_fit(&c.points);
    }
    Ok(out)
}

/// The ratio of the largest x to the smallest (1 with no points): a fit over x values that
/// barely differ (the reach rows of the triangle axis, where the grasps hardly change) says
/// nothing.
pub fn spread(points: &[(f64, f64)]) -> f64 {
    let lo = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(|p| p.0).fold(0.0, f64::max);
    if lo > 0.0 && hi >= lo {
        hi / lo
    } else {
        1.0
    }
}

/// The slope as text: `1.02` (or `–` without a fit).
pub fn slope_text(f: &Option<PowerFit>) -> String {
    f.map_or("–".into(), |f| format!("{:.2}", f.slope))
}

fn chart_curves(fitted: &[Fitted], join: bool) -> Vec<Curve> {
    fitted
        .iter()
        .enumerate()
        .map(|(i, f)| Curve {
            name: format!("{} (slope {})", f.name, slope_text(&f.fit)),
            points: f.points.clone(),
            colour: PALETTE[i % PALETTE.len()],
            join,
        })
        .collect()
}

fn read_table(path: &Path) -> anyhow::Result<Option<Table>> {
    if !path.is_file() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    Ok(Some(parse(&text).with_context(|| {
        format!("{}: not a growth CSV", path.display())
    })?))
}

/// What one axis is plotted as.
struct AxisSpec {
    file: &'static str,
    title: &'static str,
    x: &'static str,
    x_title: &'static str,
    group: &'static str,
}

const STAGE_AXES: [AxisSpec; 2] = [
    AxisSpec {
        file: "triangles",
        title: "the part's triangles (el refined by edge division)",
        x: "x",
        x_title: "triangles of the mesh",
        group: "stage",
    },
    AxisSpec {
        file: "grasps",
        title: "grasps (el, denser facet sampling)",
        x: "x",
        x_title: "grasps found by the grasps stage",
        group: "stage",
    },
];

/// A markdown table of a stage axis: a row per input, a column per stage (`wall s / MiB`, or
/// the status when the stage did not finish).
fn stage_table(t: &Table, out: &mut String) -> anyhow::Result<()> {
    let (si, st, wi, ri, ti, gi) = (
        t.column("stage")?,
        t.column("status")?,
        t.column("wall_s")?,
        t.column("peak_rss_mib")?,
        t.column("target")?,
        t.column("grasps")?,
    );
    let tri = t.column("triangles")?;
    let mut stages: Vec<String> = Vec::new();
    let mut targets: Vec<String> = Vec::new();
    for r in &t.rows {
        if !stages.contains(&r[si]) {
            stages.push(r[si].clone());
        }
        if !targets.contains(&r[ti]) {
            targets.push(r[ti].clone());
        }
    }
    let _ = writeln!(
        out,
        "| target | triangles | grasps | {} |",
        stages
            .iter()
            .map(|s| format!("{s}: wall s / peak MiB"))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(out, "|---|---|---|{}", "---|".repeat(stages.len()));
    for target in &targets {
        let rows: Vec<&Vec<String>> = t.rows.iter().filter(|r| &r[ti] == target).collect();
        let first = rows[0];
        let grasps = rows
            .iter()
            .find(|r| r[gi] != "0")
            .map_or("–".to_string(), |r| r[gi].clone());
        let _ = write!(out, "| {target} | {} | {grasps} |", first[tri]);
        for s in &stages {
            let cell = match rows.iter().find(|r| &r[si] == s) {
                Some(r) if r[st] == "ok" => {
                    format!(" {:.2} / {:.0} |", float(&r[wi]), float(&r[ri]))
                }
                Some(r) => format!(" {} |", r[st]),
                None => " |".into(),
            };
            out.push_str(&cell);
        }
        out.push('\n');
    }
    Ok(())
}

fn slopes_table(time: &[Fitted], mem: &[Fitted], what: &str, out: &mut String) {
    let _ = writeln!(
        out,
        "\n| {what} | points | slope of wall time | r² | slope of peak memory | r² |\n|---|---|---|---|---|---|"
    );
    for t in time {
        let m = mem.iter().find(|m| m.name == t.name);
        let r2 = |f: &Option<PowerFit>| f.map_or("–".into(), |f| format!("{:.3}", f.r2));
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            t.name,
            t.points.len(),
            slope_text(&t.fit),
            r2(&t.fit),
            m.map_or("–".into(), |m| slope_text(&m.fit)),
            m.map_or("–".into(), |m| r2(&m.fit)),
        );
    }
}

/// Reads the CSVs in `dir` (those present), writes the figures (SVG, and PNG when `png`) and
/// `summary.md`; returns the files written.
pub fn write_report(dir: &Path, png: bool) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let mut md = String::from(
        "# Growth curves: the measured tables (written by `growth`; do not edit)\n\nSlopes are least-squares fits of log y on log x over the inputs where the stage finished (1: linear growth).\n",
    );
    let run_info = dir.join("run.txt");
    if let Ok(info) = std::fs::read_to_string(&run_info) {
        let _ = writeln!(md, "\n```\n{}```", info);
    }
    for spec in &STAGE_AXES {
        let Some(t) = read_table(&dir.join(format!("{}.csv", spec.file)))? else {
            continue;
        };
        let time = curves(&t, spec.group, spec.x, "wall_s")?;
        let mem = curves(&t, spec.group, spec.x, "peak_rss_mib")?;
        let note = "stages whose input was cut are left out at that input (see the CSV's status)";
        let fig = loglog_chart(
            &format!("Wall time of each stage against {}", spec.title),
            spec.x_title,
            "wall time, s",
            &chart_curves(&time, true),
            note,
        );
        files.extend(write_figure(
            dir,
            &format!("{}_time", spec.file),
            &fig,
            png,
        )?);
        let fig = loglog_chart(
            &format!("Peak memory of each stage against {}", spec.title),
            spec.x_title,
            "peak resident set, MiB",
            &chart_curves(&mem, true),
            note,
        );
        files.extend(write_figure(
            dir,
            &format!("{}_memory", spec.file),
            &fig,
            png,
        )?);
        let _ = writeln!(md, "\n## {}\n", spec.title);
        stage_table(&t, &mut md)?;
        slopes_table(&time, &mem, "stage", &mut md);
        // The same against the reach stage's rows (the (placement, grasp) pairs times the station
        // samples), where it ran: the work of the stages downstream of the pairs.
        let rows_time = curves(&t, spec.group, "reach_rows", "wall_s")?;
        let rows_mem = curves(&t, spec.group, "reach_rows", "peak_rss_mib")?;
        let rows_time: Vec<Fitted> = rows_time
            .into_iter()
            .map(|mut c| {
                c.points.retain(|p| p.0 > 0.0);
                c.fit = if spread(&c.points) >= 2.0 {
                    loglog_fit(&c.points)
                } else {
                    None
                };
                c
            })
            .collect();
        if rows_time.iter().any(|c| c.fit.is_some()) {
            let _ = writeln!(md, "\nAgainst the reach stage's rows at the same inputs:");
            slopes_table(&rows_time, &rows_mem, "stage", &mut md);
        }
    }
    if let Some(t) = read_table(&dir.join("parts.csv"))? {
        let mut time = curves(&t, "status", "parts", "wall_s")?;
        let mut mem = curves(&t, "status", "parts", "peak_rss_mib")?;
        for c in time.iter_mut().chain(mem.iter_mut()) {
            c.name = "catalogue".into();
        }
        let mut work = curves(&t, "status", "parts", "stage_sum_s")?;
        for c in work.iter_mut() {
            c.name = "sum of the stages' wall times".into();
        }
        let mut both = time.clone();
        both.extend(work.iter().cloned());
        let fig = loglog_chart(
            "Wall time of a generated catalogue on the local Dask cluster (2 workers)",
            "parts",
            "wall time, s",
            &chart_curves(&both, true),
            "`--quick` stage settings, as `make catalogue`",
        );
        files.extend(write_figure(dir, "parts_time", &fig, png)?);
        let fig = loglog_chart(
            "Largest process of a catalogue run against parts",
            "parts",
            "peak resident set, MiB",
            &chart_curves(&mem, true),
            "",
        );
        files.extend(write_figure(dir, "parts_memory", &fig, png)?);
        let cols: Vec<usize> = [
            "parts",
            "status",
            "wall_s",
            "per_part_s",
            "driver_wall_s",
            "parts_ok",
            "stage_sum_s",
            "peak_rss_mib",
        ]
        .iter()
        .map(|c| t.column(c))
        .collect::<Result<_, _>>()?;
        md.push_str("\n## parts (catalogue on the local Dask cluster)\n\n| parts | status | wall s | s per part | driver wall s | parts built | sum of stage walls s | largest process MiB |\n|---|---|---|---|---|---|---|---|\n");
        for r in &t.rows {
            let cells: Vec<&str> = cols.iter().map(|&c| r[c].as_str()).collect();
            let _ = writeln!(md, "| {} |", cells.join(" | "));
        }
        slopes_table(&time, &mem, "run", &mut md);
        if let Some(w) = work.first() {
            let _ = writeln!(
                md,
                "\nThe sum of the stages' wall times over the parts (the work, without the cluster's scheduling): slope {} over {} points.",
                slope_text(&w.fit),
                w.points.len()
            );
        }
    }
    if let Some(t) = read_table(&dir.join("planner.csv"))? {
        // One pooled curve per statistic, over every object, support set and k.
        let mut by_edges = Vec::new();
        let mut by_nodes = Vec::new();
        for stat in ["median_us", "p99_us", "max_us"] {
            for (x, dest) in [("edges", &mut by_edges), ("nodes", &mut by_nodes)] {
                let xi = t.column(x)?;
                let yi = t.column(stat)?;
                let mut pts: Vec<(f64, f64)> = t
                    .rows
                    .iter()
                    .map(|r| (float(&r[xi]), float(&r[yi])))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let fit = loglog_fit(&pts);
                dest.push(Fitted {
                    name: stat.trim_end_matches("_us").to_string(),
                    points: pts,
                    fit,
                });
            }
        }
        for (stem, x_title, curves) in [
            ("planner_edges", "graph edges", &by_edges),
            ("planner_nodes", "graph nodes", &by_nodes),
        ] {
            let fig = loglog_chart(
                &format!("Planner latency against {x_title} (every object, support set and k)"),
                x_title,
                "latency, µs",
                &chart_curves(curves, false),
                "seeded random tasks, graph cached; each dot is one (object, support set, k)",
            );
            files.extend(write_figure(dir, stem, &fig, png)?);
        }
        md.push_str("\n## planner latency against graph size\n\n| object | supports | k | nodes | edges | tasks | found | load ms | median µs | p99 µs | max µs |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
        // Every column of planner.csv but the mean.
        let cols: Vec<usize> = PLANNER_COLUMNS[..PLANNER_COLUMNS.len() - 1]
            .iter()
            .map(|c| t.column(c))
            .collect::<Result<_, _>>()?;
        for r in &t.rows {
            let cells: Vec<&str> = cols.iter().map(|&c| r[c].as_str()).collect();
            let _ = writeln!(md, "| {} |", cells.join(" | "));
        }
        md.push_str("\n| latency | against | points | slope | r² |\n|---|---|---|---|---|\n");
        for (x, curves) in [("edges", &by_edges), ("nodes", &by_nodes)] {
            for c in curves.iter() {
                let _ = writeln!(
                    md,
                    "| {} | {x} | {} | {} | {} |",
                    c.name,
                    c.points.len(),
                    slope_text(&c.fit),
                    c.fit.map_or("–".into(), |f| format!("{:.3}", f.r2))
                );
            }
        }
    }
    let path = dir.join("summary.md");
    crate::render::write_atomic(&path, md.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    files.push(path);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::growth::csv::to_csv;

    #[test]
    fn curves_keep_finished_rows_per_group_and_fit_them() {
        let rows: Vec<Vec<String>> = [
            ["grasps", "1000", "ok", "1.0"],
            ["grasps", "2000", "ok", "2.0"],
            ["grasps", "4000", "ok", "4.0"],
            ["reach", "1000", "ok", "1.0"],
            ["reach", "2000", "ok", "4.0"],
            ["reach", "4000", "cut: over the memory cap of 8.0 GiB", ""],
        ]
        .iter()
        .map(|r| r.iter().map(|s| s.to_string()).collect())
        .collect();
        let t = parse(&to_csv(&["stage", "x", "status", "wall_s"], &rows)).unwrap();
        let c = curves(&t, "stage", "x", "wall_s").unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c[0].name, "grasps");
        assert_eq!(c[1].points.len(), 2, "the cut row is left out");
        assert!((c[0].fit.unwrap().slope - 1.0).abs() < 1e-9);
        assert!((c[1].fit.unwrap().slope - 2.0).abs() < 1e-9);
        assert_eq!(slope_text(&c[1].fit), "2.00");
        assert_eq!(slope_text(&None), "–");
        assert_eq!(spread(&c[0].points), 4.0);
        assert_eq!(spread(&[]), 1.0);
        assert!(curves(&t, "stage", "x", "nope").is_err());
    }

    #[test]
    fn a_report_is_written_from_the_csvs() {
        let dir = tempfile::tempdir().unwrap();
        let rows: Vec<Vec<String>> = (0..3)
            .flat_map(|i| {
                let x = 1000 * 4u64.pow(i);
                ["grasps", "reach"].map(|s| {
                    vec![
                        "grasps".into(),
                        x.to_string(),
                        x.to_string(),
                        "facet_spacing=0.006".into(),
                        "20".into(),
                        x.to_string(),
                        (3 * x).to_string(),
                        s.into(),
                        "ok".into(),
                        format!("{}", x as f64 / 1000.0),
                        "100".into(),
                        "1".into(),
                        "0".into(),
                        "".into(),
                    ]
                })
            })
            .collect();
        let text = to_csv(&crate::growth::run::STAGE_COLUMNS, &rows);
        std::fs::write(dir.path().join("grasps.csv"), text).unwrap();
        let files = write_report(dir.path(), false).unwrap();
        assert!(files.iter().any(|f| f.ends_with("grasps_time.svg")));
        assert!(files.iter().any(|f| f.ends_with("grasps_memory.svg")));
        let md = std::fs::read_to_string(dir.path().join("summary.md")).unwrap();
        assert!(md.contains("| reach | 3 | 1.00 | 1.000 | 0.00 |"), "{md}");
        assert!(
            md.contains("| 4000 | 20 | 4000 | 4.00 / 100 | 4.00 / 100 |"),
            "{md}"
        );
    }
}
