//! Tests of the description files: the shipped defaults parse to the documented values, and each
//! kind of mistake is an error naming the file and the field.

use super::*;
use std::path::PathBuf;

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

#[test]
fn the_default_cell_parses_with_the_documented_values() {
    let cell = Cell::from_file(&assets().join("cells/default.toml")).unwrap();
    let o = &cell.robot.opw;
    assert_eq!(
        (o.a1, o.a2, o.b, o.c1, o.c2, o.c3, o.c4),
        (0.070, 0.0, 0.0, 0.352, 0.360, 0.380, 0.065)
    );
    assert!((cell.robot.limits.min[2] - (-230f64).to_radians()).abs() < 1e-12);
    assert!((cell.robot.limits.max[4] - 115f64.to_radians()).abs() < 1e-12);
    assert_eq!(
        (cell.grid.nx, cell.grid.ny, cell.grid.square),
        (15, 20, 0.04)
    );
    assert_eq!(cell.gripper.stroke_max, 0.085);
    // Fingertip-to-flange distance lies within the datasheet's open/closed figures.
    let tip = cell.gripper.tcp_offset + cell.gripper.pad_length / 2.0;
    assert!((0.149..=0.163).contains(&tip), "{tip}");
}

#[test]
fn gripper_boxes_put_the_pads_inner_faces_at_half_the_jaw_width() {
    let g = GripperModel::from_file(&assets().join("grippers/robotiq_2f85.toml")).unwrap();
    let w = 0.03;
    let b = g.boxes(w);
    let pad_plus = b[3];
    let inner = pad_plus.pose.translation.vector.y - pad_plus.half.y;
    assert!((inner - w / 2.0).abs() < 1e-12);
    let pad_minus = b[4];
    assert!((pad_minus.pose.translation.vector.y + pad_minus.half.y + w / 2.0).abs() < 1e-12);
    // The base ends at the flange, which is tcp_offset behind the TCP.
    let base = b[0];
    assert!((base.pose.translation.vector.z - base.half.z + g.tcp_offset).abs() < 1e-12);
}

fn broken(name: &str, from: &str, to: &str) -> String {
    let dir = tempfile_dir();
    let src = std::fs::read_to_string(assets().join(name)).unwrap();
    assert!(src.contains(from), "fixture text `{from}` not in {name}");
    let path = dir.join(name.replace('/', "_"));
    std::fs::write(&path, src.replacen(from, to, 1)).unwrap();
    let err = match name {
        n if n.starts_with("robots") => RobotModel::from_file(&path).map(|_| ()),
        n if n.starts_with("grippers") => GripperModel::from_file(&path).map(|_| ()),
        _ => unreachable!(),
    }
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with(&path.display().to_string()),
        "names the file: {err}"
    );
    err
}

