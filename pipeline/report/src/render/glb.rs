//! Binary glTF 2.0 export, written by hand: a 12-byte header, a JSON chunk (padded with spaces)
//! and a BIN chunk (padded with zeros), both 4-byte aligned.
//!
//! Layout: one root node for the static scene and one per step, each with one child node per
//! mesh (named as the scene mesh, e.g. `step 2/upper_arm`), the mesh in its own frame and the
//! child carrying its pose. Roots turn the world's z-up into glTF's y-up. Scene 0 holds every
//! root, with an animation `steps` that shows one step per second (the others scaled to zero);
//! scene `i` (from 1) holds the static root and step `i` alone. Meshes are flat shaded: every
//! triangle has its own three vertices with the face normal. Output is deterministic.

use super::{RenderError, Scene};
use serde_json::{json, Value};

const MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;
const FLOAT: u32 = 5126;
const ARRAY_BUFFER: u32 = 34962;

/// z up (world) to y up (glTF): a quarter turn about x, as (x, y, z, w).
const Z_UP_TO_Y_UP: [f64; 4] = [
    -std::f64::consts::FRAC_1_SQRT_2,
    0.0,
    0.0,
    std::f64::consts::FRAC_1_SQRT_2,
];

#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    meshes: Vec<Value>,
    materials: Vec<Value>,
    colours: Vec<[u8; 3]>,
    nodes: Vec<Value>,
}

impl Builder {
    /// Appends f32 data as a buffer view and an accessor of `kind` ("SCALAR", "VEC3"); returns the
    /// accessor index. `bounds` adds the min and max glTF requires for positions and times;
    /// `vertex` marks the view as vertex data (animation data must not be marked).
    fn floats(
        &mut self,
        data: &[f32],
        kind: &str,
        width: usize,
        bounds: bool,
        vertex: bool,
    ) -> usize {
        let offset = self.bin.len();
        for v in data {
            self.bin.extend(v.to_le_bytes());
        }
        let mut view = json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4});
        if vertex {
            view["target"] = json!(ARRAY_BUFFER);
        }
        self.views.push(view);
        let mut acc = json!({"bufferView": self.views.len() - 1, "componentType": FLOAT, "count": data.len() / width, "type": kind});
        if bounds {
            let (mut lo, mut hi) = (vec![f32::INFINITY; width], vec![f32::NEG_INFINITY; width]);
            for (i, v) in data.iter().enumerate() {
                lo[i % width] = lo[i % width].min(*v);
                hi[i % width] = hi[i % width].max(*v);
            }
            acc["min"] = json!(lo);
            acc["max"] = json!(hi);
        }
        self.accessors.push(acc);
        self.accessors.len() - 1
    }

    fn material(&mut self, rgb: [u8; 3]) -> usize {
        if let Some(i) = self.colours.iter().position(|c| *c == rgb) {
            return i;
        }
        self.colours.push(rgb);
        let f = |c: u8| c as f64 / 255.0;
        self.materials.push(json!({
            "name": format!("#{:02x}{:02x}{:02x}", rgb[0], rgb[1], rgb[2]),
            "pbrMetallicRoughness": {"baseColorFactor": [f(rgb[0]), f(rgb[1]), f(rgb[2]), 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}
        }));
        self.materials.len() - 1
    }

    /// A root node named `name` with one child per (non-empty) mesh of `scene`; returns its index
    /// and, per child, its node index and the index of its mesh in `scene`.
    fn group(&mut self, name: &str, scene: &Scene) -> (usize, Vec<(usize, usize)>) {
        let mut children = Vec::new();
        let mut kept = Vec::new();
        for (index, m) in scene.meshes.iter().enumerate() {
            let (mut pos, mut nor) = (Vec::new(), Vec::new());
            for t in 0..m.mesh.triangles.len() {
                let c = m.mesh.corners(t);
                let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
                let Some(n) = n.try_normalize(0.0) else {
                    continue;
                };
                for p in c {
                    pos.extend([p.x as f32, p.y as f32, p.z as f32]);
                    nor.extend([n.x as f32, n.y as f32, n.z as f32]);
                }
            }
            if pos.is_empty() {
                continue;
            }
            let (pa, na) = (
                self.floats(&pos, "VEC3", 3, true, true),
                self.floats(&nor, "VEC3", 3, false, true),
            );
            let material = self.material(m.colour.to_u8());
            self.meshes.push(json!({"name": m.name, "primitives": [{"attributes": {"POSITION": pa, "NORMAL": na}, "material": material, "mode": 4}]}));
            let q = m.pose.rotation.coords;
            let t = m.pose.translation.vector;
            self.nodes.push(json!({
                "name": format!("{name}/{}", m.name),
                "mesh": self.meshes.len() - 1,
                "translation": [t.x, t.y, t.z],
                "rotation": [q.x, q.y, q.z, q.w],
            }));
            children.push(self.nodes.len() - 1);
            kept.push((self.nodes.len() - 1, index));
        }
        let mut node = json!({"name": name, "rotation": Z_UP_TO_Y_UP});
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        self.nodes.push(node);
        (self.nodes.len() - 1, kept)
    }
}

