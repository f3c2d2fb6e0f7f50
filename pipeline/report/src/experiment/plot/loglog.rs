//! Curves on log-log axes (the growth curves of `growth`): both axes logarithmic, a grid line and
//! label at every power of ten (and at 2 and 5 times it when the range spans few decades), a dot
//! per point (joined by lines, or a scatter), and a grey dotted reference of slope 1 (linear growth) through the
//! first curve's first point.

use super::figure::{Anchor, Colour, Figure, Item};

/// One curve: (x, y) points, both positive (others are left out), in x order.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend label.
    pub name: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: Colour,
    /// Whether the points are joined by lines (false: a scatter of dots).
    pub join: bool,
}

/// A few distinct colours for the curves, in order.
pub const PALETTE: [Colour; 8] = [
    Colour(31, 119, 180),
    Colour(214, 39, 40),
    Colour(44, 160, 44),
    Colour(148, 103, 189),
    Colour(255, 127, 14),
    Colour(140, 86, 75),
    Colour(23, 190, 207),
    Colour(127, 127, 127),
];

/// A logarithmic axis over [10^lo, 10^hi] mapped to [a, b] px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogAxis {
    /// Lowest decade exponent.
    pub lo: f64,
    /// Highest decade exponent (above `lo`).
    pub hi: f64,
    /// Pixel at 10^lo.
    pub a: f64,
    /// Pixel at 10^hi.
    pub b: f64,
}

impl LogAxis {
    /// The decades covering `values` (positive finite ones; [0, 1] when there are none).
    pub fn covering(values: impl Iterator<Item = f64>, a: f64, b: f64) -> LogAxis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && *v > 0.0) {
            lo = lo.min(v.log10());
            hi = hi.max(v.log10());
        }
        if !lo.is_finite() {
            return LogAxis {
                lo: 0.0,
                hi: 1.0,
                a,
                b,
            };
        }
        let (mut lo, hi) = ((lo + 1e-9).floor(), (hi - 1e-9).ceil());
        if hi <= lo {
            lo = hi - 1.0;
        }
        LogAxis { lo, hi, a, b }
    }

    /// The pixel of value `v` (> 0).
    pub fn px(&self, v: f64) -> f64 {
        self.a + (self.b - self.a) * (v.log10() - self.lo) / (self.hi - self.lo)
    }

    /// The tick values: every power of ten, and 2 and 5 times it when the axis spans at most
    /// three decades.
    pub fn ticks(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let fine = self.hi - self.lo <= 3.0;
        let mut e = self.lo as i32;
        while e as f64 <= self.hi {
            let p = 10f64.powi(e);
            out.push(p);
            if fine && (e as f64) < self.hi {
                out.push(2.0 * p);
                out.push(5.0 * p);
            }
            e += 1;
        }
        out
    }
}