fn tempfile_dir() -> PathBuf {
    use std::sync::atomic::{AtomicU32, Ordering};
    static N: AtomicU32 = AtomicU32::new(0);
    let d = std::env::temp_dir().join(format!(
        "regrasp-cell-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_missing_field_is_named() {
    let e = broken("robots/irb140.toml", "c3 = 0.380\n", "");
    assert!(e.contains("c3"), "{e}");
}

#[test]
fn an_out_of_range_field_is_named_with_its_value() {
    let e = broken(
        "grippers/robotiq_2f85.toml",
        "stroke_max = 0.085",
        "stroke_max = -0.085",
    );
    assert!(
        e.contains("gripper.stroke_max") && e.contains("-0.085"),
        "{e}"
    );
    let e = broken(
        "robots/irb140.toml",
        "signs = [1.0, 1.0, 1.0",
        "signs = [1.0, 2.0, 1.0",
    );
    assert!(e.contains("robot.opw.signs[1]"), "{e}");
    let e = broken("robots/irb140.toml", "to = \"elbow\"", "to = \"knee\"");
    assert!(e.contains("knee"), "{e}");
}

#[test]
fn a_station_inside_the_grid_is_refused() {
    let e = cell_with("position = [0.25, -0.50]", "position = [0.5, 0.0]")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cell.station.position") && e.contains("outside the task grid"),
        "{e}"
    );
}

/// A copy of the default cell with `from` replaced by `to`, beside copies of its robot and gripper.
fn cell_with(from: &str, to: &str) -> Result<Cell, ConfigError> {
    let dir = tempfile_dir();
    for f in ["robots/irb140.toml", "grippers/robotiq_2f85.toml"] {
        std::fs::create_dir_all(dir.join(f).parent().unwrap()).unwrap();
        std::fs::copy(assets().join(f), dir.join(f)).unwrap();
    }
    std::fs::create_dir_all(dir.join("cells")).unwrap();
    let src = std::fs::read_to_string(assets().join("cells/default.toml")).unwrap();
    assert!(src.contains(from), "{from}");
    let path = dir.join("cells/changed.toml");
    std::fs::write(&path, src.replacen(from, to, 1)).unwrap();
    Cell::from_file(&path)
}

#[test]
fn a_station_off_the_table_or_out_of_reach_is_refused_with_its_value() {
    let e = cell_with("position = [0.25, -0.50]", "position = [5.0, 5.0]")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cell.station.position")
            && e.contains("[5.0, 5.0]")
            && e.contains("on the table"),
        "{e}"
    );
    // On the table, 1.42 m from the base axis: the IRB140 reaches about 0.81 m.
    let e = cell_with("position = [0.25, -0.50]", "position = [1.1, 0.9]")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cell.station.position")
            && e.contains("[1.1, 0.9]")
            && e.contains("beyond the arm's reach"),
        "{e}"
    );
}

#[test]
fn a_grid_off_the_table_or_out_of_reach_is_refused() {
    let e = cell_with("origin = [0.20, -0.40]", "origin = [3.0, 3.0]")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cell.grid") && e.contains("entirely off the table"),
        "{e}"
    );
    // On the table but beyond the reach everywhere: x 0.95..1.15, y 0.2..0.8 (the station stays).
    let e = cell_with("origin = [0.20, -0.40]", "origin = [0.95, 0.2]").map(|c| c.reachability());
    let e = match e {
        Err(e) => e.to_string(),
        Ok(r) => panic!("accepted: {r:?}"),
    };
    assert!(
        e.contains("cell.grid") && e.contains("no square is reachable"),
        "{e}"
    );
}

#[test]
fn the_default_cell_is_reachable_everywhere_it_matters() {
    let cell = Cell::from_file(&assets().join("cells/default.toml")).unwrap();
    let r = cell.reachability().unwrap();
    assert_eq!(r.grid_total, 300);
    assert!(r.grid_reached > 250, "{r}");
    assert!(r.station_reached >= 16, "{r}");
    assert!(r.to_string().contains("grid squares"), "{r}");
}

#[test]
fn a_robot_file_the_cell_names_that_cannot_be_read_names_the_cell_and_the_field() {
    let e = cell_with(
        "robot = \"../robots/irb140.toml\"",
        "robot = \"../robots/nothere.toml\"",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("changed.toml")
            && e.contains("cell.robot")
            && e.contains("nothere.toml")
            && e.contains("cannot read"),
        "{e}"
    );
}

