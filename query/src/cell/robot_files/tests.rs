//! Robot imports: the IRB140's URDF and YAML against its TOML, random OPW arms written as URDFs
//! with arbitrary frames and conventions, and each refusal naming the file and what is wrong.

use super::*;
use crate::cell::{JointLimits, OpwParameters, RobotModel};
use crate::kinematics::Arm;
use crate::math::{Matrix3, Pose, Quat, Vector3};
use crate::rng::SplitMix64;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots")
}

fn irb140_toml() -> RobotModel {
    RobotModel::from_file(&robots().join("irb140.toml")).unwrap()
}

fn irb140_urdf_text() -> String {
    std::fs::read_to_string(robots().join("irb140.urdf")).unwrap()
}

/// `text` written to a fresh temporary file named `name`.
fn temp_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// The error of reading the IRB140 URDF with `from` replaced by `to`.
fn broken_urdf(from: &str, to: &str) -> String {
    let text = irb140_urdf_text();
    assert!(text.contains(from), "{from}");
    let (_dir, path) = temp_file("broken.urdf", &text.replacen(from, to, 1));
    read_urdf(&path, None, None).unwrap_err().to_string()
}

#[test]
fn the_irb140_urdf_gives_the_toml_parameters_and_limits_exactly() {
    let toml = irb140_toml();
    let arm = read_urdf(&robots().join("irb140.urdf"), None, None).unwrap();
    assert_eq!(arm.opw, toml.opw);
    assert_eq!(arm.limits, toml.limits);
    assert_eq!(
        (arm.chain.base.as_str(), arm.chain.tool.as_str()),
        ("base_link", "tool0")
    );
    assert_eq!(arm.check.configurations, CHECK_CONFIGURATIONS);
    assert!(
        arm.check.position <= 1e-9 && arm.check.rotation <= 1e-9,
        "{:?}",
        arm.check
    );
    // The check compares two different computations, not one with itself: all zero is the
    // datasheet point by the chain alone.
    let zero = arm.chain.fk(&[0.0; 6]);
    assert!((zero.translation.vector - Vector3::new(0.515, 0.0, 0.712)).norm() < 1e-15);
    assert!((zero * Vector3::z() - Vector3::x()).norm() < 1e-15);
}

#[test]
fn the_irb140_yaml_gives_the_toml_parameters_exactly() {
    let opw = read_opw_yaml(&robots().join("opw_parameters_irb140.yaml")).unwrap();
    assert_eq!(opw, irb140_toml().opw);
}

#[test]
fn the_robot_files_naming_the_urdf_or_the_yaml_are_the_toml_robot() {
    let toml = irb140_toml();
    for f in ["irb140_urdf.toml", "irb140_yaml.toml"] {
        assert_eq!(
            RobotModel::from_file(&robots().join(f)).unwrap(),
            toml,
            "{f}"
        );
    }
}

fn rot(axis: Vector3, angle: f64) -> Matrix3 {
    Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
        .to_rotation_matrix()
        .into_inner()
}

fn quat(m: Matrix3) -> Quat {
    Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m))
}

fn random_rotation(rng: &mut SplitMix64) -> Matrix3 {
    let v = Vector3::new(
        rng.next_f64() - 0.5,
        rng.next_f64() - 0.5,
        rng.next_f64() - 0.5,
    );
    rot(v, PI * (2.0 * rng.next_f64() - 1.0))
}

