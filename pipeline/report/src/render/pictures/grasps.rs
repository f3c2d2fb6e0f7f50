//! Grasps on a part (the paper's Fig. 3): every grasp as its contact line, coloured by family,
//! and the cluster representatives as gripper wireframes.

use super::{render_framed, scene_points, PART_COLOUR};
use crate::grasps::{Grasp, GraspFamily};
use crate::mesh::Mesh;
use crate::render::meshes::{
    add_grasp_lines, add_gripper, add_obb, add_obb_wireframe, gripper_boxes,
};
use crate::render::{compose_grid, Image, Line, RenderError, Rgb, Scene, View};
use regrasp_query::cell::{GripperModel, GRIPPER_PARTS};
use regrasp_query::math::Pose;

/// Contact lines of facet-pair grasps.
pub const FACET_COLOUR: Rgb = Rgb::hex(0x1f5fbf);
/// Contact lines of curved-region grasps.
pub const CURVED_COLOUR: Rgb = Rgb::hex(0xd0402a);

/// The colour of a grasp family.
pub fn family_colour(f: GraspFamily) -> Rgb {
    match f {
        GraspFamily::Facet => FACET_COLOUR,
        GraspFamily::Curved => CURVED_COLOUR,
    }
}

/// The part alone, in its own frame.
pub fn part_scene(mesh: &Mesh) -> Scene {
    let mut s = Scene::new();
    s.add_mesh("part", mesh.clone(), Pose::identity(), PART_COLOUR);
    s
}

/// A length for approach-axis strokes: 12 % of the part's bounding-box diagonal.
fn approach_length(mesh: &Mesh) -> f64 {
    let (lo, hi) = mesh.aabb();
    0.12 * (hi - lo).norm()
}

/// The part with every grasp's contact line and approach axis, coloured by family; the parts of
/// the lines inside the part show faintly through it.
pub fn grasps_scene(mesh: &Mesh, grasps: &[Grasp]) -> Scene {
    let mut s = part_scene(mesh);
    let len = approach_length(mesh);
    for g in grasps {
        add_grasp_lines(
            &mut s,
            &Pose::identity(),
            g,
            len,
            family_colour(g.family),
            1.0,
            0.3,
        );
    }
    s
}

/// The part with each representative grasp's gripper at its jaw width, one hue per
/// representative: the fingers and pads solid (they show where the part is held), the base as the
/// edges of its box (so it hides nothing), and the contact line.
pub fn representatives_scene(
    mesh: &Mesh,
    representatives: &[Grasp],
    gripper: &GripperModel,
) -> Scene {
    let mut s = part_scene(mesh);
    for (i, g) in representatives.iter().enumerate() {
        let colour = Rgb::hue_sequence(i);
        let boxes = gripper_boxes(gripper, &g.object_t_tcp, g.jaw_width);
        add_obb_wireframe(&mut s, &boxes[0], colour, 1.0, 0.12);
        for (k, b) in boxes[1..].iter().enumerate() {
            add_obb(
                &mut s,
                &format!("grasp{i}/{}", GRIPPER_PARTS[k + 1]),
                b,
                colour,
            );
        }
        let [a, b] = g.contacts;
        s.lines.push(Line {
            a,
            b,
            colour: colour.scale(0.6),
            width: 2.0,
            hidden_alpha: 0.6,
        });
    }
    s
}

/// The all-grasps picture, labelled with the object's name and the counts per family.
pub fn grasps_picture(
    name: &str,
    mesh: &Mesh,
    grasps: &[Grasp],
    width: u32,
    height: u32,
) -> Result<Image, RenderError> {
    let scene = grasps_scene(mesh, grasps);
    let facet = grasps
        .iter()
        .filter(|g| g.family == GraspFamily::Facet)
        .count();
    let label = format!(
        "{name}: {} grasps ({facet} facet, {} curved)",
        grasps.len(),
        grasps.len() - facet
    );
    labelled_three_quarter(&scene, name, width, height, &label)
}

/// A scene framed from three quarters, labelled.
fn labelled_three_quarter(
    scene: &Scene,
    name: &str,
    width: u32,
    height: u32,
    label: &str,
) -> Result<Image, RenderError> {
    render_framed(
        scene,
        &scene_points(scene, name)?,
        &View::three_quarter(),
        width,
        height,
        Some(label),
    )
}

/// The picture of a grasp set (one gripper each: a k's representatives and coverage
/// representatives), labelled with the object's name and the set's size.
pub fn representatives_picture(
    name: &str,
    mesh: &Mesh,
    representatives: &[Grasp],
    gripper: &GripperModel,
    width: u32,
    height: u32,
) -> Result<Image, RenderError> {
    let scene = representatives_scene(mesh, representatives, gripper);
    let label = format!("{name}: {} grasps of the k set", representatives.len());
    labelled_three_quarter(&scene, name, width, height, &label)
}

/// One panel per representative: the part with that grasp's gripper drawn solid (pads in the
/// representative's hue), labelled with the cluster number and the grasp's jaw width.
pub fn representatives_sheet(
    mesh: &Mesh,
    representatives: &[Grasp],
    gripper: &GripperModel,
    panel: (u32, u32),
    columns: u32,
) -> Result<Image, RenderError> {
    let panels = representatives
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let mut s = part_scene(mesh);
            add_gripper(&mut s, "gripper", gripper, &g.object_t_tcp, g.jaw_width);
            let colour = Rgb::hue_sequence(i);
            for m in s
                .meshes
                .iter_mut()
                .filter(|m| m.name.starts_with("gripper/pad"))
            {
                m.colour = colour;
            }
            let label = format!("#{i} w={:.0}mm", g.jaw_width * 1000.0);
            render_framed(
                &s,
                &scene_points(&s, "representative")?,
                &View::three_quarter(),
                panel.0,
                panel.1,
                Some(&label),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(compose_grid(&panels, columns, 4, Rgb::hex(0xe8e8e8)))
}
