//! Crash consistency: stages killed with SIGKILL at seeded random moments (22 kills: 8 of graph,
//! 8 of grasps, 6 of placements, each at a uniform moment within 80 % of a full run's time; a
//! run that finished first does not count and another is started, at most 3 per kill wanted, on a 40 mm cube with 1572 grasps, so that each run takes under a second). After every kill,
//! each file under its final name is the old or the new complete version (it reads, its column
//! checksums verify, its provenance is one of the two); a reader polling the database throughout
//! never sees an error or a half-written graph; and the next full run removes the temporary files
//! the killed runs left and writes the new version.

use regrasp::{bin, run_ok, workspace};
use regrasp_pipeline::artifacts::grasps::read_grasps;
use regrasp_pipeline::artifacts::placements::{read_placement_grasps, read_placements};
use regrasp_query::ids::GraspSet;
use regrasp_query::rng::SplitMix64;
use regrasp_query::store::GraphDb;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A binary STL cube of `side` mm with a corner at the origin.
fn cube_stl(side: f32) -> Vec<u8> {
    let corner = |i: usize| {
        [
            (i & 1) as f32 * side,
            ((i >> 1) & 1) as f32 * side,
            ((i >> 2) & 1) as f32 * side,
        ]
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut stl = vec![0u8; 80];
    stl.extend(12u32.to_le_bytes());
    for q in quads {
        for tri in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            stl.extend([0u8; 12]);
            for v in tri {
                for c in corner(v) {
                    stl.extend(c.to_le_bytes());
                }
            }
            stl.extend([0u8; 2]);
        }
    }
    stl
}

/// Runs `name args` in `cwd` and kills it with SIGKILL after `after` (if still running).
/// Returns whether it was killed before finishing.
fn run_and_kill(name: &str, args: &[&str], cwd: &Path, after: Duration) -> bool {
    let mut child = Command::new(bin(name))
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while started.elapsed() < after {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let killed = child.try_wait().unwrap().is_none();
    child.kill().ok(); // SIGKILL on Unix
    child.wait().unwrap();
    killed
}

/// Temporary files of interrupted writes in `dir`.
fn temps(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains(".tmp"))
        .collect()
}

fn timed(f: impl FnOnce()) -> Duration {
    let t = Instant::now();
    f();
    t.elapsed()
}