/// A URDF of the OPW arm `opw`: each joint's frame at q = 0 a random rotation at a random point of
/// the joint's axis, the axis written in that frame; fixed joints before the first joint and
/// after the last; the tool frame where OPW puts the flange.
fn urdf_of(opw: &OpwParameters, limits: &JointLimits, rng: &mut SplitMix64) -> String {
    let t: [f64; 6] = std::array::from_fn(|i| -opw.offsets[i]);
    let (y, z) = (Vector3::y(), Vector3::z());
    let r1 = rot(z, t[0]);
    let elbow = r1
        * Vector3::new(
            opw.a1 + opw.c2 * t[1].sin(),
            0.0,
            opw.c1 + opw.c2 * t[1].cos(),
        );
    let r0c = r1 * rot(y, t[1] + t[2]);
    let centre =
        elbow + r0c * Vector3::new(opw.a2, 0.0, opw.c3) + r1 * Vector3::new(0.0, opw.b, 0.0);
    let r4 = r0c * rot(z, t[3]);
    let r5 = r4 * rot(y, t[4]);
    let flange = Pose::from_parts((centre + r5 * z * opw.c4).into(), quat(r5 * rot(z, t[5])));
    let lines = [
        (Vector3::zeros(), z),
        (r1 * Vector3::new(opw.a1, 0.0, opw.c1), r1 * y),
        (elbow, r1 * y),
        (centre, r0c * z),
        (centre, r4 * y),
        (centre, r5 * z),
    ];
    let mut world = Vec::new();
    for (i, (point, dir)) in lines.iter().enumerate() {
        let along = if i == 0 {
            0.1 * rng.next_f64()
        } else {
            0.4 * (rng.next_f64() - 0.5)
        };
        let frame = Pose::from_parts((point + dir * along).into(), quat(random_rotation(rng)));
        world.push((frame, frame.rotation.inverse() * (dir * opw.signs[i])));
    }
    let origin = |rel: &Pose| {
        let (r, p, w) = rel.rotation.euler_angles();
        let v = rel.translation.vector;
        format!(
            "<origin xyz=\"{} {} {}\" rpy=\"{r} {p} {w}\"/>",
            v.x, v.y, v.z
        )
    };
    let mut out = String::from("<robot name=\"random\">\n<link name=\"world\"/><link name=\"base_link\"/><link name=\"tool0\"/>\n");
    out += "<joint name=\"world-base\" type=\"fixed\"><parent link=\"world\"/><child link=\"base_link\"/></joint>\n";
    // A fixed mount at the base: the first joint's frame is composed of two origins.
    let mount = Pose::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, 0.05),
        quat(random_rotation(rng)),
    );
    out += &format!("<link name=\"mount\"/><joint name=\"base-mount\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"mount\"/>{}</joint>\n", origin(&mount));
    let mut prev = mount;
    for (i, (frame, axis)) in world.iter().enumerate() {
        let parent = if i == 0 {
            "mount".to_string()
        } else {
            format!("l{i}")
        };
        out += &format!(
            "<link name=\"l{}\"/><joint name=\"j{}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"l{}\"/>{}<axis xyz=\"{} {} {}\"/><limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/></joint>\n",
            i + 1, i + 1, i + 1, origin(&(prev.inverse() * frame)), axis.x * 2.0, axis.y * 2.0, axis.z * 2.0, limits.min[i], limits.max[i]
        );
        prev = *frame;
    }
    out += &format!("<joint name=\"l6-tool0\" type=\"fixed\"><parent link=\"l6\"/><child link=\"tool0\"/>{}</joint>\n</robot>\n", origin(&(prev.inverse() * flange)));
    out
}

#[test]
fn random_opw_arms_written_as_urdfs_are_read_back_as_the_same_arm() {
    let mut rng = SplitMix64::new(7);
    let mut worst = (0.0f64, 0.0f64);
    for n in 0..60 {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
        let opw = OpwParameters {
            a1: u(-0.3, 0.3),
            a2: u(-0.3, 0.3),
            b: if n % 3 == 0 { 0.0 } else { u(-0.2, 0.2) },
            c1: u(0.2, 1.0),
            c2: u(0.2, 1.0),
            c3: u(0.2, 1.0),
            c4: u(-0.05, 0.3),
            offsets: std::array::from_fn(|_| u(-PI, PI)),
            signs: std::array::from_fn(|_| if u(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 }),
        };
        let limits = JointLimits {
            min: std::array::from_fn(|_| u(-3.0, -0.5)),
            max: std::array::from_fn(|_| u(0.5, 3.0)),
        };
        let text = urdf_of(&opw, &limits, &mut rng);
        let (_dir, path) = temp_file("random.urdf", &text);
        let arm = read_urdf(&path, Some("world"), None)
            .unwrap_or_else(|e| panic!("arm {n}: {e}\n{text}"));
        assert_eq!(arm.limits, limits);
        // The reading may differ from the source (an axis reversed with a half-turn offset), the
        // arm may not: the derived FK equals the source arm's.
        let source = Arm::new(opw.clone(), limits.clone()).unwrap();
        let a = fk_agreement(&arm.chain, &source, 200, n);
        assert!(
            a.position <= 1e-9 && a.rotation <= 1e-9,
            "arm {n}: source vs chain {a:?}"
        );
        worst = (
            worst.0.max(arm.check.position),
            worst.1.max(arm.check.rotation),
        );
        assert!(
            (arm.opw.c2 - opw.c2).abs() < 1e-9 && (arm.opw.c3.abs() - opw.c3.abs()).abs() < 1e-9,
            "arm {n}"
        );
    }
    eprintln!(
        "60 random OPW arms as URDFs: import checks at most {:.3e} m, {:.3e} rad",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1e-9 && worst.1 <= 1e-9, "{worst:?}");
}

