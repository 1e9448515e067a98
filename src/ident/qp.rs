//! Bounded linear least squares as a quadratic programme (clarabel):
//!
//! ```text
//!   minimise ½ ‖A x − y‖²  subject to  lo ≤ x ≤ hi
//!   ⇔ minimise ½ xᵀ (AᵀA) x − (Aᵀy)ᵀ x
//! ```
//!
//! (rows of A and y already divided by their noise levels). Columns are scaled to unit norm
//! before the solve so that compliances of order 1e-5 and offsets of order 1e-3 meet the
//! solver's tolerances alike.

use crate::error::{Error, Result};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};

/// Solves the bounded least-squares problem; returns x.
pub fn bounded_lsq(a: &DMatrix<f64>, y: &DVector<f64>, lo: &[f64], hi: &[f64]) -> Result<Vec<f64>> {
    let n = a.ncols();
    // x = s ∘ w with s_j = ‖y‖/‖A_j‖: then A x − y = ‖y‖ (Â w − ŷ) with unit columns Â_j and
    // ‖ŷ‖ = 1, so P, q and w are all of order one whatever the units and weights.
    let ynorm = if y.norm() > 0.0 { y.norm() } else { 1.0 };
    let scale: Vec<f64> = (0..n)
        .map(|j| {
            let s = a.column(j).norm();
            if s > 0.0 {
                ynorm / s
            } else {
                1.0
            }
        })
        .collect();
    let mut as_ = a.clone();
    for (j, sj) in scale.iter().enumerate() {
        as_.column_mut(j).scale_mut(sj / ynorm);
    }
    let y = &(y / ynorm);
    let p = as_.transpose() * &as_;
    let q = -(as_.transpose() * y);
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if j >= i { p[(i, j)] } else { 0.0 })
                .collect()
        })
        .collect();
    let pm = CscMatrix::from(rows.iter().map(|r| r.iter()));
    // −z ≤ −lo/s and z ≤ hi/s, z = x / s.
    let mut crow = Vec::new();
    let mut b = Vec::new();
    for i in 0..n {
        let mut r = vec![0.0; n];
        r[i] = -1.0;
        crow.push(r);
        b.push(-lo[i] / scale[i]);
        let mut r = vec![0.0; n];
        r[i] = 1.0;
        crow.push(r);
        b.push(hi[i] / scale[i]);
    }
    let am = CscMatrix::from(crow.iter().map(|r| r.iter()));
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(200)
        .build()
        .map_err(|e| Error::Internal(format!("clarabel settings: {e:?}")))?;
    let cones = [NonnegativeConeT(2 * n)];
    let mut solver = DefaultSolver::new(&pm, q.as_slice(), &am, &b, &cones, settings)
        .map_err(|e| Error::Internal(format!("clarabel: {e:?}")))?;
    solver.solve();
    let z: Vec<f64> = match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved | SolverStatus::InsufficientProgress => {
            solver.solution.x.clone()
        }
        s => return Err(Error::Internal(format!("QP not solved: {s:?}"))),
    };
    // Polish: with the active bounds fixed, the free variables solve the normal equations
    // exactly (the interior-point answer is only as good as its tolerances).
    let zlo: Vec<f64> = (0..n).map(|i| lo[i] / scale[i]).collect();
    let zhi: Vec<f64> = (0..n).map(|i| hi[i] / scale[i]).collect();
    let mut zp = z.clone();
    let active: Vec<bool> = (0..n)
        .map(|i| {
            let w = (zhi[i] - zlo[i]).abs();
            if (z[i] - zlo[i]).abs() < 1e-7 * w {
                zp[i] = zlo[i];
                true
            } else if (zhi[i] - z[i]).abs() < 1e-7 * w {
                zp[i] = zhi[i];
                true
            } else {
                false
            }
        })
        .collect();
    let free: Vec<usize> = (0..n).filter(|&i| !active[i]).collect();
    if !free.is_empty() {
        let mut rhs = y.clone_owned();
        for i in (0..n).filter(|&i| active[i]) {
            rhs -= as_.column(i) * zp[i];
        }
        let af = DMatrix::from_fn(as_.nrows(), free.len(), |r, c| as_[(r, free[c])]);
        if let Some(sol) = (af.transpose() * &af)
            .try_inverse()
            .map(|m| m * af.transpose() * rhs)
        {
            let inside = free
                .iter()
                .enumerate()
                .all(|(k, &i)| sol[k] >= zlo[i] && sol[k] <= zhi[i]);
            if inside {
                for (k, &i) in free.iter().enumerate() {
                    zp[i] = sol[k];
                }
            } else {
                zp = z;
            }
        }
    }
    Ok(zp.iter().zip(&scale).map(|(z, s)| z * s).collect())
}
