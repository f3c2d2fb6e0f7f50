//! The per-object summary of the reach stage: rows, feasible share per support, top reasons.

use crate::placements::PlacementRow;
use crate::reach::ReachRow;
use regrasp_query::support::Support;
use std::collections::BTreeMap;
use std::fmt;

/// Row counts of one support.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SupportTally {
    /// Rows.
    pub rows: usize,
    /// Feasible rows.
    pub feasible: usize,
}

/// What one object's reach rows say.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReachSummary {
    /// Per support, in `Support::ALL` order.
    pub supports: [SupportTally; 3],
    /// Infeasible rows per reason.
    pub reasons: BTreeMap<String, usize>,
}

impl ReachSummary {
    /// Tallies `rows` (whose placements index `placements`).
    pub fn of(placements: &[PlacementRow], rows: &[ReachRow]) -> ReachSummary {
        let mut s = ReachSummary::default();
        for r in rows {
            let Some(p) = placements.get(r.placement.0 as usize) else {
                continue;
            };
            let t = &mut s.supports[p.support as usize];
            t.rows += 1;
            match &r.reason {
                None => t.feasible += 1,
                Some(why) => *s.reasons.entry(why.clone()).or_default() += 1,
            }
        }
        s
    }

    /// All rows.
    pub fn rows(&self) -> usize {
        self.supports.iter().map(|t| t.rows).sum()
    }

    /// The `n` most frequent reasons (ties by name), with their counts.
    pub fn top_reasons(&self, n: usize) -> Vec<(&str, usize)> {
        let mut v: Vec<(&str, usize)> =
            self.reasons.iter().map(|(k, c)| (k.as_str(), *c)).collect();
        v.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        v.truncate(n);
        v
    }
}

impl fmt::Display for ReachSummary {
    /// `N rows; feasible plane a/b (x %), pin ..., gripper ...; top: reason (share), ...`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pct = |a: usize, b: usize| {
            if b == 0 {
                0.0
            } else {
                100.0 * a as f64 / b as f64
            }
        };
        write!(f, "{:>7} rows; feasible", self.rows())?;
        for (s, t) in Support::ALL.iter().zip(&self.supports) {
            write!(
                f,
                " {s} {}/{} ({:.0} %)",
                t.feasible,
                t.rows,
                pct(t.feasible, t.rows)
            )?;
        }
        let top = self.top_reasons(3);
        if !top.is_empty() {
            f.write_str("; top failures:")?;
            for (i, (why, n)) in top.iter().enumerate() {
                let sep = if i == 0 { " " } else { ", " };
                write!(f, "{sep}{why} ({:.0} %)", pct(*n, self.rows()))?;
            }
        }
        Ok(())
    }
}
