//! Figures of the results: success rates, regrasps, latencies and failure reasons per object,
//! support set and k, and success over the task grid; and the statistics on them: the Wilson
//! interval of a success rate ([`wilson`]), paired comparisons of two configurations on the same
//! tasks ([`paired`], [`paired_rows`]: the difference with Newcombe's interval and the exact
//! McNemar test), and the interval of a difference between independent rates ([`independent`]).

use crate::artifacts::results::TrialRow;
use std::collections::BTreeMap;

/// The tally of one (object, support set, k).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Trials.
    pub trials: u32,
    /// Plans found.
    pub found: u32,
    /// Found plans that failed the independent checker.
    pub check_failed: u32,
    /// Sum of regrasps over found plans.
    pub regrasps: u64,
    /// Latencies (µs, warm cache), in trial order.
    pub latencies: Vec<f64>,
    /// Failures by reason code.
    pub reasons: BTreeMap<String, u32>,
}

impl Tally {
    /// Success rate in [0, 1] (0 without trials).
    pub fn success(&self) -> f64 {
        if self.trials == 0 {
            0.0
        } else {
            self.found as f64 / self.trials as f64
        }
    }

    /// Mean regrasps of the found plans (`None` when none was found).
    pub fn mean_regrasps(&self) -> Option<f64> {
        (self.found > 0).then(|| self.regrasps as f64 / self.found as f64)
    }

    /// The 95 % Wilson interval of the success rate ([`wilson`]).
    pub fn interval(&self) -> (f64, f64) {
        wilson(self.found as u64, self.trials as u64)
    }
}

/// A key: (object, support set name, k).
pub type Key = (String, String, u32);

/// Tallies of every configuration in the rows.
pub fn tally(rows: &[TrialRow]) -> BTreeMap<Key, Tally> {
    let mut out: BTreeMap<Key, Tally> = BTreeMap::new();
    for r in rows {
        let t = out
            .entry((r.object.clone(), r.supports.clone(), r.k))
            .or_default();
        t.trials += 1;
        if r.found {
            t.found += 1;
            t.regrasps += r.regrasps.unwrap_or(0) as u64;
            t.check_failed += (!r.checked_ok) as u32;
        } else {
            *t.reasons.entry(r.reason.clone()).or_default() += 1;
        }
        t.latencies.push(r.latency_us);
    }
    out
}

/// Median and mean of values (NaN for none).
pub fn median_mean(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    };
    (median, v.iter().sum::<f64>() / n as f64)
}

/// The value at quantile `q` in [0, 1] (nearest rank; NaN for none).
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() as f64 - 1.0) * q.clamp(0.0, 1.0)).round() as usize]
}

/// Success per grid square for one (object, support set, k): `map[j][i]` is the found share of
/// the trials at square (i, j), `None` where no trial ran.
pub fn grid_success(rows: &[TrialRow], key: &Key, nx: u32, ny: u32) -> Vec<Vec<Option<f64>>> {
    let mut counts = vec![vec![(0u32, 0u32); nx as usize]; ny as usize];
    for r in rows
        .iter()
        .filter(|r| r.object == key.0 && r.supports == key.1 && r.k == key.2)
    {
        let (i, j) = (r.grid.0 as usize, r.grid.1 as usize);
        if i < nx as usize && j < ny as usize {
            counts[j][i].0 += 1;
            counts[j][i].1 += r.found as u32;
        }
    }
    counts
        .iter()
        .map(|row| {
            row.iter()
                .map(|&(n, f)| (n > 0).then(|| f as f64 / n as f64))
                .collect()
        })
        .collect()
}

/// The normal quantile of a two-sided 95 % interval, Φ⁻¹(0.975).
pub const Z95: f64 = 1.959963984540054;

/// The significance level of the report's verdicts.
pub const ALPHA: f64 = 0.05;

