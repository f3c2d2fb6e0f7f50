//! The transit planner: a collision-free joint path between two configurations of a plan.

use super::bound::{lerp, SweepBound};
use super::rrt::{rrt_connect, shortcut, RrtParams};
use crate::cell::Cell;
use crate::kinematics::{closest_to, Arm};
use crate::math::Pose;
use crate::pick::{PickChecker, PickError, Scene, TransitBodies};
use crate::rng::SplitMix64;
use crate::shapes::Obb;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// How a transit leaves (or reaches) one of its ends before the free joint-space part.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// Directly (the home configuration).
    None,
    /// Back along the tool's approach axis (TCP −z), from an approach pose with the hand empty,
    /// until the gripper clears the resting part's box.
    Tool,
    /// Up in world z, from a lift pose carrying the part, until the part's box clears the
    /// support's fixtures.
    Up,
}

/// One end of a transit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitEnd {
    /// The configuration, rad.
    pub q: [f64; 6],
    /// How the transit leaves it.
    pub exit: Exit,
}

/// How a transit was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TransitKind {
    /// The straight joint-space line (between the exit lines, if any).
    Straight,
    /// Through two raised via configurations.
    Via,
    /// Found by RRT-Connect and shortened.
    Sampled,
}

/// A found transit: joint waypoints from the first end to the second, each consecutive pair a
/// checked straight segment.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitPath {
    /// How it was found.
    pub kind: TransitKind,
    /// The waypoints, both ends included, rad.
    pub waypoints: Vec<[f64; 6]>,
    /// For each segment (`waypoints.len() - 1`), whether the robot moves it as a straight TCP
    /// line (checked at IK samples along the line), else as a straight joint-space line.
    pub linear: Vec<bool>,
    /// The segments on the exit line of each end (0 or 1): the first `exits[0]` segments leave
    /// `from`, the last `exits[1]` arrive at `to`.
    pub exits: [usize; 2],
    /// Configurations checked for collisions.
    pub checks: u32,
}

/// No transit was found: why, and how much was checked.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitFailure {
    /// Short and stable, e.g. `exit: unreachable` or `blocked: link3 vs pin`.
    pub reason: String,
    /// Configurations checked for collisions.
    pub checks: u32,
}

/// The transit planner's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionParams {
    /// No point of the robot, gripper or carried part moves more than this between two checked
    /// configurations, m.
    pub resolution: f64,
    /// The exit lines advance in steps of this, m.
    pub exit_step: f64,
    /// The longest exit line, m.
    pub exit_max: f64,
    /// Heights the via configurations are raised by (TCP, world z), tried in order, m.
    pub via_heights: [f64; 3],
    /// The sampled search.
    pub rrt: RrtParams,
    /// Seed of the sampled search (mixed with the ends, so each transit has its own stream).
    pub seed: u64,
}

impl Default for MotionParams {
    /// 5 mm resolution; exits in 1 cm steps up to 20 cm; vias 10, 20 and 30 cm up; RRT-Connect
    /// with 10 cm sweep steps, 3,000 iterations and 100 shortcut attempts.
    fn default() -> Self {
        MotionParams {
            resolution: 0.005,
            exit_step: 0.01,
            exit_max: 0.20,
            via_heights: [0.10, 0.20, 0.30],
            rrt: RrtParams {
                max_iterations: 3000,
                step: 0.10,
                shortcut_tries: 100,
            },
            seed: 0x7472_616e_7369_7473,
        }
    }
}

/// What one transit moves through: the scene, the widths the gripper may have on the way
/// (it changes width during the move, so both are checked at every sample) and the parts.
#[derive(Clone, Copy, Debug)]
pub struct TransitRequest<'a> {
    /// The first end.
    pub from: TransitEnd,
    /// The second end.
    pub to: TransitEnd,
    /// The static obstacles (table, cell obstacles, the support set's fixtures in their state)
    /// on the exit line of `from`, ...
    pub scene: &'a Scene,
    /// ... on the exit line of `to` (the same scene unless the station changes support while
    /// the robot carries the part between two station steps on different supports) ...
    pub scene_to: &'a Scene,
    /// ... and between the exit lines.
    pub scene_middle: &'a Scene,
    /// The jaw widths on the way, m (equal when the width does not change).
    pub widths: [f64; 2],
    /// The carried part's box in the TCP frame, or `None` for an empty hand.
    pub held: Option<&'a Obb>,
    /// The resting part's box in the world, or `None`.
    pub resting: Option<&'a Obb>,
}

