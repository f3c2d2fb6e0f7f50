//! The robot grasps usable at each placement: the robot's gripper, closed on the part at the
//! grasp's jaw width and open to its pre-grasp width along the approach (from the grasp pose back by
//! `cell.approach_distance` along its approach axis), must hit neither the table nor the support.
//!
//! The support is the placement's: nothing more for the plane; the pin's cylinder; the fixed
//! gripper's boxes (closed to its own grasp's jaw width) and its mount, and the robot's pads must
//! keep `pad_clearance` from the fixed gripper's pads. The part itself is not tested: the grasp
//! stage made every grasp clear of it. Plane and pin placements are tested at their canonical
//! yaw; the table and the pin are symmetric about the station's z axis, so any yaw gives the same.
//! The cell's obstacles are not symmetric: they are tested here only at gripper placements, which
//! have the one yaw (0) the reach stage samples; at the plane and pin placements the reach stage
//! tests them at every yaw sample (its scene holds them), which keeps this stage's answer a
//! superset of what reach can use.
//!
//! Speed: every exact test (the z-row table test, the axis-aligned bounds, `obb_cylinder`,
//! `obb_obb`) sits behind a filter that answers only where it is certain of the exact test's
//! answer ([`super::separation`]): a ball holding the hand for the table, and for the supports the
//! separating axis test between boxes that are axis-aligned in the robot's TCP frame and in the
//! support's frames, on one rotation per pair of frames. So the pairs and their counts are the
//! exact tests' own; only pairs within 1e-9 m of touching (or on near-parallel edges) need them.

use super::collide::{aabb_overlap, obb_aabb, MARGIN};
use super::gripper::{mount_box, station_obstacles, station_t_fixed_tcp};
use super::separation::{classify, Aab, Frame, Verdict, SLACK};
use super::{check_grasp, GraspRef, Origin, Placement, PlacementError, PlacementParams, Support};
use rayon::prelude::*;
use regrasp_query::cell::Cell;
use regrasp_query::collide::{obb_cylinder::obb_cylinder, obb_obb};
use regrasp_query::math::{Matrix3, Point3, Pose, Real, Vector3};
use regrasp_query::shapes::{Obb, VerticalCylinder};

/// One usable (placement, grasp) pair: indices into the slices given to [`usable_grasps`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Usable {
    /// Index of the placement.
    pub placement: u32,
    /// The robot grasp's id (its [`GraspRef::id`](super::GraspRef), not its index in the
    /// slice checked: a caller may check a subset of the grasps).
    pub grasp: u32,
}

/// Counts of the usable-grasp check.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct UsableStats {
    /// (placement, grasp) pairs checked.
    pub pairs: u64,
    /// The gripper comes within `grasp_table_clearance` of the table.
    pub rejected_table: u64,
    /// The gripper hits the pin, or the fixed gripper or its mount.
    pub rejected_support: u64,
    /// The robot's pads come within `pad_clearance` of the fixed gripper's pads.
    pub rejected_pads: u64,
    /// The gripper hits a cell obstacle (tested at gripper placements only).
    pub rejected_obstacle: u64,
    /// Usable pairs.
    pub usable: u64,
}

/// Boxes axis-aligned in one frame, each with its index in the check (the hand's 0..10; the
/// fixed gripper's 0..5 and the mount's 5; a pad's or an obstacle's index), and their bounds.
struct Group {
    boxes: Vec<(usize, Aab)>,
    bounds: Aab,
}

/// The most boxes in a [`Group`] (the hand's ten).
const GROUP_MAX: usize = 10;

impl Group {
    fn new(boxes: Vec<(usize, Aab)>) -> Group {
        assert!(!boxes.is_empty() && boxes.len() <= GROUP_MAX);
        let bounds = boxes[1..].iter().fold(boxes[0].1, |u, (_, b)| u.union(b));
        Group { boxes, bounds }
    }
}

/// A box of `Gripper::boxes` (axis-aligned in the TCP frame, by construction) as an [`Aab`].
fn tcp_aab(b: &Obb) -> Aab {
    debug_assert!(b.pose.rotation == regrasp_query::math::Quat::identity());
    Aab {
        centre: b.pose.translation.vector,
        half: b.half,
    }
}