#[test]
fn a_prismatic_joint_is_refused_naming_it() {
    let e = broken_urdf(
        "<joint name=\"joint_3\" type=\"revolute\">",
        "<joint name=\"joint_3\" type=\"prismatic\">",
    );
    assert!(
        e.contains("broken.urdf")
            && e.contains("joint `joint_3`")
            && e.contains("prismatic, not revolute"),
        "{e}"
    );
}

#[test]
fn a_seven_joint_chain_is_refused_listing_its_joints() {
    let e = broken_urdf(
        "<joint name=\"joint_6-tool0\" type=\"fixed\">\n    <parent link=\"link_6\"/>",
        "<link name=\"link_7\"/><joint name=\"joint_7\" type=\"revolute\"><parent link=\"link_6\"/><child link=\"link_7\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>\
         <joint name=\"joint_6-tool0\" type=\"fixed\">\n    <parent link=\"link_7\"/>",
    );
    assert!(
        e.contains("broken.urdf")
            && e.contains("has 7 movable joints")
            && e.contains("joint_1, joint_2")
            && e.contains("joint_7"),
        "{e}"
    );
}

#[test]
fn wrist_axes_that_do_not_meet_are_refused_naming_the_joint() {
    // Joint 5 raised 1 cm: its axis (along y) passes 1 cm above joint 4's (along x).
    let e = broken_urdf(
        "<origin xyz=\"0.141 0 0\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0.141 0 0.01\" rpy=\"0 0 0\"/>",
    );
    assert!(
        e.contains("broken.urdf")
            && e.contains("joint `joint_5`")
            && e.contains("1.000e-2 m from joint `joint_4`'s axis"),
        "{e}"
    );
    // Joint 6 shifted sideways: it misses the wrist centre.
    let e = broken_urdf(
        "<origin xyz=\"0.065 0 0\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0.065 0.002 0\" rpy=\"0 0 0\"/>",
    );
    assert!(
        e.contains("joint `joint_6`") && e.contains("from the wrist centre"),
        "{e}"
    );
}

#[test]
fn a_missing_limit_is_refused_naming_the_joint() {
    let e = broken_urdf("<limit lower=\"-3.490658503988659\" upper=\"3.490658503988659\" effort=\"0\" velocity=\"0\"/>", "");
    assert!(
        e.contains("broken.urdf")
            && e.contains("joint `joint_4`")
            && e.contains("<limit lower upper> is missing"),
        "{e}"
    );
    let e = broken_urdf(
        "<joint name=\"joint_1\" type=\"revolute\">",
        "<joint name=\"joint_1\" type=\"continuous\">",
    );
    assert!(
        e.contains("joint `joint_1`") && e.contains("continuous"),
        "{e}"
    );
}

