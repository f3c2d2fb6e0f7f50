//! The camera: a look-at frame with a pinhole (perspective) or orthographic projection onto an
//! image of a given size.
//!
//! View frame: x to the right of the image, y up, z forward (the viewing direction), so a point in
//! front of the camera has z > 0. Image coordinates: x from the left edge, y from the top, in
//! pixels, pixel (i, j) covering [i, i + 1) x [j, j + 1).

use super::{bad, RenderError};
use regrasp_query::math::{Point3, Vector3};

/// How the view frame maps onto the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// A pinhole camera with this vertical field of view, rad, in (0, π).
    Perspective {
        /// Vertical field of view, rad.
        fov_y: f64,
    },
    /// A parallel projection; the image spans ±`half_height` metres vertically.
    Orthographic {
        /// Half the height of the viewed region, m.
        half_height: f64,
    },
}

/// A camera looking from `eye` at `target`.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// The eye (projection centre for a pinhole camera), world frame.
    pub eye: Point3,
    /// Unit vector to the right of the image, world frame.
    pub right: Vector3,
    /// Unit vector up the image, world frame.
    pub up: Vector3,
    /// Unit viewing direction, world frame.
    pub forward: Vector3,
    /// The projection.
    pub projection: Projection,
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
    /// Near clipping distance along `forward`, m: nearer geometry is cut away.
    pub near: f64,
}

/// Largest image side accepted, px (a guard against a typo allocating gigabytes).
const MAX_SIDE: u32 = 8192;

impl Camera {
    /// A camera at `eye` looking at `target`, with `up` giving the image's vertical direction
    /// (it need not be perpendicular to the view, only not parallel to it).
    ///
    /// Fails naming the value when the eye is at the target, `up` is parallel to the view, the
    /// field of view is not in (0, π), the orthographic height is not positive, or a side of the
    /// image is 0 or above 8192.
    pub fn look_at(
        eye: Point3,
        target: Point3,
        up: Vector3,
        projection: Projection,
        width: u32,
        height: u32,
    ) -> Result<Camera, RenderError> {
        let view = target - eye;
        let dist = view.norm();
        if !(dist.is_finite() && dist > 1e-12) {
            return Err(bad(
                "camera eye-target distance",
                dist,
                "must be positive and finite",
            ));
        }
        let forward = view / dist;
        let right = forward.cross(&up);
        let sideways = right.norm();
        // Also catches a NaN `up` (the comparison is false).
        let parallel = !sideways.is_finite()
            || sideways.partial_cmp(&(1e-9 * up.norm().max(1e-300)))
                != Some(std::cmp::Ordering::Greater);
        if parallel {
            return Err(bad(
                "camera up",
                format!("{up:?}"),
                "must not be parallel to the view direction",
            ));
        }
        let right = right.normalize();
        let up = right.cross(&forward);
        match projection {
            Projection::Perspective { fov_y } if !(fov_y > 0.0 && fov_y < std::f64::consts::PI) => {
                return Err(bad("camera fov_y", fov_y, "must be in (0, pi) rad"));
            }
            Projection::Orthographic { half_height }
                if !(half_height > 0.0 && half_height.is_finite()) =>
            {
                return Err(bad(
                    "camera half_height",
                    half_height,
                    "must be positive and finite",
                ));
            }
            _ => {}
        }
        for (what, v) in [("image width", width), ("image height", height)] {
            if v == 0 || v > MAX_SIDE {
                return Err(bad(what, v, "must be in 1..=8192 px"));
            }
        }
        let near = match projection {
            Projection::Perspective { .. } => dist * 1e-3,
            // A parallel camera sees everything in front of the eye plane.
            Projection::Orthographic { .. } => 0.0,
        };
        Ok(Camera {
            eye,
            right,
            up,
            forward,
            projection,
            width,
            height,
            near,
        })
    }

