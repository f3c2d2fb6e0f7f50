//! The offline stages as the growth curves run them: their order and inputs, the command line of
//! each, what a finished or failed run is recorded as, and the figures read from their output.

use super::fit::extrapolate;
use super::measure::{Measured, Outcome};

/// The measured stages, in pipeline order.
pub const STAGES: [&str; 5] = ["grasps", "placements", "clusters", "reach", "graph"];

/// The stages whose artifacts `stage` reads (it cannot run without them).
pub fn needs(stage: &str) -> &'static [&'static str] {
    match stage {
        "placements" => &["grasps"],
        "clusters" | "reach" => &["placements"],
        "graph" => &["clusters", "reach"],
        _ => &[],
    }
}

/// What became of one stage at one input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// It ran and exited 0.
    Ok,
    /// Not run or stopped because the input is too large for the limits: the reason.
    Cut(String),
    /// Not run because a stage it needs did not finish, or it was cut at a smaller input.
    Skipped(String),
    /// It failed: the reason (exit code or signal).
    Failed(String),
}

impl Status {
    /// The text of the CSV's `status` column: `ok`, `cut: ...`, `skipped: ...`, `failed: ...`.
    pub fn text(&self) -> String {
        match self {
            Status::Ok => "ok".into(),
            Status::Cut(r) => format!("cut: {r}"),
            Status::Skipped(r) => format!("skipped: {r}"),
            Status::Failed(r) => format!("failed: {r}"),
        }
    }

    /// Whether the stage finished.
    pub fn is_ok(&self) -> bool {
        *self == Status::Ok
    }
}

/// The status of a finished child: its outcome, with its standard error to tell an allocation
/// refused under the address-space cap (Rust prints "memory allocation of N bytes failed" and
/// aborts) from another failure.
pub fn classify(m: &Measured, stderr: &str, cap_gib: f64, limit_s: f64) -> Status {
    let oom = stderr.contains("memory allocation of") || stderr.contains("out of memory");
    match m.outcome {
        Outcome::Exited(0) => Status::Ok,
        Outcome::TimedOut => Status::Cut(format!("over the time limit of {limit_s:.0} s")),
        _ if oom => Status::Cut(format!("over the memory cap of {cap_gib:.1} GiB")),
        Outcome::Exited(c) => Status::Failed(format!("exit code {c}")),
        Outcome::Signalled(s) => Status::Failed(format!("signal {s}")),
    }
}

/// Whether a stage should be cut before it runs at input `x`: when the power law through its
/// two largest finished inputs (slope at least 1, see [`extrapolate`]) predicts a peak resident
/// set above 90 % of the cap or a time above the limit. `done` holds (x, wall s, peak KiB) of the
/// finished inputs.
pub fn predicted_cut(
    done: &[(f64, f64, f64)],
    x: f64,
    cap_gib: f64,
    limit_s: f64,
) -> Option<String> {
    let time: Vec<(f64, f64)> = done.iter().map(|d| (d.0, d.1)).collect();
    let mem: Vec<(f64, f64)> = done.iter().map(|d| (d.0, d.2)).collect();
    if let Some(kib) = extrapolate(&mem, x) {
        let gib = kib / (1024.0 * 1024.0);
        if gib > 0.9 * cap_gib {
            return Some(format!(
                "predicted peak {gib:.1} GiB over the memory cap of {cap_gib:.1} GiB"
            ));
        }
    }
    if let Some(s) = extrapolate(&time, x) {
        if s > limit_s {
            return Some(format!(
                "predicted {s:.0} s over the time limit of {limit_s:.0} s"
            ));
        }
    }
    None
}

/// The grasp count the grasps stage prints for `object`: its line
/// `grasps: <object> <N> grasps (...)`.
pub fn parse_grasp_count(stdout: &str, object: &str) -> Option<u64> {
    stdout.lines().find_map(|l| {
        let mut w = l.split_whitespace();
        if w.next()? != "grasps:" || w.next()? != object {
            return None;
        }
        let n = w.next()?.parse().ok()?;
        (w.next()? == "grasps").then_some(n)
    })
}

/// The last `n` lines of a log, for an error message.
pub fn tail(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(outcome: Outcome) -> Measured {
        Measured {
            outcome,
            wall_s: 1.0,
            max_rss_kib: 10,
            user_s: 0.5,
            sys_s: 0.1,
        }
    }

    #[test]
    fn the_grasp_count_is_read_from_the_stage_line() {
        let out = "grasps: cell ok\ngrasps: el        3926 grasps (facet 3926, curved 0), 8640 candidate poses (0.03 s)\n";
        assert_eq!(parse_grasp_count(out, "el"), Some(3926));
        assert_eq!(parse_grasp_count(out, "tee"), None);
        assert_eq!(parse_grasp_count("grasps: el failed: no mesh", "el"), None);
        assert_eq!(parse_grasp_count("", "el"), None);
    }

    #[test]
    fn outcomes_are_classified() {
        assert_eq!(
            classify(&measured(Outcome::Exited(0)), "", 8.0, 600.0),
            Status::Ok
        );
        assert_eq!(
            classify(
                &measured(Outcome::Exited(1)),
                "error: el: no mesh",
                8.0,
                600.0
            ),
            Status::Failed("exit code 1".into())
        );
        let oom = "memory allocation of 123456 bytes failed\n";
        assert_eq!(
            classify(&measured(Outcome::Signalled(6)), oom, 8.0, 600.0).text(),
            "cut: over the memory cap of 8.0 GiB"
        );
        assert_eq!(
            classify(&measured(Outcome::Signalled(11)), "", 8.0, 600.0),
            Status::Failed("signal 11".into())
        );
        assert_eq!(
            classify(&measured(Outcome::TimedOut), "", 8.0, 600.0).text(),
            "cut: over the time limit of 600 s"
        );
    }

    #[test]
    fn a_stage_is_cut_when_its_prediction_exceeds_a_limit() {
        // Quadratic in memory: 1 GiB at 1k, 4 GiB at 2k -> 16 GiB at 4k, over an 8 GiB cap.
        let g = 1024.0 * 1024.0;
        let done = [(1000.0, 10.0, 1.0 * g), (2000.0, 20.0, 4.0 * g)];
        let cut = predicted_cut(&done, 4000.0, 8.0, 600.0).unwrap();
        assert!(cut.contains("16.0 GiB"), "{cut}");
        assert_eq!(predicted_cut(&done, 2500.0, 8.0, 600.0), None);
        // Time: linear 10 s per 1k -> 1000 s at 100k, over 600 s.
        let done = [(1000.0, 10.0, 1.0), (2000.0, 20.0, 2.0)];
        assert!(predicted_cut(&done, 100_000.0, 8.0, 600.0)
            .unwrap()
            .contains("time limit"));
        assert_eq!(predicted_cut(&[], 1e9, 8.0, 600.0), None);
    }

    #[test]
    fn dependencies_and_tails() {
        assert_eq!(needs("graph"), &["clusters", "reach"]);
        assert!(needs("grasps").is_empty());
        for s in STAGES {
            for d in needs(s) {
                let (i, j) = (
                    STAGES.iter().position(|x| x == d).unwrap(),
                    STAGES.iter().position(|x| *x == s).unwrap(),
                );
                assert!(i < j, "{d} runs before {s}");
            }
        }
        assert_eq!(tail("a\nb\nc", 2), "b\nc");
        assert_eq!(tail("a", 5), "a");
    }
}