/// The largest clearance a segment's walk uses for one step, m: pairs clear by more count as
/// this far (each is tested once at this margin beyond its clearance).
const CLEARANCE_CAP: f64 = 0.04;

/// The straight tool moves of one pick or place (`TransitPlanner::check_tool_moves`).
#[derive(Clone, Copy, Debug)]
pub struct ToolMoves<'a> {
    /// The obstacles of the step's pick check (the station's fixture in its state, or the
    /// support set's fixtures at a task pose).
    pub scene: &'a Scene,
    /// Joints at the grasp, approach and lift poses, rad.
    pub grasp: [f64; 6],
    /// See `grasp`.
    pub approach: [f64; 6],
    /// See `grasp`.
    pub lift: [f64; 6],
    /// The pre-grasp width the hand approaches at, m.
    pub open_width: f64,
    /// The jaw width on the part, m.
    pub jaw_width: f64,
    /// The part's box where it rests (world).
    pub resting: &'a Obb,
    /// The part's box in the TCP frame while held.
    pub held: &'a Obb,
}

impl<'a> TransitRequest<'a> {
    /// A move of the empty hand, at jaw width `width` (m), between two configurations, with no
    /// part in the cell and no exit lines, in one scene.
    pub fn free(from: [f64; 6], to: [f64; 6], scene: &'a Scene, width: f64) -> TransitRequest<'a> {
        TransitRequest {
            from: TransitEnd {
                q: from,
                exit: Exit::None,
            },
            to: TransitEnd {
                q: to,
                exit: Exit::None,
            },
            scene,
            scene_to: scene,
            scene_middle: scene,
            widths: [width, width],
            held: None,
            resting: None,
        }
    }
}

/// Plans transits in one cell. Immutable; `Send + Sync`.
#[derive(Clone, Debug)]
pub struct TransitPlanner {
    checker: PickChecker,
    cell: Cell,
    params: MotionParams,
    /// Transits already planned, by their request's bits (`TransitPlanner::plan_cached`).
    cache: Arc<Mutex<TransitCache>>,
    hits: Arc<AtomicU64>,
}

/// Planned transits by their request's bits.
type TransitCache = HashMap<Vec<u64>, Result<TransitPath, TransitFailure>>;

/// The most transits the cache holds before it is emptied.
const CACHE_CAPACITY: usize = 20_000;

impl TransitPlanner {
    /// The planner of a cell with the default parameters and the pick check's clearances.
    pub fn new(cell: &Cell) -> Result<TransitPlanner, PickError> {
        Ok(TransitPlanner {
            checker: PickChecker::new(cell)?,
            cell: cell.clone(),
            params: MotionParams::default(),
            cache: Arc::default(),
            hits: Arc::default(),
        })
    }

    /// The same planner with other parameters.
    pub fn with_params(mut self, params: MotionParams) -> TransitPlanner {
        self.params = params;
        self
    }

    /// The parameters.
    pub fn params(&self) -> &MotionParams {
        &self.params
    }

    /// [`TransitPlanner::plan`], remembered: a request with the same bits (ends, widths, part
    /// boxes, and `scene_key`, which must name the scenes) gets the answer planned the first time.
    /// Planning is deterministic (the sampled search is seeded from the ends), so a remembered
    /// answer is the one planning again would give, and plans do not depend on what was asked
    /// before. The cache holds at most 20,000 transits and is emptied when full.
    pub fn plan_cached(
        &self,
        req: &TransitRequest,
        scene_key: &[u64],
    ) -> Result<TransitPath, TransitFailure> {
        let key = request_key(req, scene_key);
        if let Some(hit) = self.cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
            self.hits.fetch_add(1, Ordering::Relaxed);
            return hit;
        }
        let answer = self.plan(req);
        if let Ok(mut c) = self.cache.lock() {
            if c.len() >= CACHE_CAPACITY {
                c.clear();
            }
            c.insert(key, answer.clone());
        }
        answer
    }

