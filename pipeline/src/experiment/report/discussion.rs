//! The discussion: each claim of the paper tested against the measured numbers (the verdict and
//! the figures are computed), followed by hand-written explanations into which the binary puts
//! the measured figures.

use super::super::study::{gripper_set, Study};
use super::timing::{latencies, sweep_order};
use super::{mean_over, pct, success, Tallies, SECTIONS};
use super::super::stats::median_mean;
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

fn set(s: &[Support]) -> SupportSet {
    SupportSet::of(s)
}

fn verdict(ok: bool) -> &'static str {
    if ok { "**agrees**" } else { "**does not agree**" }
}

/// Placements of an object on a support (0 when absent).
fn placements(study: &Study, object: &str, support: &str) -> u64 {
    study.placements.iter().find(|(o, s, _)| o == object && s == support).map_or(0, |p| p.2)
}

/// The discussion section.
pub fn discussion(study: &Study, t: &Tallies) -> String {
    let k = study.options.k;
    let (plane, pin, grip, all) = (set(&[Support::Plane]), set(&[Support::Plane, Support::Pin]), gripper_set(), set(&Support::ALL));
    let objs = &study.objects;
    let sx = |o: &str, s: SupportSet| success(t, o, s, k);
    let mut s = format!("{}\n\n", SECTIONS[9]);
    s += "### The paper's claims against these numbers (computed)\n\n";

    // 1. The gripper support is best on most objects.
    let best: Vec<&String> = objs.iter().filter(|o| sx(o, grip) + 1e-9 >= sx(o, plane).max(sx(o, pin))).collect();
    let _ = writeln!(s, "- *The fixed gripper gives the highest success on most objects.* plane+gripper is at least as good as plane and plane+pin on {} of {} objects ({}); mean success plane {}, plane+pin {}, plane+gripper {}, all three {}: {}.",
        best.len(), objs.len(), best.iter().map(|o| o.as_str()).collect::<Vec<_>>().join(", "),
        pct(mean_over(objs, |o| sx(o, plane))), pct(mean_over(objs, |o| sx(o, pin))), pct(mean_over(objs, |o| sx(o, grip))), pct(mean_over(objs, |o| sx(o, all))),
        verdict(2 * best.len() > objs.len()));

    // 2. 1t1p is hard for the plane.
    let rank = |name: &str, sset: SupportSet| {
        let mut v: Vec<(f64, &String)> = objs.iter().map(|o| (sx(o, sset), o)).collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.iter().position(|(_, o)| o.as_str() == name).map(|p| p + 1)
    };
    if let Some(r) = rank("1t1p", plane) {
        let others = mean_over(&objs.iter().filter(|o| *o != "1t1p").cloned().collect::<Vec<_>>(), |o| sx(o, plane));
        let _ = writeln!(s, "- *1t1p is hard for the plane alone.* 1t1p with the plane: {} (rank {r} from the lowest of {}; the other objects' mean {}), {} plane placements: {}.",
            pct(sx("1t1p", plane)), objs.len(), pct(others), placements(study, "1t1p", "plane"), verdict(r <= 2 || sx("1t1p", plane) < others - 0.1));
    }
    // 3. The screw is hard for the pin.
    if let Some(r) = rank("screw", pin) {
        let gain = |o: &str| sx(o, pin) - sx(o, plane);
        let others = mean_over(&objs.iter().filter(|o| *o != "screw").cloned().collect::<Vec<_>>(), gain);
        let _ = writeln!(s, "- *The pin does poorly on the screw.* screw with plane+pin: {} (rank {r} from the lowest), a gain of {:+.1} points over the plane alone against {:+.1} for the other objects on average; the screw has {} pin placements (mean of the others {:.1}): {}.",
            pct(sx("screw", pin)), 100.0 * gain("screw"), 100.0 * others, placements(study, "screw", "pin"),
            mean_over(&objs.iter().filter(|o| *o != "screw").cloned().collect::<Vec<_>>(), |o| placements(study, o, "pin") as f64),
            verdict(r <= 2 || gain("screw") < others - 0.05));
    }
    // 4. 3t > 3ts > 3t2s.
    if ["3t", "3ts", "3t2s"].iter().all(|o| objs.iter().any(|x| x == o)) {
        let holds: Vec<String> = SupportSet::PAPER.iter().filter(|&&x| sx("3t", x) >= sx("3ts", x) && sx("3ts", x) >= sx("3t2s", x)).map(|x| x.name()).collect();
        let _ = writeln!(s, "- *3t > 3ts > 3t2s for every support.* The order holds for {} of 4 support sets ({}): {}.", holds.len(), if holds.is_empty() { "none".into() } else { holds.join(", ") }, verdict(holds.len() == 4));
    }
    // 5. Saturation after k = 8.
    let ks = sweep_order(study);
    let mean_k = |k: u32| mean_over(objs, |o| success(t, o, grip, k));
    if ks.contains(&8) {
        let values: Vec<(u32, f64)> = ks.iter().map(|&k| (k, mean_k(k))).collect();
        let best = values.iter().map(|v| v.1).fold(f64::NAN, f64::max);
        let low = values.first().map_or(f64::NAN, |v| v.1);
        let at8 = mean_k(8);
        let reached = if best > low { (at8 - low) / (best - low) } else { 1.0 };
        let rising = values.windows(2).filter(|w| w[1].1 + 0.005 >= w[0].1).count();
        let _ = writeln!(s, "- *Success rises with k and saturates after k = 8.* Mean success over objects: {}. By k = 8 the mean reaches {} of its rise from k = {} to the best ({} points left); {} of {} steps in k do not lower it: {}.",
            values.iter().map(|(k, v)| format!("k = {} {}", super::k_label(*k), pct(*v))).collect::<Vec<_>>().join(", "),
            pct(reached), ks[0], format!("{:.1}", 100.0 * (best - at8)), rising, values.len().saturating_sub(1), verdict(reached >= 0.8));
    }
    // 6. Timing order.
    let med = |x: SupportSet| median_mean(&latencies(study, x, k)).0;
    let build_ok: Vec<_> = study.builds.iter().filter_map(|b| b.as_ref().ok()).collect();
    let build = |x: SupportSet| build_ok.iter().map(|b| b.set_total_s(x)).sum::<f64>() / build_ok.len().max(1) as f64;
    let search_order = med(plane) <= med(pin) && med(pin) <= med(grip);
    let _ = write!(s, "- *The gripper support costs the most, offline and online (Table I).* Median search {:.2} / {:.2} / {:.2} ms for plane / plane+pin / plane+gripper ({})",
        med(plane) / 1e3, med(pin) / 1e3, med(grip) / 1e3, if search_order { "same order" } else { "another order" });
    if build_ok.is_empty() {
        let _ = writeln!(s, "; build times not measured: {}.", verdict(search_order));
    } else {
        let build_order = build(plane) <= build(pin) && build(pin) <= build(grip);
        let _ = writeln!(s, "; build {:.1} / {:.1} / {:.1} s per object ({}): {}.", build(plane), build(pin), build(grip), if build_order { "same order" } else { "another order" }, verdict(search_order && build_order));
    }
    s.push('\n');
    s += &hand_written(study, t);
    s
}

