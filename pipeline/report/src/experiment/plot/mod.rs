//! The experiment's figures: built once as drawing lists ([`Figure`]), written as SVG (always)
//! and PNG (when the TrueType font could be loaded).

pub mod charts;
mod figure;
pub mod loglog;
mod png;

pub use figure::{text_width, Anchor, Colour, Figure, Item};
pub use png::{load_font, to_png, DEFAULT_FONT};

use std::path::{Path, PathBuf};

/// A figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The font for the PNG text is missing or unreadable.
    #[error("PNG font: {message} (the SVG figures need no font and were written)")]
    Font {
        /// What is wrong, naming the file.
        message: String,
    },
    /// Rasterising or encoding failed.
    #[error("drawing a PNG: {message}")]
    Draw {
        /// The cause.
        message: String,
    },
    /// A file could not be written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}

/// Writes `<dir>/<stem>.svg` and, when `png` is set, `<dir>/<stem>.png`, atomically; returns the
/// files written.
pub fn write_figure(
    dir: &Path,
    stem: &str,
    fig: &Figure,
    png: bool,
) -> Result<Vec<PathBuf>, PlotError> {
    let write = |path: PathBuf, bytes: &[u8]| {
        crate::render::write_atomic(&path, bytes).map_err(|e| PlotError::Io {
            path: path.clone(),
            message: e.to_string(),
        })?;
        Ok::<PathBuf, PlotError>(path)
    };
    let mut out = vec![write(
        dir.join(format!("{stem}.svg")),
        fig.to_svg().as_bytes(),
    )?];
    if png {
        out.push(write(dir.join(format!("{stem}.png")), &to_png(fig)?)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::charts::{
        grouped_bars, grouped_bars_ci, heat_maps, line_chart_ci, success_colour, Panel, Series,
    };
    use super::*;

    fn series() -> Vec<Series> {
        vec![
            Series {
                name: "plane".into(),
                values: vec![0.5, 1.0],
                colour: Colour(200, 0, 0),
                width: 1.0,
            },
            Series {
                name: "plane+gripper".into(),
                values: vec![0.25, f64::NAN],
                colour: Colour(0, 150, 0),
                width: 1.0,
            },
        ]
    }

    #[test]
    fn bars_have_heights_proportional_to_the_values_and_the_svg_is_well_formed() {
        let fig = grouped_bars("t <1>", &["a".into(), "b".into()], &series(), "success");
        // Bars are the rects wider than the 12 px legend squares.
        let bars: Vec<(f64, f64)> = fig
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Rect { y, w, h, .. } if *w > 12.5 => Some((*y, *h)),
                _ => None,
            })
            .collect();
        // Three finite values (the NaN draws nothing), heights 0.5 : 0.25 : 1.0 in drawing order
        // (category a: plane, plane+gripper; category b: plane), on one baseline.
        assert_eq!(bars.len(), 3, "{bars:?}");
        assert!(
            (bars[0].1 / bars[2].1 - 0.5).abs() < 1e-9
                && (bars[1].1 / bars[2].1 - 0.25).abs() < 1e-9
        );
        assert!(bars
            .iter()
            .all(|b| (b.0 + b.1 - bars[0].0 - bars[0].1).abs() < 1e-9));
        let svg = fig.to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("t &lt;1&gt;") && !svg.contains("t <1>"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    }

    #[test]
    fn heat_map_colours_follow_the_shares_and_png_text_needs_the_font() {
        assert_eq!(success_colour(0.0), Colour(215, 48, 39));
        assert_eq!(success_colour(1.0), Colour(26, 152, 80));
        let shares = vec![vec![Some(0.0), Some(1.0)], vec![None, Some(0.5)]];
        let fig = heat_maps(
            "map",
            &[Panel {
                title: "plane".into(),
                shares,
            }],
            2,
            2,
            "",
        );
        let fills: Vec<Colour> = fig
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Rect { w, fill, .. } if (*w - 13.0).abs() < 1e-9 => Some(*fill),
                _ => None,
            })
            .collect();
        assert_eq!(
            fills,
            vec![
                success_colour(0.0),
                success_colour(1.0),
                Colour::LIGHT,
                success_colour(0.5)
            ]
        );
        // A missing font is an error naming the path; with the machine's font the PNG decodes
        // to the figure's size and shows the red square.
        let missing = std::path::Path::new("/nonexistent/font.ttf");
        if !std::path::Path::new(DEFAULT_FONT).is_file() {
            let e = load_font(missing).unwrap_err().to_string();
            assert!(e.contains("/nonexistent/font.ttf"), "{e}");
            return;
        }
        load_font(Path::new(DEFAULT_FONT)).unwrap();
        let bytes = to_png(&fig).unwrap();
        let decoder = ::png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (fig.width, fig.height));
        // Square (i 0, j 0) is drawn at column ny-1 = 1, row nx-1 = 1 of the panel.
        let (x, y) = (24 + 13 + 6, 62 + 13 + 6);
        let at = (y * info.width as usize + x) * 3;
        assert_eq!(&buf[at..at + 3], &[215, 48, 39]);
    }

    /// The vertical two-point lines of a figure in a colour: (x, top y, bottom y).
    fn verticals(fig: &Figure, colour: Colour) -> Vec<(f64, f64, f64)> {
        fig.items
            .iter()
            .filter_map(|i| match i {
                Item::Line {
                    points, colour: c, ..
                } if *c == colour
                    && points.len() == 2
                    && (points[0].0 - points[1].0).abs() < 1e-9
                    && points[0].1 != points[1].1 =>
                {
                    Some((
                        points[0].0,
                        points[0].1.min(points[1].1),
                        points[0].1.max(points[1].1),
                    ))
                }
                _ => None,
            })
            .collect()
    }

    #[test]
    fn error_bars_span_the_intervals_over_the_bars_and_the_points() {
        let intervals = vec![
            vec![(0.4, 0.6), (0.9, 1.0)],
            vec![(0.2, 0.3), (f64::NAN, f64::NAN)],
        ];
        let fig = grouped_bars_ci(
            "t",
            &["a".into(), "b".into()],
            &series(),
            &intervals,
            "success",
        );
        // The value axis: 320 px from 1 (y = 62) down to 0 (y = 382).
        let y = |v: f64| 62.0 + 320.0 * (1.0 - v);
        let bars: Vec<(f64, f64)> = fig
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Rect { x, w, .. } if *w > 12.5 => Some((*x, *w)),
                _ => None,
            })
            .collect();
        let bars_v = verticals(&fig, Colour::BLACK);
        // In drawing order: category a (plane, plane+gripper), then b (plane; its second interval
        // is NaN and the value too).
        let want = [(0.4, 0.6), (0.2, 0.3), (0.9, 1.0)];
        assert_eq!(bars_v.len(), 3, "{bars_v:?}");
        for ((x, top, bottom), ((bx, bw), (lo, hi))) in bars_v.iter().zip(bars.iter().zip(want)) {
            assert!(
                (x - (bx + bw / 2.0)).abs() < 1e-9,
                "bar at {bx}: error bar at {x}"
            );
            assert!(
                (top - y(hi)).abs() < 1e-9 && (bottom - y(lo)).abs() < 1e-9,
                "({top}, {bottom}) for ({lo}, {hi})"
            );
        }
        // Without intervals: no error bar, the same bars.
        let plain = grouped_bars("t", &["a".into(), "b".into()], &series(), "success");
        assert!(verticals(&plain, Colour::BLACK).is_empty());
        // Lines: one bar per finite interval in the series' colour, through its dot.
        let fig = line_chart_ci(
            "k",
            &["1".into(), "2".into()],
            &series(),
            &intervals,
            "k",
            "success",
        );
        for (ser, ivs) in series().iter().zip(&intervals) {
            let v = verticals(&fig, ser.colour);
            let dots: Vec<(f64, f64)> = fig
                .items
                .iter()
                .filter_map(|i| match i {
                    Item::Dot { x, y, fill, .. } if *fill == ser.colour => Some((*x, *y)),
                    _ => None,
                })
                .collect();
            assert_eq!(
                v.len(),
                ivs.iter().filter(|i| i.0.is_finite()).count(),
                "{}",
                ser.name
            );
            for ((x, top, bottom), (dx, dy)) in v.iter().zip(&dots) {
                assert!(
                    (x - dx).abs() < 1e-9 && *top <= *dy && *dy <= *bottom,
                    "{}: bar ({x}, {top}, {bottom}), dot ({dx}, {dy})",
                    ser.name
                );
            }
        }
    }
}
