//! Non-negative least squares (Lawson and Hanson 1974, algorithm NNLS): min ‖A x − b‖, x ≥ 0.
//!
//! Sized for the equilibrium problems of the pin: six rows, a few dozen columns. The
//! unconstrained sub-problems on the passive set are solved by Householder QR on the stack, or by
//! SVD when nearly dependent columns (friction cone generators at one point) enter together.

use nalgebra::{DMatrix, DVector};

/// The solution of [`nnls`].
#[derive(Clone, Debug, PartialEq)]
pub struct NnlsSolution {
    /// The minimiser, every entry >= 0.
    pub x: DVector<f64>,
    /// ‖A x − b‖.
    pub residual: f64,
}

/// Solves min ‖A x − b‖ subject to x ≥ 0.
///
/// Deterministic (ties go to the lowest column). Stops after `10 n + 50` outer iterations at most,
/// returning the best point found; the caller judges the residual.
pub fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> NnlsSolution {
    let n = a.ncols();
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300) * b.norm().max(1e-300);
    let tol = 1e-13 * scale;
    let mut x = DVector::<f64>::zeros(n);
    let mut passive = vec![false; n];
    // Columns that entered and at once came out non-positive: barred until x moves (Lawson and
    // Hanson's step 6 guard; without it the same column is tried again forever).
    let mut barred = vec![false; n];
    let mut w = a.tr_mul(&(b - a * &x));
    for _ in 0..10 * n + 50 {
        // The most promising column not yet in the passive set.
        let mut best: Option<(usize, f64)> = None;
        for j in 0..n {
            if !passive[j] && !barred[j] && w[j] > tol && best.is_none_or(|(_, v)| w[j] > v) {
                best = Some((j, w[j]));
            }
        }
        let Some((j, _)) = best else { break };
        passive[j] = true;
        let first = solve_passive(a, b, &passive);
        if first[j] <= 0.0 {
            passive[j] = false;
            barred[j] = true;
            continue;
        }
        let mut s = first;
        for _ in 0..3 * n {
            if (0..n).all(|i| !passive[i] || s[i] > 0.0) {
                break;
            }
            // Step towards s as far as feasibility allows, then drop the columns that hit zero.
            let mut alpha = f64::INFINITY;
            for i in 0..n {
                if passive[i] && s[i] <= 0.0 {
                    alpha = alpha.min(x[i] / (x[i] - s[i]));
                }
            }
            for i in 0..n {
                if passive[i] {
                    x[i] += alpha * (s[i] - x[i]);
                    if x[i] <= 1e-15 {
                        x[i] = 0.0;
                        passive[i] = false;
                    }
                }
            }
            s = solve_passive(a, b, &passive);
        }
        for i in 0..n {
            x[i] = if passive[i] { s[i].max(0.0) } else { 0.0 };
        }
        barred.iter_mut().for_each(|v| *v = false);
        w = a.tr_mul(&(b - a * &x));
    }
    let residual = (a * &x - b).norm();
    NnlsSolution { x, residual }
}

/// The least-squares solution on the passive columns, zero elsewhere.
///
/// Householder QR on the stack when there are at most `MAX_QR` rows and no more passive columns
/// than rows, and the columns are well conditioned (every pivot above 1e-9 of the largest column
/// norm); SVD with a small-singular-value cut otherwise.
fn solve_passive(a: &DMatrix<f64>, b: &DVector<f64>, passive: &[bool]) -> DVector<f64> {
    let cols: Vec<usize> = (0..passive.len()).filter(|&i| passive[i]).collect();
    let mut s = DVector::zeros(passive.len());
    let y = qr_solve(a, b, &cols).unwrap_or_else(|| svd_solve(a, b, &cols));
    for (k, &c) in cols.iter().enumerate() {
        s[c] = y[k];
    }
    s
}

const MAX_QR: usize = 8;