/// A copy of cell file `name` (under assets/cells) with each `(from, to)` replaced once and `extra`
/// appended, beside copies of its robot and gripper.
fn cell_from(
    name: &str,
    edits: &[(&str, &str)],
    extra: &str,
) -> (PathBuf, Result<Cell, ConfigError>) {
    let dir = tempfile_dir();
    for f in ["robots/irb140.toml", "grippers/robotiq_2f85.toml"] {
        std::fs::create_dir_all(dir.join(f).parent().unwrap()).unwrap();
        std::fs::copy(assets().join(f), dir.join(f)).unwrap();
    }
    std::fs::create_dir_all(dir.join("cells")).unwrap();
    let mut src = std::fs::read_to_string(assets().join("cells").join(name)).unwrap();
    for (from, to) in edits {
        assert!(src.contains(from), "{from}");
        src = src.replacen(from, to, 1);
    }
    src.push_str(extra);
    let path = dir.join("cells/changed.toml");
    std::fs::write(&path, src).unwrap();
    let cell = Cell::from_file(&path);
    (path, cell)
}

fn obstacle(name: &str, centre: [f64; 3], half: [f64; 3], yaw: f64) -> String {
    format!("\n[[cell.obstacles]]\nname = \"{name}\"\ncentre = {centre:?}\nhalf_extents = {half:?}\nyaw = {yaw:?}\n")
}

/// The error of the default cell with `extra` appended; it names the file.
fn refused(extra: &str) -> String {
    let (path, cell) = cell_from("default.toml", &[], extra);
    let e = cell.unwrap_err().to_string();
    assert!(
        e.starts_with(&path.display().to_string()),
        "names the file: {e}"
    );
    e
}

#[test]
fn every_cell_file_loads_validates_and_is_reachable() {
    let mut names: Vec<String> = std::fs::read_dir(assets().join("cells"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["default.toml", "edge.toml", "far_grid.toml", "wall.toml"]
    );
    let mut reach = std::collections::BTreeMap::new();
    for n in &names {
        let path = assets().join("cells").join(n);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("# "),
            "{n} opens with a comment saying what it is"
        );
        let cell = Cell::from_file(&path).unwrap_or_else(|e| panic!("{n}: {e}"));
        let r = cell.reachability().unwrap();
        assert!(r.grid_reached > 0 && r.station_reached > 0, "{n}: {r}");
        println!("{n}: {r}");
        reach.insert(n.as_str(), (cell, r));
    }
    let (default, dr) = &reach["default.toml"];
    // edge: the station 0.75 to 0.8 m from the base axis, reached top-down at every height, but 5 cm
    // farther out along the same line it is beyond the reach at all of them.
    let (edge, er) = &reach["edge.toml"];
    let [ex, ey] = edge.station.position;
    let d = ex.hypot(ey);
    assert!((0.75..=0.80).contains(&d), "{d}");
    assert_eq!(er.station_reached, er.station_total, "{er}");
    let beyond = [ex * (d + 0.05) / d, ey * (d + 0.05) / d];
    let moved = format!("position = [{}, {}]", beyond[0], beyond[1]);
    let e = cell_from("edge.toml", &[("position = [0.25, -0.74]", &moved)], "")
        .1
        .unwrap_err()
        .to_string();
    assert!(e.contains("beyond the arm's reach"), "{e}");
    // wall: a 2 cm wall 0.4 m tall whose near face is 0.1 m behind the station, away from the robot.
    let (wall, _) = &reach["wall.toml"];
    let w = wall
        .obstacles
        .iter()
        .find(|o| o.name == "wall")
        .expect("a wall");
    let s = wall.station.position;
    let out = nalgebra::Vector2::new(s[0], s[1]).normalize();
    let to_centre = nalgebra::Vector2::new(w.centre[0] - s[0], w.centre[1] - s[1]);
    let thin = nalgebra::Vector2::new(w.yaw.cos(), w.yaw.sin());
    assert!(
        (2.0 * w.half_extents[0] - 0.02).abs() < 1e-9
            && (2.0 * w.half_extents[2] - 0.4).abs() < 1e-9
    );
    assert!(
        thin.dot(&out) > 0.999,
        "the wall's thin side faces the station"
    );
    assert!(
        (to_centre.dot(&out) - w.half_extents[0] - 0.10).abs() < 1e-3,
        "near face 0.1 m behind"
    );
    assert!(
        (w.centre[2] - w.half_extents[2]).abs() < 1e-9,
        "stands on the table"
    );
    assert!(wall.obstacles.len() >= 2, "and a fixture beside it");
    assert_eq!(
        (&wall.station, &wall.grid),
        (&default.station, &default.grid)
    );
    // far_grid: the grid extends to 0.85 m or more, and the arm reaches a smaller share of it.
    let (far, fr) = &reach["far_grid.toml"];
    assert!(far.grid.origin[0] + far.grid.nx as f64 * far.grid.square >= 0.85);
    assert!(
        fr.grid_reached < dr.grid_reached && fr.grid_reached * 2 > fr.grid_total,
        "{fr} vs {dr}"
    );
}

