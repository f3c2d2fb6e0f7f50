"""Builds a catalogue of parts on a Dask cluster: one task per (part, stage), each running the
stage binary as a subprocess, artifacts in a shared folder, one regrasp database (shard) per part,
and a catalogue database indexing them.

    python pipeline/cluster/driver.py --scheduler tcp://HOST:PORT \\
        --manifest SHARED/parts/manifest.toml --shared SHARED [--cell assets/cells/default.toml]

Per part the tasks are grasps -> placements -> (clusters, reach) -> graph; each part's chain
depends only on itself, so parts proceed independently and a failing part stops none of the
others. A task that fails (non-zero exit, timeout, lost worker) is retried (`--retries`); after
the last attempt the part is reported failed with its stage, exit code and the end of its error
output, in SHARED/report.json and in SHARED/catalogue.sqlite (written by the `catalogue` binary,
atomically).

The shared folder must be the same path on the client and on every worker (a network file
system on a real cluster; the local folder with `local_cluster.py`):

    SHARED/data/<part>/*.parquet      the stages' artifacts
    SHARED/shards/<part>.sqlite       the part's regrasp database (`graph --only <part>`)
    SHARED/logs/<part>/<stage>.log    each stage's output (last attempt), and its attempts
    SHARED/report.json                every part: status, failing stage, exit code, error, times
    SHARED/catalogue.sqlite           the catalogue database (`query plan --db` opens parts in it)

Exit codes: 0 every part built; 1 some part failed (the others are built and listed); 2 bad
arguments, no scheduler, or nothing could be run.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import time
import tomllib
from pathlib import Path

STAGES = ("grasps", "placements", "clusters", "reach", "graph")
# The stage each stage's task waits for (graph waits for both clusters and reach).
UPSTREAM = {
    "grasps": (),
    "placements": ("grasps",),
    "clusters": ("placements",),
    "reach": ("placements",),
    "graph": ("clusters", "reach"),
}
# The stages that take the cell file (clusters does not).
CELL_STAGES = ("grasps", "placements", "reach", "graph")
# How much of a failed stage's error output the report keeps.
TAIL_CHARS = 2000

# A quick profile (the end-to-end tests' coarse settings): about a second a stage for a small
# part. The default runs the stages with their own defaults.
QUICK_ARGS = {
    "grasps": "--param depth_samples=1 --param facet_spacing=0.012 "
    "--param rotation_step=1.0471975511965976",
    "placements": "--param pin_azimuth_step=45",
    "clusters": "--ks 8,24",
    "reach": "--param yaw_samples=4 --param azimuth_samples=2",
    "graph": "",
}


class StageFailed(Exception):
    """A stage of a part failed: its exit code (None: it did not exit) and its output's end."""

    def __init__(self, part: str, stage: str, exit_code: int | None, tail: str):
        super().__init__(part, stage, exit_code, tail)
        self.part, self.stage, self.exit_code, self.tail = part, stage, exit_code, tail

    def __str__(self) -> str:
        last = self.tail.strip().splitlines()[-1] if self.tail.strip() else ""
        return f"part {self.part}: stage {self.stage} failed (exit code {self.exit_code}): {last}"


