//! The support comparison with its statistics: success per object and support set with 95 %
//! Wilson intervals, and paired comparisons of support sets on the same tasks (the difference
//! with Newcombe's interval, the discordant counts, the exact McNemar p and the verdict).
//!
//! Everything here is computed from trial rows alone, so the ablation report can render the
//! comparison of each of its variants with [`support_comparison`].

use super::super::stats::{paired_rows, wilson, Paired, Verdict, ALPHA};
use super::table;
use crate::artifacts::results::TrialRow;
use regrasp_query::support::{Support, SupportSet};
use std::fmt::Write;

/// The rule of every verdict of the report, in words.
pub const RULE: &str = "Paired comparisons use the tasks run under both support sets (the same seeded tasks: object, grid square, trial). *difference*: success of B minus success of A, in percentage points, with its 95 % interval by Newcombe's hybrid score method for paired proportions (method 10 of Newcombe 1998, Stat Med 17:2635); *A only*, *B only*: tasks only A, only B solved (the discordant pairs); *p*: the exact two-sided McNemar test (binomial on the discordant pairs). **B beats A when p < 0.05 and the difference is positive, is beaten by A when p < 0.05 and it is negative, and ties A otherwise**: a verdict never rests on the point estimates alone. Success rates are shown with their 95 % Wilson score intervals.";

/// The paired comparisons of the report, (A, B), each read "B against A": plane+pin against
/// plane, plane+gripper against plane, plane+gripper against plane+pin, all three against
/// plane+gripper.
pub fn comparisons() -> [(SupportSet, SupportSet); 4] {
    let plane = SupportSet::of(&[Support::Plane]);
    let pin = SupportSet::of(&[Support::Plane, Support::Pin]);
    let grip = SupportSet::of(&[Support::Plane, Support::Gripper]);
    let all = SupportSet::of(&Support::ALL);
    [(plane, pin), (plane, grip), (pin, grip), (grip, all)]
}

/// (found, trials) of a support set at k, for one object or every object (`None`).
pub fn counts(rows: &[TrialRow], object: Option<&str>, set: &str, k: u32) -> (u64, u64) {
    rows.iter()
        .filter(|r| r.supports == set && r.k == k && object.is_none_or(|o| r.object == o))
        .fold((0, 0), |(f, n), r| (f + r.found as u64, n + 1))
}

/// A rate with its 95 % Wilson interval, `59.4 % [58.8, 60.0]` ("–" without trials).
pub fn rate_ci(found: u64, trials: u64) -> String {
    if trials == 0 {
        return "–".into();
    }
    let (lo, hi) = wilson(found, trials);
    format!(
        "{:.1} % [{:.1}, {:.1}]",
        100.0 * found as f64 / trials as f64,
        100.0 * lo,
        100.0 * hi
    )
}

/// Percentage points with a sign, one decimal, without "-0.0".
pub fn points(share: f64) -> String {
    let v = (share * 1000.0).round() / 10.0;
    format!("{:+.1}", if v == 0.0 { 0.0 } else { v })
}

/// The difference and its interval, `+11.2 [+10.4, +12.0]` (percentage points).
pub fn diff_ci(p: &Paired) -> String {
    if p.n == 0 {
        return "–".into();
    }
    format!(
        "{} [{}, {}]",
        points(p.diff),
        points(p.ci.0),
        points(p.ci.1)
    )
}

/// A p-value from its natural logarithm: three decimals down to 0.001, then `3.2e-41` (the
/// logarithm keeps values below f64's range).
pub fn p_text(ln_p: f64) -> String {
    let p = ln_p.exp();
    if p >= 0.001 {
        return format!("{p:.3}");
    }
    let log10 = ln_p / std::f64::consts::LN_10;
    let mut exponent = log10.floor();
    let mut mantissa = 10f64.powf(log10 - exponent);
    if (mantissa * 10.0).round() >= 100.0 {
        mantissa /= 10.0;
        exponent += 1.0;
    }
    format!("{mantissa:.1}e{exponent:.0}")
}

