//! Small hand-built meshes and a seeded generator for the tests of this module.

use crate::mesh::{validate, Mesh, Validated};
use regrasp_query::math::{Point3, Real, Vector3};

/// SplitMix64: a tiny seeded generator, so tests are reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: Real, hi: Real) -> Real {
        lo + (hi - lo) * ((self.next_u64() >> 11) as Real / (1u64 << 53) as Real)
    }

    /// Uniform on the unit sphere.
    pub fn unit_vector(&mut self) -> Vector3 {
        loop {
            let v = Vector3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

/// Validates a hand-built mesh (all test meshes must be valid solids).
pub fn solid(mesh: Mesh) -> Validated {
    validate(mesh).expect("test mesh is a valid solid")
}

/// A box of sides (a, b, c) centred at `centre`.
pub fn box_solid(a: Real, b: Real, c: Real, centre: Vector3) -> Validated {
    solid(crate::mesh::tests_support::box_mesh(a, b, c, centre))
}

/// The prism over a counter-clockwise outline in the xy plane that is star-shaped from
/// `kernel`, from z = 0 to z = `depth`; each cap is a fan around a vertex at `kernel`.
pub fn star_prism(outline: &[[Real; 2]], kernel: [Real; 2], depth: Real) -> Validated {
    let n = outline.len() as u32;
    let mut vertices = Vec::new();
    for z in [0.0, depth] {
        vertices.extend(outline.iter().map(|p| Point3::new(p[0], p[1], z)));
    }
    vertices.push(Point3::new(kernel[0], kernel[1], 0.0));
    vertices.push(Point3::new(kernel[0], kernel[1], depth));
    let (cb, ct) = (2 * n, 2 * n + 1);
    let mut triangles = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        triangles.push([cb, j, i]);
        triangles.push([ct, n + i, n + j]);
        triangles.push([i, j, n + j]);
        triangles.push([i, n + j, n + i]);
    }
    solid(Mesh {
        vertices,
        triangles,
    })
}

/// A solid of revolution about z made of stacked cylinders: `steps` are (radius, z_bottom,
/// z_top) from the bottom up, consecutive ones touching (z_top of one = z_bottom of the next),
/// each an `n`-gon.
pub fn stepped_cylinder(steps: &[(Real, Real, Real)], n: u32) -> Validated {
    // Rings from bottom to top: each step contributes a ring at its bottom and one at its top.
    let mut vertices = vec![Point3::new(0.0, 0.0, steps[0].1)];
    let mut rings = Vec::new();
    for &(r, z0, z1) in steps {
        for z in [z0, z1] {
            rings.push(vertices.len() as u32);
            for k in 0..n {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
            }
        }
    }
    let top = vertices.len() as u32;
    vertices.push(Point3::new(0.0, 0.0, steps[steps.len() - 1].2));
    let mut triangles = Vec::new();
    let first = rings[0];
    let last = rings[rings.len() - 1];
    for k in 0..n {
        let k1 = (k + 1) % n;
        triangles.push([0, first + k1, first + k]);
        triangles.push([top, last + k, last + k1]);
        for w in rings.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            triangles.push([lo + k, lo + k1, hi + k1]);
            triangles.push([lo + k, hi + k1, hi + k]);
        }
    }
    solid(Mesh {
        vertices,
        triangles,
    })
}

/// The L outline of the tests: [0,3]x[0,1] and [0,1]x[0,3] in units of `s`.
pub fn el_outline(s: Real) -> Vec<[Real; 2]> {
    [
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 1.0],
        [1.0, 1.0],
        [1.0, 3.0],
        [0.0, 3.0],
    ]
    .iter()
    .map(|p| [p[0] * s, p[1] * s])
    .collect()
}

/// The T outline of the tests: a bar [0,3]x[2,3] over a stem [1,2]x[0,2], in units of `s`.
pub fn tee_outline(s: Real) -> Vec<[Real; 2]> {
    [
        [1.0, 0.0],
        [2.0, 0.0],
        [2.0, 2.0],
        [3.0, 2.0],
        [3.0, 3.0],
        [0.0, 3.0],
        [0.0, 2.0],
        [1.0, 2.0],
    ]
    .iter()
    .map(|p| [p[0] * s, p[1] * s])
    .collect()
}

/// The reference cell of `assets/cells/default.toml`.
pub fn default_cell() -> regrasp_query::cell::Cell {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml");
    regrasp_query::cell::Cell::from_file(&path).expect("the default cell loads")
}