#[test]
fn killed_stages_leave_old_or_new_complete_files_and_the_next_run_recovers() {
    let ws = workspace();
    let w = ws.path();
    std::fs::write(w.join("assets/objects/cube.stl"), cube_stl(40.0)).unwrap();
    std::fs::write(
        w.join("assets/cube.toml"),
        "[[object]]\nname = \"cube\"\nmesh = \"objects/cube.stl\"\nunit = \"mm\"\n",
    )
    .unwrap();
    let m = [
        "--manifest",
        "assets/cube.toml",
        "--data",
        "data",
        "--cell",
        "assets/cells/default.toml",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        m.iter().copied().chain(extra.iter().copied()).collect()
    };
    let cluster_args = |ks: &'static str| {
        vec![
            "--manifest",
            "assets/cube.toml",
            "--data",
            "data",
            "--ks",
            ks,
        ]
    };
    let graph_args = with(&["--out", "data/regrasp.sqlite"]);
    let dir = w.join("data/cube");
    let db_path = w.join("data/regrasp.sqlite");

    // The old versions: every stage once.
    // One contact depth instead of three: 1572 grasps, so a graph run takes about 0.4 s.
    run_ok("grasps", &with(&["--param", "depth_samples=1"]), w);
    let placements_time = timed(|| {
        run_ok("placements", &with(&[]), w);
    });
    run_ok("clusters", &cluster_args("2,4"), w);
    run_ok(
        "reach",
        &with(&["--param", "yaw_samples=4", "--param", "azimuth_samples=2"]),
        w,
    );
    let graph_time = timed(|| {
        run_ok("graph", &graph_args, w);
    });
    let ks =
        |p: &Path| -> Vec<u32> { GraphDb::open(p).unwrap().object("cube").unwrap().ks.clone() };
    assert_eq!(ks(&db_path), vec![0, 2, 4]);

    let mut rng = SplitMix64::new(20261215);
    let mut kills = 0;
    let mut killed_with_temp = 0;

    // 1. graph, while a reader polls the database: new clusters (k = 3), so the new database
    //    holds k in [0, 3].
    run_ok("clusters", &cluster_args("3"), w);
    let stop = Arc::new(AtomicBool::new(false));
    let reads = Arc::new(AtomicUsize::new(0));
    let reader = {
        let (stop, reads, db_path) = (stop.clone(), reads.clone(), db_path.clone());
        std::thread::spawn(move || -> Result<(), String> {
            while !stop.load(Ordering::Relaxed) {
                let mut db = GraphDb::open(&db_path).map_err(|e| format!("open: {e}"))?;
                let object = db.object("cube").map_err(|e| format!("object: {e}"))?;
                let ks = object.ks.clone();
                if ks != [0, 2, 4] && ks != [0, 3] {
                    return Err(format!("a reader saw k in {ks:?}"));
                }
                let k = *ks.last().unwrap();
                db.graph(
                    "cube",
                    regrasp_query::support::SupportSet::PAPER[2],
                    GraspSet::from_k(k),
                )
                .map_err(|e| format!("graph: {e}"))?;
                reads.fetch_add(1, Ordering::Relaxed);
            }
            Ok(())
        })
    };
    let (mut stage_kills, mut attempts) = (0, 0);
    while stage_kills < 8 && attempts < 24 {
        attempts += 1;
        let after = Duration::from_secs_f64(rng.next_f64() * graph_time.as_secs_f64() * 0.8);
        if run_and_kill("graph", &graph_args, w, after) {
            stage_kills += 1;
            kills += 1;
            killed_with_temp += !temps(&w.join("data")).is_empty() as usize;
        }
        let k = ks(&db_path);
        assert!(
            k == [0, 2, 4] || k == [0, 3],
            "after a kill at {after:?}: k in {k:?}"
        );
    }
    stop.store(true, Ordering::Relaxed);
    reader.join().unwrap().unwrap();
    assert!(reads.load(Ordering::Relaxed) > 0);
    run_ok("graph", &graph_args, w);
    assert_eq!(ks(&db_path), vec![0, 3]);
    assert!(
        temps(&w.join("data")).is_empty(),
        "the full run removed the killed runs' temporary files"
    );

    // 2. grasps: the new version records another seed.
    let (_, old_grasps) = read_grasps(&dir.join("grasps.parquet")).unwrap();
    let grasps_time = timed(|| {
        run_ok(
            "grasps",
            &with(&["--param", "depth_samples=1", "--param", "seed=2"]),
            w,
        );
    });
    let (_, new_grasps) = read_grasps(&dir.join("grasps.parquet")).unwrap();
    assert_ne!(old_grasps.digest(), new_grasps.digest());
    let grasps_old = with(&["--param", "depth_samples=1", "--param", "seed=1"]);
    let grasps_new = with(&["--param", "depth_samples=1", "--param", "seed=2"]);
    let (mut stage_kills, mut attempts) = (0, 0);
    while stage_kills < 8 && attempts < 24 {
        // Alternate the version being written, so each kill interrupts a real replacement.
        let args = if attempts % 2 == 0 {
            &grasps_old
        } else {
            &grasps_new
        };
        attempts += 1;
        let after = Duration::from_secs_f64(rng.next_f64() * grasps_time.as_secs_f64() * 0.8);
        if run_and_kill("grasps", args, w, after) {
            stage_kills += 1;
            kills += 1;
            killed_with_temp += !temps(&dir).is_empty() as usize;
        }
        let (_, p) = read_grasps(&dir.join("grasps.parquet")).unwrap();
        assert!(
            p.digest() == old_grasps.digest() || p.digest() == new_grasps.digest(),
            "after a kill at {after:?}"
        );
    }
    run_ok("grasps", &grasps_new, w);
    assert_eq!(
        read_grasps(&dir.join("grasps.parquet")).unwrap().1.digest(),
        new_grasps.digest()
    );
    assert!(temps(&dir).is_empty(), "{:?}", temps(&dir));

    // 3. placements, made from the old grasps before, from the new ones now.
    let n_grasps = read_grasps(&dir.join("grasps.parquet")).unwrap().0.len();
    let upstream = |p: &regrasp_pipeline::artifacts::Provenance| p.upstream.get("grasps").cloned();
    let (_, old_pp) = read_placements(&dir.join("placements.parquet"), n_grasps).unwrap();
    let (_, old_up) =
        read_placement_grasps(&dir.join("placement_grasps.parquet"), usize::MAX, n_grasps).unwrap();
    assert_eq!(upstream(&old_pp), Some(old_grasps.digest()));
    // The digests seen after each kill: each must be the old or (known after the last run) the
    // new file's. (The cube's placements do not depend on the grasps' seed, so ids stay in range.)
    let (mut seen_pp, mut seen_up) = (Vec::new(), Vec::new());
    let (mut stage_kills, mut attempts) = (0, 0);
    while stage_kills < 6 && attempts < 18 {
        attempts += 1;
        let after = Duration::from_secs_f64(rng.next_f64() * placements_time.as_secs_f64() * 0.8);
        if run_and_kill("placements", &with(&[]), w, after) {
            stage_kills += 1;
            kills += 1;
            killed_with_temp += !temps(&dir).is_empty() as usize;
        }
        let (placements, pp) = read_placements(&dir.join("placements.parquet"), n_grasps).unwrap();
        let (_, up) = read_placement_grasps(
            &dir.join("placement_grasps.parquet"),
            placements.len(),
            n_grasps,
        )
        .unwrap();
        seen_pp.push(pp.digest());
        seen_up.push(up.digest());
    }
    run_ok("placements", &with(&[]), w);
    let (_, new_pp) = read_placements(&dir.join("placements.parquet"), n_grasps).unwrap();
    let (_, new_up) =
        read_placement_grasps(&dir.join("placement_grasps.parquet"), usize::MAX, n_grasps).unwrap();
    assert_eq!(upstream(&new_pp), Some(new_grasps.digest()));
    assert_ne!(old_pp.digest(), new_pp.digest());
    for d in &seen_pp {
        assert!(
            *d == old_pp.digest() || *d == new_pp.digest(),
            "placements.parquet was neither old nor new"
        );
    }
    for d in &seen_up {
        assert!(
            *d == old_up.digest() || *d == new_up.digest(),
            "placement_grasps.parquet was neither old nor new"
        );
    }
    assert!(temps(&dir).is_empty(), "{:?}", temps(&dir));

    eprintln!(
        "crash: {kills} kills (SIGKILL before the run finished), {killed_with_temp} left a temporary file; {} reads of the database during the graph kills saw no error",
        reads.load(Ordering::Relaxed)
    );
    assert!(
        kills >= 20,
        "only {kills} runs were killed before they finished"
    );
}
