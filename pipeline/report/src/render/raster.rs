//! The rasteriser: meshes with a z-buffer and flat Lambert shading, then lines (depth-tested, with
//! optional see-through for hidden parts), at `supersample`² samples per pixel, averaged.
//!
//! Every triangle is clipped against the camera's near plane in the view frame, projected, and
//! filled row by row: a pixel is covered when its centre lies inside (or on the edge of) the
//! projected polygon. The depth key (1/z for a pinhole camera, z for a parallel one) is linear
//! across the image for a planar polygon, so it is interpolated exactly. Drawing is sequential in
//! scene order, so the output does not depend on anything but the scene.

use super::{bad, Camera, Image, RenderError, Rgb, Scene, Shading};
use regrasp_query::math::Vector3;

/// The one directional light, plus ambient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Direction towards the light: in the view frame (x right, y up, z forward) when
    /// `follows_camera`, else in the world frame. Need not be unit.
    pub direction: Vector3,
    /// Whether `direction` is fixed to the camera (a head light, good for any view).
    pub follows_camera: bool,
    /// Ambient intensity, [0, 1].
    pub ambient: f32,
    /// Directional intensity, [0, 1].
    pub diffuse: f32,
}

impl Default for Light {
    /// From the upper left behind the camera, 35 % ambient.
    fn default() -> Light {
        Light {
            direction: Vector3::new(-0.4, 0.7, -1.0),
            follows_camera: true,
            ambient: 0.35,
            diffuse: 0.65,
        }
    }
}

/// How to render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Samples per pixel along each axis, 1..=8 (3 gives smooth edges).
    pub supersample: u32,
    /// The background colour.
    pub background: Rgb,
    /// The light.
    pub light: Light,
    /// A line counts as visible while its depth is within this fraction of the surface's depth
    /// behind it (so edges lying on faces show).
    pub line_depth_tolerance: f64,
}

impl Default for RenderOptions {
    fn default() -> RenderOptions {
        RenderOptions {
            supersample: 3,
            background: Rgb::WHITE,
            light: Light::default(),
            line_depth_tolerance: 0.004,
        }
    }
}

/// The sample buffers at the supersampled size.
struct Frame {
    w: usize,
    h: usize,
    colour: Vec<Rgb>,
    depth: Vec<f64>,
}

/// Renders the scene as the camera sees it, at the camera's image size.
///
/// Fails when `supersample` is not in 1..=8 or the line tolerance is negative or not finite.
pub fn render(
    scene: &Scene,
    camera: &Camera,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    let s = options.supersample;
    if !(1..=8).contains(&s) {
        return Err(bad("supersample", s, "must be in 1..=8"));
    }
    let tol = options.line_depth_tolerance;
    if !(tol >= 0.0 && tol.is_finite()) {
        return Err(bad("line_depth_tolerance", tol, "must be finite and >= 0"));
    }
    let (w, h) = (
        camera.width as usize * s as usize,
        camera.height as usize * s as usize,
    );
    let mut fb = Frame {
        w,
        h,
        colour: vec![options.background; w * h],
        depth: vec![f64::INFINITY; w * h],
    };
    let light = light_direction(camera, &options.light);
    for m in &scene.meshes {
        for t in 0..m.mesh.triangles.len() {
            let world = m.mesh.corners(t).map(|p| m.pose * p);
            let Some(mut n) = (world[1] - world[0])
                .cross(&(world[2] - world[0]))
                .try_normalize(0.0)
            else {
                continue;
            };
            // Two-sided: light the side the camera sees, whatever the winding.
            if n.dot(&camera.towards_eye(&world[0])) < 0.0 {
                n = -n;
            }
            let colour = match m.shading {
                Shading::Unlit => m.colour,
                Shading::Lambert => {
                    let l = &options.light;
                    m.colour
                        .scale(l.ambient + l.diffuse * n.dot(&light).max(0.0) as f32)
                }
            };
            let (poly, len) = clip_near(world.map(|p| camera.to_view(&p)), camera.near);
            let proj: Vec<[f64; 3]> = poly[..len]
                .iter()
                .map(|v| camera.project_view(v, s as f64))
                .collect();
            fill_convex(&proj, w, h, |i, key| {
                let z = camera.depth_of_key(key);
                if z < fb.depth[i] {
                    fb.depth[i] = z;
                    fb.colour[i] = colour;
                }
            });
        }
    }
    for line in &scene.lines {
        draw_line(&mut fb, camera, line, s as f64, tol);
    }
    Ok(downsample(&fb, camera.width, camera.height, s as usize))
}

fn light_direction(camera: &Camera, light: &Light) -> Vector3 {
    let d = if light.follows_camera {
        camera.right * light.direction.x
            + camera.up * light.direction.y
            + camera.forward * light.direction.z
    } else {
        light.direction
    };
    d.try_normalize(0.0).unwrap_or(-camera.forward)
}