#[test]
fn obstacles_are_read_with_their_values() {
    let (_, cell) = cell_from(
        "default.toml",
        &[],
        &obstacle("wall", [0.3, -0.65, 0.2], [0.01, 0.3, 0.2], 1.2),
    );
    let cell = cell.unwrap();
    assert_eq!(cell.obstacles.len(), 1);
    let o = &cell.obstacles[0];
    assert_eq!(
        (o.name.as_str(), o.centre, o.half_extents, o.yaw),
        ("wall", [0.3, -0.65, 0.2], [0.01, 0.3, 0.2], 1.2)
    );
    // The box's corners, by hand: centre +- the half extents along (cos, sin), (-sin, cos), z.
    let b = o.obb();
    let (s, c) = 1.2f64.sin_cos();
    let want = crate::math::Point3::new(0.3 + 0.01 * c - 0.3 * s, -0.65 + 0.01 * s + 0.3 * c, 0.4);
    assert!(
        b.corners().iter().any(|p| (p - want).norm() < 1e-12),
        "{:?}",
        b.corners()
    );
    assert!(Cell::from_file(&assets().join("cells/default.toml"))
        .unwrap()
        .obstacles
        .is_empty());
}

#[test]
fn a_bad_obstacle_is_refused_naming_the_field_and_the_value() {
    let ok = |name: &str| obstacle(name, [0.3, -0.7, 0.1], [0.02, 0.02, 0.1], 0.0);
    let e = refused(&obstacle("wall", [0.3, -0.7, 0.1], [0.02, -0.02, 0.1], 0.0));
    assert!(
        e.contains("cell.obstacles[0].half_extents[1]")
            && e.contains("-0.02")
            && e.contains("positive"),
        "{e}"
    );
    let e = refused(&obstacle("wall", [0.3, -0.7, 0.1], [0.02, 0.0, 0.1], 0.0));
    assert!(
        e.contains("cell.obstacles[0].half_extents[1]") && e.contains("positive"),
        "{e}"
    );
    let e = refused("\n[[cell.obstacles]]\nname = \"wall\"\ncentre = [nan, -0.7, 0.1]\nhalf_extents = [0.02, 0.02, 0.1]\n");
    assert!(
        e.contains("cell.obstacles[0].centre[0]") && e.contains("NaN"),
        "{e}"
    );
    let e = refused("\n[[cell.obstacles]]\nname = \"wall\"\ncentre = [0.3, -0.7, 0.1]\nhalf_extents = [0.02, inf, 0.1]\n");
    assert!(
        e.contains("cell.obstacles[0].half_extents[1]") && e.contains("inf"),
        "{e}"
    );
    let e = refused(&(ok("wall") + &obstacle("wall", [0.6, -0.7, 0.1], [0.02, 0.02, 0.1], 0.0)));
    assert!(
        e.contains("cell.obstacles[1].name")
            && e.contains("\"wall\"")
            && e.contains("cell.obstacles[0]"),
        "{e}"
    );
    let e = refused(&ok("pin"));
    assert!(
        e.contains("cell.obstacles[0].name") && e.contains("\"pin\""),
        "{e}"
    );
    let e = refused(&ok("Big Wall"));
    assert!(
        e.contains("cell.obstacles[0].name") && e.contains("Big Wall"),
        "{e}"
    );
    let e = refused(&obstacle("sunk", [0.3, -0.7, -0.2], [0.02, 0.02, 0.1], 0.0));
    assert!(
        e.contains("cell.obstacles[0].centre[2]") && e.contains("below the table"),
        "{e}"
    );
    let e = refused("\n[[cell.obstacles]]\nname = \"wall\"\ncentre = [0.3, -0.7, 0.1]\nhalf_extent = [0.02, 0.02, 0.1]\n");
    assert!(
        e.contains("half_extent"),
        "an unknown or missing field is named: {e}"
    );
}

