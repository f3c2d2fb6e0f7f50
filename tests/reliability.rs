//! What a hostile but realistic user found (issue 16), end to end on the real binaries in a
//! temporary folder: a cell changed between stages, a corrupted artifact, unreadable input, a
//! closed stdout, stale temporary files, file modes, exit codes and resource limits.

use regrasp::{run, run_ok, workspace};
use regrasp_pipeline::artifacts::grasps::read_grasps;
use regrasp_pipeline::artifacts::ArtifactError;
use std::path::Path;
use std::process::{Command, Stdio};

const COMMON: [&str; 4] = ["--manifest", "assets/objects.toml", "--data", "data"];

fn args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    COMMON
        .iter()
        .copied()
        .chain(extra.iter().copied())
        .collect()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The default cell in the workspace with `from` replaced by `to` in the cell file (or, with
/// `gripper`, in a copy of the gripper file it then names), written as `assets/cells/<name>.toml`.
fn changed_cell(ws: &Path, name: &str, from: &str, to: &str, gripper: bool) -> String {
    let cell = std::fs::read_to_string(ws.join("assets/cells/default.toml")).unwrap();
    let cell = if gripper {
        let g = std::fs::read_to_string(ws.join("assets/grippers/robotiq_2f85.toml")).unwrap();
        assert!(g.contains(from), "{from}");
        std::fs::write(
            ws.join(format!("assets/grippers/{name}.toml")),
            g.replacen(from, to, 1),
        )
        .unwrap();
        cell.replace(
            "../grippers/robotiq_2f85.toml",
            &format!("../grippers/{name}.toml"),
        )
    } else {
        assert!(cell.contains(from), "{from}");
        cell.replacen(from, to, 1)
    };
    std::fs::write(ws.join(format!("assets/cells/{name}.toml")), cell).unwrap();
    format!("assets/cells/{name}.toml")
}

#[test]
fn a_cell_changed_between_stages_is_refused_naming_both_digests_and_the_stage() {
    let ws = workspace();
    let only = ["--only", "el", "--cell", "assets/cells/default.toml"];
    run_ok("grasps", &args(&only), ws.path());
    // Another gripper file (longer pads): the grasps were made with the old one.
    let other_gripper = changed_cell(
        ws.path(),
        "long_pads",
        "pad_length = 0.0375",
        "pad_length = 0.04",
        true,
    );
    let out = run(
        "placements",
        &args(&["--only", "el", "--cell", &other_gripper]),
        ws.path(),
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("grasps.parquet")
            && err.contains("gripper_sha256")
            && err.contains("make grasps")
            && err.contains("long_pads"),
        "{err}"
    );
    assert!(
        !ws.path().join("data/el/placements.parquet").exists(),
        "nothing written"
    );

    // Placements with the default cell, then reach and graph with a 20 mm pin: refused.
    run_ok(
        "placements",
        &args(&[&only[..], &["--param", "pin_azimuth_step=45"]].concat()),
        ws.path(),
    );
    let pin20 = changed_cell(
        ws.path(),
        "pin20",
        "radius = 0.008",
        "radius = 0.020",
        false,
    );
    let out = run(
        "reach",
        &args(&["--only", "el", "--cell", &pin20]),
        ws.path(),
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("placements.parquet")
            && err.contains("cell_sha256")
            && err.contains("make placements"),
        "{err}"
    );
    // Both digests, shortened to 12 hex digits.
    let digests: Vec<&str> = err.split("digest ").skip(1).map(|s| &s[..12]).collect();
    assert_eq!(digests.len(), 2, "{err}");
    assert_ne!(digests[0], digests[1]);
    assert!(
        digests
            .iter()
            .all(|d| d.chars().all(|c| c.is_ascii_hexdigit())),
        "{err}"
    );
    let out = run(
        "graph",
        &args(&[
            "--only",
            "el",
            "--cell",
            &pin20,
            "--out",
            "data/regrasp.sqlite",
        ]),
        ws.path(),
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("placements.parquet") && err.contains("cell_sha256"),
        "{err}"
    );
}

#[test]
fn a_flipped_byte_in_a_data_page_of_grasps_is_refused_naming_the_file_and_column() {
    let ws = workspace();
    run_ok(
        "grasps",
        &args(&["--only", "el", "--cell", "assets/cells/default.toml"]),
        ws.path(),
    );
    let path = ws.path().join("data/el/grasps.parquet");
    let good = std::fs::read(&path).unwrap();
    // Find a byte of the `py` column's compressed pages whose flip still decodes (to other values).
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let chunk = (0..reader.metadata().num_row_groups())
        .flat_map(|g| reader.metadata().row_group(g).columns().to_vec())
        .find(|c| c.column_path().string() == "py")
        .expect("a py column");
    let (start, len) = chunk.byte_range();
    let (start, len) = (start as usize, len as usize);
    let mut found = None;
    // From the middle of the chunk (past the page header) onwards.
    for at in start + len / 2..start + len {
        let mut bytes = good.clone();
        bytes[at] ^= 0x04;
        std::fs::write(&path, &bytes).unwrap();
        match read_grasps(&path) {
            Err(ArtifactError::Corrupt { column, .. }) if column == "py" => {
                found = Some(at);
                break;
            }
            Err(e) => assert!(
                e.to_string().starts_with(&path.display().to_string()),
                "{e}"
            ),
            Ok(_) => {}
        }
    }
    let at = found.expect("some flip in the py page decodes to other values");
    let out = run(
        "placements",
        &args(&["--only", "el", "--cell", "assets/cells/default.toml"]),
        ws.path(),
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "byte {at}: {err}");
    assert!(
        err.contains("data/el/grasps.parquet")
            && err.contains("column `py` is corrupt")
            && err.contains("make grasps"),
        "{err}"
    );

    // A flip in a page header can make the parquet reader itself panic: an error naming the
    // file, without a panic message.
    let mut damaged = None;
    'search: for at in start..start + len {
        for mask in [0x04, 0x80, 0xff] {
            let mut bytes = good.clone();
            bytes[at] ^= mask;
            std::fs::write(&path, &bytes).unwrap();
            if let Err(e) = read_grasps(&path) {
                if e.to_string().contains("the Parquet reader failed") {
                    damaged = Some(at);
                    break 'search;
                }
            }
        }
    }
    eprintln!(
        "flip of byte {at} in py's page: column checksum mismatch; reader failure at {damaged:?}"
    );
    if let Some(at) = damaged {
        let out = run(
            "placements",
            &args(&["--only", "el", "--cell", "assets/cells/default.toml"]),
            ws.path(),
        );
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "byte {at}: {err}");
        assert!(
            err.contains("grasps.parquet") && err.contains("damaged") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn unreadable_input_keeps_its_cause_and_only_a_missing_one_says_run_make_first() {
    let ws = workspace();
    let only = ["--only", "el", "--cell", "assets/cells/default.toml"];
    std::fs::create_dir_all(ws.path().join("data/el")).unwrap();
    std::fs::write(
        ws.path().join("data/el/grasps.parquet"),
        b"PAR1 but nothing else",
    )
    .unwrap();
    let out = run("placements", &args(&only), ws.path());
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("grasps.parquet") && err.contains("not a readable Parquet artifact"),
        "{err}"
    );
    assert!(!err.contains("first"), "{err}");
    std::fs::remove_file(ws.path().join("data/el/grasps.parquet")).unwrap();
    let out = run("placements", &args(&only), ws.path());
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("grasps.parquet: missing; run `make grasps` first"),
        "{err}"
    );
}

