//! The experiment's charts as [`Figure`]s: grouped bars (success per object and support set), lines
//! (success against k), both optionally with interval error bars, and heat maps (success over the
//! task grid).

use super::figure::{text_width, Anchor, Colour, Figure, Item};

/// A named series of values (NaN: no value), with its colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// One value per category.
    pub values: Vec<f64>,
    /// Colour.
    pub colour: Colour,
    /// Line width (line charts), px.
    pub width: f64,
}

/// The plot area and the value range of a chart with a vertical value axis.
struct Axes {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    lo: f64,
    hi: f64,
}

impl Axes {
    fn y(&self, v: f64) -> f64 {
        self.top + self.height * (1.0 - (v - self.lo) / (self.hi - self.lo))
    }

    /// Grid lines, tick labels every `step`, the frame and the axis label.
    fn draw(&self, fig: &mut Figure, step: f64, label: &str, percent: bool) {
        let n = ((self.hi - self.lo) / step).round() as i32;
        for t in 0..=n {
            let v = self.lo + t as f64 * step;
            let y = self.y(v);
            fig.line(
                (self.left, y),
                (self.left + self.width, y),
                Colour::LIGHT,
                1.0,
            );
            let text = if percent {
                format!("{:.0} %", v * 100.0)
            } else {
                format!("{v}")
            };
            fig.text(self.left - 6.0, y, text, 12.0, Anchor::End);
        }
        fig.items.push(Item::Line {
            points: vec![
                (self.left, self.top),
                (self.left, self.top + self.height),
                (self.left + self.width, self.top + self.height),
            ],
            colour: Colour::BLACK,
            width: 1.0,
        });
        fig.text(self.left, self.top - 14.0, label, 12.0, Anchor::Start);
    }
}

/// A legend row of coloured squares and names from (x, y), wrapping at `max_x`.
fn legend(fig: &mut Figure, series: &[Series], x: f64, y: f64, max_x: f64) {
    let (mut cx, mut cy) = (x, y);
    for s in series {
        let w = 16.0 + text_width(&s.name, 12.0) + 18.0;
        if cx + w > max_x && cx > x {
            cx = x;
            cy += 18.0;
        }
        fig.rect(cx, cy - 6.0, 12.0, 12.0, s.colour, None);
        fig.text(cx + 16.0, cy, s.name.clone(), 12.0, Anchor::Start);
        cx += w;
    }
}

/// A vertical error bar from `lo` to `hi` (values, drawn on `ax`) at x, with caps of width `cap`.
fn error_bar(fig: &mut Figure, ax: &Axes, x: f64, (lo, hi): (f64, f64), cap: f64, colour: Colour) {
    if !(lo.is_finite() && hi.is_finite()) {
        return;
    }
    let (y0, y1) = (ax.y(lo.clamp(ax.lo, ax.hi)), ax.y(hi.clamp(ax.lo, ax.hi)));
    fig.line((x, y0), (x, y1), colour, 1.0);
    fig.line((x - cap / 2.0, y0), (x + cap / 2.0, y0), colour, 1.0);
    fig.line((x - cap / 2.0, y1), (x + cap / 2.0, y1), colour, 1.0);
}

/// The interval of series `s` at category `c` (NaN when none given).
fn interval(intervals: &[Vec<(f64, f64)>], s: usize, c: usize) -> (f64, f64) {
    intervals
        .get(s)
        .and_then(|v| v.get(c))
        .copied()
        .unwrap_or((f64::NAN, f64::NAN))
}

/// Grouped bars: one group per category, one bar per series, values in [0, 1] as percentages.
pub fn grouped_bars(
    title: &str,
    categories: &[String],
    series: &[Series],
    y_label: &str,
) -> Figure {
    grouped_bars_ci(title, categories, series, &[], y_label)
}