/// The verdict of B against A in words.
pub fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Beats => "**beats**",
        Verdict::Ties => "ties",
        Verdict::Loses => "**is beaten**",
    }
}

/// B against A at k over the paired tasks of one object or every object (`None`).
pub fn compare(
    rows: &[TrialRow],
    object: Option<&str>,
    a: SupportSet,
    b: SupportSet,
    k: u32,
) -> Paired {
    paired_rows(rows, object, (&a.name(), k), (&b.name(), k))
}

/// The success table: one row per object and a last row over every object together, each rate
/// with its Wilson interval.
pub fn success_table(rows: &[TrialRow], objects: &[String], k: u32) -> String {
    let header = super::object_set_header();
    let line = |label: String, object: Option<&str>| -> Vec<String> {
        super::labelled_row(label, |x| {
            let (f, n) = counts(rows, object, &x.name(), k);
            rate_ci(f, n)
        })
    };
    let mut out: Vec<Vec<String>> = objects.iter().map(|o| line(o.clone(), Some(o))).collect();
    out.push(line("**all objects**".into(), None));
    table(&header, &out)
}

/// The paired-comparison table: per object and over every object, each of [`comparisons`].
pub fn paired_table(rows: &[TrialRow], objects: &[String], k: u32) -> String {
    let header = super::header(&[
        "object",
        "B vs A",
        "A",
        "B",
        "difference (points) [95 % CI]",
        "A only",
        "B only",
        "McNemar p",
        "verdict",
    ]);
    let mut out = Vec::new();
    let groups = objects
        .iter()
        .map(|o| (o.clone(), Some(o.as_str())))
        .chain(std::iter::once(("**all objects**".to_string(), None)));
    for (label, object) in groups {
        for (a, b) in comparisons() {
            let p = compare(rows, object, a, b, k);
            let (fa, na) = counts(rows, object, &a.name(), k);
            let (fb, nb) = counts(rows, object, &b.name(), k);
            out.push(vec![
                label.clone(),
                format!("{} vs {}", b.name(), a.name()),
                rate_ci(fa, na),
                rate_ci(fb, nb),
                diff_ci(&p),
                p.a_only.to_string(),
                p.b_only.to_string(),
                if p.n == 0 {
                    "–".into()
                } else {
                    p_text(p.ln_p())
                },
                if p.n == 0 {
                    "–".into()
                } else {
                    verdict_text(p.verdict()).into()
                },
            ]);
        }
    }
    table(&header, &out)
}

/// The support comparison of one set of rows at k: the success table with intervals, the rule
/// and the paired-comparison table. `rows` may hold only the four support sets at k (other
/// configurations are ignored); `objects` are the rows of the tables, in order.
pub fn support_comparison(rows: &[TrialRow], objects: &[String], k: u32) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Success rate per object and support set at k = {k}, with 95 % Wilson intervals (*all objects*: every object's trials together):\n");
    s += &success_table(rows, objects, k);
    let _ = writeln!(
        s,
        "\nPaired comparisons at k = {k} (level {ALPHA}). {RULE}\n"
    );
    s += &paired_table(rows, objects, k);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_formatted_as_the_report_shows_them() {
        assert_eq!(rate_ci(0, 0), "–");
        let (lo, hi) = wilson(1782, 3000);
        assert_eq!(
            rate_ci(1782, 3000),
            format!("59.4 % [{:.1}, {:.1}]", 100.0 * lo, 100.0 * hi)
        );
        assert_eq!(points(-0.0004), "+0.0");
        assert_eq!(points(0.1123), "+11.2");
        assert_eq!(points(-0.05), "-5.0");
        assert_eq!(p_text(0.0), "1.000");
        assert_eq!(p_text(0.032f64.ln()), "0.032");
        assert_eq!(p_text(3.2e-41f64.ln()), "3.2e-41");
        assert_eq!(p_text(9.99e-5f64.ln()), "1.0e-4");
        // Far below f64's range: 2^-40000 = 10^-12041.19980 = 6.31e-12042.
        assert_eq!(p_text(-40_000.0 * std::f64::consts::LN_2), "6.3e-12042");
    }
}