/// The robot gripper of one grasp in the object frame: the closed boxes (base, fingers, pads),
/// then the open boxes swept along the approach; with each box's axes as a matrix, so that the
/// table test needs no quaternion arithmetic. For the filters: the same boxes in the TCP frame,
/// the closed pads grown by the pad clearance, and a ball (object frame) holding every box.
struct Hand {
    boxes: [Obb; 10],
    axes: [Matrix3; 10],
    object_t_tcp: Frame,
    all: Group,
    pads: Group,
    ball: (Vector3, Real),
}

/// The gripper's boxes open to its pre-grasp width for jaw width `w`, swept back by `d` along the
/// approach axis (TCP -z): each box is axis-aligned in the TCP frame, so the sweep is the box
/// lengthened towards -z.
pub(crate) fn swept_open_boxes(cell: &Cell, w: Real) -> [Obb; 5] {
    let d = cell.approach_distance;
    cell.gripper.boxes(cell.gripper.open_width(w)).map(|b| {
        let mut s = b;
        s.half.z += d / 2.0;
        s.pose.translation.vector.z -= d / 2.0;
        s
    })
}

fn hand(cell: &Cell, g: &GraspRef, pad_clearance: Real) -> Hand {
    let closed = cell.gripper.boxes(g.jaw_width);
    let open = swept_open_boxes(cell, g.jaw_width);
    let local: [Obb; 10] = std::array::from_fn(|i| if i < 5 { closed[i] } else { open[i - 5] });
    let boxes = local.map(|b| b.transformed(&g.object_t_tcp));
    let axes = boxes.map(|b| *b.pose.rotation.to_rotation_matrix().matrix());
    let all = Group::new(local.iter().map(tcp_aab).enumerate().collect());
    let grown = |i: usize| (i, tcp_aab(&local[i]).grown(pad_clearance.max(0.0)));
    let pads = Group::new(vec![grown(3), grown(4)]);
    let object_t_tcp = Frame::of(&g.object_t_tcp);
    let ball = (
        object_t_tcp.apply(&all.bounds.centre),
        all.bounds.half.norm(),
    );
    Hand {
        boxes,
        axes,
        object_t_tcp,
        all,
        pads,
        ball,
    }
}

/// What a placement's support is made of, in the station frame.
enum Obstacle {
    None,
    Pin(Box<Pin>),
    Gripper(Box<Fixed>),
}

/// The pin: its radius and height, its bounds, and for the filter its bounds grown by the exact
/// tests' rounding margin (station frame; they hold the cylinder grown by that margin, which is
/// what `obb_cylinder` tests).
struct Pin {
    radius: Real,
    height: Real,
    bounds: (Point3, Point3),
    grown: Group,
}

/// The fixed gripper closed at a placement's jaw width, and its mount: each box with its bounds,
/// the bounds of all, and the two pads; the cell's obstacles with their bounds (station frame).
/// For the filters: the gripper's five boxes and its two pads in its TCP frame, the mount and
/// each obstacle in its own frame, each frame as seen from the object frame.
struct Fixed {
    boxes: Vec<(Obb, (Point3, Point3))>,
    bounds: (Point3, Point3),
    pads: [Obb; 2],
    obstacles: Vec<(Obb, (Point3, Point3))>,
    gripper: (Frame, Group),
    fixed_pads: Group,
    mount: (Frame, Group),
    obstacle_groups: Vec<(Frame, Group)>,
}

/// A box in its own frame, that frame seen from the object frame (`object_t_station` given as
/// `station_t_object`), as a one-box group with index `id`.
fn own_frame(b: &Obb, station_t_object: &Pose, id: usize) -> (Frame, Group) {
    let frame = Frame::of(&(b.pose.inverse() * station_t_object));
    let aab = Aab {
        centre: Vector3::zeros(),
        half: b.half,
    };
    (frame, Group::new(vec![(id, aab)]))
}