/// The 95 % Wilson score interval of a proportion `successes / n` (Wilson 1927; method 3 of
/// Newcombe 1998, "Two-sided confidence intervals for the single proportion"), in [0, 1]: the
/// proportions π with |p̂ − π| ≤ z·√(π(1 − π)/n). `n = 0` gives (0, 1).
///
/// Panics when `successes > n`.
pub fn wilson(successes: u64, n: u64) -> (f64, f64) {
    assert!(
        successes <= n,
        "wilson: {successes} successes of {n} trials"
    );
    if n == 0 {
        return (0.0, 1.0);
    }
    let (nf, z2) = (n as f64, Z95 * Z95);
    let p = successes as f64 / nf;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = Z95 * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
    // At 0 and n successes the bound is exactly 0 (1); rounding would leave a few ulps.
    let lo = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if successes == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// A paired comparison of two configurations A and B on the same tasks.
#[derive(Clone, Debug, PartialEq)]
pub struct Paired {
    /// Pairs (tasks run under both).
    pub n: u64,
    /// Pairs where only A succeeded.
    pub a_only: u64,
    /// Pairs where only B succeeded.
    pub b_only: u64,
    /// rate(B) − rate(A) = (b_only − a_only) / n (0 without pairs).
    pub diff: f64,
    /// The 95 % interval of the difference: Newcombe's hybrid score method 10 for paired data
    /// ([`paired_counts`]); (−1, 1) without pairs.
    pub ci: (f64, f64),
    /// The exact two-sided McNemar test ([`mcnemar_ln_p`]): 1 without discordant pairs.
    pub p_value: f64,
}

/// How B compares with A at the level [`ALPHA`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// McNemar p < α and B succeeds more often.
    Beats,
    /// Not significant (p ≥ α).
    Ties,
    /// McNemar p < α and A succeeds more often.
    Loses,
}

impl Paired {
    /// B against A: beats or loses only when the McNemar p is below [`ALPHA`], else ties.
    pub fn verdict(&self) -> Verdict {
        if self.p_value >= ALPHA || self.a_only == self.b_only {
            Verdict::Ties
        } else if self.b_only > self.a_only {
            Verdict::Beats
        } else {
            Verdict::Loses
        }
    }

    /// The natural logarithm of the McNemar p-value, which keeps its value where `p_value`
    /// underflows to 0 (below about 1e-308).
    pub fn ln_p(&self) -> f64 {
        mcnemar_ln_p(self.a_only, self.b_only)
    }
}

/// Pairs A and B task by task: `a[i]` and `b[i]` say whether task i succeeded under A and under
/// B. Panics when the slices have different lengths (they would not be paired).
pub fn paired(a: &[bool], b: &[bool]) -> Paired {
    assert_eq!(
        a.len(),
        b.len(),
        "paired: {} tasks under A, {} under B",
        a.len(),
        b.len()
    );
    let mut c = [0u64; 4];
    for (&x, &y) in a.iter().zip(b) {
        c[(x as usize) << 1 | y as usize] += 1;
    }
    // c[0b11]: both, c[0b10]: A only, c[0b01]: B only, c[0b00]: neither.
    paired_counts(c[3], c[2], c[1], c[0])
}

