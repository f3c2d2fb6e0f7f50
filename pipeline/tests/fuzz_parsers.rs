//! Property tests over arbitrary bytes for every parser a user feeds directly: the mesh loaders
//! (binary and ASCII STL, OBJ, then validation and mass properties), the manifest, the cell, robot
//! and gripper descriptions, and the plan request's task pose and support set. The property: no
//! input panics, and every refusal of a file names the file.
//!
//! Inputs are seeded mutations of valid files (bit flips, byte and token insertions, deletions,
//! duplications, truncations) and plain random bytes, from `regrasp_query::rng::SplitMix64`, so a
//! failure is reproducible from the seed and index it prints. The stable toolchain has no
//! cargo-fuzz, so this is the harness. By default each target runs a few thousand inputs (a
//! second or two); `REGRASP_FUZZ_SECS=600` runs each target for ten minutes instead (run it under
//! `nice -n 19`), and the counts are printed.

use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::mesh::{read_mesh_bytes, validate, MassProperties, MeshFormat};
use regrasp_query::cell::{Cell, GripperModel, RobotModel};
use regrasp_query::planner::TablePose;
use regrasp_query::rng::SplitMix64;
use regrasp_query::support::SupportSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Words that parsers treat specially, spliced in by the mutator.
const TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "-0",
    "0",
    "-1",
    "4294967295",
    "18446744073709551616",
    "99999999999999999999",
    "0x10",
    "1_0",
    "",
    " ",
    "\n",
    "\r\n",
    "\t",
    "\0",
    ",",
    "+",
    "=",
    "\"",
    "'",
    "[",
    "]",
    "{",
    "}",
    "[[object]]",
    "[object.shape]",
    "[cell]",
    "[robot]",
    "[gripper]",
    "#",
    "\\",
    "\u{feff}",
    "é",
    "facet normal",
    "outer loop",
    "vertex",
    "endloop",
    "endfacet",
    "solid",
    "endsolid",
    "v",
    "vt",
    "vn",
    "f",
    "f 1 2 3",
    "f -1 -2 -3",
    "f 0 0 0",
    "o",
    "g",
    "usemtl",
    "mtllib",
    "plane",
    "pin",
    "gripper",
    "plane,pin",
    "plane+gripper",
];

fn mutate(rng: &mut SplitMix64, seeds: &[Vec<u8>]) -> Vec<u8> {
    if rng.below(16) == 0 {
        let n = rng.below(600);
        return (0..n).map(|_| rng.next_u64() as u8).collect();
    }
    let mut b = seeds[rng.below(seeds.len())].clone();
    for _ in 0..1 + rng.below(8) {
        let len = b.len();
        let at = if len == 0 { 0 } else { rng.below(len + 1) };
        match rng.below(8) {
            0 if len > 0 => {
                let i = rng.below(len);
                b[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                b[i] = rng.next_u64() as u8;
            }
            2 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                b.splice(at..at, t.iter().copied());
            }
            3 if len > 0 => {
                let end = (at + 1 + rng.below(64)).min(len);
                let at = at.min(len - 1);
                b.drain(at..end);
            }
            4 if len > 0 => {
                let start = rng.below(len);
                let end = (start + 1 + rng.below(256)).min(len);
                let piece: Vec<u8> = b[start..end].to_vec();
                b.splice(at..at, piece);
            }
            5 => b.truncate(at),
            6 if len > 0 => {
                // Replace a number-looking run with a token.
                let i = rng.below(len);
                let end = (i..len)
                    .find(|&j| !(b[j].is_ascii_digit() || b[j] == b'.' || b[j] == b'-'))
                    .unwrap_or(len);
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                b.splice(i..end.max(i), t.iter().copied());
            }
            _ => {
                let n = rng.below(8);
                let bytes: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
                b.splice(at..at, bytes);
            }
        }
    }
    b
}

