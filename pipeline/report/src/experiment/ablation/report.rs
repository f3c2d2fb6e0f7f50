//! `ablations.md`: the support comparison per variant, the gripper's advantage over the plane per
//! variant and object with paired intervals, and which factor changes that advantage most.

use super::VariantRun;
use crate::artifacts::results::TrialRow;
use crate::experiment::report::claims::support_claims;
use crate::experiment::report::comparison::p_text;
use crate::experiment::report::{pct, support_comparison};
use crate::experiment::stats::{paired, wilson, Paired};
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

/// The plane alone and plane+gripper: the pair whose difference the ablations follow.
fn plane_and_gripper() -> (String, String) {
    (
        SupportSet::of(&[Support::Plane]).name(),
        SupportSet::of(&[Support::Plane, Support::Gripper]).name(),
    )
}

/// The found flags of one support set's trials (of one object, or of all), in run order.
fn flags(rows: &[TrialRow], supports: &str, object: Option<&str>) -> Vec<bool> {
    rows.iter()
        .filter(|r| r.supports == supports && object.is_none_or(|o| r.object == o))
        .map(|r| r.found)
        .collect()
}

/// The gripper's advantage over the plane on the same tasks (plane+gripper minus plane).
pub fn advantage(rows: &[TrialRow], object: Option<&str>) -> Paired {
    let (plane, grip) = plane_and_gripper();
    paired(&flags(rows, &plane, object), &flags(rows, &grip, object))
}

/// Why trials fail, per object and support set: the share of the object's trials per reason.
fn reasons_table(rows: &[TrialRow], objects: &[String]) -> String {
    let mut reasons: Vec<&str> = rows
        .iter()
        .filter(|r| !r.found)
        .map(|r| r.reason.as_str())
        .collect();
    reasons.sort_unstable();
    reasons.dedup();
    let mut s = String::from("Why trials fail (share of the object's trials with that support set):\n\n| object | support set | found |");
    for r in &reasons {
        let _ = write!(s, " {r} |");
    }
    let _ = writeln!(s, "\n|---|---|---|{}", "---|".repeat(reasons.len()));
    for o in objects {
        for set in SupportSet::PAPER {
            let name = set.name();
            let mine: Vec<&TrialRow> = rows
                .iter()
                .filter(|r| &r.object == o && r.supports == name)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let share = |n: usize| pct(n as f64 / mine.len() as f64);
            let _ = write!(
                s,
                "| {o} | {name} | {} |",
                share(mine.iter().filter(|r| r.found).count())
            );
            for reason in &reasons {
                let _ = write!(
                    s,
                    " {} |",
                    share(
                        mine.iter()
                            .filter(|r| !r.found && r.reason == *reason)
                            .count()
                    )
                );
            }
            let _ = writeln!(s);
        }
    }
    s
}

/// A claim line (`- *claim.* ... **verdict**.`) as (claim, verdict).
fn claim_and_verdict(line: &str) -> Option<(String, String)> {
    let rest = line.strip_prefix("- *")?;
    let claim = rest.split_once('*')?.0.trim_end_matches('.').to_string();
    let end = line.rfind("**")?;
    let start = line[..end].rfind("**")?;
    Some((claim, line[start + 2..end].to_string()))
}

/// Points with sign, one decimal.
fn points(x: f64) -> String {
    format!("{:+.1}", 100.0 * x)
}

/// `+12.3 [+11.0, +13.5]`.
fn with_ci(p: &Paired) -> String {
    format!(
        "{} [{}, {}]",
        points(p.diff),
        points(p.ci.0),
        points(p.ci.1)
    )
}