    /// Checks the straight tool moves of one step (`moves`): the approach line, back along the
    /// tool axis from the grasp to the approach pose with the hand open, and the lift line, up
    /// from the grasp to the lift pose with the hand closed on the part; each at IK samples every
    /// `exit_step` joined by walked joint segments, as a transit's lines. On the approach line
    /// the gripper is not tested against the resting part's box (the grasp stage checked the
    /// open hand along that line against the mesh); on the lift line the carried part is not
    /// tested against the table and the support it leaves. Each line must end at the step's own
    /// configuration. Returns the configurations checked.
    pub fn check_tool_moves(&self, moves: &ToolMoves) -> Result<u32, TransitFailure> {
        let grasp = TransitEnd {
            q: moves.grasp,
            exit: Exit::None,
        };
        let lines = [
            (
                "approach",
                Exit::Tool,
                self.cell.approach_distance,
                Exempt::GripperResting,
                moves.open_width,
                None,
                Some(moves.resting),
                moves.approach,
            ),
            (
                "lift",
                Exit::Up,
                self.cell.lift_height,
                Exempt::HeldSupportTable,
                moves.jaw_width,
                Some(moves.held),
                None,
                moves.lift,
            ),
        ];
        let mut checks = 0;
        for (name, dir, length, exempt, width, held, resting, end) in lines {
            let req = TransitRequest {
                from: grasp,
                to: grasp,
                scene: moves.scene,
                scene_to: moves.scene,
                scene_middle: moves.scene,
                widths: [width, width],
                held,
                resting,
            };
            let mut run = Run {
                planner: self,
                req: &req,
                bound: SweepBound::new(&self.cell, held),
                checks: 0,
            };
            let line = run.line(&moves.grasp, dir, length, (exempt, false), moves.scene);
            checks += run.checks;
            let fail = |reason: String| TransitFailure { reason, checks };
            let line = line.map_err(|e| fail(format!("{name} {e}")))?;
            let last = line.last().unwrap();
            if (0..6).any(|i| (last[i] - end[i]).abs() > 1e-6) {
                return Err(fail(format!(
                    "the {name} line ends at another configuration than the step's"
                )));
            }
        }
        Ok(checks)
    }

    /// The transits answered from the cache so far.
    pub fn cache_hits(&self) -> u64 {
        self.hits.load(Ordering::Relaxed)
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        self.checker.arm()
    }