    /// A camera looking along `view.direction` that fits `points` in the image, with
    /// `view.margin` (0.1 = 10 %) of their extent left around them: the eye is centred on the
    /// points' extent across the view and pulled back just far enough for every point to project
    /// inside (a pinhole camera), or the parallel view is sized to their extent.
    ///
    /// Fails when there are no points, a point is not finite, or `view.up` is parallel to the view.
    pub fn framing(
        points: &[Point3],
        view: &View,
        width: u32,
        height: u32,
    ) -> Result<Camera, RenderError> {
        if points.is_empty()
            || points
                .iter()
                .any(|p| !p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(bad(
                "points to frame",
                points.len(),
                "must be at least one, all finite",
            ));
        }
        let f = view.direction.try_normalize(1e-12).ok_or_else(|| {
            bad(
                "view direction",
                format!("{:?}", view.direction),
                "must not be zero",
            )
        })?;
        let r = f.cross(&view.up).try_normalize(1e-9).ok_or_else(|| {
            bad(
                "camera up",
                format!("{:?}", view.up),
                "must not be parallel to the view direction",
            )
        })?;
        let u = r.cross(&f);
        let coords: Vec<[f64; 3]> = points
            .iter()
            .map(|p| [p.coords.dot(&r), p.coords.dot(&u), p.coords.dot(&f)])
            .collect();
        let range = |k: usize| {
            coords
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                    (lo.min(c[k]), hi.max(c[k]))
                })
        };
        let ((x0, x1), (y0, y1), (z0, z1)) = (range(0), range(1), range(2));
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let grow = 1.0 + view.margin.max(0.0);
        // A flat or point-like set still gets a finite view.
        let size = (x1 - x0).max(y1 - y0).max(z1 - z0).max(1e-6);
        let aspect = width.max(1) as f64 / height.max(1) as f64;
        let across = |z_eye: f64| Point3::from(r * cx + u * cy + f * z_eye);
        if view.perspective {
            let fov_y = 30f64.to_radians();
            let (ty, tx) = ((fov_y / 2.0).tan(), (fov_y / 2.0).tan() * aspect);
            let z_eye = coords
                .iter()
                .map(|c| {
                    (c[2] - grow * (c[0] - cx).abs() / tx).min(c[2] - grow * (c[1] - cy).abs() / ty)
                })
                .fold(z0 - 0.05 * size, f64::min);
            let eye = across(z_eye);
            Camera::look_at(
                eye,
                eye + f,
                view.up,
                Projection::Perspective { fov_y },
                width,
                height,
            )
        } else {
            let half_height = (grow * ((y1 - y0) / 2.0).max((x1 - x0) / 2.0 / aspect)).max(1e-6);
            let eye = across(z0 - size);
            Camera::look_at(
                eye,
                eye + f,
                view.up,
                Projection::Orthographic { half_height },
                width,
                height,
            )
        }
    }

    /// A world point in the view frame (x right, y up, z forward distance).
    pub fn to_view(&self, p: &Point3) -> Vector3 {
        let d = p - self.eye;
        Vector3::new(d.dot(&self.right), d.dot(&self.up), d.dot(&self.forward))
    }

    /// A view-frame point (z >= `near`) on an image `scale` times the camera's size: image x and y
    /// in pixels, and the depth key that varies linearly across the image for any plane (1/z for
    /// a pinhole camera, z for a parallel one).
    pub fn project_view(&self, v: &Vector3, scale: f64) -> [f64; 3] {
        let (w, h) = (self.width as f64 * scale, self.height as f64 * scale);
        match self.projection {
            Projection::Perspective { fov_y } => {
                let f = (h / 2.0) / (fov_y / 2.0).tan();
                let inv = 1.0 / v.z;
                [w / 2.0 + f * v.x * inv, h / 2.0 - f * v.y * inv, inv]
            }
            Projection::Orthographic { half_height } => {
                let f = (h / 2.0) / half_height;
                [w / 2.0 + f * v.x, h / 2.0 - f * v.y, v.z]
            }
        }
    }

    /// The view depth z back from a depth key of [`Camera::project_view`].
    pub fn depth_of_key(&self, key: f64) -> f64 {
        match self.projection {
            Projection::Perspective { .. } => 1.0 / key,
            Projection::Orthographic { .. } => key,
        }
    }

    /// The direction from a world point towards the eye (for facing and lighting).
    pub fn towards_eye(&self, p: &Point3) -> Vector3 {
        match self.projection {
            Projection::Perspective { .. } => self.eye - p,
            Projection::Orthographic { .. } => -self.forward,
        }
    }
}

/// Where a framing camera looks from, independent of the scene's size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Viewing direction (from the eye towards the scene), world frame; need not be unit.
    pub direction: Vector3,
    /// The world direction that should point up the image.
    pub up: Vector3,
    /// A pinhole camera (30° vertical field of view) when true, a parallel one otherwise.
    pub perspective: bool,
    /// How much room to leave around the scene, as a fraction of its extent across the view.
    pub margin: f64,
}

impl View {
    /// From the -y side and a little +x, above (azimuth -60°, elevation 35°), z up: the default.
    pub fn three_quarter() -> View {
        let (az, el) = ((-60f64).to_radians(), 35f64.to_radians());
        let towards_eye = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        View {
            direction: -towards_eye,
            up: Vector3::z(),
            perspective: true,
            margin: 0.08,
        }
    }

    /// Straight down the world z axis, x to the right and y up the image, parallel projection.
    pub fn top() -> View {
        View {
            direction: -Vector3::z(),
            up: Vector3::y(),
            perspective: false,
            margin: 0.05,
        }
    }
}
