//! The paper's claims tested against the measured numbers: each gets its figures and a verdict
//! (agrees, agrees in part, does not agree) decided by the statistics, not by point estimates:
//! between support sets and between k, paired McNemar tests on the same tasks (a set "beats"
//! another when p < 0.05 with a positive difference, "ties" when not significant); between
//! objects, whose tasks differ, Newcombe's interval of the difference of independent rates (one
//! object is "below" others when the interval lies below 0).

use super::super::stats::{independent, median_mean, Paired, Verdict};
use super::super::study::{gripper_set, Study};
use super::comparison::{compare, counts, diff_ci, p_text, rate_ci, verdict_text};
use super::timing::{latencies, sweep_order};
use super::{mean_over, Tallies};
use regrasp_query::ids::GraspSet;
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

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
    study
        .placements
        .iter()
        .find(|(o, s, _)| o == object && s == support)
        .map_or(0, |p| p.2)
}

/// A paired comparison in words: `+11.2 [+10.4, +12.0] points, p = 3.2e-41, beats`.
fn paired_text(p: &Paired) -> String {
    if p.n == 0 {
        return "not run".into();
    }
    format!(
        "{} points, p = {}, {}",
        diff_ci(p),
        p_text(p.ln_p()),
        verdict_text(p.verdict()).trim_matches('*')
    )
}