fn fixed(cell: &Cell, station_t_object: &Pose, jaw_width: Real) -> Fixed {
    let tcp = station_t_fixed_tcp(cell);
    let local = cell.gripper.boxes(jaw_width);
    let mut boxes: Vec<Obb> = local.iter().map(|b| b.transformed(&tcp)).collect();
    let pads = [boxes[3], boxes[4]];
    let mount = mount_box(cell);
    boxes.push(mount);
    let boxes: Vec<(Obb, (Point3, Point3))> = boxes.iter().map(|b| (*b, obb_aabb(b))).collect();
    let mut bounds = boxes[0].1;
    for (_, (lo, hi)) in &boxes[1..] {
        bounds = (bounds.0.inf(lo), bounds.1.sup(hi));
    }
    let obstacles: Vec<(Obb, (Point3, Point3))> = station_obstacles(cell)
        .into_iter()
        .map(|b| (b, obb_aabb(&b)))
        .collect();
    let gripper_frame = Frame::of(&(tcp.inverse() * station_t_object));
    Fixed {
        gripper: (
            gripper_frame,
            Group::new(local.iter().map(tcp_aab).enumerate().collect()),
        ),
        fixed_pads: Group::new(vec![(0, tcp_aab(&local[3])), (1, tcp_aab(&local[4]))]),
        mount: own_frame(&mount, station_t_object, boxes.len() - 1),
        obstacle_groups: obstacles
            .iter()
            .enumerate()
            .map(|(o, (b, _))| own_frame(b, station_t_object, o))
            .collect(),
        boxes,
        bounds,
        pads,
        obstacles,
    }
}

fn obstacle(cell: &Cell, p: &Placement) -> Obstacle {
    match (p.support, &p.origin) {
        (Support::Pin, _) => {
            let (r, h) = (cell.station.pin.radius, cell.station.pin.height);
            let grown = Aab {
                centre: Vector3::new(0.0, 0.0, h / 2.0),
                half: Vector3::new(r, r, h / 2.0).add_scalar(MARGIN),
            };
            Obstacle::Pin(Box::new(Pin {
                radius: r,
                height: h,
                bounds: (Point3::new(-r, -r, 0.0), Point3::new(r, r, h)),
                grown: Group::new(vec![(0, grown)]),
            }))
        }
        (Support::Gripper, Origin::Grasp { jaw_width, .. }) => {
            Obstacle::Gripper(Box::new(fixed(cell, &p.station_t_object, *jaw_width)))
        }
        _ => Obstacle::None,
    }
}

/// Why a pair is rejected, or `None` when the grasp is usable.
#[derive(Clone, Copy, PartialEq)]
enum Reject {
    Table,
    Support,
    Pads,
    Obstacle,
}

/// A placement's pose, also as a matrix and as a [`Frame`].
struct Place {
    pose: Pose,
    r: Matrix3,
    frame: Frame,
}

/// The exact tests' inputs for one pair: each hand box posed in the station frame and its
/// bounds, computed when first needed (the same arithmetic as when every pair computed them).
struct Exact<'a> {
    hand: &'a Hand,
    place: &'a Place,
    bounds: [Option<(Point3, Point3)>; 10],
    posed: [Option<Obb>; 10],
}

impl<'a> Exact<'a> {
    fn new(hand: &'a Hand, place: &'a Place) -> Exact<'a> {
        Exact {
            hand,
            place,
            bounds: [None; 10],
            posed: [None; 10],
        }
    }

    /// Box `i`'s bounds from the matrices.
    fn bounds(&mut self, i: usize) -> (Point3, Point3) {
        let (hand, place) = (self.hand, self.place);
        *self.bounds[i].get_or_insert_with(|| {
            let b = &hand.boxes[i];
            let c = place.r * b.pose.translation.vector + place.pose.translation.vector;
            let m = place.r * hand.axes[i];
            let e = Vector3::from_fn(|r, _| (0..3).map(|k| (m[(r, k)] * b.half[k]).abs()).sum());
            (Point3::from(c - e), Point3::from(c + e))
        })
    }

    /// Box `i` posed, for the exact tests.
    fn posed(&mut self, i: usize) -> Obb {
        let (hand, place) = (self.hand, self.place);
        *self.posed[i].get_or_insert_with(|| hand.boxes[i].transformed(&place.pose))
    }
}

