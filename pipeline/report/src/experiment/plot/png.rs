//! Rasterising a [`Figure`] to PNG with plotters' bitmap backend; text with a TrueType font
//! loaded at run time (plotters' `ab_glyph` feature, no system font lookup).

use super::figure::{Anchor, Colour, Figure, Item};
use super::PlotError;
use crate::render::{encode_png, Image};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::OnceLock;

/// The font of the PNG figures on this kind of machine (Debian's fonts-dejavu-core).
pub const DEFAULT_FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// The family name the font is registered under.
const FAMILY: &str = "sans-serif";

static LOADED: OnceLock<Result<(), String>> = OnceLock::new();

/// Loads and registers the font (once per process; later calls return the first outcome).
///
/// Errors: the file is missing or not a TrueType/OpenType font, naming the path.
pub fn load_font(path: &Path) -> Result<(), PlotError> {
    let outcome = LOADED.get_or_init(|| {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        // plotters keeps fonts for the whole process; the font is loaded once, so leaking it is
        // the 'static lifetime it asks for, not a growing leak.
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font(FAMILY, FontStyle::Normal, bytes)
            .map_err(|_| format!("{}: not a TrueType or OpenType font", path.display()))
    });
    outcome
        .clone()
        .map_err(|message| PlotError::Font { message })
}

fn rgb(c: Colour) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn px(v: f64) -> i32 {
    v.round() as i32
}

/// The figure as PNG bytes. Needs [`load_font`] to have succeeded when the figure has text.
pub fn to_png(fig: &Figure) -> Result<Vec<u8>, PlotError> {
    let (w, h) = (fig.width, fig.height);
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let draw_err = |e: &dyn std::fmt::Display| PlotError::Draw {
            message: e.to_string(),
        };
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        for item in &fig.items {
            let r = match item {
                Item::Rect {
                    x,
                    y,
                    w,
                    h,
                    fill,
                    stroke,
                } => {
                    let corners = [(px(*x), px(*y)), (px(x + w), px(y + h))];
                    root.draw(&Rectangle::new(corners, rgb(*fill).filled()))
                        .and_then(|_| match stroke {
                            Some(c) => root.draw(&Rectangle::new(
                                corners,
                                ShapeStyle {
                                    color: rgb(*c).to_rgba(),
                                    filled: false,
                                    stroke_width: 1,
                                },
                            )),
                            None => Ok(()),
                        })
                }
                Item::Line {
                    points,
                    colour,
                    width,
                } => {
                    let pts: Vec<(i32, i32)> =
                        points.iter().map(|(x, y)| (px(*x), px(*y))).collect();
                    let style = ShapeStyle {
                        color: rgb(*colour).to_rgba(),
                        filled: false,
                        stroke_width: width.round().max(1.0) as u32,
                    };
                    root.draw(&PathElement::new(pts, style))
                }
                Item::Dot { x, y, r, fill } => root.draw(&Circle::new(
                    (px(*x), px(*y)),
                    px(*r).max(1),
                    rgb(*fill).filled(),
                )),
                Item::Text {
                    x,
                    y,
                    text,
                    size,
                    anchor,
                    colour,
                } => {
                    let h = match anchor {
                        Anchor::Start => HPos::Left,
                        Anchor::Middle => HPos::Center,
                        Anchor::End => HPos::Right,
                    };
                    let c = rgb(*colour);
                    let style = TextStyle::from((FAMILY, *size).into_font())
                        .color(&c)
                        .pos(Pos::new(h, VPos::Center));
                    root.draw(&Text::new(text.clone(), (px(*x), px(*y)), style))
                }
            };
            r.map_err(|e| draw_err(&e))?;
        }
        root.present().map_err(|e| draw_err(&e))?;
    }
    let image = Image {
        width: w,
        height: h,
        pixels: buf.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
    };
    encode_png(&image).map_err(|e| PlotError::Draw {
        message: e.to_string(),
    })
}
