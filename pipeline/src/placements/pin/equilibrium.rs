//! Static equilibrium of a part on point contacts with Coulomb friction.
//!
//! Each contact force is a non-negative combination of the generators of an inscribed friction
//! pyramid (its edges lie on the true cone, so the combination is inside the true cone). Gravity
//! of unit weight acts at the centre of mass; the forces must balance it in force and in torque
//! about the centre of mass. Torque rows are divided by the part's size so that both blocks of the
//! wrench are of order one. Feasibility is a non-negative least squares problem with residual 0.

use super::super::nnls::nnls;
use nalgebra::{DMatrix, DVector};
use regrasp_query::math::{Point3, Real, Vector3};

/// The residual below which the wrench balance counts as exact (unit weight, torques over size).
pub const BALANCE_TOLERANCE: Real = 1e-12;

/// A point contact on the part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// The contact point, m.
    pub point: Point3,
    /// The unit normal along which the support pushes the part.
    pub normal: Vector3,
    /// A unit tangent (perpendicular to `normal`) on which one edge of the friction pyramid lies.
    /// Taken from the geometry (the table edge, the pin axis) so that the pyramid, and hence the
    /// answer, does not depend on the frame the contacts are written in.
    pub tangent: Vector3,
    /// The Coulomb friction coefficient.
    pub friction: Real,
}

/// The forces, one per contact, that hold the part of unit weight at `com` in equilibrium with
/// every friction coefficient divided by `divisor`, or `None` when there are none.
///
/// `sides` is the number of edges of each friction pyramid, `size` the torque scale (m).
pub fn equilibrium_forces(
    contacts: &[Contact],
    com: &Point3,
    size: Real,
    sides: usize,
    divisor: Real,
) -> Option<Vec<Vector3>> {
    let (residual, forces) = least_squares_forces(contacts, com, size, sides, divisor)?;
    if residual > BALANCE_TOLERANCE {
        return None;
    }
    let check = balance(contacts, com, &forces);
    let in_cones = contacts
        .iter()
        .zip(&forces)
        .all(|(c, f)| cone_excess(c, f, divisor) <= 1e-12);
    (check.0 <= 1e-9 && check.1 <= 1e-9 * size && in_cones).then_some(forces)
}

/// The contact forces inside the pyramids closest to balancing gravity, and the residual of the
/// balance (force and torque / size); `None` without contacts.
pub fn least_squares_forces(
    contacts: &[Contact],
    com: &Point3,
    size: Real,
    sides: usize,
    divisor: Real,
) -> Option<(Real, Vec<Vector3>)> {
    if contacts.is_empty() {
        return None;
    }
    let mut gens: Vec<Vector3> = Vec::with_capacity(contacts.len() * sides);
    let mut a = DMatrix::<f64>::zeros(6, contacts.len() * sides);
    for (i, c) in contacts.iter().enumerate() {
        let (t1, t2) = (c.tangent, c.normal.cross(&c.tangent));
        let mu = c.friction / divisor;
        let arm = (c.point - com) / size;
        for k in 0..sides {
            let phi = std::f64::consts::TAU * k as f64 / sides as f64;
            let g = c.normal + (t1 * phi.cos() + t2 * phi.sin()) * mu;
            let col = i * sides + k;
            let tq = arm.cross(&g);
            for r in 0..3 {
                a[(r, col)] = g[r];
                a[(r + 3, col)] = tq[r];
            }
            gens.push(g);
        }
    }
    let b = DVector::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let sol = nnls(&a, &b);
    let forces: Vec<Vector3> = (0..contacts.len())
        .map(|i| {
            (0..sides)
                .map(|k| gens[i * sides + k] * sol.x[i * sides + k])
                .sum()
        })
        .collect();
    Some((sol.residual, forces))
}

/// The residual of the balance of `forces` with unit gravity at `com`: (|sum of forces + gravity|,
/// |sum of torques about com|), in the units of weight and weight · m.
pub fn balance(contacts: &[Contact], com: &Point3, forces: &[Vector3]) -> (Real, Real) {
    let mut f = Vector3::new(0.0, 0.0, -1.0);
    let mut t = Vector3::zeros();
    for (c, force) in contacts.iter().zip(forces) {
        f += force;
        t += (c.point - com).cross(force);
    }
    (f.norm(), t.norm())
}