/// Whether `hit(i, k)` holds for a box `i` of `a` (axis-aligned in frame A) and a box `k` of `b`
/// (axis-aligned in frame B) that the separating axis test does not certainly separate
/// ([`classify`], after the bounds of all of `a` at once); `b_t_a` is the pose of frame A in
/// frame B. With `overlap`, `hit` is the exact box test (or implied by it), and a pair that
/// certainly overlaps is a hit without calling it. Stops at the first hit.
fn any_near(
    a: &Group,
    b: &Group,
    b_t_a: &Frame,
    overlap: bool,
    mut hit: impl FnMut(usize, usize) -> bool,
) -> bool {
    let a_in_b = a.bounds.moved(b_t_a);
    if a_in_b.apart(&b.bounds) {
        return false;
    }
    let mut moved: [Option<Aab>; GROUP_MAX] = [None; GROUP_MAX];
    for &(k, bk) in &b.boxes {
        if a_in_b.apart(&bk) {
            continue;
        }
        let back = bk.moved_back(b_t_a);
        if a.bounds.apart(&back) {
            continue;
        }
        for (n, &(i, ai)) in a.boxes.iter().enumerate() {
            let m = *moved[n].get_or_insert_with(|| ai.moved(b_t_a));
            let certain = match classify(&ai, &m, &bk, &back, b_t_a) {
                Verdict::Separated => continue,
                Verdict::Overlapping => overlap,
                Verdict::Undecided => false,
            };
            if certain || hit(i, k) {
                return true;
            }
        }
    }
    false
}

/// Whether a box of the hand comes within the clearance of the table, from the z row alone (the
/// same support-point test as `HalfSpace::intersects_obb`); not when the hand's ball clears it.
fn hits_table(hand: &Hand, place: &Place, p: &PlacementParams) -> bool {
    let clearance = p.grasp_table_clearance.max(0.0);
    let rz = place.r.row(2);
    let tz = place.pose.translation.vector.z;
    let (centre, radius) = hand.ball;
    if rz.dot(&centre.transpose()) + tz - radius > clearance + SLACK {
        return false;
    }
    hand.boxes.iter().zip(&hand.axes).any(|(b, axes)| {
        let z = rz.dot(&b.pose.translation.vector.transpose()) + tz;
        let reach: Real = (0..3)
            .map(|i| b.half[i] * rz.dot(&axes.column(i).transpose()).abs())
            .sum();
        z - reach <= clearance
    })
}

/// Whether a box of the hand touches the pin: its bounds meet the pin's and `obb_cylinder` says
/// so.
fn hits_pin(hand: &Hand, place: &Place, pin: &Pin, ex: &mut Exact) -> bool {
    let cylinder = VerticalCylinder {
        centre: [0.0, 0.0],
        bottom: 0.0,
        top: pin.height,
        radius: pin.radius,
    };
    let station_t_tcp = place.frame.then(&hand.object_t_tcp);
    // Not `overlap`: the grown bounds hold the cylinder, they are not it.
    any_near(&hand.all, &pin.grown, &station_t_tcp, false, |i, _| {
        aabb_overlap(&ex.bounds(i), &pin.bounds) && obb_cylinder(&ex.posed(i), &cylinder, MARGIN)
    })
}

