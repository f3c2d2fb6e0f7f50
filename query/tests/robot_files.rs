//! The IRB140 from its URDF and from its OPW YAML is the IRB140 of `irb140.toml`: the same
//! parameters, forward and inverse kinematics, and the same plans on the fixture; robot files
//! that name their kinematics wrongly are refused naming the file and the field.

mod support;

use regrasp_query::cell::robot_files::{
    fk_agreement, read_opw_yaml, read_urdf, CHECK_CONFIGURATIONS,
};
use regrasp_query::cell::{Cell, RobotModel};
use regrasp_query::kinematics::Arm;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::rng::SplitMix64;
use regrasp_query::support::SupportSet;
use std::path::{Path, PathBuf};
use support::fixture;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots")
}

fn model(file: &str) -> RobotModel {
    RobotModel::from_file(&robots().join(file)).unwrap()
}

fn random_q(rng: &mut SplitMix64, arm: &Arm) -> [f64; 6] {
    let l = arm.limits();
    std::array::from_fn(|i| l.min[i] + (l.max[i] - l.min[i]) * rng.next_f64())
}

#[test]
fn the_urdf_import_agrees_with_the_urdf_chain_on_a_thousand_configurations() {
    let start = std::time::Instant::now();
    let urdf = read_urdf(&robots().join("irb140.urdf"), None, None).unwrap();
    eprintln!(
        "irb140.urdf read, derived and checked in {:.2} ms",
        start.elapsed().as_secs_f64() * 1e3
    );
    // The check every import runs, and the same on another seed.
    let arm = Arm::new(urdf.opw.clone(), urdf.limits.clone()).unwrap();
    let again = fk_agreement(&urdf.chain, &arm, CHECK_CONFIGURATIONS, 20261215);
    for a in [urdf.check, again] {
        eprintln!(
            "URDF chain vs OPW from the URDF, {} configurations: position {:.3e} m, rotation {:.3e} rad",
            a.configurations, a.position, a.rotation
        );
        assert_eq!(a.configurations, 1000);
        assert!(a.position <= 1e-9 && a.rotation <= 1e-9, "{a:?}");
    }
    // The TOML's arm against the URDF chain: the independent path, not via the derived numbers.
    let toml = Arm::from_model(&model("irb140.toml")).unwrap();
    let a = fk_agreement(&urdf.chain, &toml, CHECK_CONFIGURATIONS, 20261215);
    eprintln!(
        "URDF chain vs irb140.toml: position {:.3e} m, rotation {:.3e} rad",
        a.position, a.rotation
    );
    assert!(a.position <= 1e-9 && a.rotation <= 1e-9, "{a:?}");
    // And the YAML's, which has no chain of its own to be checked against.
    let yaml = Arm::new(
        read_opw_yaml(&robots().join("opw_parameters_irb140.yaml")).unwrap(),
        urdf.limits.clone(),
    )
    .unwrap();
    let a = fk_agreement(&urdf.chain, &yaml, CHECK_CONFIGURATIONS, 20261215);
    eprintln!(
        "URDF chain vs opw_parameters_irb140.yaml: position {:.3e} m, rotation {:.3e} rad",
        a.position, a.rotation
    );
    assert!(a.position <= 1e-9 && a.rotation <= 1e-9, "{a:?}");
}