/// How far `f` is outside the contact's true friction cone with the coefficient divided by
/// `divisor` (0 or less when inside), in units of force.
pub fn cone_excess(c: &Contact, f: &Vector3, divisor: Real) -> Real {
    let fn_ = f.dot(&c.normal);
    let ft = (f - c.normal * fn_).norm();
    (ft - c.friction / divisor * fn_).max(-fn_)
}

/// The largest divisor of every friction coefficient, between `known` (feasible) and `cap`, at
/// which equilibrium still holds: bisection to 1 % of the interval, feasibility being monotone in
/// the divisor (the cones shrink as it grows).
pub fn largest_divisor(
    contacts: &[Contact],
    com: &Point3,
    size: Real,
    sides: usize,
    known: Real,
    cap: Real,
) -> Real {
    if equilibrium_forces(contacts, com, size, sides, cap).is_some() {
        return cap;
    }
    let (mut lo, mut hi) = (known, cap);
    while hi - lo > 0.01 * (cap - known) {
        let mid = 0.5 * (lo + hi);
        if equilibrium_forces(contacts, com, size, sides, mid).is_some() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(p: [Real; 3], mu: Real) -> Contact {
        Contact {
            point: Point3::from(p),
            normal: Vector3::z(),
            tangent: Vector3::y(),
            friction: mu,
        }
    }

    #[test]
    fn a_block_on_three_table_points_needs_the_com_inside_their_triangle() {
        let feet = [
            table([0.0, 0.0, 0.0], 0.5),
            table([0.1, 0.0, 0.0], 0.5),
            table([0.0, 0.1, 0.0], 0.5),
        ];
        let f = equilibrium_forces(&feet, &Point3::new(0.02, 0.03, 0.05), 0.1, 8, 1.0).unwrap();
        let (rf, rt) = balance(&feet, &Point3::new(0.02, 0.03, 0.05), &f);
        assert!(rf < 1e-9 && rt < 1e-10);
        assert!(equilibrium_forces(&feet, &Point3::new(0.08, 0.08, 0.05), 0.1, 8, 1.0).is_none());
    }

    /// A ladder of length 1 against a frictionless wall at angle `a` from the floor needs floor
    /// friction mu >= 1 / (2 tan a): a closed-form check of the friction pyramids.
    #[test]
    fn ladder_against_a_wall_matches_the_closed_form() {
        for deg in [50.0f64, 60.0, 70.0] {
            let a = deg.to_radians();
            let need = 1.0 / (2.0 * a.tan());
            let com = Point3::new(0.5 * a.cos(), 0.0, 0.5 * a.sin());
            let wall = |mu| Contact {
                point: Point3::new(0.0, 0.0, a.sin()),
                normal: Vector3::x(),
                tangent: Vector3::z(),
                friction: mu,
            };
            // Two floor points side by side so the ladder cannot roll about its own axis.
            let foot = |mu, y| table([a.cos(), y, 0.0], mu);
            let with = |mu: Real| vec![foot(mu, -0.05), foot(mu, 0.05), wall(0.0)];
            let com = Point3::new(com.x, 0.0, com.z);
            // The pyramid's inscribed radius is mu cos(pi/8) in the worst direction; here the
            // friction acts along a generator (t1 = y, t2 = -x at k = 2), so mu is exact.
            assert!(
                equilibrium_forces(&with(need * 1.01), &com, 1.0, 8, 1.0).is_some(),
                "{deg}"
            );
            assert!(
                equilibrium_forces(&with(need * 0.99), &com, 1.0, 8, 1.0).is_none(),
                "{deg}"
            );
            let k = largest_divisor(&with(need * 2.0), &com, 1.0, 8, 1.0, 10.0);
            assert!((k - 2.0).abs() < 0.1, "{deg}: {k}");
        }
    }
}
