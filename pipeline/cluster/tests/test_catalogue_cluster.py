"""End to end on a local Dask cluster (the project's local_cluster.py: a scheduler and two
single-threaded workers): a generated catalogue of three parts, one with a corrupt mesh, built by
the driver with the quick stage settings; every good part's shard exists and is listed ok with its
graph complexity, and the corrupt part is reported failed with its stage while the others build.

Needs the release binaries (`make test` builds them first) and dask (the Makefile's python
target installs it)."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
BIN = ROOT / "target" / "release"
sys.path.insert(0, str(ROOT / "pipeline" / "cluster"))

import driver  # noqa: E402
from local_cluster import LocalCluster  # noqa: E402

# Small parts: a washer, a wedge and a cross (indices 1, 5 and 8 of seed 1's catalogue).
PARTS = 9
KEEP = ("washer_001", "wedge_005", "cross_008")
BROKEN = "wedge_005"


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    for b in ("assets", "catalogue", *driver.STAGES):
        if not (BIN / b).is_file():
            pytest.skip(f"{BIN / b} is missing: run `cargo build --release --workspace "
                        "--exclude regrasp-python --bins` first")
    shared = tmp_path_factory.mktemp("catalogue")
    parts = shared / "parts"
    subprocess.run([str(BIN / "assets"), "--generate", str(PARTS), "--seed", "1",
                    "--out", str(parts)], check=True, capture_output=True)
    # A corrupt mesh: the STL's triangle count says more triangles than the file holds.
    mesh = parts / "meshes" / f"{BROKEN}.stl"
    data = bytearray(mesh.read_bytes())
    data[80:84] = (10**6).to_bytes(4, "little")
    mesh.write_bytes(bytes(data))
    with LocalCluster(shared / "cluster", workers=2) as cluster:
        done = subprocess.run(
            [sys.executable, str(ROOT / "pipeline" / "cluster" / "driver.py"),
             "--scheduler", cluster.address, "--manifest", str(parts / "manifest.toml"),
             "--shared", str(shared), "--cell", str(ROOT / "assets" / "cells" / "default.toml"),
             "--bin", str(BIN), "--quick", "--only", ",".join(KEEP)],
            capture_output=True, text=True, timeout=300)
    return shared, done


def test_good_parts_are_built_and_listed(built):
    shared, done = built
    # Exit 1: a part failed, the others are built.
    assert done.returncode == 1, done.stdout + done.stderr
    db = sqlite3.connect(shared / "catalogue.sqlite")
    meta = dict(db.execute("SELECT key, value FROM meta"))
    assert meta["kind"] == "catalogue"
    rows = {name: (shard, status, mesh) for name, shard, status, mesh in
            db.execute("SELECT name, shard, status, mesh_sha256 FROM parts")}
    # The parts run (--only), the failed one too.
    assert set(rows) == set(KEEP)
    for part in KEEP:
        if part == BROKEN:
            continue
        shard, status, mesh = rows[part]
        assert status == "ok", part
        assert shard == f"shards/{part}.sqlite"
        assert (shared / shard).is_file()
        assert len(mesh) == 64
        n, = db.execute("SELECT COUNT(*) FROM graph_complexity WHERE object = ?", (part,)).fetchone()
        assert n > 0, part
        times = db.execute("SELECT grasps_s, placements_s, clusters_s, reach_s, graph_s FROM parts "
                           "WHERE name = ?", (part,)).fetchone()
        assert all(t is not None and t > 0 for t in times), times


def test_the_corrupt_part_is_reported_failed_with_its_stage(built):
    shared, done = built
    report = json.loads((shared / "report.json").read_text())
    failed = {f["part"]: f for f in report["failed"]}
    assert set(failed) == {BROKEN}
    assert failed[BROKEN]["stage"] == "grasps"
    assert failed[BROKEN]["exit_code"] == 1
    assert f"{BROKEN}.stl" in failed[BROKEN]["error"]
    # Retried once (Dask retries=1), then reported.
    assert (shared / "logs" / BROKEN / "grasps.attempts").read_text().count("\n") == 2
    db = sqlite3.connect(shared / "catalogue.sqlite")
    status, stage, code, shard = db.execute(
        "SELECT status, failed_stage, exit_code, shard FROM parts WHERE name = ?",
        (BROKEN,)).fetchone()
    assert (status, stage, code, shard) == ("failed", "grasps", 1, None)
    assert not (shared / "shards" / f"{BROKEN}.sqlite").exists()
    assert f"FAILED {BROKEN}: grasps" in done.stdout


def test_the_query_cli_plans_through_the_catalogue(built):
    shared, _ = built
    cat = str(shared / "catalogue.sqlite")
    out = subprocess.run([str(BIN / "query"), "inspect", "--db", cat, "--object", "washer_001"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("object washer_001:")
    out = subprocess.run([str(BIN / "query"), "inspect", "--db", cat, "--object", BROKEN],
                         capture_output=True, text=True)
    assert out.returncode == 1
    assert cat in out.stderr and f"`{BROKEN}`" in out.stderr and "grasps" in out.stderr


def test_without_a_scheduler_the_driver_says_so(tmp_path):
    done = subprocess.run(
        [sys.executable, str(ROOT / "pipeline" / "cluster" / "driver.py"),
         "--manifest", str(tmp_path / "m.toml"), "--shared", str(tmp_path)],
        capture_output=True, text=True, env={"PATH": "/usr/bin:/bin"})
    assert done.returncode == 2
    assert "no cluster" in done.stderr and "--scheduler" in done.stderr
