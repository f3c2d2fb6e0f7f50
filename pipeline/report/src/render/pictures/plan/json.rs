//! Key frames from a plan: from the query's [`Plan`] directly, or from its JSON form (DESIGN.md
//! "Plan output"), read leniently so that a file written by another tool or version works too.

use super::PlanFrame;
use crate::render::RenderError;
use regrasp_query::math::{Matrix3, Pose, Quat, Vector3};
use regrasp_query::plan::{Action, Plan};
use regrasp_query::support::Support;
use serde_json::Value;

/// The key frames of a plan given as JSON: one frame per entry of `steps`, from its `joints` (six
/// numbers, rad), `object_pose` (world_T_object, row-major 4x4), `jaw_width` (m), labelled with
/// its `action` and `support`.
///
/// Fails naming the step and the field when one is missing, mistyped, or the pose is not a rigid
/// transform; a plan with `found` false is refused with its `reason`.
pub fn frames_from_plan_json(text: &str) -> Result<Vec<PlanFrame>, RenderError> {
    let bad = |m: String| RenderError::BadInput(format!("plan: {m}"));
    let v: Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
    if v.get("found") == Some(&Value::Bool(false)) {
        let reason = v
            .get("reason")
            .and_then(Value::as_str)
            .unwrap_or("no reason given");
        return Err(bad(format!("no plan was found ({reason})")));
    }
    let steps = v
        .get("steps")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("no `steps` array".into()))?;
    steps
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let field = |name: &str| {
                s.get(name)
                    .ok_or_else(|| bad(format!("step {i}: no `{name}`")))
            };
            let num = |v: &Value, what: String| {
                v.as_f64()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(format!("step {i}: `{what}` is not a number")))
            };
            let joints_v = field("joints")?.as_array().filter(|a| a.len() == 6);
            let joints_v =
                joints_v.ok_or_else(|| bad(format!("step {i}: `joints` is not six numbers")))?;
            let mut joints = [0.0; 6];
            for (j, x) in joints_v.iter().enumerate() {
                joints[j] = num(x, format!("joints[{j}]"))?;
            }
            let rows = field("object_pose")?.as_array().filter(|r| r.len() == 4);
            let rows = rows.ok_or_else(|| bad(format!("step {i}: `object_pose` is not 4 rows")))?;
            let mut m = [[0.0; 4]; 4];
            for (r, row) in rows.iter().enumerate() {
                let row = row.as_array().filter(|c| c.len() == 4);
                let row = row.ok_or_else(|| {
                    bad(format!("step {i}: `object_pose` row {r} is not 4 numbers"))
                })?;
                for (c, x) in row.iter().enumerate() {
                    m[r][c] = num(x, format!("object_pose[{r}][{c}]"))?;
                }
            }
            let world_t_object = pose_from_rows(&m)
                .ok_or_else(|| bad(format!("step {i}: `object_pose` is not a rigid transform")))?;
            let jaw_width = num(field("jaw_width")?, "jaw_width".into())?;
            let text = |name: &str| s.get(name).and_then(Value::as_str).unwrap_or("");
            let label = format!("{} {}", text("action"), text("support"))
                .trim()
                .to_string();
            let support = Support::from_name(text("support"));
            Ok(PlanFrame {
                label,
                joints,
                world_t_object,
                jaw_width,
                support,
            })
        })
        .collect()
}

/// The key frames of a found plan: one per step, at its grasp configuration, labelled with its
/// action and support.
///
/// Fails when the plan was not found (with its reason) or a step's object pose is not rigid.
pub fn frames_from_plan(plan: &Plan) -> Result<Vec<PlanFrame>, RenderError> {
    if !plan.found {
        let reason = plan.reason.as_deref().unwrap_or("no reason given");
        return Err(RenderError::BadInput(format!(
            "plan: no plan was found ({reason})"
        )));
    }
    plan.steps
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let action = match s.action {
                Action::Pick => "pick",
                Action::Place => "place",
            };
            let world_t_object = pose_from_rows(&s.object_pose).ok_or_else(|| {
                RenderError::BadInput(format!(
                    "plan: step {i}: `object_pose` is not a rigid transform"
                ))
            })?;
            Ok(PlanFrame {
                label: format!("{action} {}", s.support),
                joints: s.joints,
                world_t_object,
                jaw_width: s.jaw_width,
                support: Support::from_name(&s.support),
            })
        })
        .collect()
}