#[test]
fn a_closed_stdout_does_not_panic_a_stage() {
    let ws = workspace();
    let mut child = Command::new(regrasp::bin("grasps"))
        .args(args(&[
            "--only",
            "el",
            "--cell",
            "assets/cells/default.toml",
        ]))
        .current_dir(ws.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        read_grasps(&ws.path().join("data/el/grasps.parquet")).is_ok(),
        "the work was still done"
    );
}

#[test]
fn stale_temporary_files_of_a_stage_are_removed_and_artifacts_are_0644() {
    use std::os::unix::fs::PermissionsExt;
    let ws = workspace();
    let dir = ws.path().join("data/el");
    std::fs::create_dir_all(&dir).unwrap();
    let stale = dir.join(".grasps.parquet.tmpX1y2Z3");
    let foreign = dir.join(".placements.parquet.tmpX1y2Z3");
    let mine = dir.join("notes.tmp");
    for f in [&stale, &foreign, &mine] {
        std::fs::write(f, vec![0u8; 4096]).unwrap();
    }
    let out = run_ok(
        "grasps",
        &args(&["--only", "el", "--cell", "assets/cells/default.toml"]),
        ws.path(),
    );
    assert!(
        out.contains(".grasps.parquet.tmpX1y2Z3") && out.contains("interrupted write"),
        "{out}"
    );
    assert!(
        !stale.exists(),
        "the stage's own stale temporary file is removed"
    );
    assert!(
        foreign.exists() && mine.exists(),
        "other files are left alone"
    );
    // Written 0644 subject to the umask (the tests run under 022 or 002): others can read it.
    let mode = std::fs::metadata(dir.join("grasps.parquet"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode & 0o644, 0o644, "mode {mode:o}");
    assert_eq!(mode & 0o111, 0, "mode {mode:o}");
}

#[test]
fn exit_codes_distinguish_usage_from_errors_and_threads_are_capped() {
    let ws = workspace();
    let started = std::time::Instant::now();
    let out = run(
        "grasps",
        &args(&["--only", "el", "--threads", "10000"]),
        ws.path(),
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("at most 256"), "{}", stderr(&out));
    assert!(started.elapsed().as_secs() < 10);
    let out = run(
        "grasps",
        &args(&["--only", "el", "--param", "no_such_param=1"]),
        ws.path(),
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let out = run(
        "clusters",
        &args(&["--only", "el", "--ks", "0,4"]),
        ws.path(),
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    // A configuration error is an error, not a usage error.
    let out = run(
        "grasps",
        &args(&["--only", "el", "--cell", "assets/cells/none.toml"]),
        ws.path(),
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("assets/cells/none.toml"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_fifo_a_device_or_a_directory_as_mesh_is_refused_before_reading() {
    let ws = workspace();
    let fifo = ws.path().join("assets/objects/pipe.stl");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    std::fs::create_dir(ws.path().join("assets/objects/folder.stl")).unwrap();
    let mut manifest = std::fs::read_to_string(ws.path().join("assets/objects.toml")).unwrap();
    for (name, mesh) in [
        ("pipe", "objects/pipe.stl"),
        ("zero", "/dev/zero"),
        ("folder", "objects/folder.stl"),
    ] {
        manifest += &format!("\n[[object]]\nname = \"{name}\"\nmesh = \"{mesh}\"\nunit = \"mm\"\n");
    }
    std::fs::write(ws.path().join("assets/objects.toml"), manifest).unwrap();
    for (name, why) in [
        ("pipe", "not a regular file"),
        ("zero", "not a regular file"),
        ("folder", "is a directory"),
    ] {
        let started = std::time::Instant::now();
        let out = run("grasps", &args(&["--only", name]), ws.path());
        let err = stderr(&out);
        assert!(
            started.elapsed().as_secs() < 10,
            "{name}: took {:?}",
            started.elapsed()
        );
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(why), "{name}: {err}");
    }
}