/// Runs `check` on mutated inputs: for `REGRASP_FUZZ_SECS` seconds when set, else `default_count`
/// inputs. Panics (with the seed and the input's index and bytes) when `check` panics or fails.
fn campaign(
    name: &str,
    seed: u64,
    seeds: Vec<Vec<u8>>,
    default_count: u64,
    check: impl Fn(&[u8]) -> Result<(), String>,
) {
    let budget = std::env::var("REGRASP_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
        .map(Duration::from_secs);
    let mut rng = SplitMix64::new(seed);
    let started = Instant::now();
    let mut n = 0u64;
    // Quiet the panic hook on this thread while inputs run: a panic is reported below with the
    // input that caused it. The hook is global, so it is installed once and asks the thread.
    static INSTALL: std::sync::Once = std::sync::Once::new();
    thread_local!(static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) });
    INSTALL.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(|q| q.get()) {
                default(info)
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let mut failure = None;
    loop {
        let done = match budget {
            Some(b) => started.elapsed() >= b,
            None => n >= default_count,
        };
        if done {
            break;
        }
        let input = if n < seeds.len() as u64 {
            seeds[n as usize].clone()
        } else {
            mutate(&mut rng, &seeds)
        };
        match catch_unwind(AssertUnwindSafe(|| check(&input))) {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                failure = Some(format!(
                    "{name}: input {n} (seed {seed}): {e}; input {:?}",
                    String::from_utf8_lossy(&input)
                ))
            }
            Err(p) => {
                let what = p
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| p.downcast_ref::<String>().cloned());
                failure = Some(format!(
                    "{name}: input {n} (seed {seed}) panicked: {}; input {:?}",
                    what.unwrap_or_default(),
                    String::from_utf8_lossy(&input)
                ));
            }
        }
        n += 1;
        if failure.is_some() {
            break;
        }
    }
    QUIET.with(|q| q.set(false));
    eprintln!(
        "fuzz {name}: {n} inputs in {:.1} s, {} crash(es)",
        started.elapsed().as_secs_f64(),
        failure.is_some() as u8
    );
    if let Some(f) = failure {
        panic!("{f}");
    }
}

fn names_the_file(path: &Path, message: &str) -> Result<(), String> {
    if message.contains(&path.display().to_string()) {
        Ok(())
    } else {
        Err(format!(
            "the message does not name {}: {message}",
            path.display()
        ))
    }
}

fn mesh_check(format: MeshFormat, path: &Path) -> impl Fn(&[u8]) -> Result<(), String> + '_ {
    move |bytes| match read_mesh_bytes(path, bytes, format) {
        Err(e) => names_the_file(path, &e.to_string()),
        Ok(mesh) => {
            if let Ok(v) = validate(mesh) {
                let m = MassProperties::of(&v.mesh);
                if !m.volume.is_finite() || m.volume <= 0.0 {
                    return Err(format!("validated, but volume {}", m.volume));
                }
            }
            Ok(())
        }
    }
}

#[test]
fn stl_loaders_never_panic_on_arbitrary_bytes() {
    let el = std::fs::read(root().join("assets/objects/el.stl")).unwrap();
    // The whole el (a closed solid), a small binary STL (its first 12 triangles, header count
    // fixed) and that one's ASCII form.
    let mut small = el[..84 + 50 * 12].to_vec();
    small[80..84].copy_from_slice(&12u32.to_le_bytes());
    let mut ascii = String::from("solid t\n");
    for t in 0..12 {
        let f = &small[84 + 50 * t..84 + 50 * (t + 1)];
        let v = |k: usize| f32::from_le_bytes(f[k..k + 4].try_into().unwrap());
        ascii += &format!("facet normal {} {} {}\nouter loop\n", v(0), v(4), v(8));
        for c in 0..3 {
            let o = 12 + 12 * c;
            ascii += &format!("vertex {} {} {}\n", v(o), v(o + 4), v(o + 8));
        }
        ascii += "endloop\nendfacet\n";
    }
    ascii += "endsolid t\n";
    let path = PathBuf::from("fuzz/part.stl");
    campaign(
        "stl",
        1,
        vec![small, ascii.into_bytes(), el],
        3000,
        mesh_check(MeshFormat::Stl, &path),
    );
}

