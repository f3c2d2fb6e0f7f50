//! The `query` binary run as a user runs it, for the CLI and export tests.

#![allow(dead_code)]

use std::io::Write;
use std::process::{Command, Stdio};

/// Runs the `query` binary with `args`, `stdin` on its standard input (none: empty); returns
/// the exit code (-1 when killed), stdout and stderr.
pub fn query_stdin(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_query"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.unwrap_or("").as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// [`query_stdin`] with nothing on standard input.
pub fn query(args: &[&str]) -> (i32, String, String) {
    query_stdin(args, None)
}

/// `query plan` of the fixture's bar on the plane and the fixed gripper with every grasp
/// (k = 0), before its start and goal.
pub fn plan_args<'a>(db: &'a str, cell: &'a str) -> [&'a str; 11] {
    [
        "plan",
        "--db",
        db,
        "--cell",
        cell,
        "--object",
        "bar",
        "--supports",
        "plane,gripper",
        "--k",
        "0",
    ]
}

/// `query export` of the plan file (`-`: standard input) for the cell into the folder `out`.
pub fn export_args<'a>(plan: &'a str, cell: &'a str, out: &'a str) -> [&'a str; 7] {
    ["export", "--plan", plan, "--cell", cell, "--out", out]
}