def write_atomic(path: Path, text: str) -> None:
    """Writes `text` to `path` through a temporary file beside it, renamed into place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def stage_argv(job: dict, stage: str, part: str) -> list[str]:
    """The command line of `stage` for `part` (every path absolute)."""
    shared = Path(job["shared"])
    argv = [
        str(Path(job["bin"]) / stage),
        "--manifest", job["manifest"],
        "--data", str(shared / "data"),
        "--only", part,
        "--threads", str(job["threads"]),
    ]
    if stage in CELL_STAGES:
        argv += ["--cell", job["cell"]]
    if stage == "graph":
        argv += ["--out", str(shared / "shards" / f"{part}.sqlite")]
    return argv + shlex.split(job["stage_args"].get(stage, ""))


def run_stage(job: dict, stage: str, part: str, *upstream: dict) -> dict:
    """The task of (part, stage): runs the stage binary; raises StageFailed when it fails (Dask
    retries it, then reports it). `upstream` are the results of the tasks it waits for."""
    del upstream  # only a dependency: the artifacts are in the shared folder
    logs = Path(job["shared"]) / "logs" / part
    logs.mkdir(parents=True, exist_ok=True)
    with open(logs / f"{stage}.attempts", "a", encoding="utf-8") as f:
        f.write(f"{time.time():.3f} {os.uname().nodename} {os.getpid()}\n")
    argv = stage_argv(job, stage, part)
    started = time.monotonic()
    try:
        done = subprocess.run(
            argv, capture_output=True, text=True, errors="replace", timeout=job["timeout"]
        )
        code, out, err = done.returncode, done.stdout, done.stderr
    except subprocess.TimeoutExpired as e:
        code = None
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = f"timed out after {job['timeout']} s: {shlex.join(argv)}\n"
    except OSError as e:
        code, out, err = None, "", f"cannot run {argv[0]}: {e}\n"
    wall = time.monotonic() - started
    write_atomic(
        logs / f"{stage}.log",
        f"$ {shlex.join(argv)}\n# exit code {code}, {wall:.2f} s\n{out}{err}",
    )
    if code != 0:
        raise StageFailed(part, stage, code, err[-TAIL_CHARS:] or out[-TAIL_CHARS:])
    return {"part": part, "stage": stage, "wall_s": wall}


def attempts(shared: Path, part: str, stage: str) -> int:
    """How many times the stage of the part was started (its attempts file's lines)."""
    try:
        return len((shared / "logs" / part / f"{stage}.attempts").read_text().splitlines())
    except OSError:
        return 0


def part_record(shared: Path, part: str, futures: dict) -> dict:
    """A part's line of the report from its stages' futures (all finished)."""
    record = {"name": part, "status": "ok", "shard": f"shards/{part}.sqlite", "failed_stage": None,
              "exit_code": None, "error": None, "wall_s": {}, "attempts": 0}
    for stage in STAGES:
        record["attempts"] += attempts(shared, part, stage)
        f = futures[stage]
        if f.status == "finished":
            record["wall_s"][stage] = round(f.result()["wall_s"], 3)
            continue
        if record["status"] == "failed":
            continue  # a downstream stage of the failed one: it never ran
        exc = f.exception()
        record["status"], record["shard"] = "failed", None
        # By its fields, not its class: the exception was pickled with its code on a worker.
        if getattr(exc, "part", None) == part and getattr(exc, "stage", None) == stage:
            record["failed_stage"], record["exit_code"], record["error"] = (
                exc.stage, exc.exit_code, exc.tail)
        else:
            # A task the cluster lost (its worker died every attempt, or it was cancelled).
            record["failed_stage"], record["error"] = stage, f"{type(exc).__name__}: {exc}"
    return record


def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description="Build a sharded catalogue of parts on a Dask cluster (see the module doc).")
    p.add_argument("--scheduler", default=os.environ.get("SCHEDULER", ""),
                   help="the Dask scheduler, tcp://HOST:PORT (default: $SCHEDULER); required")
    p.add_argument("--manifest", required=True, type=Path, help="the catalogue's manifest")
    p.add_argument("--shared", required=True, type=Path,
                   help="the shared folder: data, shards, logs, report and catalogue database")
    p.add_argument("--cell", type=Path, default=Path("assets/cells/default.toml"))
    p.add_argument("--bin", type=Path, default=Path("target/release"),
                   help="the folder of the stage binaries (same path on every worker)")
    p.add_argument("--only", default="", help="comma-separated parts (default: every part)")
    p.add_argument("--retries", type=int, default=1, help="retries of a failed task")
    p.add_argument("--timeout", type=float, default=3600.0, help="seconds a stage may run")
    p.add_argument("--threads", type=int, default=1,
                   help="--threads of each stage binary (one per worker thread)")
    p.add_argument("--quick", action="store_true",
                   help="the end-to-end tests' coarse stage settings (about a second a stage)")
    p.add_argument("--stage-args", action="append", default=[], metavar="STAGE=ARGS",
                   help="extra arguments of a stage, e.g. 'clusters=--ks 8,24' (repeatable)")
    return p.parse_args(argv)


