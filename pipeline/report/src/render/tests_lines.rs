//! Rasteriser tests, continued: lines, supersampling, PNG output and its determinism, framing.

use super::meshes::box_mesh;
use super::tests::{crisp, top_camera, unit_box, BG, BLUE, RED};
use super::*;
use regrasp_query::math::{pose_xyz_yaw, Point3, Pose, Vector3};

#[test]
fn lines_show_in_front_hide_behind_and_see_through_when_asked() {
    let mut s = Scene::new();
    unit_box(&mut s, Pose::identity(), BLUE);
    let green = Rgb::new(0.0, 1.0, 0.0);
    // In front (z = 1) along y = 0.2 m; behind (z = -1) along y = -0.2 m, opaque and see-through.
    s.add_line(
        Point3::new(-0.9, 0.2, 1.0),
        Point3::new(0.9, 0.2, 1.0),
        green,
        3.0,
    );
    s.add_line(
        Point3::new(-0.9, -0.2, -1.0),
        Point3::new(0.9, -0.2, -1.0),
        green,
        3.0,
    );
    s.lines.push(Line {
        a: Point3::new(-0.9, -0.4, -1.0),
        b: Point3::new(0.9, -0.4, -1.0),
        colour: green,
        width: 3.0,
        hidden_alpha: 0.5,
    });
    let img = render(&s, &top_camera(0.0, 0.0), &crisp()).unwrap();
    assert_eq!(img.get(50, 40).unwrap()[1], 255, "front line over the box");
    assert_eq!(
        img.get(10, 60).unwrap()[1],
        255,
        "behind line where nothing hides it"
    );
    assert_eq!(
        img.get(50, 60).unwrap()[1],
        0,
        "behind line hidden by the box"
    );
    let [_, g, b] = img.get(50, 70).unwrap();
    assert!(
        g > 100 && g < 160 && b > 50,
        "see-through line blended: g {g}, b {b}"
    );
    // An edge lying on the top face shows (the depth tolerance).
    let mut s = Scene::new();
    unit_box(&mut s, Pose::identity(), BLUE);
    s.add_line(
        Point3::new(-0.5, 0.0, 0.5),
        Point3::new(0.5, 0.0, 0.5),
        green,
        3.0,
    );
    let img = render(&s, &top_camera(0.0, 0.0), &crisp()).unwrap();
    assert_eq!(img.get(50, 50).unwrap()[1], 255);
}

#[test]
fn supersampling_blends_a_half_covered_pixel() {
    let mut s = Scene::new();
    s.meshes.push(SceneMesh {
        name: "b".into(),
        mesh: box_mesh(Vector3::new(0.5, 0.5, 0.5)),
        // Left edge at x = -0.49 m: image x = 25.5, the middle of pixel column 25.
        pose: Pose::translation(0.01, 0.0, 0.0),
        colour: Rgb::BLACK,
        shading: Shading::Unlit,
    });
    let one = render(&s, &top_camera(0.0, 0.0), &crisp()).unwrap();
    let four = render(
        &s,
        &top_camera(0.0, 0.0),
        &RenderOptions {
            supersample: 4,
            ..RenderOptions::default()
        },
    )
    .unwrap();
    assert!(one.get(25, 50) == Some([0, 0, 0]) || one.get(25, 50) == Some(BG));
    assert_eq!(
        four.get(25, 50),
        Some([128, 128, 128]),
        "2 of 4 sample columns covered"
    );
    assert_eq!(four.get(27, 50), Some([0, 0, 0]));
    assert_eq!(four.get(24, 50), Some(BG));
}

#[test]
fn the_same_scene_gives_the_same_png_bytes_and_decodes_to_its_pixels() {
    let mut s = Scene::new();
    unit_box(&mut s, pose_xyz_yaw(0.0, 0.0, 0.0, 0.3), RED);
    s.add_line(
        Point3::new(-1.0, -1.0, 0.2),
        Point3::new(1.0, 0.8, 0.9),
        BLUE,
        1.5,
    );
    let cam = Camera::framing(&s.points(), &View::three_quarter(), 120, 90).unwrap();
    let a = render(&s, &cam, &RenderOptions::default()).unwrap();
    let b = render(&s, &cam, &RenderOptions::default()).unwrap();
    let (pa, pb) = (encode_png(&a).unwrap(), encode_png(&b).unwrap());
    assert_eq!(pa, pb);
    let mut reader = png::Decoder::new(std::io::Cursor::new(pa))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.width, info.height, info.color_type),
        (120, 90, png::ColorType::Rgb)
    );
    assert_eq!(&buf[..info.buffer_size()], &a.bytes()[..]);
    assert!(a.pixels.iter().any(|p| *p != BG), "something was drawn");
}

#[test]
fn png_files_are_written_whole_and_bad_parameters_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub/pic.png");
    write_png(&path, &Image::filled(3, 2, RED)).unwrap();
    assert_eq!(&std::fs::read(&path).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(
        std::fs::read_dir(path.parent().unwrap()).unwrap().count(),
        1,
        "no temporary left"
    );
    let o = Point3::origin();
    let ortho = Projection::Orthographic { half_height: 1.0 };
    let e =
        Camera::look_at(Point3::new(0.0, 0.0, 1.0), o, Vector3::z(), ortho, 10, 10).unwrap_err();
    assert!(e.to_string().contains("camera up"), "{e}");
    let e = Camera::look_at(
        Point3::new(1.0, 0.0, 0.0),
        o,
        Vector3::z(),
        Projection::Perspective { fov_y: 0.0 },
        10,
        10,
    );
    assert!(e.unwrap_err().to_string().contains("fov_y"));
    assert!(Camera::look_at(Point3::new(1.0, 0.0, 0.0), o, Vector3::z(), ortho, 0, 10).is_err());
    let cam = top_camera(0.0, 0.0);
    let e = render(
        &Scene::new(),
        &cam,
        &RenderOptions {
            supersample: 0,
            ..RenderOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("supersample"));
    assert!(encode_png(&Image::filled(0, 0, RED)).is_err());
}

#[test]
fn framing_fits_every_point_tightly() {
    let pts: Vec<Point3> = (0..40)
        .map(|i| {
            let t = i as f64;
            Point3::new(
                0.3 * (t * 0.7).sin() + 2.0,
                0.1 * (t * 1.3).cos() - 1.0,
                0.05 * (t * 0.4).sin(),
            )
        })
        .collect();
    for view in [View::three_quarter(), View::top()] {
        let cam = Camera::framing(
            &pts,
            &View {
                margin: 0.0,
                ..view
            },
            200,
            100,
        )
        .unwrap();
        let proj: Vec<[f64; 3]> = pts
            .iter()
            .map(|p| cam.project_view(&cam.to_view(p), 1.0))
            .collect();
        let mut closest_to_border = f64::INFINITY;
        for p in &proj {
            assert!(
                p[0] >= -1e-6 && p[0] <= 200.0 + 1e-6 && p[1] >= -1e-6 && p[1] <= 100.0 + 1e-6,
                "{p:?} outside"
            );
            closest_to_border =
                closest_to_border.min(p[0].min(200.0 - p[0]).min(p[1]).min(100.0 - p[1]));
        }
        // Tight: some point touches a border (no margin asked).
        assert!(
            closest_to_border < 0.5,
            "{view:?}: nearest point {closest_to_border} px from a border"
        );
        assert!(cam.to_view(&pts[0]).z > cam.near);
    }
    assert!(Camera::framing(&[], &View::top(), 10, 10).is_err());
}