#[test]
fn obj_loader_never_panics_on_arbitrary_bytes() {
    let cube = "o cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
                f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    let quads = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvn 0 0 1\nvt 0 0\n\
                 f 1/1/1 4/1/1 3/1/1 2/1/1\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    let path = PathBuf::from("fuzz/part.obj");
    campaign(
        "obj",
        2,
        vec![cube.into(), quads.into()],
        3000,
        mesh_check(MeshFormat::Obj, &path),
    );
}

#[test]
fn the_manifest_parser_never_panics_on_arbitrary_bytes() {
    let objects = std::fs::read(root().join("assets/objects.toml")).unwrap();
    let catalogue = std::fs::read(root().join("assets/catalogue.toml")).unwrap();
    let own = b"[[object]]\nname = \"bracket\"\nmesh = \"/path/to/bracket.stl\"\nunit = \"mm\"\n"
        .to_vec();
    let path = root().join("assets/fuzz-manifest.toml");
    campaign(
        "manifest",
        3,
        vec![objects, catalogue, own],
        2000,
        |bytes| {
            let text = String::from_utf8_lossy(bytes);
            match Manifest::parse(&path, &text) {
                Err(e) => names_the_file(&path, &e.to_string()),
                Ok(_) => Ok(()),
            }
        },
    );
}

#[test]
fn the_cell_robot_and_gripper_parsers_never_panic_on_arbitrary_bytes() {
    let dir = tempfile::tempdir().unwrap();
    for f in [
        "robots/irb140.toml",
        "grippers/robotiq_2f85.toml",
        "cells/default.toml",
    ] {
        std::fs::create_dir_all(dir.path().join(f).parent().unwrap()).unwrap();
        std::fs::copy(root().join("assets").join(f), dir.path().join(f)).unwrap();
    }
    // wall.toml for the obstacles' parser and checks.
    let seeds: Vec<Vec<u8>> = [
        "cells/default.toml",
        "cells/wall.toml",
        "robots/irb140.toml",
        "grippers/robotiq_2f85.toml",
    ]
    .iter()
    .map(|f| std::fs::read(root().join("assets").join(f)).unwrap())
    .collect();
    let (cell, robot, gripper) = (
        dir.path().join("cells/fuzz.toml"),
        dir.path().join("robots/fuzz.toml"),
        dir.path().join("grippers/fuzz.toml"),
    );
    campaign("cell", 4, seeds, 1500, |bytes| {
        // The same bytes as each kind of file: most mutations keep the kind of their seed.
        for (path, parse) in [
            (
                &cell,
                &(|p: &Path| Cell::from_file(p).map(|_| ()).map_err(|e| e.to_string()))
                    as &dyn Fn(&Path) -> Result<(), String>,
            ),
            (&robot, &|p: &Path| {
                RobotModel::from_file(p)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            }),
            (&gripper, &|p: &Path| {
                GripperModel::from_file(p)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            }),
        ] {
            std::fs::write(path, bytes).unwrap();
            if let Err(e) = parse(path) {
                // A cell names the robot or gripper file it failed on; that is fine too.
                if !e.contains(&path.display().to_string())
                    && !e.contains("irb140.toml")
                    && !e.contains("robotiq_2f85.toml")
                {
                    return Err(format!("the message does not name {}: {e}", path.display()));
                }
            }
        }
        Ok(())
    });
}

#[test]
fn the_plan_request_parsers_never_panic_on_arbitrary_bytes() {
    let seeds: Vec<Vec<u8>> = [
        "2,0.5,0.1,0",
        " 3, 0.5,-0.1,1.57",
        "0,1e-3,-0.4,-3.14",
        "plane,gripper",
        "plane+pin",
        "pin",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    campaign("plan_request", 5, seeds, 20000, |bytes| {
        let text = String::from_utf8_lossy(bytes);
        if let Err(e) = TablePose::parse(&text) {
            if !e.to_string().contains("bad task pose") {
                return Err(format!("unexpected error kind: {e}"));
            }
        }
        let _ = SupportSet::from_name(&text);
        if bytes.len() >= 32 {
            let a: [f64; 4] = std::array::from_fn(|i| {
                f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap())
            });
            let _ = TablePose::from_array(a);
        }
        Ok(())
    });
}