#[test]
fn an_obstacle_overlapping_the_base_a_fixture_or_a_task_position_is_refused_naming_both() {
    // The station is at (0.25, -0.50); the pin 8 mm in radius, 8 cm high; the fixed gripper's TCP
    // 0.25 m up, its mount 7 cm square from the table to the flange (0.109 m up).
    let cases = [
        // 1 cm from the pin's axis, low: meets the pin (and the mount around it).
        (
            obstacle("block", [0.25, -0.49, 0.02], [0.005, 0.005, 0.02], 0.0),
            "overlaps the pin",
        ),
        // Beside the mount's top, above the pin: only the mount.
        (
            obstacle("block", [0.25, -0.45, 0.10], [0.03, 0.02, 0.005], 0.0),
            "overlaps the fixed gripper's mount",
        ),
        // Between the open jaws, at the TCP.
        (
            obstacle("block", [0.25, -0.50, 0.25], [0.005, 0.005, 0.005], 0.0),
            "overlaps the fixed gripper's jaws",
        ),
        // Beside the gripper's base, 0.15 m up.
        (
            obstacle("block", [0.25, -0.46, 0.15], [0.005, 0.005, 0.005], 0.0),
            "overlaps the fixed gripper's base",
        ),
        // 0.1 m from the base axis, under the shoulder: the base column is 0.11 m in radius.
        (
            obstacle("block", [0.0, -0.15, 0.2], [0.02, 0.05, 0.02], 0.0),
            "overlaps the robot's base (link `base`)",
        ),
        // On the grid's square (0, 0), whose centre is (0.22, -0.38), high above it.
        (
            obstacle("block", [0.22, -0.38, 0.5], [0.01, 0.01, 0.01], 0.0),
            "stands over the task position of square (0, 0)",
        ),
    ];
    for (extra, why) in cases {
        let e = refused(&extra);
        assert!(
            e.contains("cell.obstacles[0]") && e.contains("\"block\"") && e.contains(why),
            "{why}: {e}"
        );
    }
    // Turned by 45 degrees, a 2 cm square box whose centre is 1.40 cm from a task position along x
    // covers it (its corner reaches 1.414 cm out); at 1.45 cm it does not, nor unturned at 1.40 cm.
    let at = |d: f64, yaw: f64| {
        cell_from(
            "default.toml",
            &[],
            &obstacle("block", [0.22 + d, -0.38, 0.05], [0.01, 0.01, 0.05], yaw),
        )
        .1
    };
    let quarter = std::f64::consts::FRAC_PI_4;
    assert!(at(0.0140, quarter)
        .unwrap_err()
        .to_string()
        .contains("square (0, 0)"));
    at(0.0145, quarter).unwrap();
    at(0.0140, 0.0).unwrap();
}