/// The paired comparison from the four cells of the paired table: tasks where both succeeded,
/// only A, only B, neither.
///
/// The interval is Newcombe's method 10 (R. G. Newcombe, "Improved confidence intervals for the
/// difference between binomial proportions based on paired data", Stat Med 17:2635, 1998): the
/// Wilson intervals (l₁, u₁) of rate(B) = p₁ and (l₂, u₂) of rate(A) = p₂ combined as
/// θ̂ − √((p₁ − l₁)² − 2φ(p₁ − l₁)(u₂ − p₂) + (u₂ − p₂)²) to
/// θ̂ + √((u₁ − p₁)² − 2φ(u₁ − p₁)(p₂ − l₂) + (p₂ − l₂)²), θ̂ = p₁ − p₂, with φ the correlation of
/// the paired table, its numerator (both · neither − A only · B only) replaced by 0 when in
/// (0, n/2], lowered by n/2 above it, and φ = 0 when a margin is empty (Newcombe's correction).
pub fn paired_counts(both: u64, a_only: u64, b_only: u64, neither: u64) -> Paired {
    let n = both + a_only + b_only + neither;
    let p_value = mcnemar_ln_p(a_only, b_only).exp().min(1.0);
    if n == 0 {
        return Paired {
            n,
            a_only,
            b_only,
            diff: 0.0,
            ci: (-1.0, 1.0),
            p_value,
        };
    }
    let nf = n as f64;
    let (sb, sa) = (both + b_only, both + a_only);
    let (p1, p2) = (sb as f64 / nf, sa as f64 / nf);
    let ((l1, u1), (l2, u2)) = (wilson(sb, n), wilson(sa, n));
    let diff = (b_only as f64 - a_only as f64) / nf;
    // Margins of the table with rows B (success, failure) and columns A (success, failure).
    let margins = [sb, a_only + neither, sa, b_only + neither];
    let phi = if margins.contains(&0) {
        0.0
    } else {
        let num = both as f64 * neither as f64 - a_only as f64 * b_only as f64;
        let num = if num > nf / 2.0 {
            num - nf / 2.0
        } else if num < 0.0 {
            num
        } else {
            0.0
        };
        num / margins.iter().map(|&m| (m as f64).sqrt()).product::<f64>()
    };
    let root = |x: f64, y: f64| (x * x - 2.0 * phi * x * y + y * y).max(0.0).sqrt();
    let lo = diff - root(p1 - l1, u2 - p2);
    let hi = diff + root(u1 - p1, p2 - l2);
    Paired {
        n,
        a_only,
        b_only,
        diff,
        ci: (lo.max(-1.0), hi.min(1.0)),
        p_value,
    }
}

/// The natural logarithm of the exact two-sided McNemar p-value: with N = a_only + b_only
/// discordant pairs and X ~ Bin(N, 1/2), p = min(1, 2·P[X ≤ min(a_only, b_only)]); 0 (p = 1)
/// without discordant pairs. Summed in log space from the largest term P[X = min] down, so it
/// neither underflows nor overflows for any counts (a million discordant pairs included).
pub fn mcnemar_ln_p(a_only: u64, b_only: u64) -> f64 {
    let n = a_only + b_only;
    let m = a_only.min(b_only);
    // 2·m ≥ n: m = n/2, where P[X ≤ m] ≥ 1/2 and p = 1.
    if 2 * m >= n {
        return 0.0;
    }
    // ln C(n, m) = Σᵢ ln((n − m + i) / i), i = 1..m.
    let ln_choose: f64 = (1..=m).map(|i| ((n - m + i) as f64 / i as f64).ln()).sum();
    let ln_top = ln_choose - n as f64 * std::f64::consts::LN_2;
    // P[X = j − 1] / P[X = j] = j / (n − j + 1) < 1 for j ≤ m < n/2: the terms fall from j = m.
    let (mut term, mut sum) = (1.0f64, 1.0f64);
    for j in (1..=m).rev() {
        term *= j as f64 / (n - j + 1) as f64;
        sum += term;
        if term < sum * 1e-18 {
            break;
        }
    }
    (std::f64::consts::LN_2 + ln_top + sum.ln()).min(0.0)
}

/// The difference rate(B) − rate(A) of two independent rates (successes, trials) and its 95 %
/// interval by Newcombe's hybrid score method 10 for independent proportions (Newcombe 1998,
/// "Interval estimation for the difference between independent proportions", Stat Med 17:873):
/// the paired formula with φ = 0. Used between objects, whose tasks differ. A configuration
/// without trials gives (0, (−1, 1)).
pub fn independent(a: (u64, u64), b: (u64, u64)) -> (f64, (f64, f64)) {
    if a.1 == 0 || b.1 == 0 {
        return (0.0, (-1.0, 1.0));
    }
    let (p1, p2) = (b.0 as f64 / b.1 as f64, a.0 as f64 / a.1 as f64);
    let ((l1, u1), (l2, u2)) = (wilson(b.0, b.1), wilson(a.0, a.1));
    let diff = p1 - p2;
    let lo = diff - ((p1 - l1).powi(2) + (u2 - p2).powi(2)).sqrt();
    let hi = diff + ((u1 - p1).powi(2) + (p2 - l2).powi(2)).sqrt();
    (diff, (lo.max(-1.0), hi.min(1.0)))
}