#[test]
fn axes_and_frames_outside_the_opw_form_are_refused_naming_the_joint_or_link() {
    let cases = [
        // Joint 1 tilted.
        (
            "<axis xyz=\"0 0 1\"/>",
            "<axis xyz=\"0 0.1 1\"/>",
            "joint `joint_1`",
            "off the base link's z axis",
        ),
        // Joint 1 beside the base origin.
        (
            "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>",
            "<origin xyz=\"0.01 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>",
            "joint `joint_1`",
            "from the base link's origin",
        ),
        // Joint 2 tilted out of the horizontal.
        (
            "<axis xyz=\"0 1 0\"/>\n    <limit lower=\"-1.5707963267948966\"",
            "<axis xyz=\"0 1 0.1\"/>\n    <limit lower=\"-1.5707963267948966\"",
            "joint `joint_2`",
            "off horizontal",
        ),
        // Joint 4 out of the arm plane.
        (
            "<axis xyz=\"1 0 0\"/>",
            "<axis xyz=\"1 0.1 0\"/>",
            "joint `joint_4`",
            "off perpendicular to joint 3's",
        ),
        // Joint 5 not perpendicular to joint 4.
        (
            "<axis xyz=\"0 1 0\"/>\n    <limit lower=\"-2.007128639793479\"",
            "<axis xyz=\"0.1 1 0\"/>\n    <limit lower=\"-2.007128639793479\"",
            "joint `joint_5`",
            "off perpendicular to joint `joint_4`'s",
        ),
        // Joint 3 not parallel to joint 2.
        (
            "<origin xyz=\"0 -0.065 0.360\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0 -0.065 0.360\" rpy=\"0.2 0 0\"/>",
            "joint `joint_3`",
            "parallel to joint 2's",
        ),
        // The tool frame turned off the flange axis, with a rounded quarter turn.
        (
            "rpy=\"0 1.5707963267948966 0\"",
            "rpy=\"0 1.5708 0\"",
            "tool link `tool0`",
            "3.673e-6 rad off joint `joint_6`'s axis",
        ),
        // The tool frame off the flange axis.
        (
            "<origin xyz=\"0 0 0\" rpy=\"0 1.5707963267948966 0\"/>",
            "<origin xyz=\"0 0.01 0\" rpy=\"0 1.5707963267948966 0\"/>",
            "tool link `tool0`",
            "off joint `joint_6`'s axis",
        ),
    ];
    for (from, to, who, what) in cases {
        let e = broken_urdf(from, to);
        assert!(
            e.contains("broken.urdf") && e.contains(who) && e.contains(what),
            "{to}: {e}"
        );
    }
}

