//! The transit planner: a collision-free joint path between two configurations of a plan.

use super::bound::{lerp, SweepBound};
use super::rrt::{rrt_connect, shortcut, RrtParams};
use crate::cell::Cell;
use crate::kinematics::{closest_to, Arm};
use crate::math::Pose;
use crate::pick::{PickChecker, PickError, Scene, TransitBodies};
use crate::rng::SplitMix64;
use crate::shapes::Obb;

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
    /// The segments on the exit line of each end: the first `exits[0]` segments leave `from`,
    /// the last `exits[1]` arrive at `to`.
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

/// Plans transits in one cell. Immutable; `Send + Sync`.
#[derive(Clone, Debug)]
pub struct TransitPlanner {
    checker: PickChecker,
    cell: Cell,
    params: MotionParams,
}

impl TransitPlanner {
    /// The planner of a cell with the default parameters and the pick check's clearances.
    pub fn new(cell: &Cell) -> Result<TransitPlanner, PickError> {
        Ok(TransitPlanner {
            checker: PickChecker::new(cell)?,
            cell: cell.clone(),
            params: MotionParams::default(),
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
        let exits = [exit_a.len() - 1, exit_b.len() - 1];
        let join = |middle: Vec<[f64; 6]>| {
            let mut w = exit_a.clone();
            w.extend(middle.into_iter().skip(1));
            w.extend(exit_b.iter().rev().skip(1));
            w.dedup();
            w
        };
        let blocked = match run.segment(&a, &b, None, req.scene_middle) {
            Ok(()) => {
                return Ok(TransitPath {
                    kind: TransitKind::Straight,
                    waypoints: join(vec![a, b]),
                    exits,
                    checks: run.checks,
                })
            }
            Err(c) => c,
        };
        for h in self.params.via_heights {
            let (Some(va), Some(vb)) = (run.raised(&a, h), run.raised(&b, h)) else {
                continue;
            };
            let path = [a, va, vb, b];
            if path
                .windows(2)
                .all(|w| run.segment(&w[0], &w[1], None, req.scene_middle).is_ok())
            {
                return Ok(TransitPath {
                    kind: TransitKind::Via,
                    waypoints: join(path.to_vec()),
                    exits,
                    checks: run.checks,
                });
            }
        }
        let mut rng = SplitMix64::new(self.seed_of(&a, &b));
        let limits = self.checker.arm().limits().clone();
        let bound = run.bound;
        let metric = |x: &[f64; 6], y: &[f64; 6]| bound.sweep(x, y);
        let mut free =
            |x: &[f64; 6], y: &[f64; 6]| run.segment(x, y, None, req.scene_middle).is_ok();
        let found = rrt_connect(
            a,
            b,
            &limits.min,
            &limits.max,
            &self.params.rrt,
            &mut rng,
            &metric,
            &mut free,
        );
        match found {
            Some(p) => {
                let p = shortcut(p, self.params.rrt.shortcut_tries, &mut rng, &mut free);
                Ok(TransitPath {
                    kind: TransitKind::Sampled,
                    waypoints: join(p),
                    exits,
                    checks: run.checks,
                })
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

/// One transit being planned.
struct Run<'a> {
    planner: &'a TransitPlanner,
    req: &'a TransitRequest<'a>,
    bound: SweepBound,
    checks: u32,
}

impl Run<'_> {
    /// The bodies at one configuration, with the exit lines' exemptions.
    fn bodies(&self, width: f64, on_exit: Option<Exit>) -> TransitBodies<'_> {
        TransitBodies {
            jaw_width: width,
            held: self.req.held,
            resting: self.req.resting,
            skip_gripper_resting: on_exit == Some(Exit::Tool),
            skip_held_fixtures: on_exit == Some(Exit::Up),
        }
    }

    /// The first contact at `q` at either width, or `None`.
    fn contact(&mut self, q: &[f64; 6], on_exit: Option<Exit>, scene: &Scene) -> Option<String> {
        let c = &self.planner.checker;
        let [w0, w1] = self.req.widths;
        self.checks += 1;
        for w in if w0 == w1 { vec![w0] } else { vec![w0, w1] } {
            if let Some(hit) = c.transit_collision(scene, q, &self.bodies(w, on_exit), 0.0) {
                return Some(format!("{} vs {}", hit.part, hit.obstacle));
            }
        }
        None
    }

    /// Whether the straight segment `a`–`b` is free (ends included), sampled so that no point
    /// moves more than the resolution between samples; the first contact otherwise.
    fn segment(
        &mut self,
        a: &[f64; 6],
        b: &[f64; 6],
        on_exit: Option<Exit>,
        scene: &Scene,
    ) -> Result<(), String> {
        let n = self.bound.steps(a, b, self.planner.params.resolution);
        for j in 0..=n {
            let q = lerp(a, b, j as f64 / n as f64);
            if let Some(c) = self.contact(&q, on_exit, scene) {
                return Err(format!("{c} (sample {j} of {n})"));
            }
        }
        Ok(())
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

    /// `q` with its TCP raised by `h` in world z (same branch, nearest), if reachable.
    fn raised(&self, q: &[f64; 6], h: f64) -> Option<[f64; 6]> {
        let t = Pose::translation(0.0, 0.0, h) * self.tcp(q);
        self.ik_near(&t, q)
    }

    /// The exit line of an end: configurations from its own outwards, each consecutive pair a
    /// checked segment (with the exit's exemption), the last clear of everything.
    fn exit(&mut self, end: &TransitEnd, scene: &Scene) -> Result<Vec<[f64; 6]>, String> {
        let mut path = vec![end.q];
        if end.exit == Exit::None {
            return Ok(path);
        }
        let start = self.tcp(&end.q);
        let p = self.planner.params;
        let mut d = 0.0;
        loop {
            let q = *path.last().unwrap();
            if self.contact(&q, None, scene).is_none() {
                return Ok(path);
            }
            d += p.exit_step;
            if d > p.exit_max + 1e-12 {
                return Err(format!(
                    "still in contact {:.0} mm out: {}",
                    p.exit_max * 1e3,
                    self.contact(&q, None, scene).unwrap_or_default()
                ));
            }
            let t = match end.exit {
                Exit::Tool => start * Pose::translation(0.0, 0.0, -d),
                _ => Pose::translation(0.0, 0.0, d) * start,
            };
            let next = self.ik_near(&t, &q).ok_or("exit line unreachable")?;
            self.segment(&q, &next, Some(end.exit), scene)
                .map_err(|c| format!("exit line hits {c} {:.0} mm out", d * 1e3))?;
            path.push(next);
        }
    }
}
