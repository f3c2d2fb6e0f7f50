//! Colours and RGB8 images, and laying several pictures out as one.

/// A colour with channels in [0, 1] (sRGB values, no gamma handling: flat pictures need none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgb {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
}

impl Rgb {
    /// White.
    pub const WHITE: Rgb = Rgb::new(1.0, 1.0, 1.0);
    /// Black.
    pub const BLACK: Rgb = Rgb::new(0.0, 0.0, 0.0);

    /// A colour from channels in [0, 1].
    pub const fn new(r: f32, g: f32, b: f32) -> Rgb {
        Rgb { r, g, b }
    }

    /// A colour from 8-bit channels, e.g. `Rgb::hex(0x1f77b4)`.
    pub const fn hex(rgb: u32) -> Rgb {
        Rgb::new(
            ((rgb >> 16) & 0xff) as f32 / 255.0,
            ((rgb >> 8) & 0xff) as f32 / 255.0,
            (rgb & 0xff) as f32 / 255.0,
        )
    }

    /// `self * (1 - t) + other * t`.
    pub fn mix(self, other: Rgb, t: f32) -> Rgb {
        Rgb::new(
            self.r + (other.r - self.r) * t,
            self.g + (other.g - self.g) * t,
            self.b + (other.b - self.b) * t,
        )
    }

    /// Every channel times `s`.
    pub fn scale(self, s: f32) -> Rgb {
        Rgb::new(self.r * s, self.g * s, self.b * s)
    }

    /// The 8-bit channels, clamped and rounded.
    pub fn to_u8(self) -> [u8; 3] {
        let q = |c: f32| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        [q(self.r), q(self.g), q(self.b)]
    }

    /// `#rrggbb`, for SVG.
    pub fn css(self) -> String {
        let [r, g, b] = self.to_u8();
        format!("#{r:02x}{g:02x}{b:02x}")
    }

    /// The `i`-th of a sequence of well-separated hues (golden-ratio steps around the colour
    /// wheel), for colouring many clusters or steps distinctly and reproducibly.
    pub fn hue_sequence(i: usize) -> Rgb {
        let h = (i as f64 * 0.618_033_988_749_895).fract();
        hsv(h as f32, 0.65, 0.85)
    }
}

/// HSV (all in [0, 1]) to RGB.
fn hsv(h: f32, s: f32, v: f32) -> Rgb {
    let h6 = h * 6.0;
    let sector = (h6.floor() as i32).rem_euclid(6);
    let f = h6 - h6.floor();
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - s * f), v * (1.0 - s * (1.0 - f)));
    match sector {
        0 => Rgb::new(v, t, p),
        1 => Rgb::new(q, v, p),
        2 => Rgb::new(p, v, t),
        3 => Rgb::new(p, q, v),
        4 => Rgb::new(t, p, v),
        _ => Rgb::new(v, p, q),
    }
}

/// An RGB8 image, rows from the top, pixels left to right.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `width * height` pixels, row-major from the top-left.
    pub pixels: Vec<[u8; 3]>,
}

impl Image {
    /// An image filled with one colour.
    pub fn filled(width: u32, height: u32, colour: Rgb) -> Image {
        Image {
            width,
            height,
            pixels: vec![colour.to_u8(); width as usize * height as usize],
        }
    }

    /// The pixel at column `x`, row `y` (from the top); `None` outside the image.
    pub fn get(&self, x: u32, y: u32) -> Option<[u8; 3]> {
        (x < self.width && y < self.height).then(|| self.pixels[(y * self.width + x) as usize])
    }

    /// Sets a pixel; does nothing outside the image.
    pub fn set(&mut self, x: i64, y: i64, rgb: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height {
            let i = y as usize * self.width as usize + x as usize;
            self.pixels[i] = rgb;
        }
    }

    /// Copies `other` with its top-left corner at (x, y), clipped to this image.
    pub fn blit(&mut self, other: &Image, x: i64, y: i64) {
        for oy in 0..other.height {
            for ox in 0..other.width {
                self.set(
                    x + ox as i64,
                    y + oy as i64,
                    other.pixels[(oy * other.width + ox) as usize],
                );
            }
        }
    }

    /// The raw bytes, RGB interleaved (what PNG encoders take).
    pub fn bytes(&self) -> Vec<u8> {
        self.pixels.iter().flatten().copied().collect()
    }
}

/// Lays panels (all of the first panel's size) out in a grid of `columns`, row by row, with
/// `gap` pixels of `background` between and around them. An empty list gives one empty panel's
/// worth of background, so a sheet always exists.
pub fn compose_grid(panels: &[Image], columns: u32, gap: u32, background: Rgb) -> Image {
    let columns = columns.max(1);
    let (pw, ph) = panels.first().map_or((64, 48), |p| (p.width, p.height));
    let n = panels.len().max(1) as u32;
    let cols = columns.min(n);
    let rows = n.div_ceil(cols);
    let mut out = Image::filled(gap + cols * (pw + gap), gap + rows * (ph + gap), background);
    for (i, p) in panels.iter().enumerate() {
        let (c, r) = (i as u32 % cols, i as u32 / cols);
        out.blit(
            p,
            (gap + c * (pw + gap)) as i64,
            (gap + r * (ph + gap)) as i64,
        );
    }
    out
}