/// A tick label: 1, 20, 500, 1k, 20k, 1M, 0.01, 0.2, ...
pub fn tick_label(v: f64) -> String {
    let trim = |x: f64| {
        let s = format!("{x:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    if v >= 1e6 {
        format!("{}M", trim(v / 1e6))
    } else if v >= 1e3 {
        format!("{}k", trim(v / 1e3))
    } else if v >= 1.0 {
        trim(v)
    } else {
        let digits = (-v.log10()).ceil().max(1.0) as usize;
        format!("{v:.digits$}")
    }
}

/// A log-log chart of `curves`; `note` (may be empty) is printed under the x axis title.
pub fn loglog_chart(
    title: &str,
    x_title: &str,
    y_title: &str,
    curves: &[Curve],
    note: &str,
) -> Figure {
    let mut fig = Figure::new(900, 520);
    let (left, top, width, height) = (80.0, 56.0, 560.0, 380.0);
    fig.text(450.0, 20.0, title, 16.0, Anchor::Middle);
    let all = || curves.iter().flat_map(|c| c.points.iter().copied());
    let xs = LogAxis::covering(all().map(|p| p.0), left, left + width);
    let ys = LogAxis::covering(all().map(|p| p.1), top + height, top);
    for t in xs.ticks() {
        let x = xs.px(t);
        fig.line((x, top), (x, top + height), Colour::LIGHT, 1.0);
        fig.text(x, top + height + 14.0, tick_label(t), 12.0, Anchor::Middle);
    }
    for t in ys.ticks() {
        let y = ys.px(t);
        fig.line((left, y), (left + width, y), Colour::LIGHT, 1.0);
        fig.text(left - 6.0, y, tick_label(t), 12.0, Anchor::End);
    }
    fig.items.push(Item::Line {
        points: vec![
            (left, top),
            (left, top + height),
            (left + width, top + height),
        ],
        colour: Colour::BLACK,
        width: 1.0,
    });
    fig.text(left, top - 14.0, y_title, 12.0, Anchor::Start);
    fig.text(
        left + width / 2.0,
        top + height + 36.0,
        x_title,
        13.0,
        Anchor::Middle,
    );
    if !note.is_empty() {
        fig.text(left, top + height + 58.0, note, 11.0, Anchor::Start);
    }
    let inside = |(x, y): (f64, f64)| x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0;
    // The slope-1 reference: dots along y = y0 x / x0 within the plot area.
    if let Some(&(x0, y0)) = curves
        .iter()
        .find_map(|c| c.points.iter().find(|p| inside(**p)))
    {
        let steps = 60;
        for i in 0..=steps {
            let lx = xs.lo + (xs.hi - xs.lo) * i as f64 / steps as f64;
            let x = 10f64.powf(lx);
            let y = y0 * x / x0;
            let py = ys.px(y);
            if py >= top && py <= top + height {
                fig.items.push(Item::Dot {
                    x: xs.px(x),
                    y: py,
                    r: 1.0,
                    fill: Colour::GREY,
                });
            }
        }
    }
    for c in curves {
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|p| inside(*p))
            .map(|(x, y)| (xs.px(x), ys.px(y)))
            .collect();
        if c.join && pts.len() > 1 {
            fig.items.push(Item::Line {
                points: pts.clone(),
                colour: c.colour,
                width: 2.0,
            });
        }
        for (x, y) in pts {
            fig.items.push(Item::Dot {
                x,
                y,
                r: 3.5,
                fill: c.colour,
            });
        }
    }
    // Legend down the right side, then the reference's entry.
    let lx = left + width + 20.0;
    for (i, c) in curves.iter().enumerate() {
        let y = top + 8.0 + i as f64 * 20.0;
        fig.line((lx, y), (lx + 22.0, y), c.colour, 2.0);
        fig.text(lx + 28.0, y, c.name.clone(), 12.0, Anchor::Start);
    }
    let y = top + 8.0 + curves.len() as f64 * 20.0;
    for k in 0..4 {
        fig.items.push(Item::Dot {
            x: lx + 3.0 + 5.0 * k as f64,
            y,
            r: 1.0,
            fill: Colour::GREY,
        });
    }
    fig.text(lx + 28.0, y, "slope 1 (linear)", 12.0, Anchor::Start);
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decades_cover_the_values() {
        let ax = LogAxis::covering([3.0, 450.0].into_iter(), 0.0, 300.0);
        assert_eq!((ax.lo, ax.hi), (0.0, 3.0));
        assert!((ax.px(1.0) - 0.0).abs() < 1e-9);
        assert!((ax.px(1000.0) - 300.0).abs() < 1e-9);
        assert!((ax.px(10.0) - 100.0).abs() < 1e-9);
        // Exact powers of ten are not widened.
        let ax = LogAxis::covering([10.0, 1000.0].into_iter(), 0.0, 1.0);
        assert_eq!((ax.lo, ax.hi), (1.0, 3.0));
        // One value, or none.
        let ax = LogAxis::covering([0.5].into_iter(), 0.0, 1.0);
        assert_eq!((ax.lo, ax.hi), (-1.0, 0.0));
        let ax = LogAxis::covering([f64::NAN, 0.0].into_iter(), 0.0, 1.0);
        assert_eq!((ax.lo, ax.hi), (0.0, 1.0));
    }

    #[test]
    fn ticks_and_labels() {
        let ax = LogAxis {
            lo: 0.0,
            hi: 2.0,
            a: 0.0,
            b: 1.0,
        };
        assert_eq!(ax.ticks(), vec![1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]);
        let wide = LogAxis {
            lo: -2.0,
            hi: 3.0,
            a: 0.0,
            b: 1.0,
        };
        assert_eq!(wide.ticks().len(), 6);
        assert_eq!(tick_label(1000.0), "1k");
        assert_eq!(tick_label(20000.0), "20k");
        assert_eq!(tick_label(5e5), "500k");
        assert_eq!(tick_label(2e6), "2M");
        assert_eq!(tick_label(50.0), "50");
        assert_eq!(tick_label(0.01), "0.01");
        assert_eq!(tick_label(0.2), "0.2");
    }

    #[test]
    fn points_land_in_the_plot_area_and_bad_points_are_dropped() {
        let c = Curve {
            name: "reach".into(),
            points: vec![(1e3, 0.5), (1e4, 5.0), (0.0, 1.0), (1e5, f64::NAN)],
            colour: PALETTE[0],
            join: true,
        };
        let fig = loglog_chart("t", "x", "y", &[c], "a note");
        let big: Vec<(f64, f64)> = fig
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Dot { x, y, r, .. } if *r > 3.0 => Some((*x, *y)),
                _ => None,
            })
            .collect();
        assert_eq!(big.len(), 2, "two valid points");
        for (x, y) in &big {
            assert!((80.0..=640.0).contains(x) && (56.0..=436.0).contains(y));
        }
        // Larger x is further right, larger y higher up.
        assert!(big[1].0 > big[0].0 && big[1].1 < big[0].1);
        let svg = fig.to_svg();
        assert!(svg.contains(">reach<") && svg.contains("slope 1 (linear)"));
        assert!(svg.contains(">a note<"));
    }
}