/// The static scene and the named steps as a binary glTF file (see the module doc).
///
/// Fails when there is nothing to export (no mesh with a triangle anywhere).
pub fn scenes_glb(static_scene: &Scene, steps: &[(String, Scene)]) -> Result<Vec<u8>, RenderError> {
    let mut b = Builder::default();
    let fixed = b.group("static", static_scene).0;
    let roots: Vec<usize> = steps.iter().map(|(name, s)| b.group(name, s).0).collect();
    if b.meshes.is_empty() {
        return Err(RenderError::BadInput("glb: no triangles to export".into()));
    }
    let mut scenes = vec![
        json!({"name": "plan", "nodes": std::iter::once(fixed).chain(roots.iter().copied()).collect::<Vec<_>>()}),
    ];
    for (r, (name, _)) in roots.iter().zip(steps) {
        scenes.push(json!({"name": name, "nodes": [fixed, *r]}));
    }
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": "regrasp-pipeline render"},
        "scene": 0,
        "scenes": scenes,
        "nodes": Value::Null,
        "meshes": b.meshes.clone(),
        "materials": b.materials.clone(),
    });
    if !roots.is_empty() {
        let times: Vec<f32> = (0..roots.len()).map(|i| i as f32).collect();
        let input = b.floats(&times, "SCALAR", 1, true, false);
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        for (k, r) in roots.iter().enumerate() {
            let scales: Vec<f32> = (0..roots.len())
                .flat_map(|j| [if j == k { 1.0 } else { 0.0 }; 3])
                .collect();
            let output = b.floats(&scales, "VEC3", 3, false, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "STEP"}));
            channels.push(json!({"sampler": k, "target": {"node": r, "path": "scale"}}));
        }
        doc["animations"] = json!([{"name": "steps", "samplers": samplers, "channels": channels}]);
    }
    finish(&mut doc, b)
}

/// The document's node, accessor, view and buffer lists, and the file: header, JSON chunk, BIN
/// chunk.
fn finish(doc: &mut Value, b: Builder) -> Result<Vec<u8>, RenderError> {
    doc["nodes"] = json!(b.nodes);
    doc["accessors"] = json!(b.accessors);
    doc["bufferViews"] = json!(b.views);
    doc["buffers"] = json!([{"byteLength": b.bin.len()}]);
    let mut text =
        serde_json::to_vec(&*doc).map_err(|e| RenderError::BadInput(format!("glb JSON: {e}")))?;
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    // Every accessor holds f32s, so the BIN chunk is already 4-byte aligned.
    let total = 12 + 8 + text.len() + 8 + b.bin.len();
    let mut out = Vec::with_capacity(total);
    for word in [MAGIC, 2, total as u32, text.len() as u32, CHUNK_JSON] {
        out.extend(word.to_le_bytes());
    }
    out.extend(&text);
    out.extend((b.bin.len() as u32).to_le_bytes());
    out.extend(CHUNK_BIN.to_le_bytes());
    out.extend(&b.bin);
    Ok(out)
}

/// A static scene and one moving group as binary glTF with an animation `motion`: the group's
/// meshes are those of `first` (the motion's first frame), and node `i` follows the rigid poses
/// `poses[k][i]` at `times[k]` (s): its transform at frame k is `poses[k][i] poses[0][i]⁻¹`
/// applied to its first-frame pose, interpolated linearly (translations) and by slerp
/// (rotations) between frames.
///
/// Fails when there is nothing to export, or the poses do not match the meshes or the times.
pub fn motion_glb(
    static_scene: &Scene,
    first: &Scene,
    times: &[f64],
    poses: &[Vec<regrasp_query::math::Pose>],
) -> Result<Vec<u8>, RenderError> {
    let n = first.meshes.len();
    if times.len() != poses.len() || times.is_empty() || poses.iter().any(|p| p.len() != n) {
        return Err(RenderError::BadInput(
            "glb: the motion's poses do not match its meshes and times".into(),
        ));
    }
    let mut b = Builder::default();
    let fixed = b.group("static", static_scene).0;
    let (root, kept) = b.group("motion", first);
    if b.meshes.is_empty() {
        return Err(RenderError::BadInput("glb: no triangles to export".into()));
    }
    let t: Vec<f32> = times.iter().map(|&x| x as f32).collect();
    let input = b.floats(&t, "SCALAR", 1, true, false);
    let (mut samplers, mut channels) = (Vec::new(), Vec::new());
    for &(node, i) in &kept {
        let base = first.meshes[i].pose;
        let p0 = poses[0][i].inverse();
        let (mut tr, mut rot) = (Vec::new(), Vec::new());
        let mut last: Option<nalgebra::Quaternion<f64>> = None;
        for frame in poses {
            let m = frame[i] * p0 * base;
            let v = m.translation.vector;
            tr.extend([v.x as f32, v.y as f32, v.z as f32]);
            let mut q = *m.rotation.quaternion();
            // Keep consecutive quaternions in one hemisphere, so slerp takes the short way.
            if last.is_some_and(|l| l.dot(&q) < 0.0) {
                q = -q;
            }
            last = Some(q);
            rot.extend([q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
        }
        for (path, data, kind, width) in
            [("translation", tr, "VEC3", 3), ("rotation", rot, "VEC4", 4)]
        {
            let output = b.floats(&data, kind, width, false, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            channels.push(
                json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": path}}),
            );
        }
    }
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": "regrasp-pipeline render"},
        "scene": 0,
        "scenes": [{"name": "plan motion", "nodes": [fixed, root]}],
        "meshes": b.meshes.clone(),
        "materials": b.materials.clone(),
        "animations": [{"name": "motion", "samplers": samplers, "channels": channels}],
    });
    finish(&mut doc, b)
}