/// Why the hand cannot be used at a gripper placement, if it cannot: it hits the fixed gripper
/// or its mount; its closed pads come within the pad clearance of the fixed pads; it hits a cell
/// obstacle (each as the exact tests say, in this order of precedence).
fn gripper_reject(hand: &Hand, g: &Fixed, p: &PlacementParams, ex: &mut Exact) -> Option<Reject> {
    let support = |ex: &mut Exact, i: usize, k: usize| {
        let bb = ex.bounds(i);
        let (f, fb) = &g.boxes[k];
        aabb_overlap(&bb, &g.bounds)
            && aabb_overlap(&bb, fb)
            && obb_obb::intersects(&ex.posed(i), f, 0.0)
    };
    let fixed_t_tcp = g.gripper.0.then(&hand.object_t_tcp);
    let mount_t_tcp = g.mount.0.then(&hand.object_t_tcp);
    if any_near(&hand.all, &g.gripper.1, &fixed_t_tcp, true, |i, k| {
        support(ex, i, k)
    }) || any_near(&hand.all, &g.mount.1, &mount_t_tcp, true, |i, k| {
        support(ex, i, k)
    }) {
        return Some(Reject::Support);
    }
    // The closed pads (boxes 3 and 4) against the fixed pads, with the pad clearance.
    if any_near(&hand.pads, &g.fixed_pads, &fixed_t_tcp, true, |i, k| {
        obb_obb::intersects(&ex.posed(i), &g.pads[k], p.pad_clearance)
    }) {
        return Some(Reject::Pads);
    }
    let blocked = g.obstacle_groups.iter().any(|(frame, group)| {
        any_near(
            &hand.all,
            group,
            &frame.then(&hand.object_t_tcp),
            true,
            |i, o| {
                let (ob, obb) = &g.obstacles[o];
                aabb_overlap(&ex.bounds(i), obb) && obb_obb::intersects(&ex.posed(i), ob, 0.0)
            },
        )
    });
    blocked.then_some(Reject::Obstacle)
}

fn check(hand: &Hand, place: &Place, obstacle: &Obstacle, p: &PlacementParams) -> Option<Reject> {
    // The table first.
    if hits_table(hand, place, p) {
        return Some(Reject::Table);
    }
    let mut ex = Exact::new(hand, place);
    match obstacle {
        Obstacle::None => None,
        Obstacle::Pin(pin) => hits_pin(hand, place, pin, &mut ex).then_some(Reject::Support),
        Obstacle::Gripper(g) => gripper_reject(hand, g, p, &mut ex),
    }
}

/// For each placement, the robot grasps usable there: (placement, grasp) index pairs sorted by
/// placement then grasp. Parallel over placements; the result does not depend on the number of
/// threads.
///
/// Errors on a grasp with a jaw width outside the stroke or a non-finite pose.
pub fn usable_grasps(
    cell: &Cell,
    placements: &[Placement],
    grasps: &[GraspRef],
    params: &PlacementParams,
) -> Result<(Vec<Usable>, UsableStats), PlacementError> {
    let stroke = (cell.gripper.stroke_min, cell.gripper.stroke_max);
    for g in grasps {
        check_grasp(g, stroke)?;
    }
    let hands: Vec<Hand> = grasps
        .iter()
        .map(|g| hand(cell, g, params.pad_clearance))
        .collect();
    let per: Vec<(Vec<Usable>, [u64; 4])> = placements
        .par_iter()
        .enumerate()
        .map(|(pi, p)| {
            let obs = obstacle(cell, p);
            let place = Place {
                pose: p.station_t_object,
                r: *p.station_t_object.rotation.to_rotation_matrix().matrix(),
                frame: Frame::of(&p.station_t_object),
            };
            let mut counts = [0u64; 4];
            let mut ok = Vec::new();
            for (gi, h) in hands.iter().enumerate() {
                match check(h, &place, &obs, params) {
                    None => ok.push(Usable {
                        placement: pi as u32,
                        grasp: grasps[gi].id.0,
                    }),
                    Some(r) => counts[r as usize] += 1,
                }
            }
            (ok, counts)
        })
        .collect();
    let mut stats = UsableStats {
        pairs: (placements.len() * grasps.len()) as u64,
        ..Default::default()
    };
    let mut out = Vec::new();
    for (ok, c) in per {
        stats.rejected_table += c[0];
        stats.rejected_support += c[1];
        stats.rejected_pads += c[2];
        stats.rejected_obstacle += c[3];
        out.extend(ok);
    }
    stats.usable = out.len() as u64;
    Ok((out, stats))
}
