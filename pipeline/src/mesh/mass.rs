//! Mass properties of a closed, outward-oriented mesh, as a solid of uniform unit density.
//!
//! Signed tetrahedra from the origin to each triangle (the divergence theorem): exact for a closed
//! polyhedron, whatever the origin. Inertia uses the canonical tetrahedron covariance.

use super::Mesh;
use regrasp_query::math::{Matrix3, Point3, Real, Vector3};

/// Volume, centre of mass and inertia of a solid of uniform unit density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Volume, m³ (negative for an inside-out mesh).
    pub volume: Real,
    /// Centre of mass, object frame, m.
    pub centre_of_mass: Point3,
    /// Inertia tensor about the centre of mass, for unit density (kg m² per kg/m³).
    pub inertia: Matrix3,
}

impl MassProperties {
    /// Computes the mass properties of `mesh`.
    ///
    /// The mesh should be closed; for an inside-out mesh the volume is negative (which is how
    /// validation detects it). Zero volume gives the origin as centre of mass.
    pub fn of(mesh: &Mesh) -> MassProperties {
        // Covariance of the canonical tetrahedron (0, e1, e2, e3), scaled to unit determinant.
        let canonical = Matrix3::new(
            1.0 / 60.0,
            1.0 / 120.0,
            1.0 / 120.0,
            1.0 / 120.0,
            1.0 / 60.0,
            1.0 / 120.0,
            1.0 / 120.0,
            1.0 / 120.0,
            1.0 / 60.0,
        );
        let mut volume = 0.0;
        let mut first = Vector3::zeros();
        let mut covariance = Matrix3::zeros();
        for t in 0..mesh.triangles.len() {
            let [a, b, c] = mesh.corners(t);
            let m = Matrix3::from_columns(&[a.coords, b.coords, c.coords]);
            let det = m.determinant();
            volume += det / 6.0;
            first += det / 24.0 * (a.coords + b.coords + c.coords);
            covariance += det * m * canonical * m.transpose();
        }
        if volume.abs() < 1e-30 {
            return MassProperties {
                volume,
                centre_of_mass: Point3::origin(),
                inertia: Matrix3::zeros(),
            };
        }
        let com = first / volume;
        // Covariance about the centre of mass, then inertia = trace(C) I - C.
        let c = covariance - volume * com * com.transpose();
        let inertia = Matrix3::identity() * c.trace() - c;
        MassProperties {
            volume,
            centre_of_mass: Point3::from(com),
            inertia,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests_support::box_mesh;

    #[test]
    fn box_mass_properties_match_closed_form() {
        let (a, b, c) = (0.04, 0.05, 0.06);
        let mesh = box_mesh(a, b, c, Vector3::new(0.3, -0.2, 0.1));
        let mp = MassProperties::of(&mesh);
        assert!((mp.volume - a * b * c).abs() < 1e-15);
        assert!((mp.centre_of_mass - Point3::new(0.3, -0.2, 0.1)).norm() < 1e-12);
        let v = a * b * c;
        let expect = [
            v * (b * b + c * c) / 12.0,
            v * (a * a + c * c) / 12.0,
            v * (a * a + b * b) / 12.0,
        ];
        for (i, e) in expect.iter().enumerate() {
            assert!(
                (mp.inertia[(i, i)] - e).abs() < 1e-15,
                "axis {i}: {} vs {e}",
                mp.inertia[(i, i)]
            );
        }
        assert!(mp.inertia[(0, 1)].abs() < 1e-15);
    }

    #[test]
    fn flipped_mesh_has_negative_volume() {
        let mut mesh = box_mesh(0.01, 0.02, 0.03, Vector3::zeros());
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
        assert!(MassProperties::of(&mesh).volume < 0.0);
    }
}
