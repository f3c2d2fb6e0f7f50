//! The `experiment` binary end to end on a small database the real stages built (one part,
//! coarse grasps, one trial per square): it exits 0 with every found plan checked, writes its
//! trials, figures and report, the report's tables have a row per object and support set, a
//! missing font costs only the PNGs (exit code 1, the error names the font), and bad arguments
//! are refused with exit code 2 naming what is wrong.

use regrasp::{run, small_database, workspace};
use regrasp_pipeline::artifacts::read_artifact;
use regrasp_pipeline::artifacts::results::TRIALS;
use regrasp_report::experiment::plot::DEFAULT_FONT;

const PAPER_SETS: [&str; 4] = ["plane", "plane+pin", "plane+gripper", "plane+pin+gripper"];

/// The first cell of each body row of the first table after the heading that starts with
/// `heading`, and the table's header line.
fn table(report: &str, heading: &str) -> (String, Vec<String>) {
    let at = report
        .find(&format!("\n{heading}"))
        .unwrap_or_else(|| panic!("no heading {heading:?} in the report:\n{report}"));
    let mut lines = report[at..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'));
    let header = lines.next().unwrap_or_default().to_string();
    let rows = lines
        .skip(1) // the |---| line
        .map(|l| l.split('|').nth(1).unwrap().trim().to_string())
        .collect();
    (header, rows)
}

/// The experiment on the small database with `trials` per square, writing to `out`.
fn experiment_args<'a>(trials: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    [
        "--db",
        "data/regrasp.sqlite",
        "--cell",
        "assets/cells/default.toml",
        "--manifest",
        "assets/objects.toml",
        "--data",
        "data",
        "--trials",
        trials,
        "--out",
        out,
    ]
    .into_iter()
    .chain(extra.iter().copied())
    .collect()
}

#[test]
fn the_experiment_writes_its_trials_figures_and_report_on_a_small_database() {
    let ws = workspace();
    small_database(ws.path(), "el");
    let font = std::path::Path::new(DEFAULT_FONT).is_file();
    let done = run(
        "experiment",
        &experiment_args("1", "results", &[]),
        ws.path(),
    );
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&done.stdout),
        String::from_utf8_lossy(&done.stderr)
    );
    // Without the machine's font the PNGs are missing and the run says so with exit code 1.
    assert_eq!(done.status.code(), Some(if font { 0 } else { 1 }), "{text}");
    assert!(text.contains("plans checked, 0 failed"), "{text}");
    // Table I's build times: placements, reach and graph rerun per support, as the database was
    // built.
    assert!(
        text.contains("build: plane") && !text.contains("build not measured"),
        "{text}"
    );
    let dir = ws.path().join("results");
    let mut expected = vec!["trials.parquet".to_string(), "report.md".to_string()];
    for stem in ["success_by_support", "success_vs_k", "success_grid_el"] {
        expected.push(format!("{stem}.svg"));
        if font {
            expected.push(format!("{stem}.png"));
        }
    }
    for name in &expected {
        assert!(dir.join(name).is_file(), "{name} missing:\n{text}");
        assert!(
            text.contains(&format!("experiment: wrote results/{name}")),
            "{name} not reported:\n{text}"
        );
    }
    let mut written: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    expected.sort();
    assert_eq!(written, expected);

    // 300 squares, one trial each: the four support sets at k = 24, and the sweep's k = 8 and
    // k = all (0) with plane+gripper.
    let (trials, prov) = read_artifact(&dir.join("trials.parquet"), &TRIALS).unwrap();
    assert_eq!(trials.rows(), 6 * 300);
    assert_eq!(
        (prov.params["trials"].as_str(), prov.params["k"].as_str()),
        ("1", "24")
    );
    let (supports, k) = (trials.utf8("supports").unwrap(), trials.u32("k").unwrap());
    for set in PAPER_SETS {
        let n = supports
            .iter()
            .zip(k)
            .filter(|&(s, &k)| s == set && k == 24)
            .count();
        assert_eq!(n, 300, "{set} at k = 24");
    }
    for kk in [0, 8] {
        let n = supports
            .iter()
            .zip(k)
            .filter(|&(s, &k)| s == "plane+gripper" && k == kk)
            .count();
        assert_eq!(n, 300, "plane+gripper at k = {kk}");
    }
    let (found, ok) = (
        trials.bool("found").unwrap(),
        trials.bool("checked_ok").unwrap(),
    );
    assert!(
        found.iter().filter(|&&f| f).count() > 1000,
        "most tasks are solved"
    );
    assert!(found.iter().zip(ok).all(|(&f, &c)| !f || c));

    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("plans checked, 0 failed."), "{report}");
    let (header, rows) = table(&report, "## Success rate per object and support set");
    assert_eq!(header, format!("| object | {} |", PAPER_SETS.join(" | ")));
    assert_eq!(rows, ["el", "**all objects**"]);
    let (_, rows) = table(&report, "## Why tasks fail");
    assert_eq!(rows, PAPER_SETS);
    let (_, rows) = table(&report, "## Offline build time and online search time");
    assert_eq!(
        rows, PAPER_SETS,
        "Table I: every support set was built and timed"
    );
    let (_, rows) = table(&report, "## Graph complexity before and after clustering");
    assert_eq!(rows[0], "paper: gripper");
    assert_eq!(rows[1..], PAPER_SETS, "Table II");
    let (header, rows) = table(&report, "## Success rate against k");
    assert!(header.contains("| k = 8 | k = 24 | k = all |"), "{header}");
    assert_eq!(rows, ["el", "**all objects**"]);
}

#[test]
fn a_missing_font_costs_the_pngs_and_bad_arguments_are_refused_with_exit_code_2() {
    let ws = workspace();
    small_database(ws.path(), "el");
    let quick = ["--no-sweep", "--skip-build-times"];
    let no_font = run(
        "experiment",
        &experiment_args(
            "1",
            "results",
            &[&quick[..], &["--font", "/nonexistent/font.ttf"]].concat(),
        ),
        ws.path(),
    );
    let err = String::from_utf8_lossy(&no_font.stderr);
    assert_eq!(no_font.status.code(), Some(1), "{err}");
    assert!(err.contains("/nonexistent/font.ttf"), "{err}");
    let dir = ws.path().join("results");
    assert!(dir.join("report.md").is_file() && dir.join("success_by_support.svg").is_file());
    assert!(!dir.join("success_by_support.png").exists());

    for (trials, extra, says) in [
        (
            "1",
            &["--objects", "nope"][..],
            "object `nope` is not in the database (it has: el)",
        ),
        ("0", &[][..], "--trials must be at least 1"),
        ("1", &["--k", "5"][..], "k = 5 is not in the database"),
        ("1", &["--threads", "many"][..], "--threads"),
    ] {
        let bad = run(
            "experiment",
            &experiment_args(trials, "bad", &[&quick[..], extra].concat()),
            ws.path(),
        );
        let err = String::from_utf8_lossy(&bad.stderr);
        assert_eq!(bad.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: {err}");
        assert!(!ws.path().join("bad").exists(), "{extra:?} wrote results");
    }
    // A database that does not exist is named.
    let missing = run(
        "experiment",
        &["--db", "nowhere.sqlite", "--out", "bad"],
        ws.path(),
    );
    let err = String::from_utf8_lossy(&missing.stderr);
    assert_eq!(missing.status.code(), Some(2), "{err}");
    assert!(err.contains("nowhere.sqlite"), "{err}");
    assert!(!ws.path().join("nowhere.sqlite").exists());
}