/// One factor's largest change of the advantage from the baseline: (factor, variant label, change).
fn largest_changes(runs: &[VariantRun]) -> Vec<(String, String, f64, Paired)> {
    let Some(base) = runs.iter().find(|r| r.variant.factor == "baseline") else {
        return Vec::new();
    };
    let b = advantage(&base.rows, None).diff;
    let mut best: Vec<(String, String, f64, Paired)> = Vec::new();
    for r in runs.iter().filter(|r| r.variant.factor != "baseline") {
        let a = advantage(&r.rows, None);
        let change = a.diff - b;
        match best.iter_mut().find(|x| x.0 == r.variant.factor) {
            Some(x) if x.2.abs() >= change.abs() => {}
            Some(x) => *x = (r.variant.factor.clone(), r.variant.label(), change, a),
            None => best.push((r.variant.factor.clone(), r.variant.label(), change, a)),
        }
    }
    best.sort_by(|x, y| y.2.abs().total_cmp(&x.2.abs()));
    best
}

/// The report (see the module doc). `command`: how it was made; `objects`: in table order.
pub fn markdown(
    title: &str,
    figure_stem: &str,
    runs: &[VariantRun],
    objects: &[String],
    trials: u32,
    seed: u64,
    command: &str,
) -> String {
    let mut s = String::new();
    let sets: Vec<String> = SupportSet::PAPER.iter().map(|x| x.name()).collect();
    let k = runs
        .first()
        .map_or(regrasp_query::task::DEFAULT_K, |r| r.variant.k);
    let _ = writeln!(s, "# {title}\n");
    let _ = writeln!(
        s,
        "Generated by `{command}`. Each variant changes one factor of the main study (`report.md`) and rebuilds every object \
         from its mesh with the pipeline's own library functions (grasps, placements, clusters, and reach for the grasp set of \
         k = {k} only), then plans the study's seeded tasks ({trials} per grid square, seed {seed}) with the four support sets; \
         every found plan is re-checked by the experiment's independent checker. The baseline's trials are the main study's at \
         k = {k}, trial for trial (tested on a fixture in `experiment::ablation::tests`).\n"
    );
    let total_s: f64 = runs.iter().map(|r| r.build_s + r.trials_s).sum();
    let checked: usize = runs
        .iter()
        .map(|r| r.rows.iter().filter(|x| x.found).count())
        .sum();
    let failed: usize = runs
        .iter()
        .map(|r| r.rows.iter().filter(|x| x.found && !x.checked_ok).count())
        .sum();
    let trials_n: usize = runs.iter().map(|r| r.rows.len()).sum();
    let _ = writeln!(s, "{} variants, {trials_n} trials, {total_s:.0} s in all. **{checked} found plans checked, {failed} failed.**\n", runs.len());

    let _ = writeln!(
        s,
        "## Success per variant (all objects' trials pooled, 95 % Wilson intervals)\n"
    );
    let _ = write!(s, "| variant |");
    for x in &sets {
        let _ = write!(s, " {x} |");
    }
    let _ = writeln!(
        s,
        " plane+gripper − plane (points, paired 95 % CI) | McNemar p | build (s) | trials (s) |"
    );
    let _ = writeln!(s, "|---|{}---|---|---|---|", "---|".repeat(sets.len()));
    for r in runs {
        let _ = write!(s, "| {} |", r.variant.label());
        for x in &sets {
            let f = flags(&r.rows, x, None);
            let n = f.len() as u64;
            let found = f.iter().filter(|&&b| b).count() as u64;
            let (lo, hi) = wilson(found, n);
            let _ = write!(
                s,
                " {} [{:.1}, {:.1}] |",
                pct(found as f64 / n.max(1) as f64),
                100.0 * lo,
                100.0 * hi
            );
        }
        let a = advantage(&r.rows, None);
        let _ = writeln!(
            s,
            " {} | {} | {:.1} | {:.1} |",
            with_ci(&a),
            p_text(a.ln_p()),
            r.build_s,
            r.trials_s
        );
    }

    let _ = writeln!(s, "\n![success per variant]({figure_stem}.svg)\n");
    let _ = writeln!(
        s,
        "\n## The gripper's advantage over the plane, per object (points)\n"
    );
    let _ = writeln!(s, "plane+gripper minus plane on the same tasks, with the paired 95 % interval; `=` marks a difference the exact McNemar test does not find (p ≥ 0.05).\n");
    let _ = write!(s, "| variant |");
    for o in objects {
        let _ = write!(s, " {o} |");
    }
    let _ = writeln!(s, "\n|---|{}", "---|".repeat(objects.len()));
    for r in runs {
        let _ = write!(s, "| {} |", r.variant.label());
        for o in objects {
            let a = advantage(&r.rows, Some(o));
            if a.n == 0 {
                let _ = write!(s, " – |");
            } else {
                let mark = if a.p_value >= 0.05 { " =" } else { "" };
                let _ = write!(s, " {}{mark} |", with_ci(&a));
            }
        }
        let _ = writeln!(s);
    }

    let _ = writeln!(
        s,
        "\n## Which factor changes the gripper's advantage most\n"
    );
    let changes = largest_changes(runs);
    if let (Some(base), Some(top)) = (
        runs.iter().find(|r| r.variant.factor == "baseline"),
        changes.first(),
    ) {
        let b = advantage(&base.rows, None);
        let _ = writeln!(
            s,
            "Baseline advantage: {} points. Per factor, the level that moves it most (change in points; the two intervals are \
             the baseline's and the variant's, each paired over its own tasks):\n",
            with_ci(&b)
        );
        let _ = writeln!(
            s,
            "| factor | level | advantage | change from the baseline | intervals overlap |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|");
        for (factor, label, change, a) in &changes {
            let overlap = a.ci.0 <= b.ci.1 && b.ci.0 <= a.ci.1;
            let level = label.split_once(": ").map_or(label.as_str(), |x| x.1);
            let _ = writeln!(
                s,
                "| {factor} | {level} | {} | {} | {} |",
                with_ci(a),
                points(*change),
                if overlap { "yes" } else { "no" }
            );
        }
        let _ = writeln!(
            s,
            "\n**From the data: `{}` changes the gripper's advantage over the plane most ({} points with {}), {}.**",
            top.0,
            points(top.2),
            top.1.split_once(": ").map_or(top.1.as_str(), |x| x.1),
            if top.3.ci.0 <= b.ci.1 && b.ci.0 <= top.3.ci.1 { "though its interval overlaps the baseline's" } else { "outside the baseline's interval" }
        );
        if top.0 == "cell" {
            if let Some(m) = changes.iter().find(|c| c.0 != "cell") {
                let _ = writeln!(
                    s,
                    "\n**Among the modelling factors (all but the cell): `{}` ({} points with {}).**",
                    m.0,
                    points(m.2),
                    m.1.split_once(": ").map_or(m.1.as_str(), |x| x.1)
                );
            }
        }
    }

    let _ = writeln!(s, "\n## The paper's claims per variant and cell\n");
    let _ = writeln!(s, "Each claim about the supports restated on each variant's trials, with the same rule as the main report (paired McNemar tests between support sets on the same tasks, Newcombe intervals between objects).\n");
    let texts: Vec<String> = runs
        .iter()
        .map(|r| {
            let names: Vec<String> = objects
                .iter()
                .filter(|o| r.rows.iter().any(|x| &x.object == *o))
                .cloned()
                .collect();
            let count = |o: &str, sup: &str| {
                let i = Support::ALL.iter().position(|x| x.name() == sup);
                r.builds
                    .iter()
                    .find(|(n, _)| n == o)
                    .and_then(|(_, b)| b.as_ref().ok())
                    .zip(i)
                    .map_or(0, |(b, i)| b.placements[i] as u64)
            };
            support_claims(&r.rows, &names, r.variant.k, &count)
        })
        .collect();
    // The verdicts at a glance: the claim is each item's first emphasis, the verdict its last bold.
    let verdicts: Vec<Vec<(String, String)>> = texts
        .iter()
        .map(|t| t.lines().filter_map(claim_and_verdict).collect())
        .collect();
    let mut claims: Vec<String> = Vec::new();
    for (c, _) in verdicts.iter().flatten() {
        if !claims.contains(c) {
            claims.push(c.clone());
        }
    }
    let _ = write!(s, "| variant |");
    for c in &claims {
        let _ = write!(s, " {c} |");
    }
    let _ = writeln!(s, "\n|---|{}", "---|".repeat(claims.len()));
    for (r, v) in runs.iter().zip(&verdicts) {
        let _ = write!(s, "| {} |", r.variant.label());
        for c in &claims {
            let _ = write!(
                s,
                " {} |",
                v.iter()
                    .find(|(x, _)| x == c)
                    .map_or("–", |(_, y)| y.as_str())
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "\nThe figures behind each verdict:\n");
    for (r, t) in runs.iter().zip(&texts) {
        let _ = writeln!(s, "**{}**\n\n{t}", r.variant.label());
    }

    let _ = writeln!(s, "\n## Each variant\n");
    for r in runs {
        let _ = writeln!(s, "### {}\n", r.variant.label());
        let built: Vec<String> = r
            .builds
            .iter()
            .map(|(o, b)| match b {
                Ok(c) => format!("{o} {} grasps, set {}, {} of {} plane placements without a usable grasp of the set", c.grasps, c.set, c.stranded, c.planes),
                Err(e) => format!("{o} not built: {e}"),
            })
            .collect();
        let _ = writeln!(s, "Built: {}.\n", built.join("; "));
        let found = r.rows.iter().filter(|x| x.found).count();
        let failed = r.rows.iter().filter(|x| x.found && !x.checked_ok).count();
        let _ = writeln!(
            s,
            "{} trials; {found} plans checked, {failed} failed.\n",
            r.rows.len()
        );
        let _ = writeln!(s, "{}", reasons_table(&r.rows, objects));
        let names: Vec<String> = objects
            .iter()
            .filter(|o| r.rows.iter().any(|x| &x.object == *o))
            .cloned()
            .collect();
        let _ = writeln!(s, "{}", support_comparison(&r.rows, &names, r.variant.k));
    }
    s
}

/// The figure: success per variant and support set, all objects' trials pooled, with the Wilson
/// intervals as error bars.
pub fn figure(title: &str, runs: &[VariantRun]) -> crate::experiment::plot::Figure {
    use crate::experiment::plot::charts::{grouped_bars_ci, Series};
    use crate::experiment::report::figures::set_colour;
    let categories: Vec<String> = runs.iter().map(|r| r.variant.short.clone()).collect();
    let mut series = Vec::new();
    let mut intervals = Vec::new();
    for set in SupportSet::PAPER {
        let (mut values, mut cis) = (Vec::new(), Vec::new());
        for r in runs {
            let f = flags(&r.rows, &set.name(), None);
            let found = f.iter().filter(|&&b| b).count() as u64;
            values.push(found as f64 / f.len().max(1) as f64);
            cis.push(wilson(found, f.len() as u64));
        }
        series.push(Series {
            name: set.name(),
            values,
            colour: set_colour(set),
            width: 1.0,
        });
        intervals.push(cis);
    }
    grouped_bars_ci(
        &format!("{title} (all objects, 95 % Wilson intervals)"),
        &categories,
        &series,
        &intervals,
        "success rate",
    )
}

#[cfg(test)]
mod tests {
    use super::claim_and_verdict;

    #[test]
    fn a_claim_line_gives_its_claim_and_its_verdict() {
        let line =
            "- *The pin does poorly on the screw.* screw with plane+pin: 13.7 % ... **agrees**.";
        assert_eq!(
            claim_and_verdict(line),
            Some(("The pin does poorly on the screw".into(), "agrees".into()))
        );
        assert_eq!(
            claim_and_verdict("- *Claim.* text **agrees in part**."),
            Some(("Claim".into(), "agrees in part".into()))
        );
        assert_eq!(claim_and_verdict("not a claim"), None);
    }
}
