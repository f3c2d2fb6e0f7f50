//! Rasteriser tests: known scenes whose covered and empty pixels follow from the camera model by
//! hand, depth order and near-plane clipping (lines, supersampling and output: `tests_lines`).

use super::meshes::box_mesh;
use super::*;
use regrasp_query::math::{pose_xyz_yaw, Point3, Pose, Vector3};
use regrasp_query::shapes::Obb;

pub(super) const RED: Rgb = Rgb::new(1.0, 0.0, 0.0);
pub(super) const BLUE: Rgb = Rgb::new(0.0, 0.0, 1.0);
pub(super) const BG: [u8; 3] = [255, 255, 255];

pub(super) fn crisp() -> RenderOptions {
    RenderOptions {
        supersample: 1,
        ..RenderOptions::default()
    }
}

pub(super) fn unit_box(scene: &mut Scene, pose: Pose, colour: Rgb) {
    scene.add_mesh("box", box_mesh(Vector3::new(0.5, 0.5, 0.5)), pose, colour);
}

/// A parallel camera looking straight down at (x, y) from z = 5, 100 x 100 px, ±1 m: 50 px per
/// metre, world +x to the right, world +y up the image.
pub(super) fn top_camera(x: f64, y: f64) -> Camera {
    let p = Projection::Orthographic { half_height: 1.0 };
    Camera::look_at(
        Point3::new(x, y, 5.0),
        Point3::new(x, y, 0.0),
        Vector3::y(),
        p,
        100,
        100,
    )
    .unwrap()
}

pub(super) fn covered(img: &Image, x: u32, y: u32) -> bool {
    img.get(x, y).unwrap() != BG
}

#[test]
fn unit_box_from_above_covers_its_square_and_nothing_else() {
    let mut s = Scene::new();
    unit_box(&mut s, Pose::translation(2.0, -1.0, 0.3), RED);
    let img = render(&s, &top_camera(2.0, -1.0), &crisp()).unwrap();
    // The box spans x, y in [-0.5, 0.5] m about the view centre: pixels 25..75 both ways.
    for (x, y) in [
        (50, 50),
        (26, 50),
        (73, 50),
        (50, 26),
        (50, 73),
        (25, 25),
        (74, 74),
    ] {
        assert!(covered(&img, x, y), "({x}, {y}) should show the box");
    }
    for (x, y) in [(23, 50), (76, 50), (50, 23), (50, 76), (5, 5), (95, 95)] {
        assert!(!covered(&img, x, y), "({x}, {y}) should be background");
    }
    // The top face's normal points at the head light's side: red, lit, nothing in g or b.
    let [r, g, b] = img.get(50, 50).unwrap();
    assert!(r > 150 && g == 0 && b == 0, "{r} {g} {b}");
}

#[test]
fn a_turned_box_shows_a_diamond() {
    let mut s = Scene::new();
    unit_box(
        &mut s,
        pose_xyz_yaw(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_4),
        RED,
    );
    let img = render(&s, &top_camera(0.0, 0.0), &crisp()).unwrap();
    // Along the image x axis the diamond reaches 0.707 m (35 px); its old corner (0.4, 0.4) m is
    // now outside it.
    assert!(covered(&img, 50 + 32, 50));
    assert!(covered(&img, 50, 50 - 32));
    assert!(!covered(&img, 50 + 20, 50 - 20));
    assert!(!covered(&img, 50 - 20, 50 + 20));
}

#[test]
fn image_axes_follow_the_camera_frame() {
    // Red at +x must be on the right, blue at +y at the top: a mirrored or turned camera fails.
    let mut s = Scene::new();
    s.add_mesh(
        "r",
        box_mesh(Vector3::new(0.1, 0.1, 0.1)),
        Pose::translation(0.6, 0.0, 0.0),
        RED,
    );
    s.add_mesh(
        "b",
        box_mesh(Vector3::new(0.1, 0.1, 0.1)),
        Pose::translation(0.0, 0.6, 0.0),
        BLUE,
    );
    let img = render(&s, &top_camera(0.0, 0.0), &crisp()).unwrap();
    assert!(
        img.get(80, 50).unwrap()[0] > 100,
        "red box at image (80, 50)"
    );
    assert!(
        img.get(50, 20).unwrap()[2] > 100,
        "blue box at image (50, 20)"
    );
    assert!(!covered(&img, 20, 50) && !covered(&img, 50, 80));
}