#[test]
fn links_that_are_not_in_the_chain_are_refused_naming_them() {
    let path = robots().join("irb140.urdf");
    let e = read_urdf(&path, None, Some("flange"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("irb140.urdf") && e.contains("link `flange`: no such link"),
        "{e}"
    );
    let e = read_urdf(&path, Some("link_2"), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("has 4 movable joints (joint_3, joint_4, joint_5, joint_6)"),
        "{e}"
    );
    let e = read_urdf(&path, Some("base"), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("link `tool0`: does not hang below the base link `base`"),
        "{e}"
    );
    let (_dir, bad) = temp_file(
        "bad.urdf",
        "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\"></robot>",
    );
    let e = read_urdf(&bad, None, None).unwrap_err().to_string();
    assert!(e.contains("bad.urdf: not a valid URDF"), "{e}");
}

const YAML: &str = "opw_kinematics_geometric_parameters:\n  a1: 0.070\n  a2: 0.0\n  b: 0.0\n  c1: 0.352\n  c2: 0.360\n  c3: 0.380\n  c4: 0.065\nopw_kinematics_joint_offsets: [0.0, 0.0, -1.5707963267948966, 0.0, 0.0, 0.0]\nopw_kinematics_joint_sign_corrections: [1, 1, 1, 1, 1, 1]\n";

fn yaml_err(text: &str) -> String {
    parse_opw_yaml(Path::new("arm.yaml"), text)
        .unwrap_err()
        .to_string()
}

#[test]
fn a_yaml_missing_a_key_is_refused_naming_the_file_and_key() {
    assert_eq!(
        yaml_err(&YAML.replace("  c4: 0.065\n", "")),
        "arm.yaml: `opw_kinematics_geometric_parameters.c4`: missing"
    );
    assert_eq!(
        yaml_err(&YAML.replace(
            "opw_kinematics_joint_sign_corrections: [1, 1, 1, 1, 1, 1]\n",
            ""
        )),
        "arm.yaml: `opw_kinematics_joint_sign_corrections`: missing"
    );
    assert_eq!(
        yaml_err("dof: 6\n"),
        "arm.yaml: `opw_kinematics_geometric_parameters`: missing"
    );
}

#[test]
fn a_yaml_with_bad_values_is_refused_naming_the_key_and_value() {
    let e = yaml_err(&YAML.replace("[1, 1, 1, 1, 1, 1]", "[1, 1, 2, 1, 1, 1]"));
    assert_eq!(
        e,
        "arm.yaml: `opw_kinematics_joint_sign_corrections[2]`: 2 must be 1 or -1"
    );
    let e = yaml_err(&YAML.replace(
        "[0.0, 0.0, -1.5707963267948966, 0.0, 0.0, 0.0]",
        "[0.0, 0.0, 0.0]",
    ));
    assert!(
        e.contains("`opw_kinematics_joint_offsets`: has 3 values (line 9)"),
        "{e}"
    );
    let e = yaml_err(&YAML.replace("c2: 0.360", "c2: long"));
    assert!(
        e.contains(
            "`opw_kinematics_geometric_parameters.c2`: `long` (line 6) is not a finite number"
        ),
        "{e}"
    );
    let e = yaml_err(&YAML.replace("c2: 0.360", "c5: 0.360"));
    assert!(
        e.contains("`opw_kinematics_geometric_parameters.c5`: unknown parameter"),
        "{e}"
    );
    let e = yaml_err(&YAML.replace("  a2: 0.0\n", "  a2 0.0\n"));
    assert_eq!(e, "arm.yaml: line 3: `a2 0.0` is not `key: value`");
    let e = yaml_err(&YAML.replace("  a2: 0.0\n", "   a2: 0.0\n"));
    assert!(e.starts_with("arm.yaml: line 3: "), "{e}");
}

#[test]
fn yaml_in_the_layouts_ros_industrial_files_use_reads_the_same() {
    let plain = parse_opw_yaml(Path::new("a.yaml"), YAML).unwrap();
    // Under a namespace, with comments, deg(), block and multi-line flow lists.
    let text = "---\n# KUKA-style header\nmanipulator:\n  kinematics_solver: opw  # ignored\n  opw_kinematics_geometric_parameters:\n    a1: 0.070\n    a2: 0.0\n    b: 0.0\n    c1: 0.352\n    c2: 0.360\n    c3: 0.380\n    c4: 0.065\n  opw_kinematics_joint_offsets: [0.0, 0.0,\n    deg(-90), 0.0, 0.0, 0.0]\n  opw_kinematics_joint_sign_corrections:\n  - 1\n  - 1\n  - 1\n  - 1\n  - 1\n  - 1\n";
    let nested = parse_opw_yaml(Path::new("b.yaml"), text).unwrap();
    assert_eq!(nested.offsets[2], (-90f64).to_radians());
    assert!((nested.offsets[2] + FRAC_PI_2).abs() < 1e-15);
    assert_eq!(
        OpwParameters {
            offsets: plain.offsets,
            ..nested
        },
        plain
    );
    let e = parse_opw_yaml(
        Path::new("b.yaml"),
        &text.replace("c4: 0.065", "c4: 0.065\n    c4: 1"),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(e, "b.yaml: line 13: key `c4` appears twice");
    let e = parse_opw_yaml(Path::new("b.yaml"), &text.replace("    c3: 0.380\n", ""))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "b.yaml: `manipulator.opw_kinematics_geometric_parameters.c3`: missing"
    );
}

#[test]
fn snapping_removes_only_rounding_noise() {
    assert_eq!(snap_length(0.35999999999999993), 0.36);
    assert_eq!(snap_length(0.0712 + 0.3408), 0.412);
    assert_eq!(snap_length(-1e-17).to_bits(), 0f64.to_bits());
    assert_eq!(snap_length(0.1234567), 0.1234567);
    assert_eq!(snap_angle(-FRAC_PI_2 + 1e-15), -FRAC_PI_2);
    assert_eq!(snap_angle(-PI), PI);
    assert_eq!(snap_angle(3.0 * PI / 2.0), -FRAC_PI_2);
    assert_eq!(snap_angle(0.3), 0.3);
    assert!((snap_angle(2.0 * PI + 0.3) - 0.3).abs() < 1e-15);
}