#[test]
fn the_cell_digest_changes_with_an_obstacle_and_with_values_changed_in_memory() {
    let (_, plain) = cell_from("default.toml", &[], "");
    let plain = plain.unwrap();
    let (_, walled) = cell_from(
        "default.toml",
        &[],
        &obstacle("wall", [0.3, -0.7, 0.1], [0.02, 0.02, 0.1], 0.0),
    );
    let walled = walled.unwrap();
    let (a, b) = (plain.digests().unwrap(), walled.digests().unwrap());
    assert_ne!(a.cell, b.cell);
    assert_eq!((&a.robot, &a.gripper), (&b.robot, &b.gripper));
    // The same cell read twice has the same digest (copies of the same bytes, other folders).
    let (_, again) = cell_from("default.toml", &[], "");
    assert_eq!(again.unwrap().digests().unwrap(), a);
    // Changed in memory after reading: another cell, though the files are the same.
    type Change<'a> = Box<dyn Fn(&mut Cell) + 'a>;
    let changes: Vec<Change> = vec![
        Box::new(|c| c.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2),
        Box::new(|c| c.station.fixed_gripper.tcp_height += 0.01),
        Box::new(|c| c.obstacles.push(walled.obstacles[0].clone())),
        Box::new(|c| {
            c.obstacles.push(BoxObstacle {
                yaw: 0.1,
                ..walled.obstacles[0].clone()
            })
        }),
    ];
    for change in &changes {
        let mut c = plain.clone();
        change(&mut c);
        assert_ne!(c.digests().unwrap().cell, a.cell);
    }
    let mut c = walled.clone();
    c.obstacles[0].half_extents[2] += 1e-9;
    assert_ne!(c.digests().unwrap().cell, b.cell);
}

#[test]
fn the_fixed_gripper_tilts_about_its_closing_axis_and_its_mount_follows() {
    use crate::math::{Point3, Vector3};
    let jaws_up = Cell::from_file(&assets().join("cells/default.toml")).unwrap();
    assert_eq!(
        jaws_up.station.fixed_gripper.tilt, 0.0,
        "the default is jaws up"
    );
    let g = &jaws_up.gripper;
    let st = &jaws_up.station;
    let tcp = st.world_t_fixed_tcp();
    assert!((tcp.rotation * Vector3::z() - Vector3::z()).norm() < 1e-12);
    // Jaws up the mount is the column from the table to the flange, centred under it.
    let m = st
        .mount_box(g.tcp_offset)
        .transformed(&st.world_t_station());
    let flange = tcp * Point3::new(0.0, 0.0, -g.tcp_offset);
    assert!(
        (m.pose.translation.vector - Vector3::new(flange.x, flange.y, flange.z / 2.0)).norm()
            < 1e-12
    );
    assert!((m.half - Vector3::new(0.035, 0.035, flange.z / 2.0)).norm() < 1e-12);

    // Sideways, turned by 0.7 rad: the closing axis stays (-sin, cos, 0), the approach axis is
    // (cos, sin, 0), the TCP stays where it was.
    let yaw: f64 = 0.7;
    let (_, side) = cell_from(
        "default.toml",
        &[(
            "yaw = 0.0\nmount_side",
            &format!(
                "yaw = {yaw}\ntilt = {}\nmount_side",
                std::f64::consts::FRAC_PI_2
            ),
        )],
        "",
    );
    let side = side.unwrap();
    let st = &side.station;
    let tcp = st.world_t_fixed_tcp();
    let (s, c) = yaw.sin_cos();
    assert!((tcp.rotation * Vector3::z() - Vector3::new(c, s, 0.0)).norm() < 1e-12);
    assert!((tcp.rotation * Vector3::y() - Vector3::new(-s, c, 0.0)).norm() < 1e-12);
    assert!((tcp.translation.vector - Vector3::new(0.25, -0.5, 0.25)).norm() < 1e-12);
    assert_eq!(
        st.world_t_fixed_tcp(),
        st.world_t_station() * st.station_t_fixed_tcp()
    );
    // Its flange is 0.14075 m behind the TCP, horizontally; the mount's face towards the jaws is
    // the flange plane, centred under and around the flange, rising mount_side / 2 above it.
    let flange = Point3::new(0.25 - g.tcp_offset * c, -0.5 - g.tcp_offset * s, 0.25);
    let m = st
        .mount_box(g.tcp_offset)
        .transformed(&st.world_t_station());
    let face = m.pose.translation.vector + Vector3::new(c, s, 0.0) * m.half.x;
    assert!(
        (face.xy() - flange.coords.xy()).norm() < 1e-12,
        "{face:?} {flange:?}"
    );
    assert!(
        (m.pose.translation.vector.z - m.half.z).abs() < 1e-12,
        "stands on the table"
    );
    assert!((2.0 * m.half.z - (0.25 + 0.035)).abs() < 1e-12);
    assert!((m.pose.rotation.angle() - yaw).abs() < 1e-12);
    // The gripper's base does not reach into the mount, and the gripper stays above the table.
    let base = g.boxes(g.stroke_max)[0].transformed(&tcp);
    assert!(!crate::collide::obb_obb::intersects(
        &base,
        &Obb {
            half: m.half - Vector3::repeat(1e-6),
            ..m
        },
        0.0
    ));
    assert!(base.min_z() > 0.0);

    // 0.1 m is too low for a gripper standing up (its flange would be under the table), not for
    // one lying on its side (its lowest point is then base_x / 2 = 37.5 mm below the TCP).
    let low = ("tcp_height = 0.25", "tcp_height = 0.1");
    let e = cell_from("default.toml", &[low], "")
        .1
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cell.station.fixed_gripper.tcp_height")
            && e.contains("0.1")
            && e.contains("cos(tilt)"),
        "{e}"
    );
    cell_from(
        "default.toml",
        &[low, ("mount_side", "tilt = 1.5707963267948966\nmount_side")],
        "",
    )
    .1
    .unwrap();
    // Tilted by 1 rad at 0.1 m, the base's lower edge is under the table.
    let e = cell_from(
        "default.toml",
        &[low, ("mount_side", "tilt = 1.0\nmount_side")],
        "",
    )
    .1
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("cell.station.fixed_gripper.tcp_height") && e.contains("into the table"),
        "{e}"
    );
    // Past sideways (jaws pointing down) is refused.
    let e = cell_from(
        "default.toml",
        &[("mount_side", "tilt = 2.0\nmount_side")],
        "",
    )
    .1
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("cell.station.fixed_gripper.tilt") && e.contains("2"),
        "{e}"
    );
}