fn draw_line(fb: &mut Frame, camera: &Camera, line: &super::Line, s: f64, tol: f64) {
    let (mut a, mut b) = (camera.to_view(&line.a), camera.to_view(&line.b));
    let near = camera.near;
    if a.z < near && b.z < near {
        return;
    }
    // Cut the part behind the near plane.
    if a.z < near {
        a = a + (b - a) * ((near - a.z) / (b.z - a.z));
    } else if b.z < near {
        b = b + (a - b) * ((near - b.z) / (a.z - b.z));
    }
    let (pa, pb) = (camera.project_view(&a, s), camera.project_view(&b, s));
    let half = (line.width * s / 2.0).max(0.5);
    let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
    let len = dx.hypot(dy);
    let (ux, uy) = if len > 1e-9 {
        (dx / len, dy / len)
    } else {
        (1.0, 0.0)
    };
    // A zero-length segment becomes a square dot; otherwise a quad with butt ends.
    let ext = if len > 1e-9 { 0.0 } else { half };
    let (ox, oy) = (-uy * half, ux * half);
    let (ex, ey) = (ux * ext, uy * ext);
    let quad = [
        [pa[0] - ex + ox, pa[1] - ey + oy, pa[2]],
        [pb[0] + ex + ox, pb[1] + ey + oy, pb[2]],
        [pb[0] + ex - ox, pb[1] + ey - oy, pb[2]],
        [pa[0] - ex - ox, pa[1] - ey - oy, pa[2]],
    ];
    let alpha = line.hidden_alpha.clamp(0.0, 1.0);
    fill_convex(&quad, fb.w, fb.h, |i, key| {
        let z = camera.depth_of_key(key);
        if z <= fb.depth[i] * (1.0 + tol) {
            fb.colour[i] = line.colour;
            fb.depth[i] = fb.depth[i].min(z);
        } else if alpha > 0.0 {
            fb.colour[i] = fb.colour[i].mix(line.colour, alpha);
        }
    });
}

/// Sutherland–Hodgman clip of a view-frame triangle against z >= near: up to four corners.
fn clip_near(tri: [Vector3; 3], near: f64) -> ([Vector3; 4], usize) {
    let mut out = [Vector3::zeros(); 4];
    let mut n = 0;
    for i in 0..3 {
        let (prev, cur) = (tri[(i + 2) % 3], tri[i]);
        let (pin, cin) = (prev.z >= near, cur.z >= near);
        if pin != cin {
            out[n] = prev + (cur - prev) * ((near - prev.z) / (cur.z - prev.z));
            n += 1;
        }
        if cin {
            out[n] = cur;
            n += 1;
        }
    }
    (out, n)
}

/// Calls `plot(index, key)` for every sample whose centre lies inside the convex polygon `poly`
/// (image x, image y, depth key), the key interpolated on the polygon's plane.
pub(crate) fn fill_convex(poly: &[[f64; 3]], w: usize, h: usize, mut plot: impl FnMut(usize, f64)) {
    if poly.len() < 3 || poly.iter().flatten().any(|v| !v.is_finite()) {
        return;
    }
    let cross = |o: &[f64; 3], a: &[f64; 3], b: &[f64; 3]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let area: f64 = (1..poly.len() - 1)
        .map(|i| cross(&poly[0], &poly[i], &poly[i + 1]))
        .sum();
    if area.abs() < 1e-12 {
        return;
    }
    // The key's plane from the fan triangle of largest area (the best conditioned).
    let i = (1..poly.len() - 1)
        .max_by(|&i, &j| {
            cross(&poly[0], &poly[i], &poly[i + 1])
                .abs()
                .total_cmp(&cross(&poly[0], &poly[j], &poly[j + 1]).abs())
        })
        .unwrap_or(1);
    let (p0, p1, p2) = (poly[0], poly[i], poly[i + 1]);
    let a2 = cross(&p0, &p1, &p2);
    let (dk1, dk2) = (p1[2] - p0[2], p2[2] - p0[2]);
    let ka = (dk1 * (p2[1] - p0[1]) - dk2 * (p1[1] - p0[1])) / a2;
    let kb = (dk2 * (p1[0] - p0[0]) - dk1 * (p2[0] - p0[0])) / a2;
    let kc = p0[2] - ka * p0[0] - kb * p0[1];
    let sign = area.signum();
    let ymin = poly.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let ymax = poly.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let y0 = (ymin - 0.5).ceil().max(0.0) as usize;
    let y1 = ((ymax - 0.5).floor().min(h as f64 - 1.0)).max(-1.0) as i64;
    for y in y0 as i64..=y1 {
        let py = y as f64 + 0.5;
        // Each edge keeps the centre on its inner side: a half-line of x on this row.
        let (mut xl, mut xr) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            // sign * ((q - p) x (P - p)) >= 0  <=>  a * px + b >= 0
            let a = -sign * (q[1] - p[1]);
            let b = sign * ((q[0] - p[0]) * (py - p[1]) + (q[1] - p[1]) * p[0]);
            if a > 0.0 {
                xl = xl.max(-b / a);
            } else if a < 0.0 {
                xr = xr.min(-b / a);
            } else if b < 0.0 {
                xr = f64::NEG_INFINITY;
            }
        }
        if xl > xr {
            continue;
        }
        let x0 = (xl - 0.5).ceil().max(0.0);
        let x1 = (xr - 0.5).floor().min(w as f64 - 1.0);
        if x1 < x0 {
            continue;
        }
        let row = y as usize * w;
        for x in x0 as usize..=x1 as usize {
            let key = ka * (x as f64 + 0.5) + kb * py + kc;
            plot(row + x, key);
        }
    }
}

/// Averages `s` x `s` samples into each output pixel.
fn downsample(fb: &Frame, width: u32, height: u32, s: usize) -> Image {
    let mut out = Image::filled(width, height, Rgb::BLACK);
    let norm = 1.0 / (s * s) as f32;
    for y in 0..height as usize {
        for x in 0..width as usize {
            let mut acc = [0f32; 3];
            for sy in 0..s {
                let row = (y * s + sy) * fb.w;
                for sx in 0..s {
                    let c = fb.colour[row + x * s + sx];
                    acc[0] += c.r;
                    acc[1] += c.g;
                    acc[2] += c.b;
                }
            }
            out.pixels[y * width as usize + x] =
                Rgb::new(acc[0] * norm, acc[1] * norm, acc[2] * norm).to_u8();
        }
    }
    out
}