/// Pairs the trials of configuration A = (support set name, k) with those of B by task: the key
/// (object, grid square, trial number), which with the study's seed fixes the task. `object`:
/// one object, or `None` for every object together. Tasks run under only one of the two are
/// left out (`n` counts the pairs). Panics when a configuration has two rows for one task (rows
/// of two studies mixed together).
pub fn paired_rows(
    rows: &[TrialRow],
    object: Option<&str>,
    a: (&str, u32),
    b: (&str, u32),
) -> Paired {
    type TaskKey<'r> = (&'r str, (u32, u32), u32);
    let mine = |r: &&TrialRow, c: (&str, u32)| {
        r.supports == c.0 && r.k == c.1 && object.is_none_or(|o| r.object == o)
    };
    let mut of_a: BTreeMap<TaskKey, bool> = BTreeMap::new();
    for r in rows.iter().filter(|r| mine(r, a)) {
        let dup = of_a.insert((r.object.as_str(), r.grid, r.trial), r.found);
        assert!(
            dup.is_none(),
            "paired_rows: two rows of {} / {} / k = {} for square {:?} trial {}",
            r.object,
            a.0,
            a.1,
            r.grid,
            r.trial
        );
    }
    let mut seen: BTreeMap<TaskKey, ()> = BTreeMap::new();
    let mut c = [0u64; 4];
    for r in rows.iter().filter(|r| mine(r, b)) {
        let key = (r.object.as_str(), r.grid, r.trial);
        assert!(
            seen.insert(key, ()).is_none(),
            "paired_rows: two rows of {} / {} / k = {} for square {:?} trial {}",
            r.object,
            b.0,
            b.1,
            r.grid,
            r.trial
        );
        if let Some(&x) = of_a.get(&key) {
            c[(x as usize) << 1 | r.found as usize] += 1;
        }
    }
    paired_counts(c[3], c[2], c[1], c[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(object: &str, found: bool, regrasps: u32, grid: (u32, u32), latency: f64) -> TrialRow {
        TrialRow {
            object: object.into(),
            supports: "plane".into(),
            k: 24,
            grid,
            position: (0.0, 0.0),
            trial: 0,
            start: (0, 0.0),
            goal: (0, 0.0),
            found,
            regrasps: found.then_some(regrasps),
            reason: if found {
                String::new()
            } else {
                "disconnected".into()
            },
            detail: String::new(),
            latency_us: latency,
            load_us: 0.0,
            search_us: 0.0,
            lazy_checks: 0,
            re_searches: 0,
            steps: 0,
            checked_ok: found,
            check_error: String::new(),
            transit_us: 0.0,
            transit_failures: 0,
            planned_transits: 0,
            execution_time_s: found.then_some(10.0),
        }
    }

    #[test]
    fn tallies_rates_and_grid_shares_count_what_they_say() {
        let rows = vec![
            row("a", true, 2, (0, 0), 10.0),
            row("a", false, 0, (0, 0), 30.0),
            row("a", true, 0, (1, 0), 20.0),
            row("b", false, 0, (1, 1), 5.0),
        ];
        let t = tally(&rows);
        let a = &t[&("a".to_string(), "plane".to_string(), 24)];
        assert_eq!((a.trials, a.found, a.check_failed), (3, 2, 0));
        assert!((a.success() - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(a.mean_regrasps(), Some(1.0));
        assert_eq!(a.reasons["disconnected"], 1);
        let b = &t[&("b".to_string(), "plane".to_string(), 24)];
        assert_eq!((b.success(), b.mean_regrasps()), (0.0, None));
        assert_eq!(median_mean(&a.latencies), (20.0, 20.0));
        assert_eq!(median_mean(&[1.0, 2.0, 3.0, 10.0]), (2.5, 4.0));
        assert_eq!(quantile(&[5.0, 1.0, 3.0], 1.0), 5.0);
        let map = grid_success(&rows, &("a".into(), "plane".into(), 24), 2, 2);
        assert_eq!(map, vec![vec![Some(0.5), Some(1.0)], vec![None, None]]);
    }

    /// ln n! by Stirling's series (n ≥ 10; exact table below): independent of the product of
    /// ratios that `mcnemar_ln_p` uses.
    fn ln_factorial(n: u64) -> f64 {
        if n < 10 {
            return (1..=n).map(|i| (i as f64).ln()).sum();
        }
        let x = n as f64;
        x * x.ln() - x + 0.5 * (2.0 * std::f64::consts::PI * x).ln() + 1.0 / (12.0 * x)
            - 1.0 / (360.0 * x.powi(3))
            + 1.0 / (1260.0 * x.powi(5))
    }

    /// ln P[X ≤ m], X ~ Bin(n, 1/2), summing every term from 0 up by log-sum-exp.
    fn ln_cdf_half(n: u64, m: u64) -> f64 {
        let ln = |i: u64| {
            ln_factorial(n)
                - ln_factorial(i)
                - ln_factorial(n - i)
                - n as f64 * std::f64::consts::LN_2
        };
        let terms: Vec<f64> = (0..=m).map(ln).collect();
        let top = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        top + terms.iter().map(|t| (t - top).exp()).sum::<f64>().ln()
    }

    #[test]
    fn wilson_matches_newcombe_1998_examples_and_solves_the_score_equation() {
        // Newcombe (1998), "Two-sided confidence intervals for the single proportion: comparison
        // of seven methods", Stat Med 17:857, Table I, method 3 (score interval without
        // continuity correction), examples (a) to (d), to 4 decimals.
        for (s, n, lo, hi) in [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ] {
            let (l, h) = wilson(s, n);
            assert!(
                (l - lo).abs() < 5e-5 && (h - hi).abs() < 5e-5,
                "{s}/{n}: ({l:.5}, {h:.5}) against ({lo}, {hi})"
            );
        }
        // Independently: the bounds are the roots of (p̂ − π)² = z² π (1 − π) / n, a quadratic
        // (1 + z²/n) π² − (2 p̂ + z²/n) π + p̂² = 0, solved here by the other form of its roots.
        let z2 = Z95 * Z95;
        for n in [1u64, 2, 7, 20, 29, 148, 263, 3000, 24000] {
            for s in [0, 1, n / 3, n / 2, n - 1, n] {
                let (nf, p) = (n as f64, s as f64 / n as f64);
                let (a, b, c) = (1.0 + z2 / nf, -(2.0 * p + z2 / nf), p * p);
                let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
                // Roots as 2c / (−b ± √disc) (no cancellation for the small root).
                let (r_lo, r_hi) = if c > 0.0 {
                    (2.0 * c / (-b + disc), (-b + disc) / (2.0 * a))
                } else {
                    (0.0, -b / a)
                };
                let (l, h) = wilson(s, n);
                assert!(
                    (l - r_lo).abs() < 1e-12 && (h - r_hi.min(1.0)).abs() < 1e-12,
                    "{s}/{n}: ({l}, {h}) against ({r_lo}, {r_hi})"
                );
                assert!((0.0..=p).contains(&l) && (p..=1.0).contains(&h), "{s}/{n}");
                // The score statistic is z at an inner bound.
                for bound in [l, h].into_iter().filter(|b| *b > 0.0 && *b < 1.0) {
                    let score = (p - bound).abs() / (bound * (1.0 - bound) / nf).sqrt();
                    assert!(
                        (score - Z95).abs() < 1e-6,
                        "{s}/{n}: score {score} at {bound}"
                    );
                }
            }
        }
        assert_eq!(wilson(0, 0), (0.0, 1.0));
        // More trials at the same rate: a narrower interval.
        let width = |s: u64, n: u64| wilson(s, n).1 - wilson(s, n).0;
        assert!(width(3000, 6000) < width(300, 600) && width(300, 600) < width(30, 60));
    }

    #[test]
    fn mcnemar_is_the_exact_binomial_sum_symmetric_and_finite_for_large_counts() {
        // Brute force with exact integers: p = min(1, 2 Σ_{i ≤ m} C(N, i) / 2^N).
        for n in 0u64..=80 {
            let mut choose = vec![1u128; n as usize + 1];
            for i in 1..=n as usize {
                choose[i] = choose[i - 1] * (n as u128 - i as u128 + 1) / i as u128;
            }
            for a in 0..=n {
                let b = n - a;
                let m = a.min(b) as usize;
                let tail: u128 = choose[..=m].iter().sum();
                let exact = if n == 0 {
                    1.0
                } else {
                    ((2 * tail) as f64 / 2f64.powi(n as i32)).min(1.0)
                };
                let p = mcnemar_ln_p(a, b).exp();
                assert!(
                    (p - exact).abs() <= 1e-12 * exact,
                    "a {a}, b {b}: {p} against {exact}"
                );
                assert_eq!(mcnemar_ln_p(a, b), mcnemar_ln_p(b, a));
                assert_eq!(
                    paired_counts(3, a, b, 4).p_value,
                    paired_counts(3, b, a, 4).p_value
                );
            }
        }
        // 1 against 7 discordant pairs: 2 (1 + 8) / 256.
        assert!((paired_counts(10, 1, 7, 10).p_value - 18.0 / 256.0).abs() < 1e-15);
        // Tens of thousands of discordant pairs: finite, against a log-sum-exp of every term with
        // Stirling's factorials.
        for (a, b) in [
            (10_000u64, 12_000u64),
            (25_000, 25_500),
            (1_000, 60_000),
            (30_000, 29_000),
        ] {
            let ln_p = mcnemar_ln_p(a, b);
            let reference = (std::f64::consts::LN_2 + ln_cdf_half(a + b, a.min(b))).min(0.0);
            assert!(
                ln_p.is_finite() && (ln_p - reference).abs() < 1e-8 * reference.abs().max(1.0),
                "({a}, {b}): {ln_p} against {reference}"
            );
        }
        // No discordant pair in the other direction: p = 2 · 2^−N exactly, far below f64's range
        // for N = 40,000, where only the logarithm keeps the value.
        let ln_p = mcnemar_ln_p(0, 40_000);
        assert!(
            (ln_p - (1.0 - 40_000.0) * std::f64::consts::LN_2).abs() < 1e-9,
            "{ln_p}"
        );
        let p = paired_counts(0, 0, 40_000, 0);
        assert_eq!((p.p_value, p.verdict()), (0.0, Verdict::Beats));
        assert_eq!(mcnemar_ln_p(20_000, 20_000), 0.0);
        assert_eq!(mcnemar_ln_p(0, 0), 0.0);
        // More imbalance: a smaller p.
        let ps: Vec<f64> = (0..10)
            .map(|d| mcnemar_ln_p(500 - d * 10, 500 + d * 10))
            .collect();
        assert!(ps.windows(2).all(|w| w[1] < w[0]), "{ps:?}");
    }

    #[test]
    fn paired_interval_matches_newcombe_1998_table_iii_and_behaves() {
        // Newcombe (1998), "Improved confidence intervals for the difference between binomial
        // proportions based on paired data", Stat Med 17:2635, Table III, method 10: cells
        // (e, f, g, h) = (both, first only, second only, neither), θ = (f − g) / n. Here the
        // first is B (f = B only) and the second A.
        let table = [
            (36, 12, 2, 0, 0.0569, 0.3404),
            (20, 12, 2, 16, 0.0562, 0.3292),
            (18, 12, 2, 18, 0.0562, 0.3290),
            (36, 14, 0, 0, 0.1528, 0.4167),
            (35, 14, 0, 1, 0.1461, 0.4175),
            (18, 14, 0, 18, 0.1441, 0.3963),
            (2, 97, 1, 0, 0.8721, 0.9854),
            (1, 97, 1, 1, 0.8736, 0.9850),
        ];
        // Every limit agrees to the 4 printed decimals (within 5e-5) but the lower one of the last
        // example: 0.873672 here, 0.8736 as we have the table (a rounding or a misprint of
        // 0.8737); it is held to 1e-4.
        for (i, (e, f, g, h, lo, hi)) in table.into_iter().enumerate() {
            let p = paired_counts(e, g, f, h);
            assert!((p.diff - (f as f64 - g as f64) / (e + f + g + h) as f64).abs() < 1e-15);
            let tol_lo = if i == 7 { 1e-4 } else { 5e-5 };
            assert!(
                (p.ci.0 - lo).abs() < tol_lo && (p.ci.1 - hi).abs() < 5e-5,
                "({e}, {f}, {g}, {h}): {:?} against ({lo}, {hi})",
                p.ci
            );
        }
        // From the task vectors: the same as from the counts.
        let a = [true, true, false, false, true, false, true, true];
        let b = [true, false, true, true, true, false, true, false];
        let p = paired(&a, &b);
        assert_eq!(p, paired_counts(3, 2, 2, 1));
        assert_eq!((p.n, p.diff, p.verdict()), (8, 0.0, Verdict::Ties));
        // Symmetric in A and B, contains the difference, narrower with more pairs.
        for (both, ao, bo, ne) in [
            (10u64, 3u64, 9u64, 5u64),
            (0, 0, 4, 0),
            (50, 1, 0, 2),
            (5, 5, 5, 5),
            (0, 7, 0, 0),
        ] {
            let (ab, ba) = (
                paired_counts(both, ao, bo, ne),
                paired_counts(both, bo, ao, ne),
            );
            assert!(
                (ab.diff + ba.diff).abs() < 1e-15
                    && (ab.ci.0 + ba.ci.1).abs() < 1e-12
                    && (ab.ci.1 + ba.ci.0).abs() < 1e-12,
                "{ab:?} {ba:?}"
            );
            assert!(
                ab.ci.0 <= ab.diff && ab.diff <= ab.ci.1 && ab.ci.0 >= -1.0 && ab.ci.1 <= 1.0,
                "{ab:?}"
            );
            let mut width = f64::INFINITY;
            for scale in [1, 4, 16, 64] {
                let q = paired_counts(both * scale, ao * scale, bo * scale, ne * scale);
                assert!((q.diff - ab.diff).abs() < 1e-12);
                assert!(q.ci.1 - q.ci.0 < width, "scale {scale}: {q:?}");
                width = q.ci.1 - q.ci.0;
            }
        }
        let empty = paired(&[], &[]);
        assert_eq!(
            (empty.n, empty.diff, empty.ci, empty.p_value),
            (0, 0.0, (-1.0, 1.0), 1.0)
        );
    }

    #[test]
    #[should_panic(expected = "paired: 2 tasks under A, 1 under B")]
    fn paired_refuses_unequal_lengths() {
        paired(&[true, false], &[true]);
    }

    /// Seeded draws of n pairs from cell probabilities (both, A only, B only, neither).
    fn draw(rng: &mut regrasp_query::rng::SplitMix64, n: u64, probs: [f64; 4]) -> [u64; 4] {
        let mut c = [0u64; 4];
        for _ in 0..n {
            let u = rng.next_f64();
            let mut acc = 0.0;
            let cell = probs.iter().position(|&q| {
                acc += q;
                u < acc
            });
            c[cell.unwrap_or(3)] += 1;
        }
        c
    }

    #[test]
    fn paired_interval_covers_the_true_difference_and_mcnemar_keeps_its_level_in_simulation() {
        let mut rng = regrasp_query::rng::SplitMix64::new(20240515);
        // (both, A only, B only, neither): a study-like mix of concordant and discordant pairs.
        let cases = [
            [0.50, 0.10, 0.20, 0.20],
            [0.80, 0.02, 0.10, 0.08],
            [0.30, 0.05, 0.05, 0.60],
            [0.60, 0.00, 0.15, 0.25],
            [0.05, 0.30, 0.40, 0.25],
        ];
        const SIMS: u32 = 2000;
        for probs in cases {
            let theta = probs[2] - probs[1];
            for n in [40u64, 150, 600] {
                let (mut covered, mut rejected) = (0u32, 0u32);
                for _ in 0..SIMS {
                    let c = draw(&mut rng, n, probs);
                    let p = paired_counts(c[0], c[1], c[2], c[3]);
                    covered += (p.ci.0 <= theta && theta <= p.ci.1) as u32;
                    rejected += (p.p_value < ALPHA) as u32;
                }
                let coverage = covered as f64 / SIMS as f64;
                assert!(coverage >= 0.93, "{probs:?}, n {n}: coverage {coverage}");
                // Without a difference the exact test rejects at most about α (it is conservative).
                if theta == 0.0 {
                    assert!(
                        (rejected as f64 / SIMS as f64) < ALPHA + 0.01,
                        "{probs:?}, n {n}: {rejected} rejections"
                    );
                }
            }
        }
    }

    #[test]
    fn the_independent_difference_matches_newcombe_1998_and_covers_in_simulation() {
        // Newcombe (1998), "Interval estimation for the difference between independent
        // proportions: comparison of eleven methods", Stat Med 17:873, method 10, example (a):
        // 56/70 − 48/80.
        let (d, (lo, hi)) = independent((48, 80), (56, 70));
        assert!((d - (0.8 - 0.6)).abs() < 1e-15);
        assert!(
            (lo - 0.0524).abs() < 5e-5 && (hi - 0.3339).abs() < 5e-5,
            "({lo}, {hi})"
        );
        let (d2, (lo2, hi2)) = independent((56, 70), (48, 80));
        assert!((d + d2).abs() < 1e-15 && (lo + hi2).abs() < 1e-15 && (hi + lo2).abs() < 1e-15);
        assert_eq!(independent((0, 0), (3, 5)), (0.0, (-1.0, 1.0)));
        let mut rng = regrasp_query::rng::SplitMix64::new(7);
        let (pa, pb, n) = (0.55, 0.7, 200u64);
        let mut covered = 0;
        for _ in 0..2000 {
            let sa = (0..n).filter(|_| rng.next_f64() < pa).count() as u64;
            let sb = (0..n).filter(|_| rng.next_f64() < pb).count() as u64;
            let (_, (l, h)) = independent((sa, n), (sb, n));
            covered += (l <= pb - pa && pb - pa <= h) as u32;
        }
        assert!(covered >= 1860, "{covered} of 2000");
    }

    #[test]
    fn paired_rows_pair_trials_by_task_across_configurations() {
        let mut rows = Vec::new();
        let mut a = Vec::new();
        let mut b = Vec::new();
        let mut rng = regrasp_query::rng::SplitMix64::new(3);
        for object in ["x", "y"] {
            for i in 0..4u32 {
                for t in 0..3u32 {
                    let (fa, fb) = (rng.next_f64() < 0.4, rng.next_f64() < 0.7);
                    let mut ra = row(object, fa, 0, (i, 0), 1.0);
                    ra.trial = t;
                    let mut rb = TrialRow {
                        supports: "plane+pin".into(),
                        found: fb,
                        ..ra.clone()
                    };
                    rb.k = 24;
                    rows.push(ra);
                    rows.push(rb);
                    if object == "x" {
                        a.push(fa);
                        b.push(fb);
                    }
                }
            }
        }
        // A task run only under B, and another k of A: neither is paired.
        rows.push(TrialRow {
            supports: "plane+pin".into(),
            trial: 9,
            ..row("x", true, 0, (0, 0), 1.0)
        });
        rows.push(TrialRow {
            k: 4,
            ..row("x", false, 0, (0, 0), 1.0)
        });
        rows.reverse();
        let got = paired_rows(&rows, Some("x"), ("plane", 24), ("plane+pin", 24));
        assert_eq!(got, paired(&a, &b));
        let all = paired_rows(&rows, None, ("plane", 24), ("plane+pin", 24));
        assert_eq!(all.n, 24);
        // The paired difference is the difference of the two rates on the paired trials.
        let rate = |s: &str, o: &str| {
            rows.iter()
                .filter(|r| r.supports == s && r.k == 24 && r.object == o && r.trial < 3)
                .filter(|r| r.found)
                .count() as f64
                / 12.0
        };
        assert!((got.diff - (rate("plane+pin", "x") - rate("plane", "x"))).abs() < 1e-12);
    }

    #[test]
    #[should_panic(expected = "two rows of x / plane / k = 24")]
    fn paired_rows_refuse_two_rows_of_one_task() {
        let rows = vec![
            row("x", true, 0, (0, 0), 1.0),
            row("x", false, 0, (0, 0), 1.0),
        ];
        paired_rows(&rows, None, ("plane", 24), ("plane", 0));
    }
}
