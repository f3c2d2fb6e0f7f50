//! A figure as a list of drawing items in pixel coordinates (origin top-left, y down), written as
//! SVG by hand (no font needed: the viewer lays the text out) or rasterised to PNG (`png.rs`).

use std::fmt::Write;

/// An RGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Colour {
    /// Black.
    pub const BLACK: Colour = Colour(0, 0, 0);
    /// Mid grey.
    pub const GREY: Colour = Colour(150, 150, 150);
    /// Light grey (grid lines).
    pub const LIGHT: Colour = Colour(225, 225, 225);
    /// White.
    pub const WHITE: Colour = Colour(255, 255, 255);

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }

    /// Linear mix: `t` = 0 gives `self`, 1 gives `other`.
    pub fn mix(self, other: Colour, t: f64) -> Colour {
        let t = t.clamp(0.0, 1.0);
        let m = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * t).round() as u8;
        Colour(m(self.0, other.0), m(self.1, other.1), m(self.2, other.2))
    }
}

/// Horizontal anchoring of a text at its point (vertically it is centred on the point).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// One drawing item, px.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A rectangle, top-left corner (x, y), filled, optionally outlined.
    Rect {
        /// Left, px.
        x: f64,
        /// Top, px.
        y: f64,
        /// Width, px.
        w: f64,
        /// Height, px.
        h: f64,
        /// Fill.
        fill: Colour,
        /// Outline colour.
        stroke: Option<Colour>,
    },
    /// A polyline.
    Line {
        /// Points, px.
        points: Vec<(f64, f64)>,
        /// Colour.
        colour: Colour,
        /// Width, px.
        width: f64,
    },
    /// A filled disc.
    Dot {
        /// Centre x, px.
        x: f64,
        /// Centre y, px.
        y: f64,
        /// Radius, px.
        r: f64,
        /// Fill.
        fill: Colour,
    },
    /// A line of text.
    Text {
        /// Anchor point x, px.
        x: f64,
        /// Anchor point y (the text's vertical centre), px.
        y: f64,
        /// The text.
        text: String,
        /// Font size, px.
        size: f64,
        /// Horizontal anchoring.
        anchor: Anchor,
        /// Colour.
        colour: Colour,
    },
}

/// A figure: a white canvas and its items, drawn in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// Items, back to front.
    pub items: Vec<Item>,
}

/// An estimate of a text's width in DejaVu Sans, px (for layout only).
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * 0.6 * size
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Figure {
    /// An empty figure.
    pub fn new(width: u32, height: u32) -> Figure {
        Figure {
            width,
            height,
            items: Vec::new(),
        }
    }

    /// Adds a text item.
    pub fn text(&mut self, x: f64, y: f64, text: impl Into<String>, size: f64, anchor: Anchor) {
        self.items.push(Item::Text {
            x,
            y,
            text: text.into(),
            size,
            anchor,
            colour: Colour::BLACK,
        });
    }

    /// Adds a straight line.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), colour: Colour, width: f64) {
        self.items.push(Item::Line {
            points: vec![a, b],
            colour,
            width,
        });
    }

    /// Adds a filled rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: Colour, stroke: Option<Colour>) {
        self.items.push(Item::Rect {
            x,
            y,
            w,
            h,
            fill,
            stroke,
        });
    }

    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = (self.width, self.height);
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans, Verdana, sans-serif\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n"
        );
        for item in &self.items {
            // Writing to a String cannot fail.
            let _ = match item {
                Item::Rect {
                    x,
                    y,
                    w,
                    h,
                    fill,
                    stroke,
                } => {
                    let st = stroke.map_or(String::new(), |c| {
                        format!(" stroke=\"{}\" stroke-width=\"1\"", c.hex())
                    });
                    writeln!(s, "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{h:.1}\" fill=\"{}\"{st}/>", fill.hex())
                }
                Item::Line {
                    points,
                    colour,
                    width,
                } => {
                    let pts: Vec<String> = points
                        .iter()
                        .map(|(x, y)| format!("{x:.1},{y:.1}"))
                        .collect();
                    writeln!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"/>", pts.join(" "), colour.hex())
                }
                Item::Dot { x, y, r, fill } => writeln!(
                    s,
                    "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r:.1}\" fill=\"{}\"/>",
                    fill.hex()
                ),
                Item::Text {
                    x,
                    y,
                    text,
                    size,
                    anchor,
                    colour,
                } => {
                    let a = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    // `dy` of a third of the size centres the x-height on the point in every
                    // viewer (dominant-baseline is not honoured everywhere).
                    writeln!(
                        s,
                        "<text x=\"{x:.1}\" y=\"{y:.1}\" dy=\"{:.1}\" font-size=\"{size}\" text-anchor=\"{a}\" fill=\"{}\">{}</text>",
                        size * 0.35,
                        colour.hex(),
                        escape(text)
                    )
                }
            };
        }
        s.push_str("</svg>\n");
        s
    }
}