fn qr_solve(a: &DMatrix<f64>, b: &DVector<f64>, cols: &[usize]) -> Option<Vec<f64>> {
    let (m, k) = (a.nrows(), cols.len());
    if m > MAX_QR || k > m || k == 0 {
        return None;
    }
    // Column-major copy: r[c][row].
    let mut r = [[0.0f64; MAX_QR]; MAX_QR];
    let mut y = [0.0f64; MAX_QR];
    let mut biggest = 0.0f64;
    for (c, &col) in cols.iter().enumerate() {
        let mut n2 = 0.0;
        for row in 0..m {
            r[c][row] = a[(row, col)];
            n2 += r[c][row] * r[c][row];
        }
        biggest = biggest.max(n2.sqrt());
    }
    y[..m].copy_from_slice(&b.as_slice()[..m]);
    for j in 0..k {
        let norm = (j..m).map(|i| r[j][i] * r[j][i]).sum::<f64>().sqrt();
        if norm <= 1e-9 * biggest {
            return None;
        }
        let alpha = if r[j][j] > 0.0 { -norm } else { norm };
        // The reflector v = x - alpha e1 of column j, applied to the remaining columns and y.
        let mut v = [0.0f64; MAX_QR];
        v[j..m].copy_from_slice(&r[j][j..m]);
        v[j] -= alpha;
        let vv: f64 = (j..m).map(|i| v[i] * v[i]).sum();
        for col in r.iter_mut().take(k).skip(j) {
            let d: f64 = (j..m).map(|i| v[i] * col[i]).sum::<f64>() * 2.0 / vv;
            for i in j..m {
                col[i] -= d * v[i];
            }
        }
        let d: f64 = (j..m).map(|i| v[i] * y[i]).sum::<f64>() * 2.0 / vv;
        for i in j..m {
            y[i] -= d * v[i];
        }
    }
    let mut x = vec![0.0; k];
    for j in (0..k).rev() {
        let acc: f64 = ((j + 1)..k).map(|c| r[c][j] * x[c]).sum();
        x[j] = (y[j] - acc) / r[j][j];
    }
    Some(x)
}

fn svd_solve(a: &DMatrix<f64>, b: &DVector<f64>, cols: &[usize]) -> Vec<f64> {
    let sub = DMatrix::from_fn(a.nrows(), cols.len(), |r, c| a[(r, cols[c])]);
    let svd = sub.svd(true, true);
    let eps = 1e-12 * svd.singular_values.max().max(1e-300);
    match svd.solve(b, eps) {
        Ok(y) => y.iter().copied().collect(),
        Err(_) => vec![0.0; cols.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests_support::Rng;

    #[test]
    fn feasible_systems_are_solved_exactly() {
        let mut rng = Rng::new(1);
        for _ in 0..200 {
            let a = DMatrix::from_fn(6, 24, |_, _| rng.uniform(-1.0, 1.0));
            let x0 = DVector::from_fn(24, |i, _| {
                if i % 3 == 0 {
                    rng.uniform(0.0, 2.0)
                } else {
                    0.0
                }
            });
            let b = &a * &x0;
            let sol = nnls(&a, &b);
            assert!(sol.residual < 1e-10, "residual {}", sol.residual);
            assert!(sol.x.iter().all(|&v| v >= 0.0));
        }
    }

    #[test]
    fn qr_and_svd_sub_solves_agree() {
        let mut rng = Rng::new(4);
        for k in 1..=6 {
            let a = DMatrix::from_fn(6, 10, |_, _| rng.uniform(-1.0, 1.0));
            let b = DVector::from_fn(6, |_, _| rng.uniform(-1.0, 1.0));
            let cols: Vec<usize> = (0..k).map(|i| (3 * i) % 10).collect();
            let q = qr_solve(&a, &b, &cols).unwrap();
            let s = svd_solve(&a, &b, &cols);
            assert!(
                q.iter().zip(&s).all(|(x, y)| (x - y).abs() < 1e-9),
                "{q:?} {s:?}"
            );
        }
        // Two equal columns: QR refuses, SVD takes over.
        let mut a = DMatrix::from_fn(6, 2, |r, _| r as f64 + 1.0);
        a[(0, 1)] = a[(0, 0)];
        assert!(qr_solve(&a, &DVector::from_element(6, 1.0), &[0, 1]).is_none());
    }

    #[test]
    fn infeasible_systems_satisfy_the_kkt_conditions() {
        let mut rng = Rng::new(2);
        for _ in 0..200 {
            // Columns all in the half-space y1 >= 0, target in y1 < 0: no exact solution.
            let mut a = DMatrix::from_fn(4, 10, |_, _| rng.uniform(-1.0, 1.0));
            for j in 0..10 {
                a[(0, j)] = a[(0, j)].abs();
            }
            let b = DVector::from_fn(4, |i, _| if i == 0 { -1.0 } else { rng.uniform(-1.0, 1.0) });
            let sol = nnls(&a, &b);
            assert!(
                sol.residual >= 1.0 - 1e-9,
                "the first row alone leaves at least 1"
            );
            // KKT: gradient w = A^T (b - A x) <= 0, and w_j = 0 where x_j > 0.
            let w = a.transpose() * (&b - &a * &sol.x);
            for j in 0..10 {
                assert!(w[j] < 1e-9);
                if sol.x[j] > 1e-12 {
                    assert!(w[j].abs() < 1e-9);
                }
            }
        }
    }
}