#[test]
fn a_cell_changed_in_memory_is_validated_with_the_same_checks() {
    let wall = Cell::from_file(&assets().join("cells/wall.toml")).unwrap();
    wall.validate().unwrap();
    // Sideways and facing the robot, the fixed gripper's body and mount reach 0.21 m behind the
    // station: into the wall, 0.1 m behind it.
    let mut facing = wall.clone();
    facing.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    facing.station.fixed_gripper.yaw = 2.0;
    let e = facing.validate().unwrap_err().to_string();
    assert!(
        e.contains("wall.toml")
            && e.contains("cell.obstacles[0]")
            && e.contains("\"wall\"")
            && e.contains("fixed gripper"),
        "{e}"
    );
    // Facing away from the robot (along the wall, body towards the grid side) it fits.
    let mut along = wall.clone();
    along.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    along.station.fixed_gripper.yaw = -1.1071487 - std::f64::consts::FRAC_PI_2;
    along.validate().unwrap();
    let mut bad = wall.clone();
    bad.station.fixed_gripper.tilt = -0.1;
    let e = bad.validate().unwrap_err().to_string();
    assert!(
        e.contains("cell.station.fixed_gripper.tilt") && e.contains("-0.1"),
        "{e}"
    );
    let mut bad = wall.clone();
    bad.obstacles[1].half_extents[0] = -1.0;
    let e = bad.validate().unwrap_err().to_string();
    assert!(
        e.contains("cell.obstacles[1].half_extents[0]") && e.contains("feeder"),
        "{e}"
    );
}
