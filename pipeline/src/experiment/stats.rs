//! Figures of the results: success rates, regrasps, latencies and failure reasons per object,
//! support set and k, and success over the task grid.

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
        if self.trials == 0 { 0.0 } else { self.found as f64 / self.trials as f64 }
    }

    /// Mean regrasps of the found plans (`None` when none was found).
    pub fn mean_regrasps(&self) -> Option<f64> {
        (self.found > 0).then(|| self.regrasps as f64 / self.found as f64)
    }
}

/// A key: (object, support set name, k).
pub type Key = (String, String, u32);

/// Tallies of every configuration in the rows.
pub fn tally(rows: &[TrialRow]) -> BTreeMap<Key, Tally> {
    let mut out: BTreeMap<Key, Tally> = BTreeMap::new();
    for r in rows {
        let t = out.entry((r.object.clone(), r.supports.clone(), r.k)).or_default();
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
    let median = if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) };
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
    for r in rows.iter().filter(|r| r.object == key.0 && r.supports == key.1 && r.k == key.2) {
        let (i, j) = (r.grid.0 as usize, r.grid.1 as usize);
        if i < nx as usize && j < ny as usize {
            counts[j][i].0 += 1;
            counts[j][i].1 += r.found as u32;
        }
    }
    counts.iter().map(|row| row.iter().map(|&(n, f)| (n > 0).then(|| f as f64 / n as f64)).collect()).collect()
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
            reason: if found { String::new() } else { "disconnected".into() },
            detail: String::new(),
            latency_us: latency,
            load_us: 0.0,
            search_us: 0.0,
            lazy_checks: 0,
            re_searches: 0,
            steps: 0,
            checked_ok: found,
            check_error: String::new(),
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
}
