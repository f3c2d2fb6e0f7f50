//! The plan as an ABB RAPID module (`.mod`) for an IRC5 or OmniCore controller.
//!
//! # What the module holds
//! One `MODULE <name>` with, at the top, the named speed and zone data and the tool, then one
//! target per waypoint of the [`trajectory`](super::trajectory), then `PROC main()`:
//!
//! - `MoveAbsJ` to a `jointtarget` (degrees, external axes `9E9`) for the start at home and every
//!   transit waypoint (the module header says whether the plan's transits were collision-checked).
//! - `MoveL` to a `robtarget` for the approach, lift, lower and retreat: the TCP moves on the
//!   straight line the pick check assumed. A robtarget is the TCP pose of the waypoint's joints
//!   (forward kinematics, mm and a unit quaternion `[q1, q2, q3, q4]` = `[w, x, y, z]`) in
//!   `wobj0`, so the plan's world frame must be the robot's base frame; its configuration
//!   `[cf1, cf4, cf6, cfx]` is taken from the joints: `cf1`, `cf4`, `cf6` the quadrants
//!   `floor(q / 90°)` of axes 1, 4 and 6, `cfx` 0..7 = 4 (wrist centre behind axis 1) + 2 (wrist
//!   centre behind the lower arm) + 1 (axis 5 negative), which for the IRB140 is the IK branch
//!   index (`Branch::index`: back shoulder, elbow down, wrist flip). `ConfL \On` makes the
//!   controller stop rather than reach a target in another configuration.
//! - Every move ends in a stop point (`zRegraspStop`, the values of `fine`) and carries
//!   `\T:=` the trajectory's duration, so the controller runs the trajectory's timing; the
//!   speeddata constants are what the moves fall back to when `\T` is removed.
//! - `GripperOpen <mm>;` and `GripperClose <mm>;` with the jaw width in millimetres: to the
//!   pre-grasp width before an approach and after a place, fully open at the start, and the
//!   part's width on a close.
//!
//! # The gripper procedures
//! The module calls them but does not define them: the cell provides them in its own module
//! (for the 2F-85, over its I/O or fieldbus), loaded before this one:
//! `PROC GripperOpen(num width_mm)` and `PROC GripperClose(num width_mm)`, each returning once
//! the fingers have stopped. The controller refuses to load a module that calls a routine it
//! cannot find, so a missing procedure stops the program before the arm moves. Stub procedures
//! in the module were rejected: a stub that does nothing would let the arm run the whole
//! sequence without holding the part, and a stub beside the cell's own procedure of the same
//! name makes the load fail anyway.
//!
//! Names (the module's and every data name) are RAPID identifiers: at most 32 characters,
//! a letter first, then letters, digits and `_`, not a reserved word; RAPID is case-insensitive.

use super::{ExportError, Motion, Segment, Trajectory, Waypoint};
use crate::cell::Cell;
use crate::kinematics::Arm;
use crate::plan::{Action, Plan};

/// The longest RAPID identifier.
pub const MAX_IDENTIFIER: usize = 32;
/// The tool data's name.
pub const TOOL: &str = "tRegrasp";
/// The speed of the transits (when `\T` is removed): 500 mm/s.
pub const SPEED_TRANSIT: &str = "vRegraspTransit";
/// The speed of the linear moves (when `\T` is removed).
pub const SPEED_LINEAR: &str = "vRegraspLinear";
/// The zone of every move: a stop point.
pub const ZONE: &str = "zRegraspStop";
/// The procedures the cell provides.
pub const GRIPPER_PROCS: [&str; 2] = ["GripperOpen", "GripperClose"];
/// The default module name of a plan of `object`: `Regrasp_<object>`, other characters than
/// letters, digits and `_` replaced by `_`, cut to 32 characters.
///
/// ```
/// assert_eq!(regrasp_query::export::rapid::default_name("3t2s"), "Regrasp_3t2s");
/// assert_eq!(regrasp_query::export::rapid::default_name("m16-nut"), "Regrasp_m16_nut");
/// ```
pub fn default_name(object: &str) -> String {
    let clean: String = object
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("Regrasp_{clean}")
        .chars()
        .take(MAX_IDENTIFIER)
        .collect()
}

/// RAPID's reserved words (RAPID kernel reference), which no identifier may be.
pub const RESERVED: &[&str] = &[
    "ALIAS",
    "AND",
    "BACKWARD",
    "CASE",
    "CONNECT",
    "CONST",
    "DEFAULT",
    "DIV",
    "DO",
    "ELSE",
    "ELSEIF",
    "ENDFOR",
    "ENDFUNC",
    "ENDIF",
    "ENDMODULE",
    "ENDPROC",
    "ENDRECORD",
    "ENDTEST",
    "ENDTRAP",
    "ENDWHILE",
    "ERROR",
    "EXIT",
    "FALSE",
    "FOR",
    "FROM",
    "FUNC",
    "GOTO",
    "IF",
    "INOUT",
    "LOCAL",
    "MOD",
    "MODULE",
    "NOSTEPIN",
    "NOT",
    "NOVIEW",
    "OR",
    "PERS",
    "PROC",
    "RAISE",
    "READONLY",
    "RECORD",
    "RETRY",
    "RETURN",
    "STEP",
    "SYSMODULE",
    "TEST",
    "THEN",
    "TO",
    "TRAP",
    "TRUE",
    "TRYNEXT",
    "UNDO",
    "VAR",
    "VIEWONLY",
    "WHILE",
    "WITH",
    "XOR",
];

