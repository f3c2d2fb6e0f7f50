//! Running a stage binary as a child process and measuring it: wall time (spawn to reaping),
//! peak resident set (`ru_maxrss` of `wait4`, which on Linux is the largest of the child and
//! the descendants it waited for), and CPU time; optionally under a cap on its address space
//! (`RLIMIT_AS`, so that an input too large for the machine fails that stage instead of pushing
//! the shared machine out of memory) and a time limit (the child is killed, by its id).

use std::io;
use std::os::unix::process::CommandExt;
use std::process::Command;
use std::time::{Duration, Instant};

/// How a measured child ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// It exited with this code.
    Exited(i32),
    /// A signal ended it (an abort after a failed allocation under the cap is SIGABRT, 6).
    Signalled(i32),
    /// It was still running at the time limit and was killed.
    TimedOut,
}

/// What [`run_measured`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// How it ended.
    pub outcome: Outcome,
    /// Wall time from spawning to reaping, s.
    pub wall_s: f64,
    /// Peak resident set, KiB (Linux's unit of `ru_maxrss`).
    pub max_rss_kib: u64,
    /// User CPU time, s.
    pub user_s: f64,
    /// System CPU time, s.
    pub sys_s: f64,
}

/// Limits on a measured child.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Limits {
    /// Cap on its address space, bytes (`RLIMIT_AS`; None: no cap).
    pub address_space: Option<u64>,
    /// Time after which it is killed (None: no limit).
    pub time: Option<Duration>,
}

fn seconds(t: libc::timeval) -> f64 {
    t.tv_sec as f64 + t.tv_usec as f64 * 1e-6
}

/// Spawns `cmd` (its standard streams as the caller set them) and waits for it, polling
/// `wait4(WNOHANG)` with a sleep of a hundredth of the time elapsed so far (0.2 to 20 ms), so the
/// wall time is within about 1 % or 0.2 ms. Errors: it could not be spawned or waited for.
pub fn run_measured(cmd: &mut Command, limits: Limits) -> io::Result<Measured> {
    if let Some(bytes) = limits.address_space {
        let lim = libc::rlimit {
            rlim_cur: bytes as libc::rlim_t,
            rlim_max: bytes as libc::rlim_t,
        };
        // SAFETY: runs in the forked child before exec; setrlimit is async-signal-safe and the
        // closure touches nothing but its copied `lim`.
        unsafe {
            cmd.pre_exec(move || {
                if libc::setrlimit(libc::RLIMIT_AS, &lim) == 0 {
                    Ok(())
                } else {
                    Err(io::Error::last_os_error())
                }
            });
        }
    }
    let start = Instant::now();
    let child = cmd.spawn()?;
    let pid = child.id() as libc::pid_t;
    let mut killed = false;
    loop {
        let mut status: libc::c_int = 0;
        // SAFETY: a zeroed rusage is a valid value of the plain C struct.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        // SAFETY: `pid` is our own child, not yet reaped (only this loop reaps it); the
        // pointers are to live locals.
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            let wall_s = start.elapsed().as_secs_f64();
            let outcome = if killed {
                Outcome::TimedOut
            } else if libc::WIFEXITED(status) {
                Outcome::Exited(libc::WEXITSTATUS(status))
            } else if libc::WIFSIGNALED(status) {
                Outcome::Signalled(libc::WTERMSIG(status))
            } else {
                Outcome::Exited(-1)
            };
            return Ok(Measured {
                outcome,
                wall_s,
                max_rss_kib: usage.ru_maxrss.max(0) as u64,
                user_s: seconds(usage.ru_utime),
                sys_s: seconds(usage.ru_stime),
            });
        }
        if r < 0 {
            let e = io::Error::last_os_error();
            if e.kind() == io::ErrorKind::Interrupted {
                continue;
            }
            return Err(e);
        }
        let elapsed = start.elapsed();
        if let Some(limit) = limits.time {
            if !killed && elapsed > limit {
                // SAFETY: the child is not reaped yet, so its id is still ours.
                unsafe {
                    libc::kill(pid, libc::SIGKILL);
                }
                killed = true;
            }
        }
        std::thread::sleep(
            (elapsed / 100).clamp(Duration::from_micros(200), Duration::from_millis(20)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_and_signals_are_reported() {
        let m = run_measured(Command::new("sh").args(["-c", "exit 3"]), Limits::default()).unwrap();
        assert_eq!(m.outcome, Outcome::Exited(3));
        assert!(m.max_rss_kib > 0, "a process has some resident memory");
        assert!(m.wall_s > 0.0 && m.wall_s < 5.0);
        let m = run_measured(
            Command::new("sh").args(["-c", "kill -9 $$"]),
            Limits::default(),
        )
        .unwrap();
        assert_eq!(m.outcome, Outcome::Signalled(9));
    }

    #[test]
    fn the_wall_time_is_measured_and_the_time_limit_kills() {
        let m = run_measured(Command::new("sleep").arg("0.3"), Limits::default()).unwrap();
        assert_eq!(m.outcome, Outcome::Exited(0));
        // Under load (a test suite on two cores) the reaping may come late, never early.
        assert!(m.wall_s >= 0.3 && m.wall_s < 10.0, "wall {}", m.wall_s);
        let limits = Limits {
            address_space: None,
            time: Some(Duration::from_millis(100)),
        };
        let m = run_measured(Command::new("sleep").arg("10"), limits).unwrap();
        assert_eq!(m.outcome, Outcome::TimedOut);
        assert!(m.wall_s < 9.0, "killed at the limit, wall {}", m.wall_s);
    }

    #[test]
    fn the_address_space_cap_applies_to_the_child() {
        // `ulimit -v` prints the child's cap in KiB.
        let out = tempfile::NamedTempFile::new().unwrap();
        let limits = Limits {
            address_space: Some(512 << 20),
            time: None,
        };
        let m = run_measured(
            Command::new("sh")
                .args(["-c", "ulimit -v"])
                .stdout(out.reopen().unwrap()),
            limits,
        )
        .unwrap();
        assert_eq!(m.outcome, Outcome::Exited(0));
        let text = std::fs::read_to_string(out.path()).unwrap();
        assert_eq!(text.trim(), "524288");
    }

    #[test]
    fn a_missing_program_is_an_error() {
        assert!(run_measured(&mut Command::new("/nonexistent/stage"), Limits::default()).is_err());
    }
}