/// The hand-written part, with the measured figures filled in.
fn hand_written(study: &Study, t: &Tallies) -> String {
    let k = study.options.k;
    let objs = &study.objects;
    let grip = gripper_set();
    let plane = SupportSet::of(&[Support::Plane]);
    let mean_p = mean_over(objs, |o| success(t, o, plane, k));
    let mean_g = mean_over(objs, |o| success(t, o, grip, k));
    let gripper_placements = mean_over(objs, |o| placements(study, o, "gripper") as f64);
    let plane_placements = mean_over(objs, |o| placements(study, o, "plane") as f64);
    let pin_placements = mean_over(objs, |o| placements(study, o, "pin") as f64);
    let mut s = String::from("### Why (hand-written; the figures are this run's)\n\n");
    let _ = writeln!(s, "**Where the supports differ.** A regrasp needs an intermediate placement whose grasps connect the start's and the goal's. The plane offers only the part's stable resting poses (here {plane_placements:.1} per object on average) at one spot, each rotated to a few sampled yaws; the pin adds leaning poses ({pin_placements:.1} per object); the fixed gripper turns every grasp into a placement ({gripper_placements:.1} per object before clustering, at most k after). With the gripper the mean success goes from {} (plane alone) to {}. Where an object rests in a few ways and most of its grasps are blocked by the table in some of them, only a support that holds it off the table in new orientations connects the graph: that is the gripper's advantage in the paper and here.\n", pct(mean_p), pct(mean_g));
    let _ = writeln!(s, "**Where a task cannot succeed with any support.** A trial fails at once when no grasp of the start (or goal) placement is feasible at that pose: the arm cannot reach it within its joint limits, or its links or the gripper would hit the table. The failure table above shows how much of the failure is of this kind (`start_unreachable`, `goal_unreachable`, `no_usable_grasp_at_*`); no support can fix it, which caps every support set's success below 100 % for tasks near the edges of the workspace, as the grid maps show. In the paper the reachable workspace of its IRB140 cell may differ from ours (our cell places the grid at 0.2–0.8 m in front of the robot and the station beside it), so absolute rates are not comparable one for one; the differences between supports are.\n");
    let _ = writeln!(s, "**Where ours differs from the paper, and why.** The paper's meshes are not public; ours are parametric stand-ins of the eight objects (`make assets`), so an object's placements and grasps differ, and with them its success. Our plane and pin placements are sampled at several rotations about the station's axis (reach stage) where the paper used each placement once, which gives the passive supports more nodes than in the paper. Our pin placements require static equilibrium with friction cones shrunk by a safety factor, and our station is shared by the three supports at one spot. The grasp sets are ours (facet pairs and antipodal sampling on curved parts) and clustered with our k-means metric. Search times are of a compiled planner with lazy checks, so they are orders of magnitude below the paper's Python figures, and build times depend on how many reach checks each support needs (rows in the per-object table of Table I) and on the machine.\n");
    s
}