/// Names RAPID predefines or the module uses, which the module's name must not take.
const TAKEN: [&str; 10] = [
    "main",
    TOOL,
    SPEED_TRANSIT,
    SPEED_LINEAR,
    ZONE,
    "GripperOpen",
    "GripperClose",
    "tool0",
    "wobj0",
    "fine",
];

/// Checks that `name` is a RAPID identifier the module may be called.
pub fn check_name(name: &str) -> Result<(), ExportError> {
    let bad = |reason: String| {
        Err(ExportError::BadName {
            name: name.to_string(),
            reason,
        })
    };
    if name.is_empty() {
        return bad("is empty".into());
    }
    if name.len() > MAX_IDENTIFIER {
        return bad(format!(
            "has {} characters; a RAPID identifier has at most {MAX_IDENTIFIER}",
            name.chars().count()
        ));
    }
    if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        return bad("must start with a letter (A-Z, a-z)".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_'))
    {
        return bad(format!(
            "contains {c:?}; only letters, digits and _ are allowed"
        ));
    }
    if RESERVED.iter().any(|r| r.eq_ignore_ascii_case(name)) {
        return bad("is a RAPID reserved word".into());
    }
    if let Some(t) = TAKEN.iter().find(|t| t.eq_ignore_ascii_case(name)) {
        return bad(format!(
            "is `{t}`, a name the module uses or RAPID predefines"
        ));
    }
    if name.len() >= 4
        && (name.starts_with(['j', 'J', 'p', 'P']))
        && name[1..4].chars().all(|c| c.is_ascii_digit())
    {
        return bad("looks like a target name of the module (j000_..., p000_...)".into());
    }
    Ok(())
}

/// The quadrant of a joint angle for confdata: `floor(q / 90°)`.
pub fn quadrant(q: f64) -> i32 {
    (q / std::f64::consts::FRAC_PI_2).floor() as i32
}

/// The configuration data `[cf1, cf4, cf6, cfx]` of a configuration.
pub fn confdata(arm: &Arm, q: &[f64; 6]) -> [i32; 4] {
    [
        quadrant(q[0]),
        quadrant(q[3]),
        quadrant(q[5]),
        arm.branch_of(q).index() as i32,
    ]
}

/// The name of the target of waypoint `i`.
pub fn target_name(i: usize, w: &Waypoint) -> String {
    let kind = if w.segment.motion() == Motion::Linear {
        'p'
    } else {
        'j'
    };
    format!("{kind}{i:03}_{}", w.pose.name())
}

fn num(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    // "-0.000" reads as 0 anyway; write it as 0 so equal values print equally.
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn list(xs: &[f64], decimals: usize) -> String {
    xs.iter()
        .map(|&x| num(x, decimals))
        .collect::<Vec<_>>()
        .join(",")
}

/// Decimals of the printed numbers: joints (deg), positions (mm), quaternions, times (s),
/// widths (mm).
pub const DECIMALS: (usize, usize, usize, usize, usize) = (4, 3, 8, 3, 2);

/// The RAPID module of a found plan in a cell, called `name` (see the module documentation).
/// Fails as [`trajectory`](super::trajectory) does, and on a name that is no RAPID identifier.
pub fn rapid(plan: &Plan, cell: &Cell, name: &str) -> Result<String, ExportError> {
    check_name(name)?;
    let t = super::trajectory(plan, cell)?;
    rapid_of(&t, plan, cell, name)
}

/// The RAPID module of a trajectory made from `plan` in `cell`.
pub fn rapid_of(
    t: &Trajectory,
    plan: &Plan,
    cell: &Cell,
    name: &str,
) -> Result<String, ExportError> {
    check_name(name)?;
    let arm = Arm::from_model(&cell.robot)?;
    let (dj, dp, dq, dt, dw) = DECIMALS;
    let g = &cell.gripper;
    let st = &t.settings;
    let mut s = String::new();
    let mut l = |line: String| {
        s.push_str(&line);
        s.push('\n');
    };
    l(format!("MODULE {name}"));
    for line in t.header_lines() {
        l(format!("    ! {line}"));
    }
    for line in [
        "",
        "Joints are the controller's axis angles in degrees (ROS-Industrial abb_irb140_support conventions).",
        "Robtargets are the TCP of tRegrasp in wobj0, in mm: the plan's world frame must be the robot's base frame.",
        "Every move ends in a stop point and takes the trajectory's time (\\T); the speed data apply if \\T is removed.",
        "",
        "The cell must provide the gripper procedures in a module loaded before this one:",
        "    PROC GripperOpen(num width_mm)   open to width_mm (pad to pad), return when the fingers stop",
        "    PROC GripperClose(num width_mm)  close on a part width_mm wide, return when it is held",
        "The controller refuses to load this module without them, before the arm moves.",
    ] {
        l(format!("    !{}{line}", if line.is_empty() { "" } else { " " }));
    }
    let v_ori = 30.0;
    l(format!(
        "    LOCAL CONST speeddata {SPEED_TRANSIT} := [500,{v_ori},5000,1000];"
    ));
    let v_lin = st.linear_speed * 1000.0;
    l(format!(
        "    LOCAL CONST speeddata {SPEED_LINEAR} := [{},{v_ori},{},1000];",
        num(v_lin, 1),
        num(v_lin, 1)
    ));
    l(format!(
        "    LOCAL CONST zonedata {ZONE} := [TRUE,0,0,0,0,0,0];"
    ));
    // tooldata: robhold, tframe (the TCP in the flange frame: along z, same axes), tload (mass,
    // centre of gravity in mm, axes of moment, inertias 0: a point mass).
    let cog = st.gripper_cog.map(|c| c * 1000.0);
    l(format!(
        "    LOCAL PERS tooldata {TOOL} := [TRUE,[[0,0,{}],[1,0,0,0]],[{},[{}],[1,0,0,0],0,0,0]];",
        num(g.tcp_offset * 1000.0, dp),
        num(st.gripper_mass, 3),
        list(&cog, dp)
    ));
    let flange_t_tcp = g.flange_t_tcp();
    let ext = "[9E9,9E9,9E9,9E9,9E9,9E9]";
    for (i, w) in t.waypoints.iter().enumerate() {
        if w.segment.motion() == Motion::Gripper {
            continue;
        }
        let n = target_name(i, w);
        if w.segment.motion() == Motion::Linear {
            let tcp = arm.fk(&w.joints) * flange_t_tcp;
            let p = tcp.translation.vector * 1000.0;
            // q and -q are one rotation: print the one whose first clearly non-zero component
            // (in the order w, x, y, z) is positive, so equal orientations print equally.
            let mut q = *tcp.rotation.quaternion();
            if [q.w, q.i, q.j, q.k]
                .into_iter()
                .find(|c| c.abs() > 1e-9)
                .is_some_and(|c| c < 0.0)
            {
                q = -q;
            }
            let cf = confdata(&arm, &w.joints);
            l(format!(
                "    LOCAL CONST robtarget {n} := [[{}],[{}],[{},{},{},{}],{ext}];",
                list(&[p.x, p.y, p.z], dp),
                list(&[q.w, q.i, q.j, q.k], dq),
                cf[0],
                cf[1],
                cf[2],
                cf[3]
            ));
        } else {
            l(format!(
                "    LOCAL CONST jointtarget {n} := [[{}],{ext}];",
                list(&w.joints.map(f64::to_degrees), dj)
            ));
        }
    }
    l(String::new());
    l("    PROC main()".to_string());
    l("        ConfJ \\On;".to_string());
    l("        ConfL \\On;".to_string());
    let mut step_seen = None;
    for (i, w) in t.waypoints.iter().enumerate() {
        if w.step != step_seen {
            step_seen = w.step;
            match w.step {
                Some(k) => {
                    let st = &plan.steps[k];
                    let what = match st.action {
                        Action::Pick => "pick",
                        Action::Place => "place",
                    };
                    let at = st
                        .placement
                        .map_or(String::new(), |p| format!(" (placement {p})"));
                    l(format!(
                        "        ! step {} of {}: {what} at {}{at}, grasp {}, jaw width {} mm",
                        k + 1,
                        plan.steps.len(),
                        st.support,
                        st.grasp,
                        num(st.jaw_width * 1000.0, dw)
                    ));
                }
                None => l("        ! back home".to_string()),
            }
        }
        let dur = if i == 0 {
            0.0
        } else {
            w.time - t.waypoints[i - 1].time
        };
        let n = target_name(i, w);
        let width = num(w.gripper_width * 1000.0, dw);
        let line = match w.segment {
            Segment::Home => format!("MoveAbsJ {n}\\NoEOffs, {SPEED_TRANSIT}, {ZONE}, {TOOL};"),
            Segment::Transit => format!(
                "MoveAbsJ {n}\\NoEOffs, {SPEED_TRANSIT}\\T:={}, {ZONE}, {TOOL};",
                num(dur, dt)
            ),
            Segment::Open => format!("GripperOpen {width};"),
            Segment::Close => format!("GripperClose {width};"),
            Segment::Approach
            | Segment::Lift
            | Segment::Lower
            | Segment::Retreat
            | Segment::Line => {
                format!(
                    "MoveL {n}, {SPEED_LINEAR}\\T:={}, {ZONE}, {TOOL}\\WObj:=wobj0;",
                    num(dur, dt)
                )
            }
        };
        l(format!("        {line}"));
    }
    l("    ENDPROC".to_string());
    l("ENDMODULE".to_string());
    Ok(s)
}