#[test]
fn urdf_and_yaml_give_the_toml_parameters_fk_and_ik() {
    let toml = model("irb140.toml");
    let urdf = read_urdf(&robots().join("irb140.urdf"), None, None).unwrap();
    let yaml = read_opw_yaml(&robots().join("opw_parameters_irb140.yaml")).unwrap();
    let t = &toml.opw;
    for o in [&urdf.opw, &yaml] {
        let pairs = [
            (o.a1, t.a1),
            (o.a2, t.a2),
            (o.b, t.b),
            (o.c1, t.c1),
            (o.c2, t.c2),
            (o.c3, t.c3),
            (o.c4, t.c4),
        ];
        let offsets = (0..6).map(|i| (o.offsets[i], t.offsets[i]));
        let signs = (0..6).map(|i| (o.signs[i], t.signs[i]));
        for (a, b) in pairs.into_iter().chain(offsets).chain(signs) {
            assert!((a - b).abs() <= 1e-12, "{o:?} vs {t:?}");
        }
    }
    for i in 0..6 {
        assert!(
            (urdf.limits.min[i] - toml.limits.min[i]).abs() <= 1e-12
                && (urdf.limits.max[i] - toml.limits.max[i]).abs() <= 1e-12
        );
    }
    let arms = [
        model("irb140.toml"),
        model("irb140_urdf.toml"),
        model("irb140_yaml.toml"),
    ]
    .map(|m| Arm::from_model(&m).unwrap());
    let mut rng = SplitMix64::new(140);
    let (mut solutions, mut poses) = (0, 0);
    for _ in 0..1000 {
        let q = random_q(&mut rng, &arms[0]);
        let pose = arms[0].fk(&q);
        let ik = arms[0].ik(&pose);
        for other in &arms[1..] {
            assert_eq!(other.fk(&q), pose, "FK at {q:?}");
            assert_eq!(other.ik(&pose).as_slice(), ik.as_slice(), "IK at {q:?}");
        }
        poses += 1;
        solutions += ik.len();
    }
    eprintln!("{poses} seeded poses, {solutions} IK solutions, identical from TOML, URDF and YAML");
    assert!(
        solutions >= poses,
        "every pose of a configuration within the limits has a solution"
    );
}