/// Grouped bars with error bars: `intervals[s][c]` is the (low, high) interval of series s at
/// category c, drawn as a black bar with caps over the bar's centre (none where it is missing
/// or NaN, or `intervals` is empty).
pub fn grouped_bars_ci(
    title: &str,
    categories: &[String],
    series: &[Series],
    intervals: &[Vec<(f64, f64)>],
    y_label: &str,
) -> Figure {
    let mut fig = Figure::new(980, 460);
    fig.text(490.0, 18.0, title, 16.0, Anchor::Middle);
    let ax = Axes {
        left: 64.0,
        top: 62.0,
        width: 896.0,
        height: 320.0,
        lo: 0.0,
        hi: 1.0,
    };
    ax.draw(&mut fig, 0.2, y_label, true);
    let group = ax.width / categories.len().max(1) as f64;
    let bar = group * 0.8 / series.len().max(1) as f64;
    for (c, name) in categories.iter().enumerate() {
        let x0 = ax.left + c as f64 * group + group * 0.1;
        for (s, ser) in series.iter().enumerate() {
            let v = ser.values.get(c).copied().unwrap_or(f64::NAN);
            if v.is_finite() {
                let y = ax.y(v.clamp(0.0, 1.0));
                fig.rect(
                    x0 + s as f64 * bar,
                    y,
                    bar - 1.0,
                    ax.top + ax.height - y,
                    ser.colour,
                    None,
                );
            }
        }
        for s in 0..series.len() {
            error_bar(
                &mut fig,
                &ax,
                x0 + s as f64 * bar + (bar - 1.0) / 2.0,
                interval(intervals, s, c),
                (bar * 0.5).min(8.0),
                Colour::BLACK,
            );
        }
        fig.text(
            x0 + group * 0.4,
            ax.top + ax.height + 14.0,
            name.clone(),
            13.0,
            Anchor::Middle,
        );
    }
    legend(
        &mut fig,
        series,
        ax.left,
        ax.top + ax.height + 42.0,
        ax.left + ax.width,
    );
    fig
}

/// Lines over categorical x positions (values in [lo, 1] as percentages), with dots.
pub fn line_chart(
    title: &str,
    x_labels: &[String],
    series: &[Series],
    x_title: &str,
    y_label: &str,
) -> Figure {
    line_chart_ci(title, x_labels, series, &[], x_title, y_label)
}

/// Lines with error bars: `intervals[s][i]` is the (low, high) interval of series s at x
/// position i (empty: none). With intervals, the series are set side by side around each x
/// position (a few px apart) so that their bars do not hide each other.
pub fn line_chart_ci(
    title: &str,
    x_labels: &[String],
    series: &[Series],
    intervals: &[Vec<(f64, f64)>],
    x_title: &str,
    y_label: &str,
) -> Figure {
    let mut fig = Figure::new(980, 500);
    fig.text(490.0, 18.0, title, 16.0, Anchor::Middle);
    let lows = series
        .iter()
        .enumerate()
        .flat_map(|(s, ser)| (0..ser.values.len()).map(move |i| (s, i)))
        .map(|(s, i)| interval(intervals, s, i).0);
    let min = series
        .iter()
        .flat_map(|s| s.values.iter())
        .copied()
        .chain(lows)
        .filter(|v| v.is_finite())
        .fold(1.0, f64::min);
    let lo = ((min - 0.02) * 10.0).floor().clamp(0.0, 9.0) / 10.0;
    let ax = Axes {
        left: 64.0,
        top: 62.0,
        width: 740.0,
        height: 360.0,
        lo,
        hi: 1.0,
    };
    ax.draw(
        &mut fig,
        if 1.0 - lo > 0.5 { 0.2 } else { 0.1 },
        y_label,
        true,
    );
    let dx = ax.width / x_labels.len().max(1) as f64;
    let x = |i: usize| ax.left + dx * (i as f64 + 0.5);
    let step = if intervals.is_empty() {
        0.0
    } else {
        (dx * 0.6 / series.len().max(1) as f64).min(6.0)
    };
    let dodge = |s: usize| step * (s as f64 - (series.len() as f64 - 1.0) / 2.0);
    for (i, l) in x_labels.iter().enumerate() {
        fig.text(
            x(i),
            ax.top + ax.height + 14.0,
            l.clone(),
            12.0,
            Anchor::Middle,
        );
    }
    fig.text(
        ax.left + ax.width / 2.0,
        ax.top + ax.height + 36.0,
        x_title,
        13.0,
        Anchor::Middle,
    );
    for (si, s) in series.iter().enumerate() {
        let pts: Vec<(f64, f64)> = s
            .values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .map(|(i, v)| (x(i) + dodge(si), ax.y(v.max(lo))))
            .collect();
        if pts.len() > 1 {
            fig.items.push(Item::Line {
                points: pts.clone(),
                colour: s.colour,
                width: s.width,
            });
        }
        for i in 0..s.values.len() {
            error_bar(
                &mut fig,
                &ax,
                x(i) + dodge(si),
                interval(intervals, si, i),
                4.0,
                s.colour,
            );
        }
        for (px, py) in pts {
            fig.items.push(Item::Dot {
                x: px,
                y: py,
                r: 1.5 + s.width,
                fill: s.colour,
            });
        }
    }
    // Legend down the right side.
    for (i, s) in series.iter().enumerate() {
        let y = ax.top + 8.0 + i as f64 * 20.0;
        fig.items.push(Item::Line {
            points: vec![
                (ax.left + ax.width + 18.0, y),
                (ax.left + ax.width + 40.0, y),
            ],
            colour: s.colour,
            width: s.width,
        });
        fig.text(
            ax.left + ax.width + 46.0,
            y,
            s.name.clone(),
            12.0,
            Anchor::Start,
        );
    }
    fig
}