/// A list of names, "none" when empty.
fn list(v: &[&str]) -> String {
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

/// The claims, as a markdown list.
pub fn claims(study: &Study, _t: &Tallies) -> String {
    let k = study.options.k;
    let rows = &study.rows;
    let (plane, pin, grip) = (
        SupportSet::of(&[Support::Plane]),
        SupportSet::of(&[Support::Plane, Support::Pin]),
        gripper_set(),
    );
    let mut s = support_claims(rows, &study.objects, k, &|o, sup| placements(study, o, sup));
    claims_on_k_and_cost(&mut s, study, rows, k, (plane, pin, grip));
    s
}

/// The paper's claims about the supports (the gripper best on most objects, 1t1p hard for the
/// plane, the pin poor on the screw, 3t > 3ts > 3t2s) on one set of trial rows at `k`, as a
/// markdown list; `placements(object, support)` counts an object's placements on a support. The
/// ablations state them per variant and cell.
pub fn support_claims(
    rows: &[crate::artifacts::results::TrialRow],
    objs: &[String],
    k: u32,
    placements: &dyn Fn(&str, &str) -> u64,
) -> String {
    let (plane, pin, grip, all) = (
        SupportSet::of(&[Support::Plane]),
        SupportSet::of(&[Support::Plane, Support::Pin]),
        gripper_set(),
        SupportSet::of(&Support::ALL),
    );
    let has = |name: &str| objs.iter().any(|o| o == name);
    let cmp = |o: Option<&str>, a: SupportSet, b: SupportSet| compare(rows, o, a, b, k);
    let rate = |o: Option<&str>, set: SupportSet| {
        let (f, n) = counts(rows, o, &set.name(), k);
        rate_ci(f, n)
    };
    // An object's rate against every other object's trials together: (difference, interval).
    let against_others = |name: &str, set: SupportSet| {
        let one = counts(rows, Some(name), &set.name(), k);
        let rest = objs
            .iter()
            .filter(|o| *o != name)
            .map(|o| counts(rows, Some(o), &set.name(), k))
            .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        let (f, n) = rest;
        let (d, ci) = independent(rest, one);
        (d, ci, rate_ci(f, n))
    };
    let mut s = String::new();

    // The gripper support is best on most objects.
    let (mut best, mut level, mut below) = (Vec::new(), Vec::new(), Vec::new());
    for o in objs {
        let v = [
            cmp(Some(o), plane, grip).verdict(),
            cmp(Some(o), pin, grip).verdict(),
        ];
        if v.iter().all(|x| *x == Verdict::Beats) {
            best.push(o.as_str());
        } else if v.contains(&Verdict::Loses) {
            below.push(o.as_str());
        } else {
            level.push(o.as_str());
        }
    }
    let _ = writeln!(
        s,
        "- *The fixed gripper gives the highest success on most objects.* plane+gripper beats both plane and plane+pin on {} of {} objects ({}), ties the better of them (beaten by neither, not beating both) on {} ({}) and is beaten by one of them on {} ({}). Over all objects, plane {}, plane+pin {}, plane+gripper {}, all three {}; plane+gripper against plane: {}; against plane+pin: {}: {}.",
        best.len(), objs.len(), list(&best), level.len(), list(&level), below.len(), list(&below),
        rate(None, plane), rate(None, pin), rate(None, grip), rate(None, all),
        paired_text(&cmp(None, plane, grip)), paired_text(&cmp(None, pin, grip)),
        verdict(2 * best.len() > objs.len(), 2 * (best.len() + level.len()) > objs.len() && !best.is_empty())
    );

    // 1t1p is hard for the plane: below the other objects with the plane, and another support
    // beats the plane on it.
    if has("1t1p") && objs.len() > 1 {
        let (d, ci, rest) = against_others("1t1p", plane);
        let low = ci.1 < 0.0;
        let (vs_pin, vs_grip) = (
            cmp(Some("1t1p"), plane, pin),
            cmp(Some("1t1p"), plane, grip),
        );
        let helped = [&vs_pin, &vs_grip]
            .iter()
            .any(|p| p.verdict() == Verdict::Beats);
        let _ = writeln!(
            s,
            "- *1t1p is hard for the plane alone.* 1t1p with the plane: {} against {rest} for the other objects together (difference {} [{}, {}] points); on 1t1p plane+pin against plane: {}; plane+gripper against plane: {}; it has {} plane placements: {}{}.",
            rate(Some("1t1p"), plane), super::comparison::points(d), super::comparison::points(ci.0), super::comparison::points(ci.1),
            paired_text(&vs_pin), paired_text(&vs_grip), placements("1t1p", "plane"),
            verdict(low, helped),
            if low && !helped { " (hard for every support here, not for the plane in particular)" } else { "" }
        );
    }
    // The pin does poorly on the screw: below the other objects with the pin, and the gripper
    // beats the pin on it.
    if has("screw") && objs.len() > 1 {
        let (d, ci, rest) = against_others("screw", pin);
        let low = ci.1 < 0.0;
        let vs = cmp(Some("screw"), pin, grip);
        let others: Vec<String> = objs.iter().filter(|o| *o != "screw").cloned().collect();
        let _ = writeln!(
            s,
            "- *The pin does poorly on the screw.* screw with plane+pin: {} against {rest} for the other objects together (difference {} [{}, {}] points); on the screw plane+gripper against plane+pin: {}; the screw has {} pin placements (the others {:.1} on average): {}.",
            rate(Some("screw"), pin), super::comparison::points(d), super::comparison::points(ci.0), super::comparison::points(ci.1),
            paired_text(&vs), placements("screw", "pin"), mean_over(&others, |o| placements(o, "pin") as f64),
            verdict(low, vs.verdict() == Verdict::Beats)
        );
    }
    // 3t > 3ts > 3t2s, each step significant between the two objects' (independent) trials.
    if ["3t", "3ts", "3t2s"].iter().all(|o| has(o)) {
        let step = |hi: &str, lo: &str, set: SupportSet| {
            independent(
                counts(rows, Some(lo), &set.name(), k),
                counts(rows, Some(hi), &set.name(), k),
            )
            .1
        };
        let (mut holds, mut reversed) = (Vec::new(), Vec::new());
        for set in SupportSet::PAPER {
            let steps = [step("3t", "3ts", set), step("3ts", "3t2s", set)];
            if steps.iter().all(|ci| ci.0 > 0.0) {
                holds.push(set.name());
            }
            for ((hi, lo), ci) in [("3t", "3ts"), ("3ts", "3t2s")].iter().zip(steps) {
                if ci.1 < 0.0 {
                    reversed.push(format!("{lo} above {hi} with {}", set.name()));
                }
            }
        }
        let rates: Vec<String> = SupportSet::PAPER
            .iter()
            .map(|&x| {
                format!(
                    "{}: {} / {} / {}",
                    x.name(),
                    rate(Some("3t"), x),
                    rate(Some("3ts"), x),
                    rate(Some("3t2s"), x)
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "- *3t > 3ts > 3t2s for every support.* 3t / 3ts / 3t2s: {}. Both steps significant (Newcombe interval of the difference above 0) for {} of 4 support sets ({}); significantly the other way: {}: {}.",
            rates.join("; "), holds.len(), if holds.is_empty() { "none".into() } else { holds.join(", ") },
            if reversed.is_empty() { "none".into() } else { reversed.join(", ") },
            verdict(holds.len() == 4, !holds.is_empty())
        );
    }
    s
}

/// The claims on k (success rises and saturates) and on cost (Table I), which need the sweep and
/// the build times of the main study.
fn claims_on_k_and_cost(
    s: &mut String,
    study: &Study,
    rows: &[crate::artifacts::results::TrialRow],
    k: u32,
    (plane, pin, grip): (SupportSet, SupportSet, SupportSet),
) {
    // Rises with k and saturates after k = 8, over the clustered k (k = 0, every grasp, apart):
    // the largest clustered k beats the smallest, and the rise from 8 on is below the rise up to 8.
    let ks: Vec<u32> = sweep_order(study)
        .into_iter()
        .filter(|&k| !GraspSet::from_k(k).is_all())
        .collect();
    if ks.contains(&8) && ks[0] < 8 && ks[ks.len() - 1] > 8 {
        let name = grip.name();
        let step =
            |a: u32, b: u32| super::super::stats::paired_rows(rows, None, (&name, a), (&name, b));
        let (first, last) = (ks[0], ks[ks.len() - 1]);
        let (whole, early, late) = (step(first, last), step(first, 8), step(8, last));
        let steps: Vec<Verdict> = ks.windows(2).map(|w| step(w[0], w[1]).verdict()).collect();
        let n_of = |v: Verdict| steps.iter().filter(|x| **x == v).count();
        let every = if study.ks.contains(&0) {
            format!(
                "; every grasp (k = all) against k = {last}: {}",
                paired_text(&step(last, 0))
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "- *Success rises with k and saturates after k = 8.* plane+gripper over all objects, k = {first} to {last}: {}; k = {first} to 8: {}; k = 8 to {last}: {}{every}. Of the {} steps between consecutive k, {} beat the smaller k, {} tie and {} are beaten. Saturation means the rise after k = 8 is significantly smaller than the rise up to it (the upper end of its interval below the lower end of the other's): {}.",
            paired_text(&whole), paired_text(&early), paired_text(&late), steps.len(), n_of(Verdict::Beats), n_of(Verdict::Ties), n_of(Verdict::Loses),
            verdict(whole.verdict() == Verdict::Beats, late.ci.1 < early.ci.0)
        );
    }
    // Timing order.
    let med = |x: SupportSet| median_mean(&latencies(study, x, k));
    let build_ok: Vec<_> = study
        .builds
        .iter()
        .filter_map(|b| b.as_ref().ok())
        .collect();
    let build = |x: SupportSet| {
        build_ok.iter().map(|b| b.set_total_s(x)).sum::<f64>() / build_ok.len().max(1) as f64
    };
    let search_order = med(plane).1 <= med(pin).1 && med(pin).1 <= med(grip).1;
    let _ = write!(
        s,
        "- *The gripper support costs the most, offline and online (Table I).* Mean search {:.1} / {:.1} / {:.1} µs for plane / plane+pin / plane+gripper (median {:.1} / {:.1} / {:.1} µs; {})",
        med(plane).1, med(pin).1, med(grip).1, med(plane).0, med(pin).0, med(grip).0,
        if search_order { "the paper's order" } else { "another order than the paper's" }
    );
    let _ = write!(
        s,
        "; times are compared by their measured means, which vary from run to run, not by a test"
    );
    if build_ok.is_empty() {
        let _ = writeln!(
            s,
            "; build times not measured: {}.",
            verdict(search_order, false)
        );
    } else {
        let build_order = build(plane) <= build(pin) && build(pin) <= build(grip);
        let _ = writeln!(
            s,
            "; build {:.2} / {:.2} / {:.2} s per object ({}): {}.",
            build(plane),
            build(pin),
            build(grip),
            if build_order {
                "the paper's order"
            } else {
                "another order"
            },
            verdict(build_order, search_order)
        );
    }
}
