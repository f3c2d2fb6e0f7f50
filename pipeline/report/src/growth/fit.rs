//! The log-log fit of a growth curve: `y = c x^slope` by least squares on (ln x, ln y), and the
//! extrapolation the runner uses to skip a point that would exceed its limits.

/// A power law fitted to a curve's points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerFit {
    /// The exponent: the slope of the curve on log-log axes (1: linear growth).
    pub slope: f64,
    /// `ln c`: the fitted line's value at x = 1.
    pub intercept: f64,
    /// The coefficient of determination of the fit in log space (1: the points lie on the line;
    /// 1 also when every y is the same).
    pub r2: f64,
    /// The points fitted (those with x and y finite and positive).
    pub points: usize,
}

impl PowerFit {
    /// The fitted y at `x`.
    pub fn at(&self, x: f64) -> f64 {
        (self.intercept + self.slope * x.ln()).exp()
    }
}

/// Fits `y = c x^slope` to the pairs whose x and y are finite and positive (the others, such as
/// a stage that did not run, are left out). `None` with fewer than two such points or when they
/// all have the same x.
pub fn loglog_fit(points: &[(f64, f64)]) -> Option<PowerFit> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let n = logs.len();
    if n < 2 {
        return None;
    }
    let mx = logs.iter().map(|p| p.0).sum::<f64>() / n as f64;
    let my = logs.iter().map(|p| p.1).sum::<f64>() / n as f64;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = logs.iter().map(|p| (p.1 - my).powi(2)).sum();
    // Relative to the spread of ln x itself, so that x values differing only by rounding count
    // as one.
    if sxx <= 1e-12 * (1.0 + mx * mx) {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = logs
        .iter()
        .map(|p| (p.1 - (intercept + slope * p.0)).powi(2))
        .sum();
    // Constant y (up to rounding) lies on its fitted line.
    let r2 = if syy > 1e-18 * (1.0 + my * my) {
        1.0 - sse / syy
    } else {
        1.0
    };
    Some(PowerFit {
        slope,
        intercept,
        r2,
        points: n,
    })
}

/// A cautious guess of y at `x` from the measured points with x below it: the power law through
/// the two largest of them, its slope at least 1 (a stage is not assumed to grow slower than
/// linearly), or the largest y itself with one point. `None` with no point.
pub fn extrapolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let mut below: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(px, py)| px.is_finite() && py.is_finite() && *px > 0.0 && *py > 0.0 && *px < x)
        .collect();
    below.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (x1, y1) = *below.last()?;
    let slope = match below.len() {
        1 => 1.0,
        n => {
            let (x0, y0) = below[n - 2];
            if x1 > x0 {
                ((y1 / y0).ln() / (x1 / x0).ln()).max(1.0)
            } else {
                1.0
            }
        }
    };
    Some(y1 * (x / x1).powf(slope))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_power_law_gives_its_exponent() {
        let pts: Vec<(f64, f64)> = [1e3, 5e3, 2e4, 1e5, 5e5]
            .iter()
            .map(|&x| (x, 3.0 * f64::powf(x, 1.5)))
            .collect();
        let f = loglog_fit(&pts).unwrap();
        assert!((f.slope - 1.5).abs() < 1e-9, "slope {}", f.slope);
        assert!((f.intercept - 3f64.ln()).abs() < 1e-6);
        assert!((f.r2 - 1.0).abs() < 1e-12);
        assert_eq!(f.points, 5);
        assert!((f.at(1e4) - 3e6).abs() < 1e-3 * 3e6);
    }

    #[test]
    fn linear_constant_and_quadratic_curves() {
        let line: Vec<(f64, f64)> = (1..6).map(|i| (i as f64, 0.2 * i as f64)).collect();
        assert!((loglog_fit(&line).unwrap().slope - 1.0).abs() < 1e-9);
        let flat: Vec<(f64, f64)> = (1..6).map(|i| (i as f64, 7.0)).collect();
        let f = loglog_fit(&flat).unwrap();
        assert!(f.slope.abs() < 1e-12);
        assert_eq!(f.r2, 1.0);
        let sq: Vec<(f64, f64)> = (1..6).map(|i| (i as f64, (i * i) as f64)).collect();
        assert!((loglog_fit(&sq).unwrap().slope - 2.0).abs() < 1e-9);
    }

    #[test]
    fn noisy_points_fit_below_one_r2() {
        let pts = [(1.0, 1.0), (2.0, 2.5), (4.0, 3.5), (8.0, 9.0)];
        let f = loglog_fit(&pts).unwrap();
        assert!(f.r2 < 1.0 && f.r2 > 0.8, "r2 {}", f.r2);
        assert!(f.slope > 0.8 && f.slope < 1.2, "slope {}", f.slope);
    }

    #[test]
    fn missing_and_degenerate_points_are_left_out() {
        // NaN (a stage that did not run) and zero are dropped; the rest is y = x.
        let pts = [
            (1.0, 1.0),
            (2.0, f64::NAN),
            (3.0, 0.0),
            (4.0, 4.0),
            (8.0, 8.0),
        ];
        let f = loglog_fit(&pts).unwrap();
        assert_eq!(f.points, 3);
        assert!((f.slope - 1.0).abs() < 1e-9);
        assert!(loglog_fit(&[(1.0, 1.0)]).is_none());
        assert!(loglog_fit(&[(2.0, 1.0), (2.0, 5.0)]).is_none());
        assert!(loglog_fit(&[]).is_none());
    }

    #[test]
    fn extrapolation_is_at_least_linear() {
        // Quadratic: kept.
        let q = [(1.0, 1.0), (2.0, 4.0)];
        assert!((extrapolate(&q, 4.0).unwrap() - 16.0).abs() < 1e-9);
        // Flat: taken as linear.
        let f = [(1.0, 5.0), (2.0, 5.0)];
        assert!((extrapolate(&f, 4.0).unwrap() - 10.0).abs() < 1e-9);
        // One point: linear; points at or above x are not used.
        assert!((extrapolate(&[(2.0, 3.0), (9.0, 1.0)], 4.0).unwrap() - 6.0).abs() < 1e-9);
        assert!(extrapolate(&[(5.0, 1.0)], 4.0).is_none());
        // The two largest below x decide, not the first.
        let p = [(1.0, 100.0), (2.0, 1.0), (4.0, 8.0)];
        assert!((extrapolate(&p, 8.0).unwrap() - 64.0).abs() < 1e-6);
    }
}