    /// A collision-free path for `req`: the exit lines of both ends, then the straight joint
    /// line between their outer ends, else through raised vias, else a sampled path.
    pub fn plan(&self, req: &TransitRequest) -> Result<TransitPath, TransitFailure> {
        let mut run = Run {
            planner: self,
            req,
            bound: SweepBound::new(&self.cell, req.held),
            checks: 0,
        };
        let fail = |reason: String, checks| TransitFailure { reason, checks };
        let exit_a = match run.exit(&req.from, req.scene) {
            Ok(p) => p,
            Err(r) => return Err(fail(format!("leaving: {r}"), run.checks)),
        };
        let exit_b = match run.exit(&req.to, req.scene_to) {
            Ok(p) => p,
            Err(r) => return Err(fail(format!("arriving: {r}"), run.checks)),
        };
        let (a, b) = (*exit_a.last().unwrap(), *exit_b.last().unwrap());
        let exits = [(exit_a.len() > 1) as usize, (exit_b.len() > 1) as usize];
        // The path: the exit line from `from` (one straight TCP move), the middle, the exit line
        // into `to`.
        let join = |middle: Poly| {
            let mut p = Poly::at(req.from.q);
            p.linear_to(a);
            p.append(middle);
            p.linear_to(req.to.q);
            p
        };
        let done = |kind, p: Poly, checks| TransitPath {
            kind,
            waypoints: p.points,
            linear: p.linear,
            exits,
            checks,
        };
        let blocked = match run.segment(&a, &b, Exempt::None, req.scene_middle) {
            Ok(()) => {
                let mut m = Poly::at(a);
                m.joint_to(b);
                return Ok(done(TransitKind::Straight, join(m), run.checks));
            }
            Err(c) => c,
        };
        // Vias: both ends moved on along their exit directions (back along the tool axis from an
        // approach, up from a lift or home), then both raised in world z, each on a straight TCP
        // line, joined by a straight joint line.
        // Vias, in three passes over the heights: both ends moved on along their exit
        // directions (back along the tool axis from an approach, up from a lift or home); both
        // raised in world z; both moved back along the tool axis and then raised (approach
        // ends; the others raised twice as far). Each move a straight TCP line, the two vias
        // joined by a joint line.
        let has_tool = req.from.exit == Exit::Tool || req.to.exit == Exit::Tool;
        for pass in [Pass::Along, Pass::Raise, Pass::Both] {
            if pass != Pass::Along && !has_tool {
                continue; // the same vias as the first pass
            }
            for h in self.params.via_heights {
                let Some(up_a) = run.via(&a, req.from.exit, pass, h, req.scene_middle) else {
                    continue;
                };
                let Some(up_b) = run.via(&b, req.to.exit, pass, h, req.scene_middle) else {
                    continue;
                };
                let (va, vb) = (*up_a.last().unwrap(), *up_b.last().unwrap());
                if run
                    .segment(&va, &vb, Exempt::None, req.scene_middle)
                    .is_ok()
                {
                    let mut m = Poly::at(a);
                    for q in &up_a[1..] {
                        m.linear_to(*q);
                    }
                    for q in up_b.iter().rev() {
                        m.linear_to(*q);
                    }
                    // The joint segment is the one from `va` to `vb`.
                    let k = up_a.len() - 1;
                    m.linear[k] = false;
                    return Ok(done(TransitKind::Via, join(m), run.checks));
                }
            }
        }
        let mut rng = SplitMix64::new(self.seed_of(&a, &b));
        let limits = self.checker.arm().limits().clone();
        let bound = run.bound;
        let metric = |x: &[f64; 6], y: &[f64; 6]| bound.sweep(x, y);
        let mut free =
            |x: &[f64; 6], y: &[f64; 6]| run.segment(x, y, Exempt::None, req.scene_middle).is_ok();
        let found = rrt_connect(
            a,
            b,
            [&limits.min, &limits.max],
            &self.params.rrt,
            &mut rng,
            &metric,
            &mut free,
        );
        match found {
            Some(p) => {
                let p = shortcut(p, self.params.rrt.shortcut_tries, &mut rng, &mut free);
                let mut m = Poly::at(a);
                for q in p.into_iter().skip(1) {
                    m.joint_to(q);
                }
                Ok(done(TransitKind::Sampled, join(m), run.checks))
            }
            None => Err(fail(
                format!(
                    "blocked: straight line hits {blocked}; no via, no sampled path in {} iterations",
                    self.params.rrt.max_iterations
                ),
                run.checks,
            )),
        }
    }

    /// The seed of one transit's sampled search: the planner's seed mixed with the ends' bits.
    fn seed_of(&self, a: &[f64; 6], b: &[f64; 6]) -> u64 {
        let mut s = SplitMix64::new(self.params.seed);
        let mut h = s.next_u64();
        for v in a.iter().chain(b) {
            h = (h ^ v.to_bits()).wrapping_mul(0x100_0000_01b3);
        }
        h
    }
}

/// A path being assembled: waypoints, and for each segment whether it is a straight TCP line
/// (else a straight joint line). Zero-length segments are left out.
struct Poly {
    points: Vec<[f64; 6]>,
    linear: Vec<bool>,
}

impl Poly {
    fn at(q: [f64; 6]) -> Poly {
        Poly {
            points: vec![q],
            linear: Vec::new(),
        }
    }

    fn push(&mut self, q: [f64; 6], linear: bool) {
        if self.points.last() != Some(&q) {
            self.points.push(q);
            self.linear.push(linear);
        }
    }

    fn joint_to(&mut self, q: [f64; 6]) {
        self.push(q, false);
    }

    fn linear_to(&mut self, q: [f64; 6]) {
        self.push(q, true);
    }

    fn append(&mut self, other: Poly) {
        let start = other.points[0];
        self.push(start, true);
        for (q, l) in other.points.into_iter().skip(1).zip(other.linear) {
            self.push(q, l);
        }
    }
}

