//! Seeded random shapes and dense point samples for the brute-force tests.

use crate::math::{Point3, Pose, Quat, Real, Vector3};
use crate::rng::SplitMix64;
use crate::shapes::{Capsule, Obb};

/// The project's SplitMix64 ([`SplitMix64`]) by its state, so that every run tests the same
/// shapes.
pub struct Rng(pub u64);

impl Rng {
    /// Runs `f` on the generator at this state and keeps the state it leaves.
    fn with<T>(&mut self, f: impl FnOnce(&mut SplitMix64) -> T) -> T {
        let mut g = SplitMix64(self.0);
        let v = f(&mut g);
        self.0 = g.0;
        v
    }

    pub fn next_u64(&mut self) -> u64 {
        self.with(SplitMix64::next_u64)
    }

    pub fn uniform(&mut self, lo: Real, hi: Real) -> Real {
        self.with(|g| g.uniform(lo, hi))
    }

    /// A point uniform in the cube [-r, r]^3.
    pub fn point(&mut self, r: Real) -> Point3 {
        self.with(|g| g.point(r))
    }

    pub fn rotation(&mut self) -> Quat {
        self.with(SplitMix64::rotation)
    }

    /// A box with half extents in [0.01, max_half] and its centre in [-spread, spread]^3; one in
    /// eight is axis-aligned, so that parallel faces and edges are tested too.
    pub fn obb(&mut self, max_half: Real, spread: Real) -> Obb {
        let half = Vector3::new(
            self.uniform(0.01, max_half),
            self.uniform(0.01, max_half),
            self.uniform(0.01, max_half),
        );
        let rotation = if self.next_u64() & 7 == 0 {
            Quat::identity()
        } else {
            self.rotation()
        };
        let c = self.point(spread);
        Obb {
            pose: Pose::from_parts(c.into(), rotation),
            half,
        }
    }

    /// A capsule with a random segment (one in ten degenerate to a sphere) near the origin.
    pub fn capsule(&mut self, max_len: Real, max_radius: Real, spread: Real) -> Capsule {
        let a = self.point(spread);
        let b = if self.next_u64() < u64::MAX / 10 {
            a
        } else {
            let d = Vector3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            a + d * (max_len / 3f64.sqrt()) * self.uniform(0.0, 1.0)
        };
        Capsule {
            a,
            b,
            radius: self.uniform(0.0, max_radius),
        }
    }

    /// A uniformly random unit vector.
    pub fn unit_vector(&mut self) -> Vector3 {
        loop {
            let d = Vector3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let n = d.norm();
            if n > 1e-3 && n <= 1.0 {
                return d / n;
            }
        }
    }

    /// A random point of the capsule's volume: a point of the core segment plus an offset in
    /// the ball of its radius.
    pub fn point_in_capsule(&mut self, c: &Capsule) -> Point3 {
        loop {
            let d = Vector3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            if d.norm_squared() <= 1.0 {
                return c.a + (c.b - c.a) * self.uniform(0.0, 1.0) + d * c.radius;
            }
        }
    }

    /// Points on the box faces, `n` per edge; returns them and the grid spacing bound (every
    /// surface point is within that distance of a sample).
    pub fn obb_surface_grid(&mut self, obb: &Obb, n: usize) -> (Vec<Point3>, Real) {
        let all = obb_volume_grid(obb, n).0;
        let on_face = |p: &Point3| {
            let l = obb.pose.inverse_transform_point(p).coords;
            (0..3).any(|i| (l[i].abs() - obb.half[i]).abs() < 1e-12 * (1.0 + obb.half[i]))
        };
        let surface: Vec<Point3> = all.into_iter().filter(on_face).collect();
        (surface, grid_spacing(obb, n))
    }
}

/// Half the diagonal of one grid cell of an `n`-per-edge grid over the box.
pub fn grid_spacing(obb: &Obb, n: usize) -> Real {
    (obb.half * (1.0 / (n - 1) as Real)).norm()
}

/// A regular grid over the whole box volume, `n` points per edge (faces included); returns the
/// points and the bound on the distance from any point of the box to its nearest sample.
pub fn obb_volume_grid(obb: &Obb, n: usize) -> (Vec<Point3>, Real) {
    let mut out = Vec::with_capacity(n * n * n);
    let f = |k: usize, h: Real| -h + 2.0 * h * k as Real / (n - 1) as Real;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let l = Point3::new(f(i, obb.half.x), f(j, obb.half.y), f(k, obb.half.z));
                out.push(obb.pose * l);
            }
        }
    }
    (out, grid_spacing(obb, n))
}

/// `n` evenly spaced points of the segment a–b, ends included (n >= 2).
pub fn segment_samples(a: &Point3, b: &Point3, n: usize) -> impl Iterator<Item = Point3> {
    let a = *a;
    let d = b - a;
    (0..n).map(move |i| a + d * (i as Real / (n - 1) as Real))
}