def main(argv: list[str]) -> int:
    args = parse_args(argv)
    if not args.scheduler:
        print("driver: no cluster: give --scheduler tcp://HOST:PORT (or $SCHEDULER); "
              "`make catalogue` starts a local one with pipeline/cluster/local_cluster.py",
              file=sys.stderr)
        return 2
    stage_args = dict(QUICK_ARGS) if args.quick else {}
    for item in args.stage_args:
        stage, sep, extra = item.partition("=")
        if not sep or stage not in STAGES:
            print(f"driver: --stage-args {item!r}: expected STAGE=ARGS with a stage of "
                  f"{', '.join(STAGES)}", file=sys.stderr)
            return 2
        stage_args[stage] = f"{stage_args.get(stage, '')} {extra}".strip()
    try:
        manifest = tomllib.loads(args.manifest.read_text(encoding="utf-8"))
        parts = [o["name"] for o in manifest["object"]]
    except (OSError, tomllib.TOMLDecodeError, KeyError, TypeError) as e:
        print(f"driver: {args.manifest}: cannot read the part names: {e}", file=sys.stderr)
        return 2
    if args.only:
        wanted = [p for p in args.only.split(",") if p]
        unknown = [p for p in wanted if p not in parts]
        if unknown:
            print(f"driver: --only: {', '.join(unknown)} not in {args.manifest}", file=sys.stderr)
            return 2
        parts = wanted
    binaries = [args.bin / s for s in (*STAGES, "catalogue")]
    missing = [str(b) for b in binaries if not b.is_file()]
    if missing:
        print(f"driver: missing binaries {', '.join(missing)}: run `cargo build --release "
              "-p regrasp-pipeline --bins` first", file=sys.stderr)
        return 2
    shared = args.shared.resolve()
    job = {
        "shared": str(shared), "manifest": str(args.manifest.resolve()),
        "cell": str(args.cell.resolve()), "bin": str(args.bin.resolve()),
        "threads": args.threads, "timeout": args.timeout, "stage_args": stage_args,
    }
    for sub in ("data", "shards", "logs"):
        (shared / sub).mkdir(parents=True, exist_ok=True)
    # Old attempt counts would add to this run's.
    for part in parts:
        for stage in STAGES:
            (shared / "logs" / part / f"{stage}.attempts").unlink(missing_ok=True)

    import cloudpickle
    from distributed import Client, wait

    # The tasks are pickled with their code, so the workers need not import this file.
    if __name__ != "__main__":
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    started = time.monotonic()
    try:
        client = Client(args.scheduler, timeout=30)
    except (OSError, TimeoutError) as e:
        print(f"driver: cannot reach the scheduler {args.scheduler}: {e}", file=sys.stderr)
        return 2
    with client:
        workers = len(client.scheduler_info(n_workers=-1)["workers"])
        print(f"driver: {len(parts)} parts x {len(STAGES)} stages on {args.scheduler} "
              f"({workers} workers), shared folder {shared}", flush=True)
        futures: dict[str, dict] = {}
        for i, part in enumerate(parts):
            fs: dict = {}
            for stage in STAGES:
                # Earlier parts first, each part's later stages before later parts' first ones,
                # so shards appear part by part.
                fs[stage] = client.submit(
                    run_stage, job, stage, part, *(fs[u] for u in UPSTREAM[stage]),
                    key=f"{stage}-{part}", retries=args.retries, pure=False,
                    priority=len(parts) - i)
            futures[part] = fs
        wait([f for fs in futures.values() for f in fs.values()])
        records = [part_record(shared, part, futures[part]) for part in parts]
    wall = time.monotonic() - started
    failed = [r for r in records if r["status"] != "ok"]
    report = {
        "scheduler": args.scheduler, "workers": workers, "manifest": job["manifest"],
        "cell": job["cell"], "shared": job["shared"], "stage_args": stage_args,
        "retries": args.retries, "wall_s": round(wall, 3), "parts": records,
        "failed": [{"part": r["name"], "stage": r["failed_stage"], "exit_code": r["exit_code"],
                    "error": r["error"]} for r in failed],
    }
    write_atomic(shared / "report.json", json.dumps(report, indent=1) + "\n")
    catalogue = [str(args.bin / "catalogue"), "--manifest", job["manifest"],
                 "--report", str(shared / "report.json"), "--out", str(shared / "catalogue.sqlite"),
                 "--meta", f"cell_file={job['cell']}", "--meta", f"scheduler={args.scheduler}",
                 "--meta", f"wall_s={wall:.3f}"]
    done = subprocess.run(catalogue, capture_output=True, text=True)
    sys.stdout.write(done.stdout)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        print("driver: the catalogue database was not written", file=sys.stderr)
        return 2
    print(f"driver: {len(parts) - len(failed)} of {len(parts)} parts built in {wall:.1f} s "
          f"wall on {workers} workers; report {shared / 'report.json'}")
    for r in failed:
        last = (r["error"] or "").strip().splitlines()
        print(f"driver: FAILED {r['name']}: {r['failed_stage']} (exit code {r['exit_code']}): "
              f"{last[-1] if last else ''}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