/// The bits of a request that decide its answer (with the caller's scene key).
fn request_key(req: &TransitRequest, scene_key: &[u64]) -> Vec<u64> {
    let mut k: Vec<u64> = scene_key.to_vec();
    let exit = |e: Exit| match e {
        Exit::None => 0,
        Exit::Tool => 1,
        Exit::Up => 2,
    };
    for end in [&req.from, &req.to] {
        k.extend(end.q.iter().map(|v| v.to_bits()));
        k.push(exit(end.exit));
    }
    k.extend(req.widths.iter().map(|v| v.to_bits()));
    for b in [req.held, req.resting] {
        match b {
            None => k.push(0),
            Some(b) => {
                k.push(1);
                let t = b.pose.translation.vector;
                let q = b.pose.rotation.coords;
                k.extend(
                    t.iter()
                        .chain(q.iter())
                        .chain(b.half.iter())
                        .map(|v| v.to_bits()),
                );
            }
        }
    }
    k
}

/// The pair a checked segment leaves out (see `TransitBodies`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Exempt {
    /// Nothing: every pair is tested.
    None,
    /// The gripper against the resting part (an approach line).
    GripperResting,
    /// The carried part against the support's fixtures (a lift's exit line).
    HeldSupport,
    /// The carried part against the fixtures and the table (the lift from the grasp, where the
    /// part leaves the table).
    HeldSupportTable,
}

/// How a via moves an end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pass {
    Along,
    Raise,
    Both,
}

/// One transit being planned.
struct Run<'a> {
    planner: &'a TransitPlanner,
    req: &'a TransitRequest<'a>,
    bound: SweepBound,
    checks: u32,
}

