//! The `ablations` binary end to end on one small part: it writes its report, its figure and one
//! trials file per variant, every found plan passes the checker, the baseline's trials read back
//! with their variant recorded, and a bad manifest is refused with exit code 2 naming the file.

use regrasp::{run, run_ok, workspace};
use regrasp_pipeline::artifacts::read_artifact;
use regrasp_pipeline::artifacts::results::TRIALS;

#[test]
fn ablations_write_a_report_and_one_checked_trials_file_per_variant() {
    let ws = workspace();
    let out = run_ok(
        "ablations",
        &[
            "--manifest",
            "assets/catalogue.toml",
            "--objects",
            "angle_bracket",
            "--cell",
            "assets/cells/default.toml",
            "--cells",
            "assets/cells/wall.toml",
            "--only",
            "yaw,cell",
            "--trials",
            "1",
            "--out",
            "results",
        ],
        ws.path(),
    );
    let dir = ws.path().join("results");
    let report = std::fs::read_to_string(dir.join("ablations.md")).unwrap();
    for label in [
        "baseline: the study's defaults",
        "station yaw samples: 1 per plane placement",
        "cell: wall",
    ] {
        assert!(
            report.contains(label),
            "{label} missing from the report:\n{out}"
        );
    }
    assert!(report.contains("found plans checked, 0 failed"), "{report}");
    assert!(dir.join("ablations_success.svg").is_file());
    let files: Vec<_> = std::fs::read_dir(dir.join("ablations"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 4, "{files:?}");
    let base = files
        .iter()
        .find(|f| {
            f.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("00_baseline")
        })
        .unwrap();
    let (table, prov) = read_artifact(base, &TRIALS).unwrap();
    assert_eq!(prov.params["variant"], "baseline: the study's defaults");
    // 300 squares, one trial each, four support sets; the bracket needs the pin, so some succeed.
    assert_eq!(table.rows(), 4 * 300);
    let found = table.bool("found").unwrap();
    let ok = table.bool("checked_ok").unwrap();
    assert!(found.iter().any(|&f| f) && found.iter().any(|&f| !f));
    assert!(found.iter().zip(ok).all(|(&f, &c)| !f || c));

    let bad = run(
        "ablations",
        &["--manifest", "nope.toml", "--out", "results"],
        ws.path(),
    );
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{err}");
    assert!(err.contains("nope.toml"), "{err}");
}