/// The colour of a success share: red (0) through yellow (0.5) to green (1).
pub fn success_colour(v: f64) -> Colour {
    let (red, yellow, green) = (
        Colour(215, 48, 39),
        Colour(254, 224, 139),
        Colour(26, 152, 80),
    );
    if v < 0.5 {
        red.mix(yellow, v * 2.0)
    } else {
        yellow.mix(green, (v - 0.5) * 2.0)
    }
}

/// One heat-map panel: a top view of the task grid (world x up, world y to the left, as seen
/// from above with the robot at the bottom), `shares[j][i]` per square (None: grey).
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Success share per square, `[j][i]`.
    pub shares: Vec<Vec<Option<f64>>>,
}

/// Heat maps side by side, one per panel, with a colour bar and a note under them.
pub fn heat_maps(title: &str, panels: &[Panel], nx: usize, ny: usize, note: &str) -> Figure {
    let cell = 13.0;
    let (pw, ph) = (ny as f64 * cell, nx as f64 * cell);
    let gap = 28.0;
    let width = (24.0 + panels.len() as f64 * (pw + gap) + 60.0).max(520.0);
    let mut fig = Figure::new(width.ceil() as u32, (ph + 150.0).ceil() as u32);
    fig.text(width / 2.0, 18.0, title, 16.0, Anchor::Middle);
    let top = 62.0;
    for (p, panel) in panels.iter().enumerate() {
        let left = 24.0 + p as f64 * (pw + gap);
        fig.text(
            left + pw / 2.0,
            top - 14.0,
            panel.title.clone(),
            13.0,
            Anchor::Middle,
        );
        for (j, row) in panel.shares.iter().enumerate().take(ny) {
            for (i, v) in row.iter().enumerate().take(nx) {
                // y to the left: column from the right edge; x up: row from the bottom.
                let (x, y) = (
                    left + (ny - 1 - j) as f64 * cell,
                    top + (nx - 1 - i) as f64 * cell,
                );
                fig.rect(
                    x,
                    y,
                    cell,
                    cell,
                    v.map_or(Colour::LIGHT, success_colour),
                    None,
                );
            }
        }
        let frame = [
            (left, top),
            (left + pw, top),
            (left + pw, top + ph),
            (left, top + ph),
            (left, top),
        ];
        fig.items.push(Item::Line {
            points: frame.to_vec(),
            colour: Colour::GREY,
            width: 1.0,
        });
        fig.text(left, top + ph + 12.0, "+y", 11.0, Anchor::Start);
        fig.text(left + pw, top + ph + 12.0, "-y", 11.0, Anchor::End);
    }
    // Colour bar.
    let (bx, by) = (24.0, top + ph + 40.0);
    for s in 0..50 {
        fig.rect(
            bx + s as f64 * 4.0,
            by,
            4.0,
            12.0,
            success_colour(s as f64 / 49.0),
            None,
        );
    }
    fig.text(bx, by + 24.0, "0 %", 11.0, Anchor::Start);
    fig.text(
        bx + 200.0,
        by + 24.0,
        "100 % of the trials at a square found a plan",
        11.0,
        Anchor::Start,
    );
    fig.text(bx + 260.0, by + 6.0, note, 11.0, Anchor::Start);
    fig
}