impl Run<'_> {
    /// The bodies at one configuration, with the exit lines' exemptions.
    fn bodies(&self, width: f64, exempt: Exempt) -> TransitBodies<'_> {
        TransitBodies {
            jaw_width: width,
            held: self.req.held,
            resting: self.req.resting,
            skip_gripper_resting: exempt == Exempt::GripperResting,
            skip_held_fixtures: matches!(exempt, Exempt::HeldSupport | Exempt::HeldSupportTable),
            skip_held_table: exempt == Exempt::HeldSupportTable,
        }
    }

    /// The clearance at `q` at either width (capped at `cap`), or the first contact.
    fn clearance(
        &mut self,
        q: &[f64; 6],
        exempt: Exempt,
        scene: &Scene,
        cap: f64,
    ) -> Result<f64, String> {
        let c = &self.planner.checker;
        let [w0, w1] = self.req.widths;
        self.checks += 1;
        let mut least = cap;
        // The second width only when the gripper changes width on the way (no allocation: this
        // runs at every checked configuration).
        let widths = if w0 == w1 { &[w0][..] } else { &[w0, w1][..] };
        for &w in widths {
            match c.transit_clearance(scene, q, &self.bodies(w, exempt), cap) {
                Ok(d) => least = least.min(d),
                Err(hit) => return Err(format!("{} vs {}", hit.part, hit.obstacle)),
            }
        }
        Ok(least)
    }

    /// The first contact at `q` at either width, or `None`.
    fn contact(&mut self, q: &[f64; 6], exempt: Exempt, scene: &Scene) -> Option<String> {
        self.clearance(q, exempt, scene, 0.0).err()
    }

    /// Whether the straight segment `a`–`b` is free (ends included); the first contact
    /// otherwise. Walked from `a`: each step moves no point farther than the clearance measured
    /// at the configuration it leaves, or than the resolution where that is smaller.
    fn segment(
        &mut self,
        a: &[f64; 6],
        b: &[f64; 6],
        exempt: Exempt,
        scene: &Scene,
    ) -> Result<(), String> {
        let res = self.planner.params.resolution;
        let sweep = self.bound.sweep(a, b);
        let mut s = 0.0;
        loop {
            let q = lerp(a, b, s);
            let d = self
                .clearance(&q, exempt, scene, CLEARANCE_CAP)
                .map_err(|c| format!("{c} at {:.0} % of the segment", s * 100.0))?;
            if s >= 1.0 {
                return Ok(());
            }
            let step = if sweep > 0.0 { d.max(res) / sweep } else { 1.0 };
            s = (s + step).min(1.0);
        }
    }

    /// The TCP of `q`.
    fn tcp(&self, q: &[f64; 6]) -> Pose {
        self.planner.checker.arm().fk(q) * self.planner.cell.gripper.flange_t_tcp()
    }

    /// The in-limit IK solution of a TCP pose on `q`'s branch nearest `q`.
    fn ik_near(&self, tcp: &Pose, q: &[f64; 6]) -> Option<[f64; 6]> {
        let arm = self.planner.checker.arm();
        let flange = tcp * self.planner.cell.gripper.flange_t_tcp().inverse();
        let sols = arm.ik(&flange);
        closest_to(sols.in_branch(arm.branch_of(q)), q).map(|s| s.joints)
    }

    /// A straight TCP line from `q`: back along the tool axis (`Exit::Tool`) or up in world z
    /// (otherwise), in steps of `exit_step`, each a checked segment with the exemption
    /// `exempt`. With `until_clear`, it stops at the first configuration clear of everything;
    /// else it runs `length`. The configurations from `q` on.
    fn line(
        &mut self,
        q: &[f64; 6],
        dir: Exit,
        length: f64,
        (exempt, until_clear): (Exempt, bool),
        scene: &Scene,
    ) -> Result<Vec<[f64; 6]>, String> {
        let start = self.tcp(q);
        let step = self.planner.params.exit_step;
        let mut path = vec![*q];
        let mut d = 0.0;
        loop {
            let q = *path.last().unwrap();
            if until_clear && self.contact(&q, Exempt::None, scene).is_none() {
                return Ok(path);
            }
            if d >= length - 1e-12 {
                return match until_clear {
                    true => Err(format!(
                        "still in contact {:.0} mm out: {}",
                        length * 1e3,
                        self.contact(&q, Exempt::None, scene).unwrap_or_default()
                    )),
                    false => Ok(path),
                };
            }
            d = (d + step).min(length);
            let t = match dir {
                Exit::Tool => start * Pose::translation(0.0, 0.0, -d),
                _ => Pose::translation(0.0, 0.0, d) * start,
            };
            let next = self
                .ik_near(&t, &q)
                .ok_or_else(|| format!("line leaves the reach {:.0} mm out", d * 1e3))?;
            self.segment(&q, &next, exempt, scene)
                .map_err(|c| format!("line hits {c} {:.0} mm out", d * 1e3))?;
            path.push(next);
        }
    }

    /// The via of an end for one pass and height: the ends of its straight TCP lines from `q`
    /// (`q` first), each line checked; `None` when a line is blocked or leaves the reach.
    fn via(
        &mut self,
        q: &[f64; 6],
        exit: Exit,
        pass: Pass,
        h: f64,
        scene: &Scene,
    ) -> Option<Vec<[f64; 6]>> {
        let moves: &[(Exit, f64)] = match (pass, exit) {
            (Pass::Along, Exit::Tool) => &[(Exit::Tool, 1.0)],
            (Pass::Both, Exit::Tool) => &[(Exit::Tool, 1.0), (Exit::Up, 1.0)],
            (Pass::Both, _) => &[(Exit::Up, 2.0)],
            _ => &[(Exit::Up, 1.0)],
        };
        let mut out = vec![*q];
        for &(dir, f) in moves {
            let from = *out.last().unwrap();
            let line = self
                .line(&from, dir, h * f, (Exempt::None, false), scene)
                .ok()?;
            out.push(*line.last().unwrap());
        }
        Some(out)
    }

    /// The exit line of an end: configurations from its own outwards, each consecutive pair a
    /// checked segment (with the exit's exemption), the last clear of everything.
    fn exit(&mut self, end: &TransitEnd, scene: &Scene) -> Result<Vec<[f64; 6]>, String> {
        if end.exit == Exit::None {
            return Ok(vec![end.q]);
        }
        let max = self.planner.params.exit_max;
        let exempt = match end.exit {
            Exit::Tool => Exempt::GripperResting,
            _ => Exempt::HeldSupport,
        };
        self.line(&end.q, end.exit, max, (exempt, true), scene)
            .map_err(|e| format!("exit {e}"))
    }
}