/// The default cell copied to `dir` with its robot file `robot` (in `assets/robots/`).
fn cell_with_robot(dir: &Path, robot: &str) -> PathBuf {
    let text = std::fs::read_to_string(fixture::cell_path()).unwrap();
    let root = fixture::cell_path().parent().unwrap().to_path_buf();
    assert!(text.contains("\"../robots/irb140.toml\""));
    let text = text
        .replace(
            "\"../robots/irb140.toml\"",
            &format!("{:?}", robots().join(robot)),
        )
        .replace(
            "\"../grippers/robotiq_2f85.toml\"",
            &format!("{:?}", root.join("../grippers/robotiq_2f85.toml")),
        );
    let path = dir.join(format!("cell_{robot}"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_robot_from_toml_urdf_and_yaml_plans_a_hundred_seeded_tasks_identically() {
    let (dir, f) = fixture::current();
    let cells = ["irb140.toml", "irb140_urdf.toml", "irb140_yaml.toml"]
        .map(|r| cell_with_robot(dir.path(), r));
    let mut planners: Vec<Planner> = cells
        .iter()
        .map(|c| Planner::open(&f.path, c).unwrap())
        .collect();
    assert!(planners[1].cell().robot_path.ends_with("irb140_urdf.toml"));
    let object = planners[0].db().object("bar").unwrap();
    let grid = planners[0].cell().grid.clone();
    let tasks = random_tasks(&grid, &object, 100, 18);
    assert_eq!(tasks.len(), 100);
    let mut found = 0;
    let mut steps = 0;
    for (n, t) in tasks.iter().enumerate() {
        // Every grasp for most tasks (the most found plans), the k = 6 set for every fourth.
        let k = if n % 4 == 3 { 6 } else { 0 };
        let r = PlanRequest {
            object: "bar".into(),
            supports: SupportSet::from_name("plane+gripper").unwrap(),
            k,
            start: t.start,
            goal: t.goal,
        };
        let plans: Vec<_> = planners.iter_mut().map(|p| p.plan(&r).unwrap()).collect();
        for p in &plans[1..] {
            assert_eq!(
                (
                    p.found,
                    &p.steps,
                    p.regrasps,
                    p.branch_changes,
                    p.joint_travel,
                    &p.reason
                ),
                (
                    plans[0].found,
                    &plans[0].steps,
                    plans[0].regrasps,
                    plans[0].branch_changes,
                    plans[0].joint_travel,
                    &plans[0].reason
                ),
                "task {n}: {r:?}"
            );
        }
        found += plans[0].found as usize;
        steps += plans[0].steps.len();
    }
    eprintln!("100 tasks: {found} plans found ({steps} steps), identical from TOML, URDF and YAML");
    assert!(
        found >= 50,
        "only {found} of 100 found: the comparison would say little"
    );
}

/// The error of reading a robot file whose `[robot]` head (up to the capsules) is `head`,
/// written beside copies of the IRB140's URDF and YAML.
fn robot_error(head: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    for f in ["irb140.urdf", "opw_parameters_irb140.yaml"] {
        std::fs::copy(robots().join(f), dir.path().join(f)).unwrap();
    }
    let text = std::fs::read_to_string(robots().join("irb140_urdf.toml")).unwrap();
    let links = &text[text.find("[[robot.links]]").unwrap()..];
    let path = dir.path().join("arm.toml");
    std::fs::write(
        &path,
        format!(
            "[robot]\nname = \"arm\"\nhome_deg = [0.0, 0.0, 0.0, 0.0, 30.0, 0.0]\n{head}\n{links}"
        ),
    )
    .unwrap();
    RobotModel::from_file(&path)
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

const LIMITS: &str = "joint_min_deg = [-180.0, -90.0, -230.0, -200.0, -115.0, -400.0]\njoint_max_deg = [180.0, 110.0, 50.0, 200.0, 115.0, 400.0]\n";

#[test]
fn a_robot_file_names_exactly_one_source_of_kinematics() {
    let opw = "[robot.opw]\na1 = 0.07\na2 = 0.0\nb = 0.0\nc1 = 0.352\nc2 = 0.36\nc3 = 0.38\nc4 = 0.065\noffsets = [0.0, 0.0, -1.5707963267948966, 0.0, 0.0, 0.0]\nsigns = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n";
    let e = robot_error(&format!("urdf = \"irb140.urdf\"\n{opw}"));
    assert!(e.contains("arm.toml: field `robot` = robot.opw and robot.urdf: needs its kinematics from exactly one of"), "{e}");
    let e = robot_error("urdf = \"irb140.urdf\"\nopw_yaml = \"opw_parameters_irb140.yaml\"\n");
    assert!(
        e.contains("field `robot` = robot.urdf and robot.opw_yaml"),
        "{e}"
    );
    let e = robot_error(LIMITS);
    assert!(e.contains("field `robot` = none given"), "{e}");
    let e = robot_error(&format!("urdf = \"irb140.urdf\"\n{LIMITS}"));
    assert!(e.contains("arm.toml: field `robot.joint_min_deg` = given: not with `robot.urdf`: the joint limits come from the URDF"), "{e}");
    let e = robot_error("opw_yaml = \"opw_parameters_irb140.yaml\"\n");
    assert!(
        e.contains("arm.toml: field `robot.joint_min_deg` = missing: required unless `robot.urdf`"),
        "{e}"
    );
    let e = robot_error(&format!(
        "opw_yaml = \"opw_parameters_irb140.yaml\"\ntool_link = \"tool0\"\n{LIMITS}"
    ));
    assert!(
        e.contains("field `robot.tool_link` = given: names a URDF link: only with `robot.urdf`"),
        "{e}"
    );
}

#[test]
fn a_file_the_robot_file_names_is_named_in_its_errors() {
    let e = robot_error("urdf = \"nothere.urdf\"\n");
    assert!(
        e.contains("arm.toml: field `robot.urdf`")
            && e.contains("nothere.urdf")
            && e.contains("cannot read that file"),
        "{e}"
    );
    let e = robot_error(&format!("opw_yaml = \"nothere.yaml\"\n{LIMITS}"));
    assert!(
        e.contains("arm.toml: field `robot.opw_yaml`") && e.contains("nothere.yaml"),
        "{e}"
    );
    let e = robot_error("urdf = \"irb140.urdf\"\ntool_link = \"link_5\"\n");
    assert!(
        e.contains("irb140.urdf: the chain from `base_link` to `link_5` has 5 movable joints"),
        "{e}"
    );
    // A home outside the URDF's limits names the robot file's field and the limits it broke.
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(robots().join("irb140.urdf"), dir.path().join("irb140.urdf")).unwrap();
    let text = std::fs::read_to_string(robots().join("irb140_urdf.toml"))
        .unwrap()
        .replace("30.0, 0.0]", "130.0, 0.0]");
    std::fs::write(dir.path().join("arm.toml"), text).unwrap();
    let e = RobotModel::from_file(&dir.path().join("arm.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(
            "arm.toml: field `robot.home_deg[4]` = 130: must be within the joint limits (-115"
        ),
        "{e}"
    );
    // The YAML's own ranges name the YAML file and key.
    let yaml = std::fs::read_to_string(robots().join("opw_parameters_irb140.yaml"))
        .unwrap()
        .replace("c3: 0.380", "c3: -0.380");
    std::fs::write(dir.path().join("opw_parameters_irb140.yaml"), yaml).unwrap();
    let text = std::fs::read_to_string(robots().join("irb140_yaml.toml")).unwrap();
    std::fs::write(dir.path().join("arm.toml"), text).unwrap();
    let e = RobotModel::from_file(&dir.path().join("arm.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("opw_parameters_irb140.yaml: field `opw_kinematics_geometric_parameters.c3` = -0.38: must be positive"), "{e}");
}

#[test]
fn a_cell_naming_a_robot_with_a_urdf_reads_whole() {
    let dir = tempfile::tempdir().unwrap();
    let toml = Cell::from_file(&cell_with_robot(dir.path(), "irb140.toml")).unwrap();
    let urdf = Cell::from_file(&cell_with_robot(dir.path(), "irb140_urdf.toml")).unwrap();
    assert_eq!(urdf.robot, toml.robot);
    // The values are the same cell; the files are not, so the digests differ.
    assert_eq!(urdf.canonical(), toml.canonical());
    assert_ne!(urdf.digests().unwrap().robot, toml.digests().unwrap().robot);
}

/// `text` with a few seeded byte edits (replace, delete, duplicate a span).
fn mutate(rng: &mut SplitMix64, text: &[u8]) -> Vec<u8> {
    let mut b = text.to_vec();
    for _ in 0..1 + rng.below(4) {
        if b.is_empty() {
            break;
        }
        let at = rng.below(b.len());
        match rng.below(3) {
            0 => b[at] = b"0123456789.- \"<>/=:[],\nabcxyz#"[rng.below(30)],
            1 => {
                let end = (at + 1 + rng.below(12)).min(b.len());
                b.drain(at..end);
            }
            _ => {
                let end = (at + 1 + rng.below(12)).min(b.len());
                let span = b[at..end].to_vec();
                b.splice(at..at, span);
            }
        }
    }
    b
}

#[test]
fn seeded_mutations_of_the_urdf_and_yaml_never_panic_and_every_refusal_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = SplitMix64::new(1818);
    let (mut refused, mut read) = (0, 0);
    for (name, n) in [("irb140.urdf", 300), ("opw_parameters_irb140.yaml", 1500)] {
        let original = std::fs::read(robots().join(name)).unwrap();
        let path = dir.path().join(name);
        for _ in 0..n {
            std::fs::write(&path, mutate(&mut rng, &original)).unwrap();
            let result = std::panic::catch_unwind(|| {
                if name.ends_with(".urdf") {
                    read_urdf(&path, None, None).map(|_| ())
                } else {
                    read_opw_yaml(&path).map(|_| ())
                }
            });
            match result.unwrap_or_else(|_| {
                panic!(
                    "panic on {}",
                    String::from_utf8_lossy(&std::fs::read(&path).unwrap())
                )
            }) {
                Ok(()) => read += 1,
                Err(e) => {
                    assert!(e.to_string().contains(name), "{e}");
                    refused += 1;
                }
            }
        }
    }
    eprintln!("1,800 mutated files: {refused} refused naming the file, {read} read");
    assert!(
        refused > 500 && read > 100,
        "{refused} refused, {read} read"
    );
}
