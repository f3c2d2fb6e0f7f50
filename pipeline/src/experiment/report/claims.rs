//! The paper's claims tested against the measured numbers: each gets its figures and a verdict
//! (agrees, partly, does not agree) computed from them.

use super::super::stats::median_mean;
use super::super::study::{gripper_set, Study};
use super::timing::{latencies, sweep_order};
use super::{k_label, mean_over, pct, success, Tallies};
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

/// Differences of success below this (a share) count as ties.
const TIE: f64 = 0.005;
/// A difference of success at least this large (a share) counts as clear.
const CLEAR: f64 = 0.05;

/// A verdict from (main condition, secondary condition): both agree, one is partial.
fn verdict(main: bool, second: bool) -> &'static str {
    match (main, second) {
        (true, true) => "**agrees**",
        (true, false) | (false, true) => "**agrees in part**",
        (false, false) => "**does not agree**",
    }
}

/// Placements of an object on a support (0 when absent).
pub fn placements(study: &Study, object: &str, support: &str) -> u64 {
    study.placements.iter().find(|(o, s, _)| o == object && s == support).map_or(0, |p| p.2)
}

/// The claims, as a markdown list.
pub fn claims(study: &Study, t: &Tallies) -> String {
    let k = study.options.k;
    let (plane, pin, grip, all) = (SupportSet::of(&[Support::Plane]), SupportSet::of(&[Support::Plane, Support::Pin]), gripper_set(), SupportSet::of(&Support::ALL));
    let objs = &study.objects;
    let sx = |o: &str, s: SupportSet| success(t, o, s, k);
    let others = |name: &str| objs.iter().filter(|o| *o != name).cloned().collect::<Vec<_>>();
    let rank = |name: &str, set: SupportSet| {
        let mut v: Vec<(f64, &String)> = objs.iter().map(|o| (sx(o, set), o)).collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.iter().position(|(_, o)| o.as_str() == name).map(|p| p + 1)
    };
    let mut s = String::new();

    // The gripper support is best on most objects.
    let passive = |o: &str| sx(o, plane).max(sx(o, pin));
    let best: Vec<&str> = objs.iter().filter(|o| sx(o, grip) > passive(o) + TIE).map(|o| o.as_str()).collect();
    let ties: Vec<&str> = objs.iter().filter(|o| (sx(o, grip) - passive(o)).abs() <= TIE).map(|o| o.as_str()).collect();
    let list = |v: &[&str]| if v.is_empty() { "none".to_string() } else { v.join(", ") };
    let _ = writeln!(
        s,
        "- *The fixed gripper gives the highest success on most objects.* plane+gripper beats both plane and plane+pin on {} of {} objects ({}) and ties the better of them on {} ({}); mean success plane {}, plane+pin {}, plane+gripper {}, all three {}: {}.",
        best.len(), objs.len(), list(&best), ties.len(), list(&ties),
        pct(mean_over(objs, |o| sx(o, plane))), pct(mean_over(objs, |o| sx(o, pin))), pct(mean_over(objs, |o| sx(o, grip))), pct(mean_over(objs, |o| sx(o, all))),
        verdict(2 * best.len() > objs.len(), 2 * (best.len() + ties.len()) > objs.len() && !best.is_empty())
    );

    // 1t1p is hard for the plane: low among objects, and below 1t1p's best other support.
    if let Some(r) = rank("1t1p", plane) {
        let rest = mean_over(&others("1t1p"), |o| sx(o, plane));
        let low = r <= 2 || sx("1t1p", plane) < rest - 2.0 * CLEAR;
        let best_other = sx("1t1p", pin).max(sx("1t1p", grip));
        let _ = writeln!(
            s,
            "- *1t1p is hard for the plane alone.* 1t1p with the plane: {} (rank {r} from the lowest of {}; the other objects' mean {}), against {} with its best other support; it has {} plane placements: {}{}.",
            pct(sx("1t1p", plane)), objs.len(), pct(rest), pct(best_other), placements(study, "1t1p", "plane"),
            verdict(low, best_other >= sx("1t1p", plane) + CLEAR),
            if low && best_other < sx("1t1p", plane) + CLEAR { " (hard for every support here, not for the plane in particular)" } else { "" }
        );
    }
    // The pin does poorly on the screw: low among objects with the pin, and below the gripper.
    if let Some(r) = rank("screw", pin) {
        let rest = mean_over(&others("screw"), |o| sx(o, pin));
        let low = r <= 2 || sx("screw", pin) < rest - 2.0 * CLEAR;
        let _ = writeln!(
            s,
            "- *The pin does poorly on the screw.* screw with plane+pin: {} (rank {r} from the lowest; the other objects' mean {}), with plane+gripper {}; the screw has {} pin placements (the others {:.1} on average): {}.",
            pct(sx("screw", pin)), pct(rest), pct(sx("screw", grip)), placements(study, "screw", "pin"),
            mean_over(&others("screw"), |o| placements(study, o, "pin") as f64),
            verdict(low, sx("screw", grip) >= sx("screw", pin) + CLEAR)
        );
    }
    // 3t > 3ts > 3t2s.
    if ["3t", "3ts", "3t2s"].iter().all(|o| objs.iter().any(|x| x == o)) {
        let holds: Vec<String> = SupportSet::PAPER.iter().filter(|&&x| sx("3t", x) >= sx("3ts", x) && sx("3ts", x) >= sx("3t2s", x)).map(|x| x.name()).collect();
        let _ = writeln!(s, "- *3t > 3ts > 3t2s for every support.* The order holds for {} of 4 support sets ({}): {}.", holds.len(), if holds.is_empty() { "none".into() } else { holds.join(", ") }, verdict(holds.len() == 4, !holds.is_empty()));
    }
    // Saturation after k = 8, over the clustered k (k = 0, every grasp, is reported apart).
    let ks: Vec<u32> = sweep_order(study).into_iter().filter(|&k| k != 0).collect();
    let mean_k = |k: u32| mean_over(objs, |o| success(t, o, grip, k));
    if ks.contains(&8) {
        let values: Vec<(u32, f64)> = ks.iter().map(|&k| (k, mean_k(k))).collect();
        let best = values.iter().map(|v| v.1).fold(f64::NAN, f64::max);
        let low = values[0].1;
        let reached = if best > low { (mean_k(8) - low) / (best - low) } else { 1.0 };
        let rising = values.windows(2).filter(|w| w[1].1 + TIE >= w[0].1).count();
        let all = if study.ks.contains(&0) { format!("; with every grasp (k = all) {}", pct(mean_k(0))) } else { String::new() };
        let _ = writeln!(
            s,
            "- *Success rises with k and saturates after k = 8.* Mean success over objects: {}{all}. By k = 8 the mean has made {} of its rise from k = {} to the best clustered k; {} of {} steps in k do not lower it: {}.",
            values.iter().map(|(k, v)| format!("k = {} {}", k_label(*k), pct(*v))).collect::<Vec<_>>().join(", "),
            pct(reached), ks[0], rising, values.len().saturating_sub(1),
            verdict(reached >= 0.8, 2 * rising >= values.len())
        );
    }
    // Timing order.
    let med = |x: SupportSet| median_mean(&latencies(study, x, k));
    let build_ok: Vec<_> = study.builds.iter().filter_map(|b| b.as_ref().ok()).collect();
    let build = |x: SupportSet| build_ok.iter().map(|b| b.set_total_s(x)).sum::<f64>() / build_ok.len().max(1) as f64;
    let search_order = med(plane).1 <= med(pin).1 && med(pin).1 <= med(grip).1;
    let _ = write!(
        s,
        "- *The gripper support costs the most, offline and online (Table I).* Mean search {:.1} / {:.1} / {:.1} µs for plane / plane+pin / plane+gripper (median {:.1} / {:.1} / {:.1} µs; {})",
        med(plane).1, med(pin).1, med(grip).1, med(plane).0, med(pin).0, med(grip).0,
        if search_order { "the paper's order" } else { "another order than the paper's" }
    );
    if build_ok.is_empty() {
        let _ = writeln!(s, "; build times not measured: {}.", verdict(search_order, false));
    } else {
        let build_order = build(plane) <= build(pin) && build(pin) <= build(grip);
        let _ = writeln!(s, "; build {:.2} / {:.2} / {:.2} s per object ({}): {}.", build(plane), build(pin), build(grip), if build_order { "the paper's order" } else { "another order" }, verdict(build_order, search_order));
    }
    s
}
