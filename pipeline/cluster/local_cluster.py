"""A local Dask cluster of plain processes on 127.0.0.1: one `dask scheduler` (the head) and
`--workers` `dask worker` processes of one thread each, for `make catalogue` and the tests.

    python pipeline/cluster/local_cluster.py run --dir DIR [--workers 2] -- COMMAND ...

starts the cluster (the scheduler on a free port, its address in DIR/scheduler.json), waits for
every worker, runs COMMAND with `{scheduler}` in its arguments and $SCHEDULER set to the address,
then stops the processes it started (by their ids), also when COMMAND fails or the run is
interrupted, and exits with COMMAND's exit code. From Python: `with LocalCluster(dir) as c:
c.address`.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path


def dask_cli() -> list[str]:
    """The `dask` command of this interpreter's environment."""
    script = Path(sys.executable).parent / "dask"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "dask"]


class LocalCluster:
    """A scheduler and `workers` single-threaded workers, started by `start`, stopped by `stop`
    (or as a context manager)."""

    def __init__(self, directory: Path, workers: int = 2, timeout: float = 60.0):
        self.dir = Path(directory).resolve()
        self.workers = workers
        self.timeout = timeout
        self.procs: list[subprocess.Popen] = []
        self.address = ""

    def _spawn(self, argv: list[str], log: str) -> subprocess.Popen:
        out = open(self.dir / log, "w", encoding="utf-8")
        # A session of its own: a Ctrl-C at the terminal reaches only this script, which stops
        # the processes in order.
        proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                start_new_session=True)
        out.close()
        self.procs.append(proc)
        return proc

    def start(self) -> "LocalCluster":
        self.dir.mkdir(parents=True, exist_ok=True)
        info = self.dir / "scheduler.json"
        info.unlink(missing_ok=True)
        try:
            scheduler = self._spawn(
                dask_cli() + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                              "--scheduler-file", str(info)], "scheduler.log")
            deadline = time.monotonic() + self.timeout
            while not info.is_file():
                if scheduler.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f"the dask scheduler did not start (exit code "
                                       f"{scheduler.poll()}); see {self.dir / 'scheduler.log'}")
                time.sleep(0.2)
            # The file is written once the scheduler listens; a half-written one is retried.
            while True:
                try:
                    self.address = json.loads(info.read_text())["address"]
                    break
                except (ValueError, KeyError):
                    if time.monotonic() > deadline:
                        raise
                    time.sleep(0.2)
            for i in range(self.workers):
                self._spawn(
                    dask_cli() + ["worker", self.address, "--nthreads", "1",
                                  "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                                  "--name", f"local-{i}",
                                  "--local-directory", str(self.dir / f"worker-{i}")],
                    f"worker-{i}.log")
            from distributed import Client

            with Client(self.address, timeout=self.timeout) as client:
                client.wait_for_workers(self.workers, timeout=self.timeout)
        except BaseException:
            self.stop()
            raise
        return self

    def stop(self) -> None:
        """Stops the processes this cluster started: the scheduler's shutdown (it closes its
        workers and itself), then for any still running SIGTERM after 5 s and SIGKILL after 10 s
        more. Each was started in a process group of its own, so the group is signalled: a
        worker's running stage binaries stop with it."""

        def signal_group(proc: subprocess.Popen, sig: int) -> None:
            try:
                os.killpg(proc.pid, sig)  # the group's id is the process's own (new session)
            except ProcessLookupError:
                pass

        if self.address and all(p.poll() is None for p in self.procs[:1]):
            # The scheduler closes its workers and itself at once; signals are the fallback.
            try:
                from distributed import Client

                with Client(self.address, timeout=10) as client:
                    client.shutdown()
            except Exception:  # noqa: BLE001 - any failure falls back to the signals below
                pass
        for proc in reversed(self.procs):
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                signal_group(proc, signal.SIGTERM)
        for proc in reversed(self.procs):
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                signal_group(proc, signal.SIGKILL)
                proc.wait()
            # Its stage binaries may outlive it by a moment; the group is ended too.
            signal_group(proc, signal.SIGKILL)
        self.procs.clear()

    def __enter__(self) -> "LocalCluster":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description="Run a command on a local Dask cluster.")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="start the cluster, run COMMAND, stop the cluster")
    run.add_argument("--dir", type=Path, required=True, help="logs and scheduler.json")
    run.add_argument("--workers", type=int, default=2)
    run.add_argument("argv", nargs=argparse.REMAINDER, help="-- COMMAND ...")
    args = p.parse_args(argv)
    command = [a for a in args.argv]
    if command[:1] == ["--"]:
        command = command[1:]
    if not command:
        p.error("no COMMAND after --")

    def interrupted(signum, _frame):
        raise KeyboardInterrupt(f"signal {signum}")

    signal.signal(signal.SIGTERM, interrupted)
    cluster = LocalCluster(args.dir, args.workers)
    try:
        cluster.start()
        print(f"local_cluster: scheduler {cluster.address}, {args.workers} workers of one "
              f"thread (logs in {cluster.dir})", flush=True)
        env = dict(os.environ, SCHEDULER=cluster.address)
        command = [a.replace("{scheduler}", cluster.address) for a in command]
        return subprocess.run(command, env=env).returncode
    except KeyboardInterrupt:
        print("local_cluster: interrupted; stopping the cluster", file=sys.stderr)
        return 130
    except RuntimeError as e:
        print(f"local_cluster: {e}", file=sys.stderr)
        return 2
    finally:
        cluster.stop()
        print("local_cluster: stopped", flush=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