#[test]
fn perspective_box_projects_where_the_pinhole_model_says() {
    // 90° field of view on 100 px: focal length 50 px. The top face (z = 0.5) is 4.5 m from the
    // eye, so its half side of 0.5 m spans 50 * 0.5 / 4.5 = 5.56 px about the centre (50, 50).
    let p = Projection::Perspective {
        fov_y: std::f64::consts::FRAC_PI_2,
    };
    let cam = Camera::look_at(
        Point3::new(1.0, 2.0, 5.0),
        Point3::new(1.0, 2.0, 0.0),
        Vector3::y(),
        p,
        100,
        100,
    )
    .unwrap();
    let mut s = Scene::new();
    unit_box(&mut s, Pose::translation(1.0, 2.0, 0.0), RED);
    let img = render(&s, &cam, &crisp()).unwrap();
    for x in 45..=55 {
        assert!(covered(&img, x, 50), "x = {x}");
    }
    assert!(!covered(&img, 43, 50) && !covered(&img, 56, 50) && !covered(&img, 50, 43));
    // Moved 0.5 m along +x, the square moves 5.56 px to the right.
    let mut s = Scene::new();
    unit_box(&mut s, Pose::translation(1.5, 2.0, 0.0), RED);
    let img = render(&s, &cam, &crisp()).unwrap();
    assert!(covered(&img, 60, 50) && !covered(&img, 49, 50) && !covered(&img, 62, 50));
}

#[test]
fn the_nearer_box_hides_the_farther_in_either_drawing_order() {
    for near_first in [true, false] {
        let mut s = Scene::new();
        let near = |s: &mut Scene| unit_box(s, Pose::translation(0.1, 0.0, 1.5), RED);
        let far = |s: &mut Scene| unit_box(s, Pose::translation(-0.1, 0.0, 0.0), BLUE);
        if near_first {
            near(&mut s);
            far(&mut s);
        } else {
            far(&mut s);
            near(&mut s);
        }
        let img = render(&s, &top_camera(0.0, 0.0), &crisp()).unwrap();
        let [r, _, b] = img.get(50, 50).unwrap();
        assert!(
            r > 100 && b == 0,
            "near_first {near_first}: centre is {r}, {b}"
        );
        // Only the far box reaches x = -0.55 m.
        assert!(img.get(23, 50).unwrap()[2] > 100);
    }
}

#[test]
fn geometry_crossing_the_eye_plane_is_clipped_not_scrambled() {
    // A floor reaching far behind the camera, seen at a slant: the bottom of the image is floor,
    // the top (above the horizon) background.
    let mut s = Scene::new();
    let floor = Obb::from_min_max(
        Vector3::new(-20.0, -20.0, -0.1),
        Vector3::new(20.0, 20.0, 0.0),
    );
    meshes::add_obb(&mut s, "floor", &floor, BLUE);
    let p = Projection::Perspective {
        fov_y: 60f64.to_radians(),
    };
    let cam = Camera::look_at(
        Point3::new(0.0, 0.0, 1.0),
        Point3::new(2.0, 0.0, 0.0),
        Vector3::z(),
        p,
        80,
        60,
    )
    .unwrap();
    let img = render(&s, &cam, &crisp()).unwrap();
    for x in [0, 40, 79] {
        assert!(
            img.get(x, 59).unwrap()[2] > 50 && img.get(x, 59).unwrap()[0] < 50,
            "floor at ({x}, 59)"
        );
        assert_eq!(img.get(x, 0).unwrap(), BG, "sky at ({x}, 0)");
    }
}
