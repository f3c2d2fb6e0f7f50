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
    assert_eq!((o.a1, o.a2, o.b, o.c1, o.c2, o.c3, o.c4), (0.070, 0.0, 0.0, 0.352, 0.360, 0.380, 0.065));
    assert!((cell.robot.limits.min[2] - (-230f64).to_radians()).abs() < 1e-12);
    assert!((cell.robot.limits.max[4] - 115f64.to_radians()).abs() < 1e-12);
    assert_eq!((cell.grid.nx, cell.grid.ny, cell.grid.square), (15, 20, 0.04));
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
    assert!(err.starts_with(&path.display().to_string()), "names the file: {err}");
    err
}

fn tempfile_dir() -> PathBuf {
    use std::sync::atomic::{AtomicU32, Ordering};
    static N: AtomicU32 = AtomicU32::new(0);
    let d = std::env::temp_dir().join(format!("regrasp-cell-{}-{}", std::process::id(), N.fetch_add(1, Ordering::SeqCst)));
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
    let e = broken("grippers/robotiq_2f85.toml", "stroke_max = 0.085", "stroke_max = -0.085");
    assert!(e.contains("gripper.stroke_max") && e.contains("-0.085"), "{e}");
    let e = broken("robots/irb140.toml", "signs = [1.0, 1.0, 1.0", "signs = [1.0, 2.0, 1.0");
    assert!(e.contains("robot.opw.signs[1]"), "{e}");
    let e = broken("robots/irb140.toml", "to = \"elbow\"", "to = \"knee\"");
    assert!(e.contains("knee"), "{e}");
}

#[test]
fn a_station_inside_the_grid_is_refused() {
    let e = cell_with("position = [0.25, -0.50]", "position = [0.5, 0.0]").unwrap_err().to_string();
    assert!(e.contains("cell.station.position") && e.contains("outside the task grid"), "{e}");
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
    let e = cell_with("position = [0.25, -0.50]", "position = [5.0, 5.0]").unwrap_err().to_string();
    assert!(e.contains("cell.station.position") && e.contains("[5.0, 5.0]") && e.contains("on the table"), "{e}");
    // On the table, 1.42 m from the base axis: the IRB140 reaches about 0.81 m.
    let e = cell_with("position = [0.25, -0.50]", "position = [1.1, 0.9]").unwrap_err().to_string();
    assert!(e.contains("cell.station.position") && e.contains("[1.1, 0.9]") && e.contains("beyond the arm's reach"), "{e}");
}

#[test]
fn a_grid_off_the_table_or_out_of_reach_is_refused() {
    let e = cell_with("origin = [0.20, -0.40]", "origin = [3.0, 3.0]").unwrap_err().to_string();
    assert!(e.contains("cell.grid") && e.contains("entirely off the table"), "{e}");
    // On the table but beyond the reach everywhere: x 0.95..1.15, y 0.2..0.8 (the station stays).
    let e = cell_with("origin = [0.20, -0.40]", "origin = [0.95, 0.2]").map(|c| c.reachability());
    let e = match e {
        Err(e) => e.to_string(),
        Ok(r) => panic!("accepted: {r:?}"),
    };
    assert!(e.contains("cell.grid") && e.contains("no square is reachable"), "{e}");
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
    let e = cell_with("robot = \"../robots/irb140.toml\"", "robot = \"../robots/nothere.toml\"").unwrap_err().to_string();
    assert!(e.contains("changed.toml") && e.contains("cell.robot") && e.contains("nothere.toml") && e.contains("cannot read"), "{e}");
}