/// A pose from a row-major 4x4 homogeneous matrix; `None` unless its rotation is orthonormal
/// with determinant +1 (within 1e-6) and its last row is (0, 0, 0, 1).
pub fn pose_from_rows(m: &[[f64; 4]; 4]) -> Option<Pose> {
    if m[3] != [0.0, 0.0, 0.0, 1.0] {
        return None;
    }
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    if (r.transpose() * r - Matrix3::identity()).norm() > 1e-6
        || (r.determinant() - 1.0).abs() > 1e-6
    {
        return None;
    }
    let rot = Quat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(r));
    Some(Pose::from_parts(
        Vector3::new(m[0][3], m[1][3], m[2][3]).into(),
        rot,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use regrasp_query::math::pose_to_rows;

    #[test]
    fn steps_are_read_and_mistakes_named() {
        let pose = Pose::new(Vector3::new(0.4, -0.1, 0.02), Vector3::new(0.0, 0.0, 0.7));
        let rows = pose_to_rows(&pose);
        let text = serde_json::json!({
            "found": true,
            "steps": [{"action": "pick", "support": "plane", "object_pose": rows, "jaw_width": 0.03,
                       "joints": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}]
        })
        .to_string();
        let frames = frames_from_plan_json(&text).unwrap();
        assert_eq!(frames.len(), 1);
        assert_eq!(frames[0].label, "pick plane");
        assert_eq!(frames[0].joints[5], 0.6);
        assert_eq!(frames[0].support, Some(Support::Plane));
        assert!((frames[0].world_t_object.to_homogeneous() - pose.to_homogeneous()).norm() < 1e-12);
        let broken = text.replace("0.03", "\"wide\"");
        assert!(frames_from_plan_json(&broken)
            .unwrap_err()
            .to_string()
            .contains("jaw_width"));
        let mut sheared = rows;
        sheared[0][1] += 0.1;
        let t2 = serde_json::json!({"steps": [{"object_pose": sheared, "jaw_width": 0.0, "joints": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}]});
        assert!(frames_from_plan_json(&t2.to_string())
            .unwrap_err()
            .to_string()
            .contains("rigid"));
        let none = r#"{"found": false, "reason": "goal unreachable"}"#;
        assert!(frames_from_plan_json(none)
            .unwrap_err()
            .to_string()
            .contains("goal unreachable"));
    }

    #[test]
    fn the_typed_plan_and_its_json_give_the_same_frames() {
        use regrasp_query::plan::{Step, Timing};
        let step = |action, support: &str, yaw: f64| Step {
            action,
            support: support.into(),
            placement: Some(1),
            node: Some(regrasp_query::ids::NodeId(4)),
            grasp: 9,
            object_pose: Step::rows(&Pose::new(
                Vector3::new(0.5, -0.2, 0.01),
                Vector3::new(0.0, 0.0, yaw),
            )),
            tcp_pose: Step::rows(&Pose::identity()),
            jaw_width: 0.031,
            joints: [0.1, -0.2, 0.3, yaw, 0.5, 0.6],
            approach_joints: [0.0; 6],
            lift_joints: [0.0; 6],
            branch: 0,
            duration_s: None,
        };
        // Built through serde so that fields the planner adds later (optional ones) do not break
        // this test.
        let plan: Plan = serde_json::from_value(serde_json::json!({
            "found": true, "object": "el", "supports": "plane+gripper", "k": 24, "regrasps": 1,
            "steps": [step(Action::Pick, "start", 0.1), step(Action::Place, "gripper", 0.2)],
            "timing": Timing::default(),
        }))
        .unwrap();
        let typed = frames_from_plan(&plan).unwrap();
        let json = frames_from_plan_json(&plan.to_json()).unwrap();
        assert_eq!(typed.len(), 2);
        assert_eq!(typed[1].label, "place gripper");
        assert_eq!(typed[1].support, Some(Support::Gripper));
        assert_eq!(typed[0].support, None, "start is not a station support");
        for (a, b) in typed.iter().zip(&json) {
            assert_eq!(
                (&a.label, a.joints, a.jaw_width, a.support),
                (&b.label, b.joints, b.jaw_width, b.support)
            );
            assert!(
                (a.world_t_object.to_homogeneous() - b.world_t_object.to_homogeneous()).norm()
                    < 1e-12
            );
        }
        let none = Plan {
            found: false,
            reason: Some("disconnected".into()),
            ..plan
        };
        assert!(frames_from_plan(&none)
            .unwrap_err()
            .to_string()
            .contains("disconnected"));
    }
}
